"""A session's scene is its own copy; changes go through setters that validate and apply them."""

from __future__ import annotations

import numpy as np
import pytest

import seamirror
from seamirror.errors import SeamirrorError


def _scene() -> seamirror.Scene:
    s = seamirror.Scene()
    s.camera.width, s.camera.height = 48, 27
    s.render.grid = (16, 12)
    s.sky.map_size = 64
    return s


def test_the_session_copies_the_scene_and_hands_out_copies(ctx):
    scene = _scene()
    with seamirror.Session(scene, ctx) as s:
        before = s.frame(0.5)
        scene.sea.calm = True  # the caller's object: no longer the session's
        scene.camera.eye = (0.0, 0.0, 50.0)
        s.scene.sea.calm = True  # a copy: changing it does nothing either
        s.camera.fov_deg = 10.0
        assert np.array_equal(s.frame(0.5), before)
        assert s.scene is not s.scene and s.scene.sea.calm is False


def test_setters_apply_what_they_change(ctx):
    with seamirror.Session(_scene(), ctx) as s:
        wavy = s.frame(0.5)
        s.set_sea(calm=True)
        with seamirror.Session(s.scene, ctx) as fresh:
            assert np.array_equal(s.frame(0.5), fresh.frame(0.5))
        assert not np.array_equal(s.frame(0.5), wavy)
        s.set_sun(elevation_deg=40.0)
        assert s.scene.sun.elevation_deg == 40.0
        s.set_time(2.0)
        assert np.array_equal(s.frame(), s.frame(2.0))
        s.set_render(debug_view="fresnel")
        assert np.array_equal(s.frame(), s.frame(debug_view="fresnel"))
        s.set_render(samples=2, debug_view=None)
        assert s.scene.render.samples == 2 and s.frame().shape == (27, 48, 4)
        with pytest.raises(SeamirrorError, match="size"):
            s.move_camera(width=64)
        with pytest.raises(SeamirrorError, match="turbidity"):
            s.set_sky(turbidity=99.0)
        assert s.scene.sky.turbidity == seamirror.Sky().turbidity  # refused: nothing changed


def test_a_session_needs_a_scene():
    with pytest.raises(SeamirrorError, match="Scene"):
        seamirror.Session({"camera": {}})  # type: ignore[arg-type]
