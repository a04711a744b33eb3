"""The paper's example (Kamman & Huston, "Numerical Simulations", Figs. 6-9) as ``tocabs demo`` runs it.

The packaged case ``kamman_huston_fig6.toml`` pays out 50 ft at 2 ft/s from the steady tow at 12 kn.
The demo runs the paper's three pay-out speeds (the case's schedule scaled to 2, 4 and 6 ft/s) and
draws the analogues of the paper's Figs. 7-9 (the three runs overlaid) and a side view of the system
before and after the pay-out.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from importlib.resources import files

import xarray as xr
from matplotlib import rcParams
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from tocabs.analysis.simulate import Result, simulate
from tocabs.case import load_case_text
from tocabs.model import System
from tocabs.plot import plot_timeseries
from tocabs.plot.figures import AXIS_LABELS, draw_shape, upper_nodes
from tocabs.plot.style import display_scale

DEMO_CASE = "kamman_huston_fig6.toml"
RATES = (2.0, 4.0, 6.0)  # ft/s, the paper's three pay-out speeds
FT = 0.3048  # m
LBF = 4.4482216152605  # N
BODY = "depressor"  # the paper's towed body 1
PAPER_NAMES = {"depressor": "body 1 (depressor)", "sensor": "body 2"}
FIGURES = ("fig7_tow_tension", "fig8_body1_pitch", "fig9_body1_depth", "fig6_side_view")  # by :func:`figures`


def run_file(rate: float) -> str:
    """The file of the run at pay-out speed ``rate`` ft/s."""
    return f"payout_{rate:g}ftps.nc"


def output_files(rates_ft_s: tuple[float, ...] = RATES) -> list[str]:
    """The files the demo writes: a run per pay-out speed, then each figure as PNG."""
    return [run_file(r) for r in rates_ft_s] + [f"{name}.png" for name in FIGURES]


def paper_case() -> tuple[System, str]:
    """The packaged example (the 2 ft/s run) as a system, and its case text."""
    text = (files("tocabs") / "examples" / DEMO_CASE).read_text(encoding="utf-8")
    return load_case_text(text, source=DEMO_CASE), text


def with_rate(system: System, rate: float) -> System:
    """``system`` with its pay-out schedule scaled so that its fastest pay-out is ``rate`` m/s."""
    schedule = system.payout.rate
    peak = max(abs(v) for v in schedule.values)
    values = tuple(v * rate / peak for v in schedule.values)
    return replace(system, payout=replace(system.payout, rate=replace(schedule, values=values)))


def run_rates(system: System, text: str, rates_ft_s: tuple[float, ...] = RATES) -> dict[float, Result]:
    """Run ``system`` with each pay-out speed (ft/s), from its start (the case's: the steady tow).

    Each run's ``case`` attribute is ``text`` with a closing comment on the speed the demo set.
    """
    note = "\n# tocabs demo: payout.rate scaled to {:g} ft/s.\n"
    return {rate: simulate(with_rate(system, rate * FT), case_text=text + note.format(rate)) for rate in rates_ft_s}


def paid_out(ds: xr.Dataset, cable: str = "main") -> float:
    """Cable paid out during a run (its result dataset), m."""
    length = ds["cable_length"].sel(cable=cable).values
    return float(length[-1] - length[0])


def figures(runs: Mapping[float, Result], stop: float) -> dict[str, Figure]:
    """The paper's Figs. 7-9 for the runs by pay-out speed (ft/s), and a side view; ``stop``: end of pay-out, s."""
    datasets = [r.dataset for r in runs.values()]
    labels = [f"{rate:g} ft/s ({paid_out(r.dataset) / FT:.0f} ft)" for rate, r in runs.items()]
    body, pitch = {"body": BODY}, {"body": BODY, "angle": "pitch"}
    specs = [  # file, variable, selection, title, axis label, paper unit and factor from SI
        (FIGURES[0], "tow_tension", {}, "Tension at the ship (paper Fig. 7)", "tension", ("lbf", 1 / LBF)),
        (FIGURES[1], "body_euler", pitch, "Pitch of towed body 1 (paper Fig. 8)", "pitch, nose up", None),
        (FIGURES[2], "body_depth", body, "Depth of towed body 1 (paper Fig. 9)", "depth", ("ft", 1 / FT)),
    ]
    out = {}
    for name, var, select, title, what, paper in specs:
        fig = Figure(figsize=(8, 4.5), layout="constrained")
        ax = fig.subplots()
        plot_timeseries(datasets, var, select=select, labels=labels, ax=ax)
        ax.axvspan(0.0, stop, color="0.93", zorder=0)
        ax.text(stop / 2, 0.03, "pay-out", transform=ax.get_xaxis_transform(), ha="center", color="0.35")
        scale, units = display_scale([ds[var].sel(select) for ds in datasets])  # as plot_timeseries drew them
        ax.set(title=title, xlabel="time since the pay-out started (s)", ylabel=f"{what} ({units})")
        ax.legend(title="pay-out speed (paid out)")
        if paper is not None:
            unit, k = paper
            k /= scale  # from the drawn unit to the paper's
            ax.secondary_yaxis("right", functions=(lambda v, k=k: v * k, lambda v, k=k: v / k)).set_ylabel(
                f"{what} ({unit})"
            )
        out[name] = fig
    out[FIGURES[3]] = _side_view(runs, labels)
    return out


def _side_view(runs: Mapping[float, Result], labels: list[str]) -> Figure:
    """Cable and bodies in the x-z plane of M at the start (all runs alike) and at the end of each run."""
    fig = Figure(figsize=(9, 4.8), layout="constrained")
    ax = fig.subplots()
    first = next(iter(runs.values())).dataset
    _shape(ax, first, 0, "0.5", "before the pay-out (t = 0 s)", "--")
    for name, (x, _, z) in zip(first["body"].values, first["body_position"].values[0], strict=True):
        label = PAPER_NAMES.get(str(name), str(name))
        ax.annotate(label, (x, z), textcoords="offset points", xytext=(8, -10), fontsize="small")
    colours = rcParams["axes.prop_cycle"].by_key()["color"]  # as in the time series
    for result, label, colour in zip(runs.values(), labels, colours, strict=False):
        ds = result.dataset
        _shape(ax, ds, -1, colour, f"after {label}, t = {float(ds['time'][-1]):g} s", "-")
    ax.plot([0.0], [0.0], "k^", markersize=8, label="tow point")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.invert_yaxis()
    ax.set(xlabel=AXIS_LABELS["x"], ylabel=AXIS_LABELS["z"], title="Side view: cable and towed bodies (paper Fig. 6)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper left")
    return fig


def _shape(ax: Axes, ds: xr.Dataset, k: int, colour: str, label: str, style: str) -> None:
    """Links and bodies of sample ``k`` of a run in the x-z plane."""
    nodes, bodies = ds["node_position"].values[k], ds["body_position"].values[k]
    draw_shape(ax, nodes, bodies, upper_nodes(ds), colour=colour, label=label, style=style, width=1.4)
