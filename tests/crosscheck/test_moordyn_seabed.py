"""tocabs against MoorDyn v2's seabed (REFERENCES V12's peer): a catenary mooring line with a grounded
part, the same kBot and cBot (tocabs per length kBot d, cBot d: its default law), steady and with the
fairlead heaving, frictionless and with the same seabed friction.

The case (tests/_support/moordyn_cases.py, MooringCase): V12's 600 m chain of wet weight 200 N/m from a
fairlead 100 m above a flat seabed to an anchor 568.88 m aft, Cn 1.2, Can 1, 50 links. The line has
the same EA = 1e9 N (36 mm of stretch at these tensions) and internal damping BA in both codes: MoorDyn's
segments and tocabs' tension-only links (docs/slack.md) carry no compression. Rigid links would: with
friction they carry up to 3.6 kN of compression around the touchdown (links 14-22) once a period, in the
short dip after each tension peak, where the rigid run then differs from MoorDyn by up to 22 kN (6 kN with
tension-only links). MoorDyn's anchor is a fixed point, tocabs' an elastic pin (4 mm). MoorDyn starts
from the tocabs steady state and settles with the fairlead held. Outputs every 0.05 s: the dip lasts
under 0.25 s, and sampling at 0.25 s missed it unequally in the two codes (the tension ranges of the
same rigid runs: MoorDyn +8.2 % at 0.25 s, -4.6 % at 0.05 s). The touchdown point is computed from
either code's nodes by the same rule (the first node below the seabed, interpolated back to zero
penetration along the link above it).

Where the codes differ: the lumping of drag and added mass (second order in the link length, as in
tests/crosscheck/test_moordyn.py), the elastic stretch, and the touchdown link, which cannot bend in
either code.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

moordyn = pytest.importorskip("moordyn")

import tocabs  # noqa: E402
from _support.moordyn_cases import (  # noqa: E402
    MooringCase,
    harmonic_fit,
    lift_point,
    mooring_system,
    run_mooring_moordyn,
    touchdown,
)

pytestmark = pytest.mark.moordyn

STEADY = MooringCase()
HEAVE = MooringCase(heave=(2.0, 12.0))
FRICTION = MooringCase(heave=(2.0, 12.0), friction=0.5)
DURATION, INTERVAL, SETTLE = 48.0, 0.05, 60.0
LIFT = 0.2  # m: the touchdown excursion is that of the point this high above the seabed


@functools.cache
def _runs(case: MooringCase) -> tuple[dict, dict]:
    """(tocabs, MoorDyn) records: time, force of the line on the fairlead in M (K, 3), nodes (K, N+1, 3)."""
    system = mooring_system(case, DURATION, INTERVAL)
    steady = tocabs.steady_state(system)
    result = tocabs.simulate(system, rtol=1e-8, atol=1e-8)
    assert result.ok, result.status
    ds = result.dataset
    a = {"time": ds.time.values, "force": ds["tow_force"].values, "nodes": ds["node_position"].values}
    b = run_mooring_moordyn(case, steady.dataset["node_position"].values[0], DURATION, INTERVAL, settle=SETTLE)
    assert b["status"] == "completed", b["status"]
    return a, b


def test_steady_mooring_agrees_with_moordyn() -> None:
    """With the fairlead held, after MoorDyn settles for 60 s: fairlead tension, its horizontal part and
    the touchdown arc length of both codes. Measured (MoorDyn - tocabs): tension -3.9e-4 relative
    (60.0 kN), H -8.3e-4 (40.0 kN), touchdown -7 mm (the same node in both: 227.9 m); held to 1e-3,
    2e-3 and 2 cm (V12's own touchdown lies within half a link of either)."""
    a, b = _runs(STEADY)
    link = STEADY.link_length
    ta, tb = np.linalg.norm(a["force"][-1]), np.linalg.norm(b["force"][-1])
    ha, hb = abs(a["force"][-1, 0]), abs(b["force"][-1, 0])
    tda = touchdown(a["nodes"][-1:], STEADY.depth, link)[0]
    tdb = touchdown(b["nodes"][-1:], STEADY.depth, link)[0]
    assert abs(tb - ta) < 1e-3 * ta
    assert abs(hb - ha) < 2e-3 * ha
    assert abs(tdb - tda) < 0.02


def test_heaving_fairlead_tension_range_and_touchdown_excursion_agree() -> None:
    """The fairlead heaving 2 m (sin wt - sin 2wt / 2) at 12 s for four periods from the steady state:
    the fairlead tension range and the touchdown's excursion over the last two periods within 5 %
    (issue 15). The touchdown itself jumps from node to node in both codes (its penetrations are
    below a millimetre: 48.0 m, four links, in both), so its excursion is measured at the point LIFT
    above the seabed (interpolated between nodes), which moves smoothly with it.
    Measured (MoorDyn against tocabs): tension range 98.10 against 96.27 kN (+1.9 %), its first and
    second harmonics +0.48 % and +0.47 % in amplitude and -0.05 and -0.03 deg in phase, the mean 63.89
    against 63.84 kN (+0.08 %); the excursion 44.40 against 44.26 m (+0.3 %). Held to 5 % (the issue's
    figure; the range is the extreme of short dips, where the codes differ by up to 8.8 kN, lumping at
    50 links: with rigid links, an earlier measurement, the 15 kN there fell to 3.2 kN at 100 links), 2 %
    and 1 % for the mean. (Rigid links, outputs every 0.25 s: range +1.2 %, harmonics within 1.5 % and
    1.7 deg.)"""
    a, b = _runs(HEAVE)
    link = HEAVE.link_length
    late = a["time"] >= DURATION - 2 * HEAVE.heave[1]
    ta, tb = np.linalg.norm(a["force"], axis=1)[late], np.linalg.norm(b["force"], axis=1)[late]
    da = lift_point(a["nodes"][late], HEAVE.depth, link, LIFT)
    db = lift_point(b["nodes"][late], HEAVE.depth, link, LIFT)
    assert np.ptp(tb) == pytest.approx(np.ptp(ta), rel=0.05)
    assert np.ptp(db) == pytest.approx(np.ptp(da), rel=0.05)
    assert tb.mean() == pytest.approx(ta.mean(), rel=0.01)
    fa, fb = (harmonic_fit(a["time"][late], x, HEAVE.heave[1]) for x in (ta, tb))
    np.testing.assert_allclose(fb[1:, 0], fa[1:, 0], rtol=0.02)


def test_heaving_fairlead_with_seabed_friction_agrees() -> None:
    """The heaving case with seabed friction mu = 0.5 in both codes. MoorDyn 2.7.2's law (FrictionCoefficient
    mu, FricDamp, StatDynFricScale 1: min(mu FricDamp |v|, mu f_n) against a grounded node's horizontal
    velocity, one coefficient every way) is tocabs' regularised law along the cable (mu f_n v / max(|v|,
    v_reg)) where FricDamp = f_n / v_reg, f_n the grounded nodes' weight w l (MooringCase.moordyn_friction;
    v_reg = 0.01 m/s, FricDamp 2.4e5 N s/m). MoorDyn's default FricDamp (200 N s/m against f_n = 2.4 kN
    here) saturates only above 12 m/s: a weak viscous drag, not Coulomb friction, so an earlier comparison
    at that default compared different laws.
    Measured (MoorDyn against tocabs; frictionless in brackets): the tension range 100.11 against 98.61 kN
    (+1.5 %; 98.10, 96.27), the first harmonic 23298 against 23160 N (+0.59 %; 23411, 23300: friction
    lowers it by 0.48 % and 0.60 %), the second 25865 against 25697 N (+0.66 %; 26029, 25908), the
    touchdown excursion 44.14 against 43.92 m (+0.5 %; 44.40, 44.26), up to 6.1 kN apart in the dips.
    Held: the range and the excursion to 5 % (issue 15), the harmonics to 2 % (as frictionless) and
    friction's relative change of the first harmonic to 2.5e-3 (measured 1.2e-3, a fifth of the change;
    the two laws, mu min(FricDamp |v|, f_n) and mu f_n min(|v| / v_reg, 1), differ where a node's normal
    force f_n is not the grounded weight w l: at the touchdown, partly lifted, and at landing nodes)."""
    a, b = _runs(FRICTION)
    a0, b0 = _runs(HEAVE)
    link = FRICTION.link_length

    def late(run: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        k = run["time"] >= DURATION - 2 * FRICTION.heave[1]
        ten = np.linalg.norm(run["force"], axis=1)[k]
        fit = harmonic_fit(run["time"][k], ten, FRICTION.heave[1])
        return ten, fit[1:, 0], lift_point(run["nodes"][k], FRICTION.depth, link, LIFT)

    (ta, ha, da), (tb, hb, db) = late(a), late(b)
    ha0, hb0 = late(a0)[1], late(b0)[1]
    assert np.ptp(tb) == pytest.approx(np.ptp(ta), rel=0.05)
    assert np.ptp(db) == pytest.approx(np.ptp(da), rel=0.05)
    np.testing.assert_allclose(hb, ha, rtol=0.02)
    assert hb[0] / hb0[0] == pytest.approx(ha[0] / ha0[0], abs=2.5e-3)
