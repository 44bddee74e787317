"""Reference: the Fresnel equations per polarisation (an independent route to the exact
unpolarised reflectance) and Schlick's approximation, which production does not use."""

from __future__ import annotations

import numpy as np

from ..constants import OPTICS


def fresnel_polarised(cos_i, n: float = OPTICS.water_ior) -> tuple[np.ndarray, np.ndarray]:
    """(R_s, R_p) from the Fresnel equations; their mean equals :func:`fresnel`."""
    c = np.clip(np.asarray(cos_i, dtype=np.float64), 0.0, 1.0)
    ct = np.sqrt(1.0 - (1.0 - c * c) / (n * n))  # cosine of the refracted angle (Snell)
    rs = ((c - n * ct) / (c + n * ct)) ** 2
    rp = ((ct - n * c) / (ct + n * c)) ** 2
    return rs, rp


def schlick(cos_i, n: float = OPTICS.water_ior) -> np.ndarray:
    """Schlick's approximation F0 + (1 - F0)(1 - c)^5, offered as an option only."""
    c = np.clip(np.asarray(cos_i, dtype=np.float64), 0.0, 1.0)
    f0 = ((n - 1.0) / (n + 1.0)) ** 2
    return f0 + (1.0 - f0) * (1.0 - c) ** 5
