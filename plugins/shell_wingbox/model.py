"""The ``shell-wingbox`` StructuralModel.

The main wing's box (both sides) is a shell/beam finite-element model (:mod:`.mesh`:
skins, spar and rib webs as CQUAD4 shells, stringers and spar caps as beams), condensed
by Guyan reduction onto the loads-reference-axis nodes, one per station, attached by
RBE3-UM spiders (:mod:`.superelement`). Everything else — fuselage (tube-section beams),
tail surfaces, further component segments, the rigid links of the surface roots to
their carriers and the LRA tree — is the box-beam model's (:mod:`loadsfw.plugins.beam`),
composed, not copied: the shell model uses the box-beam geometry for its stations
(same LRA node ids and positions, so masses, splines, solvers and recovery work
unchanged), assembles the box-beam elements of the other surfaces and adds the reduced
wing at the wing's station nodes before the box-beam's root links are eliminated.

Sizing state: the box-beam variables of every non-shell surface and of the fuselage,
followed by the shell regions' variables ``<label>/<part>/rNN`` (region NN = the bays
between ``bays_per_region`` consecutive stations; parts as in box-beam: ``upper_skin/bK``,
``lower_skin/bK``, ``sparK/web`` [m], ``upper_stringers/bK``, ``lower_stringers/bK``
(area of one stringer), ``sparK/upper_cap``, ``sparK/lower_cap`` [m²]), then one rib-web
thickness per station rib ``<label>/rib/sNN`` [m]. The right side is
meshed and reduced, the left side is its mirror image (reflection of the reduced
matrices: u_y, θ_x, θ_z change sign).
"""
from __future__ import annotations

import dataclasses
from typing import ClassVar, Literal

import numpy as np
import scipy.sparse as sp

from loadsfw.contracts.interfaces import StructuralModel
from loadsfw.contracts.structure import FEModel, LoadsReferenceAxis, SizingState
from loadsfw.errors import InputError
from loadsfw.fe import assemble, beam_matrices
from loadsfw.fe.assembly import element_dofs, lumped_mass_matrix
from loadsfw.plugins.beam.model import BoxBeamModel, BoxBeamOptions, _doc, pylon_stiffness
from loadsfw.sections import BoxSection

from .mesh import GROUPS, MeshError, WingMesh, wing_mesh
from .connections import extended_sets, retained_set, side_pylons
from .superelement import GroupMaterials, WingSuperelement, build_side, side_tip_solutions

#: sign of each DoF component under the reflection y → -y
MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
_PART = {"t_upper": "upper_skin/b{}", "t_lower": "lower_skin/b{}", "t_web": "spar{}/web",
         "a_upper": "upper_stringers/b{}", "a_lower": "lower_stringers/b{}",
         "cap_upper": "spar{}/upper_cap", "cap_lower": "spar{}/lower_cap"}


@dataclasses.dataclass(frozen=True)
class ShellWingboxOptions(BoxBeamOptions):
    """Options of the shell-wingbox model: the box-beam options (stations, defaults,
    fuselage and tail) plus the mesh and reduction."""

    shell_components: tuple[str, ...] = _doc("components whose first component segment "
                                             "is meshed with shells", default=("wing",))
    span_elements: int = _doc("shell elements along the span between two stations",
                              default=2, meta={"min": 1})
    web_elements: int = _doc("shell elements over the spar and rib height", default=2,
                             meta={"min": 1})
    elements_between_stringers: int = _doc("skin elements between two stringers",
                                           default=1, meta={"min": 1})
    spider_points: Literal["corners", "perimeter"] = _doc(
        "RBE3 spider points of each rib section: the spar-cap corners or the whole "
        "perimeter", default="corners")
    root_connection: Literal["rigid", "spider"] = _doc(
        "wing root: the root rib section tied rigidly (RBE2) to the root LRA node, or an "
        "RBE3-UM spider", default="rigid")
    bays_per_region: int = _doc("station bays per sizing region", default=1, meta={"min": 1})
    shell_bending: Literal["QUAD4", "MITC4", "DKQ"] = _doc("plate formulation of the shells",
                                                          default="QUAD4")
    guyan_block: int = _doc("right-hand sides per block of the Guyan reduction",
                            default=128, meta={"min": 1})
    retained: Literal["lra", "lra+caps", "lra+ribs", "lra+caps+ribs"] = _doc(
        "a-set of the reduced wing: the LRA nodes, plus per rib section the spar-cap "
        "corners and/or the rib-web nodes inside the section (section distortion, rib "
        "plate modes); the extra nodes join the LRA as <component>_retained children of "
        "their station", default="lra")
    pylon_connection: Literal["rbe3", "rbe2"] = _doc(
        "pylon attachment to the front- and rear-spar lower caps of the engine's rib "
        "section (pylons: beam): RBE3 (load distribution) or RBE2 (rigid fitting)",
        default="rbe3")

    def __post_init__(self) -> None:
        if self.pylons == "beam" and self.pylon_connection == "rbe2" and "caps" in self.retained:
            raise InputError("pylon_connection rbe2 makes fitting points at the spar caps "
                             "dependent, which retained: " + self.retained + " keeps in the "
                             "a-set: use pylon_connection: rbe3",
                             place="structure.options.pylon_connection")


@dataclasses.dataclass(frozen=True, eq=False)
class ShellLayout:
    """Sizing layout of one shell surface: variable offset, region of every bay, and
    the variable index of every quad / beam. The regions' variables (``per_region``
    each) are followed by one rib web thickness per station rib (``<label>/rib/sNN``,
    index ``rib_start + k`` for station k)."""

    label: str
    surface: int              # index into the box-beam geometry's surfaces
    mesh: WingMesh
    start: int
    n_var: int
    quad_var: np.ndarray
    beam_var: np.ndarray
    materials: GroupMaterials
    region: np.ndarray        # (n_bays,) region of each station bay
    group_offset: dict        # group -> offset of its variables within a region
    per_region: int           # variables per region
    rib_start: int = -1       # variable of the rib of station 0 (one per station rib)

    def var(self, group: str, bay, part) -> np.ndarray:
        """Variable index of ``group`` (:data:`.mesh.GROUPS`) of ``part`` in ``bay``."""
        return (self.start + self.region[np.asarray(bay)] * self.per_region
                + self.group_offset[group] + np.asarray(part))


class ShellWingboxModel(StructuralModel):
    """Wingbox shells and beams, Guyan-reduced on the LRA by RBE3-UM spiders."""

    name: ClassVar[str] = "shell-wingbox"
    Options = ShellWingboxOptions

    def __init__(self, options=None) -> None:
        super().__init__(options)
        self.beam = BoxBeamModel(self.options)
        self._cache: dict[int, tuple[object, tuple]] = {}
        #: the reduced wing sides of the last build, ``{(label, side): WingSuperelement}``
        self.superelements: dict[tuple[str, str], WingSuperelement] = {}
        self._built: tuple | None = None

    def __getstate__(self):
        # the reductions hold SuperLU factors (not picklable): a copy sent to another
        # process rebuilds what it needs
        state = dict(self.__dict__)
        state["superelements"], state["_built"], state["_cache"] = {}, None, {}
        return state

    # ------------------------------------------------------------------ layout
    def layout(self, aircraft):
        """(box-beam geometry, names of the box-beam variables kept, shell layouts,
        SizingState), cached per Aircraft object."""
        hit = self._cache.get(id(aircraft))
        if hit is not None and hit[0] is aircraft:
            return hit[1]
        o = self.options
        geo = self.beam.geometry(aircraft)
        ref = geo.layout.state
        shells, names, vals, lo, up, comps, regs, units = [], [], [], [], [], [], [], []
        shell_labels = [s.label for s in geo.surfaces if s.component in o.shell_components
                        and s.label == s.component]
        if not shell_labels:
            raise InputError(f"shell-wingbox: no surface of components "
                             f"{list(o.shell_components)} in the aircraft",
                             file=aircraft.source)
        keep = [i for i, nm in enumerate(ref.names)
                if nm.split("/", 1)[0] not in shell_labels]
        k = len(keep)
        for j, s in enumerate(geo.surfaces):
            if s.label not in shell_labels:
                continue
            try:
                mesh = wing_mesh(s, o.span_elements, o.web_elements,
                                 o.elements_between_stringers, None, o.spider_points)
            except MeshError as exc:
                raise InputError(f"shell-wingbox mesh of {s.label!r}: {exc} (stations at "
                                 f"CS eta {np.round(s.eta[list(exc.bays)], 4).tolist()}; "
                                 "check the spar and station definitions)",
                                 file=aircraft.source, place=f"wing {s.wing_uid}") from None
            n_c, n_sp = mesh.n_cells, mesh.n_spars
            sizes = {"t_upper": n_c, "t_lower": n_c, "t_web": n_sp, "a_upper": n_c,
                     "a_lower": n_c, "cap_upper": n_sp, "cap_lower": n_sp}
            goff, acc = {}, 0
            for g in _PART:
                goff[g] = acc
                acc += sizes[g]
            n_bays = len(s.boxes) - 1
            region = np.arange(n_bays) // o.bays_per_region
            n_reg = int(region.max()) + 1
            start = k
            for r in range(n_reg):
                st = np.unique(np.concatenate([[b, b + 1] for b in np.nonzero(region == r)[0]]))
                for g in _PART:
                    init = _initial(s, st, g, mesh)
                    for p in range(sizes[g]):
                        part = _PART[g].format(p)
                        names.append(f"{s.label}/{part}/r{r:02d}")
                        comps.append(s.component)
                        regs.append(f"{part}/r{r:02d}")
                        area = g.startswith(("a_", "cap"))
                        units.append("m2" if area else "m")
                        vals.append(init[p])
                        lo.append(o.min_area if area else o.min_thickness)
                        up.append((o.max_stringer_area if g.startswith("a_") else o.max_cap_area)
                                  if area else o.max_thickness)
                        k += 1
            rib_start = k                  # one rib web thickness per station rib
            for r in range(len(s.boxes)):
                names.append(f"{s.label}/rib/s{r:02d}")
                comps.append(s.component)
                regs.append(f"rib/s{r:02d}")
                units.append("m")
                vals.append(o.rib_thickness)
                lo.append(o.min_thickness)
                up.append(o.max_thickness)
                k += 1
            quad_var = np.where(mesh.quad_group == GROUPS.index("rib"),
                                rib_start + mesh.quad_bay,
                                start + region[np.minimum(mesh.quad_bay, n_bays - 1)] * acc
                                + np.array([goff.get(GROUPS[g], 0) for g in mesh.quad_group])
                                + mesh.quad_part)
            beam_var = (start + region[mesh.beam_bay] * acc
                        + np.array([goff[GROUPS[g]] for g in mesh.beam_group]) + mesh.beam_part)
            shells.append(ShellLayout(s.label, j, mesh, start, k - start, quad_var, beam_var,
                                      GroupMaterials.from_box(s.boxes[0].materials),
                                      region, goff, acc, rib_start))
        vals = np.clip(vals, lo, up)
        state = SizingState(tuple(ref.names[i] for i in keep) + tuple(names),
                            np.concatenate([ref.values[keep], vals]),
                            np.concatenate([ref.lower[keep], lo]),
                            np.concatenate([ref.upper[keep], up]),
                            tuple(ref.components[i] for i in keep) + tuple(comps),
                            tuple(ref.regions[i] for i in keep) + tuple(regs),
                            tuple(ref.units[i] for i in keep) + tuple(units))
        out = (geo, np.array(keep, int), tuple(shells), state)
        self._cache = {id(aircraft): (aircraft, out)}
        return out

    def initial_sizing(self, aircraft) -> SizingState:
        """Box-beam variables of the other surfaces and the fuselage, then the shell
        regions' thicknesses and areas (initial values: the box-beam boxes' means), then
        the station ribs' web thicknesses (initial: the option ``rib_thickness``)."""
        return self.layout(aircraft)[3]

    def sized_structure(self, aircraft, sizing: SizingState):
        """``sizing`` as a model-neutral SizedStructure: shell regions ``rNN`` over their
        station bays, box-beam station regions elsewhere (:mod:`.sized`)."""
        from .sized import sized_structure
        return sized_structure(self, aircraft, sizing)

    def stringer_pitches(self, aircraft) -> dict:
        """{stringer variable: pitch [m]}: the box-beam surfaces' (their variables kept),
        and per shell region, cover and cell the mean stringer spacing of its skin quads
        (the ``b`` of the skin-buckling rows; cells without stringers have none)."""
        geo, keep, shells, ref = self.layout(aircraft)
        out = self.beam.stringer_pitches(aircraft)
        names = ref.names
        ebs = self.options.elements_between_stringers
        for sh in shells:
            m = sh.mesh
            xyz = m.xyz[m.quads]
            b = np.linalg.norm(xyz[:, 3] - xyz[:, 0], axis=1) * ebs
            for grp, cover in ((0, "a_upper"), (1, "a_lower")):
                q = np.nonzero((m.quad_group == grp)
                               & (m.stringer_count[np.minimum(m.quad_part, m.n_cells - 1)] > 0))[0]
                v = sh.var(cover, m.quad_bay[q], m.quad_part[q])
                for i in np.unique(v):
                    out[names[int(i)]] = float(b[q[v == i]].mean())
        return out

    def _split(self, aircraft, sizing: SizingState):
        geo, keep, shells, ref = self.layout(aircraft)
        if sizing.names != ref.names:
            raise InputError(f"sizing state with {len(sizing)} variables does not match the "
                             f"shell-wingbox model ({len(ref)} variables, e.g. "
                             f"{ref.names[:1]})")
        v = np.asarray(sizing.values, float)
        bb = np.array(geo.layout.state.values, float)
        bb[keep] = v[:len(keep)]
        return geo, shells, geo.layout.state.with_values(bb), v

    # ------------------------------------------------------------------ build
    def build(self, aircraft, sizing: SizingState) -> FEModel:
        """K, M of the free-flying aircraft on the box-beam LRA, the shell wing reduced."""
        o = self.options
        geo, shells, bb_state, v = self._split(aircraft, sizing)
        st_off = np.cumsum([0] + [len(s.eta) for s in geo.surfaces])
        shell_surf = {sh.surface for sh in shells}
        surf_of_e = np.searchsorted(st_off, geo.st_a, side="right") - 1
        surf_of_e[geo.st_a >= st_off[-1]] = -1                     # fuselage elements
        keep_e = ~np.isin(surf_of_e, list(shell_surf))
        sec = self.beam.element_sections(aircraft, bb_state).take(np.nonzero(keep_e)[0])
        conn = geo.conn[keep_e]
        xa, xb = geo.xyz_g[conn[:, 0]], geo.xyz_g[conn[:, 1]]
        Ke, Me = beam_matrices(xa, xb, geo.v[keep_e], sec)
        n_g = 6 * len(geo.xyz_g)
        dofs = element_dofs(conn)
        K_gg, M_gg = assemble(dofs, Ke, n_g), assemble(dofs, Me, n_g)
        comp_mass: dict[str, float] = {}
        length = np.linalg.norm(xb - xa, axis=1)
        comp_e = [c for c, k in zip(geo.comp_e, keep_e) if k]
        for c, m in zip(comp_e, sec.mass * length):
            comp_mass[c] = comp_mass.get(c, 0.0) + float(m)
        # lumped rib masses of the beam surfaces (the shell ribs are elements)
        ids = geo.ids_g
        shell_nodes = set()
        for sh in shells:
            for idx in _surface_nodes(geo, sh.surface).values():
                shell_nodes.update(idx)
        lk = np.array([n not in shell_nodes for n in geo.lumped_nodes], bool)
        if lk.any():
            M_gg = (M_gg + lumped_mass_matrix(geo.lumped_nodes[lk], geo.lumped_mass[lk],
                                              n_g)).tocsr()
            for c, m in zip(np.array(geo.lumped_comp)[lk], geo.lumped_mass[lk]):
                comp_mass[c] = comp_mass.get(c, 0.0) + float(m)
        # pylons of the beam surfaces (those of the shell surfaces are in the superelement)
        on_beam = ~np.isin(geo.pylons.surface, list(shell_surf))
        if on_beam.any():
            K_gg = (K_gg + pylon_stiffness(geo, n_g, on_beam)).tocsr()
        # retained rib-section nodes: extra g/a-set nodes after the box-beam ones
        rs = retained_set(geo, shells, _surface_nodes, o.root_connection, o.retained)
        xyz_g, ids, comp_g, T, a, parent_a = extended_sets(geo, rs)
        if len(rs):
            n_g = 6 * len(xyz_g)
            K_gg, M_gg = sp.csr_array(K_gg), sp.csr_array(M_gg)
            K_gg.resize((n_g, n_g))
            M_gg.resize((n_g, n_g))
        # shell surfaces: reduce the right side, mirror for the left
        self.superelements = {}
        self._built = (aircraft, v.tobytes())
        rows, cols, kv, mv = [], [], [], []
        info_g = {}
        for sh in shells:
            surf = geo.surfaces[sh.surface]
            t_q = np.where(sh.quad_var >= 0, v[np.maximum(sh.quad_var, 0)], o.rib_thickness)
            a_b = v[sh.beam_var]
            pyl, eng = side_pylons(geo, sh.surface)
            se = build_side(sh.mesh, surf.nodes, t_q, a_b, sh.materials,
                            root_connection=o.root_connection, bending=o.shell_bending,
                            block=o.guyan_block, pylons=pyl,
                            pylon_connection=o.pylon_connection, retained=o.retained)
            self.superelements[(sh.label, "r")] = se
            info_g = dict(se.reduction.info)
            sides = _surface_nodes(geo, sh.surface)
            for side, idx in sides.items():
                idx = (list(idx) + eng.get(side, [])          # + engine, retained nodes
                       + list(rs.g.get((sh.label, side), [])))
                d = (6 * np.asarray(idx)[:, None] + np.arange(6)).ravel()
                s = np.tile(MIRROR, len(idx)) if side == "l" else np.ones(len(d))
                Ks = s[:, None] * se.K_red * s[None, :]
                Ms = s[:, None] * se.M_red * s[None, :]
                rows.append(np.repeat(d, len(d)))
                cols.append(np.tile(d, len(d)))
                kv.append(Ks.ravel())
                mv.append(Ms.ravel())
                comp_mass[surf.component] = comp_mass.get(surf.component, 0.0) + se.mass
        if rows:
            r, c = np.concatenate(rows), np.concatenate(cols)
            K_gg = (K_gg + sp.coo_array((np.concatenate(kv), (r, c)), shape=(n_g, n_g))).tocsr()
            M_gg = (M_gg + sp.coo_array((np.concatenate(mv), (r, c)), shape=(n_g, n_g))).tocsr()
        K_aa = (T.T @ K_gg @ T).tocsr()
        M_aa = (T.T @ M_gg @ T).tocsr()
        K_aa = (0.5 * (K_aa + K_aa.T)).tocsr()
        M_aa = (0.5 * (M_aa + M_aa.T)).tocsr()
        lra = LoadsReferenceAxis(ids[a], xyz_g[a], parent_a, tuple(comp_g[i] for i in a))
        info = {"method": self.name, "n_beam_elements": int(keep_e.sum()),
                "n_sizing_variables": int(len(sizing))}
        for sh in shells:
            m = sh.mesh
            info[f"{sh.label}_shells_per_side"] = int(len(m.quads))
            info[f"{sh.label}_beams_per_side"] = int(len(m.beams))
            info[f"{sh.label}_nodes_per_side"] = int(m.n_nodes)
            info[f"{sh.label}_stations"] = int(len(m.spiders))
            info[f"{sh.label}_retained_nodes_per_side"] = int(
                len(rs.g.get((sh.label, "r"), ())))
        info.update({f"guyan_{k}": val for k, val in info_g.items()})
        return FEModel(K_aa=K_aa, M_aa=M_aa, lra=lra, component_mass=comp_mass, K_gg=K_gg,
                       M_gg=M_gg, T_ga=T, info=info)

    def side_superelement(self, aircraft, sizing: SizingState, label: str = "wing"
                          ) -> WingSuperelement:
        """The reduced right side of shell surface ``label`` for ``sizing``."""
        hit, args = self._side(aircraft, sizing, label)
        if hit is not None:
            return hit                                   # the last build's, same sizing
        return build_side(**args, block=self.options.guyan_block)

    def _side(self, aircraft, sizing: SizingState, label: str):
        """(the last build's superelement of the right side of ``label`` when ``sizing``
        is that build's, else None; the keyword arguments of :func:`.superelement.
        build_side` / :func:`.superelement.side_tip_solutions` for ``sizing``)."""
        geo, shells, _, v = self._split(aircraft, sizing)
        sh = next((s for s in shells if s.label == label), None)
        if sh is None:
            raise InputError(f"shell-wingbox: no shell surface {label!r}")
        hit = self.superelements.get((label, "r"))
        same = (hit is not None and self._built is not None and self._built[0] is aircraft
                and self._built[1] == v.tobytes())
        o = self.options
        t_q = np.where(sh.quad_var >= 0, v[np.maximum(sh.quad_var, 0)], o.rib_thickness)
        args = dict(mesh=sh.mesh, lra_xyz=geo.surfaces[sh.surface].nodes, t_quad=t_q,
                    a_beam=v[sh.beam_var], mat=sh.materials,
                    root_connection=o.root_connection,
                    pylons=side_pylons(geo, sh.surface)[0],
                    pylon_connection=o.pylon_connection, retained=o.retained,
                    bending=o.shell_bending)
        return (hit if same else None), args

    def side_tip_solutions(self, aircraft, sizing: SizingState, label: str = "wing"
                           ) -> np.ndarray:
        """(n_g, 6) displacements of the right side of ``label`` under unit loads at its
        tip LRA node, root held (:func:`.superelement.side_tip_solutions`): the last
        build's superelement when the sizing is that build's, else one direct solve."""
        hit, args = self._side(aircraft, sizing, label)
        if hit is not None:
            from loadsfw.fe.solve import static
            K = len(hit.lra_xyz)
            P = np.zeros((hit.K_red.shape[0], 6))   # station nodes first, then others
            P[6 * (K - 1):6 * K] = np.eye(6)
            return hit.full_displacements(static(hit.K_red, P, spc=np.arange(6)))
        return side_tip_solutions(**args)

    def sizing_problem(self, task, options):
        """The sizing problem of the shell regions on the full model (element stresses
        and panel/web buckling under the critical cases' loads, :mod:`.sizing`):
        ``(problem, free, component mass vectors)`` as the box-beam adapter."""
        from .sizing import shell_sizing_problem
        return shell_sizing_problem(self, task, options)

    # ------------------------------------------------------------------ recovery
    def wing_stresses(self, aircraft, fe: FEModel, u_a, label: str = "wing",
                      side: str = "r") -> dict[str, np.ndarray]:
        """Element stresses of one shell side of the last :meth:`build` for a-set
        displacements ``u_a`` (fe.n_a,) (e.g. an inertia-relieved solution of a critical
        case): LRA → box-beam g-set (``T_ga``) → the side's station nodes (mirrored for
        the left side) → Guyan back-substitution → element stresses."""
        se = self.superelements.get((label, "r"))
        if se is None:
            raise InputError(f"shell-wingbox: no shell surface {label!r} built")
        geo, _, shells, _ = self.layout(aircraft)
        sh = next(s for s in shells if s.label == label)
        rs = retained_set(geo, shells, _surface_nodes, self.options.root_connection,
                          self.options.retained)
        idx = (_surface_nodes(geo, sh.surface)[side] + side_pylons(geo, sh.surface)[1].get(
            side, []) + list(rs.g.get((label, side), [])))   # stations, engines, retained
        u_g = fe.T_ga @ np.asarray(u_a, float)
        d = (6 * np.asarray(idx)[:, None] + np.arange(6)).ravel()
        u_st = u_g[d] * (np.tile(MIRROR, len(idx)) if side == "l" else 1.0)
        return se.stresses(se.full_displacements(u_st))


def _surface_nodes(geo, j: int) -> dict[str, list[int]]:
    """g-node indices of the stations of surface ``j`` per side (box-beam numbering:
    ids (2 + 2j)·1000 + i right, (3 + 2j)·1000 + i left; a shared root is the right
    side's node)."""
    s = geo.surfaces[j]
    pos = {int(i): k for k, i in enumerate(geo.ids_g)}
    out = {"r": [pos[(2 + 2 * j) * 1000 + i] for i in range(len(s.eta))]}
    if s.symmetric:
        base = (3 + 2 * j) * 1000
        out["l"] = [pos.get(base + i, out["r"][0] if i == 0 else None)
                    for i in range(len(s.eta))]
        if None in out["l"]:
            raise RuntimeError("shell-wingbox: box-beam node numbering not as expected")
    return out


def _initial(surf, stations, g: str, mesh: WingMesh) -> np.ndarray:
    """Initial values of group ``g`` over ``stations``: means of the box-beam boxes (one
    stringer's area = smeared area × pitch)."""
    vals = []
    for k in stations:
        box: BoxSection = surf.boxes[k]
        arr = np.asarray(getattr(box, g), float)
        if g in ("t_web", "cap_upper", "cap_lower"):
            x = arr[mesh.spar_index] if box.n_spars >= mesh.n_spars else \
                np.full(mesh.n_spars, arr.mean())
        else:
            x = arr if len(arr) == mesh.n_cells else np.full(mesh.n_cells, arr.mean())
        if g in ("a_upper", "a_lower"):
            x = x * surf.pitch[k, 0 if g == "a_upper" else 1]
        vals.append(x)
    return np.mean(vals, axis=0)
