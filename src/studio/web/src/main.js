// The studio's page: one WebSocket session (docs/studio.md), the panels that show it, and
// the controls that drive it. Plain DOM; every message from the server goes through
// onMessage(), and drawing happens at most once per animation frame in render().

import 'uplot/dist/uPlot.min.css';
import '../style.css';

import { Connection } from './connection.js';
import { Controls } from './controls.js';
import { byId, el } from './dom.js';
import { renderSystem } from './inspect.js';
import { LivePlot } from './plots.js';
import { SeriesStore } from './series.js';
import { ShipView } from './shipview.js';
import { conversionOf, formatNumber, RAD_TO_DEG, toDisplay } from './units.js';

const DEFAULT_WATCH_LIMIT = 16;
// The component of each kind when the server names none (the experiments' names).
const DEFAULT_ROLES = { ship: 'ship', gear: 'gear', controller: 'rcs', sea: 'sea', sensors: 'sensors' };

const store = new SeriesStore();
const ui = {
  connection: byId('connection'),
  systemSelect: byId('system-select'),
  summary: byId('system-summary'),
  play: byId('btn-play'),
  pause: byId('btn-pause'),
  step: byId('btn-step'),
  reset: byId('btn-reset'),
  speed: byId('speed-select'),
  progress: byId('progress'),
  progressBar: byId('progress-bar'),
  time: byId('readout-time'),
  stop: byId('readout-stop'),
  rtf: byId('readout-rtf'),
  state: byId('readout-state'),
  watch: byId('watch-select'),
  errors: byId('errors'),
  errorsEmpty: byId('errors-empty'),
  events: byId('events'),
  eventsEmpty: byId('events-empty'),
  saveScenario: byId('save-scenario'),
  downloadCsv: byId('download-csv'),
  stopInput: byId('stop-input'),
  replayCommand: byId('replay-command'),
  shipReadout: byId('ship-readout'),
  csvNote: byId('csv-note'),
};

const app = {
  session: null,
  systems: [],
  system: null, // the last `system` message
  variables: new Map(), // "component.variable" -> variable
  roles: { ...DEFAULT_ROLES }, // kind -> component name, from the system message
  deltaName: 'gear.delta', // the ship's rudder angle: what feeds the ship's delta
  state: 'none', // none, paused, playing, done, failed, disconnected
  time: null,
  stop: null,
  watchLimit: DEFAULT_WATCH_LIMIT,
  renderPending: false,
};

const connection = new Connection({
  open: () => setConnection('open', 'connected'),
  close: (event) => {
    setConnection('closed', 'disconnected');
    app.state = 'disconnected';
    updateControls();
    const why = event.reason ? `: ${event.reason}` : '';
    showError(`The connection to the server was closed (code ${event.code}${why}). Reload the page to start a new session.`);
  },
  message: onMessage,
});

function send(msg) {
  if (!connection.send(msg)) showError(`not connected: "${msg.type}" was not sent`);
}

const controls = new Controls(send, showError, store);

const plots = {
  heading: new LivePlot(byId('plot-heading'), store),
  rudder: new LivePlot(byId('plot-rudder'), store),
  residual: new LivePlot(byId('plot-residual'), store),
  watch: new LivePlot(byId('plot-watch'), store),
};
const shipView = new ShipView(byId('ship-view'), store);

// ---- buttons ---------------------------------------------------------------------------

// Loads the chosen system, with the stop time typed in (if any): a new run, no events.
function loadChosen() {
  const name = ui.systemSelect.value;
  if (!name) return;
  const msg = { type: 'load', system: name };
  const typed = ui.stopInput.value.trim();
  if (typed !== '') {
    const stop = Number(typed);
    if (!Number.isFinite(stop) || stop <= 0) {
      showError(`stop time ${typed}: a number of seconds above 0`);
      return;
    }
    msg.stop = stop;
  }
  send(msg);
}
ui.systemSelect.addEventListener('change', loadChosen);
ui.stopInput.addEventListener('change', loadChosen);
ui.play.addEventListener('click', () => send({ type: 'play' }));
ui.pause.addEventListener('click', () => send({ type: 'pause' }));
ui.step.addEventListener('click', () => send({ type: 'step' }));
ui.reset.addEventListener('click', () => send({ type: 'reset' }));
ui.speed.addEventListener('change', () => {
  const v = ui.speed.value;
  send({ type: 'speed', value: v === 'max' ? 'max' : Number(v) });
});
ui.watch.addEventListener('change', onWatchChange);

// A download link without a session or a system would only fetch an error page.
for (const link of [ui.saveScenario, ui.downloadCsv]) {
  link.addEventListener('click', (e) => {
    if (link.getAttribute('aria-disabled') === 'true') e.preventDefault();
  });
}

// ---- messages --------------------------------------------------------------------------

function onMessage(msg) {
  switch (msg.type) {
    case 'hello': return onHello(msg);
    case 'system': return onSystem(msg);
    case 'frame': return onFrame(msg);
    case 'history': return onHistory(msg);
    case 'events': return onEvents(msg);
    case 'scenario': return undefined; // the download link fetches the same from the server
    case 'error': return showError(String(msg.message ?? 'error without a message'));
    default: return showError(`unknown message from the server: ${String(msg.type)}`);
  }
}

function onHello(msg) {
  app.session = msg.session;
  app.systems = Array.isArray(msg.systems) ? msg.systems : [];
  const limits = msg.limits || {};
  if (typeof limits.watched === 'number') app.watchLimit = limits.watched;
  else if (typeof limits.watch === 'number') app.watchLimit = limits.watch;
  const keep = ui.systemSelect.options[0];
  ui.systemSelect.replaceChildren(keep);
  for (const s of app.systems) {
    ui.systemSelect.append(el('option', { value: s.name, title: s.path ?? '' }, [s.name]));
  }
  ui.systemSelect.disabled = false;
  const base = `/api/sessions/${encodeURIComponent(String(app.session))}`;
  ui.saveScenario.href = `${base}/scenario.json`;
  ui.downloadCsv.href = `${base}/results.csv`;
  document.body.dataset.session = 'ready';
  updateControls();
}

function onSystem(msg) {
  app.system = msg;
  app.variables = new Map();
  for (const comp of msg.components || []) {
    for (const v of comp.variables || []) app.variables.set(`${comp.name}.${v.name}`, v);
  }
  app.roles = { ...DEFAULT_ROLES, ...(msg.roles && typeof msg.roles === 'object' ? msg.roles : {}) };
  // The rudder the ship sees: whatever is connected to its delta input.
  const shipDelta = `${app.roles.ship}.delta`;
  const feed = (msg.connections || []).find((c) => c.to === shipDelta);
  app.deltaName = feed ? feed.from : `${app.roles.gear}.delta`;
  app.state = 'paused';
  app.time = typeof msg.start === 'number' ? msg.start : 0;
  app.stop = typeof msg.stop === 'number' ? msg.stop : null;
  if (ui.systemSelect.value !== msg.name) ui.systemSelect.value = msg.name;

  store.clear();
  renderSystem(msg, byId('system-components'), byId('system-connections'), ui.summary);
  configurePlots();
  fillWatchList(msg.recorded || [], Array.isArray(msg.view) ? msg.view : viewNames());
  shipView.configure({ length: msg.length, ship: app.roles.ship, delta: app.deltaName });
  controls.configure(msg, app.roles);
  renderEvents([]);
  document.body.dataset.system = msg.name;
  // The command that replays what is done here; a stop of the page's own needs --stop.
  const stop = ui.stopInput.value.trim() !== '' ? ` --stop ${msg.stop}` : '';
  ui.saveScenario.download = `${msg.name}-scenario.json`;
  ui.downloadCsv.download = `${msg.name}-results.csv`;
  ui.replayCommand.textContent =
    `ship-cosim run <folder>/${msg.name} --scenario ${msg.name}-scenario.json${stop}`;
  updateProgress();
  updateControls();
  scheduleRender();
}

function onFrame(msg) {
  if (msg.samples) store.append(msg.samples);
  if (typeof msg.time === 'number') app.time = msg.time;
  if (typeof msg.stop === 'number') app.stop = msg.stop;
  if (typeof msg.state === 'string') app.state = msg.state;
  app.rtf = msg.rtf;
  app.csvFullAt = typeof msg.csv_full_at === 'number' ? msg.csv_full_at : null;
  // Follow the server's speed unless the user is choosing one right now.
  if (msg.speed !== undefined && document.activeElement !== ui.speed) {
    ui.speed.value = String(msg.speed);
  }
  updateProgress();
  updateControls();
  scheduleRender();
}

function onHistory(msg) {
  store.replace(msg.samples || {});
  scheduleRender();
}

function onEvents(msg) {
  const events = Array.isArray(msg.events) ? msg.events : [];
  renderEvents(events);
  controls.setEvents(events);
}

// ---- panels ----------------------------------------------------------------------------

/** A plot series for a variable the system has: its label and display-unit conversion. */
function seriesFor(name, label, color) {
  const v = app.variables.get(name);
  if (!v) return null;
  const { factor, offset, unit } = conversionOf(v);
  return { name, label, factor, offset, unit, color };
}

// The variables every frame carries (docs/studio.md), when the server does not list them.
function viewNames() {
  const { ship, controller } = app.roles;
  return [`${ship}.north`, `${ship}.east`, `${ship}.psi`, app.deltaName,
    ...['psi_ref', 'psi_d', 'delta_c', 'delta_hat', 'c', 'd'].map((v) => `${controller}.${v}`)];
}

function configurePlots() {
  const { ship, controller: rcs } = app.roles;
  const main = [
    [plots.heading, 'heading (deg)', [
      [`${ship}.psi`, 'ψ ship', '#1f6fb2'],
      [`${rcs}.psi_ref`, 'ψ reference', '#2b8a3e'],
      [`${rcs}.psi_d`, 'ψ desired', '#868e96'],
    ]],
    [plots.rudder, 'rudder (deg)', [
      [`${rcs}.delta_c`, 'δc command', '#d9480f'],
      [app.deltaName, 'δ rudder', '#1f6fb2'],
      [`${rcs}.delta_hat`, 'δ̂ estimate', '#2b8a3e'],
    ]],
    [plots.residual, 'c, d (deg)', [
      [`${rcs}.c`, 'c compensation', '#9c36b5'],
      [`${rcs}.d`, 'd residual', '#e67700'],
    ]],
  ];
  for (const [plot, yLabel, defs] of main) {
    const series = defs.map(([name, label, color]) => seriesFor(name, label, color)).filter(Boolean);
    if (series.length) plot.configure(series, yLabel);
    else plot.hide();
  }
  plots.watch.configure([], '');
}

// The recorded variables the main plots and the ship view do not already show.
function fillWatchList(recorded, view) {
  const shown = new Set(view);
  ui.watch.replaceChildren();
  for (const name of recorded) {
    if (shown.has(name)) continue;
    const v = app.variables.get(name);
    const { unit } = v ? conversionOf(v) : { unit: '' };
    ui.watch.append(el('option', { value: name }, [unit ? `${name} (${unit})` : name]));
  }
  ui.watch.disabled = ui.watch.options.length === 0;
}

function onWatchChange() {
  let picked = Array.from(ui.watch.selectedOptions, (o) => o.value);
  if (picked.length > app.watchLimit) {
    showError(`at most ${app.watchLimit} variables can be watched; the first ${app.watchLimit} are kept`);
    const keep = new Set(picked.slice(0, app.watchLimit));
    for (const o of ui.watch.options) o.selected = keep.has(o.value);
    picked = Array.from(keep);
  }
  send({ type: 'watch', variables: picked });
  const series = picked.map((name) => seriesFor(name, name)).filter(Boolean);
  plots.watch.configure(series, '');
  scheduleRender();
}

function renderEvents(events) {
  const body = ui.events.tBodies[0];
  body.replaceChildren();
  for (const e of events) {
    const name = `${e.model}.${e.variable}`;
    body.append(el('tr', {}, [
      el('td', { className: 'num' }, [typeof e.time === 'number' ? e.time.toFixed(2) : String(e.time)]),
      el('td', { className: 'mono' }, [e.action && e.action !== 'override' ? `${name} (${e.action})` : name]),
      el('td', { className: 'num' }, [showEventValue(name, e.value)]),
    ]));
  }
  ui.events.dataset.count = String(events.length);
  ui.eventsEmpty.hidden = events.length > 0;
}

// An event's value as it was set (SI), and in the display unit where that differs.
function showEventValue(name, value) {
  if (typeof value !== 'number') return String(value);
  const v = app.variables.get(name);
  const conv = v ? conversionOf(v) : { factor: 1, offset: 0, unit: '' };
  const { unit } = conv;
  if (conv.factor !== 1 || conv.offset !== 0) return `${formatNumber(value, 6)} ${v.unit} (${formatNumber(toDisplay(conv, value), 4)} ${unit})`;
  return unit ? `${formatNumber(value, 6)} ${unit}` : formatNumber(value, 6);
}

function showError(text) {
  const item = el('div', { className: 'error' }, [
    el('span', { className: 'error-time' }, [typeof app.time === 'number' ? `t = ${app.time.toFixed(1)} s` : '']),
    el('span', { className: 'error-text' }, [text]),
  ]);
  const dismiss = el('button', { type: 'button', className: 'dismiss', title: 'Dismiss', textContent: '×' });
  dismiss.setAttribute('aria-label', 'Dismiss this message');
  dismiss.dataset.testid = 'dismiss-error';
  dismiss.addEventListener('click', () => {
    item.remove();
    updateErrorCount();
  });
  item.append(dismiss);
  ui.errors.append(item);
  // Keep the area bounded: a server that repeats an error should not grow the page forever.
  while (ui.errors.children.length > 20) ui.errors.firstElementChild.remove();
  updateErrorCount();
}

function updateErrorCount() {
  const n = ui.errors.children.length;
  ui.errors.dataset.count = String(n);
  ui.errorsEmpty.hidden = n > 0;
}

function setConnection(state, text) {
  ui.connection.dataset.state = state;
  ui.connection.textContent = text;
}

function updateProgress() {
  const { time, stop } = app;
  const start = app.system && typeof app.system.start === 'number' ? app.system.start : 0;
  ui.time.textContent = typeof time === 'number' ? `${time.toFixed(1)} s` : '–';
  ui.stop.textContent = typeof stop === 'number' ? `${formatNumber(stop, 6)} s` : '–';
  ui.rtf.textContent = typeof app.rtf === 'number' && app.rtf > 0 ? `×${formatNumber(app.rtf, 3)}` : '–';
  ui.state.textContent = app.state === 'none' ? '–' : app.state;
  // The server stops writing the CSV past its size cap; the download then ends there.
  ui.csvNote.hidden = app.csvFullAt === null || app.csvFullAt === undefined;
  if (!ui.csvNote.hidden) ui.csvNote.textContent = `The results file is full: the CSV ends at t = ${app.csvFullAt} s.`;
  ui.state.dataset.state = app.state;
  ui.progress.dataset.time = typeof time === 'number' ? String(time) : '';
  ui.progress.dataset.stop = typeof stop === 'number' ? String(stop) : '';
  ui.progress.dataset.state = app.state;
  const span = typeof stop === 'number' && stop > start ? stop - start : 0;
  ui.progressBar.value = span > 0 && typeof time === 'number' ? Math.min(1, Math.max(0, (time - start) / span)) : 0;
}

// Only what makes sense now is enabled: Play and Step when paused, Pause while playing,
// Reset once a system is loaded; nothing without a connection.
function updateControls() {
  const s = app.state;
  const loaded = app.system !== null && !['disconnected', 'none', 'empty'].includes(s);
  ui.play.disabled = !(loaded && s === 'paused');
  ui.step.disabled = !(loaded && s === 'paused');
  ui.pause.disabled = !(loaded && s === 'playing');
  ui.reset.disabled = !loaded;
  ui.speed.disabled = !loaded;
  ui.systemSelect.disabled = s === 'disconnected' || app.session === null;
  const downloads = loaded && app.session !== null;
  for (const link of [ui.saveScenario, ui.downloadCsv]) {
    link.setAttribute('aria-disabled', downloads ? 'false' : 'true');
    link.classList.toggle('disabled', !downloads);
  }
  document.body.dataset.state = s;
}

// ---- drawing ---------------------------------------------------------------------------

function scheduleRender() {
  if (app.renderPending) return;
  app.renderPending = true;
  requestAnimationFrame(render);
}

function render() {
  app.renderPending = false;
  for (const p of Object.values(plots)) p.draw();
  shipView.draw();
  controls.refresh();
  updateShipReadout();
}

function updateShipReadout() {
  const { ship } = app.roles;
  const psi = store.last(`${ship}.psi`);
  const delta = store.last(app.deltaName);
  const n = store.last(`${ship}.north`);
  const e = store.last(`${ship}.east`);
  if (typeof psi !== 'number') {
    ui.shipReadout.textContent = '';
    return;
  }
  const heading = ((psi * RAD_TO_DEG) % 360 + 360) % 360;
  const parts = [`heading ${heading.toFixed(1)}°`];
  if (typeof delta === 'number') {
    // Positive is to starboard; a rudder within a twentieth of a degree reads as amidships.
    const d = delta * RAD_TO_DEG;
    const side = d >= 0.05 ? ' starboard' : d <= -0.05 ? ' port' : '';
    parts.push(`rudder ${Math.abs(d).toFixed(1)}°${side}`);
  }
  if (typeof n === 'number' && typeof e === 'number') parts.push(`N ${n.toFixed(0)} m, E ${e.toFixed(0)} m`);
  ui.shipReadout.textContent = parts.join(' · ');
}

updateErrorCount();
updateControls();
connection.open();
