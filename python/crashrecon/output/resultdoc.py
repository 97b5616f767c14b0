"""`result.json`: the documented, versioned summary of one simulation.

The layout is specified in `docs/result-json.md` (schema `crashrecon-result/1`). Field names
follow the core's result types (`crates/crashrecon-core/src/results.rs`); values are SI and
radians unless a name ends in `_deg` or `_kmh`. A few fields for human readers are added
(vehicle names, headings in degrees, speeds in km/h, magnitudes).

This module also holds the small helpers the other writers share: JSON-safe conversion,
case names and vehicle/partner labels.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import provenance
from .atomic import write_text_atomic

__all__ = [
    "SCHEMA",
    "build_result_document",
    "case_as_dict",
    "case_name",
    "describe_event",
    "partner_label",
    "spec_sha256",
    "to_jsonable",
    "vehicle_names",
    "write_result_json",
]

#: Identifier of the result.json layout; bump the number on any incompatible change.
SCHEMA = "crashrecon-result/1"

MPS_TO_KMH = 3.6


# --------------------------------------------------------------------------------------
# shared helpers
# --------------------------------------------------------------------------------------


def to_jsonable(value: Any) -> Any:
    """Convert numpy scalars/arrays, tuples, paths and non-finite floats to plain JSON.

    NaN and ±inf become `None` (JSON has no representation for them).
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, np.integer)) and not isinstance(value, np.bool_):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    # pydantic models, dataclasses and enums
    if hasattr(value, "model_dump"):
        return to_jsonable(value.model_dump(mode="json"))
    if hasattr(value, "__dataclass_fields__"):
        import dataclasses

        return to_jsonable(dataclasses.asdict(value))
    if hasattr(value, "value") and hasattr(type(value), "__members__"):
        return to_jsonable(value.value)
    return str(value)


def case_as_dict(case: Any) -> dict[str, Any]:
    """The case as a plain dict, whatever object the case loader returned."""
    if case is None:
        return {}
    if isinstance(case, Mapping):
        return to_jsonable(case)
    if hasattr(case, "model_dump"):
        try:
            return to_jsonable(case.model_dump(mode="json", by_alias=True))
        except TypeError:
            return to_jsonable(case.model_dump())
    if hasattr(case, "__dataclass_fields__"):
        return to_jsonable(case)
    if hasattr(case, "__dict__"):
        return to_jsonable({k: v for k, v in vars(case).items() if not k.startswith("_")})
    return {"case": str(case)}


def _lookup(obj: Any, key: str) -> Any:
    if isinstance(obj, Mapping):
        return obj.get(key)
    return getattr(obj, key, None)


def case_name(case: Any, default: str = "crashrecon case") -> str:
    """The display name of a case (`name` or `title`, also under `meta`/`case`)."""
    if case is None:
        return default
    for key in ("name", "title"):
        value = _lookup(case, key)
        if isinstance(value, str) and value.strip():
            return value.strip()
    for parent in ("meta", "metadata", "case", "info"):
        sub = _lookup(case, parent)
        if sub is not None and sub is not case:
            for key in ("name", "title"):
                value = _lookup(sub, key)
                if isinstance(value, str) and value.strip():
                    return value.strip()
    return default


def vehicle_names(spec: Mapping[str, Any] | None, count: int) -> list[str]:
    """Vehicle display names from the spec; `V1`, `V2`, … where a name is empty."""
    vehicles = list((spec or {}).get("vehicles") or [])
    names = []
    for i in range(count):
        name = vehicles[i].get("name") if i < len(vehicles) else None
        names.append(name if isinstance(name, str) and name.strip() else f"V{i + 1}")
    return names


def _obstacle_names(spec: Mapping[str, Any] | None) -> list[str]:
    obstacles = list((spec or {}).get("obstacles") or [])
    return [
        o.get("name") if isinstance(o.get("name"), str) and o.get("name") else f"obstacle {j + 1}"
        for j, o in enumerate(obstacles)
    ]


def partner_label(partner: Any, names: Sequence[str], obstacle_names: Sequence[str] = ()) -> str:
    """`{"vehicle": 1}` → the vehicle's name; `{"obstacle": 0}` → the obstacle's name."""
    if isinstance(partner, Mapping):
        if "vehicle" in partner:
            i = int(partner["vehicle"])
            return names[i] if 0 <= i < len(names) else f"V{i + 1}"
        if "obstacle" in partner:
            j = int(partner["obstacle"])
            return obstacle_names[j] if 0 <= j < len(obstacle_names) else f"obstacle {j + 1}"
    return str(partner)


def spec_sha256(spec: Mapping[str, Any] | None) -> str:
    """SHA-256 of the core spec as canonical JSON (sorted keys, compact separators)."""
    text = json.dumps(to_jsonable(spec or {}), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def wrap_deg(angle_deg: float) -> float:
    """Wrap an angle to (-180, 180] degrees."""
    wrapped = math.fmod(angle_deg + 180.0, 360.0)
    if wrapped <= 0.0:
        wrapped += 360.0
    return wrapped - 180.0


def _wheel_name(index: Any) -> str:
    try:
        return ("FL", "FR", "RL", "RR")[int(index)]
    except (ValueError, IndexError, TypeError):
        return str(index)


def describe_event(
    event: Mapping[str, Any], names: Sequence[str], obstacle_names: Sequence[str] = ()
) -> str:
    """One human-readable line for an event of the core's event log."""
    kind = event.get("kind", "?")

    def vname(key: str = "vehicle") -> str:
        i = event.get(key)
        if i is None:
            return ""
        i = int(i)
        return names[i] if 0 <= i < len(names) else f"V{i + 1}"

    partner = partner_label(event.get("partner"), names, obstacle_names)
    if kind == "first_contact":
        return f"{vname()} and {partner}: outlines start to overlap"
    if kind == "separation":
        return f"{vname()} and {partner}: outlines separate"
    if kind == "impulse":
        return f"impulse exchange (impact #{int(event.get('impact', 0)) + 1})"
    if kind == "wheel_lock":
        return f"{vname()}: wheel {_wheel_name(event.get('wheel'))} locks"
    if kind == "wheel_unlock":
        return f"{vname()}: wheel {_wheel_name(event.get('wheel'))} rolls again"
    if kind == "rest":
        return f"{vname()} comes to rest"
    if kind == "diagnostic":
        who = vname()
        message = str(event.get("message", ""))
        return f"{who}: {message}" if who else message
    extras = ", ".join(f"{k}={v}" for k, v in event.items() if k not in ("time", "kind"))
    return f"{kind}: {extras}" if extras else str(kind)


# --------------------------------------------------------------------------------------
# the document
# --------------------------------------------------------------------------------------


def _result_attr(result: Any, name: str, default: Any = None) -> Any:
    if isinstance(result, Mapping):
        return result.get(name, default)
    return getattr(result, name, default)


def _history_samples(result: Any) -> int:
    history = _result_attr(result, "history") or {}
    time = history.get("time") if isinstance(history, Mapping) else None
    return 0 if time is None else int(np.asarray(time).shape[0])


def _vehicle_entry(
    index: int, outcome: Mapping[str, Any], name: str, spec_vehicle: Mapping[str, Any]
) -> dict[str, Any]:
    pose = [float(v) for v in outcome.get("rest_pose", (math.nan,) * 3)]
    heading_deg = math.degrees(pose[2])
    final_velocity = [float(v) for v in outcome.get("final_velocity", (0.0, 0.0, 0.0))]
    initial_heading = (spec_vehicle.get("initial") or {}).get("heading")
    entry: dict[str, Any] = {
        "index": index,
        "name": name,
        "rest_pose": pose,
        "rest_heading_deg": heading_deg,
        "rest_heading_deg_wrapped": wrap_deg(heading_deg),
        "rotation_deg": (
            heading_deg - math.degrees(float(initial_heading))
            if initial_heading is not None
            else None
        ),
        "at_rest": bool(outcome.get("at_rest", False)),
        "rest_time": outcome.get("rest_time"),
        "path_length": float(outcome.get("path_length", math.nan)),
        "final_velocity": final_velocity,
        "final_speed": math.hypot(final_velocity[0], final_velocity[1]),
    }
    # keep anything the core adds later
    for key, value in outcome.items():
        entry.setdefault(key, value)
    return entry


def _body_entry(body: Mapping[str, Any], names: Sequence[str]) -> dict[str, Any]:
    vehicle = int(body.get("vehicle", 0))
    before = [float(v) for v in body.get("velocity_before", (math.nan,) * 3)]
    after = [float(v) for v in body.get("velocity_after", (math.nan,) * 3)]
    entry: dict[str, Any] = {"vehicle": vehicle, "name": names[vehicle] if vehicle < len(names) else f"V{vehicle + 1}"}
    entry.update(body)
    pose = body.get("pose")
    if pose is not None:
        entry["heading_deg"] = math.degrees(float(pose[2]))
    entry["speed_before"] = math.hypot(before[0], before[1])
    entry["speed_after"] = math.hypot(after[0], after[1])
    if "delta_v_magnitude" in body:
        entry["delta_v_kmh"] = float(body["delta_v_magnitude"]) * MPS_TO_KMH
    if "ees" in body:
        entry["ees_kmh"] = float(body["ees"]) * MPS_TO_KMH
    return entry


def _impact_entry(
    index: int,
    record: Mapping[str, Any],
    names: Sequence[str],
    obstacle_names: Sequence[str],
) -> dict[str, Any]:
    vehicle = int(record.get("vehicle", 0))
    impulse = [float(v) for v in record.get("impulse", (math.nan, math.nan))]
    entry: dict[str, Any] = {
        "index": index,
        "time": record.get("time"),
        "vehicle": vehicle,
        "vehicle_name": names[vehicle] if vehicle < len(names) else f"V{vehicle + 1}",
        "partner": record.get("partner"),
        "partner_name": partner_label(record.get("partner"), names, obstacle_names),
        "automatic": record.get("automatic"),
        "kind": record.get("kind"),
        "point": record.get("point"),
        "normal": record.get("normal"),
        "impulse": impulse,
        "impulse_magnitude": math.hypot(impulse[0], impulse[1]),
        "normal_velocity_before": record.get("normal_velocity_before"),
        "normal_velocity_after": record.get("normal_velocity_after"),
        "energy_dissipated": record.get("energy_dissipated"),
        "critical_impulse_ratio": record.get("critical_impulse_ratio"),
        "impulse_ratio": record.get("impulse_ratio"),
        "impulse_ratio_fraction": record.get("impulse_ratio_fraction"),
        "sideswipe": record.get("sideswipe"),
        "flags": list(record.get("flags") or []),
        "bodies": [_body_entry(b, names) for b in record.get("bodies") or []],
    }
    for key, value in record.items():
        entry.setdefault(key, value)
    return entry


def _contact_entry(
    index: int,
    record: Mapping[str, Any],
    names: Sequence[str],
    obstacle_names: Sequence[str],
) -> dict[str, Any]:
    """One sustained contact (``contact.sustained: per_step``): the core's record plus names,
    its duration and the total |impulse|."""
    vehicle = int(record.get("vehicle", 0))
    impulse = [float(v) for v in record.get("impulse", (math.nan, math.nan))]
    start, end = record.get("start"), record.get("end")
    entry: dict[str, Any] = {
        "index": index,
        "vehicle": vehicle,
        "vehicle_name": names[vehicle] if vehicle < len(names) else f"V{vehicle + 1}",
        "partner": record.get("partner"),
        "partner_name": partner_label(record.get("partner"), names, obstacle_names),
        "after_impulse_at": record.get("after_impulse_at"),
        "start": start,
        "end": end,
        "duration": (float(end) - float(start)) if start is not None and end is not None else None,
        "steps": record.get("steps"),
        "impulse": impulse,
        "impulse_magnitude": math.hypot(impulse[0], impulse[1]),
        "normal_work": record.get("normal_work"),
        "friction_work": record.get("friction_work"),
    }
    for key, value in record.items():
        entry.setdefault(key, value)
    return entry


def build_result_document(
    case: Any,
    spec: Mapping[str, Any] | None,
    result: Any,
    evidence: Sequence[Mapping[str, Any]] | None = None,
    engine_version: str = "?",
    case_sha256: str = "?",
    seed: int | None = None,
) -> dict[str, Any]:
    """The `crashrecon-result/1` document as a JSON-ready dict (see docs/result-json.md);
    ``provenance`` is :func:`crashrecon.provenance.stamp` of this process with ``seed``."""
    spec = spec if spec is not None else (_result_attr(result, "spec") or {})
    outcomes = list(_result_attr(result, "vehicles") or [])
    names = vehicle_names(spec, len(outcomes))
    obstacle_names = _obstacle_names(spec)
    spec_vehicles = list(spec.get("vehicles") or [])
    options = spec.get("options") or {}
    events = []
    for event in _result_attr(result, "events") or []:
        item = dict(event)
        item["description"] = describe_event(event, names, obstacle_names)
        events.append(item)
    document = {
        "schema": SCHEMA,
        "engine": {"name": "crashrecon", "version": str(engine_version)},
        "provenance": provenance.stamp(seed),
        "case": {"name": case_name(case), "sha256": str(case_sha256)},
        "spec_sha256": spec_sha256(spec),
        "status": str(_result_attr(result, "status", "?")),
        "end_time": _result_attr(result, "end_time"),
        "steps": _result_attr(result, "steps"),
        "dt": options.get("dt"),
        "recorded_samples": _history_samples(result),
        "vehicles": [
            _vehicle_entry(i, o, names[i], spec_vehicles[i] if i < len(spec_vehicles) else {})
            for i, o in enumerate(outcomes)
        ],
        "impacts": [
            _impact_entry(k, r, names, obstacle_names)
            for k, r in enumerate(_result_attr(result, "impacts") or [])
        ],
        "contacts": [
            _contact_entry(k, r, names, obstacle_names)
            for k, r in enumerate(_result_attr(result, "contacts") or [])
        ],
        "events": events,
        "evidence": list(evidence or []),
    }
    return to_jsonable(document)


def result_json_text(document: Mapping[str, Any]) -> str:
    """Serialise a result document: UTF-8, 2-space indent, no NaN, trailing newline."""
    return json.dumps(to_jsonable(document), indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def write_result_json(path: str | Path, document: Mapping[str, Any]) -> Path:
    """Write a result document to `path` atomically."""
    return write_text_atomic(path, result_json_text(document))
