"""Scene options shared by render, passes, bench and animate: argparse -> Scene."""

from __future__ import annotations

import argparse
import dataclasses
from datetime import datetime

from ..constants import LIMITS
from ..pipelines import registry
from ..scene import EARTH_MODELS, RIDES, SKY_MODELS, Scene, Sun
from ..scene_file import load_scene
from . import args as a
from .options import add_sun_options, sun_from_args
from .sea_options import add_water_options, add_weather_options, sea_from_args

# the namespace attribute of a pipeline's own option: this prefix and its RenderSettings field
OPTION_DEST = "pipeline_option_"


def time_or_date(text: str) -> float | datetime:
    """``--time``: seconds of wave animation, or an ISO-8601 UTC instant that places the sun."""
    try:
        float(text)
    except ValueError:
        pass
    else:
        return a.seconds(text)
    if text.strip().lower() == "now":
        return a.utc_datetime(text)
    try:
        when = datetime.fromisoformat(text.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be seconds, 'now' or an ISO-8601 time like 2026-06-21T12:00:00Z, not {text!r}"
        ) from None
    return a.utc_datetime(when.isoformat())  # refuses a time without a zone


def add_scene_options(p: argparse.ArgumentParser) -> None:
    d = Scene()
    p.add_argument(
        "--scene",
        metavar="TOML",
        help="start from a scene file (tables [camera], "
        "[sun], [sky], [sea], [render]); the options below override it",
    )
    p.add_argument(
        "--size",
        type=a.size,
        metavar="WxH",
        help=f"image size (default {d.camera.width}x{d.camera.height})",
    )
    p.add_argument(
        "--pipeline",
        choices=registry.names(),
        help=f"rendering pipeline (default {d.render.pipeline}): "
        + "; ".join(f"{c.name}: {_lower(c.summary)}" for c in registry.pipelines()),
    )
    p.add_argument(
        "--eye",
        type=a.vec3,
        metavar="X,Y,Z",
        help=f"eye position in metres, Z up (default {','.join(map(str, d.camera.eye))})",
    )
    p.add_argument(
        "--look-at",
        type=a.vec3,
        metavar="X,Y,Z",
        help=f"point the camera looks at (default {','.join(map(str, d.camera.look_at))})",
    )
    p.add_argument(
        "--fov",
        type=a.ranged(LIMITS.fov_min_deg, 180, open_hi=True),
        metavar="DEG",
        help=f"vertical field of view in degrees (default {d.camera.fov_deg:g})",
    )
    p.add_argument(
        "--ride",
        choices=RIDES,
        help="'fixed' (default: the eye stays put, kept "
        f"{d.camera.clearance_m:g} m above the waves) or 'buoy' (the eye floats on a "
        "buoy moored at the eye's x, y: heave, pitch and roll from the sea)",
    )
    p.add_argument(
        "--mast",
        type=a.ranged(0.1, 1000.0),
        metavar="M",
        help=f"buoy ride: the eye's height above the waterline (default {d.camera.mast_m:g})",
    )
    p.add_argument(
        "--time",
        type=time_or_date,
        metavar="SECONDS|UTC|now",
        help="seconds of wave animation (default 0), or an ISO-8601 UTC time (or "
        "'now') that places the sun, the moon and the stars with --lat and --lon",
    )
    add_sun_options(p)
    p.add_argument(
        "--env",
        metavar="FILE",
        help="use this polar environment map (PNG, HDR, EXR, "
        "e.g. written by 'seamirror envmap') instead of the built-in sky",
    )
    p.add_argument(
        "--sky",
        choices=SKY_MODELS,
        dest="sky_model",
        help=f"built-in sky model (default {d.sky.model}: physically based, "
        "noon to night; preetham: the 1999 analytic daylight sky)",
    )
    p.add_argument(
        "--exposure",
        type=a.exposure,
        metavar="auto|EV",
        help="'auto' (default: metered from the view, like a camera) or a fixed "
        "EV100 (e.g. 15 sunny day, 9 sunset, 0 twilight, -3 full moon)",
    )
    p.add_argument("--calm", action="store_true", help="a flat sea: no geometric waves, no bumps")
    p.add_argument(
        "--wind",
        type=a.ranged(0, 40),
        metavar="M/S",
        help=f"wind speed at 10 m (default {d.sea.wind_speed:g})",
    )
    p.add_argument(
        "--wind-direction",
        type=a.finite,
        metavar="DEG",
        help="direction the wind blows from, clockwise from north "
        f"(default {d.sea.wind_direction_deg:g})",
    )
    p.add_argument("--seed", type=a.nonnegative_int, help=f"wave seed (default {d.sea.seed})")
    p.add_argument(
        "--no-foam",
        action="store_true",
        help="no whitecaps: the pure mirror of sky and sun (as [sea] foam = false)",
    )
    p.add_argument(
        "--earth",
        choices=EARTH_MODELS,
        help=f"the sea's shape (default {d.sea.earth}: it drops d^2/2R, the horizon dips "
        "sqrt(2h/R); flat: the plane z = 0 to infinity) (modern, reference)",
    )
    p.add_argument(
        "--no-aerial",
        action="store_true",
        help="no air between the eye and the sea: distant sea keeps its contrast "
        "(as [sky] aerial_perspective = false)",
    )
    add_water_options(p, d.sea)
    add_weather_options(p)
    p.add_argument(
        "--grid",
        type=a.size,
        metavar="COLSxROWS",
        help="projected sea grid, vertices across and down (default "
        f"{'x'.join(map(str, d.render.grid))})",
    )
    for field, (opt, users) in registry.options().items():
        p.add_argument(
            opt.flag,
            dest=OPTION_DEST + field,
            default=None,
            **opt.argparse,
            help=f"{', '.join(users)}: {opt.help}"
            + (
                ""
                if "action" in opt.argparse or "default" in opt.help
                else f" (default {getattr(d.render, field)})"
            ),
        )  # a flag has none
    views = "; ".join(
        f"{c.name}: {', '.join(c.debug_views)}" for c in registry.pipelines() if c.debug_views
    )
    p.add_argument(
        "--debug-view",
        choices=registry.debug_views(),
        help=f"write one linear quantity (value x 255) instead of the image ({views})",
    )


def _lower(summary: str) -> str:
    """A summary sentence as a clause of the help text."""
    text = summary.rstrip(".")
    word = text.split(maxsplit=1)[0] if text else ""
    plain = len(word) == 1 or word[1:].islower()  # "The", "A"; not "HDR" or "OpenGL"
    return text[:1].lower() + text[1:] if plain else text


def _set(obj, **changes):
    return dataclasses.replace(obj, **{k: v for k, v in changes.items() if v is not None})


def scene_from_args(ns: argparse.Namespace) -> Scene:
    scene = load_scene(ns.scene) if ns.scene else Scene()
    width, height = ns.size if ns.size else (None, None)
    cam = _set(
        scene.camera,
        eye=ns.eye,
        look_at=ns.look_at,
        fov_deg=ns.fov,
        width=width,
        height=height,
        ride=ns.ride,
        mast_m=ns.mast,
    )
    seconds = ns.time if isinstance(ns.time, float) else None
    asked = sun_from_args(ns)
    sun = scene.sun if asked is None else Sun(azimuth_deg=asked[0], elevation_deg=asked[1])
    sky = _set(
        scene.sky,
        env_path=ns.env,
        turbidity=ns.turbidity,
        exposure=ns.exposure,
        model=ns.sky_model,
        aerial_perspective=False if getattr(ns, "no_aerial", False) else None,
    )
    if isinstance(ns.time, datetime) and ns.lat is not None and ns.lon is not None:
        sky = dataclasses.replace(
            sky, time_utc=ns.time.isoformat(), latitude_deg=ns.lat, longitude_deg=ns.lon
        )
    sea = _set(
        scene.sea,
        wind_speed=ns.wind,
        wind_direction_deg=ns.wind_direction,
        seed=ns.seed,
        calm=True if ns.calm else None,
        foam=False if getattr(ns, "no_foam", False) else None,
        earth=getattr(ns, "earth", None),
        # a chlorophyll given means the case-1 model (a scene file's "albedo" left otherwise)
        water=ns.water or ("case1" if ns.chlorophyll is not None else None),
        chlorophyll_mg_m3=ns.chlorophyll,
        facet_fresnel=False if ns.no_facet_fresnel else None,
    )
    sea = sea_from_args(sea, ns)
    own = {k[len(OPTION_DEST) :]: v for k, v in vars(ns).items() if k.startswith(OPTION_DEST)}
    render = _set(
        scene.render,
        pipeline=ns.pipeline,
        time=seconds,
        grid=ns.grid,
        debug_view=ns.debug_view,
        **own,
    )
    return registry.validate(Scene(cam, sun, sky, sea, render))
