"""``crashrecon validate …``: regenerate the published validation reports.

``crashrecon validate iihs [-o DIR]`` writes ``DIR/iihs.md`` and ``DIR/iihs.json`` (Brach's
worked sideswipe as a golden test, blind automatic contact on the IIHS barrier tests).
``crashrecon validate ricsac [-o DIR] [--quick] [--check FILE]`` runs every RICSAC data file
through the engine and writes ``DIR/ricsac.md`` and ``DIR/ricsac.json`` (default
``docs/validation``). ``--check`` compares the tracked blind-speed errors with a committed
``ricsac.json`` and exits with code 3 when one got worse by more than the tolerance.
Registered on the main command by :func:`register`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from . import _common

__all__ = ["EXIT_REGRESSION", "register"]

#: Exit code when ``--check`` finds a tracked figure worse than committed.
EXIT_REGRESSION = 3

#: What `validate ricsac` writes into its output folder (replaced as a whole).
VALIDATION_OUTPUTS = ("ricsac.json", "ricsac.md", "ricsac_posterior.png")


def _say(message: str) -> None:
    sys.stderr.write(f"validate: {message}\n")
    sys.stderr.flush()


def _ricsac(outdir: Path, quick: bool, check: Path | None) -> None:
    from ..validation.report import write_report
    from ..validation.run import TOLERANCE_PP, run_ricsac
    from ..validation.tracking import committed_report, regressions

    from ..output.atomic import atomic_directory, check_replaceable, relocated

    committed = committed_report(check) if check is not None else None
    check_replaceable(outdir, VALIDATION_OUTPUTS)
    report = run_ricsac(full=not quick, progress=_say)
    with atomic_directory(outdir, VALIDATION_OUTPUTS) as work:
        paths = write_report(report, work)
    paths = relocated(paths, work, outdir)
    sys.stdout.write("written: " + ", ".join(str(p) for p in paths.values()) + "\n")
    for key, value in report["tracked"].items():
        sys.stdout.write(f"  {key}: {'–' if value is None else f'{value:.2f} %'}\n")
    if committed is not None:
        bad = regressions(report["tracked"], committed.get("tracked", {}), TOLERANCE_PP)
        if bad:
            for line in bad:
                sys.stderr.write(f"regression: {line}\n")
            raise typer.Exit(EXIT_REGRESSION)
        sys.stdout.write(f"no tracked figure is worse than {check} (tolerance {TOLERANCE_PP} pp)\n")


def _iihs(outdir: Path) -> None:
    from ..validation.iihs import run_iihs, write_iihs_report

    report = run_iihs(progress=_say)
    paths = write_iihs_report(report, outdir)
    sys.stdout.write("written: " + ", ".join(str(p) for p in paths.values()) + "\n")
    sys.stdout.write(f"  golden sideswipe: max |error| {report['golden']['max_abs_error_pct']:.2f} %\n")
    sys.stdout.write(f"  yaw sign right: {report['yaw_sign_right']} of {report['tests_counted']}\n")
    for key, stat in report["statistics"].items():
        sys.stdout.write(f"  {key}: mean |error| {stat['mean_abs_error_pct']:.1f} %, max {stat['max_abs_error_pct']:.1f} %\n")


def register(app: typer.Typer) -> None:
    """Add the ``validate`` command group to the main ``crashrecon`` app."""
    validate_app = typer.Typer(help="Validation against published staged collisions.", no_args_is_help=True)

    @validate_app.command("ricsac")
    def ricsac(
        outdir: Path = typer.Option(Path("docs/validation"), "-o", "--output", help="Output directory for ricsac.md and ricsac.json."),
        quick: bool = typer.Option(False, "--quick", help="Skip the optimizer tables (3a fitted, 3b blind, 3c speed profile, 3e): about a minute of CPU instead of about 12 minutes on 2 cores."),
        check: Path | None = typer.Option(None, "--check", help="Committed ricsac.json: exit 3 if a tracked error got worse."),
    ) -> None:
        """Run the RICSAC validation tables (docs/validation/ricsac.md)."""
        _common.guarded(_ricsac)(outdir, quick, check)

    @validate_app.command("iihs")
    def iihs(
        outdir: Path = typer.Option(Path("docs/validation"), "-o", "--output", help="Output directory for iihs.md and iihs.json."),
    ) -> None:
        """Run the IIHS small-overlap validation (docs/validation/iihs.md): Brach's worked sideswipe and the blind barrier tests."""
        _common.guarded(_iihs)(outdir)

    app.add_typer(validate_app, name="validate")
