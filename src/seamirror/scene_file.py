"""Scenes from TOML files: tables ``[camera]``, ``[sun]``, ``[sky]``, ``[sea]``, ``[render]``
with the fields of the dataclasses in ``scene``; unknown tables or keys are errors."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from .constants import LIMITS
from .errors import SeamirrorError
from .reading import load_toml, read_text
from .scene import Scene, Swell


def load_scene(path: str | Path) -> Scene:
    """Read a scene from TOML; unknown tables or keys are errors, not silently ignored."""
    p = Path(path)
    data = load_toml(p, "scene file", LIMITS.scene_bytes)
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
                    raise SeamirrorError(
                        f'[sky] exposure in {str(p)!r} must be "auto" or '
                        f"an EV100 number, not {value!r}"
                    )
                setattr(part, key, value if isinstance(value, str) else float(value))
                continue
            if (table, key) == ("sea", "swell"):  # [[sea.swell]]: an array of tables
                setattr(part, key, _swells(value, p))
                continue
            if (table, key) == ("sky", "time_utc") and hasattr(value, "isoformat"):
                value = value.isoformat()  # a bare TOML date-time; parse_utc wants its zone
            default = getattr(part, key)
            if default is None and "float" in str(part.__dataclass_fields__[key].type):
                default = 0.0  # an optional number (sea period_s): read as a number
            elif default is None and "int" in str(part.__dataclass_fields__[key].type):
                default = 0  # an optional integer (sea beaufort)
            setattr(part, key, _typed(value, default, f"[{table}] {key}", p))
    sea = data.get("sea", {})
    if "water_albedo" in sea and "water" not in sea:
        scene.sea.water = "albedo"  # an explicit albedo is the fixed model it always meant
    return scene.validate()


def _swells(value, path: Path) -> tuple:
    """``[[sea.swell]]`` tables as Swell parts (unknown keys are errors)."""
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise SeamirrorError(
            f"[sea] swell in {str(path)!r} must be [[sea.swell]] tables, not {value!r}"
        )
    names = {f.name for f in dataclasses.fields(Swell)}
    out = []
    for i, entry in enumerate(value):
        where = f"[[sea.swell]] {i + 1}"
        for key in entry:
            if key not in names:
                raise SeamirrorError(
                    f"unknown key {key!r} in {where} of {str(path)!r} "
                    f"(keys: {', '.join(sorted(names))})"
                )
        defaults = Swell()
        # an optional number (ochi_lambda, default None) is read as a number
        out.append(
            Swell(
                **{
                    k: _typed(
                        v,
                        0.0 if getattr(defaults, k) is None else getattr(defaults, k),
                        f"{where} {k}",
                        path,
                    )
                    for k, v in entry.items()
                }
            )
        )
    return tuple(out)


def read_small_text(path: Path, what: str, limit: int) -> str:
    """The UTF-8 text of a regular file of at most ``limit`` bytes, or a one-line error (see
    :mod:`seamirror.reading`, the one reader)."""
    return read_text(path, what, limit)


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


def scene_to_dict(scene: Scene) -> dict:
    """The scene as the tables of a scene file (what :func:`load_scene` reads back): tuples as
    lists; a field that is None (TOML has no null) is left out, which reads back as None."""
    out: dict[str, dict] = {}
    for part in dataclasses.fields(scene):
        table = {}
        for f in dataclasses.fields(getattr(scene, part.name)):
            value = getattr(getattr(scene, part.name), f.name)
            if value is None:
                continue
            table[f.name] = _plain(value)
        out[part.name] = table
    return out


def _plain(value):
    # tuples as lists, nested parts ([[sea.swell]]) as tables without their None fields
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {
            f.name: _plain(getattr(value, f.name))
            for f in dataclasses.fields(value)
            if getattr(value, f.name) is not None
        }
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value
