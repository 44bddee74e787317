"""Frame-time measurement: steady state after warm-up, GL finished every frame (readback)."""

from __future__ import annotations

import contextlib
import dataclasses
import datetime
import functools
import os
import platform
import time
from collections.abc import Callable

from ..camera import view_projection
from ..gl.classic import PASS_NAMES, pass_sequence
from ..gl.context import describe
from ..pipelines.classic import ClassicPipeline
from ..scene import Scene, Swell
from ..session import Session
from ..timing import summary, time_ms


def time_pipeline(scene: Scene, frames: int = 40, warmup: int = 5, fps: float = 30.0) -> dict:
    """Time whole animation frames: waves at a new time, every pass, and the pixel readback."""
    with Session(scene) as session:  # the pixel readback in frame() finishes the GL work
        samples = time_ms(lambda i: session.frame(scene.render.time + i / fps), frames, warmup)
    stats = summary(samples)
    cam = scene.camera
    return {
        "pipeline": scene.render.pipeline,
        "width": cam.width,
        "height": cam.height,
        "grid": list(scene.render.grid),
        "ms_median": stats["ms_median"],
        "ms_p90": stats["ms_p90"],
        "frames": frames,
    }


BENCH_SWELL = (1.5, 12.0, 270.0)  # the swell added when the scene has none: HS m, TP s, from
WEATHER_BUDGET = 1.15  # foam and a swell together: at most 15 % on today's modern frame
VARIANT_GAP_S = 1000.0  # how far apart the variants' times are
GLITTER_BUDGET = 1.15  # the sparkles and the circumsolar rings: at most 15 % on the lobe's frame


def _session(scene: Scene, sparkles: bool = True) -> Session:
    """A session of ``scene``; ``sparkles`` False: its modern pipeline built without the facet
    lattice and the circumsolar rings (``ModernPipeline.sparkles``)."""
    from ..pipelines.modern import ModernPipeline

    saved = ModernPipeline.sparkles
    ModernPipeline.sparkles = sparkles
    try:
        return Session(scene)
    finally:
        ModernPipeline.sparkles = saved


def time_weather(scene: Scene, frames: int = 40, block: int = 5, fps: float = 30.0) -> dict:
    """What the weather costs the modern frame, in alternating blocks of ``block`` frames of
    one run so the machine's drift hits every variant alike: today's frame (no foam, no swell)
    against it with the whitecaps, with a swell (the scene's swells, or ``BENCH_SWELL`` if it
    has none), with both (the issue's budget: at most 1.15), the frame without the
    clearance query (the pipeline drawn from the scene's camera directly), and (under "air")
    today's frame against the seed's flat sea without aerial perspective. Medians in ms and
    their ratios to today's frame."""
    import numpy as np

    base = dataclasses.replace(scene, render=dataclasses.replace(scene.render, pipeline="modern"))
    swell = tuple(scene.sea.swell) or (Swell(*BENCH_SWELL),)

    def sea(foam: bool, swells: tuple) -> Scene:
        return dataclasses.replace(base, sea=dataclasses.replace(base.sea, foam=foam, swell=swells))

    scenes = {
        "plain": sea(False, ()),
        "foam": sea(True, ()),
        "swell": sea(False, swell),
        "both": sea(True, swell),
    }
    today = scenes["plain"]
    if today.sky.aerial_perspective or today.sea.earth != "flat":
        # the air's and the round Earth's cost: the plain frame on the seed's flat sea, no air
        scenes["seed_air"] = dataclasses.replace(
            today,
            sky=dataclasses.replace(today.sky, aerial_perspective=False),
            sea=dataclasses.replace(today.sea, earth="flat"),
        )
    # the glitter before the facet lattice and the circumsolar rings: today's frame without them
    scenes["lobe"] = today
    t0 = scene.render.time
    times: dict[str, list[float]] = {k: [] for k in (*scenes, "no_clearance")}
    cpu: dict[str, list[float]] = {k: [] for k in times}
    with contextlib.ExitStack() as stack:
        sessions = {k: stack.enter_context(_session(v, k != "lobe")) for k, v in scenes.items()}
        a = sessions["plain"]
        # every variant at times of its own: sessions of one sea share its per-time wave tiles,
        # and a variant drawn at another's times would find them made
        runs: dict[str, Callable[[int], object]] = {
            k: functools.partial(_frame_at, s, t0 + VARIANT_GAP_S * n, fps)
            for n, (k, s) in enumerate(sessions.items())
        }
        late = t0 + VARIANT_GAP_S * len(sessions)
        runs["no_clearance"] = lambda i: a.pipeline.draw(a.camera, late + i / fps)
        for fn in runs.values():
            time_ms(fn, 1, 3)
        done = 0
        while done < frames:
            n = min(block, frames - done)
            for name, fn in runs.items():
                for i in range(done, done + n):
                    wall, spent = time.perf_counter(), time.process_time()
                    fn(i)
                    times[name].append((time.perf_counter() - wall) * 1e3)
                    cpu[name].append((time.process_time() - spent) * 1e3)
            done += n
    med = {k: float(np.median(v)) for k, v in times.items()}
    used = {k: float(np.median(v)) for k, v in cpu.items()}
    plain = med["plain"]
    air = (
        {
            "on_ms_median": round(plain, 3),
            "off_ms_median": round(med["seed_air"], 3),
            "ratio": round(plain / med["seed_air"], 4),
            "cpu_ratio": round(used["plain"] / used["seed_air"], 4),
        }
        if "seed_air" in med
        else None
    )
    glitter = {
        "on_ms_median": round(plain, 3),
        "off_ms_median": round(med["lobe"], 3),
        "ratio": round(plain / med["lobe"], 4),
        "cpu_ratio": round(used["plain"] / used["lobe"], 4),
        "budget_ratio": GLITTER_BUDGET,
    }
    return {
        "air": air,
        "glitter": glitter,
        "pipeline": "modern",
        "width": scene.camera.width,
        "height": scene.camera.height,
        "grid": list(scene.render.grid),
        "swell": [dataclasses.astuple(s) for s in swell],
        "frames": frames,
        "ms_median_without_swell": round(plain, 3),
        "ms_median_with_swell": round(med["swell"], 3),
        "swell_ratio": round(med["swell"] / plain, 4),
        "ms_median_with_foam": round(med["foam"], 3),
        "foam_ratio": round(med["foam"] / plain, 4),
        "ms_median_with_foam_and_swell": round(med["both"], 3),
        "foam_swell_ratio": round(med["both"] / plain, 4),
        "budget_ratio": WEATHER_BUDGET,
        "ms_median_without_clearance": round(med["no_clearance"], 3),
        "clearance_ratio": round(plain / med["no_clearance"], 4),
        # the same ratios of the process's CPU time (every driver thread): on a machine shared
        # with other work they move less than wall-clock ones
        "cpu_ratios": {
            "foam": round(used["foam"] / used["plain"], 4),
            "swell": round(used["swell"] / used["plain"], 4),
            "foam_swell": round(used["both"] / used["plain"], 4),
            "clearance": round(used["plain"] / used["no_clearance"], 4),
        },
    }


def _frame_at(session: Session, t0: float, fps: float, i: int) -> object:
    return session.frame(t0 + i / fps)


def breakdown(scene: Scene, frames: int = 20) -> list[dict]:
    """Where a frame goes: the CPU's sea, then the GL work up to each pass (cumulative draws of
    the same frame, each read back), the sky last. Medians in ms; deltas are each step's cost.
    The classic pipeline's own figure: its passes are what ``seamirror passes`` shows."""
    rows: list[dict] = []
    classic = dataclasses.replace(
        scene, render=dataclasses.replace(scene.render, pipeline="classic")
    )
    with Session(classic) as s:
        p, t0 = s.pipeline, scene.render.time
        assert isinstance(p, ClassicPipeline)  # the breakdown times the classic passes
        sea_ms = summary(time_ms(lambda i: p.sea(s.camera, t0 + i / 30.0), frames))["ms_median"]
        rows.append({"step": "sea on the CPU (grid, waves, bump tile)", "ms_median": sea_ms})
        sea = p.sea(s.camera, t0)
        mvp = view_projection(s.camera)

        def draw(last: int | None, sky: bool) -> float:
            return summary(
                time_ms(
                    lambda i: p.renderer.draw(
                        sea,
                        mvp,
                        s.camera.eye,
                        merged=scene.render.merged,
                        water=p.water,
                        sun_disc=p.sun_disc,
                        last_pass=last,
                        sky=sky,
                    ),
                    frames,
                )
            )["ms_median"]

        before = 0.0  # the first step also holds the clear, the uploads and the readback
        water = any(c > 0 for c in p.water)
        steps = [(p, False) for p in pass_sequence(scene.render.merged, water, None)]
        for last, sky in [*steps, (None, True)]:
            total = draw(last, sky)
            name = "sky" if sky or last is None else f"pass {last}: {PASS_NAMES[last]}"
            rows.append(
                {"step": f"up to {name}", "ms_median": total, "delta_ms": round(total - before, 3)}
            )
            before = total
    return rows


def machine() -> dict:
    # the load average and the time say how quiet the machine was: figures are comparable
    # within one run only
    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "cpu": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "gl": describe(),
        "load_average": [round(x, 2) for x in os.getloadavg()],
        "utc": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
