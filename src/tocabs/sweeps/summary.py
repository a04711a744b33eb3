"""Scalar summaries of a tow: tension at the tow point, depth and layback of bodies and cable ends.

One function computes them from sampled arrays, so a sweep's steady points (from the solver's arrays),
its dynamic points and the command line's summary lines (from result datasets) give the same numbers.
Layback: the horizontal distance aft of the tow point along the ship's track (x of M), tow point x minus
the point's x; depth: z in M (positive down).
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr

from tocabs.core.layout import RB_OUT_POS
from tocabs.core.topology import Topology

# name -> (dimension beyond the sweep's, unit, long name)
QUANTITIES: dict[str, tuple[tuple[str, ...], str, str]] = {
    "tow_tension": ((), "N", "tension at the tow point (winch)"),
    "max_tension": ((), "N", "largest link tension"),
    "body_depth": (("body",), "m", "body depth (mass centre, positive down)"),
    "body_layback": (("body",), "m", "body layback: horizontal distance aft of the tow point along the track"),
    "cable_tension": (("cable",), "N", "tension of each cable's top link"),
    "cable_end_depth": (("cable",), "m", "depth of each cable's lower end"),
    "cable_end_layback": (("cable",), "m", "layback of each cable's lower end"),
}
DYNAMIC = ("tow_tension", "max_tension", "body_depth", "body_layback")  # fixed places even during feed pay-out


def quantities(
    pos: np.ndarray,
    ten: np.ndarray,
    tow: np.ndarray,
    body_pos: np.ndarray,
    cable_top: np.ndarray,
    cable_end: np.ndarray,
) -> dict[str, np.ndarray]:
    """The QUANTITIES at K instants.

    pos (K, N+1, 3) node positions in M (node 0 the tow point), m; ten (K, N) link tensions, N; tow
    (K, 3) force on the tow point in M, N; body_pos (K, B, 3) body mass centres in M, m; cable_top (C,)
    index of each cable's top link; cable_end (C,) node index of each cable's lower end.
    Returns name -> (K,), (K, B) or (K, C) arrays.
    """
    tow_x = pos[:, :1, 0]
    with warnings.catch_warnings():  # unused feed-mode slots are NaN; a sample may have no links at all
        warnings.simplefilter("ignore", RuntimeWarning)
        biggest = np.nanmax(ten, axis=1) if ten.shape[1] else np.full(len(ten), np.nan)
    return {
        "tow_tension": np.linalg.norm(tow, axis=1),
        "max_tension": biggest,
        "body_depth": body_pos[:, :, 2],
        "body_layback": tow_x - body_pos[:, :, 0],
        "cable_tension": ten[:, cable_top],
        "cable_end_depth": pos[:, cable_end, 2],
        "cable_end_layback": tow_x - pos[:, cable_end, 0],
    }


def topology_ends(topo: Topology) -> tuple[np.ndarray, np.ndarray]:
    """(cable_top, cable_end) of a topology: top link of each cable, node at its lower end."""
    top = np.array([links[0] for links in topo.cable_links], dtype=np.int64)
    end = np.array([links[-1] + 1 for links in topo.cable_links], dtype=np.int64)
    return top, end


def body_positions(pos: np.ndarray, body: np.ndarray, topo: Topology) -> np.ndarray:
    """(K, B, 3) body mass centres from node positions (point bodies) and rigid-body records (K, R, 15)
    (as tocabs.results.dataset.make_dataset places them)."""
    out = pos[:, topo.body_node, :].copy()
    rigid = topo.body_rigid >= 0
    out[:, rigid, :] = body[:, topo.body_rigid[rigid], RB_OUT_POS : RB_OUT_POS + 3]
    return out


def dataset_quantities(ds: xr.Dataset) -> dict[str, np.ndarray]:
    """The QUANTITIES of every sample of a result dataset (tocabs.simulate or tocabs.steady_state)."""
    cable_of_link = ds["link_cable"].values
    top, end = [], []
    for name in ds["cable"].values:
        links = np.flatnonzero(cable_of_link == name)
        top.append(links[0])
        end.append(links[-1] + 1)
    return quantities(
        ds["node_position"].values,
        ds["link_tension"].values,
        ds["tow_force"].values,
        ds["body_position"].values,
        np.array(top, dtype=np.int64),
        np.array(end, dtype=np.int64),
    )


def describe_last(ds: xr.Dataset) -> str:
    """ "fish at depth 30.71 m, layback 86.08 m" for each body at the last sample of a result."""
    q = dataset_quantities(ds)
    return "; ".join(
        f"{b} at depth {q['body_depth'][-1, k]:.4g} m, layback {q['body_layback'][-1, k]:.4g} m"
        for k, b in enumerate(ds["body"].values)
    )
