"""Tables 1, 2, 4 and 5: the impulse level (measured velocities, frame ``vossou2018``).

1. **Data consistency** — linear momentum and kinetic energy of the measured pre-impact and
   separation velocities. The momentum residual is what no impulse model can remove (tire
   forces act during the ~0.1 s of contact; the measurements carry errors): the floor of
   Tables 2 and 4.
2. **Impulse step, forward** — measured pre-impact velocities, test masses and inertias,
   the crush-centroid impulse point and Brach's fitted e and μ → the engine's separation
   velocities and yaw rates (impulse, then the tire forces for
   ``ImpulseRules.separation_delay``), against the measured ones; Brach's PIM with the same
   inputs, and Vossou & Koulocheris' published PIM errors, beside.
4. **Speeds from the separation velocities, blind** — the impact speeds that make the
   engine's impulse step reproduce the measured separation velocities and yaw rates (least
   squares; ε, μ and the impulse-point offset from Table 2's rule point fitted with them,
   same bounds for every test; the search starts from fixed points and from the best of a
   seeded sample of the whole box), against the measured speeds; plain COLM on the same
   separation velocities and headings beside, with a 95 % interval by first-order
   propagation of the input uncertainties in
   :class:`~crashrecon.validation.settings.SpeedFitSettings`. The engine's interval is the
   posterior's (Table 7, ``posterior.py``).
5. **Study B, Table 1** — Bogdanović et al.'s collision velocities, restitution and
   friction → the engine's post-collision speeds and Δv, beside the test values and Virtual
   CRASH's.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from .. import engine
from . import brach
from .data import ROLES, RicsacTest
from .scenario import Layout, impulse_layout, scenario
from .settings import Settings
from .stats import summary

__all__ = ["consistency_table", "impulse_table", "separation_state", "speed_table", "study_b_table"]


# --------------------------------------------------------------------------------------------
# the engine's impulse step
# --------------------------------------------------------------------------------------------


def separation_state(test: RicsacTest, layout: Layout, restitution: float, friction: float,
                     settings: Settings) -> dict[str, Any]:
    """The engine's state ``separation_delay`` after the impulse: per vehicle [V_x, V_y, Ω]
    (frame of ``layout``), the state just after the impulse, and the impulse record."""
    spec = scenario(test, layout, restitution=restitution, friction=friction,
                    road_mu=settings.forward.road_mu, t_max=settings.impulse.separation_delay, contact=False)
    result = engine.simulate(spec)
    imp = result.impacts[0] if result.impacts else None
    return {
        "separation": [np.array(v["final_velocity"], dtype=float) for v in result.vehicles],
        "after_impulse": [np.array(b["velocity_after"], dtype=float) for b in imp["bodies"]] if imp else None,
        "impact": imp,
    }


def _normal(layout: Layout) -> np.ndarray:
    """Contact normal from body 2 towards body 1 (as the engine orients it)."""
    a = math.radians(layout.tangent_deg)
    n = np.array([-math.sin(a), math.cos(a)])
    towards = np.array(layout.poses[0][:2]) - np.array(layout.poses[1][:2])
    return n if n @ towards >= 0 else -n


def _bodies(test: RicsacTest, layout: Layout, speeds: tuple[float, float] | None = None) -> list[brach.Body]:
    out = []
    for i, r in enumerate(ROLES):
        v = test.vehicle(r)
        s = layout.speeds[i] if speeds is None else speeds[i]
        c = math.radians(layout.courses[i])
        out.append(brach.Body(v.mass, v.yaw_inertia, layout.poses[i][:2], (s * math.cos(c), s * math.sin(c)), 0.0))
    return out


# --------------------------------------------------------------------------------------------
# Table 1
# --------------------------------------------------------------------------------------------


def _kinetic(masses, inertias, states) -> float:
    """T = Σ ½ m v² + ½ I Ω² of states [V_x, V_y, Ω]."""
    return sum(0.5 * mk * float(v[0] ** 2 + v[1] ** 2) + 0.5 * ik * float(v[2] ** 2)
               for mk, ik, v in zip(masses, inertias, states))


def consistency_table(tests: list[RicsacTest]) -> dict[str, Any]:
    """Momentum and energy balance of the measured velocities, per test; and per vehicle the
    Δv of the measured vectors against the published Δv sets."""
    rows, vrows = [], []
    for t in tests:
        if not t.has_velocities:
            continue
        m = [t.vehicle(r).mass for r in ROLES]
        inertia = [t.vehicle(r).yaw_inertia for r in ROLES]
        vi = [t.velocities(r, "initial") for r in ROLES]
        vf = [t.velocities(r, "separation") for r in ROLES]
        # P = Σ m v (linear momentum), before and at separation
        p_i = sum(mk * v[:2] for mk, v in zip(m, vi))
        p_f = sum(mk * v[:2] for mk, v in zip(m, vf))
        dp = p_f - p_i
        scale = sum(mk * float(np.hypot(*v[:2])) for mk, v in zip(m, vi))
        t_i, t_f = _kinetic(m, inertia, vi), _kinetic(m, inertia, vf)
        row = {
            "test": t.number, "in_statistics": t.in_statistics,
            "momentum_residual_x": float(dp[0]), "momentum_residual_y": float(dp[1]),
            "momentum_residual_pct_of_sum": 100.0 * float(np.linalg.norm(dp)) / scale,
            "momentum_residual_pct_of_total": 100.0 * float(np.linalg.norm(dp)) / max(float(np.linalg.norm(p_i)), 1e-9),
            "energy_initial": t_i, "energy_separation": t_f, "energy_loss": t_i - t_f,
            "energy_gain": t_f > t_i,
        }
        crush = [t.vehicle(r).damage.crush_energy() for r in ROLES]
        if all(c is not None for c in crush):
            # CRASH3 energy of the two crush profiles against the measured loss
            row["crush_energy"] = float(sum(crush))
            row["crush_energy_diff_pct"] = 100.0 * (row["crush_energy"] - row["energy_loss"]) / row["energy_loss"]
        if t.has_brach:
            row["brach_initial_energy"] = t.brach("initial_system_energy")
            row["brach_energy_loss"] = t.brach("experimental_energy_loss")
            row["energy_loss_diff_pct"] = 100.0 * (row["energy_loss"] - row["brach_energy_loss"]) / row["brach_energy_loss"]
            row["initial_energy_diff_pct"] = 100.0 * (t_i - row["brach_initial_energy"]) / row["brach_initial_energy"]
        rows.append(row)
        for k, r in enumerate(ROLES):
            v = t.vehicle(r)
            dv = float(np.hypot(*(vf[k][:2] - vi[k][:2])))
            sets = (v.raw.get("delta_v") or {})
            entry = {"test": t.number, "vehicle": r, "name": v.name, "in_statistics": t.in_statistics,
                     "delta_v_measured_vectors": dv}
            for key in ("brach_smith_2002", "mchenry_1997", "vossou_2018"):
                if key in sets:
                    ref = float(sets[key]["value"])
                    entry[key] = ref
                    entry[f"{key}_diff_pct"] = 100.0 * (dv - ref) / ref
            vrows.append(entry)
    stat = [r for r in rows if r["in_statistics"]]
    return {
        "rows": rows,
        "delta_v_rows": vrows,
        "summary": {
            "momentum_residual_pct_of_sum": summary(r["momentum_residual_pct_of_sum"] for r in stat),
            "momentum_residual_pct_of_total": summary(r["momentum_residual_pct_of_total"] for r in stat),
            "energy_loss_diff_pct": summary(r.get("energy_loss_diff_pct") for r in stat),
            "crush_energy_diff_pct": summary(r.get("crush_energy_diff_pct") for r in stat),
            "delta_v_vs_brach_smith_pct": summary(r.get("brach_smith_2002_diff_pct") for r in vrows if r["in_statistics"]),
            "delta_v_vs_mchenry_pct": summary(r.get("mchenry_1997_diff_pct") for r in vrows if r["in_statistics"]),
        },
    }


# --------------------------------------------------------------------------------------------
# Table 2
# --------------------------------------------------------------------------------------------


def impulse_table(tests: list[RicsacTest], settings: Settings) -> dict[str, Any]:
    """Forward impulse step against the measured separation velocities (module doc)."""
    rows = []
    for t in tests:
        if not (t.has_velocities and t.has_brach):
            continue
        layout = impulse_layout(t)
        e, mu_b = t.brach("restitution_e"), t.brach("impulse_ratio_mu")
        eng = separation_state(t, layout, e, abs(mu_b), settings)
        rule = separation_state(t, layout, settings.forward.restitution, settings.forward.friction, settings)
        b1, b2 = _bodies(t, layout)
        n = _normal(layout)
        mu0 = brach.critical_impulse_ratio(b1, b2, layout.point, n, e)
        pim = brach.pim(b1, b2, layout.point, n, e, brach.signed_impulse_ratio(mu_b, mu0))
        published = t.raw.get("vossou2018_pim_errors")
        for k, r in enumerate(ROLES):
            meas = t.velocities(r, "separation")

            def err(sim, meas=meas):
                d = np.asarray(sim) - meas
                return {"vx": float(d[0]), "vy": float(d[1]), "yaw_rate": float(d[2]),
                        "velocity_vector": float(np.hypot(d[0], d[1]))}
            rows.append({
                "test": t.number, "vehicle": r, "name": t.vehicle(r).name, "in_statistics": t.in_statistics,
                "measured": meas.tolist(),
                "engine": eng["separation"][k].tolist(),
                "engine_error": err(eng["separation"][k]),
                "engine_impulse_only_error": err(eng["after_impulse"][k]),
                "engine_kind": eng["impact"]["kind"],
                "rule_error": err(rule["separation"][k]),
                "brach_pim": (pim.v1 if k == 0 else pim.v2).tolist(),
                "brach_error": err(pim.v1 if k == 0 else pim.v2),
                "vossou_pim_error": ({"vx": published[r]["value"][0], "vy": published[r]["value"][1],
                                      "yaw_rate": published[r]["value"][2],
                                      "velocity_vector": float(math.hypot(*published[r]["value"][:2]))}
                                     if published else None),
                "restitution": e, "impulse_ratio": mu_b, "mu0": mu0,
                "centroid_gap": layout.centroid_gap, "placed": layout.placed,
            })
    stat = [r for r in rows if r["in_statistics"]]
    out: dict[str, Any] = {}
    for model in ("engine_error", "engine_impulse_only_error", "rule_error", "brach_error", "vossou_pim_error"):
        out[model] = {c: summary((r[model] or {}).get(c) for r in stat)
                      for c in ("vx", "vy", "yaw_rate", "velocity_vector")}
    return {"rows": rows, "summary": out}


# --------------------------------------------------------------------------------------------
# Table 4
# --------------------------------------------------------------------------------------------


def _colm(test: RicsacTest, headings: tuple[float, float], vf: list[np.ndarray], free: tuple[bool, bool]) -> np.ndarray:
    """Plain COLM: speeds along the pre-impact headings from Σ m v' (least squares when a
    vehicle is known to stand still)."""
    m = [test.vehicle(r).mass for r in ROLES]
    p = sum(mk * v[:2] for mk, v in zip(m, vf))
    cols = [m[k] * np.array([math.cos(math.radians(h)), math.sin(math.radians(h))]) for k, h in enumerate(headings)]
    idx = [k for k in range(2) if free[k]]
    a = np.column_stack([cols[k] for k in idx])
    sol, *_ = np.linalg.lstsq(a, p, rcond=None)
    out = np.zeros(2)
    out[idx] = sol
    return out


def _sampled_starts(test: RicsacTest, layout: Layout, vf: list[np.ndarray], idx: list[int], lo: list[float],
                    hi: list[float], settings: Settings) -> list[np.ndarray]:
    """The best ``sample_starts`` of ``sample_size`` seeded uniform samples of the box
    ``lo``–``hi`` by the same normalised residual as the fit (one engine batch)."""
    sf = settings.speed_fit
    if sf.sample_size <= 0 or sf.sample_starts <= 0:
        return []
    n = len(idx)
    rng = np.random.default_rng(sf.sample_seed + test.number)
    lo_a, hi_a = np.array(lo), np.array(hi)
    x = lo_a + rng.random((sf.sample_size, len(lo))) * (hi_a - lo_a)
    spec = scenario(test, layout, restitution=sf.start_restitution, friction=sf.start_friction,
                    road_mu=settings.forward.road_mu, t_max=settings.impulse.separation_delay, contact=False)
    paths = [f"vehicles[{k}].initial.speed" for k in idx]
    paths += ["impacts[0].point[0]", "impacts[0].point[1]", "impacts[0].restitution", "impacts[0].friction"]
    values = x.copy()
    values[:, n] += layout.point[0]
    values[:, n + 1] += layout.point[1]
    out = engine.batch(spec, paths, values)
    sig = np.array([sf.sigma_velocity, sf.sigma_velocity, sf.sigma_yaw_rate])
    r = (np.asarray(out["final_velocity"]) - np.array(vf)[None, :, :]) / sig[None, None, :]
    cost = np.where(np.asarray(out["status"]) <= 1, np.sum(r * r, axis=(1, 2)), np.inf)
    cost = np.where(np.isfinite(cost), cost, np.inf)
    order = np.argsort(cost, kind="stable")[: sf.sample_starts]
    return [x[j] for j in order if np.isfinite(cost[j])]


def _fit_speeds(test: RicsacTest, layout: Layout, vf: list[np.ndarray], free: tuple[bool, bool],
                settings: Settings) -> tuple[np.ndarray, np.ndarray, Any]:
    """Least-squares impact speeds, impulse-point offset, ε and μ from the separation state
    (module doc). ``x`` = [free speeds…, point offset x, y, ε, μ]; the speeds come first."""
    sf = settings.speed_fit
    idx = [k for k in range(2) if free[k]]
    n = len(idx)
    b = sf.point_offset_bound

    def residual(x: np.ndarray) -> np.ndarray:
        speeds = np.zeros(2)
        speeds[idx] = x[:n]
        point = (layout.point[0] + float(x[n]), layout.point[1] + float(x[n + 1]))
        lay = Layout(layout.frame, layout.poses, layout.courses, tuple(speeds), point, layout.tangent_deg,
                     layout.centroid_gap, layout.placed)
        sim = separation_state(test, lay, float(x[-2]), float(x[-1]), settings)["separation"]
        res = []
        for k in range(2):
            d = sim[k] - vf[k]
            # each residual in units of its σ (SpeedFitSettings)
            res += [d[0] / sf.sigma_velocity, d[1] / sf.sigma_velocity, d[2] / sf.sigma_yaw_rate]
        return np.array(res)

    # a zero bound fixes the point (least_squares needs lower < upper)
    lo = [sf.speed_bounds[0]] * n + [-b, -b] + [sf.restitution_bounds[0], sf.friction_bounds[0]]
    hi = [sf.speed_bounds[1]] * n + [b + 1e-9, b + 1e-9] + [sf.restitution_bounds[1], sf.friction_bounds[1]]
    starts = [np.array([s0] * n + [0.0, 0.0, sf.start_restitution, sf.start_friction]) for s0 in sf.start_speeds]
    starts += _sampled_starts(test, layout, vf, idx, lo, hi, settings)
    best = None
    for x0 in starts:
        fit = least_squares(residual, x0, bounds=(lo, hi), diff_step=1e-3, x_scale="jac", max_nfev=400)
        if best is None or fit.cost < best.cost - 1e-12:
            best = fit
    speeds = np.zeros(2)
    speeds[idx] = best.x[:n]
    return speeds, best.x, best


def speed_table(tests: list[RicsacTest], settings: Settings) -> dict[str, Any]:
    """Blind speeds from the separation velocities and pre-impact headings (module doc)."""
    sf = settings.speed_fit
    rows = []
    for t in tests:
        if not t.has_velocities:
            continue
        layout = impulse_layout(t)
        vf = [t.velocities(r, "separation") for r in ROLES]
        measured = np.array([t.vehicle(r).impact_speed for r in ROLES])
        # a vehicle standing still at impact is known to stand (a parked car): not fitted
        free = tuple(bool(s > 0.0) for s in measured)
        headings = (layout.poses[0][2], layout.poses[1][2])
        fit_speeds, xbest, fit = _fit_speeds(t, layout, vf, free, settings)
        colm = _colm(t, headings, vf, free)
        # first-order 95 % intervals of COLM (linear in its inputs) by finite differences; the
        # engine's interval is the posterior's (Table 7): a first-order interval through the
        # least-squares Jacobian came from a nearly singular matrix and moved between platforms
        sig_colm = _colm_sigma(t, headings, vf, free, sf)
        for k, r in enumerate(ROLES):
            if not free[k]:
                continue
            mk = float(measured[k])
            rows.append({
                "test": t.number, "vehicle": r, "name": t.vehicle(r).name, "in_statistics": t.in_statistics,
                "measured": mk, "speed_choice": t.vehicle(r).impact_speed_choice,
                "engine": float(fit_speeds[k]), "engine_error_pct": 100.0 * (fit_speeds[k] - mk) / mk,
                "colm": float(colm[k]), "colm_error_pct": 100.0 * (colm[k] - mk) / mk,
                "colm_interval": [float(colm[k] - 1.96 * sig_colm[k]), float(colm[k] + 1.96 * sig_colm[k])],
                "fitted_restitution": float(xbest[-2]), "fitted_friction": float(xbest[-1]),
                "fitted_point_offset": [float(xbest[-4]), float(xbest[-3])],
                "fit_rms_normalised": float(math.sqrt(2.0 * fit.cost / len(fit.fun))),
                "approach_angle_deg": float(abs(math.remainder(headings[0] - headings[1], 360.0))),
            })
    stat = [r for r in rows if r["in_statistics"]]
    return {
        "rows": rows,
        "summary": {
            "engine_error_pct": summary(r["engine_error_pct"] for r in stat),
            "colm_error_pct": summary(r["colm_error_pct"] for r in stat),
        },
        "summary_all": {
            "engine_error_pct": summary(r["engine_error_pct"] for r in rows),
            "colm_error_pct": summary(r["colm_error_pct"] for r in rows),
        },
    }


def _colm_sigma(test, headings, vf, free, sf) -> np.ndarray:
    """σ of the COLM speeds from σ of the separation velocities and headings."""
    var = np.zeros(2)
    for k in range(2):
        for c, h in ((0, sf.sigma_velocity), (1, sf.sigma_velocity)):
            up = [v.copy() for v in vf]
            dn = [v.copy() for v in vf]
            up[k][c] += h
            dn[k][c] -= h
            var += ((_colm(test, headings, up, free) - _colm(test, headings, dn, free)) / 2.0) ** 2
        if free[k]:
            hu = list(headings)
            hd = list(headings)
            hu[k] += sf.sigma_heading_deg
            hd[k] -= sf.sigma_heading_deg
            var += ((_colm(test, tuple(hu), vf, free) - _colm(test, tuple(hd), vf, free)) / 2.0) ** 2
    return np.sqrt(var)


# --------------------------------------------------------------------------------------------
# Table 5
# --------------------------------------------------------------------------------------------


def study_b_table(tests: list[RicsacTest], settings: Settings) -> dict[str, Any]:
    """Bogdanović et al. Table 1: same collision velocities, Kr and μ → post-collision speed
    and Δv (km/h in the source; SI here)."""
    rows = []
    for t in tests:
        sb = t.study_b
        if not sb or not t.has_velocities:
            continue
        layout = impulse_layout(t)
        speeds = []
        for r in ROLES:
            row = sb.get(r)
            speeds.append(float(row["collision_velocity_test"]["value"]) if row else 0.0)
        lay = Layout(layout.frame, layout.poses, layout.courses, tuple(speeds), layout.point, layout.tangent_deg,
                     layout.centroid_gap, layout.placed)
        state = separation_state(t, lay, float(sb["restitution_kr"]), float(sb["friction"]), settings)
        for k, r in enumerate(ROLES):
            row = sb.get(r)
            if not row:
                continue
            c = math.radians(lay.courses[k])
            v0 = np.array([speeds[k] * math.cos(c), speeds[k] * math.sin(c)])
            post = float(np.hypot(*state["separation"][k][:2]))
            dv = float(np.hypot(*(state["after_impulse"][k][:2] - v0)))
            test_post = float(row["post_collision_velocity_test"]["value"])
            test_dv = float(row["delta_v_test"]["value"])
            vc_post = float(row["post_collision_velocity_vc"]["value"])
            vc_dv = float(row["delta_v_vc"]["value"])
            rows.append({
                "test": t.number, "vehicle": r, "name": t.vehicle(r).name, "in_statistics": t.in_statistics,
                "collision_velocity": speeds[k],
                "post_test": test_post, "post_engine": post, "post_vc": vc_post,
                "post_engine_error_pct": 100.0 * (post - test_post) / test_post,
                "post_vc_error_pct": 100.0 * (vc_post - test_post) / test_post,
                "dv_test": test_dv, "dv_engine": dv, "dv_vc": vc_dv,
                "dv_engine_error_pct": 100.0 * (dv - test_dv) / test_dv,
                "dv_vc_error_pct": 100.0 * (vc_dv - test_dv) / test_dv,
                "restitution": float(sb["restitution_kr"]), "friction": float(sb["friction"]),
            })
    return {
        "rows": rows,
        "summary": {key: summary(r[key] for r in rows) for key in
                    ("post_engine_error_pct", "post_vc_error_pct", "dv_engine_error_pct", "dv_vc_error_pct")},
    }
