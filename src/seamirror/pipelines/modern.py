"""The modern pipeline: per pixel, linear HDR, tone-mapped once on the GPU.

Per frame the CPU only synthesises the wave bands at time t (FFT) and uploads them: the
cascades' heights and every band's slope moments (s_u, s_c, s_u^2, s_c^2, wind frame). The
GPU builds the projected grid, lifts it by the heights, and at every pixel reads the moments at
the pixel's footprint: their mean is the resolved normal, E[s^2] - E[s]^2 plus the
residual beyond the bump band is the unresolved slope variance that widens the sun's facet
lobe and filters the sky lookup. The polar map is a float texture uploaded once.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ..constants import OPTICS
from ..errors import SeamirrorError
from ..gl.views import MODERN_VIEWS
from ..polar.points import without_points
from ..scene import Camera
from ..sea.earth import sea_ray
from ..sea.gpu_grid import GridFrame, grid_frame
from ..shading import foam_detail
from ..shading.circumsolar import circumsolar_rings, no_rings
from ..shading.disc import (
    DISC_STRIPS,
    disc_strips,
    display_radiance,
    lit_radiance,
    sky_behind,
    sky_hold,
    visible_solid_angle,
)
from ..shading.foam import FoamField, foam_light, foam_lights, whitecapping
from ..shading.glint import disc_solid_angle, lambda_of
from ..shading.moments import SLOPE_RANGE, encode_moments, mip_chain, slope_moments
from ..shading.sparkle import LOBE_ONLY, SPARKLE, sparkle_uniforms
from ..shading.water import sky_cosine_mean
from ..sky.environment import eye_sky, eye_sky_applies, eye_sky_bracket
from ..water.crest import crest_uniforms
from ..water.model import water_light
from ..waves.ocean import OceanWaves
from .air import AirModel, air_uniforms
from .base import Option, Pipeline, SceneInputs

if TYPE_CHECKING:  # (moderngl: declaring a pipeline, and listing it for --help, loads no GL)
    import moderngl

    from ..waves.layout import Band
    from ..waves.model import WaveModel

GEOMETRY_FIELDS = ("h", "hx", "hy")
# cascades whose shortest wave is at least this long (a long swell's) are resolved by the grid
# wherever it is finer than a quarter of them: the sea pass reads their slopes from the grid
# points (grid_stats.frag) in one texel, not one texture a cascade
GRID_WAVE_M = 100.0


def grid_cascades(waves: OceanWaves | None) -> int:
    """How many of the coarsest cascades the grid carries (their shortest wave >= GRID_WAVE_M);
    none for a calm sea. At the defaults (7 m/s, no swell) none: a swell adds them."""
    if waves is None or waves.spectrum is None or waves.flat:
        return 0
    n = 0
    for band in waves.cascades:
        if 2 * math.pi / band.k_hi < GRID_WAVE_M:
            break
        n += 1
    return n


def grid_band_stats(waves: OceanWaves, count: int) -> tuple[tuple[float, float], float]:
    """The slope variance (along, across the wind) of the ``count`` coarsest cascades, as the
    spectrum gives it, and half their slope-weighted mean square wavenumber: the variance a
    footprint f removes from them is about var (1 - exp(-k2 f^2))."""
    if count == 0 or waves.spectrum is None:
        return (0.0, 0.0), 0.0
    along, across = waves.spectrum.band_slope_split(0.0, waves.cascades[count - 1].k_hi)
    k2w = w = 0.0
    for synth in waves._synths[:count]:
        power = synth.k**2 * (np.abs(synth._h0) ** 2 + np.abs(synth._h0m) ** 2)
        k2w += float(np.sum(power * synth.k**2))
        w += float(np.sum(power))
    return (float(along), float(across)), 0.5 * k2w / max(w, 1e-30)


class BandData:
    """What the band textures hold at one time: cascade heights, and every band's slope moments
    as 8-bit codes, all mip levels (see ``shading.moments``)."""

    def __init__(
        self, waves: OceanWaves | None, foam: FoamField | None = None, grid_bands: int = 0
    ) -> None:
        self.waves = waves
        self.foam = foam
        # the coarsest cascades, whose slopes the grid pass takes from their heights: no codes
        self.grid_bands = grid_bands
        self.bands: list[tuple[float, float, float]] = []
        self.bump: tuple[float, float, float] = (0.0, 1.0, 1.0)
        if waves is None or waves.spectrum is None:  # a calm sea
            return
        spectrum = waves.spectrum

        def coded(b: Band) -> tuple[float, float, float]:
            # the codes' slope range per band and axis, from the band's expected slopes
            along, across = spectrum.band_slope_split(b.k_lo, b.k_hi)
            assert b.tile_m is not None  # synthesised bands have a tile
            return b.tile_m, SLOPE_RANGE * math.sqrt(along), SLOPE_RANGE * math.sqrt(across)

        self.bands = [coded(b) for b in waves.cascades]
        self.bump = coded(waves.bump)

    def arrays(self, t: float) -> tuple:
        """The arguments of ``ModernRenderer.set_bands`` at time t (a calm sea: one flat texel
        of each and no bands)."""
        waves = self.waves
        if not self.bands or waves is None or waves.spectrum is None:
            flat = [np.array([[[128, 128, 0, 0]]], np.uint8)]
            return (
                np.zeros((1, 1, 1), np.float32),
                [flat[0][None]],
                flat,
                [],
                (0.0, 1.0, 1.0),
                None,
                None,
            )
        tiles = waves.band_tiles(t, GEOMETRY_FIELDS)
        wind = waves.spectrum.downwind
        heights = np.stack([b.fields["h"] for b in tiles[:-1]])
        g = self.grid_bands
        per_band = [
            _encoded_levels(slope_moments(b.fields["hx"], b.fields["hy"], wind), scale[1:])
            for b, scale in zip(tiles[g:], [*self.bands[g:], self.bump], strict=True)
        ]
        cascades = [np.stack(levels) for levels in zip(*per_band[:-1], strict=True)]
        foam = None if self.foam is None else self.foam.layers(t)
        # the grid's cascades: their spectral slopes (the tiles' hx, hy), which the grid pass
        # reads in one fetch a cascade
        slopes = (
            np.stack([np.stack([b.fields["hx"], b.fields["hy"]], axis=-1) for b in tiles[:g]])
            if g
            else None
        )
        return heights, cascades, per_band[-1], self.bands, self.bump, foam, slopes


def _encoded_levels(moments: np.ndarray, scale) -> list[np.ndarray]:
    """Every mip level of one band's moments as 8-bit codes (encoded in one pass)."""
    levels = mip_chain(moments)
    codes = encode_moments(np.concatenate([lv.reshape(-1, 4) for lv in levels]), scale)
    out, start = [], 0
    for lv in levels:
        n = lv.shape[0] * lv.shape[1]
        out.append(codes[start : start + n].reshape(lv.shape))
        start += n
    return out


def wind_variances(
    waves: OceanWaves | None,
) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
    """(downwind unit, residual variance along/across, whole sea's variance along/across)."""
    if waves is None or waves.spectrum is None:  # a calm sea
        return (0.0, 1.0), (0.0, 0.0), (0.0, 0.0)
    dx, dy = waves.spectrum.downwind
    wind = (float(dx), float(dy))
    res_along, res_across = waves.residual_split
    res = (float(res_along), float(res_across))
    # the whole sea: the spectrum's split scaled to the synthesised bands' total
    along, across = waves.spectrum.band_slope_split(0.0)
    scale = waves.mss_total / (along + across)
    return wind, res, (along * scale, across * scale)


def ocean_waves(waves: WaveModel | None) -> OceanWaves | None:
    """``waves`` as the spectral sea this pipeline reads bands from (None: a calm mirror)."""
    if waves is not None and not isinstance(waves, OceanWaves):
        raise SeamirrorError(
            f"the modern pipeline draws the spectral sea (OceanWaves), not a {type(waves).__name__}"
        )
    return waves


class ModernPipeline(Pipeline, name="modern"):
    """Per pixel, linear HDR, tone-mapped once on the GPU (the default).

    Per frame the CPU synthesises the wave bands at time t and uploads them; the GPU builds the
    projected grid, lifts it by the cascades' heights, and shades every pixel from the slope
    moments at its footprint: their mean is the resolved normal, their variance (with the
    residual beyond the bump band) widens the sun's facet lobe and filters the sky lookup.
    ``-o FILE.exr`` writes the linear radiance before exposure and the tone map.
    """

    surface = "mesh"  # the cascade heights the GPU mesh reads, no displacement
    hdr = True
    debug_views = tuple(MODERN_VIEWS)
    options = (
        Option(
            "sparkles",
            "--no-sparkles",
            "the glitter as the Cox-Munk lobe alone, without the facet lattice's sparkles and "
            "the circumsolar rings",
            {"action": "store_const", "const": False},
        ),
    )

    def __init__(self, ctx: moderngl.Context, inputs: SceneInputs, prepared: None = None) -> None:
        # GL loads with the first pipeline built, not when its class is declared and listed
        from ..gl.modern import ModernRenderer

        self.inputs = inputs
        scene = inputs.scene
        env = inputs.env
        cam = scene.camera
        waves = ocean_waves(inputs.waves)
        calm = waves is None or waves.flat
        # whitecaps need a choppy wind sea: a calm or displacement-free sea never folds
        self.foam = (
            FoamField(waves)
            if scene.sea.foam
            and waves is not None
            and not calm
            and waves.choppiness != 0.0
            and whitecapping(waves)
            else None
        )
        self.grid_bands = grid_cascades(waves)
        self.air = AirModel(scene)  # the round Earth and the air between eye and sea
        # a wind sea reflects the sky around an analytic sun through its facet lobe, not the
        # map's mips (shading/circumsolar.py): the map it reflects goes without it
        drawn = inputs.sun_disc and inputs.sun_direction is not None
        self.sparkles = scene.render.sparkles  # a build option: a new value rebuilds
        self.circumsolar = (
            circumsolar_rings(env.radiance, env.k, np.asarray(inputs.sun_direction))
            if drawn and inputs.sun_radiance is not None and not calm and self.sparkles
            else no_rings(env.radiance)
        )
        self.renderer = ModernRenderer(
            ctx,
            cam.width,
            cam.height,
            self.circumsolar.radiance,
            env.k,
            scene.render.grid,
            mirror=calm,
            foam=self.foam is not None,
            grid_bands=self.grid_bands,
            curved=self.air.curv > 0.0,
            aerial=self.air.aerial,
            # the sky's stars as points from a map without them (the sea reflects the map's)
            sky_env=without_points(env.radiance, env.k, env.stars),
            stars=env.stars,
            facets=scene.sea.facet_fresnel,
        )
        self._air_height: float | None = None
        self._sky_bracket: tuple[int, float] | None = None  # the eye's sky (environment)
        # the disc's own size: at night the moon's, for its image in the sky and its glitter
        radius = inputs.disc_radius or OPTICS.sun_radius_rad
        sun, sun_radiance = inputs.sun_direction, inputs.sun_radiance
        if not inputs.sun_disc:
            sun = sun_radiance = None  # no analytic disc: the sun, if any, is in the map
        wind, residual, total = wind_variances(waves)
        self.water = water_light(
            scene.sea, env.radiance, env.k, sun, sun_radiance, disc_solid_angle(radius)
        )
        self.shading = {
            "u_sun": (0.0, 0.0, 1.0, 0.0),
            "u_sun_radiance": (0.0, 0.0, 0.0),
            "u_sun_solid": disc_solid_angle(radius),
            "u_water": tuple(float(c) for c in self.water),
            "u_wind": wind,
            "u_residual": residual,
            "u_var_total": total,
            "u_lambda_sun": 0.0,
            "u_lit_from": (0.0, 0.0, 1.0, 0.0),
            "u_disc_strips": np.zeros((DISC_STRIPS, 3)),
            "u_disc_display": np.zeros((DISC_STRIPS, 3)),
            "u_disc_behind": 1.0,
            "u_sky_hold": sky_hold(inputs.exposure),
            "u_ior": OPTICS.water_ior,
            # no facets (a calm sea): the far hand-over everywhere
            "u_facet": (1.0, 1.0, -1001.0, -1000.0),
            "u_facet_origin": (0.0, 0.0),
            "u_facet_tile": (0, 0),
            "u_facet_salt": 0,
            "u_foam_far": (0.0, 0.0),
            **self.circumsolar.uniforms(),
        }
        if self.grid_bands and waves is not None:
            grid_var, grid_k2 = grid_band_stats(waves, self.grid_bands)
            self.shading["u_grid_var"], self.shading["u_grid_k2"] = grid_var, grid_k2
        if sun is not None and sun_radiance is not None:  # the disc is drawn
            self.shading["u_sun"] = (*(float(c) for c in sun), radius)
            # the glitter takes the whole disc's mean radiance (its energy); the sky draws the
            # lit part, a crescent as bright as that energy over its area, and the display
            # image the same held at the shoulder so its hue survives the tone curve
            self.shading["u_sun_radiance"] = tuple(float(c) for c in sun_radiance)
            # ... over the part of the disc above the sea horizon (its mean radiance's)
            self.shading["u_sun_solid"] = visible_solid_angle(sun, radius)
            lit_from = inputs.disc_lit_from
            lit = lit_radiance(sun_radiance, np.asarray(sun), lit_from)
            # by strips: a low sun's lower limb redder and dimmer (the moon: one radiance)
            strips = disc_strips(env.disc_rows if lit_from is None else None, lit)
            self.shading["u_disc_strips"] = strips
            self.shading["u_disc_display"] = np.stack(
                [display_radiance(x, inputs.exposure) for x in strips]
            )
            self.shading["u_disc_behind"] = sky_behind(sun_radiance, env.radiance, sun, env.k)
            if lit_from is not None:
                self.shading["u_lit_from"] = (*(float(c) for c in lit_from), 1.0)
            if not calm:
                self.shading["u_lambda_sun"] = float(
                    lambda_of(np.asarray(sun), np.asarray(wind), np.asarray(total))
                )
        # the sun through backlit crests (case-1 water, a wind sea, the analytic disc)
        self.shading.update(
            crest_uniforms(
                scene.sea,
                None if calm or waves is None or waves.spectrum is None else waves.spectrum.k_p,
                sun_radiance if sun is not None else None,
                self.shading["u_sun_solid"],
            )
        )
        if self.foam is not None:
            on = sun is not None and sun_radiance is not None
            light = (
                self.foam.params.albedo,
                sun_radiance if on else None,
                visible_solid_angle(sun, radius) if on else disc_solid_angle(radius),
                sun if on else None,
                sky_cosine_mean(env.radiance[..., :3], env.k),
            )
            self.shading.update(self.foam.uniforms(foam_light(*light)))
            self.shading.update(foam_lights(*light))  # each pixel's, through its normal
        self._waves = waves
        self.reach = 0.0 if waves is None else waves.max_displacement
        self._t: float | None = None
        self.band_data = BandData(waves, self.foam, self.grid_bands)
        if calm:
            self._upload(0.0)

    def adopt(self, old: Pipeline) -> None:
        """Take over the programs ``old`` (the pipeline this one replaces, released next)
        compiled: the session's rebuild for a new scene then compiles nothing it had."""
        if isinstance(old, ModernPipeline):
            self.renderer.adopt_programs(old.renderer)

    @property
    def whitecaps(self) -> bool:
        """Whether this sea draws whitecaps (without, the ``foam`` view is 0 on the sea)."""
        return self.renderer.foam

    @property
    def env_uploads(self) -> int:
        return self.renderer.env_uploads

    def _upload(self, t: float) -> None:
        if self._t == t:
            return
        self.renderer.set_bands(*self.band_data.arrays(t))
        self._t = t

    def grid(self, camera: Camera) -> GridFrame:
        return grid_frame(camera, self.reach, curv=self.air.curv)

    def _upload_air(self, camera: Camera) -> None:
        table = self.air.table(camera.eye[2])
        if table is not None and self._air_height != camera.eye[2]:
            self.renderer.set_air(table.transmittance, table.inscatter, air_uniforms(table))
            self._air_height = camera.eye[2]
        # the sky the eye sees directly: from its own height (None: the sea-level map)
        scene = self.inputs.scene
        bracket = eye_sky_bracket(camera.eye[2]) if eye_sky_applies(scene.sky) else None
        if bracket != self._sky_bracket:
            self.renderer.set_sky(eye_sky(scene.sun, scene.sky, camera.eye[2]))
            self._sky_bracket = bracket

    def _draw(self, camera: Camera, t: float, view: str | None, linear: bool) -> np.ndarray:
        if self._waves is not None and not self._waves.flat:
            self._upload(t)
            params = SPARKLE if self.sparkles else LOBE_ONLY
            self.shading.update(
                sparkle_uniforms(self._waves, camera.eye, t, self._waves.seed, params)
            )
            if self.foam is not None:  # the foam's streaks where the eye is, drifted to t
                shift = foam_detail.drift_offset(self.foam.drift, t, self._waves.period)
                wind = self.shading["u_wind"]
                self.shading.update(foam_detail.uniforms(camera.eye[:2], wind, shift))
        self._upload_air(camera)
        return self.renderer.draw(
            camera,
            self.grid(camera),
            self.shading,
            view=view,
            exposure=self.inputs.exposure,
            linear=linear,
        )

    def draw(
        self, camera: Camera, t: float, debug_view: str | None = None, **options: Any
    ) -> np.ndarray:
        self.refuse_options(options)  # classic's last_pass, sky, merged mean nothing here
        return self._draw(camera, t, debug_view, linear=False)

    def draw_linear(self, camera: Camera, t: float, debug_view: str | None = None) -> np.ndarray:
        return self._draw(camera, t, debug_view, linear=True)

    def sea_distance(self, camera: Camera) -> np.ndarray:
        """(H, W) float32 metres from the eye to the sea along each pixel's centre ray, as the
        last draw's sea pass took it (modern_sea.frag): the mesh's point where it drew, below
        the horizon elsewhere the mean surface's (the plane, or the round Earth's); 0 where the
        pixel is sky."""
        from ..camera import ndc_rays

        t = self.renderer.read_distance()
        # the mean surface only where the mesh left a pixel (about half: the sky's), the
        # rays through those pixels' centres as ``camera.pixel_rays`` makes them
        rows, cols = np.nonzero(~(t > 0.0))
        x = (np.arange(camera.width) + 0.5) / camera.width * 2.0 - 1.0
        y = 1.0 - (np.arange(camera.height) + 0.5) / camera.height * 2.0
        d = ndc_rays(camera, x[cols], y[rows])
        d = d / np.linalg.norm(d, axis=-1, keepdims=True)
        if self.air.curv > 0.0:
            plane = sea_ray(d, camera.eye[2], self.air.curv)
        else:
            below = d[..., 2] < 0.0
            with np.errstate(divide="ignore", invalid="ignore"):
                plane = np.where(below, camera.eye[2] / -d[..., 2], 0.0)
        out = t.astype(np.float64)
        out[rows, cols] = plane
        return out.astype(np.float32)

    def release(self) -> None:
        self.renderer.release()
