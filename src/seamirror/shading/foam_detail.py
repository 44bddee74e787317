"""Crisp near-field foam: the filtered coverage W turned into foam with edges and streaks where
the pixel footprint resolves them, with the same expectation (NumPy twin of
gl/shaders/foam_detail.glsl).

A fixed streak texture n(x) (drawn downwind, drifting with the foam) has a uniform histogram on
[0, 1]. A pixel of coverage W and footprint f shows h = clamp((s - n) / d + 1/2, 0, 1), a ramp
of width d = f / edge_m (in n) around the level s. For n ~ U[0, 1], E[h] = F_d(s), the
distribution of n + d (u - 1/2) with u ~ U[0, 1]; s = F_d^-1(W) makes E[h] = W exactly, so the
foam's area-weighted fraction is that of W. As f grows, h hands over linearly to W itself
(an unbiased mix of two unbiased values); the reflectance weight follows as rho h / W. The
reference samples the same texture at each hit with d -> 0: white where n < W.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..waves.sampling import bilinear_periodic


@dataclass(frozen=True)
class DetailParams:
    # texels per tile edge and the tile, m (6 cm texels: a streak is several texels wide)
    size: int = 512
    tile_m: float = 32.0
    # Gaussian correlation lengths of the streaks along and across the wind, m
    along_m: float = 2.5
    across_m: float = 0.25
    # footprint at which the ramp spans the whole range of n; from half of it (the streaks'
    # width) the pixel hands over to W, reached here, before the streaks would alias
    edge_m: float = 0.5
    seed: int = 20261218


DETAIL = DetailParams()
D_MIN = 1.0e-3  # the narrowest ramp (a point sample: a step)
# W within this of 0 or 1 is shown as it is: the streaks would change it by less than a display
# level, and h and W have the same mean, so leaving it keeps the coverage (and skips the work)
W_FLOOR = 0.004


@functools.cache
def detail_texture(params: DetailParams = DETAIL) -> np.ndarray:
    """(size, size) uint8 streak texture, [j, i] at (across, along) = (j, i) tile/size, periodic:
    Gaussian-filtered white noise (long along the wind), rank-transformed so every 8-bit level
    holds the same number of texels (texel k reads as n = (k + 1/2) / 256)."""
    n = params.size
    rng = np.random.default_rng(params.seed)
    white = rng.standard_normal((n, n)).astype(np.float32)
    k = 2.0 * math.pi * np.fft.fftfreq(n, params.tile_m / n)
    kr = 2.0 * math.pi * np.fft.rfftfreq(n, params.tile_m / n)
    # amplitude filter of a Gaussian autocorrelation exp(-r^2 / (2 l^2)) per axis
    filt = np.exp(
        -0.25 * ((k[:, None] * params.across_m) ** 2 + (kr[None, :] * params.along_m) ** 2)
    )
    field = np.fft.irfft2(np.fft.rfft2(white) * filt, s=(n, n))
    rank = np.empty(n * n, np.int64)
    rank[np.argsort(field, axis=None, kind="stable")] = np.arange(n * n)
    return (rank * 256 // (n * n)).astype(np.uint8).reshape(n, n)


def noise_value(texel):
    """The shader's n from a texel read (the texture's unorm value k / 255): (k + 1/2) / 256."""
    return np.asarray(texel, np.float64) * (255.0 / 256.0) + 0.5 / 256.0


def level(w, d):
    """s = F_d^-1(W): the ramp's level for which E[h] = W (d <= 1)."""
    w = np.clip(np.asarray(w, np.float64), 0.0, 1.0)
    d = np.asarray(d, np.float64)
    low = np.sqrt(2.0 * d * w) - 0.5 * d
    high = 1.0 + 0.5 * d - np.sqrt(2.0 * d * (1.0 - w))
    return np.where(w < 0.5 * d, low, np.where(w > 1.0 - 0.5 * d, high, w))


def sharpen(w, rho, n, q, floor: float = W_FLOOR) -> tuple[np.ndarray, np.ndarray]:
    """(W, rho) of a pixel of filtered coverage ``w`` and weight ``rho`` whose streak texture
    reads ``n`` and whose footprint is ``q`` edge lengths: the crisp foam, handed over to w as
    q goes from 1/2 to 1 (and w itself within ``floor`` of 0 or 1: foam_detail.glsl's
    foam_detail; 0: foam_sharp's every w)."""
    w = np.asarray(w, np.float64)
    q = np.asarray(q, np.float64)
    d = np.clip(q, D_MIN, 1.0)
    h = np.clip((level(w, d) - np.asarray(n, np.float64)) / d + 0.5, 0.0, 1.0)
    out = h + np.clip(2.0 * q - 1.0, 0.0, 1.0) * (w - h)
    keep = (w >= floor) & (w <= 1.0 - floor) & (w > 0.0) & (q < 1.0)
    out = np.where(keep, out, w)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(w > 0.0, np.asarray(rho, np.float64) * out / w, 0.0)
    return out, r


def drift_offset(drift: np.ndarray, t: float, period: float | None, params: DetailParams = DETAIL):
    """The streaks' downwind offset at time t, m (float64, modulo the tile): the foam's drift
    speed; on a looping sea rounded to a whole number of tiles a period, so the loop closes."""
    speed = float(np.linalg.norm(drift))
    if period is not None and period > 0.0:
        tiles = round(speed * period / params.tile_m)
        speed = tiles * params.tile_m / period
        t = t % period
    return (speed * t) % params.tile_m


def origin(eye_xy, wind, shift: float, params: DetailParams = DETAIL) -> tuple[float, float]:
    """Texture coordinates (along, across) of the point ``eye_xy`` (float64) with the streaks
    moved ``shift`` m downwind: the shaders add the offset of a point from it."""
    e = np.asarray(eye_xy, np.float64)
    wx, wy = float(wind[0]), float(wind[1])
    u = (e[0] * wx + e[1] * wy - shift) % params.tile_m
    c = (-e[0] * wy + e[1] * wx) % params.tile_m
    half = 0.5 / params.size  # texel i sits at i tile / size
    return (u / params.tile_m + half, c / params.tile_m + half)


def sample(xy, wind, shift: float, params: DetailParams = DETAIL) -> np.ndarray:
    """n at world points xy (N, 2), bilinear and periodic as the shaders read it."""
    xy = np.asarray(xy, np.float64).reshape(-1, 2)
    wx, wy = float(wind[0]), float(wind[1])
    u = xy[:, 0] * wx + xy[:, 1] * wy - shift
    c = -xy[:, 0] * wy + xy[:, 1] * wx
    table = detail_texture(params).astype(np.float64).reshape(-1, 1) / 255.0
    uc = np.stack([u, c], axis=-1)
    v = bilinear_periodic(table, np.zeros(1, np.int64), params.size, params.tile_m, uc)
    return noise_value(v[:, 0])


def uniforms(eye_xy, wind, shift: float, params: DetailParams = DETAIL) -> dict:
    """foam_detail.glsl's uniforms for an eye at eye_xy."""
    return {
        "u_foam_detail_frame": (
            float(wind[0]),
            float(wind[1]),
            1.0 / params.tile_m,
            1.0 / params.edge_m,
        ),
        "u_foam_detail_origin": origin(eye_xy, wind, shift, params),
    }
