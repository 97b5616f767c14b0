"""The web workspace with a 3D case (examples/3d/run-off-road.yaml): the page draws the
terrain under the scene and labels the 3D vehicle with its roll and pitch at the playback
time, without page errors."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from web_helpers import serve_process

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "3d"


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    ws = tmp_path_factory.mktemp("web3d")
    for name in ("run-off-road.yaml", "verge.asc"):
        shutil.copy(EXAMPLE / name, ws / name)
    with serve_process(ws, "run-off-road.yaml") as url:
        yield url


def _opened(browser, server):
    """A page with the 3D example open and simulated, and the list its page errors go to."""
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(server + "?case=run-off-road.yaml")
    page.wait_for_function("() => window.crashrecon && window.crashrecon.state.result !== null", timeout=30000)
    return context, page, errors


def test_the_workspace_shades_the_terrain_and_labels_roll_and_pitch(browser, server, artifacts):
    context, page, errors = _opened(browser, server)
    result = page.evaluate("() => ({terrain: window.crashrecon.state.result.terrain.kind,"
                           " nx: window.crashrecon.state.result.terrain.nx,"
                           " roll: window.crashrecon.state.result.vehicles[0].roll.length,"
                           " time: window.crashrecon.state.result.time.length})")
    assert result["terrain"] == "grid" and result["nx"] == 40 and result["roll"] == result["time"] > 10
    before = page.locator("canvas").first.screenshot()
    page.evaluate("() => window.crashrecon.setTime(2.6)")
    after = page.locator("canvas").first.screenshot()
    page.screenshot(path=str(artifacts / "web-3d-run-off-road.png"))
    # the label the scene drew for the vehicle at 2.6 s, on the embankment
    texts = page.evaluate("() => window.crashrecon.prims.filter(p => p.t === 'text').map(p => p.s)")
    images = page.evaluate("() => window.crashrecon.prims.filter(p => p.t === 'image').length")
    context.close()
    assert not errors, errors
    assert before != after
    assert images == 1  # the terrain
    assert any(s.startswith("roll ") and "pitch" in s for s in texts), texts


def test_the_workspace_3d_view_draws_the_body_at_its_simulated_roll_and_pitch(browser, server, artifacts):
    """The 3D button opens the playback view of animation.html over the scene; at a playback
    time the drawn body has the CG position, roll, pitch and heading the result gives."""
    context, page, errors = _opened(browser, server)
    assert page.locator("#btn-3d").is_visible()
    page.click("#btn-3d")
    page.wait_for_function("() => window.crashrecon.view3d && window.crashrecon.view3d.poses().length > 0", timeout=30000)
    page.evaluate("() => window.crashrecon.setTime(2.6)")
    drawn = page.evaluate("() => window.crashrecon.view3d.poses()")
    want = page.evaluate("""() => {
        const r = window.crashrecon.state.result, v = r.vehicles[0];
        const j = r.time.findIndex((t) => t >= 2.6);
        return [v.x[j], v.y[j], v.roll[j], v.pitch[j], v.psi[j], r.time[j], r.time[j - 1]];
    }""")
    assert page.locator("#view3d-stage canvas").count() == 1
    page.screenshot(path=str(artifacts / "web-3d-view.png"))
    page.click("#btn-3d")  # back to the plan view
    hidden = page.evaluate("() => document.getElementById('view3d').hidden && window.crashrecon.view3d === null")
    context.close()
    assert not errors, errors
    assert hidden
    x, y, _z, roll, pitch, heading = drawn[0]
    # between two kept frames the view interpolates: within one frame's change of the values
    assert x == pytest.approx(want[0], abs=0.5) and y == pytest.approx(want[1], abs=0.5)
    assert roll == pytest.approx(want[2], abs=0.02) and pitch == pytest.approx(want[3], abs=0.02)
    assert heading == pytest.approx(want[4], abs=0.05)
    assert abs(want[2]) > 0.01  # on the embankment the body is rolled: the check is not of zeros
