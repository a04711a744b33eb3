"""With numba's compiler switched off (NUMBA_DISABLE_JIT=1, a debugging switch of numba) tocabs cannot
pass its records to the kernels: a run stops at once with one line saying so, exit 1, no traceback."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).parents[2] / "examples" / "towed_body.toml"


def test_a_run_with_the_jit_disabled_says_why_it_cannot_run(tmp_path: Path) -> None:
    out = tmp_path / "towed.nc"
    cmd = [sys.executable, "-m", "tocabs", "run", str(EXAMPLE), "-o", str(out)]
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 1, done.stderr
    assert "NUMBA_DISABLE_JIT is set" in done.stderr and "unset it" in done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr
