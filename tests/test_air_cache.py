"""The aerial-perspective tables an eye that changes height reads: blends of tables built at
grid heights (``pipelines.air``), against the exact table at the eye's height within the error
of linear interpolation (bounded from the grid's own second differences), and a function of
the eye's height alone: the same bytes whatever heights were asked for before."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror import Camera, Scene, Sea, Session
from seamirror.errors import SeamirrorError
from seamirror.pipelines.air import AirModel, grid_height, height_bracket
from seamirror.sky.aerial import build_aerial
from seamirror.sky.atmosphere import atmosphere

# the buoy's heave about a 3 m mast, a ship's bridge, an aircraft
HEIGHTS = (0.7, 2.3, 2.9, 3.0, 3.3, 3.71, 30.0, 173.0, 1000.0, 4321.0, 10000.0)


def _exact(air: AirModel, h: float):
    return build_aerial(atmosphere(air.turbidity), h, air.sun, air.curv)


@pytest.mark.parametrize("earth", ["round", "flat"])
def test_the_blend_is_the_exact_table_within_the_interpolation_error(earth):
    air = AirModel(Scene(sea=Sea(earth=earth)))
    for h in HEIGHTS:
        got, want = air.table(h), _exact(air, h)
        assert got.q_max == want.q_max and got.sun_xy == want.sun_xy
        i, w = height_bracket(h)
        assert grid_height(i) <= h < grid_height(i + 1)
        # the rows up to the horizon (past it, a point's path runs into the sea: not smooth)
        x = np.linspace(0.0, 1.0, got.transmittance.shape[0])
        seen = x * x * got.q_max <= (math.sqrt(h / air.curv) if air.curv > 0 else np.inf)
        for name in ("transmittance", "inscatter"):
            f = [
                getattr(air._at_grid(j), name)[seen].astype(np.float64) for j in range(i - 1, i + 3)
            ]
            # linear interpolation's error is w (1 - w) / 2 x step^2 f'': step^2 f'' from the
            # grid's second differences at both ends, the table's largest (entry by entry the
            # march's own discretisation, smooth in height only to its rounding, blurs it)
            d2 = max(np.abs(f[0] - 2 * f[1] + f[2]).max(), np.abs(f[1] - 2 * f[2] + f[3]).max())
            bound = 1.5 * 0.5 * w * (1 - w) * d2 + 1e-6 * np.abs(f[1]).max()
            err = np.abs(getattr(got, name)[seen] - getattr(want, name)[seen]).max()
            assert err <= bound, (h, name, err, bound)
        # far below what a display shows (1/255 = 4e-3)
        assert np.abs(got.transmittance - want.transmittance).max() < 5e-4
        scale = want.inscatter.max()
        assert np.abs(got.inscatter - want.inscatter).max() < 2e-3 * scale


def test_a_grid_height_is_its_own_table_and_a_fixed_eye_builds_at_most_two():
    air = AirModel(Scene())
    h = grid_height(17)  # 26 m
    assert height_bracket(h) == (17, 0.0)
    assert grid_height(0) == 6.0 == Camera().eye[2]  # the default eye's table is exact
    got, want = air.table(h), _exact(air, h)
    assert got.transmittance.tobytes() == want.transmittance.tobytes()
    assert got.inscatter.tobytes() == want.inscatter.tobytes()
    assert air.builds == 1
    for _ in range(3):
        air.table(5.0)
    assert air.builds == 3


def test_a_table_is_a_function_of_the_height_alone_cold_or_warm():
    cold = {h: AirModel(Scene()).table(h) for h in HEIGHTS}
    warm = AirModel(Scene())
    rng = np.random.default_rng(3)
    for h in rng.permutation(np.repeat(HEIGHTS, 3)):  # every order, each height three times
        t = warm.table(float(h))
        assert t.transmittance.tobytes() == cold[h].transmittance.tobytes()
        assert t.inscatter.tobytes() == cold[h].inscatter.tobytes()
        assert t.q_max == cold[h].q_max


def test_a_riding_eye_builds_per_grid_cell_not_per_frame():
    air = AirModel(Scene())
    heights = 3.0 + 0.8 * np.sin(np.linspace(0.0, 20.0 * math.pi, 400))  # ten heave cycles
    for h in heights:
        air.table(float(h))
    cells = {height_bracket(float(h))[0] for h in heights}
    assert air.builds <= len(cells) + 1 < 20  # the grid heights bracketing 2.2-3.8 m, once


def test_the_eye_must_be_above_the_sea():
    with pytest.raises(SeamirrorError, match="must be > 0 m"):
        AirModel(Scene()).table(0.0)


def _buoy_scene() -> Scene:
    sc = Scene()
    sc.render.pipeline = "modern"
    sc.camera = Camera(eye=(0.0, 0.0, 3.0), look_at=(0.0, 400.0, -10.0), width=96, height=54)
    sc.camera.ride = "buoy"
    return sc


@pytest.mark.slow
def test_a_buoy_frame_is_the_same_bytes_cold_or_after_other_frames(ctx):
    with Session(_buoy_scene(), ctx) as s:
        cold = s.frame(2.0)
        eye_cold = s.frame_camera(2.0).eye
    with Session(_buoy_scene(), ctx) as s:
        for t in (0.0, 0.7, 5.3, 1.1):
            s.frame(t)
        eyes = [s.frame_camera(t).eye[2] for t in (0.0, 0.7, 5.3, 1.1, 2.0)]
        warm = s.frame(2.0)
    assert len(set(eyes)) == 5 and eye_cold[2] == eyes[-1]  # the eye really rode the waves
    assert cold.tobytes() == warm.tobytes()
