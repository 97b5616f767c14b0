"""Editing the whole case in a real browser: an invalid case fixed in the YAML text view
(problems located at their line, applied, saved with its header comments), vehicles and
impacts added and removed, a vehicle's database model changed, friction zones and
obstacles drawn on the scene, the underlay tab, units on typed distances, the imperial
display, the reconstruction's cap and warning, the PNG export's frame, the on-scene steering
and braking handles and the grouping of follow-on impulses. Every step leaves a screenshot.
"""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest
import yaml

from web_helpers import make_workspace

from crashrecon.case import load_case

BROKEN = """# A case broken on purpose: the Northbound speed is not a speed.
# (kept as the file's header on save)
schema: crashrecon/1
name: broken
vehicles:
  - model: generic-intermediate
    name: Eastbound
    initial: {x: -14 m, y: 0 m, heading: 0 deg, speed: 50 km/h}
  - model: generic-compact
    name: Northbound
    initial: {x: 0 m, y: -8 m, heading: 90 deg, speed: fast}
contact:
  enabled: true
simulation: {dt: 0.002 s, t_max: 4 s}
"""


@pytest.fixture(scope="module")
def ws(tmp_path_factory):
    root = make_workspace(tmp_path_factory.mktemp("e2e-edit"))
    (root / "cases" / "broken.yaml").write_text(BROKEN)
    # the T-bone with PC-Crash's procedure for sustained contact: secondary impulses
    tbone = yaml.safe_load((root / "cases" / "tbone-90deg-auto.yaml").read_text())
    tbone["contact"]["sustained"] = "secondary_impulses"
    (root / "cases" / "tbone-secondary.yaml").write_text(yaml.safe_dump(tbone, sort_keys=False))
    return root


@pytest.fixture(scope="module")
def server(ws):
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
def context(browser):
    ctx = browser.new_context(viewport={"width": 1400, "height": 900}, bypass_csp=True, accept_downloads=True)
    yield ctx
    ctx.close()


def open_page(context, server, case):
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.on("console", lambda m: errors.append(m.text) if m.type == "error" and "Failed to load resource" not in m.text else None)
    pg.dialogs = []  # messages of the dialogs shown; answered with pg.answer (True: OK)
    pg.answer = True
    pg.on("dialog", lambda d: (pg.dialogs.append(d.message), d.accept() if pg.answer else d.dismiss()))
    pg.goto(server + f"?case={case}")
    pg.wait_for_function("() => window.crashrecon && window.crashrecon.state.path !== null", timeout=20000)
    pg.evaluate("() => window.crashrecon.ready")
    idle(pg)
    pg.errors = errors
    return pg


def idle(page):
    page.evaluate("() => window.crashrecon.idle()")


def state(page, expr):
    return page.evaluate(f"() => {{ const s = window.crashrecon.state; return {expr}; }}")


def shot(page, artifacts, name):
    page.screenshot(path=str(artifacts / f"edit-{name}.png"))


def test_an_invalid_case_is_fixed_in_the_yaml_view_and_saved_as_with_its_header(context, server, ws, artifacts):
    page = open_page(context, server, "cases/broken.yaml")
    # the page opens the text view, with the problem at its line
    assert page.locator("#tab-yaml").is_visible()
    assert state(page, "s.result") is None
    assert page.input_value("#yaml-text") == BROKEN
    page.click("#btn-yaml-validate")
    page.wait_for_selector("#yaml-problems li[data-line='11']")
    item = page.locator("#yaml-problems li").first
    assert "line 11, column" in item.inner_text() and "vehicles[1].initial.speed" in item.inner_text()
    item.click()  # the caret goes to the problem
    caret_line = page.evaluate("() => { const t = document.getElementById('yaml-text'); return t.value.slice(0, t.selectionStart).split('\\n').length; }")
    assert caret_line == 11
    shot(page, artifacts, "01-yaml-problem")
    # fix it and apply: the case simulates
    page.fill("#yaml-text", BROKEN.replace("speed: fast", "speed: 30 km/h"))
    page.click("#btn-yaml-validate")
    page.wait_for_function("() => document.getElementById('yaml-state').textContent.includes('valid')")
    page.click("#btn-yaml-apply")
    page.wait_for_function("() => window.crashrecon.state.result !== null")
    assert state(page, "s.raw.vehicles[1].initial.speed") == "30 km/h"
    assert state(page, "s.result.impacts.length") >= 1
    shot(page, artifacts, "02-yaml-applied")
    # Save as a new file: the header comments stay
    page.click("#btn-save-as")
    page.fill("#save-as-path", "cases/fixed.yaml")
    page.click("#btn-save-as-ok")
    page.wait_for_function("() => window.crashrecon.state.path === 'cases/fixed.yaml' && !window.crashrecon.state.dirty")
    text = (ws / "cases" / "fixed.yaml").read_text()
    assert text.startswith("# A case broken on purpose: the Northbound speed is not a speed.\n# (kept as the file's header on save)\n")
    assert load_case(ws / "cases" / "fixed.yaml").vehicles[1].initial.speed == pytest.approx(30 / 3.6, abs=1e-3)
    # an edit in the panel shows in the text view as the file would be written
    page.click("#tabs button[data-tab='vehicles']")
    speed = page.locator("input[data-path='vehicles[0].initial.speed']")
    speed.fill("45")
    speed.press("Enter")
    idle(page)
    page.click("#tabs button[data-tab='yaml']")
    page.wait_for_function("() => document.getElementById('yaml-text').value.includes('speed: 45 km/h')")
    assert page.input_value("#yaml-text").startswith("# A case broken on purpose")
    # undo returns to the text as applied
    page.evaluate("() => window.crashrecon.undo()")
    idle(page)
    assert state(page, "s.raw.vehicles[0].initial.speed") == "50 km/h"
    assert page.errors == []
    page.close()


def test_save_as_keeps_the_header_comments_of_a_valid_case(context, server, ws):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    page.click("#btn-save-as")
    page.fill("#save-as-path", "cases/tbone-copy.yaml")
    page.click("#btn-save-as-ok")
    page.wait_for_function("() => window.crashrecon.state.path === 'cases/tbone-copy.yaml'")
    original = (ws / "cases" / "tbone-90deg-auto.yaml").read_text()
    copy = (ws / "cases" / "tbone-copy.yaml").read_text()
    header = original[: original.index("schema:")]
    assert header.startswith("# 90-degree T-bone") and copy.startswith(header.rstrip("\n") + "\n")
    assert yaml.safe_load(copy) == yaml.safe_load(original)
    assert page.errors == []
    page.close()


def test_vehicles_are_added_removed_and_given_another_database_model(context, server, ws, artifacts):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    # the database list fills the model selects
    options = page.eval_on_selector_all("#new-vehicle-model option", "els => els.map(e => e.value)")
    assert "generic-suv" in options and "generic-compact" in options
    page.select_option("#new-vehicle-model", "generic-suv")
    page.click("#btn-add-vehicle")
    idle(page)
    assert state(page, "s.raw.vehicles.length") == 3 and state(page, "s.result.vehicles.length") == 3
    assert state(page, "s.raw.vehicles[2]") == {"model": "generic-suv", "name": "V3", "initial": state(page, "s.raw.vehicles[2].initial")}
    assert state(page, "s.normalised.vehicles[2].mass") > 1700
    shot(page, artifacts, "03-vehicle-added")
    # another model for the new vehicle: its mass follows the record
    suv_mass = state(page, "s.normalised.vehicles[2].mass")
    page.select_option("select[data-path='vehicles[2].model']", '"generic-mini"')
    idle(page)
    assert state(page, "s.raw.vehicles[2].model") == "generic-mini"
    assert state(page, "s.normalised.vehicles[2].mass") < suv_mass - 300
    # a model over values the case writes itself: the record's replace them
    page.fill("input[data-path='vehicles[2].mass']", "2000")
    page.press("input[data-path='vehicles[2].mass']", "Enter")
    idle(page)
    assert state(page, "s.raw.vehicles[2].mass") == "2000 kg"
    page.select_option("select[data-path='vehicles[2].model']", '"generic-pickup"')
    idle(page)
    assert "mass" not in state(page, "s.raw.vehicles[2]") and state(page, "s.raw.vehicles[2].model") == "generic-pickup"
    assert "replace the values" in page.inner_text("#status")
    # removing the first vehicle takes its impacts-free evidence and parameters with it,
    # and renumbers the parameter paths of the vehicles after it
    page.locator("#tab-vehicles .card[data-vehicle='0'] .btn-remove-vehicle").click()
    idle(page)
    assert [v["name"] for v in state(page, "s.raw.vehicles")] == ["Northbound", "V3"]
    assert [r["vehicle"] for r in state(page, "s.raw.evidence.rest")] == ["Northbound"]
    assert [p["path"] for p in state(page, "s.raw.free")] == ["vehicles[0].initial.speed", "contact.restitution"]
    assert state(page, "s.problems.length") == 0 and state(page, "s.result.vehicles.length") == 2
    shot(page, artifacts, "04-vehicle-removed")
    # one undo step brings it all back
    page.evaluate("() => window.crashrecon.undo()")
    idle(page)
    assert state(page, "s.raw.vehicles.length") == 3 and len(state(page, "s.raw.evidence.rest")) == 2
    assert page.errors == []
    page.close()


def test_impacts_are_added_between_two_vehicles_and_removed(context, server, artifacts):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    page.evaluate("() => window.crashrecon.setTime(0.3)")
    page.click("#tabs button[data-tab='collision']")
    page.click("#btn-add-impact")
    idle(page)
    imp = state(page, "s.raw.impacts[0]")
    assert imp["vehicle"] == "Eastbound" and imp["partner"] == {"vehicle": "Northbound"} and imp["time"] == "0.300 s"
    assert state(page, "s.normalised.impacts.length") == 1 and state(page, "s.problems.length") == 0
    # the new impact's bodies are selects; the partner can be changed
    assert page.locator("select[data-path='impacts[0].partner']").count() == 1
    assert state(page, "s.result.impacts.filter(i => !i.automatic).length") == 1
    shot(page, artifacts, "05-impact-added")
    page.locator(".btn-remove-impact").first.click()
    idle(page)
    assert state(page, "s.raw.impacts") is None
    assert state(page, "s.result.impacts.filter(i => !i.automatic).length") == 0
    assert page.errors == []
    page.close()


def page_point(page, x, y):
    return page.evaluate(f"() => window.crashrecon.worldToPage({x}, {y})")


def test_friction_zones_and_obstacles_are_drawn_on_the_scene_edited_and_removed(context, server, artifacts):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    # a friction zone: click its corners, Enter finishes (in open road, well inside the view:
    # the toolbar covers the top band of the scene)
    page.click("#tools button[data-mode='add-zone']")
    for x, y in [(-12, -2), (-4, -2), (-4, -6), (-12, -6)]:
        page.mouse.click(*page_point(page, x, y))
    page.keyboard.press("Enter")
    idle(page)
    zone = state(page, "s.raw.road.friction_zones[0]")
    assert zone["mu"] == 0.4 and len(zone["polygon"]) == 4
    assert [float(c.split()[0]) for c in zone["polygon"][1]] == pytest.approx([-4, -2], abs=0.1)
    assert state(page, "s.result.friction_zones.length") == 1
    # its μ in the Road tab
    mu = page.locator("input[data-path='road.friction_zones[0].mu']")
    mu.fill("0.2")
    mu.press("Enter")
    idle(page)
    assert state(page, "s.raw.road.friction_zones[0].mu") == 0.2
    assert state(page, "s.result.friction_zones[0].mu") == pytest.approx(0.2)
    # drag a corner
    start = page_point(page, -4, -6)
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 40, start[1], steps=5)
    page.mouse.up()
    idle(page)
    corner = [float(c.split()[0]) for c in state(page, "s.raw.road.friction_zones[0].polygon[2]")]
    assert corner[0] > -3.5 and corner[1] == pytest.approx(-6, abs=0.1)
    # an obstacle: two opposite corners
    page.click("#tools button[data-mode='add-obstacle']")
    page.mouse.click(*page_point(page, 8, -12))
    page.mouse.click(*page_point(page, 14, -10))
    idle(page)
    obstacle = state(page, "s.raw.obstacles[0]")
    assert obstacle["name"] == "obstacle 1" and len(obstacle["polygon"]) == 4
    assert state(page, "s.result.obstacles.length") == 1 and state(page, "s.problems.length") == 0
    assert state(page, "s.mode") == "select"
    shot(page, artifacts, "06-zone-and-obstacle")
    # both removed from the Road tab
    page.locator(".btn-remove-obstacle").first.click()
    idle(page)
    page.locator(".btn-remove-zone").first.click()
    idle(page)
    assert state(page, "s.raw.obstacles") is None and state(page, "s.raw.road.friction_zones") is None
    assert state(page, "s.result.friction_zones.length") == 0 and state(page, "s.result.obstacles.length") == 0
    assert page.errors == []
    page.close()


def test_the_underlay_tab_shows_its_controls_as_soon_as_a_case_is_open(context, server):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    page.click("#tabs button[data-tab='underlay']")
    # no edit made: the image choice and the upload are there
    assert page.locator("#underlay-select").count() == 1 and page.locator("#underlay-upload").count() == 1
    assert "images/scene.png" in page.eval_on_selector_all("#underlay-select option", "els => els.map(e => e.value)")
    assert page.errors == []
    page.close()


@pytest.mark.parametrize("typed", ["32.8 ft", "10 m"])
def test_two_point_underlay_scaling_reads_a_distance_with_its_unit(context, server, ws, typed):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    page.click("#tabs button[data-tab='underlay']")
    page.select_option("#underlay-select", "images/scene.png")
    page.wait_for_function("() => window.crashrecon.state.sidecar.underlay && window.crashrecon.underlayImg && window.crashrecon.underlayImg.complete")
    page.click("#btn-underlay-pick")
    u = state(page, "s.sidecar.underlay")
    page.mouse.click(*page_point(page, u["x"] - 10 * u["scale"], u["y"]))
    page.mouse.click(*page_point(page, u["x"] + 10 * u["scale"], u["y"]))
    page.fill("#underlay-distance", typed)
    page.click("#btn-underlay-apply")
    page.wait_for_function("() => window.crashrecon.state.sidecar.underlay.scale_points")
    scaled = state(page, "s.sidecar.underlay")
    metres = 32.8 * 0.3048 if typed.endswith("ft") else 10.0
    assert scaled["scale_points"]["distance"] == pytest.approx(metres, rel=1e-6)
    assert scaled["scale"] == pytest.approx(metres / 20, rel=0.03)
    # saved as typed
    page.click("#btn-save-as")
    name = f"cases/scaled-{typed.split()[1]}.yaml"
    page.fill("#save-as-path", name)
    page.click("#btn-save-as-ok")
    page.wait_for_function(f"() => window.crashrecon.state.path === '{name}'")
    assert yaml.safe_load((ws / name).read_text())["underlay"]["scale_points"]["distance"] == typed
    # a distance that is not a length is refused with its message, nothing changes
    page.click("#btn-underlay-pick")
    page.mouse.click(*page_point(page, u["x"], u["y"]))
    page.mouse.click(*page_point(page, u["x"] + 5 * u["scale"], u["y"]))
    page.fill("#underlay-distance", "10 s")
    page.click("#btn-underlay-apply")
    page.wait_for_selector("#underlay-distance-error:not([hidden])")
    assert "length" in page.inner_text("#underlay-distance-error")
    assert state(page, "s.sidecar.underlay.scale") == pytest.approx(scaled["scale"])
    page.close()


def test_the_imperial_display_shows_feet_and_mph_and_reads_typed_numbers_in_them(context, server):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    page.select_option("#units-select", "imperial")
    speed = page.locator("input[data-path='vehicles[0].initial.speed']")
    assert speed.input_value() == "31.1"  # 50 km/h
    x = page.locator("input[data-path='vehicles[0].initial.x']")
    assert x.input_value() == "-45.93"  # -14 m
    unit = page.locator("#tab-vehicles .field:has(input[data-path='vehicles[0].initial.speed']) .unit")
    assert unit.inner_text() == "mph"
    assert "rest X (ft)" in page.inner_text("#table-vehicles") and "Δv (mph)" in page.inner_text("#table-impacts")
    # a bare number typed is in mph; the file keeps km/h
    speed.fill("40")
    speed.press("Enter")
    idle(page)
    assert state(page, "s.raw.vehicles[0].initial.speed") == "64.374 km/h"
    # the choice survives a reload
    page.reload()
    page.wait_for_function("() => window.crashrecon && window.crashrecon.state.result !== null", timeout=20000)
    assert page.input_value("#units-select") == "imperial"
    page.select_option("#units-select", "metric")
    assert page.locator("input[data-path='vehicles[0].initial.x']").input_value() == "-14"
    assert page.errors == []
    page.close()


def test_a_fit_with_a_large_trajectory_error_is_shown_with_a_warning_and_applied_only_when_confirmed(context, server, artifacts):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    # only ε free and the speed far off: the fit cannot meet the rest positions
    page.evaluate("""() => window.crashrecon.edit([
        {op: 'set', path: 'vehicles[0].initial.speed', text: '20 km/h'},
        {op: 'set', path: 'free', text: [{path: 'contact.restitution', bounds: [0, 0.3]}]}])""")
    idle(page)
    page.fill("#recon-evals", "40")
    page.uncheck("#recon-colm")
    page.click("#btn-reconstruct")
    page.wait_for_selector("#fit-bar:not([hidden])", timeout=120000)
    shot(page, artifacts, "07-fit-warning")
    fit = page.evaluate("() => window.crashrecon.fit")
    assert fit["simulations"]["search"] <= 40 and fit["budget"] == 40
    warning = page.inner_text("#fit-warning")
    assert page.locator("#fit-warning").is_visible()
    assert f"δ_T = {fit['delta_T'] * 100:.1f} %" in warning and "of 40 simulations" in page.inner_text("#fit-text")
    # declined: the case is unchanged; confirmed: applied
    page.answer = False
    before = state(page, "s.raw.contact")
    page.click("#btn-fit-apply")
    assert page.dialogs and f"{fit['delta_T'] * 100:.1f} %" in page.dialogs[-1]
    assert state(page, "s.raw.contact") == before and "not applied" in page.inner_text("#status")
    page.answer = True
    page.click("#btn-fit-apply")
    idle(page)
    assert state(page, "s.raw.contact.restitution") == pytest.approx(fit["values"]["contact.restitution"], abs=1e-3)
    assert page.errors == []
    page.close()


def test_the_png_export_has_a_title_a_scale_bar_and_a_legend(context, server, artifacts):
    from io import BytesIO

    from PIL import Image

    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    with page.expect_download() as d:
        page.click("#btn-png")
    png = artifacts / "edit-export.png"
    d.value.save_as(png)
    layout = page.evaluate("() => window.crashrecon.lastPng")
    view = page.evaluate("() => ({w: window.crashrecon.view.w, h: window.crashrecon.view.h, s: window.crashrecon.view.s})")
    assert layout["title"] == "T-bone, 90 deg, automatic contact"
    assert layout["subtitle"].startswith("cases/tbone-90deg-auto.yaml · t = 0.00 s") and "δ_T" in layout["subtitle"]
    assert layout["legend"][:2] == ["Eastbound (generic-intermediate)", "Northbound (generic-compact)"]
    for label in ("rest pose", "pose at impact", "CG path", "impulse point and impulse", "evidence within tolerance",
                  "brake point (ramp start)"):
        assert label in layout["legend"]
    # one scale bar each in metres and feet, of round lengths that fit the footer
    assert layout["scale"]["metres"] * view["s"] <= 180 and layout["scale"]["feet"] * 0.3048 * view["s"] <= 180
    image = Image.open(BytesIO(png.read_bytes())).convert("L")
    k = layout["k"]
    bands = layout["bands"]
    assert image.size == (round(view["w"] * k), round((bands["title"] + bands["scene"] + bands["footer"]) * k))
    def dark_pixels(top, bottom):
        crop = image.crop((0, round(top * k), image.size[0], round(bottom * k)))
        return sum(1 for p in crop.tobytes() if p < 100)
    assert dark_pixels(0, bands["title"]) > 200  # the title is written
    assert dark_pixels(bands["title"] + bands["scene"], bands["title"] + bands["scene"] + bands["footer"]) > 500  # legend, bars
    assert page.errors == []
    page.close()


def handle_of(page, kind, i=0, k=None):
    return page.evaluate(f"""() => {{ const h = window.crashrecon.handles.find(h => h.kind === '{kind}' && h.data.i === {i}
        && ({'true' if k is None else f'h.data.k === {k}'})); return h ? [h.x, h.y] : null; }}""")


def brake_anchor_of(page, i=0):
    return page.evaluate(f"() => window.crashrecon.handles.find(h => h.kind === 'brake-point' && h.data.i === {i}).on")


def test_dragging_the_brake_point_along_the_path_moves_the_brake_sequence(context, server, artifacts):
    page = open_page(context, server, "cases/single-vehicle-brake-steer.yaml")
    assert state(page, "s.raw.vehicles[0].inputs.brake") == {"at": ["0.8 s", "1.0 s"], "value": [0, 0.8]}
    rest_before = state(page, "s.result.vehicles[0].rest_pose")
    b = handle_of(page, "brake-point")
    # the B's stem starts where the vehicle is at 0.8 s
    k = state(page, "s.result.time.findIndex(t => t >= 0.8 - 1e-9)")
    assert brake_anchor_of(page) == pytest.approx([state(page, f"s.result.vehicles[0].x[{k}]"), state(page, f"s.result.vehicles[0].y[{k}]")], abs=0.05)
    # drag it 8 m further along the path (the path runs along +x at first)
    start = page_point(page, *b)
    end = page_point(page, b[0] + 8, b[1])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(*end, steps=8)
    page.mouse.up()
    idle(page)
    at = [float(a.split()[0]) for a in state(page, "s.raw.vehicles[0].inputs.brake.at")]
    assert at[0] > 1.0 and at[1] - at[0] == pytest.approx(0.2, abs=1e-3)  # later, ramp kept
    assert state(page, "s.raw.vehicles[0].inputs.brake.value") == [0, 0.8]
    rest_after = state(page, "s.result.vehicles[0].rest_pose")
    assert rest_after[0] > rest_before[0] + 3  # braking later: it stops further on
    assert page.evaluate("() => window.crashrecon.undoStack.length") == 1  # one drag, one undo step
    shot(page, artifacts, "08-brake-point")
    assert page.errors == []
    page.close()


def test_dragging_a_steer_point_sets_its_time_along_the_path_and_its_angle_across_it(context, server, artifacts):
    page = open_page(context, server, "cases/single-vehicle-brake-steer.yaml")
    assert state(page, "s.raw.vehicles[0].inputs.steer") == {"at": ["0.8 s", "1.3 s"], "value": ["0 deg", "1.5 deg"]}
    knob = handle_of(page, "steer-point", 0, 1)
    scale = page.evaluate("() => window.crashrecon.view.s")
    # the knob sits 1.5 deg × 4 px/deg to the left of the path (the path heads along +x)
    path_point = [knob[0], knob[1] - 1.5 * 4 / scale]
    target = [path_point[0], path_point[1] + 12 * 4 / scale]  # 12 deg to the left
    page.mouse.move(*page_point(page, *knob))
    page.mouse.down()
    page.mouse.move(*page_point(page, *target), steps=6)
    page.mouse.up()
    idle(page)
    steer = state(page, "s.raw.vehicles[0].inputs.steer")
    assert steer["value"][0] == "0 deg" and float(steer["value"][1].split()[0]) == pytest.approx(12, abs=0.5)
    assert float(steer["at"][1].split()[0]) == pytest.approx(1.3, abs=0.05)
    assert abs(state(page, "s.result.vehicles[0].rest_pose[1]")) > 1.0  # it turned
    shot(page, artifacts, "09-steer-point")
    assert page.errors == []
    page.close()


def test_steer_and_brake_points_are_placed_on_a_path_with_the_tools(context, server):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    assert state(page, "s.raw.vehicles[0].inputs.steer") is None
    page.click("#tools button[data-mode='add-steer']")
    page.mouse.click(*page_point(page, -8, 0))  # on the Eastbound path, before the impact
    idle(page)
    steer = state(page, "s.raw.vehicles[0].inputs.steer")
    assert steer["value"] == ["0 deg", "0 deg"] and len(steer["at"]) == 2
    assert float(steer["at"][1].split()[0]) - float(steer["at"][0].split()[0]) == pytest.approx(0.5, abs=1e-3)
    assert handle_of(page, "steer-point", 0, 1) is not None
    # + brake on the Northbound path moves its brake sequence there
    page.click("#tools button[data-mode='add-brake']")
    page.mouse.click(*page_point(page, 0, -6))
    idle(page)
    at = [float(a.split()[0]) for a in state(page, "s.raw.vehicles[1].inputs.brake.at")]
    assert at[0] < 1.0 and at[1] - at[0] == pytest.approx(0.2, abs=1e-3)
    # a click away from every path places nothing
    page.click("#tools button[data-mode='add-brake']")
    page.mouse.click(*page_point(page, -12, 6))
    assert "click on a vehicle's path" in page.inner_text("#status")
    assert page.errors == []
    page.close()


def test_sustained_contact_is_one_row_with_its_duration_and_work(context, server, artifacts):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    impacts = state(page, "s.result.impacts.length")
    contacts = state(page, "s.result.contacts")
    assert impacts == 1 and len(contacts) == 1  # the impulse, then contact resolved every step
    c = contacts[0]
    rows = page.locator("#table-contacts tr")
    assert rows.count() == 2
    text = rows.nth(1).inner_text()
    assert "Eastbound – Northbound" in text and f"{c['duration']:.3f}" in text
    assert f"{c['normal_work'] / 1000:.1f}" in text and f"{c['friction_work'] / 1000:.1f}" in text
    shot(page, artifacts, "10-sustained-contact")
    assert page.errors == []
    page.close()


def test_follow_on_contact_impulses_are_grouped_under_their_primary_impact(context, server, artifacts):
    page = open_page(context, server, "cases/tbone-secondary.yaml")
    impacts = state(page, "s.result.impacts.map(i => [i.time, Math.max(...i.bodies.map(b => b.delta_v_magnitude))])")
    assert len(impacts) > 5 and impacts[0][1] > 5  # one real impact, then sustained contact
    visible = page.locator("#table-impacts tr:visible")
    # header, the primary impact's two bodies, one summary row
    assert visible.count() == 4
    summary = page.locator("#table-impacts tr.follow-on-summary")
    n = len(impacts) - 1
    assert f"{n} follow-on contact impulses of impact 0" in summary.inner_text()
    assert f"Δv ≤ {max(dv for _, dv in impacts[1:]) * 3.6:.1f} km/h" in summary.inner_text()
    summary.click()
    assert page.locator("#table-impacts tr.follow-on:visible").count() == 2 * n
    assert page.locator("#table-impacts tr.follow-on:visible").first.inner_text().startswith("↳ 1")
    shot(page, artifacts, "10-impacts-grouped-secondary-impulses")
    # the rule: same bodies, within 0.5 s of the one before, below 25 % of the primary's Δv and 1 m/s
    groups = page.evaluate("""async () => {
        const { groupImpacts } = await import('/static/scene.js');
        const imp = (t, dv, partner = 1) => ({ time: t, vehicle: 0, partner: { vehicle: partner }, bodies: [{ delta_v_magnitude: dv }] });
        return groupImpacts([imp(0.5, 6), imp(0.6, 0.05), imp(0.65, 0.9), imp(0.7, 1.2), imp(1.3, 0.02), imp(1.35, 0.01, 2), imp(2.5, 0.01)])
            .map(g => [g.index, g.followers.map(f => f.index)]); }""")
    # 1.2 m/s (above 1 m/s) is an impact of its own; 1.3 s comes 0.6 s after the last impulse of
    # its pair, a different partner makes its own impact, 2.5 s comes 1.2 s after its pair's last
    assert groups == [[0, [1, 2]], [3, []], [4, []], [5, []], [6, []]]
    assert page.errors == []
    page.close()


def test_removing_a_vehicle_renumbers_index_references_and_drops_what_names_it(context, server):
    page = open_page(context, server, "cases/tbone-90deg-auto.yaml")
    out = page.evaluate("""async () => {
        const { removeVehicleOps } = await import('/static/structure.js');
        const raw = { vehicles: [{ name: 'A' }, { name: 'B' }, {}],
          impacts: [{ vehicle: 0, partner: { vehicle: 1 } }, { vehicle: 2, partner: { obstacle: 0 } }, { vehicle: 'B', partner: { vehicle: 2 } }],
          evidence: { rest: [{ vehicle: 'A' }, { vehicle: 2 }, { vehicle: 'B' }], energy: [{ vehicle: null, impact: 0 }] },
          edr: [{ vehicle: 0 }, { vehicle: 2 }],
          free: [{ path: 'vehicles[0].initial.speed' }, { path: 'vehicles[2].mass' }, { path: 'contact.restitution' }],
          avoidance: { vehicle: 2 } };
        return removeVehicleOps(raw, 0); }""")
    ops = {o["path"]: o for o in out["ops"]}
    assert ops["vehicles[0]"]["op"] == "remove"
    assert ops["impacts"]["text"] == [{"vehicle": 1, "partner": {"obstacle": 0}}, {"vehicle": "B", "partner": {"vehicle": 1}}]
    assert ops["evidence"]["text"] == {"rest": [{"vehicle": 1}, {"vehicle": "B"}], "energy": [{"vehicle": None, "impact": 0}]}
    assert ops["edr"]["text"] == [{"vehicle": 1}]
    assert ops["free"]["text"] == [{"path": "vehicles[1].mass"}, {"path": "contact.restitution"}]
    assert ops["avoidance.vehicle"]["text"] == 1
    assert out["removed"] == {"impacts": 1, "evidence": 1, "edr": 1, "parameters": 1}
    page.close()
