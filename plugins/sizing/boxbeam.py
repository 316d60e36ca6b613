"""The sizing problem of a ``box-beam`` model: monitoring stations → wingbox sections.

Uses the model's documented API (``structure.geometry(aircraft)`` for the stations,
boxes, LRA nodes, section axes and the sizing layout; ``structure.element_jacobian`` for
the mass). A monitoring station on the LRA edge p → c of a lifting surface sizes the box
at the inboard end of that element (surface station ``i_c − 1``; for the first element of
a surface, hung off the fuselage by its RBE2, the root box): its cut loads (of the part
outboard acting on the inboard part, in the cut frame, about the station origin) are
moved to that box's LRA node and rotated to the right-handed analysis frame
``x = ±(e_chord × e_normal)`` (outboard), ``z = e_normal``, ``y = z × x``. Both sides of a
symmetric surface size the same variables. Fuselage stations are not sized (the shell
variables stay as they are).

Allowables: the CPACS material of each box part (matched by E, G, ρ among the
aircraft's materials) gives σ_t, σ_c and ν; where it gives none, the options' defaults.
The rib pitch of a surface is its LRA length × the median eta spacing of its CPACS ribs
(the option's default without ribs).
"""
from __future__ import annotations

import numpy as np

from loadsfw.errors import InputError
from loadsfw.sizing import (Allowables, BoxSizingProblem, FuselageParameters, FuselageStation,
                            FuselageStations, StationBox)
from loadsfw.sizing.fuselage import KINDS as FUSELAGE_KINDS

PARTS = ("skin_upper", "skin_lower", "web", "stringer", "cap")


def _allowables(aircraft, mat, opts) -> Allowables:
    for m in getattr(aircraft, "materials", ()) or ():
        if (np.isclose(m.e, mat.E, rtol=1e-9) and np.isclose(m.g, mat.G, rtol=1e-9)
                and np.isclose(m.rho, mat.rho, rtol=1e-9)):
            st = m.sigma_t if np.isfinite(m.sigma_t) and m.sigma_t > 0 else opts.allowable_tension
            sc = m.sigma_c if np.isfinite(m.sigma_c) and m.sigma_c > 0 else opts.allowable_compression
            nu = m.nu if np.isfinite(m.nu) and 0 < m.nu < 0.5 else 0.33
            return Allowables(float(st) * opts.allowable_factor,
                              float(sc) * opts.allowable_factor, float(nu))
    return Allowables(opts.allowable_tension * opts.allowable_factor,
                      opts.allowable_compression * opts.allowable_factor, 0.33)


def _rib_pitch(surf, default: float) -> float:
    if len(surf.ribs) < 2:
        return default
    length = float(np.sum(np.linalg.norm(np.diff(surf.nodes, axis=0), axis=1)))
    d = np.diff(np.sort(surf.ribs[:, 0]))
    d = d[d > 1e-6]
    return float(np.median(d) * length) if len(d) else default


def fuselage_parameters(opts) -> FuselageParameters:
    """The fuselage sizing parameters of the sizer options (``fuselage_*``, ``k_c``,
    ``ultimate_factor``, the fuselage kinds among ``constraints``)."""
    return FuselageParameters(
        pressure=opts.fuselage_pressure, pressure_factor=opts.fuselage_pressure_factor,
        ultimate_factor=opts.ultimate_factor, frame_pitch=opts.fuselage_frame_pitch,
        stringer_pitch=opts.fuselage_stringer_pitch,
        stringer_ratio=opts.fuselage_stringer_ratio, k_c=opts.k_c,
        curvature_compression=opts.fuselage_curvature_compression,
        curvature_shear=opts.fuselage_curvature_shear,
        kinds=tuple(k for k in opts.constraints if k in FUSELAGE_KINDS),
        place="sizing.options", key_prefix="fuselage_")


def fuselage_block(task, opts, nodes, polygons, index, material, n: int):
    """The :class:`~loadsfw.sizing.FuselageStations` of the fuselage monitoring stations
    of ``task`` (None when ``opts.fuselage`` is off or no station has loads).

    Parameters
    ----------
    nodes : (k, 3) m -- the fuselage's LRA nodes (aircraft axes).
    polygons : k × (m, 2) m -- each node's shell wall line, aircraft (y, z) offsets from it.
    index : (k,) int -- each node's thickness variable in x (−1: not sized).
    material : Material of the shell; n : length of x.

    A station on the LRA edge p → c sizes the node p (matched by position); its ultimate
    cut loads (cut frame, about p) are used in the cut frame; nodes between the
    ``fuselage_pressurised`` fractions of the fuselage length are pressurised.
    """
    if not opts.fuselage or nodes is None or len(nodes) == 0:
        return None
    nodes = np.asarray(nodes, float)
    crit = task.critical
    col = {nm: j for j, nm in enumerate(crit.station_names)}
    labels = tuple(crit.case_names)
    key = {tuple(np.round(p, 6)): i for i, p in enumerate(nodes)}
    x0, x1 = float(nodes[:, 0].min()), float(nodes[:, 0].max())
    lo, hi = opts.fuselage_pressurised
    allow = _allowables(task.aircraft, material, opts)
    out = []
    for st in task.stations:
        if st.component != "fuselage" or st.name not in col:
            continue
        i = key.get(tuple(np.round(st.origin, 6)))
        if i is None or int(index[i]) < 0:
            continue
        ultimate = opts.ultimate_factor * crit.values[:, col[st.name], :]
        ok = np.all(np.isfinite(ultimate), axis=1)
        if not ok.any():
            continue
        R = st.axes                  # the analysis frame is the (right-handed) cut frame,
        loads = ultimate[ok]         # about the station origin = node p (matched above)
        poly = np.asarray(polygons[i], float)
        sec = np.column_stack([np.zeros(len(poly)), poly]) @ R[1:].T
        frac = (nodes[i, 0] - x0) / (x1 - x0) if x1 > x0 else 0.0
        out.append(FuselageStation(
            st.name, sec, int(index[i]), loads,
            tuple(lab for lab, o in zip(labels, ok) if o), material, allow.tension,
            allow.compression, allow.nu, bool(lo - 1e-9 <= frac <= hi + 1e-9)))
    if not out:
        return None
    return FuselageStations(out, n, fuselage_parameters(opts))


def box_beam_problem(task, opts):
    """(BoxSizingProblem, free (n,) bool, component mass vectors {comp: (c (n,), m0)})."""
    structure, aircraft = task.structure, task.aircraft
    if not hasattr(structure, "geometry") or not hasattr(structure, "element_jacobian"):
        raise InputError(f"the sizers need the box-beam structural model (got "
                         f"{getattr(structure, 'name', type(structure).__name__)!r})")
    geo = structure.geometry(aircraft)
    lay = geo.layout
    x = np.asarray(task.sizing.values, float)
    if task.sizing.names != lay.state.names:
        raise InputError("the sizing state does not belong to this box-beam model")
    # surface node lookup: LRA position → (surface, side, station)
    offsets, k = {}, 0
    for s in geo.surfaces:
        offsets[s.label] = k
        k += len(s.eta)
    slices = {(lab, i): sl for lab, i, sl in lay.slices}
    lookup = {}
    for s in geo.surfaces:
        sides = [(1.0, s.nodes)] + ([(-1.0, s.nodes * [1.0, -1.0, 1.0])] if s.symmetric else [])
        for sg, pts in sides:
            for i, p in enumerate(pts):
                lookup.setdefault(tuple(np.round(p, 6)), (s, sg, i))
    lra = task.fe.lra
    pos = {int(n): i for i, n in enumerate(lra.node_ids)}
    crit = task.critical
    col = {n: j for j, n in enumerate(crit.station_names)}
    labels = tuple(crit.case_names)        # Constraint.case: a load case name of the store
    rib_cache = {}
    stations = []
    for st in task.stations:
        if st.name not in col or st.component == "fuselage":
            continue
        idx = {pos[int(n)] for n in st.node_ids if int(n) in pos}
        kids = [i for i in idx if int(lra.parent[i]) not in idx]
        if len(kids) != 1:
            continue
        c = kids[0]
        hit = lookup.get(tuple(np.round(lra.xyz[c], 6)))
        if hit is None:
            continue
        surf, sg, i_c = hit
        i = i_c - 1
        if i < 0:
            continue
        mir = np.array([1.0, sg, 1.0])
        X = surf.nodes[i] * mir
        ec, en = surf.e_chord[i] * mir, surf.e_normal[i] * mir
        R = st.axes
        t = np.cross(ec, en)
        ex = t * np.sign(t @ R[0])
        ey = np.cross(en, ex)
        E = np.vstack([ex, ey, en])
        ultimate = opts.ultimate_factor * crit.values[:, col[st.name], :]
        ok = np.all(np.isfinite(ultimate), axis=1)
        if not ok.any():          # no load at this station: it sizes nothing
            continue
        L = ultimate[ok]
        F_ac, M_ac = L[:, :3] @ R, L[:, 3:] @ R
        M_X = M_ac - np.cross(X - st.origin, F_ac)
        loads = np.hstack([F_ac @ E.T, M_X @ E.T])
        sl = slices[(surf.label, i)]
        box = surf.boxes[i]
        if surf.label not in rib_cache:
            rib_cache[surf.label] = _rib_pitch(surf, opts.rib_pitch)
        rp = rib_cache[surf.label]
        allow = {p: _allowables(aircraft, getattr(box.materials, p), opts) for p in PARTS}
        stations.append(StationBox(
            st.name, box, np.asarray(geo.sc0[offsets[surf.label] + i], float),
            bool(ey @ ec < 0), np.arange(sl.start, sl.stop), np.asarray(lay.scale[sl]),
            np.zeros(sl.stop - sl.start), loads,
            tuple(lab for lab, o in zip(labels, ok) if o), allow,
            np.asarray(surf.pitch[i], float), rp,
            opts.web_stiffener_pitch if opts.web_stiffener_pitch > 0 else rp))
    fus = None
    if geo.fuselage is not None:
        f_index = np.full(len(geo.fuselage.nodes), -1)
        for lab, i, sl in lay.slices:
            if lab == "fuselage":
                f_index[i] = sl.start
        fus = fuselage_block(task, opts, geo.fuselage.nodes, geo.fuselage.polygons, f_index,
                             geo.fuselage_material, len(x))
    if not stations and fus is None:
        raise InputError("sizing: no monitoring station of a lifting surface has critical "
                         "loads (stations and the box-beam model do not match)")
    # mass: linear in x over the elements (both sides), plus what does not depend on x
    J = structure.element_jacobian(aircraft, task.sizing)["mass"]
    xa, xb = geo.xyz_g[geo.conn[:, 0]], geo.xyz_g[geo.conn[:, 1]]
    length = np.linalg.norm(xb - xa, axis=1)
    comp = {}
    for name in sorted(set(geo.comp_e)):
        sel = np.array([cn == name for cn in geo.comp_e], float) * length
        cvec = np.asarray(J.T @ sel).ravel()
        comp[name] = (cvec, float(task.fe.component_mass.get(name, 0.0)) - float(cvec @ x))
    ctot = sum(v[0] for v in comp.values())
    m0 = float(task.fe.structural_mass) - float(ctot @ x)
    kinds = tuple(opts.constraints)
    prob = BoxSizingProblem(stations, ctot, m0, kinds=kinds, n_points=opts.points_per_wall,
                            k_c=opts.k_c, farrar=opts.farrar_efficiency,
                            exponent_buckling=opts.exponent_buckling,
                            blocks=() if fus is None else (fus,))
    free = np.zeros(len(x), bool)
    for s in stations:
        free[s.index[s.index >= 0]] = True
    if fus is not None:
        free[fus.index] = True
    free &= task.sizing.upper > task.sizing.lower
    return prob, free, comp
