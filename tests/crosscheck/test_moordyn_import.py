"""`tocabs import-moordyn`: the MoorDyn inputs of the cross-checks (written as moordyn_cases.py
writes them for MoorDyn) become tocabs cases with the same steady tensions as MoorDyn's runs.

The tolerances are those of test_moordyn.py's steady comparisons (same cases, same reasons: the
1/N^2 lumping difference at the tow point, round bounds where the codes lump alike), now between
MoorDyn and the case translated from MoorDyn's own input file. The translated case must also be the
same system as moordyn_cases.tocabs_system builds by hand (a self-consistency check: equal steady
states to 1e-9).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

import tocabs
from _support.moordyn_cases import BUOY, HANGING, TOWED, moordyn_input, tocabs_system
from tocabs.case import load_case
from tocabs.case.moordyn import MoorDynError, convert
from tocabs.cli.main import app

CASES = {"towed": TOWED, "buoy": BUOY, "hanging": HANGING}


def _imported(key: str, folder: Path) -> tuple[Path, str]:
    lines = moordyn_input(CASES[key].with_links(20), folder)
    out = folder / "case.toml"
    done = CliRunner().invoke(app, ["import-moordyn", str(lines), "-o", str(out)])
    assert done.exit_code == 0, done.output
    return out, done.output


@pytest.mark.parametrize("key", sorted(CASES))
def test_import_is_the_hand_built_system(key: str, tmp_path: Path) -> None:
    path, _ = _imported(key, tmp_path)
    a = tocabs.steady_state(load_case(path)).dataset
    b = tocabs.steady_state(tocabs_system(CASES[key].with_links(20))).dataset
    for name in ("tow_tension", "link_tension", "body_position"):
        x, y = a[name].values, b[name].values  # (body names differ: point2 and body)
        assert abs(x - y).max() <= 1e-9 * abs(y).max(), name


def test_import_notes_what_it_leaves_out(tmp_path: Path) -> None:
    path, output = _imported("towed", tmp_path)
    note = next(line for line in output.splitlines() if line.startswith("note:"))
    for what in ("EA = 100000000 N", "dtM = 0.0002 (tocabs chooses its own time steps)", "WtrDpth", "coupled"):
        assert what in note, what
    text = path.read_text()
    assert "# not carried over: dtM" in text
    assert "current = [[0.0, -2.0, 0.0, 0.0], [1.0, -2.0, 0.0, 0.0]]" in text  # the tow speed as a current


@pytest.mark.moordyn
@pytest.mark.parametrize(("key", "tow", "body"), [("towed", 1.5e-3, 1e-5), ("buoy", 1e-4, 1e-4)])
def test_imported_steady_tensions_match_moordyn(key: str, tow: float, body: float, tmp_path: Path) -> None:
    """MoorDyn's tensions after 30 s from the steady state (test_moordyn._pair, the runs its steady
    tests compare) against the steady state of the case imported from MoorDyn's input file.

    Measured: towed line 5.7e-4 (tow point; the lumping difference) and 8.2e-7 (body end); buoy
    8.1e-7 and 2.0e-8, the same as test_moordyn.py's hand-built comparisons."""
    pytest.importorskip("moordyn")
    from test_moordyn import _pair

    _, md = _pair(key, 20, 30.0, 1.0, "steady")
    path, _ = _imported(key, tmp_path)
    ds = tocabs.steady_state(load_case(path)).dataset
    assert abs(md.tow_tension[-1] - float(ds["tow_tension"][0])) < tow * md.tow_tension[-1]
    assert abs(md.body_tension[-1] - float(ds["link_tension"][0, -1])) < body * md.body_tension[-1]


BASE = """--- MoorDyn input ---
test
--- LINE TYPES ---
TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx
(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)
chain 0.02 2.0 1e8 -1 0 1.2 1.0 0.05 0.0
--- POINTS ---
ID Attachment X Y Z Mass Volume CdA Ca
(#) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)
1 Fixed 0 0 -50 0 0 0 0
{points}
--- LINES ---
ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs
(#) (name) (#) (#) (m) (-) (-)
{lines}
--- OPTIONS ---
9.81 g
--- END ---
"""


def test_a_branched_tree_with_a_free_end() -> None:
    """A buoy on an anchored line with a side line branching off at point 2 to a free end."""
    text = BASE.format(
        points="2 Free 0 0 -20 0 0 0 0\n3 Free 0 0 -5 50 0.5 0.4 1.0\n4 Free 5 0 -15 0 0 0 0",
        lines="1 chain 1 2 30 6 -\n2 chain 3 2 15 3 -\n3 chain 2 4 8 4 -",
    )
    case, notes = convert(text)
    system = tocabs.case.load_case_text(case)
    names = [c.name for c in system.cables]
    assert names == ["line1", "line2", "line3"]
    assert system.cables[0].origin == "tow_point"
    assert [(c.origin.cable, c.origin.arc_length) for c in system.cables[1:]] == [("line1", 30.0)] * 2
    assert system.bodies[0].name == "point3" and system.bodies[0].volume == 0.5
    assert system.ship.tow_point == (0.0, 0.0, 50.0)
    assert "-0.0" not in case  # MoorDyn's y and z turned to tocabs' axes: zeros stay 0.0
    assert any("EA = 1e8" in n for n in notes)
    chain = system.cable_types[0]  # MoorDyn's Ca and CaAx are the cable's added-mass coefficients
    assert (chain.normal_added_mass, chain.tangential_added_mass) == (1.0, 0.0)


@pytest.mark.parametrize(
    ("points", "lines", "says"),
    [
        ("2 Fixed 0 0 -5 0 0 0 0", "1 chain 1 2 30 6 -", "2 fixed or coupled points (1, 2)"),
        ("2 Body1 0 0 -5 0 0 0 0", "1 chain 1 2 30 6 -", "attachment 'Body1'"),
        ("2 Free 0 0 -5 0 1 0 0", "1 chain 1 2 30 6 -", "Volume 1.0 m^3 with no mass"),
        ("2 Free 0 0 -5 0 0 0 0", "1 rope 1 2 30 6 -", "unknown line type 'rope'"),
        ("2 Free 0 0 -5 0 0 0 0", "1 chain 1 2 30 2.5 -", "NumSegs '2.5'"),
        (
            "2 Free 0 0 -5 0 0 0 0\n3 Free 0 0 -5 0 0 0 0",
            "1 chain 1 2 30 6 -\n2 chain 2 3 5 2 -\n3 chain 3 2 5 2 -",
            "closes a loop",
        ),
        (
            "2 Free 0 0 -5 10 0 0 0\n3 Free 0 0 -5 0 0 0 0",
            "1 chain 1 2 30 6 -\n2 chain 2 3 5 2 -",
            "point 2 has mass or volume and joins lines",
        ),
    ],
)
def test_what_cannot_be_translated_is_listed(points: str, lines: str, says: str) -> None:
    with pytest.raises(MoorDynError, match="cannot translate") as info:
        convert(BASE.format(points=points, lines=lines), source="lines.txt")
    assert says in str(info.value)
    assert str(info.value).startswith("lines.txt: cannot translate: ")


def test_rods_and_bodies_are_refused_together() -> None:
    text = BASE.format(points="2 Free 0 0 -5 0 0 0 0", lines="1 chain 1 2 30 6 -").replace(
        "--- LINES ---", "--- RODS ---\nID RodType Attachment\n(#) (-) (-)\n1 pipe Free 0 0 0 0 0 0 1 -\n--- LINES ---"
    )
    with pytest.raises(MoorDynError, match="1 rods entry"):
        convert(text)
