// feedcov benchmark: report.html's review in headless chromium (puppeteer-core from
// tests/browser): the time of one edit (a particle rejected or restored and every figure of
// the panel computed again by the WebAssembly predictor, drawn), over EDITS edits spread over
// the report's overlays. Prints the predictor's own time and the whole edit's (median, max).
// Usage: node tools/bench_review.mjs REPORT.html [EDITS] [CHROMIUM]   (tools/bench_review.sh)
// GPL-3.0-or-later.
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(here, '../tests/browser/package.json'));
const puppeteer = require('puppeteer-core');
const [report, edits = '40', chromium = '/usr/bin/chromium'] = process.argv.slice(2);
const profile = mkdtempSync(join(tmpdir(), 'fc-bench-review-'));
const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--no-first-run', `--user-data-dir=${profile}`] });
const page = await browser.newPage();
await page.setViewport({ width: 1200, height: 900 });
const t0 = Date.now();
await page.goto('file://' + resolve(report), { waitUntil: 'load' });
await page.waitForFunction('window.fcReview && (window.fcReview.ready || window.fcReview.error)', { timeout: 120000 });
const load = Date.now() - t0;
const r = await page.evaluate(async (m) => {
  const d = JSON.parse(document.getElementById('fc-review-data').textContent);
  const n = d.images.reduce((s, im) => s + im.area.length, 0);
  const compute = [], whole = [];
  for (let e = 0; e < m; e++) {
    const k = e % d.images.length, id = 1 + ((e * 7919) % d.images[k].area.length);
    const t = performance.now();
    compute.push(window.fcReview.toggle(k, id));
    await new Promise((ok) => requestAnimationFrame(() => ok())); // the page drawn
    whole.push(performance.now() - t);
  }
  const med = (v) => v.slice().sort((a, b) => a - b)[Math.floor(v.length / 2)];
  return { images: d.images.length, particles: n, compute_median: med(compute),
    compute_max: Math.max(...compute), edit_median: med(whole), edit_max: Math.max(...whole) };
}, Number(edits));
console.log(`${r.images} images, ${r.particles} particles: page ready in ${load} ms; per edit: ` +
  `predictor ${r.compute_median.toFixed(1)} ms median (${r.compute_max.toFixed(1)} max), ` +
  `edit to next frame ${r.edit_median.toFixed(1)} ms median (${r.edit_max.toFixed(1)} max), ${edits} edits`);
await browser.close();
rmSync(profile, { recursive: true, force: true });
