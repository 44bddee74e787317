"""The sun's glint on a two-scale sea (NumPy twin of two_scale.glsl).

The ripples finer than the bump band (the residual, variance r per wind axis) ride on the longer
slopes: those a pixel resolves (its mean slope m) and those its footprint filtered away
(variance B = var - r). A ripple facet is masked and shadowed at the eye's and the sun's angles
to the patch it rides on, as the reference shades its traced patches (the residual's Smith in
the hit's frame), not at their angles to the mean plane: a low sun grazes a wave face that
tilts toward the eye, and the ripples on it shadow each other there (the two-scale model of sea
scattering). One Gaussian of all the slopes and Smith's masking of the whole sea (Cox-Munk with
Bruneton et al.'s Lambda, ``shading.glint.sun_lobe``) is the one-scale limit.

Given that the glint facet's whole slope is zeta, the patch's slope is Gaussian with mean
m + B / (B + r) (zeta - m) and covariance B r / (B + r); the expectation of the residual's Smith
factor 1 / (1 + Lambda_E + Lambda_L) over it, zero where the patch faces away from the eye or
the sun, is taken on five sigma points (the centre, weight 1/3, and +-sqrt(3) sigma along each
wind axis, 1/6 each). The longer unresolved slopes hide part of what the resolved normal shows
(Smith's masking of B at the eye's angle to it); their shadowing of the sun is left out, as the
reference traces no shadow rays. The radiance is E_sun F p / (4 (E.N / N_z) h_z^4) times that
factor: E.N / N_z is the resolved patch's projected area per unit area of the mean plane, so
the value is the radiance of the patch the pixel shows (as the reference traces it; on a level
mean, N = z, it is Cox-Munk's E_z).
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import OPTICS
from ..vertex.fresnel import fresnel
from .glint import disc_covariance, facet_slope

# the lobe is cut to 0 past 1e-6 of its peak: q = d^T var^-1 d > -2 ln 1e-6 (the disc's own
# spread, ~1e-6 of the slopes' variance, left out of this q)
CUT_Q = -2.0 * math.log(1e-6)

SIGMA_POINTS = (  # (offset in sigma along the wind, across, weight)
    (0.0, 0.0, 1.0 / 3.0),
    (math.sqrt(3.0), 0.0, 1.0 / 6.0),
    (-math.sqrt(3.0), 0.0, 1.0 / 6.0),
    (0.0, math.sqrt(3.0), 1.0 / 6.0),
    (0.0, -math.sqrt(3.0), 1.0 / 6.0),
)


def _across(wind: np.ndarray) -> np.ndarray:
    return np.array([-wind[1], wind[0]])


def wind_slope_normal(g: np.ndarray, downwind) -> np.ndarray:
    """Unit normals (..., 3) of slopes g (..., 2) given in the wind frame."""
    wind = np.asarray(downwind, np.float64)
    g = np.asarray(g, np.float64)
    s = g[..., :1] * wind + g[..., 1:] * _across(wind)
    n = np.concatenate([-s, np.ones(s.shape[:-1] + (1,))], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def lambda_fit(v: np.ndarray) -> np.ndarray:
    """Smith's Lambda of Gaussian slopes by Walter et al.'s (2007) rational fit of G1 (within
    about 1 %), v = mu / sqrt(2 sigma^2 (1 - mu^2)); 0 from v = 1.6."""
    v = np.maximum(np.asarray(v, np.float64), 1e-4)
    fit = (1.0 - 1.259 * v + 0.396 * v * v) / (3.535 * v + 2.181 * v * v)
    return np.where(v < 1.6, fit, 0.0)


def patch_lambda(mu: np.ndarray, w: np.ndarray, downwind, var) -> np.ndarray:
    """Smith's Lambda at cosine ``mu`` to a patch, the slopes' variance ``var`` (wind frame)
    taken along the azimuth of direction ``w``."""
    wind = np.asarray(downwind, np.float64)
    w = np.asarray(w, np.float64)
    rho = np.hypot(w[..., 0], w[..., 1])
    a = np.stack([w[..., :2] @ wind, w[..., :2] @ _across(wind)], axis=-1)
    a = np.where(rho[..., None] > 1e-6, a / np.maximum(rho, 1e-300)[..., None], math.sqrt(0.5))
    s2 = np.maximum(np.sum(a * a * np.asarray(var, np.float64), axis=-1), 1e-12)
    mu = np.asarray(mu, np.float64)
    v = mu / np.sqrt(2.0 * s2 * np.maximum(1.0 - mu * mu, 1e-12))
    return lambda_fit(v)


def two_scale_shadowing(sun, eye_dir, downwind, mean, var, residual) -> np.ndarray:
    """The glint facet's masking-shadowing factor (in place of 1 / (1 + Lambda_L + Lambda_E)):
    ``mean``, ``var`` the pixel's resolved slope and unresolved variance (wind frame),
    ``residual`` the ripples' part of ``var``."""
    sun, eye = np.asarray(sun, np.float64), np.asarray(eye_dir, np.float64)
    var, mean = np.asarray(var, np.float64), np.asarray(mean, np.float64)
    r = np.maximum(np.broadcast_to(np.asarray(residual, np.float64), var.shape), 1e-12)
    big = np.maximum(var - r, 0.0)
    share = big / (big + r)
    g0 = mean + share * (facet_slope(sun, eye, downwind) - mean)
    sd = np.sqrt(share * r)
    total = np.zeros(np.broadcast_shapes(g0.shape[:-1], sun.shape[:-1], eye.shape[:-1]))
    for du, dc, weight in SIGMA_POINTS:
        n = wind_slope_normal(g0 + np.array([du, dc]) * sd, downwind)
        mv, ml = np.sum(eye * n, axis=-1), np.sum(sun * n, axis=-1)
        m = 1.0 + patch_lambda(mv, eye, downwind, r) + patch_lambda(ml, sun, downwind, r)
        total += np.where((mv > 0) & (ml > 0), weight / m, 0.0)
    mn = np.maximum(np.sum(eye * wind_slope_normal(mean, downwind), axis=-1), 0.0)
    return total / (1.0 + patch_lambda(mn, eye, downwind, big))


def two_scale_lobe(
    sun,
    eye_dir,
    downwind,
    mean,
    var,
    residual,
    radius: float,
    solid_angle: float,
    ior: float = OPTICS.water_ior,
) -> np.ndarray:
    """Reflected sun radiance per unit sun radiance (see the module docstring); the density
    is ``shading.glint``'s (the disc's size as extra slope covariance)."""
    sun = np.asarray(sun, np.float64)
    eye = np.asarray(eye_dir, np.float64)
    eye = eye / np.linalg.norm(eye, axis=-1, keepdims=True)
    wind = np.asarray(downwind, np.float64)
    h = sun + eye
    h = h / np.linalg.norm(h, axis=-1, keepdims=True)
    d = facet_slope(sun, eye, wind) - np.asarray(mean, np.float64)
    cov = disc_covariance(sun, eye, wind, radius)
    var = np.asarray(var, np.float64)
    far = np.sum(d * d / np.maximum(var, 1e-12), axis=-1) > CUT_Q
    a, b, c = cov[..., 0] + var[..., 0], cov[..., 1], cov[..., 2] + var[..., 1]
    det = np.maximum(a * c - b * b, 1e-30)
    q = (c * d[..., 0] ** 2 - 2 * b * d[..., 0] * d[..., 1] + a * d[..., 1] ** 2) / det
    p = np.exp(-0.5 * q) / (2 * math.pi * np.sqrt(det))
    f = fresnel(np.sum(h * sun, axis=-1), ior)
    n = wind_slope_normal(mean, wind)
    area = np.maximum(np.sum(eye * n, axis=-1), 1e-3) / n[..., 2]
    out = (
        solid_angle
        * f
        * p
        * two_scale_shadowing(sun, eye, wind, mean, var, residual)
        / (4 * area * h[..., 2] ** 4)
    )
    return np.where((sun[..., 2] > 0) & (eye[..., 2] > 0) & ~far, out, 0.0)
