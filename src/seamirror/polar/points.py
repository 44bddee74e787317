"""Point sources (the stars) in a polar map's texels, and taking them out again exactly.

A point of energy E (radiance x solid angle, map units x sr) at unit direction d is split
bilinearly among the four texels around it, each given E w / (texel solid angle), so that the
map holds its light exactly at any size; ``paint_points`` with ``sign=-1`` is the exact inverse
(up to float32 rounding), for renderers that draw the points themselves, each in one pixel.
"""

from __future__ import annotations

import numpy as np

from . import mapping


def paint_points(
    radiance: np.ndarray, k: float, dirs: np.ndarray, energy: np.ndarray, sign: float = 1.0
) -> None:
    """Add (``sign`` = 1) or take out (-1) points of ``energy`` (M, 3) at unit ``dirs`` (M, 3)
    in an (N, N, 3) map, in place."""
    if len(dirs) == 0:
        return
    n = radiance.shape[0]
    px = mapping.uv_to_pixel(mapping.polar_uv(np.asarray(dirs, np.float64), k), n)
    col = np.clip(px[:, 0], 0.0, n - 1.001)
    row = np.clip(px[:, 1], 0.0, n - 1.001)
    c0, r0 = col.astype(np.intp), row.astype(np.intp)
    fc, fr = col - c0, row - r0
    omega = mapping.texel_solid_angle(n, k)
    e = sign * np.asarray(energy, np.float64)
    for dr, dc, w in (
        (0, 0, (1 - fr) * (1 - fc)),
        (0, 1, (1 - fr) * fc),
        (1, 0, fr * (1 - fc)),
        (1, 1, fr * fc),
    ):
        rr, cc = r0 + dr, c0 + dc
        np.add.at(
            radiance, (rr, cc), (e * w[:, None] / omega[rr, cc][:, None]).astype(radiance.dtype)
        )


def without_points(radiance: np.ndarray, k: float, points: np.ndarray | None) -> np.ndarray:
    """A copy of the map with ``points`` ((M, 6): direction, energy) taken out (values
    clamped at 0 against float32 rounding); the map itself when there are none."""
    if points is None or len(points) == 0:
        return radiance
    out = np.array(radiance, np.float32, copy=True)
    paint_points(out, k, points[:, :3], points[:, 3:6], sign=-1.0)
    np.maximum(out, 0.0, out=out)
    return out
