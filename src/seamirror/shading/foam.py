"""Whitecaps: foam where the choppy sea folds (Dupuy & Bruneton 2012), the NumPy twin of
gl/shaders/foam.glsl, and the whitecap laws the coverage is calibrated to.

The Jacobian of the choppy map x -> x + lam D(x) is J = (1 + Dxx)(1 + Dyy) - Dxy Dyx. Its
first-order part, 1 + a with a = lam (Dxx + Dyy) = -lam |k| h per mode, is what every band
stores: for one mode |a|^2 = lam^2 |grad h|^2, so a band's Jacobian variance is lam^2 times its
slope variance, exactly, and the slope moments the modern pipeline already filters (LEAN) give
the Jacobian variance a footprint removed at no extra cost. (The second-order part has mean
zero and is left to the threshold's calibration.)

Persistence: each band carries CHANNELS fields of a, channel 0 at time t, channel m > 0 the mean
of a over the past interval [(m - 1/2) dt, (m + 1/2) dt] sampled where the water then was (the
foam drifts downwind at ``drift`` x U10). For a mode travelling with frequency w that is one
complex factor per mode, e^{i W m dt} sinc(W dt / 2) with W = w - k.u, applied before the
inverse FFT: the foam at t is a function of t alone and loops with the sea.

Per channel the probability that the footprint is white is W_m = P(J < eps)
= 1/2 erfc((mu_m - eps) / (sigma_m sqrt 2)); the coverage is the union 1 - (prod (1 - W_m))^e and
the reflectance weight rho = 1 - (prod (1 - d_m W_m))^e_rho, d_m = exp(-m dt / tau) the fading
of older foam. e (< 1) is the exponent for which the union of the footprint probabilities
equals the probability of the union of the events (computed from the channels' correlation),
so a far pixel carries the same expected coverage as the near pixels it stands for.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import SeamirrorError
from ..waves.sampling import bilinear_periodic
from .bisection import Comparisons

CHANNELS = 4
# The foam tiles have half the cascades' samples per edge: a cascade's modes reach 10 lattice
# steps (layout.py's top_units), well inside the Nyquist limit of 32 of a 64 grid, and the
# inverse FFTs cost a quarter.
SIZE_DIVISOR = 2
# The coarsest cascades of waves all FOLD_WAVE_M or longer whose Jacobian variance is below
# FOLD_SHARE of the sea's carry no foam field: a long swell's alone (lam |k| h is a thousandth
# of the threshold's distance there; the bench's 1.5 m, 12 s swell: its 3 km cascade, 0.02 %).
# The calibration is then that of the rest, so the coverage still meets the law. (A cascade
# of 1 % is not negligible: dropping 10 m/s's coarsest raises the rendered coverage 3 %.)
FOLD_SHARE = 0.005
FOLD_WAVE_M = 100.0


@dataclass(frozen=True)
class FoamParams:
    # Spacing of the persistence channels, s: channel m holds the foam born about m dt ago.
    step_s: float = 1.0
    # e-folding time of the foam's brightness, s, before calibration (``decay_weights``'s
    # default); each sea's own is solved so its whitecaps' effective reflectance is ``koepke``
    decay_s: float = 1.6
    # area-averaged effective reflectance of a whitecap field in the visible (Koepke 1984:
    # 0.22, fresh and decaying foam together): E[rho] albedo / E[W] of every sea
    koepke: float = 0.22
    # Albedo of fresh foam (Whitlock et al. 1982, Koepke 1984: 0.5-0.6 in the visible).
    albedo: float = 0.55
    # The foam's drift downwind as a fraction of U10 (wind drift of the surface ~3 %).
    drift: float = 0.03
    # Smallest spread of J at a point, so a crest's edge is a smooth ramp over a few cm.
    sigma_floor: float = 0.03
    # Monte Carlo samples of the channels' joint Gaussian when calibrating eps (fixed seed).
    samples: int = 50_000


FOAM = FoamParams()


# -- whitecap laws (fraction of the surface, U10 in m/s) ---------------------------------------
def monahan(u10):
    """Monahan & O'Muircheartaigh 1980: W = 3.84e-6 U^3.41."""
    return 3.84e-6 * np.asarray(u10, np.float64) ** 3.41


def callaghan(u10):
    """Callaghan et al. 2008: 3.18e-5 (U - 3.70)^3 up to 11.25 m/s, 4.82e-6 (U + 1.98)^3 above
    (zero below 3.70 m/s)."""
    u = np.asarray(u10, np.float64)
    low = 3.18e-5 * np.clip(u - 3.70, 0.0, None) ** 3
    return np.where(u <= 11.25, low, 4.82e-6 * (u + 1.98) ** 3)


# log-weight of Callaghan et al. in the target: 2/3, a point a third of the way across the band
# (in log coverage) from Callaghan toward Monahan, which leaves room for the +10-20 % the
# rendered view measures above the surface's coverage at 7-15 m/s, where the band is narrow
# (1.24x at 10 m/s)
CALLAGHAN_WEIGHT = 2.0 / 3.0


def target_coverage(u10: float) -> float:
    """The coverage the foam is calibrated to: W_C^(2/3) W_M^(1/3), a weighted geometric mean
    of the two laws (inside the band they span at every wind), capped at 0.5."""
    c, m = float(callaghan(u10)), float(monahan(u10))
    if c <= 0.0:
        return 0.0
    return float(min(c**CALLAGHAN_WEIGHT * m ** (1.0 - CALLAGHAN_WEIGHT), 0.5))


def whitecapping(waves) -> bool:
    """A wind sea that whitecaps: its wind's target coverage is above zero (below Callaghan's
    onset, about 3.7 m/s, it is none: the thresholds would sit on the slope floor, not on the
    sea, and whiten a glassy sea)."""
    return target_coverage(float(waves.spectrum.wind_speed)) > 0.0


# -- the twin of foam.glsl ---------------------------------------------------------------------
def erfc_pos(x):
    """erfc(x) for x >= 0 (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7): the shaders' own."""
    x = np.asarray(x, np.float64)
    t = 1.0 / (1.0 + 0.3275911 * x)
    poly = t * (
        0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429)))
    )
    return poly * np.exp(-x * x)


def below(eps, mu, sigma):
    """P(J < eps) for J ~ N(mu, sigma^2): 1/2 erfc((mu - eps) / (sigma sqrt 2))."""
    z = (np.asarray(mu, np.float64) - eps) / (np.asarray(sigma, np.float64) * math.sqrt(2.0))
    half = 0.5 * erfc_pos(np.abs(z))
    return np.where(z >= 0.0, half, 1.0 - half)


CLEAR = 3.9  # foam.glsl's FOAM_CLEAR: past it in every channel, no foam (P < 1e-8)


def cover(w_m, decay, union, clear=None) -> tuple[np.ndarray, np.ndarray]:
    """(W, rho) from the channels' probabilities w_m (..., CHANNELS): the coverage and the
    reflectance weight (foam radiance = rho x albedo x irradiance / pi). ``clear`` (...,)
    True: every channel past CLEAR, the shader's early zero."""
    w = np.clip(np.asarray(w_m, np.float64), 0.0, 1.0)
    d = np.asarray(decay, np.float64)
    cov = 1.0 - np.prod(1.0 - w, axis=-1) ** union[0]
    rho = 1.0 - np.prod(1.0 - d * w, axis=-1) ** union[1]
    if clear is not None:
        cov, rho = np.where(clear, 0.0, cov), np.where(clear, 0.0, rho)
    return cov, rho


def is_clear(eps, mu, var) -> np.ndarray:
    """foam.glsl's early-out: every channel (mu - eps) / sqrt(2 var) > CLEAR."""
    z = (np.asarray(mu, np.float64) - eps) / np.sqrt(2.0 * np.asarray(var, np.float64))
    return np.all(z > CLEAR, axis=-1)


def mix(sea, cov, rho, light):
    """L = (1 - W) L_sea + rho A E / pi; ``light`` = A E / pi (3,)."""
    cov = np.asarray(cov, np.float64)[..., None]
    return (1.0 - cov) * np.asarray(sea, np.float64) + np.asarray(rho, np.float64)[
        ..., None
    ] * np.asarray(light, np.float64)


def foam_light(albedo: float, sun_radiance, sun_solid: float, sun_dir, sky_mean) -> np.ndarray:
    """A E / pi of a horizontal foam layer: A (L_sun Omega max(s_z, 0) / pi + the sky's cosine
    mean radiance, which is E_sky / pi)."""
    e_sun = (
        np.zeros(3)
        if sun_radiance is None or sun_dir is None
        else (
            np.asarray(sun_radiance, np.float64) * sun_solid * max(float(sun_dir[2]), 0.0) / math.pi
        )
    )
    return albedo * (e_sun + np.asarray(sky_mean, np.float64)[:3])


def foam_lights(
    albedo: float, sun_radiance, sun_solid: float, sun_dir, sky_mean
) -> dict[str, tuple]:
    """foam.glsl's foam_lit uniforms: the sky's part A E_sky / pi, the sun's A L_sun Omega / pi
    (zero without a disc) and its direction; a pixel of normal N takes sky + sun max(N.s, 0)
    (a horizontal layer: ``foam_light``)."""
    on = sun_radiance is not None and sun_dir is not None
    sun = np.asarray(sun_radiance, np.float64) * sun_solid / math.pi if on else np.zeros(3)
    direction = np.asarray(sun_dir, np.float64) if on else np.array([0.0, 0.0, 1.0])
    return {
        "u_foam_sky": tuple(float(v) for v in albedo * np.asarray(sky_mean, np.float64)[:3]),
        "u_foam_sun": tuple(float(v) for v in albedo * sun),
        "u_foam_sun_dir": tuple(float(v) for v in direction),
    }


def mix_lit(sea, cov, rho, lights: dict, normal):
    """foam.glsl's foam_mix_lit: L = (1 - W) L_sea + rho (sky + sun max(N.s, 0))."""
    n = np.asarray(normal, np.float64)
    cos = np.maximum(n @ np.asarray(lights["u_foam_sun_dir"], np.float64), 0.0)[..., None]
    light = np.asarray(lights["u_foam_sky"]) + np.asarray(lights["u_foam_sun"]) * cos
    cov = np.asarray(cov, np.float64)[..., None]
    rho = np.asarray(rho, np.float64)[..., None]
    return (1.0 - cov) * np.asarray(sea, np.float64) + rho * light


# -- the channels' spectral filters ------------------------------------------------------------
def channel_factors(
    omega: np.ndarray, kx: np.ndarray, ky: np.ndarray, drift: np.ndarray, params: FoamParams = FOAM
) -> np.ndarray:
    """(CHANNELS, N) complex factors of a component e^{i(k.x - omega t)}: channel 0 is 1, channel
    m the mean of e^{i W s} over s in [(m - 1/2) dt, (m + 1/2) dt], W = omega - k.u (the field
    at x - u s, t - s: where the foam now at x was then)."""
    big_w = np.asarray(omega, np.float64) - (kx * drift[0] + ky * drift[1])
    dt = params.step_s
    out = np.empty((CHANNELS, big_w.size), np.complex128)
    out[0] = 1.0
    x = 0.5 * big_w * dt
    sinc = np.sinc(x / math.pi)  # sin(x) / x
    for m in range(1, CHANNELS):
        out[m] = np.exp(1j * big_w * m * dt) * sinc
    return out


def decay_weights(params: FoamParams = FOAM, decay_s: float | None = None) -> np.ndarray:
    """d_m = exp(-m dt / tau): how bright channel m's foam still is (tau ``decay_s``, default
    the params')."""
    tau = params.decay_s if decay_s is None else decay_s
    return np.exp(-np.arange(CHANNELS) * params.step_s / tau)


class BandJacobian:
    """The CHANNELS fields of a = lam (Dxx + Dyy) of one ``waves.synth.TileSynth`` band."""

    def __init__(
        self, synth, choppiness: float, drift: np.ndarray, params: FoamParams = FOAM
    ) -> None:
        self.synth = synth
        lam = float(choppiness)
        self.plus = channel_factors(synth.omega, synth.kx, synth.ky, drift, params)
        self.minus = channel_factors(-synth.omega, synth.kx, synth.ky, drift, params)
        n = self.size = synth.size // SIZE_DIVISOR
        if np.any(np.abs(synth._q) >= n // 2) or np.any(synth._p >= n // 2):
            raise ValueError(f"a band's modes do not fit a {n}^2 foam tile")
        self.mult = -lam * synth.k * (n * n)  # a = -lam |k| h per mode; irfft's n^2 folded in
        # per frame only the phase changes: the rest of each component, once, in complex64
        self._c_plus = (self.mult * synth._h0 * self.plus).astype(np.complex64)
        self._c_minus = (self.mult * synth._h0m * self.minus).astype(np.complex64)
        self._rows = synth._q % n
        # channel covariance (CHANNELS, CHANNELS): the modes' power through each pair of filters
        # bilinear interpolation between texels (what both pipelines sample) keeps, on average
        # over positions, (2 + cos theta) / 3 of a mode's power per axis, theta its phase step
        step = synth.tile_m / n
        kept = (2.0 + np.cos(synth.kx * step)) * (2.0 + np.cos(synth.ky * step)) / 9.0
        weight = np.where(synth._p > 0, 2.0, 1.0) * (lam * synth.k) ** 2 * kept
        p_plus = weight * np.abs(synth._h0) ** 2
        p_minus = weight * np.abs(synth._h0m) ** 2
        self.cov = np.real(
            (self.plus * p_plus) @ np.conj(self.plus).T
            + (self.minus * p_minus) @ np.conj(self.minus).T
        )
        self.rms = math.sqrt(max(self.cov[0, 0], 1e-30))
        # channel m's variance over channel 0's: the unresolved part of a footprint shrinks alike
        self.ratio = np.diag(self.cov) / max(self.cov[0, 0], 1e-30)

    def spectrum(self, t: float, out: np.ndarray) -> None:
        """Write the channels' half-plane spectra at time t into ``out`` (CHANNELS, n, n/2+1)."""
        s = self.synth
        if s.period is not None:
            t = t % s.period
        phase = np.exp(-1j * s.omega * t).astype(np.complex64)  # float64 phase: any t
        out[:, self._rows, s._p] = self._c_plus * phase + self._c_minus * np.conj(phase)

    def fields(self, t: float) -> np.ndarray:
        """(n, n, CHANNELS) float32: a of each channel at time t, [j, i] as the band's tiles."""
        n = self.size
        spec = np.zeros((CHANNELS, n, n // 2 + 1), np.complex64)
        self.spectrum(t, spec)
        out = np.fft.irfft2(spec, s=(n, n)).astype(np.float32, copy=False)
        return np.ascontiguousarray(np.moveaxis(out, 0, -1))


def joint_cov(bands: list[BandJacobian]) -> np.ndarray:
    """The channels' covariance of the sum over bands (bands are independent)."""
    return sum((b.cov for b in bands), np.zeros((CHANNELS, CHANNELS)))


@dataclass(frozen=True)
class Calibration:
    eps: np.ndarray  # (CHANNELS,) Jacobian threshold of each channel: 1 - z sigma_m
    union: tuple[float, float]  # exponents (coverage, reflectance) of the channels' union
    coverage: float  # expected coverage of the sea at that eps
    reflectance: float  # expected rho x albedo (Koepke's effective reflectance x coverage)
    target: float  # the law's coverage it was solved for
    z: float  # the threshold in channel rms below the mean
    sigma_j: float  # rms of a over the sea (channel 0)
    decay_s: float  # the foam's e-folding time that gives Koepke's effective reflectance
    decay: np.ndarray  # (CHANNELS,) d_m of that time


def _union(w: np.ndarray) -> float:
    """E[1 - prod_m (1 - w_m)] over the samples (rows) of per-channel probabilities w."""
    return float(np.mean(1.0 - np.prod(1.0 - w, axis=1)))


UNION_BLOCK = 4096  # rows a pass of ``_union_below``: its few arrays stay in the cache


def _union_below(eps: np.ndarray, mu: np.ndarray, sigma: float, planes=None) -> float:
    """``_union(below(eps, mu, sigma))``, the same bits, a block of rows and one channel at a
    time in place: each element gets the very operations ``below`` and ``erfc_pos`` do, in
    their order (IEEE products and sums are commutative, so an in-place ``t *= c`` is
    ``c * t``), each row's union the same product (``np.prod`` along a row multiplies left to
    right), and the mean is taken once over every row as ``_union`` takes it. ``planes``:
    mu's channels as contiguous rows (C, S), if the caller keeps them. The calibration
    evaluates it ~20 times a sea on 50 000 x 4 samples: arrays that stay in the cache instead
    of ~25 temporaries of the whole, and no reduction along rows of 4, a third of the time
    (``tests/test_foam_union_blocks.py``)."""
    if planes is None:
        planes = np.ascontiguousarray(np.asarray(mu, np.float64).T)
    channels, count = planes.shape
    eps = np.broadcast_to(np.asarray(eps, np.float64), (channels,))
    scale = np.asarray(sigma, np.float64) * math.sqrt(2.0)
    rows = np.empty(count)
    block = min(UNION_BLOCK, count)
    z, x, t, e = (np.empty(block) for _ in range(4))
    negative = np.empty(block, bool)
    for i in range(0, count, block):
        acc = rows[i : i + block]
        n = len(acc)
        zb, xb, tb, eb, nb = z[:n], x[:n], t[:n], e[:n], negative[:n]
        for m in range(channels):
            np.subtract(planes[m, i : i + n], eps[m], out=zb)
            np.divide(zb, scale, out=zb)
            np.abs(zb, out=xb)
            # erfc_pos(x): t = 1 / (1 + 0.3275911 x), Horner's polynomial, times exp(-x x)
            np.multiply(xb, 0.3275911, out=tb)
            np.add(tb, 1.0, out=tb)
            np.divide(1.0, tb, out=tb)
            np.multiply(tb, 1.061405429, out=eb)
            for c in (-1.453152027, 1.421413741, -0.284496736, 0.254829592):
                np.add(eb, c, out=eb)
                np.multiply(eb, tb, out=eb)
            np.multiply(xb, xb, out=xb)  # (-x) x is -(x x) exactly
            np.negative(xb, out=xb)
            np.exp(xb, out=xb)
            np.multiply(eb, xb, out=eb)
            np.multiply(eb, 0.5, out=eb)  # half
            # below: half where z >= 0, else 1 - half
            np.greater_equal(zb, 0.0, out=nb)
            np.logical_not(nb, out=nb)
            np.subtract(1.0, eb, out=tb)
            np.copyto(eb, tb, where=nb)
            # the row's product of 1 - w_m, channel by channel
            if m == 0:
                np.subtract(1.0, eb, out=acc)
            else:
                np.subtract(1.0, eb, out=eb)
                acc *= eb
    np.subtract(1.0, rows, out=rows)
    return float(np.mean(rows))


def _union_scaled(d: np.ndarray, planes: np.ndarray) -> float:
    """``_union(d * w)`` of w given as its channels' contiguous rows (C, S), the same bits
    (the row's product channel by channel, as ``np.prod`` multiplies it)."""
    acc = np.multiply(planes[0], d[0])
    np.subtract(1.0, acc, out=acc)
    part = np.empty_like(acc)
    for m in range(1, len(planes)):
        np.multiply(planes[m], d[m], out=part)
        np.subtract(1.0, part, out=part)
        acc *= part
    np.subtract(1.0, acc, out=acc)
    return float(np.mean(acc))


def calibrate(cov4: np.ndarray, target: float, params: FoamParams = FOAM) -> Calibration:
    """Thresholds eps_m = 1 - z sigma_m (every channel as likely to be white, so older foam is
    as frequent as fresh foam) with z such that the expected coverage of a sea with channel
    covariance ``cov4`` is ``target``. a is Gaussian (a linear functional of a Gaussian sea), so
    the channels' joint Gaussian, sampled with a fixed seed, gives the expectation; bisection
    on z. (The bisections ask ``bisection.Comparisons``, which evaluates the expectation only
    where its neighbours do not already decide a comparison: the same bits, a third of the
    evaluations.)"""
    cov4 = np.asarray(cov4, np.float64)
    sigma_m = np.sqrt(np.maximum(np.diag(cov4), 1e-30))
    chol = np.linalg.cholesky(cov4 + 1e-9 * np.diag(sigma_m**2))
    a = _normals(params.samples) @ chol.T
    mu = 1.0 + a
    planes = np.ascontiguousarray(mu.T)  # the channels as rows, for _union_below
    floor = params.sigma_floor

    def coverage(z: float) -> float:
        return _union_below(1.0 - z * sigma_m, mu, floor, planes)

    few = params.samples // 10  # a tenth of the samples: where the root lies, cheaply

    def rough(z: float) -> float:
        return _union_below(1.0 - z * sigma_m, mu[:few], floor, planes[:, :few])

    target = _reachable(target)
    reach = EPS_REACH / float(np.max(sigma_m))  # z of the farthest threshold
    lo, hi = z_bracket(rough, target, z_limit=reach)
    z, moved = _bisect_z(coverage, rough, target, lo, hi)
    if not all(moved):  # an end never moved: the root may lie past it (the rough one erred)
        lo, hi = z_bracket(coverage, target, (lo, hi), (not moved[0], not moved[1]), reach)
        z, _ = _bisect_z(coverage, rough, target, lo, hi)
    eps = 1.0 - z * sigma_m
    # the fading: the e-folding time whose whitecaps reflect Koepke's effective reflectance,
    # E[rho] A / E[W] (rho grows with tau, from the fresh channel alone to the whole union)
    want = params.koepke / params.albedo
    lo_t, hi_t = math.log(0.02), math.log(200.0)
    w = below(eps, mu, floor)  # the coverage is the fading's at every time: once
    cov = _union(w)

    w_planes = np.ascontiguousarray(w.T)

    def reflecting(log_tau: float) -> float:
        return _union_scaled(decay_weights(params, math.exp(log_tau)), w_planes)

    steps = 24
    ask = Comparisons(reflecting, want * cov, increasing=True)
    guess = _guess(
        lambda t: -_union_scaled(decay_weights(params, math.exp(t)), w_planes[:, :few]),
        -want * cov,
        lo_t,
        hi_t,
    )
    ask.narrow(guess, (lo_t, hi_t), width=(hi_t - lo_t) / 2**steps)
    for _ in range(steps):
        mid = 0.5 * (lo_t + hi_t)
        if ask.above(mid):
            hi_t = mid
        else:
            lo_t = mid
    tau = math.exp(0.5 * (lo_t + hi_t))
    decay = decay_weights(params, tau)
    rho = _union(decay * w)
    # far pixels: every channel a probability p_m; the exponent makes their union the true one
    p_far = below(eps, 1.0, np.sqrt(sigma_m**2 + floor * floor))
    e_w = _exponent(cov, p_far)
    e_r = _exponent(rho, decay * p_far)
    return Calibration(
        eps, (e_w, e_r), cov, rho * params.albedo, target, z, float(sigma_m[0]), tau, decay
    )


Z_BRACKET = (0.0, 8.0)  # z's first bracket: the root of every sea whose own spread dominates
# the farthest threshold sought, in J from its mean 1: a Jacobian of 1 - 8 folds no real sea
# (a sea of J spread 1e-4 under the slope floor of 0.03 needs z ~ 1500 for a coverage of 1e-6;
# the reach is the sea's, not z's)
EPS_REACH = 8.0
Z_STEPS = 22  # the bisection's steps on its bracket


def _reachable(target: float) -> float:
    """The calibration's target coverage, refused unless a threshold gives it (0 < W < 1)."""
    target = float(target)
    if not (0.0 < target < 1.0):
        raise SeamirrorError(
            f"whitecap target coverage {target!r} is unreachable: a threshold gives 0 < W < 1"
        )
    return target


def z_bracket(
    f,
    target: float,
    start: tuple[float, float] = Z_BRACKET,
    ends: tuple = (True, True),
    z_limit: float = math.inf,
) -> tuple[float, float]:
    """A bracket [lo, hi] of the root of the decreasing coverage f(z) = target: ``start``
    ([0, 8]) where it holds it, else moved past the end the root lies beyond, doubling its
    width each time. ``ends``: which ends to check (after a bisection, the one that never
    moved). Where the slope floor dominates the sea's own spread (a light wind on a short
    fetch) the root lies far above 8. A root past +-``z_limit`` is an unreachable target
    (SeamirrorError)."""
    lo, hi = start
    width = hi - lo
    went_up = False
    if ends[1]:
        while f(hi) > target:  # the coverage still above the target at hi: the root is higher
            lo, hi, width, went_up = hi, hi + width, 2.0 * width, True
            if hi > z_limit:
                raise SeamirrorError(
                    f"whitecap target coverage {target:.3g} is unreachable: the sea's coverage "
                    f"stays above it for every threshold down to J = {1.0 - EPS_REACH:g}"
                )
    if ends[0] and not went_up:
        while not f(lo) > target:  # the root is lower
            lo, hi, width = lo - width, lo, 2.0 * width
            if lo < -z_limit:
                raise SeamirrorError(
                    f"whitecap target coverage {target:.3g} is unreachable: the sea's coverage "
                    f"stays below it for every threshold up to J = {1.0 + EPS_REACH:g}"
                )
    return lo, hi


def _bisect_z(coverage, rough, target: float, lo: float, hi: float) -> tuple[float, tuple]:
    """The bisection of Z_STEPS on [lo, hi] of the decreasing coverage for ``target`` (its
    comparisons asked of ``bisection.Comparisons``, narrowed from ``rough``'s root), and
    whether each end moved (an end that never moved may hide the root beyond it)."""
    ask = Comparisons(coverage, target, increasing=False)
    guess = _guess(rough, target, lo, hi)
    ask.narrow(guess, (lo, hi), width=(hi - lo) / 2**Z_STEPS, log=True)
    moved = [False, False]
    for _ in range(Z_STEPS):
        mid = 0.5 * (lo + hi)
        if ask.above(mid):
            lo, moved[0] = mid, True
        else:
            hi, moved[1] = mid, True
    return 0.5 * (lo + hi), tuple(moved)


def _guess(f, target: float, lo: float, hi: float) -> tuple[float, float]:
    """A bracket of the root of a decreasing f - target (f the calibration's expectation on a
    few of the samples: a coarse bisection, then a margin for the samples left out)."""
    width = hi - lo
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        if f(mid) > target:
            lo = mid
        else:
            hi = mid
    return lo - 0.005 * width, hi + 0.005 * width


@functools.lru_cache(maxsize=2)
def _normals(samples: int) -> np.ndarray:
    """The calibration's standard normals (samples, CHANNELS): a fixed seed, drawn once."""
    out = np.random.default_rng(12345).standard_normal((samples, CHANNELS))
    out.flags.writeable = False
    return out


def _exponent(union: float, p: np.ndarray) -> float:
    s = float(np.sum(np.log1p(-np.clip(p, 0.0, 1.0 - 1e-12))))
    if union <= 0.0 or s >= 0.0:
        return 1.0
    return float(math.log1p(-union) / s)


class FoamField:
    """The whitecaps of one spectral sea (``waves.ocean.OceanWaves``): every cascade's
    Jacobian channels at any time, the thresholds calibrated to ``target_coverage`` of its
    wind, and what the shaders' uniforms need. One object for the modern pipeline and the
    reference, so both draw the same foam."""

    def __init__(self, waves, params: FoamParams = FOAM) -> None:
        spectrum = waves.spectrum
        self.params = params
        self.wind_speed = float(spectrum.wind_speed)
        self.drift = np.asarray(spectrum.downwind, np.float64) * params.drift * self.wind_speed
        every = [BandJacobian(s, waves.choppiness, self.drift, params) for s in waves._synths]
        total = sum(b.cov[0, 0] for b in every)
        first = 0  # the coarsest cascades that fold nowhere (FOLD_SHARE): no foam field
        while (
            first < len(every) - 1
            and every[first].cov[0, 0] < FOLD_SHARE * total
            and 2.0 * math.pi / waves.cascades[first].k_hi >= FOLD_WAVE_M
        ):
            first += 1
        self.first = first
        self.bands = every[first:]
        self.tiles = [s.tile_m for s in waves._synths[first:]]  # the fields' tiles
        self.cov = joint_cov(self.bands)
        self.calibration = _calibrated(self.cov.tobytes(), target_coverage(self.wind_speed), params)
        self.decay = self.calibration.decay

    def _stack(self, t: float) -> np.ndarray:
        """(C, n, n, CHANNELS) float32: every cascade's channels, one batched inverse FFT."""
        n = self.bands[0].size
        spec = np.zeros((len(self.bands), CHANNELS, n, n // 2 + 1), np.complex64)
        for b, out in zip(self.bands, spec, strict=True):
            b.spectrum(t, out)
        a = np.fft.irfft2(spec, s=(n, n)).astype(np.float32, copy=False)
        return np.ascontiguousarray(np.moveaxis(a, 1, -1))

    def fields(self, t: float) -> list[np.ndarray]:
        """Per cascade (n, n, CHANNELS) float32 a at time t."""
        return list(self._stack(t))

    def layers(self, t: float) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """``ModernRenderer.set_bands``'s ``foam``: every box-filtered mip level (C, n_l, n_l,
        CHANNELS) float32 of a and of a^2 (their means over any footprint give the mean and
        the variance of a there). Built here: a few times cheaper than the GL's mipmap
        generation on llvmpipe."""
        a = self._stack(t)
        levels = [(a, a * a)]
        while levels[-1][0].shape[1] > 1:
            levels.append(
                tuple(
                    0.25
                    * (
                        (m[:, 0::2, 0::2] + m[:, 1::2, 0::2])
                        + (m[:, 0::2, 1::2] + m[:, 1::2, 1::2])
                    )
                    for m in levels[-1]
                )
            )
        return [lv[0] for lv in levels], [lv[1] for lv in levels]

    def far(self) -> tuple[float, float]:
        """(W, rho) of a footprint far larger than any wave: the whole sea's statistics (what
        the modern sea pass takes where its mesh drew nothing, foam.glsl's foam_far)."""
        eps, var = self.calibration.eps, self.params.sigma_floor**2 + np.diag(self.cov)
        mu = np.ones(CHANNELS)
        cov, rho = cover(
            below(eps, mu, np.sqrt(var)), self.decay, self.calibration.union, is_clear(eps, mu, var)
        )
        return float(cov), float(rho)

    def uniforms(self, light: np.ndarray) -> dict:
        """The uniforms of foam.glsl (``light`` = A E / pi from :func:`foam_light`)."""
        c = self.calibration
        return {
            "u_foam_far": self.far(),
            "u_foam_eps": tuple(float(e) for e in c.eps),
            "u_foam_decay": tuple(float(d) for d in self.decay),
            "u_foam_union": tuple(float(e) for e in c.union),
            "u_foam_floor2": (float(self.params.sigma_floor**2),) * CHANNELS,
            "u_foam_total": tuple(float(v) for v in np.diag(self.cov)),
            "u_foam_light": tuple(float(v) for v in light),
        }

    def point(
        self, fields: list[np.ndarray], xy: np.ndarray, tiles: list[float]
    ) -> tuple[np.ndarray, np.ndarray]:
        """(W, rho) at rest points xy (N, 2) from level-0 float fields bilinearly
        interpolated (texel i at x = i L / n, periodic), spread sigma_floor: the surface's own
        foam, as the reference traces it."""
        xy = np.asarray(xy, np.float64).reshape(-1, 2)
        mu = np.ones((len(xy), CHANNELS))
        for a, tile in zip(fields, tiles, strict=True):
            n = a.shape[0]
            table = np.ascontiguousarray(a.reshape(-1, CHANNELS))
            mu += bilinear_periodic(table, np.zeros(1, np.int64), n, tile, xy)
        eps, var = self.calibration.eps, self.params.sigma_floor**2
        w = below(eps, mu, math.sqrt(var))
        return cover(w, self.decay, self.calibration.union, is_clear(eps, mu, var))


_CALIBRATIONS: dict = {}


def _calibrated(key: bytes, target: float, params: FoamParams) -> Calibration:
    """``calibrate`` once per sea statistics in a process (the viewer rebuilds pipelines)."""
    k = (key, target, params)
    if k not in _CALIBRATIONS:
        if len(_CALIBRATIONS) > 32:
            _CALIBRATIONS.clear()
        cov4 = np.frombuffer(key, np.float64).reshape(CHANNELS, CHANNELS)
        _CALIBRATIONS[k] = calibrate(cov4, target, params)
    return _CALIBRATIONS[k]
