"""animate_shapes: a GIF of the cable over time."""

from __future__ import annotations

from pathlib import Path

from PIL import Image

import tocabs
from tocabs.plot import animate_shapes

EXAMPLE = Path(__file__).parents[2] / "examples" / "towed_body.toml"


def test_gif_has_the_requested_frames(tmp_path: Path) -> None:
    result = tocabs.simulate(tocabs.load_case(EXAMPLE), duration=20.0)
    path = animate_shapes(result.dataset, tmp_path / "shape.gif", view="side", max_frames=12)
    with Image.open(path) as gif:
        assert gif.n_frames == 12
        assert gif.size[0] > 400 and gif.size[1] > 200
