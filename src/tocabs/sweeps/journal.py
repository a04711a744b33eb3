"""The record of finished points beside a sweep's output: one JSON line per point, appended as each
point finishes, so an interrupted or killed sweep keeps them and ``--resume`` computes only the rest.

``SWEEP.nc.points``: a header line (the case, the sweep, the task) then ``{"index": i, "status": ...,
"values": {...}}`` lines. Floats are written by Python's repr, so they read back bit-identical. Each
line is flushed to the operating system as it is written (it survives the death of the process, not a
power cut). A truncated last line (the process died while writing it) is ignored on reading.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import IO, Any

from tocabs.sweeps.spec import SweepError

SUFFIX = ".points"
FORMAT = "tocabs-sweep-points/1"


def journal_path(output: Path) -> Path:
    return output.with_name(output.name + SUFFIX)


class Journal:
    """Appends finished points to ``path``; ``done`` holds those already there (resume)."""

    def __init__(self, path: Path, header: dict[str, Any], resume: bool) -> None:
        self.path = path
        self.done: dict[int, dict[str, Any]] = {}
        done = _read(path, header) if resume and path.exists() else None
        if done is not None:
            self.done = done
            self._file: IO[str] = path.open("a", encoding="utf-8")
        else:
            self._file = path.open("w", encoding="utf-8")
            self._write({"format": FORMAT, **header})

    def add(self, index: int, result: dict[str, Any]) -> None:
        self.done[index] = result
        self._write({"index": index, **result})

    def _write(self, record: dict[str, Any]) -> None:
        self._file.write(json.dumps(record, separators=(",", ":"), default=str) + "\n")
        self._file.flush()

    def close(self) -> None:
        self._file.close()

    def remove(self) -> None:
        self.close()
        self.path.unlink(missing_ok=True)


def _read(path: Path, header: dict[str, Any]) -> dict[int, dict[str, Any]] | None:
    """The points recorded in ``path`` (None if it holds not even its header line)."""
    text = path.read_text(encoding="utf-8")
    whole = text[: text.rfind("\n") + 1]
    if whole != text:  # cut the partial last line, so that appended lines start on a line of their own
        path.write_text(whole, encoding="utf-8")
    lines = whole.split("\n")
    if not whole:
        return None
    try:
        first = json.loads(lines[0])
    except json.JSONDecodeError:
        first = None
    if not isinstance(first, dict) or first.get("format") != FORMAT:
        raise SweepError("--resume", f"{path} is not a record of sweep points; delete it or drop --resume")
    if {k: v for k, v in first.items() if k != "format"} != json.loads(json.dumps(header, default=str)):
        raise SweepError(
            "--resume",
            f"the points in {path} belong to another sweep (its case, values or computation differ); "
            "delete it or drop --resume to start afresh",
        )
    done = {}
    for line in filter(None, lines[1:]):
        record = json.loads(line)
        done[record.pop("index")] = record
    return done
