"""Features in the model's type (tocabs.core.compiling.gated): a kernel behind a feature compiles only
for a model that has the feature, and a case without it never compiles it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import namedtuple
from pathlib import Path

import numpy as np
import pytest

from tocabs.core import compiling
from tocabs.core.compiling import Features, entry, gated, inner

Probe = compiling.record(namedtuple("Probe", "x features"), readonly=True)


@inner
def _doubled(m):
    return 2.0 * m.x[0]


doubled = gated("waves", _doubled, off=-1.0)


@entry
def probe(m):
    return doubled(m)


GATED = """
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from test_compiling_features import Features, Probe, _doubled, probe
x = np.array([3.0])
assert probe(Probe(x, Features({"waves"}))) == 6.0
assert _doubled.signatures  # compiled for the model with waves
count = len(_doubled.signatures)
assert probe(Probe(x, Features())) == -1.0
assert probe(Probe(x, Features({"contact", "slack"}))) == -1.0
assert len(_doubled.signatures) == count  # not compiled again for the models without
assert len(probe.signatures) == 3  # a signature per feature set
"""


def test_a_gated_kernel_runs_only_for_a_model_with_its_feature(tmp_path: Path) -> None:
    """In a process of its own with an empty numba cache: what compiles is what this observes, and a kernel
    loaded from the cache (this module's, from an earlier run) compiles nothing."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    done = subprocess.run(
        [sys.executable, "-c", GATED, str(Path(__file__).parent)], env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr


def test_features_refuse_unknown_names() -> None:
    with pytest.raises(ValueError, match="unknown features \\['wind'\\]"):
        Features({"waves", "wind"})
    with pytest.raises(ValueError, match="unknown feature 'wind'"):
        gated("wind", _doubled)


def test_gated_kernel_refuses_python() -> None:
    with pytest.raises(TypeError, match=r"_doubled .* called only from compiled kernels"):
        doubled(Probe(np.array([1.0]), Features()))


RUN = """
import json
import numpy as np
from tocabs.cli.demo import paper_case
from tocabs.core import added_mass, bodies, contact, impulse, relock, vessel, waves
from tocabs.core.impulse import apply_jumps
from tocabs.core.prepared import prepare
from tocabs.core.rhs import evaluate
from tocabs.core.slack import after_step

pr = prepare(paper_case()[0])
lay = pr.arrays.lay
y = np.zeros(lay.size)
y[lay.u + 2 : lay.w : 3] = 1.0  # hanging straight down
y[lay.q : lay.omega : 4] = 1.0
y[lay.length : lay.length + lay.n_variable] = pr.arrays.length[pr.arrays.pay_idx]
evaluate(0.0, y, np.zeros_like(y), pr.arrays, pr.drive, pr.work)
after_step(0.0, 0.1, y, pr.arrays, pr.work)
apply_jumps(0.0, y, pr.arrays, pr.drive, pr.work)
kernels = {"contact_loads": contact.contact_loads, "rigid_contact": contact.rigid_contact,
           "node_added_mass": added_mass.node_added_mass, "assemble_added_mass": added_mass.assemble_added_mass,
           "sea_points": waves._points, "sea_now": waves._sea_now, "quiet": relock.quiet,
           "tow_velocity_jump": impulse.tow_velocity_jump, "vessel_motion": vessel.vessel_motion,
           "partly_submerged": bodies._partly_submerged, "body_forces_inner": bodies.body_forces_inner}
print(json.dumps({"features": sorted(pr.arrays.features),
                  "compiled": {k: len(d.signatures) for k, d in kernels.items()}}))
"""


@pytest.mark.slow
def test_the_demo_compiles_none_of_the_mechanisms_it_does_not_use(tmp_path: Path) -> None:
    """The demo's case (rigid bodies, pay-out; no seabed, anchors, waves, slack links, cable added mass,
    velocity jumps or free surface) with an empty cache: a right-hand side, a slack update and a jump compile the rigid
    bodies' kernel and none of the others (they compiled before the features were in the model's type)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    done = subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["features"] == []
    compiled = report["compiled"]
    assert compiled.pop("body_forces_inner") == 1
    assert compiled == dict.fromkeys(compiled, 0)
