"""The constants the shaders share with Python, each taken from its one Python home.

The shader loader (:mod:`seamirror.gl.shaders`) writes every entry as a ``#define`` line ahead
of each shader's text. A shader file that uses one keeps its own default inside
``#ifndef NAME`` / ``#define NAME value`` / ``#endif``, so the file is valid GLSL alone; the
injected line wins, and tests/test_shared_constants.py fails when a default differs from the
value here or a shader defines one of these names outside such a guard.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from .. import tonemap
from ..constants import MAX_BANDS
from ..shading.facets import FACETS
from ..shading.filtering import FILTERING
from ..shading.moments import CODE_MAX, MOMENT_SLOPE, MOMENT_ZERO
from ..shading.sparkle import SPARKLE
from ..vertex.emboss import MIN_GAIN

SHARED: dict[str, int | float] = {
    "MAX_BANDS": MAX_BANDS,  # uniform arrays: geometry cascades and the bump band
    "FOOTPRINT_ANISO": FILTERING.aniso,  # filtering.glsl: along / across footprint limit
    "SKY_SPREAD": FILTERING.sky_spread,  # filtering.glsl: a mip level's spread per 4^lod
    "MIN_GAIN": MIN_GAIN,  # stage.glsl: the emboss weight's floor
    "CODE_MAX": CODE_MAX,  # modern_shade.glsl: 8-bit slope moments
    "MOMENT_ZERO": MOMENT_ZERO,
    "MOMENT_SLOPE": MOMENT_SLOPE,
    "SRGB_KNEE": tonemap.SRGB_KNEE,  # tonemap.glsl: the sRGB curve
    "SRGB_SLOPE": tonemap.SRGB_SLOPE,
    "SRGB_SCALE": tonemap.SRGB_SCALE,
    "SRGB_OFFSET": tonemap.SRGB_OFFSET,
    "SRGB_GAMMA": tonemap.SRGB_GAMMA,
    "ACES_A": tonemap.ACES_A,  # tonemap.glsl: Narkowicz's filmic fit
    "ACES_B": tonemap.ACES_B,
    "ACES_C": tonemap.ACES_C,
    "ACES_D": tonemap.ACES_D,
    "ACES_E": tonemap.ACES_E,
    "SPARKLE_MAX_COUNT": SPARKLE.max_count,  # sparkle.glsl: the Poisson count's terms
    "SPARKLE_NORMAL_FROM": SPARKLE.normal_from,  # ... and where its normal limit takes over
    "FACET_MU_NODES": FACETS.mu_nodes,  # facets.glsl: the averaged-Fresnel table
    "FACET_SIGMA_NODES": FACETS.sigma_nodes,
    "FACET_SIGMA_MAX": FACETS.sigma_max,
    "PI": math.pi,  # glint.glsl, reference.frag
    "TWO_PI": math.tau,
    "SQRT_PI": math.sqrt(math.pi),
}


def glsl_literal(value: int | float) -> str:
    """``value`` as a GLSL literal of its Python type: an int stays an int, a float keeps a
    decimal point or exponent (repr: the shortest text that reads back as the same double)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"a shared constant is an int or a float, not {value!r}")
    if isinstance(value, int):
        return str(value)
    text = repr(float(value))
    if not math.isfinite(value):
        raise ValueError(f"a shared constant is finite, not {text}")
    return text if any(c in text for c in ".e") else text + ".0"


def define_lines(values: Mapping[str, int | float | str]) -> str:
    """``#define NAME value`` lines, one per entry (strings verbatim, numbers as literals)."""
    return "".join(
        f"#define {k} {v if isinstance(v, str) else glsl_literal(v)}\n" for k, v in values.items()
    )
