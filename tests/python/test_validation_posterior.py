"""Table 7 (issue 18): the posterior blind reconstruction of the RICSAC tests.

The sampler and priors are checked on twins whose evidence the model made itself at known
speeds (so the truth is known exactly), and the leave-one-out likelihood scales by their
definitions. The real-test figures are tracked by ``test_validation_ricsac.py``."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("crashrecon._core", reason="crashrecon._core is not built")

from crashrecon.validation import posterior as P  # noqa: E402
from crashrecon.validation.data import ROLES, load_tests  # noqa: E402
from crashrecon.validation.impulse_tables import separation_state  # noqa: E402
from crashrecon.validation.scenario import impulse_layout  # noqa: E402
from crashrecon.validation.settings import DEFAULT  # noqa: E402

COMMITTED = Path(__file__).resolve().parents[2] / "docs" / "validation" / "ricsac.json"


def _tests():
    return {t.number: t for t in load_tests()}


def _settings(**posterior):
    return dataclasses.replace(DEFAULT, posterior=dataclasses.replace(DEFAULT.posterior, **posterior))


def test_impulse_level_scale_is_the_birge_ratio_of_the_other_tests_in_the_statistics():
    fits = {1: {"chi2": 8.0, "dof": 2}, 2: {"chi2": 2.0, "dof": 2}, 3: {"chi2": 1000.0, "dof": 2},
            4: {"chi2": 500.0, "dof": 2}}
    in_stat = {1: True, 2: True, 3: True, 4: False}
    out = P.impulse_discrepancy(fits, 3, in_stat)
    assert out["chi2"] == 10.0 and out["dof"] == 4
    assert out["birge_ratio"] == pytest.approx(math.sqrt(10.0 / 4.0))
    # the test itself and tests outside the statistics never set their own scale
    assert P.impulse_discrepancy(fits, 1, in_stat)["chi2"] == 1002.0
    # a model that fits better than the data σ says keeps the data σ (ratio at least 1)
    small = {1: {"chi2": 0.5, "dof": 2}, 2: {"chi2": 0.5, "dof": 2}}
    assert P.impulse_discrepancy(small, 1, {1: True, 2: True})["birge_ratio"] == 1.0


def test_trajectory_level_scale_is_the_rest_misfit_of_the_other_tests():
    rows = [{"test": 2, "in_statistics": True, "valid_rest": True, "range_m": 3.0, "heading_deg": 4.0},
            {"test": 2, "in_statistics": True, "valid_rest": True, "range_m": 1.0, "heading_deg": -2.0},
            {"test": 6, "in_statistics": True, "valid_rest": True, "range_m": 50.0, "heading_deg": 90.0},
            {"test": 10, "in_statistics": True, "valid_rest": False, "range_m": 40.0, "heading_deg": 80.0}]
    out = P.rest_discrepancy({"rows": rows}, 6, DEFAULT)
    assert out["rests"] == 2
    assert out["rms_range_m"] == pytest.approx(math.sqrt(5.0))
    assert out["sigma_xy_m"] == pytest.approx(math.sqrt(5.0) / math.sqrt(2.0))
    assert out["sigma_heading_deg"] == pytest.approx(math.sqrt(10.0))
    tight = [dict(r, range_m=0.01, heading_deg=0.1) for r in rows[:2]]
    floor = P.rest_discrepancy({"rows": tight}, 6, DEFAULT)
    assert floor["sigma_xy_m"] == DEFAULT.posterior.rest_floor_m and floor["sigma_heading_deg"] == DEFAULT.posterior.rest_floor_deg


def _impulse_twin(test, e, mu):
    """``test`` with its separation velocities replaced by the engine's at the measured speeds."""
    clean = separation_state(test, impulse_layout(test), e, mu, DEFAULT)["separation"]
    raw = copy.deepcopy(test.raw)
    for k, r in enumerate(ROLES):
        raw["measured_velocities"][r]["separation"]["value"] = [float(v) for v in clean[k]]
    return dataclasses.replace(test, raw=raw)


@pytest.mark.parametrize("number", [6, 10])
def test_impulse_posterior_of_a_noise_free_twin_is_centred_on_the_true_speeds(number):
    test = _tests()[number]
    twin = _impulse_twin(test, e=0.1, mu=0.6)
    out = P.impulse_posterior(twin, _settings(particles_impulse=400), {"birge_ratio": 1.0, "chi2": 0.0, "dof": 0})
    assert len(out["rows"]) == 2
    for row in out["rows"]:
        assert row["inside_90"], row
        assert abs(row["median_error_pct"]) < 8.0, row
        # the interval is the evidence's: 0.3 m/s of separation velocity does not fix a speed to 1 %
        assert 1.0 < row["half_width_90_pct"] < 40.0, row


def test_a_wider_likelihood_gives_a_wider_impulse_posterior():
    test = _tests()[6]
    twin = _impulse_twin(test, e=0.1, mu=0.6)
    settings = _settings(particles_impulse=400)
    narrow = P.impulse_posterior(twin, settings, {"birge_ratio": 1.0, "chi2": 0.0, "dof": 0})
    wide = P.impulse_posterior(twin, settings, {"birge_ratio": 4.0, "chi2": 0.0, "dof": 0})
    for a, b in zip(narrow["rows"], wide["rows"]):
        assert b["half_width_90_pct"] > 1.5 * a["half_width_90_pct"], (a, b)


def test_impulse_posterior_is_reproducible_from_its_seed():
    test = _tests()[3]
    settings = _settings(particles_impulse=200)
    birge = {"birge_ratio": 2.0, "chi2": 0.0, "dof": 0}
    a = P.impulse_posterior(test, settings, birge)["rows"]
    b = P.impulse_posterior(test, settings, birge)["rows"]
    for ra, rb in zip(a, b, strict=True):
        assert np.array_equal(ra.pop("_samples"), rb.pop("_samples"))
        assert ra == rb


def test_trajectory_posterior_of_a_twin_contains_the_true_speeds():
    if not COMMITTED.exists():
        pytest.skip("docs/validation/ricsac.json not generated yet")
    committed = json.loads(COMMITTED.read_text(encoding="utf-8"))
    fitted = committed["tables"]["trajectory_fitted"]
    test = _tests()[6]
    from crashrecon.validation.limits import twin_evidence

    twin = twin_evidence(test, DEFAULT, fitted["fits"]["6"]["values"])
    rests = [(i["vehicle"], (i["position"][0], i["position"][1], math.degrees(i["heading"]))) for i in twin["rest"]]
    out = P.trajectory_posterior(test, _settings(particles_trajectory=150), fitted, rests=rests)
    assert [r["vehicle"] for r in out["rows"]] == ["v1", "v2"]
    for row in out["rows"]:
        assert row["inside_90"], row
    # every sample ran; the prior list names every unknown once, with the road friction
    assert out["sampler"]["simulations"] > 150 and len({p["path"] for p in out["priors"]}) == len(out["priors"])
    assert any(p["path"] == "road.mu" for p in out["priors"])
    assert out["unused_evidence"] == []


def test_table4_sample_first_never_ends_worse_than_the_fixed_starts():
    from crashrecon.validation.impulse_tables import _fit_speeds

    test = _tests()[8]
    layout = impulse_layout(test)
    vf = [test.velocities(r, "separation") for r in ROLES]
    fixed = dataclasses.replace(DEFAULT, speed_fit=dataclasses.replace(DEFAULT.speed_fit, sample_size=0))
    _, _, fit_fixed = _fit_speeds(test, layout, vf, (True, True), fixed)
    _, _, fit_both = _fit_speeds(test, layout, vf, (True, True), DEFAULT)
    assert fit_both.cost <= fit_fixed.cost + 1e-9
    assert np.all(np.isfinite(fit_both.x))


def test_needle_table_finds_the_exact_fit_of_a_twin_and_its_misfit_grows_with_the_box():
    """Table 3g on RICSAC 6: δ_T is 0 at the twin's own parameters, and the median δ_T of the
    samples grows with the box around them (a basin, not noise)."""
    if not COMMITTED.exists():
        pytest.skip("docs/validation/ricsac.json not generated yet")
    from crashrecon.validation.limits import needle_table

    committed = json.loads(COMMITTED.read_text(encoding="utf-8"))
    settings = dataclasses.replace(DEFAULT, limits=dataclasses.replace(DEFAULT.limits, needle_samples=60))
    out = needle_table([_tests()[6]], settings, committed["tables"]["trajectory_fitted"])
    (row,) = out["tests"]
    assert row["delta_T_exact"] < 1e-9
    medians = [b["median_delta_T"] for b in row["boxes"]]
    assert medians == sorted(medians) and medians[-1] > 5 * medians[0] > 0
    assert len(row["one_at_a_time"]) == 8 and row["one_at_a_time"][0]["max_delta_T"] > 0
