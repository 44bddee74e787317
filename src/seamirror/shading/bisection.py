"""A bisection's comparisons with fewer evaluations of f: the same answer, bit for bit.

A bisection of n steps on a monotone f compares f(mid) with a target at n midpoints. Where f
is expensive (the whitecaps' calibration: a Monte Carlo mean over 200 000 channel
probabilities) most of those comparisons are foregone once f is known on either side of the
root close to it. ``Comparisons`` first narrows a bracket of the root with the regula falsi
(Illinois variant) on f itself, remembering every point it evaluates; it then answers each
midpoint's comparison from those points where monotonicity decides it, and evaluates f only
where none does. A bisection that asks it walks exactly the path it walks evaluating f at every
midpoint, so its result has the same bits, with f evaluated ~6 times instead of ~22.

Monotone in floating point: f is a mean of monotone terms, each rounded (~1e-16 relative),
so the computed f strays from a monotone function by ~1e-15 relative at most. A known point
decides only if its f is clear of the target by ``MARGIN`` (relative), far more than that:
then every point beyond it compares as it does. A point nearer the target than the margin
decides nothing, and f is evaluated around it as the plain bisection does.
"""

from __future__ import annotations

import math
from collections.abc import Callable

MARGIN = 1e-12  # how far (relative) a known f must be from the target to decide anything
# False: every comparison evaluates f and ``narrow`` does nothing, the plain bisection (what
# ``seamirror bench --dataset`` times the calibration against)
DECIDE_FROM_KNOWN = True


class Comparisons:
    """``above(x)`` is f(x) > target, for f monotone (``increasing`` or decreasing)."""

    def __init__(self, f: Callable[[float], float], target: float, increasing: bool) -> None:
        self.f, self.target, self.increasing = f, float(target), bool(increasing)
        self.evaluations = 0
        self._values: dict[float, float] = {}
        self._over: float | None = None  # the known x nearest the root with f(x) clear above
        self._under: float | None = None  # ... and clear below the target

    def value(self, x: float) -> float:
        """f(x), evaluated once per x and remembered (as a bound where clear of the target)."""
        v = self._values.get(x)
        if v is not None:
            return v
        v = self._values[x] = float(self.f(x))
        self.evaluations += 1
        clear = MARGIN * abs(self.target)
        # f increasing: the points above the target lie right of the root, so the nearest
        # is the leftmost; decreasing, the rightmost; below the target the other way round
        if v > self.target + clear:
            if self._over is None or (x < self._over) == self.increasing:
                self._over = x
        elif v < self.target - clear:
            if self._under is None or (x > self._under) == self.increasing:
                self._under = x
        return v

    def above(self, x: float) -> bool:
        """f(x) > target, the bisection's comparison: from a known point where one decides."""
        if DECIDE_FROM_KNOWN and x not in self._values:
            over, under = self._over, self._under
            if over is not None and (x >= over if self.increasing else x <= over):
                return True
            if under is not None and (x <= under if self.increasing else x >= under):
                return False
        return self.value(x) > self.target

    def narrow(
        self,
        guess: tuple[float, float],
        bounds: tuple[float, float],
        width: float,
        log: bool = False,
        tries: int = 8,
    ) -> None:
        """Evaluate f where the Illinois regula falsi puts the root of f - target, from the
        bracket ``guess`` (widened toward ``bounds`` until f - target changes sign in it),
        until the known points bracket the root within ``width`` or ``tries`` steps are
        spent (the bisection then evaluates what is left undecided: at worst ``tries`` + 2
        more evaluations than a plain one, never a different answer). ``log``: interpolate
        log f (a coverage falling like a Gaussian tail is nearly linear there)."""
        if not DECIDE_FROM_KNOWN:
            return
        target = self.target
        log = log and target > 0.0
        sign = 1.0 if self.increasing else -1.0  # h rises from a to b

        def h(x: float) -> float:
            v = self.value(x)
            if not log:
                return sign * (v - target)
            return sign * (math.log(v / target) if v > 0.0 else -math.inf)

        lo, hi = bounds
        a, b = (min(max(g, lo), hi) for g in guess)
        if b - a < width:
            a, b = max(lo, a - width), min(hi, b + width)
        ha, hb = h(a), h(b)
        # widen until the sign changes: the root lies right of b where h(b) < 0
        for _ in range(64):
            if ha <= 0.0 <= hb:
                break
            step = 2.0 * (b - a)
            if hb < 0.0:
                if b >= hi:
                    return  # no root inside: the known end decides every midpoint
                a, ha = b, hb
                b = min(hi, b + step)
                hb = h(b)
            else:
                if a <= lo:
                    return
                b, hb = a, ha
                a = max(lo, a - step)
                ha = h(a)
        else:
            return
        if ha == 0.0 or hb == 0.0:
            return
        side = 0
        for _ in range(tries):
            if b - a <= width:
                return
            if math.isinf(ha) or math.isinf(hb):
                x = 0.5 * (a + b)
            else:
                x = (hb * a - ha * b) / (hb - ha)
                x = min(max(x, a + 1e-3 * (b - a)), b - 1e-3 * (b - a))
            hx = h(x)
            if hx > 0.0:
                b, hb = x, hx
                if side == 1:
                    ha *= 0.5  # Illinois: the end kept twice running weighs half
                side = 1
            elif hx < 0.0:
                a, ha = x, hx
                if side == -1:
                    hb *= 0.5
                side = -1
            else:
                return
