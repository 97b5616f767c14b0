"""The `crashrecon` command: exit code 0 on success, 2 on every user error (with a message
on stderr, no traceback, nothing written), 130 on Ctrl-C."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
from typer.testing import CliRunner

from case_helpers import EXAMPLES, FIXTURE_VEHICLE, REPO, requires_core
from crashrecon import cli
from crashrecon.cli import _common
from crashrecon.errors import CrashreconError
from crashrecon.schema_doc import markdown_reference

runner = CliRunner()
GOOD = EXAMPLES / "single-vehicle-brake-steer.yaml"


def run(*args: str, env: dict | None = None):
    return runner.invoke(cli.app, list(args), env=env)


def assert_user_error(result, fragment: str = ""):
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    if fragment:
        assert fragment in result.stderr, result.stderr


@pytest.fixture
def bad_case(tmp_path: Path) -> Path:
    text = GOOD.read_text().replace("mass: 1496.854821 kg", "mass: -1200").replace("mu: 0.75", "mu: 0.75 m")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return path


def test_schema_prints_json_schema():
    result = run("schema")
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["$schema"].startswith("https://json-schema.org/")
    assert "vehicles" in schema["properties"]


def test_schema_markdown_is_the_doc():
    result = run("schema", "--markdown")
    assert result.exit_code == 0
    assert result.stdout == markdown_reference()


def test_check_valid_case():
    result = run("check", str(GOOD))
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("ok: ")
    assert "sha256 " in result.stdout


def test_check_prints_the_spec_and_the_normalised_case():
    spec = json.loads(run("check", str(GOOD), "--spec").stdout)
    assert spec["vehicles"][0]["initial"]["speed"] == pytest.approx(17.8816)
    case = json.loads(run("check", str(GOOD), "--normalised").stdout)
    assert case["schema"] == "crashrecon/1"


def test_check_reports_every_problem_with_exit_2(bad_case):
    result = run("check", str(bad_case))
    assert_user_error(result, "vehicles[0].mass: must be > 0, got -1200 kg")
    assert "road.mu: expected a plain number" in result.stderr
    assert result.stdout == ""


@pytest.mark.parametrize(("content", "fragment"), [
    (None, "file not found"),
    ("schema: crashrecon/1\nvehicles: [\n", "not valid YAML"),
    ("just a string\n", "must be a mapping"),
    ("schema: crashrecon/1\nvehicles:\n  - model: no-such-car\n    initial: {x: 0, y: 0, heading: 0}\n", "unknown vehicle model 'no-such-car'"),
])
def test_check_unreadable_files(tmp_path, content, fragment):
    path = tmp_path / "case.yaml"
    if content is not None:
        path.write_text(content)
    assert_user_error(run("check", str(path)), fragment)


def test_vehicles_list_and_show():
    result = run("vehicles", "list")
    assert result.exit_code == 0, result.output
    assert "generic-compact" in result.stdout
    shown = run("vehicles", "show", "ricsac-chevelle-1974")
    assert shown.exit_code == 0, shown.output
    assert "wheelbase" in shown.stdout and ("source" in shown.stdout or "estimated" in shown.stdout)


def test_vehicles_show_unknown_id():
    assert_user_error(run("vehicles", "show", "generic-compat"), "did you mean 'generic-compact'")


def test_vehicles_list_reports_a_broken_database(tmp_path):
    folder = tmp_path / "db"
    folder.mkdir()
    (folder / "test-sedan.yaml").write_text(FIXTURE_VEHICLE.replace("1500 kg", "1500 m"))
    assert_user_error(run("vehicles", "list", env={"CRASHRECON_VEHICLE_DIR": str(folder)}), "expected a mass")


def test_simulate_bad_case_writes_nothing(tmp_path, bad_case):
    out = tmp_path / "out"
    assert_user_error(run("simulate", str(bad_case), "-o", str(out)), "vehicles[0].mass")
    assert not out.exists()


def test_simulate_rejects_unknown_format(tmp_path):
    out = tmp_path / "out"
    assert_user_error(run("simulate", str(GOOD), "-o", str(out), "--format", "xlsx"), "csv or parquet")
    assert not out.exists()


def test_report_bad_case_writes_nothing(tmp_path, bad_case):
    target = tmp_path / "report.html"
    assert_user_error(run("report", str(bad_case), "-o", str(target)))
    assert not target.exists()


def test_ctrl_c_exits_130(monkeypatch, tmp_path):
    def interrupted(path):
        raise KeyboardInterrupt

    monkeypatch.setattr(_common, "load_case_file", interrupted)
    result = run("simulate", str(GOOD), "-o", str(tmp_path / "out"))
    assert result.exit_code == 130
    assert "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


def test_internal_error_is_short(monkeypatch):
    def broken(path):
        raise RuntimeError("boom")

    monkeypatch.setattr(_common, "load_case_file", broken)
    monkeypatch.delenv("CRASHRECON_DEBUG", raising=False)
    result = run("check", str(GOOD))
    assert result.exit_code == 1
    assert "internal error (RuntimeError: boom)" in result.stderr
    assert "Traceback" not in result.output


def fake_result():
    return SimpleNamespace(
        status="at_rest", end_time=4.0, steps=2000,
        vehicles=[{"rest_pose": [41.0, 3.0, 0.2], "at_rest": True, "rest_time": 4.0, "path_length": 41.2}],
        impacts=[], events=[], history={}, geometry={}, spec={},
    )


def test_simulate_flow_with_a_stand_in_engine(monkeypatch, tmp_path):
    import crashrecon.compile as compile_module
    import crashrecon.output as output

    monkeypatch.setattr(compile_module, "_core", lambda: None)
    monkeypatch.setattr(_common, "engine_module", lambda: SimpleNamespace(simulate=lambda spec: fake_result(), version=lambda: "test"))
    seen = {}

    def write(case, spec, result, outdir, fmt="csv", evidence=None, engine_version="?", case_sha256="?"):
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        seen.update(fmt=fmt, evidence=evidence, version=engine_version, sha=case_sha256)
        (outdir / "result.json").write_text(json.dumps({"schema": "crashrecon-result/1"}) + "\n")
        return {"result": outdir / "result.json"}

    monkeypatch.setattr(output, "write_simulation_outputs", write)
    out = tmp_path / "out"
    result = run("simulate", str(GOOD), "-o", str(out))
    assert result.exit_code == 0, result.output
    assert "Sedan" in result.stdout and "41.00" in result.stdout
    assert seen["version"] == "test" and len(seen["sha"]) == 64
    assert {i["kind"] for i in seen["evidence"]} == {"rest", "tire_mark", "speed"}
    as_json = run("simulate", str(GOOD), "-o", str(tmp_path / "out2"), "--json")
    assert as_json.exit_code == 0, as_json.output
    assert json.loads(as_json.stdout) == {"schema": "crashrecon-result/1"}


def test_missing_engine_is_a_user_error(monkeypatch, tmp_path):
    def missing():
        raise CrashreconError("the compiled engine crashrecon._core is not available")

    monkeypatch.setattr(_common, "engine_module", missing)
    out = tmp_path / "out"
    assert_user_error(run("simulate", str(GOOD), "-o", str(out)), "not available")
    assert not out.exists()


def _subprocess(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO / "python") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "crashrecon.cli", *args], capture_output=True, text=True,
                          env=env, timeout=120)


def test_subprocess_user_error_exit_code_and_no_traceback(bad_case):
    proc = _subprocess("check", str(bad_case))
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr + proc.stdout
    assert "vehicles[0].mass" in proc.stderr


def test_subprocess_usage_error_exit_code():
    proc = _subprocess("simulate")
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr


def test_main_entry_point(monkeypatch, capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["check", str(GOOD)])
    assert info.value.code in (0, None)
    assert capsys.readouterr().out.startswith("ok: ")


@requires_core
def test_simulate_and_report_with_the_core(tmp_path):
    out = tmp_path / "out"
    result = run("simulate", str(EXAMPLES / "tbone-90deg-auto.yaml"), "-o", str(out))
    assert result.exit_code == 0, result.output
    assert (out / "result.json").exists()
    document = json.loads((out / "result.json").read_text())
    assert document["evidence"]
    as_json = run("simulate", str(GOOD), "-o", str(tmp_path / "o2"), "--json")
    assert as_json.exit_code == 0, as_json.output
    assert json.loads(as_json.stdout)["vehicles"]
    report = tmp_path / "report.html"
    result = run("report", str(GOOD), "-o", str(report))
    assert result.exit_code == 0, result.output
    assert report.read_text().lstrip().lower().startswith("<!doctype html")


def test_crush_energy_command_prints_energy_and_ees_in_si_from_any_units():
    # RICSAC 1 Chevelle (Neades App. D): 34.2 kJ by the six-point formula
    args = ("crush-energy", "--crush", "10, 14, 18, 26, 31, 38 cm", "--width", "117 cm", "--a", "624 N/cm", "--b", "23 N/cm^2")
    result = run(*args, "--mass", "2096 kg")
    assert result.exit_code == 0, result.output
    assert "crush energy: 34.21 kJ" in result.stdout and "EES: 5.71 m/s" in result.stdout
    doc = json.loads(run("crush-energy", "--crush", "0.1 0.14 0.18 0.26 0.31 0.38", "--width", "1.17", "--a", "62400",
                         "--b", "230000", "--json").stdout)
    assert doc["energy_j"] == pytest.approx(34_210, abs=5) and doc["ees_m_s"] is None


@pytest.mark.parametrize("change, fragment", [
    (("--crush", "10, 14, 18 cm"), "--crush: expected six crush depths C1..C6, got 3"),
    (("--width", "117 km/h"), "--width: expected a length"),
    (("--b", "23 N/cm"), "--b: expected a crush stiffness B"),
    (("--pdof", "60 deg"), "--pdof: must be within ±45 deg"),
])
def test_crush_energy_command_rejects_bad_input_with_exit_2(change, fragment):
    opts = {"--crush": "10, 14, 18, 26, 31, 38 cm", "--width": "117 cm", "--a": "624 N/cm", "--b": "23 N/cm^2"}
    opts[change[0]] = change[1]
    assert_user_error(run("crush-energy", *[x for kv in opts.items() for x in kv]), fragment)


# --------------------------------------------------------------------------------------
# an interrupted overwrite leaves the previous complete result
# --------------------------------------------------------------------------------------

OLD_RESULT = {"result.json": '{"old": true}\n', "timeseries.csv": "old\n", "scene.png": "old", "animation.html": "old"}


def _old_results(path: Path) -> Path:
    path.mkdir()
    for name, text in OLD_RESULT.items():
        (path / name).write_text(text)
    return path


def _folder(path: Path) -> dict[str, str]:
    return {p.name: p.read_text() for p in path.iterdir()}


@requires_core
def test_ctrl_c_while_simulate_writes_over_a_folder_keeps_the_old_result(tmp_path, monkeypatch):
    import crashrecon.output as output

    def interrupted(*args, **kwargs):  # the time series is written, result.json not yet
        raise KeyboardInterrupt()

    monkeypatch.setattr(output, "write_result_json", interrupted)
    out = _old_results(tmp_path / "out")
    result = run("simulate", str(GOOD), "-o", str(out))
    assert result.exit_code == 130, result.output
    assert _folder(out) == OLD_RESULT  # the old code left the new timeseries.csv beside the old result.json
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@requires_core
def test_kill_9_while_simulate_writes_over_a_folder_keeps_the_old_result(tmp_path):
    out = _old_results(tmp_path / "out")
    script = (
        "import os, signal, sys\n"
        "import crashrecon.output as output\n"
        "output.write_result_json = lambda *a, **k: os.kill(os.getpid(), signal.SIGKILL)\n"
        "from crashrecon.cli import main\n"
        f"main(['simulate', {str(GOOD)!r}, '-o', {str(out)!r}])\n"
    )
    env = dict(os.environ, PYTHONPATH=str(REPO / "python") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == -9, done.stderr
    assert _folder(out) == OLD_RESULT
    # what a kill can leave is a hidden temporary sibling, never a mixed folder
    assert all(p.name.startswith(".out.") and p.name.endswith(".partial") for p in tmp_path.iterdir() if p.name != "out")


@requires_core
def test_simulate_over_a_previous_result_replaces_it_as_a_whole(tmp_path):
    out = _old_results(tmp_path / "out")
    result = run("simulate", str(GOOD), "-o", str(out), "--format", "parquet")
    assert result.exit_code == 0, result.output
    names = {p.name for p in out.iterdir()}
    assert "timeseries.parquet" in names and "timeseries.csv" not in names
    assert json.loads((out / "result.json").read_text())["schema"].startswith("crashrecon-result")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_simulate_refuses_a_folder_holding_other_files_before_running(tmp_path, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("the engine must not run")

    monkeypatch.setattr(_common, "run_engine", never)
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert_user_error(run("simulate", str(GOOD), "-o", str(out)), "notes.txt, which this command does not write")
    assert _folder(out) == {"notes.txt": "mine"}
