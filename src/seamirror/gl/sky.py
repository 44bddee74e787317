"""The sky pass's uniforms, shared by every 8-bit pipeline that draws its sky with sky.frag."""

from __future__ import annotations

import moderngl

from .uniforms import uniform

NO_DISC = (0.0, 0.0, 1.0, 0.0)  # radius 0: no disc


def set_sky_uniforms(prog: moderngl.Program, k: float, show: bool, sun_disc) -> None:
    """The polar map on unit 1 at ``k``, shown or black, and the analytic disc ``sun_disc``
    (``pipelines.base.sky_disc``: direction, angular radius[, display RGB[, direction to the
    sun lighting a moon's phase, or None[, how much of the sky behind it shows]]]) or None for
    no disc."""
    uniform(prog, "u_k").value = k
    uniform(prog, "u_env").value = 1
    uniform(prog, "u_show").value = int(show)
    uniform(prog, "u_sun").value = (
        NO_DISC if sun_disc is None else (*(float(c) for c in sun_disc[0]), float(sun_disc[1]))
    )
    colour = sun_disc[2] if sun_disc is not None and len(sun_disc) > 2 else (1.0,) * 3
    uniform(prog, "u_sun_rgb").value = tuple(float(c) for c in colour)
    lit = sun_disc[3] if sun_disc is not None and len(sun_disc) > 3 else None
    uniform(prog, "u_lit_from").value = NO_DISC if lit is None else (*(float(c) for c in lit), 1.0)
    behind = sun_disc[4] if sun_disc is not None and len(sun_disc) > 4 else 1.0
    uniform(prog, "u_sun_behind").value = float(behind)
