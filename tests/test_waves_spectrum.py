"""The wind-sea spectrum against closed forms and published fits."""

import math

import numpy as np
import pytest

from seamirror.scene import Sea
from seamirror.waves import OceanWaves, WindSea

G = 9.80665


def _argmax_omega(sea: WindSea) -> float:
    w = np.linspace(0.2 * sea.omega_p, 3 * sea.omega_p, 200001)
    return float(w[np.argmax(sea.s_omega(w))])


@pytest.mark.parametrize("u", [5.0, 10.0, 15.0])
def test_fetch_limited_peak_follows_hasselmann_1973(u):
    fetch_km = 40.0
    x = G * fetch_km * 1e3 / u**2
    expected = 2 * math.pi * 3.5 * (G / u) * x**-0.33  # f_p U/g = 3.5 X^-0.33
    sea = WindSea(u, fetch_km=fetch_km)
    assert not sea.fully_developed and sea.gamma == 3.3
    assert sea.alpha == pytest.approx(0.076 * x**-0.22)
    assert _argmax_omega(sea) == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("u", [3.0, 7.0, 20.0])
def test_fully_developed_peak_is_pierson_moskowitz(u):
    sea = WindSea(u)
    assert _argmax_omega(sea) == pytest.approx(0.855 * G / u, rel=1e-4)
    # a fetch long enough to pass the PM peak is the fully developed sea
    assert WindSea(u, fetch_km=1e5).omega_p == pytest.approx(sea.omega_p)


@pytest.mark.parametrize("u", [5.0, 10.0, 20.0])
def test_pm_energy(u):
    sea = WindSea(u)
    # the frequency spectrum alone: m0 = alpha g^2 / (5 wp^4) in closed form
    w = np.geomspace(0.3 * sea.omega_p, 200 * sea.omega_p, 400001)
    m0 = np.trapezoid(sea.s_omega(w), w)
    assert m0 == pytest.approx(0.0081 * G**2 / (5 * (0.855 * G / u) ** 4), rel=5e-3)
    # the whole spectrum (tail roll-off and short waves included) against the closed form of
    # this PM form, Hs = 4 sqrt(0.0081 / (5 0.855^4)) U^2/g = 0.2202 U^2/g, and the classic
    # Hs = 0.21 U^2/g (which is quoted for U19.5; in U10 terms it reads slightly higher)
    hs_closed = 4 * math.sqrt(0.0081 / (5 * 0.855**4)) * u**2 / G
    assert sea.hs() == pytest.approx(hs_closed, rel=0.03)
    assert sea.hs() == pytest.approx(0.21 * u**2 / G, rel=0.06)


@pytest.mark.parametrize("k_over_kp", [0.7, 1.0, 3.0, 30.0])
def test_spreading_integrates_to_one_and_peaks_downwind(k_over_kp):
    sea = WindSea(8.0, wind_direction_deg=200.0)
    k = k_over_kp * sea.k_p
    theta = np.linspace(-math.pi, math.pi, 20001)
    d = sea.spreading(theta, np.full_like(theta, k))
    assert np.trapezoid(d, theta) == pytest.approx(1.0, rel=1e-4)
    # psi on a ring: largest toward azimuth 200 - 180 = 20 degrees (x east, y north)
    az = np.radians(np.arange(0.0, 360.0, 0.25))
    ring = sea.psi(k * np.sin(az), k * np.cos(az))
    assert np.degrees(az[np.argmax(ring)]) == pytest.approx(20.0, abs=0.3)


def test_dispersion_is_deep_water_gravity_at_long_waves():
    sea = WindSea(7.0)
    k = np.array([0.01, 0.1, 1.0, 3.0])
    assert np.allclose(sea.omega(k), np.sqrt(G * k), rtol=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("u", [3.0, 7.0, 11.0, 15.0])
def test_total_mss_follows_cox_munk_1954(u):
    model = OceanWaves.from_sea(Sea(wind_speed=u))
    # U12.5 from U10 on a neutral log profile with z0 = 2e-4 m (a typical open-sea roughness)
    u12 = u * math.log(12.5 / 2e-4) / math.log(10.0 / 2e-4)
    cox_munk = 0.003 + 5.12e-3 * u12
    assert model.mss_total == pytest.approx(cox_munk, abs=0.004)
    assert model.mss_total == pytest.approx(
        model.mss_geometry + model.mss_bump + model.mss_residual
    )


@pytest.mark.parametrize("u", [5.0, 10.0, 15.0, 25.0])
def test_short_wave_spreading_gives_cox_munks_cross_to_up_wind_ratio(u):
    # the spectrum's own slope split (E[cos 2 theta] of the spreading at each k, weighted by
    # the slope spectrum) against Cox & Munk 1954 at U12.5: within 12 % (-10 % at 25 m/s; the
    # images, which the fit is made on and the issue judges, are within 10 %: see
    # test_modern_glint.py); Mitsuyasu's spreading alone gives 1.08..1.51 of theirs
    sea = WindSea(u)
    along, across = sea.band_slope_split(0.0)
    want = (0.003 + 1.92e-3 * sea.u12_5) / (3.16e-3 * sea.u12_5)
    assert across / along == pytest.approx(want, rel=0.12)
    # the short waves take Elfouhaily's E[cos 2 theta] = Delta / 2 wherever it is narrower
    k = np.geomspace(3 * sea.k_p, 3000.0, 50)
    s = sea.spreading_s(k)
    assert np.all(s >= sea.mitsuyasu_s(k))
    c2 = s * (s - 1) / ((s + 1) * (s + 2))
    assert np.all(c2 >= sea.elfouhaily_delta(k) / 2 - 1e-9)
