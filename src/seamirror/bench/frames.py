"""Frame-time measurement: steady state after warm-up, GL finished every frame (readback)."""

from __future__ import annotations

import contextlib
import dataclasses
import datetime
import functools
import os
import platform
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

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
WARMUP = 4  # frames of each variant drawn before the blocks (at times of their own)


@dataclass(frozen=True)
class Variant:
    """One frame ``time_variants`` times: ``scene``'s, through its session (the camera kept
    clear of the waves) or, ``clearance`` False, drawn by the pipeline from the scene's camera
    directly (what the clearance query costs)."""

    scene: Scene
    clearance: bool = True


@dataclass(frozen=True)
class Timed:
    """A variant's median frame: wall clock, and the process's CPU time (every driver
    thread: on a machine shared with other work it moves less than the wall clock); and its
    fastest frame's CPU time (other work only ever slows a frame: on a shared machine the
    least disturbed figure)."""

    ms: float
    cpu_ms: float
    cpu_min_ms: float = 0.0


def time_variants(
    variants: Mapping[str, Variant], frames: int = 40, block: int = 5, fps: float = 30.0
) -> dict[str, Timed]:
    """Every variant's median frame, in alternating blocks of ``block`` frames of one run so
    the machine's drift hits every variant alike. Each variant is drawn at times of its own
    (``VARIANT_GAP_S`` apart): sessions of one sea share its per-time wave tiles, and a variant
    drawn at another's times would find them made. Variants of equal scenes share a session."""
    t0 = next(iter(variants.values())).scene.render.time if variants else 0.0
    times: dict[str, list[float]] = {k: [] for k in variants}
    cpu: dict[str, list[float]] = {k: [] for k in variants}
    with contextlib.ExitStack() as stack:
        made: list[tuple[Scene, Session]] = []

        def session_of(scene: Scene) -> Session:
            for other, session in made:
                if other == scene:
                    return session
            made.append((scene, stack.enter_context(Session(scene))))
            return made[-1][1]

        runs: dict[str, Callable[[int], object]] = {
            name: functools.partial(
                _frame_at if v.clearance else _draw_at,
                session_of(v.scene),
                t0 + VARIANT_GAP_S * n,
                fps,
            )
            for n, (name, v) in enumerate(variants.items())
        }
        for fn in runs.values():  # before the blocks' times: their tiles are not made yet
            for i in range(-WARMUP, 0):
                fn(i)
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
    return {
        k: Timed(float(np.median(times[k])), float(np.median(cpu[k])), float(np.min(cpu[k])))
        for k in variants
    }


def _frame_at(session: Session, t0: float, fps: float, i: int) -> object:
    return session.frame(t0 + i / fps)


def _draw_at(session: Session, t0: float, fps: float, i: int) -> object:
    return session.pipeline.draw(session.camera, t0 + i / fps)


def bench_swell(scene: Scene) -> tuple[Swell, ...]:
    """The swell the weather variants add: the scene's, or ``BENCH_SWELL`` if it has none."""
    return tuple(scene.sea.swell) or (Swell(*BENCH_SWELL),)


def weather_variants(scene: Scene) -> dict[str, Variant]:
    """Today's modern frame of ``scene`` (no foam, no swell: "plain") and it with the
    whitecaps, with a swell (:func:`bench_swell`), with both, and without the clearance query."""
    render = dataclasses.replace(scene.render, pipeline="modern", sparkles=True)
    base = dataclasses.replace(scene, render=render)

    def sea(foam: bool, swells: tuple) -> Variant:
        return Variant(
            dataclasses.replace(base, sea=dataclasses.replace(base.sea, foam=foam, swell=swells))
        )

    swell = bench_swell(scene)
    plain = sea(False, ())
    return {
        "plain": plain,
        "foam": sea(True, ()),
        "swell": sea(False, swell),
        "both": sea(True, swell),
        "no_clearance": Variant(plain.scene, clearance=False),
    }


def feature_variants(scene: Scene) -> dict[str, Variant]:
    """:func:`weather_variants` and the frames the other features' costs are measured
    against: "lobe", today's frame without the sparkles and the circumsolar rings (the glitter
    before them), and, where the scene has air or a round Earth, "seed_air", today's frame on
    the seed's flat sea without aerial perspective."""
    out = weather_variants(scene)
    today = out["plain"].scene
    out["lobe"] = Variant(
        dataclasses.replace(today, render=dataclasses.replace(today.render, sparkles=False))
    )
    if today.sky.aerial_perspective or today.sea.earth != "flat":
        out["seed_air"] = Variant(
            dataclasses.replace(
                today,
                sky=dataclasses.replace(today.sky, aerial_perspective=False),
                sea=dataclasses.replace(today.sea, earth="flat"),
            )
        )
    return out


def cost(timed: Mapping[str, Timed], on: str, off: str) -> dict:
    """What variant ``on`` costs over ``off``: both medians (ms) and their ratios."""
    a, b = timed[on], timed[off]
    return {
        "on_ms_median": round(a.ms, 3),
        "off_ms_median": round(b.ms, 3),
        "ratio": round(a.ms / b.ms, 4),
        "cpu_ratio": round(a.cpu_ms / b.cpu_ms, 4),
    }


def weather_report(scene: Scene, timed: Mapping[str, Timed], frames: int) -> dict:
    """The weather's cost from :func:`weather_variants`' timings: medians in ms and their
    ratios to today's frame (foam and swell together: the issue's budget, at most 1.15)."""
    med = {k: t.ms for k, t in timed.items()}
    plain = med["plain"]

    def cpu(on: str, off: str) -> float:
        return cost(timed, on, off)["cpu_ratio"]

    def fastest(on: str, off: str) -> float:
        return round(timed[on].cpu_min_ms / max(timed[off].cpu_min_ms, 1e-9), 4)

    return {
        "pipeline": "modern",
        "width": scene.camera.width,
        "height": scene.camera.height,
        "grid": list(scene.render.grid),
        "swell": [dataclasses.astuple(s) for s in bench_swell(scene)],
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
        # the same ratios of the process's CPU time
        "cpu_ratios": {
            "foam": cpu("foam", "plain"),
            "swell": cpu("swell", "plain"),
            "foam_swell": cpu("both", "plain"),
            "clearance": cpu("plain", "no_clearance"),
        },
        # ... of each variant's fastest frame (CPU time)
        "cpu_min_ratios": {
            "foam": fastest("foam", "plain"),
            "swell": fastest("swell", "plain"),
            "foam_swell": fastest("both", "plain"),
            "clearance": fastest("plain", "no_clearance"),
        },
    }


def time_weather(scene: Scene, frames: int = 40, block: int = 5, fps: float = 30.0) -> dict:
    """:func:`weather_report` of one run of :func:`weather_variants` (what
    ``scripts/measure_whitecaps.py --cost`` records)."""
    return weather_report(scene, time_variants(weather_variants(scene), frames, block, fps), frames)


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
