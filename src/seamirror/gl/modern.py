"""GL objects of the modern pipeline: one sea pass per pixel in linear HDR, tone-mapped on the GPU.

Order: the sea mesh (projected grid and heights in the vertex shader) writes each pixel's
distance to the sea; one screen pass, from the bottom row to just above the horizon, shades
the sea at those points (and, below the horizon where the mesh left a pixel empty, where the
pixel's ray meets the mean plane), discards the sky and writes depth; the sky fills what it
discarded. ``draw_linear`` renders into an RGBA32F frame and reads it back (a float readback
costs ~80 ms at 720p on llvmpipe); ``draw`` runs the same passes with the tone map applied at
the end of each fragment (tonemap.glsl, the twin of tonemap.py) into RGBA8 and reads that:
the same arithmetic as a separate tone-map pass, without writing and reading the float frame
(~10 ms a frame at 720p on llvmpipe).
Shading after the mesh, not in it, matters on llvmpipe: small triangles would shade every
partly covered block of pixels with the costly shader.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from ..camera import basis, view_projection
from ..constants import MAX_BANDS
from ..scene import Camera
from ..sea.gpu_grid import GridFrame, static_grid
from ..sea.mesh import grid_indices
from ..shading.facets import facet_table
from ..shading.foam_detail import detail_texture
from ..shading.points import pixel_centre_rays, point_pixels
from .context import release_framebuffer
from .shaders import program, source
from .textures import air_texture, sky_map_texture
from .uniforms import set_depth, uniform
from .views import MODERN_VIEWS

MOMENT_UNIT = 6  # texture units: 1 bump moments, 2 map, 3 heights, 4 distances, 5 facets
FACET_UNIT = 5  # the averaged-Fresnel table (shading.facets)
# the foam (shaders/foam.glsl): the cascades' Jacobian channels and their squares (read by the
# grid pass), and the grid points' statistics (grid_stats.frag, read by the sea pass)
FOAM_A_UNIT = MOMENT_UNIT + MAX_BANDS  # cascade i's a on FOAM_A_UNIT + i, a^2 on + MAX_BANDS
GRID_UNIT = FOAM_A_UNIT + 2 * MAX_BANDS
# the grid's cascades' slopes (grid_slope.glsl), read by the grid pass only: the first moment
# unit, which no pass uses when the grid carries a cascade (the moments start past them)
GRID_SLOPE_UNIT = MOMENT_UNIT
# the sea pass reads no foam channel: the foam's streak texture (foam_detail.glsl) takes the
# first channel's unit once the grid pass is done
DETAIL_UNIT = FOAM_A_UNIT
AIR_UNITS = {"u_air_tables": 0}  # aerial.glsl's tables (the one unit the rest leaves free)
SEA_DEPTH = -1.0  # NDC depth the sea pass writes: in front of the sky
SKY_DEPTH = 1.0 - 1.2e-7  # just in front of the clear value 1.0 (24-bit depth)
STAR_DEPTH = 0.999  # the stars' points: behind the sea, clear of the cleared 1.0 in 24 bits
SKY_MARGIN_ROWS = 2.0  # the sky pass starts this many rows below the horizon
HORIZON_ROWS = 1.5  # the horizon pass covers this many rows either side of the horizon
TONE_VIEWS = (None, "sun")  # through exposure and the tone map; other views are raw values
# bilinear within the nearest mip level for the bands and the map: LEAN's bookkeeping holds under
# any convex filter, and on llvmpipe trilinear costs ~14 ms of CPU a 720p frame more
BAND_FILTER = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
PROGRAMS_KEPT = 48  # program variants a renderer keeps from those before it (adopt_programs)


def view_index(view: str | None) -> int:
    """The VIEW define of the modern shaders: 0 the image, else the view's number."""
    return 0 if view is None else MODERN_VIEWS[view]


def grid_uv_axes(grid: GridFrame, size: tuple[int, int]) -> tuple[tuple, tuple]:
    """(A, B) of grid.glsl's grid_uv: the grid texture's coordinates of a rest point p are
    (p.A, p.B) / p.forward. grid_of gives g = (p.right / tan_x - x0 p.forward) / (x1 - x0)
    over p.forward (and likewise in y); the texel of point i sits at (i + 1/2) / size."""
    fwd = np.asarray(grid.forward, np.float64)
    x0, x1, y0, y1 = grid.extent
    axes = []
    for side, tan, a, b, n in (
        (grid.right, grid.tan_xy[0], x0, x1, size[0]),
        (grid.up, grid.tan_xy[1], y0, y1, size[1]),
    ):
        g = (np.asarray(side, np.float64) / tan - a * fwd) / (b - a)
        axes.append(tuple(float(c) for c in g * (n - 1) / n + fwd * 0.5 / n))
    return axes[0], axes[1]


def _pairs(values, count: int) -> bytes:
    a = np.zeros((count, 2), np.float32)
    if values:  # the linker keeps an array up to its last element used: ``count`` of them
        a[: min(len(values), count)] = values[:count]
    return a.tobytes()


def _zero_uniforms(prog: moderngl.Program) -> None:
    for name in prog:
        member = prog[name]
        if isinstance(member, moderngl.Uniform):
            member.write(bytes(member.array_length * member.element_size))  # type: ignore[attr-defined]


class ModernRenderer:
    """HDR framebuffer, the map as a float texture (uploaded once), band textures per frame."""

    def __init__(
        self,
        ctx: moderngl.Context,
        width: int,
        height: int,
        env: np.ndarray,
        k: float,
        grid: tuple[int, int],
        mirror: bool = False,
        foam: bool = False,
        grid_bands: int = 0,
        curved: bool = False,
        aerial: bool = False,
        sky_env: np.ndarray | None = None,
        stars: np.ndarray | None = None,
        facets: bool = False,
    ) -> None:
        """``mirror``: a calm sea (no slopes at all), whose sun image is the disc itself;
        ``foam``: whitecaps from the Jacobian channels ``set_bands`` is given;
        ``grid_bands``: the coarsest cascades whose slopes the sea pass reads from the grid
        points (grid_stats.frag) instead of one texture each per pixel; ``curved``: the
        sea on a round Earth (the frame's ``GridFrame.curv``); ``aerial``: the air between the
        eye and the sea, from the table ``set_air`` is given; ``sky_env``: the map the sky pass
        reads where it differs from ``env`` (without the ``stars``, (M, 6) directions and
        energies, which it draws as points, one pixel each); ``facets``: Fresnel and the
        reflected sky averaged over the unresolved facets (a wind sea)."""
        self.ctx, self.size, self.k, self.mirror = ctx, (width, height), k, mirror
        self.curved, self.aerial = curved, aerial
        self.air: list[moderngl.TextureArray] = []  # T and L_in (aerial.glsl), once set_air ran
        self.air_uniforms: dict = {}
        self.facets: moderngl.Texture | None = None
        if facets and not mirror:
            table = facet_table()
            self.facets = ctx.texture(table.shape[1::-1], 2, table.tobytes(), dtype="f4")
            self.facets.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self.facets.repeat_x = self.facets.repeat_y = False
        self.foam = foam and not mirror
        self.grid_bands = 0 if mirror else int(grid_bands)
        self.foam_layers: list[moderngl.Texture] = []  # a per cascade, then a^2 per cascade
        self.foam_texels = 1.0
        self.foam_detail: moderngl.Texture | None = None  # the streaks, made once
        if self.foam:
            streaks = detail_texture()
            self.foam_detail = ctx.texture(streaks.shape[::-1], 1, streaks.tobytes())
            self.foam_detail.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self.foam_detail.repeat_x = self.foam_detail.repeat_y = True
        self.depth = ctx.depth_renderbuffer((width, height))
        # the distance to the sea; with coarse cascades also their mean slope and the share of
        # their variance resolved (modern_position.frag) in a second target, which is never
        # cleared: the sea pass reads it only where the mesh drew (on llvmpipe a clear of an
        # RGBA32F frame costs 4x one of R32F, ~3 ms at 720p)
        self.distance = ctx.texture((width, height), 1, dtype="f4")
        self.mesh_slope = ctx.texture((width, height), 4, dtype="f4") if self.grid_bands else None
        self.hdr = ctx.texture((width, height), 4, dtype="f4")
        for tex in (self.distance, self.hdr, self.mesh_slope):
            if tex is not None:
                tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.fbo_clear = ctx.framebuffer([self.distance], self.depth)
        self.fbo_distance = (
            ctx.framebuffer([self.distance, self.mesh_slope], self.depth)
            if self.mesh_slope is not None
            else self.fbo_clear
        )
        self.fbo = ctx.framebuffer([self.hdr], self.depth)
        self.ldr_colour = ctx.renderbuffer((width, height), 4)
        self.ldr = ctx.framebuffer([self.ldr_colour], self.depth)
        n = env.shape[0]
        data = np.ascontiguousarray(np.flipud(env), np.float32)  # GL rows from the south
        self.env = ctx.texture((n, n), 3, data.tobytes(), dtype="f4")
        self.env.build_mipmaps()
        self.env.filter = BAND_FILTER
        self.env.repeat_x = self.env.repeat_y = False
        self.env_size = n
        self.env_sky: moderngl.Texture | None = None
        self.eye_sky: moderngl.Texture | None = None  # set_sky's: the sky from the eye's height
        self.star_vbo: moderngl.Buffer | None = None
        self.star_count = 0
        self.stars = np.zeros((0, 6))
        # the sky pass reads sky_env where it is another map: without the stars it draws as
        # points, or with the circumsolar sky the sea's map leaves to the glint
        if (stars is not None and len(stars)) or (sky_env is not None and sky_env is not env):
            sky = np.ascontiguousarray(np.flipud(env if sky_env is None else sky_env), np.float32)
            self.env_sky = ctx.texture((n, n), 3, sky.tobytes(), dtype="f4")
            self.env_sky.filter = (moderngl.LINEAR, moderngl.LINEAR)  # read at level 0
            self.env_sky.repeat_x = self.env_sky.repeat_y = False
        if stars is not None and len(stars):
            self.stars = np.asarray(stars[:, :6], np.float64)
            self.star_vbo = ctx.buffer(reserve=len(stars) * 24)  # per frame: the lit pixels
            self.star_count = len(stars)
        self.env_uploads = 1  # counted so tests can prove moving the eye never re-uploads
        cols, rows = grid
        self.grid_vbo = ctx.buffer(static_grid(cols, rows).tobytes())
        self.grid_ibo = ctx.buffer(grid_indices(cols, rows).tobytes())
        self.grid_step = (1.0 / (cols - 1), 1.0 / (rows - 1))
        self.grid_size = (cols, rows)
        # per grid point (grid_stats.frag), read bilinearly per pixel: the foam's z per channel
        self.grid_stats: dict[str, moderngl.Texture] = {}
        if self.foam:
            self.grid_stats["u_grid_foam"] = ctx.texture((cols, rows), 4, dtype="f4")
        if self.grid_bands:  # the coarse cascades' slope, which the mesh's vertices take
            self.grid_stats["u_grid_points"] = ctx.texture((cols, rows), 4, dtype="f4")
        for tex in self.grid_stats.values():
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = False
        self.fbo_grid = ctx.framebuffer(list(self.grid_stats.values())) if self.grid_stats else None
        self._programs: dict[tuple[str, int, int], moderngl.Program] = {}
        self._vaos: dict[tuple[str, int, int], moderngl.VertexArray] = {}
        # every program this renderer owns, by its sources: ``adopt_programs`` takes over a
        # previous renderer's, so a pipeline rebuilt per dataset sample compiles nothing new
        self._compiled: dict[tuple[str, str], moderngl.Program] = {}
        self._stale: set[tuple[str, str]] = set()  # adopted, uniforms not yet zeroed
        self.geometry: moderngl.TextureArray | None = None  # heights, one layer a cascade
        # the grid's cascades' slopes (dh/dx, dh/dy), one layer each (with grid_bands)
        self.grid_slopes: moderngl.TextureArray | None = None
        self.bump: moderngl.Texture | None = None  # the bump band's moment codes
        self.moments: list[moderngl.Texture] = []
        self.bands: list[tuple[float, float]] = []
        self.scales: list[tuple[float, float]] = []
        self.tiles: list[float] = []
        self.bump_tile = 0.0
        self.bump_band = self.bump_scale = (0.0, 0.0)
        self.band_uploads = 0

    # -- programs -------------------------------------------------------------------------
    def _program(
        self, kind: str, view: int = 0, tone: int = 0
    ) -> tuple[moderngl.Program, moderngl.VertexArray]:
        key = (kind, view, tone)
        if key not in self._programs:
            screen = source("modern_screen.vert")
            curved = {"CURVED": int(self.curved)}
            if kind == "mesh":
                coarse = {"GRID_BANDS": self.grid_bands}
                vert = source("modern_sea.vert", {**curved, **coarse})
                frag = source("modern_position.frag", coarse)
            elif kind == "grid":
                vert = source("fullscreen.vert")
                frag = source(
                    "grid_stats.frag",
                    {
                        "BANDS": len(self.bands),
                        "FOAM": int(self.foam),
                        "FOAM_FIRST": len(self.bands) - len(self.foam_layers) // 2,
                        "GRID_BANDS": self.grid_bands,
                        **curved,
                    },
                )
            elif kind in ("sea", "horizon"):
                vert, frag = (
                    screen,
                    source(
                        "modern_sea.frag",
                        {
                            "VIEW": view,
                            "BANDS": len(self.bands),
                            "MIRROR": int(self.mirror),
                            "FOAM": int(self.foam),
                            "GRID_BANDS": self.grid_bands,
                            "TONE": tone,
                            "HORIZON": int(kind == "horizon"),
                            "AERIAL": int(self.aerial),
                            **curved,
                            "FACETS": int(self.facets is not None),
                        },
                    ),
                )
            elif kind == "stars":
                vert = source("modern_star.vert")
                frag = source("modern_star.frag", {"TONE": tone})
            else:
                vert, frag = screen, source("modern_sky.frag", {"VIEW": view, "TONE": tone})
            prog = self._compiled.get((vert, frag))
            if prog is not None and (vert, frag) in self._stale:
                self._stale.discard((vert, frag))
                _zero_uniforms(prog)
            if prog is None:
                prog = program(self.ctx, vertex_shader=vert, fragment_shader=frag)
                self._compiled[(vert, frag)] = prog
            self._programs[key] = prog
            if kind == "mesh":  # (the foam pass draws one triangle without buffers)
                self._vaos[key] = self.ctx.vertex_array(
                    prog, [(self.grid_vbo, "2f", "in_grid")], index_buffer=self.grid_ibo
                )
            elif kind == "stars":
                self._vaos[key] = self.ctx.vertex_array(
                    prog, [(self.star_vbo, "3f 3f", "a_dir", "a_energy")]
                )
            else:
                self._vaos[key] = self.ctx.vertex_array(prog, [])
        return self._programs[key], self._vaos[key]

    def adopt_programs(self, other: ModernRenderer) -> None:
        """Take over ``other``'s compiled programs (same context; ``other`` is released after
        and keeps none): on llvmpipe a fresh program costs its first draw ~10 ms of shader
        JIT, and a dataset's pipeline is rebuilt every sample. Each adopted program's uniforms
        are set back to zero when it is first used, the state a freshly linked one starts in
        (no shader here gives a uniform an initialiser), so what a draw leaves unset reads as
        it would have."""
        if other.ctx is not self.ctx or other is self:
            return
        taken = {**other._compiled, **self._compiled}
        other._compiled = {}
        other._programs = {}
        # the most recent variants (a dict keeps insertion order): a bounded set
        keep = list(taken)[-PROGRAMS_KEPT:]
        for key in list(taken)[:-PROGRAMS_KEPT]:
            taken[key].release()
        self._compiled = {k: taken[k] for k in keep}
        self._stale = set(self._compiled)  # zeroed when first used (_program)

    # -- per-frame data -------------------------------------------------------------------
    def set_bands(
        self,
        heights: np.ndarray,
        moments: list[np.ndarray],
        bump: list[np.ndarray],
        bands: list[tuple[float, float, float]],
        bump_band: tuple[float, float, float],
        foam: tuple | None = None,
        slopes: np.ndarray | None = None,
    ) -> None:
        """Upload one time's band tiles: ``heights`` (C, n, n) float of the cascades (coarsest
        first; GL builds their mips), ``moments`` every mip level (C - grid_bands, n_m, n_m, 4)
        of the 8-bit moment codes of the cascades the sea pass reads per pixel (the grid pass
        takes the coarse ones' slopes from their heights), ``bump`` the levels (m_l, m_l, 4)
        of the bump band's; ``bands`` and ``bump_band`` are (tile metres, S_u, S_c) (tile 0: no
        bump band). Rows from the south. ``foam`` (with foam on): (levels of a, levels of
        a^2), every mip level (C_f, n_l, n_l, 4) float of the Jacobian channels of the
        cascades with a foam field, the last C_f (``shading.foam.FoamField.layers``).
        ``slopes`` (with grid_bands): (grid_bands, n, n, 2) float (dh/dx, dh/dy) of the coarsest
        cascades, which the grid pass reads (GL builds their mips)."""
        ctx = self.ctx
        c, n = heights.shape[0], heights.shape[1]
        if c > MAX_BANDS:
            raise ValueError(f"at most {MAX_BANDS} cascades, not {c}")
        shape = (n, n, c)
        geometry = self.geometry
        per_pixel = moments[0].shape[0]  # the cascades past the grid's
        # (a texture array's size is (width, height, layers))
        if geometry is None or geometry.size != shape or len(self.moments) != per_pixel:
            self._release_bands()
            geometry = self.geometry = ctx.texture_array(shape, 1, dtype="f4")
            self.moments = []
            for _ in range(per_pixel):
                tex = ctx.texture((n, n), 4)
                tex.build_mipmaps()  # allocates the levels written below
                self.moments.append(tex)
        size = bump[0].shape[1::-1]
        bump_tex = self.bump
        if bump_tex is None or bump_tex.size != size:
            if bump_tex is not None:
                bump_tex.release()
            bump_tex = self.bump = ctx.texture(size, 4)
            bump_tex.build_mipmaps()
        if self.foam and foam is not None:
            self._write_foam(foam)
        geometry.write(np.ascontiguousarray(heights, np.float32).tobytes())
        geometry.build_mipmaps()
        if self.grid_bands and slopes is not None:
            self._write_grid_slopes(slopes)
        for i, tex in enumerate(self.moments):
            for level, data in enumerate(moments):
                tex.write(np.ascontiguousarray(data[i], np.uint8).tobytes(), level=level)
        for level, data in enumerate(bump):
            bump_tex.write(np.ascontiguousarray(data, np.uint8).tobytes(), level=level)
        band_textures: list[moderngl.Texture | moderngl.TextureArray] = [
            geometry,
            *self.moments,
            bump_tex,
        ]
        for band_tex in band_textures:
            band_tex.filter = BAND_FILTER
            band_tex.repeat_x = band_tex.repeat_y = True
        self.bands = [(1.0 / t, n / t) for t, _, _ in bands]
        self.tiles = [t for t, _, _ in bands]
        self.scales = [(su, sc) for _, su, sc in bands]
        tile, su, sc = bump_band
        self.bump_band = (1.0 / tile, bump[0].shape[0] / tile) if tile else (0.0, 0.0)
        self.bump_tile = tile
        self.bump_scale = (su, sc)
        self.band_uploads += 1

    def set_sky(self, radiance: np.ndarray | None) -> None:
        """The map (n, n, 3) float32 the sky pass reads instead of the one it was built with:
        the sky seen from the eye's height (the sea still reflects ``env``); None: back to
        the one it was built with. Stars stay points drawn over it."""
        if self.eye_sky is not None:
            self.eye_sky.release()
            self.eye_sky = None
        if radiance is None:
            return
        self.eye_sky = sky_map_texture(self.ctx, radiance)

    def set_air(self, transmittance: np.ndarray, inscatter: np.ndarray, uniforms: dict) -> None:
        """Upload one aerial-perspective table (``sky.aerial.AerialTable``): T and L_in, each
        (rows, cols, 3) float32 with row 0 at the eye, and aerial.glsl's uniforms."""
        for tex in self.air:
            tex.release()
        self.air = [air_texture(self.ctx, transmittance, inscatter)]
        self.air_uniforms = dict(uniforms)

    def _write_foam(self, foam: tuple) -> None:
        levels_a, levels_a2 = foam
        c, n = levels_a[0].shape[0], levels_a[0].shape[1]
        if len(self.foam_layers) != 2 * c or self.foam_layers[0].size != (n, n):
            for tex in self.foam_layers:
                tex.release()
            self.foam_layers = []
            for _ in range(2 * c):  # a of every cascade, then a^2 of every cascade
                tex = self.ctx.texture((n, n), 4, dtype="f4")
                tex.build_mipmaps()  # allocates the levels written below
                tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
                tex.repeat_x = tex.repeat_y = True
                self.foam_layers.append(tex)
        for half, levels in enumerate((levels_a, levels_a2)):
            for i in range(c):
                tex = self.foam_layers[half * c + i]
                for level, data in enumerate(levels):
                    tex.write(np.ascontiguousarray(data[i], np.float32).tobytes(), level=level)
        self.foam_texels = float(n)

    def _write_grid_slopes(self, slopes: np.ndarray) -> None:
        g, n = slopes.shape[0], slopes.shape[1]
        tex = self.grid_slopes
        if tex is None or tex.size != (n, n, g):
            if tex is not None:
                tex.release()
            tex = self.grid_slopes = self.ctx.texture_array((n, n, g), 2, dtype="f4")
            tex.filter = BAND_FILTER
            tex.repeat_x = tex.repeat_y = True
        tex.write(np.ascontiguousarray(slopes, np.float32).tobytes())
        tex.build_mipmaps()

    def _release_bands(self) -> None:
        for tex in (self.geometry, *self.moments, *self.foam_layers, self.grid_slopes):
            if tex is not None:
                tex.release()
        self.geometry, self.moments, self.foam_layers = None, [], []
        self.grid_slopes = None

    # -- drawing --------------------------------------------------------------------------
    def _set(self, prog: moderngl.Program, values: dict) -> None:
        for name, value in values.items():
            # the linker drops what a program does not use (``prog.get``: ``name in prog``
            # walks every member)
            if prog.get(name, None) is None:
                continue
            u = uniform(prog, name)
            if name == "u_origin":
                u.write(_pairs(value, u.array_length))
            elif name == "u_moments":  # band i on texture unit MOMENT_UNIT + i
                u.write(
                    np.arange(MOMENT_UNIT, MOMENT_UNIT + u.array_length, dtype=np.int32).tobytes()
                )
            elif name in ("u_foam_a", "u_foam_a2"):  # cascade i's on its own unit
                first = FOAM_A_UNIT + (MAX_BANDS if name == "u_foam_a2" else 0)
                u.write(np.arange(first, first + u.array_length, dtype=np.int32).tobytes())
            elif name in ("u_band", "u_scale"):
                u.write(_pairs(self.bands if name == "u_band" else self.scales, u.array_length))
            elif isinstance(value, np.ndarray):
                u.write(value.astype(np.float32).tobytes())
            else:
                u.value = value

    def draw(
        self,
        cam: Camera,
        grid: GridFrame,
        shading: dict,
        *,
        view: str | None = None,
        exposure: float = 1.0,
        linear: bool = False,
    ) -> np.ndarray:
        """Render one frame; (H, W, 4) uint8 display pixels, or with ``linear`` the (H, W, 3)
        float32 frame before exposure and tone mapping. ``shading`` holds the sea's uniforms
        (sun, water, wind, variances)."""
        ctx = self.ctx
        eye = np.asarray(cam.eye, np.float64)
        to_eye = np.identity(4)
        to_eye[:3, 3] = eye  # points relative to the eye -> world, in float64
        # every pass works relative to the eye, so kilometres from the origin keep precision
        vp_eye = view_projection(cam) @ to_eye
        inv_vp = np.linalg.inv(vp_eye)
        w, h = self.size
        common = {
            **shading,
            "u_eye": tuple(float(c) for c in cam.eye),
            "u_k": self.k,
            "u_env_size": float(self.env_size),
            "u_moments": None,
            "u_bump_moments": 1,
            "u_env": 2,
            "u_geometry": 3,
            "u_distance": 4,
            **AIR_UNITS,
            **self.air_uniforms,
            "u_curv": grid.curv,
            "u_dip": grid.dip,
            "u_facets": FACET_UNIT,
            "u_grid_foam": GRID_UNIT,
            "u_foam_detail": DETAIL_UNIT,
            "u_grid_points": GRID_UNIT + 1,
            "u_mesh_slope": GRID_UNIT + 1,
            "u_grid_slopes": GRID_SLOPE_UNIT,
            "u_foam_a": None,
            "u_foam_a2": None,
            "u_foam_texels": self.foam_texels,
            "u_grid": tuple(float(c) for c in self.grid_size),
            "u_bands": len(self.bands),
            "u_band": None,
            "u_scale": None,
            "u_bump": self.bump_band,
            "u_bump_scale": self.bump_scale,
            "u_origin": [tuple(np.mod(eye[:2], t)) for t in self.tiles],
            "u_bump_origin": tuple(float(c) for c in np.mod(eye[:2], self.bump_tile))
            if self.bump_tile
            else (0.0, 0.0),
            "u_pixel_angle": float(np.radians(cam.fov_deg) / h),
            "u_vp_eye": vp_eye.T.copy(),
            "u_inv_vp": inv_vp.T.copy(),
            "u_rows": (-1.0, 1.0),
        }
        ctx.viewport = (0, 0, w, h)
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)
        set_depth(ctx, True, "<")
        self.fbo_clear.use()
        self.fbo_clear.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.fbo_distance.use()
        for i, tex in enumerate(self.moments):  # cascade grid_bands + i on its own unit
            tex.use(MOMENT_UNIT + self.grid_bands + i)
        c = len(self.foam_layers) // 2
        for i, tex in enumerate(self.foam_layers):
            tex.use(FOAM_A_UNIT + i + (MAX_BANDS - c if i >= c else 0))
        for name, tex in self.grid_stats.items():
            # (the mesh pass reads the slopes; the sea pass the per-pixel ones on this unit)
            tex.use(GRID_UNIT + (name == "u_grid_points"))
        bump, geometry = self.bump, self.geometry
        if bump is None or geometry is None:
            raise RuntimeError("ModernRenderer.set_bands must run before draw")
        bump.use(1)
        self.env.use(2)
        if self.facets is not None:
            self.facets.use(FACET_UNIT)
        geometry.use(3)
        if self.aerial and not self.air:
            raise RuntimeError("ModernRenderer.set_air must run before draw with aerial")
        for table, unit in zip(self.air, AIR_UNITS.values(), strict=False):
            table.use(unit)
        frame = {
            "u_forward": grid.forward,
            "u_right": grid.right,
            "u_up": grid.up,
            "u_tan": grid.tan_xy,
            "u_extent": grid.extent,
            "u_tan_dip": grid.tan_dip,
            "u_step": self.grid_step,
        }
        frame["u_grid_uv_x"], frame["u_grid_uv_y"] = grid_uv_axes(grid, self.grid_size)
        if self.fbo_grid is not None and not grid.empty:
            if self.grid_slopes is not None:
                self.grid_slopes.use(GRID_SLOPE_UNIT)
            self.fbo_grid.use()  # the grid points' statistics
            ctx.viewport = (0, 0, *self.grid_size)
            ctx.disable(moderngl.DEPTH_TEST)
            prog, vao = self._program("grid")
            self._set(prog, {**common, **frame})
            vao.render(moderngl.TRIANGLES, vertices=3)
            ctx.viewport = (0, 0, w, h)
            ctx.enable(moderngl.DEPTH_TEST)
            self.fbo_distance.use()
        if self.foam_detail is not None:
            self.foam_detail.use(DETAIL_UNIT)  # (the grid pass read a foam channel there)
        if not grid.empty:
            prog, vao = self._program("mesh")
            self._set(prog, {**common, **frame})
            vao.render(moderngl.TRIANGLES)
        target = self.fbo if linear else self.ldr
        target.use()
        self.distance.use(4)
        if self.mesh_slope is not None:  # (only the mesh pass read the grid points' slopes)
            self.mesh_slope.use(GRID_UNIT + 1)
        v, tone = view_index(view), int(not linear and view in TONE_VIEWS)
        extra = {"u_exposure": float(exposure)}
        prog, vao = self._program("sea", v, tone)
        set_depth(ctx, True, "1")  # always: the sea's pixels win over the sky
        self._set(
            prog, {**common, **extra, **frame, "u_depth": SEA_DEPTH, "u_rows": (-1.0, grid.sea_top)}
        )
        vao.render(moderngl.TRIANGLES, vertices=6)
        # the sky only where the sea pass can have left a pixel: the rows from just below the
        # horizon up (the camera never rolls), so the rows below cost nothing
        low, high = grid.horizon_rows  # one row on a flat sea; a curve on a round Earth's
        sky_rows = (max(-1.0, low - SKY_MARGIN_ROWS * 2.0 / h), 1.0)
        if sky_rows[0] < 1.0:
            sky_tex = self.eye_sky if self.eye_sky is not None else self.env_sky
            if sky_tex is not None:
                sky_tex.use(2)  # the sky without the stars it draws as points
            prog, vao = self._program("sky", v, tone)
            set_depth(ctx, False, "<")
            self._set(prog, {**common, **extra, "u_depth": SKY_DEPTH, "u_rows": sky_rows})
            vao.render(moderngl.TRIANGLES, vertices=6)
            if self.star_count and view is None:
                self._draw_stars(cam, common, extra, tone)
            self.env.use(2)
        set_depth(ctx, True, "<")
        ctx.disable(moderngl.DEPTH_TEST)
        px = 2.0 / h  # NDC per row
        if view is None and -1.0 - px < high and low < 1.0 + px:
            # the rows the horizon crosses: sea and sky by the part of each pixel they cover
            prog, vao = self._program("horizon", v, tone)
            rows = (low - HORIZON_ROWS * px, high + HORIZON_ROWS * px)
            self._set(prog, {**common, **extra, **frame, "u_depth": 0.0, "u_rows": rows})
            vao.render(moderngl.TRIANGLES, vertices=6)
        if linear:
            rgba = np.frombuffer(self.hdr.read(), np.float32).reshape(h, w, 4)
            return np.ascontiguousarray(np.flipud(rgba[..., :3]))
        data = self.ldr.read(components=4)
        return np.flipud(np.frombuffer(data, np.uint8).reshape(h, w, 4))

    def _draw_stars(self, cam: Camera, common: dict, extra: dict, tone: int) -> None:
        """The stars as points over the sky pass (depth test: the sea hides them): one point
        per pixel that holds any (``shading.points``: at its centre, energies summed)."""
        rows, cols, energy = point_pixels(cam, self.stars)
        if not len(rows):
            return
        lit = np.hstack([pixel_centre_rays(cam, rows, cols), energy]).astype(np.float32)
        assert self.star_vbo is not None
        self.star_vbo.write(lit.tobytes())
        w, h = self.size
        prog, vao = self._program("stars", 0, tone)
        pitch = 2.0 * math.tan(math.radians(cam.fov_deg) / 2.0) / h
        star = {
            "u_depth": STAR_DEPTH,
            "u_size": (float(w), float(h)),
            "u_cam_forward": tuple(float(c) for c in basis(cam)[0]),
            "u_pitch2": pitch * pitch,
        }
        self._set(prog, {**common, **extra, **star})
        vao.render(moderngl.POINTS, vertices=len(rows))

    def read_distance(self) -> np.ndarray:
        """(H, W) float32: the last draw's mesh distance from the eye per pixel (0 where the
        mesh drew nothing), row 0 at the top."""
        w, h = self.size
        data = np.frombuffer(self.distance.read(), np.float32).reshape(h, w, -1)[..., 0]
        return np.ascontiguousarray(np.flipud(data))

    def release(self) -> None:
        self._release_bands()
        for vao in self._vaos.values():
            vao.release()
        for prog in self._compiled.values():
            prog.release()
        self._compiled, self._programs = {}, {}
        for fbo in (
            *([self.fbo_distance] if self.fbo_distance is not self.fbo_clear else []),
            self.fbo_clear,
            self.fbo,
            self.ldr,
            *([self.fbo_grid] if self.fbo_grid else []),
        ):
            release_framebuffer(fbo)
        for obj in (
            *self.air,
            self.bump,
            self.env,
            self.env_sky,
            self.eye_sky,
            self.star_vbo,
            self.hdr,
            self.distance,
            self.mesh_slope,
            self.depth,
            self.ldr_colour,
            *self.grid_stats.values(),
            self.grid_vbo,
            self.grid_ibo,
            self.facets,
            self.foam_detail,
        ):
            if obj is not None:
                obj.release()
