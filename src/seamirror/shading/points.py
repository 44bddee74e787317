"""Point sources (the stars) in a frame: the one pixel each falls in, and its energy there.

A point's pixel is the one its direction projects into (pinhole camera, pixel (0, 0) at the top
left); points sharing a pixel are merged (their energies summed), so drawing one value per
pixel keeps every point's light. Radiance added to that pixel = energy / the pixel's solid
angle, pitch^2 cos^3 of its centre ray's angle off the axis (pitch = 2 tan(fov / 2) / H).
Shared by the modern pipeline (which draws GL points) and the reference (which adds them to
its traced frame), so both put each star in the same pixel.
"""

from __future__ import annotations

import math

import numpy as np

from ..camera import basis
from ..scene import Camera


def point_pixels(camera: Camera, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, cols, energy (K, 3)) of the frame's pixels that hold points ((M, 6): unit
    direction, energy), one row per pixel, energies of points sharing it summed."""
    w, h = camera.width, camera.height
    f, r, u = basis(camera)
    ty = math.tan(math.radians(camera.fov_deg) / 2)
    tx = ty * w / h
    d = np.asarray(points[:, :3], np.float64)
    z = d @ f
    front = z > 1e-9
    x = (d[front] @ r) / z[front] / tx  # NDC
    y = (d[front] @ u) / z[front] / ty
    col = np.floor((x + 1.0) * 0.5 * w)
    row = np.floor((1.0 - y) * 0.5 * h)
    inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
    col, row = col[inside].astype(np.intp), row[inside].astype(np.intp)
    energy = np.asarray(points[:, 3:6], np.float64)[front][inside]
    keys, inverse = np.unique(row * w + col, return_inverse=True)
    merged = np.zeros((len(keys), 3))
    np.add.at(merged, inverse, energy)
    return keys // w, keys % w, merged


def pixel_centre_rays(camera: Camera, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Unit view rays (K, 3) through the centres of these pixels."""
    w, h = camera.width, camera.height
    f, r, u = basis(camera)
    ty = math.tan(math.radians(camera.fov_deg) / 2)
    px = ((cols + 0.5) / w * 2.0 - 1.0) * ty * w / h
    py = (1.0 - (rows + 0.5) / h * 2.0) * ty
    d = f[None, :] + px[:, None] * r[None, :] + py[:, None] * u[None, :]
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def pixel_solid_angles(camera: Camera, rays: np.ndarray) -> np.ndarray:
    """Solid angle (sr) of the pixels whose centre rays are ``rays`` (K, 3)."""
    pitch = 2.0 * math.tan(math.radians(camera.fov_deg) / 2) / camera.height
    return pitch * pitch * (rays @ basis(camera)[0]) ** 3
