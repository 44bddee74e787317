"""The sun's glint on Gaussian facet slopes (NumPy twin of ``gl/shaders/glint.glsl``).

Cox & Munk (1954) with Smith masking as in Bruneton, Neyret & Holzschuch (2010):

    L = L_sun Omega_sun F(h.l) p(zeta_h - mean) / (4 E_z h_z^4 (1 + Lambda(l) + Lambda(E)))

h the half vector of the sun direction l and the direction to the eye E, zeta_h = -h_xy / h_z
the slope of the facet that mirrors the sun into the eye, p the Gaussian density of the
unresolved slopes (mean: the resolved slope at the pixel), Lambda Smith's masking function of
the whole sea's slope variance. The sun's disc (a uniform disc of angular radius r) adds the
covariance J diag(r^2/4) J^T of the facet slope, J = d zeta_h / d l. Slopes in the wind frame.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import OPTICS
from ..vertex.fresnel import fresnel
from .moments import wind_axes

_erfc = np.vectorize(math.erfc, otypes=[float])


def smith_lambda(v: np.ndarray) -> np.ndarray:
    """Smith's Lambda for Gaussian slopes, v = mu / sqrt(2 sigma^2 (1 - mu^2)) > 0."""
    v = np.maximum(np.asarray(v, np.float64), 1e-4)
    out = (np.exp(-v * v) - v * math.sqrt(math.pi) * _erfc(v)) / (2 * v * math.sqrt(math.pi))
    return np.where(v > 4.0, 0.0, np.maximum(out, 0.0))


def lambda_of(w: np.ndarray, downwind: np.ndarray, var: np.ndarray) -> np.ndarray:
    """Lambda of directions w (..., 3) over slopes of variance var = (along, across)."""
    w = np.asarray(w, np.float64)
    u, c = wind_axes(downwind)
    rho = np.hypot(w[..., 0], w[..., 1])
    safe = np.maximum(rho, 1e-12)
    au = (w[..., 0] * u[0] + w[..., 1] * u[1]) / safe
    ac = (w[..., 0] * c[0] + w[..., 1] * c[1]) / safe
    var = np.asarray(var, np.float64)
    s2 = np.maximum(au * au * var[..., 0] + ac * ac * var[..., 1], 1e-12)
    mu = np.clip(w[..., 2], -1.0, 1.0)
    lam = smith_lambda(mu / np.sqrt(2 * s2 * np.maximum(1 - mu * mu, 1e-12)))
    return np.where(rho < 1e-6, 0.0, lam)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def facet_slope(sun: np.ndarray, eye_dir: np.ndarray, downwind: np.ndarray) -> np.ndarray:
    """(..., 2) slope (along, across the wind) of the facet mirroring ``sun`` into ``eye_dir``
    (both unit vectors away from the surface)."""
    h = _unit(np.asarray(sun, np.float64) + np.asarray(eye_dir, np.float64))
    zx, zy = -h[..., 0] / h[..., 2], -h[..., 1] / h[..., 2]
    u, c = wind_axes(downwind)
    return np.stack([zx * u[0] + zy * u[1], zx * c[0] + zy * c[1]], axis=-1)


def disc_covariance(
    sun: np.ndarray, eye_dir: np.ndarray, downwind: np.ndarray, radius: float
) -> np.ndarray:
    """(..., 3) covariance (xx, xy, yy) of facet slopes over a uniform sun disc."""
    sun = np.asarray(sun, np.float64)
    e1 = np.cross(sun, [0.0, 0.0, 1.0])
    n1 = np.linalg.norm(e1, axis=-1, keepdims=True)
    e1 = np.where(n1 > 1e-6, e1 / np.maximum(n1, 1e-300), [1.0, 0.0, 0.0])
    e2 = np.cross(sun, e1)
    # the facet slope z = -s.xy / s.z (s = sun + eye) moves by -(e.xy + z e.z) / s.z per
    # radian of the sun along a unit e across the disc (first order)
    s = sun + np.asarray(eye_dir, np.float64)
    z = -s[..., :2] / s[..., 2:]
    u, c = wind_axes(downwind)
    j1, j2 = [
        (g @ np.array([u, c]).T)
        for g in (-(e[..., :2] + z * e[..., 2:]) / s[..., 2:] for e in (e1, e2))
    ]
    v = 0.25 * radius * radius
    return v * np.stack(
        [
            j1[..., 0] ** 2 + j2[..., 0] ** 2,
            j1[..., 0] * j1[..., 1] + j2[..., 0] * j2[..., 1],
            j1[..., 1] ** 2 + j2[..., 1] ** 2,
        ],
        axis=-1,
    )


def slope_density(d: np.ndarray, a, b, c) -> np.ndarray:
    """The density at slope offsets ``d`` (..., 2) of a Gaussian of covariance [[a, b], [b, c]]
    (its determinant floored, so a lobe narrower than the float grid stays finite)."""
    det = np.maximum(a * c - b * b, 1e-30)
    q = (c * d[..., 0] ** 2 - 2 * b * d[..., 0] * d[..., 1] + a * d[..., 1] ** 2) / det
    return np.exp(-0.5 * q) / (2 * math.pi * np.sqrt(det))


def facet_weight(
    sun: np.ndarray,
    eye_dir: np.ndarray,
    downwind: np.ndarray,
    var_total,
    ior: float = OPTICS.water_ior,
) -> np.ndarray:
    """F(h.l) / (4 E_z h_z^4 (1 + Lambda(l) + Lambda(E))): the radiance reflected per unit
    irradiance from ``sun`` and unit density of the facet slope that mirrors it into the unit
    ``eye_dir``; 0 where either is below the horizon, and only there."""
    sun = np.asarray(sun, np.float64)
    eye_dir = np.asarray(eye_dir, np.float64)
    h = _unit(sun + eye_dir)
    vt = np.asarray(var_total, np.float64)
    lambda_sun = lambda_of(sun, downwind, vt)  # the shader takes it as a uniform
    masking = 1 + lambda_sun + lambda_of(eye_dir, downwind, vt)
    g = fresnel(np.sum(h * sun, axis=-1), ior) / (4 * eye_dir[..., 2] * h[..., 2] ** 4 * masking)
    return np.where((sun[..., 2] > 0) & (eye_dir[..., 2] > 0), g, 0.0)


def sun_lobe(
    sun: np.ndarray,
    eye_dir: np.ndarray,
    downwind: np.ndarray,
    mean: np.ndarray,
    var: np.ndarray,
    var_total,
    radius: float,
    solid_angle: float,
    ior: float = OPTICS.water_ior,
) -> np.ndarray:
    """Reflected sun radiance per unit sun radiance (see the module docstring)."""
    eye_dir = _unit(np.asarray(eye_dir, np.float64))
    d = facet_slope(sun, eye_dir, downwind) - np.asarray(mean, np.float64)
    cov = disc_covariance(sun, eye_dir, downwind, radius)
    var = np.asarray(var, np.float64)
    vt = np.broadcast_to(np.asarray(var_total, np.float64), var.shape)
    p = slope_density(d, cov[..., 0] + var[..., 0], cov[..., 1], cov[..., 2] + var[..., 1])
    g = facet_weight(sun, eye_dir, downwind, vt, ior)
    return np.where(g > 0, solid_angle * g * p, 0.0)  # p may be NaN where unlit


def disc_solid_angle(radius: float) -> float:
    """Solid angle of a disc of angular radius ``radius`` (radians): 2 pi (1 - cos r)."""
    return 2 * math.pi * (1 - math.cos(radius))
