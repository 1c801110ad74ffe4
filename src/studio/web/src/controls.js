// The "Faults and control" panel: the steering gear's fault sliders, the autopilot's
// switches and desired heading, the sea's wind and current and the sensors' faults when
// the system has them, and a row that overrides any settable variable. Every change sends
// one `set` (an override event at the current simulated time); the controls show the value
// in force: the last event's value, else the variable's start value.

import { byId, el } from './dom.js';
import { conversionOf, formatNumber, fromDisplay, RAD_TO_DEG, toDisplay } from './units.js';

const SEA_VARIABLES = ['wind_speed', 'wind_direction', 'current_speed', 'current_direction'];
const SENSOR_VARIABLES = [
  'psi_freeze', 'psi_freeze_t',
  'psi_drift_fault', 'psi_drift_fault_t',
  'delta_stuck', 'delta_stuck_t',
  'delta_bias_step', 'delta_bias_step_t',
];

/** A scenario may change a tunable parameter or an input (docs/studio.md). */
export function isSettable(v) {
  return (v.causality === 'parameter' && v.variability === 'tunable') || v.causality === 'input';
}

export class Controls {
  /**
   * @param {(msg: object) => void} send      sends a message to the server
   * @param {(text: string) => void} report   shows a message in the error area
   * @param {SeriesStore} store               for the current value of recorded inputs
   */
  constructor(send, report, store) {
    this.send = send;
    this.report = report;
    this.store = store;
    this.variables = new Map(); // "component.variable" -> variable of the system message
    this.events = [];
    // Each bound control: { name, show(value) } to display the value in force.
    this.bound = [];

    this.f1 = byId('slider-f1');
    this.f2 = byId('slider-f2');
    this.compensatorOn = byId('compensator-on');
    this.compensatorSelect = byId('compensator-select');
    this.psiD = byId('psi-d');
    this.overrideVariable = byId('override-variable');
    this.overrideValue = byId('override-value');
    this.overrideHint = byId('override-hint');

    // The fixed controls; their variables' component names come with each system (its
    // roles: the steering gear and the controller need not be called gear and rcs).
    this.fixed = {
      f1: this.bindSlider(this.f1, 'gear.f1'),
      f2: this.bindSlider(this.f2, 'gear.f2'),
      compensatorOn: { name: 'rcs.compensator_on', input: this.compensatorOn, show: (v) => { this.compensatorOn.checked = v === true || v === 1; } },
      compensator: { name: 'rcs.compensator', input: this.compensatorSelect, show: (v) => { if (v === 1 || v === 2) this.compensatorSelect.value = String(v); } },
      psiD: { name: 'rcs.psi_d', input: this.psiD, show: (v) => { if (typeof v === 'number') this.psiD.value = formatNumber(v * RAD_TO_DEG, 6); } },
    };
    this.bound.push(this.fixed.compensatorOn, this.fixed.compensator, this.fixed.psiD);

    this.compensatorOn.addEventListener('change', () => {
      this.set(this.fixed.compensatorOn.name, this.compensatorOn.checked);
    });
    this.compensatorSelect.addEventListener('change', () => {
      this.set(this.fixed.compensator.name, Number(this.compensatorSelect.value));
    });

    // The desired heading is typed in degrees and sent in radians.
    this.psiD.addEventListener('change', () => {
      const deg = Number(this.psiD.value);
      if (this.psiD.value.trim() === '' || !Number.isFinite(deg)) {
        this.report(`desired heading: "${this.psiD.value}" is not a number of degrees`);
        return;
      }
      this.set(this.fixed.psiD.name, deg / RAD_TO_DEG);
    });

    byId('override-apply').addEventListener('click', () => this.applyOverride());
    this.overrideValue.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') this.applyOverride();
    });
    this.overrideVariable.addEventListener('input', () => this.showOverrideHint());
  }

  bindSlider(slider, name) {
    const output = byId(`${slider.id}-value`);
    const entry = {
      name,
      input: slider,
      show: (v) => {
        if (typeof v !== 'number') return;
        slider.value = String(v);
        output.textContent = v.toFixed(2);
      },
    };
    // While dragging only the readout follows; the value is sent once, on release.
    slider.addEventListener('input', () => { output.textContent = Number(slider.value).toFixed(2); });
    slider.addEventListener('change', () => {
      output.textContent = Number(slider.value).toFixed(2);
      this.set(entry.name, Number(slider.value));
    });
    this.bound.push(entry);
    return entry;
  }

  /**
   * Builds the panel for a newly loaded system. `roles` names the component of each kind
   * ({gear, controller, sea, sensors}); without it the components are taken by the names
   * the experiments use.
   */
  configure(system, roles) {
    this.variables = new Map();
    for (const comp of system.components || []) {
      for (const v of comp.variables || []) this.variables.set(`${comp.name}.${v.name}`, v);
    }
    this.events = [];
    this.bound = this.bound.filter((b) => !b.generated);

    const gear = roles.gear;
    const rcs = roles.controller;
    this.fixed.f1.name = `${gear}.f1`;
    this.fixed.f2.name = `${gear}.f2`;
    this.fixed.compensatorOn.name = `${rcs}.compensator_on`;
    this.fixed.compensator.name = `${rcs}.compensator`;
    this.fixed.psiD.name = `${rcs}.psi_d`;
    const has = (entry) => this.variables.has(entry.name) && isSettable(this.variables.get(entry.name));
    const { f1, f2, compensatorOn, compensator, psiD } = this.fixed;
    byId('gear-faults').hidden = !(has(f1) || has(f2));
    this.f1.closest('label').hidden = !has(f1);
    this.f2.closest('label').hidden = !has(f2);
    byId('rcs-controls').hidden = ![compensatorOn, compensator, psiD].some(has);
    this.compensatorOn.closest('label').hidden = !has(compensatorOn);
    this.compensatorSelect.closest('label').hidden = !has(compensator);
    this.psiD.closest('label').hidden = !has(psiD);

    this.buildGroup('sea-controls', 'sea-rows', roles.sea, SEA_VARIABLES);
    this.buildGroup('sensor-controls', 'sensor-rows', roles.sensors, SENSOR_VARIABLES);

    // The override row offers every settable variable; any name may still be typed.
    const list = byId('override-list');
    list.replaceChildren();
    for (const [name, v] of this.variables) {
      if (isSettable(v)) list.append(el('option', { value: name }, [`${v.type ?? ''} ${v.causality}`]));
    }
    byId('override').hidden = false;
    this.overrideVariable.value = '';
    this.overrideValue.value = '';
    this.showOverrideHint();
    this.refresh();
  }

  // One row per variable of `component` that the system has and a scenario may change.
  buildGroup(groupId, rowsId, component, names) {
    const rows = byId(rowsId);
    rows.replaceChildren();
    let any = false;
    for (const short of names) {
      const name = `${component}.${short}`;
      const v = this.variables.get(name);
      if (!v || !isSettable(v)) continue;
      rows.append(this.variableRow(name, v));
      any = true;
    }
    byId(groupId).hidden = !any;
  }

  // A control for one variable, by its type: a checkbox for a Boolean, a select for an
  // Enumeration, a number input (in the display unit) for an Integer or a Real.
  variableRow(name, v) {
    const conv = conversionOf(v);
    const { unit } = conv;
    const id = `var-${name.replace(/[^A-Za-z0-9_]/g, '-')}`;
    const labelText = unit ? `${name.split('.').slice(1).join('.')} (${unit})` : name.split('.').slice(1).join('.');
    let input;
    let show;
    if (v.type === 'Boolean') {
      input = el('input', { type: 'checkbox', id });
      input.addEventListener('change', () => this.set(name, input.checked));
      show = (x) => { input.checked = x === true || x === 1; };
    } else if (v.type === 'Enumeration' && Array.isArray(v.items) && v.items.length) {
      input = el('select', { id }, v.items.map((it, i) => {
        const itemName = typeof it === 'object' && it !== null ? it.name : String(it);
        return el('option', { value: itemName }, [itemName]);
      }));
      input.addEventListener('change', () => this.set(name, input.value));
      show = (x) => {
        const item = enumItemName(v, x);
        if (item !== undefined) input.value = item;
      };
    } else {
      input = el('input', { type: 'number', id, step: v.type === 'Integer' ? '1' : 'any' });
      if (typeof v.min === 'number') input.min = String(toDisplay(conv, v.min));
      if (typeof v.max === 'number') input.max = String(toDisplay(conv, v.max));
      input.addEventListener('change', () => {
        const x = Number(input.value);
        if (input.value.trim() === '' || !Number.isFinite(x)) {
          this.report(`${name}: "${input.value}" is not a number`);
          return;
        }
        this.set(name, v.type === 'Integer' ? x : fromDisplay(conv, x));
      });
      show = (x) => { if (typeof x === 'number') input.value = formatNumber(toDisplay(conv, x), 6); };
    }
    input.dataset.testid = `var-${name}`;
    input.dataset.variable = name;
    this.bound.push({ name, show, generated: true, input });
    return el('label', { className: 'row', title: v.description ?? '' }, [el('span', {}, [labelText]), input]);
  }

  /** The events so far (from an `events` message): the controls follow them. */
  setEvents(events) {
    this.events = Array.isArray(events) ? events : [];
    this.refresh();
  }

  /** The value in force of a variable: its last override, else a recorded value, else its start. */
  valueOf(name) {
    for (let i = this.events.length - 1; i >= 0; i--) {
      const e = this.events[i];
      if (`${e.model}.${e.variable}` === name && e.value !== undefined) return normalise(this.variables.get(name), e.value);
    }
    const recorded = this.store.last(name);
    if (recorded !== undefined && recorded !== null) return normalise(this.variables.get(name), recorded);
    const v = this.variables.get(name);
    return v ? normalise(v, v.start) : undefined;
  }

  /** Shows the value in force in every control the user is not editing right now. */
  refresh() {
    for (const b of this.bound) {
      if (b.input === document.activeElement) continue;
      const value = this.valueOf(b.name);
      if (value !== undefined) b.show(value);
    }
  }

  set(name, value) {
    this.send({ type: 'set', variable: name, value });
  }

  showOverrideHint() {
    const name = this.overrideVariable.value.trim();
    const v = this.variables.get(name);
    if (!name) {
      this.overrideHint.textContent = 'Pick or type a tunable parameter or an input.';
    } else if (!v) {
      this.overrideHint.textContent = `${name}: not a variable of this system (the server will say so).`;
    } else {
      const { unit } = conversionOf(v);
      const range = [v.min, v.max].some((x) => typeof x === 'number')
        ? `, ${formatNumber(v.min ?? -Infinity)} to ${formatNumber(v.max ?? Infinity)} ${v.unit ?? ''}`.trimEnd()
        : '';
      const items = Array.isArray(v.items) && v.items.length ? `, one of ${v.items.map((it) => (typeof it === 'object' && it !== null ? it.name : it)).join(', ')}` : '';
      this.overrideHint.textContent = `${v.type} ${v.causality}${unit ? `, typed in ${unit}` : ''}${range}${items}`;
    }
  }

  // Reads the override row: a value typed in the variable's display unit for a Real,
  // true/false for a Boolean, an item's name or number for an Enumeration. A name the
  // page does not know is sent as typed, for the server to judge.
  applyOverride() {
    const name = this.overrideVariable.value.trim();
    const text = this.overrideValue.value.trim();
    if (!name) {
      this.report('override: pick a variable first');
      return;
    }
    if (!text) {
      this.report(`override ${name}: type a value first`);
      return;
    }
    const v = this.variables.get(name);
    let value;
    if (!v) {
      value = guessValue(text);
    } else if (v.type === 'Boolean') {
      const t = text.toLowerCase();
      if (['true', '1', 'on', 'yes'].includes(t)) value = true;
      else if (['false', '0', 'off', 'no'].includes(t)) value = false;
      else {
        this.report(`override ${name}: a Boolean is true or false, not "${text}"`);
        return;
      }
    } else if (v.type === 'Enumeration') {
      const x = Number(text);
      value = Number.isFinite(x) && /^[-+]?\d+$/.test(text) ? x : text;
    } else {
      const x = Number(text);
      if (!Number.isFinite(x)) {
        this.report(`override ${name}: "${text}" is not a number`);
        return;
      }
      value = v.type === 'Integer' ? x : fromDisplay(conversionOf(v), x);
    }
    this.set(name, value);
  }
}

function guessValue(text) {
  if (text === 'true') return true;
  if (text === 'false') return false;
  const x = Number(text);
  return Number.isFinite(x) ? x : text;
}

// Values in events and frames may be numbers for Booleans (0/1); the controls want the type.
function normalise(v, x) {
  if (!v) return x;
  if (v.type === 'Boolean') {
    if (x === 1 || x === '1' || x === 'true') return true;
    if (x === 0 || x === '0' || x === 'false') return false;
  }
  if ((v.type === 'Real' || v.type === 'Integer') && typeof x === 'string' && x.trim() !== '' && Number.isFinite(Number(x))) return Number(x);
  return x;
}

function enumItemName(v, x) {
  if (!Array.isArray(v.items)) return undefined;
  for (let i = 0; i < v.items.length; i++) {
    const it = v.items[i];
    const itemName = typeof it === 'object' && it !== null ? it.name : String(it);
    const itemValue = typeof it === 'object' && it !== null && typeof it.value === 'number' ? it.value : i + 1;
    if (x === itemName || x === itemValue) return itemName;
  }
  return undefined;
}
