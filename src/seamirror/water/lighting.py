"""Light leaving the water body, W, in the renderer's linear RGB: the sun and the sky that
cross the surface into the sea (1 - F), scattered back up by case-1 water (``optics``), and
crossing it again (the shaders' (1 - F) at the eye's angle).

Per wavelength, L_w = zeta / t0 * r_rs / (1 - gamma r_rs) * E_t * t(view) / t0, with E_t the
irradiance transmitted into the sea (sun: E_sun cos(theta_s) (1 - F(theta_s)); sky: its
radiance weighted by cos (1 - F) over the upper hemisphere), t = 1 - F and t0 its value at
normal incidence: with the sun overhead and the eye looking straight down this is Lee et al.'s
L_w = R_rs E_d exactly, and elsewhere Fresnel's losses on the way in and out are the true ones.
The shaders multiply W by (1 - F) at the eye, so W = zeta / t0^2 * r_rs / (1 - gamma r_rs) * E_t.

The map holds RGB, not spectra: a light's spectrum is taken as the sun's top-of-atmosphere
spectrum times a quadratic in wavelength, the one with exactly that light's RGB (sunlight is
then the solar spectrum itself, a blue sky a solar spectrum tilted to the blue). This makes W
linear in the light's RGB: one 3x3 matrix per chlorophyll, applied to sun and sky alike.
"""

from __future__ import annotations

import functools

import numpy as np

from ..constants import OPTICS
from ..polar.mapping import texel_directions, texel_solid_angle
from ..sky import atmosphere_tables as bins
from ..vertex.fresnel import fresnel
from .optics import CASE1, binned, subsurface_rrs

# the quadratic's variable: (wavelength - 550 nm) / 150 nm, spanning [-1, 1] over the bins
_CENTRE_NM, _HALF_NM = 550.0, 150.0


def light_basis() -> np.ndarray:
    """(BIN_COUNT, 3) spectra a light's RGB is made of: solar x (1, x, x^2)."""
    x = (bins.WAVELENGTHS_NM - _CENTRE_NM) / _HALF_NM
    return bins.SOLAR_IRRADIANCE[:, None] * np.stack([np.ones_like(x), x, x * x], axis=1)


def light_spectrum(rgb) -> np.ndarray:
    """The spectrum (BIN_COUNT,) of the basis with exactly this linear RGB."""
    b = light_basis()
    return b @ np.linalg.solve(bins.SPECTRUM_TO_SRGB.T @ b, np.asarray(rgb, np.float64))


def reflectance_matrix(spectral_factor: np.ndarray) -> np.ndarray:
    """(3, 3) K with K @ rgb = the RGB of spectral_factor(l) x light_spectrum(rgb)(l)."""
    b = light_basis()
    m = bins.SPECTRUM_TO_SRGB
    return (m.T @ (spectral_factor[:, None] * b)) @ np.linalg.inv(m.T @ b)


def normal_transmittance(ior: float = OPTICS.water_ior) -> float:
    """t0 = 1 - F at normal incidence (0.980 for n = 1.333)."""
    return 1.0 - float(fresnel(1.0, ior))


@functools.lru_cache(maxsize=16)
def water_factor(chl: float) -> np.ndarray:
    """(BIN_COUNT,) W per unit transmitted irradiance E_t: zeta / t0^2 r_rs / (1 - gamma r_rs)."""
    r = binned(subsurface_rrs, chl)
    out = CASE1.zeta / normal_transmittance() ** 2 * r / (1.0 - CASE1.gamma * r)
    out.flags.writeable = False
    return out


@functools.lru_cache(maxsize=8)
def _transmitted_weights(n: int, k: float) -> np.ndarray:
    # per texel of the upper hemisphere: solid angle x cos x (1 - F(cos)); once per map size
    d = texel_directions(n, k)
    c = np.clip(d[..., 2], 0.0, None)
    w = (texel_solid_angle(n, k) * c * (1.0 - fresnel(c))).astype(np.float32)
    w.flags.writeable = False
    return w


def sky_transmitted(radiance: np.ndarray, k: float) -> np.ndarray:
    """(3,) sky irradiance that crosses a flat surface into the sea: the map's radiance over
    the upper hemisphere, weighted by cos (1 - F)."""
    w = _transmitted_weights(radiance.shape[0], k)
    # float32 like the map (a 1024^2 map in ~3 ms; BLAS sums in blocks, ~1e-6 relative)
    rgb = np.asarray(radiance[..., :3], np.float32).reshape(-1, 3)
    return (w.reshape(-1) @ rgb).astype(np.float64)


def sun_transmitted(direction, radiance, solid_angle: float) -> np.ndarray:
    """(3,) the analytic disc's irradiance that crosses the surface (0 below the horizon)."""
    if direction is None or radiance is None:
        return np.zeros(3)
    mu = float(np.asarray(direction, np.float64)[2])
    if mu <= 0.0:
        return np.zeros(3)
    return np.asarray(radiance, np.float64) * solid_angle * mu * (1.0 - float(fresnel(mu)))


def case1_water(chl: float, transmitted_rgb) -> np.ndarray:
    """W (3,) of case-1 water of this chlorophyll lit by this transmitted irradiance (RGB);
    a channel the sRGB gamut cannot hold (clear water's red goes slightly negative) is 0."""
    w = reflectance_matrix(water_factor(chl)) @ np.asarray(transmitted_rgb, np.float64)
    return np.maximum(w, 0.0)
