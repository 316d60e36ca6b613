"""The ``fully-stressed`` and ``sqp-osqp`` Sizers of the box-beam model.

Both receive the critical cut loads (limit) of the selection, apply the ultimate factor
(1.5, §25.303), build the constraint set of every lifting-surface station
(:mod:`loadsfw.plugins.sizing.boxbeam`, :mod:`loadsfw.sizing.constraints`) and of every
fuselage station (shell strength and curved-panel buckling with the §25.365 pressure
cases, :mod:`loadsfw.sizing.fuselage`; option ``fuselage``) and return the
new sizing with every constraint value (``value`` the ratio, ``limit`` 1) and the
active set. Aeroelastic constraints come from the ``aeroelastic`` option
(:mod:`loadsfw.plugins.sizing.aeroelastic`: aileron effectiveness, divergence, flutter
speed) or are
added with :meth:`add_constraint` (any :class:`loadsfw.sizing.AeroelasticConstraint`);
the SQP honours them, the fully-stressed update reports them (they own no variable).
The sizing problem comes from ``structure.sizing_problem(task, options)`` when the
structural model has one (docs/sizing.md, "Sizing problems of other structural models"),
else from the box-beam adapter.
"""
from __future__ import annotations

import dataclasses
import time
from typing import Any, ClassVar

import numpy as np
import scipy.sparse as sp

from loadsfw.contracts import Constraint, Sizer, SizingResult
from loadsfw.errors import InputError
from loadsfw.sizing import KINDS, SQPOptions, fully_stressed, sqp
from loadsfw.sizing.proportions import StiffeningRatio, pairs_by_name

from .aeroelastic import AeroelasticBuilder, parse
from .boxbeam import box_beam_problem, fuselage_parameters


#: kinds a structural model may offer beyond :data:`KINDS` (the box-beam sizer ignores them)
OPT_IN_KINDS = ("rib_crushing",)


def sizing_problem(task, options):
    """The structural model's own sizing problem (``structure.sizing_problem(task,
    options)``) when it offers one, else the box-beam adapter's: (problem, free,
    component mass vectors) — the interface in docs/sizing.md."""
    make = getattr(task.structure, "sizing_problem", None)
    if make is not None:
        return make(task, options)
    return box_beam_problem(task, options)


def _doc(text, **kw):
    return dataclasses.field(metadata={"doc": text, **kw.pop("meta", {})}, **kw)


@dataclasses.dataclass(frozen=True)
class CommonOptions:
    """Options shared by both sizers (SI units)."""

    ultimate_factor: float = _doc("ultimate / limit load factor (§25.303)", default=1.5,
                                  meta={"min": 1.0})
    constraints: tuple[str, ...] = _doc(
        "constraint kinds: strength, skin_buckling, panel_buckling, web_buckling; "
        "rib_crushing (shell-wingbox only, opt-in: docs/shell_wingbox.md)",
        default=KINDS)
    allowable_tension: float = _doc("tension allowable where the CPACS material has none [Pa]",
                                    default=420e6)
    allowable_compression: float = _doc("compression allowable where the CPACS material has "
                                        "none [Pa]", default=380e6)
    allowable_factor: float = _doc("factor on all material allowables (knock-downs)",
                                   default=1.0, meta={"min": 0.0})
    rib_pitch: float = _doc("rib pitch where the surface has no CPACS ribs [m]", default=0.6)
    web_stiffener_pitch: float = _doc("spar-web stiffener pitch [m] (0: the rib pitch)",
                                      default=0.0)
    k_c: float = _doc("compression buckling coefficient of the skin plates (SS: 4)",
                      default=4.0)
    farrar_efficiency: float = _doc("Farrar efficiency F of the stiffened panels (Z: 0.81)",
                                    default=0.81)
    points_per_wall: int = _doc("stress evaluation points along each wall", default=5,
                                meta={"min": 2})
    exponent_buckling: float = _doc("resizing exponent of plate/web buckling ratios "
                                    "(g ∝ t⁻³: 1/3)", default=1.0 / 3.0)
    active_tol: float = _doc("a constraint is active when g ≥ 1 − active_tol", default=1e-3)
    aeroelastic: dict[str, Any] = _doc(
        "aeroelastic constraints: {aileron_effectiveness: {min, control, speed, points, "
        "controls}, divergence: {margin, speed, points}, flutter: {margin, speed, points, "
        "mass_cases, n_modes, ...}} (docs/sizing.md)",
        default_factory=dict)
    stringer_skin_ratio: float = _doc(
        "lower bound of the stiffening ratio A/(b t) of every cover panel (stringer area "
        "A, pitch b, skin t), a design rule owned by the stringer area; 0: off "
        "(loadsfw/sizing/proportions.py)", default=0.5, meta={"min": 0.0})
    fuselage: bool = _doc("size the fuselage shell thickness (strength, curved-panel "
                          "buckling, §25.365 pressure; docs/sizing.md)", default=True)
    fuselage_pressure: float = _doc("maximum cabin pressure differential (relief valve, "
                                    "limit) [Pa]; 59.3 kPa = 8.6 psi", default=59.3e3,
                                    meta={"min": 0.0})
    fuselage_pressure_factor: float = _doc("§25.365(d) factor of the pressure-alone case "
                                           "(1.33 to 45 000 ft, 1.67 above)", default=1.33,
                                           meta={"min": 1.0})
    fuselage_pressurised: tuple[float, ...] = _doc(
        "pressurised part of the fuselage: (start, end) as fractions of its length "
        "(radome ahead, tail cone behind the aft pressure bulkhead)", default=(0.05, 0.8))
    fuselage_frame_pitch: float = _doc("frame pitch of the fuselage skin panels [m]",
                                       default=0.53, meta={"gt": 0.0})
    fuselage_stringer_pitch: float = _doc("stringer pitch of the fuselage skin panels [m]",
                                          default=0.2, meta={"gt": 0.0})
    fuselage_stringer_ratio: float = _doc("stringer area / (pitch × skin thickness): the "
                                          "equivalent shell is t_skin (1 + ratio)",
                                          default=0.5, meta={"min": 0.0})
    fuselage_curvature_compression: float = _doc(
        "C_c of the curved-panel compression buckling term C_c E t/r", default=0.3,
        meta={"min": 0.0})
    fuselage_curvature_shear: float = _doc(
        "C_s of the curved-panel shear buckling term C_s E t/r", default=0.1,
        meta={"min": 0.0})

    def __post_init__(self) -> None:
        bad = [k for k in self.constraints if k not in KINDS + OPT_IN_KINDS]
        if bad:
            raise InputError(f"unknown constraint kind(s) {bad}: expected some of "
                             f"{list(KINDS + OPT_IN_KINDS)}",
                             place="sizing.options.constraints")
        parse(self.aeroelastic)   # bad aeroelastic options fail at config validation
        pr = tuple(self.fuselage_pressurised)
        if len(pr) != 2 or not all(np.isfinite(pr)) or not 0.0 <= pr[0] <= pr[1] <= 1.0:
            raise InputError(f"fuselage_pressurised must be (start, end) with 0 ≤ start ≤ "
                             f"end ≤ 1 (fractions of the fuselage length), got {pr!r}",
                             place="sizing.options.fuselage_pressurised")
        fuselage_parameters(self)     # bad fuselage values fail here, naming the key


@dataclasses.dataclass(frozen=True)
class FullyStressedOptions(CommonOptions):
    """Options of ``fully-stressed``."""

    inner_iterations: int = _doc("resizing passes per call (same loads)", default=5,
                                 meta={"min": 1})
    exponent_strength: float = _doc("resizing exponent 1/α of the stress ratios",
                                    default=1.0)
    max_change: float = _doc("largest factor a variable may change by in one pass",
                             default=2.0, meta={"min": 1.0})
    tol: float = _doc("stop the passes when no variable changes by more than this (relative)",
                      default=1e-3)
    reanalyses: int = _doc("re-analyses of the structure within one call, for sizing "
                           "problems that hold one analysis' internal loads (shell "
                           "wing box; Anderson-accelerated, loadsfw/sizing/fsd.py); "
                           "0: none", default=40, meta={"min": 0})
    reanalysis_tol: float = _doc("stop re-analysing when the structural mass changes by "
                                 "less than this (relative) between two analyses",
                                 default=1e-4, meta={"gt": 0.0})


@dataclasses.dataclass(frozen=True)
class SqpOptions(CommonOptions):
    """Options of ``sqp-osqp``."""

    max_iterations: int = _doc("SQP iterations per call", default=30, meta={"min": 1})
    move_limit: float = _doc("move limit per iteration, fraction of the variable",
                             default=0.3, meta={"min": 0.0})
    hessian: str = _doc("Lagrangian Hessian: diagonal (curvature of the active ratios), "
                        "gauss-newton (its full sparse form) or bfgs (damped, dense)",
                        default="diagonal")
    active_threshold: float = _doc("constraints with g above this enter the QP", default=0.5)
    kkt_tol: float = _doc("stationarity tolerance (relative to ‖∇mass‖∞)", default=1e-5)
    ks_threshold: int = _doc("more constraints than this: one KS aggregate per station",
                             default=20000)
    ks_rho: float = _doc("KS aggregation parameter ρ", default=50.0)
    fully_stressed_start: bool = _doc("start from one fully-stressed pass", default=True)
    per_point: bool = _doc("one QP constraint per wall evaluation point (smoother "
                           "linearisation than the maximum over the points)", default=True)
    osqp_eps: float = _doc("OSQP absolute and relative tolerance", default=1e-7)
    accept_violation: float = _doc("a step whose largest violation max(g − 1) stays below "
                                   "this is accepted without the merit test", default=1e-3)


class _BoxSizer(Sizer):
    aeroelastic: list

    def __init__(self, options=None) -> None:
        super().__init__(options)
        self.aeroelastic = []
        self._spec = parse(self.options.aeroelastic)      # bad options fail here, early
        self._builder = AeroelasticBuilder()

    def _configured(self, task) -> list:
        """The configured aeroelastic constraints of this call (and the added ones)."""
        return self._builder.constraints(task, self._spec, getattr(task.structure,
                                         "stiffness_model", lambda t: None)(task)) \
            + list(self.aeroelastic)

    def _setup(self, task):
        """(options, problem, free variables, component masses, aeroelastic
        constraints, sizing state) of one call."""
        prob, free, comp = sizing_problem(task, self.options)
        ratio = self.options.stringer_skin_ratio
        pitches = getattr(task.structure, "stringer_pitches", None)
        # a structural model without stringers (no stringer_pitches) has no covers to
        # proportion: the rule does not apply to it (the result's info says so)
        self._ratio_note = ("" if ratio <= 0 or pitches is not None else
                            f"stringer_skin_ratio not applied: the structural model "
                            f"{getattr(task.structure, 'name', type(task.structure).__name__)!r}"
                            " has no stringer_pitches")
        if ratio > 0 and pitches is not None:
            names = task.sizing.names
            blk = StiffeningRatio(*pairs_by_name(names, pitches(task.aircraft)), ratio,
                                  names, len(names))
            if len(blk.index):
                prob.blocks = [b for b in prob.blocks if not isinstance(b, StiffeningRatio)]
                prob.blocks.append(blk)
                free[blk.index] |= (task.sizing.upper > task.sizing.lower)[blk.index]
        return self.options, prob, free, comp, self._configured(task), task.sizing

    def add_constraint(self, constraint) -> None:
        """Add an :class:`~loadsfw.sizing.AeroelasticConstraint` (value ≤ limit)."""
        self.aeroelastic.append(constraint)

    def _aero(self, x, cons=None):
        cons = self.aeroelastic if cons is None else cons
        if not cons:
            return np.zeros(0), sp.csr_array((0, len(x)))
        g = np.array([c.value(x) / c.limit for c in cons])
        G = np.array([c.gradient(x) / c.limit for c in cons])
        return g, sp.csr_array(G)

    def _result(self, task, prob, comp, x, cs, lam, info, aero=None) -> SizingResult:
        aero = self.aeroelastic if aero is None else aero
        o = self.options
        act = cs.g >= 1.0 - o.active_tol
        if lam is not None:
            act |= lam[:len(cs.g)] > 1e-9 * max(np.abs(prob.c).max(), 1e-300)
        info = dict(info)
        cons = [Constraint(f"{k}/{s}/{p}", k, float(v), 1.0, bool(a), cname or None)
                for s, k, p, v, a, cname in zip(cs.station, cs.kind, cs.part, cs.g, act, cs.case)]
        ga = np.array([c.value(x) / c.limit for c in aero])
        lam_a = lam[len(cs.g):] if lam is not None and len(lam) > len(cs.g) \
            else np.zeros(len(aero))
        lam_tol = 1e-9 * max(np.abs(prob.c).max(), 1e-300)
        for c, v, la_ in zip(aero, ga, lam_a):
            cons.append(Constraint(c.name, c.kind, float(v * c.limit), float(c.limit),
                                   bool(v >= 1.0 - o.active_tol or la_ > lam_tol), None))
            if hasattr(c, "effectiveness"):
                info[f"{c.name}/eta"] = float(c.effectiveness(x)[0])
            if hasattr(c, "speed"):
                info[f"{c.name}/eas"] = float(c.speed(x))
        new = task.sizing.with_values(x)
        masses = {k: float(v[0] @ x + v[1]) for k, v in comp.items()}
        if getattr(self, "_ratio_note", ""):
            info["stiffening_ratio"] = self._ratio_note
        info.update({"structural_mass": prob.mass(x), "n_constraints": len(cons),
                     "n_active": int(sum(c.active for c in cons)),
                     "max_ratio": float(np.max(cs.g, initial=0.0)),
                     "active_set": ";".join(c.name for c in cons if c.active),
                     "n_stations": len(prob.stations),
                     "n_fuselage_stations": sum(len(getattr(b, "stations", ()))
                                                for b in getattr(prob, "blocks", ()))})
        for k, m in masses.items():
            info[f"mass_{k}"] = m
        return SizingResult(new, cons, info)


class FullyStressedSizer(_BoxSizer):
    """Stress-ratio resizing of the box-beam wingboxes under ultimate critical loads."""

    name: ClassVar[str] = "fully-stressed"
    Options = FullyStressedOptions

    def size(self, task) -> SizingResult:
        t0 = time.perf_counter()
        o, prob, free, comp, aero, s = self._setup(task)
        r = fully_stressed(prob, s.values, s.lower, s.upper, o.inner_iterations, o.max_change,
                           o.tol, o.exponent_strength, free, o.reanalyses, o.reanalysis_tol)
        return self._result(task, r.problem, comp, r.x, r.constraints, None,
                            {"method": self.name, "iterations": r.iterations,
                             "analyses": r.analyses, "converged": r.converged,
                             "wall_time": time.perf_counter() - t0}, aero)


class SqpOsqpSizer(_BoxSizer):
    """Minimum box mass subject to all constraints: SQP with OSQP subproblems."""

    name: ClassVar[str] = "sqp-osqp"
    Options = SqpOptions

    def size(self, task) -> SizingResult:
        t0 = time.perf_counter()
        o, prob, free, comp, aero, s = self._setup(task)
        x0 = np.asarray(s.values, float)
        if o.fully_stressed_start:
            x0 = fully_stressed(prob, x0, s.lower, s.upper, 1, 2.0, 1e-3, 1.0, free).x
        n_con = len(prob.evaluate(x0, per_point=o.per_point).g)
        agg = "station" if n_con > o.ks_threshold else None

        def evaluate(x):
            cs = prob.evaluate(x, aggregate=agg, ks_rho=o.ks_rho, per_point=o.per_point)
            ga, Ga = self._aero(x, aero)
            return np.concatenate([cs.g, ga]), sp.vstack([cs.G, Ga], format="csr")

        opts = SQPOptions(max_iterations=o.max_iterations, move_limit=o.move_limit,
                          hessian=o.hessian, active_threshold=o.active_threshold,
                          kkt_tol=o.kkt_tol, osqp_eps=o.osqp_eps,
                          accept_violation=o.accept_violation)
        r = sqp(prob.c, evaluate, x0, s.lower, s.upper, opts, free)
        fine = prob.evaluate(r.x, aggregate=agg, ks_rho=o.ks_rho, per_point=o.per_point)
        cs = prob.evaluate(r.x, aggregate=agg, ks_rho=o.ks_rho)
        # multipliers of the per-point constraints → the reported (per-part) constraints
        lam = np.zeros(len(cs.g) + len(aero))
        lam[len(cs.g):] = r.lam[len(fine.g):len(fine.g) + len(aero)]
        where = {key: i for i, key in enumerate(zip(cs.station, cs.kind, cs.part))}
        for st_, k_, p_, l_ in zip(fine.station, fine.kind, fine.part, r.lam[:len(fine.g)]):
            i = where.get((st_, k_, p_.split("@")[0]))
            if i is not None:
                lam[i] = max(lam[i], l_)
        return self._result(task, prob, comp, r.x, cs, lam,
                            {"method": self.name, "iterations": r.iterations,
                             "converged": r.converged, "kkt_residual": r.kkt,
                             "message": r.message, "aggregated": agg is not None,
                             "wall_time": time.perf_counter() - t0}, aero)
