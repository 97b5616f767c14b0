"""COLM: momentum speeds, slide to stop, uncertainty, post-impact fits (crashrecon.colm).

Hand-worked examples are computed in the docstrings; the code must reproduce them.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from crashrecon.angle_units import with_angle_units
from crashrecon.colm import (
    COLLINEAR_WARNING_ANGLE,
    ColmInputs,
    SlideToStop,
    angular_momentum_residual,
    drag_factor,
    grade_along,
    momentum_speeds,
    slide_to_stop_speed,
    solve_colm,
)

DEG = math.pi / 180.0


def test_momentum_speeds_right_angle_hand_example():
    """90° crossing, θ₁ = 0, θ₂ = 90°; m₁ = 1500 kg, m₂ = 1000 kg; after the impact
    v₁′ = 10 m/s at φ₁ = 30°, v₂′ = 8 m/s at φ₂ = 45°.

    P_X = 1500·10·cos30° + 1000·8·cos45° = 12990.38 + 5656.85 = 18647.23 kg·m/s
    P_Y = 1500·10·sin30° + 1000·8·sin45° =  7500.00 + 5656.85 = 13156.85 kg·m/s
    with θ₁ = 0, θ₂ = 90°:  v₁ = P_X / m₁ = 12.4315 m/s,  v₂ = P_Y / m₂ = 13.1569 m/s.
    """
    v1, v2 = momentum_speeds(1500, 1000, 0.0, 90 * DEG, 30 * DEG, 45 * DEG, 10.0, 8.0)
    assert v1 == pytest.approx(12.4315, abs=1e-4)
    assert v2 == pytest.approx(13.1569, abs=1e-4)


def test_momentum_speeds_oblique_plastic_hand_example():
    """Perfectly plastic impact at 120°: m₁ = 1200 kg at 15 m/s along θ₁ = 0, m₂ = 1800 kg at
    10 m/s along θ₂ = 120°.

    P = (18000, 0) + 18000·(cos120°, sin120°) = (9000, 15588.46) kg·m/s; both leave with the
    common velocity P/3000 = (3, 5.196) m/s: v′ = 6 m/s at φ = 60°.
    Back: v₁ = (P_X sin120° − P_Y cos120°)/(m₁ sin120°) = (7794.23 + 7794.23)/1039.23 = 15,
          v₂ = (P_Y cos0 − P_X sin0)/(m₂ sin120°) = 15588.46/1558.85 = 10.
    """
    v1, v2 = momentum_speeds(1200, 1800, 0.0, 120 * DEG, 60 * DEG, 60 * DEG, 6.0, 6.0)
    assert v1 == pytest.approx(15.0, abs=1e-9)
    assert v2 == pytest.approx(10.0, abs=1e-9)


def test_momentum_speeds_are_rotation_invariant():
    base = momentum_speeds(1400, 1100, 0.3, 1.7, 0.9, 1.2, 7.0, 9.0)
    for turn in (0.5, -2.0, math.pi):
        rotated = momentum_speeds(1400, 1100, 0.3 + turn, 1.7 + turn, 0.9 + turn, 1.2 + turn, 7.0, 9.0)
        assert rotated == pytest.approx(base, abs=1e-9)


def test_momentum_speeds_collinear_is_nan():
    assert all(math.isnan(v) for v in momentum_speeds(1000, 1000, 0.0, 0.0, 0.0, 0.0, 5.0, 5.0))


def test_skid_distance_matches_v2_over_2mug_hand_example():
    """20 m slide, μ = 0.7, all wheels locked.

    level:     f = 0.7,                         v = sqrt(2·0.7·9.81·20)    = 16.573 m/s
    5° uphill: f = 0.7 cos5° + sin5° = 0.78450, v = sqrt(2·0.78450·9.81·20) = 17.545 m/s
    5° down:   f = 0.7 cos5° − sin5° = 0.61018, v = sqrt(2·0.61018·9.81·20) = 15.474 m/s
    half braking efficiency, level: f = 0.35,    v = 11.719 m/s
    """
    assert slide_to_stop_speed(20.0, drag_factor(0.7)) == pytest.approx(16.573, abs=1e-3)
    assert slide_to_stop_speed(20.0, drag_factor(0.7, 1.0, 5 * DEG)) == pytest.approx(17.545, abs=1e-3)
    assert slide_to_stop_speed(20.0, drag_factor(0.7, 1.0, -5 * DEG)) == pytest.approx(15.474, abs=1e-3)
    assert slide_to_stop_speed(20.0, drag_factor(0.7, 0.5)) == pytest.approx(11.719, abs=1e-3)
    assert math.isnan(slide_to_stop_speed(10.0, -0.1))


def test_grade_along_travel_direction():
    # a 0.05 rad grade falling towards +X: travelling +X is downhill, −X uphill, ±Y level
    assert grade_along(0.05, 0.0, 0.0) == pytest.approx(-0.05, abs=1e-12)
    assert grade_along(0.05, 0.0, math.pi) == pytest.approx(0.05, abs=1e-12)
    assert grade_along(0.05, 0.0, math.pi / 2) == pytest.approx(0.0, abs=1e-12)


def _right_angle_inputs(**kw) -> ColmInputs:
    args = dict(mass=(1500.0, 1000.0), approach=(0.0, 90 * DEG), departure=(30 * DEG, 45 * DEG),
                speed_after=(10.0, 8.0), sd_approach=(2 * DEG, 2 * DEG))
    args.update(kw)
    return ColmInputs(**args)


def test_first_order_partials_match_the_analytic_derivatives():
    """docs/methods.md §3.3, θ₁ = 0: ∂v₁/∂θ₂ = P_Y/(m₁ sin²θ₂) = 13156.85/1500 = 8.7712 m/s/rad;
    ∂v₂/∂θ₂ = −P_Y cosθ₂/(m₂ sin²θ₂) = 0 at 90°; ∂v₁/∂v₁′ = cosφ₁ − sinφ₁ cotθ₂ = 0.8660;
    ∂v₁/∂φ₁ = −v₁′(sinφ₁ + cosφ₁ cotθ₂) = −5.
    With σ_θ = 2° on both directions: σ_v₁ = 8.7712·0.034907 = 0.30617 m/s (θ₁ does not
    enter v₁ when θ₂ = 90°) and σ_v₂ = |∂v₂/∂θ₁|·σ = (P_X/m₂)·σ = 18.647·0.034907 = 0.65092.
    """
    r = solve_colm(_right_angle_inputs(), n_samples=0)
    prop = r.propagation
    j = {n: i for i, n in enumerate(prop.names)}
    assert prop.jacobian[0, j["theta2"]] == pytest.approx(8.7712, rel=1e-4)
    assert prop.jacobian[1, j["theta2"]] == pytest.approx(0.0, abs=1e-6)
    assert prop.jacobian[0, j["v1_after"]] == pytest.approx(0.8660, abs=1e-4)
    assert prop.jacobian[0, j["phi1"]] == pytest.approx(-5.0, rel=1e-5)
    assert r.speeds[0].sd_first_order == pytest.approx(0.30617, rel=1e-3)
    assert r.speeds[1].sd_first_order == pytest.approx(0.65092, rel=1e-3)
    assert r.speeds[0].window_first_order == pytest.approx((12.4315 - 1.96 * 0.30617, 12.4315 + 1.96 * 0.30617), abs=2e-3)


def test_monte_carlo_agrees_with_first_order_for_small_tolerances():
    inputs = _right_angle_inputs(sd_mass=(40.0, 30.0), sd_departure=(2 * DEG, 2 * DEG), sd_speed_after=(0.4, 0.4))
    r = solve_colm(inputs, n_samples=20000, seed=3)
    for w in r.speeds:
        assert w.mc_sd == pytest.approx(w.sd_first_order, rel=0.05)
        assert w.window_mc[0] < w.nominal < w.window_mc[1]


def test_monte_carlo_is_deterministic_for_a_seed():
    a = solve_colm(_right_angle_inputs(), n_samples=2000, seed=11)
    b = solve_colm(_right_angle_inputs(), n_samples=2000, seed=11)
    c = solve_colm(_right_angle_inputs(), n_samples=2000, seed=12)
    assert [w.window_mc for w in a.speeds] == [w.window_mc for w in b.speeds]
    assert [w.window_mc for w in a.speeds] != [w.window_mc for w in c.speeds]


def test_correlated_inputs_change_the_first_order_sigma():
    base = _right_angle_inputs(sd_approach=(0.0, 0.0), sd_speed_after=(0.5, 0.5), sd_departure=(0.05, 0.0))
    corr = _right_angle_inputs(sd_approach=(0.0, 0.0), sd_speed_after=(0.5, 0.5), sd_departure=(0.05, 0.0),
                               correlations={("v1_after", "phi1"): 0.9 * 0.5 * 0.05})
    s0 = solve_colm(base, n_samples=0).speeds[1].sd_first_order
    s1 = solve_colm(corr, n_samples=0).speeds[1].sd_first_order
    # ∂v₂/∂v₁′ and ∂v₂/∂φ₁ are both positive here, so a positive covariance widens σ_v₂
    assert s1 > s0


def test_slide_inputs_propagate_through_the_drag_factor():
    """Both slides 20 m at μ = 0.7 locked on the level: v′ = 16.573 m/s each."""
    slides = (SlideToStop(20.0, 0.7, sd_distance=0.5, sd_mu=0.05), SlideToStop(20.0, 0.7))
    inputs = ColmInputs(mass=(1500.0, 1000.0), approach=(0.0, 90 * DEG), departure=(30 * DEG, 45 * DEG), slide=slides)
    r = solve_colm(inputs, n_samples=0)
    assert r.speed_after == pytest.approx((16.573, 16.573), abs=1e-3)
    j = r.propagation.names.index("mu1")
    # ∂v₁′/∂μ = v′/(2μ); ∂v₁/∂v₁′ = cos30° at θ₂ = 90°
    assert r.propagation.jacobian[0, j] == pytest.approx(math.cos(30 * DEG) * 16.573 / 1.4, rel=1e-3)
    assert r.speeds[1].sd_first_order > 0


def test_warns_when_approach_directions_are_nearly_collinear():
    ok = solve_colm(_right_angle_inputs(approach=(0.0, 60 * DEG)), n_samples=0)
    assert not any("collinear" in w for w in ok.warnings)
    angle = COLLINEAR_WARNING_ANGLE * 0.6
    bad = solve_colm(_right_angle_inputs(approach=(0.0, angle), departure=(0.05, 0.05)), n_samples=0)
    assert any("collinear" in w for w in bad.warnings)
    # head-on (nearly anti-parallel) is just as ill-conditioned
    head_on = solve_colm(_right_angle_inputs(approach=(0.0, math.pi - angle), departure=(0.05, 0.05)), n_samples=0)
    assert any("collinear" in w for w in head_on.warnings)


def test_warns_when_energy_would_increase():
    # post-impact speeds far above what the momentum allows before
    r = solve_colm(_right_angle_inputs(departure=(100 * DEG, -10 * DEG), speed_after=(20.0, 25.0)), n_samples=0)
    assert any("energy" in w or "negative speed" in w for w in r.warnings)


def test_angular_momentum_residual_hand_example():
    """Vehicle of 1500 kg, I = 2500 kg·m², CG at the origin, impulse point (1, 2) m; its
    velocity changes from (10, 0) to (8, 3) m/s: P = 1500·(−2, 3) = (−3000, 4500) N·s,
    |P| = 5408.33, r × P = 1·4500 − 2·(−3000) = 10500 N·m·s. A yaw-rate change of
    10500/2500 = 4.2 rad/s satisfies angular momentum (residual 0); with 3.2 rad/s the
    lever-arm mismatch is 2500·(3.2 − 4.2)/5408.33 = −0.4622 m.
    """
    args = (1500.0, 2500.0, (0.0, 0.0), (1.0, 2.0), (10.0, 0.0), 0.0, (8.0, 3.0))
    assert angular_momentum_residual(*args, 4.2) == pytest.approx(0.0, abs=1e-12)
    assert angular_momentum_residual(*args, 3.2) == pytest.approx(-0.4622, abs=1e-4)


# --------------------------------------------------------------------------------------
# with the engine: post-impact fits and the case round trip
# --------------------------------------------------------------------------------------

engine = pytest.importorskip("crashrecon._core")


def _run_out_with_a_known_departure():
    """One vehicle alone from (0, 0, 0.4 rad) departing at 11 m/s, course 0.1 rad, yaw rate
    1.2 rad/s, braked: its compiled spec and simulated rest pose."""
    from crashrecon import engine as eng
    from crashrecon.case import parse_case
    from crashrecon.compile import compile_case

    case = parse_case({
        "schema": "crashrecon/1",
        "vehicles": [{"model": "generic-compact", "initial": {"x": 0, "y": 0, "heading": 0.4, "speed": 11.0,
                                                               "course": 0.1, "yaw_rate": 1.2},
                      "inputs": {"brake": 0.7}}],
        "road": {"mu": 0.75},
    })
    spec = compile_case(case)
    return spec, eng.simulate(spec).rest_poses[0]


def test_departure_fit_recovers_a_simulated_departure():
    """Simulate one vehicle alone from a pose with a known departure, then fit the
    departure back from its rest pose: the same speed, course and yaw rate."""
    from crashrecon.colm import departure_fits

    spec, truth = _run_out_with_a_known_departure()
    fits = departure_fits(spec, 0, (0.0, 0.0, 0.4), truth[:2], float(truth[2]), seed=1)
    best = fits[0]
    assert best.within_tolerance
    assert best.speed == pytest.approx(11.0, rel=0.01)
    assert best.course == pytest.approx(0.1, abs=0.01)
    assert best.yaw_rate == pytest.approx(1.2, abs=0.03)
    assert np.all(np.isfinite(best.sd)) and best.sd[0] > 0


def test_colm_from_case_recovers_the_speeds_of_a_single_impact():
    """A synthetic front-to-side case whose only impact is the explicit one: the post-impact
    motion of each vehicle alone is exactly what the full simulation does, so COLM from the
    rest poses must give the true impact speeds (up to the rest-pose rounding)."""
    from crashrecon.case import parse_case
    from crashrecon.colm import colm_from_case
    from crashrecon.reconstruct.synthetic import make_case

    sc = make_case(4)
    assert sc.truth["impacts"] == 1  # the premise of the test
    r = colm_from_case(parse_case(sc.blind_case), n_samples=2000, seed=0)
    for k in (0, 1):
        assert r.speeds[k].nominal == pytest.approx(sc.truth["speeds"][k], rel=0.01)
        lo, hi = r.speeds[k].window
        assert lo < sc.truth["speeds"][k] < hi
    assert r.hypotheses and r.hypotheses[0]["speeds"] == pytest.approx([w.nominal for w in r.speeds])
    assert r.simulations > 0


def test_colm_from_case_by_slide_to_stop(tmp_path):
    from crashrecon.case import parse_case
    from crashrecon.colm import colm_from_case
    from crashrecon.reconstruct.synthetic import make_case

    r = colm_from_case(parse_case(make_case(4).blind_case), post_impact="slide", n_samples=500)
    assert all(math.isfinite(w.nominal) for w in r.speeds)
    assert any("slide to stop" in w for w in r.warnings)


def test_colm_command_with_flags_and_case(tmp_path, capsys):
    import yaml
    from crashrecon.cli import main
    from crashrecon.reconstruct.synthetic import make_case

    with pytest.raises(SystemExit) as exc:
        main(["colm", "--mass", "1500 kg,1000 kg", "--approach", "0 deg,90 deg", "--departure", "30 deg,45 deg",
              "--speed-after", "10,8", "--sd-approach", "0", "--sd-departure", "0", "--sd-mass", "0", "--json"])
    assert exc.value.code in (0, None)
    doc = json.loads(capsys.readouterr().out)
    assert doc["speeds"][0]["nominal"] == pytest.approx(12.4315, abs=1e-4)

    with pytest.raises(SystemExit) as exc:
        main(["colm", "--mass", "1500"])
    assert exc.value.code == 2
    assert "--approach" in capsys.readouterr().err

    path = tmp_path / "case.yaml"
    # SI data to a case file: angles written with their unit (bare angles are refused)
    path.write_text(yaml.safe_dump(with_angle_units(make_case(4).blind_case)), encoding="utf-8")
    with pytest.raises(SystemExit) as exc:
        main(["colm", str(path), "--samples", "500"])
    assert exc.value.code in (0, None)
    assert "impact speeds" in capsys.readouterr().out


# --------------------------------------------------------------------------------------
# the post-impact fit's solver, the angular-momentum consistency test, the Monte Carlo rows
# --------------------------------------------------------------------------------------


def _rosenbrock_like_rows(X):
    """A nonlinear square system with its one root at (1, 2, -0.5): r = (10 (y - x² - 1), 1 - x, z + 0.5)."""
    X = np.atleast_2d(X)
    R = np.column_stack([10.0 * (X[:, 1] - X[:, 0] ** 2 - 1.0), 1.0 - X[:, 0], X[:, 2] + 0.5])
    return np.sum(R**2, axis=1), R


def test_trust_region_solver_finds_the_root_of_a_nonlinear_square_system_within_bounds():
    from crashrecon.colm import rest_pose_least_squares

    lower, upper = [-2.0, -1.0, -3.0], [3.0, 5.0, 3.0]
    out = rest_pose_least_squares(_rosenbrock_like_rows, lower, upper, [-1.5, 4.0, 2.0], max_evals=400)
    assert out.x == pytest.approx([1.0, 2.0, -0.5], abs=1e-6)
    assert out.f < 1e-12 and out.evaluations <= 400


def test_trust_region_solver_stays_in_its_box_and_stops_at_its_budget():
    from crashrecon.colm import rest_pose_least_squares

    calls = []

    def rows(X):
        calls.append(len(np.atleast_2d(X)))
        return _rosenbrock_like_rows(X)

    # the root lies outside the box (x = 1 > 0.5): the best point is on the bound
    out = rest_pose_least_squares(rows, [-2.0, -1.0, -3.0], [0.5, 5.0, 3.0], [-1.5, 4.0, 2.0], max_evals=60)
    assert out.x[0] <= 0.5 + 1e-12 and out.x[0] == pytest.approx(0.5, abs=1e-3)
    assert sum(calls) == out.evaluations <= 60


def test_the_departure_fit_meets_the_rest_pose_with_few_simulations():
    # the square system (rest x, y, heading; speed, course, yaw rate) is solved by least
    # squares from the straight-slide seed: dozens of simulations, not a CMA-ES search's
    # thousand (the global search runs only where the least squares misses)
    from crashrecon.colm import departure_fits

    spec, truth = _run_out_with_a_known_departure()
    fit = departure_fits(spec, 0, (0.0, 0.0, 0.4), truth[:2], float(truth[2]), rotations=[0])[0]
    assert fit.within_tolerance and fit.objective < 1e-8
    assert fit.evaluations < 200


def test_the_true_rotations_of_a_simulated_impact_are_consistent_with_angular_momentum():
    # COLM from the rest poses of a synthetic single-impact case: the chosen combination of
    # rotation hypotheses is within the 95 % region of its lever-arm mismatch, and COLM
    # stopped before fitting every hypothesis
    from crashrecon.case import parse_case
    from crashrecon.colm import LEVER_ARM_CHI2, ROTATION_HYPOTHESES, colm_from_case
    from crashrecon.reconstruct.synthetic import make_case

    r = colm_from_case(parse_case(make_case(4).blind_case), n_samples=500, seed=0)
    best = r.hypotheses[0]
    assert best["lever_arm_distance"] is not None and best["lever_arm_distance"] <= LEVER_ARM_CHI2
    assert len(r.hypotheses) < ROTATION_HYPOTHESES**2


def test_lever_arm_consistency_grows_with_the_mismatch_and_shrinks_with_the_fit_uncertainty():
    from types import SimpleNamespace

    from crashrecon.colm import lever_arm_consistency

    def lever_arms(x):  # a linear stand-in: mismatch = (yaw rate 1, yaw rate 2)
        return [x[2], x[5]], None

    def fits(sd_yaw):
        return [SimpleNamespace(covariance=np.diag([0.1, 0.01, sd_yaw**2]))] * 2

    x = [5.0, 0.1, 0.5, 6.0, 1.0, -0.5]
    d_tight = lever_arm_consistency(lever_arms, x, [0.5, -0.5], fits(0.1))
    d_loose = lever_arm_consistency(lever_arms, x, [0.5, -0.5], fits(1.0))
    assert d_tight == pytest.approx(0.5**2 / 0.01 * 2, rel=1e-6)  # (r/σ)² summed
    assert d_loose == pytest.approx(0.5, rel=1e-6)
    assert lever_arm_consistency(lever_arms, x, [0.0, 0.0], fits(0.1)) == 0.0


def test_monte_carlo_on_all_draws_at_once_gives_the_per_draw_samples():
    from crashrecon.colm import _speeds_from_rows, _speeds_from_vector, _valid_draw, _valid_rows, propagate

    names = ["m1", "m2", "theta1", "theta2", "phi1", "phi2", "d1", "mu1", "nb1", "grade1", "v2_after"]
    values = [1500, 1200, 0.0, 1.9, 0.5, 1.2, 12.0, 0.8, 0.9, 0.01, 6.0]
    cov = np.diag([50, 40, 0.03, 0.03, 0.1, 0.1, 1.0, 0.05, 0.2, 0.01, 2.0]) ** 2  # many draws rejected
    func = _speeds_from_vector(names)
    one = propagate(func, names, values, cov, n_samples=5000, seed=3, valid=_valid_draw(names))
    rows = propagate(func, names, values, cov, n_samples=5000, seed=3, valid=_valid_draw(names),
                     rows=_speeds_from_rows(names), valid_rows=_valid_rows(names))
    assert one.rejected == rows.rejected > 0
    np.testing.assert_allclose(rows.samples, one.samples, rtol=1e-13, atol=0)
