"""The Ray engine: the same shard function on a pool of Ray actors, one ``SampleRenderer`` (one
GL context, one ``Session``) per actor, built once in the actor's ``__init__``.

Why actors taking whole shards rather than Ray Data's ``map_batches`` + ``write_webdataset``:
Ray Data decides its blocks and names its output files from the execution plan, so neither the
grouping of samples into shards nor the file names would be a function of (seed, i) alone, and
a rerun could not tell which shards are complete. A shard per actor call keeps every byte
identical to the local engine's and makes resuming a check of named files.

Each actor asks for ``num_cpus`` CPUs (llvmpipe gets as many threads) and ``num_gpus`` GPUs;
with a GPU it renders on the EGL device of the first GPU Ray assigned it
(``ray.get_gpu_ids()``, through ``GLCONTEXT_DEVICE_INDEX``; EGL lists devices in the driver's
order, which is the CUDA order on NVIDIA machines). Shards go straight from the actors to the
store the user named (a shared folder, ``s3://``...), so on a cluster the output must be a
place every node can reach.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable

from ..errors import SeamirrorError
from .engine_local import THREAD_VARS
from .run import Job, render_job

RAY_HINT = "pip install 'seamirror[ray]'"
# Ray starts its workers at nice 15 (so that its own daemons stay responsive): on a machine
# shared with anything else, the renderers then get a sliver of the cores the local engine's
# workers get. A cluster this engine starts itself runs them at the priority of the command;
# on a cluster started with `ray start`, RAY_worker_niceness=0 there does the same.
WORKER_NICENESS = 0


def local_cluster_config() -> dict:
    """``ray.init`` options for a local cluster started here (also for tests and the bench)."""
    return {"_system_config": {"worker_niceness": WORKER_NICENESS}}


def import_ray():
    """Ray, or a one-line error saying how to get it."""
    try:
        import ray  # optional: the [ray] extra
    except ImportError:
        raise SeamirrorError(
            f"--engine ray needs Ray, which is not installed ({RAY_HINT})"
        ) from None
    return ray


def actor_environment(lp_threads: int) -> dict[str, str]:
    """The variables an actor's process starts with (Ray's runtime_env, merged with the job's):
    llvmpipe's rasteriser threads and one BLAS thread, set before NumPy or the GL driver loads,
    as the local engine's spawned workers get them."""
    return {"LP_NUM_THREADS": str(lp_threads), **{v: "1" for v in THREAD_VARS}}


class ShardActor:
    """The body of the Ray actor (decorated in :meth:`RayEngine.run`)."""

    def __init__(self, config, options, lp_threads: int) -> None:
        import ray

        for k, v in actor_environment(lp_threads).items():  # a process Ray started earlier
            os.environ.setdefault(k, v)
        gpus = ray.get_gpu_ids()
        if gpus:  # render on the GPU Ray gave this actor
            os.environ["GLCONTEXT_DEVICE_INDEX"] = str(int(gpus[0]))
        from .sample import SampleRenderer

        self.renderer = SampleRenderer(config, options)
        from ..gl.context import get_context

        get_context()  # fail here, at start, on a node without a usable GL driver

    def render(self, job: Job, progress=None) -> dict:
        from .shards import open_store

        pid = os.getpid()

        def tick() -> None:
            if progress is not None:
                progress.add.remote(1, pid)

        return render_job(self.renderer, job, open_store(job.store_url), on_sample=tick)


class Counter:
    """A tiny async actor the shard actors report each sample to (for the progress bar): the
    driver keeps one ``take`` waiting, answered as soon as a sample is done, so the bar (and
    ``bench --dataset``'s clock) hears of each sample when it happens, without polling."""

    def __init__(self) -> None:
        import asyncio

        self.done: list[int] = []  # the worker (actor pid) of each sample since the last take
        self.ready = asyncio.Event()

    async def add(self, k: int, worker: int = 0) -> None:
        self.done.extend([worker] * k)
        self.ready.set()

    async def take(self) -> list[int]:
        await self.ready.wait()
        self.ready.clear()
        done, self.done = self.done, []
        return done


class RayEngine:
    name = "ray"

    def __init__(
        self,
        workers: int | None = None,
        address: str | None = None,
        num_cpus: float | None = None,
        num_gpus: float | None = None,
    ) -> None:
        self.ray = import_ray()
        self.workers, self.address = workers, address
        self.num_cpus, self.num_gpus = num_cpus, num_gpus
        self.sample_log: list[tuple[float, int]] = []  # as LocalEngine's

    def _log_done(self, workers: list[int], tick: Callable[[int], None]) -> int:
        """Log the samples a ``take`` answered (now, with the actor of each), tick the bar."""
        now = time.perf_counter()
        self.sample_log.extend((now, w) for w in workers)
        tick(len(workers))
        return len(workers)

    def _connect(self) -> None:
        ray = self.ray
        if ray.is_initialized():
            return
        try:
            if self.address:
                ray.init(address=self.address, log_to_driver=False)
            else:
                ray.init(log_to_driver=False, **local_cluster_config())
        except Exception as exc:  # noqa: BLE001 - Ray raises many kinds: one line
            where = self.address or "a local cluster"
            raise SeamirrorError(
                f"cannot start Ray on {where}: {(str(exc).strip().splitlines() or ['?'])[0]}"
            ) from None

    def plan(self) -> tuple[int, float, float]:
        """(actors, CPUs each, GPUs each) from the cluster's resources."""
        res = self.ray.cluster_resources()
        cpus = max(1, int(res.get("CPU", 1)))
        gpus = float(res.get("GPU", 0))
        k = self.workers or cpus
        num_cpus = self.num_cpus if self.num_cpus is not None else max(1, cpus // k)
        num_gpus = (
            self.num_gpus if self.num_gpus is not None else (min(1.0, gpus / k) if gpus else 0.0)
        )
        return k, num_cpus, num_gpus

    def run(
        self, jobs: list[Job], done: Callable[[dict], None], tick: Callable[[int], None]
    ) -> None:
        ray = self.ray
        self._connect()
        self.sample_log = []
        k, num_cpus, num_gpus = self.plan()
        k = min(k, len(jobs))
        lp_threads = max(1, int(num_cpus))
        actor_cls = ray.remote(ShardActor).options(
            num_cpus=num_cpus,
            num_gpus=num_gpus,
            runtime_env={"env_vars": actor_environment(lp_threads)},
        )
        counter = ray.remote(Counter).options(num_cpus=0).remote()
        first = jobs[0]
        actors = [actor_cls.remote(first.config, first.options, lp_threads) for _ in range(k)]
        pending: dict = {}
        queue = list(jobs)
        idle = list(actors)
        ticked = rendered = 0
        take = counter.take.remote()
        try:
            while queue or pending:
                while queue and idle:
                    actor, job = idle.pop(), queue.pop(0)
                    pending[actor.render.remote(job, counter)] = (actor, len(job.indices))
                ready, _ = ray.wait([take, *pending], num_returns=1)
                for ref in ready:
                    if ref == take:
                        ticked += self._log_done(ray.get(take), tick)
                        take = counter.take.remote()
                        continue
                    actor, samples = pending.pop(ref)
                    idle.append(actor)
                    try:
                        entry = ray.get(ref)
                    except ray.exceptions.RayTaskError as exc:
                        cause = exc.cause if hasattr(exc, "cause") else exc
                        if isinstance(cause, SeamirrorError):
                            raise SeamirrorError(str(cause)) from None
                        raise
                    rendered += samples
                    done(entry)
            # ticks still on their way when the last shard came back: take them (the sample
            # log must hold every sample for bench --dataset's steady window), then give up
            # on any the counter never heard of
            while ticked < rendered and ray.wait([take], timeout=10.0)[0]:
                ticked += self._log_done(ray.get(take), tick)
                take = counter.take.remote()
            if rendered > ticked:
                tick(rendered - ticked)
        finally:
            for actor in actors:
                ray.kill(actor)
            ray.kill(counter)
