"""Building finished polar maps: the Preetham sky (with sun disc) or an HDRI panorama.

Map radiance unit: 1.0 = KCD_PER_UNIT kcd/m^2 of luminance, chosen so that exposure 1 through
``classic.tone_map`` shows a clear day sky at mid grey-blue, not white.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..constants import LIMITS, POLAR
from ..errors import SeamirrorError
from . import mapping, preetham
from .below import LUMA, apply_below
from .classic import SUN_RADIUS, disc_visible_fraction
from .polarmap import PolarEnvMap

# Luminance of map value 1.0, kcd/m^2 (a clear sky's zenith at sun elevation 45 deg is ~7).
KCD_PER_UNIT = 20.0
# Sub-samples per texel edge when measuring the sun disc's coverage of its texels.
DISC_SUPERSAMPLE = 16
# A panorama with a sun: the band mirrors its sky clamped to this percentile of luminance.
BAND_SOURCE_PERCENTILE = 99.0
# Rows of texels per sky-model step: bounds the temporaries and paces a progress bar.
SKY_ROWS_PER_STEP = 256

# on_progress(done, total): called as work finishes (rows of a sky, bands of a panorama)
ProgressFn = Callable[[int, int], None]


def check_size(size: int) -> int:
    lo, hi = LIMITS.map_size_min, LIMITS.map_size_max
    if not (isinstance(size, (int, np.integer)) and lo <= size <= hi):
        raise SeamirrorError(f"map size must be an integer in {lo}..{hi}, not {size!r}")
    return int(size)


def check_sun(azimuth_deg: float, elevation_deg: float) -> None:
    """A one-line error unless the sun's azimuth is finite and its elevation in [-90, 90]."""
    for name, v in (("azimuth", azimuth_deg), ("elevation", elevation_deg)):
        if not math.isfinite(v):
            raise SeamirrorError(f"sun {name} must be finite, not {v!r}")
    if not -90.0 <= elevation_deg <= 90.0:
        raise SeamirrorError(f"sun elevation must be in [-90, 90], not {elevation_deg!r}")


def disc_coverage(n: int, k: float, sun_dir: np.ndarray, radius: float = SUN_RADIUS,
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Texels touched by the disc and the disc's solid angle inside each one (above z = 0).

    Returns (rows, cols, omega, texel_omega): each texel is sub-sampled DISC_SUPERSAMPLE^2
    times and each sub-sample weighted by its own solid angle (their sum is texel_omega); the
    disc's total is rescaled to the exact 2 pi (1 - cos R) times the visible fraction, so its
    energy is right at any map size.
    """
    s = np.asarray(sun_dir, dtype=np.float64) / np.linalg.norm(sun_dir)
    visible = disc_visible_fraction(math.asin(float(np.clip(s[2], -1.0, 1.0))), radius)
    if visible <= 0.0:
        return np.zeros(0, np.intp), np.zeros(0, np.intp), np.zeros(0), np.zeros(0)
    col, row = mapping.uv_to_pixel(mapping.polar_uv(s, k), n)
    theta = math.acos(float(np.clip(s[2], -1.0, 1.0)))
    stretch = theta / math.sin(theta) if theta > 1e-6 else 1.0  # tangential texels shrink
    half = int(math.ceil(radius * n * k * stretch)) + 2
    rows = np.arange(max(int(round(row)) - half, 0), min(int(round(row)) + half + 1, n))
    cols = np.arange(max(int(round(col)) - half, 0), min(int(round(col)) + half + 1, n))
    m = DISC_SUPERSAMPLE
    sub = (np.arange(m) + 0.5) / m
    # uv of every sub-sample: s = (i + a) / n, t = 1 - (j + b) / n
    su = (cols[:, None] + sub[None, :]).reshape(-1) / n
    tv = 1.0 - (rows[:, None] + sub[None, :]).reshape(-1) / n
    uu, vv = np.meshgrid(su, tv)
    dirs = mapping.polar_dir(np.stack([uu, vv], axis=-1), k)
    th = np.hypot(uu - 0.5, vv - 0.5) / k
    w = np.sinc(th / np.pi) / (k * k * n * n * m * m)  # solid angle of each sub-sample
    inside = (np.einsum("...i,i->...", dirs, s) >= math.cos(radius)) & (dirs[..., 2] > 0)
    omega = (w * inside).reshape(len(rows), m, len(cols), m).sum(axis=(1, 3))
    texel = w.reshape(len(rows), m, len(cols), m).sum(axis=(1, 3))  # same quadrature
    total = omega.sum()
    if total <= 0.0:
        return np.zeros(0, np.intp), np.zeros(0, np.intp), np.zeros(0), np.zeros(0)
    omega *= 2.0 * math.pi * (1.0 - math.cos(radius)) * visible / total
    rr, cc = np.meshgrid(rows, cols, indexing="ij")
    keep = omega > 0
    return rr[keep], cc[keep], omega[keep], texel[keep]


def add_sun_disc(radiance: np.ndarray, k: float, sun_dir: np.ndarray,
                 sun_rgb: np.ndarray, radius: float = SUN_RADIUS) -> None:
    """Add a disc of radiance sun_rgb so that sum(texel * solid angle) is the disc's energy
    (``radius``: its angular radius, radians; the moon's disc too)."""
    rows, cols, omega, texel_omega = disc_coverage(radiance.shape[0], k, sun_dir, radius)
    if len(rows):  # fraction of each texel's solid angle inside the disc, times the radiance
        radiance[rows, cols] += (omega / texel_omega)[:, None] * sun_rgb[None, :]


def sky_map(sun_azimuth_deg: float, sun_elevation_deg: float, turbidity: float = 3.0,
            size: int = POLAR.size, below=None, k: float = POLAR.k,
            disc: bool = True, on_progress: ProgressFn | None = None) -> PolarEnvMap:
    """The Preetham clear sky with the sun disc, in the polar layout, below band filled in.

    ``below``: a scene.Sky (its below_* fields), a below.BelowParams, or None for defaults.
    ``disc=False`` leaves the disc out (a renderer that draws it analytically, sharper than
    any texel, still gets ``sun_direction``).
    Radiance unit: KCD_PER_UNIT kcd/m^2. With the sun below the horizon the dome uses the
    clamped sun of ``preetham.SKY_MIN_ELEVATION_DEG`` and no disc is drawn.
    """
    n = check_size(size)
    check_sun(sun_azimuth_deg, sun_elevation_deg)
    preetham.check_turbidity(turbidity)
    sun = mapping.direction(sun_azimuth_deg, sun_elevation_deg)
    dirs = mapping.texel_directions(n, k)
    rows = []  # the model is per direction: row blocks give the same values as one call
    for r0 in range(0, n, SKY_ROWS_PER_STEP):
        block = dirs[r0:r0 + SKY_ROWS_PER_STEP]
        rows.append(preetham.sky_radiance(block, sun, turbidity) * np.float32(1.0 / KCD_PER_UNIT))
        if on_progress is not None:
            on_progress(min(r0 + SKY_ROWS_PER_STEP, n), n)
    rad = np.concatenate(rows)
    rad = apply_below(rad, k, below, dirs)  # before the disc: the band mirrors sky, not sun
    sun_rgb = preetham.sun_radiance(sun_elevation_deg, turbidity) / KCD_PER_UNIT
    if disc:
        add_sun_disc(rad, k, sun, sun_rgb)
    return PolarEnvMap(radiance=rad.astype(np.float32), k=k, sun_direction=sun,
                       sun_radiance=None if disc else np.asarray(sun_rgb, np.float32))


def panorama_map(path: str | Path | np.ndarray, size: int = POLAR.size, rotate_deg: float = 0.0,
                 below=None, k: float = POLAR.k,
                 on_progress: ProgressFn | None = None) -> PolarEnvMap:
    """An equirectangular HDRI resampled into the polar layout (see ``hdri``), band applied.

    ``path`` may also be a panorama already read and checked by ``hdri.read_panorama``.
    ``below`` as for sky_map; the band replaces the panorama's own ground below the horizon.
    A sun found in the panorama is taken out of it (``sunextract``) and comes back as
    ``sun_direction`` and ``sun_radiance``: an analytic disc, not texels.
    """
    from . import hdri
    from .sunextract import take_out_panorama_sun

    n = check_size(size)
    if not math.isfinite(rotate_deg):
        raise SeamirrorError(f"rotation must be finite, not {rotate_deg!r}")
    pano = path if isinstance(path, np.ndarray) else hdri.read_panorama(path)
    sun = hdri.find_sun(pano, rotate_deg)
    sun_rgb = None
    if sun is not None:
        pano, got = take_out_panorama_sun(pano, sun, rotate_deg)  # a copy when it takes any
        if got is not None:
            sun, sun_rgb = got.direction, got.radiance.astype(np.float32)
    rad = hdri.resample(pano, n, k, rotate_deg, mirror_ground=True,  # no ground in the band
                        on_progress=on_progress)
    dirs = mapping.texel_directions(n, k)
    # with a sun in the panorama, the band mirrors the sky up to its 99th percentile luminance
    source_max = None
    if sun is not None:
        source_max = float(np.percentile(rad[dirs[..., 2] > 0] @ LUMA, BAND_SOURCE_PERCENTILE))
    rad = apply_below(rad, k, below, dirs, source_max=source_max)
    return PolarEnvMap(radiance=rad, k=k, sun_direction=sun, sun_radiance=sun_rgb)
