"""The pieces of the RICSAC validation: data files, frames, the crush-centroid rule, Brach's
PIM (against the engine where the two models coincide), statistics and CI tracking."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from crashrecon.validation import brach
from crashrecon.validation.data import (
    Damage,
    DataFileError,
    default_directory,
    load_tests,
    parse_test,
)
from crashrecon.validation.frames import day_to_iso, day_to_vossou, iso_to_day, wrap_deg
from crashrecon.validation.impulse_point import crush_centroid_body, plane_tangent_angle
from crashrecon.validation.stats import summary
from crashrecon.validation.tracking import regressions

DATA = Path(str(default_directory()))


def _test(n):
    return next(t for t in load_tests() if t.number == n)


# --- data files -------------------------------------------------------------------------------


def test_every_data_file_loads_and_cites_its_sources():
    tests = load_tests()
    assert [t.number for t in tests] == [1, 2, 3, 5, 6, 7, 8, 10, 12]
    for t in tests:
        assert t.path == f"ricsac-{t.number:02d}.yaml"
        for v in t.vehicles:
            alts = v.raw["impact_speed_sources"]
            assert v.impact_speed_choice in alts and alts[v.impact_speed_choice]["value"] == v.impact_speed
            assert v.impact_speed_why


def test_a_value_without_citation_is_rejected():
    doc = yaml.safe_load((DATA / "ricsac-06.yaml").read_text(encoding="utf-8"))
    doc["vehicles"]["v1"]["mass"]["source"] = "NOWHERE"
    with pytest.raises(DataFileError, match="no citation for NOWHERE"):
        parse_test(doc, "x.yaml")


def test_adding_a_file_adds_a_test(tmp_path):
    for f in DATA.glob("*.yaml"):
        shutil.copy(f, tmp_path / f.name)
    doc = yaml.safe_load((DATA / "ricsac-06.yaml").read_text(encoding="utf-8"))
    doc["test"] = 99
    (tmp_path / "ricsac-99.yaml").write_text(yaml.safe_dump(doc), encoding="utf-8")
    from crashrecon.validation.impulse_tables import consistency_table

    tests = load_tests(tmp_path)
    assert tests[-1].number == 99
    assert 99 in [r["test"] for r in consistency_table(tests)["rows"]]


def test_momentum_floor_of_the_measured_velocities_is_as_the_issue_states():
    # issue 7: residual 3.6–12.3 % of the total momentum (Σ m|v|), depending on the test
    from crashrecon.validation.impulse_tables import consistency_table

    rows = consistency_table(load_tests())["rows"]
    pct = [r["momentum_residual_pct_of_sum"] for r in rows]
    assert round(min(pct), 1) == 3.6 and round(max(pct), 1) == 12.3


# --- frames -----------------------------------------------------------------------------------


def test_day_mirror_is_its_own_inverse():
    assert iso_to_day(*day_to_iso(1.0, 2.0, 30.0)) == (1.0, 2.0, 30.0)


def test_day_to_vossou_matches_the_measured_initial_velocities():
    # geometry notes: RICSAC 6 Rabbit heading 120.2° in Day's frame ↔ velocity (4.66, 8.32) in Vossou's
    t = _test(6)
    v = t.velocities("v2", "initial")
    course = math.degrees(math.atan2(v[1], v[0]))
    _, _, h = day_to_vossou(0.0, 0.0, t.day_pose("v2", "impact").heading_deg)
    assert abs(wrap_deg(h - course)) < 1.5
    # vehicle 1 moves along −x in Vossou's frame and along +X in Day's
    _, _, h1 = day_to_vossou(0.0, 0.0, t.day_pose("v1", "impact").heading_deg)
    assert abs(wrap_deg(h1 - 180.0)) < 0.5


# --- crush-centroid rule ------------------------------------------------------------------------


def _vehicle(face, crush, length=1.2, offset=0.0):
    t = _test(6)
    v = t.vehicle("v1")
    from dataclasses import replace

    return replace(v, damage=Damage(face, length, offset, tuple(crush)))


def test_uniform_front_crush_centroid_is_at_D_and_half_depth():
    v = _vehicle("front", [0.2] * 6, offset=0.3)
    c = crush_centroid_body(v)
    # D positive to the right (SAE) = ISO −y; depth of a uniform crush region = C/2
    assert c.y == pytest.approx(-0.3, abs=1e-6)
    assert c.x == pytest.approx(v.cg_to_front_bumper - 0.1, abs=1e-4)


def test_side_crush_centroid_moves_towards_the_deeper_end():
    v = _vehicle("right", [0.4, 0.3, 0.2, 0.1, 0.0, 0.0], length=2.0, offset=0.5)
    c = crush_centroid_body(v)
    # C1 at the front end: the centroid lies forward of D; the right side is at y = −width/2
    assert c.x > 0.5
    assert -0.5 * v.width < c.y < 0.0


def test_damage_jams_the_wheels_of_the_damaged_end_or_the_nearest_wheel_of_the_side():
    from crashrecon.validation.scenario import damage_wheels

    t10, t3, t2 = _test(10), _test(3), _test(2)
    assert damage_wheels(t10.vehicle("v1")) == [0, 1]  # Honda: front damage, both front wheels
    assert damage_wheels(t3.vehicle("v2")) == [2, 3]  # Pinto: rear damage, both rear wheels
    # Torino, right side, damage centre D = 1.69 m ahead of the CG: the front-right wheel
    assert damage_wheels(t10.vehicle("v2")) == [1]
    # Pinto, right side, D = 0.35 m: nearer the front axle (1.07 m ahead) than the rear (1.31 m behind)
    assert damage_wheels(t2.vehicle("v2")) == [1]


def test_contact_plane_is_the_struck_face():
    assert plane_tangent_angle("front_to_side_60", 180.0, 60.0, "right") == 60.0
    assert plane_tangent_angle("front_to_rear_10", 180.0, 170.0, "rear") == 260.0
    a = plane_tangent_angle("front_to_front_10", 170.0, 0.0, "front")
    assert abs(math.remainder(a - 85.0, 180.0)) < 1e-9  # lines at 80° and 90°


# --- Brach PIM ------------------------------------------------------------------------------------


def _pair():
    b1 = brach.Body(1500.0, 2500.0, (0.0, 0.0), (15.0, 0.0), 0.0)
    b2 = brach.Body(1200.0, 1800.0, (3.2, -1.0), (0.0, 10.0), 0.0)
    return b1, b2, (2.2, -0.4), (-1.0, 0.2)


def test_pim_conserves_linear_and_angular_momentum():
    b1, b2, p, n = _pair()
    r = brach.pim(b1, b2, p, n, 0.2, 0.3)
    before = b1.mass * np.array(b1.velocity) + b2.mass * np.array(b2.velocity)
    after = b1.mass * r.v1[:2] + b2.mass * r.v2[:2]
    assert np.allclose(before, after, atol=1e-9)

    def h(b, v, cg):  # angular momentum about the origin
        return b.yaw_inertia * v[2] + b.mass * (cg[0] * v[1] - cg[1] * v[0])

    h0 = h(b1, [*b1.velocity, 0.0], b1.cg) + h(b2, [*b2.velocity, 0.0], b2.cg)
    assert h(b1, r.v1, b1.cg) + h(b2, r.v2, b2.cg) == pytest.approx(h0, rel=1e-12, abs=1e-6)


def test_critical_impulse_ratio_ends_tangential_sliding():
    b1, b2, p, n = _pair()
    for e in (0.0, 0.3):
        mu0 = brach.critical_impulse_ratio(b1, b2, p, n, e)
        r = brach.pim(b1, b2, p, n, e, mu0)
        nn = np.array(n) / np.linalg.norm(n)
        t = np.array([-nn[1], nn[0]])

        def point_velocity(cg, v):
            rr = np.array(p) - np.array(cg)
            return v[:2] + v[2] * np.array([-rr[1], rr[0]])

        u = point_velocity(b1.cg, r.v1) - point_velocity(b2.cg, r.v2)
        u0 = np.array(b1.velocity) - np.array(b2.velocity)
        assert u @ t == pytest.approx(0.0, abs=1e-9)
        assert u @ nn == pytest.approx(-e * (u0 @ nn), abs=1e-9)
        assert r.energy_dissipated > 0


def test_pim_equals_the_engine_where_the_models_coincide():
    # sliding, frictionless and e = 0 sticking impacts: Kudlich–Slibar (Rust) == PIM (Python)
    from crashrecon.validation.impulse_tables import _bodies, _normal, separation_state
    from crashrecon.validation.scenario import impulse_layout
    from crashrecon.validation.settings import DEFAULT

    t = _test(6)
    layout = impulse_layout(t)
    b1, b2 = _bodies(t, layout)
    n = _normal(layout)
    cases = [(0.0, 0.5, None), (0.3, 0.0, 0.0), (0.0, 5.0, "mu0")]
    for e, friction, mu in cases:
        eng = separation_state(t, layout, e, friction, DEFAULT)["after_impulse"]
        mu0 = brach.critical_impulse_ratio(b1, b2, layout.point, n, e)
        mu_used = mu0 if mu == "mu0" else (brach.signed_impulse_ratio(friction, mu0) if mu is None else mu)
        r = brach.pim(b1, b2, layout.point, n, e, mu_used)
        assert np.allclose(eng[0], r.v1, atol=1e-9) and np.allclose(eng[1], r.v2, atol=1e-9)


def test_table4_fit_recovers_speeds_and_impulse_point_of_an_engine_made_separation():
    # separation velocities made by the engine itself (RICSAC 6 layout, impulse point moved
    # 0.2 m / -0.15 m from the rule point, known ε, μ, speeds): the blind Table 4 fit must
    # find the speeds again, and the impulse line (the yaw rates fix the line, not the point
    # along it)
    from crashrecon.validation.impulse_tables import _fit_speeds, separation_state
    from crashrecon.validation.scenario import Layout, impulse_layout
    from crashrecon.validation.settings import DEFAULT

    t = _test(6)
    layout = impulse_layout(t)
    speeds, offset, eps, mu = (9.0, 11.0), (0.2, -0.15), 0.15, 0.4
    point = (layout.point[0] + offset[0], layout.point[1] + offset[1])
    truth = Layout(layout.frame, layout.poses, layout.courses, speeds, point, layout.tangent_deg,
                   layout.centroid_gap, layout.placed)
    made = separation_state(t, truth, eps, mu, DEFAULT)
    vf = made["separation"]
    fitted, x, fit = _fit_speeds(t, layout, vf, (True, True), DEFAULT)
    assert np.allclose(fitted, speeds, rtol=2e-3)
    impulse = np.asarray(made["impact"]["impulse"], dtype=float)
    unit = impulse / np.hypot(*impulse)
    gap = np.asarray(x[2:4]) - np.asarray(offset)
    assert abs(gap[0] * unit[1] - gap[1] * unit[0]) < 0.01  # fitted point on the true impulse line
    assert math.sqrt(2.0 * fit.cost / len(fit.fun)) < 1e-2


# --- Tables 3c and 3d: what limits the blind speeds ----------------------------------------------


def test_spinning_car_with_locked_wheels_turns_exactly_the_coulomb_minimum():
    # a car with its CG midway between equal-track axles, spinning in place with every wheel
    # locked: each tire gives μ F_z at the same lever r, so the yaw rate falls linearly and the
    # turn is I ω² / (2 μ m g r), the bound of limits.coulomb_min_rotation_deg; free-rolling
    # wheels give less yaw moment, so such a car turns farther
    from crashrecon import engine
    from crashrecon.validation.limits import coulomb_min_rotation_deg

    vehicle = {"mass": 1400.0, "yaw_inertia": 2200.0, "cg_to_front_axle": 1.3, "wheelbase": 2.6,
               "track_front": 1.5, "track_rear": 1.5, "cg_height": 0.5,
               "outline": {"rectangle": {"length": 4.4, "width": 1.8, "front_overhang": 0.9}},
               "initial": {"x": 0.0, "y": 0.0, "heading": 0.0, "speed": 0.0, "yaw_rate": 3.0}}
    mu = 0.8
    bound = coulomb_min_rotation_deg(vehicle, 3.0, mu)
    locked = {**vehicle, "inputs": {"brake": [{"at": [0.0], "value": [1.0]}]}}
    turn = {}
    for name, v in (("locked", locked), ("free", vehicle)):
        r = engine.simulate({"vehicles": [v], "road": {"mu": mu}, "options": {"t_max": 20.0, "dt": 0.0005}})
        assert r.status == "at_rest"
        turn[name] = math.degrees(r.rest_poses[0][2])
    assert turn["locked"] == pytest.approx(bound, rel=0.02)
    assert turn["free"] > bound


def test_coulomb_minimum_weights_each_axle_lever_by_its_static_load():
    # CG 1 m behind the front axle, 2 m ahead of the rear, zero tracks: the front axle carries
    # 2/3 of the weight at lever 1 m, the rear 1/3 at 2 m, so M_max = μ m g · 4/3 m (a swap of
    # the load shares would give 5/3 m)
    from crashrecon.colm import G
    from crashrecon.validation.limits import coulomb_min_rotation_deg

    v = {"mass": 1000.0, "yaw_inertia": 1500.0, "cg_to_front_axle": 1.0, "wheelbase": 3.0,
         "track_front": 0.0, "track_rear": 0.0}
    expected = math.degrees(1500.0 * 2.0**2 / (2.0 * 0.8 * G * 1000.0 * 4.0 / 3.0))
    assert coulomb_min_rotation_deg(v, 2.0, 0.8) == pytest.approx(expected, rel=1e-12)
    assert coulomb_min_rotation_deg(v, -2.0, 0.8) == pytest.approx(expected, rel=1e-12)  # either sense


def _with_rests(t, rests):
    """A copy of test ``t`` whose measured rests are ``rests`` (ISO poses, rad)."""
    import copy

    raw = copy.deepcopy(t.raw)
    for i, role in enumerate(("v1", "v2")):
        x, y, h = iso_to_day(rests[i][0], rests[i][1], math.degrees(rests[i][2]))
        rest = raw["day2004"][role]["rest"]
        rest["x"]["value"], rest["y"]["value"], rest["heading"]["value"] = x, y, h
    return parse_test(raw, "engine-made rests")


def test_speed_profile_of_engine_made_rests_is_smallest_at_the_true_speeds():
    # rest poses made by the engine at the measured speeds (RICSAC 6 layout, known ε, μ,
    # drag): the 3c profile must be smallest at k = 1 and fit k = 0.8 and 1.2 worse by more
    # than 1 point of δ_T (1.9 % against 3.0 % and 8.5 % with the per-step sustained contact
    # of 2026-12-25; 1.9 % against 11.5 % and 8.3 % after the contact change of 2026-12-12;
    # 0.0 % against 7.5 % and 8.4 % before it, same seed: with the contact resolved every
    # step, rests fitted at 0.8 × the speeds come closer). At this search effort
    # (1500 simulations, 1 restart) the fit at k = 1 ends either at the truth (δ_T 0) or in
    # a neighbouring basin (ε 0, μ 1.06, δ_T 1.9–2.0 %) depending on the seed: 3 of seeds
    # 1–4 ended there with the engine before the contact change too, so the bound at k = 1
    # allows that basin.
    import dataclasses

    from crashrecon import engine
    from crashrecon.reconstruct.objective import set_spec_path
    from crashrecon.validation.limits import speed_profile_table
    from crashrecon.validation.scenario import trajectory_layout
    from crashrecon.validation.settings import DEFAULT
    from crashrecon.validation.trajectory import _base_spec

    t = _test(6)
    spec = _base_spec(t, trajectory_layout(t), DEFAULT, restitution=0.1, friction=1.0, drag=(0.05, 0.05))
    truth = {"impacts[0].restitution": 0.15, "impacts[0].friction": 0.8,
             "vehicles[0].rolling_resistance": 0.08, "vehicles[1].rolling_resistance": 0.12}
    for path, value in truth.items():
        set_spec_path(spec, path, value)
    made = _with_rests(t, engine.simulate(spec).rest_poses)
    settings = dataclasses.replace(DEFAULT, limits=dataclasses.replace(DEFAULT.limits, profile_factors=(0.8, 1.0, 1.2)))
    prof = speed_profile_table([made], settings)["tests"][0]
    by_k = {p["k"]: p["delta_T"] for p in prof["points"]}
    assert prof["k_best"] == 1.0 and prof["implied_error_pct"] == 0.0
    assert by_k[1.0] < 0.025
    assert min(by_k[0.8], by_k[1.2]) > by_k[1.0] + 0.01


def test_crush_energy_tolerance_is_calibrated_on_the_other_tests_only():
    # Table 3e: the tolerance of a test's crush-energy evidence is the RMS relative error
    # of the *other* tests' crush energies; the test's own error does not enter it
    from crashrecon.validation.impulse_tables import consistency_table
    from crashrecon.validation.trajectory import crush_energy_evidence

    tests = load_tests()
    cons = consistency_table(tests)
    t3 = _test(3)
    ev = crush_energy_evidence(t3, cons)
    others = [r["crush_energy_diff_pct"] / 100 for r in cons["rows"] if r["in_statistics"] and r["test"] != 3]
    assert ev["calibration_tests"] == len(others) == 5
    assert ev["tolerance_rel"] == pytest.approx(math.sqrt(sum(x * x for x in others) / len(others)))
    assert ev["energy"] == pytest.approx(sum(t3.vehicle(r).damage.crush_energy() for r in ("v1", "v2")))
    # the data files' stiffness is in SI: RICSAC 1 Chevelle, A = 624 N/cm, B = 23 N/cm² → 34.21 kJ
    assert _test(1).vehicle("v1").damage.crush_energy() == pytest.approx(34_210, abs=10)
    for row in cons["rows"]:
        if row["test"] == 3:
            row["crush_energy_diff_pct"] = 500.0  # its own error: no effect on its own tolerance
    assert crush_energy_evidence(t3, cons)["tolerance"] == pytest.approx(ev["tolerance"])
    assert crush_energy_evidence(_test(6), cons)["tolerance"] > 2 * crush_energy_evidence(_test(6), consistency_table(tests))["tolerance"]


def test_energy_evidence_lifts_the_speed_drag_degeneracy_of_a_rear_end_run_out():
    # RICSAC 3 (a rear-end impact on a standing car) leaves the impact speed undetermined by
    # the rest poses alone (Table 3c: δ_T within 1 point from k = 0.5 to 1.0). With rests
    # made by the engine at the measured speed and the engine's own dissipated energy as
    # evidence (±10 %), the blind fit finds the speed within 6 % (3.5 % when this was
    # written); from the same rests alone it ends more than 10 % off (+28 %).
    import dataclasses

    from crashrecon import engine
    from crashrecon.reconstruct.objective import set_spec_path
    from crashrecon.validation.scenario import trajectory_layout
    from crashrecon.validation.settings import DEFAULT
    from crashrecon.validation.trajectory import _base_spec, _reconstruct

    t = _test(3)
    spec = _base_spec(t, trajectory_layout(t), DEFAULT, restitution=0.1, friction=1.0, drag=(0.05, 0.05))
    for path, value in {"impacts[0].restitution": 0.2, "impacts[0].friction": 0.6,
                        "vehicles[0].rolling_resistance": 0.05, "vehicles[1].rolling_resistance": 0.05}.items():
        set_spec_path(spec, path, value)
    truth = engine.simulate(spec)
    made = _with_rests(t, truth.rest_poses)
    energy = truth.impacts[0]["energy_dissipated"]
    settings = dataclasses.replace(DEFAULT, blind=dataclasses.replace(DEFAULT.blind, budget=1200, restarts=0, extend=1.0))
    out = _reconstruct(made, settings, speeds=True, drag_prior=0.1, crush_energy=(energy, 0.1 * energy))
    speed = out["values"]["vehicles[0].initial.speed"]
    assert speed == pytest.approx(t.vehicle("v1").impact_speed, rel=0.06)
    assert abs(out["impact_energy"] - energy) < 0.1 * energy
    alone = _reconstruct(made, settings, speeds=True, drag_prior=0.1)["values"]["vehicles[0].initial.speed"]
    assert abs(alone - t.vehicle("v1").impact_speed) > 0.10 * t.vehicle("v1").impact_speed


def test_runout_starts_along_the_measured_separation_velocity_towards_the_measured_rest():
    # Table 3d maps Vossou's separation velocities into the Day-based ISO frame; the two
    # sources are independent, so the mapped velocity must point from the impact position
    # towards the measured rest (within 3–8° here) for the cars leaving at a large angle to
    # the site axes, where a wrong sign or mirror would point it 23°–162° away
    from crashrecon.validation.limits import _runout_spec, runout_table
    from crashrecon.validation.settings import DEFAULT

    for number, roles in ((6, (0, 1)), (10, (0,))):
        t = _test(number)
        spec = _runout_spec(t, DEFAULT, (0.05, 0.05))
        assert spec["impacts"] == [] and spec["contact"]["enabled"] is False
        for i in roles:
            ini = spec["vehicles"][i]["initial"]
            p = t.day_pose(("v1", "v2")[i], "rest")
            rest = day_to_iso(p.x, p.y, p.heading_deg)
            to_rest = math.degrees(math.atan2(rest[1] - ini["y"], rest[0] - ini["x"]))
            assert abs(wrap_deg(math.degrees(ini["course"]) - to_rest)) < 10.0, (number, i)
    table = runout_table(load_tests(), DEFAULT, 0.05, fit=False)
    assert sorted({r["test"] for r in table["rule_rows"]}) == [3, 6, 10]  # velocities and geometry both


# --- statistics and tracking -----------------------------------------------------------------------


def test_summary_uses_sample_sd_and_skips_missing():
    s = summary([1.0, -3.0, None, float("nan")])
    assert s["n"] == 2 and s["mean"] == -1.0 and s["mean_abs"] == 2.0 and s["max_abs"] == 3.0
    assert s["sd"] == pytest.approx(math.sqrt(8.0))
    assert summary([])["n"] == 0


def test_tracking_flags_only_regressions_beyond_the_tolerance():
    committed = {"a": 5.0, "b": 5.0, "c": None}
    assert regressions({"a": 5.4, "b": 2.0, "c": 99.0}, committed, 0.5) == []
    assert len(regressions({"a": 5.6, "b": 5.0}, committed, 0.5)) == 1


def test_blind_fit_keeps_the_start_with_the_lowest_objective():
    # 3b / 3e: one search per seed (seed, seed + 1, ...), the fit kept is the lowest J; the
    # fitted table (speeds as measured) runs one search
    import dataclasses

    from crashrecon.validation.settings import DEFAULT
    from crashrecon.validation.trajectory import _reconstruct

    t = _test(6)
    small = dataclasses.replace(DEFAULT, blind=dataclasses.replace(DEFAULT.blind, budget=150, restarts=0, extend=1.0,
                                                                   blind_starts=3))
    out = _reconstruct(t, small, speeds=True, drag_prior=0.05)
    js = out["start_objectives"]
    assert len(js) == 3 and len(set(js)) > 1
    assert out["start_kept"] == js.index(min(js)) and out["objective"] == min(js)
    assert len(_reconstruct(t, small, speeds=False, drag_prior=None)["start_objectives"]) == 1
