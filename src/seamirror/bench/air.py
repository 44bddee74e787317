"""The aerial-perspective table's build time (datasets rebuild it for every sample's eye)."""

from __future__ import annotations

import time

from ..polar.mapping import direction
from ..scene import Scene
from ..sea.earth import scene_curvature
from ..sky.aerial import build_aerial
from ..sky.atmosphere import atmosphere


def time_air_table(scene: Scene, repeats: int = 15) -> float:
    """Median milliseconds of one ``build_aerial`` for the scene's eye, sun and Earth (the
    atmosphere's own tables already built)."""
    atm = atmosphere(scene.sky.turbidity)
    sun = direction(scene.sun.azimuth_deg, scene.sun.elevation_deg)
    curv, h = scene_curvature(scene), scene.camera.eye[2]
    build_aerial(atm, h, sun, curv)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        build_aerial(atm, h, sun, curv)
        times.append((time.perf_counter() - t0) * 1000.0)
    return sorted(times)[len(times) // 2]
