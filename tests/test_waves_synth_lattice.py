"""The wave lattice's cell integrals (``synth.cell_power``) with F(|k|) computed once per
distinct |k| are the same bits as integrating ``WindSea.psi`` itself, for every band of real
seas: light air to gale, any direction, fetch, depth and swell."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sea_cases import SEAS, sea_id
from seamirror.waves import synth
from seamirror.waves.ocean import OceanWaves


@pytest.mark.parametrize("sea", SEAS, ids=sea_id)
def test_cell_power_is_psi_integrated_bit_for_bit(sea):
    waves = OceanWaves.from_sea(sea)
    spectrum = waves.spectrum
    for band in [*waves.cascades, waves.bump]:
        n, dk = band.size, 2 * math.pi / band.tile_m
        q = np.fft.fftfreq(n, 1.0 / n).astype(int)
        kx, ky = np.meshgrid(q * dk, q * dk)
        k_hi = min(band.k_hi, math.pi * n / band.tile_m)
        fast = synth.cell_power(spectrum, kx, ky, dk, band.k_lo, k_hi)
        slow = synth.cell_power(spectrum, kx, ky, dk, band.k_lo, k_hi, radial_table=False)
        assert fast.tobytes() == slow.tobytes(), band.name
        assert fast.sum() > 0.0
