"""The sky around the sun reflected through the facet lobe, not through the map's mips.

The circumsolar sky (the aureole: hundreds of times the sky's radiance within a degree of the
disc, falling to a few times it at 5 degrees) is a second, wider sun. The reference reflects it
facet by facet, so a pixel of the glitter holds its Cox-Munk convolution: the aureole's light
where the facets that mirror the sun also mirror it. Modern read it from the map's mip level of
the facets' spread, a box of that variance aligned to the mip grid and rounded up a level: for
a peak far narrower than the box that spreads the light over two to four times the area, so
the glitter's core held 0.3 of the reflected sky the reference finds (0.10 against 0.31 at
the near glitter of ``scripts/measure_sparkle.py``).

Here the map's excess over the radiance at the edge of a cone around the sun is taken out of
the map the sea reflects (the sky seen directly keeps it) and summed in rings about the sun,
each a Gaussian of its irradiance and its angular variance, reflected as the sun's disc is
(``gl/shaders/glint.glsl`` ``circumsolar_glint``): the same facet lobe, with the ring's spread
where the disc has its own. The map keeps what is left: the sky's smooth part, which its
mips do filter right.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import OPTICS
from ..polar.mapping import polar_uv, texel_directions, texel_solid_angle
from ..vertex.fresnel import fresnel
from .glint import disc_covariance, facet_slope, lambda_of, slope_density

# ring edges, degrees from the sun's centre (glint.glsl's CIRCUMSOLAR_RINGS: as many rings)
RING_EDGES_DEG = (0.0, 0.6, 1.5, 3.5, 8.0)
RINGS = len(RING_EDGES_DEG) - 1


@dataclass(frozen=True)
class Circumsolar:
    """The map the sea reflects (the rings taken out) and the rings: irradiance (RINGS, 3)
    (radiance times solid angle, map units) and per-axis angular variance (RINGS,), rad^2."""

    radiance: np.ndarray
    irradiance: np.ndarray
    variance: np.ndarray

    def uniforms(self) -> dict:
        return {
            "u_ring_irradiance": self.irradiance.astype(np.float32),
            "u_ring_variance": self.variance.astype(np.float32),
        }


def no_rings(radiance: np.ndarray) -> Circumsolar:
    """The map as it is, and rings of no light (no analytic sun, or a calm mirror)."""
    return Circumsolar(radiance, np.zeros((RINGS, 3)), np.zeros(RINGS))


def circumsolar_rings(radiance: np.ndarray, k: float, sun: np.ndarray) -> Circumsolar:
    """Split the map ``radiance`` (n, n, 3, image order) around the unit direction ``sun``: its
    excess over the mean radiance of the cone's rim (the last 10 % of its radius), per
    channel, summed in the rings of RING_EDGES_DEG; the map keeps the rest."""
    n = radiance.shape[0]
    sun = np.asarray(sun, np.float64)
    sun = sun / np.linalg.norm(sun)
    # only the texels of a box around the cone (the map is large, the cone a few degrees)
    cone = math.radians(RING_EDGES_DEG[-1])
    uv = polar_uv(sun, k)
    half = int(math.ceil(2.0 * cone * k * n)) + 2  # texels: d(uv) <= k d(theta) / sin-ish
    col, row = int(uv[0] * n), int((1.0 - uv[1]) * n)
    r0, r1 = max(row - half, 0), min(row + half + 1, n)
    c0, c1 = max(col - half, 0), min(col + half + 1, n)
    dirs = texel_directions(n, k)[r0:r1, c0:c1]
    omega = texel_solid_angle(n, k)[r0:r1, c0:c1]
    ang = np.arccos(np.clip(dirs @ sun, -1.0, 1.0))
    inside = ang < cone
    rim = inside & (ang >= 0.9 * cone)
    if not rim.any():
        return no_rings(radiance)
    box = np.asarray(radiance[r0:r1, c0:c1], np.float64)
    floor = box[rim].mean(axis=0)
    excess = np.where(inside[..., None], np.maximum(box - floor, 0.0), 0.0)
    out = np.array(radiance, np.float32, copy=True)
    out[r0:r1, c0:c1] = (box - excess).astype(np.float32)
    irr = np.zeros((RINGS, 3))
    var = np.zeros(RINGS)
    edges = np.radians(RING_EDGES_DEG)
    for i in range(RINGS):
        ring = inside & (ang >= edges[i]) & (ang < edges[i + 1])
        e = excess[ring] * omega[ring][:, None]
        irr[i] = e.sum(axis=0)
        w = e[:, 1]
        # per-axis variance of the offset from the sun: half its mean square angle
        var[i] = 0.5 * float((w * ang[ring] ** 2).sum() / w.sum()) if w.sum() > 0 else 0.0
    return Circumsolar(out, irr, var)


def circumsolar_glint(
    sun: np.ndarray,
    eye_dir: np.ndarray,
    downwind: np.ndarray,
    mean: np.ndarray,
    var: np.ndarray,
    var_total,
    rings: Circumsolar,
    ior: float = OPTICS.water_ior,
) -> np.ndarray:
    """(..., 3) reflected radiance of the rings (twin of glint.glsl's ``circumsolar_glint``):
    sum_i E_i p_i F / (4 E_z h_z^4 (1 + Lambda_L + Lambda_E)), p_i the facets' Gaussian with
    the ring's covariance J s2_i J^T added (a direction Gaussian in slope space), F / h_z^4 at
    the slope where the two Gaussians overlap, mean + var C_i^-1 d (near grazing the slope
    mirroring the sun's centre can be steep while the facets carrying a wide ring's light sit
    near the mean)."""
    sun = np.asarray(sun, np.float64)
    eye_dir = np.asarray(eye_dir, np.float64)
    eye_dir = eye_dir / np.linalg.norm(eye_dir, axis=-1, keepdims=True)
    wind = np.asarray(downwind, np.float64)
    vt = np.broadcast_to(np.asarray(var_total, np.float64), np.shape(var))
    masking = 1.0 + lambda_of(sun, wind, vt) + lambda_of(eye_dir, wind, vt)
    lit = (sun[..., 2] > 0.0) & (eye_dir[..., 2] > 0.0)
    g = 1.0 / (4.0 * np.where(lit, eye_dir[..., 2], 1.0) * masking)
    mean = np.asarray(mean, np.float64)
    d = facet_slope(sun, eye_dir, wind) - mean
    jj = disc_covariance(sun, eye_dir, wind, 2.0)
    var = np.asarray(var, np.float64)
    across = np.array([-wind[1], wind[0]])
    out = np.zeros(np.shape(g) + (3,))
    for e, s2 in zip(rings.irradiance, rings.variance, strict=True):
        a, b, c = jj[..., 0] * s2 + var[..., 0], jj[..., 1] * s2, jj[..., 2] * s2 + var[..., 1]
        det = np.maximum(a * c - b * b, 1e-30)
        cd = np.stack([c * d[..., 0] - b * d[..., 1], a * d[..., 1] - b * d[..., 0]], -1)
        cd = cd / det[..., None]
        slope = mean + var * cd  # where the ring's and the facets' Gaussians overlap
        world = slope[..., :1] * wind + slope[..., 1:] * across
        h = np.concatenate([-world, np.ones(world.shape[:-1] + (1,))], axis=-1)
        h = h / np.linalg.norm(h, axis=-1, keepdims=True)
        f = fresnel(np.clip(np.sum(h * eye_dir, axis=-1), 0.0, 1.0), ior) / h[..., 2] ** 4
        out += (slope_density(d, a, b, c) * f)[..., None] * e
    return np.where(lit[..., None], g[..., None] * out, 0.0)  # out may be NaN where unlit
