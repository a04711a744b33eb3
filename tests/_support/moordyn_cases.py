"""The same cable systems built in tocabs and in MoorDyn v2 (REFERENCES V7), for tests and benchmarks.

Used by ``tests/crosscheck/test_moordyn.py`` (agreement) and ``benchmarks/bench_all.py`` (speed).
Nothing here asserts; it builds, runs and converts.

Conventions matched between the two codes (each is a place where a naive translation goes wrong):

- **Frames.** tocabs works in the mean ship frame M (x forward, y starboard, z down, depth positive).
  MoorDyn's global frame has z up with the free surface at z = 0. The map is the half turn about x:
  (x, y, z)_MoorDyn = (x, -y, -z)_M, applied to positions, velocities, forces and currents alike.
- **Towing versus current.** A ship at constant speed U and heading through still water is, seen from
  M, a fixed tow point with the water streaming past at -U along x. MoorDyn has no moving frame, so
  the tow point is a fixed (coupled) point and the tow speed becomes a uniform current (-U, 0, 0);
  any tocabs current profile is added to it (components in R, which is M here: heading 0).
- **Drag references.** tocabs Cn is on d*l, like MoorDyn's Cd; tocabs Ct is on pi*d*l, like
  MoorDyn's CdAx. Point bodies: tocabs drag_area is MoorDyn's CdA (force 0.5 rho CdA |v| v in both);
  tocabs added_mass_coefficient * rho * volume is MoorDyn's point Ca * rho * V; point volume gives the
  buoyancy rho g V in both.
- **Cable added mass.** Both codes get the same coefficients (tocabs normal_added_mass and
  tangential_added_mass are MoorDyn's Ca and CaAx, on rho pi d^2 / 4 per length; 1 and 0 by default).
  MoorDyn gives a node the added mass of its half-segments about the node's mean tangent, tocabs about
  each link's own direction (docs/added-mass.md): the same to second order in the link length.
- **Slack.** A case with ``axial_stiffness`` gives tocabs tension-only links (docs/slack.md) and
  MoorDyn the same EA and BA; MoorDyn's line carries no EA part in compression, like tocabs, but its
  damping BA e'/l acts whether the segment is taut or slack, while tocabs damps only a stretched link.
- **Mass and buoyancy.** Mass per length is in air in both; the buoyancy of the cable comes from its
  diameter (rho g pi d^2 / 4 per length) in both.
- **Lumping.** Both codes lump half of each link (segment) at each end node, so the end body carries
  half of the last link, as in tocabs. MoorDyn applies a node's drag with the node's own velocity and
  the mean direction of its two segments; tocabs applies each half-link's drag from its end node's
  velocity and the link's direction. The two lumpings agree to second order in the link length.
- **Tensions.** tocabs ``tow_tension`` is the force of the cable on the tow point: the top link's
  tension plus the half-link loads lumped at the tow point, less that lumped mass times the tow
  point's acceleration. MoorDyn's force on a coupled point is the same without the inertia term, so
  it is subtracted here (m_l l / 2 times the prescribed acceleration, plus the half top segment's added
  mass on it). The tension at the body is the
  tension of the last link in tocabs and of the last segment in MoorDyn, EA strain + BA strain rate.
- **Inextensibility.** MoorDyn lines are elastic: EA = 1e8 N gives strains of 1e-5 to 1e-4 at these
  tensions, and the segment's axial period sets MoorDyn's time step (~0.1-1 ms); tocabs links are rigid.
- **Free surface.** MoorDyn removes buoyancy and drag above z = 0; tocabs has no free surface unless
  asked. Every case keeps all of the cable at least 10 m deep.
- **Initial state.** MoorDyn's initial-condition solver ignores currents (V7), so it is skipped
  (``moordyn.Init_NoIC``): MoorDyn starts from the tocabs state, at rest in M, with each segment
  pre-stretched by T/EA. The node positions go into the state file that ``moordyn.SaveState``
  writes (per instance, bodies, rods, points, lines: a row count, a column count and rows of
  position and velocity; a line lists its internal nodes), loaded back with ``moordyn.LoadState``.
- **Prescribed tow-point motion.** ``moordyn.Step(x, v, t, dt)`` moves a coupled point from x along
  v for dt, so each coupling step passes the position at the step's start and the mean velocity over
  the step: the point follows the tocabs harmonics piecewise linearly, exact at every coupling time.
"""

from __future__ import annotations

import contextlib
import math
import os
import struct
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path

import numpy as np

import tocabs
from tocabs import (
    Cable,
    CableType,
    Environment,
    Harmonic,
    InitialState,
    PointBody,
    Section,
    Ship,
    SimulationSettings,
    System,
)

RHO = 1025.0
G = 9.81
EA_DEFAULT = 1.0e8  # N: MoorDyn's axial stiffness standing in for an inextensible cable (V7)
FLIP = np.array([1.0, -1.0, -1.0])  # M (z down) <-> MoorDyn global frame (z up): half turn about x


@dataclass(frozen=True)
class CrossCase:
    """One cable (tow point -> point body) described once for both codes.

    Lengths m, masses kg, speeds m/s. ``tow_depth``: depth of the tow point (tocabs) = -z of the
    coupled point (MoorDyn). ``speed``: tocabs ship speed along x; MoorDyn sees a current -speed.
    ``current``: extra current profile rows (depth, vx, vy, vz) in R, as tocabs ``Environment.current``.
    ``motion``: tow-point harmonics in M, as tocabs ``Ship.tow_point_motion``.
    """

    name: str
    length: float
    links: int
    diameter: float
    mass_per_length: float
    normal_drag: float
    tangential_drag: float
    body_mass: float
    body_volume: float
    body_drag_area: float
    body_added_mass: float
    tow_depth: float
    speed: float = 0.0
    current: tuple[tuple[float, float, float, float], ...] = ()
    motion: tuple[Harmonic, ...] = ()
    axial_stiffness: float | None = None  # N: tension-only links in tocabs, this EA in MoorDyn
    axial_damping: float = 0.0  # N s: BA in both codes (with axial_stiffness)
    normal_added_mass: float = 1.0  # cable Can in tocabs, Ca in MoorDyn
    tangential_added_mass: float = 0.0  # cable Cat in tocabs, CaAx in MoorDyn

    @property
    def link_length(self) -> float:
        return self.length / self.links

    def with_links(self, links: int) -> CrossCase:
        return replace(self, links=links)

    def tow_point(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tow-point position, velocity and acceleration in M at times t, arrays (..., 3)."""
        t = np.asarray(t, dtype=np.float64)
        pos = np.zeros((*t.shape, 3))
        vel = np.zeros_like(pos)
        acc = np.zeros_like(pos)
        pos[..., 2] = self.tow_depth
        for h in self.motion:
            k = "xyz".index(h.axis)
            w = 2.0 * math.pi / h.period
            on = t >= h.start
            arg = w * (t - h.start) + h.phase
            pos[..., k] += np.where(on, h.amplitude * np.sin(arg), 0.0)
            vel[..., k] += np.where(on, h.amplitude * w * np.cos(arg), 0.0)
            acc[..., k] += np.where(on, -h.amplitude * w * w * np.sin(arg), 0.0)
        return pos, vel, acc


def smooth_harmonics(axis: str, amplitude: float, period: float) -> tuple[Harmonic, Harmonic]:
    """x(t) = A (sin wt - sin 2wt / 2): a periodic tow-point motion starting with zero velocity and
    acceleration (a plain sine starts with a velocity jump, which an inextensible chain turns into an
    impulsive rigid translation and an elastic line into a wave: not a fair comparison). Each harmonic starts at
    full amplitude (ramp 0): their velocity jumps cancel, so tocabs' impulse at t = 0 is zero and both codes move
    the tow point exactly as :meth:`CrossCase.tow_point` says."""
    return (
        Harmonic(axis, amplitude, period, ramp=0.0, location=("ship", "tow_point_motion", 0)),
        Harmonic(axis, -0.5 * amplitude, 0.5 * period, ramp=0.0, location=("ship", "tow_point_motion", 1)),
    )


def cross_case(name: str, **fields: object) -> CrossCase:
    """A :class:`CrossCase` on the cable most cases share (17.3 mm, 1 kg/m, Cn 1.5, Ct 0.01), ``fields``
    giving the rest (or other cable values)."""
    cable = {"diameter": 0.0173, "mass_per_length": 1.0, "normal_drag": 1.5, "tangential_drag": 0.01}
    return CrossCase(name=name, **{**cable, **fields})


# -- the three cases of issue 8 (sizes chosen to run in seconds in both codes) --------------------------

HANGING = cross_case(
    "hanging line, end mass, top moved sideways",
    length=100.0,
    links=20,
    body_mass=200.0,
    body_volume=0.02,
    body_drag_area=0.3,
    body_added_mass=0.5,
    tow_depth=10.0,
    motion=smooth_harmonics("x", 2.0, 10.0),
)

TOWED = cross_case(
    "towed line with a point body",
    length=100.0,
    links=20,
    body_mass=200.0,
    body_volume=0.05,
    body_drag_area=0.5,
    body_added_mass=0.5,
    tow_depth=20.0,
    speed=2.0,
)

TOWED_HEAVE = replace(
    TOWED, name="towed line with a point body, tow point heaving", motion=smooth_harmonics("z", 1.5, 8.0)
)

BUOY = cross_case(
    "tethered buoy in a sheared current",
    length=80.0,
    links=20,
    diameter=0.016,
    mass_per_length=0.75,
    normal_drag=1.2,
    tangential_drag=0.01,
    body_mass=300.0,
    body_volume=1.0,
    body_drag_area=0.6,
    body_added_mass=0.5,
    tow_depth=100.0,
    current=((0.0, -0.8, 0.0, 0.0), (100.0, -0.2, 0.0, 0.0)),
)


def bench_tow(links: int) -> CrossCase:
    """The benchmark's towed case (benchmarks/bench_core.py's 50-link tow, moved 20 m down so that the
    heaving tow point stays under MoorDyn's free surface): 500 m of 17.3 mm cable at 3 m/s, a 500 kg
    body, the tow point heaving 1.5 m at 8 s (started smoothly)."""
    return cross_case(
        f"benchmark tow, {links} links",
        length=500.0,
        links=links,
        body_mass=500.0,
        body_volume=0.1,
        body_drag_area=0.5,
        body_added_mass=0.0,
        tow_depth=20.0,
        speed=3.0,
        motion=smooth_harmonics("z", 1.5, 8.0),
    )


def slack_heave(links: int) -> CrossCase:
    """A 500 kg body on 40 m of 1 kg/m cable (EA 2 MN, BA 200 N s) below a tow point 10 m deep heaving
    1.2 m (sin wt - sin 2wt / 2) at 2.5 s: peak tow-point accelerations ~2 g, so the cable goes slack
    every cycle and snaps tight again (issue 14, REFERENCES V11)."""
    return cross_case(
        f"slack heave, {links} links",
        length=40.0,
        links=links,
        diameter=0.02,
        mass_per_length=1.0,
        normal_drag=1.2,
        tangential_drag=0.01,
        body_mass=500.0,
        body_volume=0.05,
        body_drag_area=0.4,
        body_added_mass=0.5,
        tow_depth=10.0,
        motion=smooth_harmonics("z", 1.2, 2.5),
        axial_stiffness=2.0e6,
        axial_damping=200.0,
    )


# -- tocabs side ------------------------------------------------------------------------------------------


def tocabs_system(
    case: CrossCase, duration: float = 60.0, output_interval: float = 0.5, *, current: bool = True, motion: bool = True
) -> System:
    """The tocabs model of ``case`` (``current`` / ``motion`` False: without the current or the tow-point motion)."""
    return System(
        cables=[Cable("line", [Section("c", case.length, case.links)], body="body")],
        cable_types=[
            CableType(
                "c",
                case.diameter,
                case.mass_per_length,
                normal_drag=case.normal_drag,
                tangential_drag=case.tangential_drag,
                axial_stiffness=case.axial_stiffness,
                axial_damping=case.axial_damping,
                normal_added_mass=case.normal_added_mass,
                tangential_added_mass=case.tangential_added_mass,
            )
        ],
        bodies=[
            PointBody(
                "body",
                case.body_mass,
                volume=case.body_volume,
                drag_area=case.body_drag_area,
                added_mass_coefficient=case.body_added_mass,
            )
        ],
        environment=Environment(fluid="water", density=RHO, gravity=G, current=case.current if current else ()),
        ship=Ship(
            speed=case.speed, tow_point=(0.0, 0.0, case.tow_depth), tow_point_motion=case.motion if motion else ()
        ),
        simulation=SimulationSettings(duration=duration, output_interval=output_interval),
    )


def vertical_state(case: CrossCase) -> InitialState:
    """Every link straight down from the tow point (a hanging line) or straight up (a buoy), at rest."""
    wet = (
        case.body_mass
        - RHO * case.body_volume
        + case.length * (case.mass_per_length - RHO * math.pi * case.diameter**2 / 4)
    )
    d = np.zeros((case.links, 3))
    d[:, 2] = 1.0 if wet > 0 else -1.0
    return InitialState(d, np.zeros((case.links, 3)))


def settled_state(case: CrossCase, *, current: bool = True, settle: float = 600.0) -> InitialState:
    """The steady state of ``case`` without tow-point motion, from a long tocabs run.

    A line with neither tow speed nor current starts exactly vertical (its equilibrium); otherwise
    the run starts straight aft and settles for ``settle`` s (many L/U: drag damps the transient).
    """
    if case.speed == 0.0 and not (current and case.current):
        return vertical_state(case)
    system = tocabs_system(case, settle, settle / 10, current=current, motion=False)
    start = vertical_state(case) if case.speed == 0.0 else None
    result = tocabs.simulate(system, initial=start, rtol=1e-9, atol=1e-9)
    if not result.ok:
        raise RuntimeError(f"tocabs settle of {case.name!r} failed: {result.status}")
    return result.final_state


@dataclass
class Series:
    """Time series of one run in the tocabs frame M (z down), whichever code produced it.

    time (K,) s; tow_tension (K,) N, force of the cable on the tow point; top_tension (K,) N, tension
    of the link (segment) at the tow point; body_tension (K,) N,
    tension of the link (segment) at the body; body_position (K, 3) m; nodes (N+1, 3) m, the last
    node positions; wall: wall time of the time loop, s; steps: integrator steps (MoorDyn: dtM steps;
    tocabs: right-hand-side evaluations); status: "completed" or why not.
    """

    time: np.ndarray
    tow_tension: np.ndarray
    top_tension: np.ndarray
    body_tension: np.ndarray
    body_position: np.ndarray
    nodes: np.ndarray
    wall: float
    steps: int
    status: str = "completed"
    extra: dict = field(default_factory=dict)


def run_tocabs(
    case: CrossCase,
    initial: InitialState,
    duration: float,
    output_interval: float,
    *,
    current: bool = True,
    motion: bool = True,
    **options,
) -> Series:
    """Simulate ``case`` in tocabs from ``initial``; ``options`` go to :func:`tocabs.simulate`."""
    system = tocabs_system(case, duration, output_interval, current=current, motion=motion)
    result = tocabs.simulate(system, initial=initial, **options)
    ds = result.dataset
    return Series(
        time=ds.time.values,
        tow_tension=ds.tow_tension.values,
        top_tension=ds.link_tension.values[:, 0],
        body_tension=ds.link_tension.values[:, -1],
        body_position=ds.body_position.values[:, 0, :],
        nodes=ds.node_position.values[-1],
        wall=result.stats["wall_time"],
        steps=result.stats["n_rhs"],
        status=str(result.status),
        extra={"result": result},
    )


def state_nodes(case: CrossCase, state: InitialState) -> np.ndarray:
    """Node positions in M (N+1, 3) of a state at rest with the tow point at its mean position."""
    pos = np.zeros((case.links + 1, 3))
    pos[0, 2] = case.tow_depth
    u = np.asarray(state.directions, dtype=np.float64)
    u = u / np.linalg.norm(u, axis=1)[:, None]
    pos[1:] = pos[0] + np.cumsum(case.link_length * u, axis=0)
    return pos


def state_tensions(case: CrossCase, state: InitialState, *, current: bool = True) -> np.ndarray:
    """Link tensions (N,) of a state at rest: a zero-duration tocabs sample of it."""
    system = tocabs_system(case, 1e-3, 1e-3, current=current, motion=False)
    result = tocabs.simulate(system, initial=state, method="rk4", step=1e-3)
    return result.dataset.link_tension.values[0]


# -- MoorDyn side ------------------------------------------------------------------------------------------


def moordyn_steps(
    case: CrossCase, ea: float = EA_DEFAULT, factor: float = 0.6, coupling: float = 5e-4
) -> tuple[float, float]:
    """MoorDyn's time step dtM and a coupling interval (a whole number of dtM near ``coupling``), s.

    dtM = factor * l sqrt(m_l / EA), l the segment length: the axial wave crosses a segment in
    l sqrt(m_l / EA), and RK2 with the segments damped at 0.8 of critical went unstable here between
    factor 0.8 and 1.2 (measured on the hanging line). The coupling interval sets the velocity jumps
    of the prescribed tow point (a * coupling), which the stiff line turns into axial force spikes of
    sqrt(EA m_l) a * coupling: 0.5 ms keeps them near 5 N.
    """
    dtm = factor * case.link_length * math.sqrt(case.mass_per_length / ea)
    return dtm, dtm * max(1, round(coupling / dtm))


def moordyn_damping(case: CrossCase, ea: float, zeta: float = 0.8) -> float:
    """Internal damping BA (N s) giving each segment the damping ratio ``zeta`` of critical, the value
    MoorDyn itself derives from a negative BA/-zeta entry (zeta l sqrt(EA m_l)); a slack case's own BA."""
    if case.axial_stiffness is not None:
        return case.axial_damping
    return zeta * case.link_length * math.sqrt(ea * case.mass_per_length)


def _input_file(title: str, line_type: str, points: list[str], line: str, options: list[str]) -> str:
    """A MoorDyn v2 input file of one line type, the ``points`` rows, one ``line`` row and the ``options``
    rows (logging and output files off)."""
    rows = "\n".join(points)
    settings = "\n".join(options)
    return f"""--------------------- MoorDyn Input File ------------------------------------
{title}
---------------------- LINE TYPES ----------------------------------------------------
TypeName   Diam    Mass/m     EA     BA/-zeta    EI    Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)    (N-s/-)     (N-m^2)    (-)    (-)    (-)     (-)
{line_type}
---------------------- POINTS ---------------------------------------
ID   Attachment  X       Y     Z      Mass   Volume  CdA    Ca
(#)   (word/ID) (m)     (m)   (m)    (kg)   (m^3)   (m^2)  (-)
{rows}
---------------------- LINES ----------------------------------------
ID   LineType   AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)   (name)     (ID)     (ID)      (m)       (-)      (-)
{line}
---------------------- OPTIONS -----------------------------------------
{settings}
0  writeLog
1  disableOutput
1  disableOutTime
--------------------- need this line ------------------
"""


def moordyn_input(
    case: CrossCase,
    folder: Path,
    *,
    ea: float = EA_DEFAULT,
    dtm: float = 2e-4,
    scheme: str = "RK2",
    current: bool = True,
) -> Path:
    """Write ``lines.txt`` and ``current_profile.txt`` for ``case`` into ``folder``; returns the input path.

    Point 1 is the tow point (Coupled: its motion is prescribed from Python), point 2 the body (Free).
    Line 1 runs from point 1 (end A) to point 2 (end B), so MoorDyn node i is tocabs node i.
    """
    folder = Path(folder)
    ba = moordyn_damping(case, ea)
    depth = max(1000.0, 2.0 * (case.tow_depth + case.length))
    top = FLIP * np.array([0.0, 0.0, case.tow_depth])
    below = 1.0 if vertical_state(case).directions[0, 2] > 0 else -1.0  # the body hangs or floats
    guess = FLIP * np.array([0.0, 0.0, case.tow_depth + below * case.length])
    c = case
    line_type = "  ".join(
        [
            "cable",
            *(_f(v) for v in (c.diameter, c.mass_per_length, ea, ba, 0.0, c.normal_drag, c.normal_added_mass)),
            _f(c.tangential_drag),
            _f(c.tangential_added_mass),
        ]
    )
    body = "  ".join(
        ["2", "Free", *(_f(v) for v in (*guess, c.body_mass, c.body_volume, c.body_drag_area, c.body_added_mass))]
    )
    points = [f"1  Coupled  {_f(top[0])}  {_f(top[1])}  {_f(top[2])}  0.0  0.0  0.0  0.0", body]
    options = [f"{_f(dtm)}  dtM", f"{scheme}  tScheme", f"{_f(G)}  g", f"{_f(RHO)}  rho", f"{_f(depth)}  WtrDpth",
               "1  Currents"]  # fmt: skip
    text = _input_file(f"tocabs cross-check: {case.name}", line_type, points,
                       f"1  cable  1  2  {_f(case.length)}  {case.links}  -", options)  # fmt: skip
    (folder / "lines.txt").write_text(text)
    rows = moordyn_current_rows(case, current=current)
    lines = [
        "--- MoorDyn steady currents file (tocabs cross-check) ---",
        "current in the MoorDyn frame, z up",
        "z (m), ux (m/s), uy (m/s), uz (m/s)",
    ]
    lines += [" ".join(_f(v) for v in row) for row in rows]
    (folder / "current_profile.txt").write_text("\n".join(lines) + "\n")
    return folder / "lines.txt"


def _f(value: float) -> str:
    """A number as MoorDyn reads it (C atof: plain digits, never a numpy repr)."""
    return f"{float(value):.15g}"


def moordyn_current_rows(case: CrossCase, *, current: bool = True) -> np.ndarray:
    """Current profile rows (z, ux, uy, uz) in MoorDyn's frame, z ascending: the tocabs current (if
    ``current``) plus the stream -speed along x that stands in for towing."""
    prof = list(case.current) if current and case.current else [(0.0, 0.0, 0.0, 0.0)]
    rows = []
    for depth, vx, vy, vz in prof:
        v = FLIP * np.array([vx - case.speed, vy, vz])
        rows.append((-depth, *v))
    rows.sort()
    if len(rows) == 1:  # MoorDyn holds the end values beyond the table; give it two rows all the same
        rows = [(rows[0][0] - 1.0, *rows[0][1:]), rows[0]]
    return np.array(rows)


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence MoorDyn's banner and log lines (it writes to the C-level stdout and stderr)."""
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
            yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])


def _read_state(path: Path) -> tuple[bytes, list[np.ndarray]]:
    """A MoorDyn state file (``moordyn.SaveState``): header and one (rows, 6) array per instance."""
    raw = path.read_bytes()
    head = raw[:9]  # b"MoorDyn", major, minor
    _, count = struct.unpack_from("<QQ", raw, 9)
    off = 25
    blocks = []
    for _ in range(count):
        r, c = struct.unpack_from("<QQ", raw, off)
        off += 16
        blocks.append(np.frombuffer(raw, dtype="<f8", count=r * c, offset=off).reshape(r, c).copy())
        off += 8 * r * c
    return head, blocks


def _write_state(path: Path, head: bytes, blocks: list[np.ndarray]) -> None:
    data = b"".join(struct.pack("<QQ", *b.shape) + b.astype("<f8").tobytes() for b in blocks)
    path.write_bytes(head + struct.pack("<QQ", len(data) // 8 + 1, len(blocks)) + data)


@contextlib.contextmanager
def _started(
    write_input: Callable[[Path], Path], coupled: np.ndarray, place: Callable[[list[np.ndarray]], None]
) -> Iterator[object]:
    """A MoorDyn system from the input file ``write_input`` writes into a scratch folder (returning its path),
    initialised without its initial-condition solver (V7) with the coupled point at ``coupled`` (MoorDyn frame),
    then started from the state whose instance blocks (``moordyn.SaveState``'s, (rows, 6) of position and
    velocity) ``place`` edits in place; closed at the end. Runs in the scratch folder (MoorDyn finds
    current_profile.txt next to its input file, or there)."""
    import moordyn

    with tempfile.TemporaryDirectory(prefix="tocabs-moordyn-") as tmp:
        folder = Path(tmp)
        path = write_input(folder)
        cwd = os.getcwd()
        os.chdir(folder)
        try:
            with _quiet():
                system = moordyn.Create(str(path))
                err = moordyn.Init_NoIC(system, list(coupled), [0.0, 0.0, 0.0])
                if err != 0:
                    raise RuntimeError(f"moordyn.Init_NoIC failed with code {err}")
                moordyn.SaveState(system, str(folder / "ic.bin"))
            head, blocks = _read_state(folder / "ic.bin")
            place(blocks)
            _write_state(folder / "start.bin", head, blocks)
            with _quiet():
                moordyn.LoadState(system, str(folder / "start.bin"))
            try:
                yield system
            finally:
                with _quiet():
                    moordyn.Close(system)
        finally:
            os.chdir(cwd)


def _settle(system: object, coupled: list[float], settle: float, output_interval: float) -> float:
    """Step MoorDyn ``settle`` s with the coupled point held at ``coupled``, in steps of about one output
    interval; the time reached (0 without settling)."""
    import moordyn

    t = 0.0
    if settle > 0.0:
        k_settle = max(1, round(settle / output_interval))
        dt_s = settle / k_settle
        for _ in range(k_settle):
            moordyn.Step(system, coupled, [0.0, 0.0, 0.0], t, dt_s)
            t += dt_s
    return t


def prestretched(case: CrossCase, nodes: np.ndarray, tensions: np.ndarray, ea: float) -> np.ndarray:
    """Node positions (N+1, 3) with every link stretched by its tension: l (1 + T/EA) along it."""
    d = np.diff(nodes, axis=0)
    u = d / np.linalg.norm(d, axis=1)[:, None]
    seg = case.link_length * (1.0 + np.maximum(tensions, 0.0) / ea)
    out = np.empty_like(nodes)
    out[0] = nodes[0]
    out[1:] = nodes[0] + np.cumsum(seg[:, None] * u, axis=0)
    return out


def run_moordyn(
    case: CrossCase,
    nodes: np.ndarray,
    tensions: np.ndarray,
    duration: float,
    output_interval: float,
    *,
    ea: float = EA_DEFAULT,
    dtm: float = 2e-4,
    coupling: float = 2e-3,
    scheme: str = "RK2",
    current: bool = True,
    motion: bool = True,
    t0: float = 0.0,
    settle: float = 0.0,
) -> Series:
    """Run ``case`` in MoorDyn from the rest state ``nodes`` (M, (N+1, 3)) with link ``tensions`` (N,).

    The line starts pre-stretched by T/EA, at rest. With ``settle`` > 0 it first runs that long with
    the tow point held at its mean position (to let MoorDyn find its own equilibrium), then the
    sampled run of ``duration`` s follows, the tow-point motion evaluated at tocabs time t0 + t.
    ``coupling``: interval between ``moordyn.Step`` calls (each advances MoorDyn by sub-steps of dtM).
    """
    import moordyn

    n = case.links
    mend = 0.5 * case.mass_per_length * case.link_length  # mass lumped at the tow point
    aend = 0.5 * RHO * math.pi * case.diameter**2 / 4 * case.link_length  # displaced by half the top segment
    ba = moordyn_damping(case, ea)
    l0 = case.link_length
    top, _, _ = case.tow_point(0.0)
    start = FLIP * prestretched(case, nodes, tensions, ea)

    def place(blocks: list[np.ndarray]) -> None:  # point 1 (tow point), point 2 (body), line 1 (N-1 inner nodes)
        blocks[0][0, :3], blocks[0][0, 3:] = start[0], 0.0
        blocks[1][0, :3], blocks[1][0, 3:] = start[n], 0.0
        blocks[2][:, :3], blocks[2][:, 3:] = start[1:n], 0.0

    write = partial(moordyn_input, case, ea=ea, dtm=dtm, scheme=scheme, current=current)
    with _started(write, FLIP * top, place) as system:
        point = moordyn.GetPoint(system, 2)
        line = moordyn.GetLine(system, 1)

        def sample():
            r = [np.array(moordyn.GetLineNodePos(line, i)) for i in (0, 1, n - 1, n)]
            v = [np.array(moordyn.GetLineNodeVel(line, i)) for i in (0, 1, n - 1, n)]
            out = []
            for a, b in ((0, 1), (2, 3)):
                d = r[b] - r[a]
                ls = np.linalg.norm(d)
                ld = float(np.dot(d / ls, v[b] - v[a]))
                out.append(ea * (ls - l0) / l0 * (ls > l0) + ba * ld / l0)
                out.append(ls - l0)
            return out[0], out[2], FLIP * np.array(moordyn.GetPointPos(point)), out[1], out[3]

        def end_inertia(acc):
            """Inertia (M axes, N) of the mass and added mass lumped at the tow point, at acceleration acc."""
            d = FLIP * (np.array(moordyn.GetLineNodePos(line, 1)) - np.array(moordyn.GetLineNodePos(line, 0)))
            d /= np.linalg.norm(d)
            along = float(np.dot(d, acc))
            can, cat = case.normal_added_mass, case.tangential_added_mass
            return mend * acc + aend * (can * (acc - along * d) + cat * along * d)

        hold = [0.0, 0.0, 0.0]
        moving = motion and bool(case.motion)
        n_out = round(duration / output_interval)
        per = max(1, round(output_interval / coupling)) if moving else 1
        dt_c = output_interval / per
        times = np.arange(n_out + 1) * output_interval
        # the prescribed tow-point path at every coupling time, computed before the clock starts
        tc = t0 + np.arange(n_out * per + 1) * dt_c
        p_c, _, a_c = case.tow_point(tc) if moving else (np.tile(top, (len(tc), 1)), None, np.zeros((len(tc), 3)))
        xs = (FLIP * p_c).tolist()
        vs = (FLIP * np.diff(p_c, axis=0) / dt_c).tolist()
        tow = np.full(n_out + 1, np.nan)
        top_t = np.full(n_out + 1, np.nan)
        body_t = np.full(n_out + 1, np.nan)
        body_p = np.full((n_out + 1, 3), np.nan)
        stretch = np.full((n_out + 1, 2), np.nan)  # of the top and the body segment, m
        body_t[0], body_p[0] = tensions[-1], FLIP * start[n]
        top_t[0] = tensions[0]
        status = "completed"
        wall0 = time.perf_counter()
        j = 0
        k = 0
        with _quiet():  # MoorDyn reports a NaN on stderr before raising
            try:
                t = _settle(system, xs[0], settle, output_interval)
                for k in range(1, n_out + 1):
                    for _ in range(per):
                        f = moordyn.Step(system, xs[j], vs[j] if moving else hold, t, dt_c)
                        t += dt_c
                        j += 1
                    # force of the cable on the tow point in M: MoorDyn's force less the lumped inertia
                    tow[k] = np.linalg.norm(FLIP * np.asarray(f) - end_inertia(a_c[j]))
                    top_t[k], body_t[k], body_p[k], stretch[k, 0], stretch[k, 1] = sample()
            except RuntimeError as exc:  # MoorDyn raises on NaN (e.g. an unstable time step)
                status = f"failed at t={times[k]:.6g} s: {exc}"
        wall = time.perf_counter() - wall0
        last = np.full((n + 1, 3), np.nan)
        if status == "completed":
            last = FLIP * np.array([moordyn.GetLineNodePos(line, i) for i in range(n + 1)])
    steps = round((settle + duration) / dtm)
    return Series(times, tow, top_t, body_t, body_p, last, wall, steps, status, extra={"stretch": stretch})


# -- comparisons ------------------------------------------------------------------------------------------


def harmonic_fit(t: np.ndarray, y: np.ndarray, period: float, harmonics: int = 2) -> np.ndarray:
    """Least-squares fit y ~ c + sum_k A_k cos(k w t + phi_k), k = 1..harmonics, w = 2 pi / period.

    Returns (harmonics + 1, 2): row 0 is (c, 0), row k is (A_k, phi_k in rad). NaN samples are skipped.
    """
    ok = np.isfinite(y)
    t, y = t[ok], y[ok]
    w = 2.0 * math.pi / period
    cols = [np.ones_like(t)]
    for k in range(1, harmonics + 1):
        cols += [np.cos(k * w * t), np.sin(k * w * t)]
    coef = np.linalg.lstsq(np.stack(cols, axis=1), y, rcond=None)[0]
    out = np.zeros((harmonics + 1, 2))
    out[0, 0] = coef[0]
    for k in range(1, harmonics + 1):
        a, b = coef[2 * k - 1], coef[2 * k]
        out[k] = math.hypot(a, b), math.atan2(-b, a)
    return out


def wrap(angle: float) -> float:
    """Angle wrapped into (-pi, pi]."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


# -- a sea state's vessel motion on the tow point (issue 16) ----------------------------------------------


@dataclass(frozen=True)
class RampedCase(CrossCase):
    """A CrossCase whose tow-point harmonics ramp in as tocabs ramps them: r((t - start) / ramp) times each
    harmonic, r the smootherstep 10 s^3 - 15 s^4 + 6 s^5 (tocabs.model.ship.Harmonic), so that MoorDyn's coupled
    point follows the tocabs tow point exactly at every coupling time."""

    def tow_point(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.asarray(t, dtype=np.float64)
        pos = np.zeros((*t.shape, 3))
        vel = np.zeros_like(pos)
        acc = np.zeros_like(pos)
        pos[..., 2] = self.tow_depth
        for h in self.motion:
            k = "xyz".index(h.axis)
            w = 2.0 * math.pi / h.period
            tau = np.maximum(t - h.start, 0.0)
            arg = w * tau + h.phase
            b, bd, bdd = h.amplitude * np.sin(arg), h.amplitude * w * np.cos(arg), -h.amplitude * w * w * np.sin(arg)
            s = np.clip(tau / h.ramp, 0.0, 1.0) if h.ramp > 0 else np.ones_like(tau)
            r = s**3 * (10.0 - 15.0 * s + 6.0 * s * s)
            rd = np.where(s < 1.0, 30.0 * s * s * (1.0 - s) ** 2 / h.ramp, 0.0) if h.ramp > 0 else 0.0 * s
            rdd = np.where(s < 1.0, 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / h.ramp**2, 0.0) if h.ramp > 0 else 0.0 * s
            on = t >= h.start
            pos[..., k] += np.where(on, r * b, 0.0)
            vel[..., k] += np.where(on, rd * b + r * bd, 0.0)
            acc[..., k] += np.where(on, rdd * b + 2.0 * rd * bd + r * bdd, 0.0)
        return pos, vel, acc


def sea_state_tow(links: int, motion: tuple[Harmonic, ...]) -> RampedCase:
    """The towed line of TOWED (100 m, 2 m/s, 200 kg body, tow point 20 m deep) with its tow point moved by
    ``motion``: the harmonics of a sea state's vessel motion (tocabs.sea.spectral.tow_point_harmonics)."""
    fields = {f: getattr(TOWED, f) for f in TOWED.__dataclass_fields__}
    fields.update(name=f"towed line in a sea state, {links} links", links=links, motion=motion)
    return RampedCase(**fields)


# -- a mooring line with a grounded part on MoorDyn's seabed (issue 15) ---------------------------------


@dataclass(frozen=True)
class MooringCase:
    """A chain from a fairlead (the tow point, MoorDyn's coupled point 1) to an anchor on a flat seabed
    (MoorDyn's fixed point 2), described once for both codes. Lengths m, N/m, kg/m; ``anchor_x``: the
    anchor's x in M (aft: negative); ``heave``: the fairlead's vertical motion amplitude m, period s
    (smooth_harmonics); seabed stiffness and damping per unit contact area (MoorDyn's kBot, cBot; tocabs
    per length kBot d, cBot d, its default law); seabed friction ``friction`` (0: none) with tocabs'
    regularisation speed ``regularisation_speed`` m/s, the same law in MoorDyn (moordyn_friction); the line's
    axial stiffness ``axial_stiffness`` EA N and damping BA (axial_damping) in both codes: tocabs' links
    tension-only, as MoorDyn's segments (rigid links carry compression near the touchdown, MoorDyn's none)."""

    length: float = 600.0
    links: int = 50
    diameter: float = 0.1
    wet_weight: float = 200.0
    normal_drag: float = 1.2
    depth: float = 150.0
    fairlead_depth: float = 50.0
    anchor_x: float = -568.8779
    heave: tuple[float, float] = (0.0, 10.0)
    k_bot: float = 3.0e6
    c_bot: float = 3.0e5
    friction: float = 0.0
    regularisation_speed: float = 0.01
    axial_stiffness: float = 1e9

    @property
    def mass_per_length(self) -> float:
        return (self.wet_weight + RHO * G * math.pi * self.diameter**2 / 4) / G

    @property
    def axial_damping(self) -> float:
        """BA, N s: 0.8 of a link's critical internal damping, l sqrt(EA m) (MoorDyn's and tocabs')."""
        return 0.8 * self.link_length * math.sqrt(self.axial_stiffness * self.mass_per_length)

    @property
    def link_length(self) -> float:
        return self.length / self.links

    def motion(self) -> tuple[Harmonic, ...]:
        amplitude, period = self.heave
        return smooth_harmonics("z", amplitude, period) if amplitude else ()

    def moordyn_friction(self) -> tuple[float, float]:
        """MoorDyn's (FrictionCoefficient, FricDamp) for tocabs' law (StatDynFricScale 1). MoorDyn 2.7.2 resists a
        grounded node's horizontal velocity v by min(mu FricDamp |v|, mu f_n) against it (one coefficient, every
        direction; FricDamp in N s/m per node, whatever its normal force f_n); tocabs by mu f_n v / max(|v|,
        v_reg) along the cable and across it. For motion along the cable (this in-plane case) the two agree at a
        node of normal force f_n where FricDamp = f_n / v_reg: the grounded nodes' weight, w times a link."""
        return self.friction, self.wet_weight * self.link_length / self.regularisation_speed


def mooring_system(case: MooringCase, duration: float = 60.0, output_interval: float = 0.5) -> System:
    """The tocabs model of ``case``."""
    from tocabs import Anchor, Seabed

    mu = case.friction
    seabed = Seabed(friction_axial=mu, friction_lateral=mu, regularisation_speed=case.regularisation_speed)
    return System(
        cables=[Cable("line", [Section("chain", case.length, case.links)], body="anchor")],
        cable_types=[
            CableType(
                "chain",
                case.diameter,
                case.mass_per_length,
                normal_drag=case.normal_drag,
                tangential_drag=0.0,
                axial_stiffness=case.axial_stiffness,
                axial_damping=case.axial_damping,
            )
        ],
        anchors=[Anchor("anchor", (case.anchor_x, 0.0, case.depth))],
        environment=Environment(fluid="water", density=RHO, gravity=G, water_depth=case.depth, seabed=seabed),
        ship=Ship(tow_point=(0.0, 0.0, case.fairlead_depth), tow_point_motion=case.motion()),
        simulation=SimulationSettings(duration=duration, output_interval=output_interval),
    )


def mooring_moordyn_input(case: MooringCase, folder: Path, *, dtm: float) -> Path:
    """``lines.txt`` for ``case``: point 1 the coupled fairlead, point 2 the fixed anchor, line 1 from 1
    to 2 (MoorDyn node i is tocabs node i); seabed at WtrDpth with kBot, cBot."""
    c = case
    ea, ba = c.axial_stiffness, c.axial_damping
    top = FLIP * np.array([0.0, 0.0, c.fairlead_depth])
    anchor = FLIP * np.array([c.anchor_x, 0.0, c.depth])
    line_type = "  ".join(["chain", *(_f(v) for v in (c.diameter, c.mass_per_length, ea, ba, 0.0, c.normal_drag,
                                                       1.0, 0.0, 0.0))])  # fmt: skip
    points = [f"1  Coupled  {_f(top[0])}  {_f(top[1])}  {_f(top[2])}  0.0  0.0  0.0  0.0",
              f"2  Fixed  {_f(anchor[0])}  {_f(anchor[1])}  {_f(anchor[2])}  0.0  0.0  0.0  0.0"]  # fmt: skip
    options = [f"{_f(dtm)}  dtM", "RK2  tScheme", f"{_f(G)}  g", f"{_f(RHO)}  rho", f"{_f(c.depth)}  WtrDpth",
               f"{_f(c.k_bot)}  kBot", f"{_f(c.c_bot)}  cBot"]  # fmt: skip
    if c.friction > 0.0:
        mu, damp = c.moordyn_friction()
        options += [f"{_f(mu)}  FrictionCoefficient", f"{_f(damp)}  FricDamp", "1.0  StatDynFricScale"]
    text = _input_file("tocabs cross-check: a mooring line on the seabed", line_type, points,
                       f"1  chain  1  2  {_f(c.length)}  {c.links}  -", options)  # fmt: skip
    (folder / "lines.txt").write_text(text)
    return folder / "lines.txt"


def run_mooring_moordyn(
    case: MooringCase, nodes: np.ndarray, duration: float, output_interval: float, *, settle: float = 0.0,
    coupling: float = 2e-3,
) -> dict[str, np.ndarray]:  # fmt: skip
    """Run ``case`` in MoorDyn from the node positions ``nodes`` (M, (N+1, 3); at rest, the segments
    pre-stretched by nothing: MoorDyn settles ``settle`` s with the fairlead held first). Returns time
    (K,), the force of the line on the fairlead (K, 3) in M less the inertia of its lumped half segment,
    the node positions (K, N+1, 3) in M and the status."""
    import moordyn

    n = case.links
    dtm = 0.6 * case.link_length * math.sqrt(case.mass_per_length / case.axial_stiffness)
    mend = 0.5 * case.mass_per_length * case.link_length
    aend = 0.5 * RHO * math.pi * case.diameter**2 / 4 * case.link_length

    def place(blocks: list[np.ndarray]) -> None:  # the line's inner nodes; the points stay put
        line_block = next(i for i, b in enumerate(blocks) if b.shape[0] == n - 1)
        blocks[line_block][:, :3], blocks[line_block][:, 3:] = FLIP * nodes[1:n], 0.0

    fairlead = FLIP * np.array([0.0, 0.0, case.fairlead_depth])
    with _started(partial(mooring_moordyn_input, case, dtm=dtm), fairlead, place) as system:
        line = moordyn.GetLine(system, 1)
        status = "completed"
        per = max(1, round(output_interval / coupling))
        dt_c = output_interval / per
        n_out = round(duration / output_interval)
        times = np.arange(n_out + 1) * output_interval
        tc = np.arange(n_out * per + 1) * dt_c
        pos_c = np.tile([0.0, 0.0, case.fairlead_depth], (len(tc), 1))
        acc_c = np.zeros_like(pos_c)
        for h in case.motion():
            w = 2 * math.pi / h.period
            pos_c[:, 2] += h.amplitude * np.sin(w * tc + h.phase)
            acc_c[:, 2] += -h.amplitude * w * w * np.sin(w * tc + h.phase)
        xs = (FLIP * pos_c).tolist()
        vs = (FLIP * np.diff(pos_c, axis=0) / dt_c).tolist()
        force = np.full((n_out + 1, 3), np.nan)
        where = np.full((n_out + 1, n + 1, 3), np.nan)
        j = 0
        t = 0.0
        with _quiet():
            try:
                t = _settle(system, xs[0], settle, output_interval)
                where[0] = FLIP * np.array([moordyn.GetLineNodePos(line, i) for i in range(n + 1)])
                for k in range(1, n_out + 1):
                    for _ in range(per):
                        f = moordyn.Step(system, xs[j], vs[j], t, dt_c)
                        t += dt_c
                        j += 1
                    # the force of the line on the fairlead less the lumped inertia (its added mass normal
                    # to the top segment, Ca = 1)
                    d = where[k - 1, 1] - where[k - 1, 0]
                    d /= np.linalg.norm(d)
                    a = acc_c[j]
                    inertia = mend * a + aend * (a - np.dot(d, a) * d)
                    force[k] = FLIP * np.asarray(f) - inertia
                    where[k] = FLIP * np.array([moordyn.GetLineNodePos(line, i) for i in range(n + 1)])
            except RuntimeError as exc:
                status = f"failed at t={t:.6g} s: {exc}"
    return {"time": times, "force": force, "nodes": where, "status": status}


def touchdown(nodes: np.ndarray, depth: float, link: float) -> np.ndarray:
    """Arc length from the top (K,) m where a line whose nodes (K, N+1, 3) are in M first reaches the
    seabed at z = depth: the first node below it, interpolated back to zero penetration along the link
    above it (tocabs' touchdown_arc, applied to either code's nodes alike)."""
    pen = nodes[..., 2] - depth
    first = np.argmax(pen > 0.0, axis=-1)
    rows = np.arange(nodes.shape[0])
    p_in, p_out = pen[rows, first], pen[rows, first - 1]
    return (first - p_in / (p_in - p_out)) * link


def lift_point(nodes: np.ndarray, depth: float, link: float, height: float) -> np.ndarray:
    """Arc length from the top (K,) m of the first point within ``height`` m of the seabed at z = depth
    (node heights interpolated linearly between nodes): a measure of the touchdown that moves smoothly
    with the line, where the touchdown itself jumps from node to node (sub-millimetre penetrations)."""
    above = depth - nodes[..., 2]
    first = np.argmax(above <= height, axis=-1)
    rows = np.arange(nodes.shape[0])
    h_in, h_out = above[rows, first], above[rows, first - 1]
    return (first - (height - h_in) / (h_out - h_in)) * link
