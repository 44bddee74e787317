"""The world-space polar ("heliodon") map: the one definition of direction <-> (s, t).

Centre = zenith, radius grows linearly with the zenith angle: r = k * theta.
s grows east (+X), t grows north (+Y). Image layout: column i <-> s = (i + 0.5) / N,
row j from the top <-> t = 1 - (j + 0.5) / N (a plan view of the sky from above).
The GLSL twin lives in ``seamirror/gl/shaders/polar.glsl``; tests compare the two.
"""

from __future__ import annotations

import functools

import numpy as np

from ..constants import POLAR

HALF_PI = 0.5 * np.pi


def direction(azimuth_deg, elevation_deg) -> np.ndarray:
    """Unit vector for azimuth (from north, clockwise to east) and elevation, degrees."""
    az, el = np.broadcast_arrays(
        np.radians(np.asarray(azimuth_deg, dtype=np.float64)),
        np.radians(np.asarray(elevation_deg, dtype=np.float64)),
    )
    return np.stack([np.sin(az) * np.cos(el), np.cos(az) * np.cos(el), np.sin(el)], axis=-1)


def azimuth_elevation(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of :func:`direction`: (azimuth in [0, 360), elevation), degrees."""
    d = np.asarray(d, dtype=np.float64)
    az = np.degrees(np.arctan2(d[..., 0], d[..., 1])) % 360.0
    el = np.degrees(np.arcsin(np.clip(d[..., 2] / np.linalg.norm(d, axis=-1), -1.0, 1.0)))
    return az, el


def polar_uv(d: np.ndarray, k: float = POLAR.k) -> np.ndarray:
    """Texture coordinates (..., 2) of directions d (..., 3); d need not be unit length."""
    d = np.asarray(d, dtype=np.float64)
    theta = np.arctan2(np.hypot(d[..., 0], d[..., 1]), d[..., 2])  # = acos(z / |d|)
    phi = np.arctan2(d[..., 1], d[..., 0])  # atan2(0, 0) = 0: the zenith maps to the centre
    r = k * theta
    return np.stack([0.5 + r * np.cos(phi), 0.5 + r * np.sin(phi)], axis=-1)


def polar_dir(uv: np.ndarray, k: float = POLAR.k) -> np.ndarray:
    """Unit directions (..., 3) of texture coordinates uv (..., 2): inverse of polar_uv."""
    uv = np.asarray(uv, dtype=np.float64)
    dx, dy = uv[..., 0] - 0.5, uv[..., 1] - 0.5
    theta = np.hypot(dx, dy) / k
    phi = np.arctan2(dy, dx)
    st = np.sin(theta)
    return np.stack([st * np.cos(phi), st * np.sin(phi), np.cos(theta)], axis=-1)


def horizon_radius(k: float = POLAR.k) -> float:
    """Radius of the horizon ring in texture units (0.456 for the default k)."""
    return k * HALF_PI


def texel_uv(n: int) -> np.ndarray:
    """(s, t) of each texel centre of an n x n map, in image order (row 0 = north)."""
    c = (np.arange(n) + 0.5) / n
    s, t = np.meshgrid(c, c[::-1])
    return np.stack([s, t], axis=-1)


@functools.lru_cache(maxsize=2)
def texel_directions(n: int, k: float = POLAR.k) -> np.ndarray:
    """Unit direction (n, n, 3) of each texel centre, in image order. Read-only: one array
    per map size for every caller (a dataset's every sample reads it several times: the
    circumsolar rings, the water's and the foam's sky integrals)."""
    out = polar_dir(texel_uv(n), k)
    out.flags.writeable = False
    return out


@functools.lru_cache(maxsize=4)
def texel_solid_angle(n: int, k: float = POLAR.k) -> np.ndarray:
    """Solid angle (n, n) of each texel: dOmega = sin(theta) / (k^2 theta) ds dt. Read-only:
    one array per map size for every caller (a dataset's every sample paints its moon and
    planets through it)."""
    uv = texel_uv(n)
    theta = np.hypot(uv[..., 0] - 0.5, uv[..., 1] - 0.5) / k
    # sin(theta)/theta -> 1 at the zenith; np.sinc(x) = sin(pi x)/(pi x)
    out = np.sinc(theta / np.pi) / (k * k) / (n * n)
    out.flags.writeable = False
    return out


def uv_to_pixel(uv: np.ndarray, n: int) -> np.ndarray:
    """Continuous (column, row) pixel coordinates of uv, row counted from the top."""
    uv = np.asarray(uv, dtype=np.float64)
    return np.stack([uv[..., 0] * n - 0.5, (1.0 - uv[..., 1]) * n - 0.5], axis=-1)
