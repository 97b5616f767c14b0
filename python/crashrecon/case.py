"""The case file, schema ``crashrecon/1``: what a reconstructionist writes down.

A case is YAML (or JSON) with ``schema: crashrecon/1`` and the sections ``vehicles``,
``obstacles``, ``road``, ``impacts``, ``contact``, ``simulation``, ``evidence``, ``free``,
``uncertain`` and ``underlay`` (``docs/case-file.md`` lists every field with unit and default; it is
generated from these models by ``crashrecon schema --markdown``).

Physical values are bare SI numbers or strings with a unit (see :mod:`crashrecon.units`);
after validation every value in a :class:`Case` is an SI float and every angle is in
radians. Unknown keys are errors. :func:`load_case` / :func:`parse_case` report *all*
problems at once as a :class:`~crashrecon.errors.CaseError` whose paths are in case-file
terms (``vehicles[1].mass: must be > 0, got -1200 kg``).

Validation runs in two passes over the same input: the pydantic models (types, units,
ranges, per-object consistency) and the cross-reference checks (vehicle and obstacle
references, parameter paths of ``free`` / ``uncertain``), which look at the raw input so
that their problems are reported together with the others.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import re
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, Optional, Union

import yaml
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PrivateAttr,
    StrictBool,
    StrictInt,
    ValidationError,
    ValidationInfo,
    WithJsonSchema,
    field_validator,
    model_validator,
)

from . import spec_paths
from .errors import CaseError, Problem, UnitError, VehicleDatabaseError, format_path
from .units import describe_value, format_number, refuse_bare_angles, to_si

__all__ = [
    "SCHEMA_ID",
    "Case",
    "applied_defaults",
    "QuantityInfo",
    "case_hash",
    "case_to_dict",
    "load_case",
    "loads_case",
    "parse_case",
    "parameter_kind",
]

#: The schema identifier every case file starts with.
SCHEMA_ID = "crashrecon/1"

WHEELS = ("fl", "fr", "rl", "rr")

from .case_body3d import Body3d, body3d_estimates  # noqa: E402
from .terrain import Terrain  # noqa: E402
from .case_fields import (  # noqa: E402  (the schema's building blocks; re-exported)
    Coordinate,
    CoordinatePoint,
    Fraction,
    Point,
    QuantityInfo,
    Q,
    RawValue,
    Ref,
    WorldPolygon,
    _errors,
    _fail,
    _Model,
    check_relative_path,
)

# --------------------------------------------------------------------------------------
# driver inputs
# --------------------------------------------------------------------------------------


def _scalar_sequence(raw: Any) -> Any:
    """A bare value is a constant from t = 0: ``steer: "2 deg"``."""
    if isinstance(raw, (int, float, str)) and not isinstance(raw, bool):
        return {"at": [0], "value": [raw]}
    return raw


def _sequence_model(name: str, value_type: Any, doc: str) -> type[_Model]:
    class _Seq(_Model):
        at: list[RawValue] = Field(
            min_length=1,
            description="Abscissae, strictly increasing: times (s) when the vehicle's inputs "
            "are `over: time`, distances travelled by the CG (m) when `over: distance`.",
        )
        value: list[value_type] = Field(min_length=1, description=doc)

        @model_validator(mode="after")
        def _same_length(self):
            if len(self.at) != len(self.value):
                raise _errors(
                    [(("value",), f"must have as many entries as `at` ({len(self.at)}), got {len(self.value)}", self.value)],
                    name,
                )
            return self

    _Seq.__name__ = _Seq.__qualname__ = name
    _Seq.__doc__ = (
        "A piecewise-linear sequence: `value` at the abscissae `at`, held constant outside. "
        "A single value instead of the mapping means that value from the start."
    )
    return _Seq


SteerSequence = _sequence_model("SteerSequence", Q("angle", ge=-math.pi / 2, le=math.pi / 2),
                                "Road-wheel steer angle of the front wheels (+ = left).")
BrakeSequence = _sequence_model("BrakeSequence", Fraction,
                                "Brake factor: fraction of the available friction (0 = free, 1 = locked).")
ForceSequence = _sequence_model("ForceSequence", Q("force", ge=0, le=1e6),
                                "Total drive force at the driven wheels.")


def _seq(model: type[_Model]) -> Any:
    return Annotated[Optional[model], BeforeValidator(_scalar_sequence, json_schema_input_type=Optional[Union[float, str, model]])]


class Brake(_Model):
    """Braking: one sequence for all four wheels (`at`, `value`), or one per wheel
    (`fl`, `fr`, `rl`, `rr`; wheels not named are unbraked). A single value is a constant
    brake factor on all wheels."""

    at: Optional[list[RawValue]] = Field(None, min_length=1, description="Abscissae of the all-wheel sequence.")
    value: Optional[list[Fraction]] = Field(None, min_length=1, description="Brake factors of the all-wheel sequence (0 … 1).")
    fl: _seq(BrakeSequence) = Field(None, description="Front-left wheel.")
    fr: _seq(BrakeSequence) = Field(None, description="Front-right wheel.")
    rl: _seq(BrakeSequence) = Field(None, description="Rear-left wheel.")
    rr: _seq(BrakeSequence) = Field(None, description="Rear-right wheel.")

    @model_validator(mode="after")
    def _one_form(self):
        wheels = [w for w in WHEELS if getattr(self, w) is not None]
        errors = []
        if (self.at is None) != (self.value is None):
            missing = "value" if self.value is None else "at"
            errors.append(((missing,), "required together with `" + ("at" if missing == "value" else "value") + "`", None))
        elif self.at is not None:
            if wheels:
                errors.append(((wheels[0],), "give either one sequence for all wheels (`at`, `value`) or per-wheel sequences, not both", None))
            if len(self.at) != len(self.value):
                errors.append((("value",), f"must have as many entries as `at` ({len(self.at)}), got {len(self.value)}", self.value))
        elif not wheels:
            errors.append(((), "give `at` and `value` (all wheels) or sequences for `fl`, `fr`, `rl`, `rr`", None))
        if errors:
            raise _errors(errors, "Brake")
        return self

    def sequences(self) -> list[tuple[tuple, Any]]:
        """(location, sequence-like) pairs, for abscissa conversion."""
        if self.at is not None:
            return [((), self)]
        return [((w,), getattr(self, w)) for w in WHEELS if getattr(self, w) is not None]


def _convert_abscissae(over: str, loc: tuple, at: list, errors: list) -> list[float] | None:
    """SI abscissae for ``at`` (times or distances per ``over``); problems go to ``errors``."""
    axis = "time" if over == "time" else "length"
    converted = []
    for i, raw in enumerate(at):
        try:
            converted.append(to_si(raw, axis))
        except UnitError as exc:
            errors.append((loc + ("at", i), f"{exc}; this vehicle's inputs are `over: {over}`", raw))
            return None
    for i in range(1, len(converted)):
        if not converted[i] > converted[i - 1]:
            errors.append((loc + ("at", i), f"must be strictly increasing, got {describe_value(at[i], axis)} after {describe_value(at[i - 1], axis)}", at[i]))
            return None
    return converted


def _scalar_brake(raw: Any) -> Any:
    return _scalar_sequence(raw)


def _sequence_or_edr(model: Any, as_sequence: str, the_sequence: str, title: str) -> None:
    """An input given either as a sequence (`at` with `value`) or as a played-back EDR record
    (`edr` with `trigger_at`), never both: every problem of that choice, raised together."""
    errors = []
    sequence = model.at is not None or model.value is not None
    if sequence and model.edr is not None:
        errors.append((("edr",), f"give {as_sequence} or as `edr`, not both", None))
    elif not sequence and model.edr is None:
        errors.append(((), f"give {the_sequence} or an EDR record (`edr`, `trigger_at`)", None))
    elif sequence and (model.at is None) != (model.value is None):
        missing = "value" if model.value is None else "at"
        errors.append(((missing,), "required together with `" + ("at" if missing == "value" else "value") + "`", None))
    elif sequence and len(model.at) != len(model.value):
        errors.append((("value",), f"must have as many entries as `at` ({len(model.at)}), got {len(model.value)}", model.value))
    if model.edr is not None and model.trigger_at is None:
        errors.append((("trigger_at",), "is required with `edr`: the simulation time of the record's trigger (t = 0)", None))
    if model.edr is None and model.trigger_at is not None:
        errors.append((("trigger_at",), "is only used with `edr`", None))
    if errors:
        raise _errors(errors, title)


class SteeringWheelSequence(_Model):
    """Steering-wheel angle (+ = left, counter-clockwise), turned into the road-wheel angle by
    the vehicle's `steer_ratio` or `steering.map`: a piecewise-linear sequence (`at`, `value`,
    held constant outside; a single value means that value from the start), or an EDR
    record's pre-crash steering-wheel angles played back (`edr`, the index of the case's
    `edr` entry of this vehicle, with `trigger_at`, the simulation time of the record's
    t = 0; needs `over: time`). The recorded series is applied as recorded, linear between
    samples and held outside them: the pre-impact path is then the vehicle dynamics' answer
    to the driver's recorded steering, not a drawn path (docs/edr.md)."""

    at: Optional[list[RawValue]] = Field(None, min_length=1, description="Abscissae, strictly increasing: times (s) when the vehicle's inputs are `over: time`, distances travelled by the CG (m) when `over: distance`.")
    value: Optional[list[Q("angle", ge=-6 * math.pi, le=6 * math.pi)]] = Field(None, min_length=1, description="Steering-wheel angles at `at` (+ = left).")
    edr: Optional[int] = Field(None, ge=0, description="Or: index (from 0) of the case's `edr` entry, of this vehicle, whose pre-crash `steering_wheel` channel is played back (needs `over: time`).")
    trigger_at: Optional[Q("time", ge=0, le=3600)] = Field(None, description="With `edr`: the simulation time of the record's trigger (its t = 0); sample time s is applied at `trigger_at` + s.")

    @model_validator(mode="after")
    def _one_source(self):
        _sequence_or_edr(self, "the angles as `at`/`value`", "the angles (`at` and `value`)", "SteeringWheelSequence")
        return self


class FollowSpeed(_Model):
    """A driver that follows a target forward speed (`crates/crashrecon-core/src/driver.rs`,
    docs/edr.md): each step it asks the acceleration dv*/dt + (v* − u)/`time_constant` and
    realises it with the drive force (up to `max_drive_force` and the tires' friction) or
    with one brake factor on every wheel (up to the road's friction; `abs` applies). Give the
    target as a sequence (`at`, `value`) over the vehicle's `over` axis, or take an EDR
    record's pre-crash speeds (`edr`, the index of the case's `edr` entry of this vehicle,
    with `trigger_at`, the simulation time of the record's t = 0). The driver acts up to the
    vehicle's first impulse; the vehicle's `brake` and `drive_force` sequences act only
    after it (post-impact braking), and `steer` throughout."""

    at: Optional[list[RawValue]] = Field(None, min_length=1, description="Abscissae of the target, strictly increasing (times or distances, per `over`).")
    value: Optional[list[Q("speed", ge=0, le=150)]] = Field(None, min_length=1, description="Target forward speeds at `at`.")
    edr: Optional[int] = Field(None, ge=0, description="Or: index (from 0) of the case's `edr` entry, of this vehicle, whose pre-crash speeds are the target (needs `over: time`).")
    trigger_at: Optional[Q("time", ge=0, le=3600)] = Field(None, description="With `edr`: the simulation time of the record's trigger (its t = 0); sample time s is simulated at `trigger_at` + s.")
    time_constant: Q("time", ge=0.01, le=60) = Field(0.5, description="Time constant of the speed error (a modelling choice of the controller: smaller follows closer; docs/edr.md).")
    max_drive_force: Optional[Q("force", gt=0, le=1e6)] = Field(None, description="Largest drive force the driver asks (engine and driveline); default: only the tires' friction limits it.")

    @model_validator(mode="after")
    def _one_target(self):
        _sequence_or_edr(self, "the target as `at`/`value`", "the target speeds (`at` and `value`)", "FollowSpeed")
        return self


class Inputs(_Model):
    """Driver inputs of one vehicle, as sequences over time or distance, or a driver that
    follows a target speed (`follow_speed`). Absent inputs are zero (no steer, no brake, no
    drive force)."""

    over: Literal["time", "distance"] = Field(
        "time", description="What the `at` abscissae of every sequence of this vehicle measure: "
        "`time` (s from the start) or `distance` (m travelled by the CG)."
    )
    steer: _seq(SteerSequence) = Field(None, description="Road-wheel steer angle sequence (front wheels, + = left).")
    steering_wheel: _seq(SteeringWheelSequence) = Field(
        None, description="Steering-wheel angle sequence (+ = left), or an EDR record's recorded steering (`edr`, `trigger_at`); needs the vehicle's `steer_ratio` or `steering.map`. Exclusive with `steer`."
    )
    brake: Annotated[Optional[Brake], BeforeValidator(_scalar_brake, json_schema_input_type=Optional[Union[float, str, Brake]])] = Field(
        None, description="Brake factors (fraction of available friction; 1 = locked)."
    )
    abs: StrictBool = Field(False, description="Anti-lock braking (keeps wheels from locking).")
    drive_force: _seq(ForceSequence) = Field(None, description="Drive force sequence at the driven wheels.")
    follow_speed: Optional[FollowSpeed] = Field(None, description="A driver that follows a target speed with drive force and brakes up to the vehicle's first impulse (`brake` and `drive_force` act after it).")

    @model_validator(mode="after")
    def _abscissae(self):
        # convert every `at` with the kind `over` asks for, and check it increases
        errors = []
        if self.steer is not None and self.steering_wheel is not None:
            errors.append((("steering_wheel",), "give either `steer` (road wheel) or `steering_wheel`, not both", None))
        if self.follow_speed is not None:
            if self.follow_speed.edr is not None and self.over != "time":
                errors.append((("follow_speed", "edr"), "an EDR record's speeds are over time: needs `over: time`", None))
        if self.steering_wheel is not None and self.steering_wheel.edr is not None and self.over != "time":
            errors.append((("steering_wheel", "edr"), "an EDR record's steering angles are over time: needs `over: time`", None))
        seqs: list[tuple[tuple, Any]] = []
        for name in ("steer", "steering_wheel", "drive_force"):
            if getattr(self, name) is not None and getattr(self, name).at is not None:
                seqs.append(((name,), getattr(self, name)))
        if self.follow_speed is not None and self.follow_speed.at is not None:
            seqs.append((("follow_speed",), self.follow_speed))
        if self.brake is not None:
            seqs += [(("brake",) + loc, s) for loc, s in self.brake.sequences()]
        for loc, seq in seqs:
            converted = _convert_abscissae(self.over, loc, seq.at, errors)
            if converted is not None:
                seq.at = converted
        if errors:
            raise _errors(errors, "Inputs")
        return self

    @classmethod
    def _raw_problems(cls, data: dict, info: ValidationInfo) -> list[tuple[tuple, str, Any]]:
        over = data.get("over", "time")
        if over not in ("time", "distance"):
            return []
        errors: list[tuple[tuple, str, Any]] = []
        if data.get("steer") is not None and data.get("steering_wheel") is not None:
            errors.append((("steering_wheel",), "give either `steer` (road wheel) or `steering_wheel`, not both", None))
        seqs: list[tuple[tuple, Any]] = []
        for name in ("steer", "steering_wheel", "drive_force", "follow_speed"):
            seqs.append(((name,), data.get(name)))
        brake = data.get("brake")
        if isinstance(brake, dict):
            seqs.append((("brake",), brake))
            seqs += [(("brake", w), brake.get(w)) for w in WHEELS]
        for loc, seq in seqs:
            at = seq.get("at") if isinstance(seq, dict) else None
            if isinstance(at, list) and all(
                isinstance(a, (int, float, str)) and not isinstance(a, bool) for a in at
            ):
                _convert_abscissae(over, loc, at, errors)
        return errors


# --------------------------------------------------------------------------------------
# vehicles
# --------------------------------------------------------------------------------------


def _check_pair(raw: Any) -> Any:
    if not isinstance(raw, (list, tuple)) or len(raw) != 2:
        raise _fail(f"must be a pair [value at nominal_load, value at 2 x nominal_load], got {describe_value(raw, 'dimensionless')}")
    return raw


def _pair(kind_name: str, **bounds: float) -> Any:
    """Two values of one kind: [at the nominal load, at twice the nominal load] (TMeasy)."""
    value = Q(kind_name, **bounds)
    return Annotated[tuple[value, value], BeforeValidator(_check_pair)]


class TmeasyCurve(_Model):
    """One direction (longitudinal or lateral) of the TMeasy characteristic: each value as a
    pair [at `nominal_load`, at 2 x `nominal_load`] (forces quadratic in the load between, slips
    linear; see `crates/crashrecon-core/src/tire/tmeasy.rs`). Example, the LFDM Sedan
    (`24dof/data/json/Sedan/tmeasy.json`): longitudinal slope [142057, 221755] N, peak_force
    [7575, 12808] N, peak_slip [0.12, 0.15], sliding_force [4658, 8625] N, sliding_slip
    [0.9, 0.95]; lateral slope [56025, 103723] N, peak_force [6615, 12510] N, peak_slip
    [0.388, 0.388], sliding_force [6092, 11444] N, sliding_slip [0.825, 0.913]."""

    pair_text: ClassVar[str] = "[F_zN, 2 F_zN]"

    slope: _pair("force", gt=0, le=1e8) = Field(description="Initial slope dF0 of force over slip (N per unit slip).")
    peak_force: _pair("force", gt=0, le=1e7) = Field(description="Maximum force F_M.")
    peak_slip: _pair("dimensionless", gt=0, le=10) = Field(description="Slip s_M at the maximum force.")
    sliding_force: _pair("force", gt=0, le=1e7) = Field(description="Sliding force F_S (<= peak_force).")
    sliding_slip: _pair("dimensionless", gt=0, le=100) = Field(description="Slip s_S from which the force is the sliding force (> peak_slip).")

    @model_validator(mode="after")
    def _shape(self):
        errors = []
        for k in range(2):
            if self.sliding_slip[k] <= self.peak_slip[k]:
                errors.append((("sliding_slip", k), f"must be > peak_slip ({format_number(self.peak_slip[k])}), got {format_number(self.sliding_slip[k])}", None))
            if self.sliding_force[k] > self.peak_force[k]:
                errors.append((("sliding_force", k), f"must be <= peak_force ({format_number(self.peak_force[k])} N), got {format_number(self.sliding_force[k])} N", None))
        if errors:
            raise _errors(errors, "TmeasyCurve")
        return self


class TmeasyDynamics(_Model):
    """First-order dynamic tire force of TMeasy: the tire deflection's stiffness and damping,
    [longitudinal, lateral] (LFDM Sedan: stiffness [185004, 164448] N/m, damping
    [3700, 3488] N*s/m)."""

    pair_text: ClassVar[str] = "[longitudinal, lateral]"

    stiffness: _pair("stiffness", gt=0, le=1e9) = Field(description="Tire stiffness c_x, c_y.")
    damping: _pair("damping", ge=0, le=1e7) = Field((0.0, 0.0), description="Tire damping d_x, d_y.")


class Tmeasy(_Model):
    """TMeasy tire parameters (Hirschberg, Rill & Weinfurter, Vehicle System Dynamics 45
    (2007) Suppl. 1; Rill, Road Vehicle Dynamics, CRC 2012). LFDM Sedan: nominal_load
    8563 N, rolling_radius 0.3266 m, spin_inertia 4 kg m^2."""

    nominal_load: Q("force", gt=0, le=1e6) = Field(description="Nominal wheel load F_zN at which the first value of each pair holds.")
    long: TmeasyCurve = Field(description="Longitudinal characteristic (slip = (r_D*Omega - v_x)/(r_D*|Omega| + v_N)).")
    lat: TmeasyCurve = Field(description="Lateral characteristic (slip = -v_y/(r_D*|Omega| + v_N)).")
    rolling_radius: Q("length", gt=0, le=3) = Field(description="Dynamic rolling radius r_D.")
    spin_inertia: Q("inertia", gt=0, le=1e4) = Field(description="Spin inertia of the wheel with what turns with it.")
    reference_mu: Q("dimensionless", gt=0, le=3) = Field(1.0, description="Road mu at which the forces were measured; peak and sliding forces scale with road mu / reference_mu.")
    slip_velocity: Q("speed", gt=0, le=5) = Field(0.1, description="Regularising velocity v_N in the slip denominators.")
    dynamics: Optional[TmeasyDynamics] = Field(None, description="First-order dynamic tire force (default: none, the steady-state force acts at once).")


class Tire(_Model):
    """One tire: the linear tire with saturation (`model: linear`, the default: `alpha_max`
    or `cornering_stiffness`; neither: the vehicle's `alpha_max`, else the engine default of
    10 deg) or TMeasy (`model: tmeasy` with its `tmeasy` parameters)."""

    model: Literal["linear", "tmeasy"] = Field("linear", description="Tire model: `linear` (saturating at alpha_max, PC-Crash's) or `tmeasy` (load-dependent characteristics, combined slip, wheel spin; see `tmeasy`).")
    alpha_max: Optional[Q("angle", gt=0, lt=math.pi / 2)] = Field(None, description="Slip angle at which the lateral force saturates at mu*Fz (linear tire).")
    cornering_stiffness: Optional[Q("cornering_stiffness", gt=0, le=1e7)] = Field(None, description="Cornering stiffness per tire (linear tire; alternative to `alpha_max`).")
    friction_scale: Q("dimensionless", gt=0, le=2) = Field(1.0, description="Multiplier on the road mu for this tire.")
    tmeasy: Optional[Tmeasy] = Field(None, description="TMeasy parameters (required with `model: tmeasy`).")

    @model_validator(mode="after")
    def _one(self):
        errors = []
        if self.alpha_max is not None and self.cornering_stiffness is not None:
            errors.append((("cornering_stiffness",), "give either `alpha_max` or `cornering_stiffness`, not both", None))
        if self.model == "tmeasy":
            if self.tmeasy is None:
                errors.append((("tmeasy",), "required with `model: tmeasy`", None))
            for name in ("alpha_max", "cornering_stiffness"):
                if getattr(self, name) is not None:
                    errors.append(((name,), "belongs to the linear tire, not to `model: tmeasy`", None))
        elif self.tmeasy is not None:
            errors.append((("tmeasy",), "is only used with `model: tmeasy`", None))
        if errors:
            raise _errors(errors, "Tire")
        return self


class SteeringMap(_Model):
    """A steering-wheel to road-wheel table, piecewise linear, held at its end values outside
    its range; it replaces `steer_ratio` for `inputs.steering_wheel`."""

    steering_wheel: list[Q("angle", ge=-6 * math.pi, le=6 * math.pi)] = Field(min_length=2, description="Steering-wheel angles, strictly increasing.")
    road_wheel: list[Q("angle", ge=-1, le=1)] = Field(min_length=2, description="Road-wheel angle (the bicycle-model angle before the Ackermann geometry) at each steering-wheel angle.")

    @model_validator(mode="after")
    def _table(self):
        errors = []
        if len(self.road_wheel) != len(self.steering_wheel):
            errors.append((("road_wheel",), f"must have as many entries as `steering_wheel` ({len(self.steering_wheel)}), got {len(self.road_wheel)}", None))
        for i in range(1, len(self.steering_wheel)):
            if not self.steering_wheel[i] > self.steering_wheel[i - 1]:
                errors.append((("steering_wheel", i), f"must be strictly increasing, got {format_number(self.steering_wheel[i])} rad after {format_number(self.steering_wheel[i - 1])} rad", None))
                break
        if errors:
            raise _errors(errors, "SteeringMap")
        return self


class Steering(_Model):
    """Steering geometry of the front wheels (`crates/crashrecon-core/src/steering.rs`)."""

    ackermann: Q("dimensionless", ge=0, le=1) = Field(
        0.0, description="Ackermann share: 0 (parallel steer: both front wheels at the road-wheel angle), 1 or \"100 %\" (full Ackermann: cot(outer) - cot(inner) = track_front / wheelbase, the low-speed turn centre on the rear-axle line), between: a linear blend."
    )
    map: Optional[SteeringMap] = Field(None, description="Non-linear steering-wheel to road-wheel table for `inputs.steering_wheel` (instead of `steer_ratio`).")


class Initial(_Model):
    """Initial state at t = 0 (world frame, ISO 8855: x forward, y left, yaw counter-clockwise)."""

    x: Coordinate = Field(description="CG position X.")
    y: Coordinate = Field(description="CG position Y.")
    heading: Q("angle", ge=-100 * math.pi, le=100 * math.pi) = Field(
        description="Heading: body x-axis from world +X, counter-clockwise. Write it with its unit (\"30 deg\", \"0.5 rad\"); a case file refuses a bare non-zero number."
    )
    speed: Q("speed", ge=0, le=100) = Field(0.0, description="CG speed.")
    course: Optional[Q("angle", ge=-100 * math.pi, le=100 * math.pi)] = Field(
        None, description="Direction of the CG velocity from world +X, counter-clockwise (default: the heading)."
    )
    yaw_rate: Q("angular_velocity", ge=-20, le=20) = Field(0.0, description="Yaw rate, counter-clockwise positive.")


def _merge_database(data: Any, info: ValidationInfo) -> Any:
    """Fill a vehicle's missing fields from its database record (``model: <id>``)."""
    if not isinstance(data, dict):
        return data
    model_id = data.get("model")
    db = (info.context or {}).get("vehicle_db")
    if not isinstance(model_id, str) or db is None or model_id not in db:
        return data
    try:
        record = db.get(model_id)
    except VehicleDatabaseError:
        return data  # reported by the `model` field validator
    merged = dict(record.case_values())
    merged.update(data)
    return merged


def _vehicle_json_schema(schema: dict[str, Any]) -> None:
    # with a database `model`, the record supplies the otherwise required fields
    required = [r for r in schema.get("required", []) if r != "initial"]
    schema["required"] = ["initial"]
    schema["if"] = {"not": {"required": ["model"]}}
    schema["then"] = {"required": required}


class Vehicle(_Model):
    """A vehicle: from the database (`model: <id>`, any field overrides the record) or fully
    specified. Body frame: x forward, y left, origin at the CG."""

    model_config = ConfigDict(extra="forbid", validate_default=False, json_schema_extra=_vehicle_json_schema)

    model: Optional[str] = Field(None, description="Vehicle database id (`crashrecon vehicles list`); its values fill every field not given here.")
    name: Optional[str] = Field(None, description="Display name, also usable in references (default: the database name, else V1, V2, …).")
    mass: Q("mass", gt=0, le=2e5) = Field(description="Total mass (with occupants and cargo).")
    yaw_inertia: Optional[Q("inertia", gt=0, le=1e8)] = Field(None, description="Yaw moment of inertia about the CG (default: estimated by the engine as m*a*b).")
    cg_to_front_axle: Q("length", gt=0, le=50) = Field(description="Longitudinal distance CG to front axle (a).")
    wheelbase: Q("length", gt=0, le=50) = Field(description="Wheelbase L = a + b.")
    track_front: Q("length", gt=0, le=10) = Field(description="Front track width.")
    track_rear: Q("length", gt=0, le=10) = Field(description="Rear track width.")
    cg_height: Q("length", gt=0, le=5) = Field(0.55, description="CG height above the road.")
    length: Optional[Q("length", gt=0, le=100)] = Field(None, description="Overall length (rectangular outline). Required unless `outline` is given.")
    width: Optional[Q("length", gt=0, le=10)] = Field(None, description="Overall width (rectangular outline). Required unless `outline` is given.")
    front_overhang: Optional[Q("length", gt=0, le=50)] = Field(None, description="Front bumper to front axle (rectangular outline). Required unless `outline` is given.")
    outline: Optional[Annotated[list[Point], Field(min_length=3)]] = Field(
        None, description="Convex body outline as [x, y] points in the body frame (replaces the rectangle from length, width and front_overhang)."
    )
    alpha_max: Optional[Q("angle", gt=0, lt=math.pi / 2)] = Field(None, description="Tire saturation slip angle for every tire that sets neither `alpha_max` nor `cornering_stiffness` (default: engine default, 10 deg).")
    cornering_stiffness: Optional[Q("cornering_stiffness", gt=0, le=1e7)] = Field(None, description="Cornering stiffness per tire for every tire that sets neither (alternative to `alpha_max`).")
    tires: Optional[list[Tire]] = Field(None, description="One entry for all four wheels, two (front axle, rear axle), or four (FL, FR, RL, RR).")
    rolling_resistance: Q("dimensionless", ge=0, le=0.5) = Field(0.01, description="Rolling-resistance coefficient f_r (force f_r*Fz on rolling wheels).")
    roll_moment_front_share: Optional[Q("dimensionless", ge=0, le=1)] = Field(None, description="Share of the roll moment carried by the front axle (default: static front axle load share b/L).")
    driven_axle: Literal["front", "rear", "all"] = Field("rear", description="Axle the drive force acts on.")
    steer_ratio: Optional[Q("dimensionless", gt=0, le=100)] = Field(None, description="Steering ratio (steering-wheel angle / road-wheel angle); needed by `inputs.steering_wheel` unless `steering.map` is given.")
    steering: Steering = Field(default_factory=Steering, description="Steering geometry: Ackermann share and steering-wheel table.")
    brake_model: Literal["braking_priority", "lateral_priority"] = Field(
        "braking_priority",
        description="How a braked wheel without ABS shares the friction circle: `braking_priority` (the brake force has priority, the lateral force yields; the wheel locks only at brake factor 1) or `lateral_priority` (the wheel locks as soon as the brake demand exceeds what the lateral force leaves; see docs/conventions.md).",
    )
    abs_min_fraction: Q("dimensionless", ge=0, le=1) = Field(0.1, description="Fraction of the brake demand ABS always keeps.")
    crush_stiffness: Optional[Q("dimensionless", gt=0, le=1e9)] = Field(None, description="Relative crush stiffness used to split dissipated energy between the vehicles (default: proportional to mass).")
    initial: Initial = Field(description="Initial pose and velocity.")
    inputs: Inputs = Field(default_factory=Inputs, description="Driver inputs.")
    dynamics: Literal["planar", "3d"] = Field("planar", description="Vehicle model: `planar` (the 4-wheel model in the road plane with quasi-static loads, the default) or `3d` (a 6-DOF body on four suspension corners on the `terrain`, with roll, pitch, wheel lift and rollover; docs/vehicle-3d.md).")
    body3d: Optional[Body3d] = Field(None, description="Parameters of the 3D model (with `dynamics: 3d`; every value has an estimate).")

    _merge = model_validator(mode="before")(_merge_database)

    @field_validator("model")
    @classmethod
    def _known_model(cls, value: Optional[str], info: ValidationInfo) -> Optional[str]:
        db = (info.context or {}).get("vehicle_db")
        if value is None or db is None:
            return value
        try:
            db.get(value)
        except VehicleDatabaseError as exc:
            raise _fail(str(exc)) from None
        return value

    @model_validator(mode="after")
    def _consistent(self):
        errors = []
        if self.cg_to_front_axle >= self.wheelbase:
            errors.append((("cg_to_front_axle",), f"must be < wheelbase ({format_number(self.wheelbase)} m), got {format_number(self.cg_to_front_axle)} m", self.cg_to_front_axle))
        if self.outline is None:
            for name in ("length", "width", "front_overhang"):
                if getattr(self, name) is None:
                    hint = "" if self.model else " or a database `model`"
                    errors.append(((name,), f"required: give it (or an `outline` polygon{hint})", None))
            if self.length is not None and self.front_overhang is not None:
                if self.front_overhang + self.wheelbase >= self.length:
                    errors.append((("length",), f"must be > front_overhang + wheelbase ({format_number(self.front_overhang + self.wheelbase)} m), got {format_number(self.length)} m", self.length))
        if self.tires is not None and len(self.tires) not in (1, 2, 4):
            errors.append((("tires",), f"must have 1 entry (all wheels), 2 (front axle, rear axle) or 4 (FL, FR, RL, RR), got {len(self.tires)}", None))
        if self.inputs.steering_wheel is not None and self.steer_ratio is None and self.steering.map is None:
            errors.append((("inputs", "steering_wheel"), "needs the vehicle's `steer_ratio` (or a `steering.map`)", None))
        if self.steering.map is not None and self.steer_ratio is not None:
            errors.append((("steering", "map"), "give either `steer_ratio` or `steering.map`, not both", None))
        if self.body3d is not None and self.dynamics != "3d":
            errors.append((("body3d",), "is only used with `dynamics: 3d`", None))
        if errors:
            raise _errors(errors, "Vehicle")
        return self

    @classmethod
    def _raw_problems(cls, data: dict, info: ValidationInfo) -> list[tuple[tuple, str, Any]]:
        data = _merge_database(data, info)
        errors: list[tuple[tuple, str, Any]] = []
        if data.get("outline") is None:
            for name in ("length", "width", "front_overhang"):
                if data.get(name) is None:
                    hint = "" if data.get("model") else " or a database `model`"
                    errors.append(((name,), f"required: give it (or an `outline` polygon{hint})", None))
        inputs = data.get("inputs")
        steering = data.get("steering")
        has_map = isinstance(steering, dict) and steering.get("map") is not None
        if isinstance(inputs, dict) and inputs.get("steering_wheel") is not None and data.get("steer_ratio") is None and not has_map:
            errors.append((("inputs", "steering_wheel"), "needs the vehicle's `steer_ratio` (or a `steering.map`)", None))
        return errors

    def rectangle(self) -> tuple[float, float, float] | None:
        """(length, width, front_overhang) when the outline is a rectangle."""
        if self.outline is not None:
            return None
        return (self.length, self.width, self.front_overhang)  # type: ignore[return-value]


# --------------------------------------------------------------------------------------
# surroundings, impacts, options
# --------------------------------------------------------------------------------------


class Obstacle(_Model):
    """A fixed object of infinite mass (wall, pole): convex polygon in the world frame."""

    name: Optional[str] = Field(None, description="Display name, also usable in references.")
    polygon: WorldPolygon = Field(description="Convex polygon, [x, y] points in the world frame.")


class FrictionZone(_Model):
    """A road area with its own friction coefficient; where zones overlap, the later wins."""

    name: Optional[str] = Field(None, description="Display name.")
    polygon: WorldPolygon = Field(description="Simple polygon, [x, y] points in the world frame.")
    mu: Q("dimensionless", gt=0, le=2) = Field(description="Tire-road friction coefficient inside the zone.")


class Grade(_Model):
    """A uniform road grade: `angle` (inclination) or `slope` (rise over run, e.g. "4 %"),
    and the direction of steepest descent."""

    angle: Optional[Q("angle", gt=-math.pi / 4, lt=math.pi / 4)] = Field(None, description="Inclination of the road plane.")
    slope: Optional[Q("dimensionless", gt=-1, lt=1)] = Field(None, description="Rise over run (\"4 %\" = 0.04); alternative to `angle`.")
    downhill_direction: Q("angle", ge=-100 * math.pi, le=100 * math.pi) = Field(description="Direction of steepest descent (downhill) from world +X, counter-clockwise.")

    @model_validator(mode="after")
    def _one(self):
        if (self.angle is None) == (self.slope is None):
            raise _errors([(("angle",), "give exactly one of `angle` or `slope`", None)], "Grade")
        return self

    def inclination(self) -> float:
        """The grade as an angle, rad."""
        return self.angle if self.angle is not None else math.atan(self.slope)  # type: ignore[arg-type]


class Road(_Model):
    """The road surface."""

    mu: Q("dimensionless", gt=0, le=2) = Field(0.8, description="Base tire-road friction coefficient.")
    friction_zones: list[FrictionZone] = Field(default_factory=list, description="Areas with their own mu.")
    grade: Optional[Grade] = Field(None, description="Uniform grade (default: level).")


class Partner(_Model):
    """The other body of an impact: exactly one of `vehicle` or `obstacle`."""

    vehicle: Optional[Ref] = Field(None, description="Vehicle index (from 0) or name.")
    obstacle: Optional[Ref] = Field(None, description="Obstacle index (from 0) or name.")

    @model_validator(mode="after")
    def _one(self):
        if (self.vehicle is None) == (self.obstacle is None):
            raise _errors([((), "give exactly one of `vehicle` or `obstacle`", None)], "Partner")
        return self


_FRICTION_DOC = ("Inter-body friction mu (impulse ratio limit |T| <= mu N of the Kudlich-Slibar impulse; up to 5 as in "
                 "the core: Brach's fitted impulse ratios reach 2-3.1 in small-overlap crashes, SAE 2014-01-0469).")
_IMPULSE_RATIO_DOC = ("Brach's impulse ratio as a fraction of its critical value mu0 (0 ... 1): 1 ends the tangential "
                      "relative velocity at the impulse point at zero (a full impact), below 1 the bodies still slide past "
                      "each other (a sideswipe; Brach, Brach & Pongetti, SAE 2014-01-0469: 0.72-0.96 in small-overlap "
                      "sideswipes). When given, the impulse follows Brach's planar impact mechanics and `friction` is "
                      "not used.")


#: The crush stiffness model's limits and defaults, the core's ``stiffness::DEFAULT_STATIONS``,
#: ``MAX_STATIONS``, ``DEFAULT_SUBSTEP_S``, ``MIN_SUBSTEP_S``, ``MAX_SUBSTEP_S`` (a test checks
#: they agree with ``crashrecon._core``; the schema must load without the compiled core).
STIFFNESS_DEFAULT_STATIONS = 6
STIFFNESS_MAX_STATIONS = 50
STIFFNESS_DEFAULT_SUBSTEP_S = 1e-4
STIFFNESS_MIN_SUBSTEP_S = 5e-7
STIFFNESS_MAX_SUBSTEP_S = 0.01


class CrushFace(_Model):
    """CRASH3 linear crush stiffness of one struck face: force per unit width A + B C for
    crush C (McHenry's CRASH3; e.g. RICSAC App. D category values: A 624 N/cm, B 23 N/cm^2)."""

    a: Q("crush_stiffness_a", ge=0, le=1e8) = Field(description="A: force per unit width at zero crush.")
    b: Q("crush_stiffness_b", gt=0, le=1e10) = Field(description="B: force per unit width per unit crush.")


class ImpactStiffness(_Model):
    """Parameters of the crush stiffness impact model (`model: stiffness`): the faces act over
    `width`, centred at the impact point along the contact plane, in `stations` strips; the
    contact is integrated with `substep` (the bodies' positions held, velocities changing)
    until every strip has unloaded; the unloading slope returns epsilon^2 of each strip's
    absorbed energy (docs/methods.md §1.5)."""

    width: Q("length", gt=0, le=10) = Field(description="Damage width over which the faces act.")
    stations: StrictInt = Field(STIFFNESS_DEFAULT_STATIONS, ge=1, le=STIFFNESS_MAX_STATIONS,
                                description="Strips across the width (6: the C1-C6 crush profile).")
    substep: Q("time", ge=STIFFNESS_MIN_SUBSTEP_S, le=STIFFNESS_MAX_SUBSTEP_S) = Field(
        STIFFNESS_DEFAULT_SUBSTEP_S, description="Integration sub-step through the contact.")
    faces: list[CrushFace] = Field(min_length=1, max_length=2, description="A, B of body 1's struck face and, for a vehicle partner, of body 2's (an obstacle is rigid).")


class Impact(_Model):
    """An explicitly placed impact: the Kudlich-Slibar impulse, or Brach's impulse ratio, at one
    point; or (`model: stiffness`) CRASH3 crush stiffness integrated through the contact."""

    vehicle: Ref = Field(description="Body 1: vehicle index (from 0) or name.")
    partner: Partner = Field(description="Body 2: `{vehicle: …}` or `{obstacle: …}`.")
    time: Q("time", ge=0, le=600) = Field(0.0, description="Time of the impulse exchange.")
    point: CoordinatePoint = Field(description="Impulse point [x, y], world frame at `time`.")
    plane_angle: Q("angle", ge=-100 * math.pi, le=100 * math.pi) = Field(description="Direction of the contact plane (its tangent) from world +X; the normal is oriented towards body 1.")
    restitution: Fraction = Field(0.1, description="Coefficient of restitution epsilon (0 … 1).")
    friction: Q("dimensionless", ge=0, le=5) = Field(0.5, description=_FRICTION_DOC)
    impulse_ratio: Optional[Q("dimensionless", ge=0, le=1)] = Field(None, description=_IMPULSE_RATIO_DOC)
    model: Literal["kudlich_slibar", "stiffness"] = Field(
        "kudlich_slibar",
        description="Impact model: the instantaneous impulse (`kudlich_slibar`; with `impulse_ratio`, Brach's law) or "
                    "CRASH3 crush stiffness integrated through the contact (`stiffness`, needs `stiffness`; yields the "
                    "force pulse, delta-v over time, the contact duration and the residual crush profile).")
    stiffness: Optional[ImpactStiffness] = Field(None, description="Crush stiffness parameters (with `model: stiffness`).")

    @model_validator(mode="after")
    def _model_parameters(self):
        errors = []
        if self.model == "stiffness":
            if self.stiffness is None:
                errors.append((("stiffness",), "required with `model: stiffness`", None))
            else:
                want = 1 if self.partner.obstacle is not None else 2
                if len(self.stiffness.faces) != want:
                    what = "an obstacle partner (body 1's face only; the obstacle is rigid)" if want == 1 else \
                        "a vehicle partner (body 1's face, then body 2's)"
                    errors.append((("stiffness", "faces"), f"needs {want} entr{'y' if want == 1 else 'ies'} for {what}, "
                                                           f"got {len(self.stiffness.faces)}",
                                   len(self.stiffness.faces)))
            if self.impulse_ratio is not None:
                errors.append((("impulse_ratio",), "belongs to the impulse model, not to `model: stiffness`", None))
        elif self.stiffness is not None:
            errors.append((("stiffness",), "is only used with `model: stiffness`", None))
        if errors:
            raise _errors(errors, "Impact")
        return self


class Contact(_Model):
    """Automatic contact detection between outlines (impacts found while simulating)."""

    enabled: StrictBool = Field(True, description="Check outlines for overlap every step.")
    penetration_time: Q("time", ge=0, le=1) = Field(0.05, description="Time from first contact to the impulse exchange (PC-Crash: 45-60 ms).")
    restitution: Fraction = Field(0.1, description="Epsilon used for detected impacts.")
    friction: Q("dimensionless", ge=0, le=5) = Field(0.5, description="Inter-body mu used for detected impacts (up to 5, see `impacts[].friction`).")
    impulse_ratio: Optional[Q("dimensionless", ge=0, le=1)] = Field(
        None, description="Brach's impulse ratio mu/mu0 used for detected impacts instead of `friction` (see `impacts[].impulse_ratio`).")
    point_offset: Point = Field((0.0, 0.0), description="Offset [x, y] added to the default impulse point (the overlap centroid; against an obstacle's face, projected onto it), world frame.")
    plane_angle: Optional[Q("angle", ge=-100 * math.pi, le=100 * math.pi)] = Field(None, description="Fixed contact-plane angle (world) instead of the struck face (the edge of either outline along which they overlap least at first contact).")
    sustained: Literal["per_step", "secondary_impulses"] = Field(
        "per_step",
        description="How contact that persists after an impulse is resolved: every step by plastic impulses inside the "
                    "friction cone at up to two points of the struck face, reported per contact (`per_step`), or by a "
                    "secondary impulse event every penetration time while the bodies approach (`secondary_impulses`, "
                    "PC-Crash's procedure).")
    secondary_point: Literal["centroid", "fastest_approach"] = Field(
        "centroid",
        description="With `sustained: secondary_impulses`: where a secondary impulse acts while the outlines still overlap "
                    "after an impulse: the default impulse point (overlap centroid on the struck face) "
                    "while it approaches (PC-Crash's rule), or the point of the overlap that approaches fastest, again until "
                    "none approaches (a car swinging flat against a wall or another car is stopped at its leading corner).")


#: Most integration steps of one run (t_max / dt), the core's ``MAX_STEPS``.
MAX_STEPS = 1e7

#: Most recorded samples of one run (t_max / max(record_interval, dt)), the core's
#: ``MAX_RECORDED_SAMPLES``.
MAX_RECORDED_SAMPLES = 1e6


class Simulation(_Model):
    """Integration and stopping options. A run's work is bounded: at most 1e7 steps
    (t_max / dt) and, when recording, at most 1e6 recorded samples (t_max / max(record_interval, dt))."""

    dt: Q("time", ge=1e-5, le=0.1) = Field(0.002, description="Time step (t_max / dt at most 1e7 steps).")
    t_max: Q("time", gt=0, le=600) = Field(20.0, description="Maximum simulated time.")
    record_interval: Q("time", ge=0, le=10) = Field(0.01, description="Recording interval of the time histories (0, or any interval up to dt: every step); "
                                                                      "t_max / max(record_interval, dt) at most 1e6 samples.")
    rest_speed: Q("speed", gt=0, le=5) = Field(0.02, description="A vehicle is at rest below this CG speed …")
    rest_yaw_rate: Q("angular_velocity", gt=0, le=5) = Field(0.01, description="… and this yaw rate.")
    record: StrictBool = Field(True, description="Record time histories.")

    @model_validator(mode="after")
    def _size(self):
        errors = []
        if self.t_max / self.dt > MAX_STEPS:
            errors.append((("dt",), f"too small for t_max = {format_number(self.t_max)} s: {format_number(self.t_max / self.dt)} steps (at most 1e7)", self.dt))
        elif self.record and self.t_max / max(self.record_interval, self.dt) > MAX_RECORDED_SAMPLES:
            errors.append((("record_interval",), f"records too many samples for t_max = {format_number(self.t_max)} s: "
                                                 f"{format_number(self.t_max / max(self.record_interval, self.dt))} (at most 1e6)", self.record_interval))
        if errors:
            raise _errors(errors, "Simulation")
        return self


# --------------------------------------------------------------------------------------
# evidence
# --------------------------------------------------------------------------------------


class PoseTolerance(_Model):
    """Tolerances of a measured position and heading."""

    position: Q("length", gt=0) = Field(0.5, description="Radius within which the simulated CG position counts as matching.")
    heading: Q("angle", gt=0, le=math.pi) = Field(math.radians(5.0), description="Heading difference that counts as matching.")


class ImpactPointEvidence(_Model):
    """A point of impact (POI) found on the road (gouges, debris)."""

    label: Optional[str] = Field(None, description="What the evidence is.")
    impact: int = Field(0, ge=0, description="Which simulated impact (index in time order, from 0) it locates.")
    position: CoordinatePoint = Field(description="Measured point [x, y], world frame.")
    tolerance: Q("length", gt=0) = Field(0.5, description="Radius within which the simulated impulse point counts as matching.")


class RestEvidence(_Model):
    """Where a vehicle came to rest, and its heading there."""

    label: Optional[str] = Field(None, description="What the evidence is.")
    vehicle: Ref = Field(description="Vehicle index (from 0) or name.")
    position: CoordinatePoint = Field(description="Measured CG rest position [x, y].")
    heading: Optional[Q("angle", ge=-100 * math.pi, le=100 * math.pi)] = Field(None, description="Measured rest heading (compared modulo 360 deg).")
    tolerance: PoseTolerance = Field(default_factory=PoseTolerance, description="Tolerances (default 0.5 m, 5 deg).")


class PositionEvidence(_Model):
    """An intermediate position the vehicle passed through (at a known time, or anywhere on
    its path when `time` is not given)."""

    label: Optional[str] = Field(None, description="What the evidence is.")
    vehicle: Ref = Field(description="Vehicle index (from 0) or name.")
    position: CoordinatePoint = Field(description="Measured CG position [x, y].")
    heading: Optional[Q("angle", ge=-100 * math.pi, le=100 * math.pi)] = Field(None, description="Measured heading there (optional).")
    time: Optional[Q("time", ge=0, le=600)] = Field(None, description="Time of the position (default: the closest point of the simulated path).")
    tolerance: PoseTolerance = Field(default_factory=PoseTolerance, description="Tolerances (default 0.5 m, 5 deg).")


class TireMarkEvidence(_Model):
    """A tire mark as a polyline, left by one wheel (or any wheel when `wheel` is not given)."""

    label: Optional[str] = Field(None, description="What the evidence is.")
    vehicle: Ref = Field(description="Vehicle index (from 0) or name.")
    wheel: Optional[Literal["fl", "fr", "rl", "rr"]] = Field(None, description="Wheel that left the mark (default: the best-matching wheel).")
    points: Annotated[list[CoordinatePoint], Field(min_length=2)] = Field(description="Polyline [x, y] points along the mark, world frame.")
    tolerance: Q("length", gt=0) = Field(0.3, description="Largest distance of any mark point from the simulated wheel path that counts as matching.")


class SpeedEvidence(_Model):
    """A measured speed (EDR, video): at a time, or just before an impact."""

    label: Optional[str] = Field(None, description="What the evidence is.")
    vehicle: Ref = Field(description="Vehicle index (from 0) or name.")
    speed: Q("speed", ge=0, le=100) = Field(description="Measured CG speed.")
    time: Optional[Q("time", ge=0, le=600)] = Field(None, description="Time of the measurement.")
    impact: Optional[int] = Field(None, ge=0, description="Or: the speed just before this simulated impact (index from 0).")
    tolerance: Q("speed", gt=0) = Field(1.0, description="Tolerance of the measurement.")

    @model_validator(mode="after")
    def _one(self):
        if (self.time is None) == (self.impact is None):
            raise _errors([(("time",), "give exactly one of `time` or `impact`", None)], "SpeedEvidence")
        return self


class DeltaVEvidence(_Model):
    """A measured or estimated delta-v (EDR, crush analysis) of one vehicle in one impact."""

    label: Optional[str] = Field(None, description="What the evidence is.")
    vehicle: Ref = Field(description="Vehicle index (from 0) or name.")
    impact: int = Field(0, ge=0, description="Simulated impact (index in time order, from 0).")
    delta_v: Q("speed", ge=0, le=100) = Field(description="Magnitude of the CG velocity change.")
    tolerance: Q("speed", gt=0) = Field(1.0, description="Tolerance.")


class EnergyEvidence(_Model):
    """An estimated deformation energy of one impact (crush analysis, e.g. CRASH3 from the
    crush profiles: :mod:`crashrecon.crush`), compared with the kinetic energy the simulated
    impulse dissipates; with ``vehicle``, with that vehicle's share (the engine splits the
    dissipated energy as between two springs, ``crush_stiffness``)."""

    label: Optional[str] = Field(None, description="What the evidence is.")
    vehicle: Optional[Ref] = Field(None, description="Vehicle index (from 0) or name; none: the whole impact (both vehicles).")
    impact: int = Field(0, ge=0, description="Simulated impact (index in time order, from 0).")
    energy: Q("energy", ge=0, le=1e8) = Field(description="Deformation energy.")
    tolerance: Q("energy", gt=0) = Field(description="Tolerance.")


class Evidence(_Model):
    """What was found at the scene, each item with its tolerance. `simulate` compares the
    result with it; `reconstruct` fits the free parameters to it."""

    impact_points: list[ImpactPointEvidence] = Field(default_factory=list, description="Points of impact.")
    rest: list[RestEvidence] = Field(default_factory=list, description="Rest positions and headings.")
    positions: list[PositionEvidence] = Field(default_factory=list, description="Intermediate positions.")
    tire_marks: list[TireMarkEvidence] = Field(default_factory=list, description="Tire-mark polylines.")
    speeds: list[SpeedEvidence] = Field(default_factory=list, description="Measured speeds.")
    delta_v: list[DeltaVEvidence] = Field(default_factory=list, description="Measured delta-v.")
    energy: list[EnergyEvidence] = Field(default_factory=list, description="Deformation energy of an impact (crush analysis).")


# --------------------------------------------------------------------------------------
# free and uncertain parameters
# --------------------------------------------------------------------------------------


class Distribution(_Model):
    """A probability distribution of a parameter, in the parameter's unit.
    `normal`: mean, sd; `uniform`: low, high; `triangular`: low, mode, high;
    `truncated_normal`: mean, sd, low, high."""

    distribution: Literal["normal", "uniform", "triangular", "truncated_normal"] = Field(description="Family.")
    mean: Optional[RawValue] = Field(None, description="Mean (normal, truncated_normal).")
    sd: Optional[RawValue] = Field(None, description="Standard deviation (normal, truncated_normal).")
    low: Optional[RawValue] = Field(None, description="Lower end (uniform, triangular, truncated_normal).")
    high: Optional[RawValue] = Field(None, description="Upper end (uniform, triangular, truncated_normal).")
    mode: Optional[RawValue] = Field(None, description="Mode (triangular).")

    @model_validator(mode="after")
    def _fields(self):
        needed = {
            "normal": ("mean", "sd"),
            "uniform": ("low", "high"),
            "triangular": ("low", "mode", "high"),
            "truncated_normal": ("mean", "sd", "low", "high"),
        }[self.distribution]
        errors = []
        for name in ("mean", "sd", "low", "high", "mode"):
            given = getattr(self, name) is not None
            if name in needed and not given:
                errors.append(((name,), f"required for a {self.distribution} distribution", None))
            elif name not in needed and given:
                errors.append(((name,), f"not used by a {self.distribution} distribution (it takes {', '.join(needed)})", getattr(self, name)))
        if errors:
            raise _errors(errors, "Distribution")
        return self


class FreeParameter(_Model):
    """An unknown for reconstruction: a parameter path in case-file terms
    (`vehicles[0].initial.speed`, `impacts[0].restitution`, `road.mu`) with bounds and/or a
    prior, in that parameter's unit."""

    path: str = Field(description="Parameter path in case-file terms, e.g. `vehicles[0].initial.speed`.")
    label: Optional[str] = Field(None, description="Display name.")
    bounds: Optional[Annotated[list[RawValue], Field(min_length=2, max_length=2)]] = Field(None, description="[low, high] search range.")
    prior: Optional[Distribution] = Field(None, description="Prior distribution.")
    start: Optional[RawValue] = Field(None, description="Starting value (default: the value in the case).")

    @model_validator(mode="after")
    def _something(self):
        if self.bounds is None and self.prior is None:
            raise _errors([(("bounds",), "give `bounds`, a `prior`, or both", None)], "FreeParameter")
        return self


class UncertainParameter(_Model):
    """A known input with an uncertainty, for Monte Carlo studies: a parameter path and the
    distribution of its value."""

    path: str = Field(description="Parameter path in case-file terms.")
    label: Optional[str] = Field(None, description="Display name.")
    distribution: Distribution = Field(description="Distribution of the value.")



# --------------------------------------------------------------------------------------
# underlay (display only)
# --------------------------------------------------------------------------------------

_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")


def _check_image_path(raw: Any) -> Any:
    if not isinstance(raw, str) or not raw.strip():
        raise _fail(f"must be the path of a PNG or JPEG image relative to the case file, got {describe_value(raw, 'dimensionless')}")
    if "\x00" in raw or "\\" in raw:
        raise _fail("must not contain NUL or backslash characters (write folders with `/`)")
    if raw.startswith("/") or (len(raw) > 1 and raw[1] == ":") or "://" in raw:
        raise _fail(f"must be relative to the case file (no absolute path or URL), got '{raw}'")
    if not raw.lower().endswith(_IMAGE_SUFFIXES):
        raise _fail(f"must name a .png, .jpg or .jpeg image, got '{raw}'")
    return raw


def _check_pixel_pair(raw: Any) -> Any:
    ok = isinstance(raw, (list, tuple)) and len(raw) == 2 and all(
        isinstance(p, (list, tuple)) and len(p) == 2 and all(
            isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) and -1e6 <= c <= 1e6 for c in p)
        for p in raw)
    if not ok:
        raise _fail(f"must be two image points [[x1, y1], [x2, y2]] in pixels, got {describe_value(raw, 'dimensionless')}")
    if raw[0][0] == raw[1][0] and raw[0][1] == raw[1][1]:
        raise _fail("the two points must differ")
    return [[float(c) for c in p] for p in raw]


ImagePath = Annotated[str, BeforeValidator(_check_image_path), WithJsonSchema({"type": "string", "pattern": "(?i)\\.(png|jpe?g)$"})]
PixelPair = Annotated[
    tuple[tuple[float, float], tuple[float, float]],
    BeforeValidator(_check_pixel_pair),
    WithJsonSchema({"type": "array", "minItems": 2, "maxItems": 2,
                    "items": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"}}}),
]


class ScalePoints(_Model):
    """Two-point scale of an underlay: two points of the image (pixels from its top-left
    corner, x right, y down) and their distance on the ground."""

    pixels: PixelPair = Field(description="The two image points [[x1, y1], [x2, y2]], pixels.")
    distance: Q("length", gt=0, le=1e6) = Field(description="Their distance on the ground.")

    def metres_per_pixel(self) -> float:
        """The scale they give, m per image pixel."""
        (x1, y1), (x2, y2) = self.pixels
        return self.distance / math.hypot(x2 - x1, y2 - y1)


class Underlay(_Model):
    """A scene diagram or aerial photo drawn under the scene (display only: the simulation
    ignores it). Scaled by `scale` (metres per image pixel) or by `scale_points`, rotated
    about its centre, its centre placed at `offset`."""

    image: ImagePath = Field(description="PNG or JPEG image, path relative to the case file (`../underlays/scene.png`).")
    scale: Optional[Q("length", gt=0, le=1000)] = Field(None, description="Ground length of one image pixel: metres per pixel (`0.0125`, `12.5 mm`). Give this or `scale_points`.")
    scale_points: Optional[ScalePoints] = Field(None, description="Or: two image points and their distance on the ground.")
    offset: CoordinatePoint = Field((0.0, 0.0), description="World position [x, y] of the image centre.")
    rotation: Q("angle", ge=-100 * math.pi, le=100 * math.pi) = Field(0.0, description="Rotation of the image about its centre, counter-clockwise from its pixel rows along world +X.")
    opacity: Fraction = Field(0.5, description="Opacity, 0 (invisible) … 1 (opaque).")

    @model_validator(mode="after")
    def _one_scale(self):
        if (self.scale is None) == (self.scale_points is None):
            raise _errors([(("scale",), "give exactly one of `scale` (metres per pixel) or `scale_points`", None)], "Underlay")
        return self

    def metres_per_pixel(self) -> float:
        """The scale, m per image pixel, from `scale` or `scale_points`."""
        return float(self.scale) if self.scale is not None else self.scale_points.metres_per_pixel()  # type: ignore[union-attr]


# --------------------------------------------------------------------------------------
# event data recorders and avoidance analysis
# --------------------------------------------------------------------------------------


def _check_edr_path(raw: Any) -> Any:
    check_relative_path(raw, "an EDR record (.csv)")
    if not raw.lower().endswith(".csv"):
        raise _fail(f"must name a .csv EDR record (format crashrecon-edr/1, docs/edr.md), got '{raw}'")
    return raw


EdrPath = Annotated[str, BeforeValidator(_check_edr_path), WithJsonSchema({"type": "string", "pattern": "(?i)\\.csv$"})]

#: What an EDR record can be evidence of (docs/edr.md).
EDR_USES = ("speed", "brake", "delta_v")


class EdrEvidence(_Model):
    """An event data recorder record of one vehicle, used as evidence (docs/edr.md): its
    pre-crash speeds at their times relative to the trigger, the brake-switch onset and
    the peak (or a given time's) Δv of the crash pulse. Give the record as `file` (format
    `crashrecon-edr/1`) or inline as `record` (the same header keys, each table as
    `pre_crash.table` / `crash_pulse.table`: column header → list of values).

    The trigger (t = 0 of the record) is the impulse of the vehicle's first simulated
    impact, or of `impact`. The record's times are shifted by one common offset, free
    within ±(`pre_crash.time_uncertainty` + `trigger_uncertainty`): the fit takes the best
    offset in that window, the posterior averages over it (uniform)."""

    label: Optional[str] = Field(None, description="What the record is (reports).")
    vehicle: Ref = Field(description="Vehicle the recorder was in: index (from 0) or name.")
    file: Optional[EdrPath] = Field(None, description="EDR record (.csv, `crashrecon-edr/1`), path relative to the case file.")
    record: Optional[dict[str, Any]] = Field(None, description="Or: the record inline (read by `crashrecon.edr.parse_edr_data`).")
    impact: Optional[int] = Field(None, ge=0, description="Simulated impact (index in time order, from 0) whose impulse is the trigger (default: the vehicle's first impact).")
    trigger_uncertainty: Q("time", ge=0, le=1) = Field(0.0, description="± how far the recorder's trigger may lie from that impulse (algorithm enable at first contact precedes the model's impulse by about `contact.penetration_time`), beyond the record's own sample-time uncertainty.")
    use: Optional[Annotated[list[Literal["speed", "brake", "delta_v"]], Field(min_length=1)]] = Field(
        None, description="Evidence taken from the record: `speed` (pre-crash speeds), `brake` (brake-switch onset), `delta_v` (crash pulse); default: each the record holds.")
    delta_v_time: Optional[Q("time", ge=0, le=0.3)] = Field(None, description="Compare the recorded resultant Δv at this time after the trigger (default: its peak) with the simulated Δv of the impact (the model's impulse is instantaneous: the whole Δv).")
    braking_slip: Fraction = Field(0.1, description="With `error_sources.wheel_slip` and the brake or ABS on at a sample, the recorded speed may read up to this fraction low (wheel slip) without penalty: a one-sided tolerance. The direction is measured (Reust, SAE 2004-01-1199, and Reust & Morgan, Collision 1(1), 2006: the recorded speed under-reads during hard and ABS braking); the 10 % default is an assumption, not a sourced figure: set it from tests of the recorder.")
    before_start: Literal["skip", "initial_speed"] = Field("skip", description="Pre-crash samples before the simulation's start: `skip` them, or compare them with the initial speed (the vehicle drove at it before the case starts).")

    _record: Any = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _one_source(self):
        if (self.file is None) == (self.record is None):
            raise _errors([(("file",), "give exactly one of `file` (a .csv record) or `record` (inline)", None)], "EdrEvidence")
        return self

    @property
    def loaded(self) -> Any:
        """The validated :class:`crashrecon.edr.EdrRecord` (read when the case is loaded)."""
        return self._record

    def uses(self) -> list[str]:
        """The evidence kinds used: `use`, else each the loaded record holds."""
        if self.use is not None:
            return list(self.use)
        r = self._record
        pre = r.pre_crash.channels if r is not None and r.pre_crash is not None else {}
        held = {"speed": "speed" in pre, "brake": "service_brake" in pre,
                "delta_v": r is not None and r.crash_pulse is not None}
        return [u for u in EDR_USES if held[u]]


def _check_prt(raw: Any) -> Any:
    from .avoidance import PRT_PRESETS

    if isinstance(raw, str) and raw.strip() in PRT_PRESETS:
        return raw.strip()
    values = raw if isinstance(raw, (list, tuple)) else [raw]
    if not 1 <= len(values) <= 2:
        raise _fail(f"must be a preset ({', '.join(PRT_PRESETS)}), a time such as \"1.5 s\" or a range [low, high], got {describe_value(raw, 'time')}")
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float, str)):
            raise _fail(f"must be a preset ({', '.join(PRT_PRESETS)}), a time or a range [low, high], got {describe_value(raw, 'time')}")
        if isinstance(v, str) and not re.search(r"\d", v):
            raise _fail(f"must be a preset ({', '.join(PRT_PRESETS)}), a time such as \"1.5 s\" or a range [low, high], got '{v}'")
        try:
            t = to_si(v, "time")
        except UnitError as exc:
            raise _fail(str(exc)) from None
        if not 0 < t <= 10:
            raise _fail(f"reaction times must lie within 0 … 10 s, got {describe_value(v, 'time')}")
        out.append(t)
    if len(out) == 2 and not out[0] < out[1]:
        raise _fail(f"a range must be [low, high] with low < high, got {describe_value(raw, 'time')}")
    return out[0] if len(out) == 1 else out


PrtValue = Annotated[Any, BeforeValidator(_check_prt), WithJsonSchema({"anyOf": [
    {"type": "string"}, {"type": "number"}, {"type": "array", "minItems": 2, "maxItems": 2}]})]


class AvoidanceHazard(_Model):
    """When the hazard became perceptible to the assessed driver: exactly one of `point`,
    `time`, `distance` or `sight_line` (docs/avoidance.md)."""

    point: Optional[CoordinatePoint] = Field(None, description="Perceptible when the vehicle's CG passed closest to this point [x, y] (within 5 m of its path).")
    time: Optional[Q("time", ge=0, le=600)] = Field(None, description="Perceptible at this simulation time.")
    distance: Optional[Q("length", gt=0, le=1e4)] = Field(None, description="Perceptible this far before the impact position, along the path.")
    sight_line: Optional[Annotated[list[CoordinatePoint], Field(min_length=2, max_length=2)]] = Field(
        None, description="Perceptible when the other vehicle's CG crossed the segment between these two points [[x1, y1], [x2, y2]].")
    crossed_by: Optional[Ref] = Field(None, description="With `sight_line`: the vehicle that crosses it (default: the other one).")
    distance_tolerance: Q("length", ge=0, le=1e3) = Field(0.0, description="± uncertainty of the perception position (uniform in the Monte Carlo).")

    @model_validator(mode="after")
    def _one(self):
        given = [k for k in ("point", "time", "distance", "sight_line") if getattr(self, k) is not None]
        if len(given) != 1:
            raise _errors([((), "give exactly one of `point`, `time`, `distance` or `sight_line`"
                            + (f", got {', '.join(given)}" if given else ""), None)], "AvoidanceHazard")
        if self.sight_line is not None and tuple(self.sight_line[0]) == tuple(self.sight_line[1]):
            raise _errors([(("sight_line",), "the two points must differ", None)], "AvoidanceHazard")
        if self.crossed_by is not None and self.sight_line is None:
            raise _errors([(("crossed_by",), "applies only to a `sight_line`", None)], "AvoidanceHazard")
        return self

    def to_hazard(self, distance_tolerance: float | None = None) -> Any:
        """The :class:`crashrecon.avoidance.Hazard` (``distance_tolerance`` overrides)."""
        from .avoidance import Hazard

        tol = self.distance_tolerance if distance_tolerance is None else distance_tolerance
        if self.point is not None:
            return Hazard(point=(float(self.point[0]), float(self.point[1])), distance_tolerance=tol)
        if self.time is not None:
            return Hazard(time=float(self.time), distance_tolerance=tol)
        if self.distance is not None:
            return Hazard(distance=float(self.distance), distance_tolerance=tol)
        (x1, y1), (x2, y2) = self.sight_line  # type: ignore[misc]
        other = int(self.crossed_by) if self.crossed_by is not None else None
        return Hazard(sight_line=((float(x1), float(y1)), (float(x2), float(y2))), crossed_by=other, distance_tolerance=tol)


class Avoidance(_Model):
    """Time–distance and avoidance analysis (`crashrecon avoidance CASE`, docs/avoidance.md):
    the hazard and the counterfactual's options; the command's options override them."""

    vehicle: Ref = Field(0, description="Assessed vehicle: index (from 0) or name.")
    hazard: AvoidanceHazard = Field(description="When the hazard became perceptible.")
    speed_limit: Optional[Q("speed", gt=0, le=100)] = Field(None, description="Speed limit for the counterfactual at the limit (none: not assessed).")
    prt: PrtValue = Field("lerner-1993", description="Perception–reaction time: a preset (`lerner-1993`, `olson-sivak-1986`, `green-2000-expected`, `green-2000-unexpected`, `green-2000-surprise`), a time (`1.5 s`) or a uniform range [`1.0 s`, `2.0 s`].")
    friction: Optional[Annotated[list[Q("dimensionless", gt=0, le=2)], Field(min_length=1, max_length=2)]] = Field(
        None, description="Braking friction mu_b: [value] or a uniform range [low, high] (default: `road.mu`).")
    speed_sd: Q("speed", ge=0, le=20) = Field(0.0, description="Standard deviation of the speed at perception (Monte Carlo).")

    @model_validator(mode="after")
    def _friction_order(self):
        if self.friction is not None and len(self.friction) == 2 and not self.friction[0] <= self.friction[1]:
            raise _errors([(("friction",), f"a range must be [low, high] with low <= high, got {self.friction}", self.friction)], "Avoidance")
        return self

    def prt_model(self) -> Any:
        """The :class:`crashrecon.avoidance.PerceptionReaction` of `prt`."""
        from .avoidance import PRT_PRESETS, fixed_prt, uniform_prt

        if isinstance(self.prt, str):
            return PRT_PRESETS[self.prt]
        if isinstance(self.prt, list):
            return uniform_prt(float(self.prt[0]), float(self.prt[1]))
        return fixed_prt(float(self.prt))


# --------------------------------------------------------------------------------------
# the case
# --------------------------------------------------------------------------------------


class Case(_Model):
    """A collision case (schema `crashrecon/1`). Units: bare numbers are SI (m, kg, s, rad,
    m/s, rad/s, N, kg m^2); strings carry their unit ("50 km/h", "12 ft", "90 deg").
    Angles carry their unit ("30 deg", "0.5 rad"): a case file refuses a bare non-zero
    number for an angle (the normalised case, a dict of SI values, keeps bare radians)."""

    model_config = ConfigDict(extra="forbid", populate_by_name=False, validate_default=False)

    schema_: Literal["crashrecon/1"] = Field(alias="schema", description="Schema identifier, `crashrecon/1`.")
    name: Optional[str] = Field(None, description="Case name (reports, result files).")
    description: Optional[str] = Field(None, description="Free text.")
    vehicles: Annotated[list[Vehicle], Field(min_length=1)] = Field(description="Vehicles, in the order results are reported; referenced by index (from 0) or name.")
    obstacles: list[Obstacle] = Field(default_factory=list, description="Fixed objects.")
    road: Road = Field(default_factory=Road, description="Road surface.")
    impacts: list[Impact] = Field(default_factory=list, description="Explicitly placed impacts.")
    contact: Contact = Field(default_factory=Contact, description="Automatic contact detection.")
    simulation: Simulation = Field(default_factory=Simulation, description="Integration and stopping options.")
    evidence: Evidence = Field(default_factory=Evidence, description="Scene evidence with tolerances.")
    free: list[FreeParameter] = Field(default_factory=list, description="Unknowns for reconstruction.")
    uncertain: list[UncertainParameter] = Field(default_factory=list, description="Uncertain inputs for Monte Carlo studies.")
    underlay: Optional[Underlay] = Field(None, description="Scene diagram or aerial photo drawn under the scene (display only; ignored by the simulation).")
    edr: list[EdrEvidence] = Field(default_factory=list, description="Event data recorder records as evidence, one entry per record (docs/edr.md).")
    avoidance: Optional[Avoidance] = Field(None, description="Hazard and options of the avoidance analysis (`crashrecon avoidance`, docs/avoidance.md).")
    terrain: Optional[Terrain] = Field(None, description="Ground heights under 3D vehicles (`dynamics: 3d`): a grid, an ESRI ASCII grid, a mesh or a point cloud (default: the road plane with `road.grade`). Planar vehicles ignore it.")

    _provenance: dict[str, str] = PrivateAttr(default_factory=dict)
    _source: Optional[str] = PrivateAttr(default=None)

    @property
    def provenance(self) -> dict[str, str]:
        """Where vehicle values not written in the case came from: ``{"vehicles[0].mass":
        "database ricsac-chevelle-1974 (source: …)"}``."""
        return dict(self._provenance)

    @property
    def source(self) -> Optional[str]:
        """The file the case was read from, if any."""
        return self._source

    def vehicle_name(self, index: int) -> str:
        """Display name of vehicle ``index``."""
        return self.vehicles[index].name or f"V{index + 1}"


# --------------------------------------------------------------------------------------
# reading files
# --------------------------------------------------------------------------------------

#: The largest case file read, in bytes. A case is a few kB (a long input sequence some
#: hundred kB); anything bigger is refused unread rather than parsed into memory.
MAX_CASE_BYTES = 8 * 1024 * 1024

#: The most values (mappings, lists, scalars) a case may hold once YAML aliases are
#: expanded: a case has a few hundred, an alias bomb would have billions.
MAX_CASE_VALUES = 1_000_000

#: The deepest nesting of mappings and lists in a case (a case nests about six deep; a
#: self-referencing YAML alias nests without end).
MAX_CASE_DEPTH = 64

_SURROGATE = re.compile("[\ud800-\udfff]")
_SURROGATE_PAIR = re.compile("([\ud800-\udbff])([\udc00-\udfff])")


def _join_pair(match: re.Match) -> str:
    # U+10000 + (high - D800) * 400h + (low - DC00): the character the pair encodes
    return chr(0x10000 + ((ord(match[1]) - 0xD800) << 10) + (ord(match[2]) - 0xDC00))


def _escaped(text: str) -> str:
    """``text`` printable as UTF-8: surrogates written as ``\\udxxx``."""
    return text.encode("utf-8", "backslashreplace").decode("utf-8")


def _line_column(text: str, position: int) -> str:
    line = text.count("\n", 0, position) + 1
    column = position - (text.rfind("\n", 0, position) + 1) + 1
    return f"line {line}, column {column}"


class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that rejects duplicate keys (a silent override is a typo hiding), joins
    an escaped surrogate pair (``"\\ud83d\\ude00"``, which YAML reads as two halves) into
    its character, remembers where an unpaired surrogate was written, and reports a value
    its tag cannot hold (``!!float abc``) as a YAML error at its line."""

    def __init__(self, stream: str):
        super().__init__(stream)
        #: id(str) → (the string, its mark), for strings that keep an unpaired surrogate
        self.surrogate_marks: dict[int, tuple[str, Any]] = {}

    def construct_scalar(self, node: yaml.ScalarNode) -> Any:
        value = super().construct_scalar(node)
        if isinstance(value, str) and _SURROGATE.search(value):
            value = _SURROGATE_PAIR.sub(_join_pair, value)
            if _SURROGATE.search(value):
                self.surrogate_marks[id(value)] = (value, node.start_mark)
        return value

    def construct_object(self, node: yaml.Node, deep: bool = False) -> Any:
        try:
            return super().construct_object(node, deep=deep)
        except (ValueError, TypeError, OverflowError) as exc:
            raise yaml.constructor.ConstructorError(
                None, None, f"cannot read this {node.tag.rsplit(':', 1)[-1]} value: {exc}", node.start_mark
            ) from None


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False):
    loader.flatten_mapping(node)
    result: dict[str, Any] = {}
    first_line: dict[str, int] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if not isinstance(key, str):
            key = str(key) if not isinstance(key, bool) else str(key).lower()
        if key in result:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key '{_escaped(key)}' (first given at line {first_line[key]})",
                key_node.start_mark,
            )
        first_line[key] = key_node.start_mark.line + 1
        result[key] = loader.construct_object(value_node, deep=deep)
    return result


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


class _DuplicateKey(ValueError):
    def __init__(self, key: str, position: int | None = None):
        super().__init__(key)
        self.key, self.position = key, position


def _json_pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in items:
        if k in out:
            raise _DuplicateKey(k)
        out[k] = v
    return out


def _json_duplicate_position(text: str) -> int | None:
    """Where the first object holding a key twice starts (pure-Python scanner: slow, so
    run only once a duplicate is known)."""
    import json.decoder
    import json.scanner

    decoder = json.JSONDecoder()

    def parse_object(s_and_end, strict, scan_once, object_hook, object_pairs_hook, memo=None):
        pairs, end = json.decoder.JSONObject(s_and_end, strict, scan_once, None, list, memo)
        keys = [k for k, _ in pairs]
        if len(set(keys)) != len(keys):
            raise _DuplicateKey("", s_and_end[1] - 1)
        return dict(pairs), end

    decoder.parse_object = parse_object
    decoder.scan_once = json.scanner.py_make_scanner(decoder)
    try:
        decoder.decode(text)
    except _DuplicateKey as exc:
        return exc.position
    except (ValueError, RecursionError):
        return None
    return None


_JSON_ESCAPE = re.compile(r"\\(u[0-9a-fA-F]{4}|.)", re.DOTALL)


def _json_lone_surrogates(text: str) -> list[int]:
    """Text positions of the ``\\uXXXX`` escapes that JSON leaves as unpaired surrogates
    (a high half directly followed by a low half is one character), in file order."""
    escapes = [(m.start(), int(m[1][1:], 16)) for m in _JSON_ESCAPE.finditer(text) if m[1][0] == "u" and len(m[1]) == 5]
    out, i = [], 0
    while i < len(escapes):
        pos, code = escapes[i]
        if 0xD800 <= code <= 0xDBFF and i + 1 < len(escapes) and escapes[i + 1][0] == pos + 6 \
                and 0xDC00 <= escapes[i + 1][1] <= 0xDFFF:
            i += 2
            continue
        if 0xD800 <= code <= 0xDFFF:
            out.append(pos)
        i += 1
    return out


def _text_problems(data: Any, where: Any = None) -> list[Problem]:
    """Strings that are not text (an unpaired UTF-16 surrogate cannot be written as UTF-8,
    so no result, hash or report could carry it) and a cap on the number of values.

    ``where(string, k)`` gives `` (line L, column C)`` for the string holding the k-th
    unpaired surrogate of the file, or ``""``."""
    problems: list[Problem] = []
    count = lone = 0
    stack: list[tuple[tuple, Any]] = [((), data)]

    def check(loc: tuple, text: str, what: str) -> None:
        nonlocal lone
        found = _SURROGATE.findall(text)
        if not found:
            return
        at = where(text, lone) if where is not None else ""
        lone += len(found)
        codes = ", ".join(f"\\u{ord(c):04x}" for c in dict.fromkeys(found))
        problems.append(Problem(format_path(loc), f"{what} contains {codes}{at}: half of a UTF-16 surrogate pair, "
                                                  "which is not a character; write the character itself (UTF-8), "
                                                  "or escape it whole (\"\\U0001F600\" in YAML, \"\\ud83d\\ude00\" in JSON)"))

    while stack:
        loc, obj = stack.pop()
        count += 1
        if count > MAX_CASE_VALUES:
            problems.append(Problem("", f"more than {MAX_CASE_VALUES:,} values once YAML aliases are expanded "
                                        "(a case holds a few hundred)"))
            break
        if len(loc) > MAX_CASE_DEPTH:
            problems.append(Problem(format_path(loc[:3]) + " …", f"nested more than {MAX_CASE_DEPTH} levels deep "
                                                                  "(a case nests about six; or a YAML alias that refers to itself)"))
            break
        if isinstance(obj, str):
            check(loc, obj, "the text")
        elif isinstance(obj, dict):
            for key, value in reversed(list(obj.items())):
                stack.append((loc + (_escaped(key) if isinstance(key, str) else key,), value))
            for key in obj:
                if isinstance(key, str):
                    check(loc + (_escaped(key),), key, "the key")
        elif isinstance(obj, list):
            for i in range(len(obj) - 1, -1, -1):
                stack.append((loc + (i,), obj[i]))
    return problems


def _read_text(text: str, fmt: str) -> Any:
    if fmt == "json":
        try:
            data = json.loads(text, object_pairs_hook=_json_pairs)
        except json.JSONDecodeError as exc:
            raise CaseError([Problem("", f"not valid JSON: line {exc.lineno}, column {exc.colno}: {exc.msg}")]) from None
        except _DuplicateKey as exc:
            position = _json_duplicate_position(text)
            at = f"{_line_column(text, position)}: " if position is not None else ""
            raise CaseError([Problem("", f"not valid JSON: {at}duplicate key '{_escaped(exc.key)}' in this object")]) from None
        except RecursionError:
            raise CaseError([Problem("", "not valid JSON: nested too deeply")]) from None
        positions: list[int] | None = None

        def where(_: str, k: int) -> str:
            nonlocal positions
            if positions is None:
                positions = _json_lone_surrogates(text)
            return f" (at {_line_column(text, positions[k])})" if k < len(positions) else ""

        problems = _text_problems(data, where)
    else:
        loader = None
        try:
            loader = _UniqueKeyLoader(text)
            data = loader.get_single_data()
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark or exc.context_mark
            at = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
            what = exc.problem or exc.context or "syntax error"
            raise CaseError([Problem("", f"not valid YAML: {at}{_escaped(what)}")]) from None
        except yaml.reader.ReaderError as exc:
            char = f"#x{exc.character:04x}" if isinstance(exc.character, int) else repr(exc.character)
            raise CaseError([Problem("", f"not valid YAML: {_line_column(text, exc.position)}: "
                                         f"character {char} is not allowed in YAML ({exc.reason})")]) from None
        except yaml.YAMLError as exc:
            raise CaseError([Problem("", f"not valid YAML: {_escaped(str(exc))}")]) from None
        except RecursionError:
            raise CaseError([Problem("", "not valid YAML: nested too deeply")]) from None
        finally:
            if loader is not None:
                loader.dispose()
        marks = loader.surrogate_marks

        def where(string: str, _: int) -> str:
            found = marks.get(id(string))
            if found is None or found[0] is not string:
                return ""
            return f" (at line {found[1].line + 1}, column {found[1].column + 1})"

        problems = _text_problems(data, where)
    if problems:
        raise CaseError(problems)
    return data


def _decode(data: bytes) -> str:
    """UTF-8 (an optional byte-order mark is dropped); a bad byte is reported at its line."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise CaseError([Problem("", "the file is UTF-16 text: save it as UTF-8")])
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = len(data[data.rfind(b"\n", 0, exc.start) + 1:exc.start].decode("utf-8", "replace")) + 1
        raise CaseError([Problem("", f"not UTF-8 text: line {line}, column {column}: byte 0x{data[exc.start]:02x} "
                                     f"({exc.reason}); save the file as UTF-8")]) from None


def _read_bytes(path: Path) -> bytes:
    """The bytes of the regular file ``path``, at most :data:`MAX_CASE_BYTES` of them.

    Opened without blocking and checked on the open descriptor, so a FIFO, a device
    (``/dev/zero``), a socket or a directory is refused instead of hanging or filling
    memory, even if the name is swapped between a check and the open."""
    import os
    import stat

    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise CaseError([Problem("", f"file not found: {path}")]) from None
    except IsADirectoryError:
        raise CaseError([Problem("", f"is a directory, not a case file: {path}")]) from None
    except OSError as exc:
        raise CaseError([Problem("", f"cannot read {path}: {exc.strerror or exc}")]) from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise CaseError([Problem("", f"is a directory, not a case file: {path}")])
        if not stat.S_ISREG(info.st_mode):
            kind = ("a FIFO (named pipe)" if stat.S_ISFIFO(info.st_mode) else
                    "a device" if stat.S_ISCHR(info.st_mode) or stat.S_ISBLK(info.st_mode) else
                    "a socket" if stat.S_ISSOCK(info.st_mode) else "not a regular file")
            raise CaseError([Problem("", f"is {kind}, not a case file: {path} (a case is read from a regular file)")])
        if info.st_size > MAX_CASE_BYTES:
            raise CaseError([Problem("", f"the file is {info.st_size:,} bytes; a case file may have at most "
                                         f"{MAX_CASE_BYTES:,} ({MAX_CASE_BYTES // 2**20} MiB): {path}")])
        with os.fdopen(fd, "rb", closefd=True) as handle:
            fd = -1
            data = handle.read(MAX_CASE_BYTES + 1)
    except OSError as exc:
        raise CaseError([Problem("", f"cannot read {path}: {exc.strerror or exc}")]) from None
    finally:
        if fd >= 0:
            os.close(fd)
    if len(data) > MAX_CASE_BYTES:  # grew while being read
        raise CaseError([Problem("", f"the file has more than {MAX_CASE_BYTES:,} bytes, the most a case file may have: {path}")])
    return data


def load_case(path: str | Path, *, vehicle_db: Any = None) -> Case:
    """Read, validate and normalise the case file at ``path`` (YAML, or JSON by suffix).

    The file must be a regular file of at most :data:`MAX_CASE_BYTES` bytes of UTF-8.
    Raises :class:`~crashrecon.errors.CaseError` with every problem found.
    """
    path = Path(path)
    source = str(path)
    data = _read_bytes(path)  # its errors name the path
    try:
        text = _decode(data)
    except CaseError as exc:
        raise CaseError(exc.problems, source) from None
    fmt = "json" if path.suffix.lower() == ".json" else "yaml"
    return loads_case(text, fmt=fmt, source=source, vehicle_db=vehicle_db)


def loads_case(text: str, *, fmt: str = "yaml", source: str | None = None, vehicle_db: Any = None) -> Case:
    """Validate a case given as YAML or JSON text. A bare non-zero angle is refused
    (``heading: 90``: write ``"90 deg"``), since a person writing a file means degrees and
    SI means radians; ``parse_case`` of a dict keeps bare SI radians."""
    try:
        data = _read_text(text, fmt)
    except CaseError as exc:
        raise CaseError(exc.problems, source) from None
    with refuse_bare_angles():
        return parse_case(data, vehicle_db=vehicle_db, source=source)


def parse_case(data: Any, *, vehicle_db: Any = None, source: str | None = None) -> Case:
    """Validate a case given as plain data (the parsed YAML) and normalise it.

    ``vehicle_db`` is a :class:`~crashrecon.vehicles.VehicleDatabase` (default: the bundled
    one). All problems are collected and raised together as a ``CaseError``.
    """
    if vehicle_db is None:
        from .vehicles import load_database

        vehicle_db = load_database()
    if data is None:
        raise CaseError([Problem("", "the case file is empty")], source)
    if not isinstance(data, dict):
        raise CaseError([Problem("", f"a case must be a mapping (key: value) at the top level, got {describe_value(data, 'dimensionless')}")], source)
    text_problems = _text_problems(data)
    if text_problems:
        raise CaseError(text_problems, source)
    problems: list[Problem] = []
    case: Case | None = None
    try:
        case = Case.model_validate(data, context={"vehicle_db": vehicle_db})
    except ValidationError as exc:
        problems += _problems_from(exc, data)
    except RecursionError:
        problems.append(Problem("", "the case is nested too deeply"))
    refs, ref_problems = _check_references(data)
    params, param_problems = _check_parameters(data)
    problems += ref_problems + param_problems
    if problems:
        raise CaseError(_dedupe(problems), source)
    assert case is not None
    _finalise(case, data, refs, params, vehicle_db)
    if case.edr:
        from .edr import load_case_records

        edr_problems = load_case_records(case, source)
        if edr_problems:
            raise CaseError(edr_problems, source)
    case._source = source
    return case


def _dedupe(problems: list[Problem]) -> list[Problem]:
    seen, out = set(), []
    for p in problems:
        if (p.path, p.message) not in seen:
            seen.add((p.path, p.message))
            out.append(p)
    return out


# --------------------------------------------------------------------------------------
# error messages
# --------------------------------------------------------------------------------------


def _given(value: Any) -> str:
    return describe_value(value, "dimensionless")


def _problems_from(exc: ValidationError, data: Any) -> list[Problem]:
    out = []
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        typ = err["type"]
        ctx = err.get("ctx") or {}
        value = err.get("input")
        if typ == "crashrecon":
            message = str(ctx.get("detail", err["msg"]))
        elif typ == "missing":
            message = "required field missing"
            if len(loc) == 3 and loc[0] == "vehicles" and isinstance(loc[1], int):
                raw = _raw_at(data, loc[:2])
                if not (isinstance(raw, dict) and raw.get("model")):
                    message += " (give it, or name a database `model:` that provides it)"
            if loc == ("schema",):
                message = f"required field missing: the file must say `schema: {SCHEMA_ID}`"
        elif typ == "extra_forbidden":
            message = "unknown key" + _suggest_key(loc)
        elif typ in ("model_type", "model_attributes_type", "dict_type"):
            message = f"must be a mapping (key: value), got {_given(value)}"
        elif typ in ("list_type", "tuple_type"):
            message = f"must be a list, got {_given(value)}"
        elif typ == "string_type":
            message = f"must be a string, got {_given(value)}"
        elif typ == "bool_type":
            message = f"must be true or false, got {_given(value)}"
        elif typ in ("int_type", "int_parsing", "int_from_float"):
            message = f"must be a whole number, got {_given(value)}"
        elif typ == "literal_error":
            if loc == ("schema",):
                message = f"must be '{SCHEMA_ID}' (the only schema this version reads), got {_given(value)}"
            else:
                message = f"must be one of {ctx.get('expected', '?')}, got {_given(value)}"
        elif typ == "too_short":
            message = f"must have at least {ctx.get('min_length')} entries, got {ctx.get('actual_length')}"
        elif typ == "too_long":
            message = f"must have at most {ctx.get('max_length')} entries, got {ctx.get('actual_length')}"
        elif typ in ("greater_than_equal", "greater_than", "less_than", "less_than_equal"):
            sign = {"greater_than_equal": ">=", "greater_than": ">", "less_than": "<", "less_than_equal": "<="}[typ]
            bound = next(iter(ctx.values()), "?")
            message = f"must be {sign} {bound}, got {_given(value)}"
        else:
            text = err["msg"]
            message = (text[:1].lower() + text[1:]) + f", got {_given(value)}"
        out.append(Problem(format_path(loc), message))
    return out


def _raw_at(data: Any, loc: tuple) -> Any:
    for part in loc:
        if isinstance(part, int) and isinstance(data, list) and 0 <= part < len(data):
            data = data[part]
        elif isinstance(part, str) and isinstance(data, dict) and part in data:
            data = data[part]
        else:
            return None
    return data


def _unwrap(annotation: Any) -> Any:
    """Strip Optional / Annotated from an annotation."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is Annotated:
            annotation = typing.get_args(annotation)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            if len(args) != 1:
                return annotation
            annotation = args[0]
        else:
            return annotation


def _field_keys(cls: type[BaseModel]) -> list[str]:
    return [f.alias or name for name, f in cls.model_fields.items()]


def _field(cls: type[BaseModel], key: str):
    for name, f in cls.model_fields.items():
        if (f.alias or name) == key:
            return f
    return None


def _model_at(loc: tuple) -> type[BaseModel] | None:
    """The model class that validates the object at ``loc`` (case-file location)."""
    annotation: Any = Case
    for part in loc:
        annotation = _unwrap(annotation)
        if isinstance(part, int):
            if typing.get_origin(annotation) in (list, tuple):
                args = typing.get_args(annotation)
                annotation = args[0] if typing.get_origin(annotation) is list else args[min(part, len(args) - 1)]
                continue
            return None
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            f = _field(annotation, part)
            if f is None:
                return None
            annotation = f.annotation
            continue
        return None
    annotation = _unwrap(annotation)
    return annotation if isinstance(annotation, type) and issubclass(annotation, BaseModel) else None


def _suggest_key(loc: tuple) -> str:
    cls = _model_at(loc[:-1])
    if cls is None:
        return ""
    keys = _field_keys(cls)
    close = difflib.get_close_matches(str(loc[-1]), keys, n=1, cutoff=0.6)
    if close:
        return f" (did you mean '{close[0]}'?)"
    return "; allowed keys: " + ", ".join(keys)


# --------------------------------------------------------------------------------------
# cross references (on the raw input, so they are reported with the schema problems)
# --------------------------------------------------------------------------------------


def _names(items: Any) -> tuple[int, dict[str, int], set[str]]:
    """Count of the raw list, unique names → index, and names used twice."""
    if not isinstance(items, list):
        return 0, {}, set()
    names: dict[str, int] = {}
    twice: set[str] = set()
    for i, item in enumerate(items):
        name = item.get("name") if isinstance(item, dict) else None
        if isinstance(name, str) and name.strip():
            if name in names:
                twice.add(name)
            names.setdefault(name, i)
    return len(items), names, twice


def _resolve(ref: Any, what: str, count: int, names: dict[str, int], twice: set[str]) -> tuple[int | None, str | None]:
    if isinstance(ref, bool) or not isinstance(ref, (int, str)):
        return None, None  # shape errors come from the schema
    if isinstance(ref, int):
        if ref < 0:
            return None, None
        if ref >= count:
            plural = "" if count == 1 else "s"
            return None, f"no {what} {ref}: the case has {count} {what}{plural} (indices from 0)"
        return ref, None
    if ref in twice:
        return None, f"the name '{ref}' is used by more than one {what}; refer by index"
    if ref in names:
        return names[ref], None
    close = difflib.get_close_matches(ref, list(names), n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    known = ", ".join(f"'{n}'" for n in names) or "none"
    return None, f"no {what} named '{ref}'{hint}; {what} names: {known}"


def _check_references(data: dict) -> tuple[dict[tuple, int], list[Problem]]:
    """Resolve every vehicle/obstacle reference; returns {location: index} and problems."""
    resolved: dict[tuple, int] = {}
    problems: list[Problem] = []
    vehicles = _names(data.get("vehicles"))
    obstacles = _names(data.get("obstacles"))
    for name in sorted(vehicles[2]):
        problems.append(Problem("vehicles", f"the name '{name}' is used by more than one vehicle"))

    def check(loc: tuple, ref: Any, table, what: str) -> int | None:
        index, message = _resolve(ref, what, *table)
        if message:
            problems.append(Problem(format_path(loc), message))
        elif index is not None:
            resolved[loc] = index
        return index

    impacts = data.get("impacts")
    for i, impact in enumerate(impacts if isinstance(impacts, list) else []):
        if not isinstance(impact, dict):
            continue
        v1 = check(("impacts", i, "vehicle"), impact.get("vehicle"), vehicles, "vehicle") if "vehicle" in impact else None
        partner = impact.get("partner")
        if isinstance(partner, dict):
            if partner.get("vehicle") is not None:
                v2 = check(("impacts", i, "partner", "vehicle"), partner.get("vehicle"), vehicles, "vehicle")
                if v1 is not None and v2 is not None and v1 == v2:
                    problems.append(Problem(format_path(("impacts", i, "partner", "vehicle")), f"must be another vehicle than body 1 (vehicle {v1})"))
            if partner.get("obstacle") is not None:
                check(("impacts", i, "partner", "obstacle"), partner.get("obstacle"), obstacles, "obstacle")
    evidence = data.get("evidence")
    if isinstance(evidence, dict):
        for section in ("rest", "positions", "tire_marks", "speeds", "delta_v", "energy"):
            items = evidence.get(section)
            for j, item in enumerate(items if isinstance(items, list) else []):
                if isinstance(item, dict) and item.get("vehicle") is not None:
                    check(("evidence", section, j, "vehicle"), item["vehicle"], vehicles, "vehicle")
    edr = data.get("edr")
    edr_vehicle: dict[int, int | None] = {}
    for j, item in enumerate(edr if isinstance(edr, list) else []):
        if isinstance(item, dict) and item.get("vehicle") is not None:
            edr_vehicle[j] = check(("edr", j, "vehicle"), item["vehicle"], vehicles, "vehicle")
    # a driver that follows an EDR record: the record must exist and be of that vehicle
    # (and a steering wheel that plays one back)
    for i, vehicle in enumerate(data.get("vehicles") if isinstance(data.get("vehicles"), list) else []):
        inputs = vehicle.get("inputs") if isinstance(vehicle, dict) else None
        for name in ("follow_speed", "steering_wheel"):
            driver = inputs.get(name) if isinstance(inputs, dict) else None
            k = driver.get("edr") if isinstance(driver, dict) else None
            if not isinstance(k, int) or isinstance(k, bool) or k < 0:
                continue
            loc = format_path(("vehicles", i, "inputs", name, "edr"))
            count = len(edr) if isinstance(edr, list) else 0
            if k >= count:
                problems.append(Problem(loc, f"no edr entry {k}: the case has {count} (indices from 0)"))
            elif edr_vehicle.get(k) is not None and edr_vehicle[k] != i:
                problems.append(Problem(loc, f"edr[{k}] is the record of vehicle {edr_vehicle[k]}, not of this vehicle ({i})"))
    avoidance = data.get("avoidance")
    if isinstance(avoidance, dict):
        if avoidance.get("vehicle") is not None:
            check(("avoidance", "vehicle"), avoidance["vehicle"], vehicles, "vehicle")
        hazard = avoidance.get("hazard")
        if isinstance(hazard, dict) and hazard.get("crossed_by") is not None:
            check(("avoidance", "hazard", "crossed_by"), hazard["crossed_by"], vehicles, "vehicle")
    return resolved, problems


# --------------------------------------------------------------------------------------
# parameter paths
# --------------------------------------------------------------------------------------

_NOT_PARAMETERS = {"evidence", "free", "uncertain", "underlay", "schema", "name", "description", "edr", "avoidance"}


def parse_parameter_path(path: str) -> tuple:
    """``"vehicles[0].initial.speed"`` → ``("vehicles", 0, "initial", "speed")`` (surrounding
    whitespace ignored; the grammar is :func:`crashrecon.spec_paths.parse`)."""
    if not isinstance(path, str) or not path.strip():
        raise ValueError("must be a parameter path such as `vehicles[0].initial.speed`")
    return spec_paths.parse(path.strip())


def _quantity_info(annotation: Any, metadata: list | None = None) -> QuantityInfo | None:
    for item in metadata or []:
        if isinstance(item, QuantityInfo):
            return item
    while True:
        origin = typing.get_origin(annotation)
        if origin is Annotated:
            for item in annotation.__metadata__:
                if isinstance(item, QuantityInfo):
                    return item
            annotation = typing.get_args(annotation)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            if len(args) != 1:
                return None
            annotation = args[0]
        else:
            return None


def parameter_kind(path: str, data: Mapping | None = None) -> tuple[tuple, str]:
    """Check a parameter path against the schema and (if given) the raw case data.

    Returns the path as a location tuple and the kind of the value it names; raises
    ``ValueError`` with a message in case-file terms.
    """
    loc = parse_parameter_path(path)
    if not loc or not isinstance(loc[0], str):
        raise ValueError("must start with a section name such as `vehicles`")
    if loc[0] in _NOT_PARAMETERS:
        raise ValueError(f"`{loc[0]}` holds no simulation parameter")
    annotation: Any = Case
    metadata: list | None = None
    raw: Any = data
    done: tuple = ()
    for part in loc:
        base = _unwrap(annotation)
        if isinstance(part, int):
            origin = typing.get_origin(base)
            if origin not in (list, tuple):
                raise ValueError(f"`{format_path(done)}` is not a list; `[{part}]` cannot follow it")
            args = typing.get_args(base)
            if origin is tuple and part >= len(args):
                raise ValueError(f"`{format_path(done)}` has {len(args)} entries; no [{part}]")
            if isinstance(raw, list) and part >= len(raw):
                raise ValueError(f"`{format_path(done)}` has {len(raw)} entries; no [{part}]")
            annotation = args[0] if origin is list else args[part]
            metadata = None
            raw = raw[part] if isinstance(raw, list) else None
        else:
            if not (isinstance(base, type) and issubclass(base, BaseModel)):
                raise ValueError(f"`{format_path(done)}` has no field `{part}`")
            f = _field(base, part)
            if f is None:
                close = difflib.get_close_matches(part, _field_keys(base), n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                where = f"`{format_path(done)}`" if done else "the case"
                raise ValueError(f"{where} has no field `{part}`{hint}")
            annotation, metadata = f.annotation, list(f.metadata)
            raw = raw.get(part) if isinstance(raw, dict) else None
        done = done + (part,)
    info = _quantity_info(annotation, metadata)
    if info is None:
        # sequence abscissae and parameter-valued fields depend on other fields
        if len(loc) >= 2 and loc[-2] == "at" and "inputs" in loc:
            inputs = _raw_at(data, loc[: loc.index("inputs") + 1]) if data is not None else None
            over = inputs.get("over", "time") if isinstance(inputs, dict) else "time"
            return loc, "length" if over == "distance" else "time"
        raise ValueError(f"`{format_path(loc)}` is not a numeric physical value")
    return loc, info.kind


@dataclass
class _ParamValues:
    bounds: list[float] | None
    start: float | None
    distribution: dict[str, float]


def _convert_distribution(raw: Any, kind_name: str, loc: tuple, problems: list[Problem]) -> dict[str, float]:
    out: dict[str, float] = {}
    if not isinstance(raw, dict):
        return out
    for key in ("mean", "sd", "low", "high", "mode"):
        if raw.get(key) is None or isinstance(raw.get(key), (bool, list, dict)):
            continue
        try:
            out[key] = to_si(raw[key], kind_name)
        except UnitError as exc:
            problems.append(Problem(format_path(loc + (key,)), str(exc)))
    if "sd" in out and out["sd"] <= 0:
        problems.append(Problem(format_path(loc + ("sd",)), f"must be > 0, got {describe_value(raw['sd'], kind_name)}"))
    if "low" in out and "high" in out and not out["low"] < out["high"]:
        problems.append(Problem(format_path(loc + ("high",)), f"must be > low ({describe_value(raw['low'], kind_name)}), got {describe_value(raw['high'], kind_name)}"))
    if "mode" in out and "low" in out and "high" in out and not out["low"] <= out["mode"] <= out["high"]:
        problems.append(Problem(format_path(loc + ("mode",)), "must lie between low and high"))
    return out


def _check_parameters(data: dict) -> tuple[dict[tuple, _ParamValues], list[Problem]]:
    """Check the paths of `free` and `uncertain` and convert their values to SI."""
    out: dict[tuple, _ParamValues] = {}
    problems: list[Problem] = []
    seen: dict[tuple, str] = {}
    for section in ("free", "uncertain"):
        items = data.get(section)
        for i, item in enumerate(items if isinstance(items, list) else []):
            if not isinstance(item, dict) or not isinstance(item.get("path"), str):
                continue
            base = (section, i)
            try:
                loc, kind_name = parameter_kind(item["path"], data)
            except ValueError as exc:
                problems.append(Problem(format_path(base + ("path",)), f"{exc}, got '{item['path']}'"))
                continue
            if loc in seen:
                problems.append(Problem(format_path(base + ("path",)), f"`{item['path']}` is already listed at {seen[loc]}"))
            seen.setdefault(loc, format_path(base))
            values = _ParamValues(None, None, {})
            bounds = item.get("bounds")
            if isinstance(bounds, list) and len(bounds) == 2:
                converted = []
                for j, b in enumerate(bounds):
                    if isinstance(b, (bool, list, dict)) or b is None:
                        break
                    try:
                        converted.append(to_si(b, kind_name))
                    except UnitError as exc:
                        problems.append(Problem(format_path(base + ("bounds", j)), str(exc)))
                if len(converted) == 2:
                    if not converted[0] < converted[1]:
                        problems.append(Problem(format_path(base + ("bounds",)), f"must be [low, high] with low < high, got [{describe_value(bounds[0], kind_name)}, {describe_value(bounds[1], kind_name)}]"))
                    else:
                        values.bounds = converted
            start = item.get("start")
            if start is not None and not isinstance(start, (bool, list, dict)):
                try:
                    values.start = to_si(start, kind_name)
                    if values.bounds and not values.bounds[0] <= values.start <= values.bounds[1]:
                        problems.append(Problem(format_path(base + ("start",)), "must lie within `bounds`"))
                except UnitError as exc:
                    problems.append(Problem(format_path(base + ("start",)), str(exc)))
            key = "prior" if section == "free" else "distribution"
            values.distribution = _convert_distribution(item.get(key), kind_name, base + (key,), problems)
            out[base] = values
    return out, problems


# --------------------------------------------------------------------------------------
# normalisation
# --------------------------------------------------------------------------------------


def _set_at(obj: Any, loc: tuple, value: Any) -> None:
    for part in loc[:-1]:
        obj = obj[part] if isinstance(part, int) else getattr(obj, part)
    last = loc[-1]
    if isinstance(last, int):
        obj[last] = value
    else:
        setattr(obj, last, value)


def _finalise(case: Case, data: dict, refs: dict[tuple, int], params: dict[tuple, _ParamValues], vehicle_db: Any) -> None:
    """Resolve references to indices, parameter values to SI, names and provenance."""
    for loc, index in refs.items():
        _set_at(case, loc, index)
    for (section, i), values in params.items():
        item = getattr(case, section)[i]
        if section == "free":
            item.bounds = values.bounds
            item.start = values.start
            dist = item.prior
        else:
            dist = item.distribution
        if dist is not None:
            for key, v in values.distribution.items():
                setattr(dist, key, v)
    raw_vehicles = data.get("vehicles") or []
    for i, vehicle in enumerate(case.vehicles):
        raw = raw_vehicles[i] if i < len(raw_vehicles) and isinstance(raw_vehicles[i], dict) else {}
        if vehicle.model:
            record = vehicle_db.get(vehicle.model)
            if vehicle.name is None:
                vehicle.name = record.name
            for key, value in record.values.items():
                if key not in raw:
                    case._provenance[f"vehicles[{i}].{key}"] = f"database {record.id} ({value.provenance})"
        if vehicle.name is None:
            vehicle.name = f"V{i + 1}"


_ENGINE_ESTIMATES = {
    "yaw_inertia": "estimated by the engine as m*a*b",
    "alpha_max": "engine default, 10 deg",
}


def applied_defaults(case: Case) -> list[dict[str, Any]]:
    """Every value the case file did not give: ``{"field", "value", "origin"}`` with origin
    ``default`` (schema default), ``database <id> (source/estimated: …)`` or ``engine``.

    Values are SI (as in the normalised case); optional fields left empty are listed only
    where the engine fills them in (yaw inertia, tire saturation angle).
    """
    out: list[dict[str, Any]] = []
    provenance = case.provenance

    def walk(obj: BaseModel, loc: tuple) -> None:
        for name, f in type(obj).model_fields.items():
            key = f.alias or name
            value = getattr(obj, name)
            path = format_path(loc + (key,))
            if loc == () and key in ("free", "uncertain", "underlay", "evidence", "name", "description", "edr", "avoidance"):
                if key == "evidence":
                    walk(value, loc + (key,))
                continue
            if path in provenance:
                out.append({"field": path, "value": value, "origin": provenance[path]})
                continue
            if isinstance(value, BaseModel):
                walk(value, loc + (key,))
            elif isinstance(value, list) and value and isinstance(value[0], BaseModel):
                for i, item in enumerate(value):
                    walk(item, loc + (key, i))
            elif name not in obj.model_fields_set and value != []:
                if value is None:
                    if key in _ENGINE_ESTIMATES and len(loc) == 2 and loc[0] == "vehicles":
                        vehicle = case.vehicles[loc[1]]
                        if key == "alpha_max" and (vehicle.cornering_stiffness is not None or vehicle.tires):
                            continue
                        out.append({"field": path, "value": None, "origin": f"engine: {_ENGINE_ESTIMATES[key]}"})
                    continue
                out.append({"field": path, "value": list(value) if isinstance(value, tuple) else value, "origin": "default"})

    walk(case, ())
    for i, v in enumerate(case.vehicles):
        if v.dynamics == "3d":
            out += body3d_estimates(v.body3d, f"vehicles[{i}].body3d")
    return out


def case_to_dict(case: Case) -> dict[str, Any]:
    """The normalised case as plain JSON data (SI values, defaults applied, indices).

    ``underlay``, ``edr`` and ``avoidance`` appear only when the case has them."""
    out = case.model_dump(mode="json", by_alias=True)
    if out.get("underlay") is None:
        out.pop("underlay", None)
    # absent sections stay absent (so adding them to the schema changed no case's hash)
    if not out.get("edr"):
        out.pop("edr", None)
    if out.get("avoidance") is None:
        out.pop("avoidance", None)
    return out


def case_hash(case: Case) -> str:
    """SHA-256 (hex) of the canonical JSON of the normalised case, for result stamping.

    Canonical: :func:`case_to_dict` without the ``underlay`` (display only: placing a
    diagram does not change the case), sorted keys, compact separators, UTF-8. Two files
    that normalise to the same case (comments, key order, units) have the same hash.
    """
    data = case_to_dict(case)
    data.pop("underlay", None)
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
