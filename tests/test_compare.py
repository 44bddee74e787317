"""``compare`` end to end on a tiny size, its failure modes, and the glitter estimator against a
Cox-Munk sea of known slope variance."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from seamirror.cli import main
from seamirror.compare import glitter
from seamirror.compare.run import compared_pipelines, run_compare
from seamirror.compare.suite import SUITE
from seamirror.pipelines import registry
from seamirror.scene import Scene
from seamirror.tonemap import filmic
from seamirror.vertex.fresnel import fresnel

ONLY = ["wind_3", "hdri_sky", "calm"]


@pytest.mark.slow
def test_compare_writes_the_whole_folder(tmp_path, monkeypatch):
    out = tmp_path / "cmp"
    data = run_compare(out, 48, 27, 2, quiet=True, only=ONLY)
    q = json.loads((out / "quality.json").read_text())
    assert q["scenes"] == data["scenes"]
    assert [s["name"] for s in q["scenes"]] == ONLY
    others = ["classic", "modern", "phong", "spheremap"]  # every pipeline but the ground truth
    assert compared_pipelines() == others and registry.ground_truth().name == "reference"
    assert q["reference"] == "reference"
    for s in q["scenes"]:
        assert set(s) == {"name", "results"}
        assert [r["pipeline"] for r in s["results"]] == [*others, "reference"]
        for r in s["results"]:
            assert set(r) == {"pipeline", "flip_mean", "psnr", "ms"}
            assert 0.0 <= r["flip_mean"] <= 1.0 and r["ms"] > 0
        for p in [*others, "reference"]:
            assert (out / s["name"] / f"{p}.png").is_file()
    md = (out / "quality.md").read_text()
    assert "Where classic errs most" in md and "Glitter against Cox & Munk" in md
    assert {r["pipeline"] for r in q["glitter"]["pipelines"]} == {"reference", *others}
    assert (out / "compare_sheet.png").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cmp"]  # no temporary left over

    # again, reusing the reference: it is never traced, and its images and figures are kept
    from seamirror.errors import SeamirrorError
    from seamirror.pipelines import reference

    ref_png = (out / "wind_3" / "reference.png").read_bytes()

    def no_trace(*a, **k):
        raise AssertionError("the reference was traced again")

    monkeypatch.setattr(reference.ReferencePipeline, "trace", no_trace)
    again = run_compare(out, 48, 27, 2, quiet=True, only=ONLY, reuse_reference=True)
    assert (out / "wind_3" / "reference.png").read_bytes() == ref_png
    assert [r for s in again["scenes"] for r in s["results"] if r["pipeline"] == "reference"] == [
        r for s in q["scenes"] for r in s["results"] if r["pipeline"] == "reference"
    ]
    assert again["glitter"]["pipelines"][0] == q["glitter"]["pipelines"][0]
    with pytest.raises(SeamirrorError, match="rays"):
        run_compare(out, 48, 27, 3, quiet=True, only=ONLY, reuse_reference=True)
    monkeypatch.undo()
    (out / "notes.txt").write_text("mine")
    run_compare(out, 48, 27, 1, quiet=True, only=["calm"], with_glitter=False)  # replaced
    assert [s["name"] for s in json.loads((out / "quality.json").read_text())["scenes"]] == ["calm"]
    # the older run's scenes went with it; the user's file stayed
    assert sorted(p.name for p in out.iterdir()) == [
        ".seamirror-manifest.json",
        "calm",
        "compare_sheet.png",
        "notes.txt",
        "quality.json",
        "quality.md",
    ]


def test_suite_has_the_scenes_the_table_needs():
    names = [s.name for s in SUITE]
    assert len(names) >= 8 and len(set(names)) == len(names)
    for want in (
        "low_sun_ahead",
        "high_sun",
        "sun_behind",
        "wind_3",
        "wind_10",
        "wind_20",
        "steep_down",
        "from_1km",
        "hdri_sky",
        "calm",
    ):
        assert want in names


def test_a_failed_compare_leaves_nothing(tmp_path, monkeypatch):
    from seamirror.compare import metrics

    def broken(*a, **k):
        raise RuntimeError("flip broke")

    monkeypatch.setattr(metrics, "flip", broken)
    with pytest.raises(RuntimeError):
        run_compare(tmp_path / "cmp", 32, 18, 1, quiet=True, only=["calm"])
    assert list(tmp_path.iterdir()) == []


def test_compare_refuses_a_summary_it_did_not_write(tmp_path, capsys):
    # the folder rule (docs/guide/files.md): a quality.json compare has no record of writing
    # is the user's; nothing is rendered, nothing in the folder changes
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("keep")
    (other / "quality.json").write_text("{}")
    assert main(["compare", "-o", str(other), "--size", "32x18", "--spp", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "quality.json" in err and "in the way" in err
    assert sorted(p.name for p in other.iterdir()) == ["notes.txt", "quality.json"]


def test_compare_without_flip_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "flip_evaluator", None)  # import fails
    assert main(["compare", "-o", str(tmp_path / "c"), "--size", "32x18"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "pip install flip-evaluator" in err
    assert not (tmp_path / "c").exists()


def test_inverse_filmic_undoes_the_tone_curve():
    x = np.linspace(0.0, 6.0, 200)
    assert np.allclose(glitter.inverse_filmic(filmic(x)), x, rtol=1e-9, atol=1e-12)


def test_slope_moments_recover_a_known_cox_munk_sea():
    # glitter radiance of a Gaussian sea of total mss 0.04 (0.025 upwind, 0.015 across)
    scene = glitter.glitter_scene(Scene(), glitter.GlitterSetup(size=160))
    from seamirror.camera import pixel_rays
    from seamirror.polar.mapping import direction

    sun = direction(0.0, 60.0)
    d = pixel_rays(scene.camera)
    e = -d
    h = sun + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    zx, zy = -h[..., 0] / h[..., 2], -h[..., 1] / h[..., 2]
    su, sc = 0.025, 0.015
    p = np.exp(-(zx**2) / (2 * sc) - zy**2 / (2 * su)) / (2 * math.pi * math.sqrt(su * sc))
    radiance = fresnel(np.sum(h * sun, -1)) * p / (4 * e[..., 2] * h[..., 2] ** 4)
    radiance = np.where(d[..., 2] < 0, radiance, 0.0)
    m = glitter.SlopeMoments()
    m.add(scene.camera, sun, radiance)
    # the weights are p(zeta) d zeta / 4: a density that integrates to one over the view
    assert 4 * m.w == pytest.approx(1.0, abs=0.01)
    assert m.mss() == pytest.approx(su + sc, rel=0.03)  # the view clips the far tails a little
    # the fit undoes the clipping, along (here -y) and across the wind, even for a lobe twice
    # as wide as the view
    assert m.fitted_variances(np.array([0.0, -1.0])) == pytest.approx((su, sc), rel=1e-3)
    wide = glitter.SlopeMoments()
    p4 = np.exp(-(zx**2) / (8 * sc) - zy**2 / (8 * su))  # 4x the variances
    wide.add(scene.camera, sun, np.where(d[..., 2] < 0, radiance / p * p4, 0.0))
    assert wide.mss() < 0.7 * 4 * (su + sc)  # clipped
    assert wide.fitted_variances(np.array([0.0, -1.0])) == pytest.approx((4 * su, 4 * sc), rel=0.03)


@pytest.mark.slow
def test_reference_glitter_recovers_the_seas_mean_square_slope():
    setup = glitter.GlitterSetup(size=40, times=(0.0, 2.3))
    scene = Scene()
    scene.render.spp = 16
    r = glitter.measure([], scene, setup=setup)
    ref = r["pipelines"][0]
    assert ref["pipeline"] == "reference"
    assert ref["ratio"] == pytest.approx(1.0, abs=0.15)
