"""`scene.png`: a top-down collision diagram drawn to scale.

What is drawn, back to front: friction zones (shaded, labelled with μ), obstacles (hatched),
CG paths with a dot every second, tire marks where a wheel slid (locked wheels darker),
vehicle outlines every second (faint), at each impact (light fill) and at rest (strong fill),
each with its wheels (front wheels at the recorded steer angle) and a heading tick, the
impulse vector at the impulse point, and the evidence: rest/position markers with their
tolerance circle and heading tolerance wedge, points of impact, measured tire marks. A scale
bar, a north arrow, a legend and an impact summary frame the picture.

World frame: X east (right), Y north (up), heading ψ counter-clockwise from +X, metres.
Matplotlib runs on the Agg canvas only (no pyplot, no display, thread-safe).
"""

from __future__ import annotations

import io
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib import patheffects
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon, Wedge

from .atomic import atomic_open
from .resultdoc import case_name, vehicle_names

__all__ = [
    "VEHICLE_COLORS",
    "body_to_world",
    "evidence_geometry",
    "render_scene",
    "scene_png_bytes",
    "vehicle_color",
    "write_scene_png",
]

#: Colours for vehicles 1, 2, … (colour-blind-safe, dark enough for white labels).
VEHICLE_COLORS = ("#1f5fa8", "#c2410c", "#15803d", "#7e22ce", "#a16207", "#475569")
IMPULSE_COLOR = "#b91c1c"
EVIDENCE_COLOR = "#111827"
SKID_COLOR = "#1c1917"
SCUFF_COLOR = "#78716c"
MEASURED_MARK_COLOR = "#d97706"
OBSTACLE_COLOR = "#6b7280"

# drawn tyre footprint, m (real tyres are ~0.6 m × 0.2 m)
_TIRE_LENGTH = 0.62
_TIRE_WIDTH = 0.21

_HALO = [patheffects.withStroke(linewidth=3, foreground="white")]
# gid of labels that are moved back inside the map if they stick out
_INSIDE = "crashrecon-keep-inside"


def vehicle_color(index: int) -> str:
    """The colour of vehicle `index` in every picture."""
    return VEHICLE_COLORS[index % len(VEHICLE_COLORS)]


def body_to_world(points_b: np.ndarray, pose: Sequence[float]) -> np.ndarray:
    """Body-frame points (N, 2) to world: p_w = R(ψ) p_b + [X, Y]."""
    x, y, psi = (float(v) for v in pose[:3])
    c, s = math.cos(psi), math.sin(psi)
    points_b = np.asarray(points_b, dtype=float).reshape(-1, 2)
    return points_b @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def _attr(obj: Any, name: str, default: Any = None) -> Any:
    if isinstance(obj, Mapping):
        return obj.get(name, default)
    return getattr(obj, name, default)


def _outline_from_spec(vehicle: Mapping[str, Any]) -> np.ndarray:
    outline = vehicle.get("outline") or {}
    if "polygon" in outline:
        return np.asarray(outline["polygon"], dtype=float)
    rect = outline.get("rectangle") or {}
    length = float(rect.get("length", 4.5))
    width = float(rect.get("width", 1.8))
    front = float(rect.get("front_overhang", 0.9)) + float(vehicle.get("cg_to_front_axle", 1.2))
    rear = front - length
    return np.array([[front, -width / 2], [front, width / 2], [rear, width / 2], [rear, -width / 2]])


def _wheels_from_spec(vehicle: Mapping[str, Any]) -> np.ndarray:
    a = float(vehicle.get("cg_to_front_axle", 1.2))
    b = float(vehicle.get("wheelbase", 2.7)) - a
    tf = float(vehicle.get("track_front", 1.5)) / 2
    tr = float(vehicle.get("track_rear", 1.5)) / 2
    return np.array([[a, tf], [a, -tf], [-b, tr], [-b, -tr]])


def vehicle_shapes(spec: Mapping[str, Any], result: Any, count: int) -> list[dict[str, np.ndarray]]:
    """Per vehicle `outline_b` (N, 2) and `wheels_b` (4, 2), from the result's geometry.

    Falls back to the spec's outline and axle geometry when the result carries none.
    """
    geometry = _attr(result, "geometry") or {}
    geo_vehicles = list(geometry.get("vehicles") or []) if isinstance(geometry, Mapping) else []
    spec_vehicles = list(spec.get("vehicles") or [])
    shapes = []
    for i in range(count):
        geo = geo_vehicles[i] if i < len(geo_vehicles) else {}
        sv = spec_vehicles[i] if i < len(spec_vehicles) else {}
        outline = geo.get("outline_b")
        wheels = geo.get("wheels_b")
        shapes.append({
            "outline_b": np.asarray(outline, dtype=float) if outline is not None else _outline_from_spec(sv),
            "wheels_b": np.asarray(wheels, dtype=float) if wheels is not None else _wheels_from_spec(sv),
        })
    return shapes


def evidence_geometry(item: Mapping[str, Any]) -> Mapping[str, Any]:
    """The drawable part of an evidence entry (top level, or nested under `item`/`evidence`)."""
    for key in ("item", "evidence"):
        nested = item.get(key)
        if isinstance(nested, Mapping) and "kind" in nested:
            return {**nested, **{k: v for k, v in item.items() if k not in (key,)}}
    return item


def _finite(*values: Any) -> bool:
    try:
        return all(v is not None and math.isfinite(float(v)) for v in values)
    except (TypeError, ValueError):
        return False


def _nice_length(span: float) -> float:
    """A round scale-bar length of about a fifth of `span`."""
    target = max(span / 5.0, 1e-3)
    exponent = math.floor(math.log10(target))
    for mantissa in (5, 2, 1):
        value = mantissa * 10**exponent
        if value <= target:
            return float(value)
    return float(10**exponent)


class _History:
    """Recorded poses and wheel states with time interpolation."""

    def __init__(self, result: Any):
        history = _attr(result, "history") or {}
        self.time = np.asarray(history.get("time", np.zeros(0)), dtype=float)
        self.pose = np.asarray(history.get("pose", np.zeros((0, 0, 3))), dtype=float)
        if self.pose.ndim != 3 or self.pose.shape[1] != self.time.size:
            self.pose = np.zeros((0, self.time.size, 3))
        n_vehicles, n_times = self.pose.shape[:2]
        self.steer = np.asarray(history.get("steer", np.zeros((n_vehicles, n_times))), dtype=float)
        self.sliding = np.asarray(history.get("sliding", np.zeros((n_vehicles, n_times, 4))), dtype=bool)
        self.locked = np.asarray(history.get("locked", np.zeros((n_vehicles, n_times, 4))), dtype=bool)

    @property
    def recorded(self) -> bool:
        return self.time.size > 0 and self.pose.shape[0] > 0

    def pose_at(self, vehicle: int, t: float) -> np.ndarray:
        return np.array([np.interp(t, self.time, self.pose[vehicle, :, k]) for k in range(3)])

    def steer_at(self, vehicle: int, t: float) -> float:
        if self.steer.shape[:2] != self.pose.shape[:2]:
            return 0.0
        return float(np.interp(t, self.time, self.steer[vehicle]))


def _draw_vehicle(
    ax: Any,
    shape: Mapping[str, np.ndarray],
    pose: Sequence[float],
    color: str,
    *,
    style: str,
    steer: float = 0.0,
    zorder: float = 5,
) -> np.ndarray:
    """Outline, wheels and heading tick of one vehicle; returns the world outline."""
    outline_w = body_to_world(shape["outline_b"], pose)
    if style == "faint":
        ax.add_patch(Polygon(outline_w, closed=True, facecolor="none", edgecolor=color,
                             linewidth=0.7, alpha=0.35, zorder=zorder))
        return outline_w
    if style == "impact":
        face, face_alpha, edge_width = color, 0.18, 1.6
    else:  # rest
        face, face_alpha, edge_width = color, 0.55, 2.0
    ax.add_patch(Polygon(outline_w, closed=True, facecolor=face, alpha=face_alpha,
                         edgecolor="none", zorder=zorder))
    ax.add_patch(Polygon(outline_w, closed=True, facecolor="none", edgecolor=color,
                         linewidth=edge_width, zorder=zorder + 0.2,
                         linestyle="-" if style == "rest" else (0, (4, 1.5))))
    # wheels: footprint rectangles, front pair turned by the steer angle
    half = np.array([[_TIRE_LENGTH / 2, _TIRE_WIDTH / 2], [-_TIRE_LENGTH / 2, _TIRE_WIDTH / 2],
                     [-_TIRE_LENGTH / 2, -_TIRE_WIDTH / 2], [_TIRE_LENGTH / 2, -_TIRE_WIDTH / 2]])
    for k, centre in enumerate(np.asarray(shape["wheels_b"], dtype=float)[:4]):
        delta = steer if k < 2 else 0.0
        tire_b = body_to_world(half, (centre[0], centre[1], delta))
        ax.add_patch(Polygon(body_to_world(tire_b, pose), closed=True, facecolor="#1f2937",
                             edgecolor="none", alpha=0.9 if style == "rest" else 0.6,
                             zorder=zorder + 0.1))
    # heading tick: CG to front, with an arrow head
    front_x = float(np.max(shape["outline_b"][:, 0]))
    tick = body_to_world(np.array([[0.0, 0.0], [0.62 * front_x, 0.0]]), pose)
    ax.annotate("", xy=tick[1], xytext=tick[0],
                arrowprops=dict(arrowstyle="-|>", color="white" if style == "rest" else color,
                                lw=1.3, mutation_scale=9, shrinkA=0, shrinkB=0),
                zorder=zorder + 0.3)
    ax.plot([pose[0]], [pose[1]], marker="o", markersize=3.2,
            color="white" if style == "rest" else color, zorder=zorder + 0.3)
    return outline_w


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) index pairs of consecutive True values."""
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return list(zip(edges[::2], edges[1::2], strict=True))


def primary_impacts(impacts: Sequence[Mapping[str, Any]], gap: float = 0.5) -> list[bool]:
    """Which impulses start a contact: the first of their pair, or the first after `gap` s.

    Automatic contact detection exchanges secondary impulses while outlines still overlap;
    those are drawn small and summarised, not as separate impacts.
    """
    last: dict[tuple[int, str], float] = {}
    primary = []
    for record in impacts:
        pair = (int(record.get("vehicle", 0)), json.dumps(record.get("partner"), sort_keys=True))
        t = float(record.get("time", math.nan))
        previous = last.get(pair)
        primary.append(previous is None or not (t - previous <= gap))
        last[pair] = t
    return primary


class _SceneInputs:
    """What the map layers draw, gathered once from the spec, result and evidence."""

    def __init__(self, spec: Mapping[str, Any], result: Any,
                 evidence: Sequence[Mapping[str, Any]] | None):
        self.spec = spec
        self.outcomes = list(_attr(result, "vehicles") or [])
        self.n_vehicles = len(self.outcomes)
        self.names = vehicle_names(spec, self.n_vehicles)
        self.shapes = vehicle_shapes(spec, result, self.n_vehicles)
        self.history = _History(result)
        self.impacts = list(_attr(result, "impacts") or [])
        self.primary = primary_impacts(self.impacts)
        self.evidence = [evidence_geometry(e) for e in (evidence or []) if isinstance(e, Mapping)]


def _draw_layers(ax: Any, scene: "_SceneInputs", labels: bool = True) -> dict[str, Any]:
    """Draw every map layer on `ax`; returns legend handles and the extents to keep in view.

    `labels=False` leaves out text (for the zoomed inset of the impact).
    """
    spec, outcomes, n_vehicles = scene.spec, scene.outcomes, scene.n_vehicles
    names, shapes, history = scene.names, scene.shapes, scene.history
    impacts, evidence, primary = scene.impacts, scene.evidence, scene.primary

    # everything that must be in view (outlines, evidence, impacts), for the limits
    extent: list[np.ndarray] = []
    impact_extent: list[np.ndarray] = []
    handles: list[Any] = []

    # terrain heights (3D cases): shaded under everything, with 0.5 m contours
    grid = (spec.get("terrain") or {}).get("grid")
    if grid:
        z = np.asarray(grid["heights"], dtype=float)
        x0, y0 = grid["origin"]
        dx, dy = grid["spacing"]
        extent_xy = (x0 - dx / 2, x0 + (z.shape[1] - 0.5) * dx, y0 - dy / 2, y0 + (z.shape[0] - 0.5) * dy)
        from matplotlib.colors import LinearSegmentedColormap

        ground = LinearSegmentedColormap.from_list("ground", ["#6b8f4e", "#c8b98a"])  # low grass to high sand
        ax.imshow(z, origin="lower", extent=extent_xy, cmap=ground, alpha=0.4, zorder=0.5,
                  interpolation="bilinear", aspect="auto")
        if z.max() - z.min() >= 0.5:
            xs, ys = x0 + dx * np.arange(z.shape[1]), y0 + dy * np.arange(z.shape[0])
            levels = np.arange(math.floor(z.min() / 0.5) * 0.5, z.max() + 0.5, 0.5)
            ax.contour(xs, ys, z, levels=levels, colors="#57534e", linewidths=0.5, alpha=0.6, zorder=0.6)

    # friction zones and obstacles
    road = spec.get("road") or {}
    zone_boxes: list[np.ndarray] = []
    obstacle_boxes: list[np.ndarray] = []
    for zone in road.get("friction_zones") or []:
        poly = np.asarray(zone.get("polygon") or [], dtype=float)
        if poly.shape[0] < 3:
            continue
        mu = float(zone.get("mu", math.nan))
        shade = "#86b96b" if mu < 0.6 else "#c9b27c"
        ax.add_patch(Polygon(poly, closed=True, facecolor=shade, alpha=0.28, edgecolor=shade,
                             linewidth=1.0, zorder=1))
        zone_boxes.append(np.array([poly.min(axis=0), poly.max(axis=0)]))
        label = f"{zone.get('name') or 'zone'}  μ = {mu:.2f}"
        if labels:
            ax.annotate(label, xy=poly.mean(axis=0), ha="center", va="center", fontsize=8,
                        color="#3f6212", zorder=1.5, annotation_clip=True, path_effects=_HALO)
    for j, obstacle in enumerate(spec.get("obstacles") or []):
        poly = np.asarray(obstacle.get("polygon") or [], dtype=float)
        if poly.shape[0] < 3:
            continue
        ax.add_patch(Polygon(poly, closed=True, facecolor=OBSTACLE_COLOR, alpha=0.55,
                             edgecolor="#374151", hatch="////", linewidth=1.0, zorder=2))
        obstacle_boxes.append(np.array([poly.min(axis=0), poly.max(axis=0)]))
        if labels:
            ax.annotate(obstacle.get("name") or f"obstacle {j + 1}", xy=poly.mean(axis=0),
                        xytext=(0, -10), textcoords="offset points", ha="center", va="top",
                        fontsize=8, color="#374151", zorder=2.5, annotation_clip=True,
                        path_effects=_HALO)

    # CG paths with a dot each second
    rest_times = []
    for outcome in outcomes:
        rest_time = outcome.get("rest_time")
        rest_times.append(float(rest_time) if _finite(rest_time) else None)
    if history.recorded:
        t_end = float(history.time[-1])
        for i in range(min(n_vehicles, history.pose.shape[0])):
            color = vehicle_color(i)
            xy = history.pose[i, :, :2]
            ax.plot(xy[:, 0], xy[:, 1], color=color, linewidth=1.3, zorder=3.5,
                    solid_capstyle="round")
            stop = rest_times[i] if rest_times[i] is not None else t_end
            seconds = np.arange(0.0, stop - 0.15 + 1e-9, 1.0)
            for t in seconds:
                pose = history.pose_at(i, t)
                ax.plot([pose[0]], [pose[1]], "o", color=color, markersize=3.0, zorder=3.6)
                if labels:
                    ax.annotate(f"{t:.0f} s", xy=pose[:2], xytext=(4, 4), textcoords="offset points",
                                fontsize=7, color=color, zorder=3.6, path_effects=_HALO)
            extent.append(np.vstack([body_to_world(shapes[i]["outline_b"], p)
                                     for p in history.pose[i, :: max(1, history.time.size // 60)]]))
        handles.append(Line2D([], [], color="#374151", linewidth=1.3, marker="o", markersize=3,
                              label="CG path, dot every 1 s"))

        # tire marks: world positions of sliding wheels
        skid_drawn = scuff_drawn = False
        for i in range(min(n_vehicles, history.pose.shape[0])):
            if history.sliding.shape[:2] != history.pose.shape[:2]:
                break
            wheels_b = np.asarray(shapes[i]["wheels_b"], dtype=float)[:4]
            pose = history.pose[i]
            c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
            for k in range(wheels_b.shape[0]):
                wx = pose[:, 0] + c * wheels_b[k, 0] - s * wheels_b[k, 1]
                wy = pose[:, 1] + s * wheels_b[k, 0] + c * wheels_b[k, 1]
                locked = history.locked[i, :, k] if history.locked.shape == history.sliding.shape \
                    else np.zeros_like(history.sliding[i, :, k])
                scuff = history.sliding[i, :, k] & ~locked
                for start, stop in _runs(scuff):
                    stop = min(stop + 1, wx.size)
                    ax.plot(wx[start:stop], wy[start:stop], color=SCUFF_COLOR, linewidth=1.0,
                            alpha=0.85, zorder=3, solid_capstyle="butt")
                    scuff_drawn = True
                for start, stop in _runs(locked):
                    stop = min(stop + 1, wx.size)
                    ax.plot(wx[start:stop], wy[start:stop], color=SKID_COLOR, linewidth=1.7,
                            alpha=0.9, zorder=3.1, solid_capstyle="butt")
                    skid_drawn = True
        if skid_drawn:
            handles.append(Line2D([], [], color=SKID_COLOR, linewidth=1.7,
                                  label="tire mark, locked wheel"))
        if scuff_drawn:
            handles.append(Line2D([], [], color=SCUFF_COLOR, linewidth=1.0,
                                  label="tire mark, sliding wheel"))

        # faint outlines every second (not where an impact or rest outline is drawn)
        impact_times = [float(r.get("time", math.nan)) for r in impacts]
        faint_drawn = False
        for i in range(min(n_vehicles, history.pose.shape[0])):
            stop = rest_times[i] if rest_times[i] is not None else t_end
            for t in np.arange(0.0, stop - 0.3 + 1e-9, 1.0):
                if any(abs(t - ti) < 0.3 for ti in impact_times if math.isfinite(ti)):
                    continue
                _draw_vehicle(ax, shapes[i], history.pose_at(i, t), vehicle_color(i),
                              style="faint", zorder=4)
                faint_drawn = True
        if faint_drawn:
            handles.append(Patch(facecolor="none", edgecolor="#6b7280", alpha=0.6, linewidth=0.7,
                                 label="outline every 1 s"))

    # outlines at impact; a secondary impulse of the same contact (vehicle within 1 m and
    # 15° of an outline already drawn) adds no outline
    drawn_at: dict[int, list[np.ndarray]] = {}
    impact_drawn = False
    for record, first in zip(impacts, primary, strict=True):
        if not first:
            continue
        t_imp = float(record.get("time", math.nan))
        for body in record.get("bodies") or []:
            i = int(body.get("vehicle", -1))
            pose = body.get("pose")
            if not (0 <= i < n_vehicles) or pose is None:
                continue
            pose = np.asarray(pose, dtype=float)
            if any(math.hypot(*(pose[:2] - p[:2])) < 1.0 and abs(pose[2] - p[2]) < math.radians(15)
                   for p in drawn_at.get(i, [])):
                continue
            drawn_at.setdefault(i, []).append(pose)
            steer = history.steer_at(i, t_imp) if history.recorded else 0.0
            outline_w = _draw_vehicle(ax, shapes[i], pose, vehicle_color(i), style="impact",
                                      steer=steer, zorder=6)
            extent.append(outline_w)
            impact_extent.append(outline_w)
            impact_drawn = True
    if impact_drawn:
        handles.append(Patch(facecolor="#9ca3af", alpha=0.35, edgecolor="#374151",
                             linestyle=(0, (4, 1.5)), linewidth=1.4, label="outline at impact"))

    # outlines at rest (final pose); each name sits on the side away from the other
    # vehicles' rest positions, so two vehicles that end side by side keep legible labels
    rest_xy = np.array([o["rest_pose"][:2] for o in outcomes
                        if o.get("rest_pose") is not None and _finite(*o["rest_pose"])]).reshape(-1, 2)
    for i, outcome in enumerate(outcomes):
        pose = outcome.get("rest_pose")
        if pose is None or not _finite(*pose):
            continue
        steer = float(history.steer[i, -1]) if history.recorded and history.steer.ndim == 2 else 0.0
        outline_w = _draw_vehicle(ax, shapes[i], pose, vehicle_color(i), style="rest",
                                  steer=steer, zorder=7)
        extent.append(outline_w)
        word = "at rest" if outcome.get("at_rest", True) else "final"
        if labels:
            away = np.asarray(pose[:2], dtype=float) - rest_xy.mean(axis=0)
            if len(rest_xy) < 2 or np.hypot(*away) < 1e-6:
                away = np.array([0.0, 1.0])
            away = away / np.hypot(*away)
            # the outline vertex furthest along `away`, then a few points beyond it
            anchor = outline_w[np.argmax(outline_w @ away)]
            ax.annotate(f"{names[i]} ({word})", xy=anchor, xytext=8 * away, gid=_INSIDE,
                        textcoords="offset points",
                        ha="center" if abs(away[0]) < 0.35 else ("left" if away[0] > 0 else "right"),
                        va="center" if abs(away[1]) < 0.35 else ("bottom" if away[1] > 0 else "top"),
                        fontsize=9, fontweight="bold", color=vehicle_color(i), zorder=9,
                        path_effects=_HALO)
    handles.append(Patch(facecolor="#6b7280", alpha=0.7, edgecolor="#374151", linewidth=2.0,
                         label="outline at rest"))

    # impulse vectors from the impulse point, length proportional to |P|; impulses under 2 %
    # of the largest get only their point, under 25 % no label (secondary impulses)
    magnitudes = [math.hypot(*r.get("impulse", (0.0, 0.0))) for r in impacts]
    largest = max([m for m in magnitudes if math.isfinite(m)] or [0.0])
    typical_length = max((float(np.ptp(s["outline_b"][:, 0])) for s in shapes), default=4.5)
    impulse_drawn = False
    for record, magnitude, first in zip(impacts, magnitudes, primary, strict=True):
        point = record.get("point")
        if point is None or not _finite(*point):
            continue
        point = np.asarray(point, dtype=float)
        extent.append(point[None, :])
        impact_extent.append(point[None, :])
        ax.plot([point[0]], [point[1]], marker="o", markersize=7 if first else 3.5,
                markerfacecolor="white", markeredgecolor=IMPULSE_COLOR,
                markeredgewidth=1.6 if first else 1.0, zorder=10)
        if not (largest > 0 and (magnitude > 0.25 * largest or (first and magnitude > 0))):
            continue
        direction = np.asarray(record["impulse"], dtype=float) / magnitude
        length = 0.55 * typical_length * magnitude / largest
        tip = point + direction * length
        ax.annotate("", xy=tip, xytext=point,
                    arrowprops=dict(arrowstyle="-|>", color=IMPULSE_COLOR, lw=2.2,
                                    mutation_scale=16, shrinkA=0, shrinkB=0), zorder=10)
        extent.append(tip[None, :])
        impulse_drawn = True
        if not first and magnitude < 0.25 * largest:
            continue
        i = int(record.get("vehicle", 0))
        number = impacts.index(record) + 1
        if labels:
            ax.annotate(f"P{number} → {names[i] if i < n_vehicles else i}: {magnitude / 1000:.1f} kN·s",
                        xy=tip, gid=_INSIDE, xytext=(10 * direction[0], 10 * direction[1]),
                        textcoords="offset points", fontsize=8,
                        ha="left" if direction[0] >= 0 else "right",
                        va="bottom" if direction[1] >= 0 else "top",
                        color=IMPULSE_COLOR, fontweight="bold", zorder=10, path_effects=_HALO)
    if impulse_drawn:
        handles.append(Line2D([], [], color=IMPULSE_COLOR, linewidth=2.0, marker=">",
                              markersize=6, label="impulse on body 1"))
    if impacts:
        handles.append(Line2D([], [], linestyle="none", marker="o", markersize=7,
                              markerfacecolor="white", markeredgecolor=IMPULSE_COLOR,
                              markeredgewidth=1.6, label="impulse point"))

    # evidence
    drew = {"pose": False, "poi": False, "mark": False}
    for item in evidence:
        kind = item.get("kind")
        if kind in ("rest", "position", "poi") and _finite(item.get("x"), item.get("y")):
            x, y = float(item["x"]), float(item["y"])
            vehicle = item.get("vehicle")
            color = vehicle_color(int(vehicle)) if vehicle is not None and kind != "poi" else EVIDENCE_COLOR
            tol = float(item["tolerance_xy"]) if _finite(item.get("tolerance_xy")) else 0.0
            if tol > 0:
                ax.add_patch(Circle((x, y), tol, facecolor="none", edgecolor=color,
                                    linestyle=(0, (3, 2)), linewidth=1.1, zorder=11))
            extent.append(np.array([[x - tol, y - tol], [x + tol, y + tol]]))
            if kind == "poi":
                ax.plot([x], [y], marker="*", markersize=13, markerfacecolor="#facc15",
                        markeredgecolor=EVIDENCE_COLOR, markeredgewidth=0.9, zorder=11.5,
                        linestyle="none")
                drew["poi"] = True
                continue
            ax.plot([x], [y], marker="X", markersize=8, markerfacecolor=color,
                    markeredgecolor="white", markeredgewidth=0.9, zorder=11.5, linestyle="none")
            drew["pose"] = True
            if _finite(item.get("heading")):
                heading = float(item["heading"])
                reach = max(1.6, 1.4 * tol)
                htol = float(item["tolerance_heading"]) if _finite(item.get("tolerance_heading")) else 0.0
                if htol > 0:
                    ax.add_patch(Wedge((x, y), reach, math.degrees(heading - htol),
                                       math.degrees(heading + htol), facecolor=color, alpha=0.18,
                                       edgecolor="none", zorder=11))
                ax.plot([x, x + reach * math.cos(heading)], [y, y + reach * math.sin(heading)],
                        color=color, linewidth=1.8, zorder=11.5, solid_capstyle="round")
            word = "rest" if kind == "rest" else "position"
            who = names[int(vehicle)] if vehicle is not None and int(vehicle) < n_vehicles else ""
            text = str(item.get("label") or f"{who} {word} (evidence)".strip())
            verdict = {True: " ✓", False: " ✗"}.get(item.get("within_tolerance"), "")
            if labels:
                ax.annotate(text + verdict, xy=(x, y), xytext=(6, -10), gid=_INSIDE,
                            textcoords="offset points", fontsize=7, color=color, zorder=11.5,
                            path_effects=_HALO)
        elif kind == "tire_mark":
            points = np.asarray(item.get("points") or [], dtype=float).reshape(-1, 2)
            if points.shape[0] < 2:
                continue
            ax.plot(points[:, 0], points[:, 1], color=MEASURED_MARK_COLOR, linewidth=2.2,
                    linestyle=(0, (5, 2)), alpha=0.9, zorder=3.2)
            extent.append(points)
            drew["mark"] = True
    if drew["pose"]:
        handles.append(Line2D([], [], linestyle="none", marker="X", markersize=8,
                              markerfacecolor="#374151", markeredgecolor="white",
                              label="evidence rest / position"))
        handles.append(Patch(facecolor="none", edgecolor="#374151", linestyle=(0, (3, 2)),
                             label="evidence tolerance"))
    if drew["poi"]:
        handles.append(Line2D([], [], linestyle="none", marker="*", markersize=12,
                              markerfacecolor="#facc15", markeredgecolor=EVIDENCE_COLOR,
                              label="evidence point of impact"))
    if drew["mark"]:
        handles.append(Line2D([], [], color=MEASURED_MARK_COLOR, linewidth=2.2,
                              linestyle=(0, (5, 2)), label="measured tire mark"))


    return {"handles": handles, "extent": extent, "impact_extent": impact_extent,
            "zone_boxes": zone_boxes, "obstacle_boxes": obstacle_boxes}


def _impact_inset(
    ax: Any,
    scene: _SceneInputs,
    impact_extent: list[np.ndarray],
    pts: np.ndarray,
    centre: np.ndarray,
    span: np.ndarray,
) -> Any:
    """Add a zoomed view of the impact area in the emptiest corner, if it is small.

    The inset goes where the fewest drawn points are (never the scale bar's corner) and
    repeats every layer without text.
    """
    if not impact_extent:
        return None
    region = np.vstack([e.reshape(-1, 2) for e in impact_extent])
    region = region[np.all(np.isfinite(region), axis=1)]
    if region.size == 0:
        return None
    r_lo, r_hi = region.min(axis=0) - 1.5, region.max(axis=0) + 1.5
    r_span = float(np.max(r_hi - r_lo))
    if float(np.max(span)) < 3.5 * r_span:
        return None
    size = 0.36
    lo = centre - span / 2
    # candidate corners in axes fraction (the scale bar sits at lower left)
    corners = {"upper left": (0.02, 0.98 - size), "upper right": (0.98 - size, 0.98 - size),
               "lower right": (0.98 - size, 0.02)}
    frac = (pts - lo) / span

    def crowding(origin: tuple[float, float]) -> int:
        x0, y0 = origin
        inside = (frac[:, 0] > x0 - 0.02) & (frac[:, 0] < x0 + size + 0.02) \
            & (frac[:, 1] > y0 - 0.02) & (frac[:, 1] < y0 + size + 0.02)
        return int(np.count_nonzero(inside))

    x0, y0 = min(corners.values(), key=crowding)
    # the inset is a square in screen space when the map is; keep data square too
    aspect = span[1] / span[0]
    width, height = (size, size / aspect) if aspect > 1 else (size * aspect, size)
    inset = ax.inset_axes([x0 + (size - width) * (x0 > 0.5), y0 + (size - height) * (y0 > 0.5),
                           width, height])
    inset.set_facecolor("#fbfbf8")
    _draw_layers(inset, scene, labels=False)
    r_centre = (r_lo + r_hi) / 2
    half = r_span / 2
    inset.set_xlim(r_centre[0] - half, r_centre[0] + half)
    inset.set_ylim(r_centre[1] - half, r_centre[1] + half)
    inset.set_aspect("equal", adjustable="datalim")
    inset.tick_params(labelsize=7, length=2)
    inset.grid(True, color="#e5e5e0", linewidth=0.5)
    inset.set_axisbelow(True)
    for spine in inset.spines.values():
        spine.set_edgecolor("#6b7280")
    inset.set_title(f"impact area ({r_span:.0f} m)", fontsize=8, color="#374151", pad=3)
    ax.indicate_inset_zoom(inset, edgecolor="#6b7280", alpha=0.8)
    return inset


def render_scene(
    spec: Mapping[str, Any],
    result: Any,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    title: str | None = None,
    case: Any = None,
) -> Figure:
    """Draw the collision diagram and return the (Agg) figure."""
    scene = _SceneInputs(spec if spec is not None else (_attr(result, "spec") or {}), result, evidence)
    spec, n_vehicles, names = scene.spec, scene.n_vehicles, scene.names
    history, impacts = scene.history, scene.impacts

    fig = Figure(figsize=(12.0, 8.0), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(1, 2, width_ratios=[3.0, 1.0])
    ax = fig.add_subplot(grid[0, 0])
    panel = fig.add_subplot(grid[0, 1])
    panel.set_axis_off()
    ax.set_aspect("equal", adjustable="box")
    ax.set_facecolor("#fbfbf8")
    ax.grid(True, color="#e5e5e0", linewidth=0.6, zorder=0)
    ax.set_axisbelow(True)
    ax.set_xlabel("X (m)  → east")
    ax.set_ylabel("Y (m)  → north")
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)

    layers = _draw_layers(ax, scene)
    handles, extent = layers["handles"], layers["extent"]
    zone_boxes, obstacle_boxes = layers["zone_boxes"], layers["obstacle_boxes"]
    road = spec.get("road") or {}
    for i in range(n_vehicles):
        handles.insert(i, Patch(facecolor=vehicle_color(i), alpha=0.75, edgecolor=vehicle_color(i),
                                label=names[i]))

    # view: everything relevant plus a margin; at least 10 m across
    if extent:
        pts = np.vstack([e.reshape(-1, 2) for e in extent])
        pts = pts[np.all(np.isfinite(pts), axis=1)]
    else:
        pts = np.zeros((0, 2))
    if pts.size == 0:
        pts = np.array([[-5.0, -5.0], [5.0, 5.0]])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre, span = (lo + hi) / 2, np.maximum(hi - lo, 10.0)
    span = span * 1.12 + 2.0
    # keep the map between 5:2 and 2:5 so long, straight runs still read well
    span = np.maximum(span, 0.4 * span[::-1])
    ax.set_xlim(centre[0] - span[0] / 2, centre[0] + span[0] / 2)
    ax.set_ylim(centre[1] - span[1] / 2, centre[1] + span[1] / 2)

    # zoomed inset of the impact when the paths make the impact configuration small
    inset = _impact_inset(ax, scene, layers["impact_extent"], pts, centre, span)
    if inset is not None:
        handles.append(Patch(facecolor="none", edgecolor="#6b7280", linewidth=1.0,
                             label="zoomed impact area"))

    # legend entries for zones and obstacles only when one is in view
    view_lo, view_hi = centre - span / 2, centre + span / 2

    def in_view(box: np.ndarray) -> bool:
        return bool(np.all(box[0] < view_hi) and np.all(box[1] > view_lo))

    surface_handles = []
    if any(in_view(b) for b in zone_boxes):
        surface_handles.append(Patch(facecolor="#86b96b", alpha=0.35, edgecolor="#86b96b",
                                     label="friction zone"))
    if any(in_view(b) for b in obstacle_boxes):
        surface_handles.append(Patch(facecolor=OBSTACLE_COLOR, alpha=0.55, edgecolor="#374151",
                                     hatch="////", label="obstacle"))
    handles[n_vehicles:n_vehicles] = surface_handles

    # figure size that suits the aspect of the view (plus room for the legend)
    # (map at most 9 in wide and 10 in tall, the legend panel 3.2 in beside it)
    aspect = span[1] / span[0]
    map_height = float(np.clip(9.0 * aspect, 5.5, 10.0))
    map_width = min(9.0, map_height / aspect)
    grid.set_width_ratios([map_width, 3.2])
    fig.set_size_inches(map_width + 3.2 + 0.6, map_height + 1.0)

    # scale bar and north arrow
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    bar = _nice_length(float(span[0]))
    ax.add_artist(AnchoredSizeBar(ax.transData, bar, f"{bar:g} m", loc="lower left",
                                  pad=0.6, borderpad=0.8, sep=4, frameon=True,
                                  size_vertical=bar / 40, color="#111827",
                                  fontproperties={"size": 9}))
    ax.set_anchor("NW")
    # north arrow at the top right of the side panel, clear of the map
    panel.annotate("", xy=(0.95, 0.97), xycoords="axes fraction", xytext=(0, -34),
                   textcoords="offset points",
                   arrowprops=dict(arrowstyle="-|>", color="#111827", lw=1.6, mutation_scale=14))
    panel.annotate("N", xy=(0.95, 0.975), xycoords="axes fraction", ha="center", va="bottom",
                   fontsize=10, fontweight="bold", color="#111827")

    panel.legend(handles=handles, loc="upper left", fontsize=8, frameon=False,
                borderaxespad=0.0, handlelength=2.2)

    # impact summary under the legend: the impacts that start a contact (at most four)
    lines = []
    shown = [k for k, first in enumerate(scene.primary) if first][:4]
    for k in shown:
        record = impacts[k]
        kind = record.get("kind", "")
        energy = record.get("energy_dissipated")
        energy_text = f" · {float(energy) / 1000:.1f} kJ" if _finite(energy) else ""
        lines.append(f"impact {k + 1} · {float(record.get('time', math.nan)):.3f} s · {kind}{energy_text}")
        for body in record.get("bodies") or []:
            i = int(body.get("vehicle", 0))
            name = (names[i] if i < n_vehicles else str(i))[:14]
            dv = float(body.get("delta_v_magnitude", math.nan)) * 3.6
            ees = float(body.get("ees", math.nan)) * 3.6
            lines.append(f" {name}: Δv {dv:.1f}, EES {ees:.1f} km/h")
            pdof = body.get("pdof_deg")
            if _finite(pdof):
                lines.append(f"   PDOF {float(pdof):.0f}° ({body.get('pdof_clock')} o'clock)")
    secondary = len(impacts) - sum(scene.primary)
    if secondary:
        lines.append(f"+ {secondary} secondary impulse{'s' if secondary > 1 else ''} during contact")
    if len(shown) < sum(scene.primary):
        lines.append(f"+ {sum(scene.primary) - len(shown)} more impacts (result.json)")
    if lines:
        panel.annotate("\n".join(lines), xy=(0.0, 0.0), xycoords="axes fraction", ha="left",
                    va="bottom", fontsize=7.5, family="DejaVu Sans Mono", color="#1f2937",
                    bbox=dict(boxstyle="round,pad=0.5", facecolor="#f3f4f6", edgecolor="#d1d5db"))

    heading = title or case_name(case)
    status = str(_attr(result, "status", "") or "").replace("_", " ")
    end_time = _attr(result, "end_time")
    subtitle = [f"status: {status}"] if status else []
    if _finite(end_time):
        subtitle.append(f"t end = {float(end_time):.2f} s")
    if _finite(road.get("mu")):
        subtitle.append(f"road μ = {float(road['mu']):.2f}")
    if not history.recorded:
        subtitle.append("no recorded history")
    fig.suptitle(heading, fontsize=14, fontweight="bold", x=0.02, ha="left")
    ax.set_title("   ·   ".join(subtitle), fontsize=9, color="#4b5563", loc="left")
    # the side panel needs room for the legend above the impact summary
    _trim_height(fig, ax, min_height=1.2 + 0.19 * len(handles) + 0.16 * (len(lines) + 1))
    _keep_labels_inside(fig, ax)
    return fig


def _keep_labels_inside(fig: Figure, ax: Any) -> None:
    """Shift labels that stick out of the map back inside it (by their text offset)."""
    # layout and text extents only: nothing is rasterised until the PNG is written
    fig.draw_without_rendering()
    box = ax.get_window_extent()
    to_points = 72.0 / fig.dpi
    for text in ax.texts:
        if text.get_gid() != _INSIDE or not hasattr(text, "xyann"):
            continue
        extent = text.get_window_extent()
        dx = max(0.0, box.x0 - extent.x0) - max(0.0, extent.x1 - box.x1)
        dy = max(0.0, box.y0 - extent.y0) - max(0.0, extent.y1 - box.y1)
        if dx or dy:
            ox, oy = text.xyann
            text.xyann = (ox + (dx + math.copysign(3, dx) * bool(dx)) * to_points,
                          oy + (dy + math.copysign(3, dy) * bool(dy)) * to_points)


def _trim_height(fig: Figure, ax: Any, min_height: float = 4.0) -> None:
    """Remove the empty band the equal aspect leaves above and below the map."""
    fig.draw_without_rendering()
    original = ax.get_position(original=True)
    active = ax.get_position(original=False)
    width, height = fig.get_size_inches()
    slack = (original.height - active.height) * height
    if slack > 0.05 * height:
        fig.set_size_inches(width, max(height - slack, min_height, 4.0))


def scene_png_bytes(
    spec: Mapping[str, Any],
    result: Any,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    title: str | None = None,
    case: Any = None,
    dpi: int = 150,
) -> bytes:
    """The collision diagram as PNG bytes."""
    fig = render_scene(spec, result, evidence=evidence, title=title, case=case)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, facecolor="white",
                metadata={"Software": "crashrecon", "Title": title or case_name(case)})
    return buffer.getvalue()


def write_scene_png(
    path: str | Path,
    spec: Mapping[str, Any],
    result: Any,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    title: str | None = None,
    case: Any = None,
    dpi: int = 150,
) -> Path:
    """Render the collision diagram and write it to `path` as PNG, atomically."""
    data = scene_png_bytes(spec, result, evidence=evidence, title=title, case=case, dpi=dpi)
    with atomic_open(path, "wb") as handle:
        handle.write(data)
    return Path(path)
