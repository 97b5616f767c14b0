"""RICSAC validation in CI: the accuracy may only get better.

Runs ``crashrecon validate ricsac --quick --check docs/validation/ricsac.json`` (Tables 1,
2, 3a rule, 4, 5; a few seconds) and fails if a tracked blind speed error is more than
``TOLERANCE_PP`` worse than in the committed report (issue 7). The optimizer tables (3a
fitted, 3b blind, 3c speed profile, 3e blind with crush energy; about 10 minutes) run with ``CRASHRECON_VALIDATION_FULL=1``, which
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
    for heading in ("## Table 1", "## Table 2", "## Table 3", "### 3d", "## Table 4", "## Table 5"):
        assert heading in md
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
