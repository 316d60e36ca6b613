"""Topology of the box-beam model: g-set nodes, beam elements, rigid links, LRA tree.

Built once per aircraft by :func:`build_geometry` from the station geometry of
:mod:`.geometry`:

* g-set nodes: the fuselage stations (ids 1001...), then per lifting surface and side
  its stations (ids ``(2 + 2j) 1000 + i`` right/modelled side, ``(3 + 2j) 1000 + i``
  mirror side; a root on the symmetry plane is one shared node);
* elements between consecutive stations, orientation vector ``v = n × e1`` so that the
  local e3 is the section normal, and the sign taking the section's chordwise axis
  (aft) to the local e2;
* RBE2 links from each surface root to its carrier (the fuselage node at the root's x,
  or the nearest node of the parent surface / first component segment);
* rib masses lumped at the nearest station node of each side;
* with ``pylons: beam`` an engine node and a pylon attachment node per wing-mounted
  engine (:mod:`.pylons`; ids ``(2 + 2 n_surfaces) 1000 + 1 …`` and ``… + 501 …``), the
  attachment tied to the wing station node by an RBE2, the engine node a child of that
  station in the LRA tree;
* the LRA tree on the a-set (the g-set minus the dependent root nodes), rooted at the
  fuselage node at the main-wing attachment (``lra_root: wing``, so that fuselage cut
  loads sum from the nose and from the tail towards the wing) or at the fuselage node
  nearest the aircraft's reference point (``lra_root: reference``).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

from loadsfw.errors import InputError
from loadsfw.fe.rigid import RigidLink, rigid_link_transform
from loadsfw.sections import Material

from .geometry import (DEFAULT_ALUMINIUM, fuselage_geometry, surface_component_names,
                       surface_geometry)
from .pylons import Pylons, add_pylons, engine_installations, no_pylons
from .sizing import build_layout


@dataclasses.dataclass(frozen=True, eq=False)
class ModelGeometry:
    """Everything of the box-beam model that does not depend on the sizing: stations,
    boxes, g-set nodes, elements and their orientation, rigid links, the LRA tree and
    the sizing layout."""

    surfaces: tuple
    fuselage: object
    fuselage_material: Material
    xyz_g: np.ndarray                 # (n_g, 3)
    ids_g: np.ndarray
    comp_g: tuple
    conn: np.ndarray                  # (n_e, 2) g-node indices
    v: np.ndarray                     # (n_e, 3) orientation vectors
    side_sign: np.ndarray             # (n_e,) section y → local y sign
    st_a: np.ndarray                  # (n_e,) station index (global list) at end A
    st_b: np.ndarray
    comp_e: tuple
    links: tuple
    T_ga: sp.csr_array
    a_nodes: np.ndarray
    parent_a: np.ndarray
    layout: object
    sc0: np.ndarray                   # (n_st, 2) node position in section coordinates
    lumped_nodes: np.ndarray          # (k,) g-node indices of lumped structural masses
    lumped_mass: np.ndarray           # (k,) kg
    lumped_comp: tuple                # (k,) component of each
    initial_sizing: str = "cpacs"     # what the initial sizing was based on
    pylons: Pylons = dataclasses.field(default_factory=no_pylons)   # option pylons: beam


def build_geometry(ac, o) -> ModelGeometry:
    """The sizing-independent model of ``ac`` with options ``o`` (see the module docstring)."""
    if not ac.wings:
        raise InputError("box-beam needs at least one wing", file=ac.source)
    comps = surface_component_names(ac)
    main = ac.main_wing
    fus_half = max((f.max_width() / 2 for f in ac.fuselages), default=0.0)
    extra = {w.uid: [] for w in ac.wings}
    attach_x: dict[str, float] = {}

    def on_wing(point, name):
        cs = main.component_segments[0] if main.component_segments else None
        if cs is None:
            return None
        eta, _, dist = cs.eta_xsi(point)
        if abs(point[1]) > fus_half and dist < 5.0:
            extra[main.uid].append(eta)
            return eta
        return None

    pylon = o.pylons == "beam"
    wing_engines = []                 # (engine, CS eta) of the pylons
    for e in (engine_installations(ac, o) if pylon else ac.engines):
        p = np.asarray(e.position, float)
        eta = on_wing(p * [1.0, -1.0, 1.0] if pylon and p[1] < 0 else p, e.uid)
        if eta is None:
            attach_x[f"engine:{e.uid}"] = float(e.position[0])
        elif pylon:
            wing_engines.append((e, eta))
    for g in ac.landing_gear:
        if not on_wing(g.position, g.uid):
            attach_x[f"gear:{g.uid}"] = float(g.position[0])
    lift = None
    dm = ac.design_masses
    if o.initial_sizing == "bending" and dm is not None and dm.mtom > 0:
        lift = 1.5 * o.load_factor * dm.mtom * 9.80665 / 2.0
    surfaces, surf_parent = [], {}
    for w, c in zip(ac.wings, comps):
        for i, cs in enumerate(w.component_segments or (None,)):
            label = c if i == 0 else f"{c}.cs{i + 1}"
            surfaces.append(surface_geometry(
                ac, w, c, o, extra[w.uid] if i == 0 else (),
                lift=lift if (w is main and i == 0) else None, cs=cs, label=label))
            if i > 0:
                surf_parent[label] = c       # carried by the wing's first segment
    surfaces = tuple(surfaces)
    wing_uids = {w.uid for w in ac.wings}
    carrier = {}              # label -> None (fuselage) or label of the carrier surface
    first_label = {w.uid: c for w, c in zip(ac.wings, comps)}
    for s in surfaces:
        w = ac.wing(s.wing_uid)
        if s.label in surf_parent:
            carrier[s.label] = surf_parent[s.label]
        elif w.parent_uid in wing_uids and w.parent_uid != w.uid:
            carrier[s.label] = first_label[w.parent_uid]
        elif ac.fuselages:
            carrier[s.label] = None
            attach_x[f"root:{s.label}"] = float(s.nodes[0, 0])
    fus = ac.fuselages[0] if ac.fuselages else None
    fgeo = fuselage_geometry(fus, attach_x, o) if fus is not None else None
    fmat = DEFAULT_ALUMINIUM
    if ac.materials:
        al = [m for m in ac.materials if not m.orthotropic]
        if al:
            fmat = Material(E=al[0].e, G=al[0].g, rho=al[0].rho)

    # ---- nodes (g-set): fuselage, then each surface right (and left) side
    xyz, ids, cnode = [], [], []
    conn, vs, sgn, sta, stb, ce = [], [], [], [], [], []
    st_offset, k_st = [], 0
    for s in surfaces:
        st_offset.append(k_st)
        k_st += len(s.eta)
    n_fst = 0 if fgeo is None else len(fgeo.nodes)
    fus_st0 = k_st
    if fgeo is not None:
        for i, p in enumerate(fgeo.nodes):
            xyz.append(p)
            ids.append(1001 + i)
            cnode.append("fuselage")
        e1 = np.diff(fgeo.nodes, axis=0)
        for i in range(n_fst - 1):
            conn.append((i, i + 1))
            t = e1[i] / np.linalg.norm(e1[i])
            vs.append(np.cross([0.0, 0.0, 1.0], t))
            sgn.append(1.0)
            sta.append(fus_st0 + i)
            stb.append(fus_st0 + i + 1)
            ce.append("fuselage")
    surf_nodes = {}            # label -> {side: [g indices]}
    for j, s in enumerate(surfaces):
        sides = {"r": (s.nodes, s.e_chord, s.e_normal)}
        if s.symmetric:
            m = np.array([1.0, -1.0, 1.0])
            sides["l"] = (s.nodes * m, s.e_chord * m, s.e_normal * m)
        surf_nodes[s.label] = {}
        shared_root = s.symmetric and abs(s.nodes[0, 1]) < 1e-3
        for side, (pn, pc, pnorm) in sides.items():
            base = (2 + 2 * j + (side == "l")) * 1000
            idx = []
            for i, p in enumerate(pn):
                if i == 0 and side == "l" and shared_root:
                    idx.append(surf_nodes[s.label]["r"][0])
                    continue
                xyz.append(p if not (i == 0 and shared_root) else p * [1, 0, 1])
                ids.append(base + i)
                cnode.append(s.component)
                idx.append(len(xyz) - 1)
            surf_nodes[s.label][side] = idx
            for i in range(len(pn) - 1):
                a, b = idx[i], idx[i + 1]
                e1 = np.asarray(xyz[b]) - np.asarray(xyz[a])
                e1 /= np.linalg.norm(e1)
                nrm = pnorm[i] + pnorm[i + 1]
                v = np.cross(nrm, e1)
                e3 = np.cross(e1, v)
                e2 = np.cross(e3, e1)
                chord = pc[i] + pc[i + 1]
                conn.append((a, b))
                vs.append(v)
                sgn.append(1.0 if e2 @ chord >= 0 else -1.0)
                sta.append(st_offset[j] + i)
                stb.append(st_offset[j] + i + 1)
                ce.append(s.component)
    # ---- pylons: engine and attachment nodes (plugins/beam/pylons.py)
    pylons, pylon_links = no_pylons(), []
    if wing_engines:
        j_main = next(j for j, s in enumerate(surfaces)
                      if s.wing_uid == main.uid and s.label == s.component)
        pylons, pylon_links = add_pylons(ac, o, surfaces, surf_nodes,
                                         [(e, j_main, eta) for e, eta in wing_engines],
                                         xyz, ids, cnode)
    xyz = np.asarray(xyz, float)
    # ---- rib masses, lumped at the nearest station node of each side
    l_nodes, l_mass, l_comp = [], [], []
    for s in surfaces:
        for e_mid, mass in s.ribs:
            k = int(np.argmin(np.abs(s.eta - e_mid)))
            sides = surf_nodes[s.label]
            for side in sides:          # the mirror side has the mirror rib
                l_nodes.append(sides[side][k])
                l_mass.append(mass)
                l_comp.append(s.component)
    # ---- rigid links: surface roots to their carriers
    links, root_parent = [], {}
    fx = None if fgeo is None else fgeo.nodes[:, 0]
    for s in surfaces:
        mine = surf_nodes[s.label]
        par = carrier.get(s.label, "none")
        for side in mine:
            root = mine[side][0]
            if root in root_parent:
                continue                       # shared root, linked already
            if par is None and fgeo is not None:
                ind = int(np.argmin(np.abs(fx - xyz[root, 0])))
            elif isinstance(par, str) and par in surf_nodes:
                cand = [i for k in surf_nodes[par] for i in surf_nodes[par][k][1:]]
                ind = cand[int(np.argmin(np.linalg.norm(xyz[cand] - xyz[root], axis=1)))]
            else:
                continue
            links.append(RigidLink(ind, (root,)))
            root_parent[root] = ind
    links += [RigidLink(st, (a,)) for st, a in pylon_links]
    # merge links with the same independent node
    merged = {}
    for lk in links:
        merged.setdefault(lk.independent, []).extend(lk.dependent)
    links = tuple(RigidLink(i, tuple(sorted(set(d)))) for i, d in merged.items())
    T_ga, a_nodes = rigid_link_transform(xyz, links)
    # ---- LRA tree on the a-set
    n_g = len(xyz)
    parent_g = -np.ones(n_g, int)
    if fgeo is not None:
        names = fgeo.attachments
        if o.lra_root == "reference":
            root_f = int(np.argmin(np.linalg.norm(fgeo.nodes - ac.reference.point, axis=1)))
        else:
            root_f = next((i for i, nm in enumerate(names) if "root:wing" in nm), n_fst // 2)
        for i in range(n_fst):
            parent_g[i] = -1 if i == root_f else (i + 1 if i < root_f else i - 1)
    for s in surfaces:
        for side, idx in surf_nodes[s.label].items():
            for i in range(1, len(idx)):
                p = idx[i - 1]
                parent_g[idx[i]] = root_parent.get(p, p)
    parent_g[pylons.engine] = pylons.station          # engine nodes hang off their station
    pos = -np.ones(n_g, int)
    pos[a_nodes] = np.arange(len(a_nodes))
    parent_a = np.array([-1 if parent_g[g] < 0 else pos[parent_g[g]] for g in a_nodes])
    if np.any((parent_a < 0) & (parent_g[a_nodes] >= 0)):
        raise RuntimeError("box-beam: an LRA parent is a dependent node")
    layout = build_layout(surfaces, fgeo, o.fuselage_thickness, o)
    sc0 = np.vstack([s.sc for s in surfaces] + ([np.zeros((n_fst, 2))] if n_fst else []))
    return ModelGeometry(surfaces, fgeo, fmat, xyz, np.asarray(ids), tuple(cnode),
                     np.asarray(conn, int), np.asarray(vs), np.asarray(sgn),
                     np.asarray(sta), np.asarray(stb), tuple(ce), links, T_ga, a_nodes,
                     parent_a, layout, sc0, np.asarray(l_nodes, int),
                     np.asarray(l_mass, float), tuple(l_comp),
                     "bending" if lift is not None else "cpacs", pylons)
