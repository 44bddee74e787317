"""seamirror dataset: configs, draws, exact labels, deterministic shards, resume, the CLI."""

from __future__ import annotations

import io
import json
import math
import tarfile
from pathlib import Path

import numpy as np
import pytest

from datasets import TINY, InlineEngine
from seamirror.camera import ndc_rays, view_projection
from seamirror.cli import main
from seamirror.dataset.config import load_config, parse_config
from seamirror.dataset.draw import draw_scene
from seamirror.dataset.labels import (
    horizon_line,
    intrinsics,
    project_points,
    sun_direction,
    world_to_camera,
)
from seamirror.dataset.run import plan
from seamirror.dataset.run import run as run_plan
from seamirror.dataset.sample import Options, SampleRenderer
from seamirror.dataset.shards import open_store, tar_bytes
from seamirror.errors import SeamirrorError
from seamirror.scene import Camera, Scene, Sea, Sky, Sun
from seamirror.session import Session


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> Path:
    p = tmp_path_factory.mktemp("cfg") / "tiny.toml"
    p.write_text(TINY)
    return p


def _make(out: Path, config, engine, count=4, shard_size=2, maps=("mask",), seed=5) -> dict:
    p = plan(
        open_store(str(out)), config, Options(seed=seed, maps=maps), count, "webdataset", shard_size
    )
    return run_plan(p, engine)


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


# -- config ----------------------------------------------------------------------------------
def test_default_config_covers_day_twilight_night_calm_to_gale_deck_to_drone():
    config = load_config()
    scenes = [draw_scene(config, 0, i) for i in range(300)]
    el = np.array([s.sun.elevation_deg for s in scenes])
    assert (el > 10).any() and ((el < 0) & (el > -18)).any() and (el < -18).any()
    wind = np.array([s.sea.wind_speed for s in scenes])
    assert wind.min() < 2.0 and wind.max() > 17.0  # light air to gale
    assert any(s.sea.calm for s in scenes)
    h = np.array([s.camera.eye[2] for s in scenes])
    assert h.min() < 3.0 and h.max() > 60.0


@pytest.mark.parametrize(
    "text, words",
    [
        ("[cam]\nx = 1", "unknown table [cam]"),
        ("[sea]\nwind = 3.0", "unknown key 'wind'"),
        ("[sea]\nwind_speed = nan", "wind_speed"),
        ("[sea]\nwind_speed = { uniform = [12.0, 3.0] }", "lo <= hi"),
        ("[sea]\nwind_speed = { uniform = [3.0, 55.0] }", "55"),
        ("[sea]\nwind_speed = { uniform = [3.0, nan] }", "finite"),
        ("[camera]\nheight_m = { loguniform = [0.0, 10.0] }", "lo > 0"),
        ("[camera]\npitch_deg = { normal = [0.0, 3.0] }", "within"),
        ("[camera]\npitch_deg = 90.0", "pitch"),
        ('[sky]\nmodel = { choice = ["atmosphere", "x"] }', "'x'"),
        ('[sky]\nmodel = { choice = ["atmosphere"], weights = [-1] }', "weights"),
        ("[sky]\nmodel = { uniform = [1, 2] }", "not a number"),
        ("[sea]\ncalm = 3", "true or false"),
        ('[render]\nsize = "64by36"', "WxH"),
        ("[camera]\nheading_deg = 1.0\nheading_from_sun_deg = 0.0", "not both"),
        ("[labels]\nglint_threshold = -1", "glint_threshold"),
    ],
)
def test_bad_configs_are_one_line_naming_the_value(text, words):
    with pytest.raises(SeamirrorError) as err:
        parse_config(text, "t.toml")
    assert words in str(err.value) and "\n" not in str(err.value)


def test_bad_config_at_the_command_line_exits_2_and_writes_nothing(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("[sea]\nwind_speed = { uniform = [3.0, 55.0] }\n")
    out = tmp_path / "out"
    assert main(["dataset", "-o", str(out), "--count", "2", "--config", str(cfg)]) == 2
    err = capsys.readouterr().err.strip()
    assert "wind_speed" in err and "55" in err and len(err.splitlines()) == 1
    assert not out.exists()


# -- draws -----------------------------------------------------------------------------------
def test_sample_i_is_a_function_of_seed_and_i_alone(tiny):
    config = load_config(tiny)
    forward = [draw_scene(config, 9, i) for i in range(6)]
    backward = [draw_scene(config, 9, i) for i in reversed(range(6))][::-1]
    assert forward == backward
    assert forward[0] != forward[1]
    assert draw_scene(config, 10, 0) != forward[0]
    # a new field in the config leaves every other field's draw as it was
    more = parse_config(TINY + "time = { uniform = [0.0, 10.0] }\n", "more")
    a, b = draw_scene(config, 9, 3), draw_scene(more, 9, 3)
    assert (a.camera, a.sun, a.sea) == (b.camera, b.sun, b.sea) and a.render != b.render


def test_truncated_normal_and_weighted_choice_follow_their_laws():
    config = parse_config(
        "[camera]\npitch_deg = { normal = [-4.0, 2.0], within = [-6.0, 10.0] }"
        '\n[sky]\nmodel = { choice = ["atmosphere", "preetham"], '
        "weights = [3, 1] }\n",
        "t",
    )
    scenes = [draw_scene(config, 1, i) for i in range(2000)]
    pitch = np.array(
        [math.degrees(math.asin((s.camera.look_at[2] - s.camera.eye[2]) / 1000.0)) for s in scenes]
    )
    assert pitch.min() >= -6.0 - 1e-9 and pitch.max() <= 10.0
    # a normal(-4, 2) cut at -6 (one sigma below): its mean is -4 + 2 phi(1)/(1 - Phi(-1))
    phi1 = math.exp(-0.5) / math.sqrt(2 * math.pi)
    expected = -4.0 + 2.0 * phi1 / (1.0 - 0.5 * math.erfc(1.0 / math.sqrt(2.0)))
    assert abs(pitch.mean() - expected) < 0.1
    share = np.mean([s.sky.model == "preetham" for s in scenes])
    assert abs(share - 0.25) < 0.03


# -- labels against exact geometry -------------------------------------------------------------
def _pixel_from_gl(cam: Camera, point) -> np.ndarray:
    clip = view_projection(cam) @ np.r_[np.asarray(point, float), 1.0]
    ndc = clip[:3] / clip[3]
    return np.array([(ndc[0] + 1) / 2 * cam.width - 0.5, (1 - ndc[1]) / 2 * cam.height - 0.5])


def test_intrinsics_and_pose_project_a_world_point_where_the_renderer_does():
    cam = Camera(
        eye=(3.0, -2.0, 12.0), look_at=(150.0, 380.0, -20.0), fov_deg=40.0, width=320, height=200
    )
    points = np.array([[40.0, 300.0, 0.0], [-25.0, 90.0, 4.0], [120.0, 500.0, -3.0]])
    ours = project_points(cam, points)
    for p, uv in zip(points, ours, strict=True):
        assert np.allclose(uv, _pixel_from_gl(cam, p), atol=1e-6)
    # OpenCV camera axes: x right, y down, z forward
    r = world_to_camera(cam)[:3, :3]
    assert np.allclose(r @ r.T, np.identity(3)) and np.linalg.det(r) > 0
    assert (r @ np.array([0, 0, 1.0]))[1] < 0  # world up is camera -y
    k = intrinsics(cam)
    assert k[0, 2] == 159.5 and k[1, 2] == 99.5  # centre of the top-left pixel at (0, 0)
    assert (
        project_points(cam, [[3.0, -400.0, 12.0]])[0, 0]
        != project_points(cam, [[3.0, -400.0, 12.0]])[0, 0]
    )  # behind the camera: NaN


@pytest.mark.parametrize("dip_deg", [0.0, 1.5])
def test_horizon_end_points_are_the_rays_at_the_dip(dip_deg):
    cam = Camera(
        eye=(0.0, 0.0, 30.0), look_at=(200.0, 900.0, -60.0), fov_deg=55.0, width=400, height=300
    )
    (x0, y0), (x1, y1) = horizon_line(cam, math.radians(dip_deg))
    for x, y in ((x0, y0), (x1, y1)):
        d = ndc_rays(cam, (x + 0.5) / cam.width * 2 - 1, 1 - (y + 0.5) / cam.height * 2)
        el = math.degrees(math.asin(d[2] / np.linalg.norm(d)))
        assert el == pytest.approx(-dip_deg, abs=1e-9)


def test_horizon_is_the_boundary_of_the_renderers_sea_mask(ctx):
    cam = Camera(
        eye=(0.0, 0.0, 8.0), look_at=(300.0, 950.0, -40.0), fov_deg=45.0, width=160, height=90
    )
    with Session(Scene(camera=cam, sea=Sea(wind_speed=4.0))) as s:
        mask = s.sea_distance() > 0
    (_, y0), (_, y1) = horizon_line(cam)
    assert y0 == pytest.approx(y1)
    rows = np.arange(cam.height)[:, None]
    below = rows > y0 + 1.0  # pixel centres clearly below the horizon: sea
    above = rows < y0 - 2.0  # clearly above: sky (a crest may stand a pixel above it)
    assert mask[np.broadcast_to(below, mask.shape)].all()
    assert not mask[np.broadcast_to(above, mask.shape)].any()


def test_sun_pixel_is_where_the_disc_is_drawn_and_its_glint(ctx):
    sun = Sun(azimuth_deg=70.0, elevation_deg=4.0)
    d = sun_direction(Scene(sun=sun))
    eye = np.array([0.0, 0.0, 5.0])
    look = eye + 1000 * np.array([d[0], d[1], -0.01])  # sun in the upper half, its image below
    cam = Camera(eye=tuple(eye), look_at=tuple(look), fov_deg=20.0, width=200, height=150)
    scene = Scene(camera=cam, sun=sun, sea=Sea(calm=True))
    from seamirror.dataset.labels import geometry_labels

    labels = geometry_labels(scene)
    with Session(scene) as s:
        img = s.frame_linear().max(axis=-1)
        sky = s.sea_distance() == 0
        sun_rad = float(np.max(s.inputs.sun_radiance))
    disc = sky & (img > 0.3 * sun_rad)
    ys, xs = np.nonzero(disc)
    assert len(xs) > 0
    w = img[disc]
    centre = np.array([np.sum(xs * w) / w.sum(), np.sum(ys * w) / w.sum()])
    assert np.allclose(centre, labels["sun_pixel"], atol=0.5)
    # out of view or below the horizon: null
    behind = Scene(
        camera=Camera(
            eye=tuple(eye), look_at=tuple(eye - 1000 * d * [1, 1, 0]), width=200, height=150
        ),
        sun=sun,
    )
    assert geometry_labels(behind)["sun_pixel"] is None
    low = Scene(camera=cam, sun=Sun(azimuth_deg=70.0, elevation_deg=-3.0))
    assert geometry_labels(low)["sun_pixel"] is None
    # the glint map marks the sun's mirror image (its direction with z negated)
    mirror = project_points(cam, [eye + 1e4 * d * np.array([1, 1, -1])])[0]
    cfg = parse_config(
        '[render]\nsize = "200x150"\n[sea]\ncalm = true\n'
        "[sun]\nazimuth_deg = 70.0\nelevation_deg = 4.0\n"
        "[camera]\nheading_from_sun_deg = 0.0\nheight_m = 5.0\n"
        f"pitch_deg = {math.degrees(math.atan2(-0.01, math.hypot(d[0], d[1])))!r}"
        "\nfov_deg = 20.0\n",
        "t",
    )
    r = SampleRenderer(cfg, Options(seed=0, maps=("mask", "glint", "normal")))
    try:
        files = r.render(0)
    finally:
        r.close()
    from PIL import Image

    glint = np.asarray(Image.open(io.BytesIO(files["glint.png"])))
    ys, xs = np.nonzero(glint)
    assert len(xs) > 0
    assert abs(xs.mean() - mirror[0]) < 1.5 and abs(ys.mean() - mirror[1]) < 3.0
    rec = json.loads(files["json"])
    assert np.allclose(rec["sun_pixel"], labels["sun_pixel"], atol=1e-6)
    assert rec["whitecap_fraction"] == 0.0  # modern has foam; a calm sea has no whitecaps
    assert rec["hs_m"] == 0.0 and rec["mss"] == 0.0  # calm


@pytest.mark.parametrize("earth", ["flat", "round"])
def test_distance_buffer_of_a_calm_sea_is_the_plane_distance(ctx, earth):
    cam = Camera(eye=(0.0, 0.0, 7.0), look_at=(0.0, 500.0, -30.0), width=96, height=54)
    with Session(Scene(camera=cam, sea=Sea(calm=True, earth=earth))) as s:
        dist = s.sea_distance()
    from seamirror.camera import pixel_rays
    from seamirror.sea.earth import curvature

    d = pixel_rays(cam)
    c = curvature(earth)
    sea = d[..., 2] < -1e-3
    t = dist[sea].astype(np.float64)
    p = d[sea] * t[:, None]
    # on the mean surface (z = 0, or the round Earth's -c q^2), its near side
    residual = 7.0 + p[:, 2] + c * (p[:, 0] ** 2 + p[:, 1] ** 2)
    assert np.all(np.abs(residual) <= 1e-4 * t)
    if c > 0:
        q2 = d[sea][:, 0] ** 2 + d[sea][:, 1] ** 2
        assert np.all(t <= -d[sea][:, 2] / (2 * c * q2))
    else:
        assert np.allclose(t, 7.0 / -d[..., 2][sea], rtol=1e-4)
    assert (dist[d[..., 2] > 1e-3] == 0).all()


# -- shards ------------------------------------------------------------------------------------
def test_tar_headers_are_fixed_and_members_sorted():
    data = tar_bytes({"000000001": {"png": b"b", "json": b"{}"}, "000000000": {"png": b"a"}})
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        members = tar.getmembers()
    assert [m.name for m in members] == ["000000000.png", "000000001.json", "000000001.png"]
    assert all(
        m.mtime == 0 and m.uid == 0 and m.gid == 0 and m.uname == "" and m.mode == 0o644
        for m in members
    )
    assert tar_bytes({"000000000": {"png": b"a"}}) == tar_bytes({"000000000": {"png": b"a"}})


def test_shards_read_back_with_webdataset(tmp_path, tiny, ctx):
    import webdataset as wds

    out = tmp_path / "ds"
    manifest = _make(
        out, load_config(tiny), InlineEngine(), count=5, shard_size=2, maps=("mask", "distance")
    )
    assert [s["name"] for s in manifest["shards"]] == [
        "shard-000000.tar",
        "shard-000001.tar",
        "shard-000002.tar",
    ]
    urls = [str(out / s["name"]) for s in manifest["shards"]]
    ds = wds.WebDataset(urls, shardshuffle=False).decode("rgb8").to_tuple("png", "mask.png", "json")
    batches = list(ds.batched(2))
    images = np.concatenate([b[0] for b in batches])
    assert images.shape == (5, 27, 48, 3) and images.dtype == np.uint8
    records = [r for b in batches for r in b[2]]
    assert [r["index"] for r in records] == [0, 1, 2, 3, 4]
    assert all(len(r["intrinsics"]) == 3 and len(r["world_to_camera"]) == 4 for r in records)
    raw = next(iter(wds.WebDataset(urls[:1], shardshuffle=False)))
    assert set(raw) >= {"__key__", "png", "json", "mask.png", "distance.exr"}
    on_disk = json.loads((out / "manifest.json").read_text())
    import hashlib

    for s in on_disk["shards"]:
        assert hashlib.sha256((out / s["name"]).read_bytes()).hexdigest() == s["sha256"]


def test_resume_keeps_complete_shards_and_redoes_partial_and_corrupted(tmp_path, tiny, ctx):
    config = load_config(tiny)
    ref, out = tmp_path / "ref", tmp_path / "out"
    _make(ref, config, InlineEngine(), count=6)
    want = _files(ref)
    _make(out, config, InlineEngine(), count=6)
    # a run killed mid-shard: shard 1 cut short, a temporary left behind
    (out / "shard-000001.tar").write_bytes(want["shard-000001.tar"][:3000])
    (out / ".seamirror-part-999999999-deadbeef-shard-000002.tar").write_bytes(b"half")
    # a complete shard whose bytes changed (members intact): shard 2
    data = bytearray(want["shard-000002.tar"])
    data[2000] ^= 0xFF
    (out / "shard-000002.tar").write_bytes(bytes(data))
    stamp = (out / "shard-000000.tar").stat().st_mtime_ns
    engine = InlineEngine()
    p = plan(open_store(str(out)), config, Options(seed=5, maps=("mask",)), 6, "webdataset", 2)
    assert any("shard-000001.tar is incomplete" in n for n in p.notes)
    assert any("shard-000002.tar does not match its SHA-256" in n for n in p.notes)
    run_plan(p, engine, stream=io.StringIO())
    assert engine.shards == [1, 2]  # shard 0 verified and kept
    assert (out / "shard-000000.tar").stat().st_mtime_ns == stamp
    assert _files(out) == want  # the stale temporary is gone too
    # a second rerun finds everything complete
    engine = InlineEngine()
    _make(out, config, engine, count=6)
    assert engine.shards == []


def test_a_folder_of_another_dataset_is_refused(tmp_path, tiny, ctx):
    config = load_config(tiny)
    out = tmp_path / "out"
    _make(out, config, InlineEngine(), count=2)
    before = _files(out)
    with pytest.raises(SeamirrorError, match="another dataset .*seed"):
        _make(out, config, InlineEngine(), count=2, seed=6)
    assert _files(out) == before


def test_folder_format_and_its_digest(tmp_path, tiny, ctx):
    config = load_config(tiny)
    out = tmp_path / "f"
    p = plan(open_store(f"file://{out}"), config, Options(seed=5), 3, "folder", 2)
    m = run_plan(p, InlineEngine())
    assert sorted(x.name for x in out.iterdir()) == [
        "manifest.json",
        "shard-000000",
        "shard-000001",
    ]
    assert sorted(x.name for x in (out / "shard-000000").iterdir()) == [
        "000000000.json",
        "000000000.png",
        "000000001.json",
        "000000001.png",
    ]
    assert m["complete"] and m["samples_written"] == 3


# -- the command line -------------------------------------------------------------------------
def test_engine_ray_without_ray_is_one_line_exit_2(tmp_path, tiny, monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    out = tmp_path / "o"
    assert (
        main(["dataset", "-o", str(out), "--count", "2", "--config", str(tiny), "--engine", "ray"])
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert "needs Ray" in err and "seamirror[ray]" in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_maps_foam_without_a_foam_view_is_one_line_exit_2(tmp_path, capsys):
    # classic draws no foam view: asking it for the foam map is refused before anything renders
    cfg = tmp_path / "classic.toml"
    cfg.write_text(TINY + 'pipeline = "classic"\n')
    out = tmp_path / "o"
    args = ["dataset", "-o", str(out), "--count", "2", "--config", str(cfg), "--maps", "foam"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "foam" in err and "classic" in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_dry_run_prints_scenes_and_an_estimate_and_writes_nothing(tmp_path, tiny, capsys, ctx):
    out = tmp_path / "o"
    assert (
        main(
            [
                "dataset",
                "-o",
                str(out),
                "--count",
                "100",
                "--config",
                str(tiny),
                "--dry-run",
                "--seed",
                "4",
            ]
        )
        == 0
    )
    lines = capsys.readouterr().out.strip().splitlines()
    scenes = [json.loads(line) for line in lines[:3]]
    assert [s["index"] for s in scenes] == [0, 1, 2]
    from seamirror.scene_file import scene_to_dict

    assert scenes[1]["scene"] == json.loads(
        json.dumps(scene_to_dict(draw_scene(load_config(tiny), 4, 1)))
    )
    assert lines[3].startswith("estimated time:")
    assert not out.exists()


def test_scene_in_the_record_reads_back_as_the_same_scene(tmp_path, tiny, ctx):
    from seamirror.scene_file import load_scene

    scene = draw_scene(load_config(tiny), 2, 7)
    from seamirror.scene_file import scene_to_dict

    d = scene_to_dict(scene)
    lines = []
    for table, values in d.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {json.dumps(v)}" for k, v in values.items()]
    path = tmp_path / "s.toml"
    path.write_text("\n".join(lines) + "\n")
    assert load_scene(path) == scene


@pytest.mark.parametrize("size", ["0x10", "64"])
def test_bad_size_option(size, tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        main(["dataset", "-o", str(tmp_path / "o"), "--count", "1", "--size", size])
    assert e.value.code == 2


def test_moon_pixel_at_night_is_where_the_moon_disc_is(ctx):
    from seamirror.dataset.labels import geometry_labels, moon_direction

    sky = Sky(time_utc="2026-03-03T22:00:00Z", latitude_deg=40.0, longitude_deg=0.0, stars=False)
    from seamirror.astro.sun import sun_position
    from seamirror.fieldcheck import parse_utc

    pos = sun_position(parse_utc(sky.time_utc), 40.0, 0.0)
    sun = Sun(azimuth_deg=pos.azimuth, elevation_deg=pos.elevation)
    moon = moon_direction(Scene(sky=sky))
    assert moon is not None and moon[2] > 0.1 and pos.elevation < -18
    eye = np.array([0.0, 0.0, 5.0])
    cam = Camera(
        eye=tuple(eye), look_at=tuple(eye + 1000 * moon), fov_deg=10.0, width=120, height=90
    )
    scene = Scene(camera=cam, sun=sun, sky=sky, sea=Sea(calm=True))
    px = geometry_labels(scene)["moon_pixel"]
    assert np.allclose(px, [59.5, 44.5], atol=1e-6)  # looking straight at it
    with Session(scene) as s:
        img = s.frame_linear().max(axis=-1)
    ys, xs = np.nonzero(img > 0.5 * img.max())
    assert abs(xs.mean() - px[0]) < 1.0 and abs(ys.mean() - px[1]) < 1.0
