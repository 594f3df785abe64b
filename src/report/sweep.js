// sweep.html: the sweep at a glance, drawn from the data the sweep embeds (window.SWEEP):
// the cycle time over the first two parameters (a heat map on a grid, a point per variant
// otherwise) with the non-deployable variants marked and a colour bar, the Pareto front of
// cycle time against clearance, the fastest variants. One offline file; #selftest makes
// it check itself.
(function () {
  'use strict';
  var D = window.SWEEP;
  var NS = 'http://www.w3.org/2000/svg';
  var SAMPLING = { grid: 'grid', sobol: 'Sobol', lhs: 'Latin hypercube' };

  function el(tag, attrs, parent) {
    var e = document.createElementNS(NS, tag);
    Object.keys(attrs || {}).forEach(function (k) { e.setAttribute(k, attrs[k]); });
    if (parent) parent.appendChild(e);
    return e;
  }
  function text(parent, x, y, s, anchor, cls) {
    var t = el('text', { x: x, y: y, 'text-anchor': anchor || 'middle' }, parent);
    if (cls) t.setAttribute('class', cls);
    t.textContent = s;
    return t;
  }
  function title(parent, s) { el('title', {}, parent).textContent = s; }
  function html(tag, parent, s, cls) {
    var e = document.createElement(tag);
    if (s != null) e.textContent = s;
    if (cls) e.className = cls;
    if (parent) parent.appendChild(e);
    return e;
  }
  function finite(x) { return typeof x === 'number' && isFinite(x); }
  // A value as a person reads it: at most 6 significant digits, no trailing zeros.
  function num(x) { return finite(x) ? String(Number(x.toPrecision(6))) : '–'; }
  function fixed(x, d) { return finite(x) ? x.toFixed(d) : '–'; }
  function mm(x) { return finite(x) ? (x * 1e3).toFixed(1) : '–'; }
  function withUnit(p) { return p.unit ? p.name + ' (' + p.unit + ')' : p.name; }
  function ok(r) { return r.deployable && finite(r.cycle_time); }
  // Row r's value of parameter d (rows hold their parameters by name).
  function value(r, d) { return r.parameters[D.parameters[d].name]; }

  // Viridis-like ramp: 0 (fast) dark blue → 1 (slow) yellow.
  var STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function ramp(t) {
    t = Math.min(1, Math.max(0, finite(t) ? t : 0)) * 4;
    var i = Math.min(3, Math.floor(t)), f = t - i;
    var c = [0, 1, 2].map(function (k) { return Math.round(STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])); });
    return 'rgb(' + c.join(',') + ')';
  }

  var times = D.rows.filter(ok).map(function (r) { return r.cycle_time; });
  var tLo = times.length ? Math.min.apply(null, times) : 0, tHi = times.length ? Math.max.apply(null, times) : 1;
  function colour(t) { return ramp(tHi > tLo ? (t - tLo) / (tHi - tLo) : 0); }
  function scale(lo, hi, a, b) { return function (x) { return hi > lo ? a + (x - lo) / (hi - lo) * (b - a) : (a + b) / 2; }; }
  function span(values) {
    var v = values.filter(finite);
    return v.length ? [Math.min.apply(null, v), Math.max.apply(null, v)] : [0, 1];
  }
  function frame(svg, x0, y0, x1, y1) { el('rect', { x: x0, y: y1, width: x1 - x0, height: y0 - y1, fill: '#fafafa', stroke: '#ccc' }, svg); }
  function ticks(svg, lo, hi, at, fixedAt, horizontal, digits) {
    for (var k = 0; k <= 4; ++k) {
      var v = lo + (hi - lo) * k / 4;
      var s = digits == null ? num(v) : v.toFixed(digits);
      if (horizontal) text(svg, at(v), fixedAt + 16, s);
      else text(svg, fixedAt - 6, at(v) + 4, s, 'end');
    }
  }
  function axisLabels(svg, W, H, x0, x1, y0, y1, xs, ys) {
    text(svg, (x0 + x1) / 2, H - 12, xs, 'middle', 'label');
    var t = text(svg, 0, 0, ys, 'middle', 'label');
    t.setAttribute('transform', 'translate(16,' + (y0 + y1) / 2 + ') rotate(-90)');
  }

  // The colour bar beside the heat map: cycle time from fast (dark) to slow (yellow).
  function colourBar(svg, x, y0, y1) {
    var defs = el('defs', {}, svg);
    var g = el('linearGradient', { id: 'ramp', x1: '0', y1: '1', x2: '0', y2: '0' }, defs);
    for (var k = 0; k <= 8; ++k) el('stop', { offset: k / 8, 'stop-color': ramp(k / 8) }, g);
    el('rect', { x: x, y: y1, width: 14, height: y0 - y1, fill: 'url(#ramp)', stroke: '#999', 'class': 'colour-bar' }, svg);
    var at = scale(tLo, tHi, y0, y1);
    for (var i = 0; i <= 4; ++i) {
      var v = tLo + (tHi - tLo) * i / 4;
      text(svg, x + 18, at(v) + 4, v.toFixed(3), 'start');
    }
    var t = text(svg, 0, 0, 'cycle time (s)', 'middle', 'label');
    t.setAttribute('transform', 'translate(' + (x + 70) + ',' + (y0 + y1) / 2 + ') rotate(90)');
  }

  function hatch(svg) {
    var defs = el('defs', {}, svg);
    var p = el('pattern', { id: 'hatch', width: 8, height: 8, patternUnits: 'userSpaceOnUse', patternTransform: 'rotate(45)' }, defs);
    el('rect', { width: 8, height: 8, fill: '#eee' }, p);
    el('line', { x1: 0, y1: 0, x2: 0, y2: 8, stroke: '#c33', 'stroke-width': 3 }, p);
  }

  function heatMap(box) {
    var W = 680, H = 400, x0 = 80, x1 = W - 120, y0 = H - 50, y1 = 20;
    var svg = el('svg', { width: W, height: H, viewBox: '0 0 ' + W + ' ' + H, role: 'img' }, box);
    hatch(svg);
    var px = D.parameters[0], two = D.parameters.length >= 2, py = two ? D.parameters[1] : null;
    if (D.sampling === 'grid' && two) {
      // One cell per (x, y) of the grid: the best deployable cycle time over the other
      // parameters, hatched when no variant there is deployable.
      var xs = px.grid_values.slice().sort(function (a, b) { return a - b; });
      var ys = py.grid_values.slice().sort(function (a, b) { return a - b; });
      var best = {};
      D.rows.forEach(function (r) {
        var key = value(r, 0) + ',' + value(r, 1);
        if (!(key in best)) best[key] = null;
        if (ok(r) && (best[key] === null || r.cycle_time < best[key])) best[key] = r.cycle_time;
      });
      var cw = (x1 - x0) / xs.length, ch = (y0 - y1) / ys.length;
      xs.forEach(function (xv, i) {
        ys.forEach(function (yv, k) {
          var t = best[xv + ',' + yv];
          var has = finite(t);
          var r = el('rect', { x: x0 + i * cw, y: y0 - (k + 1) * ch, width: cw, height: ch, fill: has ? colour(t) : 'url(#hatch)',
                               stroke: '#fff', 'class': has ? 'cell' : 'cell hatched' }, svg);
          title(r, px.name + ' = ' + num(xv) + ', ' + py.name + ' = ' + num(yv) + ': ' + (has ? t.toFixed(3) + ' s' : 'not deployable'));
          if (xs.length * ys.length <= 400) {
            var s = text(svg, x0 + (i + 0.5) * cw, y0 - (k + 0.5) * ch + 4, has ? t.toFixed(2) : '×');
            s.setAttribute('fill', has ? '#fff' : '#900');
          }
        });
      });
      xs.forEach(function (xv, i) { text(svg, x0 + (i + 0.5) * cw, y0 + 16, num(xv)); });
      ys.forEach(function (yv, k) { text(svg, x0 - 6, y0 - (k + 0.5) * ch + 4, num(yv), 'end'); });
    } else {
      // Samples (or one parameter): a point per variant; a cross where not deployable.
      frame(svg, x0, y0, x1, y1);
      var sx = span(D.rows.map(function (r) { return value(r, 0); }).concat([px.lo, px.hi]));
      var sy = two ? span(D.rows.map(function (r) { return value(r, 1); }).concat([py.lo, py.hi])) : [tLo, tHi];
      var ax = scale(sx[0], sx[1], x0 + 8, x1 - 8), ay = scale(sy[0], sy[1], y0 - 8, y1 + 8);
      D.rows.forEach(function (r) {
        var yv = two ? value(r, 1) : r.cycle_time;
        var x = ax(value(r, 0)), y = finite(yv) ? ay(yv) : y0 - 8;
        if (ok(r)) {
          title(el('circle', { cx: x, cy: y, r: 6, fill: colour(r.cycle_time), 'class': 'cell' }, svg),
                'variant ' + r.variant + ': ' + r.cycle_time.toFixed(3) + ' s');
        } else {
          title(el('path', { d: 'M' + (x - 5) + ',' + (y - 5) + 'l10,10m0,-10l-10,10', stroke: '#c33', 'stroke-width': 2.5, 'class': 'cell hatched' }, svg),
                'variant ' + r.variant + ': not deployable: ' + r.reason);
        }
      });
      ticks(svg, sx[0], sx[1], ax, y0, true);
      ticks(svg, sy[0], sy[1], ay, x0, false, two ? null : 3);
    }
    axisLabels(svg, W, H, x0, x1, y0, y1, withUnit(px), two ? withUnit(py) : 'cycle time (s)');
    if (times.length) colourBar(svg, x1 + 16, y0, y1);
    document.getElementById('heat-note').textContent = times.length
      ? 'Colour: cycle time from ' + tLo.toFixed(3) + ' s (dark) to ' + tHi.toFixed(3) + ' s (yellow); red hatching or crosses: not deployable.'
      : 'No variant is deployable: every cell is hatched.';
  }

  function paretoPlot(box) {
    var W = 600, H = 360, x0 = 80, x1 = W - 20, y0 = H - 50, y1 = 20;
    var shown = D.rows.filter(function (r) { return ok(r) && finite(r.min_clearance); });
    if (!shown.length) {
      html('p', box, 'No deployable variant with a checked clearance.');
      return;
    }
    var svg = el('svg', { width: W, height: H, viewBox: '0 0 ' + W + ' ' + H, role: 'img' }, box);
    frame(svg, x0, y0, x1, y1);
    var sc = span(shown.map(function (r) { return r.min_clearance * 1e3; }));
    var st = span(shown.map(function (r) { return r.cycle_time; }));
    var ac = scale(sc[0], sc[1], x0 + 8, x1 - 8), at = scale(st[0], st[1], y0 - 8, y1 + 8);
    shown.forEach(function (r) {
      title(el('circle', { cx: ac(r.min_clearance * 1e3), cy: at(r.cycle_time), r: 4, fill: '#999', 'class': 'variant' }, svg), 'variant ' + r.variant);
    });
    var front = D.front.map(function (i) { return D.rows[i]; });
    el('polyline', { fill: 'none', stroke: '#c33', 'stroke-width': 2,
                     points: front.map(function (r) { return ac(r.min_clearance * 1e3) + ',' + at(r.cycle_time); }).join(' ') }, svg);
    front.forEach(function (r) {
      title(el('circle', { cx: ac(r.min_clearance * 1e3), cy: at(r.cycle_time), r: 6, fill: '#c33', 'class': 'front' }, svg),
            'variant ' + r.variant + ': ' + r.cycle_time.toFixed(3) + ' s, ' + mm(r.min_clearance) + ' mm');
    });
    ticks(svg, sc[0], sc[1], ac, y0, true, 1);
    ticks(svg, st[0], st[1], at, x0, false, 3);
    axisLabels(svg, W, H, x0, x1, y0, y1, 'minimum clearance (mm)', 'cycle time (s)');
    document.getElementById('pareto-note').textContent = 'Red: the Pareto front (' + front.length +
      ' variants) — no other deployable variant is both faster and further from every obstacle.';
  }

  function summary() {
    var deployable = D.rows.filter(ok).length;
    document.title = 'cellplan sweep: ' + D.file;
    document.getElementById('summary').textContent = 'Sweep ' + D.file + ' over the cell ' + D.cell_file + ': ' + D.rows.length +
      ' variants (' + (SAMPLING[D.sampling] || D.sampling) + '), ' + deployable + ' deployable.';
    var p = document.getElementById('best');
    if (D.best == null) {
      p.className = 'no';
      p.textContent = 'No variant is deployable. The reasons are in the table below and in results.csv.';
      return;
    }
    var b = D.rows[D.best];
    html('b', p, 'Fastest deployable layout');
    var values = D.parameters.map(function (q, d) {
      return q.name + ' = ' + num(value(b, d)) + (q.unit === '×' ? '×' : q.unit ? ' ' + q.unit : '');
    });
    p.appendChild(document.createTextNode(': variant ' + b.variant + ', cycle time ' + fixed(b.cycle_time, 4) + ' s, minimum clearance ' +
      mm(b.min_clearance) + ' mm (' + b.clearance_between + '; the cell keeps ' + mm(b.required_clearance) + ' mm from objects) (' +
      values.join(', ') + '); cell file '));
    var a = html('a', p, 'best.yaml');
    a.href = 'best.yaml';
    if (D.report_link) {
      p.appendChild(document.createTextNode(', '));
      var r = html('a', p, 'its full report');
      r.href = D.report_link;
      r.id = 'best-report';
    }
    p.appendChild(document.createTextNode('.'));
  }

  function table() {
    var SHOWN = 50;
    var order = D.rows.map(function (r, i) { return i; });
    order.sort(function (a, b) {
      var ra = D.rows[a], rb = D.rows[b];
      if (ok(ra) !== ok(rb)) return ok(ra) ? -1 : 1;
      if (ok(ra) && ra.cycle_time !== rb.cycle_time) return ra.cycle_time - rb.cycle_time;
      return a - b;  // stable
    });
    if (D.rows.length > SHOWN) document.getElementById('variants-title').textContent = 'Variants (the first ' + SHOWN + '; all in results.csv)';
    var t = document.getElementById('variants');
    var head = html('tr', t);
    ['variant'].concat(D.parameters.map(withUnit)).concat(['deployable', 'cycle time (s)', 'clearance (mm)', 'closest', 'torque ratio',
      'joint margin (rad or m)', 'reason']).forEach(function (h, i, all) {
      html('th', head, h, i >= all.length - 4 && (h === 'closest' || h === 'reason') ? 'l' : null);
    });
    order.slice(0, SHOWN).forEach(function (i) {
      var r = D.rows[i];
      var tr = html('tr', t, null, i === D.best ? 'best' : null);
      html('td', tr, String(r.variant));
      D.parameters.forEach(function (q, d) { html('td', tr, num(value(r, d))); });
      html('td', tr, r.deployable ? 'yes' : 'no', r.deployable ? null : 'no');
      html('td', tr, fixed(r.cycle_time, 4));
      html('td', tr, mm(r.min_clearance));
      html('td', tr, r.clearance_between, 'l');
      html('td', tr, fixed(r.peak_torque_ratio, 3));
      html('td', tr, fixed(r.joint_margin, 3));
      html('td', tr, r.reason, 'l');
    });
  }

  summary();
  heatMap(document.getElementById('heat'));
  paretoPlot(document.getElementById('pareto'));
  table();

  // Self-test for the browser test: #selftest.
  if (location.hash === '#selftest') {
    var heat = document.getElementById('heat');
    var link = document.getElementById('best-report');
    var labels = Array.prototype.map.call(document.querySelectorAll('svg text.label'), function (x) { return x.textContent; });
    var result = {
      errors: window.__errors,
      cells: heat.querySelectorAll('.cell').length,
      hatched: heat.querySelectorAll('.hatched').length,
      colour_bar: heat.querySelectorAll('.colour-bar').length === 1,
      axis_labels: labels,
      front: document.querySelectorAll('#pareto .front').length,
      rows: document.querySelectorAll('#variants tr').length - 1,
      best_report: link ? link.getAttribute('href') : null
    };
    document.getElementById('selftest').textContent = 'SELFTEST ' + JSON.stringify(result);
  }
})();
