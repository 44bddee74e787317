"""``seamirror view`` for real, under Xvfb: a scripted session's screenshots equal ``seamirror
render`` of the state it dumps, the keys change what they say, and rebuilds never stall it."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from seamirror.cli import main
from seamirror.scene import Scene
from seamirror.viewer.app import live_pipelines

SIZE = (96, 54)


@pytest.fixture(scope="module")
def display():
    """A private X server (Debian's xvfb) on a free display number."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.skip("the Xvfb binary is absent (apt-get install xvfb); CI installs it")
    pytest.importorskip("moderngl_window")
    pytest.importorskip("glfw")
    read, write = os.pipe()
    proc = subprocess.Popen(
        [xvfb, "-displayfd", str(write), "-screen", "0", "640x480x24", "-nolisten", "tcp"],
        pass_fds=(write,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()  # written once the server accepts connections
    if not number:
        proc.kill()
        pytest.fail("Xvfb did not start")
    yield f":{number}"
    proc.terminate()
    proc.wait(timeout=10)


SCRIPT = """
0.0 key SPACE        # pause: the screenshots' time is then fixed
0.2 key F12          # 1: the starting view
0.3 key UP           # sun elevation +2, twice
0.35 key UP
0.4 key RIGHT        # sun azimuth +5
0.45 key +           # wind +1
0.5 settle
0.6 key F12          # 2: new sun and wind
0.7 drag 60 -20      # look right and up
0.8 press W          # fly forward
1.1 release W
1.15 scroll 2
1.2 press Q          # dive: the eye must stop above the waves
2.4 release Q
2.5 key F12          # 3: moved camera
2.6 key V            # first debug view
2.7 key F12          # 4
2.8 key P            # the next live pipeline (the same one while only classic exists)
2.85 settle
2.9 key F12          # 5
3.0 quit
"""


def _view(display, tmp_path, script: str, *extra: str) -> subprocess.CompletedProcess:
    (tmp_path / "s.txt").write_text(script)
    env = {**os.environ, "DISPLAY": display}
    env.pop("WAYLAND_DISPLAY", None)
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "seamirror",
            "view",
            "--size",
            f"{SIZE[0]}x{SIZE[1]}",
            "--script",
            "s.txt",
            "--state",
            "state.json",
            "--screenshots",
            ".",
            *extra,
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=180,
    )


def _render_like(shot: dict, out: Path) -> np.ndarray:
    cam = shot["camera"]
    args = [
        "render",
        "-o",
        str(out),
        "--size",
        "x".join(map(str, cam["size"])),
        "--time",
        repr(shot["time"]),
        "--eye",
        ",".join(map(repr, cam["eye"])),
        "--look-at",
        ",".join(map(repr, cam["look_at"])),
        "--fov",
        repr(cam["fov_deg"]),
        "--sun-azimuth",
        repr(shot["sun"]["azimuth_deg"]),
        "--sun-elevation",
        repr(shot["sun"]["elevation_deg"]),
        "--wind",
        repr(shot["wind"]),
        "--pipeline",
        shot["pipeline"],
        "--exposure",
        repr(shot["ev100"]),
    ]
    if shot["debug_view"]:
        args += ["--debug-view", shot["debug_view"]]
    assert main(args) == 0
    return np.asarray(Image.open(out), np.int16)


@pytest.mark.slow
def test_scripted_session_matches_render_and_keys_do_what_they_say(display, tmp_path):
    run = _view(display, tmp_path, SCRIPT)
    assert run.returncode == 0, run.stderr
    state = json.loads((tmp_path / "state.json").read_text())
    shots = state["screenshots"]
    assert len(shots) == 5
    d = Scene()
    first, changed, moved, debug, switched = shots
    # keys change what they say
    assert first["sun"] == {"azimuth_deg": d.sun.azimuth_deg, "elevation_deg": d.sun.elevation_deg}
    assert first["camera"]["eye"] == list(d.camera.eye)
    assert changed["sun"] == {
        "azimuth_deg": d.sun.azimuth_deg + 5,
        "elevation_deg": d.sun.elevation_deg + 4,
    }
    assert changed["wind"] == d.sea.wind_speed + 1
    assert moved["camera"]["fov_deg"] < d.camera.fov_deg  # scrolled in
    eye, look = np.array(moved["camera"]["eye"]), np.array(moved["camera"]["look_at"])
    assert eye[1] > 0.5  # flew north, the way the default camera looks
    assert 0.5 <= eye[2] < d.camera.eye[2]  # dived, but stopped above the crests
    assert np.degrees(np.arctan2(look[0] - eye[0], look[1] - eye[1])) > 5  # turned right
    assert debug["debug_view"] == "fresnel" and first["debug_view"] is None
    live = live_pipelines()
    start = live.index(d.render.pipeline)  # P: the next live pipeline
    assert switched["pipeline"] == live[(start + 1) % len(live)]
    assert len({s["time"] for s in shots}) == 1  # paused throughout
    # every screenshot is what `seamirror render` gives for the state it was taken in
    for n, shot in enumerate(shots, start=1):
        got = np.asarray(Image.open(tmp_path / shot["path"]), np.int16)
        want = _render_like(shot, tmp_path / f"render_{n}.png")
        assert got.shape == want.shape == (SIZE[1], SIZE[0], 3)
        assert np.abs(got - want).max() <= 2, f"screenshot {n} differs from render"
    assert np.abs(_img(tmp_path, first) - _img(tmp_path, changed)).max() > 10
    # the sun rebuild ran off the main thread: no frame waited for it
    rebuild = state["rebuilds"][0]  # the sun and wind (a pipeline switch may follow)
    longest = state["longest_frame_during_rebuild_ms"]
    print(
        f"rebuild {rebuild['seconds']:.2f} s over {rebuild['frames']} frames; longest frame "
        f"{longest:.0f} ms; median frame {state['frame_ms_median']:.1f} ms"
    )
    # frames kept coming while it ran (the structural fact; how long each took depends on the
    # machine's load, which a test must not assert)
    assert rebuild["frames"] > 1


def _img(tmp_path, shot) -> np.ndarray:
    return np.asarray(Image.open(tmp_path / shot["path"]), np.int16)


def test_without_a_display_view_says_so_in_one_line(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    run = subprocess.run(
        [sys.executable, "-m", "seamirror", "view"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1
    assert "no display" in run.stderr and "render" in run.stderr and "animate" in run.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_bad_script_is_refused_before_any_window(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("DISPLAY", ":0")  # never reached: the script is checked first
    pytest.importorskip("moderngl_window")
    bad = tmp_path / "bad.txt"
    bad.write_text("0.5 key NOPE\n")
    assert main(["view", "--script", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "unknown key 'NOPE'" in err and "line 1" in err


@pytest.mark.slow
def test_the_upload_path_shows_the_same_pixels(display, tmp_path):
    """Pipelines that do not declare ``blits`` get their bytes uploaded as a texture."""
    (tmp_path / "s.txt").write_text("0.0 key SPACE\n0.3 key F12\n0.4 quit\n")
    code = (
        "import sys; from seamirror.pipelines import classic; "
        "classic.ClassicPipeline.blits = False; from seamirror.cli import main; "
        f"sys.exit(main(['view', '--size', '{SIZE[0]}x{SIZE[1]}', '--script', 's.txt']))"
    )
    env = {**os.environ, "DISPLAY": display}
    run = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert run.returncode == 0, run.stderr
    # without --state, a script's state goes beside it
    (shot,) = json.loads((tmp_path / "s.state.json").read_text())["screenshots"]
    got = np.asarray(Image.open(tmp_path / shot["path"]), np.int16)
    assert np.abs(got - _render_like(shot, tmp_path / "render.png")).max() <= 2
