"""Physical and numerical constants, each default commented (trimesh's habit)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Optics:
    # Refractive index of sea water at visible wavelengths (pure water 1.333 at 20 °C, 589 nm).
    water_ior: float = 1.333
    # Angular diameter of the sun seen from Earth, degrees (mean value, 0.5332°).
    sun_diameter_deg: float = 0.533


@dataclass(frozen=True)
class PolarMap:
    # Radius per radian of zenith angle: the seed's 0.29 puts the horizon at r = 0.456,
    # inside the border, and the inscribed circle at 98.8° from the zenith (9° below).
    k: float = 0.29
    # Default edge length of generated maps, texels.
    size: int = 1024


@dataclass(frozen=True)
class Earth:
    # Standard gravity, m/s² (deep-water dispersion omega² = g k).
    g: float = 9.80665


OPTICS = Optics()
POLAR = PolarMap()
EARTH = Earth()
