"""The physically based sky (``atmosphere``) as a finished polar map: sun, moon, night glow.

Per map: one sky-view table for the sun (skipped below SUN_NEGLIGIBLE_DEG) and one for the moon
when it is up, looked up per texel at (elevation, azimuth from the light), its rows and columns
suited to the map (``view_rows``: the atmosphere's 64 at 1024 texels and above); plus the natural
night-sky glow and, optionally, the stars; then the below-horizon band. Units: map 1.0 =
KCD_PER_UNIT kcd/m^2, as every map.

The analytic disc (``PolarEnvMap.sun_direction`` / ``sun_radiance`` / ``disc_radius``) is the
sun while any of it is above the horizon, else the moon while it is up: renderers draw one
disc and one glitter. The other one, when up, is painted into the texels (a daytime moon; the
sun never needs it since it outshines the moon). The moon's ``sun_radiance`` is the whole
disc's mean radiance (illuminance over the disc's solid angle), so its light is right when it
is drawn whole; ``disc_lit_from`` (the sun's direction) lets a renderer shade its phase. A
daytime moon in the texels is whole.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
from collections import OrderedDict
from datetime import datetime

import numpy as np

from ..astro.moon import MoonPosition, moon_position
from ..constants import POLAR
from ..fieldcheck import check_sun, check_turbidity
from ..polar.below import apply_below
from ..polar.disc import add_sun_disc
from ..polar.envmap import CD_PER_UNIT, PolarEnvMap, check_size
from ..polar.mapping import direction, texel_directions
from . import atmosphere_tables as tables
from .atmosphere import DEFAULT, SIZES, SUN_RADIUS, Atmosphere, atmosphere, atmosphere_at
from .aureole import add_aureole
from .starlight import add_stars

# Below this sun elevation its scattered light is under 1 % of the night glow: not computed.
SUN_NEGLIGIBLE_DEG = -20.0
# The moon lights the sky while it is higher than this (its twilight is negligible).
MOON_MIN_ELEVATION_DEG = -2.0
# texels computed below the horizon ring (bilinear lookups there reach 1 texel out)
RING_TEXELS = 3.0


def view_rows(n: int) -> int:
    """Rows (and columns) of the sky-view table for an n x n map: the atmosphere's 64 for the
    default 1024 map and larger ones, in proportion below it, at least 32. The table's error
    is its steps along each ray's (1.2 % of luminance at the 99th percentile against one with
    twice the rows, columns and steps), not its rows: a 512 map's 32 x 32 table has the same
    (``tests/test_atmosphere_view_size.py``) for a quarter of the work."""
    full = SIZES.view_el
    return int(min(full, max(VIEW_ROWS_MIN, round(full * n / 1024))))


VIEW_ROWS_MIN = 32


@functools.lru_cache(maxsize=8)
def view_atmosphere(turbidity: float, rows: int, observer_m: float | None = None) -> Atmosphere:
    """The atmosphere seen from ``observer_m`` (``_observer``) with a sky-view table of
    ``rows`` x ``rows`` (its own aureole sources; the precomputed tables shared). The
    atmosphere itself at its own size."""
    atm = _observer(turbidity, observer_m)
    if rows == atm.sizes.view_el and rows == atm.sizes.view_az:
        return atm
    view = copy.copy(atm)
    view.sizes = dataclasses.replace(atm.sizes, view_el=rows, view_az=rows)
    view._aureole_source = {}
    return view


@functools.lru_cache(maxsize=4)
def _texel_coords(n: int, k: float, rows: int = SIZES.view_el):
    """Texel directions (n, n, 3); the texels the sky is computed for (the upper hemisphere and
    a ring of RING_TEXELS below the horizon, which get the horizon's value: the below band's
    bilinear samples at the horizon then never mix in black; the band overwrites the rest);
    for those, the sky-view row index and weight and the azimuth (radians, float32)."""
    d = texel_directions(n, k)
    theta_ring = 0.5 * np.pi + RING_TEXELS / (n * k)
    up = d[..., 2] >= math.cos(theta_ring)
    du = d[up]
    el = np.arcsin(np.clip(du[:, 2], 0.0, 1.0))
    row = np.sqrt(el / (0.5 * np.pi)) * (rows - 1)  # the table's rows: el ~ v^2
    r0 = np.minimum(row.astype(np.intp), rows - 2)
    wr = (row - r0).astype(np.float32)[:, None]
    az = np.arctan2(du[:, 0], du[:, 1]).astype(np.float32)
    for a in (d, up, r0, wr, az):
        a.flags.writeable = False
    return d, up, r0, wr, az


LOOKUP_TEXELS_PER_PASS = 16_000  # _lookup's texels per pass: its arrays stay in the cache
# the column weights of the last few (texels, light azimuth, columns): a sample's sea-level map
# and its eye sky look the sun (and the moon) up at the same texels and azimuth
LOOKUP_WEIGHTS_KEPT = 4
_LOOKUP_WEIGHTS: OrderedDict = OrderedDict()


def _column_weights(coords, light_az_deg: float, nc: int):
    """(base, wc, 1 - wc, wr, 1 - wr) of a lookup: each texel's flat index of its top-left
    table entry, its column weights (float64, as ``col - c0`` promotes them) and its row
    weights (float32 ``wr`` and ``1 - wr``, as float64: exact), for a light at this azimuth.
    Kept for the last LOOKUP_WEIGHTS_KEPT (the coords held with them, so that their ``id``
    names them)."""
    key = (id(coords), float(light_az_deg), nc)
    hit = _LOOKUP_WEIGHTS.get(key)
    if hit is not None and hit[0] is coords:
        _LOOKUP_WEIGHTS.move_to_end(key)
        return hit[1]
    _, _, r0, wr, az = coords
    light = np.float32(math.radians(light_az_deg))
    rel = np.abs((az - light + np.float32(np.pi)) % np.float32(2 * np.pi) - np.float32(np.pi))
    col = np.sqrt(rel * np.float32(1 / np.pi)) * np.float32(nc - 1)
    c0 = np.minimum(col.astype(np.intp), nc - 2)
    wc = col - c0
    row = wr[:, 0]
    weights = (r0 * nc + c0, wc, 1 - wc, row.astype(np.float64), (1 - row).astype(np.float64))
    for a in weights:
        a.flags.writeable = False
    _LOOKUP_WEIGHTS[key] = (coords, weights)
    while len(_LOOKUP_WEIGHTS) > LOOKUP_WEIGHTS_KEPT:
        _LOOKUP_WEIGHTS.popitem(last=False)
    return weights


def _lookup(table: np.ndarray, coords, light_az_deg: float) -> np.ndarray:
    """Bilinear sky-view samples (M, 3) of the computed texels for a light at this azimuth
    (float64), a block of texels and one channel at a time: each value the same operations as
    the sample written out in one pass (the table's float32 entries taken as float64 first,
    exactly as the products with the float64 weights promote them; per channel, so that every
    operation runs over a contiguous row of texels instead of rows of 3). Each table entry is
    gathered with its right-hand neighbour as one 16-byte pair: two gathers a texel and
    channel instead of four."""
    nc = table.shape[1]
    base, wc, wc1, wr, wr1 = _column_weights(coords, light_az_deg, nc)
    planes = np.ascontiguousarray(table.reshape(-1, 3).T, dtype=np.float64)  # (3, R * C)
    # (entry, the next one): a row's last entry pairs with the next row's first, never read
    # (c0 + 1 <= C - 1)
    pairs = np.zeros((3, planes.shape[1], 2))
    pairs[:, :, 0] = planes
    pairs[:, :-1, 1] = planes[:, 1:]
    paired: np.ndarray = pairs.view(np.complex128)[..., 0]  # (3, R * C): a pair a 16-byte item
    m, block = len(base), LOOKUP_TEXELS_PER_PASS
    out = np.empty((3, m))
    top_pair, bottom_pair = np.empty(block, np.complex128), np.empty(block, np.complex128)
    top, right, bottom = np.empty(block), np.empty(block), np.empty(block)
    for i in range(0, m, block):
        b = slice(i, i + block)
        at = base[b]
        n = len(at)
        below = at + nc
        a0, a1, r0, r1 = wc1[b], wc[b], wr1[b], wr[b]
        t, u, v, tp, bp = top[:n], right[:n], bottom[:n], top_pair[:n], bottom_pair[:n]
        for c in range(3):
            # top = t00 (1 - wc) + t01 wc; bottom likewise; top (1 - wr) + bottom wr
            np.take(paired[c], at, out=tp)
            np.take(paired[c], below, out=bp)
            tf, bf = tp.view(np.float64), bp.view(np.float64)
            np.multiply(tf[0::2], a0, out=t)
            np.multiply(tf[1::2], a1, out=u)
            t += u
            np.multiply(bf[0::2], a0, out=v)
            np.multiply(bf[1::2], a1, out=u)
            v += u
            t *= r0
            v *= r1
            np.add(t, v, out=out[c, b])
    return out.T


@functools.lru_cache(maxsize=4)
def _computed_texels(n: int, k: float, rows: int) -> np.ndarray:
    """The flat indices of ``_texel_coords``' computed texels (its mask's, in its order)."""
    out = np.flatnonzero(_texel_coords(n, k, rows)[1])
    out.flags.writeable = False
    return out


def _fill(rad: np.ndarray, texels: np.ndarray, light: np.ndarray) -> None:
    """rad[computed] = max(light, 0) / CD_PER_UNIT (float64, cast to the map's float32 as
    that assignment casts), a channel at a time from ``_lookup``'s channel planes: every
    operation over a contiguous row of texels (8 ms -> 2 ms a map)."""
    planes = np.ascontiguousarray(light.T)  # (3, M): the lookup's own layout, no copy
    flat = rad.reshape(-1, 3)
    row = np.empty(planes.shape[1])
    scale = np.float32(1.0 / CD_PER_UNIT)
    for c in range(3):
        np.maximum(planes[c], 0.0, out=row)
        row *= scale
        flat[texels, c] = row


def _observer(turbidity: float, observer_m: float | None):
    """The atmosphere seen from ``observer_m`` (None: its default observer, 10 m up)."""
    return atmosphere(turbidity) if observer_m is None else atmosphere_at(turbidity, observer_m)


def _observer_key(observer_m: float | None) -> float | None:
    """None for the default observer's height too: the atmosphere seen from 10 m is the
    default one (the same numbers), so the eye's lowest grid height shares the sea-level
    map's tables instead of computing them again."""
    if observer_m is not None and float(observer_m) == DEFAULT.observer_height_m:
        return None
    return observer_m


@dataclasses.dataclass(frozen=True)
class _Tables:
    """What a map takes from its observer's atmosphere for one sun (and moon): the sky-view
    tables (night glow included), the glow's first entry, the sun's aureole source."""

    sun: np.ndarray
    moon: np.ndarray | None
    glow: np.ndarray
    aureole: np.ndarray | None

    def blend(self, other: _Tables, w: float) -> _Tables:
        """(1 - w) self + w other, as a + w (b - a) in each table's own precision. The map is
        linear in its tables (lookups, aureole and below band are weighted sums), so the map
        of the blend is the blend of the two maps, built once."""

        def mix(a, b):
            if a is None or b is None:
                return None
            return (a + a.dtype.type(w) * (b - a)).astype(a.dtype)

        return _Tables(
            mix(self.sun, other.sun),
            mix(self.moon, other.moon),
            mix(self.glow, other.glow),
            mix(self.aureole, other.aureole),
        )


def _tables(t: float, sun_el, moon, view_n: int, observer_m: float | None) -> _Tables:
    """The tables of a map of this sun (elevation rounded, None: negligible) and moon (None:
    down), seen from ``observer_m``."""
    observer_m = _observer_key(observer_m)
    sun = _sky_view(t, sun_el, view_n, observer_m)  # (fills the aureole source read below)
    moon_view = None if moon is None else _sky_view(t, round(moon.elevation, 6), view_n, observer_m)
    aureole = None
    if sun_el is not None:
        aureole = view_atmosphere(t, view_n, observer_m).aureole_source(sun_el)
    return _Tables(sun, moon_view, _sky_view(t, None, view_n, observer_m)[0, 0], aureole)


@functools.lru_cache(maxsize=16)
def _sky_view(
    turbidity: float,
    elevation_deg: float | None,
    rows: int = SIZES.view_el,
    observer_m: float | None = None,
) -> np.ndarray:
    """The sky-view table (float32 cd/m^2, ``rows`` x ``rows``) of a light of the sun's
    spectrum at this elevation, with the night glow added (None: the glow alone), seen from
    ``observer_m``."""
    atm = view_atmosphere(turbidity, rows, observer_m)
    glow = atm.night_glow()[:, None, :]
    if elevation_deg is None:
        table = np.broadcast_to(glow, (glow.shape[0], atm.sizes.view_az, 3))
    else:
        table = atm.sky_view(elevation_deg) + glow
    table = np.ascontiguousarray(table, dtype=np.float32)
    table.flags.writeable = False
    return table


def moon_disc_radiance(turbidity: float, moon: MoonPosition) -> np.ndarray:
    """Linear sRGB mean radiance (3,) of the moon's disc seen from the sea, cd/m^2: its
    illuminance (sun-coloured) over its solid angle, times the atmosphere's transmittance."""
    atm = atmosphere(turbidity)
    omega = 2.0 * math.pi * (1.0 - math.cos(math.radians(moon.angular_radius_deg)))
    white = tables.spectrum_to_srgb(atm.solar) / tables.spectrum_luminance(atm.solar)
    return moon.illuminance_lx * white * atm.transmittance_rgb(moon.elevation) / omega


def atmosphere_map(
    sun_azimuth_deg: float,
    sun_elevation_deg: float,
    turbidity: float = 3.0,
    size: int = POLAR.size,
    below=None,
    k: float = POLAR.k,
    moon: MoonPosition | None = None,
    when: datetime | None = None,
    stars: bool = False,
    lat_deg: float = 0.0,
    lon_deg: float = 0.0,
    disc: bool = False,
    observer_height_m: float | None = None,
    blend: tuple[float, float] | None = None,
) -> PolarEnvMap:
    """The clear-sky atmosphere for this sun (and moon), polar layout, below band filled in.

    ``moon``: a ``moon.MoonPosition``, or None with ``when`` (and lat/lon) to place it, or
    neither for no moon. ``stars``: add the catalogue's stars (needs ``when``).
    ``disc=True`` paints the analytic disc (sun or moon) into the texels too, for a map file
    that stands alone (``sun_radiance`` is then None, as for ``preetham_map.sky_map``).
    ``observer_height_m``: the sky seen from this high above the sea (None: from 10 m).
    ``blend`` (height_m, w): the sky-view tables seen from ``observer_height_m`` and from
    height_m blended, (1 - w) a + w b, for the sky between two grid heights
    (``sky.environment.eye_sky``): the blend of the two maps, built once (its disc and other
    fields are ``observer_height_m``'s).
    """
    n = check_size(size)
    check_sun(sun_azimuth_deg, sun_elevation_deg)
    t = check_turbidity(turbidity)
    if moon is None and when is not None:
        moon = moon_position(when, lat_deg, lon_deg)
    view_n = view_rows(n)
    atm = view_atmosphere(t, view_n, _observer_key(observer_height_m))
    coords = _texel_coords(n, k, view_n)
    dirs, computed = coords[0], coords[1]
    sun_el = round(sun_elevation_deg, 6) if sun_elevation_deg > SUN_NEGLIGIBLE_DEG else None
    if moon is not None and moon.elevation <= MOON_MIN_ELEVATION_DEG:
        moon = None  # set: it lights neither the sky nor the sea
    seen = _tables(t, sun_el, moon, view_n, observer_height_m)
    if blend is not None:
        seen = seen.blend(_tables(t, sun_el, moon, view_n, blend[0]), blend[1])
    light = _lookup(seen.sun, coords, sun_azimuth_deg)
    if moon is not None and seen.moon is not None:
        scale = np.float32(moon.illuminance_lx / tables.spectrum_luminance(atm.solar))
        moon_sky = _lookup(seen.moon, coords, moon.azimuth)
        light += scale * (moon_sky - seen.glow)  # glow once
    star_list: np.ndarray | None = None
    rad = np.zeros((n, n, 3), np.float32)
    _fill(rad, _computed_texels(n, k, view_n), light)
    sun = direction(sun_azimuth_deg, sun_elevation_deg)
    if sun_el is not None:  # the aerosol's forward lobe at each texel's own angle (the sun's:
        # the moon's aureole is left out, so a night frame shows its phase)
        add_aureole(rad, k, computed, dirs, atm, sun, sun_el, source=seen.aureole)
    if stars and when is not None:
        star_list = add_stars(rad, k, when, lat_deg, lon_deg, atm)
    rad = apply_below(rad, k, below, dirs)
    # the analytic disc: the sun, or once it has set the moon
    disc_dir = sun
    strips, mean = atm.sun_disc_rows(sun_elevation_deg)
    disc_rgb = np.maximum(mean / CD_PER_UNIT, 0.0)
    rows: np.ndarray | None = np.maximum(strips / CD_PER_UNIT, 0.0).astype(np.float32)
    disc_r, lit_from = SUN_RADIUS, None
    if moon is not None:
        moon_dir = direction(moon.azimuth, moon.elevation)
        moon_rgb = np.maximum(moon_disc_radiance(t, moon), 0.0) / CD_PER_UNIT
        moon_r = math.radians(moon.angular_radius_deg)
        if sun_elevation_deg > -math.degrees(SUN_RADIUS):  # a daytime moon, in the texels
            add_sun_disc(rad, k, moon_dir, moon_rgb, radius=moon_r)
        else:  # the night's analytic disc is the moon
            disc_dir, disc_rgb, disc_r, lit_from = moon_dir, moon_rgb, moon_r, sun
            rows = None  # the moon: one radiance (its phase is the renderers')
    radiance: np.ndarray | None = disc_rgb.astype(np.float32)
    if disc:
        add_sun_disc(rad, k, disc_dir, disc_rgb, radius=disc_r)
        radiance = lit_from = rows = None
    return PolarEnvMap(
        radiance=rad.astype(np.float32, copy=False),
        k=k,
        sun_direction=disc_dir,
        sun_radiance=radiance,
        disc_radius=disc_r,
        disc_lit_from=lit_from,
        disc_rows=rows,
        stars=star_list,
    )
