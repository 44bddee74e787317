"""``seamirror render``: one still image."""

from __future__ import annotations

import argparse

from ..output import write_png
from .options import check_output
from .scene_args import add_scene_options, scene_from_args


def add_parser(sub) -> None:
    p = sub.add_parser("render", help="render a still image (PNG)",
                       description="Render one still of the scene to an 8-bit PNG.")
    p.add_argument("-o", "--output", default="ocean.png", metavar="FILE",
                   help="output PNG (default ocean.png); written only when complete")
    add_scene_options(p)
    p.set_defaults(func=run)


def run(ns: argparse.Namespace) -> int:
    from ..session import render

    out = check_output(ns.output, (".png",))
    image = render(scene_from_args(ns))
    write_png(out, image)
    print(f"wrote {out} ({image.shape[1]}x{image.shape[0]})")
    return 0
