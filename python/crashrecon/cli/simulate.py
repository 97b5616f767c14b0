"""``crashrecon simulate`` and ``crashrecon report``: run a case once and write its result
folder or its HTML report. Registered on the main app by :func:`register`."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Optional

import typer

from ..errors import CaseError, Problem
from . import _common

__all__ = ["SIMULATION_OUTPUTS", "register"]

#: What `simulate` writes into its output folder (an existing folder holding only these is
#: replaced as a whole).
SIMULATION_OUTPUTS = ("result.json", "timeseries.csv", "timeseries.parquet", "scene.png", "animation.html")


def _partner_text(case, partner: Any) -> str:
    if isinstance(partner, dict):
        if "vehicle" in partner:
            i = int(partner["vehicle"])
            return case.vehicle_name(i) if i < len(case.vehicles) else f"V{i + 1}"
        if "obstacle" in partner:
            j = int(partner["obstacle"])
            if j < len(case.obstacles) and case.obstacles[j].name:
                return case.obstacles[j].name
            return f"obstacle {j + 1}"
    return str(partner)


def _print_tables(case, result, evidence: dict[str, Any]) -> None:
    from rich.table import Table

    _fmt, _deg = _common.fmt, _common.deg
    out = _common.stdout_console()
    vt = Table(title=f"{case.name or 'case'}: vehicles", title_justify="left")
    for col in ("vehicle", "rest X (m)", "rest Y (m)", "rest heading (deg)", "path (m)", "at rest", "rest time (s)"):
        vt.add_column(col, justify="right" if col != "vehicle" else "left")
    for i, v in enumerate(result.vehicles):
        x, y, psi = v["rest_pose"]
        vt.add_row(case.vehicle_name(i), _fmt(x), _fmt(y), _deg(psi), _fmt(v.get("path_length")),
                   "yes" if v.get("at_rest") else "NO", _fmt(v.get("rest_time")))
    out.print(vt)
    if result.impacts:
        it = Table(title="impacts", title_justify="left")
        for col in ("#", "t (s)", "bodies", "kind", "Δv (km/h)", "PDOF (deg / clock)", "energy (kJ)", "auto"):
            it.add_column(col, justify="left" if col in ("bodies", "kind") else "right")
        for k, imp in enumerate(result.impacts):
            bodies = imp.get("bodies") or []
            dv = " / ".join(_fmt(b.get("delta_v_magnitude", float("nan")) * 3.6, 1) for b in bodies)
            pdof = " / ".join(f"{_fmt(b.get('pdof_deg'), 0)} ({b.get('pdof_clock', '?')})" for b in bodies)
            who = f"{case.vehicle_name(int(imp['vehicle']))} – {_partner_text(case, imp.get('partner'))}"
            it.add_row(str(k), _fmt(imp.get("time"), 3), who, str(imp.get("kind", "?")), dv, pdof,
                       _fmt((imp.get("energy_dissipated") or 0.0) / 1000.0, 1),
                       "yes" if imp.get("automatic") else "no")
        out.print(it)
    else:
        out.print("no impacts")
    if evidence["items"]:
        out.print(_common.evidence_table(evidence["items"]))
        te = evidence["trajectory_error"]
        if te["delta_T"] is not None:
            out.print(f"trajectory error δ_T = {te['percent']:.1f} % "
                      f"(δ_xy = {_fmt(te['delta_xy'], 3)}, δ_ψ = {_fmt(te['delta_psi'], 3)}; see docs/case-file.md)")
    out.print(f"status: {result.status}, end time {_fmt(result.end_time)} s")


@_common.guarded
def simulate(
    case_path: Path = typer.Argument(..., metavar="CASE", help="Case file (YAML or JSON)."),
    outdir: Optional[Path] = typer.Option(None, "-o", "--output", help="Output directory (default: <case name>-results)."),
    fmt: str = typer.Option("csv", "--format", help="Time-series format: csv or parquet."),
    as_json: bool = typer.Option(False, "--json", help="Print result.json to stdout instead of the tables."),
) -> None:
    """Simulate a case: write result.json, time series, scene.png and animation.html."""
    from ..case import case_hash
    from ..evidence import evaluate_evidence

    from ..output.atomic import atomic_directory, check_replaceable, relocated

    if fmt not in ("csv", "parquet"):
        raise CaseError([Problem("--format", f"must be csv or parquet, got '{fmt}'")])
    case = _common.load_case_file(case_path)
    _common.warn_start_overlaps(case)
    target = outdir if outdir is not None else Path(f"{case_path.stem}-results")
    check_replaceable(target, SIMULATION_OUTPUTS)
    spec, result = _common.run_engine(case)
    evidence = evaluate_evidence(case, result)
    from .. import output

    engine = _common.engine_module()
    # the folder is written as a whole: the previous result or the new one, never a mix
    with atomic_directory(target, SIMULATION_OUTPUTS) as work:
        paths = output.write_simulation_outputs(
            case, spec, result, work, fmt=fmt, evidence=evidence["items"],
            engine_version=_common.engine_version(engine), case_sha256=case_hash(case),
        )
    paths = relocated(paths, work, target)
    if as_json:
        result_path = Path(paths.get("result", target / "result.json"))
        sys.stdout.write(result_path.read_text(encoding="utf-8"))
        return
    _print_tables(case, result, evidence)
    _common.stdout_console().print("written: " + ", ".join(str(p) for p in paths.values()))


@_common.guarded
def report(
    case_path: Path = typer.Argument(..., metavar="CASE", help="Case file (YAML or JSON)."),
    output_path: Optional[Path] = typer.Option(None, "-o", "--output", help="Report file (default: <case name>-report.html)."),
) -> None:
    """Simulate a case and write a single-page HTML report for a reviewer."""
    from ..case import applied_defaults, case_hash
    from ..evidence import evaluate_evidence

    case = _common.load_case_file(case_path)
    spec, result = _common.run_engine(case)
    evidence = evaluate_evidence(case, result)
    from .. import output

    engine = _common.engine_module()
    target = output_path if output_path is not None else Path(f"{case_path.stem}-report.html")
    path = output.write_report(
        case, spec, result, target, evidence=evidence["items"],
        engine_version=_common.engine_version(engine), case_sha256=case_hash(case),
        applied_defaults=applied_defaults(case),
    )
    _common.stdout_console().print(f"written: {path}")


def register(app: typer.Typer) -> None:
    """Add ``simulate`` and ``report`` to ``app``."""
    app.command()(simulate)
    app.command()(report)
