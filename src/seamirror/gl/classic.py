"""The seed's classic multipass pipeline in an 8-bit RGBA framebuffer (DESIGN.md section 4).

1 F_v + g b(u) (replace) | 2 g b(u + delta) (dst - src) | 3 x environment (DST_COLOR, ZERO; alpha
keeps F) | 4 + sun (DST_ALPHA, ONE) -- or 3+4 merged as one (DST_ALPHA, SRC_ALPHA) pass.
Beyond the seed, pass 6 adds the light scattered up from the water body, (1 - F) W, with
(ONE_MINUS_DST_ALPHA, ONE): every pass before it leaves F in alpha for that.
The sky is drawn last at the far plane so it fills only what the sea left empty.
"""

from __future__ import annotations

import moderngl
import numpy as np

from ..constants import OPTICS, POLAR
from ..scene import DEBUG_VIEWS
from ..sea.frame import SeaFrame
from ..vertex.stage import Emboss
from .context import release_framebuffer
from .shaders import source
from .textures import bump_texture, polar_texture, update_bump

PASS_NAMES = {
    0: "per-vertex Fresnel",
    1: "Fresnel + bump elevation",
    2: "- shifted bump",
    3: "x environment",
    4: "+ sun",
    5: "x environment + sun (merged)",
    6: "+ (1 - F) water body",
}


class ClassicRenderer:
    """GL objects for the classic pipeline; the environment is uploaded once, never per view."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, env_rgba: np.ndarray,
                 k: float = POLAR.k, ior: float = OPTICS.water_ior):
        self.ctx, self.size, self.k, self.ior = ctx, (width, height), k, ior
        self.fbo = ctx.framebuffer(
            color_attachments=[ctx.renderbuffer((width, height), 4)],
            depth_attachment=ctx.depth_renderbuffer((width, height)))
        vert = source("sea.vert")
        self.passes = {p: ctx.program(vertex_shader=vert,
                                      fragment_shader=source("classic.frag", {"PASS": p}))
                       for p in PASS_NAMES}
        self.debug = ctx.program(vertex_shader=vert, fragment_shader=source("debug.frag"))
        self.sky = ctx.program(vertex_shader=source("sky.vert"), fragment_shader=source("sky.frag"))
        self.sky_vao = ctx.vertex_array(self.sky, [])
        self.env = polar_texture(ctx, env_rgba)
        self.env_uploads = 1  # counted so tests can prove moving the eye never re-uploads
        self.bump: moderngl.Texture | None = None
        self._vbo = self._ibo = None
        self._vaos: dict[int, moderngl.VertexArray] = {}
        self._index_count = 0

    # -- per-frame data ---------------------------------------------------------------------
    def _set_sea(self, frame: SeaFrame) -> None:
        data = np.hstack([frame.positions, frame.normals]).astype(np.float32)
        if self._vbo is None or self._vbo.size != data.nbytes:
            self._release_mesh()
            self._vbo = self.ctx.buffer(data.tobytes())
        else:
            self._vbo.write(data.tobytes())
        if self._ibo is None or self._ibo.size != frame.indices.nbytes:
            if self._ibo is not None:
                self._ibo.release()
            self._ibo = self.ctx.buffer(frame.indices.tobytes())
            self._vaos.clear()
        self._index_count = len(frame.indices)
        if self.bump is None or self.bump.size != frame.bump.shape[::-1]:
            self.bump = bump_texture(self.ctx, frame.bump)
        else:
            update_bump(self.bump, frame.bump)

    def _release_mesh(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        if self._vbo is not None:
            self._vbo.release()
        self._vbo = None

    def _vao(self, prog: moderngl.Program) -> moderngl.VertexArray:
        key = prog.glo
        if key not in self._vaos:
            # a pass that never reads the normal has no such input: skip those bytes
            names = [n for n in ("in_pos", "in_normal") if n in prog]
            fmt = " ".join("3f" if n in names else "12x" for n in ("in_pos", "in_normal"))
            self._vaos[key] = self.ctx.vertex_array(
                prog, [(self._vbo, fmt, *names)], index_buffer=self._ibo)
        return self._vaos[key]

    # -- drawing ----------------------------------------------------------------------------
    def _uniforms(self, prog: moderngl.Program, mvp: np.ndarray, eye, emboss: Emboss) -> None:
        # the linker drops uniforms a pass does not use, so set only those that remain
        values = {"u_eye": tuple(float(c) for c in eye), "u_k": self.k, "u_ior": self.ior,
                  "u_emboss": emboss.as_vec4(), "u_bump": 0, "u_env": 1}
        prog["u_mvp"].write(mvp.T.astype(np.float32).tobytes())  # GL is column-major
        for name, value in values.items():
            if name in prog:
                prog[name].value = value

    def _blend(self, p: int) -> None:
        ctx = self.ctx
        ctx.blend_equation = moderngl.FUNC_ADD
        if p in (0, 1):  # replace
            ctx.disable(moderngl.BLEND)
            return
        ctx.enable(moderngl.BLEND)
        if p == 2:
            ctx.blend_equation = moderngl.FUNC_REVERSE_SUBTRACT  # dst - src
            ctx.blend_func = (moderngl.ONE, moderngl.ONE)
        elif p == 3:  # RGB x env, alpha keeps F for pass 4
            ctx.blend_func = (moderngl.DST_COLOR, moderngl.ZERO, moderngl.ZERO, moderngl.ONE)
        elif p == 4:
            ctx.blend_func = (moderngl.DST_ALPHA, moderngl.ONE, moderngl.ZERO, moderngl.ONE)
        elif p == 5:  # alpha keeps F for the water pass
            ctx.blend_func = (moderngl.DST_ALPHA, moderngl.SRC_ALPHA, moderngl.ZERO, moderngl.ONE)
        else:
            ctx.blend_func = (moderngl.ONE_MINUS_DST_ALPHA, moderngl.ONE,
                              moderngl.ZERO, moderngl.ONE)

    def draw(self, frame: SeaFrame | None, mvp: np.ndarray, eye, *, merged: bool = True,
             water: tuple[float, float, float] = (0.0, 0.0, 0.0),
             last_pass: int | None = None, sky: bool = True,
             debug_view: str | None = None) -> np.ndarray:
        """Render and read back (H, W, 4) uint8, row 0 at the top.

        ``last_pass`` stops after that pass (for the seed's image sequence; 0 draws pass 1 with
        no bump, the per-vertex Fresnel alone); ``debug_view`` replaces the passes by one linear
        quantity. ``water`` is the water-body colour W of pass 6 (all zero: no pass 6).
        """
        ctx = self.ctx
        self.fbo.use()
        ctx.viewport = (0, 0, *self.size)
        self.fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        self.env.use(1)
        sequence = [5] if merged else [3, 4]
        if any(c > 0 for c in water):
            sequence.append(6)
        sequence = [1, 2, *sequence] if debug_view is None else []
        if last_pass == 0:
            sequence = [0]
        elif last_pass is not None:
            sequence = [p for p in sequence if p <= last_pass]
        if frame is not None and len(frame.indices):
            self._set_sea(frame)
            self.bump.use(0)
            ctx.depth_mask = True
            ctx.depth_func = "<"
            if debug_view is not None:
                self._uniforms(self.debug, mvp, eye, frame.emboss)
                self.debug["u_view"].value = DEBUG_VIEWS.index(debug_view)
                self._vao(self.debug).render(moderngl.TRIANGLES, self._index_count)
            for i, p in enumerate(sequence):
                prog = self.passes[p]
                self._uniforms(prog, mvp, eye, frame.emboss)
                if p == 6:
                    prog["u_water"].value = tuple(float(c) for c in water)
                self._blend(p)
                self._vao(prog).render(moderngl.TRIANGLES, self._index_count)
                if i == 0:
                    ctx.depth_func = "<="  # later passes redraw exactly the visible surface
                    ctx.depth_mask = False
        ctx.disable(moderngl.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.depth_mask = False
        ctx.depth_func = "<"
        if sky:
            self.sky["u_inv_vp"].write(np.linalg.inv(mvp).T.astype(np.float32).tobytes())
            self.sky["u_k"].value = self.k
            self.sky["u_env"].value = 1
            self.sky["u_show"].value = int(debug_view in (None, "env"))
            self.sky_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_mask = True
        data = self.fbo.read(components=4)
        w, h = self.size
        return np.flipud(np.frombuffer(data, dtype=np.uint8).reshape(h, w, 4))

    def release(self) -> None:
        self._release_mesh()
        release_framebuffer(self.fbo)
        for obj in (self._ibo, self.bump, self.env, self.sky_vao, self.sky, self.debug,
                    *self.passes.values()):
            if obj is not None:
                obj.release()
