"""The projected grid as the modern pipeline's vertex shader builds it (``modern_sea.vert``):
the CPU hands over a static grid once and, per frame, a few camera numbers, so its work does
not grow with the grid. ``ground`` is the NumPy twin of the shader's ray-plane step.

The grid stops ``gap_px`` pixels below the horizon: beyond it the sea pass solves each pixel's
ray against the mean plane, so no sliver triangles reach the vanishing line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..camera import basis, ndc_y_at_depression
from ..scene import Camera
from . import earth
from .mesh import margin


@dataclass(frozen=True)
class GridParams:
    # The mesh's last row dips this many pixels below the horizon; beyond it each pixel's ray
    # meets the mean plane (waves there are far below a pixel).
    gap_px: float = 3.0
    # The sea pass covers the rows up to this many pixels above the horizon.
    above_px: float = 2.0


GRID = GridParams()


@dataclass(frozen=True)
class GridFrame:
    """One frame's uniforms of the GPU projected grid (empty: no sea on screen)."""

    forward: np.ndarray
    right: np.ndarray
    up: np.ndarray
    tan_xy: tuple[float, float]  # tan of the half field of view, x and y
    extent: tuple[float, float, float, float]  # NDC x0, x1, y0, y1 of the grid
    tan_dip: float  # every ray dips at least this much below the horizon (tan)
    sea_top: float  # NDC y above which no sea can show (the sea pass stops there)
    horizon: float  # NDC y of the horizon (one image row: the camera never rolls) ...
    empty: bool
    # ... on a round Earth (curv = 1 / 2R > 0) the horizon dips ``dip`` radians: a cone of
    # rays whose image curves, from ``horizon`` (its lowest NDC y) to ``horizon_top``
    curv: float = 0.0
    dip: float = 0.0
    horizon_top: float | None = None

    @property
    def horizon_rows(self) -> tuple[float, float]:
        """(lowest, highest) NDC y of the horizon across the image."""
        return self.horizon, self.horizon if self.horizon_top is None else self.horizon_top


def grid_frame(
    cam: Camera, reach_m: float, params: GridParams = GRID, curv: float = 0.0
) -> GridFrame:
    """The grid's extent for ``cam``: as ``mesh.projected_grid``, with room for vertices moved
    up to ``reach_m`` metres, ending ``gap_px`` below the horizon.

    ``sea_top``: a crest below the eye always shows below the horizon (no roll: the horizon is
    one image row), so the costly sea pass stops ``above_px`` over it, unless crests up to
    twice ``reach_m`` could rise above the eye. On llvmpipe a discarded pixel costs nearly as
    much as a shaded one, so the sky must not go through the sea pass."""
    f, r, u = basis(cam)
    pixel_angle = math.radians(cam.fov_deg) / cam.height
    horizon_dip = earth.horizon_dip(cam.eye[2], curv)
    dip = horizon_dip + params.gap_px * pixel_angle
    m = margin(cam, reach_m)
    y_top = min(1.0 + m, ndc_y_at_depression(cam, dip))
    y_bottom = -1.0 - m
    ty = math.tan(math.radians(cam.fov_deg) / 2.0)
    empty = y_top <= y_bottom or f[2] > math.sin(math.radians(89.0))
    y_horizon = ndc_y_at_depression(cam, 0.0)
    y_high = y_horizon
    if curv > 0.0:  # the dipped horizon's image curves: its extremes across the width
        y_horizon, y_high = horizon_extent(cam, horizon_dip)
    sea_top = (
        1.0
        if 2.0 * reach_m >= cam.eye[2]
        else min(1.0, y_high + params.above_px * 2.0 / cam.height)
    )
    return GridFrame(
        f,
        r,
        u,
        (ty * cam.width / cam.height, ty),
        (-1.0 - m, 1.0 + m, y_bottom, y_top),
        math.tan(dip),
        sea_top,
        y_horizon,
        empty,
        curv,
        horizon_dip,
        y_high,
    )


def horizon_extent(cam: Camera, dip: float, columns: int = 33) -> tuple[float, float]:
    """(lowest, highest) NDC y across the image of the rays ``dip`` radians below the
    horizontal (the round Earth's horizon), from the exact row at ``columns`` columns; beyond
    the image's top or bottom they are clamped to just outside it."""
    f, r, u = basis(cam)
    ty = math.tan(math.radians(cam.fov_deg) / 2.0)
    tx = ty * cam.width / cam.height
    ys = []
    s2 = math.sin(dip) ** 2
    for x in np.linspace(-1.0, 1.0, columns):
        # ray(y) = a + y b; solve (a_z + y b_z)^2 = s^2 |a + y b|^2 with a_z + y b_z < 0
        a, b = f + x * tx * r, ty * u
        qa = b[2] ** 2 - s2 * (b @ b)
        qb = 2.0 * (a[2] * b[2] - s2 * (a @ b))
        qc = a[2] ** 2 - s2 * (a @ a)
        disc = qb * qb - 4.0 * qa * qc
        if abs(qa) < 1e-300 or disc < 0.0:
            continue
        for y in ((-qb - math.sqrt(disc)) / (2 * qa), (-qb + math.sqrt(disc)) / (2 * qa)):
            if a[2] + y * b[2] < 0.0:
                ys.append(y)
                break
    if not ys:
        y = ndc_y_at_depression(cam, dip)
        return y, y
    lo, hi = min(ys), max(ys)
    return max(lo, -2.0), min(hi, 2.0)


def static_grid(cols: int, rows: int) -> np.ndarray:
    """(rows * cols, 2) float32 grid coordinates in [0, 1], row-major from the bottom row."""
    g = np.stack(np.meshgrid(np.linspace(0.0, 1.0, cols), np.linspace(0.0, 1.0, rows)), -1)
    return np.ascontiguousarray(g.reshape(-1, 2), np.float32)


def ground(frame: GridFrame, eye, g: np.ndarray) -> np.ndarray:
    """Rest points (..., 2) on the mean surface (z = 0, or the round Earth's) of grid
    coordinates g (..., 2) (twin of the shader)."""
    g = np.asarray(g, np.float64)
    x0, x1, y0, y1 = frame.extent
    nx, ny = x0 + (x1 - x0) * g[..., 0], y0 + (y1 - y0) * g[..., 1]
    d = (
        frame.forward
        + (nx * frame.tan_xy[0])[..., None] * frame.right
        + (ny * frame.tan_xy[1])[..., None] * frame.up
    )
    dz = np.minimum(d[..., 2], -np.hypot(d[..., 0], d[..., 1]) * frame.tan_dip)
    ray = np.concatenate([d[..., :2], dz[..., None]], axis=-1)
    t = earth.sea_ray(ray, float(eye[2]), frame.curv)
    return np.asarray(eye[:2], np.float64) + d[..., :2] * t[..., None]
