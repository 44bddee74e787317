"""Sample i's scene, a function of (seed, i) and the config alone.

Every field has its own random stream: NumPy's ``SeedSequence(seed, spawn_key=(i, field))``
with ``field`` the CRC-32 of "table.key". So a sample never depends on which worker drew it
or in what order, and adding a field to a config leaves the other fields' draws as they were.
"""

from __future__ import annotations

import dataclasses
import math
import zlib
from datetime import UTC, datetime

import numpy as np

from ..astro.sun import sun_position
from ..errors import SeamirrorError
from ..fieldcheck import parse_utc
from ..pipelines import registry
from ..polar.mapping import direction
from ..scene import Camera, RenderSettings, Scene, Sea, Sky, Sun, Swell
from .config import CAMERA_DEFAULTS, DatasetConfig, Spec, size_of

MAX_SEED = 2**63 - 1
SEA_SEED_RANGE = 2**31  # a sea's wave seed, when the config leaves it to the sample


def check_seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise SeamirrorError(f"seed must be an integer in 0..2^63-1, not {seed!r}")
    return seed


def field_rng(seed: int, index: int, table: str, key: str) -> np.random.Generator:
    """The random stream of one field of sample ``index``."""
    tag = zlib.crc32(f"{table}.{key}".encode())
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index, tag)))


def draw_value(spec: Spec, rng: np.random.Generator):
    """One value of ``spec``; Python scalars (the same floats on every platform NumPy runs)."""
    value = _drawn(spec, rng)
    if spec.step is not None:
        return snapped(value, spec.step, *spec.bounds())
    return value


def snapped(value: float, step: float, lo: float, hi: float) -> float:
    """``value`` rounded to the nearest multiple of ``step`` in [lo, hi], as a short decimal
    (0.1 steps give 2.3, not 2.3000000000000003)."""
    k = min(max(round(value / step), math.ceil(lo / step - 1e-9)), math.floor(hi / step + 1e-9))
    return float(f"{k * step:.12g}")


def _drawn(spec: Spec, rng: np.random.Generator):
    if spec.kind == "fixed":
        return spec.args[0]
    if spec.kind == "choice":
        n = len(spec.args)
        if spec.weights is None:
            return spec.args[int(rng.integers(n))]
        w = np.asarray(spec.weights, float)
        cum = np.cumsum(w / w.sum())
        return spec.args[min(int(np.searchsorted(cum, rng.random(), side="right")), n - 1)]
    if spec.kind == "uniform":
        lo, hi = spec.args
        value = float(lo + (hi - lo) * rng.random())
        if spec.time:
            return datetime.fromtimestamp(round(value), UTC).isoformat().replace("+00:00", "Z")
        return value
    if spec.kind == "loguniform":
        lo, hi = spec.args
        return float(math.exp(math.log(lo) + (math.log(hi) - math.log(lo)) * rng.random()))
    if spec.kind == "normal":  # truncated by inversion: one draw, no rejection loop
        mean, std = spec.args
        assert spec.within is not None
        lo, hi = spec.within
        a, b = _phi((lo - mean) / std), _phi((hi - mean) / std)
        u = a + (b - a) * rng.random()
        return float(min(hi, max(lo, mean + std * _phi_inverse(u))))
    raise AssertionError(spec.kind)


def _phi(x: float) -> float:
    return 0.5 * math.erfc(-x / math.sqrt(2.0))


def _phi_inverse(p: float) -> float:
    """The standard normal quantile: Newton on erfc from a logistic start (to ~1e-12)."""
    p = min(max(p, 1e-300), 1.0 - 1e-16)
    x = math.log(p / (1.0 - p)) * 0.6  # logistic approximation
    for _ in range(60):
        err = _phi(x) - p
        step = err / (math.exp(-0.5 * x * x) / math.sqrt(2.0 * math.pi))
        x -= max(-2.0, min(2.0, step))
        if abs(step) < 1e-13:
            break
    return x


def suited_map_size(height: int) -> int:
    """A polar map size for an image ``height`` rows tall when the config does not fix one:
    the default pair's density (a 1024 map for 720 rows), in multiples of 64, 128..1024."""
    return int(min(1024, max(128, round(1024 * height / 720 / 64) * 64)))


def draw_swells(config: DatasetConfig, seed: int, index: int) -> tuple[Swell, ...]:
    """Sample ``index``'s swell systems: each ``[[sea.swell]]`` entry present with its
    probability, its fields drawn from streams of their own ("sea.swell.N.key")."""
    out = []
    for n, entry in enumerate(config.swells, start=1):
        table = f"sea.swell.{n}"
        present = field_rng(seed, index, table, "probability").random() < entry.probability
        values = {k: draw_value(spec, field_rng(seed, index, table, k)) for k, spec in entry.specs}
        if present:
            out.append(Swell(**values))
    return tuple(out)


def draw_scene(config: DatasetConfig, seed: int, index: int) -> Scene:
    """Sample ``index``'s scene, validated."""
    seed = check_seed(seed)

    def value(table: str, key: str, default):
        spec = config.spec(table, key)
        if spec is None:
            return default
        return draw_value(spec, field_rng(seed, index, table, key))

    def part(cls, table: str, skip=()):
        obj = cls()
        for f in dataclasses.fields(cls):
            if f.name in skip:
                continue
            setattr(obj, f.name, value(table, f.name, getattr(obj, f.name)))
        return obj

    sky = part(Sky, "sky")
    if sky.time_utc == "":
        sky.time_utc = None
    sea = part(Sea, "sea", skip=("seed",))
    if config.spec("sea", "seed") is None:  # a new sea for every sample
        sea.seed = int(field_rng(seed, index, "sea", "seed").integers(SEA_SEED_RANGE))
    else:
        sea.seed = value("sea", "seed", 1)
    if sea.period_s == 0.0:
        sea.period_s = None
    sea.swell = draw_swells(config, seed, index)
    render = part(RenderSettings, "render", skip=("debug_view",))
    width, height = size_of(value("render", "size", "640x360"))
    if config.spec("sky", "map_size") is None and not sky.env_path:
        sky.map_size = suited_map_size(height)
    sun = Sun()
    given_sun = config.spec("sun", "azimuth_deg") or config.spec("sun", "elevation_deg")
    if sky.time_utc is not None and not given_sun:  # the sun from the time and the place
        pos = sun_position(parse_utc(sky.time_utc), sky.latitude_deg, sky.longitude_deg)
        sun = Sun(azimuth_deg=float(pos.azimuth), elevation_deg=float(pos.elevation))
    else:
        sun = part(Sun, "sun")
    cam = {k: value("camera", k, v) for k, v in CAMERA_DEFAULTS.items()}
    heading = cam["heading_deg"]
    if config.spec("camera", "heading_from_sun_deg") is not None:
        heading = sun.azimuth_deg + cam["heading_from_sun_deg"]
    eye = (cam["x_m"], cam["y_m"], cam["height_m"])
    look = direction(heading, cam["pitch_deg"])
    reach = 1000.0  # metres to the look-at point: far enough for exact float directions
    look_at = tuple(float(e + reach * d) for e, d in zip(eye, look, strict=True))
    camera = Camera(
        eye=(float(eye[0]), float(eye[1]), float(eye[2])),
        look_at=look_at,  # type: ignore[arg-type]
        fov_deg=float(cam["fov_deg"]),
        width=width,
        height=height,
    )

    return registry.validate(Scene(camera=camera, sun=sun, sky=sky, sea=sea, render=render))
