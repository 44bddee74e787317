"""A polar environment map as data (linear HDR radiance), and reading/writing map files.

Arrays are in image order (row 0 = north, see ``mapping``); GL upload flips them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..constants import LIMITS, POLAR
from ..errors import SeamirrorError

SUN_ATTRIBUTE = "seamirror:sun_direction"  # EXR metadata: "x y z" of the map's sun
# EXR metadata: "r g b" mean radiance of the sun disc the texels hold at SUN_ATTRIBUTE (written
# by ``seamirror envmap``), so that a reader takes out exactly that disc
SUN_RADIANCE_ATTRIBUTE = "seamirror:sun_radiance"
EV_ATTRIBUTE = "seamirror:ev100"  # EXR metadata: the exposure (EV100) chosen for the image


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

    @property
    def size(self) -> int:
        return int(self.radiance.shape[0])


def _check_map_array(data: np.ndarray, path: Path) -> None:
    if data.ndim != 3 or data.shape[0] != data.shape[1] or data.shape[2] not in (3, 4):
        raise SeamirrorError(
            f"environment map {str(path)!r} must be a square RGB(A) polar map, "
            f"not shape {tuple(data.shape)}")
    if data.shape[0] < 16:
        raise SeamirrorError(f"environment map {str(path)!r} is too small: {data.shape[0]} px")


def read_image(path: str | Path, attributes: dict | None = None,
               max_pixels: int = LIMITS.input_pixels) -> np.ndarray:
    """Read an image file (``imagefile.FORMATS``) as float32 (H, W, C), row 0 at the top.

    8-bit files come back as 0..1 values of the stored code (no colour-space conversion).
    ``attributes``, if given, receives the file's string metadata.
    """
    from ..imagefile import read_float

    # a classic map's alpha is the sun, not coverage: never premultiplied
    data, _, meta = read_float(path, "image", {"oiio:UnassociatedAlpha": 1}, max_pixels)
    if attributes is not None:
        attributes.update({k: v for k, v in meta.items() if isinstance(v, str)})
    p = Path(path)
    if data.ndim == 2:
        data = data[:, :, None]
    if not np.all(np.isfinite(data)):
        raise SeamirrorError(f"image {str(p)!r} holds NaN or infinite values")
    return np.asarray(data, dtype=np.float32)


def load_polar_map(path: str | Path) -> PolarEnvMap:
    """Load a polar map: 8-bit PNG (classic form, used as stored) or HDR/EXR (linear float).

    The sun of an HDR map is the one its metadata names (``seamirror envmap`` writes it), else
    its brightest compact spot, else unknown (None). That sun is taken out of the texels and
    becomes ``sun_radiance``, an analytic disc (``sunextract.take_out_map_sun``).
    """
    p = Path(path)
    meta: dict = {}
    data = read_image(p, meta, max_pixels=LIMITS.map_size_max**2)
    if data.shape[2] == 1:
        data = np.repeat(data, 3, axis=2)
    _check_map_array(data, p)
    if np.any(data < 0):
        raise SeamirrorError(f"environment map {str(p)!r} holds negative radiance")
    if p.suffix.lower() in (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp"):
        rgba = np.round(np.clip(data, 0, 1) * 255).astype(np.uint8)
        if rgba.shape[2] == 3:
            rgba = np.concatenate([rgba, np.zeros_like(rgba[..., :1])], axis=2)
        from .classic import srgb_decode

        return PolarEnvMap(radiance=srgb_decode(data[..., :3]).astype(np.float32),
                           classic_rgba=rgba)
    radiance = np.ascontiguousarray(data[..., :3], dtype=np.float32)
    from .sunextract import take_out_map_sun

    env = PolarEnvMap(radiance=radiance, sun_direction=_sun_of(radiance, meta, p))
    known = _vector(meta, SUN_RADIANCE_ATTRIBUTE, p) if SUN_ATTRIBUTE in meta else None
    if known is not None and np.any(known < 0):
        raise SeamirrorError(f"environment map {str(p)!r} has a bad {SUN_RADIANCE_ATTRIBUTE}: "
                             f"{meta[SUN_RADIANCE_ATTRIBUTE]!r}")
    return take_out_map_sun(env, known)


def _vector(meta: dict, name: str, path: Path) -> np.ndarray | None:
    """The finite 3-vector of metadata ``name``, None when absent."""
    if name not in meta:
        return None
    try:
        d = np.array([float(c) for c in meta[name].split()])
    except ValueError:
        d = np.zeros(0)
    if d.shape != (3,) or not np.all(np.isfinite(d)):
        raise SeamirrorError(f"environment map {str(path)!r} has a bad {name}: {meta[name]!r}")
    return d


def _sun_of(radiance: np.ndarray, meta: dict, path: Path) -> np.ndarray | None:
    from .sunfind import find_map_sun

    d = _vector(meta, SUN_ATTRIBUTE, path)
    if d is None:
        return find_map_sun(radiance)
    # envmap writes a unit vector to 9 decimals; anything else is a broken or foreign file
    if not np.all(np.abs(d) <= 1.0 + 1e-6) or abs(float(np.linalg.norm(d)) - 1.0) > 1e-3:
        raise SeamirrorError(
            f"environment map {str(path)!r} has a bad {SUN_ATTRIBUTE} (not a unit vector "
            f"x y z): {meta[SUN_ATTRIBUTE]!r}")
    return d / np.linalg.norm(d)
