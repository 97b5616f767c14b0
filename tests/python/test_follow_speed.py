"""Case-file `inputs.follow_speed`: a driver that follows a target speed, given as a sequence
or taken from an EDR record's pre-crash speeds (core `driver.rs`, docs/edr.md)."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml

from case_helpers import EXAMPLES, requires_core
from crashrecon.case import parse_case
from crashrecon.compile import compile_case
from crashrecon.errors import CaseError

KMH = 1 / 3.6


def _case(follow: dict, **inputs) -> dict:
    return {
        "schema": "crashrecon/1",
        "name": "follower",
        "vehicles": [{"model": "generic-intermediate", "name": "Car",
                      "initial": {"x": "0 m", "y": "0 m", "heading": "0 deg", "speed": "80 km/h"},
                      "inputs": {"follow_speed": follow, **inputs}}],
        "road": {"mu": 0.8},
        "simulation": {"t_max": "5 s"},
    }


def test_a_target_sequence_compiles_to_si_with_the_default_time_constant():
    spec = compile_case(parse_case(_case({"at": ["0 s", "1 s", "3.5 s"], "value": ["80 km/h", "80 km/h", "50 km/h"]})),
                        check=False)
    f = spec["vehicles"][0]["inputs"]["follow_speed"]
    assert f["target"]["at"] == [0.0, 1.0, 3.5]
    assert f["target"]["value"] == pytest.approx([80 * KMH, 80 * KMH, 50 * KMH], rel=1e-15)
    assert f["time_constant"] == 0.5 and f["max_drive_force"] is None


@requires_core
def test_a_followed_deceleration_covers_the_distance_of_the_target_speed_profile():
    from crashrecon.engine import simulate

    case = _case({"at": ["0 s", "1 s", "3.5 s"], "value": ["80 km/h", "80 km/h", "50 km/h"], "time_constant": "0.2 s"})
    result = simulate(compile_case(parse_case(case)))
    # 1 s at 80 km/h, 2.5 s of a linear ramp to 50 km/h, 1.5 s at 50 km/h
    expected = 80 * KMH * 1.0 + 0.5 * (80 + 50) * KMH * 2.5 + 50 * KMH * 1.5
    assert result.vehicles[0]["path_length"] == pytest.approx(expected, abs=0.1)


@pytest.mark.parametrize("edit, path, words", [
    (lambda c: c["vehicles"][0]["inputs"]["follow_speed"].pop("value"), "vehicles[0].inputs.follow_speed.value", "required together"),
    (lambda c: c["vehicles"][0]["inputs"]["follow_speed"].update(value=["80 km/h"]), "vehicles[0].inputs.follow_speed.value", "as many entries"),
    (lambda c: c["vehicles"][0]["inputs"]["follow_speed"].update(value=["80 m", "1 km/h"]), "vehicles[0].inputs.follow_speed.value[0]", "speed"),
    (lambda c: c["vehicles"][0]["inputs"]["follow_speed"].update(at=["1 s", "0 s"]), "vehicles[0].inputs.follow_speed.at[1]", "strictly increasing"),
    (lambda c: c["vehicles"][0]["inputs"]["follow_speed"].update(time_constant="0 s"), "vehicles[0].inputs.follow_speed.time_constant", ">= 0.01"),
    (lambda c: c["vehicles"][0]["inputs"]["follow_speed"].update(edr=0), "vehicles[0].inputs.follow_speed.edr", "not both"),
    (lambda c: c["vehicles"][0]["inputs"]["follow_speed"].update(trigger_at="2 s"), "vehicles[0].inputs.follow_speed.trigger_at", "only used with `edr`"),
    (lambda c: c["vehicles"][0]["inputs"].update(follow_speed={"edr": 0}), "vehicles[0].inputs.follow_speed.trigger_at", "required with `edr`"),
    (lambda c: c["vehicles"][0]["inputs"].update(follow_speed={"edr": 3, "trigger_at": "1 s"}),
     "vehicles[0].inputs.follow_speed.edr", "no edr entry 3"),
])
def test_a_bad_follower_is_refused_at_its_field(edit, path, words):
    case = _case({"at": ["0 s", "1 s"], "value": ["80 km/h", "70 km/h"]})
    edit(case)
    with pytest.raises(CaseError) as info:
        parse_case(case)
    hits = [p for p in info.value.problems if p.path == path]
    assert hits, [(p.path, p.message) for p in info.value.problems]
    assert words in hits[0].message, hits[0].message


RECORDS = [("intersection-edr.yaml", "intersection-eastbound.csv"), ("braking-abs-edr.yaml", "braking-abs-striking.csv")]


@requires_core
def test_after_its_first_impulse_the_car_brakes_by_its_brake_sequence():
    from crashrecon.engine import simulate

    case = parse_case(yaml.safe_load((EXAMPLES / "edr" / "follow-edr.yaml").read_text()),
                      source=str(EXAMPLES / "edr" / "follow-edr.yaml"))
    result = simulate(compile_case(case))
    # the impulse comes at the record's trigger (5 s), at the record's last speed (35 km/h)
    assert result.impacts, "no impact"
    first = result.impacts[0]
    assert first["time"] == pytest.approx(5.0, abs=0.1)
    assert first["bodies"][0]["velocity_before"][0] == pytest.approx(35 * KMH, abs=0.3 * KMH)
    # then the brake sequence stops the car (a driver still following would push on)
    car = result.vehicles[0]
    assert car["at_rest"] and car["rest_time"] < first["time"] + 2.0
    assert len(result.impacts) == 1


def _edr_case(trigger_at: str = "5 s", vehicle: int = 0, example: tuple[str, str] = RECORDS[0]) -> dict:
    """An EDR example, its recorded car driven by the record's speeds (alone on the road)."""
    data = yaml.safe_load((EXAMPLES / "edr" / example[0]).read_text())
    data = copy.deepcopy(data)
    data["edr"] = [{"vehicle": vehicle, "file": example[1]}]
    car = data["vehicles"][0]
    car["initial"]["x"] = "-80 m"
    car["inputs"] = {"follow_speed": {"edr": 0, "trigger_at": trigger_at}}
    data["vehicles"] = [car]
    data.pop("avoidance", None)  # the example's own, about the other vehicle too
    data["evidence"] = {}
    data["free"] = []
    data["edr"][0]["use"] = ["speed"]
    return data


def test_a_follower_of_another_vehicles_record_is_refused():
    data = _edr_case()
    data["vehicles"].append(yaml.safe_load((EXAMPLES / "edr" / "intersection-edr.yaml").read_text())["vehicles"][1])
    data["edr"][0]["vehicle"] = 1
    with pytest.raises(CaseError) as info:
        parse_case(data, source=str(EXAMPLES / "edr" / "intersection-edr.yaml"))
    assert any(p.path == "vehicles[0].inputs.follow_speed.edr" and "record of vehicle 1" in p.message
               for p in info.value.problems), info.value.problems


@requires_core
@pytest.mark.parametrize("example", RECORDS, ids=lambda r: r[1])
def test_a_car_driven_by_its_edr_speeds_reproduces_them_within_the_recorders_resolution(example):
    from crashrecon.engine import simulate

    case = parse_case(_edr_case("5 s", example=example), source=str(EXAMPLES / "edr" / example[0]))
    spec = compile_case(case)
    target = spec["vehicles"][0]["inputs"]["follow_speed"]["target"]
    record = case.edr[0].loaded.pre_crash
    assert target["at"] == pytest.approx(list(5.0 + record.time))
    spec["options"]["t_max"] = 5.0
    spec["options"]["record_interval"] = 0.0
    result = simulate(spec)
    t = result.history["time"]
    v = np.hypot(result.history["velocity"][0, :, 0], result.history["velocity"][0, :, 1])
    simulated = np.interp(5.0 + record.time, t, v)
    recorded = record.channels["speed"]
    # the record is stored at 1 km/h: the driver stays far within that of every sample
    assert np.max(np.abs(simulated - recorded)) < 0.05 * KMH, (simulated / KMH, recorded / KMH)
