"""Labels from exact geometry: the camera in the OpenCV convention, the horizon line, the sun's
and moon's pixels. NumPy only (the per-pixel maps come from the renderer: ``sample.py``).

OpenCV convention: camera x right, y down, z forward; pixel (u, v) = K (X/Z, Y/Z, 1) with the
centre of the top-left pixel at (0, 0), so the image spans -0.5..W-0.5 across. The world is
the project's: right-handed, Z up, metres.
"""

from __future__ import annotations

import math

import numpy as np

from ..astro.moon import moon_position
from ..camera import basis
from ..fieldcheck import parse_utc
from ..polar.mapping import direction
from ..scene import Camera, Scene
from ..sea import earth


def intrinsics(cam: Camera) -> np.ndarray:
    """K (3, 3): square pixels, f = (H / 2) / tan(fov_y / 2), principal point at the centre."""
    f = 0.5 * cam.height / math.tan(math.radians(cam.fov_deg) / 2.0)
    return np.array(
        [[f, 0.0, 0.5 * cam.width - 0.5], [0.0, f, 0.5 * cam.height - 0.5], [0.0, 0.0, 1.0]]
    )


def world_to_camera(cam: Camera) -> np.ndarray:
    """The 4x4 pose [R | t]: camera coordinates = R world + t (rows: right, down, forward)."""
    f, r, u = basis(cam)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = r, -u, f
    m[:3, 3] = -m[:3, :3] @ np.asarray(cam.eye, float)
    return m


def project_points(cam: Camera, points: np.ndarray) -> np.ndarray:
    """Pixels (N, 2) of world points (N, 3) in front of the camera (NaN behind it)."""
    pts = np.atleast_2d(np.asarray(points, float))
    c = (world_to_camera(cam) @ np.c_[pts, np.ones(len(pts))].T)[:3].T
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = (intrinsics(cam) @ c.T).T
        out = uv[:, :2] / uv[:, 2:3]
    out[c[:, 2] <= 0] = np.nan
    return out


def project_direction(cam: Camera, d: np.ndarray) -> tuple[float, float] | None:
    """The pixel of a direction at infinity, or None when behind the camera."""
    c = world_to_camera(cam)[:3, :3] @ np.asarray(d, float)
    if c[2] <= 0.0:
        return None
    uv = intrinsics(cam) @ (c / c[2])
    return float(uv[0]), float(uv[1])


def in_image(cam: Camera, px: tuple[float, float]) -> bool:
    return -0.5 <= px[0] <= cam.width - 0.5 and -0.5 <= px[1] <= cam.height - 0.5


def horizon_line(
    cam: Camera, dip_rad: float = 0.0
) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """The horizon's end points at the image's left and right edges (x = -0.5, W - 0.5), or
    None when it is not in view.

    The horizon is where the rays dip ``dip_rad`` below the horizontal: 0 on a flat sea (the
    image of the eye's horizontal plane, a straight line); on the round Earth atan(sqrt(2h/R))
    (``horizon_dip``): a cone of rays whose image bends between the edges by a fraction of a
    pixel from a ship and up to tens of pixels from 10 km (``horizon_curve`` holds it); on each
    edge the row solves for that ray elevation exactly."""
    k_inv = np.linalg.inv(intrinsics(cam))
    to_world = world_to_camera(cam)[:3, :3].T
    s = math.sin(dip_rad)
    ends = []
    for x in (-0.5, cam.width - 0.5):
        a = to_world @ (k_inv @ np.array([x, 0.0, 1.0]))  # ray(y) = a + y b
        b = to_world @ (k_inv @ np.array([0.0, 1.0, 0.0]))
        y = _row_at_elevation(a, b, s)
        if y is None:
            return None
        ends.append((float(x), float(y)))
    ys = [e[1] for e in ends]
    if max(ys) < -0.5 or min(ys) > cam.height - 0.5:
        return None
    return ends[0], ends[1]


def _row_at_elevation(a: np.ndarray, b: np.ndarray, s: float) -> float | None:
    """y with (a + y b)_z / |a + y b| = -s (s >= 0: the rays below the horizontal by asin s)."""
    if s == 0.0:
        return None if b[2] == 0.0 else float(-a[2] / b[2])
    # (a_z + y b_z)^2 = s^2 |a + y b|^2 with a_z + y b_z < 0
    s2 = s * s
    qa = b[2] ** 2 - s2 * (b @ b)
    qb = 2.0 * (a[2] * b[2] - s2 * (a @ b))
    qc = a[2] ** 2 - s2 * (a @ a)
    if abs(qa) < 1e-300:
        roots = [-qc / qb] if qb != 0.0 else []
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc < 0.0:
            return None
        r = math.sqrt(disc)
        roots = [(-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa)]
    good = [y for y in roots if a[2] + y * b[2] < 0.0]
    return float(min(good, key=abs)) if good else None


def horizon_row(cam: Camera, x: float, dip_rad: float = 0.0) -> float | None:
    """The horizon's row at column ``x``: the exact row of the rays ``dip_rad`` below the
    horizontal there (None when it is not in view)."""
    if horizon_line(cam, dip_rad) is None:
        return None
    k_inv = np.linalg.inv(intrinsics(cam))
    to_world = world_to_camera(cam)[:3, :3].T
    a = to_world @ (k_inv @ np.array([x, 0.0, 1.0]))
    b = to_world @ (k_inv @ np.array([0.0, 1.0, 0.0]))
    return _row_at_elevation(a, b, math.sin(dip_rad))


def horizon_dip(scene: Scene) -> float:
    """Radians the scene's horizon lies below the horizontal: atan(sqrt(2h/R)) from the eye's
    height h on the round Earth (``[sea] earth``), 0 on a flat one."""
    return earth.horizon_dip(scene.camera.eye[2], earth.scene_curvature(scene))


def horizon_curve(cam: Camera, dip_rad: float, points: int = 9) -> list[list[float]] | None:
    """[x, y] of the horizon at ``points`` columns evenly across the image (edges included),
    each row exact; None when the horizon is not in view."""
    if horizon_line(cam, dip_rad) is None:
        return None
    xs = np.linspace(-0.5, cam.width - 0.5, points)
    rows = [horizon_row(cam, float(x), dip_rad) for x in xs]
    return [[float(x), float(y)] for x, y in zip(xs, rows, strict=True) if y is not None]


def body_pixel(cam: Camera, d: np.ndarray, dip_rad: float = 0.0) -> list[float] | None:
    """[x, y] of a sun or moon in direction ``d``, or None out of view or below the horizon."""
    if d[2] < -math.sin(dip_rad):
        return None
    px = project_direction(cam, d)
    if px is None or not in_image(cam, px):
        return None
    return [px[0], px[1]]


def sun_direction(scene: Scene) -> np.ndarray:
    return direction(scene.sun.azimuth_deg, scene.sun.elevation_deg)


def moon_direction(scene: Scene) -> np.ndarray | None:
    """The moon's direction when the scene's sky draws it (the atmosphere sky at a time)."""
    sky = scene.sky
    if sky.env_path or sky.model != "atmosphere" or sky.time_utc is None or not sky.moon:
        return None

    pos = moon_position(parse_utc(sky.time_utc), sky.latitude_deg, sky.longitude_deg)
    return direction(pos.azimuth, pos.elevation)


def geometry_labels(scene: Scene, dip_rad: float | None = None) -> dict:
    """The per-sample labels that need no rendering, JSON-ready. ``dip_rad``: the horizon's
    dip below the horizontal (None: the scene's, ``horizon_dip``)."""
    cam = scene.camera
    if dip_rad is None:
        dip_rad = horizon_dip(scene)
    line = horizon_line(cam, dip_rad)
    moon = moon_direction(scene)
    return {
        "intrinsics": intrinsics(cam).tolist(),
        "world_to_camera": world_to_camera(cam).tolist(),
        "horizon": None if line is None else [list(line[0]), list(line[1])],
        "horizon_dip_deg": math.degrees(dip_rad),
        "horizon_curve": horizon_curve(cam, dip_rad),
        "sun_pixel": body_pixel(cam, sun_direction(scene), dip_rad),
        "moon_pixel": None if moon is None else body_pixel(cam, moon, dip_rad),
    }
