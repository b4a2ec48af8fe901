// The sweep's experiment page in headless Chromium (Debian /usr/bin/chromium driven by
// playwright-core): flies a small reference sweep with the REAL tunnelfly-sweep (3 speeds x 3 tunnel
// seeds + 1 open-air seed each), opens OUT/plots/index.html and checks that the page draws what the
// flights hold: a tunnel and an open-air box per speed and axis, the tunnel-minus-open line per
// axis, a fail-rate bar and a paper marker per speed, and the recommended range. Saves a screenshot
// into the build tree (tests/e2e/sweep_plots.png).
//   env: TUNNELFLY_BINARY_DIR, [TUNNELFLY_CHROMIUM], E2E_NODE_MODULES
// Exit 77 (ctest SKIP) only when Chromium is absent.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const chromiumPath = process.env.TUNNELFLY_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`SKIP: no Chromium at ${chromiumPath} (install Debian's chromium package)`);
  process.exit(77);
}
const bin = process.env.TUNNELFLY_BINARY_DIR;
if (!bin) throw new Error('TUNNELFLY_BINARY_DIR must be set (run via ctest)');
const require = createRequire(path.join(process.env.E2E_NODE_MODULES, 'x.js'));
const { chromium } = require('playwright-core');

const work = mkdtempSync(path.join(os.tmpdir(), 'tunnelfly-plots-'));
process.on('exit', () => rmSync(work, { recursive: true, force: true }));
const out = path.join(work, 'sweep');
execFileSync(path.join(bin, 'vehicle/app/sweep/tunnelfly-sweep'),
  ['--speeds', '0.5,1.0,1.5', '--seeds', '3', '--open-seeds', '1', '--quiet', '--out', out],
  { stdio: ['ignore', 'ignore', 'inherit'] });

function check(condition, what) {
  if (!condition) {
    console.error(`FAIL: ${what}`);
    process.exit(1);
  }
  console.log(`ok: ${what}`);
}

const browser = await chromium.launch({
  executablePath: chromiumPath, headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--no-first-run'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1000, height: 1600 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(pathToFileURL(path.join(out, 'plots/index.html')).href);
  const count = (sel) => page.locator(sel).count();
  check(await count('#rmse g.panel') === 3, 'three RMSE panels (longitudinal, lateral, vertical)');
  check(await count('#rmse g.box.tunnel') === 9, 'a tunnel box per speed and axis (9)');
  check(await count('#rmse g.box.open') === 9, 'an open-air box per speed and axis (9)');
  check(await count('#rmse polyline.diff') === 3, 'a tunnel-minus-open line per axis');
  check(await count('#fail rect.bar') === 3, 'a fail-rate bar per speed');
  check(await count('#fail circle.paper') === 3, "the paper's Table I marker per speed");
  const range = await page.locator('#range').innerText();
  check(/^Recommended range: (\d\.\d - \d\.\d m\/s|none)/.test(range), `range stated: "${range}"`);
  const framed = await count('#rmse rect.selected');
  check(range.includes('none') ? framed === 0 : framed === 3,
        `the range is framed in every RMSE panel exactly when there is one (${framed} frames)`);
  const box = await page.locator('#rmse svg').boundingBox();
  check(box && box.width > 800 && box.height > 600, `the figure is drawn (${box && box.width}x${box && box.height})`);
  check(errors.length === 0, `no page errors (${errors.join('; ')})`);
  const shot = path.join(bin, 'tests/e2e/sweep_plots.png');
  await page.screenshot({ path: shot, fullPage: true });
  console.log(`screenshot ${shot}`);
} finally {
  await browser.close();
}
