"""The web workspace in a real browser: open a case, drag a vehicle and see its rest
position change, edit a speed, show errors inline, undo/redo, place evidence, move the
impulse point, scale an underlay by two points (stored in the case), run a reconstruction and
a sensitivity study to completion, export the scene, save the case and check the file. Every
step leaves a screenshot.

The edit → redraw latency (from the edit to the redrawn scene with the new simulation) is
measured over discrete edits and written to ``latency.json`` among the artifacts; tests
assert no wall-clock time (benchmarks print numbers, tests check claims).
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys

import pytest
import yaml

from web_helpers import make_workspace, tiny_png

from crashrecon.case import load_case


@pytest.fixture(scope="module")
def ws(tmp_path_factory):
    return make_workspace(tmp_path_factory.mktemp("e2e"))


@pytest.fixture(scope="module")
def server(ws):
    # its own process, as `crashrecon serve` runs for a user (the browser driver here would
    # otherwise share the interpreter lock with the server and slow it down)
    proc = subprocess.Popen([sys.executable, "-m", "crashrecon.cli", "serve", "cases/tbone-90deg-auto.yaml", "--port", "0"],
                            cwd=ws, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    if not line.startswith("crashrecon workspace: "):
        proc.kill()
        raise RuntimeError(f"crashrecon serve did not start: {line}{proc.stderr.read()}")
    yield line.split()[-1].split("?")[0]
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()


@pytest.fixture(scope="module")
def page(browser, server):
    context = browser.new_context(viewport={"width": 1400, "height": 900}, bypass_csp=True, accept_downloads=True)
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    # 4xx answers are logged by the browser as failed loads; they are expected (invalid edits)
    pg.on("console", lambda m: errors.append(m.text) if m.type == "error" and "Failed to load resource" not in m.text else None)
    pg.on("dialog", lambda d: d.accept())
    pg.goto(server + "?case=cases/tbone-90deg-auto.yaml")
    pg.wait_for_function("() => window.crashrecon && window.crashrecon.state.result !== null", timeout=20000)
    pg.evaluate("() => window.crashrecon.ready")
    pg.errors = errors
    yield pg
    context.close()


def idle(page):
    page.evaluate("() => window.crashrecon.idle()")


def state(page, expr):
    return page.evaluate(f"() => {{ const s = window.crashrecon.state; return {expr}; }}")


def shot(page, artifacts, name):
    page.screenshot(path=str(artifacts / f"{name}.png"))


def page_point(page, x, y):
    return page.evaluate(f"() => window.crashrecon.worldToPage({x}, {y})")


def drag(page, start, end, steps=8):
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(*end, steps=steps)
    page.mouse.up()
    idle(page)


def test_open_case_draws_the_scene_and_the_results(page, artifacts):
    shot(page, artifacts, "01-open")
    assert state(page, "s.path") == "cases/tbone-90deg-auto.yaml"
    assert state(page, "s.result.vehicles.length") == 2
    assert page.locator("#table-vehicles tr").count() == 3
    assert page.locator("#table-impacts tr").count() > 2
    assert page.locator("#table-evidence tr").count() == 4
    # the canvas is drawn: many non-white pixels
    painted = page.evaluate("""() => { const c = document.getElementById('scene'); const d = c.getContext('2d')
        .getImageData(0, 0, c.width, c.height).data; let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] < 200) n++; return n; }""")
    assert painted > 2000
    assert page.errors == []


def test_dragging_a_vehicle_changes_its_rest_position(page, artifacts):
    before = state(page, "s.result.vehicles[1].rest_pose")
    x0 = state(page, "s.normalised.vehicles[1].initial.x")
    y0 = state(page, "s.normalised.vehicles[1].initial.y")
    start = page_point(page, x0, y0 - 1.0)  # on the body, behind the CG
    drag(page, start, (start[0] + 45, start[1]))
    shot(page, artifacts, "02-drag-vehicle")
    x1 = state(page, "s.normalised.vehicles[1].initial.x")
    assert x1 > x0 + 1.0
    raw_x = state(page, "s.raw.vehicles[1].initial.x")
    assert raw_x.endswith(" m") and float(raw_x.split()[0]) == pytest.approx(x1, abs=1e-3)
    after = state(page, "s.result.vehicles[1].rest_pose")
    assert math.hypot(after[0] - before[0], after[1] - before[1]) > 0.3
    assert page.evaluate("() => window.crashrecon.undoStack.length") == 1


def test_rotating_a_vehicle_with_its_knob_changes_the_heading(page, artifacts):
    h0 = state(page, "s.normalised.vehicles[0].initial.heading")
    knob = page.evaluate("() => window.crashrecon.vehicleHandles(0).rotate")
    cg = page.evaluate("() => window.crashrecon.vehicleHandles(0).cg")
    start = page_point(page, *knob)
    # swing the knob 10 degrees counter-clockwise about the CG
    r = math.hypot(knob[0] - cg[0], knob[1] - cg[1])
    a = math.atan2(knob[1] - cg[1], knob[0] - cg[0]) + math.radians(10)
    end = page_point(page, cg[0] + r * math.cos(a), cg[1] + r * math.sin(a))
    drag(page, start, end)
    shot(page, artifacts, "03-rotate-vehicle")
    h1 = state(page, "s.normalised.vehicles[0].initial.heading")
    assert math.degrees(h1 - h0) == pytest.approx(10, abs=1.5)
    assert state(page, "s.raw.vehicles[0].initial.heading").endswith(" deg")


def test_editing_a_speed_in_the_panel_resimulates(page, artifacts):
    speed = page.locator('#tab-vehicles input[data-path="vehicles[0].initial.speed"]')
    rest_before = state(page, "s.result.vehicles[0].rest_pose")
    speed.fill("60")
    speed.press("Enter")
    idle(page)
    shot(page, artifacts, "04-edit-speed")
    assert state(page, "s.raw.vehicles[0].initial.speed") == "60 km/h"
    assert state(page, "s.normalised.vehicles[0].initial.speed") == pytest.approx(60 / 3.6)
    assert state(page, "s.result.vehicles[0].rest_pose") != rest_before


def test_an_invalid_value_shows_the_cli_message_inline_and_undo_restores(page, artifacts):
    speed = page.locator('#tab-vehicles input[data-path="vehicles[0].initial.speed"]')
    speed.fill("-5")
    speed.press("Enter")
    idle(page)
    shot(page, artifacts, "05-invalid-speed")
    assert "invalid" in speed.get_attribute("class")
    error = page.locator("#tab-vehicles .field-error:not([hidden])").first
    assert "must be >= 0" in error.inner_text()
    assert page.locator("#problems").is_visible()
    assert "vehicles[0].initial.speed" in page.locator("#problems").inner_text()
    page.click("#btn-undo")
    idle(page)
    assert state(page, "s.raw.vehicles[0].initial.speed") == "60 km/h"
    assert state(page, "s.problems.length") == 0
    page.click("#btn-redo")
    idle(page)
    assert state(page, "s.raw.vehicles[0].initial.speed") == "-5 km/h"
    page.click("#btn-undo")
    idle(page)
    assert not page.locator("#problems").is_visible()


def test_edit_to_redraw_latency_is_measured(page, artifacts):
    page.evaluate("() => { window.crashrecon.latencies = []; window.crashrecon.fullLatencies = []; window.crashrecon.serverMs = []; }")
    speed = page.locator('#tab-vehicles input[data-path="vehicles[1].initial.speed"]')
    speed.click()
    for k in range(30):
        speed.press("ArrowUp" if k % 2 == 0 else "ArrowDown")
        idle(page)
    mu = page.locator('#tab-vehicles input[data-path="vehicles[0].initial.yaw_rate"]')
    mu.click()
    for k in range(10):
        mu.press("ArrowUp" if k % 2 == 0 else "ArrowDown")
        idle(page)
    summary = page.evaluate("() => window.crashrecon.latencySummary()")
    # drags: every pointer move is an edit; moves that arrive while a simulation is in
    # flight wait for it and are sent together (only the newest position), so their
    # latency includes that wait
    page.evaluate("() => { window.crashrecon.latencies = []; }")
    for k in range(10):
        x = state(page, "s.normalised.vehicles[1].initial.x")
        y = state(page, "s.normalised.vehicles[1].initial.y")
        start = page_point(page, x, y - 1.0)
        drag(page, start, (start[0] + (12 if k % 2 == 0 else -12), start[1]), steps=4)
    dragging = page.evaluate("() => window.crashrecon.latencySummary()")
    summary["drag"] = {k: dragging[k] for k in ("edits", "p50", "p95", "max")}
    summary["load_average_1min"] = os.getloadavg()[0]
    summary["cpus"] = os.cpu_count()
    (artifacts / "latency.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"\nedit → redraw latency over {summary['edits']} edits: p50 {summary['p50']:.1f} ms, "
          f"p95 {summary['p95']:.1f} ms (panel, plots, tables too: p95 {summary['full_p95']:.1f} ms; "
          f"request p95 {summary['server_p95']:.1f} ms); drag moves: p95 {dragging['p95']:.1f} ms over "
          f"{dragging['edits']}; load average {summary['load_average_1min']:.1f} on {summary['cpus']} CPUs")
    assert summary["edits"] == 40 and dragging["edits"] == 40


def test_placing_and_dragging_rest_evidence(page, artifacts):
    count = state(page, "s.normalised.evidence.rest.length")
    page.click('#tools button[data-mode="add-rest"]')
    target = page_point(page, 8.0, -3.0)
    page.mouse.click(*target)
    idle(page)
    assert state(page, "s.normalised.evidence.rest.length") == count + 1
    new = state(page, f"s.normalised.evidence.rest[{count}].position")
    assert new == pytest.approx([8.0, -3.0], abs=0.2)
    drag(page, target, (target[0], target[1] - 40))
    moved = state(page, f"s.normalised.evidence.rest[{count}].position")
    assert moved[1] > new[1] + 1.0
    shot(page, artifacts, "06-rest-evidence")
    assert page.locator(f'[data-evidence="evidence.rest[{count}]"]').count() == 1


def test_scaling_an_underlay_by_two_points(page, artifacts, ws, tmp_path):
    image = tmp_path / "diagram.png"
    image.write_bytes(tiny_png(200, 100, pattern=True))
    page.click('#tabs button[data-tab="underlay"]')
    page.set_input_files("#underlay-upload", str(image))
    page.wait_for_function("() => window.crashrecon.state.sidecar.underlay && window.crashrecon.underlayImg && window.crashrecon.underlayImg.complete")
    assert (ws / "underlays" / "diagram.png").is_file()
    page.locator("#underlay-opacity").fill("0.4")
    page.locator("#underlay-opacity").press("Enter")
    page.click("#btn-underlay-pick")
    u = state(page, "s.sidecar.underlay")
    p1 = page_point(page, u["x"] - 20 * u["scale"], u["y"])
    p2 = page_point(page, u["x"] + 60 * u["scale"], u["y"])
    page.mouse.click(*p1)
    page.mouse.click(*p2)
    page.locator("#underlay-distance").fill("10")
    page.click("#btn-underlay-apply")
    shot(page, artifacts, "07-underlay-scaled")
    scaled = state(page, "s.sidecar.underlay")
    # 80 image pixels between the picks are now 10 m
    assert scaled["scale"] == pytest.approx(10 / 80, rel=0.02)
    assert scaled["opacity"] == pytest.approx(0.4)
    (a, b) = scaled["scale_points"]["pixels"]
    assert math.dist(a, b) == pytest.approx(80, rel=0.02) and scaled["scale_points"]["distance"] == pytest.approx(10)
    page.click('#tabs button[data-tab="vehicles"]')


def test_export_png_and_svg(page, artifacts):
    with page.expect_download() as d:
        page.click("#btn-png")
    png = artifacts / "export-scene.png"
    d.value.save_as(png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with page.expect_download() as d:
        page.click("#btn-svg")
    svg = artifacts / "export-scene.svg"
    d.value.save_as(svg)
    text = svg.read_text()
    assert text.startswith("<svg") and "<path" in text and "data:image/png;base64," in text


def test_reconstruction_runs_to_completion_and_the_fit_can_be_applied(page, artifacts):
    page.locator("#recon-evals").fill("60")
    page.locator("#recon-colm").uncheck()
    page.click("#btn-reconstruct")
    page.wait_for_selector("#recon-progress:not([hidden])", timeout=5000)
    shot(page, artifacts, "08-reconstruct-running")
    page.wait_for_selector("#fit-bar:not([hidden])", timeout=40000)
    shot(page, artifacts, "09-reconstruct-done")
    assert "fit after" in page.locator("#fit-text").inner_text()
    values = page.evaluate("() => window.crashrecon.fit.values")
    page.click("#btn-fit-apply")
    idle(page)
    assert state(page, "s.normalised.vehicles[0].initial.speed") == pytest.approx(values["vehicles[0].initial.speed"], abs=1e-3)
    assert state(page, "s.raw.vehicles[0].initial.speed").endswith(" km/h")


def test_sensitivity_study_runs_from_the_page_and_shows_the_ranking(page, artifacts):
    page.click('#tabs button[data-tab="analyses"]')
    page.locator("#oat-levels").fill("5")
    page.click("#btn-oat")
    page.wait_for_selector("#table-oat", timeout=20000)
    page.wait_for_function("() => !window.crashrecon.job || window.crashrecon.job.state !== 'running'")
    shot(page, artifacts, "09b-sensitivity-done")
    rows = page.locator("#table-oat tr")
    assert rows.count() >= 10
    job = page.evaluate("() => window.crashrecon.job")
    assert job["state"] == "done" and job["kind"] == "sensitivity" and job["fraction"] == 1.0
    ranking = job["result"]["ranking"]
    assert [r["mean"] for r in ranking] == sorted((r["mean"] for r in ranking), reverse=True)
    assert rows.nth(1).locator("td").nth(1).inner_text().endswith(ranking[0]["label"])
    assert page.locator("#recon-progress").is_hidden() and page.locator("#btn-cancel").is_hidden()
    assert page.is_enabled("#btn-oat")
    # the Pareto bars are drawn
    painted = page.evaluate("""() => { const c = document.getElementById('oat-chart'); const d = c.getContext('2d')
        .getImageData(0, 0, c.width, c.height).data; let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] < 200) n++; return n; }""")
    assert painted > 1000
    page.click('#tabs button[data-tab="vehicles"]')


def test_save_writes_the_case_the_cli_reads(page, artifacts, ws):
    page.click("#btn-save")
    page.wait_for_function("() => window.crashrecon.lastSaved && !window.crashrecon.state.dirty")
    shot(page, artifacts, "10-saved")
    path = ws / "cases" / "tbone-90deg-auto.yaml"
    text = path.read_text()
    assert text.startswith("# 90-degree T-bone")
    case = load_case(path)
    assert case.vehicles[0].initial.speed == pytest.approx(state(page, "s.normalised.vehicles[0].initial.speed"), abs=1e-3)
    assert case.vehicles[1].initial.x == pytest.approx(state(page, "s.normalised.vehicles[1].initial.x"), abs=1e-3)
    assert yaml.safe_load(text) == state(page, "s.raw")
    # the underlay is stored in the case, its image relative to the case file
    assert not (ws / "cases" / "tbone-90deg-auto.workspace.json").exists()
    assert case.underlay.image == "../underlays/diagram.png"
    assert case.underlay.scale_points is not None and case.underlay.metres_per_pixel() == pytest.approx(10 / 80, rel=0.02)
    assert case.underlay.opacity == pytest.approx(0.4)
    # save as: a new file next to it
    page.click("#btn-save-as")
    page.locator("#save-as-path").fill("cases/tbone-copy.yaml")
    page.click("#btn-save-as-ok")
    page.wait_for_function("() => window.crashrecon.lastSaved && window.crashrecon.lastSaved.path === 'cases/tbone-copy.yaml'")
    assert state(page, "s.path") == "cases/tbone-copy.yaml"
    assert load_case(ws / "cases" / "tbone-copy.yaml").vehicles[0].initial.speed == case.vehicles[0].initial.speed


def test_dragging_the_impulse_point_and_rotating_the_contact_plane(page, artifacts, ws):
    page.select_option("#file-select", "cases/ricsac-style-60deg.yaml")
    page.click("#btn-open")
    page.wait_for_function("() => window.crashrecon.state.path === 'cases/ricsac-style-60deg.yaml' && window.crashrecon.state.result")
    idle(page)
    p0 = state(page, "s.normalised.impacts[0].point")
    start = page_point(page, *p0)
    drag(page, start, (start[0] + 15, start[1] - 10))
    p1 = state(page, "s.normalised.impacts[0].point")
    assert p1[0] > p0[0] and p1[1] > p0[1]
    assert state(page, "s.raw.impacts[0].point")[0].endswith(" m")
    a0 = state(page, "s.normalised.impacts[0].plane_angle")
    knob = page.evaluate("() => window.crashrecon.handles.find((h) => h.kind === 'impact-plane')")
    r = math.hypot(knob["x"] - p1[0], knob["y"] - p1[1])
    end = page_point(page, p1[0] + r * math.cos(a0 + math.radians(8)), p1[1] + r * math.sin(a0 + math.radians(8)))
    drag(page, page_point(page, knob["x"], knob["y"]), end)
    a1 = state(page, "s.normalised.impacts[0].plane_angle")
    assert math.degrees(a1 - a0) == pytest.approx(8, abs=1.5)
    assert state(page, "s.raw.impacts[0].plane_angle").endswith(" deg")
    page.click('#tabs button[data-tab="collision"]')
    shot(page, artifacts, "11-impulse-point")
    eps = page.locator('#tab-collision input[data-path="impacts[0].restitution"]')
    eps.fill("0.2")
    eps.press("Enter")
    idle(page)
    assert state(page, "s.raw.impacts[0].restitution") == 0.2
    page.evaluate("() => window.crashrecon.setTime(0.8)")
    shot(page, artifacts, "12-playback-0.8s")
    assert page.errors == []


def test_energy_evidence_is_edited_in_kj_and_compared_with_the_impact(page, artifacts):
    # an energy item (as `crashrecon crush-energy` gives it) on the open RICSAC-style case:
    # the panel shows it in kJ, the result compares it with the simulated impact, and an
    # edit typed in kJ is written to the file in kJ
    page.evaluate("() => window.crashrecon.edit([{ op: 'append', path: 'evidence.energy', "
                  "item: { label: 'CRASH3', energy: '98.8 kJ', tolerance: '40 kJ' } }])")
    idle(page)
    page.click('#tabs button[data-tab="evidence"]')
    field = page.locator('#tab-evidence input[data-path="evidence.energy[0].energy"]')
    assert field.input_value() == "98.8"
    item = state(page, "s.result.evidence.items.find((it) => it.section === 'energy')")
    assert item["residual"]["energy"] == pytest.approx(item["simulated"]["energy"] - 98_800.0)
    assert item["normalised_error"] is not None
    field.fill("80")
    field.press("Enter")
    idle(page)
    shot(page, artifacts, "13-energy-evidence")
    assert state(page, "s.raw.evidence.energy[0].energy") == "80 kJ"
    assert state(page, "s.normalised.evidence.energy[0].energy") == pytest.approx(80_000.0)
    assert page.errors == []


def _open(page, path):
    page.select_option("#file-select", path)
    page.click("#btn-open")
    page.wait_for_function(f"() => window.crashrecon.state.path === '{path}' && window.crashrecon.state.result")
    idle(page)


def test_choosing_how_sustained_contact_is_resolved_is_written_to_the_case_and_resimulates(page, artifacts):
    # the T-bone case has automatic contact resolved every step (one impulse, one sustained
    # contact); switching to PC-Crash's secondary impulses, then their point, writes each
    # choice to the file and reruns the engine with it
    _open(page, "cases/tbone-90deg-auto.yaml")
    page.click('#tabs button[data-tab="collision"]')
    assert state(page, "s.normalised.contact.sustained") == "per_step"
    assert state(page, "s.result.impacts.length") == 1 and state(page, "s.result.contacts.length") == 1
    page.locator('#tab-collision select[data-path="contact.sustained"]').select_option(label="secondary impulses (PC-Crash)")
    idle(page)
    assert state(page, "s.raw.contact.sustained") == "secondary_impulses"
    assert state(page, "s.result.impacts.length") > 1 and state(page, "s.result.contacts.length") == 0
    choice = page.locator('#tab-collision select[data-path="contact.secondary_point"]')
    assert state(page, "s.normalised.contact.secondary_point") == "centroid"
    choice.select_option(label="fastest-approaching point")
    idle(page)
    shot(page, artifacts, "14-secondary-point")
    assert state(page, "s.raw.contact.secondary_point") == "fastest_approach"
    assert state(page, "s.normalised.contact.secondary_point") == "fastest_approach"
    assert state(page, "s.result.impacts.length") >= 1
    assert page.errors == []


def test_an_impulse_ratio_typed_for_detected_impacts_makes_them_sideswipes_of_that_ratio(page, artifacts):
    # Brach's impulse ratio as a fraction of mu0 instead of the friction law: typed into the
    # contact card, written to the case, and every detected impact exchanges that ratio
    _open(page, "cases/tbone-90deg-auto.yaml")
    page.click('#tabs button[data-tab="collision"]')
    field = page.locator('#tab-collision input[data-path="contact.impulse_ratio"]')
    field.fill("0.8")
    field.press("Enter")
    idle(page)
    assert state(page, "s.raw.contact.impulse_ratio") == pytest.approx(0.8)
    first = state(page, "s.result.impacts[0]")
    assert first["automatic"] and first["sideswipe"]
    assert first["impulse_ratio_fraction"] == pytest.approx(0.8, rel=1e-9)
    assert "sideswipe" in page.locator("#table-impacts tr").nth(1).inner_text()
    field.fill("")
    field.press("Enter")
    idle(page)
    assert state(page, "s.raw.contact.impulse_ratio") is None
    assert page.errors == []
