"""Scenes are plain data: camera, sun, sky, sea and render settings (no GL, no pipelines here).

``Scene()`` is the built-in default scene; ``scene_file.load_scene(path)`` (also
``seamirror.load_scene``) reads the same fields from TOML. Every field is checked against its
annotation by ``fieldcheck`` when a part validates.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from .constants import BEAUFORT_PRESETS, LIMITS
from .errors import SeamirrorError
from .fieldcheck import (
    check_chlorophyll,
    check_exposure,
    check_fields,
    check_latlon,
    check_time,
    check_turbidity,
    parse_utc,
    type_hints,
)

SKY_MODELS = ("atmosphere", "preetham")
RIDES = ("fixed", "buoy")
EARTH_MODELS = ("round", "flat")  # [sea] earth (sea.earth keeps the geometry)
WATER_MODELS = ("case1", "albedo")


@dataclass
class Camera:
    eye: tuple[float, float, float] = (0.0, 0.0, 6.0)  # metres; z is height above sea level
    look_at: tuple[float, float, float] = (0.0, 400.0, -10.0)  # a little below the horizon
    fov_deg: float = 50.0  # vertical field of view (gluPerspective)
    width: int = 1280
    height: int = 720
    # -- the eye and the sea's surface: clearance and riding a buoy (see seamirror.ride) -------
    clearance_m: float = 0.5  # the eye is kept this far above the surface under it, metres
    ride: str = "fixed"  # "fixed": the eye stays where it is; "buoy": it floats with the sea
    mast_m: float = 3.0  # buoy: the eye's height above the waterline along the buoy's axis
    buoy_m: float = 4.0  # buoy: diameter of the hull, over which the surface is averaged

    def _validate_ride(self) -> None:
        if self.ride not in RIDES:
            raise SeamirrorError(
                f"camera ride must be one of {', '.join(RIDES)}, not {self.ride!r}"
            )
        if not (0.0 <= self.clearance_m <= 100.0):
            raise SeamirrorError(
                f"camera clearance must be in [0, 100] m, not {self.clearance_m!r}"
            )
        if not (0.1 <= self.mast_m <= 1000.0):
            raise SeamirrorError(f"camera mast must be in [0.1, 1000] m, not {self.mast_m!r}")
        if not (0.1 <= self.buoy_m <= 1000.0):
            raise SeamirrorError(f"camera buoy must be in [0.1, 1000] m, not {self.buoy_m!r}")

    def validate(self) -> None:
        check_fields(self, "camera")
        self._validate_ride()
        lim = LIMITS.coordinate_m
        for name in ("eye", "look_at"):
            v = getattr(self, name)
            if not all(abs(c) <= lim for c in v):
                raise SeamirrorError(
                    f"camera {name} must be within {lim:g} m of the origin, not {v!r}"
                )
        if not (LIMITS.fov_min_deg <= self.fov_deg < 180.0):
            raise SeamirrorError(
                f"fov must be in [{LIMITS.fov_min_deg:g}, 180) degrees, not {self.fov_deg!r}"
            )
        edge = LIMITS.image_edge
        if not (1 <= self.width <= edge and 1 <= self.height <= edge):
            raise SeamirrorError(
                f"size must be WxH with both in 1..{edge}, not {self.width}x{self.height}"
            )
        if not (0.1 <= self.eye[2] <= LIMITS.eye_height_m):
            raise SeamirrorError(
                f"eye must be 0.1..{LIMITS.eye_height_m:g} m above the sea, not z = {self.eye[2]!r}"
            )
        fwd = [b - a for a, b in zip(self.eye, self.look_at, strict=True)]
        norm = math.sqrt(sum(c * c for c in fwd))
        if norm == 0.0:
            raise SeamirrorError(f"look-at must differ from eye, both are {self.eye!r}")
        if math.hypot(fwd[0], fwd[1]) < 1e-4 * norm:
            raise SeamirrorError(
                f"look-at {self.look_at!r} is straight above or below eye {self.eye!r}: "
                "the view direction must not be vertical (up is +Z)"
            )


@dataclass
class Sun:
    azimuth_deg: float = 8.0  # from north, clockwise toward east
    elevation_deg: float = 10.0  # above the horizon: late afternoon, glitter toward the eye

    def validate(self) -> None:
        check_fields(self, "sun")
        if not (-90.0 <= self.elevation_deg <= 90.0):
            raise SeamirrorError(
                f"sun elevation must be in [-90, 90] degrees, not {self.elevation_deg!r}"
            )


@dataclass
class Sky:
    env_path: str | None = None  # a polar map file (PNG, HDR, EXR) instead of the built-in sky
    map_size: int = 1024  # edge of the generated polar map, texels
    # the built-in sky: "atmosphere" (physically based, day to night) or "preetham" (1999)
    model: str = "atmosphere"
    turbidity: float = 3.0  # haze: 2 = very clear, 3 = clear day, 6+ = hazy (both models)
    # "auto" (metered from the camera's view) or a fixed EV100 (e.g. 15 = sunny day)
    exposure: str | float = "auto"
    # an ISO-8601 instant (e.g. "2026-06-21T18:00:00Z") and a place: they put the moon (and
    # the stars) in the atmosphere sky; None = no moon. The [sun] table stays as given (the
    # CLI's --time/--lat/--lon set both from the same instant)
    time_utc: str | None = None
    latitude_deg: float = 0.0  # degrees north
    longitude_deg: float = 0.0  # degrees east
    moon: bool = True  # with time_utc: draw the moon (its light, its disc, its glitter)
    stars: bool = True  # with time_utc: draw the catalogue's stars at night
    below_strength: float = 0.35  # brightness of the below-horizon grey reflection band
    below_saturation: float = 0.25  # 0 = fully grey, 1 = the mirrored sky's own colours
    below_tint: tuple[float, float, float] = (0.85, 0.95, 1.0)  # linear RGB multiplier
    below_blend_deg: float = 3.0  # width of the smooth blend just below the horizon
    # the air between the eye and the sea (sky.aerial): distant sea dimmed and hazed by the
    # atmosphere sky's own air (modern and reference; a Preetham sky or a map file has no air
    # model to take it from, so there it is off)
    aerial_perspective: bool = True

    def validate(self) -> None:
        check_fields(self, "sky")
        lo, hi = LIMITS.map_size_min, LIMITS.map_size_max
        if not (lo <= self.map_size <= hi):
            raise SeamirrorError(f"map size must be in {lo}..{hi}, not {self.map_size!r}")
        check_turbidity(self.turbidity)
        if self.model not in SKY_MODELS:
            raise SeamirrorError(
                f"sky model must be one of {', '.join(SKY_MODELS)}, not {self.model!r}"
            )
        self.exposure = check_exposure(self.exposure)
        if self.time_utc is not None:
            parse_utc(self.time_utc)
        check_latlon(self.latitude_deg, self.longitude_deg)
        if not (0.0 <= self.below_strength <= 1.0):
            raise SeamirrorError(f"below strength must be in [0, 1], not {self.below_strength!r}")
        if not (0.0 <= self.below_saturation <= 1.0):
            raise SeamirrorError(
                f"below saturation must be in [0, 1], not {self.below_saturation!r}"
            )
        if not all(0.0 <= c <= 1.0 for c in self.below_tint):
            raise SeamirrorError(
                f"below tint must be three numbers in [0, 1], not {self.below_tint!r}"
            )
        if not (0.0 <= self.below_blend_deg <= 90.0):
            raise SeamirrorError(
                f"below blend must be in [0, 90] degrees, not {self.below_blend_deg!r}"
            )


@dataclass(frozen=True)
class Swell:
    hs_m: float = 1.0  # significant wave height, metres
    tp_s: float = 12.0  # peak period, seconds
    from_deg: float = 270.0  # where the swell comes FROM, clockwise from north (like the wind)
    spreading: float = 30.0  # cos-2s exponent s (15..75 for swell: larger is narrower)
    gamma: float = 7.0  # JONSWAP peak enhancement (5..10 for swell)
    # an Ochi-Hubble component instead of JONSWAP: its shape parameter lambda (1 is the
    # Pierson-Moskowitz shape, 2..6 narrow swell); None keeps the JONSWAP peak
    ochi_lambda: float | None = None

    def validate(self, where: str = "swell") -> None:
        check_fields(self, where)
        for name, lo, hi in (
            ("hs_m", 0.0, 30.0),
            ("tp_s", 1.0, 60.0),
            ("spreading", 1.0, 1000.0),
            ("gamma", 1.0, 20.0),
        ):
            v = getattr(self, name)
            if not (
                isinstance(v, (int, float))
                and not isinstance(v, bool)
                and math.isfinite(v)
                and (lo < v <= hi if name == "hs_m" else lo <= v <= hi)
            ):
                raise SeamirrorError(
                    f"{where} {name} must be in {'(' if name == 'hs_m' else '['}"
                    f"{lo:g}, {hi:g}], not {v!r}"
                )
        if self.ochi_lambda is not None and not (0.5 <= self.ochi_lambda <= 20.0):
            raise SeamirrorError(
                f"{where} ochi_lambda must be in [0.5, 20], not {self.ochi_lambda!r}"
            )
        if not math.isfinite(self.from_deg):
            raise SeamirrorError(f"{where} from_deg must be finite, not {self.from_deg!r}")


BEAUFORT_FORCES = range(13)  # 0 (calm) .. 12 (hurricane)


@dataclass
class Sea:
    calm: bool = False  # a flat mirror: no geometric waves and no bumps
    wind_speed: float = 7.0  # m/s at 10 m
    wind_direction_deg: float = 200.0  # where the wind blows FROM, clockwise from north
    seed: int = 1
    # the light from the water body: "case1" (modern, reference) scatters the sun and sky that
    # cross the surface back up through case-1 water of chlorophyll_mg_m3 (seamirror.water);
    # "albedo" (and classic, spheremap always) is water_albedo x the sky's mean brightness. A
    # scene file that sets water_albedo but not water means "albedo"
    water: str = "case1"
    chlorophyll_mg_m3: float = 0.1  # 0.01..30: clear open ocean ~0.03-0.1, blooms 3-30
    # deep-water body colour as a fraction of the sky's mean brightness (water = "albedo");
    # (0, 0, 0) leaves the seed's pure mirror
    water_albedo: tuple[float, float, float] = (0.05, 0.12, 0.17)
    # Fresnel and the reflected sky averaged over the facet slopes a pixel does not resolve
    # (modern, reference); false takes them at the pixel's mean normal (before issue 16)
    facet_fresnel: bool = True
    # seconds after which the sea repeats exactly (wave frequencies rounded to multiples of
    # 2 pi / period: a looping clip); None leaves the deep-water dispersion as it is
    period_s: float | None = None
    # whitecaps where the choppy sea folds (modern and reference pipelines); false leaves the
    # pure mirror of sky and sun
    foam: bool = True
    # -- the sea's weather beyond the wind: depth, fetch, swell, Beaufort presets ---------------
    depth_m: float | None = None  # water depth, metres (TMA spectrum, finite-depth dispersion)
    fetch_km: float | None = None  # wind fetch, km (JONSWAP fetch laws); None: fully developed
    swell: tuple[Swell, ...] = ()  # swell systems ([[sea.swell]]) added to the wind sea
    # a Beaufort force 0..12: when set it decides wind_speed and fetch_km (waves.beaufort)
    beaufort: int | None = None
    # "round": the sea drops d^2 / 2R with distance, the horizon dips sqrt(2h / R) (modern and
    # reference, sea.earth); "flat": the mean plane z = 0 to infinity (the seed's sea)
    earth: str = "round"

    def _validate_weather(self) -> None:
        if self.depth_m is not None and not self.depth_m > 0.0:
            raise SeamirrorError(
                f"sea depth must be > 0 m (omit it for deep water), not {self.depth_m!r}"
            )
        if self.fetch_km is not None and not (0.0 < self.fetch_km <= 1e5):
            raise SeamirrorError(f"fetch must be in (0, 1e5] km, not {self.fetch_km!r}")
        for i, sw in enumerate(self.swell):
            sw.validate(f"[[sea.swell]] {i + 1}")
        if self.beaufort is not None:
            if self.beaufort not in BEAUFORT_FORCES:
                raise SeamirrorError(f"Beaufort force must be 0..12, not {self.beaufort!r}")
            self.wind_speed, self.fetch_km = BEAUFORT_PRESETS[self.beaufort]

    def validate(self) -> None:
        check_fields(self, "sea")
        self._validate_weather()
        if self.period_s is not None and not (math.isfinite(self.period_s) and self.period_s > 0.0):
            raise SeamirrorError(f"sea period must be > 0 s, not {self.period_s!r}")
        if not (0.0 <= self.wind_speed <= 40.0):
            raise SeamirrorError(f"wind speed must be in [0, 40] m/s, not {self.wind_speed!r}")
        if not math.isfinite(self.wind_direction_deg):
            raise SeamirrorError(f"wind direction must be finite, not {self.wind_direction_deg!r}")
        if self.water not in WATER_MODELS:
            raise SeamirrorError(
                f"sea water must be one of {', '.join(WATER_MODELS)}, not {self.water!r}"
            )
        check_chlorophyll(self.chlorophyll_mg_m3)
        if not all(0.0 <= c <= 1.0 for c in self.water_albedo):
            raise SeamirrorError(
                f"water albedo must be three numbers in [0, 1], not {self.water_albedo!r}"
            )
        if self.earth not in EARTH_MODELS:
            raise SeamirrorError(
                f"sea earth must be one of {', '.join(EARTH_MODELS)}, not {self.earth!r}"
            )
        if not (0 <= self.seed < 2**63):
            raise SeamirrorError(f"seed must be in 0..2^63-1, not {self.seed!r}")


@dataclass
class RenderSettings:
    # a registered pipeline's name (pipelines.registry checks it: scenes know no pipelines);
    # "modern" is per-pixel HDR, "classic" the seed's multipass form
    pipeline: str = "modern"
    debug_view: str | None = None  # a debug view some pipeline declares, or None: the image
    time: float = 0.0  # seconds of wave animation
    merged: bool = True  # classic: passes 3 and 4 as one (DST_ALPHA, SRC_ALPHA) pass
    grid: tuple[int, int] = (128, 96)  # projected sea grid, vertices across x down
    samples: int = 1  # multisample antialiasing: 1 (off), 2, 4 or 8 samples a pixel
    spp: int = 64  # reference: stratified jittered rays a pixel (box filter)
    # modern: the facet lattice's sparkles and the circumsolar rings (False: the Cox-Munk lobe
    # and the map's mips alone, the glitter as it was before them; bench times both)
    sparkles: bool = True

    def validate(self) -> None:
        check_fields(self, "render")
        if not self.pipeline:
            raise SeamirrorError("pipeline must be a pipeline's name, not ''")
        check_time(self.time)
        if self.samples not in (1, 2, 4, 8):
            raise SeamirrorError(f"samples must be 1, 2, 4 or 8, not {self.samples!r}")
        if not (1 <= self.spp <= 65536):
            raise SeamirrorError(f"spp must be in 1..65536, not {self.spp!r}")
        if min(self.grid) < 2 or max(self.grid) > 2048:
            raise SeamirrorError(f"grid must be two sizes in 2..2048, not {self.grid!r}")


@dataclass
class Scene:
    camera: Camera = field(default_factory=Camera)
    sun: Sun = field(default_factory=Sun)
    sky: Sky = field(default_factory=Sky)
    sea: Sea = field(default_factory=Sea)
    render: RenderSettings = field(default_factory=RenderSettings)

    def validate(self) -> Scene:
        """Check every field (types, finiteness, ranges) in place; return the scene."""
        for f in dataclasses.fields(self):
            part = getattr(self, f.name)
            kind = type_hints(type(self))[f.name]  # type: ignore[arg-type]
            if not isinstance(part, kind):
                raise SeamirrorError(f"scene {f.name} must be a {kind.__name__}, not {part!r}")
            part.validate()
        return self
