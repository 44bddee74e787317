"""The stars as light in the polar map: the catalogue's stars (``astro.stars``) above the
horizon painted as point sources.

- Brightness: Hipparcos Hp taken as V (they differ by < 0.4 mag), illuminance at the top of
  the atmosphere E = 10^(-0.4 (V + 13.98)) lx (a V = 0 star gives 2.54 microlux), dimmed by
  the atmosphere's transmittance at the star's elevation.
- Colour: a black body at the temperature of its B-V (Ballesteros 2012), on the atmosphere's
  wavelength bins, normalised to the star's luminance.
- Each star's energy is split bilinearly among the four texels around it (radiance =
  E / texel solid angle, ``polar.points``), so the map holds the star's light exactly at any
  map size (what the classic pipeline and every reflection read); the map also lists them
  (``PolarEnvMap.stars``), so the modern and reference pipelines draw the sky's stars as
  points, each in one pixel with its whole energy, from a map without them.
"""

from __future__ import annotations

from datetime import datetime

import numpy as np

from ..astro.stars import catalogue, star_directions
from ..polar.envmap import CD_PER_UNIT
from ..polar.points import paint_points
from . import atmosphere_tables as tables

ZERO_MAG_LX = 2.54e-6  # illuminance of a V = 0 star outside the atmosphere


def bv_temperature(bv: np.ndarray) -> np.ndarray:
    """Effective temperature (K) of a star of colour B-V (Ballesteros 2012, EPL 97, 34008)."""
    bv = np.clip(np.asarray(bv, float), -0.4, 2.0)
    return 4600.0 * (1.0 / (0.92 * bv + 1.7) + 1.0 / (0.92 * bv + 0.62))


def star_colours(bv: np.ndarray) -> np.ndarray:
    """Linear sRGB (N, 3) of unit luminance for each B-V (black-body spectra on our bins)."""
    lam = tables.WAVELENGTHS_NM[None, :] * 1e-9
    temp = bv_temperature(bv)[:, None]
    planck = 1.0 / (lam**5 * np.expm1(0.014387769 / (lam * temp)))
    rgb = tables.spectrum_to_srgb(planck)
    return rgb / tables.spectrum_luminance(planck)[:, None]


def star_points(when: datetime, lat_deg: float, lon_deg: float, atm) -> np.ndarray:
    """The catalogue's stars above the horizon as points (M, 6) float32: unit direction, and
    energy (illuminance as map units x sr, linear sRGB) after the atmosphere's transmittance."""
    cat = catalogue()
    d = star_directions(when, lat_deg, lon_deg, cat["ra"], cat["dec"])
    up = d[:, 2] > 0.0
    d, mag, bv = d[up], cat["hp"][up], cat["bv"][up]
    t = atm.direct_transmittance(np.degrees(np.arcsin(d[:, 2])))  # (M, bins)
    solar = tables.spectrum_luminance(atm.solar)
    # the transmittance of each star's light, weighted by a sun-like spectrum (the colour
    # below sets the hue; this sets how much of its luminance survives)
    survive = tables.spectrum_luminance(atm.solar * t) / solar
    lux = ZERO_MAG_LX * 10.0 ** (-0.4 * mag) * survive
    energy = (lux / CD_PER_UNIT)[:, None] * np.maximum(star_colours(bv), 0.0)
    return np.concatenate([d, energy], axis=1).astype(np.float32)


def add_stars(
    radiance: np.ndarray, k: float, when: datetime, lat_deg: float, lon_deg: float, atm
) -> np.ndarray:
    """Add the catalogue's stars above the horizon to an (N, N, 3) map in place (map units);
    returns them as ``star_points`` (renderers that draw points take them out again)."""
    points = star_points(when, lat_deg, lon_deg, atm)
    paint_points(radiance, k, points[:, :3].astype(np.float64), points[:, 3:6])
    return points
