"""Sampled arrays -> xarray.Dataset with the output names of the README (SI units, angles in degrees)."""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr
from xarray.core.indexes import PandasIndex
from xarray.core.variable import calculate_dimensions

from tocabs._version import __version__
from tocabs.core.layout import (
    RB_OUT_EULER,
    RB_OUT_FORCE,
    RB_OUT_OMEGA,
    RB_OUT_POS,
    RB_OUT_VEL,
    SHIP_HEADING,
    SHIP_SPEED,
)
from tocabs.model import System
from tocabs.results.contact import contact_variables, seabed_under_nodes
from tocabs.results.samples import Samples
from tocabs.results.sea_outputs import sea_variables

CONVENTIONS = (
    "Frames: R inertial, Z down; M the mean ship frame, x forward, y starboard, z down (depth). "
    "Cable normal drag 0.5 rho Cn d l |v_n| v_n (Cn on d*l); tangential drag 0.5 rho Ct pi d l |v_t| v_t "
    "(Ct on pi*d*l); lift 0.5 rho CL d l |v_n|^2 normal to the flow in the plane of link and flow. "
    "Point bodies: drag 0.5 rho CdA |v| v, added mass Ca rho V. Loads of each link lumped half to each end. "
    "tow_tension is the magnitude of the force the cable exerts on the tow point. "
    "link_theta1, link_theta2 are the link angles of Kamman & Huston Eq. 2 relative to M."
)


@dataclass(frozen=True)
class Layout:
    """Link and node numbering of a result. Usually the run's topology; with feed-mode pay-out, fixed
    slots (tocabs.analysis.feed.Slots) so that a link index names the same piece of cable throughout.

    up (L,) node above each link; link_cable (L,) cable index; link_arc (L,) arc length of each link's
    lower end from its cable's start at the end of the run, m (NaN: unused slot); cable_links: link
    indices of each cable; body_node (B,), body_rigid (B,) as in tocabs.core.topology.Topology.
    """

    up: np.ndarray
    link_cable: np.ndarray
    link_arc: np.ndarray
    cable_links: tuple[np.ndarray, ...]
    body_node: np.ndarray
    body_rigid: np.ndarray
    cable_names: tuple[str, ...]
    body_names: tuple[str, ...]

    @property
    def n_links(self) -> int:
        return len(self.up)

    @classmethod
    def of(cls, topo) -> Layout:
        """The layout of a topology (tocabs.core.topology.Topology) whose numbering never changes."""
        return cls(topo.up, topo.link_cable, topo.link_arc, topo.cable_links, topo.body_node, topo.body_rigid,
                   topo.cable_names, topo.body_names)  # fmt: skip


def make_dataset(
    system: System, topo: Layout, samples: Samples, status: str, stats: dict[str, float], case_text: str = ""
) -> xr.Dataset:
    """The result dataset of ``samples`` (numbered as ``topo``), with the run's status and statistics.

    Point bodies have no attitude: their angles, body-axes velocities and joint forces are NaN. Besides the
    sampled motion it holds what views and exports need (:func:`scene`) and the sea state
    (tocabs.results.sea_outputs); coordinates get no fill value, and ``time`` the CF attributes of a time
    axis. Built in one piece (one Dataset of plain Variables): adding variables one by one to a Dataset
    merged and aligned it anew each time, most of the cost of a short run's result.
    """
    n = topo.n_links
    times = samples.times
    out = samples.out
    pos, ten, tow, body, defl, lengths = out.pos, out.ten, out.tow, out.body, out.defl, out.len
    k = len(times)
    node_cable = np.concatenate([[-1], topo.link_cable])
    node_arc = np.concatenate([[0.0], topo.link_arc])
    dp = pos[:, 1:, :] - np.take(pos, topo.up, axis=1)  # (take: a third of the time of pos[:, topo.up, :])
    dx, dy, dz = dp[..., 0], dp[..., 1], dp[..., 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        chord = np.sqrt(dx * dx + dy * dy + dz * dz)  # np.linalg.norm's sum, in its order
        theta2 = np.degrees(np.arcsin(np.clip(-(dy / chord), -1.0, 1.0)))
        theta1 = np.degrees(np.arctan2(dz / chord, -(dx / chord)))
    link_len = lengths
    # a running sum along each row: the same value whatever rows are made together (files appended by chunks)
    cable_len = np.stack([np.nancumsum(link_len[:, idx], axis=1)[:, -1] for idx in topo.cable_links], axis=1)
    bnode = topo.body_node
    cable_names = list(topo.cable_names)
    nb = len(topo.body_names)
    rigid = topo.body_rigid >= 0
    body_pos = pos[:, bnode, :].copy()
    rb = topo.body_rigid[rigid]
    body_pos[:, rigid, :] = body[:, rb, RB_OUT_POS : RB_OUT_POS + 3]

    def per_body(column: int) -> np.ndarray:
        """(K, B, 3) rigid-body record columns column:column + 3, NaN for point bodies."""
        a = np.full((k, nb, 3), np.nan)
        a[:, rigid, :] = body[:, rb, column : column + 3]
        return a

    tension_only = np.zeros(n, bool) if samples.slack is None else np.isfinite(samples.slack[:, 0])
    slack = (ten < 0.0) | (tension_only & (ten <= 0.0))
    surfaces = [f"{system.bodies[b].name}.{sf.name}" for b in np.flatnonzero(rigid) for sf in system.bodies[b].surfaces]
    data = {
        "tow_tension": (("time",), np.linalg.norm(tow, axis=1), "N", "tension at the tow point"),
        "tow_force": (("time", "axis"), tow, "N", "force of the cable on the tow point, components in M"),
        "link_tension": (("time", "link"), ten, "N", "link tension"),
        "slack": (("time", "link"), slack, "1", "slack: tension < 0 (rigid link) or 0 (tension-only)"),
        "node_position": (("time", "node", "axis"), pos, "m", "node position in the mean ship frame M"),
        "node_velocity": (("time", "node", "axis"), out.vel, "m/s", "node velocity in R, components on the axes of M"),
        "ship_heading": (("time",), np.degrees(out.ship[:, SHIP_HEADING]), "deg", "heading of M (x of M from X of R)"),
        "ship_speed": (("time",), out.ship[:, SHIP_SPEED], "m/s", "ship speed (of the origin of M)"),
        "body_position": (("time", "body", "axis"), body_pos, "m", "body mass-centre position in M"),
        "body_depth": (("time", "body"), body_pos[:, :, 2], "m", "body mass-centre depth (positive down)"),
        "body_euler": (
            ("time", "body", "angle"),
            np.degrees(per_body(RB_OUT_EULER)),
            "deg",
            "body yaw, pitch, roll relative to M (z-y-x, Kamman & Huston Eqs. 7-9)",
        ),
        "body_velocity": (
            ("time", "body", "axis"),
            per_body(RB_OUT_VEL),
            "m/s",
            "mass-centre velocity relative to the fluid, body axes (u, v, w)",
        ),
        "body_angular_velocity": (
            ("time", "body", "axis"),
            np.degrees(per_body(RB_OUT_OMEGA)),
            "deg/s",
            "angular velocity, body axes (p, q, r)",
        ),
        "joint_force": (
            ("time", "body", "axis"),
            per_body(RB_OUT_FORCE),
            "N",
            "force of the cable on the body at the attachment point, body axes",
        ),
        "surface_deflection": (("time", "surface"), np.degrees(defl), "deg", "lifting-surface deflection"),
        "control_command": (
            ("time", "surface"),
            np.degrees(samples.commands),
            "deg",
            "latest controller command (before actuator limits; NaN: none)",
        ),
        "link_length": (("time", "link"), link_len, "m", "link length"),
        "cable_length": (("time", "cable"), cable_len, "m", "cable length"),
        "link_theta1": (("time", "link"), theta1, "deg", "link angle theta1 (rotation about y of M, Eq. 2)"),
        "link_theta2": (("time", "link"), theta2, "deg", "link angle theta2 (rotation about z of M, Eq. 2)"),
    }
    if samples.slack is not None:
        data.update(slack_record(samples.slack, times))
    seabed = system.environment.seabed
    if seabed is not None and seabed.contact:
        data.update(contact_variables(out.bed, pos, lengths, topo.up, topo.cable_links))
    if seabed is not None:
        data.update(seabed_under_nodes(system, times, pos, out.ship[:, SHIP_HEADING]))
    variables = spec_variables(data)
    link_cable = np.array([cable_names[c] for c in topo.link_cable])
    coords = {
        "time": ("time", times, {"units": "s", "long_name": "time", "standard_name": "time", "axis": "T"}),
        "link": ("link", np.arange(n), {"long_name": "link index, top of each cable first"}),
        "node": ("node", np.arange(n + 1), {"long_name": "node index, 0 = tow point"}),
        "axis": ("axis", ["x", "y", "z"]),
        "angle": ("angle", ["yaw", "pitch", "roll"]),
        "surface": ("surface", surfaces),
        "body_kind": ("body", ["rigid" if r else "point" for r in rigid]),
        "body": ("body", list(topo.body_names)),
        "cable": ("cable", cable_names),
        "link_cable": ("link", link_cable, {"long_name": "cable of the link"}),
        "link_up": ("link", topo.up, {"long_name": "node at the upper end of the link"}),
        "link_arc": ("link", topo.link_arc, {"units": "m", "long_name": "arc length of the link's lower end"}),
        "node_cable": ("node", ["tow_point" if c < 0 else cable_names[c] for c in node_cable]),
        "node_arc": ("node", node_arc, {"units": "m", "long_name": "arc length along the node's cable"}),
    }
    cfg = system.simulation
    episodes = samples.slack[:, 1] if samples.slack is not None else None
    attrs = {
        "title": system.title,
        "status": status,
        "tocabs_version": __version__,
        "case": case_text,
        "conventions": CONVENTIONS,
        "method": cfg.method,
        "rtol": cfg.rtol,
        "atol": cfg.atol,
        "step": cfg.step,
        "slack_links": int(_went_slack(slack, episodes).sum()),
        **stats,
    }
    coords = {name: variable(*spec) for name, spec in coords.items()}
    scene_attrs, scene_vars, scene_coords = scene(system, times, topo.body_names, link_cable, topo.link_arc, case_text)
    attrs.update(scene_attrs)
    variables = variables | coords | scene_vars  # the order of the file's variables
    names = [*coords, *scene_coords]
    for name in names:  # coordinates get no fill value
        if variables[name].dtype.kind == "f":
            variables[name].encoding["_FillValue"] = None
    return assemble(variables, names, attrs)


def assemble(variables: dict[str, xr.Variable], coord_names: list[str], attrs: dict) -> xr.Dataset:
    """``xr.Dataset(variables, attrs=attrs).set_coords(coord_names)`` for variables whose sizes agree and
    whose only indexes are the default ones of the dimension coordinates (a variable named as its one
    dimension), without the constructor's merge and alignment and set_coords' copy (most of the cost of a
    short run's result). The same dataset: variables in this order, default pandas indexes, encodings."""
    variables = dict(variables)
    indexes = {}
    for name, var in variables.items():
        if var.dims == (name,):
            index = _default_index(name, var)
            indexes[name] = index
            variables.update(index.create_variables({name: var}))
    return xr.Dataset._construct_direct(
        variables, set(coord_names) | set(indexes), calculate_dimensions(variables), attrs, indexes
    )


INDEXES_KEPT = 64  # default indexes kept for reuse (:func:`_default_index`)
INDEX_KEPT_SIZE = 4096  # values of the largest index kept
_INDEXES: dict[tuple, pd.Index] = {}  # (name, dtype, values' bytes) -> its pandas index, oldest first
_INDEXES_LOCK = threading.Lock()  # datasets are built in threads


def _default_index(name: str, var: xr.Variable) -> PandasIndex:
    """``PandasIndex.from_variables({name: var})``: the default index of the dimension coordinate ``var``; for
    numpy numbers and strings built directly (the same pandas index: values, dtype and name, and coordinate dtype),
    without from_variables' checks and its two copies of the index (half its time), and for at most
    INDEX_KEPT_SIZE values one of the last INDEXES_KEPT built of the same name and values (dtype and bytes): a
    pandas index is immutable (its values read-only), and datasets share indexes (xarray's own copies and
    selections do), so each run of a model does not build again the indexes of its links, nodes, axes and times
    (a quarter of building the dataset of the 20-link tow of benchmarks/bench_duel.py). Each dataset gets its own
    view of a kept index (Index.view: the same values and hash table, 0.5 us): its name can be set in place
    (``ds.get_index("link").name = ...``), which on a shared index renamed it in every run's dataset and made
    later runs' datasets fail or take the new name as a variable's."""
    data = var.data
    if not (isinstance(data, np.ndarray) and data.dtype.kind in "biufU" and data.dtype != np.float16):
        return PandasIndex.from_variables({name: var}, options={})
    key = (name, data.dtype.str, data.shape, data.tobytes()) if data.size <= INDEX_KEPT_SIZE else None
    index = _INDEXES.get(key) if key is not None else None
    if index is None:
        index = pd.Index(data, name=name)
        if key is not None:
            with _INDEXES_LOCK:
                _INDEXES[key] = index
                while len(_INDEXES) > INDEXES_KEPT:
                    del _INDEXES[next(iter(_INDEXES))]
    return PandasIndex(index.view(), name, coord_dtype=var.dtype, fastpath=True)


def spec_variables(data: dict[str, tuple]) -> dict[str, xr.Variable]:
    """Variables of ``data``: name -> (dims, values, unit, long name) (a run's data, its sea state, a
    sweep's summaries)."""
    return {
        name: variable(dims, values, {"units": unit, "long_name": long})
        for name, (dims, values, unit, long) in data.items()
    }


def variable(dims: str | tuple[str, ...], values: object, attrs: dict | None = None) -> xr.Variable:
    """``xr.Variable(dims, values, attrs)``; a plain numpy array of numbers, booleans or strings (the
    arrays of a result) goes in as it is, without the constructor's conversions, which leave such an
    array unchanged (xarray.core.variable.as_compatible_data) and cost twice the rest of the constructor."""
    fast = type(values) is np.ndarray and values.dtype.kind not in "OMm"
    return xr.Variable(dims, values, attrs, fastpath=fast)


CF_VERSION = "CF-1.10"


def scene(
    system: System,
    times: np.ndarray,
    body_names: tuple[str, ...],
    link_cable: np.ndarray,
    link_arc: np.ndarray,
    case_text: str = "",
) -> tuple[dict[str, object], dict[str, xr.Variable], tuple[str, ...]]:
    """What views and exports need besides the sampled motion, as (attributes, variables, the names of
    those variables that are coordinates) of the result of ``system`` at ``times`` (K,) s whose bodies are
    ``body_names`` and whose links (L,) belong to the cables named ``link_cable`` with lower ends at arc
    lengths ``link_arc`` (m, NaN: unused slot).

    Attributes: ``Conventions`` (CF), ``fluid``, ``free_surface`` (depth z of the free surface, m; only
    when the case has one), ``water_depth`` (m; only when the model has one), and for a run built in
    Python (no case text) ``case`` = the System's repr. Variables on ``body``: ``body_length`` and
    ``body_diameter`` (m; a rigid body's spheroid, its diameter from ``spheroid_diameter`` or else from
    its volume; a point body's sphere of its volume, 0 without one) and ``body_attachment`` (body,
    axis; the cable joint from the mass centre in body axes, m); the coordinate ``link_body`` (link;
    the body at the link's lower end, or ""); the coordinate ``body_shape`` (body; spheroid, sphere or
    vertical_cylinder: a cylinder's length is its height); the sea state (tocabs.results.sea_outputs).
    """
    env = system.environment
    extra: dict[str, object] = {"Conventions": CF_VERSION, "fluid": env.fluid}
    if env.free_surface is not None:
        extra["free_surface"] = float(env.free_surface)
    water_depth = getattr(env, "water_depth", None)
    if water_depth is not None:
        extra["water_depth"] = float(water_depth)
    if not case_text:
        extra["case"] = f"# built in Python (no case file); the tocabs.System of this run:\n# {system!r}"
    bodies = {b.name: b for b in system.bodies}
    names = [str(n) for n in body_names]
    length, diameter, attach = np.zeros(len(names)), np.zeros(len(names)), np.zeros((len(names), 3))
    shapes = ["sphere"] * len(names)
    for k, name in enumerate(names):
        b = bodies[name]
        sphere = (6.0 * b.volume / np.pi) ** (1.0 / 3.0)
        if hasattr(b, "length"):  # rigid: a spheroid of its length
            length[k] = b.length
            diameter[k] = b.spheroid_diameter or np.sqrt(6.0 * b.volume / (np.pi * b.length))
            attach[k] = b.attachment
            shapes[k] = "spheroid"
        elif getattr(b, "shape", None) == "vertical_cylinder":  # a floating point body: its own geometry
            length[k], diameter[k] = b.height, b.diameter
            shapes[k] = b.shape
        else:
            length[k] = diameter[k] = sphere
    variables = {
        "body_length": variable("body", length, {"units": "m", "long_name": "body length (drawn as a spheroid)"}),
        "body_diameter": variable("body", diameter, {"units": "m", "long_name": "body diameter (drawn as a spheroid)"}),
        "body_attachment": variable(
            ("body", "axis"), attach, {"units": "m", "long_name": "cable joint from the mass centre, body axes"}
        ),
    }
    variables["body_shape"] = variable(
        "body", shapes, {"long_name": "what views draw: spheroid, sphere or vertical_cylinder"}
    )
    sea, sea_attrs = sea_variables(system, times)
    extra.update(sea_attrs)
    variables.update(spec_variables(sea))
    link_body = np.full(len(link_cable), "", dtype=object)
    arc = np.nan_to_num(link_arc, nan=-1.0)
    for cable in system.cables:
        mine = np.flatnonzero(link_cable == cable.name)
        if cable.body is not None and mine.size:
            link_body[mine[np.argmax(arc[mine])]] = cable.body
    variables["link_body"] = variable(
        "link", link_body.astype(str), {"long_name": "body at the link's lower end, or empty"}
    )
    return extra, variables, ("body_shape", "link_body")


def slack_record(record: np.ndarray, times: np.ndarray) -> dict[str, tuple]:
    """Per-link variables of the slack record (L, 5) of tension-only links (tocabs.analysis.slack.link_record);
    NaN for rigid links and, for the snap, links that never re-tightened."""
    span = times[-1] - times[0] if len(times) > 1 else np.nan
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = record[:, 0] / span
    return {
        "slack_fraction": (("link",), fraction, "1", "fraction of the run's time the link was slack (every step)"),
        "slack_episodes": (("link",), record[:, 1], "1", "number of slack episodes (every step)"),
        "snap_tension": (("link",), record[:, 2], "N", "peak tension after the link first went slack (snap load)"),
        "snap_time": (("link",), record[:, 3], "s", "time of the peak snap tension"),
        "slack_relocks": (("link",), record[:, 4], "1", "times the free link was locked rigid again (docs/slack.md)"),
    }


def went_slack(ds: xr.Dataset) -> np.ndarray:
    """(link,) bool: the links slack in some row of ``ds`` or with a slack episode in its slack record
    (the ``slack_links`` attribute counts them)."""
    return _went_slack(ds["slack"].values, ds["slack_episodes"].values if "slack_episodes" in ds else None)


def _went_slack(slack: np.ndarray, episodes: np.ndarray | None) -> np.ndarray:
    """(link,) bool: a link slack in some row of ``slack`` (time, link) or with ``episodes`` (link,) > 0."""
    went = slack.any(axis=0)
    if episodes is not None:
        went |= np.nan_to_num(episodes) > 0
    return went
