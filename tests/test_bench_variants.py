"""The sparkles as a build option of the modern pipeline (``[render] sparkles``,
``--no-sparkles``), and bench's runner of named frame variants (bench/frames.py) that the
weather's, the sparkles' and the air's costs come from."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session, Sun
from seamirror.bench import frames
from seamirror.cli.scene_args import add_scene_options, scene_from_args
from seamirror.errors import SeamirrorError
from seamirror.polar.mapping import direction

EYE, SUN_EL = 2.0, 20.0


def _glitter(sparkles: bool | None = None) -> Scene:
    """A wind sea looked at toward a low sun's glitter from near the water."""
    eye = np.array([0.0, 0.0, EYE])
    cam = Camera(
        eye=tuple(eye),
        look_at=tuple(eye + 10 * direction(0.0, -SUN_EL)),
        fov_deg=20.0,
        width=96,
        height=54,
    )
    render = RenderSettings() if sparkles is None else RenderSettings(sparkles=sparkles)
    return Scene(
        camera=cam,
        sun=Sun(azimuth_deg=0.0, elevation_deg=SUN_EL),
        sea=Sea(wind_speed=7.0, foam=False),
        render=render,
    )


def _sun(session: Session) -> np.ndarray:
    return session.frame_linear(0.6, debug_view="sun")[..., 1]


def test_the_sparkles_are_a_build_option_on_by_default(ctx):
    assert RenderSettings().sparkles is True
    with Session(_glitter(), ctx) as s:
        assert s.pipeline.sparkles is True
        assert np.abs(s.pipeline.circumsolar.irradiance).max() > 0  # the rings are there
        lit = _sun(s)
        first = s.pipeline
        s.set_render(sparkles=False)  # a build option: the pipeline is rebuilt
        assert s.pipeline is not first and s.pipeline.sparkles is False
        assert not np.any(s.pipeline.circumsolar.irradiance)  # no rings either
        lobe = _sun(s)
        s.set_render(sparkles=True)
        again = _sun(s)
    with Session(_glitter(False), ctx) as s:
        fresh_lobe = _sun(s)
    with Session(_glitter(True), ctx) as s:
        explicit = _sun(s)
    # no state outlives a pipeline: a lobe-only one built before leaves the next as it was
    assert np.array_equal(again, lit) and np.array_equal(explicit, lit)
    assert np.array_equal(fresh_lobe, lobe)
    # the sparkles are points of light far brighter than the lobe they average to
    core = lobe > 0.3 * lobe.max()
    assert core.sum() > 20
    assert lit[core].max() > 2.5 * lobe[core].max()  # measured 3.4x
    # ... with dark water between them (measured half the core's pixels), where the lobe has none
    assert np.mean(lit[core] == 0) > 0.3 and not np.any(lobe[core] == 0)
    assert lit[core].sum() == pytest.approx(lobe[core].sum(), rel=0.1)  # measured 1.9 %


def test_no_sparkles_on_the_command_line_and_in_a_scene_file(tmp_path):
    import argparse

    p = argparse.ArgumentParser()
    add_scene_options(p)
    assert scene_from_args(p.parse_args([])).render.sparkles is True
    assert scene_from_args(p.parse_args(["--no-sparkles"])).render.sparkles is False
    path = tmp_path / "s.toml"
    path.write_text("[render]\nsparkles = false\n")
    assert scene_from_args(p.parse_args(["--scene", str(path)])).render.sparkles is False
    path.write_text("[render]\nsparkles = 3\n")
    with pytest.raises(SeamirrorError, match="sparkles"):
        scene_from_args(p.parse_args(["--scene", str(path)]))


def test_the_feature_variants_are_the_frames_they_name():
    scene = Scene(sea=Sea(foam=True), render=RenderSettings(pipeline="classic", sparkles=False))
    v = frames.feature_variants(scene)
    assert list(v)[:5] == ["plain", "foam", "swell", "both", "no_clearance"]
    plain = v["plain"].scene
    # today's modern frame: no foam, no swell, the sparkles on whatever the scene says
    assert (plain.render.pipeline, plain.render.sparkles) == ("modern", True)
    assert (plain.sea.foam, plain.sea.swell) == (False, ())
    swell = (frames.Swell(*frames.BENCH_SWELL),)

    def sea(name: str) -> tuple:
        return v[name].scene.sea.foam, v[name].scene.sea.swell

    assert (sea("foam"), sea("swell"), sea("both")) == ((True, ()), (False, swell), (True, swell))
    for name in ("foam", "swell", "both", "lobe"):  # each differs from today's in one part
        assert v[name].scene.camera == plain.camera and v[name].clearance
    assert v["no_clearance"] == frames.Variant(plain, clearance=False)
    assert v["lobe"].scene == dataclasses.replace(
        plain, render=dataclasses.replace(plain.render, sparkles=False)
    )
    # the default sky has aerial perspective over a round Earth: the seed's flat sea beside it
    air = v["seed_air"].scene
    assert plain.sky.aerial_perspective and plain.sea.earth != "flat"
    assert (air.sky.aerial_perspective, air.sea.earth) == (False, "flat")
    assert dataclasses.replace(air, sky=plain.sky, sea=plain.sea) == plain
    flat = dataclasses.replace(
        scene,
        sky=dataclasses.replace(scene.sky, aerial_perspective=False),
        sea=dataclasses.replace(scene.sea, earth="flat"),
    )
    assert "seed_air" not in frames.feature_variants(flat)
    # a scene's own swells are the weather's swell
    own = dataclasses.replace(scene, sea=dataclasses.replace(scene.sea, swell=swell * 2))
    assert frames.weather_variants(own)["swell"].scene.sea.swell == swell * 2


def test_time_variants_draws_each_variant_at_its_own_times(monkeypatch):
    """Every variant in alternating blocks, at times of its own, drawn through its session or
    (clearance off) by the pipeline from the scene's camera; equal scenes share one session."""
    made, drawn = [], []

    class Pipeline:
        def __init__(self, session):
            self.session = session

        def draw(self, camera, t):
            drawn.append((self.session.name, "direct", t))

    class FakeSession:
        def __init__(self, scene):
            self.name = scene.camera.width
            self.pipeline = Pipeline(self)
            self.camera = scene.camera
            made.append(self.name)

        def frame(self, t):
            drawn.append((self.name, "frame", t))

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            pass

    monkeypatch.setattr(frames, "Session", FakeSession)
    one, two = (Scene(camera=Camera(width=w, height=36)) for w in (64, 80))
    one.render.time = 5.0
    # "c": an equal scene, not the same object
    variants = {
        "a": frames.Variant(one),
        "b": frames.Variant(two),
        "c": frames.Variant(copy.deepcopy(one), clearance=False),
    }
    timed = frames.time_variants(variants, frames=7, block=3, fps=10.0)
    assert made == [64, 80]  # "a" and "c" share the session of one scene
    assert set(timed) == set(variants) and all(t.ms >= 0 and t.cpu_ms >= 0 for t in timed.values())
    warm = frames.WARMUP
    kinds = [(s, k) for s, k, _ in drawn]
    want = [(64, "frame"), (80, "frame"), (64, "direct")]
    # warm-up frames, then blocks of 3, 3 and 1 frames of each variant in turn
    assert kinds == [w for w in want for _ in range(warm)] + [
        w for n in (3, 3, 1) for w in want for _ in range(n)
    ]
    times = {}
    for s, k, t in drawn:
        times.setdefault((s, k), []).append(t)
    gap = frames.VARIANT_GAP_S
    for n, key in enumerate(want):
        i = np.arange(-warm, 7)
        assert times[key] == pytest.approx(list(5.0 + gap * n + i / 10.0))


def test_weather_report_ratios_of_medians_and_of_fastest_frames():
    """The weather's ratios to today's frame: of the wall-clock medians, of the CPU-time
    medians and of each variant's fastest frame's CPU time (here all different)."""
    t = frames.Timed
    timed = {
        "plain": t(100.0, 80.0, 50.0),
        "foam": t(110.0, 96.0, 55.0),
        "swell": t(104.0, 84.0, 51.0),
        "both": t(112.0, 100.0, 56.0),
        "no_clearance": t(98.0, 79.0, 49.0),
    }
    w = frames.weather_report(Scene(), timed, 7)
    assert w["foam_swell_ratio"] == pytest.approx(1.12) and w["swell_ratio"] == pytest.approx(1.04)
    assert w["cpu_ratios"]["foam_swell"] == pytest.approx(1.25)
    assert w["cpu_min_ratios"] == pytest.approx(
        {"foam": 1.1, "swell": 1.02, "foam_swell": 1.12, "clearance": 50.0 / 49.0}, abs=1e-4
    )


@pytest.mark.slow
def test_bench_writes_its_report_and_prints_every_feature_cost(tmp_path, capsys):
    """``bench -o FILE`` writes the report printed by ``--json`` and prints the table; the
    weather's, the whitecaps', the sparkles' and the air's costs all come from one run."""
    import json

    from seamirror.cli import main

    out = tmp_path / "bench.json"
    common = ["bench", "--frames", "1", "--frames-only", "--size", "32x18", "--grid", "8x6"]
    assert main([*common, "-o", str(out)]) == 0
    text = capsys.readouterr().out
    report = json.loads(out.read_text())
    assert list(report) == ["results", "weather", "machine", "foam", "glitter", "air"]
    w, g, f, air = report["weather"], report["glitter"], report["foam"], report["air"]
    plain = w["ms_median_without_swell"]
    # one run's "plain" frame is what every cost is measured on or against
    assert g["on_ms_median"] == plain == air["on_ms_median"] == f["off_ms_median"]
    assert f["on_ms_median"] == w["ms_median_with_foam"] and f["ratio"] == w["foam_ratio"]
    for cost in (g, air):
        assert cost["ratio"] == pytest.approx(plain / cost["off_ms_median"], rel=1e-3)
    assert air["table_ms_median"] > 0
    for line in ("no foam, no swell", "air + round Earth", "sparkles + circumsolar rings"):
        assert line in text
    assert f"lobe alone {g['off_ms_median']:8.2f} ms" in text
    assert not list(tmp_path.glob(".*"))  # no temporary left behind
