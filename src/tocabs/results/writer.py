"""netCDF files of results: a whole dataset (``write_netcdf``), or written while the run goes on
(``IncrementalWriter``): every chunk of outputs is appended to the file and the file is closed again,
so a run that is interrupted, killed or crashes leaves a readable file with every output step
computed so far. Its ``status`` attribute says "incomplete ..." until the run ends (the caller's
text, tocabs.analysis.status.Status.incomplete)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import h5netcdf
import numpy as np
import xarray as xr


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to a netCDF4 file (h5netcdf engine); returns the path."""
    path = Path(path)
    ds.to_netcdf(path, engine="h5netcdf")
    return path


class IncrementalWriter:
    """Appends time slices of result datasets (same variables, ``time`` first) to one netCDF file.

    ``running(t)``: the file's status while the run goes on, t (s) the time of the last output in it.
    """

    def __init__(self, path: str | Path, running: Callable[[float], object]) -> None:
        self.path = Path(path)
        self.running = running
        self.started = False

    def append(self, chunk: xr.Dataset) -> None:
        """Add the time steps of ``chunk`` (a dataset made by tocabs.results.dataset.make_dataset)."""
        if chunk.sizes.get("time", 0) == 0:
            return
        last = float(chunk.time.values[-1])
        if not self.started:
            first = chunk.copy()
            first.attrs["status"] = str(self.running(last))
            self.path.parent.mkdir(parents=True, exist_ok=True)
            first.to_netcdf(self.path, engine="h5netcdf", unlimited_dims=["time"])
            self.started = True
            return
        with h5netcdf.File(self.path, "a") as f:
            n0 = f.dimensions["time"].size
            n1 = n0 + chunk.sizes["time"]
            f.resize_dimension("time", n1)
            for name, var in chunk.variables.items():
                if var.dims and var.dims[0] == "time":
                    f.variables[name][n0:n1, ...] = np.asarray(var.values, dtype=f.variables[name].dtype)
            f.attrs["status"] = str(self.running(last))

    def finish(self, final: xr.Dataset) -> None:
        """Write the final attributes (status, statistics) and coordinates that changed during the run."""
        if not self.started:
            final.to_netcdf(self.path, engine="h5netcdf", unlimited_dims=["time"])
            return
        with h5netcdf.File(self.path, "a") as f:
            for name, coord in final.variables.items():  # coordinates and per-link summaries
                if "time" not in coord.dims and name in f.variables and coord.dtype.kind == "f":
                    f.variables[name][...] = coord.values
            for key, value in final.attrs.items():
                f.attrs[key] = value
