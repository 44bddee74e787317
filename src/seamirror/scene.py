"""Scenes are plain data: camera, sun, sky, sea and render settings (no GL here).

``Scene()`` is the built-in default scene; ``load_scene(path)`` reads the same fields from TOML
(tables ``[camera]``, ``[sun]``, ``[sky]``, ``[sea]``, ``[render]``).
"""

from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass, field
from datetime import UTC
from pathlib import Path
from typing import Any

from .constants import LIMITS
from .errors import SeamirrorError

DEBUG_VIEWS = ("fresnel", "env", "etex", "normal", "bump", "sun", "variance")
SKY_MODELS = ("atmosphere", "preetham")
PIPELINES = ("classic", "modern", "reference", "phong", "spheremap")


@dataclass
class Camera:
    eye: tuple[float, float, float] = (0.0, 0.0, 6.0)  # metres; z is height above sea level
    look_at: tuple[float, float, float] = (0.0, 400.0, -10.0)  # a little below the horizon
    fov_deg: float = 50.0  # vertical field of view (gluPerspective)
    width: int = 1280
    height: int = 720

    def validate(self) -> None:
        check_fields(self, "camera")
        lim = LIMITS.coordinate_m
        for name in ("eye", "look_at"):
            v = getattr(self, name)
            if not all(abs(c) <= lim for c in v):
                raise SeamirrorError(
                    f"camera {name} must be within {lim:g} m of the origin, not {v!r}")
        if not (LIMITS.fov_min_deg <= self.fov_deg < 180.0):
            raise SeamirrorError(f"fov must be in [{LIMITS.fov_min_deg:g}, 180) degrees, "
                                 f"not {self.fov_deg!r}")
        edge = LIMITS.image_edge
        if not (1 <= self.width <= edge and 1 <= self.height <= edge):
            raise SeamirrorError(
                f"size must be WxH with both in 1..{edge}, not {self.width}x{self.height}")
        if not (0.1 <= self.eye[2] <= LIMITS.eye_height_m):
            raise SeamirrorError(f"eye must be 0.1..{LIMITS.eye_height_m:g} m above the sea, "
                                 f"not z = {self.eye[2]!r}")
        fwd = [b - a for a, b in zip(self.eye, self.look_at, strict=True)]
        norm = math.sqrt(sum(c * c for c in fwd))
        if norm == 0.0:
            raise SeamirrorError(f"look-at must differ from eye, both are {self.eye!r}")
        if math.hypot(fwd[0], fwd[1]) < 1e-4 * norm:
            raise SeamirrorError(
                f"look-at {self.look_at!r} is straight above or below eye {self.eye!r}: "
                "the view direction must not be vertical (up is +Z)")


@dataclass
class Sun:
    azimuth_deg: float = 8.0  # from north, clockwise toward east
    elevation_deg: float = 10.0  # above the horizon: late afternoon, glitter toward the eye

    def validate(self) -> None:
        check_fields(self, "sun")
        if not (-90.0 <= self.elevation_deg <= 90.0):
            raise SeamirrorError(
                f"sun elevation must be in [-90, 90] degrees, not {self.elevation_deg!r}")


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

    def validate(self) -> None:
        check_fields(self, "sky")
        lo, hi = LIMITS.map_size_min, LIMITS.map_size_max
        if not (lo <= self.map_size <= hi):
            raise SeamirrorError(f"map size must be in {lo}..{hi}, not {self.map_size!r}")
        from .envmap.preetham import check_turbidity

        check_turbidity(self.turbidity)
        if self.model not in SKY_MODELS:
            raise SeamirrorError(
                f"sky model must be one of {', '.join(SKY_MODELS)}, not {self.model!r}")
        from .exposure import check_exposure

        self.exposure = check_exposure(self.exposure)
        if self.time_utc is not None:
            parse_utc(self.time_utc)
        from .envmap.sunpos import check_latlon

        check_latlon(self.latitude_deg, self.longitude_deg)
        if not (0.0 <= self.below_strength <= 1.0):
            raise SeamirrorError(f"below strength must be in [0, 1], not {self.below_strength!r}")
        if not (0.0 <= self.below_saturation <= 1.0):
            raise SeamirrorError(
                f"below saturation must be in [0, 1], not {self.below_saturation!r}")
        if not all(0.0 <= c <= 1.0 for c in self.below_tint):
            raise SeamirrorError(
                f"below tint must be three numbers in [0, 1], not {self.below_tint!r}")
        if not (0.0 <= self.below_blend_deg <= 90.0):
            raise SeamirrorError(
                f"below blend must be in [0, 90] degrees, not {self.below_blend_deg!r}")


def parse_utc(text: str):
    """An ISO-8601 instant with a time zone ("Z" for UTC), or "now": an aware UTC datetime."""
    from datetime import datetime

    if not isinstance(text, str):
        raise SeamirrorError(f"time must be an ISO-8601 string, not {text!r}")
    if text.strip().lower() == "now":
        return datetime.now(UTC)
    try:
        when = datetime.fromisoformat(text.strip().replace("z", "Z"))
    except ValueError:
        raise SeamirrorError(
            f"time must be ISO-8601 like 2026-06-21T12:00:00Z, not {text!r}") from None
    if when.tzinfo is None:
        raise SeamirrorError(f"time needs a time zone (Z for UTC), not {text!r}")
    return when.astimezone(UTC)


@dataclass
class Sea:
    calm: bool = False  # a flat mirror: no geometric waves and no bumps
    wind_speed: float = 7.0  # m/s at 10 m
    wind_direction_deg: float = 200.0  # where the wind blows FROM, clockwise from north
    seed: int = 1
    # deep-water body colour as a fraction of the sky's mean brightness (classic pass 6);
    # (0, 0, 0) leaves the seed's pure mirror
    water_albedo: tuple[float, float, float] = (0.05, 0.12, 0.17)
    # seconds after which the sea repeats exactly (wave frequencies rounded to multiples of
    # 2 pi / period: a looping clip); None leaves the deep-water dispersion as it is
    period_s: float | None = None

    def validate(self) -> None:
        check_fields(self, "sea")
        if self.period_s is not None and not (math.isfinite(self.period_s)
                                              and self.period_s > 0.0):
            raise SeamirrorError(f"sea period must be > 0 s, not {self.period_s!r}")
        if not (0.0 <= self.wind_speed <= 40.0):
            raise SeamirrorError(f"wind speed must be in [0, 40] m/s, not {self.wind_speed!r}")
        if not math.isfinite(self.wind_direction_deg):
            raise SeamirrorError(
                f"wind direction must be finite, not {self.wind_direction_deg!r}")
        if not all(0.0 <= c <= 1.0 for c in self.water_albedo):
            raise SeamirrorError(
                f"water albedo must be three numbers in [0, 1], not {self.water_albedo!r}")
        if not (0 <= self.seed < 2**63):
            raise SeamirrorError(f"seed must be in 0..2^63-1, not {self.seed!r}")


@dataclass
class RenderSettings:
    pipeline: str = "classic"
    debug_view: str | None = None  # one of DEBUG_VIEWS, or None for the final image
    time: float = 0.0  # seconds of wave animation
    merged: bool = True  # classic: passes 3 and 4 as one (DST_ALPHA, SRC_ALPHA) pass
    grid: tuple[int, int] = (128, 96)  # projected sea grid, vertices across x down
    samples: int = 1  # multisample antialiasing: 1 (off), 2, 4 or 8 samples a pixel
    spp: int = 64  # reference: stratified jittered rays a pixel (box filter)

    def validate(self) -> None:
        check_fields(self, "render")
        if self.pipeline not in PIPELINES:
            raise SeamirrorError(
                f"pipeline must be one of {', '.join(PIPELINES)}, not {self.pipeline!r}")
        if self.debug_view is not None and self.debug_view not in DEBUG_VIEWS:
            raise SeamirrorError(
                f"debug view must be one of {', '.join(DEBUG_VIEWS)}, not {self.debug_view!r}")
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
            kind = typing.get_type_hints(type(self))[f.name]
            if not isinstance(part, kind):
                raise SeamirrorError(f"scene {f.name} must be a {kind.__name__}, not {part!r}")
            part.validate()
        return self


def check_time(t: object, what: str = "time") -> float:
    """Seconds of wave animation as a float: finite and within LIMITS.time_s."""
    if isinstance(t, bool) or not isinstance(t, (int, float)) and not _is_number(t):
        raise SeamirrorError(f"{what} must be a number of seconds, not {t!r}")
    value = float(t)  # type: ignore[arg-type]
    if not (math.isfinite(value) and abs(value) <= LIMITS.time_s):
        raise SeamirrorError(f"{what} must be finite and within +-{LIMITS.time_s:g} s, not {t!r}")
    return value


def _is_number(v: object) -> bool:
    import numbers

    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _checked(value: Any, hint: Any, where: str) -> Any:
    """``value`` as the annotated type ``hint`` (ints widen to floats, lists to tuples, NumPy
    scalars to Python ones), or a one-line error naming it. Every float must be finite."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return None
        kinds = [a for a in args if a is not type(None)]
        for inner in kinds[:-1]:  # e.g. exposure: "auto" (str) or an EV (float)
            try:
                return _checked(value, inner, where)
            except SeamirrorError:
                pass
        return _checked(value, kinds[-1], where)
    if origin is tuple:
        args = typing.get_args(hint)
        if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") \
                or len(value) != len(args):
            raise SeamirrorError(f"{where} must be {len(args)} numbers, not {value!r}")
        return tuple(_checked(v, a, where) for v, a in zip(value, args, strict=True))
    if hint is bool:
        if not isinstance(value, bool):
            raise SeamirrorError(f"{where} must be true or false, not {value!r}")
        return value
    if hint is int:
        import numbers

        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise SeamirrorError(f"{where} must be an integer, not {value!r}")
        return int(value)
    if hint is float:
        if not _is_number(value):
            raise SeamirrorError(f"{where} must be a number, not {value!r}")
        f = float(value)
        if not math.isfinite(f):
            raise SeamirrorError(f"{where} must be finite, not {value!r}")
        return f
    if hint is str:
        if not isinstance(value, str):
            raise SeamirrorError(f"{where} must be a string, not {value!r}")
        return value
    raise TypeError(f"no check for {hint!r}")  # a new field type: teach _checked about it


def check_fields(part: object, table: str) -> None:
    """Type-check and normalise every field of a scene part in place (see ``_checked``)."""
    hints = typing.get_type_hints(type(part))
    for f in dataclasses.fields(part):  # type: ignore[arg-type]
        value = _checked(getattr(part, f.name), hints[f.name], f"[{table}] {f.name}")
        object.__setattr__(part, f.name, value)


def dated(scene: Scene, when, lat_deg: float, lon_deg: float) -> Scene:
    """A copy of ``scene`` at this instant (an aware datetime) and place: the sun placed by
    ``sunpos``, and ``[sky] time_utc``/``latitude_deg``/``longitude_deg`` set, which place the
    moon and the stars. For animations through a day: one call per frame."""
    from .envmap.sunpos import sun_position

    pos = sun_position(when, lat_deg, lon_deg)
    return dataclasses.replace(
        scene, sun=Sun(azimuth_deg=pos.azimuth, elevation_deg=pos.elevation),
        sky=dataclasses.replace(scene.sky, time_utc=when.isoformat(), latitude_deg=lat_deg,
                                longitude_deg=lon_deg))


def load_scene(path: str | Path) -> Scene:
    """Read a scene from TOML; unknown tables or keys are errors, not silently ignored."""
    import tomllib

    p = Path(path)
    text = read_small_text(p, "scene file", LIMITS.scene_bytes)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SeamirrorError(f"scene file {str(p)!r} is not valid TOML: {exc}") from None
    except RecursionError:
        raise SeamirrorError(f"scene file {str(p)!r} is nested too deeply") from None
    scene = Scene()
    for table, values in data.items():
        if table not in {f.name for f in dataclasses.fields(Scene)} or not isinstance(values, dict):
            raise SeamirrorError(f"unknown scene table [{table}] in {str(p)!r}")
        part = getattr(scene, table)
        names = {f.name for f in dataclasses.fields(part)}
        for key, value in values.items():
            if key not in names:
                raise SeamirrorError(f"unknown key {key!r} in [{table}] of {str(p)!r}")
            if (table, key) == ("sky", "exposure"):  # "auto" or a number
                if isinstance(value, bool) or not isinstance(value, (str, int, float)):
                    raise SeamirrorError(f"[sky] exposure in {str(p)!r} must be \"auto\" or "
                                         f"an EV100 number, not {value!r}")
                setattr(part, key, value if isinstance(value, str) else float(value))
                continue
            if (table, key) == ("sky", "time_utc") and hasattr(value, "isoformat"):
                value = value.isoformat()  # a bare TOML date-time; parse_utc wants its zone
            default = getattr(part, key)
            if default is None and "float" in str(part.__dataclass_fields__[key].type):
                default = 0.0  # an optional number (sea period_s): read as a number
            setattr(part, key, _typed(value, default, f"[{table}] {key}", p))
    return scene.validate()


def read_small_text(path: Path, what: str, limit: int) -> str:
    """The UTF-8 text of a regular file of at most ``limit`` bytes, or a one-line error (a
    folder, a device like /dev/zero, a huge or binary file are refused before reading them)."""
    import stat

    try:
        st = path.stat()
        if not stat.S_ISREG(st.st_mode):
            raise SeamirrorError(f"{what} {str(path)!r} is not a regular file")
        if st.st_size > limit:
            raise SeamirrorError(f"{what} {str(path)!r} is {st.st_size} bytes, more than "
                                 f"{limit}")
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except FileNotFoundError:
        raise SeamirrorError(f"{what} not found: {str(path)!r}") from None
    except OSError as exc:
        raise SeamirrorError(f"cannot read {what} {str(path)!r}: {exc.strerror}") from None
    if len(data) > limit:
        raise SeamirrorError(f"{what} {str(path)!r} is more than {limit} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SeamirrorError(f"{what} {str(path)!r} is not UTF-8 text: {exc.reason} at byte "
                             f"{exc.start}") from None


def _typed(value, default, where: str, path: Path):
    """``value`` converted to the kind of ``default`` (the field's built-in value), or an error."""
    def bad(kind: str):
        return SeamirrorError(f"{where} in {str(path)!r} must be {kind}, not {value!r}")

    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise bad("true or false")
        return value
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad("an integer")
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad("a number")
        return float(value)
    if isinstance(default, tuple):
        if not isinstance(value, list) or len(value) != len(default):
            raise bad(f"a list of {len(default)} numbers")
        return tuple(_typed(v, d, where, path) for v, d in zip(value, default, strict=True))
    if not isinstance(value, str):  # the strings: env_path, debug_view, pipeline, model, ...
        raise bad("a string")
    return value
