"""Monte Carlo over waves.seed: per-seed statistics of a sea-state run, their mean over the draws and its
standard error s/sqrt(n) (tocabs.sweeps.dataset), in the file and in `tocabs sweep`'s summary."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from sweep_cases import SEA
from typer.testing import CliRunner

from tocabs.cli.main import app
from tocabs.sweeps import sweep
from tocabs.sweeps.dataset import _draw_statistics
from tocabs.sweeps.report import draw_summary

RUN = {"compute": "run", "transient": 20.0, "outputs": ("tow_tension",)}


def _draws(values: np.ndarray, status: list[str]) -> xr.Dataset:
    return xr.Dataset(
        {
            "x": (("draw",), values, {"units": "N", "long_name": "x"}),
            "status": (("draw",), np.array(status)),
        },
        coords={"draw": np.arange(len(values))},
    )


def test_mean_and_standard_error_of_known_numbers() -> None:
    """1, 2, 3, 4 and a failed draw (left out): mean 2.5, s = sqrt(5/3), standard error s / sqrt(4)."""
    ds = _draws(np.array([1.0, 2.0, 3.0, 4.0, 99.0]), ["completed"] * 4 + ["failed: diverged"])
    out = _draw_statistics(ds, ["x"])
    assert out["x_draw_mean"].item() == pytest.approx(2.5, rel=1e-15)
    assert out["x_draw_sem"].item() == pytest.approx(math.sqrt(5.0 / 3.0) / 2.0, rel=1e-15)
    assert out["x_draw_sem"].attrs["units"] == "N"
    lines = draw_summary(ds.assign(out))
    assert lines == ["over 4 completed draws, mean ± standard error s/sqrt(n):", "  x: 2.5 ± 0.6455 N"]


def test_summary_lines_name_bodies_and_skip_sweeps_without_draws() -> None:
    ds = xr.Dataset(
        {
            "depth": (("draw", "body"), np.array([[10.0, 20.0], [12.0, 26.0]]), {"units": "m", "long_name": "d"}),
            "status": (("draw",), np.array(["completed", "completed"])),
        },
        coords={"draw": [0, 1], "body": ["fish", "sled"]},
    )
    lines = draw_summary(ds.assign(_draw_statistics(ds, ["depth"])))
    assert lines[1:] == ["  depth[fish]: 11 ± 1 m", "  depth[sled]: 23 ± 3 m"]
    assert draw_summary(ds.rename(draw="ship.speed")) == []


def test_seed_draws_from_the_command_line(tmp_path: Path) -> None:
    """`tocabs sweep --draw waves.seed=seeds`: the seeds are numpy's integers of the generator's seed, each
    draw's run differs, and the summary prints the mean and standard error over the draws."""
    case = tmp_path / "sea.toml"
    case.write_text(SEA.replace('duration = "60 s"', 'duration = "12 s"'))
    out = tmp_path / "mc.nc"
    args = ["sweep", str(case), "--draw", "waves.seed=seeds", "--draws", "3", "--seed", "5", "--compute", "run",
            "--transient", "4 s", "--quantity", "tow_tension", "--jobs", "1", "-o", str(out)]  # fmt: skip
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    ds = xr.open_dataset(out)
    seeds = ds["waves.seed"].values
    assert seeds.tolist() == np.random.default_rng(5).integers(0, 2**31, 3).tolist()
    std = ds["tow_tension_std"].values
    assert len(set(std.tolist())) == 3  # three seas, three records
    assert "over 3 completed draws, mean ± standard error s/sqrt(n):" in result.output
    assert f"  tow_tension_std: {ds['tow_tension_std_draw_mean'].item():.4g} ± " in result.output
    ds.close()


@pytest.mark.slow
def test_mean_of_20_seeds_lies_within_3_standard_errors_of_200() -> None:
    """The tension's std and max over 40 s of record (after 20 s), for 20 seeds and for 200 other seeds
    (generator seeds 1 and 2): the 20-seed mean lies within 3 combined standard errors of the 200-seed
    mean, and the 20-seed standard error matches the 200 seeds' spread s / sqrt(20) within the scatter
    of a standard deviation from 20 samples (chi-square, 19 degrees of freedom: 0.6 to 1.4 at 99 %).
    About 2 minutes on two loaded cores (220 runs of 60 s of a 10-link tow)."""
    few = sweep(SEA, {}, draws={"waves.seed": "seeds"}, count=20, seed=1, jobs=2, **RUN)
    many = sweep(SEA, {}, draws={"waves.seed": "seeds"}, count=200, seed=2, jobs=2, **RUN)
    assert set(few["status"].values) == set(many["status"].values) == {"completed"}
    assert not set(few["waves.seed"].values.tolist()) & set(many["waves.seed"].values.tolist())
    for name in ("tow_tension_std", "tow_tension_max"):
        per_seed = few[name].values
        assert len(set(per_seed.tolist())) == 20  # each seed its own sea
        mean, sem = few[f"{name}_draw_mean"].item(), few[f"{name}_draw_sem"].item()
        ref, ref_sem = many[f"{name}_draw_mean"].item(), many[f"{name}_draw_sem"].item()
        assert abs(mean - ref) < 3.0 * math.hypot(sem, ref_sem), (name, mean, sem, ref, ref_sem)
        spread = many[name].values.std(ddof=1) / math.sqrt(20)
        assert 0.6 < sem / spread < 1.4, (name, sem, spread)
