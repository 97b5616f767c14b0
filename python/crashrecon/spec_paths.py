"""The parameter path grammar (``vehicles[0].initial.speed``): the one module that reads,
writes, follows and sets such paths, in case files and in core specs alike.

A path is a name followed by any number of ``.name`` and ``[index]`` parts::

    path  := first part*
    first := name | "[" index "]"
    part  := "." name | name | "[" index "]"      (a name right after "]" needs no dot)
    name  := [A-Za-z_][A-Za-z0-9_]*
    index := [0-9]+

The API:

- :func:`parse` — ``"vehicles[0].initial.speed"`` → ``("vehicles", 0, "initial", "speed")``;
  a malformed path raises :class:`PathError`, which says where (``pos``, the unread rest)
  and what was expected.
- :func:`format` — the inverse: parts → text (``format(parse(p))`` is ``p`` written in the
  canonical form). It formats any location (also one made of keys the grammar cannot read,
  as a pydantic error location may be) and never raises.
- :func:`scan` — the names and indices a text holds, skipping what is not one: for locating
  a problem's path (which may carry a suffix such as `` …``) in a file, never for reading a
  path a user wrote.
- :func:`get` / :func:`set` — read and set a value in a core spec (dicts and lists) by path.

The core (``batch.rs``) and the web panel (``panel.js``) read paths with their own parsers;
``tests/python/test_spec_paths.py`` checks that this grammar and the core's agree.

At the bottom of the package (below :mod:`crashrecon.errors`, whose ``format_path`` is
:func:`format`): it imports nothing from crashrecon.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator, Mapping
from typing import Any, Union

__all__ = ["Part", "PathError", "format", "get", "get_spec_path", "parse", "scan", "set", "set_spec_path"]

#: one part of a parsed path: a mapping key or a list index
Part = Union[str, int]

_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")

_EXPECTED = "`name`, `.name` or `[index]`"


class PathError(ValueError):
    """A path the grammar cannot read: ``path`` itself, ``pos`` (0-based) where reading
    stopped, ``rest`` (the unread text from there) and ``expected`` (what may stand there).
    The message names the whole path when ``named`` (where no caller's context does)."""

    def __init__(self, path: str, pos: int, *, named: bool = False):
        self.path = path
        self.pos = pos
        self.rest = path[pos:]
        self.expected = _EXPECTED
        what = f"the path {path!r}" if named else "the path"
        super().__init__(f"cannot read {what} at {self.rest!r} (expected {self.expected})")


def _part(m: re.Match[str]) -> Part:
    return m.group(1) if m.group(1) is not None else int(m.group(2))


def parse(path: str) -> tuple[Part, ...]:
    """The parts of ``path``: ``"vehicles[0].initial.speed"`` → ``("vehicles", 0,
    "initial", "speed")``. Raises :class:`PathError` for an empty path, a leading ``.``, or
    any text that is no ``name``, ``.name`` or ``[index]`` (``a..b``, ``a[x]``, ``a[1``,
    ``a b``). Whitespace is not stripped."""
    if not path:
        raise PathError(path, 0)
    if path[0] == ".":
        raise PathError(path, 0)
    out: list[Part] = []
    pos = 0
    while pos < len(path):
        m = _TOKEN.match(path, pos)
        if m is None:
            raise PathError(path, pos)
        out.append(_part(m))
        pos = m.end()
    return tuple(out)


def format(parts: Iterable[Part]) -> str:  # noqa: A001 - the module's name-spaced API
    """``("vehicles", 1, "mass")`` → ``vehicles[1].mass`` (ints as ``[i]``, names joined by
    dots). The inverse of :func:`parse`; formats any location and never raises."""
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def scan(text: str) -> Iterator[Part]:
    """Every ``name`` and ``[index]`` in ``text``, in order, skipping what is neither (so it
    never raises): ``"vehicles[0].mass …"`` → ``"vehicles", 0, "mass"``."""
    for m in _TOKEN.finditer(text):
        yield _part(m)


def _spec_parts(path: str) -> tuple[Part, ...]:
    try:
        return parse(path)
    except PathError as exc:
        raise PathError(path, exc.pos, named=True) from None


def get(spec: Mapping[str, Any], path: str) -> Any:
    """The value at ``path`` (``vehicles[0].initial.speed``) of a spec, or ``None`` where a
    key is absent, an index out of range, or a step is not a mapping or list as the path
    says. Raises :class:`PathError` for a malformed path."""
    cur: Any = spec
    for part in _spec_parts(path):
        if isinstance(part, int):
            if not isinstance(cur, list) or part >= len(cur):
                return None
        elif not isinstance(cur, Mapping) or part not in cur:
            return None
        cur = cur[part]
    return cur


def set(spec: dict[str, Any], path: str, value: float) -> None:  # noqa: A001 - the module's name-spaced API
    """Set the value at ``path`` to ``float(value)``, creating missing (or ``null``) object
    keys on the way, as ``engine.batch`` does. Raises :class:`PathError` for a malformed
    path; an index out of range raises ``IndexError``."""
    parts = _spec_parts(path)
    cur: Any = spec
    for k, part in enumerate(parts):
        if k == len(parts) - 1:
            cur[part] = float(value)
        elif isinstance(part, int):
            cur = cur[part]
        else:
            if cur.get(part) is None:
                cur[part] = {}
            cur = cur[part]


#: the names the reconstruction and the evidence have always imported
get_spec_path = get
set_spec_path = set
