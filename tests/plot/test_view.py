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
from _support.sea_cases import towed_case
from tocabs.case import load_case_text
from tocabs.core.arrays import sea_arrays
from tocabs.core.layout import SC_SIZE, SEA_TRACK_DT, SN_ETA
from tocabs.core.motion import smootherstep
from tocabs.core.waves import track_at, wave_field
from tocabs.plot.view import DATA_MARK, SEA_POINTS, SEA_VALUES, frame_indices, scene_data, write_view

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


# a tow in a sea state through a turn (the waves' phases follow the ship's track), small enough to run in the test
SEA_CASE = towed_case(
    title="tow in a sea state, turning", duration="40 s", output_interval="0.5 s", speed="4 kn",
    heading=[["0 s", "0 deg"], ["10 s", "0 deg"], ["30 s", "40 deg"]], tow_point=["-20 m", "0 m", "0.5 m"],
    waves={"spectrum": "jonswap", "significant_height": "2.5 m", "peak_period": "8 s", "direction": "165 deg",
           "components": 60, "seed": 3},
    cable={"diameter": "17.3 mm", "mass_per_length": "1.1 kg/m", "normal_drag": 1.5, "tangential_drag": 0.01},
    length="300 m", links=20, body={"mass": "400 kg", "volume": "0.08 m^3", "drag_area": "0.6 m^2"},
)  # fmt: skip
# the moored buoy of the examples (a vertical cylinder at the surface, a seabed) in regular waves
BUOY_WAVES = """
[waves]
spectrum = "regular"
height = "1.5 m"
period = "7 s"
direction = "30 deg"
"""


def _f32(b64: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(b64), dtype="<f4")


@pytest.fixture(scope="module")
def paper() -> xr.Dataset:
    """The paper's example (two branches, two rigid bodies, pay-out), 40 s."""
    return tocabs.simulate(tocabs.load_case(ROOT / "examples" / "kamman_huston_fig6.toml"), duration=40.0).dataset


@pytest.fixture(scope="module")
def sea_system() -> tocabs.System:
    return load_case_text(SEA_CASE)


@pytest.fixture(scope="module")
def sea(sea_system: tocabs.System) -> xr.Dataset:
    return tocabs.simulate(sea_system).dataset


@pytest.fixture(scope="module")
def buoy() -> xr.Dataset:
    text = (ROOT / "examples" / "moored_buoy.toml").read_text().replace('duration = "60 s"', 'duration = "20 s"')
    # from the still-water equilibrium (the steady solver finds none for the buoy with [waves])
    calm = tocabs.simulate(load_case_text(text), duration=0.5).final_state
    return tocabs.simulate(load_case_text(text + BUOY_WAVES), initial=calm).dataset


def model_elevation(system: tocabs.System, x: float, y: float, t: float) -> float:
    """The simulation's surface elevation at (x, y) of R at time t: its kernel wave_field on its own
    packed components and ship track (tocabs.core.arrays.sea_arrays), times its ramp."""
    arrays = sea_arrays(system)
    out = np.zeros(SC_SIZE)
    wave_field(arrays["wave"], 0.0, 0.0, t, x, y, 0.0, 0.0, 0.0, 0.0, out)
    return out[SN_ETA] * smootherstep(min(t / system.waves.ramp_time, 1.0))[0]


def test_the_page_gets_the_models_surface_elevation(sea: xr.Dataset, sea_system: tocabs.System) -> None:
    """At grid points of several frames (in the ramp, in the turn, after it) the elevation sent to the
    page equals the simulation's (float32 rounding: 1e-6 of Hs), with the grid on the axes of R from
    the ship's position on the model's track; the patch covers the cable at every frame."""
    data = scene_data(sea, max_frames=60)
    s, k = data["sea"], data["frames"]
    gx, gy = np.array(s["x"]), np.array(s["y"])
    eta = _f32(s["elevation"]).reshape(k, len(gy), len(gx))
    assert len(gx) * len(gy) <= min(SEA_POINTS, SEA_VALUES // k) and len(gx) > 5 and len(gy) > 5
    assert s["components"] == 60 and s["z"] == 0.0
    arrays = sea_arrays(sea_system)
    times = np.array(data["times"])
    checked = 0
    for f in (3, k // 2, k - 1):
        t = times[f]
        ox, oy = track_at(t, arrays["track"], arrays["sea"][SEA_TRACK_DT])
        for i, j in ((0, 0), (len(gy) // 2, len(gx) // 3), (len(gy) - 1, len(gx) - 1)):
            assert eta[f, i, j] == pytest.approx(model_elevation(sea_system, ox + gx[j], oy + gy[i], t), abs=2.5e-6)
            checked += 1
    assert checked == 9 and np.ptp(eta[-1]) > 2.0  # a 2.5 m sea: crests and troughs on the patch
    assert abs(eta[0]).max() < 1e-9  # t = 0: the ramp starts from a calm surface
    psi = np.radians(sea["ship_heading"].values[frame_indices(sea.sizes["time"], 60)])[:, None]
    pos = sea["node_position"].values[frame_indices(sea.sizes["time"], 60)]
    x = np.cos(psi) * pos[..., 0] - np.sin(psi) * pos[..., 1]
    y = np.sin(psi) * pos[..., 0] + np.cos(psi) * pos[..., 1]
    assert gx[0] < x.min() and x.max() < gx[-1] and gy[0] < y.min() and y.max() < gy[-1]
    assert sea["ship_heading"].values[-1] == pytest.approx(40.0)  # the turn happened


def test_a_floating_cylinder_and_the_seabed_reach_the_page(buoy: xr.Dataset) -> None:
    data = scene_data(buoy, max_frames=50)
    assert data["body_shape"] == ["vertical_cylinder"]
    assert (data["body_length"], data["body_diameter"]) == ([3.0], [2.5])  # height, diameter
    assert data["seabed"] == 50.0 and data["sea"]["components"] == 1
    ds = buoy.copy()
    ds.attrs.update(free_surface=2.0)  # the seabed is water_depth below the mean surface
    assert scene_data(ds, max_frames=5)["seabed"] == 52.0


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


def _open(pw, page_path: Path, errors: list[str]):
    browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
    page = browser.new_page(viewport={"width": 1100, "height": 750})
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(page_path.resolve().as_uri())
    page.wait_for_function("window.tocabsView && window.tocabsView.ready", timeout=15000)
    return browser, page


def test_sea_state_replay_in_headless_chromium(
    sea: xr.Dataset, sea_system: tocabs.System, buoy: xr.Dataset, tmp_path: Path
) -> None:
    """A sea-state result: no console errors; the page's elevations (read back from its arrays) are the
    model's; scrubbing changes the surface and the scene; screenshots of two frames and of the moored
    buoy (a cylinder at the surface, the seabed) go to tests/plot/screenshots/."""
    sync_playwright = _browser()
    data = scene_data(sea, max_frames=200)
    page_path = write_view(sea, tmp_path / "sea.html", max_frames=200)
    SHOTS.mkdir(exist_ok=True)
    errors: list[str] = []
    with sync_playwright() as pw:
        browser, page = _open(pw, page_path, errors)
        try:
            frames = page.evaluate("tocabsView.frames")
            f = frames - 1
            ny, nx = page.evaluate("[tocabsView.sea.ny, tocabsView.sea.nx]")
            i, j = ny // 3, nx // 2
            got = page.evaluate(f"tocabsView.sea.elevation({f}, {i}, {j})")
            page.evaluate(f"tocabsView.setFrame({frames // 2})")
            middle = page.evaluate(SIGNATURE)
            surface_middle = page.evaluate(f"tocabsView.sea.elevation({frames // 2}, {i}, {j})")
            page.screenshot(path=str(SHOTS / "replay_sea_middle.png"))
            page.evaluate(f"tocabsView.setFrame({f})")
            last = page.evaluate(SIGNATURE)
            page.screenshot(path=str(SHOTS / "replay_sea_last.png"))
            hud = page.inner_text("#hud")
        finally:
            browser.close()
        buoy_page = write_view(buoy, tmp_path / "buoy.html")
        browser, page = _open(pw, buoy_page, errors)
        try:
            page.evaluate("tocabsView.setFrame(tocabsView.frames - 1)")
            buoy_shot = page.evaluate(SIGNATURE)
            page.screenshot(path=str(SHOTS / "replay_buoy.png"))
        finally:
            browser.close()
    assert errors == []
    t = data["times"][f]
    arrays = sea_arrays(sea_system)
    ox, oy = track_at(t, arrays["track"], arrays["sea"][SEA_TRACK_DT])
    expected = model_elevation(sea_system, ox + data["sea"]["x"][j], oy + data["sea"]["y"][i], t)
    assert got == pytest.approx(expected, abs=2.5e-6)  # what the page holds (float32) is the model's elevation
    assert surface_middle != got and middle["hash"] != last["hash"]  # scrubbing moved the surface and the scene
    assert middle["drawn"] > 0.01 * middle["pixels"] and buoy_shot["drawn"] > 0.01 * buoy_shot["pixels"]
    assert "sea surface" in hud and "60 wave components" in hud
