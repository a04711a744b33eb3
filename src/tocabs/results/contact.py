"""Seabed-contact outputs of a result: per node the contact and friction forces, per cable the length
in contact and the touchdown point (docs/seabed.md, "Outputs").

A node is in contact where the seabed pushes on it (normal force > 0). A link with both ends in
contact lies on the seabed over its whole length; one with one end in contact, over the part where
the straight link is below the seabed, from the penetrations p of its ends: p_in / (p_in - p_out)
of its length (all of it where the other end is below the seabed too, lifting off). The touchdown
point of a cable is the first point in contact from the cable's top (its arc length from there and
its position in M); NaN where the cable does not touch the seabed.
"""

from __future__ import annotations

import numpy as np

BED_NORMAL, BED_FRICTION, BED_PENETRATION = 0, 1, 3  # columns of Outputs.bed (tocabs.core.rhs)


def link_contact_fraction(bed: np.ndarray, up: np.ndarray) -> np.ndarray:
    """Fraction (K, N) of each link's length lying on the seabed, from the sampled bed record (K, N+1, 4)
    and the upper node of each link up (N,); 0 for unused slots (NaN records)."""
    force = np.nan_to_num(bed[..., BED_NORMAL])
    pen = np.nan_to_num(bed[..., BED_PENETRATION])
    lower = np.arange(1, len(up) + 1)
    on_a, on_b = force[:, up] > 0.0, force[:, lower] > 0.0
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

    bed (K, N+1, 4): Outputs.bed; pos (K, N+1, 3): node positions in M, m; lengths (K, N): link lengths,
    m (NaN: unused slot); up (N,): upper node of each link; cable_links: the links of each cable, top to
    bottom. Arc lengths are summed from the sampled link lengths (pay-out changes them).
    """
    k, nc = bed.shape[0], len(cable_links)
    frac = link_contact_fraction(bed, up)
    on_node = np.nan_to_num(bed[..., BED_NORMAL]) > 0.0
    contact_length = np.zeros((k, nc))
    arc = np.full((k, nc), np.nan)
    where = np.full((k, nc, 3), np.nan)
    for c, links in enumerate(cable_links):
        length = np.nan_to_num(lengths[:, links])
        top = np.cumsum(length, axis=1) - length  # arc length of each link's upper end
        f = frac[:, links]
        contact_length[:, c] = (f * length).sum(axis=1)
        touching = f > 0.0
        rows = np.flatnonzero(touching.any(axis=1))
        first = np.argmax(touching[rows], axis=1)
        j = links[first]
        a, b = up[j], j + 1
        # from the upper end: 0 where the upper node is in contact, else the free part (1 - fraction)
        s = np.where(on_node[rows, a], 0.0, 1.0 - frac[rows, j])
        lj = length[rows, first]
        arc[rows, c] = top[rows, first] + s * lj
        where[rows, c] = pos[rows, a] + s[:, None] * (pos[rows, b] - pos[rows, a])
    return {
        "seabed_contact_force": (
            ("time", "node"), bed[..., BED_NORMAL], "N", "seabed contact force on the node (normal, pushing up)"
        ),
        "seabed_friction_force": (
            ("time", "node", "axis"),
            np.concatenate([bed[..., BED_FRICTION : BED_FRICTION + 2], np.zeros_like(bed[..., :1])], axis=2),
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
