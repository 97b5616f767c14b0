"""Run the RICSAC validation: every table from the data files, one report dict."""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable
from typing import Any

from .data import RicsacTest, default_directory, load_tests
from .impulse_tables import consistency_table, impulse_table, speed_table, study_b_table
from .limits import needle_table, runout_table, speed_profile_table, twin_profile_table
from .posterior import posterior_table
from .settings import DEFAULT, Settings
from .stiffness_table import stiffness_table
from .trajectory import (
    blind_energy_table,
    blind_table,
    fitted_table,
    forward_rule_table,
)

__all__ = ["SCHEMA", "run_ricsac", "tracked_figures"]

SCHEMA = "crashrecon-validation-report/1"

#: CI fails when a tracked blind speed error grows by more than this many percentage points
#: over the committed report (issue 7). The run is deterministic (fixed seeds and starts; the
#: engine's results do not depend on the thread count), so on one platform the figures
#: repeat exactly; 0.5 pp leaves room for floating-point differences between platforms and
#: libraries and is still small against the errors being tracked (0.5 % of a 10 m/s impact
#: speed is 0.05 m/s).
TOLERANCE_PP = 0.5


def _file_digest(test: RicsacTest) -> str:
    directory = default_directory()
    try:
        data = directory.joinpath(test.path).read_bytes()
    except (OSError, AttributeError):
        return ""
    return hashlib.sha256(data).hexdigest()


_ESTIMATED_KEYS = ("wheelbase", "cg_to_front_axle", "track_front", "track_rear", "cg_height", "alpha_max", "rolling_resistance")


def _estimates(tests: list[RicsacTest]) -> list[dict[str, Any]]:
    """The vehicle-database values the scenarios take (the geometry no source gives)."""
    from ..vehicles import load_database

    db = load_database()
    out = []
    for model in sorted({t.vehicle(r).model for t in tests for r in ("v1", "v2")}):
        rec = db.get(model)
        values = {}
        for key in _ESTIMATED_KEYS:
            v = rec.values.get(key)
            if v is not None:
                values[key] = {"value": v.si, "estimated": v.estimated is not None, "note": v.estimated or v.source}
        out.append({"model": model, "name": rec.name, "values": values})
    return out


def tracked_figures(report: dict[str, Any]) -> dict[str, float | None]:
    """The figures CI tracks (lower is better): mean and max |error| of the blind speeds
    (Tables 3b and 4, issue 7), the mean range error of Table 3a, and Table 7's
    posterior-median |error| and share of vehicles outside their 90 % interval."""
    out: dict[str, float | None] = {}
    speeds = report["tables"]["speeds"]["summary"]["engine_error_pct"]
    out["table4_mean_abs_pct"] = speeds["mean_abs"]
    out["table4_max_abs_pct"] = speeds["max_abs"]
    for key, name in (("trajectory_rule", "table3a_rule"), ("trajectory_fitted", "table3a_fitted")):
        tab = report["tables"].get(key) or {}
        summ = None if tab.get("pending") else tab["summary"]["all"]["range_pct"]
        out[f"{name}_mean_abs_range_pct"] = summ["mean_abs"] if summ else None
    blind = report["tables"].get("blind") or {}
    summ = (blind.get("summary") or {}).get("error_pct") if not blind.get("pending") else None
    out["table3b_mean_abs_pct"] = summ["mean_abs"] if summ else None
    out["table3b_max_abs_pct"] = summ["max_abs"] if summ else None
    # Table 7 (issue 18): posterior-median |error| and the share of vehicles whose 90 % interval
    # misses the truth (lower is better, like the others)
    post = report["tables"].get("posterior") or {}
    for level in ("trajectory", "trajectory+energy", "impulse"):
        s = (post.get("summary") or {}).get(level) or {}
        med = s.get("median_error_pct") or {}
        has = bool(s.get("vehicles"))
        key = level.replace("+", "_")
        out[f"table7_{key}_median_mean_abs_pct"] = med.get("mean_abs") if has else None
        out[f"table7_{key}_outside_90_pct"] = 100.0 - s["coverage_90_pct"] if has else None
    return out


def run_ricsac(settings: Settings = DEFAULT, *, tests: list[RicsacTest] | None = None, full: bool = True,
               blind_only: set[int] | None = None, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """All tables. ``full=False`` skips the long optimizer tables (3a fitted, 3b, 3c, 3e, 3f), which
    then read as pending; ``blind_only`` limits 3b to some tests."""
    from .. import engine

    t0 = time.perf_counter()
    tests = load_tests() if tests is None else tests
    say = progress or (lambda _msg: None)
    tables: dict[str, Any] = {}
    say("table 1: data consistency")
    tables["consistency"] = consistency_table(tests)
    say("table 2: impulse step")
    tables["impulse"] = impulse_table(tests, settings)
    say("table 3a: trajectories, one rule")
    tables["trajectory_rule"] = forward_rule_table(tests, settings)
    if full:
        fitted = fitted_table(tests, settings, progress=say)
        tables["trajectory_fitted"] = fitted
        tables["trajectory_fitted_locks"] = fitted_table(tests, settings, progress=say, wheel_locks=True)
        tables["blind"] = blind_table(tests, settings, fitted=fitted, only=blind_only, progress=say)
        tables["speed_profile"] = speed_profile_table(tests, settings, progress=say)
        tables["twin_profile"] = twin_profile_table(tests, settings, fitted, tables["speed_profile"], progress=say)
        tables["needle"] = needle_table(tests, settings, fitted, tables["twin_profile"], progress=say)
        tables["blind_energy"] = blind_energy_table(tests, settings, fitted, tables["consistency"], blind=tables["blind"],
                                                    progress=say)
    else:
        why = "not run: the optimizer tables run with `crashrecon validate ricsac` (or CRASHRECON_VALIDATION_FULL=1)"
        tables["trajectory_fitted"] = {"pending": why}
        tables["blind"] = {"pending": why}
        tables["speed_profile"] = {"pending": why}
        tables["twin_profile"] = {"pending": why}
        tables["needle"] = {"pending": why}
        tables["trajectory_fitted_locks"] = {"pending": why}
        tables["blind_energy"] = {"pending": why}
    say("table 3d: run-out from the measured separation states")
    tables["runout"] = runout_table(tests, settings, tables["trajectory_rule"]["post_impact_rolling_resistance"], progress=say)
    say("table 4: speeds from the separation velocities")
    tables["speeds"] = speed_table(tests, settings)
    say("table 5: study B")
    tables["study_b"] = study_b_table(tests, settings)
    say("table 6: crush stiffness model")
    tables["stiffness"] = stiffness_table(tests, settings)
    say("table 7: posterior blind reconstruction")
    fitted_3a = tables["trajectory_fitted"] if full else None
    tables["posterior"] = posterior_table(tests, settings, fitted_3a, blind=tables["blind"] if full else None,
                                          blind_energy=tables["blind_energy"] if full else None,
                                          consistency=tables["consistency"], speeds=tables["speeds"], progress=say)
    report = {
        "schema": SCHEMA,
        "engine": {"name": "crashrecon", "version": engine.version()},
        "settings": settings.as_dict(),
        "data_files": [{"test": t.number, "file": t.path, "title": t.title, "sha256": _file_digest(t),
                        "in_statistics": t.in_statistics, "statistics_note": t.statistics_why,
                        "speeds": {r: {"value": t.vehicle(r).impact_speed, "chosen": t.vehicle(r).impact_speed_choice,
                                       "why": t.vehicle(r).impact_speed_why} for r in ("v1", "v2")},
                        "models": {r: t.vehicle(r).model for r in ("v1", "v2")},
                        "sources": t.sources()} for t in tests],
        "estimates": _estimates(tests),
        "tables": tables,
    }
    report["tracked"] = tracked_figures(report)
    report["tracking_tolerance_pp"] = TOLERANCE_PP
    say(f"done in {time.perf_counter() - t0:.0f} s")
    return report
