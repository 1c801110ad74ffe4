// A small element builder, so that the page never goes through innerHTML (the server's
// strings are data, not markup).

/**
 * el('td', {className: 'num', dataset: {x: '1'}}, ['text', childNode])
 * Properties are assigned on the element; `dataset` entries become data-* attributes.
 */
export function el(tag, props = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (key === 'dataset') Object.assign(node.dataset, value);
    else node[key] = value;
  }
  for (const child of children) {
    if (child === null || child === undefined) continue;
    node.append(typeof child === 'string' ? document.createTextNode(child) : child);
  }
  return node;
}

export function byId(id) {
  const node = document.getElementById(id);
  if (!node) throw new Error(`the page has no #${id}`);
  return node;
}
