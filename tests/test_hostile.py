"""A hostile or careless user (issue 19): nothing the user owns is ever lost, and nothing on disk
can break the tool. One reproducer per finding, numbered as in the issue:

1. folder outputs never replace what seamirror did not write (the folder rule)
2. a bad cache file is set aside and rebuilt; 3. a symlink in the cache folder is never followed
4. Ctrl-C is exit 130 and one line; 5. files that never end or never arrive
6. compare --reuse-reference checks the folder; 7. limits said up front
8. the API's life cycle; 9. webm bytes; 10. residue; 11. GL objects released
"""

from __future__ import annotations

import io
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

import seamirror
from globjects import live_gl_objects
from seamirror import cache, output, progress, reading
from seamirror.cli import main
from seamirror.errors import SeamirrorError
from seamirror.output import MANIFEST, TMP_PREFIX, OwnedFolder, owned_folder, write_png

SMALL = ["--size", "32x18", "--grid", "8x6"]


def _one_line(err: str) -> None:
    assert err.count("\n") == 1 and err.startswith("seamirror"), err


def _small_scene(tmp_path: Path) -> Path:
    scene = tmp_path / "small.toml"
    scene.write_text("[sky]\nmap_size = 64\n")
    return scene


def _leftovers(folder: Path) -> list[str]:
    return [n for n in os.listdir(folder) if n.startswith(TMP_PREFIX)]


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


# ---- 1. the folder rule ---------------------------------------------------------------------
def test_1_waves_keep_a_users_file_that_matches_its_names(tmp_path, capsys):
    out = tmp_path / "w"
    out.mkdir()
    (out / "height_backup.exr").write_bytes(b"the user's")
    args = ["waves", "-o", str(out), "--size", "16", "--tile", "8", "--quiet"]
    assert main([*args, "--frames", "2"]) == 0
    assert main([*args, "--frames", "1"]) == 0  # the second run drops its own frame 1
    assert (out / "height_backup.exr").read_bytes() == b"the user's"
    assert sorted(os.listdir(out)) == [
        MANIFEST,
        "height_0000.exr",
        "height_backup.exr",
        "slope_0000.exr",
        "waves.json",
    ]
    capsys.readouterr()


def test_1_a_users_file_under_a_written_name_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "w"
    out.mkdir()
    (out / "waves.json").write_text("my notes")
    assert main(["waves", "-o", str(out), "--size", "16", "--quiet"]) == 2
    _one_line(capsys.readouterr().err)
    assert os.listdir(out) == ["waves.json"] and (out / "waves.json").read_text() == "my notes"


def test_1_10_passes_refuse_a_folder_where_a_pass_goes(tmp_path, capsys):
    out = tmp_path / "p"
    (out / "1_fresnel.png").mkdir(parents=True)
    (out / "1_fresnel.png" / "precious.txt").write_text("mine")
    assert main(["passes", "-o", str(out), *SMALL, "--scene", str(_small_scene(tmp_path))]) == 2
    err = capsys.readouterr().err
    _one_line(err)
    assert "1_fresnel.png" in err
    assert (out / "1_fresnel.png" / "precious.txt").read_text() == "mine"
    assert os.listdir(out) == ["1_fresnel.png"]


def test_1_a_symlink_inside_the_folder_is_never_followed(tmp_path, capsys):
    victim = tmp_path / "victim.png"
    victim.write_bytes(b"elsewhere")
    out = tmp_path / "p"
    out.mkdir()
    (out / "8_final.png").symlink_to(victim)
    assert main(["passes", "-o", str(out), *SMALL, "--scene", str(_small_scene(tmp_path))]) == 2
    assert "symbolic link" in capsys.readouterr().err
    assert victim.read_bytes() == b"elsewhere" and (out / "8_final.png").is_symlink()


def test_1_a_symlinked_subfolder_is_not_written_through(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    out = tmp_path / "c"
    out.mkdir()
    (out / "calm").symlink_to(elsewhere)
    with pytest.raises(SeamirrorError, match="symbolic link"):
        with owned_folder(out, "compare") as stage:
            (stage / "calm").mkdir()
            (stage / "calm" / "reference.png").write_bytes(b"x")
    assert os.listdir(elsewhere) == [] and not _leftovers(out)


def test_1_a_second_run_replaces_its_own_files_and_keeps_the_rest(tmp_path, capsys):
    out = tmp_path / "p"
    scene = str(_small_scene(tmp_path))
    assert main(["passes", "-o", str(out), *SMALL, "--scene", scene]) == 0
    (out / "notes.txt").write_text("thesis")
    (out / "sub").mkdir()
    first = (out / "8_final.png").read_bytes()
    assert (
        main(["passes", "-o", str(out), "--size", "48x27", "--grid", "8x6", "--scene", scene]) == 0
    )
    assert (out / "8_final.png").read_bytes() != first
    assert (out / "notes.txt").read_text() == "thesis" and (out / "sub").is_dir()
    record = json.loads((out / MANIFEST).read_text())
    assert "notes.txt" not in record["files"] and "8_final.png" in record["files"]
    assert not _leftovers(out) and not _leftovers(tmp_path)
    capsys.readouterr()


def test_1_compare_refuses_a_quality_json_it_did_not_write(tmp_path, capsys):
    pytest.importorskip("flip_evaluator")
    out = tmp_path / "c"
    out.mkdir()
    (out / "quality.json").write_text("{}")
    (out / "thesis.tex").write_text("years of work")
    assert main(["compare", "-o", str(out), "--size", "32x18", "--spp", "1"]) == 2
    _one_line(capsys.readouterr().err)
    assert sorted(os.listdir(out)) == ["quality.json", "thesis.tex"]
    assert (out / "thesis.tex").read_text() == "years of work"


def test_1_a_symlinked_target_stays_a_link_and_new_folders_get_the_umask(tmp_path):
    real = tmp_path / "real"
    link = tmp_path / "link"
    old = os.umask(0o022)
    try:
        with owned_folder(real, "compare") as stage:
            (stage / "calm").mkdir()
            write_png(stage / "calm" / "reference.png", np.zeros((2, 2, 3), np.uint8))
        link.symlink_to(real)
        with owned_folder(link, "compare") as stage:
            (stage / "calm").mkdir()
            write_png(stage / "calm" / "reference.png", np.ones((2, 2, 3), np.uint8))
            (stage / "deep" / "er").mkdir(parents=True)
            (stage / "deep" / "er" / "x.txt").write_text("x")
    finally:
        os.umask(old)
    assert link.is_symlink() and sorted(os.listdir(tmp_path)) == ["link", "real"]
    for folder in (real, real / "calm", real / "deep", real / "deep" / "er"):
        assert folder.stat().st_mode & 0o777 == 0o755, folder
    assert (real / "calm" / "reference.png").stat().st_mode & 0o777 == 0o644
    assert not _leftovers(real)


def test_1_a_killed_runs_stage_is_removed_by_the_next_run_of_any_command(tmp_path, capsys):
    out = tmp_path / "c"
    out.mkdir()
    dead = _dead_pid()
    stage_in = out / f"{TMP_PREFIX}{dead}-stage.abcdefgh"
    stage_beside = tmp_path / f"{TMP_PREFIX}{dead}-c.abcdefgh"
    for stage in (stage_in, stage_beside):
        (stage / "calm").mkdir(parents=True)
        (stage / "calm" / "reference.png").write_bytes(b"half")
    assert main(["waves", "-o", str(out), "--size", "16", "--quiet"]) == 0
    assert not stage_in.exists() and not stage_beside.exists()
    capsys.readouterr()


def test_1_a_reused_pid_does_not_keep_a_dead_runs_temporary(tmp_path):
    # a name recording our parent's pid with another start time: that run is gone
    start = output._start_time(os.getppid())
    if start is None:
        pytest.skip("no /proc start times here")
    stale = tmp_path / f"{TMP_PREFIX}{os.getppid()}.{start + 1}-x.png"
    live = tmp_path / f"{TMP_PREFIX}{os.getppid()}.{start}-y.png"
    stale.write_bytes(b"")
    live.write_bytes(b"")
    assert output.clean_stale(tmp_path) == [stale]
    assert live.exists()


# ---- 2, 3. the cache --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def tables():
    from seamirror.sky.atmosphere import atmosphere

    atm = atmosphere(3.0)
    return atm._cache_specs(), {"depth": atm.depth_lut, "ms": atm.ms_lut}


def _npz(**arrays) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return buf.getvalue()


def _huge_header(good: bytes) -> bytes:
    """The good file with the depth member's header declaring a 224 GiB array."""
    src = zipfile.ZipFile(io.BytesIO(good))
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as dst:
        for name in src.namelist():
            data = src.read(name)
            if name == "depth.npy":
                head = io.BytesIO()
                np.lib.format.write_array_header_1_0(
                    head, {"descr": "<f8", "fortran_order": False, "shape": (1 << 35,)}
                )
                data = head.getvalue() + b"\0" * 64
            dst.writestr(name, data)
    return buf.getvalue()


def _zip_bomb(arrays) -> bytes:
    """A small compressed file whose depth member inflates to 128 MiB."""
    buf = io.BytesIO()
    np.savez_compressed(buf, depth=np.zeros(1 << 24), ms=arrays["ms"])  # ~0.1 MB on disk
    return buf.getvalue()


def _bad_files(specs, arrays) -> dict[str, bytes]:
    good = _npz(**arrays)
    crc = bytearray(good)
    crc[200] ^= 0xFF  # inside the first member's data: the CRC no longer matches
    negative = dict(arrays, depth=-np.abs(arrays["depth"]) - 1)
    return {
        "empty": b"",
        "truncated": good[: len(good) // 2],
        "crc": bytes(crc),
        "not a zip": b"PK but not really" * 10,
        "pickled object": _npz(depth=np.array([{"a": 1}], dtype=object), ms=arrays["ms"]),
        "float32": _npz(depth=arrays["depth"].astype(np.float32), ms=arrays["ms"]),
        "wrong shape": _npz(depth=arrays["depth"][:-1], ms=arrays["ms"]),
        "extra member": _npz(**arrays, evil=np.zeros(3)),
        "224 GiB header": _huge_header(good),
        "zip bomb": _zip_bomb(arrays),
        "negative depths": _npz(**negative),
        "nan": _npz(depth=arrays["depth"] * np.nan, ms=arrays["ms"]),
    }


@pytest.fixture(scope="module")
def bad_files(tables):
    return _bad_files(*tables)


@pytest.mark.parametrize(
    ("kind", "reason"),
    [
        ("empty", "not a whole table file"),
        ("truncated", "not a whole table file"),
        ("crc", "not a whole table file"),
        ("not a zip", "not a whole table file"),
        ("pickled object", "object"),
        ("float32", "float32"),
        ("wrong shape", "shape"),
        ("extra member", "members"),
        ("224 GiB header", "shape"),
        ("zip bomb", "declares"),
        ("negative depths", "outside"),
        ("nan", "non-finite"),
    ],
)
def test_2_a_bad_cache_file_is_set_aside_with_one_line(
    tmp_path, capsys, tables, bad_files, kind, reason
):
    specs, arrays = tables
    path = tmp_path / "atmosphere-v2-x.npz"
    path.write_bytes(bad_files[kind])
    assert cache.load_arrays(path, specs) is None
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unusable" in err and reason in err, err
    assert not path.exists() and (tmp_path / (path.name + ".bad")).exists()
    assert cache.save_arrays(path, arrays)  # rebuilt in its place
    got = cache.load_arrays(path, specs)
    assert got is not None and np.array_equal(got["depth"], arrays["depth"])


def test_2_a_good_cache_file_round_trips_without_a_word(tmp_path, capsys, tables):
    specs, arrays = tables
    path = tmp_path / "t.npz"
    assert cache.save_arrays(path, arrays)
    got = cache.load_arrays(path, specs)
    assert got is not None and all(np.array_equal(got[k], arrays[k]) for k in arrays)
    assert capsys.readouterr().err == "" and os.listdir(tmp_path) == ["t.npz"]


def test_2_a_damaged_cache_does_not_break_a_render(tmp_path):
    """The whole chain: a zero-length cache entry, a render, a good entry again."""
    from seamirror.sky.atmosphere import CACHE_VERSION, Atmosphere

    folder = tmp_path / "cache"
    folder.mkdir()
    entry = folder / f"atmosphere-v{CACHE_VERSION}-{Atmosphere(2.5).key()}.npz"
    entry.write_bytes(b"")
    env = dict(os.environ, SEAMIRROR_CACHE_DIR=str(folder))
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "seamirror",
            "render",
            *SMALL,
            "--turbidity",
            "2.5",
            "-o",
            str(tmp_path / "x.png"),
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    assert run.stderr.count("\n") == 1 and "unusable" in run.stderr, run.stderr
    assert entry.stat().st_size > 100000 and (folder / (entry.name + ".bad")).exists()
    assert (tmp_path / "x.png").exists()


def test_2_a_full_disk_skips_the_cache_with_one_line_and_no_partial_file(
    tmp_path, capsys, monkeypatch, tables
):
    import errno

    def full(fh, **arrays):
        fh.write(b"partial")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(cache.np, "savez", full)
    assert not cache.save_arrays(tmp_path / "t.npz", tables[1])
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "No space left" in err
    assert os.listdir(tmp_path) == []


def test_2_a_file_where_the_cache_folder_should_be_is_one_line(tmp_path, capsys, tables):
    (tmp_path / "cache").write_text("not a folder")
    assert not cache.save_arrays(tmp_path / "cache" / "t.npz", tables[1])
    assert capsys.readouterr().err.count("\n") == 1


def test_3_a_planted_symlink_is_never_written_through(tmp_path, capsys, tables):
    specs, arrays = tables
    victim = tmp_path / "victim"
    victim.write_bytes(b"the attacker's target")
    shared = tmp_path / "shared"
    shared.mkdir()
    entry = shared / "t.npz"
    entry.symlink_to(victim)  # the entry itself a link
    # and links at every name the old predictable rule would have used
    for pid in range(os.getpid() - 2, os.getpid() + 3):
        (shared / f".t.npz.{pid}.tmp").symlink_to(victim)
    assert cache.load_arrays(entry, specs) is None  # a link is not read as a table
    assert cache.save_arrays(entry, arrays)
    assert victim.read_bytes() == b"the attacker's target"
    assert entry.is_file() and not entry.is_symlink()
    assert cache.load_arrays(entry, specs) is not None
    capsys.readouterr()


def test_3_cache_temporaries_are_unpredictable(tmp_path, monkeypatch, tables):
    names = []
    real = cache.os.replace

    def spy(src, dst):
        names.append(Path(src).name)
        return real(src, dst)

    monkeypatch.setattr(cache.os, "replace", spy)
    for _ in range(2):
        cache.save_arrays(tmp_path / "t.npz", tables[1])
    assert len(set(names)) == 2 and all(n.startswith(TMP_PREFIX) for n in names)


# ---- 4. Ctrl-C ---------------------------------------------------------------------------
def _interrupt_when(argv: list[str], ready, cwd: Path) -> subprocess.CompletedProcess:
    proc = subprocess.Popen(
        [sys.executable, "-m", "seamirror", *argv],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 300
    while not ready():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    return subprocess.CompletedProcess(argv, proc.returncode, out, err)


def test_4_ctrl_c_in_waves_is_exit_130_and_one_line(tmp_path):
    run = _interrupt_when(
        ["waves", "-o", "w", "--size", "512", "--frames", "2000"],
        lambda: bool(_leftovers(tmp_path)),
        tmp_path,
    )
    assert run.returncode == 130, run.stderr
    # the long run's announcement (progress.LONG_WORK_S), then the one line
    assert run.stderr.splitlines()[-1] == "seamirror waves: interrupted; nothing was written"
    assert "Traceback" not in run.stderr and run.stderr.count("\n") <= 2, run.stderr
    assert os.listdir(tmp_path) == []


def test_4_ctrl_c_in_render_is_exit_130_and_one_line(tmp_path):
    # a reference render of hours: Ctrl-C once it announces itself (progress.LONG_WORK_S), or
    # after 20 s of work on a machine fast enough not to announce it
    err_file = tmp_path / "err"
    with open(err_file, "w") as err:
        proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "seamirror",
                "render",
                "--pipeline",
                "reference",
                "--spp",
                "65536",
                "--size",
                "160x90",
                "-o",
                "x.png",
            ],
            cwd=tmp_path,
            stderr=err,
            text=True,
        )
    try:
        deadline = time.monotonic() + 20
        while "will take about" not in err_file.read_text() and time.monotonic() < deadline:
            assert proc.poll() is None, err_file.read_text()
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=120) == 130
    finally:  # a failed (or interrupted) test leaves no render of hours behind
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    text = err_file.read_text()
    assert text.splitlines()[-1] == "seamirror render: interrupted; nothing was written", text
    assert "Traceback" not in text and text.count("\n") <= 2, text
    assert os.listdir(tmp_path) == ["err"]


# ---- 5. files that never end or never arrive -------------------------------------------------
@pytest.fixture
def fifo(tmp_path):
    path = tmp_path / "fifo"
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("reader", ["path", "script", "scene"])
@pytest.mark.parametrize("source", ["/dev/zero", "fifo"])
def test_5_devices_and_fifos_are_refused_without_reading(reader, source, fifo):
    from seamirror.animate.path import load_path
    from seamirror.viewer.script import load_script

    load = {"path": load_path, "script": load_script, "scene": seamirror.load_scene}[reader]
    name = str(fifo) if source == "fifo" else source
    result: list = []
    worker = threading.Thread(target=lambda: result.append(_error_of(load, name)), daemon=True)
    worker.start()
    worker.join(60)
    assert not worker.is_alive(), "the read blocked"
    assert "not a regular file" in result[0]


def _error_of(fn, *args) -> str:
    try:
        fn(*args)
    except SeamirrorError as exc:
        return str(exc)
    return "no error"


def test_5_cli_path_from_a_fifo_is_one_line(tmp_path, fifo):
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "seamirror",
            "animate",
            *SMALL,
            "--duration",
            "1",
            "--path",
            str(fifo),
            "-o",
            str(tmp_path / "x.mp4"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert "not a regular file" in run.stderr


def _path_file(tmp_path, text: str) -> Path:
    p = tmp_path / "path.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a = " + "[" * 3000 + "1" + "]" * 3000 + "\n", "more than 32 levels"),
        (
            "[[key]]\nt = 0\neye = [1e308, 0, 5]\n[[key]]\nt = 1\neye = [-1e308, 0, 5]\n",
            "magnitude at most",
        ),
        ("[[key]]\nt = 0\nfov = 40\n[[key]]\nt = 5e-324\nfov = 50\n", "apart"),
        (
            '[timelapse]\nstart = "0001-01-01T00:00:00+01:00"\nend = "0001-01-02T00:00:00Z"\n',
            "outside the years",
        ),
        (
            '[timelapse]\nstart = "9999-12-30T00:00:00Z"\nend = "9999-12-31T23:59:59-01:00"\n',
            "outside the years",
        ),
    ],
)
def test_5_hostile_path_files_are_one_line_without_warnings(tmp_path, text, message):
    from seamirror.animate.path import load_path

    with np.errstate(all="raise"):
        with pytest.raises(SeamirrorError, match=message):
            load_path(_path_file(tmp_path, text))


def test_5_a_huge_file_is_refused_before_it_is_read(tmp_path):
    big = tmp_path / "big.toml"
    with open(big, "wb") as fh:
        fh.truncate(1 << 40)  # sparse: a terabyte that costs nothing
    with pytest.raises(SeamirrorError, match="more than"):
        reading.read_text(big, "path file")


# ---- 6. compare --reuse-reference ---------------------------------------------------------------
def _compare_folder(tmp_path: Path, quality, image: np.ndarray | None = None) -> Path:
    out = tmp_path / "c"
    with owned_folder(out, "compare") as stage:
        text = quality if isinstance(quality, str) else json.dumps(quality)
        (stage / "quality.json").write_text(text)
        (stage / "calm").mkdir()
        img = np.full((18, 32, 3), 90, np.uint8) if image is None else image
        write_png(stage / "calm" / "reference.png", img)
        write_png(stage / "calm" / "reference_sun.png", img)
    return out


GOOD = {
    "size": "32x18",
    "spp": 4,
    "reference": "reference",
    "scenes": [{"name": "calm", "results": [{"pipeline": "reference", "ms": 12.5}]}],
}


def _previous(out):
    from seamirror.compare.run import _previous

    return _previous(out, 32, 18, 4, ["calm"])


def test_6_a_folder_compare_wrote_is_accepted(tmp_path):
    assert _previous(_compare_folder(tmp_path, GOOD))["ms"] == {"calm": 12.5}


@pytest.mark.parametrize(
    ("quality", "message"),
    [
        ("not json {", "not valid JSON"),
        ([1, 2], "not a compare summary"),
        ({"size": "32x18", "spp": 4}, "not a compare summary"),
        (dict(GOOD, scenes=[{"name": "calm", "results": []}]), "no reference time"),
        (
            dict(
                GOOD, scenes=[{"name": "calm", "results": [{"pipeline": "reference", "ms": "12"}]}]
            ),
            "no reference time",
        ),
        (dict(GOOD, glitter=[1]), "glitter"),
    ],
)
def test_6_a_bad_quality_json_is_one_line(tmp_path, quality, message):
    with pytest.raises(SeamirrorError, match=message):
        _previous(_compare_folder(tmp_path, quality))


def test_6_a_reference_image_swapped_after_the_run_is_refused(tmp_path):
    out = _compare_folder(tmp_path, GOOD)
    write_png(out / "calm" / "reference.png", np.zeros((18, 32, 3), np.uint8))  # black, same size
    with pytest.raises(SeamirrorError, match="SHA-256"):
        _previous(out)


def test_6_a_quality_json_without_a_record_is_refused(tmp_path):
    out = _compare_folder(tmp_path, GOOD)
    (out / MANIFEST).unlink()
    with pytest.raises(SeamirrorError, match="no record"):
        _previous(out)


def test_6_reference_images_of_the_wrong_size_or_a_bomb_are_one_line(tmp_path):
    from seamirror.compare.run import read_png

    out = _compare_folder(tmp_path, GOOD, np.zeros((4, 4, 3), np.uint8))
    with pytest.raises(SeamirrorError, match="not a PNG of 32x18"):
        read_png(out / "calm" / "reference.png", (32, 18))
    from test_bad_input import _png_header_only

    bomb = _png_header_only(tmp_path / "bomb.png", 16384, 16384)
    with pytest.raises(SeamirrorError):
        read_png(bomb, (32, 18))


# ---- 7. limits ------------------------------------------------------------------------------
def test_7_a_size_the_gl_cannot_hold_is_one_line_before_the_maps(ctx, capsys, tmp_path):
    if "llvmpipe" not in str(ctx.info.get("GL_RENDERER")):
        pytest.skip("the 1 GiB buffer limit is llvmpipe's")
    start = time.process_time()
    assert main(["render", "--size", "16384x16384", "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    _one_line(err)
    assert "1 GiB" in err and "fits" in err
    assert time.process_time() - start < 30  # refused before the maps: not a timing test
    assert os.listdir(tmp_path) == []


def test_7_the_gl_edge_is_queried(ctx, monkeypatch):
    from seamirror.gl import limits

    monkeypatch.setattr(limits, "max_edge", lambda c: 512)
    scene = seamirror.Scene()
    scene.camera.width, scene.camera.height = 1024, 18
    with pytest.raises(SeamirrorError, match="largest image edge 512"):
        seamirror.Session(scene)


def test_7_envmap_beyond_the_memory_is_refused_up_front(tmp_path, capsys, monkeypatch):
    from seamirror import budget

    monkeypatch.setattr(budget, "available_memory", lambda: 4 << 30)
    assert main(["envmap", "--size", "8192", "-o", str(tmp_path / "m.exr")]) == 2
    err = capsys.readouterr().err
    _one_line(err)
    assert "GiB of memory" in err and os.listdir(tmp_path) == []


def test_7_bench_frames_are_bounded(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["bench", "--frames", "100000000"])
    assert exc.value.code == 2 and "at most 10000" in capsys.readouterr().err


def test_7_long_work_is_announced_after_its_first_step(monkeypatch):
    clock = iter([0.0, 0.5, 0.6])
    monkeypatch.setattr(progress.time, "perf_counter", lambda: next(clock))
    stream = io.StringIO()
    bar = progress.Progress(65536, "samples", "reference", stream=stream)
    bar.advance()
    bar.advance()
    assert stream.getvalue().count("\n") == 1
    assert "65536 samples will take about 9.1 h" in stream.getvalue()


def test_7_a_legal_240_byte_name_is_written(tmp_path, capsys):
    name = "a" * 236 + ".png"
    assert (
        main(["render", *SMALL, "--scene", str(_small_scene(tmp_path)), "-o", str(tmp_path / name)])
        == 0
    )
    assert (tmp_path / name).is_file() and not _leftovers(tmp_path)
    assert len(output.temporary_prefix("b" * 300, 255, 4)) + 8 + 4 <= 255
    capsys.readouterr()


# ---- 8. the API's life cycle --------------------------------------------------------------------
def _tiny() -> seamirror.Scene:
    scene = seamirror.Scene()
    scene.camera.width, scene.camera.height = 32, 18
    scene.render.grid = (8, 6)
    scene.sky.map_size = 64
    return scene


def test_8_a_closed_session_says_so_and_closes_twice(ctx):
    session = seamirror.Session(_tiny())
    session.frame()
    session.close()
    session.close()  # nothing
    with pytest.raises(SeamirrorError, match="closed"):
        session.frame()
    with pytest.raises(SeamirrorError, match="closed"):
        session.move_camera(fov_deg=30)


def test_8_render_in_a_worker_thread_gives_the_same_pixels(ctx):
    want = seamirror.render(_tiny())
    got: list = []
    worker = threading.Thread(target=lambda: got.append(seamirror.render(_tiny())))
    worker.start()
    worker.join(300)
    assert got and np.array_equal(got[0], want)


def test_8_a_session_used_from_another_thread_is_one_line(ctx):
    with seamirror.Session(_tiny()) as session:
        got: list = []
        worker = threading.Thread(target=lambda: got.append(_error_of(session.frame)))
        worker.start()
        worker.join(60)
        assert "another thread" in got[0]


def _render_in_child(_):
    try:
        seamirror.render(_tiny())
    except SeamirrorError as exc:
        return str(exc)
    return "rendered"


def test_8_a_forked_child_is_refused_not_hung(ctx):
    seamirror.render(_tiny())  # the parent has used GL
    with multiprocessing.get_context("fork").Pool(1) as pool:
        answer = pool.map_async(_render_in_child, [0]).get(timeout=60)
    assert "forked" in answer[0] and "spawn" in answer[0]


# ---- 9. webm ---------------------------------------------------------------------------------
def test_9_webm_is_the_same_bytes_twice(tmp_path, capsys):
    pytest.importorskip("imageio_ffmpeg")
    scene = _small_scene(tmp_path)
    clips = []
    for name in ("a.webm", "b.webm"):
        assert (
            main(
                [
                    "animate",
                    "--scene",
                    str(scene),
                    "--size",
                    "64x36",
                    "--grid",
                    "8x6",
                    "--duration",
                    "0.3",
                    "--fps",
                    "10",
                    "--quiet",
                    "-o",
                    str(tmp_path / name),
                ]
            )
            == 0
        )
        clips.append((tmp_path / name).read_bytes())
    assert clips[0] == clips[1]
    capsys.readouterr()


# ---- 10. residue -----------------------------------------------------------------------------
def test_10_an_env_symlink_loop_is_one_line(tmp_path, capsys):
    (tmp_path / "a.exr").symlink_to(tmp_path / "b.exr")
    (tmp_path / "b.exr").symlink_to(tmp_path / "a.exr")
    assert (
        main(
            [
                "envmap",
                "--size",
                "16",
                "--from",
                str(tmp_path / "a.exr"),
                "-o",
                str(tmp_path / "m.exr"),
            ]
        )
        == 2
    )
    _one_line(capsys.readouterr().err)


def test_10_a_panorama_of_3e38_is_one_line(tmp_path, capsys):
    from seamirror.output import write_exr

    pano = np.full((8, 16, 3), 3e38, np.float32)
    write_exr(tmp_path / "p.exr", pano, channels=("R", "G", "B"))
    assert (
        main(
            [
                "envmap",
                "--size",
                "16",
                "--from",
                str(tmp_path / "p.exr"),
                "-o",
                str(tmp_path / "m.exr"),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    _one_line(err)
    assert "3e+38" in err and not (tmp_path / "m.exr").exists()


# ---- 11. every GL object released ----------------------------------------------------------------


@pytest.mark.parametrize("pipeline", ["modern", "classic", "phong", "spheremap", "reference"])
def test_11_every_pipeline_releases_every_gl_object(ctx, created, pipeline):
    made = created
    scene = _tiny()
    scene.render.pipeline, scene.render.spp = pipeline, 1
    for _ in range(3):
        with seamirror.Session(scene) as session:
            session.frame(0.5)
            session.move_camera(fov_deg=40)
            session.frame(1.0)
    live = [type(o).__name__ for o in live_gl_objects(made)]
    assert len(made) >= 3 and live == []


def test_11_close_gives_the_freed_heap_back(ctx, monkeypatch):
    from seamirror.gl import context

    calls = []
    monkeypatch.setattr(context, "return_freed_memory", lambda: calls.append(1))
    with seamirror.Session(_tiny()) as session:
        session.frame()
    assert calls == [1]


# ---- the reader's and the folder's own rules ------------------------------------------
def test_nesting_is_counted_outside_strings_and_comments():
    assert reading.nesting_depth('a = "[[[[" # {{{{\nb = [[1], {c = 2}]\n') == 2
    assert reading.nesting_depth("a = '''[[[\n[[['''\n") == 0


def test_an_owned_folder_refuses_a_manifest_of_its_own(tmp_path):
    with pytest.raises(SeamirrorError, match="may not write"):
        with owned_folder(tmp_path / "x") as stage:
            (stage / MANIFEST).write_text("{}")
    assert not (tmp_path / "x").exists() and not _leftovers(tmp_path)


def test_a_failed_run_into_an_existing_folder_changes_nothing(tmp_path):
    out = tmp_path / "x"
    with owned_folder(out) as stage:
        (stage / "a.txt").write_text("1")
    before = {n: (out / n).read_bytes() for n in os.listdir(out)}
    owned = OwnedFolder(out, "x", ["a.txt"])
    (owned.stage / "a.txt").write_text("2")
    owned.discard()
    assert {n: (out / n).read_bytes() for n in os.listdir(out)} == before
