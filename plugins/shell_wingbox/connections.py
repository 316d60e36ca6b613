"""Parametrised interfaces of a shell wingbox side: the pylon–wing connection, and the
retained rib-section nodes as nodes of the aircraft model (option ``retained``).

(The wing–carrier connection, ``root_connection``, is in :mod:`.superelement`.)

A pylon of the box-beam geometry (:mod:`loadsfw.plugins.beam.pylons`: engine node,
attachment point at the midpoint of the front- and rear-spar lower-cap points of the
station's box, massless pylon beam) enters the side superelement as two extra nodes after
the LRA nodes — the engine node (retained in the a-set of the Guyan reduction, so it is
the same a-set node as in box-beam) and the attachment node — and one pylon beam. The
attachment is tied to the fitting points of the rib section at the engine's station: the
front-spar and rear-spar lower-cap nodes (F, R) and the spar-web nodes above them up to
mid-height (``web_elements // 2`` levels; with two points only the roll about the F–R line
would rest on the caps' own, negligible, rotational stiffness) — ``pylon_connection``:

* ``rbe3`` (default): an RBE3 in the standard form, the attachment node dependent, the
  least-squares rigid fit of the fitting points' translations, unit weights
  (:func:`loadsfw.fe.mpc.rbe3_coefficients`, MSC Nastran QRG "RBE3"): distributes the
  pylon loads to the two spar fittings without stiffening the box;
* ``rbe2``: a rigid fitting, F independent, the attachment node and the other fitting
  points dependent (all six DoF, MSC QRG "RBE2"): the rib section between the fittings
  becomes rigid. The UM components of that station's spider are then chosen
  (column-pivoted QR, as :mod:`loadsfw.fe.rbe3_um`) among its points that are not
  dependent in the RBE2.

Retained set (``retained``, :func:`.superelement.retained_nodes`): the rib-section nodes
kept in a side's a-set become nodes of the aircraft model — appended to the box-beam
g-set and a-set (``T_ga`` extended by an identity block, so every box-beam index, id and
LRA node stays), LRA nodes of component ``<component>_retained``, each a child of its
station node (:func:`retained_set`, :func:`extended_sets`).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg as sla

from loadsfw.contracts.structure import RETAINED_SUFFIX
from loadsfw.fe.beam import BeamSections
from loadsfw.fe.dofs import DOF_PER_NODE
from loadsfw.fe.mpc import rbe3_coefficients
from loadsfw.fe.rbe3_um import Spider, rbe2_rows, spider_rows

@dataclasses.dataclass(frozen=True)
class SidePylons:
    """The pylons of one modelled wing side (right side coordinates).

    Attributes
    ----------
    k : (n,) int -- station (rib section) of each pylon.
    engine, attach : (n, 3) m -- engine node and attachment point.
    v : (n, 3) -- beam orientation vectors.
    sections : BeamSections (n,) -- the pylon beams (engine → attachment), massless.
    """

    k: np.ndarray
    engine: np.ndarray
    attach: np.ndarray
    v: np.ndarray
    sections: BeamSections

    def __len__(self) -> int:
        return len(self.k)

    @classmethod
    def none(cls) -> "SidePylons":
        z = np.zeros(0)
        return cls(np.zeros(0, int), np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)),
                   BeamSections(EA=z, GJ=z, EI_y=z, EI_z=z))

    def take(self, sel) -> "SidePylons":
        sel = np.asarray(sel)
        return SidePylons(self.k[sel], self.engine[sel], self.attach[sel], self.v[sel],
                          BeamSections(**{f: getattr(self.sections, f)[sel]
                                          for f in ("EA", "GJ", "EI_y", "EI_z")}))


def fitting_points(mesh, k: int) -> tuple[int, ...]:
    """The pylon fitting points of rib section ``k``: the front-spar and rear-spar
    nodes from the lower cap to mid-height, front lower cap first, rear lower cap second."""
    sp_ = mesh.spar_nodes[k]
    h = sp_.shape[1] // 2
    rest = [int(n) for i in (0, -1) for n in sp_[i, 1:max(h, 1) + 1]]
    return (int(sp_[0, 0]), int(sp_[-1, 0]), *rest)


def pylon_constraints(xyz, mesh, pylons: SidePylons, attach0: int, connection: str):
    """Constraint rows of the pylon attachments (attachment node ``attach0 + i`` of
    pylon i) in the row form of :func:`loadsfw.fe.rbe3_um.spider_rows`, and the spider
    points (mesh node indices) the station spiders must not take as UM DoF.

    Returns
    -------
    dependent (m,), R (m, n_dof) coo, excluded : dict station → set of node indices.
    """
    deps, rows, excluded = [], [], {}
    for i, k in enumerate(pylons.k):
        pts = fitting_points(mesh, int(k))
        a = attach0 + i
        if connection == "rbe3":
            d, R = spider_rows(xyz, [Spider(a, pts)], um=False)
        elif connection == "rbe2":
            d, R = rbe2_rows(xyz, pts[0], [a, *pts[1:]])
            excluded.setdefault(int(k), set()).update(pts[1:])
        else:
            raise ValueError(f"pylon_connection {connection!r}: expected 'rbe3' or 'rbe2'")
        deps.append(d)
        rows.append(R)
    return deps, rows, excluded


def um_avoiding(xyz, spider: Spider, avoid: set) -> tuple[int, ...]:
    """Six UM DoF of ``spider`` (translations of its points) chosen by column-pivoted QR
    of the RBE3 coefficients among the points not in ``avoid``."""
    C = rbe3_coefficients(xyz[spider.ref], xyz[list(spider.nodes)], spider.comps,
                          spider.weights)
    sel = np.concatenate([DOF_PER_NODE * nd + np.asarray(cc, int)
                          for nd, cc in zip(spider.nodes, spider.comps)])
    ok = np.concatenate([np.full(len(cc), nd not in avoid)
                         for nd, cc in zip(spider.nodes, spider.comps)])
    cols = np.nonzero(ok)[0]
    piv = sla.qr(C[:, cols], mode="r", pivoting=True)[1][:6]
    return tuple(int(x) for x in sel[cols[piv]])


def side_pylons(geo, j: int) -> tuple[SidePylons, dict[str, list[int]]]:
    """The pylons of surface ``j`` of a box-beam geometry ``geo`` for its modelled
    (right) side, and per side the g-node indices of their engine nodes in the same
    order (the left side's are the mirror images, matched by position)."""
    from loadsfw.errors import MissingCapability
    pyl = geo.pylons
    on = np.nonzero(pyl.surface == j)[0] if len(pyl) else np.zeros(0, int)
    right = [i for i in on if pyl.side[i] == "r"]
    left = [i for i in on if pyl.side[i] == "l"]
    xyz = geo.xyz_g
    out = {"r": [int(pyl.engine[i]) for i in right]}
    if left or geo.surfaces[j].symmetric:
        match = []
        for i in right:
            want = xyz[pyl.engine[i]] * [1.0, -1.0, 1.0]
            hit = [m for m in left if np.allclose(xyz[pyl.engine[m]], want, atol=1e-9)]
            if not hit:
                raise MissingCapability(
                    f"shell-wingbox: engine {pyl.uid[i]!r} has no mirror image; the left "
                    "wing side is the mirror of the right one, so asymmetric engine "
                    "installations are not supported")
            match.append(int(pyl.engine[hit[0]]))
        if len(match) != len(left):
            raise MissingCapability("shell-wingbox: a left-side engine without a right-side "
                                    "mirror image is not supported")
        out["l"] = match
    sel = np.array(right, int)
    side = SidePylons(pyl.k[sel], xyz[pyl.engine[sel]], xyz[pyl.attach[sel]], pyl.v[sel],
                      BeamSections(**{f: getattr(pyl.sections, f)[sel]
                                      for f in ("EA", "GJ", "EI_y", "EI_z")}))
    return side, out


# ---------------------------------------------------------------- retained set on the aircraft
@dataclasses.dataclass(frozen=True, eq=False)
class RetainedSet:
    """The retained rib-section nodes of the shell surfaces as extra g-set and a-set nodes
    of the aircraft (appended after the box-beam nodes, so every box-beam index stays).

    Attributes
    ----------
    xyz : (n, 3) m; ids : (n,) int; component : (n,) str (``<component>_retained``).
    parent_g : (n,) int -- box-beam g-index of each node's station node (its LRA parent).
    g : dict (label, side) -> (m,) int -- extended g-indices in the superelement's order.
    """

    xyz: np.ndarray
    ids: np.ndarray
    component: tuple
    parent_g: np.ndarray
    g: dict

    def __len__(self) -> int:
        return len(self.ids)


def retained_set(geo, shells, surface_nodes, root_connection: str, retained: str
                 ) -> RetainedSet:
    """The :class:`RetainedSet` of ``shells`` (shell layouts: ``label``, ``surface``,
    ``mesh``); ``surface_nodes(geo, j)`` gives the station g-nodes per side. Ids:
    ``100000 (1 + j) + i`` right side, ``+ 50000`` left side."""
    from .superelement import retained_nodes
    n0 = len(geo.xyz_g)
    xyz, ids, comp, par, g = [], [], [], [], {}
    for sh in shells:
        nodes, st = retained_nodes(sh.mesh, root_connection, retained)
        if not len(nodes):
            continue
        if len(nodes) >= 50000:
            raise ValueError("shell-wingbox: more than 49 999 retained nodes per side")
        surf = geo.surfaces[sh.surface]
        for side, stn in surface_nodes(geo, sh.surface).items():
            p = sh.mesh.xyz[nodes] * ([1.0, -1.0, 1.0] if side == "l" else 1.0)
            start = n0 + len(ids)
            g[(sh.label, side)] = start + np.arange(len(nodes))
            xyz.append(p)
            ids.extend(100000 * (1 + sh.surface) + (50000 if side == "l" else 0)
                       + 1 + np.arange(len(nodes)))
            comp.extend([surf.component + RETAINED_SUFFIX] * len(nodes))
            par.extend(np.asarray(stn)[st])
    return RetainedSet(np.vstack(xyz) if xyz else np.zeros((0, 3)), np.array(ids, int),
                       tuple(comp), np.array(par, int), g)


def extended_sets(geo, rs: RetainedSet):
    """g-set positions, ids, components, ``T_ga``, a-set nodes and LRA parents of the
    box-beam geometry ``geo`` extended by the retained nodes (independent, a-set)."""
    import scipy.sparse as sp
    n = len(rs)
    n_g0 = len(geo.xyz_g)
    if n == 0:
        return geo.xyz_g, geo.ids_g, geo.comp_g, geo.T_ga, geo.a_nodes, geo.parent_a
    T = sp.block_diag([geo.T_ga, sp.eye_array(6 * n)], format="csr")
    a_nodes = np.concatenate([geo.a_nodes, n_g0 + np.arange(n)])
    pos = -np.ones(n_g0, int)
    pos[geo.a_nodes] = np.arange(len(geo.a_nodes))
    parent = np.concatenate([geo.parent_a, pos[rs.parent_g]])
    if np.any(pos[rs.parent_g] < 0):
        raise RuntimeError("shell-wingbox: a retained node's station is a dependent node")
    return (np.vstack([geo.xyz_g, rs.xyz]), np.concatenate([geo.ids_g, rs.ids]),
            tuple(geo.comp_g) + rs.component, T, a_nodes, parent)
