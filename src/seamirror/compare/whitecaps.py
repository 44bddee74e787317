"""Measurements of the whitecaps: the coverage of the sea surface (NumPy twin) and of the
rendered sea (the modern pipeline's ``foam`` debug view, area-weighted), the Koepke check,
flicker against a supersampled render, and the correlation of the coverage at the cascades'
tile periods (tiling). ``scripts/measure_whitecaps.py`` runs them for the docs; the tests run
a few of them."""

from __future__ import annotations

import math

import numpy as np

from ..camera import pixel_rays
from ..scene import Camera, Scene, Sea, Sun
from ..session import Session
from ..shading.foam import FoamField, callaghan, monahan
from ..waves.ocean import OceanWaves

# the views the rendered coverage is read from: high enough that the frame spans many of the
# longest waves, steep enough that the footprints stay small
HIGH_VIEW = {"eye": (0.0, 0.0, 300.0), "look_at": (0.0, 120.0, 0.0), "fov_deg": 60.0}


def surface_points(n: int, extent_m: float, seed: int = 7) -> np.ndarray:
    """n uniform random points of a square of edge ``extent_m`` (fixed seed)."""
    return np.random.default_rng(seed).uniform(0.0, extent_m, (n, 2))


def surface_coverage(waves, times=(0.0, 11.3, 27.9), n: int = 200_000) -> dict:
    """Area mean of W and of rho x albedo over the sea surface (random points over 4 of the
    longest tiles, at several times), from the float fields, as the reference samples them."""
    foam = FoamField(waves)
    tiles = foam.tiles
    xy = surface_points(n, 4.0 * max(tiles))
    cov, refl = [], []
    for t in times:
        w, rho = foam.point(foam.fields(t), xy, tiles)
        cov.append(float(w.mean()))
        refl.append(float(rho.mean()) * foam.params.albedo)
    return {
        "coverage": float(np.mean(cov)),
        "reflectance": float(np.mean(refl)),
        "per_time": cov,
        "calibration": foam.calibration,
    }


def area_weights(cam: Camera) -> np.ndarray:
    """(H, W) ground area of each pixel's footprint on z = 0 (0 above the horizon): t^2 / |d_z|
    per unit solid angle, t the distance along the ray."""
    d = pixel_rays(cam)
    dz = d[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dz < -1e-6, cam.eye[2] / -dz, 0.0)
        w = np.where(dz < -1e-6, t * t / np.abs(dz), 0.0)
    return w


def scene_for(
    wind: float, width: int, height: int, view: dict | None = None, foam: bool = True
) -> Scene:
    view = HIGH_VIEW if view is None else view
    return Scene(
        camera=Camera(width=width, height=height, **view),
        sun=Sun(azimuth_deg=35.0, elevation_deg=40.0),
        sea=Sea(wind_speed=wind, foam=foam),
    ).validate()


def rendered_coverage(wind: float, times=(0.0, 11.3), size=(320, 240)) -> float:
    """Area-weighted mean of the modern pipeline's foam view read back (linear floats)."""
    scene = scene_for(wind, *size)
    weights = area_weights(scene.camera)
    values = []
    with Session(scene) as s:
        for t in times:
            w = s.pipeline.draw_linear(s.camera, t, "foam")[..., 0]
            values.append(float(np.sum(w * weights) / np.sum(weights)))
    return float(np.mean(values))


def flicker(
    wind: float,
    frames: int = 6,
    fps: float = 30.0,
    size=(256, 144),
    factor: int = 4,
    view: dict | None = None,
) -> dict:
    """Temporal change of the foam view frame to frame, mean |W(t + 1/fps) - W(t)|, at the
    render size and for a ``factor``-times supersampled render box-filtered to that size: the
    ratio is the flicker and crawl the footprint filtering leaves."""
    view = view or {"eye": (0.0, 0.0, 12.0), "look_at": (0.0, 80.0, 0.0), "fov_deg": 50.0}
    out = {}
    for name, f in (("render", 1), ("supersampled", factor)):
        scene = scene_for(wind, size[0] * f, size[1] * f, view)
        with Session(scene) as s:
            imgs = []
            for i in range(frames):
                w = s.pipeline.draw_linear(s.camera, 5.0 + i / fps, "foam")[..., 0]
                if f > 1:
                    w = w.reshape(size[1], f, size[0], f).mean(axis=(1, 3))
                imgs.append(w)
        diffs = [float(np.mean(np.abs(b - a))) for a, b in zip(imgs, imgs[1:], strict=False)]
        out[name] = float(np.mean(diffs))
        out[name + "_mean"] = float(np.mean(imgs))
    out["ratio"] = out["render"] / max(out["supersampled"], 1e-12)
    return out


def tile_correlation(waves, n: int = 60_000) -> dict:
    """Correlation of the coverage W(x) with W(x + L e) for every cascade tile L and e along x
    and y: 1 would be a foam pattern repeating with that tile; the cascades' incommensurate
    tiles keep it near the share of that one cascade."""
    foam = FoamField(waves)
    tiles = foam.tiles
    fields = foam.fields(3.0)
    xy = surface_points(n, 4.0 * max(tiles), seed=3)
    w0, _ = foam.point(fields, xy, tiles)
    out = {}
    for c, tile in enumerate(tiles):
        for axis, e in (("x", (1.0, 0.0)), ("y", (0.0, 1.0))):
            w1, _ = foam.point(fields, xy + tile * np.asarray(e), tiles)
            out[f"cascade{c}_{axis}"] = float(np.corrcoef(w0, w1)[0, 1]) if w0.std() > 0 else 0.0
    return out


def laws(wind: float) -> dict:
    return {"monahan": float(monahan(wind)), "callaghan": float(callaghan(wind))}


def measure(winds=(5.0, 7.0, 10.0, 15.0, 20.0, 25.0, 30.0), render: bool = True) -> dict:
    """Everything the docs' table shows, per wind."""
    rows = []
    for u in winds:
        waves = OceanWaves.from_sea(Sea(wind_speed=u))
        surf = surface_coverage(waves)
        cal = surf.pop("calibration")
        row = {
            "wind": u,
            **laws(u),
            "target": cal.target,
            "z": cal.z,
            "eps": [float(e) for e in cal.eps],
            "union": list(cal.union),
            "sigma_j": cal.sigma_j,
            "expected": cal.coverage,
            "surface": surf["coverage"],
            "surface_per_time": surf["per_time"],
            "reflectance": surf["reflectance"],
            "koepke_ratio": surf["reflectance"] / max(surf["coverage"], 1e-12),
            "decay_s": cal.decay_s,
        }
        if render:
            row["rendered"] = rendered_coverage(u, times=(0.0, 11.3, 23.1, 37.7))
        lo, hi = sorted((row["callaghan"], row["monahan"]))
        row["inside"] = bool(lo <= row["surface"] <= hi)
        row["rendered_inside"] = bool(lo <= row.get("rendered", math.nan) <= hi)
        rows.append(row)
    return {"rows": rows}
