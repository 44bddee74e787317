"""The spectra's exact shortcuts: the wind sea's S(w) without the peak enhancement's
gamma^r when gamma is 1 (a fully developed sea), and a swell's S(w) computed only where its
roll-off above 2 w_p is not 0.0, are the same bits as the formulas in full."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from seamirror.scene import Swell
from seamirror.waves.spectrum import WindSea

W = np.concatenate([[0.0, -1.0, 1e-3], np.geomspace(0.05, 400.0, 5000)])


def _jonswap_in_full(sea: WindSea, w: np.ndarray) -> np.ndarray:
    p, wp = sea.params, sea.omega_p
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        sig = np.where(w <= wp, p.sigma_low, p.sigma_high)
        r = np.exp(-((w - wp) ** 2) / (2 * sig**2 * wp**2))
        s = sea.alpha * sea.g**2 * w**-5.0 * np.exp(-1.25 * (wp / w) ** 4) * sea.gamma**r
    if sea.depth_m is not None:
        from seamirror.waves.depth import tma_factor

        s = s * tma_factor(w * math.sqrt(sea.depth_m / sea.g))
    return np.where(w > 0, s, 0.0)


@pytest.mark.parametrize(
    "sea",
    [
        WindSea(8.0),  # fully developed: gamma 1
        WindSea(15.0, fetch_km=30.0),  # fetch-limited: gamma 3.3
        WindSea(6.0, depth_m=9.0),
    ],
    ids=["developed", "fetch", "depth"],
)
def test_wind_sea_s_omega_is_the_formula_in_full(sea):
    assert sea.s_omega(W).tobytes() == _jonswap_in_full(sea, W).tobytes()


@pytest.mark.parametrize(
    "swell, depth",
    [
        (Swell(hs_m=1.5, tp_s=13.0, from_deg=260.0), None),
        (Swell(hs_m=0.4, tp_s=8.0, from_deg=10.0, ochi_lambda=2.5), None),
        (Swell(hs_m=2.0, tp_s=16.0, from_deg=90.0), 15.0),
    ],
    ids=["jonswap", "ochi", "depth"],
)
def test_swell_s_omega_skipping_its_faded_tail_is_the_formula_in_full(swell, depth):
    sea = WindSea(7.0, depth_m=depth, swells=(swell,))
    sw = sea.swells[0]
    assert W.max() / sw.omega_p > 40.0  # the tail past the roll-off's underflow is met
    full = sw._s_omega(W)
    assert (full == 0.0).sum() > 100
    assert sw.s_omega(W).tobytes() == full.tobytes()
    k = np.geomspace(1e-3, 80.0, 3000)
    # F(k) and the swell's scale (its H_s) follow
    with np.errstate(divide="ignore", invalid="ignore"):
        want = np.where(k > 0, np.nan_to_num(sw._s_omega(sea.omega(k)) * sea._domega_dk(k)), 0.0)
    assert sw.f(k).tobytes() == want.tobytes()
    # the scale that gives H_s, from the formula in full at scale 1
    unit = copy.copy(sw)
    unit.scale = 1.0
    lk = np.linspace(math.log(1e-3 * sw.k_p), math.log(1e3 * sw.k_p), 40000)
    kk = np.exp(lk)
    with np.errstate(divide="ignore", invalid="ignore"):
        f1 = np.nan_to_num(unit._s_omega(sea.omega(kk)) * sea._domega_dk(kk))
    m0 = float(np.trapezoid(np.where(kk > 0, f1, 0.0) * kk, lk))
    assert sw.scale == (swell.hs_m / 4.0) ** 2 / m0
