"""Constraint ratios of the shell-sizing pairs (element × load row) at a sizing x, with
their analytic derivatives (the formulas of :mod:`.sizing`'s module docstring), and the
Farrar pairs of the skin panels of a bay (:func:`panel_pairs`).

Every family holds, per pair, the **stress resultants** of the analysed sizing (held
within a sizing call) and the variable indices that set the stresses:

=========== ===================================================================
family      ratios
=========== ===================================================================
``_SKIN``   von Mises at both fibres (``gs``), plate buckling ``R_c + R_s²`` (``gb``)
``_WEB``    von Mises at both fibres (``gs``), shear buckling ``|τ|/τ_cr`` (``gb``);
            spar webs and rib webs
``_ROD``    ``|σ|/F`` of stringers and caps (``gs``)
``_PANEL``  Farrar stiffened-panel ratio of a skin panel between two spars and two
            ribs (``gp``), :func:`farrar_ratio`
=========== ===================================================================
"""
from __future__ import annotations

import numpy as np

from loadsfw.sizing.constraints import farrar_ratio

from .mesh import GROUPS
from .stress import von_mises

_SKIN, _WEB, _ROD, _PANEL = 0, 1, 2, 3


def pair_values(pairs: dict, x):
    """(group, g, var_t, dg/dt, var_a, dg/dA, row, family, index in family) of every
    element × row pair of ``pairs`` at x."""
    x = np.asarray(x, float)
    out = []
    for fam, q in pairs.items():
        here = np.arange(len(q["row"]))
        t = np.where(q["it"] >= 0, x[np.maximum(q["it"], 0)], 0.0)
        A = np.where(q["ia"] >= 0, x[np.maximum(q["ia"], 0)], 0.0)
        b = q["b"]
        teff = t + A / b
        tag = (fam + 0 * here, here)
        if fam == _PANEL:
            g, dg = farrar_ratio(q["N"], q["E"], q["L"], teff, q["F"])
            out.append((q["gp"], g, q["it"], dg, q["ia"], dg / b, q["row"]) + tag)
            continue
        if fam == _ROD:
            s = q["S"] / teff
            F = np.where(s >= 0, q["Ft"], q["Fc"])
            g = np.abs(s) / F
            dt = np.where(q["it"] >= 0, -g / teff, 0.0)
            da = -g / (b * teff)
            out.append((q["gs"], g, q["it"], dt, q["ia"], da, q["row"]) + tag)
            continue
        sm = np.stack([q["Nx"] / teff, q["Ny"] / t, q["Nxy"] / t], axis=-1)
        dsm_t = np.stack([-sm[:, 0] / teff, -sm[:, 1] / t, -sm[:, 2] / t], axis=-1)
        dsm_a = np.stack([-sm[:, 0] / (b * teff), 0 * t, 0 * t], axis=-1)
        sb = q["Mb"] / t[:, None] ** 2
        dsb_t = -2.0 * sb / t[:, None]
        best = None
        for sgn in (1.0, -1.0):
            s = sm + sgn * sb
            vm = von_mises(s)
            F = np.where(s[:, 0] + s[:, 1] >= 0, q["Ft"], q["Fc"])
            grad = np.stack([(2 * s[:, 0] - s[:, 1]), (2 * s[:, 1] - s[:, 0]),
                             6 * s[:, 2]], axis=-1) / (2 * np.maximum(vm, 1e-300))[:, None]
            g = vm / F
            dt = np.einsum("ni,ni->n", grad, dsm_t + sgn * dsb_t) / F
            da = np.einsum("ni,ni->n", grad, dsm_a) / F
            if best is None:
                best = [g, dt, da]
            else:
                take = g > best[0]
                for k, v in enumerate((g, dt, da)):
                    best[k] = np.where(take, v, best[k])
        out.append((q["gs"], best[0], q["it"], best[1], q["ia"], best[2], q["row"]) + tag)
        D = q["Dp"]
        if fam == _SKIN:
            sx, tau = sm[:, 0], sm[:, 2]
            scr = q["kc"] * D * (t / b) ** 2
            tcr = q["ks"] * D * (t / b) ** 2
            Rc = np.maximum(-sx, 0.0) / scr
            Rs = (tau / tcr) ** 2
            g = Rc + Rs
            dt = Rc * (-1.0 / teff - 2.0 / t) - 6.0 * Rs / t
            da = Rc * (-1.0 / (b * teff))
            out.append((q["gb"], g, q["it"], dt, q["ia"], da, q["row"]) + tag)
        else:
            tcr = q["ks"] * D * (t / q["bw"]) ** 2
            g = np.abs(sm[:, 2]) / tcr
            out.append((q["gb"], g, q["it"], -3.0 * g / t, q["ia"], 0 * g, q["row"]) + tag)
    return [np.concatenate(z) for z in zip(*out)]


def prune(pairs: dict, x, keep_rows: int) -> dict:
    """Keep, per element and constraint, the ``keep_rows`` load rows with the largest
    ratios at x (the governing rows; the rest cannot govern unless the sizing changes the
    stress components' proportions)."""
    grp, g, *_, fam, idx = pair_values(pairs, x)
    el = np.empty(len(g), int)
    for f, q in pairs.items():
        m = fam == f
        el[m] = q["el"][idx[m]]
    order = np.lexsort((-g, el, fam, grp))
    key = np.stack([grp, fam, el], axis=1)[order]
    new = np.r_[True, np.any(np.diff(key, axis=0) != 0, axis=1)]
    start = np.maximum.accumulate(np.where(new, np.arange(len(order)), 0))
    rank = np.arange(len(order)) - start
    sel = order[(rank < keep_rows) & (grp[order] >= 0)]
    out = {}
    for f, q in pairs.items():
        mask = np.zeros(len(q["row"]), bool)
        mask[idx[sel][fam[sel] == f]] = True
        out[f] = {k: v[mask] for k, v in q.items()}
    return out


def panel_pairs(sh, qsel, grpq, part, with_str, ia, b, a_rib, area, t0, sx, bsel, is_str,
                sig, A_str, l_str, mat, opts, group) -> dict:
    """Farrar pairs of the skin panels (cover × cell) of one bay: the compressive load
    intensity ``N = (Σ_q σ_x t A_q + Σ_s σ_s A ℓ_s) / Σ_q A_q`` per load row, held (module
    docstring of :mod:`.sizing`), stored as ``N`` = max(−N, 0). Per quad of the bay
    (``qsel``): group, cell, has-a-stringer mask, stringer variable, pitch b, rib pitch,
    area, thickness, spanwise membrane stress ``sx`` (n_q, R); per beam (``bsel``): the
    stringer mask, axial stress ``sig`` (n_b, R), area and length; ``group(kind, part,
    owner)`` gives the constraint index."""
    m = sh.mesh
    sk = np.nonzero(with_str)[0]
    key = grpq[sk] * 100000 + part[sk]
    uk, pid = np.unique(key, return_inverse=True)
    R = sx.shape[1]
    W = np.bincount(pid, area[sk], len(uk))
    P = np.zeros((len(uk), R))
    np.add.at(P, pid, sx[sk] * (t0[sk] * area[sk])[:, None])
    grb = m.beam_group[bsel]
    cov = np.where(grb == GROUPS.index("a_upper"), 0, 1)
    kb = cov * 100000 + m.beam_part[bsel]
    j = np.minimum(np.searchsorted(uk, kb), len(uk) - 1)
    on = is_str & (uk[j] == kb) if len(uk) else np.zeros(len(bsel), bool)
    np.add.at(P, j[on], sig[on] * (A_str[on] * l_str[on])[:, None])
    N_c = np.maximum(-P / W[:, None], 0.0)                               # (n_p, R)
    first = np.zeros(len(uk), int)
    first[pid[::-1]] = sk[::-1]                                         # a quad of each panel
    n_q = np.bincount(pid, minlength=len(uk))
    b_p = np.bincount(pid, b[sk], len(uk)) / n_q
    L_p = np.bincount(pid, a_rib[sk], len(uk)) / n_q
    g_ = grpq[first]
    gp = [group("panel_buckling", f"{'upper' if g == 0 else 'lower'}_skin/b{c}", a)
          for g, c, a in zip(g_, part[first], ia[first])]

    def rep(v):
        return np.repeat(np.asarray(v), R)
    return {"gp": rep(gp), "it": rep(sh.quad_var[qsel[first]]), "ia": rep(ia[first]),
            "b": rep(b_p), "N": N_c.ravel(), "L": rep(L_p), "E": rep(mat.E[g_]),
            "F": rep(np.full(len(uk), opts.farrar_efficiency)),
            "row": np.tile(np.arange(R), len(uk)), "el": np.repeat(np.arange(len(uk)), R)}
