"""Reading a case file: text that is not text (unpaired UTF-16 surrogates, bytes that are not
UTF-8), YAML and JSON errors, and files that are not files (FIFO, device, directory, a huge
file) are CaseErrors with a line and column or a field path — exit code 2 on every command
that reads a case, never a traceback, a hang or a full memory."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from case_helpers import EXAMPLES, REPO
from crashrecon import cli
from crashrecon.case import MAX_CASE_BYTES, load_case, loads_case
from crashrecon.errors import CaseError

GOOD = EXAMPLES / "single-vehicle-brake-steer.yaml"
NAME = "name: Single vehicle, braking and steering"
#: where the example writes its name and its mass (1-based lines: the messages name them)
NAME_LINE = GOOD.read_text(encoding="utf-8").splitlines().index(NAME) + 1
MASS_LINE = next(i for i, line in enumerate(GOOD.read_text(encoding="utf-8").splitlines(), 1)
                 if "mass: 1496.854821 kg" in line)


def yaml_with(line: str) -> str:
    text = GOOD.read_text(encoding="utf-8")
    assert NAME in text
    return text.replace(NAME, line, 1)


def json_with(name_json: str) -> str:
    """The good case as JSON with its name written as the raw JSON string ``name_json``."""
    data = yaml.safe_load(GOOD.read_text(encoding="utf-8"))
    data["name"] = "@@"
    return json.dumps(data, indent=1).replace('"@@"', name_json, 1)


def error_of(text: str, fmt: str = "yaml") -> CaseError:
    with pytest.raises(CaseError) as info:
        loads_case(text, fmt=fmt)
    message = str(info.value)
    message.encode("utf-8")  # printable: no surrogate in the message itself
    return info.value


# --------------------------------------------------------------------------------------
# encoding
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(("text", "fmt", "path", "where"), [
    (yaml_with('name: "a\\ud800b"'), "yaml", "name", f"line {NAME_LINE}, column 7"),
    (yaml_with('name: "a\\ude00\\ud83db"'), "yaml", "name", f"line {NAME_LINE}, column 7"),   # halves swapped
    (yaml_with('"k\\udfff": 1'), "yaml", "k\\udfff", f"line {NAME_LINE}, column 1"),
    (yaml_with(NAME).replace("mass: 1496.854821 kg", 'mass: "1496 \\udc00kg"'), "yaml", "vehicles[0].mass", f"line {MASS_LINE}"),
    (json_with('"x\\ud800"'), "json", "name", "line 3, column 12"),
    (json_with('"\\\\ud800 is fine, \\udc01 is not"'), "json", "name", "line 3, column 28"),
])
def test_an_unpaired_surrogate_is_a_case_error_at_its_field_and_line(text, fmt, path, where):
    err = error_of(text, fmt)
    assert err.paths == [path], err
    message = err.problems[0].message
    assert "surrogate" in message and "not a character" in message
    assert where in message, message


def test_an_escaped_surrogate_pair_is_its_character_in_yaml_as_in_json():
    # PyYAML reads "\ud83d\ude00" as two halves; JSON joins them: both give the emoji
    from_yaml = loads_case(yaml_with('name: "smile \\ud83d\\ude00"'))
    from_json = loads_case(json_with('"smile \\ud83d\\ude00"'), fmt="json")
    assert from_yaml.name == from_json.name == "smile \U0001F600"


def test_parse_case_refuses_a_surrogate_given_as_data():
    from case_helpers import base, problems_of

    data = base()
    data["vehicles"][0]["name"] = "car \udc00"
    assert problems_of(data).paths == ["vehicles[0].name"]


def test_bytes_that_are_not_utf8_are_reported_at_their_line(tmp_path):
    path = tmp_path / "case.yaml"
    path.write_bytes(b"schema: crashrecon/1\nname: caf\xe9\n")
    with pytest.raises(CaseError, match=r"not UTF-8 text: line 2, column 10: byte 0xe9"):
        load_case(path)
    path.write_bytes("schema: crashrecon/1\n".encode("utf-16"))
    with pytest.raises(CaseError, match="UTF-16"):
        load_case(path)


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "case.json"
    path.write_bytes(b"\xef\xbb\xbf" + json_with('"bom"').encode("utf-8"))
    assert load_case(path).name == "bom"


# --------------------------------------------------------------------------------------
# YAML and JSON errors give a line and a column
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(("text", "fmt", "fragment"), [
    ("schema: crashrecon/1\nname: \"a\x01b\"\n", "yaml", "line 2, column 9: character #x0001 is not allowed"),
    ("schema: crashrecon/1\n\nx: \x00\n", "yaml", "line 3, column 4: character #x0000"),
    ("schema: crashrecon/1\nx: !!float abc\n", "yaml", "line 2, column 4: cannot read this float value"),
    ("schema: crashrecon/1\nx: !!int 12z\n", "yaml", "line 2, column 4: cannot read this int value"),
    ("schema: crashrecon/1\nx: 2020-02-30\n", "yaml", "line 2, column 4: cannot read this timestamp value"),
    ("schema: crashrecon/1\nx: !!binary 'a'\n", "yaml", "line 2, column 4"),
    ("schema: crashrecon/1\nname: a\nname: b\n", "yaml", "line 3, column 1: duplicate key 'name' (first given at line 2)"),
    ("schema: crashrecon/1\nvehicles: [\n", "yaml", "line 3, column 1"),
    ('{"schema": "crashrecon/1",\n "a": {"b": 1, "b": 2}}', "json", "line 2, column 7: duplicate key 'b'"),
    ('{"schema": "crashrecon/1",\n "a": tru}', "json", "line 2, column 7"),
])
def test_every_parse_error_gives_a_line_and_a_column(text, fmt, fragment):
    err = error_of(text, fmt)
    assert fragment in str(err), str(err)
    assert "position" not in str(err)


def test_yaml_aliases_cannot_expand_without_bound():
    bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    for name, prev in zip("bcdefg", "abcdef"):
        bomb += f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 10) + "]\n"
    assert "values once YAML aliases are expanded" in str(error_of(bomb))
    assert "nested more than" in str(error_of("a: &a [*a]\n"))


# --------------------------------------------------------------------------------------
# files that are not case files
# --------------------------------------------------------------------------------------


def crashrecon(*args: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    return subprocess.run([sys.executable, "-m", "crashrecon.cli", *args], capture_output=True, text=True,
                          timeout=timeout, env=env, stdin=subprocess.DEVNULL)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this platform")
def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "case.yaml"
    os.mkfifo(fifo)
    done = crashrecon("check", str(fifo), timeout=30)  # the old code blocked in open()
    assert done.returncode == 2, done.stderr
    assert "is a FIFO (named pipe), not a case file" in done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="no /dev/zero")
def test_a_device_is_refused_unread():
    with pytest.raises(CaseError, match="is a device, not a case file"):
        load_case("/dev/zero")


def test_a_file_above_the_size_cap_is_refused_unread(tmp_path):
    path = tmp_path / "huge.yaml"
    with open(path, "wb") as handle:  # sparse: no disk used
        handle.truncate(MAX_CASE_BYTES + 1)
    with pytest.raises(CaseError, match=f"at most {MAX_CASE_BYTES:,}"):
        load_case(path)


def test_a_directory_is_refused(tmp_path):
    with pytest.raises(CaseError, match="is a directory"):
        load_case(tmp_path)


# --------------------------------------------------------------------------------------
# every command that reads a case
# --------------------------------------------------------------------------------------

COMMANDS = [
    ("check",),
    ("simulate", "-o", "{out}"),
    ("report", "-o", "{out}/report.html"),
    ("colm",),
    ("reconstruct", "-o", "{out}", "--quiet"),
    ("sensitivity", "-o", "{out}"),
    ("uncertainty", "-o", "{out}"),
]


@pytest.mark.parametrize("command", COMMANDS, ids=[c[0] for c in COMMANDS])
def test_every_command_exits_2_on_an_unpaired_surrogate_and_writes_nothing(tmp_path, command):
    case = tmp_path / "case.yaml"
    case.write_text(yaml_with('name: "a\\ud800b"'), encoding="utf-8")
    out = tmp_path / "out"
    args = [command[0], str(case), *(a.format(out=out) for a in command[1:])]
    result = CliRunner().invoke(cli.app, args)
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert f"name: the text contains \\ud800 (at line {NAME_LINE}, column 7)" in result.stderr
    assert "Traceback" not in result.output and "internal error" not in result.stderr
    assert not out.exists()


def test_the_size_cap_is_documented():
    doc = (REPO / "docs" / "case-file.md").read_text(encoding="utf-8")
    assert f"{MAX_CASE_BYTES // 2**20} MiB" in doc and "regular file" in doc


def test_fixture_texts_are_what_they_claim():
    # the helpers above edit the good example: unedited it loads
    assert loads_case(yaml_with(NAME)).name == "Single vehicle, braking and steering"
    assert loads_case(json_with('"plain"'), fmt="json").name == "plain"
    assert textwrap.dedent(yaml_with(NAME)) == GOOD.read_text(encoding="utf-8")
