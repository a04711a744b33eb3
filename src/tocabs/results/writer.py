"""Results written while the run goes on (tocabs.results.ncfile.RecordFile): each chunk of outputs is
appended and committed, so a run that is interrupted, killed, crashes or fills the disk leaves a
readable file with every output step up to its last commit. Its ``status`` attribute says
"incomplete ..." until the run ends; the statistics attributes are those of the run so far."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from tocabs.results.ncfile import RecordFile

STATS = ("n_steps", "n_rejected", "n_rhs", "n_remesh", "max_constraint_drift", "wall_time")
CHANGING_COORDS = ("link_arc", "node_arc")  # feed mode: arc lengths at the end of the run


class IncrementalWriter:
    """The results file of one run at ``path``, created at once (status ``status``) from ``template``
    (the run's dataset with no time steps); ``overwrite``: replace an existing file, else refuse."""

    def __init__(self, path: str | Path, template: xr.Dataset, status: str, *, overwrite: bool = False) -> None:
        self.file = RecordFile(path, template, status, dict.fromkeys(STATS, float("nan")), overwrite=overwrite)
        self.path = self.file.path

    def append(self, chunk: xr.Dataset, status: str, stats: dict[str, float]) -> None:
        """Add the time steps of ``chunk`` (made by tocabs.results.dataset.make_dataset) and commit them."""
        self.file.append(chunk)
        self.file.commit(status, stats)

    def finish(self, final: xr.Dataset, status: str, stats: dict[str, float]) -> None:
        """The final status, statistics and the coordinates that changed during the run; closes the file."""
        try:
            self.file.set_fixed(final, [c for c in CHANGING_COORDS if c in self.file.fixed])
            self.file.commit(status, stats)
        finally:
            self.file.close()

    def discard(self) -> None:
        """Remove the file (nothing was computed: an interrupt before the first output)."""
        self.file.close()
        self.path.unlink(missing_ok=True)
