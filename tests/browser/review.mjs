// feedcov test: report.html's review in a real browser. puppeteer-core drives Debian's
// chromium headless: the page's predictor loads, the pointer over an overlay names a
// particle, clicks reject particles (one is clicked twice: restored), the figures of the
// panel move, "Export edits.json" downloads the edits. Writes OUT/edits.json, OUT/page.json
// (the panel's printed figures, the rejected ids, the ms per edit) and OUT/review.png.
//   node review.mjs edit REPORT.html OUT [CHROMIUM]
// The other direction: a report made with those edits shows them, and its panel's figures
// before any click are the report's own (nothing "moved"):
//   node review.mjs reload REPORT.html OUT [CHROMIUM]
// And the figures analyze --edits computed, at the page's digits, against the page's (and,
// with NATIVE.txt, tests/wasm/native_figures on its table, every output bit for bit):
//   node review.mjs check OUT/page.json SUMMARY.json [NATIVE.txt]
// GPL-3.0-or-later.
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';

const [mode, a1, a2, chromium = '/usr/bin/chromium'] = process.argv.slice(2);
let failures = 0;
const ok = (cond, what) => {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures++;
};

async function open(report, out) {
  const { default: puppeteer } = await import('puppeteer-core');
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', `--user-data-dir=${join(out, 'profile')}`]
  });
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 900 });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => { if (!r.url().startsWith('blob:')) errors.push('request ' + r.url()); });
  await page.goto('file://' + resolve(report), { waitUntil: 'load' });
  await page.waitForFunction('window.fcReview && (window.fcReview.ready || window.fcReview.error)',
    { timeout: 30000 });
  const err = await page.evaluate('window.fcReview.error || ""');
  ok(!err, 'the predictor loads in the page' + (err ? ': ' + err : ''));
  return { browser, page, errors };
}

const panel = (page) => page.evaluate(() => {
  const o = {};
  document.querySelectorAll('#fc-review [data-fig]').forEach((r) => {
    o[r.dataset.fig] = { was: r.querySelector('.was').textContent, now: r.querySelector('.now').textContent,
      moved: r.classList.contains('moved'), scale: Number(r.dataset.scale), digits: Number(r.dataset.digits) };
  });
  return o;
});

// Hovers the middle of particle id's box on overlay k; returns the id the tooltip names.
async function hover(page, k, id) {
  const at = await page.evaluate((k, id) => {
    const cv = document.querySelectorAll('.rvbox canvas')[k];
    cv.scrollIntoView({ block: 'center' });
    const d = JSON.parse(document.getElementById('fc-review-data').textContent).images[k];
    const b = d.bbox.slice(4 * (id - 1), 4 * id), r = cv.getBoundingClientRect();
    return { x: r.left + (b[0] + b[2] / 2) * r.width / d.width, y: r.top + (b[1] + b[3] / 2) * r.height / d.height };
  }, k, id);
  await page.mouse.move(at.x, at.y);
  const tip = await page.evaluate((k) => document.querySelectorAll('.rvtip')[k].textContent, k);
  const m = /#(\d+):/.exec(tip);
  return { id: m ? Number(m[1]) : 0, tip, at };
}

async function edit(report, out) {
  const { browser, page, errors } = await open(report, out);
  const cdp = await page.createCDPSession();
  await cdp.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: resolve(out) });
  const before = await panel(page);
  ok(Object.keys(before).length >= 7, `the panel lists ${Object.keys(before).length} figures`);
  ok(Object.values(before).every((r) => r.was === r.now), 'before an edit the page computes the report\'s figures');
  // reject four particles, then restore the second: three rejected
  const n = await page.evaluate('JSON.parse(document.getElementById("fc-review-data").textContent).images[0].area.length');
  const wanted = [2, Math.floor(n / 3), Math.floor(n / 2), n - 1];
  const clicked = [];
  for (const id of wanted) {
    const h = await hover(page, 0, id);
    ok(h.id > 0 && /area [0-9.]+ mm/.test(h.tip), `hover names particle #${h.id} with its measurements`);
    await page.mouse.click(h.at.x, h.at.y);
    clicked.push(h.id);
  }
  const again = await hover(page, 0, wanted[1]);
  ok(/rejected/.test(again.tip), 'a rejected particle says so');
  await page.mouse.click(again.at.x, again.at.y);
  const rejected = [...new Set(clicked.filter((id) => id !== again.id))].sort((a, b) => a - b);
  // with several photos, one particle of the last one too (its overlay, its place in the table)
  const nimg = await page.evaluate('JSON.parse(document.getElementById("fc-review-data").textContent).images.length');
  let last = [];
  if (nimg > 1) {
    const h = await hover(page, nimg - 1, 1);
    ok(h.id > 0, `hover on the last photo names particle #${h.id}`);
    await page.mouse.click(h.at.x, h.at.y);
    last = [h.id];
  }
  const count = await page.evaluate('document.getElementById("fc-review-count").textContent');
  ok(count.startsWith(rejected.length + last.length + ' '), `the panel counts the rejected: "${count}"`);
  const after = await panel(page);
  ok(Object.values(after).some((r) => r.moved), 'the figures move');
  const ms = [];
  for (let i = 0; i < 5; i++) ms.push(await page.evaluate('window.fcReview.toggle(0, 1)'));
  await page.evaluate('window.fcReview.toggle(0, 1)'); // an even number of toggles: as before
  ok(JSON.stringify(await panel(page)) === JSON.stringify(after), 'toggling a particle twice restores the figures');
  await page.evaluate(() => document.getElementById('fc-review').scrollIntoView());
  await hover(page, 0, rejected[0]);
  await page.screenshot({ path: join(out, 'review.png') });
  await page.click('#fc-review-export');
  const file = join(out, 'edits.json');
  for (let t = 0; t < 100 && !existsSync(file); t++) await new Promise((r) => setTimeout(r, 100));
  ok(existsSync(file), 'Export edits.json downloads the edits');
  const e = existsSync(file) ? JSON.parse(readFileSync(file, 'utf8')) : { images: [] };
  const ids = (e.images[0] ? e.images[0].edits : []).map((x) => x.particle);
  ok(JSON.stringify(ids) === JSON.stringify(rejected), `edits.json rejects ${ids} (clicked: ${rejected})`);
  if (nimg > 1) {
    const l = e.images[1] ? e.images[1].edits.map((x) => x.particle) : [];
    ok(e.images.length === 2 && JSON.stringify(l) === JSON.stringify(last),
       `edits.json has the last photo's edit ${l} (clicked: ${last})`);
  }
  ok(errors.length === 0, 'no page error, no request' + (errors.length ? ': ' + errors[0] : ''));
  // the predictor's doubles behind the printed figures (window.fcReview.state)
  const raw = await page.evaluate(() => {
    const st = window.fcReview.state.figures, d = JSON.parse(document.getElementById('fc-review-data').textContent);
    const o = { n_particles: st.n, out: st.figures };
    for (const [k, i] of Object.entries(d.figure_index)) o[k] = st.figures[i];
    for (const [k, v] of Object.entries(st.capacity)) o['capacity.' + k] = v;
    return o;
  });
  writeFileSync(join(out, 'page.json'), JSON.stringify({ figures: after, raw, rejected, last, ms }, null, 1));
  await browser.close();
}

async function reload(report, out) {
  const { browser, page, errors } = await open(report, out);
  const p = await panel(page);
  const moved = Object.entries(p).filter(([, r]) => r.moved).map(([k]) => k);
  ok(moved.length === 0, 'the edited report\'s own figures are those its page computes' + (moved.length ? ': ' + moved : ''));
  const count = await page.evaluate('document.getElementById("fc-review-count").textContent');
  const e = JSON.parse(readFileSync(join(out, 'page.json'), 'utf8'));
  ok(count.startsWith(e.rejected.length + e.last.length + ' '), `its page starts with the edits: "${count}"`);
  ok(errors.length === 0, 'no page error' + (errors.length ? ': ' + errors[0] : ''));
  await browser.close();
}

function check(pageJson, summaryJson, nativeTxt) {
  const pj = JSON.parse(readFileSync(pageJson, 'utf8')), p = pj.figures;
  const s = JSON.parse(readFileSync(summaryJson, 'utf8'));
  const of = (key) => (key.startsWith('capacity.') ? s.capacity.at_opt[key.slice(9)] : s[key]);
  for (const [key, r] of Object.entries(p)) {
    const text = (of(key) * r.scale).toFixed(r.digits);
    ok(text === r.now, `${key}: page ${r.now}, analyze --edits ${text}`);
  }
  // the doubles: summary.json is printed by cJSON, which may drop the last bit
  let n = 0, same = 0;
  for (const [key, v] of Object.entries(pj.raw)) {
    if (key === 'out') continue;
    const ref = of(key);
    if (ref === undefined) continue;
    n++;
    if (v === ref) same++;
    else ok(Math.abs(v - ref) <= 1e-15 * Math.abs(ref), `${key}: page ${v}, analyze --edits ${ref}`);
  }
  ok(n >= 20, `${n} of the page's doubles compared with summary.json, ${same} equal, the others within 1e-15`);
  // and bit for bit with the predictor's interface run natively on analyze --edits's table
  if (nativeTxt) {
    const nat = readFileSync(nativeTxt, 'utf8').trim().split('\n').map(Number);
    const diff = pj.raw.out.filter((v, i) => !(Object.is(v, nat[i]) || (Number.isNaN(v) && Number.isNaN(nat[i])))).length;
    ok(nat.length === pj.raw.out.length && diff === 0,
       `the page's ${pj.raw.out.length} outputs are those of native_figures on analyze --edits's particles.csv (${diff} differ)`);
  }
}

if (mode === 'edit') await edit(a1, a2);
else if (mode === 'reload') await reload(a1, a2);
else if (mode === 'check') check(a1, a2, process.argv[5]);
else { console.error('usage: review.mjs edit|reload REPORT.html OUT | check PAGE.json SUMMARY.json'); process.exit(2); }
process.exit(failures ? 1 : 0);
