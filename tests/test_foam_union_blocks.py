"""The whitecaps' calibration evaluates its Monte Carlo unions a block of rows and a channel at
a time in place (``foam._union_below``, ``foam._union_scaled``): the same bits as the plain
``_union(below(...))`` and ``_union(d * w)``, at every threshold, fading, block size and
sample count (a last block shorter than the rest included)."""

from __future__ import annotations

import numpy as np
import pytest

from seamirror.shading import foam


def _mu(samples: int) -> tuple[np.ndarray, np.ndarray]:
    cov4 = np.array(
        [
            [0.04, 0.03, 0.02, 0.01],
            [0.03, 0.04, 0.03, 0.02],
            [0.02, 0.03, 0.04, 0.03],
            [0.01, 0.02, 0.03, 0.04],
        ]
    )
    sigma_m = np.sqrt(np.diag(cov4))
    chol = np.linalg.cholesky(cov4)
    return 1.0 + foam._normals(samples) @ chol.T, sigma_m


@pytest.mark.parametrize("samples", [50_000, 5_000, 4_097, 1])
def test_blocked_union_below_is_the_plain_one_bit_for_bit(samples, monkeypatch):
    mu, sigma_m = _mu(samples)
    for block in (foam.UNION_BLOCK, 1000, 7):
        monkeypatch.setattr(foam, "UNION_BLOCK", block)
        for z in (-3.0, -0.2, 0.0, 0.7, 1.9, 2.6, 4.4, 30.0):
            eps = 1.0 - z * sigma_m
            want = foam._union(foam.below(eps, mu, 0.03))
            got = foam._union_below(eps, mu, 0.03)
            assert np.float64(got).tobytes() == np.float64(want).tobytes(), (block, z)
            kept = foam._union_below(eps, mu, 0.03, np.ascontiguousarray(mu.T))
            assert kept == got


@pytest.mark.parametrize("samples", [50_000, 4_097])
def test_scaled_union_is_the_plain_one_bit_for_bit(samples):
    mu, sigma_m = _mu(samples)
    w = foam.below(1.0 - 2.1 * sigma_m, mu, 0.03)
    planes = np.ascontiguousarray(w.T)
    for tau in (0.02, 0.5, 1.6, 9.0, 200.0):
        d = foam.decay_weights(foam.FOAM, tau)
        want = foam._union(d * w)
        assert np.float64(foam._union_scaled(d, planes)).tobytes() == np.float64(want).tobytes()


def test_the_calibration_is_the_one_from_the_plain_unions(monkeypatch):
    """The whole calibration (thresholds, exponents, fading) with the blocked coverage is the
    one the plain expression gives."""
    cov4 = np.diag([0.02, 0.018, 0.015, 0.012]) + 0.005
    fast = foam.calibrate(cov4, 0.01)
    plain = lambda eps, mu, s, planes=None: foam._union(foam.below(eps, mu, s))  # noqa: E731
    monkeypatch.setattr(foam, "_union_below", plain)
    monkeypatch.setattr(foam, "_union_scaled", lambda d, planes: foam._union(d * planes.T))
    slow = foam.calibrate(cov4, 0.01)
    assert fast.z == slow.z and fast.decay_s == slow.decay_s
    assert fast.eps.tobytes() == slow.eps.tobytes() and fast.union == slow.union
    assert fast.coverage == slow.coverage and fast.reflectance == slow.reflectance
