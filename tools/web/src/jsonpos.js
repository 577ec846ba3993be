// Where each value of a JSON text is, by the key path the service's messages use
// (`panels[0].cells[1]`), so that an error is shown at the key it names in the user's own text,
// whatever its layout. A small recursive-descent reader of the text (JSON.parse gives no positions).

/// Map from key path ('' for the root) to {start, end, keyStart}: offsets of the value in `text`
/// and, for an object member, of its key. Throws SyntaxError with an offset for malformed JSON.
export function locate(text) {
  const spans = new Map();
  let i = 0;
  const fail = (what) => {
    const e = new SyntaxError(`${what} at line ${lineOf(text, i) + 1}`);
    e.offset = i;
    throw e;
  };
  const ws = () => { while (i < text.length && ' \t\n\r'.includes(text[i])) i++; };
  const string = () => {
    if (text[i] !== '"') fail('expected a string');
    const start = i++;
    while (i < text.length && text[i] !== '"') i += text[i] === '\\' ? 2 : 1;
    if (i >= text.length) fail('unterminated string');
    i++;
    return JSON.parse(text.slice(start, i));
  };
  const value = (path, keyStart) => {
    ws();
    const start = i;
    const c = text[i];
    if (c === '{') {
      i++;
      ws();
      if (text[i] === '}') i++;
      else {
        for (;;) {
          ws();
          const ks = i;
          const key = string();
          ws();
          if (text[i] !== ':') fail("expected ':'");
          i++;
          value(path ? `${path}.${key}` : key, ks);
          ws();
          if (text[i] === ',') { i++; continue; }
          if (text[i] === '}') { i++; break; }
          fail("expected ',' or '}'");
        }
      }
    } else if (c === '[') {
      i++;
      ws();
      if (text[i] === ']') i++;
      else {
        for (let n = 0; ; n++) {
          value(`${path}[${n}]`, undefined);
          ws();
          if (text[i] === ',') { i++; continue; }
          if (text[i] === ']') { i++; break; }
          fail("expected ',' or ']'");
        }
      }
    } else if (c === '"') {
      string();
    } else {
      const m = /^(-?\d+(\.\d+)?([eE][+-]?\d+)?|true|false|null)/.exec(text.slice(i, i + 64));
      if (!m) fail('unexpected character');
      i += m[0].length;
    }
    spans.set(path, { start, end: i, keyStart: keyStart ?? start });
  };
  value('', undefined);
  ws();
  if (i < text.length) fail('unexpected text after the JSON value');
  return spans;
}

export function lineOf(text, offset) {
  let n = 0;
  for (let k = 0; k < offset && k < text.length; k++) if (text.charCodeAt(k) === 10) n++;
  return n;
}

/// Splits a service message about the scenario into its key path and the rest:
/// "scenario: panels[0].cells[1]: must be a positive integer" -> {path: 'panels[0].cells[1]',
/// message: 'must be a positive integer'}. The path is null when the message names no key.
export function splitKeyMessage(detail) {
  let rest = detail.replace(/^scenario: /, '');
  const m = /^([A-Za-z_][\w]*(?:\[\d+\])*(?:\.[A-Za-z_][\w]*(?:\[\d+\])*)*): ([\s\S]*)$/.exec(rest);
  if (!m) return { path: null, message: rest };
  return { path: m[1], message: m[2] };
}

/// The span of `path` in `spans`, or of its nearest ancestor that the text has (a missing key is
/// shown at the object that lacks it).
export function nearestSpan(spans, path) {
  let p = path;
  for (;;) {
    if (spans.has(p)) return { path: p, span: spans.get(p) };
    if (p === '') return null;
    const cut = Math.max(p.lastIndexOf('.'), p.lastIndexOf('['));
    p = cut < 0 ? '' : p.slice(0, cut);
  }
}
