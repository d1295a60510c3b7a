// feedcov test: the figures of the report page's WebAssembly predictor (predictor.wasm)
// against those of the native library in summary.json (feedcov analyze --particles), for
// one particle table. Prints one line per figure and exits 1 if one differs by more than
// 1e-15 relative or prints differently at the report's digits.
// With NATIVE.txt (tests/wasm/native_figures.c: the same interface compiled natively, each
// output as %.17g) every output must be the same double, bit for bit. (summary.json is
// printed by cJSON, which may drop the last bit: hence 1e-15 there.)
// Usage: node figures.mjs PREDICTOR.wasm TABLE.csv SUMMARY.json OMEGA PLANE_RATE MASS SORTER
//        [NATIVE.txt]
// GPL-3.0-or-later.
import { readFileSync } from 'node:fs';

const [wasmPath, tablePath, summaryPath, omega, planeRate, mass, sorter, nativePath] =
  process.argv.slice(2);
const imports = {
  env: { emscripten_notify_memory_growth() {} },
  wasi_snapshot_preview1: {
    proc_exit(c) { throw new Error('exit ' + c); },
    fd_close() { return 0; }, fd_seek() { return 0; }, fd_write() { return 0; }
  }
};
const { instance } = await WebAssembly.instantiate(readFileSync(wasmPath), imports);
const w = instance.exports;
if (w._initialize) w._initialize();

// the table's area, hull_perimeter and weight columns (plain fields: the test tables')
const lines = readFileSync(tablePath, 'utf8').split(/\r?\n/).filter((l) => l && l[0] !== '#');
const head = lines[0].split(',');
const col = (name) => head.indexOf(name);
const ia = col('area'), ip = col('hull_perimeter'), iw = col('weight');
if (ia < 0 || ip < 0) throw new Error(tablePath + ': no area or hull_perimeter column');
const rows = lines.slice(1).map((l) => l.split(','));
const n = rows.length;
const put = (vals) => {
  const p = w.fcw_alloc(n);
  new Float64Array(w.memory.buffer, p, n).set(vals);
  return p;
};
const pa = put(rows.map((r) => Number(r[ia])));
const pp = put(rows.map((r) => Number(r[ip])));
const pw = put(rows.map((r) => (iw >= 0 ? Number(r[iw]) : 1)));
const nout = w.fcw_out_count(), po = w.fcw_alloc(nout);
const st = w.fcw_figures(n, pa, pp, pw, Number(omega), Number(planeRate), 0, Number(mass),
                         Number(sorter), po);
if (st !== 0) throw new Error('fcw_figures: status ' + st);
const out = new Float64Array(w.memory.buffer, po, nout);
const cstr = (p) => {
  const m = new Uint8Array(w.memory.buffer);
  let s = '';
  for (; p && m[p]; p++) s += String.fromCharCode(m[p]);
  return s;
};

const s = JSON.parse(readFileSync(summaryPath, 'utf8'));
// fit.h's FC_FIG_* order; the report's digits (report_html.c) for the printed check
const figs = [['omega_opt', 0, 100, 1], ['rho_free_max', 1, 100, 2], ['rho_stick_max', 2, 100, 2],
  ['rho_stick_at_opt', 3, 100, 2], ['n_free_at_opt', 4, 100, 1], ['n_stick_at_opt', 5, 100, 1],
  ['mean_area_mm2', 10, 1, 2]];
const checks = figs.map(([k, i, sc, d]) => [k, out[i], s[k], sc, d]);
const off = w.fcw_capacity_offset();
const cap = s.capacity.at_opt || {};
let ncap = 0;
for (let i = 0; off + i < nout; i++) {
  const key = cstr(w.fcw_capacity_key(i));
  if (key in cap) { checks.push(['capacity.' + key, out[off + i], cap[key], 1, 4]); ncap++; }
  else if (!isNaN(out[off + i])) checks.push(['capacity.' + key + ' (not in summary)', out[off + i], NaN, 1, 4]);
}
let bad = 0, same = 0, worst = 0;
for (const [k, v, ref, sc, d] of checks) {
  const rel = Math.abs(v - ref) / Math.max(Math.abs(ref), 1e-300);
  const printed = (v * sc).toFixed(d) === (ref * sc).toFixed(d);
  const ok = Number.isFinite(v) && (v === ref || rel <= 1e-15) && printed;
  if (v === ref) same++;
  worst = Math.max(worst, v === ref ? 0 : rel);
  if (!ok) bad++;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${k}: wasm ${v} native ${ref} (relative ${v === ref ? 0 : rel.toExponential(2)})`);
}
if (nativePath) {
  const nat = readFileSync(nativePath, 'utf8').trim().split('\n').map(Number);
  let diff = 0;
  for (let i = 0; i < nout; i++)
    if (!Object.is(nat[i], out[i])) {
      console.log(`FAIL output ${i}: wasm ${out[i]} native ${nat[i]}`);
      diff++;
    }
  if (nat.length !== nout) { console.log(`FAIL: ${nat.length} native outputs, ${nout} wasm`); diff++; }
  console.log(`native interface: ${nout - diff} of ${nout} outputs bit-identical`);
  bad += diff;
}
if (ncap === 0 && Number(planeRate) > 0) { console.log('FAIL: no capacity figure compared'); bad++; }
console.log(`${tablePath}: ${n} particles, ${checks.length} figures, ${same} bit-identical, worst relative ${worst.toExponential(2)}, ${bad} failed`);
process.exit(bad ? 1 : 0);
