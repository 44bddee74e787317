"""The command line end to end: every command runs; bad input is one line, exit 2, no file."""

import json

import numpy as np
import pytest
from PIL import Image

from seamirror.cli import COMMANDS, build_parser, main

SMALL = ["--size", "96x54", "--grid", "48x32"]


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_help_of_every_command_describes_every_option(capsys):
    parser = build_parser()
    with pytest.raises(SystemExit) as exc:
        parser.parse_args(["--help"])
    assert exc.value.code == 0
    top = capsys.readouterr().out
    for name in COMMANDS:
        assert name in top
        with pytest.raises(SystemExit):
            parser.parse_args([name, "--help"])
        text = capsys.readouterr().out
        assert "usage: seamirror " + name in text
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, p in sub.choices.items():
        for action in p._actions:
            assert action.help, f"{name} {action.option_strings} has no help"


@pytest.mark.slow
def test_render_writes_a_png_of_the_requested_size(tmp_path, capsys):
    out = tmp_path / "sea.png"
    code, stdout, _ = run(capsys, "render", "-o", str(out), *SMALL)
    assert code == 0 and "wrote" in stdout
    img = np.asarray(Image.open(out))
    assert img.shape == (54, 96, 3) and img.dtype == np.uint8
    assert img.std() > 5  # not a blank frame


@pytest.mark.slow
def test_render_options_reach_the_image(tmp_path, capsys):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert run(capsys, "render", "-o", str(a), *SMALL)[0] == 0
    assert (
        run(
            capsys,
            "render",
            "-o",
            str(b),
            *SMALL,
            "--eye",
            "5,-3,20",
            "--calm",
            "--sun-elevation",
            "40",
            "--sun-azimuth",
            "200",
            "--fov",
            "70",
            "--time",
            "2.5",
            "--seed",
            "4",
            "--unmerged",
        )[0]
        == 0
    )
    assert not np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))


def test_render_is_deterministic(tmp_path, capsys):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for out in (a, b):
        assert run(capsys, "render", "-o", str(out), *SMALL, "--time", "1.25")[0] == 0
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.slow
def test_debug_views_are_linear(tmp_path, capsys):
    for view in ("fresnel", "env", "etex", "normal", "bump"):
        out = tmp_path / f"{view}.png"
        assert (
            run(
                capsys,
                "render",
                "-o",
                str(out),
                *SMALL,
                "--pipeline",
                "classic",
                "--debug-view",
                view,
            )[0]
            == 0
        )
    fres = np.asarray(Image.open(tmp_path / "fresnel.png")).astype(int)
    assert np.all(fres[..., 0] == fres[..., 1])  # grey
    assert fres[:5].max() == 0  # sky rows: 0
    assert 3 <= fres[-1].min() < 40  # ~ F(steep) x 255 near the bottom, not tone-mapped


@pytest.mark.slow
def test_scene_file_and_sun_from_date(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text("[camera]\nfov_deg = 35.0\n[sea]\ncalm = true\n")
    out = tmp_path / "s.png"
    code, _, err = run(
        capsys,
        "render",
        "-o",
        str(out),
        *SMALL,
        "--pipeline",
        "classic",
        "--scene",
        str(scene),
        "--time",
        "2026-06-21T18:00:00Z",
        "--lat",
        "51.48",
        "--lon",
        "0",
    )
    assert code == 0, err
    assert out.exists()


@pytest.mark.slow
def test_passes_writes_the_sequence_and_a_sheet(tmp_path, capsys):
    code, _, _ = run(capsys, "passes", "-o", str(tmp_path / "p"), *SMALL)
    assert code == 0
    names = sorted(f.name for f in (tmp_path / "p").iterdir() if not f.name.startswith("."))
    assert (tmp_path / "p" / ".seamirror-manifest.json").is_file()  # the folder rule's record
    assert any("sheet" in n for n in names)
    assert len(names) >= 8
    imgs = {n: np.asarray(Image.open(tmp_path / "p" / n)).astype(int) for n in names}
    assert not np.array_equal(imgs["1_fresnel.png"], imgs["2_plus_bump.png"])


@pytest.mark.slow
def test_bench_json(capsys):
    code, out, _ = run(capsys, "bench", "--json", "--frames", "2", "--frames-only", *SMALL)
    assert code == 0
    report = json.loads(out)
    r = report["results"][0]
    assert r["pipeline"] == "classic" and (r["width"], r["height"]) == (96, 54)
    assert r["frames"] == 2 and 0 < r["ms_median"] < 60_000
    assert "renderer" in report["machine"]["gl"]


@pytest.mark.slow
def test_bench_breakdown_adds_up(capsys):
    code, out, _ = run(
        capsys, "bench", "--json", "--frames", "4", "--frames-only", "--breakdown", *SMALL
    )
    assert code == 0
    rows = json.loads(out)["breakdown"]
    assert rows[0]["step"].startswith("sea on the CPU") and rows[-1]["step"] == "up to sky"
    assert all(0 < r["ms_median"] < 60_000 for r in rows)
    # one row per pass the default scene draws (merged, with the water pass), then the sky
    assert [r["step"].split(":")[0] for r in rows[1:]] == [
        "up to pass 1",
        "up to pass 2",
        "up to pass 5",
        "up to pass 6",
        "up to sky",
    ]


BAD = [
    (["--size", "0x5"], "--size"),
    (["--size", "abc"], "--size"),
    (["--fov", "500"], "--fov"),
    (["--fov", "nan"], "--fov"),
    (["--debug-view", "sparkles"], "sparkles"),
    (["--eye", "1,2"], "--eye"),
    (["--eye", "0,0,-3"], "-3"),
    (["--sun-elevation", "95"], "95"),
    (["--wind", "-1"], "--wind"),
    (["--look-at", "0,0,0", "--eye", "0,0,5"], "vertical"),
    (["--time", "yesterday"], "yesterday"),
    (["--lat", "50"], "--lat"),
]


@pytest.mark.parametrize("extra, named", BAD)
def test_bad_render_input_is_one_line_exit_2_and_no_file(tmp_path, capsys, extra, named):
    out = tmp_path / "o.png"
    with pytest.raises(SystemExit) as exc:
        code = main(["render", "-o", str(out), *SMALL, *extra])
        raise SystemExit(code)
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert len(err.strip().splitlines()) == 1 and named in err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_missing_and_corrupt_environment_maps(tmp_path, capsys):
    out = tmp_path / "o.png"
    code, _, err = run(capsys, "render", "-o", str(out), *SMALL, "--env", "nope.png")
    assert code == 2 and "nope.png" in err and len(err.strip().splitlines()) == 1
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n this is not a png")
    code, _, err = run(capsys, "render", "-o", str(out), *SMALL, "--env", str(bad))
    assert code == 2 and "bad.png" in err and len(err.strip().splitlines()) == 1
    wide = tmp_path / "wide.png"
    Image.fromarray(np.zeros((32, 64, 3), np.uint8)).save(wide)
    code, _, err = run(capsys, "render", "-o", str(out), *SMALL, "--env", str(wide))
    assert code == 2 and "square" in err
    assert not out.exists()


def test_an_existing_output_survives_a_failed_render(tmp_path, capsys):
    out = tmp_path / "keep.png"
    out.write_bytes(b"old")
    code, _, _ = run(capsys, "render", "-o", str(out), *SMALL, "--env", "missing.exr")
    assert code == 2 and out.read_bytes() == b"old"


def test_a_user_polar_map_renders(tmp_path, capsys):
    from seamirror.polar.mapping import texel_directions

    z = texel_directions(64)[..., 2]
    rgb = np.stack([80 + 100 * (z > 0), 120 + 60 * (z > 0), 200 * np.ones_like(z)], -1)
    env = tmp_path / "env.png"
    Image.fromarray(rgb.astype(np.uint8)).save(env)
    out = tmp_path / "o.png"
    assert (
        run(capsys, "render", "-o", str(out), *SMALL, "--pipeline", "classic", "--env", str(env))[0]
        == 0
    )
    sky = np.asarray(Image.open(out))[0]
    np.testing.assert_allclose(sky.mean(axis=0), [180, 180, 200], atol=3)  # used as stored


def test_an_unlabelled_hdr_map_finds_its_own_sun(tmp_path):
    from seamirror.output import write_exr
    from seamirror.polar.mapfile import load_polar_map
    from seamirror.polar.mapping import direction
    from seamirror.sky.preetham_map import sky_map

    env = sky_map(130.0, 25.0, size=256)
    write_exr(tmp_path / "m.exr", env.radiance)  # no metadata
    got = load_polar_map(tmp_path / "m.exr").sun_direction
    assert np.degrees(np.arccos(got @ direction(130.0, 25.0))) < 0.3


@pytest.mark.slow
@pytest.mark.parametrize("suffix", [".exr", ".png"])
def test_render_accepts_what_envmap_writes(tmp_path, capsys, suffix):
    env = tmp_path / f"sky{suffix}"
    assert (
        run(
            capsys,
            "envmap",
            "-o",
            str(env),
            "--size",
            "128",
            "--sun-elevation",
            "35",
            "--sun-azimuth",
            "0",
            "--exposure",
            "14",
        )[0]
        == 0
    )  # one fixed EV100 for both
    out = tmp_path / "o.png"
    code, _, err = run(
        capsys,
        "render",
        "-o",
        str(out),
        *SMALL,
        "--pipeline",
        "classic",
        "--env",
        str(env),
        "--exposure",
        "14",
        # the fixed water model: case-1 water is lit by the analytic sun, whose radiance an
        # 8-bit PNG cannot carry (the EXR names it); the test compares the maps, not the water
        "--water",
        "albedo",
    )
    assert code == 0, err
    scene = tmp_path / "s.toml"
    scene.write_text("[sky]\nmap_size = 128\n")
    default = tmp_path / "d.png"
    assert (
        run(
            capsys,
            "render",
            "-o",
            str(default),
            *SMALL,
            "--pipeline",
            "classic",
            "--sun-elevation",
            "35",
            "--sun-azimuth",
            "0",
            "--scene",
            str(scene),
            "--exposure",
            "14",
            "--water",
            "albedo",
        )[0]
        == 0
    )
    a = np.asarray(Image.open(out)).astype(int)
    b = np.asarray(Image.open(default)).astype(int)
    # the built-in sky and the file hold the same map: the same image, up to 8-bit rounding
    # the EXR names its sun; the PNG's alpha is the sun term spread for the default sea, as
    # render spreads it: either way the same picture, up to 8-bit rounding
    assert np.abs(a - b).max() <= 2


@pytest.mark.parametrize(
    "toml, named",
    [
        ('[camera]\nfov_deg = "wide"\n', "fov_deg"),
        ("[camera]\neye = [0, 0]\n", "eye"),
        ("[sea]\ncalm = 1\n", "calm"),
        ("[render]\ngrid = [64.5, 48]\n", "grid"),
        ("[sky]\nexposure = nan\n", "exposure"),
        ("[ocean]\nwind = 3\n", "ocean"),
        ("[camera]\nzoom = 2\n", "zoom"),
        ("[camera\n", "TOML"),
    ],
)
def test_bad_scene_files_are_one_line_errors(tmp_path, capsys, toml, named):
    scene = tmp_path / "bad.toml"
    scene.write_text(toml)
    out = tmp_path / "o.png"
    code, _, err = run(capsys, "render", "-o", str(out), *SMALL, "--scene", str(scene))
    assert code == 2 and named in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.slow
def test_wind_reaches_the_sea(tmp_path, capsys):
    imgs = []
    for wind in ("3", "14"):
        out = tmp_path / f"w{wind}.png"
        assert (
            run(
                capsys,
                "render",
                "-o",
                str(out),
                *SMALL,
                "--wind",
                wind,
                "--wind-direction",
                "90",
                "--debug-view",
                "normal",
            )[0]
            == 0
        )
        imgs.append(np.asarray(Image.open(out)).astype(float))
    sea = imgs[0][..., 2] > 0
    # stronger wind, steeper waves: normals stray further from vertical (blue = N_z)
    assert imgs[1][..., 2][sea].mean() < imgs[0][..., 2][sea].mean()
