// Where a scenario comes from: the repository's examples (bundled into the app when it is built,
// with the files they name), or a JSON file from disk with the files it names selected beside it.
// The service never reads a path a scenario names (docs/service.md): each named file is uploaded
// (POST /files) and its "file" key rewritten to the upload's "upload:ID".

import { upload } from './api.js';
import { fileReferences, withValue } from './scenario_text.js';

const exampleTexts = import.meta.glob('../../../examples/*.json', { query: '?raw', import: 'default', eager: true });
const exampleData = import.meta.glob('../../../examples/data/*.{gltf,glb,obj,stl,ply,oem,aem,tle,txt}',
  { query: '?url', import: 'default', eager: true });

export function exampleNames() {
  return Object.keys(exampleTexts).map((k) => k.replace(/^.*\//, '')).sort();
}

const baseName = (path) => path.replace(/^.*[\\/]/, '');

/// `text` with every "file" key replaced by an upload of the file `find(reference)` returns
/// ({name, bytes: Promise<ArrayBuffer>} or null). Throws Error naming what is missing.
async function uploadReferences(text, find) {
  const refs = fileReferences(JSON.parse(text)).filter((r) => !r.value.startsWith('upload:'));
  const missing = refs.filter((r) => !find(r.value)).map((r) => `${r.path} = "${r.value}"`);
  if (missing.length) {
    throw new Error(`select the files the scenario names together with it: ${missing.join(', ')}`);
  }
  const done = new Map();
  for (const r of refs) {
    const file = find(r.value);
    if (!done.has(file.name)) done.set(file.name, (await upload(file.name, await file.bytes())).reference);
    text = withValue(text, r.path, done.get(file.name));
  }
  return { text, uploaded: done.size };
}

export async function openExample(name) {
  const key = Object.keys(exampleTexts).find((k) => baseName(k) === name);
  if (!key) throw new Error(`no example ${name}`);
  return uploadReferences(exampleTexts[key], (ref) => {
    const dataKey = `../../../examples/${ref}`.replace(/\/\.\//g, '/');
    const href = exampleData[dataKey];
    if (!href) return null;
    return { name: baseName(ref), bytes: async () => (await fetch(href)).arrayBuffer() };
  });
}

/// The scenario among `files` (a FileList: one .json and the files it names), uploaded.
export async function openFiles(files) {
  const list = Array.from(files);
  const jsons = list.filter((f) => f.name.toLowerCase().endsWith('.json'));
  if (jsons.length !== 1) throw new Error(`select one scenario .json (and the files it names); got ${jsons.length}`);
  const text = await jsons[0].text();
  try {
    JSON.parse(text);
  } catch (e) {
    return { text, uploaded: 0, name: jsons[0].name };
  }
  const byName = new Map(list.map((f) => [f.name, f]));
  const result = await uploadReferences(text, (ref) => {
    const f = byName.get(baseName(ref));
    return f ? { name: f.name, bytes: () => f.arrayBuffer() } : null;
  });
  return { ...result, name: jsons[0].name };
}
