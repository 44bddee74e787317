"""The sky-view table suited to the map: 64 x 64 at the default 1024 map (the same object and
bits as before), fewer rows below it, and no less accurate for it against a table with twice
the rows, columns and steps; tables of different sizes never mix in the caches."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from seamirror.sky import atmosphere as atm
from seamirror.sky import atmosphere_map as amap

LUMA = np.array([0.2126, 0.7152, 0.0722])


def test_view_rows_by_map_size():
    assert amap.view_rows(1024) == atm.SIZES.view_el == 64
    assert amap.view_rows(2048) == 64  # larger maps keep the default table
    assert amap.view_rows(768) == 48
    assert amap.view_rows(512) == 32
    assert amap.view_rows(128) == amap.VIEW_ROWS_MIN == 32
    assert amap.view_atmosphere(3.0, 64) is atm.atmosphere(3.0)
    small = amap.view_atmosphere(3.0, 32)
    assert (small.sizes.view_el, small.sizes.view_az) == (32, 32)
    assert small.sizes.view_steps == atm.SIZES.view_steps
    assert small.depth_lut is atm.atmosphere(3.0).depth_lut  # the precomputed tables shared
    assert small.sky_view(12.0).shape == (32, 32, 3)


def _map_with_view(monkeypatch, sizes, n, elevation, moon=None):
    """A map whose sky-view table has ``sizes`` = (rows, columns, steps)."""
    base = atm.atmosphere(3.0)
    view = copy.copy(base)
    view.sizes = dataclasses.replace(
        base.sizes, view_el=sizes[0], view_az=sizes[1], view_steps=sizes[2]
    )
    view._aureole_source = {}
    with monkeypatch.context() as m:
        m.setattr(amap, "view_rows", lambda n: sizes[0])
        m.setattr(amap, "view_atmosphere", lambda t, rows, observer_m=None: view)
        amap._sky_view.cache_clear()
        env = amap.atmosphere_map(40.0, elevation, 3.0, size=n, moon=moon)
    amap._sky_view.cache_clear()
    return env.radiance


@pytest.mark.parametrize("elevation", [2.0, 30.0])
def test_small_table_as_accurate_as_the_default(monkeypatch, elevation):
    n = 256
    fine = _map_with_view(monkeypatch, (128, 128, 64), n, elevation)
    up = fine.max(axis=-1) > 0
    ref = fine[up] @ LUMA

    def p99(sizes):
        lum = _map_with_view(monkeypatch, sizes, n, elevation)[up] @ LUMA
        return float(np.percentile(np.abs(lum / ref - 1.0), 99))

    default, small = p99((64, 64, 32)), p99((amap.view_rows(512),) * 2 + (32,))
    assert default < 0.02
    assert small < 1.2 * default
    # and it does depend on the table: a coarse one (16 steps) is several times worse
    assert p99((32, 32, 16)) > 2.5 * default


def test_sizes_never_mix_in_the_caches():
    # maps of the same sun at 1024 and 512, in any order, have the bits each has computed
    # first in fresh caches (their sky-view tables and aureole sources kept apart)
    def fresh():
        amap._sky_view.cache_clear()
        amap.view_atmosphere.cache_clear()
        atm.atmosphere(3.0)._aureole_source.clear()

    def sky(n):
        return amap.atmosphere_map(40.0, 11.0, 3.0, size=n).radiance.tobytes()

    fresh()
    big = sky(1024)
    fresh()
    small = sky(512)
    assert [sky(1024), sky(512), sky(1024), sky(512)] == [big, small, big, small]
    fresh()
    assert [sky(1024), sky(512), sky(1024)] == [big, small, big]
