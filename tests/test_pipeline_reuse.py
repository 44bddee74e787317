"""A session rebuilt for a new scene (a dataset's every sample) reuses the programs its last
pipeline compiled, and draws exactly what a fresh session draws."""

from __future__ import annotations

import dataclasses
import json

import moderngl
import numpy as np
import pytest

import seamirror
from seamirror.gl import shaders


def _scene(wind: float, elevation: float, height: float) -> seamirror.Scene:
    scene = seamirror.Scene()
    scene.camera.width, scene.camera.height = 96, 54
    scene.camera.eye = (0.0, 0.0, height)
    scene.camera.look_at = (0.0, 100.0, 0.0)
    scene.render.grid = (32, 24)
    scene.sky.map_size = 64
    scene.sun = dataclasses.replace(scene.sun, elevation_deg=elevation)
    scene.sea = dataclasses.replace(scene.sea, wind_speed=wind)
    return scene


def test_a_rebuilt_session_compiles_nothing_new_and_draws_as_a_fresh_one(ctx, created):
    first, second = _scene(12.0, 12.0, 6.0), _scene(12.2, 30.0, 8.0)
    with seamirror.Session(first) as session:
        session.frame(1.0)
        session.frame(1.0, debug_view="foam")
        before = sum(isinstance(o, moderngl.Program) for o in created)
        session.set_scene(second)
        image = session.frame(2.0)
        foam = session.frame_linear(2.0, debug_view="foam")
        compiled = sum(isinstance(o, moderngl.Program) for o in created) - before
    with seamirror.Session(second) as fresh:
        want = fresh.frame(2.0)
        want_foam = fresh.frame_linear(2.0, debug_view="foam")
    assert compiled == 0
    assert np.array_equal(image, want)
    assert np.array_equal(foam, want_foam)


def test_an_adopted_program_starts_with_its_uniforms_at_zero(ctx):
    from seamirror.gl.modern import ModernRenderer

    env = np.ones((16, 16, 3), np.float32)
    old = ModernRenderer(ctx, 32, 18, env, 1.0, (8, 6))
    new = ModernRenderer(ctx, 32, 18, env, 1.0, (8, 6))
    try:
        prog, _ = old._program("sky", 0, 1)
        prog["u_exposure"].value = 3.5
        new.adopt_programs(old)
        again, _ = new._program("sky", 0, 1)
        assert again is prog  # the same program, not a new compile
        assert again["u_exposure"].value == 0.0
        assert old._compiled == {}  # the old renderer releases none of them
    finally:
        old.release()
        new.release()
    assert isinstance(prog.mglo, moderngl.InvalidObject)  # released with the new one


def test_shader_sources_are_composed_once_per_variant():
    a = shaders.source("modern_sky.frag", {"VIEW": 0, "TONE": 1})
    assert shaders.source("modern_sky.frag", {"VIEW": 0, "TONE": 1}) is a
    assert shaders.source("modern_sky.frag", {"VIEW": 0, "TONE": 0}) != a


@pytest.mark.parametrize("wind", [1.5, 15.0])
def test_a_sample_without_whitecaps_skips_a_foam_view_of_zeros(ctx, wind):
    from seamirror.dataset.config import parse_config
    from seamirror.dataset.sample import Options, SampleRenderer

    config = parse_config(
        f"[camera]\nheight_m = 6.0\npitch_deg = -6.0\n[sea]\nwind_speed = {wind}\n"
        '[render]\nsize = "96x54"\ngrid = [32, 24]\n',
        "t",
    )
    renderer = SampleRenderer(config, Options(seed=2))
    try:
        record = json.loads(renderer.render(0)["json"])
        session = next(iter(renderer._sessions.values()))
        foam = session.frame_linear(debug_view="foam")[..., 0]
        sea = session.sea_distance() > 0.0
    finally:
        renderer.close()
    assert sea.any()
    assert session.pipeline.whitecaps == (wind > 5.0)
    # the shortcut's 0 is what the view holds; a whitecapping sea's is measured
    assert record["whitecap_fraction"] == float(foam[sea].mean())
    assert (record["whitecap_fraction"] > 0.0) == (wind > 5.0)
