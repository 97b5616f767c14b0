"""Study parameters: what is varied, over which range, and how it changes the core spec.

A :class:`Parameter` maps one number per sample (its *level*) onto the core spec values it
changes. Study B's 20 parameters (Bogdanović et al., Promet 2012/2013, Table 2;
``shared/reference/source-studies.md`` §B) are built in (:data:`STUDY_B`) with Table 2's
variation limits as defaults; a user parameter names a case path instead
(:func:`path_parameter`). Levels are read per the parameter's ``mode``:

========  =====================================================  ====================
mode      spec value at level x                                  example
========  =====================================================  ====================
offset    reference value + x                                    ±4° course offset
relative  reference value · (1 + x)                              ±30 % restitution
factor    reference value · x                                    0.8–1.2 × friction
absolute  x                                                      CG height 0.40–0.68 m
========  =====================================================  ====================

Study B states the parameters for Virtual CRASH; how each one is read in crashrecon's
planar model is in :data:`STUDY_B` (``meaning``) and ``docs/sensitivity.md``. Geometric
parameters act on the *collision frame* of the reference simulation
(:class:`CollisionFrame`): the impulse point P of the first impact, the contact-plane
tangent t and body 1's heading there (axes e_x, e_y). Vehicle "V1" is body 1 of the first
impact (the bullet), "V2" its partner vehicle; a case without impacts uses vehicles 0 and 1.

Many samples are perturbed at once by a :class:`Scene` — spec path → (N,) array — so that
a Sobol design of 20 parameters and 10⁵ rows is a few numpy operations; a scene turns into
the ``paths`` / ``values`` pair of :func:`crashrecon.engine.batch`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .. import spec_paths
from ..engine import G  # the core's gravity, m/s²

__all__ = [
    "STUDY_B",
    "STUDY_B_KEYS",
    "CollisionFrame",
    "G",
    "Parameter",
    "Scene",
    "collision_frame",
    "path_parameter",
    "spec_value",
    "study_b_parameters",
]


def spec_value(spec: Any, path: str) -> Any:
    """The value at dotted ``path`` in a core spec dict; ``None`` where a key is absent
    (:func:`crashrecon.spec_paths.get`)."""
    return spec_paths.get(spec, path)


# --------------------------------------------------------------------------------------
# the collision frame of a reference simulation
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CollisionFrame:
    """Where and how the first impact of the reference simulation happened (world frame)."""

    #: impulse point P, m
    point: tuple[float, float]
    #: contact-plane tangent direction, rad
    plane_angle: float
    #: vehicle index of body 1
    body1: int
    #: vehicle index of body 2, or None for a fixed object
    partner_vehicle: int | None
    #: obstacle index of body 2, or None
    partner_obstacle: int | None
    #: body 1's heading at the impulse, rad
    heading1: float
    #: index into ``spec["impacts"]`` when the impact is placed explicitly
    explicit_index: int | None
    #: time of the impulse, s
    time: float

    @property
    def e_x(self) -> np.ndarray:
        """Body 1's forward axis at the impact."""
        return np.array([math.cos(self.heading1), math.sin(self.heading1)])

    @property
    def e_y(self) -> np.ndarray:
        """Body 1's left axis at the impact."""
        return np.array([-math.sin(self.heading1), math.cos(self.heading1)])

    @property
    def tangent(self) -> np.ndarray:
        """Unit tangent of the contact plane."""
        return np.array([math.cos(self.plane_angle), math.sin(self.plane_angle)])

    @property
    def starts_at_impact(self) -> bool:
        """The simulation starts at the impulse (vehicles placed in their impact poses)."""
        return self.time <= 1e-9


def _get(obj: Any, name: str, default: Any = None) -> Any:
    if isinstance(obj, dict):
        return obj.get(name, default)
    return getattr(obj, name, default)


def collision_frame(spec: dict[str, Any], result: Any) -> CollisionFrame | None:
    """The frame of the first impact of ``result`` (an engine result of ``spec``)."""
    impacts = list(_get(result, "impacts") or [])
    if not impacts:
        return None
    first = min(range(len(impacts)), key=lambda k: float(_get(impacts[k], "time")))
    imp = impacts[first]
    normal = _get(imp, "normal")
    # tangent = normal rotated by -90 deg (the plane is a line; its sense does not matter)
    plane = math.atan2(float(normal[1]), float(normal[0])) - math.pi / 2
    partner = _get(imp, "partner") or {}
    body1 = int(_get(imp, "vehicle"))
    heading1 = None
    for body in _get(imp, "bodies") or []:
        if int(_get(body, "vehicle")) == body1:
            heading1 = float(_get(body, "pose")[2])
    if heading1 is None:
        heading1 = float(spec["vehicles"][body1]["initial"]["heading"])
    explicit = None
    if not _get(imp, "automatic", False):
        # the explicit impact of the spec with that body and time
        t = float(_get(imp, "time"))
        for k, s in enumerate(spec.get("impacts") or []):
            if int(s["vehicle"]) == body1 and abs(float(s.get("time", 0.0)) - t) < 1e-6:
                explicit = k
                plane = float(s["plane_angle"])
                break
    return CollisionFrame(
        point=(float(_get(imp, "point")[0]), float(_get(imp, "point")[1])),
        plane_angle=plane,
        body1=body1,
        partner_vehicle=int(partner["vehicle"]) if "vehicle" in partner else None,
        partner_obstacle=int(partner["obstacle"]) if "obstacle" in partner else None,
        heading1=heading1,
        explicit_index=explicit,
        time=float(_get(imp, "time")),
    )


# --------------------------------------------------------------------------------------
# a batch of perturbed specs
# --------------------------------------------------------------------------------------


class Scene:
    """Spec values of ``n`` samples, each started from ``base`` and then perturbed.

    Only the paths a parameter touched become batch columns, so a path whose base value
    is ``null`` (``initial.course``, ``contact.plane_angle``) stays ``null`` in a batch
    that does not vary it.
    """

    def __init__(self, base: dict[str, Any], n: int, frame: CollisionFrame | None):
        self.base = base
        self.n = int(n)
        self.frame = frame
        self._values: dict[str, np.ndarray] = {}

    # values ---------------------------------------------------------------------------

    def get(self, path: str) -> np.ndarray:
        """Current (n,) values at ``path``."""
        if path in self._values:
            return self._values[path]
        value = spec_value(self.base, path)
        if value is None:
            return np.array(np.broadcast_to(self._default(path), (self.n,)), dtype=np.float64)
        return np.full(self.n, float(value))

    def _default(self, path: str) -> float | np.ndarray:
        # values the core derives when the spec leaves them null
        m = re.fullmatch(r"vehicles\[(\d+)\]\.initial\.course", path)
        if m:
            return self.get(f"vehicles[{m.group(1)}].initial.heading")
        if path == "contact.plane_angle" and self.frame is not None:
            return self.frame.plane_angle
        raise ValueError(f"spec path {path!r} has no value in the reference spec")

    def set(self, path: str, values: Any) -> None:
        """Set ``path`` for every sample (scalar or (n,))."""
        arr = np.asarray(values, dtype=np.float64)
        self._values[path] = np.broadcast_to(arr, (self.n,)).astype(np.float64, copy=True)

    def add(self, path: str, delta: Any) -> None:
        """``path += delta``."""
        self.set(path, self.get(path) + delta)

    def mul(self, path: str, factor: Any) -> None:
        """``path *= factor``."""
        self.set(path, self.get(path) * factor)

    # rigid motions ---------------------------------------------------------------------

    def translate_vehicle(self, i: int, dx: Any, dy: Any) -> None:
        """Move vehicle ``i``'s initial CG by (dx, dy)."""
        self.add(f"vehicles[{i}].initial.x", dx)
        self.add(f"vehicles[{i}].initial.y", dy)

    def rotate_vehicle(self, i: int, centre: Sequence[float], angle: Any) -> None:
        """Rotate vehicle ``i``'s initial pose and velocity direction about ``centre``."""
        p = f"vehicles[{i}].initial"
        x, y = self.get(f"{p}.x") - centre[0], self.get(f"{p}.y") - centre[1]
        c, s = np.cos(angle), np.sin(angle)
        # course first: its default is the heading before the rotation
        course = self.get(f"{p}.course")
        self.set(f"{p}.x", centre[0] + c * x - s * y)
        self.set(f"{p}.y", centre[1] + s * x + c * y)
        self.add(f"{p}.heading", angle)
        self.set(f"{p}.course", course + angle)

    def move_point(self, path: str, dx: Any, dy: Any) -> None:
        """Move a [x, y] spec point (``impacts[0].point``) by (dx, dy)."""
        self.add(f"{path}[0]", dx)
        self.add(f"{path}[1]", dy)

    # output ------------------------------------------------------------------------------

    @property
    def paths(self) -> list[str]:
        """Touched spec paths, in the order they were first set."""
        return list(self._values)

    def columns(self) -> tuple[list[str], np.ndarray]:
        """``(paths, values)`` for :func:`crashrecon.engine.batch`: values is (n, P)."""
        paths = self.paths
        if not paths:
            return [], np.zeros((self.n, 0))
        return paths, np.ascontiguousarray(np.column_stack([self._values[p] for p in paths]))


# --------------------------------------------------------------------------------------
# parameters
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Parameter:
    """One varied input: its range, how a level changes the spec, when it applies."""

    key: str
    label: str
    #: ``offset``, ``relative``, ``factor`` or ``absolute`` (module doc)
    mode: str
    #: range of the level, SI (relative: fraction, so ±30 % is ±0.3)
    low: float
    high: float
    #: unit kind of an override (:mod:`crashrecon.units`): angle, length, …
    kind: str
    #: how the level is shown: unit text and SI → display factor
    unit: str
    scale: float
    #: how crashrecon reads the parameter (for the report)
    meaning: str
    #: ``apply(scene, levels)``: perturb ``scene`` by ``levels`` (n,)
    apply: Callable[[Scene, np.ndarray], None] = field(repr=False, compare=False)
    #: ``why_not(spec, frame)``: a reason the parameter does not apply, or None
    why_not: Callable[[dict[str, Any], CollisionFrame | None], str | None] = field(repr=False, compare=False)
    #: study B Table 2 number, None for a user parameter
    number: int | None = None
    #: order in which parameters are applied to one scene (global designs)
    order: int = 0
    #: ``approximate(spec, frame)``: why the spec cannot reproduce the reference at the
    #: neutral level (errors are then measured from the neutral-level run), or None
    approximate: Callable[[dict[str, Any], CollisionFrame | None], str | None] | None = field(
        default=None, repr=False, compare=False)

    @property
    def neutral(self) -> float | None:
        """The level that leaves the spec unchanged (None for an absolute range)."""
        return {"offset": 0.0, "relative": 0.0, "factor": 1.0}.get(self.mode)

    def approximation(self, spec: dict[str, Any], frame: CollisionFrame | None) -> str | None:
        """Why this parameter changes the case even at its neutral level, or None."""
        return self.approximate(spec, frame) if self.approximate is not None else None

    def with_range(self, low: float, high: float) -> Parameter:
        """A copy with another range."""
        return replace(self, low=float(low), high=float(high))

    def levels(self, count: int) -> np.ndarray:
        """``count`` evenly spaced levels over [low, high]."""
        if count < 2:
            raise ValueError("a parameter needs at least 2 levels")
        return np.linspace(self.low, self.high, int(count))

    def display(self, level: Any) -> Any:
        """A level in display units (deg, %, m, …)."""
        return np.asarray(level, dtype=float) * self.scale

    @property
    def title(self) -> str:
        """``"3. contact plane angle"``."""
        return f"{self.number}. {self.label}" if self.number is not None else self.label

    def range_text(self) -> str:
        """``"±15 deg"``, ``"0.40–0.68 m"``, ``"0.8–1.2 ×"``."""
        lo, hi = self.low * self.scale, self.high * self.scale
        if self.mode in ("offset", "relative") and math.isclose(lo, -hi, rel_tol=1e-9, abs_tol=1e-12):
            return f"±{_num(hi)} {self.unit}".strip()
        return f"{_num(lo)}–{_num(hi)} {self.unit}".strip()


def _num(x: float) -> str:
    return f"{x:.4g}"


# --- helpers for the study-B definitions -------------------------------------------------


def _v1(frame: CollisionFrame | None) -> int:
    return frame.body1 if frame is not None else 0


def _v2(spec: dict[str, Any], frame: CollisionFrame | None) -> int | None:
    if frame is not None:
        if frame.partner_vehicle is not None:
            return frame.partner_vehicle
        others = [i for i in range(len(spec["vehicles"])) if i != frame.body1]
        return others[0] if others else None
    return 1 if len(spec["vehicles"]) > 1 else None


def _impact_coefficient_paths(spec: dict[str, Any], name: str) -> list[str]:
    paths = [f"impacts[{k}].{name}" for k in range(len(spec.get("impacts") or []))]
    if (spec.get("contact") or {}).get("enabled", True):
        paths.append(f"contact.{name}")
    return paths


def _needs_impact(spec, frame):
    return None if frame is not None else "the reference simulation has no impact"


def _needs_v2(spec, frame):
    return None if _v2(spec, frame) is not None else "the case has one vehicle"


def _always(spec, frame):
    return None


def _scale_mass(scene: Scene, i: int, delta: np.ndarray) -> None:
    path = f"vehicles[{i}]"
    m0 = scene.get(f"{path}.mass")
    scene.add(f"{path}.mass", delta)
    # a given yaw inertia keeps its radius of gyration (I/m constant), as the m·a·b estimate
    if spec_value(scene.base, f"{path}.yaw_inertia") is not None:
        scene.mul(f"{path}.yaw_inertia", scene.get(f"{path}.mass") / m0)


def _shift_cg(scene: Scene, i: int, delta: np.ndarray) -> None:
    # the CG moves rearward by delta inside a body that stays where it is: a grows, the
    # initial CG position moves back along the heading, a polygon outline (body frame,
    # origin at the CG) moves forward relative to the CG
    path = f"vehicles[{i}]"
    scene.add(f"{path}.cg_to_front_axle", delta)
    heading = scene.get(f"{path}.initial.heading")
    scene.translate_vehicle(i, -delta * np.cos(heading), -delta * np.sin(heading))
    polygon = spec_value(scene.base, f"{path}.outline.polygon")
    if polygon is not None:
        for j in range(len(polygon)):
            scene.add(f"{path}.outline.polygon[{j}][0]", delta)


def _movement_direction(scene: Scene, x: np.ndarray) -> None:
    scene.add(f"vehicles[{_v1(scene.frame)}].initial.course", x)


def _slowing_down(scene: Scene, x: np.ndarray) -> None:
    # a sliding tire decelerates its vehicle by mu*g: mu + x/g changes that by x
    scene.add("road.mu", x / G)
    for j in range(len((scene.base.get("road") or {}).get("friction_zones") or [])):
        scene.add(f"road.friction_zones[{j}].mu", x / G)


def _contact_plane_angle(scene: Scene, x: np.ndarray) -> None:
    f = scene.frame
    if f.explicit_index is not None:
        scene.add(f"impacts[{f.explicit_index}].plane_angle", x)
    else:
        # fixed plane for detected impacts, from the reference's first impact
        scene.add("contact.plane_angle", x)


def _collision_angle(scene: Scene, x: np.ndarray) -> None:
    f = scene.frame
    if f.partner_vehicle is not None:
        scene.rotate_vehicle(f.partner_vehicle, f.point, x)
    else:
        scene.rotate_vehicle(f.body1, f.point, -x)


def _cg_height(which: int) -> Callable[[Scene, np.ndarray], None]:
    def apply(scene: Scene, x: np.ndarray) -> None:
        i = _v1(scene.frame) if which == 1 else _v2(scene.base, scene.frame)
        scene.set(f"vehicles[{i}].cg_height", x)

    return apply


def _collision_place(axis: str) -> Callable[[Scene, np.ndarray], None]:
    def apply(scene: Scene, x: np.ndarray) -> None:
        # the whole collision moves on the road: vehicles, impulse points, fixed objects
        e = scene.frame.e_x if axis == "x" else scene.frame.e_y
        dx, dy = x * e[0], x * e[1]
        for i in range(len(scene.base["vehicles"])):
            scene.translate_vehicle(i, dx, dy)
        for k in range(len(scene.base.get("impacts") or [])):
            scene.move_point(f"impacts[{k}].point", dx, dy)
        for j, obstacle in enumerate(scene.base.get("obstacles") or []):
            for m in range(len(obstacle["polygon"])):
                scene.move_point(f"obstacles[{j}].polygon[{m}]", dx, dy)

    return apply


def _relative_coefficient(name: str) -> Callable[[Scene, np.ndarray], None]:
    def apply(scene: Scene, x: np.ndarray) -> None:
        for path in _impact_coefficient_paths(scene.base, name):
            scene.mul(path, 1.0 + x)

    return apply


def _factor_coefficient(name: str) -> Callable[[Scene, np.ndarray], None]:
    def apply(scene: Scene, x: np.ndarray) -> None:
        for path in _impact_coefficient_paths(scene.base, name):
            scene.mul(path, x)

    return apply


def _cg_position(which: int) -> Callable[[Scene, np.ndarray], None]:
    def apply(scene: Scene, x: np.ndarray) -> None:
        i = _v1(scene.frame) if which == 1 else _v2(scene.base, scene.frame)
        _shift_cg(scene, i, x)

    return apply


def _masses_inverse(scene: Scene, x: np.ndarray) -> None:
    _scale_mass(scene, _v1(scene.frame), x)
    _scale_mass(scene, _v2(scene.base, scene.frame), -x)


def _masses_direct(scene: Scene, x: np.ndarray) -> None:
    _scale_mass(scene, _v1(scene.frame), x)
    v2 = _v2(scene.base, scene.frame)
    if v2 is not None:
        _scale_mass(scene, v2, x)


def _penetration_time(scene: Scene, x: np.ndarray) -> None:
    scene.set("contact.penetration_time", x)


def _velocities(scene: Scene, x: np.ndarray) -> None:
    for i in range(len(scene.base["vehicles"])):
        scene.mul(f"vehicles[{i}].initial.speed", 1.0 + x)


def _collision_point(axis: str) -> Callable[[Scene, np.ndarray], None]:
    def apply(scene: Scene, x: np.ndarray) -> None:
        f = scene.frame
        e = f.e_x if axis == "x" else f.e_y
        if f.explicit_index is not None:
            scene.move_point(f"impacts[{f.explicit_index}].point", x * e[0], x * e[1])
        else:
            scene.move_point("contact.point_offset", x * e[0], x * e[1])

    return apply


def _not_planar(scene: Scene, x: np.ndarray) -> None:  # pragma: no cover - never applied
    raise RuntimeError("collision point Z does not apply to the planar model")


def _overlap(scene: Scene, x: np.ndarray) -> None:
    # body 2 slides along the contact plane relative to body 1; the centre of the overlap
    # (the impulse point of an explicit impact) moves by half as much
    f = scene.frame
    t = f.tangent
    if f.partner_vehicle is not None:
        scene.translate_vehicle(f.partner_vehicle, x * t[0], x * t[1])
    else:
        scene.translate_vehicle(f.body1, -x * t[0], -x * t[1])
    if f.explicit_index is not None:
        sign = 1.0 if f.partner_vehicle is not None else -1.0
        scene.move_point(f"impacts[{f.explicit_index}].point", sign * 0.5 * x * t[0], sign * 0.5 * x * t[1])


def _plane_fixed(spec, frame):
    if frame is not None and frame.explicit_index is None:
        return ("detected impacts take their contact plane from the overlap; the spec can only fix it "
                "(contact.plane_angle) for every detected impact, so errors are measured from the run "
                "with the plane fixed at the reference's first-impact plane")
    return None


def _contact_on(spec, frame):
    if not (spec.get("contact") or {}).get("enabled", True):
        return "contact detection is off (penetration time only acts on detected impacts)"
    return _needs_impact(spec, frame)


def _planar(spec, frame):
    return "planar model: the impulse has no height"


_DEG = math.pi / 180.0
_R2D = 180.0 / math.pi

#: Study B's 20 parameters (Table 2) with its variation limits, in Table 2's order.
STUDY_B: tuple[Parameter, ...] = (
    Parameter("movement_direction", "vehicle movement direction", "offset", -4 * _DEG, 4 * _DEG, "angle", "deg", _R2D,
              "V1's velocity direction (initial course) turned, its heading kept",
              _movement_direction, _always, 1, 60),
    Parameter("slowing_down", "slowing down the vehicle", "offset", -1.0, 1.0, "acceleration", "m/s²", 1.0,
              "road and friction-zone mu changed by x/g, so a sliding vehicle's deceleration mu*g changes by x",
              _slowing_down, _always, 2, 10),
    Parameter("contact_plane_angle", "contact plane angle", "offset", -15 * _DEG, 15 * _DEG, "angle", "deg", _R2D,
              "plane angle of the first impact turned (detected impacts: the plane is fixed at the reference's plus x)",
              _contact_plane_angle, _needs_impact, 3, 80, _plane_fixed),
    Parameter("collision_angle", "collision angle", "offset", -6 * _DEG, 6 * _DEG, "angle", "deg", _R2D,
              "V2's initial pose and velocity rotated about the impulse point P",
              _collision_angle, _needs_impact, 4, 50),
    Parameter("cg_height_v1", "centre of gravity height, vehicle 1", "absolute", 0.40, 0.68, "length", "m", 1.0,
              "V1's CG height", _cg_height(1), _always, 5, 10),
    Parameter("cg_height_v2", "centre of gravity height, vehicle 2", "absolute", 0.40, 0.68, "length", "m", 1.0,
              "V2's CG height", _cg_height(2), _needs_v2, 6, 10),
    Parameter("collision_place_transverse", "collision place, transverse", "offset", -0.30, 0.30, "length", "m", 1.0,
              "the whole collision (vehicles, impulse points, fixed objects) moved on the road across V1's heading",
              _collision_place("y"), _needs_impact, 7, 90),
    Parameter("collision_place_longitudinal", "collision place, longitudinal", "offset", -0.50, 0.50, "length", "m", 1.0,
              "the whole collision moved on the road along V1's heading",
              _collision_place("x"), _needs_impact, 8, 90),
    Parameter("restitution", "restitution coefficient", "relative", -0.30, 0.30, "dimensionless", "%", 100.0,
              "restitution of every explicit impact and of detected impacts scaled by (1 + x)",
              _relative_coefficient("restitution"), _needs_impact, 9, 10),
    Parameter("cg_position_v1", "CG position from front axle, vehicle 1", "offset", -0.15, 0.15, "length", "m", 1.0,
              "V1's CG moved rearward by x inside its body (a + x; body and axles stay in place)",
              _cg_position(1), _always, 10, 20),
    Parameter("cg_position_v2", "CG position from front axle, vehicle 2", "offset", -0.15, 0.15, "length", "m", 1.0,
              "V2's CG moved rearward by x inside its body", _cg_position(2), _needs_v2, 11, 20),
    Parameter("inter_vehicle_friction", "inter-vehicle friction coefficient", "factor", 0.8, 1.2, "dimensionless", "×", 1.0,
              "inter-body friction of every impact multiplied by x (Table 2's 0.8–1.2 read as a factor)",
              _factor_coefficient("friction"), _needs_impact, 12, 10),
    Parameter("masses_inverse", "vehicle masses, inversely proportional", "offset", -140.0, 140.0, "mass", "kg", 1.0,
              "V1's mass + x, V2's mass − x (given yaw inertias scaled with the mass)",
              _masses_inverse, _needs_v2, 13, 10),
    Parameter("masses_direct", "vehicle masses, directly proportional", "offset", -100.0, 100.0, "mass", "kg", 1.0,
              "V1's and V2's masses + x (given yaw inertias scaled with the mass)",
              _masses_direct, _always, 14, 10),
    Parameter("penetration_time", "penetration (compression) time", "absolute", 0.02, 0.05, "time", "s", 1.0,
              "time from first contact to the impulse of detected impacts",
              _penetration_time, _contact_on, 15, 10),
    Parameter("collision_velocities", "collision velocities", "relative", -0.20, 0.20, "dimensionless", "%", 100.0,
              "every vehicle's initial speed scaled by (1 + x)", _velocities, _always, 16, 10),
    Parameter("collision_point_x", "collision point, X", "offset", -0.24, 0.24, "length", "m", 1.0,
              "impulse point of the first impact moved along V1's heading (detected impacts: contact.point_offset)",
              _collision_point("x"), _needs_impact, 17, 70),
    Parameter("collision_point_y", "collision point, Y", "offset", -0.24, 0.24, "length", "m", 1.0,
              "impulse point moved across V1's heading", _collision_point("y"), _needs_impact, 18, 70),
    Parameter("collision_point_z", "collision point, Z", "absolute", 0.40, 0.60, "length", "m", 1.0,
              "not applicable: the planar model has no impulse height", _not_planar, _planar, 19, 0),
    Parameter("overlapping_width", "overlapping width", "offset", -1.0, 1.0, "length", "m", 1.0,
              "V2 moved along the contact plane relative to V1 (an explicit impulse point by x/2)",
              _overlap, _needs_impact, 20, 65),
)

#: Keys of :data:`STUDY_B`, in Table 2's order.
STUDY_B_KEYS: tuple[str, ...] = tuple(p.key for p in STUDY_B)


def study_b_parameters() -> list[Parameter]:
    """A fresh list of study B's 20 parameters with Table 2's limits."""
    return list(STUDY_B)


def path_parameter(spec_paths: Sequence[str], *, label: str, low: float, high: float,
                   mode: str = "absolute", kind: str = "dimensionless", key: str | None = None,
                   unit: str = "", scale: float = 1.0) -> Parameter:
    """A user parameter that sets the spec paths ``spec_paths`` (from a case path)."""
    if mode not in ("offset", "relative", "factor", "absolute"):
        raise ValueError(f"mode must be offset, relative, factor or absolute, got {mode!r}")
    paths = list(spec_paths)

    def apply(scene: Scene, x: np.ndarray) -> None:
        for p in paths:
            if mode == "absolute":
                scene.set(p, x)
            elif mode == "offset":
                scene.add(p, x)
            elif mode == "relative":
                scene.mul(p, 1.0 + x)
            else:
                scene.mul(p, x)

    if mode == "relative":
        unit, scale = "%", 100.0
    return Parameter(key or label, label, mode, float(low), float(high), kind, unit, scale,
                     f"{', '.join(paths)} ({mode})", apply, _always, None, 100)


def apply_all(scene: Scene, parameters: Sequence[Parameter], levels: np.ndarray) -> None:
    """Apply every parameter's column of ``levels`` (n, P) to ``scene``, in ``order``."""
    order = sorted(range(len(parameters)), key=lambda j: (parameters[j].order, j))
    for j in order:
        parameters[j].apply(scene, levels[:, j])
