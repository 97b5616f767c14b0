"""IIHS small-overlap validation: Brach's worked sideswipe as a golden test of the impulse
step (:mod:`.brach_worked`), and blind automatic contact on the 21 barrier tests (``crashrecon validate iihs``).

Source: R.M. Brach, R.M. Brach & K.J. Pongetti, *Analysis of High-Speed Sideswipe Collisions
Using Data from Small Overlap Tests*, SAE 2014-01-0469 (SAE Int. J. Trans. Safety 2(1)),
Appendix 2 (measured ΔV and yaw rates of 2012 IIHS small-overlap tests from 500 fps overhead
video, with Brach's fitted PIM parameters) and the "Example reconstruction" (Table 5, Figure
14). The data files (``crashrecon/data/validation/iihs/``) are transcriptions of those tables,
with their provenance in their headers.

**Frames.** The worked example: Brach's x, y are used as the engine's world X, Y; his angles
and yaw rates then agree with the engine's (checked: m·ΔV reproduces his printed impulse, and
r × P / I his printed yaw-rate changes, with vehicle 1 heading θ₁ + 180°, its impulse point at
(d cos φ, d sin φ) in its body frame). The barrier tests: the car heads +X with the barrier
on its left (driver) side; the measured ΔVx is the loss of forward speed, ΔVy the lateral
speed gained away from the barrier (−Y), Ω the post-impact yaw rate, positive
counter-clockwise: the nose turns towards the struck side (the car pivots about the barrier
corner; Brach's CF11002 parameters give the same sign in PIM).

**Blind runs.** Nothing fitted: the vehicle class record of the database for the IIHS
vehicle type, the impact speed v₀ of the test, no braking, a rigid barrier covering the
test's overlap of the car's width from its left side (flat barriers as a 1 m deep wall, poles
as a 16-gon of the pole diameter), automatic contact with the engine's default contact
parameters. ΔV and Ω are read after the last impulse exchanged with the barrier in the first
0.5 s (the video measures the whole contact).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from importlib import resources
from typing import Any, Callable

import numpy as np

from .brach_worked import FT, golden_sideswipe, load_worked_example

__all__ = ["BarrierTest", "VEHICLE_CLASS", "barrier_case", "golden_sideswipe", "load_barrier_tests",
           "load_worked_example", "run_barrier", "run_iihs"]

#: IIHS vehicle type → vehicle database class record (the blind runs' only vehicle data).
#: There is no minivan record; the mid-size SUV record (mass and size closest) stands in.
VEHICLE_CLASS = {
    "Sedan": "generic-intermediate",
    "Subcompact": "generic-subcompact",
    "Minivan": "generic-suv",
    "Pickup Truck": "generic-pickup",
}

#: Where a blind run reads the outcome: impulses with the barrier up to this time, s.
CONTACT_WINDOW = 0.5


def _data(name: str):
    return resources.files("crashrecon").joinpath("data", "validation", "iihs", name)


@dataclass(frozen=True)
class BarrierTest:
    """One barrier row of Brach et al.'s Appendix 2 (SI: m/s, rad/s; Brach's fit as printed)."""

    iihs_id: str
    vehicle: str
    vehicle_type: str
    barrier: str
    overlap: float            # fraction of the car's width
    v0: float                 # impact speed, m/s
    dvx: float                # measured loss of forward speed, m/s
    dvy: float                # measured lateral speed away from the barrier, m/s
    omega: float              # measured post-impact yaw rate, rad/s (see module docstring)
    fit_e: float
    fit_mu_fraction: float    # μ/μ₀
    sideswipe: bool
    outlier: bool

    @property
    def pole_diameter(self) -> float | None:
        """Pole diameter (m) for a pole test, else None."""
        if "pole" not in self.barrier:
            return None
        return float(self.barrier.split("cm")[0].strip()) / 100.0


def load_barrier_tests() -> list[BarrierTest]:
    """The barrier rows of ``barrier.csv`` (the CF11006 outlier, excluded by the authors,
    is kept and flagged)."""
    text = _data("barrier.csv").read_text(encoding="utf-8")
    rows = csv.DictReader(io.StringIO("\n".join(line for line in text.splitlines() if not line.startswith("#"))))
    out = []
    for r in rows:
        out.append(BarrierTest(
            iihs_id=r["iihs_id"], vehicle=f'{r["model_year"]} {r["vehicle"]}', vehicle_type=r["vehicle_type"],
            barrier=r["barrier"], overlap=float(r["overlap_pct"]) / 100.0, v0=float(r["v0_fps"]) * FT,
            dvx=float(r["dVx_fps"]) * FT, dvy=float(r["dVy_fps"]) * FT, omega=math.radians(float(r["Omega_degps"])),
            fit_e=float(r["e"]), fit_mu_fraction=float(r["mu_pct_mu0"]) / 100.0,
            sideswipe=r["sideswipe"] == "1", outlier=r["outlier"] == "1"))
    return out


#: IIHS vehicle-to-vehicle test cars → vehicle database class record. Every car of these
#: tests (Ford Taurus, Ford Fusion, Mitsubishi Galant, Volvo S60) is a mid-size sedan.
V2V_CLASS = "generic-intermediate"


@dataclass(frozen=True)
class VehicleToVehicleCar:
    """One car of a vehicle-to-vehicle row of Brach et al.'s Appendix 2 (SI)."""

    iihs_id: str              # test id with the a/b suffix
    vehicle: str
    overlap: float | None     # fraction of the car's width; None for the 15° oblique tests
    v0: float                 # impact speed, m/s
    dv: float                 # measured |ΔV|, m/s
    omega: float              # measured post-impact yaw rate, rad/s (magnitude as printed)
    sideswipe: bool


def load_vehicle_to_vehicle_tests() -> list[tuple[VehicleToVehicleCar, VehicleToVehicleCar]]:
    """The vehicle-to-vehicle rows of ``vehicle-to-vehicle.csv``, paired by test (a, b)."""
    text = _data("vehicle-to-vehicle.csv").read_text(encoding="utf-8")
    rows = csv.DictReader(io.StringIO("\n".join(line for line in text.splitlines() if not line.startswith("#"))))
    cars = []
    for r in rows:
        overlap = float(r["overlap"].rstrip("%")) / 100.0 if r["overlap"].endswith("%") else None
        cars.append(VehicleToVehicleCar(
            iihs_id=r["iihs_id"], vehicle=r["vehicle"], overlap=overlap, v0=float(r["v0_fps"]) * FT,
            dv=float(r["dV_fps"]) * FT, omega=math.radians(float(r["Omega_degps"])), sideswipe=r["sideswipe"] == "1"))
    pairs = []
    for a, b in zip(cars[::2], cars[1::2]):
        if not (a.iihs_id.endswith("a") and b.iihs_id.endswith("b") and a.iihs_id[:-1] == b.iihs_id[:-1]):
            raise ValueError(f"vehicle-to-vehicle.csv: rows {a.iihs_id} and {b.iihs_id} are not the a/b cars of one test")
        pairs.append((a, b))
    return pairs


# ---------------------------------------------------------------------------------------
# blind barrier runs
# ---------------------------------------------------------------------------------------

def barrier_case(test: BarrierTest, contact: dict[str, Any] | None = None) -> dict[str, Any]:
    """The case file (``crashrecon/1`` dict) of a blind barrier run."""
    from ..vehicles import VehicleDatabase

    model = VEHICLE_CLASS[test.vehicle_type]
    rec = VehicleDatabase().get(model)
    width = float(rec.si("width"))
    to_front = float(rec.si("front_overhang")) + float(rec.si("cg_to_front_axle"))
    left = width / 2
    inner = left - test.overlap * width       # the barrier's inner edge
    gap = 0.3                                 # bumper to barrier face at t = 0, m
    if test.pole_diameter is None:
        polygon = [[0.0, inner], [1.0, inner], [1.0, inner + 10.0], [0.0, inner + 10.0]]
    else:
        r = test.pole_diameter / 2
        cx, cy = r, inner + r
        polygon = [[cx + r * math.cos(2 * math.pi * k / 16 + math.pi), cy + r * math.sin(2 * math.pi * k / 16 + math.pi)]
                   for k in range(16)]
    return {
        "schema": "crashrecon/1",
        "name": f"IIHS {test.iihs_id} blind",
        "vehicles": [{"model": model, "name": test.vehicle,
                      "initial": {"x": f"{-(to_front + gap)} m", "y": "0 m", "heading": "0 deg", "speed": f"{test.v0} m/s"}}],
        "obstacles": [{"name": test.barrier, "polygon": polygon}],
        "contact": {"enabled": True} | (contact or {}),
        "simulation": {"t_max": "1.0 s", "record_interval": "10 ms"},
    }


def _after_contact(res: Any, vehicle: int) -> tuple[list[float], list[float], int, Any] | None:
    """Velocity [V_X, V_Y, r] of ``vehicle`` before its first impulse and after its contact
    within :data:`CONTACT_WINDOW` (the last impulse, or the end of a sustained contact after
    it, whichever is later), the impulse count and the first impulse record."""
    impacts = [im for im in res.impacts if im["time"] <= CONTACT_WINDOW + 1e-9
               and vehicle in [b["vehicle"] for b in im["bodies"]]]
    if not impacts:
        return None
    j0 = [b["vehicle"] for b in impacts[0]["bodies"]].index(vehicle)
    j1 = [b["vehicle"] for b in impacts[-1]["bodies"]].index(vehicle)
    before = impacts[0]["bodies"][j0]["velocity_before"]
    after = impacts[-1]["bodies"][j1]["velocity_after"]
    ends = [c["end"] for c in res.contacts or [] if c["start"] <= CONTACT_WINDOW + 1e-9
            and c["end"] > impacts[-1]["time"]
            and (c["vehicle"] == vehicle or c["partner"].get("vehicle") == vehicle)]
    if ends:
        # the recorded state just after the sustained contact ends
        time = res.history["time"]
        k = min(int(np.searchsorted(time, max(ends) + 1e-9)), len(time) - 1)
        after = [float(v) for v in res.history["velocity"][vehicle, k]]
    return before, after, len(impacts), impacts[0]


def run_barrier(test: BarrierTest, contact: dict[str, Any] | None = None) -> dict[str, Any]:
    """Simulated ΔVx, ΔVy (signs as measured), Ω and the impulse count of one blind run."""
    from ..case import parse_case
    from ..compile import compile_case
    from ..engine import simulate

    spec = compile_case(parse_case(barrier_case(test, contact)))
    got = _after_contact(simulate(spec), 0)
    if got is None:
        return {"dvx": 0.0, "dvy": 0.0, "omega": 0.0, "impulses": 0, "sideswipe": None, "impulse_ratio_fraction": None}
    v0, v1, count, first = got
    return {"dvx": v0[0] - v1[0], "dvy": -(v1[1] - v0[1]), "omega": v1[2], "impulses": count,
            "sideswipe": bool(first["sideswipe"]), "impulse_ratio_fraction": first["impulse_ratio_fraction"]}


# ---------------------------------------------------------------------------------------
# blind vehicle-to-vehicle runs
# ---------------------------------------------------------------------------------------

def vehicle_to_vehicle_case(a: VehicleToVehicleCar, b: VehicleToVehicleCar,
                            contact: dict[str, Any] | None = None) -> dict[str, Any]:
    """The case file of a blind vehicle-to-vehicle run: car a heads +X, car b −X (head-on),
    their left (driver) front corners overlapping by the test's share of a's width, each at
    its impact speed, 0.3 m apart at t = 0."""
    from ..vehicles import VehicleDatabase

    rec = VehicleDatabase().get(V2V_CLASS)
    width = float(rec.si("width"))
    to_front = float(rec.si("front_overhang")) + float(rec.si("cg_to_front_axle"))
    y_b = width / 2 - a.overlap * width + width / 2   # b's left side at a's left side − overlap
    gap = 0.3
    return {
        "schema": "crashrecon/1",
        "name": f"IIHS {a.iihs_id[:-1]} blind",
        "vehicles": [
            {"model": V2V_CLASS, "name": f"{a.vehicle} (a)",
             "initial": {"x": f"{-(to_front + gap / 2)} m", "y": "0 m", "heading": "0 deg", "speed": f"{a.v0} m/s"}},
            {"model": V2V_CLASS, "name": f"{b.vehicle} (b)",
             "initial": {"x": f"{to_front + gap / 2} m", "y": f"{y_b} m", "heading": "180 deg", "speed": f"{b.v0} m/s"}},
        ],
        "contact": {"enabled": True} | (contact or {}),
        "simulation": {"t_max": "1.0 s", "record_interval": "10 ms"},
    }


def run_vehicle_to_vehicle(a: VehicleToVehicleCar, b: VehicleToVehicleCar,
                           contact: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """Simulated |ΔV| and Ω (positive counter-clockwise: towards the struck left side) of
    both cars of one blind run."""
    from ..case import parse_case
    from ..compile import compile_case
    from ..engine import simulate

    res = simulate(compile_case(parse_case(vehicle_to_vehicle_case(a, b, contact))))
    out = []
    for i in (0, 1):
        got = _after_contact(res, i)
        if got is None:
            out.append({"dv": 0.0, "omega": 0.0, "impulses": 0, "sideswipe": None, "impulse_ratio_fraction": None})
            continue
        v0, v1, count, first = got
        out.append({"dv": math.hypot(v1[0] - v0[0], v1[1] - v0[1]), "omega": v1[2], "impulses": count,
                    "sideswipe": bool(first["sideswipe"]), "impulse_ratio_fraction": first["impulse_ratio_fraction"]})
    return out


def _err(sim: float, meas: float) -> float:
    return 100.0 * (sim - meas) / abs(meas)


def run_iihs(contact: dict[str, Any] | None = None, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """The IIHS report dict: the golden test and the blind barrier table with statistics
    (the authors' outlier CF11006 listed, not counted)."""
    golden = golden_sideswipe()
    rows = []
    for test in load_barrier_tests():
        if progress:
            progress(f"IIHS {test.iihs_id}")
        sim = run_barrier(test, contact)
        rows.append({
            "iihs_id": test.iihs_id, "vehicle": test.vehicle, "class_record": VEHICLE_CLASS[test.vehicle_type],
            "barrier": test.barrier, "overlap": test.overlap, "v0": test.v0, "sideswipe_measured": test.sideswipe,
            "outlier": test.outlier,
            "measured": {"dvx": test.dvx, "dvy": test.dvy, "omega": test.omega},
            "simulated": sim,
            "error_pct": {"dvx": _err(sim["dvx"], test.dvx), "dvy": _err(sim["dvy"], test.dvy),
                          "omega": _err(sim["omega"], test.omega)},
            "yaw_sign_right": sim["omega"] > 0,
        })
    counted = [r for r in rows if not r["outlier"]]
    stats = {}
    for k in ("dvx", "dvy", "omega"):
        errs = [abs(r["error_pct"][k]) for r in counted]
        stats[k] = {"mean_abs_error_pct": sum(errs) / len(errs), "max_abs_error_pct": max(errs),
                    "mean_error_pct": sum(r["error_pct"][k] for r in counted) / len(counted)}
    v2v = _vehicle_to_vehicle_rows(contact, progress)
    run = [r for r in v2v if r["simulated"] is not None]
    v2v_stats = {}
    for k in ("dv", "omega"):
        errs = [r["error_pct"][k] for r in run]
        v2v_stats[k] = ({"mean_abs_error_pct": sum(abs(e) for e in errs) / len(errs),
                         "max_abs_error_pct": max(abs(e) for e in errs),
                         "mean_error_pct": sum(errs) / len(errs)} if errs else None)
    return {"schema": "crashrecon-iihs-report/1", "golden": golden, "barrier": rows, "statistics": stats,
            "tests_counted": len(counted), "yaw_sign_right": sum(r["yaw_sign_right"] for r in counted),
            "vehicle_to_vehicle": v2v, "vehicle_to_vehicle_statistics": v2v_stats,
            "vehicle_to_vehicle_cars_run": len(run),
            "vehicle_to_vehicle_yaw_sign_right": sum(r["yaw_sign_right"] for r in run),
            "contact": contact or {}}


def _vehicle_to_vehicle_rows(contact: dict[str, Any] | None, progress: Callable[[str], None] | None) -> list[dict[str, Any]]:
    """One row per car of the vehicle-to-vehicle tests; the 15° oblique tests (no overlap
    given) are listed without a run."""
    rows = []
    for a, b in load_vehicle_to_vehicle_tests():
        if progress:
            progress(f"IIHS {a.iihs_id[:-1]}")
        sims = run_vehicle_to_vehicle(a, b, contact) if a.overlap is not None else [None, None]
        for car, sim in zip((a, b), sims):
            rows.append({
                "iihs_id": car.iihs_id, "vehicle": car.vehicle, "class_record": V2V_CLASS, "overlap": car.overlap,
                "v0": car.v0, "sideswipe_measured": car.sideswipe,
                "measured": {"dv": car.dv, "omega": car.omega},
                "simulated": sim,
                "error_pct": None if sim is None else {"dv": _err(sim["dv"], car.dv), "omega": _err(sim["omega"], car.omega)},
                "yaw_sign_right": None if sim is None else sim["omega"] > 0,
                "not_run": None if sim is not None else "15° oblique: the paper gives no overlap to place the cars by",
            })
    return rows


# ---------------------------------------------------------------------------------------
# report
# ---------------------------------------------------------------------------------------

def _f(x: float | None, nd: int = 1) -> str:
    return "–" if x is None else f"{x:.{nd}f}"


def render_markdown(rep: dict[str, Any]) -> str:
    """``iihs.md`` from the report dict."""
    g = rep["golden"]
    st = rep["statistics"]
    lines = [
        "# Validation: IIHS small-overlap tests (Brach, Brach & Pongetti, SAE 2014-01-0469)",
        "",
        "Regenerate with `crashrecon validate iihs -o docs/validation` (seconds). Data:",
        "`python/crashrecon/data/validation/iihs/` (transcribed from the paper's Appendix 2 and its",
        "worked example; provenance in the file headers). Frames and rules: "
        "`python/crashrecon/validation/iihs.py`.",
        "",
        "## Golden test: Brach's worked sideswipe through the engine's impulse step",
        "",
        "Brach's inputs (masses, yaw inertias, impulse-point distances d and angles φ, headings θ,",
        "crush-plane angle Γ, e = 0.158, μ/μ₀ = 70.8 %) as one explicit impact with",
        "`impulse_ratio: 0.708`; the engine's post-impact state against his printed PIM outputs.",
        "",
        "| quantity | Brach (PIM) | engine | error |",
        "|---|---:|---:|---:|",
    ]
    for r in g["rows"]:
        band = ""
        if "rounding_band" in r:
            lo, hi = r["rounding_band"]
            band = f" (engine {lo:.3f} … {hi:.3f} with φ, θ ± 0.005°)"
        lines.append(f"| {r['quantity']} | {r['brach']:.3f} | {r['engine']:.3f}{band} | {r['error_pct']:+.2f} % |")
    lines += [
        "",
        f"Velocities, impulse components, μ, μ₀ and the energy loss: largest |error| {g['max_abs_error_pct']:.2f} %. "
        "The two yaw rates (a few °/s) are small differences of large moments r × P, so the printed angles' "
        "last digit (0.01°) moves them by about 1–3 %: Brach's values lie inside the engine's range for "
        f"φ₁, φ₂, θ₂ ± 0.005°: {g['yaw_within_rounding']}. The engine classes the impact as a sideswipe: "
        f"{g['sideswipe']}, μ/μ₀ = {_f(g['impulse_ratio_fraction'], 3)}.",
        "",
        "## Blind: automatic contact with the engine defaults on the barrier tests",
        "",
        "Each test: the database class record for its vehicle type, its impact speed, no braking,",
        "a rigid barrier covering its overlap of the car's width on the left (driver) side, automatic",
        "contact with the default parameters" + (f" and `{rep['contact']}`" if rep["contact"] else "") +
        " (ε 0.1, μ 0.5, penetration time 50 ms). ΔVx = loss of forward speed, ΔVy = lateral speed",
        "away from the barrier, Ω = yaw rate after the last impulse with the barrier within 0.5 s,",
        "positive counter-clockwise (the nose turns towards the struck side). Errors are relative",
        "to the measured value. CF11006 is the authors' outlier (e = 0.555): listed, not counted.",
        "",
        "| test | vehicle (record) | barrier | overlap | v0 m/s | ΔVx meas / sim m/s | err | ΔVy meas / sim | err "
        "| Ω meas / sim °/s | err | impulses | sideswipe meas / sim |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in rep["barrier"]:
        m, s, e = r["measured"], r["simulated"], r["error_pct"]
        ss = "–" if s["sideswipe"] is None else ("yes" if s["sideswipe"] else "no")
        name = f"{r['iihs_id']}{' (outlier)' if r['outlier'] else ''}"
        lines.append(
            f"| {name} | {r['vehicle']} ({r['class_record']}) | {r['barrier']} | {100 * r['overlap']:.0f} % | {r['v0']:.2f} "
            f"| {m['dvx']:.2f} / {s['dvx']:.2f} | {e['dvx']:+.1f} % | {m['dvy']:.2f} / {s['dvy']:.2f} | {e['dvy']:+.1f} % "
            f"| {math.degrees(m['omega']):.0f} / {math.degrees(s['omega']):.0f} | {e['omega']:+.1f} % | {s['impulses']} "
            f"| {'yes' if r['sideswipe_measured'] else 'no'} / {ss} |")
    lines += [
        "",
        f"Over the {rep['tests_counted']} counted tests: yaw sign right on {rep['yaw_sign_right']} of "
        f"{rep['tests_counted']}.",
        "",
        "| | mean \\|error\\| | max \\|error\\| | mean error (bias) |",
        "|---|---:|---:|---:|",
    ]
    for k, label in (("dvx", "ΔVx"), ("dvy", "ΔVy"), ("omega", "Ω")):
        lines.append(f"| {label} | {st[k]['mean_abs_error_pct']:.1f} % | {st[k]['max_abs_error_pct']:.1f} % "
                     f"| {st[k]['mean_error_pct']:+.1f} % |")
    lines += [
        "",
        "Targets (issue 16): yaw sign right on every test, mean |error| ≤ 10 % on ΔVx and ≤ 20 % on Ω.",
        "",
        "## Blind: automatic contact with the engine defaults on the vehicle-to-vehicle tests",
        "",
        f"Each test: two `{V2V_CLASS}` class records (every car of these tests is a mid-size sedan),",
        "head-on, car a heading +X and car b −X, their left (driver) front corners overlapping by the",
        "test's share of the width, each at its impact speed, no braking, automatic contact with the",
        "default parameters. |ΔV| = change of the CG velocity, Ω = yaw rate after the contact (the last",
        "impulse, or the end of a sustained contact after it) within 0.5 s, positive counter-clockwise",
        "(towards the struck left side; the paper prints magnitudes). The two 15° oblique tests give no",
        "overlap and are listed without a run.",
        "",
        "| test | vehicle (record) | overlap | v0 m/s | \\|ΔV\\| meas / sim m/s | err | Ω meas / sim °/s | err "
        "| impulses | sideswipe meas / sim |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in rep.get("vehicle_to_vehicle", []):
        m, s = r["measured"], r["simulated"]
        overlap = "15° oblique" if r["overlap"] is None else f"{100 * r['overlap']:.0f} %"
        if s is None:
            lines.append(f"| {r['iihs_id']} | {r['vehicle']} ({r['class_record']}) | {overlap} | {r['v0']:.2f} "
                         f"| {m['dv']:.2f} / – | – | {math.degrees(m['omega']):.0f} / – | – | – "
                         f"| {'yes' if r['sideswipe_measured'] else 'no'} / – |")
            continue
        e = r["error_pct"]
        ss = "–" if s["sideswipe"] is None else ("yes" if s["sideswipe"] else "no")
        lines.append(
            f"| {r['iihs_id']} | {r['vehicle']} ({r['class_record']}) | {overlap} | {r['v0']:.2f} "
            f"| {m['dv']:.2f} / {s['dv']:.2f} | {e['dv']:+.1f} % | {math.degrees(m['omega']):.0f} / "
            f"{math.degrees(s['omega']):.0f} | {e['omega']:+.1f} % | {s['impulses']} "
            f"| {'yes' if r['sideswipe_measured'] else 'no'} / {ss} |")
    vs = rep.get("vehicle_to_vehicle_statistics") or {}
    if vs.get("dv"):
        lines += [
            "",
            f"Over the {rep['vehicle_to_vehicle_cars_run']} cars run: yaw sign right on "
            f"{rep['vehicle_to_vehicle_yaw_sign_right']} of {rep['vehicle_to_vehicle_cars_run']}.",
            "",
            "| | mean \\|error\\| | max \\|error\\| | mean error (bias) |",
            "|---|---:|---:|---:|",
        ]
        for k, label in (("dv", "\\|ΔV\\|"), ("omega", "Ω")):
            lines.append(f"| {label} | {vs[k]['mean_abs_error_pct']:.1f} % | {vs[k]['max_abs_error_pct']:.1f} % "
                         f"| {vs[k]['mean_error_pct']:+.1f} % |")
    lines += [
        "",
        "## Not run: the crush stiffness impact model",
        "",
        "The stiffness model (`impacts[].model: stiffness`) needs the CRASH3 A, B of each struck face. No",
        "source in this repository gives them for these 2001–2012 cars (the RICSAC App. D values are",
        "1970s category values), and the model acts on explicit impacts only, with the poses held",
        "through the contact; RICSAC Table 6 (`docs/validation/ricsac.md`) runs it where A, B are given.",
        "",
    ]
    return "\n".join(lines)


def write_iihs_report(rep: dict[str, Any], outdir) -> dict[str, Any]:
    """Write ``iihs.json`` and ``iihs.md`` into ``outdir`` (each atomically)."""
    import json
    from pathlib import Path

    from ..output.atomic import write_text_atomic

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    text = json.dumps(rep, indent=1, sort_keys=True) + "\n"
    return {"json": write_text_atomic(outdir / "iihs.json", text),
            "markdown": write_text_atomic(outdir / "iihs.md", render_markdown(rep))}
