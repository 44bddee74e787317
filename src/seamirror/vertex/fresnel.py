"""Fresnel reflectance of an air-to-water interface (unpolarised light).

NumPy twins of ``seamirror/gl/shaders/fresnel.glsl``.
"""

from __future__ import annotations

import numpy as np

from ..constants import OPTICS


def _g(c: np.ndarray, n: float) -> np.ndarray:
    return np.sqrt(n * n - 1.0 + c * c)


def fresnel(cos_i, n: float = OPTICS.water_ior) -> np.ndarray:
    """Exact unpolarised reflectance for incidence cosine cos_i in [0, 1] (clamped).

    F = 1/2 ((g - c)/(g + c))^2 (1 + ((c (g + c) - 1)/(c (g - c) + 1))^2), g = sqrt(n^2 - 1 + c^2).
    """
    c = np.clip(np.asarray(cos_i, dtype=np.float64), 0.0, 1.0)
    g = _g(c, n)
    a = (g - c) / (g + c)
    b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
    return 0.5 * a * a * (1.0 + b * b)


def fresnel_dcos(cos_i, n: float = OPTICS.water_ior) -> np.ndarray:
    """dF/dcos_i of :func:`fresnel` (negative: F falls as incidence nears the normal)."""
    c = np.clip(np.asarray(cos_i, dtype=np.float64), 0.0, 1.0)
    g = _g(c, n)
    dg = c / g
    a = (g - c) / (g + c)
    da = ((dg - 1.0) * (g + c) - (g - c) * (dg + 1.0)) / (g + c) ** 2
    num, den = c * (g + c) - 1.0, c * (g - c) + 1.0
    dnum, dden = (g + c) + c * (dg + 1.0), (g - c) + c * (dg - 1.0)
    b = num / den
    db = (dnum * den - num * dden) / (den * den)
    return a * da * (1.0 + b * b) + a * a * b * db
