// Units: the server sends every value in SI units (rad, rad/s, m/s, ...) and names, for
// each variable, the display unit its model description declares. The page shows values
// in the display unit where it knows the conversion, and sends SI values back.

const DEG_PER_RAD = 180 / Math.PI;
const KN_PER_MPS = 3600 / 1852;

// factor such that display = si * factor, keyed by "si->display"
const FACTORS = new Map([
  ['rad->deg', DEG_PER_RAD],
  ['rad/s->deg/s', DEG_PER_RAD],
  ['rad/s2->deg/s2', DEG_PER_RAD],
  ['rad/s^2->deg/s^2', DEG_PER_RAD],
  ['m/s->kn', KN_PER_MPS],
  ['m/s->knot', KN_PER_MPS],
]);

/**
 * The conversion of one variable to the unit the page shows: `display = si * factor +
 * offset`, in `unit`. The server describes a display unit as `{name, factor, offset}` (the
 * model description's DisplayUnit); a bare name is converted where the page knows it.
 * Without a known display unit the value is shown in its SI unit.
 */
export function conversionOf(variable) {
  const si = variable && variable.unit ? String(variable.unit) : '';
  const display = variable ? variable.display_unit : null;
  if (display && typeof display === 'object' && display.name) {
    const factor = typeof display.factor === 'number' && display.factor !== 0 ? display.factor : 1;
    const offset = typeof display.offset === 'number' ? display.offset : 0;
    return { factor, offset, unit: String(display.name) };
  }
  if (typeof display === 'string' && display && display !== si) {
    const factor = FACTORS.get(`${si}->${display}`);
    if (factor !== undefined) return { factor, offset: 0, unit: display };
  }
  return { factor: 1, offset: 0, unit: si };
}

/** An SI value in the shown unit, and back. */
export const toDisplay = (c, x) => x * c.factor + c.offset;
export const fromDisplay = (c, x) => (x - c.offset) / c.factor;

/** The display unit's name, whichever way the server described it. */
export function displayUnitName(variable) {
  const d = variable ? variable.display_unit : null;
  if (d && typeof d === 'object') return d.name ? String(d.name) : '';
  return d ? String(d) : '';
}

export const RAD_TO_DEG = DEG_PER_RAD;

/** A number for a readout: a few significant digits, no exponent for ordinary values. */
export function formatNumber(x, digits = 4) {
  if (x === null || x === undefined || Number.isNaN(x)) return '–';
  if (typeof x === 'boolean') return String(x);
  if (typeof x !== 'number') return String(x);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e6 || a < 1e-3) return x.toExponential(digits - 1);
  return Number(x.toPrecision(digits)).toString();
}
