"""The scene's water body: W (linear, map units) for the pipelines that shade in radiance."""

from __future__ import annotations

import numpy as np

from ..scene import Sea
from ..shading.water import water_radiance
from .lighting import case1_water, sky_transmitted, sun_transmitted


def water_light(
    sea: Sea,
    radiance: np.ndarray,
    k: float,
    sun_direction: np.ndarray | None = None,
    sun_radiance: np.ndarray | None = None,
    sun_solid_angle: float = 0.0,
) -> np.ndarray:
    """W (3,): ``sea.water`` "case1" lit by the map's sky and the analytic disc (direction,
    mean radiance in map units, solid angle; None when the disc is in the texels or absent);
    "albedo": ``sea.water_albedo`` x the sky's cosine-weighted mean (the fixed model)."""
    if sea.water == "albedo":
        return water_radiance(radiance, sea.water_albedo, k)
    light = sky_transmitted(radiance, k) + sun_transmitted(
        sun_direction, sun_radiance, sun_solid_angle
    )
    return case1_water(sea.chlorophyll_mg_m3, light)
