"""Constants of the wave model, each default commented with where it comes from."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SpectrumParams:
    # JONSWAP (Hasselmann et al. 1973): peak enhancement and its widths below/above the peak.
    gamma: float = 3.3
    sigma_low: float = 0.07
    sigma_high: float = 0.09
    # Hasselmann 1973 fetch laws, X = g F / U10^2: alpha = 0.076 X^-0.22,
    # f_p U10 / g = 3.5 X^-0.33 (f_p in Hz, so omega_p = 2 pi 3.5 (g / U10) X^-0.33).
    alpha_coef: float = 0.076
    alpha_exp: float = -0.22
    fp_coef: float = 3.5
    fp_exp: float = -0.33
    # Pierson-Moskowitz fully developed sea, U10 form (Alves et al. 2003):
    # omega_p = 0.855 g / U10 (inverse wave age 0.855), Phillips alpha 0.0081, no peak enhancement.
    pm_alpha: float = 0.0081
    pm_omega_coef: float = 0.855
    # Gravity-capillary dispersion omega^2 = g k (1 + (k / k_m)^2): k_m = sqrt(g rho / sigma)
    # = 370 rad/m for clean sea water (Elfouhaily et al. 1997), where phase speed is minimal.
    k_m: float = 370.0
    # Minimum phase speed c_m at k_m, m/s (Elfouhaily et al. 1997).
    c_m: float = 0.23
    # Neutral drag coefficient C_D = (a + b U10) 1e-3 (Wu 1982), for u* = sqrt(C_D) U10.
    cd_a: float = 0.8
    cd_b: float = 0.065
    # von Karman constant: U12.5 = U10 + (u*/kappa) ln(12.5/10) (log profile, Cox-Munk height).
    kappa: float = 0.4
    # Short-wave curvature level alpha_m = a0 + a1 u*/c_m, the one calibrated part of the model:
    # the shape is Elfouhaily's short-wave term, the level a least-squares fit of the total mss
    # to Cox & Munk (1954) over U10 = 3..15 m/s, fully developed (waves/calibrate.py refits it).
    alpha_m0: float = 0.00085
    alpha_m1: float = 0.01697
    # Mitsuyasu et al. 1975 cos-2s spreading: s_p = 11.5 (U10/c_p)^-2.5; s ~ (w/wp)^5 below the
    # peak and (w/wp)^-2.5 above.
    s_coef: float = 11.5
    s_exp: float = -2.5
    s_low_exp: float = 5.0
    s_high_exp: float = -2.5
    # Short waves: Elfouhaily et al. 1997's spreading, D = (1 + Delta(k) cos 2 theta) / 2 pi with
    # Delta = tanh(a0 + ap (c/c_p)^2.5 + am (u*/c_m) (c_m/c)^2.5), built to give Cox & Munk's
    # cross/up-wind slope ratio. Mitsuyasu's s falls below 1 above ~3 w_p, where cos-2s turns
    # isotropic (a ratio of 0.95 at 15 m/s against Cox-Munk's 0.67); each k takes the narrower
    # of the two, Elfouhaily's as the cos-2s of the same E[cos 2 theta] = Delta / 2 (so waves
    # still travel downwind). ap = 4 is Elfouhaily's; a0 (ln 2 / 4 = 0.173 there) and am (0.13)
    # are refitted to Cox & Munk's ratio sigma_c^2 / sigma_u^2 as the glitter estimator reads it
    # from modern's images (compare.glitter.fitted_variances) at U10 = 5, 10, 15, 25 m/s: this
    # spectrum's short-wave level is not theirs, and with their constants the images read -15 %
    # at 5 m/s. The fit puts the whole isotropic floor in the wind term (a0 = 0).
    spread_a0: float = 0.0
    spread_ap: float = 4.0
    spread_am: float = 0.23
    # Wind below this is glassy: no spectrum at all (the model is a flat mirror), m/s.
    min_wind: float = 0.5
    # Upper wavenumber of every integral: 30 k_m (lambda 0.6 mm), where Elfouhaily's capillary
    # cut-off exp(-(k/k_m - 1)^2 / 4) has made the mss integral converge to < 1e-9.
    k_max: float = 30 * 370.0


@dataclass(frozen=True)
class CascadeParams:
    # Samples per edge of every geometry cascade tile (float32 FFT grids).
    size: int = 128
    # Each cascade keeps |k| < top_units * 2 pi / L: its shortest wave spans size / top_units
    # = 12.8 samples, so bilinear interpolation keeps > 96 % of its amplitude.
    top_units: float = 10.0
    # Tile size ratio between successive cascades: 1/e (1 : 0.368 : 0.135 ...), transcendental,
    # so no two cascades ever share a period; each covers one factor e of wavenumber.
    ratio: float = 0.36787944117144233
    # The coarsest tile spans at least this many peak wavelengths (the peak sits >= 8 lattice
    # steps from k = 0, so the JONSWAP peak is sampled by many modes).
    peak_units: float = 8.0
    # At most this many cascades; stronger winds raise the split wavelength instead.
    max_cascades: int = 6
    # ... up to this split wavelength, metres (a 40 m/s fully developed sea needs 7.5): the
    # coarsest tile then spans 11.9 km, so swell peaks up to 1.48 km (31 s in deep water) fit.
    max_split_m: float = 8.0
    # Default split wavelength between mesh geometry and bump image, metres.
    split_m: float = 2.0
    # Horizontal "choppy" displacement lambda: 1 is the first-order Lagrangian (Gerstner) sea.
    choppiness: float = 1.0
    # Bump tile: samples per edge, and its edge in split wavelengths (the band starts at the
    # 4th lattice ring and ends at the tile's Nyquist circle).
    bump_size: int = 256
    bump_units: float = 4.0
    # Smallest mip level grid kept for footprint filtering, samples per edge.
    min_level_size: int = 8


SPECTRUM = SpectrumParams()
CASCADES = CascadeParams()
