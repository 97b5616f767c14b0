"""Case-file `inputs.steering_wheel: {edr, trigger_at}`: an EDR record's pre-crash
steering-wheel angles played back through the vehicle's steering ratio, so the pre-impact
path is simulated from the record (docs/edr.md, "Steering from the record")."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from case_helpers import requires_core
from crashrecon.case import parse_case
from crashrecon.compile import compile_case, spec_paths
from crashrecon.errors import CaseError

KMH = 1 / 3.6
TRIGGER_S = 5.0
#: a lane change to the left and back, knots on the recorder's 0.5 s grid (steering-wheel deg)
KNOTS_S = [0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 5.0]
ANGLES_DEG = [0.0, 0.0, 45.0, 45.0, -45.0, -45.0, 0.0, 0.0]


def _record(angles_deg, *, channel=True) -> dict:
    # 11 samples at 0.5 s, from 5 s before the trigger; 49 CFR 563 records steering at 2 Hz
    times = [round(-TRIGGER_S + 0.5 * k, 3) for k in range(11)]
    table = {"time [s]": times, "speed [km/h]": [60.0] * len(times)}
    if channel:
        table["steering_wheel [deg]"] = list(angles_deg)
    return {"format": "crashrecon-edr/1", "synthetic": "test: the case's own steering sampled at 2 Hz",
            "recorder": {"make": "Test"}, "trigger": {"kind": "non-deployment"},
            "pre_crash": {"sample_interval": "0.5 s", "time_uncertainty": "0 s", "table": table},
            "channels": {"speed": {"resolution": "1 km/h"}, "steering_wheel": {"resolution": "1 deg"}}}


def _sampled_angles() -> list[float]:
    # the knots' sequence at the record's sample times (simulation time 0 ... 5 s)
    return [float(np.interp(0.5 * k, KNOTS_S, ANGLES_DEG)) for k in range(11)]


def _case(steering_wheel, record=None) -> dict:
    data = {
        "schema": "crashrecon/1",
        "name": "steered from its record",
        "vehicles": [{"model": "generic-intermediate", "name": "Car", "steer_ratio": 16,
                      "initial": {"x": "0 m", "y": "0 m", "heading": "0 deg", "speed": "60 km/h"},
                      "inputs": {"steering_wheel": steering_wheel}}],
        "road": {"mu": 0.8},
        "simulation": {"t_max": "5 s"},
    }
    if record is not None:
        data["edr"] = [{"vehicle": "Car", "record": record, "use": ["speed"]}]
    return data


def test_a_played_back_record_compiles_to_the_steering_wheel_sequence_at_trigger_at_plus_its_times():
    case = parse_case(_case({"edr": 0, "trigger_at": f"{TRIGGER_S} s"}, _record(_sampled_angles())))
    seq = compile_case(case, check=False)["vehicles"][0]["inputs"]["steering_wheel"]
    assert seq["at"] == pytest.approx([0.5 * k for k in range(11)], abs=1e-12)
    assert seq["value"] == pytest.approx([math.radians(a) for a in _sampled_angles()], rel=1e-12)
    # its samples are data, not parameters a study may vary
    assert spec_paths(case, "vehicles[0].inputs.steering_wheel.trigger_at") is None


@pytest.mark.parametrize("edit, path, words", [
    (lambda c: c["vehicles"][0]["inputs"]["steering_wheel"].update(at=[0], value=["1 deg"]),
     "vehicles[0].inputs.steering_wheel.edr", "not both"),
    (lambda c: c["vehicles"][0]["inputs"]["steering_wheel"].pop("trigger_at"),
     "vehicles[0].inputs.steering_wheel.trigger_at", "required with `edr`"),
    (lambda c: c["vehicles"][0]["inputs"]["steering_wheel"].update(edr=2),
     "vehicles[0].inputs.steering_wheel.edr", "no edr entry 2"),
    (lambda c: c["vehicles"][0]["inputs"].update(over="distance"),
     "vehicles[0].inputs.steering_wheel.edr", "needs `over: time`"),
    (lambda c: c["vehicles"][0].pop("steer_ratio"), "vehicles[0].inputs.steering_wheel", "steer_ratio"),
])
def test_a_bad_played_back_record_is_refused_at_its_field(edit, path, words):
    data = _case({"edr": 0, "trigger_at": "5 s"}, _record(_sampled_angles()))
    edit(data)
    with pytest.raises(CaseError) as info:
        parse_case(data)
    hits = [p for p in info.value.problems if p.path == path]
    assert hits, [(p.path, p.message) for p in info.value.problems]
    assert words in hits[0].message, hits[0].message


def test_a_record_without_a_steering_channel_is_refused_when_compiled():
    case = parse_case(_case({"edr": 0, "trigger_at": "5 s"}, _record([], channel=False)))
    with pytest.raises(CaseError) as info:
        compile_case(case, check=False)
    (problem,) = info.value.problems
    assert problem.path == "vehicles[0].inputs.steering_wheel.edr" and "no pre-crash steering_wheel" in problem.message


@requires_core
def test_a_record_sampled_at_the_knots_of_the_steering_reproduces_the_path_exactly():
    from crashrecon.engine import simulate

    drawn = _case({"at": [f"{t} s" for t in KNOTS_S], "value": [f"{a} deg" for a in ANGLES_DEG]})
    played = _case({"edr": 0, "trigger_at": f"{TRIGGER_S} s"}, _record(_sampled_angles()))
    a = simulate(compile_case(parse_case(drawn)))
    b = simulate(compile_case(parse_case(played)))
    # piecewise-linear steering with its knots on the record's grid: the same input, so the
    # same trajectory to the last bit
    assert np.array_equal(np.asarray(a.history["pose"]), np.asarray(b.history["pose"]))
    # and the lane change really moved the car sideways and back to its heading
    pose = np.asarray(a.history["pose"])[0]
    assert np.max(pose[:, 1]) > 1.0
    assert abs(pose[-1, 2]) < math.radians(5)


@requires_core
def test_positive_steering_wheel_angle_turns_the_car_left_iso_8855():
    from crashrecon.engine import simulate

    left = _record([0.0] * 2 + [30.0] * 9)
    right = _record([0.0] * 2 + [-30.0] * 9)
    y = []
    for rec in (left, right):
        res = simulate(compile_case(parse_case(_case({"edr": 0, "trigger_at": "5 s"}, rec))))
        y.append(float(np.asarray(res.history["pose"])[0, -1, 1]))
    assert y[0] > 1.0 and y[1] < -1.0
    assert y[0] == pytest.approx(-y[1], rel=1e-9)  # a symmetric car on a flat road


@requires_core
def test_the_recorders_steering_resolution_moves_the_path_less_than_half_a_step_held_throughout():
    # a record stored at 5 deg steps (the 49 CFR 563.8 minimum resolution for steering input)
    # against the exact one; the rounding error is at most 2.5 deg at every sample, so the
    # path it gives departs less than that of a 2.5 deg bias held for the whole run
    from crashrecon.engine import simulate

    exact = _sampled_angles()
    rounded = [5.0 * round(a / 5.0) for a in [a + 1.7 for a in exact]]
    biased = [a + 2.5 for a in exact]

    def end(angles):
        res = simulate(compile_case(parse_case(_case({"edr": 0, "trigger_at": "5 s"}, _record(angles)))))
        return np.asarray(res.history["pose"])[0, -1, :2]

    truth = end([a + 1.7 for a in exact])
    miss_rounded = float(np.hypot(*(end(rounded) - truth)))
    miss_bias = float(np.hypot(*(end(biased) - end(exact))))
    assert 0.0 < miss_rounded < miss_bias
