"""The ``box-beam`` StructuralModel.

Every lifting surface becomes a chain of 3-D Timoshenko beams (:mod:`loadsfw.fe.beam`)
along the shear-centre line of its wingbox, the fuselage a chain along its reference
axis; each surface root is tied to its carrier (fuselage node at the same x, or the
nearest node of the parent surface) by an RBE2 rigid link, so that the whole aircraft is
one free-flying structure.

Sets: the g-set holds every beam node; the dependent root nodes of the rigid links are
eliminated, ``u_g = T_ga u_a``; the a-set (the LRA) holds all other nodes.
A symmetric surface is modelled on both sides (full aircraft, symmetric and
antisymmetric modes); both sides carry the same component name (``"wing"``, ``"htp"``
...), the side is the sign of y. The LRA tree is rooted at the fuselage node at the main
wing attachment (cut loads on the fuselage are then summed from the nose and from the
tail towards the wing; option ``lra_root: reference`` roots it at the fuselage node
nearest the aircraft's reference point instead); surfaces hang off their attachment
nodes.

With ``pylons: beam`` every wing-mounted engine hangs on a massless pylon beam from an
engine node (an a-set node, child of its wing station in the LRA tree) to an attachment
node tied to that station by an RBE2 (:mod:`.pylons`); the pylons carry no sizing
variables and are not in ``geo.conn`` (:func:`pylon_stiffness`).

Section properties at each station come from :class:`loadsfw.sections.BoxSection`
(surfaces) and :func:`loadsfw.sections.shell.shell_section` (fuselage); an element takes
the mean of its two end stations. The beam axis is the elastic axis (no stiffness
offset); the section CG offset from it is kept in the mass (inertial bending–torsion
coupling); the product of inertia EI_yz of unsymmetric boxes is neglected.
"""
from __future__ import annotations

import dataclasses
from typing import ClassVar, Literal

import numpy as np
import scipy.sparse as sp

from loadsfw.contracts.interfaces import StructuralModel
from loadsfw.contracts.structure import FEModel, LoadsReferenceAxis, SizingState
from loadsfw.errors import InputError
from loadsfw.fe import BeamSections, assemble, beam_matrices
from loadsfw.fe.assembly import element_dofs, lumped_mass_matrix
from loadsfw.sections.shell import shell_section

from .topology import ModelGeometry, build_geometry

PROPS = ("EA", "GJ", "EI_y", "EI_z", "kGA_y", "kGA_z", "mass", "I_p", "i_y", "i_z")


def _doc(text, **kw):
    return dataclasses.field(metadata={"doc": text, **kw.pop("meta", {})}, **kw)


@dataclasses.dataclass(frozen=True)
class BoxBeamOptions:
    """Options of the box-beam model (SI units)."""

    stations_per_surface: int = _doc("uniform stations per lifting surface (plus kinks)",
                                     default=16, meta={"min": 2})
    stations: Literal["uniform", "ribs"] = _doc("station placement: uniform in CS eta or at "
                                                "the CPACS ribs", default="uniform")
    fuselage_nodes: int = _doc("uniform fuselage stations (plus attachments)", default=24,
                               meta={"min": 2})
    skin_thickness: float = _doc("skin thickness where CPACS has none [m]", default=0.004)
    web_thickness: float = _doc("spar web thickness where CPACS has none [m]", default=0.004)
    override_thickness: bool = _doc("use skin_/web_thickness everywhere, ignoring CPACS",
                                    default=False)
    stringer_area: float = _doc("stringer area where CPACS has none [m²]", default=3.0e-4)
    stringer_pitch: float = _doc("stringer pitch where CPACS has none [m]", default=0.15)
    cap_area: float = _doc("spar cap area where CPACS has none [m²]", default=3.0e-4)
    default_spar_xsi: tuple[float, ...] = _doc("spar positions (CS xsi) where fewer than two "
                                               "spars reach a station", default=(0.15, 0.65))
    fuselage_thickness: float = _doc("initial equivalent fuselage shell thickness [m]",
                                     default=0.004)
    fuselage_mass_factor: float = _doc("fuselage mass per area / (ρ t): frames, stringers",
                                       default=1.5, meta={"min": 0.0})
    fuselage_min_diameter_ratio: float = _doc("smallest fuselage section diameter / largest "
                                              "(nose and tail cones)", default=0.25)
    fuselage_polygon_points: int = _doc("polygon points per fuselage section", default=48)
    min_thickness: float = _doc("lower bound of thickness variables [m]", default=0.001)
    max_thickness: float = _doc("upper bound of thickness variables [m]", default=0.05)
    min_area: float = _doc("lower bound of area variables [m²]", default=1.0e-6)
    max_stringer_area: float = _doc("upper bound of stringer areas [m²]", default=3.0e-3)
    max_cap_area: float = _doc("upper bound of spar cap areas [m²]", default=1.0e-2)
    lra_root: Literal["wing", "reference"] = _doc(
        "root of the LRA tree: the fuselage node at the main-wing attachment, or the one "
        "nearest the aircraft's reference point", default="wing")
    missing_material: Literal["error", "default"] = _doc(
        "a material uID the file references but does not define: an error, or the "
        "default aluminium with a warning", default="error")
    shear_centre_pieces: int = _doc("idealisation pieces per wall for the shear centre",
                                    default=16)
    include_ribs: bool = _doc("add the CPACS ribs' mass, lumped at the nearest station",
                              default=True)
    rib_thickness: float = _doc("rib thickness where CPACS has none [m]", default=0.003)
    initial_sizing: Literal["cpacs", "bending"] = _doc(
        "initial main-wing sizing: the CPACS thicknesses, or raised to carry an elliptic "
        "lift of load_factor × 1.5 × MTOM g (needs design masses; else CPACS)",
        default="bending")
    load_factor: float = _doc("limit load factor of the initial bending sizing", default=2.5)
    sizing_stress: float = _doc("allowable direct stress of the initial sizing [Pa]",
                                default=300e6)
    sizing_shear: float = _doc("allowable shear stress of the initial sizing [Pa]",
                               default=150e6)
    pylons: Literal["none", "beam"] = _doc(
        "pylon–wing connection: none (engines are mass points of the mass model) or beam "
        "(an engine node on a pylon beam to the wing box, plugins/beam/pylons.py)",
        default="none")
    pylon_engines: tuple[tuple[float, ...], ...] = _doc(
        "engine positions [x, y, z] m (each with its mirror image) where the aircraft file "
        "has no engines; used with pylons: beam", default=())
    pylon_stiffness: Literal["frequency", "properties"] = _doc(
        "pylon stiffness from target engine frequencies on a rigid wing, or given section "
        "properties", default="frequency")
    pylon_frequencies: tuple[float, ...] = _doc(
        "engine-on-pylon (pitch, yaw) frequencies [Hz] on a rigid wing (an assumption of "
        "the order of underwing turbofan installations)", default=(3.0, 2.5))
    pylon_engine_mass: float = _doc("engine mass the frequency targets refer to [kg]",
                                    default=3600.0, meta={"gt": 0.0})
    pylon_axial_factor: float = _doc("axial (fore-aft) engine frequency / the higher of "
                                     "pitch and yaw", default=4.0, meta={"gt": 0.0})
    pylon_properties: tuple[float, ...] = _doc(
        "pylon_stiffness: properties — EA [N], EI_y (lateral), EI_z (vertical), GJ [N·m²]",
        default=(1.0e9, 1.0e8, 1.0e8, 5.0e7))


def pylon_stiffness(geo, n_g: int, select=None) -> sp.csr_array:
    """K_gg contribution (n_g, n_g) of the (massless) pylon beams of ``geo.pylons``
    (``select``: a boolean mask of the pylons to include)."""
    pyl = geo.pylons
    sel = np.ones(len(pyl), bool) if select is None else np.asarray(select, bool)
    conn = pyl.conn[sel]
    sec = BeamSections(**{f: getattr(pyl.sections, f)[sel]
                          for f in ("EA", "GJ", "EI_y", "EI_z")})
    Ke, _ = beam_matrices(geo.xyz_g[conn[:, 0]], geo.xyz_g[conn[:, 1]], pyl.v[sel], sec,
                          mass=False)
    return assemble(element_dofs(conn), Ke, n_g).tocsr()


class BoxBeamModel(StructuralModel):
    """Wingbox beams along the shear-centre line, fuselage shell beam, one free aircraft."""

    name: ClassVar[str] = "box-beam"
    Options = BoxBeamOptions

    def __init__(self, options=None) -> None:
        super().__init__(options)
        self._cache: dict[int, tuple[object, ModelGeometry]] = {}

    # ------------------------------------------------------------------ geometry
    def geometry(self, aircraft) -> ModelGeometry:
        """The sizing-independent model (cached per Aircraft object)."""
        hit = self._cache.get(id(aircraft))
        if hit is not None and hit[0] is aircraft:
            return hit[1]
        geo = build_geometry(aircraft, self.options)
        self._cache = {id(aircraft): (aircraft, geo)}
        return geo

    # ------------------------------------------------------------------ sizing
    def initial_sizing(self, aircraft) -> SizingState:
        """Thicknesses and areas from CPACS (defaults from the options where absent)."""
        return self.geometry(aircraft).layout.state

    def sized_structure(self, aircraft, sizing: SizingState):
        """``sizing`` as a model-neutral SizedStructure: per station a CS region between
        the midpoints to its neighbours (:mod:`.sized`)."""
        from .sized import sized_structure
        return sized_structure(self, aircraft, sizing)

    def stringer_pitches(self, aircraft) -> dict:
        """{stringer variable: pitch [m]} (the stiffening-ratio rule of the sizers,
        :mod:`loadsfw.sizing.proportions`)."""
        from .sizing import stringer_pitches
        return stringer_pitches(self.geometry(aircraft).surfaces)

    def _check_sizing(self, geo, sizing: SizingState) -> np.ndarray:
        ref = geo.layout.state
        if sizing.names != ref.names:
            raise InputError(f"sizing state with {len(sizing)} variables does not match the "
                             f"box-beam model ({len(ref)} variables, e.g. {ref.names[:1]})")
        return np.asarray(sizing.values, float)

    def station_properties(self, aircraft, sizing: SizingState, jacobian: bool = False):
        """Section properties at every station for ``sizing``.

        Returns
        -------
        props : dict name -> (n_stations,) -- EA, GJ, EI_y, EI_z, kGA_y, kGA_z, mass, I_p,
            i_y, i_z and the CG offset ``cg_y``, ``cg_z`` from the LRA node (section axes).
        jac : dict name -> scipy.sparse (n_stations, n_var) or None -- analytic derivatives
            of EA, GJ, EI_y, EI_z, mass, I_p.
        """
        geo = self.geometry(aircraft)
        v = self._check_sizing(geo, sizing)
        lay = geo.layout
        n_st = len(lay.slices)
        out = {k: np.zeros(n_st) for k in PROPS + ("cg_y", "cg_z")}
        jrows, jcols, jvals = {k: [] for k in ("EA", "GJ", "EI_y", "EI_z", "mass", "I_p")}, \
            {k: [] for k in ("EA", "GJ", "EI_y", "EI_z", "mass", "I_p")}, \
            {k: [] for k in ("EA", "GJ", "EI_y", "EI_z", "mass", "I_p")}
        surf = {s.label: s for s in geo.surfaces}
        fmat = geo.fuselage_material
        for k, (comp, i, sl) in enumerate(lay.slices):
            x = v[sl] * lay.scale[sl]
            if comp == "fuselage":
                poly = geo.fuselage.polygons[i]
                tw = shell_section(poly, x[0], fmat,
                                   mass_t=fmat.rho * x[0] * self.options.fuselage_mass_factor)
                p = tw.properties(shear_centre=False)
                cg = p.cg
                if jacobian:
                    sens = tw.sensitivities()
                    d = {"EA": fmat.E * sens["Et_d"]["EA"].sum(),
                         "EI_y": fmat.E * sens["Et_d"]["EI_yy"].sum(),
                         "EI_z": fmat.E * sens["Et_d"]["EI_zz"].sum(),
                         "GJ": sens["t"]["GJ"].sum(),
                         "mass": fmat.rho * self.options.fuselage_mass_factor
                         * sens["mass_t"]["mass"].sum(),
                         "I_p": fmat.rho * self.options.fuselage_mass_factor
                         * sens["mass_t"]["I_p"].sum()}
                    for name, val in d.items():
                        jrows[name].append([k])
                        jcols[name].append([sl.start])
                        jvals[name].append([val])
            else:
                box = surf[comp].boxes[i].with_variables(x)
                p = box.properties(shear_centre=False)
                cg = p.cg - geo.sc0[k]
                if jacobian:
                    J = box.jacobian()
                    for name, src in (("EA", "EA"), ("GJ", "GJ"), ("EI_y", "EI_yy"),
                                      ("EI_z", "EI_zz"), ("mass", "mass"), ("I_p", "I_p")):
                        jrows[name].append(np.full(sl.stop - sl.start, k))
                        jcols[name].append(np.arange(sl.start, sl.stop))
                        jvals[name].append(J[src] * lay.scale[sl])
            out["EA"][k], out["GJ"][k] = p.EA, p.GJ
            out["EI_y"][k], out["EI_z"][k] = p.EI_yy, p.EI_zz
            out["kGA_y"][k], out["kGA_z"][k] = p.GA_y, p.GA_z
            out["mass"][k], out["I_p"][k] = p.mass, p.I_p
            out["i_y"][k], out["i_z"][k] = p.i_yy, p.i_zz
            out["cg_y"][k], out["cg_z"][k] = cg
        jac = None
        if jacobian:
            jac = {name: sp.csr_array((np.concatenate(jvals[name]),
                                       (np.concatenate(jrows[name]), np.concatenate(jcols[name]))),
                                      shape=(n_st, len(v))) for name in jrows}
        return out, jac

    def element_sections(self, aircraft, sizing: SizingState) -> BeamSections:
        """Beam sections of all elements (mean of their two end stations), local axes."""
        geo = self.geometry(aircraft)
        st, _ = self.station_properties(aircraft, sizing)
        a, b = geo.st_a, geo.st_b
        mean = {k: 0.5 * (st[k][a] + st[k][b]) for k in st}
        cg = np.column_stack([geo.side_sign * mean["cg_y"], mean["cg_z"]])
        return BeamSections(EA=mean["EA"], GJ=mean["GJ"], EI_y=mean["EI_y"], EI_z=mean["EI_z"],
                            kGA_y=mean["kGA_y"], kGA_z=mean["kGA_z"], mass=mean["mass"],
                            cg=cg, I_p=mean["I_p"], i_y=mean["i_y"], i_z=mean["i_z"])

    def element_jacobian(self, aircraft, sizing: SizingState) -> dict[str, sp.csr_array]:
        """Analytic derivatives of the element properties (EA, GJ, EI_y, EI_z, mass per
        length, I_p) with respect to the sizing variables: ``{name: (n_e, n_var)}``
        sparse; an element is the mean of its two end stations."""
        geo = self.geometry(aircraft)
        _, jac = self.station_properties(aircraft, sizing, jacobian=True)
        n_e, n_st = len(geo.conn), len(geo.layout.slices)
        e = np.arange(n_e)
        avg = sp.csr_array((np.full(2 * n_e, 0.5), (np.concatenate([e, e]),
                                                    np.concatenate([geo.st_a, geo.st_b]))),
                           shape=(n_e, n_st))
        return {k: (avg @ v).tocsr() for k, v in jac.items()}

    # ------------------------------------------------------------------ build
    def build(self, aircraft, sizing: SizingState) -> FEModel:
        """K, M of the free-flying aircraft for ``sizing`` (geometry cached)."""
        geo = self.geometry(aircraft)
        sec = self.element_sections(aircraft, sizing)
        xa, xb = geo.xyz_g[geo.conn[:, 0]], geo.xyz_g[geo.conn[:, 1]]
        Ke, Me = beam_matrices(xa, xb, geo.v, sec)
        n_g = 6 * len(geo.xyz_g)
        dofs = element_dofs(geo.conn)
        K_gg, M_gg = assemble(dofs, Ke, n_g), assemble(dofs, Me, n_g)
        if len(geo.lumped_nodes):
            M_gg = (M_gg + lumped_mass_matrix(geo.lumped_nodes, geo.lumped_mass, n_g)).tocsr()
        if len(geo.pylons):
            K_gg = (K_gg + pylon_stiffness(geo, n_g)).tocsr()
        T = geo.T_ga
        K_aa = (T.T @ K_gg @ T).tocsr()
        M_aa = (T.T @ M_gg @ T).tocsr()
        length = np.linalg.norm(xb - xa, axis=1)
        comp_mass: dict[str, float] = {}
        for c, m in zip(geo.comp_e + geo.lumped_comp,
                        np.concatenate([sec.mass * length, geo.lumped_mass])):
            comp_mass[c] = comp_mass.get(c, 0.0) + float(m)
        a = geo.a_nodes
        lra = LoadsReferenceAxis(geo.ids_g[a], geo.xyz_g[a], geo.parent_a,
                                 tuple(geo.comp_g[i] for i in a))
        info = {"method": self.name, "n_elements": int(len(geo.conn)),
                "n_nodes_g": int(len(geo.xyz_g)), "n_rigid_links": int(len(geo.links)),
                "n_dependent_nodes": int(sum(len(lk.dependent) for lk in geo.links)),
                "n_sizing_variables": int(len(sizing)),
                "rib_mass_kg": float(geo.lumped_mass.sum()),
                "initial_sizing": geo.initial_sizing, "n_pylons": int(len(geo.pylons))}
        for s in geo.surfaces:
            info[f"stations_{s.label}"] = int(len(s.eta))
        return FEModel(K_aa=K_aa, M_aa=M_aa, lra=lra, component_mass=comp_mass, K_gg=K_gg,
                       M_gg=M_gg, T_ga=T, info=info)
