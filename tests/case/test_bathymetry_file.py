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


def test_a_bad_row_of_a_csv_grid_is_named_by_its_file_line(tmp_path: Path) -> None:
    """Comments and the header line are skipped, so the row's index is not its line: the message gives the
    line (the 4th number of row [2] is on line 5)."""
    rows = "x, y, depth\n-200, -200, 150\n# a comment\n-200, 200, 155\n200, -200, 152, 3\n200, 200, 160\n"
    (tmp_path / "grid.csv").write_text(rows)
    (tmp_path / "file.toml").write_text(CASE.format(grid='"grid.csv"'))
    expected = r"bathymetry: got \"grid.csv line 5: \[200.0, -200.0, 152.0, 3.0\]\", expected \["
    with pytest.raises(CaseError, match=expected):
        load_case(tmp_path / "file.toml")


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("5", r"got 5, expected the name of a CSV file or a list of rows of numbers\.$"),
        ("[1, 2]", r"got \[1, 2\], expected the name .* numbers \(row \[0\] is not a list\)"),
        ('[[1, 2, "x"]]', r"got .*numbers \(\[0\]\[2\] is not a number\)"),
    ],
)
def test_a_grid_that_is_neither_a_file_nor_rows_gets_one_message(tmp_path: Path, value: str, expected: str) -> None:
    (tmp_path / "file.toml").write_text(CASE.format(grid=value))
    with pytest.raises(CaseError, match=r"environment\.seabed\.bathymetry: " + expected) as e:
        load_case(tmp_path / "file.toml")
    assert str(e.value).count("bathymetry") == 1  # one problem, not one per member of the union
