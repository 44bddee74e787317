"""The sea's weather on the command line: --depth, --swell (repeatable), --beaufort, --fetch.

Shared by every command that builds a sea (render, passes, animate, view, bench, waves)."""

from __future__ import annotations

import argparse
import dataclasses
import math

from ..fieldcheck import CHLOROPHYLL_RANGE
from ..scene import WATER_MODELS, Sea, Swell
from . import args as a


def depth(text: str) -> float:
    """Water depth in metres > 0; 'inf' or 'deep' is deep water (inf)."""
    if text.strip().lower() in ("deep", "inf", "infinity"):
        return math.inf
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a depth in metres: {text!r}") from None
    if math.isnan(value) or value <= 0.0:
        raise argparse.ArgumentTypeError(f"must be > 0 m (or 'deep'), not {text!r}")
    return value


def swell(text: str) -> Swell:
    """HS,TP,DIR[,S]: significant height m, peak period s, direction it comes from (degrees
    clockwise from north), optionally the cos-2s spreading exponent."""
    parts = text.split(",")
    if len(parts) not in (3, 4):
        raise argparse.ArgumentTypeError(
            f"must be HS,TP,DIR[,SPREAD] (metres, seconds, degrees from), not {text!r}"
        )
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be numbers HS,TP,DIR[,SPREAD], not {text!r}"
        ) from None
    sw = Swell(
        hs_m=values[0],
        tp_s=values[1],
        from_deg=values[2],
        **({"spreading": values[3]} if len(values) == 4 else {}),
    )
    try:
        sw.validate("swell")
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{exc} (in {text!r})") from None
    return sw


def beaufort(text: str) -> int:
    value = a.integer(text)
    if not 0 <= value <= 12:
        raise argparse.ArgumentTypeError(f"Beaufort force must be 0..12, not {text!r}")
    return value


def add_weather_options(p: argparse.ArgumentParser, fetch: bool = True) -> None:
    p.add_argument(
        "--depth",
        type=depth,
        metavar="M",
        help="water depth, metres (default deep): finite-depth dispersion and the TMA spectrum",
    )
    p.add_argument(
        "--swell",
        type=swell,
        action="append",
        metavar="HS,TP,DIR",
        help="add a swell: significant height m, peak period s, direction it comes "
        "from (degrees clockwise from north), optionally ,SPREAD (cos-2s exponent, "
        "default 30); repeat for several",
    )
    p.add_argument(
        "--beaufort",
        type=beaufort,
        metavar="0..12",
        help="a Beaufort force: the middle of its wind range and the fetch giving "
        "the WMO probable wave height (instead of --wind)",
    )
    if fetch:
        p.add_argument(
            "--fetch",
            type=a.ranged(0.0, 1e5, open_lo=True),
            metavar="KM",
            help="wind fetch, km (JONSWAP fetch laws; default: fully developed)",
        )


def add_water_options(p: argparse.ArgumentParser, d: Sea) -> None:
    """The water body's light and the facet-averaged Fresnel (commands that render)."""
    p.add_argument(
        "--water",
        choices=WATER_MODELS,
        help=f"the water body's light: case1 (from --chlorophyll) or albedo (the fixed "
        f"[sea] water_albedo x the sky's mean; default {d.water})",
    )
    p.add_argument(
        "--chlorophyll",
        type=a.ranged(*CHLOROPHYLL_RANGE),
        metavar="MG/M3",
        help="chlorophyll of the case-1 water, mg/m^3: 0.03 clear blue, 0.3 blue-green, "
        f"3 green (default {d.chlorophyll_mg_m3:g})",
    )
    p.add_argument(
        "--no-facet-fresnel",
        action="store_true",
        help="Fresnel and the reflected sky at each pixel's mean normal, not averaged over "
        "the facets it does not resolve (as [sea] facet_fresnel = false)",
    )


def sea_from_args(sea: Sea, ns: argparse.Namespace) -> Sea:
    """``sea`` with the weather options of ``ns`` applied (--wind and --beaufort exclude each
    other; a --wind or --fetch given replaces a scene file's Beaufort force)."""
    from ..errors import SeamirrorError

    wind = getattr(ns, "wind", None)
    fetch = getattr(ns, "fetch", None)
    changes: dict = {}
    if ns.beaufort is not None:
        if wind is not None or fetch is not None:
            raise SeamirrorError(f"give --beaufort {ns.beaufort} or --wind/--fetch, not both")
        changes["beaufort"] = ns.beaufort
    elif wind is not None or fetch is not None:
        changes["beaufort"] = None
        if fetch is not None:
            changes["fetch_km"] = fetch
    if ns.depth is not None:
        changes["depth_m"] = None if math.isinf(ns.depth) else ns.depth
    if ns.swell:
        changes["swell"] = tuple(ns.swell)
    return dataclasses.replace(sea, **changes)
