"""The ``crashrecon`` command.

Exit codes: 0 success; 2 a user error (invalid case, unit, unknown vehicle, file not found,
a model the core rejects, an output that cannot be written) — reported on stderr, no
traceback, nothing written; 130 interrupted (Ctrl-C); 1 an internal error (a bug: set
``CRASHRECON_DEBUG=1`` to see the traceback).

This package builds the app: one module per command group (``check``, ``simulate``,
``vehicles``, ``web``, ``validate``, ``sensitivity``, ``reconstruct``, ``crush``, ``edr``,
``avoidance``), each with a ``register`` function, and ``_common`` with what they share. A
command module imports ``_common`` and the layers below the CLI, never another command
module (an import-linter contract in pyproject.toml says so).
"""

from __future__ import annotations

import os
import sys

import typer

from . import _common
from . import avoidance, check, crush, edr, reconstruct, sensitivity, simulate, validate, vehicles, web

__all__ = ["app", "main"]

app = typer.Typer(
    name="crashrecon",
    help="Road-collision reconstruction: simulate a case file and compare it with the evidence.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
vehicles_app = typer.Typer(help="The vehicle database.", no_args_is_help=True)
app.add_typer(vehicles_app, name="vehicles")

# the order of registration is the order of `crashrecon --help`
check.register(app)
simulate.register(app)
web.register(app)
validate.register(app)
sensitivity.register(app)
reconstruct.register(app)
crush.register(app)
edr.register(app)
avoidance.register(app)
vehicles.register(vehicles_app)


def _exit_interrupted() -> None:
    # Ctrl-C: the command has unwound (temporary outputs removed, clusters closed) and said
    # so; leave at once rather than spend most of a second tearing down numpy, matplotlib
    # and the engine's threads, so that every command ends well within 1 s of the signal
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(_common.EXIT_INTERRUPTED)


def main(argv: list[str] | None = None) -> None:
    """Console entry point (``crashrecon = "crashrecon.cli:main"``)."""
    try:
        app(args=argv, prog_name="crashrecon")
    except KeyboardInterrupt:
        _common.say_error("interrupted")
        _exit_interrupted()
    except SystemExit as exc:
        if exc.code == _common.EXIT_INTERRUPTED:
            if not _common.INTERRUPT_REPORTED:
                _common.say_error("interrupted")
            _exit_interrupted()
        raise
