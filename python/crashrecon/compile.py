"""Case → core scenario spec: the JSON the Rust core reads (``ScenarioSpec`` in
``crates/crashrecon-core/src/spec.rs``).

Every value is already SI in a validated :class:`~crashrecon.case.Case`; compiling only
restructures: database-merged vehicle fields into the spec's vehicle layout (rectangle or
polygon outline, tire list), sequences into ``{at, value}`` lists, references into indices,
``simulation`` into ``options``. Every spec field is written out, defaults included, so the
spec documents itself.

When the compiled core (``crashrecon._core``) is importable, :func:`compile_case` also runs
its ``validate`` and turns a core ``ModelError`` (``.field`` in spec terms, ``.message``)
into a :class:`~crashrecon.errors.CaseError` whose path is in case-file terms.
"""

from __future__ import annotations

import json
import math
from typing import Any

from .case import WHEELS, Case, parameter_kind, parse_parameter_path
from .case_body3d import body3d_spec
from .terrain import terrain_spec
from .errors import CaseError, Problem, format_path

__all__ = [
    "compile_case",
    "compile_with_origins",
    "core_available",
    "spec_json",
    "spec_paths",
    "to_case_path",
    "validate_spec",
]


def _sequence(at: list[float], value: list[float]) -> dict[str, list[float]]:
    return {"at": [float(a) for a in at], "value": [float(v) for v in value]}


def _point(p: Any) -> list[float]:
    return [float(p[0]), float(p[1])]


class _Origins:
    """Spec-path prefix → case-path prefix, recorded while compiling (longest prefix wins)."""

    def __init__(self) -> None:
        self.map: dict[str, str] = {}

    def add(self, spec_path: str, case_path: str) -> None:
        self.map[spec_path] = case_path

    def case_path(self, spec_path: str) -> str:
        best = ""
        for prefix in self.map:
            if (spec_path == prefix or spec_path.startswith(prefix + ".") or spec_path.startswith(prefix + "[")) and len(prefix) > len(best):
                best = prefix
        if not best:
            return spec_path
        return self.map[best] + spec_path[len(best):]


def _tmeasy(t: Any) -> dict[str, Any]:
    """A case ``Tmeasy`` block as the core's ``TmEasySpec``."""

    def curve(c: Any) -> dict[str, list[float]]:
        return {name: [float(x) for x in getattr(c, name)]
                for name in ("slope", "peak_force", "peak_slip", "sliding_force", "sliding_slip")}

    dynamics = None
    if t.dynamics is not None:
        dynamics = {"stiffness": [float(x) for x in t.dynamics.stiffness],
                    "damping": [float(x) for x in t.dynamics.damping]}
    return {
        "nominal_load": t.nominal_load,
        "long": curve(t.long),
        "lat": curve(t.lat),
        "rolling_radius": t.rolling_radius,
        "spin_inertia": t.spin_inertia,
        "reference_mu": t.reference_mu,
        "slip_velocity": t.slip_velocity,
        "dynamics": dynamics,
    }


def _vehicle(case: Case, i: int, origins: _Origins) -> dict[str, Any]:
    v = case.vehicles[i]
    vp, cp = f"vehicles[{i}]", f"vehicles[{i}]"
    origins.add(vp, cp)
    if v.outline is not None:
        outline: dict[str, Any] = {"polygon": [_point(p) for p in v.outline]}
        origins.add(f"{vp}.outline.polygon", f"{cp}.outline")
        origins.add(f"{vp}.outline", f"{cp}.outline")
    else:
        outline = {"rectangle": {"length": v.length, "width": v.width, "front_overhang": v.front_overhang}}
        for name in ("length", "width", "front_overhang"):
            origins.add(f"{vp}.outline.rectangle.{name}", f"{cp}.{name}")
        origins.add(f"{vp}.outline", f"{cp}.length")
    tires = []
    for k, tire in enumerate(v.tires or [None]):
        alpha_max = tire.alpha_max if tire is not None else None
        stiffness = tire.cornering_stiffness if tire is not None else None
        model = tire.model if tire is not None else "linear"
        # the vehicle-level linear-tire values apply to linear tires that set neither
        inherited = model == "linear" and alpha_max is None and stiffness is None
        if inherited:
            alpha_max, stiffness = v.alpha_max, v.cornering_stiffness
        tires.append({
            "model": model,
            "tmeasy": _tmeasy(tire.tmeasy) if tire is not None and tire.tmeasy is not None else None,
            "alpha_max": alpha_max,
            "cornering_stiffness": stiffness,
            "friction_scale": tire.friction_scale if tire is not None else 1.0,
        })
        if v.tires is None:
            origins.add(f"{vp}.tires[{k}]", cp)
            origins.add(f"{vp}.tires[{k}].alpha_max", f"{cp}.alpha_max")
            origins.add(f"{vp}.tires[{k}].cornering_stiffness", f"{cp}.cornering_stiffness")
        elif inherited:
            origins.add(f"{vp}.tires[{k}].alpha_max", f"{cp}.alpha_max")
            origins.add(f"{vp}.tires[{k}].cornering_stiffness", f"{cp}.cornering_stiffness")
    if v.tires is None:
        origins.add(f"{vp}.tires", f"{cp}.alpha_max")
    inputs = v.inputs
    brake: list[dict[str, list[float]]] = []
    if inputs.brake is not None:
        if inputs.brake.at is not None:
            brake = [_sequence(inputs.brake.at, inputs.brake.value)]
            origins.add(f"{vp}.inputs.brake[0]", f"{cp}.inputs.brake")
        else:
            for k, wheel in enumerate(WHEELS):
                seq = getattr(inputs.brake, wheel)
                brake.append(_sequence(seq.at, seq.value) if seq is not None else _sequence([0.0], [0.0]))
                origins.add(f"{vp}.inputs.brake[{k}]", f"{cp}.inputs.brake.{wheel}")
    if inputs.steering_wheel is not None and inputs.steering_wheel.edr is not None:
        origins.add(f"{vp}.inputs.steering_wheel", f"{cp}.inputs.steering_wheel.edr")
    if inputs.follow_speed is not None:
        # the core's target is the case's `at`/`value`, or the followed record
        origins.add(f"{vp}.inputs.follow_speed.target",
                    f"{cp}.inputs.follow_speed" + (".edr" if inputs.follow_speed.edr is not None else ""))
    spec = {
        "name": v.name or f"V{i + 1}",
        "mass": v.mass,
        "yaw_inertia": v.yaw_inertia,
        "cg_to_front_axle": v.cg_to_front_axle,
        "wheelbase": v.wheelbase,
        "track_front": v.track_front,
        "track_rear": v.track_rear,
        "cg_height": v.cg_height,
        "outline": outline,
        "tires": tires,
        "rolling_resistance": v.rolling_resistance,
        "roll_moment_front_share": v.roll_moment_front_share,
        "driven_axle": v.driven_axle,
        "steer_ratio": v.steer_ratio,
        "steering": {
            "ackermann": v.steering.ackermann,
            "map": {"steering_wheel": [float(a) for a in v.steering.map.steering_wheel],
                    "road_wheel": [float(a) for a in v.steering.map.road_wheel]} if v.steering.map is not None else None,
        },
        "brake_model": v.brake_model,
        "abs_min_fraction": v.abs_min_fraction,
        "crush_stiffness": v.crush_stiffness,
        "initial": {
            "x": v.initial.x,
            "y": v.initial.y,
            "heading": v.initial.heading,
            "speed": v.initial.speed,
            "course": v.initial.course,
            "yaw_rate": v.initial.yaw_rate,
        },
        **({"model": "3d", "body3d": body3d_spec(v.body3d)} if v.dynamics == "3d" else {}),
        "inputs": {
            "over": inputs.over,
            "steer": _sequence(inputs.steer.at, inputs.steer.value) if inputs.steer else None,
            "steering_wheel": _steering_wheel(case, i, inputs.steering_wheel) if inputs.steering_wheel else None,
            "brake": brake,
            "abs": inputs.abs,
            "drive_force": _sequence(inputs.drive_force.at, inputs.drive_force.value) if inputs.drive_force else None,
            "follow_speed": _follow_speed(case, i, inputs.follow_speed) if inputs.follow_speed else None,
        },
    }
    return spec


def _steering_wheel(case: Case, i: int, wheel: Any) -> dict[str, list[float]]:
    """The core's steering-wheel sequence: as given, or an EDR record's pre-crash
    steering-wheel angles at `trigger_at` + their sample times (samples without an angle are
    left out)."""
    if wheel.edr is None:
        return _sequence(wheel.at, wheel.value)
    where = f"vehicles[{i}].inputs.steering_wheel.edr"
    record = case.edr[wheel.edr].loaded
    pre = record.pre_crash if record is not None else None
    if pre is None or "steering_wheel" not in pre.channels:
        raise CaseError([Problem(where, f"edr[{wheel.edr}] has no pre-crash steering_wheel channel to play back")], case.source)
    times, angles = pre.time, pre.channels["steering_wheel"]
    keep = [k for k in range(len(times)) if math.isfinite(float(times[k])) and math.isfinite(float(angles[k]))]
    if not keep:
        raise CaseError([Problem(where, f"edr[{wheel.edr}] has no recorded steering-wheel angle to play back")], case.source)
    return _sequence([float(wheel.trigger_at) + float(times[k]) for k in keep], [float(angles[k]) for k in keep])


def _follow_speed(case: Case, i: int, follow: Any) -> dict[str, Any]:
    """The core's `follow_speed`: the target as given, or an EDR record's pre-crash speeds
    at `trigger_at` + their sample times (samples without a speed are left out)."""
    where = f"vehicles[{i}].inputs.follow_speed"
    if follow.edr is None:
        target = _sequence(follow.at, follow.value)
    else:
        record = case.edr[follow.edr].loaded
        pre = record.pre_crash if record is not None else None
        if pre is None or "speed" not in pre.channels:
            raise CaseError([Problem(f"{where}.edr", f"edr[{follow.edr}] has no pre-crash speed channel to follow")], case.source)
        times, speeds = pre.time, pre.channels["speed"]
        keep = [k for k in range(len(times)) if math.isfinite(float(times[k])) and math.isfinite(float(speeds[k]))]
        if not keep:
            raise CaseError([Problem(f"{where}.edr", f"edr[{follow.edr}] has no recorded speed to follow")], case.source)
        target = _sequence([float(follow.trigger_at) + float(times[k]) for k in keep], [float(speeds[k]) for k in keep])
    return {"target": target, "time_constant": follow.time_constant, "max_drive_force": follow.max_drive_force}


def _stiffness(st: Any) -> dict[str, Any]:
    """The core's `model: stiffness` fields of an impact (absent for the impulse model, so
    that the spec and its hash of a case without them are unchanged)."""
    return {"model": "stiffness", "stiffness": {
        "width": st.width, "stations": st.stations, "substep": st.substep,
        "faces": [{"a": f.a, "b": f.b} for f in st.faces]}}


def compile_with_origins(case: Case) -> tuple[dict[str, Any], _Origins]:
    """The spec and the map from spec paths back to case paths."""
    origins = _Origins()
    vehicles = [_vehicle(case, i, origins) for i in range(len(case.vehicles))]
    obstacles = []
    for j, o in enumerate(case.obstacles):
        obstacles.append({"name": o.name or f"obstacle {j + 1}", "polygon": [_point(p) for p in o.polygon]})
        origins.add(f"obstacles[{j}]", f"obstacles[{j}]")
    zones = []
    for j, z in enumerate(case.road.friction_zones):
        zones.append({"name": z.name or f"zone {j + 1}", "polygon": [_point(p) for p in z.polygon], "mu": z.mu})
    grade = None
    if case.road.grade is not None:
        grade = {"angle": case.road.grade.inclination(), "downhill_direction": case.road.grade.downhill_direction}
        origins.add("road.grade.angle", "road.grade.angle" if case.road.grade.angle is not None else "road.grade.slope")
    impacts = []
    for imp in case.impacts:
        partner = {"vehicle": imp.partner.vehicle} if imp.partner.vehicle is not None else {"obstacle": imp.partner.obstacle}
        impacts.append({
            "vehicle": imp.vehicle,
            "partner": partner,
            "time": imp.time,
            "point": _point(imp.point),
            "plane_angle": imp.plane_angle,
            "restitution": imp.restitution,
            "friction": imp.friction,
            # absent unless given, so that the spec (and its hash) of a case without it is unchanged
            **({"impulse_ratio": imp.impulse_ratio} if imp.impulse_ratio is not None else {}),
            **(_stiffness(imp.stiffness) if imp.model == "stiffness" else {}),
        })
    c = case.contact
    s = case.simulation
    origins.add("options", "simulation")
    spec = {
        "vehicles": vehicles,
        "obstacles": obstacles,
        "road": {"mu": case.road.mu, "friction_zones": zones, "grade": grade},
        "impacts": impacts,
        "contact": {
            "enabled": c.enabled,
            "penetration_time": c.penetration_time,
            "restitution": c.restitution,
            "friction": c.friction,
            **({"impulse_ratio": c.impulse_ratio} if c.impulse_ratio is not None else {}),
            "point_offset": _point(c.point_offset),
            "plane_angle": c.plane_angle,
            "secondary_point": c.secondary_point,
            "sustained": c.sustained,
        },
        "options": {
            "dt": s.dt,
            "t_max": s.t_max,
            "record_interval": s.record_interval,
            "rest_speed": s.rest_speed,
            "rest_yaw_rate": s.rest_yaw_rate,
            "record": s.record,
        },
    }
    if case.terrain is not None:
        # absent unless given, so that the spec (and its hash) of a case without it is unchanged
        spec["terrain"] = terrain_spec(case.terrain, case.source)
        origins.add("terrain", "terrain")
    return spec, origins


def spec_json(spec: dict[str, Any]) -> str:
    """The spec as the JSON text the core reads (no NaN: the case edge rejects them)."""
    return json.dumps(spec, allow_nan=False, separators=(",", ":"))


def _core():
    try:
        from . import _core  # type: ignore[attr-defined]
    except ImportError:
        return None
    return _core


def core_available() -> bool:
    """Whether the compiled core ``crashrecon._core`` can be imported."""
    return _core() is not None


def _model_error_parts(exc: BaseException) -> tuple[str, str] | None:
    """(field, message) of a core ModelError, whichever class carries it."""
    field = getattr(exc, "field", None)
    message = getattr(exc, "message", None)
    if isinstance(field, str) and isinstance(message, str):
        return field, message
    if type(exc).__name__ == "ModelError":
        text = str(exc)
        head, sep, tail = text.partition(": ")
        return (head, tail) if sep else ("", text)
    return None


def to_case_path(spec_field: str, origins: _Origins) -> str:
    """A spec path (``vehicles[0].outline.rectangle.length``) in case-file terms."""
    return origins.case_path(spec_field)


def validate_spec(spec: dict[str, Any], origins: _Origins | None = None, source: str | None = None) -> None:
    """Run the core's model checks on ``spec``; raise :class:`CaseError` on a ModelError.

    Does nothing when the core is not built.
    """
    core = _core()
    if core is None:
        return
    try:
        core.validate(spec_json(spec))
    except Exception as exc:  # the core's ModelError, whatever module defines the class
        parts = _model_error_parts(exc)
        if parts is None:
            raise
        field, message = parts
        path = origins.case_path(field) if origins is not None else field
        raise CaseError([Problem(path, message)], source) from None


def compile_case(case: Case, *, check: bool | None = None) -> dict[str, Any]:
    """The core ``ScenarioSpec`` (as JSON-ready dict) for ``case``.

    ``check``: run the core's validation — ``None`` (default) when the core is built,
    ``True`` always (``CaseError`` when the core is missing), ``False`` never.
    """
    spec, origins = compile_with_origins(case)
    if check is None:
        check = core_available()
    if check:
        if not core_available():
            raise CaseError([Problem("", "the compiled core crashrecon._core is not available, cannot check the model")], case.source)
        validate_spec(spec, origins, case.source)
    return spec


# --------------------------------------------------------------------------------------
# parameter paths for the batch API
# --------------------------------------------------------------------------------------

_SAME = {
    "mass", "yaw_inertia", "cg_to_front_axle", "wheelbase", "track_front", "track_rear",
    "cg_height", "rolling_resistance", "roll_moment_front_share", "steer_ratio",
    "abs_min_fraction", "crush_stiffness",
}


def spec_paths(case: Case, path: str) -> list[str] | None:
    """The core spec paths that a case parameter path sets (for ``engine.batch``).

    ``vehicles[0].initial.speed`` → ``["vehicles[0].initial.speed"]``;
    ``vehicles[0].alpha_max`` → every inheriting tire; ``simulation.dt`` → ``options.dt``.
    ``None`` when the parameter does not map linearly onto spec values (``road.grade.slope``),
    or it sets a field the compiled spec does not hold (then recompile per sample).
    """
    parameter_kind(path, None)
    loc = parse_parameter_path(path)
    head = loc[0]
    if head == "vehicles" and len(loc) >= 3 and isinstance(loc[1], int):
        i = loc[1]
        if i >= len(case.vehicles):
            return None
        v = case.vehicles[i]
        vp = f"vehicles[{i}]"
        field = loc[2]
        rest = format_path(loc[3:]) if len(loc) > 3 else ""
        sep = "" if not rest or rest.startswith("[") else "."
        if field in _SAME and len(loc) == 3:
            return [f"{vp}.{field}"]
        if field in ("length", "width", "front_overhang") and len(loc) == 3:
            return None if v.outline is not None else [f"{vp}.outline.rectangle.{field}"]
        if field == "outline" and v.outline is not None:
            return [f"{vp}.outline.polygon{rest if rest.startswith('[') else ''}"]
        if field in ("alpha_max", "cornering_stiffness") and len(loc) == 3:
            tires = v.tires or [None]
            out = [f"{vp}.tires[{k}].{field}" for k, t in enumerate(tires)
                   if t is None or (t.model == "linear" and t.alpha_max is None and t.cornering_stiffness is None)]
            return out or None
        if field == "tires" and v.tires is not None:
            return [f"{vp}.tires{rest}"]
        if field == "initial":
            return [f"{vp}.initial{sep}{rest}"]
        if field == "steering" and len(loc) > 3:
            return [f"{vp}.steering{sep}{rest}"]
        if field == "inputs" and len(loc) >= 4:
            name = loc[3]
            if name == "brake" and v.inputs.brake is not None:
                if v.inputs.brake.at is not None and len(loc) >= 5 and loc[4] in ("at", "value"):
                    return [f"{vp}.inputs.brake[0]{format_path(('x',) + loc[4:])[1:]}"]
                if len(loc) >= 5 and loc[4] in WHEELS and getattr(v.inputs.brake, loc[4]) is not None:
                    k = WHEELS.index(loc[4])
                    return [f"{vp}.inputs.brake[{k}]{format_path(('x',) + loc[5:])[1:]}"]
                return None
            if name in ("steer", "steering_wheel", "drive_force") and getattr(v.inputs, name) is not None:
                if getattr(getattr(v.inputs, name), "edr", None) is not None:
                    return None  # a played-back record: its samples are data, not parameters
                return [f"{vp}.{format_path(loc[2:])}"]
        return None
    if head == "simulation":
        return ["options" + format_path(("x",) + loc[1:])[1:]]
    if head == "road":
        if loc[1:2] == ("grade",):
            if case.road.grade is None or (len(loc) > 2 and loc[2] == "slope"):
                return None
        return [format_path(loc)]
    if head in ("impacts", "obstacles", "contact"):
        if head == "impacts" and len(loc) > 2 and loc[2] in ("vehicle", "partner"):
            return None
        return [format_path(loc)]
    return None


