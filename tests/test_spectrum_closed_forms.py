"""The spectrum's shape against the published closed forms, with the published constants typed
here (not read from params): JONSWAP's peak enhancement and its asymmetric widths (Hasselmann et
al. 1973), Mitsuyasu et al. 1975's spreading exponents on both sides of the peak."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror.constants import EARTH
from seamirror.waves.spectrum import WindSea

GAMMA, SIGMA_LOW, SIGMA_HIGH = 3.3, 0.07, 0.09  # Hasselmann et al. 1973


def _base(sea: WindSea, w):
    """The Pierson-Moskowitz-shaped part alpha g^2 w^-5 exp(-5/4 (wp/w)^4), no enhancement."""
    return sea.alpha * EARTH.g**2 * w**-5.0 * np.exp(-1.25 * (sea.omega_p / w) ** 4)


@pytest.mark.parametrize("u", [6.0, 12.0])
def test_jonswap_enhancement_is_gamma_at_the_peak_with_asymmetric_widths(u):
    sea = WindSea(u, fetch_km=30.0)
    assert not sea.fully_developed
    wp = sea.omega_p
    ratio = lambda w: float(sea.s_omega(np.array([w]))[0] / _base(sea, w))  # noqa: E731
    assert ratio(wp) == pytest.approx(GAMMA, rel=1e-9)
    # one width away on either side the exponent is exp(-1/2): the widths differ by side
    assert ratio(wp * (1 - SIGMA_LOW)) == pytest.approx(GAMMA ** math.exp(-0.5), rel=1e-9)
    assert ratio(wp * (1 + SIGMA_HIGH)) == pytest.approx(GAMMA ** math.exp(-0.5), rel=1e-9)
    assert ratio(wp * (1 + SIGMA_LOW)) > GAMMA ** math.exp(-0.5) * 1.01  # not symmetric
    assert ratio(wp * 3) == pytest.approx(1.0, abs=1e-6)  # far from the peak: PM


def test_fully_developed_sea_has_no_enhancement():
    sea = WindSea(8.0)
    w = sea.omega_p * np.array([0.9, 1.0, 1.1])
    np.testing.assert_allclose(sea.s_omega(w), _base(sea, w), rtol=1e-12)


@pytest.mark.parametrize("u", [5.0, 10.0])
def test_mitsuyasu_spreading_exponents_below_and_above_the_peak(u):
    sea = WindSea(u)
    s_p = 11.5 * (u * sea.omega_p / EARTH.g) ** -2.5  # 11.5 (U10 / c_p)^-2.5
    for factor, exponent in ((0.5, 5.0), (0.8, 5.0), (1.5, -2.5), (3.0, -2.5)):
        k = np.array([(factor * sea.omega_p) ** 2 / EARTH.g])
        r = float(sea.omega(k)[0]) / sea.omega_p  # the exact frequency of that k
        assert float(sea.mitsuyasu_s(k)[0]) == pytest.approx(s_p * r**exponent, rel=1e-9)
