// The form for the keys people change most (time span, orbit, attitude, the panels' cells and
// steering, the solver), beside the JSON editor and bound to the same scenario: a field writes its
// key into the JSON text (in place when the key is there, so the user's layout stays), and a
// service error about a key is shown at its field too. Every other key is edited in the JSON.

const ORBIT_TYPES = ['keplerian', 'tle', 'oem'];
const ATTITUDE_TYPES = ['nadir', 'inertial', 'sun', 'aem'];
const STEERING_TYPES = ['fixed', 'single_axis', 'two_axis'];

/// The object path of the spacecraft whose keys the form edits: '' (one spacecraft at the top),
/// 'spacecraft[i]', or 'constellation.template'.
export function craftBase(scenario, index) {
  if (Array.isArray(scenario?.spacecraft)) return `spacecraft[${Math.min(index, scenario.spacecraft.length - 1)}]`;
  if (scenario?.constellation?.template) return 'constellation.template';
  return '';
}

export function join(base, key) {
  if (!base) return key;
  return key.startsWith('[') ? base + key : `${base}.${key}`;
}

export function getPath(obj, path) {
  let o = obj;
  for (const part of tokens(path)) {
    if (o == null) return undefined;
    o = o[part];
  }
  return o;
}

export function setPath(obj, path, value) {
  const parts = tokens(path);
  let o = obj;
  for (let k = 0; k < parts.length - 1; k++) {
    if (o[parts[k]] == null || typeof o[parts[k]] !== 'object') o[parts[k]] = typeof parts[k + 1] === 'number' ? [] : {};
    o = o[parts[k]];
  }
  o[parts[parts.length - 1]] = value;
}

function tokens(path) {
  const out = [];
  for (const m of path.matchAll(/([^.[\]]+)|\[(\d+)\]/g)) out.push(m[2] !== undefined ? Number(m[2]) : m[1]);
  return out;
}

function fieldsOf(scenario, base) {
  const craft = getPath(scenario, base) ?? scenario;
  const sections = [];
  sections.push({ title: 'Time span', fields: [
    { path: 'epoch', label: 'epoch (UTC)', kind: 'text', placeholder: '2026-03-20T00:00:00Z' },
    { path: 'duration_s', label: 'duration [s]', kind: 'number' },
    { path: 'step_s', label: 'step [s]', kind: 'number' },
  ] });
  const orbitType = craft?.orbit?.type;
  const orbit = [{ path: join(base, 'orbit.type'), label: 'orbit', kind: 'select', options: ORBIT_TYPES }];
  if (orbitType === 'keplerian') {
    for (const [k, label] of [['a_m', 'a [m]'], ['e', 'e'], ['i_deg', 'i [deg]'], ['raan_deg', 'RAAN [deg]'],
      ['argp_deg', 'arg. perigee [deg]'], ['ta_deg', 'true anomaly [deg]']]) {
      orbit.push({ path: join(base, `orbit.${k}`), label, kind: 'number' });
    }
    orbit.push({ path: join(base, 'orbit.j2'), label: 'J2', kind: 'bool' });
  }
  if (base !== 'constellation.template' && (craft?.orbit || scenario?.sun?.model !== 'fixed')) {
    sections.push({ title: 'Orbit', fields: orbit });
  }
  sections.push({ title: 'Attitude', fields: [
    { path: join(base, 'attitude.type'), label: 'attitude', kind: 'select', options: ATTITUDE_TYPES },
  ] });
  const panels = Array.isArray(craft?.panels) ? craft.panels : [];
  panels.forEach((p, i) => {
    const pb = join(base, `panels[${i}]`);
    sections.push({ title: `Panel ${p?.name ?? i}`, fields: [
      { path: `${pb}.cells[0]`, label: 'cells along u', kind: 'int' },
      { path: `${pb}.cells[1]`, label: 'cells along v', kind: 'int' },
      { path: `${pb}.steering.type`, label: 'steering', kind: 'select', options: STEERING_TYPES, fallback: 'fixed' },
    ] });
  });
  sections.push({ title: 'Solver', fields: [
    { path: 'solver.method', label: 'method', kind: 'select', options: ['raytrace', 'projection'] },
    { path: 'solver.samples_per_cell', label: 'rays per cell (k × k)', kind: 'int', placeholder: '1' },
    { path: 'solver.sun_disk', label: 'solar disk', kind: 'bool' },
  ] });
  return sections;
}

export class ScenarioForm {
  /// `onChange(path, value)` is called when a field is edited.
  constructor(root, onChange) {
    this.root = root;
    this.onChange = onChange;
    this.inputs = new Map();
    this.shape = '';
  }

  /// Shows `scenario` (the parsed JSON); `base` is the spacecraft's path (craftBase).
  update(scenario, base) {
    const sections = fieldsOf(scenario, base);
    const shape = JSON.stringify(sections.map((s) => [s.title, s.fields.map((f) => f.path)]));
    if (shape !== this.shape) this.render(sections);
    this.shape = shape;
    for (const [path, { input, field }] of this.inputs) {
      if (document.activeElement === input) continue;
      const v = getPath(scenario, path);
      if (field.kind === 'bool') input.checked = v === true;
      else if (field.kind === 'select') input.value = v ?? field.fallback ?? '';
      else input.value = v ?? '';
    }
  }

  render(sections) {
    this.inputs.clear();
    this.root.replaceChildren();
    for (const s of sections) {
      const box = document.createElement('fieldset');
      const legend = document.createElement('legend');
      legend.textContent = s.title;
      box.append(legend);
      for (const f of s.fields) {
        const row = document.createElement('label');
        row.className = 'field';
        row.dataset.path = f.path;
        const name = document.createElement('span');
        name.textContent = f.label;
        let input;
        if (f.kind === 'select') {
          input = document.createElement('select');
          for (const o of f.options) input.append(new Option(o, o));
        } else {
          input = document.createElement('input');
          input.type = f.kind === 'bool' ? 'checkbox' : f.kind === 'text' ? 'text' : 'number';
          if (f.kind === 'int') input.step = '1';
          if (f.kind === 'number') input.step = 'any';
          if (f.placeholder) input.placeholder = f.placeholder;
        }
        input.name = f.path;
        const message = document.createElement('span');
        message.className = 'field-error';
        message.hidden = true;
        row.append(name, input, message);
        box.append(row);
        input.addEventListener('change', () => {
          let v;
          if (f.kind === 'bool') v = input.checked;
          else if (f.kind === 'int' || f.kind === 'number') {
            if (input.value.trim() === '') return;
            v = Number(input.value);
          } else v = input.value;
          this.onChange(f.path, v);
        });
        this.inputs.set(f.path, { input, field: f, row, message });
      }
      this.root.append(box);
    }
  }

  /// Marks the field of `path`, or of its nearest ancestor that has one; false when none has.
  showError(path, message) {
    this.clearError();
    if (!path) return false;
    let p = path;
    while (p) {
      const entry = this.inputs.get(p);
      if (entry) {
        entry.row.classList.add('invalid');
        entry.message.textContent = message;
        entry.message.hidden = false;
        entry.row.scrollIntoView({ block: 'nearest' });
        return true;
      }
      const cut = Math.max(p.lastIndexOf('.'), p.lastIndexOf('['));
      p = cut < 0 ? '' : p.slice(0, cut);
    }
    return false;
  }

  clearError() {
    for (const { row, message } of this.inputs.values()) {
      row.classList.remove('invalid');
      message.hidden = true;
    }
  }
}
