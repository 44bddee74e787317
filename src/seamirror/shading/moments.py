"""Slope moments of the wave bands in the wind frame (LEAN mapping, Olano & Baker 2010).

Each band's slopes are stored as (s_u, s_c, s_u^2, s_c^2): u downwind, c 90 degrees
anticlockwise of it. Any linear filter (mip averaging, bilinear weights) keeps these four
consistent, so at every footprint E[s^2] - E[s]^2 is exactly the slope variance the filter
removed from the normal: it goes to the sun lobe and the sky filter instead of being lost.
Across the wind frame's axes the spectrum is symmetric, so the cross moment is zero on average
and is not stored (the trace, and so the total slope variance, is exact either way).
"""

from __future__ import annotations

import numpy as np


def wind_axes(downwind: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u, c): the downwind unit vector and the one 90 degrees anticlockwise of it."""
    u = np.asarray(downwind, np.float64)
    u = u / np.linalg.norm(u)
    return u, np.array([-u[1], u[0]])


def to_wind_frame(hx: np.ndarray, hy: np.ndarray, downwind: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """World slopes (dh/dx east, dh/dy north) -> (along, across) the wind."""
    u, c = wind_axes(downwind)
    return hx * u[0] + hy * u[1], hx * c[0] + hy * c[1]


def slope_moments(hx: np.ndarray, hy: np.ndarray, downwind: np.ndarray) -> np.ndarray:
    """(..., 4) float32: s_u, s_c, s_u^2, s_c^2 of world slopes hx, hy."""
    su, sc = to_wind_frame(np.asarray(hx, np.float64), np.asarray(hy, np.float64), downwind)
    return np.stack([su, sc, su * su, sc * sc], axis=-1).astype(np.float32)


def unresolved_variance(moments: np.ndarray) -> np.ndarray:
    """(..., 2) slope variance along / across the wind that filtered moments no longer resolve:
    E[s^2] - E[s]^2, never negative (rounding)."""
    m = np.asarray(moments, np.float64)
    return np.maximum(m[..., 2:] - m[..., :2] ** 2, 0.0)


def box_mip(moments: np.ndarray) -> np.ndarray:
    """One mip level down: the mean of each 2x2 block of an (n, n, C) periodic tile."""
    n = moments.shape[0]
    return moments.reshape(n // 2, 2, n // 2, 2, -1).mean(axis=(1, 3))
