"""The striking side of the kill and interrupt hunts (tests/faults/test_kill_and_interrupt.py), run as
its own process so that it forks from a single-threaded, pre-imported, pre-compiled parent whatever
the test session holds:

    python tests/faults/hunt.py CASE.toml DURATION SIGNAL TRIES SEED OUT_DIR

Each try forks a run of the case writing OUT_DIR/try_K.nc and sends SIGNAL at a point chosen by the
seed, in one of three modes: "early" (a random instant in the run's first EARLY_SPAN s: loading, the
steady start, compilation, the file's creation), "inside" (as soon as the file has grown K times: inside
an append, before its commit) and "after" (a random time within one commit interval after the K-th
growth). The strikes are placed by what the file shows, not by the clock, so they land in the same
places on a fast or a loaded machine. One JSON line per try goes to stdout: the mode, K, the child's
exit code or killing signal, the time steps committed when the signal was sent (read from the file's
header) and the CPU time (s) the child used after the signal. (The file grows page by page within one
append, so K growths are not K appends: what the file had committed is read, not inferred.)

Signals are blocked across each fork and unblocked by the child once it runs its own code: a signal
that arrives while CPython runs its after-fork hooks is otherwise printed as "Exception ignored" and
dropped (CPython, not tocabs), and that child would run to its end.
"""

from __future__ import annotations

import json
import os
import random
import signal
import sys
import time
import traceback
from pathlib import Path

import tocabs
import tocabs.analysis.simulate as simulate_module

COMMIT_EVERY = 0.02  # s of wall time between commits in the forked runs (a try crosses many commits)
EARLY_SPAN = 0.05  # s: the span of the early strikes
GROWTH_WAIT = 120.0  # s: the longest wait for the file to grow (a run that never writes fails the hunt)
TICK = os.sysconf("SC_CLK_TCK")


def fork_run(system: tocabs.System, path: Path) -> int:
    """Start a run writing ``path`` in a forked child; its exit code: 0 completed, 3 interrupted, 4 other."""
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    pid = os.fork()
    if pid != 0:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        return pid
    code = 4  # the child: never return into the parent's loop
    try:
        signal.signal(signal.SIGTERM, signal.default_int_handler)  # as the command line does
        simulate_module.CHUNK_WALL_TARGET_WRITING = COMMIT_EVERY
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        result = tocabs.simulate(system, output=path)
        code = 0 if result.ok else 3 if result.status.outcome is tocabs.Outcome.INTERRUPTED else 4
    except BaseException:
        path.with_suffix(".err").write_text(traceback.format_exc())
    finally:
        os._exit(code)


def cpu_time(pid: int) -> float:
    """CPU time (s) the process ``pid`` has used so far (user + system, /proc/PID/stat)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def committed(path: Path) -> int:
    """The record count of the file's header (bytes 4-8 of netCDF classic, big-endian): the time steps
    committed so far; 0 without a file."""
    try:
        with open(path, "rb") as f:
            head = f.read(8)
    except FileNotFoundError:
        return 0
    return int.from_bytes(head[4:8], "big") if len(head) == 8 else 0


def strike(pid: int, path: Path, sig: int, mode: str, k: int, rng: random.Random) -> dict:
    """Wait for the strike point of ``mode``, send ``sig`` and wait for the child's end."""
    if mode == "early":
        time.sleep(rng.uniform(0.0, EARLY_SPAN))
    else:
        deadline, size, grown = time.monotonic() + GROWTH_WAIT, -1, 0
        while grown < k:
            if time.monotonic() > deadline:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                raise SystemExit(f"{path}: the file grew {grown} times in {GROWTH_WAIT:g} s, expected {k}")
            now = path.stat().st_size if path.exists() else -1
            if size >= 0 and now > size:
                grown += 1
            size = now
            time.sleep(0.0002)
        if mode == "after":
            time.sleep(rng.uniform(0.0, COMMIT_EVERY))
    seen = committed(path)
    try:
        before = cpu_time(pid)
    except (OSError, IndexError):  # already gone (it cannot end on its own: its run is far too long)
        before = float("nan")
    os.kill(pid, sig)
    _, status, usage = os.wait4(pid, 0)
    code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else None
    killed_by = os.WTERMSIG(status) if os.WIFSIGNALED(status) else None
    cpu_after = usage.ru_utime + usage.ru_stime - before
    return {"mode": mode, "k": k, "seen": seen, "code": code, "signal": killed_by, "cpu_after": cpu_after}


def main(case: str, duration: str, sig: str, tries: str, seed: str, out_dir: str) -> None:
    system = tocabs.load_case(case)
    tocabs.simulate(system.with_settings(duration=1.0))  # compiled here: the children start at once
    system = system.with_settings(duration=float(duration))
    rng = random.Random(int(seed))
    for n in range(int(tries)):
        mode = rng.choice(["early", "inside", "inside", "after", "after"])
        k = rng.randint(1, 8)
        path = Path(out_dir) / f"try_{n}.nc"
        record = strike(fork_run(system, path), path, int(sig), mode, k, rng)
        print(json.dumps({"path": str(path), **record}), flush=True)


if __name__ == "__main__":
    main(*sys.argv[1:])
