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
    import numpy as np

    from ..session import Session

    out = check_output(ns.output, (".png",))
    scene = scene_from_args(ns)
    with Session(scene) as session:
        image = np.ascontiguousarray(session.frame()[..., :3])
        ev = session.inputs.ev100
    write_png(out, image)
    how = "auto" if scene.sky.exposure == "auto" else "fixed"
    print(f"wrote {out} ({image.shape[1]}x{image.shape[0]}), EV100 {ev:.2f} ({how})")
    return 0
