// The page script of `regolith report` (crates/regolith-report): draws a run's, a sweep's, a
// calibration's or a comparison's page from the JSON and frame bytes inlined in the page.
// Tests and measurements reach its state through `window.regolithReport`.
(function () {
  'use strict';
  const R = (window.regolithReport = { plots: {}, frame: 0, drawnFrame: -1, ready: false });
  const main = document.getElementById('main');
  const problemBox = document.getElementById('problems');

  // ---- small helpers ----
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'text') e.textContent = v;
      else if (k === 'class') e.className = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v);
    }
    for (const c of children || []) e.append(c);
    return e;
  }
  function problem(file, message, where) {
    const p = el('div', { class: 'problem' }, [el('b', { text: file }), ' ' + message]);
    (where || problemBox).append(p);
    return p;
  }
  window.addEventListener('error', (e) => problem('report page:', e.message));
  function section(title, open) {
    const body = el('div');
    const d = el('details', open === false ? {} : { open: '' }, [el('summary', { text: title }), body]);
    main.append(d);
    return body;
  }
  function fmt(v) {
    if (v === null || v === undefined) return 'NaN';
    if (typeof v !== 'number') return String(v);
    if (Number.isInteger(v) && Math.abs(v) < 1e15) return String(v);
    const a = Math.abs(v);
    return a !== 0 && (a < 1e-3 || a >= 1e6) ? v.toExponential(4) : String(+v.toPrecision(6));
  }
  const legend = (u, v) => (v === null || v === undefined ? '-' : fmt(v));
  const COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
  function plotWidth(box) {
    return Math.max(340, Math.min(box.clientWidth || 560, 1160));
  }
  function missing(where, file, what) {
    problem(file, 'could not be read, so ' + what + ' cannot be shown (see the messages above).', where);
  }

  // A line plot: xs, a list of {label, ys, points, dash}; `markers(u)` draws extra lines.
  function linePlot(box, key, title, xlabel, ylabel, xs, series, extra) {
    extra = extra || {};
    const holder = el('div', { class: 'plot', 'data-plot': key });
    box.append(holder);
    const opts = {
      title: title,
      width: extra.width || Math.min(plotWidth(box), 580),
      height: 240,
      scales: { x: { time: false } },
      cursor: extra.sync ? { sync: { key: extra.sync } } : {},
      series: [{ label: xlabel, value: legend }].concat(
        series.map((s, i) => ({
          label: s.label,
          stroke: s.color || COLORS[i % COLORS.length],
          width: 1.5,
          spanGaps: true,
          dash: s.dash,
          value: legend,
          paths: s.points ? () => null : undefined,
          points: s.points || s.dots ? { show: true, size: 5, fill: s.color || COLORS[i % COLORS.length] } : { show: false },
        }))
      ),
      axes: [Object.assign({ label: xlabel }, extra.xvalues ? { values: extra.xvalues } : {}), { label: ylabel, size: 70 }],
      bands: extra.bands,
      hooks: { draw: [(u) => extra.markers && extra.markers(u)] },
    };
    const data = [xs].concat(series.map((s) => s.ys));
    const u = new uPlot(opts, data, holder);
    if (extra.onclick) u.over.addEventListener('click', () => extra.onclick(u));
    R.plots[key] = u;
    return u;
  }
  function vline(u, x, color, dash) {
    if (x === null || x === undefined || !isFinite(x)) return;
    const px = u.valToPos(x, 'x', true);
    if (px < u.bbox.left || px > u.bbox.left + u.bbox.width) return;
    const c = u.ctx;
    c.save();
    c.strokeStyle = color;
    c.lineWidth = 1.5 * devicePixelRatio;
    c.setLineDash(dash || []);
    c.beginPath();
    c.moveTo(px, u.bbox.top);
    c.lineTo(px, u.bbox.top + u.bbox.height);
    c.stroke();
    c.restore();
  }
  // A sortable table of columns `cols` ({name, cells, link?}); `R.tables[key]` sorts it.
  function sortableTable(box, key, cols) {
    const rows = cols.length ? cols[0].cells.map((_, r) => r) : [];
    const thead = el('tr');
    const tbody = el('tbody');
    const table = el('table', { class: 'sortable', 'data-table': key }, [el('thead', {}, [thead]), tbody]);
    const state = { col: null, dir: 1 };
    function fill() {
      tbody.replaceChildren(
        ...rows.map((r) =>
          el('tr', {}, cols.map((c) => {
            const v = c.cells[r];
            const text = typeof v === 'number' ? fmt(v) : v === null ? 'NaN' : String(v);
            const cell = c.link && c.link(v) ? el('a', { href: c.link(v), text: text }) : text;
            return el('td', { class: typeof v === 'number' || v === null ? '' : 'text' }, [cell]);
          }))
        )
      );
    }
    function sortBy(k) {
      state.dir = state.col === k ? -state.dir : 1;
      state.col = k;
      const cells = cols[k].cells;
      const num = (v) => (typeof v === 'number' ? v : null);
      rows.sort((a, b) => {
        const x = cells[a], y = cells[b];
        if (num(x) !== null && num(y) !== null) return state.dir * (x - y);
        if (x === null || x === undefined) return 1;
        if (y === null || y === undefined) return -1;
        return state.dir * String(x).localeCompare(String(y), undefined, { numeric: true });
      });
      thead.querySelectorAll('th').forEach((th, i) => {
        th.className = (i === k ? (state.dir > 0 ? 'asc' : 'desc') : '') + (cols[i].text ? ' text' : '');
      });
      fill();
    }
    cols.forEach((c, k) => thead.append(el('th', { class: c.text ? 'text' : '', text: c.name, onclick: () => sortBy(k) })));
    fill();
    box.append(el('div', { style: 'overflow:auto; max-height:36em' }, [table]));
    R.tables = R.tables || {};
    R.tables[key] = { sortBy: sortBy, column: (k) => rows.map((r) => cols[k].cells[r]) };
    return table;
  }

  // ---- the run page ----
  function summaryTable(box, rows) {
    const t = el('table', { 'data-table': 'summary' }, [
      el('tr', {}, [el('th', { class: 'text', text: 'figure' }), el('th', { text: 'value' }), el('th', { class: 'text', text: 'unit' })]),
    ]);
    for (const r of rows) {
      const v = r.value;
      const shown = typeof v === 'object' && v !== null ? JSON.stringify(v) : fmt(v);
      t.append(el('tr', {}, [el('td', { class: 'text', text: r.key }), el('td', { text: shown }), el('td', { class: 'text', text: r.unit || '' })]));
    }
    box.append(t);
  }

  function runPage(d) {
    const s = section('Summary');
    if (d.summary) summaryTable(s, d.summary);
    else missing(s, 'summary.json', 'the summary');
    const sc = section('Scenario (resolved, every key explicit)', false);
    if (d.scenario !== null) sc.append(el('pre', { text: d.scenario }));
    else missing(sc, 'scenario.toml', 'the scenario');
    const frames = d.frames && d.frames.frames.length ? d.frames : null;
    let anim = null;
    if (frames) {
      try {
        anim = animation(section('Frames'), frames);
      } catch (e) {
        problem('frames:', 'the frame data of this page is damaged (' + e.message + ')');
      }
    }
    timeSeries(section('Time series'), d, anim);
    pictureGallery(d.pictures);
    if (anim) anim.show(0);
  }

  function timeSeries(box, d, anim) {
    if (!d.timeseries) return missing(box, 'timeseries.csv', 'the time series');
    const cols = d.timeseries.columns;
    const kt = cols.indexOf('t');
    if (kt < 0) return problem('timeseries.csv', 'has no t column: nothing to plot against.', box);
    const t = d.timeseries.data[kt];
    const offset = d.time_offset;
    const driveStart = (offset !== null && offset > 0) || t[0] < 0;
    const bases = [{ name: 'drive', label: 'time since the drive began t_drive [s]', shift: 0 }];
    if (offset !== null && offset !== 0) bases.push({ name: 'sim', label: 'simulated time t_sim [s]', shift: offset });
    const ctl = el('div', { class: 'controls' });
    const select = el('select', { 'data-control': 'time-base' }, bases.map((b, i) => el('option', { value: i, text: b.label })));
    ctl.append('x axis: ', select);
    if (driveStart) ctl.append(el('span', { class: 'note', text: 'dashed green line: drive start; red: the frame shown' }));
    if (offset === null) ctl.append(el('span', { class: 'note', text: '(no frames: the simulated-time base is unknown)' }));
    box.append(ctl);
    const holder = el('div', { class: 'plots' });
    box.append(holder);
    function draw() {
      holder.replaceChildren();
      const b = bases[+select.value];
      const xs = t.map((v) => v + b.shift);
      R.timeBase = b.name;
      const F = d.filtered;
      const ft = F && F.columns.indexOf('t');
      cols.forEach((c, k) => {
        if (k === kt) return;
        let x = xs, series = [{ label: c, ys: d.timeseries.data[k] }];
        const kf = F && ft >= 0 ? F.columns.indexOf(c) : -1;
        if (kf >= 0) {
          const j = uPlot.join([[xs, d.timeseries.data[k]], [F.data[ft].map((v) => v + b.shift), F.data[kf]]]);
          x = j[0];
          series = [{ label: c, ys: j[1] }, { label: 'filtered', ys: j[2], color: '#000' }];
        }
        linePlot(holder, c, d.labels[c] || c, b.label, d.labels[c] || c, x, series, {
          sync: 'ts',
          markers: (u) => {
            if (driveStart) vline(u, b.shift, '#2ca02c', [6, 4]);
            if (anim) {
              const f = anim.current();
              vline(u, b.name === 'sim' ? f.t : f.t_drive, '#d62728');
            }
          },
          onclick: (u) => {
            if (!anim || u.cursor.idx === null || u.cursor.idx === undefined) return;
            const x = u.data[0][u.cursor.idx];
            anim.seek(x, b.name === 'sim' ? 't' : 't_drive');
          },
        });
      });
    }
    select.addEventListener('change', draw);
    draw();
    if (anim) anim.onChange(() => cols.forEach((c) => R.plots[c] && R.plots[c].redraw(false, false)));
  }

  // Colour map: pale at zero (a grain under its weight alone), dark red at the top.
  const STOPS = [[255, 255, 229], [255, 237, 160], [254, 217, 118], [254, 178, 76], [253, 141, 60], [252, 78, 42], [227, 26, 28], [177, 0, 38], [110, 0, 30]];
  const LEVELS = 64;
  const PALETTE = Array.from({ length: LEVELS }, (_, i) => {
    const x = (i / (LEVELS - 1)) * (STOPS.length - 1);
    const k = Math.min(Math.floor(x), STOPS.length - 2);
    const f = x - k;
    const c = STOPS[k].map((v, j) => Math.round(v + f * (STOPS[k + 1][j] - v)));
    return 'rgb(' + c.join(',') + ')';
  });

  function decodeFrames() {
    const t0 = performance.now();
    const text = document.getElementById('report-frames').textContent.trim();
    // Native decoding where the browser has it (Chromium 140+, Firefox 133+), else atob.
    if (typeof Uint8Array.fromBase64 === 'function') {
      const b = Uint8Array.fromBase64(text);
      R.decodeMs = performance.now() - t0;
      return b;
    }
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    R.decodeMs = performance.now() - t0;
    return bytes;
  }
  const pad4 = (n) => Math.ceil(n / 4) * 4;

  // The frames as an animation on a canvas (layout: crates/regolith-report/src/frames.rs).
  function animation(box, L) {
    const bytes = decodeFrames();
    const A = L.arrays.length;
    const last = L.frames[L.frames.length - 1];
    const need = last.offset + pad4(6 * last.n) + pad4(A * last.n) + pad4(2 * L.index_bytes * last.lines) + pad4(last.lines);
    if (bytes.length < need) throw new Error(bytes.length + ' bytes where the frames need ' + need);
    const Idx = L.index_bytes === 2 ? Uint16Array : Uint32Array;
    function view(k) {
      const e = L.frames[k];
      const n = e.n;
      const o2 = e.offset + pad4(6 * n);
      const o3 = o2 + pad4(A * n);
      const o4 = o3 + pad4(2 * L.index_bytes * e.lines);
      return {
        e: e,
        xyr: new Uint16Array(bytes.buffer, e.offset, 3 * n),
        arr: (a) => new Uint8Array(bytes.buffer, o2 + a * n, n),
        ends: new Idx(bytes.buffer, o3, 2 * e.lines),
        force: new Uint8Array(bytes.buffer, o4, e.lines),
      };
    }
    const canvas = el('canvas', { id: 'anim-canvas' });
    const play = el('button', { type: 'button', 'data-control': 'play', text: 'play' });
    const slider = el('input', { type: 'range', min: 0, max: L.frames.length - 1, step: 1, value: 0, 'data-control': 'frame' });
    const label = el('span', { 'data-frame-label': '' });
    const colour = el('select', { 'data-control': 'colour' }, L.arrays.map((a, i) => el('option', { value: i, text: a.label + ' [' + a.unit + ']' })));
    const chains = el('input', { type: 'checkbox', checked: '', 'data-control': 'chains' });
    const fps = el('select', { 'data-control': 'fps' }, [5, 10, 30, 60].map((v) => el('option', { value: v, text: v + ' frames/s' })));
    fps.value = 30;
    const bar = el('canvas', { width: 200, height: 14 });
    const barLabel = el('span');
    box.append(
      el('div', { class: 'controls' }, [play, slider, label]),
      el('div', { class: 'controls' }, [
        'colour: ', colour, el('label', {}, [chains, ' force chains (width: normal force)']), fps,
        el('span', { class: 'colorbar' }, [bar, barLabel]),
      ]),
      canvas,
      el('p', { class: 'note', text: 'Grains by the chosen array on one scale for the whole run (top: its 99.9th percentile); grey: walls and bodies; black lines: contacts, as wide as their normal force (widest: ' + fmt(L.f_max) + ' N). Click a plot to show the frame at that time.' })
    );
    const W = Math.min(box.clientWidth || 1100, 1160);
    const scale = Math.min(W / L.size[0], (window.innerHeight * 0.7) / L.size[1]);
    canvas.width = Math.max(50, Math.round(L.size[0] * scale));
    canvas.height = Math.max(50, Math.round(L.size[1] * scale));
    const ctx = canvas.getContext('2d');
    const listeners = [];
    let current = 0;
    const sx = (L.size[0] * scale) / 65535, sy = (L.size[1] * scale) / 65535, sr = (L.r_max * scale) / 65535;
    function colourBar() {
      const c = bar.getContext('2d');
      PALETTE.forEach((p, i) => {
        c.fillStyle = p;
        c.fillRect((i * bar.width) / LEVELS, 0, bar.width / LEVELS + 1, bar.height);
      });
      const a = L.arrays[+colour.value];
      barLabel.textContent = '0 to ' + fmt(a.top) + ' ' + a.unit;
    }
    function draw(k) {
      const v = view(k);
      const n = v.e.n, g = v.e.g, H = canvas.height;
      const xyr = v.xyr;
      ctx.clearRect(0, 0, canvas.width, H);
      const level = v.arr(+colour.value);
      const buckets = Array.from({ length: LEVELS + 1 }, () => []);
      for (let i = 0; i < n; i++) buckets[i < g ? (level[i] * (LEVELS - 1) / 255) | 0 : LEVELS].push(i);
      buckets.forEach((list, b) => {
        if (!list.length) return;
        ctx.fillStyle = b === LEVELS ? '#777' : PALETTE[b];
        ctx.beginPath();
        for (const i of list) {
          const x = xyr[i] * sx, y = H - xyr[n + i] * sy, r = Math.max(0.5, xyr[2 * n + i] * sr);
          ctx.moveTo(x + r, y);
          ctx.arc(x, y, r, 0, 2 * Math.PI);
        }
        ctx.fill();
      });
      if (chains.checked && v.e.lines) {
        const widest = Math.max(1, L.r_max * scale);
        const groups = Array.from({ length: 16 }, () => []);
        for (let l = 0; l < v.e.lines; l++) if (v.force[l] > 0) groups[(v.force[l] * 15 / 255) | 0].push(l);
        ctx.strokeStyle = 'rgba(0,0,0,0.75)';
        ctx.lineCap = 'round';
        groups.forEach((list, w) => {
          if (!list.length) return;
          ctx.lineWidth = ((w + 1) / 16) * widest;
          ctx.beginPath();
          for (const l of list) {
            const i = v.ends[l], j = v.ends[v.e.lines + l];
            ctx.moveTo(xyr[i] * sx, H - xyr[n + i] * sy);
            ctx.lineTo(xyr[j] * sx, H - xyr[n + j] * sy);
          }
          ctx.stroke();
        });
      }
      ctx.strokeStyle = '#000';
      ctx.lineWidth = 2;
      for (const w of v.e.walls) {
        ctx.beginPath();
        ctx.moveTo((w[0] - L.origin[0]) * scale, H - (w[1] - L.origin[1]) * scale);
        ctx.lineTo((w[2] - L.origin[0]) * scale, H - (w[3] - L.origin[1]) * scale);
        ctx.stroke();
      }
      R.drawnFrame = k;
    }
    function show(k) {
      current = Math.max(0, Math.min(L.frames.length - 1, k | 0));
      slider.value = current;
      const e = L.frames[current];
      label.textContent = 'frame ' + (current + 1) + ' of ' + L.frames.length + ': t_sim = ' + fmt(e.t) + ' s, t_drive = ' + (e.t_drive === null ? 'before the drive' : fmt(e.t_drive) + ' s');
      R.frame = current;
      R.frameTime = { t: e.t, t_drive: e.t_drive };
      draw(current);
      listeners.forEach((f) => f());
    }
    let timer = null;
    function stop() {
      if (timer) clearInterval(timer);
      timer = null;
      play.textContent = 'play';
    }
    play.addEventListener('click', () => {
      if (timer) return stop();
      play.textContent = 'pause';
      timer = setInterval(() => show(current + 1 < L.frames.length ? current + 1 : 0), 1000 / +fps.value);
    });
    fps.addEventListener('change', () => { if (timer) { stop(); play.click(); } });
    slider.addEventListener('input', () => show(+slider.value));
    colour.addEventListener('change', () => { colourBar(); draw(current); });
    chains.addEventListener('change', () => draw(current));
    colourBar();
    // Frames drawn per second, drawing `count` frames back to back (a measurement by hand).
    R.measureFps = (count) => {
      const t0 = performance.now();
      for (let i = 0; i < count; i++) draw(i % L.frames.length);
      return (count * 1000) / (performance.now() - t0);
    };
    R.setFrame = show;
    return {
      show: show,
      current: () => L.frames[current],
      onChange: (f) => listeners.push(f),
      seek: (x, base) => {
        let best = 0;
        L.frames.forEach((e, k) => {
          const a = e[base], b = L.frames[best][base];
          if (a !== null && (b === null || Math.abs(a - x) < Math.abs(b - x))) best = k;
        });
        show(best);
      },
    };
  }

  function pictureGallery(groups) {
    if (!groups || !groups.length) return;
    const box = section('Pictures', false);
    for (const g of groups) {
      box.append(el('h3', { text: g.heading + (g.total > g.paths.length ? ' (first ' + g.paths.length + ' of ' + g.total + ')' : '') }));
      const gal = el('div', { class: 'gallery' });
      for (const p of g.paths) {
        const img = el('img', { src: p, loading: 'lazy', alt: p });
        img.addEventListener('error', () => img.replaceWith(el('span', { class: 'problem', text: p + ' cannot be shown (missing or damaged)' })));
        gal.append(el('figure', {}, [el('a', { href: p }, [img]), el('figcaption', { text: p })]));
      }
      box.append(gal);
    }
  }

  // ---- the sweep page ----
  function sweepPage(d) {
    const box = section('Cases');
    if (!d.summary) return missing(box, 'summary.csv', 'the cases');
    const T = d.summary;
    const pages = new Set(d.case_pages);
    const cols = T.columns.map((c, k) => ({
      name: c,
      cells: T.data[k],
      text: T.data[k].some((v) => typeof v === 'string'),
      link: c === 'case' ? (v) => (pages.has(v) ? 'cases/' + encodeURI(v) + '/report.html' : null) : null,
    }));
    box.append(el('p', { class: 'note', text: 'Click a heading to sort; click a case to open its page.' }));
    sortableTable(box, 'cases', cols);
    const keys = d.vary.filter((k) => T.columns.includes(k));
    const metrics = cols.filter((c) => !c.text && !keys.includes(c.name) && c.name !== 'case').map((c) => c.name);
    const tb = section('Trends');
    if (!keys.length || !metrics.length) return tb.append(el('p', { class: 'note', text: 'No varied key or no figure to plot.' }));
    const ySel = el('select', { 'data-control': 'metric' }, metrics.map((m) => el('option', { value: m, text: m })));
    const xSel = el('select', { 'data-control': 'key' }, keys.map((m) => el('option', { value: m, text: m })));
    const holder = el('div', { class: 'plots' });
    tb.append(el('div', { class: 'controls' }, ['figure ', ySel, ' against ', xSel]), holder);
    const col = (name) => T.data[T.columns.indexOf(name)];
    function draw() {
      holder.replaceChildren();
      const xk = xSel.value, yk = ySel.value;
      const xv = col(xk), yv = col(yk);
      const others = keys.filter((k) => k !== xk);
      // A key of names (control.mode) is drawn at 0, 1, 2, ... labelled with its names.
      const names = xv.some((v) => typeof v === 'string') ? [...new Set(xv.map(String))] : null;
      const xs = names ? names.map((_, i) => i) : [...new Set(xv.filter((v) => typeof v === 'number'))].sort((a, b) => a - b);
      const groups = new Map();
      xv.forEach((x0, r) => {
        const x = names ? names.indexOf(String(x0)) : x0;
        const g = others.map((k) => k + ' = ' + fmt(col(k)[r])).join(', ') || yk;
        if (!groups.has(g)) groups.set(g, xs.map(() => null));
        const i = xs.indexOf(x);
        if (i >= 0) groups.get(g)[i] = typeof yv[r] === 'number' ? yv[r] : null;
      });
      const series = [...groups].map(([g, ys]) => ({ label: g, ys: ys, dots: true }));
      const xvalues = names ? (_, splits) => splits.map((v) => (Number.isInteger(v) && names[v] !== undefined ? names[v] : '')) : null;
      linePlot(holder, 'trend', yk + ' against ' + xk, xk, yk, xs, series, { width: plotWidth(holder), xvalues: xvalues });
    }
    xSel.addEventListener('change', draw);
    ySel.addEventListener('change', draw);
    draw();
  }

  // ---- the calibration page ----
  function calibrationPage(d) {
    const rep = section('Result (report.txt)');
    if (d.report_txt !== null) rep.append(el('pre', { text: d.report_txt }));
    else rep.append(el('p', { class: 'note', text: 'report.txt is not written yet (no finished generation).' }));
    const conv = section('Convergence, parameter paths and loss profiles');
    if (!d.history) return missing(conv, 'history.csv', 'the convergence');
    const H = d.history;
    const col = (n) => H.data[H.columns.indexOf(n)];
    const loss = col(d.what);
    const viol = H.columns.includes('violation') ? col('violation') : loss.map(() => 0);
    const idx = loss.map((_, i) => i + 1);
    // Better: lower, or higher for a maximised objective; infeasible candidates never best.
    const better = (a, b) => (d.maximise ? a > b : a < b);
    let best = null;
    const bestSoFar = loss.map((v, i) => {
      if (typeof v === 'number' && !(viol[i] > 0) && (best === null || better(v, best))) best = v;
      return best;
    });
    const holder = el('div', { class: 'plots' });
    conv.append(holder);
    linePlot(holder, 'convergence', 'convergence', 'evaluation', d.what, idx, [
      { label: d.what, ys: loss, points: true },
      { label: 'best so far', ys: bestSoFar, color: '#000' },
    ]);
    for (const p of d.parameters) {
      linePlot(holder, 'path:' + p, 'path of ' + p, 'evaluation', p, idx, [{ label: p, ys: col(p), points: true }]);
    }
    for (const p of d.parameters) {
      const pairs = col(p).map((x, i) => [x, loss[i]]).filter((q) => typeof q[0] === 'number').sort((a, b) => a[0] - b[0]);
      const xs = pairs.map((q) => q[0]);
      // The lower envelope in 8 slices of the range, as the identifiability verdict takes it.
      const lo = xs[0], hi = xs[xs.length - 1];
      const env = pairs.map(() => null);
      for (let s = 0; s < 8; s++) {
        let k = -1;
        pairs.forEach((q, i) => {
          const slice = hi > lo ? Math.min(7, Math.floor(((q[0] - lo) / (hi - lo)) * 8)) : 0;
          if (slice === s && typeof q[1] === 'number' && (k < 0 || better(q[1], pairs[k][1]))) k = i;
        });
        if (k >= 0) env[k] = pairs[k][1];
      }
      linePlot(holder, 'profile:' + p, d.what + ' profile of ' + p, p, d.what, xs, [
        { label: d.what, ys: pairs.map((q) => q[1]), points: true },
        { label: 'best in each eighth', ys: env, color: '#000' },
      ]);
    }
    const tg = section('Best case beside the targets');
    if (d.best_case) tg.append(el('p', { text: 'best case: ' + d.best_case }));
    const summaries = d.targets.filter((t) => t.summary);
    if (summaries.length) {
      sortableTable(tg, 'targets', [
        { name: 'figure', cells: summaries.map((t) => t.summary), text: true },
        { name: 'target', cells: summaries.map((t) => t.value) },
        { name: 'best case', cells: summaries.map((t) => (typeof t.best === 'number' ? t.best : null)) },
        { name: 'difference', cells: summaries.map((t) => (typeof t.best === 'number' && typeof t.value === 'number' ? t.best - t.value : null)) },
      ]);
    }
    const curves = el('div', { class: 'plots' });
    tg.append(curves);
    d.targets.filter((t) => t.column).forEach((t, i) => {
      if (!t.exp || !t.dem) return problem(t.experiment, 'or the best case lacks column ' + t.column + ': no curve.', tg);
      const j = uPlot.join([t.exp, t.dem]);
      linePlot(curves, 'target:' + i, t.column + ': best case and experiment', 't [s]', t.column, j[0], [
        { label: 'experiment ' + t.experiment, ys: j[1] },
        { label: 'best case (' + t.dem_column + ')', ys: j[2] },
      ]);
    });
    if (!d.targets.length) tg.append(el('p', { class: 'note', text: 'No [[target]] in plan.toml (a design optimisation, or plan.toml missing).' }));
  }

  // ---- the comparison page ----
  function comparisonPage(d) {
    const box = section('Curves: DEM and experiments (band: mean +- std of the repeats)');
    if (!d.panels) return missing(box, 'compare.json', 'the comparison');
    box.append(el('p', { class: 'note', text: 'time aligned at: ' + d.align + (d.window ? '; metrics window ' + fmt(d.window[0]) + ' to ' + fmt(d.window[1]) + ' s' : '') }));
    const holder = el('div', { class: 'plots' });
    box.append(holder);
    d.panels.forEach((p) => {
      const tables = [], series = [], bands = [];
      p.dem.forEach((c) => {
        tables.push(c.xy);
        series.push({ label: 'DEM ' + c.name });
      });
      p.exp.forEach((e, i) => {
        const std = e.std || e.xy[1].map(() => 0);
        const up = e.xy[1].map((v, k) => (v === null ? null : v + std[k]));
        const dn = e.xy[1].map((v, k) => (v === null ? null : v - std[k]));
        tables.push([e.xy[0], e.xy[1], up, dn]);
        const c = COLORS[(i + 1) % COLORS.length];
        const at = series.length + 1;
        series.push({ label: e.name + ' mean', color: c }, { label: e.name + ' +std', color: c + '55' }, { label: e.name + ' -std', color: c + '55' });
        bands.push({ series: [at + 1, at + 2], fill: c + '33' });
      });
      if (!tables.length) return;
      const j = uPlot.join(tables);
      series.forEach((s, k) => (s.ys = j[k + 1]));
      linePlot(holder, 'compare:' + p.quantity, p.label, 'aligned time [s]', p.label, j[0], series, {
        bands: bands,
        markers: (u) => d.window && (vline(u, d.window[0], '#888', [4, 4]), vline(u, d.window[1], '#888', [4, 4])),
      });
    });
    const mt = section('Metrics (compare.json)');
    if (d.definitions) mt.append(el('p', { class: 'note', text: d.definitions }));
    const names = ['case', 'experiment', 'quantity', 'peak_ratio', 'peak_offset', 'rms', 'pearson_r', 'dem_peak', 'exp_peak', 'samples'];
    sortableTable(mt, 'metrics', names.map((n) => ({
      name: n,
      cells: d.metrics.map((m) => (m[n] === undefined ? null : m[n])),
      text: ['case', 'experiment', 'quantity'].includes(n),
    })));
  }

  // ---- start ----
  function start() {
    R.startMs = performance.now();
    let page;
    try {
      page = JSON.parse(document.getElementById('report-data').textContent);
    } catch (e) {
      problem('report page:', 'its data is damaged (' + e.message + '); write it again with regolith report.');
      return;
    }
    R.page = page;
    document.getElementById('title').textContent = 'regolith ' + page.kind + ': ' + page.title;
    document.getElementById('subtitle').textContent = 'regolith ' + page.version + ' report of a ' + page.kind + ' directory';
    for (const p of page.problems) problem(p.file + ':', p.message);
    const pages = { run: runPage, sweep: sweepPage, calibration: calibrationPage, comparison: comparisonPage };
    pages[page.kind](page.data);
    R.ready = true;
    R.loadMs = performance.now();
  }
  try {
    start();
  } catch (e) {
    problem('report page:', 'could not be drawn: ' + e.message);
    console.error(e);
  }
})();
