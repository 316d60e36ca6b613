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
Variables that own no constraint keep their value. A constraint block with a ``link(x)``
(a design rule tying one variable to others, e.g. the stringer area to its skin,
:mod:`.proportions`) is applied after each update, so the tied variable follows the
others' new values in the same pass.

**Re-analysis.** A problem whose constraint values hold the internal load distribution of
one analysis (the shell wing box: stress resultants of the analysed sizing) offers
``reanalyse(x)`` — the same loads, the structure re-analysed at x. Then
``fully_stressed(..., reanalyses=N)`` repeats *re-analyse → resizing passes* until the
structural mass changes by less than ``reanalysis_tol`` (relative) between two
analyses, at most N times: the stresses redistribute between redundant members within
the call, not one step per loop iteration. Stress-ratio resizing of a redundant structure
converges linearly, often slowly (load moving to the stiffer path, the other member
thinning geometrically towards its gauge: Haftka & Gürdal §9.1.2), so the outer
fixed-point iteration ``y ← G(y)`` (``y = ln x`` of the free variables, G one analysis
and its passes) is accelerated by Anderson mixing (Walker & Ni, SIAM J. Numer. Anal. 49,
2011, type II, memory ``m``): ``y ← G(y) − ΔG γ``, γ the least-squares fit of the
residual ``f = G(y) − y`` by the last residual differences ΔF, then clipped to the bounds;
the memory restarts when the residual grows (a safeguard: the step then is the plain
``G(y)``).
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
    problem: object = None         # the problem of the last analysis
    analyses: int = 1              # analyses (1 + re-analyses)


def fully_stressed(problem, x0, lower, upper, inner_iterations: int = 5,
                   max_change: float = 2.0, tol: float = 1e-3,
                   exponent_strength: float = 1.0, free=None, reanalyses: int = 0,
                   reanalysis_tol: float = 1e-4, memory: int = 4) -> FSDResult:
    """Stress-ratio resizing of ``problem`` (a :class:`~loadsfw.sizing.problem.BoxSizingProblem`)
    from x0; the constraints' own exponents (buckling) multiply ``exponent_strength``.
    With ``reanalyses`` > 0 and a problem that has ``reanalyse(x)``: up to that many
    re-analyses, Anderson-accelerated (module docstring)."""
    r = _passes(problem, x0, lower, upper, inner_iterations, max_change, tol,
                exponent_strength, free)
    r.problem = problem
    rebuild = getattr(problem, "reanalyse", None)
    if rebuild is None or reanalyses <= 0:
        return r
    lo, hi = np.log(np.asarray(lower, float)), np.log(np.asarray(upper, float))
    free = np.ones(len(r.x), bool) if free is None else np.asarray(free, bool)
    y = np.log(np.maximum(np.clip(np.asarray(x0, float), lower, upper), 1e-300))
    dG, dF, prev = [], [], None
    best = np.inf
    mass = problem.mass(r.x)
    calm = False
    hist = list(r.history)
    for j in range(1, reanalyses + 1):
        g_y = np.log(np.maximum(r.x, 1e-300))
        f = np.where(free, g_y - y, 0.0)
        if prev is not None:
            dG.append(g_y - prev[0])
            dF.append(f - prev[1])
            del dG[:len(dG) - memory], dF[:len(dF) - memory]
        prev = (g_y, f)
        res = float(np.linalg.norm(f))
        if res > 2.0 * best:                        # safeguard: restart the memory
            dG, dF = [], []
        best = min(best, res)
        y_new = g_y
        if dF:
            F = np.array(dF).T
            gam = np.linalg.lstsq(F, f, rcond=None)[0]
            y_new = g_y - np.array(dG).T @ gam
        y = np.where(free, np.clip(y_new, lo, hi), g_y)
        x_next = np.where(free, np.exp(y), r.x)        # fixed variables bit-exact
        problem = rebuild(x_next)
        r = _passes(problem, x_next, lower, upper, inner_iterations, max_change, tol,
                    exponent_strength, free)
        new = problem.mass(r.x)
        hist.append({"analysis": j + 1, "mass": new, "max_g": float(r.constraints.g.max(
            initial=0)), "residual": res})
        small = abs(new - mass) <= reanalysis_tol * abs(new)
        done = small and calm                       # two small changes in a row (not
        calm = small                                # a turning point of the mass)
        mass = new
        if done:
            break
    r.converged = done
    r.problem, r.analyses, r.history = problem, j + 1, hist
    return r


def _passes(problem, x0, lower, upper, inner_iterations, max_change, tol,
            exponent_strength, free) -> FSDResult:
    """The resizing passes under one analysis (module docstring)."""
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
        for blk in getattr(problem, "blocks", ()):       # design rules linking variables
            link = getattr(blk, "link", None)
            if link is not None:
                x_new = np.where(free, np.clip(link(x_new), lower, upper), x_new)
        change = float(np.max(np.abs(x_new / x - 1.0))) if n else 0.0
        x = x_new
        cs = problem.evaluate(x)
        hist.append({"iteration": it, "mass": problem.mass(x), "max_g": float(cs.g.max(initial=0)),
                     "max_change": change})
        if change < tol:
            converged = True
            break
    return FSDResult(x, cs, it, converged, hist)
