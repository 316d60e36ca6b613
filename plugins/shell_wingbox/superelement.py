"""One wingbox side as a Guyan-reduced superelement on its loads-reference-axis nodes.

Nodes: the mesh nodes (:mod:`.mesh`) followed by one LRA node per station. Constraints
(eliminated by :func:`loadsfw.fe.mpc.constraint_transform`, ``u_g = T_gn u_n``):

* at every station except the root an RBE3 spider from the LRA node to the spider points
  of the rib section, in the UM form (:mod:`loadsfw.fe.rbe3_um`: the LRA node stays
  independent, six translations of the spider points are the m-set);
* at the root the wing–carrier connection, ``root_connection``: ``rigid`` — every node of
  the root rib section tied to the root LRA node by an RBE2 (a clamp of the whole root
  section: the box continues into the centre box / fuselage), or ``spider`` — an RBE3-UM
  spider like the other stations (the root section free to warp).

Then the Guyan reduction (:mod:`loadsfw.fe.guyan`) of the n-set onto the six DoF of each
LRA node. Sizing enters through the thickness of every quad and the area of every beam.

With pylons (:mod:`.connections`) the nodes are followed by the engine nodes and the
pylon attachment nodes; the pylon beams are assembled, the attachments tied to the rib
section, and the engine nodes retained after the LRA nodes: the reduced matrices are
``6 (K + n_pylons)`` square, station order then pylon order. ``retained`` adds
rib-section nodes after those (:func:`retained_nodes`: spar-cap corners and/or the rib-web
nodes inside the section; with retained corners the spiders take the section perimeter
and their UM DoF avoid the corners).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

from loadsfw.fe.assembly import assemble, element_dofs
from loadsfw.fe.beam import BeamSections, beam_matrices
from loadsfw.fe.guyan import GuyanReduction, guyan
from loadsfw.fe.mpc import constraint_transform
from loadsfw.fe.rbe3_um import Spider, rbe2_rows, spider_rows
from loadsfw.fe.shell import quad_matrices
from loadsfw.fe.shell_section import ShellSections, isotropic_plane_stress

from .connections import SidePylons, pylon_constraints, um_avoiding
from .mesh import GROUPS, WingMesh
from .stress import beam_axial_stress, shell_stresses

#: square-section factors for the beams' own stiffness: I = A²/12, J = 0.1406 A²
_I_FACTOR, _J_FACTOR = 1.0 / 12.0, 0.1406


@dataclasses.dataclass(frozen=True)
class GroupMaterials:
    """E, G, rho (n_groups,) of every element group of :data:`.mesh.GROUPS`."""

    E: np.ndarray
    G: np.ndarray
    rho: np.ndarray

    @classmethod
    def from_box(cls, mats) -> "GroupMaterials":
        """From a :class:`loadsfw.sections.BoxMaterials` (ribs take the web material)."""
        by = {"t_upper": mats.skin_upper, "t_lower": mats.skin_lower, "t_web": mats.web,
              "a_upper": mats.stringer, "a_lower": mats.stringer, "cap_upper": mats.cap,
              "cap_lower": mats.cap, "rib": mats.web}
        return cls(*(np.array([getattr(by[g], f) for g in GROUPS], float)
                     for f in ("E", "G", "rho")))

    @property
    def nu(self) -> np.ndarray:
        return np.clip(self.E / (2.0 * self.G) - 1.0, 0.0, 0.49)


def shell_sections(t, E, nu, G, rho) -> ShellSections:
    """Isotropic PSHELL-like sections (membrane, bending 12I/t³ = 1, shear 5/6)."""
    t = np.asarray(t, float)
    Q = isotropic_plane_stress(E, nu)
    n = len(t)
    A = t[:, None, None] * Q
    D = (t ** 3 / 12.0)[:, None, None] * Q
    S = (5.0 / 6.0) * (t * G)[:, None, None] * np.eye(2)
    return ShellSections(A=A, B=np.zeros((n, 3, 3)), D=D, S=S, rho_t=rho * t,
                         nsm=np.zeros(n), t_ref=t, has_bending=np.ones(n, bool))


@dataclasses.dataclass(eq=False)
class WingSuperelement:
    """A reduced wingbox side and what its back-substitution needs."""

    mesh: WingMesh
    lra_xyz: np.ndarray
    K_red: np.ndarray                 # (6 K, 6 K) on the LRA nodes, station order
    M_red: np.ndarray
    T_gn: sp.csr_array                # mesh+LRA g-set → n-set
    n_set: np.ndarray
    reduction: GuyanReduction
    t_quad: np.ndarray
    a_beam: np.ndarray
    materials: GroupMaterials
    mass: float                       # kg, structural mass of this side
    K_nn: sp.csr_array | None = None
    M_nn: sp.csr_array | None = None
    a_n: np.ndarray | None = None     # LRA (and engine) DoF in the n-set numbering
    pylons: SidePylons | None = None  # retained engine nodes after the LRA nodes
    retained: np.ndarray | None = None          # retained rib-section mesh nodes
    retained_station: np.ndarray | None = None  # station of each retained node

    @property
    def n_retained(self) -> int:
        return 0 if self.retained is None else len(self.retained)

    @property
    def n_pylons(self) -> int:
        return 0 if self.pylons is None else len(self.pylons)

    @property
    def n_g(self) -> int:
        return 6 * (self.mesh.n_nodes + len(self.lra_xyz) + 2 * self.n_pylons)

    def full_displacements(self, u_lra, P_g=None) -> np.ndarray:
        """(n_g,) or (n_g, k) displacements of the mesh, LRA (and pylon) nodes from the
        a-set displacements ``u_lra`` (6 (K + n_pylons),) or (…, k): the LRA nodes, then
        the engine nodes (and optional g-set loads on the mesh, (n_g,) or (n_g, k))."""
        P_n = None if P_g is None else self.T_gn.T @ np.asarray(P_g, float)
        u_n = self.reduction.expand(u_lra, P_n)
        return self.T_gn @ u_n

    def stresses(self, u_g) -> dict[str, np.ndarray]:
        """Element stresses for full displacements ``u_g`` (n_g,): ``quad_von_mises``,
        ``quad_membrane`` (n_q, 3), ``quad_top``/``quad_bottom``, ``beam_axial`` (n_b,)."""
        m = self.mesh
        u = np.asarray(u_g, float).reshape(-1, 6)
        g = m.quad_group
        mat = self.materials
        Q = isotropic_plane_stress(mat.E[g], mat.nu[g])
        s = shell_stresses(m.xyz[m.quads], u[m.quads], Q, self.t_quad)
        bg = m.beam_group
        sb = beam_axial_stress(m.xyz[m.beams[:, 0]], m.xyz[m.beams[:, 1]],
                               u[m.beams[:, 0]], u[m.beams[:, 1]], mat.E[bg])
        return {"quad_von_mises": s["von_mises"], "quad_membrane": s["membrane"],
                "quad_top": s["top"], "quad_bottom": s["bottom"], "beam_axial": sb}


def side_nodes(mesh: WingMesh, lra_xyz, pylons: SidePylons | None = None) -> np.ndarray:
    """Positions of all nodes of a side: mesh, LRA, engine nodes, attachment nodes."""
    p = SidePylons.none() if pylons is None else pylons
    return np.vstack([mesh.xyz, lra_xyz, p.engine, p.attach])


def assemble_side(mesh: WingMesh, lra_xyz, t_quad, a_beam, mat: GroupMaterials,
                  bending: str = "QUAD4", coupled_mass: bool = True,
                  pylons: SidePylons | None = None):
    """K, M (sparse) of the mesh nodes plus the LRA nodes (massless, no elements) and the
    pylon nodes and beams (massless), and the structural mass [kg]."""
    n_p = 0 if pylons is None else len(pylons)
    n_nodes = mesh.n_nodes + len(lra_xyz) + 2 * n_p
    n_g = 6 * n_nodes
    g = mesh.quad_group
    sec = shell_sections(t_quad, mat.E[g], mat.nu[g], mat.G[g], mat.rho[g])
    Kq, Mq = quad_matrices(mesh.xyz[mesh.quads], sec, bending=bending, coupled=coupled_mass)
    bg = mesh.beam_group
    A = np.asarray(a_beam, float)
    E, G, rho = mat.E[bg], mat.G[bg], mat.rho[bg]
    bsec = BeamSections(EA=E * A, GJ=G * _J_FACTOR * A ** 2, EI_y=E * _I_FACTOR * A ** 2,
                        EI_z=E * _I_FACTOR * A ** 2, mass=rho * A)
    xa, xb = mesh.xyz[mesh.beams[:, 0]], mesh.xyz[mesh.beams[:, 1]]
    Kb, Mb = beam_matrices(xa, xb, mesh.beam_v, bsec)
    dq, db = element_dofs(mesh.quads), element_dofs(mesh.beams)
    K = (assemble(dq, Kq, n_g) + assemble(db, Kb, n_g)).tocsr()
    M = (assemble(dq, Mq, n_g) + assemble(db, Mb, n_g)).tocsr()
    if n_p:
        e0 = mesh.n_nodes + len(lra_xyz)
        conn = np.column_stack([e0 + np.arange(n_p), e0 + n_p + np.arange(n_p)])
        Kp, _ = beam_matrices(pylons.engine, pylons.attach, pylons.v, pylons.sections,
                              mass=False)
        K = (K + assemble(element_dofs(conn), Kp, n_g)).tocsr()
    xyz = mesh.xyz[mesh.quads]
    area = 0.5 * np.linalg.norm(np.cross(xyz[:, 2] - xyz[:, 0], xyz[:, 3] - xyz[:, 1]), axis=1)
    mass = float(np.sum(sec.rho_t * area) + np.sum(rho * A * np.linalg.norm(xb - xa, axis=1)))
    return K, M, mass


#: the ``retained`` options: which rib-section nodes join the LRA nodes in the a-set
RETAINED = ("lra", "lra+caps", "lra+ribs", "lra+caps+ribs")


def retained_nodes(mesh: WingMesh, root_connection: str = "rigid", retained: str = "lra"):
    """The extra a-set mesh nodes of ``retained`` and their stations: per rib section
    (not the rigidly connected root) the spar-cap corner nodes (``caps``: the spider
    points, front spar first, lower then upper) and/or the rib-web nodes inside the
    section perimeter (``ribs``: the rib's out-of-plane plate modes)."""
    if retained not in RETAINED:
        raise ValueError(f"retained {retained!r}: expected one of {RETAINED}")
    k0 = 1 if root_connection == "rigid" else 0
    nodes, st = [], []
    for k in range(k0, len(mesh.spar_nodes)):
        own = []
        if "caps" in retained:
            own += [int(i) for i in mesh.spar_nodes[k][:, [0, -1]].ravel()]
        if "ribs" in retained:
            inner = np.setdiff1d(mesh.sections[k][1], mesh.perimeters[k])
            own += [int(i) for i in inner]
        nodes += own
        st += [k] * len(own)
    return np.array(nodes, int), np.array(st, int)


def side_constraints(mesh: WingMesh, lra_xyz, root_connection: str = "rigid",
                     um: bool = True, pylons: SidePylons | None = None,
                     pylon_connection: str = "rbe3", retained: str = "lra"):
    """T_gn and the n-set of the spiders, the root connection and the pylon attachments
    (module docstring, :mod:`.connections`). With retained cap corners the spiders take
    the whole rib-section perimeter and their UM DoF avoid the (retained) corners."""
    xyz = side_nodes(mesh, lra_xyz, pylons)
    n0 = mesh.n_nodes
    dep, rows, excluded = [], [], {}
    if pylons is not None and len(pylons):
        dep, rows, excluded = pylon_constraints(xyz, mesh, pylons,
                                                n0 + len(lra_xyz) + len(pylons),
                                                pylon_connection)
    caps_kept = "caps" in retained
    if retained != "lra":
        caps, st = retained_nodes(mesh, root_connection, retained)
        for k in np.unique(st):
            own = set(int(i) for i in caps[st == k])
            if own & excluded.get(int(k), set()):
                raise ValueError("retained cap nodes cannot be dependent in an RBE2 pylon "
                                 "fitting (use pylon_connection rbe3)")
            excluded.setdefault(int(k), set()).update(own)
    spiders = []
    for k, ind in mesh.spiders:
        if k == 0 and root_connection == "rigid":
            continue
        if caps_kept:
            ind = mesh.perimeters[k]
        s = Spider(n0 + k, tuple(int(i) for i in ind))
        if k in excluded and um:
            s = dataclasses.replace(s, um=um_avoiding(xyz, s, excluded[k]))
        spiders.append(s)
    d, R = spider_rows(xyz, spiders, um=um)
    dep.append(d)
    rows.append(R)
    if root_connection == "rigid":
        if 0 in excluded or (pylons is not None and np.any(pylons.k == 0)):
            raise ValueError("a pylon at the rigidly connected root station")
        d, R = rbe2_rows(xyz, n0, mesh.sections[0][1])
        dep.append(d)
        rows.append(R)
    elif root_connection != "spider":
        raise ValueError(f"root_connection {root_connection!r}: expected 'rigid' or 'spider'")
    dep = np.concatenate(dep)
    R = sp.vstack([sp.csr_array(r) for r in rows]).tocsr()
    return constraint_transform(6 * len(xyz), dep, R)


def side_tip_solutions(mesh: WingMesh, lra_xyz, t_quad, a_beam, mat: GroupMaterials, *,
                       root_connection: str = "rigid", bending: str = "QUAD4",
                       pylons: SidePylons | None = None, pylon_connection: str = "rbe3",
                       retained: str = "lra") -> np.ndarray:
    """(n_g, 6) full-model displacements of one side under the six unit loads at its tip
    LRA node, the root LRA node held — what the sizing problem needs of a re-analysis —
    by one sparse factorisation of the constrained n-set and six solves, without the
    Guyan reduction (whose statics are exact: the same solution as
    ``full_displacements(static(K_red, P, spc=root))`` of :func:`build_side`, tested)."""
    from loadsfw.fe.solve import static
    lra_xyz = np.asarray(lra_xyz, float)
    if pylons is not None and not len(pylons):
        pylons = None
    K, _, _ = assemble_side(mesh, lra_xyz, t_quad, a_beam, mat, bending, False, pylons)
    T, n_set = side_constraints(mesh, lra_xyz, root_connection, pylons=pylons,
                                pylon_connection=pylon_connection, retained=retained)
    K_nn = (T.T @ K @ T).tocsr()
    pos = -np.ones(K.shape[0], int)
    pos[n_set] = np.arange(len(n_set))
    k_tip = len(lra_xyz) - 1
    root = pos[6 * mesh.n_nodes + np.arange(6)]
    tip = pos[6 * (mesh.n_nodes + k_tip) + np.arange(6)]
    if np.any(root < 0) or np.any(tip < 0):
        raise RuntimeError("shell-wingbox: an LRA DoF became dependent")
    P = np.zeros((len(n_set), 6))
    P[tip, np.arange(6)] = 1.0
    return T @ static(K_nn, P, spc=root)


def build_side(mesh: WingMesh, lra_xyz, t_quad, a_beam, mat: GroupMaterials, *,
               root_connection: str = "rigid", bending: str = "QUAD4",
               coupled_mass: bool = True, block: int = 128, keep_full: bool = False,
               pylons: SidePylons | None = None, pylon_connection: str = "rbe3",
               retained: str = "lra") -> WingSuperelement:
    """Assemble, constrain and reduce one wingbox side onto its LRA nodes (then the
    engine nodes of ``pylons``, then the rib-section nodes of ``retained``,
    :func:`retained_nodes`): the a-set is ``6 (K + n_pylons + n_retained)``."""
    lra_xyz = np.asarray(lra_xyz, float)
    if pylons is not None and not len(pylons):
        pylons = None
    n_p = 0 if pylons is None else len(pylons)
    K, M, mass = assemble_side(mesh, lra_xyz, t_quad, a_beam, mat, bending, coupled_mass,
                               pylons)
    T, n_set = side_constraints(mesh, lra_xyz, root_connection, pylons=pylons,
                                pylon_connection=pylon_connection, retained=retained)
    K_nn = (T.T @ K @ T).tocsr()
    M_nn = (T.T @ M @ T).tocsr()
    pos = -np.ones(K.shape[0], int)
    pos[n_set] = np.arange(len(n_set))
    lra_g = 6 * mesh.n_nodes + np.arange(6 * (len(lra_xyz) + n_p))
    kept = kept_st = None
    if retained != "lra":
        kept, kept_st = retained_nodes(mesh, root_connection, retained)
        lra_g = np.concatenate([lra_g, (6 * kept[:, None] + np.arange(6)).ravel()])
    a_n = pos[lra_g]
    if np.any(a_n < 0):
        raise RuntimeError("shell-wingbox: an LRA DoF became dependent")
    red = guyan(K_nn, M_nn, a_n, block=block)
    return WingSuperelement(mesh, lra_xyz, red.K_aa, red.M_aa, T, n_set, red,
                            np.asarray(t_quad, float), np.asarray(a_beam, float), mat, mass,
                            K_nn if keep_full else None, M_nn if keep_full else None, a_n,
                            pylons, kept, kept_st)
