// The report page: a hand-written 3D canvas view with replay, 2D plots and tables, all fed by
// the JSON document swarm_report inlines into #report-data. No network, no libraries.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('report-data').textContent);
  const vehicles = data.vehicles;
  // One colour per vehicle id, chosen by swarm_report (the MCAP export uses the same).
  const colors = vehicles.map((v) => v.color);
  const t0 = data.time_range[0];
  const t1 = data.time_range[1];
  let now = t1;

  function el(tag, text, cls) {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    if (cls) e.className = cls;
    return e;
  }
  function fmt(v, digits) {
    return typeof v === 'number' && isFinite(v) ? v.toFixed(digits === undefined ? 2 : digits) : '–';
  }
  function fitCanvas(c) {
    const dpr = window.devicePixelRatio || 1;
    c.width = Math.max(1, Math.round(c.clientWidth * dpr));
    c.height = Math.max(1, Math.round(c.clientHeight * dpr));
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    return { g: g, w: c.clientWidth, h: c.clientHeight };
  }

  // ---- flown positions at a wall time (seconds since the header's start_time_s) ----
  function positionAt(track, t) {
    if (track.length === 0) return null;
    if (t <= track[0][0]) return track[0].slice(1);
    const last = track[track.length - 1];
    if (t >= last[0]) return last.slice(1);
    let lo = 0;
    let hi = track.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (track[mid][0] <= t) lo = mid; else hi = mid;
    }
    const a = track[lo];
    const b = track[hi];
    const w = b[0] > a[0] ? (t - a[0]) / (b[0] - a[0]) : 1;
    return [a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), a[3] + w * (b[3] - a[3])];
  }

  // ---- 3D view: orbit camera, perspective projection onto a 2D canvas ----
  const canvas3d = document.getElementById('view3d');
  const bmin = data.bounds.min;
  const bmax = data.bounds.max;
  const center = [0, 1, 2].map((k) => (bmin[k] + bmax[k]) / 2);
  const extent = Math.hypot(bmax[0] - bmin[0], bmax[1] - bmin[1], bmax[2] - bmin[2]);
  const cam = { yaw: -1.2, pitch: 0.7, dist: extent * 0.8 };
  let frame = null;
  const markers = [];
  const scene = { boundsEdges: 0, axes: [], gridLines: 0, cloudPoints: 0, timedDrawn: 0 };
  const gridStep = niceStep(Math.max(bmax[0] - bmin[0], bmax[1] - bmin[1]) / 4);

  function cameraBasis() {
    const cp = Math.cos(cam.pitch);
    const eye = [center[0] + cam.dist * cp * Math.cos(cam.yaw), center[1] + cam.dist * cp * Math.sin(cam.yaw),
      center[2] + cam.dist * Math.sin(cam.pitch)];
    const f = [center[0] - eye[0], center[1] - eye[1], center[2] - eye[2]];
    const fl = Math.hypot(f[0], f[1], f[2]);
    for (let k = 0; k < 3; ++k) f[k] /= fl;
    const r = [f[1], -f[0], 0];
    const rl = Math.hypot(r[0], r[1]) || 1;
    r[0] /= rl; r[1] /= rl;
    const u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
    return { eye: eye, f: f, r: r, u: u };
  }
  function makeProjector(w, h) {
    const b = cameraBasis();
    const focal = h / (2 * Math.tan(0.45));
    return function (p) {
      const d = [p[0] - b.eye[0], p[1] - b.eye[1], p[2] - b.eye[2]];
      const z = d[0] * b.f[0] + d[1] * b.f[1] + d[2] * b.f[2];
      if (z < 0.05) return null;
      const x = d[0] * b.r[0] + d[1] * b.r[1] + d[2] * b.r[2];
      const y = d[0] * b.u[0] + d[1] * b.u[1] + d[2] * b.u[2];
      return [w / 2 + (focal * x) / z, h / 2 - (focal * y) / z, z];
    };
  }
  function polyline(g, proj, pts, close) {
    let started = false;
    for (const p of pts) {
      const s = proj(p);
      if (!s) { started = false; continue; }
      if (started) g.lineTo(s[0], s[1]); else g.moveTo(s[0], s[1]);
      started = true;
    }
    if (close && started) g.closePath();
  }
  function boxEdges(mn, mx) {
    const c = (i) => [(i & 1) ? mx[0] : mn[0], (i & 2) ? mx[1] : mn[1], (i & 4) ? mx[2] : mn[2]];
    const faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]];
    return faces.map((f) => f.map(c));
  }
  function circle(cx, cy, z, r) {
    const pts = [];
    for (let i = 0; i < 20; ++i) {
      const a = (i / 20) * 2 * Math.PI;
      pts.push([cx + r * Math.cos(a), cy + r * Math.sin(a), z]);
    }
    return pts;
  }
  // A solid shifted by d (box corners, sphere centre, cylinder base).
  function moved(shape, d) {
    const add = (p) => p.map((v, k) => v + d[k]);
    if (shape.box) return { box: { min: add(shape.box.min), max: add(shape.box.max) } };
    if (shape.sphere) return { sphere: Object.assign({}, shape.sphere, { center: add(shape.sphere.center) }) };
    if (shape.cylinder) return { cylinder: Object.assign({}, shape.cylinder, { base: add(shape.cylinder.base) }) };
    return shape;
  }
  function drawObstacle(g, proj, o) {
    g.beginPath();
    if (o.box) {
      for (const face of boxEdges(o.box.min, o.box.max)) polyline(g, proj, face, true);
    } else if (o.cylinder) {
      const c = o.cylinder;
      const lo = circle(c.base[0], c.base[1], c.base[2], c.radius_m);
      const hi = circle(c.base[0], c.base[1], c.base[2] + c.height_m, c.radius_m);
      polyline(g, proj, lo, true);
      polyline(g, proj, hi, true);
      for (let i = 0; i < lo.length; i += 5) polyline(g, proj, [lo[i], hi[i]], false);
    } else if (o.sphere) {
      const s = o.sphere;
      polyline(g, proj, circle(s.center[0], s.center[1], s.center[2], s.radius_m), true);
    }
    g.fill();
    g.stroke();
  }
  // Ground grid on the bounds' floor, cells of gridStep metres.
  function drawGrid(g, proj) {
    g.strokeStyle = 'rgba(0,0,0,0.12)';
    g.lineWidth = 1;
    g.beginPath();
    let n = 0;
    const z = bmin[2];
    for (let x = Math.ceil(bmin[0] / gridStep) * gridStep; x <= bmax[0] + 1e-9; x += gridStep, ++n)
      polyline(g, proj, [[x, bmin[1], z], [x, bmax[1], z]], false);
    for (let y = Math.ceil(bmin[1] / gridStep) * gridStep; y <= bmax[1] + 1e-9; y += gridStep, ++n)
      polyline(g, proj, [[bmin[0], y, z], [bmax[0], y, z]], false);
    g.stroke();
    scene.gridLines = n;
  }
  // The x, y, z axes from the bounds' minimum corner along the box, ticks labelled in metres.
  function drawAxes(g, proj) {
    const names = ['x', 'y', 'z'];
    const hues = ['#d32f2f', '#388e3c', '#1976d2'];
    scene.axes = [];
    g.font = '11px sans-serif';
    for (let k = 0; k < 3; ++k) {
      const end = bmin.slice();
      end[k] = bmax[k];
      g.strokeStyle = hues[k];
      g.fillStyle = hues[k];
      g.lineWidth = 2;
      g.beginPath();
      polyline(g, proj, [bmin, end], false);
      g.stroke();
      const step = niceStep(bmax[k] - bmin[k]);
      const ticks = [];
      for (let v = Math.ceil(bmin[k] / step) * step; v <= bmax[k] + 1e-9; v += step) {
        const p = bmin.slice();
        p[k] = v;
        const s = proj(p);
        if (!s) continue;
        g.fillRect(s[0] - 1.5, s[1] - 1.5, 3, 3);
        g.fillText(String(+v.toFixed(3)), s[0] + 3, s[1] + 12);
        ticks.push(v);
      }
      const s = proj(end);
      if (s) g.fillText(names[k] + ' [m]', s[0] + 6, s[1] - 4);
      scene.axes.push({ name: names[k], ticks: ticks });
    }
  }
  // The 12 edges of the bounds box.
  function drawBounds(g, proj) {
    const c = (i) => [(i & 1) ? bmax[0] : bmin[0], (i & 2) ? bmax[1] : bmin[1], (i & 4) ? bmax[2] : bmin[2]];
    g.lineWidth = 1;
    g.strokeStyle = '#999';
    g.beginPath();
    let n = 0;
    for (let i = 0; i < 8; ++i) {
      for (let axis = 1; axis <= 4; axis <<= 1) {
        if (i & axis) continue;
        polyline(g, proj, [c(i), c(i | axis)], false);
        ++n;
      }
    }
    g.stroke();
    scene.boundsEdges = n;
  }
  function drawCloud(g, proj) {
    scene.cloudPoints = 0;
    if (!document.getElementById('show-cloud').checked) return;
    g.fillStyle = 'rgba(110,80,50,0.55)';
    for (const p of data.point_cloud.points) {
      const s = proj(p);
      if (!s) continue;
      g.fillRect(s[0] - 1, s[1] - 1, 2, 2);
      ++scene.cloudPoints;
    }
  }
  function draw3d() {
    if (!frame) frame = fitCanvas(canvas3d);
    const g = frame.g;
    const w = frame.w;
    const h = frame.h;
    g.clearRect(0, 0, w, h);
    const proj = makeProjector(w, h);
    drawGrid(g, proj);
    drawBounds(g, proj);
    drawAxes(g, proj);
    drawCloud(g, proj);
    if (document.getElementById('show-roadmap').checked) {
      const nodes = data.roadmap.nodes;
      g.strokeStyle = 'rgba(40,90,200,0.07)';
      g.beginPath();
      for (const e of data.roadmap.edges) polyline(g, proj, [nodes[e[0]], nodes[e[1]]], false);
      g.stroke();
    }
    g.fillStyle = 'rgba(120,120,135,0.12)';
    g.strokeStyle = 'rgba(80,80,95,0.7)';
    for (const o of data.obstacles) drawObstacle(g, proj, o);
    scene.timedDrawn = 0;
    g.fillStyle = 'rgba(220,90,30,0.18)';
    g.strokeStyle = 'rgba(200,70,20,0.9)';
    for (const o of data.timed_obstacles) {
      if (now < o.from_s || (o.until_s !== null && now >= o.until_s) || !o.shape) continue;
      drawObstacle(g, proj, moved(o.shape, o.velocity_wall_mps.map((v) => v * (now - o.ref_s))));
      ++scene.timedDrawn;
    }
    const planned = document.getElementById('show-planned').checked;
    markers.length = 0;
    vehicles.forEach((v, i) => {
      g.strokeStyle = colors[i];
      if (planned && v.final) {
        g.setLineDash([4, 4]);
        g.lineWidth = 1;
        g.beginPath();
        polyline(g, proj, v.final.p, false);
        g.stroke();
        g.setLineDash([]);
      }
      g.lineWidth = 2;
      g.beginPath();
      polyline(g, proj, v.track.map((s) => [s[1], s[2], s[3]]), false);
      g.stroke();
      g.fillStyle = colors[i];
      for (const end of [v.start, v.goal]) {
        const s = proj(end);
        if (s) g.fillRect(s[0] - 3, s[1] - 3, 6, 6);
      }
    });
    vehicles.forEach((v, i) => {
      const p = positionAt(v.track, now);
      if (!p) return;
      const s = proj(p);
      markers.push({ id: v.id, color: colors[i], x: p[0], y: p[1], z: p[2], sx: s ? s[0] : null, sy: s ? s[1] : null });
      if (!s) return;
      g.fillStyle = colors[i];
      g.strokeStyle = '#000';
      g.lineWidth = 1;
      g.beginPath();
      g.arc(s[0], s[1], 7, 0, 2 * Math.PI);
      g.fill();
      g.stroke();
      g.fillStyle = '#000';
      g.font = '12px sans-serif';
      g.fillText(String(v.id), s[0] + 9, s[1] - 6);
    });
  }

  let drag = null;
  canvas3d.addEventListener('mousedown', (e) => { drag = [e.clientX, e.clientY]; });
  window.addEventListener('mouseup', () => { drag = null; });
  window.addEventListener('mousemove', (e) => {
    if (!drag) return;
    cam.yaw -= (e.clientX - drag[0]) * 0.008;
    cam.pitch = Math.max(-1.5, Math.min(1.5, cam.pitch + (e.clientY - drag[1]) * 0.008));
    drag = [e.clientX, e.clientY];
    draw3d();
  });
  canvas3d.addEventListener('wheel', (e) => {
    e.preventDefault();
    cam.dist = Math.max(extent * 0.1, Math.min(extent * 5, cam.dist * Math.exp(e.deltaY * 0.001)));
    draw3d();
  }, { passive: false });

  // ---- 2D plots ----
  function niceStep(span) {
    if (!(span > 0)) return 1;
    const raw = span / 5;
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  function plot(c, opts) {
    const f = fitCanvas(c);
    const g = f.g;
    const pad = { l: 46, r: 10, t: 20, b: 32 };
    const pw = f.w - pad.l - pad.r;
    const ph = f.h - pad.t - pad.b;
    let [xa, xb] = opts.xrange;
    let ya = Infinity;
    let yb = -Infinity;
    for (const s of opts.series) for (const y of s.y) if (isFinite(y)) { ya = Math.min(ya, y); yb = Math.max(yb, y); }
    for (const l of opts.hlines || []) { ya = Math.min(ya, l.y); yb = Math.max(yb, l.y); }
    if (!isFinite(ya)) { ya = 0; yb = 1; }
    if (yb - ya < 1e-6) { ya -= 0.5; yb += 0.5; }
    const margin = (yb - ya) * 0.05;
    ya -= margin; yb += margin;
    if (xb - xa < 1e-9) xb = xa + 1;
    const X = (x) => pad.l + ((x - xa) / (xb - xa)) * pw;
    const Y = (y) => pad.t + ph - ((y - ya) / (yb - ya)) * ph;
    g.clearRect(0, 0, f.w, f.h);
    g.font = '11px sans-serif';
    g.strokeStyle = '#eee';
    g.fillStyle = '#555';
    g.lineWidth = 1;
    const xs = niceStep(xb - xa);
    for (let x = Math.ceil(xa / xs) * xs; x <= xb; x += xs) {
      g.beginPath(); g.moveTo(X(x), pad.t); g.lineTo(X(x), pad.t + ph); g.stroke();
      g.fillText(String(+x.toFixed(6)), X(x) - 8, pad.t + ph + 14);
    }
    const ys = niceStep(yb - ya);
    for (let y = Math.ceil(ya / ys) * ys; y <= yb; y += ys) {
      g.beginPath(); g.moveTo(pad.l, Y(y)); g.lineTo(pad.l + pw, Y(y)); g.stroke();
      g.fillText(String(+y.toFixed(6)), 4, Y(y) + 4);
    }
    g.strokeStyle = '#888';
    g.strokeRect(pad.l, pad.t, pw, ph);
    g.fillStyle = '#222';
    g.fillText(opts.title, pad.l, 13);
    g.fillText(opts.xlabel, pad.l + pw - 90, f.h - 4);
    for (const l of opts.hlines || []) {
      g.strokeStyle = l.color;
      g.setLineDash([6, 4]);
      g.beginPath(); g.moveTo(pad.l, Y(l.y)); g.lineTo(pad.l + pw, Y(l.y)); g.stroke();
      g.setLineDash([]);
      g.fillStyle = l.color;
      g.fillText(l.label, pad.l + 4, Y(l.y) - 3);
    }
    g.save();
    g.beginPath(); g.rect(pad.l, pad.t, pw, ph); g.clip();
    for (const s of opts.series) {
      g.strokeStyle = s.color;
      g.lineWidth = 1.5;
      g.beginPath();
      s.x.forEach((x, k) => { if (k) g.lineTo(X(x), Y(s.y[k])); else g.moveTo(X(x), Y(s.y[k])); });
      g.stroke();
    }
    if (opts.cursor !== undefined) {
      g.strokeStyle = '#000';
      g.beginPath(); g.moveTo(X(opts.cursor), pad.t); g.lineTo(X(opts.cursor), pad.t + ph); g.stroke();
    }
    g.restore();
  }

  const xyzCanvases = [];
  function buildXyz() {
    const grid = document.getElementById('xyz-plots');
    for (const rev of ['initial', 'final']) {
      for (let k = 0; k < 3; ++k) {
        const c = el('canvas', undefined, 'plot');
        grid.appendChild(c);
        xyzCanvases.push({ c: c, rev: rev, k: k });
      }
    }
  }
  function drawXyz() {
    let tmax = 0;
    for (const v of vehicles) for (const rev of ['initial', 'final']) if (v[rev]) tmax = Math.max(tmax, v[rev].t[v[rev].t.length - 1]);
    for (const p of xyzCanvases) {
      const series = [];
      vehicles.forEach((v, i) => {
        const r = v[p.rev];
        if (r) series.push({ x: r.t, y: r.p.map((q) => q[p.k]), color: colors[i] });
      });
      plot(p.c, {
        title: 'xyz'[p.k] + ' [m], ' + (p.rev === 'initial' ? 'before scaling (first revision)' : 'after scaling (last revision)'),
        xlabel: 'simulated time [s]', xrange: [0, tmax], series: series,
      });
    }
  }
  function drawSeparation() {
    const sep = data.separation;
    plot(document.getElementById('separation'), {
      title: 'min pairwise separation [m]', xlabel: 'wall time [s]', xrange: [t0, t1],
      series: [{ x: sep.t, y: sep.d, color: '#1565c0' }],
      hlines: [
        { y: data.required_separation_m, color: '#c62828', label: 'required ' + fmt(data.required_separation_m) + ' m' },
        { y: 2 * data.vehicle_radius_m, color: '#777', label: '2·r_u ' + fmt(2 * data.vehicle_radius_m) + ' m' },
      ],
      cursor: now,
    });
  }

  // ---- legends: one swatch per vehicle id, next to the 3D view and the plots ----
  function buildLegends() {
    for (const id of ['legend-3d', 'legend-xyz']) {
      const row = document.getElementById(id);
      vehicles.forEach((v, i) => {
        const entry = el('span', undefined, 'legend-entry');
        entry.dataset.vehicle = String(v.id);
        const dot = el('span', undefined, 'legend');
        dot.style.background = colors[i];
        entry.appendChild(dot);
        entry.appendChild(document.createTextNode('vehicle ' + v.id));
        row.appendChild(entry);
      });
    }
    document.getElementById('grid-step').textContent = String(+gridStep.toFixed(3));
    const pc = data.point_cloud;
    document.getElementById('cloud-info').textContent = pc.points.length
      ? 'Point-cloud obstacles are drawn as ' + pc.points.length + ' voxel centres (' + fmt(pc.voxel_m, 2) +
        ' m cells) of their ' + pc.input_points + ' points.'
      : 'This run has no point-cloud obstacle.';
  }

  // ---- tables ----
  function buildTables() {
    const r = data.report || {};
    document.getElementById('title').textContent = 'Swarm report: ' + data.scenario;
    document.title = 'Swarm report: ' + data.scenario;
    document.getElementById('summary').textContent = [
      'arrived ' + (r.arrived !== undefined ? r.arrived : '?') + '/' + vehicles.length,
      'collisions ' + (r.collisions !== undefined ? r.collisions : '?'),
      'min separation ' + fmt(r.min_separation_m) + ' m (required ' + fmt(data.required_separation_m) + ' m)',
      'makespan ' + fmt(r.makespan_s, 1) + ' s simulated',
      'time scale ' + data.time_scale,
      'source ' + data.source,
    ].join(' · ');
    const t = document.getElementById('vehicles');
    const head = el('tr');
    for (const h of ['vehicle', 'phase', 'arrival [s, simulated]', 'stretch factor', 'trajectory messages', 'state messages'])
      head.appendChild(el('th', h));
    t.appendChild(head);
    vehicles.forEach((v, i) => {
      const tr = el('tr');
      const id = el('td');
      const dot = el('span', undefined, 'legend');
      dot.style.background = colors[i];
      id.appendChild(dot);
      id.appendChild(document.createTextNode(String(v.id)));
      tr.appendChild(id);
      for (const c of [v.phase, fmt(v.arrival_time_s), fmt(v.stretch_factor, 3), v.trajectory_messages, v.state_messages])
        tr.appendChild(el('td', String(c)));
      t.appendChild(tr);
    });
    const knots = document.getElementById('knots');
    for (const v of vehicles) {
      const rows = [['initial', v.initial], ['final', v.final]].filter((x) => x[1]);
      if (!rows.length) continue;
      const n = Math.max.apply(null, rows.map((x) => x[1].knots.length));
      const wrap = el('div', undefined, 'knot-table');
      const tab = el('table');
      const hr = el('tr');
      hr.appendChild(el('th', 'vehicle ' + v.id));
      for (let k = 0; k < n; ++k) hr.appendChild(el('th', 'u' + k));
      tab.appendChild(hr);
      for (const [name, rev] of rows) {
        const tr = el('tr');
        tr.appendChild(el('th', name + ' (rev ' + rev.revision + ')'));
        for (let k = 0; k < n; ++k) tr.appendChild(el('td', k < rev.knots.length ? fmt(rev.knots[k]) : ''));
        tab.appendChild(tr);
      }
      wrap.appendChild(tab);
      knots.appendChild(wrap);
    }
    // The run's final knots beside a published table (scenario reference_knots), when it has one.
    const ref = data.reference_knots;
    if (ref) {
      document.getElementById('reference-section').hidden = false;
      document.getElementById('reference-title').textContent = 'Knot vectors: ours vs ' + ref.source;
      document.getElementById('reference-decimals').textContent = String(ref.decimals);
      const n = Math.max.apply(null, ref.vehicles.map((r) => Math.max(r.reference.length, r.ours ? r.ours.length : 0)));
      const tol = 0.5 / Math.pow(10, ref.decimals);  // as config::ReferenceKnots::matches
      const wrap = el('div', undefined, 'knot-table');
      const tab = el('table', undefined, 'reference-table');
      const hr = el('tr');
      for (const h of ['vehicle', 'knots']) hr.appendChild(el('th', h));
      for (let k = 0; k < n; ++k) hr.appendChild(el('th', 'u' + k));
      hr.appendChild(el('th', 'match'));
      tab.appendChild(hr);
      for (const r of ref.vehicles) {
        const rows = [['ours' + (r.revision === null ? '' : ' (rev ' + r.revision + ')'), r.ours || []], [ref.source, r.reference]];
        rows.forEach(([name, values], i) => {
          const tr = el('tr');
          if (i === 0) {
            const id = el('th', 'vehicle ' + r.id);
            id.rowSpan = 2;
            tr.appendChild(id);
          }
          tr.appendChild(el('th', name));
          for (let k = 0; k < n; ++k) {
            const td = el('td', k < values.length ? String(values[k]) : '');
            if (i === 0 && (!r.ours || !(Math.abs(r.ours[k] - r.reference[k]) <= tol))) td.className = 'mismatch';
            tr.appendChild(td);
          }
          if (i === 0) {
            const m = el('td', r.match ? '✓' : '✗', r.match ? 'match' : 'mismatch');
            m.rowSpan = 2;
            m.dataset.vehicle = String(r.id);
            tr.appendChild(m);
          }
          tab.appendChild(tr);
        });
      }
      wrap.appendChild(tab);
      document.getElementById('reference-knots').appendChild(wrap);
    }
  }

  // ---- replay ----
  const slider = document.getElementById('time');
  const label = document.getElementById('time-label');
  function setTime(t) {
    now = Math.max(t0, Math.min(t1, t));
    slider.value = String(Math.round(((now - t0) / Math.max(t1 - t0, 1e-9)) * 1000));
    label.textContent = 't = ' + fmt(now, 1) + ' s wall (' + fmt(now * data.time_scale, 1) + ' s sim)';
    draw3d();
    drawSeparation();
  }
  slider.addEventListener('input', () => setTime(t0 + (Number(slider.value) / 1000) * (t1 - t0)));
  let timer = null;
  document.getElementById('play').addEventListener('click', (e) => {
    if (timer) { clearInterval(timer); timer = null; e.target.textContent = 'Play'; return; }
    if (now >= t1) setTime(t0);
    e.target.textContent = 'Pause';
    timer = setInterval(() => {
      if (now >= t1) { clearInterval(timer); timer = null; e.target.textContent = 'Play'; return; }
      setTime(now + (t1 - t0) / 300);
    }, 33);
  });
  document.getElementById('show-roadmap').addEventListener('change', draw3d);
  document.getElementById('show-planned').addEventListener('change', draw3d);
  document.getElementById('show-cloud').addEventListener('change', draw3d);
  window.addEventListener('resize', () => { frame = null; draw3d(); drawXyz(); drawSeparation(); });

  buildTables();
  buildLegends();
  buildXyz();
  drawXyz();
  setTime(t1);

  /** Test hook: drive the replay and read the markers (ids, world and screen positions). */
  window.swarmReport = {
    timeRange: [t0, t1],
    setTime: setTime,
    positions: () => markers.map((m) => Object.assign({}, m)),
    timedObstacles: () => data.timed_obstacles.map((o) => ({ source: o.source, from: o.from_s, until: o.until_s })),
    /** What the 3D view drew last: bounds edges, axes with their metre ticks, grid lines, cloud
     *  points, timed (observed and scripted) obstacles. */
    scene: () => JSON.parse(JSON.stringify(scene)),
  };
})();
