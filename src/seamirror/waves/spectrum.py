"""A directional wind-sea spectrum: JONSWAP / Pierson-Moskowitz energy range, a calibrated
Elfouhaily-shaped short-wave (gravity-capillary) tail, cos-2s spreading: Mitsuyasu's near the
peak, Elfouhaily's (as the cos-2s of the same second harmonic) for the short waves.

Omnidirectional wavenumber spectrum F(k) (m^3, variance = integral of F dk), curvature
B(k) = k^3 F(k), directional Cartesian spectrum psi(kx, ky) = F(k) D(theta, k) / k (m^4).

- Energy range: JONSWAP in angular frequency, S(w) = alpha g^2 w^-5 exp(-5/4 (wp/w)^4) gamma^r,
  with Hasselmann 1973 fetch laws; no fetch (or a fetch past the fully developed one) gives the
  Pierson-Moskowitz limit, U10 form w_p = 0.855 g / U10, alpha = 0.0081, gamma = 1.
  S(w) becomes F(k) through the dispersion relation, and above the peak it is rolled off by
  Elfouhaily's long-wave cut-off exp(-(Omega/sqrt 10)(sqrt(k/k_p) - 1)), Omega = U10/c_p.
- Short waves: Elfouhaily et al. 1997, B_h = alpha_m/2 (c_m/c) exp(-(k/k_m - 1)^2 / 4) L_PM(k),
  with the level alpha_m = a0 + a1 u*/c_m fitted so that the total mean square slope follows
  Cox & Munk 1954 (see params.SpectrumParams and calibrate.py).
- Dispersion: with surface tension, w^2 = g k (1 + (k/k_m)^2) in deep water (below k ~ 10 rad/m
  it is w^2 = g k to better than 0.1 %), w^2 = g k tanh(k h) (1 + (k/k_m)^2) over a depth h.
- Finite depth (``depth_m``): the TMA spectrum (Bouws et al. 1985), JONSWAP times the
  Kitaigorodskii depth factor Phi(w_h), w_h = w sqrt(h / g); the peak wavenumber solves the
  finite-depth dispersion. None (deep) is the deep-water spectrum, the same numbers as before.
- Swell (``swells``): narrow JONSWAP components (waves.swell) added to the wind sea's psi, so one
  spectrum feeds the same cascades and every integral here includes them.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import EARTH
from ..scene import Swell
from .depth import check_depth, gravity_wavenumber, tma_factor
from .lgamma import lgamma as _lgamma  # math.lgamma's bits, vectorised
from .params import SPECTRUM, SpectrumParams
from .swell import SwellSpectrum


def downwind_unit(wind_direction_deg: float) -> np.ndarray:
    """Unit (x east, y north) vector the waves travel toward: the wind blows FROM the azimuth."""
    az = math.radians(wind_direction_deg + 180.0)
    return np.array([math.sin(az), math.cos(az)])


class WindSea:
    """The spectrum of a wind sea at U10 (m/s) from ``wind_direction_deg``, fetch in km or None,
    over water ``depth_m`` deep (None: deep water), plus any ``swells``."""

    def __init__(
        self,
        wind_speed: float,
        wind_direction_deg: float = 0.0,
        fetch_km: float | None = None,
        params: SpectrumParams = SPECTRUM,
        depth_m: float | None = None,
        swells: tuple[Swell, ...] = (),
    ) -> None:
        if not (math.isfinite(wind_speed) and wind_speed >= params.min_wind):
            raise ValueError(f"wind speed must be >= {params.min_wind} m/s, not {wind_speed!r}")
        if fetch_km is not None and not (math.isfinite(fetch_km) and fetch_km > 0):
            raise ValueError(f"fetch must be > 0 km, not {fetch_km!r}")
        self.depth_m = check_depth(depth_m)
        p, g, u = params, EARTH.g, float(wind_speed)
        self.params, self.g, self.wind_speed = p, g, u
        self.wind_direction_deg = float(wind_direction_deg)
        self.downwind = downwind_unit(wind_direction_deg)
        self.fetch_km = fetch_km
        wp_pm = p.pm_omega_coef * g / u
        wp_fetch = None
        if fetch_km is not None:
            x = g * fetch_km * 1e3 / u**2  # dimensionless fetch
            wp_fetch = 2 * math.pi * p.fp_coef * (g / u) * x**p.fp_exp
        # a fetch long enough to bring the peak below the PM peak is fully developed
        self.fully_developed = wp_fetch is None or wp_fetch <= wp_pm
        if self.fully_developed or wp_fetch is None:
            self.omega_p, self.alpha, self.gamma = wp_pm, p.pm_alpha, 1.0
        else:
            self.omega_p, self.alpha, self.gamma = wp_fetch, p.alpha_coef * x**p.alpha_exp, p.gamma
        # gravity waves at the peak: k = w^2 / g in deep water
        self.k_p = (
            self.omega_p**2 / g
            if self.depth_m is None
            else gravity_wavenumber(self.omega_p, self.depth_m, g)
        )
        self.inverse_wave_age = u * self.omega_p / g  # Omega = U10 / c_p
        self.u_star = math.sqrt((p.cd_a + p.cd_b * u) * 1e-3) * u
        self.u12_5 = u + self.u_star / p.kappa * math.log(12.5 / 10.0)
        self.alpha_m = max(0.0, p.alpha_m0 + p.alpha_m1 * self.u_star / p.c_m)
        om = self.inverse_wave_age
        self.s_p = p.s_coef * om**p.s_exp
        self.swells = tuple(
            SwellSpectrum(sw, self.omega, self._domega_dk, self.depth_m, g) for sw in swells
        )
        # the longest peak of any component: the layout's coarsest tile must span it
        self.k_peak_min = min([self.k_p, *(sw.k_p for sw in self.swells)])

    # -- dispersion ------------------------------------------------------------------------
    def omega(self, k: np.ndarray) -> np.ndarray:
        """Angular frequency (rad/s) of wavenumber k (rad/m): w^2 = g k (1 + (k/k_m)^2), times
        tanh(k h) over a finite depth h."""
        k = np.asarray(k, float)
        if self.depth_m is None:
            return np.sqrt(self.g * k * (1.0 + (k / self.params.k_m) ** 2))
        return np.sqrt(self.g * k * np.tanh(k * self.depth_m) * (1.0 + (k / self.params.k_m) ** 2))

    def _domega_dk(self, k: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        k = np.asarray(k, float)
        w = self.omega(k) if w is None else w
        q2 = (k / self.params.k_m) ** 2
        if self.depth_m is None:
            return self.g * (1.0 + 3.0 * q2) / (2.0 * w)
        th = np.tanh(k * self.depth_m)
        # d(w^2)/dk of g k tanh(k h) (1 + q^2)
        dw2 = self.g * (th * (1.0 + 3.0 * q2) + k * self.depth_m * (1.0 - th * th) * (1.0 + q2))
        with np.errstate(divide="ignore", invalid="ignore"):
            return dw2 / (2.0 * w)

    def phase_speed(self, k: np.ndarray) -> np.ndarray:
        """Phase speed w / k, m/s (tends to sqrt(g h) for long waves over depth h)."""
        k = np.asarray(k, float)
        return self.omega(k) / k

    # -- frequency spectrum ----------------------------------------------------------------
    def s_omega(self, w: np.ndarray) -> np.ndarray:
        """JONSWAP (or PM) frequency spectrum S(w), m^2 s, alone (no tail roll-off)."""
        w = np.asarray(w, float)
        p, wp = self.params, self.omega_p
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            s = self.alpha * self.g**2 * w**-5.0 * np.exp(-1.25 * (wp / w) ** 4)
            # the peak enhancement gamma^r; a fully developed sea's gamma is 1, and 1^r is 1
            # for every r (NaN included), x * 1 is x: left out then, the same bits
            if self.gamma != 1.0:
                sig = np.where(w <= wp, p.sigma_low, p.sigma_high)
                r = np.exp(-((w - wp) ** 2) / (2 * sig**2 * wp**2))
                s = s * self.gamma**r
        if self.depth_m is not None:  # TMA: the depth factor of Bouws et al. 1985
            s = s * tma_factor(w * math.sqrt(self.depth_m / self.g))
        return np.where(w > 0, s, 0.0)

    # -- wavenumber spectrum ---------------------------------------------------------------
    def f_long(self, k: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        """Energy range in k: S(w(k)) dw/dk, rolled off above the peak (Elfouhaily's cut-off).
        ``w``: ``omega(k)`` if the caller has it (the same bits, computed once)."""
        k = np.asarray(k, float)
        w = self.omega(k) if w is None else w
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.sqrt(np.maximum(k, 0.0) / self.k_p)
            cut = np.exp(-self.inverse_wave_age / math.sqrt(10.0) * np.maximum(x - 1.0, 0.0))
            f = self.s_omega(w) * self._domega_dk(k, w) * cut
        return np.where(k > 0, f, 0.0)

    def f_short(self, k: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        """Gravity-capillary range in k: Elfouhaily's B_h / k^3 at the calibrated level."""
        k = np.asarray(k, float)
        p = self.params
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            c = (self.omega(k) if w is None else w) / k
            l_pm = np.exp(-1.25 * (self.k_p / k) ** 2)
            b = 0.5 * self.alpha_m * (p.c_m / c) * np.exp(-0.25 * (k / p.k_m - 1.0) ** 2) * l_pm
            f = b / k**3
        return np.where(k > 0, f, 0.0)

    def f_wind(self, k: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        """The wind sea's omnidirectional spectrum alone (no swell), m^3. ``w``: ``omega(k)``
        if the caller has it (the same bits: each term would compute that very array)."""
        return self.f_long(k, w) + self.f_short(k, w)

    def f(self, k: np.ndarray) -> np.ndarray:
        """Omnidirectional wavenumber spectrum F(k), m^3 (height variance = integral F dk),
        wind sea and swells."""
        out = self.f_wind(k)
        for sw in self.swells:
            out = out + sw.f(k)
        return out

    # -- directions ------------------------------------------------------------------------
    def mitsuyasu_s(self, k: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        """Mitsuyasu's s(w(k)): s_p (w/wp)^5 below the peak, s_p (w/wp)^-2.5 above."""
        ratio = np.asarray(np.maximum(self.omega(k) if w is None else w, 1e-300) / self.omega_p)
        p = self.params
        # each power only where it is taken (the values np.where of both would pick)
        low = ratio < 1.0
        out = np.empty_like(ratio)
        out[low] = ratio[low] ** p.s_low_exp
        out[~low] = ratio[~low] ** p.s_high_exp
        return self.s_p * out

    def elfouhaily_delta(self, k: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        """Elfouhaily et al. 1997's Delta(k) = tanh(a0 + ap (c/c_p)^2.5 + am (c_m/c)^2.5),
        am = spread_am u*/c_m: D = (1 + Delta cos 2 theta) / 2 pi, so E[cos 2 theta] = Delta/2."""
        p = self.params
        k0 = np.asarray(k, float)
        k = np.maximum(k0, 1e-300)
        # omega(k) of the caller is omega of the clamped k where no k was clamped
        c = self.phase_speed(k) if w is None or not np.all(k0 >= 1e-300) else w / k
        c_p = self.omega_p / self.k_p
        am = p.spread_am * self.u_star / p.c_m
        with np.errstate(over="ignore"):
            arg = p.spread_a0 + p.spread_ap * (c / c_p) ** 2.5 + am * (p.c_m / c) ** 2.5
        return np.tanh(np.minimum(arg, 50.0))

    def spreading_s(self, k: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        """The cos-2s exponent at k: the larger (narrower) of Mitsuyasu's s and the s whose
        E[cos 2 theta] = s (s - 1) / ((s + 1)(s + 2)) equals Elfouhaily's Delta / 2."""
        m = self.elfouhaily_delta(k, w) / 2.0
        # (1 - m) s^2 - (1 + 3 m) s - 2 m = 0, the root >= 1 (m in [0, 1/2])
        b = 1.0 + 3.0 * m
        s_elf = (b + np.sqrt(b * b + 8.0 * m * (1.0 - m))) / (2.0 * (1.0 - m))
        return np.maximum(self.mitsuyasu_s(k, w), s_elf)

    def spreading_factors(
        self, k: np.ndarray, w: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(norm, 2 s) of the cos-2s spreading at k: D = norm |cos(theta / 2)|^(2 s). They
        depend on |k| alone (a lattice computes them once per distinct |k|). ``w``:
        ``omega(k)`` if the caller has it (the same bits)."""
        s = np.maximum(self.spreading_s(k, w), 1e-9)
        log_norm = (2 * s - 1) * math.log(2.0) + 2 * _lgamma(s + 1) - _lgamma(2 * s + 1)
        return np.exp(log_norm) / math.pi, 2 * s

    def spreading(self, theta: np.ndarray, k: np.ndarray) -> np.ndarray:
        """D(theta; k), theta from downwind in (-pi, pi]: Mitsuyasu cos-2s, integral 1 (1/rad)."""
        norm, power = self.spreading_factors(k)
        return norm * np.abs(np.cos(0.5 * np.asarray(theta))) ** power

    def psi(self, kx: np.ndarray, ky: np.ndarray) -> np.ndarray:
        """Directional spectrum in Cartesian wavenumbers (x east, y north), m^4."""
        kx, ky = np.asarray(kx, float), np.asarray(ky, float)
        k = np.hypot(kx, ky)
        d = self.downwind
        theta = np.arctan2(d[0] * ky - d[1] * kx, d[0] * kx + d[1] * ky)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.f_wind(k) * self.spreading(theta, k) / k
        out = np.where(k > 0, out, 0.0)
        for sw in self.swells:
            out = out + sw.psi(kx, ky)
        return out

    # -- integrals -------------------------------------------------------------------------
    def band_moments(
        self, k_lo: float, k_hi: float | None = None, points: int = 6000
    ) -> tuple[float, float]:
        """(height variance m^2, mean square slope) of the band k_lo <= |k| < k_hi."""
        k_hi = self.params.k_max if k_hi is None else min(k_hi, self.params.k_max)
        k_lo = max(k_lo, 1e-3 * self.k_peak_min)  # F < 1e-300 there (exp(-5/4 (wp/w)^4))
        if k_hi <= k_lo:
            return 0.0, 0.0
        lk = np.linspace(math.log(k_lo), math.log(k_hi), points)
        k = np.exp(lk)
        fk = self.f(k) * k  # F dk = F k dln k
        return float(np.trapezoid(fk, lk)), float(np.trapezoid(fk * k * k, lk))

    def band_slope_split(
        self, k_lo: float, k_hi: float | None = None, points: int = 6000
    ) -> tuple[float, float]:
        """(mean square slope along the wind, across it) of the band k_lo <= |k| < k_hi.

        Slope along a unit u is sum (k.u)^2 |c|^2, so the split follows E[cos^2 theta] of the
        spreading at each k: for cos-2s spreading E[cos 2 theta] = s (s - 1) / ((s + 1)(s + 2))
        (the moments of |cos(theta / 2)|^2s), E[cos^2] = (1 + E[cos 2 theta]) / 2. The two add
        up to ``band_moments``' mss. A swell travelling at angle phi to the wind adds its slope
        with E[cos^2] = (1 + E[cos 2 theta] cos 2 phi) / 2 along the wind.
        """
        k_hi = self.params.k_max if k_hi is None else min(k_hi, self.params.k_max)
        k_lo = max(k_lo, 1e-3 * self.k_peak_min)
        if k_hi <= k_lo:
            return 0.0, 0.0
        lk = np.linspace(math.log(k_lo), math.log(k_hi), points)
        k = np.exp(lk)
        w = self.omega(k)  # once for the spreading and F (the same bits as each computing it)
        s = np.maximum(self.spreading_s(k, w), 1e-9)
        along = 0.5 * (1.0 + s * (s - 1.0) / ((s + 1.0) * (s + 2.0)))
        slope = self.f_wind(k, w) * k**3  # F k^2 dk = F k^3 dln k
        a = float(np.trapezoid(slope * along, lk))
        c = float(np.trapezoid(slope * (1.0 - along), lk))
        for sw in self.swells:
            cos2phi = float(np.dot(sw.travel, self.downwind)) ** 2 * 2.0 - 1.0
            sw_along = 0.5 * (1.0 + sw.cos2_mean * cos2phi)
            slope = sw.f(k) * k**3
            a += float(np.trapezoid(slope * sw_along, lk))
            c += float(np.trapezoid(slope * (1.0 - sw_along), lk))
        return a, c

    def hs(self) -> float:
        """Significant wave height 4 sqrt(m0), metres."""
        return 4.0 * math.sqrt(self.band_moments(0.0)[0])

    def mss(self) -> float:
        """Total mean square slope of the spectrum, converged at k_max."""
        return self.band_moments(0.0)[1]
