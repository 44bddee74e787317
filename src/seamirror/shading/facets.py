"""Fresnel averaged over the facets a pixel does not resolve (NumPy twin of
``gl/shaders/facets.glsl``).

A pixel's sea is its resolved normal N tilted by unresolved slopes z = (z_a, z_c), Gaussian of
variance sigma^2 per axis, z_a toward the eye. The eye sees a facet in proportion to its
projected area, max(0, E.m~) with m~ = N + z_a a + z_c c (the unnormalised facet normal; a is the
tangent toward the eye): normalised over the slopes, this is the visible-facet distribution of
Smith's masking (its integral is cos(theta_v) (1 + Lambda), Lambda Smith's for Gaussian slopes).
Over it:

- E[F] = <F(E.m)>, the reflectance the pixel shows (Bruneton, Neyret & Holzschuch 2010 fit it
  analytically; we tabulate it exactly), and
- z_F = <F z_a> / <F>, the Fresnel-weighted mean slope toward the eye: the reflected sky is
  looked up at the facet of that slope, its spread as before (``filtering``).

Near the horizon a mean normal sees F ~ 0.8-0.97 while the facets facing the eye, the ones the
pixel mostly shows, reflect far less: E[F] is 0.3-0.5 there.

The table holds E[F] / F(mu) (exactly 1 on a mirror, so a calm sea keeps its exact Fresnel) and
z_F over (sqrt(mu), sigma / SIGMA_MAX), mu = E.N; read bilinearly at texel centres, as GL does.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..constants import OPTICS
from ..vertex.fresnel import fresnel


@dataclass(frozen=True)
class FacetTable:
    mu_nodes: int = 64  # along sqrt(mu): dense toward grazing, where E[F] changes fastest
    sigma_nodes: int = 32
    # slope deviation at the table's edge (beyond: clamped): a 25 m/s sea's whole slope
    # variance is ~0.08 per axis (sigma 0.28); footprints near the horizon add to it
    sigma_max: float = 0.6
    span: float = 6.0  # slopes integrated over +-span sigma
    along: int = 64  # midpoint nodes along the slope toward the eye
    across: int = 12  # and across it (F depends on it only through |m~|)


FACETS = FacetTable()


def facet_average(mu, sigma, ior: float = OPTICS.water_ior, t: FacetTable = FACETS):
    """(E[F], z_F) over visible facets for view cosines mu and slope deviations sigma
    (broadcast; sigma = 0: (F(mu), 0))."""
    mu, sigma = np.broadcast_arrays(np.asarray(mu, np.float64), np.asarray(sigma, np.float64))
    s = np.sqrt(np.maximum(1.0 - mu * mu, 0.0))
    x_a = (np.arange(t.along) + 0.5) / t.along * 2.0 - 1.0  # unit nodes in [-1, 1]
    x_c = (np.arange(t.across) + 0.5) / t.across * 2.0 - 1.0
    za = (t.span * x_a)[:, None]  # in sigma units
    zc = (t.span * x_c)[None, :]
    gauss = np.exp(-0.5 * (za * za + zc * zc))  # (A, C), the common dz cancels
    m = mu[..., None, None]
    a = (sigma * s)[..., None, None] * za  # E.m~ - mu
    sg = sigma[..., None, None]
    vis = np.maximum(m + a, 0.0) * gauss
    cos_i = (m + a) / np.sqrt(1.0 + (sg * za) ** 2 + (sg * zc) ** 2)
    f = fresnel(np.clip(cos_i, 0.0, 1.0), ior)
    total = vis.sum(axis=(-1, -2))
    flat = total <= 0.0
    total = np.where(flat, 1.0, total)
    ef = (f * vis).sum(axis=(-1, -2)) / total
    zf = (f * vis * sg * za).sum(axis=(-1, -2)) / np.maximum(ef * total, 1e-30)
    ef = np.where(flat | (sigma == 0.0), fresnel(mu, ior), ef)
    zf = np.where(flat | (sigma == 0.0), 0.0, zf)
    return ef, zf


@functools.lru_cache(maxsize=2)
def facet_table(ior: float = OPTICS.water_ior, t: FacetTable = FACETS) -> np.ndarray:
    """(sigma_nodes, mu_nodes, 2) float32: E[F] / F(mu) and z_F; row j at sigma =
    sigma_max j / (sigma_nodes - 1), column i at mu = (i / (mu_nodes - 1))^2 (~0.15 s, once
    a process)."""
    mu = (np.arange(t.mu_nodes) / (t.mu_nodes - 1)) ** 2
    sigma = np.arange(t.sigma_nodes) / (t.sigma_nodes - 1) * t.sigma_max
    out = np.empty((t.sigma_nodes, t.mu_nodes, 2), np.float32)
    for j, sg in enumerate(sigma):  # a row at a time: (64, 64, 12) doubles, not (32, ...)
        ef, zf = facet_average(mu, np.full_like(mu, sg), ior, t)
        out[j, :, 0] = ef / fresnel(mu, ior)
        out[j, :, 1] = zf
    out.flags.writeable = False
    return out


def facet_lookup(mu, sigma2, table: np.ndarray | None = None, t: FacetTable = FACETS):
    """(E[F] / F(mu), z_F) read from the table as facets.glsl does: bilinear between the nodes
    at (sqrt(mu), sqrt(sigma2) / sigma_max), both clamped to [0, 1]."""
    tab = facet_table() if table is None else table
    x = np.sqrt(np.clip(np.asarray(mu, np.float64), 0.0, 1.0)) * (t.mu_nodes - 1)
    y = np.clip(np.sqrt(np.maximum(sigma2, 0.0)) / t.sigma_max, 0.0, 1.0) * (t.sigma_nodes - 1)
    x0 = np.minimum(np.floor(x).astype(int), t.mu_nodes - 2)
    y0 = np.minimum(np.floor(y).astype(int), t.sigma_nodes - 2)
    wx, wy = (x - x0)[..., None], (y - y0)[..., None]
    top = tab[y0, x0] * (1 - wx) + tab[y0, x0 + 1] * wx
    bottom = tab[y0 + 1, x0] * (1 - wx) + tab[y0 + 1, x0 + 1] * wx
    v = top * (1 - wy) + bottom * wy
    return v[..., 0], v[..., 1]
