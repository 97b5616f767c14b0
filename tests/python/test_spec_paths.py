"""The parameter path grammar (crashrecon.spec_paths): parse/format round trip, malformed
paths refused with their location, get/set on a spec, and agreement with the core's own
parser (the batch API), so the two cannot drift apart unnoticed."""

from __future__ import annotations

import copy

import pytest
from hypothesis import given, strategies as st

from crashrecon import errors, spec_paths
from crashrecon.case import parse_parameter_path
from crashrecon.spec_paths import PathError

names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True)
indices = st.integers(min_value=0, max_value=10**6)
parts = st.lists(st.one_of(names, indices), max_size=8)
paths = st.tuples(names, parts).map(lambda t: (t[0], *t[1]))


@given(paths)
def test_parse_inverts_format(loc):
    text = spec_paths.format(loc)
    assert spec_paths.parse(text) == loc
    assert spec_paths.format(spec_paths.parse(text)) == text


@given(paths)
def test_the_case_reader_and_the_spec_reader_share_the_grammar(loc):
    text = spec_paths.format(loc)
    assert parse_parameter_path(f"  {text} ") == loc
    assert list(spec_paths.scan(text)) == list(loc)


def test_parse_examples():
    assert spec_paths.parse("vehicles[0].initial.speed") == ("vehicles", 0, "initial", "speed")
    assert spec_paths.parse("vehicles[1].inputs.brake[0].value[2]") == ("vehicles", 1, "inputs", "brake", 0, "value", 2)
    assert spec_paths.parse("road.mu") == ("road", "mu")
    assert spec_paths.parse("a[00]") == ("a", 0)
    # accepted as they always were (the core refuses both, see below)
    assert spec_paths.parse("vehicles[0]mass") == ("vehicles", 0, "mass")
    assert spec_paths.parse("[0].a") == (0, "a")


@pytest.mark.parametrize(("path", "pos"), [
    ("", 0),
    (".vehicles", 0),
    ("a..b", 1),
    ("vehicles[0]..mass", 11),
    ("a[x]", 1),
    ("a[1", 1),
    ("a[-1]", 1),
    ("a b", 1),
    ("a.b-c", 3),
    ("1a", 0),
    ("a.", 1),
    ("a]", 1),
    ("vehicles[0].mass ", 16),
])
def test_malformed_paths_are_refused_where_they_go_wrong(path, pos):
    with pytest.raises(PathError) as err:
        spec_paths.parse(path)
    assert err.value.pos == pos
    assert err.value.rest == path[pos:]
    assert str(err.value) == f"cannot read the path at {path[pos:]!r} (expected `name`, `.name` or `[index]`)"


def test_the_case_reader_keeps_its_messages():
    with pytest.raises(ValueError, match=r"^cannot read the path at '\.\.mass' \(expected `name`, `\.name` or `\[index\]`\)$"):
        parse_parameter_path("vehicles[0]..mass")
    with pytest.raises(ValueError, match="^cannot read the path at '.vehicles'"):
        parse_parameter_path(" .vehicles")
    for blank in ("", "   ", None, 3):
        with pytest.raises(ValueError, match="must be a parameter path such as"):
            parse_parameter_path(blank)


def test_format_never_raises_and_is_errors_format_path():
    assert errors.format_path is spec_paths.format
    assert spec_paths.format(()) == ""
    assert spec_paths.format(("vehicles", 1, "mass")) == "vehicles[1].mass"
    assert spec_paths.format((0, "a")) == "[0].a"
    assert spec_paths.format(("front left", "x y")) == "front left.x y"  # a pydantic location


def test_scan_skips_what_is_not_a_part():
    assert list(spec_paths.scan("vehicles[0].mass …")) == ["vehicles", 0, "mass"]
    assert list(spec_paths.scan("")) == []


SPEC = {"vehicles": [{"mass": 1500.0, "initial": {"speed": 10.0, "course": None}}], "road": {"mu": 0.8}}


def test_get():
    assert spec_paths.get(SPEC, "vehicles[0].initial.speed") == 10.0
    assert spec_paths.get(SPEC, "road.mu") == 0.8
    assert spec_paths.get(SPEC, "vehicles[0]") is SPEC["vehicles"][0]
    for absent in ("vehicles[1].mass", "vehicles[0].initial.course", "vehicles[0].initial.course.x",
                   "road[0]", "vehicles.mass", "nothere", "road.mu.x"):
        assert spec_paths.get(SPEC, absent) is None, absent
    with pytest.raises(PathError, match=r"^cannot read the path 'road\.\.mu' at '\.\.mu'"):
        spec_paths.get(SPEC, "road..mu")


def test_set():
    spec = copy.deepcopy(SPEC)
    spec_paths.set(spec, "vehicles[0].initial.speed", 12)
    spec_paths.set(spec, "vehicles[0].initial.course.deep", 1)  # null → created mapping
    spec_paths.set(spec, "contact.plane_angle", 0.5)  # missing → created
    assert spec["vehicles"][0]["initial"]["speed"] == 12.0 and isinstance(spec["vehicles"][0]["initial"]["speed"], float)
    assert spec["vehicles"][0]["initial"]["course"] == {"deep": 1.0}
    assert spec["contact"] == {"plane_angle": 0.5}
    with pytest.raises(IndexError):
        spec_paths.set(spec, "vehicles[3].mass", 1.0)
    with pytest.raises(PathError, match=r"^cannot read the path 'vehicles\[x\]\.mass' at '\[x\]\.mass'"):
        spec_paths.set(spec, "vehicles[x].mass", 1.0)


# --------------------------------------------------------------------------------------
# agreement with the core's parser (crates/crashrecon-core/src/batch.rs, ParamPath::parse)
# --------------------------------------------------------------------------------------

engine = pytest.importorskip("crashrecon.engine", reason="crashrecon._core is not built")


def _spec():
    car = {
        "name": "car", "mass": 1500.0, "yaw_inertia": 2400.0, "cg_to_front_axle": 1.2, "wheelbase": 2.7,
        "track_front": 1.5, "track_rear": 1.5, "cg_height": 0.55,
        "outline": {"rectangle": {"length": 4.5, "width": 1.8, "front_overhang": 0.9}},
        "tires": [{"alpha_max": 0.15}], "initial": {"x": 0.0, "y": 0.0, "heading": 0.0, "speed": 1.0},
    }
    return {"vehicles": [car], "options": {"t_max": 0.05}}


def core_reads(path: str) -> bool:
    """Whether the core's batch API can read ``path`` (it reports a path it cannot read as
    a ModelError on the field ``paths[<path>]``; any other error is about the spec)."""
    try:
        engine.batch(_spec(), [path], [[1.0]])
    except engine.ModelError as exc:
        if exc.field == f"paths[{path}]":
            return False
    return True


def python_reads(path: str) -> bool:
    try:
        spec_paths.parse(path)
    except PathError:
        return False
    return True


AGREED = [
    # read by both
    "vehicles[0].mass", "vehicles[0].initial.speed", "vehicles[0].tires[0].alpha_max",
    "vehicles[0].outline.rectangle.length", "road.mu", "options.dt", "a[00]", "a.b[1][2].c",
    "impacts[0].point[1]", "_x.y_1",
    # read by neither
    "", ".vehicles", "a..b", "a.", "a[x]", "a[1", "a[]", "a[-1]", "a[1.5]", "a.[0]",
]


@pytest.mark.parametrize("path", AGREED)
def test_the_core_and_the_grammar_agree(path):
    assert python_reads(path) == core_reads(path)


# Where the two parsers differ today: the core takes any text without `.` or `[` as a key
# and Rust's usize parse (a `+`), and refuses a name right after `]` or a leading index.
# Neither kind of path is written by crashrecon (its paths come from `format`); if one
# side changes, this test says so and the list above grows.
KNOWN_DIFFERENCES = {
    "a b": (False, True), "a-b": (False, True), "1a": (False, True), "a[+1]": (False, True),
    "a]": (False, True),
    "vehicles[0]mass": (True, False), "[0]": (True, False),
}


@pytest.mark.parametrize(("path", "expected"), sorted(KNOWN_DIFFERENCES.items()))
def test_the_known_differences_from_the_core(path, expected):
    assert (python_reads(path), core_reads(path)) == expected
