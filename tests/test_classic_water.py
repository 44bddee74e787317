"""Classic's pass 6 reads the water body's light of modern and the reference (case-1 water)
as its display colour; with the albedo model it keeps the seed's."""

import dataclasses

import numpy as np
import pytest

from seamirror import Camera, Scene, Sea, Session
from seamirror.shading.water import water_colour
from seamirror.tonemap import tone_map


def _scene(pipeline: str, **sea) -> Scene:
    s = Scene(camera=Camera(width=64, height=36), sea=Sea(**sea))
    s.render = dataclasses.replace(s.render, pipeline=pipeline)
    return s.validate()


@pytest.mark.parametrize("chl", [0.03, 3.0])
def test_classic_water_is_the_case1_light_through_the_tone_map(chl, _gl_context):
    with Session(_scene("modern", chlorophyll_mg_m3=chl)) as s:
        w, exposure = np.asarray(s.pipeline.water), s.inputs.exposure
    with Session(_scene("classic", chlorophyll_mg_m3=chl)) as s:
        got = np.asarray(s.pipeline.water)
    np.testing.assert_allclose(got, tone_map(w, exposure), rtol=1e-9)
    assert got[2] > got[0]  # blue or green, never the albedo's grey-cyan
    if chl == 3.0:  # a bloom's green
        assert got[1] > 0.5 * got[2]


def test_classic_albedo_model_keeps_the_seeds_colour(_gl_context):
    with Session(_scene("classic", water="albedo")) as s:
        p = s.pipeline
        want = water_colour(p.env_rgba, s.scene.sea.water_albedo, s.inputs.env.k)
        assert p.water == pytest.approx(want, rel=1e-12)
