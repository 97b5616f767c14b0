"""The 3D playback view of `animation.html`, for cases with a 3D vehicle (`dynamics: 3d`) or
a terrain: the data it plays (`view3d_data`) and the page fragment (`view3d_html`: the
vendored three.js, `python/crashrecon/data/vendor/three.min.js`, and `view3d.js`, inlined so
the page still loads nothing from anywhere).

Data, compact like the 2D frames: per vehicle its body box about the CG (m) and per frame the
CG height z (mm), roll and pitch (1e-4 rad); a planar vehicle stands at its CG height with
no roll or pitch. The terrain is the spec's height grid (at most 256 nodes per side, heights
in cm) or the road plane's unit normal."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["SCRIPT_PATHS", "needs_view3d", "terrain_data", "view3d_data", "view3d_html"]

_VENDOR = Path(__file__).resolve().parents[1] / "data" / "vendor" / "three.min.js"
_SCRIPT = Path(__file__).with_name("view3d.js")
#: The view's scripts by the name a page loads them with (the web workspace serves them).
SCRIPT_PATHS = {"three.min.js": _VENDOR, "view3d.js": _SCRIPT}

#: Most terrain nodes per side sent to the page (a finer grid is subsampled).
MAX_TERRAIN_NODES = 256
#: Roof height of a planar vehicle's box (the 3D model's default body height), m.
PLANAR_BODY_HEIGHT = 1.45


def needs_view3d(spec: Mapping[str, Any]) -> bool:
    """Whether the page gets the 3D view: a 3D vehicle or a terrain in the spec."""
    return bool(spec.get("terrain")) or any(v.get("model") == "3d" for v in spec.get("vehicles") or [])


def _ints(values: np.ndarray, scale: float) -> list[int]:
    scaled = np.nan_to_num(np.asarray(values, dtype=float) * scale, nan=0.0, posinf=0.0, neginf=0.0)
    return [int(v) for v in np.rint(scaled)]


def terrain_data(spec: Mapping[str, Any]) -> dict[str, Any]:
    """The spec's terrain for a page: its grid (at most MAX_TERRAIN_NODES per side, heights in
    cm) or the road plane's unit normal."""
    grid = (spec.get("terrain") or {}).get("grid")
    if grid:
        z = np.asarray(grid["heights"], dtype=float)
        sy = max(1, math.ceil(z.shape[0] / MAX_TERRAIN_NODES))
        sx = max(1, math.ceil(z.shape[1] / MAX_TERRAIN_NODES))
        sub = z[::sy, ::sx]
        return {"kind": "grid", "origin": [float(grid["origin"][0]), float(grid["origin"][1])],
                "spacing": [float(grid["spacing"][0]) * sx, float(grid["spacing"][1]) * sy],
                "nx": int(sub.shape[1]), "ny": int(sub.shape[0]), "h": _ints(sub.ravel(), 100.0)}
    grade = (spec.get("road") or {}).get("grade")
    if grade:
        angle, direction = float(grade["angle"]), float(grade["downhill_direction"])
        normal = [math.sin(angle) * math.cos(direction), math.sin(angle) * math.sin(direction), math.cos(angle)]
    else:
        normal = [0.0, 0.0, 1.0]
    return {"kind": "plane", "normal": normal}


def view3d_data(spec: Mapping[str, Any], result: Any, keep: np.ndarray, recorded: bool) -> dict[str, Any]:
    """The 3D view's data for the frames `keep` of the recorded history."""
    history = (result.get("history") if isinstance(result, Mapping) else getattr(result, "history", None)) or {}
    geometry = (result.get("geometry") if isinstance(result, Mapping) else getattr(result, "geometry", None)) or {}
    geo_vehicles = list(geometry.get("vehicles") or []) if isinstance(geometry, Mapping) else []
    spec_vehicles = list(spec.get("vehicles") or [])
    heave = np.asarray(history["heave"], dtype=float) if recorded and "heave" in history else None
    roll = np.asarray(history["roll"], dtype=float) if recorded and "roll" in history else None
    pitch = np.asarray(history["pitch"], dtype=float) if recorded and "pitch" in history else None
    vehicles = []
    n_frames = len(keep)
    for i, sv in enumerate(spec_vehicles):
        geo = geo_vehicles[i] if i < len(geo_vehicles) else {}
        h = float(sv.get("cg_height", 0.55))
        box = (geo.get("body3d") or {}).get("body_box_b")
        if box is None:
            outline = np.asarray(geo.get("outline_b") or [[-2.2, -0.9], [2.2, -0.9], [2.2, 0.9], [-2.2, 0.9]], dtype=float)
            box = [float(outline[:, 0].min()), float(outline[:, 1].min()), min(0.15, 0.5 * h) - h,
                   float(outline[:, 0].max()), float(outline[:, 1].max()), max(PLANAR_BODY_HEIGHT, h + 0.1) - h]
        is3d = heave is not None and i < heave.shape[0] and np.isfinite(heave[i]).any()
        vehicles.append({
            "box": [round(float(v), 3) for v in box],
            "z": _ints(heave[i, keep], 1000.0) if is3d else [int(round(h * 1000))] * n_frames,
            "roll": _ints(roll[i, keep], 1e4) if is3d and roll is not None else [0] * n_frames,
            "pitch": _ints(pitch[i, keep], 1e4) if is3d and pitch is not None else [0] * n_frames,
            "is3d": bool(is3d),
        })
    return {"terrain": terrain_data(spec), "vehicles": vehicles}


def view3d_html() -> str:
    """The page fragment: three.js and the viewer, each in its own inline script."""
    three = _VENDOR.read_text(encoding="utf-8").replace("</script", "<\\/script")
    viewer = _SCRIPT.read_text(encoding="utf-8")
    return f"<script>{three}</script>\n<script>{viewer}</script>\n"
