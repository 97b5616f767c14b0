"""Table 3: from the impact to rest, RICSAC 2, 3, 6, 10 (Day 2004's geometry, ISO frame).

Error measures are Day's (SAE 2004-01-1207, p. 4 and Table 8): the **range error** is the
distance between the simulated and the measured rest position as a percentage of L_act,
the distance from the impact position to the measured rest; the **heading error** is the
simulated minus the measured rest heading, degrees, in Day's frame (so that its sign reads
as in Day's Table 8). RICSAC 10's Torino struck a transformer box: its Table 7 row is the
state at the box, not a free rest, so it is compared where the simulated path passes
closest to that point (error as a percentage of the impact-to-box distance) and left out
of the rest statistics.

* **3a, rule** — measured impact speeds and states; ε, μ and the crush-centroid impulse
  point by :class:`~crashrecon.validation.settings.ForwardRules`; no braking or steering
  (as in the tests); one post-impact rolling resistance for every wheel of every vehicle,
  fitted once over all four tests (reported as fitted).
* **3a, fitted** — measured impact speeds; ε, μ, impulse-point offset, post-impact steer and
  rolling resistance of each vehicle fitted to the rest poses by the reconstruction
  optimizer (reported as fitted: this is how well the model *can* reproduce the tests when
  the unknown post-impact conditions are tuned, as Day tuned SIMON's wheel lock-ups).
* **3b, blind** — the impact speeds of the moving vehicles are free too; the same
  optimizer, bounds and budget for every test (:class:`BlindSettings`). The post-impact
  rolling resistance has a prior calibrated without the test itself: the median of the
  values fitted in 3a (speeds as measured) on the *other* tests (leave one out).
* **3e, blind with the crush energy** — as 3b, and the energy the first impulse dissipates
  is compared with the CRASH3 crush energy of both vehicles (:mod:`crashrecon.crush`), with a
  tolerance calibrated without the test itself (:func:`crush_energy_evidence`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .. import engine
from .data import ROLES, RicsacTest
from .frames import day_to_iso, iso_to_day, wrap_deg
from .scenario import Layout, damage_wheels, scenario, trajectory_layout
from .settings import Settings
from .stats import summary

__all__ = ["blind_table", "fitted_table", "forward_rule_table", "rest_errors", "trajectory_tests"]


def parallel_map(fn: Callable[[Any], Any], items: list[Any], settings: Settings) -> list[Any]:
    """``[fn(x) for x in items]``, up to ``BlindSettings.parallel_searches`` at once on threads
    (the engine releases the GIL; the results, in order, do not depend on the count)."""
    workers = max(1, int(settings.blind.parallel_searches))
    if workers == 1 or len(items) < 2:
        return [fn(x) for x in items]
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(min(workers, len(items))) as pool:
        return list(pool.map(fn, items))


def trajectory_tests(tests: list[RicsacTest]) -> list[RicsacTest]:
    """The tests with impact and rest geometry."""
    return [t for t in tests if t.has_geometry]


def _measured_rest_iso(test: RicsacTest, role: str) -> tuple[float, float, float]:
    p = test.day_pose(role, "rest")
    return day_to_iso(p.x, p.y, p.heading_deg)


def _base_spec(test: RicsacTest, layout: Layout, settings: Settings, *, restitution: float, friction: float,
               drag: tuple[float, float], record: bool = False) -> dict[str, Any]:
    f = settings.forward
    spec = scenario(test, layout, restitution=restitution, friction=friction, road_mu=f.road_mu, t_max=f.t_max,
                    contact=f.secondary_contact, rolling_resistance=drag, record=record)
    # the secondary-contact coefficients follow the rule values
    spec["contact"]["restitution"] = f.restitution
    spec["contact"]["friction"] = f.friction
    for v in spec["vehicles"]:
        v["inputs"] = {"steer": {"at": [0.0], "value": [0.0]}}
    return spec


def rest_errors(test: RicsacTest, layout: Layout, rest_iso: np.ndarray, history: dict[str, np.ndarray] | None = None,
                k: int | None = None) -> dict[str, Any]:
    """Day's range and heading errors of vehicle ``k`` (or both) from simulated rest poses
    (ISO, rad). ``history`` (pose (V, T, 3)) is needed for a vehicle whose rest is not free."""
    out = {}
    for i, r in enumerate(ROLES):
        if k is not None and i != k:
            continue
        mx, my, mh = _measured_rest_iso(test, r)
        ix, iy, _ = layout.poses[i]
        l_act = math.hypot(mx - ix, my - iy)
        valid, why = test.rest_valid(r)
        if valid:
            sx, sy, sh = rest_iso[i]
            at = "rest"
        else:
            if history is None:
                out[r] = {"valid_rest": False, "why": why, "range_pct": None, "heading_deg": None}
                continue
            pose = history["pose"][i]
            d = np.hypot(pose[:, 0] - mx, pose[:, 1] - my)
            j = int(np.argmin(d))
            sx, sy, sh = pose[j]
            at = "closest point of the path to the measured point"
        dist = math.hypot(sx - mx, sy - my)
        # heading error in Day's frame: (−ψ_sim) − (−ψ_meas) = −(ψ_sim − ψ_meas) in ISO
        heading_err = wrap_deg(-(math.degrees(sh) - mh))
        dx, dy, dh = iso_to_day(sx, sy, math.degrees(sh))
        out[r] = {
            "valid_rest": valid, "why": why, "compared_at": at,
            "range_m": dist, "range_pct": 100.0 * dist / l_act, "l_act_m": l_act,
            "heading_deg": heading_err,
            "sim_rest_day": [dx, dy, wrap_deg(dh)],
            "measured_rest_day": [test.day_pose(r, "rest").x, test.day_pose(r, "rest").y, test.day_pose(r, "rest").heading_deg],
        }
    return out


def _day_programs(test: RicsacTest, role: str) -> dict[str, Any]:
    """Day's SIMON and EDSMAC4 errors (Table 8, as printed) for one vehicle."""
    out = {}
    for prog in ("simon", "edsmac4"):
        t8 = test.day_table8(prog)
        if t8:
            out[prog] = {"range_pct": t8[f"{role}_range_pct"], "heading_deg": t8[f"{role}_heading_deg"]}
    return out


def _rows(test: RicsacTest, errs: dict[str, Any], extra: Callable[[int, str], dict[str, Any]] | None = None) -> list[dict[str, Any]]:
    rows = []
    for i, r in enumerate(ROLES):
        e = errs[r]
        row = {"test": test.number, "vehicle": r, "name": test.vehicle(r).name, "in_statistics": test.in_statistics,
               **e, "day": _day_programs(test, r)}
        if extra:
            row.update(extra(i, r))
        rows.append(row)
    return rows


def _summaries(rows: list[dict[str, Any]], keys: tuple[str, ...] = ("range_pct", "heading_deg")) -> dict[str, Any]:
    """Per vehicle role (v1, v2) and all, over free rests of tests in the statistics."""
    ok = [r for r in rows if r["in_statistics"] and r.get("valid_rest", True)]
    out: dict[str, Any] = {}
    for group, sel in (("v1", [r for r in ok if r["vehicle"] == "v1"]), ("v2", [r for r in ok if r["vehicle"] == "v2"]),
                       ("all", ok)):
        out[group] = {key: summary(r.get(key) for r in sel) for key in keys}
        for prog in ("simon", "edsmac4"):
            out[group][prog] = {key: summary((r["day"].get(prog) or {}).get(key) for r in sel) for key in ("range_pct", "heading_deg")}
    return out


# --------------------------------------------------------------------------------------------
# 3a, rule
# --------------------------------------------------------------------------------------------


def _drag_fit(tests: list[RicsacTest], settings: Settings) -> tuple[float, dict[float, float]]:
    """Common post-impact rolling resistance minimising the mean range error over the free
    rests of ``tests`` (grid search); returns (value, mean range error per grid value)."""
    f = settings.forward
    grid = np.array(f.drag_fit_grid, dtype=float)
    total = np.zeros(len(grid))
    count = 0
    for t in tests:
        layout = trajectory_layout(t)
        spec = _base_spec(t, layout, settings, restitution=f.restitution, friction=f.friction, drag=(0.01, 0.01))
        out = engine.batch(spec, ["vehicles[0].rolling_resistance", "vehicles[1].rolling_resistance"],
                           np.column_stack([grid, grid]))
        for i, r in enumerate(ROLES):
            if not t.rest_valid(r)[0]:
                continue
            mx, my, _ = _measured_rest_iso(t, r)
            ix, iy, _ = layout.poses[i]
            l_act = math.hypot(mx - ix, my - iy)
            pose = np.asarray(out["rest_pose"])[:, i, :]
            total += 100.0 * np.hypot(pose[:, 0] - mx, pose[:, 1] - my) / l_act
            count += 1
    mean = total / max(count, 1)
    best = float(grid[int(np.argmin(mean))])
    return best, {float(g): float(m) for g, m in zip(grid, mean)}


def forward_rule_table(tests: list[RicsacTest], settings: Settings) -> dict[str, Any]:
    """Table 3a with the one rule (module doc)."""
    f = settings.forward
    traj = trajectory_tests(tests)
    if f.post_impact_rolling_resistance is None:
        drag, curve = _drag_fit([t for t in traj if t.in_statistics], settings)
        drag_note = "fitted: one value for every wheel of every vehicle, minimising the mean range error over the four tests"
    else:
        drag, curve = f.post_impact_rolling_resistance, {}
        drag_note = "set in ForwardRules"
    rows = []
    for t in traj:
        layout = trajectory_layout(t)
        spec = _base_spec(t, layout, settings, restitution=f.restitution, friction=f.friction, drag=(drag, drag), record=True)
        result = engine.simulate(spec)
        errs = rest_errors(t, layout, result.rest_poses, result.history)
        extra = {"status": result.status, "impacts": len(result.impacts), "impulse_point_gap_m": layout.centroid_gap}
        rows += _rows(t, errs, lambda i, r, extra=extra: extra)
    free_rolling = []
    for t in traj:
        layout = trajectory_layout(t)
        spec = _base_spec(t, layout, settings, restitution=f.restitution, friction=f.friction, drag=(None, None), record=True)
        result = engine.simulate(spec)
        errs = rest_errors(t, layout, result.rest_poses, result.history)
        free_rolling += _rows(t, errs)
    return {
        "rows": rows, "summary": _summaries(rows),
        "post_impact_rolling_resistance": drag, "drag_note": drag_note, "drag_curve": curve,
        "free_rolling_summary": _summaries(free_rolling),
    }


# --------------------------------------------------------------------------------------------
# 3a fitted and 3b blind: the reconstruction optimizer
# --------------------------------------------------------------------------------------------


def _evidence(test: RicsacTest) -> dict[str, Any]:
    """Rest poses (ISO, rad) as evidence; a rest that is not free becomes a position the
    path passed through (RICSAC 10's Torino at the transformer box)."""
    ev: dict[str, Any] = {"rest": []}
    for i, r in enumerate(ROLES):
        x, y, h = _measured_rest_iso(test, r)
        item = {"vehicle": i, "position": [x, y], "heading": math.radians(h)}
        if test.rest_valid(r)[0]:
            ev["rest"].append(item)
        else:
            ev.setdefault("positions", []).append(item)
    return ev


def _free(layout: Layout, settings: Settings, *, speeds: bool, drag_prior: float | None) -> list[dict[str, Any]]:
    b = settings.blind
    free: list[dict[str, Any]] = []
    if speeds:
        for i in range(2):
            if layout.speeds[i] > 0.0:  # a car standing still at impact is known to stand
                free.append({"path": f"vehicles[{i}].initial.speed", "bounds": list(b.speed_bounds),
                             "label": f"impact speed {ROLES[i]}"})
    px, py = layout.point
    d = b.point_offset_bound
    free += [
        {"path": "impacts[0].restitution", "bounds": list(b.restitution_bounds), "label": "restitution"},
        {"path": "impacts[0].friction", "bounds": list(b.friction_bounds), "label": "inter-vehicle friction"},
        {"path": "impacts[0].point[0]", "bounds": [px - d, px + d], "label": "impulse point x"},
        {"path": "impacts[0].point[1]", "bounds": [py - d, py + d], "label": "impulse point y"},
    ]
    for i in range(2):
        item: dict[str, Any] = {"path": f"vehicles[{i}].rolling_resistance", "bounds": list(b.rolling_resistance_bounds),
                                "label": f"post-impact rolling resistance {ROLES[i]}"}
        if drag_prior is not None:
            item["prior"] = {"distribution": "truncated_normal", "mean": drag_prior, "sd": b.drag_prior_sd,
                             "low": b.rolling_resistance_bounds[0], "high": b.rolling_resistance_bounds[1]}
            item["start"] = drag_prior
        free.append(item)
        free.append({"path": f"vehicles[{i}].inputs.steer.value[0]", "bounds": [-b.steer_bound, b.steer_bound],
                     "label": f"post-impact steer {ROLES[i]}"})
    return free


def _problem(test: RicsacTest, settings: Settings, *, speeds: bool, drag_prior: float | None,
             wheel_locks: bool = False, crush_energy: tuple[float, float] | None = None
             ) -> tuple[Layout, dict[str, Any], dict[str, Any], list[dict[str, Any]]]:
    """(layout, spec, evidence, free) of one fit of Tables 3a fitted, 3b and 3e."""
    f, b = settings.forward, settings.blind
    layout = trajectory_layout(test)
    if speeds:
        # blind: the case starts from a neutral guess, not from the measured speeds
        layout = Layout(layout.frame, layout.poses, layout.courses,
                        tuple((b.start_speed if s > 0 else 0.0) for s in layout.speeds),
                        layout.point, layout.tangent_deg, layout.centroid_gap, layout.placed)
    d0 = drag_prior if drag_prior is not None else f.post_impact_rolling_resistance or 0.05
    spec = _base_spec(test, layout, settings, restitution=f.restitution, friction=f.friction, drag=(d0, d0))
    free = _free(layout, settings, speeds=speeds, drag_prior=drag_prior)
    if wheel_locks:
        for i, r in enumerate(ROLES):
            spec["vehicles"][i]["inputs"]["brake"] = [{"at": [0.0], "value": [0.0]} for _ in range(4)]
            free += [{"path": f"vehicles[{i}].inputs.brake[{j}].value[0]", "bounds": list(b.damage_wheel_brake),
                      "label": f"post-impact brake factor {r} wheel {j}"} for j in damage_wheels(test.vehicle(r))]
    evidence = _evidence(test)
    if crush_energy is not None:
        energy, tolerance = crush_energy
        evidence["energy"] = [{"impact": 0, "energy": energy, "tolerance": tolerance,
                               "label": "crush energy of both vehicles (CRASH3)"}]
    return layout, spec, evidence, free


def _first_impact_energy(result: Any) -> float | None:
    """Energy the first impulse of a simulation dissipated, J (None without impacts)."""
    impacts = list(result.impacts or [])
    return float(impacts[0]["energy_dissipated"]) if impacts else None


def _reconstruct(test: RicsacTest, settings: Settings, *, speeds: bool, drag_prior: float | None,
                 wheel_locks: bool = False, crush_energy: tuple[float, float] | None = None) -> dict[str, Any]:
    """One fit of Tables 3a fitted (``speeds=False``), 3b and 3e; a blind fit (``speeds``)
    is the best of ``BlindSettings.blind_starts`` searches by objective."""
    from ..reconstruct import reconstruct

    b = settings.blind
    layout, spec, evidence, free = _problem(test, settings, speeds=speeds, drag_prior=drag_prior,
                                            wheel_locks=wheel_locks, crush_energy=crush_energy)
    seeds = [b.seed + k for k in range(b.blind_starts if speeds else 1)]
    fits = parallel_map(lambda seed: reconstruct(spec, evidence=evidence, free=free, seed=seed, max_evals=b.budget,
                                                 restarts=b.restarts, extend=b.extend, threads=b.threads),
                        seeds, settings)
    best = min(range(len(fits)), key=lambda k: fits[k].objective)
    fit = fits[best]
    values = fit.values
    result = fit.result
    errs = rest_errors(test, layout, result.rest_poses, result.history)
    return {"layout": layout, "values": values, "errors": errs, "delta_T": fit.delta_T, "objective": fit.objective,
            "impact_energy": _first_impact_energy(result),
            "simulations": sum(f.simulations for f in fits), "messages": fit.messages,
            "start_objectives": [f.objective for f in fits], "start_kept": best,
            "at_bound": [p["path"] for p in fit.as_dict()["parameters"] if p["at_bound"]],
            "solution_ranges": fit.solution_ranges}


def fitted_table(tests: list[RicsacTest], settings: Settings, progress: Callable[[str], None] | None = None,
                 *, wheel_locks: bool = False) -> dict[str, Any]:
    """Table 3a with the unknown post-impact conditions fitted (speeds as measured);
    ``wheel_locks``: the brake factors of the wheels the damage can jam are free too."""
    rows, fits = [], {}
    traj = trajectory_tests(tests)

    def fit(t: RicsacTest) -> dict[str, Any]:
        if progress:
            progress(f"3a fitted{' with lock-ups' if wheel_locks else ''}: {t.id}")
        return _reconstruct(t, settings, speeds=False, drag_prior=None, wheel_locks=wheel_locks)

    for t, out in zip(traj, parallel_map(fit, traj, settings)):
        fits[t.number] = {k: out[k] for k in ("values", "delta_T", "simulations", "at_bound")}
        fits[t.number]["valid_rest"] = [t.rest_valid(r)[0] for r in ROLES]
        if wheel_locks:
            fits[t.number]["damage_wheels"] = [damage_wheels(t.vehicle(r)) for r in ROLES]
        rows += _rows(t, out["errors"])
    return {"rows": rows, "summary": _summaries(rows), "fits": fits}


def drag_prior(fitted: dict[str, Any], exclude: int) -> float | None:
    """Leave-one-out prior mean of the post-impact rolling resistance: the median of the
    values fitted in 3a (speeds as measured) for the vehicles of the *other* tests whose
    rest is free."""
    vals = []
    for number, fit in fitted["fits"].items():
        if int(number) == exclude:
            continue
        for i, r in enumerate(ROLES):
            if fit["valid_rest"][i]:
                vals.append(fit["values"][f"vehicles[{i}].rolling_resistance"])
    return float(np.median(vals)) if vals else None


def _speed_rows(test: RicsacTest, out: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per moving vehicle of a blind fit ``out``: estimated against measured impact
    speed, and the rest errors of the fit."""
    rows = []
    for i, r in enumerate(ROLES):
        path = f"vehicles[{i}].initial.speed"
        if path not in out["values"]:
            continue
        v, est, e = test.vehicle(r), out["values"][path], out["errors"][r]
        rows.append({"test": test.number, "vehicle": r, "name": v.name, "in_statistics": test.in_statistics,
                     "measured": v.impact_speed, "estimated": est,
                     "error_pct": 100.0 * (est - v.impact_speed) / v.impact_speed,
                     "range_pct": e.get("range_pct"), "heading_deg": e.get("heading_deg"),
                     "valid_rest": e.get("valid_rest", True), "delta_T": out["delta_T"]})
    return rows


def blind_table(tests: list[RicsacTest], settings: Settings, fitted: dict[str, Any] | None = None,
                only: set[int] | None = None, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Table 3b: impact speeds reconstructed from the rest evidence (module doc).

    ``fitted``: the result of :func:`fitted_table` (computed when not given), which supplies
    the leave-one-out prior of the post-impact rolling resistance."""
    traj = trajectory_tests(tests)
    if fitted is None:
        fitted = fitted_table(tests, settings, progress=progress)
    rows, fits = [], {}
    for t in traj:
        if only is not None and t.number not in only:
            continue
        if progress:
            progress(f"3b blind: {t.id}")
        prior = drag_prior(fitted, t.number)
        out = _reconstruct(t, settings, speeds=True, drag_prior=prior)
        fits[t.number] = {k: out[k] for k in ("values", "delta_T", "simulations", "at_bound", "messages",
                                              "start_objectives", "start_kept")}
        fits[t.number]["drag_prior_mean"] = prior
        for row in _speed_rows(t, out):
            path = f"vehicles[{ROLES.index(row['vehicle'])}].initial.speed"
            row.update(speed_choice=t.vehicle(row["vehicle"]).impact_speed_choice,
                       within_tolerance_range=(out["solution_ranges"] or {}).get("parameters", {}).get(path),
                       study_a=_study_a(t, row["vehicle"]))
            rows.append(row)
    stat = [r for r in rows if r["in_statistics"]]
    # like for like: the tests that Virtual CRASH (study A) reconstructed too
    shared = [r for r in stat if r.get("study_a")]
    return {"rows": rows, "fits": fits,
            "summary": {"error_pct": summary(r["error_pct"] for r in stat),
                        "shared_error_pct": summary(r["error_pct"] for r in shared),
                        "shared_vc_pct": summary(r["study_a"]["vc_speed_pct"] for r in shared),
                        "shared_tests": sorted({r["test"] for r in shared})},
            "study_a": _study_a_summary(tests)}


def crush_energy_evidence(test: RicsacTest, consistency: dict[str, Any]) -> dict[str, Any] | None:
    """Table 3e's energy evidence of ``test``: the CRASH3 crush energy of both vehicles,
    with the tolerance of that estimate measured on the *other* tests: the RMS relative
    error of their crush energies against their measured energy loss (Table 1, tests in
    the statistics, leave one out) times this test's crush energy."""
    crush = [test.vehicle(r).damage.crush_energy() for r in ROLES]
    if any(c is None for c in crush):
        return None
    others = [r["crush_energy_diff_pct"] for r in consistency["rows"]
              if r["in_statistics"] and r["test"] != test.number and r.get("crush_energy_diff_pct") is not None]
    if not others:
        return None
    rel = math.sqrt(sum((x / 100.0) ** 2 for x in others) / len(others))
    energy = float(sum(crush))
    return {"energy": energy, "tolerance": rel * energy, "tolerance_rel": rel, "calibration_tests": len(others)}


def blind_energy_table(tests: list[RicsacTest], settings: Settings, fitted: dict[str, Any],
                       consistency: dict[str, Any], blind: dict[str, Any] | None = None,
                       progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Table 3e: Table 3b with the crush energy of the impact as one more evidence item
    (:func:`crush_energy_evidence`), everything else as in 3b. With ``blind`` (Table 3b),
    the 3b fit is a candidate too: the fit is whichever of the two has the lower objective
    J (3e's), and both J are reported, so that the evidence's effect is told from the
    search's."""
    from ..evidence import evaluate_evidence
    from ..reconstruct import objective_of

    rows, fits = [], {}
    for t in trajectory_tests(tests):
        ev = crush_energy_evidence(t, consistency)
        if ev is None:
            continue
        if progress:
            progress(f"3e blind with crush energy: {t.id}")
        prior = drag_prior(fitted, t.number)
        out = _reconstruct(t, settings, speeds=True, drag_prior=prior, crush_energy=(ev["energy"], ev["tolerance"]))
        fits[t.number] = {k: out[k] for k in ("values", "delta_T", "simulations", "at_bound", "impact_energy", "objective",
                                              "start_objectives", "start_kept")}
        fits[t.number].update(crush_energy=ev, drag_prior_mean=prior)
        fits[t.number].update(chosen="3e search", search_objective=out["objective"])
        b_fit = ((blind or {}).get("fits") or {}).get(t.number)
        if b_fit is not None:
            layout, spec, evidence, free = _problem(t, settings, speeds=True, drag_prior=prior,
                                                    crush_energy=(ev["energy"], ev["tolerance"]))
            obj = objective_of(spec, evidence=evidence, free=free, threads=settings.blind.threads)
            x = np.array([b_fit["values"][p.path] for p in obj.params])
            j_3b = float(obj.evaluate(x[None, :])["J"][0])
            fits[t.number]["objective_at_3b"] = j_3b
            if j_3b < out["objective"]:
                result = obj.simulate(x)
                out = {**out, "values": dict(b_fit["values"]), "objective": j_3b,
                       "errors": rest_errors(t, layout, result.rest_poses, result.history),
                       "delta_T": evaluate_evidence(obj.case, result)["trajectory_error"]["delta_T"],
                       "impact_energy": _first_impact_energy(result)}
                fits[t.number].update({k: out[k] for k in ("values", "delta_T", "impact_energy", "objective")},
                                      chosen="3b fit")
        rows += [{**row, "crush_energy": ev["energy"], "crush_energy_tolerance": ev["tolerance"],
                  "impact_energy": out["impact_energy"]} for row in _speed_rows(t, out)]
    stat = [r for r in rows if r["in_statistics"]]
    return {"rows": rows, "fits": fits, "summary": {"error_pct": summary(r["error_pct"] for r in stat)}}


def _study_a(test: RicsacTest, role: str) -> dict[str, Any] | None:
    a = test.study_a
    if not a:
        return None
    return {"colm_pct": a["colm_speed_pct_diff"][role], "vc_speed_pct": a["table3"][role]["initial_speed_pct_diff"]}


def _study_a_summary(tests: list[RicsacTest]) -> dict[str, Any]:
    """Virtual CRASH (study A) speed errors and COLM windows over the tests that have them."""
    colm, vc = [], []
    for t in tests:
        a = t.study_a
        if not a:
            continue
        for r in ROLES:
            colm.append(a["colm_speed_pct_diff"][r])
            vc.append(a["table3"][r]["initial_speed_pct_diff"])
    return {"colm_pct": summary(colm), "vc_speed_pct": summary(vc),
            "tests": [t.number for t in tests if t.study_a]}
