"""The case as the page edits it: the raw data of the YAML file, units as written.

The page never holds a normalised (SI) copy as its source of truth: it edits the data that
``crashrecon`` reads, so that a saved file looks like one written by hand. An edit is an
operation on a case-file path (``vehicles[0].initial.speed``):

- ``{"op": "set", "path": p, "value": v, "kind": k}``: ``v`` an SI number (or a list of
  SI numbers), written in the unit the file already uses at ``p`` when that unit measures
  ``k`` (``"mph"`` stays ``"mph"``), else in the kind's readable unit (m, km/h, deg, deg/s);
- ``{"op": "set", "path": p, "text": t}``: ``t`` written as given (a string with a unit, a
  number, ``null``, a mapping);
- ``{"op": "remove", "path": p}``: drop a list entry or a key;
- ``{"op": "append", "path": p, "item": x}``: append ``x`` to the list at ``p`` (created).

A sequence written in its short form (``brake: 0.3``) is expanded to ``{at: [0], value:
[0.3]}`` when an edit reaches into it (``…brake.value[0]``).

:func:`dump_case_yaml` writes the data in the layout of the bundled examples: block
mappings, flow lists for points and sequences, short leaf mappings on one line, and the
leading comment block of the original file kept.
"""

from __future__ import annotations

import datetime
import json
import math
import re
from typing import Any

import yaml

from .. import spec_paths
from ..case import parameter_kind, parse_parameter_path
from ..errors import format_path
from ..units import KINDS, UnitError, to_si

__all__ = [
    "EditError",
    "apply_edits",
    "dump_case_yaml",
    "flow_nesting_problem",
    "format_quantity",
    "json_safe",
    "header_problem",
    "leading_comments",
    "locate_path",
    "lone_surrogate",
    "read_raw",
    "read_raw_checked",
]

_MAX_DEPTH = 64
#: The most values (mappings, lists, scalars) the page reads from one case, YAML aliases
#: expanded (a case holds a few hundred).
MAX_VALUES = 1_000_000
_MAX_EDITS = 500

#: The unit an edited value is written in when the file gives none to keep.
DEFAULT_UNITS = {
    "length": "m",
    "speed": "km/h",
    "angle": "deg",
    "angular_velocity": "deg/s",
    "time": "s",
    "mass": "kg",
    "force": "N",
    "acceleration": "m/s^2",
    "inertia": "kg m^2",
    "cornering_stiffness": "N/rad",
    "energy": "kJ",
    "dimensionless": "",
}

# the finest step worth writing, SI (1 mm, 1 mm/s, ~0.0006 deg, …)
_RESOLUTION = {
    "length": 1e-3, "speed": 1e-3, "angle": 1e-5, "angular_velocity": 1e-4, "time": 1e-4,
    "mass": 1e-2, "force": 1e-1, "acceleration": 1e-3, "inertia": 1e-1,
    "cornering_stiffness": 1.0, "energy": 1.0, "dimensionless": 1e-5,
}

_UNIT_OF = re.compile(r"^\s*[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?\s*(.*?)\s*$", re.S)


class EditError(ValueError):
    """An edit that cannot be applied: ``path`` says where (``edits[2].path``)."""

    def __init__(self, path: str, message: str):
        self.path = path
        self.message = message
        super().__init__(f"{path}: {message}")


# --------------------------------------------------------------------------------------
# reading
# --------------------------------------------------------------------------------------


def json_safe(value: Any, depth: int = 0) -> Any:
    """Plain JSON data from parsed YAML: string keys, lists, finite numbers.

    Timestamps become ISO strings and non-finite floats the strings ``"nan"``/``"inf"``
    (which the case schema then reports in its own words). Raises ``ValueError`` when the
    data is nested deeper than the page handles or holds more than :data:`MAX_VALUES`
    values (YAML aliases expanded: an alias bomb is refused, not copied).
    """
    if _expanded_size(value, {}, MAX_VALUES) > MAX_VALUES:
        raise ValueError(f"the case holds more than {MAX_VALUES:,} values once YAML aliases are expanded "
                         "(a case holds a few hundred): refused unread")
    return _json_safe(value, depth, [MAX_VALUES])


def _expanded_size(value: Any, memo: dict[int, int], cap: int, depth: int = 0) -> int:
    """How many values ``value`` holds with shared (aliased) parts counted each time they
    appear, counting stopped past ``cap``; each shared part is walked once."""
    if not isinstance(value, (dict, list, tuple, set, frozenset)):
        return 1
    known = memo.get(id(value))
    if known is not None:
        return known
    if depth > _MAX_DEPTH:
        return 1  # _json_safe refuses it, with its own message
    total = 1
    for item in (value.values() if isinstance(value, dict) else value):
        total += _expanded_size(item, memo, cap, depth + 1)
        if total > cap:
            break
    memo[id(value)] = total
    return total


def _json_safe(value: Any, depth: int, left: list[int]) -> Any:
    if depth > _MAX_DEPTH:
        raise ValueError(f"the case is nested more than {_MAX_DEPTH} levels deep")
    left[0] -= 1
    if left[0] < 0:
        raise ValueError(f"the case holds more than {MAX_VALUES:,} values once YAML aliases are expanded")
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        if math.isfinite(value):
            return value
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, dict):
        return {str(k).lower() if isinstance(k, bool) else str(k): _json_safe(v, depth + 1, left) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [_json_safe(v, depth + 1, left) for v in value]
    if isinstance(value, (datetime.date, datetime.datetime)):
        return value.isoformat()
    if isinstance(value, bytes):
        return f"<{len(value)} bytes of binary data>"
    return str(value)


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that refuses duplicate keys and joins an escaped UTF-16 surrogate pair
    (``"\\ud83d\\ude00"``, which YAML reads as two halves) into its character, as the case
    loader does."""

    def construct_scalar(self, node: yaml.ScalarNode) -> Any:
        value = super().construct_scalar(node)
        if isinstance(value, str) and _HIGH_SURROGATE.search(value):
            value = _SURROGATE_PAIR.sub(_joined_pair, value)
        return value


_HIGH_SURROGATE = re.compile("[\ud800-\udbff]")
_SURROGATE_PAIR = re.compile("([\ud800-\udbff])([\udc00-\udfff])")


def _joined_pair(match: re.Match[str]) -> str:
    # U+10000 + (high - D800) * 400h + (low - DC00)
    return chr(0x10000 + ((ord(match[1]) - 0xD800) << 10) + (ord(match[2]) - 0xDC00))


def _strict_mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    out: dict = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        # keys as the case loader reads them: strings (true → "true", 1 → "1")
        key = str(key).lower() if isinstance(key, bool) else str(key)
        if key in out:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        out[key] = loader.construct_object(value_node, deep=deep)
    return out


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _strict_mapping)


def _unique_pairs(pairs: list) -> dict:
    out: dict = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"duplicate key {key!r}")
        out[key] = value
    return out


def flow_nesting_problem(text: str, limit: int = _MAX_DEPTH) -> str | None:
    """The place where the YAML flow collections (``[`` / ``{``) of ``text`` nest deeper
    than ``limit``, as a loader message, or ``None``.

    Checked before loading because PyYAML's scanner takes time quadratic in the nesting
    depth (a 2,000-deep ``[[[…]]]`` costs seconds) before it fails; quoted text and
    comments are skipped, so a bracket inside a string never counts."""
    if text.count("[") + text.count("{") <= limit or _bracket_depth_bound(text) <= limit:
        return None
    depth = 0
    quote = ""
    line, start = 1, 0
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch == "\n":
            line, start = line + 1, i + 1
        if quote:
            if ch == "\\" and quote == '"':
                i += 1
            elif ch == quote:
                if quote == "'" and text.startswith("''", i):
                    i += 1  # '' is an escaped quote inside single quotes
                else:
                    quote = ""
        elif ch in "'\"" and (i == 0 or text[i - 1] in " \t\n[{,:-?"):
            quote = ch
        elif ch == "#" and (i == 0 or text[i - 1] in " \t\n"):
            end = text.find("\n", i)
            i = n if end < 0 else end
            continue
        elif ch in "[{":
            depth += 1
            if depth > limit:
                return f"not valid YAML: line {line}, column {i - start + 1}: nested more than {limit} levels deep"
        elif ch in "]}":
            depth = max(0, depth - 1)
        i += 1
    return None


def _bracket_depth_bound(text: str) -> int:
    """An upper bound of the flow nesting depth: every bracket counted, quoted or not."""
    import numpy as np

    codes = np.frombuffer(text.encode("utf-8", "surrogatepass"), dtype=np.uint8)
    step = ((codes == ord("[")) | (codes == ord("{"))).astype(np.int64) - ((codes == ord("]")) | (codes == ord("}")))
    depth = np.cumsum(step)
    return int(depth.max() - min(0, depth.min())) if len(depth) else 0


def read_raw(text: str, fmt: str = "yaml") -> Any:
    """The raw data of a case file's text (``None`` when it is not valid YAML/JSON or has a
    duplicate key: the case loader reports why)."""
    return read_raw_checked(text, fmt)[0]


def read_raw_checked(text: str, fmt: str = "yaml") -> tuple[Any, str | None]:
    """``(data, None)``; ``(None, None)`` when the text is not valid YAML/JSON (the case
    loader says where); ``(None, message)`` when it parses but is refused unread: nested
    deeper than the page handles or, with YAML aliases expanded, too many values."""
    try:
        if fmt == "json":
            data = json.loads(text, object_pairs_hook=_unique_pairs)
        else:
            deep = flow_nesting_problem(text)
            if deep is not None:
                return None, deep
            data = yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeLoader subclass
    except (yaml.YAMLError, ValueError, RecursionError):
        return None, None
    try:
        return json_safe(data), None
    except RecursionError:
        return None, f"the case is nested more than {_MAX_DEPTH} levels deep"
    except ValueError as exc:
        return None, str(exc)


def lone_surrogate(value: Any, where: tuple[str | int, ...] = ()) -> tuple[str, str] | None:
    """``(path, message)`` of the first string or key holding a lone UTF-16 surrogate, or
    ``None``. YAML's ``"\\ud83d\\ude00"`` (an emoji written as its two UTF-16 halves) loads
    as two such code points: they are not Unicode characters and cannot be written as UTF-8."""
    if isinstance(value, str):
        for i, ch in enumerate(value):
            if "\ud800" <= ch <= "\udfff":
                place = format_path(where) or "(top level)"
                return place, (f"holds a lone UTF-16 surrogate (\\u{ord(ch):04x}, position {i}), not a Unicode character; "
                               "write the character itself (or one \\U0001XXXX escape) instead of its UTF-16 halves")
        return None
    if isinstance(value, dict):
        for key, item in value.items():
            found = lone_surrogate(key, where + (key,)) if isinstance(key, str) else None
            if found is not None:
                return found[0].encode("utf-8", "backslashreplace").decode("ascii"), "key " + found[1]
            found = lone_surrogate(item, where + (key,))
            if found is not None:
                return found
    elif isinstance(value, list):
        for i, item in enumerate(value):
            found = lone_surrogate(item, where + (i,))
            if found is not None:
                return found
    return None


def leading_comments(text: str) -> str:
    """The comment block (and blank lines) a case file starts with."""
    lines = []
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            lines.append(line)
        else:
            break
    while lines and not lines[-1].strip():
        lines.pop()
    return "\n".join(lines) + "\n" if lines else ""


def header_problem(header: Any) -> str | None:
    """Why ``header`` cannot be a file's leading comment block (``None`` if it can): only
    comment lines (``# …``) and blank lines, at most 64 KiB."""
    if not isinstance(header, str):
        return f"must be a string of comment lines, got {type(header).__name__}"
    if len(header) > 65536:
        return f"at most 65536 characters, got {len(header)}"
    for n, line in enumerate(header.splitlines(), 1):
        if line.strip() and not line.startswith("#"):
            return f"line {n} is not a comment (every line must start with `#` or be blank): {line[:40]!r}"
    return None


_YAML_AT = re.compile(r"line (\d+), column (\d+)")


def locate_path(text: str, path: str, message: str = "") -> tuple[int, int] | None:
    """``(line, column)`` (from 1) where the case-file ``path`` is written in the YAML
    ``text``: its value, or the deepest enclosing entry the text has (a missing key is
    located at its mapping). A YAML syntax error (empty path) is located by the line and
    column of its ``message``. ``None`` when the text cannot be read as YAML."""
    if not path:
        m = _YAML_AT.search(message)
        return (int(m.group(1)), int(m.group(2))) if m else None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except (yaml.YAMLError, RecursionError, ValueError):
        return None
    if node is None:
        return None
    for part in spec_paths.scan(path):
        child = None
        if isinstance(part, str) and isinstance(node, yaml.MappingNode):
            child = next((v for k, v in node.value if isinstance(k, yaml.ScalarNode) and k.value == part), None)
        elif isinstance(part, int) and isinstance(node, yaml.SequenceNode) and part < len(node.value):
            child = node.value[part]
        if child is None:
            break
        node = child
    return node.start_mark.line + 1, node.start_mark.column + 1


# --------------------------------------------------------------------------------------
# writing
# --------------------------------------------------------------------------------------


def _is_scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _is_flat_list(value: Any) -> bool:
    return isinstance(value, list) and all(_is_scalar(v) or (isinstance(v, list) and all(_is_scalar(w) for w in v)) for v in value)


class _CaseDumper(yaml.SafeDumper):
    """Block layout with flow lists of scalars/points and one-line leaf mappings."""

    def increase_indent(self, flow: bool = False, indentless: bool = False):
        # lists inside mappings indented like the examples (``vehicles:\n  - name: …``)
        return super().increase_indent(flow, False)


def _represent_dict(dumper: yaml.SafeDumper, data: dict) -> yaml.MappingNode:
    leaf = all(_is_scalar(v) or _is_flat_list(v) for v in data.values()) and data
    flow = bool(leaf) and len(json.dumps(data, ensure_ascii=False)) <= 80 and not any(
        isinstance(v, str) and ("\n" in v or len(v) > 40) for v in data.values())
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)


def _represent_list(dumper: yaml.SafeDumper, data: list) -> yaml.SequenceNode:
    flow = _is_flat_list(data) and len(json.dumps(data, ensure_ascii=False)) <= 90 and not any(
        isinstance(v, str) and "\n" in v for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


def _represent_str(dumper: yaml.SafeDumper, data: str) -> yaml.ScalarNode:
    style = "|" if "\n" in data else None
    return dumper.represent_scalar("tag:yaml.org,2002:str", data, style=style)


def _represent_float(dumper: yaml.SafeDumper, data: float) -> yaml.ScalarNode:
    # shortest text that reads back as the same float (no 1.0e+1 surprises)
    text = repr(float(data))
    if "e" in text and "." not in text.split("e")[0]:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}.0e{exponent}"
    return dumper.represent_scalar("tag:yaml.org,2002:float", text)


_CaseDumper.add_representer(dict, _represent_dict)
_CaseDumper.add_representer(list, _represent_list)
_CaseDumper.add_representer(str, _represent_str)
_CaseDumper.add_representer(float, _represent_float)


_SECTIONS = {"vehicles", "obstacles", "road", "impacts", "contact", "simulation", "evidence", "free", "uncertain", "underlay"}


def dump_case_yaml(data: Any, header: str = "") -> str:
    """YAML text of raw case data, readable by ``crashrecon`` and laid out like the examples.

    ``header``: comment lines to put first (the original file's, see :func:`leading_comments`).
    """
    body = yaml.dump(data, Dumper=_CaseDumper, sort_keys=False, allow_unicode=True, width=100,
                     default_flow_style=False)
    # a blank line before each section, as in the examples
    out: list[str] = []
    for line in body.splitlines():
        if out and line.split(":", 1)[0] in _SECTIONS:
            out.append("")
        out.append(line)
    text = "\n".join(out) + "\n"
    return (header if header.endswith("\n") or not header else header + "\n") + text


# --------------------------------------------------------------------------------------
# values with units
# --------------------------------------------------------------------------------------


def _unit_text(raw: Any) -> str | None:
    if not isinstance(raw, str):
        return None
    m = _UNIT_OF.match(raw)
    return m.group(1) if m and m.group(1) else None


def format_quantity(value: float, kind_name: str, like: Any = None) -> Any:
    """SI ``value`` of ``kind_name`` written for the file: in the unit of ``like`` (the
    value it replaces) when that unit measures this kind, else in :data:`DEFAULT_UNITS`.
    Dimensionless values without a unit stay bare numbers."""
    if not math.isfinite(value):
        raise ValueError("must be a finite number")
    unit = _unit_text(like)
    factor = None
    if unit is not None:
        try:
            factor = to_si(f"1 {unit}", kind_name)
        except (UnitError, KeyError):
            factor = None
        if factor is not None and (not math.isfinite(factor) or factor <= 0):
            factor = None
    if factor is None:
        unit = DEFAULT_UNITS.get(kind_name, "")
        factor = to_si(f"1 {unit}", kind_name) if unit else 1.0
    resolution = _RESOLUTION.get(kind_name, 1e-6) / factor
    digits = min(max(0, math.ceil(-math.log10(resolution))), 12)
    number = round(value / factor, digits)
    if number == 0:
        number = 0.0  # no "-0"
    text = f"{number:.{digits}f}".rstrip("0").rstrip(".") if digits else f"{number:.0f}"
    if not unit:
        return float(text) if ("." in text or "e" in text) else int(text)
    return f"{text} {unit}"


# --------------------------------------------------------------------------------------
# edits
# --------------------------------------------------------------------------------------

_SEQUENCES = {"steer", "steering_wheel", "drive_force", "brake", "fl", "fr", "rl", "rr"}


def _child(container: Any, part: str | int, create: bool, where: str) -> Any:
    if isinstance(part, int):
        if not isinstance(container, list):
            raise EditError(where, "is not a list")
        if part >= len(container):
            raise EditError(where, f"has {len(container)} entries; no [{part}]")
        return container[part]
    if not isinstance(container, dict):
        raise EditError(where, "is not a mapping")
    if part not in container or container[part] is None:
        if not create:
            raise EditError(where, f"has no key `{part}`")
        container[part] = {}
    return container[part]


def _expand_short_forms(container: Any, part: str | int, following: str | int | None) -> None:
    """``brake: 0.3`` → ``brake: {at: [0], value: [0.3]}`` when an edit goes inside it."""
    if isinstance(part, str) and isinstance(container, dict) and part in _SEQUENCES:
        value = container.get(part)
        if _is_scalar(value) and value is not None and following in ("at", "value"):
            container[part] = {"at": [0], "value": [value]}


def _navigate(data: Any, loc: tuple, where: str) -> tuple[Any, str | int]:
    """The container holding the last element of ``loc`` and that element's key."""
    node = data
    for i, part in enumerate(loc[:-1]):
        _expand_short_forms(node, part, loc[i + 1])
        node = _child(node, part, create=isinstance(loc[i + 1], str), where=f"{where} ({format_path(loc[: i + 1])})")
    return node, loc[-1]


def _kind_for(path: str, data: Any, given: Any) -> str | None:
    if isinstance(given, str):
        if given not in KINDS:
            raise ValueError(f"unknown kind '{given}'; one of {', '.join(KINDS)}")
        return given
    try:
        return parameter_kind(path, data)[1]
    except ValueError:
        return None


def _formatted(value: Any, kind_name: str | None, old: Any, where: str) -> Any:
    if isinstance(value, bool) or not isinstance(value, (int, float, list)):
        raise EditError(where, "`value` must be an SI number or a list of SI numbers (use `text` for anything else)")
    if isinstance(value, list):
        olds = old if isinstance(old, list) and len(old) == len(value) else [None] * len(value)
        return [_formatted(v, kind_name, o, f"{where}[{j}]") for j, (v, o) in enumerate(zip(value, olds))]
    if not math.isfinite(float(value)):
        raise EditError(where, "must be a finite number")
    if kind_name is None:
        return float(value)
    return format_quantity(float(value), kind_name, old)


def apply_edits(data: Any, edits: Any) -> Any:
    """A copy of raw case ``data`` with ``edits`` applied (module doc); ``EditError`` if one
    cannot be applied (nothing is changed then)."""
    if not isinstance(edits, list):
        raise EditError("edits", "must be a list of edit operations")
    if len(edits) > _MAX_EDITS:
        raise EditError("edits", f"at most {_MAX_EDITS} edits per request, got {len(edits)}")
    out = json.loads(json.dumps(data)) if data is not None else {}
    if not isinstance(out, dict):
        raise EditError("case", "must be a mapping to be edited")
    for n, edit in enumerate(edits):
        where = f"edits[{n}]"
        if not isinstance(edit, dict):
            raise EditError(where, "must be a mapping with `op` and `path`")
        op = edit.get("op", "set")
        path = edit.get("path")
        if not isinstance(path, str):
            raise EditError(f"{where}.path", "must be a case-file path such as `vehicles[0].initial.speed`")
        try:
            loc = parse_parameter_path(path)
        except ValueError as exc:
            raise EditError(f"{where}.path", str(exc)) from None
        if not loc or not isinstance(loc[0], str):
            raise EditError(f"{where}.path", "must start with a section name such as `vehicles`")
        if op == "append":
            if "item" not in edit:
                raise EditError(f"{where}.item", "required for `append`")
            item = json_safe(edit["item"])
            parent, key = _navigate(out, loc, where)
            target = parent.get(key) if isinstance(parent, dict) else _child(parent, key, False, where)
            if target is None:
                target = []
                if isinstance(parent, dict):
                    parent[key] = target
            if not isinstance(target, list):
                raise EditError(f"{where}.path", f"`{path}` is not a list")
            target.append(item)
            continue
        parent, key = _navigate(out, loc, where)
        if op == "remove":
            if isinstance(key, int):
                if not isinstance(parent, list) or key >= len(parent):
                    raise EditError(f"{where}.path", f"`{path}` does not exist")
                parent.pop(key)
            elif isinstance(parent, dict):
                parent.pop(key, None)
            else:
                raise EditError(f"{where}.path", f"`{format_path(loc[:-1])}` is not a mapping")
            continue
        if op != "set":
            raise EditError(f"{where}.op", f"must be set, remove or append, got {json.dumps(op)[:40]}")
        if isinstance(key, int):
            if not isinstance(parent, list) or key >= len(parent):
                raise EditError(f"{where}.path", f"`{path}` does not exist (append to add list entries)")
            old = parent[key]
        elif isinstance(parent, dict):
            old = parent.get(key)
        else:
            raise EditError(f"{where}.path", f"`{format_path(loc[:-1])}` is not a mapping")
        if "text" in edit:
            new = json_safe(edit["text"])
        elif "value" in edit:
            try:
                kind_name = _kind_for(path, out, edit.get("kind"))
            except ValueError as exc:
                raise EditError(f"{where}.kind", str(exc)) from None
            new = _formatted(edit["value"], kind_name, old, f"{where}.value")
        else:
            raise EditError(where, "give `value` (SI number) or `text` (as written in the file)")
        parent[key] = new
    return out
