// The app: a scenario (form + JSON editor, validated by the service, errors at their key), the
// spacecraft in 3D at the instant of the time slider (the service's scene and snapshot), a run as
// a job with its progress and curves, and both solvers compared at one instant. Every number is
// the service's; the page only draws.

import './style.css';
import * as api from './api.js';
import { JsonEditor } from './editor.js';
import { ScenarioForm, craftBase } from './form.js';
import { locate, nearestSpan, splitKeyMessage } from './jsonpos.js';
import { withValue } from './scenario_text.js';
import { exampleNames, openExample, openFiles } from './scenario_files.js';
import { View3D } from './view3d.js';
import { Curves, parseCsv, seriesOf } from './curves.js';
import { showCompare } from './compare.js';
import { showInstant } from './instant.js';

const $ = (id) => document.getElementById(id);
/// Per-cell results are asked for up to this many cells per panel; above, each panel is drawn at
/// its lit fraction (a 4096 x 4096 panel's cells would be a 300 MB answer).
const MAX_CELLS = 1 << 20;

const state = {
  scenario: null,     // the editor's JSON, parsed (null while it does not parse)
  text: '',           // its text
  valid: null,        // the last scenario the service accepted, as sent
  validText: '',
  scene: null,        // the service's scene at the shown instant
  spacecraft: 0,
  spacecraftName: '',
  steps: 1,
  stepS: 60,
  durationS: 0,
  fixedSun: false,
  k: 0,
  snapshot: null,
  run: null,          // {id, status, series, text}
  seq: 0,
};

const editor = new JsonEditor($('editor'));
const form = new ScenarioForm($('form'), (path, value) => {
  try {
    const text = withValue(editor.text, path, value);
    editor.setText(text);
    scenarioChanged(text, 0);
  } catch (e) {
    setStatus(`the JSON does not parse: ${e.message}`, 'error');
  }
});
const view = new View3D($('view'));
$('view-fit').addEventListener('click', () => { view.fit(); view.renderNow(); });
const curves = new Curves($('curves'), (tS, k) => setTime(k, true));

function setStatus(text, kind = '') {
  const s = $('status');
  s.textContent = text;
  s.className = `status ${kind}`;
}

function setBusy(what) {
  document.body.dataset.state = what;
}

// ---- the scenario ---------------------------------------------------------------------------

let editTimer = 0;
editor.onInput((text) => scenarioChanged(text, 400));

function scenarioChanged(text, delay) {
  clearTimeout(editTimer);
  setBusy('editing');
  editTimer = setTimeout(() => validate(text), delay);
}

function craftInputs(extra = {}) {
  const inputs = { scenario: state.valid ?? state.scenario, ...extra };
  if (state.spacecraftName) inputs.spacecraft = state.spacecraftName;
  return inputs;
}

async function validate(text) {
  state.text = text;
  editor.clearError();
  form.clearError();
  let spans;
  try {
    spans = locate(text);
    state.scenario = JSON.parse(text);
  } catch (e) {
    state.scenario = null;
    const at = e.offset ?? 0;
    editor.showError(at, at + 1, 'JSON', e.message);
    editor.reveal();
    setStatus('the JSON does not parse', 'error');
    setBusy('invalid');
    return;
  }
  if (!state.scenario || typeof state.scenario !== 'object' || Array.isArray(state.scenario)) {
    editor.showError(0, 1, 'JSON', 'a scenario is a JSON object { ... }');
    setBusy('invalid');
    return;
  }
  form.update(state.scenario, craftBase(state.scenario, state.spacecraft));
  const seq = ++state.seq;
  setStatus('checking…');
  try {
    const scenario = state.scenario;
    let scene;
    try {
      scene = await api.scene(state.spacecraftName ? { scenario, spacecraft: state.spacecraftName } : { scenario });
    } catch (e) {
      // The spacecraft shown is gone from the edited scenario: show the first.
      if (!(e instanceof api.ApiError) || !e.detail.includes('inputs.spacecraft')) throw e;
      state.spacecraftName = '';
      scene = await api.scene({ scenario });
    }
    if (seq !== state.seq) return;
    state.spacecraft = Math.max(0, scene.spacecraft_names.indexOf(scene.spacecraft));
    accept(scene, text);
  } catch (e) {
    if (seq !== state.seq) return;
    showServiceError(e, spans);
  }
}

function showServiceError(e, spans) {
  if (!(e instanceof api.ApiError) || e.status !== 400) {
    setStatus(e.message, 'error');
    setBusy('error');
    return;
  }
  const detail = e.detail;
  if (detail.startsWith('scenario: ') || detail.startsWith('scenario:')) {
    const { path, message } = splitKeyMessage(detail);
    const found = path !== null ? nearestSpan(spans, path) : null;
    if (found) {
      editor.showError(found.span.keyStart, found.span.end, path, message);
    } else {
      editor.showError(0, 1, path ?? 'scenario', message);
    }
    editor.reveal();
    form.showError(path, message);
    setStatus(`invalid: ${path ? path + ': ' : ''}${message}`, 'error');
  } else {
    setStatus(detail, 'error');
  }
  setBusy('invalid');
}

function accept(scene, text) {
  state.valid = state.scenario;
  state.validText = text;
  state.scene = scene;
  state.steps = scene.steps;
  state.stepS = scene.step_s;
  state.durationS = scene.duration_s;
  state.fixedSun = scene.fixed_sun;
  state.spacecraftName = scene.spacecraft;
  const select = $('spacecraft');
  const names = scene.spacecraft_names;
  if (select.options.length !== names.length || [...select.options].some((o, i) => o.value !== names[i])) {
    select.replaceChildren(...names.map((n) => new Option(n, n)));
  }
  select.value = scene.spacecraft;
  select.disabled = names.length < 2;
  form.update(state.scenario, craftBase(state.scenario, state.spacecraft));
  const slider = $('time');
  slider.max = String(Math.max(0, state.steps - 1));
  state.k = Math.min(state.k, state.steps - 1);
  slider.value = String(state.k);
  slider.disabled = state.steps < 2;
  setStatus(`${scene.scenario}: valid · ${state.steps} step${state.steps === 1 ? '' : 's'} of ${state.stepS} s`, 'ok');
  markRunStale();
  showTime(state.k, 0);
}

$('spacecraft').addEventListener('change', (e) => {
  const names = [...e.target.options].map((o) => o.value);
  state.spacecraft = Math.max(0, names.indexOf(e.target.value));
  state.spacecraftName = e.target.value;
  if (state.run?.csv) curves.show(state.run.series = seriesOf(state.run.csv, state.spacecraftName));
  validate(editor.text);
});

async function load(textPromise, label) {
  setStatus(`opening ${label}…`);
  setBusy('loading');
  try {
    const { text, uploaded } = await textPromise;
    state.spacecraft = 0;
    state.spacecraftName = '';
    state.k = 0;
    editor.setText(text);
    editor.area.scrollTop = 0;
    view.bodyKey = null;
    curves.clear('Run the scenario to draw its curves over the span; click a curve to move the time there.');
    state.run = null;
    $('downloads').replaceChildren();
    $('run-message').textContent = uploaded ? `${uploaded} file${uploaded > 1 ? 's' : ''} uploaded` : '';
    $('progress').value = 0;
    await validate(text);
  } catch (e) {
    setStatus(`${label}: ${e.message}`, 'error');
    setBusy('error');
  }
}

$('open-default').addEventListener('click', () => load(api.defaultScenarioText().then((text) => ({ text, uploaded: 0 })), 'the default scenario'));
for (const name of exampleNames()) $('open-example').append(new Option(name, name));
$('open-example').addEventListener('change', (e) => {
  const name = e.target.value;
  e.target.value = '';
  if (name) load(openExample(name), name);
});
$('open-file').addEventListener('change', (e) => {
  const files = e.target.files;
  if (files.length) load(openFiles(files), files[0].name);
  e.target.value = '';
});
$('save-file').addEventListener('click', () => {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([editor.text], { type: 'application/json' }));
  a.download = `${state.scenario?.name ?? 'scenario'}.json`;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
});

// ---- the instant ----------------------------------------------------------------------------

function tOf(k) { return Math.min(k * state.stepS, state.durationS); }

let timeTimer = 0;
$('time').addEventListener('input', (e) => setTime(Number(e.target.value), false));

/// Moves to step k; `now` skips the debounce (a click on a curve).
function setTime(k, now) {
  state.k = k;
  $('time').value = String(k);
  showTime(k, now ? 0 : 120);
}

function showTime(k, delay) {
  $('time-label').textContent = timeLabel(k);
  curves.mark(tOf(k));
  clearTimeout(timeTimer);
  timeTimer = setTimeout(() => fetchInstant(k), delay);
}

function timeLabel(k) {
  if (state.fixedSun) return 'fixed Sun: one instant';
  return `t = ${tOf(k)} s · step ${k} of ${state.steps - 1}`;
}

let instantSeq = 0;
async function fetchInstant(k) {
  if (!state.valid) return;
  const seq = ++instantSeq;
  const at = state.fixedSun ? {} : { at: String(tOf(k)) };
  const cells = state.scene ? state.scene.panels.every((p) => p.cells[0] * p.cells[1] <= MAX_CELLS) : true;
  $('time-error').hidden = true;
  setBusy('loading');
  try {
    const [scene, snapshot] = await Promise.all([
      api.scene(craftInputs(at)),
      api.execute('snapshot', craftInputs({ ...at, cells })),
    ]);
    if (seq !== instantSeq) return;
    state.scene = scene;
    state.snapshot = snapshot;
    view.setScene(scene, `${state.validText}\u0000${scene.spacecraft}`);
    view.setCells(snapshot);
    view.renderNow();
    if (scene.time_utc) $('time-label').textContent = `${scene.time_utc.replace('T', ' ').replace('.000Z', ' UTC')} · ${timeLabel(k)}`;
    showInstant($('instant'), scene, snapshot, powerAt(k));
    document.body.dataset.instant = String(scene.t_s);
    setBusy('ready');
  } catch (e) {
    if (seq !== instantSeq) return;
    const box = $('time-error');
    box.textContent = e.message;
    box.hidden = false;
    setBusy('error');
  }
}

// The run's power at step k, per panel (the snapshot has no power: the run computes it).
function powerAt(k) {
  const s = state.run?.series;
  if (!s || !s.power || state.run.text !== state.validText) return null;
  const idx = s.ts.findIndex((t) => Math.abs(t - tOf(k)) < 1e-6);
  if (idx < 0) return null;
  return s.power.map((p) => p[idx]);
}

let playing = 0;
$('play').addEventListener('click', () => {
  if (playing) {
    clearInterval(playing);
    playing = 0;
    $('play').textContent = '▶';
    return;
  }
  $('play').textContent = '❚❚';
  playing = setInterval(() => {
    if (document.body.dataset.state === 'loading') return;
    setTime((state.k + 1) % state.steps, true);
  }, 300);
});

// ---- run ------------------------------------------------------------------------------------

let follow = null;
$('run').addEventListener('click', async () => {
  if (!state.valid) return;
  const text = state.validText;
  $('run').disabled = true;
  document.body.dataset.run = 'running';
  $('downloads').replaceChildren();
  $('progress').value = 0;
  $('run-message').textContent = 'submitting…';
  try {
    const job = await api.submitRun({ scenario: state.valid });
    state.run = { id: job.jobID, status: job.status, text };
    $('cancel').disabled = false;
    follow = new AbortController();
    const last = await api.followJob(job.jobID, (s) => {
      $('progress').value = s.progress ?? 0;
      $('run-message').textContent = `${s.status}: ${s.message ?? ''}`;
      state.run.status = s.status;
    }, follow.signal);
    await finished(await untilEnded(job.jobID, last));
  } catch (e) {
    if (e.name !== 'AbortError') $('run-message').textContent = `run: ${e.message}`;
  } finally {
    $('run').disabled = false;
    $('cancel').disabled = true;
    follow = null;
  }
});

// The job's last status: the stream's, or, when the stream ended first (a dropped connection), the
// status asked for once a second until the job has ended.
async function untilEnded(id, last) {
  const ended = (s) => s && ['successful', 'failed', 'dismissed'].includes(s.status);
  while (!ended(last)) {
    await new Promise((r) => setTimeout(r, 1000));
    last = await api.getJson(`/jobs/${encodeURIComponent(id)}`);
    $('progress').value = last.progress ?? 0;
    $('run-message').textContent = `${last.status}: ${last.message ?? ''}`;
  }
  return last;
}

$('cancel').addEventListener('click', async () => {
  if (!state.run) return;
  $('cancel').disabled = true;
  try {
    await api.cancelJob(state.run.id);
    $('run-message').textContent = 'cancelled';
  } catch (e) {
    $('run-message').textContent = `cancel: ${e.message}`;
  }
});

async function finished(status) {
  if (status.status !== 'successful') {
    $('run-message').textContent = status.status === 'dismissed' ? 'cancelled' : `${status.status}: ${status.message}`;
    document.body.dataset.run = status.status;
    return;
  }
  $('progress').value = 100;
  const id = state.run.id;
  const csv = parseCsv(await api.jobFile(id, 'timeseries.csv'));
  state.run.csv = csv;
  state.run.series = seriesOf(csv, state.spacecraftName);
  const n = curves.show(state.run.series);
  curves.mark(tOf(state.k));
  $('run-message').textContent = `done: ${state.run.series.times.length} steps, ${n} charts`;
  document.body.dataset.run = 'successful';
  const files = await api.jobFiles(id);
  const links = $('downloads');
  links.replaceChildren(...files.filter((f) => !f.name.includes('/')).map((f) => {
    const a = document.createElement('a');
    a.href = f.href;
    a.textContent = f.name;
    a.addEventListener('click', (e) => {
      e.preventDefault();
      api.download(f.href, f.name).catch((err) => { $('run-message').textContent = err.message; });
    });
    return a;
  }));
  showTime(state.k, 0);
}

function markRunStale() {
  if (state.run?.series && state.run.text !== state.validText) {
    $('run-message').textContent = 'the scenario changed since this run: run it again for its curves';
  }
}

// ---- compare --------------------------------------------------------------------------------

$('compare').addEventListener('click', async () => {
  if (!state.valid) return;
  const box = $('compare-result');
  box.hidden = false;
  box.textContent = 'comparing the two solvers…';
  try {
    const at = state.fixedSun ? {} : { at: String(tOf(state.k)) };
    const result = await api.execute('compare', craftInputs(at));
    showCompare(box, result, () => { box.hidden = true; });
  } catch (e) {
    box.textContent = `compare: ${e.message}`;
  }
});

// ---- the token ------------------------------------------------------------------------------

api.setUnauthorizedHandler((detail) => {
  $('token-box').hidden = false;
  setStatus(`the server needs its token: ${detail}`, 'error');
  $('token').focus();
});
$('token').addEventListener('change', (e) => {
  api.setToken(e.target.value.trim());
  validate(editor.text);
});

// For the browser test and the console: the view, the state, and moving the time.
window.umbraApp = { view, state, editor, setTime, curves };

load(api.defaultScenarioText().then((text) => ({ text, uploaded: 0 })), 'the default scenario');
