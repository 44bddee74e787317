"""``seamirror envmap``: build a polar environment map from the sky model or an HDRI panorama."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from datetime import datetime

import numpy as np

from ..budget import check_memory
from ..constants import LIMITS
from ..errors import SeamirrorError
from ..fieldcheck import check_turbidity
from ..output import write_png
from ..polar import mapping
from ..polar.disc import with_disc
from ..polar.envmap import check_size
from ..polar.mapfile import write_classic_map, write_polar_map
from ..progress import Progress
from ..scene import Scene, Sun
from ..tonemap import to_uint8, tone_map
from . import args as a
from .options import add_sun_options, check_output, refuse_overwriting_inputs, sun_from_args


def add_parser(sub) -> None:
    p = sub.add_parser(
        "envmap",
        help="build a polar environment map (EXR or classic PNG)",
        description="Build a world-space polar environment map: the Preetham "
        "clear sky with the sun disc, or an equirectangular HDRI resampled. "
        ".exr output is linear float radiance; .png output is the classic 8-bit "
        "form: tone-mapped sRGB in RGB, the sun term in alpha.",
    )
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="FILE",
        help="output map, .exr (linear HDR) or .png (classic RGBA)",
    )
    p.add_argument(
        "--size",
        type=a.positive_int,
        default=1024,
        metavar="N",
        help=f"map edge in texels, {LIMITS.map_size_min}..{LIMITS.map_size_max} (default 1024)",
    )
    p.add_argument(
        "--time",
        type=a.utc_datetime,
        metavar="ISO|now",
        help="place the sun (and, for the atmosphere sky, the moon and the stars) "
        "for this ISO-8601 instant with --lat and --lon, e.g. 2026-06-21T12:00:00Z",
    )
    p.add_argument(
        "--sky",
        choices=("atmosphere", "preetham"),
        dest="sky_model",
        default="atmosphere",
        help="sky model (default atmosphere)",
    )
    add_sun_options(p)
    p.add_argument(
        "--from",
        dest="panorama",
        metavar="PANORAMA",
        help="resample this equirectangular HDRI (.hdr, .exr; 2:1, centre column "
        "north) instead of the sky model; its sun (the brightest compact spot) is "
        "taken out and written back as a round 0.533 deg disc of the same energy "
        "(with --sun-*: at that direction)",
    )
    p.add_argument(
        "--rotate",
        type=a.finite,
        metavar="DEG",
        help="with --from: turn the panorama about the vertical, clockwise (default 0)",
    )
    p.add_argument(
        "--exposure",
        type=a.exposure,
        default="auto",
        metavar="auto|EV",
        help="EV100 for .png output and --preview: 'auto' (default) meters the "
        "default camera's view of the map; stored in the EXR's metadata",
    )
    p.add_argument(
        "--wind",
        type=a.ranged(0, 40),
        metavar="M/S",
        help="the sea the .png is for: its unresolved ripples (bump tile + residual "
        "slopes) spread the sun term in alpha, as render does (default: the default "
        "scene's wind)",
    )
    p.add_argument(
        "--mss",
        type=a.ranged(0, 1),
        help="mean square slope spreading the sun term instead of --wind's",
    )
    p.add_argument(
        "--preview",
        metavar="PNG",
        help="also write a tone-mapped picture of the map with the horizon ring, the "
        "sun and N/E/S/W marked",
    )
    p.add_argument(
        "--quiet",
        action="store_true",
        help="no progress bar (it is drawn only on a terminal anyway)",
    )
    p.set_defaults(func=run)


ENVMAP_BYTES_PER_TEXEL = 200
ENVMAP_BASE_BYTES = 200 << 20


def run(ns: argparse.Namespace) -> int:
    # the sky models, the HDRI import and the meter load when the command runs: `seamirror
    # --help` stays light
    from ..exposure import meter, multiplier
    from ..hdri.panorama import read_panorama
    from ..hdri.panorama_map import panorama_map
    from ..sky.environment import scene_environment

    d = Scene()
    out = check_output(ns.output, (".exr", ".png"), "output")
    preview = check_output(ns.preview, (".png",), "preview") if ns.preview else None
    refuse_overwriting_inputs([out] + ([preview] if preview else []), {"from": ns.panorama})
    size = check_size(ns.size)
    # ~180 bytes a texel at the peak (measured: 0.24 GB at 1024, 0.80 GB at 2048)
    check_memory(
        ENVMAP_BYTES_PER_TEXEL * size * size + ENVMAP_BASE_BYTES,
        f"a {size}x{size} map",
        "use a smaller --size",
    )
    mss = _mss(ns) if out.suffix.lower() == ".png" else None  # checked before any work
    sun = sun_from_args(ns)
    if ns.panorama is None and ns.rotate is not None:
        raise SeamirrorError("--rotate only applies to a panorama given with --from")
    if ns.panorama is not None and ns.turbidity is not None:
        raise SeamirrorError("--turbidity only applies to the sky model, not to --from")
    if ns.panorama is not None:
        pano = read_panorama(ns.panorama)  # checked before anything is said or written
        _progress(
            f"resampling {ns.panorama} ({pano.shape[1]}x{pano.shape[0]}) into a "
            f"{size}x{size} polar map"
        )
        with _Bar("row bands", ns.quiet) as bar:
            env = panorama_map(pano, size, ns.rotate or 0.0, below=d.sky, on_progress=bar)
        if sun is not None:  # an explicit sun overrides the detected one (its disc moves)
            env.sun_direction = mapping.direction(*sun)
    else:
        t = check_turbidity(ns.turbidity if ns.turbidity is not None else d.sky.turbidity)
        az, el = sun if sun is not None else (d.sun.azimuth_deg, d.sun.elevation_deg)
        name = "Preetham" if ns.sky_model == "preetham" else "atmosphere"
        _progress(
            f"building a {size}x{size} {name} sky, turbidity {t:g}, "
            f"sun azimuth {az:.2f} elevation {el:.2f}"
        )
        # a date and place put the moon and the stars in the atmosphere sky, as in render
        dated = isinstance(ns.time, datetime) and ns.lat is not None
        sky = dataclasses.replace(
            d.sky,
            model=ns.sky_model,
            turbidity=t,
            map_size=size,
            time_utc=ns.time.isoformat() if dated else None,
            latitude_deg=ns.lat if dated else 0.0,
            longitude_deg=ns.lon if dated else 0.0,
        )
        with _Bar("rows", ns.quiet) as bar:
            env = scene_environment(Sun(azimuth_deg=az, elevation_deg=el), sky, on_progress=bar)
    ev = meter(env, d.camera, d.sea.water_albedo) if ns.exposure == "auto" else ns.exposure
    # files hold the sun disc in their texels (any reader sees it); the EXR also names it in
    # its metadata, so that load_polar_map takes exactly that disc out again
    if out.suffix.lower() == ".png":
        assert mss is not None  # computed above for every .png output
        write_classic_map(out, env, mss, multiplier(ev))
    else:
        write_polar_map(out, env, ev100=ev)
    if preview is not None:
        write_png(preview, preview_image(with_disc(env), multiplier(ev)))
    how = "auto" if ns.exposure == "auto" else "fixed"
    print(
        f"wrote {out} ({size}x{size})"
        + (f" and {preview}" if preview else "")
        + f", EV100 {ev:.2f} ({how})"
    )
    return 0


def _mss(ns: argparse.Namespace) -> float:
    if ns.mss is not None:
        if ns.wind is not None:
            raise SeamirrorError("give either --wind or --mss, not both")
        return ns.mss
    from ..inputs import sea_mss  # loads the pipelines (GL): only for a .png, when it runs

    sea = Scene().sea
    return sea_mss(sea if ns.wind is None else dataclasses.replace(sea, wind_speed=ns.wind))


def preview_image(env, exposure: float) -> np.ndarray:
    """The map tone-mapped, with the horizon ring, the sun and N/E/S/W marked (uint8 RGB)."""
    from PIL import Image, ImageDraw, ImageFont  # only for --preview, when it runs

    n = env.size
    img = Image.fromarray(to_uint8(tone_map(env.radiance, exposure)), "RGB")
    draw = ImageDraw.Draw(img)
    line = max(1, n // 512)
    cx, cy = mapping.uv_to_pixel(np.array([0.5, 0.5]), n)
    r = mapping.horizon_radius(env.k) * n
    draw.ellipse([cx - r, cy - r, cx + r, cy + r], outline=(255, 64, 64), width=line)
    font = ImageFont.load_default(size=max(10, n // 32))
    for name, az in (("N", 0.0), ("E", 90.0), ("S", 180.0), ("W", 270.0)):
        x, y = mapping.uv_to_pixel(mapping.polar_uv(mapping.direction(az, -4.5), env.k), n)
        draw.text((x, y), name, fill=(255, 255, 0), font=font, anchor="mm")
    if env.sun_direction is not None:
        x, y = mapping.uv_to_pixel(mapping.polar_uv(env.sun_direction, env.k), n)
        m = max(6, n // 60)
        up = env.sun_direction[2] > 0
        draw.ellipse(
            [x - m, y - m, x + m, y + m], outline=(255, 0, 255) if up else (0, 255, 255), width=line
        )
    return np.asarray(img, dtype=np.uint8)


class _Bar:
    """An ``on_progress(done, total)`` callback drawing a terminal progress bar."""

    def __init__(self, unit: str, quiet: bool) -> None:
        self.unit, self.quiet = unit, quiet
        self.bar: Progress | None = None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None:
            self.bar = Progress(total, self.unit, label="envmap", quiet=self.quiet)
        self.bar.advance(done - self.bar.done)

    def __enter__(self) -> _Bar:
        return self

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.close()


def _progress(message: str) -> None:
    print(f"seamirror envmap: {message} ...", file=sys.stderr, flush=True)
