"""REFERENCES V12: a catenary with a grounded part (inextensible, frictionless seabed) between a
fairlead (the tow point) and an anchor on the seabed, from the steady solver and from a run.

The model's own compliances are part of its solution and are measured, not neglected: the anchor's
elastic pin stretches by H / k and the grounded part sinks w / k_seabed (docs/seabed.md). The
reference is V12 for the geometry they leave (the end node's horizontal distance from the fairlead,
the fairlead's height above the grounded part); what remains is the discretisation error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize

import tocabs
from _support.systems import RHO, G
from tocabs import Anchor, Cable, CableType, Environment, InitialState, Section, Ship, System

W, H_V12, HEIGHT, LENGTH = 200.0, 40e3, 100.0, 600.0  # N/m, N, m, m (REFERENCES V12)
SPAN_V12, SUSPENDED_V12, GROUNDED_V12, REACH_V12 = 192.4847, 223.6068, 376.3932, 568.8779  # m
D, DEPTH = 0.1, 150.0  # chain diameter, water depth, m


def mooring(n: int) -> System:
    """V12: 600 m of chain of wet weight 200 N/m, fairlead 100 m above the seabed, anchor 568.8779 m aft."""
    mass = (W + RHO * G * math.pi * D**2 / 4) / G
    chain = CableType("chain", D, mass, normal_drag=1.2, tangential_drag=0.0)
    return System(
        cables=(Cable("line", (Section("chain", LENGTH, n),), body="anchor"),),
        cable_types=(chain,),
        anchors=(Anchor("anchor", (-REACH_V12, 0.0, DEPTH)),),
        environment=Environment(water_depth=DEPTH),
        ship=Ship(tow_point=(0.0, 0.0, DEPTH - HEIGHT)),
    )


def grounded_catenary(reach: float, height: float) -> tuple[float, float, float]:
    """V12 closed forms: (H, suspended length, horizontal span) of the line whose fairlead is
    ``height`` above and ``reach`` across from its anchor (a = H / w, Ls = sqrt(h (h + 2 a)),
    span a asinh(Ls / a), reach = L - Ls + span)."""

    def miss(a: float) -> float:
        ls = math.sqrt(height * (height + 2 * a))
        return LENGTH - ls + a * math.asinh(ls / a) - reach

    a = scipy.optimize.brentq(miss, 1.0, 1e4, xtol=1e-13)
    ls = math.sqrt(height * (height + 2 * a))
    return a * W, ls, a * math.asinh(ls / a)


def test_the_closed_forms_are_v12() -> None:
    """REFERENCES V12's figures from its own relations (at H = 40 kN: Ls, span, grounded, reach)."""
    a = H_V12 / W
    ls = math.sqrt(HEIGHT * (HEIGHT + 2 * a))
    span = a * math.asinh(ls / a)
    assert (ls, span, LENGTH - ls, LENGTH - ls + span) == pytest.approx(
        (SUSPENDED_V12, SPAN_V12, GROUNDED_V12, REACH_V12), abs=1e-4
    )
    h, ls2, _ = grounded_catenary(REACH_V12, HEIGHT)
    assert h == pytest.approx(H_V12, rel=3e-6)  # the reach is given to 0.1 mm
    assert math.degrees(math.atan2(W * ls2, h)) == pytest.approx(48.1897, abs=1e-4)


def _solution(ds) -> dict[str, float]:
    """Fairlead force, grounded geometry and the model's compliances from a one-instant dataset."""
    tow = ds["tow_force"].values[-1]
    pos = ds["node_position"].values[-1]
    n = pos.shape[0] - 1
    link = LENGTH / n
    grounded = pos[:, 2] > DEPTH  # nodes pressed into the seabed
    first = int(np.argmax(grounded))  # the touchdown node
    return {
        "H": -tow[0],
        "T": float(np.linalg.norm(tow)),
        "reach": -pos[-1, 0],
        "sink": float(np.median(pos[grounded, 2]) - DEPTH),
        "touchdown_arc": first * link,
        "touchdown_x": -pos[first, 0],
        "link": link,
    }


def test_steady_grounded_catenary_converges_to_v12() -> None:
    """Steady state for N = 25, 50, 100, 200 links against V12.

    Compliances (docs/seabed.md): the pin stretches by H / k (4.0 mm, to 1e-3 of it) and the
    grounded part sinks w / (kBot d) = 0.667 mm (measured within 0.2 %: the last nodes share the
    pin's pull). Discretisation: the link across the touchdown cannot bend, so the error depends on
    where the touchdown falls within a link and converges at first order, not monotonically:
    measured H - H_V12(reach, h + sink) = -31, +4.8, -6.7, +2.9 N and fairlead tension errors
    -19, +10, -6.6, +3.6 N, N |error| <= 780 N; held to 2000 N / N (0.2 % at N = 25). The touchdown
    node lies within one link of V12's touchdown (arc length and horizontal distance), and the
    errors' fitted order over N = 25..200 is at least 0.7 (measured 1.1).

    Contact outputs (docs/seabed.md): the touchdown point (interpolated within the link across it to
    zero penetration) lies within half a link of V12's: measured touchdown_arc - Ls = -7.58, +4.35,
    -1.59, +0.049 m (0.32, 0.36, 0.27, 0.016 links), its horizontal distance from the fairlead
    likewise, its depth on the seabed surface; contact_length is V12's grounded length L - Ls by the
    same figures (one grounded stretch: it adds up to L with touchdown_arc). The grounded nodes away
    from the touchdown and the anchor (two links off) carry their lumped wet weight w l on the seabed
    (measured within 1.0e-5 relative, the tension's vertical part decaying past the touchdown: held to
    3e-5).
    """
    errors = []
    ns = (25, 50, 100, 200)
    for n in ns:
        ds = tocabs.steady_state(mooring(n)).dataset
        s = _solution(ds)
        assert REACH_V12 - s["reach"] == pytest.approx(s["H"] / 1e7, rel=1e-3)
        assert s["sink"] == pytest.approx(W / (3e6 * D), rel=2e-3)
        h_ref, ls_ref, span_ref = grounded_catenary(s["reach"], HEIGHT + s["sink"])
        dh = s["H"] - h_ref
        dt = s["T"] - (h_ref + W * (HEIGHT + s["sink"]))
        assert abs(dh) <= 2000.0 / n and abs(dt) <= 2000.0 / n, (n, dh, dt)
        assert abs(s["touchdown_arc"] - ls_ref) <= s["link"]
        assert abs(s["touchdown_x"] - span_ref) <= s["link"]
        touchdown = ds["touchdown_arc"].values[0, 0]
        assert abs(touchdown - ls_ref) <= 0.5 * s["link"], (n, touchdown - ls_ref)
        assert ds["contact_length"].values[0, 0] == pytest.approx(LENGTH - touchdown, abs=1e-9)
        x, _, z = ds["touchdown_position"].values[0, 0]
        assert abs(-x - span_ref) <= 0.5 * s["link"] and z == pytest.approx(DEPTH, abs=1e-9)
        first = math.ceil(touchdown / s["link"])  # first node beyond the touchdown
        weight = ds["seabed_contact_force"].values[0, first + 2 : n - 2]
        np.testing.assert_allclose(weight, W * s["link"], rtol=3e-5)
        errors.append(abs(dh))
    order = -np.polyfit(np.log(ns), np.log(errors), 1)[0]
    assert order >= 0.7, (errors, order)


@pytest.mark.slow
def test_run_settles_on_the_steady_grounded_catenary() -> None:
    """A run of N = 50 links from a perturbed start (the continuum V12 shape with its grounded part
    5 mm deep, the pin stretched off the anchor) for 150 s settles on the steady solution: what is
    left is the still-water drag's slowly decaying swing, measured |H - H_steady| <= 23 N and node
    positions within 3.1 mm over the last 50 s; held to 60 N (0.15 %, within the N = 50 bound of
    the steady test's 2000 N / N against V12) and 8 mm.
    """
    n = 50
    system = mooring(n)
    steady = tocabs.steady_state(system).dataset
    s = (np.arange(n) + 0.5) * LENGTH / n
    a = H_V12 / W
    slope = np.arctan(np.maximum(SUSPENDED_V12 - s, 0.0) / a)
    dirs = np.stack([-np.cos(slope), 0 * slope, np.sin(slope)], axis=1)
    k = int(np.argmax(SUSPENDED_V12 - s <= 0))  # tilt the first grounded link: 5 mm into the seabed
    dz = (HEIGHT - (LENGTH / n) * dirs[:, 2].sum() + 0.005) / (LENGTH / n)
    dirs[k] = [-math.sqrt(1 - dz**2), 0.0, dz]
    start = InitialState(dirs, np.zeros((n, 3)))
    result = tocabs.simulate(system, duration=150.0, output_interval=7.5, initial=start, rtol=1e-7, atol=1e-7)
    assert result.ok, result.status
    ds = result.dataset
    late = ds.time.values >= 100.0
    h = -ds["tow_force"].values[late, 0]
    assert np.abs(h + steady["tow_force"].values[0, 0]).max() <= 60.0
    assert np.abs(ds["node_position"].values[late] - steady["node_position"].values[0]).max() <= 8e-3
