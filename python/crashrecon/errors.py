"""User-facing errors of the Python package.

Everything a user can get wrong — a malformed case file, a value in the wrong unit, an
unknown vehicle id, a model the core rejects — is raised as a subclass of
:class:`CrashreconError`. The command line turns these into a message on stderr and exit
code 2; anything else is a bug.

A :class:`CaseError` carries *all* problems found in one case, each as a :class:`Problem`
with a path in case-file terms (``vehicles[1].mass``) and a message that says what was
expected and what was given (``must be > 0, got -1200 kg``).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .spec_paths import format as format_path  # ("vehicles", 1, "mass") → vehicles[1].mass

__all__ = [
    "CaseError",
    "CrashreconError",
    "ModelError",
    "OutputError",
    "Problem",
    "UnitError",
    "VehicleDatabaseError",
    "format_path",
]


class CrashreconError(Exception):
    """Base class of every user error (exit code 2 on the command line)."""


@dataclass(frozen=True, order=True)
class Problem:
    """One problem in one place: ``path`` in case-file terms (may be empty) and a message."""

    path: str
    message: str

    def __str__(self) -> str:
        return f"{self.path}: {self.message}" if self.path else self.message


class CaseError(CrashreconError):
    """A case that cannot be used, with every problem found in it."""

    def __init__(self, problems: Iterable[Problem], source: str | None = None):
        self.problems: list[Problem] = list(problems)
        self.source = source
        super().__init__(self.render())

    def render(self) -> str:
        """The problems as one message, one per line."""
        head = f"{self.source}: " if self.source else ""
        count = len(self.problems)
        if count == 1:
            return f"{head}invalid case: {self.problems[0]}"
        lines = [f"{head}invalid case, {count} problems:"]
        lines += [f"  {p}" for p in self.problems]
        return "\n".join(lines)

    @property
    def paths(self) -> list[str]:
        """The paths of all problems, in report order."""
        return [p.path for p in self.problems]

    def message_for(self, path: str) -> str:
        """The message(s) reported for ``path`` (joined by ``; ``), or ``""``."""
        return "; ".join(p.message for p in self.problems if p.path == path)


class UnitError(CrashreconError, ValueError):
    """A physical value that could not be read or has the wrong dimension.

    The message says what was expected and what was given, without a path (the caller
    knows where the value came from).
    """


class VehicleDatabaseError(CrashreconError):
    """A vehicle data file that is missing or malformed, or an unknown vehicle id."""


class OutputError(CrashreconError):
    """An output that cannot be written where asked (the message names the place)."""


class ModelError(CrashreconError):
    """A scenario the core rejects (a violated physical invariant).

    Mirrors the core's ``ModelError``: ``field`` is a path in core-spec terms
    (``vehicles[0].wheelbase``), ``message`` the violated condition. The case compiler
    translates it into a :class:`CaseError` with the path in case-file terms.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}" if field else message)


