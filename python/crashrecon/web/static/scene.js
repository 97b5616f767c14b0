// The scene: a top-down drawing to scale, built as a display list of primitives in world
// coordinates (X east/right, Y north/up, metres, heading counter-clockwise from +X) and
// rendered either on the canvas or as SVG, so that the export is the picture on screen.
//
// Primitives: {t: "path", pts, closed, stroke, fill, lw (px), dash, alpha},
// {t: "circle", c, r (m), ...}, {t: "dot", c, rpx (px), ...}, {t: "text", p, s, size (px),
// color, align, baseline, halo}, {t: "image", img, href, cx, cy, scale (m/px), rot, w, h, alpha}.
// Handles (for dragging) come with the list: {kind, data, x, y, rpx} or {kind, data, poly}.

import { controlPrims } from "./controls.js";

export const VEHICLE_COLORS = ["#1f5fa8", "#c2410c", "#15803d", "#7e22ce", "#a16207", "#475569"];
const IMPULSE_COLOR = "#b91c1c";
const EVIDENCE_COLOR = "#111827";
const OK_COLOR = "#15803d";
const BAD_COLOR = "#b91c1c";
const SKID_COLOR = "#1c1917";
const SCUFF_COLOR = "#78716c";
const MEASURED_MARK_COLOR = "#d97706";
//: the colours of the picture, for a legend
export const LEGEND_COLORS = { impulse: IMPULSE_COLOR, ok: OK_COLOR, bad: BAD_COLOR, skid: SKID_COLOR, scuff: SCUFF_COLOR,
  measuredMark: MEASURED_MARK_COLOR, zone: "#65a30d", obstacle: "#6b7280" };
const TIRE_LENGTH = 0.62;
const TIRE_WIDTH = 0.21;
//: arrow length per speed: the velocity handle sits where the CG is 0.3 s later
export const ARROW_SECONDS = 0.3;

export function vehicleColor(i) {
  return VEHICLE_COLORS[i % VEHICLE_COLORS.length];
}

// ------------------------------------------------------------------------------------
// view and geometry
// ------------------------------------------------------------------------------------

export class View {
  constructor() {
    this.cx = 0; this.cy = 0; this.s = 10; this.w = 800; this.h = 600;
  }
  toScreen(x, y) {
    return [(x - this.cx) * this.s + this.w / 2, this.h / 2 - (y - this.cy) * this.s];
  }
  toWorld(sx, sy) {
    return [(sx - this.w / 2) / this.s + this.cx, (this.h / 2 - sy) / this.s + this.cy];
  }
  zoomAt(sx, sy, factor) {
    const [wx, wy] = this.toWorld(sx, sy);
    this.s = Math.min(Math.max(this.s * factor, 0.05), 2000);
    const [nx, ny] = this.toWorld(sx, sy);
    this.cx += wx - nx; this.cy += wy - ny;
  }
  fit(bbox, margin = 40) {
    if (!bbox) return;
    const [x0, y0, x1, y1] = bbox;
    const bw = Math.max(x1 - x0, 1), bh = Math.max(y1 - y0, 1);
    this.cx = (x0 + x1) / 2; this.cy = (y0 + y1) / 2;
    this.s = Math.max(0.05, Math.min((this.w - 2 * margin) / bw, (this.h - 2 * margin) / bh));
  }
}

export function bodyToWorld(pts, pose) {
  const [x, y, psi] = pose;
  const c = Math.cos(psi), s = Math.sin(psi);
  return pts.map(([bx, by]) => [x + c * bx - s * by, y + s * bx + c * by]);
}

function rectangle(cx, cy, length, width, angle) {
  const c = Math.cos(angle), s = Math.sin(angle);
  const hl = length / 2, hw = width / 2;
  return [[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]].map(([a, b]) => [cx + c * a - s * b, cy + s * a + c * b]);
}

// index i with time[i] <= t < time[i+1] (binary search)
function sampleIndex(time, t) {
  let lo = 0, hi = time.length - 1;
  if (hi < 0) return -1;
  if (t <= time[0]) return 0;
  if (t >= time[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (time[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}

// pose [x, y, psi], steer and wheel bits of a vehicle track at time t (linear interpolation)
export function stateAt(result, i, t) {
  const v = result.vehicles[i];
  const time = result.time;
  if (!v || !v.x || !v.x.length) return null;
  const k = sampleIndex(time, t);
  const k2 = Math.min(k + 1, time.length - 1);
  const span = time[k2] - time[k];
  const f = span > 0 ? Math.min(Math.max((t - time[k]) / span, 0), 1) : 0;
  const lerp = (arr) => arr[k] + (arr[k2] - arr[k]) * f;
  return {
    pose: [lerp(v.x), lerp(v.y), lerp(v.psi)],
    steer: v.steer && v.steer.length ? lerp(v.steer) : 0,
    speed: v.speed ? lerp(v.speed) : 0,
    wheelState: v.wheel_state ? v.wheel_state[k] : 0,
    // 3D vehicles (dynamics: 3d): body roll and pitch, rad, and CG height, m
    roll: v.roll && v.roll.length ? lerp(v.roll) : null,
    pitch: v.pitch && v.pitch.length ? lerp(v.pitch) : null,
    heave: v.heave && v.heave.length ? lerp(v.heave) : null,
  };
}

// the terrain grid as an image prim (cached on the result's terrain object): one cell per
// node, square pixels of the finer spacing, at most 1024 px a side
function terrainPrim(tg) {
  if (!tg.img) {
    const src = document.createElement("canvas");
    src.width = tg.nx; src.height = tg.ny;
    const g = src.getContext("2d"), px = g.createImageData(tg.nx, tg.ny);
    let lo = Infinity, hi = -Infinity;
    tg.h.forEach((a) => { lo = Math.min(lo, a); hi = Math.max(hi, a); });
    for (let j = 0; j < tg.ny; j++) for (let i = 0; i < tg.nx; i++) {
      const u = hi > lo ? (tg.h[j * tg.nx + i] - lo) / (hi - lo) : 0.5, o = 4 * ((tg.ny - 1 - j) * tg.nx + i);
      px.data[o] = 107 + u * 93; px.data[o + 1] = 143 + u * 42; px.data[o + 2] = 78 + u * 60; px.data[o + 3] = 255;
    }
    g.putImageData(px, 0, 0);
    const cell = Math.max(Math.min(tg.spacing[0], tg.spacing[1]), (Math.max(tg.nx * tg.spacing[0], tg.ny * tg.spacing[1])) / 1024);
    const img = document.createElement("canvas");
    img.width = Math.max(1, Math.round((tg.nx * tg.spacing[0]) / cell));
    img.height = Math.max(1, Math.round((tg.ny * tg.spacing[1]) / cell));
    img.getContext("2d").drawImage(src, 0, 0, img.width, img.height);
    tg.img = img; tg.cell = cell; tg.href = img.toDataURL("image/png");
  }
  const cx = tg.origin[0] + (tg.nx / 2 - 0.5) * tg.spacing[0], cy = tg.origin[1] + (tg.ny / 2 - 0.5) * tg.spacing[1];
  return { t: "image", img: tg.img, href: tg.href, cx, cy, scale: tg.cell, rot: 0, w: tg.img.width, h: tg.img.height, alpha: 0.45 };
}

export function pointInPolygon(p, poly) {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if ((yi > p[1]) !== (yj > p[1]) && p[0] < ((xj - xi) * (p[1] - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

function niceStep(target) {
  const e = Math.floor(Math.log10(Math.max(target, 1e-6)));
  for (const m of [1, 2, 5, 10]) {
    const v = m * 10 ** e;
    if (v >= target) return v;
  }
  return 10 ** (e + 1);
}

export function niceBelow(target) {
  const e = Math.floor(Math.log10(Math.max(target, 1e-6)));
  for (const m of [5, 2, 1]) {
    const v = m * 10 ** e;
    if (v <= target) return v;
  }
  return 10 ** e;
}

// ------------------------------------------------------------------------------------
// derived tracks (computed once per result)
// ------------------------------------------------------------------------------------

// wheel marks: per vehicle, runs of samples where a wheel slid ({pts, locked})
export function wheelMarks(result) {
  const out = [];
  result.vehicles.forEach((v, i) => {
    const runs = [];
    if (!v.x || !v.wheels_b || v.wheels_b.length < 4) { out.push(runs); return; }
    const n = v.x.length;
    for (let w = 0; w < 4; w++) {
      const [bx, by] = v.wheels_b[w];
      let run = null;
      for (let k = 0; k < n; k++) {
        const bits = v.wheel_state[k];
        const sliding = (bits >> w) & 1, locked = (bits >> (4 + w)) & 1;
        if (sliding || locked) {
          const c = Math.cos(v.psi[k]), s = Math.sin(v.psi[k]);
          const p = [v.x[k] + c * bx - s * by, v.y[k] + s * bx + c * by];
          if (!run || run.locked !== !!locked) {
            if (run) { run.pts.push(p); runs.push(run); }
            run = { pts: [p], locked: !!locked, wheel: w };
          } else run.pts.push(p);
        } else if (run) { runs.push(run); run = null; }
      }
      if (run) runs.push(run);
    }
    out.push(runs);
  });
  return out;
}

//: the grouping rule of follow-on impulses (see groupImpacts)
export const FOLLOW_ON = { gap: 0.5, share: 0.25, max: 1.0 };

const pairKey = (imp) => {
  const p = imp.partner || {};
  const other = p.vehicle !== undefined && p.vehicle !== null ? `v${p.vehicle}` : `o${p.obstacle}`;
  return [`v${imp.vehicle}`, other].sort().join("|");
};
const largestDv = (imp) => Math.max(0, ...(imp.bodies || []).map((b) => b.delta_v_magnitude || 0));

// the impacts as primary impacts, each with its follow-on impulses: an impulse is a
// follow-on of the primary impact before it when it is between the same two bodies, comes
// within FOLLOW_ON.gap s of the previous impulse of that group (sustained or renewed contact
// that has not separated for long), and changes no body's velocity by FOLLOW_ON.share of
// the primary's largest Δv or more, nor by FOLLOW_ON.max m/s or more; any other impulse is a
// primary impact. Returns [{primary, index, followers: [{impact, index}], maxDv, energy, last}]
export function groupImpacts(impacts) {
  const groups = [];
  const open = new Map(); // pair → its latest group
  (impacts || []).forEach((imp, index) => {
    const key = pairKey(imp);
    const g = open.get(key);
    const dv = largestDv(imp);
    if (g && imp.time - g.last <= FOLLOW_ON.gap && dv < FOLLOW_ON.share * largestDv(g.primary) && dv < FOLLOW_ON.max) {
      g.followers.push({ impact: imp, index });
      g.last = imp.time;
      g.maxDv = Math.max(g.maxDv, dv);
      g.energy += imp.energy_dissipated || 0;
      return;
    }
    const group = { primary: imp, index, followers: [], maxDv: 0, energy: 0, last: imp.time };
    groups.push(group);
    open.set(key, group);
  });
  return groups;
}

// impacts worth an outline: the primary impacts (groupImpacts)
export function primaryImpacts(impacts) {
  return groupImpacts(impacts).map((g) => g.primary);
}

export function sceneBounds(model) {
  const xs = [], ys = [];
  const add = (x, y) => { if (Number.isFinite(x) && Number.isFinite(y)) { xs.push(x); ys.push(y); } };
  const r = model.result;
  if (r) {
    r.vehicles.forEach((v) => { (v.x || []).forEach((x, k) => add(x, v.y[k])); });
    (r.obstacles || []).forEach((o) => (o.polygon || []).forEach(([x, y]) => add(x, y)));
  }
  const n = model.normalised;
  if (n) {
    n.vehicles.forEach((v) => add(v.initial.x, v.initial.y));
    const ev = n.evidence || {};
    (ev.rest || []).forEach((e) => add(e.position[0], e.position[1]));
    (ev.impact_points || []).forEach((e) => add(e.position[0], e.position[1]));
    (ev.tire_marks || []).forEach((e) => e.points.forEach(([x, y]) => add(x, y)));
  }
  if (!xs.length) return null;
  const pad = 4;
  return [Math.min(...xs) - pad, Math.min(...ys) - pad, Math.max(...xs) + pad, Math.max(...ys) + pad];
}

// ------------------------------------------------------------------------------------
// the display list
// ------------------------------------------------------------------------------------

function evidenceStatus(result, section, index) {
  if (!result || !result.evidence || !result.evidence.items) return null;
  return result.evidence.items.find((it) => it.section === section && it.index === index) || null;
}

function statusColor(item) {
  if (!item || item.within_tolerance === null || item.within_tolerance === undefined) return EVIDENCE_COLOR;
  return item.within_tolerance ? OK_COLOR : BAD_COLOR;
}

function drawVehicle(prims, v, pose, steer, color, style) {
  const outline = bodyToWorld(v.outline_b, pose);
  prims.push({
    t: "path", pts: outline, closed: true, stroke: color, lw: style.lw ?? 1.5,
    fill: style.fill ? color : null, fillAlpha: style.fillAlpha ?? 0.18, alpha: style.alpha ?? 1, dash: style.dash || null,
  });
  if (style.wheels !== false && v.wheels_b) {
    v.wheels_b.forEach(([bx, by], w) => {
      const [wx, wy] = bodyToWorld([[bx, by]], pose)[0];
      const ang = pose[2] + (w < 2 ? steer : 0);
      prims.push({ t: "path", pts: rectangle(wx, wy, TIRE_LENGTH, TIRE_WIDTH, ang), closed: true,
        stroke: "#111", fill: "#111", fillAlpha: style.alpha ?? 1, lw: 0.5, alpha: style.alpha ?? 1 });
    });
  }
  if (style.tick !== false) {
    const front = Math.max(...v.outline_b.map((p) => p[0]));
    const pts = bodyToWorld([[0, 0], [front * 0.85, 0]], pose);
    prims.push({ t: "path", pts, stroke: color, lw: 1.5, alpha: style.alpha ?? 1 });
    prims.push({ t: "dot", c: [pose[0], pose[1]], rpx: 2.5, fill: color, alpha: style.alpha ?? 1 });
  }
}

// everything drawn for `model` in `view`: {prims, handles}
export function buildScene(model, view) {
  const prims = [];
  const handles = [];
  const r = model.result;
  const n = model.normalised;
  const get = model.get; // SI value at a case path (pending edits first)

  // underlay
  const u = model.underlay;
  if (u && u.img && u.img.complete && u.img.naturalWidth) {
    prims.push({ t: "image", img: u.img, href: u.href, cx: u.x, cy: u.y, scale: u.scale, rot: u.rotation,
      w: u.img.naturalWidth, h: u.img.naturalHeight, alpha: u.opacity });
    const frame = rectangle(u.x, u.y, u.img.naturalWidth * u.scale, u.img.naturalHeight * u.scale, u.rotation);
    const moving = model.mode === "move-underlay";
    prims.push({ t: "path", pts: frame, closed: true, stroke: moving ? "#db2777" : "#9ca3af", lw: moving ? 2 : 1, dash: [6, 4], alpha: 0.8 });
    if (moving) handles.push({ kind: "underlay-move", data: {}, poly: frame, cursor: "move" });
  }

  // terrain heights of a 3D case: shaded, low grass green to high sand, under the grid
  if (r && r.terrain && r.terrain.kind === "grid") prims.push(terrainPrim(r.terrain));

  // grid
  gridPrims(prims, view);

  // friction zones and obstacles: from the case (pending edits drawn at once), their
  // vertices draggable; else as the last simulation had them
  const editable = model.mode === "select" && n;
  const polygons = (list, path) => (list || []).map((item, j) => item.polygon.map((p, q) => {
    const x = get(`${path}[${j}].polygon[${q}][0]`), y = get(`${path}[${j}].polygon[${q}][1]`);
    return Number.isFinite(x) && Number.isFinite(y) ? [x, y] : p;
  }));
  const zones = n ? (n.road.friction_zones || []) : r ? (r.friction_zones || []) : [];
  const zonePolys = n ? polygons(zones, "road.friction_zones") : zones.map((z) => z.polygon);
  zones.forEach((z, j) => {
    const pts = zonePolys[j];
    const mu = n ? get(`road.friction_zones[${j}].mu`) : z.mu;
    prims.push({ t: "path", pts, closed: true, stroke: "#65a30d", fill: "#84cc16", fillAlpha: 0.12, lw: model.selectedItem === `zone:${j}` ? 2.5 : 1 });
    prims.push({ t: "text", p: centroid(pts), s: `${z.name || "zone"} μ ${Number(mu).toFixed(2)}`, size: 11, color: "#3f6212", align: "center" });
    if (editable) pts.forEach(([x, y], q) => {
      prims.push({ t: "dot", c: [x, y], rpx: 3.5, fill: "#fff", stroke: "#65a30d", lw: 1.5 });
      handles.push({ kind: "zone-vertex", data: { j, q }, x, y, rpx: 7, cursor: "move" });
    });
  });
  const obstacles = n ? (n.obstacles || []) : r ? (r.obstacles || []) : [];
  const obstaclePolys = n ? polygons(obstacles, "obstacles") : obstacles.map((o) => o.polygon);
  obstacles.forEach((o, j) => {
    const pts = obstaclePolys[j];
    prims.push({ t: "path", pts, closed: true, stroke: "#374151", fill: "#6b7280", fillAlpha: 0.5, lw: model.selectedItem === `obstacle:${j}` ? 2.5 : 1 });
    if (o.name) prims.push({ t: "text", p: centroid(pts), s: o.name, size: 11, color: "#1f2937", align: "center", halo: true });
    if (editable) pts.forEach(([x, y], q) => {
      prims.push({ t: "dot", c: [x, y], rpx: 3.5, fill: "#fff", stroke: "#374151", lw: 1.5 });
      handles.push({ kind: "obstacle-vertex", data: { j, q }, x, y, rpx: 7, cursor: "move" });
    });
  });

  // tire marks left by sliding wheels, CG paths
  if (r && model.marks) {
    model.marks.forEach((runs) => runs.forEach((run) => {
      if (run.pts.length < 2) return;
      prims.push({ t: "path", pts: run.pts, stroke: run.locked ? SKID_COLOR : SCUFF_COLOR, lw: run.locked ? 2.2 : 1.4,
        alpha: run.locked ? 0.85 : 0.6 });
    }));
  }
  if (r) {
    r.vehicles.forEach((v, i) => {
      if (!v.x || v.x.length < 2) return;
      const pts = v.x.map((x, k) => [x, v.y[k]]);
      prims.push({ t: "path", pts, stroke: vehicleColor(i), lw: 1.2, alpha: 0.9, dash: [5, 3] });
    });
    // faint outlines every N seconds
    const every = model.outlineEvery;
    if (every > 0 && r.time.length) {
      const end = r.time[r.time.length - 1];
      for (let t = every; t < end - 1e-9; t += every) {
        r.vehicles.forEach((v, i) => {
          const st = stateAt(r, i, t);
          if (st) drawVehicle(prims, v, st.pose, st.steer, vehicleColor(i), { lw: 0.8, alpha: 0.3, wheels: false, tick: false });
        });
      }
    }
    // outlines at impact (dashed) and at rest (solid)
    primaryImpacts(r.impacts).forEach((imp) => {
      imp.bodies.forEach((b) => {
        const v = r.vehicles[b.vehicle];
        if (v && b.pose) drawVehicle(prims, v, b.pose, 0, vehicleColor(b.vehicle), { lw: 1.2, dash: [4, 3], fill: true, fillAlpha: 0.06, wheels: false });
      });
    });
    r.vehicles.forEach((v, i) => {
      if (v.rest_pose && v.rest_pose.every(Number.isFinite)) {
        drawVehicle(prims, v, v.rest_pose, 0, vehicleColor(i), { lw: 2, fill: true, fillAlpha: 0.35 });
        prims.push({ t: "text", p: [v.rest_pose[0], v.rest_pose[1]], s: `${v.name} rest`, size: 11, color: vehicleColor(i), align: "center", dy: -14, halo: true });
      }
    });
  }

  // evidence
  if (n && n.evidence) evidencePrims(prims, handles, model, view);

  // the vehicles at the playback time, and their start poses with the edit handles
  if (r && n) {
    r.vehicles.forEach((v, i) => {
      const st = stateAt(r, i, model.time);
      if (st && model.time > 0) drawVehicle(prims, v, st.pose, st.steer, vehicleColor(i), { lw: 2, fill: true, fillAlpha: 0.5 });
      if (st && model.time > 0 && st.roll !== null) {
        const deg = (a) => `${((a * 180) / Math.PI).toFixed(1)}°`;
        prims.push({ t: "text", p: [st.pose[0], st.pose[1]], dy: 18, s: `roll ${deg(st.roll)} · pitch ${deg(st.pitch)}`,
          size: 10, color: vehicleColor(i), align: "center", halo: true });
      }
    });
    n.vehicles.forEach((nv, i) => {
      const v = r.vehicles[i];
      if (!v || !v.outline_b || !v.outline_b.length) return;
      const x = get(`vehicles[${i}].initial.x`), y = get(`vehicles[${i}].initial.y`);
      const heading = get(`vehicles[${i}].initial.heading`);
      const speed = get(`vehicles[${i}].initial.speed`);
      let course = get(`vehicles[${i}].initial.course`);
      if (course === null || course === undefined) course = heading;
      const pose = [x, y, heading];
      const color = vehicleColor(i);
      const selected = model.selected === i;
      const st = stateAt(r, i, 0);
      drawVehicle(prims, v, pose, st ? st.steer : 0, color, { lw: selected ? 3 : 2, fill: true, fillAlpha: model.time > 0 ? 0.12 : 0.5 });
      prims.push({ t: "text", p: [x, y], s: v.name, size: 12, color, align: "center", dy: 16, halo: true, bold: true });
      const outline = bodyToWorld(v.outline_b, pose);
      handles.push({ kind: "vehicle-move", data: { i }, poly: outline, cursor: "move" });
      // rotation knob ahead of the bumper
      const front = Math.max(...v.outline_b.map((p) => p[0]));
      const [kx, ky] = bodyToWorld([[front + 1.0, 0]], pose)[0];
      prims.push({ t: "path", pts: bodyToWorld([[front, 0], [front + 1.0, 0]], pose), stroke: color, lw: 1 });
      prims.push({ t: "dot", c: [kx, ky], rpx: 6, fill: "#fff", stroke: color, lw: 2 });
      handles.push({ kind: "vehicle-rotate", data: { i }, x: kx, y: ky, rpx: 9, cursor: "grab" });
      // velocity arrow: its tip sets speed and course
      const len = Math.max(speed * ARROW_SECONDS, 0.3);
      const tx = x + Math.cos(course) * len, ty = y + Math.sin(course) * len;
      arrow(prims, [x, y], [tx, ty], color, 2.5, view);
      prims.push({ t: "dot", c: [tx, ty], rpx: 5, fill: color, stroke: "#fff", lw: 1.5 });
      handles.push({ kind: "vehicle-velocity", data: { i }, x: tx, y: ty, rpx: 9, cursor: "crosshair" });
    });
  }

  // the steer and brake points on the paths (select mode)
  if (model.mode === "select" && model.tracks) controlPrims(prims, handles, model, view, model.tracks);

  // impulse points and contact planes, above the vehicles so that their handles show
  impactPrims(prims, handles, model, view);

  // the tire mark, friction zone or obstacle being drawn
  if (model.draft && model.draft.length) {
    const color = model.mode === "add-zone" ? "#65a30d" : model.mode === "add-obstacle" ? "#374151" : MEASURED_MARK_COLOR;
    const pts = model.mode === "add-obstacle" && model.draft.length === 2 ? axisRectangle(model.draft[0], model.draft[1]) : model.draft;
    prims.push({ t: "path", pts, closed: model.mode !== "add-mark" && pts.length > 2, stroke: color, lw: 2, dash: [2, 2] });
    model.draft.forEach((p) => prims.push({ t: "dot", c: p, rpx: 3, fill: color }));
  }
  if (model.scalePicks && model.scalePicks.length) {
    model.scalePicks.forEach((p) => prims.push({ t: "dot", c: p, rpx: 5, fill: "#db2777", stroke: "#fff", lw: 1.5 }));
    if (model.scalePicks.length === 2) prims.push({ t: "path", pts: model.scalePicks, stroke: "#db2777", lw: 2 });
  }

  scaleBar(prims, view);
  return { prims, handles };
}

// the rectangle with opposite corners a and b, sides along the axes, counter-clockwise
export function axisRectangle(a, b) {
  const x0 = Math.min(a[0], b[0]), x1 = Math.max(a[0], b[0]), y0 = Math.min(a[1], b[1]), y1 = Math.max(a[1], b[1]);
  return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
}

function centroid(poly) {
  let x = 0, y = 0;
  poly.forEach((p) => { x += p[0]; y += p[1]; });
  return [x / poly.length, y / poly.length];
}

function arrow(prims, from, to, color, lw, view) {
  prims.push({ t: "path", pts: [from, to], stroke: color, lw });
  const ang = Math.atan2(to[1] - from[1], to[0] - from[0]);
  const head = 10 / view.s;
  const p1 = [to[0] - head * Math.cos(ang - 0.4), to[1] - head * Math.sin(ang - 0.4)];
  const p2 = [to[0] - head * Math.cos(ang + 0.4), to[1] - head * Math.sin(ang + 0.4)];
  prims.push({ t: "path", pts: [p1, to, p2], stroke: color, lw });
}

function gridPrims(prims, view) {
  const [x0, y1] = view.toWorld(0, 0);
  const [x1, y0] = view.toWorld(view.w, view.h);
  const step = niceStep(40 / view.s);
  const major = step * 5;
  for (let x = Math.floor(x0 / step) * step; x <= x1; x += step) {
    const isMajor = Math.abs(x / major - Math.round(x / major)) < 1e-6;
    prims.push({ t: "path", pts: [[x, y0], [x, y1]], stroke: Math.abs(x) < step / 2 ? "#9ca3af" : isMajor ? "#d1d5db" : "#eef0f3", lw: 1, grid: true });
  }
  for (let y = Math.floor(y0 / step) * step; y <= y1; y += step) {
    const isMajor = Math.abs(y / major - Math.round(y / major)) < 1e-6;
    prims.push({ t: "path", pts: [[x0, y], [x1, y]], stroke: Math.abs(y) < step / 2 ? "#9ca3af" : isMajor ? "#d1d5db" : "#eef0f3", lw: 1, grid: true });
  }
}

function scaleBar(prims, view) {
  const length = niceBelow(160 / view.s);
  const [sx, sy] = view.toWorld(20, view.h - 24);
  const ex = sx + length;
  const tick = 6 / view.s;
  prims.push({ t: "path", pts: [[sx, sy + tick], [sx, sy], [ex, sy], [ex, sy + tick]], stroke: "#111827", lw: 2.5, overlay: true });
  const label = length >= 1 ? `${length} m` : `${(length * 100).toFixed(0)} cm`;
  prims.push({ t: "text", p: [(sx + ex) / 2, sy], s: label, size: 12, color: "#111827", align: "center", dy: -8, halo: true, overlay: true });
  // north arrow (world +Y is north)
  const [nx, ny] = view.toWorld(view.w - 28, 46);
  const len = 26 / view.s;
  prims.push({ t: "path", pts: [[nx, ny - len / 2], [nx, ny + len / 2]], stroke: "#111827", lw: 2, overlay: true });
  prims.push({ t: "path", pts: [[nx - len / 4, ny + len / 5], [nx, ny + len / 2], [nx + len / 4, ny + len / 5]], stroke: "#111827", lw: 2, overlay: true });
  prims.push({ t: "text", p: [nx, ny + len / 2], s: "N", size: 12, color: "#111827", align: "center", dy: -8, halo: true, overlay: true });
}

function evidencePrims(prims, handles, model, view) {
  const ev = model.normalised.evidence;
  const get = model.get;
  const r = model.result;
  (ev.tire_marks || []).forEach((m, j) => {
    const pts = m.points.map((p, q) => [get(`evidence.tire_marks[${j}].points[${q}][0]`), get(`evidence.tire_marks[${j}].points[${q}][1]`)]);
    const st = evidenceStatus(r, "tire_marks", j);
    prims.push({ t: "path", pts, stroke: MEASURED_MARK_COLOR, lw: 3, alpha: 0.85 });
    pts.forEach((p, q) => {
      prims.push({ t: "dot", c: p, rpx: 4, fill: "#fff", stroke: statusColor(st), lw: 1.5 });
      handles.push({ kind: "mark-vertex", data: { j, q }, x: p[0], y: p[1], rpx: 7, cursor: "move" });
    });
  });
  (ev.impact_points || []).forEach((e, j) => {
    const x = get(`evidence.impact_points[${j}].position[0]`), y = get(`evidence.impact_points[${j}].position[1]`);
    const st = evidenceStatus(r, "impact_points", j);
    const color = statusColor(st);
    prims.push({ t: "circle", c: [x, y], r: e.tolerance, stroke: color, lw: 1, dash: [3, 3], fill: color, fillAlpha: 0.05 });
    const d = 0.35;
    prims.push({ t: "path", pts: [[x, y + d], [x + d, y], [x, y - d], [x - d, y]], closed: true, stroke: color, fill: "#fff", fillAlpha: 1, lw: 2 });
    prims.push({ t: "text", p: [x, y], s: "POI", size: 10, color, align: "left", dx: 8, dy: -8, halo: true });
    handles.push({ kind: "poi", data: { j }, x, y, rpx: 8, cursor: "move" });
  });
  (ev.rest || []).forEach((e, j) => {
    const x = get(`evidence.rest[${j}].position[0]`), y = get(`evidence.rest[${j}].position[1]`);
    const heading = get(`evidence.rest[${j}].heading`);
    const st = evidenceStatus(r, "rest", j);
    const color = statusColor(st);
    const vcolor = vehicleColor(Number(e.vehicle) || 0);
    prims.push({ t: "circle", c: [x, y], r: e.tolerance.position, stroke: color, lw: 1.2, dash: [4, 3], fill: color, fillAlpha: 0.06 });
    const d = 0.4;
    prims.push({ t: "path", pts: [[x - d, y - d], [x + d, y + d]], stroke: vcolor, lw: 2.5 });
    prims.push({ t: "path", pts: [[x - d, y + d], [x + d, y - d]], stroke: vcolor, lw: 2.5 });
    handles.push({ kind: "rest", data: { j }, x, y, rpx: 9, cursor: "move" });
    if (heading !== null && heading !== undefined && Number.isFinite(heading)) {
      const len = Math.max(2.0, e.tolerance.position + 0.8);
      const tol = e.tolerance.heading;
      const tip = [x + Math.cos(heading) * len, y + Math.sin(heading) * len];
      prims.push({ t: "path", pts: [[x, y], tip], stroke: vcolor, lw: 1.5 });
      const wedge = [[x, y]];
      for (let a = -tol; a <= tol + 1e-9; a += tol / 6) wedge.push([x + Math.cos(heading + a) * len, y + Math.sin(heading + a) * len]);
      prims.push({ t: "path", pts: wedge, closed: true, stroke: vcolor, fill: vcolor, fillAlpha: 0.1, lw: 0.8, alpha: 0.8 });
      prims.push({ t: "dot", c: tip, rpx: 4.5, fill: "#fff", stroke: vcolor, lw: 1.5 });
      handles.push({ kind: "rest-heading", data: { j }, x: tip[0], y: tip[1], rpx: 8, cursor: "grab" });
    }
    const label = e.label || `rest ${j}`;
    prims.push({ t: "text", p: [x, y], s: label, size: 10, color, align: "left", dx: 9, dy: 14, halo: true });
  });
}

function impactPrims(prims, handles, model, view) {
  const n = model.normalised;
  const r = model.result;
  const get = model.get;
  const half = 2.2;
  if (n) {
    (n.impacts || []).forEach((imp, k) => {
      const px = get(`impacts[${k}].point[0]`), py = get(`impacts[${k}].point[1]`);
      const ang = get(`impacts[${k}].plane_angle`);
      const a = [px - Math.cos(ang) * half, py - Math.sin(ang) * half];
      const b = [px + Math.cos(ang) * half, py + Math.sin(ang) * half];
      prims.push({ t: "path", pts: [a, b], stroke: IMPULSE_COLOR, lw: 2 });
      prims.push({ t: "dot", c: [px, py], rpx: 5.5, fill: IMPULSE_COLOR, stroke: "#fff", lw: 1.5 });
      prims.push({ t: "dot", c: b, rpx: 5, fill: "#fff", stroke: IMPULSE_COLOR, lw: 2 });
      prims.push({ t: "text", p: [px, py], s: `impact ${k}`, size: 10, color: IMPULSE_COLOR, align: "left", dx: 8, dy: 12, halo: true });
      handles.push({ kind: "impact-plane", data: { k }, x: b[0], y: b[1], rpx: 8, cursor: "grab" });
      handles.push({ kind: "impact-point", data: { k }, x: px, y: py, rpx: 8, cursor: "move" });
    });
  }
  if (r) {
    // impulse vectors of every impact (drawn at the impulse point, 1 m per 2 kN s)
    r.impacts.forEach((imp) => {
      if (!imp.point || !imp.impulse) return;
      const [ix, iy] = imp.impulse;
      const scale = 1 / 2000;
      const tip = [imp.point[0] + ix * scale, imp.point[1] + iy * scale];
      if (Math.hypot(ix, iy) * scale > 0.05) arrow(prims, imp.point, tip, IMPULSE_COLOR, 1.5, view);
    });
    // the first detected impact: its point and plane edit the contact settings
    const auto = r.impacts.find((imp) => imp.automatic);
    if (auto && n && n.contact && n.contact.enabled) {
      const [px, py] = auto.point;
      const fixed = get("contact.plane_angle");
      const ang = fixed === null || fixed === undefined ? auto.plane_angle : fixed;
      const a = [px - Math.cos(ang) * half, py - Math.sin(ang) * half];
      const b = [px + Math.cos(ang) * half, py + Math.sin(ang) * half];
      prims.push({ t: "path", pts: [a, b], stroke: IMPULSE_COLOR, lw: 2, dash: fixed === null || fixed === undefined ? [4, 3] : null });
      prims.push({ t: "dot", c: [px, py], rpx: 5.5, fill: IMPULSE_COLOR, stroke: "#fff", lw: 1.5 });
      prims.push({ t: "dot", c: b, rpx: 5, fill: "#fff", stroke: IMPULSE_COLOR, lw: 2 });
      prims.push({ t: "text", p: [px, py], s: `contact (t ${auto.time.toFixed(3)} s)`, size: 10, color: IMPULSE_COLOR, align: "left", dx: 8, dy: 12, halo: true });
      handles.push({ kind: "contact-plane", data: { point: [px, py] }, x: b[0], y: b[1], rpx: 8, cursor: "grab" });
      handles.push({ kind: "contact-point", data: { point: [px, py] }, x: px, y: py, rpx: 8, cursor: "move" });
    }
  }
}

// ------------------------------------------------------------------------------------
// hit testing
// ------------------------------------------------------------------------------------

export function hitTest(handles, view, sx, sy) {
  const world = view.toWorld(sx, sy);
  // point handles first (on top), then areas, last added first
  for (let i = handles.length - 1; i >= 0; i--) {
    const h = handles[i];
    if (h.poly) continue;
    const [hx, hy] = view.toScreen(h.x, h.y);
    if (Math.hypot(hx - sx, hy - sy) <= h.rpx) return h;
  }
  for (let i = handles.length - 1; i >= 0; i--) {
    const h = handles[i];
    if (h.poly && pointInPolygon(world, h.poly)) return h;
  }
  return null;
}

// ------------------------------------------------------------------------------------
// renderers
// ------------------------------------------------------------------------------------

export function renderCanvas(ctx, prims, view, dpr = 1) {
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.globalAlpha = 1;
  ctx.fillStyle = "#ffffff";
  ctx.fillRect(0, 0, view.w, view.h);
  ctx.lineJoin = "round";
  ctx.lineCap = "round";
  for (const p of prims) {
    ctx.globalAlpha = p.alpha ?? 1;
    if (p.t === "path" || p.t === "circle") {
      ctx.beginPath();
      if (p.t === "path") {
        p.pts.forEach(([x, y], k) => {
          const [sx, sy] = view.toScreen(x, y);
          if (k === 0) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
        });
        if (p.closed) ctx.closePath();
      } else {
        const [sx, sy] = view.toScreen(p.c[0], p.c[1]);
        ctx.arc(sx, sy, Math.max(p.r * view.s, 0.5), 0, 2 * Math.PI);
      }
      if (p.fill) {
        ctx.globalAlpha = (p.alpha ?? 1) * (p.fillAlpha ?? 1);
        ctx.fillStyle = p.fill;
        ctx.fill();
        ctx.globalAlpha = p.alpha ?? 1;
      }
      if (p.stroke) {
        ctx.setLineDash(p.dash || []);
        ctx.strokeStyle = p.stroke;
        ctx.lineWidth = p.lw ?? 1;
        ctx.stroke();
        ctx.setLineDash([]);
      }
    } else if (p.t === "dot") {
      const [sx, sy] = view.toScreen(p.c[0], p.c[1]);
      ctx.beginPath();
      ctx.arc(sx, sy, p.rpx, 0, 2 * Math.PI);
      if (p.fill) { ctx.fillStyle = p.fill; ctx.fill(); }
      if (p.stroke) { ctx.strokeStyle = p.stroke; ctx.lineWidth = p.lw ?? 1; ctx.stroke(); }
    } else if (p.t === "text") {
      const [sx, sy] = view.toScreen(p.p[0], p.p[1]);
      ctx.font = `${p.bold ? "600 " : ""}${p.size || 11}px system-ui, sans-serif`;
      ctx.textAlign = p.align || "left";
      ctx.textBaseline = "middle";
      const tx = sx + (p.dx || 0), ty = sy + (p.dy || 0);
      if (p.halo) { ctx.strokeStyle = "#fff"; ctx.lineWidth = 3; ctx.strokeText(p.s, tx, ty); }
      ctx.fillStyle = p.color || "#111";
      ctx.fillText(p.s, tx, ty);
    } else if (p.t === "image") {
      const [sx, sy] = view.toScreen(p.cx, p.cy);
      ctx.save();
      ctx.translate(sx, sy);
      ctx.rotate(-p.rot);
      const k = p.scale * view.s;
      ctx.scale(k, k);
      ctx.drawImage(p.img, -p.w / 2, -p.h / 2);
      ctx.restore();
    }
  }
  ctx.globalAlpha = 1;
}

function esc(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c]));
}

function num(v) {
  return Number.isFinite(v) ? Number(v.toFixed(2)) : 0;
}

// the same picture as SVG text (images by `href`, which the caller may make a data URL)
export function renderSvg(prims, view, title) {
  const out = [`<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="${view.w}" height="${view.h}" viewBox="0 0 ${view.w} ${view.h}">`];
  out.push(`<title>${esc(title || "crashrecon scene")}</title>`);
  out.push(`<rect width="100%" height="100%" fill="#ffffff"/>`);
  for (const p of prims) {
    const op = p.alpha ?? 1;
    if (p.t === "path") {
      const d = p.pts.map(([x, y], k) => {
        const [sx, sy] = view.toScreen(x, y);
        return `${k ? "L" : "M"}${num(sx)} ${num(sy)}`;
      }).join("") + (p.closed ? "Z" : "");
      out.push(`<path d="${d}" fill="${p.fill || "none"}" fill-opacity="${num((p.fillAlpha ?? 1) * op)}" stroke="${p.stroke || "none"}" stroke-opacity="${op}" stroke-width="${p.lw ?? 1}"${p.dash ? ` stroke-dasharray="${p.dash.join(" ")}"` : ""} stroke-linejoin="round" stroke-linecap="round"/>`);
    } else if (p.t === "circle") {
      const [sx, sy] = view.toScreen(p.c[0], p.c[1]);
      out.push(`<circle cx="${num(sx)}" cy="${num(sy)}" r="${num(p.r * view.s)}" fill="${p.fill || "none"}" fill-opacity="${num((p.fillAlpha ?? 1) * op)}" stroke="${p.stroke || "none"}" stroke-width="${p.lw ?? 1}"${p.dash ? ` stroke-dasharray="${p.dash.join(" ")}"` : ""}/>`);
    } else if (p.t === "dot") {
      const [sx, sy] = view.toScreen(p.c[0], p.c[1]);
      out.push(`<circle cx="${num(sx)}" cy="${num(sy)}" r="${p.rpx}" fill="${p.fill || "none"}" fill-opacity="${op}" stroke="${p.stroke || "none"}" stroke-width="${p.lw ?? 1}"/>`);
    } else if (p.t === "text") {
      const [sx, sy] = view.toScreen(p.p[0], p.p[1]);
      const anchor = { left: "start", center: "middle", right: "end" }[p.align || "left"];
      const attrs = `x="${num(sx + (p.dx || 0))}" y="${num(sy + (p.dy || 0))}" font-family="system-ui, sans-serif" font-size="${p.size || 11}"${p.bold ? ' font-weight="600"' : ""} text-anchor="${anchor}" dominant-baseline="middle"`;
      if (p.halo) out.push(`<text ${attrs} fill="none" stroke="#fff" stroke-width="3">${esc(p.s)}</text>`);
      out.push(`<text ${attrs} fill="${p.color || "#111"}">${esc(p.s)}</text>`);
    } else if (p.t === "image" && p.href) {
      const [sx, sy] = view.toScreen(p.cx, p.cy);
      const k = p.scale * view.s;
      const deg = (-p.rot * 180) / Math.PI;
      out.push(`<image href="${esc(p.href)}" xlink:href="${esc(p.href)}" x="${num(-p.w / 2)}" y="${num(-p.h / 2)}" width="${p.w}" height="${p.h}" opacity="${op}" transform="translate(${num(sx)} ${num(sy)}) rotate(${num(deg)}) scale(${k})"/>`);
    }
  }
  out.push("</svg>");
  return out.join("\n");
}
