"""The embedded engine: a pool of processes started with ``spawn`` (a forked child of a parent
that rendered hangs in the GL driver), each with its own GL context and ``SampleRenderer``,
each rendering whole shards.

Cores: K workers on C cores give each worker's llvmpipe C // K rasteriser threads
(``LP_NUM_THREADS``) and one BLAS thread, so the workers together fill the cores without
oversubscribing them; by default K = C.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import queue
import signal
import threading
import time
from collections.abc import Callable, Iterator

from .run import Job, render_job
from .sample import SampleRenderer
from .shards import open_store

# the BLAS and OpenMP pools: one thread each per worker
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def available_cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def thread_plan(workers: int | None, cores: int | None = None) -> tuple[int, int]:
    """(workers, llvmpipe threads per worker) for this machine."""
    cores = cores or available_cores()
    k = workers or cores
    return k, max(1, cores // k)


@contextlib.contextmanager
def worker_environment(lp_threads: int) -> Iterator[None]:
    """Set the variables spawned children inherit (restored afterwards)."""
    values = {"LP_NUM_THREADS": str(lp_threads), **{v: "1" for v in THREAD_VARS}}
    saved = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


_RENDERER: SampleRenderer | None = None
_TICKS = None


def _init(ticks) -> None:
    global _TICKS
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and ends us
    _TICKS = ticks


def _work(job: Job) -> dict:
    global _RENDERER
    if _RENDERER is None or _RENDERER.config != job.config or _RENDERER.options != job.options:
        _RENDERER = SampleRenderer(job.config, job.options)
    ticks, pid = _TICKS, os.getpid()
    return render_job(
        _RENDERER,
        job,
        open_store(job.store_url),
        on_sample=(lambda: ticks.put(pid)) if ticks is not None else None,
    )


class LocalEngine:
    name = "local"

    def __init__(self, workers: int | None = None) -> None:
        self.workers, self.lp_threads = thread_plan(workers)
        # (when, worker pid) of every sample the last run heard of: ``bench --dataset``
        # measures the steady state from it (every worker warm)
        self.sample_log: list[tuple[float, int]] = []

    def run(
        self, jobs: list[Job], done: Callable[[dict], None], tick: Callable[[int], None]
    ) -> None:
        ctx = mp.get_context("spawn")
        ticks = ctx.Queue()
        stop = threading.Event()
        self.sample_log = log = []

        def heard(pid: int) -> None:  # one sample done by worker ``pid``
            log.append((time.perf_counter(), pid))
            tick(1)

        def pump() -> None:
            while not stop.is_set():
                try:
                    heard(ticks.get(timeout=0.1))
                except queue.Empty:
                    continue
                except (EOFError, OSError):
                    return

        reader = threading.Thread(target=pump, daemon=True)
        reader.start()
        with worker_environment(self.lp_threads):
            pool = ctx.Pool(min(self.workers, len(jobs)), initializer=_init, initargs=(ticks,))
        try:
            for entry in pool.imap_unordered(_work, jobs):
                done(entry)
            pool.close()
            pool.join()
        except BaseException:
            pool.terminate()
            pool.join()
            raise
        finally:
            stop.set()
            reader.join()
            while True:  # the last ticks
                try:
                    heard(ticks.get_nowait())
                except (queue.Empty, EOFError, OSError):
                    break
