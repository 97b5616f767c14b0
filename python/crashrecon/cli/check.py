"""``crashrecon schema`` and ``crashrecon check``: the case-file schema, and a case checked
without simulating it. Registered on the main app by :func:`register`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from . import _common

__all__ = ["register"]


@_common.guarded
def schema(
    markdown: bool = typer.Option(False, "--markdown", help="Print the field reference (docs/case-file.md) instead."),
) -> None:
    """Print the JSON Schema of case files (schema crashrecon/1)."""
    from ..schema_doc import json_schema, markdown_reference

    if markdown:
        sys.stdout.write(markdown_reference())
    else:
        sys.stdout.write(json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n")


@_common.guarded
def check(
    case_path: Path = typer.Argument(..., metavar="CASE", help="Case file (YAML or JSON)."),
    show_spec: bool = typer.Option(False, "--spec", help="Print the compiled core spec (JSON)."),
    show_case: bool = typer.Option(False, "--normalised", help="Print the normalised case (JSON, SI)."),
) -> None:
    """Validate a case file (schema, units, references; the core's model checks when built)."""
    from ..case import case_hash, case_to_dict
    from ..compile import core_available

    case = _common.load_case_file(case_path)
    _common.warn_start_overlaps(case)
    spec, _ = _common.compile_checked(case)
    if show_spec:
        sys.stdout.write(json.dumps(spec, indent=2) + "\n")
        return
    if show_case:
        sys.stdout.write(json.dumps(case_to_dict(case), indent=2, ensure_ascii=False) + "\n")
        return
    ev = case.evidence
    n_evidence = sum(len(getattr(ev, s)) for s in ("impact_points", "rest", "positions", "tire_marks", "speeds", "delta_v", "energy"))
    checked = "schema and core model checks" if core_available() else "schema checks (core not built: model checks skipped)"
    sys.stdout.write(
        f"ok: {case_path}: {len(case.vehicles)} vehicle(s), {len(case.obstacles)} obstacle(s), "
        f"{len(case.impacts)} explicit impact(s), {n_evidence} evidence item(s), "
        f"{len(case.free)} free parameter(s); {checked}\n"
        f"sha256 {case_hash(case)}\n"
    )


def register(app: typer.Typer) -> None:
    """Add ``schema`` and ``check`` to ``app``."""
    app.command()(schema)
    app.command()(check)
