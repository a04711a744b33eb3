"""Contact on a curved bathymetry (docs/seabed.md): a chain at rest over a ridge given by a bathymetry
grid, held at the ridge's crest by the tow point and lying down its flank, frictionless.

The ridge is the parabola z_b = D + x^2 / (2 R) (R = 200 m, flat across y), sampled on grids of spacing h.
By hand (a chain on a frictionless surface): the free end lies where the arc from the crest is the chain's
length L; the tension at depth z is T = w (z_end - z), and the seabed pushes with w cos(b) + T k per
length (b the slope, k = (1 / R) cos(b)^3 the curvature). The tow point carries the top half-link (node 0
takes no contact), so the nodes' normal forces sum to the integral of that from s = l / 2 to L.

On a bilinear grid the seabed is planar within cells: a node's normal is its cell's, off the bisector of
the turn at a grid line by up to half the cell's turn h / (2 R); the tensions converge at first order in h
(measured at the crest: 2.6 % off at h = 2 m, 0.38 % at 0.5 m, 0.03-0.04 % at 0.125 m).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize

import tocabs
from _support.systems import RHO, G
from tocabs import Cable, CableType, Environment, InitialState, Section, Ship, System
from tocabs.model.seabed import Seabed

D, R, LENGTH, N, DIA, MPL = 100.0, 200.0, 60.0, 30, 0.1, 28.43
W = (MPL - RHO * math.pi * DIA**2 / 4) * G  # wet weight, N/m
EDGE = 62.0  # m: the grid covers the cable's reach from the tow point


def ridge(h: float) -> System:
    xs = np.arange(-EDGE, EDGE + h / 2, h)
    rows = tuple((float(x), y, D + x * x / (2 * R)) for x in xs for y in (-EDGE, EDGE))
    chain = CableType("chain", DIA, MPL, normal_drag=1.2, tangential_drag=0.5)
    return System(
        cables=(Cable("line", (Section("chain", LENGTH, N),)),),
        cable_types=(chain,),
        environment=Environment(water_depth=D + EDGE**2 / (2 * R) + 1.0, seabed=Seabed(bathymetry=rows)),
        ship=Ship(speed=0.0, tow_point=(0.0, 0.0, D - 1e-3)),
    )


def by_hand() -> tuple[float, float, float]:
    """(x of the free end, its depth, the sum of the normal forces from s = l / 2), continuum."""
    arc = lambda x: scipy.integrate.quad(lambda u: math.hypot(1.0, u / R), x, 0.0)[0]  # noqa: E731
    x_end = scipy.optimize.brentq(lambda x: arc(x) - LENGTH, -EDGE, 0.0, xtol=1e-12)
    z_end = D + x_end**2 / (2 * R)

    def normal(u: float) -> float:  # per unit x: (w cos b + T k) ds/dx
        stretch = math.hypot(1.0, u / R)  # ds/dx = 1 / cos(b)
        tension = W * (z_end - D - u * u / (2 * R))
        return (W / stretch + tension / R / stretch**3) * stretch

    x_half = scipy.optimize.brentq(lambda x: arc(x) - 0.5 * LENGTH / N, -EDGE, 0.0, xtol=1e-12)
    return x_end, z_end, scipy.integrate.quad(normal, x_end, x_half)[0]


def settled(h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Node positions, link tensions and normal forces after 300 s from a straight start (the drag damps the
    slide; the tensions are then constant to 1e-9)."""
    ds = tocabs.simulate(ridge(h), duration=300.0, output_interval=50.0, initial=InitialState.straight(N)).dataset
    return ds["node_position"].values[-1], ds["link_tension"].values[-1], ds["seabed_contact_force"].values[-1]


@functools.lru_cache
def crest_error(h: float) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    p, ten, fn = settled(h)
    mid = 0.5 * (p[1:, 2] + p[:-1, 2])
    z_end = by_hand()[1]
    return ten[0] / (W * (z_end - mid[0])) - 1.0, p, ten, fn


def test_chain_over_a_ridge_against_the_frictionless_chain() -> None:
    """h = 0.125 m: the free end within 2e-3 m of the continuum's (measured 2.2e-4 m along x, 0.74 mm in
    depth: the chain's sag into the seabed, 0.67 mm, and the grid's chords); the tensions w (z_end - z) at
    the links' midpoints within 1.5e-3 of the crest tension (measured 2.9e-4 at the crest, 5.9e-4 at most
    along the chain); the normal forces' sum within 5e-4 of the integral (measured 1.3e-4)."""
    x_end, z_end, normal = by_hand()
    _, p, ten, fn = crest_error(0.125)
    assert p[-1, 0] == pytest.approx(x_end, abs=2e-3)
    assert p[-1, 2] == pytest.approx(z_end, abs=2e-3)
    mid = 0.5 * (p[1:, 2] + p[:-1, 2])
    top = W * (z_end - D)
    assert np.abs(ten - W * (z_end - mid)).max() < 1.5e-3 * top
    assert fn.sum() == pytest.approx(normal, rel=5e-4)


def test_grid_spacing_convergence_is_first_order() -> None:
    """The crest tension's error falls at least 4-fold from h = 0.5 m to 0.125 m (measured about 10-fold:
    0.38 % to 0.03 %), each below L h / (2 R (z_end - D)): every node's normal tilted by at most h / (2 R)
    off the bisector, the whole chain's weight along it, against the crest tension."""
    coarse = abs(crest_error(0.5)[0])
    fine = abs(crest_error(0.125)[0])
    assert coarse / fine > 4.0
    rise = by_hand()[1] - D
    for h, error in ((0.5, coarse), (0.125, fine)):
        assert error < LENGTH * h / (2 * R * rise)
