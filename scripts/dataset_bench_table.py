#!/usr/bin/env python3
"""Write the figures of docs/guide/dataset_bench.json (``seamirror bench --dataset -o ...``) into
the marked block of docs/guide/dataset.md, so the page never carries retyped numbers."""

from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "guide" / "dataset.md"
DATA = ROOT / "docs" / "guide" / "dataset_bench.json"
BEGIN, END = "<!-- dataset-bench:begin -->", "<!-- dataset-bench:end -->"
# bench.dataset.time_stages' keys, in the order of a sample
STAGES = (
    ("draw", "draw the scene"),
    ("sky", "sky map (a sky-view table per new sun or moon)"),
    ("waves", "wave lattice of the new wind (and swell)"),
    ("exposure", "auto exposure"),
    ("pipeline", "pipeline build"),
    ("pipeline_foam", "... of which the whitecaps' calibration"),
    ("frame", "frame (bands at t, draw, read back)"),
    ("sea_distance", "sea mask (distance buffer)"),
    ("label_views", "label views (foam coverage)"),
    ("encode", "PNG encoding"),
    ("record", "record"),
    ("other", "the rest"),
    ("total", "total"),
)


def _worker(stages: dict) -> str:
    w = stages.get("worker")
    if not w:
        return ""
    return (
        f", started as one of {w['workers']} local workers ({w['llvmpipe_threads']} llvmpipe "
        f"thread(s), {w['blas_threads']} BLAS thread)"
    )


def table(report: dict) -> str:
    m, r = report["machine"], report["rebuild"]
    lines = [
        f"Measured on {m['cpus']} CPUs, {m['gl']['renderer']}, {m['platform']}.",
        "",
        "| figure | value |",
        "|---|---|",
        f"| rebuild a sample, before (map {r['before_map_size']}) | {r['before_s']:.3f} s |",
        f"| rebuild a sample, after (map {r['after_map_size']}) | {r['after_s']:.3f} s |",
        f"| rebuild before / after | {r['ratio']:.2f}x |",
    ]
    for e in report["engines"]:
        if "skipped" in e:
            lines.append(f"| {e['engine']} | skipped: {e['skipped']} |")
            continue
        load = e.get("load_average")
        at = f", load {load[0]:.1f}-{load[1]:.1f}" if load else ""
        lines.append(
            f"| {e['engine']}, {e['workers']} worker(s): images/s steady (per worker){at} "
            f"| {e['images_per_s']:.2f} ({e['images_per_s_per_worker']:.2f}) |"
        )
        lines.append(
            f"| {e['engine']}, {e['workers']} worker(s): images/s overall, "
            f"{e['samples']} samples | {e['images_per_s_overall']:.2f} |"
        )
        if e.get("startup_s") is not None:
            lines.append(
                f"| {e['engine']}, {e['workers']} worker(s): start-up (until every worker's "
                f"first sample) | {e['startup_s']:.1f} s |"
            )
    q = report["ratios"]
    lines.append(f"| 2 workers / 1 worker | {q['two_workers_over_one']} |")
    lines.append(f"| Ray / local (2 each) | {q['ray_over_local']} |")
    stages = report.get("stages")
    if stages:
        lines += [
            "",
            f"One sample's time by stage, one worker process (mean of {stages['samples']} "
            f"samples of the default config, {stages['daylight_samples']} in daylight; CPU time "
            f"of every thread, and wall time at a load average of "
            f"{stages.get('load_average', '?')}){_worker(stages)}:",
            "",
            "| stage | CPU ms | wall ms |",
            "|---|---|---|",
        ]
        ms, cpu = stages["ms"], stages.get("cpu_ms", {})
        lines += [
            f"| {label} | {cpu.get(key, float('nan')):.1f} | {ms[key]:.1f} |"
            for key, label in STAGES
            if key in ms
        ]
        if cpu.get("total"):
            lines += [
                "",
                f"A worker with its core to itself: 1000 / {cpu['total']:.1f} CPU ms = "
                f"**{1000.0 / cpu['total']:.2f} images/s**.",
            ]
    return "\n".join(lines)


def main() -> int:
    report = json.loads(DATA.read_text())
    text = PAGE.read_text()
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    PAGE.write_text(f"{head}{BEGIN}\n{table(report)}\n{END}{tail}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
