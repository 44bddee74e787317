"""How the analytic sky disc (the sun, or at night the moon) is shown: the radiance of its lit
part, and the display policy that keeps its hue through the tone curve. Shared by the classic
and modern pipelines; GLSL of the disc's shape and phase in ``gl/shaders/disc.glsl``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..polar.below import sample_bilinear
from ..polar.mapping import polar_uv
from ..tonemap import hue_hold, tone_map


@dataclass(frozen=True)
class DiscDisplay:
    # exposed radiance at which a disc's brightest channel is held (filmic(2) ~ 0.91): beyond
    # it only the disc's hue is shown, so a low sun stays orange-red instead of clipping white
    shoulder: float = 2.0
    # the sky's own hue-held roll-off (tonemap.hue_hold), exposed: from its knee (filmic 0.62,
    # 207/255) toward its ceiling (filmic 0.80, 231/255 at most) under the disc's shoulder
    # (245/255), so the aureole's core, 10^2-10^4 x the knee, keeps its hue and a gradient and
    # the disc stands out of it instead of sitting as a dimmer dot in a clipped white core
    sky_knee: float = 0.25 * shoulder
    sky_ceiling: float = 0.5 * shoulder
    # smallest lit fraction a crescent's radiance is divided by (a new moon: nothing to show)
    min_lit_fraction: float = 1e-3


DISC = DiscDisplay()
# strips across a disc the renderers draw (disc.glsl's DISC_STRIPS), lower limb first
DISC_STRIPS = 16


def held(exposed: np.ndarray) -> np.ndarray:
    """Exposed radiance ``exposed`` (3,) scaled, if its brightest channel passes the shoulder,
    down to it: the hue survives the tone curve's clip."""
    x = np.maximum(np.asarray(exposed, np.float64), 0.0)
    peak = float(x.max())
    return x * (DISC.shoulder / peak) if peak > DISC.shoulder else x


def lit_fraction(disc_direction: np.ndarray, lit_from: np.ndarray | None) -> float:
    """Lit fraction of a sphere's disc seen along ``disc_direction`` and lit from the unit
    direction ``lit_from`` (None: whole): (1 + cos i) / 2 with the phase angle i, cos i = -m.s
    (the sun is far: its direction is the same from the moon and the eye)."""
    if lit_from is None:
        return 1.0
    return float(0.5 * (1.0 - np.dot(disc_direction, lit_from)))


def lit_radiance(
    radiance: np.ndarray, disc_direction: np.ndarray, lit_from: np.ndarray | None
) -> np.ndarray:
    """Radiance of the disc's lit part: the whole disc's mean ``radiance`` over the lit
    fraction, so a crescent carries the disc's whole energy (radiance x solid angle)."""
    f = max(lit_fraction(disc_direction, lit_from), DISC.min_lit_fraction)
    return np.asarray(radiance, np.float64) / f


def display_radiance(radiance: np.ndarray, exposure: float) -> np.ndarray:
    """Linear radiance that, exposed by ``exposure``, is ``held``: what the tone-mapped image
    draws for a disc of ``radiance`` (the linear image keeps the true radiance)."""
    x = np.asarray(radiance, np.float64)
    return held(x * exposure) / exposure if exposure > 0.0 else x


def sky_hold(exposure: float) -> tuple[float, float]:
    """The sky's (knee, ceiling) of ``hue_hold`` in linear radiance for this exposure (the
    shaders' u_sky_hold); (0, 0), no hold, without a positive exposure."""
    if not exposure > 0.0:
        return (0.0, 0.0)
    return (DISC.sky_knee / exposure, DISC.sky_ceiling / exposure)


def sky_display(radiance: np.ndarray, exposure: float) -> np.ndarray:
    """Linear sky radiance (..., 3) as the tone-mapped image draws it: the bright sky held
    (``hue_hold`` at ``sky_hold``), the rest unchanged; NumPy twin of sky_radiance.glsl."""
    knee, ceiling = sky_hold(exposure)
    return hue_hold(radiance, knee, ceiling)


def disc_colour(radiance: np.ndarray | None, exposure: float) -> tuple[float, float, float]:
    """Display colour of a disc of linear ``radiance``: its held exposed radiance through the
    tone map; white when its radiance is unknown."""
    if radiance is None:
        return (1.0, 1.0, 1.0)
    r, g, b = (float(c) for c in np.clip(tone_map(held(np.asarray(radiance) * exposure)), 0.0, 1.0))
    return r, g, b


def sky_behind(radiance: np.ndarray | None, sky: np.ndarray, direction, k: float) -> float:
    """How much of the sky behind a disc its displayed (held) image lets through: 0 where the
    disc's mean radiance outshines the sky map at its centre (the disc hides the aureole
    behind it, so a held disc keeps its hue where the aureole around it clips white), 1 where
    the sky is the brighter (a disc fading into a hazy horizon is then no darker than it)."""
    if radiance is None or direction is None:
        return 1.0
    behind = sample_bilinear(sky, polar_uv(np.asarray(direction, np.float64), k))
    return 0.0 if float(np.sum(radiance)) > float(np.sum(behind[..., :3])) else 1.0


def disc_strips(strips: np.ndarray | None, radiance: np.ndarray) -> np.ndarray:
    """(DISC_STRIPS, 3) radiance of a disc's horizontal strips, lower limb first: ``strips``
    (a map's ``disc_rows``, any count, resampled) or, without them, ``radiance`` throughout."""
    if strips is None:
        return np.tile(np.asarray(radiance, np.float64), (DISC_STRIPS, 1))
    src = np.asarray(strips, np.float64)
    if len(src) == DISC_STRIPS:
        return src.copy()
    x = (np.arange(DISC_STRIPS) + 0.5) / DISC_STRIPS
    xs = (np.arange(len(src)) + 0.5) / len(src)
    return np.stack([np.interp(x, xs, src[:, c]) for c in range(3)], axis=-1)


def visible_solid_angle(direction, radius: float) -> float:
    """Solid angle (sr) of the part of a disc of angular ``radius`` at unit ``direction``
    above the sea horizon: what its mean visible radiance lights the sea with."""
    h = float(np.clip(np.asarray(direction, np.float64)[2], -1.0, 1.0))
    x = min(max(math.asin(h) / radius, -1.0), 1.0)
    visible = (math.acos(-x) + x * math.sqrt(1.0 - x * x)) / math.pi
    return 2.0 * math.pi * (1.0 - math.cos(radius)) * visible


def disc_strip(dirs: np.ndarray, centre, radius: float, strips: np.ndarray) -> np.ndarray:
    """NumPy twin of disc.glsl's disc_strip: the radiance (..., 3) of a disc (unit ``centre``,
    angular ``radius``) along unit ``dirs`` inside it, from its (DISC_STRIPS, 3) ``strips``,
    interpolated by the height across the disc, (elevation - the centre's) / radius."""
    d = np.asarray(dirs, np.float64)
    c = np.asarray(centre, np.float64)
    y = (np.arcsin(np.clip(d[..., 2], -1.0, 1.0)) - math.asin(float(np.clip(c[2], -1, 1)))) / radius
    n = len(strips)
    f = np.clip((y + 1.0) * (0.5 * n) - 0.5, 0.0, n - 1.0)
    i = np.floor(f).astype(np.intp)
    j = np.minimum(i + 1, n - 1)
    w = (f - i)[..., None]
    s = np.asarray(strips, np.float64)
    return s[i] * (1.0 - w) + s[j] * w
