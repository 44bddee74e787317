"""A polar environment map as data (linear HDR radiance), and reading/writing map files.

Arrays are in image order (row 0 = north, see ``mapping``); GL upload flips them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..constants import POLAR
from ..errors import SeamirrorError

SUN_ATTRIBUTE = "seamirror:sun_direction"  # EXR metadata: "x y z" of the map's sun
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


def read_image(path: str | Path, attributes: dict | None = None) -> np.ndarray:
    """Read any image OpenImageIO knows as float32 (H, W, C), row 0 at the top.

    8-bit files come back as 0..1 values of the stored code (no colour-space conversion).
    ``attributes``, if given, receives the file's string metadata.
    """
    import OpenImageIO as oiio

    p = Path(path)
    if not p.is_file():
        raise SeamirrorError(f"image file not found: {str(p)!r}")
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)  # a classic map's alpha is the sun, not coverage
    inp = oiio.ImageInput.open(str(p), config)
    if inp is None:
        reason = oiio.geterror().strip() or "unknown format"
        raise SeamirrorError(f"cannot read image {str(p)!r}: {reason}")
    try:
        if attributes is not None:
            attributes.update({a.name: a.value for a in inp.spec().extra_attribs
                               if isinstance(a.value, str)})
        data = inp.read_image(format="float")
        err = inp.geterror()
    finally:
        inp.close()
    if data is None or not isinstance(data, np.ndarray) or data.size == 0:
        raise SeamirrorError(f"cannot read image {str(p)!r}: {err.strip() or 'corrupt file'}")
    if data.ndim == 2:
        data = data[:, :, None]
    if not np.all(np.isfinite(data)):
        raise SeamirrorError(f"image {str(p)!r} holds NaN or infinite values")
    return np.asarray(data, dtype=np.float32)


def load_polar_map(path: str | Path) -> PolarEnvMap:
    """Load a polar map: 8-bit PNG (classic form, used as stored) or HDR/EXR (linear float).

    The sun of an HDR map is the one its metadata names (``seamirror envmap`` writes it), else
    its brightest compact spot, else unknown (None).
    """
    p = Path(path)
    meta: dict = {}
    data = read_image(p, meta)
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
    return PolarEnvMap(radiance=radiance, sun_direction=_sun_of(radiance, meta, p))


def _sun_of(radiance: np.ndarray, meta: dict, path: Path) -> np.ndarray | None:
    from .sunfind import find_map_sun

    if SUN_ATTRIBUTE not in meta:
        return find_map_sun(radiance)
    try:
        d = np.array([float(c) for c in meta[SUN_ATTRIBUTE].split()])
    except ValueError:
        d = np.zeros(0)
    if d.shape != (3,) or not np.all(np.isfinite(d)) or np.linalg.norm(d) == 0:
        raise SeamirrorError(
            f"environment map {str(path)!r} has a bad {SUN_ATTRIBUTE}: {meta[SUN_ATTRIBUTE]!r}")
    return d / np.linalg.norm(d)
