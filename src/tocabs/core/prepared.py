"""One prepared problem: a system turned into the topology, arrays, drive and work its kernels take."""

from __future__ import annotations

from dataclasses import dataclass

from tocabs.core.arrays import Arrays, Drive, Work, build_arrays, make_drive, make_work
from tocabs.core.layout import StateLayout
from tocabs.core.topology import Topology, build_topology
from tocabs.model import System


@dataclass(frozen=True)
class Prepared:
    """A system ready for the kernels.

    topology: the numbered tree; arrays: the model (read-only); drive: the inputs that change during
    a run (actuator commands; extra tow-point motion and speed, zero unless a linearisation perturbs
    them); work: scratch of one right-hand side; layout: the state vector's layout (arrays.lay).
    steady: whether the arrays describe the steady frame (see :func:`prepare`).
    """

    system: System
    topology: Topology
    arrays: Arrays
    drive: Drive
    work: Work
    steady: bool = False

    @property
    def layout(self) -> StateLayout:
        return self.arrays.lay

    @property
    def n_surfaces(self) -> int:
        return self.arrays.srf.shape[0]


def prepare(system: System, *, steady: bool = False, arrays: Arrays | None = None) -> Prepared:
    """Build everything the kernels need for ``system``.

    steady: freeze the ship's speed and heading at their t = 0 values and remove the tow-point
    harmonics and the pay-out (lengths stay as the sections give them): the uniformly moving frame
    of the steady state and the linearisation. arrays: the (read-only) model arrays of an earlier
    prepare of an equal system in the same frame, reused instead of built again
    (tocabs.analysis.simulate.prepare_run); the topology, drive and work are new.
    """
    topo = build_topology(system)
    if arrays is None:
        arrays = build_arrays(system, topo, steady=steady)
    return Prepared(system, topo, arrays, make_drive(arrays.srf.shape[0]), make_work(arrays, len(topo.row_idx)), steady)
