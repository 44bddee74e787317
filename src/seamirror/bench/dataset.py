"""``seamirror bench --dataset``: what a dataset costs here, a new sun and a new wind a sample.

Three kinds of figure, all from one run:
- the rebuild of a sample's inputs (sky map, waves, pipeline) before and after this project's
  speed-ups, as a ratio measured in alternating blocks of the same scenes in one process (a
  loaded machine slows both arms alike): "before" is a 1024^2 map (and its 64-row sky-view
  table) and the per-value ``math.lgamma`` loop in the spreading function with uncached map
  weights, psi in full at every lattice subsample and the whitecaps' calibration evaluating
  its Monte Carlo mean at each of its 46 bisection steps; "after" is the map size suited to
  the image (and its 32-row table), the vectorised lgamma, the cached weights, everything of
  psi that depends on |k| alone once per distinct |k|, and the calibration's bisections
  answered from the few points ``shading.bisection`` evaluates (the same bits);
- where one sample's time goes, in one worker process (``time_stages_as_worker``): the sky
  map, the waves, the exposure, the pipeline's build (and the foam calibration in it), the
  frame, the label views, the PNG encoding and the record, each summed over samples of the
  default config, as wall time and as the process's CPU time (the figure to trust on a
  machine shared with other work);
- images/s of whole datasets (the default config at 640x360, PNG and record, modern) on the
  local engine with 1 and 2 workers and on a local Ray cluster with 2 actors, in steady state
  (``steady_window``: every worker warm and busy, so process start-up, reported apart as
  ``startup_s``, and the last shards' tail are left out) and overall; the same samples in
  the same 4-sample shards in every run.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import math
import multiprocessing as mp
import os
import statistics
import tempfile
import time
from collections.abc import Iterator

import numpy as np

from .. import inputs
from ..dataset import sample
from ..dataset.config import load_config
from ..dataset.draw import draw_scene
from ..dataset.engine_local import LocalEngine, thread_plan, worker_environment
from ..dataset.engine_ray import RayEngine, local_cluster_config
from ..dataset.run import plan, run
from ..dataset.sample import Options, SampleRenderer
from ..dataset.shards import open_store
from ..pipelines import modern
from ..session import Session
from ..shading import bisection, foam, water
from ..sky import environment
from ..sky.atmosphere import atmosphere
from ..waves import spectrum, synth
from .frames import machine

SIZE = (640, 360)


@contextlib.contextmanager
def before_speedups() -> Iterator[None]:
    """The inputs' code paths as they were: per-value lgamma, weights computed per call, psi
    in full at every lattice subsample (no per-|k| table), the whitecaps' calibration
    evaluating its expectation at every bisection step."""

    saved = spectrum._lgamma, water._cosine_weights, synth.cell_power
    spectrum._lgamma = np.vectorize(math.lgamma, otypes=[float])
    water._cosine_weights = water._cosine_weights.__wrapped__  # type: ignore[assignment]
    synth.cell_power = functools.partial(synth.cell_power, radial_table=False)
    bisection.DECIDE_FROM_KNOWN = False
    try:
        yield
    finally:
        spectrum._lgamma, water._cosine_weights, synth.cell_power = saved
        bisection.DECIDE_FROM_KNOWN = True


def time_rebuilds(samples: int = 6, seed: int = 0) -> dict:
    """Median seconds a sample's rebuild (``Session.set_scene``) takes, before and after."""

    config = load_config().with_size(*SIZE)
    scenes = [draw_scene(config, seed, i) for i in range(samples + 1)]
    # a new sun and a new wind every sample; daylight so the sun's sky table is computed
    scenes = [
        dataclasses.replace(
            s,
            sun=dataclasses.replace(s.sun, elevation_deg=5.0 + 4.0 * i),
            sea=dataclasses.replace(s.sea, calm=False),
        )
        for i, s in enumerate(scenes)
    ]
    big = [dataclasses.replace(s, sky=dataclasses.replace(s.sky, map_size=1024)) for s in scenes]
    warm_tables(scenes)  # the turbidities' tables: once per machine, not per sample
    times: dict[str, list[float]] = {"before": [], "after": []}
    with Session(scenes[0]) as session:
        session.frame()
        for i in range(1, samples + 1):
            for arm in ("before", "after") if i % 2 else ("after", "before"):
                _clear_input_caches()
                scene = big[i] if arm == "before" else scenes[i]
                ctx = before_speedups() if arm == "before" else contextlib.nullcontext()
                with ctx:
                    t0 = time.perf_counter()
                    session.set_scene(scene)
                    times[arm].append(time.perf_counter() - t0)
                session.frame()
    before, after = statistics.median(times["before"]), statistics.median(times["after"])
    return {
        "samples": samples,
        "before_s": round(before, 4),
        "after_s": round(after, 4),
        "ratio": round(before / after, 3),
        "before_map_size": 1024,
        "after_map_size": scenes[1].sky.map_size,
    }


# (object, attribute, stage): what time_stages times, each call summed into its stage
_STAGES = (
    (sample, "draw_scene", "draw"),
    (inputs, "build_environment", "sky"),
    (inputs, "build_waves", "waves"),
    (inputs, "scene_exposure", "exposure"),
    (modern.ModernPipeline, "__init__", "pipeline"),
    (modern, "FoamField", "pipeline_foam"),
    (Session, "frame", "frame"),
    (Session, "frame_linear", "label_views"),
    (Session, "sea_distance", "sea_distance"),
    (sample, "png_bytes", "encode"),
    (SampleRenderer, "record", "record"),
    (SampleRenderer, "render", "total"),
)


@contextlib.contextmanager
def _stage_timers(totals: dict[str, float], cpu: dict[str, float]) -> Iterator[None]:
    saved = [(obj, name, getattr(obj, name)) for obj, name, _ in _STAGES]

    def timed(f, stage):
        def call(*args, **kwargs):
            t0, c0 = time.perf_counter(), time.process_time()
            try:
                return f(*args, **kwargs)
            finally:
                totals[stage] = totals.get(stage, 0.0) + time.perf_counter() - t0
                cpu[stage] = cpu.get(stage, 0.0) + time.process_time() - c0

        return call

    for (obj, name, f), (_, _, stage) in zip(saved, _STAGES, strict=True):
        setattr(obj, name, timed(f, stage))
    try:
        yield
    finally:
        for obj, name, f in saved:
            setattr(obj, name, f)


def time_stages_as_worker(samples: int = 12, seed: int = 1, warm: int = 8) -> dict:
    """``time_stages`` in a process started as the local engine starts its workers (spawned,
    one BLAS thread, the default worker count's llvmpipe threads): what a sample costs a
    worker, without the main process's thread pools (a BLAS pool of every core makes the
    small matrix products of the calibration and the colour conversions several times
    dearer in CPU time)."""
    workers, lp_threads = thread_plan(None)
    ctx = mp.get_context("spawn")
    with worker_environment(lp_threads):
        pool = ctx.Pool(1)
    try:
        out = pool.apply(time_stages, (samples, seed, warm))
    finally:
        pool.close()
        pool.join()
    out["worker"] = {"workers": workers, "llvmpipe_threads": lp_threads, "blas_threads": 1}
    return out


def time_stages(samples: int = 12, seed: int = 1, warm: int = 8) -> dict:
    """Mean milliseconds per sample of each stage of ``SampleRenderer.render`` in this process
    (the default config at 640x360, samples ``warm``.. after ``warm`` untimed ones: the
    shader compiles of the variants the config draws, the first tables). ``pipeline``
    includes ``pipeline_foam`` (the whitecaps' calibration); ``label_views`` is the debug
    views drawn for the record (the foam coverage);
    ``other`` is what no stage holds (the session's bookkeeping, the camera's placement).
    ``ms`` is wall time, ``cpu_ms`` this process's CPU time (every thread, llvmpipe's
    included): on a machine shared with other work the CPU time is what a sample costs, the
    wall time what it took."""
    config = load_config().with_size(*SIZE)
    renderer = SampleRenderer(config, Options(seed=seed))
    totals: dict[str, float] = {}
    cpu: dict[str, float] = {}
    days = 0
    try:
        for i in range(warm):
            renderer.render(i)
        with _stage_timers(totals, cpu):
            for i in range(warm, warm + samples):
                renderer.render(i)
                days += draw_scene(config, seed, i).sun.elevation_deg > 0.0
    finally:
        renderer.close()
    nested = ("total", "pipeline_foam")

    def per_sample(t: dict[str, float]) -> dict[str, float]:
        ms = {k: round(1000.0 * v / samples, 1) for k, v in t.items()}
        ms["other"] = round(ms["total"] - sum(v for k, v in ms.items() if k not in nested), 1)
        return ms

    return {
        "samples": samples,
        "daylight_samples": days,
        "ms": per_sample(totals),
        "cpu_ms": per_sample(cpu),
        "load_average": round(os.getloadavg()[0], 2),
    }


def _clear_input_caches() -> None:

    for f in (environment._cached, inputs._ocean):
        f.cache_clear()
    foam._CALIBRATIONS.clear()


ENGINE_SHARD = 4  # samples a shard in the engine runs: small, so no worker idles long at the end


def time_engines(
    count: int = 48, workers: tuple[int, ...] = (1, 2), with_ray: bool = True
) -> list[dict]:
    """images/s of the local engine with each worker count, and of Ray with the largest."""
    rows = [_time_engine("local", k, count) for k in workers]
    if with_ray:
        try:
            import ray  # noqa: F401 - optional
        except ImportError:
            rows.append({"engine": "ray", "skipped": "ray is not installed"})
        else:
            rows.append(_time_engine("ray", max(workers), count))
    return rows


def steady_window(log: list[tuple[float, int]], workers: int, shard: int) -> tuple[int, int]:
    """(first, last): indices into ``log`` (each sample's (time done, worker), in time order)
    between which every worker is warm and busy: from the moment the last of them finished
    its first sample (start-up: spawn, imports, GL context, first compiles) to the last moment
    none can be idle (a worker idles once the queue is empty and its shard done; the others
    then hold at most a shard each, so while more than (workers - 1) shards' samples remain,
    all work). Images/s over that window is the steady state, whatever the start-up and the
    tail."""
    seen: set[int] = set()
    first = len(log) - 1
    for i, (_, w) in enumerate(log):
        seen.add(w)
        if len(seen) == workers:
            first = i
            break
    last = len(log) - 1 - (workers - 1) * shard
    return first, max(last, first)


def _time_engine(name: str, workers: int, count: int) -> dict:

    if name == "ray":
        import ray

        src = os.path.dirname(os.path.dirname(os.path.dirname(__file__)))
        ray.init(
            num_cpus=workers,
            include_dashboard=False,
            log_to_driver=False,
            runtime_env={"env_vars": {"PYTHONPATH": src}},
            **local_cluster_config(),
        )
        engine: object = RayEngine(workers)
    else:
        engine = LocalEngine(workers)
    config = load_config().with_size(*SIZE)
    load = os.getloadavg()[0]  # the 1-minute load: what else shared the cores
    try:
        with tempfile.TemporaryDirectory(prefix="seamirror-bench-") as tmp:
            p = plan(open_store(tmp), config, Options(seed=1), count, "webdataset", ENGINE_SHARD)
            t0 = time.perf_counter()
            run(p, engine)
            total = time.perf_counter() - t0
    finally:
        if name == "ray":
            import ray

            ray.shutdown()
    log = sorted(engine.sample_log)  # type: ignore[attr-defined]
    stamps = [t for t, _ in log]
    first, last = steady_window(log, workers, ENGINE_SHARD)
    span = stamps[last] - stamps[first] if len(stamps) == count else 0.0
    steady = (last - first) / span if span > 0 else float("nan")
    return {
        "engine": name,
        "workers": workers,
        "load_average": [round(load, 2), round(os.getloadavg()[0], 2)],  # before, after
        "samples": count,
        "shard_size": ENGINE_SHARD,
        "steady_samples": last - first,
        "images_per_s": round(steady, 3),
        "images_per_s_overall": round(count / total, 3),
        "images_per_s_per_worker": round(steady / workers, 3),
        # until every worker had its first sample done: process start, imports, GL, compiles
        "startup_s": round(stamps[first] - t0, 2) if stamps else None,
        "wall_s": round(total, 2),
    }


def warm_tables(scenes) -> int:
    """Build (or read) the atmosphere tables of every turbidity these scenes use, as a dataset's
    first samples on a machine do once, so that what is timed is the steady state. The number
    of distinct turbidities."""
    turbidities = {s.sky.turbidity for s in scenes if s.sky.model == "atmosphere"}
    for t in sorted(turbidities):
        atmosphere(t)
    return len(turbidities)


def run_dataset_bench(count: int = 48, with_ray: bool = True) -> dict:

    config = load_config().with_size(*SIZE)
    warm_tables([draw_scene(config, 1, i) for i in range(max(count, 14) + 2)])
    start_load = os.getloadavg()[0]
    report = {
        "machine": machine(),
        "size": list(SIZE),
        "pipeline": "modern",
        "rebuild": time_rebuilds(),
        "stages": time_stages_as_worker(),
        "engines": time_engines(count, with_ray=with_ray),
    }
    rates = {(r["engine"], r.get("workers")): r.get("images_per_s") for r in report["engines"]}
    one, two, ray_rate = rates.get(("local", 1)), rates.get(("local", 2)), rates.get(("ray", 2))
    report["load_average"] = [round(start_load, 2), round(os.getloadavg()[0], 2)]
    report["ratios"] = {
        "two_workers_over_one": round(two / one, 3) if one and two else None,
        "ray_over_local": round(ray_rate / two, 3) if ray_rate and two else None,
    }
    return report
