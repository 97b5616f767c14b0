"""The crush stiffness impact model from the case file: `impacts[].model: stiffness` with
CRASH3 A, B per face compiles to the core (units converted at the edge), the impulse model's
spec stays as it was, bad parameters are reported at their field, and a car driven into a
wall with B only crushes as far as the linear spring says (C = v sqrt(m / (B w))). Also the
other way of parameterising an impact, Brach's impulse ratio, as a sensitivity parameter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from case_helpers import base, problems_of, requires_core
from crashrecon.case import parse_case
from crashrecon.compile import compile_case
from crashrecon.vehicles import VehicleDatabase

NO_DB = VehicleDatabase("/nonexistent")


def _stiffness_impact(**over):
    data = base()
    data["impacts"][0] |= {"model": "stiffness",
                           "stiffness": {"width": "1.2 m", "faces": [{"a": "624 N/cm", "b": "23 N/cm^2"},
                                                                     {"a": "356 lbf/in", "b": "33 psi"}]}} | over
    return data


def test_stiffness_impact_compiles_in_si_and_the_impulse_impact_is_unchanged():
    spec = compile_case(parse_case(_stiffness_impact(), vehicle_db=NO_DB))
    im = spec["impacts"][0]
    assert im["model"] == "stiffness"
    st = im["stiffness"]
    assert st["width"] == pytest.approx(1.2) and st["stations"] == 6 and st["substep"] == pytest.approx(1e-4)
    assert st["faces"][0] == {"a": pytest.approx(62400.0), "b": pytest.approx(230000.0)}
    # 356 lbf/in = 62,345 N/m; 33 psi = 227,527 N/m^2
    assert st["faces"][1]["a"] == pytest.approx(356 * 4.4482216152605 / 0.0254, rel=1e-9)
    assert st["faces"][1]["b"] == pytest.approx(33 * 4.4482216152605 / 0.0254 ** 2, rel=1e-9)
    plain = compile_case(parse_case(base(), vehicle_db=NO_DB))["impacts"][0]
    assert "model" not in plain and "stiffness" not in plain


@pytest.mark.parametrize("change, path, words", [
    ({"stiffness": None}, "impacts[0].stiffness", "required with `model: stiffness`"),
    ({"impulse_ratio": 0.8}, "impacts[0].impulse_ratio", "not to `model: stiffness`"),
    ({"stiffness": {"width": "1 m", "faces": [{"a": 1, "b": 1}]}}, "impacts[0].stiffness.faces", "needs 2 entries"),
    ({"stiffness": {"width": "-1 m", "faces": [{"a": 1, "b": 1}, {"a": 1, "b": 1}]}}, "impacts[0].stiffness.width", ""),
    ({"stiffness": {"width": "1 m", "faces": [{"a": 1, "b": 0}, {"a": 1, "b": 1}]}}, "impacts[0].stiffness.faces[0].b", ""),
    ({"stiffness": {"width": "1 m", "stations": 0, "faces": [{"a": 1, "b": 1}, {"a": 1, "b": 1}]}},
     "impacts[0].stiffness.stations", ""),
])
def test_bad_stiffness_parameters_are_reported_at_their_field(change, path, words):
    data = _stiffness_impact()
    data["impacts"][0] |= change
    if change.get("stiffness", 0) is None:
        del data["impacts"][0]["stiffness"]
    err = problems_of(data)
    assert path in err.paths, err.paths
    assert words in str(err)


def test_stiffness_block_without_the_model_is_refused():
    data = _stiffness_impact()
    del data["impacts"][0]["model"]
    assert "impacts[0].stiffness" in problems_of(data).paths


@requires_core
def test_a_car_into_a_wall_crushes_as_far_as_the_linear_spring_says():
    from crashrecon.engine import simulate

    data = base()
    v0, m, b_n_m2, w = 13.0, 1500.0, 500_000.0, 1.5
    data["vehicles"] = [data["vehicles"][0] | {"initial": {"x": 0, "y": 0, "heading": "0 deg", "speed": f"{v0} m/s"}}]
    data["vehicles"][0].pop("inputs")
    data["impacts"] = [{"vehicle": "A", "partner": {"obstacle": "wall"}, "time": "0 s", "point": [2.5, 0.0],
                        "plane_angle": "90 deg", "restitution": 0.0, "friction": 0.0, "model": "stiffness",
                        "stiffness": {"width": f"{w} m", "substep": "20 us", "faces": [{"a": 0, "b": b_n_m2}]}}]
    data["evidence"] = {}
    data["free"] = []
    data["road"].pop("friction_zones")
    case = parse_case(data, vehicle_db=NO_DB)
    result = simulate(compile_case(case))
    pulse = result.impacts[0]["pulse"]
    omega = math.sqrt(b_n_m2 * w / m)
    assert pulse["max_crush_m"] == pytest.approx(v0 / omega, rel=0.01)
    assert pulse["time_of_max_crush_s"] == pytest.approx(math.pi / 2 / omega, rel=0.01)
    # plastic: the car stops at the wall; all its kinetic energy went into the face
    assert result.impacts[0]["bodies"][0]["delta_v_magnitude"] == pytest.approx(v0, rel=1e-3)
    assert pulse["crush_energy_j"][0] == pytest.approx(0.5 * m * v0 ** 2, rel=1e-3)
    assert max(pulse["residual_crush_m"][0]) == pytest.approx(v0 / omega, rel=0.01)


@requires_core
def test_the_report_lists_a_stiffness_impacts_contact_and_crush(tmp_path):
    from crashrecon.engine import simulate
    from crashrecon.output import write_report

    case = parse_case(_stiffness_impact(), vehicle_db=NO_DB)
    spec = compile_case(case)
    result = simulate(spec)
    pulse = result.impacts[0]["pulse"]
    html = write_report({"name": "stiffness"}, spec, result, tmp_path / "report.html").read_text(encoding="utf-8")
    assert "Crush stiffness impacts" in html
    assert f"{pulse['duration_s']:.3f}" in html and f"{max(pulse['normal_force_n']) / 1000:.0f}" in html


@requires_core
def test_the_schemas_stiffness_limits_are_the_cores():
    from crashrecon import _core, case

    for name in ("DEFAULT_STATIONS", "MAX_STATIONS", "DEFAULT_SUBSTEP_S", "MIN_SUBSTEP_S", "MAX_SUBSTEP_S"):
        assert getattr(case, f"STIFFNESS_{name}") == getattr(_core, f"STIFFNESS_{name}"), name


@requires_core
def test_brachs_impulse_ratio_is_a_sensitivity_parameter_by_case_path():
    # an impact given by mu/mu0 instead of friction: the study's `extra` parameter on
    # impacts[0].impulse_ratio reaches the engine (each level moves the rests), while the
    # friction it replaces is inert
    from crashrecon.sensitivity.oat import run_oat
    from crashrecon.sensitivity.study import prepare_case, study_from_dict, study_parameters

    data = base()
    data["impacts"][0]["impulse_ratio"] = 0.8
    data["contact"] = {"enabled": False}
    prepared = prepare_case(parse_case(data, vehicle_db=NO_DB))
    study = study_from_dict({"only": ["collision_velocities"],
                             "extra": [{"path": "impacts[0].impulse_ratio", "low": 0.5, "high": 1.0},
                                       {"path": "impacts[0].friction", "low": 0.2, "high": 1.0}]})
    params = study_parameters(study, [prepared])
    result = run_oat([prepared], params, levels=5)
    by_key = {s.parameter.key: s for s in result.series}
    ratio, friction = by_key["impacts[0].impulse_ratio"], by_key["impacts[0].friction"]
    spread = lambda s: float(np.ptp(s.rest_pose[:, 0, :2], axis=0).max())  # noqa: E731
    assert spread(ratio) > 0.05
    assert spread(friction) < 1e-9
