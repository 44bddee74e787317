"""The same dataset, byte for byte, from one process, a spawn pool of 1 or 2 workers, a real
local Ray cluster, and a run interrupted by Ctrl-C and resumed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from datasets import TINY, InlineEngine
from seamirror.dataset.config import parse_config
from seamirror.dataset.engine_local import LocalEngine, thread_plan
from seamirror.dataset.run import plan
from seamirror.dataset.run import run as run_plan
from seamirror.dataset.sample import Options
from seamirror.dataset.shards import open_store

MAPS = ("mask", "glint", "distance")


def _make(out: Path, engine, count=6, shard_size=2, ticks=None) -> dict[str, bytes]:
    config = parse_config(TINY, "tiny")
    p = plan(
        open_store(str(out)), config, Options(seed=11, maps=MAPS), count, "webdataset", shard_size
    )
    run_plan(p, engine, on_sample=None if ticks is None else ticks.append)
    return {f.name: f.read_bytes() for f in sorted(out.iterdir())}


@pytest.fixture(scope="module")
def reference(tmp_path_factory, _gl_context) -> dict[str, bytes]:
    return _make(tmp_path_factory.mktemp("ref") / "ds", InlineEngine())


def test_thread_plan_fills_the_cores_without_oversubscribing():
    assert thread_plan(None, 2) == (2, 1)
    assert thread_plan(1, 2) == (1, 2)
    assert thread_plan(4, 16) == (4, 4)
    assert thread_plan(3, 2) == (3, 1)


def test_one_and_two_spawned_workers_write_identical_bytes(tmp_path, reference):
    ticks: list[int] = []
    one = _make(tmp_path / "one", LocalEngine(1))
    two_engine = LocalEngine(2)
    two = _make(tmp_path / "two", two_engine, ticks=ticks)
    assert sum(ticks) == 6  # the progress bar hears of every sample once
    assert len(two_engine.sample_log) == 6 and len({w for _, w in two_engine.sample_log}) == 2
    assert set(one) == {"manifest.json", "shard-000000.tar", "shard-000001.tar", "shard-000002.tar"}
    assert one == reference  # the in-process renderer (other LP_NUM_THREADS) too
    assert two == reference


@pytest.mark.slow
def test_a_real_local_ray_cluster_writes_identical_bytes(tmp_path, reference):
    ray = pytest.importorskip("ray")
    from seamirror.dataset.engine_ray import RayEngine, local_cluster_config

    src = str(Path(__file__).resolve().parents[1] / "src")
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"env_vars": {"PYTHONPATH": src}},
        **local_cluster_config(),
    )
    try:
        engine = RayEngine(workers=2)
        assert engine.plan() == (2, 1, 0.0)  # two actors of one CPU, no GPU here

        @ray.remote(num_cpus=0)
        def niceness() -> tuple[int, str | None]:
            return os.nice(0), os.environ.get("PYTHONPATH")

        # Ray's workers at the command's priority (not nice 15), the job's environment kept
        assert ray.get(niceness.remote()) == (os.nice(0), src)
        ticks: list[int] = []
        got = _make(tmp_path / "ray", engine, ticks=ticks)
    finally:
        ray.shutdown()
    assert got == reference
    # each sample heard of as it is done, not all at the end
    assert sum(ticks) == 6 and len([n for n in ticks if n]) >= 3
    # and logged, every one, with the actor that made it (bench --dataset's steady window)
    assert len(engine.sample_log) == 6 and len({w for _, w in engine.sample_log}) == 2


def test_ctrl_c_exits_130_and_the_rerun_resumes_to_the_same_bytes(tmp_path, reference):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY)
    out = tmp_path / "ds"
    cmd = [
        sys.executable,
        "-m",
        "seamirror",
        "dataset",
        "-o",
        str(out),
        "--count",
        "6",
        "--shard-size",
        "2",
        "--config",
        str(cfg),
        "--seed",
        "11",
        "--maps",
        ",".join(MAPS),
        "--workers",
        "1",
        "--quiet",
    ]
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1] / "src")}
    # a shell's background jobs inherit SIGINT ignored, and Python then keeps it ignored: give
    # the command the terminal's default, as a user pressing Ctrl-C has it
    proc = subprocess.Popen(
        cmd,
        env=env,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 240
    while not (out / "shard-000000.tar").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "resume" in err
    partial = {f.name for f in out.iterdir()}
    assert "manifest.json" in partial and "shard-000002.tar" not in partial
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert {f.name: f.read_bytes() for f in sorted(out.iterdir())} == reference
