"""Seabed-contact outputs of a result: per node the contact and friction forces, per cable the length
in contact and the touchdown point (docs/seabed.md, "Outputs").

A node is in contact where the seabed pushes on it (normal force > 0) and it is below the seabed
(a body's node is pushed through the body's lowest point). A link with both ends in
contact lies on the seabed over its whole length; one with one end in contact, over the part where
the straight link is below the seabed, from the penetrations p of its ends: p_in / (p_in - p_out)
of its length (all of it where the other end is below the seabed too, lifting off). The touchdown
point of a cable (its arc length from the cable's top and its position in M) is where its suspended
part meets the seabed: the first point in contact from the top, or, for a cable that starts on the
seabed (a chain from an anchor at the tow point up to a buoy), the end of its first grounded
stretch; NaN where the cable does not touch the seabed.
"""

from __future__ import annotations

import numpy as np

from tocabs.model import System

BED_NORMAL, BED_FRICTION, BED_PENETRATION, BED_FRICTION_Z = 0, 1, 3, 4  # columns of Outputs.bed (tocabs.core.rhs)


def cable_contact(bed: np.ndarray) -> np.ndarray:
    """Nodes (K, N+1) where the cable is in contact: pushed by the seabed and below it (a body's node
    may be pushed through the body's lowest point while the node itself is above the seabed)."""
    return (np.nan_to_num(bed[..., BED_NORMAL]) > 0.0) & (np.nan_to_num(bed[..., BED_PENETRATION]) > 0.0)


def link_contact_fraction(bed: np.ndarray, up: np.ndarray) -> np.ndarray:
    """Fraction (K, N) of each link's length lying on the seabed, from the sampled bed record (K, N+1, 5)
    and the upper node of each link up (N,); 0 for unused slots (NaN records)."""
    pen = np.nan_to_num(bed[..., BED_PENETRATION])
    on = cable_contact(bed)
    lower = np.arange(1, len(up) + 1)
    on_a, on_b = on[:, up], on[:, lower]
    p_a, p_b = pen[:, up], pen[:, lower]
    p_in = np.where(on_a, p_a, p_b)
    p_out = np.minimum(np.where(on_a, p_b, p_a), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        part = np.where(p_in > 0.0, p_in / (p_in - p_out), 1.0)
    return np.where(on_a & on_b, 1.0, np.where(on_a | on_b, part, 0.0))


def contact_variables(
    bed: np.ndarray, pos: np.ndarray, lengths: np.ndarray, up: np.ndarray, cable_links: tuple[np.ndarray, ...]
) -> dict[str, tuple]:
    """Dataset variables (name: (dims, values, units, long name)) of the seabed contact.

    bed (K, N+1, 5): Outputs.bed; pos (K, N+1, 3): node positions in M, m; lengths (K, N): link lengths,
    m (NaN: unused slot); up (N,): upper node of each link; cable_links: the links of each cable, top to
    bottom. Arc lengths are summed from the sampled link lengths (pay-out changes them).
    """
    k, nc = bed.shape[0], len(cable_links)
    frac = link_contact_fraction(bed, up)
    on_node = cable_contact(bed)
    contact_length = np.zeros((k, nc))
    arc = np.full((k, nc), np.nan)
    where = np.full((k, nc, 3), np.nan)
    for c, links in enumerate(cable_links):
        length = np.nan_to_num(lengths[:, links])
        f = frac[:, links]
        contact_length[:, c] = np.cumsum(f * length, axis=1)[:, -1]  # in order: a row sums alike in any chunk
        s, j = _touchdown(f, on_node[:, up[links]])
        top = np.cumsum(length, axis=1) - length  # arc length of each link's upper end
        rows = np.flatnonzero(np.isfinite(s))
        arc[rows, c] = top[rows, j[rows]] + s[rows] * length[rows, j[rows]]
        a, b = up[links[j[rows]]], links[j[rows]] + 1
        where[rows, c] = pos[rows, a] + s[rows, None] * (pos[rows, b] - pos[rows, a])
    return {
        "seabed_contact_force": (
            ("time", "node"), bed[..., BED_NORMAL], "N", "seabed contact force on the node (normal, pushing out)"
        ),
        "seabed_friction_force": (
            ("time", "node", "axis"),
            np.concatenate([bed[..., BED_FRICTION : BED_FRICTION + 2], bed[..., BED_FRICTION_Z :]], axis=2),
            "N",
            "seabed friction force on the node, components in M",
        ),
        "contact_length": (("time", "cable"), contact_length, "m", "length of the cable lying on the seabed"),
        "touchdown_arc": (
            ("time", "cable"), arc, "m", "arc length of the touchdown point from the cable's top (NaN: no contact)"
        ),
        "touchdown_position": (
            ("time", "cable", "axis"), where, "m", "touchdown point (first contact from the top) in M"
        ),
    }  # fmt: skip


def _touchdown(f: np.ndarray, upper_on: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The touchdown point of one cable as (position along its link 0..1 (K,), NaN: no contact; that
    link's index in the cable (K,)), from the links' contact fractions f (K, L), whether each link's
    upper node is in contact (K, L).

    A cable that does not start on the seabed touches down at the start of its first contact. One that
    starts on it (a moored buoy's chain from an anchor at the tow point) lifts off where its first
    grounded stretch ends: that is its touchdown (the cable's end where it lies wholly on the seabed).
    A link with only its upper node in contact is in contact over its upper part, otherwise over its
    lower part.
    """
    touching = f > 0.0
    from_top = touching & (upper_on | (f >= 1.0))  # the contact reaches the link's upper end
    s = np.full(f.shape[0], np.nan)
    j = np.zeros(f.shape[0], dtype=np.int64)
    starts = from_top[:, 0]
    first = np.argmax(touching, axis=1)
    down = ~starts & touching.any(axis=1)
    j[down] = first[down]
    fd = f[down, first[down]]
    s[down] = np.where(upper_on[down, first[down]], 0.0, 1.0 - fd)
    ends = ~touching | (f < 1.0)  # the first link the grounded stretch does not cover wholly
    lift = np.argmax(ends, axis=1)
    none = ~ends.any(axis=1)
    jl = np.where(none, f.shape[1] - 1, lift)
    j[starts] = jl[starts]
    fl = f[starts, jl[starts]]
    lifts_inside = touching[starts, jl[starts]] & from_top[starts, jl[starts]]
    s[starts] = np.where(none[starts], 1.0, np.where(lifts_inside, fl, 0.0))
    return s, j


def seabed_under_nodes(system: System, times: np.ndarray, pos: np.ndarray, heading: np.ndarray) -> dict[str, tuple]:
    """The dataset variable ``seabed_depth`` (time, node): z of the seabed below each node, m (the seabed's
    law at the node's horizontal position in R, as the contact sees it: the ship's track, the heading
    turning M); only where the seabed is shaped (a slope or a bathymetry grid), else no variable.

    times (K,) s; pos (K, N+1, 3): node positions in M, m (NaN: unused slot); heading (K,): of M, rad.
    """
    from tocabs.core.arrays import TRACK_DT, _track  # the kernels' own track (heavy imports: shaped seabeds only)
    from tocabs.core.vessel import track_at

    env = system.environment
    law = env.seabed
    if law is None or not law.shaped or env.water_depth is None:
        return {}
    track = _track(system.ship)
    origin = np.array([track_at(float(t), track, TRACK_DT) for t in times]).reshape(len(times), 2)
    c, s = np.cos(heading)[:, None], np.sin(heading)[:, None]
    x = origin[:, :1] + c * pos[..., 0] - s * pos[..., 1]
    y = origin[:, 1:] + s * pos[..., 0] + c * pos[..., 1]
    z = law.depth_at(np.nan_to_num(x), np.nan_to_num(y), env.water_depth) + (env.free_surface or 0.0)
    z = np.where(np.isnan(pos[..., 0]), np.nan, z)
    return {"seabed_depth": (("time", "node"), z, "m", "z of the seabed below the node (slope or bathymetry)")}
