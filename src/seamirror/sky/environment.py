"""The scene's environment map: the user's map file, or the built-in sky model its ``[sky]``
names. The one place that decides between them (``inputs`` for rendering and
``seamirror envmap`` for a map file both call :func:`scene_environment`).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..astro.moon import moon_position
from ..fieldcheck import parse_utc
from ..polar.below import BelowParams
from ..polar.envmap import PolarEnvMap
from ..polar.mapfile import load_polar_map
from ..polar.mapping import direction
from ..progress import ProgressFn
from ..scene import Sky, Sun
from .atmosphere import DEFAULT
from .atmosphere_map import atmosphere_map
from .preetham_map import sky_map


def scene_environment(sun: Sun, sky: Sky, on_progress: ProgressFn | None = None) -> PolarEnvMap:
    """The polar map of this sun and sky: ``sky.env_path`` read (its sun, when it names none,
    is ``sun``), else the built-in ``sky.model`` without the sun's disc in its texels (a
    renderer draws it analytically, sharper than any texel; ``polar.mapfile`` puts it in files).

    Built-in skies are cached (a few per process) and read-only, so sessions of the same sky
    share one; with ``on_progress`` (rows done, rows) the sky is built afresh and writable.
    """
    if sky.env_path:
        env = load_polar_map(sky.env_path)
        if env.sun_direction is None:
            env.sun_direction = direction(sun.azimuth_deg, sun.elevation_deg)
        return env
    key = _sky_key(sun, sky)
    if on_progress is not None:
        return _build(key, on_progress)
    return _cached(key)


def _sky_key(sun: Sun, sky: Sky) -> tuple:
    """What a built-in sky depends on, hashable: (model, sun azimuth and elevation, turbidity,
    map size, below-band parameters, place), place = (UTC instant, lat, lon, moon?, stars?) or
    None (no moon, no stars)."""
    below = (sky.below_strength, sky.below_saturation, tuple(sky.below_tint), sky.below_blend_deg)
    place = None
    if sky.model != "preetham" and sky.time_utc is not None:
        place = (parse_utc(sky.time_utc), sky.latitude_deg, sky.longitude_deg, sky.moon, sky.stars)
    return (
        sky.model,
        sun.azimuth_deg,
        sun.elevation_deg,
        sky.turbidity,
        sky.map_size,
        below,
        place,
    )


@functools.lru_cache(maxsize=4)
def _cached(key: tuple) -> PolarEnvMap:
    # a 1024^2 sky takes ~0.25 s (Preetham) to ~0.5 s (atmosphere, tables cached on disk)
    env = _build(key, None)
    env.radiance.flags.writeable = False
    return env


def _build(key: tuple, on_progress: ProgressFn | None) -> PolarEnvMap:
    model, azimuth, elevation, turbidity, size, below, place = key
    if model == "preetham":
        return sky_map(
            azimuth,
            elevation,
            turbidity=turbidity,
            size=size,
            below=BelowParams(*below),
            disc=False,
            on_progress=on_progress,
        )
    env = _atmosphere_sky(key, stars=True)
    if on_progress is not None:
        on_progress(size, size)  # the atmosphere is one step
    return env


def _atmosphere_sky(
    key: tuple,
    stars: bool,
    observer_height_m: float | None = None,
    blend: tuple[float, float] | None = None,
) -> PolarEnvMap:
    """The atmosphere's map of a sky key (its place: the moon and, if ``stars`` and the key
    asks for them, the stars), seen from ``observer_height_m`` (None: the default 10 m;
    ``blend``: as ``atmosphere_map``'s)."""
    _, azimuth, elevation, turbidity, size, below, place = key
    moon, when, lat, lon, want_stars = None, None, 0.0, 0.0, False
    if place is not None:
        when, lat, lon, want_moon, want_stars = place
        moon = moon_position(when, lat, lon) if want_moon else None
    return atmosphere_map(
        azimuth,
        elevation,
        turbidity,
        size=size,
        below=BelowParams(*below),
        moon=moon,
        when=when,
        stars=stars and bool(want_stars),
        lat_deg=lat,
        lon_deg=lon,
        observer_height_m=observer_height_m,
        blend=blend,
    )


# The sky the eye sees directly is the sky from its own height: maps built at grid heights
# SKY_STEPS per octave above the default observer's (10 m, the map every view reflects) and
# blended in log height, like the aerial tables (pipelines.air). Below the first grid step the
# sea-level map serves unchanged; the grid stops short of the atmosphere's top.
SKY_STEPS = 4
SKY_MAX_M = 50_000.0


def eye_sky_bracket(eye_height_m: float) -> tuple[int, float] | None:
    """(i, w): the eye's sky is the blend (1 - w) map_i + w map_(i+1) of the maps seen from
    10 m x 2^(i / SKY_STEPS); None: from 10 m or lower, the sea-level map itself."""
    base = DEFAULT.observer_height_m
    h = min(float(eye_height_m), SKY_MAX_M)
    if not h > base:
        return None
    x = math.log2(h / base) * SKY_STEPS
    i = math.floor(x)
    return i, x - i


def sky_grid_height(i: int) -> float:
    """The sky grid's i-th observer height, metres."""
    return DEFAULT.observer_height_m * 2.0 ** (i / SKY_STEPS)


def eye_sky_applies(sky: Sky) -> bool:
    """The sky is a model of the air that knows the observer's height (the atmosphere's)."""
    return not sky.env_path and sky.model == "atmosphere"


def eye_sky(sun: Sun, sky: Sky, eye_height_m: float) -> np.ndarray | None:
    """The (n, n, 3) float32 radiance of the sky seen from an eye this high (the stars left
    out: renderers draw them as points), for what the eye sees directly; the sea reflects the
    sky seen from the sea (the scene's map). None where the scene's map serves: an eye at
    10 m or lower, a map file, or the Preetham sky (no model of the air's height)."""
    if not eye_sky_applies(sky):
        return None
    bracket = eye_sky_bracket(eye_height_m)
    if bracket is None:
        return None
    i, w = bracket
    return _observed(_sky_key(sun, sky), i, w)


@functools.lru_cache(maxsize=4)  # 12 MB each at 1024^2
def _observed(key: tuple, i: int, w: float = 0.0) -> np.ndarray:
    """The scene's sky seen from between grid heights i and i + 1 (i = 0: the default 10 m),
    without stars: the map of the two heights' sky-view tables blended by w, built once (the
    map is linear in its tables: the blend of the two heights' maps, to rounding), read-only.
    The exposure meter and the pipeline share it."""
    blend = (sky_grid_height(i + 1), w) if w > 0.0 else None
    env = _atmosphere_sky(key, stars=False, observer_height_m=sky_grid_height(i), blend=blend)
    env.radiance.flags.writeable = False
    return env.radiance
