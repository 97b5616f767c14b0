"""The 3D playback view of animation.html in real headless Chromium (WebGL through
SwiftShader): it renders the run-off-road example without page errors, and the body it draws
at the last frame stands where the simulation left it, with its roll and pitch."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from crashrecon.case import load_case
from crashrecon.compile import compile_case
from crashrecon.engine import simulate

from conftest import CHROMIUM

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "3d" / "run-off-road.yaml"


@pytest.fixture(scope="module")
def page_3d(tmp_path_factory):
    out = tmp_path_factory.mktemp("anim3d")
    subprocess.run([sys.executable, "-m", "crashrecon.cli", "simulate", str(EXAMPLE), "-o", str(out / "run")],
                   check=True, capture_output=True)
    return out / "run" / "animation.html"


def test_the_3d_view_draws_the_body_at_its_simulated_pose(page_3d, artifacts):
    from playwright.sync_api import sync_playwright

    result = simulate(compile_case(load_case(EXAMPLE)))
    h = result.history
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=shutil.which(CHROMIUM) or CHROMIUM,
                                    args=["--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
                                          "--ignore-gpu-blocklist", "--disable-dev-shm-usage"])
        page = browser.new_page(viewport={"width": 1100, "height": 1300})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(page_3d.as_uri())
        page.wait_for_function("window.crashreconView3d !== undefined")
        assert page.locator("#stage3d canvas").count() == 1
        first = page.locator("#stage3d").screenshot()
        # the slider's end is the last frame: the rest pose
        page.evaluate("var s = document.getElementById('slider'); s.value = 1000; s.dispatchEvent(new Event('input'))")
        last = page.locator("#stage3d").screenshot()
        poses = page.evaluate("window.crashreconView3d.poses()")
        page.screenshot(path=str(artifacts / "animation-3d-run-off-road.png"), full_page=True)
        browser.close()
    assert not errors, errors
    assert first != last  # the car moved in the view
    x, y, z, roll, pitch, heading = poses[0]
    assert x == pytest.approx(h["pose"][0][-1][0], abs=2e-3) and y == pytest.approx(h["pose"][0][-1][1], abs=2e-3)
    assert z == pytest.approx(h["heave"][0][-1], abs=2e-3)
    assert roll == pytest.approx(h["roll"][0][-1], abs=2e-4) and pitch == pytest.approx(h["pitch"][0][-1], abs=2e-4)
    assert heading == pytest.approx(h["pose"][0][-1][2], abs=2e-4)
    assert np.isfinite(poses).all()
