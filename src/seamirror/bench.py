"""Frame-time measurement: steady state after warm-up, GL finished every frame (readback)."""

from __future__ import annotations

import dataclasses
import platform
import time

import numpy as np

from .scene import Scene


def _stats(samples_ms: list[float]) -> dict:
    a = np.asarray(samples_ms)
    return {"ms_median": round(float(np.median(a)), 3),
            "ms_p90": round(float(np.percentile(a, 90)), 3), "frames": len(a)}


def time_pipeline(scene: Scene, frames: int = 40, warmup: int = 5, fps: float = 30.0) -> dict:
    """Time whole animation frames: waves at a new time, every pass, and the pixel readback."""
    from .session import Session

    session = Session(scene)
    samples = []
    try:
        for i in range(warmup + frames):
            start = time.perf_counter()
            session.frame(scene.render.time + i / fps)  # readback finishes the GL work
            if i >= warmup:
                samples.append((time.perf_counter() - start) * 1e3)
    finally:
        session.close()
    cam = scene.camera
    return {"pipeline": scene.render.pipeline, "width": cam.width, "height": cam.height,
            "grid": list(scene.render.grid), **_stats(samples)}


def machine() -> dict:
    import os

    from .gl.context import describe

    return {"python": platform.python_version(), "platform": platform.platform(),
            "cpu": platform.processor() or platform.machine(), "cpus": os.cpu_count(),
            "gl": describe()}


def run_all(scene: Scene, frames: int) -> dict:
    from .scene import PIPELINES

    results = [time_pipeline(dataclasses.replace(
        scene, render=dataclasses.replace(scene.render, pipeline=p)), frames) for p in PIPELINES]
    return {"results": results, "machine": machine()}
