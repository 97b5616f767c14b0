"""Case-file fuzzing (short budget; `benchmarks/fuzz_cases.py` runs the same mutator long, see
docs/fuzzing.md): mutated case *files* — deleted keys, duplicated keys, values of other
types, swapped units, huge/NaN/inf numbers, unpaired surrogates and other unicode, values
nested hundreds deep, cut or garbled text, YAML or JSON — give either a CaseError whose
problems have a path and a printable message (exit code 2 on the command line) or a spec the
core accepts, and a core ModelError is reported at a case-file path. Never another exception,
never a traceback."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from case_helpers import REPO, base, requires_core

sys.path.insert(0, str(REPO / "benchmarks"))

import fuzz_cases  # noqa: E402
from crashrecon.case import parse_case  # noqa: E402
from crashrecon.compile import compile_case  # noqa: E402
from crashrecon.errors import CaseError  # noqa: E402

POOL = [base()] + fuzz_cases.seeds()
FAST = settings(deadline=None, database=None, suppress_health_check=list(HealthCheck))


@settings(FAST, max_examples=300)
@given(fuzz_cases.mutated_files(POOL))
def test_mutated_case_files_give_a_case_error_or_a_spec_the_core_accepts(file):
    text, fmt = file
    assert fuzz_cases.outcome(text, fmt) in ("ok", "case_error", "compile_error", "model_error")


@pytest.mark.parametrize("fmt", ["yaml", "json"])
def test_the_unmutated_seeds_are_valid_in_both_formats(fmt):
    assert len(POOL) >= 5
    for seed in POOL:
        assert fuzz_cases.outcome(fuzz_cases.to_text(seed, fmt), fmt) == "ok"


# what the long runs found (each a traceback or a wrong exit code before the fix)
FOUND = [
    ('schema: crashrecon/1\nname: "a\\ud800"\n', "yaml"),          # unpaired surrogate: UnicodeEncodeError, exit 1
    ('{"schema": "crashrecon/1", "name": "\\udc00"}', "json"),
    ('schema: crashrecon/1\nx: !!float abc\n', "yaml"),              # ValueError from the YAML constructor
    ('schema: crashrecon/1\nx: 2020-02-30\n', "yaml"),
    ('a: &a [*a]\n', "yaml"),                                        # self-referencing alias
]


@pytest.mark.parametrize(("text", "fmt"), FOUND)
def test_what_the_fuzzer_found_is_a_case_error(text, fmt):
    assert fuzz_cases.outcome(text, fmt) == "case_error"


def test_a_core_error_at_a_spec_path_would_be_a_finding(monkeypatch):
    # the oracle is not vacuous: a ModelError left at its spec path ("options.dt") fails it
    import crashrecon.compile as compile_module
    from crashrecon.errors import Problem

    def unmapped(spec, origins=None, source=None):
        raise CaseError([Problem("options.dt", "must be > 0")], source)

    monkeypatch.setattr(compile_module, "validate_spec", unmapped)
    with pytest.raises(AssertionError, match="spec path"):
        fuzz_cases.outcome(fuzz_cases.to_text(base(), "yaml"), "yaml")


@requires_core
@settings(FAST, max_examples=60)
@given(fuzz_cases.mutated_data(POOL))
def test_mutated_cases_that_load_never_crash_the_core(data):
    from crashrecon import engine

    try:
        case = parse_case(data)
        spec = compile_case(case, check=True)
    except CaseError:
        return
    # keep runs short: the property is about robustness, not about the motion
    # (but no shorter than the last explicit impact, which must lie inside the run)
    last_impact = max((im["time"] for im in spec.get("impacts") or []), default=0.0)
    spec["options"]["t_max"] = min(spec["options"]["t_max"], max(1.0, last_impact))
    spec["options"]["dt"] = max(spec["options"]["dt"], 0.002)
    result = engine.simulate(spec)
    assert result.status in ("at_rest", "time_limit", "numerical_failure")
    for v in result.vehicles:
        assert len(v["rest_pose"]) == 3


@settings(FAST, max_examples=4)
@given(fuzz_cases.mutated_files(POOL), st.sampled_from(["check", "check --spec"]))
def test_crashrecon_check_on_mutated_files_exits_0_or_2_without_a_traceback(tmp_path_factory, file, command):
    text, fmt = file
    path = tmp_path_factory.mktemp("fuzz") / f"case.{fmt}"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    env = dict(os.environ, PYTHONPATH=str(REPO / "python") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run([sys.executable, "-m", "crashrecon.cli", *command.split()[:1], str(path),
                           *command.split()[1:]], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode in (0, 2), (done.returncode, done.stderr, text[:500])
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr, done.stderr
    if done.returncode == 0 and command == "check --spec":
        json.loads(done.stdout)
