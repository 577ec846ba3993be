// Both solvers at one instant (the compare process, `umbra compare --json`): per panel the two lit
// fractions, their difference against the ray grid's bound, drawn as a bar whose full width is
// the bound, and the body faces' worst difference.

function cell(row, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  row.append(td);
  return td;
}

const pct = (v) => `${(100 * v).toFixed(3)} %`;

export function showCompare(box, result, onClose) {
  box.replaceChildren();
  const head = document.createElement('div');
  head.className = 'compare-head';
  const title = document.createElement('strong');
  title.textContent = `Ray tracing (${result.samples_per_cell}×${result.samples_per_cell} rays a cell) against contour projection at ${result.time_utc ?? 'the instant'}`;
  const verdict = document.createElement('span');
  verdict.className = result.within_bound ? 'ok' : 'bad';
  verdict.textContent = result.within_bound ? 'within the bound' : 'OUTSIDE the bound';
  const close = document.createElement('button');
  close.textContent = '×';
  close.title = 'Close';
  close.addEventListener('click', onClose);
  const times = document.createElement('span');
  times.className = 'muted';
  times.textContent = `raytrace ${result.raytrace_ms?.toFixed(1)} ms · projection ${result.projection_ms?.toFixed(1)} ms`;
  head.append(title, verdict, times, close);
  box.append(head);

  const table = document.createElement('table');
  const hr = table.createTHead().insertRow();
  for (const h of ['panel', 'ray tracing', 'projection', 'difference', 'bound', '', 'largest cell difference']) cell(hr, h);
  const body = table.createTBody();
  for (const p of result.panels) {
    const row = body.insertRow();
    row.dataset.panel = p.name;
    cell(row, p.name);
    cell(row, pct(p.lit_fraction_raytrace), 'num');
    cell(row, pct(p.lit_fraction_projection), 'num');
    cell(row, `${p.difference >= 0 ? '+' : ''}${(100 * p.difference).toFixed(3)} pp`, 'num');
    cell(row, `±${(100 * p.bound).toFixed(3)} pp`, 'num');
    const barCell = cell(row, '');
    const bar = document.createElement('div');
    bar.className = 'diff-bar';
    const fill = document.createElement('div');
    const share = p.bound > 0 ? Math.min(1, Math.abs(p.difference) / p.bound) : (p.difference === 0 ? 0 : 1);
    fill.className = `diff-fill ${p.within_bound ? 'ok' : 'bad'} ${p.difference < 0 ? 'neg' : 'pos'}`;
    fill.style.width = `${50 * share}%`;
    bar.append(fill);
    bar.title = `${(100 * share).toFixed(0)} % of the bound`;
    barCell.append(bar);
    cell(row, p.max_cell_difference !== undefined ? p.max_cell_difference.toFixed(3) : '–', 'num');
  }
  box.append(table);
  if (Array.isArray(result.faces) && result.faces.length) {
    const worst = result.faces.reduce((a, f) => (Math.abs(f.difference_m2) > Math.abs(a.difference_m2) ? f : a));
    const note = document.createElement('div');
    note.className = 'muted';
    note.textContent = `body faces: ${result.faces.length}, largest difference ${worst.difference_m2.toExponential(2)} m² on ${worst.name} (bound ${worst.bound_m2.toExponential(2)} m²)`;
    box.append(note);
  }
}
