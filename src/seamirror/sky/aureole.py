"""The circumsolar aureole in a polar map's texels: the aerosol's narrow forward lobe near the
sun (or moon), at each texel's own angle from it.

The sky-view table (``atmosphere.Atmosphere.sky_view``) is too coarse near a light to hold the
lobe (its rows are 0.9 deg apart at 10 deg up), so it holds the lobe flat inside
``atmosphere.AUREOLE_CONE``; here each texel inside that cone gets the rest: the lobe's excess
``aerosol_peak_excess(cos gamma)`` (exact per texel) times the aerosol's phase-free single
scattering ``aureole_source`` (smooth, interpolated from its table). Continuous at the cone's
edge, where the excess is 0.
"""

from __future__ import annotations

import math

import numpy as np

from ..polar import mapping
from ..polar.envmap import CD_PER_UNIT
from .atmosphere import AUREOLE_CONE, SUN_RADIUS, Atmosphere, _bilinear, aerosol_peak_excess


def cone_box(n: int, k: float, light: np.ndarray, cone: float) -> tuple[slice, slice]:
    """Rows and columns of the map's texels that can lie within ``cone`` of ``light``."""
    col, row = mapping.uv_to_pixel(mapping.polar_uv(light, k), n)
    theta = math.acos(float(np.clip(light[2], -1.0, 1.0)))
    far = min(theta + cone, math.pi)
    stretch = far / math.sin(far) if math.sin(far) > 1e-6 else 1.0 / max(k, 1e-6)
    half = int(math.ceil(cone * n * k * max(stretch, 1.0))) + 2
    r0, c0 = int(round(float(row))), int(round(float(col)))
    return slice(max(r0 - half, 0), min(r0 + half + 1, n)), slice(
        max(c0 - half, 0), min(c0 + half + 1, n)
    )


def aureole_radiance(
    atm: Atmosphere,
    dirs: np.ndarray,
    light: np.ndarray,
    light_elevation_deg: float,
    disc_radius: float = SUN_RADIUS,
    source: np.ndarray | None = None,
) -> np.ndarray:
    """Linear sRGB cd/m^2 (..., 3) of the aureole's excess along unit ``dirs`` (above the
    horizon) for a light of the sun's spectrum and irradiance at ``light`` (unit vector);
    ``source``: the aerosol's phase-free single scattering to use (default ``atm``'s)."""
    # behind the disc (which hides it) the lobe is held at its value at the limb, so that
    # bilinear lookups at the limb see no dip
    cos_g = np.clip(dirs @ np.asarray(light, float), -1.0, math.cos(disc_radius))
    excess = aerosol_peak_excess(cos_g, atm.p)
    if source is None:
        source = atm.aureole_source(light_elevation_deg)
    source = source.astype(np.float64)
    el = np.arcsin(np.clip(dirs[..., 2], 0.0, 1.0))
    light_az = math.atan2(light[0], light[1])
    rel = np.abs((np.arctan2(dirs[..., 0], dirs[..., 1]) - light_az + np.pi) % (2 * np.pi) - np.pi)
    s = _bilinear(source, np.sqrt(el / (0.5 * np.pi)), np.sqrt(rel / np.pi))
    return s * excess[..., None]


def add_aureole(
    radiance: np.ndarray,
    k: float,
    computed: np.ndarray,
    dirs: np.ndarray,
    atm: Atmosphere,
    light: np.ndarray,
    light_elevation_deg: float,
    scale: float = 1.0,
    source: np.ndarray | None = None,
) -> None:
    """Add the aureole of a light at unit ``light`` to the map's ``computed`` texels (map
    units, in place); ``scale``: the light's irradiance over the sun's (the moon);
    ``source``: as ``aureole_radiance``'s."""
    n = radiance.shape[0]
    rows, cols = cone_box(n, k, light, AUREOLE_CONE)
    box = computed[rows, cols] & (dirs[rows, cols] @ light >= math.cos(AUREOLE_CONE))
    if not box.any():
        return
    d = dirs[rows, cols][box]
    extra = aureole_radiance(atm, d, light, light_elevation_deg, source=source) * (
        scale / CD_PER_UNIT
    )
    patch = radiance[rows, cols]
    patch[box] += np.maximum(extra, 0.0).astype(radiance.dtype)
    radiance[rows, cols] = patch
