"""Dotted parameter paths into a core spec (``vehicles[0].initial.speed``): read a value,
set one.

Below the evidence, the reconstruction and the validation, which all set spec values by
path (:mod:`crashrecon.reconstruct.objective` re-exports both functions).
"""

from __future__ import annotations

import re
from typing import Any, Mapping

__all__ = ["get_spec_path", "set_spec_path"]

_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")


def _tokens(path: str) -> list[str | int]:
    out: list[str | int] = []
    pos = 0
    while pos < len(path):
        m = _TOKEN.match(path, pos)
        if m is None:
            raise ValueError(f"cannot read the parameter path {path!r} at {path[pos:]!r}")
        out.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        pos = m.end()
    return out


def get_spec_path(spec: Mapping[str, Any], path: str) -> Any:
    """The value at a dotted path (``vehicles[0].initial.speed``) of a spec, or None."""
    cur: Any = spec
    for tok in _tokens(path):
        if isinstance(tok, int):
            if not isinstance(cur, list) or tok >= len(cur):
                return None
            cur = cur[tok]
        else:
            if not isinstance(cur, Mapping) or tok not in cur:
                return None
            cur = cur[tok]
    return cur


def set_spec_path(spec: dict[str, Any], path: str, value: float) -> None:
    """Set the value at a dotted path, creating missing object keys (as ``engine.batch``)."""
    toks = _tokens(path)
    cur: Any = spec
    for k, tok in enumerate(toks):
        last = k == len(toks) - 1
        if isinstance(tok, int):
            if last:
                cur[tok] = float(value)
            else:
                cur = cur[tok]
        else:
            if last:
                cur[tok] = float(value)
            else:
                if cur.get(tok) is None:
                    cur[tok] = {}
                cur = cur[tok]
