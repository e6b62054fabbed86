// Small helpers of the report page: numbers as the page prints them, and elements whose text
// is set through textContent only (strings come from results files and are never parsed as
// HTML).

function formatNumber(v) {
  if (!isFinite(v)) return '—';
  return Math.abs(v) >= 1e-3 && Math.abs(v) < 1e4 ? String(Number(v.toPrecision(3)))
                                                   : v.toExponential(1);
}

function element(tag, attributes, text) {
  const e = document.createElement(tag);
  for (const key in attributes || {}) e.setAttribute(key, attributes[key]);
  if (text !== undefined) e.textContent = text;  // never innerHTML: strings come from results
  return e;
}
