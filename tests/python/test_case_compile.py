"""Case → core spec: the output is exactly the core's ScenarioSpec JSON (checked against
the struct definitions in crates/crashrecon-core/src/spec.rs), SI and radians, and core
model errors come back as case-file paths."""

from __future__ import annotations

import json
import math
import re
from typing import Any

import pytest

from case_helpers import REPO, base, requires_core
from crashrecon.case import parse_case
from crashrecon.compile import compile_case, compile_with_origins, spec_json, spec_paths, validate_spec
from crashrecon.errors import CaseError
from crashrecon.vehicles import VehicleDatabase

SPEC_RS = REPO / "crates" / "crashrecon-core" / "src" / "spec.rs"


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def parse_spec_rs() -> tuple[dict[str, dict[str, tuple[str, str | None]]], dict[str, dict[str, str | None]], dict[str, str]]:
    """Structs {name: {field: (type, serde default fn)}}, enums {name: {variant: payload}},
    and the default functions' bodies {fn name: expression}."""
    text = SPEC_RS.read_text()
    structs: dict[str, dict[str, tuple[str, str | None]]] = {}
    for m in re.finditer(r"pub struct (\w+) \{(.*?)\n\}", text, re.S):
        fields: dict[str, tuple[str, str | None]] = {}
        default = None
        for line in m.group(2).splitlines():
            line = line.strip()
            d = re.match(r'#\[serde\(default(?: = "(\w+)")?(, skip_serializing_if = "[\w:]+")?\)\]', line)
            if d:
                default = d.group(1) or "Default"
                if d.group(2):
                    default = "Omitted"  # absent from the JSON when None / the default: older specs stay unchanged
            f = re.match(r"pub (\w+): (.+),$", line)
            if f:
                fields[f.group(1)] = (f.group(2).strip(), default)
                default = None
        structs[m.group(1)] = fields
    enums: dict[str, dict[str, str | None]] = {}
    for m in re.finditer(r"pub enum (\w+) \{(.*?)\n\}", text, re.S):
        variants: dict[str, str | None] = {}
        for line in m.group(2).splitlines():
            v = re.match(r"    (\w+)(\(.*\))?\s*[,{]", line)
            if v:
                payload = v.group(2)[1:-1] if v.group(2) else ("{struct}" if line.rstrip().endswith("{") else None)
                variants[_snake(v.group(1))] = payload
        enums[m.group(1)] = variants
    fns = {m.group(1): m.group(2).strip() for m in re.finditer(r"fn (\w+)\(\) -> \w+ \{\s*([^}]*?)\s*\}", text)}
    fns.update({m.group(1): m.group(2) for m in re.finditer(r"pub const (\w+): f64 = ([^;]+);", text)})
    return structs, enums, fns


STRUCTS, ENUMS, FNS = parse_spec_rs()


def written(struct: str) -> set[str]:
    """The fields the compiler must always write: all but those serde leaves out when None
    (added later, so that a spec without them, and its hash, is unchanged)."""
    return {f for f, (_, default) in STRUCTS[struct].items() if default != "Omitted"}

# struct-like enum variants (fields read from the source by hand: the parser keeps it simple)
RECTANGLE_FIELDS = {"length", "width", "front_overhang"}


def check(value: Any, typ: str, where: str) -> None:
    """Assert ``value`` is valid JSON for the Rust type ``typ`` (serde's default encoding)."""
    typ = typ.strip()
    if typ.startswith("Option<"):
        if value is not None:
            check(value, typ[len("Option<"):-1], where)
        return
    if typ.startswith("Vec<"):
        assert isinstance(value, list), where
        for i, item in enumerate(value):
            check(item, typ[len("Vec<"):-1], f"{where}[{i}]")
        return
    if typ == "[f64; 2]":
        assert isinstance(value, list) and len(value) == 2, where
        for i, item in enumerate(value):
            check(item, "f64", f"{where}[{i}]")
        return
    if typ == "f64":
        assert isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value), (where, value)
        return
    if typ == "bool":
        assert isinstance(value, bool), where
        return
    if typ == "String":
        assert isinstance(value, str), where
        return
    if typ == "usize":
        assert isinstance(value, int) and not isinstance(value, bool) and value >= 0, where
        return
    if typ in STRUCTS:
        assert isinstance(value, dict), where
        fields = STRUCTS[typ]
        assert set(value) <= set(fields), f"{where}: keys {sorted(set(value) - set(fields))} not in {typ}"
        for name, (ftyp, default) in fields.items():
            if name not in value:
                assert default is not None or ftyp.startswith("Option<"), f"{where}.{name} required by {typ}"
                continue
            check(value[name], ftyp, f"{where}.{name}")
        return
    if typ in ENUMS:
        variants = ENUMS[typ]
        if all(p is None for p in variants.values()):
            assert value in variants, (where, value, list(variants))
            return
        assert isinstance(value, dict) and len(value) == 1, where
        (tag, payload), = value.items()
        assert tag in variants, (where, tag)
        if variants[tag] == "{struct}":
            assert isinstance(payload, dict) and set(payload) == RECTANGLE_FIELDS, where
            for k, v in payload.items():
                check(v, "f64", f"{where}.{tag}.{k}")
        else:
            check(payload, variants[tag], f"{where}.{tag}")
        return
    raise AssertionError(f"{where}: unknown Rust type {typ}")


def compiled(data=None) -> dict:
    case = parse_case(data or base(), vehicle_db=VehicleDatabase("/nonexistent"))
    return compile_case(case, check=False)


def test_spec_rs_was_parsed():
    assert {"ScenarioSpec", "VehicleSpec", "ImpactSpec", "OptionsSpec"} <= set(STRUCTS)
    assert "mass" in STRUCTS["VehicleSpec"]
    assert set(ENUMS["Partner"]) == {"vehicle", "obstacle"}


def test_compiled_spec_matches_the_core_contract():
    spec = compiled()
    check(spec, "ScenarioSpec", "spec")
    # every field is written out, defaults included
    assert set(spec) == written("ScenarioSpec")
    for v in spec["vehicles"]:
        assert set(v) == written("VehicleSpec")
        assert set(v["initial"]) == set(STRUCTS["InitialStateSpec"])
        assert set(v["inputs"]) == set(STRUCTS["InputsSpec"])
    assert set(spec["options"]) == set(STRUCTS["OptionsSpec"])
    assert set(spec["contact"]) == written("ContactSpec")
    for imp in spec["impacts"]:
        assert set(imp) == written("ImpactSpec")
    json.loads(spec_json(spec))


def test_an_impulse_ratio_is_written_only_where_the_case_gives_one():
    assert {"impulse_ratio"} <= set(STRUCTS["ImpactSpec"]) - written("ImpactSpec")
    assert {"impulse_ratio"} <= set(STRUCTS["ContactSpec"]) - written("ContactSpec")
    data = base()
    data["impacts"][0]["impulse_ratio"] = 0.8
    data["contact"] = {"impulse_ratio": 0.6}
    spec = compiled(data)
    check(spec, "ScenarioSpec", "spec")
    assert spec["impacts"][0]["impulse_ratio"] == pytest.approx(0.8)
    assert spec["contact"]["impulse_ratio"] == pytest.approx(0.6)
    # every field but the stiffness model's (written only with `model: stiffness`)
    assert set(spec["impacts"][0]) == set(STRUCTS["ImpactSpec"]) - {"model", "stiffness"}


def test_the_stiffness_model_is_written_only_where_the_case_chooses_it():
    assert {"model", "stiffness"} <= set(STRUCTS["ImpactSpec"]) - written("ImpactSpec")
    assert not {"model", "stiffness"} & set(compiled(base())["impacts"][0])
    data = base()
    data["impacts"][0] |= {"model": "stiffness", "stiffness": {"width": "1 m", "faces": [{"a": 1, "b": 2}, {"a": 3, "b": 4}]}}
    spec = compiled(data)
    check(spec, "ScenarioSpec", "spec")
    assert spec["impacts"][0]["model"] == "stiffness"
    assert set(spec["impacts"][0]["stiffness"]) == set(STRUCTS["StiffnessSpec"])


def test_compiled_values_are_si_and_radians():
    spec = compiled()
    v0, v1 = spec["vehicles"]
    assert v0["initial"]["speed"] == pytest.approx(50 / 3.6)
    assert v1["initial"]["heading"] == pytest.approx(math.pi / 2)
    assert v0["inputs"]["steer"] == {"at": [0.0, 1.0], "value": [0.0, pytest.approx(math.radians(2))]}
    assert v0["inputs"]["brake"] == [{"at": [0.0, 0.5], "value": [0.0, 1.0]}]
    assert v0["outline"] == {"rectangle": {"length": 4.6, "width": 1.8, "front_overhang": 0.9}}
    assert spec["impacts"][0]["partner"] == {"vehicle": 1}
    assert spec["impacts"][0]["vehicle"] == 0
    assert spec["impacts"][0]["plane_angle"] == pytest.approx(math.pi / 2)
    assert spec["options"]["dt"] == pytest.approx(0.002)


def test_polygon_outline_tires_per_wheel_and_partner_obstacle():
    data = base()
    data["vehicles"][0]["outline"] = [[2, 0.9], [-2, 0.9], [-2, -0.9], [2, -0.9]]
    data["vehicles"][0]["tires"] = [{"alpha_max": "8 deg"}, {}, {"cornering_stiffness": "1000 N/deg"}, {"friction_scale": 0.5}]
    data["vehicles"][0]["alpha_max"] = "12 deg"
    data["vehicles"][0]["inputs"]["brake"] = {"rl": 1, "rr": {"at": [0, 1], "value": [0, 0.5]}}
    data["impacts"][0]["partner"] = {"obstacle": "wall"}
    data["road"]["grade"] = {"slope": "4 %", "downhill_direction": "90 deg"}
    spec = compiled(data)
    check(spec, "ScenarioSpec", "spec")
    v = spec["vehicles"][0]
    assert v["outline"] == {"polygon": [[2, 0.9], [-2, 0.9], [-2, -0.9], [2, -0.9]]}
    assert v["tires"][0]["alpha_max"] == pytest.approx(math.radians(8))
    assert v["tires"][1]["alpha_max"] == pytest.approx(math.radians(12))  # inherited
    assert v["tires"][2] == {"model": "linear", "tmeasy": None, "alpha_max": None,
                             "cornering_stiffness": pytest.approx(1000 * 180 / math.pi), "friction_scale": 1.0}
    assert v["tires"][3]["friction_scale"] == 0.5
    assert v["inputs"]["brake"][0] == {"at": [0.0], "value": [0.0]}
    assert v["inputs"]["brake"][2] == {"at": [0.0], "value": [1.0]}
    assert spec["impacts"][0]["partner"] == {"obstacle": 0}
    assert spec["road"]["grade"]["angle"] == pytest.approx(math.atan(0.04))


def test_defaults_equal_the_core_defaults():
    data = base()
    for v in data["vehicles"]:
        v.pop("inputs", None)
    data.pop("simulation")
    data.pop("contact")
    data["road"] = {}
    del data["impacts"][0]["restitution"], data["impacts"][0]["friction"], data["impacts"][0]["time"]
    spec = compiled(data)

    def default(struct: str, field: str) -> Any:
        fn = STRUCTS[struct][field][1]
        return eval(FNS[fn].replace("true", "True"))  # literals only  # noqa: S307

    assert spec["vehicles"][0]["cg_height"] == default("VehicleSpec", "cg_height")
    assert spec["vehicles"][0]["rolling_resistance"] == default("VehicleSpec", "rolling_resistance")
    assert spec["vehicles"][0]["abs_min_fraction"] == default("VehicleSpec", "abs_min_fraction")
    assert spec["road"]["mu"] == default("RoadSpec", "mu")
    assert spec["impacts"][0]["restitution"] == default("ImpactSpec", "restitution")
    assert spec["impacts"][0]["friction"] == default("ImpactSpec", "friction")
    for field in ("penetration_time", "restitution", "friction"):
        assert spec["contact"][field] == default("ContactSpec", field)
    assert spec["contact"]["enabled"] is True
    # the Rust enum's #[default] variant
    assert set(ENUMS["SecondaryPoint"]) == {"centroid", "fastest_approach"}
    assert spec["contact"]["secondary_point"] == "centroid"
    assert spec["options"]["dt"] == float(FNS["DEFAULT_DT"])
    for field in ("t_max", "record_interval", "rest_speed", "rest_yaw_rate"):
        assert spec["options"][field] == default("OptionsSpec", field), field
    assert spec["vehicles"][0]["driven_axle"] == "rear"
    assert spec["vehicles"][0]["inputs"]["over"] == "time"


class FakeModelError(Exception):
    def __init__(self, field: str, message: str):
        super().__init__(f"{field}: {message}")
        self.field, self.message = field, message


class FakeCore:
    def __init__(self, field: str, message: str):
        self.error = FakeModelError(field, message)

    def validate(self, text: str) -> None:
        json.loads(text)
        raise self.error


@pytest.mark.parametrize(("core_field", "case_path"), [
    ("vehicles[0].wheelbase", "vehicles[0].wheelbase"),
    ("vehicles[1].outline.rectangle.length", "vehicles[1].length"),
    ("vehicles[0].tires[0].alpha_max", "vehicles[0].alpha_max"),
    ("vehicles[0].inputs.brake[0].at", "vehicles[0].inputs.brake.at"),
    ("options.dt", "simulation.dt"),
    ("impacts[0].point", "impacts[0].point"),
    ("road.friction_zones[0].polygon", "road.friction_zones[0].polygon"),
])
def test_core_model_errors_come_back_in_case_terms(monkeypatch, core_field, case_path):
    import crashrecon.compile as compile_module

    monkeypatch.setattr(compile_module, "_core", lambda: FakeCore(core_field, "must be convex, got …"))
    case = parse_case(base(), vehicle_db=VehicleDatabase("/nonexistent"))
    with pytest.raises(CaseError) as info:
        compile_case(case)
    assert info.value.paths == [case_path]
    assert info.value.problems[0].message == "must be convex, got …"


def test_check_true_without_core_is_an_error(monkeypatch):
    import crashrecon.compile as compile_module

    monkeypatch.setattr(compile_module, "_core", lambda: None)
    case = parse_case(base(), vehicle_db=VehicleDatabase("/nonexistent"))
    with pytest.raises(CaseError, match="not available"):
        compile_case(case, check=True)
    assert compile_case(case)["vehicles"]


def test_spec_paths_for_batch_parameters():
    case = parse_case(base(), vehicle_db=VehicleDatabase("/nonexistent"))
    assert spec_paths(case, "vehicles[0].initial.speed") == ["vehicles[0].initial.speed"]
    assert spec_paths(case, "vehicles[1].length") == ["vehicles[1].outline.rectangle.length"]
    assert spec_paths(case, "vehicles[0].inputs.brake.value[1]") == ["vehicles[0].inputs.brake[0].value[1]"]
    assert spec_paths(case, "simulation.dt") == ["options.dt"]
    assert spec_paths(case, "impacts[0].point[1]") == ["impacts[0].point[1]"]
    assert spec_paths(case, "road.mu") == ["road.mu"]
    assert spec_paths(case, "vehicles[0].alpha_max") == ["vehicles[0].tires[0].alpha_max"]
    assert spec_paths(case, "road.grade.slope") is None


def test_origins_map_every_vehicle_field():
    case = parse_case(base(), vehicle_db=VehicleDatabase("/nonexistent"))
    _, origins = compile_with_origins(case)
    assert origins.case_path("vehicles[1].mass") == "vehicles[1].mass"
    assert origins.case_path("vehicles[0].initial.heading") == "vehicles[0].initial.heading"
    assert origins.case_path("options.t_max") == "simulation.t_max"


@requires_core
def test_core_accepts_the_compiled_base_case():
    case = parse_case(base(), vehicle_db=VehicleDatabase("/nonexistent"))
    spec, origins = compile_with_origins(case)
    validate_spec(spec, origins)


@requires_core
def test_core_model_error_is_mapped():
    data = base()
    data["vehicles"][0]["outline"] = [[0, 0], [1, 1], [2, 0], [1, -1], [1, 0.2]]  # not convex
    case = parse_case(data, vehicle_db=VehicleDatabase("/nonexistent"))
    with pytest.raises(CaseError) as info:
        compile_case(case, check=True)
    assert info.value.paths[0].startswith("vehicles[0].outline")
