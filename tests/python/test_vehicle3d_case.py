"""The 3D vehicle model at the case-file edge: `dynamics: 3d`, the `body3d` section and the
`terrain` section (grid, ESRI ASCII grid, mesh, point cloud), their units, their errors and
the 3D columns of the time series."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from crashrecon.case import parse_case
from crashrecon.compile import compile_case
from crashrecon.engine import simulate
from crashrecon.errors import CaseError
from crashrecon.output.timeseries import timeseries_table
from crashrecon.terrain import rasterize_mesh, read_ascii_grid
from crashrecon.vehicles import VehicleDatabase


def car(**extra):
    v = {
        "name": "car", "mass": "1500 kg", "cg_to_front_axle": "1.2 m", "wheelbase": "2.7 m",
        "track_front": "1.5 m", "track_rear": "1.5 m", "cg_height": "0.55 m",
        "length": "4.5 m", "width": "1.8 m", "front_overhang": "0.9 m",
        "initial": {"x": "0 m", "y": "0 m", "heading": "0 deg", "speed": "0 km/h"},
    }
    v.update(extra)
    return v


def case(vehicle, **extra):
    data = {"schema": "crashrecon/1", "vehicles": [vehicle], "contact": {"enabled": False},
            "simulation": {"t_max": "5 s"}}
    data.update(extra)
    return data


def simulate_case(c):
    return simulate(compile_case(c))


def parse(data, source=None):
    c = parse_case(data, vehicle_db=VehicleDatabase("/nonexistent"))
    if source is not None:
        c._source = str(source)
    return c


def test_a_3d_vehicle_compiles_with_its_suspension_in_si_units():
    c = parse(case(car(dynamics="3d", body3d={"roll_inertia": "500 kg m^2", "front": {"anti_roll_rate": "20 kN/m", "spring_rate": "180 lbf/in", "roll_centre_height": "5 cm"}})))
    spec = compile_case(c)
    v = spec["vehicles"][0]
    assert v["model"] == "3d"
    assert v["body3d"]["front"]["anti_roll_rate"] == pytest.approx(20_000.0)
    assert v["body3d"]["front"]["spring_rate"] == pytest.approx(180 * 4.4482216152605 / 0.0254)
    assert v["body3d"]["front"]["roll_centre_height"] == pytest.approx(0.05)
    assert v["body3d"]["roll_inertia"] == 500.0
    assert v["body3d"]["rear"]["spring_rate"] is None  # estimated by the core


def test_a_planar_vehicle_spec_carries_no_3d_fields():
    spec = compile_case(parse(case(car())))
    assert "model" not in spec["vehicles"][0] and "body3d" not in spec["vehicles"][0]
    assert "terrain" not in spec


def test_body3d_without_dynamics_3d_is_refused_at_its_field():
    with pytest.raises(CaseError) as err:
        parse(case(car(body3d={"front": {"anti_roll_rate": "1 kN/m"}})))
    assert "vehicles[0].body3d" in err.value.paths
    assert "dynamics: 3d" in err.value.message_for("vehicles[0].body3d")


def test_a_ragged_terrain_grid_is_refused_at_its_row(tmp_path):
    grid = {"origin": ["0 m", "0 m"], "spacing": ["1 m", "1 m"], "heights": [[0, 0, 0], [0, 0]]}
    with pytest.raises(CaseError) as err:
        parse(case(car(dynamics="3d"), terrain={"grid": grid}))
    assert "terrain.grid.heights[1]" in err.value.paths


def test_a_core_refusal_of_the_suspension_names_the_case_field():
    # the CG must lie between the ground clearance and the roof: checked by the core
    c = parse(case(car(dynamics="3d", body3d={"body_height": "0.5 m"})))
    with pytest.raises(CaseError) as err:
        compile_case(c)
    assert any(p.startswith("vehicles[0].body3d") for p in err.value.paths), err.value.render()


def test_the_cli_check_of_a_bad_3d_case_exits_2_without_a_traceback(tmp_path):
    import yaml

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(case(car(body3d={"body_height": "1.4 m"}))))
    run = subprocess.run([sys.executable, "-m", "crashrecon.cli", "check", str(path)], capture_output=True, text=True)
    assert run.returncode == 2, run.stderr
    assert "vehicles[0].body3d" in run.stderr and "Traceback" not in run.stderr


def _slope_asc(path: Path, slope: float, nx: int = 41, ny: int = 21, cell: float = 0.5) -> None:
    # rows from north to south, heights z = slope * x at the cell centres
    x = -10.0 + cell * (np.arange(nx) + 0.5)
    rows = [" ".join(f"{slope * xi:.6f}" for xi in x) for _ in range(ny)]
    path.write_text(f"ncols {nx}\nnrows {ny}\nxllcorner -10\nyllcorner -5\ncellsize {cell}\nNODATA_value -9999\n" + "\n".join(rows) + "\n")


def test_an_ascii_grid_is_read_with_cell_centres_and_rows_from_the_south(tmp_path):
    path = tmp_path / "t.asc"
    path.write_text("ncols 3\nnrows 2\nxllcorner 100\nyllcorner 200\ncellsize 2\n1 2 3\n4 5 6\n")
    origin, spacing, z = read_ascii_grid(path)
    assert origin == (101.0, 201.0) and spacing == (2.0, 2.0)
    assert z.tolist() == [[4, 5, 6], [1, 2, 3]]  # the file's last row is the southernmost


def test_a_braked_3d_car_on_a_10_percent_slope_from_an_ascii_grid_stays_and_an_unbraked_one_rolls_downhill(tmp_path):
    _slope_asc(tmp_path / "slope.asc", -0.1)  # falling towards +X
    terrain = {"file": "slope.asc"}
    moved = {}
    for braked in (True, False):
        inputs = {"brake": {"at": ["0 s"], "value": [1.0]}} if braked else {}
        c = parse(case(car(dynamics="3d", inputs=inputs), terrain=terrain), source=tmp_path / "case.yaml")
        r = simulate_case(c)
        moved[braked] = r.vehicles[0]["rest_pose"][0]
    assert abs(moved[True]) < 0.02
    assert moved[False] > 1.0  # downhill is +X


def test_a_terrain_file_that_is_missing_or_bad_is_refused_at_terrain_file(tmp_path):
    for name, text in (("none.asc", None), ("bad.asc", "ncols 2\nnrows 2\ncellsize 1\n1 2 3\n")):
        if text is not None:
            (tmp_path / name).write_text(text)
        c = parse(case(car(dynamics="3d"), terrain={"file": name}), source=tmp_path / "case.yaml")
        with pytest.raises(CaseError) as err:
            compile_case(c)
        assert err.value.paths == ["terrain.file"], err.value.render()


def test_a_mesh_is_rasterised_to_the_plane_it_describes():
    # two triangles of the plane z = 0.2 x − 0.1 y over [0, 4] × [0, 2]
    v = np.array([[0, 0, 0], [4, 0, 0.8], [4, 2, 0.6], [0, 2, -0.2]], float)
    f = np.array([[0, 1, 2], [0, 2, 3]])
    origin, spacing, z = rasterize_mesh(v, f, 0.5)
    xs = origin[0] + spacing[0] * np.arange(z.shape[1])
    ys = origin[1] + spacing[1] * np.arange(z.shape[0])
    gx, gy = np.meshgrid(xs, ys)
    assert np.allclose(z, 0.2 * gx - 0.1 * gy, atol=1e-12)


def test_an_obj_mesh_and_a_las_point_cloud_give_the_terrain_of_their_surface(tmp_path):
    laspy = pytest.importorskip("laspy")
    pytest.importorskip("trimesh")
    # a 0.3 m step at x = 5 m on the mesh (a kerb), a tilted plane in the cloud
    (tmp_path / "kerb.obj").write_text(
        "v -5 -5 0\nv 5 -5 0\nv 5 5 0\nv -5 5 0\nv 5 -5 0.3\nv 15 -5 0.3\nv 15 5 0.3\nv 5 5 0.3\n"
        "f 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\n")
    c = parse(case(car(dynamics="3d"), terrain={"file": "kerb.obj", "spacing": "0.25 m"}), source=tmp_path / "case.yaml")
    grid = compile_case(c)["terrain"]["grid"]
    z = np.array(grid["heights"])
    xs = grid["origin"][0] + grid["spacing"][0] * np.arange(z.shape[1])
    assert np.all(z[:, xs < 4.99] == 0.0) and np.all(z[:, xs >= 5.0] == pytest.approx(0.3))

    rng = np.random.default_rng(0)
    pts = rng.uniform([-10, -10], [10, 10], size=(2000, 2))
    header = laspy.LasHeader(point_format=3, version="1.2")
    header.scales = np.array([0.001, 0.001, 0.001])
    header.offsets = np.array([1000.0, 2000.0, 0.0])
    las = laspy.LasData(header)
    las.x = pts[:, 0] + 1000.0
    las.y = pts[:, 1] + 2000.0
    las.z = 0.05 * pts[:, 0] + 100.0
    las.write(tmp_path / "survey.las")
    terrain = {"file": "survey.las", "spacing": "1 m", "offset": ["1000 m", "2000 m"], "elevation_offset": "100 m"}
    grid = compile_case(parse(case(car(dynamics="3d"), terrain=terrain), source=tmp_path / "case.yaml"))["terrain"]["grid"]
    z = np.array(grid["heights"])
    xs = grid["origin"][0] + grid["spacing"][0] * np.arange(z.shape[1])
    inner = (xs > -8) & (xs < 8)
    rows = slice(3, z.shape[0] - 3)
    # linear interpolation of points on a plane is the plane (to the file's 1 mm resolution)
    assert np.allclose(z[rows][:, inner], 0.05 * xs[inner], atol=2e-3)


def test_the_time_series_of_a_3d_case_carries_roll_pitch_heave_and_travel():
    c = parse(case(car(dynamics="3d", initial={"x": "0 m", "y": "0 m", "heading": "0 deg", "speed": "40 km/h"},
                       inputs={"brake": {"at": ["0 s", "0.3 s"], "value": [0.0, 1.0]}})))
    r = simulate_case(c)
    table = timeseries_table(r)
    pitch = table["pitch_deg"]
    assert np.nanmax(pitch) > 1.0  # the nose dives under braking (ISO 8855: + nose down)
    assert table["heave_m"][0] == pytest.approx(0.55)
    assert {"roll_deg", "travel_fl_m", "travel_rr_m"} <= set(table)
    planar = timeseries_table(simulate_case(parse(case(car()))))
    assert "heave_m" not in planar
    assert math.isfinite(float(np.nanmax(table["travel_fl_m"])))


def test_a_terrain_file_outside_the_case_folder_is_refused():
    for bad in ("/etc/hosts.asc", "../up.asc", "a/../../b.obj", "x.txt"):
        with pytest.raises(CaseError) as err:
            parse(case(car(dynamics="3d"), terrain={"file": bad}))
        assert "terrain.file" in err.value.paths, bad


def test_the_schema_states_the_cores_3d_estimates_and_grid_limit():
    # the defaults live in the core (vehicle3d.rs); the case schema's texts must say the same
    from crashrecon import _core
    from crashrecon.case_body3d import AxleSuspension, Body3d
    from crashrecon.terrain import MAX_NODES_PER_SIDE

    d = _core.VEHICLE3D_DEFAULTS
    text = " ".join(f.description for m in (AxleSuspension, Body3d) for f in m.model_fields.values())
    assert f"{d['roll_inertia_share']:.3f} x the yaw inertia" in text
    assert f"{d['pitch_inertia_share']:.3f} x the yaw inertia" in text
    assert f"ride frequency of {d['ride_frequency_hz']:g} Hz" in text
    assert f"damping ratio {d['damping_ratio']:g}" in text
    assert f"{d['tire_rate_n_per_m'] / 1000:.0f} kN/m" in text
    assert f"{d['bump_travel_m']:g} m" in text and f"{d['bump_rate_factor']:g} x the spring rate" in text
    assert f"{d['body_height_m']:g} m" in text and f"{d['ground_clearance_m']:g} m" in text
    assert f"default: {d['body_friction']:g}" in text
    assert MAX_NODES_PER_SIDE == _core.TERRAIN_MAX_GRID_NODES_PER_SIDE


def test_the_run_off_road_example_crosses_the_kerb_rolls_on_the_embankment_and_rests_on_the_field():
    from crashrecon.case import load_case

    example = Path(__file__).resolve().parents[2] / "examples" / "3d" / "run-off-road.yaml"
    r = simulate(compile_case(load_case(example)))
    h = r.history
    assert r.status == "at_rest"
    roll = np.degrees(h["roll"][0])
    heave = h["heave"][0]
    # the field lies 1.5 m below the road: the CG ends at the ride height above it
    assert heave[-1] == pytest.approx(-1.5 + 0.55, abs=0.03)
    assert r.vehicles[0]["rest_pose"][1] < -8.5  # beyond the embankment's foot
    assert 15.0 < np.max(np.abs(roll)) < 60.0  # rolls on the slope, does not roll over
    assert abs(roll[-1]) < 1.0
    # the kerb strike: on the verge (kerb edge y = -3.5 m, embankment from -5.5 m) the CG
    # stands higher than on the road, by at least half the kerb's 12 cm
    on_verge = h["pose"][0][:, 1] > -5.5
    assert np.max(heave[on_verge]) > 0.55 + 0.06


def test_terrain_primitives_build_the_crown_kerb_ditch_and_ramp_they_describe():
    shapes = {"min": ["-10 m", "-12 m"], "max": ["60 m", "8 m"], "spacing": "0.5 m", "from": ["0 m", "0 m"], "to": ["10 m", "0 m"],
              "items": [{"kind": "crown", "width": "7 m", "height": "8 cm"},
                        {"kind": "kerb", "offset": "-3.5 m", "height": "12 cm"},
                        {"kind": "ditch", "offset": "-7 m", "depth": "1 m", "width": "3 m"},
                        {"kind": "ramp", "at": "30 m", "length": "5 m", "height": "0.5 m"}]}
    grid = compile_case(parse(case(car(dynamics="3d"), terrain={"shapes": shapes})))["terrain"]["grid"]
    z = np.array(grid["heights"])
    assert grid["origin"] == [-10.0, -12.0] and grid["spacing"] == [0.5, 0.5]

    def at(x, y):
        return z[int(round((y + 12) / 0.5)), int(round((x + 10) / 0.5))]

    assert at(0, 0) == pytest.approx(0.08)  # crown on the axis
    assert at(0, 3.0) == pytest.approx(0.08 * (1 - (6 / 7) ** 2))  # parabola, 0.5 m from the edge
    assert at(0, -3.5) == pytest.approx(0.06)  # half-way up the kerb's one-cell ramp
    assert at(0, -5.0) == pytest.approx(0.12)  # on the verge beyond the kerb
    assert at(0, -7.0) == pytest.approx(0.12 - 1.0)  # the ditch's bottom
    assert at(45, 0) == pytest.approx(0.58)  # after the ramp


def test_terrain_primitives_refuse_a_crown_without_width_and_a_degenerate_axis():
    box = {"min": ["0 m", "0 m"], "max": ["10 m", "10 m"]}
    with pytest.raises(CaseError) as err:
        parse(case(car(dynamics="3d"), terrain={"shapes": {**box, "items": [{"kind": "crown", "height": "5 cm"}]}}))
    assert err.value.paths == ["terrain.shapes.items[0].width"]
    with pytest.raises(CaseError) as err:
        parse(case(car(dynamics="3d"), terrain={"shapes": {**box, "from": ["1 m", "1 m"], "to": ["1 m", "1 m"],
                                                           "items": [{"kind": "bank", "angle": "2 deg"}]}}))
    assert err.value.paths == ["terrain.shapes.to"]
