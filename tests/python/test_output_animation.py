"""animation.html: self-contained (no URLs), carries compact data, slider and controls."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

from test_output_fixtures import make_evidence, make_result  # noqa: E402

from crashrecon.output.animation import animation_data, write_animation_html  # noqa: E402

DATA_RE = re.compile(r'<script type="application/json" id="crashrecon-data">(.*?)</script>', re.S)


def page(tmp_path, result=None, **kwargs):
    result = result or make_result()
    path = write_animation_html(tmp_path / "animation.html", result.spec, result,
                                evidence=make_evidence(result), title="two cars", **kwargs)
    return result, path.read_text(encoding="utf-8")


def test_page_is_self_contained(tmp_path):
    _, html = page(tmp_path)
    assert html.startswith("<!DOCTYPE html>")
    assert not re.search(r"https?:", html)
    assert "//cdn" not in html
    assert not re.search(r"<script[^>]+src=", html)
    assert "<link" not in html and "@import" not in html
    assert [p.name for p in tmp_path.iterdir()] == ["animation.html"]


def test_page_has_canvas_slider_and_controls(tmp_path):
    _, html = page(tmp_path)
    assert "<canvas" in html
    assert 'type="range"' in html and 'id="slider"' in html
    assert 'id="play"' in html and 'id="speed"' in html
    assert "requestAnimationFrame" in html


def test_embedded_data_is_compact_and_matches_the_result(tmp_path):
    result, html = page(tmp_path)
    data = json.loads(DATA_RE.search(html).group(1))
    assert data["schema"] == "crashrecon-animation/1"
    assert data["title"] == "two cars"
    t = np.array(data["t"])
    # ≤ 50 frames per second, first and last recorded times kept
    assert np.all(np.diff(t) >= 1 / 50 - 1e-9)
    assert t[0] == 0.0 and t[-1] == pytest.approx(result.history["time"][-1])
    v = data["vehicles"][1]
    assert v["name"] == "Pinto"
    for key in ("x", "y", "h", "s", "v", "r", "m"):
        assert len(v["frames"][key]) == t.size
        assert all(isinstance(a, int) for a in v["frames"][key])
    # mm and 1e-4 rad integers
    k = int(np.searchsorted(result.history["time"], t[10] - 1e-9))
    assert v["frames"]["x"][10] == round(result.history["pose"][1, k, 0] * 1000)
    assert v["frames"]["h"][10] == round(result.history["pose"][1, k, 2] * 1e4)
    # V1 locked on all wheels before the impact: bits 0–7 set
    assert data["vehicles"][0]["frames"]["m"][0] == 0xFF
    assert data["impacts"][0]["point"] == [0.0, -1.3]
    assert data["impacts"][0]["primary"] is True
    kinds = sorted(e["kind"] for e in data["evidence"])
    assert kinds == ["poi", "rest", "rest", "tire_mark"]
    assert data["zones"][0]["name"] == "grass" and data["obstacles"][0]["name"] == "pole"


def test_subsampling_limit_can_be_lowered(tmp_path):
    result = make_result()
    data = animation_data(result.spec, result, max_fps=10)
    assert np.all(np.diff(data["t"]) >= 0.1 - 1e-9)
    assert len(data["t"]) <= result.history["time"][-1] * 10 + 2


def test_page_without_history_shows_the_final_state(tmp_path):
    result = make_result(record=False)
    _, html = page(tmp_path, result=result)
    data = json.loads(DATA_RE.search(html).group(1))
    assert data["recorded"] is False and len(data["t"]) == 1
    assert data["vehicles"][0]["frames"]["x"] == [round(result.vehicles[0]["rest_pose"][0] * 1000)]


def test_script_text_cannot_close_the_data_block(tmp_path):
    result = make_result()
    result.spec["vehicles"][0]["name"] = "</script><b>x"
    _, html = page(tmp_path, result=result)
    data = json.loads(DATA_RE.search(html).group(1))
    assert data["vehicles"][0]["name"] == "</script><b>x"


# a stub DOM and 2-D context, enough to run the page script in node and drive its controls
_NODE_DRIVER = r"""
const fs = require("fs");
const html = fs.readFileSync(process.argv[2], "utf8");
const data = html.match(/<script type="application\/json" id="crashrecon-data">([\s\S]*?)<\/script>/)[1];
const code = html.match(/<script>\n([\s\S]*?)<\/script>/)[1];
let calls = 0;
function ctx2d() {
  return new Proxy({}, { get(t, k) { return k in t ? t[k] : () => { calls++; }; },
                         set(t, k, v) { t[k] = v; return true; } });
}
const listeners = {}, els = {};
function el(id) {
  return { id, style: {}, classList: { add() {}, remove() {} },
    textContent: id === "crashrecon-data" ? data : "", innerHTML: "", value: id === "speed" ? "1" : "0",
    checked: true, parentElement: { clientWidth: 1000 }, addEventListener(n, f) { listeners[id + ":" + n] = f; },
    getContext() { return ctx2d(); }, getBoundingClientRect() { return { left: 0, top: 0 }; },
    setPointerCapture() {} };
}
global.document = { getElementById: id => els[id] || (els[id] = el(id)),
                    addEventListener(n, f) { listeners["doc:" + n] = f; } };
global.window = { devicePixelRatio: 1, innerHeight: 900, addEventListener() {} };
global.requestAnimationFrame = () => 0;
eval(code);
els.slider.value = "400"; listeners["slider:input"]();
const mid = els.time.textContent;
listeners["play:click"](); listeners["play:click"]();
listeners["fwd:click"](); listeners["back:click"]();
listeners["doc:keydown"]({ key: "Home", preventDefault() {}, target: {} });
listeners["view:wheel"]({ deltaY: -120, clientX: 400, clientY: 200, preventDefault() {} });
console.log(JSON.stringify({ mid, end: els.time.textContent, hud: els.hud.innerHTML, calls }));
"""


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed")
def test_page_script_runs_and_responds_to_controls(tmp_path):
    _, html = page(tmp_path)
    driver = tmp_path / "driver.js"
    driver.write_text(_NODE_DRIVER)
    done = subprocess.run(["node", str(driver), str(tmp_path / "animation.html")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert out["mid"].startswith("t = 1.32 s")
    assert out["end"].startswith("t = 0.00 s")
    assert "Chevelle" in out["hud"] and "km/h" in out["hud"]
    assert out["calls"] > 500


def test_a_planar_page_carries_no_3d_view_and_a_3d_case_page_carries_three_js_inline(tmp_path):
    _, html = page(tmp_path)
    assert "crashreconView3d(" in html and 'id="stage3d"' not in html and "THREE" not in html
    from crashrecon.case import load_case
    from crashrecon.compile import compile_case
    from crashrecon.engine import simulate

    example = Path(__file__).resolve().parents[2] / "examples" / "3d" / "run-off-road.yaml"
    spec = compile_case(load_case(example))
    result = simulate(spec)
    html3d = write_animation_html(tmp_path / "a3d.html", spec, result).read_text(encoding="utf-8")
    assert 'id="stage3d"' in html3d and "Three.js Authors" in html3d
    assert not re.search(r"<script[^>]+src=", html3d) and "//cdn" not in html3d
    data = json.loads(DATA_RE.search(html3d).group(1))
    v = data["view3d"]["vehicles"][0]
    assert v["is3d"] and len(v["z"]) == len(data["t"])
    # heights in mm, angles in 1e-4 rad, as the 2D frames
    assert v["z"][0] == round(result.history["heave"][0][0] * 1000)
    assert max(abs(r) for r in v["roll"]) / 1e4 == pytest.approx(np.max(np.abs(result.history["roll"][0])), abs=0.02)
    assert data["view3d"]["terrain"]["kind"] == "grid"
