"""The scene's water body: W (linear, map units) for the pipelines that shade in radiance."""

from __future__ import annotations

import numpy as np

from ..constants import OPTICS
from ..polar.envmap import PolarEnvMap
from ..scene import Sea
from ..shading.glint import disc_solid_angle
from ..shading.water import sky_cosine_mean, water_radiance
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


LUMA = np.array([0.2126, 0.7152, 0.0722])  # linear sRGB luminance weights


def scene_water(sea: Sea, env: PolarEnvMap) -> np.ndarray:
    """W (3,) of the scene's water under the map ``env`` and its analytic disc, if any."""
    disc = env.sun_radiance is not None and env.sun_direction is not None
    return water_light(
        sea,
        env.radiance,
        env.k,
        env.sun_direction if disc else None,
        env.sun_radiance if disc else None,
        disc_solid_angle(env.disc_radius or OPTICS.sun_radius_rad),
    )


def metered_albedo(sea: Sea, env: PolarEnvMap) -> tuple[float, float, float]:
    """The albedo the exposure meter takes for the water body (it models W as albedo x the
    sky's mean): ``water_albedo`` itself, or for case-1 water the grey albedo whose W has the
    case-1 W's luminance."""
    if sea.water == "albedo":
        return tuple(float(c) for c in sea.water_albedo)
    sky = float(sky_cosine_mean(env.radiance[..., :3], env.k) @ LUMA)
    g = float(scene_water(sea, env) @ LUMA) / sky if sky > 0.0 else 0.0
    return g, g, g
