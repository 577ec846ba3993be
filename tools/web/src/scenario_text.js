// The scenario as text: a field's change written into the user's JSON in place, and a readable
// layout when the text has to be written anew (objects one key a line, short arrays on one line,
// as the examples are written).

import { locate } from './jsonpos.js';
import { setPath } from './form.js';

export function format(value, indent = '') {
  if (Array.isArray(value)) {
    if (value.every((v) => v === null || typeof v !== 'object')) {
      const flat = `[${value.map((v) => JSON.stringify(v)).join(', ')}]`;
      if (flat.length <= 100) return flat;
    }
    const inner = indent + '  ';
    return `[\n${value.map((v) => inner + format(v, inner)).join(',\n')}\n${indent}]`;
  }
  if (value && typeof value === 'object') {
    const keys = Object.keys(value);
    if (keys.length === 0) return '{}';
    const inner = indent + '  ';
    return `{\n${keys.map((k) => `${inner}${JSON.stringify(k)}: ${format(value[k], inner)}`).join(',\n')}\n${indent}}`;
  }
  return JSON.stringify(value);
}

/// `text` with the value at `path` set to `value`: the value's own characters replaced when the
/// key is in the text, else the whole text written anew. Throws SyntaxError for malformed text.
export function withValue(text, path, value) {
  const spans = locate(text);
  const span = spans.get(path);
  if (span) return text.slice(0, span.start) + JSON.stringify(value) + text.slice(span.end);
  const obj = JSON.parse(text);
  setPath(obj, path, value);
  return format(obj) + '\n';
}

/// Every `"file"` reference of a scenario: [{path, value}] (meshes, TLE, OEM, AEM).
export function fileReferences(obj, path = '', out = []) {
  if (Array.isArray(obj)) obj.forEach((v, i) => fileReferences(v, `${path}[${i}]`, out));
  else if (obj && typeof obj === 'object') {
    for (const [k, v] of Object.entries(obj)) {
      const p = path ? `${path}.${k}` : k;
      if (k === 'file' && typeof v === 'string') out.push({ path: p, value: v });
      else fileReferences(v, p, out);
    }
  }
  return out;
}
