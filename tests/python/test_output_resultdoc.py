"""result.json: versioned, documented keys, JSON without NaN, values traceable to the result."""

from __future__ import annotations

import json
import math
import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from test_output_fixtures import make_evidence, make_result  # noqa: E402

from crashrecon.output import SCHEMA, build_result_document, write_simulation_outputs  # noqa: E402
from crashrecon.output.resultdoc import case_name, spec_sha256, write_result_json  # noqa: E402

DOC = Path(__file__).resolve().parents[2] / "docs" / "result-json.md"

TOP_KEYS = {"schema", "engine", "provenance", "case", "spec_sha256", "status", "end_time", "steps", "dt",
            "recorded_samples", "vehicles", "impacts", "contacts", "events", "evidence"}
VEHICLE_KEYS = {"index", "name", "rest_pose", "rest_heading_deg", "rest_heading_deg_wrapped",
                "rotation_deg", "at_rest", "rest_time", "path_length", "final_velocity",
                "final_speed"}
IMPACT_KEYS = {"index", "time", "vehicle", "vehicle_name", "partner", "partner_name",
               "automatic", "kind", "point", "normal", "impulse", "impulse_magnitude",
               "normal_velocity_before", "normal_velocity_after", "energy_dissipated",
               "critical_impulse_ratio", "impulse_ratio", "impulse_ratio_fraction", "sideswipe", "flags",
               "bodies"}
CONTACT_KEYS = {"index", "vehicle", "vehicle_name", "partner", "partner_name", "after_impulse_at", "start", "end",
                "duration", "steps", "impulse", "impulse_magnitude", "normal_work", "friction_work"}
BODY_KEYS = {"vehicle", "name", "pose", "heading_deg", "velocity_before", "velocity_after",
             "speed_before", "speed_after", "delta_v", "delta_v_magnitude", "delta_v_kmh",
             "delta_yaw_rate", "pdof_deg", "pdof_clock", "deformation_energy", "ees", "ees_kmh"}


def written_document(tmp_path):
    result = make_result()
    evidence = make_evidence(result)
    paths = write_simulation_outputs({"name": "two cars"}, result.spec, result, tmp_path,
                                     evidence=evidence, engine_version="0.1.0",
                                     case_sha256="c" * 64)
    return result, evidence, json.loads(paths["result"].read_text(encoding="utf-8"))


def test_result_json_has_the_documented_keys(tmp_path):
    _, evidence, doc = written_document(tmp_path)
    assert set(doc) == TOP_KEYS
    assert doc["schema"] == SCHEMA == "crashrecon-result/1"
    assert doc["engine"] == {"name": "crashrecon", "version": "0.1.0"}
    assert doc["case"] == {"name": "two cars", "sha256": "c" * 64}
    assert re.fullmatch(r"[0-9a-f]{64}", doc["spec_sha256"])
    assert all(set(v) == VEHICLE_KEYS for v in doc["vehicles"])
    assert all(set(i) == IMPACT_KEYS for i in doc["impacts"])
    assert all(set(b) == BODY_KEYS for i in doc["impacts"] for b in i["bodies"])
    assert all({"time", "kind", "description"} <= set(e) for e in doc["events"])
    assert doc["evidence"] == json.loads(json.dumps(evidence))


def test_every_documented_key_is_in_the_docs():
    text = DOC.read_text(encoding="utf-8")
    for key in TOP_KEYS | VEHICLE_KEYS | IMPACT_KEYS | BODY_KEYS | CONTACT_KEYS:
        assert f"`{key}`" in text, key


def test_values_trace_back_to_the_result(tmp_path):
    result, _, doc = written_document(tmp_path)
    v0 = doc["vehicles"][0]
    assert v0["name"] == "Chevelle"
    assert v0["rest_pose"] == result.vehicles[0]["rest_pose"]
    assert math.isclose(v0["rest_heading_deg"], math.degrees(result.vehicles[0]["rest_pose"][2]))
    # rotation: rest heading minus the initial heading of the spec
    v1 = doc["vehicles"][1]
    assert math.isclose(v1["rotation_deg"], math.degrees(result.vehicles[1]["rest_pose"][2]) - 60.0)
    impact = doc["impacts"][0]
    assert impact["partner"] == {"vehicle": 1} and impact["partner_name"] == "Pinto"
    assert impact["kind"] == "full"
    assert math.isclose(impact["impulse_magnitude"], math.hypot(4000.0, 9800.0))
    body = impact["bodies"][1]
    assert math.isclose(body["delta_v_kmh"], 8.7 * 3.6)
    assert body["pdof_clock"] == 3
    assert doc["recorded_samples"] == result.history["time"].size
    assert doc["spec_sha256"] == spec_sha256(result.spec)


def test_non_finite_values_become_null_and_json_is_strict(tmp_path):
    result = make_result()
    result.vehicles[0]["rest_time"] = float("nan")
    result.impacts[0]["energy_dissipated"] = float("inf")
    path = write_result_json(tmp_path / "result.json", build_result_document(None, result.spec, result))
    text = path.read_text()
    assert "NaN" not in text and "Infinity" not in text
    doc = json.loads(text)
    assert doc["vehicles"][0]["rest_time"] is None
    assert doc["impacts"][0]["energy_dissipated"] is None
    assert doc["case"] == {"name": "crashrecon case", "sha256": "?"}
    assert doc["evidence"] == []


def test_obstacle_partner_and_event_descriptions():
    result = make_result()
    result.impacts[0]["partner"] = {"obstacle": 0}
    result.events.append({"time": 2.0, "kind": "diagnostic", "vehicle": None, "message": "guard"})
    doc = build_result_document(None, result.spec, result)
    assert doc["impacts"][0]["partner_name"] == "pole"
    descriptions = [e["description"] for e in doc["events"]]
    assert "Chevelle: wheel FL locks" in descriptions
    assert "Pinto comes to rest" in descriptions
    assert "guard" in descriptions


def test_case_name_from_dicts_and_models():
    class Model:
        def __init__(self, name):
            self.name = name

        def model_dump(self, mode="python"):
            return {"name": self.name}

    assert case_name({"name": " RICSAC 6 "}) == "RICSAC 6"
    assert case_name({"meta": {"title": "T-bone"}}) == "T-bone"
    assert case_name(Model("pydantic case")) == "pydantic case"
    assert case_name(None) == "crashrecon case"


def test_a_sustained_contact_is_written_with_its_duration_impulse_and_work(tmp_path):
    pytest.importorskip("crashrecon._core")
    from crashrecon.case import load_case
    from crashrecon.compile import compile_case
    from crashrecon.engine import simulate

    case = load_case(Path(__file__).resolve().parents[2] / "examples" / "tbone-90deg-auto.yaml")
    spec = compile_case(case)
    result = simulate(spec)
    doc = build_result_document(case, spec, result)
    assert len(doc["contacts"]) == len(result.contacts) == 1
    entry, rec = doc["contacts"][0], result.contacts[0]
    assert set(entry) == CONTACT_KEYS
    assert entry["vehicle_name"] == "Eastbound" and entry["partner_name"] == "Northbound"
    assert entry["duration"] == rec["end"] - rec["start"] > 0
    assert entry["impulse_magnitude"] == math.hypot(*rec["impulse"]) > 0
    assert entry["normal_work"] == rec["normal_work"] >= 0 and entry["friction_work"] == rec["friction_work"] >= 0
