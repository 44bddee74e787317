"""``seamirror bench``: steady-state frame times of each pipeline."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..errors import SeamirrorError
from ..output import write_atomic
from . import args as a
from .options import check_output
from .scene_args import add_scene_options, scene_from_args

# 10 000 frames of every pipeline at the default size is about an hour on two CPU cores: a
# median of more says nothing new
MAX_FRAMES = 10_000


ONLY = ("weather",)  # the parts --only times alone


def _frames(text: str) -> int:
    value = a.positive_int(text)
    if value > MAX_FRAMES:
        raise argparse.ArgumentTypeError(
            f"must be at most {MAX_FRAMES} (about an hour of frames here), not {text!r}"
        )
    return value


def add_parser(sub) -> None:
    p = sub.add_parser(
        "bench",
        help="measure frame times (median, 90th percentile)",
        description="Render an animation of the scene with each pipeline after a "
        "warm-up and report the median and 90th percentile frame time. Each frame "
        "updates the waves, draws every pass and reads the pixels back.",
    )
    p.add_argument(
        "--frames",
        type=_frames,
        default=40,
        help=f"frames timed per pipeline after 5 warm-up frames, 1..{MAX_FRAMES} (default 40)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument(
        "-o",
        "--output",
        metavar="FILE.json",
        help="also write the JSON object to this file (written only when complete)",
    )
    p.add_argument(
        "--breakdown",
        action="store_true",
        help="also time the classic frame step by step: the CPU's sea, then the GL "
        "work up to each pass and the sky",
    )
    p.add_argument(
        "--frames-only",
        action="store_true",
        help="skip the CPU figures (environment maps, wave synthesis)",
    )
    p.add_argument(
        "--only",
        choices=ONLY,
        help="time one part alone: 'weather', today's modern frame against it with foam, "
        "a swell and both (alternating blocks of one run; the ratios and the CPU-time ratios)",
    )
    p.add_argument(
        "--animate",
        action="store_true",
        help="also time 'animate' (render + readback + mp4 encoding) against "
        "render-only at 640x360 and 1280x720, in alternating blocks of one session",
    )
    p.add_argument(
        "--dataset",
        action="store_true",
        help="time 'seamirror dataset' instead (a new sun and wind a sample, "
        "640x360, modern): the rebuild before/after the speed-ups, and images/s "
        "with 1 and 2 local workers and on Ray",
    )
    p.add_argument(
        "--dataset-count",
        type=a.positive_int,
        default=48,
        metavar="N",
        help="samples per engine for --dataset (default 48)",
    )
    add_scene_options(p)
    p.set_defaults(func=run)


def _write_report(report: dict, out: Path | None, as_json: bool) -> bool:
    """The report as JSON into ``out`` (atomically; checked before the measuring began) and,
    ``as_json``, on stdout: True when that is all the command prints."""
    text = json.dumps(report, indent=2)
    if out is not None:
        write_atomic(out, lambda tmp: tmp.write_text(text + "\n"))
    if as_json:
        print(text)
    return as_json


def _run_dataset(ns: argparse.Namespace) -> int:
    from ..bench.dataset import run_dataset_bench

    out = check_output(ns.output, (".json",)) if ns.output else None
    report = run_dataset_bench(ns.dataset_count)
    if _write_report(report, out, ns.json):
        return 0
    r = report["rebuild"]
    print(
        f"rebuild a sample (new sun, new wind): before {r['before_s']:.3f} s (map "
        f"{r['before_map_size']}), after {r['after_s']:.3f} s (map {r['after_map_size']}): "
        f"{r['ratio']:.2f}x"
    )
    for e in report["engines"]:
        if "skipped" in e:
            print(f"{e['engine']:>6}: skipped ({e['skipped']})")
            continue
        print(
            f"{e['engine']:>6} x{e['workers']}: {e['images_per_s']:.2f} images/s steady "
            f"({e['images_per_s_per_worker']:.2f} per worker), {e['images_per_s_overall']:.2f}"
            f" overall, {e['samples']} samples in {e['wall_s']:.1f} s"
        )
    q = report["ratios"]
    print(f"two workers / one: {q['two_workers_over_one']}, ray / local: {q['ray_over_local']}")
    st = report["stages"]
    parts = ", ".join(f"{k} {v:.0f}" for k, v in st["cpu_ms"].items() if k != "total")
    total = st["cpu_ms"]["total"]
    print(f"one sample, CPU ms by stage ({st['samples']} samples): {parts}; total {total:.0f}")
    return 0


def _run_weather(ns: argparse.Namespace) -> int:
    from ..bench.frames import machine, time_weather

    out = check_output(ns.output, (".json",)) if ns.output else None
    scene = scene_from_args(ns)
    report = {"weather": time_weather(scene, ns.frames), "machine": machine()}
    if _write_report(report, out, ns.json):
        return 0
    m = report["machine"]
    load = ", ".join(f"{x:.2f}" for x in m["load_average"])
    print(f"{m['gl']['renderer']} | {m['cpus']} CPUs | load average {load} | {m['utc']}")
    _print_weather(report["weather"])
    return 0


def _print_weather(w: dict) -> None:
    plain = w["ms_median_without_swell"]
    print(f"{'modern weather':>18} {w['width']}x{w['height']}  no foam, no swell {plain:8.2f} ms")
    for label, ms, ratio in (
        ("+ foam", w["ms_median_with_foam"], w["foam_ratio"]),
        ("+ swell", w["ms_median_with_swell"], w["swell_ratio"]),
        ("+ foam + swell", w["ms_median_with_foam_and_swell"], w["foam_swell_ratio"]),
    ):
        print(f"{label:>33} {ms:8.2f} ms  ratio {ratio:.3f}")
    print(
        f"{'foam + swell budget':>33} {w['budget_ratio']:.2f}  "
        f"({'met' if w['foam_swell_ratio'] <= w['budget_ratio'] else 'NOT met'}); "
        f"clearance query ratio {w['clearance_ratio']:.3f}"
    )
    rows = (("CPU-time ratios", "cpu_ratios"), ("fastest frames' CPU", "cpu_min_ratios"))
    for label, key in rows:
        c = w.get(key)
        if c:
            print(
                f"{label:>33} foam {c['foam']:.3f}, swell {c['swell']:.3f}, "
                f"foam + swell {c['foam_swell']:.3f}, clearance {c['clearance']:.3f}"
            )


def run(ns: argparse.Namespace) -> int:
    if ns.dataset:
        return _run_dataset(ns)
    if ns.only == "weather":
        asked = {"--dataset": ns.dataset, "--animate": ns.animate, "--breakdown": ns.breakdown}
        others = [flag for flag, on in asked.items() if on]
        if others:
            raise SeamirrorError(f"--only weather times the weather alone, not {others[0]}")
        return _run_weather(ns)
    # bench imports every pipeline and the session: loaded when a benchmark runs, not for --help
    from ..bench import run_all
    from ..bench.animate import time_animate

    out = check_output(ns.output, (".json",)) if ns.output else None
    scene = scene_from_args(ns)
    report = run_all(scene, ns.frames, with_extras=not ns.frames_only, with_breakdown=ns.breakdown)
    if ns.animate:
        report["animate"] = time_animate(scene, ns.frames)
    if _write_report(report, out, ns.json):
        return 0
    m = report["machine"]
    print(f"{m['gl']['renderer']} | {m['gl']['version']} | {m['cpus']} CPUs | {m['platform']}")
    for r in report["results"]:
        print(
            f"{r['pipeline']:>10} {r['width']}x{r['height']}  median {r['ms_median']:8.2f} ms"
            f"  p90 {r['ms_p90']:8.2f} ms  ({r['frames']} frames)"
        )
    if report.get("weather"):
        _print_weather(report["weather"])
    if "air" in report:  # the weather blocks timed the seed's flat sea without air beside them
        f = report["air"]
        print(
            f"{'modern':>10} air + round Earth: flat, no air median {f['off_ms_median']:8.2f} ms,"
            f" on / off {f['ratio']:.3f}; air table {f['table_ms_median']:.2f} ms"
        )
    if "glitter" in report:  # the same blocks timed the lobe without the facet lattice
        g = report["glitter"]
        print(
            f"{'modern':>10} sparkles + circumsolar rings: lobe alone {g['off_ms_median']:8.2f} ms,"
            f" on / off {g['ratio']:.3f} (CPU {g['cpu_ratio']:.3f}; budget {g['budget_ratio']:.2f})"
        )
    for row in report.get("breakdown", []):
        delta = f"  (+{row['delta_ms']:.2f})" if "delta_ms" in row else ""
        print(f"{row['step']:>44}  median {row['ms_median']:8.2f} ms{delta}")
    for row in report.get("animate", []):
        print(
            f"{'animate ' + row['pipeline']:>18} {row['width']}x{row['height']} "
            f"{row['format']}  {row['animate_fps']:6.2f} frames/s  render-only "
            f"{row['render_fps']:6.2f} fps  ({100 * row['ratio']:.0f} %, rounds "
            f"{100 * row['ratio_range'][0]:.0f}-{100 * row['ratio_range'][1]:.0f} %)"
        )
    for extra in report.get("extras", []):
        target = f"  (target < {extra['target_ms']:g} ms)" if extra.get("target_ms") else ""
        print(f"{extra['name']:>44}  median {extra['ms_median']:8.2f} ms{target}")
    return 0
