"""Tables 3c and 3d: what limits the blind speeds of Table 3b, measured rather than argued.

* **3c — speed profile of the rest evidence.** For each trajectory test, the impact speeds
  of the moving vehicles are held at k × the measured speeds (k on a grid, the measured
  ratio kept) and everything 3a (fitted) frees — ε, μ, impulse-point offset, post-impact
  steer and rolling resistance of each vehicle — is fitted to the rest poses by the same
  optimizer. The curve δ_T(k) is the best rest-pose fit the model can reach at each speed
  scale. A blind method that only minimises the rest-pose misfit ends near the k of the
  smallest δ_T, so (k_best − 1) is the speed error that the model and this evidence leave
  even to a perfect search; a flat curve means the rest poses cannot tell the speeds apart.
* **3d — run-out from the measured separation state** (tests with Vossou 2018 separation
  velocities *and* Day 2004 geometry: RICSAC 3, 6, 10). Each vehicle starts at its impact
  pose with its measured separation velocity and yaw rate, without the impulse and without
  secondary contact, so the impulse model is out of the comparison and what remains is the
  run-out model with the unknown post-impact conditions: (a) the 3a rule's common rolling
  resistance, no steer; (b) rolling resistance and steer of each vehicle fitted to the rest
  poses (bounds of :class:`~crashrecon.validation.settings.BlindSettings`). The start at
  the impact pose (not the separation pose, which no source gives) is an approximation of
  the order of the ~0.1 s contact.

  Beside it, a bound that needs no simulation: a rigid car spinning at ω₀ on Coulomb
  friction μ turns at least θ_min = I_z ω₀² / (2 M_max) before its yaw stops, with M_max =
  μ g Σ m_i r_i the largest yaw moment the tires can give (static axle loads m_i, wheel
  distances r_i from the CG). It is an estimate, not a strict bound (load transfer shifts
  the axle loads), but a measured turn near or below θ_min means the tires would have had
  to spend nearly all their friction on stopping the yaw and almost none on the
  translation: a run-out model that spends it on both turns the car farther.
* **3f — the same profile on a synthetic twin.** The 3a (fitted) parameters of each test,
  at the measured speeds, are simulated, and the simulated rest poses (for RICSAC 10's
  Torino: the pose where its path passes closest to the box) replace the measured ones as
  evidence. The twin is what the test would look like if the model were exact, so its
  profile δ_T(k) separates the two limits of 3c: (a) *identifiability* — every k whose twin
  δ_T is no larger than the misfit the model leaves on the real test at the measured speeds
  (3c, k = 1) fits the twin as well as the model fits reality, so no evidence of that
  quality could tell those speeds apart, even with an exact model; (b) *search* — the twin
  has an exact fit at k = 1 (δ_T = 0), so a twin δ_T at k = 1 well above zero, or a twin
  k_best ≠ 1, is the search failing, not the evidence.
* **3g — the needle: how wide is the twin's exact fit?** Around each twin's exact
  parameters (speeds as measured), δ_T of seeded uniform samples in boxes of ± a fraction of
  every free parameter's search range, and of each parameter alone moved by ± 1 % of its
  range. Where δ_T rises to several percent within a box of ± 0.5 % the basin of the exact
  fit is a needle that no search of a few thousand simulations over the whole box can be
  expected to find (3f's search miss, measured rather than argued).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .. import engine
from ..colm import G
from .data import ROLES, RicsacTest
from .frames import wrap_deg
from .scenario import trajectory_layout
from .settings import Settings
from .trajectory import (
    _base_spec,
    _evidence,
    _free,
    parallel_map,
    rest_errors,
    trajectory_tests,
)

__all__ = ["coulomb_min_rotation_deg", "needle_table", "runout_table", "speed_profile_table", "twin_evidence",
           "twin_profile_table"]


# --------------------------------------------------------------------------------------------
# 3c: speed profile
# --------------------------------------------------------------------------------------------


def _fit_rests(test: RicsacTest, spec: dict[str, Any], free: list[dict[str, Any]], settings: Settings,
               budget: int, restarts: int, evidence: dict[str, Any] | None = None) -> Any:
    from ..reconstruct import reconstruct

    return reconstruct(spec, evidence=_evidence(test) if evidence is None else evidence, free=free, seed=settings.blind.seed, max_evals=budget,
                       restarts=restarts, extend=1.0, threads=settings.blind.threads)


def _profile_points(test: RicsacTest, settings: Settings, evidence: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """δ_T of the best rest-pose fit at each speed factor of ``LimitSettings.profile_factors``
    (``evidence``: the measured rest poses when None)."""
    lim, f = settings.limits, settings.forward
    measured = trajectory_layout(test).speeds

    def point(k: float) -> dict[str, Any]:
        layout = trajectory_layout(test, tuple(k * s for s in measured))
        spec = _base_spec(test, layout, settings, restitution=f.restitution, friction=f.friction, drag=(0.05, 0.05))
        fit = _fit_rests(test, spec, _free(layout, settings, speeds=False, drag_prior=None), settings,
                         lim.profile_budget, lim.profile_restarts, evidence=evidence)
        return {"k": float(k), "delta_T": float(fit.delta_T), "simulations": int(fit.simulations), "values": fit.values}

    return parallel_map(point, list(lim.profile_factors), settings)


def speed_profile_table(tests: list[RicsacTest], settings: Settings,
                        progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Table 3c (module doc): best rest-pose fit δ_T at k × the measured impact speeds."""
    lim = settings.limits
    out_tests = []
    for t in trajectory_tests(tests):
        if progress:
            progress(f"3c speed profile: {t.id}")
        measured = trajectory_layout(t).speeds
        points = _profile_points(t, settings)
        best = min(points, key=lambda p: p["delta_T"])
        at_one = min(points, key=lambda p: abs(p["k"] - 1.0))
        # the speed factors whose fit is at least as good as the fit at the measured speeds
        as_good = [p["k"] for p in points if p["delta_T"] <= at_one["delta_T"]]
        out_tests.append({
            "test": t.number, "in_statistics": t.in_statistics, "measured_speeds": list(measured),
            "points": points, "k_best": best["k"], "delta_T_best": best["delta_T"],
            "delta_T_measured": at_one["delta_T"], "k_as_good": [min(as_good), max(as_good)],
            "implied_error_pct": 100.0 * (best["k"] - 1.0),
        })
    stat = [r for r in out_tests if r["in_statistics"]]
    return {"tests": out_tests, "factors": list(lim.profile_factors),
            "implied_mean_abs_pct": float(np.mean([abs(r["implied_error_pct"]) for r in stat])) if stat else None,
            "implied_max_abs_pct": float(np.max([abs(r["implied_error_pct"]) for r in stat])) if stat else None}


# --------------------------------------------------------------------------------------------
# 3f: the speed profile on a synthetic twin
# --------------------------------------------------------------------------------------------


def twin_evidence(test: RicsacTest, settings: Settings, values: dict[str, float]) -> dict[str, Any]:
    """The evidence of ``test``'s synthetic twin (module doc, 3f): the rest poses (ISO, rad)
    of the simulation at the measured speeds with the free parameters at ``values`` (spec
    paths of Table 3a fitted); a measured position that is not a free rest becomes the pose
    where the simulated path passes closest to it. With the key ``impacts``: what the
    impulses of that simulation did (count; the secondary impulse that dissipated the most;
    the sustained contacts, each with its span and work)."""
    from ..spec_paths import set_spec_path

    f = settings.forward
    layout = trajectory_layout(test)
    spec = _base_spec(test, layout, settings, restitution=f.restitution, friction=f.friction, drag=(0.05, 0.05),
                      record=True)
    for path, v in values.items():
        set_spec_path(spec, path, v)
    result = engine.simulate(spec)
    pose = np.asarray(result.history["pose"])
    measured = _evidence(test)
    twin: dict[str, Any] = {}
    for key in ("rest", "positions"):
        for item in measured.get(key, []):
            i = item["vehicle"]
            if key == "rest":
                x, y, h = (float(q) for q in result.rest_poses[i])
            else:
                j = int(np.argmin(np.hypot(pose[i, :, 0] - item["position"][0], pose[i, :, 1] - item["position"][1])))
                x, y, h = (float(q) for q in pose[i, j])
            twin.setdefault(key, []).append({"vehicle": i, "position": [x, y], "heading": h})
    impacts = list(result.impacts or [])
    largest = max(impacts[1:], key=lambda im: im["energy_dissipated"], default=None)
    twin["impacts"] = {"count": len(impacts), "first_energy": impacts[0]["energy_dissipated"] if impacts else None,
                       "largest_secondary": None if largest is None else {
                           "time": float(largest["time"]), "energy": float(largest["energy_dissipated"]),
                           "yaw_rate_before": [float(b["velocity_before"][2]) for b in largest["bodies"]],
                           "yaw_rate_after": [float(b["velocity_after"][2]) for b in largest["bodies"]],
                           "vehicles": [int(b["vehicle"]) for b in largest["bodies"]]},
                       "contacts": [_contact_summary(c) for c in result.contacts or []]}
    return twin


def _contact_summary(contact: dict[str, Any]) -> dict[str, Any]:
    """A sustained contact of a simulation: its span and the work its impulses did."""
    return {"start": float(contact["start"]), "end": float(contact["end"]),
            "work": float(contact["normal_work"] + contact["friction_work"])}


def twin_profile_table(tests: list[RicsacTest], settings: Settings, fitted: dict[str, Any], profile: dict[str, Any],
                       progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Table 3f (module doc): the speed profile of 3c on each test's synthetic twin, built from
    the 3a (fitted) parameters ``fitted``; ``profile``: Table 3c (its δ_T at k = 1 is the
    misfit on the real test)."""
    fits = fitted["fits"]
    real = {r["test"]: r for r in profile["tests"]}
    out_tests = []
    for t in trajectory_tests(tests):
        fit = fits.get(t.number) or fits.get(str(t.number))
        if fit is None or t.number not in real:
            continue
        if progress:
            progress(f"3f twin profile: {t.id}")
        twin = twin_evidence(t, settings, fit["values"])
        impacts = twin.pop("impacts")
        points = _profile_points(t, settings, evidence=twin)
        best = min(points, key=lambda p: p["delta_T"])
        at_one = min(points, key=lambda p: abs(p["k"] - 1.0))
        floor = real[t.number]["delta_T_measured"]
        alike = [p["k"] for p in points if p["delta_T"] <= floor]
        out_tests.append({
            "test": t.number, "in_statistics": t.in_statistics, "points": points, "fitted_impacts": impacts,
            "k_best": best["k"], "delta_T_at_one": at_one["delta_T"], "real_delta_T_at_one": floor,
            "k_alike": [min(alike), max(alike)] if alike else None,
            "undetermined_pct": 100.0 * max(abs(k - 1.0) for k in alike) if alike else 0.0,
            "search_missed": any(p["delta_T"] < at_one["delta_T"] - settings.limits.twin_search_margin
                                 for p in points if p is not at_one),
        })
    stat = [r for r in out_tests if r["in_statistics"]]
    return {"tests": out_tests, "factors": list(settings.limits.profile_factors),
            "undetermined_mean_pct": float(np.mean([r["undetermined_pct"] for r in stat])) if stat else None,
            "undetermined_max_pct": float(np.max([r["undetermined_pct"] for r in stat])) if stat else None}


def needle_table(tests: list[RicsacTest], settings: Settings, fitted: dict[str, Any], twin_profile: dict[str, Any] | None = None,
                 progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Table 3g (module doc): δ_T around each twin's exact fit. ``twin_profile`` (Table 3f)
    supplies the δ_T its search reached at k = 1, reported beside."""
    from ..reconstruct import objective_of

    lim, f = settings.limits, settings.forward
    reached = {r["test"]: r["delta_T_at_one"] for r in (twin_profile or {}).get("tests", [])}
    out_tests = []
    for t in trajectory_tests(tests):
        fit = fitted["fits"].get(t.number) or fitted["fits"].get(str(t.number))
        if fit is None:
            continue
        if progress:
            progress(f"3g needle: {t.id}")
        twin = twin_evidence(t, settings, fit["values"])
        twin.pop("impacts")
        layout = trajectory_layout(t)
        spec = _base_spec(t, layout, settings, restitution=f.restitution, friction=f.friction, drag=(0.05, 0.05))
        obj = objective_of(spec, evidence=twin, free=_free(layout, settings, speeds=False, drag_prior=None),
                           threads=settings.blind.threads)
        x0 = np.array([fit["values"][p.path] for p in obj.params])
        lo = np.array([p.lower for p in obj.params])
        hi = np.array([p.upper for p in obj.params])
        rng = np.random.default_rng(lim.needle_seed + t.number)
        boxes = []
        for frac in lim.needle_fractions:
            x = np.clip(x0 + (2.0 * rng.random((lim.needle_samples, len(x0))) - 1.0) * frac * (hi - lo), lo, hi)
            d = np.asarray(obj.evaluate(x)["delta_T"], dtype=float)
            boxes.append({"fraction": float(frac), "median_delta_T": float(np.median(d)),
                          "share_below_threshold": float(np.mean(d < lim.needle_threshold))})
        oat = []
        for j, p in enumerate(obj.params):
            step = lim.needle_oat_fraction * (hi[j] - lo[j])
            x = np.tile(x0, (2, 1))
            x[0, j] += step
            x[1, j] -= step
            d = np.asarray(obj.evaluate(np.clip(x, lo, hi))["delta_T"], dtype=float)
            oat.append({"path": p.path, "label": p.label, "max_delta_T": float(np.max(d))})
        out_tests.append({"test": t.number, "in_statistics": t.in_statistics,
                          "delta_T_exact": float(obj.evaluate(x0[None, :])["delta_T"][0]),
                          "search_delta_T_at_one": reached.get(t.number), "boxes": boxes,
                          "one_at_a_time": sorted(oat, key=lambda r: -r["max_delta_T"])})
    return {"tests": out_tests, "threshold": lim.needle_threshold, "samples": lim.needle_samples,
            "oat_fraction": lim.needle_oat_fraction}


# --------------------------------------------------------------------------------------------
# 3d: run-out from the measured separation state
# --------------------------------------------------------------------------------------------


def coulomb_min_rotation_deg(spec_vehicle: dict[str, Any], yaw_rate: float, mu: float) -> float:
    """θ_min (degrees) of a rigid car of the core vehicle spec ``spec_vehicle`` spinning at
    ``yaw_rate`` (rad/s) on friction ``mu`` (module doc): I_z ω² / (2 μ g Σ m_i r_i), static
    axle loads."""
    m, iz = spec_vehicle["mass"], spec_vehicle["yaw_inertia"]
    a = spec_vehicle["cg_to_front_axle"]
    b = spec_vehicle["wheelbase"] - a
    r_front = math.hypot(a, 0.5 * spec_vehicle["track_front"])
    r_rear = math.hypot(b, 0.5 * spec_vehicle["track_rear"])
    lever = (b * r_front + a * r_rear) / (a + b)  # static load shares b/L front, a/L rear
    m_max = mu * G * m * lever
    return math.degrees(iz * yaw_rate * yaw_rate / (2.0 * m_max))


def _runout_spec(test: RicsacTest, settings: Settings, drag: tuple[float, float]) -> dict[str, Any]:
    """Both vehicles at their impact poses with the measured separation velocities (Vossou
    2018 → ISO: the Day-frame ISO image is the Vossou frame turned by 180°, ``frames.py``),
    no impulse, no contact."""
    f = settings.forward
    layout = trajectory_layout(test)
    spec = _base_spec(test, layout, settings, restitution=f.restitution, friction=f.friction, drag=drag)
    spec["impacts"] = []
    spec["contact"]["enabled"] = False
    for i, r in enumerate(ROLES):
        vx, vy, w = test.velocities(r, "separation")
        ini = spec["vehicles"][i]["initial"]
        ini["speed"] = math.hypot(vx, vy)
        ini["course"] = math.atan2(-vy, -vx)
        ini["yaw_rate"] = float(w)
    return spec


def _runout_rows(test: RicsacTest, spec: dict[str, Any], result: Any, settings: Settings) -> list[dict[str, Any]]:
    layout = trajectory_layout(test)
    errs = rest_errors(test, layout, result.rest_poses, result.history)
    rows = []
    for i, r in enumerate(ROLES):
        w = float(test.velocities(r, "separation")[2])
        impact_h = test.day_pose(r, "impact").heading_deg
        rest_h = test.day_pose(r, "rest").heading_deg
        # measured rotation from impact to rest, the smallest turn, signed positive in the
        # sense of the separation yaw rate (Day's frame turns the other way: ψ̇_Day = −Ω_V)
        turn = wrap_deg(rest_h - impact_h) * (-1.0 if w > 0 else 1.0)
        e = errs[r]
        rows.append({"test": test.number, "vehicle": r, "name": test.vehicle(r).name,
                     "in_statistics": test.in_statistics, "valid_rest": e.get("valid_rest", True),
                     "range_pct": e.get("range_pct"), "heading_deg": e.get("heading_deg"), "l_act_m": e.get("l_act_m"),
                     "separation_yaw_rate": w, "measured_turn_deg": turn if abs(w) > 1e-9 else None,
                     "coulomb_min_turn_deg": coulomb_min_rotation_deg(spec["vehicles"][i], w, settings.forward.road_mu)})
    return rows


def runout_table(tests: list[RicsacTest], settings: Settings, rule_drag: float, *, fit: bool = True,
                 progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Table 3d (module doc). ``rule_drag``: the 3a rule's common post-impact rolling
    resistance; ``fit``: also fit rolling resistance and steer of each vehicle."""
    lim, b = settings.limits, settings.blind
    rule_rows, fit_rows, fits = [], [], {}
    for t in trajectory_tests(tests):
        if not t.has_velocities:
            continue
        if progress:
            progress(f"3d run-out: {t.id}")
        spec = _runout_spec(t, settings, (rule_drag, rule_drag))
        spec["options"]["record"] = True
        rule_rows += _runout_rows(t, spec, engine.simulate(spec), settings)
        if not fit:
            continue
        free = []
        for i in range(2):
            free.append({"path": f"vehicles[{i}].rolling_resistance", "bounds": list(b.rolling_resistance_bounds),
                         "label": f"post-impact rolling resistance {ROLES[i]}"})
            free.append({"path": f"vehicles[{i}].inputs.steer.value[0]", "bounds": [-b.steer_bound, b.steer_bound],
                         "label": f"post-impact steer {ROLES[i]}"})
        result = _fit_rests(t, spec, free, settings, lim.runout_budget, lim.profile_restarts)
        fits[t.number] = {"values": result.values, "delta_T": float(result.delta_T),
                          "at_bound": [p["path"] for p in result.as_dict()["parameters"] if p["at_bound"]]}
        fit_rows += _runout_rows(t, result.result.spec, result.result, settings)
    return {"rule_rows": rule_rows, "fit_rows": fit_rows, "fits": fits, "rule_drag": rule_drag}
