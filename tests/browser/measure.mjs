import { chromium } from 'playwright-core';
const b = await chromium.launch({ executablePath: '/usr/lib/chromium/chromium', headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-quic', '--no-first-run', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
const p = await b.newPage({ viewport: { width: 1366, height: 768 } });
p.on('console', (m) => console.log('console', m.type(), m.text()));
p.on('pageerror', (e) => console.log('pageerror', e.message));
await p.goto('http://127.0.0.1:18080/');
await p.waitForSelector('body[data-state="idle"]');
for (let run = 0; run < 1; run++) {
  const t0 = Date.now();
  await p.setInputFiles('#directions-file', '/tmp/disk100k.txt');
  await p.setInputFiles('#mesh-file', '/tmp/disk100k.obj');
  await p.waitForFunction((k) => Number(document.body.dataset.answers) > k && document.body.dataset.state === 'done', run, { timeout: 60000 });
  await p.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  console.log('open to drawn ms', Date.now() - t0, await p.textContent('#mesh-info'), 'server total', await p.textContent('td[data-key="timing_ms.total"]'), 'round trip', await p.textContent('td[data-key="request.round_trip_ms"]'));
}
const uvms = await p.evaluate(() => { const c = document.getElementById('view-uv'); const t = performance.now(); c.dispatchEvent(new KeyboardEvent('keydown', { key: '+' })); return performance.now() - t; });
const d3 = await p.evaluate(() => new Promise((r) => { const c = document.getElementById('view-texture'); requestAnimationFrame(() => { const t = performance.now(); c.dispatchEvent(new KeyboardEvent('keydown', { key: 'ArrowLeft' })); requestAnimationFrame(() => requestAnimationFrame(() => r(performance.now() - t))); }); }));
console.log('uv redraw ms', uvms, '3d turn frame ms', d3);
const t1 = Date.now();
await p.fill('#beta-number', '2'); await p.dispatchEvent('#beta-number', 'change');
await p.waitForFunction(() => document.querySelector('td[data-key="request.beta"]')?.textContent === '2' && document.body.dataset.state === 'done', null, { timeout: 60000 });
console.log('beta change to drawn ms', Date.now() - t1, 'round trip', await p.textContent('td[data-key="request.round_trip_ms"]'), 'server', await p.textContent('td[data-key="timing_ms.total"]'));
await p.waitForTimeout(300);
await p.screenshot({ path: '../../build/browser/dev-100k.png' });
await b.close();
