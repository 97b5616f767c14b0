"""Engine scenarios (core specs, ISO 8855, SI) built from a RICSAC data file.

Vehicles: mass and yaw inertia of the test (App. D), the App. D outline (length, width,
CG-to-front-bumper distance), and from the vehicle database record named in the file the
values no source gives: wheelbase, CG-to-front-axle distance, tracks, CG height, tire
α_max (estimates, ``docs/vehicles.md``). Two layouts:

* :func:`impulse_layout` — frame ``vossou2018``, for the impulse-level tables: headings
  from Vossou's axis angles, positions from Day 2004 where the test has them, otherwise the
  second vehicle placed so that the two crush centroids coincide.
* :func:`trajectory_layout` — the Day 2004 site frame mapped to ISO (``frames.day_to_iso``),
  for the trajectories to rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..vehicles import load_database
from .data import RicsacTest, TestVehicle
from .frames import day_to_iso, day_to_vossou
from .impulse_point import body_to_world, crush_centroid_body, plane_tangent_angle

__all__ = ["Layout", "damage_wheels", "impulse_layout", "scenario", "trajectory_layout", "vehicle_spec"]


@dataclass(frozen=True)
class Layout:
    """Poses, speeds and the impulse of one test in one frame.

    ``poses``: per vehicle (x, y, heading in degrees); ``courses``: direction of the CG
    velocity (degrees); ``speeds`` (m/s); ``point``: impulse point (m); ``tangent_deg``:
    contact-plane tangent; ``centroid_gap``: distance between the two vehicles' crush
    centroids (m, 0 when one was placed on the other); ``frame``: ``vossou2018`` or ``iso``.
    """

    frame: str
    poses: tuple[tuple[float, float, float], tuple[float, float, float]]
    courses: tuple[float, float]
    speeds: tuple[float, float]
    point: tuple[float, float]
    tangent_deg: float
    centroid_gap: float
    placed: bool


def _axis_heading(test: RicsacTest, role: str) -> tuple[float, float]:
    """(heading, course) in the vossou2018 frame, degrees.

    The axis angle θ is modulo 180°: the heading is θ or θ + 180°, whichever is nearer the
    direction of the measured pre-impact velocity (for a stationary car: nearer the other
    car's heading, since the RICSAC target cars face the same way as the bullet or across).
    """
    theta = test.axis_angle_deg(role)
    v = test.velocities(role, "initial")
    if math.hypot(v[0], v[1]) > 1e-6:
        course = math.degrees(math.atan2(v[1], v[0]))
        ref = course
    else:
        other = "v1" if role == "v2" else "v2"
        ov = test.velocities(other, "initial")
        course = None
        ref = math.degrees(math.atan2(ov[1], ov[0]))
    heading = min((theta, theta + 180.0), key=lambda h: abs(math.remainder(h - ref, 360.0)))
    return heading, (course if course is not None else heading)


def impulse_layout(test: RicsacTest) -> Layout:
    """The impulse geometry in the ``vossou2018`` frame (tests with measured velocities)."""
    h1, c1 = _axis_heading(test, "v1")
    h2, c2 = _axis_heading(test, "v2")
    v1, v2 = test.vehicle("v1"), test.vehicle("v2")
    k1, k2 = crush_centroid_body(v1), crush_centroid_body(v2)
    s1 = float(np.hypot(*test.velocities("v1", "initial")[:2]))
    s2 = float(np.hypot(*test.velocities("v2", "initial")[:2]))
    if test.has_geometry:
        # Day's measured CG positions; the impulse point midway between the two centroids
        x1, y1, _ = day_to_vossou(*_day_impact(test, "v1"))
        x2, y2, _ = day_to_vossou(*_day_impact(test, "v2"))
        p1 = body_to_world((k1.x, k1.y), (x1, y1), h1)
        p2 = body_to_world((k2.x, k2.y), (x2, y2), h2)
        point = 0.5 * (p1 + p2)
        gap = float(np.linalg.norm(p1 - p2))
        poses = ((x1, y1, h1), (x2, y2, h2))
        placed = False
    else:
        # vehicle 1 at the origin; vehicle 2 so that its centroid falls on vehicle 1's
        point = body_to_world((k1.x, k1.y), (0.0, 0.0), h1)
        off = body_to_world((k2.x, k2.y), (0.0, 0.0), h2)
        x2, y2 = point - off
        poses = ((0.0, 0.0, h1), (float(x2), float(y2), h2))
        gap = 0.0
        placed = True
    tangent = plane_tangent_angle(test.group, h1, h2, v2.damage.face)
    return Layout("vossou2018", poses, (c1, c2), (s1, s2), (float(point[0]), float(point[1])), tangent, gap, placed)


def _day_impact(test: RicsacTest, role: str) -> tuple[float, float, float]:
    p = test.day_pose(role, "impact")
    return p.x, p.y, p.heading_deg


def trajectory_layout(test: RicsacTest, speeds: tuple[float, float] | None = None) -> Layout:
    """Impact geometry in ISO (Day's site frame mirrored), speeds from the data file."""
    poses = tuple(day_to_iso(*_day_impact(test, r)) for r in ("v1", "v2"))
    v1, v2 = test.vehicle("v1"), test.vehicle("v2")
    k1, k2 = crush_centroid_body(v1), crush_centroid_body(v2)
    p1 = body_to_world((k1.x, k1.y), poses[0][:2], poses[0][2])
    p2 = body_to_world((k2.x, k2.y), poses[1][:2], poses[1][2])
    point = 0.5 * (p1 + p2)
    tangent = plane_tangent_angle(test.group, poses[0][2], poses[1][2], v2.damage.face)
    if speeds is None:
        speeds = (v1.impact_speed, v2.impact_speed)
    return Layout("iso", poses, (poses[0][2], poses[1][2]), tuple(speeds), (float(point[0]), float(point[1])),
                  tangent, float(np.linalg.norm(p1 - p2)), False)


def damage_wheels(vehicle: TestVehicle) -> list[int]:
    """The wheels (0 FL, 1 FR, 2 RL, 3 RR) that the damage can jam: both wheels of the
    damaged end for front or rear damage; for side damage the wheel of that side nearest the
    damage centre (offset D along the side, from the CG; the axle positions are the database
    estimates). One rule for every test (``settings.BlindSettings.damage_wheel_brake``)."""
    face = vehicle.damage.face
    if face == "front":
        return [0, 1]
    if face == "rear":
        return [2, 3]
    rec = load_database().get(vehicle.model)
    a = float(rec.si("cg_to_front_axle"))
    b = float(rec.si("wheelbase")) - a
    front, rear = (1, 3) if face == "right" else (0, 2)
    return [front if abs(a - vehicle.damage.offset) <= abs(-b - vehicle.damage.offset) else rear]


def vehicle_spec(vehicle: TestVehicle, pose: tuple[float, float, float], speed: float, course_deg: float,
                 rolling_resistance: float | None = None) -> dict[str, Any]:
    """Core vehicle spec: test mass/inertia/outline + database geometry estimates."""
    rec = load_database().get(vehicle.model)
    a = float(rec.si("cg_to_front_axle"))
    spec: dict[str, Any] = {
        "name": vehicle.name,
        "mass": vehicle.mass,
        "yaw_inertia": vehicle.yaw_inertia,
        "cg_to_front_axle": a,
        "wheelbase": float(rec.si("wheelbase")),
        "track_front": float(rec.si("track_front")),
        "track_rear": float(rec.si("track_rear")),
        "cg_height": float(rec.si("cg_height")),
        "outline": {"rectangle": {"length": vehicle.length, "width": vehicle.width,
                                  "front_overhang": vehicle.cg_to_front_bumper - a}},
        "rolling_resistance": float(rec.si("rolling_resistance") if rolling_resistance is None else rolling_resistance),
        "initial": {"x": pose[0], "y": pose[1], "heading": math.radians(pose[2]), "speed": float(speed),
                    "course": math.radians(course_deg), "yaw_rate": 0.0},
    }
    alpha = rec.si("alpha_max")
    if alpha is not None:
        spec["tires"] = [{"alpha_max": float(alpha)}]
    return spec


def scenario(test: RicsacTest, layout: Layout, *, restitution: float, friction: float, road_mu: float,
             t_max: float, contact: bool, rolling_resistance: tuple[float | None, float | None] = (None, None),
             record: bool = False, record_interval: float = 0.01) -> dict[str, Any]:
    """Core spec: both vehicles at the impact, one explicit impulse at t = 0."""
    vehicles = [vehicle_spec(test.vehicle(r), layout.poses[i], layout.speeds[i], layout.courses[i], rolling_resistance[i])
                for i, r in enumerate(("v1", "v2"))]
    return {
        "vehicles": vehicles,
        "road": {"mu": road_mu},
        "impacts": [{"vehicle": 0, "partner": {"vehicle": 1}, "time": 0.0, "point": list(layout.point),
                     "plane_angle": math.radians(layout.tangent_deg), "restitution": restitution, "friction": friction}],
        "contact": {"enabled": contact, "restitution": restitution, "friction": friction},
        "options": {"t_max": t_max, "record": record, "record_interval": record_interval},
    }

