"""Bounds on quantities (docs/case-file.md, "Bounds"): values that describe no physical system are refused
as bad input naming the key path, the value received and the bound, before anything runs; values at
the bounds and every example load."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tocabs.case import CaseError, case_schema, load_case, load_case_text
from tocabs.case.units import BOUNDS, DIMENSIONS
from tocabs.cli.main import app

ROOT = Path(__file__).parents[2]
TOWED = (ROOT / "examples" / "towed_body.toml").read_text()
SURVEY = ROOT / "examples" / "survey_tow_sea_state.toml"
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


def _towed(old: str, new: str) -> str:
    assert old in TOWED
    return TOWED.replace(old, new)


ABSURD = [  # (what the example says, the absurd value, the message's start, the bound it names)
    ("normal_drag = 1.5 ", 'normal_drag = 1.5\naxial_stiffness = "1e300 N"',
     'cable_types.armored.axial_stiffness: got "1e300 N", expected a force > 0', "at most 1e+13 N in magnitude"),
    ('density = "1025 kg/m^3"', 'density = "2e5 kg/m^3"',
     'environment.density: got "2e5 kg/m^3", expected a density >= 0', "at most 100000 kg/m^3"),
    ('diameter = "0.68 in"', 'diameter = "1e308 m"',
     'cable_types.armored.diameter: got "1e308 m", expected a length > 0', "at most 1e+07 m in magnitude"),
    ('length = "300 ft", links = 50', 'length = "1e300 m", links = 5',
     'cables[0].sections[0].length: got "1e300 m"', "at most 1e+07 m in magnitude"),
    ('mass = "200 kg"', 'mass = "1e30 kg"', 'bodies.fish.mass: got "1e30 kg", expected a mass > 0',
     "at most 1e+10 kg in magnitude"),
    ('mass_per_length = "1.2 lb/ft"', 'mass_per_length = "1e-30 kg/m"',
     'cable_types.armored.mass_per_length: got "1e-30 kg/m"', "too small to be physical here: at least 1e-07 kg/m"),
    ('drag_area = "0.5 m^2"', "drag_area = 1e20", "bodies.fish.drag_area: got 1e+20", "at most 1e+08 m^2"),
    ('["70 s", "5 kn"]', '["1e12 s", "5 kn"]', 'ship.speed[2][0]: got "1e12 s", expected a time',
     "at most 1e+10 s in magnitude"),
    ('tow_point = ["0 m", "0 m", "0 m"]', 'tow_point = ["0 m", "-1e9 km", "0 m"]',
     'ship.tow_point[1]: got "-1e9 km"', "at most 1e+07 m in magnitude"),
    ('density = "1025 kg/m^3"', 'density = "1025 kg/m^3"\ncurrent = [["0 m", "1e5 m/s", "0 m/s", "0 m/s"]]',
     'environment.current[0][1]: got "1e5 m/s"', "at most 10000 m/s in magnitude"),
    ('density = "1025 kg/m^3"', 'density = "1025 kg/m^3"\ngravity = "1e6 m/s^2"',
     'environment.gravity: got "1e6 m/s^2"', "at most 10000 m/s^2"),
    ("normal_drag = 1.5 ", "normal_drag = 1e20", "cable_types.armored.normal_drag: got 1e+20", "at most 1e+15 in"),
    ('output_interval = "0.5 s"', 'output_interval = "1e-12 s"', 'simulation.output_interval: got "1e-12 s"',
     "at least 1e-09 s"),
]  # fmt: skip


@pytest.mark.parametrize(("old", "new", "start", "bound"), ABSURD, ids=[a[2].split(":")[0] for a in ABSURD])
def test_an_absurd_value_is_refused_naming_key_value_and_bound(old: str, new: str, start: str, bound: str) -> None:
    with pytest.raises(CaseError) as info:
        load_case_text(_towed(old, new))
    (problem,) = info.value.problems
    assert f"{problem.path}: {problem.message}".startswith(start), str(info.value)
    assert bound in problem.message and "\n" not in str(info.value)


def test_a_rigid_body_inertia_and_a_spectrum_row_are_bounded(tmp_path: Path) -> None:
    """Elements read outside the quantity fields' own validator (inertia matrices, spectrum tables)."""
    named = 'spectrum = "jonswap"\nsignificant_height = "2.5 m"\npeak_period = "9 s"\ngamma = 3.3\n'
    assert named in SURVEY.read_text()
    case = tmp_path / "sea.toml"
    case.write_text(SURVEY.read_text().replace(named, "spectrum = [[0.3, 0.0], [0.6, 1e9], [1.2, 0.0]]\n"))
    (tmp_path / "survey_vessel_rao.csv").write_text((ROOT / "examples" / "survey_vessel_rao.csv").read_text())
    with pytest.raises(CaseError, match=r"spectrum: .*\[1\]\[1\]: 1e\+09 m\^2\*s/rad is beyond any physical system"):
        load_case(case)
    rigid = (ROOT / "examples" / "kamman_huston_fig6.toml").read_text()
    inertia = re.search(r"^inertia = .*$", rigid, re.M)
    assert inertia is not None
    with pytest.raises(CaseError, match=r"inertia: .*\[0\] .*1e\+20 kg m\^2 is beyond any physical system"):
        load_case_text(rigid.replace(inertia[0], 'inertia = ["1e20 kg m^2", "1 kg m^2", "1 kg m^2"]', 1))


@pytest.mark.parametrize(
    ("old", "new", "value", "si"),
    [('mass = "200 kg"', 'mass = "1e10 kg"', lambda s: s.bodies[0].mass, 1e10),
     ('mass_per_length = "1.2 lb/ft"', 'mass_per_length = "1e-7 kg/m"',
      lambda s: s.cable_types[0].mass_per_length, 1e-7),
     ('density = "1025 kg/m^3"', 'density = "1e5 kg/m^3"', lambda s: s.environment.density, 1e5),
     ('length = "300 ft", links = 50', 'length = 1e7, links = 5', lambda s: s.cables[0].sections[0].length, 1e7)],
)  # fmt: skip
def test_values_at_the_bounds_load(old: str, new: str, value, si: float) -> None:
    assert value(load_case_text(_towed(old, new))) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize("example", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_every_example_is_within_the_bounds(example: Path) -> None:
    assert load_case(example).cables, example  # loads (no value beyond a bound) into a model with its cables


def test_cli_refuses_an_absurd_value_with_exit_2(tmp_path: Path) -> None:
    case = tmp_path / "case.toml"
    case.write_text(_towed("normal_drag = 1.5 ", 'normal_drag = 1.5\naxial_stiffness = "1e300 N"'))
    commands = [["run", case, "-o", tmp_path / "out.nc"], ["steady", case, "-o", tmp_path / "s.nc"], ["modes", case]]
    for command in commands:
        result = CliRunner().invoke(app, [str(a) for a in command])
        assert result.exit_code == 2, result.output
        assert "Traceback" not in result.output
        (error,) = [line for line in result.output.splitlines() if line.startswith("error: ")]
        assert 'cable_types.armored.axial_stiffness: got "1e300 N"' in error and "at most 1e+13 N" in error
    assert not (tmp_path / "out.nc").exists() and not (tmp_path / "s.nc").exists()


def test_every_kind_of_quantity_has_bounds_and_the_docs_and_schema_state_them() -> None:
    assert set(BOUNDS) == set(DIMENSIONS)
    doc = (ROOT / "docs" / "case-file.md").read_text().split("### Bounds", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in doc.splitlines() if line.startswith("| ") and "---" not in line][1:]
    for largest, smallest in BOUNDS.values():
        assert any(f"| {largest:.0e}".replace("e+0", "e").replace("e+", "e") in row for row in rows), largest
        if smallest:
            assert any(f"| {smallest:.0e}".replace("e-0", "e-") in row for row in rows), smallest
    stiffness = case_schema()["$defs"]["CableTypeCase"]["properties"]["axial_stiffness"]["anyOf"][0]
    assert stiffness["maximum"] == 1e13 and stiffness["minimum"] == 1e-6


COEFFICIENTS = [  # (example, a line of it, the key path a refusal names): every kind of dimensionless coefficient
    ("towed_body.toml", "normal_drag = 1.5 ", "cable_types.armored.normal_drag"),
    ("bottom_sled.toml", "friction_axial = 0.5", "environment.seabed.friction_axial"),
    ("bottom_sled.toml", "friction_lateral = 1.0", "environment.seabed.friction_lateral"),
    ("kamman_huston_autopilot.toml", "normal_added_mass = 0.0 ", "cable_types"),
    ("kamman_huston_autopilot.toml", "lift_slope = 3.5 ", "bodies.depressor.surfaces[0]"),
    ("kamman_huston_autopilot.toml", "induced_drag = 0.08", "bodies.depressor.surfaces[0]"),
]


@pytest.mark.parametrize(("example", "line", "path"), COEFFICIENTS, ids=[c[1].split()[0] for c in COEFFICIENTS])
def test_a_coefficient_beyond_any_real_one_is_refused(example: str, line: str, path: str) -> None:
    """Drag, added-mass, lift and friction coefficients from 0 to 100 (tocabs.model.errors.COEFFICIENT_MAX);
    1e9 is inside the plain numbers' 1e15 and was accepted before (a friction coefficient of 1e9)."""
    text = (ROOT / "examples" / example).read_text()
    assert line in text
    key = line.split()[0]
    with pytest.raises(CaseError) as info:
        load_case_text(text.replace(line, f"{key} = 1e9 ", 1))
    (problem,) = info.value.problems
    assert problem.path.startswith(path) and problem.path.endswith(key), problem.path
    assert problem.message.startswith("got 1000000000.0, expected a number from 0 to 100"), problem.message
    at_bound = load_case_text(text.replace(line, f"{key} = 100 ", 1))
    assert at_bound.cables  # 100 itself loads
