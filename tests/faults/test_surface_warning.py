"""Issue 12 item 9: a buoyant body in water with no free surface that ends above the sea surface
(z < 0) is warned about, in a run and in the steady state (it rose to z = -80 m silently)."""

from __future__ import annotations

import logging
from pathlib import Path

import tocabs

BUOY = Path(__file__).parents[2] / "examples" / "tethered_buoy.toml"


def _shallow(tmp_path: Path) -> tocabs.System:
    """The tethered buoy with its anchor 20 m deep: its 80 m line would hold it 60 m above the sea."""
    text = BUOY.read_text().replace('tow_point = ["0 m", "0 m", "100 m"]', 'tow_point = ["0 m", "0 m", "20 m"]')
    text = text.replace('["100 m", "-0.2 m/s"', '["20 m", "-0.2 m/s"').replace('duration = "150 s"', 'duration = "2 s"')
    path = tmp_path / "shallow.toml"
    path.write_text(text)
    return tocabs.load_case(path)


def _warnings(caplog) -> list[str]:
    return [r.getMessage() for r in caplog.records if "above the sea surface" in r.getMessage()]


def test_steady_and_run_warn_when_a_body_rises_above_the_sea(caplog, tmp_path: Path) -> None:
    system = _shallow(tmp_path)
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        steady = tocabs.steady_state(system)
    assert float(steady.dataset["body_depth"][0, 0]) < -50.0
    assert len(_warnings(caplog)) == 1 and "'buoy'" in _warnings(caplog)[0]
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        tocabs.simulate(system, start="steady")
    assert len(_warnings(caplog)) == 2  # the steady start's, then the run's


def test_no_warning_for_a_submerged_buoy(caplog) -> None:
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        tocabs.steady_state(tocabs.load_case(BUOY))
    assert not _warnings(caplog)
