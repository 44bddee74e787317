"""Checks of scene values that need nothing of the scene: field types, times, UTC instants,
places, the sun's direction, haze and exposure (the sky, astronomy and exposure code uses the
same checks, so they live below all of it).

Every field of a scene part is checked against its annotation (``check_fields``), so a wrong
type or a NaN from the Python API or a TOML file is a one-line SeamirrorError, never a
TypeError deep inside the renderer.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing
from datetime import UTC
from typing import Any

from .constants import LIMITS
from .errors import SeamirrorError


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
            f"time must be ISO-8601 like 2026-06-21T12:00:00Z, not {text!r}"
        ) from None
    if when.tzinfo is None:
        raise SeamirrorError(f"time needs a time zone (Z for UTC), not {text!r}")
    return when.astimezone(UTC)


def check_time(t: object, what: str = "time") -> float:
    """Seconds of wave animation as a float: finite and within LIMITS.time_s."""
    if isinstance(t, bool) or not isinstance(t, (int, float)) and not _is_number(t):
        raise SeamirrorError(f"{what} must be a number of seconds, not {t!r}")
    value = float(t)  # type: ignore[arg-type]
    if not (math.isfinite(value) and abs(value) <= LIMITS.time_s):
        raise SeamirrorError(f"{what} must be finite and within +-{LIMITS.time_s:g} s, not {t!r}")
    return value


def check_latlon(lat_deg: float, lon_deg: float) -> None:
    """A one-line error unless latitude is in [-90, 90] and longitude in [-180, 360] degrees."""
    if not (math.isfinite(lat_deg) and -90.0 <= lat_deg <= 90.0):
        raise SeamirrorError(f"latitude must be in [-90, 90] degrees, not {lat_deg!r}")
    if not (math.isfinite(lon_deg) and -180.0 <= lon_deg <= 360.0):
        raise SeamirrorError(
            f"longitude must be in [-180, 360] degrees (east > 0), not {lon_deg!r}"
        )


def check_sun(azimuth_deg: float, elevation_deg: float) -> None:
    """A one-line error unless the sun's azimuth is finite and its elevation in [-90, 90]."""
    for name, v in (("azimuth", azimuth_deg), ("elevation", elevation_deg)):
        if not math.isfinite(v):
            raise SeamirrorError(f"sun {name} must be finite, not {v!r}")
    if not -90.0 <= elevation_deg <= 90.0:
        raise SeamirrorError(f"sun elevation must be in [-90, 90], not {elevation_deg!r}")


def check_turbidity(turbidity: float) -> float:
    """The sky's haze as a float, within [LIMITS.turbidity_min, LIMITS.turbidity_max]."""
    lo, hi = LIMITS.turbidity_min, LIMITS.turbidity_max
    if not (lo <= turbidity <= hi):
        raise SeamirrorError(f"turbidity must be in [{lo:g}, {hi:g}], not {turbidity!r}")
    return float(turbidity)


# the case-1 water relations' range of chlorophyll, mg/m^3 (Bricaud et al. 1998 fitted
# 0.02..25; seamirror.water.optics)
CHLOROPHYLL_RANGE = (0.01, 30.0)


def check_chlorophyll(chl: float) -> float:
    """Chlorophyll (mg/m^3) as a float, or one line naming it: a number in CHLOROPHYLL_RANGE."""
    lo, hi = CHLOROPHYLL_RANGE
    ok = isinstance(chl, (int, float)) and not isinstance(chl, bool)
    if not ok or not (lo <= chl <= hi):  # (NaN fails the comparison)
        raise SeamirrorError(
            f"chlorophyll must be in [{lo:g}, {hi:g}] mg/m^3 (case-1 water), not {chl!r}"
        )
    return float(chl)


def check_exposure(value) -> str | float:
    """``"auto"`` or a finite EV100 in the accepted range (numbers given as text accepted)."""
    if isinstance(value, str):
        text = value.strip().lower()
        if text == "auto":
            return "auto"
        try:
            value = float(text)
        except ValueError:
            raise SeamirrorError(
                f"exposure must be 'auto' or an EV100 number, not {value!r}"
            ) from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SeamirrorError(f"exposure must be 'auto' or an EV100 number, not {value!r}")
    v = float(value)
    lo, hi = LIMITS.ev100_min, LIMITS.ev100_max
    if not (math.isfinite(v) and lo <= v <= hi):
        raise SeamirrorError(f"exposure EV100 must be in [{lo:g}, {hi:g}], not {value!r}")
    return v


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
    if (
        origin is tuple and len(typing.get_args(hint)) == 2 and typing.get_args(hint)[1] is Ellipsis
    ):  # tuple[X, ...]: any number of X
        if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
            raise SeamirrorError(f"{where} must be a list, not {value!r}")
        return tuple(_checked(v, typing.get_args(hint)[0], where) for v in value)
    if dataclasses.is_dataclass(hint) and isinstance(hint, type):  # a nested part (a swell)
        if not isinstance(value, hint):
            raise SeamirrorError(f"{where} must be a {hint.__name__}, not {value!r}")
        check_fields(value, where)
        return value
    if origin is tuple:
        args = typing.get_args(hint)
        if (
            isinstance(value, (str, bytes))
            or not hasattr(value, "__len__")
            or len(value) != len(args)
        ):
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


@functools.cache
def type_hints(cls: type) -> dict:
    """``typing.get_type_hints(cls)``, once per class: it evaluates every annotation's text
    afresh each call (~1 ms a scene part), and a dataset validates three scenes a sample."""
    return typing.get_type_hints(cls)


def check_fields(part: object, table: str) -> None:
    """Type-check and normalise every field of a scene part in place (see ``_checked``)."""
    hints = type_hints(type(part))  # type: ignore[arg-type]  # (a class is hashable)
    for f in dataclasses.fields(part):  # type: ignore[arg-type]
        value = _checked(getattr(part, f.name), hints[f.name], f"[{table}] {f.name}")
        object.__setattr__(part, f.name, value)
