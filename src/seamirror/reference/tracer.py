"""The reference's GL side: the surface and the sky as float textures, one full-screen draw per
sample (all pixels at once), accumulated in float targets with additive blending."""

from __future__ import annotations

import math
from dataclasses import dataclass

import moderngl
import numpy as np

from ..camera import basis
from ..constants import MAX_BANDS, OPTICS
from ..gl.context import release_framebuffer
from ..gl.shaders import program, source
from ..gl.textures import air_texture, sky_map_texture
from ..gl.uniforms import uniform
from ..polar.envmap import PolarEnvMap
from ..polar.points import without_points
from ..progress import Progress
from ..scene import Camera
from ..shading.disc import DISC_STRIPS, disc_strips, visible_solid_angle
from ..shading.foam_detail import detail_texture
from ..shading.points import pixel_centre_rays, pixel_solid_angles, point_pixels
from .surface import Surface

DETAIL_UNIT = 6  # the foam's streak texture (0 geometry, 1 bump, 2 map, 3 foam, 4 sky, 5 air)


@dataclass(frozen=True)
class TraceParams:
    # March steps before a downward ray is taken as hit where it is (it converges from above).
    max_steps: int = 400
    # The same for reflected rays, which start on the surface and climb away from it; out of
    # steps, they count as reaching the sky.
    max_steps_reflected: int = 32
    # A hit once the ray is within eps0 + eps1 * distance of the surface (metres): 0.5 mm near
    # the eye, 1 cm at 100 m, far below a pixel's footprint at this resolution.
    eps0: float = 5.0e-4
    eps1: float = 1.0e-4
    # Within relax_within * eps of the surface the safe step (which only creeps there, by the
    # steepest slope anywhere) grows relax_factor times; a step that lands below the surface
    # is bisected back to the crossing, so what is missed is a crest poking less than
    # (relax_factor - 1) * relax_within * eps above the ray.
    relax_within: float = 20.0
    relax_factor: float = 4.0
    bisect: int = 8
    # Reflected rays are traced against the sea as well (the below-horizon band where they hit).
    secondary: bool = True


TRACE = TraceParams()


def strata(spp: int) -> tuple[int, int]:
    """(nx, ny) with nx * ny = spp, as square as spp allows (nx the largest divisor <= sqrt)."""
    nx = int(math.isqrt(spp))
    while spp % nx:
        nx -= 1
    return nx, spp // nx


class Tracer:
    """Traces W x H images of one sky; ``set_surface`` gives it the sea of one time."""

    def __init__(
        self,
        ctx: moderngl.Context,
        width: int,
        height: int,
        env: PolarEnvMap,
        sun_direction: np.ndarray | None,
        sun_radiance: np.ndarray | None,
        water: np.ndarray,
        ior: float = OPTICS.water_ior,
        params: TraceParams = TRACE,
        curv: float = 0.0,
        aerial: bool = False,
        facets: bool = False,
    ) -> None:
        """``curv``: the sea on a round Earth (1 / 2R; 0 flat); ``aerial``: the air between
        the eye and the sea, from the table ``set_air`` is given; ``facets``: the residual's
        facets weighted by what the eye sees of them (projected area, Smith masking), Fresnel
        and the water's light per facet; False: every facet facing the eye alike, the water's
        light at the resolved normal's Fresnel."""
        self.ctx, self.size, self.params = ctx, (width, height), params
        self.aerial = aerial
        defines = {"CURVED": int(curv > 0.0), "AERIAL": int(aerial)}
        self.prog = program(
            ctx,
            vertex_shader=source("fullscreen.vert"),
            fragment_shader=source("reference.frag", defines),
        )
        self.air: list[moderngl.TextureArray] = []
        self.vao = ctx.vertex_array(self.prog, [])
        # radiance, sun (alpha: hit distance), the sky part (alpha: the share of rays that miss)
        self.targets = [ctx.texture((width, height), 4, dtype="f4") for _ in range(3)]
        self.sky_part: np.ndarray | None = None  # render's: (H, W, 4), the sky rays' mean
        self.fbo = ctx.framebuffer(color_attachments=self.targets)
        rad = np.ascontiguousarray(np.flipud(env.radiance), dtype=np.float32)
        self.env = ctx.texture((env.size, env.size), 3, rad.tobytes(), dtype="f4")
        self.env.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.env.repeat_x = self.env.repeat_y = False
        # the sky seen directly: without the stars (drawn as points: ``stars_into``)
        self.stars = env.stars if env.stars is not None and len(env.stars) else None
        self.env_sky = self.env
        if self.stars is not None:
            sky = without_points(env.radiance, env.k, self.stars)
            data = np.ascontiguousarray(np.flipud(sky), dtype=np.float32).tobytes()
            self.env_sky = ctx.texture((env.size, env.size), 3, data, dtype="f4")
            self.env_sky.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self.env_sky.repeat_x = self.env_sky.repeat_y = False
        self.eye_sky: moderngl.Texture | None = None  # set_sky's: the sky from the eye's height
        self._geo: moderngl.TextureArray | None = None
        self._bump: moderngl.Texture | None = None
        self._foam: moderngl.TextureArray | None = None
        self._detail: moderngl.Texture | None = None  # the foam's streaks, made with the foam
        self._set("u_foam_on", 0)
        radius = math.radians(OPTICS.sun_diameter_deg) / 2
        sun_on = sun_direction is not None and sun_radiance is not None
        s = np.asarray(sun_direction if sun_direction is not None else (0, 0, -1), float)
        self._set("u_sun", tuple(s / np.linalg.norm(s)))
        self._set("u_sun_rad", tuple(np.asarray(sun_radiance, float)) if sun_on else (0, 0, 0))
        self._set("u_sun_cos", math.cos(radius))
        # the glint's light: the mean radiance of the part above the sea horizon over its solid
        # angle; the disc itself by strips (a low sun's lower limb redder and dimmer)
        self._set("u_sun_omega", visible_solid_angle(s / np.linalg.norm(s), radius))
        strips = (
            disc_strips(env.disc_rows, sun_radiance)
            if sun_on and sun_radiance is not None
            else np.zeros((DISC_STRIPS, 3))
        )
        if "u_sun_strips" in self.prog:
            uniform(self.prog, "u_sun_strips").write(strips.astype(np.float32).tobytes())
        # a uniform disc of slope radius R/2 has variance (R/2)^2 / 4 per axis
        self._set("u_disc_sigma2", (radius / 2) ** 2 / 4)
        self._set("u_k", env.k)
        self._set("u_ior", ior)
        self._set("u_water", tuple(float(c) for c in water))
        self._set("u_facets", int(facets))
        self._set("u_max_steps", params.max_steps)
        self._set("u_max_steps2", params.max_steps_reflected)
        self._set("u_eps", (params.eps0, params.eps1))
        self._set("u_relax", (params.relax_within, params.relax_factor))
        self._set("u_bisect", params.bisect)
        self._set("u_secondary", int(params.secondary))
        self._set("u_size", (float(width), float(height)))
        # no facet lattice until set_facets: the lobe everywhere (the far hand-over)
        self._set("u_facet", (1.0, 1.0, -1001.0, -1000.0))
        self._set("u_wind", (0.0, 1.0))
        self._set("u_curv", float(curv))
        self.surface: Surface | None = None

    def _set(self, name: str, value) -> None:
        if name in self.prog:
            uniform(self.prog, name).value = value

    def _set_array(self, name: str, values) -> None:
        if name in self.prog:
            a = np.zeros(MAX_BANDS, np.float32)
            a[: len(values)] = values
            uniform(self.prog, name).write(a.tobytes())

    def set_foam(self, fields: list[np.ndarray] | None, uniforms: dict | None = None) -> None:
        """The foam field of the surface's time: per cascade (n, n, 4) float32 channels of the
        Jacobian term (``shading.foam.FoamField.fields``) and foam.glsl's uniforms; None: no
        foam."""
        if self._foam is not None:
            self._foam.release()
            self._foam = None
        if not fields:
            self._set("u_foam_on", 0)
            return
        n = fields[0].shape[0]
        data = np.ascontiguousarray(np.stack(fields), np.float32)
        self._foam = self.ctx.texture_array((n, n, len(fields)), 4, data.tobytes(), dtype="f4")
        self._foam.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self._set_array("u_foam_half", [0.5 / f.shape[0] for f in fields])
        if self._detail is None:
            streaks = detail_texture()
            self._detail = self.ctx.texture(streaks.shape[::-1], 1, streaks.tobytes())
            self._detail.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self._detail.repeat_x = self._detail.repeat_y = True
        for name, value in (uniforms or {}).items():
            self._set(name, value)
        self._set("u_foam_on", 1)

    def set_facets(self, uniforms: dict) -> None:
        """The residual's facet lattice (``shading.sparkle.sparkle_uniforms``) and its slope
        variance along / across the wind (``u_res``, ``u_wind``)."""
        for name, value in uniforms.items():
            self._set(name, value)

    def set_sky(self, radiance: np.ndarray | None) -> None:
        """The map (n, n, 3) float32 the rays that miss the sea read instead of the scene's:
        the sky seen from the eye's height (reflected rays keep the scene's, the sky from the
        sea); None: back to the scene's. Stars stay points (``stars_into``)."""
        if self.eye_sky is not None:
            self.eye_sky.release()
            self.eye_sky = None
        if radiance is None:
            return
        self.eye_sky = sky_map_texture(self.ctx, radiance)

    def set_crest(self, uniforms: dict) -> None:
        """crest.glsl's uniforms (``water.crest.crest_uniforms``): the sun through crests."""
        for name, value in uniforms.items():
            self._set(name, value)

    def set_air(self, transmittance: np.ndarray, inscatter: np.ndarray, uniforms: dict) -> None:
        """Upload one aerial-perspective table (``sky.aerial.AerialTable``'s T and L_in, rows
        from the eye) and aerial.glsl's uniforms: the same lookup as the modern pipeline's."""
        for tex in self.air:
            tex.release()
        self.air = [air_texture(self.ctx, transmittance, inscatter)]
        for name, value in uniforms.items():
            self._set(name, value)

    def set_surface(self, surface: Surface) -> None:
        """Upload the sea of one time (every band's exact samples) and its step bounds."""
        ctx = self.ctx
        for tex in (self._geo, self._bump):
            if tex is not None:
                tex.release()
        geo = surface.geometry
        if len(geo) > MAX_BANDS - 1:
            raise ValueError(f"at most {MAX_BANDS - 1} geometry bands, not {len(geo)}")
        if geo:
            m = geo[0].size
            if any(b.size != m for b in geo):
                raise ValueError("geometry bands must share one grid size")
            layers = np.stack([np.stack([b.fields[..., :4], b.fields[..., 4:8]]) for b in geo])
            data = np.ascontiguousarray(layers.reshape(-1, m, m, 4), np.float32)
            geo_tex = ctx.texture_array((m, m, data.shape[0]), 4, data.tobytes(), dtype="f4")
        else:
            geo_tex = ctx.texture_array((1, 1, 2), 4, np.zeros(8, np.float32).tobytes(), dtype="f4")
        if surface.bump is not None:
            b = surface.bump
            data = np.ascontiguousarray(b.fields[..., :3], np.float32)
            bump_tex = ctx.texture((b.size, b.size), 3, data.tobytes(), dtype="f4")
        else:
            bump_tex = ctx.texture((1, 1), 3, np.zeros(3, np.float32).tobytes(), dtype="f4")
        self._geo, self._bump = geo_tex, bump_tex
        for tex in (geo_tex, bump_tex):
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = True
        self._set("u_ncas", len(geo))
        self._set_array("u_tile", [b.tile_m for b in geo])
        self._set_array("u_half", [0.5 / b.size for b in geo])
        self._set("u_has_bump", int(surface.bump is not None))
        if surface.bump is not None:
            self._set("u_bump_tile", surface.bump.tile_m)
            self._set("u_bump_half", 0.5 / surface.bump.size)
        self._set("u_chop", float(surface.choppiness))
        self._set("u_chop_iter", int(surface.chop_iterations))
        two_a, lip = surface.lipschitz_bounds()
        keep = two_a > 0
        two_a, lip = two_a[keep], lip[keep]
        with np.errstate(divide="ignore"):
            order = np.argsort(np.where(lip > 0, two_a / np.maximum(lip, 1e-300), np.inf))
        self._set("u_nb", int(len(order)))
        self._set_array("u_two_a", two_a[order])
        self._set_array("u_lip", lip[order])
        self._set("u_hmax", surface.max_height)
        self._set("u_sigma2", surface.mss_residual / 2)
        self._set("u_res", (surface.mss_residual / 2, surface.mss_residual / 2))
        self.surface = surface

    def render(
        self,
        camera: Camera,
        spp: int,
        seed: int = 0,
        jitter: bool = True,
        progress: Progress | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(radiance (H, W, 3), sun (H, W, 3), mean hit distance (H, W)), rows from the top:
        the mean of ``spp`` stratified jittered samples per pixel (a box filter). ``sky_part``
        holds the rays that missed the sea: their radiance's share of the mean, and the share
        of rays that missed (alpha)."""
        if self.surface is None or self._geo is None or self._bump is None:
            raise RuntimeError("set_surface first")
        if (camera.width, camera.height) != self.size:
            raise ValueError(f"camera is {camera.width}x{camera.height}, tracer {self.size}")
        f, r, u = basis(camera)
        ty = math.tan(math.radians(camera.fov_deg) / 2)
        for name, v in (("u_eye", camera.eye), ("u_fwd", f), ("u_right", r), ("u_up", u)):
            self._set(name, tuple(float(c) for c in v))
        self._set("u_tan", (ty * camera.width / camera.height, ty))
        self._set("u_pixel_angle", math.radians(camera.fov_deg) / camera.height)  # as modern's
        self._set("u_strata", strata(spp))
        self._set("u_seed", int(seed) & 0xFFFFFFFF)
        self._set("u_jitter", int(jitter))
        self._geo.use(0)
        self._bump.use(1)
        self.env.use(2)
        (self.eye_sky if self.eye_sky is not None else self.env_sky).use(4)
        self._set("u_geo", 0)
        self._set("u_bump", 1)
        self._set("u_env", 2)
        self._set("u_env_sky", 4)
        if self._foam is not None:
            self._foam.use(3)
            self._set("u_foam_tex", 3)
        if self._detail is not None:
            self._detail.use(DETAIL_UNIT)
        # always: a sampler left on unit 0 would share it with u_geo's other type (no draw)
        self._set("u_foam_detail", DETAIL_UNIT)
        if self.aerial and not self.air:
            raise RuntimeError("Tracer.set_air must run before render with aerial")
        for tex in self.air:
            tex.use(5)  # 4 is the sky without its stars
            self._set("u_air_tables", 5)
        ctx = self.ctx
        self.fbo.use()
        self.fbo.viewport = (0, 0, *self.size)
        self.fbo.clear(0.0, 0.0, 0.0, 0.0)
        ctx.enable(moderngl.BLEND)
        ctx.blend_equation = (moderngl.FUNC_ADD, moderngl.FUNC_ADD)  # RGB and alpha
        ctx.blend_func = (moderngl.ONE, moderngl.ONE)
        try:
            for i in range(spp):
                self._set("u_sample", i)
                self.vao.render(moderngl.TRIANGLES, vertices=3)
                if progress is not None:
                    ctx.finish()
                    progress.advance()
        finally:
            ctx.disable(moderngl.BLEND)
            # moderngl.DEFAULT_BLENDING, spelt out: its stub types the pair as one int
            ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA)
        w, h = self.size
        out = [
            np.flipud(
                np.frombuffer(
                    self.fbo.read(attachment=a, components=4, dtype="f4"), np.float32
                ).reshape(h, w, 4)
            )
            / spp
            for a in (0, 1, 2)
        ]
        # the rays that missed the sea: their radiance summed over spp and their share
        self.sky_part = np.ascontiguousarray(out[2])
        return (
            np.ascontiguousarray(out[0][..., :3]),
            np.ascontiguousarray(out[1][..., :3]),
            np.ascontiguousarray(out[1][..., 3]),
        )

    def stars_into(self, camera: Camera, radiance: np.ndarray, distance: np.ndarray) -> None:
        """Add the sky's stars to a traced linear frame in place, each in the one pixel its
        direction falls in (``shading.points``), where that pixel is all sky (mean hit
        distance 0): its energy over the pixel's solid angle."""
        if self.stars is None:
            return
        rows, cols, energy = point_pixels(camera, self.stars)
        sky = distance[rows, cols] == 0.0
        rows, cols, energy = rows[sky], cols[sky], energy[sky]
        omega = pixel_solid_angles(camera, pixel_centre_rays(camera, rows, cols))
        radiance[rows, cols] += (energy / omega[:, None]).astype(radiance.dtype)

    def release(self) -> None:
        for obj in (
            *self.air,
            self._geo,
            self._bump,
            self._foam,
            self._detail,
            self.env,
            self.env_sky if self.env_sky is not self.env else None,
            self.eye_sky,
            self.vao,
            self.prog,
            *self.targets,
        ):
            if obj is not None:
                obj.release()
        release_framebuffer(self.fbo)
