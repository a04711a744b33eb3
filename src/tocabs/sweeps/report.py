"""The lines `tocabs sweep` prints about Monte Carlo draws: each summary's mean over the draws and its
standard error (the ``NAME_draw_mean`` and ``NAME_draw_sem`` variables of tocabs.sweeps.dataset)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from tocabs.sweeps.evaluate import COMPLETED
from tocabs.sweeps.spec import DRAW


def draw_summary(ds: xr.Dataset) -> list[str]:
    """For a sweep whose one dimension is ``draw``: a heading and one line per summary (and body, cable
    or mode), "NAME: mean ± standard error UNIT"; a single line pointing to the variables when the draws
    share the sweep with other dimensions; nothing without draws."""
    dims = ds["status"].dims
    if DRAW not in dims:
        return []
    if len(dims) > 1:
        return ["mean and standard error over the draws of each point: NAME_draw_mean, NAME_draw_sem in the file"]
    n = int((ds["status"] == COMPLETED).sum())
    lines = [f"over {n} completed draws, mean ± standard error s/sqrt(n):"]
    for name in ds.data_vars:
        if not name.endswith("_draw_mean"):
            continue
        base = name[: -len("_draw_mean")]
        mean, sem = ds[name], ds[f"{base}_draw_sem"]
        unit = mean.attrs.get("units", "")
        unit = "" if unit in ("", "1") else f" {unit}"
        if mean.ndim == 0:
            lines.append(f"  {base}: {_g(mean.item())} ± {_g(sem.item())}{unit}")
            continue
        (dim,) = mean.dims
        for label, m, s in zip(mean[dim].values, mean.values, sem.values, strict=True):
            lines.append(f"  {base}[{label}]: {_g(m)} ± {_g(s)}{unit}")
    return lines


def _g(value: float) -> str:
    return "nan" if not np.isfinite(value) else f"{value:.4g}"
