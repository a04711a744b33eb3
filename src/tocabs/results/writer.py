"""netCDF files of results (tocabs.results.ncfile): a whole dataset (``write_netcdf``), or written while
the run goes on (``IncrementalWriter``): each chunk of outputs is appended and committed, so a run
that is interrupted, killed, crashes or fills the disk leaves a readable file with every output step
up to its last commit. Its ``status`` attribute says "incomplete ..." until the run ends (the
caller's text, tocabs.analysis.status.Status.incomplete); the statistics attributes are those of the
run so far."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from tocabs.results.dataset import went_slack
from tocabs.results.ncfile import RecordFile, write_dataset

STATS = ("n_steps", "n_rejected", "n_rhs", "n_remesh", "max_constraint_drift", "wall_time")
MUTABLE = (*STATS, "slack_links")  # attributes each commit rewrites (the rest are the template's)


def write_netcdf(ds: xr.Dataset, path: str | Path, *, overwrite: bool = False) -> Path:
    """Write ``ds`` whole (netCDF classic, created atomically); an existing file is refused unless
    ``overwrite``, and the folder must exist. Returns the path."""
    return write_dataset(ds, path, overwrite=overwrite)


class IncrementalWriter:
    """The results file of one run at ``path``, created at once (status ``status``) from ``template``
    (the run's dataset with no time steps); ``overwrite``: replace an existing file, else refuse."""

    def __init__(self, path: str | Path, template: xr.Dataset, status: str, *, overwrite: bool = False) -> None:
        self.file = RecordFile(path, template, status, dict.fromkeys(MUTABLE, float("nan")), overwrite=overwrite)
        self.path = self.file.path
        self.slack = np.zeros(template.sizes["link"], bool)  # links that went slack in the rows so far

    def append(self, chunk: xr.Dataset, status: str, stats: dict[str, float]) -> None:
        """Add the time steps of ``chunk`` (made by tocabs.results.dataset.make_dataset) and commit them."""
        self.file.append(chunk)
        self.slack |= went_slack(chunk)
        self.file.commit(status, {**stats, "slack_links": int(self.slack.sum())})

    def finish(self, final: xr.Dataset, status: str, stats: dict[str, float]) -> None:
        """The final status, statistics and the time-independent values that changed during the run
        (feed-mode arc lengths, per-link slack summaries) from ``final``; closes the file."""
        changing = [k for k in self.file.fixed if k in final.variables and final[k].dtype.kind == "f"]
        self.file.set_fixed(final, changing)  # a refused write leaves the file open for abandon()
        self.file.commit(status, {**stats, "slack_links": int((self.slack | went_slack(final)).sum())})
        self.file.close()

    def abandon(self, status: str, stats: dict[str, float]) -> None:
        """After a refused write (a full disk): forget the records not committed and write only the status
        and statistics, in place in the header (no new space needed); closes the file."""
        try:
            self.file.pending = 0
            self.file.commit(status, {**stats, "slack_links": int(self.slack.sum())})
        finally:
            self.file.close()
