"""Sparkles: the residual's facets counted, not averaged (NumPy twin of
``gl/shaders/sparkle.glsl``).

Below the bump tile's shortest wave the sea is a lattice of flat facets of edge ``l`` anchored
to the surface (they drift downwind at the capillary waves' phase speed c_m); each facet's slope
is the resolved slope plus a Gaussian draw of the residual's variance (along / across the
wind), fixed per facet by a hash of its cell. The reference traces those facets: a ray that hits
one reflects the sun's disc, or not. Modern counts them (Deliot & Belcour 2023): a footprint of N
facets holds k ~ Poisson(N P) lit ones, P the chance one facet mirrors the disc into the eye
(the lobe's density times the disc's area in slope space), N counting the facets its edges
cut too (a lit facet the pixel's edge cuts lights it with the part inside), so the pixel is
the Cox-Munk lobe times k / (N P): its mean is the lobe exactly, its spread the facets'. The
uniform that picks k is a hash of the cell of the drifting lattice holding the pixel's point
(2^n facets an edge, the first as wide as the pixel across: the lattice drifts a fraction of
it a frame; cells numbered across the lattice's periods, so the counts do not repeat with
it), so a sparkle holds while its cell's P stays above the count's threshold and moves with
the lattice: no per-frame noise. Past ``far_facets`` facets a pixel the count hands over
(log-linearly from ``near_facets``) to the lobe itself, so the
far glitter is the expectation it was before sparkles, in both pipelines.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SparkleParams:
    # Facet edge: a quarter of the wavelength 2 pi / k_m = 1.7 cm at which the residual's slope
    # spectrum peaks (where a narrow-band wave's slope changes sign), rounded to the power-of-two
    # fraction of the bump tile nearest it, so the lattice and its coarser cells are periodic on
    # the tile (the 8 m default tile: 2048 facets of 3.9 mm).
    facet_fraction_of_km_wave: float = 0.25
    # Hand-over to the lobe, facets a pixel: counted at <= near, the lobe at >= far (4^5, 4^7:
    # ~13 cm and ~50 cm footprints with 3.9 mm facets), log-linear between.
    near_facets: float = 4.0**5
    far_facets: float = 4.0**7
    # Poisson counts are summed term by term up to this k (P(k > 64) < 1e-9 for N P < 25;
    # where N P is larger the lobe has taken over or the count's spread is below 20 %).
    max_count: int = 64
    # Past this expected count the normal limit lam + sqrt(lam) z(u) replaces the terms.
    normal_from: float = 24.0


SPARKLE = SparkleParams()
# the lobe everywhere (the hand-over below any pixel's count: sparkle() returns 1 at once)
LOBE_ONLY = SparkleParams(near_facets=2.0**-1001, far_facets=2.0**-1000)


def facet_edge(bump_tile_m: float, k_m: float, params: SparkleParams = SPARKLE) -> float:
    """Facet edge l (m): bump_tile / 2^n nearest (in log) to a quarter of 2 pi / k_m."""
    want = params.facet_fraction_of_km_wave * 2 * math.pi / k_m
    n = max(0, round(math.log2(bump_tile_m / want)))
    return bump_tile_m / 2**n


def handover(facets: np.ndarray, params: SparkleParams = SPARKLE) -> np.ndarray:
    """Weight of the counted facets (1 near, 0 far) for a footprint of ``facets`` facets."""
    lo, hi = math.log2(params.near_facets), math.log2(params.far_facets)
    n = np.log2(np.maximum(np.asarray(facets, np.float64), 1e-30))
    return np.clip((hi - n) / (hi - lo), 0.0, 1.0)


def facets_overlapped(facets, across, direction) -> np.ndarray:
    """Facets a footprint of ``facets`` facets, ``across`` facets wide and facets / across
    long along the view's azimuth ``direction`` (..., 2, world xy), overlaps: for a rectangle
    at angle theta to the lattice, placed at random, the area of its Minkowski sum with one
    facet, n + (across + along)(|cos theta| + |sin theta|) + 1."""
    n = np.asarray(facets, np.float64)
    a = np.maximum(np.asarray(across, np.float64), 1e-6)
    d = np.asarray(direction, np.float64)
    d = d / np.maximum(np.linalg.norm(d, axis=-1, keepdims=True), 1e-300)
    return n + (a + n / a) * (np.abs(d[..., 0]) + np.abs(d[..., 1])) + 1.0


def poisson_count(u: np.ndarray, lam: np.ndarray, params: SparkleParams = SPARKLE) -> np.ndarray:
    """The k with CDF(k - 1) <= u < CDF(k) of Poisson(lam): the inverse CDF, term by term; past
    ``normal_from`` its normal limit (the logistic quantile of unit variance for z)."""
    u = np.asarray(u, np.float64)
    lam = np.asarray(lam, np.float64)
    z = math.sqrt(3) / math.pi * np.log(np.maximum(u, 1e-7) / np.maximum(1 - u, 1e-7))
    normal = np.maximum(lam + np.sqrt(lam) * z, 0.0)
    lam_terms = np.minimum(lam, params.normal_from)
    term = np.exp(-lam_terms)
    cdf = term.copy()
    k = np.zeros(np.broadcast(u, lam).shape)
    for i in range(1, params.max_count + 1):
        more = u >= cdf
        k = k + more
        term = term * lam_terms / i
        cdf = cdf + term
    return np.where(lam > params.normal_from, normal, k)


def pcg(v: np.ndarray) -> np.ndarray:
    """The shaders' PCG hash of uint32 values (reference.frag's ``pcg``)."""
    v = np.asarray(v, np.uint64) & 0xFFFFFFFF
    state = (v * 747796405 + 2891336453) & 0xFFFFFFFF
    word = (((state >> ((state >> 28) + 4)) ^ state) * 277803737) & 0xFFFFFFFF
    return ((word >> 22) ^ word) & 0xFFFFFFFF


def cell_uniform(cx: np.ndarray, cy: np.ndarray, level: np.ndarray, salt: int) -> np.ndarray:
    """Uniform in [0, 1) of lattice cell (cx, cy) at ``level`` (uint32 arithmetic as GLSL)."""
    inner = pcg(np.asarray(level, np.uint64) + salt)
    cx = np.asarray(cx, np.int64).astype(np.uint64) & 0xFFFFFFFF  # GLSL's uint(int): its bits
    cy = np.asarray(cy, np.int64).astype(np.uint64) & 0xFFFFFFFF
    h = pcg(cx + pcg(cy + inner))
    return (h >> 8).astype(np.float64) / 16777216.0


def disc_slope_area(sun: np.ndarray, eye_dir: np.ndarray, solid_angle: float) -> np.ndarray:
    """Area in slope space of the facets that mirror the disc into ``eye_dir``:
    d zeta = d omega_h / h_z^3 and d omega_h = d omega_sun / (4 h.l)."""
    h = np.asarray(sun, np.float64) + np.asarray(eye_dir, np.float64)
    h = h / np.linalg.norm(h, axis=-1, keepdims=True)
    return solid_angle / (4.0 * np.sum(h * sun, axis=-1) * h[..., 2] ** 3)


def sparkle_uniforms(waves, eye_xy, t: float, seed: int, params: SparkleParams = SPARKLE) -> dict:
    """The shaders' lattice uniforms for a wind sea at time t seen from ``eye_xy``: u_facet
    (edge, period, log2 near, log2 far), u_facet_origin (the eye's place on the drifting
    lattice, modulo its period, in float64 here), u_facet_tile (which period holds it, modulo
    2^16: the count's cells are numbered across periods), u_facet_salt."""
    period = float(waves.bump.tile_m)
    edge = facet_edge(period, waves.spectrum.params.k_m, params)
    drift = waves.spectrum.params.c_m * float(t) * np.asarray(waves.spectrum.downwind, float)
    q = np.asarray(eye_xy, np.float64)[:2] - drift
    tile = np.floor(q / period)
    origin = q - tile * period
    return {
        "u_facet": (edge, period, math.log2(params.near_facets), math.log2(params.far_facets)),
        "u_facet_origin": (float(origin[0]), float(origin[1])),
        "u_facet_tile": tuple(int(v) % 65536 for v in tile),
        "u_facet_salt": int(seed) & 0xFFFF,
    }


def count_cell(offset: np.ndarray, size: float, uniforms: dict) -> np.ndarray:
    """(..., 2) int64 index of the count's cell (``size`` facets an edge) holding the sea points
    ``offset`` (..., 2) from the eye, numbered across the lattice's periods (modulo 2^16 of
    them), as sparkle.glsl's ``count_cell``: the counts do not repeat with the lattice."""
    edge, period = uniforms["u_facet"][:2]
    f = np.asarray(offset, np.float64) + np.asarray(uniforms["u_facet_origin"])
    tile = np.floor(f / period)
    per = period / edge / size
    inner = np.minimum(np.floor((f - tile * period) / edge / size), per - 1)
    wrapped = (np.asarray(uniforms["u_facet_tile"], np.int64) + tile.astype(np.int64)) & 0xFFFF
    return inner.astype(np.int64) + wrapped * int(round(per))
