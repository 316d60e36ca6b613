"""Stability checks as Solvers: ``flutter`` (with divergence and aileron reversal), and
``divergence`` and ``control-effectiveness`` on their own.

A far25 flutter case (§25.629(b)) gives a Mach, an altitude and the clearance speed
``v_clearance_eas`` (1.15 V_D). For its mass case the solver computes

* **flutter**: the p-k method (:mod:`loadsfw.aeroelastic.flutter`) on the elastic modes of
  the free-free aircraft (rigid-body modes optional), the DLM generalised forces at the
  case's Mach on a k table, a TAS sweep at the case's density (a constant-altitude or
  constant-Mach point of the clearance envelope; the aerodynamics at the case's Mach);
  the first g = 0 crossing, its EAS, and the §25.629 margin against the clearance speed;
* **divergence** of the restrained aircraft (structure held at the trim support):
  smallest positive q̄ with (K_ll − q̄ Q_ll) x = 0 at the case's Mach, and its EAS;
* **aileron reversal**: q̄ where the restrained rolling-moment derivative of the aileron
  role vanishes (below divergence), its EAS, and the effectiveness at the clearance speed.

The responses carry no loads (no rows of P_a): the outputs are stored per case and the
sizing reads them as constraints.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from loadsfw import atmosphere as atm
from loadsfw.aeroelastic import Coupling
from loadsfw.aeroelastic import controls as ctl
from loadsfw.aeroelastic.derivatives import effectiveness, reversal
from loadsfw.aeroelastic.flutter import first_flutter, pk_solve
from loadsfw.aeroelastic.modal import flutter_basis, generalized_aero_forces
from loadsfw.aeroelastic.static import (StaticStructure, reference_of, restrained_divergence,
                                         static_aero)
from loadsfw.contracts import AeroelasticSystem, Response, Solver
from loadsfw.errors import SolutionError


MAX_MACH = 0.98
"""Clearance points at or above this Mach (1.15 V_D at constant altitude can reach M 1)
are reported as not analysed: the DLM is subsonic."""


@dataclasses.dataclass(frozen=True)
class Options:
    """Options of the stability solvers."""

    n_modes: int = dataclasses.field(default=30, metadata={
        "min": 1, "doc": "elastic modes in the flutter basis"})
    include_rigid: bool = dataclasses.field(default=False, metadata={
        "doc": "add the six rigid-body modes (body-freedom flutter)"})
    k_values: tuple[float, ...] = dataclasses.field(
        default=(0.001, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2), metadata={
            "doc": "reduced frequencies of the DLM table (k = ω c_ref/2V, c_ref of the aero "
                   "model)"})
    speed_range: tuple[float, float] = dataclasses.field(default=(0.3, 1.6), metadata={
        "doc": "TAS sweep as fractions of the clearance speed"})
    n_speeds: int = dataclasses.field(default=60, metadata={"min": 5})
    structural_damping: float = dataclasses.field(default=0.0, metadata={
        "min": 0.0, "doc": "structural damping g of every mode"})
    matched_point: bool = dataclasses.field(default=False, metadata={
        "doc": "also iterate the flutter point to Mach–altitude–speed consistency (constant "
               "altitude: the Mach of the aerodynamics; constant Mach: the altitude); one "
               "DLM table per iteration"})
    divergence: bool = True
    reversal: bool = True
    reversal_control: str = "aileron"
    controls: dict = dataclasses.field(default_factory=dict, metadata={
        "doc": "control roles as in the trim solver's options"})


class _Stability(Solver):
    Options = Options
    process_local = {"_cache": dict}     # modes, AICs, divergence and reversal per kind

    def _cached(self, key, make, keep: int = 2):
        """A small per-process cache per kind of entry (``key[0]``), the oldest dropped
        beyond ``keep`` entries of that kind."""
        store = self._cache.setdefault(key[0], {})
        if key not in store:
            while len(store) >= keep:
                store.pop(next(iter(store)))
            store[key] = make()
        return store[key]

    # ----------------------------------------------------------------- pieces
    def _static(self, system):
        def make():
            grid = system.aero_grid
            q_jj = system.aero_model.aic(grid, system.mach, [0.0])[0].real
            T = system.aero_model.spline(grid, system.fe)
            return static_aero(grid, q_jj, T, reference_of(system), system.mach)
        return self._cached(("static", id(system.aero_grid), round(system.mach, 6)), make)

    def _structure(self, system):
        return StaticStructure.free_aircraft(system.fe, system.mass_case.M_aa,
                                             np.asarray(system.mass_case.cg, float))

    def _modes(self, system) -> tuple[np.ndarray, np.ndarray]:
        """(Φ, ω²) of the flutter basis of a mass case: the elastic free-free modes (and
        the rigid-body ones with ``include_rigid``), cached per structure and mass case."""
        o, fe, mc = self.options, system.fe, system.mass_case

        def make():
            return flutter_basis(fe.K_aa, mc.M_aa, fe.spc_a, o.n_modes, o.include_rigid)[:2]
        return self._cached(("modes", id(fe), mc.name), make, keep=4)

    def divergence(self, system) -> tuple[float, float]:
        """(q̄_D Pa, EAS m/s) of the restrained aircraft (no inertia: one per structure
        and Mach, whatever the mass case)."""
        key = ("divergence", id(system.fe), id(system.aero_grid), round(system.mach, 6))
        return self._cached(key, lambda: self._divergence(system), keep=8)

    def _divergence(self, system) -> tuple[float, float]:
        aero, st = self._static(system), self._structure(system)
        l = np.setdiff1d(np.arange(st.K_aa.shape[0]),
                         np.concatenate([st.support, st.constrained]))
        q = restrained_divergence(st.K_aa, aero.Q_aa, l)
        return q, (math.sqrt(2 * q / atm.RHO0) if math.isfinite(q) else math.inf)

    def reversal(self, system, q_max: float, tas: float) -> dict:
        """Reversal q̄ and EAS (restrained: per structure and Mach) and the effectiveness
        at the clearance speed."""
        key = ("reversal", id(system.fe), id(system.aero_grid), round(system.mach, 6),
               round(q_max, 3), round(tas, 6))
        return self._cached(key, lambda: self._reversal(system, q_max, tas), keep=8)

    def _reversal(self, system, q_max: float, tas: float) -> dict:
        aero, st = self._static(system), self._structure(system)
        eas = tas * math.sqrt(float(atm.density(system.altitude)) / atm.RHO0)
        roles = ctl.allocation(aero.grid, self.options.controls, eas)
        c = self.options.reversal_control
        if c not in roles:
            raise SolutionError(f"control effectiveness: the model has no {c!r} role "
                                f"(roles: {sorted(roles)})")
        xyz = np.asarray(system.fe.lra.xyz)
        q_r = reversal(st, aero, xyz, tas, roles, c, q_max)
        q_c = 0.5 * float(atm.density(system.altitude)) * tas ** 2
        e = effectiveness(st, aero, xyz, q_c, tas, roles, c)
        return {"reversal_q": q_r,
                "reversal_eas": math.sqrt(2 * q_r / atm.RHO0) if math.isfinite(q_r) else math.inf,
                f"{c}_effectiveness": e["effectiveness_restrained"],
                f"{c}_effectiveness_unrestrained": e["effectiveness_unrestrained"]}

    def flutter(self, system, v_clear_tas: float, curves_out: dict | None = None) -> dict:
        """p-k flutter up to ``speed_range`` × the clearance speed; the V-g/V-f curves
        (EAS, TAS, g, Hz; g NaN for non-oscillatory roots) into ``curves_out``."""
        o = self.options
        fe, mc = system.fe, system.mass_case
        phi, w2 = self._modes(system)
        c_ref = float(getattr(system.aero_model.options, "reference_chord", 1.0))
        ks = tuple(float(k) for k in o.k_values)

        def make_aic():
            return system.aero_model.aic(system.aero_grid, system.mach, list(ks))
        q_jj = self._cached(("aic", id(system.aero_grid), round(system.mach, 6)), make_aic,
                            keep=1)
        T = self._cached(("spline", id(system.aero_grid), id(fe)),
                         lambda: system.aero_model.spline(system.aero_grid, fe), keep=4)
        Q = generalized_aero_forces(Coupling.of(system.aero_grid, T), q_jj, ks, c_ref, phi)
        M_hh = phi.T @ (mc.M_aa @ phi)
        K_hh = phi.T @ (fe.K_aa @ phi)
        rho = float(atm.density(system.altitude))
        v = np.linspace(o.speed_range[0] * v_clear_tas, o.speed_range[1] * v_clear_tas,
                        o.n_speeds)
        g = np.full(phi.shape[1], o.structural_damping) if o.structural_damping else None
        curves = pk_solve(M_hh, K_hh, np.array(ks), Q, c_ref, v, np.full(len(v), rho),
                          g_struct=g, mach=system.mach)
        pt = first_flutter(curves)
        s = math.sqrt(rho / atm.RHO0)
        if curves_out is not None:
            curves_out.update({"vg/velocity": curves.velocity * s,
                               "vg/velocity_tas": curves.velocity,
                               "vg/damping": curves.damping, "vg/frequency": curves.frequency})
        out = {"flutter_modes": int(phi.shape[1]),
               "first_mode_hz": float(math.sqrt(max(w2[0], 0.0)) / (2 * math.pi))}
        if pt is None:
            out.update(flutter_tas=math.inf, flutter_eas=math.inf, flutter_hz=0.0,
                       flutter_found=False)
        else:
            out.update(flutter_tas=float(pt.velocity), flutter_eas=float(pt.velocity * s),
                       flutter_hz=float(pt.frequency), flutter_mode=int(pt.mode),
                       flutter_found=True)
        return out

    def matched(self, system, case, v_clear_tas: float) -> dict:
        """The matched flutter point of a clearance case (ISA)."""
        from loadsfw.aeroelastic.flutter import matched_point
        o = self.options
        fe, mc = system.fe, system.mass_case
        phi, _ = self._modes(system)
        c_ref = float(getattr(system.aero_model.options, "reference_chord", 1.0))
        ks = tuple(float(k) for k in o.k_values)
        T = self._cached(("spline", id(system.aero_grid), id(fe)),
                         lambda: system.aero_model.spline(system.aero_grid, fe), keep=4)
        coupling = Coupling.of(system.aero_grid, T)
        M_hh, K_hh = phi.T @ (mc.M_aa @ phi), phi.T @ (fe.K_aa @ phi)
        v = np.linspace(o.speed_range[0] * v_clear_tas, o.speed_range[1] * v_clear_tas,
                        o.n_speeds)

        def solve_at_mach(m: float, rho: float):
            q_jj = self._cached(("aic", id(system.aero_grid), round(m, 6)),
                                lambda: system.aero_model.aic(system.aero_grid, m, list(ks)),
                                keep=1)
            Q = generalized_aero_forces(coupling, q_jj, ks, c_ref, phi)
            return pk_solve(M_hh, K_hh, np.array(ks), Q, c_ref, v, np.full(len(v), rho),
                            mach=m)
        try:
            if case.parameters.get("variant") == "constant-mach":
                mp = matched_point(solve_at_mach, mach=float(system.mach),
                                   start=float(system.altitude), tol=1e-3)
            else:
                mp = matched_point(solve_at_mach, altitude=float(system.altitude),
                                   start=float(system.mach), tol=1e-3)
        except SolutionError as exc:
            return {"matched_found": False, "matched_note": str(exc)[:200]}
        s = math.sqrt(mp.density / atm.RHO0)
        return {"matched_found": True, "matched_mach": mp.mach,
                "matched_altitude": mp.altitude, "matched_flutter_eas": mp.point.velocity * s,
                "matched_flutter_hz": mp.point.frequency}

    def _response(self, system, case, outputs, arrays=None) -> Response:
        """No loads; an infinite speed (no flutter, divergence or reversal in the range) is
        stored as None ("no value"), the ``*_found`` flags say which."""
        clean = {}
        for k, v in outputs.items():
            if isinstance(v, float) and not math.isfinite(v):
                clean[k] = None
                clean.setdefault(k.split("_")[0] + "_found", False)
            else:
                clean[k] = v
        return Response(case.name, np.zeros((0, system.fe.n_a)), outputs=clean,
                        arrays=dict(arrays or {}))


def _clearance(case) -> tuple[float, float]:
    """(clearance EAS, TAS) of a stability case: ``v_clearance_eas`` or the case's EAS."""
    eas = float(case.parameters.get("v_clearance_eas", case.eas))
    if eas <= 0:
        raise SolutionError(f"{case.name}: a stability case needs a clearance speed "
                            f"(v_clearance_eas or eas > 0)")
    tas = eas * math.sqrt(atm.RHO0 / float(atm.density(case.altitude)))
    return eas, tas


class Flutter(_Stability):
    """p-k flutter with divergence and aileron reversal, per clearance point (§25.629)."""

    name = "flutter"
    kind = "flutter"

    def solve(self, system: AeroelasticSystem, cases) -> list[Response]:
        out = []
        for c in cases:
            eas, tas = _clearance(c)
            if not system.mach < MAX_MACH:
                out.append(self._response(system, c, {
                    "v_clearance_eas": eas, "analysed": False,
                    "reason": f"Mach {system.mach:.3f} of the clearance point is beyond the "
                              f"subsonic aerodynamics (M < {MAX_MACH}): not analysed"}))
                continue
            o = {"v_clearance_eas": eas, "analysed": True}
            curves: dict = {}
            o.update(self.flutter(system, tas, curves))
            o["flutter_margin_ok"] = bool(o["flutter_eas"] >= eas)
            if self.options.matched_point:
                o.update(self.matched(system, c, tas))
            if self.options.divergence:
                q_d, eas_d = self.divergence(system)
                o.update(divergence_q=q_d, divergence_eas=eas_d,
                         divergence_margin_ok=bool(eas_d >= eas))
            if self.options.reversal:
                q_clear = 0.5 * atm.RHO0 * eas ** 2
                q_max = min(0.98 * o.get("divergence_q", math.inf), 4.0 * q_clear)
                o.update(self.reversal(system, q_max, tas))
                o["reversal_margin_ok"] = bool(o["reversal_eas"] >= eas)
            out.append(self._response(system, c, o, curves))
        return out


class Divergence(_Stability):
    """Static divergence of the restrained aircraft at the case's Mach."""

    name = "divergence"
    kind = "divergence"

    def solve(self, system, cases):
        q_d, eas_d = self.divergence(system)
        return [self._response(system, c, {"divergence_q": q_d, "divergence_eas": eas_d})
                for c in cases]


class ControlEffectiveness(_Stability):
    """Effectiveness of a control role and its reversal speed at the case's Mach."""

    name = "control-effectiveness"
    kind = "control-effectiveness"

    def solve(self, system, cases):
        out = []
        for c in cases:
            eas, tas = _clearance(c)
            q_d, _ = self.divergence(system)
            q_max = min(0.98 * q_d, 4.0 * 0.5 * atm.RHO0 * eas ** 2)
            out.append(self._response(system, c, self.reversal(system, q_max, tas)))
        return out
