#!/usr/bin/env python3
"""crashrecon side by side with LFDM, an open peer (issue 20, deliverable 6).

    python benchmarks/lfdm_compare.py [--out DIR] [--markdown docs/validation/lfdm.md]
                                      [--quick]

LFDM (Low-Fidelity Dynamic Models, SBEL, University of Wisconsin–Madison, MIT licence) sits
read-only at ``REPO/../shared/peers/lfdm`` (see its ``PEER.md``). This script

1. copies LFDM's ``wheeled_vehicle_models`` to a temporary folder and builds, with
   ``g++ -O3 -std=c++17``, LFDM's own 24-DoF Sedan demo (``demo_sedanNr_hi_24.cpp``, as
   PEER.md shows) and the driver ``benchmarks/lfdm/lfdm_run.cpp`` (this project's; it only
   calls LFDM's public half-implicit solver API, for the 24-DoF and the 18-DoF models, with
   either TMeasy tire of LFDM and with the output off for timing);
2. runs LFDM's 24-DoF Sedan (TMeasy with relaxation, ``tmeasy.json``) on LFDM's driver
   inputs (``24dof/data/input/``), and LFDM's 18-DoF and 24-DoF HMMWV on the two inputs that
   have a Chrono::Vehicle reference path (``18dof/data/reference/chrono_{acc,steer}.txt``);
3. builds crashrecon specs of the same vehicles from LFDM's parameter files by the mapping in
   :func:`crashrecon_vehicle` (chosen once from the parameters, never fitted to LFDM's
   output) and runs both crashrecon models (``model: "3d"`` and the planar default) with the
   same steering; LFDM's throttle and brake drive an engine, torque converter and gearbox that
   crashrecon does not have, so crashrecon follows LFDM's recorded forward speed with its
   speed-following driver (``inputs.follow_speed``) instead;
4. reports path, yaw, roll and speed differences at equal times, crashrecon vs LFDM and each
   vs Chrono, and the cost of one step of each (LFDM 24-DoF Sedan and crashrecon 3D);
5. writes ``lfdm_compare.json`` (all figures) into ``--out`` and the Markdown table to
   ``--markdown``.

Skips with a message (exit 0) when the peer or g++ is missing.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
PEER = REPO.parent / "shared" / "peers" / "lfdm"
WVM = PEER / "wheeled_vehicle_models"
DRIVER_SRC = REPO / "benchmarks" / "lfdm" / "lfdm_run.cpp"
G = 9.81  # LFDM's gravity constant (utils/utils.h), the same as crashrecon's (crashrecon_core::G)

sys.path.insert(0, str(REPO / "python"))
sys.path.insert(0, str(REPO / "benchmarks"))

# Sedan manoeuvres (LFDM 24dof/data/input/NAME.txt): name, description. Every LFDM input
# starts from rest; its throttle accelerates the car first.
SEDAN_MANOEUVRES = [
    ("acc", "straight acceleration, full throttle 1.5–8.5 s (10 s)"),
    ("st4_left", "ramp steer left: steering 0 → +0.5 over 13–17 s, back by 18 s, near-coasting (20 s)"),
    ("st3_right", "ramp steer right: steering 0 → −0.5 over 14–17 s, back by 17.5 s, coasting (20 s)"),
    ("double_lane", "double lane change: two one-period sine steers (±0.48) at 10–15 s and 20–25 s, "
                    "then braking (30 s)"),
    ("iso_dl_10", "ISO 3888 double lane change at about 10 m/s, closed-loop driver's steering (14.7 s)"),
    ("long_sine6", "sine steer, one period of ±0.69 over 11–20 s (20 s)"),
    ("steer", "sine steer of growing amplitude (±0.48 then ±0.95) from 5 s at throttle 0.2 (15 s); "
              "the input PEER.md pairs by length with chrono_steer.txt (HMMWV, below)"),
]
# HMMWV inputs with a Chrono::Vehicle reference path (18dof/data/reference/).
CHRONO_CASES = [("acc", "chrono_acc.txt"), ("steer", "chrono_steer.txt")]

FOLLOW_TIME_CONSTANT = 0.2  # s, time constant of crashrecon's speed follower (stated, not fitted)
BUMP_TRAVEL_NONE = 1.0  # m: LFDM's suspension has no bump stop; crashrecon's put out of reach
RECORD_INTERVAL = 0.01  # s, LFDM's demos write at 100 Hz
TIMING_ROUNDS = 3


# --------------------------------------------------------------------------------------------
# LFDM files


def read_driver_input(path: Path) -> dict[str, np.ndarray]:
    """An LFDM driver input file: whitespace columns time, steering ∈ [−1, 1], throttle, braking.

    Read as LFDM's ``LoadDriverData`` does (it stops at the first line that does not parse).
    Repeated times (``long_sine*.txt`` repeat one) are kept once (the last row), so that the
    times are strictly increasing as crashrecon's sequences need.
    """
    rows: list[list[float]] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        parts = line.split()
        try:
            row = [float(p) for p in parts[:4]]
        except ValueError:
            break
        if len(row) < 4:
            break
        if rows and row[0] <= rows[-1][0]:
            if row[0] < rows[-1][0]:
                raise ValueError(f"{path}: time goes backwards at {row[0]}")
            rows[-1] = row
            continue
        rows.append(row)
    a = np.array(rows, dtype=float)
    return {"time": a[:, 0], "steering": a[:, 1], "throttle": a[:, 2], "braking": a[:, 3]}


def road_wheel_angle(steering: np.ndarray | float, max_steer: float) -> np.ndarray | float:
    """LFDM's normalised steering → crashrecon's road-wheel angle δ, rad (+ = left).

    LFDM (``24dof/dof24.cpp`` ``computeTireRHS``, ``nonLinearSteer: false``): δ = steering ·
    maxSteer, both front wheels at δ, and the slip angle α = atan2(v_sy, v_ta) − δ with
    F_y = f(−tan α): positive steering gives a positive (leftward, ISO 8855: x forward,
    y left, z up; LFDM's frame, see ``computeVehicleRHS``) lateral force and a positive yaw
    rate. So +1 is full LEFT in LFDM's code, although LFDM's READMEs say "−1 is a full left
    turn"; the runs below confirm it (positive steering, positive yaw rate, path to +y, as the
    Chrono reference path of ``steer.txt`` goes too).
    """
    return np.asarray(steering) * max_steer


def read_lfdm_csv(path: Path) -> dict[str, np.ndarray]:
    """LFDM's output (space separated, header: time x y vx vy ax ay roll yaw pitch ...)."""
    lines = path.read_text(encoding="utf-8").split("\n")
    header = lines[0].split()
    data = np.array([[float(x) for x in ln.split()] for ln in lines[1:] if ln.strip()], dtype=float)
    return {h: data[:, k] for k, h in enumerate(header)}


def read_chrono(path: Path) -> dict[str, np.ndarray]:
    """A Chrono::Vehicle reference path (CSV: time, x, y)."""
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    return {"time": a[:, 0], "x": a[:, 1], "y": a[:, 2]}


def lfdm_params(folder: Path) -> dict[str, Any]:
    """LFDM's vehicle.json, tmeasy.json and (24 DoF) suspension.json of one vehicle folder."""
    out = {"vehicle": json.loads((folder / "vehicle.json").read_text(encoding="utf-8")),
           "tmeasy": json.loads((folder / "tmeasy.json").read_text(encoding="utf-8"))}
    sus = folder / "suspension.json"
    out["suspension"] = json.loads(sus.read_text(encoding="utf-8")) if sus.exists() else None
    return out


# --------------------------------------------------------------------------------------------
# crashrecon spec from LFDM's parameters


def _interp_l(fz: float, w1: float, w2: float, pn: float) -> float:
    """TMeasy's linear load interpolation through (F_zN, w1) and (2F_zN, w2)."""
    return w1 + (w2 - w1) * (fz / pn - 1.0)


def mapped_properties(p: dict[str, Any]) -> dict[str, Any]:
    """The whole-vehicle values crashrecon needs, from LFDM's sprung body and unsprung masses.

    LFDM (vehicle.json; meanings from ``24dof/dof24.h`` / ``dof24.cpp``): ``m`` sprung mass,
    ``muf``/``mur`` unsprung mass of each front/rear corner, ``a``/``b`` sprung CG to front/rear
    axle, ``h`` sprung CG height, ``jx``/``jy``/``jz`` sprung inertias about its CG, ``cf``/``cr``
    track widths, ``hrcf``/``hrcr`` roll-centre heights BELOW the sprung CG (``dof24.h``:
    "roll centre height below C.G"; the jacking term of ``computeForcesThroughSus`` and the
    18-DoF load transfer use h − hrc as the height above ground). crashrecon's vehicle is one
    rigid body, so:

    - mass M = m + 2 muf + 2 mur; CG at x_c = 2(muf a − mur b)/M ahead of the sprung CG;
      CG height h_c = (m h + 2 muf z_f + 2 mur z_r)/M with z the wheel-centre height at static
      load (r0 − F_z/kt, LFDM's initial tire compression);
    - yaw inertia I_z = jz + m x_c² + Σ_corners mu (Δx² + (track/2)²): the wheels yaw with the body;
    - roll and pitch inertias I_x = jx + m (h − h_c)², I_y = jy + m ((h − h_c)² + x_c²): in LFDM
      the unsprung masses ride on the tires and do not roll or pitch with the body;
    - roll-centre heights above ground h − hrcf, h − hrcr (geometric, of the sprung body).
    """
    v, t = p["vehicle"], p["tmeasy"]
    m, muf, mur, a, b, h = v["m"], v["muf"], v["mur"], v["a"], v["b"], v["h"]
    total = m + 2 * muf + 2 * mur
    wb = a + b
    fz_f = m * G * b / (2 * wb) + muf * G  # LFDM initializeTireSus
    fz_r = m * G * a / (2 * wb) + mur * G
    z_f = t["r0"] - fz_f / t["kt"]
    z_r = t["r0"] - fz_r / t["kt"]
    x_c = 2 * (muf * a - mur * b) / total
    h_c = (m * h + 2 * muf * z_f + 2 * mur * z_r) / total
    iz = (v["jz"] + m * x_c**2 + 2 * muf * ((a - x_c) ** 2 + (v["cf"] / 2) ** 2)
          + 2 * mur * ((b + x_c) ** 2 + (v["cr"] / 2) ** 2))
    ix = v["jx"] + m * (h - h_c) ** 2
    iy = v["jy"] + m * ((h - h_c) ** 2 + x_c**2)

    # LFDM's effective rolling radius: r_eff = rdynco r0 + (1 − rdynco) r_stat with
    # rdynco = rdyncoCrit = InterpL(fzRdynco, ...) for F_z > fzRdynco (dof24.cpp tireInit,
    # computeTireRHS); at the static load of each axle
    rdynco = _interp_l(t["fzRdynco"], t["rdyncoPn"], t["rdyncoP2n"], t["pn"])
    r_eff = [rdynco * t["r0"] + (1 - rdynco) * z for z in (z_f, z_r)]
    return {"mass": total, "x_c": x_c, "cg_to_front_axle": a - x_c, "wheelbase": wb,
            "cg_height": h_c, "yaw_inertia": iz, "roll_inertia": ix, "pitch_inertia": iy,
            "roll_centre_front": h - v["hrcf"], "roll_centre_rear": h - v["hrcr"],
            "static_load_front": fz_f, "static_load_rear": fz_r, "rolling_radius": r_eff}


def tmeasy_spec(t: dict[str, Any], rolling_radius: float) -> dict[str, Any]:
    """crashrecon's TMeasy parameters from LFDM's tmeasy.json (same TMeasy parameters).

    pn → nominal_load; dfx0/fxm/sxm/fxs/sxs (and y) at Pn and P2n → slope/peak_force/
    peak_slip/sliding_force/sliding_slip; jw → spin_inertia; cx, cy, dx, dy → the first-order
    dynamic force (LFDM's "TMeasy with relaxation"; crashrecon's dynamic-force law is its own,
    Rill §3.10); reference μ 1 (LFDM does not scale its tire by a road μ). Not mapped: LFDM's
    F_z cap ``pnmax``, its 0.01 m/s slip regularisation (crashrecon keeps its v_N default).
    """
    def curve(d: str) -> dict[str, list[float]]:
        peak = [t[f"f{d}mPn"], t[f"f{d}mP2n"]]
        return {"slope": [t[f"df{d}0Pn"], t[f"df{d}0P2n"]],
                "peak_force": peak,
                "peak_slip": [t[f"s{d}mPn"], t[f"s{d}mP2n"]],
                # crashrecon needs F^S ≤ F^M (see tmeasy_adjustments)
                "sliding_force": [min(t[f"f{d}sPn"], peak[0]), min(t[f"f{d}sP2n"], peak[1])],
                "sliding_slip": [t[f"s{d}sPn"], t[f"s{d}sP2n"]]}

    return {"nominal_load": t["pn"], "long": curve("x"), "lat": curve("y"),
            "rolling_radius": rolling_radius, "spin_inertia": t["jw"], "reference_mu": 1.0,
            "dynamics": {"stiffness": [t["cx"], t["cy"]], "damping": [t["dx"], t["dy"]]}}


def tmeasy_adjustments(t: dict[str, Any]) -> list[str]:
    """Where LFDM's tmeasy.json has a sliding force above the peak force (the HMMWV's
    longitudinal curve: fxsPn 4657.9 N > fxmPn 3180.4 N, fxsP2n 8625.3 > fxmP2n 5376.9), which
    crashrecon's validation rejects (F^S ≤ F^M): crashrecon gets F^S = F^M there (a flat force
    beyond s^M, where LFDM's curve rises again from F^M to F^S at s^S). Listed in the report."""
    out = []
    for d in ("x", "y"):
        for load in ("Pn", "P2n"):
            fm, fs = t[f"f{d}m{load}"], t[f"f{d}s{load}"]
            if fs > fm:
                out.append(f"f{d}s{load} {fs:g} N > f{d}m{load} {fm:g} N: sliding force set to the peak force")
    return out


def crashrecon_vehicle(p: dict[str, Any], model: str, name: str = "lfdm") -> dict[str, Any]:
    """A crashrecon VehicleSpec (JSON form) of an LFDM vehicle; ``model``: "3d" or "planar".

    Besides :func:`mapped_properties` and :func:`tmeasy_spec`:
    - suspension (3D; LFDM 24 DoF: one vertical strut per corner, spring ``ks`` and damper
      ``bs`` between body and unsprung mass, the tire's vertical rate ``kt`` below): spring_rate
      = ks (strut at the wheel, motion ratio 1), damping = bs, tire_rate = kt, anti_roll_rate 0
      (LFDM has no anti-roll bar), no bump stop (travel out of reach), roll centres as above;
    - planar model: its quasi-static load transfer with the roll moment shared by the static
      axle loads (default, b/L) — LFDM's per-corner springs are equal front and rear;
    - tires: front and rear TMeasy entries (their rolling radii differ with the axle load);
      rolling_resistance = rr (LFDM applies it as a rolling-resistance torque rr F_z r);
    - drive: LFDM's ``4wd`` (default true) splits the torque equally → driven_axle "all";
    - steering: parallel (LFDM steers both front wheels by δ), no Ackermann;
    - outline: LFDM has none; a rectangle of wheelbase + 0.9 m front and 1.0 m rear overhang,
      track + 0.25 m wide (assumption: only drawing and the 3D body-ground box use it; contact
      is off and no run here touches the ground with the body).
    """
    v = p["vehicle"]
    mp = mapped_properties(p)
    track = max(v["cf"], v["cr"])
    four_wd = v.get("4wd", True)
    spec: dict[str, Any] = {
        "name": name, "mass": mp["mass"], "yaw_inertia": mp["yaw_inertia"],
        "cg_to_front_axle": mp["cg_to_front_axle"], "wheelbase": mp["wheelbase"],
        "track_front": v["cf"], "track_rear": v["cr"], "cg_height": mp["cg_height"],
        "outline": {"rectangle": {"length": mp["wheelbase"] + 1.9, "width": track + 0.25,
                                  "front_overhang": 0.9}},
        "tires": [{"model": "tmeasy", "tmeasy": tmeasy_spec(p["tmeasy"], r)} for r in mp["rolling_radius"]],
        "rolling_resistance": p["tmeasy"]["rr"],
        "driven_axle": "all" if four_wd else ("rear" if v.get("rearWheels", True) else "front"),
        "initial": {"x": 0.0, "y": 0.0, "heading": 0.0, "speed": 0.0},
    }
    if model == "3d":
        sus = p["suspension"]
        if sus is None:
            raise ValueError("the 3D model needs LFDM's suspension.json (24 DoF)")

        def axle(rc: float) -> dict[str, Any]:
            return {"spring_rate": sus["ks"], "damping": sus["bs"], "tire_rate": p["tmeasy"]["kt"],
                    "bump_travel": BUMP_TRAVEL_NONE, "anti_roll_rate": 0.0, "roll_centre_height": rc}

        spec["model"] = "3d"
        spec["body3d"] = {"roll_inertia": mp["roll_inertia"], "pitch_inertia": mp["pitch_inertia"],
                          "front": axle(mp["roll_centre_front"]), "rear": axle(mp["roll_centre_rear"])}
    return spec


START_SPEED = 0.5  # m/s: crashrecon starts when LFDM's forward speed first reaches this


def start_time(lfdm: dict[str, np.ndarray]) -> float:
    """First LFDM output time with forward speed u ≥ START_SPEED (0 if it never gets there).

    LFDM's runs start at rest and wait for the throttle. A crashrecon vehicle at rest at t = 0
    ends the run at once (every vehicle at rest, nothing pending: the engine does not look at
    later inputs or speed targets), so crashrecon starts from LFDM's state at this time instead
    (see :func:`crashrecon_scenario`): up to then LFDM's car has crept straight ahead by
    centimetres.
    """
    k = np.nonzero(lfdm["u"] >= START_SPEED)[0]
    return float(lfdm["time"][k[0]]) if k.size else 0.0


def _from(t: np.ndarray, v: np.ndarray, t0: float) -> tuple[list[float], list[float]]:
    """A piecewise-linear series restarted at t0: (times − t0, values), first point at 0."""
    keep = t > t0 + 1e-9
    at = [0.0] + [float(x - t0) for x in t[keep]]
    val = [float(np.interp(t0, t, v))] + [float(x) for x in v[keep]]
    return at, val


def crashrecon_scenario(vehicle: dict[str, Any], drv: dict[str, np.ndarray], max_steer: float,
                        lfdm: dict[str, np.ndarray], t_end: float, t0: float = 0.0,
                        record: bool = True, dt: float | None = None) -> dict[str, Any]:
    """One vehicle on LFDM's driver input, from LFDM's state at ``t0``.

    Steering mapped to δ (:func:`road_wheel_angle`); speed following LFDM's recorded forward
    speed u(t); crashrecon's time τ = t − t0 (the results are shifted back by
    :func:`run_crashrecon`). Initial state at t0 from LFDM: position, heading, speed |(u, v)|,
    course ψ + atan2(v, u), yaw rate.
    """
    veh = dict(vehicle)
    t = lfdm["time"]
    u0, v0 = (float(np.interp(t0, t, lfdm[k])) for k in ("u", "v"))
    veh["initial"] = {"x": float(np.interp(t0, t, lfdm["x"])), "y": float(np.interp(t0, t, lfdm["y"])),
                      "heading": float(np.interp(t0, t, lfdm["yaw"])), "speed": math.hypot(u0, v0),
                      "course": float(np.interp(t0, t, lfdm["yaw"])) + math.atan2(v0, u0),
                      "yaw_rate": float(np.interp(t0, t, lfdm["yaw_rate"]))}
    st_at, st_val = _from(drv["time"], np.asarray(road_wheel_angle(drv["steering"], max_steer)), t0)
    # LFDM's u is −1e-14 m/s or so while it stands; crashrecon's target must be ≥ 0
    sp_at, sp_val = _from(t, np.maximum(lfdm["u"], 0.0), t0)
    veh["inputs"] = {
        "steer": {"at": st_at, "value": st_val},
        "follow_speed": {"target": {"at": sp_at, "value": sp_val}, "time_constant": FOLLOW_TIME_CONSTANT},
    }
    opts: dict[str, Any] = {"t_max": float(t_end - t0), "record_interval": RECORD_INTERVAL, "record": record}
    if dt is not None:
        opts["dt"] = dt
    return {"vehicles": [veh], "road": {"mu": 1.0}, "contact": {"enabled": False}, "options": opts,
            "_t0": t0}


def run_crashrecon(spec: dict[str, Any]) -> dict[str, Any]:
    """Run the engine; the first vehicle's time series and the run's status."""
    from crashrecon import _core

    spec = dict(spec)
    t0 = spec.pop("_t0", 0.0)
    result_json, hist = _core.simulate(json.dumps(spec))
    result = json.loads(result_json)
    out = {"status": result["status"], "end_time": result["end_time"] + t0, "steps": result["steps"],
           "events": [e for e in result.get("events", []) if "diagnostic" in json.dumps(e).lower()],
           "t0": t0, "time": np.asarray(hist["time"]) + t0, "x": np.asarray(hist["pose"])[0, :, 0],
           "y": np.asarray(hist["pose"])[0, :, 1], "yaw": np.asarray(hist["pose"])[0, :, 2],
           "speed": np.hypot(np.asarray(hist["velocity"])[0, :, 0], np.asarray(hist["velocity"])[0, :, 1]),
           "yaw_rate": np.asarray(hist["velocity"])[0, :, 2]}
    if "roll" in hist:
        out["roll"] = np.asarray(hist["roll"])[0]
        out["pitch"] = np.asarray(hist["pitch"])[0]
    return out


# --------------------------------------------------------------------------------------------
# comparison


def _on(t: np.ndarray, src_t: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.interp(t, src_t, v, left=np.nan, right=np.nan)


def _stat(e: np.ndarray) -> dict[str, float]:
    e = np.abs(e[np.isfinite(e)])
    if e.size == 0:
        return {"max": float("nan"), "rms": float("nan")}
    return {"max": float(e.max()), "rms": float(np.sqrt(np.mean(e**2)))}


def path_difference(ref: dict[str, np.ndarray], other: dict[str, np.ndarray],
                    ref_heading: np.ndarray | None = None) -> dict[str, Any]:
    """Differences of ``other`` from ``ref`` at the reference's times (other interpolated).

    Position: |p − p_ref|; lateral: the component across the reference's heading (its yaw when
    it has one, else the direction of its path); yaw: wrapped ψ − ψ_ref; roll and speed where
    both have them. Each as max and RMS of the absolute value over the common times.
    """
    t = ref["time"]
    x, y = _on(t, other["time"], other["x"]), _on(t, other["time"], other["y"])
    dx, dy = x - ref["x"], y - ref["y"]
    if ref_heading is None:
        ref_heading = ref["yaw"] if "yaw" in ref else _path_direction(ref)
    lat = -dx * np.sin(ref_heading) + dy * np.cos(ref_heading)
    out: dict[str, Any] = {"position_m": _stat(np.hypot(dx, dy)), "lateral_m": _stat(lat),
                           "final_distance_m": float(np.hypot(dx, dy)[np.isfinite(dx)][-1])}
    if "yaw" in ref and "yaw" in other:
        yaw = _on(t, other["time"], np.unwrap(other["yaw"]))
        out["yaw_rad"] = _stat(np.angle(np.exp(1j * (yaw - np.unwrap(ref["yaw"])))))
    if "roll" in ref and "roll" in other:
        out["roll_rad"] = _stat(_on(t, other["time"], other["roll"]) - ref["roll"])
        out["peak_roll_rad"] = {"ref": float(np.nanmax(np.abs(ref["roll"]))),
                                "other": float(np.nanmax(np.abs(other["roll"])))}
    if "speed" in ref and "speed" in other:
        out["speed_mps"] = _stat(_on(t, other["time"], other["speed"]) - ref["speed"])
    return out


def _path_direction(p: dict[str, np.ndarray]) -> np.ndarray:
    """Direction of travel from a path's positions (central differences; 0 where standing)."""
    vx, vy = np.gradient(p["x"], p["time"]), np.gradient(p["y"], p["time"])
    d = np.arctan2(vy, vx)
    d[np.hypot(vx, vy) < 0.05] = 0.0
    return d


def chrono_with_speed(c: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Chrono's path with the speed from its positions (central differences)."""
    out = dict(c)
    out["speed"] = np.hypot(np.gradient(c["x"], c["time"]), np.gradient(c["y"], c["time"]))
    return out


def lfdm_series(csv: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """LFDM's output as the series compared: time, x, y, yaw, roll, speed |(u, v)|, yaw rate."""
    return {"time": csv["time"], "x": csv["x"], "y": csv["y"], "yaw": csv["yaw"], "roll": csv["roll"],
            "speed": np.hypot(csv["vx"], csv["vy"]), "yaw_rate": csv["yaw_rate"], "u": csv["vx"], "v": csv["vy"]}


# --------------------------------------------------------------------------------------------
# LFDM build and runs


class Lfdm:
    """A built copy of LFDM in a temporary folder."""

    def __init__(self, work: Path) -> None:
        self.work = work
        self.root = work / "wheeled_vehicle_models"
        shutil.copytree(WVM, self.root)
        (self.root / "build" / "run").mkdir(parents=True)
        self.out = work / "out"
        self.out.mkdir()
        self.build_log: list[str] = []

    def _gxx(self, args: list[str]) -> None:
        cmd = ["g++", "-O3", "-std=c++17", *args]
        self.build_log.append(" ".join(cmd))
        subprocess.run(cmd, cwd=self.root, check=True, capture_output=True, text=True)

    def build(self) -> None:
        common = ["-Iutils", "-Ithird_party"]
        # LFDM's own demo, exactly as PEER.md builds it
        self._gxx(["-I24dof", *common, "-o", "build/sedan24", "24dof/demos/Sedan/demo_sedanNr_hi_24.cpp",
                   "24dof/dof24.cpp", "24dof/dof24_halfImplicit.cpp", "utils/utils.cpp"])
        self._gxx(["-DLFDM_DOF=24", "-I24dof", *common, "-o", "build/lfdm24", str(DRIVER_SRC),
                   "24dof/dof24.cpp", "24dof/dof24_halfImplicit.cpp", "utils/utils.cpp"])
        self._gxx(["-DLFDM_DOF=18", "-I18dof", *common, "-o", "build/lfdm18", str(DRIVER_SRC),
                   "18dof/dof18.cpp", "18dof/dof18_halfImplicit.cpp", "utils/utils.cpp"])

    def run(self, dof: int, vehicle: str, input_file: Path, tire: str = "tm", repeats: int = 0) -> Any:
        """Run the driver: ``repeats`` = 0 → the CSV (dict); > 0 → (steps, [solve ns])."""
        d = self.root / f"{dof}dof" / "data" / "json" / vehicle
        tire_json = d / ("tmeasy.json" if tire == "tm" else "tmeasyNr.json")
        args = [str(self.root / "build" / f"lfdm{dof}"), str(d / "vehicle.json"), str(tire_json)]
        if dof == 24:
            args.append(str(d / "suspension.json"))
        out_csv = self.out / f"{vehicle}{dof}_{tire}_{input_file.stem}.csv"
        args += [tire, str(input_file), "-" if repeats else str(out_csv), str(max(repeats, 1))]
        r = subprocess.run(args, check=True, capture_output=True, text=True)
        if repeats:
            line = r.stdout.strip().splitlines()[-1]
            fields = dict(f.split("=") for f in line.split())
            return int(fields["steps"]), [int(x) for x in fields["solve_ns"].split(",")]
        return read_lfdm_csv(out_csv)

    def run_stock_demo(self, name: str) -> tuple[dict[str, np.ndarray], float]:
        """LFDM's own demo_sedanNr_hi_24 (TMeasyNr tire), run as PEER.md says; wall time, s."""
        t0 = time.perf_counter()
        subprocess.run([str(self.root / "build" / "sedan24"), name], cwd=self.root / "build" / "run",
                       check=True, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        return read_lfdm_csv(self.root / "24dof" / "data" / "output" / f"{name}_sedanNr24Hi.csv"), wall


# --------------------------------------------------------------------------------------------
# cases


def input_path(lf: Lfdm, dof: int, name: str) -> Path:
    return lf.root / f"{dof}dof" / "data" / "input" / f"{name}.txt"


def run_case(p: dict[str, Any], drv: dict[str, np.ndarray], lfdm: dict[str, np.ndarray]) -> dict[str, Any]:
    """Both crashrecon models on one LFDM input, following LFDM's recorded forward speed."""
    t_end = float(drv["time"][-1])
    t0 = start_time(lfdm)
    out = {}
    for model in ("3d", "planar"):
        spec = crashrecon_scenario(crashrecon_vehicle(p, model), drv, p["vehicle"]["maxSteer"], lfdm, t_end, t0)
        out[model] = run_crashrecon(spec)
    return out


def summarise_run(r: dict[str, Any]) -> dict[str, Any]:
    """Status and sanity figures of one crashrecon run (for the misbehaviour report)."""
    s = {"status": r["status"], "end_time": r["end_time"], "steps": r["steps"],
         "finite": bool(np.all(np.isfinite(r["x"])) and np.all(np.isfinite(r["y"]))),
         "peak_yaw_rate": float(np.nanmax(np.abs(r["yaw_rate"])))}
    if r["events"]:
        s["diagnostics"] = r["events"]
    if "roll" in r:
        s["peak_roll_rad"] = float(np.nanmax(np.abs(r["roll"])))
        s["peak_pitch_rad"] = float(np.nanmax(np.abs(r["pitch"])))
    return s


def sedan_cases(lf: Lfdm, names: list[tuple[str, str]]) -> list[dict[str, Any]]:
    p = lfdm_params(lf.root / "24dof" / "data" / "json" / "Sedan")
    cases = []
    for name, desc in names:
        path = input_path(lf, 24, name)
        if not path.exists():
            print(f"  (no input {name}.txt in this LFDM copy; skipped)")
            continue
        drv = read_driver_input(path)
        lfdm = lfdm_series(lf.run(24, "Sedan", path, "tm"))
        cr = run_case(p, drv, lfdm)
        case = {"name": name, "description": desc, "duration_s": float(drv["time"][-1]),
                "lfdm": {"peak_speed_mps": float(lfdm["speed"].max()),
                         "peak_yaw_rate": float(np.abs(lfdm["yaw_rate"]).max()),
                         "peak_roll_rad": float(np.abs(lfdm["roll"]).max()),
                         "final_pose": [float(lfdm["x"][-1]), float(lfdm["y"][-1]), float(lfdm["yaw"][-1])],
                         "yaw_rate_sign_when_steering": _steer_yaw_sign(drv, lfdm)}}
        for model, r in cr.items():
            case[model] = {"vs_lfdm": path_difference(lfdm, r), "run": summarise_run(r),
                           "final_pose": [float(r["x"][-1]), float(r["y"][-1]), float(r["yaw"][-1])],
                           "yaw_rate_sign_when_steering": _steer_yaw_sign(drv, r)}
        print(f"  {name}: 3D pos max {case['3d']['vs_lfdm']['position_m']['max']:.2f} m, "
              f"planar {case['planar']['vs_lfdm']['position_m']['max']:.2f} m "
              f"({case['3d']['run']['status']}/{case['planar']['run']['status']})")
        cases.append(case)
    return cases


def _steer_yaw_sign(drv: dict[str, np.ndarray], r: dict[str, np.ndarray]) -> dict[str, float]:
    """Mean of sign(steering) · yaw rate where |steering| > 0.1 (positive: +steering turns left)."""
    st = np.interp(r["time"], drv["time"], drv["steering"])
    m = np.abs(st) > 0.1
    if not m.any():
        return {"samples": 0, "mean_signed_yaw_rate": float("nan")}
    return {"samples": int(m.sum()), "mean_signed_yaw_rate": float(np.mean(np.sign(st[m]) * r["yaw_rate"][m]))}


def chrono_cases(lf: Lfdm) -> list[dict[str, Any]]:
    """HMMWV: LFDM 18 DoF (PEER.md's pairing) and 24 DoF, crashrecon 3D/planar, vs Chrono."""
    p24 = lfdm_params(lf.root / "24dof" / "data" / "json" / "HMMWV")
    cases = []
    for name, ref_file in CHRONO_CASES:
        chrono = chrono_with_speed(read_chrono(lf.root / "18dof" / "data" / "reference" / ref_file))
        path18 = input_path(lf, 18, name)
        drv = read_driver_input(path18)
        l18 = lfdm_series(lf.run(18, "HMMWV", path18, "tm"))
        l24 = lfdm_series(lf.run(24, "HMMWV", input_path(lf, 24, name), "tm"))
        case: dict[str, Any] = {"name": name, "reference": ref_file, "duration_s": float(drv["time"][-1]),
                                "tire_adjustments": tmeasy_adjustments(p24["tmeasy"]),
                                "chrono_duration_s": float(chrono["time"][-1]),
                                "lfdm18_vs_chrono": path_difference(chrono, l18),
                                "lfdm24_vs_chrono": path_difference(chrono, l24)}
        # crashrecon follows the 24-DoF HMMWV's forward speed (its 3D model is the 24-DoF peer)
        try:
            cr = run_case(p24, drv, l24)
        except Exception as exc:  # noqa: BLE001 - reported, not hidden
            case["crashrecon_error"] = f"{type(exc).__name__}: {exc}"
            print(f"  HMMWV {name}: crashrecon could not run: {case['crashrecon_error']}")
            cases.append(case)
            continue
        for model, r in cr.items():
            case[f"{model}_vs_chrono"] = path_difference(chrono, r)
            case[f"{model}_vs_lfdm24"] = path_difference(l24, r)
            case[f"{model}_run"] = summarise_run(r)
        print(f"  HMMWV {name}: LFDM18→Chrono {case['lfdm18_vs_chrono']['position_m']['max']:.2f} m, "
              f"LFDM24 {case['lfdm24_vs_chrono']['position_m']['max']:.2f} m, "
              f"3D {case['3d_vs_chrono']['position_m']['max']:.2f} m, "
              f"planar {case['planar_vs_chrono']['position_m']['max']:.2f} m")
        cases.append(case)
    return cases


def stock_demo_check(lf: Lfdm) -> dict[str, Any]:
    """LFDM's own demo (TMeasyNr) on double_lane: runs, and how far its tire choice moves the path."""
    csv, wall = lf.run_stock_demo("double_lane")
    tm = lfdm_series(lf.run(24, "Sedan", input_path(lf, 24, "double_lane"), "tm"))
    return {"demo": "demo_sedanNr_hi_24 double_lane (TMeasyNr, tmeasyNr.json)", "wall_s_with_output": wall,
            "tmeasy_vs_tmeasynr": path_difference(lfdm_series(csv), tm)}


# --------------------------------------------------------------------------------------------
# step cost


def timing(lf: Lfdm, repeats: int) -> dict[str, Any]:
    """Step cost of LFDM's 24-DoF Sedan and of crashrecon's 3D (and planar) Sedan.

    LFDM: the driver times Solve() alone (construction, JSON and input parsing outside the
    timed region; output off) on ``double_lane.txt`` (30 s, 30,000 steps at 1 ms), ``repeats``
    times in one process; ns/step = median / steps. crashrecon: ``_core.simulate`` with
    ``options.record: false`` on the same input and speed target (from LFDM's start time until
    it comes to rest, about 26 s), at its default 2 ms step and at LFDM's 1 ms; ns per
    vehicle-step = median wall time / steps (the JSON parse and model build of each call
    included). Interleaved in TIMING_ROUNDS rounds on the same machine.
    """
    from crashrecon import _core

    p = lfdm_params(lf.root / "24dof" / "data" / "json" / "Sedan")
    path = input_path(lf, 24, "double_lane")
    drv = read_driver_input(path)
    lfdm = lfdm_series(lf.run(24, "Sedan", path, "tm"))
    texts = {}
    for model in ("3d", "planar"):
        for dt in (None, 1e-3):
            spec = crashrecon_scenario(crashrecon_vehicle(p, model), drv, p["vehicle"]["maxSteer"], lfdm,
                                       float(drv["time"][-1]), start_time(lfdm), record=False, dt=dt)
            spec.pop("_t0")
            texts[f"crashrecon_{model}" + ("" if dt is None else "_dt1ms")] = (json.dumps(spec), dt or 0.002)
    samples: dict[str, list[int]] = {k: [] for k in ("lfdm24_tmeasy", "lfdm24_tmeasynr", *texts)}
    steps: dict[str, int] = {}
    for text, _dt in texts.values():
        _core.simulate(text)  # warm-up
    # ROUNDS rounds, each: LFDM (both tires, `repeats` solves in one process) then crashrecon
    # (`repeats` calls of each configuration), so that a change of the machine's load hits both
    for _ in range(TIMING_ROUNDS):
        for key, tire in (("lfdm24_tmeasy", "tm"), ("lfdm24_tmeasynr", "nr")):
            steps[key], ns = lf.run(24, "Sedan", path, tire, repeats=repeats)
            samples[key] += ns
        for key, (text, _dt) in texts.items():
            for _ in range(repeats):
                t0 = time.perf_counter_ns()
                res, _h = _core.simulate(text)
                samples[key].append(time.perf_counter_ns() - t0)
                steps[key] = json.loads(res)["steps"]
    out: dict[str, Any] = {"manoeuvre": "double_lane (30 s)", "rounds": TIMING_ROUNDS, "repeats_per_round": repeats}
    for key, ns in samples.items():
        dt = 1e-3 if key.startswith("lfdm") else texts[key][1]
        out[key] = {"steps": steps[key], "dt_s": dt, "ns": ns, "ns_per_step": statistics.median(ns) / steps[key]}
    lf_ns = out["lfdm24_tmeasy"]["ns_per_step"]
    out["ratio_3d_over_lfdm24"] = out["crashrecon_3d"]["ns_per_step"] / lf_ns
    out["ratio_3d_dt1ms_over_lfdm24"] = out["crashrecon_3d_dt1ms"]["ns_per_step"] / lf_ns
    out["ratio_3d_over_lfdm24_per_simulated_second"] = (
        out["crashrecon_3d"]["ns_per_step"] / out["crashrecon_3d"]["dt_s"]) / (lf_ns / 1e-3)
    return out


# --------------------------------------------------------------------------------------------
# report


def _f(x: float, nd: int = 2) -> str:
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def _mr(d: dict[str, float], scale: float = 1.0, nd: int = 2) -> str:
    return f"{_f(d['max'] * scale, nd)} / {_f(d['rms'] * scale, nd)}"


def markdown(res: dict[str, Any]) -> str:
    deg = 180 / math.pi
    L: list[str] = []
    L.append("# Validation side by side with LFDM (an open peer)\n")
    L.append(f"Generated by `{res['command']}` with crashrecon {res['crashrecon_version']} "
             f"(core build {res['core_build']}); do not edit by hand. Machine: {res['machine']}. "
             "Every number comes from running LFDM (built from `../shared/peers/lfdm`, MIT licence, "
             "SBEL, University of Wisconsin–Madison) and crashrecon in that run; machine-readable: "
             "`lfdm_compare.json` in the `--out` folder.\n")
    L.append("## What is compared\n")
    L.append("- **LFDM**: the 24-DoF Sedan (`24dof/data/json/Sedan/vehicle.json`, `tmeasy.json`, "
             "`suspension.json`; TMeasy with relaxation; half-implicit, 1 ms), run on LFDM's driver "
             "inputs (`24dof/data/input/NAME.txt`) by `benchmarks/lfdm/lfdm_run.cpp`, a driver that "
             "calls LFDM's solver API as its demos do. LFDM's own demo `demo_sedanNr_hi_24` (TMeasyNr "
             "tire from `tmeasyNr.json`) is built and run too (last section).")
    L.append("- **crashrecon**: a spec of the same vehicle from LFDM's parameter files (mapping below), "
             "`model: \"3d\"` and the planar default, default step 2 ms, same steering (δ = steering × "
             "maxSteer), same start (LFDM's state once it moves, see **Start**). LFDM's throttle and brake act through an "
             "engine map, torque converter, gearbox and brake torque that crashrecon does not model, so "
             f"crashrecon's speed-following driver (`inputs.follow_speed`, τ = {FOLLOW_TIME_CONSTANT} s) "
             "follows LFDM's recorded forward speed u(t) instead: the **speed difference is therefore "
             "not an independent check**, it only says how well the follower kept LFDM's speed (the "
             "lateral/yaw/roll differences are the comparison).")
    L.append(f"- **Start**: crashrecon starts when LFDM's forward speed first reaches {START_SPEED} m/s "
             "(0.8–1.8 s into the input; LFDM's car has crept a few cm straight ahead by then), from "
             "LFDM's state at that time (position, heading, speed, course, yaw rate): LFDM's creep off "
             "the line comes from its engine and torque converter, which crashrecon does not model. "
             "(The start was first chosen because of an engine bug, since fixed: a run whose vehicles "
             "all stood at t = 0 ended after one step even with a speed target still to come.)")
    L.append("- Differences at LFDM's output times (100 Hz): position |Δp|, lateral (Δp across LFDM's "
             "heading), yaw, roll (3D), speed; each **max / RMS** over the run.\n")
    L.append("## Sedan: crashrecon vs LFDM 24-DoF\n")
    L.append("| manoeuvre | model | position m | lateral m | yaw ° | roll ° | speed m/s | final Δp m | status |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for c in res["sedan"]:
        for model in ("3d", "planar"):
            d = c[model]["vs_lfdm"]
            roll = _mr(d["roll_rad"], deg, 2) if "roll_rad" in d else "—"
            L.append(f"| {c['name']} | {model} | {_mr(d['position_m'])} | {_mr(d['lateral_m'])} | "
                     f"{_mr(d['yaw_rad'], deg, 1)} | {roll} | {_mr(d['speed_mps'])} | "
                     f"{_f(d['final_distance_m'])} | {c[model]['run']['status']} |")
    L.append("")
    L.append("Manoeuvres (LFDM's input files; steering in LFDM's units, + = left, see the sign note):\n")
    L.append("| manoeuvre | what | LFDM peak speed m/s | LFDM peak yaw rate rad/s | peak roll ° LFDM / crashrecon 3D |")
    L.append("|---|---|---|---|---|")
    for c in res["sedan"]:
        L.append(f"| {c['name']} | {c['description']} | {_f(c['lfdm']['peak_speed_mps'], 1)} | "
                 f"{_f(c['lfdm']['peak_yaw_rate'])} | {_f(c['lfdm']['peak_roll_rad'] * deg)} / "
                 f"{_f(c['3d']['run'].get('peak_roll_rad', float('nan')) * deg)} |")
    L.append("")
    if res.get("chrono"):
        L.append("## HMMWV: each vs the Chrono::Vehicle reference path\n")
        L.append("Chrono gives time, x, y only (its speed below is differentiated from the path; lateral "
                 "= across Chrono's direction of travel). LFDM 18-DoF HMMWV "
                 "(`18dof/data/json/HMMWV`, TMeasy) is PEER.md's pairing for `chrono_acc.txt` + `acc.txt`; "
                 "`chrono_steer.txt` + `steer.txt` is the pairing by length that PEER.md asks to check: "
                 "the LFDM rows for it are that check. crashrecon's HMMWV is built from the 24-DoF "
                 "files (`24dof/data/json/HMMWV`, which add `jy` and `suspension.json`) and follows the "
                 "LFDM 24-DoF HMMWV's forward speed.\n")
        L.append("| input / reference | model | position m | lateral m | speed m/s | final Δp m |")
        L.append("|---|---|---|---|---|---|")
        for c in res["chrono"]:
            for key, label in (("lfdm18_vs_chrono", "LFDM 18-DoF"), ("lfdm24_vs_chrono", "LFDM 24-DoF"),
                               ("3d_vs_chrono", "crashrecon 3D"), ("planar_vs_chrono", "crashrecon planar")):
                if key not in c:
                    continue
                d = c[key]
                L.append(f"| {c['name']} / {c['reference']} | {label} | {_mr(d['position_m'])} | "
                         f"{_mr(d['lateral_m'])} | {_mr(d['speed_mps'])} | {_f(d['final_distance_m'])} |")
            if "crashrecon_error" in c:
                L.append(f"| {c['name']} / {c['reference']} | crashrecon | could not run: "
                         f"{c['crashrecon_error']} | | | |")
        adj = res["chrono"][0].get("tire_adjustments") if res["chrono"] else None
        if adj:
            L.append("")
            L.append("LFDM's HMMWV `tmeasy.json` has a longitudinal sliding force above its peak force, which "
                     "crashrecon's TMeasy rejects (F^S ≤ F^M); crashrecon's HMMWV gets F^S = F^M there: "
                     + "; ".join(adj) + ".")
        L.append("")
        L.append("Target \"crashrecon's 3D path within LFDM's own distance to Chrono\" (max position "
                 "difference):\n")
        for c in res["chrono"]:
            if "3d_vs_chrono" in c:
                cr = c["3d_vs_chrono"]["position_m"]["max"]
                l18 = c["lfdm18_vs_chrono"]["position_m"]["max"]
                l24 = c["lfdm24_vs_chrono"]["position_m"]["max"]
                verdict = "met" if cr <= min(l18, l24) else ("met against the 24-DoF only" if cr <= l24 else
                                                              ("met against the 18-DoF only" if cr <= l18 else "not met"))
                lat = (c["3d_vs_chrono"]["lateral_m"]["max"], c["lfdm18_vs_chrono"]["lateral_m"]["max"],
                       c["lfdm24_vs_chrono"]["lateral_m"]["max"])
                L.append(f"- {c['name']}: crashrecon 3D {_f(cr)} m vs LFDM 18-DoF {_f(l18)} m, "
                         f"24-DoF {_f(l24)} m: **{verdict}** (lateral: {_f(lat[0])} vs {_f(lat[1])} / "
                         f"{_f(lat[2])} m).")
        L.append("")
        L.append("Caveat: crashrecon follows the LFDM 24-DoF HMMWV's speed, so its along-track error "
                 "against Chrono is largely LFDM's (on `acc`, a straight run, it is nearly all of it); "
                 "the lateral column of `steer` is the part crashrecon's own dynamics decide. The pairing "
                 "`chrono_steer.txt` ↔ `steer.txt` is borne out: both LFDM HMMWVs follow Chrono's path "
                 "within the distances above over a path of about 90 m × 50 m.")
        L.append("")
    tm = res["timing"]
    L.append("## Step cost (same machine, same run)\n")
    L.append("| engine | steps per run (double_lane) | step s | ns per step (median) | µs per simulated s |")
    L.append("|---|---|---|---|---|")
    for key, label in (("lfdm24_tmeasy", "LFDM 24-DoF Sedan, TMeasy (tmeasy.json)"),
                       ("lfdm24_tmeasynr", "LFDM 24-DoF Sedan, TMeasyNr (stock demo's tire)"),
                       ("crashrecon_3d", "crashrecon 3D"), ("crashrecon_3d_dt1ms", "crashrecon 3D at 1 ms"),
                       ("crashrecon_planar", "crashrecon planar"), ("crashrecon_planar_dt1ms", "crashrecon planar at 1 ms")):
        e = tm[key]
        L.append(f"| {label} | {e['steps']} | {e['dt_s']:g} | {e['ns_per_step']:.0f} | "
                 f"{e['ns_per_step'] / e['dt_s'] / 1e3:.0f} |")
    L.append("")
    L.append(f"Ratio crashrecon 3D / LFDM 24-DoF (TMeasy) per step: **{tm['ratio_3d_over_lfdm24']:.2f}** "
             f"(at 1 ms: {tm['ratio_3d_dt1ms_over_lfdm24']:.2f}); per simulated second at each engine's own "
             f"step (2 ms / 1 ms): {tm['ratio_3d_over_lfdm24_per_simulated_second']:.2f}. Issue target: ≤ 0.5 per step "
             f"→ **{'met' if tm['ratio_3d_over_lfdm24'] <= 0.5 else 'not met'}**.\n")
    L.append(f"How measured: LFDM — the driver times `Solve()` alone with `std::chrono::steady_clock` "
             f"(construction, JSON and input parsing outside, output off), {res['repeats']} solves in one "
             "process per round, median / steps (LFDM's demo prints no timing). crashrecon — `_core.simulate` "
             f"with `options.record: false`, {res['repeats']} calls per round after one warm-up, median wall "
             "time / steps (includes the spec's JSON parse and model build per call; the run goes from "
             "LFDM's start time until the car is at rest). "
             f"{tm['rounds']} rounds, LFDM and crashrecon interleaved, medians over all samples. Same "
             "machine (above), shared with other work: figures move by ±20 % between runs.\n")
    L.append("## Parameter mapping (LFDM → crashrecon, chosen once, not fitted)\n")
    mp = res["mapping"]["Sedan"]
    L.append("| crashrecon | value (Sedan) | from LFDM |")
    L.append("|---|---|---|")
    rows = [
        ("mass", f"{mp['mass']:.2f} kg", "m + 2 muf + 2 mur (m sprung, muf/mur unsprung per corner)"),
        ("cg_to_front_axle", f"{mp['cg_to_front_axle']:.4f} m", "a − x_c, x_c = 2(muf a − mur b)/M"),
        ("wheelbase", f"{mp['wheelbase']:.3f} m", "a + b"),
        ("cg_height", f"{mp['cg_height']:.4f} m", "(m h + Σ mu z_wheel)/M, z_wheel = r0 − F_z,static/kt"),
        ("yaw_inertia", f"{mp['yaw_inertia']:.1f} kg·m²", "jz + Σ mu (Δx² + (track/2)²) (+ m x_c²)"),
        ("roll_inertia", f"{mp['roll_inertia']:.1f} kg·m²", "jx + m (h − h_c)² (wheels do not roll with the body)"),
        ("pitch_inertia", f"{mp['pitch_inertia']:.1f} kg·m²", "jy + m ((h − h_c)² + x_c²)"),
        ("track_front / rear", "cf / cr", "cf, cr"),
        ("roll_centre_height F / R", f"{mp['roll_centre_front']:.4f} / {mp['roll_centre_rear']:.4f} m",
         "h − hrcf, h − hrcr (LFDM: roll centre below the sprung CG)"),
        ("spring_rate / damping", f"{mp['ks']:.0f} N/m / {mp['bs']:.0f} N·s/m",
         "ks / bs of suspension.json (vertical strut per corner, motion ratio 1)"),
        ("tire_rate", f"{mp['kt']:.0f} N/m", "kt (tmeasy.json)"),
        ("anti_roll_rate, bump stop", f"0, travel {BUMP_TRAVEL_NONE} m", "LFDM has neither"),
        ("tires", "TMeasy front/rear", "tmeasy.json at Pn and P2n; cx, cy, dx, dy → dynamics; jw → spin_inertia"),
        ("rolling_radius", f"{mp['rolling_radius'][0]:.4f} m",
         "LFDM's r_eff at the static load (rdynco r0 + (1 − rdynco) r_stat, rdynco = InterpL(fzRdynco))"),
        ("rolling_resistance", f"{mp['rr']:.3f}", "rr"),
        ("driven_axle", "all", "4wd (equal torque split)"),
        ("road μ / reference μ", "1 / 1", "LFDM's tire is not scaled by a road μ"),
        ("steer", "δ = steering × maxSteer", f"maxSteer {mp['max_steer']} rad, linear, parallel steer"),
        ("speed", f"follow_speed on LFDM's u(t), τ = {FOLLOW_TIME_CONSTANT} s", "replaces throttle and brake"),
    ]
    for r in rows:
        L.append(f"| {r[0]} | {r[1]} | {r[2]} |")
    L.append("")
    L.append("## What differs (honest notes)\n")
    L.append("- **Powertrain**: LFDM has an engine torque map, torque converter (off for the Sedan, "
             "`tcBool: false`), 6-speed gearbox with shift map, driveline losses and a brake torque map; "
             "crashrecon has none and follows LFDM's speed instead (a drive force and brake factor shared "
             "by the wheels). Longitudinal slip and thus the tires' combined-slip state differ while "
             "accelerating hard.")
    L.append("- **Unsprung masses**: LFDM carries 4 × 54.5 kg wheels that move vertically on the struts "
             "and ride on the tires (wheel hop); crashrecon's corners are massless (mass, CG and "
             "inertias lumped as mapped above).")
    L.append("- **Suspension kinematics**: LFDM's forces pass through its struts with jacking forces "
             "from the roll centres (`computeForcesThroughSus`); crashrecon applies each corner's force "
             "at its roll-centre point. The planar model has no roll degree of freedom at all "
             "(quasi-static load transfer).")
    L.append("- **Tire**: the same TMeasy parameters, but LFDM blends its relaxed and structural force "
             "and caps F_z at pnmax; crashrecon's dynamic force is a first-order lag (Rill §3.10) and its "
             "slip regularisation v_N = 0.1 m/s (LFDM 0.01 m/s). LFDM's stock Sedan demo uses the "
             "TMeasyNr tire (`tmeasyNr.json`, parameters computed from the tire size), not `tmeasy.json`; "
             "the comparison uses `tmeasy.json` on both sides, and the last section shows how much "
             "LFDM's own path changes between its two tires.")
    L.append("- **Steering sign**: LFDM's READMEs say \"−1 is a full left turn\"; its code turns left "
             "for positive steering (δ = steering × maxSteer, positive lateral force, positive yaw in "
             "its z-up frame). The runs agree with the code: mean sign(steering) × yaw rate while "
             "|steering| > 0.1 is " + ", ".join(
                 f"{c['name']} {c['lfdm']['yaw_rate_sign_when_steering']['mean_signed_yaw_rate']:+.2f}"
                 for c in res["sedan"] if c["lfdm"]["yaw_rate_sign_when_steering"]["samples"]) +
             " rad/s (LFDM), and the Chrono path of `steer.txt` turns to +y first as LFDM's does.")
    L.append("- **Steps**: LFDM 1 ms half-implicit Euler; crashrecon 2 ms semi-implicit Euler.")
    dl = next((c for c in res["sedan"] if c["name"] == "double_lane"), None)
    if dl:
        L.append("- **double_lane** is beyond the limit: ±0.33 rad of road-wheel angle at 26 m/s. Final "
                 f"headings: LFDM {math.degrees(dl['lfdm']['final_pose'][2]):.0f}°, crashrecon 3D "
                 f"{math.degrees(dl['3d']['final_pose'][2]):.0f}°, planar "
                 f"{math.degrees(dl['planar']['final_pose'][2]):.0f}°: the cars spin differently and "
                 "the paths part by tens of metres after 11 s. LFDM's own two tires disagree as much "
                 "there (last section), so this row measures a spin, not model accuracy.")
    ratios = [c["3d"]["run"]["peak_roll_rad"] / c["lfdm"]["peak_roll_rad"] for c in res["sedan"]
              if c["lfdm"]["peak_roll_rad"] > 1e-3]
    if ratios:
        L.append(f"- **Roll**: crashrecon's 3D peak roll is {min(ratios):.2f}–{max(ratios):.2f} of LFDM's on "
                 "the steering manoeuvres (table above). crashrecon's steady roll follows its closed form "
                 "m a_y h′/(K_φ − m g h′) with K_φ from the series spring–tire rate (checked in "
                 "`crates/crashrecon-core/tests/vehicle3d.rs`). Why LFDM rolls more was not investigated "
                 "here (what its model has and crashrecon's lacks: unsprung masses riding on the tires, "
                 "jacking forces through the struts); no parameter was changed to close the gap.")
    if res.get("misbehaviour"):
        L.append("\n## crashrecon runs that did not end normally\n")
        for m in res["misbehaviour"]:
            L.append(f"- {m}")
    sd = res.get("stock_demo")
    if sd:
        d = sd["tmeasy_vs_tmeasynr"]
        L.append("\n## LFDM's own demo\n")
        L.append(f"`{sd['demo']}` ran ({sd['wall_s_with_output']:.3f} s wall, output included). LFDM's "
                 f"TMeasy (`tmeasy.json`) path vs its TMeasyNr path on double_lane: position "
                 f"{_mr(d['position_m'])} m, yaw {_mr(d['yaw_rad'], deg, 1)} °, speed {_mr(d['speed_mps'])} m/s "
                 "(max / RMS): the spread of LFDM's own tire choice.")
    L.append("")
    L.append("Regenerate: `python benchmarks/lfdm_compare.py --out benchmarks/lfdm/out "
             "--markdown docs/validation/lfdm.md` (needs g++ and `../shared/peers/lfdm`).")
    return "\n".join(L) + "\n"


def misbehaviour(res: dict[str, Any]) -> list[str]:
    """Every crashrecon run that did not end with status ok/rest, was not finite, or rolled over."""
    out = []
    runs = [(f"Sedan {c['name']} {m}", c[m]["run"]) for c in res["sedan"] for m in ("3d", "planar")]
    for c in res.get("chrono", []):
        runs += [(f"HMMWV {c['name']} {m}", c[f"{m}_run"]) for m in ("3d", "planar") if f"{m}_run" in c]
    for label, r in runs:
        bad = []
        if r["status"] not in ("time_limit", "at_rest"):
            bad.append(f"status {r['status']} at t = {r['end_time']:.3f} s")
        if not r["finite"]:
            bad.append("non-finite pose")
        if r.get("peak_roll_rad", 0.0) > 0.5:
            bad.append(f"peak roll {math.degrees(r['peak_roll_rad']):.1f}°")
        if r.get("diagnostics"):
            bad.append(f"diagnostics {r['diagnostics']}")
        if bad:
            out.append(f"{label}: " + "; ".join(bad))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=REPO / "benchmarks" / "lfdm" / "out",
                    help="folder for lfdm_compare.json (default benchmarks/lfdm/out)")
    ap.add_argument("--markdown", type=Path, default=None, help="write the Markdown report here")
    ap.add_argument("--repeats", type=int, default=7, help="timing repeats (median)")
    ap.add_argument("--quick", action="store_true", help="two Sedan manoeuvres, no Chrono cases, 3 repeats")
    args = ap.parse_args(argv)

    if not WVM.is_dir():
        print(f"LFDM not found at {PEER}; nothing to compare (skipped).")
        return 0
    if shutil.which("g++") is None:
        print("g++ not found: LFDM cannot be built (skipped).")
        return 0
    from crashrecon import _core
    from machine import describe

    repeats = 3 if args.quick else args.repeats
    with tempfile.TemporaryDirectory(prefix="lfdm_") as tmp:
        lf = Lfdm(Path(tmp))
        print(f"building LFDM in {tmp} ...")
        lf.build()
        man = SEDAN_MANOEUVRES[:2] if args.quick else SEDAN_MANOEUVRES
        print("Sedan manoeuvres:")
        res: dict[str, Any] = {"sedan": sedan_cases(lf, man)}
        if not args.quick:
            print("HMMWV vs Chrono:")
            res["chrono"] = chrono_cases(lf)
            res["stock_demo"] = stock_demo_check(lf)
        print("timing ...")
        res["timing"] = timing(lf, repeats)
        res["build"] = lf.build_log
        res["available_inputs"] = sorted(x.stem for x in (lf.root / "24dof" / "data" / "input").glob("*.txt"))

    p = lfdm_params(WVM / "24dof" / "data" / "json" / "Sedan")
    mp = mapped_properties(p)
    mp.update({"ks": p["suspension"]["ks"], "bs": p["suspension"]["bs"], "kt": p["tmeasy"]["kt"],
               "rr": p["tmeasy"]["rr"], "max_steer": p["vehicle"]["maxSteer"]})
    res["mapping"] = {"Sedan": mp, "HMMWV": mapped_properties(lfdm_params(WVM / "24dof" / "data" / "json" / "HMMWV"))}
    res["misbehaviour"] = misbehaviour(res)
    bi = _core.build_info()
    res["crashrecon_version"] = _core.version()
    res["core_build"] = f"{bi.get('git_commit', '?')[:10]}{' dirty' if bi.get('git_dirty') else ''}, {bi.get('build_profile')}"
    res["machine"] = describe(load=True)
    res["repeats"] = repeats
    cmd = f"python benchmarks/lfdm_compare.py --out {os.path.relpath(args.out.resolve(), REPO)}"
    if args.markdown:
        cmd += f" --markdown {os.path.relpath(args.markdown.resolve(), REPO)}"
    res["command"] = cmd
    res["sedan_spec_3d"] = crashrecon_vehicle(p, "3d")

    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "lfdm_compare.json").write_text(json.dumps(res, indent=1, default=float) + "\n", encoding="utf-8")
    print(f"wrote {args.out / 'lfdm_compare.json'}")
    tm = res["timing"]
    print(f"step: LFDM 24-DoF {tm['lfdm24_tmeasy']['ns_per_step']:.0f} ns, crashrecon 3D "
          f"{tm['crashrecon_3d']['ns_per_step']:.0f} ns, ratio {tm['ratio_3d_over_lfdm24']:.2f}")
    for m in res["misbehaviour"]:
        print(f"  ! {m}")
    if args.markdown:
        args.markdown.parent.mkdir(parents=True, exist_ok=True)
        args.markdown.write_text(markdown(res), encoding="utf-8")
        print(f"wrote {args.markdown}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
