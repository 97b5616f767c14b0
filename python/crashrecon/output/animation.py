"""`animation.html`: one self-contained page that plays the motion.

The page holds its own script and its data (a JSON block); it loads nothing from anywhere,
so it works offline and can be mailed as one file. It draws, on a canvas, friction zones,
obstacles, evidence, CG paths, tire marks as they are laid down, the vehicles (outline, wheels
with steer, heading) and the impulse vectors, with a time slider, play/pause, a speed
selector, frame stepping, zoom (wheel), pan (drag) and keyboard control (space, ←/→, Home).

Data is kept small: the recorded history is subsampled to at most `max_fps` frames per
second, positions are integers in mm, angles integers in 1e-4 rad, speeds in cm/s, and the
wheel states of a frame are one integer (bit k: wheel k sliding, bit 4+k: wheel k locked;
wheels FL, FR, RL, RR).
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping, Sequence
from html import escape
from pathlib import Path
from typing import Any

import numpy as np

from .animation3d import needs_view3d, view3d_data, view3d_html
from .atomic import write_text_atomic
from .resultdoc import case_name, partner_label, to_jsonable, vehicle_names
from .scene import evidence_geometry, primary_impacts, vehicle_color, vehicle_shapes

__all__ = ["ANIMATION_SCHEMA", "animation_data", "render_animation_html", "write_animation_html"]

ANIMATION_SCHEMA = "crashrecon-animation/1"


def _attr(obj: Any, name: str, default: Any = None) -> Any:
    if isinstance(obj, Mapping):
        return obj.get(name, default)
    return getattr(obj, name, default)


def _m(value: Any) -> float | None:
    """Round a length to mm (as metres)."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None
    return round(value, 3) if math.isfinite(value) else None


def _points(points: Any) -> list[list[float | None]]:
    return [[_m(p[0]), _m(p[1])] for p in np.asarray(points, dtype=float).reshape(-1, 2)]


def _ints(values: np.ndarray, scale: float) -> list[int]:
    scaled = np.nan_to_num(np.asarray(values, dtype=float) * scale, nan=0.0, posinf=0.0, neginf=0.0)
    return [int(v) for v in np.rint(scaled)]


def _frame_indices(time: np.ndarray, max_fps: float) -> np.ndarray:
    """Indices of recorded samples to keep: evenly strided, ≤ max_fps, always the last."""
    if time.size <= 2:
        return np.arange(time.size)
    dt = float(np.median(np.diff(time)))
    stride = max(1, math.ceil((1.0 / max_fps) / dt - 1e-9)) if dt > 0 else 1
    keep = np.arange(0, time.size, stride)
    if keep[-1] != time.size - 1:
        keep = np.append(keep, time.size - 1)
    return keep


def animation_data(
    spec: Mapping[str, Any],
    result: Any,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    title: str | None = None,
    case: Any = None,
    max_fps: float = 50.0,
) -> dict[str, Any]:
    """The compact JSON-ready data the page plays (layout: see the module docstring)."""
    spec = spec if spec is not None else (_attr(result, "spec") or {})
    outcomes = list(_attr(result, "vehicles") or [])
    n_vehicles = len(outcomes)
    names = vehicle_names(spec, n_vehicles)
    shapes = vehicle_shapes(spec, result, n_vehicles)
    history = _attr(result, "history") or {}
    time = np.asarray(history.get("time", np.zeros(0)), dtype=float)
    pose = np.asarray(history.get("pose", np.zeros((0, time.size, 3))), dtype=float)
    recorded = time.size > 0 and pose.ndim == 3 and pose.shape[0] >= n_vehicles > 0

    if recorded:
        keep = _frame_indices(time, max_fps)
        frame_time = time[keep]
    else:
        # no history: one frame at the final state
        keep = np.zeros(1, dtype=int)
        frame_time = np.array([float(_attr(result, "end_time", 0.0) or 0.0)])

    def channel(key: str, shape: tuple[int, ...], dtype: Any = float) -> np.ndarray | None:
        value = history.get(key)
        if value is None:
            return None
        value = np.asarray(value, dtype=dtype)
        return value if value.shape == shape else None

    n_times = time.size
    velocity = channel("velocity", (pose.shape[0], n_times, 3)) if recorded else None
    steer = channel("steer", (pose.shape[0], n_times)) if recorded else None
    sliding = channel("sliding", (pose.shape[0], n_times, 4), bool) if recorded else None
    locked = channel("locked", (pose.shape[0], n_times, 4), bool) if recorded else None

    vehicles = []
    for i in range(n_vehicles):
        if recorded:
            p = pose[i, keep]
        else:
            p = np.asarray(outcomes[i].get("rest_pose", (0.0, 0.0, 0.0)), dtype=float)[None, :]
        frames: dict[str, Any] = {
            "x": _ints(p[:, 0], 1000.0),
            "y": _ints(p[:, 1], 1000.0),
            "h": _ints(p[:, 2], 1e4),
            "s": _ints(steer[i, keep], 1e4) if steer is not None else [0] * len(keep),
            "v": (_ints(np.hypot(velocity[i, keep, 0], velocity[i, keep, 1]), 100.0)
                  if velocity is not None else [0] * len(keep)),
            "r": _ints(velocity[i, keep, 2], 1e4) if velocity is not None else [0] * len(keep),
        }
        mask = np.zeros(len(keep), dtype=np.int64)
        for k in range(4):
            if sliding is not None:
                mask |= sliding[i, keep, k].astype(np.int64) << k
            if locked is not None:
                mask |= locked[i, keep, k].astype(np.int64) << (4 + k)
        frames["m"] = [int(v) for v in mask]
        rest_time = outcomes[i].get("rest_time")
        vehicles.append({
            "name": names[i],
            "color": vehicle_color(i),
            "outline": _points(shapes[i]["outline_b"]),
            "wheels": _points(shapes[i]["wheels_b"]),
            "rest": [_m(v) for v in outcomes[i].get("rest_pose", (math.nan,) * 3)],
            "rest_time": _m(rest_time) if rest_time is not None else None,
            "frames": frames,
        })

    obstacle_names = [o.get("name") or f"obstacle {j + 1}" for j, o in enumerate(spec.get("obstacles") or [])]
    impacts = []
    records = list(_attr(result, "impacts") or [])
    for record, primary in zip(records, primary_impacts(records), strict=True):
        bodies = []
        for body in record.get("bodies") or []:
            pose_b = body.get("pose")
            bodies.append({
                "vehicle": int(body.get("vehicle", 0)),
                "pose": [_m(v) for v in pose_b] if pose_b is not None else None,
                "dv_kmh": round(float(body.get("delta_v_magnitude", math.nan)) * 3.6, 1)
                if body.get("delta_v_magnitude") is not None else None,
            })
        impacts.append({
            "t": _m(record.get("time")),
            "vehicle": int(record.get("vehicle", 0)),
            "partner": partner_label(record.get("partner"), names, obstacle_names),
            "point": [_m(v) for v in record.get("point", (math.nan, math.nan))],
            "impulse": [round(float(v), 1) for v in record.get("impulse", (0.0, 0.0))],
            "kind": record.get("kind"),
            "primary": primary,
            "bodies": bodies,
        })

    drawn_evidence = []
    for item in evidence or []:
        if not isinstance(item, Mapping):
            continue
        item = evidence_geometry(item)
        kind = item.get("kind")
        if kind in ("rest", "position", "poi"):
            entry = {"kind": kind, "vehicle": item.get("vehicle"), "x": _m(item.get("x")),
                     "y": _m(item.get("y")), "tol": _m(item.get("tolerance_xy")),
                     "heading": item.get("heading"), "htol": item.get("tolerance_heading")}
            for key in ("heading", "htol"):
                value = entry[key]
                entry[key] = round(float(value), 4) if value is not None and math.isfinite(float(value)) else None
            if entry["x"] is not None and entry["y"] is not None:
                drawn_evidence.append(entry)
        elif kind == "tire_mark" and item.get("points"):
            drawn_evidence.append({"kind": kind, "vehicle": item.get("vehicle"),
                                   "points": _points(item["points"])})

    view3d = view3d_data(spec, result, keep, recorded) if needs_view3d(spec) else None
    road = spec.get("road") or {}
    subtitle = []
    status = str(_attr(result, "status", "") or "").replace("_", " ")
    if status:
        subtitle.append(f"status: {status}")
    if road.get("mu") is not None:
        subtitle.append(f"road \u03bc = {float(road['mu']):.2f}")
    return to_jsonable({
        "schema": ANIMATION_SCHEMA,
        "title": title or case_name(case),
        "subtitle": " \u00b7 ".join(subtitle),
        "recorded": bool(recorded),
        "t": [round(float(t), 4) for t in frame_time],
        "vehicles": vehicles,
        "impacts": impacts,
        "zones": [{"name": z.get("name") or "zone", "mu": z.get("mu"), "polygon": _points(z.get("polygon") or [])}
                  for z in road.get("friction_zones") or []],
        "obstacles": [{"name": obstacle_names[j], "polygon": _points(o.get("polygon") or [])}
                      for j, o in enumerate(spec.get("obstacles") or [])],
        "evidence": drawn_evidence,
        **({"view3d": view3d} if view3d is not None else {}),
    })


def render_animation_html(data: Mapping[str, Any]) -> str:
    """The complete page for animation data from `animation_data`."""
    # JSON inside <script>: "</" must not appear; "\/" is a valid JSON escape for "/"
    payload = json.dumps(data, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    payload = payload.replace("</", "<\\/")
    has3d = "view3d" in data
    parts = {
        "TITLE": escape(str(data.get("title", "crashrecon"))),
        "STAGE3D": _STAGE3D if has3d else "",
        "VIEW3D": view3d_html() if has3d else "",
        "DATA": payload,
    }
    # one pass, so that no inserted text (a title, three.js) is searched for placeholders
    return re.sub(r"__(TITLE|STAGE3D|VIEW3D|DATA)__", lambda m: parts[m.group(1)], _TEMPLATE)


# the 3D view's panel (cases with a 3D vehicle or a terrain; animation3d.py, view3d.js)
_STAGE3D = """<div id="stage3d" style="position:relative;height:420px;margin:6px 16px;border:1px solid var(--line);
  border-radius:6px;overflow:hidden" aria-label="3D view: drag to orbit, wheel to zoom"></div>
<div class="controls"><label class="opt"><input type="checkbox" id="follow3d" checked> 3D view follows the
  first vehicle</label><span class="help" style="padding:0">3D view: drag to orbit, wheel to zoom; body
  boxes with roll and pitch on the terrain.</span></div>
"""


def write_animation_html(
    path: str | Path,
    spec: Mapping[str, Any],
    result: Any,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    title: str | None = None,
    case: Any = None,
    max_fps: float = 50.0,
) -> Path:
    """Write the self-contained animation page to `path`, atomically."""
    data = animation_data(spec, result, evidence=evidence, title=title, case=case, max_fps=max_fps)
    return write_text_atomic(path, render_animation_html(data))


_TEMPLATE = r"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="crashrecon">
<title>__TITLE__ · animation</title>
<style>
  :root { --ink: #111827; --muted: #6b7280; --line: #d1d5db; --panel: #f9fafb; }
  * { box-sizing: border-box; }
  body { margin: 0; font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
         color: var(--ink); background: #fff; }
  header { padding: 10px 16px 4px; }
  h1 { font-size: 18px; margin: 0; }
  .sub { color: var(--muted); font-size: 12px; }
  #stage { position: relative; margin: 6px 16px; border: 1px solid var(--line); border-radius: 6px;
           overflow: hidden; background: #fbfbf8; }
  canvas { display: block; width: 100%; cursor: grab; touch-action: none; }
  canvas.dragging { cursor: grabbing; }
  #hud { position: absolute; top: 8px; left: 8px; background: rgba(255,255,255,.88);
         border: 1px solid var(--line); border-radius: 4px; padding: 6px 8px; font-size: 12px;
         font-variant-numeric: tabular-nums; pointer-events: none; }
  #hud .t { font-weight: 600; font-size: 14px; }
  #hud .sw { display: inline-block; width: 10px; height: 10px; border-radius: 2px; margin-right: 4px;
             vertical-align: -1px; }
  .controls { display: flex; gap: 10px; align-items: center; padding: 4px 16px 12px; flex-wrap: wrap; }
  .controls button, .controls select { font: inherit; padding: 4px 10px; border: 1px solid var(--line);
         border-radius: 4px; background: var(--panel); cursor: pointer; }
  .controls button.primary { min-width: 76px; font-weight: 600; }
  #slider { flex: 1 1 300px; accent-color: #1f5fa8; }
  #time { font-variant-numeric: tabular-nums; min-width: 110px; text-align: right; }
  label.opt { color: var(--muted); font-size: 12px; user-select: none; }
  .help { color: var(--muted); font-size: 11px; padding: 0 16px 12px; }
</style>
</head>
<body>
<header>
  <h1 id="title"></h1>
  <div class="sub" id="subtitle"></div>
</header>
<div id="stage"><canvas id="view" aria-label="top-down animation of the collision"></canvas>
  <div id="hud"></div></div>
<div class="controls">
  <button id="play" class="primary" title="play / pause (space)">&#9654; Play</button>
  <button id="back" title="previous frame (&larr;)">&#9664;&#9664;</button>
  <button id="fwd" title="next frame (&rarr;)">&#9654;&#9654;</button>
  <input id="slider" type="range" min="0" max="1000" step="1" value="0" aria-label="time">
  <span id="time"></span>
  <label class="opt">speed
    <select id="speed">
      <option value="0.1">0.1&times;</option><option value="0.25">0.25&times;</option>
      <option value="0.5">0.5&times;</option><option value="1" selected>1&times;</option>
      <option value="2">2&times;</option><option value="4">4&times;</option>
    </select></label>
  <label class="opt"><input type="checkbox" id="showRest" checked> rest positions</label>
  <label class="opt"><input type="checkbox" id="showEvidence" checked> evidence</label>
  <label class="opt"><input type="checkbox" id="showPaths" checked> paths</label>
  <button id="reset" title="fit the view (double-click)">fit view</button>
</div>
__STAGE3D__<div class="help">Wheel: zoom · drag: pan · double-click: fit · space: play/pause · &larr;/&rarr;: step ·
  Home: start.
  X east, Y north, metres; times in seconds of simulation.</div>
<script type="application/json" id="crashrecon-data">__DATA__</script>
<script>
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("crashrecon-data").textContent);
  var T = D.t, N = T.length, t0 = T[0], t1 = T[N - 1];
  var canvas = document.getElementById("view"), ctx = canvas.getContext("2d");
  var slider = document.getElementById("slider"), playBtn = document.getElementById("play");
  var timeEl = document.getElementById("time"), hud = document.getElementById("hud");
  var speedSel = document.getElementById("speed");
  var opt = { rest: document.getElementById("showRest"), evidence: document.getElementById("showEvidence"),
              paths: document.getElementById("showPaths") };
  document.getElementById("title").textContent = D.title;
  document.getElementById("subtitle").textContent =
    D.subtitle + (D.recorded ? "" : " · no recorded history (final state only)");

  // decode frames: mm → m, 1e-4 rad → rad, cm/s → m/s
  D.vehicles.forEach(function (v) {
    var f = v.frames;
    v.X = f.x.map(function (a) { return a / 1000; });
    v.Y = f.y.map(function (a) { return a / 1000; });
    v.H = f.h.map(function (a) { return a / 1e4; });
    v.S = f.s.map(function (a) { return a / 1e4; });
    v.V = f.v.map(function (a) { return a / 100; });
    v.R = f.r.map(function (a) { return a / 1e4; });
    v.M = f.m;
    // world position of each wheel in each frame
    v.W = [[], [], [], []];
    for (var j = 0; j < N; j++) {
      var c = Math.cos(v.H[j]), s = Math.sin(v.H[j]);
      for (var k = 0; k < 4 && k < v.wheels.length; k++) {
        var wb = v.wheels[k];
        v.W[k].push([v.X[j] + c * wb[0] - s * wb[1], v.Y[j] + s * wb[0] + c * wb[1]]);
      }
    }
  });

  // the world box to fit
  var box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  function grow(x, y) { if (x === null || y === null) return;
    box.x0 = Math.min(box.x0, x); box.x1 = Math.max(box.x1, x);
    box.y0 = Math.min(box.y0, y); box.y1 = Math.max(box.y1, y); }
  D.vehicles.forEach(function (v) {
    var reach = 0; v.outline.forEach(function (p) { reach = Math.max(reach, Math.hypot(p[0], p[1])); });
    for (var j = 0; j < N; j++) { grow(v.X[j] - reach, v.Y[j] - reach); grow(v.X[j] + reach, v.Y[j] + reach); }
  });
  D.evidence.forEach(function (e) {
    if (e.points) e.points.forEach(function (p) { grow(p[0], p[1]); });
    else { var r = e.tol || 0; grow(e.x - r, e.y - r); grow(e.x + r, e.y + r); }
  });
  if (!isFinite(box.x0)) box = { x0: -10, y0: -10, x1: 10, y1: 10 };
  (function pad() { var cx = (box.x0 + box.x1) / 2, cy = (box.y0 + box.y1) / 2;
    var w = Math.max(box.x1 - box.x0, 10) * 1.1 + 2, h = Math.max(box.y1 - box.y0, 10) * 1.1 + 2;
    box = { x0: cx - w / 2, x1: cx + w / 2, y0: cy - h / 2, y1: cy + h / 2 }; })();

  // the terrain grid as an image, one pixel per node (row 0 at the bottom)
  var terrainImage = null;
  if (D.view3d && D.view3d.terrain.kind === "grid") (function () {
    var tg = D.view3d.terrain, img = document.createElement("canvas");
    img.width = tg.nx; img.height = tg.ny;
    var g = img.getContext("2d"), px = g.createImageData(tg.nx, tg.ny), lo = Infinity, hi = -Infinity;
    tg.h.forEach(function (a) { lo = Math.min(lo, a); hi = Math.max(hi, a); });
    for (var j = 0; j < tg.ny; j++) for (var i = 0; i < tg.nx; i++) {
      var u = hi > lo ? (tg.h[j * tg.nx + i] - lo) / (hi - lo) : 0.5, o = 4 * ((tg.ny - 1 - j) * tg.nx + i);
      px.data[o] = 107 + u * 93; px.data[o + 1] = 143 + u * 42; px.data[o + 2] = 78 + u * 60; px.data[o + 3] = 255;
    }
    g.putImageData(px, 0, 0); terrainImage = img;
  })();

  // view transform: screen = (world - centre) * scale, Y up
  var view = { cx: 0, cy: 0, scale: 1 }, dpr = window.devicePixelRatio || 1, cssW = 800, cssH = 500;
  function fit() {
    view.cx = (box.x0 + box.x1) / 2; view.cy = (box.y0 + box.y1) / 2;
    view.scale = Math.min(cssW / (box.x1 - box.x0), cssH / (box.y1 - box.y0));
  }
  function resize() {
    cssW = canvas.parentElement.clientWidth;
    var aspect = (box.y1 - box.y0) / (box.x1 - box.x0);
    cssH = Math.round(Math.min(Math.max(cssW * aspect, 320), window.innerHeight * 0.72));
    canvas.style.height = cssH + "px";
    canvas.width = Math.round(cssW * dpr); canvas.height = Math.round(cssH * dpr);
    fit(); draw();
  }
  function sx(x) { return cssW / 2 + (x - view.cx) * view.scale; }
  function sy(y) { return cssH / 2 - (y - view.cy) * view.scale; }
  function wx(px) { return view.cx + (px - cssW / 2) / view.scale; }
  function wy(py) { return view.cy - (py - cssH / 2) / view.scale; }

  function toWorld(pts, x, y, h) {
    var c = Math.cos(h), s = Math.sin(h);
    return pts.map(function (p) { return [x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]]; });
  }
  function poly(pts, close) {
    ctx.beginPath();
    pts.forEach(function (p, i) { if (i) ctx.lineTo(sx(p[0]), sy(p[1])); else ctx.moveTo(sx(p[0]), sy(p[1])); });
    if (close) ctx.closePath();
  }
  function arrow(x0, y0, x1, y1, color, width) { arrowPx(sx(x0), sy(y0), sx(x1), sy(y1), color, width); }
  function arrowPx(X0, Y0, X1, Y1, color, width) {
    var a = Math.atan2(Y1 - Y0, X1 - X0), L = 5 + 3 * width;
    ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = width;
    ctx.beginPath(); ctx.moveTo(X0, Y0);
    ctx.lineTo(X1 - Math.cos(a) * L * 0.8, Y1 - Math.sin(a) * L * 0.8); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(X1, Y1);
    ctx.lineTo(X1 - L * Math.cos(a - 0.4), Y1 - L * Math.sin(a - 0.4));
    ctx.lineTo(X1 - L * Math.cos(a + 0.4), Y1 - L * Math.sin(a + 0.4)); ctx.closePath(); ctx.fill();
  }
  function label(text, X, Y, color, bold) {
    ctx.font = (bold ? "600 " : "") + "12px system-ui, sans-serif";
    ctx.lineWidth = 3; ctx.strokeStyle = "rgba(255,255,255,.9)"; ctx.strokeText(text, X, Y);
    ctx.fillStyle = color; ctx.fillText(text, X, Y);
  }
  function centroid(pts) {
    var c = [0, 0];
    pts.forEach(function (p) { c[0] += p[0] / pts.length; c[1] += p[1] / pts.length; });
    return c;
  }
  function niceStep(target) {
    var e = Math.pow(10, Math.floor(Math.log10(target))), m = target / e;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * e;
  }

  // state at time t: frame index and interpolation fraction
  function locate(t) {
    if (t <= T[0]) return [0, 0];
    if (t >= T[N - 1]) return [N - 1, 0];
    var lo = 0, hi = N - 1;
    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (T[mid] <= t) lo = mid; else hi = mid; }
    return [lo, (t - T[lo]) / (T[hi] - T[lo])];
  }
  function lerp(a, j, f) { return f > 0 && j + 1 < a.length ? a[j] + (a[j + 1] - a[j]) * f : a[j]; }

  function drawVehicle(v, x, y, h, steer, mode) {
    var out = toWorld(v.outline, x, y, h);
    poly(out, true);
    if (mode === "ghost") {
      ctx.setLineDash([5, 4]); ctx.strokeStyle = v.color; ctx.globalAlpha = 0.55; ctx.lineWidth = 1.2;
      ctx.stroke(); ctx.setLineDash([]); ctx.globalAlpha = 1; return;
    }
    ctx.fillStyle = v.color; ctx.globalAlpha = 0.55; ctx.fill(); ctx.globalAlpha = 1;
    ctx.strokeStyle = v.color; ctx.lineWidth = 2; ctx.stroke();
    var tl = 0.31, tw = 0.105, tire = [[tl, tw], [-tl, tw], [-tl, -tw], [tl, -tw]];
    v.wheels.forEach(function (wb, k) {
      var d = k < 2 ? steer : 0, c = Math.cos(d), s = Math.sin(d);
      var tb = tire.map(function (p) { return [wb[0] + c * p[0] - s * p[1], wb[1] + s * p[0] + c * p[1]]; });
      poly(toWorld(tb, x, y, h), true); ctx.fillStyle = "#1f2937"; ctx.fill();
    });
    var front = 0; v.outline.forEach(function (p) { front = Math.max(front, p[0]); });
    arrow(x, y, x + Math.cos(h) * front * 0.62, y + Math.sin(h) * front * 0.62, "#ffffff", 1.6);
    var top = Infinity; out.forEach(function (p) { top = Math.min(top, sy(p[1])); });
    ctx.textAlign = "center"; label(v.name, sx(x), top - 6, v.color, true); ctx.textAlign = "left";
  }

  function draw() {
    var t = time;
    if (window.crashreconView3d) window.crashreconView3d(t);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cssW, cssH); ctx.fillStyle = "#fbfbf8"; ctx.fillRect(0, 0, cssW, cssH);
    // grid
    var step = niceStep(80 / view.scale);
    var gx0 = Math.floor(wx(0) / step) * step, gy0 = Math.floor(wy(cssH) / step) * step;
    ctx.strokeStyle = "#e7e7e1"; ctx.lineWidth = 1; ctx.beginPath();
    for (var gx = gx0; gx <= wx(cssW); gx += step) { ctx.moveTo(sx(gx), 0); ctx.lineTo(sx(gx), cssH); }
    for (var gy = gy0; gy <= wy(0); gy += step) { ctx.moveTo(0, sy(gy)); ctx.lineTo(cssW, sy(gy)); }
    ctx.stroke();
    // terrain heights (3D cases): shaded cells, low green to high sand, under everything
    if (terrainImage) {
      var tg = D.view3d.terrain;
      ctx.globalAlpha = 0.55; ctx.imageSmoothingEnabled = true;
      ctx.drawImage(terrainImage, sx(tg.origin[0] - tg.spacing[0] / 2), sy(tg.origin[1] + (tg.ny - 0.5) * tg.spacing[1]),
                    tg.nx * tg.spacing[0] * view.scale, tg.ny * tg.spacing[1] * view.scale);
      ctx.globalAlpha = 1;
    }
    // friction zones and obstacles
    D.zones.forEach(function (z) {
      if (z.polygon.length < 3) return;
      poly(z.polygon, true); ctx.fillStyle = z.mu < 0.6 ? "rgba(134,185,107,.28)" : "rgba(201,178,124,.28)"; ctx.fill();
      ctx.strokeStyle = "rgba(101,140,80,.6)"; ctx.lineWidth = 1; ctx.stroke();
      var c = centroid(z.polygon);
      ctx.textAlign = "center";
      label(z.name + "  \u03bc = " + Number(z.mu).toFixed(2), sx(c[0]), sy(c[1]), "#3f6212", false);
      ctx.textAlign = "left";
    });
    D.obstacles.forEach(function (o) {
      if (o.polygon.length < 3) return;
      poly(o.polygon, true); ctx.fillStyle = "rgba(107,114,128,.6)"; ctx.fill();
      ctx.strokeStyle = "#374151"; ctx.lineWidth = 1; ctx.stroke();
      var c = centroid(o.polygon);
      ctx.textAlign = "center"; label(o.name, sx(c[0]), sy(c[1]) + 16, "#374151", false); ctx.textAlign = "left";
    });
    var loc = locate(t), j = loc[0], f = loc[1];
    // tire marks laid down so far (locked: dark and wide; sliding: grey)
    D.vehicles.forEach(function (v) {
      [[1, "rgba(120,113,108,.9)", 1.2], [16, "rgba(28,25,23,.95)", 2.2]].forEach(function (st) {
        ctx.strokeStyle = st[1]; ctx.lineWidth = st[2]; ctx.beginPath();
        for (var k = 0; k < v.W.length; k++) {
          var bit = st[0] << k;
          for (var q = 1; q <= j; q++) {
            if ((v.M[q] & bit) && (v.M[q - 1] & bit) && (st[0] === 16 || !(v.M[q] & (16 << k)))) {
              ctx.moveTo(sx(v.W[k][q - 1][0]), sy(v.W[k][q - 1][1])); ctx.lineTo(sx(v.W[k][q][0]), sy(v.W[k][q][1]));
            }
          }
        }
        ctx.stroke();
      });
    });
    // paths: whole path faint dashed, travelled part solid
    if (opt.paths.checked) D.vehicles.forEach(function (v) {
      ctx.strokeStyle = v.color; ctx.globalAlpha = 0.35; ctx.lineWidth = 1; ctx.setLineDash([4, 4]);
      poly(v.X.map(function (x, q) { return [x, v.Y[q]]; }), false); ctx.stroke();
      ctx.setLineDash([]); ctx.globalAlpha = 1; ctx.lineWidth = 1.6;
      var done = []; for (var q = 0; q <= j; q++) done.push([v.X[q], v.Y[q]]);
      done.push([lerp(v.X, j, f), lerp(v.Y, j, f)]); poly(done, false); ctx.stroke();
    });
    // evidence
    if (opt.evidence.checked) D.evidence.forEach(function (e) {
      var owner = (e.vehicle !== null && e.vehicle !== undefined) ? D.vehicles[e.vehicle] : null;
      var color = owner && e.kind !== "poi" ? owner.color : "#111827";
      if (e.kind === "tire_mark") {
        ctx.setLineDash([8, 4]); ctx.strokeStyle = "#d97706"; ctx.lineWidth = 2.4;
        poly(e.points, false); ctx.stroke(); ctx.setLineDash([]);
        return;
      }
      var X = sx(e.x), Y = sy(e.y);
      if (e.tol) { ctx.setLineDash([4, 3]); ctx.strokeStyle = color; ctx.lineWidth = 1.2; ctx.beginPath();
        ctx.arc(X, Y, e.tol * view.scale, 0, 2 * Math.PI); ctx.stroke(); ctx.setLineDash([]); }
      if (e.kind === "poi") {
        ctx.fillStyle = "#facc15"; ctx.strokeStyle = "#111827"; ctx.lineWidth = 1; ctx.beginPath();
        for (var q = 0; q < 10; q++) { var a = -Math.PI / 2 + q * Math.PI / 5, r = q % 2 ? 3.5 : 8;
          ctx.lineTo(X + r * Math.cos(a), Y + r * Math.sin(a)); }
        ctx.closePath(); ctx.fill(); ctx.stroke(); return;
      }
      if (e.heading !== null) {
        var reach = Math.max(1.6, 1.4 * (e.tol || 0));
        if (e.htol) { ctx.fillStyle = color; ctx.globalAlpha = 0.18; ctx.beginPath(); ctx.moveTo(X, Y);
          ctx.arc(X, Y, reach * view.scale, -(e.heading + e.htol), -(e.heading - e.htol));
          ctx.closePath(); ctx.fill(); ctx.globalAlpha = 1; }
        ctx.strokeStyle = color; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(X, Y);
        ctx.lineTo(sx(e.x + reach * Math.cos(e.heading)), sy(e.y + reach * Math.sin(e.heading))); ctx.stroke();
      }
      ctx.strokeStyle = color; ctx.lineWidth = 2.2; ctx.beginPath();
      ctx.moveTo(X - 5, Y - 5); ctx.lineTo(X + 5, Y + 5);
      ctx.moveTo(X + 5, Y - 5); ctx.lineTo(X - 5, Y + 5); ctx.stroke();
    });
    // rest positions (ghosts) and outlines at impact once the impact has happened
    if (opt.rest.checked) D.vehicles.forEach(function (v) {
      if (v.rest[0] !== null) drawVehicle(v, v.rest[0], v.rest[1], v.rest[2], 0, "ghost");
    });
    D.impacts.forEach(function (im) {
      if (t < im.t || !im.primary) return;
      im.bodies.forEach(function (b) { var v = D.vehicles[b.vehicle];
        if (v && b.pose && opt.rest.checked) drawVehicle(v, b.pose[0], b.pose[1], b.pose[2], 0, "ghost"); });
    });
    // vehicles now
    D.vehicles.forEach(function (v) {
      drawVehicle(v, lerp(v.X, j, f), lerp(v.Y, j, f), lerp(v.H, j, f), lerp(v.S, j, f), "solid");
    });
    // impulses: bright for 0.6 s after the impact, then the point stays marked
    var largest = 0;
    D.impacts.forEach(function (im) { largest = Math.max(largest, Math.hypot(im.impulse[0], im.impulse[1])); });
    D.impacts.forEach(function (im) {
      if (t < im.t || im.point[0] === null) return;
      var X = sx(im.point[0]), Y = sy(im.point[1]), mag = Math.hypot(im.impulse[0], im.impulse[1]);
      if (t - im.t < 0.6 && mag > 0) {
        var L = 2.6 * mag / largest;
        var tipX = im.point[0] + L * im.impulse[0] / mag, tipY = im.point[1] + L * im.impulse[1] / mag;
        arrow(im.point[0], im.point[1], tipX, tipY, "#b91c1c", 3);
        label((mag / 1000).toFixed(1) + " kN\u00b7s", sx(tipX) + 6, sy(tipY), "#b91c1c", true);
      }
      ctx.fillStyle = "#fff"; ctx.strokeStyle = "#b91c1c"; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(X, Y, 5, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    });
    // scale bar and north arrow
    var bar = niceStep(cssW / 6 / view.scale), bx = 14, by = cssH - 18;
    ctx.fillStyle = "rgba(255,255,255,.85)"; ctx.fillRect(bx - 6, by - 22, bar * view.scale + 12, 30);
    ctx.fillStyle = "#111827"; ctx.fillRect(bx, by, bar * view.scale, 4);
    ctx.font = "12px system-ui, sans-serif"; ctx.textAlign = "center";
    ctx.fillText(bar + " m", bx + bar * view.scale / 2, by - 6);
    arrowPx(cssW - 24, 58, cssW - 24, 22, "#111827", 2);
    ctx.font = "600 12px system-ui, sans-serif"; ctx.fillText("N", cssW - 24, 16);
    ctx.textAlign = "left";
    // readouts
    timeEl.textContent = "t = " + t.toFixed(2) + " s / " + t1.toFixed(2) + " s";
    var rows = ['<div class="t">t = ' + t.toFixed(2) + ' s</div>'];
    D.vehicles.forEach(function (v) {
      var speed = lerp(v.V, j, f) * 3.6, r = lerp(v.R, j, f) * 180 / Math.PI;
      rows.push('<div><span class="sw" style="background:' + v.color + '"></span>' + escapeHtml(v.name) + ": " +
                speed.toFixed(1) + " km/h, " + r.toFixed(0) + " \u00b0/s" +
                (v.rest_time !== null && t >= v.rest_time ? " (at rest)" : "") + "</div>");
    });
    D.impacts.forEach(function (im, q) {
      if (im.t === null || t < im.t || !im.primary) return;
      var dvs = im.bodies.map(function (b) {
        var v = D.vehicles[b.vehicle];
        return b.dv_kmh === null || !v ? "" : ", \u0394v " + escapeHtml(v.name) + " " + b.dv_kmh.toFixed(1) + " km/h";
      });
      rows.push('<div style="color:#b91c1c">impact ' + (q + 1) + " at " + im.t.toFixed(3) + " s (" +
                escapeHtml(im.kind) + ")" + dvs.join("") + "</div>");
    });
    var secondary = D.impacts.filter(function (im) { return !im.primary && im.t !== null && t >= im.t; }).length;
    if (secondary) rows.push('<div style="color:#b91c1c">+ ' + secondary + " secondary impulse" +
                             (secondary > 1 ? "s" : "") + " during contact</div>");
    hud.innerHTML = rows.join("");
  }
  var ENTITIES = { "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" };
  function escapeHtml(s) { return String(s).replace(/[&<>"]/g, function (c) { return ENTITIES[c]; }); }

  // playback
  var time = t0, playing = false, last = null;
  function setTime(t) { time = Math.min(Math.max(t, t0), t1);
    slider.value = t1 > t0 ? Math.round(1000 * (time - t0) / (t1 - t0)) : 0; draw(); }
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      var t = time + (now - last) / 1000 * parseFloat(speedSel.value);
      if (t >= t1) { setTime(t1); pause(); return; }
      setTime(t);
    }
    last = now; requestAnimationFrame(tick);
  }
  function play() {
    if (time >= t1) setTime(t0);
    playing = true; last = null; playBtn.innerHTML = "&#10074;&#10074; Pause"; requestAnimationFrame(tick);
  }
  function pause() { playing = false; playBtn.innerHTML = "&#9654; Play"; }
  function stepFrame(d) { pause(); var q = locate(time)[0] + d; if (d < 0 && T[locate(time)[0]] < time) q += 1;
    setTime(T[Math.min(Math.max(q, 0), N - 1)]); }
  playBtn.addEventListener("click", function () { playing ? pause() : play(); });
  document.getElementById("back").addEventListener("click", function () { stepFrame(-1); });
  document.getElementById("fwd").addEventListener("click", function () { stepFrame(1); });
  document.getElementById("reset").addEventListener("click", function () { fit(); draw(); });
  slider.addEventListener("input", function () { pause(); setTime(t0 + (t1 - t0) * slider.value / 1000); });
  [opt.rest, opt.evidence, opt.paths].forEach(function (el) { el.addEventListener("change", draw); });
  document.addEventListener("keydown", function (ev) {
    var tag = ev.target && ev.target.tagName;
    if (tag === "SELECT" || (tag === "INPUT" && ev.target.type !== "range")) return;
    if (ev.key === " ") { ev.preventDefault(); playing ? pause() : play(); }
    else if (ev.key === "ArrowRight") { ev.preventDefault(); stepFrame(1); }
    else if (ev.key === "ArrowLeft") { ev.preventDefault(); stepFrame(-1); }
    else if (ev.key === "Home") { ev.preventDefault(); pause(); setTime(t0); }
  });
  // zoom about the cursor, pan by dragging
  canvas.addEventListener("wheel", function (ev) {
    ev.preventDefault(); var r = canvas.getBoundingClientRect(), px = ev.clientX - r.left, py = ev.clientY - r.top;
    var x = wx(px), y = wy(py), k = Math.exp(-ev.deltaY * 0.0015);
    view.scale *= k; view.cx = x - (px - cssW / 2) / view.scale; view.cy = y + (py - cssH / 2) / view.scale; draw();
  }, { passive: false });
  var drag = null;
  canvas.addEventListener("pointerdown", function (ev) { drag = [ev.clientX, ev.clientY, view.cx, view.cy];
    canvas.setPointerCapture(ev.pointerId); canvas.classList.add("dragging"); });
  canvas.addEventListener("pointermove", function (ev) { if (!drag) return;
    view.cx = drag[2] - (ev.clientX - drag[0]) / view.scale;
    view.cy = drag[3] + (ev.clientY - drag[1]) / view.scale; draw(); });
  canvas.addEventListener("pointerup", function () { drag = null; canvas.classList.remove("dragging"); });
  canvas.addEventListener("dblclick", function () { fit(); draw(); });
  window.addEventListener("resize", resize);
  resize(); setTime(t0);
})();
</script>
__VIEW3D__</body>
</html>
"""
