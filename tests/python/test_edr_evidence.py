"""EDR records as evidence: speeds at times with the trigger alignment, brake onset, Δv
(crashrecon.edr_evidence), in the fit's objective and the posterior's likelihood."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from case_helpers import EXAMPLES, requires_core
from crashrecon.case import load_case, parse_case

pytestmark = requires_core

BRAKING = EXAMPLES / "edr" / "braking-abs-edr.yaml"


def _record(stated, speeds_kmh, brake, *, interval=0.5, uncertainty=0.5, resolution="0.01 km/h", wheel_slip=True,
            pulse=None, pulse_lateral=None, truncated=False):
    rec = {"format": "crashrecon-edr/1", "synthetic": "test", "recorder": {"make": "Test"},
           "trigger": {"kind": "deployment"},
           "pre_crash": {"sample_interval": f"{interval} s", "time_uncertainty": f"{uncertainty} s",
                         "table": {"time [s]": list(stated), "speed [km/h]": list(speeds_kmh),
                                   "service_brake": ["on" if b else "off" for b in brake]}},
           "channels": {"speed": {"resolution": resolution}, "delta_v_longitudinal": {"resolution": "1 km/h"}},
           "error_sources": {"wheel_slip": wheel_slip, "pulse_truncation": truncated}}
    if pulse is not None:
        rec["crash_pulse"] = {"sample_interval": "10 ms", "window": "100 ms",
                              "table": {"time [ms]": [0, 50, 100], "delta_v_longitudinal [km/h]": pulse}}
        if pulse_lateral is not None:
            rec["crash_pulse"]["table"]["delta_v_lateral [km/h]"] = pulse_lateral
            rec["channels"]["delta_v_lateral"] = {"resolution": "1 km/h"}
    return rec


@pytest.fixture(scope="module")
def truth():
    """The braking case without ABS (no slip): its simulation and the striking car's speeds."""
    from crashrecon.case import case_to_dict
    from crashrecon.compile import compile_case
    from crashrecon.engine import simulate

    case = load_case(BRAKING)
    data = case_to_dict(case)
    data["vehicles"][0]["inputs"]["abs"] = False
    # the example's own record and avoidance sections are not part of these tests' truth
    data.pop("edr", None)
    data.pop("avoidance", None)
    case = parse_case(data)
    spec = compile_case(case)
    result = simulate(spec)
    t = np.asarray(result.history["time"])
    v = np.hypot(*np.asarray(result.history["velocity"][0])[:, :2].T)
    imp = result.impacts[0]
    return {"data": data, "case": case, "spec": spec, "result": result, "t": t, "v": v, "t_i": imp["time"],
            "body": imp["bodies"][0]}


def _case_with(truth, entry):
    data = copy.deepcopy(truth["data"])
    data["edr"] = [entry]
    return parse_case(data)


def _sim_speed(truth, when):
    t, v = truth["t"], truth["v"]
    keep = t < truth["t_i"] - 1e-9
    vb = truth["body"]["velocity_before"]
    return np.interp(when, np.append(t[keep], truth["t_i"]), np.append(v[keep], math.hypot(vb[0], vb[1])))


def _items(case, truth, kind):
    from crashrecon.evidence import compare_evidence

    return [i for i in compare_evidence(case, truth["result"]) if i["kind"] == kind]


def test_speeds_of_an_exact_record_match_at_its_known_sample_offset(truth):
    stated = np.arange(-1.5, 0.01, 0.5)
    phase = 0.3  # the samples were taken 0.3 s before their stated times
    speeds = _sim_speed(truth, truth["t_i"] + stated - phase) * 3.6
    brake = [False] * len(stated)
    case = _case_with(truth, {"vehicle": 0, "use": ["speed"], "record": _record(stated.tolist(), speeds.round(3).tolist(), brake)})
    items = _items(case, truth, "edr_speed")
    assert len(items) == len(stated)
    assert all(i["simulated"]["offset"] == pytest.approx(-phase) for i in items)
    assert max(abs(i["residual"]["speed"]) for i in items) < 0.01 / 3.6
    # with no time uncertainty the same record is off by the deceleration times the phase
    case0 = _case_with(truth, {"vehicle": 0, "use": ["speed"],
                               "record": _record(stated.tolist(), speeds.round(3).tolist(), brake, uncertainty=0.0)})
    worst = max(abs(i["residual"]["speed"]) for i in _items(case0, truth, "edr_speed"))
    assert worst > 1.0  # m/s: braking at about 8 m/s² for 0.3 s


def test_braking_slip_makes_a_low_reading_under_braking_free_and_only_then(truth):
    stated = np.array([-1.0, -0.5, 0.0])
    exact = _sim_speed(truth, truth["t_i"] + stated) * 3.6
    low = (exact * 0.92).round(3).tolist()  # reads 8 % low
    entry = {"vehicle": 0, "use": ["speed"], "record": _record(stated.tolist(), low, [True] * 3, uncertainty=0.0)}
    assert all(i["residual"]["speed"] == 0.0 for i in _items(_case_with(truth, entry), truth, "edr_speed"))
    strict = dict(entry, braking_slip=0.0)
    res = [i["residual"]["speed"] for i in _items(_case_with(truth, strict), truth, "edr_speed")]
    assert res == pytest.approx((exact - np.array(low)) / 3.6, abs=1e-6)
    # the allowance is one-sided: a reading above the simulation is penalised in full
    high = (exact * 1.08).round(3).tolist()
    res = [i["residual"]["speed"] for i in _items(_case_with(truth, dict(entry, record=_record(stated.tolist(), high, [True] * 3, uncertainty=0.0))), truth, "edr_speed")]
    assert res == pytest.approx((exact - np.array(high)) / 3.6, abs=1e-6)


def test_brake_onset_is_the_midpoint_between_the_off_and_on_samples_against_the_brake_input(truth):
    stated = np.arange(-2.5, 0.01, 0.5)
    when = truth["t_i"] + stated
    onset_sim = 0.3 - truth["t_i"]  # the case's brake ramp starts at 0.3 s
    brake = (when > 0.3).tolist()
    speeds = (_sim_speed(truth, np.maximum(when, 0.0)) * 3.6).round(2).tolist()
    case = _case_with(truth, {"vehicle": 0, "use": ["brake"], "record": _record(stated.tolist(), speeds, brake, uncertainty=0.0)})
    (item,) = _items(case, truth, "edr_brake")
    on = int(np.argmax(np.array(brake)))
    assert item["measured"]["time"] == pytest.approx(0.5 * (stated[on - 1] + stated[on]))
    assert item["simulated"]["time"] == pytest.approx(onset_sim)
    assert item["tolerance"]["time"] == 0.25 and item["within_tolerance"]


def test_peak_delta_v_is_compared_with_the_collision_model_and_a_truncated_pulse_is_a_lower_bound(truth):
    dv = truth["body"]["delta_v_magnitude"] * 3.6
    # both channels recorded: the peak resultant against the simulated |Δv|
    rec = _record([-0.5, 0.0], [40, 39], [True, True], pulse=[0, -round(dv - 3), -round(dv - 3)], pulse_lateral=[0, 0, 0])
    (item,) = _items(_case_with(truth, {"vehicle": 0, "use": ["delta_v"], "record": rec}), truth, "edr_delta_v")
    assert item["measured"]["delta_v"] == pytest.approx(round(dv - 3) / 3.6)
    assert "component" not in item["measured"]
    assert item["residual"]["delta_v"] == pytest.approx((dv - round(dv - 3)) / 3.6)
    assert item["tolerance"]["delta_v"] == pytest.approx(math.hypot(0.5, 0.5) / 3.6)
    rec["error_sources"]["pulse_truncation"] = True
    (item,) = _items(_case_with(truth, {"vehicle": 0, "use": ["delta_v"], "record": rec}), truth, "edr_delta_v")
    assert item["residual"]["delta_v"] == 0.0 and item["within_tolerance"]


def test_a_record_with_only_the_longitudinal_delta_v_is_compared_with_that_signed_component(truth):
    from crashrecon.edr_evidence import simulated_delta_v_component

    body = truth["body"]
    # the striking car's Δv in its own frame (ISO 8855: + forward, + left), from the world Δv
    h = body["pose"][2]
    lon = math.cos(h) * body["delta_v"][0] + math.sin(h) * body["delta_v"][1]
    lat = -math.sin(h) * body["delta_v"][0] + math.cos(h) * body["delta_v"][1]
    assert simulated_delta_v_component(body, "longitudinal") == pytest.approx(lon)
    assert simulated_delta_v_component(body, "lateral") == pytest.approx(lat)
    assert lon < 0 and math.hypot(lon, lat) == pytest.approx(body["delta_v_magnitude"])  # it is slowed
    recorded = round(lon * 3.6 + 2)  # km/h, negative, stored at 1 km/h
    rec = _record([-0.5, 0.0], [40, 39], [True, True], pulse=[0, recorded, recorded])
    (item,) = _items(_case_with(truth, {"vehicle": 0, "use": ["delta_v"], "record": rec}), truth, "edr_delta_v")
    assert item["measured"]["component"] == "longitudinal"
    assert item["measured"]["delta_v"] == pytest.approx(recorded / 3.6)
    assert item["simulated"]["delta_v"] == pytest.approx(lon)
    assert item["residual"]["delta_v"] == pytest.approx(lon - recorded / 3.6)
    assert item["tolerance"]["delta_v"] == pytest.approx(0.5 / 3.6)
    # the wrong sign is a miss, not a match of magnitudes
    rec = _record([-0.5, 0.0], [40, 39], [True, True], pulse=[0, -recorded, -recorded])
    (item,) = _items(_case_with(truth, {"vehicle": 0, "use": ["delta_v"], "record": rec}), truth, "edr_delta_v")
    assert item["residual"]["delta_v"] == pytest.approx(lon + recorded / 3.6) and not item["within_tolerance"]


def test_samples_before_the_simulation_start_are_skipped_or_compared_with_the_initial_speed(truth):
    stated = np.array([-4.0, -3.0, 0.0])  # the case starts 2.2 s before its impact
    speeds = [80.0, 80.0, round(float(_sim_speed(truth, truth["t_i"])) * 3.6, 2)]
    rec = _record(stated.tolist(), speeds, [False] * 3, interval=1.0, uncertainty=0.0)
    items = _items(_case_with(truth, {"vehicle": 0, "use": ["speed"], "record": rec}), truth, "edr_speed")
    assert [bool(i.get("skipped")) for i in items] == [True, True, False]
    items = _items(_case_with(truth, {"vehicle": 0, "use": ["speed"], "record": rec, "before_start": "initial_speed"}),
                   truth, "edr_speed")
    assert not any(i.get("skipped") for i in items) and items[0]["residual"]["speed"] == pytest.approx(0.0, abs=1e-9)


def test_the_objective_is_lowest_at_the_true_speed_with_edr_evidence_only(truth):
    from crashrecon.reconstruct import objective_of

    stated = np.arange(-2.0, 0.01, 0.5)
    speeds = (_sim_speed(truth, np.maximum(truth["t_i"] + stated - 0.2, 0.0)) * 3.6).round().tolist()
    data = copy.deepcopy(truth["data"])
    data["edr"] = [{"vehicle": 0, "record": _record(stated.tolist(), speeds, [False] * len(stated), resolution="1 km/h")}]
    data["free"] = [{"path": "vehicles[0].initial.speed", "bounds": [60 / 3.6, 100 / 3.6]}]
    obj = objective_of(parse_case(data))
    assert not obj.fast and obj.needs_history
    J = obj(np.array([[70 / 3.6], [80 / 3.6], [90 / 3.6]]))
    assert J[1] < J[0] and J[1] < J[2]
