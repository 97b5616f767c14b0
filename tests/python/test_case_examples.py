"""The bundled examples: they load, compile, carry evidence, and the imperial example is
the same physics as its metric twin."""

from __future__ import annotations

import math

import pytest

from case_helpers import EXAMPLES, requires_core
from crashrecon.case import load_case
from crashrecon.compile import compile_case

EXAMPLE_FILES = sorted(EXAMPLES.glob("*.yaml"))
REQUIRED = ["ricsac-style-60deg.yaml", "tbone-90deg-auto.yaml", "single-vehicle-brake-steer.yaml", "imperial-units.yaml"]


def assert_close(a, b, where="spec"):
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            assert_close(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, f"{where}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12), (where, a, b)
    else:
        assert a == b, (where, a, b)


def test_required_examples_exist():
    names = [p.name for p in EXAMPLE_FILES]
    for name in REQUIRED:
        assert name in names


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_example_loads_compiles_and_has_evidence(path):
    case = load_case(path)
    spec = compile_case(case, check=False)
    assert spec["vehicles"]
    ev = case.evidence
    assert sum(len(getattr(ev, s)) for s in ("impact_points", "rest", "positions", "tire_marks", "speeds", "delta_v")) > 0


def test_imperial_and_metric_compile_to_the_same_spec():
    imperial = compile_case(load_case(EXAMPLES / "imperial-units.yaml"), check=False)
    metric = compile_case(load_case(EXAMPLES / "single-vehicle-brake-steer.yaml"), check=False)
    assert_close(imperial, metric)


def test_tbone_uses_automatic_contact_and_ricsac_an_explicit_impact():
    tbone = load_case(EXAMPLES / "tbone-90deg-auto.yaml")
    assert tbone.contact.enabled and not tbone.impacts
    ricsac = load_case(EXAMPLES / "ricsac-style-60deg.yaml")
    assert ricsac.impacts and ricsac.vehicles[0].model == "ricsac-chevelle-1974"


@requires_core
@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_example_passes_the_core_and_simulates(path):
    from crashrecon import engine
    from crashrecon.evidence import evaluate_evidence

    case = load_case(path)
    spec = compile_case(case, check=True)
    result = engine.simulate(spec)
    assert result.status in ("at_rest", "time_limit")
    ev = evaluate_evidence(case, result)
    assert ev["summary"]["evaluated"] > 0


@requires_core
def test_tbone_vehicles_collide():
    from crashrecon import engine

    result = engine.simulate(compile_case(load_case(EXAMPLES / "tbone-90deg-auto.yaml")))
    assert result.impacts and result.impacts[0]["automatic"]


@requires_core
@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_example_simulated_as_written_meets_every_item_of_its_own_evidence(path):
    # a first example shows the tool at its best: the case as written (free parameters at
    # their values in the file) reproduces each of its evidence items within tolerance
    from crashrecon import engine
    from crashrecon.evidence import evaluate_evidence

    case = load_case(path)
    ev = evaluate_evidence(case, engine.simulate(compile_case(case)))
    missed = [(i["label"], i["kind"], round(i["normalised_error"], 2)) for i in ev["items"]
              if i["normalised_error"] is not None and not i["within_tolerance"]]
    assert not missed
    assert ev["summary"]["evaluated"] == ev["summary"]["items"] > 0  # nothing skipped


EDR_EXAMPLES = sorted((EXAMPLES / "edr").glob("*.yaml"))


@requires_core
@pytest.mark.parametrize("path", EDR_EXAMPLES, ids=lambda p: p.name)
def test_edr_example_meets_every_item_of_its_own_evidence(path):
    # the EDR examples carry their record as `edr:` evidence and every item, record and
    # other evidence alike, is within its tolerance when the case is simulated as written
    from crashrecon import engine
    from crashrecon.evidence import evaluate_evidence

    case = load_case(path)
    assert case.edr, f"{path.name} has no edr: evidence"
    ev = evaluate_evidence(case, engine.simulate(compile_case(case)))
    assert any(i["kind"].startswith("edr_") for i in ev["items"])
    missed = [(i["label"], i["kind"], i["normalised_error"]) for i in ev["items"]
              if i["normalised_error"] is not None and not i["within_tolerance"]]
    assert not missed
    assert ev["summary"]["evaluated"] == ev["summary"]["items"]  # nothing skipped
