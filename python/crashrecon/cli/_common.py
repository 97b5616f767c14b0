"""What every ``crashrecon`` command shares: error reporting and exit codes, the consoles,
loading and simulating a case, number formatting.

Exit codes: 0 success; 2 a user error (invalid case, unit, unknown vehicle, file not found,
a model the core rejects, an output that cannot be written) — reported on stderr, no
traceback, nothing written; 130 interrupted (Ctrl-C); 1 an internal error (a bug: set
``CRASHRECON_DEBUG=1`` to see the traceback).

The command modules use these through the module (``_common.run_engine(case)``), so a test
can stand in for one of them in one place. This module imports no command module.
"""

from __future__ import annotations

import functools
import math
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from ..errors import CaseError, CrashreconError, Problem

if TYPE_CHECKING:
    from rich.console import Console
    from rich.table import Table

EXIT_USER_ERROR = 2
EXIT_INTERRUPTED = 130
EXIT_INTERNAL = 1

#: Set once a command has said it was interrupted (typer turns a Ctrl-C it catches itself,
#: before a command runs, into a silent exit 130).
INTERRUPT_REPORTED: list[bool] = []


def stdout_console() -> Console:
    # rich is imported where a command prints with it: `--help` and `check` never do
    from rich.console import Console

    console = Console(highlight=False, soft_wrap=False)
    if not console.is_terminal and "COLUMNS" not in os.environ:
        # piped output (logs, CI): wide enough that ids and paths are not wrapped
        console = Console(highlight=False, soft_wrap=False, width=140)
    return console


def stderr_console() -> Console:
    from rich.console import Console

    return Console(stderr=True, highlight=False, soft_wrap=True)


def say_error(text: str) -> None:
    # plain write: rich markup must not interpret brackets in paths like vehicles[1]
    # and surrogates (text that is not text) must not turn an error into a crash
    sys.stderr.write(f"error: {text}\n".encode("utf-8", "backslashreplace").decode("utf-8"))
    sys.stderr.flush()


def guarded(fn):
    """Turn user errors into a message and exit code 2, Ctrl-C into 130."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except typer.Exit:
            raise
        except CrashreconError as exc:
            say_error(str(exc))
            raise typer.Exit(EXIT_USER_ERROR) from None
        except KeyboardInterrupt:
            say_error("interrupted; no output file was left half-written")
            INTERRUPT_REPORTED.append(True)
            raise typer.Exit(EXIT_INTERRUPTED) from None
        except OSError as exc:
            where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
            say_error(f"cannot write or read{where}: {exc.strerror or exc}")
            raise typer.Exit(EXIT_USER_ERROR) from None
        except Exception as exc:  # a bug: say so briefly, unless debugging
            if os.environ.get("CRASHRECON_DEBUG"):
                raise
            say_error(f"internal error ({type(exc).__name__}: {exc}); set CRASHRECON_DEBUG=1 for the traceback")
            raise typer.Exit(EXIT_INTERNAL) from None

    return wrapper


# --------------------------------------------------------------------------------------
# a case: load, compile, simulate
# --------------------------------------------------------------------------------------


def load_case_file(case_path: Path):
    from ..case import load_case

    return load_case(case_path)


def warn_start_overlaps(case) -> None:
    """Warn (stderr) about vehicles placed inside each other at t = 0 (start_overlap.py)."""
    from ..start_overlap import start_overlaps

    for message in start_overlaps(case):
        sys.stderr.write(f"warning: {message}\n")


def engine_module():
    try:
        from .. import engine
    except ImportError as exc:
        raise CrashreconError(
            f"the compiled engine crashrecon._core is not available ({exc}); build it with "
            "`pip install -e .` (maturin) first"
        ) from None
    return engine


def compile_checked(case):
    """Spec and origins; core ModelErrors become path-style CaseErrors."""
    from ..compile import compile_with_origins, validate_spec

    spec, origins = compile_with_origins(case)
    validate_spec(spec, origins, case.source)
    return spec, origins


def run_engine(case):
    """Compile, check and simulate ``case``; returns (spec, result)."""
    from ..compile import _model_error_parts

    spec, origins = compile_checked(case)
    engine = engine_module()
    console = stderr_console()
    try:
        if console.is_terminal:
            with console.status("simulating …"):
                result = engine.simulate(spec)
        else:
            result = engine.simulate(spec)
    except (KeyboardInterrupt, CrashreconError):
        raise
    except Exception as exc:
        parts = _model_error_parts(exc)
        if parts is None:
            raise
        field, message = parts
        raise CaseError([Problem(origins.case_path(field), message)], case.source) from None
    return spec, result


def engine_version(engine) -> str:
    try:
        return str(engine.version())
    except Exception:
        return "?"


# --------------------------------------------------------------------------------------
# formatting
# --------------------------------------------------------------------------------------


def deg(rad: float) -> str:
    return f"{math.degrees(rad):.1f}"


def fmt(x: Any, digits: int = 2) -> str:
    if x is None:
        return "–"
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(x):
        return "–"
    return f"{x:.{digits}f}"


def evidence_table(items: list[dict]) -> Table:
    """A rich table of evidence residuals: item, residual, tolerance, normalised error, ok."""
    from rich.table import Table

    et = Table(title="evidence", title_justify="left")
    for col in ("item", "residual", "tolerance", "error / tol", "ok"):
        et.add_column(col, justify="left" if col == "item" else "right")
    units = {"distance": ("m", 1.0), "heading": ("deg", math.degrees(1.0)),
             "speed": ("km/h", 3.6), "delta_v": ("km/h", 3.6), "energy": ("kJ", 1e-3), "time": ("s", 1.0)}
    for item in items:
        res, tol = item["residual"], item["tolerance"]
        parts_r, parts_t = [], []
        for key, value in res.items():
            unit, scale = units[key]
            parts_r.append(f"{fmt(None if value is None else value * scale)} {unit}")
            parts_t.append(f"{fmt(tol.get(key, math.nan) * scale)} {unit}")
        ok = item["within_tolerance"]
        name = item["path"] + (f" ({item['label']})" if item.get("label") else "")
        et.add_row(name, ", ".join(parts_r), ", ".join(parts_t), fmt(item["normalised_error"]),
                   "–" if ok is None else ("yes" if ok else "NO"))
    return et
