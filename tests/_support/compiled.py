"""The compiled model of a System, for tests that drive the kernels directly."""

from __future__ import annotations

from tocabs import System
from tocabs.core.arrays import build_arrays
from tocabs.core.rhs import Arrays, Work, make_work
from tocabs.core.topology import Topology, build_topology


def compiled(system: System) -> tuple[Topology, Arrays, Work]:
    """Topology, model arrays and kernel work space of ``system``."""
    topo = build_topology(system)
    arrays = build_arrays(system, topo)
    return topo, arrays, make_work(topo.n_links, len(topo.row_idx), topo.n_rigid, len(arrays.srf))
