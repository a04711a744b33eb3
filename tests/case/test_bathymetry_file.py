"""[environment.seabed] bathymetry from a CSV file beside the case (read as [ship.motion]'s RAO table is:
'#' comments, a header line): the same grid as the rows written in the case."""

from __future__ import annotations

from pathlib import Path

import pytest

from tocabs.case import CaseError, load_case

CASE = """
[simulation]
duration = "10 s"
output_interval = "1 s"

[cable_types.chain]
diameter = "0.1 m"
mass_per_length = "28 kg/m"

[environment]
water_depth = "160 m"
[environment.seabed]
bathymetry = {grid}

[ship]
tow_point = [0, 0, 50]

[[cables]]
name = "line"
sections = [{{ type = "chain", length = "100 m", links = 10 }}]
"""
ROWS = [[-200.0, -200.0, 150.0], [-200.0, 200.0, 155.0], [200.0, -200.0, 152.0], [200.0, 200.0, 160.0]]


def test_a_csv_grid_is_the_rows_grid(tmp_path: Path) -> None:
    lines = ["# bathymetry of the test site", "x, y, depth"] + [", ".join(f"{v:g}" for v in r) for r in ROWS]
    (tmp_path / "grid.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "file.toml").write_text(CASE.format(grid='"grid.csv"'))
    (tmp_path / "rows.toml").write_text(CASE.format(grid=str(ROWS)))
    a, b = (load_case(tmp_path / f"{name}.toml").environment.seabed for name in ("file", "rows"))
    assert a.bathymetry == b.bathymetry == tuple(tuple(r) for r in ROWS)
    assert float(a.depth_at(0.0, 0.0, 160.0)) == pytest.approx(sum(r[2] for r in ROWS) / 4)


def test_a_csv_grid_with_a_bad_line_names_the_key(tmp_path: Path) -> None:
    (tmp_path / "grid.csv").write_text("x, y, depth\n-200, -200, 150\n-200, 200, deep\n")
    (tmp_path / "file.toml").write_text(CASE.format(grid='"grid.csv"'))
    with pytest.raises(CaseError, match=r'environment\.seabed\.bathymetry: got "grid.csv line 3'):
        load_case(tmp_path / "file.toml")
