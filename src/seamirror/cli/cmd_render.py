"""``seamirror render``: one still image (8-bit PNG, or for HDR pipelines a linear EXR)."""

from __future__ import annotations

import argparse

from ..errors import SeamirrorError
from ..output import write_exr, write_png
from .options import check_output
from .scene_args import add_scene_options, scene_from_args


def add_parser(sub) -> None:
    p = sub.add_parser("render", help="render a still image (PNG, or EXR for HDR pipelines)",
                       description="Render one still of the scene to an 8-bit PNG, or with "
                       "-o FILE.exr (HDR pipelines: modern) to a linear float EXR of map "
                       "radiance before exposure and tone mapping.")
    p.add_argument("-o", "--output", default="ocean.png", metavar="FILE",
                   help="output .png (default ocean.png) or .exr (linear, HDR pipelines); "
                   "written only when complete")
    add_scene_options(p)
    p.set_defaults(func=run)


def run(ns: argparse.Namespace) -> int:
    from ..pipelines import pipeline_class
    from ..session import Session, render

    out = check_output(ns.output, (".png", ".exr"))
    scene = scene_from_args(ns)
    if out.suffix.lower() == ".exr":
        name = scene.render.pipeline
        if not pipeline_class(name).hdr:
            raise SeamirrorError(f"the {name} pipeline is 8-bit: an .exr needs an HDR pipeline "
                                 f"(--pipeline modern), not {ns.output!r}")
        with Session(scene) as session:
            image = session.frame_linear()
        write_exr(out, image, ("R", "G", "B"),
                  {"seamirror:pipeline": name, "seamirror:units": "polar map radiance, "
                   "1.0 = 20 kcd/m^2, before exposure and tone mapping",
                   "seamirror:debug_view": scene.render.debug_view or "none"})
    else:
        image = render(scene)
        write_png(out, image)
    print(f"wrote {out} ({image.shape[1]}x{image.shape[0]})")
    return 0
