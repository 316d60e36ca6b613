"""Aeroelastic sizing constraints of the box-beam sizers: options → constraint objects.

``aeroelastic`` option of ``fully-stressed`` / ``sqp-osqp`` (docs/sizing.md)::

    aeroelastic:
      aileron_effectiveness: {min: 0.5, control: aileron, speed: VD, points: clearance,
                              controls: {}}
      divergence: {margin: 1.15, speed: VD, points: clearance}
      flutter: {margin: 1.15, speed: VD, points: clearance, mass_cases: null,
                n_modes: 30, include_rigid: false, k_values: [...], speed_range: [0.3, 1.6],
                n_speeds: 60, structural_damping: 0.0, tol: 1.0e-6}

The points (Mach of the steady AIC, altitude, V_D EAS) come from the far25 flutter
clearance cases of the iteration (their ``vd_eas`` and ``mach_vd`` parameters: one point
per distinct altitude); without flutter cases (a rigid-estimate iteration of the loop)
from the ``vd_eas`` parameter of the other far25 cases, one point per altitude, with the
ISA Mach of V_D there (the far25 V_D is already M_D-limited, so it is M_D where that
governs); or from an explicit list ``points: [{mach:, altitude:, vd_eas:}]``.
The flutter constraint (:mod:`loadsfw.sizing.aeroelastic_flutter`) is evaluated at the
far25 §25.629 clearance cases themselves (their Mach, altitude and mass case, as the
stability solver analyses them; :func:`flutter_points`), its p-k settings default to the
stability solver's. The structure enters through :class:`BoxBeamStiffness` (K(x), M(x)
and the adjoint bilinear forms ∂(uᵀKv)/∂x, ∂(uᵀMv)/∂x from the analytic section-property
derivatives of the box-beam model).
"""
from __future__ import annotations

import dataclasses
import math
import types
from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp

from loadsfw import atmosphere as atm
from loadsfw.aeroelastic import Coupling
from loadsfw.aeroelastic import controls as ctl
from loadsfw.aeroelastic.static import StaticStructure, reference_of, static_aero
from loadsfw.errors import InputError, MissingCapability
from loadsfw.fe.assembly import element_dofs
from loadsfw.fe.beam import BeamSections, beam_matrices
from loadsfw.fe.mass import rigid_body_modes
from loadsfw.sizing.aeroelastic_flutter import (FlutterAero, FlutterMargin, FlutterSettings,
                                                FlutterStructure)
from loadsfw.sizing.aeroelastic_static import (AeroPoint, ControlEffectiveness,
                                               DivergenceMargin, _RestrainedAeroelastic)

FLUTTER = {"n_modes", "include_rigid", "k_values", "speed_range", "n_speeds",
           "structural_damping", "tol"}
KEYS = {"aileron_effectiveness": {"min", "control", "speed", "points", "controls"},
        "divergence": {"margin", "speed", "points"},
        "flutter": {"margin", "speed", "points", "mass_cases"} | FLUTTER}
STIFFNESS_PROPS = (("EA", "EA"), ("GJ", "GJ"), ("EI_y", "EI_y"), ("EI_z", "EI_z"),
                   ("kGA_y", "GA_y"), ("kGA_z", "GA_z"))
WHERE = "sizing.options.aeroelastic"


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


# ---------------------------------------------------------------------------- options
def parse(options) -> dict:
    """Validated ``aeroelastic`` option (InputError naming the key otherwise)."""
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise InputError(f"{WHERE}: expected a mapping of constraint kinds "
                         f"({', '.join(KEYS)}), got {options!r}")
    out = {}
    for kind, spec in options.items():
        if kind not in KEYS:
            raise InputError(f"{WHERE}.{kind}: unknown aeroelastic constraint; expected one "
                             f"of {sorted(KEYS)}")
        spec = {} if spec is None else spec
        if not isinstance(spec, Mapping):
            raise InputError(f"{WHERE}.{kind}: expected a mapping, got {spec!r}")
        bad = set(spec) - KEYS[kind]
        if bad:
            raise InputError(f"{WHERE}.{kind}: unknown key(s) {sorted(bad)}; expected "
                             f"{sorted(KEYS[kind])}")
        s = dict(spec)
        if kind == "aileron_effectiveness":
            if "min" not in s:
                raise InputError(f"{WHERE}.{kind}.min: required (the smallest allowed "
                                 f"effectiveness at V_D, a number below 1)")
            s["min"] = _number(s["min"], f"{kind}.min")
            if not -1.0 < s["min"] < 1.0:
                raise InputError(f"{WHERE}.{kind}.min: expected a number in (−1, 1), got "
                                 f"{s['min']}")
            s.setdefault("control", "aileron")
            if s["control"] not in ctl.ROLES:
                raise InputError(f"{WHERE}.{kind}.control: expected one of {ctl.ROLES}, got "
                                 f"{s['control']!r}")
            s.setdefault("controls", {})
        else:
            s["margin"] = _number(s.get("margin", 1.15), f"{kind}.margin")
            if s["margin"] <= 0:
                raise InputError(f"{WHERE}.{kind}.margin: expected a positive number, got "
                                 f"{s['margin']}")
        s.setdefault("speed", "VD")
        if s["speed"] != "VD":
            s["speed"] = _number(s["speed"], f"{kind}.speed")
            if s["speed"] <= 0:
                raise InputError(f"{WHERE}.{kind}.speed: expected VD or a positive EAS [m/s]")
        if kind == "flutter":
            _parse_flutter(s)
        s.setdefault("points", "clearance")
        if s["points"] != "clearance":
            pts = s["points"]
            if not isinstance(pts, (list, tuple)) or not pts:
                raise InputError(f"{WHERE}.{kind}.points: expected 'clearance' or a list of "
                                 f"{{mach:, altitude:, vd_eas:}}, got {pts!r}")
            clean = []
            for k, p in enumerate(pts):
                if not isinstance(p, Mapping) or "mach" not in p:
                    raise InputError(f"{WHERE}.{kind}.points[{k}]: expected {{mach:, "
                                     f"altitude:, vd_eas:}}, got {p!r}")
                m = _number(p["mach"], f"{kind}.points[{k}].mach")
                if not 0.0 <= m < 0.98:
                    raise InputError(f"{WHERE}.{kind}.points[{k}].mach: expected 0 ≤ M < 0.98 "
                                     f"(subsonic aerodynamics), got {m}")
                clean.append({"mach": m,
                              "altitude": _number(p.get("altitude", 0.0),
                                                  f"{kind}.points[{k}].altitude"),
                              "vd_eas": None if p.get("vd_eas") is None else
                              _number(p["vd_eas"], f"{kind}.points[{k}].vd_eas")})
                if kind == "flutter":
                    mc = p.get("mass_case")
                    if mc is not None and not isinstance(mc, str):
                        raise InputError(f"{WHERE}.{kind}.points[{k}].mass_case: expected a "
                                         f"mass case name, got {mc!r}")
                    clean[-1]["mass_case"] = mc
            s["points"] = clean
        out[kind] = s
    return out


def _parse_flutter(s: dict) -> None:
    """The p-k settings of the flutter constraint (defaults: the stability solver's),
    into ``s["settings"]``; ``mass_cases`` (None: all)."""
    kind = "flutter"
    d = FlutterSettings()
    n_modes = s.pop("n_modes", d.n_modes)
    n_speeds = s.pop("n_speeds", d.n_speeds)
    for key, v, low in (("n_modes", n_modes, 1), ("n_speeds", n_speeds, 5)):
        if isinstance(v, bool) or not isinstance(v, int) or v < low:
            raise InputError(f"{WHERE}.{kind}.{key}: expected an integer ≥ {low}, got {v!r}")
    rigid = s.pop("include_rigid", d.include_rigid)
    if not isinstance(rigid, bool):
        raise InputError(f"{WHERE}.{kind}.include_rigid: expected true or false, got "
                         f"{rigid!r}")
    ks = s.pop("k_values", d.k_values)
    if not isinstance(ks, (list, tuple)) or len(ks) < 4:
        raise InputError(f"{WHERE}.{kind}.k_values: expected a list of at least 4 reduced "
                         f"frequencies (cubic interpolation), got {ks!r}")
    ks = tuple(_number(k, f"{kind}.k_values[{i}]") for i, k in enumerate(ks))
    if min(ks) < 0 or len(set(ks)) != len(ks):
        raise InputError(f"{WHERE}.{kind}.k_values: expected distinct reduced frequencies "
                         f"≥ 0, got {list(ks)}")
    rng = s.pop("speed_range", d.speed_range)
    if not isinstance(rng, (list, tuple)) or len(rng) != 2:
        raise InputError(f"{WHERE}.{kind}.speed_range: expected [low, high] fractions of the "
                         f"clearance speed, got {rng!r}")
    rng = tuple(_number(v, f"{kind}.speed_range[{i}]") for i, v in enumerate(rng))
    if not 0.0 < rng[0] < rng[1]:
        raise InputError(f"{WHERE}.{kind}.speed_range: expected 0 < low < high, got "
                         f"{list(rng)}")
    g = _number(s.pop("structural_damping", d.structural_damping),
                f"{kind}.structural_damping")
    if g < 0:
        raise InputError(f"{WHERE}.{kind}.structural_damping: expected g ≥ 0, got {g}")
    tol = _number(s.pop("tol", d.tol), f"{kind}.tol")
    if not 0.0 < tol < 1e-2:
        raise InputError(f"{WHERE}.{kind}.tol: expected a convergence tolerance in (0, 0.01), "
                         f"got {tol}")
    mcs = s.get("mass_cases")
    if mcs is not None and (not isinstance(mcs, (list, tuple)) or not mcs
                            or not all(isinstance(m, str) for m in mcs)):
        raise InputError(f"{WHERE}.{kind}.mass_cases: expected a list of mass case names, "
                         f"got {mcs!r}")
    s["mass_cases"] = None if mcs is None else tuple(mcs)
    s["settings"] = FlutterSettings(n_modes, rigid, ks, rng, n_speeds, g, tol)


def flutter_points(spec: dict, cases, mass_cases) -> list[tuple[AeroPoint, str, float | None]]:
    """(point, mass case, sweep reference EAS or None) of the flutter constraint.

    ``clearance``: the far25 §25.629 clearance cases of the iteration (kind flutter) —
    their own Mach, altitude and mass case, V_D their ``vd_eas``, the sweep referred to
    their ``v_clearance_eas``, as the stability solver analyses them (cases at M ≥ 0.98
    are skipped: not analysed there either); without such cases the points of
    :func:`points_of` for every mass case. Explicit points: their ``mass_case`` or every
    mass case. ``mass_cases`` restricts the mass cases."""
    names = list(mass_cases)
    keep = spec["mass_cases"]
    if keep is not None:
        bad = [m for m in keep if m not in names]
        if bad:
            raise InputError(f"{WHERE}.flutter.mass_cases: unknown mass case(s) {bad}; the "
                             f"iteration has {names}")
        names = [m for m in names if m in keep]
    out = []
    if spec["points"] == "clearance":
        for c in cases:
            prm = getattr(c, "parameters", {}) or {}
            if getattr(c, "kind", None) != "flutter" or "vd_eas" not in prm \
                    or c.mass_case not in names or not c.mach < 0.98:
                continue
            vd = float(prm["vd_eas"]) if spec["speed"] == "VD" else spec["speed"]
            ref = prm.get("v_clearance_eas")
            out.append((AeroPoint(c.name, float(c.mach), float(c.altitude), vd), c.mass_case,
                        None if ref is None or spec["speed"] != "VD" else float(ref)))
        if out or any(getattr(c, "kind", None) == "flutter" for c in cases):
            return out
        pts = [(p, None) for p in points_of(spec, cases, "flutter")]
    else:
        pts = list(zip(points_of(spec, cases, "flutter"),
                       [p.get("mass_case") for p in spec["points"]]))
    for p, mc in pts:
        if mc is not None and mc not in mass_cases:
            raise InputError(f"{WHERE}.flutter.points: unknown mass case {mc!r}; the "
                             f"iteration has {list(mass_cases)}")
        for m in ([mc] if mc is not None else names):
            out.append((dataclasses.replace(p, label=f"{m}/{p.label}"), m, None))
    return out


def _number(v, key) -> float:
    try:
        out = float(v)
    except (TypeError, ValueError):
        raise InputError(f"{WHERE}.{key}: expected a number, got {v!r}") from None
    if not math.isfinite(out):
        raise InputError(f"{WHERE}.{key}: expected a finite number, got {v!r}")
    return out


def points_of(spec: dict, cases, kind: str) -> list[AeroPoint]:
    """The flight points of one constraint (module docstring)."""
    if spec["points"] != "clearance":
        pts = []
        for p in spec["points"]:
            v = spec["speed"] if spec["speed"] != "VD" else p["vd_eas"]
            if v is None:
                raise InputError(f"{WHERE}.{kind}.points: a point needs vd_eas when speed "
                                 f"is VD")
            pts.append(AeroPoint(f"M{p['mach']:.3f}/h{p['altitude']:.0f}", p["mach"],
                                 p["altitude"], float(v)))
        return pts
    seen = {}
    for c in cases:
        prm = getattr(c, "parameters", {}) or {}
        if getattr(c, "kind", None) != "flutter" or "vd_eas" not in prm or "mach_vd" not in prm:
            continue
        h = float(prm.get("reference_altitude", c.altitude))
        seen.setdefault(round(h, 3), (float(prm["mach_vd"]), h, float(prm["vd_eas"])))
    if not seen:       # no flutter case (e.g. a rigid-estimate iteration): V_D of the others
        for c in cases:
            prm = getattr(c, "parameters", {}) or {}
            if "vd_eas" not in prm:
                continue
            h, vd = float(c.altitude), float(prm["vd_eas"])
            tas = vd * math.sqrt(atm.RHO0 / float(atm.density(h)))
            seen.setdefault(round(h, 3), (tas / float(atm.speed_of_sound(h)), h, vd))
    if not seen:
        raise InputError(f"{WHERE}.{kind}.points: 'clearance' needs far25 load cases with "
                         f"the design dive speed (parameter vd_eas; the flutter clearance "
                         f"cases also give mach_vd) among the cases of the iteration; none "
                         f"given — list the points explicitly")
    pts = []
    for m, h, vd in seen.values():
        v = vd if spec["speed"] == "VD" else spec["speed"]
        pts.append(AeroPoint(f"h{h:.0f}", m, h, float(v)))
    return pts


class AeroelasticBuilder:
    """Builds the constraint objects of a sizer call (static aero per Mach cached)."""

    def __init__(self) -> None:
        self._aero = {}

    def constraints(self, task, spec: dict, stiffness=None) -> list:
        if not spec:
            return []
        if task.aero_model is None or task.grid is None:
            raise InputError(f"{WHERE}: the aeroelastic constraints need the aero model and "
                             f"its grid in the sizing input (run through `loadsfw run`)")
        stiff = stiffness or BoxBeamStiffness(task.structure, task.aircraft, task.sizing)
        fe = task.fe
        mc = next(iter(task.mass_cases.values()), None) if task.mass_cases else None
        cg = np.asarray(mc.cg, float) if mc is not None else np.zeros(3)
        st = StaticStructure.free_aircraft(fe, fe.M_aa, cg)
        xyz = np.asarray(fe.lra.xyz)
        out = []
        systems = {}
        for kind, s in spec.items():
            if kind == "flutter":
                out += self._flutter(task, s, stiff)
                continue
            for pt in points_of(s, task.cases, kind):
                key = round(pt.mach, 6)
                if key not in systems:
                    aero = self._static(task, pt.mach)
                    D = rigid_body_modes(xyz, aero.reference.point)
                    systems[key] = _RestrainedAeroelastic(stiff, aero, st.support, D)
                sysm = systems[key]
                if kind == "aileron_effectiveness":
                    roles = ctl.allocation(sysm.aero.grid, s["controls"], pt.eas)
                    if s["control"] not in roles:
                        raise InputError(f"{WHERE}.{kind}.control: the aero grid has no "
                                         f"{s['control']!r} role (roles: {sorted(roles)})")
                    names, Q_ax, _ = sysm.aero.columns(pt.eas, roles)
                    col = Q_ax[:, names.index(s["control"])]
                    out.append(ControlEffectiveness(f"{kind}/{pt.label}", pt, s["control"],
                                                    s["min"], sysm, np.asarray(col)))
                else:
                    out.append(DivergenceMargin(f"{kind}/{pt.label}", pt, s["margin"], sysm))
        return out

    def _flutter(self, task, s: dict, stiff) -> list:
        """One :class:`FlutterMargin` per flight point and mass case (:func:`flutter_points`),
        the modes shared per mass case, the AIC table per Mach."""
        if not callable(getattr(stiff, "mass_forms", None)):
            raise MissingCapability(f"{WHERE}.flutter: the structural model "
                                    f"{type(task.structure).__name__} (stiffness model "
                                    f"{type(stiff).__name__}) gives no mass-matrix "
                                    f"derivatives (mass_forms) for the flutter-speed "
                                    f"sensitivities")
        if not task.mass_cases:
            raise InputError(f"{WHERE}.flutter: the flutter constraint needs the mass cases "
                             f"of the iteration in the sizing input")
        o = s["settings"]
        structures, out = {}, []
        for pt, mc, ref in flutter_points(s, task.cases, task.mass_cases):
            if mc not in structures:
                M_ns = sp.csr_array(task.mass_cases[mc].M_aa) - sp.csr_array(task.fe.M_aa)
                structures[mc] = FlutterStructure(stiff, M_ns, o, mc)
            out.append(FlutterMargin(f"flutter/{pt.label}", pt, s["margin"], structures[mc],
                                     self._unsteady(task, pt.mach, o.k_values), ref))
        return out

    def _unsteady(self, task, mach, ks) -> FlutterAero:
        key = ("dlm", id(task.grid), round(mach, 6), tuple(ks))
        if key not in self._aero:
            grid = task.grid
            q_jj = task.aero_model.aic(grid, mach, list(ks))
            T = task.aero_model.spline(grid, task.fe)
            c_ref = float(getattr(task.aero_model.options, "reference_chord", 1.0))
            self._aero = {k: v for k, v in self._aero.items()
                          if k[0] != "dlm" or k[1] == key[1]}
            self._aero[key] = FlutterAero(Coupling.of(grid, T), q_jj, ks, c_ref, mach)
        return self._aero[key]

    def _static(self, task, mach):
        key = (id(task.grid), round(mach, 6))
        if key not in self._aero:
            grid = task.grid
            q_jj = task.aero_model.aic(grid, mach, [0.0])[0].real
            T = task.aero_model.spline(grid, task.fe)
            ref = reference_of(types.SimpleNamespace(aero_grid=grid, aircraft=task.aircraft))
            self._aero = {k: v for k, v in self._aero.items()
                          if k[0] == key[0] or (k[0] == "dlm" and k[1] == key[0])}
            self._aero[key] = static_aero(grid, q_jj, T, ref, mach)
        return self._aero[key]
