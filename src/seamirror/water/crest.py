"""Backlit crests: sunlight that crosses a wave crest toward the eye (NumPy twin of
``gl/shaders/crest.glsl``).

A crest above the mean level is lit through its far face, the face toward the sun; the light
crosses the crest's water, attenuated by the water's own beam attenuation c = a + b
(``optics``), and is scattered once toward the eye, leaving through the near face the eye
sees. With the crest's chord l along the sun's azimuth, single scattering over the path gives

    G = E_sun (1 - F(mu_in)) b p(cos psi) l exp(-c l)

(the eye's (1 - F) is the shaders', as for the water body's W): E_sun the disc's irradiance
normal to its beam, mu_in its cosine on the far face (the near face's normal n mirrored across
the vertical plane through the eye's point across the sun's azimuth: a symmetric crest),
p Henyey-Greenstein's phase of the ocean's particles (Petzold's mean cosine 0.924), psi the
angle between the sun's beam refracted into the far face and the eye's ray refracted out of
the near one: the glow is bright where the eye looks into the refracted sun, i.e. a low sun
behind the crests. The path: a crest of the sea's peak wavenumber k_p, a sinusoid through the
point's height eta > 0 and its slope s along the sun's azimuth, amplitude A = sqrt(eta^2 +
(s / k_p)^2), has the chord l = 2 acos(eta / A) / k_p there, 0 at its top: red dies within a
few metres, blue and green cross, and the thin tops stay brightest in the blue-green.

The shaders hold RGB, not spectra: b and c become per-channel effective values for the sun's
own spectrum (``crest_coefficients``: c per channel from the RGB of the sunlight after 2 m of
water, b weighted by the sunlight's channel).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import OPTICS
from ..scene import Sea
from ..sky import atmosphere_tables as bins
from ..vertex.fresnel import fresnel
from .lighting import light_spectrum
from .optics import CASE1, absorption, backscattering, binned


@dataclass(frozen=True)
class Crest:
    # particles' backscattering ratio b_bp / b_p (Petzold's average, Mobley 1994)
    backscatter_ratio: float = 0.0183
    # the particles' phase: Henyey-Greenstein of Petzold's mean cosine
    g: float = 0.924
    fit_m: float = 2.0  # the path at which the per-channel attenuation matches the spectrum


CREST = Crest()


def scattering(chl: float, wavelength_nm) -> np.ndarray:
    """Total scattering b (1/m): sea water's (Morel 1974, twice its backward half) plus the
    particles', b_bp over their backscattering ratio."""
    lam = np.asarray(wavelength_nm, np.float64)
    b_bw = 0.5 * CASE1.b_w_500 * (lam / 500.0) ** -CASE1.b_w_exponent
    b_bp = backscattering(chl, lam) - b_bw
    return 2.0 * b_bw + b_bp / CREST.backscatter_ratio


def attenuation(chl: float, wavelength_nm) -> np.ndarray:
    """Beam attenuation c = a + b (1/m) of case-1 water."""
    return absorption(chl, wavelength_nm) + scattering(chl, wavelength_nm)


def crest_coefficients(chl: float, sun_rgb) -> tuple[np.ndarray, np.ndarray]:
    """(c_rgb, b_rgb), 1/m: the attenuation and scattering per channel for sunlight of this
    linear RGB (its spectrum: ``lighting.light_spectrum``)."""
    spec = light_spectrum(np.maximum(np.asarray(sun_rgb, np.float64), 1e-12))
    m = bins.SPECTRUM_TO_SRGB
    c = binned(attenuation, chl)
    b = binned(scattering, chl)
    rgb0 = np.maximum(m.T @ spec, 1e-30)
    rgb_l = np.maximum(m.T @ (spec * np.exp(-c * CREST.fit_m)), 1e-30 * rgb0)
    c_rgb = -np.log(rgb_l / rgb0) / CREST.fit_m
    b_rgb = np.maximum(m.T @ (spec * b), 0.0) / rgb0
    return c_rgb, b_rgb


def henyey_greenstein(cos_psi, g: float = CREST.g) -> np.ndarray:
    """Phase function (1/sr) at scattering-angle cosine cos_psi."""
    c = np.asarray(cos_psi, np.float64)
    return (1.0 - g * g) / (4.0 * math.pi * (1.0 + g * g - 2.0 * g * c) ** 1.5)


def _refract(i: np.ndarray, n: np.ndarray, eta: float) -> np.ndarray:
    # GLSL's refract: i incident, n against it, eta = n1 / n2 (0 on total internal reflection)
    d = np.sum(n * i, axis=-1, keepdims=True)
    k = 1.0 - eta * eta * (1.0 - d * d)
    out = eta * i - (eta * d + np.sqrt(np.maximum(k, 0.0))) * n
    return np.where(k < 0.0, 0.0, out)


def crest_chord(eta, slope, k_p: float) -> np.ndarray:
    """The chord (m) of a sinusoidal crest of wavenumber k_p through height eta and slope
    slope: 2 acos(eta / A) / k_p, A = sqrt(eta^2 + (slope / k_p)^2); 0 where eta <= 0."""
    eta = np.asarray(eta, np.float64)
    s = np.asarray(slope, np.float64) / k_p
    a = np.sqrt(eta * eta + s * s)
    ratio = np.where(a > 0.0, eta / np.where(a > 0.0, a, 1.0), 1.0)
    return np.where(eta > 0.0, 2.0 * np.arccos(np.clip(ratio, -1.0, 1.0)) / k_p, 0.0)


def crest_glow(
    eta,
    normal,
    eye,
    sun,
    sun_irradiance,
    c_rgb,
    b_rgb,
    k_p: float,
    ior: float = OPTICS.water_ior,
    g: float = CREST.g,
) -> np.ndarray:
    """G (..., 3) in radiance: eta (...) height above the mean (m), normal (..., 3) the
    surface's unit normal, eye (..., 3) unit vector toward the eye, sun (3,) unit vector to the
    sun, sun_irradiance (3,) the disc's irradiance normal to its beam."""
    n = np.asarray(normal, np.float64)
    e = np.asarray(eye, np.float64)
    lv = np.broadcast_to(np.asarray(sun, np.float64), n.shape)
    rho = np.hypot(lv[..., 0], lv[..., 1])
    az = np.zeros_like(n[..., :2])
    az = np.where(rho[..., None] > 1e-9, lv[..., :2] / np.maximum(rho, 1e-9)[..., None], az)
    along = np.sum(n[..., :2] * az, axis=-1)
    far = n.copy()
    far[..., :2] -= 2.0 * along[..., None] * az  # the crest's other face
    mu_in = np.sum(lv * far, axis=-1)
    slope = -along / np.maximum(n[..., 2], 1e-6)
    chord = crest_chord(eta, slope, k_p)
    t_sun = _refract(-lv, far, 1.0 / ior)  # the beam in the crest
    t_eye = _refract(-e, n, 1.0 / ior)  # the eye's ray in it
    cos_psi = np.clip(-np.sum(t_sun * t_eye, axis=-1), -1.0, 1.0)
    lit = (mu_in > 0.0) & (np.sum(e * n, axis=-1) > 0.0) & (lv[..., 2] > 0.0)
    weight = (1.0 - fresnel(np.clip(mu_in, 0.0, 1.0), ior)) * henyey_greenstein(cos_psi, g)
    weight = np.where(lit, weight, 0.0) * chord
    c = np.asarray(c_rgb, np.float64)
    path = np.exp(-c * chord[..., None])
    return np.asarray(sun_irradiance, np.float64) * np.asarray(b_rgb) * weight[..., None] * path


def crest_uniforms(
    sea: Sea,
    k_p: float | None,
    sun_radiance,
    solid_angle: float,
) -> dict[str, tuple[float, ...]]:
    """crest.glsl's uniforms: on for case-1 water (``[sea] water = "case1"``) on a wind sea
    (its peak wavenumber k_p; None: calm) under an analytic disc of this mean radiance (None:
    no disc) and solid angle; off otherwise (the fixed albedo model has no crests' light)."""
    on = sea.water == "case1" and k_p is not None and k_p > 0.0 and sun_radiance is not None
    if not on or k_p is None:  # (on implies k_p; said again for the type checker)
        off = (0.0, 0.0, 0.0)
        return {"u_crest": (1.0, CREST.g, 0.0, 0.0), "u_crest_c": off, "u_crest_b": off}
    rad = np.asarray(sun_radiance, np.float64)
    c_rgb, b_rgb = crest_coefficients(sea.chlorophyll_mg_m3, rad)
    irradiance = rad * solid_angle
    return {
        "u_crest": (float(k_p), CREST.g, 1.0, 0.0),
        "u_crest_c": tuple(float(v) for v in c_rgb),
        "u_crest_b": tuple(float(v) for v in b_rgb * irradiance),
    }
