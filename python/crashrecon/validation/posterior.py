"""Table 7: blind reconstruction as a calibrated posterior (issue 18).

Tables 3b and 4 give one best fit each; from the rest poses alone the speeds are
undetermined by tens of percent (3c, 3f), so a single point says little. Table 7 gives the
posterior instead, by one method at two levels:

* **trajectory level** (RICSAC 2, 3, 6, 10): unknowns the impact speeds of the moving
  vehicles, ε, μ, the impulse point, each vehicle's post-impact rolling resistance and
  steer, and the road friction; evidence the measured rest poses;
* **impulse level** (every test with separation velocities): unknowns the impact speeds,
  ε, μ, the impulse point and the two pre-impact headings; evidence the measured
  separation velocities and yaw rates (the engine's state ``ImpulseRules.separation_delay``
  after the impulse, as Table 4).

**Priors** (:class:`~crashrecon.validation.settings.PosteriorSettings`, each with its source)
are the same for every test.

**Likelihood.** Independent normal misfits. Their scale includes the model's own error,
measured leave one out, so that an interval is not narrower than the model can support:

* trajectory level: the rest-pose misfit that Table 3a (speeds as measured, post-impact
  conditions fitted) leaves on the *other* trajectory tests: per axis
  σ_xy = RMS(range) / √2 and σ_ψ = RMS(heading error) over their free rests (floors in the
  settings). The misfit at a fitted optimum is a lower bound of the misfit at the true
  conditions, so these σ err on the narrow side;
* impulse level: the data σ of Table 4 (``SpeedFitSettings``: 0.3 m/s, 0.3 rad/s) scaled by
  the Birge ratio √(χ²/dof) of the least-squares fits of ε, μ and the impulse point at the
  *measured* speeds on the other tests in the statistics (pooled χ² over pooled degrees of
  freedom, at least 1).

**Sampler**: sequential Monte Carlo with likelihood tempering
(:func:`crashrecon.sensitivity.smc.smc`); every likelihood evaluation is one engine batch,
so the result does not depend on the thread count. A sample whose run fails or whose
vehicles are still moving at ``t_max`` (trajectory level) has likelihood 0.

**Coverage on synthetic twins** (Davis, SAE 2014-01-0467, checked that 90 % intervals catch
about 90 % of measured speeds): the same settings on twins whose evidence is the model's own
at the measured speeds plus noise drawn from the likelihood, so that the sampler and the
priors are checked apart from the model's error.

Reported per vehicle: the measured (true) speed, the posterior median, the 50 % and 90 %
central credible intervals and whether they contain the truth; per level the coverage, the
mean 90 % half-width as a percentage of the true speed, and the posterior-median |error|
beside the point estimates of Tables 3b and 4 and Virtual CRASH's published errors.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from .. import engine
from ..sensitivity.distributions import Distribution, uniform
from ..sensitivity.smc import smc
from .data import ROLES, RicsacTest
from .impulse_tables import separation_state
from .scenario import Layout, impulse_layout, scenario
from .settings import Settings
from .stats import summary
from .trajectory import _measured_rest_iso, _problem, crush_energy_evidence, drag_prior, parallel_map, trajectory_tests

__all__ = ["fit_at_measured", "impulse_discrepancy", "impulse_posterior", "impulse_twins", "posterior_table",
           "rest_discrepancy", "trajectory_posterior", "trajectory_twins"]

#: Central credible intervals reported (probability mass).
LEVELS = (0.5, 0.9)
#: The posteriors of Table 7: rest poses; rest poses and the crush energy; separation state.
LEVEL_NAMES = ("trajectory", "trajectory+energy", "impulse")


def _truncated_normal(mean: float, sd: float, low: float, high: float) -> Distribution:
    return Distribution("truncated_normal", (("mean", mean), ("sd", sd), ("low", low), ("high", high)))


def _normal(mean: float, sd: float) -> Distribution:
    return Distribution("normal", (("mean", mean), ("sd", sd)))


def _interval(x: np.ndarray, mass: float) -> list[float]:
    q = (1.0 - mass) / 2.0
    return [float(np.quantile(x, q)), float(np.quantile(x, 1.0 - q))]


def _speed_row(test: RicsacTest, role: str, level: str, samples: np.ndarray, **extra: Any) -> dict[str, Any]:
    truth = float(test.vehicle(role).impact_speed)
    med = float(np.median(samples))
    out = {"test": test.number, "vehicle": role, "name": test.vehicle(role).name, "level": level,
           "in_statistics": test.in_statistics, "measured": truth, "median": med,
           "median_error_pct": 100.0 * (med - truth) / truth,
           # the posterior sample, for the report's figure; not written to the JSON (``report.py``)
           "_samples": np.asarray(samples, dtype=float)}
    for mass in LEVELS:
        lo, hi = _interval(samples, mass)
        key = f"{round(100 * mass)}"
        out[f"interval_{key}"] = [lo, hi]
        out[f"inside_{key}"] = bool(lo <= truth <= hi)
        out[f"half_width_{key}_pct"] = 100.0 * (hi - lo) / 2.0 / truth
    out.update(extra)
    return out


# --------------------------------------------------------------------------------------------
# model discrepancy, leave one out
# --------------------------------------------------------------------------------------------


def rest_discrepancy(fitted: dict[str, Any], exclude: int, settings: Settings) -> dict[str, Any]:
    """σ of the rest-pose misfit for test ``exclude``: Table 3a (fitted) on the other tests
    (module doc)."""
    p = settings.posterior
    ranges, headings = [], []
    for row in fitted["rows"]:
        if row["test"] == exclude or not row["in_statistics"] or not row.get("valid_rest", True):
            continue
        ranges.append(float(row["range_m"]))
        headings.append(float(row["heading_deg"]))
    rms_r = math.sqrt(sum(r * r for r in ranges) / len(ranges))
    rms_h = math.sqrt(sum(h * h for h in headings) / len(headings))
    return {"sigma_xy_m": max(rms_r / math.sqrt(2.0), p.rest_floor_m), "sigma_heading_deg": max(rms_h, p.rest_floor_deg),
            "rms_range_m": rms_r, "rms_heading_deg": rms_h, "rests": len(ranges)}


def fit_at_measured(test: RicsacTest, settings: Settings) -> dict[str, Any]:
    """Least-squares ε, μ and impulse-point offset at the measured speeds (Table 4's residual,
    speeds fixed): the normalised residual χ² and its degrees of freedom."""
    sf = settings.speed_fit
    layout = impulse_layout(test)
    vf = [test.velocities(r, "separation") for r in ROLES]
    b = sf.point_offset_bound

    def residual(x: np.ndarray) -> np.ndarray:
        point = (layout.point[0] + float(x[0]), layout.point[1] + float(x[1]))
        lay = Layout(layout.frame, layout.poses, layout.courses, layout.speeds, point, layout.tangent_deg,
                     layout.centroid_gap, layout.placed)
        sim = separation_state(test, lay, float(x[2]), float(x[3]), settings)["separation"]
        res = []
        for k in range(2):
            d = sim[k] - vf[k]
            res += [d[0] / sf.sigma_velocity, d[1] / sf.sigma_velocity, d[2] / sf.sigma_yaw_rate]
        return np.array(res)

    lo = [-b, -b, sf.restitution_bounds[0], sf.friction_bounds[0]]
    hi = [b + 1e-9, b + 1e-9, sf.restitution_bounds[1], sf.friction_bounds[1]]
    best = None
    # several starts of the friction: where the impulse is full the objective has no
    # gradient in μ, and a single start stays where it began
    for mu0 in (0.3, 0.7, 1.1):
        fit = least_squares(residual, np.array([0.0, 0.0, sf.start_restitution, mu0]), bounds=(lo, hi),
                            diff_step=1e-3, x_scale="jac", max_nfev=400)
        if best is None or fit.cost < best.cost - 1e-12:
            best = fit
    return {"chi2": float(2.0 * best.cost), "dof": len(best.fun) - len(best.x), "x": best.x.tolist()}


def impulse_discrepancy(fits: dict[int, dict[str, Any]], exclude: int, in_statistics: dict[int, bool]) -> dict[str, Any]:
    """Birge ratio for test ``exclude``: pooled χ²/dof of the fits at the measured speeds on
    the other tests in the statistics (at least 1)."""
    chi2 = sum(f["chi2"] for n, f in fits.items() if n != exclude and in_statistics[n])
    dof = sum(f["dof"] for n, f in fits.items() if n != exclude and in_statistics[n])
    ratio = math.sqrt(chi2 / dof) if dof > 0 else 1.0
    return {"birge_ratio": max(1.0, ratio), "chi2": chi2, "dof": dof}


# --------------------------------------------------------------------------------------------
# trajectory level
# --------------------------------------------------------------------------------------------


def trajectory_posterior(test: RicsacTest, settings: Settings, fitted: dict[str, Any],
                         rests: list[tuple[int, tuple[float, float, float]]] | None = None,
                         seed_offset: int = 0, crush_energy: dict[str, Any] | None = None,
                         level: str = "trajectory") -> dict[str, Any]:
    """The trajectory-level posterior of one test. ``rests``: (vehicle, (x, y, heading°)) in
    ISO to use as the evidence instead of the measured free rests (a synthetic twin).
    ``crush_energy``: :func:`~crashrecon.validation.trajectory.crush_energy_evidence`, the
    energy the first impulse dissipates compared with it (a normal term, its tolerance as σ)."""
    p, b = settings.posterior, settings.blind
    prior_mean = drag_prior(fitted, test.number)
    layout, spec, _evidence, free = _problem(test, settings, speeds=True, drag_prior=prior_mean)
    paths, priors, labels = [], [], []
    for item in free:
        path = item["path"]
        if path.endswith(".initial.speed"):
            dist = uniform(*p.trajectory_speed)
        elif path == "impacts[0].restitution":
            dist = uniform(*p.restitution)
        elif path == "impacts[0].friction":
            dist = uniform(*p.friction)
        elif path.startswith("impacts[0].point["):
            c = layout.point[int(path[-2])]
            dist = uniform(c - p.point_offset, c + p.point_offset)
        elif path.endswith(".rolling_resistance"):
            lo, hi = b.rolling_resistance_bounds
            dist = _truncated_normal(prior_mean, b.drag_prior_sd, lo, hi) if prior_mean is not None else uniform(lo, hi)
        elif path.endswith(".inputs.steer.value[0]"):
            dist = uniform(-b.steer_bound, b.steer_bound)
        else:  # pragma: no cover - _free lists only the paths above
            raise AssertionError(path)
        paths.append(path)
        priors.append(dist)
        labels.append(item["label"])
    paths.append("road.mu")
    priors.append(_truncated_normal(settings.forward.road_mu, p.road_mu_sd, *p.road_mu_bounds))
    labels.append("road friction")

    sigma = rest_discrepancy(fitted, test.number, settings)
    s_xy, s_h = sigma["sigma_xy_m"], math.radians(sigma["sigma_heading_deg"])
    if rests is None:
        rests = [(i, _measured_rest_iso(test, r)) for i, r in enumerate(ROLES) if test.rest_valid(r)[0]]
    used = {i for i, _ in rests}
    unused = [f"{r}: {test.rest_valid(r)[1]}" for i, r in enumerate(ROLES) if i not in used]

    def loglike(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = engine.batch(spec, paths, theta, threads=b.threads)
        pose = np.asarray(out["rest_pose"])
        ok = np.asarray(out["status"]) == 0  # at rest; a car still moving at t_max is no rest
        ll = np.zeros(len(theta))
        for i, (mx, my, mh) in rests:
            dx, dy = pose[:, i, 0] - mx, pose[:, i, 1] - my
            dh = np.remainder(pose[:, i, 2] - math.radians(mh) + math.pi, 2.0 * math.pi) - math.pi
            ll += -0.5 * ((dx * dx + dy * dy) / s_xy**2 + (dh / s_h) ** 2)
        if crush_energy is not None:
            energy = np.asarray(out["energy"])
            first = energy[:, 0] if energy.shape[1] else np.full(len(theta), np.nan)
            ll += -0.5 * ((first - crush_energy["energy"]) / crush_energy["tolerance"]) ** 2
        ll = np.where(ok & np.isfinite(ll), ll, -np.inf)
        return ll, np.asarray(out["impact_count"], dtype=float)[:, None]

    t0 = time.perf_counter()
    res = smc(loglike, priors, p.particles_trajectory, seed=p.seed + seed_offset + test.number)
    seconds = time.perf_counter() - t0
    rows = []
    for j, path in enumerate(paths):
        if path.endswith(".initial.speed"):
            k = int(path[len("vehicles[")])
            rows.append(_speed_row(test, ROLES[k], level, res.theta[:, j]))
    return {"test": test.number, "rows": rows, "discrepancy": sigma, "drag_prior_mean": prior_mean,
            "unused_evidence": unused, "crush_energy": crush_energy,
            "priors": [{"path": pa, "label": la, "prior": d.describe()} for pa, la, d in zip(paths, labels, priors)],
            "parameters": {pa: {"median": float(np.median(res.theta[:, j])), "interval_90": _interval(res.theta[:, j], 0.9)}
                           for j, pa in enumerate(paths)},
            "sampler": _sampler(res, seconds)}


def _sampler(res: Any, seconds: float) -> dict[str, Any]:
    return {"particles": len(res.theta), "stages": res.stages, "simulations": res.evaluations,
            "unique_particles": res.unique(), "impossible": res.impossible, "seconds": seconds,
            "log_evidence": res.log_evidence}


# --------------------------------------------------------------------------------------------
# impulse level
# --------------------------------------------------------------------------------------------


def impulse_posterior(test: RicsacTest, settings: Settings, birge: dict[str, Any], seed_offset: int = 0) -> dict[str, Any]:
    """The impulse-level posterior of one test, its likelihood σ scaled by ``birge``
    (:func:`impulse_discrepancy`)."""

    p, sf = settings.posterior, settings.speed_fit
    layout = impulse_layout(test)
    spec = scenario(test, layout, restitution=sf.start_restitution, friction=sf.start_friction,
                    road_mu=settings.forward.road_mu, t_max=settings.impulse.separation_delay, contact=False)
    vf = np.array([test.velocities(r, "separation") for r in ROLES])
    moving = [k for k in range(2) if test.vehicle(ROLES[k]).impact_speed > 0.0]
    names = [f"vehicles[{k}].initial.speed" for k in moving]
    priors: list[Distribution] = [uniform(*p.impulse_speed) for _ in moving]
    names += ["impacts[0].point[0]", "impacts[0].point[1]", "impacts[0].restitution", "impacts[0].friction"]
    priors += [uniform(layout.point[0] - p.point_offset, layout.point[0] + p.point_offset),
               uniform(layout.point[1] - p.point_offset, layout.point[1] + p.point_offset),
               uniform(*p.restitution), uniform(*p.friction)]
    names += ["heading offset v1", "heading offset v2"]
    priors += [_normal(0.0, math.radians(p.heading_sd_deg)), _normal(0.0, math.radians(p.heading_sd_deg))]
    n_direct = len(names) - 2
    paths = names[:n_direct] + [f"vehicles[{k}].initial.{w}" for k in range(2) for w in ("heading", "course")]
    base = [(math.radians(layout.poses[k][2]), math.radians(layout.courses[k])) for k in range(2)]
    scale = birge["birge_ratio"]
    sig = np.array([sf.sigma_velocity, sf.sigma_velocity, sf.sigma_yaw_rate]) * scale

    def loglike(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        cols = [theta[:, j] for j in range(n_direct)]
        for k in range(2):
            cols += [base[k][0] + theta[:, n_direct + k], base[k][1] + theta[:, n_direct + k]]
        out = engine.batch(spec, paths, np.column_stack(cols), threads=settings.blind.threads)
        vel = np.asarray(out["final_velocity"])
        ok = np.asarray(out["status"]) <= 1
        r = (vel - vf[None, :, :]) / sig[None, None, :]
        ll = -0.5 * np.sum(r * r, axis=(1, 2))
        ll = np.where(ok & np.isfinite(ll), ll, -np.inf)
        return ll, np.asarray(out["impact_count"], dtype=float)[:, None]

    t0 = time.perf_counter()
    res = smc(loglike, priors, p.particles_impulse, seed=p.seed + seed_offset + 100 + test.number)
    seconds = time.perf_counter() - t0
    rows = [_speed_row(test, ROLES[k], "impulse", res.theta[:, j]) for j, k in enumerate(moving)]
    return {"test": test.number, "rows": rows, "discrepancy": birge,
            "priors": [{"path": n, "prior": d.describe()} for n, d in zip(names, priors)],
            "sampler": _sampler(res, seconds)}


# --------------------------------------------------------------------------------------------
# coverage on synthetic twins
# --------------------------------------------------------------------------------------------


def _twin_rows(test: RicsacTest, out: dict[str, Any], replicate: int) -> list[dict[str, Any]]:
    return [{"test": r["test"], "vehicle": r["vehicle"], "level": r["level"], "replicate": replicate,
             "measured": r["measured"], "median": r["median"], "interval_90": r["interval_90"], "inside_90": r["inside_90"],
             "inside_50": r["inside_50"], "half_width_90_pct": r["half_width_90_pct"],
             "median_error_pct": r["median_error_pct"]} for r in out["rows"]]


def impulse_twins(test: RicsacTest, settings: Settings, fit: dict[str, Any], birge: dict[str, Any]) -> list[dict[str, Any]]:
    """Impulse-level posteriors of ``twins_impulse`` synthetic twins of ``test``: separation
    velocities from the engine at the measured speeds with ε, μ and the point of ``fit``
    (:func:`fit_at_measured`), plus normal noise of the likelihood's σ."""
    import copy
    import dataclasses

    p, sf = settings.posterior, settings.speed_fit
    layout = impulse_layout(test)
    dx, dy, e, mu = fit["x"]
    lay = Layout(layout.frame, layout.poses, layout.courses, layout.speeds, (layout.point[0] + dx, layout.point[1] + dy),
                 layout.tangent_deg, layout.centroid_gap, layout.placed)
    clean = separation_state(test, lay, e, mu, settings)["separation"]
    sig = np.array([sf.sigma_velocity, sf.sigma_velocity, sf.sigma_yaw_rate]) * birge["birge_ratio"]
    rng = np.random.default_rng(p.seed + 200 + test.number)
    rows = []
    for j in range(p.twins_impulse):
        raw = copy.deepcopy(test.raw)
        for k, r in enumerate(ROLES):
            raw["measured_velocities"][r]["separation"]["value"] = (clean[k] + sig * rng.standard_normal(3)).tolist()
        twin = dataclasses.replace(test, raw=raw)
        rows += _twin_rows(test, impulse_posterior(twin, settings, birge, seed_offset=1000 * (j + 1)), j)
    return rows


def trajectory_twins(test: RicsacTest, settings: Settings, fitted: dict[str, Any]) -> list[dict[str, Any]]:
    """Trajectory-level posteriors of ``twins_trajectory`` synthetic twins of ``test``: the
    rest poses of the simulation at the measured speeds with Table 3a's fitted values, plus
    normal noise of the likelihood's σ."""
    from .limits import twin_evidence

    p = settings.posterior
    sigma = rest_discrepancy(fitted, test.number, settings)
    fits = fitted["fits"]
    fit = fits.get(test.number) or fits.get(str(test.number))  # int keys in a run, str keys once read from JSON
    clean = twin_evidence(test, settings, fit["values"])["rest"]
    rng = np.random.default_rng(p.seed + 300 + test.number)
    rows = []
    for j in range(p.twins_trajectory):
        rests = []
        for item in clean:
            x, y = (q + sigma["sigma_xy_m"] * rng.standard_normal() for q in item["position"])
            h = math.degrees(item["heading"]) + sigma["sigma_heading_deg"] * rng.standard_normal()
            rests.append((item["vehicle"], (x, y, h)))
        rows += _twin_rows(test, trajectory_posterior(test, settings, fitted, rests=rests, seed_offset=1000 * (j + 1)), j)
    return rows


def _twin_summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(rows)
    return {"vehicles": n, "covered_90": sum(r["inside_90"] for r in rows), "covered_50": sum(r["inside_50"] for r in rows),
            "coverage_90_pct": 100.0 * sum(r["inside_90"] for r in rows) / n if n else None,
            "coverage_50_pct": 100.0 * sum(r["inside_50"] for r in rows) / n if n else None,
            "half_width_90_pct": summary(r["half_width_90_pct"] for r in rows),
            "median_error_pct": summary(r["median_error_pct"] for r in rows)}


# --------------------------------------------------------------------------------------------
# the table
# --------------------------------------------------------------------------------------------


def _level_summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    stat = [r for r in rows if r["in_statistics"]]
    n = len(stat)
    return {
        "vehicles": n,
        "covered_90": sum(r["inside_90"] for r in stat), "covered_50": sum(r["inside_50"] for r in stat),
        "coverage_90_pct": 100.0 * sum(r["inside_90"] for r in stat) / n if n else None,
        "coverage_50_pct": 100.0 * sum(r["inside_50"] for r in stat) / n if n else None,
        "half_width_90_pct": summary(r["half_width_90_pct"] for r in stat),
        "median_error_pct": summary(r["median_error_pct"] for r in stat),
    }


def posterior_table(tests: list[RicsacTest], settings: Settings, fitted: dict[str, Any] | None, *,
                    blind: dict[str, Any] | None = None, speeds: dict[str, Any] | None = None,
                    blind_energy: dict[str, Any] | None = None, consistency: dict[str, Any] | None = None,
                    progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Table 7 (module doc). ``fitted`` is Table 3a (fitted), which calibrates the trajectory
    level's misfit and drag prior; ``consistency`` (Table 1) the crush-energy evidence of the
    second trajectory variant; ``blind``, ``blind_energy`` and ``speeds`` (Tables 3b, 3e and
    4) add their point estimates beside the posterior medians. Without ``fitted`` (a quick run) the trajectory
    level is left out and says so."""
    say = progress or (lambda _msg: None)
    t0 = time.perf_counter()
    traj_tests = trajectory_tests(tests) if fitted is not None else []
    say("7 posterior, trajectory level: " + ", ".join(t.id for t in traj_tests))
    # the tests two at a time (each posterior is seeded on its own: the result does not depend
    # on the count); the second variant adds the crush energy as evidence, as 3e does for 3b
    traj = parallel_map(lambda t: trajectory_posterior(t, settings, fitted), traj_tests, settings)
    with_energy = [t for t in traj_tests if consistency is not None and crush_energy_evidence(t, consistency) is not None]
    traj_energy = parallel_map(lambda t: trajectory_posterior(t, settings, fitted, level="trajectory+energy",
                                                              crush_energy=crush_energy_evidence(t, consistency)),
                               with_energy, settings)
    with_velocities = [t for t in tests if t.has_velocities]
    say("7 posterior, impulse level: fits at the measured speeds (model discrepancy)")
    at_measured = {t.number: fit_at_measured(t, settings) for t in with_velocities}
    in_stat = {t.number: t.in_statistics for t in with_velocities}
    imp = []
    for t in with_velocities:
        say(f"7 posterior, impulse level: {t.id}")
        imp.append(impulse_posterior(t, settings, impulse_discrepancy(at_measured, t.number, in_stat)))
    twins = []
    if fitted is not None:  # the full run only: the twins double the table's cost
        say("7 posterior: synthetic twins (coverage)")
        for rows in parallel_map(lambda t: trajectory_twins(t, settings, fitted), traj_tests, settings):
            twins += rows
    for t in with_velocities if fitted is not None else []:
        if t.in_statistics:
            twins += impulse_twins(t, settings, at_measured[t.number], impulse_discrepancy(at_measured, t.number, in_stat))
    point_3b = {(r["test"], r["vehicle"]): r["error_pct"] for r in (blind or {}).get("rows", [])}
    point_4 = {(r["test"], r["vehicle"]): r["engine_error_pct"] for r in (speeds or {}).get("rows", [])}
    rows = []
    point_3e = {(r["test"], r["vehicle"]): r["error_pct"] for r in (blind_energy or {}).get("rows", [])}
    for level, items, points in (("trajectory", traj, point_3b), ("trajectory+energy", traj_energy, point_3e),
                                 ("impulse", imp, point_4)):
        for item in items:
            for row in item["rows"]:
                row["point_error_pct"] = points.get((row["test"], row["vehicle"]))
                rows.append(row)
    summ = {}
    for level in LEVEL_NAMES:
        sel = [r for r in rows if r["level"] == level]
        summ[level] = _level_summary(sel)
        summ[level]["point_error_pct"] = summary(r["point_error_pct"] for r in sel if r["in_statistics"])
    shared = [r for r in rows if r["level"] == "trajectory" and r["in_statistics"] and r["test"] in (2, 6)]
    summ["trajectory_shared"] = {"tests": [2, 6], "median_error_pct": summary(r["median_error_pct"] for r in shared)}
    pending = None if fitted is not None else (
        "trajectory level not run: it needs Table 3a (fitted), which runs with `crashrecon validate ricsac` "
        "(or CRASHRECON_VALIDATION_FULL=1)")
    twin_summary = {level: _twin_summary([r for r in twins if r["level"] == level]) for level in ("trajectory", "impulse")}
    twin_summary["all"] = _twin_summary(twins)
    return {"rows": rows, "trajectory": traj, "trajectory_energy": traj_energy, "impulse": imp, "summary": summ,
            "trajectory_pending": pending,
            "twins": {"rows": twins, "summary": twin_summary},
            "fits_at_measured": {str(k): v for k, v in at_measured.items()},
            "seconds": time.perf_counter() - t0}
