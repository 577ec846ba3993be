// The calls the app makes to `umbra serve` (docs/service.md), all relative to the page's server:
// OGC API - Processes executions, jobs and their Server-Sent Events, uploads, and the app's scene.
// Errors are RFC 7807 problems; they become ApiError with the service's `detail` text.

const TOKEN_KEY = 'umbra-token';

export class ApiError extends Error {
  constructor(status, detail, problem) {
    super(detail);
    this.status = status;
    this.detail = detail;
    this.problem = problem;
  }
}

// The server root: the page is served at <root>/app/, the API at <root>/.
const root = new URL('..', document.baseURI.replace(/[^/]*$/, ''));

export function url(path) {
  return new URL(path.replace(/^\//, ''), root).toString();
}

let onUnauthorized = () => {};
export function setUnauthorizedHandler(fn) { onUnauthorized = fn; }
export function setToken(token) {
  if (token) sessionStorage.setItem(TOKEN_KEY, token);
  else sessionStorage.removeItem(TOKEN_KEY);
}

function headers(extra = {}) {
  const h = { ...extra };
  const token = sessionStorage.getItem(TOKEN_KEY);
  if (token) h.Authorization = `Bearer ${token}`;
  return h;
}

async function failure(response) {
  let detail = `${response.status} ${response.statusText}`;
  let problem = null;
  try {
    problem = await response.json();
    if (problem && problem.detail) detail = problem.detail;
  } catch { /* not JSON */ }
  if (response.status === 401) onUnauthorized(detail);
  return new ApiError(response.status, detail, problem);
}

export async function request(method, path, { body, json, signal, accept } = {}) {
  const init = { method, headers: headers(accept ? { Accept: accept } : {}), signal };
  if (json !== undefined) {
    init.body = JSON.stringify(json);
    init.headers['Content-Type'] = 'application/json';
  } else if (body !== undefined) {
    init.body = body;
    init.headers['Content-Type'] = 'application/octet-stream';
  }
  let response;
  try {
    response = await fetch(url(path), init);
  } catch (e) {
    if (e.name === 'AbortError') throw e;
    throw new ApiError(0, `the server does not answer (${e.message})`, null);
  }
  if (!response.ok) throw await failure(response);
  return response;
}

export async function getJson(path, opts) { return (await request('GET', path, opts)).json(); }
export async function postJson(path, json, opts = {}) { return (await request('POST', path, { ...opts, json })).json(); }

/// A synchronous process: its raw output (the CLI's JSON).
export function execute(process, inputs, opts) {
  return postJson(`/processes/${process}/execution`, { inputs }, opts);
}

/// The geometry of the 3D view at one instant (tools/serve/src/app_scene.cpp).
export function scene(inputs, opts) { return postJson('/app/scene', { inputs }, opts); }

export async function defaultScenarioText() {
  return (await request('GET', '/app/default-scenario.json')).text();
}

/// Uploads bytes as a file the scenario names as "upload:ID".
export async function upload(name, bytes) {
  const r = await request('POST', `/files?name=${encodeURIComponent(name)}`, { body: bytes });
  return r.json();
}

export async function submitRun(inputs) {
  // A results document of links (OGC 1.0 "document"), which jobFiles reads.
  const r = await request('POST', '/processes/run/execution', { json: { inputs, response: 'document' } });
  return r.json();
}

export function cancelJob(id) { return request('DELETE', `/jobs/${encodeURIComponent(id)}`); }

/// The files a finished job wrote, as [{name, href, type}], from its results document: the
/// "files" output links to the listing of every file (each with its title and link); without it,
/// each output with an href is one file, named by its output id.
export async function jobFiles(id) {
  const doc = await getJson(`/jobs/${encodeURIComponent(id)}/results`);
  const files = [];
  const add = (name, o) => {
    if (o && typeof o.href === 'string') files.push({ name, href: o.href, type: o.type || '' });
  };
  const listing = doc.files && typeof doc.files.href === 'string' ? await getJson(doc.files.href) : null;
  if (Array.isArray(listing)) {
    listing.forEach((f, i) => add(f.title || f.name || `file ${i}`, f));
    return files;
  }
  for (const [name, o] of Object.entries(doc)) {
    if (Array.isArray(o)) o.forEach((f, i) => add(f.title || f.name || `${name}[${i}]`, f));
    else add(name, o);
  }
  return files;
}

export async function jobFile(id, name) {
  return (await request('GET', `/jobs/${encodeURIComponent(id)}/results/${name}`)).text();
}

/// Follows a job's Server-Sent Events (GET /jobs/{id}/events) until the job ends; `onStatus` gets
/// each status document. Read through fetch, not EventSource, so that the token header goes too.
export async function followJob(id, onStatus, signal) {
  const r = await request('GET', `/jobs/${encodeURIComponent(id)}/events`, { signal, accept: 'text/event-stream' });
  const reader = r.body.getReader();
  const decoder = new TextDecoder();
  let buffer = '';
  let last = null;
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, { stream: true });
    let end;
    while ((end = buffer.indexOf('\n\n')) >= 0) {
      const event = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      const data = event.split('\n').filter((l) => l.startsWith('data:')).map((l) => l.slice(5).trimStart()).join('\n');
      if (!data) continue;
      last = JSON.parse(data);
      onStatus(last);
    }
  }
  return last;
}

/// Fetches a URL with the token and hands it to the browser as a download.
export async function download(href, name) {
  const r = await request('GET', new URL(href, root).pathname);
  const blob = await r.blob();
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}
