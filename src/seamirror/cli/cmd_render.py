"""``seamirror render``: one still image."""

from __future__ import annotations

import argparse

from ..output import write_png
from .options import check_output, refuse_overwriting_inputs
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
    scene = scene_from_args(ns)
    refuse_overwriting_inputs([out], {"scene": ns.scene, "env": scene.sky.env_path})
    image = render(scene)
    write_png(out, image)
    print(f"wrote {out} ({image.shape[1]}x{image.shape[0]})")
    return 0
