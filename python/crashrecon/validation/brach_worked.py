"""Brach's worked sideswipe reconstruction through the engine's impulse step.

Source: R.M. Brach, R.M. Brach & K.J. Pongetti, "Analysis of High-Speed Sideswipe
Collisions Using Data from Small Overlap Tests", SAE 2014-01-0469, "Example
reconstruction" (Table 5 and Figure 14: a full-size pickup and a crossover utility in a
sideswipe, fitted with planar impact mechanics; the crossover's EDR gave its pre-crash
speed, 68.0 mph, and its longitudinal Δv, 32.5 km/h). The printed inputs and outputs are
in ``crashrecon/data/validation/brach2014/worked-examples.yaml`` (US customary units, as
printed).

:func:`golden_spec` places the two bodies as printed (the impulse point at the origin, CG at
distance d and angle φ from it in each body frame, heading θ) and gives Brach's fitted e and
μ/μ₀ as an explicit impact with ``impulse_ratio`` (Brach's law, ``collision::brach_pim`` in
the core). :func:`golden_sideswipe` compares every printed output with the engine's. The
yaw rates (a few °/s) are small differences of large moments r × P, so they are compared
within the range the printed angles' rounding allows (half their last digit, 0.005°).

The case file ``examples/edr/brach-sideswipe.yaml`` is the same crash written as a user
would write it (database vehicles with Brach's masses and inertias, the crossover's EDR as a
record); ``tests/python/test_brach_worked_example.py`` checks both.
"""

from __future__ import annotations

import itertools
import math
from importlib import resources
from typing import Any

import yaml

__all__ = ["ANGLE_ROUNDING_DEG", "FT", "LBF_S", "SLUG", "SLUG_FT2", "golden_sideswipe", "golden_spec",
           "load_worked_example"]

#: exact definitions: 1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N, 1 slug = 1 lbf s²/ft
FT = 0.3048
LBF_S = 4.4482216152605
SLUG = LBF_S / FT
SLUG_FT2 = SLUG * FT * FT

#: Half the last printed digit of the worked example's angles φ₁, φ₂, θ₂ (0.01°), degrees.
ANGLE_ROUNDING_DEG = 0.005


def load_worked_example() -> dict[str, Any]:
    """The worked sideswipe reconstruction (first document of the YAML file)."""
    text = resources.files("crashrecon").joinpath("data/validation/brach2014/worked-examples.yaml").read_text(encoding="utf-8")
    return next(yaml.safe_load_all(text))


def body_placement(ex: dict[str, Any], key: str, angle_shift: tuple[float, float] = (0.0, 0.0)) -> dict[str, float]:
    """CG position (m, impulse point at the origin), heading (rad), speed (m/s), course (rad)
    and yaw rate (rad/s) of ``vehicle1`` or ``vehicle2`` as printed; ``angle_shift`` adds
    (Δφ, Δθ), degrees. Vehicle 1 travels −x with θ₁ = 0 printed: its body frame is turned
    180° (Brach's figure A-1 measures θ₁ from its own axis)."""
    v = ex["vehicles"][key]
    vel = ex["initial_velocity_ftps"][key]
    heading = math.radians(v["theta"] + angle_shift[1]) + (math.pi if key == "vehicle1" else 0.0)
    d, phi = v["d"] * FT, math.radians(v["phi"] + angle_shift[0])
    # the impulse point (origin) lies at (d cos φ, d sin φ) in the body frame
    s, c = math.sin(heading), math.cos(heading)
    bx, by = d * math.cos(phi), d * math.sin(phi)
    return {"x": -(c * bx - s * by), "y": -(s * bx + c * by), "heading": heading,
            "speed": math.hypot(vel["vx"], vel["vy"]) * FT, "course": math.atan2(vel["vy"], vel["vx"]),
            "yaw_rate": math.radians(vel["omega_degps"])}


def contact_tangent(ex: dict[str, Any]) -> float:
    """The contact plane's tangent angle (rad from world +x): Brach's normal lies at Γ."""
    return math.radians(ex["fitted"]["Gamma_deg"]) + math.pi / 2


def golden_spec(ex: dict[str, Any], angle_shift: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> dict[str, Any]:
    """Core spec of the worked example at the instant of the impulse (impulse point at the
    origin; Brach's e and μ/μ₀ as an explicit impact); ``angle_shift`` adds (Δφ₁, Δφ₂, Δθ₂),
    degrees, to the printed angles."""
    shifts = {"vehicle1": (angle_shift[0], 0.0), "vehicle2": (angle_shift[1], angle_shift[2])}
    lengths = {"vehicle1": 5.8, "vehicle2": 4.7}  # the outlines only have to contain the CG
    vehicles = []
    for key in ("vehicle1", "vehicle2"):
        v = ex["vehicles"][key]
        place = body_placement(ex, key, shifts[key])
        length = lengths[key]
        vehicles.append({
            "name": key, "mass": v["mass"] * SLUG, "yaw_inertia": v["inertia"] * SLUG_FT2,
            "cg_to_front_axle": 1.3, "wheelbase": 3.0, "track_front": 1.6, "track_rear": 1.6,
            "outline": {"rectangle": {"length": length, "width": 1.9, "front_overhang": length - 1.3 - 3.0 + 0.2}},
            "initial": {k: place[k] for k in ("x", "y", "heading", "speed", "course", "yaw_rate")},
        })
    fit = ex["fitted"]
    return {
        "vehicles": vehicles,
        "impacts": [{"vehicle": 0, "partner": {"vehicle": 1}, "time": 0.0, "point": [0.0, 0.0],
                     "plane_angle": contact_tangent(ex), "restitution": fit["e"],
                     "impulse_ratio": fit["mu_pct_of_mu0"] / 100.0}],
        "contact": {"enabled": False},
        "options": {"t_max": 0.004, "record": False},
    }


def compare_impact(ex: dict[str, Any], im: dict[str, Any]) -> list[dict[str, Any]]:
    """Every printed output of the worked example beside the engine's value from impact
    record ``im`` (body 1 = the pickup): quantity, Brach's value, the engine's, error %."""
    b1, b2 = im["bodies"]
    n = im["normal"]
    t = (-n[1], n[0])
    p = im["impulse"]
    fin = ex["final_velocity_ftps"]
    kin = ex["results"]["kinetic_energy_ft_lb"]
    imp = ex["results"]["impulse_lb_s"]
    rows = [
        ("vehicle 1 Vx (ft/s)", fin["vehicle1"]["vx"], b1["velocity_after"][0] / FT),
        ("vehicle 1 Vy (ft/s)", fin["vehicle1"]["vy"], b1["velocity_after"][1] / FT),
        ("vehicle 1 Ω (deg/s)", fin["vehicle1"]["omega_degps"], math.degrees(b1["velocity_after"][2])),
        ("vehicle 2 Vx (ft/s)", fin["vehicle2"]["vx"], b2["velocity_after"][0] / FT),
        ("vehicle 2 Vy (ft/s)", fin["vehicle2"]["vy"], b2["velocity_after"][1] / FT),
        ("vehicle 2 Ω (deg/s)", fin["vehicle2"]["omega_degps"], math.degrees(b2["velocity_after"][2])),
        ("impulse Px (lb·s)", imp["Px"], p[0] / LBF_S),
        ("impulse Py (lb·s)", imp["Py"], p[1] / LBF_S),
        ("impulse Pn (lb·s)", imp["Pn"], (p[0] * n[0] + p[1] * n[1]) / LBF_S),
        ("impulse Pt (lb·s)", imp["Pt"], (p[0] * t[0] + p[1] * t[1]) / LBF_S),
        ("μ", ex["fitted"]["mu"], im["impulse_ratio"]),
        ("μ₀", ex["fitted"]["mu0"], im["critical_impulse_ratio"]),
        ("energy loss (ft·lb)", kin["loss"], im["energy_dissipated"] / (FT * LBF_S)),
    ]
    return [{"quantity": q, "brach": float(b), "engine": float(e), "error_pct": 100.0 * (e - b) / abs(b)}
            for q, b, e in rows]


def golden_sideswipe() -> dict[str, Any]:
    """Engine against Brach's worked sideswipe: every printed output with the engine's
    value and the relative error (``rows``), the largest relative error of the velocities,
    impulses, ratios and energy, and whether the yaw rates lie within the printed angles'
    rounding band."""
    from ..engine import simulate

    ex = load_worked_example()
    im = simulate(golden_spec(ex)).impacts[0]
    out = compare_impact(ex, im)
    h = ANGLE_ROUNDING_DEG
    yaws = []
    for shift in itertools.product((-h, h), repeat=3):
        r_im = simulate(golden_spec(ex, shift)).impacts[0]
        yaws.append([math.degrees(b["velocity_after"][2]) for b in r_im["bodies"]])
    for row, k in ((out[2], 0), (out[5], 1)):
        row["rounding_band"] = [min(y[k] for y in yaws), max(y[k] for y in yaws)]
        # the printed yaw rate itself carries ±0.005 °/s
        row["within_rounding"] = row["rounding_band"][0] - 0.005 <= row["brach"] <= row["rounding_band"][1] + 0.005
    rest = [r for r in out if "rounding_band" not in r]
    return {"rows": out, "max_abs_error_pct": max(abs(r["error_pct"]) for r in rest),
            "yaw_within_rounding": all(r["within_rounding"] for r in out if "rounding_band" in r),
            "sideswipe": bool(im["sideswipe"]), "impulse_ratio_fraction": im["impulse_ratio_fraction"]}
