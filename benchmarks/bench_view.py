"""Replay page (tocabs view) at DESIGN's smoothness target: 200 links x 3000 output samples.

Builds a synthetic result (a 200-link cable swinging, 3000 samples), writes the page with the
default decimation (at most 1000 frames) and times, in headless Chromium, the redraw of the scene and
the time-series panel per frame (setFrame over every frame) and a full-resolution page (3000 frames),
each without and with a sea state (a JONSWAP sea of 200 components, Hs 2.5 m, Tp 9 s: the surface
grid of tocabs.plot.view). Prints page sizes and milliseconds per frame. Needs chromium and
playwright (the test extra).

    python benchmarks/bench_view.py
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr
from playwright.sync_api import sync_playwright

from tocabs import Waves
from tocabs.core.waves import wave_arrays
from tocabs.plot.view import write_view

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--no-first-run"]


def synthetic(links: int = 200, samples: int = 3000) -> xr.Dataset:
    t = np.arange(samples) * 0.1
    s = np.linspace(0.0, 1.0, links + 1)
    pos = np.zeros((samples, links + 1, 3))
    pos[:, :, 0] = -400.0 * s
    pos[:, :, 1] = 20.0 * np.sin(0.2 * t)[:, None] * s**2
    pos[:, :, 2] = 150.0 * s**1.5 + 5.0 * np.sin(0.5 * t)[:, None] * s
    ten = 5e3 * (1.5 - s[1:])[None, :] * (1 + 0.1 * np.sin(0.5 * t))[:, None]
    return xr.Dataset(
        {
            "node_position": (("time", "node", "axis"), pos),
            "link_tension": (("time", "link"), ten),
            "tow_tension": (("time",), ten[:, 0]),
            "body_depth": (("time", "body"), np.zeros((samples, 0))),
        },
        coords={"time": t, "link_up": ("link", np.arange(links)), "body": ("body", [])},
        attrs={"title": "synthetic 200-link cable"},
    )


def with_sea(ds: xr.Dataset, speed: float = 2.0) -> xr.Dataset:
    """``ds`` in a sea state (the variables of tocabs.results.sea_outputs), the ship at ``speed`` m/s along X."""
    sea = Waves(significant_height=2.5, peak_period=9.0, direction=math.radians(165.0), seed=7)
    wave = wave_arrays(sea.realise(), None, 9.81)
    t = ds["time"].values
    track = np.stack([speed * t, 0 * t, 0 * t], axis=1)
    c = "wave_component"
    out = ds.assign(
        ship_heading=("time", 0 * t),
        ship_position=(("time", "axis"), track),
        wave_amplitude=(c, wave[:, 0]),
        wave_frequency=(c, wave[:, 1]),
        wave_number=(c, wave[:, 2]),
        wave_phase=(c, np.degrees(wave[:, 3])),
        wave_direction=(c, np.full(len(wave), 165.0)),
    )
    out.attrs.update(wave_ramp=sea.ramp_time, title="synthetic 200-link cable in a sea state")
    return out


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
        for name, ds, frames in [(n, d, f) for n, d in (("still", synthetic()), ("sea", with_sea(synthetic())))
                                 for f in (1000, 3000)]:  # fmt: skip
            t0 = time.perf_counter()
            path = write_view(ds, Path(tmp) / f"view{frames}.html", max_frames=frames)
            write = time.perf_counter() - t0
            page = browser.new_page(viewport={"width": 1200, "height": 800})
            t0 = time.perf_counter()
            page.goto(path.resolve().as_uri())
            page.wait_for_function("window.tocabsView && window.tocabsView.ready")
            load = time.perf_counter() - t0
            ms = page.evaluate(
                """() => { const v = window.tocabsView, t0 = performance.now();
                for (let k = 0; k < v.frames; k++) v.setFrame(k);
                v.getImageData = document.getElementById("view").getContext("2d").getImageData(0, 0, 1, 1);
                return (performance.now() - t0) / v.frames; }"""
            )
            print(f"{name}, {frames} frames: written in {write:.2f} s, page {path.stat().st_size / 1e6:.1f} MB, "
                  f"opens in {load:.2f} s, "
                  f"{ms:.2f} ms per frame (scene and chart), {1000 / ms:.0f} frames/s")  # fmt: skip
            page.close()
        browser.close()


if __name__ == "__main__":
    main()
