// The report page's script: draws the plan in window.CELLPLAN_REPORT (report_data.js)
// as tables, SVG plots and a three.js view; #selftest makes it check itself.
(function () {
'use strict';
var R = window.CELLPLAN_REPORT;
var SVG = 'http://www.w3.org/2000/svg';
var COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf'];
function el(tag, attrs, text) { var e = document.createElement(tag); for (var k in attrs || {}) e.setAttribute(k, attrs[k]); if (text !== undefined) e.textContent = text; return e; }
function sv(tag, attrs) { var e = document.createElementNS(SVG, tag); for (var k in attrs || {}) e.setAttribute(k, attrs[k]); return e; }
function fmt(x, d) { return x === null || x === undefined ? '—' : Number(x).toFixed(d === undefined ? 3 : d); }
function row(table, cells, header) { var tr = el('tr'); cells.forEach(function (c, i) { tr.appendChild(el(header ? 'th' : 'td', i === 0 ? {'class': 'l'} : {}, c)); }); table.appendChild(tr); }

// Verdict, figures, points.
document.getElementById('title').textContent = 'cellplan report: ' + R.cell;
document.getElementById('file').textContent = R.file + ' — status ' + R.status;
var vd = document.getElementById('verdict');
vd.appendChild(el('div', {'class': R.verdict.deployable ? 'ok' : 'bad', id: 'verdict-text'}, R.verdict.text));
var ul = el('ul'); R.verdict.reasons.concat(R.warnings).forEach(function (r) { ul.appendChild(el('li', {}, r)); }); vd.appendChild(ul);
if (R.verdict.joints.length) {
  // Margins as check prints them: degrees, millimetres for a prismatic joint.
  var margin = function (j, x) { return x === null || x === undefined ? '—' : j.prismatic ? fmt(1e3 * x, 1) + ' mm' : fmt(x * 180 / Math.PI, 2) + ' deg'; };
  var jt = el('table'); row(jt, ['joint', 'margin to lower', 'margin to upper', 'peak |q̇|/v_max', 'peak |τ|/limit'], true);
  R.verdict.joints.forEach(function (j) { row(jt, [j.joint, margin(j, j.margin_to_lower), margin(j, j.margin_to_upper), fmt(j.velocity_ratio), fmt(j.torque_ratio)]); });
  vd.appendChild(jt);
}
var f = R.figures, ft = document.getElementById('figures');
row(ft, ['figure', 'value'], true);
row(ft, ['cycle time [s]', fmt(f.cycle_time)]);
row(ft, ['gain over the best alternative timed', f.gain_over_best_alternative === null ? '—' : fmt(100 * f.gain_over_best_alternative, 1) + ' %']);
row(ft, ['gain over the slowest alternative timed', f.gain_over_slowest_alternative === null ? '—' : fmt(100 * f.gain_over_slowest_alternative, 1) + ' %']);
row(ft, ['minimum clearance [m]', fmt(f.min_clearance, 4) + (f.min_clearance_bodies ? ' (' + f.min_clearance_bodies + ')' : '')]);
row(ft, ['support points inserted', String(f.insertions)]);
(f.events || []).forEach(function (e) { row(ft, ['gripper ' + e.event + ' at ' + e.point + ' [s]', fmt(e.time, 3) + ' for ' + fmt(e.duration, 3)]); });
if (f.peak_torque) R.joint_names.forEach(function (n, a) { row(ft, ['peak torque ' + n + ' [N·m] (limit)', fmt(f.peak_torque[a], 2) + ' (' + fmt(f.effort_limits[a], 1) + ')']); });
Object.keys(f.timings_ms).forEach(function (k) { row(ft, ['planning time: ' + k + ' [ms]', fmt(f.timings_ms[k], 2)]); });
var pt = document.getElementById('points');
row(pt, ['point', 'λ', 'kind', 'reachable', 'configurations', 'collision-free'], true);
R.support_points.forEach(function (p) {
  row(pt, [p.label, fmt(p.lambda), p.kind, p.reachable ? 'yes' : 'no: ' + p.unreachable.message, String(p.configurations), String(p.feasible.filter(function (x) { return x; }).length)]);
});

// Round tick values covering [lo, hi]: steps of 1, 2 or 5 times a power of ten, about n.
function niceTicks(lo, hi, n) {
  var raw = (hi - lo) / n, mag = Math.pow(10, Math.floor(Math.log10(raw))), step = mag;
  [1, 2, 5, 10].some(function (m) { step = m * mag; return step >= raw; });
  var out = [];
  for (var v = Math.ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) out.push(Math.abs(v) < 1e-12 * step ? 0 : v);
  return out;
}
function tickLabel(v) { var a = Math.abs(v); return a !== 0 && (a >= 1e4 || a < 1e-3) ? v.toExponential(1) : String(+v.toPrecision(4)); }

// A line plot as SVG: series over t, limits dashed, support-point times marked, ticks on
// both axes. The scale follows the data: a limit within one data span of it is drawn (and
// widens the scale), one farther away is named in the title as off scale.
function plot(parent, title, t, ys, limits, marks, labels, xlabel) {
  var W = 560, H = 250, L = 56, B = 40, T = 20, Rt = 10;
  var s = sv('svg', {width: W, height: H, 'class': 'plot'});
  var lo = Infinity, hi = -Infinity;
  ys.forEach(function (y) { y.forEach(function (v) { if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }); });
  if (!(hi >= lo)) { lo = 0; hi = 1; }
  var span = Math.max(hi - lo, 1e-9 + 1e-3 * Math.max(Math.abs(lo), Math.abs(hi)));
  // A limit is ±l, or a pair [lower, upper].
  function bounds(l) { if (l === null || l === undefined) return []; return (Array.isArray(l) ? l : [-Math.abs(l), Math.abs(l)]).filter(function (v) { return v !== null && isFinite(v); }); }
  var dlo = lo, dhi = hi, offscale = 0;
  function shown(v) { return v >= dlo - span && v <= dhi + span; }
  (limits || []).forEach(function (l) { bounds(l).forEach(function (v) { if (shown(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } else ++offscale; }); });
  var pad = 0.06 * (hi - lo || 1); lo -= pad; hi += pad;
  var t0 = t[0], t1 = t[t.length - 1] > t0 ? t[t.length - 1] : t0 + 1;
  function X(v) { return L + (v - t0) / (t1 - t0) * (W - L - Rt); }
  function Y(v) { return T + (hi - v) / (hi - lo) * (H - T - B); }
  s.appendChild(sv('rect', {x: L, y: T, width: W - L - Rt, height: H - T - B, fill: '#fff', stroke: '#999'}));
  niceTicks(lo, hi, 5).forEach(function (v) {
    s.appendChild(sv('line', {x1: L - 4, x2: W - Rt, y1: Y(v), y2: Y(v), stroke: '#eee'}));
    var e = sv('text', {x: L - 6, y: Y(v) + 4, 'text-anchor': 'end', 'class': 'tick ytick'}); e.textContent = tickLabel(v); s.appendChild(e);
  });
  niceTicks(t0, t1, 6).forEach(function (v) {
    s.appendChild(sv('line', {x1: X(v), x2: X(v), y1: H - B, y2: H - B + 4, stroke: '#999'}));
    var e = sv('text', {x: X(v), y: H - B + 15, 'text-anchor': 'middle', 'class': 'tick xtick'}); e.textContent = tickLabel(v); s.appendChild(e);
  });
  (marks || []).forEach(function (m) { s.appendChild(sv('line', {x1: X(m), x2: X(m), y1: T, y2: H - B, stroke: '#ddd'})); });
  if (lo < 0 && hi > 0) s.appendChild(sv('line', {x1: L, x2: W - Rt, y1: Y(0), y2: Y(0), stroke: '#bbb'}));
  ys.forEach(function (y, a) {
    var d = y.map(function (v, i) { return (i ? 'L' : 'M') + X(t[i]).toFixed(1) + ' ' + Y(v).toFixed(1); }).join(' ');
    s.appendChild(sv('path', {d: d, fill: 'none', stroke: COLORS[a % COLORS.length], 'stroke-width': 1.5, 'class': 'series'}));
    bounds(limits ? limits[a] : null).forEach(function (v) {
      if (!shown(v)) return;
      s.appendChild(sv('line', {x1: L, x2: W - Rt, y1: Y(v), y2: Y(v), stroke: COLORS[a % COLORS.length], 'stroke-dasharray': '4 3', 'class': 'limit'}));
    });
  });
  var tx = sv('text', {x: L, y: 14}); tx.textContent = title + (offscale ? ' (' + offscale + ' limit line(s) off scale)' : ''); s.appendChild(tx);
  var e1 = sv('text', {x: W - Rt, y: H - 4, 'text-anchor': 'end', 'class': 'axis-label'}); e1.textContent = xlabel || 't [s]'; s.appendChild(e1);
  (labels || R.joint_names).forEach(function (n, a) { var e = sv('text', {x: L + 8 + 60 * a, y: H - B - 6, fill: COLORS[a % COLORS.length], 'class': 'legend'}); e.textContent = n; s.appendChild(e); });
  parent.appendChild(s);
}
var plots = document.getElementById('plots');
if (R.trajectory) {
  var tr = R.trajectory;
  plot(plots, 'q(t) [rad], joint limits dashed', tr.t, tr.q, tr.lower.map(function (lo, a) { return [lo, tr.upper[a]]; }), tr.knots);
  plot(plots, 'q̇(t) [rad/s], ±v_max dashed', tr.t, tr.qd, tr.v_max, tr.knots);
  plot(plots, 'q̈(t) [rad/s²]' + (tr.a_max ? ', ±a_max dashed' : ''), tr.t, tr.qdd, tr.a_max, tr.knots);
  if (tr.tau) plot(plots, 'drive torques [N·m], ±effort limit dashed', tr.t, tr.tau, tr.effort, tr.knots);
  if (R.phase) {
    // The phase plane of the time-optimal timing: ṡ(s) under the maximum velocity curve.
    // Where q' = 0 on every joint the curve is unbounded: it is clipped for the plot.
    var ph = R.phase, top = 1.5 * Math.max.apply(null, ph.sd.concat([1e-9]));
    var ys = [ph.sd, ph.sd_max.map(function (v) { return Math.min(v, top); })], names = ['ṡ(s)', 'max. velocity curve'];
    plot(plots, 'phase plane ṡ(s) [1/s], support points marked', ph.s, ys, null, ph.knots, names, 's');
  }
} else {
  plots.appendChild(el('p', {'class': 'bad'}, 'Not planned: ' + R.diagnosis.join(' — ')));
}

// r–ζ projections of the configurations (Bild 10), the planned one bold.
// A section in the r–ζ plane at equal scale, with ticks in metres on both axes.
function frame2d(parent, W, H, xr, yr, draw) {
  var L = 50, B = 38, T = 10, Rt = 10;
  var s = sv('svg', {width: W, height: H, 'class': 'section'});
  s.appendChild(sv('rect', {x: 0, y: 0, width: W, height: H, fill: '#fff', stroke: '#999'}));
  var sx = (W - L - Rt) / (xr[1] - xr[0]), sy = (H - T - B) / (yr[1] - yr[0]), sc = Math.min(sx, sy);
  function X(v) { return L + (v - xr[0]) * sc; } function Y(v) { return H - B - (v - yr[0]) * sc; }
  draw(s, X, Y, sc);
  niceTicks(xr[0], xr[0] + (W - L - Rt) / sc, 6).forEach(function (v) {
    s.appendChild(sv('line', {x1: X(v), x2: X(v), y1: H - B, y2: H - B + 4, stroke: '#999'}));
    var e = sv('text', {x: X(v), y: H - B + 15, 'text-anchor': 'middle', 'class': 'tick xtick'}); e.textContent = tickLabel(v); s.appendChild(e);
  });
  niceTicks(yr[0], yr[0] + (H - T - B) / sc, 6).forEach(function (v) {
    s.appendChild(sv('line', {x1: L - 4, x2: L, y1: Y(v), y2: Y(v), stroke: '#999'}));
    var e = sv('text', {x: L - 6, y: Y(v) + 4, 'text-anchor': 'end', 'class': 'tick ytick'}); e.textContent = tickLabel(v); s.appendChild(e);
  });
  s.appendChild(sv('line', {x1: L, x2: W - Rt, y1: H - B, y2: H - B, stroke: '#999'}));
  s.appendChild(sv('line', {x1: L, x2: L, y1: T, y2: H - B, stroke: '#999'}));
  var ex = sv('text', {x: W - Rt, y: H - 4, 'text-anchor': 'end', 'class': 'axis-label'}); ex.textContent = 'r [m]'; s.appendChild(ex);
  var ey = sv('text', {x: 4, y: T + 10, 'class': 'axis-label'}); ey.textContent = 'ζ [m]'; s.appendChild(ey);
  parent.appendChild(s); return s;
}
if (R.arm_sections.length) {
  var rmax = 0.1, zmin = 0, zmax = 0.1;
  R.arm_sections.forEach(function (l) { l.forEach(function (poly) { (poly || []).forEach(function (p) { rmax = Math.max(rmax, p[0]); zmin = Math.min(zmin, p[1]); zmax = Math.max(zmax, p[1]); }); }); });
  frame2d(document.getElementById('arms'), 560, 420, [0, rmax * 1.05], [zmin, zmax * 1.05], function (s, X, Y) {
    var planned = R.graph && R.graph.planned;
    R.arm_sections.forEach(function (layer, k) {
      layer.forEach(function (poly, j) {
        if (!poly) return;  // not listed (large layers carry the first few and the planned one)
        var chosen = planned && planned[k] === j;
        s.appendChild(sv('polyline', {points: poly.map(function (p) { return X(p[0]).toFixed(1) + ',' + Y(p[1]).toFixed(1); }).join(' '),
          fill: 'none', stroke: chosen ? '#1f77b4' : COLORS[(j + 1) % COLORS.length], 'stroke-width': chosen ? 2.5 : 1, opacity: chosen ? 1 : 0.5, 'class': 'arm'}));
      });
    });
  });
}

// Γ_L: nodes per support point, edges free (grey), blocked (red), unchecked (dotted), the MINPATH (blue), the plan (green).
if (R.graph) {
  var g = R.graph, K = g.layer_sizes.length, S = Math.max.apply(null, g.layer_sizes);
  // Point labels under the layers: turned by 45° when they would not fit side by side,
  // and only every n-th where even that would overlap (long seams).
  var spacing = (Math.min(1100, 60 + 40 * K) - 60) / Math.max(1, K - 1), longest = 1;
  R.support_points.forEach(function (p) { longest = Math.max(longest, p.label.length); });
  var turned = spacing < 6.5 * longest + 6, every = Math.max(1, Math.ceil(16 / spacing));
  var labelSpace = turned ? Math.min(160, 4.8 * longest + 16) : 22;
  var GW = Math.min(1100, 60 + 40 * K), GH = 40 + 50 * S + labelSpace;
  var gs = sv('svg', {width: GW, height: GH}); gs.appendChild(sv('rect', {x: 0, y: 0, width: GW, height: GH, fill: '#fff', stroke: '#999'}));
  var gx = function (k) { return 30 + k * (GW - 60) / Math.max(1, K - 1); }, gy = function (j) { return 30 + j * 50; };
  g.edges.forEach(function (e) {
    var st = e[3];
    gs.appendChild(sv('line', {x1: gx(e[0]), y1: gy(e[1]), x2: gx(e[0] + 1), y2: gy(e[2]), stroke: st === 2 ? '#d62728' : st === 1 ? '#999' : '#ccc',
      'stroke-dasharray': st === 0 ? '2 3' : '', 'stroke-width': st === 2 ? 1.5 : 1, 'class': 'edge'}));
  });
  [[g.minpath, '#1f77b4', 4], [g.planned, '#2ca02c', 2]].forEach(function (p) {
    if (!p[0]) return;
    for (var k = 0; k + 1 < p[0].length; ++k) gs.appendChild(sv('line', {x1: gx(k), y1: gy(p[0][k]), x2: gx(k + 1), y2: gy(p[0][k + 1]), stroke: p[1], 'stroke-width': p[2]}));
  });
  g.layer_sizes.forEach(function (n, k) {
    for (var j = 0; j < n; ++j) {
      var free = R.support_points[k].feasible[j];
      gs.appendChild(sv('circle', {cx: gx(k), cy: gy(j), r: 5, fill: free ? '#fff' : '#d62728', stroke: '#333', 'class': 'node'}));
    }
    if (k !== K - 1 && (k % every !== 0 || K - 1 - k < every)) return;  // the last point always, its neighbours not
    var ly = 30 + 50 * (S - 1) + 22;
    var t = turned ? sv('text', {x: gx(k) + 3, y: ly, 'text-anchor': 'end', transform: 'rotate(-45 ' + (gx(k) + 3) + ' ' + ly + ')', 'class': 'point-label'})
                   : sv('text', {x: gx(k), y: ly + 4, 'text-anchor': 'middle', 'class': 'point-label'});
    t.textContent = R.support_points[k].label; gs.appendChild(t);
  });
  document.getElementById('graph').appendChild(gs);
  document.getElementById('graph').appendChild(el('div', {'class': 'note'}, 'Nodes: configuration j = 1, 2, … from the top at each support point (red: in collision). Edges: free grey, blocked red, unchecked dotted (lazy checking). Blue: MINPATH; green: the planned (fastest) sequence.' +
    (g.edges_listed < g.edges_total ? ' Γ_L has ' + g.edges_total + ' edges; the ' + g.edges_listed + ' checked ones are drawn (blocked first).' : '')));
}

// The workspace section with C and its support points.
var W = R.workspace;
if (W && W.cells.length) {
  var rr = [W.r_min, W.r_min + W.cells.length * W.resolution], zz = [W.zeta_min, W.zeta_min + W.cells[0].length * W.resolution];
  frame2d(document.getElementById('workspace'), 560, 480, rr, zz, function (s, X, Y, sc) {
    W.cells.forEach(function (col, i) { col.forEach(function (c, j) {
      if (c) s.appendChild(sv('rect', {x: X(W.r_min + i * W.resolution), y: Y(W.zeta_min + (j + 1) * W.resolution), width: W.resolution * sc + 0.5, height: W.resolution * sc + 0.5, fill: '#dde6f0'}));
    }); });
    s.appendChild(sv('polyline', {points: R.curve.map(function (p) { return X(Math.hypot(p[0], p[1])).toFixed(1) + ',' + Y(p[2]).toFixed(1); }).join(' '), fill: 'none', stroke: '#555', 'stroke-width': 1.5}));
    R.support_points.forEach(function (p) {
      s.appendChild(sv('circle', {cx: X(Math.hypot(p.position[0], p.position[1])), cy: Y(p.position[2]), r: 3,
        fill: p.kind === 'inserted' ? '#ff7f0e' : p.kind === 'proposed' ? '#2ca02c' : '#1f77b4'}));
    });
  });
}

// The 3-D view.
var view = {ok: false};
function setup3d() {
  if (typeof THREE === 'undefined') { document.getElementById('view').appendChild(el('p', {'class': 'bad'}, 'three.js is not available: no 3-D view.')); return; }
  var canvas = document.getElementById('canvas');
  var renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
  var scene = new THREE.Scene(); scene.background = new THREE.Color(0xf4f4f4);
  // The camera fitted to the cell: the box around the objects, the curve and the arm's
  // link origins over the motion, seen from the front right and above.
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(x, y, z) { var p = [x, y, z]; for (var a = 0; a < 3; ++a) { lo[a] = Math.min(lo[a], p[a]); hi[a] = Math.max(hi[a], p[a]); } }
  R.objects.forEach(function (o) { for (var i = 0; i + 2 < o.mesh.vertices.length; i += 3) grow(o.mesh.vertices[i], o.mesh.vertices[i + 1], o.mesh.vertices[i + 2]); });
  R.curve.forEach(function (p) { grow(p[0], p[1], p[2]); });
  R.frames.forEach(function (fr) { fr.forEach(function (m) { grow(m[12], m[13], m[14]); }); });
  grow(0, 0, 0);
  var centre = [0, 1, 2].map(function (a) { return 0.5 * (lo[a] + hi[a]); });
  var size = Math.max(0.2, Math.sqrt([0, 1, 2].reduce(function (s, a) { return s + (hi[a] - lo[a]) * (hi[a] - lo[a]); }, 0)));
  var camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, size / 500, size * 20);
  var dir = new THREE.Vector3(1.3, -1.1, 1.0).normalize().multiplyScalar(1.5 * size);
  camera.up.set(0, 0, 1); camera.position.set(centre[0] + dir.x, centre[1] + dir.y, centre[2] + dir.z);
  var controls = new THREE.OrbitControls(camera, renderer.domElement); controls.target.set(centre[0], centre[1], centre[2]); controls.update();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  var sun = new THREE.DirectionalLight(0xffffff, 0.75); sun.position.set(2, -1.5, 3); scene.add(sun);
  var span = Math.ceil(2 * Math.max(hi[0] - lo[0], hi[1] - lo[1], 0.4) * 5) / 5;  // a floor grid of 0.1 m cells under the cell
  var grid = new THREE.GridHelper(span, Math.round(span / 0.1), 0xbbbbbb, 0xdddddd); grid.rotation.x = Math.PI / 2;
  grid.position.set(centre[0], centre[1], Math.min(0, lo[2])); scene.add(grid);
  function geometry(m) {
    var geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
    geo.setIndex(m.triangles); geo.computeVertexNormals(); return geo;
  }
  var links = R.links.map(function (l, i) {
    var group = new THREE.Group(); group.matrixAutoUpdate = false;
    var mat = new THREE.MeshLambertMaterial({color: [0xe08a2c, 0x4c78a8, 0x72b7b2, 0x54a24b, 0xb279a2][i % 5]});
    l.meshes.forEach(function (m) { group.add(new THREE.Mesh(geometry(m), mat)); });
    scene.add(group); return group;
  });
  R.objects.forEach(function (o) { scene.add(new THREE.Mesh(geometry(o.mesh), new THREE.MeshLambertMaterial({color: 0x9a9a9a, transparent: true, opacity: 0.85}))); });
  var cg = new THREE.BufferGeometry(); cg.setAttribute('position', new THREE.Float32BufferAttribute([].concat.apply([], R.curve), 3));
  scene.add(new THREE.Line(cg, new THREE.LineBasicMaterial({color: 0x444444})));
  R.support_points.forEach(function (p) {
    var s = new THREE.Mesh(new THREE.SphereBufferGeometry(0.007, 12, 8), new THREE.MeshBasicMaterial({color: p.kind === 'inserted' ? 0xff7f0e : p.kind === 'proposed' ? 0x2ca02c : 0x1f77b4}));
    s.position.set(p.position[0], p.position[1], p.position[2]); scene.add(s);
  });
  var slider = document.getElementById('slider'), label = document.getElementById('time'), play = document.getElementById('play');
  slider.max = String(R.frames.length - 1);
  var frame = 0, playing = false, last = null;
  function setFrame(i) {
    frame = Math.max(0, Math.min(R.frames.length - 1, i));
    links.forEach(function (link, k) { link.matrix.fromArray(R.frames[frame][k]); link.matrixWorldNeedsUpdate = true; });
    slider.value = String(frame); label.textContent = 't = ' + Number(R.frame_times[frame] || 0).toFixed(3) + ' s';
    renderer.render(scene, camera);
  }
  slider.addEventListener('input', function () { setFrame(parseInt(slider.value, 10)); });
  play.addEventListener('click', function () { playing = !playing; play.textContent = playing ? 'Pause' : 'Play'; last = null; if (playing && frame >= R.frames.length - 1) setFrame(0); });
  controls.addEventListener('change', function () { renderer.render(scene, camera); });
  function tick(now) {
    if (playing && R.frames.length > 1) {
      if (last !== null) {
        var t = (R.frame_times[frame] || 0) + (now - last) / 1000, i = frame;
        while (i + 1 < R.frames.length && R.frame_times[i + 1] <= t) ++i;
        if (i === frame && i + 1 >= R.frames.length) { playing = false; play.textContent = 'Play'; } else setFrame(i === frame ? i + 1 : i);
      }
      last = now;
    }
    requestAnimationFrame(tick);
  }
  setFrame(0); requestAnimationFrame(tick);
  view = {ok: true, renderer: renderer, links: links, setFrame: setFrame, slider: slider};
}
setup3d();

// Self-test for the browser test: #selftest.
if (location.hash === '#selftest') {
  // Every time plot: ticks on both axes, and each legend entry in its series' colour.
  var axes_ok = true, legend_ok = true;
  document.querySelectorAll('svg.section').forEach(function (svg) {
    if (svg.querySelectorAll('text.ytick').length < 2 || svg.querySelectorAll('text.xtick').length < 2 ||
        svg.querySelectorAll('text.axis-label').length < 2) axes_ok = false;
  });
  document.querySelectorAll('#plots svg.plot').forEach(function (svg) {
    if (svg.querySelectorAll('text.ytick').length < 3 || svg.querySelectorAll('text.xtick').length < 3) axes_ok = false;
    var series = svg.querySelectorAll('path.series'), legend = svg.querySelectorAll('text.legend');
    legend.forEach(function (e, a) {
      var stroke = series[a] ? series[a].getAttribute('stroke') : null;
      if (!stroke || getComputedStyle(e).fill !== getComputedStyle(series[a]).stroke) legend_ok = false;
    });
  });
  // The graph's point labels: none overlaps another. Side by side, their boxes do not
  // meet; turned by 45°, parallel lines of 11 px text need their anchors 16 px apart.
  var labels = Array.prototype.slice.call(document.querySelectorAll('#graph text.point-label'));
  var overlaps = 0;
  for (var i = 0; i + 1 < labels.length; ++i) {
    var a = labels[i], b = labels[i + 1];
    if (a.getAttribute('transform')) {
      if (parseFloat(b.getAttribute('x')) - parseFloat(a.getAttribute('x')) < 15.5) ++overlaps;
    } else if (a.getBoundingClientRect().right > b.getBoundingClientRect().left + 0.5) {
      ++overlaps;
    }
  }
  var result = {errors: window.__errors.slice(), plots: document.querySelectorAll('#plots svg path.series').length,
                axes: axes_ok, legend_colours: legend_ok, graph_labels: labels.length, graph_label_overlaps: overlaps,
                svgs: document.querySelectorAll('svg').length, verdict: document.getElementById('verdict-text').textContent,
                view: view.ok};
  if (view.ok) {
    var gl = view.renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    var drawn = 0; for (var p = 0; p < px.length; p += 4) { if (Math.abs(px[p] - 244) + Math.abs(px[p + 1] - 244) + Math.abs(px[p + 2] - 244) > 24) ++drawn; }
    result.canvas_nonblank = drawn / (w * h);
    var hand = view.links.length - 1;
    view.slider.value = '0'; view.slider.dispatchEvent(new Event('input'));
    var firstPose = view.links[hand].matrix.elements.slice();
    view.slider.value = String(R.frames.length - 1); view.slider.dispatchEvent(new Event('input'));
    var lastPose = view.links[hand].matrix.elements.slice(), diff = 0;
    for (var k = 0; k < 16; ++k) diff = Math.max(diff, Math.abs(firstPose[k] - lastPose[k]));
    result.pose_change = diff; result.frames = R.frames.length;
  }
  document.getElementById('selftest').textContent = 'SELFTEST ' + JSON.stringify(result);
}
})();
