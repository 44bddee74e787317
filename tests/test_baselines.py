"""The seed's baselines: Phong water has no environment; the sphere map is eye-space and is
rebuilt on every view change while the world-space polar map never is."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from seamirror.camera import pixel_rays
from seamirror.pipelines.phong import phong_colour
from seamirror.pipelines.spheremap import SPHERE_SIZE, sphere_directions, sphere_uv
from seamirror.scene import Camera, RenderSettings, Scene, Sea, Sky, Sun
from seamirror.session import Session


def small(pipeline: str, **sky) -> Scene:
    return Scene(
        camera=Camera(width=96, height=54),
        sun=Sun(azimuth_deg=10.0, elevation_deg=25.0),
        sky=Sky(map_size=256, **sky),
        sea=Sea(wind_speed=7.0),
        render=RenderSettings(pipeline=pipeline, grid=(96, 64)),
    ).validate()


@pytest.mark.slow
def test_phong_sea_ignores_the_sky(ctx):
    with (
        Session(small("phong", turbidity=2.0), ctx) as a,
        Session(small("phong", turbidity=8.0), ctx) as b,
    ):
        ia, ib = a.frame()[..., :3].astype(int), b.frame()[..., :3].astype(int)
    sea = slice(34, None)  # well below the horizon (row ~24)
    assert np.array_equal(ia[sea], ib[sea])
    assert np.abs(ia[:20] - ib[:20]).mean() > 5  # the sky itself did change


def test_phong_pixels_match_the_numpy_twin_on_a_calm_sea(ctx):
    scene = small("phong")
    scene.sea = Sea(calm=True)
    with Session(scene, ctx) as s:
        img = s.frame()[..., :3].astype(float) / 255
        sun = s.pipeline.sun
    d = pixel_rays(scene.camera)
    eye = np.asarray(scene.camera.eye)
    sea = d[..., 2] < -0.02
    t = -eye[2] / d[sea][:, 2]
    p = eye + t[:, None] * d[sea]
    twin = phong_colour(p, np.tile([0.0, 0.0, 1.0], (len(p), 1)), eye, sun, 1.0)
    err = np.abs(img[sea] - twin).max(axis=1) * 255
    assert np.percentile(err, 95) <= 2.0 and np.median(err) <= 1.0


def test_sphere_map_coordinates_invert_its_directions():
    d = sphere_directions(SPHERE_SIZE)
    st = sphere_uv(d)
    c = (np.arange(SPHERE_SIZE) + 0.5) / SPHERE_SIZE
    s, t = np.meshgrid(c, c)
    inside = (2 * s - 1) ** 2 + (2 * t - 1) ** 2 < 0.98
    assert np.allclose(st[..., 0][inside], s[inside], atol=1e-9)
    assert np.allclose(st[..., 1][inside], t[inside], atol=1e-9)
    assert np.allclose(np.linalg.norm(d, axis=-1), 1.0)


def test_sphere_map_rebuilt_on_every_view_change_polar_map_never(ctx):
    with Session(small("spheremap"), ctx) as s:
        p = s.pipeline
        s.frame(0.0)
        s.frame(0.5)  # time alone: the same view
        assert p.rebuilds == 1
        s.move_camera(eye=(0.0, 5.0, 6.0))
        s.frame()
        s.move_camera(look_at=(30.0, 400.0, -10.0))
        s.frame()
        s.move_camera(look_at=(30.0, 400.0, -10.0))  # no change
        s.frame()
        assert p.rebuilds == 3
        assert p.renderer.env_uploads == 1
        s.set_pipeline("classic")
        for i in range(3):
            s.move_camera(eye=(float(i), 0.0, 6.0))
            s.frame()
        assert s.pipeline.renderer.env_uploads == 1


def test_sphere_map_mirror_matches_the_polar_map_mirror_on_a_calm_sea(ctx):
    # the same Fresnel mirror through two mappings: only resampling separates them (the fixed
    # water model in both: classic's pass 6 reads case-1 water's light, spheremap does not)
    scene = small("spheremap")
    scene.sea = Sea(calm=True, water="albedo")
    scene = dataclasses.replace(scene, render=dataclasses.replace(scene.render, grid=(128, 96)))
    with Session(scene, ctx) as s:
        sph = s.frame()[..., :3].astype(int)
        s.set_pipeline("classic")
        cla = s.frame()[..., :3].astype(int)
    diff = np.abs(sph - cla).max(axis=2)[30:]
    assert np.median(diff) <= 2 and np.percentile(diff, 90) <= 6, (
        np.median(diff),
        np.percentile(diff, 90),
    )


def test_bench_times_the_sphere_map_rebuild_apart(ctx):
    from seamirror.bench import realtime_pipelines
    from seamirror.bench.spheremap import time_rebuild

    row = time_rebuild(small("spheremap"), repeats=2)
    assert "sphere map" in row["name"] and row["ms_median"] > 0
    assert "reference" not in realtime_pipelines() and "spheremap" in realtime_pipelines()


def test_every_8bit_pipeline_draws_the_same_sun_disc_in_its_sky(ctx):
    # one sky pass for all of them: the disc (its size, its atmosphere-dimmed hue) included
    import math

    sun = Sun(azimuth_deg=0.0, elevation_deg=8.0)
    look = (0.0, 100.0, 6.0 + 100.0 * math.tan(math.radians(8.0)))
    cam = Camera(eye=(0.0, 0.0, 6.0), look_at=look, fov_deg=4.0, width=64, height=64)
    frames = {}
    for name in ("classic", "phong", "spheremap"):
        scene = Scene(
            camera=cam,
            sun=sun,
            sky=Sky(map_size=128),
            sea=Sea(calm=True),
            render=RenderSettings(pipeline=name),
        )
        with Session(scene, ctx) as s:
            frames[name] = s.frame()[..., :3].astype(int)  # all sky, the sun in the centre
    disc = frames["classic"][30:34, 30:34]  # its 0.53 deg disc spans ~8 of the 64 rows
    assert disc.sum(-1).min() > frames["classic"][:8].sum(-1).max() + 30  # it stands out
    for name in ("phong", "spheremap"):
        assert np.abs(frames[name] - frames["classic"]).max() <= 1, name
