"""`tocabs view`: the replay page's data, and the page itself in headless Chromium (playwright).

The browser test needs Debian's ``chromium`` (``apt-get install chromium``; .ci/run installs it) and
the ``playwright`` package (test extra); it is skipped, saying which is missing, only without them.
"""

from __future__ import annotations

import base64
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs
from tocabs.plot.view import DATA_MARK, frame_indices, scene_data, write_view

ROOT = Path(__file__).parents[2]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
]  # fmt: skip
# a checksum of the scene canvas and how many of its pixels differ from the backdrop's gradient
SIGNATURE = """(() => {
  const c = document.getElementById("view"), d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  let h = 2166136261, drawn = 0;
  for (let i = 0; i < d.length; i += 4) {
    h = Math.imul(h ^ (d[i] | (d[i + 1] << 8) | (d[i + 2] << 16)), 16777619);
    const r = d[i], g = d[i + 1], b = d[i + 2];
    if (Math.abs(r - g) > 30 || Math.abs(b - r) > 60 || r < 150) drawn++;
  }
  return { hash: h >>> 0, drawn, pixels: d.length / 4 };
})()"""
SHOTS = Path(__file__).parent / "screenshots"  # written by the browser test, for a person to look at


def _f32(b64: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(b64), dtype="<f4")


@pytest.fixture(scope="module")
def paper() -> xr.Dataset:
    """The paper's example (two branches, two rigid bodies, pay-out), 40 s."""
    return tocabs.simulate(tocabs.load_case(ROOT / "examples" / "kamman_huston_fig6.toml"), duration=40.0).dataset


def test_frames_are_evenly_spaced_and_end_at_the_last_sample() -> None:
    assert frame_indices(3001, 1000).tolist()[:3] == [0, 4, 8]
    assert frame_indices(3001, 1000)[-1] == 3000 and len(frame_indices(3001, 1000)) <= 1000
    assert frame_indices(10, 1000).tolist() == list(range(10))
    assert frame_indices(10, 4).tolist() == [0, 3, 6, 9]


def test_scene_data_carries_the_run(paper: xr.Dataset) -> None:
    data = scene_data(paper, max_frames=100, start_time=30.0)
    k = data["frames"]
    assert k <= 100 and data["times"][-1] == pytest.approx(40.0)
    pos = _f32(data["position"]).reshape(k, data["nodes"], 3)
    idx = frame_indices(paper.sizes["time"], 100)
    np.testing.assert_allclose(pos, paper["node_position"].values[idx], rtol=1e-6, atol=1e-4)
    assert data["times"][data["start_frame"]] == pytest.approx(30.0, abs=0.25)
    assert data["bodies"] == ["depressor", "sensor"] and data["body_kind"] == ["rigid", "rigid"]
    assert data["body_length"] == [2.0, 1.5] and data["body_diameter"] == pytest.approx([0.45, 0.34])
    assert data["payout"] == [(pytest.approx(0.0), pytest.approx(26.1, abs=0.15))]  # 1 s ramps to 2 ft/s, 25 s
    assert len(_f32(data["tow_tension"])) == paper.sizes["time"]  # the time series keep every sample
    assert np.all(_f32(data["heading"]) == 0.0)  # the paper's ship holds heading 0 (its ship_heading)
    assert data["free_surface"] is None and data["water_depth"] is None  # deep water, no surface (the case)


def test_heading_and_surface_are_used_when_the_file_has_them(paper: xr.Dataset) -> None:
    ds = paper.assign(ship_heading=("time", np.linspace(0.0, 90.0, paper.sizes["time"]), {"units": "deg"}))
    ds.attrs.update(free_surface=0.0, water_depth=300.0)
    data = scene_data(ds, max_frames=50)
    heading = _f32(data["heading"])
    assert heading[0] == 0.0 and heading[-1] == pytest.approx(np.pi / 2)
    assert (data["free_surface"], data["water_depth"]) == (0.0, 300.0)


def test_page_is_self_contained(paper: xr.Dataset, tmp_path: Path) -> None:
    page = write_view(paper, tmp_path / "replay.html", max_frames=50).read_text()
    assert DATA_MARK not in page and "http://" not in page and "https://" not in page  # no network
    start = page.index('type="application/json">') + len('type="application/json">')
    data = json.loads(page[start : page.index("</script>", start)])
    assert data["frames"] == len(frame_indices(paper.sizes["time"], 50)) <= 50


def test_a_file_that_is_not_a_result_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="not a tocabs result: it has no 'node_position'"):
        scene_data(xr.Dataset({"x": ("time", [1.0])}))


def _browser():
    playwright = pytest.importorskip("playwright.sync_api", reason="playwright is not installed (test extra)")
    if not Path(CHROMIUM).exists():
        pytest.skip(f"no Chromium at {CHROMIUM}: apt-get install chromium (as .ci/run does)")
    return playwright.sync_playwright


def test_replay_in_headless_chromium(paper: xr.Dataset, tmp_path: Path) -> None:
    """The page opens without console errors, draws the scene, and scrubbing changes what it shows.

    The scene's pixels are compared between the first and the last frame (the pay-out and the
    settling move the cable and bodies); the chart's cursor moves with the frame. Screenshots of
    both frames go to tests/plot/screenshots/.
    """
    sync_playwright = _browser()
    ds = paper.assign(ship_heading=("time", np.full(paper.sizes["time"], 20.0), {"units": "deg"}))
    ds.attrs.update(free_surface=0.0)
    page_path = write_view(ds, tmp_path / "replay.html", max_frames=200)
    SHOTS.mkdir(exist_ok=True)
    errors: list[str] = []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1100, "height": 750})
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(page_path.resolve().as_uri())
            page.wait_for_function("window.tocabsView && window.tocabsView.ready", timeout=15000)
            first = page.evaluate(SIGNATURE)
            page.screenshot(path=str(SHOTS / "replay_first.png"))
            frames = page.evaluate("tocabsView.frames")
            page.evaluate("tocabsView.setFrame(tocabsView.frames - 1)")
            assert page.evaluate("tocabsView.frame") == frames - 1
            last = page.evaluate(SIGNATURE)
            page.screenshot(path=str(SHOTS / "replay_last.png"))
            page.keyboard.press("ArrowLeft")
            assert page.evaluate("tocabsView.frame") == frames - 2
            page.click("#play")
            page.wait_for_function(f"tocabsView.frame < {frames - 2}", timeout=5000)  # playing wraps to the start
            page.click("#play")
            hud = page.inner_text("#hud")
        finally:
            browser.close()
    assert errors == []
    assert first["drawn"] > 0.005 * first["pixels"], first  # the scene is more than its backdrop
    assert first["hash"] != last["hash"]  # scrubbing changed the scene
    assert "tow tension" in hud and "depressor depth" in hud and "free surface" in hud
