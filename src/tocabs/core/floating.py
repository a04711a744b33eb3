"""Partly submerged point bodies: the fraction of a body's volume below the free surface (compiled).

A point body with a shape is centred on its node (depth z, Z down) and the free surface is at depth
z_s there (the mean surface; a wave elevation where a sea state gives one):

* sphere of radius r: the submerged cap of height h = clip(z - z_s + r, 0, 2 r) has the volume
  pi h^2 (3 r - h) / 3, the fraction h^2 (3 r - h) / (4 r^3) of the sphere's; its waterplane area
  pi h (2 r - h);
* vertical cylinder of height H: the draft s = clip(z - z_s + H / 2, 0, H), the fraction s / H; its
  waterplane area pi d^2 / 4 while it floats (0 < s < H).

A body without a shape changes medium at once when its node crosses the surface (fraction 1 below,
0 above). tocabs.core.loads scales buoyancy, added mass and drag by the fraction (water) and its
complement (air).
"""

from __future__ import annotations

from numba import njit

from tocabs.core.layout import BP_DIAMETER, BP_HEIGHT, BP_SHAPE
from tocabs.model.body import SHAPES, PointBody

SHAPE_NONE, SHAPE_SPHERE, SHAPE_CYLINDER = 0.0, 1.0, 2.0  # BP_SHAPE codes: no shape, then SHAPES in order


def shape_columns(body: PointBody) -> tuple[float, float, float]:
    """The BP_SHAPE, BP_DIAMETER, BP_HEIGHT columns of a point body (0 where not given)."""
    code = SHAPE_NONE if body.shape is None else float(SHAPES.index(body.shape) + 1)
    return code, body.diameter or 0.0, body.height or 0.0


@njit(cache=True)
def submerged_fraction_of_body(props, z, z_surface):
    """Fraction (0..1) of a point body's volume below the free surface at depth z_surface, m, the body
    centred at depth z, m; props: its body_props row (BP_SIZE,)."""
    shape = props[BP_SHAPE]
    if shape == SHAPE_SPHERE:
        r = 0.5 * props[BP_DIAMETER]
        h = min(max(z - z_surface + r, 0.0), 2.0 * r)
        return h * h * (3.0 * r - h) / (4.0 * r * r * r)
    if shape == SHAPE_CYLINDER:
        return min(max((z - z_surface) / props[BP_HEIGHT] + 0.5, 0.0), 1.0)
    return 1.0 if z >= z_surface else 0.0
