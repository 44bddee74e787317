"""Pipelines are plug-ins: a pipeline from another distribution, registered by entry point only,
appears in ``render --pipeline``, ``bench``, ``compare`` and the viewer's P cycle without any
seamirror file knowing it; a broken entry point is one line; declarations are checked.

The toy distribution (tests/toy_pipeline) is installed for real, by pip, into a temporary
folder that the subprocesses get on their path: this process's registry never sees it.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import seamirror
from seamirror.imagefile import read_float
from seamirror.inputs import build_inputs
from seamirror.pipelines import registry
from seamirror.pipelines.base import Option, Pipeline
from seamirror.scene import Camera, RenderSettings, Scene, Sky
from test_view import display  # noqa: F401 - the Xvfb fixture, shared

HERE = Path(__file__).resolve().parent
TOY = HERE / "toy_pipeline"
SMALL = ["--size", "32x18"]
BUILT_IN_LIVE = ["classic", "modern", "phong", "spheremap"]


def install(source: Path, target: Path) -> Path:
    """``pip install`` a distribution folder into ``target`` (no dependencies, offline)."""
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(target),
            str(source),
        ],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    )
    return target


def run(
    path: Path, *args: str, cwd: Path, code: str | None = None, **env: str
) -> subprocess.CompletedProcess:
    """``python -m seamirror ARGS`` (or ``python -c CODE``) with ``path`` on the import path,
    ahead of the seamirror under test."""
    pythonpath = [
        str(path),
        str(Path(seamirror.__file__).parents[1]),
        *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep)),
    ]
    environ = {**os.environ, **env, "PYTHONPATH": os.pathsep.join(pythonpath)}
    cmd = [sys.executable, "-c", code] if code else [sys.executable, "-m", "seamirror", *args]
    return subprocess.run(cmd, cwd=cwd, env=environ, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> Path:
    return install(TOY, tmp_path_factory.mktemp("toy_site"))


@pytest.mark.slow
def test_the_toy_renders_through_the_command_line(toy, tmp_path):
    help_text = " ".join(run(toy, "render", "--help", cwd=tmp_path).stdout.split())
    assert "toy: a flat sea of the sky's mean colour" in help_text  # its docstring's summary
    assert "toy: toyview" in help_text  # its debug view, offered with its name
    args = [*SMALL, "--sky", "preetham", "--exposure", "12"]
    r = run(toy, "render", "--pipeline", "toy", "-o", "toy.exr", *args, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    # hdr = True: the linear image is the polar map's mean radiance, every pixel
    scene = Scene(camera=Camera(width=32, height=18), sky=Sky(model="preetham", exposure=12.0))
    mean = build_inputs(scene.validate()).env.radiance[..., :3].reshape(-1, 3).mean(axis=0)
    exr, _, _ = read_float(tmp_path / "toy.exr")
    assert exr.shape[:2] == (18, 32)
    assert np.allclose(exr[..., :3], mean, rtol=1e-5)
    r = run(
        toy,
        "render",
        "--pipeline",
        "toy",
        "--debug-view",
        "toyview",
        "-o",
        "v.png",
        *args,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert np.all(np.asarray(Image.open(tmp_path / "v.png")) == 128)  # 0.5 x 255, rounded
    # its declared views are its own: another pipeline's is refused in one line
    r = run(
        toy,
        "render",
        "--pipeline",
        "toy",
        "--debug-view",
        "fresnel",
        "-o",
        "w.png",
        *args,
        cwd=tmp_path,
    )
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "toy pipeline's debug views are toyview, not 'fresnel'" in r.stderr
    assert not (tmp_path / "w.png").exists()
    # an 8-bit pipeline's EXR is refused before any work, naming the HDR ones the registry has
    r = run(toy, "render", "--pipeline", "phong", "-o", "p.exr", *args, cwd=tmp_path)
    assert r.returncode == 2 and not (tmp_path / "p.exr").exists()
    assert r.stderr == (
        "seamirror render: error: the phong pipeline is 8-bit: an .exr needs an "
        "HDR pipeline (modern, reference, toy), not 'p.exr'\n"
    )


@pytest.mark.slow
def test_the_toy_is_benched_and_cycled_by_the_viewer(toy, tmp_path):
    r = run(
        toy,
        "bench",
        "--json",
        "--frames",
        "2",
        "--frames-only",
        *SMALL,
        "-o",
        "b.json",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    assert [x["pipeline"] for x in report["results"]] == [*BUILT_IN_LIVE, "toy"]
    assert json.loads((tmp_path / "b.json").read_text()) == report  # --output: the same JSON
    code = "from seamirror.viewer.app import live_pipelines; print(*live_pipelines())"
    r = run(toy, cwd=tmp_path, code=code)
    assert r.stdout.split() == [*BUILT_IN_LIVE, "toy"], r.stderr


@pytest.mark.slow
def test_the_toy_joins_compares_table(toy, tmp_path):
    pytest.importorskip("flip_evaluator")
    code = textwrap.dedent("""
        from seamirror.compare.run import run_compare
        run_compare("cmp", 32, 18, 1, with_glitter=False, quiet=True, only=["calm"])
    """)
    r = run(toy, cwd=tmp_path, code=code)
    assert r.returncode == 0, r.stderr
    q = json.loads((tmp_path / "cmp" / "quality.json").read_text())
    (calm,) = q["scenes"]
    rows = {x["pipeline"]: x for x in calm["results"]}
    assert list(rows) == [*BUILT_IN_LIVE, "toy", "reference"] and q["reference"] == "reference"
    assert 0.0 < rows["toy"]["flip_mean"] <= 1.0  # a flat sea is not the reference
    assert (tmp_path / "cmp" / "calm" / "toy.png").is_file()
    header = next(
        line
        for line in (tmp_path / "cmp" / "quality.md").read_text().splitlines()
        if line.startswith("| scene |")
    )
    assert header == "| scene | classic | modern | phong | spheremap | toy | reference ms |"


@pytest.mark.slow
def test_the_viewers_p_key_reaches_the_toy(toy, display, tmp_path):  # noqa: F811
    (tmp_path / "s.txt").write_text("0.0 key SPACE\n0.2 key P\n0.3 settle\n0.4 key F12\n0.5 quit\n")
    r = run(
        toy,
        "view",
        *SMALL,
        "--pipeline",
        "spheremap",
        "--script",
        "s.txt",
        "--state",
        "state.json",
        "--screenshots",
        ".",
        cwd=tmp_path,
        DISPLAY=display,
    )
    assert r.returncode == 0, r.stderr
    state = json.loads((tmp_path / "state.json").read_text())
    (shot,) = state["screenshots"]
    assert shot["pipeline"] == "toy"  # spheremap is the last built-in: P goes on to the toy
    # the toy does not blit: its bytes went to the window through the upload path
    got = np.asarray(Image.open(tmp_path / shot["path"]))
    assert (got == got[0, 0]).all() and got[0, 0].any()


BROKEN = {
    "missing": "broken_plugins.nowhere:Pipeline",  # no such module
    "raising": "broken_plugins.raising:Thing",  # its import raises
    "notaclass": "broken_plugins:not_a_class",  # not a Pipeline subclass
    "badhdr": "broken_plugins.badhdr:BadHdr",  # hdr = True without draw_linear
    "classic": "broken_plugins:not_a_class",  # a built-in's name
}


@pytest.fixture(scope="module")
def broken(tmp_path_factory) -> Path:
    src = tmp_path_factory.mktemp("broken_src")
    shutil.copy(TOY / "build_toy.py", src)
    eps = "".join(f'{k} = "{v}"\n' for k, v in BROKEN.items())
    (src / "pyproject.toml").write_text(
        '[build-system]\nrequires = []\nbuild-backend = "build_toy"\nbackend-path = ["."]\n\n'
        '[project]\nname = "broken-plugins"\nversion = "0.1.0"\ndescription = "broken"\n\n'
        f'[project.entry-points."seamirror.pipelines"]\n{eps}\n'
        '[tool.build-toy]\npackage = "broken_plugins"\n'
    )
    pkg = src / "broken_plugins"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("not_a_class = 42\n")
    (pkg / "raising.py").write_text('raise RuntimeError("boom\\nand a second line")\n')
    (pkg / "badhdr.py").write_text(
        textwrap.dedent('''
        from seamirror.pipelines.base import Pipeline

        class BadHdr(Pipeline, name="badhdr"):
            """Declares HDR but cannot draw it."""
            hdr = True
            def __init__(self, ctx, inputs, prepared=None): pass
            def draw(self, camera, t, debug_view=None, **options): pass
            def release(self): pass
    ''')
    )
    return install(src, tmp_path_factory.mktemp("broken_site"))


@pytest.mark.slow
def test_a_broken_entry_point_is_one_line_and_left_out(broken, tmp_path):
    r = run(broken, "render", *SMALL, "--pipeline", "classic", "-o", "ok.png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "ok.png").is_file()
    assert "Traceback" not in r.stderr
    lines = r.stderr.splitlines()
    assert len(lines) == len(BROKEN), lines  # one line each, nothing else
    assert all(line.startswith("seamirror: warning: pipeline plug-in '") for line in lines)
    by_name = {line.split("'")[1]: line for line in lines}
    assert set(by_name) == set(BROKEN)
    assert "ModuleNotFoundError: No module named 'broken_plugins.nowhere'" in by_name["missing"]
    assert by_name["raising"].endswith("RuntimeError: boom")
    assert "not a seamirror Pipeline subclass named 'notaclass'" in by_name["notaclass"]
    assert "declares hdr = True and must define draw_linear" in by_name["badhdr"]
    assert "'classic' is a built-in pipeline" in by_name["classic"]
    # a scene that asks for it by name gets that line as its error, exit 2, nothing written
    (tmp_path / "s.toml").write_text('[render]\npipeline = "raising"\n')
    r = run(broken, "render", "--scene", "s.toml", *SMALL, "-o", "no.png", cwd=tmp_path)
    assert r.returncode == 2 and not (tmp_path / "no.png").exists()
    assert r.stderr.splitlines()[-1] == (
        "seamirror render: error: pipeline plug-in 'raising' "
        "(broken_plugins.raising:Thing) failed to load: "
        "RuntimeError: boom"
    )
    # and the library reports them too, without the command line
    code = (
        "from seamirror.pipelines import registry; "
        "print(sorted(registry.broken()), registry.names())"
    )
    r = run(broken, cwd=tmp_path, code=code, PYTHONWARNINGS="ignore")
    assert r.stdout.strip() == (
        f"{sorted(BROKEN)} ('classic', 'modern', 'reference', 'phong', 'spheremap')"
    )


def test_the_registry_reads_the_declared_flags():
    assert registry.names() == ("classic", "modern", "reference", "phong", "spheremap")
    assert registry.realtime() == ("classic", "modern", "phong", "spheremap")
    assert registry.compared() == registry.realtime()
    assert registry.ground_truth().name == "reference"
    assert [c.name for c in registry.pipelines() if c.hdr] == ["modern", "reference"]
    assert [c.name for c in registry.pipelines() if c.blits] == ["classic"]
    assert set(registry.options()) == {"merged", "samples", "spp", "sparkles"}
    assert registry.options()["spp"][1] == ("reference",)
    assert registry.options()["sparkles"][1] == ("modern",)
    assert registry.debug_views()[:5] == ("fresnel", "env", "etex", "normal", "bump")
    assert set(registry.debug_views()) == {
        "fresnel",
        "env",
        "etex",
        "normal",
        "bump",
        "sun",
        "variance",
        "foam",
    }


def _declare(name: str = "never", **attrs):
    body = {
        "__doc__": "A test declaration.",
        "__init__": lambda self, *a, **k: None,
        "draw": lambda self, *a, **k: None,
        "release": lambda self: None,
        **attrs,
    }
    return type("Decl", (Pipeline,), body, name=name)


@pytest.mark.parametrize(
    ("name", "attrs", "message"),
    [
        ("Bad Name", {}, "lower case letters"),
        ("classic", {}, "is taken by seamirror.pipelines.classic.ClassicPipeline"),
        ("never", {"__doc__": None}, "needs a docstring"),
        ("never", {"realtime": 1}, "realtime must be True or False"),
        ("never", {"debug_views": ["x"]}, "debug_views must be a tuple"),
        ("never", {"options": (Option("nope", "--nope", "?"),)}, "an Option of a RenderSettings"),
        ("never", {"prepare": lambda inputs: None}, "prepare must be a staticmethod"),
        ("never", {"hdr": True}, "must define draw_linear"),
        ("never", {"blits": True}, "must define framebuffer and draw_to_framebuffer"),
        ("never", {"release": Pipeline.release}, "must define release"),
    ],
)
def test_a_wrong_declaration_fails_when_the_class_is_defined(name, attrs, message):
    with pytest.raises(TypeError, match=message):
        _declare(name, **attrs)
    assert "never" not in registry.names() and "Bad Name" not in registry.names()


def test_scene_validation_asks_the_registry():
    from seamirror.errors import SeamirrorError

    bad = Scene(render=RenderSettings(pipeline="nope"))
    bad.validate()  # a scene is plain data: it knows no pipelines
    with pytest.raises(
        SeamirrorError,
        match="pipeline must be one of classic, modern, reference, phong, spheremap, not 'nope'",
    ):
        registry.validate(bad)
    with pytest.raises(SeamirrorError, match="debug view must be one of .*variance, foam, not 'x'"):
        registry.validate(Scene(render=RenderSettings(debug_view="x")))


SESSION = Scene(camera=Camera(width=24, height=14), sky=Sky(map_size=128))


def test_a_pipelines_own_options_rebuild_it(ctx, monkeypatch):
    from seamirror import Session

    scene = Scene(
        camera=SESSION.camera, sky=SESSION.sky, render=RenderSettings(pipeline="reference", spp=2)
    )
    with Session(scene, ctx) as s:
        traced = s.pipeline
        s.set_render(spp=3)  # declared by the reference: a new pipeline reads it
        assert s.pipeline is not traced and s.pipeline.spp == 3
        same = s.pipeline
        s.set_render(merged=False)  # classic's option: nothing of the reference's changes
        assert s.pipeline is same


def test_the_prepared_part_is_the_pipelines_own_and_used_once(ctx, monkeypatch):
    from seamirror import Session
    from seamirror.inputs import prepare_pipeline
    from seamirror.pipelines.classic import ClassicPipeline

    classic = Scene(
        camera=SESSION.camera, sky=SESSION.sky, render=RenderSettings(pipeline="classic")
    )
    done = prepare_pipeline(classic)
    env_rgba, water = done.prepared  # what ClassicPipeline.prepare returned, off the GL thread
    assert env_rgba.shape == (128, 128, 4) and len(water) == 3
    calls = []
    real = ClassicPipeline.prepare
    monkeypatch.setattr(
        ClassicPipeline, "prepare", staticmethod(lambda inputs: calls.append(1) or real(inputs))
    )
    with Session(SESSION, ctx) as s:
        s.set_scene(classic, done)
        assert calls == [] and s.pipeline.env_rgba is env_rgba  # not prepared again
        want = s.frame()
    with Session(classic, ctx) as fresh:
        assert calls == [1]  # a plain session prepares on its own
        assert np.array_equal(fresh.frame(), want)


def test_the_surface_a_pipeline_draws_is_declared(ctx):
    from seamirror import Session

    assert {c.name: c.surface for c in registry.pipelines()} == {
        "classic": "geometry",
        "modern": "mesh",
        "reference": "reference",
        "phong": "geometry",
        "spheremap": "geometry",
    }
    with pytest.raises(TypeError, match="surface must be one of"):
        _declare(surface="water")
    with Session(SESSION, ctx) as s:  # Session.surface_at answers for the pipeline's surface
        x, y = np.array([3.0]), np.array([7.0])
        want = s.surface_at(x, y, 0.5, surface="mesh").height
        assert np.array_equal(s.surface_at(x, y, 0.5).height, want)
        s.set_pipeline("classic")
        assert np.array_equal(
            s.surface_at(x, y, 0.5).height, s.surface_at(x, y, 0.5, surface="geometry").height
        )
        assert not np.array_equal(s.surface_at(x, y, 0.5).height, want)
