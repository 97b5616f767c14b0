"""Brach's worked sideswipe (R.M. Brach, R.M. Brach & K.J. Pongetti, SAE 2014-01-0469,
"Example reconstruction"): the core's impulse step with Brach's law reproduces every printed
output, the case file ``examples/edr/brach-sideswipe.yaml`` reproduces it as a user writes it,
and a fit to the crossover's EDR alone recovers both pre-impact speeds (40.8 and 68.0 mph).
Also the case-file side of Brach's law (``impulse_ratio``) and of the inter-vehicle friction
range the core accepts."""

from __future__ import annotations

import math

import pytest

from case_helpers import EXAMPLES, base, problems_of, requires_core
from crashrecon.case import load_case, parse_case
from crashrecon.compile import compile_case, spec_paths
from crashrecon.vehicles import VehicleDatabase

NO_DB = VehicleDatabase("/nonexistent")
CASE = EXAMPLES / "edr" / "brach-sideswipe.yaml"
MPH = 0.44704


def test_transcribed_impulse_is_mass_times_velocity_change():
    # the transcription's own consistency: m1 ΔV1 = the printed impulse (Px, Py), to 0.1 %
    from crashrecon.validation.brach_worked import load_worked_example

    ex = load_worked_example()
    m1 = ex["vehicles"]["vehicle1"]["mass"]
    v0, v1 = ex["initial_velocity_ftps"]["vehicle1"], ex["final_velocity_ftps"]["vehicle1"]
    p = ex["results"]["impulse_lb_s"]
    assert math.isclose(m1 * (v1["vx"] - v0["vx"]), p["Px"], rel_tol=1e-3)
    assert math.isclose(m1 * (v1["vy"] - v0["vy"]), p["Py"], rel_tol=1e-3)


@requires_core
def test_core_impulse_with_brachs_e_and_impulse_ratio_reproduces_every_printed_output():
    from crashrecon.validation.brach_worked import golden_sideswipe

    g = golden_sideswipe()
    # velocities, impulse components, μ, μ₀ and energy loss: the paper prints 4-5 digits
    assert g["max_abs_error_pct"] < 0.2, g["rows"]
    # the 2-4 °/s yaw rates are small differences of large moments: within the band the
    # printed angles' last digit allows
    assert g["yaw_within_rounding"], [r for r in g["rows"] if "rounding_band" in r]
    assert g["sideswipe"] and g["impulse_ratio_fraction"] == pytest.approx(0.708, abs=1e-12)


@requires_core
def test_case_file_reproduces_the_printed_post_impact_velocities_and_departure_angles():
    from crashrecon.engine import simulate
    from crashrecon.validation.brach_worked import compare_impact, load_worked_example

    ex = load_worked_example()
    res = simulate(compile_case(load_case(CASE)))
    im = res.impacts[0]
    rows = {r["quantity"]: r for r in compare_impact(ex, im)}
    for q in ("vehicle 1 Vx (ft/s)", "vehicle 1 Vy (ft/s)", "vehicle 2 Vx (ft/s)", "vehicle 2 Vy (ft/s)",
              "impulse Pn (lb·s)", "impulse Pt (lb·s)", "energy loss (ft·lb)"):
        assert abs(rows[q]["error_pct"]) < 0.2, rows[q]
    # the departure directions the paper's Figure 14 shows: 167.4° and -8.1°, from the
    # printed post-impact velocities
    fin = ex["final_velocity_ftps"]
    for body, key in zip(im["bodies"], ("vehicle1", "vehicle2")):
        printed = math.degrees(math.atan2(fin[key]["vy"], fin[key]["vx"]))
        got = math.degrees(math.atan2(body["velocity_after"][1], body["velocity_after"][0]))
        assert got == pytest.approx(printed, abs=0.1)
    assert im["kind"] == "sliding" and im["sideswipe"]


@requires_core
def test_crossover_edr_is_met_by_the_printed_speeds():
    from crashrecon.engine import simulate
    from crashrecon.evidence import evaluate_evidence

    case = load_case(CASE)
    res = simulate(compile_case(case))
    report = evaluate_evidence(case, res)
    items = {i["path"]: i for i in report["items"]}
    assert set(items) == {"edr[0].speed[0]", "edr[0].delta_v"}
    for item in items.values():
        assert item["within_tolerance"], item
        assert item["normalised_error"] < 0.1, item
    # a single recorded channel is compared as that signed vehicle-frame component
    assert items["edr[0].delta_v"]["measured"]["component"] == "longitudinal"
    assert items["edr[0].delta_v"]["simulated"]["delta_v"] < 0


@requires_core
def test_fit_to_the_crossover_edr_alone_recovers_both_pre_impact_speeds():
    from crashrecon.reconstruct import reconstruct

    fit = reconstruct(CASE, seed=0, threads=1)
    v = fit.values
    # Brach: pickup 59.79 ft/s (40.8 mph), crossover 68.0 mph (the EDR's speed); the pickup's
    # speed is pinned only through the impulse by the crossover's Δv
    assert v["vehicles[0].initial.speed"] / MPH == pytest.approx(59.79 * 0.3048 / MPH, rel=0.01)
    assert v["vehicles[1].initial.speed"] / MPH == pytest.approx(68.0, rel=0.01)


def test_inter_vehicle_friction_up_to_5_is_accepted_as_in_the_core():
    data = base()
    data["impacts"][0]["friction"] = 3.1
    data["contact"]["friction"] = 5
    spec = compile_case(parse_case(data, vehicle_db=NO_DB))
    assert spec["impacts"][0]["friction"] == 3.1
    assert spec["contact"]["friction"] == 5


@pytest.mark.parametrize("where", ["impacts[0]", "contact"])
def test_friction_above_5_is_rejected_naming_the_field(where):
    data = base()
    (data["impacts"][0] if where == "impacts[0]" else data["contact"])["friction"] = 5.5
    err = problems_of(data)
    assert f"{where}.friction" in err.paths
    assert "5" in str(err)


def test_impulse_ratio_compiles_for_explicit_and_detected_impacts_and_is_absent_otherwise():
    data = base()
    data["impacts"][0]["impulse_ratio"] = 0.85
    data["contact"]["impulse_ratio"] = 0.9
    case = parse_case(data, vehicle_db=NO_DB)
    spec = compile_case(case)
    assert spec["impacts"][0]["impulse_ratio"] == 0.85
    assert spec["contact"]["impulse_ratio"] == 0.9
    # absent: the Kudlich-Slibar friction law, and the spec (so its hash) is as before
    plain = compile_case(parse_case(base(), vehicle_db=NO_DB))
    assert "impulse_ratio" not in plain["impacts"][0] and "impulse_ratio" not in plain["contact"]
    # a batch / sensitivity parameter path like any other coefficient
    assert spec_paths(case, "impacts[0].impulse_ratio") == ["impacts[0].impulse_ratio"]
    assert spec_paths(case, "contact.impulse_ratio") == ["contact.impulse_ratio"]


@pytest.mark.parametrize("value", [-0.1, 1.2])
def test_impulse_ratio_outside_0_to_1_is_rejected_naming_the_field(value):
    data = base()
    data["impacts"][0]["impulse_ratio"] = value
    err = problems_of(data)
    assert "impacts[0].impulse_ratio" in err.paths


@requires_core
def test_core_rejects_impulse_ratio_outside_0_to_1_naming_the_field():
    from crashrecon.engine import ModelError, simulate

    spec = compile_case(parse_case(base(), vehicle_db=NO_DB))
    spec["contact"]["impulse_ratio"] = 1.5
    with pytest.raises(ModelError, match=r"contact\.impulse_ratio"):
        simulate(spec)


def _sideswipe_case(**impact) -> dict:
    # two cars passing left side to left side, an oblique eccentric contact
    data = base()
    data["vehicles"][1]["initial"] = {"x": 4.0, "y": 1.7, "heading": "187 deg", "speed": "60 km/h"}
    data["impacts"] = [{"vehicle": "A", "partner": {"vehicle": "B"}, "time": "0 s", "point": [2.2, 0.85],
                        "plane_angle": "3 deg", "restitution": 0.1} | impact]
    data["evidence"] = {}
    data["free"] = []
    return data


@requires_core
def test_every_impact_record_says_full_or_sideswipe_with_mu_over_mu0():
    from crashrecon.engine import simulate

    records = {}
    for label, impact in [("sliding", {"friction": 0.2}), ("full", {"friction": 5.0}),
                          ("ratio", {"impulse_ratio": 0.7}), ("ratio1", {"impulse_ratio": 1.0})]:
        spec = compile_case(parse_case(_sideswipe_case(**impact), vehicle_db=NO_DB))
        im = simulate(spec).impacts[0]
        for key in ("critical_impulse_ratio", "impulse_ratio", "impulse_ratio_fraction", "sideswipe"):
            assert key in im, (label, key)
        records[label] = im
    # friction-limited sliding never reaches μ₀; the sticking one does
    assert records["sliding"]["sideswipe"] and records["sliding"]["impulse_ratio_fraction"] < 1
    assert not records["full"]["sideswipe"] and records["full"]["impulse_ratio_fraction"] >= 1 - 1e-9
    # given as μ/μ₀: recorded as given
    assert records["ratio"]["sideswipe"] and math.isclose(records["ratio"]["impulse_ratio_fraction"], 0.7, rel_tol=1e-9)
    assert not records["ratio1"]["sideswipe"] and math.isclose(records["ratio1"]["impulse_ratio_fraction"], 1.0, rel_tol=1e-9)
    assert records["ratio1"]["kind"] == "full" and records["ratio"]["kind"] == "sliding"
    # |μ| of a friction-limited impact is the friction
    assert math.isclose(abs(records["sliding"]["impulse_ratio"]), 0.2, rel_tol=1e-9)
