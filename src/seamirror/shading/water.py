"""Light scattered up from the water body, in linear radiance."""

from __future__ import annotations

import numpy as np

from ..envmap.mapping import texel_directions, texel_solid_angle


def water_radiance(radiance: np.ndarray, albedo, k: float) -> np.ndarray:
    """W = albedo x the cosine-weighted mean radiance of the sky above the horizon (linear map
    units; the classic pipeline's ``water_colour`` is the same in display values)."""
    n = radiance.shape[0]
    d = texel_directions(n, k)
    w = texel_solid_angle(n, k) * np.clip(d[..., 2], 0.0, None)
    mean = (np.asarray(radiance, np.float64) * w[..., None]).sum(axis=(0, 1)) / w.sum()
    return np.asarray(albedo, np.float64) * mean
