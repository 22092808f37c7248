// SPDX-License-Identifier: Apache-2.0
// The report's browser test (ctest report_browser; docs/report.md): opens a report/index.html from
// file:// in headless Chromium (Debian's /usr/bin/chromium, driven by playwright-core) and checks
//  - no console error, no page error, no failed request;
//  - every <img> has loaded (naturalWidth > 0);
//  - the summary rendered, and the 3D view, where the page has one, drew something (its canvas
//    is not one flat colour);
// then saves a full-page screenshot (and one of the 3D view).
// Usage: node browser_test.mjs REPORT/index.html SCREENSHOT.png [CHROMIUM]
// Exit: 0 pass, 1 fail, 77 chromium absent (ctest SKIP_RETURN_CODE).
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [index, screenshot, executable = process.env.CHROMIUM || '/usr/bin/chromium'] = process.argv.slice(2);
if (!index || !screenshot) {
  console.error('usage: node browser_test.mjs REPORT/index.html SCREENSHOT.png [CHROMIUM]');
  process.exit(2);
}
if (!fs.existsSync(executable)) {
  console.log(`SKIP: no Chromium at ${executable} (tools/setup.sh installs Debian's chromium)`);
  process.exit(77);
}
if (!fs.existsSync(index)) {
  console.error(`FAIL: no report at ${index}`);
  process.exit(1);
}

const failures = [];
const browser = await chromium.launch({
  executablePath: executable,
  headless: true,
  // WebGL without a GPU: SwiftShader, the software renderer Chromium ships.
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--allow-file-access-from-files'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  page.on('console', (msg) => {
    if (msg.type() === 'error') failures.push(`console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => failures.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => failures.push(`request failed: ${req.url()} (${req.failure()?.errorText})`));
  await page.goto(pathToFileURL(path.resolve(index)).href, { waitUntil: 'load' });

  const images = await page.$$eval('img', (imgs) =>
    imgs.map((img) => ({ src: img.getAttribute('src'), ok: img.complete && img.naturalWidth > 0 })));
  if (images.length === 0) failures.push('the page has no image');
  for (const img of images) if (!img.ok) failures.push(`image did not load: ${img.src}`);

  const summary = await page.$eval('#run-summary', (e) => e.textContent).catch(() => '');
  if (!summary.includes('Summary')) failures.push('the run summary did not render (#run-summary)');

  const has3d = (await page.$('#scene3d')) !== null;
  if (has3d) {
    await page.waitForSelector('#scene3d[data-ready="true"]', { timeout: 20000 }).catch(() => {
      failures.push('the 3D view did not become ready (#scene3d[data-ready])');
    });
    const canvas = await page.$('#scene3d canvas');
    if (!canvas) {
      failures.push('the 3D view has no canvas');
    } else {
      const shot = screenshot.replace(/\.png$/, '') + '_3d.png';
      await canvas.screenshot({ path: shot });
      // Not one flat colour: the volume box, frusta, occluder and people were drawn.
      const distinct = await page.$eval('#scene3d canvas', (c) => {
        const gl = c.getContext('webgl2') || c.getContext('webgl');
        const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
        const px = new Uint8Array(w * h * 4);
        gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
        const seen = new Set();
        for (let i = 0; i < px.length; i += 4 * 97) seen.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
        return seen.size;
      });
      if (distinct < 5) failures.push(`the 3D view looks empty (${distinct} distinct colours)`);
      console.log(`3D view: ${distinct} distinct colours sampled; screenshot ${shot}`);
    }
  } else {
    console.log('note: this report has no 3D view (#scene3d absent)');
  }
  fs.mkdirSync(path.dirname(path.resolve(screenshot)), { recursive: true });
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log(`${images.length} images loaded; screenshot ${screenshot}`);
} finally {
  await browser.close();
}
if (failures.length) {
  for (const f of failures) console.error(`FAIL: ${f}`);
  process.exit(1);
}
console.log('PASS');
