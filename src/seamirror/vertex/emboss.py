"""The emboss parameters of the classic passes (uniforms of ``gl/shaders/stage.glsl``); the
NumPy twin of that stage, which the tests compare with the shader, is ``testing.vertex_stage``.

Emboss: cos_i of the bump-perturbed normal is, to first order, c - G . grad h with
G = N_z (E_xy - c N_xy) (for a surface z = H + h with unit normal N and E toward the eye). The
bump image stores b = 0.5 + h * scale, sampled at u = P_xy / L, so
g (b(u) - b(u + delta)) ~= -g scale L grad h . delta. Choosing
delta = -|dF/dc| G / (g scale L) makes F_v + g (b(u) - b(u + delta)) equal the exact Fresnel of the
perturbed normal to first order; delta points away from the eye, so the subtracted image appears
shifted toward the viewer (the seed's "perturbation towards the eye").

Headroom: the 8-bit pass 1 clamps F_v + g b at 1, which near grazing (F_v -> 1) would lose the
bump and darken the horizon once pass 2 subtracts. The gain is therefore chosen per vertex,
g_v = clamp(1 - F_v, MIN_GAIN, g), and delta divides by g_v, so the emboss keeps its first-order
value while pass 1 stays below 1.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Emboss:
    gain: float = 0.25  # g: largest weight of the bump image in passes 1 and 2
    scale: float = 0.0  # b = 0.5 + h * scale (1/m); 0 means no bumps
    tile_m: float = 1.0  # L, metres of sea per bump tile
    max_shift: float = 0.02  # |delta| cap in texture units: first order holds for small shifts

    def as_vec4(self) -> tuple[float, float, float, float]:
        return (self.gain, self.scale, self.tile_m, self.max_shift)


MIN_GAIN = 0.02  # below this the shift would need to be huge; such vertices are near grazing
