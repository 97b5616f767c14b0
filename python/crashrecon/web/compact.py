"""The simulation as the page draws it: small, flat, JSON (layout in ``docs/web.md``).

Per vehicle the recorded history becomes flat lists — CG pose (mm, 1e-4 rad), speed and
yaw rate, steer angle, per-wheel horizontal force magnitude and a wheel-state integer per
sample (bit k: wheel k sliding, bit 4 + k: wheel k locked; wheels FL, FR, RL, RR) — so
that a two-vehicle case travels in a few tens of kilobytes and the page can compute wheel
marks and outlines at any time itself. At most ``MAX_SAMPLES`` samples are sent (evenly
strided, the last one always kept).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..output.animation3d import needs_view3d, terrain_data, view3d_data
from ..output.resultdoc import describe_event, to_jsonable

__all__ = ["MAX_SAMPLES", "compact_result"]

MAX_SAMPLES = 4000


def _round_list(values: np.ndarray, digits: int) -> list[float]:
    arr = np.nan_to_num(np.asarray(values, dtype=float), nan=0.0, posinf=0.0, neginf=0.0)
    return np.round(arr, digits).tolist()


def _stride(count: int) -> np.ndarray:
    if count <= MAX_SAMPLES:
        return np.arange(count)
    idx = np.linspace(0, count - 1, MAX_SAMPLES).round().astype(int)
    return np.unique(idx)


def _short(value: Any) -> Any:
    """JSON data with every float cut to 7 significant digits (the page draws and tabulates;
    the full precision is in result.json)."""
    if isinstance(value, float):
        return float(f"{value:.7g}") if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _short(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_short(v) for v in value]
    return value


def _kinetic(mass: float, inertia: float, velocity: Any) -> float | None:
    # T = ½ m (vx² + vy²) + ½ I r²
    try:
        vx, vy, r = (float(v) for v in velocity)
    except (TypeError, ValueError):
        return None
    return 0.5 * mass * (vx * vx + vy * vy) + 0.5 * inertia * r * r


def _obstacle_names(spec: dict[str, Any]) -> list[str]:
    return [o.get("name") or f"obstacle {j + 1}" for j, o in enumerate(spec.get("obstacles") or [])]


def compact_result(case: Any, spec: dict[str, Any], result: Any, evidence: dict[str, Any]) -> dict[str, Any]:
    """The page's view of one simulation (``docs/web.md``, "simulation result")."""
    geometry = (result.geometry or {}).get("vehicles") or []
    history = result.history or {}
    names = [v.get("name") or f"V{i + 1}" for i, v in enumerate(spec.get("vehicles") or [])]
    obstacle_names = _obstacle_names(spec)
    time = np.asarray(history.get("time", np.zeros(0)), dtype=float)
    keep = _stride(len(time))
    pose = np.asarray(history.get("pose", np.zeros((len(names), 0, 3))), dtype=float)
    velocity = np.asarray(history.get("velocity", np.zeros((len(names), 0, 3))), dtype=float)
    steer = np.asarray(history.get("steer", np.zeros((len(names), 0))), dtype=float)
    sliding = np.asarray(history.get("sliding", np.zeros((len(names), 0, 4), bool)), dtype=bool)
    locked = np.asarray(history.get("locked", np.zeros((len(names), 0, 4), bool)), dtype=bool)
    f_long = np.asarray(history.get("wheel_force_long", np.zeros((len(names), 0, 4))), dtype=float)
    f_lat = np.asarray(history.get("wheel_force_lat", np.zeros((len(names), 0, 4))), dtype=float)
    has_history = len(time) > 0 and pose.ndim == 3 and pose.shape[1] == len(time)
    # 3D vehicles (dynamics: 3d): roll, pitch and CG height, NaN rows for planar vehicles
    body3d = {key: np.asarray(history[key], dtype=float) for key in ("roll", "pitch", "heave") if key in history}

    vehicles = []
    for i, name in enumerate(names):
        geo = geometry[i] if i < len(geometry) else {}
        outcome = result.vehicles[i] if i < len(result.vehicles) else {}
        entry: dict[str, Any] = {
            "name": name,
            "outline_b": geo.get("outline_b") or [],
            "wheels_b": geo.get("wheels_b") or [],
            "mass": geo.get("mass", spec["vehicles"][i].get("mass")),
            "yaw_inertia": geo.get("yaw_inertia"),
            "rest_pose": outcome.get("rest_pose"),
            "at_rest": bool(outcome.get("at_rest", False)),
            "rest_time": outcome.get("rest_time"),
            "path_length": outcome.get("path_length"),
        }
        if has_history:
            p = pose[i][keep]
            v = velocity[i][keep]
            bits = np.zeros(len(keep), dtype=np.int64)
            for k in range(4):
                bits |= sliding[i][keep][:, k].astype(np.int64) << k
                bits |= locked[i][keep][:, k].astype(np.int64) << (4 + k)
            force = np.hypot(f_long[i][keep], f_lat[i][keep]) if f_long.ndim == 3 else np.zeros((len(keep), 4))
            entry.update({
                "x": _round_list(p[:, 0], 3),
                "y": _round_list(p[:, 1], 3),
                "psi": _round_list(p[:, 2], 4),
                "speed": _round_list(np.hypot(v[:, 0], v[:, 1]), 3),
                "yaw_rate": _round_list(v[:, 2], 4),
                "steer": _round_list(steer[i][keep], 4) if steer.ndim == 2 else [],
                "wheel_state": bits.tolist(),
                "wheel_force": [np.rint(np.nan_to_num(force[:, k])).astype(np.int64).tolist() for k in range(4)],
            })
            if len(body3d) == 3 and np.isfinite(body3d["heave"][i]).all():
                entry.update({"roll": _round_list(body3d["roll"][i][keep], 4),
                              "pitch": _round_list(body3d["pitch"][i][keep], 4),
                              "heave": _round_list(body3d["heave"][i][keep], 3)})
        vehicles.append(entry)

    impacts = []
    for k, rec in enumerate(result.impacts or []):
        bodies = []
        for body in rec.get("bodies") or []:
            j = int(body.get("vehicle", 0))
            geo = geometry[j] if j < len(geometry) else {}
            mass = float(geo.get("mass") or 0.0)
            inertia = float(geo.get("yaw_inertia") or 0.0)
            bodies.append({
                "vehicle": j,
                "name": names[j] if j < len(names) else f"V{j + 1}",
                "pose": body.get("pose"),
                "delta_v_magnitude": body.get("delta_v_magnitude"),
                "pdof_deg": body.get("pdof_deg"),
                "pdof_clock": body.get("pdof_clock"),
                "deformation_energy": body.get("deformation_energy"),
                "ees": body.get("ees"),
                "kinetic_before": _kinetic(mass, inertia, body.get("velocity_before")),
                "kinetic_after": _kinetic(mass, inertia, body.get("velocity_after")),
            })
        normal = rec.get("normal") or [1.0, 0.0]
        impacts.append({
            "index": k,
            "time": rec.get("time"),
            "vehicle": rec.get("vehicle"),
            "partner": rec.get("partner"),
            "automatic": bool(rec.get("automatic")),
            "kind": rec.get("kind"),
            "point": rec.get("point"),
            "normal": normal,
            # the contact plane is the tangent: the normal turned by -90°
            "plane_angle": math.atan2(float(normal[1]), float(normal[0])) - math.pi / 2,
            "impulse": rec.get("impulse"),
            "energy_dissipated": rec.get("energy_dissipated"),
            "impulse_ratio_fraction": rec.get("impulse_ratio_fraction"),
            "sideswipe": rec.get("sideswipe"),
            "flags": list(rec.get("flags") or []),
            "bodies": bodies,
        })

    contacts = []
    for rec in getattr(result, "contacts", None) or []:
        start, end = rec.get("start"), rec.get("end")
        contacts.append({**rec, "duration": (end - start) if start is not None and end is not None else None})

    events = []
    for event in result.events or []:
        item = dict(event)
        try:
            item["description"] = describe_event(event, names, obstacle_names)
        except Exception:  # a description is a courtesy; the event itself is what counts
            item["description"] = str(event.get("kind", "event"))
        events.append(item)

    # the long lists are plain finite floats already; only the small parts need converting
    tracks = {"x", "y", "psi", "speed", "yaw_rate", "steer", "wheel_state", "wheel_force", "roll", "pitch", "heave"}
    vehicles = [{**_short(to_jsonable({k: v for k, v in entry.items() if k not in tracks})),
                 **{k: v for k, v in entry.items() if k in tracks}} for entry in vehicles]
    return {
        "status": result.status,
        "end_time": to_jsonable(result.end_time),
        "steps": result.steps,
        "time": _round_list(time[keep], 4) if has_history else [],
        "vehicles": vehicles,
        **_short(to_jsonable({
            "obstacles": [{"name": n, "polygon": o.get("polygon")} for n, o in zip(obstacle_names, spec.get("obstacles") or [])],
            "friction_zones": (spec.get("road") or {}).get("friction_zones") or [],
            "impacts": impacts,
            "contacts": contacts,
            "events": events,
            "evidence": evidence,
        })),
        # the ground under 3D vehicles, drawn shaded under the scene
        **({"terrain": terrain_data(spec)} if (spec.get("terrain") or {}).get("grid") else {}),
        # the 3D playback view's data (the same as animation.html's) for a 3D vehicle or a terrain
        **({"view3d": view3d_data(spec, result, keep, True)} if has_history and needs_view3d(spec) else {}),
    }
