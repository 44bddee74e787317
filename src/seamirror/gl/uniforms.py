"""Typed access to moderngl state whose type stub is looser, or narrower, than the library."""

from __future__ import annotations

from typing import Any, cast

import moderngl


def uniform(prog: moderngl.Program, name: str) -> moderngl.Uniform:
    """``prog[name]`` as the Uniform it is (moderngl types members as a union of four kinds)."""
    return cast(moderngl.Uniform, prog[name])


def set_depth(ctx: moderngl.Context, mask: bool, func: str) -> None:
    """Depth writes and test; moderngl's type stub lacks ``depth_mask``, a real property."""
    gl: Any = ctx
    gl.depth_mask, gl.depth_func = mask, func
