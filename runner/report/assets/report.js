// Furrow's run page: draws window.FURROW_REPORT (report/data.js, written by
// `furrow report`) into the sections of index.html. Plain DOM and SVG, no
// library: the page must open from the file system with nothing fetched.
(function () {
  'use strict';
  var R = window.FURROW_REPORT;
  var SVGNS = 'http://www.w3.org/2000/svg';

  function el(tag, attrs, kids) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) {
      if (k === 'text') e.textContent = attrs[k];
      else if (k === 'cls') e.className = attrs[k];
      else e.setAttribute(k, attrs[k]);
    }
    (kids || []).forEach(function (c) { if (c) e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c); });
    return e;
  }
  function svg(tag, attrs, kids) {
    var e = document.createElementNS(SVGNS, tag);
    for (var k in attrs || {}) {
      if (k === 'text') e.textContent = attrs[k];
      else e.setAttribute(k, attrs[k]);
    }
    (kids || []).forEach(function (c) { if (c) e.appendChild(c); });
    return e;
  }
  function num(v) {
    if (typeof v !== 'number') return String(v);
    if (v === 0) return '0';
    var a = Math.abs(v);
    return (a >= 1e5 || a < 1e-3) ? v.toExponential(3) : String(Number(v.toPrecision(4)));
  }
  function secs(s) { return s < 1 ? (s * 1000).toFixed(0) + ' ms' : s < 120 ? s.toFixed(2) + ' s' : (s / 60).toFixed(1) + ' min'; }
  function section(id) { return document.getElementById(id); }
  function empty(id, text) { section(id).appendChild(el('p', { cls: 'empty', text: text })); }
  function hue(name) {
    var h = 0;
    for (var i = 0; i < name.length; i++) h = (h * 31 + name.charCodeAt(i)) % 360;
    return h;
  }
  function caption(o) {
    return o.node + '.' + o.port + (o.variant ? ' [' + o.variant + ']' : '');
  }

  function header() {
    var run = R.run || {}, graph = R.graph || {};
    var h = section('head');
    h.innerHTML = '';
    var file = (graph.file || '').split('/').pop();
    h.appendChild(el('h1', { text: file + ': ' + (run.status || '?') }));
    var facts = [
      'started ' + (run.started || '?'), secs(run.seconds || 0), 'executor ' + (run.executor || 'local'),
      '--jobs ' + (run.jobs || '?'), 'run ' + (run.id || ''), 'furrow ' + ((R.furrow || {}).version || '') + ' ' + ((R.furrow || {}).git || '')
    ];
    if (run.sets && run.sets.length) facts.push('--set ' + run.sets.join(' '));
    h.appendChild(el('div', { cls: 'sub', text: facts.join(' | ') }));
    h.appendChild(el('div', { cls: 'sub', text: graph.file || '' }));
    if (R.pick) {
      var p = el('div', { cls: 'sub' });
      p.appendChild(document.createTextNode('The target mesh\'s landmarks: '));
      p.appendChild(el('a', { href: R.pick.page, text: 'place or correct them by clicking' }));
      p.appendChild(document.createTextNode(R.pick.from_run ? ' (starting from the ones this run used), ' : ', '));
      p.appendChild(el('span', { text: 'then --set target_landmarks_file=target_landmarks.csv' }));
      h.appendChild(p);
    }
    var toc = section('toc');
    ['graph', 'timeline', 'nodes', 'metrics', 'sweep', 'training', 'pictures', 'videos', 'meshes'].forEach(function (id) {
      toc.appendChild(el('a', { href: '#' + id, text: id }));
    });
    var problems = section('problems');
    (R.warnings || []).forEach(function (w) { problems.appendChild(el('div', { cls: 'warn', text: w })); });
    (R.cache_repairs || []).forEach(function (r) {
      problems.appendChild(el('div', { cls: 'warn', text: 'cache entry repaired: ' + r.node + ': ' + r.why }));
    });
    (R.nodes || []).forEach(function (n) {
      if (n.status === 'failed') problems.appendChild(el('div', { cls: 'error', text: n.id + ' failed: ' + (n.error || '') }));
    });
  }

  // One row per worker, one bar per node (or per run of a foreach node's
  // frames on that worker): where the time went and what ran side by side.
  function timeline() {
    var bars = R.timeline || [];
    if (!bars.length) { empty('timeline', 'Nothing was computed in this process (all cached, or computed by Slurm jobs: see the nodes table).'); return; }
    var workers = [], end = 0, perNode = {};
    bars.forEach(function (b) {
      if (workers.indexOf(b.worker) < 0) workers.push(b.worker);
      end = Math.max(end, b.end);
      perNode[b.node] = (perNode[b.node] || 0) + (b.end - b.start);
    });
    workers.sort(function (a, b) { return a - b; });
    var W = 1100, left = 70, rowH = 26, top = 8, H = top + workers.length * rowH + 28;
    var x = function (t) { return left + (W - left - 10) * (end > 0 ? t / end : 0); };
    var s = svg('svg', { width: W, height: H, viewBox: '0 0 ' + W + ' ' + H, id: 'timeline-svg' });
    workers.forEach(function (w, i) {
      s.appendChild(svg('text', { x: 4, y: top + i * rowH + 17, text: 'worker ' + w }));
      s.appendChild(svg('line', { x1: left, x2: W - 10, y1: top + i * rowH + rowH - 1, y2: top + i * rowH + rowH - 1, stroke: '#eee' }));
    });
    bars.forEach(function (b) {
      var row = workers.indexOf(b.worker);
      var x0 = x(b.start), x1 = Math.max(x(b.end), x0 + 1.5);
      var label = b.node + (b.frames ? ' frames ' + b.frames[0] + '-' + b.frames[1] + ' (' + b.frames[2] + ')' : '');
      var g = svg('g', {}, [
        svg('rect', { x: x0, y: top + row * rowH + 2, width: x1 - x0, height: rowH - 6, rx: 2,
                      fill: 'hsl(' + hue(b.node) + ',55%,' + (b.frames ? '72%' : '62%') + ')', stroke: '#555', 'stroke-width': 0.4 }),
        svg('title', { text: label + ': ' + secs(b.end - b.start) + ' (from ' + b.start.toFixed(3) + ' s)' })
      ]);
      if (x1 - x0 > 7 * b.node.length) g.appendChild(svg('text', { x: x0 + 3, y: top + row * rowH + 16, text: b.node }));
      s.appendChild(g);
    });
    var ticks = 8;
    for (var k = 0; k <= ticks; k++) {
      var t = end * k / ticks;
      s.appendChild(svg('text', { x: x(t) - 10, y: H - 8, text: secs(t) }));
    }
    section('timeline').appendChild(el('div', { cls: 'scroll' }, [s]));
    var slow = Object.keys(perNode).sort(function (a, b) { return perNode[b] - perNode[a]; }).slice(0, 5);
    section('timeline').appendChild(el('p', { cls: 'sub', text: 'Most worker time: ' + slow.map(function (n) {
      return n + ' ' + secs(perNode[n]);
    }).join(', ') + '. Total ' + secs(end) + ' on ' + workers.length + ' worker(s).' }));
  }

  function nodes() {
    var rows = R.nodes || [];
    if (!rows.length) { empty('nodes', 'run.json lists no nodes.'); return; }
    var t = el('table', {}, [el('tr', {}, ['node', 'type', 'status', 'time', 'frames', 'outputs', 'error'].map(function (h) { return el('th', { text: h }); }))]);
    rows.forEach(function (n) {
      var outs = el('td');
      (n.outputs || []).forEach(function (o, i) {
        if (i) outs.appendChild(document.createTextNode(', '));
        outs.appendChild(el('a', { href: '#out-' + o, text: o }));
      });
      var frames = n.frames !== undefined ? n.frames + (n.frames_reused ? ' (' + n.frames_reused + ' reused)' : '') : '';
      t.appendChild(el('tr', { id: 'node-' + n.id }, [
        el('td', { text: n.id }), el('td', { text: n.type }),
        el('td', {}, [el('span', { cls: 'status st-' + n.status, text: n.status })]),
        el('td', { cls: 'num', text: secs(n.seconds || 0) }), el('td', { cls: 'num', text: frames }), outs,
        el('td', { text: n.error || '' })
      ]));
    });
    section('nodes').appendChild(el('div', { cls: 'scroll' }, [t]));
  }

  function metrics() {
    var m = R.metrics || {}, names = Object.keys(m);
    if (!names.length) { empty('metrics', 'No metrics were exported (metrics.json is absent).'); return; }
    var t = el('table', { id: 'metrics-table' }, [el('tr', {}, [el('th', { text: 'metric' }), el('th', { text: 'value' })])]);
    names.forEach(function (k) { t.appendChild(el('tr', {}, [el('td', { text: k }), el('td', { cls: 'num', text: num(m[k]) })])); });
    section('metrics').appendChild(el('div', { cls: 'scroll' }, [t]));
  }

  function tables() {
    (R.outputs || []).filter(function (o) { return o.kind === 'table'; }).forEach(function (o) {
      var cols = o.table.columns;
      var t = el('table', {}, [el('tr', {}, cols.map(function (h) { return el('th', { text: h }); }))]);
      o.table.rows.slice(0, 500).forEach(function (r) {
        t.appendChild(el('tr', {}, r.map(function (c) { return el('td', { cls: typeof c === 'number' ? 'num' : '', text: num(c) }); })));
      });
      section('metrics').appendChild(el('div', { cls: 'output', id: 'out-' + o.name }, [el('h3', { text: o.name }),
        el('div', { cls: 'sub' }, [caption(o) + ' | ', el('a', { href: o.file, text: o.file }),
          o.table.rows.length > 500 ? ' (first 500 of ' + o.table.rows.length + ' rows)' : '']), el('div', { cls: 'scroll' }, [t])]));
    });
  }

  // Horizontal bars from a zero line, one per label (negative values go left).
  function barPlot(title, labels, values) {
    var W = 360, rowH = 16, left = 130, H = 22 + labels.length * rowH;
    var lo = Math.min(0, Math.min.apply(null, values)), hi = Math.max(0, Math.max.apply(null, values));
    if (hi === lo) hi = lo + 1;
    var x = function (v) { return left + (W - left - 50) * (v - lo) / (hi - lo); };
    var s = svg('svg', { width: W, height: H });
    labels.forEach(function (l, i) {
      var v = values[i], y = 4 + i * rowH;
      s.appendChild(svg('text', { x: 2, y: y + 11, text: l.length > 22 ? l.slice(0, 21) + '~' : l }, [svg('title', { text: l })]));
      if (typeof v !== 'number' || !isFinite(v)) return;
      var a = x(Math.min(0, v)), b = x(Math.max(0, v));
      s.appendChild(svg('rect', { x: a, y: y + 2, width: Math.max(1, b - a), height: rowH - 5, fill: 'hsl(' + (210 + i * 37 % 120) + ',55%,60%)' },
                        [svg('title', { text: l + ': ' + num(v) })]));
      s.appendChild(svg('text', { x: b + 3, y: y + 11, text: num(v) }));
    });
    s.appendChild(svg('line', { x1: x(0), x2: x(0), y1: 2, y2: H - 16, stroke: '#999' }));
    return el('div', { cls: 'plot' }, [el('div', { cls: 'title', text: title }), s]);
  }

  function sweep() {
    var sw = R.sweep;
    if (!sw || !sw.rows.length) { empty('sweep', 'Not a sweep (one variant).'); return; }
    var swept = [];
    sw.rows.forEach(function (r) { Object.keys(r.assignments || {}).forEach(function (k) { if (swept.indexOf(k) < 0) swept.push(k); }); });
    var head = ['variant'].concat(swept, sw.metrics);
    var t = el('table', { id: 'sweep-table' }, [el('tr', {}, head.map(function (h) { return el('th', { text: h }); }))]);
    sw.rows.forEach(function (r) {
      var cells = [el('td', { text: r.label })];
      swept.forEach(function (k) { cells.push(el('td', { text: (r.assignments || {})[k] || '' })); });
      sw.metrics.forEach(function (m) { cells.push(el('td', { cls: 'num', text: r.metrics[m] === undefined ? '' : num(r.metrics[m]) })); });
      t.appendChild(el('tr', {}, cells));
    });
    section('sweep').appendChild(el('div', { cls: 'scroll' }, [t]));
    var plots = el('div', { cls: 'plots' });
    sw.metrics.forEach(function (m) {
      plots.appendChild(barPlot(m, sw.rows.map(function (r) { return r.label; }), sw.rows.map(function (r) { return r.metrics[m]; })));
    });
    section('sweep').appendChild(plots);
  }

  // One small plot per loss column against epoch; log scale where it spans decades.
  function linePlot(title, xs, ys) {
    var W = 340, H = 190, l = 56, b = 24, t = 8, r = 8;
    var pts = [];
    for (var i = 0; i < xs.length; i++) if (typeof ys[i] === 'number' && isFinite(ys[i])) pts.push([xs[i], ys[i]]);
    var s = svg('svg', { width: W, height: H });
    if (!pts.length) return el('div', { cls: 'plot' }, [el('div', { cls: 'title', text: title + ': no values' })]);
    var x0 = pts[0][0], x1 = pts[pts.length - 1][0];
    var lo = Math.min.apply(null, pts.map(function (p) { return p[1]; })), hi = Math.max.apply(null, pts.map(function (p) { return p[1]; }));
    var log = lo > 0 && hi / lo > 30;
    var f = log ? Math.log10 : function (v) { return v; };
    var flo = f(lo), fhi = f(hi);
    if (fhi === flo) { fhi += 1; flo -= 1; }
    var X = function (v) { return l + (W - l - r) * (x1 > x0 ? (v - x0) / (x1 - x0) : 0.5); };
    var Y = function (v) { return t + (H - t - b) * (1 - (f(v) - flo) / (fhi - flo)); };
    s.appendChild(svg('rect', { x: l, y: t, width: W - l - r, height: H - t - b, fill: '#fcfcfc', stroke: '#ddd' }));
    s.appendChild(svg('polyline', { fill: 'none', stroke: 'hsl(' + hue(title) + ',60%,40%)', 'stroke-width': 1.5,
                                     points: pts.map(function (p) { return X(p[0]).toFixed(1) + ',' + Y(p[1]).toFixed(1); }).join(' ') }));
    s.appendChild(svg('text', { x: 2, y: t + 10, text: num(hi) }));
    s.appendChild(svg('text', { x: 2, y: H - b, text: num(lo) }));
    s.appendChild(svg('text', { x: l, y: H - 6, text: 'epoch ' + x0 }));
    s.appendChild(svg('text', { x: W - r - 60, y: H - 6, text: 'epoch ' + x1 }));
    return el('div', { cls: 'plot' }, [el('div', { cls: 'title', text: title + (log ? ' (log)' : '') + ', last ' + num(pts[pts.length - 1][1]) }), s]);
  }

  function training() {
    var curves = (R.outputs || []).filter(function (o) { return o.kind === 'curves'; });
    if (!curves.length) { empty('training', 'No training history was exported (a vae.train or wen.train history output).'); return; }
    curves.forEach(function (o) {
      var cols = o.table.columns, rows = o.table.rows, ei = cols.indexOf('epoch');
      var box = el('div', { cls: 'output', id: 'out-' + o.name }, [el('h3', { text: o.name }), el('div', { cls: 'sub', text: caption(o) + ' | ' + o.file })]);
      var plots = el('div', { cls: 'plots' });
      var xs = rows.map(function (r) { return r[ei]; });
      cols.forEach(function (c, ci) {
        if (ci === ei || c === 'seconds') return;
        plots.appendChild(linePlot(c, xs, rows.map(function (r) { return r[ci]; })));
      });
      box.appendChild(plots);
      section('training').appendChild(box);
    });
  }

  // A sequence shows its first frames as lazy thumbnails and a slider for
  // any frame (one picture loaded at a time): light for 1,000 frames.
  function pictures() {
    var outs = (R.outputs || []).filter(function (o) { return o.kind === 'pictures'; });
    if (!outs.length) { empty('pictures', 'No pictures were exported.'); return; }
    outs.forEach(function (o) {
      var items = o.items.filter(function (i) { return i.thumb; });
      var box = el('div', { cls: 'output', id: 'out-' + o.name }, [el('h3', { text: o.name + (o.variant ? ' [' + o.variant + ']' : '') }),
        el('div', { cls: 'sub', text: caption(o) + (items.length > 1 ? ' | ' + items.length + ' frames' : '') })]);
      var strip = el('div', { cls: 'strip' });
      items.slice(0, 12).forEach(function (it) {
        var cap = it.frame !== undefined ? 'frame ' + it.frame : it.file;
        strip.appendChild(el('figure', {}, [el('a', { href: it.file }, [el('img', { src: it.thumb, loading: 'lazy', alt: o.name + ' ' + cap })]),
                                             el('figcaption', { text: cap })]));
      });
      box.appendChild(strip);
      if (items.length > 12) {
        var big = el('img', { alt: o.name, loading: 'lazy' });
        var link = el('a', {}, [big]);
        var label = el('span', { cls: 'sub' });
        var slider = el('input', { type: 'range', min: 0, max: items.length - 1, value: 0 });
        var show = function () {
          var it = items[Number(slider.value)];
          big.src = it.thumb; link.href = it.file;
          label.textContent = ' frame ' + (it.frame !== undefined ? it.frame : slider.value) + ' of ' + items.length;
        };
        slider.addEventListener('input', show);
        show();
        box.appendChild(el('div', { cls: 'frames' }, [slider, label, link]));
      }
      section('pictures').appendChild(box);
    });
  }

  function videos() {
    var outs = (R.outputs || []).filter(function (o) { return o.kind === 'video'; });
    if (!outs.length) { empty('videos', 'No videos were exported.'); return; }
    outs.forEach(function (o) {
      var box = el('div', { cls: 'output', id: 'out-' + o.name }, [el('h3', { text: o.name }), el('div', { cls: 'sub' }, [caption(o) + ' | ', el('a', { href: o.file, text: o.file })])]);
      if (o.src) box.appendChild(el('video', { src: o.src, controls: '', preload: 'metadata', loop: '' }));
      else box.appendChild(el('p', { cls: 'note', text: 'Not playable inline (see the warning above); open the file.' }));
      section('videos').appendChild(box);
    });
  }

  function meshes() {
    var outs = (R.outputs || []).filter(function (o) { return o.kind === 'meshes' && o.frames.length; });
    var glbs = (R.outputs || []).filter(function (o) { return o.kind === 'gltf'; });
    var params = new URLSearchParams(window.location.search);
    if (!outs.length && !glbs.length) {
      empty('meshes', 'No meshes were exported.');
      section('viewer-panel').style.display = 'none';
      return;
    }
    var list = el('div', { cls: 'output' });
    outs.forEach(function (o) {
      var a = el('a', { href: '?view=' + encodeURIComponent(o.name) + '#meshes', text: o.name });
      a.addEventListener('click', function (e) { e.preventDefault(); window.FurrowViewer.open(o, 0); section('meshes').scrollIntoView(); });
      list.appendChild(el('div', { id: 'out-' + o.name }, [a, ' ', el('span', { cls: 'sub', text: caption(o) + ' | ' + o.count + ' file(s), ' +
        o.frames.length + ' in the viewer, ' + o.frames[0].vertices + ' vertices' + (o.frames[0].wrinkle ? ', wrinkle displacement' : '') +
        (o.frames[0].coarse ? ', coarse shape' : '') })]));
    });
    // Animated GLBs: played with their clip (?play=NAME, ?t=SECONDS to stop at a time).
    glbs.forEach(function (o) {
      var kids = [el('a', { href: o.file, text: o.name }), ' '];
      if (o.script) {
        var a = el('a', { href: '?play=' + encodeURIComponent(o.name) + '#meshes', text: 'play' });
        a.addEventListener('click', function (e) { e.preventDefault(); window.FurrowViewer.play(o); section('meshes').scrollIntoView(); });
        kids.push(a, ' ');
      }
      kids.push(el('span', { cls: 'sub', text: caption(o) + ' | glTF, ' + Math.round(o.bytes / 1024) + ' KB' + (o.script ? '' : ' (too large to play here)') }));
      list.appendChild(el('div', { id: 'out-' + o.name }, kids));
    });
    section('meshes').insertBefore(list, section('viewer-panel'));
    if (!R.viewer || !R.viewer.available) {
      section('viewer-canvas').appendChild(el('p', { cls: 'note', text: 'three.js is missing (Debian package libjs-three): no 3D viewer.' }));
      return;
    }
    var played = glbs.filter(function (o) { return o.name === params.get('play') && o.script; })[0];
    if (params.get('play') && !played) console.warn('no playable glTF output named ' + params.get('play'));
    if (played) {
      document.body.classList.add('viewer-only');
      window.FurrowViewer.play(played, params.has('t') ? Number(params.get('t')) : null);
      return;
    }
    if (!outs.length) {  // a GLB only: play it
      var first = glbs.filter(function (o) { return o.script; })[0];
      if (first) window.FurrowViewer.play(first, null);
      return;
    }
    var want = params.get('view');
    var chosen = outs.filter(function (o) { return o.name === want; })[0];
    if (want && !chosen) console.warn('no mesh output named ' + want);
    if (chosen) document.body.classList.add('viewer-only');
    window.FurrowViewer.open(chosen || outs[0], Number(params.get('frame') || 0));
  }

  // The graph fits the width at first, but never below kMinGraphScale of
  // its own size: smaller, its labels cannot be read (the demo's overview
  // fitted into 1,200 px was a quarter of its size), so a large drawing
  // scrolls instead. A click shows it at full size.
  var kMinGraphScale = 0.6;
  function fitGraph(g) {
    var s = g.querySelector(':scope > svg');
    if (!s) return;
    var w = s.getAttribute('width') || '';
    var natural = parseFloat(w) * (/pt$/.test(w) ? 4 / 3 : 1);
    var fit = g.classList.contains('fit') && natural > 0;
    s.style.width = fit ? Math.max(Math.min(natural, g.clientWidth), kMinGraphScale * natural) + 'px' : '';
    s.style.height = fit ? 'auto' : '';
  }
  function graphFit() {
    var g = document.querySelector('#graph .graph');
    if (!g || !g.querySelector('svg')) return;
    g.classList.add('fit');
    fitGraph(g);
    window.addEventListener('resize', function() { fitGraph(g); });
    var b = el('button', { cls: 'graph-toggle', type: 'button', text: 'actual size' });
    b.addEventListener('click', function () {
      var fit = g.classList.toggle('fit');
      b.textContent = fit ? 'actual size' : 'fit to width';
      fitGraph(g);
    });
    section('graph').querySelector('h2').appendChild(b);
  }

  // An include's box in the overview links to #graph-PREFIX: its drawing,
  // a <details> below, opens and comes into view (from a box, a link or a
  // page loaded with that address).
  function includeGraphs() {
    function openFromHash() {
      var id = decodeURIComponent(location.hash.slice(1));
      var d = id && document.getElementById(id);
      if (d && d.tagName === 'DETAILS') {
        d.open = true;
        d.scrollIntoView();
      }
    }
    window.addEventListener('hashchange', openFromHash);
    openFromHash();
  }

  function render() {
    if (!R) { document.body.appendChild(el('p', { cls: 'error', text: 'report/data.js did not load.' })); return; }
    header();
    [graphFit, includeGraphs, timeline, nodes, metrics, tables, sweep, training, pictures, videos, meshes].forEach(function (f) {
      try { f(); } catch (e) { console.error('furrow report: ' + f.name + ': ' + (e && e.stack || e)); }
    });
    document.body.setAttribute('data-ready', '1');
  }
  render();
})();
