"""The box-beam model as the structure of the aeroelastic sizing constraints:
:class:`BoxBeamStiffness` gives K_aa(x), M_aa(x) and the bilinear-form derivatives
``∂(uᵀ K_aa v)/∂x``, ``∂(uᵀ M_aa v)/∂x`` from the analytic section-property derivatives
of the box-beam model (the ``StiffnessModel`` / ``MassStiffnessModel`` protocols of
:mod:`loadsfw.sizing.aeroelastic_static` and :mod:`loadsfw.sizing.aeroelastic_flutter`).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

from loadsfw.fe.assembly import element_dofs
from loadsfw.fe.beam import BeamSections, beam_matrices

STIFFNESS_PROPS = (("EA", "EA"), ("GJ", "GJ"), ("EI_y", "EI_y"), ("EI_z", "EI_z"),
                   ("kGA_y", "GA_y"), ("kGA_z", "GA_z"))


class BoxBeamStiffness:
    """K_aa(x) and ∂(uᵀ K_aa v)/∂x of the box-beam model.

    ``K_aa = T_gaᵀ (Σ_e K_e) T_ga`` with ``K_e`` linear in EA, GJ and rational in EI, kGA
    (Timoshenko): per element and property the derivative ∂K_e/∂p by a central difference
    of the element matrix in that property alone (exact for EA and GJ, O(h²) for the
    others, h = 10⁻⁴ relative), chained with the model's analytic derivatives of the
    element properties (``element_jacobian``) and of the shear stiffness
    ``GA = Σ G t ℓ cos²`` (linear in the wall thicknesses). A variable touches only the
    elements next to its station, so all n derivatives cost one sparse product.
    """

    def __init__(self, structure, aircraft, sizing) -> None:
        self.structure, self.aircraft, self.sizing = structure, aircraft, sizing
        geo = structure.geometry(aircraft)
        self.geo = geo
        self.dofs = element_dofs(geo.conn)
        self.T = sp.csr_array(geo.T_ga)
        self.xa, self.xb = geo.xyz_g[geo.conn[:, 0]], geo.xyz_g[geo.conn[:, 1]]
        n_e, n_st = len(geo.conn), len(geo.layout.slices)
        e = np.arange(n_e)
        self.avg = sp.csr_array((np.full(2 * n_e, 0.5), (np.concatenate([e, e]),
                                 np.concatenate([geo.st_a, geo.st_b]))), shape=(n_e, n_st))
        self._fe = (None, None)
        self._jac = (None, None)
        self._shear = None

    def state(self, x):
        return self.sizing.with_values(np.asarray(x, float))

    def sections(self, x):
        """The element sections of x (cached: stiffness and mass derivatives share them)."""
        key = np.asarray(x, float).tobytes()
        if getattr(self, "_sec", (None,))[0] != key:
            self._sec = (key, self.structure.element_sections(self.aircraft, self.state(x)))
        return self._sec[1]

    def fe(self, x):
        key = np.asarray(x, float).tobytes()
        if self._fe[0] != key:
            self._fe = (key, self.structure.build(self.aircraft, self.state(x)))
        return self._fe[1]

    def _shear_jacobian(self, x) -> dict:
        """d GA_y, d GA_z of the stations (n_st, n): GA = Σ G t ℓ cos² is linear in the wall
        thicknesses (and the fuselage shell's in its one thickness), so these do not depend
        on x."""
        geo, lay = self.geo, self.geo.layout
        x = np.asarray(x, float)
        surf = {s.label: s for s in geo.surfaces}
        rows, cols, vy, vz = [], [], [], []
        base, _ = self.structure.station_properties(self.aircraft, self.state(x))
        for k, (comp, i, sl) in enumerate(lay.slices):
            if comp == "fuselage":          # one thickness: GA = t · GA(1)
                t = x[sl.start]
                rows.append([k])
                cols.append([sl.start])
                vy.append([base["kGA_y"][k] / t])
                vz.append([base["kGA_z"][k] / t])
                continue
            box = surf[comp].boxes[i].with_variables(x[sl] * lay.scale[sl])
            tw = box.thin_walled()
            cos2 = (tw.delta / tw.length[:, None]) ** 2
            gl = tw.wall_G * tw.length
            n_wall = len(gl)                # t_upper, t_lower, t_web: the first variables
            j = np.arange(sl.start, sl.start + n_wall)
            rows.append(np.full(n_wall, k))
            cols.append(j)
            vy.append(gl * cos2[:, 0] * lay.scale[j])
            vz.append(gl * cos2[:, 1] * lay.scale[j])
        r, c = np.concatenate(rows), np.concatenate(cols)
        shape = (len(lay.slices), len(x))
        return {"kGA_y": sp.csr_array((np.concatenate(vy), (r, c)), shape=shape),
                "kGA_z": sp.csr_array((np.concatenate(vz), (r, c)), shape=shape)}

    def jacobian(self, x) -> dict:
        """{element property: (n_e, n)} analytic derivatives at x."""
        key = np.asarray(x, float).tobytes()
        if self._jac[0] != key:
            J = dict(self.structure.element_jacobian(self.aircraft, self.state(x)))
            if self._shear is None:     # GA is linear in the thicknesses: ∂GA/∂x is constant
                self._shear = {k: (self.avg @ v).tocsr()
                               for k, v in self._shear_jacobian(x).items()}
            J.update(self._shear)
            self._jac = (key, J)
        return self._jac[1]

    def element_derivatives(self, x) -> dict:
        """{property: (n_e, 12, 12)} ∂K_e/∂p in global axes."""
        sec = self.sections(x)
        out = {}
        for p, _ in STIFFNESS_PROPS:
            v0 = np.asarray(getattr(sec, p), float)
            h = 1e-4 * np.maximum(np.abs(v0), 1e-300)
            Ks = []
            for sgn in (1.0, -1.0):
                kw = {f: getattr(sec, f) for f in BeamSections.__dataclass_fields__}
                kw[p] = v0 + sgn * h
                Ks.append(beam_matrices(self.xa, self.xb, self.geo.v, BeamSections(**kw),
                                        mass=False)[0])
            out[p] = (Ks[0] - Ks[1]) / (2.0 * h)[:, None, None]
        return out

    def stiffness_forms(self, x, U, V) -> np.ndarray:
        return self._forms(self.jacobian(x), self._per_x("dK", self.element_derivatives, x),
                           U, V)

    def _per_x(self, name, make, x):
        """``make(x)`` cached for the last x (the constraints of one design share it)."""
        key = np.asarray(x, float).tobytes()
        store = self.__dict__.setdefault("_store", {})
        if store.get(name, (None,))[0] != key:
            store[name] = (key, make(x))
        return store[name][1]

    def _forms(self, J, dE, U, V) -> np.ndarray:
        """Σ_p J_pᵀ (u_eᵀ ∂E_e/∂p v_e) over the elements for the column pairs of U, V."""
        U, V = np.asarray(U, float), np.asarray(V, float)
        Ue = (self.T @ U)[self.dofs]                    # (n_e, 12, m)
        Ve = (self.T @ V)[self.dofs]
        out = np.zeros((next(iter(J.values())).shape[1], U.shape[1]))
        for p, dK in dE.items():
            b = np.einsum("eim,eij,ejm->em", Ue, dK, Ve)
            out += np.asarray(J[p].T @ b)
        return out

    # ------------------------------------------------------------------ mass
    def mass_forms(self, x, U, V) -> np.ndarray:
        """(n, m): column i is ``∂(U[:, i]ᵀ M_aa(x) V[:, i]) / ∂x`` (the structural mass;
        the lumped rib masses do not depend on x).

        The consistent element mass (:func:`loadsfw.fe.beam.local_mass`) is linear in
        the mass per length, I_p, i_y, i_z and quadratic in the CG offset (the rigid
        offset ``u_cg = u + θ × r`` enters twice), so the central difference of the
        element matrix in one property is exact (to round-off); chained with the
        element-property derivatives :meth:`mass_jacobian`."""
        return self._forms(self.mass_jacobian(x),
                           self._per_x("dM", self.element_mass_derivatives, x), U, V)

    def mass_jacobian(self, x) -> dict:
        """{element mass property: (n_e, n)} at x: mass and I_p from the structural
        model's ``element_jacobian``; the CG offset and the rotary moments i_y, i_z from
        the first and second mass moments of each station (module :func:`_station_mass`),
        averaged over the element's two stations as the model does."""
        key = np.asarray(x, float).tobytes()
        if getattr(self, "_mjac", (None,))[0] != key:
            J = self.jacobian(x)
            st = _station_mass(self, np.asarray(x, float))
            sign = sp.diags_array(np.asarray(self.geo.side_sign, float))
            out = {"mass": J["mass"], "I_p": J["I_p"],
                   "cg_y": (sign @ (self.avg @ st["cg_y"])).tocsr(),
                   "cg_z": (self.avg @ st["cg_z"]).tocsr(),
                   "i_y": (self.avg @ st["i_y"]).tocsr(), "i_z": (self.avg @ st["i_z"]).tocsr()}
            self._mjac = (key, out)
        return self._mjac[1]

    def element_mass_derivatives(self, x) -> dict:
        """{property: (n_e, 12, 12)} ∂M_e/∂p in global axes (central differences, exact
        for the linear and quadratic dependences)."""
        sec = self.sections(x)
        out = {}
        for p in ("mass", "I_p", "i_y", "i_z", "cg_y", "cg_z"):
            col = {"cg_y": 0, "cg_z": 1}.get(p)
            v0 = np.asarray(sec.cg[:, col] if col is not None else getattr(sec, p), float)
            h = 0.1 * np.maximum(np.abs(v0), 1e-3 if col is not None else 1e-300)
            Ms = []
            for sgn in (1.0, -1.0):
                if col is None:
                    kw = {p: v0 + sgn * h}
                else:
                    cg = np.array(sec.cg, float)
                    cg[:, col] = v0 + sgn * h
                    kw = {"cg": cg}
                Ms.append(beam_matrices(self.xa, self.xb, self.geo.v,
                                        dataclasses.replace(sec, **kw))[1])
            out[p] = (Ms[0] - Ms[1]) / (2.0 * h)[:, None, None]
        return out


def _station_mass(stiff: BoxBeamStiffness, x: np.ndarray) -> dict:
    """{cg_y, cg_z, i_y, i_z: (n_st, n)} derivatives of the station mass properties.

    The wall masses per area and the boom masses of a box are linear in its variables,
    so their derivatives are the differences of two thin-walled sections (unit step,
    exact); with m = Σ μ_e ℓ_e + Σ μ_b and the CG c (Megson §15.4, thin walls)::

        ∂c = [Σ ∂μ_e ℓ_e (c_e − c) + Σ ∂μ_b (r_b − c)] / m,
        ∂S = Σ ∂μ_e ℓ_e [(c_e − c)(c_e − c)ᵀ + Δ_eΔ_eᵀ/12] + Σ ∂μ_b (r_b − c)(r_b − c)ᵀ

    (S the second-moment tensor about the CG, i_y = S_zz, i_z = S_yy; the CG shift drops
    out at first order). A fuselage shell's moments are proportional to its one
    thickness t: ∂c = 0, ∂i = i/t."""
    geo, lay = stiff.geo, stiff.geo.layout
    surf = {s.label: s for s in geo.surfaces}
    base, _ = stiff.structure.station_properties(stiff.aircraft, stiff.state(x))
    names = ("cg_y", "cg_z", "i_y", "i_z")
    rows, cols, vals = [], [], {k: [] for k in names}
    for k, (comp, i, sl) in enumerate(lay.slices):
        j = np.arange(sl.start, sl.stop)
        rows.append(np.full(len(j), k))
        cols.append(j)
        if comp == "fuselage":
            t = x[sl.start]
            for n in names:
                vals[n].append(np.array([0.0 if n.startswith("cg") else base[n][k] / t]))
            continue
        v = x[sl] * lay.scale[sl]
        box = surf[comp].boxes[i]
        tw = box.with_variables(v).thin_walled()
        m = base["mass"][k]
        c = np.array([base["cg_y"][k], base["cg_z"][k]]) + geo.sc0[k]
        Sw, Sb = tw.wall_moment_sensitivity(c), tw.boom_moment_sensitivity(c)
        rb = tw.nodes[tw.booms]
        d = np.zeros((len(j), 4))
        for q in range(len(j)):
            e = v.copy()
            e[q] += 1.0
            t1 = box.with_variables(e).thin_walled()
            dmt = t1.mass_t - tw.mass_t
            dmb = t1.boom_rho * t1.boom_area - tw.boom_rho * tw.boom_area
            dc = ((dmt * tw.length) @ (tw.mid - c) + dmb @ (rb - c)) / m
            dS = np.einsum("w,wij->ij", dmt, Sw) + np.einsum("b,bij->ij", dmb, Sb)
            d[q] = dc[0], dc[1], dS[1, 1], dS[0, 0]
        d *= lay.scale[sl][:, None]
        for q, n in enumerate(names):
            vals[n].append(d[:, q])
    r, cc = np.concatenate(rows), np.concatenate(cols)
    shape = (len(lay.slices), len(x))
    return {n: sp.csr_array((np.concatenate(vals[n]), (r, cc)), shape=shape) for n in names}
