"""Exposure like a camera's: EV100, a deterministic auto-exposure meter, and smoothing for
animations (NumPy only, no GL).

A scene's exposure is ``"auto"`` or an EV100 number. The linear multiplier the pipelines apply
before ``tonemap.tone_map`` (map value 1.0 = CD_PER_UNIT cd/m^2) is

    multiplier(EV) = CALIBRATION * CD_PER_UNIT / (1.2 * 2^EV)

where 1.2 * 2^EV (cd/m^2) is the luminance that saturates an ISO 100 sensor at that EV
(ISO 12232 saturation speed: 78 / (S q), q = 0.65), and CALIBRATION shifts the filmic curve
so that a frame metered to mid grey is shown at mid grey (see ``ExposureConstants``).

**Auto** meters the frame the camera sees: luminance along a grid of view rays, sky rays read
from the polar map, sea rays approximated by a flat sea (Fresnel F times the mirrored sky plus
(1 - F) times the water body's light), then the log-average L_avg (a camera's average metering;
the sun's and moon's discs and glitter are left out, like the specular highlights a meter
ignores). EV = log2(L_avg * 100 / K) with K = 12.5 (ISO 2720's reflected-light calibration),
plus a night compensation: below ``night_start_cd_m2`` the exposure is held back by
``night_ev_per_decade`` per decade of darkness, faster below a full moon's frame (capped), so
twilight and moonlight look darker than noon, as they do to the eye, while staying readable,
and a moonless night looks dark.

**Animations** use :class:`Adapter`: EV follows the metered target exponentially in EV (log
luminance) with a time constant, so a sunset darkens smoothly and one bright frame cannot pump.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import constants
from .camera import ndc_rays
from .errors import SeamirrorError
from .polar.below import sample_bilinear
from .polar.envmap import CD_PER_UNIT, PolarEnvMap
from .polar.mapping import polar_uv
from .scene import Camera
from .shading.water import sky_cosine_mean
from .vertex.fresnel import fresnel

LUMA = np.array(constants.LUMA)  # Rec. 709 luminance weights


@dataclass(frozen=True)
class ExposureConstants:
    iso: float = 100.0  # EV100: sensor speed the EV refers to
    meter_k: float = 12.5  # reflected-light meter calibration constant (ISO 2720, cd s/m^2)
    saturation: float = 1.2  # 78 / (S q) with q = 0.65: 2^EV * 1.2 cd/m^2 saturates at ISO 100
    # Multiplies the multiplier: a luminance metered as average (EV from meter_k) lands at
    # x = CALIBRATION * K / (1.2 S) = 0.104 * CALIBRATION before the filmic curve; 2.0 puts it
    # at x ~ 0.21, ~ 0.48 sRGB (mid grey 118/255), and keeps the default scene near the fixed
    # exposure of 0.6 it had before metering (auto gives ~ 0.5 there).
    calibration: float = 2.0
    night_start_cd_m2: float = 30.0  # darker frames than this get the night compensation
    night_ev_per_decade: float = 0.6  # EV held back per decade of mean luminance below it
    # below a full moon's frame (~ 0.01 cd/m^2, ~ 2 EV held back) it grows faster, so that a
    # moonless night (~ 2e-4 cd/m^2, the natural sky glow) is dark: ~ 4.3 EV held back
    deep_night_cd_m2: float = 0.01
    deep_ev_per_decade: float = 1.2
    night_max_ev: float = 5.0  # at most
    meter_grid: tuple[int, int] = (64, 36)  # view rays across x down
    floor_cd_m2: float = 1e-7  # luminance floor of the log average (a black texel)


EXPOSURE = ExposureConstants()


def multiplier(ev100: float, c: ExposureConstants = EXPOSURE) -> float:
    """The linear factor on map values (1.0 = 20 kcd/m^2) for this EV100."""
    return c.calibration * CD_PER_UNIT / (c.saturation * 2.0**ev100)


def ev_from_multiplier(mult: float, c: ExposureConstants = EXPOSURE) -> float:
    """Inverse of :func:`multiplier`."""
    return math.log2(c.calibration * CD_PER_UNIT / (c.saturation * mult))


def ev_for_luminance(mean_cd_m2: float, c: ExposureConstants = EXPOSURE) -> float:
    """EV100 of an average-metered frame of log-average luminance ``mean_cd_m2``, with the
    night compensation."""
    lum = max(mean_cd_m2, c.floor_cd_m2)
    ev = math.log2(lum * c.iso / c.meter_k)
    decades = max(0.0, math.log10(c.night_start_cd_m2 / lum))
    deep = max(0.0, math.log10(c.deep_night_cd_m2 / lum))
    comp = c.night_ev_per_decade * (decades - deep) + c.deep_ev_per_decade * deep
    return ev + min(c.night_max_ev, comp)


def _sample_map(env: PolarEnvMap, dirs: np.ndarray, radiance: np.ndarray | None = None):
    img = env.radiance if radiance is None else radiance
    return sample_bilinear(img, polar_uv(dirs, env.k)) @ LUMA


def view_luminance(
    env: PolarEnvMap,
    camera: Camera,
    water_albedo=(0.05, 0.12, 0.17),
    c: ExposureConstants = EXPOSURE,
    sky: np.ndarray | None = None,
) -> np.ndarray:
    """Luminance (cd/m^2) along the meter's grid of view rays (rows, cols): the sky from the
    map (or from ``sky``, the sky seen from the eye's height, same layout: ``sky.environment
    .eye_sky``); the sea as a flat mirror F * L(mirrored) + (1 - F) * W of the map, with W the
    water body's light = albedo luminance x the sky's irradiance / pi (as the classic water
    pass)."""
    cols, rows = c.meter_grid
    x = (np.arange(cols) + 0.5) / cols * 2.0 - 1.0
    y = 1.0 - (np.arange(rows) + 0.5) / rows * 2.0
    d = ndc_rays(camera, *np.meshgrid(x, y))
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    sea = d[..., 2] < 0.0
    lum = np.empty(d.shape[:2])
    lum[~sea] = _sample_map(env, d[~sea], sky)
    if sea.any():
        n = min(env.size, 128)
        step = env.size // n
        small = env.radiance[::step, ::step][:n, :n] @ LUMA
        sky_mean = float(sky_cosine_mean(small, env.k))  # irradiance / pi
        body = float(np.asarray(water_albedo, float) @ LUMA) * sky_mean
        ds = d[sea]
        f = fresnel(np.clip(-ds[:, 2], 0.0, 1.0))
        lum[sea] = f * _sample_map(env, ds * np.array([1.0, 1.0, -1.0])) + (1.0 - f) * body
    return lum * CD_PER_UNIT


def meter(
    env: PolarEnvMap,
    camera: Camera,
    water_albedo=(0.05, 0.12, 0.17),
    c: ExposureConstants = EXPOSURE,
    sky: np.ndarray | None = None,
) -> float:
    """Auto exposure: the EV100 of the frame ``camera`` sees of this map (deterministic);
    ``sky``: the sky seen directly, where it is not the map's (see :func:`view_luminance`)."""
    lum = view_luminance(env, camera, water_albedo, c, sky)
    mean = float(np.exp(np.mean(np.log(np.maximum(lum, c.floor_cd_m2)))))
    return ev_for_luminance(mean, c)


class Adapter:
    """Auto exposure over an animation: EV approaches each frame's metered target as
    EV += (target - EV) (1 - exp(-dt / tau)), i.e. exponentially in log luminance.

    ``tau_s``: time constant, seconds (0.7 s: a camera's gentle adaptation; a long time-lapse
    may pass the frame interval as dt). The first update takes the target as is.

        adapter = Adapter()
        for i, scene in enumerate(frames):
            ev = adapter.update(meter(env_i, camera_i), dt=1 / fps)
            mult = multiplier(ev)
    """

    def __init__(self, tau_s: float = 0.7):
        if not (tau_s >= 0.0 and math.isfinite(tau_s)):
            raise SeamirrorError(f"adaptation time constant must be >= 0 s, not {tau_s!r}")
        self.tau_s = float(tau_s)
        self.ev: float | None = None

    def update(self, target_ev: float, dt: float) -> float:
        """The EV to use for the next frame, ``dt`` seconds after the previous one."""
        if self.ev is None or self.tau_s == 0.0:
            self.ev = float(target_ev)
        else:
            a = 1.0 - math.exp(-max(dt, 0.0) / self.tau_s)
            self.ev += (float(target_ev) - self.ev) * a
        return self.ev
