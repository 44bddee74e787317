"""The sky seen from between two grid heights is one map built from the two heights'
sky-view tables blended: the blend of the two heights' maps (the map is linear in its
tables), built once; the lowest grid height shares the sea-level map's tables."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from seamirror.scene import Sky, Sun
from seamirror.sky import atmosphere_map as amap
from seamirror.sky import environment
from seamirror.sky.atmosphere import Atmosphere
from seamirror.sky.environment import eye_sky, eye_sky_bracket, sky_grid_height


def _sky(size: int = 128) -> Sky:
    sky = Sky()
    sky.map_size = size
    return sky


def _grid_map(sun: Sun, sky: Sky, i: int) -> np.ndarray:
    return amap.atmosphere_map(
        sun.azimuth_deg,
        sun.elevation_deg,
        sky.turbidity,
        size=sky.map_size,
        observer_height_m=sky_grid_height(i),
    ).radiance


@pytest.mark.parametrize(("elevation", "height"), [(25.0, 37.0), (3.0, 900.0), (-3.0, 12.0)])
def test_the_eye_sky_is_the_blend_of_the_grid_heights_maps(elevation, height):
    sun, sky = dataclasses.replace(Sun(), elevation_deg=elevation), _sky()
    i, w = eye_sky_bracket(height)
    assert 0.0 < w < 1.0
    lo, hi = _grid_map(sun, sky, i), _grid_map(sun, sky, i + 1)
    want = lo + np.float32(w) * (hi - lo)
    got = eye_sky(sun, sky, height)
    assert got.shape == want.shape and got.dtype == np.float32
    lit = want > 1e-6 * want.max()
    err = np.abs(got - want)[lit] / want[lit]
    assert err.max() < 1e-5  # rounding: the same weighted sums in another order
    # and not either grid height's map: the blend is there (the heights differ by 19 %)
    assert np.abs(got - lo)[lit].max() > 100 * np.abs(got - want)[lit].max()


def test_on_a_grid_height_the_eye_sky_is_that_heights_map_exactly():
    sun, sky = Sun(), _sky()
    h = sky_grid_height(7)
    assert eye_sky_bracket(h) == (7, 0.0)
    assert eye_sky(sun, sky, h).tobytes() == _grid_map(sun, sky, 7).tobytes()


def test_the_lowest_grid_height_shares_the_sea_level_tables(monkeypatch):
    sun = dataclasses.replace(Sun(), elevation_deg=17.25)  # a sun no other test builds
    sky = _sky()
    environment.scene_environment(sun, sky)  # the sea-level map: its tables
    calls: list[float] = []
    real = Atmosphere.sky_view

    def counted(self, el):
        calls.append(self.p.observer_height_m)
        return real(self, el)

    monkeypatch.setattr(Atmosphere, "sky_view", counted)
    environment._observed.cache_clear()
    assert eye_sky_bracket(11.0)[0] == 0
    eye_sky(sun, sky, 11.0)  # between 10 m (grid 0, the sea level's) and 11.9 m
    assert calls == [sky_grid_height(1)]  # only the upper height's table is new


def test_a_sky_view_table_is_the_same_with_its_geometry_kept_or_built():
    from seamirror.sky import atmosphere as atm_mod

    def cold(t: float, obs: float | None, el: float) -> bytes:
        atm_mod._VIEW_GEOMETRY.clear()
        atm_mod._VIEW_POINTS.clear()
        return amap.view_atmosphere(t, 32, obs).sky_view(el).tobytes()

    want = {(t, o, el): cold(t, o, el) for t in (2.0, 4.5) for o in (None, 300.0) for el in (7, 40)}
    atm_mod._VIEW_GEOMETRY.clear()
    atm_mod._VIEW_POINTS.clear()
    for (t, o, el), table in want.items():  # every other turbidity and height seen before
        assert amap.view_atmosphere(t, 32, o).sky_view(el).tobytes() == table
    assert len(atm_mod._VIEW_GEOMETRY) <= atm_mod.VIEW_GEOMETRIES_KEPT
    # the points of both heights kept, each turbidity's geometry built from them
    assert len(atm_mod._VIEW_POINTS) == 2
    atm_mod._VIEW_GEOMETRY.clear()
    for (t, o, el), table in reversed(want.items()):
        assert amap.view_atmosphere(t, 32, o).sky_view(el).tobytes() == table
