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
``_CRUSH``  rib crushing (``gc``): the larger of the von Mises ratio of the rib web
            with the held crushing line load ``W`` added to its vertical membrane
            resultant and of the buckling interaction ``R_c + R_s²`` (rib web plate
            under the cover line loads and its shear), :func:`crushing_pairs`
=========== ===================================================================

**Crushing line load** (Brazier 1927; Niu, *Airframe Structural Design*, 1988, the wing
rib chapter, "crushing load"): a cover of spanwise load intensity N (tension positive)
on a box bent to curvature κ presses on its supports with ``p = N κ`` per unit cover
area (the equilibrium of a curved membrane, Laplace: p = N/R), towards the box inside
for both covers (compressed upper cover, tensioned lower cover under positive bending,
and the reverse); the covers lie straight between the ribs, so each rib collects the
half bays either side: the rib web line load per unit chord at the cover edge is
``w = Σ_bays ½ L_bay p_bay`` (L the bay length; ``N κ s`` with s the rib pitch for
uniform bays; at the tip rib the inboard half bay alone). With the covers at ±h/2 of a
box carrying the moment M alone: ``N = M/(b h)``, ``κ = M/(E I)``,
``w = M² s/(E I b h)`` (Niu's form ``M² h t s/(2 E I²)`` with ``I = b t h²/2``).
"""
from __future__ import annotations

import numpy as np

from loadsfw.fe.shell_section import isotropic_plane_stress
from loadsfw.sizing.constraints import farrar_ratio

from .mesh import GROUPS
from .stress import shell_strains, von_mises

_SKIN, _WEB, _ROD, _PANEL, _CRUSH = 0, 1, 2, 3, 4


def _von_mises_ratio(q, t, teff, b, Ny):
    """(g, ∂g/∂t, ∂g/∂A) of the von Mises ratio, the larger of the two fibres, of held
    resultants ``Nx`` (on t̄ = t + A/b), ``Ny`` (given: the crushing family adds its line
    load), ``Nxy``, ``Mb`` and allowables ``Ft``/``Fc`` (F_t when σ_x + σ_y ≥ 0)."""
    sm = np.stack([q["Nx"] / teff, Ny / t, q["Nxy"] / t], axis=-1)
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
    return best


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
        if fam == _CRUSH:
            # the vertical membrane resultant with the cover line load: N_v = N_y − W
            Nv = q["Ny"] - q["W"]
            gs, dts, _ = _von_mises_ratio(q, t, teff, b, Nv)
            D = q["Dp"]
            Rc = np.maximum(-Nv, 0.0) / t / (q["kp"] * D * (t / q["ap"]) ** 2)
            Rs = (q["Nxy"] / t / (q["ks"] * D * (t / q["bw"]) ** 2)) ** 2
            gb, dtb = Rc + Rs, -3.0 * Rc / t - 6.0 * Rs / t
            take = gb > gs
            out.append((q["gc"], np.where(take, gb, gs), q["it"], np.where(take, dtb, dts),
                        q["ia"], 0 * t, q["row"]) + tag)
            continue
        best = _von_mises_ratio(q, t, teff, b, q["Ny"])
        out.append((q["gs"], best[0], q["it"], best[1], q["ia"], best[2], q["row"]) + tag)
        D = q["Dp"]
        if fam == _SKIN:
            sx, tau = q["Nx"] / teff, q["Nxy"] / t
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
            g = np.abs(q["Nxy"] / t) / tcr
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


def load_intensity(key_q, area, t, sx, key_b, sig, A, length, n_keys):
    """Area-weighted spanwise load intensity ``N = (Σ_q σ_x t A_q + Σ_s σ_s A ℓ_s) / Σ_q
    A_q`` (n_keys, C) [N/m] of the panels ``key_q`` (skin quads: area, thickness, σ_x
    (n_q, C)) and ``key_b`` (stringer beams: σ (n_b, C), area, length); tension
    positive."""
    W = np.bincount(key_q, area, n_keys)
    P = np.zeros((n_keys, sx.shape[1]))
    np.add.at(P, key_q, sx * (t * area)[:, None])
    np.add.at(P, key_b, sig * (A * length)[:, None])
    return P / W[:, None]


def cover_loads(m, U, bay, t_q, A_b, mat, span_elements: int):
    """Per cell of ``bay``: ``(N_upper, N_lower, κ, L)`` for the displacement columns U
    (nodes, 6, C): the covers' spanwise load intensities (n_cells, C) [N/m] (skin and
    stringers, :func:`load_intensity`, thicknesses ``t_q`` per quad, areas ``A_b`` per
    beam), the bending curvature ``κ = (ε̄_lower − ε̄_upper) / h`` (n_cells, C) [1/m]
    (ε̄ the area-weighted spanwise membrane strain of the cover's skin quads in the cell,
    h the distance of the two covers' area centroids; positive when the lower cover is
    stretched) and the bay length L (n_cells,) [m]."""
    q = np.nonzero((m.quad_bay == bay) & (m.quad_group <= 1))[0]
    xq = m.xyz[m.quads[q]]
    eps = np.stack([shell_strains(xq, U[m.quads[q], :, c])[0] for c in range(U.shape[2])],
                   axis=1)                                               # (n_q, C, 3)
    g = m.quad_group[q]
    Q = isotropic_plane_stress(mat.E[g], mat.nu[g])
    sx = np.einsum("nj,ncj->nc", Q[:, 0, :], eps)
    area = 0.5 * np.linalg.norm(np.cross(xq[:, 2] - xq[:, 0], xq[:, 3] - xq[:, 1]), axis=1)
    nc = m.n_cells
    key = g * nc + m.quad_part[q]                       # upper cells, then lower cells
    up, lo = GROUPS.index("a_upper"), GROUPS.index("a_lower")
    b = np.nonzero((m.beam_bay == bay) & np.isin(m.beam_group, (up, lo)))[0]
    ga, gb = m.beams[b, 0], m.beams[b, 1]
    d = m.xyz[gb] - m.xyz[ga]
    lb = np.linalg.norm(d, axis=1)
    sig = np.einsum("nic,ni->nc", U[gb, :3] - U[ga, :3], d / lb[:, None]) / lb[:, None] \
        * mat.E[m.beam_group[b]][:, None]
    kb = (m.beam_group[b] == lo) * nc + m.beam_part[b]
    N = load_intensity(key, area, t_q[q], sx, kb, sig, A_b[b], lb, 2 * nc)
    Wa = np.bincount(key, area, 2 * nc)
    ex = np.zeros((2 * nc, eps.shape[1]))
    np.add.at(ex, key, eps[:, :, 0] * area[:, None])
    cen = np.zeros((2 * nc, 3))
    np.add.at(cen, key, xq.mean(axis=1) * area[:, None])
    ex, cen = ex / Wa[:, None], cen / Wa[:, None]
    h = np.linalg.norm(cen[:nc] - cen[nc:], axis=1)
    span = np.linalg.norm(xq[:, 1] - xq[:, 0], axis=1)
    L = span_elements * np.bincount(key, span, 2 * nc)[:nc] / np.bincount(key, None, 2 * nc)[:nc]
    return N[:nc], N[nc:], (ex[nc:] - ex[:nc]) / h[:, None], L


def crushing_line_load(covers, loads) -> np.ndarray:
    """Rib web line load per unit chord ``W = max(w_upper, w_lower, 0)`` (n_cells, R)
    [N/m] at each cover edge ``w = Σ_bays ½ L p`` of the inward cover pressures ``p_u =
    −N_u κ``, ``p_l = N_l κ`` (module docstring) under the load rows ``loads`` (R, C) of
    the columns of :func:`cover_loads` ``covers`` (the bays either side of the rib)."""
    w_u = w_l = 0.0
    for N_u, N_l, kap, L in covers:
        k = kap @ loads.T
        w_u = w_u - 0.5 * L[:, None] * (N_u @ loads.T) * k
        w_l = w_l + 0.5 * L[:, None] * (N_l @ loads.T) * k
    return np.maximum(np.maximum(w_u, w_l), 0.0)


def plate_compression_k(a, h) -> np.ndarray:
    """Compression buckling coefficient of a simply supported plate of loaded-edge width
    a and length h along the load, ``σ_cr = k π²E/(12(1−ν²)) (t/a)²``,
    ``k = min_m (m a/h + h/(m a))²`` over the half-waves m ≥ 1 along h (Timoshenko &
    Gere, *Theory of Elastic Stability*, 2nd ed., §9.2; Bruhn C5.2: k = 4 when h/a is an
    integer, ``(a/h + h/a)²`` for a wide plate h < a, the rib web between the covers)."""
    a, h = np.asarray(a, float), np.asarray(h, float)
    m0 = np.maximum(np.floor(h / a), 1.0)
    return np.minimum(*((m * a / h + h / (m * a)) ** 2 for m in (m0, m0 + 1.0)))


def crushing_pairs(web: dict, is_rib, cell, W, h, a, group) -> dict:
    """Crushing pairs of the rib elements among the web family ``web`` of one station
    (its held rib resultants and shear-buckling data, element index ``el`` into the
    per-element arrays ``is_rib``, ``cell`` (the rib quad's cell), ``h`` (rib height) and
    ``a`` (loaded-edge width: stiffener pitch or cell width)) under the line loads ``W``
    (n_cells, R) of :func:`crushing_line_load`; ``group(el)`` gives the constraint
    index of a rib element."""
    sel = np.nonzero(is_rib[web["el"]])[0]
    out = {k: v[sel] for k, v in web.items() if k not in ("gs", "gb")}
    el = out["el"]
    gid = {int(e): group(int(e)) for e in np.unique(el)}
    out["gc"] = np.array([gid[int(e)] for e in el], int)
    out["cell"] = cell[el]
    out["W"] = W[cell[el], out["row"]]
    out["ap"] = a[el]
    out["kp"] = plate_compression_k(a[el], h[el])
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
    grb = m.beam_group[bsel]
    cov = np.where(grb == GROUPS.index("a_upper"), 0, 1)
    kb = cov * 100000 + m.beam_part[bsel]
    j = np.minimum(np.searchsorted(uk, kb), len(uk) - 1)
    on = is_str & (uk[j] == kb) if len(uk) else np.zeros(len(bsel), bool)
    N_c = np.maximum(-load_intensity(pid, area[sk], t0[sk], sx[sk], j[on], sig[on],
                                     A_str[on], l_str[on], len(uk)), 0.0)   # (n_p, R)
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
