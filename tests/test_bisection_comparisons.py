"""``shading.bisection.Comparisons``: a bisection asking it walks the plain bisection's path
(the same bits) with fewer evaluations; the whitecaps' calibration built on it gives the bits
of the plain 22 + 24-step bisections it replaced, written out here as the reference."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror.errors import SeamirrorError
from seamirror.scene import Sea
from seamirror.shading import foam
from seamirror.shading.bisection import Comparisons
from seamirror.waves.ocean import OceanWaves


def plain(f, target, lo, hi, steps, increasing):
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if (f(mid) > target) == increasing:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def asked(f, target, lo, hi, steps, increasing, guess, log=False):
    ask = Comparisons(f, target, increasing)
    ask.narrow(guess, (lo, hi), (hi - lo) / 2**steps, log=log)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if ask.above(mid) == increasing:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi), ask.evaluations


FUNCTIONS = [
    (lambda x: math.erfc(x), False, 0.0, 8.0),  # a Gaussian tail: falls by decades
    (lambda x: math.tanh(x - 1.3), True, -5.0, 5.0),
    (lambda x: x**3, True, -2.0, 3.0),
    (lambda x: 1.0 / (1.0 + math.exp(-40.0 * (x - 0.1234567))), True, -3.0, 3.0),  # a step
]


@pytest.mark.parametrize("case", range(len(FUNCTIONS)))
@pytest.mark.parametrize("where", [0.021, 0.3, 0.5, 0.77, 0.999])
def test_same_answer_as_the_plain_bisection(case, where):
    f, increasing, lo, hi = FUNCTIONS[case]
    root = lo + where * (hi - lo)
    target = f(root)
    want = plain(f, target, lo, hi, 30, increasing)
    for guess in [(lo, hi), (root - 0.3, root + 0.3), (root + 0.01, root + 0.02), (lo, lo + 0.1)]:
        for log in (False, True) if target > 0 else (False,):
            got, n = asked(f, target, lo, hi, 30, increasing, guess, log=log)
            assert got == want, (guess, log)
            assert n <= 30 + 16, (guess, log, n)  # never much worse (widening, 8 tries)


def test_fewer_evaluations_from_a_good_guess():
    # a smooth f and a bracket a few percent wide: ~8 evaluations for 30 steps
    f = math.erfc
    for root in (0.3, 1.7, 2.9, 4.1):
        target = f(root)
        got, n = asked(f, target, 0.0, 8.0, 30, False, (root - 0.05, root + 0.03), log=True)
        assert got == plain(f, target, 0.0, 8.0, 30, False)
        assert n <= 10, (root, n)


@pytest.mark.parametrize("increasing", [True, False])
def test_no_root_inside_the_range(increasing):
    # the target out of f's range: every comparison falls one way, decided by the end
    f = (lambda x: x) if increasing else (lambda x: -x)
    for target in (-10.0, 10.0):
        want = plain(f, target, 0.0, 1.0, 22, increasing)
        got, n = asked(f, target, 0.0, 1.0, 22, increasing, (0.4, 0.6))
        assert got == want
        assert n <= 4


def test_a_flat_stretch_at_the_target_is_evaluated():
    # f equal to the target over an interval: no known point there decides, f is evaluated
    def f(x):
        return min(max(x, 0.4), 0.6)

    want = plain(f, 0.5, 0.0, 1.0, 22, True)
    assert asked(f, 0.5, 0.0, 1.0, 22, True, (0.1, 0.9))[0] == want


def reference_calibrate(cov4, target, params=foam.FOAM, bracket=(0.0, 8.0)):
    """foam.calibrate as it was: plain bisections evaluating the expectation every step (on
    z's ``bracket``)."""
    cov4 = np.asarray(cov4, np.float64)
    sigma_m = np.sqrt(np.maximum(np.diag(cov4), 1e-30))
    chol = np.linalg.cholesky(cov4 + 1e-9 * np.diag(sigma_m**2))
    rng = np.random.default_rng(12345)
    a = rng.standard_normal((params.samples, foam.CHANNELS)) @ chol.T
    floor = params.sigma_floor
    lo, hi = bracket
    for _ in range(22):
        mid = 0.5 * (lo + hi)
        if foam._union(foam.below(1.0 - mid * sigma_m, 1.0 + a, floor)) > target:
            lo = mid
        else:
            hi = mid
    z = 0.5 * (lo + hi)
    eps = 1.0 - z * sigma_m
    want = params.koepke / params.albedo
    lo_t, hi_t = math.log(0.02), math.log(200.0)
    w = foam.below(eps, 1.0 + a, floor)
    cov = foam._union(w)
    for _ in range(24):
        mid = 0.5 * (lo_t + hi_t)
        if foam._union(foam.decay_weights(params, math.exp(mid)) * w) > want * cov:
            hi_t = mid
        else:
            lo_t = mid
    return z, eps, math.exp(0.5 * (lo_t + hi_t)), cov


@pytest.mark.parametrize("wind", [2.0, 4.5, 7.0, 12.0, 21.0])
def test_calibration_bits_are_the_plain_bisections(wind):
    waves = OceanWaves.from_sea(Sea(wind_speed=wind, wind_direction_deg=33.0, seed=5))
    drift = np.asarray(waves.spectrum.downwind) * foam.FOAM.drift * wind
    bands = [foam.BandJacobian(s, waves.choppiness, drift) for s in waves._synths]
    cov4, target = foam.joint_cov(bands), foam.target_coverage(wind)
    if target == 0.0:  # below the onset: no threshold gives no foam (and none is drawn)
        with pytest.raises(SeamirrorError, match="unreachable"):
            foam.calibrate(cov4, target)
        return
    z, eps, tau, cov = reference_calibrate(cov4, target)
    got = foam.calibrate(cov4, target)
    assert got.z == z and got.eps.tobytes() == eps.tobytes()
    assert got.decay_s == tau and got.coverage == cov
    assert got.coverage == pytest.approx(target, rel=1e-4)  # and what was solved for is met


def test_the_plain_switch_evaluates_every_step(monkeypatch):
    # what ``bench --dataset`` times the calibration against: every comparison evaluated
    from seamirror.shading import bisection

    f, target = math.erfc, math.erfc(1.234)
    fast = asked(f, target, 0.0, 8.0, 22, False, (1.2, 1.3), log=True)
    monkeypatch.setattr(bisection, "DECIDE_FROM_KNOWN", False)
    slow = asked(f, target, 0.0, 8.0, 22, False, (1.2, 1.3), log=True)
    assert slow == (fast[0], 22)
    assert fast[1] < 10


def short_fetch(wind: float):
    """A light wind on a 1 km fetch: the sea's own Jacobian spread (~0.015) is below the
    slope floor (0.03), so the threshold lies far more than 8 of its rms below the mean."""
    waves = OceanWaves.from_sea(Sea(wind_speed=wind, fetch_km=1.0))
    drift = np.asarray(waves.spectrum.downwind) * foam.FOAM.drift * wind
    bands = [foam.BandJacobian(s, waves.choppiness, drift) for s in waves._synths]
    return foam.joint_cov(bands), foam.target_coverage(wind)


@pytest.mark.parametrize("wind", [4.0, 4.5])
def test_a_floor_dominated_sea_is_calibrated_to_its_target(wind):
    """Between Callaghan's onset (3.7 m/s) and ~5 m/s on a short fetch the root lies past
    z = 8 (it once returned z = 8 and a coverage of 29-47 %, not the 1e-5 sought): the
    bracket moves up until it holds the root, and the bits are the plain bisection's on it."""
    cov4, target = short_fetch(wind)
    got = foam.calibrate(cov4, target)
    assert got.sigma_j < foam.FOAM.sigma_floor and got.z > 8.0
    assert got.coverage == pytest.approx(target, rel=1e-4)
    lo = 8.0 * 2 ** math.floor(math.log2(got.z / 8.0))  # the doubled bracket holding z
    z, eps, tau, cov = reference_calibrate(cov4, target, bracket=(lo, 2.0 * lo))
    assert got.z == z and got.eps.tobytes() == eps.tobytes() and got.coverage == cov


def test_an_unreachable_whitecap_target_is_one_line():
    cov4, target = short_fetch(4.0)
    for bad in (0.0, 1.0, -0.1, float("nan")):
        with pytest.raises(SeamirrorError, match="unreachable"):
            foam.calibrate(cov4, bad)
    # a threshold further than the reach from J's mean: no threshold gives the target
    old = foam.EPS_REACH
    try:
        foam.EPS_REACH = 0.05
        with pytest.raises(SeamirrorError, match="unreachable.*J = 0.95") as info:
            foam.calibrate(cov4, target)
        assert "\n" not in str(info.value)
    finally:
        foam.EPS_REACH = old


def test_the_bracket_moves_only_where_the_root_is_outside():
    """[0, 8] where it holds the root (every sea whose own spread dominates: the bits of
    before), doubled up or down past the end the root lies beyond, from one evaluation at
    each end (a rough one: a tenth of the samples)."""
    calls = []

    def f(z):
        calls.append(z)
        return math.erfc(z / 30.0)

    assert foam.z_bracket(lambda z: math.erfc(z), math.erfc(1.3)) == (0.0, 8.0)
    assert foam.z_bracket(f, math.erfc(1.3)) == (32.0, 64.0) and calls == [8, 16, 32, 64]
    assert foam.z_bracket(lambda z: math.erfc(z + 20.0), math.erfc(2.0)) == (-24.0, -8.0)
    # after a bisection whose top end never moved: only that end is checked
    calls.clear()
    assert foam.z_bracket(f, math.erfc(1.3), (0.0, 8.0), (False, True)) == (32.0, 64.0)
    assert calls == [8, 16, 32, 64]
