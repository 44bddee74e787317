"""Swell: waves raised by a distant storm, a narrow JONSWAP peak with narrow cos-2s spreading.

A swell is given as a sea state: significant height H_s, peak period T_p, the azimuth it comes
FROM (like the wind), the cos-2s spreading exponent s and the peak enhancement gamma. Its
frequency spectrum is the JONSWAP shape at w_p = 2 pi / T_p (gamma 5..10 makes it narrow; swell
peak periods are 8..16 s, s 15..75), or with ``ochi_lambda`` one Ochi-Hubble component
(Ochi & Hubble 1976: w^-(4 lam + 1) exp(-(4 lam + 1)/4 (w_p/w)^4), lam 1 the PM shape, larger
narrower), rolled off smoothly above 2 w_p so its w^-5 tail does not
add slope where the wind sea already holds it, and scaled so that 4 sqrt(integral F dk) = H_s
exactly (over a finite depth, the depth factor is applied before scaling: H_s is the swell
here). It becomes F(k) through the sea's own dispersion, so depth and the loop period treat it
as the wind sea.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..constants import EARTH
from ..scene import Swell
from .depth import gravity_wavenumber, tma_factor


def travel_unit(from_deg: float) -> np.ndarray:
    """Unit (x east, y north) vector the swell travels toward: it comes FROM the azimuth."""
    az = math.radians(from_deg + 180.0)
    return np.array([math.sin(az), math.cos(az)])


class SwellSpectrum:
    """One swell in wavenumbers, using the sea's dispersion ``omega(k)`` and ``domega_dk(k)``."""

    def __init__(
        self,
        swell: Swell,
        omega: Callable[[np.ndarray], np.ndarray],
        domega_dk: Callable[[np.ndarray], np.ndarray],
        depth_m: float | None,
        g: float = EARTH.g,
    ) -> None:
        self.swell, self._omega, self._domega_dk = swell, omega, domega_dk
        self.omega_p = 2.0 * math.pi / swell.tp_s
        self.k_p = gravity_wavenumber(self.omega_p, depth_m, g)
        self.travel = travel_unit(swell.from_deg)
        s = float(swell.spreading)
        self.s = s
        # E[cos 2 theta] of cos-2s spreading (the slope split along / across the wind)
        self.cos2_mean = s * (s - 1.0) / ((s + 1.0) * (s + 2.0))
        self._log_norm = (
            (2 * s - 1) * math.log(2.0) + 2 * math.lgamma(s + 1) - math.lgamma(2 * s + 1)
        )
        self._depth = depth_m
        self._tma = tma_factor
        self._g = g
        self.scale = 1.0
        lk = np.linspace(math.log(1e-3 * self.k_p), math.log(1e3 * self.k_p), 40000)
        k = np.exp(lk)
        m0 = float(np.trapezoid(self.f(k) * k, lk))
        self.scale = (swell.hs_m / 4.0) ** 2 / m0

    def s_omega(self, w: np.ndarray) -> np.ndarray:
        """The swell's frequency spectrum (m^2 s): JONSWAP shape, roll-off, depth factor."""
        w = np.asarray(w, float)
        if w.ndim == 1 and len(w) > 64:
            # far above the peak the roll-off exp(-(w / w_p - 2)^2) is 0.0 (below the
            # smallest double), and the shape it multiplies is finite there, so the spectrum
            # is 0.0 (what ``_s_omega`` gives those points): the rest computed only where
            # the roll-off is not (a short-wave band's every point, for a swell)
            with np.errstate(under="ignore"):
                fade = np.exp(-(np.maximum(w / self.omega_p - 2.0, 0.0) ** 2))
            live = np.flatnonzero(fade)
            if len(live) < len(w):
                out = np.zeros(w.shape)
                out[live] = self._s_omega(w[live])
                return out
        return self._s_omega(w)

    def _s_omega(self, w: np.ndarray) -> np.ndarray:
        wp = self.omega_p
        with np.errstate(divide="ignore", over="ignore", invalid="ignore", under="ignore"):
            lam = self.swell.ochi_lambda
            if lam is not None:  # Ochi-Hubble: w^-(4 lam + 1) exp(-(4 lam + 1)/4 (wp/w)^4)
                q = 4.0 * lam + 1.0
                shape = w**-q * np.exp(-0.25 * q * (wp / w) ** 4)
            else:
                sig = np.where(w <= wp, 0.07, 0.09)
                r = np.exp(-((w - wp) ** 2) / (2 * sig**2 * wp**2))
                shape = w**-5.0 * np.exp(-1.25 * (wp / w) ** 4) * self.swell.gamma**r
            # above 2 w_p the wind sea holds the short waves: fade the swell's tail
            shape = shape * np.exp(-(np.maximum(w / wp - 2.0, 0.0) ** 2))
            if self._depth is not None:
                shape = shape * self._tma(w * math.sqrt(self._depth / self._g))
        return np.where(w > 0, self.scale * shape, 0.0)

    def f(self, k: np.ndarray) -> np.ndarray:
        """Omnidirectional F(k), m^3: 4 sqrt(integral F dk) = H_s."""
        k = np.asarray(k, float)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.s_omega(self._omega(k)) * self._domega_dk(k)
        return np.where(k > 0, np.nan_to_num(out), 0.0)

    def spreading(self, theta: np.ndarray) -> np.ndarray:
        """cos-2s D(theta), theta from the travel direction, integral 1 (1/rad)."""
        return (
            math.exp(self._log_norm)
            / math.pi
            * np.abs(np.cos(0.5 * np.asarray(theta))) ** (2 * self.s)
        )

    def psi(self, kx: np.ndarray, ky: np.ndarray) -> np.ndarray:
        """Directional spectrum in Cartesian wavenumbers (x east, y north), m^4."""
        kx, ky = np.asarray(kx, float), np.asarray(ky, float)
        k = np.hypot(kx, ky)
        d = self.travel
        theta = np.arctan2(d[0] * ky - d[1] * kx, d[0] * kx + d[1] * ky)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.f(k) * self.spreading(theta) / k
        return np.where(k > 0, out, 0.0)
