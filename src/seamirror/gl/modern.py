"""GL objects of the modern pipeline: one HDR sea pass per pixel, then one tone-map pass.

Order: the sea mesh (projected grid and displacement in the vertex shader) writes depth; the
far-sea strip (the pixels between the mesh's last row and the horizon, each ray solved against
the mean plane) and the sky fill what is left, each at a depth behind the last; the tone map
turns the RGBA32F frame into RGBA8 on the GPU, which is what ``draw`` reads back (a float
readback costs ~80 ms at 720p on llvmpipe; ``draw_linear`` pays it).
"""

from __future__ import annotations

import moderngl
import numpy as np

from ..camera import view_projection
from ..scene import DEBUG_VIEWS, Camera
from ..sea.gpu_grid import GridFrame, static_grid
from ..sea.mesh import grid_indices
from .context import release_framebuffer
from .shaders import source

MAX_BANDS = 8  # twin of MAX_BANDS in modern_shade.glsl and modern_sea.vert
# NDC depths behind every mesh fragment nearer than ~200 km (24-bit depth, near plane 5 cm):
# the far strip first, then the sky behind it; the clear value 1.0 is behind both
FAR_DEPTH = 1.0 - 4.8e-7
SKY_DEPTH = 1.0 - 1.2e-7
TONE_VIEWS = (None, "sun")  # through exposure and the tone map; other views are raw values


def view_index(view: str | None) -> int:
    """The VIEW define of the modern shaders: 0 the image, else DEBUG_VIEWS index + 1."""
    return 0 if view is None else DEBUG_VIEWS.index(view) + 1


def _floats(values, count: int) -> bytes:
    a = np.zeros((count, 2), np.float32)
    a[: len(values)] = values
    return a.tobytes()


class ModernRenderer:
    """HDR framebuffer, the map as a float texture (uploaded once), band textures per frame."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, env: np.ndarray,
                 k: float, grid: tuple[int, int]) -> None:
        self.ctx, self.size, self.k = ctx, (width, height), k
        self.hdr = ctx.texture((width, height), 4, dtype="f4")
        self.hdr.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.depth = ctx.depth_renderbuffer((width, height))
        self.fbo = ctx.framebuffer(color_attachments=[self.hdr], depth_attachment=self.depth)
        self.ldr_colour = ctx.renderbuffer((width, height), 4)
        self.ldr = ctx.framebuffer(color_attachments=[self.ldr_colour])
        n = env.shape[0]
        data = np.ascontiguousarray(np.flipud(env), np.float32)  # GL rows from the south
        self.env = ctx.texture((n, n), 3, data.tobytes(), dtype="f4")
        self.env.build_mipmaps()
        self.env.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        self.env.repeat_x = self.env.repeat_y = False
        self.env_size = n
        self.env_uploads = 1  # counted so tests can prove moving the eye never re-uploads
        cols, rows = grid
        self.grid_vbo = ctx.buffer(static_grid(cols, rows).tobytes())
        self.grid_ibo = ctx.buffer(grid_indices(cols, rows).tobytes())
        self.grid_step = (1.0 / (cols - 1), 1.0 / (rows - 1))
        self._programs: dict = {}
        self._vaos: dict = {}
        self.geometry = self.moments = self.bump = None
        self.bands: list[tuple[float, float]] = []
        self.bump_band = (0.0, 0.0)
        self.band_uploads = 0

    # -- programs -------------------------------------------------------------------------
    def _program(self, key: tuple) -> moderngl.Program:
        if key not in self._programs:
            kind, value = key
            screen = source("modern_screen.vert")
            if kind == "sea":
                vert, frag = source("modern_sea.vert"), source("modern_sea.frag", {"VIEW": value})
            elif kind == "tone":
                vert, frag = screen, source("modern_tonemap.frag", {"TONE": value})
            else:
                vert, frag = screen, source(f"modern_{kind}.frag", {"VIEW": value})
            prog = self.ctx.program(vertex_shader=vert, fragment_shader=frag)
            self._programs[key] = prog
            if kind == "sea":
                self._vaos[key] = self.ctx.vertex_array(
                    prog, [(self.grid_vbo, "2f", "in_grid")], index_buffer=self.grid_ibo)
            else:
                self._vaos[key] = self.ctx.vertex_array(prog, [])
        return self._programs[key]

    # -- per-frame data -------------------------------------------------------------------
    def set_bands(self, geometry: np.ndarray, moments: np.ndarray, bump: np.ndarray,
                  tiles: list[float], bump_tile: float) -> None:
        """Upload one time's band tiles: ``geometry`` (C, n, n, 4) (dx, dy, h, 0) and
        ``moments`` (C, n, n, 4) of the cascades (coarsest first, tile edges ``tiles``
        metres), ``bump`` (m, m, 4) moments of the bump band; rows from the south."""
        ctx = self.ctx
        c, n = moments.shape[0], moments.shape[1]
        if c > MAX_BANDS:
            raise ValueError(f"at most {MAX_BANDS} cascades, not {c}")
        shape = (n, n, max(c, 1))
        old = self.moments
        if old is None or old.size != shape[:2] or old.layers != shape[2]:
            self._release_bands()
            self.geometry = ctx.texture_array(shape, 4, dtype="f2")
            self.moments = ctx.texture_array(shape, 4, dtype="f2")
        if self.bump is None or self.bump.size != bump.shape[1::-1]:
            if self.bump is not None:
                self.bump.release()
            self.bump = ctx.texture(bump.shape[1::-1], 4, dtype="f2")
        for tex, data in ((self.geometry, geometry), (self.moments, moments), (self.bump, bump)):
            if data.size:
                tex.write(np.ascontiguousarray(data, np.float16).tobytes())
            tex.build_mipmaps()
            tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = True
        self.bands = [(1.0 / t, n / t) for t in tiles]
        self.bump_band = (1.0 / bump_tile, bump.shape[0] / bump_tile) if bump_tile else (0.0, 0.0)
        self.band_uploads += 1

    def _release_bands(self) -> None:
        for tex in (self.geometry, self.moments):
            if tex is not None:
                tex.release()
        self.geometry = self.moments = None

    # -- drawing --------------------------------------------------------------------------
    def _set(self, prog: moderngl.Program, values: dict) -> None:
        for name, value in values.items():
            if name not in prog:  # the linker drops what a program does not use
                continue
            u = prog[name]
            if name == "u_band":
                u.write(_floats(self.bands, u.array_length))
            elif isinstance(value, np.ndarray):
                u.write(value.astype(np.float32).tobytes())
            else:
                u.value = value

    def draw(self, cam: Camera, grid: GridFrame, shading: dict, *, view: str | None = None,
             exposure: float = 1.0, linear: bool = False) -> np.ndarray:
        """Render one frame; (H, W, 4) uint8 display pixels, or with ``linear`` the (H, W, 3)
        float32 frame before exposure and tone mapping. ``shading`` holds the sea's uniforms
        (sun, water, wind, variances, chop)."""
        ctx = self.ctx
        vp = view_projection(cam)
        inv_vp = np.linalg.inv(vp)
        w, h = self.size
        eye = tuple(float(c) for c in cam.eye)
        common = {**shading, "u_eye": eye, "u_k": self.k, "u_env_size": float(self.env_size),
                  "u_env": 2, "u_moments": 0, "u_bump_moments": 1, "u_geometry": 3,
                  "u_bands": len(self.bands), "u_band": None, "u_bump": self.bump_band,
                  "u_pixel_angle": float(np.radians(cam.fov_deg) / h),
                  "u_mvp": vp.T.copy(), "u_inv_vp": inv_vp.T.copy()}
        self.fbo.use()
        ctx.viewport = (0, 0, w, h)
        self.fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.depth_mask = True
        self.env.use(2)
        if self.moments is not None:
            self.moments.use(0)
            self.bump.use(1)
            self.geometry.use(3)
        v = view_index(view)
        if not grid.empty and self.moments is not None:
            key = ("sea", v)
            prog = self._program(key)
            self._set(prog, {**common, "u_forward": grid.forward, "u_right": grid.right,
                             "u_up": grid.up, "u_tan": grid.tan_xy, "u_extent": grid.extent,
                             "u_tan_dip": grid.tan_dip, "u_step": self.grid_step})
            self._vaos[key].render(moderngl.TRIANGLES)
        ctx.depth_mask = False
        if self.moments is not None and grid.far_rows[1] > -1.0 and grid.far_rows[0] < 1.0:
            key = ("far", v)
            prog = self._program(key)
            rows = (max(grid.far_rows[0], -1.0), min(grid.far_rows[1], 1.0))
            self._set(prog, {**common, "u_rows": rows, "u_depth": FAR_DEPTH})
            self._vaos[key].render(moderngl.TRIANGLES, vertices=6)
        key = ("sky", v)
        prog = self._program(key)
        self._set(prog, {**common, "u_rows": (-1.0, 1.0), "u_depth": SKY_DEPTH})
        self._vaos[key].render(moderngl.TRIANGLES, vertices=6)
        ctx.depth_mask = True
        ctx.disable(moderngl.DEPTH_TEST)
        if linear:
            data = self.hdr.read()
            rgba = np.frombuffer(data, np.float32).reshape(h, w, 4)
            return np.ascontiguousarray(np.flipud(rgba[..., :3]))
        key = ("tone", int(view in TONE_VIEWS))
        prog = self._program(key)
        self.ldr.use()
        self.hdr.use(4)
        self._set(prog, {"u_hdr": 4, "u_exposure": float(exposure), "u_rows": (-1.0, 1.0),
                         "u_depth": 0.0, "u_inv_vp": inv_vp.T.copy()})
        self._vaos[key].render(moderngl.TRIANGLES, vertices=6)
        data = self.ldr.read(components=4)
        return np.flipud(np.frombuffer(data, np.uint8).reshape(h, w, 4))

    def release(self) -> None:
        self._release_bands()
        for vao in self._vaos.values():
            vao.release()
        for prog in self._programs.values():
            prog.release()
        for fbo in (self.fbo, self.ldr):
            release_framebuffer(fbo)
        for obj in (self.bump, self.env, self.hdr, self.depth, self.ldr_colour, self.grid_vbo,
                    self.grid_ibo):
            if obj is not None:
                obj.release()
