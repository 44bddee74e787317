"""The eye stays out of the water, and a buoy's eye rides the sea."""

from __future__ import annotations

import math

import numpy as np
import pytest

import seamirror
from seamirror.cli import main
from seamirror.query import SurfaceQuery, footprint_mean
from seamirror.scene import Camera, RenderSettings, Scene, Sea, Sky

TIMES = np.arange(0.0, 120.0, 0.5)


@pytest.mark.slow
@pytest.mark.parametrize("pipeline", ["modern", "classic"])
def test_no_frame_has_the_eye_under_the_surface_at_25_ms(ctx, pipeline, capfd):
    scene = Scene(
        camera=Camera(width=32, height=18),
        sky=Sky(map_size=128),
        sea=Sea(wind_speed=25.0),
        render=RenderSettings(pipeline=pipeline, grid=(8, 6)),
    )
    with seamirror.Session(scene, ctx=ctx) as s:
        kind = "mesh" if pipeline == "modern" else "geometry"
        q = SurfaceQuery(s.inputs.waves, kind)
        under = 0
        for t in TIMES:
            cam = s.frame_camera(float(t))
            h = float(q.at(cam.eye[0], cam.eye[1], float(t)).height)
            assert cam.eye[2] >= h + 0.5 - 1e-6, (t, cam.eye, h)
            assert cam.eye[:2] == (0.0, 0.0)
            still = float(q.at(0.0, 0.0, float(t)).height)
            if still + 0.5 > 6.0:
                under += 1
                # lifted, view direction kept
                dz = cam.eye[2] - 6.0
                assert cam.look_at[2] == pytest.approx(-10.0 + dz)
            else:
                assert cam == s.camera  # untouched when the sea stays below
        assert under > 0.02 * len(TIMES)  # the 6 m eye really is inside waves at times
        s.frame(float(TIMES[0]))
        s.frame(float(TIMES[1]))
    err = capfd.readouterr().err
    assert err.count("lifted") == 1 and err.count("\n") == 1, err


def test_render_says_once_that_it_moved_the_eye(tmp_path, capfd):
    # t = 25 s: a crest under the default eye at 25 m/s (seed 1)
    out = tmp_path / "o.png"
    assert (
        main(
            [
                "render",
                "--wind",
                "25",
                "--time",
                "25",
                "--size",
                "32x18",
                "--grid",
                "8x6",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    err = capfd.readouterr().err
    assert err.count("lifted") == 1 and "t = 25 s" in err, err


def test_the_buoys_eye_follows_the_surface(ctx):
    scene = Scene(
        camera=Camera(
            width=32, height=18, eye=(5.0, 7.0, 6.0), ride="buoy", mast_m=2.5, buoy_m=3.0
        ),
        sky=Sky(map_size=128),
        sea=Sea(wind_speed=10.0),
    )
    with seamirror.Session(scene, ctx=ctx) as s:
        q = SurfaceQuery(s.inputs.waves, "mesh")
        eye_z, surf, pitch = [], [], []
        for t in TIMES[:80]:
            cam = s.frame_camera(float(t))
            h, n = footprint_mean(q, 5.0, 7.0, float(t), 1.5)
            # the mast stands on the mean surface along its mean normal
            want = np.array([5.0, 7.0, h]) + 2.5 * n
            assert np.allclose(cam.eye, want, atol=1e-9)
            eye_z.append(cam.eye[2])
            surf.append(float(q.at(5.0, 7.0, float(t)).height))
            f = np.subtract(cam.look_at, cam.eye)
            pitch.append(math.degrees(math.atan2(f[2], math.hypot(f[0], f[1]))))
    eye_z, surf = np.array(eye_z), np.array(surf)
    assert np.corrcoef(eye_z, surf)[0, 1] > 0.95
    assert np.std(eye_z) == pytest.approx(np.std(surf), rel=0.2)
    assert np.std(eye_z) > 0.2  # it heaves
    assert np.std(pitch) > 0.5  # and pitches with the hull
    # the footprint average is smoother than the point under the eye
    assert np.std(np.diff(eye_z - 2.5)) < np.std(np.diff(surf)) * 1.05


def test_a_buoy_from_a_scene_file_and_the_command_line(tmp_path):
    from seamirror.cli import _Parser
    from seamirror.cli.scene_args import add_scene_options, scene_from_args

    (tmp_path / "b.toml").write_text('[camera]\nride = "buoy"\nmast_m = 4.0\n')
    p = _Parser()
    add_scene_options(p)
    scene = scene_from_args(p.parse_args(["--scene", str(tmp_path / "b.toml")]))
    assert (scene.camera.ride, scene.camera.mast_m) == ("buoy", 4.0)
    scene = scene_from_args(p.parse_args(["--ride", "buoy", "--mast", "1.5"]))
    assert (scene.camera.ride, scene.camera.mast_m) == ("buoy", 1.5)
    with pytest.raises(seamirror.errors.SeamirrorError, match="'surf'"):
        Scene(camera=Camera(ride="surf")).validate()
    # a calm sea: the buoy's eye stands the mast above z = 0
    calm = Scene(
        camera=Camera(width=16, height=9, ride="buoy", mast_m=2.0),
        sky=Sky(map_size=128),
        sea=Sea(calm=True),
    )
    with seamirror.Session(calm) as s:
        assert s.frame_camera(3.0).eye == pytest.approx((0.0, 0.0, 2.0))


def test_the_clearance_query_reuses_the_frames_waves(ctx, monkeypatch):
    """Keeping the eye out of the water asks the surface the pipeline draws at that instant:
    it reads the very tiles the frame synthesises (no inverse FFT of its own) and its answer
    is the one a fresh query gives."""
    import numpy.fft

    scene = Scene(
        camera=Camera(width=64, height=36, eye=(0.0, 0.0, 1.0), look_at=(0.0, 50.0, 0.0)),
        sea=Sea(wind_speed=25.0, foam=False),
        sky=Sky(exposure=0.0),
    ).validate()
    calls = []
    real = numpy.fft.irfft2

    def counted(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    with seamirror.Session(scene, ctx) as s:
        s.frame(0.25)
        monkeypatch.setattr(numpy.fft, "irfft2", counted)
        s.pipeline.draw(s.camera, 7.25)  # a new time, no query: the frame's own FFTs
        alone = len(calls)
        calls.clear()
        s.frame(9.75)  # a new time with the query
        assert alone > 0 and len(calls) == alone
        cam = s.frame_camera(9.75)
        assert len(calls) == alone  # asked again: nothing new
        monkeypatch.setattr(numpy.fft, "irfft2", real)
        x, y, _ = scene.camera.eye
        fresh = SurfaceQuery(s.inputs.waves, "mesh").at(x, y, 9.75)
    want = max(scene.camera.eye[2], float(fresh.height) + scene.camera.clearance_m)
    assert cam.eye[2] == pytest.approx(want, abs=1e-9)
