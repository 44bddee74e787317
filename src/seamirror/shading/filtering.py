"""Footprint filtering of the modern sea (NumPy twin of ``gl/shaders/filtering.glsl``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Filtering:
    # The band tiles' mip level follows max(across width, along length / aniso) of a pixel's
    # footprint on the sea. llvmpipe has no affordable anisotropic filter, and a level from the
    # along length alone (up to 1/|V_z| times the width near the horizon) would blur the far sea
    # flat; 4 keeps its texture while whatever the level removes still becomes slope variance.
    aniso: float = 4.0
    # the reflected sky's level: a mip level read bilinearly spreads a texel with variance
    # 4^lod / sky_spread texels^2 (its box 1/12 + the bilinear tent 1/6); a box alone (12)
    # blurred the sky sqrt(3) too wide
    sky_spread: float = 4.0


FILTERING = Filtering()


def pixel_footprint(
    r: np.ndarray, vz: np.ndarray, pixel_angle: float, aniso: float = FILTERING.aniso
) -> np.ndarray:
    """Metres of sea a pixel covers at distance r along a view ray of z component vz."""
    across = np.asarray(r, np.float64) * pixel_angle
    return np.maximum(across, across / np.maximum(np.abs(vz), 1e-6) / aniso)


def sky_lod(var: np.ndarray, k: float, n: int, pixel_angle: float) -> np.ndarray:
    """Mip level of an n-texel polar map for reflected rays of slope variance var (..., 2):
    the reflected angle spreads 2 sigma per slope sigma; level lod read bilinearly spreads a
    texel by its box of 2^lod texels (variance 4^lod / 12) and the bilinear tent between that
    level's texels (4^lod / 6): 4^lod / 4; the pixel's own angle adds pixel_angle^2 / 12."""
    var = np.asarray(var, np.float64)
    ang2 = 2.0 * (var[..., 0] + var[..., 1]) + pixel_angle**2 / 12.0
    return np.maximum(0.5 * np.log2(FILTERING.sky_spread * ang2 * (k * n) ** 2), 0.0)
