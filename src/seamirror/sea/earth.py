"""The sea on a round Earth: its mean surface drops d^2 / 2R at horizontal distance d from the
point under the eye, so the horizon dips by about sqrt(2h / R) below the horizontal and lies
sqrt(2hR) away (8.7 km from 6 m, 113 km from 1 km). NumPy twins of ``gl/shaders/earth.glsl``.

The surface is the paraboloid z = -c d^2 with c = 1 / 2R about the eye's foot: it differs from
the sphere by d^4 / 8R^3 (0.2 m at the 357 km horizon from 10 km), far below a pixel. Every sea
point is shaded in its own local frame: its view ray tilted by the surface's slope 2 c d there
(``local_ray``), so the wave normals, the sky it reflects and its grazing angle are the local
ones; the sun keeps the eye's frame (its elevation shifts by at most d / R: 3 degrees at a
horizon 357 km away, 0.08 degrees at 8.7 km).
"""

from __future__ import annotations

import math

import numpy as np

from ..scene import Scene

EARTH_RADIUS_M = 6_371_000.0  # mean radius (IUGG)


def curvature(earth: str) -> float:
    """c of the surface z = -c d^2: 1 / 2R for a round Earth, 0 for a flat one."""
    return 0.5 / EARTH_RADIUS_M if earth == "round" else 0.0


def scene_curvature(scene: Scene) -> float:
    """c of this scene's sea (``[sea] earth``)."""
    return curvature(scene.sea.earth)


def horizon_dip(eye_height_m: float, curv: float) -> float:
    """Radians the horizon lies below the horizontal from this height (0 on a flat Earth): the
    ray tangent to z = -c d^2, atan(sqrt(4 c h)) = atan(sqrt(2h / R))."""
    return math.atan(math.sqrt(4.0 * curv * max(eye_height_m, 0.0)))


def horizon_distance(eye_height_m: float, curv: float) -> float:
    """Horizontal distance to the horizon, metres (inf on a flat Earth): sqrt(h / c)."""
    return math.sqrt(eye_height_m / curv) if curv > 0.0 else math.inf


def sea_ray(d: np.ndarray, eye_height_m: float, curv: float) -> np.ndarray:
    """Distance along rays d (..., 3) (any length) from an eye h above the sea to its mean
    surface, 0 where a ray passes above the horizon (twin of earth.glsl's sea_ray): the smaller
    root of c q^2 t^2 + d_z t + h = 0, q = |d_xy|, in the form without cancellation."""
    d = np.asarray(d, np.float64)
    q2 = d[..., 0] ** 2 + d[..., 1] ** 2
    disc = d[..., 2] ** 2 - 4.0 * curv * eye_height_m * q2
    hit = (d[..., 2] < 0.0) & (disc >= 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = 2.0 * eye_height_m / (-d[..., 2] + np.sqrt(np.maximum(disc, 0.0)))
    return np.where(hit, t, 0.0)


def local_ray(ray: np.ndarray, curv: float) -> np.ndarray:
    """The eye-to-sea-point vectors (..., 3) in each point's own frame, to first order in the
    tilt 2 c d: z raised by 2 c d^2 (twin of earth.glsl's local_ray). A ray that grazes the
    sphere there comes out horizontal."""
    ray = np.asarray(ray, np.float64)
    out = ray.copy()
    out[..., 2] += 2.0 * curv * (ray[..., 0] ** 2 + ray[..., 1] ** 2)
    return out
