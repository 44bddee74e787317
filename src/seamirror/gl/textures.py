"""Uploading scene data as textures (image order -> GL order is a vertical flip)."""

from __future__ import annotations

import moderngl
import numpy as np

from ..tonemap import to_uint8

ANISOTROPY = 8.0  # sharper bumps toward the horizon on GPUs; off on software GL (see below)
# The environment's mip chain stops at level 2 (a 4-texel footprint). At the sea's far edge a
# pixel quad's helper pixels lie past the vanishing line, where perspective-correct Etex explodes;
# their derivatives would pick a level that averages the whole horizon ring into a dotted line.
ENV_MAX_LEVEL = 2


def anisotropy(ctx: moderngl.Context) -> float:
    """ANISOTROPY where the GL can afford it: llvmpipe's anisotropic filter costs seconds."""
    if "llvmpipe" in str(ctx.info.get("GL_RENDERER", "")).lower():
        return 1.0
    return float(min(ANISOTROPY, ctx.max_anisotropy))


def _filtered(
    tex: moderngl.Texture,
    repeat: bool,
    max_level: int = 1000,
    mip_filter: int = moderngl.LINEAR_MIPMAP_LINEAR,
) -> moderngl.Texture:
    tex.build_mipmaps(0, max_level)
    tex.filter = (mip_filter, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = repeat
    tex.anisotropy = anisotropy(tex.ctx)
    return tex


def polar_texture(ctx: moderngl.Context, rgba: np.ndarray) -> moderngl.Texture:
    """An (N, N, 4) uint8 polar map in image order (row 0 = north) as an RGBA8 texture."""
    n = rgba.shape[0]
    data = np.ascontiguousarray(np.flipud(rgba), dtype=np.uint8)
    return _filtered(
        ctx.texture((n, n), 4, data.tobytes()),
        repeat=False,
        max_level=ENV_MAX_LEVEL,
        mip_filter=moderngl.LINEAR_MIPMAP_NEAREST,
    )


def bump_texture(ctx: moderngl.Context, b: np.ndarray) -> moderngl.Texture:
    """An (n, n) bump image in [0, 1], rows from the south (GL order), as repeating R8."""
    n = b.shape[0]
    tex = ctx.texture((n, n), 1, quantise(b).tobytes())
    # bilinear within the nearest mip level: the bump's mips differ only in contrast, and on
    # llvmpipe trilinear costs ~4 ms a pass at 720p
    return _filtered(tex, repeat=True, mip_filter=moderngl.LINEAR_MIPMAP_NEAREST)


def update_bump(tex: moderngl.Texture, b: np.ndarray) -> None:
    keep = tex.filter  # moderngl's build_mipmaps resets the filter to trilinear
    tex.write(quantise(b).tobytes())
    tex.build_mipmaps()
    tex.filter = keep


def quantise(b: np.ndarray) -> np.ndarray:
    """[0, 1] floats to the 8-bit codes the GPU sees (round to nearest), contiguous."""
    return np.ascontiguousarray(to_uint8(b))


def air_texture(
    ctx: moderngl.Context, transmittance: np.ndarray, inscatter: np.ndarray
) -> moderngl.TextureArray:
    """The aerial-perspective table (``sky.aerial.AerialTable``) as aerial.glsl reads it: one
    two-layer float array (layer 0 T, layer 1 L_in, each (rows, cols, 3), row 0 at the eye),
    one texture unit for both (the modern sea pass has one unit left)."""
    rows, cols = transmittance.shape[:2]
    data = np.ascontiguousarray(np.stack([transmittance, inscatter]), np.float32)
    tex = ctx.texture_array((cols, rows, 2), 3, data.tobytes(), dtype="f4")
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = False
    return tex


def sky_map_texture(ctx: moderngl.Context, radiance: np.ndarray) -> moderngl.Texture:
    """A polar map (n, n, 3) float32 as a float texture read at level 0, bilinear, clamped:
    the sky seen from the eye's height, which the sky pass and the reference's missed rays
    read instead of the scene's map."""
    data = np.ascontiguousarray(np.flipud(radiance), np.float32)
    tex = ctx.texture(data.shape[1::-1], 3, data.tobytes(), dtype="f4")
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = False
    return tex
