"""The modern pipeline from the command line: PNG, linear EXR, the sun view, bad input."""

import math

import numpy as np
import pytest
from PIL import Image

from seamirror import Camera, RenderSettings, Scene, Session
from seamirror.camera import pixel_rays
from seamirror.cli import main
from seamirror.polar.mapfile import read_image
from seamirror.shading.disc import sky_display
from seamirror.tonemap import to_uint8, tone_map

SMALL = ["--size", "96x54", "--grid", "48x32", "--pipeline", "modern"]


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.slow
def test_exr_is_the_linear_frame_and_png_its_tone_map(tmp_path, capsys):
    exr, png = tmp_path / "o.exr", tmp_path / "o.png"
    assert run(capsys, "render", "-o", str(exr), *SMALL, "--time", "0.5")[0] == 0
    assert run(capsys, "render", "-o", str(png), *SMALL, "--time", "0.5")[0] == 0
    linear = read_image(exr)
    assert linear.shape == (54, 96, 3) and linear.dtype == np.float32
    sc = Scene(
        camera=Camera(width=96, height=54),
        render=RenderSettings(pipeline="modern", grid=(48, 32), time=0.5),
    )
    with Session(sc) as s:
        np.testing.assert_array_equal(linear, s.frame_linear())
        exposure = s.inputs.exposure
        sun = s.inputs.sun_direction
        rays = pixel_rays(s.camera)
    shown = np.asarray(Image.open(png)).astype(int)
    # the PNG is the EXR's tone map, the sky's bright part held with its hue and the sky's
    # disc held at the shoulder (tests/test_sun_display.py); the horizon's mixed rows left out
    pixel = math.radians(sc.camera.fov_deg) / sc.camera.height
    sky, sea = rays[..., 2] > math.sin(pixel), rays[..., 2] < -math.sin(3 * pixel)
    held = np.where(sky[..., None], sky_display(linear, exposure), linear)
    disc = np.arccos(np.clip(rays @ sun, -1, 1)) < math.radians(1.0)
    off = ~disc & (sky | sea)
    assert np.abs(shown - to_uint8(tone_map(held, exposure)))[off].max() <= 1
    # (a pixel here is wider than the disc: the held disc is never brighter than the true one)
    assert np.all(shown[disc] <= to_uint8(tone_map(linear, exposure))[disc].astype(int) + 1)
    assert linear.max() > 100  # the sun's disc at its true radiance, far above white


@pytest.mark.slow
def test_sun_view_is_the_glitter_alone(tmp_path, capsys):
    exr, png = tmp_path / "sun.exr", tmp_path / "sun.png"
    for out in (exr, png):
        assert run(capsys, "render", "-o", str(out), *SMALL, "--debug-view", "sun")[0] == 0
    sun = read_image(exr)
    assert sun[:20].max() == 0  # sky rows: no reflected sun
    assert sun.max() > 1.0  # the glitter is HDR
    img = np.asarray(Image.open(png))
    assert img.max() == 255 and img[:20].max() == 0


def test_an_exr_from_the_8_bit_pipeline_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "o.exr"
    code, _, err = run(capsys, "render", "-o", str(out), "--size", "96x54", "--pipeline", "classic")
    assert code == 2 and "classic" in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("view", ["bump", "sparkles"])
def test_a_view_the_modern_pipeline_lacks_is_exit_2(tmp_path, capsys, view):
    out = tmp_path / "o.png"
    with pytest.raises(SystemExit) as exc:
        raise SystemExit(main(["render", "-o", str(out), *SMALL, "--debug-view", view]))
    assert exc.value.code == 2 and view in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_bench_times_modern_beside_classic(capsys):
    import json

    code, out, _ = run(
        capsys, "bench", "--json", "--frames", "2", "--frames-only", "--size", "96x54"
    )
    assert code == 0
    names = [r["pipeline"] for r in json.loads(out)["results"]]
    assert names[:2] == ["classic", "modern"]  # the baselines follow; reference is offline
    assert "reference" not in names


def test_modern_render_is_deterministic(tmp_path, capsys):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for out in (a, b):
        assert run(capsys, "render", "-o", str(out), *SMALL, "--time", "1.25")[0] == 0
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.slow
def test_modern_is_the_default_and_passes_stay_classic(tmp_path, capsys):
    default, modern, classic = (tmp_path / f"{n}.png" for n in ("d", "m", "c"))
    size = ["--size", "96x54", "--grid", "48x32"]
    assert run(capsys, "render", "-o", str(default), *size)[0] == 0
    assert run(capsys, "render", "-o", str(modern), *size, "--pipeline", "modern")[0] == 0
    assert run(capsys, "render", "-o", str(classic), *size, "--pipeline", "classic")[0] == 0
    assert default.read_bytes() == modern.read_bytes() != classic.read_bytes()
    # the seed's image sequence is the classic pipeline's own: its last image is classic's
    assert run(capsys, "passes", "-o", str(tmp_path / "p"), *size)[0] == 0
    from PIL import Image

    final = np.asarray(Image.open(tmp_path / "p" / "8_final.png"))
    assert np.array_equal(final, np.asarray(Image.open(classic))[..., :3])
    code, _, err = run(capsys, "passes", "-o", str(tmp_path / "q"), *size, "--pipeline", "modern")
    assert code == 2 and "classic" in err and not (tmp_path / "q").exists()
