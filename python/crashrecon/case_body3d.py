"""The case file's `vehicles[].body3d` section: the parameters of the 3D vehicle model
(`dynamics: 3d`, `crates/crashrecon-core/src/vehicle3d.rs`, design in docs/vehicle-3d.md).

Every value is optional: the engine estimates what is left out and says so in the report
(the estimates and their sources are in the core module's header and docs/vehicle-3d.md;
they are not re-typed here)."""

from __future__ import annotations

from typing import Any, Optional

from pydantic import Field

from .case_fields import Q, _Model


class AxleSuspension(_Model):
    """One axle's suspension, per wheel: a spring in series with the tire's vertical rate, a
    damper, a bump stop, an anti-roll bar and the roll-centre height where the corner's
    forces act on the body."""

    spring_rate: Optional[Q("stiffness", gt=0, le=1e8)] = Field(None, description="Spring rate at the wheel (wheel rate) (default: from a ride frequency of 1.2 Hz of the corner's static mass, Gillespie 1992).")
    damping: Optional[Q("damping", ge=0, le=1e7)] = Field(None, description="Damping at the wheel (default: damping ratio 0.3, Gillespie 1992).")
    tire_rate: Optional[Q("stiffness", gt=0, le=1e9)] = Field(None, description="Tire vertical stiffness, in series with the spring (default: 411 kN/m, the LFDM Sedan's).")
    bump_travel: Optional[Q("length", gt=0, le=1)] = Field(None, description="Spring compression from static ride to the bump stop (default: 0.08 m, an assumption).")
    bump_rate: Optional[Q("stiffness", ge=0, le=1e9)] = Field(None, description="Bump-stop rate beyond `bump_travel` (default: 10 x the spring rate, an assumption).")
    anti_roll_rate: Q("stiffness", ge=0, le=1e8) = Field(0.0, description="Anti-roll bar rate at the wheels: force k (s_left - s_right) on each side (default: none).")
    roll_centre_height: Q("length", ge=0, le=3) = Field(0.0, description="Roll-centre height above the ground at static ride: where the corner's forces act on the body (default: 0, at the ground).")


class Body3d(_Model):
    """Parameters of the 3D vehicle model (`dynamics: 3d`): inertia about roll and pitch,
    the suspension of each axle, and the body box that meets the ground in a rollover."""

    roll_inertia: Optional[Q("inertia", gt=0, le=1e8)] = Field(None, description="Roll moment of inertia about the CG (default: 0.239 x the yaw inertia, the ratio of the Chrono/LFDM Sedan).")
    pitch_inertia: Optional[Q("inertia", gt=0, le=1e8)] = Field(None, description="Pitch moment of inertia about the CG (default: 0.901 x the yaw inertia, the ratio of the Chrono/LFDM Sedan).")
    front: AxleSuspension = Field(default_factory=AxleSuspension, description="Front axle suspension.")
    rear: AxleSuspension = Field(default_factory=AxleSuspension, description="Rear axle suspension.")
    body_height: Optional[Q("length", gt=0, le=10)] = Field(None, description="Roof height above the ground at static ride (default: 1.45 m, an assumption).")
    ground_clearance: Optional[Q("length", ge=0, le=3)] = Field(None, description="Underbody height above the ground at static ride (default: 0.15 m, an assumption).")
    body_friction: Optional[Q("dimensionless", ge=0, le=3)] = Field(None, description="Friction of the body sliding on the ground in a rollover (default: 0.5, an assumption).")


def _default_text(description: str) -> str:
    start = description.find("(default: ")
    return description[start + len("(default: "):description.rfind(")")] if start >= 0 else "estimated by the engine"


def body3d_estimates(b: Optional[Body3d], where: str) -> list[dict[str, Any]]:
    """The 3D values a vehicle leaves to the engine's estimates, as `applied_defaults`
    entries (``{"field", "value": None, "origin": "engine: …"}``)."""
    b = b or Body3d()
    out = []
    for name, f in Body3d.model_fields.items():
        value = getattr(b, name)
        if isinstance(value, AxleSuspension):
            for sub, g in AxleSuspension.model_fields.items():
                if getattr(value, sub) is None:
                    out.append({"field": f"{where}.{name}.{sub}", "value": None, "origin": f"engine: {_default_text(g.description or '')}"})
        elif value is None:
            out.append({"field": f"{where}.{name}", "value": None, "origin": f"engine: {_default_text(f.description or '')}"})
    return out


def body3d_spec(b: Optional[Body3d]) -> dict[str, Any]:
    """The core's `Body3dSpec` (SI) of a case's `body3d` section (`None`: all estimated)."""
    b = b or Body3d()

    def axle(a: AxleSuspension) -> dict[str, Any]:
        return {
            "spring_rate": a.spring_rate,
            "damping": a.damping,
            "tire_rate": a.tire_rate,
            "bump_travel": a.bump_travel,
            "bump_rate": a.bump_rate,
            "anti_roll_rate": a.anti_roll_rate,
            "roll_centre_height": a.roll_centre_height,
        }

    return {
        "roll_inertia": b.roll_inertia,
        "pitch_inertia": b.pitch_inertia,
        "front": axle(b.front),
        "rear": axle(b.rear),
        "body_height": b.body_height,
        "ground_clearance": b.ground_clearance,
        "body_friction": b.body_friction,
    }
