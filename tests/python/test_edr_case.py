"""The case file's `edr` and `avoidance` sections: reading, errors, and the avoidance
command's use of its section."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest
import yaml

from case_helpers import EXAMPLES, requires_core
from crashrecon.case import case_hash, case_to_dict, load_case, loads_case
from crashrecon.errors import CaseError

EDR = EXAMPLES / "edr"
INTERSECTION = EDR / "intersection-edr.yaml"


def _without_sections(path: Path) -> str:
    """The example's text without its `edr` and `avoidance` sections, which the tests add
    back in other forms."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    data.pop("edr", None)
    data.pop("avoidance", None)
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


BASE = _without_sections(INTERSECTION)

INLINE = """
edr:
  - vehicle: Eastbound
    trigger_uncertainty: 20 ms
    record:
      format: crashrecon-edr/1
      recorder: {make: Test}
      trigger: {kind: deployment}
      pre_crash:
        sample_interval: 0.5 s
        table: {"time [s]": [-1.0, -0.5, 0.0], "speed [km/h]": [50, 50, 49], service_brake: [off, off, on]}
      channels: {speed: {resolution: 1 km/h, accuracy: 1 km/h}}
"""


def _case_in(tmp_path: Path, extra: str) -> Path:
    shutil.copy(EDR / "intersection-eastbound.csv", tmp_path / "intersection-eastbound.csv")
    path = tmp_path / "case.yaml"
    path.write_text(BASE + extra, encoding="utf-8")
    return path


def _cli(*args: str, cwd: Path):
    from typer.testing import CliRunner

    from crashrecon import cli

    here = os.getcwd()
    os.chdir(cwd)
    try:
        return CliRunner().invoke(cli.app, list(args), env={"COLUMNS": "200"})
    finally:
        os.chdir(here)


def test_edr_section_reads_a_record_file_relative_to_the_case_and_an_inline_record(tmp_path):
    sub = tmp_path / "case"
    sub.mkdir()
    path = _case_in(sub, "\nedr:\n  - {vehicle: Northbound, file: intersection-eastbound.csv, impact: 0, use: [speed, delta_v]}\n")
    case = load_case(path)
    entry = case.edr[0]
    assert entry.vehicle == 1 and entry.use == ["speed", "delta_v"] and entry.impact == 0
    assert entry.loaded.tolerance("speed") == pytest.approx(1.5 / 3.6)
    inline = loads_case(BASE + INLINE, source=str(INTERSECTION))
    record = inline.edr[0].loaded
    assert inline.edr[0].vehicle == 0 and inline.edr[0].trigger_uncertainty == pytest.approx(0.02)
    assert record.brake_onset() == 0.0 and record.speed_at(-0.25) == pytest.approx(49.5 / 3.6)


def test_cases_without_the_new_sections_keep_their_normalised_form_and_hash():
    case = loads_case(BASE, source=str(INTERSECTION))
    data = case_to_dict(case)
    assert "edr" not in data and "avoidance" not in data
    with_empty = loads_case(BASE + "\nedr: []\n", source=str(INTERSECTION))
    assert case_hash(with_empty) == case_hash(case)


@pytest.mark.parametrize("extra, fragment", [
    ("\nedr:\n  - {vehicle: Westbound, file: intersection-eastbound.csv}\n", "edr[0].vehicle: no vehicle named 'Westbound'"),
    ("\nedr:\n  - {vehicle: 0, file: missing.csv}\n", "edr[0].file 'missing.csv': file not found"),
    ("\nedr:\n  - {vehicle: 0, file: /etc/record.csv}\n", "edr[0].file: must be relative to the case file"),
    ("\nedr:\n  - {vehicle: 0}\n", "edr[0].file: give exactly one of `file`"),
    ("\nedr:\n  - {vehicle: 0, file: intersection-eastbound.csv, trigger_uncertainty: 3 s}\n", "edr[0].trigger_uncertainty: must be <= 1 s"),
    (INLINE.replace("trigger_uncertainty: 20 ms", "use: [delta_v]"), "edr[0].use: `delta_v` needs a crash pulse"),
    (INLINE.replace("[50, 50, 49]", "[50, fast, 49]"), "edr[0].record.pre_crash.table[1], column 'speed [km/h]': expected a number, got 'fast'"),
    ("\navoidance:\n  hazard: {point: [1 m, 2 m], time: 3 s}\n", "avoidance.hazard: give exactly one of"),
    ("\navoidance:\n  hazard: {distance: 40 m}\n  prt: quick\n", "avoidance.prt: must be a preset"),
    ("\navoidance:\n  hazard: {distance: 40 m}\n  prt: [2 s, 1 s]\n", "avoidance.prt: a range must be [low, high]"),
    ("\navoidance:\n  hazard: {distance: 40 m}\n  friction: [0.9, 0.7]\n", "avoidance.friction: a range must be [low, high]"),
    ("\navoidance:\n  vehicle: Westbound\n  hazard: {distance: 40 m}\n", "avoidance.vehicle: no vehicle named 'Westbound'"),
    ("\navoidance:\n  hazard: {distance: 40 m, crossed_by: 1}\n", "avoidance.hazard.crossed_by: applies only to a `sight_line`"),
])
def test_bad_edr_and_avoidance_sections_exit_2_naming_the_path(tmp_path, extra, fragment):
    path = _case_in(tmp_path, extra)
    with pytest.raises(CaseError) as info:
        load_case(path)
    assert fragment in str(info.value)
    done = _cli("avoidance", str(path), "-o", "out", "--hazard-distance", "20 m", cwd=tmp_path)
    assert done.exit_code == 2, done.output
    assert fragment in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "out").exists()


@requires_core
def test_avoidance_takes_hazard_and_options_from_the_case_section_as_from_the_options(tmp_path):
    section = ("\navoidance:\n  vehicle: Eastbound\n  hazard: {sight_line: [[-6 m, -6 m], [6 m, -6 m]], crossed_by: Northbound,"
               " distance_tolerance: 1 m}\n  speed_limit: 40 km/h\n  prt: [1 s, 2 s]\n  friction: [0.7, 0.8]\n  speed_sd: 1 km/h\n")
    path = _case_in(tmp_path, section)
    by_case = _cli("avoidance", str(path), "-o", "a", "--samples", "2000", cwd=tmp_path)
    assert by_case.exit_code == 0, by_case.output
    plain = tmp_path / "plain"
    plain.mkdir()
    by_options = _cli("avoidance", str(_case_in(plain, "")), "-o", "b", "--samples", "2000", "--vehicle", "Eastbound",
                      "--sight-line", "-6 m, -6 m, 6 m, -6 m", "--crossed-by", "Northbound", "--distance-tolerance", "1 m",
                      "--speed-limit", "40 km/h", "--prt", "1 s, 2 s", "--friction", "0.7, 0.8", "--speed-sd", "1 km/h",
                      cwd=tmp_path)
    assert by_options.exit_code == 0, by_options.output
    a = json.loads((tmp_path / "a" / "avoidance.json").read_text())
    b = json.loads((tmp_path / "b" / "avoidance.json").read_text())
    assert "speed_limit" in a["deterministic"]
    assert a["deterministic"] == b["deterministic"] and a["monte_carlo"] == b["monte_carlo"]
    # an option overrides the section
    over = _cli("avoidance", str(path), "-o", "c", "--samples", "2000", "--speed-limit", "30 km/h", cwd=tmp_path)
    assert over.exit_code == 0, over.output
    c = json.loads((tmp_path / "c" / "avoidance.json").read_text())
    assert c["deterministic"]["speed_limit"]["speed_m_s"] == pytest.approx(30 / 3.6)


@requires_core
def test_the_report_of_a_case_with_an_avoidance_section_shows_the_same_analysis_as_the_command(tmp_path):
    from crashrecon.avoidance import analyse_case_section

    example = EDR / "braking-abs-edr.yaml"
    done = _cli("report", str(example), "-o", str(tmp_path / "report.html"), cwd=tmp_path)
    assert done.exit_code == 0, done.output
    html = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "<h2>Avoidance analysis</h2>" in html and "<h3>Time–distance diagram</h3>" in html
    by_command = _cli("avoidance", str(example), "-o", "a", cwd=tmp_path)
    assert by_command.exit_code == 0, by_command.output
    summary = json.loads((tmp_path / "a" / "avoidance.json").read_text())
    # the section's P(avoid) at the speed limit and as driven are the command's (same seed, samples)
    for key in ("actual_speed", "speed_limit"):
        assert f'{100 * summary["monte_carlo"][key]["p_avoid"]:.1f} %</td>' in html
    # and the section reads the case's settings, not defaults
    from crashrecon import engine
    from crashrecon.compile import compile_case

    case = load_case(example)
    r = analyse_case_section(case, engine.simulate(compile_case(case)))
    assert r is not None and r.speed_limit == pytest.approx(50 / 3.6) and r.hazard.distance == pytest.approx(45.0)


@requires_core
def test_a_report_names_an_avoidance_analysis_it_cannot_evaluate_and_has_none_without_a_section(tmp_path):
    # a vehicle without an impact: the section says why, the report is still written
    data = yaml.safe_load(BASE)
    data["vehicles"][1]["initial"]["x"] = "40 m"  # the northbound car crosses far from the eastbound one
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True) + "\navoidance:\n  hazard: {distance: 20 m}\n"
    path = _case_in(tmp_path, "")
    path.write_text(text, encoding="utf-8")
    done = _cli("report", str(path), "-o", "r.html", cwd=tmp_path)
    assert done.exit_code == 0, done.output
    html = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "<h2>Avoidance analysis</h2>" in html and "Not evaluated:" in html
    # without a section: no avoidance section at all
    (tmp_path / "plain").mkdir()
    done = _cli("report", str(_case_in(tmp_path / "plain", "")), "-o", "p.html", cwd=tmp_path)
    assert done.exit_code == 0, done.output
    assert "Avoidance analysis" not in (tmp_path / "p.html").read_text(encoding="utf-8")
