"""The warnings about doubtful values of a case loaded with settings typed on the command line
(tocabs.case.load_case_data's ``settings``, as ``tocabs run --duration/--output-interval`` gives them)."""

from __future__ import annotations

import logging
import re
from pathlib import Path

import pytest

from tocabs.case import load_case_data, read_tables

TOWED = Path(__file__).resolve().parents[2] / "examples" / "towed_body.toml"
NO_SIMULATION = re.sub(r"\[simulation\][^\[]*", "", TOWED.read_text())  # duration 60 s; ship.speed to 70 s


def _warnings(caplog: pytest.LogCaptureFixture, settings: dict[str, float] | None) -> str:
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        load_case_data(read_tables(NO_SIMULATION), "case", settings)
    return caplog.text


def test_a_schedule_reached_by_a_longer_run_is_not_said_never_reached(caplog: pytest.LogCaptureFixture) -> None:
    """The ship's speed changes at 70 s, past the default 60 s: a warning for the file as written, none for a
    run of 100 s (before: '70 s > duration 60 s; that part is never reached' for --duration 100 s)."""
    assert "ship.speed[2][0]: the schedule goes on after the end" in _warnings(caplog, None)
    assert "after the end" not in _warnings(caplog, {"duration": 100.0})
    shorter = _warnings(caplog, {"duration": 10.0})  # a shortened run's stop is what was asked: the file's word
    assert "ship.speed[2][0]" in shorter and "duration 60 s" in shorter


def test_the_output_count_of_the_run_typed_is_warned(caplog: pytest.LogCaptureFixture) -> None:
    """2e6 samples (100 s / 50 us) are doubtful whether the interval comes from the file or the command line
    (before: no word for --output-interval typed); a run shortened to 1 s has 2e4 and no warning."""
    assert "output samples" in _warnings(caplog, {"duration": 100.0, "output_interval": 5e-5})
    assert "output samples" not in _warnings(caplog, {"duration": 1.0, "output_interval": 5e-5})
