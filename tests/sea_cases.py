"""Seas that exercise every branch of the spectrum: a wind below the minimum, a fresh breeze,
a gale, finite depth with a short fetch, and a swell under a light wind."""

from __future__ import annotations

from seamirror.scene import Sea, Swell

SEAS = [
    Sea(wind_speed=0.8, wind_direction_deg=17.0),
    Sea(wind_speed=7.3, wind_direction_deg=200.0),
    Sea(wind_speed=21.7, wind_direction_deg=311.3),
    Sea(wind_speed=9.0, wind_direction_deg=90.0, fetch_km=40.0, depth_m=12.0),
    Sea(
        wind_speed=5.0, wind_direction_deg=45.0, swell=(Swell(hs_m=1.5, tp_s=13.0, from_deg=260.0),)
    ),
]


def sea_id(sea: Sea) -> str:
    return f"U{sea.wind_speed}"
