// End-to-end test of the dashboard in headless Chromium (Debian /usr/bin/chromium driven by
// playwright-core; never a downloaded browser) with the REAL vehicle: starts tunnelfly-vehicle
// (straight world, no --auto-confirm, paced to the wall clock) and tunnelfly-ground over loopback
// DDS, opens the dashboard, waits for the entrance, sets 1.0 m/s with the slider (the vehicle starts
// at 0.8; the slider is bounded by the vehicle's advertised 2.5 m/s), confirms the entrance with
// the two-step button, checks the acks,
// follows the flight to HOVER, and saves a screenshot into the build tree
// (tests/e2e/dashboard.png). The speed is set while the vehicle awaits the operator, the one state
// where set_speed is always accepted, so the test does not race the flight.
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

const t0 = Date.now();
const step = (text) => console.log(`e2e: [${((Date.now() - t0) / 1000).toFixed(1)} s] ${text}`);
const pageErrors = [];
let currentPage = null;

async function main() {
  // Secure DDS, as the product runs by default (deploy/cyclonedds/secure.xml).
  const env = {
    CYCLONEDDS_URI: `file://${src}/deploy/cyclonedds/loopback.xml,file://${src}/deploy/cyclonedds/secure.xml`,
    TUNNELFLY_DDS_SECURITY_DIR: path.join(bin, 'dds-security'),
  };
  const domain = String(1 + (process.pid % 200));
  const vehicleId = `e2e${process.pid}`;
  const port = await freePort();
  // The vehicle prints nothing on stdout until its summary: it is started, not waited for.
  const vehicle = spawn(path.join(bin, 'vehicle/app/tunnelfly-vehicle'),
                        ['--world', 'straight', '--speed', '0.8', '--seed', '1', '--realtime',
                         '--vehicle-id', vehicleId, '--param', `transport.link.domain_id=${domain}`,
                         '--param', 'run.mission_time_limit_s=1200'],
                        { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'inherit'] });
  children.push(vehicle);
  let summary = '';
  vehicle.stdout.on('data', (d) => { summary += d.toString(); });
  const vehicleExit = new Promise((resolve) => vehicle.on('exit', (code) => resolve(code)));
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
  const wait = (fn, arg, timeout) => page.waitForFunction(fn, arg, { timeout });
  const page_dataset = (sel) => page.$eval(sel, (e) => ({ ...e.dataset }));
  const logHas = (cls, text) => wait(([c, t]) => [...document.querySelectorAll(`#command-log li.${c}`)]
    .some((li) => li.textContent.includes(t)), [cls, text], 20000);
  await wait(() => document.getElementById('mission-state').textContent === 'AWAIT_OPERATOR', null, 150000);
  await wait(() => document.getElementById('entrance-confidence').textContent !== '-', null, 20000);
  step(`entrance shown: ${await page.$eval('#entrance-status', (e) => e.textContent)}`);
  // The vehicle flies its VIO: the operator sees its health and the evidence behind it.
  await wait(() => /^\d+$/.test(document.getElementById('landmark-obs').textContent) &&
    /^\d+\.\d\d$/.test(document.getElementById('reprojection').textContent), null, 20000);
  const health = await page.$eval('#estimator', (e) => e.textContent);
  if (!/^(ok|degraded: )/.test(health)) throw new Error(`estimator health shown as '${health}'`);
  step(`VIO evidence shown: ${await page.$eval('#landmark-obs', (e) => e.textContent)} landmarks, ` +
    `${await page.$eval('#reprojection', (e) => e.textContent)} px, health '${health}'`);

  // The slider is bounded to the vehicle's range: asking for 9 m/s lands on its maximum, 2.5.
  await wait(() => !document.getElementById('speed-slider').disabled, null, 20000);
  const max = await page.$eval('#speed-slider', (s) => { s.value = '9'; s.dispatchEvent(new Event('input')); return s.value; });
  if (Number(max) !== 2.5) throw new Error(`slider max ${max}, expected the vehicle's 2.5 m/s`);
  const shown = await page.$eval('#speed-max', (e) => e.textContent);
  if (shown !== '2.50') throw new Error(`speed range label shows "${shown}", expected 2.50`);
  await page.$eval('#speed-slider', (s) => { s.value = '1.0'; s.dispatchEvent(new Event('input')); });
  await page.click('#speed-send');
  await logHas('accepted', 'set_speed');
  await wait(() => document.getElementById('speed-setpoint').textContent === '1.00', null, 20000);
  step('speed set from the default 0.8 to 1.0 m/s and acked');

  const confirm = page.locator('#confirm-btn');
  await wait(() => !document.getElementById('confirm-btn').disabled, null, 20000);
  const armedAt = Date.now();
  // Real mouse clicks; force skips Playwright's wait for a "stable" element (two animation frames),
  // which on a loaded 2-core machine with software WebGL can exceed the 5 s confirm window.
  // Arming is the branch that does not send, so "armed" after one click means nothing was sent.
  await confirm.click({ force: true });  // arm
  if (!(await confirm.getAttribute('class')).includes('armed')) throw new Error('confirm did not arm');
  await confirm.click({ force: true });  // confirm, within the 5 s window
  step(`armed and confirmed in ${Date.now() - armedAt} ms`);
  await logHas('accepted', 'approaching the entrance at 1 m/s');
  step('entrance confirmed and acked: approach at 1.0 m/s');

  await wait(() => document.getElementById('mission-state').textContent === 'HOVER', null, 240000);
  step('flight ended in HOVER');
  const events = await page.$eval('#event-log', (l) => l.textContent);
  for (const t of ['-> APPROACH', '-> IN_TUNNEL', '-> EXIT', '-> HOVER']) {
    if (!events.includes(t)) throw new Error(`event log lacks "${t}": ${events}`);
  }
  // The map the page decoded (TFM3 frames, DecompressionStream) is the one the ground holds and
  // sent: equal voxel counts once the hovering vehicle's map settles, and no frame refused.
  await wait(() => {
    const page = document.getElementById('map-voxels').dataset;
    const ground = document.getElementById('map-status').dataset;
    return Number(page.voxels) > 100 && page.voxels === ground.voxels;
  }, null, 30000).catch(async (e) => {
    const [page, ground] = await Promise.all([page_dataset('#map-voxels'), page_dataset('#map-status')]);
    throw new Error(`browser map ${JSON.stringify(page)} never matched the ground's ${JSON.stringify(ground)}: ${e.message}`);
  });
  const mapView = await page.$eval('#map-voxels', (e) => ({ ...e.dataset }));
  if (Number(mapView.badFrames) !== 0) throw new Error(`the page refused ${mapView.badFrames} map frames`);
  step(`map shown: ${mapView.voxels} voxels = the ground's, ${mapView.frames} frames decoded, seq ${mapView.sequence}`);
  const rejected = await page.$$eval('#command-log li.rejected, #command-log li.timeout', (l) => l.map((li) => li.textContent));
  if (rejected.length) throw new Error(`commands not accepted: ${rejected.join(' | ')}`);
  await page.waitForTimeout(1000);  // let the plots and the view catch up for the picture
  const shot = path.join(bin, 'tests/e2e/dashboard.png');
  await page.screenshot({ path: shot });
  step(`screenshot ${shot}`);
  await context.close();
  if (pageErrors.length) throw new Error(`errors in the page: ${pageErrors.join(' | ')}`);
  const code = await Promise.race([vehicleExit, new Promise((r) => setTimeout(() => r('timeout'), 30000))]);
  const result = JSON.parse(summary.trim().split('\n').pop() || '{}');
  step(`vehicle exit ${code}: outcome ${result.outcome}, state ${result.state}, ${result.wall_contacts} wall contacts`);
  if (code !== 0 || result.outcome !== 'success' || result.state !== 'HOVER') {
    throw new Error(`vehicle flight failed: exit ${code}, summary ${summary}`);
  }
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
