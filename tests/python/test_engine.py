"""The Python facade of the engine: physics through the binding, array shapes, batch
determinism across thread counts, and error mapping."""

from __future__ import annotations

import copy
import math
import threading

import numpy as np
import pytest

engine = pytest.importorskip("crashrecon.engine", reason="crashrecon._core is not built")

G = 9.81


def car(x=0.0, y=0.0, heading=0.0, speed=15.0, **extra):
    v = {
        "name": "car",
        "mass": 1500.0,
        "yaw_inertia": 2400.0,
        "cg_to_front_axle": 1.2,
        "wheelbase": 2.7,
        "track_front": 1.5,
        "track_rear": 1.5,
        "cg_height": 0.55,
        "outline": {"rectangle": {"length": 4.5, "width": 1.8, "front_overhang": 0.9}},
        "tires": [{"alpha_max": 0.15}],
        "rolling_resistance": 0.012,
        "initial": {"x": x, "y": y, "heading": heading, "speed": speed},
    }
    v.update(extra)
    return v


def two_car_spec():
    c1 = car(-2.3, 0.0, 0.0, 15.0, inputs={"brake": [{"at": [0.0, 0.5], "value": [0.0, 0.8]}]})
    c2 = car(0.9, 1.0, math.radians(120), 8.0, inputs={"brake": [{"at": [0.0], "value": [0.6]}]})
    return {
        "vehicles": [c1, c2],
        "road": {"mu": 0.8},
        "impacts": [
            {"vehicle": 0, "partner": {"vehicle": 1}, "time": 0.0, "point": [0.0, 0.1],
             "plane_angle": math.radians(120), "restitution": 0.15, "friction": 0.5}
        ],
        "options": {"t_max": 30.0},
    }


def test_skid_distance_matches_v2_over_2mug_through_python():
    spec = {"vehicles": [car(speed=20.0, inputs={"brake": [{"at": [0.0], "value": [1.0]}]})],
            "road": {"mu": 0.7}}
    r = engine.simulate(spec)
    assert r.status == "at_rest"
    expected = 20.0**2 / (2 * 0.7 * G)
    assert r.vehicles[0]["path_length"] == pytest.approx(expected, rel=0.01)


def test_history_arrays_have_documented_shapes():
    r = engine.simulate(two_car_spec())
    h = r.history
    t = h["time"].shape[0]
    assert t > 10
    assert h["pose"].shape == (2, t, 3)
    assert h["velocity"].shape == (2, t, 3)
    for key in ("wheel_load", "wheel_force_long", "wheel_force_lat", "slip_angle"):
        assert h[key].shape == (2, t, 4) and h[key].dtype == np.float64
    for key in ("sliding", "locked"):
        assert h[key].shape == (2, t, 4) and h[key].dtype == np.bool_
    assert h["steer"].shape == (2, t)
    # last record is the rest pose
    np.testing.assert_array_equal(h["pose"][:, -1, :], r.rest_poses)
    assert len(r.geometry["vehicles"][0]["outline_b"]) == 4


def test_impact_record_conserves_momentum_through_python():
    r = engine.simulate(two_car_spec())
    im = r.impacts[0]
    before = sum(1500.0 * np.array(b["velocity_before"][:2]) for b in im["bodies"])
    after = sum(1500.0 * np.array(b["velocity_after"][:2]) for b in im["bodies"])
    np.testing.assert_allclose(before, after, rtol=1e-12, atol=1e-9)
    assert im["energy_dissipated"] >= 0.0
    assert im["kind"] in ("full", "sliding")


def test_batch_rows_match_single_runs_and_do_not_depend_on_threads():
    spec = two_car_spec()
    paths = ["vehicles[0].initial.speed", "impacts[0].restitution", "road.mu"]
    rng = np.random.default_rng(7)
    values = np.column_stack([rng.uniform(10, 20, 16), rng.uniform(0, 0.3, 16), rng.uniform(0.6, 0.9, 16)])
    one = engine.batch(spec, paths, values, threads=1)
    two = engine.batch(spec, paths, values, threads=2)
    for key in ("rest_pose", "delta_v", "energy", "rest_time", "path_length", "final_velocity"):
        assert one[key].tobytes() == two[key].tobytes(), key
    s = copy.deepcopy(spec)
    s["vehicles"][0]["initial"]["speed"] = float(values[3, 0])
    s["impacts"][0]["restitution"] = float(values[3, 1])
    s["road"]["mu"] = float(values[3, 2])
    single = engine.simulate(s)
    np.testing.assert_array_equal(one["rest_pose"][3], single.rest_poses)
    np.testing.assert_array_equal(one["final_velocity"][3], [v["final_velocity"] for v in single.vehicles])
    assert one["rest_pose"].shape == (16, 2, 3) and one["final_velocity"].shape == (16, 2, 3)
    assert one["delta_v"].shape[0] == 16 and one["delta_v"].shape[2] == 2


def test_batch_flags_bad_rows_and_rejects_bad_paths():
    spec = two_car_spec()
    out = engine.batch(spec, ["vehicles[0].mass"], [[1500.0], [-1.0]])
    assert list(out["status"]) == [0, 3]
    assert "vehicles[0].mass" in out["error"][1]
    with pytest.raises(engine.ModelError) as err:
        engine.batch(spec, ["vehicles[5].mass"], [[1500.0]])
    assert "vehicles[5]" in str(err.value)


def test_invalid_model_raises_model_error_with_field():
    spec = {"vehicles": [car(mass=-1200.0)]}
    with pytest.raises(engine.ModelError) as err:
        engine.validate(spec)
    assert err.value.field == "vehicles[0].mass"
    assert "-1200" in err.value.message
    with pytest.raises(engine.ModelError):
        engine.simulate({"vehicles": [car(speed=float("nan"))]})


def test_simulation_releases_the_gil():
    # while a worker thread is inside a long batch, the main thread keeps running Python
    # code only if the engine released the GIL
    spec = two_car_spec()
    values = np.tile([[15.0]], (400, 1))
    inside = threading.Event()
    done = threading.Event()

    def work():
        inside.set()
        engine.batch(spec, ["vehicles[0].initial.speed"], values, threads=1)
        done.set()

    import time

    t = threading.Thread(target=work)
    t.start()
    inside.wait()
    start = last = time.perf_counter()
    longest_gap = 0.0
    while not done.is_set():
        now = time.perf_counter()
        longest_gap = max(longest_gap, now - last)
        last = now
    t.join()
    duration = last - start
    # with the GIL held the main thread would stall for the whole batch
    assert duration > 0.05
    assert longest_gap < 0.5 * duration, f"main thread stalled {longest_gap:.3f} s of {duration:.3f} s"


def test_batch_final_velocity_is_the_separation_state_when_t_max_ends_the_run_after_the_impulse():
    spec = two_car_spec()
    spec["options"] = {**spec.get("options", {}), "t_max": 0.05}
    out = engine.batch(spec, ["vehicles[0].initial.speed"], [[15.0], [18.0]])
    single = engine.simulate({**spec, "vehicles": [{**spec["vehicles"][0], "initial": {**spec["vehicles"][0]["initial"], "speed": 18.0}},
                                                   spec["vehicles"][1]]})
    assert list(out["status"]) == [1, 1]  # time limit: still moving
    np.testing.assert_array_equal(out["final_velocity"][1], [v["final_velocity"] for v in single.vehicles])
    assert np.all(np.hypot(out["final_velocity"][:, :, 0], out["final_velocity"][:, :, 1]) > 0.5)
