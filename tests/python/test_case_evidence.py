"""Evidence comparison on synthetic results: residuals, tolerances, and study B's δ_T."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from case_helpers import base
from crashrecon.case import parse_case
from crashrecon.evidence import DPSI_MIN, compare_evidence, evaluate_evidence, trajectory_error, wrap_angle
from crashrecon.vehicles import VehicleDatabase


def case_with(evidence):
    data = base()
    data["evidence"] = evidence
    return parse_case(data, vehicle_db=VehicleDatabase("/nonexistent"))


def straight_result(rest0=(10.5, 2.0, math.radians(22)), rest1=(5.0, 8.0, math.pi / 2)):
    """Vehicle 0 moves along +x from 0 to 20 m in 2 s; vehicle 1 stands still."""
    t = np.linspace(0.0, 2.0, 201)
    pose = np.zeros((2, t.size, 3))
    pose[0, :, 0] = 10.0 * t
    pose[1, :, 0], pose[1, :, 1], pose[1, :, 2] = 5.0, 8.0, math.pi / 2
    velocity = np.zeros_like(pose)
    velocity[0, :, 0] = 10.0
    impact = {
        "time": 0.0, "vehicle": 0, "partner": {"vehicle": 1}, "point": [2.5, 0.4],
        "bodies": [
            {"vehicle": 0, "pose": [0.0, 0.0, 0.0], "velocity_before": [13.0, 0.0, 0.0], "delta_v_magnitude": 4.0},
            {"vehicle": 1, "pose": [5.0, 0.0, math.pi / 2], "velocity_before": [0.0, 8.0, 0.0], "delta_v_magnitude": 6.0},
        ],
    }
    return SimpleNamespace(
        vehicles=[{"rest_pose": list(rest0), "at_rest": True}, {"rest_pose": list(rest1), "at_rest": True}],
        impacts=[impact],
        history={"time": t, "pose": pose, "velocity": velocity},
    )


def test_wrap_angle():
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(math.radians(350)) == pytest.approx(math.radians(-10))


def test_rest_residuals_and_tolerance():
    case = case_with({"rest": [{"vehicle": 0, "position": [10, 2], "heading": "380 deg",
                                "tolerance": {"position": "1 m", "heading": "5 deg"}}]})
    (item,) = compare_evidence(case, straight_result())
    assert item["kind"] == "rest" and item["path"] == "evidence.rest[0]"
    assert item["residual"]["distance"] == pytest.approx(0.5)
    assert item["residual"]["heading"] == pytest.approx(math.radians(2))  # 22 deg vs 380 = 20 deg
    assert item["normalised_error"] == pytest.approx(0.5)
    assert item["within_tolerance"] is True
    assert item["x"] == 10 and item["tolerance_xy"] == 1.0


def test_impact_point_speed_and_delta_v():
    case = case_with({
        "impact_points": [{"position": [2.5, 0.0], "tolerance": "0.5 m"}, {"impact": 3, "position": [0, 0]}],
        "speeds": [{"vehicle": 0, "impact": 0, "speed": "12 m/s", "tolerance": "0.5 m/s"},
                   {"vehicle": 0, "time": "1 s", "speed": "10 m/s"}],
        "delta_v": [{"vehicle": 1, "impact": 0, "delta_v": "5 m/s", "tolerance": "2 m/s"}],
    })
    poi, missing, speed, speed_t, dv = compare_evidence(case, straight_result())
    assert poi["residual"]["distance"] == pytest.approx(0.4) and poi["within_tolerance"]
    assert missing["normalised_error"] is None and "not evaluated" in missing["note"]
    assert speed["residual"]["speed"] == pytest.approx(1.0) and speed["within_tolerance"] is False
    assert speed["normalised_error"] == pytest.approx(2.0)
    assert speed_t["residual"]["speed"] == pytest.approx(0.0)
    assert dv["residual"]["delta_v"] == pytest.approx(1.0) and dv["within_tolerance"]


def test_energy_of_an_impact_and_of_one_vehicle():
    result = straight_result()
    result.impacts[0]["energy_dissipated"] = 50_000.0
    result.impacts[0]["bodies"][0]["deformation_energy"] = 20_000.0
    result.impacts[0]["bodies"][1]["deformation_energy"] = 30_000.0
    case = case_with({"energy": [{"energy": "60 kJ", "tolerance": "5 kJ"},
                                 {"vehicle": 1, "energy": "28 kJ", "tolerance": "4 kJ", "label": "CRASH3"},
                                 {"impact": 2, "energy": "10 kJ", "tolerance": "1 kJ"}]})
    total, share, missing = compare_evidence(case, result)
    assert total["kind"] == "energy" and total["path"] == "evidence.energy[0]"
    assert total["residual"]["energy"] == pytest.approx(-10_000.0)
    assert total["normalised_error"] == pytest.approx(2.0) and total["within_tolerance"] is False
    assert share["residual"]["energy"] == pytest.approx(2_000.0) and share["within_tolerance"]
    assert missing["normalised_error"] is None and "no impact 2" in missing["note"]


def test_energy_evidence_asks_for_an_energy():
    with pytest.raises(Exception) as err:
        case_with({"energy": [{"energy": "60 km/h", "tolerance": "5 kJ"}]})
    assert "evidence.energy[0].energy" in str(err.value) and "an energy" in str(err.value)


def test_intermediate_positions_with_and_without_time():
    case = case_with({"positions": [
        {"vehicle": 0, "position": [7.0, 0.3]},
        {"vehicle": 0, "time": "0.5 s", "position": [5.0, 0.0], "heading": "0 deg"},
    ]})
    closest, timed = compare_evidence(case, straight_result())
    assert closest["residual"]["distance"] == pytest.approx(0.3)
    assert closest["simulated"]["time"] == pytest.approx(0.7)
    assert timed["residual"]["distance"] == pytest.approx(0.0, abs=1e-9)
    assert timed["residual"]["heading"] == pytest.approx(0.0)


def test_tire_mark_against_wheel_paths():
    # wheel FL of vehicle 0 at body (1.2, 0.75): its path is y = 0.75
    case = case_with({"tire_marks": [{"vehicle": 0, "wheel": "fl", "points": [[3, 0.85], [8, 0.75]], "tolerance": "0.2 m"},
                                     {"vehicle": 0, "points": [[3, -0.75], [8, -0.70]]}]})
    fl, best = compare_evidence(case, straight_result())
    assert fl["residual"]["distance"] == pytest.approx(0.1)
    assert fl["within_tolerance"]
    assert best["simulated"]["wheel"] in ("fr", "rr")
    assert best["residual"]["distance"] == pytest.approx(0.05)


def test_no_history_gives_not_evaluated():
    case = case_with({"positions": [{"vehicle": 0, "position": [1, 1]}]})
    result = straight_result()
    result.history = {}
    (item,) = compare_evidence(case, result)
    assert item["within_tolerance"] is None and "no recorded history" in item["note"]


def test_trajectory_error_normalisation():
    # vehicle 0: impact at the origin, reference rest 10 m away, rotation 20 deg;
    # simulated rest 0.5 m off and 2 deg off
    case = case_with({"rest": [{"vehicle": 0, "position": [10, 0], "heading": "20 deg"}]})
    result = straight_result(rest0=(10.5, 0.0, math.radians(22)))
    te = trajectory_error(case, result)
    d_xy = 0.5 / 10.0
    d_psi = math.radians(2) / math.radians(20)
    assert te["vehicles"][0]["delta_xy"] == pytest.approx(d_xy)
    assert te["vehicles"][0]["delta_psi"] == pytest.approx(d_psi)
    assert te["delta_T"] == pytest.approx(math.sqrt((d_xy**2 + d_psi**2) / 2))
    assert te["percent"] == pytest.approx(100 * te["delta_T"])


def test_trajectory_error_guards_small_motions():
    # reference rest 0.2 m from the impact, rotation 1 deg: the guards s_min, dpsi_min apply
    case = case_with({"rest": [{"vehicle": 0, "position": [0.2, 0], "heading": "1 deg"}]})
    result = straight_result(rest0=(0.7, 0.0, math.radians(3)))
    te = trajectory_error(case, result)
    assert te["vehicles"][0]["s"] == 1.0
    assert te["vehicles"][0]["dpsi"] == pytest.approx(DPSI_MIN)
    assert te["vehicles"][0]["delta_xy"] == pytest.approx(0.5)


def test_evaluate_evidence_summary():
    case = case_with(base()["evidence"])
    ev = evaluate_evidence(case, straight_result())
    assert ev["summary"]["items"] == len(ev["items"]) == 4
    assert ev["trajectory_error"]["delta_T"] is not None
