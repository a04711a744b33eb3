"""Loading case files: conversion to the model, defaults, error messages and warnings for doubtful input."""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pytest

import tocabs
from tocabs.case import CaseError, case_schema, load_case, load_case_data, load_case_text, read_tables
from tocabs.case.convert import case_location
from tocabs.model import BranchPoint, Environment, SimulationSettings

ROOT = Path(__file__).parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))

MINIMAL = """
[cable_types.c]
diameter = 0.02
mass_per_length = 1.5
[[cables]]
name = "main"
sections = [{ type = "c", length = 100, links = 10 }]
"""


def _case(extra: str = "", sections: str = '{ type = "c", length = 100, links = 10 }') -> str:
    return MINIMAL.replace('{ type = "c", length = 100, links = 10 }', sections) + extra


def test_load_case_is_exported() -> None:
    assert tocabs.load_case is load_case


@pytest.mark.parametrize("example", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_examples_load_without_warnings(example: Path, caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        system = load_case(example)
    assert caplog.records == []
    assert system.title


def test_towed_body_example_in_the_model() -> None:
    system = load_case(ROOT / "examples" / "towed_body.toml")
    (cable,) = system.cables
    assert cable.name == "main" and cable.origin == "tow_point" and cable.body == "fish" and cable.n_links == 50
    assert system.ship.speed.times == (0.0, 60.0, 70.0)
    assert system.ship.speed.values == pytest.approx((8 * 1852 / 3600, 8 * 1852 / 3600, 5 * 1852 / 3600))
    fish = system.body("fish")
    assert (fish.mass, fish.volume, fish.drag_area, fish.added_mass_coefficient) == (200.0, 0.05, 0.5, 0.5)
    assert system.cable_type("armored").normal_drag == 1.5
    assert system.simulation.output_interval == 0.5


def test_defaults_are_the_models() -> None:
    system = load_case_text(MINIMAL)
    assert system.simulation == SimulationSettings()
    assert system.environment == Environment()
    assert system.ship.speed.values == (0.0,) and system.ship.tow_point == (0.0, 0.0, 0.0)
    assert system.bodies == () and system.cables[0].body is None


def test_fluid_sets_the_default_density() -> None:
    assert load_case_text(_case('[environment]\nfluid = "air"\n')).environment.density == 1.225


def test_branch_points_and_harmonics() -> None:
    text = _case(
        '[[cables]]\nname = "side"\nfrom = "main@50"\nsections = [{ type = "c", length = "20 m", links = 2 }]\n'
        '[[ship.tow_point_motion]]\naxis = "z"\namplitude = "1 m"\nperiod = "6 s"\nphase = "90 deg"\nstart = "5 s"\n'
    )
    system = load_case_text(text)
    assert system.cable("side").origin == BranchPoint("main", 50.0)
    (h,) = system.ship.tow_point_motion
    assert (h.axis, h.amplitude, h.period, h.phase, h.start) == ("z", 1.0, 6.0, pytest.approx(math.pi / 2), 5.0)
    with_unit = load_case_text(text.replace("main@50", "main @ 164.041995 ft"))
    assert with_unit.cable("side").origin.arc_length == pytest.approx(50.0, abs=1e-5)


def test_error_names_source_and_all_problems() -> None:
    text = _case(sections='{ type = "c", length = "-3 m", links = 0 }')
    with pytest.raises(CaseError) as info:
        load_case_text(text, source="mine.toml")
    err = info.value
    assert isinstance(err, ValueError)
    assert str(err).startswith('mine.toml: 2 problems: cables[0].sections[0].length: got "-3 m"')
    assert [p.path for p in err.problems] == ["cables[0].sections[0].length", "cables[0].sections[0].links"]
    assert err.path == "cables[0].sections[0].length"


def test_unknown_key_suggests_the_spelling() -> None:
    with pytest.raises(
        CaseError, match=r'cable_types\.c\.tangental_drag: unknown key \(did you mean "tangential_drag"'
    ):
        load_case_text(MINIMAL.replace("mass_per_length = 1.5", "mass_per_length = 1.5\ntangental_drag = 0.01"))


def test_not_utf8_file(tmp_path: Path) -> None:
    path = tmp_path / "latin.toml"
    path.write_bytes(MINIMAL.encode() + b'title = "\xe9"\n')
    with pytest.raises(CaseError, match="not UTF-8"):
        load_case(path)


def test_load_case_data_takes_parsed_tables() -> None:
    assert load_case_data(read_tables(MINIMAL)).cables[0].n_links == 10


@pytest.mark.parametrize(
    ("location", "case"),
    [
        (("cables", "side", "body"), ("cables", 1, "to")),
        (("cables", "side", "origin"), ("cables", 1, "from")),
        (("cables", "side", "origin", "arc_length"), ("cables", 1, "from", "arc_length")),
        (("cables", "side", "sections", 0, "type"), ("cables", 1, "sections", 0, "type")),
        (("cables", "side"), ("cables", 1, "name")),
        (("cables", 1, "sections", 0, "length"), ("cables", 1, "sections", 0, "length")),
        (("cables", "other", "body"), ("cables", "other", "body")),
        (("bodies", "fish", "mass"), ("bodies", "fish", "mass")),
    ],
)
def test_model_locations_in_case_spelling(location: tuple, case: tuple) -> None:
    """A model location (cables by name) becomes the case file's (cables by index, ``to``, ``from``)."""
    assert case_location(location, {"main": 0, "side": 1}) == case


def test_schema_lists_every_table() -> None:
    schema = case_schema()
    assert set(schema["properties"]) == {
        "title", "simulation", "environment", "ship", "cable_types", "cables", "bodies", "payout", "controllers",
        "sweep",
        "anchors",
        "waves",
    }  # fmt: skip
    assert schema["required"] == ["cable_types", "cables"]


# --- warnings for doubtful but legal input ---------------------------------------------------------------


def _warnings(text: str, caplog: pytest.LogCaptureFixture) -> list[str]:
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        load_case_text(text)
    return [r.getMessage() for r in caplog.records if r.name == "tocabs"]


def test_warns_of_a_link_far_shorter_than_its_neighbour(caplog: pytest.LogCaptureFixture) -> None:
    sections = '{ type = "c", length = 100, links = 10 }, { type = "c", length = 1, links = 10 }'
    (msg,) = _warnings(_case(sections=sections), caplog)
    assert msg.startswith("cables[0].sections[1]: links of 0.1 m next to links of 10 m in cables[0].sections[0]")
    assert "1:100" in msg and "stiff" in msg


def test_warns_of_a_short_link_at_a_branch_point(caplog: pytest.LogCaptureFixture) -> None:
    branch = '[[cables]]\nname = "side"\nfrom = "main@50 m"\nsections = [{ type = "c", length = 1, links = 2 }]\n'
    (msg,) = _warnings(_case(branch), caplog)
    assert msg.startswith("cables[1].sections[0]: links of 0.5 m next to links of 10 m in cables[0].sections[0]")


def test_warns_of_an_unused_cable_type(caplog: pytest.LogCaptureFixture) -> None:
    (msg,) = _warnings(_case("[cable_types.spare]\ndiameter = 0.01\nmass_per_length = 0.1\n"), caplog)
    assert msg.startswith("cable_types.spare: defined, but no section uses it")


def test_graded_links_do_not_warn(caplog: pytest.LogCaptureFixture) -> None:
    sections = '{ type = "c", length = 100, links = 10 }, { type = "c", length = 10, links = 5 }'
    assert _warnings(_case(sections=sections), caplog) == []


def test_warns_of_a_cable_deeper_than_any_ocean_without_water_depth(caplog: pytest.LogCaptureFixture) -> None:
    (msg,) = _warnings(_case(sections='{ type = "c", length = "12 km", links = 10 }'), caplog)
    assert msg.startswith("environment.water_depth: not given, and the cable can hang to z = 1.2e+04 m")


def test_warns_of_a_cable_through_a_seabed_without_contact(caplog: pytest.LogCaptureFixture) -> None:
    env = '[environment]\nwater_depth = "50 m"\n[environment.seabed]\ncontact = false\n'
    (msg,) = _warnings(_case(env), caplog)
    assert msg.startswith("environment.seabed.contact: false, and the cable can hang to z = ")
    assert "below the seabed at z = 50 m" in msg


def test_a_seabed_with_contact_does_not_warn(caplog: pytest.LogCaptureFixture) -> None:
    assert _warnings(_case('[environment]\nwater_depth = "50 m"\n'), caplog) == []


def test_warns_of_a_million_outputs(caplog: pytest.LogCaptureFixture) -> None:
    (msg,) = _warnings(_case('[simulation]\nduration = "3 h"\noutput_interval = "1 ms"\n'), caplog)
    assert msg.startswith("simulation.output_interval: 1.08e+07 output samples") and "GB" in msg


def test_few_outputs_are_fine(caplog: pytest.LogCaptureFixture) -> None:
    assert _warnings(_case('[simulation]\nduration = "10 s"\noutput_interval = "5 s"\n'), caplog) == []


def test_warns_of_schedules_past_the_end(caplog: pytest.LogCaptureFixture) -> None:
    text = _case('[simulation]\nduration = "60 s"\n[ship]\nspeed = [[0, "4 kn"], ["2 min", "6 kn"]]\n')
    (msg,) = _warnings(text, caplog)
    assert msg.startswith("ship.speed[1][0]: the schedule goes on after the end of the run (120 s > duration 60 s)")


def test_warns_of_aliased_and_late_tow_point_motion(caplog: pytest.LogCaptureFixture) -> None:
    text = _case(
        '[simulation]\nduration = "10 s"\noutput_interval = "1 s"\n'
        '[[ship.tow_point_motion]]\naxis = "z"\namplitude = 1\nperiod = "1.5 s"\nstart = "20 s"\n'
    )
    msgs = _warnings(text, caplog)
    assert len(msgs) == 2
    assert msgs[0].startswith("ship.tow_point_motion[0].start: the motion starts at 20 s")
    assert msgs[1].startswith("ship.tow_point_motion[0].period: 1.5 s is shorter than two output intervals")


@pytest.mark.parametrize(
    ("ship", "path"),
    [
        ("heading = 180", "ship.heading"),
        ('heading = [[0, 0], ["60 s", 180]]', "ship.heading[1][1]"),
        (
            '[[ship.tow_point_motion]]\naxis = "z"\namplitude = 1\nperiod = 6\nphase = 90',
            "ship.tow_point_motion[0].phase",
        ),
    ],
)
def test_warns_of_plain_number_angles_that_look_like_degrees(ship: str, path: str, caplog) -> None:
    (msg,) = _warnings(_case(f"[ship]\n{ship}\n"), caplog)
    assert msg.startswith(f"{path}: ") and "rad" in msg and "deg" in msg


def test_small_plain_angles_are_radians_without_warning(caplog: pytest.LogCaptureFixture) -> None:
    assert _warnings(_case("[ship]\nheading = 1.5\n"), caplog) == []


# --- rigid bodies and pay-out --------------------------------------------------------------------------

RIGID = """
[[cables]]
name = "tow"
sections = [{ type = "c", length = "50 ft", links = 5 }, { type = "c", length = 30, links = 3 }]
to = "fish"
[bodies.fish]
kind = "rigid"
mass = "200 kg"
inertia = [["5 kg m^2", 0, 0], [0, "949 lb ft^2", 0], [0, 0, 40]]
length = "2 m"
volume = "100 L"
centre_of_buoyancy = ["0 m", "0 m", "-2 in"]
attachment = [0.2, 0, "-30 cm"]
spheroid_diameter = "0.4 m"
hydrodynamics = { X_uu = -10.0, Zww = -200.0, Muq = -4.0 }
added_mass_coefficients = { X_udot = -5.0, M_wdot = -2.0 }
[[bodies.fish.surfaces]]
name = "wing"
area = "0.3 m^2"
position = ["10 cm", 0, 0]
span_axis = [0, -2, 0]
stall_angle = "12 deg"
deflection = [[0, "0 deg"], ["5 s", "6 deg"]]
[[bodies.fish.surfaces]]
name = "fin"
area = 0.05
span_axis = [0, 0, -1]
controlled = true
[payout]
cable = "tow"
rate = [["0 s", 0], ["1 s", "2 ft/s"], ["5 s", "2 ft/s"], ["6 s", 0]]
min_length = "1 ft"
max_length = "20 ft"
variable_links = 5
"""


def test_rigid_body_and_payout_in_the_model() -> None:
    system = load_case_text(MINIMAL + RIGID)
    fish = system.body("fish")
    assert isinstance(fish, tocabs.RigidBody)
    assert np.diag(fish.inertia) == pytest.approx([5.0, 40.0, 40.0], rel=1e-3)  # 949 lb ft^2 = 39.99 kg m^2
    assert (fish.mass, fish.length, fish.volume) == (200.0, 2.0, pytest.approx(0.1))
    assert fish.centre_of_buoyancy == pytest.approx((0.0, 0.0, -0.0508))
    assert fish.attachment == pytest.approx((0.2, 0.0, -0.3)) and fish.spheroid_diameter == 0.4
    assert dict(fish.hydrodynamics) == {"X_uu": -10.0, "Z_ww": -200.0, "M_uq": -4.0}  # SI numbers, as given
    added = fish.added_mass_matrix(1025.0)
    assert added[4, 2] == added[2, 4] == 2.0 and added[0, 0] > 5.0  # M_wdot fills Z_qdot; X_udot adds to Lamb's
    wing, fin = fish.surfaces
    assert wing.position == pytest.approx((0.1, 0.0, 0.0)) and wing.span_axis == (0.0, -1.0, 0.0)
    assert wing.stall_angle == pytest.approx(math.radians(12))
    assert wing.deflection(5.0) == pytest.approx(math.radians(6))
    assert fin.deflection(3.0) == 0.0 and fin.controlled and fin.chord_axis == (1.0, 0.0, 0.0)
    po = system.payout
    assert (po.cable, po.mode, po.variable_links, po.smoothing) == ("tow", "paper", 5, 0.2)
    assert (po.min_length, po.max_length) == (pytest.approx(0.3048), pytest.approx(6.096))
    assert po.rate.times == (0.0, 1.0, 5.0, 6.0) and po.rate(3.0) == pytest.approx(0.6096)


def test_inertia_as_principal_moments() -> None:
    text = RIGID.replace('inertia = [["5 kg m^2", 0, 0], [0, "949 lb ft^2", 0], [0, 0, 40]]', "inertia = [5, 40, 40]")
    system = load_case_text(MINIMAL + text)
    assert system.body("fish").inertia == ((5.0, 0.0, 0.0), (0.0, 40.0, 0.0), (0.0, 0.0, 40.0))


def test_unknown_key_of_a_rigid_body_suggests_its_keys() -> None:
    with pytest.raises(CaseError, match=r'bodies\.fish\.inertias: unknown key \(did you mean "inertia"\?\); the keys '
                       r"here are kind, mass, inertia, length"):  # fmt: skip
        load_case_text(MINIMAL + RIGID.replace('length = "2 m"', 'length = "2 m"\ninertias = 1'))


def test_surface_paths_in_case_spelling() -> None:
    surfaces = {("fish", "wing"): 0, ("fish", "fin"): 1}
    fin = ("bodies", "fish", "surfaces", "fin", "chord_axis")
    assert case_location(fin, {}, surfaces) == ("bodies", "fish", "surfaces", 1, "chord_axis")
    assert case_location(("bodies", "fish", "surfaces"), {}, surfaces) == ("bodies", "fish", "surfaces")


def test_schema_tells_body_kinds_apart() -> None:
    schema = case_schema()
    (bodies,) = schema["properties"]["bodies"]["patternProperties"].values()
    assert bodies["discriminator"]["propertyName"] == "kind"
    assert set(bodies["discriminator"]["mapping"]) == {"point", "rigid"}
    payout = schema["$defs"]["PayoutCase"]
    assert set(payout["required"]) == {"cable", "rate", "min_length", "max_length"}


def test_warns_of_payout_and_deflection_schedules_past_the_end(caplog: pytest.LogCaptureFixture) -> None:
    late = RIGID.replace('["5 s", "6 deg"]', '["2 min", "6 deg"]').replace('["6 s", 0]', '["6 s", 0], ["90 s", 0]')
    text = MINIMAL + late
    msgs = _warnings(text, caplog)
    assert [m.split(":")[0] for m in msgs] == ["payout.rate[4][0]", "bodies.fish.surfaces[0].deflection[1][0]"]


def test_warns_of_a_plain_number_deflection(caplog: pytest.LogCaptureFixture) -> None:
    (msg,) = _warnings(MINIMAL + RIGID.replace("controlled = true", "deflection = 10"), caplog)
    assert msg.startswith("bodies.fish.surfaces[1].deflection: 10 is read as 10 rad")
