// The instant beside the 3D view: when it is, the Earth's shadow, and per panel the lit fraction
// (a bar), the Sun's incidence, the hinge angle and, once the scenario has been run, the power.

const fmt = (v, d = 1) => (Number.isFinite(v) ? v.toFixed(d) : '–');

export function showInstant(box, scene, snapshot, power) {
  box.replaceChildren();
  const h = document.createElement('h3');
  h.textContent = scene.spacecraft;
  box.append(h);
  const sun = document.createElement('div');
  const f = scene.sunlit_fraction;
  sun.className = f > 0 ? 'sunlit' : 'eclipse';
  sun.textContent = f >= 1 ? 'in sunlight' : f <= 0 ? 'in eclipse (Earth shadow)' : `penumbra: ${fmt(100 * f)} % of the Sun`;
  box.append(sun);
  if (scene.altitude_m) {
    const alt = document.createElement('div');
    alt.className = 'muted';
    alt.textContent = `${fmt((scene.altitude_m - 6378137) / 1000, 0)} km above the equatorial radius`;
    box.append(alt);
  }
  snapshot.panels.forEach((p, i) => {
    const row = document.createElement('div');
    row.className = 'panel-row';
    row.dataset.panel = p.name;
    const name = document.createElement('div');
    name.className = 'panel-name';
    name.textContent = p.name;
    const value = document.createElement('span');
    value.className = 'lit-value';
    value.textContent = `${fmt(100 * p.lit_fraction)} % lit`;
    name.append(value);
    const bar = document.createElement('div');
    bar.className = 'lit-bar';
    const fill = document.createElement('div');
    fill.style.width = `${Math.max(0, Math.min(100, 100 * p.lit_fraction))}%`;
    bar.append(fill);
    const details = document.createElement('div');
    details.className = 'muted';
    const parts = [`${fmt(p.lit_area_m2, 3)} m² lit`, `incidence ${fmt(p.incidence_deg)}°`];
    if (p.hinge_deg !== undefined) parts.push(`hinge ${fmt(p.hinge_deg)}°`);
    if (power && power[i] !== null && power[i] !== undefined) parts.push(`power ${fmt(power[i])} W (run)`);
    details.textContent = parts.join(' · ');
    row.append(name, bar, details);
    box.append(row);
  });
  if (!power) {
    const note = document.createElement('div');
    note.className = 'muted note';
    note.textContent = 'Power: run the scenario (panels with an electrical layout).';
    box.append(note);
  }
}
