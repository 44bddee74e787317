"""The wind sea's radial laws given ``omega(k)`` by their caller (computed once for several)
are the same bits as each computing it, on every sea kind (deep, finite depth, swell), and
``band_slope_split``, which shares it, is the same bits as its terms computed on their own."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror.scene import Sea, Swell
from seamirror.waves.ocean import OceanWaves

SEAS = [
    Sea(wind_speed=0.8, wind_direction_deg=17.0),
    Sea(wind_speed=21.7, wind_direction_deg=311.3),
    Sea(wind_speed=9.0, wind_direction_deg=90.0, fetch_km=40.0, depth_m=12.0),
    Sea(
        wind_speed=5.0, wind_direction_deg=45.0, swell=(Swell(hs_m=1.5, tp_s=13.0, from_deg=260.0),)
    ),
]


@pytest.mark.parametrize("sea", SEAS, ids=lambda s: f"U{s.wind_speed}")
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
    # band_slope_split against its definition, every term computed on its own
    k_lo, k_hi = 0.05, 40.0
    lk = np.linspace(math.log(k_lo), math.log(k_hi), 6000)
    kk = np.exp(lk)
    s = np.maximum(spectrum.spreading_s(kk), 1e-9)
    along = 0.5 * (1.0 + s * (s - 1.0) / ((s + 1.0) * (s + 2.0)))
    slope = spectrum.f_wind(kk) * kk**3
    a = float(np.trapezoid(slope * along, lk))
    c = float(np.trapezoid(slope * (1.0 - along), lk))
    for sw in spectrum.swells:
        cos2phi = float(np.dot(sw.travel, spectrum.downwind)) ** 2 * 2.0 - 1.0
        sw_along = 0.5 * (1.0 + sw.cos2_mean * cos2phi)
        sl = sw.f(kk) * kk**3
        a += float(np.trapezoid(sl * sw_along, lk))
        c += float(np.trapezoid(sl * (1.0 - sw_along), lk))
    assert spectrum.band_slope_split(k_lo, k_hi) == (a, c)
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
