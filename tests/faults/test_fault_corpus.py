"""The fault corpus of issue 12: each input or fault that once gave a traceback, lost results or a
lying file now gives one paragraph and exit 2 (bad input) or 1 (failed run), and any results file
says what it holds. Commands run in this process through the console entry point ``main()``."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import tocabs
import tocabs.case
import tocabs.cli.main
from _support import moordyn_cases as mc
from tocabs import Section
from tocabs.cli.main import main

ROOT = Path(__file__).parents[2]
TOWED = ROOT / "examples" / "towed_body.toml"


def _tocabs(capsys, *args: object) -> tuple[int, str]:
    """Run the command line in this process: (exit code, stderr)."""
    argv = sys.argv
    sys.argv = ["tocabs", *map(str, args)]
    try:
        main()
        code = 0
    except SystemExit as e:
        code = int(e.code or 0)
    finally:
        sys.argv = argv
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


def _case(tmp_path: Path, name: str, *changes: tuple[str, str]) -> Path:
    text = TOWED.read_text().replace('duration = "120 s"', 'duration = "2 s"')
    for old, new in changes:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def _one_error(err: str) -> str:
    lines = [line for line in err.splitlines() if line.startswith("error: ")]
    assert lines, err
    return lines[-1]


ABSURD = {  # a model built in Python may hold what no case file can give (docs/case-file.md, "Bounds")
    "huge_cable": (('length = "300 ft", links = 50', 'length = "1e300 m", links = 5'),  # tension inf
                   lambda s: replace(s, cables=(replace(s.cables[0], sections=(Section("armored", 1e300, 5),)),))),
    "heavy_body": (('mass = "200 kg"', 'mass = "1e30 kg"'),  # a division by zero in the kernels
                   lambda s: replace(s, bodies=(replace(s.bodies[0], mass=1e30),))),
    "light_cable": (('mass_per_length = "1.2 lb/ft"', 'mass_per_length = "1e-30 kg/m"'),
                    lambda s: replace(s, cable_types=(replace(s.cable_types[0], mass_per_length=1e-30),))),
}  # fmt: skip


@pytest.mark.parametrize("name", ABSURD)
def test_nonfinite_runs_fail_honestly(capsys, tmp_path: Path, monkeypatch, name: str) -> None:
    """Values that once ran to infinite tensions or divisions by zero: a case file giving them is refused
    (exit 2, its bounds), and the model built in Python fails its run honestly (exit 1, finite samples)."""
    change, build = ABSURD[name]
    case = _case(tmp_path, name, change)
    out = tmp_path / "out.nc"
    code, err = _tocabs(capsys, "run", case, "-o", out, "-q")
    assert code == 2 and ("beyond any physical" in err or "too small to be physical" in err), err
    assert not out.exists()
    plain = _case(tmp_path, "plain")
    absurd = build(tocabs.load_case(plain))
    monkeypatch.setattr(tocabs.cli.main, "load_case_data", lambda *a, **k: absurd)
    code, err = _tocabs(capsys, "run", plain, "-o", out, "-q")
    assert code == 1
    assert "non-finite" in _one_error(err)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"].startswith("failed at t=")
        assert "non-finite" in ds.attrs["status"]
        assert (abs(ds.tow_tension.values) < float("inf")).all()


@pytest.mark.parametrize("command", ["steady", "modes", "run"])
@pytest.mark.parametrize("encoding", ["utf-16", "binary"])
def test_unreadable_case_file_is_bad_input(capsys, tmp_path: Path, command: str, encoding: str) -> None:
    case = tmp_path / "case.toml"
    if encoding == "binary":
        case.write_bytes(bytes(range(256)) * 4)
    else:
        case.write_text(TOWED.read_text(), encoding=encoding)
    args = [command, case] + (["-o", tmp_path / "out.nc"] if command != "modes" else [])
    code, err = _tocabs(capsys, *args)
    assert code == 2
    assert f"cannot read {case}" in _one_error(err)
    assert not (tmp_path / "out.nc").exists()


@pytest.mark.parametrize("content", [b"\x89HDF\r\n\x1a\n" + b"\0" * 100, b"CDF\x02garbage", b'title = "x"\n'])
def test_animate_a_file_that_is_not_a_result_is_bad_input(capsys, tmp_path: Path, content: bytes) -> None:
    bad = tmp_path / "bad.nc"
    bad.write_bytes(content)
    code, err = _tocabs(capsys, "animate", bad, "-o", tmp_path / "a.gif")
    assert code == 2
    assert f"cannot read the results file {bad}" in _one_error(err)


def test_deeply_nested_arrays_are_bad_input(capsys, tmp_path: Path) -> None:
    case = _case(tmp_path, "nested", ('heading = "0 deg"', 'heading = ' + "[" * 5000 + "]" * 5000))
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc")
    assert code == 2
    assert "nested too deeply" in _one_error(err)


def test_a_byte_order_mark_is_read(capsys, tmp_path: Path) -> None:
    case = tmp_path / "bom.toml"
    case.write_bytes(b"\xef\xbb\xbf" + _case(tmp_path, "plain").read_bytes())
    code, err = _tocabs(capsys, "run", case, "-o", tmp_path / "out.nc", "-q")
    assert code == 0, err


def test_existing_output_is_refused_without_force(capsys, tmp_path: Path) -> None:
    out = tmp_path / "notes.nc"
    out.write_text("my notes, not a result")
    case = _case(tmp_path, "case")
    for command in ("run", "steady"):
        code, err = _tocabs(capsys, command, case, "-o", out)
        assert code == 2
        assert "exists; give --force" in _one_error(err)
        assert out.read_text() == "my notes, not a result"
    code, err = _tocabs(capsys, "run", case, "-o", out, "-q", "--force")
    assert code == 0, err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"] == "completed"


def test_missing_output_folder_is_refused(capsys, tmp_path: Path) -> None:
    case = _case(tmp_path, "case")
    for command in ("run", "steady"):
        code, err = _tocabs(capsys, command, case, "-o", tmp_path / "nowhere" / "out.nc")
        assert code == 2
        assert f"the folder {tmp_path / 'nowhere'} of the output" in _one_error(err)
        assert not (tmp_path / "nowhere").exists()


def test_every_file_output_follows_the_overwrite_policy(capsys, tmp_path: Path) -> None:
    """view, export (--csv and --vtk), import-moordyn and sweep refuse an existing output without --force
    (leaving it as it was) and a missing folder, before any work; with --force they replace it."""
    case = _case(tmp_path, "case")
    result = tmp_path / "result.nc"
    assert _tocabs(capsys, "run", case, "-o", result, "-q")[0] == 0
    (tmp_path / "md").mkdir()
    moordyn = mc.moordyn_input(mc.TOWED, tmp_path / "md")
    vtk = tmp_path / "vtk"
    vtk.mkdir()
    (vtk / "cable.pvd").write_text("kept")
    outputs = {
        "view": (["view", result, "-o"], tmp_path / "r.html"),
        "export --csv": (["export", result, "--csv"], tmp_path / "r.csv"),
        "export --vtk": (["export", result, "--vtk"], vtk),
        "sweep": (["sweep", case, "--set", "ship.speed=2,3kn", "--jobs", "1", "-o"], tmp_path / "s.nc"),
        "import-moordyn": (["import-moordyn", moordyn, "-o"], tmp_path / "m.toml"),
    }
    for name, (args, out) in outputs.items():
        if not out.exists():
            out.write_text("kept")
        code, err = _tocabs(capsys, *args, out, "-q")
        assert code == 2, name
        assert "give --force" in _one_error(err), name
        assert (out / "cable.pvd" if out.is_dir() else out).read_text() == "kept", name
        code, err = _tocabs(capsys, *args, out, "-q", "--force")
        assert code == 0, (name, err)
        missing = tmp_path / "nowhere" / out.name
        code, err = _tocabs(capsys, *args, missing, "-q")
        assert code == 2 and "does not exist (create it first)" in _one_error(err), name
        assert not (tmp_path / "nowhere").exists(), name


def test_python_api_overwrite_policy(tmp_path: Path) -> None:
    system = tocabs.load_case(_case(tmp_path, "case"))
    out = tmp_path / "r.nc"
    out.write_text("old")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        tocabs.simulate(system, output=out)
    result = tocabs.simulate(system, output=out, overwrite=True)
    with pytest.raises(FileExistsError):
        result.to_netcdf(out)
    result.to_netcdf(out, overwrite=True)
    with pytest.raises(FileNotFoundError):
        result.to_netcdf(tmp_path / "nowhere" / "r.nc")


def test_a_stale_file_never_outlives_the_start_of_a_new_run(tmp_path: Path) -> None:
    """A run with overwrite, killed before its first write (here: as its time loop is entered), leaves no
    file rather than the previous run's completed file."""
    system = tocabs.load_case(_case(tmp_path, "case"))
    out = tmp_path / "r.nc"
    tocabs.simulate(system.with_settings(duration=1.0), output=out)
    pid = os.fork()
    if pid == 0:
        try:
            import tocabs.analysis.simulate as sm

            sm.Run.execute = lambda self, **kw: os.kill(os.getpid(), signal.SIGKILL)
            tocabs.simulate(system, output=out, overwrite=True)
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    assert os.WIFSIGNALED(status)
    assert not out.exists()


def test_help_shows_the_controllers_table_name(capsys) -> None:
    argv = sys.argv
    sys.argv = ["tocabs", "run", "--help"]
    try:
        with pytest.raises(SystemExit):
            main()
    finally:
        sys.argv = argv
    assert "[[controllers]]" in capsys.readouterr().out  # not eaten as console markup


def test_ctrl_c_with_a_long_output_interval_stops_at_once(tmp_path: Path) -> None:
    """SIGINT one second into the time loop of a run whose next output is 50 000 s of simulated time
    away: the run stops within one integration step (bound: 20 s on a loaded CI machine; before, it
    ran on to the next output), exits 1 and keeps the sample at t = 0."""
    out = tmp_path / "long.nc"
    cmd = [sys.executable, "-m", "tocabs", "run", str(TOWED), "-o", str(out), "--duration", "100000 s",
           "--output-interval", "50000 s", "-q"]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, env=env)
    try:
        deadline = time.monotonic() + 300
        while not out.exists() and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
        time.sleep(1.0)
        proc.send_signal(signal.SIGINT)
        sent = time.monotonic()
        _, err = proc.communicate(timeout=60)
        latency = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 1, err
    assert latency < 20.0
    assert "Traceback" not in err and "interrupted at t=" in err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"].startswith("interrupted at t=")
        assert ds.sizes["time"] == 1


def _mount_tmpfs(path: Path, size: str) -> bool:
    if shutil.which("mount") is None or os.geteuid() != 0:
        return False
    path.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    return done.returncode == 0


def test_disk_full(capsys, tmp_path: Path) -> None:
    """A 200 KiB filesystem fills during the run: exit 1 with the reason, and the file holds every
    output up to the last commit, readable, its status saying the run failed writing it."""
    disk = tmp_path / "disk"
    if not _mount_tmpfs(disk, "200k"):
        pytest.skip("mounting a small tmpfs needs root and the mount command (not available here)")
    try:
        out = disk / "out.nc"
        code, err = _tocabs(capsys, "run", TOWED, "-o", out, "--duration", "100 s", "-q")
        assert code == 1
        assert "No space left on device" in _one_error(err)
        with xr.open_dataset(out) as ds:
            status = ds.attrs["status"]
            assert status.startswith("failed at t=") and "No space left on device" in status, status
            assert ds.sizes["time"] >= 1
            assert (abs(ds.tow_tension.values) < float("inf")).all()
    finally:
        subprocess.run(["umount", str(disk)], check=False)


def _long_chain(links: int) -> tocabs.System:
    from tocabs import Cable, CableType, PointBody, Section, Ship, System

    return System(
        cables=[Cable("c", [Section("w", 1000.0, links)], body="b")],
        cable_types=[CableType("w", 0.02, 1.0, normal_drag=1.2, tangential_drag=0.01)],
        bodies=[PointBody("b", 100.0)],
        ship=Ship(speed=2.0),
    )


def test_a_steady_state_too_large_for_newton_is_refused_or_swept(tmp_path: Path) -> None:
    """Beyond 4000 links the dense Jacobian (298 GiB for the 1e5 links of the issue) is never built. A
    chain in uniform flow is solved by the O(N) leaf-to-root sweeps; where they do not converge the
    refusal names the limit. 20 000 links keep the test short; 1e5 take the same path."""
    from tocabs.analysis.resources import MAX_DENSE_UNKNOWNS, ResourceError, check_dense_jacobian

    state = tocabs.steady_state(_long_chain(20_000))
    assert state.iterations == 0 and state.residual < 1e-3
    assert abs(state.dataset["tow_tension"].values[0]) < float("inf")
    with pytest.raises(ResourceError, match=f"at most {MAX_DENSE_UNKNOWNS} unknowns"):
        check_dense_jacobian(200_000, 100_000)


def test_a_run_larger_than_the_memory_is_refused_before_work(capsys, tmp_path: Path) -> None:
    code, err = _tocabs(capsys, "run", TOWED, "-o", tmp_path / "out.nc", "--duration", "1e6 s",
                        "--output-interval", "1 ms")  # fmt: skip
    assert code == 1
    assert "GiB of memory, more than the" in _one_error(err)
    assert not (tmp_path / "out.nc").exists()


def test_the_large_output_warning_also_follows_a_command_line_duration(caplog, tmp_path: Path) -> None:
    """2e6 samples from a --duration override (the case's own settings are checked when it is loaded)."""
    import tocabs.analysis.simulate as sm

    seen = []
    real = sm.check_run_memory
    sm.check_run_memory = lambda *a, **k: seen.append((a, k)) or real(*a, **k)
    try:
        with caplog.at_level("WARNING", logger="tocabs"):
            with pytest.raises(KeyboardInterrupt):  # stop before any work: only the check matters here
                sm.Run._initial_state = _interrupt
                tocabs.simulate(tocabs.load_case(_case(tmp_path, "case")), duration=1e6)
    finally:
        sm.check_run_memory = real
        sm.Run._initial_state = _initial_state
    assert seen and seen[0][1] == {"warn": True}
    assert any("output samples" in r.getMessage() for r in caplog.records)


_initial_state = __import__("tocabs.analysis.simulate", fromlist=["Run"]).Run._initial_state


def _interrupt(self, initial):
    raise KeyboardInterrupt


def test_controllers_shared_by_two_threads(tmp_path: Path) -> None:
    """One controllers list passed to two runs side by side gives each the result of a run alone."""
    import threading

    from tocabs.case import load_controllers

    case = ROOT / "examples" / "kamman_huston_autopilot.toml"
    text = case.read_text()
    system = tocabs.load_case(case).with_settings(duration=3.0)
    controllers = load_controllers(text, str(case))
    alone = tocabs.simulate(system, controllers=controllers).dataset["tow_tension"].values
    results: list[np.ndarray] = []

    def one() -> None:
        results.append(tocabs.simulate(system, controllers=controllers).dataset["tow_tension"].values)

    threads = [threading.Thread(target=one) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2
    for r in results:
        assert np.array_equal(r, alone)


def test_a_huge_title_is_stored_once(tmp_path: Path) -> None:
    """The title and case text are in the file once each (a 50 MB title made a 200 MB file)."""
    title = "t" * 5_000_000
    case = _case(tmp_path, "titled", ('title = "', f'title = "{title}'))
    out = tmp_path / "out.nc"
    text = case.read_text()
    tocabs.simulate(tocabs.load_case(case).with_settings(duration=0.5), output=out, case_text=text)
    assert out.stat().st_size < 2 * len(title) + 1_000_000  # title attribute + case text + the data
    with xr.open_dataset(out) as ds:
        assert ds.attrs["title"].startswith("ttt") and ds.attrs["case"] == text


def test_every_cross_reference_error_is_reported(tmp_path: Path) -> None:
    """Three wrong names and an orphan body in one case: one message names all four (only the first
    was reported)."""
    case = _case(
        tmp_path, "refs",
        ('type = "armored"', 'type = "armoured"'), ('to = "fish"', 'to = "fsh"'),
    )  # fmt: skip
    case.write_text(case.read_text() + '\n[[cables]]\nname = "side"\nfrom = "mian@10 m"\n'
                    'sections = [{ type = "armored", length = "10 m", links = 2 }]\n')  # fmt: skip
    with pytest.raises(tocabs.case.CaseError) as info:
        tocabs.load_case(case)
    paths = {p.path for p in info.value.problems}
    assert paths == {"cables[0].sections[0].type", "cables[0].to", "cables[1].from", "bodies.fish"}


@pytest.mark.parametrize("delay", [0.3, 0.8])
def test_ctrl_c_while_starting_exits_1_with_one_line(tmp_path: Path, delay: float) -> None:
    """SIGINT while tocabs imports its libraries or loads the case (before the time loop): exit 1,
    one line, no traceback, no file."""
    out = tmp_path / "out.nc"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.Popen([sys.executable, "-m", "tocabs", "run", str(TOWED), "-o", str(out), "-q"],
                            stderr=subprocess.PIPE, text=True, env=env)  # fmt: skip
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1, err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and err.startswith("error: interrupted"), err
    assert not out.exists()


def test_every_folder_output_follows_the_overwrite_policy(capsys, tmp_path: Path) -> None:
    """plot, modes --plot, demo and chart create their folder but never its parents (exit 2 naming the
    missing folder), and refuse a folder holding one of the files they write without --force (leaving it
    as it was); with --force they replace it."""
    case = _case(tmp_path, "case")
    result = tmp_path / "result.nc"
    sweep = tmp_path / "s.nc"
    assert _tocabs(capsys, "run", case, "-o", result, "-q")[0] == 0
    assert _tocabs(capsys, "sweep", case, "--set", "ship.speed=2,3kn", "--jobs", "1", "-o", sweep, "-q")[0] == 0
    outputs = {  # command line before the folder, a file it writes there
        "plot": (["plot", result, "-o"], "tow_tension.png"),
        "modes --plot": (["modes", case, "-n", "2", "--plot"], "mode_1.png"),
        "demo": (["demo", "-o"], "fig7_tow_tension.png"),
        "chart": (["chart", sweep, "-o"], "tow_chart.png"),
    }
    for name, (args, held) in outputs.items():
        folder = tmp_path / name.replace(" ", "_")
        missing = tmp_path / "nowhere" / "figures"
        code, err = _tocabs(capsys, *args, missing, "-q")
        assert code == 2 and f"the folder {missing.parent} of the output {missing} does not exist" in _one_error(err)
        assert not missing.parent.exists(), name
        code, err = _tocabs(capsys, *args, folder, "-q")
        assert code == 0, (name, err)
        assert (folder / held).stat().st_size > 0, name
        (folder / held).write_text("kept")
        code, err = _tocabs(capsys, *args, folder, "-q")
        assert code == 2 and f"the output folder {folder} holds" in _one_error(err), (name, err)
        assert "give --force" in _one_error(err) and (folder / held).read_text() == "kept", name
        code, err = _tocabs(capsys, *args, folder, "-q", "--force")
        assert code == 0, (name, err)
        assert (folder / held).read_bytes()[:4] == b"\x89PNG", name


def test_plot_of_two_results_with_one_name_writes_into_the_folder(capsys, tmp_path: Path) -> None:
    """Two results named r.nc in different folders were labelled by their paths, and their shape
    figures written into sub-folders that did not exist (an OSError, exit 1)."""
    case = _case(tmp_path, "case")
    for sub in ("a", "b"):
        (tmp_path / sub).mkdir()
        assert _tocabs(capsys, "run", case, "-o", tmp_path / sub / "r.nc", "-q")[0] == 0
    figures = tmp_path / "figures"
    code, err = _tocabs(capsys, "plot", tmp_path / "a" / "r.nc", tmp_path / "b" / "r.nc", "-o", figures, "-q")
    assert code == 0, err
    assert all(p.parent == figures for p in figures.rglob("*.png")) and len(list(figures.glob("*shape_side.png"))) == 2


def test_python_sweep_overwrite_policy(tmp_path: Path) -> None:
    """tocabs.sweep(output=...) replaced an existing file silently (the command line refused it): it
    refuses it unless overwrite=True (or resume), and a missing folder, before any point runs."""
    case = _case(tmp_path, "case")
    out = tmp_path / "s.nc"
    out.write_text("old")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        tocabs.sweep(case, {"ship.speed": "2,3kn"}, output=out, jobs=1)
    assert out.read_text() == "old"
    with pytest.raises(FileNotFoundError, match="does not exist"):
        tocabs.sweep(case, {"ship.speed": "2,3kn"}, output=tmp_path / "nowhere" / "s.nc", jobs=1)
    ds = tocabs.sweep(case, {"ship.speed": "2,3kn"}, output=out, jobs=1, overwrite=True)
    assert ds.attrs["completed"] == 2
    assert tocabs.results.open_result(out)["status"].values.tolist() == ds["status"].values.tolist()


def test_an_interrupt_during_the_final_write_leaves_a_complete_run(capsys, tmp_path: Path, monkeypatch) -> None:
    """SIGINT sent (a real signal) as the run's last commit begins: the time loop had ended, so the run
    and its file are complete (status completed, every sample); the command exits 1 saying so, and
    simulate in Python returns the completed result."""
    from tocabs.results.writer import IncrementalWriter

    finish = IncrementalWriter.finish

    def struck(self, *args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)
        return finish(self, *args, **kwargs)

    monkeypatch.setattr(IncrementalWriter, "finish", struck)
    case = _case(tmp_path, "case")
    out = tmp_path / "out.nc"
    code, err = _tocabs(capsys, "run", case, "-o", out, "-q")
    assert code == 1
    assert _one_error(err) == f'error: interrupted after the run had completed; its results in {out} are complete ' \
                              '(status "completed")'  # fmt: skip
    ds = tocabs.results.open_result(out)
    assert ds.attrs["status"] == "completed" and float(ds.time[-1]) == 2.0 and ds.sizes["time"] == 5
    result = tocabs.simulate(tocabs.load_case(case), output=tmp_path / "api.nc")
    assert result.ok and tocabs.results.open_result(tmp_path / "api.nc").attrs["status"] == "completed"
