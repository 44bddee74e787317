"""The sampling config of a dataset: how each scene field is drawn, read from TOML and checked
before anything renders.

A config has the scene file's tables, ``[camera] [sun] [sky] [sea] [render]``, plus
``[labels]``. Each key holds either a fixed value (as in a scene file) or one distribution:

    wind_speed = { uniform = [0.5, 20.0] }
    height_m = { loguniform = [2.0, 120.0] }
    pitch_deg = { normal = [-4.0, 5.0], within = [-30.0, 10.0] }   # truncated to `within`
    model = { choice = ["atmosphere", "preetham"], weights = [3, 1] }
    time_utc = { uniform = ["2026-01-01T00:00:00Z", "2027-01-01T00:00:00Z"] }
    turbidity = { uniform = [2.0, 6.0], step = 0.1 }                # on a grid of 0.1

``[camera]`` is described the way a dataset wants it (height, heading, pitch, fov, position),
not by eye/look-at; every other table takes the fields of its ``seamirror.scene`` part, so a
field a newer scene gains is drawable without a change here. ``[render] size = "WxH"``.
``[[sea.swell]]`` entries draw swell systems the same way (each field of ``Swell``), each
present in a ``probability`` share of the samples.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from ..constants import EARTH, LIMITS
from ..errors import SeamirrorError
from ..fieldcheck import parse_utc
from ..pipelines import registry
from ..scene import Camera, RenderSettings, Scene, Sea, Sky, Sun, Swell
from ..scene_file import _typed, read_small_text
from ..waves.ocean import longest_swell_m

# the [camera] keys of a config and their values when a config leaves them out
CAMERA_DEFAULTS: dict[str, float] = {
    "height_m": 6.0,
    "heading_deg": 0.0,
    "pitch_deg": -2.0,
    "fov_deg": 50.0,
    "x_m": 0.0,
    "y_m": 0.0,
    # heading relative to the sun's azimuth (instead of heading_deg): 0 looks at the sun
    "heading_from_sun_deg": math.nan,
}
PITCH_LIMIT_DEG = 89.0  # the view may not be vertical (up is +Z)
LABEL_DEFAULTS: dict[str, float] = {
    # a pixel is glint where the sun's reflected radiance times the exposure reaches this:
    # 1.0 is what a white surface lit to the metered exposure would show (before the tone curve)
    "glint_threshold": 1.0,
}
DEFAULT_SIZE = (640, 360)
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "choice")
_PARTS = {"sun": Sun, "sky": Sky, "sea": Sea, "render": RenderSettings}
# render fields a dataset decides itself (the debug view is how maps are made, not a choice)
_RENDER_EXCLUDED = ("debug_view",)


@dataclass(frozen=True)
class Spec:
    """How one field is drawn: ``kind`` "fixed" (``args[0]``) or one of DISTRIBUTIONS."""

    kind: str
    args: tuple
    weights: tuple[float, ...] | None = None
    within: tuple[float, float] | None = None
    time: bool = False  # a uniform over two ISO-8601 instants (sky.time_utc)
    # a number drawn, then snapped to the nearest multiple of ``step`` inside its range (a
    # field whose every value has tables of its own, like turbidity, keeps them few)
    step: float | None = None

    def to_toml(self) -> Any:
        """The spec as written in a config (the manifest keeps the config in this form)."""
        if self.kind == "fixed":
            return _plain(self.args[0])
        out: dict[str, Any] = {self.kind: [_plain(a) for a in self.args]}
        if self.weights is not None:
            out["weights"] = list(self.weights)
        if self.within is not None:
            out["within"] = list(self.within)
        if self.step is not None:
            out["step"] = self.step
        return out

    def bounds(self) -> tuple[float, float]:
        """The range a number spec draws from (a normal's ``within``)."""
        lo, hi = self.within if self.kind == "normal" and self.within else self.args
        return float(lo), float(hi)


def _plain(v: Any) -> Any:
    return list(v) if isinstance(v, tuple) else v


SWELL_TABLE = "sea.swell"  # the specs of one [[sea.swell]] entry are checked as this table


@dataclass(frozen=True)
class SwellSpec:
    """One ``[[sea.swell]]`` entry of a config: the share of samples that have it and how each
    of its fields (those of ``seamirror.scene.Swell``) is drawn; fields not named keep Swell's
    defaults."""

    probability: float = 1.0
    specs: tuple[tuple[str, Spec], ...] = ()

    def to_toml(self) -> dict:
        out: dict[str, Any] = {"probability": self.probability}
        out.update((k, spec.to_toml()) for k, spec in self.specs)
        return dict(sorted(out.items()))


@dataclass
class DatasetConfig:
    """Parsed and checked specs, keyed by (table, key); fields not named keep the defaults."""

    specs: dict[tuple[str, str], Spec] = field(default_factory=dict)
    labels: dict[str, float] = field(default_factory=lambda: dict(LABEL_DEFAULTS))
    source: str = "<default>"
    swells: tuple[SwellSpec, ...] = ()  # [[sea.swell]] entries, in order

    def spec(self, table: str, key: str) -> Spec | None:
        return self.specs.get((table, key))

    def with_size(self, width: int, height: int) -> DatasetConfig:
        """The same config at a fixed image size (``--size``)."""
        specs = dict(self.specs)
        specs[("render", "size")] = Spec("fixed", (f"{width}x{height}",))
        _check_size(f"{width}x{height}", "--size")
        return dataclasses.replace(self, specs=specs)

    def to_dict(self) -> dict:
        """The config as a TOML-shaped dict (tables of keys), sorted: what the manifest holds."""
        out: dict[str, dict] = {}
        for (table, key), spec in sorted(self.specs.items()):
            out.setdefault(table, {})[key] = spec.to_toml()
        if self.swells:
            out.setdefault("sea", {})["swell"] = [sw.to_toml() for sw in self.swells]
            out["sea"] = dict(sorted(out["sea"].items()))
        out["labels"] = dict(sorted(self.labels.items()))
        return out


def allowed_keys(table: str) -> tuple[str, ...]:
    if table == "camera":
        return tuple(CAMERA_DEFAULTS)
    if table == "labels":
        return tuple(LABEL_DEFAULTS)
    if table == "render":
        names = [f.name for f in dataclasses.fields(RenderSettings)]
        return (*[n for n in names if n not in _RENDER_EXCLUDED], "size")
    if table == SWELL_TABLE:
        return tuple(f.name for f in dataclasses.fields(Swell))
    return tuple(f.name for f in dataclasses.fields(_PARTS[table]))


TABLES = ("camera", "sun", "sky", "sea", "render", "labels")


def default_config_text() -> str:
    """The shipped default config (day, twilight and night; calm to gale; deck to drone)."""
    return resources.files(__package__).joinpath("default.toml").read_text("utf-8")


def load_config(path: str | Path | None = None) -> DatasetConfig:
    """The config at ``path`` (None: the shipped default), every value checked."""
    if path is None:
        return parse_config(default_config_text(), "the default config")
    p = Path(path)
    return parse_config(read_small_text(p, "dataset config", LIMITS.scene_bytes), repr(str(p)))


def parse_config(text: str, where: str) -> DatasetConfig:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SeamirrorError(f"dataset config {where} is not valid TOML: {exc}") from None
    config = DatasetConfig(source=where)
    for table, values in data.items():
        if table not in TABLES or not isinstance(values, dict):
            raise SeamirrorError(
                f"unknown table [{table}] in dataset config {where} (tables: {', '.join(TABLES)})"
            )
        keys = allowed_keys(table)
        for key, value in values.items():
            if key not in keys:
                raise SeamirrorError(
                    f"unknown key {key!r} in [{table}] of dataset config "
                    f"{where} (keys: {', '.join(keys)})"
                )
            name = f"[{table}] {key}"
            if table == "labels":
                if (
                    isinstance(value, bool)
                    or not isinstance(value, (int, float))
                    or not math.isfinite(value)
                    or value <= 0
                ):
                    raise SeamirrorError(f"{name} must be a number > 0, not {value!r}")
                config.labels[key] = float(value)
                continue
            if (table, key) == ("sea", "swell"):
                config.swells = _parse_swells(value, where)
                continue
            config.specs[(table, key)] = _parse_spec(table, key, value, name)
    _check_combinations(config)
    return config


def _parse_swells(value: Any, where: str) -> tuple[SwellSpec, ...]:
    """``[[sea.swell]]`` entries: each key of Swell fixed or drawn, plus ``probability``."""
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise SeamirrorError(
            f"[sea] swell of dataset config {where} must be [[sea.swell]] tables, not {value!r}"
        )
    keys = (*allowed_keys(SWELL_TABLE), "probability")
    out = []
    for i, entry in enumerate(value):
        table = f"[[sea.swell]] {i + 1}"
        specs = []
        probability = 1.0
        for key, v in entry.items():
            if key not in keys:
                raise SeamirrorError(
                    f"unknown key {key!r} in {table} of dataset config {where} "
                    f"(keys: {', '.join(keys)})"
                )
            if key == "probability":
                if (
                    isinstance(v, bool)
                    or not isinstance(v, (int, float))
                    or not 0.0 <= v <= 1.0  # NaN fails too
                ):
                    raise SeamirrorError(f"{table} probability must be in [0, 1], not {v!r}")
                probability = float(v)
                continue
            specs.append((key, _parse_spec(SWELL_TABLE, key, v, f"{table} {key}")))
        _check_swell_fits(dict(specs).get("tp_s"), table)
        out.append(SwellSpec(probability, tuple(specs)))
    return tuple(out)


def _check_swell_fits(spec: Spec | None, table: str) -> None:
    """The longest period a swell spec can draw must fit the wave cascades (deep water, where a
    period's wavelength is longest), said before anything renders."""
    tp = max(_candidates(spec)) if spec is not None else Swell().tp_s
    wavelength = EARTH.g * tp * tp / (2.0 * math.pi)
    longest = longest_swell_m()
    if wavelength > longest:
        t_fit = math.sqrt(2.0 * math.pi * longest / EARTH.g)
        raise SeamirrorError(
            f"{table} tp_s = {tp:g}: a swell peak of {wavelength:.0f} m is longer than the "
            f"cascades hold (periods up to {t_fit:.1f} s in deep water)"
        )


def _parse_spec(table: str, key: str, value: Any, name: str) -> Spec:
    if isinstance(value, dict):
        kinds = [k for k in value if k in DISTRIBUTIONS]
        extra = sorted(set(value) - set(DISTRIBUTIONS) - {"weights", "within", "step"})
        if len(kinds) != 1 or extra:
            raise SeamirrorError(
                f"{name} must be a value or one of "
                f"{{ {' | '.join(k + ' = [...]' for k in DISTRIBUTIONS)} }}, "
                f"not {value!r}"
            )
        kind = kinds[0]
        spec = _distribution(table, key, kind, value, name)
    else:
        spec = Spec("fixed", (_coerced(table, key, value, name),))
    for candidate in _candidates(spec):  # every value the spec can give must be valid
        _check_value(table, key, candidate, f"{name} = {_show(candidate)}")
    return spec


def _show(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else repr(v)


def _numbers(args: Any, count: int, name: str, what: str) -> tuple[float, ...]:
    if (
        not isinstance(args, list)
        or len(args) != count
        or any(
            isinstance(a, bool) or not isinstance(a, (int, float)) or not math.isfinite(a)
            for a in args
        )
    ):
        raise SeamirrorError(f"{name} {what} must be {count} finite numbers, not {args!r}")
    return tuple(float(a) for a in args)


def _distribution(table: str, key: str, kind: str, value: dict, name: str) -> Spec:
    if "weights" in value and kind != "choice":
        raise SeamirrorError(f"{name}: weights belong to a choice, not a {kind}")
    if "within" in value and kind != "normal":
        raise SeamirrorError(f"{name}: within belongs to a normal, not a {kind}")
    if "step" in value and (kind == "choice" or (table, key) == ("sky", "time_utc")):
        raise SeamirrorError(f"{name}: step belongs to a number's uniform, loguniform or normal")
    spec = _distribution_spec(table, key, kind, value, name)
    if "step" in value:
        spec = dataclasses.replace(spec, step=_step(value["step"], spec, name))
    return spec


def _step(step: Any, spec: Spec, name: str) -> float:
    if isinstance(step, bool) or not isinstance(step, (int, float)) or not math.isfinite(step):
        raise SeamirrorError(f"{name} step must be a number > 0, not {step!r}")
    step = float(step)
    lo, hi = spec.bounds()
    if not (step > 0 and math.floor(hi / step + 1e-9) >= math.ceil(lo / step - 1e-9)):
        raise SeamirrorError(
            f"{name} step must be > 0 with a multiple of it in [{lo:g}, {hi:g}], not {step!r}"
        )
    return step


def _distribution_spec(table: str, key: str, kind: str, value: dict, name: str) -> Spec:
    args = value[kind]
    if kind == "choice":
        if not isinstance(args, list) or not args:
            raise SeamirrorError(f"{name} choice must be a non-empty list, not {args!r}")
        values = tuple(_coerced(table, key, v, name) for v in args)
        weights = None
        if "weights" in value:
            weights = _numbers(value["weights"], len(values), name, "weights")
            if any(w < 0 for w in weights) or sum(weights) <= 0:
                raise SeamirrorError(
                    f"{name} weights must be >= 0 with a positive sum, not {value['weights']!r}"
                )
        return Spec("choice", values, weights=weights)
    if (table, key) == ("sky", "time_utc"):
        if kind != "uniform" or not isinstance(args, list) or len(args) != 2:
            raise SeamirrorError(
                f"{name} takes a fixed instant or uniform = [first, last] instants, not {value!r}"
            )
        a, b = (parse_utc(v.isoformat() if hasattr(v, "isoformat") else v) for v in args)
        if not a < b:
            raise SeamirrorError(f"{name} uniform needs first < last, not {args!r}")
        return Spec("uniform", (a.timestamp(), b.timestamp()), time=True)
    if not isinstance(_default(table, key), float):
        raise SeamirrorError(f"{name} is not a number: it takes a value or a choice, not a {kind}")
    if kind == "normal":
        mean, std = _numbers(args, 2, name, "normal = [mean, std]")
        if "within" not in value:
            raise SeamirrorError(f"{name} normal needs within = [lo, hi] (it is truncated)")
        lo, hi = _numbers(value["within"], 2, name, "within")
        if not (std > 0 and lo < hi):
            raise SeamirrorError(f"{name} normal needs std > 0 and lo < hi, not {value!r}")
        return Spec("normal", (mean, std), within=(lo, hi))
    lo, hi = _numbers(args, 2, name, f"{kind} = [lo, hi]")
    if not lo <= hi:
        raise SeamirrorError(f"{name} {kind} needs lo <= hi, not {args!r}")
    if kind == "loguniform" and lo <= 0:
        raise SeamirrorError(f"{name} loguniform needs lo > 0, not {args!r}")
    return Spec(kind, (lo, hi))


def _default(table: str, key: str) -> Any:
    if table == "camera":
        return CAMERA_DEFAULTS[key]
    if (table, key) == ("render", "size"):
        return "640x360"
    if (table, key) == ("sea", "period_s"):
        return 0.0
    if (table, key) == ("sky", "exposure"):
        return "auto"
    if table == SWELL_TABLE:  # an optional number (ochi_lambda) is drawn as a number
        value = getattr(Swell(), key)
        return 0.0 if value is None else value
    value = getattr(_PARTS[table](), key)
    if value is None:  # an optional field: drawn as what its annotation holds besides None
        kind = str(next(f.type for f in dataclasses.fields(_PARTS[table]) if f.name == key))
        return 0.0 if "float" in kind else 0 if "int" in kind else ""
    return value


def _coerced(table: str, key: str, value: Any, name: str) -> Any:
    if (table, key) == ("sky", "exposure"):
        if isinstance(value, bool) or not isinstance(value, (str, int, float)):
            raise SeamirrorError(f'{name} must be "auto" or an EV100 number, not {value!r}')
        return value if isinstance(value, str) else float(value)
    if (table, key) == ("sky", "time_utc") and hasattr(value, "isoformat"):
        value = value.isoformat()
    where = Path("dataset config")
    try:
        return _typed(value, _default(table, key), name, where)
    except SeamirrorError as exc:
        raise SeamirrorError(str(exc).replace(" in 'dataset config'", "")) from None


def _candidates(spec: Spec) -> list[Any]:
    if spec.time:
        return []  # both ends were parsed as instants
    if spec.kind in ("fixed", "choice"):
        return list(spec.args)
    if spec.kind == "normal":
        return list(spec.within or ())
    return list(spec.args)


def _check_size(text: str, name: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in str(text).lower().split("x"))
    except ValueError:
        raise SeamirrorError(f"{name} must be WxH like 640x360, not {text!r}") from None
    edge = LIMITS.image_edge
    if not (1 <= w <= edge and 1 <= h <= edge):
        raise SeamirrorError(f"{name} must be WxH with both in 1..{edge}, not {text!r}")
    return w, h


def _check_value(table: str, key: str, value: Any, name: str) -> None:
    """One value a field can take, checked as the scene would check it (one line naming it)."""
    try:
        if table == "camera":
            if key == "height_m":
                Camera(eye=(0.0, 0.0, float(value)), look_at=(0.0, 1.0, 0.0)).validate()
            elif key == "fov_deg":
                Camera(fov_deg=float(value)).validate()
            elif key == "pitch_deg" and not abs(value) <= PITCH_LIMIT_DEG:
                raise SeamirrorError(f"pitch must be within +-{PITCH_LIMIT_DEG:g} degrees")
            elif key in ("x_m", "y_m") and not abs(value) <= LIMITS.coordinate_m / 2:
                raise SeamirrorError(f"position must be within {LIMITS.coordinate_m / 2:g} m")
            return
        if (table, key) == ("render", "size"):
            _check_size(value, name)
            return
        if (table, key) == ("render", "pipeline"):
            registry.get(value)
        if table == SWELL_TABLE:
            dataclasses.replace(Swell(), **{key: value}).validate("swell")
            return
        part = _PARTS[table]()
        setattr(part, key, value)
        if (table, key) == ("sky", "env_path") and value:
            path = Path(value)
            if not path.is_file():
                raise SeamirrorError(f"HDRI file not found: {value!r}")
            return
        part.validate()
    except SeamirrorError as exc:
        raise SeamirrorError(f"{name}: {exc}") from None


def _check_combinations(config: DatasetConfig) -> None:
    if config.spec("camera", "heading_deg") and config.spec("camera", "heading_from_sun_deg"):
        raise SeamirrorError("[camera] takes heading_deg or heading_from_sun_deg, not both")
    if config.spec("sky", "time_utc") is None and (
        config.spec("sky", "latitude_deg") or config.spec("sky", "longitude_deg")
    ):
        raise SeamirrorError(
            "[sky] latitude_deg/longitude_deg need time_utc (a place without a time places nothing)"
        )


def size_of(text: str) -> tuple[int, int]:
    return _check_size(text, "[render] size")


def default_scene() -> Scene:
    return Scene()
