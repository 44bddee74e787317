"""``apply_below`` with its per-size geometry and per-width weights cached is the same bits as
the band computed from its definition on every call: the texels below the horizon, the map
sampled bilinearly at their mirrored directions (``sample_bilinear``), the grey-and-tint band
blended in with a smoothstep of the depth below the horizon."""

from __future__ import annotations

import numpy as np
import pytest

from seamirror.polar import mapping
from seamirror.polar.below import LUMA, BelowParams, apply_below, sample_bilinear, smoothstep


def direct_below(radiance, p: BelowParams, source_max=None) -> np.ndarray:
    n = radiance.shape[0]
    k = mapping.POLAR.k
    src = np.asarray(radiance, dtype=np.float32)
    out = src.copy()
    dirs = mapping.texel_directions(n, k)
    mask = dirs[..., 2] < 0.0
    d = dirs[mask]
    sky = sample_bilinear(src, mapping.polar_uv(d * np.array([1.0, 1.0, -1.0]), k))
    grey = (sky @ LUMA)[..., None]
    if source_max is not None:
        scale = np.minimum(1.0, source_max / np.maximum(grey, 1e-30)).astype(np.float32)
        sky, grey = sky * scale, grey * scale
    band = p.strength * np.asarray(p.tint, dtype=np.float32) * (grey + p.saturation * (sky - grey))
    depth = np.degrees(np.arcsin(-d[:, 2]))
    w = smoothstep(depth / p.blend_deg) if p.blend_deg > 0 else np.ones_like(depth)
    w = w.astype(np.float32)[:, None]
    out[mask] = (1.0 - w) * sky + w * band
    return out


@pytest.mark.parametrize("n", [64, 256])
@pytest.mark.parametrize("blend_deg", [0.0, 3.0, 8.0])
@pytest.mark.parametrize("source_max", [None, 20.0])
def test_apply_below_is_its_definition_bit_for_bit(n, blend_deg, source_max):
    rng = np.random.default_rng(n + int(blend_deg))
    image = (rng.random((n, n, 3)) * 50.0).astype(np.float32)
    p = BelowParams(saturation=0.7, tint=(0.9, 1.0, 1.1), blend_deg=blend_deg)
    for _ in range(2):  # the second call meets the cached geometry and weights
        got = apply_below(image, below=p, source_max=source_max)
        assert got.tobytes() == direct_below(image, p, source_max).tobytes()
    assert not np.array_equal(got, image)  # the band was written
