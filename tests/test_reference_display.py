"""The reference's display of a pixel part sky, part sea (the horizon's): its sky part held with
its hue as the sky is, as modern's horizon rows mix the held sky with the sea."""

from __future__ import annotations

import math

import numpy as np

from seamirror import Camera, RenderSettings, Scene, Session
from seamirror.camera import pixel_rays
from seamirror.scene import Sea, Sky, Sun


def _calm(pipeline: str) -> Scene:
    # the sun low ahead: the sky just over the horizon below it is bright enough to be held
    return Scene(
        camera=Camera(width=96, height=54, eye=(0.0, 0.0, 6.0), look_at=(0.0, 400.0, -10.0)),
        sun=Sun(azimuth_deg=8.0, elevation_deg=8.0),
        sky=Sky(map_size=256),
        sea=Sea(calm=True, earth="flat"),
        render=RenderSettings(pipeline=pipeline, spp=16),
    ).validate()


def test_a_horizon_pixels_sky_part_is_the_share_of_its_rays_above_the_horizon():
    with Session(_calm("reference")) as s:
        s.frame_linear()
        part = s.pipeline.tracer.sky_part
        cam = s.camera
    # the share of each pixel's rays that miss a flat calm sea: the part of the pixel above the
    # horizontal, from its rows' edges (a 4 x 4 stratified jitter: within a quarter, in rows)
    pixel = math.radians(cam.fov_deg) / cam.height
    el = np.arcsin(np.clip(pixel_rays(cam)[..., 2], -1, 1))
    above = np.clip(el / pixel + 0.5, 0.0, 1.0)
    assert np.abs(part[..., 3] - above).max() <= 0.25 + 1e-6
    mixed = (above > 0.05) & (above < 0.95)
    assert mixed.sum() >= cam.width  # one row at least
    assert abs(part[..., 3][mixed].mean() - above[mixed].mean()) < 0.05


def test_the_references_horizon_row_is_displayed_as_moderns():
    # the same calm sea in both: their linear images agree at the horizon (a mirror), so the
    # displayed horizon rows agree only if both hold the sky part of a mixed pixel alike; the
    # reference once held only the pixels wholly sky: its horizon row 4, 6 and 10 DN brighter
    # (R, G, B) in the mean here; now under half a DN
    shown = {}
    for p in ("reference", "modern"):
        with Session(_calm(p)) as s:
            shown[p] = s.frame()[..., :3].astype(float)
            cam = s.camera
    pixel = math.radians(cam.fov_deg) / cam.height
    el = np.arcsin(np.clip(pixel_rays(cam)[..., 2], -1, 1))
    rows = np.nonzero(((el > -0.5 * pixel) & (el < 0.5 * pixel)).any(axis=1))[0]
    assert len(rows) >= 1
    diff = (shown["reference"] - shown["modern"])[rows]
    assert np.abs(diff.mean(axis=(0, 1))).max() < 1.0, diff.mean(axis=(0, 1))
    assert np.abs(diff).mean() < 1.0
