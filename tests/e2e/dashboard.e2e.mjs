// End-to-end test of the dashboard in headless Chromium (Debian /usr/bin/chromium driven by
// playwright-core; never a downloaded browser). Starts fake_vehicle_fixture (TEST FIXTURE: scripted
// vehicle on the real VehicleLink) and tunnelfly-ground over loopback DDS, opens the dashboard,
// waits for the entrance, confirms it with the two-step button, sets a speed, checks the acks and
// the map, and saves a screenshot into the build tree.
//   env: TUNNELFLY_BINARY_DIR, TUNNELFLY_SOURCE_DIR, [TUNNELFLY_CHROMIUM], E2E_NODE_MODULES
// Exit 77 (ctest SKIP) only when Chromium is absent.
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';

const chromiumPath = process.env.TUNNELFLY_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`SKIP: no Chromium at ${chromiumPath} (install Debian's chromium package)`);
  process.exit(77);
}
const bin = process.env.TUNNELFLY_BINARY_DIR;
const src = process.env.TUNNELFLY_SOURCE_DIR;
if (!bin || !src) throw new Error('TUNNELFLY_BINARY_DIR and TUNNELFLY_SOURCE_DIR must be set (run via ctest)');
const require = createRequire(path.join(process.env.E2E_NODE_MODULES, 'x.js'));
const { chromium } = require('playwright-core');

const children = [];
const profile = mkdtempSync(path.join(os.tmpdir(), 'tunnelfly-e2e-'));
function cleanup() {
  for (const c of children) if (c.exitCode === null) c.kill('SIGKILL');
  try {
    rmSync(profile, { recursive: true, force: true, maxRetries: 3 });
  } catch (e) {
    console.log(`e2e: could not remove ${profile}: ${e.message}`);
  }
}
process.on('exit', cleanup);

function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer().listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

// Starts a program and resolves with the first stdout line matching `pattern`.
function start(program, args, pattern, env) {
  return new Promise((resolve, reject) => {
    const child = spawn(program, args, { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'inherit'] });
    children.push(child);
    let buffer = '';
    const timer = setTimeout(() => reject(new Error(`${program}: no "${pattern}" within 15 s`)), 15000);
    child.stdout.on('data', (d) => {
      buffer += d.toString();
      const line = buffer.split('\n').find((l) => pattern.test(l));
      if (line) { clearTimeout(timer); resolve(line); }
    });
    child.on('exit', (code) => reject(new Error(`${program} exited with ${code}`)));
  });
}

const step = (text) => console.log(`e2e: ${text}`);
const pageErrors = [];
let currentPage = null;

async function main() {
  const env = { CYCLONEDDS_URI: `file://${src}/deploy/cyclonedds/loopback.xml` };
  const domain = String(1 + (process.pid % 200));
  const vehicleId = `e2e${process.pid}`;
  const port = await freePort();
  await start(path.join(bin, 'tests/integration/fake_vehicle_fixture'),
              ['--vehicle-id', vehicleId, '--domain', domain, '--await-after', '3', '--map-period', '0.1',
               '--tunnel-length', '12'],
              /ready/, env);
  const line = await start(path.join(bin, 'ground/tunnelfly-ground'),
                           ['--http', `127.0.0.1:${port}`, '--vehicle-id', vehicleId, '--domain', domain],
                           /dashboard http:\/\//, env);
  const url = line.match(/(http:\/\/\S+)/)[1];
  step(`ground at ${url}`);

  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1400, height: 900 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = context.pages()[0] || (await context.newPage());
  currentPage = page;
  page.on('pageerror', (e) => pageErrors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });

  await page.goto(url);
  await page.waitForFunction(() => document.getElementById('entrance-status').textContent.includes('localised from'),
                             null, { timeout: 20000 });
  step('entrance shown');
  await page.waitForFunction(() => document.getElementById('mission-state').textContent === 'AWAIT_OPERATOR',
                             null, { timeout: 20000 });
  const confirm = page.locator('#confirm-btn');
  await confirm.waitFor({ state: 'visible' });
  await page.waitForFunction(() => !document.getElementById('confirm-btn').disabled, null, { timeout: 10000 });
  step('confirm enabled');
  const armedAt = Date.now();
  // Real mouse clicks; force skips Playwright's wait for a "stable" element (two animation frames),
  // which on a loaded 2-core machine with software WebGL can exceed the 5 s confirm window.
  await confirm.click({ force: true });  // arm
  if (!(await confirm.getAttribute('class')).includes('armed')) throw new Error('confirm did not arm');
  await confirm.click({ force: true });  // confirm, within the 5 s window
  step(`armed and confirmed in ${Date.now() - armedAt} ms`);
  await page.waitForFunction(() => [...document.querySelectorAll('#command-log li.accepted')]
    .some((li) => li.textContent.includes('confirm_entrance')), null, { timeout: 10000 });
  step('entrance confirmed and acked');

  // The slider is bounded to the vehicle's range: asking for 9 m/s lands on the maximum.
  const max = await page.$eval('#speed-slider', (s) => { s.value = '9'; s.dispatchEvent(new Event('input')); return s.value; });
  if (Number(max) > 2.0) throw new Error(`slider not bounded: ${max}`);
  await page.$eval('#speed-slider', (s) => { s.value = '1.4'; s.dispatchEvent(new Event('input')); });
  await page.click('#speed-send');
  await page.waitForFunction(() => [...document.querySelectorAll('#command-log li.accepted')]
    .some((li) => li.textContent.includes('set_speed')), null, { timeout: 10000 });
  await page.waitForFunction(() => document.getElementById('speed-setpoint').textContent === '1.40',
                             null, { timeout: 10000 });
  step('speed set to 1.4 m/s and acked');
  await page.waitForFunction(() => ['IN_TUNNEL', 'EXIT', 'HOVER'].includes(document.getElementById('mission-state').textContent),
                             null, { timeout: 15000 });
  await page.waitForFunction(() => parseInt(document.getElementById('map-voxels').textContent.replace(/\D+/g, ''), 10) > 5000,
                             null, { timeout: 15000 });
  await page.waitForTimeout(1000);  // let the plots and the view catch up for the picture
  const shot = path.join(bin, 'tests/e2e/dashboard.png');
  await page.screenshot({ path: shot });
  step(`screenshot ${shot}`);
  await context.close();
  if (pageErrors.length) throw new Error(`errors in the page: ${pageErrors.join(' | ')}`);
  console.log('e2e: 1 passed, 0 failed');
}

async function onFailure(e) {
  console.error(`e2e: FAILED: ${e.stack || e}`);
  if (pageErrors.length) console.error(`e2e: page errors: ${pageErrors.join(' | ')}`);
  if (currentPage) {
    const shot = path.join(bin, 'tests/e2e/dashboard-failure.png');
    await currentPage.screenshot({ path: shot }).catch(() => {});
    const log = await currentPage.$eval('#command-log', (l) => l.innerText).catch(() => '?');
    const btn = await currentPage.$eval('#confirm-btn', (b) => `${b.className} disabled=${b.disabled}`).catch(() => '?');
    console.error(`e2e: command log: ${JSON.stringify(log)}; confirm button: ${btn}`);
    console.error(`e2e: failure screenshot ${shot}`);
  }
  cleanup();
  process.exit(1);
}

main().then(() => { cleanup(); process.exit(0); }, onFailure);
