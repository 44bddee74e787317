"""The one exposure and tone-map path from linear radiance to 8-bit display values.

display = srgb_encode(filmic(exposure * linear)), per channel: every image for people goes
through it (the classic 8-bit map, envmap's PNG and preview, the HDR pipelines' final image),
so the same radiance looks the same everywhere. NumPy only; shaders carry a GLSL twin.
"""

from __future__ import annotations

import numpy as np

# IEC 61966-2-1 (sRGB) encoding: y = SRGB_SLOPE x up to SRGB_KNEE, else
# SRGB_SCALE x^(1 / SRGB_GAMMA) - SRGB_OFFSET. Shared with tonemap.glsl (gl/shared.py).
SRGB_KNEE = 0.0031308
SRGB_SLOPE = 12.92
SRGB_SCALE = 1.055
SRGB_OFFSET = 0.055
SRGB_GAMMA = 2.4
# Narkowicz's ACES fit x (A x + B) / (x (C x + D) + E); shared with tonemap.glsl.
ACES_A = 2.51
ACES_B = 0.03
ACES_C = 2.43
ACES_D = 0.59
ACES_E = 0.14


def srgb_encode(x: np.ndarray) -> np.ndarray:
    """Linear -> sRGB-encoded value (IEC 61966-2-1 piecewise curve), float in, float out.

    Negative values are mirrored (sign * f(|x|), the scRGB extension); values above 1 follow
    the power segment (no clamp here: clamping belongs to whoever quantises).
    """
    x = np.asarray(x, dtype=np.float64)
    a = np.abs(x)
    y = np.where(
        a <= SRGB_KNEE, SRGB_SLOPE * a, SRGB_SCALE * np.power(a, 1.0 / SRGB_GAMMA) - SRGB_OFFSET
    )
    return np.copysign(y, x)


def srgb_decode(x: np.ndarray) -> np.ndarray:
    """sRGB-encoded value -> linear (inverse of :func:`srgb_encode`), float in, float out."""
    x = np.asarray(x, dtype=np.float64)
    a = np.abs(x)
    y = np.where(a <= 0.04045, a / SRGB_SLOPE, np.power((a + SRGB_OFFSET) / SRGB_SCALE, SRGB_GAMMA))
    return np.copysign(y, x)


def filmic(x: np.ndarray) -> np.ndarray:
    """Narkowicz's fit of the ACES filmic curve, linear scene -> linear display, clipped to 0..1.

    f(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14): f(0) = 0, f(0.18) ~ 0.27, f(1) ~ 0.80,
    monotonic, reaching 1 near x ~ 10: a soft shoulder so bright skies keep their gradients.
    """
    x = np.maximum(np.asarray(x, dtype=np.float64), 0.0)
    return np.clip(x * (ACES_A * x + ACES_B) / (x * (ACES_C * x + ACES_D) + ACES_E), 0.0, 1.0)


def hue_hold(exposed: np.ndarray, knee: float, ceiling: float) -> np.ndarray:
    """Exposed radiance ``exposed`` (..., 3) whose brightest channel m passes ``knee``, scaled
    as a whole (its hue held) so that m rolls off toward ``ceiling`` instead of clipping:

        h(m) = knee + (ceiling - knee) v / (1 + v),  v = ln(m / knee) knee / (ceiling - knee)

    h(knee) = knee with slope 1 (no kink in a sky's gradient), h rises in log m without bound
    in m yet never reaches ``ceiling``: the aureole keeps a gradient over decades of radiance
    and stays below a disc held at a higher shoulder. ``knee <= 0``: unchanged. Homogeneous:
    hue_hold(e x, e k, e c) = e hue_hold(x, k, c), so it may be applied before exposure with
    the knee and ceiling divided by it. tonemap.glsl's hue_hold is the twin.
    """
    x = np.asarray(exposed, dtype=np.float64)
    if knee <= 0.0:
        return x
    m = np.max(x, axis=-1, keepdims=True)
    span = ceiling - knee
    v = np.log(np.maximum(m, knee) / knee) * (knee / span)
    h = knee + span * v / (1.0 + v)
    return np.where(m > knee, x * (h / np.maximum(m, np.finfo(np.float64).tiny)), x)


def tone_map(linear: np.ndarray, exposure: float = 1.0) -> np.ndarray:
    """Display values 0..1: srgb_encode(filmic(exposure * linear)), applied per channel."""
    return srgb_encode(filmic(exposure * np.asarray(linear, dtype=np.float64)))


def to_uint8(display: np.ndarray) -> np.ndarray:
    """Quantise display values 0..1 to 8-bit codes (round to nearest)."""
    return np.round(np.clip(display, 0.0, 1.0) * 255.0).astype(np.uint8)
