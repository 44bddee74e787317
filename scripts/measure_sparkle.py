"""Sparkle statistics, modern against the reference on one scene: the glitter core's 8-bit
pixel values (luma: median, 90th and 99th percentile, the fraction with a clipped channel),
over a few times, and an enlarged crop of both. Writes docs/data/sparkle.json and
docs/images/sparkle_crop.png (the glitter guide page shows both).

The reference needs several rays a facet: a pixel overlaps about 60 facets here, and at 16 / 64
rays a pixel it found 0.7 / 1.6 % of the core's pixels lit, at 256 2.6 % (modern's count 2.9 %);
hence 256 rays over the view's central 96 x 54 pixels (the pixels of a 240 x 135 frame).

    python scripts/measure_sparkle.py [--spp 256] [--out docs]
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
from PIL import Image

from seamirror import Camera, RenderSettings, Scene, Sea, Session, Sun
from seamirror.camera import pixel_rays
from seamirror.constants import LUMA
from seamirror.output import atomic_path
from seamirror.polar.mapping import direction
from seamirror.shading.sparkle import sparkle_uniforms

# near the camera, where a pixel holds tens of the residual's facets (counted, not averaged):
# 2 m up, the sun 20 degrees ahead, a 20 degree view onto its mirror point
EYE_M, SUN_EL, WIND = 2.0, 20.0, 7.0
FRAME_FOV, FRAME_HEIGHT = 20.0, 135  # the pixel of a 240 x 135 frame of 20 degrees ...
SIZE = (96, 54)  # ... its central 96 x 54 pixels
FOV = 2 * math.degrees(math.atan(math.tan(math.radians(FRAME_FOV / 2)) * SIZE[1] / FRAME_HEIGHT))
TIMES = (0.0, 2.9)


def scene(pipeline: str, spp: int) -> Scene:
    eye = np.array([0.0, 0.0, EYE_M])
    look = eye + 10.0 * direction(0.0, -SUN_EL)
    cam = Camera(eye=tuple(eye), look_at=tuple(look), fov_deg=FOV, width=SIZE[0], height=SIZE[1])
    return Scene(
        camera=cam,
        sun=Sun(azimuth_deg=0.0, elevation_deg=SUN_EL),
        sea=Sea(wind_speed=WIND, foam=False),
        render=RenderSettings(pipeline=pipeline, spp=spp),
    )


def core_mask(cam: Camera, wind: float) -> np.ndarray:
    """Pixels where the Cox-Munk slope density of the facet mirroring the sun is above 1/3 of
    its peak: the glitter's core (independent of either pipeline)."""
    sun = direction(0.0, SUN_EL)
    e = -pixel_rays(cam)
    h = sun + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    zx, zy = -h[..., 0] / h[..., 2], -h[..., 1] / h[..., 2]
    su2, sc2 = 3.16e-3 * wind, 0.003 + 1.92e-3 * wind
    p = np.exp(-0.5 * (zy**2 / su2 + zx**2 / sc2))  # wind from the north: along is y
    return (p > math.exp(-0.5)) & (e[..., 2] > 0)


def stats(images: list[np.ndarray], mask: np.ndarray) -> dict:
    vals, sat = [], []
    for img in images:
        rgb = img[..., :3].astype(np.float64)
        vals.append((rgb @ np.array(LUMA))[mask])
        sat.append(np.any(img[..., :3] == 255, axis=-1)[mask])
    v, s = np.concatenate(vals), np.concatenate(sat)
    return {
        "median": float(np.median(v)),
        "p90": float(np.percentile(v, 90)),
        "p99": float(np.percentile(v, 99)),
        "saturated": float(np.mean(s)),
        "pixels": int(v.size),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spp", type=int, default=256, help="reference rays a pixel")
    ap.add_argument("--out", type=Path, default=Path("docs"))
    a = ap.parse_args()
    out = {
        "scene": {
            "eye_m": EYE_M,
            "sun_elevation_deg": SUN_EL,
            "fov_deg": FOV,
            "size": list(SIZE),
            "wind": WIND,
            "times": list(TIMES),
            "reference_spp": a.spp,
        },
        "pipelines": {},
    }
    frames, suns = {}, {}
    for name in ("modern", "reference"):
        sc = scene(name, a.spp)
        with Session(sc) as s:
            if name == "reference":
                s.pipeline.quiet = True
            frames[name], suns[name] = [], []
            rests = []
            for t in TIMES:  # the image, then its sun term (the reference traces once a time)
                frames[name].append(np.asarray(s.frame(t)))
                suns[name].append(np.asarray(s.frame_linear(t, debug_view="sun"))[..., 1])
                rests.append(np.asarray(s.frame_linear(t))[..., 1] - suns[name][-1])
            if name == "modern":
                facets = sparkle_uniforms(s.waves, sc.camera.eye, 0.0, 0)["u_facet"][0]
                out["facet_edge_m"] = facets
        mask = core_mask(sc.camera, WIND)
        out["pipelines"][name] = stats(frames[name], mask)
        # the glitter alone (the sun's term, linear, green), relative to its own mean
        g = np.concatenate([img[mask] for img in suns[name]])
        out["pipelines"][name]["sun"] = {
            "mean": float(g.mean()),
            "p90_over_mean": float(np.percentile(g, 90) / g.mean()),
            "p99_over_mean": float(np.percentile(g, 99) / g.mean()),
            "p999_over_mean": float(np.percentile(g, 99.9) / g.mean()),
            "dark_fraction": float(np.mean(g < 0.01 * g.mean())),
        }
        # the rest of the light (the reflected sky, its aureole, the water), linear, green
        rest = np.concatenate([img[mask] for img in rests])
        out["pipelines"][name]["rest"] = {
            "median": float(np.median(rest)),
            "p90": float(np.percentile(rest, 90)),
            "mean": float(rest.mean()),
        }
    m, r = out["pipelines"]["modern"], out["pipelines"]["reference"]
    keys = ("median", "p90", "p99", "saturated")
    out["ratio"] = {k: (m[k] / r[k] if r[k] else None) for k in keys}
    # the crop: the core's centre, 60 x 34 pixels, 4x, modern above the reference
    ys, xs = np.nonzero(mask)
    cy, cx = int(np.median(ys)), int(np.median(xs))
    y0, x0 = max(cy - 17, 0), max(cx - 30, 0)
    tiles = [Image.fromarray(frames[n][0][y0 : y0 + 34, x0 : x0 + 60, :3]) for n in frames]
    sheet = Image.new("RGB", (240, 2 * 136 + 4), (255, 255, 255))
    for i, t in enumerate(tiles):
        sheet.paste(t.resize((240, 136), Image.NEAREST), (0, i * 140))
    (a.out / "images").mkdir(parents=True, exist_ok=True)
    (a.out / "data").mkdir(parents=True, exist_ok=True)
    with atomic_path(a.out / "images" / "sparkle_crop.png") as tmp:
        sheet.save(tmp, format="PNG")
    with atomic_path(a.out / "data" / "sparkle.json") as tmp:
        Path(tmp).write_text(json.dumps(out, indent=2) + "\n")
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
