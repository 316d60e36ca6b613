"""Strength and stability constraints of wingbox sections under ultimate cut loads.

Every constraint is a ratio ``g ≤ 1``, the maximum over the load rows of a station and
over the evaluation points of its wall (or node), with the analytic gradient of the
governing (row, point) with respect to the section variables (chain rule through
:func:`loadsfw.sizing.boxstress.influence`).

========================= ==============================================================
kind                      ratio
========================= ==============================================================
``strength`` (skins,      von Mises ``√(σ² + 3τ²) / F`` (F = σ_t in tension, σ_c in
webs)                     compression), ``σ = E ε``, ``τ = q / t``
``strength`` (stringers,  ``|E ε| / F`` of the stringer / cap material
caps)
``skin_buckling``         plate between stringers, simply supported (Bruhn ch. C5;
                          NACA TN 3781/3785 — Gerard & Becker): ``R_c + R_s² ≤ 1`` with
                          ``R_c = σ_c / σ_cr``, ``σ_cr = k_c π²E/(12(1−ν²)) (t/b)²``,
                          ``k_c = 4``, ``R_s = |τ| / τ_cr``, ``k_s = 5.35 + 4 (b/a)²``
                          (b stringer pitch, a rib pitch)
``panel_buckling``        Farrar's efficiency of an optimum stiffened panel (Niu ch. 14,
                          Farrar 1949): ``σ̄ ≤ F_f √(N E / L)``, ``N = ε_c (E t + E_s a)``
                          the compressive load per width, ``σ̄ = N / (t + a)``, L the rib
                          pitch; ratio ``σ̄ / (F_f √(N E/L))``
``web_buckling``          spar web in shear between stiffeners (Bruhn ch. C5): ``|τ| /
                          τ_cr``, ``τ_cr = k_s π²E/(12(1−ν²)) (t/b)²``, b = min(h, a),
                          ``k_s = 5.35 + 4 (b/a)²``
========================= ==============================================================
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .boxstress import BoxBatch, influence

KINDS = ("strength", "skin_buckling", "panel_buckling", "web_buckling")


@dataclasses.dataclass(frozen=True, eq=False)
class BatchParameters:
    """Allowables and buckling geometry of the S stations of a batch.

    Attributes
    ----------
    Ft_wall, Fc_wall : (S, n_w) Pa -- tension / compression allowable of skin and web walls.
    Ft_str, Fc_str : (S, n_w) Pa -- of the stringers of each skin wall (unused for webs).
    Ft_cap, Fc_cap : (S,) Pa.
    nu_wall : (S, n_w) -- Poisson's ratio.
    pitch : (S, n_w) m -- stringer pitch of each skin wall (b of the skin plates).
    rib_pitch : (S,) m -- a of the skin plates, L of Farrar.
    stiffener_pitch : (S,) m -- web stiffener spacing.
    k_c : float; farrar : float -- Farrar efficiency (0.81 Z-stringers).
    """

    Ft_wall: np.ndarray
    Fc_wall: np.ndarray
    Ft_str: np.ndarray
    Fc_str: np.ndarray
    Ft_cap: np.ndarray
    Fc_cap: np.ndarray
    nu_wall: np.ndarray
    pitch: np.ndarray
    rib_pitch: np.ndarray
    stiffener_pitch: np.ndarray
    k_c: float = 4.0
    farrar: float = 0.81


@dataclasses.dataclass(frozen=True, eq=False)
class BatchConstraints:
    """Constraint values of a batch: ``g (S, n_k)``, ``grad (S, n_k, V)`` with respect to
    the section variables, governing ``row (S, n_k)`` and the labels of the n_k
    constraints per station (``(kind, part, owner variable index, exponent)``)."""

    g: np.ndarray
    grad: np.ndarray
    row: np.ndarray
    labels: tuple


def farrar_ratio(N_c, E, L, t_bar, F):
    """Farrar's optimum stiffened-panel ratio and its derivative with respect to the
    panel's smeared thickness.

    Farrar (1949), Niu, *Airframe Structural Design*, ch. 14: a skin–stringer panel of
    rib pitch L under the compressive load intensity N fails (flexural/local buckling of
    the optimum panel) at the mean stress ``σ_f = F √(N E / L)`` (F the efficiency: 0.81
    for Z stringers); the panel's mean stress is ``σ̄ = N / t̄`` (``t̄ = t + A/b``, skin
    plus smeared stringers), so the ratio is

        ``g = σ̄ / σ_f = √(N L / E) / (F t̄)``,   ``∂g/∂t̄ = −g / t̄`` (N held).

    The box-beam sizer's ``panel_buckling`` (``N = ε_c (E t + E_s a)``) and the shell
    wing box's panels (``N`` from the element forces) both use it.
    ``N_c`` ≥ 0 [N/m] (0 in tension: g = 0)."""
    g = np.sqrt(np.maximum(N_c, 0.0) * L / E) / (F * t_bar)
    return g, -g / t_bar


def _plate_factor(E, nu):
    return np.pi ** 2 * E / (12.0 * (1.0 - nu ** 2))


def evaluate(batch: BoxBatch, x: np.ndarray, loads: np.ndarray, prm: BatchParameters,
             kinds=KINDS, n_points: int = 5, chunk: int = 1024,
             exponent_buckling: float = 1.0 / 3.0, per_point: bool = False) -> BatchConstraints:
    """All constraints of the batch for section variables ``x (S, V)`` and ultimate loads
    ``loads (S, R, 6)`` in the analysis frames (rows padded with zeros). With
    ``per_point`` every evaluation point of a wall is a constraint of its own (maximum
    over the rows only: smoother linearisations for the SQP); the part name then ends
    in ``@j``."""
    tp = batch.topo
    inf = influence(batch, x, n_points)
    S, V, nb, ns, n_w = batch.n, tp.n_v, tp.n_b, tp.n_s, tp.n_w
    tw = x[:, tp.wall_var]                                   # (S, n_w)
    skin = np.arange(2 * nb)
    P = batch.nodes
    h_web = np.abs(P[:, :ns, 1] - P[:, ns:, 1])              # (S, ns)
    # ---- material / geometry per wall
    Ew, nu = batch.E_wall, prm.nu_wall
    Dp = _plate_factor(Ew, nu)
    names_w = [f"upper_skin/b{k}" for k in range(nb)] + [f"lower_skin/b{k}" for k in range(nb)] \
        + [f"spar{j}/web" for j in range(ns)]
    str_names = [f"upper_stringers/b{k}" for k in range(nb)] + \
        [f"lower_stringers/b{k}" for k in range(nb)]
    cap_names = [f"spar{j}/upper_cap" for j in range(ns)] + [f"spar{j}/lower_cap" for j in range(ns)]
    results = []     # (g (S,k), grad (S,k,V), row (S,k), labels)

    families = []    # (walls, fn, labels, node)

    def run(walls, fn, labels, node=False):
        families.append((list(walls), fn, labels, node))

    def reduce_all():
        """Max over rows and points of every family's fn(eps, q) → g (one strain/flow
        product per chunk of rows serves all families; in value mode fn may return any
        increasing function of g); value and gradient at the arg-max."""
        R = loads.shape[1]
        n_p = inf.B_eps.shape[2]
        Be_all = inf.B_eps.reshape(S, n_w * n_p, 6)
        Bq_all = inf.B_q.reshape(S, n_w * n_p, 6)
        def shape(f):
            return (S, len(f[0])) + ((n_p,) if per_point and not f[3] else ())
        state = [(np.full(shape(f), -np.inf), np.zeros(shape(f), int), np.zeros(shape(f), int))
                 for f in families]
        for r0 in range(0, R, chunk):
            Lt = np.ascontiguousarray(loads[:, r0:r0 + chunk].transpose(0, 2, 1))  # (S, 6, r)
            r = Lt.shape[2]
            E_all = np.matmul(Be_all, Lt).reshape(S, n_w, n_p, r)
            Q_all = np.matmul(Bq_all, Lt).reshape(S, n_w, n_p, r)
            EN_all = np.matmul(inf.B_eps_node, Lt)[:, :, None, :]              # (S, nn, 1, r)
            for (walls, fn, labels, node), (best, arg_r, arg_p) in zip(families, state):
                if node:
                    eps = EN_all[:, walls]
                    q = np.zeros_like(eps)
                else:
                    eps, q = E_all[:, walls], Q_all[:, walls]
                g = fn(eps, q, walls, False)[0]                  # (S, k, p, r)
                if per_point and not node:                       # max over rows only
                    i = g.argmax(axis=3)
                    v = np.take_along_axis(g, i[..., None], axis=3)[..., 0]
                    upd = v > best
                    best[...] = np.where(upd, v, best)
                    arg_r[...] = np.where(upd, r0 + i, arg_r)
                    continue
                flat = g.reshape(S, len(walls), -1)
                i = flat.argmax(axis=2)
                v = np.take_along_axis(flat, i[..., None], axis=2)[..., 0]
                upd = v > best
                best[...] = np.where(upd, v, best)
                arg_r[...] = np.where(upd, r0 + i % r, arg_r)
                arg_p[...] = np.where(upd, i // r, arg_p)
        for (walls, fn, labels, node), (best, arg_r, arg_p) in zip(families, state):
            if per_point and not node:                           # one constraint per point
                k = len(walls)
                walls = list(np.repeat(walls, n_p))
                labels = [(lab[0], f"{lab[1]}@{j}", lab[2], lab[3]) for lab in labels
                          for j in range(n_p)]
                arg_r = arg_r.reshape(S, k * n_p)
                arg_p = np.broadcast_to(np.tile(np.arange(n_p), k), (S, k * n_p))
            gradient(walls, fn, labels, node, arg_r, arg_p)

    def gradient(walls, fn, labels, node, arg_r, arg_p):
        """The governing row and point of each constraint: value and gradient."""
        Lg = loads[np.arange(S)[:, None], arg_r]                # (S, k, 6)
        si = np.arange(S)[:, None]
        if node:
            Be = inf.B_eps_node[:, walls]                        # (S, k, 6)
            dBe = inf.dB_eps_node[:, walls]
            eps = np.einsum("skc,skc->sk", Be, Lg)
            deps = np.einsum("skcv,skc->skv", dBe, Lg)
            q = np.zeros_like(eps)
            dq = np.zeros_like(deps)
        else:
            wi = np.asarray(walls)[None, :]
            Be = inf.B_eps[si, wi, arg_p]                        # (S, k, 6)
            dBe = inf.dB_eps[si, wi, arg_p]                      # (S, k, 6, V)
            Bq = inf.B_q[si, wi, arg_p]
            dBq = inf.dB_q[si, wi, arg_p]
            eps = np.einsum("skc,skc->sk", Be, Lg)
            deps = np.einsum("skcv,skc->skv", dBe, Lg)
            q = np.einsum("skc,skc->sk", Bq, Lg)
            dq = np.einsum("skcv,skc->skv", dBq, Lg)
        g, g_e, g_q, g_x = fn(eps, q, walls, True)
        grad = g_e[..., None] * deps + g_q[..., None] * dq + g_x
        results.append((g, grad, arg_r, labels))

    def sel(arr, walls, big):
        """(S, n) per-wall array → broadcast to (S, k, 1, 1) or (S, k)."""
        a = arr[:, walls]
        return a[..., None, None] if not big else a

    def unit(v_idx):
        """(S, k, V) one-hot derivative of the variables v_idx (k,)."""
        out = np.zeros((S, len(v_idx), V))
        ok = np.asarray(v_idx) >= 0
        out[:, np.arange(len(v_idx))[ok], np.asarray(v_idx)[ok]] = 1.0
        return out

    # ---------------------------------------------------------------- strength
    if "strength" in kinds:
        walls = list(range(n_w))

        def vm(eps, q, w, grad):
            E, t = sel(Ew, w, grad), sel(tw, w, grad)
            Ft, Fc = sel(prm.Ft_wall, w, grad), sel(prm.Fc_wall, w, grad)
            s, tau = E * eps, q / t
            if not grad:                 # a monotone transform (g²) serves the arg-max
                v = s * s
                v += 3.0 * tau * tau
                if np.array_equal(Ft, Fc):
                    return (v / (Ft * Ft),)
                return (v / np.where(s >= 0, Ft * Ft, Fc * Fc),)
            F = np.where(s >= 0, Ft, Fc)
            m = np.sqrt(s * s + 3.0 * tau * tau)
            g = m / F
            mm = np.where(m > 0, m, 1.0)
            g_e = s * E / (mm * F)
            g_t = 3.0 * tau / (mm * F)
            dt = unit(tp.wall_var[w])
            return g, g_e, g_t / t, (-g_t * q / t ** 2)[..., None] * dt
        run(walls, vm, [("strength", names_w[w], int(tp.wall_var[w]), 1.0) for w in walls])

        def direct(E, Ft, Fc, eps, grad):
            """|σ|/F of a direct-stress member (tension or compression allowable), and
            its derivatives (∂/∂ε; no shear, no explicit thickness dependence)."""
            s = E * eps
            F = np.where(s >= 0, Ft, Fc)
            g = np.abs(s) / F
            if not grad:
                return (g,)
            return g, np.sign(s) * E / F, np.zeros_like(g), np.zeros(g.shape + (V,))

        def stringer(eps, q, w, grad):
            return direct(sel(batch.E_str, w, grad), sel(prm.Ft_str, w, grad),
                          sel(prm.Fc_str, w, grad), eps, grad)
        run(list(skin), stringer, [("strength", str_names[w], int(tp.wall_str[w]), 1.0)
                                   for w in skin])

        def cap(eps, q, n, grad):
            shape = (slice(None), None) if grad else (slice(None), None, None, None)
            return direct(batch.E_cap[shape], prm.Ft_cap[shape], prm.Fc_cap[shape], eps,
                          grad)
        nodes = list(range(2 * ns))
        run(nodes, cap, [("strength", cap_names[n], int(tp.cap_var[n]), 1.0) for n in nodes],
            node=True)

    # ---------------------------------------------------------------- skin buckling
    if "skin_buckling" in kinds:
        def skinb(eps, q, w, grad):
            E, t, D = sel(Ew, w, grad), sel(tw, w, grad), sel(Dp, w, grad)
            b = sel(prm.pitch, w, grad)
            a = prm.rib_pitch[:, None, None, None] if not grad else prm.rib_pitch[:, None]
            bb, aa = np.minimum(b, a), np.maximum(b, a)
            ks = 5.35 + 4.0 * (bb / aa) ** 2
            scr = prm.k_c * D * (t / bb) ** 2
            tcr = ks * D * (t / bb) ** 2
            sc = np.maximum(-E * eps, 0.0)
            tau = q / t
            g = sc / scr + (tau / tcr) ** 2
            if not grad:
                return (g,)
            g_e = np.where(sc > 0, -E / scr, 0.0)
            g_q = 2.0 * tau / tcr ** 2 / t
            # explicit: σ_cr, τ_cr ∝ t², τ = q/t
            dg_dt = -2.0 * sc / (scr * t) - 2.0 * tau ** 2 / tcr ** 2 * (1.0 / t + 2.0 / t)
            return g, g_e, g_q, dg_dt[..., None] * unit(tp.wall_var[w])
        run(list(skin), skinb, [("skin_buckling", names_w[w], int(tp.wall_var[w]),
                                 exponent_buckling) for w in skin])

    # ---------------------------------------------------------------- Farrar panel
    if "panel_buckling" in kinds:
        def panel(eps, q, w, grad):
            E, t = sel(Ew, w, grad), sel(tw, w, grad)
            Es = sel(batch.E_str, w, grad)
            a = x[:, tp.wall_str[w]]
            a = a[..., None, None] if not grad else a
            L = prm.rib_pitch[:, None, None, None] if not grad else prm.rib_pitch[:, None]
            ec = np.maximum(-eps, 0.0)
            om = E * t + Es * a
            tb = t + a
            g = farrar_ratio(ec * om, E, L, tb, prm.farrar)[0]
            if not grad:
                return (g,)
            pos = ec > 0
            g_e = np.where(pos, -0.5 * g / np.where(pos, ec, 1.0), 0.0)
            dt = unit(tp.wall_var[w])
            da = unit(tp.wall_str[w])
            dom = E[..., None] * dt + Es[..., None] * da
            dtb = dt + da
            g_x = g[..., None] * (0.5 * dom / om[..., None] - dtb / tb[..., None])
            return g, g_e, np.zeros_like(g), g_x
        run(list(skin), panel, [("panel_buckling", names_w[w], int(tp.wall_str[w]), 1.0)
                                for w in skin])

    # ---------------------------------------------------------------- web buckling
    if "web_buckling" in kinds:
        webs = list(range(2 * nb, n_w))

        def webb(eps, q, w, grad):
            t, D = sel(tw, w, grad), sel(Dp, w, grad)
            jj = np.asarray(w) - 2 * nb
            h = h_web[:, jj]
            h = h[..., None, None] if not grad else h
            a = prm.stiffener_pitch[:, None, None, None] if not grad else prm.stiffener_pitch[:, None]
            bb, aa = np.minimum(h, a), np.maximum(h, a)
            ks = 5.35 + 4.0 * (bb / aa) ** 2
            tcr = ks * D * (t / bb) ** 2
            g = np.abs(q) / (t * tcr)
            if not grad:
                return (g,)
            return g, np.zeros_like(g), np.sign(q) / (t * tcr), \
                (-3.0 * g / t)[..., None] * unit(tp.wall_var[w])
        run(webs, webb, [("web_buckling", names_w[w], int(tp.wall_var[w]), exponent_buckling)
                         for w in webs])

    reduce_all()
    g = np.concatenate([r[0] for r in results], axis=1)
    grad = np.concatenate([r[1] for r in results], axis=1)
    row = np.concatenate([r[2] for r in results], axis=1)
    labels = tuple(lab for r in results for lab in r[3])
    return BatchConstraints(g, grad, row, labels)


def ks_aggregate(g: np.ndarray, grad, rho: float = 50.0):
    """Kreisselmeier–Steinhauser envelope ``KS = g_max + ln Σ exp(ρ (g − g_max)) / ρ`` of
    the constraints ``g (n,)`` and its gradient (``grad`` (n, m), dense or sparse):
    a smooth upper bound of max g, within ln(n)/ρ of it (Kreisselmeier & Steinhauser 1979;
    Martins & Ning, *Engineering Design Optimization*, 2021, §5.7)."""
    g = np.asarray(g, float)
    gm = g.max()
    w = np.exp(rho * (g - gm))
    s = w.sum()
    ks = gm + np.log(s) / rho
    wn = w / s
    return float(ks), (grad.T @ wn) if grad is not None else None
