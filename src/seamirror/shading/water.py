"""The fixed model of the water body's light: W = albedo x the cosine-weighted mean of the sky
above the horizon, in linear radiance (modern and reference with ``[sea] water = "albedo"``)
or display values (classic, spheremap). Case-1 water from its optics is ``seamirror.water``."""

from __future__ import annotations

import functools

import numpy as np

from ..polar.mapping import texel_directions, texel_solid_angle


def sky_cosine_mean(image: np.ndarray, k: float) -> np.ndarray:
    """The cosine-weighted mean over the upper hemisphere of a polar-map image (N, N[, C])
    (radiance: irradiance / pi; the texels below the horizon weigh nothing)."""
    w, total = _cosine_weights(image.shape[0], k)
    return np.tensordot(w, np.asarray(image, np.float64), axes=([0, 1], [0, 1])) / total


@functools.lru_cache(maxsize=8)
def _cosine_weights(n: int, k: float) -> tuple[np.ndarray, float]:
    # a map's weights depend on its size alone: computed once, not per sky (~40 ms at 1024^2)
    d = texel_directions(n, k)
    w = texel_solid_angle(n, k) * np.clip(d[..., 2], 0.0, None)
    w.flags.writeable = False
    return w, w.sum()


def water_radiance(radiance: np.ndarray, albedo, k: float) -> np.ndarray:
    """W in linear map units (3,); :func:`water_colour` is the same in display values."""
    return np.asarray(albedo, np.float64) * sky_cosine_mean(radiance[..., :3], k)


def water_colour(env_rgba: np.ndarray, albedo, k: float) -> tuple[float, float, float]:
    """W = albedo x the cosine-weighted mean display colour of the sky above the horizon: light
    scattered up from deep water, as bright as the sky that lights it (display space, like the
    rest of the 8-bit pipelines: classic and spheremap)."""
    mean = sky_cosine_mean(env_rgba[..., :3] / 255.0, k)
    r, g, b = (float(c) for c in np.clip(np.asarray(albedo) * mean, 0.0, 1.0))
    return r, g, b
