"""Linear spectral analysis in a sea state: response spectra and standard deviations of the linear model's
outputs, driven by the vessel's motion from its RAOs (docs/sea.md, "Linear spectral analysis").

A wave component of frequency w (wavenumber k) at relative heading beta (the waves' direction minus the ship's
heading; speed U and heading those at t = 0, as the steady state's) moves the tow point by X(w, beta) =
xi + theta x r per unit wave amplitude, xi and theta the RAO's translations and rotations at the motion
reference point and r the tow point from it (REFERENCES V10), at the encounter frequency w_e = w - k U cos(beta)
(V8): the component's phase at the reference point falls at the rate w_e. With G_k(w) the linear model's
response to a tow-point displacement along axis k of M (tocabs.LinearModel.frequency_response), the output's
amplitude per unit wave amplitude is Y = sum_k G_k(|w_e|) X_k (X conjugated where w_e > 0), its response
spectrum S_y(w) = |Y(w)|^2 S(w) per rad/s of wave frequency (with spreading: averaged over directions with
the cos^n weights), variance m0 = int S_y dw, m2 = int w_e^2 S_y dw, mean zero-upcrossing period
Tz = 2 pi sqrt(m0 / m2) and most probable maximum over a duration D mean + sigma sqrt(2 ln(D / Tz))
(Rayleigh peaks, as tocabs.results.statistics).

Only the vessel's motion drives the linear model: the waves' kinematics on the cable and bodies and any
[[ship.tow_point_motion]] harmonics are not inputs of it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np
import scipy.linalg
import xarray as xr

from tocabs.analysis.arguments import check_count, check_instance, check_number, check_system
from tocabs.analysis.linearize import LinearModel, _indices, linearize
from tocabs.analysis.steady import SteadyState
from tocabs.core.topology import build_topology
from tocabs.model import Harmonic, System
from tocabs.model.motion import ShipMotion
from tocabs.model.ship import AXES
from tocabs.sea.kinematics import wavenumber

FREQUENCIES = 400  # default frequency points over the sea's band
DIRECTIONS = 31  # quadrature points of a cos^n spreading over +-90 deg about the mean direction
INPUTS = 3  # the tow-point displacements x, y, z of M: the linear model's first three inputs


def spectral_response(
    system: System,
    *,
    outputs: str | Sequence[str] | None = None,
    steady: SteadyState | None = None,
    linear: LinearModel | None = None,
    frequencies: int = FREQUENCIES,
    duration: float | None = None,
) -> xr.Dataset:
    """Response spectra and statistics of the linear model's ``outputs`` in the system's sea state.

    outputs: names of :attr:`LinearModel.output_names` (default: tow_tension and every body's depth);
    linear: the model (default ``tocabs.linearize(system, steady=steady)``); frequencies: points of the
    frequency grid over the sea's band (trapezoidal rule); duration: s, of the most probable maximum (default
    the case's simulation duration). Needs ``[waves]`` and ``[ship.motion]``.

    Returns a Dataset over ``output`` (O,) and ``frequency`` (F,) rad/s (the wave frequency): wave_spectrum (F,)
    m^2 s/rad, encounter_frequency (F,) rad/s and response_amplitude (O, F) per m of wave amplitude at the mean
    wave direction, response_spectrum (O, F) units^2 s/rad, and per output mean (the steady value), std,
    significant_amplitude (2 std), mpm and zero_upcrossing_period (s). A regular wave has one frequency and no
    spectra. Attributes: duration, sea_m0 (m^2), rao_outside (fraction of the sea's m0 beyond the RAO table's
    frequencies), directions, wall_time (s).
    """
    start = time.perf_counter()
    name = "spectral_response"
    check_system(name, system)
    check_instance(name, "linear", linear, LinearModel, "a tocabs.LinearModel (tocabs.linearize(system))")
    check_count(name, "frequencies", frequencies, 2)
    if duration is not None:
        check_number(name, "duration", duration, "s", positive=True)
    waves, motion = system.waves, system.ship.motion
    if waves is None:
        raise ValueError(f"{name}(): waves: the system has none, expected a [waves] table (the sea state to analyse)")
    if motion is None:
        raise ValueError(
            f"{name}(): ship.motion: the system has none, expected a [ship.motion] RAO table (the linear analysis is "
            "driven by the vessel's motion in the sea)"
        )
    if linear is not None:
        _check_model(name, linear, system)
    lin = linear if linear is not None else linearize(system, steady=steady)
    if outputs is None:
        outputs = ["tow_tension", *(f"{b.name}.depth" for b in system.bodies)]
    if not isinstance(outputs, str) and len(outputs) == 0:
        raise ValueError(f"{name}(): outputs: got [], expected at least one name of the model's outputs")
    outs = _indices("output", outputs, lin.output_names)
    omega, variance, density = _frequency_grid(waves, frequencies)
    theta, weight = _directions(None if waves.regular else waves.spreading)
    env = system.environment
    k = wavenumber(omega, math.inf if env.water_depth is None else env.water_depth, env.gravity)
    psi, speed = float(system.ship.heading(0.0)), float(system.ship.speed(0.0))
    beta = waves.direction + theta[:, None] - psi  # (D, 1) relative headings
    enc = omega - k * speed * np.cos(beta)  # (D, F) encounter frequencies
    x = tow_point_rao(motion, system.ship.tow_point, omega, beta)  # (D, F, 3)
    g = lin.tow_response.transfer(np.abs(enc).ravel(), outs)  # (D F, O, 3), from the model's decomposition
    if g is None:  # its eigenvectors are too ill-conditioned: the direct solve
        g = tow_transfer(lin, np.abs(enc).ravel(), outs)
    x = np.where(enc[..., None] > 0, np.conj(x), x).reshape(-1, INPUTS)
    y = np.einsum("nok,nk->no", g, x).reshape(len(theta), len(omega), len(outs))
    power = np.einsum("d,dfo->fo", weight, np.abs(y) ** 2)  # |Y|^2 over the directions, (F, O)
    m0 = variance @ power
    m2 = variance @ np.einsum("d,dfo,df->fo", weight, np.abs(y) ** 2, enc**2)
    std = np.sqrt(m0)
    tz = np.where(m2 > 0, 2.0 * math.pi * np.sqrt(m0 / np.where(m2 > 0, m2, 1.0)), np.nan)
    span = float(system.simulation.duration if duration is None else duration)
    mean = lin.operating_point[outs]
    cycles = span / tz
    mpm = np.where(cycles > 1, mean + std * np.sqrt(2.0 * np.log(np.where(cycles > 1, cycles, 1.0))), np.nan)
    units = [lin.output_units[j] for j in outs]
    mid = len(theta) // 2  # the mean direction
    per_output = ("output", "frequency")
    out = {
        "encounter_frequency": ("frequency", enc[mid], {
            "units": "rad/s", "long_name": "encounter frequency w - k U cos(beta) at the mean wave direction"}),
        "response_amplitude": (per_output, np.abs(y[mid]).T, {
            "long_name": "output amplitude per m of wave amplitude at the mean wave direction"}),
        "mean": ("output", mean, {"long_name": "steady value (the linear model's operating point)"}),
        "std": ("output", std, {"long_name": "standard deviation sqrt(m0)"}),
        "significant_amplitude": ("output", 2.0 * std, {"long_name": "significant amplitude 2 std"}),
        "mpm": ("output", mpm, {"long_name": f"most probable maximum over {span:g} s: mean + std sqrt(2 ln(D / Tz))"}),
        "zero_upcrossing_period": ("output", tz, {
            "units": "s", "long_name": "mean zero-upcrossing period 2 pi sqrt(m0 / m2), encounter frequency"}),
    }  # fmt: skip
    if density is not None:
        out["wave_spectrum"] = ("frequency", density, {"units": "m^2 s/rad", "long_name": "wave spectrum S(w)"})
        out["response_spectrum"] = (per_output, (power * density[:, None]).T, {
            "long_name": "response spectrum |Y|^2 S per rad/s of wave frequency"})  # fmt: skip
    ds = xr.Dataset(
        out,
        coords={
            "output": [lin.output_names[j] for j in outs],
            "output_units": ("output", units),
            "frequency": ("frequency", omega, {"units": "rad/s", "long_name": "wave frequency"}),
        },
    )
    ds.attrs.update(
        analysis="linear_spectral",
        inputs="the vessel's motion from its RAOs at the tow point; no wave kinematics on the cable and bodies",
        duration=span,
        sea_m0=float(variance.sum()),
        rao_outside=motion.outside(omega, np.sqrt(variance)),
        directions=len(theta),
        wall_time=time.perf_counter() - start,
    )
    return ds


def tow_point_rao(
    motion: ShipMotion, tow_point: Sequence[float], omega: np.ndarray, beta: np.ndarray | float
) -> np.ndarray:
    """Tow-point displacement in M per unit wave amplitude, complex (..., F, 3): xi + theta x (tow_point - ref).

    omega (F,) rad/s; beta: relative headings (rad, broadcasting against omega). The RAOs are linear in frequency
    (held at the table's ends) and in heading, as the compiled vessel motion (tocabs.core.vessel) takes them.
    """
    heads, h = motion.transfer(np.asarray(omega, dtype=np.float64))  # (H + 1,), (F, H + 1, 6)
    b, _ = np.broadcast_arrays(np.asarray(beta, dtype=np.float64), omega)
    b = heads[0] + np.mod(b - heads[0], 2.0 * math.pi)
    j = np.clip(np.searchsorted(heads, b) - 1, 0, len(heads) - 2)
    f = ((b - heads[j]) / (heads[j + 1] - heads[j]))[..., None]
    col = np.arange(len(omega))
    rao = (1.0 - f) * h[col, j] + f * h[col, j + 1]
    r = np.asarray(tow_point, dtype=np.float64) - np.asarray(motion.reference_point, dtype=np.float64)
    return np.stack(
        [
            rao[..., 0] + rao[..., 4] * r[2] - rao[..., 5] * r[1],
            rao[..., 1] + rao[..., 5] * r[0] - rao[..., 3] * r[2],
            rao[..., 2] + rao[..., 3] * r[1] - rao[..., 4] * r[0],
        ],
        axis=-1,
    )


def _check_model(name: str, lin: LinearModel, system: System) -> None:
    """The linear model ``lin`` is of the system's tow configuration: the same cables (links) and bodies."""
    topology = build_topology(system)
    model, here = lin.steady.topology, topology
    if (model.n_links, model.n_rigid) != (here.n_links, here.n_rigid):
        raise ValueError(
            f"{name}(): linear: got a model of {model.n_links} links and {model.n_rigid} rigid bodies, expected one "
            f"of this system's {here.n_links} links and {here.n_rigid} rigid bodies (tocabs.linearize(system))"
        )


def tow_transfer(lin: LinearModel, omega: np.ndarray, outputs: Sequence[int]) -> np.ndarray:
    """Response (F, O, 3) of outputs (indices into lin.output_names) per unit tow-point displacement along x, y, z
    of M at frequencies omega (F,) rad/s: the tow_x, tow_y, tow_z columns of lin.frequency_response, for many
    frequencies at once.

    On the real Schur form A = Z T Z^T of the cable block (orthogonal: as stable as the Hessenberg solve), each
    frequency's (i w I - T) is block upper triangular (1 x 1 and 2 x 2 diagonal blocks), so one back substitution
    over the states serves every frequency.
    """
    nx = 2 * lin.n_coordinates
    outs = list(outputs)
    t, z = scipy.linalg.schur(lin.A[:nx, :nx], output="real")
    s = 1j * np.asarray(omega, dtype=np.float64)
    a, b, c, d = lin.A, lin.B, lin.C[outs], lin.D[outs]
    # a displacement d_k moves the frame states tow_k (d_k) and tow_k_rate (s d_k) and drives the input (s^2 d_k)
    f = [z.T @ m for m in (a[:nx, nx : nx + 3], a[:nx, nx + 3 : nx + 6], b[:nx, :INPUTS])]
    x = f[0][:, None, :] + s[None, :, None] * f[1][:, None, :] + (s * s)[None, :, None] * f[2][:, None, :]
    i = nx - 1
    while i >= 0:
        j = i - 1 if i > 0 and t[i, i - 1] != 0.0 else i  # the diagonal block is rows j..i
        rhs = x[j : i + 1] + np.tensordot(t[j : i + 1, i + 1 :], x[i + 1 :], axes=1)
        if j == i:
            x[i] = rhs[0] / (s - t[i, i])[:, None]
        else:  # (s I - T_jj) x = rhs for the 2 x 2 block of a complex pair, by Cramer's rule
            a11, a22 = (s - t[j, j])[:, None], (s - t[i, i])[:, None]
            a12, a21 = -t[j, i], -t[i, j]
            det = a11 * a22 - a12 * a21
            x[j] = (a22 * rhs[0] - a12 * rhs[1]) / det
            x[i] = (a11 * rhs[1] - a21 * rhs[0]) / det
        i = j - 1
    y = np.einsum("oi,ifk->fok", c[:, :nx] @ z, x)
    y += c[None, :, nx : nx + 3] + s[:, None, None] * c[None, :, nx + 3 : nx + 6]
    y += (s * s)[:, None, None] * d[None, :, :INPUTS]
    return y


def tow_point_harmonics(system: System) -> tuple[Harmonic, ...]:
    """The tow point's motion from the vessel's RAOs in the system's sea (its realisation, Waves.realise), as
    harmonics along x, y, z of M on the straight course at the speed and heading at t = 0, each ramped in over the
    sea's ramp: a system with these as its [[ship.tow_point_motion]] and no [waves] moves its tow point as the
    vessel does (tests/sea check it against the compiled vessel motion) with no wave kinematics on the cable.
    Components at zero encounter frequency (a constant offset) are left out."""
    waves, motion = system.waves, system.ship.motion
    if waves is None or motion is None:
        raise ValueError("tow_point_harmonics(): the system needs [waves] and [ship.motion]")
    comp = waves.realise()
    env = system.environment
    k = wavenumber(comp.omega, math.inf if env.water_depth is None else env.water_depth, env.gravity)
    psi, speed = float(system.ship.heading(0.0)), float(system.ship.speed(0.0))
    beta = comp.direction - psi
    enc = comp.omega - k * speed * np.cos(beta)
    ref = motion.reference_point
    rx, ry = math.cos(psi) * ref[0] - math.sin(psi) * ref[1], math.sin(psi) * ref[0] + math.cos(psi) * ref[1]
    phase0 = k * (rx * np.cos(comp.direction) + ry * np.sin(comp.direction)) + comp.phase  # at t = 0
    x = tow_point_rao(motion, system.ship.tow_point, comp.omega, beta)  # (M, 3)
    out = []
    for i in range(len(comp.omega)):
        if abs(enc[i]) < 1e-12:
            continue
        for axis in range(3):
            amp = comp.amplitude[i] * abs(x[i, axis])
            if amp == 0.0:
                continue
            # a |X| cos(phase0 + arg X - w_e t) as A sin(|w_e| t + phase)
            lag = phase0[i] + np.angle(x[i, axis])
            phase = 0.5 * math.pi + (-lag if enc[i] > 0 else lag)
            period = 2.0 * math.pi / abs(enc[i])
            location = ("ship", "tow_point_motion", len(out))
            out.append(Harmonic(AXES[axis], float(amp), period, phase=math.remainder(phase, 2 * math.pi),
                                ramp=waves.ramp_time, location=location))  # fmt: skip
    return tuple(out)


def _frequency_grid(waves, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Frequencies (F,) rad/s, the wave variance each stands for (F,) m^2 (trapezoidal S dw; a regular wave:
    a^2 / 2 at its one frequency) and the density S (F,) m^2 s/rad (None for a regular wave)."""
    if waves.regular:
        return np.array([2.0 * math.pi / waves.period]), np.array([0.125 * waves.height**2]), None
    lo, hi = waves.band()
    omega = np.linspace(lo, hi, count)
    dw = np.full(count, (hi - lo) / (count - 1))
    dw[[0, -1]] *= 0.5
    density = np.asarray(waves.density(omega), dtype=np.float64)
    return omega, density * dw, density


def _directions(spreading: float | None) -> tuple[np.ndarray, np.ndarray]:
    """Directions about the mean (D,) rad and their weights (D,) summing to 1: the cos^n spreading on a
    trapezoidal grid over +-90 deg, or the mean direction alone (long-crested)."""
    if spreading is None:
        return np.zeros(1), np.ones(1)
    theta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, DIRECTIONS)
    w = np.cos(theta).clip(0.0) ** spreading
    w[[0, -1]] *= 0.5
    return theta, w / w.sum()
