"""Uploading scene data as textures (image order -> GL order is a vertical flip)."""

from __future__ import annotations

import moderngl
import numpy as np

ANISOTROPY = 1.0  # sharper bumps and sky toward the horizon, where footprints are long and thin


def _filtered(tex: moderngl.Texture, repeat: bool) -> moderngl.Texture:
    tex.build_mipmaps()
    tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = repeat
    tex.anisotropy = ANISOTROPY
    return tex


def polar_texture(ctx: moderngl.Context, rgba: np.ndarray) -> moderngl.Texture:
    """An (N, N, 4) uint8 polar map in image order (row 0 = north) as an RGBA8 texture."""
    n = rgba.shape[0]
    data = np.ascontiguousarray(np.flipud(rgba), dtype=np.uint8)
    return _filtered(ctx.texture((n, n), 4, data.tobytes()), repeat=False)


def bump_texture(ctx: moderngl.Context, b: np.ndarray) -> moderngl.Texture:
    """An (n, n) bump image in [0, 1], rows from the south (GL order), as repeating R8."""
    n = b.shape[0]
    tex = ctx.texture((n, n), 1, quantise(b).tobytes())
    return _filtered(tex, repeat=True)


def update_bump(tex: moderngl.Texture, b: np.ndarray) -> None:
    tex.write(quantise(b).tobytes())
    tex.build_mipmaps()


def quantise(b: np.ndarray) -> np.ndarray:
    """[0, 1] floats to the 8-bit codes the GPU sees (round to nearest)."""
    return np.ascontiguousarray(np.round(np.clip(b, 0.0, 1.0) * 255.0), dtype=np.uint8)
