"""The web workspace's JSON API: every endpoint with good and bad input, the workspace
boundary (no path traversal), the size limits and the cross-origin guards.

A server runs on an ephemeral port of 127.0.0.1 for the whole module and is stopped at the
end; tests that write use their own file names.
"""

from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path

import pytest
import yaml

from case_helpers import EXAMPLES, requires_core
from web_helpers import make_workspace, raw_case, running_server, tiny_png

from crashrecon.case import case_hash, load_case, loads_case, parse_case
from crashrecon.errors import CaseError

pytestmark = requires_core


@pytest.fixture(scope="module")
def ws(tmp_path_factory):
    return make_workspace(tmp_path_factory.mktemp("web"))


@pytest.fixture(scope="module")
def client(ws):
    with running_server(ws, "cases/tbone-90deg-auto.yaml") as (_, c):
        yield c


def problems_of(data):
    return [(p["path"], p["message"]) for p in data["problems"]]


def cli_problems(raw):
    """The problems the command line reports for the same data."""
    try:
        parse_case(raw)
    except CaseError as exc:
        return [(p.path, p.message) for p in exc.problems]
    return []


# --------------------------------------------------------------------------------------
# page, info, files
# --------------------------------------------------------------------------------------


def test_page_and_assets_are_served_with_a_strict_content_security_policy(client):
    status, headers, body = client.get("/")
    assert status == 200 and headers["content-type"].startswith("text/html")
    assert b'src="/static/app.js"' in body
    csp = headers["content-security-policy"]
    assert "script-src 'self'" in csp and "frame-ancestors 'none'" in csp
    assert headers["x-content-type-options"] == "nosniff"
    for name in ("app.js", "scene.js", "panel.js", "plots.js", "units.js", "style.css"):
        status, headers, body = client.get(f"/static/{name}")
        assert status == 200 and len(body) > 100, name
    assert client.get("/static/../api.py")[0] == 404
    assert client.get("/static/%2e%2e%2fapi.py")[0] == 404
    assert client.get("/nothing-here")[0] == 404


def test_info_reports_workspace_first_case_limits_and_analyses(client, ws):
    status, _, data = client.get("/api/info")
    assert status == 200
    assert data["workspace"] == str(ws.resolve())
    assert data["case"] == "cases/tbone-90deg-auto.yaml"
    assert data["limits"]["json_body_bytes"] > 0
    assert data["analyses"] == {"reconstruct": True, "sensitivity": True, "uncertainty": True}
    assert data["engine_version"]


def test_files_lists_cases_and_images_but_nothing_hidden_or_outside(client):
    status, _, data = client.get("/api/files")
    assert status == 200
    assert "cases/tbone-90deg-auto.yaml" in data["cases"]
    assert "images/scene.png" in data["images"]
    assert not any(p.startswith(".hidden") or "secret" in p for p in data["cases"] + data["images"])


# --------------------------------------------------------------------------------------
# opening cases; the workspace boundary
# --------------------------------------------------------------------------------------


def test_get_case_returns_text_raw_data_and_no_problems(client, ws):
    status, _, data = client.get("/api/case?path=cases/ricsac-style-60deg.yaml")
    assert status == 200
    assert data["valid"] is True and data["problems"] == []
    assert data["text"] == (ws / "cases" / "ricsac-style-60deg.yaml").read_text()
    assert data["case"]["vehicles"][0]["initial"]["speed"] == "21.51 mph"
    assert data["workspace"] == {}


def test_get_case_reports_the_same_problems_as_the_cli(client, ws):
    bad = raw_case(ws, "tbone-90deg-auto.yaml")
    bad["vehicles"][1]["mass"] = "-1200 kg"
    bad["road"]["mu"] = "0.8 m"
    (ws / "cases" / "bad.yaml").write_text(yaml.safe_dump(bad, sort_keys=False))
    status, _, data = client.get("/api/case?path=cases/bad.yaml")
    assert status == 200 and data["valid"] is False
    with pytest.raises(CaseError) as exc:
        load_case(ws / "cases" / "bad.yaml")
    assert problems_of(data) == [(p.path, p.message) for p in exc.value.problems]
    assert ("vehicles[1].mass", "must be > 0, got \"-1200 kg\"") in problems_of(data)


def test_get_case_of_broken_yaml_gives_no_data_and_the_loader_message(client, ws):
    (ws / "cases" / "broken.yaml").write_text("schema: crashrecon/1\nvehicles: [\n")
    status, _, data = client.get("/api/case?path=cases/broken.yaml")
    assert status == 200 and data["case"] is None and data["valid"] is False
    assert data["problems"][0]["message"].startswith("not valid YAML")


@pytest.mark.parametrize("path, status, code", [
    ("../secret.yaml", 403, "outside_workspace"),
    ("cases/../../secret.yaml", 403, "outside_workspace"),
    ("%2e%2e/secret.yaml", 403, "outside_workspace"),
    ("/etc/hostname.yaml", 403, "outside_workspace"),
    ("C:/Windows/win.yaml", 403, "outside_workspace"),
    (".hidden/case.yaml", 403, "hidden_path"),
    ("cases\\..\\..\\secret.yaml", 400, "bad_path"),
    ("cases/tbone-90deg-auto.yaml%00.png", 400, "bad_path"),
    ("cases/tbone-90deg-auto.txt", 400, "bad_suffix"),
    ("cases/missing.yaml", 404, "not_found"),
    ("", 400, "bad_path"),
])
def test_get_case_refuses_paths_outside_the_workspace(client, path, status, code):
    got, _, data = client.get(f"/api/case?path={path}")
    assert (got, data["error"]) == (status, code), data
    assert data["problems"] and data["problems"][0]["path"] == "path"


def test_get_case_without_path_and_of_a_directory(client, ws):
    (ws / "folder.yaml").mkdir()
    assert client.get("/api/case")[0] == 400
    assert client.get("/api/case?path=folder.yaml")[2]["error"] == "not_a_file"


def test_symbolic_links_cannot_lead_out_of_the_workspace(client, ws):
    link = ws / "cases" / "link.yaml"
    link.symlink_to(ws.parent / "secret.yaml")
    (ws / "outlink").symlink_to(ws.parent, target_is_directory=True)
    status, _, data = client.get("/api/case?path=cases/link.yaml")
    assert (status, data["error"]) == (403, "outside_workspace")
    status, _, data = client.get("/api/case?path=outlink/secret.yaml")
    assert (status, data["error"]) == (403, "outside_workspace")
    status, _, data = client.post("/api/save", {"path": "outlink/written.yaml", "case": raw_case(ws, "tbone-90deg-auto.yaml")})
    assert status == 403
    assert not (ws.parent / "written.yaml").exists()


# --------------------------------------------------------------------------------------
# validate and simulate
# --------------------------------------------------------------------------------------


def test_validate_accepts_a_good_case_and_lists_every_problem_of_a_bad_one(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/validate", {"case": raw})
    assert (status, data["valid"], data["problems"]) == (200, True, [])
    raw["vehicles"][0]["mass"] = -1200
    raw["vehicles"][0]["initial"]["speed"] = "50 km"
    raw["simulation"]["dtt"] = 1
    status, _, data = client.post("/api/validate", {"case": raw})
    assert status == 200 and data["valid"] is False
    assert problems_of(data) == cli_problems(raw)
    assert {p for p, _ in problems_of(data)} == {"vehicles[0].mass", "vehicles[0].initial.speed", "simulation.dtt"}


def test_validate_reads_yaml_text_too(client):
    text = (EXAMPLES / "ricsac-style-60deg.yaml").read_text()
    status, _, data = client.post("/api/validate", {"text": text})
    assert (status, data["valid"]) == (200, True)
    status, _, data = client.post("/api/validate", {"text": "schema: crashrecon/1\nschema: again\n"})
    assert (status, data["valid"]) == (200, False) and "duplicate key" in data["problems"][0]["message"]
    status, _, data = client.post("/api/simulate", {"text": "schema: crashrecon/1\nschema: again\n"})
    assert status == 422 and "duplicate key" in data["problems"][0]["message"]


def test_simulate_returns_tracks_impacts_evidence_and_the_normalised_case(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/simulate", {"case": raw})
    assert status == 200, data
    r = data["result"]
    assert r["status"] == "at_rest" and len(r["vehicles"]) == 2
    T = len(r["time"])
    for v in r["vehicles"]:
        assert len(v["x"]) == len(v["y"]) == len(v["psi"]) == len(v["speed"]) == len(v["wheel_state"]) == T
        assert len(v["outline_b"]) >= 3 and len(v["wheels_b"]) == 4 and len(v["wheel_force"]) == 4
    assert r["impacts"] and r["impacts"][0]["automatic"] is True
    body = r["impacts"][0]["bodies"][0]
    assert {"delta_v_magnitude", "pdof_deg", "pdof_clock", "ees", "kinetic_before", "kinetic_after"} <= set(body)
    assert body["kinetic_after"] < body["kinetic_before"]
    sections = {i["section"] for i in r["evidence"]["items"]}
    assert sections == {"impact_points", "rest"}
    assert data["normalised"]["vehicles"][0]["initial"]["speed"] == pytest.approx(50 / 3.6)
    assert data["case"] == raw


def test_simulate_gives_the_same_rest_poses_as_the_engine_run_by_the_cli(client, ws):
    from crashrecon import engine
    from crashrecon.compile import compile_case

    path = ws / "cases" / "ricsac-style-60deg.yaml"
    expected = engine.simulate(compile_case(load_case(path))).rest_poses
    status, _, data = client.post("/api/simulate", {"text": path.read_text()})
    assert status == 200
    got = [v["rest_pose"] for v in data["result"]["vehicles"]]
    # the same engine on the same spec; the page's copy is cut to 7 significant digits
    for pose, ref in zip(got, expected.tolist()):
        assert pose == pytest.approx(ref, rel=1e-6, abs=1e-9)


def test_edits_are_written_in_the_units_the_file_uses(client, ws):
    raw = raw_case(ws, "ricsac-style-60deg.yaml")
    edits = [
        {"path": "vehicles[0].initial.speed", "value": 10.0, "kind": "speed"},
        {"path": "vehicles[1].initial.x", "value": 3.0, "kind": "length"},
        {"path": "impacts[0].plane_angle", "value": -2.0, "kind": "angle"},
        {"path": "vehicles[0].inputs.brake.value[0]", "value": 0.25},
        {"path": "road.mu", "value": 0.7},
    ]
    status, _, data = client.post("/api/simulate", {"case": raw, "edits": edits})
    assert status == 200, data
    case = data["case"]
    assert case["vehicles"][0]["initial"]["speed"] == "22.369 mph"
    assert case["vehicles"][1]["initial"]["x"] == "9.843 ft"
    assert case["impacts"][0]["plane_angle"] == "-114.5916 deg"
    assert case["vehicles"][0]["inputs"]["brake"] == {"at": [0], "value": [0.25]}
    assert case["road"] == {"mu": 0.7}
    n = data["normalised"]
    assert n["vehicles"][0]["initial"]["speed"] == pytest.approx(10.0, abs=1e-3)
    assert n["vehicles"][1]["initial"]["x"] == pytest.approx(3.0, abs=1e-3)


def test_moving_a_vehicle_moves_its_rest_position(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    _, _, before = client.post("/api/simulate", {"case": raw})
    edits = [{"path": "vehicles[1].initial.x", "value": 1.5, "kind": "length"}]
    _, _, after = client.post("/api/simulate", {"case": raw, "edits": edits})
    r0 = before["result"]["vehicles"][1]["rest_pose"]
    r1 = after["result"]["vehicles"][1]["rest_pose"]
    assert abs(r1[0] - r0[0]) + abs(r1[1] - r0[1]) > 0.5


def test_append_and_remove_evidence_with_edits(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    edits = [
        {"op": "append", "path": "evidence.tire_marks", "item": {"vehicle": "Eastbound", "points": [["0 m", "0 m"], ["3 m", "0.5 m"]]}},
        {"op": "remove", "path": "evidence.impact_points[0]"},
        {"op": "set", "path": "evidence.rest[0].heading", "value": 0.5, "kind": "angle"},
    ]
    status, _, data = client.post("/api/simulate", {"case": raw, "edits": edits})
    assert status == 200, data
    ev = data["case"]["evidence"]
    assert len(ev["tire_marks"]) == 1 and "impact_points" in ev and ev["impact_points"] == []
    assert ev["rest"][0]["heading"] == "28.6479 deg"
    assert "tire_marks" in {i["section"] for i in data["result"]["evidence"]["items"]}


def test_invalid_edit_answers_422_with_the_cli_problems_and_the_edited_case(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/simulate", {"case": raw, "edits": [{"path": "vehicles[0].initial.speed", "text": "-5 km/h"}]})
    assert status == 422 and data["error"] == "invalid_case"
    assert data["case"]["vehicles"][0]["initial"]["speed"] == "-5 km/h"
    assert problems_of(data) == cli_problems(data["case"])
    assert problems_of(data)[0][0] == "vehicles[0].initial.speed"


def test_an_edit_the_core_rejects_reports_the_case_path(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    raw["contact"]["penetration_time"] = "0 s"
    raw["simulation"]["t_max"] = "0.001 s"
    status, _, data = client.post("/api/simulate", {"case": raw})
    # a case the schema accepts either simulates or is refused with case-file paths
    assert status in (200, 422)
    if status == 422:
        assert all(not p["path"].startswith("options") for p in data["problems"])


@pytest.mark.parametrize("edits, where", [
    ("not a list", "edits"),
    ([{"op": "set"}], "edits[0].path"),
    ([{"op": "set", "path": "vehicles[9].initial.x", "value": 1}], "edits[0] (vehicles[9])"),
    ([{"op": "explode", "path": "road.mu", "value": 1}], "edits[0].op"),
    ([{"op": "set", "path": "road.mu"}], "edits[0]"),
    ([{"op": "set", "path": "road.mu", "value": "0.5"}], "edits[0].value"),
    ([{"op": "set", "path": "road.mu", "value": 1, "kind": "colour"}], "edits[0].kind"),
    ([{"op": "set", "path": "1bad", "value": 1}], "edits[0].path"),
    ([{"op": "append", "path": "road.mu", "item": 1}], "edits[0].path"),
])
def test_bad_edits_are_refused_with_their_location(client, ws, edits, where):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/simulate", {"case": raw, "edits": edits})
    assert (status, data["error"]) == (400, "bad_edit"), data
    assert data["problems"][0]["path"] == where


@pytest.mark.parametrize("body, status", [
    ([], 400), ("text", 400), ({}, 400), ({"case": [1, 2]}, 422), ({"case": None}, 422),
    ({"text": 12}, 400), ({"text": "a: 1", "format": "toml"}, 400), ({"case": {}, "source": 3}, 400),
])
def test_malformed_bodies_are_answered_never_crash(client, body, status):
    got, _, data = client.post("/api/simulate", body)
    assert got == status, data
    assert data["error"] and isinstance(data["message"], str)


def test_bodies_that_are_not_json_or_not_json_typed_are_refused(client):
    assert client.post("/api/simulate", raw=b"{not json", headers={"Content-Type": "application/json"})[0] == 400
    status, _, data = client.post("/api/simulate", raw=b'{"case": NaN}', headers={"Content-Type": "application/json"})
    assert (status, data["error"]) == (400, "bad_json")
    assert client.post("/api/simulate", raw=b"\xff\xfe", headers={"Content-Type": "application/json"})[0] == 400
    deep = b"[" * 100000 + b"]" * 100000
    assert client.post("/api/simulate", raw=deep, headers={"Content-Type": "application/json"})[0] == 400
    status, _, data = client.post("/api/simulate", raw=b'{"case": {}}', headers={"Content-Type": "text/plain"})
    assert (status, data["error"]) == (415, "unsupported_media_type")


def raw_http(port: int, request: bytes) -> bytes:
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(request)
        out = b""
        while True:
            chunk = s.recv(65536)
            if not chunk:
                break
            out += chunk
            if b"\r\n\r\n" in out:
                head, _, rest = out.partition(b"\r\n\r\n")
                length = [int(line.split(b":")[1]) for line in head.split(b"\r\n") if line.lower().startswith(b"content-length")]
                if length and len(rest) >= length[0]:
                    break
        return out


def test_request_bodies_are_size_limited_before_they_are_read(client):
    head = (b"POST /api/simulate HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nContent-Type: application/json\r\n"
            b"Content-Length: 999999999\r\n\r\n" % client.port)
    answer = raw_http(client.port, head)
    assert answer.startswith(b"HTTP/1.1 413")
    head = b"POST /api/simulate HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nContent-Type: application/json\r\n\r\n" % client.port
    assert raw_http(client.port, head).startswith(b"HTTP/1.1 411")
    head = (b"POST /api/simulate HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nContent-Type: application/json\r\n"
            b"Transfer-Encoding: chunked\r\n\r\n0\r\n\r\n" % client.port)
    assert raw_http(client.port, head).startswith(b"HTTP/1.1 411")
    head = (b"POST /api/simulate HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nContent-Type: application/json\r\n"
            b"Content-Length: -4\r\n\r\n" % client.port)
    assert raw_http(client.port, head).startswith(b"HTTP/1.1 400")


# --------------------------------------------------------------------------------------
# saving
# --------------------------------------------------------------------------------------


def test_save_writes_yaml_the_cli_reads_as_the_same_case(client, ws):
    raw = raw_case(ws, "ricsac-style-60deg.yaml")
    edits = [{"path": "vehicles[0].initial.speed", "value": 9.0, "kind": "speed"}]
    status, _, data = client.post("/api/save", {"path": "cases/saved.yaml", "case": raw, "edits": edits})
    assert status == 200, data
    text = (ws / "cases" / "saved.yaml").read_text()
    assert text == data["text"] and data["bytes"] == len(text.encode())
    saved = load_case(ws / "cases" / "saved.yaml")
    assert saved.vehicles[0].initial.speed == pytest.approx(9.0, abs=1e-3)
    _, _, sim = client.post("/api/simulate", {"case": raw, "edits": edits})
    assert case_hash(saved) == case_hash(parse_case(sim["case"]))
    assert "speed: 20.132 mph" in text
    assert text.startswith("schema: crashrecon/1\n")


def test_saving_over_a_case_keeps_its_leading_comments_and_examples_layout(client, ws):
    original = (ws / "cases" / "tbone-90deg-auto.yaml").read_text()
    (ws / "cases" / "over.yaml").write_text(original)
    raw = yaml.safe_load(original)
    status, _, data = client.post("/api/save", {"path": "cases/over.yaml", "case": raw})
    assert status == 200
    text = (ws / "cases" / "over.yaml").read_text()
    assert text.startswith("# 90-degree T-bone at an intersection")
    assert "    initial: {x: -14 m, y: 0 m, heading: 0 deg, speed: 50 km/h}\n" in text
    assert case_hash(loads_case(text)) == case_hash(loads_case(original))


def test_save_as_json_writes_json(client, ws):
    raw = raw_case(ws, "single-vehicle-brake-steer.yaml")
    status, _, _ = client.post("/api/save", {"path": "cases/as.json", "case": raw})
    assert status == 200
    assert json.loads((ws / "cases" / "as.json").read_text()) == raw
    assert case_hash(load_case(ws / "cases" / "as.json")) == case_hash(parse_case(raw))


def test_an_invalid_case_is_saved_only_when_asked(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    raw["vehicles"][0]["mass"] = 0
    status, _, data = client.post("/api/save", {"path": "cases/invalid.yaml", "case": raw})
    assert status == 422 and data["problems"][0]["path"] == "vehicles[0].mass"
    assert not (ws / "cases" / "invalid.yaml").exists()
    status, _, data = client.post("/api/save", {"path": "cases/invalid.yaml", "case": raw, "allow_invalid": True})
    assert status == 200 and data["valid"] is False
    assert yaml.safe_load((ws / "cases" / "invalid.yaml").read_text()) == raw
    assert client.post("/api/save", {"path": "cases/x.yaml", "case": raw, "allow_invalid": "yes"})[0] == 400


@pytest.mark.parametrize("path, status", [
    ("../escaped.yaml", 403), ("/tmp/escaped.yaml", 403), ("cases/escaped.txt", 400),
    ("nofolder/escaped.yaml", 404), (".hidden/escaped.yaml", 403), (None, 400), ("cases", 400),
])
def test_save_refuses_paths_outside_the_workspace(client, ws, path, status):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    got, _, data = client.post("/api/save", {"path": path, "case": raw})
    assert got == status, data
    assert not (ws.parent / "escaped.yaml").exists() and not Path("/tmp/escaped.yaml").exists()


def test_the_underlay_is_stored_in_the_case_and_read_back(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    underlay = {"image": "images/scene.png", "x": 1.5, "y": -2.0, "scale": 0.05, "rotation": 0.1, "opacity": 0.6}
    status, _, data = client.post("/api/save", {"path": "cases/with-underlay.yaml", "case": raw, "workspace": {"underlay": underlay}})
    assert status == 200, data
    assert not (ws / "cases" / "with-underlay.workspace.json").exists()
    written = yaml.safe_load((ws / "cases" / "with-underlay.yaml").read_text())
    # the image relative to the case file, values with units
    assert written["underlay"] == {"image": "../images/scene.png", "scale": "50 mm", "offset": ["1.5 m", "-2 m"],
                                   "rotation": "5.7296 deg", "opacity": 0.6}
    assert data["case"] == written and data["workspace"] == {"underlay": underlay}
    # the CLI reads it; the simulation and the case's fingerprint ignore it
    case = load_case(ws / "cases" / "with-underlay.yaml")
    assert case.underlay.metres_per_pixel() == pytest.approx(0.05) and case.underlay.image == "../images/scene.png"
    assert case_hash(case) == case_hash(parse_case(raw))
    _, _, opened = client.get("/api/case?path=cases/with-underlay.yaml")
    got = opened["workspace"]["underlay"]
    assert got["image"] == "images/scene.png"
    assert {k: got[k] for k in underlay if k != "image"} == pytest.approx({k: v for k, v in underlay.items() if k != "image"}, rel=1e-4)
    # saved again unchanged: the values are kept as written
    status, _, again = client.post("/api/save", {"path": "cases/with-underlay.yaml", "case": opened["case"], "workspace": opened["workspace"]})
    assert status == 200 and yaml.safe_load(again["text"])["underlay"] == written["underlay"]
    # a two-point scale is stored as such
    points = {"pixels": [[10, 5], [30, 5]], "distance": 4.0}
    two = dict(underlay, scale=0.2, scale_points=points)
    status, _, data = client.post("/api/save", {"path": "cases/with-underlay.yaml", "case": raw, "workspace": {"underlay": two}})
    assert status == 200, data
    assert data["case"]["underlay"]["scale_points"] == {"pixels": [[10, 5], [30, 5]], "distance": "4 m"}
    assert "scale" not in data["case"]["underlay"]
    assert client.get("/api/case?path=cases/with-underlay.yaml")[2]["workspace"]["underlay"]["scale"] == pytest.approx(0.2)
    # no underlay: the section goes
    status, _, data = client.post("/api/save", {"path": "cases/with-underlay.yaml", "case": data["case"], "workspace": {}})
    assert status == 200 and "underlay" not in yaml.safe_load((ws / "cases" / "with-underlay.yaml").read_text())


def test_an_old_sidecar_underlay_is_read_and_replaced_by_the_case_section(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    (ws / "cases" / "old-style.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    underlay = {"image": "images/scene.png", "x": 0.5, "y": 0.0, "scale": 0.1, "rotation": 0.0, "opacity": 0.5}
    (ws / "cases" / "old-style.workspace.json").write_text(json.dumps({"underlay": underlay}))
    _, _, opened = client.get("/api/case?path=cases/old-style.yaml")
    assert opened["workspace"] == {"underlay": underlay}
    status, _, data = client.post("/api/save", {"path": "cases/old-style.yaml", "case": opened["case"], "workspace": opened["workspace"]})
    assert status == 200, data
    assert not (ws / "cases" / "old-style.workspace.json").exists()
    assert yaml.safe_load((ws / "cases" / "old-style.yaml").read_text())["underlay"]["image"] == "../images/scene.png"


def test_an_underlay_whose_image_leads_out_of_the_workspace_is_not_offered(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    raw["underlay"] = {"image": "../../secret.png", "scale": "10 mm"}
    (ws / "cases" / "escaping-underlay.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    _, _, opened = client.get("/api/case?path=cases/escaping-underlay.yaml")
    assert opened["valid"] is True and opened["workspace"] == {}
    raw["underlay"] = {"image": "/etc/x.png", "scale": "-1 mm"}
    status, _, data = client.post("/api/validate", {"case": raw})
    assert data["valid"] is False
    assert {p["path"] for p in data["problems"]} == {"underlay.image", "underlay.scale"}


@pytest.mark.parametrize("workspace, status", [
    ({"underlay": {"image": "../secret.png"}}, 403),
    ({"underlay": {"image": "images/missing.png"}}, 400),
    ({"underlay": {"image": "cases/tbone-90deg-auto.yaml"}}, 400),
    ({"underlay": {"image": "images/scene.png", "opacity": 2}}, 400),
    ({"underlay": {"image": "images/scene.png", "scale": -1}}, 400),
    ({"underlay": {"image": "images/scene.png", "x": "1 m"}}, 400),
    ({"underlay": {"image": "images/scene.png", "script": "x"}}, 400),
    ({"underlay": {"image": "images/scene.png", "scale_points": {"pixels": [[0, 0], [0, 0]], "distance": 1}}}, 400),
    ({"underlay": {"image": "images/scene.png", "scale_points": {"pixels": [[0, 0]], "distance": 1}}}, 400),
    ({"overlay": {}}, 400), ([1], 400), ({"underlay": 3}, 400),
])
def test_bad_workspace_state_is_refused(client, ws, workspace, status):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    got, _, data = client.post("/api/save", {"path": "cases/bad-underlay.yaml", "case": raw, "workspace": workspace})
    assert got == status, data


# --------------------------------------------------------------------------------------
# images and uploads
# --------------------------------------------------------------------------------------


def test_images_are_served_from_the_workspace_only(client):
    status, headers, body = client.get("/api/file?path=images/scene.png")
    assert status == 200 and headers["content-type"] == "image/png" and body.startswith(b"\x89PNG")
    assert client.get("/api/file?path=../secret.png")[0] == 403
    assert client.get("/api/file?path=cases/tbone-90deg-auto.yaml")[0] == 400
    assert client.get("/api/file?path=images/none.png")[0] == 404


def test_upload_stores_png_and_jpeg_under_underlays_with_a_safe_name(client, ws):
    png = tiny_png(8, 8)
    status, _, data = client.post("/api/upload?name=../../../evil%20name.png", raw=png, headers={"Content-Type": "image/png"})
    assert status == 201, data
    assert data["path"] == "underlays/evil-name.png"
    assert (ws / "underlays" / "evil-name.png").read_bytes() == png
    again = client.post("/api/upload?name=evil%20name.png", raw=png, headers={"Content-Type": "image/png"})[2]
    assert again["path"] == "underlays/evil-name.png"  # same bytes: the same file
    other = client.post("/api/upload?name=evil%20name.png", raw=tiny_png(9, 9), headers={"Content-Type": "image/png"})[2]
    assert other["path"] == "underlays/evil-name-1.png"
    jpeg = b"\xff\xd8\xff\xe0" + b"\x00" * 64
    status, _, data = client.post("/api/upload?name=photo.jpeg", raw=jpeg, headers={"Content-Type": "image/jpeg"})
    assert (status, data["path"]) == (201, "underlays/photo.jpg")


def test_upload_refuses_non_images_and_wrong_types(client):
    assert client.post("/api/upload?name=x.png", raw=b"<svg/>", headers={"Content-Type": "image/png"})[0] == 415
    assert client.post("/api/upload?name=x.png", raw=tiny_png(), headers={"Content-Type": "text/html"})[0] == 415
    assert client.post("/api/upload?name=x.png", raw=b"", headers={"Content-Type": "image/png"})[0] == 400
    head = (b"POST /api/upload HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nContent-Type: image/png\r\n"
            b"Content-Length: 99999999999\r\n\r\n" % client.port)
    assert raw_http(client.port, head).startswith(b"HTTP/1.1 413")


# --------------------------------------------------------------------------------------
# report
# --------------------------------------------------------------------------------------


def test_report_is_written_into_the_workspace_and_served(client, ws):
    raw = raw_case(ws, "ricsac-style-60deg.yaml")
    status, _, data = client.post("/api/report", {"case": raw, "source": "cases/ricsac-style-60deg.yaml"})
    assert status == 201, data
    assert data["path"] == "cases/ricsac-style-60deg-report.html"
    assert (ws / data["path"]).read_text().startswith("<!DOCTYPE html>")
    status, headers, body = client.get(data["url"])
    assert status == 200 and headers["content-type"].startswith("text/html") and b"RICSAC 6" in body
    assert "script-src" not in headers["content-security-policy"]  # the report runs no script
    assert client.post("/api/report", {"case": raw, "path": "../report.html"})[0] == 403
    assert client.post("/api/report", {"case": raw, "path": "cases/report.yaml"})[0] == 400
    assert client.get("/api/report?path=../x.html")[0] == 403


# --------------------------------------------------------------------------------------
# reconstruction jobs
# --------------------------------------------------------------------------------------


def wait_job(client, job_id, timeout=40.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        status, _, data = client.get(f"/api/jobs/{job_id}")
        assert status == 200
        if data["job"]["state"] != "running":
            return data["job"]
        time.sleep(0.1)
    raise AssertionError("job did not finish")


def test_reconstruction_runs_to_completion_with_progress_and_a_fitted_case(client, ws):
    raw = raw_case(ws, "ricsac-style-60deg.yaml")
    status, _, data = client.post("/api/reconstruct", {"case": raw, "options": {"max_evals": 60, "polish_evals": 20, "restarts": 0, "colm": False}})
    assert status == 202, data
    job = data["job"]
    # the budget (max_evals) caps the search, its polish included
    assert job["state"] == "running" and job["total"] == 60
    done = wait_job(client, job["id"])
    assert done["state"] == "done", done
    assert 0 < done["evaluations"] <= 60 and done["fraction"] == 1.0
    fit = done["result"]
    assert set(fit["values"]) == {f["path"] for f in raw["free"]}
    fitted = fit["case"]
    # the fitted case keeps the file's units and is a valid case
    assert fitted["vehicles"][0]["initial"]["speed"].endswith(" mph")
    parse_case(fitted)
    assert fit["result"]["vehicles"][0]["x"]
    assert fit["normalised"]["vehicles"][0]["initial"]["speed"] == pytest.approx(fit["values"]["vehicles[0].initial.speed"], abs=1e-3)


def test_a_running_reconstruction_can_be_cancelled_and_only_one_runs_at_a_time(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/reconstruct", {"case": raw, "options": {"max_evals": 20000, "colm": False}})
    assert status == 202
    job_id = data["job"]["id"]
    status, _, busy = client.post("/api/reconstruct", {"case": raw, "options": {"max_evals": 50}})
    assert (status, busy["error"]) == (409, "busy")
    status, _, data = client.post(f"/api/jobs/{job_id}/cancel")
    assert status == 202 and data["job"]["cancel_requested"] is True
    done = wait_job(client, job_id)
    assert done["state"] == "cancelled" and done["evaluations"] < 20000
    assert "result" not in done


@pytest.mark.parametrize("options", [{"max_evals": 5}, {"max_evals": 10**9}, {"max_evals": "many"}, {"seed": -1},
                                     {"restarts": True}, {"colm": "yes"}, {"speed": 1}, [1]])
def test_reconstruct_refuses_bad_options(client, ws, options):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    assert client.post("/api/reconstruct", {"case": raw, "options": options})[0] == 400


def test_reconstruct_needs_free_parameters_and_a_valid_case(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    raw.pop("free")
    status, _, data = client.post("/api/reconstruct", {"case": raw})
    assert status == 422 and data["problems"][0]["path"] == "free"
    raw["vehicles"][0]["mass"] = -1
    assert client.post("/api/reconstruct", {"case": raw})[0] == 422


# --------------------------------------------------------------------------------------
# sensitivity and uncertainty jobs
# --------------------------------------------------------------------------------------


def test_sensitivity_study_runs_to_completion_with_progress_and_a_ranking(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/sensitivity", {"case": raw, "source": "cases/tbone-90deg-auto.yaml", "options": {"levels": 3}})
    assert status == 202, data
    job = data["job"]
    # 19 of study B's 20 parameters apply (no impulse height in a planar model), 3 levels each,
    # plus the neutral run of the detected impact's contact plane angle
    assert job["kind"] == "sensitivity" and job["state"] == "running" and job["total"] == 19 * 3 + 1
    done = wait_job(client, job["id"])
    assert done["state"] == "done", done
    assert done["evaluations"] == job["total"] and done["fraction"] == 1.0
    r = done["result"]
    assert r["levels"] == 3 and r["simulations"] == job["total"]
    assert r["vehicles"] == {"V1": "Eastbound", "V2": "Northbound"}
    means = [row["mean"] for row in r["ranking"]]
    assert len(means) == 19 and means == sorted(means, reverse=True) and means[0] > 0
    assert [row["rank"] for row in r["ranking"]] == list(range(1, 20))
    assert r["ranking"][-1]["cumulative"] == pytest.approx(100.0)
    assert {s["key"] for s in r["skipped"]} == {"collision_point_z"}
    assert [a["key"] for a in r["approximations"]] == ["contact_plane_angle"]
    series = {s["key"]: s for s in r["series"]}
    assert set(series) == {row["key"] for row in r["ranking"]}
    speed = series["collision_velocities"]
    assert speed["unit"] == "%" and speed["x"] == pytest.approx([-20, 0, 20]) and len(speed["dT"]) == 3
    assert speed["dT"][1] == pytest.approx(0, abs=1e-9)  # the reference itself


def test_sensitivity_study_can_be_restricted_to_some_parameters(client, ws):
    raw = raw_case(ws, "ricsac-style-60deg.yaml")
    status, _, data = client.post("/api/sensitivity", {"case": raw, "options": {"levels": 4, "only": ["restitution", "overlapping_width"]}})
    assert status == 202 and data["job"]["total"] == 8
    done = wait_job(client, data["job"]["id"])
    assert done["state"] == "done", done
    assert {row["key"] for row in done["result"]["ranking"]} == {"restitution", "overlapping_width"}


def test_uncertainty_study_gives_monte_carlo_quantiles_and_credible_intervals(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/uncertainty", {"case": raw, "options": {"samples": 300, "particles": 60, "seed": 3}})
    assert status == 202, data
    assert data["job"]["kind"] == "uncertainty"
    done = wait_job(client, data["job"]["id"])
    assert done["state"] == "done", done
    assert done["fraction"] == 1.0 and done["evaluations"] == done["total"] == done["result"]["simulations"]
    mc = done["result"]["monte_carlo"]
    assert mc["samples"] == 300 and sum(mc["status"].values()) == 300
    # no `uncertain` section: study B's ranges, uniform
    assert mc["inputs"] and all(i["source"] == "study B default" for i in mc["inputs"])
    rest = next(o for o in mc["outputs"] if o["output"] == "rest_x[0]")
    assert rest["p5"] <= rest["p50"] <= rest["p95"] and rest["sd"] > 0
    assert sum(rest["histogram"]["counts"]) == rest["n"] and len(rest["histogram"]["edges"]) == len(rest["histogram"]["counts"]) + 1
    post = done["result"]["posterior"]
    assert post["particles"] == 60 and post["evaluations"] >= 60
    assert [s["name"] for s in post["speeds"]] == ["Eastbound", "Northbound"]
    for s in post["speeds"]:
        assert s["ci95"][0] <= s["ci90"][0] <= s["median"] <= s["ci90"][1] <= s["ci95"][1]
        assert sum(s["histogram"]["counts"]) == 60
    # free parameters are labelled by path and vehicle name; study B's nuisance inputs follow them
    assert {q["parameter"].split(" (")[0] for q in post["parameters"] if q["role"] == "free"} == {f["path"] for f in raw["free"]}
    assert post["checks"] and all("median_z" in c for c in post["checks"])


def test_uncertainty_uses_the_declared_inputs_and_skips_a_posterior_it_cannot_have(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    raw.pop("free")
    raw["uncertain"] = [{"path": "road.mu", "distribution": {"distribution": "uniform", "low": 0.6, "high": 0.9}}]
    status, _, data = client.post("/api/uncertainty", {"case": raw, "options": {"samples": 50}})
    assert status == 202, data
    done = wait_job(client, data["job"]["id"])
    assert done["state"] == "done", done
    r = done["result"]
    assert [i["name"] for i in r["monte_carlo"]["inputs"]] == ["road.mu"] and r["monte_carlo"]["inputs"][0]["source"] == "case"
    assert r["posterior"] is None and "no free parameters" in r["notes"][0]
    # a posterior alone cannot be had
    status, _, data = client.post("/api/uncertainty", {"case": raw, "options": {"samples": 0, "particles": 50}})
    assert status == 422 and data["problems"][0]["path"] == "free"


def test_a_running_study_can_be_cancelled_and_blocks_other_jobs(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post("/api/uncertainty", {"case": raw, "options": {"samples": 20000, "particles": 2000}})
    assert status == 202, data
    job_id = data["job"]["id"]
    for url in ("/api/sensitivity", "/api/reconstruct", "/api/uncertainty"):
        status, _, busy = client.post(url, {"case": raw})
        assert (status, busy["error"]) == (409, "busy")
    time.sleep(0.2)
    status, _, data = client.post(f"/api/jobs/{job_id}/cancel")
    assert status == 202 and data["job"]["cancel_requested"] is True
    done = wait_job(client, job_id, timeout=15)
    assert done["state"] == "cancelled" and "result" not in done
    assert done["evaluations"] < 20000 and done["fraction"] < 1


@pytest.mark.parametrize("url, options", [
    ("/api/sensitivity", {"levels": 2}), ("/api/sensitivity", {"levels": 1000}), ("/api/sensitivity", {"levels": "5"}),
    ("/api/sensitivity", {"only": []}), ("/api/sensitivity", {"only": ["nope"]}), ("/api/sensitivity", {"only": "restitution"}),
    ("/api/sensitivity", {"samples": 10}), ("/api/sensitivity", [1]),
    ("/api/uncertainty", {"samples": 0, "particles": 0}), ("/api/uncertainty", {"samples": -1}),
    ("/api/uncertainty", {"samples": 10**6}), ("/api/uncertainty", {"particles": 5}), ("/api/uncertainty", {"seed": -1}),
    ("/api/uncertainty", {"samples": True}), ("/api/uncertainty", {"levels": 5}),
])
def test_studies_refuse_bad_options(client, ws, url, options):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, _, data = client.post(url, {"case": raw, "options": options})
    assert status == 400, data
    assert data["error"] == "bad_request"


@pytest.mark.parametrize("url", ["/api/sensitivity", "/api/uncertainty"])
def test_studies_need_a_valid_case(client, ws, url):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    raw["vehicles"][0]["mass"] = -1
    status, _, data = client.post(url, {"case": raw})
    assert status == 422 and data["problems"][0]["path"] == "vehicles[0].mass"
    assert client.post(url, {"text": "schema: crashrecon/1\nvehicles: ["})[0] == 422
    assert client.post(url, {"nothing": 1})[0] == 400
    assert client.post(url, [])[0] == 400


def test_unknown_jobs_are_not_found(client):
    assert client.get("/api/jobs/job-99999")[0] == 404
    assert client.get("/api/jobs/../../etc")[0] == 404
    assert client.post("/api/jobs/nope/cancel")[0] == 404


# --------------------------------------------------------------------------------------
# cross-origin and host guards; methods
# --------------------------------------------------------------------------------------


def test_no_cors_headers_and_cross_site_requests_are_refused(client, ws):
    raw = raw_case(ws, "tbone-90deg-auto.yaml")
    status, headers, _ = client.request("OPTIONS", "/api/simulate", headers={
        "Origin": "http://evil.example", "Access-Control-Request-Method": "POST"})
    assert status == 405 and not any(k.startswith("access-control") for k in headers)
    status, headers, data = client.post("/api/simulate", {"case": raw}, headers={"Origin": "http://evil.example"})
    assert (status, data["error"]) == (403, "cross_origin")
    assert not any(k.startswith("access-control") for k in headers)
    status, _, _ = client.post("/api/simulate", {"case": raw}, headers={"Origin": f"http://127.0.0.1:{client.port}"})
    assert status == 200
    assert client.post("/api/simulate", {"case": raw}, headers={"Origin": "null"})[0] == 403


def test_requests_for_another_host_name_are_refused(client):
    status, _, data = client.get("/api/info", headers={"Host": "attacker.example"})
    assert (status, data["error"]) == (421, "wrong_host")
    assert client.get("/", headers={"Host": "rebind.example:80"})[0] == 421
    assert client.get("/api/info", headers={"Host": f"localhost:{client.port}"})[0] == 200


def test_wrong_methods_and_unknown_endpoints(client):
    status, _, data = client.request("DELETE", "/api/case?path=cases/tbone-90deg-auto.yaml")
    assert status == 405 and data["allowed"] == ["GET"]
    assert client.request("PUT", "/api/simulate", {"case": {}})[0] == 405
    assert client.get("/api/simulate")[0] == 405
    assert client.get("/api/nothing")[0] == 404
    assert client.post("/", {"a": 1})[0] == 405
    status, headers, body = client.request("HEAD", "/api/info")
    assert status == 200 and body == b""


def test_the_server_keeps_answering_after_bad_requests(client):
    for _ in range(3):
        client.post("/api/simulate", raw=b"\x00" * 100, headers={"Content-Type": "application/json"})
        raw_http(client.port, b"GARBAGE\r\n\r\n")
    assert client.get("/api/info")[0] == 200


# --------------------------------------------------------------------------------------
# OpenAPI document
# --------------------------------------------------------------------------------------


def test_openapi_document_is_valid_and_lists_every_route(client):
    status, _, doc = client.get("/openapi.json")
    assert status == 200
    validator = pytest.importorskip("openapi_spec_validator")
    validator.validate(doc)
    from crashrecon.web.server import _route_table

    documented = {(m.upper(), p) for p, item in doc["paths"].items() for m in item}
    routes = set()
    for method, pattern, _, _ in _route_table(_FakeApi()):
        path = pattern.pattern.replace("([^/]{1,64})", "{id}")
        routes.add((method, path))
    assert routes == documented


class _FakeApi:
    def __getattr__(self, name):
        return lambda *a: None


# --------------------------------------------------------------------------------------
# the command
# --------------------------------------------------------------------------------------


def test_serve_command_prints_the_url_serves_and_stops_on_ctrl_c(tmp_path):
    import signal
    import subprocess
    import sys
    import urllib.request

    ws = make_workspace(tmp_path)
    proc = subprocess.Popen([sys.executable, "-m", "crashrecon.cli", "serve", "cases/tbone-90deg-auto.yaml", "--port", "0"],
                            cwd=ws, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            # Ctrl-C as in a terminal: a test run started in the background of a
                            # shell without job control inherits SIGINT ignored, and Python then
                            # keeps ignoring it (no KeyboardInterrupt, the server never stops)
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        line = proc.stdout.readline()
        assert line.startswith("crashrecon workspace: http://127.0.0.1:"), line + proc.stderr.read()
        url = line.split()[-1]
        assert url.endswith("?case=cases/tbone-90deg-auto.yaml")
        base = url.split("?")[0]
        info = json.loads(urllib.request.urlopen(base + "api/info", timeout=10).read())
        assert info["case"] == "cases/tbone-90deg-auto.yaml"
        proc.send_signal(signal.SIGINT)
        # the exit may wait for the server's warm-up thread (Api._warm_up imports the study
        # modules, SciPy among them), a few seconds on a loaded machine
        out, err = proc.communicate(timeout=30)
        assert proc.returncode == 0, err
        assert "stopped" in out
    finally:
        if proc.poll() is None:
            proc.kill()


def test_serve_command_refuses_a_case_outside_the_workspace(tmp_path):
    from typer.testing import CliRunner

    from crashrecon import cli

    ws = make_workspace(tmp_path)
    cwd = os.getcwd()
    os.chdir(ws)
    try:
        result = CliRunner().invoke(cli.app, ["serve", str(tmp_path / "secret.yaml"), "--port", "0"])
        assert result.exit_code == 2 and "outside the workspace" in result.output
        result = CliRunner().invoke(cli.app, ["serve", "cases/missing.yaml"])
        assert result.exit_code == 2 and "not found" in result.output
    finally:
        os.chdir(cwd)


def _serve(args, cwd):
    """Start `crashrecon serve ARGS --port 0`; (process, base URL, printed lines)."""
    import subprocess
    import sys

    proc = subprocess.Popen([sys.executable, "-m", "crashrecon.cli", "serve", *args, "--port", "0"],
                            cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = proc.stdout.readline()
    second = proc.stdout.readline()
    if not first.startswith("crashrecon workspace: "):
        proc.kill()
        raise AssertionError(first + second + proc.stderr.read())
    return proc, first.split()[-1], first + second


def test_serve_with_a_folder_opens_it_as_the_workspace_with_its_first_case(tmp_path):
    """`crashrecon serve examples/` as the README prints it: the folder is the workspace, its
    cases are listed and the first opens (before: "case file not found", exit 2)."""
    import urllib.request

    ws = make_workspace(tmp_path)
    proc, url, printed = _serve(["workspace/cases/"], tmp_path)
    try:
        assert url.endswith("?case=imperial-units.yaml"), printed
        assert "4 case file(s), opening imperial-units.yaml" in printed
        base = url.split("?")[0]
        info = json.loads(urllib.request.urlopen(base + "api/info", timeout=10).read())
        assert info["workspace"] == str((ws / "cases").resolve()) and info["case"] == "imperial-units.yaml"
        files = json.loads(urllib.request.urlopen(base + "api/files", timeout=10).read())
        assert files["cases"] == sorted(n for n in os.listdir(ws / "cases"))
        case = json.loads(urllib.request.urlopen(base + "api/case?path=tbone-90deg-auto.yaml", timeout=10).read())
        assert case["valid"] is True
    finally:
        proc.kill()
        proc.communicate(timeout=30)


def test_serve_with_a_folder_inside_a_given_workspace_opens_the_folders_first_case(tmp_path):
    import urllib.request

    ws = make_workspace(tmp_path)
    (ws / "more").mkdir()
    (ws / "more" / "a-case.yaml").write_text((ws / "cases" / "tbone-90deg-auto.yaml").read_text())
    proc, url, printed = _serve(["cases", "--workspace", "."], ws)
    try:
        assert url.endswith("?case=cases/imperial-units.yaml"), printed
        info = json.loads(urllib.request.urlopen(url.split("?")[0] + "api/info", timeout=10).read())
        assert info["workspace"] == str(ws.resolve())
    finally:
        proc.kill()
        proc.communicate(timeout=30)
    # a folder with no cases still serves, and says so
    (ws / "empty").mkdir()
    proc, url, printed = _serve(["empty"], ws)
    try:
        assert "?case=" not in url and "no case files" in printed
    finally:
        proc.kill()
        proc.communicate(timeout=30)


def test_serve_refuses_a_folder_outside_the_workspace(tmp_path):
    from typer.testing import CliRunner

    from crashrecon import cli

    ws = make_workspace(tmp_path)
    (tmp_path / "elsewhere").mkdir()
    result = CliRunner().invoke(cli.app, ["serve", str(tmp_path / "elsewhere"), "--workspace", str(ws), "--port", "0"])
    assert result.exit_code == 2 and "outside the workspace" in result.output


def test_a_3d_case_is_simulated_with_roll_pitch_heave_and_its_terrain_for_the_page(client):
    heights = [[0.0] * 12 + [0.12] * 8 for _ in range(3)]  # a 12 cm kerb at x = 2 m
    case = {"schema": "crashrecon/1", "contact": {"enabled": False},
            "vehicles": [{"name": "car", "mass": "1500 kg", "cg_to_front_axle": "1.2 m", "wheelbase": "2.7 m",
                          "track_front": "1.5 m", "track_rear": "1.5 m", "cg_height": "0.55 m", "length": "4.5 m",
                          "width": "1.8 m", "front_overhang": "0.9 m", "dynamics": "3d",
                          "initial": {"x": "-6 m", "y": "0 m", "heading": "0 deg", "speed": "30 km/h"},
                          "inputs": {"brake": {"at": ["0 s", "1.5 s"], "value": [0, 1]}}}],
            "terrain": {"grid": {"origin": ["-10 m", "-10 m"], "spacing": ["1 m", "10 m"], "heights": heights}}}
    status, _, data = client.post("/api/simulate", {"case": case})
    assert status == 200, data
    v = data["result"]["vehicles"][0]
    assert len(v["roll"]) == len(v["pitch"]) == len(v["heave"]) == len(data["result"]["time"])
    # the car climbs the kerb: its CG ends 12 cm higher than it started
    assert v["heave"][0] == pytest.approx(0.55, abs=1e-3) and v["heave"][-1] == pytest.approx(0.67, abs=0.01)
    assert max(v["pitch"]) > 0.01  # nose down under the braking
    t = data["result"]["terrain"]
    assert (t["kind"], t["nx"], t["ny"]) == ("grid", 20, 3) and t["h"][12] == 12  # heights in cm
    # the 3D playback view's data: the body box about the CG and per kept frame the CG height (mm)
    view = data["result"]["view3d"]
    (body,) = view["vehicles"]
    assert body["is3d"] and len(body["z"]) == len(body["roll"]) == len(data["result"]["time"])
    assert body["z"][-1] == round(1000 * v["heave"][-1]) and body["box"][0] < 0 < body["box"][3]
    assert view["terrain"]["kind"] == "grid"
    # and the page can load the view's scripts from the workspace (vendored three.js: no CDN)
    for name in ("three.min.js", "view3d.js"):
        status, headers, body_bytes = client.get(f"/static/{name}")
        assert status == 200 and len(body_bytes) > 1000, name
