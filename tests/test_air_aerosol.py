"""The aerial table's in-scattered light from a high eye against a brute-force quadrature of
its integral written here from the model's definition: 20000 midpoints along the straight path,
each layer's density with its own scale height, the path's optical depth and the sun's
(plane-parallel, sun at 60 deg) in closed form. Near sea level the thin aerosol layer and the
air look alike along a path; from kilometres up most of the path is above the aerosol, so its
scale height decides how much light it scatters in."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror.polar.envmap import CD_PER_UNIT
from seamirror.sky import atmosphere_tables as tables
from seamirror.sky.aerial import build_aerial
from seamirror.sky.atmosphere import AUREOLE_CONE, aerosol_phase, atmosphere, rayleigh_phase

SUN_EL = math.radians(60.0)


def _column(z0: float, z1: float, length: float, scale: float) -> float | np.ndarray:
    """Density integral (m) of exp(-z / H) along a straight path of ``length`` whose altitude
    runs linearly from z0 to z1 (z0 != z1)."""
    return length * scale * (np.exp(-z1 / scale) - np.exp(-z0 / scale)) / (z0 - z1)


def brute_inscatter(atm, h: float, q: float, azimuth: float, n: int = 20000) -> np.ndarray:
    """L_in (3,), map units, of the path from an eye h above a flat sea to the sea point q away
    at ``azimuth`` from the sun's (sun at SUN_EL)."""
    p = atm.p
    hr, hm = p.rayleigh_scale_height_m, p.mie_scale_height_m
    length = math.hypot(q, h)
    s = (np.arange(n) + 0.5) / n * length
    z = h * (1.0 - s / length)
    # optical depth from the eye to each point, each layer's closed form (no ozone below 10 km)
    assert h < p.ozone_peak_m - p.ozone_half_width_m
    tau = (
        _column(h, z, s, hr)[:, None] * atm.rayleigh[None, :]
        + _column(h, z, s, hm)[:, None] * atm.mie_ext[None, :]
    )
    # toward the sun: the whole column above each point over sin(elevation), the ozone's whole
    top = p.top_radius_m - p.earth_radius_m
    above = (
        (hr * (np.exp(-z / hr) - math.exp(-top / hr)))[:, None] * atm.rayleigh
        + (hm * (np.exp(-z / hm) - math.exp(-top / hm)))[:, None] * atm.mie_ext
        + p.ozone_half_width_m * atm.ozone
    ) / math.sin(SUN_EL)
    t_sun = np.exp(-above)
    cos_gamma = (q * math.cos(azimuth) * math.cos(SUN_EL) - h * math.sin(SUN_EL)) / length
    psi = atm.multiple_scattering(p.earth_radius_m + z, np.full(n, math.sin(SUN_EL)))
    ray = np.exp(-z / hr)[:, None] * atm.rayleigh
    aer = np.exp(-z / hm)[:, None] * atm.mie_sca
    mie_phase = float(aerosol_phase(cos_gamma, p, cone=AUREOLE_CONE))
    light = ray * (float(rayleigh_phase(cos_gamma)) * t_sun + psi) + aer * (mie_phase * t_sun + psi)
    spectrum = (np.exp(-tau) * light).sum(axis=0) * (length / n) * atm.solar
    return tables.spectrum_to_srgb(spectrum) / CD_PER_UNIT


@pytest.mark.parametrize("h", [3000.0, 8000.0])
def test_the_in_scatter_from_a_high_eye_is_the_quadrature_with_the_aerosols_scale_height(h):
    atm = atmosphere(3.0)
    sun = np.array([0.0, math.cos(SUN_EL), math.sin(SUN_EL)])  # toward +y
    table = build_aerial(atm, h, sun, 0.0)  # a flat Earth: the path's altitude is linear
    rows, cols = table.inscatter.shape[:2]
    for row in (0, 1, 3):  # straight down, ~8 h away, ~85 h away
        q = table.q_max * (row / (rows - 1)) ** 2
        for col, az in ((0, 0.0), (cols - 1, math.pi)):
            want = brute_inscatter(atm, h, q, az)
            got = table.inscatter[row, col].astype(np.float64)
            np.testing.assert_allclose(got, want, rtol=0.015, err_msg=f"h {h} q {q:.0f} az {az}")
