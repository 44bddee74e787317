"""Equirectangular HDR panoramas (.hdr, .exr, any float image OpenImageIO reads) -> polar maps.

Panorama convention: column u in [0, 1) from the left edge <-> azimuth (u - 0.5) * 360 deg
clockwise from north (the centre column looks north, u = 0.75 east); row v in [0, 1] from the
top <-> elevation 90 - 180 v deg. ``rotate_deg`` turns the panorama about Z: what it shows at
azimuth a appears at a + rotate_deg. Pixels are linear radiance, R, G, B found by channel name.

Reading and checks live in ``panorama``, area-weighted resampling in ``resample``, the sun
finder in ``sunfind``; this module puts them together.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..constants import POLAR
from ..errors import SeamirrorError
from .panorama import read_panorama, rgb_channels
from .polarmap import PolarEnvMap
from .resample import bilinear_lookup, resample
from .sunfind import find_map_sun, find_sun

__all__ = ["bilinear_lookup", "find_map_sun", "find_sun", "import_panorama", "read_panorama",
           "resample", "rgb_channels"]


def import_panorama(path: str | Path, size: int = POLAR.size, rotate_deg: float = 0.0,
                    k: float = POLAR.k) -> PolarEnvMap:
    """Read, check and resample a panorama into a polar map; sun_direction from ``find_sun``.

    The map's below-horizon texels hold the panorama's own ground; ``build.panorama_map``
    replaces them with the band.
    """
    if not math.isfinite(rotate_deg):
        raise SeamirrorError(f"rotation must be finite, not {rotate_deg!r}")
    pano = read_panorama(path)
    return PolarEnvMap(radiance=resample(pano, size, k, rotate_deg), k=k,
                       sun_direction=find_sun(pano, rotate_deg))
