"""A sloped seabed and a bathymetry grid (docs/seabed.md): the local depth and normal of the contact,
friction in the seabed's tangent plane, and the steady state on them.

References: bilinear interpolation by hand; a chain lying across a slope of angle a sliding with the
acceleration g' (sin a - mu cos a) (g' = w / m, the wet weight per unit mass: no drag, no added mass)
where mu < tan a, creeping at v_reg tan a / mu where mu > tan a (the regularised law's viscous branch);
a grounded catenary on a slope, inextensible and frictionless, solved by hand (the catenary touching
down tangentially to the slope, the grounded part's tension changing by w per metre of depth).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize
from numba import njit

import tocabs
from _support.systems import RHO, G
from tocabs import Anchor, Cable, CableType, Environment, Seabed, Section, Ship, System
from tocabs.core.contact import bilinear, bilinear_inner, grid_cells
from tocabs.core.prepared import prepare

W, D = 200.0, 0.1  # wet weight N/m, chain diameter m
MASS = (W + RHO * G * math.pi * D**2 / 4) / G  # kg/m
DEPTH = 150.0  # m


def test_bilinear_interpolation_by_hand() -> None:
    """The kernel's interpolation and gradient against the hand formula at a point inside a cell of an
    uneven grid, at a grid node, and beyond the grid (the edge value, no gradient across the edge);
    the model's depth_at (used by the input checks) agrees."""
    xs, ys = np.array([0.0, 10.0, 30.0]), np.array([-5.0, 5.0])
    z = np.array([[100.0, 104.0], [110.0, 120.0], [90.0, 96.0]])
    # (20, 2.5): cell x 10..30 (tx = 0.5), y -5..5 (ty = 0.75)
    # z = 0.5 * 0.25 * 110 + 0.5 * 0.25 * 90 + 0.5 * 0.75 * 120 + 0.5 * 0.75 * 96 = 106.0
    # dz/dx = (0.25 * (90 - 110) + 0.75 * (96 - 120)) / 20 = -1.15; dz/dy = (0.5 * 10 + 0.5 * 6) / 10 = 0.8
    cells = grid_cells(xs, ys, z)
    assert bilinear(xs, ys, cells, 20.0, 2.5) == pytest.approx((106.0, -1.15, 0.8), abs=1e-12)
    assert bilinear(xs, ys, cells, 10.0, 5.0)[0] == pytest.approx(120.0, abs=1e-12)
    # beyond x = 30 at y = 0: the edge's value 0.5 * (90 + 96) = 93, no slope along x, dz/dy = 6 / 10
    assert bilinear(xs, ys, cells, 45.0, 0.0) == pytest.approx((93.0, 0.0, 0.6), abs=1e-12)
    rows = tuple((x, y, z[i, j]) for i, x in enumerate(xs) for j, y in enumerate(ys))
    law = Seabed(bathymetry=rows)
    assert law.depth_at(np.array([20.0, 45.0]), np.array([2.5, 0.0]), 200.0).tolist() == pytest.approx([106.0, 93.0])


def _by_hand(xs: np.ndarray, ys: np.ndarray, z: np.ndarray, x: float, y: float) -> tuple[float, float, float]:
    """(z, dz/dx, dz/dy) by the bilinear weights of the cell's four corners: the cell with xs[i] < x <=
    xs[i + 1] (the first at the low edge), the edge values beyond the grid and no gradient across it."""
    cx, cy = min(max(x, xs[0]), xs[-1]), min(max(y, ys[0]), ys[-1])
    i = next(k for k in range(len(xs) - 1) if cx <= xs[k + 1])
    j = next(k for k in range(len(ys) - 1) if cy <= ys[k + 1])
    hx, hy = xs[i + 1] - xs[i], ys[j + 1] - ys[j]
    tx, ty = (cx - xs[i]) / hx, (cy - ys[j]) / hy
    z00, z10, z01, z11 = z[i, j], z[i + 1, j], z[i, j + 1], z[i + 1, j + 1]
    zz = (1 - tx) * (1 - ty) * z00 + tx * (1 - ty) * z10 + (1 - tx) * ty * z01 + tx * ty * z11
    dx = ((1 - ty) * (z10 - z00) + ty * (z11 - z01)) / hx if cx == x else 0.0
    dy = ((1 - tx) * (z01 - z00) + tx * (z11 - z10)) / hy if cy == y else 0.0
    return zz, dx, dy


@njit
def _guessed(xs, ys, cells, x, y, i, j):
    z, dx, dy, _, _ = bilinear_inner(xs, ys, cells, x, y, i, j)
    return z, dx, dy


@pytest.mark.parametrize("even", [True, False])
def test_grid_cells_against_the_corner_weights(even: bool) -> None:
    """The kernel's bilinear patches (grid_cells: z = a + b dx + c dy + d dx dy in each cell) against the
    corner-weight formula by hand, on an even and an uneven grid of random depths, at random points inside,
    at the grid's nodes and on its lines, on its edges and beyond them (edge values, no gradient across), from
    every guess at the cell; and a prepared model's grid (the free surface's offset included) against the
    model's depth_at. Measured 2.8e-14 m in z and 1.8e-15 in the gradient (round-off of depths ~100 m), and
    2.8e-14 m against depth_at; held to 1e-12 (the round-off of a few operations on 100 m, with margin)."""
    rng = np.random.default_rng(15)
    xs = np.linspace(-40.0, 35.0, 6) if even else np.array([-40.0, -31.5, -10.0, 0.0, 2.5, 35.0])
    ys = np.linspace(-5.0, 50.0, 4) if even else np.array([-5.0, 5.0, 12.0, 50.0])
    z = 100.0 + rng.uniform(-10.0, 10.0, (6, 4))
    cells = grid_cells(xs, ys, z)
    inside = [(rng.uniform(-40.0, 35.0), rng.uniform(-5.0, 50.0)) for _ in range(200)]
    nodes = [(x, y) for x in xs for y in ys]
    lines = [(x, rng.uniform(-5.0, 50.0)) for x in xs] + [(rng.uniform(-40.0, 35.0), y) for y in ys]
    beyond = [(rng.uniform(-90.0, 85.0), rng.uniform(-60.0, 110.0)) for _ in range(200)]
    guesses = [(-1, -1), (0, 0), (4, 2), (2, 1), (9, -3)]
    worst = 0.0
    for x, y in inside + nodes + lines + beyond:
        want = _by_hand(xs, ys, z, x, y)
        for i, j in guesses:
            got = _guessed(xs, ys, cells, x, y, i, j)
            worst = max(worst, *(abs(a - b) for a, b in zip(got, want, strict=True)))
    assert worst < 1e-12
    rows = tuple((float(x), float(y), z[i, j]) for i, x in enumerate(xs) for j, y in enumerate(ys))
    env = Environment(water_depth=120.0, free_surface=-3.0, seabed=Seabed(bathymetry=rows))
    chain = CableType("chain", D, MASS)
    system = System(cables=(Cable("line", (Section("chain", 4.0, 2),)),), cable_types=(chain,), environment=env,
                    ship=Ship(tow_point=(0.0, 0.0, 50.0)))  # fmt: skip
    m = prepare(system).arrays
    px, py = rng.uniform(-60.0, 60.0, 50), rng.uniform(-20.0, 70.0, 50)
    kernel = [bilinear(m.sb_grid_x, m.sb_grid_y, m.sb_grid_c, x, y)[0] for x, y in zip(px, py, strict=True)]
    np.testing.assert_allclose(kernel, env.seabed.depth_at(px, py, 120.0) - 3.0, rtol=0, atol=1e-12)


def _across_slope(angle: float, mu: float, mu_axial: float, *, grid: bool = False) -> System:
    """50 m of chain (10 links, no drag, no added mass) laid straight along the contour of a slope
    descending towards +Y of R from a tow point on the seabed; grid: the same plane as a table."""
    chain = CableType("chain", D, MASS, normal_drag=0.0, tangential_drag=0.0, normal_added_mass=0.0)
    law = dict(friction_axial=mu_axial, friction_lateral=mu)
    if grid:
        g = np.linspace(-60.0, 60.0, 7)
        rows = tuple((x, y, DEPTH + math.tan(angle) * y) for x in g for y in g)
        env = Environment(water_depth=DEPTH + 60.0, seabed=Seabed(bathymetry=rows, **law))
    else:
        env = Environment(water_depth=DEPTH, seabed=Seabed(slope=angle, slope_direction=math.pi / 2, **law))
    return System(
        cables=(Cable("line", (Section("chain", 50.0, 10),)),),
        cable_types=(chain,),
        environment=env,
        ship=Ship(tow_point=(0.0, 0.0, DEPTH)),
    )


def _downslope_speed(ds, angle: float) -> np.ndarray:
    """Speed of the chain's free end down the slope (along (0, cos a, sin a) in R), from its positions."""
    p = ds["node_position"].values[:, -1]
    along = p[:, 1] * math.cos(angle) + p[:, 2] * math.sin(angle)
    return np.gradient(along, ds.time.values)


def test_chain_across_a_slope_slides_at_the_coulomb_acceleration() -> None:
    """mu = 0.1 < tan 10 deg: the free end (40 m from the pinned tow point, far from the bend that grows
    there) slides down the slope with g' (sin a - mu cos a) = 0.529 m/s^2 once faster than v_reg.
    The axial coefficient (0.5, above tan a) plays no part: the motion is across the cable.
    Measured: the fitted acceleration -1.0e-8 relative to the reference over 1 to 3 s (the positions
    are quadratic in time there: the error is the integrator's); held to 1e-6. The bend growing at the
    pinned end has pulled the free end 0.11 m along the contour by 3 s (held to 0.2 m)."""
    angle = math.radians(10.0)
    mu = 0.1
    result = tocabs.simulate(_across_slope(angle, mu, 0.5), duration=3.0, output_interval=0.05, start="straight")
    assert result.ok, result.status
    ds = result.dataset
    t = ds.time.values
    v = _downslope_speed(ds, angle)
    late = (t >= 1.0) & (t <= 2.95)
    accel = np.polyfit(t[late], v[late], 1)[0]
    expected = W / MASS * (math.sin(angle) - mu * math.cos(angle))
    assert accel == pytest.approx(expected, rel=1e-6)
    p = ds["node_position"].values[-1, -1]
    assert abs(p[0] + 50.0) < 0.2  # it slides across the slope
    assert p[2] == pytest.approx(DEPTH + math.tan(angle) * p[1], abs=2e-3)  # on the sloped seabed (sunk w / k)


def test_chain_across_a_slope_holds_within_the_creep_rate() -> None:
    """mu = 0.5 > tan 10 deg = 0.176: the regularised law holds the chain to a creep at
    v_reg tan a / mu = 3.53 mm/s (its viscous branch balancing the downslope weight w sin a with
    mu w cos a v / v_reg); measured 4.9e-5 relative from 1 to 4 s (the bend growing at the pinned end),
    held to 1e-4."""
    angle = math.radians(10.0)
    mu = 0.5
    result = tocabs.simulate(_across_slope(angle, mu, 0.05), duration=4.0, output_interval=0.1, start="straight")
    assert result.ok, result.status
    ds = result.dataset
    v = _downslope_speed(ds, angle)
    late = ds.time.values >= 1.0
    np.testing.assert_allclose(v[late], 0.01 * math.tan(angle) / mu, rtol=1e-4)


def test_a_tabulated_plane_slides_as_the_slope_does() -> None:
    """Self-consistency (not an independent reference): the slope written as a bathymetry grid (bilinear
    reproduces a plane exactly) gives the same run; measured 1.3e-13 m, held to 1e-9 m."""
    angle = math.radians(10.0)
    runs = [
        tocabs.simulate(_across_slope(angle, 0.1, 0.5, grid=g), duration=1.0, output_interval=0.1, start="straight")
        for g in (False, True)
    ]
    a, b = (r.dataset["node_position"].values for r in runs)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)


# ---------------------------------------------------------------- a grounded catenary on a gentle slope
SLOPE = math.radians(2.0)  # the seabed rises towards the fairlead: it descends towards -X (the anchor)
LENGTH, HEIGHT, REACH = 600.0, 100.0, 570.0  # m: line, fairlead height above the seabed below it, anchor aft


def _z_bed(x: float) -> float:
    return DEPTH - math.tan(SLOPE) * x


def sloped_mooring(n: int, *, grid: bool = False) -> System:
    chain = CableType("chain", D, MASS, normal_drag=1.2, tangential_drag=0.0)
    if grid:
        xs, ys = np.linspace(-700.0, 700.0, 8), np.array([-700.0, 700.0])
        rows = tuple((x, y, _z_bed(x)) for x in xs for y in ys)
        env = Environment(water_depth=_z_bed(-700.0), seabed=Seabed(bathymetry=rows))
    else:
        env = Environment(water_depth=DEPTH, seabed=Seabed(slope=SLOPE, slope_direction=math.pi))
    return System(
        cables=(Cable("line", (Section("chain", LENGTH, n),), body="anchor"),),
        cable_types=(chain,),
        anchors=(Anchor("anchor", (-REACH, 0.0, _z_bed(-REACH))),),
        environment=env,
        ship=Ship(tow_point=(0.0, 0.0, DEPTH - HEIGHT)),
    )


def sloped_catenary(reach: float, z_anchor: float, z_fairlead: float) -> dict[str, float]:
    """Hand solution: grounded length Lg up the slope from the anchor, then a catenary of a = H / w
    leaving the seabed tangentially (angle b above the horizontal: arc length s0 = a tan b from its
    vertex) and rising over Ls = L - Lg to the fairlead. Span a (asinh(s1 / a) - asinh(s0 / a)) and
    rise a (sqrt(1 + (s1 / a)^2) - sqrt(1 + (s0 / a)^2)), s1 = s0 + Ls, must close the geometry."""
    tb = math.tan(SLOPE)

    def miss(p: np.ndarray) -> list[float]:
        a, ls = p
        lg = LENGTH - ls
        s0, s1 = a * tb, a * tb + ls
        span = a * (math.asinh(s1 / a) - math.asinh(s0 / a))
        rise = a * (math.hypot(1.0, s1 / a) - math.hypot(1.0, s0 / a))
        return [lg * math.cos(SLOPE) + span - reach, (z_anchor - lg * math.sin(SLOPE)) - rise - z_fairlead]

    a, ls = scipy.optimize.fsolve(miss, [200.0, 220.0], xtol=1e-13)
    lg = LENGTH - ls
    s1 = a * tb + ls
    return {
        "H": W * a,
        "T": W * a * math.hypot(1.0, s1 / a),
        "anchor": W * a / math.cos(SLOPE) - W * lg * math.sin(SLOPE),
        "suspended": ls,
        "touchdown_x": -reach + lg * math.cos(SLOPE),
    }


def test_grounded_catenary_on_a_slope_against_the_hand_solution() -> None:
    """Steady state of 100 links (6 m) on a 2 deg slope rising towards the fairlead against the hand
    solution at the geometry the model's compliances leave (the end node's position, the pin stretched
    by the anchor pull / k; the sinking of w cos b / k along the normal, 0.67 mm, neglected). The
    steady start is the same hand shape (analysis/steady._sloped_catenary); Newton then finds the
    model's own equilibrium. Measured: H +11.3 N, fairlead tension +13.8 N (of 57 and 79 kN), the last
    link's tension +11.6 N against the hand tension at its mid-point (3 m up the slope from the
    anchor), touchdown_arc - Ls +1.97 m (0.33 link) and its x likewise: the link across the touchdown
    cannot bend, as in V12; held to 30 N and half a link. The grounded nodes (two links off the
    touchdown and the anchor) carry w l cos b on the seabed (measured 9.7e-7 relative, held to 3e-6)
    with no friction (frictionless law), and the grounded links' tension changes by w l sin b per link
    (measured 2.6e-11 relative, held to 1e-9: the frictionless slope carries the weight's component
    along it)."""
    n = 100
    link = LENGTH / n
    ds = tocabs.steady_state(sloped_mooring(n)).dataset
    end = ds["node_position"].values[0, -1]
    ref = sloped_catenary(-end[0], end[2], DEPTH - HEIGHT)
    tow = ds["tow_force"].values[0]
    assert -tow[0] == pytest.approx(ref["H"], abs=30.0)
    assert np.linalg.norm(tow) == pytest.approx(ref["T"], abs=30.0)
    last = ref["anchor"] + W * 0.5 * link * math.sin(SLOPE)
    assert ds["link_tension"].values[0, -1] == pytest.approx(last, abs=30.0)
    touchdown = ds["touchdown_arc"].values[0, 0]
    assert abs(touchdown - ref["suspended"]) <= 0.5 * link
    x_td = ds["touchdown_position"].values[0, 0, 0]
    assert abs(x_td - ref["touchdown_x"]) <= 0.5 * link
    first = math.ceil(touchdown / link)
    normal = ds["seabed_contact_force"].values[0, first + 2 : n - 2]
    np.testing.assert_allclose(normal, W * link * math.cos(SLOPE), rtol=3e-6)
    assert np.abs(ds["seabed_friction_force"].values[0]).max() == 0.0
    ten = ds["link_tension"].values[0, first + 2 : n - 2]
    np.testing.assert_allclose(np.diff(ten), -W * link * math.sin(SLOPE), rtol=1e-9)


def test_a_tabulated_slope_moors_as_the_slope_does() -> None:
    """Self-consistency (not an independent reference): the same mooring on the slope written as a
    bathymetry grid, 50 links; measured 4.5e-7 N (of 57 kN) and 2e-13 m, held to 1e-9 relative and
    1e-9 m."""
    a, b = (tocabs.steady_state(sloped_mooring(50, grid=g)).dataset for g in (False, True))
    np.testing.assert_allclose(a["tow_force"].values, b["tow_force"].values, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(a["node_position"].values, b["node_position"].values, atol=1e-9)


def test_a_towed_sphere_meets_a_rising_seabed_when_the_ship_has_carried_it_there() -> None:
    """A moving ship sees the sloped seabed pass beneath it (the nodes' R positions include the ship's
    track). A 1 m sphere of 2 t on 20 m of rope, towed at 0.5 m/s from 100 m depth towards a seabed
    rising at 20 deg (150 m deep below R's origin): in steady tow the sphere's centre is at (x_s, z_s)
    in M, so its lowest point along the normal touches when U t + x_s = (150 - z_s - r / cos a) / tan a.
    The first sample with a contact force is within one output interval (0.1 s) of that time (measured
    with 0.01 s samples: the first at 162.31 s, predicted 162.300 s); none before. With the seabed
    seen from a fixed point (no track) it would never touch."""
    angle, speed, r = math.radians(20.0), 0.5, 0.5
    rope = CableType("rope", 0.02, 0.5, normal_drag=1.2, tangential_drag=0.01)
    sphere = tocabs.PointBody("sphere", 2000.0, shape="sphere", diameter=2 * r, drag_area=0.8)
    system = System(
        cables=(Cable("tow", (Section("rope", 20.0, 4),), body="sphere"),),
        cable_types=(rope,),
        bodies=(sphere,),
        environment=Environment(water_depth=DEPTH, seabed=Seabed(slope=angle, slope_direction=math.pi)),
        ship=Ship(speed=speed, tow_point=(0.0, 0.0, 100.0)),
    )
    steady = tocabs.steady_state(system).dataset["node_position"].values[0, -1]
    hit = ((DEPTH - steady[2] - r / math.cos(angle)) / math.tan(angle) - steady[0]) / speed
    result = tocabs.simulate(system, duration=math.ceil(hit) + 1.0, output_interval=0.1)
    assert result.ok, result.status
    ds = result.dataset
    touching = ds.time.values[ds["seabed_contact_force"].values[:, -1] > 0.0]
    assert touching.size > 0
    assert touching[0] == pytest.approx(hit, abs=0.1)
    assert (ds["seabed_contact_force"].values[ds.time.values < hit - 0.1] == 0.0).all()
