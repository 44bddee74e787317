"""A polar environment map as data (linear HDR radiance) and the unit of its values.

Arrays are in image order (row 0 = north, see ``mapping``); GL upload flips them.
Map radiance unit: 1.0 = KCD_PER_UNIT kcd/m^2 of luminance, chosen so that exposure 1 through
``tonemap.tone_map`` shows a clear day sky at mid grey-blue, not white.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import LIMITS, POLAR
from ..errors import SeamirrorError

# Luminance of map value 1.0, kcd/m^2 (a clear sky's zenith at sun elevation 45 deg is ~7).
KCD_PER_UNIT = 20.0
CD_PER_UNIT = KCD_PER_UNIT * 1000.0  # the same, cd/m^2


@dataclass
class PolarEnvMap:
    radiance: np.ndarray  # (N, N, 3) float32, linear, image order
    k: float = POLAR.k
    sun_direction: np.ndarray | None = None  # unit vector to the sun (an HDRI's brightest spot)
    classic_rgba: np.ndarray | None = None  # (N, N, 4) uint8 as stored, read from an 8-bit file
    # (3,) linear mean radiance of a sun disc that is NOT in the texels (map units): renderers
    # draw it analytically; None when the disc is in the texels or there is no sun
    sun_radiance: np.ndarray | None = None
    # angular radius (radians) of that analytic disc: None = the sun's (0.2665 deg); the
    # atmosphere sky sets it, and at night its "sun" is the moon (0.245..0.279 deg)
    disc_radius: float | None = None
    # when that disc is the moon: the unit direction toward the sun, which lights its phase
    # (renderers may shade the crescent; sun_radiance stays the whole disc's mean radiance,
    # so a disc drawn whole carries the moon's light exactly); None: a fully lit disc
    disc_lit_from: np.ndarray | None = None
    # (rows, 3) linear radiance (map units) of that analytic disc's horizontal strips of equal
    # height, lower limb first: near the horizon the air reddens and dims its lower part (each
    # strip's mean above the sea horizon, 0 below it); None: the whole disc at sun_radiance
    disc_rows: np.ndarray | None = None
    # (M, 6) float32 point sources painted into the texels (``polar.points``): unit direction
    # and energy (map units x sr); renderers may draw them as points from a map without them
    stars: np.ndarray | None = None

    @property
    def size(self) -> int:
        return int(self.radiance.shape[0])


def check_size(size: int) -> int:
    """The edge of a map to build, an integer in LIMITS.map_size_min..map_size_max."""
    lo, hi = LIMITS.map_size_min, LIMITS.map_size_max
    if not (isinstance(size, (int, np.integer)) and lo <= size <= hi):
        raise SeamirrorError(f"map size must be an integer in {lo}..{hi}, not {size!r}")
    return int(size)
