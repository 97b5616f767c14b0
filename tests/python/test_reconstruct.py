"""Reconstruction: objective, optimizer, outputs, plausibility, CLI (crashrecon.reconstruct)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("crashrecon._core")

from crashrecon import engine
from crashrecon.case import load_case, parse_case
from crashrecon.compile import compile_case
from crashrecon.evidence import compare_evidence
from crashrecon.reconstruct import reconstruct, resolve_free
from crashrecon.reconstruct.objective import Objective
from crashrecon.optimize import minimize, race
from crashrecon.reconstruct.synthetic import make_case, overlap_centroid

MU_ROAD = 0.8


def _skid_case(speed_bounds=(5.0, 30.0), rest_x: float | None = None) -> dict:
    """One car, all wheels locked from t = 0, straight along +X on a level road."""
    return {
        "schema": "crashrecon/1",
        "vehicles": [{"model": "generic-compact", "initial": {"x": 0, "y": 0, "heading": 0, "speed": 12.0},
                      "inputs": {"brake": 1.0}}],
        "road": {"mu": MU_ROAD},
        "evidence": {"rest": [{"vehicle": 0, "position": [rest_x if rest_x is not None else 20.0, 0.0],
                               "heading": 0.0}]},
        "free": [{"path": "vehicles[0].initial.speed", "bounds": list(speed_bounds)}],
    }


# --------------------------------------------------------------------------------------
# optimizer
# --------------------------------------------------------------------------------------


def test_minimize_finds_a_bounded_quadratic_minimum_and_is_deterministic():
    def f(X):
        return np.sum((X - np.array([0.3, 2.0, -1.0])) ** 2, axis=1)

    lo, hi = np.full(3, -5.0), np.full(3, 5.0)
    a = minimize(f, lo, hi, np.zeros(3), seed=4, target=1e-10, max_evals=1500)
    b = minimize(f, lo, hi, np.zeros(3), seed=4, target=1e-10, max_evals=1500)
    assert a.f <= 1e-8
    assert np.allclose(a.x, [0.3, 2.0, -1.0], atol=1e-3)
    assert np.array_equal(a.x, b.x) and a.evaluations == b.evaluations
    assert a.trace[-1].best == pytest.approx(a.f)


def test_searches_on_threads_give_the_same_results_as_alone():
    """Searches running at once in one process (Dask's threaded workers, the web server, a
    pool over tests) must not change each other's results. cma's own seeding draws from
    numpy's global generator, which two such searches would share; each CMA-ES run has a
    private generator instead (``optimize._cma_run``)."""
    import time
    from concurrent.futures import ThreadPoolExecutor

    def f(X):
        time.sleep(0.002)  # lets the other search run between this one's draws
        return np.sum((X - np.array([0.3, 2.0, -1.0])) ** 2, axis=1) + np.sin(5 * X[:, 0]) ** 2

    def search(seed):
        return minimize(f, np.full(3, -5.0), np.full(3, 5.0), np.zeros(3), seed=seed, max_evals=400,
                        restarts=1, polish_evals=0)

    def racing(seed):
        starts = [np.array([3.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), np.array([-2.0, 0.0, 0.0])]
        return race(f, np.full(3, -5.0), np.full(3, 5.0), starts, [1, 2], seed=seed, budget=240)

    with ThreadPoolExecutor(2) as pool:
        together = list(pool.map(search, (4, 7)))
        raced = list(pool.map(racing, (4, 7)))
    alone = [search(4), search(7)]
    for a, b in zip(together, alone):
        assert np.array_equal(a.x, b.x) and a.f == b.f and a.evaluations == b.evaluations
    for a, b in zip(raced, [racing(4), racing(7)]):
        assert a.winner == b.winner and all(np.array_equal(x, y) for x, y in zip(a.x, b.x))


def test_minimize_restarts_escape_a_local_minimum():
    # two basins: a shallow one at x = −2 (the start) and the global one at x = +3
    def f(X):
        x = X[:, 0]
        return np.minimum((x + 2.0) ** 2 + 1.0, 2.0 * (x - 3.0) ** 2) + X[:, 1] ** 2

    res = minimize(f, np.array([-5.0, -1.0]), np.array([5.0, 1.0]), np.array([-2.0, 0.5]),
                   stds=np.array([0.02, 0.1]), seed=1, restarts=4, target=1e-8, max_evals=4000)
    assert res.x[0] == pytest.approx(3.0, abs=1e-3)
    assert len(res.runs) >= 2


def test_race_keeps_the_start_in_the_right_basin():
    def f(X):
        return (X[:, 0] - 1.0) ** 2 + (X[:, 1] - 0.5) ** 2

    starts = [np.array([3.0, 0.0]), np.array([1.0, 0.0]), np.array([-2.0, 0.0])]
    r = race(f, np.array([-4.0, -1.0]), np.array([4.0, 1.0]), starts, [1], seed=0, budget=300)
    assert r.winner == 1
    assert r.x[1][0] == 1.0  # held coordinate unchanged
    assert r.x[1][1] == pytest.approx(0.5, abs=1e-3)


# --------------------------------------------------------------------------------------
# objective
# --------------------------------------------------------------------------------------


def _fast_path_equals_slow_path(case, seed):
    """Evaluate 6 random points by engine.batch and by per-sample simulation; assert they
    agree and return (fast objective, points, fast evaluation)."""
    spec = compile_case(case)
    params = resolve_free(case, spec)
    fast = Objective(case, spec, params, threads=1)
    assert fast.fast
    slow = Objective(case, spec, params, threads=1)
    slow.fast = False
    rng = np.random.default_rng(seed)
    lo = np.array([p.lower for p in params])
    hi = np.array([p.upper for p in params])
    X = lo + rng.random((6, len(params))) * (hi - lo)
    a, b = fast.evaluate(X), slow.evaluate(X)
    assert np.allclose(a["J"], b["J"], rtol=1e-12, atol=1e-15)
    assert np.allclose(a["max_normalised"], b["max_normalised"], rtol=1e-12)
    return fast, X, a


def test_objective_batch_path_equals_the_evidence_comparison():
    """The vectorised rest-pose objective (engine.batch) and the per-simulation one built on
    compare_evidence give the same J."""
    fast, X, a = _fast_path_equals_slow_path(parse_case(make_case(4).blind_case), seed=0)
    # J = δ_T² with rest-pose evidence only
    assert np.allclose(a["J"], a["delta_T"] ** 2)


def test_objective_batch_path_with_impact_energy_equals_the_evidence_comparison():
    """Energy evidence of a whole impact is answered by the batch summaries' dissipated
    energy: the fast path and the per-simulation path agree, and the energy term weighs
    (its residual / tolerance) × c."""
    sc = make_case(4)
    truth = engine.simulate(compile_case(parse_case(sc.truth_case)))
    data = sc.blind_case
    e_true = truth.impacts[0]["energy_dissipated"]
    assert e_true > 0
    data["evidence"]["energy"] = [{"impact": 0, "energy": e_true, "tolerance": 0.2 * e_true, "label": "crush"}]
    case = parse_case(data)
    fast, X, a = _fast_path_equals_slow_path(case, seed=1)
    assert len(fast.energy_items) == 1
    # with one energy term among the pose terms J exceeds δ_T²·(poses)/(terms) by that term
    n_pose = sum(1 + (e.heading is not None) for e in case.evidence.rest)
    energy = [engine.simulate(fast.spec_at(x)).impacts[0]["energy_dissipated"] for x in X]
    term = (fast.c * (np.array(energy) - e_true) / (0.2 * e_true)) ** 2
    assert np.allclose(a["J"] * (n_pose + 1), a["delta_T"] ** 2 * n_pose + term, rtol=1e-9)
    # one vehicle's share needs the impact records: the simulation path
    data["evidence"]["energy"][0]["vehicle"] = 1
    one = parse_case(data)
    assert not Objective(one, compile_case(one), resolve_free(one, compile_case(one))).fast


def test_objective_is_zero_at_the_truth_of_an_exact_case():
    case = parse_case(_skid_case())
    spec = compile_case(case)
    # the rest position of a 14 m/s locked skid, taken from the engine
    spec["vehicles"][0]["initial"]["speed"] = 14.0
    rest = engine.simulate(spec).rest_poses[0]
    exact = parse_case(_skid_case(rest_x=float(rest[0])))
    obj = Objective(exact, compile_case(exact), resolve_free(exact, compile_case(exact)))
    assert obj(np.array([[14.0]]))[0] == pytest.approx(0.0, abs=1e-20)
    assert obj(np.array([[15.0]]))[0] > 1e-4


# --------------------------------------------------------------------------------------
# reconstruct
# --------------------------------------------------------------------------------------


def test_reconstruct_locked_skid_recovers_v_from_v2_over_2mug():
    """A locked skid of 20 m at μ = 0.8 needs v = sqrt(2·0.8·9.81·20) = 17.72 m/s by the
    hand formula; the engine's rolling resistance and load transfer move the reconstructed
    value by less than 3 %, and the rest position is met within 1 cm."""
    fit = reconstruct(parse_case(_skid_case(rest_x=20.0)), seed=0, max_evals=300)
    v = fit.values["vehicles[0].initial.speed"]
    assert v == pytest.approx(math.sqrt(2 * MU_ROAD * 9.81 * 20.0), rel=0.03)
    item = fit.evidence["items"][0]
    assert item["residual"]["distance"] < 0.01
    assert fit.colm is None  # one vehicle: no momentum seed


def test_reconstruct_is_deterministic_for_a_seed_and_any_thread_count():
    case = parse_case(make_case(2).blind_case)
    a = reconstruct(case, seed=5, max_evals=250, restarts=0, polish_evals=30, threads=1)
    b = reconstruct(case, seed=5, max_evals=250, restarts=0, polish_evals=30, threads=2)
    assert np.array_equal(a.x, b.x)
    assert a.objective == b.objective and a.optimizer.evaluations == b.optimizer.evaluations


def test_reconstruct_uses_every_evidence_kind_on_the_simulation_path(tmp_path):
    """Speeds at the impact, Δv and a point of impact need impact records: the objective runs
    engine.simulate per sample; every item gets a residual."""
    sc = make_case(4)
    truth = engine.simulate(compile_case(parse_case(sc.truth_case)))
    data = sc.blind_case
    bodies = truth.impacts[0]["bodies"]
    data["evidence"]["speeds"] = [{"vehicle": 0, "impact": 0, "speed": sc.truth["speeds"][0], "tolerance": 0.5}]
    data["evidence"]["delta_v"] = [{"vehicle": 1, "impact": 0, "delta_v": bodies[1]["delta_v_magnitude"], "tolerance": 0.5}]
    data["evidence"]["impact_points"] = [{"impact": 0, "position": truth.impacts[0]["point"], "tolerance": 0.5}]
    case = parse_case(data)
    fit = reconstruct(case, seed=0, max_evals=200, restarts=0, polish_evals=20)
    sections = {i["section"] for i in fit.evidence["items"]}
    assert sections == {"rest", "speeds", "delta_v", "impact_points"}
    assert all(i["normalised_error"] is not None for i in fit.evidence["items"])
    assert not Objective(case, compile_case(case), fit.parameters).fast


def test_objective_of_is_the_objective_the_fit_minimised():
    case = parse_case(make_case(2).blind_case)
    fit = reconstruct(case, seed=3, max_evals=150, restarts=0, polish_evals=20)
    from crashrecon.reconstruct import objective_of

    obj = objective_of(case)
    assert [p.path for p in obj.params] == [p.path for p in fit.parameters]
    assert obj.evaluate(fit.x[None, :])["J"][0] == pytest.approx(fit.objective, rel=1e-12)


def test_reconstruct_writes_its_outputs(tmp_path):
    fit = reconstruct(parse_case(make_case(2).blind_case), seed=0, max_evals=150, restarts=0, polish_evals=20)
    paths = fit.write(tmp_path / "out")
    assert set(paths) == {"convergence", "scene", "fitted_case", "result"}
    for role in ("convergence", "scene"):
        assert paths[role].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    doc = json.loads(paths["result"].read_text(encoding="utf-8"))
    assert doc["schema"] == "crashrecon-reconstruction/1"
    assert [p["path"] for p in doc["parameters"]][:2] == ["vehicles[0].initial.speed", "vehicles[1].initial.speed"]
    assert doc["search"]["evaluations"] == fit.optimizer.evaluations
    assert doc["colm"]["speeds"][0]["window"][0] < doc["colm"]["speeds"][0]["window"][1]
    # the fitted case is a valid case that reproduces the fit
    import yaml

    # read as a file: its angles carry their unit (a case file refuses bare angles)
    refit = load_case(paths["fitted_case"])
    again = engine.simulate(compile_case(refit))
    assert np.allclose(again.rest_poses, fit.result.rest_poses)


def test_reconstruct_accepts_a_bare_spec():
    sc = make_case(2)
    case = parse_case(sc.blind_case)
    spec = compile_case(case)
    evidence = case.evidence.model_dump()
    free = [{"path": "vehicles[0].initial.speed", "bounds": [3.0, 40.0]},
            {"path": "vehicles[1].initial.speed", "bounds": [3.0, 40.0]}]
    spec["impacts"][0].update(restitution=sc.truth["restitution"], friction=sc.truth["friction"],
                              point=sc.truth["point"], plane_angle=sc.truth["plane_angle"])
    fit = reconstruct(spec, evidence=evidence, free=free, seed=0, max_evals=400)
    assert not fit.is_case and fit.fitted_case() is None
    for k in (0, 1):
        assert fit.x[k] == pytest.approx(sc.truth["speeds"][k], rel=0.01)


def test_free_parameters_the_batch_cannot_set_are_reported():
    from crashrecon.errors import CaseError

    data = _skid_case()
    data["road"]["grade"] = {"slope": 0.02, "downhill_direction": 0.0}
    data["free"].append({"path": "road.grade.slope", "bounds": [0.0, 0.05]})
    with pytest.raises(CaseError, match="free\\[1\\].path"):
        reconstruct(parse_case(data), max_evals=20)


def test_round_trip_three_synthetic_cases():
    """A small version of benchmarks/roundtrip.py (cases 1–3, library defaults): blind
    reconstructions recover both impact speeds within 3 % (the issue's criterion: ≥ 90 % of
    cases within 3 %, none worse than 10 %)."""
    from crashrecon.reconstruct.synthetic import run_roundtrip

    errors = [run_roundtrip(s, seed=0)["speed_error_percent"] for s in (1, 2, 3)]
    assert max(abs(e) for row in errors for e in row) <= 10.0
    assert all(max(abs(e) for e in row) <= 3.0 for row in errors), errors


# --------------------------------------------------------------------------------------
# plausibility and geometry
# --------------------------------------------------------------------------------------


def test_plausibility_flags_bounds_ranges_and_a_stray_impulse_point():
    from crashrecon.plausibility import check_plausibility
    from crashrecon.reconstruct.objective import FreeParameter

    sc = make_case(2)
    case = parse_case(sc.blind_case)
    spec = compile_case(case)
    spec["impacts"][0]["point"] = [40.0, 40.0]  # far outside both vehicles
    result = engine.simulate(spec)
    params = [FreeParameter("impacts[0].restitution", ["impacts[0].restitution"], 0.0, 0.6, 0.1),
              FreeParameter("impacts[0].friction", ["impacts[0].friction"], 0.05, 1.2, 0.5)]
    found = check_plausibility(case, spec, result, params, [0.55, 1.2], compare_evidence(case, result))
    codes = {f["code"] for f in found}
    assert "outside_typical_range" in codes  # ε = 0.55 > 0.4
    assert "at_bound" in codes  # μ = 1.2 at its upper bound
    assert "impulse_point_outside" in codes or "no_impulse" in codes
    assert "evidence_outside_tolerance" in codes


def test_overlap_centroid_of_two_unit_squares():
    """Two unit squares offset by 0.5 m in x overlap in a 0.5 × 1 rectangle centred at
    (0.25, 0) when both are centred at the origin and (0.5, 0)."""
    sq = np.array([[0.5, -0.5], [0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5]])
    c, area = overlap_centroid(sq, (0.0, 0.0, 0.0), sq, (0.5, 0.0, 0.0))
    assert area == pytest.approx(0.5)
    assert c == pytest.approx([0.25, 0.0])


# --------------------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------------------


def test_reconstruct_command(tmp_path, capsys):
    import yaml
    from crashrecon.cli import main

    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(_skid_case()), encoding="utf-8")
    out = tmp_path / "fit"
    with pytest.raises(SystemExit) as exc:
        main(["reconstruct", str(path), "-o", str(out), "--max-evals", "100", "--quiet"])
    assert exc.value.code in (0, None)
    text = capsys.readouterr().out
    assert "best fit" in text and "evidence" in text
    assert (out / "reconstruction.json").exists() and (out / "convergence.png").exists()

    with pytest.raises(SystemExit) as exc:
        main(["reconstruct", str(path), "--polish", "simplex"])
    assert exc.value.code == 2


def test_reconstruct_with_posterior_writes_the_court_section_with_the_best_fit_inside_the_posterior(tmp_path, capsys):
    import csv
    import json

    from crashrecon.cli import main

    case = Path(__file__).resolve().parents[2] / "examples" / "tbone-90deg-auto.yaml"
    out = tmp_path / "fit"
    with pytest.raises(SystemExit) as exc:
        main(["reconstruct", str(case), "-o", str(out), "--max-evals", "200", "--posterior", "120", "--quiet"])
    assert exc.value.code in (0, None)
    text = " ".join(capsys.readouterr().out.split())
    assert "with 90 % probability between" in text
    post = out / "posterior"
    for name in ("court_section.md", "court_section.html", "posterior_speeds.png", "uncertainty.json"):
        assert (post / name).exists(), name
    assert "with 90 % probability between" in (post / "court_section.md").read_text(encoding="utf-8")
    # the best fit is a point of high likelihood: it lies inside the posterior sample's range
    fit = json.loads((out / "reconstruction.json").read_text(encoding="utf-8"))
    with (post / "posterior_samples.csv").open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    best = {p["path"]: p["value"] for p in fit["parameters"] if p["path"].endswith("initial.speed")}
    assert len(best) == 2
    for path, value in best.items():
        (column,) = [k for k in rows[0] if k.startswith(path)]
        v = [float(r[column]) for r in rows]
        assert min(v) < value < max(v), (path, value, min(v), max(v))
