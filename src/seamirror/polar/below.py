"""The below-horizon band: the seed's "modulated grey reflection of the sky".

A reflected ray of a wavy sea can point below the horizon, i.e. back at the sea. Texels with
z < 0 get the map's own sky at the mirrored direction (x, y, -z), sampled bilinearly, then
    band = strength * tint * (grey + saturation * (sky - grey)),  grey = Rec.709 luminance
blended in over ``blend_deg`` below the horizon with a smoothstep, starting from the unmodified
mirrored sky, which equals the sky at the horizon itself: the map is continuous there.
It works on any finished polar map, so sky models and HDRIs share it. Defaults: ``scene.Sky``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .. import constants
from ..scene import Sky
from . import mapping

LUMA = np.array(constants.LUMA, dtype=np.float32)  # Rec. 709 luminance weights


@dataclass(frozen=True)
class BelowParams:
    # the defaults are the scene's (scene.Sky documents each one)
    strength: float = Sky.below_strength  # brightness of the band relative to the mirrored sky
    saturation: float = Sky.below_saturation  # 0 = grey, 1 = the mirrored sky's own colours
    tint: tuple[float, float, float] = Sky.below_tint  # linear RGB multiplier
    blend_deg: float = Sky.below_blend_deg  # smoothstep width just below the horizon, degrees

    @classmethod
    def from_sky(cls, sky) -> BelowParams:
        """The band parameters of a ``scene.Sky`` (its below_* fields)."""
        return cls(
            float(sky.below_strength),
            float(sky.below_saturation),
            _rgb(sky.below_tint),
            float(sky.below_blend_deg),
        )


def _rgb(v) -> tuple[float, float, float]:
    return float(v[0]), float(v[1]), float(v[2])


def as_params(below) -> BelowParams:
    """Accept a BelowParams, a scene.Sky, or None (the defaults)."""
    if below is None:
        return BelowParams()
    if isinstance(below, BelowParams):
        return below
    return BelowParams.from_sky(below)


def sample_bilinear(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear samples (..., C) of an image-order map at texture coordinates uv (..., 2).

    Coordinates are clamped to the texel centres at the border (GL's CLAMP_TO_EDGE).
    """
    n = image.shape[0]
    px = mapping.uv_to_pixel(uv, n)
    col = np.clip(px[..., 0], 0.0, n - 1.0)
    row = np.clip(px[..., 1], 0.0, n - 1.0)
    c0 = np.minimum(col.astype(np.intp), n - 2)
    r0 = np.minimum(row.astype(np.intp), n - 2)
    fc = (col - c0).astype(np.float32)[..., None]
    fr = (row - r0).astype(np.float32)[..., None]
    top = image[r0, c0] * (1 - fc) + image[r0, c0 + 1] * fc
    bottom = image[r0 + 1, c0] * (1 - fc) + image[r0 + 1, c0 + 1] * fc
    return top * (1 - fr) + bottom * fr


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


@functools.lru_cache(maxsize=4)
def _band_geometry(n: int, k: float):
    """What the band of an n x n map needs, fixed per (n, k): the texels below the horizon,
    the four texels and bilinear weights of each one's mirrored direction, and its depth below
    the horizon in degrees. Cached (read-only): every map of that size reuses it."""
    dirs = mapping.texel_directions(n, k)
    mask = dirs[..., 2] < 0.0
    d = dirs[mask]
    px = mapping.uv_to_pixel(mapping.polar_uv(d * np.array([1.0, 1.0, -1.0]), k), n)
    col = np.clip(px[..., 0], 0.0, n - 1.0)
    row = np.clip(px[..., 1], 0.0, n - 1.0)
    c0 = np.minimum(col.astype(np.intp), n - 2)
    r0 = np.minimum(row.astype(np.intp), n - 2)
    fc = (col - c0).astype(np.float32)[:, None]
    fr = (row - r0).astype(np.float32)[:, None]
    depth = np.degrees(np.arcsin(-d[:, 2]))
    # the weights' complements and the band's flat texel indices, once per map size: the
    # same values apply_below would compute for every map (writing through indices sets the
    # same texels as the boolean mask, in the same order, and is cheaper)
    out = (mask, r0 * n + c0, fc, fr, depth, 1 - fc, 1 - fr, np.flatnonzero(mask))
    for a in out:
        a.flags.writeable = False
    return out


@functools.lru_cache(maxsize=8)
def _band_weights(n: int, k: float, blend_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """The band's blend weight w (M, 1) float32 of each band texel and 1 - w, per map size and
    blend width (a dataset's every map has the same): cached, read-only."""
    depth = _band_geometry(n, k)[4]
    w = smoothstep(depth / blend_deg) if blend_deg > 0 else np.ones_like(depth)
    w = w.astype(np.float32)[:, None]
    out = (w, 1.0 - w)
    for a in out:
        a.flags.writeable = False
    return out


def apply_below(
    radiance: np.ndarray,
    k: float = mapping.POLAR.k,
    below=None,
    dirs: np.ndarray | None = None,
    source_max: float | None = None,
) -> np.ndarray:
    """A copy of the (N, N, 3) map with the below-horizon band filled in (float32).

    ``dirs``: accepted for callers that have the map's texel directions; the band's geometry
    is cached per map size instead (``_band_geometry``).
    ``source_max``: mirrored sky brighter than this luminance is scaled down to it, so that a
    sun inside a panorama does not come back as a second sun in the band.
    """
    p = as_params(below)
    n = radiance.shape[0]
    src = np.asarray(radiance, dtype=np.float32)
    out = src.copy()
    mask, base, fc, fr, depth, fc1, fr1, band_texels = _band_geometry(n, float(k))
    # a channel at a time over contiguous rows of texels (no rows of 3 against broadcast
    # weights): each value the same float32 operations as on (M, 3) rows
    planes = np.ascontiguousarray(src.reshape(-1, 3).T)
    fc_, fc1_, fr_, fr1_ = fc[:, 0], fc1[:, 0], fr[:, 0], fr1[:, 0]
    sky = np.empty((len(base), 3), np.float32)
    at1, below, below1 = base + 1, base + n, base + (n + 1)
    for c in range(3):
        plane = planes[c]
        top = np.take(plane, base)
        top *= fc1_
        part = np.take(plane, at1)
        part *= fc_
        top += part
        bottom = np.take(plane, below)
        bottom *= fc1_
        np.take(plane, below1, out=part)
        part *= fc_
        bottom += part
        top *= fr1_
        bottom *= fr_
        top += bottom
        sky[:, c] = top  # sample_bilinear at the mirrored directions
    grey = (sky @ LUMA)[..., None]
    if source_max is not None:
        scale = np.minimum(1.0, source_max / np.maximum(grey, 1e-30)).astype(np.float32)
        sky, grey = sky * scale, grey * scale
    coef = p.strength * np.asarray(p.tint, dtype=np.float32)
    w, w1 = _band_weights(n, float(k), float(p.blend_deg))
    w_, w1_, grey_ = w[:, 0], w1[:, 0], grey[:, 0]
    flat_out = out.reshape(-1, 3)
    for c in range(3):
        sky_c = sky[:, c]
        band = coef[c] * (grey_ + p.saturation * (sky_c - grey_))
        flat_out[band_texels, c] = w1_ * sky_c + w_ * band
    return out
