"""The sampled outputs of a run in the result's numbering, filled chunk by chunk."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tocabs.core.rhs import Outputs, make_outputs


@dataclass
class Samples:
    """Outputs at ``times`` (K,) s in the result's link and node numbering (tocabs.results.dataset.Layout).

    out: tocabs.core.rhs.Outputs with K rows (NaN where not yet sampled; past ``done``, what a chunk sampled in
    place (:meth:`room`) left there, which is no output); commands (K, S): the latest controller command of each
    surface, rad (NaN: none). ``done`` rows are filled. slack: (L, 4) the
    per-link slack record of the run so far (tocabs.analysis.slack.link_record), None without
    tension-only links.
    """

    times: np.ndarray
    out: Outputs
    commands: np.ndarray
    done: int = 0
    slack: np.ndarray | None = None

    @classmethod
    def empty(cls, times: np.ndarray, n_links: int, n_rigid: int, n_surfaces: int) -> Samples:
        """Room for len(times) rows of a result with ``n_links`` links (slots)."""
        k = len(times)
        return cls(times, make_outputs(k, n_links, n_rigid, n_surfaces, np.nan), np.full((k, n_surfaces), np.nan))

    @classmethod
    def single(cls, time: float, out: Outputs) -> Samples:
        """One instant (e.g. a steady state) whose numbering is the run's own."""
        return cls(np.array([time]), out, np.full((1, out.defl.shape[1]), np.nan), 1)

    def room(self, rows: int) -> Outputs:
        """The ``rows`` rows after the filled ones (views), set to 0 as tocabs.core.rhs.make_outputs sets a chunk's
        outputs, for a chunk numbered as the samples (every slot, in order) to be sampled into in place, so that
        :meth:`store` (``in_place``) copies nothing."""
        views = Outputs(*(a[self.done : self.done + rows] for a in self.out))
        for a in views:
            a.fill(0.0)
        return views

    def in_order(self, link_slot: np.ndarray) -> bool:
        """Whether links in the slots link_slot (N,) fill every slot of the samples, in order: numbered as the
        samples are."""
        n = len(link_slot)
        return n == self.out.ten.shape[1] and np.array_equal(link_slot, np.arange(n))

    def store(
        self, chunk: Outputs, rows: int, link_slot: np.ndarray, commands: np.ndarray | None, in_place: bool = False
    ) -> None:
        """Append the first ``rows`` rows of ``chunk`` (the run's numbering, links in slots link_slot (N,));
        ``in_place``: ``chunk`` is :meth:`room`, whose rows are in place already.

        Nodes of unused slots sit at the tow point (node 0) and move with it (and take its seabed record:
        no contact).
        """
        i0, i1 = self.done, self.done + rows
        o = self.out
        if in_place:  # (rows that :meth:`room` gave the stepper: written there already)
            pass
        elif self.in_order(link_slot):  # plain copies
            for a, b in zip(o, chunk, strict=True):
                a[i0:i1] = b[:rows]
        else:
            node_slot = np.concatenate([[0], link_slot + 1])
            for full, part in ((o.pos, chunk.pos), (o.vel, chunk.vel), (o.bed, chunk.bed)):
                full[i0:i1] = part[:rows, :1]
                full[i0:i1, node_slot] = part[:rows]
            o.ten[i0:i1, link_slot] = chunk.ten[:rows]
            o.len[i0:i1, link_slot] = chunk.len[:rows]
            for name in ("tow", "body", "defl", "ship"):
                getattr(o, name)[i0:i1] = getattr(chunk, name)[:rows]
        if commands is not None:
            self.commands[i0:i1] = commands
        self.done = i1

    def rows(self, i0: int, i1: int) -> Samples:
        """Rows i0:i1 (views)."""
        filled = max(0, min(i1, self.done) - i0)
        return Samples(
            self.times[i0:i1], Outputs(*(a[i0:i1] for a in self.out)), self.commands[i0:i1], filled, self.slack
        )
