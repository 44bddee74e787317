"""The wind sea's radial laws given ``omega(k)`` by their caller (computed once for several)
are the same bits as each computing it, on every sea kind (deep, finite depth, swell), and
``band_slope_split``, which shares it, equals the directional spectrum integrated over a
polar grid."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sea_cases import SEAS, sea_id
from seamirror.waves.ocean import OceanWaves


def _polar_slope_split(spectrum, k_lo: float, k_hi: float) -> tuple[float, float]:
    """(along, across) mean square slope of k_lo <= |k| < k_hi: the integral of psi k^2
    cos^2 (or sin^2) of the angle from downwind, over k dk dtheta (midpoint rule in ln k and
    theta)."""
    nk, nt = 3000, 720
    lk = np.linspace(math.log(k_lo), math.log(k_hi), nk + 1)
    lk = 0.5 * (lk[1:] + lk[:-1])
    theta = (np.arange(nt) + 0.5) * (2 * math.pi / nt)
    k = np.exp(lk)[:, None]
    d = spectrum.downwind
    ux, uy = np.cos(theta), np.sin(theta)  # directions measured from downwind
    kx = k * (d[0] * ux - d[1] * uy)
    ky = k * (d[1] * ux + d[0] * uy)
    with np.errstate(all="ignore"):
        psi = np.nan_to_num(spectrum.psi(kx, ky))
    # k dk = k^2 dln k; the slope's square adds k^2
    weight = psi * k**4 * ((lk[1] - lk[0]) * (2 * math.pi / nt))
    return float((weight * ux**2).sum()), float((weight * uy**2).sum())


@pytest.mark.parametrize("sea", SEAS, ids=sea_id)
def test_shared_omega_gives_the_same_bits(sea):
    spectrum = OceanWaves.from_sea(sea).spectrum
    k = np.geomspace(1e-3, 3e3, 5001)
    w = spectrum.omega(k)
    with np.errstate(all="ignore"):
        for name in ("f_long", "f_short", "f_wind", "mitsuyasu_s", "elfouhaily_delta"):
            f = getattr(spectrum, name)
            assert f(k, w).tobytes() == f(k).tobytes(), name
        shared, own = spectrum.spreading_factors(k, w), spectrum.spreading_factors(k)
        for a, b in zip(shared, own, strict=True):
            assert a.tobytes() == b.tobytes()
    # band_slope_split against the directional spectrum itself: psi's slope along and across
    # the wind integrated over a polar grid (psi includes every swell; no closed form of the
    # spreading's moments is used here)
    k_lo, k_hi = 0.05, 40.0
    a, c = _polar_slope_split(spectrum, k_lo, k_hi)
    along, across = spectrum.band_slope_split(k_lo, k_hi)
    assert along == pytest.approx(a, rel=1e-5)
    assert across == pytest.approx(c, rel=1e-5)
    assert a > 0.0 and c > 0.0


def test_a_clamped_k_recomputes_the_phase_speed():
    # elfouhaily_delta clamps k at 1e-300: there the caller's omega(k) is not omega of the
    # clamped k, and the law computes its own (Delta saturates at such k, so the guard is for
    # exactness of c, not of Delta: this checks the values, not the branch)
    spectrum = OceanWaves.from_sea(SEAS[1]).spectrum
    k = np.array([0.0, 1e-310, 0.3, 2.0])
    with np.errstate(all="ignore"):
        w = spectrum.omega(k)
        assert spectrum.elfouhaily_delta(k, w).tobytes() == spectrum.elfouhaily_delta(k).tobytes()
