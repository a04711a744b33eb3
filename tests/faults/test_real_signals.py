"""Real Ctrl-C (SIGINT) and SIGTERM sent to `tocabs run` processes (`python -m tocabs`, each its own
process, no hooks) at instants spread from the process's start through the import of its libraries,
the case's loading, the steady start and the kernels' loading into the time loop; and right after a
run has completed (its summary printed). Every process ends with exit 1 and one error line (exit 0
only when it had completed before the signal could act), never a traceback, "Exception ignored" or
exit 130, and the output path holds nothing or a file whose status is honest: "interrupted at t=..."
with the samples up to then, or "completed" with every sample.

A hostile test of the merged main found signals 5-6.5 s into such a run (the steady start of a
60-link case on a loaded machine) ending with exit 130 and no message (typer's own mapping of a
KeyboardInterrupt). The instants are wall-clock times after the start, so on a fast machine more of
them fall in the time loop and on a loaded one more before it; each phase is reached by some at any
load. The fast variant strikes 6 times (CI); the slow one 27 times, the two signals in turn, evenly
from 0.3 s to 1.3 times the instant at which a probe run of the same case on the same machine wrote
its file (its time loop began) plus 1 s: on a CI machine slower than this one the time loop began
after 7 s, so fixed instants can all fall before it. A signal in the first instants of the process
(about 0.05-0.12 s on a loaded 2-core machine), while Python itself starts (runpy, site, importlib)
and before the first line of tocabs runs, meets the interpreter's default handler (a traceback of
those frames): no tocabs code can run before it, so it is counted apart ("python start") and must
not be the only outcome.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tocabs.results import open_result

ROOT = Path(__file__).parents[2]
TOWED = ROOT / "examples" / "towed_body.toml"
DURATION = 20000.0  # s simulated: far longer than any strike (the towed body runs ~200x real time)
FAST = [(0.3, signal.SIGINT), (1.0, signal.SIGTERM), (1.8, signal.SIGINT), (2.7, signal.SIGTERM),
        (4.0, signal.SIGINT), (6.0, signal.SIGTERM)]  # fmt: skip
SLOW_STRIKES = 27


def _case(tmp_path: Path, duration: float) -> Path:
    """The towed body on 60 links from its steady tow at 8 kn (the steady start is part of the window)."""
    text = TOWED.read_text()
    for old, new in (('duration = "120 s"', f'duration = "{duration:g} s"'), ('start = "straight"', 'start = "steady"'),
                     ("links = 50", "links = 60"),
                     ('speed = [["0 s", "8 kn"], ["60 s", "8 kn"], ["70 s", "5 kn"]]', 'speed = "8 kn"')):  # fmt: skip
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / f"case_{duration:g}.toml"
    path.write_text(text)
    return path


def _start(case: Path, out: Path, quiet: bool = True) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    args = [sys.executable, "-m", "tocabs", "run", str(case), "-o", str(out), *(["-q"] if quiet else [])]
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def _check(proc: subprocess.Popen, out: Path, err: str, ended_first: bool, where: str, duration: float) -> str:
    """The exit, the message and the file of a struck process are honest; what it had reached."""
    code = proc.returncode
    if "Traceback" in err and "tocabs" not in err and not out.exists():  # Python's own start (runpy, site,
        return "python start"  # importlib), before the first line of tocabs runs: the interpreter's default
    assert "Traceback" not in err and "Exception ignored" not in err, (where, err)
    lines = err.strip().splitlines()
    assert code in (0, 1), (where, code, err)  # never 130 (typer's silent mapping) nor death by the signal
    if code == 0:
        assert not lines, (where, err)
    else:
        assert len(lines) == 1 and lines[0].startswith("error: ") and "interrupted" in lines[0], (where, err)
    if not out.exists():
        assert code == 1 and ("no results were written" in err or "nothing" in err), (where, err)
        return "no file"
    ds = open_result(out)
    status = ds.attrs["status"]
    if status == "completed":  # only a run whose time loop ended before the signal came
        assert float(ds.time[-1]) == duration, (where, status)
        assert (code == 0 and ended_first) or (code == 1 and "are complete" in err), (where, code, err)
        return "completed"
    assert code == 1 and status.startswith("interrupted at t="), (where, status)
    stopped = float(status.removeprefix("interrupted at t=").split(" ")[0])
    assert ds.sizes["time"] >= 1 and float(ds.time[-1]) <= stopped + 1e-9, (where, status)
    assert f"interrupted at t={stopped:g}" in err and f"results up to t={float(ds.time[-1]):g} s saved" in err, err
    assert np.isfinite(ds.tow_tension.values).all(), where
    return "in the time loop"


def _warm(tmp_path: Path) -> None:
    """Kernels compiled (cached) before the clock matters."""
    warm = _start(_case(tmp_path, 1.0), tmp_path / "warm.nc")
    assert warm.wait(timeout=600) == 0, warm.communicate()[1]


def _time_loop_start(tmp_path: Path) -> float:
    """Seconds from the start of a warm `tocabs run` of the hunted case to its file's appearing."""
    out = tmp_path / "probe.nc"
    proc = _start(_case(tmp_path, DURATION), out)
    start = time.monotonic()
    try:
        while not out.exists():
            assert proc.poll() is None and time.monotonic() - start < 300, "the probe run reached no time loop"
            time.sleep(0.05)
        return time.monotonic() - start
    finally:
        proc.kill()
        proc.communicate()


def _hunt(tmp_path: Path, strikes: list[tuple[float, int]]) -> dict[str, int]:
    case = _case(tmp_path, DURATION)
    reached: dict[str, int] = {}
    for n, (delay, sig) in enumerate(strikes):
        out = tmp_path / f"strike_{n}.nc"
        proc = _start(case, out)
        try:
            time.sleep(delay)
            ended_first = proc.poll() is not None
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=120)
        finally:
            if proc.poll() is None:
                proc.kill()
        where = f"{signal.Signals(sig).name} at {delay:g} s"
        phase = _check(proc, out, err, ended_first, where, DURATION)
        reached[phase] = reached.get(phase, 0) + 1
    return reached


def test_signals_spread_over_the_start_of_a_run(tmp_path: Path) -> None:
    _warm(tmp_path)
    reached = _hunt(tmp_path, FAST)
    assert reached.get("no file", 0) >= 1, reached  # the 0.3 s strike lands while Python imports: never a file


@pytest.mark.slow
def test_signals_every_quarter_second(tmp_path: Path) -> None:
    _warm(tmp_path)
    last = 1.3 * _time_loop_start(tmp_path) + 1.0
    signals = [signal.SIGINT, signal.SIGTERM]
    reached = _hunt(tmp_path, [(float(t), signals[k % 2]) for k, t in enumerate(np.linspace(0.3, last, SLOW_STRIKES))])
    assert reached.get("no file", 0) >= 1 and reached.get("in the time loop", 0) >= 1, reached
    assert reached.get("python start", 0) <= 2, reached  # at most the first strikes (0.3 s, either signal)


def test_a_signal_right_after_the_run_completed(tmp_path: Path) -> None:
    """Sent as soon as the summary line is printed (the process is then closing its file and exiting):
    exit 1 saying the results are complete, or 0 if the process had already exited; the file is
    complete either way."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        out = tmp_path / f"done_{sig}.nc"
        proc = _start(_case(tmp_path, 20.0), out, quiet=False)
        try:
            summary = proc.stdout.readline()  # blocks until the run has completed and its file is final
            assert summary.startswith("completed"), summary
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=120)
        finally:
            if proc.poll() is None:
                proc.kill()
        assert "Traceback" not in err and "Exception ignored" not in err, err
        assert proc.returncode in (0, 1), (proc.returncode, err)
        assert _check(proc, out, err, proc.returncode == 0, signal.Signals(sig).name, 20.0) == "completed"
