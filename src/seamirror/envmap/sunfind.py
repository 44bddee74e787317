"""Finding the sun of a panorama or of a polar map: the brightest compact region."""

from __future__ import annotations

import math

import numpy as np

from ..constants import POLAR
from . import mapping
from .below import LUMA

# A sun: pixels within SUN_SEARCH_DEG of the brightest upper-hemisphere pixel and above
# SUN_THRESHOLD of its luminance, only if that peak exceeds SUN_MIN_CONTRAST x the mean sky.
SUN_SEARCH_DEG = 3.0
SUN_THRESHOLD = 0.5
SUN_MIN_CONTRAST = 50.0


def find_sun(pano: np.ndarray, rotate_deg: float = 0.0) -> np.ndarray | None:
    """Unit direction of the panorama's sun (radiance-weighted centroid), or None if none."""
    h, w, _ = pano.shape
    upper = pano[: h // 2] @ LUMA
    el = 90.0 - 180.0 * (np.arange(h // 2) + 0.5) / h
    cos_el = np.cos(np.radians(el))[:, None]
    mean = float((upper * cos_el).sum() / (cos_el.sum() * w))
    j, i = np.unravel_index(np.argmax(upper), upper.shape)
    peak = float(upper[j, i])
    if peak <= 0.0 or peak < SUN_MIN_CONTRAST * mean:
        return None
    dj = int(math.ceil(SUN_SEARCH_DEG / 180.0 * h)) + 1  # rows of the search cap
    rows = slice(max(j - dj, 0), min(j + dj + 1, h // 2))
    az = ((np.arange(w) + 0.5) / w - 0.5) * 360.0 + rotate_deg
    dirs = mapping.direction(*np.broadcast_arrays(az[None, :], el[rows, None]))
    peak_dir = mapping.direction(az[i], el[j])
    return _centroid(dirs, upper[rows], cos_el[rows], peak_dir, peak)


def _centroid(dirs: np.ndarray, lum: np.ndarray, weight: np.ndarray, peak_dir: np.ndarray,
              peak: float) -> np.ndarray:
    """Radiance-weighted mean direction of the bright texels near the peak (the sun)."""
    near = dirs @ peak_dir >= math.cos(math.radians(SUN_SEARCH_DEG))
    wgt = np.where(near & (lum >= SUN_THRESHOLD * peak), lum * weight, 0.0)
    c = (dirs * wgt[..., None]).sum(axis=tuple(range(dirs.ndim - 1)))
    return c / np.linalg.norm(c)


def find_map_sun(radiance: np.ndarray, k: float = POLAR.k) -> np.ndarray | None:
    """The sun of a polar map (same rule as :func:`find_sun`), or None if it has none."""
    n = radiance.shape[0]
    dirs = mapping.texel_directions(n, k)
    weight = mapping.texel_solid_angle(n, k) * (dirs[..., 2] > 0)
    lum = (radiance @ LUMA) * (weight > 0)
    mean = float((lum * weight).sum() / weight.sum())
    j, i = np.unravel_index(np.argmax(lum), lum.shape)
    peak = float(lum[j, i])
    if peak <= 0.0 or peak < SUN_MIN_CONTRAST * mean:
        return None
    return _centroid(dirs, lum, weight, dirs[j, i], peak)
