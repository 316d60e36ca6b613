"""Sizing of the shell regions on the full wingbox model (the pairs of every bay; the
problem over x, its mass and fuselage terms: :mod:`.problem`).

For every monitoring station of a shell surface with critical loads (the LRA edge
p → c, bay ``i_c − 1`` between stations ``i_c − 1`` and ``i_c``), the ultimate cut loads
(``ultimate_factor`` × the critical rows; of the part outboard acting on the inboard
part, about the LRA node ``i_c``) are applied at the *tip* LRA node of the reduced side
with the moment transferred (``M_tip = M − (x_tip − x_c) × F``), the root held: the bay
carries exactly its cut load, far from the load introduction (St-Venant; applied at the
station's own node, the spider's corner forces sit next to the bay). The Guyan
back-substitution gives the full-model displacements and the element strains of the
bay's shells and beams, linear in the six load components: six unit solutions serve
every bay and row. A left-side station is mirrored onto the right side (both sides
share the variables).

Within one sizing call the **stress resultants are held** (the loads of the bay are a
statically fixed cut load; the loop re-analyses the full model with the new sizing):

* skin element of a stiffened panel (skin t, stringer area A at spacing b): the spanwise
  resultant ``N_x = σ_x (t + A/b)`` (skin and stringers at the same strain), ``N_y = σ_y t``,
  ``N_xy = τ t``, the bending moment ``t² σ_b`` (σ_b the fibre bending stress at t/2);
* web element: ``N = σ t`` and ``t² σ_b``; stringer: ``σ (t + A/b)``; spar cap: ``σ A``.

From these, at any x (analytic gradients, the FD agreement is tested):

========================= ==============================================================
``strength``              von Mises of the two fibres ``σ_m ± σ_b`` / F (F = σ_t when
                          σ_x + σ_y ≥ 0, else σ_c) for skins and webs; ``|σ| / F`` for
                          stringers and caps
``skin_buckling``         ``R_c + R_s² ≤ 1`` of the skin plate between stringers and ribs
                          (simply supported; Bruhn C5),
                          ``σ_cr = k_c π²E/(12(1−ν²)) (t/b)²``, ``τ_cr = k_s … (t/b)²``,
                          ``k_s = 5.35 + 4 (b/a)²`` (b the local stringer spacing, a the
                          rib pitch)
``web_buckling``          ``|τ| / τ_cr`` of the spar web panel (b = min(h, a), a the
                          option ``web_stiffener_pitch``, the rib pitch when 0)
``panel_buckling``        Farrar's optimum stiffened panel (Niu ch. 14, Farrar 1949; the
                          box-beam sizer's method): ``√(N L / E) / (F t̄) ≤ 1``, ``t̄ = t +
                          A/b``, L the rib pitch (the bay's station spacing), F the option
                          ``farrar_efficiency``; N the compressive load intensity of the
                          panel between two spars and two ribs, **area-weighted over the
                          panel**: ``N = (Σ_q σ_x t A_q + Σ_s σ_s A ℓ_s) / Σ_q A_q`` (skin
                          quads q, stringer beams s of the cell in the bay); owned by the
                          stringer variable (fully-stressed exponent ``t̄ b / A``, a Newton
                          step on ln g); no shear interaction (as in the box-beam sizer)
``rib_crushing``          (opt-in: add it to ``constraints``) the rib web between the
                          covers under their crushing line load ``W`` (Brazier; below):
                          the larger of the von Mises ratio with ``N_v = N_y − W`` as the
                          vertical membrane resultant and ``R_c + R_s²`` (Bruhn C5, as the
                          skin plates), ``R_c = max(−N_v, 0)/t / σ_cr``, ``σ_cr = k π²E/
                          (12(1−ν²)) (t/a)²``, ``k = min_m (m a/h + h/(m a))²`` (plate
                          simply supported on the covers and the stiffeners/spars, loaded
                          on its cover edges of width a), R_s the rib's ``web_buckling``
                          ratio; owned by the rib, local exponent ``−g/(t ∂g/∂t)``
========================= ==============================================================

**Ribs**: one web thickness per station rib (``<label>/rib/sNN``). The rib at the
outboard station ``i_c`` of a loaded bay is evaluated under the bay's load rows (the same
unit solutions): ``strength`` (von Mises, web material) and ``web_buckling`` of the rib
web panel between the covers and the rib stiffeners (``b = min(h, a)``, h the rib height,
a the option ``web_stiffener_pitch``, the cell width between spars when 0), part
``rib/sNN``. The cut loads are applied at the tip, so a rib carries the distortion of the
box under its station's cut load (taper, shear-flow redistribution, the kink forces of
the faceted covers), not the local introduction of its station's nodal loads.
``rib_crushing`` adds what the linear model lacks, the **crushing load** of the covers
from the bending curvature (Brazier 1927; Niu, *Airframe Structural Design*, 1988, wing
ribs, "crushing load"): a cover of spanwise load intensity N on a box bent to curvature
κ presses on the ribs with ``p = N κ`` per unit area, inwards for both covers; per cell
(:func:`.ratios.cover_loads`) N is the Farrar panel load intensity, signed
(``(Σ_q σ_x t A_q + Σ_s σ_s A ℓ_s) / Σ_q A_q``) and ``κ = (ε̄_lower − ε̄_upper) / h`` the
spanwise membrane strain difference of the covers' skin quads over the distance of the
covers (the box's own curvature at the cell; the LRA rotation gradient would average the
section and include the spiders); the rib collects the half bays either side,
``W = max(w_u, w_l, 0)``, ``w = Σ ½ L_bay p_bay`` (the covers lie straight between the
ribs; the tip rib: the inboard half bay), both bays under the station's rows (the
unit solutions cover the whole side), held within the call like the other resultants.
The rib's vertical compression is the superposition ``N_v = N_y − W`` (N_y of the linear
model: the kink forces of the faceted covers; W: the deformation's curvature). The root
rib (station 0) owns no constraint and keeps its value.

**Fuselage**: the box-beam sizer's fuselage block (:func:`loadsfw.plugins.sizing.boxbeam.
fuselage_block`, :mod:`loadsfw.sizing.fuselage`; sizer option ``fuselage``) over the
fuselage variables, which the shell model shares with the box-beam model; its rows follow
the shell rows. **Mass**, linear in x: the shell elements (``ρ t A``, ``ρ A ℓ``, both
sides) and, for the other components, the box-beam element mass jacobian.

Each constraint (station, kind, part) is the maximum over the bay's elements of the part
and the load rows, with the gradient of the governing element and row. Per element and
constraint only the :data:`KEEP_ROWS` rows with the largest ratios at the analysed sizing
are kept (thousands of critical rows otherwise; a row that does not govern at the analysed
sizing governs later only if the resizing changes the proportions of the stress
components much, and the loop's next analysis takes it up again).
"""
from __future__ import annotations

import numpy as np

from loadsfw.errors import InputError
from loadsfw.fe.shell_section import isotropic_plane_stress
from loadsfw.plugins.sizing.boxbeam import _allowables
from loadsfw.sizing.constraints import _plate_factor

from .mesh import GROUPS
from .problem import ShellSizingProblem, _component_mass, _fuselage
from .ratios import (_CRUSH, _PANEL, _ROD, _SKIN, _WEB, cover_loads, crushing_line_load,
                     crushing_pairs, panel_pairs, prune)
from .stress import shell_strains

#: load rows kept per element and constraint: those with the largest ratios at the
#: analysed sizing (the governing row and the next ones)
KEEP_ROWS = 4


def shell_sizing_problem(model, task, opts, x_analysis=None, _blocks=None, _comp=None):
    """(ShellSizingProblem, free (n,) bool, {component: (c, m0)}) of ``task``; the full
    model analysed at ``x_analysis`` (default: the task's sizing; the mass terms always
    refer to the task's sizing and its FE model)."""
    aircraft = task.aircraft
    geo, keep, shells, ref = model.layout(aircraft)
    if task.sizing.names != ref.names:
        raise InputError("the sizing state does not belong to this shell-wingbox model")
    from .model import MIRROR, _surface_nodes
    x = np.asarray(task.sizing.values if x_analysis is None else x_analysis, float)
    analysed = task.sizing if x_analysis is None else task.sizing.with_values(x)
    n = len(x)
    kinds = set(opts.constraints)
    lra = task.fe.lra
    pos_a = -np.ones(len(geo.xyz_g), int)
    pos_a[geo.a_nodes] = np.arange(len(geo.a_nodes))
    pos = {int(nid): i for i, nid in enumerate(lra.node_ids)}
    crit = task.critical
    col = {nm: j for j, nm in enumerate(crit.station_names)}
    keys, key_index, cases_of, owners = [], {}, [], []
    fam = {_SKIN: [], _WEB: [], _ROD: [], _PANEL: [], _CRUSH: []}
    c_mass = np.zeros(n)
    station_names = []
    free = np.zeros(n, bool)
    for sh in shells:
        surf = geo.surfaces[sh.surface]
        m = sh.mesh
        sides = _surface_nodes(geo, sh.surface)
        where = {}                     # a-set index -> (side, station)
        for side, idx in sides.items():
            for i, gnode in enumerate(idx):
                where.setdefault(int(pos_a[gnode]), (side, i))
        # structural mass per variable (both sides)
        n_side = len(sides)
        xyz = m.xyz[m.quads]
        area = 0.5 * np.linalg.norm(np.cross(xyz[:, 2] - xyz[:, 0], xyz[:, 3] - xyz[:, 1]),
                                    axis=1)
        mat = sh.materials
        qv = sh.quad_var >= 0
        np.add.at(c_mass, sh.quad_var[qv], n_side * mat.rho[m.quad_group[qv]] * area[qv])
        blen = np.linalg.norm(m.xyz[m.beams[:, 1]] - m.xyz[m.beams[:, 0]], axis=1)
        np.add.at(c_mass, sh.beam_var, n_side * mat.rho[m.beam_group] * blen)
        # loads per bay
        bay_loads: dict[int, list] = {}
        for st in task.stations:
            if st.name not in col or st.component != surf.component:
                continue
            idx = {pos[int(k)] for k in st.node_ids if int(k) in pos}
            kids = [i for i in idx if int(lra.parent[i]) not in idx]
            if len(kids) != 1 or kids[0] not in where:
                continue
            side, i_c = where[kids[0]]
            if i_c < 1:
                continue
            ult = opts.ultimate_factor * crit.values[:, col[st.name], :]
            ok = np.all(np.isfinite(ult), axis=1)
            if not ok.any():
                continue
            R = st.axes
            F_ac, M_ac = ult[ok, :3] @ R, ult[ok, 3:] @ R
            X = lra.xyz[kids[0]]
            M_X = M_ac - np.cross(X - st.origin, F_ac)
            L = np.hstack([F_ac, M_X])
            if side == "l":
                L = L * MIRROR
            bay_loads.setdefault(i_c - 1, []).append(
                (st.name, L, tuple(nm for nm, o in zip(crit.case_names, ok) if o)))
        if not bay_loads:
            continue
        K = len(m.spiders)
        bays = sorted(bay_loads)
        # the cut loads enter at the tip LRA node (moment transferred), far from the bays
        # they size (St-Venant): six unit solutions serve every bay (the last build's
        # superelement, or one direct solve of the side at the analysed sizing)
        U = model.side_tip_solutions(aircraft, analysed, sh.label).reshape(-1, 6, 6)
        lra_xyz = np.asarray(surf.nodes, float)
        x_tip = lra_xyz[K - 1]
        for bay in bays:
            x_c = lra_xyz[bay + 1]
            bay_loads[bay] = [(nm, np.hstack([L[:, :3], L[:, 3:] - np.cross(x_tip - x_c,
                                                                              L[:, :3])]), cn)
                              for nm, L, cn in bay_loads[bay]]
        allow = {p: _allowables(aircraft, getattr(surf.boxes[0].materials, p), opts)
                 for p in ("skin_upper", "skin_lower", "web", "stringer", "cap")}
        ebs = model.options.elements_between_stringers
        t_all = np.where(sh.quad_var >= 0, x[np.maximum(sh.quad_var, 0)], 0.0)
        for bay in bays:
            Uj = U
            rib = m.quad_group == GROUPS.index("rib")
            # rib crushing: the covers of the bays either side of the rib, unit columns
            covers = [cover_loads(m, U, bb, t_all, x[sh.beam_var], mat,
                                  model.options.span_elements)
                      for bb in (bay, bay + 1) if bb <= K - 2] \
                if "rib_crushing" in kinds else []
            # the bay's skins and spar webs, and the rib at its outboard station
            qsel = np.nonzero(np.where(rib, m.quad_bay == bay + 1, m.quad_bay == bay))[0]
            bsel = np.nonzero(m.beam_bay == bay)[0]
            free[sh.quad_var[qsel]] = True
            free[sh.beam_var[bsel]] = True
            # unit strains (n_e, 6 loads, 3)
            xq = m.xyz[m.quads[qsel]]
            eps_u, kap_u = [], []
            for cpt in range(6):
                e_, k_ = shell_strains(xq, Uj[m.quads[qsel], :, cpt])
                eps_u.append(e_)
                kap_u.append(k_)
            eps_u, kap_u = np.stack(eps_u, 1), np.stack(kap_u, 1)
            ga, gb = m.beams[bsel, 0], m.beams[bsel, 1]
            d = m.xyz[gb] - m.xyz[ga]
            Lb = np.linalg.norm(d, axis=1)
            ax_u = np.einsum("nic,ni->nc", Uj[gb, :3] - Uj[ga, :3], d / Lb[:, None]) / Lb[:, None]
            grpq = m.quad_group[qsel]
            Q = isotropic_plane_stress(mat.E[grpq], mat.nu[grpq])
            t0 = x[sh.quad_var[qsel]]
            chord = np.linalg.norm(xq[:, 3] - xq[:, 0], axis=1)
            spanl = np.linalg.norm(xq[:, 1] - xq[:, 0], axis=1)
            is_skin = grpq <= 1
            is_rib = grpq == GROUPS.index("rib")
            part = m.quad_part[qsel]
            # rib pitch of skins and spar webs; rib webs: the cell width between the spars
            # (rib quads: edge 0→1 chordwise, 0→3 over the height)
            n_cw = (m.stringer_count + 1) * ebs
            a_rib = np.where(is_rib, spanl * n_cw[np.where(is_rib, part, 0)],
                             spanl * model.options.span_elements)
            # the stringer lines bounding each skin quad's cell → its stringer variable
            cover = np.where(grpq == 0, "a_upper", "a_lower")
            ia = np.where(is_skin, np.array([sh.var(cv, bay, p if sk else 0)
                                             for cv, p, sk in zip(cover, part, is_skin)]
                                            if len(cover) else np.zeros(0, int)), -1)
            no_str = m.stringer_count[np.where(is_skin, part, 0)] == 0
            b = np.where(is_skin, chord * ebs, 1.0)
            ia = np.where(is_skin & no_str, -1, ia)
            for (name, Lr, cnames) in bay_loads[bay]:
                R_ = len(Lr)
                eps = np.einsum("ncj,rc->nrj", eps_u, Lr)
                kap = np.einsum("ncj,rc->nrj", kap_u, Lr)
                sm = np.einsum("nij,nrj->nri", Q, eps)
                sbm = np.einsum("nij,nrj->nri", Q, kap) * (0.5 * t0)[:, None, None]
                A0 = np.where(ia >= 0, x[np.maximum(ia, 0)], 0.0)
                teff0 = t0 + A0 / b
                gidx = {}
                loc = {}

                def group(kind, prt, owner):
                    key = (name, kind, prt)
                    if key not in key_index:
                        key_index[key] = len(keys)
                        keys.append(key)
                        cases_of.append(cnames)
                        owners.append(int(owner))
                    return key_index[key]

                for e in range(len(qsel)):
                    g_ = grpq[e]
                    prt = (f"upper_skin/b{part[e]}" if g_ == 0 else f"lower_skin/b{part[e]}"
                           if g_ == 1 else f"rib/s{bay + 1:02d}" if is_rib[e]
                           else f"spar{part[e]}/web")
                    kind_b = "skin_buckling" if g_ <= 1 else "web_buckling"
                    gidx[e] = (group("strength", prt, sh.quad_var[qsel[e]])
                               if "strength" in kinds else -1,
                               group(kind_b, prt, sh.quad_var[qsel[e]])
                               if kind_b in kinds else -1)
                for fam_id, sel in ((_SKIN, np.nonzero(is_skin)[0]),
                                    (_WEB, np.nonzero(~is_skin)[0])):
                    if not len(sel):
                        continue
                    pa = "skin_upper" if fam_id == _SKIN else "web"
                    Ft = np.array([allow["skin_upper" if grpq[e] == 0 else "skin_lower"
                                         if grpq[e] == 1 else "web"].tension for e in sel])
                    Fc = np.array([allow["skin_upper" if grpq[e] == 0 else "skin_lower"
                                         if grpq[e] == 1 else "web"].compression for e in sel])
                    nu = np.array([allow[pa].nu] * len(sel))
                    E_ = mat.E[grpq[sel]]
                    rep = lambda v: np.repeat(np.asarray(v), R_)          # noqa: E731
                    h = chord[sel] * model.options.web_elements
                    a_st = (np.full(len(sel), opts.web_stiffener_pitch)
                            if getattr(opts, "web_stiffener_pitch", 0.0) > 0 else a_rib[sel])
                    bw = np.minimum(h, a_st)
                    aw = np.maximum(h, a_st)
                    bs, as_ = np.minimum(b[sel], a_rib[sel]), np.maximum(b[sel], a_rib[sel])
                    ks = np.where(fam_id == _SKIN, 5.35 + 4 * (bs / as_) ** 2,
                                  5.35 + 4 * (bw / aw) ** 2)
                    loc[fam_id] = {
                        "gs": rep([gidx[e][0] for e in sel]), "gb": rep([gidx[e][1] for e in sel]),
                        "it": rep(sh.quad_var[qsel[sel]]), "ia": rep(ia[sel]), "b": rep(b[sel]),
                        "Nx": (sm[sel, :, 0] * teff0[sel, None]).ravel(),
                        "Ny": (sm[sel, :, 1] * t0[sel, None]).ravel(),
                        "Nxy": (sm[sel, :, 2] * t0[sel, None]).ravel(),
                        "Mb": (sbm[sel] * (t0[sel, None, None] ** 2)).reshape(-1, 3),
                        "Ft": rep(Ft), "Fc": rep(Fc), "Dp": rep(_plate_factor(E_, nu)),
                        "kc": rep(np.full(len(sel), opts.k_c)), "ks": rep(ks), "bw": rep(bw),
                        "row": np.tile(np.arange(R_), len(sel)), "el": np.repeat(sel, R_)}
                # beams: stringers (with their panel) and caps (own area)
                grb = m.beam_group[bsel]
                is_str = (grb == GROUPS.index("a_upper")) | (grb == GROUPS.index("a_lower"))
                bvar = sh.beam_var[bsel]
                # the skin quad whose first (spanwise) edge is the stringer
                edge = {(int(m.quads[q, 0]), int(m.quads[q, 1])): k for k, q in enumerate(qsel)}
                it_b = np.full(len(bsel), -1)
                b_b = np.ones(len(bsel))
                for k in np.nonzero(is_str)[0]:
                    q = edge.get((int(ga[k]), int(gb[k])))
                    if q is not None:
                        it_b[k] = sh.quad_var[qsel[q]]
                        b_b[k] = b[q]
                is_str &= it_b >= 0
                ia_b = bvar
                it_b = np.where(is_str, it_b, -1)
                b_b = np.where(is_str, b_b, 1.0)
                A0b = x[bvar]
                teff_b = np.where(is_str, x[np.maximum(it_b, 0)], 0.0) + A0b / b_b
                sig = (ax_u @ Lr.T) * mat.E[grb][:, None]                   # (n_b, R)
                prts = [(f"upper_stringers/b{p}" if g_ == GROUPS.index("a_upper") else
                         f"lower_stringers/b{p}" if g_ == GROUPS.index("a_lower") else
                         f"spar{p}/upper_cap" if g_ == GROUPS.index("cap_upper") else
                         f"spar{p}/lower_cap") for g_, p in zip(grb, m.beam_part[bsel])]
                gs_b = [group("strength", pr, v) if "strength" in kinds else -1
                        for pr, v in zip(prts, bvar)]
                mat_b = ["stringer" if s else "cap" for s in is_str]
                rep = lambda v: np.repeat(np.asarray(v), R_)              # noqa: E731
                loc[_ROD] = {
                    "gs": rep(gs_b), "it": rep(it_b), "ia": rep(ia_b), "b": rep(b_b),
                    "S": (sig * teff_b[:, None]).ravel(),
                    "Ft": rep([allow[p].tension for p in mat_b]),
                    "Fc": rep([allow[p].compression for p in mat_b]),
                    "row": np.tile(np.arange(R_), len(bsel)),
                    "el": np.repeat(np.arange(len(bsel)), R_)}
                if covers and _WEB in loc:
                    h_e = chord * model.options.web_elements
                    a_e = (np.full(len(qsel), opts.web_stiffener_pitch)
                           if getattr(opts, "web_stiffener_pitch", 0.0) > 0 else a_rib)
                    loc[_CRUSH] = crushing_pairs(
                        loc[_WEB], is_rib, part, crushing_line_load(covers, Lr), h_e, a_e,
                        lambda e: group("rib_crushing", f"rib/s{bay + 1:02d}",
                                        sh.quad_var[qsel[e]]))
                if "panel_buckling" in kinds:
                    loc[_PANEL] = panel_pairs(sh, qsel, grpq, part, is_skin & (ia >= 0), ia, b,
                                          a_rib, area[qsel], t0, sm[..., 0], bsel, is_str,
                                          sig, A0b, Lb, mat, opts, group)
                for f, d in prune(loc, x, KEEP_ROWS).items():
                    fam[f].append(d)
                station_names.append(name)
    if not keys:
        raise InputError("sizing: no monitoring station of a shell surface has critical "
                         "loads (stations and the shell-wingbox model do not match)")
    pairs = {}
    for fid, parts in fam.items():
        if parts:
            pairs[fid] = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    # the mass terms do not depend on the analysis: a re-analysis reuses them
    comp = _component_mass(model, task, geo, keep, shells, c_mass) if _comp is None else _comp
    blocks = _blocks
    if blocks is None:
        fus = _fuselage(task, opts, geo, keep, n)
        blocks = () if fus is None else (fus,)
    for b in blocks:
        free[b.index] = True
    free &= task.sizing.upper > task.sizing.lower
    c_tot = sum(c for c, _ in comp.values())
    x_task = np.asarray(task.sizing.values, float)
    prob = ShellSizingProblem(pairs, keys, cases_of, c_tot,
                              float(task.fe.structural_mass) - float(c_tot @ x_task),
                              dict.fromkeys(station_names), opts.exponent_buckling, blocks)
    prob.p_owner = np.array(owners, int)
    prob._rebuild = lambda x_new: shell_sizing_problem(model, task, opts, x_new, blocks,
                                                       comp)[0]
    return prob, free, comp
