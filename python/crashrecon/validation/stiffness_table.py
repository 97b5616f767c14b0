"""Table 6: the crush stiffness impact model on the RICSAC tests, blind.

The impact step of Table 2 with the engine's second impact model (``model: stiffness``,
``stiffness.rs``) in place of the instantaneous impulse: each vehicle's struck face acts with
its CRASH3 coefficients A, B of the data file (RICSAC App. D, category values: Neades 2011),
over the damage width of the narrower of the two damage profiles (the faces are engaged
only where both are crushed), centred at the crush-centroid impulse point on the contact
plane of Table 2's rule (:mod:`.impulse_point`). Nothing is fitted: ε and μ are the forward
rule's (:class:`~crashrecon.validation.settings.ForwardRules`), the measured impact speeds and
headings as in Table 2.

Per vehicle it compares with the measurements:

- **Δv** of the CG from impact to separation (measured: the separation minus the pre-impact
  velocity vector of the data file; engine: the same difference after
  ``ImpulseRules.separation_delay``, as Table 2 reads it), with the impulse model's Δv
  under the same rule beside;
- **residual crush**: the model's crush profile at the end of the contact (six stations
  across the contact width, the CRASH3 C1–C6 spacing of the measurement) against the
  measured C1–C6 (mean depth and the largest depth of each);
- **crush energy**: the energy the model's face absorbed against the CRASH3 energy of the
  measured profile with the same A, B (:meth:`.data.Damage.crush_energy`).

Limits, stated in the report: positions are held through the contact (no change of
geometry while the faces crush), the contact width is one number for both faces, and the
App. D coefficients are category values that miss the tests' energy loss by −65 … +23 %
(Table 1).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import engine
from .data import ROLES, RicsacTest
from .scenario import impulse_layout, scenario
from .settings import Settings
from .stats import summary

__all__ = ["stiffness_table"]

#: Stations across the contact width: the six crush depths C1..C6 of a CRASH3 profile.
STATIONS = 6


def _stiffness_spec(test: RicsacTest) -> dict[str, Any] | None:
    """The ``stiffness`` block of the test's impact, or None when a face lacks A or B."""
    faces = []
    for r in ROLES:
        d = test.vehicle(r).damage
        if d.stiffness_a is None or d.stiffness_b is None:
            return None
        faces.append({"a": d.stiffness_a, "b": d.stiffness_b})
    width = min(test.vehicle(r).damage.length for r in ROLES)
    return {"width": width, "stations": STATIONS, "faces": faces}


def _run(test: RicsacTest, settings: Settings, stiffness: dict[str, Any] | None) -> tuple[list[np.ndarray], dict[str, Any]]:
    """Velocities [V_x, V_y, Ω] per vehicle ``separation_delay`` after the impact, and the
    impact record; the impulse model when ``stiffness`` is None."""
    layout = impulse_layout(test)
    f = settings.forward
    spec = scenario(test, layout, restitution=f.restitution, friction=f.friction, road_mu=f.road_mu,
                    t_max=settings.impulse.separation_delay, contact=False)
    if stiffness is not None:
        spec["impacts"][0]["model"] = "stiffness"
        spec["impacts"][0]["stiffness"] = stiffness
    result = engine.simulate(spec)
    return [np.array(v["final_velocity"], dtype=float) for v in result.vehicles], result.impacts[0]


def stiffness_table(tests: list[RicsacTest], settings: Settings) -> dict[str, Any]:
    """Table 6 (module doc)."""
    rows = []
    for t in tests:
        if not t.has_velocities:
            continue
        st = _stiffness_spec(t)
        if st is None:
            continue
        sep, rec = _run(t, settings, st)
        sep_impulse, _ = _run(t, settings, None)
        pulse = rec["pulse"]
        for k, r in enumerate(ROLES):
            v = t.vehicle(r)
            before, after = t.velocities(r, "initial"), t.velocities(r, "separation")
            dv_meas = float(np.hypot(*(after[:2] - before[:2])))
            dv_model = float(np.hypot(*(sep[k][:2] - before[:2])))
            dv_impulse = float(np.hypot(*(sep_impulse[k][:2] - before[:2])))
            crush = [float(c) for c in pulse["residual_crush_m"][k]]
            measured = list(v.damage.crush)
            energy_meas = v.damage.crush_energy()
            rows.append({
                "test": t.number, "vehicle": r, "name": v.name, "in_statistics": t.in_statistics,
                "width": st["width"], "duration": pulse["duration_s"], "max_mutual_crush": pulse["max_crush_m"],
                "peak_force": float(max(pulse["normal_force_n"])),
                "delta_v_measured": dv_meas, "delta_v_stiffness": dv_model, "delta_v_impulse": dv_impulse,
                "delta_v_error_pct": 100.0 * (dv_model - dv_meas) / dv_meas,
                "delta_v_impulse_error_pct": 100.0 * (dv_impulse - dv_meas) / dv_meas,
                "crush_measured": measured, "crush_model": crush,
                "crush_mean_measured": float(np.mean(measured)), "crush_mean_model": float(np.mean(crush)),
                "crush_max_measured": float(max(measured)), "crush_max_model": float(max(crush)),
                "energy_model": float(pulse["crush_energy_j"][k]), "energy_crash3": energy_meas,
            })
    stat = [r for r in rows if r["in_statistics"]]

    def pct(key_model: str, key_meas: str) -> dict[str, Any]:
        return summary(100.0 * (r[key_model] - r[key_meas]) / r[key_meas] for r in stat if r[key_meas])

    return {"rows": rows, "stations": STATIONS,
            "summary": {"delta_v_pct": summary(r["delta_v_error_pct"] for r in stat),
                        "delta_v_impulse_pct": summary(r["delta_v_impulse_error_pct"] for r in stat),
                        "crush_mean_pct": pct("crush_mean_model", "crush_mean_measured"),
                        "crush_max_pct": pct("crush_max_model", "crush_max_measured"),
                        "energy_pct": pct("energy_model", "energy_crash3"),
                        "duration_s": summary(r["duration"] for r in stat)}}
