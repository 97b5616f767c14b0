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


def test_the_workspace_shades_the_terrain_and_labels_roll_and_pitch(browser, server, artifacts):
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(server + "?case=run-off-road.yaml")
    page.wait_for_function("() => window.crashrecon && window.crashrecon.state.result !== null", timeout=30000)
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
