// The browser app (tools/web) in a real browser: Debian's Chromium, headless, driven by
// playwright-core (tools/web's devDependency; no browser is downloaded), against `umbra serve` on
// 127.0.0.1:0 serving the build's app. What a user does, checked by what the page shows:
//   - the page loads with no console error, and draws the default scenario (the panels' cell
//     colours and the bus in the WebGL canvas);
//   - at t = 600 s, with a camera the test places in front of wing_py, a cell the service's
//     snapshot says is in shadow is drawn dark and one it says is lit is drawn lit, at the pixels
//     the test projects them to itself;
//   - a bad key typed into the JSON editor shows the service's message under that key's line,
//     and a bad value in the form at its field;
//   - a short run completes with its progress, draws its curves, and a click on a curve moves the
//     time slider (and the 3D view) there.
// With --screenshot FILE it instead opens the default scenario at t = 600 s, runs it, and writes
// a screenshot of the app (tools/make_doc_pictures.sh: docs/app.png).
//
//   node tests/web/app_test.mjs UMBRA_EXE [--screenshot FILE]
// Exit 0 when every check passed, 1 when one failed, 77 (ctest: skipped) when node_modules or
// Chromium are missing or the build has no app.

import { createRequire } from 'node:module';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import http from 'node:http';
import readline from 'node:readline';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..', '..');
const webDir = path.join(root, 'tools', 'web');
const chromiumPath = process.env.UMBRA_CHROMIUM || '/usr/bin/chromium';
const args = process.argv.slice(2);
const umbra = args[0];
const shotIndex = args.indexOf('--screenshot');
const screenshot = shotIndex >= 0 ? path.resolve(args[shotIndex + 1]) : null;

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(77);
}
if (!umbra) {
  console.error('usage: node tests/web/app_test.mjs UMBRA_EXE [--screenshot FILE]');
  process.exit(2);
}
let chromium;
try {
  ({ chromium } = createRequire(path.join(webDir, 'package.json'))('playwright-core'));
} catch {
  skip('playwright-core is not installed (npm ci in tools/web; tools/setup.sh runs it)');
}
if (!fs.existsSync(chromiumPath)) skip(`${chromiumPath} is not installed (apt-get install chromium)`);
const appDir = process.env.UMBRA_WEB_DIR || path.join(path.dirname(path.dirname(umbra)), 'share', 'umbra', 'web');
if (!fs.existsSync(path.join(appDir, 'index.html'))) skip(`the build has no app in ${appDir} (npm was missing when it was built)`);

// ---- the server ------------------------------------------------------------------------------

const data = fs.mkdtempSync(path.join(os.tmpdir(), 'umbra-web-test-'));
const log = fs.openSync(path.join(data, 'serve.log'), 'a');
// `umbra serve` on a free loopback port: {server, port}.
async function startServer(name, ...extra) {
  const server = spawn(umbra, ['serve', '--listen', '127.0.0.1:0', '--data', path.join(data, name), '--workers', '2', ...extra],
    { stdio: ['ignore', 'pipe', log] });
  const port = await new Promise((resolve, reject) => {
    const lines = readline.createInterface({ input: server.stdout });
    lines.once('line', (line) => {
      const m = /^listening on http:\/\/127\.0\.0\.1:(\d+)$/.exec(line.trim());
      if (m) resolve(Number(m[1]));
      else reject(new Error(`umbra serve did not start: ${line}`));
    });
    server.once('exit', (code) => reject(new Error(`umbra serve exited with ${code}`)));
  });
  return { server, port };
}
async function stopServer(server) {
  if (server.exitCode !== null) return;
  const exited = new Promise((r) => server.once('exit', r));
  server.kill('SIGTERM');
  await exited;
}
const { server, port } = await startServer('data');
const base = `http://127.0.0.1:${port}`;

// A GET with the path sent as written (fetch would resolve its dot segments first).
function rawGet(pathname, headers = {}) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port, path: pathname, headers }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks).toString() }));
    });
    req.on('error', reject);
    req.end();
  });
}

async function post(pathname, body) {
  const r = await fetch(base + pathname, { method: 'POST', body: JSON.stringify(body), headers: { 'Content-Type': 'application/json' } });
  return { status: r.status, json: await r.json() };
}

// ---- checks ------------------------------------------------------------------------------------

let passed = 0;
let failed = 0;
async function check(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    passed++;
    console.log(`ok   ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  } catch (e) {
    failed++;
    console.log(`FAIL ${name}: ${e.stack || e}`);
  }
}
function assert(cond, message) {
  if (!cond) throw new Error(message);
}

const CELL_DARK = [18, 24, 52];   // tools/web/src/view3d.js: lit fraction 0
const CELL_LIT = [80, 160, 255];  // lit fraction 1
const near = (px, rgb, tol) => px.every((v, k) => Math.abs(v - rgb[k]) <= tol);

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run'],
});
const page = await browser.newPage({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 1 });
const consoleErrors = [];
let expectedErrors = 0;  // 400s the test provokes on purpose (the browser logs each failed fetch)
page.on('console', (m) => {
  if (m.type() !== 'error') return;
  if (expectedErrors > 0 && /status of 400/.test(m.text())) return;
  consoleErrors.push(m.text());
});
page.on('pageerror', (e) => consoleErrors.push(`uncaught: ${e.message}`));
page.on('requestfailed', (r) => { if (!/events$/.test(r.url())) consoleErrors.push(`request failed: ${r.url()}`); });
page.setDefaultTimeout(60000);

const ready = () => page.waitForFunction(() => document.body.dataset.state === 'ready');
const atInstant = (t) => page.waitForFunction((t) => document.body.dataset.state === 'ready' && document.body.dataset.instant === String(t), t);

// The canvas read back in the page (the view keeps its drawing buffer): the [r, g, b] at each
// CSS pixel (x, y) of `points`, and how many pixels have each of the test's colours (counted in
// the page: a million pixels do not cross to the test).
function canvasPixels(points) {
  return page.evaluate(({ points, dark, lit }) => {
    const gl = document.querySelector('#view canvas');
    const c = document.createElement('canvas');
    c.width = gl.width;
    c.height = gl.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    const scale = gl.width / gl.clientWidth;
    const img = ctx.getImageData(0, 0, c.width, c.height).data;
    const at = ([x, y]) => {
      const i = 4 * (Math.round(y * scale) * c.width + Math.round(x * scale));
      return [img[i], img[i + 1], img[i + 2]];
    };
    const near = (r, g, b, rgb, tol) => Math.abs(r - rgb[0]) <= tol && Math.abs(g - rgb[1]) <= tol && Math.abs(b - rgb[2]) <= tol;
    const counts = { lit: 0, dark: 0, bus: 0, scale: 0 };
    for (let k = 0; k < img.length; k += 4) {
      const r = img[k], g = img[k + 1], b = img[k + 2];
      if (near(r, g, b, lit, 10)) counts.lit++;
      if (near(r, g, b, dark, 10)) counts.dark++;
      if (r > b + 40 && g > b + 10 && r > 60) counts.bus++;  // the bus's gold
      // On the cells' scale, dark to lit, at any lit fraction.
      const f = Math.min(1, Math.max(0, (b - dark[2]) / (lit[2] - dark[2])));
      if (near(r, g, b, dark.map((d, i) => d + (lit[i] - d) * f), 12)) counts.scale++;
    }
    return { samples: points.map(at), counts };
  }, { points, dark: CELL_DARK, lit: CELL_LIT });
}

// The CSS pixel of a body-frame point for a camera at `eye` looking at `target` with `up`, a
// vertical field of view `fov` (degrees) and a canvas of size [w, h]: the pinhole model, written
// here and not taken from the app, so the app's drawing is checked against the geometry.
function project(p, { eye, target, up, fov }, [w, h]) {
  const sub = (a, b) => a.map((v, k) => v - b[k]);
  const dot = (a, b) => a.reduce((s, v, k) => s + v * b[k], 0);
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const unit = (a) => a.map((v) => v / Math.hypot(...a));
  const f = unit(sub(target, eye));
  const r = unit(cross(f, up));
  const u = cross(r, f);
  const d = sub(p, eye);
  const t = Math.tan((fov * Math.PI) / 360);
  const x = dot(d, r) / (dot(d, f) * t * (w / h));
  const y = dot(d, u) / (dot(d, f) * t);
  return [((x + 1) / 2) * w, ((1 - y) / 2) * h];
}

// A cell deep inside the region where every cell has the lit fraction `value` (all of its
// neighbours within `margin` cells have it too), the nearest such cell to the region's centre.
function deepCell(cells, m, n, value, margin) {
  const candidates = [];
  for (let j = margin; j < n - margin; j++) {
    for (let i = margin; i < m - margin; i++) {
      let all = true;
      for (let dj = -margin; dj <= margin && all; dj++) {
        for (let di = -margin; di <= margin && all; di++) all = cells[(j + dj) * m + i + di] === value;
      }
      if (all) candidates.push([i, j]);
    }
  }
  if (!candidates.length) return null;
  const ci = candidates.reduce((s, c) => s + c[0], 0) / candidates.length;
  const cj = candidates.reduce((s, c) => s + c[1], 0) / candidates.length;
  return candidates.reduce((a, c) => (Math.hypot(c[0] - ci, c[1] - cj) < Math.hypot(a[0] - ci, a[1] - cj) ? c : a));
}

async function setSlider(k) {
  await page.locator('#time').fill(String(k));
}

try {
  if (!screenshot) {
    await check('the service serves the app: types, caching, redirects, no path out of its folder', async () => {
      const moved = await rawGet('/app');
      assert(moved.status === 301 && moved.headers.location === '/app/', `GET /app: ${moved.status} ${moved.headers.location}`);
      const index = await rawGet('/app/');
      assert(index.status === 200 && index.headers['content-type'].startsWith('text/html'), `GET /app/: ${index.status}`);
      assert(index.headers['cache-control'] === 'no-cache' && index.headers.etag, 'index.html is not revalidated');
      assert(!/(src|href)="(https?:)?\/\//.test(index.body), 'the page loads something from another server');
      const again = await rawGet('/app/', { 'If-None-Match': index.headers.etag });
      assert(again.status === 304, `a revalidation: ${again.status}`);
      const script = /src="\.\/(assets\/[^"]+\.js)"/.exec(index.body);
      assert(script, 'index.html names no script');
      const js = await rawGet(`/app/${script[1]}`);
      assert(js.status === 200 && js.headers['content-type'].startsWith('text/javascript'), `the script: ${js.status} ${js.headers['content-type']}`);
      assert(/immutable/.test(js.headers['cache-control']), `the script's caching: ${js.headers['cache-control']}`);
      for (const bad of ['/app/../CMakeCache.txt', '/app/assets/../../CMakeCache.txt', '/app/%2e%2e/CMakeCache.txt',
        '/app/..%2fCMakeCache.txt', '/app/.hidden', '/app//etc/passwd', '/app/assets\\..\\x']) {
        const r = await rawGet(bad);
        assert(r.status === 404 && !r.body.includes('CMAKE'), `${bad}: ${r.status}`);
      }
      const browser = await rawGet('/', { Accept: 'text/html,application/xhtml+xml,*/*;q=0.8' });
      assert(browser.status === 303 && browser.headers.location === '/app/', `GET / as HTML: ${browser.status}`);
      const landing = await rawGet('/', { Accept: '*/*' });
      assert(landing.status === 200 && JSON.parse(landing.body).links.some((l) => l.href.endsWith('/app/')), 'the landing page has no link to the app');
      const scenario = await rawGet('/app/default-scenario.json');
      const printed = execFileSync(umbra, ['scenario', '--print-default']).toString();
      assert(JSON.stringify(JSON.parse(scenario.body)) === JSON.stringify(JSON.parse(printed)), 'not the default scenario');
      const bad = await post('/app/scene', { inputs: { scenario: { ...JSON.parse(printed), step_s: -1 } } });
      assert(bad.status === 400 && /^scenario: step_s: /.test(bad.json.detail), `an invalid scene: ${JSON.stringify(bad.json)}`);
    });
  }
  if (screenshot) {
    await page.goto(`${base}/app/`);
    await ready();
    await setSlider(10);
    await atInstant(600);
    await page.click('#run');
    await page.waitForFunction(() => document.body.dataset.run === 'successful', null, { timeout: 240000 });
    await atInstant(600);
    // Nothing focused or hovered: no caret, focus ring or chart cursor in the picture.
    await page.evaluate(() => document.activeElement?.blur());
    await page.mouse.move(1000, 18);
    await page.waitForTimeout(300);
    await page.screenshot({ path: screenshot });
    console.log(`wrote ${screenshot}`);
  } else {
    await check('the page loads without console errors and draws the default scenario', async () => {
      const r = await page.goto(`${base}/app/`);
      assert(r.status() === 200, `GET /app/: ${r.status()}`);
      await ready();
      assert(consoleErrors.length === 0, `console errors: ${consoleErrors.join(' | ')}`);
      // The default scenario at its epoch: wing_py's root in the bus's shadow, the rest lit.
      const { lit, dark, bus } = (await canvasPixels([])).counts;
      assert(lit > 5000, `only ${lit} pixels of lit cells`);
      assert(dark > 200, `only ${dark} pixels of shadowed cells`);
      assert(bus > 2000, `only ${bus} pixels of the bus's gold`);
      const title = await page.textContent('#status');
      assert(/valid/.test(title), `status: ${title}`);
    });

    await check('at t = 600 s a cell the snapshot says is dark is drawn dark and a lit one lit', async () => {
      const snap = (await post('/processes/snapshot/execution', { inputs: { at: '600', cells: true } })).json;
      const scene = (await post('/app/scene', { inputs: { at: '600' } })).json;
      const wing = snap.panels[0];
      assert(wing.name === 'wing_py' && wing.lit_fraction > 0.5 && wing.lit_fraction < 0.95,
        `the instant has no partial shadow on wing_py: ${wing.lit_fraction}`);
      const [m, n] = wing.cells;
      const darkCell = deepCell(wing.cell_lit_fraction, m, n, 0, 4);
      const litCell = deepCell(wing.cell_lit_fraction, m, n, 1, 4);
      assert(darkCell && litCell, 'no cell deep in the shadow or the light');
      await setSlider(10);
      await atInstant(600);
      const p = scene.panels[0];
      const at = (s, t) => p.origin_m.map((o, k) => o + s * p.u[k] + t * p.v[k]);
      const centre = at(p.length_m / 2, p.width_m / 2);
      const camera = { eye: centre.map((c, k) => c + 4 * p.normal[k]), target: centre, up: p.v, fov: 40 };
      await page.evaluate((c) => window.umbraApp.view.setCamera({ position: c.eye, target: c.target, up: c.up, fov: c.fov }), camera);
      const cellCentre = ([i, j]) => at((i + 0.5) * p.length_m / m, (j + 0.5) * p.width_m / n);
      const size = await page.evaluate(() => { const c = document.querySelector('#view canvas'); return [c.clientWidth, c.clientHeight]; });
      const points = [cellCentre(darkCell), cellCentre(litCell)].map((q) => project(q, camera, size));
      const { samples } = await canvasPixels(points);
      assert(near(samples[0], CELL_DARK, 12), `cell ${darkCell} (lit 0) at ${points[0].map(Math.round)} is ${samples[0]}`);
      assert(near(samples[1], CELL_LIT, 12), `cell ${litCell} (lit 1) at ${points[1].map(Math.round)} is ${samples[1]}`);
      const shown = await page.textContent('#instant [data-panel="wing_py"] .lit-value');
      assert(shown.includes((100 * wing.lit_fraction).toFixed(1)), `the instant panel shows ${shown}`);
    });

    await check('a bad key typed into the editor shows the service\'s message under that key', async () => {
      expectedErrors++;
      const text = await page.inputValue('#json');
      const anchor = text.indexOf('{"name": "wing_py", ') + '{"name": "wing_py", '.length;
      assert(anchor > 20, 'the default scenario has no wing_py');
      await page.focus('#json');
      await page.evaluate((a) => document.querySelector('#json').setSelectionRange(a, a), anchor);
      await page.keyboard.type('"colour": 1, ');
      const edited = await page.inputValue('#json');
      const expected = await post('/app/scene', { inputs: { scenario: JSON.parse(edited) } });
      assert(expected.status === 400 && expected.json.detail.includes("panels[0].colour: unknown key 'colour'"),
        `the service says: ${JSON.stringify(expected.json)}`);
      const message = expected.json.detail.replace(/^scenario: panels\[0\]\.colour: /, '');
      await page.waitForFunction(() => !document.querySelector('#editor-error').hidden);
      const bubble = page.locator('#editor-error');
      const shown = await bubble.textContent();
      assert(shown.includes('panels[0].colour') && shown.includes(message), `the editor shows: ${shown}`);
      const keyLine = edited.slice(0, edited.indexOf('"colour"')).split('\n').length;
      assert(await bubble.getAttribute('data-line') === String(keyLine), `at line ${await bubble.getAttribute('data-line')}, the key is on ${keyLine}`);
      // Under that line on the screen: the line's top is its number times the line height.
      const geo = await page.evaluate((line) => {
        const area = document.querySelector('#json');
        const s = getComputedStyle(area);
        const top = area.getBoundingClientRect().top + parseFloat(s.paddingTop) + (line - 1) * parseFloat(s.lineHeight) - area.scrollTop;
        return { lineTop: top, lineHeight: parseFloat(s.lineHeight), bubbleTop: document.querySelector('#editor-error').getBoundingClientRect().top };
      }, keyLine);
      const below = geo.bubbleTop - geo.lineTop;
      assert(below > 0 && below < 4 * geo.lineHeight, `the message is ${below.toFixed(0)} px from the key's line`);
      assert((await page.textContent('#status')).includes('colour'), 'the status does not name the key');

      // The form: a bad value at a field is shown at that field.
      await page.keyboard.press('Control+Z');
      await page.click('#open-default');
      await ready();
      const field = page.locator('.field[data-path="panels[0].cells[1]"]');
      await field.locator('input').fill('-1');
      await field.locator('input').dispatchEvent('change');
      await page.waitForFunction(() => document.querySelector('.field[data-path="panels[0].cells[1]"]').classList.contains('invalid'));
      const fieldMessage = await field.locator('.field-error').textContent();
      assert(/positive integer/.test(fieldMessage), `the field shows: ${fieldMessage}`);
      const editorMessage = await bubble.textContent();
      assert(editorMessage.includes('panels[0].cells[1]'), `the editor shows: ${editorMessage}`);
      await page.click('#open-default');
      await ready();
      expectedErrors--;
    });

    await check('a short run completes with progress, draws its curves, and a click on a curve moves the time', async () => {
      // 21 steps and coarse cells: the run takes a few seconds.
      const duration = page.locator('.field[data-path="duration_s"] input');
      await duration.fill('1200');
      await duration.dispatchEvent('change');
      for (const k of [0, 1]) {
        const cells = page.locator(`.field[data-path="panels[${k}].cells[0]"] input`);
        await cells.fill('40');
        await cells.dispatchEvent('change');
        await ready();
      }
      await page.waitForFunction(() => /21 steps/.test(document.querySelector('#status').textContent));
      const progress = [];
      await page.exposeFunction('umbraProgress', (v) => progress.push(v));
      await page.evaluate(() => {
        new MutationObserver(() => window.umbraProgress(document.querySelector('#run-message').textContent))
          .observe(document.querySelector('#run-message'), { childList: true, characterData: true, subtree: true });
      });
      await page.click('#run');
      await page.waitForFunction(() => ['successful', 'failed', 'dismissed'].includes(document.body.dataset.run), null, { timeout: 120000 });
      assert(await page.evaluate(() => document.body.dataset.run) === 'successful', `the run ended: ${await page.textContent('#run-message')}`);
      assert(progress.some((p) => /^running: step \d+ of 21/.test(p)) || progress.some((p) => /^running/.test(p)),
        `no progress was shown: ${progress.join(' | ')}`);
      assert(await page.evaluate(() => document.querySelector('#progress').value) === 100, 'the progress bar is not full');
      const charts = await page.locator('.chart').count();
      assert(charts >= 3, `${charts} charts`);
      // The curves are drawn: the first panel's colour is on the lit-fraction chart.
      const drawn = await page.evaluate(() => {
        const c = document.querySelector('.chart[data-chart="Lit fraction"] canvas');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0;
        for (let k = 0; k < d.length; k += 4) if (Math.abs(d[k] - 0x50) < 20 && Math.abs(d[k + 1] - 0xa0) < 20 && d[k + 2] > 220) n++;
        return n;
      });
      assert(drawn > 100, `only ${drawn} pixels of the lit-fraction curve`);
      const links = await page.locator('#downloads a').allTextContents();
      assert(links.includes('timeseries.csv') && links.includes('summary.json'), `downloads: ${links}`);

      // A click at 3/4 of the chart's width: step 15 of 0 ... 20.
      const over = page.locator('.chart[data-chart="Lit fraction"] .u-over');
      const box = await over.boundingBox();
      const before = await page.inputValue('#time');
      await page.mouse.click(box.x + 0.75 * box.width, box.y + box.height / 2);
      await page.waitForFunction((b) => document.querySelector('#time').value !== b, before, { timeout: 10000 }).catch(() => {});
      const k = await page.inputValue('#time');
      assert(k === '15', `the slider is at ${k} (was ${before}) after a click at step 15 of the curve`);
      await atInstant(900);
      const label = await page.textContent('#time-label');
      assert(label.includes('t = 900 s'), `the time label: ${label}`);
    });

    await check('a long run is cancelled from the page', async () => {
      const duration = page.locator('.field[data-path="duration_s"] input');
      await duration.fill('864000');
      await duration.dispatchEvent('change');
      await page.waitForFunction(() => /14401 steps/.test(document.querySelector('#status').textContent));
      await page.click('#run');
      await page.waitForFunction(() => /^running/.test(document.querySelector('#run-message').textContent));
      await page.click('#cancel');
      await page.waitForFunction(() => ['successful', 'failed', 'dismissed'].includes(document.body.dataset.run) &&
        document.querySelector('#run-message').textContent === 'cancelled');
      assert(await page.evaluate(() => document.body.dataset.run) === 'dismissed', 'the job was not dismissed');
      assert(!(await page.isDisabled('#run')), 'Run stays disabled');
      await duration.fill('1200');
      await duration.dispatchEvent('change');
      await page.waitForFunction(() => /21 steps/.test(document.querySelector('#status').textContent));
    });

    await check('both solvers compared at the instant, per panel', async () => {
      await page.click('#compare');
      await page.waitForSelector('#compare-result tr[data-panel="wing_py"]');
      const rows = await page.locator('#compare-result tbody tr').count();
      assert(rows === 2, `${rows} rows`);
      const verdict = await page.textContent('#compare-result .compare-head');
      assert(/within the bound/.test(verdict), verdict);
    });

    await check('an example with a mesh file opens: its files uploaded, its panels drawn', async () => {
      await page.selectOption('#open-example', 'gltf_spacecraft.json');
      await page.waitForFunction(() => /gltf-spacecraft: valid/.test(document.querySelector('#status').textContent));
      await ready();
      const text = await page.inputValue('#json');
      assert(/"file": "upload:[0-9a-f]+"/.test(text) && !text.includes('data/'), 'the files were not uploaded');
      const cells = (await canvasPixels([])).counts.scale;
      assert(cells > 1000, `only ${cells} pixels of cells`);
    });

    await check('with a token the page loads, asks for the token, and works once it is given', async () => {
      const token = 'a-test-token-of-32-characters-ok';
      fs.writeFileSync(path.join(data, 'token'), `${token}\n`);
      const guarded = await startServer('guarded', '--token-file', path.join(data, 'token'));
      const other = await browser.newPage({ viewport: { width: 1440, height: 900 } });
      try {
        await other.goto(`http://127.0.0.1:${guarded.port}/app/`);
        await other.waitForSelector('#token-box:not([hidden])');
        assert(/token/.test(await other.textContent('#status')), 'the status does not ask for the token');
        await other.fill('#token', token);
        await other.dispatchEvent('#token', 'change');
        await other.waitForFunction(() => document.body.dataset.state === 'ready' && /valid/.test(document.querySelector('#status').textContent));
      } finally {
        await other.close();
        await stopServer(guarded.server);
      }
    });

    await check('no console errors over the whole session', async () => {
      assert(consoleErrors.length === 0, consoleErrors.join(' | '));
    });
  }
} finally {
  await browser.close();
  await stopServer(server);
  fs.rmSync(data, { recursive: true, force: true });
}

if (!screenshot) console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
