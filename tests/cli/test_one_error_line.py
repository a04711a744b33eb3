"""A run whose results file cannot be written ends with one error line from tocabs run, and its failure is
logged for a Python caller of tocabs.simulate (as every other failure of a run: simulate.RUN_STATUS)."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest
from typer.testing import CliRunner

import tocabs
import tocabs.analysis.simulate as simulate_module
from tocabs.cli.main import app
from tocabs.results.ncfile import ResultFileError
from tocabs.results.writer import IncrementalWriter

TOWED = Path(__file__).resolve().parents[2] / "examples" / "towed_body.toml"
FULL = "No space left on device"


def _refuse(self: IncrementalWriter, *args: object, **kwargs: object) -> None:
    raise ResultFileError(f"cannot write {self.path}: {FULL}")


def _errors(output: str) -> list[str]:
    return [line for line in output.splitlines() if line.startswith("error: ")]


def test_a_refused_last_write_is_one_error_line(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """Before: 'error: cannot write ...' (the run's log record) a line before the command's own 'error: the run
    failed at t=1 s: cannot write ...; results up to ...'."""
    monkeypatch.setattr(IncrementalWriter, "finish", _refuse)
    result = CliRunner().invoke(app, ["run", str(TOWED), "-o", str(tmp_path / "a.nc"), "--duration", "1 s", "-q"])
    assert result.exit_code == 1, result.output
    errors = _errors(result.output)
    assert len(errors) == 1 and errors[0].startswith("error: the run failed at t=") and FULL in errors[0], errors


def test_a_refused_write_during_the_run_is_logged(
    monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture, tmp_path: Path
) -> None:
    """An append refused while the run goes on (each chunk written: the wall-time target set to 0) ends the run
    failed; before, a Python caller that does not read the status had no word of it (other failures log)."""
    monkeypatch.setattr(IncrementalWriter, "append", _refuse)
    monkeypatch.setattr(simulate_module, "CHUNK_WALL_TARGET_WRITING", 0.0)
    with caplog.at_level(logging.ERROR, logger="tocabs"):
        result = tocabs.simulate(tocabs.load_case(TOWED), duration=1.0, output=tmp_path / "a.nc")
    assert not result.ok and FULL in str(result.status)
    assert any(r.getMessage().startswith("simulation failed at t=") and FULL in r.getMessage() for r in caplog.records)
