"""``math.lgamma`` elementwise over NumPy arrays, bit for bit, without a Python call per value.

CPython computes ``math.lgamma`` itself (Modules/mathmodule.c, the same on every platform):
Lanczos' approximation with g = 6.0246800407767296 and N = 13 (Godfrey's coefficients), the
rational sum evaluated by Horner in x below 5 and in 1/x from 5 up, then
log(sum) - g + (x - 0.5) (log(x + g - 0.5) - 1), and exactly 0 at x = 1 and 2. This is the
same sequence of IEEE operations on arrays (tests/test_waves_lgamma.py compares millions of
values with ``math.lgamma``); values below 1 (never met by the spreading function, whose
arguments are s + 1 and 2 s + 1) and non-finite ones go through ``math.lgamma`` itself.
The Mitsuyasu normalisation calls it twice per spectrum sample: the Python loop was half the
cost of building a sea.
"""

from __future__ import annotations

import math

import numpy as np

LANCZOS_G = 6.024680040776729583740234375
LANCZOS_NUM = (
    23531376880.410759688572007674451636754734846804940,
    42919803642.649098768957899047001988850926355848959,
    35711959237.355668049440185451547166705960488635843,
    17921034426.037209699919755754458931112671403265390,
    6039542586.3520280050642916443072979210699388420708,
    1439720407.3117216736632230727949123939715485786772,
    248874557.86205415651146038641322942321632125127801,
    31426415.585400194380614231628318205362874684987640,
    2876370.6289353724412254090516208496135991145378768,
    186056.26539522349504029498971604569928220784236328,
    8071.6720023658162106380029022722506138218516325024,
    210.82427775157934587250973392071336271166969580291,
    2.5066282746310002701649081771338373386264310793408,
)
# x (x + 1) ... (x + 11) expanded: the denominator of the rational sum
LANCZOS_DEN = (
    0.0,
    39916800.0,
    120543840.0,
    150917976.0,
    105258076.0,
    45995730.0,
    13339535.0,
    2637558.0,
    357423.0,
    32670.0,
    1925.0,
    66.0,
    1.0,
)
HORNER_CUTOFF = 5.0


def _horner(x: np.ndarray, coefficients: np.ndarray, step) -> np.ndarray:
    """The numerator and denominator (2, M) of the rational sum at x: (n, d) = step(n, d, x) +
    (a, b) for each row (a, b) of ``coefficients``, from (0, 0). Both in one array, in place:
    the same IEEE operations on every value as two separate loops, half the ufunc calls and no
    temporaries. The first step is the first row itself (0 * x + a and 0 / x + a are a for the
    finite x >= 1 met here)."""
    nd = np.empty((2, x.size))
    nd[:] = coefficients[0][:, None]
    for ab in coefficients[1:]:
        step(nd, x, out=nd)
        nd += ab[:, None]
    return nd


# (a, b) rows in the order each Horner scheme meets them
_SMALL_COEFFICIENTS = np.array([LANCZOS_NUM[::-1], LANCZOS_DEN[::-1]]).T
_LARGE_COEFFICIENTS = np.array([LANCZOS_NUM, LANCZOS_DEN]).T


def _lanczos_sum(x: np.ndarray) -> np.ndarray:
    out = np.empty_like(x)
    small = x < HORNER_CUTOFF
    xs, xl = x[small], x[~small]
    ns, ds = _horner(xs, _SMALL_COEFFICIENTS, np.multiply)  # Horner in x
    nl, dl = _horner(xl, _LARGE_COEFFICIENTS, np.divide)  # Horner in 1 / x
    out[small] = ns / ds
    out[~small] = nl / dl
    return out


def lgamma(x: np.ndarray) -> np.ndarray:
    """``math.lgamma`` of every element (float64), the same bits."""
    x = np.asarray(x, dtype=np.float64)
    flat = x.ravel()
    out = np.empty_like(flat)
    fast = np.isfinite(flat) & (flat >= 1.0)
    xf = flat[fast]
    r = np.log(_lanczos_sum(xf)) - LANCZOS_G
    r = r + (xf - 0.5) * (np.log(xf + LANCZOS_G - 0.5) - 1.0)
    out[fast] = np.where((xf == 1.0) | (xf == 2.0), 0.0, r)
    rest = np.nonzero(~fast)[0]
    if rest.size:
        out[rest] = [_scalar(v) for v in flat[rest].tolist()]
    return out.reshape(x.shape)


def _scalar(v: float) -> float:
    try:
        return math.lgamma(v)
    except (ValueError, OverflowError):  # poles (0, -1, ...): +inf, as the array would hold
        return math.inf
