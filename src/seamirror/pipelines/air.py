"""The air and the Earth a pipeline draws the sea in: the round Earth's curvature
(``sea.earth``) and the aerial-perspective table (``sky.aerial``) for the eye's height. Shared
by the modern pipeline and the reference, so both model the same physics and ``compare``
measures rendering error alone.

A table costs ~7 ms to build, and an eye that rides a buoy changes height every frame, so
tables are built only at grid heights, HEIGHT_STEPS per octave through the default eye's
(HEIGHT_ANCHOR_M 2^(i / HEIGHT_STEPS): the default view's table is built exactly), kept,
and the eye's table is the linear blend in log height of the two that bracket it, entry by
entry (row x of every table is the same fraction x^2 of its reach: the blend keeps the rows'
meaning; its reach is the eye's own). The blend's error is that of linear interpolation,
h^2 f'' / 8 in log height, under 1e-4 in T and 6e-4 of the table's brightest L_in at 8 per
octave (tests/test_air_cache.py). Each table is a function of its grid height alone and the
blend of the eye's height alone, so a frame's bytes never depend on which tables earlier
frames left in the cache.
"""

from __future__ import annotations

import math
from collections import OrderedDict

import numpy as np

from ..errors import SeamirrorError
from ..polar.mapping import direction
from ..scene import Camera, Scene
from ..sea.earth import scene_curvature
from ..sky.aerial import AerialTable, build_aerial, table_reach
from ..sky.atmosphere import atmosphere

HEIGHT_STEPS = 8  # grid heights per octave of eye height
HEIGHT_ANCHOR_M = float(Camera().eye[2])  # the grid passes through the default eye's height
TABLES_KEPT = 64  # grid tables an AirModel keeps (12 kB each): a buoy's whole heave range


def height_bracket(eye_height_m: float) -> tuple[int, float]:
    """The grid index i with grid_height(i) <= h < grid_height(i + 1) and the blend weight of
    the upper one, linear in log height."""
    x = math.log2(eye_height_m / HEIGHT_ANCHOR_M) * HEIGHT_STEPS
    i = math.floor(x)
    return i, x - i


def grid_height(i: int) -> float:
    """The grid's i-th height, metres."""
    return HEIGHT_ANCHOR_M * 2.0 ** (i / HEIGHT_STEPS)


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
        self._grid: OrderedDict[int, AerialTable] = OrderedDict()
        self.builds = 0  # grid tables built, counted so tests can prove what is reused

    def _at_grid(self, i: int) -> AerialTable:
        table = self._grid.get(i)
        if table is None:
            table = build_aerial(atmosphere(self.turbidity), grid_height(i), self.sun, self.curv)
            self.builds += 1
            self._grid[i] = table
            if len(self._grid) > TABLES_KEPT:
                self._grid.popitem(last=False)
        else:
            self._grid.move_to_end(i)
        return table

    def table(self, eye_height_m: float) -> AerialTable | None:
        """The table for an eye this high (None: aerial perspective off): the blend of the
        grid tables bracketing it (the same object again for the same height)."""
        if not self.aerial:
            return None
        h = float(eye_height_m)
        if self._table is not None and self._table[0] == h:
            return self._table[1]
        if not (h > 0.0 and math.isfinite(h)):
            raise SeamirrorError(f"the eye's height above the sea must be > 0 m, not {h!r}")
        i, w = height_bracket(h)
        low = self._at_grid(i)
        t, l_in = low.transmittance.astype(np.float64), low.inscatter.astype(np.float64)
        if w > 0.0:  # (w = 0: the grid table itself, bit for bit)
            high = self._at_grid(i + 1)
            t = t + w * (high.transmittance - t)
            l_in = l_in + w * (high.inscatter - l_in)
        table = AerialTable(
            np.ascontiguousarray(t, np.float32),
            np.ascontiguousarray(l_in, np.float32),
            table_reach(h, self.curv),
            low.sun_xy,
        )
        self._table = (h, table)
        return table


def air_uniforms(table: AerialTable) -> dict:
    """aerial.glsl's uniforms of a table."""
    rows, cols = table.transmittance.shape[:2]
    return {
        "u_air": (1.0 / table.q_max, float(rows), float(cols)),
        "u_air_sun": tuple(float(c) for c in table.sun_xy),
    }
