"""Glitter against Cox & Munk: the slope variance a pipeline's sun glitter implies.

A sea of facet slopes with density p(zeta) sends the sun toward the eye with radiance
L = E F(h.s) p(zeta) / (4 cos theta_v cos^4 beta) (Cox & Munk 1954), zeta the slope of the
facet whose normal is the half vector h between the sun and the eye. Inverting it pixel by
pixel, p_i ~ L_i cos theta_v cos^4 beta / F(h.s) (constants cancel once normalised); weighting
by each pixel's area in slope space (the Jacobian of zeta over the image) and averaging over
several times gives the distribution of the slopes that glitter, whose variance
sigma_u^2 + sigma_c^2 should equal the sea's mean square slope ``mss_total``.

A pipeline's glitter is its image with the sun minus its image without it, in linear radiance
(8-bit images are first undone through the tone map, so clipped highlights stay clipped).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import cast

import numpy as np

from ..camera import pixel_rays
from ..constants import LUMA
from ..errors import SeamirrorError
from ..gl.context import get_context
from ..inputs import build_inputs
from ..pipelines import registry
from ..pipelines.base import GroundTruth
from ..polar.mapping import direction
from ..scene import Camera, Scene, Sea, Sun
from ..tonemap import srgb_decode
from ..vertex.fresnel import fresnel
from ..waves.ocean import OceanWaves


@dataclass(frozen=True)
class GlitterSetup:
    # a high sun seen from 30 m, looking straight at its mirror point through a wide square
    # view: +-50 deg around it holds facet tilts of +-25 deg (slopes +-0.47, 3.3 sigma at 7 m/s)
    sun_elevation_deg: float = 60.0
    sun_azimuth_deg: float = 0.0
    height_m: float = 30.0
    fov_deg: float = 100.0
    size: int = 96
    wind: float = 7.0
    times: tuple[float, ...] = (0.0, 1.7, 3.1)  # seconds: the average over several seas
    max_spp: int = 32  # the reference's lobe is analytic: few rays a pixel converge it


GLITTER = GlitterSetup()


def setup_for(width: int, height: int) -> GlitterSetup:
    """The glitter view for a comparison at width x height: at most GLITTER.size square, no
    larger than the comparison's shorter side (tiny comparisons stay quick)."""
    return dataclasses.replace(GLITTER, size=max(16, min(GLITTER.size, min(width, height))))


def glitter_scene(base: Scene, setup: GlitterSetup = GLITTER) -> Scene:
    s = direction(setup.sun_azimuth_deg, setup.sun_elevation_deg)
    view = s * np.array([1.0, 1.0, -1.0])  # toward the mirror point of a flat sea
    eye = np.array([0.0, 0.0, setup.height_m])
    cam = Camera(
        eye=tuple(eye),
        look_at=tuple(eye + 100.0 * view),
        fov_deg=setup.fov_deg,
        width=setup.size,
        height=setup.size,
    )
    render = dataclasses.replace(base.render, spp=min(base.render.spp, setup.max_spp))
    return dataclasses.replace(
        base,
        camera=cam,
        sun=Sun(azimuth_deg=setup.sun_azimuth_deg, elevation_deg=setup.sun_elevation_deg),
        # no whitecaps: foam lit by the sun would add a pedestal as wide as the view
        sea=Sea(wind_speed=setup.wind, foam=False),
        render=render,
    ).validate()


def inverse_filmic(y: np.ndarray) -> np.ndarray:
    """x with tonemap.filmic(x) = y (the positive root of its quadratic), y in [0, 1]."""
    y = np.clip(np.asarray(y, np.float64), 0.0, 1.0)
    a, b, c = 2.51 - 2.43 * y, 0.03 - 0.59 * y, -0.14 * y
    return (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)


def linearise(display: np.ndarray, exposure: float) -> np.ndarray:
    """8-bit display codes back to linear radiance through the one tone map."""
    codes = np.asarray(display, np.float64)[..., :3] / 255.0
    return inverse_filmic(srgb_decode(codes)) / exposure


@dataclass
class SlopeMoments:
    """Running weighted moments of the glittering slopes (over pixels and times), and the
    images' density itself for :meth:`fitted_variances` (summed over times, per pixel)."""

    w: float = 0.0
    m1: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(2))
    m2: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((2, 2)))
    density: np.ndarray | None = None  # (H, W) sum over images of p(zeta) (unnormalised)
    zeta: np.ndarray | None = None  # (H, W, 2) the pixels' facet slopes (world x, y)
    area: np.ndarray | None = None  # (H, W) their slope-space areas (0: not sea)

    def add(self, camera: Camera, sun: np.ndarray, radiance: np.ndarray) -> None:
        """Add one image's glitter: ``radiance`` (H, W) or (H, W, 3) of the sun alone."""
        lum = radiance if radiance.ndim == 2 else radiance @ np.array(LUMA)
        d = pixel_rays(camera)
        e = -d
        h = sun + e
        h /= np.linalg.norm(h, axis=-1, keepdims=True)
        zeta = -h[..., :2] / h[..., 2:3]
        # slope-space area of each pixel: |det| of the Jacobian of zeta over the pixel grid
        zy, zx = np.gradient(zeta[..., 0]), np.gradient(zeta[..., 1])
        area = np.abs(zy[1] * zx[0] - zy[0] * zx[1])
        weight = (
            np.maximum(lum, 0.0)
            * e[..., 2]
            * h[..., 2] ** 4
            / fresnel(np.sum(h * sun, axis=-1))
            * area
        )
        weight = np.where(d[..., 2] < 0, weight, 0.0)
        dens = np.where(area > 0, weight / np.maximum(area, 1e-300), 0.0)
        self.density = dens if self.density is None else self.density + dens
        self.zeta, self.area = zeta, np.where(d[..., 2] < 0, area, 0.0)
        self.w += float(weight.sum())
        self.m1 += np.einsum("ij,ijk->k", weight, zeta)
        self.m2 += np.einsum("ij,ijk,ijl->kl", weight, zeta, zeta)

    def mss(self) -> float:
        """sigma_u^2 + sigma_c^2 of the weighted slopes (about their mean); nan without any."""
        if self.w <= 0:
            return math.nan
        mean = self.m1 / self.w
        cov = self.m2 / self.w - np.outer(mean, mean)
        return float(np.trace(cov))

    def fitted_variances(self, downwind: np.ndarray, steps: int = 40) -> tuple[float, float]:
        """(sigma_u^2, sigma_c^2) along / across ``downwind`` of the Gaussian sea whose glitter,
        seen through the same view, has the weighted slope covariance the images have.

        :meth:`mss` is the covariance of the slopes the view holds: a lobe wider than the view
        (25 m/s) is clipped at its edge and reads narrow, more so along the wind. Here the
        model's density is weighed by the same pixels' slope-space areas, so it is clipped
        the same way, and its covariance is moved until its clipped moments match the images'
        (a fixed point: each step adds the difference); nan without any glitter."""
        if self.density is None or self.zeta is None or self.area is None or self.w <= 0:
            return math.nan, math.nan
        u = np.asarray(downwind, np.float64) / np.linalg.norm(downwind)
        rot = np.array([u, [-u[1], u[0]]])
        z = self.zeta @ rot.T  # wind frame
        area = self.area

        def moments(weight: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            w = weight / weight.sum()
            mean = np.einsum("ij,ijk->k", w, z)
            dz = z - mean
            return mean, np.einsum("ij,ijk,ijl->kl", w, dz, dz)

        mean_obs, cov_obs = moments(self.density * area)
        mean, cov = mean_obs.copy(), cov_obs.copy()
        for _ in range(steps):
            dz = z - mean
            q = np.einsum("ijk,kl,ijl->ij", dz, np.linalg.inv(cov), dz)
            model = np.where(area > 0, np.exp(-0.5 * q), 0.0) * area
            if model.sum() <= 0:
                return math.nan, math.nan
            m_mean, m_cov = moments(model)
            mean = mean + (mean_obs - m_mean)
            cov = cov + (cov_obs - m_cov)
            if np.linalg.det(cov) <= 0 or cov[0, 0] <= 0:
                return math.nan, math.nan
        return float(cov[0, 0]), float(cov[1, 1])


def measure(
    pipelines: list[str],
    base: Scene,
    ctx=None,
    progress=None,
    setup: GlitterSetup = GLITTER,
    reference_row: list[dict] | None = None,
) -> dict:
    """{"scene": ..., "mss_total": ..., "pipelines": [{"pipeline", "mss", "ratio"}]};
    ``reference_row`` ([the reference's row] of an earlier run) skips tracing it again."""
    ctx = ctx or get_context()
    scene = glitter_scene(base, setup)
    inputs = build_inputs(scene)
    dark_env = dataclasses.replace(inputs.env, sun_direction=None, sun_radiance=None)
    dark = dataclasses.replace(
        inputs, env=dark_env, sun_direction=None, sun_radiance=None, sun_disc=False
    )
    sun = np.asarray(inputs.sun_direction, float)
    cam = scene.camera
    if not isinstance(inputs.waves, OceanWaves):  # glitter_scene always has a wind sea
        raise SeamirrorError(
            "the glitter test needs the spectral sea (OceanWaves), "
            f"not {type(inputs.waves).__name__}"
        )
    total = float(inputs.waves.mss_total)
    spectrum = inputs.waves.spectrum
    assert spectrum is not None  # a wind sea (glitter_scene)
    downwind = np.asarray(spectrum.downwind, float)
    rows = list(reference_row or [])
    truth = registry.ground_truth().name
    for name in pipelines if reference_row else [truth, *pipelines]:
        moments = SlopeMoments()
        cls = registry.get(name)
        lit = cls(ctx, inputs)
        unlit = None if cls.ground_truth else cls(ctx, dark)
        try:
            if unlit is None:  # the ground truth: its sun image is the glitter
                ref = cast(GroundTruth, lit)
                ref.quiet = True
                glitters = (ref.trace(cam, t)[1] for t in setup.times)
            elif "sun" in getattr(cls, "debug_views", ()) and getattr(cls, "hdr", False):
                # its sun term alone, linear: the lit-minus-unlit difference would also hold
                # whatever else the sun lights (the water body's light)
                glitters = (lit.draw_linear(cam, t, debug_view="sun")[..., :3] for t in setup.times)
            else:
                glitters = (
                    linearise(lit.draw(cam, t), inputs.exposure)
                    - linearise(unlit.draw(cam, t), inputs.exposure)
                    for t in setup.times
                )
            for glitter in glitters:  # drawn lazily, one time per progress step
                moments.add(cam, sun, glitter)
                if progress is not None:
                    progress.advance()
        finally:
            lit.release()
            if unlit is not None:
                unlit.release()
        mss = moments.mss()
        along, across = moments.fitted_variances(downwind)
        rows.append(
            {
                "pipeline": name,
                "mss": mss,
                "ratio": mss / total,
                "along": along,
                "across": across,
                "cross_up": across / along,
            }
        )
    return {
        "scene": (
            f"sun {setup.sun_elevation_deg:g} deg up, {setup.wind:g} m/s, seen from "
            f"{setup.height_m:g} m through {setup.fov_deg:g} deg, "
            f"{len(setup.times)} times"
        ),
        "mss_total": total,
        "pipelines": rows,
    }
