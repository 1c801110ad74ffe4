// The ship seen from above: north up, east to the right. The track is the recorded
// ship.north / ship.east; the hull is drawn to scale at the heading ship.psi (clockwise
// from north, so positive is a turn to starboard); the rudder sits at the stern at the
// angle gear.delta. In these FMUs a positive rudder angle turns the ship to starboard
// (docs/fmus.md), which is a rudder whose trailing edge swings to starboard: the water it
// throws to starboard pushes the stern to port and the bow to starboard.

const MIN_VIEW_LENGTHS = 4; // the view spans at least this many ship lengths
const RUDDER_SCALE = 0.12; // rudder chord as a share of the length (enlarged to be legible)
const BEAM_RATIO = 0.144; // beam / length of the Mariner (23.17 m / 160.93 m)

export class ShipView {
  constructor(canvas, store) {
    this.canvas = canvas;
    this.store = store;
    this.ctx = canvas.getContext('2d');
    this.length = 160.93;
    this.names = { north: 'ship.north', east: 'ship.east', psi: 'ship.psi', delta: 'gear.delta' };
    this.drawnVersion = -1;
    this.draws = 0;
    this.cssWidth = 0;
    this.cssHeight = 0;
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(canvas.parentElement);
    this.resize();
  }

  /** The ship's length (m), the ship's component and the rudder's variable, from the system message. */
  configure({ length, ship, delta }) {
    if (typeof length === 'number' && length > 0) this.length = length;
    if (ship) Object.assign(this.names, { north: `${ship}.north`, east: `${ship}.east`, psi: `${ship}.psi` });
    if (delta) this.names.delta = delta;
    this.drawnVersion = -1;
  }

  // The canvas's backing store follows its CSS size times the device pixel ratio, so
  // lines stay sharp on high-DPI screens.
  resize() {
    const box = this.canvas.parentElement.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(50, Math.floor(box.width));
    const h = Math.max(50, Math.floor(box.height));
    if (w === this.cssWidth && h === this.cssHeight && dpr === this.dpr) return;
    this.cssWidth = w;
    this.cssHeight = h;
    this.dpr = dpr;
    this.canvas.style.width = `${w}px`;
    this.canvas.style.height = `${h}px`;
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(h * dpr);
    this.drawnVersion = -1;
    this.draw();
  }

  draw() {
    if (this.drawnVersion === this.store.version) return;
    this.drawnVersion = this.store.version;
    const { ctx, cssWidth: w, cssHeight: h } = this;
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.fillStyle = '#eaf2f8';
    ctx.fillRect(0, 0, w, h);

    const north = this.store.column(this.names.north);
    const east = this.store.column(this.names.east);
    if (!north || !east || north.length === 0) {
      ctx.fillStyle = '#667';
      ctx.font = '13px sans-serif';
      ctx.textAlign = 'center';
      ctx.fillText('no position yet', w / 2, h / 2);
      this.canvas.dataset.points = '0';
      return;
    }
    const n = north.length;
    const shipN = lastNumber(north);
    const shipE = lastNumber(east);
    const psi = lastNumber(this.store.column(this.names.psi)) ?? 0;
    const delta = lastNumber(this.store.column(this.names.delta)) ?? 0;

    // Fit: the whole track and the whole hull, with a margin, at one scale for both axes.
    let minN = shipN - this.length / 2;
    let maxN = shipN + this.length / 2;
    let minE = shipE - this.length / 2;
    let maxE = shipE + this.length / 2;
    for (let i = 0; i < n; i++) {
      const a = north[i];
      const b = east[i];
      if (a == null || b == null) continue;
      if (a < minN) minN = a;
      if (a > maxN) maxN = a;
      if (b < minE) minE = b;
      if (b > maxE) maxE = b;
    }
    const minSpan = this.length * MIN_VIEW_LENGTHS;
    const spanN = Math.max(maxN - minN, minSpan);
    const spanE = Math.max(maxE - minE, minSpan);
    const margin = 24;
    const scale = Math.min((w - 2 * margin) / spanE, (h - 2 * margin) / spanN); // px per m
    const midN = (minN + maxN) / 2;
    const midE = (minE + maxE) / 2;
    const toX = (e) => w / 2 + (e - midE) * scale;
    const toY = (nn) => h / 2 - (nn - midN) * scale;

    this.drawGrid(scale, toX, toY, w, h);

    // Track.
    ctx.strokeStyle = '#1f6fb2';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    let pen = false;
    for (let i = 0; i < n; i++) {
      const a = north[i];
      const b = east[i];
      if (a == null || b == null) {
        pen = false;
        continue;
      }
      if (pen) ctx.lineTo(toX(b), toY(a));
      else ctx.moveTo(toX(b), toY(a));
      pen = true;
    }
    ctx.stroke();

    this.drawShip(toX(shipE), toY(shipN), psi, delta, scale);
    this.drawScaleBar(scale, w, h);
    this.drawNorthArrow(w);

    this.draws += 1;
    this.canvas.dataset.points = String(n);
    this.canvas.dataset.draws = String(this.draws);
  }

  // Light lines every scale-bar length, so that the motion reads even when the view
  // re-fits.
  drawGrid(scale, toX, toY, w, h) {
    const step = roundLength((w * 0.25) / scale);
    const { ctx } = this;
    ctx.strokeStyle = '#d3e0ea';
    ctx.lineWidth = 1;
    ctx.beginPath();
    // Inverse of toX / toY at the canvas edges gives the range of grid lines to draw.
    const e0 = invert(toX, 0, scale, true);
    const e1 = invert(toX, w, scale, true);
    const n0 = invert(toY, h, scale, false);
    const n1 = invert(toY, 0, scale, false);
    for (let e = Math.ceil(e0 / step) * step; e <= e1; e += step) {
      const x = Math.round(toX(e)) + 0.5;
      ctx.moveTo(x, 0);
      ctx.lineTo(x, h);
    }
    for (let nn = Math.ceil(n0 / step) * step; nn <= n1; nn += step) {
      const y = Math.round(toY(nn)) + 0.5;
      ctx.moveTo(0, y);
      ctx.lineTo(w, y);
    }
    ctx.stroke();
  }

  drawShip(x, y, psi, delta, scale) {
    const { ctx } = this;
    const L = this.length * scale;
    const B = L * BEAM_RATIO;
    ctx.save();
    ctx.translate(x, y);
    // Canvas angles run clockwise with y down, as the heading does with north up: a
    // heading psi rotates the bow (drawn pointing up) by psi.
    ctx.rotate(psi);
    // Hull: bow at (0, -L/2), stern at (0, +L/2), starboard to the right (+x).
    ctx.beginPath();
    ctx.moveTo(0, -L / 2);
    ctx.bezierCurveTo(B * 0.45, -L * 0.42, B / 2, -L * 0.3, B / 2, -L * 0.15);
    ctx.lineTo(B / 2, L * 0.36);
    ctx.quadraticCurveTo(B / 2, L / 2, B * 0.2, L / 2);
    ctx.lineTo(-B * 0.2, L / 2);
    ctx.quadraticCurveTo(-B / 2, L / 2, -B / 2, L * 0.36);
    ctx.lineTo(-B / 2, -L * 0.15);
    ctx.bezierCurveTo(-B / 2, -L * 0.3, -B * 0.45, -L * 0.42, 0, -L / 2);
    ctx.closePath();
    ctx.fillStyle = '#3d4a57';
    ctx.fill();
    ctx.lineWidth = 1;
    ctx.strokeStyle = '#111';
    ctx.stroke();
    // Bridge, aft, so that bow and stern can be told apart at a glance.
    ctx.fillStyle = '#f1f3f5';
    ctx.fillRect(-B * 0.35, L * 0.22, B * 0.7, L * 0.08);

    // Rudder: pivot at the stern; aft is +y here, starboard +x. A positive delta swings
    // the trailing edge to starboard: direction (sin delta, cos delta).
    const chord = Math.max(this.length * RUDDER_SCALE * scale, 10);
    ctx.beginPath();
    ctx.moveTo(0, L / 2);
    ctx.lineTo(Math.sin(delta) * chord, L / 2 + Math.cos(delta) * chord);
    ctx.lineWidth = 3;
    ctx.lineCap = 'round';
    ctx.strokeStyle = '#d9480f';
    ctx.stroke();
    ctx.restore();
  }

  drawScaleBar(scale, w, h) {
    const { ctx } = this;
    const metres = roundLength((w * 0.3) / scale);
    const px = metres * scale;
    const x0 = 14;
    const y0 = h - 14;
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x0, y0 - 5);
    ctx.lineTo(x0, y0);
    ctx.lineTo(x0 + px, y0);
    ctx.lineTo(x0 + px, y0 - 5);
    ctx.stroke();
    ctx.fillStyle = '#111';
    ctx.font = '12px sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    ctx.fillText(formatLength(metres), x0 + px / 2, y0 - 3);
  }

  drawNorthArrow(w) {
    const { ctx } = this;
    const x = w - 20;
    const y = 16;
    ctx.fillStyle = '#111';
    ctx.beginPath();
    ctx.moveTo(x, y - 8);
    ctx.lineTo(x + 5, y + 6);
    ctx.lineTo(x, y + 3);
    ctx.lineTo(x - 5, y + 6);
    ctx.closePath();
    ctx.fill();
    ctx.font = 'bold 11px sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    ctx.fillText('N', x, y + 8);
  }
}

function lastNumber(col) {
  if (!col) return undefined;
  for (let i = col.length - 1; i >= 0; i--) if (col[i] != null) return col[i];
  return undefined;
}

// toX / toY are affine with slope +scale (x) or -scale (y); their inverse at a pixel.
function invert(f, px, scale, increasing) {
  const at0 = f(0);
  return increasing ? (px - at0) / scale : (at0 - px) / scale;
}

/** The largest 1, 2 or 5 times a power of ten not above `metres`. */
export function roundLength(metres) {
  if (!(metres > 0) || !Number.isFinite(metres)) return 1;
  const p = 10 ** Math.floor(Math.log10(metres));
  for (const m of [5, 2, 1]) if (m * p <= metres) return m * p;
  return p;
}

export function formatLength(metres) {
  if (metres >= 1000) return `${metres / 1000} km`;
  return `${metres} m`;
}
