"""IIHS small-overlap validation (Brach, Brach & Pongetti, SAE 2014-01-0469): the data files
parse (the golden test of Brach's worked sideswipe is test_brach_worked_example.py), and the blind
barrier runs turn every car the measured way."""

from __future__ import annotations

import json
import math

import pytest

from case_helpers import requires_core
from crashrecon.validation.iihs import load_barrier_tests


def test_barrier_table_has_the_21_transcribed_rows_in_si():
    tests = load_barrier_tests()
    assert len(tests) == 21
    assert sum(t.outlier for t in tests) == 1 and sum(t.sideswipe for t in tests) == 19
    cf = next(t for t in tests if t.iihs_id == "CF11001")
    # 58.42 ft/s, 52.70 ft/s, 214 deg/s
    assert math.isclose(cf.v0, 58.42 * 0.3048) and math.isclose(cf.dvx, 52.70 * 0.3048)
    assert math.isclose(cf.omega, math.radians(214.0)) and cf.overlap == 0.20
    assert next(t for t in tests if t.iihs_id == "CF10003").pole_diameter == pytest.approx(0.254)


@requires_core
def test_blind_small_overlap_barrier_runs_yaw_the_measured_way(tmp_path):
    from crashrecon.validation.iihs import run_iihs, write_iihs_report

    rep = run_iihs()
    assert rep["tests_counted"] == 20
    wrong = [r["iihs_id"] for r in rep["barrier"] if not r["outlier"] and not r["yaw_sign_right"]]
    assert not wrong, wrong
    # every run is an impact with the barrier that takes out forward speed
    assert all(r["simulated"]["impulses"] >= 1 and r["simulated"]["dvx"] > 0 for r in rep["barrier"])
    paths = write_iihs_report(rep, tmp_path)
    assert json.loads(paths["json"].read_text())["statistics"] == json.loads(json.dumps(rep["statistics"]))
    assert "Golden test" in paths["markdown"].read_text()


def test_vehicle_to_vehicle_table_pairs_the_two_cars_of_each_test():
    from crashrecon.validation.iihs import load_vehicle_to_vehicle_tests

    pairs = load_vehicle_to_vehicle_tests()
    assert len(pairs) == 9
    assert all(a.iihs_id[:-1] == b.iihs_id[:-1] for a, b in pairs)
    # CF11011: the one non-sideswipe offset test, 28 %, 58.51 / 58.69 ft/s, 185.67 / 192.28 deg/s
    a, b = next(p for p in pairs if p[0].iihs_id == "CF11011a")
    assert a.overlap == pytest.approx(0.28) and not a.sideswipe
    assert a.v0 == pytest.approx(58.51 * 0.3048) and b.omega == pytest.approx(math.radians(192.28))
    assert sum(p[0].overlap is None for p in pairs) == 2  # the two 15 deg oblique tests


@requires_core
def test_like_cars_in_a_mirror_symmetric_small_overlap_crash_leave_alike_and_turn_to_the_struck_side():
    # two class records at (nearly) the same speed, left corners overlapping: the blind run
    # must give both the same |dV| and yaw rate, counter-clockwise, to within what the 0.2 %
    # speed difference of the test moves
    from crashrecon.validation.iihs import load_vehicle_to_vehicle_tests, run_vehicle_to_vehicle

    a, b = next(p for p in load_vehicle_to_vehicle_tests() if p[0].iihs_id == "CF11011a")
    sa, sb = run_vehicle_to_vehicle(a, b)
    assert sa["dv"] == pytest.approx(sb["dv"], rel=0.01)
    assert sa["omega"] == pytest.approx(sb["omega"], rel=0.01) and sa["omega"] > 0
