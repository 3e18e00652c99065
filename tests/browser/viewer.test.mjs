// viewer.test.mjs -- the web viewer (GET /) in Debian's Chromium, driven
// by playwright-core, against the real daemon started here on an
// ephemeral port. Prints 'ok N - name' / 'not ok N - name' and the
// 'N passed, M failed' line tests/run.sh sums. Screenshots of each stage
// go to $BUILD/browser/.
//
// Properties: the page and its assets load with no console error and no
// failed request; a mesh with its field gives non-blank views whose pixels
// are the checkerboard (3D), the map (UV) and the grid lines; moving the
// β slider (mouse or keys) sends a new request and the β_eff median shown
// follows it; flipped triangles are red in the UV view exactly when the
// document counts flips; a refused mesh shows the problem's own detail and
// code; every control is reachable with Tab, has a name and a visible
// focus; a 3D view turns with the arrow keys.

import { spawn } from 'node:child_process';
import { mkdirSync, readFileSync, existsSync } from 'node:fs';
import { resolve } from 'node:path';
import { chromium } from 'playwright-core';

const ROOT = resolve(new URL('../..', import.meta.url).pathname);
const BUILD = resolve(ROOT, process.env.BUILD || 'build');
const SHOTS = resolve(BUILD, 'browser');
const CHROMIUM = process.env.CHROMIUM
  || ['/usr/lib/chromium/chromium', '/usr/bin/chromium'].find((p) => existsSync(p));
// Headless, as root, on a machine with no network and no GPU: no sandbox
// (root), no background services reaching out, WebGL on SwiftShader (CPU).
const CHROMIUM_FLAGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--disable-quic', '--no-first-run',
  '--disable-default-apps', '--disable-extensions', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];
const EXAMPLE_MESH = resolve(ROOT, 'examples/patch.obj');
const EXAMPLE_DIRS = resolve(ROOT, 'examples/directions.txt');
const CLOSED_MESH = resolve(ROOT, 'tests/data/http_closed.obj');
const WAIT = 20000;
// The page's mesh reader, as the browser gets it: server/viewer/ has no
// package.json saying its .js files are modules, so it is loaded as text.
const { parseMesh } = await import(`data:text/javascript,${encodeURIComponent(
  readFileSync(resolve(ROOT, 'server/viewer/mesh_parse.js'), 'utf8'))}`);

let passed = 0, failed = 0, n = 0;
const log = (s) => process.stdout.write(`${s}\n`);

async function test(name, fn) {
  n++;
  const t0 = Date.now();
  try {
    await fn();
    passed++;
    log(`ok ${n} - ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    failed++;
    log(`not ok ${n} - ${name}\n# ${String(e.stack || e).split('\n').slice(0, 4).join('\n# ')}`);
  }
}

function check(cond, msg) {
  if (!cond) throw new Error(msg);
}

/** Starts build/anisoparamd on an ephemeral port; resolves to {proc, base}. */
function startDaemon() {
  return new Promise((ok, fail) => {
    const proc = spawn(resolve(BUILD, 'anisoparamd'), ['--bind', '127.0.0.1', '--port', '0', '--workers', '2'], { cwd: ROOT });
    let err = '';
    const timer = setTimeout(() => fail(new Error(`daemon did not report a port: ${err}`)), 10000);
    proc.stderr.on('data', (d) => {
      err += d;
      const m = /listening on (http:\/\/[0-9.:]+)/.exec(err);
      if (m) { clearTimeout(timer); ok({ proc, base: m[1] }); }
    });
    proc.on('error', fail);
  });
}

/** Pixel figures of a canvas (WebGL ones keep their drawing buffer). */
function canvasPixels(page, id) {
  return page.evaluate((cid) => {
    const c = document.getElementById(cid);
    const t = document.createElement('canvas');
    t.width = c.width;
    t.height = c.height;
    const g = t.getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, t.width, t.height).data;
    const px = d.length / 4;
    let ink = 0, red = 0, blue = 0, chroma = 0, light = 0, hash = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], gr = d[i + 1], b = d[i + 2];
      const max = Math.max(r, gr, b), min = Math.min(r, gr, b);
      if (Math.abs(r - 251) + Math.abs(gr - 251) + Math.abs(b - 252) > 12) ink++;
      if (r > 170 && gr < 110 && b < 110) red++;
      if (b > 140 && r < 110 && gr < 140) blue++;
      if (max - min > 60 && max < 230) chroma++; // a dark checker square, lit
      if (r > 200 && gr > 200 && max - min < 80) light++;
      hash = (hash * 31 + r * 7 + gr * 3 + b) >>> 0;
    }
    return { w: t.width, h: t.height, ink: ink / px, red, blue: blue / px, chroma: chroma / px, light: light / px, hash };
  }, id);
}

const text = (page, key) => page.locator(`td[data-key="${key}"]`).first().textContent();
const answers = (page) => page.evaluate(() => Number(document.body.dataset.answers));

async function waitAnswer(page, after) {
  await page.waitForFunction((k) => Number(document.body.dataset.answers) > k && document.body.dataset.state === 'done', after, { timeout: WAIT });
}

async function main() {
  mkdirSync(SHOTS, { recursive: true });
  const { proc, base } = await startDaemon();
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_FLAGS });
  const page = await browser.newPage({ viewport: { width: 1366, height: 768 } });
  const problems = [], posts = [];
  let expectRefusals = false;
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    // Chromium reports a 4xx answer to fetch() as a console error; the
    // refused-mesh test expects exactly those from POST /v1/parameterize.
    if (expectRefusals && /status of 4\d\d/.test(m.text()) && m.location().url.endsWith('/v1/parameterize')) return;
    problems.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', (r) => {
    if (r.status() >= 400 && !(expectRefusals && r.url().endsWith('/v1/parameterize'))) problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  page.on('request', (r) => { if (r.method() === 'POST' && r.url().endsWith('/v1/parameterize')) posts.push(r.url()); });
  const shot = (name) => page.screenshot({ path: resolve(SHOTS, `${name}.png`) });

  await test('the viewer reads each mesh format as the daemon does: the same vertices and triangles', async () => {
    const files = ['examples/patch.obj', 'tests/data/api_square.off', 'tests/data/api_square.json', 'tests/data/api_polygons.obj'];
    for (const f of files) {
      const bytes = readFileSync(resolve(ROOT, f));
      const form = new FormData();
      form.append('mesh', new Blob([bytes]), f);
      const doc = await (await fetch(`${base}/v1/parameterize`, { method: 'POST', body: form })).json();
      const m = parseMesh(bytes.toString('utf8'));
      check(doc.mesh && m.nv === doc.mesh.vertices && m.nf === doc.mesh.faces,
        `${f}: viewer ${m.nv} vertices, ${m.nf} triangles; daemon ${JSON.stringify(doc.mesh)}`);
    }
  });

  await test('the page and its assets load with no console error and no failed request', async () => {
    await page.goto(`${base}/`);
    await page.waitForSelector('body[data-state="idle"]', { timeout: WAIT });
    await shot('01-loaded');
    check(problems.length === 0, problems.join('; '));
    check(await page.locator('#p-scheme option').count() >= 6, 'the schemes did not come from the OpenAPI document');
  });

  let before;
  await test('patch.obj with directions.txt gives a checkerboard surface, a UV map and grid lines', async () => {
    await page.setInputFiles('#directions-file', EXAMPLE_DIRS);
    await page.setInputFiles('#mesh-file', EXAMPLE_MESH);
    await page.waitForSelector('body[data-state="done"]', { timeout: WAIT });
    await page.waitForTimeout(200); // one frame for the views
    await shot('02-answer');
    const [tex, uv, grid] = await Promise.all(['view-texture', 'view-uv', 'view-grid'].map((id) => canvasPixels(page, id)));
    check(tex.ink > 0.1 && tex.chroma > 0.03 && tex.light > 0.03, `3D view is not a checkerboard: ${JSON.stringify(tex)}`);
    check(uv.ink > 0.05, `UV view is blank: ${JSON.stringify(uv)}`);
    check(uv.red === 0 && (await text(page, 'validity.flipped')) === '0', 'red in the UV view of a map with no flips');
    check(grid.ink > 0.1 && grid.red > 100 && grid.blue > 0.001, `grid view lacks its red and blue lines: ${JSON.stringify(grid)}`);
    check(Number(await text(page, 'mesh.vertices')) === 299, 'the figures do not show the mesh');
    check(problems.length === 0, problems.join('; '));
  });

  await test('moving the β slider sends a new request and the β_eff median follows', async () => {
    await page.fill('#beta-number', '10');
    await page.dispatchEvent('#beta-number', 'change');
    await page.waitForFunction(() => document.querySelector('td[data-key="beta_eff.median"]')?.textContent === '10', null, { timeout: WAIT });
    before = await text(page, 'beta_eff.median');
    const k = await answers(page), sent = posts.length;
    const box = await page.locator('#beta-range').boundingBox();
    await page.mouse.click(box.x + box.width * 0.72, box.y + box.height / 2); // about β = 300
    await waitAnswer(page, k);
    await shot('03-slider');
    check(posts.length > sent, 'no request after the slider moved');
    // The document echoes the β the daemon received.
    const beta = Number(await text(page, 'request.beta'));
    check(beta > 10 && beta === Number(await page.inputValue('#beta-number')), `β shown ${beta}`);
    const after = await text(page, 'beta_eff.median');
    check(after !== before && Number(after) > Number(before), `β_eff median ${before} -> ${after}`);
    check(Number(after) <= beta * (1 + 1e-9), `median ${after} above β ${beta}`);
  });

  await test('keyboard: Tab reaches the β slider, arrow keys change β and send it', async () => {
    await page.focus('a.skip'); // the page's first stop
    let reached = false;
    for (let i = 0; i < 40 && !reached; i++) {
      await page.keyboard.press('Tab');
      reached = await page.evaluate(() => document.activeElement?.id === 'beta-range');
    }
    check(reached, 'Tab never reached the β slider');
    const outline = await page.evaluate(() => getComputedStyle(document.activeElement).outlineStyle);
    check(outline !== 'none', 'the focused slider shows no outline');
    const pos = Number(await page.inputValue('#beta-range'));
    const beforeKeys = Number(await page.inputValue('#beta-number'));
    const k = await answers(page), sent = posts.length;
    for (let i = 0; i < 4; i++) await page.keyboard.press('ArrowLeft');
    await waitAnswer(page, k);
    await shot('04-keyboard');
    check(Number(await page.inputValue('#beta-range')) === pos - 4, 'four ArrowLeft did not move the slider four steps');
    check(posts.length > sent, 'no request after the keys');
    const shown = Number(await page.inputValue('#beta-number'));
    const got = Number(await text(page, 'request.beta'));
    check(shown === got && got < beforeKeys, `β shown ${shown}, the daemon got ${got}, before ${beforeKeys}`);
  });

  await test('every control is reachable with Tab, has a name and shows its focus', async () => {
    await page.locator('#more summary').click();
    await page.focus('a.skip');
    const seen = new Set(['a.skip']);
    const unnamed = [], invisible = [];
    for (let i = 0; i < 60; i++) {
      await page.keyboard.press('Tab');
      const f = await page.evaluate(() => {
        const e = document.activeElement;
        if (!e || e === document.body) return null;
        const named = !!(e.labels?.length || e.getAttribute('aria-label') || e.getAttribute('aria-labelledby') || e.textContent.trim());
        return { id: e.id || e.tagName, named, outline: getComputedStyle(e).outlineStyle };
      });
      if (!f) continue;
      seen.add(f.id);
      if (!f.named) unnamed.push(f.id);
      if (f.outline === 'none') invisible.push(f.id);
    }
    const controls = await page.evaluate(() => [...document.querySelectorAll('input, select, button, canvas[tabindex], summary')]
      .filter((e) => !e.disabled && e.offsetParent !== null).map((e) => e.id || e.tagName));
    const missed = controls.filter((id) => !seen.has(id));
    check(missed.length === 0, `not reachable with Tab: ${missed.join(', ')}`);
    check(unnamed.length === 0, `no accessible name: ${unnamed.join(', ')}`);
    check(invisible.length === 0, `no visible focus: ${invisible.join(', ')}`);
  });

  await test('a 3D view turns with the arrow keys', async () => {
    await page.focus('#view-texture');
    const a = await canvasPixels(page, 'view-texture');
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('ArrowUp');
    await page.waitForTimeout(150);
    const b = await canvasPixels(page, 'view-texture');
    check(a.hash !== b.hash, 'the picture did not change');
    await page.keyboard.press('0');
  });

  await test('flipped triangles are red in the UV view when the document counts flips', async () => {
    const k = await answers(page);
    await page.selectOption('#p-scheme', 'anisotropic');
    await page.fill('#beta-number', '1000');
    await page.dispatchEvent('#beta-number', 'change');
    await page.waitForFunction(() => document.querySelector('td[data-key="request.beta"]')?.textContent === '1000'
      && document.body.dataset.state === 'done', null, { timeout: WAIT });
    check(await answers(page) > k, 'no new answer');
    await page.waitForTimeout(100);
    await shot('05-flips');
    const flipped = Number(await text(page, 'validity.flipped'));
    const uv = await canvasPixels(page, 'view-uv');
    check(flipped > 0, 'the anisotropic scheme at β = 1000 gave no flips on patch.obj');
    check(uv.red > 20, `${flipped} flips but ${uv.red} red pixels`);
  });

  await test('a refused mesh shows the problem\'s detail and code', async () => {
    expectRefusals = true;
    await page.click('#directions-clear');
    const cases = [
      { name: 'bad.obj', bytes: Buffer.from('v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n') },
      { name: 'closed.obj', bytes: readFileSync(CLOSED_MESH) },
    ];
    for (const c of cases) {
      const form = new FormData();
      form.append('mesh', new Blob([c.bytes]), c.name);
      const direct = await (await fetch(`${base}/v1/parameterize`, { method: 'POST', body: form })).json();
      await page.setInputFiles('#mesh-file', { name: c.name, mimeType: 'text/plain', buffer: c.bytes });
      await page.waitForSelector('body[data-state="error"]', { timeout: WAIT });
      const detail = await page.locator('#error .detail').textContent();
      const code = await page.locator('#error .code').textContent();
      check(await page.locator('#error').isVisible(), 'the error box is hidden');
      check(detail === direct.detail, `page says '${detail}', the daemon '${direct.detail}'`);
      check(code.includes(direct.code) && code.includes(String(direct.status)), `code line '${code}'`);
    }
    await shot('06-error');
    expectRefusals = false;
  });

  await test('no console error, page error or failed request in the whole session', async () => {
    check(problems.length === 0, problems.join('; '));
  });

  await browser.close();
  proc.kill('SIGTERM');
}

const guard = setTimeout(() => {
  log(`not ok ${n + 1} - the browser tests did not finish in 150 s`);
  log(`${passed} passed, ${failed + 1} failed`);
  process.exit(1);
}, 150000);

main().catch((e) => {
  failed++;
  log(`not ok ${n + 1} - setting up: ${e.message}`);
}).finally(() => {
  clearTimeout(guard);
  log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
});
