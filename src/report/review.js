/* feedcov report: the review of the segmentation in report.html. Hovering an overlay shows
 * the particle under the pointer, a click rejects or restores it, and the figures are
 * computed again after each edit by feedcov's own predictor compiled to WebAssembly
 * (src/wasm/predictor.c, embedded base64 in the page): the same code and the same particles,
 * in the same order, as `feedcov analyze --edits`, so the figures shown are those it
 * computes. "Export edits.json" saves the edits (docs/cli.md). No network, no storage.
 * GPL-3.0-or-later. */
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('fc-review-data').textContent);
  var panel = document.getElementById('fc-review');
  var rows = panel.querySelectorAll('[data-fig]');
  var count = document.getElementById('fc-review-count');
  var note = document.getElementById('fc-review-note');
  var wasm = null; /* the module's exports */
  var rejected = data.images.map(function (im) { return new Set(im.rejected); });
  var state = { ms: NaN, figures: null, message: '' };

  function bytesOf(b64) {
    var s = atob(b64), b = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) b[i] = s.charCodeAt(i);
    return b;
  }

  /* The imports of a standalone emscripten module: nothing is printed, nothing exits. */
  var imports = {
    env: { emscripten_notify_memory_growth: function () {} },
    wasi_snapshot_preview1: {
      proc_exit: function (c) { throw new Error('predictor exited (' + c + ')'); },
      fd_close: function () { return 0; },
      fd_seek: function () { return 0; },
      fd_write: function () { return 0; }
    }
  };

  function cString(ptr) {
    var m = new Uint8Array(wasm.memory.buffer), s = '';
    for (; ptr && m[ptr]; ptr++) s += String.fromCharCode(m[ptr]);
    return s;
  }

  /* The kept particles' columns, in the order of particles.csv (image, then id). */
  function keptColumns() {
    var n = 0, k, i;
    for (k = 0; k < data.images.length; k++)
      n += data.images[k].area.length - rejected[k].size;
    var a = new Float64Array(n), p = new Float64Array(n), w = new Float64Array(n), j = 0;
    for (k = 0; k < data.images.length; k++) {
      var im = data.images[k];
      for (i = 0; i < im.area.length; i++) {
        if (rejected[k].has(i + 1)) continue;
        a[j] = im.area[i]; p[j] = im.perim[i]; w[j] = im.weight[i]; j++;
      }
    }
    return { n: n, area: a, perim: p, weight: w };
  }

  /* fcw_figures over the kept particles: {figures: [...], capacity: {key: value}} or an
   * error message. */
  function compute() {
    var c = keptColumns();
    if (c.n === 0) return { message: 'every particle is rejected' };
    var nout = wasm.fcw_out_count(), capOff = wasm.fcw_capacity_offset();
    var pa = wasm.fcw_alloc(c.n), pp = wasm.fcw_alloc(c.n), pw = wasm.fcw_alloc(c.n);
    var po = wasm.fcw_alloc(nout);
    try {
      if (!pa || !pp || !pw || !po) return { message: 'out of memory' };
      new Float64Array(wasm.memory.buffer, pa, c.n).set(c.area);
      new Float64Array(wasm.memory.buffer, pp, c.n).set(c.perim);
      new Float64Array(wasm.memory.buffer, pw, c.n).set(c.weight);
      var f = data.feeder;
      var st = wasm.fcw_figures(c.n, pa, pp, pw, data.omega, f.plane_rate, f.density, f.mass,
                                f.sorter, po);
      if (st !== 0) return { message: cString(wasm.fcw_message()) };
      var out = Array.from(new Float64Array(wasm.memory.buffer, po, nout));
      var cap = {};
      for (var i = 0; capOff + i < nout; i++) {
        var key = cString(wasm.fcw_capacity_key(i));
        if (key && !isNaN(out[capOff + i])) cap[key] = out[capOff + i];
      }
      return { n: c.n, figures: out, capacity: cap };
    } finally {
      wasm.fcw_free(pa); wasm.fcw_free(pp); wasm.fcw_free(pw); wasm.fcw_free(po);
    }
  }

  /* A figure by its summary.json key, from the predictor's output. */
  function value(r, key) {
    if (key === 'n_particles') return r.n;
    var at = data.figure_index[key];
    if (at !== undefined) return r.figures[at];
    if (key.indexOf('capacity.') === 0) return r.capacity[key.slice(9)];
    return NaN;
  }

  /* The figures computed again; the overlay of image k drawn again (undefined: all). */
  function update(k) {
    var t0 = performance.now();
    var r = compute();
    state.ms = performance.now() - t0;
    var edits = 0;
    rejected.forEach(function (s) { edits += s.size; });
    count.textContent = edits + (edits === 1 ? ' particle' : ' particles') + ' rejected';
    state.message = r.message || '';
    state.figures = r.figures ? r : null;
    note.textContent = r.message ? 'No figures: ' + r.message : '';
    for (var i = 0; i < rows.length; i++) {
      var el = rows[i], v = r.figures ? value(r, el.dataset.fig) : NaN;
      var cell = el.querySelector('.now');
      cell.textContent = isFinite(v) ? (v * Number(el.dataset.scale)).toFixed(Number(el.dataset.digits))
                                     : '\u2013';
      el.classList.toggle('moved', cell.textContent !== el.querySelector('.was').textContent);
    }
    views.forEach(function (v) { if (k === undefined || v.k === k) drawOne(v); });
  }

  /* ---- the overlays ---- */
  var views = [];
  function setup() {
    var imgs = document.querySelectorAll('img[alt=overlay]');
    data.images.forEach(function (im, k) {
      var img = imgs[im.overlay];
      if (!img) return;
      var box = document.createElement('div');
      box.className = 'rvbox';
      img.parentNode.insertBefore(box, img);
      box.appendChild(img);
      var cv = document.createElement('canvas');
      cv.width = im.width; cv.height = im.height;
      box.appendChild(cv);
      var tip = document.createElement('div');
      tip.className = 'rvtip';
      box.appendChild(tip);
      var v = { k: k, img: img, cv: cv, tip: tip, hover: 0 };
      views.push(v);
      cv.addEventListener('mousemove', function (e) { hover(v, e); });
      cv.addEventListener('mouseleave', function () { v.hover = 0; tip.style.display = 'none'; drawOne(v); });
      cv.addEventListener('click', function (e) {
        var id = pick(v, e);
        if (!id) return;
        var s = rejected[v.k];
        if (s.has(id)) s.delete(id); else s.add(id);
        document.getElementById('fc-review-more').open = true; /* the figures move: shown */
        update(v.k);
        hover(v, e);
      });
    });
  }

  /* The particle under the pointer: the smallest box around it that holds the point. */
  function pick(v, e) {
    var im = data.images[v.k], r = v.cv.getBoundingClientRect();
    var x = (e.clientX - r.left) * im.width / r.width, y = (e.clientY - r.top) * im.height / r.height;
    var best = 0, bestA = Infinity;
    for (var i = 0; i < im.bbox.length; i += 4) {
      var bx = im.bbox[i], by = im.bbox[i + 1], bw = im.bbox[i + 2], bh = im.bbox[i + 3];
      if (x >= bx && x < bx + bw && y >= by && y < by + bh && bw * bh < bestA) {
        best = i / 4 + 1; bestA = bw * bh;
      }
    }
    return best;
  }

  function hover(v, e) {
    var id = pick(v, e), im = data.images[v.k];
    v.hover = id;
    if (!id) { v.tip.style.display = 'none'; drawOne(v); return; }
    var i = id - 1;
    v.tip.textContent = im.name + ' #' + id + ': area ' + im.area[i].toPrecision(4) + ' mm\u00b2, hull perimeter ' +
      im.perim[i].toPrecision(4) + ' mm, shape factor ' +
      (im.perim[i] / Math.sqrt(4 * Math.PI * im.area[i])).toFixed(3) + ', weight ' + im.weight[i].toPrecision(4) +
      (rejected[v.k].has(id) ? ' \u2014 rejected (click to restore)' : ' \u2014 click to reject');
    var r = v.cv.getBoundingClientRect();
    v.tip.style.left = (e.clientX - r.left + 12) + 'px';
    v.tip.style.top = (e.clientY - r.top + 12) + 'px';
    v.tip.style.display = 'block';
    drawOne(v);
  }

  function drawOne(v) {
    var im = data.images[v.k], g = v.cv.getContext('2d');
    g.clearRect(0, 0, v.cv.width, v.cv.height);
    var lw = Math.max(2, im.width / 400);
    g.lineWidth = lw;
    rejected[v.k].forEach(function (id) {
      var b = im.bbox, i = 4 * (id - 1);
      if (i >= b.length) return;
      g.fillStyle = 'rgba(220,0,0,0.35)';
      g.fillRect(b[i], b[i + 1], b[i + 2], b[i + 3]);
      g.strokeStyle = '#d00';
      g.beginPath();
      g.moveTo(b[i], b[i + 1]); g.lineTo(b[i] + b[i + 2], b[i + 1] + b[i + 3]);
      g.moveTo(b[i] + b[i + 2], b[i + 1]); g.lineTo(b[i], b[i + 1] + b[i + 3]);
      g.stroke();
    });
    if (v.hover) {
      var b = im.bbox, i = 4 * (v.hover - 1);
      g.strokeStyle = '#ffd400';
      g.strokeRect(b[i] - lw, b[i + 1] - lw, b[i + 2] + 2 * lw, b[i + 3] + 2 * lw);
    }
  }

  /* ---- edits.json ---- */
  function editsText() {
    var out = { feedcov_edits: 1, images: [] };
    data.images.forEach(function (im, k) {
      if (rejected[k].size === 0) return;
      var ids = Array.from(rejected[k]).sort(function (a, b) { return a - b; });
      out.images.push({ name: im.name, bytes: im.bytes, crc32: im.crc32, particles: im.area.length,
                        segmentation: im.segmentation,
                        edits: ids.map(function (id) { return { action: 'reject', particle: id }; }) });
    });
    return JSON.stringify(out, null, 1) + '\n';
  }

  document.getElementById('fc-review-export').addEventListener('click', function () {
    var a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([editsText()], { type: 'application/json' }));
    a.download = 'edits.json';
    document.body.appendChild(a);
    a.click();
    a.remove();
  });
  document.getElementById('fc-review-reset').addEventListener('click', function () {
    rejected.forEach(function (s) { s.clear(); });
    update();
  });

  /* For tests and tools/bench_review: the state, the edits, and an edit by id. */
  window.fcReview = {
    state: state,
    editsText: editsText,
    toggle: function (k, id) {
      if (rejected[k].has(id)) rejected[k].delete(id); else rejected[k].add(id);
      update(k);
      return state.ms;
    }
  };

  WebAssembly.instantiate(bytesOf(document.getElementById('fc-review-wasm').textContent.trim()), imports)
    .then(function (r) {
      wasm = r.instance.exports;
      if (wasm._initialize) wasm._initialize();
      setup();
      update();
      /* a report made with edits shows them at once */
      if (rejected.some(function (r) { return r.size > 0; }))
        document.getElementById('fc-review-more').open = true;
      panel.classList.add('ready');
      window.fcReview.ready = true;
    })
    .catch(function (e) {
      note.textContent = 'The review cannot run here: ' + e.message;
      window.fcReview.error = String(e);
    });
})();
