"""``bench --animate``: animate's throughput (render, read back, encode, write) beside the
render-only frame rate of the same scene, size and pipeline."""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

from ..scene import Scene

SIZES = ((640, 360), (1280, 720))


def time_animate(scene: Scene, frames: int = 60, fps: float = 30.0,
                 sizes: tuple[tuple[int, int], ...] = SIZES, suffix: str = ".mp4") -> list[dict]:
    """Per size: render-only fps (bench's median frame) and animate's steady frames per second
    for a clip of ``frames`` frames written to a temporary ``suffix`` file."""
    from ..bench import time_pipeline
    from .clip import ClipTiming
    from .render import render_clip

    rows = []
    for w, h in sizes:
        sc = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, width=w,
                                                                   height=h))
        render = time_pipeline(sc, frames)
        with tempfile.TemporaryDirectory(prefix="seamirror-bench-") as folder:
            clip = render_clip(sc, ClipTiming(frames / fps, fps, sc.render.time),
                               Path(folder) / f"bench{suffix}", quiet=True)
        render_fps = 1e3 / render["ms_median"]
        rows.append({"pipeline": sc.render.pipeline, "width": w, "height": h,
                     "format": suffix.lstrip("."), "frames": frames,
                     "render_fps": round(render_fps, 2), "animate_fps": round(clip["fps"], 2),
                     "ratio": round(clip["fps"] / render_fps, 3)})
    return rows
