"""Feed-mode pay-out: split or merge the tow-point link, and a fixed numbering of outputs for it.

When the tow-point link of the paid cable grows past max_length, a link of
max_length - min_length is split off below it along the same direction with the same rate, so
every node keeps its position and velocity and the new node gets the velocity of that point of the
straight link (the lumped momentum of a linearly varying velocity is unchanged). When it shrinks
below min_length it is merged with the link below: the merged link joins the same end nodes, and
its rate gives the lower node its old velocity less any part along the merged link that the pay-out
speed does not account for (zero when the two links are aligned).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from tocabs.analysis.status import SimulationError
from tocabs.core.layout import (
    StateLayout,
    body_rates,
    directions,
    quaternions,
    rates,
    state_layout,
    variable_lengths,
)
from tocabs.core.topology import Topology
from tocabs.model import Section, System
from tocabs.results.dataset import Layout


def remesh(
    system: System,
    topo: Topology,
    lay: StateLayout,
    y: np.ndarray,
    t: float,
    *,
    stretch: np.ndarray | None = None,
    stretch_rate: np.ndarray | None = None,
) -> tuple[System, np.ndarray]:
    """The system with its tow-point link split or merged, and the state ``y`` (layout ``lay``, its
    variable length included) mapped onto it, at time ``t``, up to its slack block (which
    tocabs.analysis.slack.carry adds). stretch, stretch_rate: (N,) chord minus length of each link and its
    rate (free or locked tension-only links, tocabs.core.slack; None: 0), so that a merge keeps the node."""
    po = system.payout
    assert po is not None
    ci = topo.cable_names.index(po.cable)
    cable = system.cables[ci]
    links = [(s.type, s.length / s.links) for s in cable.sections for _ in range(s.links)]
    j0 = int(topo.cable_links[ci][0])
    l0 = float(variable_lengths(y, lay)[0])
    u = directions(y, lay)
    w = rates(y, lay)
    if l0 > po.max_length:
        split = po.max_length - po.min_length
        links = [(links[0][0], l0 - split), (links[0][0], split), *links[1:]]
        u = np.insert(u, j0 + 1, u[j0], axis=0)
        w = np.insert(w, j0 + 1, w[j0], axis=0)
        new_l0 = l0 - split
    else:
        if len(links) < 2 or (len(links) == 2 and cable.body is not None):
            message = f"payout.rate: reel-in at t={t:g} s with no cable left to reel in (the cable is at its shortest)"
            raise SimulationError(message, t)
        l1 = links[1][1] + (0.0 if stretch is None else float(stretch[j0 + 1]))  # its chord
        p = l0 * u[j0] + l1 * u[j0 + 1]
        lm = float(np.linalg.norm(p))
        um = p / lm
        speed = float(po.rate(t))
        rel = speed * u[j0] + l0 * w[j0] + l1 * w[j0 + 1] - speed * um  # lower node's velocity to explain
        if stretch_rate is not None:
            rel = rel + stretch_rate[j0 + 1] * u[j0 + 1]
        wm = rel / lm
        wm = wm - (wm @ um) * um
        links = [(links[0][0], lm), *links[2:]]
        u = np.delete(u, j0 + 1, axis=0)
        w = np.delete(w, j0 + 1, axis=0)
        u[j0], w[j0] = um, wm
        new_l0 = lm
    at = ("cables", cable.name, "sections")
    sections = tuple(Section(kind, length, 1, (*at, i)) for i, (kind, length) in enumerate(links))
    cables = tuple(replace(c, sections=sections) if k == ci else c for k, c in enumerate(system.cables))
    new_lay = state_layout(len(u), lay.n_rigid, lay.n_variable)
    new_y = np.empty(new_lay.size)
    directions(new_y, new_lay)[:] = u
    rates(new_y, new_lay)[:] = w
    quaternions(new_y, new_lay)[:] = quaternions(y, lay)
    body_rates(new_y, new_lay)[:] = body_rates(y, lay)
    variable_lengths(new_y, new_lay)[:] = new_l0
    # validated but for the pay-out capacity: the case's check covered the whole schedule from t = 0 with
    # the cable as loaded, which the cable shortened by reel-in so far would fail (reel-ins it accepted
    # must complete; the runtime guard above stops one at the shortest cable)
    remeshed = replace(system, cables=cables, payout=None)
    object.__setattr__(remeshed, "payout", po)
    return remeshed, new_y


@dataclass(frozen=True)
class Slots:
    """Output numbering that survives link insertion: the paid cable gets ``capacity`` link slots,
    filled from its far end, so a slot keeps naming the same piece of cable; unused slots are NaN.

    cable_of_slot: (S,) cable index of each slot; base: (C,) first slot of each cable; width: (C,) slots.
    """

    cable_of_slot: np.ndarray
    base: np.ndarray
    width: np.ndarray

    @property
    def n_links(self) -> int:
        return len(self.cable_of_slot)

    @classmethod
    def for_run(cls, system: System, topo: Topology) -> Slots:
        width = np.array([len(c) for c in topo.cable_links], dtype=np.int64)
        po = system.payout
        if po is not None and po.mode == "feed":
            ci = topo.cable_names.index(po.cable)
            _, high = po.extremes(system.simulation.duration)
            width[ci] += math.ceil(max(high, 0.0) / (po.max_length - po.min_length)) + 1
        base = np.concatenate([[0], np.cumsum(width)[:-1]]).astype(np.int64)
        return cls(np.repeat(np.arange(len(width)), width), base, width)

    def link_slots(self, topo: Topology) -> np.ndarray:
        """(N,) slot of each link of ``topo``: the last link of each cable in its cable's last slot."""
        out = np.empty(topo.n_links, dtype=np.int64)
        for ci, idx in enumerate(topo.cable_links):
            out[idx] = self.base[ci] + self.width[ci] - len(idx) + np.arange(len(idx))
        return out

    def layout(self, topo: Topology) -> Layout:
        """The dataset's link and node numbering for a run that ended with topology ``topo``."""
        ls = self.link_slots(topo)
        node = np.concatenate([[0], ls + 1])
        up = np.arange(self.n_links, dtype=np.int64)  # slot s hangs from the lower node of slot s - 1
        arc = np.full(self.n_links, np.nan)
        arc[ls] = topo.link_arc
        for ci, idx in enumerate(topo.cable_links):
            up[self.base[ci]] = node[topo.up[idx[0]]]
        return Layout(
            up=up,
            link_cable=self.cable_of_slot,
            link_arc=arc,
            cable_links=tuple(np.arange(b, b + w) for b, w in zip(self.base, self.width, strict=True)),
            body_node=node[topo.body_node],
            body_rigid=topo.body_rigid,
            cable_names=topo.cable_names,
            body_names=topo.body_names,
        )
