"""The cable tree as flat arrays, built once per run from a :class:`tocabs.model.System`.

Numbering: node 0 is the tow point; link j joins its upper node ``up[j]`` to its lower node j + 1.
Links are numbered cable by cable in tree order (a branch after the cable it starts on), top to
bottom within a cable, so every link's parent link has a smaller index.

The tension matrix K = G M^-1 G^T (paper Eqs. 24-26) couples link j with the link above its upper
node and with the other links leaving that node (the branch-point clique). Eliminating the links from
the highest index down creates no fill outside those cliques; the symbolic pattern is computed here,
the numbers in :mod:`tocabs.core.tension`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tocabs.core.floating import shape_columns
from tocabs.core.layout import BP_SIZE
from tocabs.model import BranchPoint, RigidBody, System
from tocabs.model.system import NODE_TOLERANCE

LINK_PROPS = ("diameter", "mass_per_length", "normal_drag", "tangential_drag", "lift_coefficient", "area",
              "axial_stiffness", "axial_damping", "normal_added_mass", "tangential_added_mass")  # fmt: skip
BODY_PROPS = ("mass", "volume", "drag_area", "added_mass_coefficient")  # then the shape (tocabs.core.floating)


@dataclass(frozen=True)
class Topology:
    """Flat description of the tree. Shapes: N links, N + 1 nodes, B bodies."""

    up: np.ndarray  # (N,) int64, upper node of each link
    length: np.ndarray  # (N,) link lengths, m
    link_props: np.ndarray  # (N, 10) float64, columns LINK_PROPS (area = pi d^2 / 4, EA 0 for rigid links)
    link_cable: np.ndarray  # (N,) int64, index of the link's cable
    link_arc: np.ndarray  # (N,) arc length of the link's lower end from its cable's start, m
    child_ptr: np.ndarray  # (N + 2,) CSR row pointers over nodes
    child_idx: np.ndarray  # links leaving each node
    node_body: np.ndarray  # (N + 1,) int64, point-body index (into body_props) at each node or -1
    body_props: np.ndarray  # (P, BP_SIZE) float64, columns BODY_PROPS then the shape's, point bodies
    body_node: np.ndarray  # (B,) int64, node carrying each body (system order)
    body_rigid: np.ndarray  # (B,) int64, index among the rigid bodies, or -1 for a point body
    rb_node: np.ndarray  # (R,) int64, node each rigid body hangs from
    rb_pos: np.ndarray  # (R, 6) int64: positions of (c0,j), (c1,j), (c2,j), (c1,c0), (c2,c0), (c2,c1)
    row_ptr: np.ndarray  # (N + 3R + 1,) lower-pattern rows of the tension matrix
    row_idx: np.ndarray  # column indices (< row), sorted
    pos_parent: np.ndarray  # (N,) position of the parent-link entry in row j, or -1
    sib: np.ndarray  # (S, 3) int64: link j, sibling s < j, position of (j, s) in row j
    upd_ptr: np.ndarray  # (N + 3R + 1,) elimination updates per unknown
    upd: np.ndarray  # (U, 3) int64: position of p and of q in row j, position of (p, q) in row p
    cable_names: tuple[str, ...]
    body_names: tuple[str, ...]
    cable_links: tuple[np.ndarray, ...]  # link indices of each cable, top to bottom

    @property
    def n_links(self) -> int:
        return len(self.up)

    @property
    def n_nodes(self) -> int:
        return len(self.up) + 1

    @property
    def n_rigid(self) -> int:
        return len(self.rb_node)

    @property
    def n_unknowns(self) -> int:
        """Tensions plus three joint-force components per rigid body."""
        return len(self.up) + 3 * len(self.rb_node)


def build_topology(system: System) -> Topology:
    """Number nodes and links of ``system`` and precompute the tension-solve pattern."""
    up: list[int] = []
    length: list[float] = []
    props: list[list[float]] = []
    link_cable: list[int] = []
    link_arc: list[float] = []
    cable_nodes: dict[str, list[tuple[float, int]]] = {}
    cable_links: list[np.ndarray] = []
    body_index = {b.name: i for i, b in enumerate(system.bodies)}
    body_node = np.full(len(system.bodies), -1, dtype=np.int64)
    for ci, cable in enumerate(system.cables):
        if isinstance(cable.origin, BranchPoint):
            node = _node_at(cable_nodes[cable.origin.cable], cable.origin.arc_length)
        else:
            node = 0
        nodes = [(0.0, node)]
        first = len(up)
        arc = 0.0
        for section in cable.sections:
            ct = system.cable_type(section.type)
            link_len = section.length / section.links
            row = [
                ct.diameter,
                ct.mass_per_length,
                ct.normal_drag,
                ct.tangential_drag,
                ct.lift_coefficient,
                np.pi * ct.diameter**2 / 4.0,
                ct.axial_stiffness or 0.0,
                ct.axial_damping,
                ct.normal_added_mass,
                ct.tangential_added_mass,
            ]
            for _ in range(section.links):
                up.append(node)
                length.append(link_len)
                props.append(row)
                link_cable.append(ci)
                arc += link_len
                link_arc.append(arc)
                node = len(up)  # lower node of the link just added
                nodes.append((arc, node))
        cable_nodes[cable.name] = nodes
        cable_links.append(np.arange(first, len(up), dtype=np.int64))
        if cable.body in body_index:  # (an anchor is no body: tocabs.core.arrays.anchor_arrays)
            body_node[body_index[cable.body]] = node
    n = len(up)
    up_a = np.asarray(up, dtype=np.int64)
    node_body = np.full(n + 1, -1, dtype=np.int64)
    body_rigid = np.full(len(system.bodies), -1, dtype=np.int64)
    point_bodies = []
    rb_node = []
    for b, body in enumerate(system.bodies):
        if isinstance(body, RigidBody):
            body_rigid[b] = len(rb_node)
            rb_node.append(body_node[b])
        else:
            node_body[body_node[b]] = len(point_bodies)
            point_bodies.append(body)
    rb_node_a = np.asarray(rb_node, dtype=np.int64)
    children: list[list[int]] = [[] for _ in range(n + 1)]
    for j, a in enumerate(up):
        children[a].append(j)
    child_ptr = np.zeros(n + 2, dtype=np.int64)
    child_ptr[1:] = np.cumsum([len(c) for c in children])
    child_idx = np.asarray([j for c in children for j in c], dtype=np.int64)
    pattern = _tension_pattern(up_a, children, rb_node_a)
    body_props = np.array(
        [[*(getattr(b, p) for p in BODY_PROPS), *shape_columns(b)] for b in point_bodies], dtype=np.float64
    ).reshape(len(point_bodies), BP_SIZE)
    return Topology(
        up=up_a,
        length=np.asarray(length, dtype=np.float64),
        link_props=np.asarray(props, dtype=np.float64).reshape(n, len(LINK_PROPS)),
        link_cable=np.asarray(link_cable, dtype=np.int64),
        link_arc=np.asarray(link_arc, dtype=np.float64),
        child_ptr=child_ptr,
        child_idx=child_idx,
        node_body=node_body,
        body_props=body_props,
        body_node=body_node,
        body_rigid=body_rigid,
        rb_node=rb_node_a,
        cable_names=tuple(c.name for c in system.cables),
        body_names=tuple(b.name for b in system.bodies),
        cable_links=tuple(cable_links),
        **pattern,
    )


def _node_at(nodes: list[tuple[float, int]], arc: float) -> int:
    for s, node in nodes[1:]:
        if abs(s - arc) <= NODE_TOLERANCE:
            return node
    raise ValueError(f"no node at arc length {arc} m")  # System validation makes this unreachable


def _tension_pattern(up: np.ndarray, children: list[list[int]], rb_node: np.ndarray) -> dict[str, np.ndarray]:
    """Symbolic lower pattern of K with the fill of leaf-to-root elimination."""
    n = len(up)
    total = n + 3 * len(rb_node)
    rows: list[set[int]] = [set() for _ in range(total)]
    for j in range(n):
        a = int(up[j])
        if a > 0:  # the tow point's acceleration is prescribed: it couples nothing
            rows[j].add(a - 1)
            rows[j].update(s for s in children[a] if s < j)
    for r, node in enumerate(rb_node):
        c = n + 3 * r
        for k in range(3):
            rows[c + k].add(int(node) - 1)
            rows[c + k].update(range(c, c + k))
    for j in range(total - 1, -1, -1):  # fill: eliminating j connects its lower neighbours pairwise
        nb = sorted(rows[j])
        for x in range(len(nb)):
            for y in range(x):
                rows[nb[x]].add(nb[y])
    idx = [sorted(r) for r in rows]
    row_ptr = np.zeros(total + 1, dtype=np.int64)
    row_ptr[1:] = np.cumsum([len(r) for r in idx])
    where = [{c: int(row_ptr[j]) + k for k, c in enumerate(r)} for j, r in enumerate(idx)]
    pos_parent = np.array([where[j].get(int(up[j]) - 1, -1) if up[j] > 0 else -1 for j in range(n)], dtype=np.int64)
    sib = [(j, s, where[j][s]) for j in range(n) if up[j] > 0 for s in children[int(up[j])] if s < j]
    rb_pos = np.array(
        [
            [where[c][j], where[c + 1][j], where[c + 2][j], where[c + 1][c], where[c + 2][c], where[c + 2][c + 1]]
            for c, j in ((n + 3 * r, int(node) - 1) for r, node in enumerate(rb_node))
        ],
        dtype=np.int64,
    ).reshape(len(rb_node), 6)
    upd_ptr = np.zeros(total + 1, dtype=np.int64)
    upd: list[tuple[int, int, int]] = []
    for j in range(total):
        r = idx[j]
        for x in range(len(r)):
            for y in range(x):
                p, q = r[x], r[y]
                upd.append((where[j][p], where[j][q], where[p][q]))
        upd_ptr[j + 1] = len(upd)
    return {
        "row_ptr": row_ptr,
        "row_idx": np.asarray([c for r in idx for c in r], dtype=np.int64),
        "pos_parent": pos_parent,
        "sib": np.asarray(sib, dtype=np.int64).reshape(len(sib), 3),
        "rb_pos": rb_pos,
        "upd_ptr": upd_ptr,
        "upd": np.asarray(upd, dtype=np.int64).reshape(len(upd), 3),
    }
