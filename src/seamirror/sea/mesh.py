"""The sea mesh: a projected grid (regular in screen space, laid on z = 0 and reaching to the
horizon), so triangles go where the eye resolves them. Wave displacement comes later.

Software GL is bound by triangle setup, so a grid even in screen space is the cheapest way to
keep detail near the camera and still reach the horizon.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from ..camera import basis, ndc_rays, ndc_y_at_depression
from ..scene import Camera

MIN_MARGIN_NDC = 0.05  # the grid overshoots the screen at least this much, and more where
# waves could move vertices in from beyond the edges (see ``margin``)
MAX_MARGIN_NDC = 0.6
HORIZON_PIXELS = 0.25  # the far row sits this many pixels below the horizon


@dataclass
class SeaGrid:
    rest_xy: np.ndarray  # (rows * cols, 2) world points on z = 0, row-major from the bottom row
    footprint: np.ndarray  # (rows * cols,) metres between neighbouring vertices

    @property
    def empty(self) -> bool:
        return self.rest_xy.shape[0] == 0


@cache
def grid_indices(cols: int, rows: int) -> np.ndarray:
    """Triangle indices (uint32) of a cols x rows vertex grid, two triangles a cell."""
    i = np.arange(cols - 1)[None, :] + cols * np.arange(rows - 1)[:, None]
    a, b, c, d = i, i + 1, i + cols, i + cols + 1
    tris = np.stack([a, b, d, a, d, c], axis=-1).reshape(-1)
    return tris.astype(np.uint32)


def margin(cam: Camera, reach_m: float) -> float:
    """NDC overshoot so that a vertex moved ``reach_m`` metres still covers the screen's edge:
    the angle the reach subtends at the nearest point of the sea on screen, in NDC at the edge
    (d ndc / d angle = sec^2(half) / tan(half) = 1 / (sin(half) cos(half)))."""
    d = ndc_rays(cam, np.array([-1.0, 1.0, -1.0, 1.0]), np.array([-1.0, -1.0, 1.0, 1.0]))
    down = d[:, 2] < 0
    if reach_m <= 0 or not down.any():
        return MIN_MARGIN_NDC
    nearest = float(np.min(np.linalg.norm(d[down] * (cam.eye[2] / -d[down, 2:3]), axis=1)))
    half = math.radians(cam.fov_deg) / 2.0  # the narrower half field: vertical
    per_radian = 1.0 / (math.sin(half) * math.cos(half))
    return min(MAX_MARGIN_NDC, MIN_MARGIN_NDC + reach_m / nearest * per_radian)


def projected_grid(cam: Camera, cols: int, rows: int, reach_m: float = 0.0) -> SeaGrid:
    """The grid of ``cols x rows`` vertices covering the visible sea (empty if none is), with
    room for vertices displaced up to ``reach_m`` metres."""
    pixel_angle = math.radians(cam.fov_deg) / cam.height
    depression = HORIZON_PIXELS * pixel_angle
    m = margin(cam, reach_m)
    y_top = min(1.0 + m, ndc_y_at_depression(cam, depression))
    y_bottom = -1.0 - m
    f, _, _ = basis(cam)
    if y_top <= y_bottom or f[2] > math.sin(math.radians(89.0)):
        return SeaGrid(np.zeros((0, 2)), np.zeros(0))
    xs = np.linspace(-1.0 - m, 1.0 + m, cols)
    ys = np.linspace(y_bottom, y_top, rows)
    d = ndc_rays(cam, *np.meshgrid(xs, ys))
    # rays near the top row may still point up where the image is very wide: clamp them
    dz = np.minimum(d[..., 2], -np.hypot(d[..., 0], d[..., 1]) * math.tan(depression))
    t = cam.eye[2] / -dz
    xy = np.asarray(cam.eye[:2], float) + d[..., :2] * t[..., None]
    step_x = np.linalg.norm(np.gradient(xy, axis=1), axis=-1)
    step_y = np.linalg.norm(np.gradient(xy, axis=0), axis=-1)
    footprint = np.maximum(step_x, step_y)
    return SeaGrid(xy.reshape(-1, 2), footprint.reshape(-1))
