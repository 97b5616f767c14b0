"""RICSAC validation in CI: the accuracy may only get better.

Runs ``crashrecon validate ricsac --quick --check docs/validation/ricsac.json`` (Tables 1,
2, 3a rule, 4, 5, 7 at the impulse level; about half a minute) and fails if a tracked blind speed error is more than
``TOLERANCE_PP`` worse than in the committed report (issue 7). The optimizer tables (3a
fitted, 3b blind, 3c speed profile, 3e blind with crush energy, 3f twin profile; about 12 minutes) run with ``CRASHRECON_VALIDATION_FULL=1``, which
``scripts/test.sh`` (CI) sets.

Tolerance: the run is deterministic (same inputs and seeds → the same numbers on one
platform); 0.5 percentage points covers floating-point differences between platforms and
is small against the errors themselves (see ``validation/run.py``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from crashrecon.cli import app
from crashrecon.validation.run import TOLERANCE_PP, run_ricsac
from crashrecon.validation.tracking import regressions
from typer.testing import CliRunner

COMMITTED = Path(__file__).resolve().parents[2] / "docs" / "validation" / "ricsac.json"
FULL = os.environ.get("CRASHRECON_VALIDATION_FULL") == "1"


def _committed():
    if not COMMITTED.exists():
        pytest.skip("docs/validation/ricsac.json not generated yet")
    return json.loads(COMMITTED.read_text(encoding="utf-8"))


def test_quick_validation_does_not_regress(tmp_path):
    committed = _committed()
    result = CliRunner().invoke(app, ["validate", "ricsac", "--quick", "-o", str(tmp_path), "--check", str(COMMITTED)])
    assert result.exit_code == 0, result.output
    rep = json.loads((tmp_path / "ricsac.json").read_text(encoding="utf-8"))
    md = (tmp_path / "ricsac.md").read_text(encoding="utf-8")
    for heading in ("## Table 1", "## Table 2", "## Table 3", "### 3d", "## Table 4", "## Table 5", "## Table 7"):
        assert heading in md
    # Table 7's impulse level runs in the quick run too: one posterior per moving vehicle with
    # separation velocities, its interval the one Table 4 shows; the figure marks each truth
    post = rep["tables"]["posterior"]
    impulse = [r for r in post["rows"] if r["level"] == "impulse"]
    assert {(r["test"], r["vehicle"]) for r in impulse} == {(r["test"], r["vehicle"]) for r in rep["tables"]["speeds"]["rows"]}
    assert all(r["interval_90"][0] <= r["interval_50"][0] <= r["median"] <= r["interval_50"][1] <= r["interval_90"][1]
               for r in impulse)
    assert post["trajectory_pending"] and (tmp_path / "ricsac_posterior.png").stat().st_size > 10_000
    assert '"_samples"' not in json.dumps(rep)  # the posterior samples feed the figure only
    # the quick tables are the committed ones (same data files, same engine)
    for key in ("table4_mean_abs_pct", "table4_max_abs_pct", "table3a_rule_mean_abs_range_pct"):
        assert rep["tracked"][key] <= committed["tracked"][key] + TOLERANCE_PP


def test_data_files_in_report_are_the_committed_ones():
    committed = _committed()
    rep_files = {d["test"]: d["sha256"] for d in committed["data_files"]}
    from crashrecon.validation.data import load_tests
    from crashrecon.validation.run import _file_digest

    now = {t.number: _file_digest(t) for t in load_tests()}
    assert now == rep_files, "a data file changed: regenerate docs/validation with `crashrecon validate ricsac`"


@pytest.mark.skipif(not FULL, reason="optimizer tables: set CRASHRECON_VALIDATION_FULL=1 (minutes)")
def test_full_validation_does_not_regress():
    committed = _committed()
    rep = run_ricsac(full=True)
    assert regressions(rep["tracked"], committed["tracked"], TOLERANCE_PP) == []
    # 3a fitted with the damaged wheels' lock-ups: both vehicles of the four trajectory tests
    assert len(rep["tables"]["trajectory_fitted_locks"]["rows"]) == 8
    # Table 3c: one speed profile per trajectory test, each with a fit at the measured speeds
    profiles = rep["tables"]["speed_profile"]["tests"]
    assert sorted(p["test"] for p in profiles) == [2, 3, 6, 10]
    assert all(any(abs(q["k"] - 1.0) < 1e-9 for q in p["points"]) for p in profiles)
    # Table 3e: the blind speeds of the trajectory tests, each fit with its crush-energy evidence
    energy = rep["tables"]["blind_energy"]
    assert {(r["test"], r["vehicle"]) for r in energy["rows"]} == {(r["test"], r["vehicle"]) for r in rep["tables"]["blind"]["rows"]}
    assert all(r["crush_energy_tolerance"] > 0 and r["impact_energy"] > 0 for r in energy["rows"])
    # Table 3f: the twin profile of every trajectory test; where the objective is smooth (RICSAC 3
    # and 6: one or two impulses) the search recovers the twin's exact fit at the measured speeds
    # Table 7: every moving vehicle of the trajectory tests has a trajectory-level posterior, and
    # the synthetic twins of both levels were sampled with the same settings
    post = rep["tables"]["posterior"]
    traj = {(r["test"], r["vehicle"]) for r in post["rows"] if r["level"] == "trajectory"}
    assert traj == {(r["test"], r["vehicle"]) for r in rep["tables"]["blind"]["rows"]}
    assert {r["level"] for r in post["twins"]["rows"]} == {"trajectory", "impulse"}
    twins = {r["test"]: r for r in rep["tables"]["twin_profile"]["tests"]}
    assert sorted(twins) == [2, 3, 6, 10]
    for n in (3, 6):
        assert twins[n]["delta_T_at_one"] < 0.005, (n, twins[n]["delta_T_at_one"])
        assert not twins[n]["search_missed"]


def test_twin_evidence_is_reproduced_by_the_parameters_it_was_made_from():
    """Table 3f's twin: the simulation at the 3a (fitted) parameters meets its own evidence
    exactly (δ_T = 0), and a changed parameter does not (the twin carries information)."""
    import copy
    import math

    from crashrecon import engine
    from crashrecon.reconstruct.objective import set_spec_path
    from crashrecon.validation.data import load_tests
    from crashrecon.validation.limits import twin_evidence
    from crashrecon.validation.scenario import trajectory_layout
    from crashrecon.validation.settings import DEFAULT
    from crashrecon.validation.trajectory import _base_spec

    committed = _committed()
    tests = {t.number: t for t in load_tests()}
    for n in (3, 10):  # a free rest only; a free rest and a position passed (RICSAC 10's Torino)
        t = tests[n]
        values = committed["tables"]["trajectory_fitted"]["fits"][str(n)]["values"]
        twin = twin_evidence(t, DEFAULT, values)
        assert twin["impacts"]["count"] >= 1
        f = DEFAULT.forward
        spec = _base_spec(t, trajectory_layout(t), DEFAULT, restitution=f.restitution, friction=f.friction,
                          drag=(0.05, 0.05), record=True)
        for path, v in values.items():
            set_spec_path(spec, path, v)
        misfits = []
        for change in (0.0, 0.02):
            s = copy.deepcopy(spec)
            s["vehicles"][0]["rolling_resistance"] += change
            result = engine.simulate(s)
            rests = [(i["vehicle"], i["position"], i["heading"]) for i in twin["rest"]]
            misfit = max(max(math.dist(result.rest_poses[k][:2], p), abs(result.rest_poses[k][2] - h)) for k, p, h in rests)
            misfits.append(misfit)
        assert misfits[0] < 1e-9, (n, misfits)
        assert misfits[1] > 0.05, (n, misfits)
        if n == 10:
            assert len(twin["positions"]) == 1 and twin["positions"][0]["vehicle"] == 1
