"""The night sky's stars: the ~2600 stars brighter than magnitude 5.5 of the Hipparcos 2
catalogue (``data/stars.npz``, made by ``scripts/make_star_catalogue.py``), placed for a date
and place and painted into the polar map as point sources.

- Position: ICRS (J2000) right ascension and declination precessed to the date (Meeus eq.
  21.2-21.4; nutation, aberration and proper motion, all under 30", are left out), then to
  azimuth and geometric elevation with the local sidereal time.
- Brightness: Hipparcos Hp taken as V (they differ by < 0.4 mag), illuminance at the top of
  the atmosphere E = 10^(-0.4 (V + 13.98)) lx (a V = 0 star gives 2.54 microlux), dimmed by
  the atmosphere's transmittance at the star's elevation.
- Colour: a black body at the temperature of its B-V (Ballesteros 2012), on the atmosphere's
  wavelength bins, normalised to the star's luminance.
- Each star's energy is split bilinearly among the four texels around it (radiance =
  E / texel solid angle), so the map holds the star's light exactly at any map size.
"""

from __future__ import annotations

import functools
import math
from datetime import datetime
from importlib import resources

import numpy as np

from . import atmosphere_tables as tables
from . import mapping
from .moon import DELTA_T_S, sidereal_time_deg
from .sunpos import julian_day

ZERO_MAG_LX = 2.54e-6  # illuminance of a V = 0 star outside the atmosphere
CD_PER_UNIT = 20_000.0  # map 1.0, cd/m^2


@functools.lru_cache(maxsize=1)
def catalogue() -> dict[str, np.ndarray]:
    """The shipped star list: hip, ra, dec (radians, ICRS), hp (magnitude), bv (B-V)."""
    with resources.files("seamirror.envmap").joinpath("data/stars.npz").open("rb") as fh:
        with np.load(fh) as data:
            return {k: np.array(data[k]) for k in data.files}


def precess(ra: np.ndarray, dec: np.ndarray, jd_tt: float) -> tuple[np.ndarray, np.ndarray]:
    """J2000 mean equatorial coordinates (radians) to the mean equinox of jd (Meeus ch. 21)."""
    t = (jd_tt - 2451545.0) / 36525.0
    arcsec = math.pi / (180 * 3600)
    zeta = (2306.2181 * t + 0.30188 * t * t + 0.017998 * t ** 3) * arcsec
    z = (2306.2181 * t + 1.09468 * t * t + 0.018203 * t ** 3) * arcsec
    theta = (2004.3109 * t - 0.42665 * t * t - 0.041833 * t ** 3) * arcsec
    a = np.cos(dec) * np.sin(ra + zeta)
    b = math.cos(theta) * np.cos(dec) * np.cos(ra + zeta) - math.sin(theta) * np.sin(dec)
    c = math.sin(theta) * np.cos(dec) * np.cos(ra + zeta) + math.cos(theta) * np.sin(dec)
    return np.arctan2(a, b) + z, np.arcsin(np.clip(c, -1.0, 1.0))


def star_directions(when: datetime, lat_deg: float, lon_deg: float,
                    ra: np.ndarray, dec: np.ndarray) -> np.ndarray:
    """Unit vectors (east, north, up) of stars at ICRS (ra, dec) seen from lat/lon at when."""
    jd = julian_day(when)
    ra_d, dec_d = precess(np.asarray(ra, float), np.asarray(dec, float),
                          jd + DELTA_T_S / 86400.0)
    h = np.radians(sidereal_time_deg(jd) + lon_deg) - ra_d
    phi = math.radians(lat_deg)
    east = -np.cos(dec_d) * np.sin(h)
    north = np.sin(dec_d) * math.cos(phi) - np.cos(dec_d) * math.sin(phi) * np.cos(h)
    up = np.sin(dec_d) * math.sin(phi) + np.cos(dec_d) * math.cos(phi) * np.cos(h)
    return np.stack([east, north, up], axis=-1)


def bv_temperature(bv: np.ndarray) -> np.ndarray:
    """Effective temperature (K) of a star of colour B-V (Ballesteros 2012, EPL 97, 34008)."""
    bv = np.clip(np.asarray(bv, float), -0.4, 2.0)
    return 4600.0 * (1.0 / (0.92 * bv + 1.7) + 1.0 / (0.92 * bv + 0.62))


def star_colours(bv: np.ndarray) -> np.ndarray:
    """Linear sRGB (N, 3) of unit luminance for each B-V (black-body spectra on our bins)."""
    lam = tables.WAVELENGTHS_NM[None, :] * 1e-9
    temp = bv_temperature(bv)[:, None]
    planck = 1.0 / (lam ** 5 * np.expm1(0.014387769 / (lam * temp)))
    rgb = tables.spectrum_to_srgb(planck)
    return rgb / tables.spectrum_luminance(planck)[:, None]


def add_stars(radiance: np.ndarray, k: float, when: datetime, lat_deg: float, lon_deg: float,
              atm) -> None:
    """Add the catalogue's stars above the horizon to an (N, N, 3) map in place (map units)."""
    cat = catalogue()
    d = star_directions(when, lat_deg, lon_deg, cat["ra"], cat["dec"])
    up = d[:, 2] > 0.0
    d, mag, bv = d[up], cat["hp"][up], cat["bv"][up]
    depth = atm.optical_depth(np.full(len(d), atm.r_obs), d[:, 2])
    t = np.exp(-atm.extinction(depth))  # (M, bins)
    solar = tables.spectrum_luminance(atm.solar)
    # the transmittance of each star's light, weighted by a sun-like spectrum (the colour
    # below sets the hue; this sets how much of its luminance survives)
    survive = tables.spectrum_luminance(atm.solar * t) / solar
    lux = ZERO_MAG_LX * 10.0 ** (-0.4 * mag) * survive
    energy = (lux / CD_PER_UNIT)[:, None] * np.maximum(star_colours(bv), 0.0)
    n = radiance.shape[0]
    px = mapping.uv_to_pixel(mapping.polar_uv(d, k), n)
    col = np.clip(px[:, 0], 0.0, n - 1.001)
    row = np.clip(px[:, 1], 0.0, n - 1.001)
    c0, r0 = col.astype(np.intp), row.astype(np.intp)
    fc, fr = col - c0, row - r0
    omega = mapping.texel_solid_angle(n, k)
    for dr, dc, w in ((0, 0, (1 - fr) * (1 - fc)), (0, 1, (1 - fr) * fc),
                      (1, 0, fr * (1 - fc)), (1, 1, fr * fc)):
        rr, cc = r0 + dr, c0 + dc
        np.add.at(radiance, (rr, cc), (energy * w[:, None] / omega[rr, cc][:, None]).astype(
            radiance.dtype))
