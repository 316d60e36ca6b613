"""Fully-stressed design by stress-ratio resizing.

Each variable is resized by the ratio of the constraints it owns (the skin thickness by
its skin's strength and plate-buckling ratios, a stringer area by its stringer strength
and Farrar panel ratios, a web by its strength and shear-buckling ratios, a cap by its
strength ratio)::

    x_new = clip(x · max_c g_c^η_c, lower, upper)

with the exponent η = 1/α: 1 where the ratio goes as 1/x (stress), 1/3 where it goes as
1/x³ (plate buckling: σ ∝ 1/t, σ_cr ∝ t²), so that one step lands on g = 1 when the
others stay fixed (Haftka & Gürdal, *Elements of Structural Optimization*, 3rd ed., 1992,
§9.1; Kicher 1966); a constraint may carry its own local exponent ``−g/(x ∂g/∂x)``, as
the fuselage shell's do (:mod:`.fuselage`): a Newton step on ln g. A step is limited to
a factor ``max_change`` and the update repeated ``inner_iterations`` times under the
same loads (the stresses redistribute between the parts of a box as it is resized).
Variables that own no constraint keep their value.
"""
from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass
class FSDResult:
    x: np.ndarray
    constraints: object            # ConstraintSet at x
    iterations: int
    converged: bool
    history: list


def fully_stressed(problem, x0, lower, upper, inner_iterations: int = 5,
                   max_change: float = 2.0, tol: float = 1e-3,
                   exponent_strength: float = 1.0, free=None) -> FSDResult:
    """Stress-ratio resizing of ``problem`` (a :class:`~loadsfw.sizing.problem.BoxSizingProblem`)
    from x0; the constraints' own exponents (buckling) multiply ``exponent_strength``."""
    x = np.clip(np.asarray(x0, float), lower, upper)
    n = len(x)
    free = np.ones(n, bool) if free is None else np.asarray(free, bool)
    hist = []
    converged = False
    cs = problem.evaluate(x)
    it = 0
    for it in range(1, inner_iterations + 1):
        ratio = np.full(n, -np.inf)
        own = cs.owner >= 0
        r = np.maximum(cs.g[own], 0.0) ** (cs.exponent[own] * exponent_strength)
        np.maximum.at(ratio, cs.owner[own], r)
        has = np.isfinite(ratio) & free
        ratio = np.where(has, np.clip(ratio, 1.0 / max_change, max_change), 1.0)
        x_new = np.clip(x * ratio, lower, upper)
        change = float(np.max(np.abs(x_new / x - 1.0))) if n else 0.0
        x = x_new
        cs = problem.evaluate(x)
        hist.append({"iteration": it, "mass": problem.mass(x), "max_g": float(cs.g.max(initial=0)),
                     "max_change": change})
        if change < tol:
            converged = True
            break
    return FSDResult(x, cs, it, converged, hist)
