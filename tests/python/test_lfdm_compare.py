"""The LFDM side-by-side benchmark (`benchmarks/lfdm_compare.py`): its crashrecon Sedan spec,
its reading of LFDM's driver inputs and its steering sign, checked against LFDM itself.

Skipped without the peer at `REPO/../shared/peers/lfdm`; the LFDM run needs g++ (about 6 s
to build LFDM's 24-DoF model).
"""

from __future__ import annotations

import importlib.util
import json
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from case_helpers import requires_core

REPO = Path(__file__).resolve().parents[2]
WVM = REPO.parent / "shared" / "peers" / "lfdm" / "wheeled_vehicle_models"

pytestmark = [
    requires_core,
    pytest.mark.skipif(not WVM.is_dir(), reason=f"LFDM peer not at {WVM}"),
]


@pytest.fixture(scope="module")
def lc():
    spec = importlib.util.spec_from_file_location("lfdm_compare", REPO / "benchmarks" / "lfdm_compare.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def sedan(lc):
    return lc.lfdm_params(WVM / "24dof" / "data" / "json" / "Sedan")


def test_sedan_specs_validate_and_carry_the_lfdm_totals(lc, sedan):
    from crashrecon import _core

    v = sedan["vehicle"]
    for model in ("3d", "planar"):
        veh = lc.crashrecon_vehicle(sedan, model)
        _core.validate(json.dumps({"vehicles": [veh]}))
        # total mass: sprung + four unsprung corners (1671.26 + 4 × 54.543 kg)
        assert veh["mass"] == pytest.approx(v["m"] + 2 * v["muf"] + 2 * v["mur"], rel=1e-12)
        assert veh["mass"] == pytest.approx(1889.432, abs=1e-9)
    b3 = lc.crashrecon_vehicle(sedan, "3d")["body3d"]
    # roll centres above ground = sprung CG height − LFDM's height below the CG
    assert b3["front"]["roll_centre_height"] == pytest.approx(0.87238 - 0.41377, abs=1e-12)
    assert b3["rear"]["roll_centre_height"] == pytest.approx(0.87238 - 0.39577, abs=1e-12)
    assert b3["front"]["spring_rate"] == sedan["suspension"]["ks"]
    assert b3["front"]["tire_rate"] == sedan["tmeasy"]["kt"]


def test_static_corner_loads_of_the_3d_sedan_sum_to_its_weight(lc, sedan):
    from crashrecon import _core

    veh = lc.crashrecon_vehicle(sedan, "3d")
    spec = {"vehicles": [veh], "road": {"mu": 1.0}, "contact": {"enabled": False}, "options": {"t_max": 0.1}}
    _res, hist = _core.simulate(json.dumps(spec))
    loads = np.asarray(hist["wheel_load"])[0, 0]
    g = 9.81  # crashrecon_core::G (and LFDM's)
    assert loads.sum() == pytest.approx(veh["mass"] * g, rel=1e-9)
    # a = b for the Sedan: four equal corners, each LFDM's static tire load m g b / 2L + muf g
    assert loads == pytest.approx([1671.26 * g / 4 + 54.543 * g] * 4, rel=1e-9)


def test_driver_input_parsing_and_steer_mapping_by_hand(lc, sedan, tmp_path):
    drv = lc.read_driver_input(WVM / "24dof" / "data" / "input" / "steer.txt")
    assert drv["time"][0] == 0.0 and drv["time"][-1] == 15.0 and len(drv["time"]) == 151
    k = int(np.nonzero(np.isclose(drv["time"], 5.5))[0][0])
    # steer.txt row "5.5 0.29389262614623657 0.2 0.0": δ = 0.29389262614623657 × 0.69 rad
    assert drv["steering"][k] == 0.29389262614623657 and drv["throttle"][k] == 0.2
    assert lc.road_wheel_angle(drv["steering"][k], sedan["vehicle"]["maxSteer"]) == pytest.approx(
        0.2027859120409032, abs=1e-15)
    # a repeated time (as long_sine*.txt have) is kept once, the times strictly increasing
    f = tmp_path / "dup.txt"
    f.write_text("0 0 0 0\n1.0 0.1 0.5 0\n1.0 0.1 0.5 0\n2.0\t-0.2  0 0.3\n", encoding="utf-8")
    d = lc.read_driver_input(f)
    assert list(d["time"]) == [0.0, 1.0, 2.0] and list(d["braking"]) == [0.0, 0.0, 0.3]
    assert np.all(np.diff(lc.read_driver_input(WVM / "24dof" / "data" / "input" / "long_sine4.txt")["time"]) > 0)


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ not found: LFDM cannot be built")
def test_left_ramp_steer_turns_left_and_rolls_the_same_way_in_lfdm_and_crashrecon_3d(lc, sedan, tmp_path):
    # build LFDM's 24-DoF model with this project's driver (-O1: quicker to build)
    root = tmp_path / "wheeled_vehicle_models"
    shutil.copytree(WVM, root)
    exe = tmp_path / "lfdm24"
    subprocess.run(["g++", "-O1", "-std=c++17", "-DLFDM_DOF=24", "-I24dof", "-Iutils", "-Ithird_party",
                    "-o", str(exe), str(REPO / "benchmarks" / "lfdm" / "lfdm_run.cpp"), "24dof/dof24.cpp",
                    "24dof/dof24_halfImplicit.cpp", "utils/utils.cpp"], cwd=root, check=True, capture_output=True)
    d = root / "24dof" / "data" / "json" / "Sedan"
    inp = root / "24dof" / "data" / "input" / "st4_left.txt"
    out = tmp_path / "st4_left.csv"
    subprocess.run([str(exe), str(d / "vehicle.json"), str(d / "tmeasy.json"), str(d / "suspension.json"), "tm",
                    str(inp), str(out), "1"], check=True, capture_output=True)
    lfdm = lc.lfdm_series(lc.read_lfdm_csv(out))
    drv = lc.read_driver_input(inp)
    spec = lc.crashrecon_scenario(lc.crashrecon_vehicle(sedan, "3d"), drv, sedan["vehicle"]["maxSteer"], lfdm,
                                  float(drv["time"][-1]), lc.start_time(lfdm))
    cr = lc.run_crashrecon(spec)
    assert cr["status"] == "time_limit"
    # st4_left: steering +0.5 (LFDM's units) at 17 s, the peak of the ramp
    t = 17.0
    assert np.interp(t, drv["time"], drv["steering"]) == 0.5
    lf_r, cr_r = (float(np.interp(t, s["time"], s["yaw_rate"])) for s in (lfdm, cr))
    lf_roll, cr_roll = (float(np.interp(t, s["time"], s["roll"])) for s in (lfdm, cr))
    # positive steering turns LEFT in LFDM (whatever its README says), and crashrecon agrees
    assert lf_r > 0.2 and cr_r > 0.2, (lf_r, cr_r)
    assert math.copysign(1, lf_roll) == math.copysign(1, cr_roll) == 1.0, (lf_roll, cr_roll)
    # and the two cars are on the same side of the road, to the left of the start line
    assert float(np.interp(18.0, lfdm["time"], lfdm["y"])) > 1.0 and float(np.interp(18.0, cr["time"], cr["y"])) > 1.0
