"""A corpus of broken case files, one per failure class: each is refused by `tocabs run` with exit
code 2 and a one-paragraph message naming the offending key (each file's `# expect:` line)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from tocabs.case import CaseError, load_case
from tocabs.cli.main import app

BROKEN = sorted((Path(__file__).parent / "broken").glob("*.toml"))


def _expected(path: Path) -> str:
    return next(line.split(":", 1)[1].strip() for line in path.read_text().splitlines() if line.startswith("# expect:"))


def test_the_corpus_covers_many_failure_classes() -> None:
    assert len(BROKEN) >= 25


@pytest.mark.parametrize("case", BROKEN, ids=[p.stem for p in BROKEN])
def test_cli_refuses_broken_case(case: Path, tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["run", str(case), "-o", str(tmp_path / "out.nc")])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    error = [line for line in result.output.splitlines() if line.startswith("error: ")]
    assert len(error) == 1, result.output  # one paragraph
    assert _expected(case) in error[0]
    assert not (tmp_path / "out.nc").exists()


@pytest.mark.parametrize("case", BROKEN, ids=[p.stem for p in BROKEN])
def test_load_case_raises_case_error_naming_the_key(case: Path) -> None:
    with pytest.raises(CaseError) as info:
        load_case(case)
    assert _expected(case) in str(info.value)
    assert "\n" not in str(info.value)
    assert str(case) in str(info.value)
