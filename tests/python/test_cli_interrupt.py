"""Ctrl-C: every long command stops within 1 s of SIGINT with exit code 130, one error line
on stderr (after any progress lines), no traceback, and leaves no output folder, no
half-written file and no temporary sibling — a previous result stays whole, and an interrupted study keeps only its resume file
(and resumes from it)."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from case_helpers import EXAMPLES, REPO, requires_core

pytestmark = [requires_core, pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")]

TBONE = EXAMPLES / "tbone-90deg-auto.yaml"
#: the signal is sent this long after the command started (its own imports done, work under way)
AFTER_S = 1.5

# The command runs as `python -m crashrecon.cli` does (the module a second time as __main__,
# beside the package's copy). `ready` is printed when the package's entry point hands the
# arguments to the command line app, inside main's Ctrl-C handling: printed once the imports
# were done, a signal under load could land while runpy was still executing the module a
# second time, before any handler existed (an uncaught KeyboardInterrupt, exit -2: a race in
# the test, not what a user's Ctrl-C meets once a command is running)
LAUNCH = ("import runpy, sys, warnings\nimport crashrecon.cli as cli\n"
          "warnings.filterwarnings('ignore', message='.*found in sys.modules')\n"
          "class Ready:\n"
          "    def __init__(self, app): self.app = app\n"
          "    def __call__(self, *a, **k):\n"
          "        sys.stdout.write('ready\\n'); sys.stdout.flush(); return self.app(*a, **k)\n"
          "cli.app = Ready(cli.app)\n"
          "sys.argv = ['crashrecon', *sys.argv[1:]]\nrunpy.run_module('crashrecon.cli', run_name='__main__')\n")


def slow_case(folder: Path) -> Path:
    """Six cars coasting side by side with contact detection on for 100 s at dt = 10 µs
    (10^7 steps, several seconds of engine work on an idle machine): simulate takes far longer
    than the test waits. (The T-bone example with that step came to rest 2.2 s into the run,
    before the signal under load.)"""
    vehicles = "".join(f"  - model: generic-compact\n    name: Lane {i}\n"
                       f"    initial: {{x: 0 m, y: {6 * i} m, heading: 0 deg, speed: 50 km/h}}\n" for i in range(6))
    path = folder / "slow.yaml"
    path.write_text(f"schema: crashrecon/1\nname: six cars coasting for 100 s\nvehicles:\n{vehicles}"
                    "road:\n  mu: 0.8\ncontact:\n  enabled: true\nsimulation:\n  t_max: 100 s\n  dt: 1e-5 s\n",
                    encoding="utf-8")
    return path


def start(*args: str) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(REPO / "python") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    # a child started from a shell without job control would inherit SIGINT ignored
    return subprocess.Popen([sys.executable, "-c", LAUNCH, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def interrupt(procs: dict[str, subprocess.Popen]) -> dict[str, tuple[int, float, str]]:
    """SIGINT each process AFTER_S after it is ready; name → (exit code, seconds to exit, stderr)."""
    for name, p in procs.items():
        assert p.stdout.readline() == "ready\n", (name, p.stderr.read())
    time.sleep(AFTER_S)
    out = {}
    for name, p in procs.items():
        assert p.poll() is None, f"{name} ended before the signal: {p.stderr.read()}"
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
        out[name] = (p.returncode, time.monotonic() - sent, p.stderr.read())
    return out


def test_every_long_command_stops_within_1_s_of_sigint_and_leaves_nothing_half_written(tmp_path):
    slow = slow_case(tmp_path)
    old = tmp_path / "sim"
    old.mkdir()
    (old / "result.json").write_text("old\n")
    (old / "timeseries.csv").write_text("old\n")
    commands = {
        "simulate": ("simulate", str(slow), "-o", str(old)),
        "reconstruct": ("reconstruct", str(TBONE), "-o", str(tmp_path / "rec"), "--max-evals", "100000", "--quiet"),
        "sensitivity": ("sensitivity", str(TBONE), "--method", "sobol", "--samples", "4096", "--reference", "case",
                        "--only", "overlapping_width,contact_plane_angle", "-o", str(tmp_path / "sens")),
        "uncertainty": ("uncertainty", str(TBONE), "--samples", "2000000", "--particles", "0",
                        "-o", str(tmp_path / "unc")),
        "validate": ("validate", "ricsac", "--quick", "-o", str(tmp_path / "val")),
    }
    # one command at a time: the claim is each command's own response to Ctrl-C, which five
    # CPU-bound commands sharing two cores would measure as scheduling delay instead
    results = {}
    for name, args in commands.items():
        results.update(interrupt({name: start(*args)}))
    for name, (code, seconds, stderr) in results.items():
        assert code == 130, (name, code, stderr)
        assert seconds < 1.0, (name, seconds)
        assert "Traceback" not in stderr, (name, stderr)
        # progress lines a command printed before the signal (validate's tables) may precede it
        lines = stderr.strip().splitlines()
        assert lines[-1].startswith("error: interrupted"), (name, stderr)
        assert [line for line in lines if line.startswith("error")] == lines[-1:], (name, stderr)
    # the previous simulate result is whole; the others left no folder, only a study's resume file
    assert {p.name: p.read_text() for p in old.iterdir()} == {"result.json": "old\n", "timeseries.csv": "old\n"}
    left = sorted(p.name for p in tmp_path.iterdir())
    assert set(left) <= {"slow.yaml", "sim", "sens", "unc"}, left
    for study in ("sens", "unc"):
        if (tmp_path / study).exists():
            assert [p.name for p in (tmp_path / study).iterdir()] == ["partial-results.bin"]


def test_a_study_interrupted_while_writing_resumes_from_its_output_folder(tmp_path, monkeypatch):
    # every chunk is computed and stored, then Ctrl-C while the report is written: no report
    # file is left, the resume file is, and the rerun takes every chunk from it
    from typer.testing import CliRunner

    from crashrecon.cli import app
    from crashrecon.sensitivity import report

    out = tmp_path / "unc"
    args = ["uncertainty", str(TBONE), "--samples", "120", "--particles", "0", "--chunk-size", "40", "-o", str(out)]
    write = report.write_uncertainty

    def interrupted(prepared, folder, **kwargs):
        write(prepared, folder, **kwargs)  # half the folder written ...
        raise KeyboardInterrupt()  # ... then Ctrl-C

    monkeypatch.setattr(report, "write_uncertainty", interrupted)
    first = CliRunner().invoke(app, args)
    assert first.exit_code == 130, first.output
    assert [p.name for p in out.iterdir()] == ["partial-results.bin"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["unc"]
    monkeypatch.setattr(report, "write_uncertainty", write)
    second = CliRunner().invoke(app, args)
    assert second.exit_code == 0, second.output
    resumed = re.search(r"chunks: (\d+) run, (\d+) resumed from the partial results file", second.output)
    assert resumed and resumed[2] == resumed[1] == "3", second.output  # all three chunks from the file
    names = {p.name for p in out.iterdir()}
    assert "summary.html" in names and "partial-results.bin" not in names
    assert sorted(p.name for p in tmp_path.iterdir()) == ["unc"]
