"""Re-locking free tension-only links once a snap has died out (compiled; docs/slack.md).

Free links (tocabs.core.slack) are elastic springs whose axial period holds the steps. When the line is
taut again and its axial motion has settled on its quasi-static stretch, every free link is *locked*:
rigid again, its tension an unknown of the tension solve, so the steps return to those of the rigid
links. Nothing in the state jumps: the chord c = l + x and its rate x' stay state and carry on
continuously, and the chord follows the quasi-static stretch of the tension t that the solve gives it,

    x'' = -2 x' / tau - (x + p - t l / EA) / tau^2,

a critically damped lag of time constant tau behind e = x + p = t l / EA (p the stretch at the first
freeing: the natural length l - p is kept). The t-dependent term puts l / (EA tau^2) on the link's
diagonal of the tension matrix (the pattern and the O(N) solve are unchanged); the rest is a known
chord acceleration, as for a pay-out link. A locked link stores elastic energy as a spring would
(the work of its tension on the tracked chord is the change of EA e^2 / 2 l), but has no axial
resonance: its axial mode becomes this lag. tau is the line's slowest axial time scale,
sqrt(C M) with the largest compliance C = sum l / EA along a path from the tow point and the total
mass M (tocabs.analysis.slack.start). Locked links go free again, with their chord, rate and natural
length, at the next negative tension, as taut ones do.

The test (:func:`quiet`) locks when the axial oscillation about the quasi-static stretch has an amplitude
below a fraction tol of that stretch, in both phases of an oscillation:

- some tension-only links are free and every free one is taut (stretch and tension > 0);
- the inertia of the chord accelerations below each link, F_j = u_j . sum_b m_b A_b (A_b the sum of
  c'' u along the path to node b), is at most tol t_j: locking changes no tension by more than that;
- the kinetic energy of the chord rates, 0.5 sum_b m_b |V_b|^2 (V_b the sum of c' u along the path),
  is at most tol^2 times the line's elastic energy sum EA e^2 / 2 l.

For an oscillation of amplitude A about the stretch e of a mass on a spring the two are k A cos and
(k A sin)^2 / 2 k against tol k e and tol^2 k e^2 / 2: both hold only for A below about tol e.
"""

from __future__ import annotations

from numba import njit

from tocabs.core.compiling import inner
from tocabs.core.layout import LP_EA, RB_MASS, SL_FREE, SL_MODE, SL_PRESTRETCH, SL_SIZE, SL_STRETCH


@inner
def quiet(y, m, wk, tol):
    """Whether some tension-only links are free, all of them taut, and the axial motion has settled (module docstring),
    from the work arrays of the state y (the accepted step's last stage: tensions wk.t, chord rates wk.lrate
    and accelerations wk.lacc, directions wk.un, node masses wk.mass); its scratch: wk.rl_mass, rl_vel, rl_acc."""
    lay = m.lay
    n = lay.n_links
    e_el = 0.0
    n_free = 0
    for i in range(lay.n_slack):
        j = m.slack_idx[i]
        k = lay.slack + SL_SIZE * i
        if y[k + SL_MODE] != SL_FREE:
            continue
        e = y[k + SL_STRETCH] + y[k + SL_PRESTRETCH]
        if e <= 0.0 or wk.t[j] <= 0.0:
            return False
        e_el += 0.5 * m.link_props[j, LP_EA] * e * e / m.length[j]
        n_free += 1
    if n_free == 0:
        return False
    mass, vel, acc = wk.rl_mass, wk.rl_vel, wk.rl_acc
    mass[:] = wk.mass
    for r in range(m.rb_node.shape[0]):  # rigid bodies: their mass is not among the node masses
        mass[m.rb_node[r]] += m.rb_scal[r, RB_MASS]
    u = wk.un
    vel[0, :] = 0.0  # the root; the loop below sets every other node
    acc[0, :] = 0.0
    for j in range(n):  # root to leaves: the chord rates and accelerations summed along the path
        a, b = m.up[j], j + 1
        xr = wk.lrate[j] if wk.known[j] > 0.0 else 0.0
        xa = wk.lacc[j] if wk.known[j] > 0.0 else 0.0
        for c in range(3):
            vel[b, c] = vel[a, c] + xr * u[j, c]
            acc[b, c] = acc[a, c] + xa * u[j, c]
    e_ax = 0.0
    for b in range(1, n + 1):
        e_ax += 0.5 * mass[b] * (vel[b, 0] ** 2 + vel[b, 1] ** 2 + vel[b, 2] ** 2)
        for c in range(3):
            acc[b, c] *= mass[b]
    if e_ax > tol * tol * e_el:
        return False
    for j in range(n - 1, -1, -1):  # leaves to root: the inertia below each link
        b = j + 1
        if wk.known[j] > 0.0 and abs(u[j, 0] * acc[b, 0] + u[j, 1] * acc[b, 1] + u[j, 2] * acc[b, 2]) > tol * wk.t[j]:
            return False
        a = m.up[j]
        for c in range(3):
            acc[a, c] += acc[b, c]
    return True


@njit(cache=True, inline="always")
def locked_acceleration(x, rate, prestretch, tau):
    """The known part (m/s^2) of a locked link's chord acceleration (module docstring): the lag with t = 0."""
    return -(2.0 * rate + (x + prestretch) / tau) / tau


@njit(cache=True, inline="always")
def locked_compliance(length, ea, tau):
    """The locked link's term l / (EA tau^2) (1/kg) on the diagonal of the tension matrix."""
    return length / (ea * tau * tau)
