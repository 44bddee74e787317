"""The air and the Earth a pipeline draws the sea in: the round Earth's curvature
(``sea.earth``) and the aerial-perspective table (``sky.aerial``), one table per eye height,
rebuilt only when the eye's height changes (a few ms). Shared by the modern pipeline and the
reference, so both model the same physics and ``compare`` measures rendering error alone."""

from __future__ import annotations

from ..polar.mapping import direction
from ..scene import Scene
from ..sea.earth import scene_curvature
from ..sky.aerial import AerialTable, build_aerial
from ..sky.atmosphere import atmosphere


def aerial_enabled(scene: Scene) -> bool:
    """Aerial perspective is drawn: asked for, and the sky is the physical atmosphere (a
    Preetham sky or a map file has no model of the air to take it from)."""
    sky = scene.sky
    return bool(sky.aerial_perspective) and not sky.env_path and sky.model == "atmosphere"


class AirModel:
    """The scene's curvature ``curv`` and, when aerial perspective is on, its tables."""

    def __init__(self, scene: Scene) -> None:
        self.curv = scene_curvature(scene)
        self.aerial = aerial_enabled(scene)
        self.turbidity = scene.sky.turbidity
        self.sun = direction(scene.sun.azimuth_deg, scene.sun.elevation_deg)
        self._table: tuple[float, AerialTable] | None = None
        self.builds = 0  # counted so tests can prove a fixed eye height builds once

    def table(self, eye_height_m: float) -> AerialTable | None:
        """The table for an eye this high (None: aerial perspective off)."""
        if not self.aerial:
            return None
        h = float(eye_height_m)
        if self._table is None or self._table[0] != h:
            self._table = (h, build_aerial(atmosphere(self.turbidity), h, self.sun, self.curv))
            self.builds += 1
        return self._table[1]


def air_uniforms(table: AerialTable) -> dict:
    """aerial.glsl's uniforms of a table."""
    rows, cols = table.transmittance.shape[:2]
    return {
        "u_air": (1.0 / table.q_max, float(rows), float(cols)),
        "u_air_sun": tuple(float(c) for c in table.sun_xy),
    }
