"""``bench --animate``: animate's throughput (render, read back, encode, write) beside the
render-only frame rate of the same scene, size and pipeline.

The two are measured in alternating rounds and each round's ratio is kept, so a machine whose
speed drifts (a shared VM) compares like with like; the medians over rounds are reported.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from ..scene import Scene

SIZES = ((640, 360), (1280, 720))
ROUNDS = 3  # alternating render-only / animate measurements per size


def time_animate(scene: Scene, frames: int = 40, fps: float = 30.0,
                 sizes: tuple[tuple[int, int], ...] = SIZES, suffix: str = ".mp4",
                 rounds: int = ROUNDS) -> list[dict]:
    """Per size: render-only fps (1000 / bench's median frame ms) and animate's steady frames
    per second for clips of ``frames`` frames written to a temporary ``suffix`` file."""
    from ..bench import time_pipeline
    from .clip import ClipTiming
    from .render import render_clip

    rows = []
    for w, h in sizes:
        sc = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, width=w,
                                                                   height=h))
        render_fps, animate_fps = [], []
        for _ in range(rounds):
            render_fps.append(1e3 / time_pipeline(sc, frames)["ms_median"])
            with tempfile.TemporaryDirectory(prefix="seamirror-bench-") as folder:
                clip = render_clip(sc, ClipTiming(frames / fps, fps, sc.render.time),
                                   Path(folder) / f"bench{suffix}", quiet=True)
            animate_fps.append(clip["fps"])
        ratios = np.array(animate_fps) / np.array(render_fps)
        rows.append({"pipeline": sc.render.pipeline, "width": w, "height": h,
                     "format": suffix.lstrip("."), "frames": frames, "rounds": rounds,
                     "render_fps": round(float(np.median(render_fps)), 2),
                     "animate_fps": round(float(np.median(animate_fps)), 2),
                     "ratio": round(float(np.median(ratios)), 3),
                     "ratio_range": [round(float(ratios.min()), 3),
                                     round(float(ratios.max()), 3)]})
    return rows
