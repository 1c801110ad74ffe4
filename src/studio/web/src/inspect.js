// The Choose panel's description of the loaded system: each component with its FMU and a
// collapsible table of its variables, and the connections, like `ship-cosim inspect`.

import { el } from './dom.js';
import { displayUnitName, formatNumber } from './units.js';

const COLUMNS = ['variable', 'causality', 'variability', 'type', 'unit', 'display', 'start', 'min', 'max', 'description'];

export function renderSystem(system, componentsBox, connectionsList, summary) {
  componentsBox.replaceChildren();
  connectionsList.replaceChildren();
  const components = Array.isArray(system.components) ? system.components : [];
  const connections = Array.isArray(system.connections) ? system.connections : [];
  let count = 0;

  for (const comp of components) {
    const vars = Array.isArray(comp.variables) ? comp.variables : [];
    count += vars.length;
    const table = el('table', { className: 'variables' }, [
      el('thead', {}, [el('tr', {}, COLUMNS.map((c) => el('th', {}, [c])))]),
      el('tbody', {}, vars.map((v) => el('tr', {}, [
        el('td', { className: 'mono' }, [v.name]),
        el('td', {}, [v.causality ?? '']),
        el('td', {}, [v.variability ?? '']),
        el('td', {}, [v.type ?? '']),
        el('td', {}, [v.unit ?? '']),
        el('td', {}, [displayUnitName(v)]),
        el('td', { className: 'num' }, [showValue(v.start)]),
        el('td', { className: 'num' }, [showValue(v.min)]),
        el('td', { className: 'num' }, [showValue(v.max)]),
        el('td', { className: 'desc' }, [describe(v)]),
      ]))),
    ]);
    const details = el('details', { className: 'component' }, [
      el('summary', {}, [
        el('strong', {}, [comp.name]),
        ` — ${baseName(comp.fmu)} (${vars.length} variables)`,
      ]),
      el('div', { className: 'table-scroll' }, [table]),
    ]);
    details.dataset.component = comp.name;
    componentsBox.append(details);
  }

  for (const c of connections) {
    connectionsList.append(el('li', { className: 'mono' }, [`${c.from} → ${c.to}`]));
  }

  const stop = typeof system.stop === 'number' ? `${system.stop} s` : '?';
  const step = typeof system.step === 'number' ? `, step ${system.step} s` : '';
  summary.textContent = `${system.name}: ${components.length} components, ${connections.length} connections, ${count} variables; ${system.start ?? 0} to ${stop}${step}.`;
}

function showValue(v) {
  if (v === null || v === undefined) return '';
  if (typeof v === 'number') return formatNumber(v, 6);
  return String(v);
}

function describe(v) {
  let text = v.description ?? '';
  if (Array.isArray(v.items) && v.items.length) {
    const items = v.items.map((it, i) => (typeof it === 'object' && it !== null ? `${it.value ?? i + 1} = ${it.name}` : `${i + 1} = ${it}`));
    text = text ? `${text} [${items.join(', ')}]` : items.join(', ');
  }
  return text;
}

// The FMU's file name, not its path on the server's disk.
function baseName(path) {
  if (!path) return '';
  const parts = String(path).split(/[\\/]/);
  return parts[parts.length - 1];
}
