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

A rigid body's hull (tocabs.model.seabed.rigid_contact_law: a cylinder of radius a along body x cut
into strips) is cut by the surface strip by strip (:func:`hull_submergence`): across a strip whose
axis runs from depth h0 to h1 below the surface, the circle's submerged area fraction at depth h is
F(h / b), b = a sqrt(1 - e_z^2) the circle's vertical half-extent (e the axis in R, z down) and
F(u) = (acos(-u) + u sqrt(1 - u^2)) / pi; the strip's fraction is its mean over the strip, exact
through the antiderivative b G(h / b) of F (G(u) = (u acos(-u) + sqrt(1 - u^2) - (1 - u^2)^(3/2) / 3)
/ pi, G = u beyond u = 1). A vertical hull (b = 0) floats at the draft of its volume exactly; a level one
by its circle's segment.
"""

from __future__ import annotations

import math

from numba import njit

from tocabs.core.layout import BP_DIAMETER, BP_HEIGHT, BP_SHAPE, SBR_COUNT, SBR_RADIUS, SBR_START, SBR_STEP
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


@njit(cache=True)
def _segment(h, b):
    """Submerged area fraction of a circle of vertical half-extent b, m, its centre h below the surface, m."""
    if b <= 0.0:
        return 1.0 if h > 0.0 else (0.5 if h == 0.0 else 0.0)
    u = min(max(h / b, -1.0), 1.0)
    return (math.acos(-u) + u * math.sqrt(1.0 - u * u)) / math.pi


@njit(cache=True)
def _segment_integral(h, b):
    """Antiderivative in h of :func:`_segment` (0 for h <= -b, h beyond b), m."""
    if b <= 1e-12 * max(abs(h), 1.0):
        return max(h, 0.0)
    u = h / b
    if u <= -1.0:
        return 0.0
    if u >= 1.0:
        return h
    q = 1.0 - u * u
    return b * (u * math.acos(-u) + math.sqrt(q) - q * math.sqrt(q) / 3.0) / math.pi


@njit(cache=True)
def hull_submergence(hull, rot, z, z_surface, c_water, c_air):
    """Submerged fraction (0..1) of a rigid body's hull, its mass centre at depth z, m, below a surface at
    depth z_surface, m; rot (3, 3) body -> R. hull: its sb_rigid row (SBR_*). Into c_water and c_air (3,):
    the centroids of the submerged and emerged parts, body axes from the mass centre, m (strip by strip;
    along the axis exact for a vertical hull, at the strip's centre for a level one)."""
    a, step, n = hull[SBR_RADIUS], hull[SBR_STEP], int(hull[SBR_COUNT])
    ez = rot[2, 0]
    b = a * math.sqrt(max(0.0, 1.0 - ez * ez))
    sy, sz = hull[SBR_START + 1], hull[SBR_START + 2]
    total = 0.0
    c_water[:] = 0.0
    c_air[:] = 0.0
    for i in range(n):
        s0 = hull[SBR_START] + i * step
        h0 = z + rot[2, 0] * s0 + rot[2, 1] * sy + rot[2, 2] * sz - z_surface
        h1 = h0 + ez * step
        if min(h0, h1) >= b:
            f = 1.0
        elif max(h0, h1) <= -b:
            f = 0.0
        elif abs(h1 - h0) < 1e-9 * step:
            f = _segment(0.5 * (h0 + h1), b)
        else:
            f = (_segment_integral(h1, b) - _segment_integral(h0, b)) / (h1 - h0)
        mid = s0 + 0.5 * step
        c_water[0] += f * (mid + 0.5 * step * (1.0 - f) * ez)  # towards the deeper end
        c_air[0] += (1.0 - f) * (mid - 0.5 * step * f * ez)
        total += f
    if total > 0.0:
        c_water[0] /= total
    if total < n:
        c_air[0] /= n - total
    c_water[1], c_water[2], c_air[1], c_air[2] = sy, sz, sy, sz
    return total / n
