"""Pinhole camera maths (gluLookAt / gluPerspective semantics, up = +Z), NumPy only."""

from __future__ import annotations

import functools
import math

import numpy as np

from .scene import Camera

NEAR_M = 0.05  # near clip plane: the eye may sit low over the water


def basis(cam: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(forward, right, up) unit vectors in world space."""
    f, r, u = _basis(tuple(map(float, cam.eye)), tuple(map(float, cam.look_at)))
    return f.copy(), r.copy(), u.copy()


@functools.lru_cache(maxsize=16)
def _basis(eye: tuple, look_at: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # once per eye and target: a dataset sample's labels ask for it a few dozen times, and
    # np.cross of two 3-vectors costs tens of microseconds
    f = np.asarray(look_at, float) - np.asarray(eye, float)
    f /= np.linalg.norm(f)
    r = np.cross(f, (0.0, 0.0, 1.0))
    r /= np.linalg.norm(r)
    return f, r, np.cross(r, f)


def far_plane(cam: Camera) -> float:
    return max(1.0e5, 100.0 * abs(cam.eye[2]))


def view_matrix(cam: Camera) -> np.ndarray:
    f, r, u = basis(cam)
    eye = np.asarray(cam.eye, float)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = r, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def projection_matrix(cam: Camera) -> np.ndarray:
    near, far = NEAR_M, far_plane(cam)
    fy = 1.0 / math.tan(math.radians(cam.fov_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = fy * cam.height / cam.width, fy
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def view_projection(cam: Camera) -> np.ndarray:
    return projection_matrix(cam) @ view_matrix(cam)


def ndc_rays(cam: Camera, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Unnormalised world directions through NDC points (x, y) in [-1, 1]."""
    f, r, u = basis(cam)
    ty = math.tan(math.radians(cam.fov_deg) / 2.0)
    tx = ty * cam.width / cam.height
    x, y = np.asarray(x, float)[..., None], np.asarray(y, float)[..., None]
    return f + x * tx * r + y * ty * u


def pixel_rays(cam: Camera) -> np.ndarray:
    """Unit view directions (H, W, 3) through pixel centres, row 0 at the top."""
    x = (np.arange(cam.width) + 0.5) / cam.width * 2.0 - 1.0
    y = 1.0 - (np.arange(cam.height) + 0.5) / cam.height * 2.0
    d = ndc_rays(cam, *np.meshgrid(x, y))
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def ndc_y_at_depression(cam: Camera, depression_rad: float) -> float:
    """NDC y of the image row whose rays dip ``depression_rad`` below the horizon (no roll, so
    every column of that row dips the same way at the image centre line)."""
    f, _, _ = basis(cam)
    pitch = math.asin(max(-1.0, min(1.0, f[2])))
    return math.tan(-depression_rad - pitch) / math.tan(math.radians(cam.fov_deg) / 2.0)
