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
stability solver's. The structure enters through :class:`.stiffness.BoxBeamStiffness` (K(x), M(x)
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
from loadsfw.fe.mass import rigid_body_modes
from loadsfw.sizing.aeroelastic_flutter import (FlutterAero, FlutterMargin, FlutterSettings,
                                                FlutterStructure)
from loadsfw.sizing.aeroelastic_static import (AeroPoint, ControlEffectiveness,
                                               DivergenceMargin, _RestrainedAeroelastic)

from .stiffness import BoxBeamStiffness

FLUTTER = {"n_modes", "include_rigid", "k_values", "speed_range", "n_speeds",
           "structural_damping", "tol"}
KEYS = {"aileron_effectiveness": {"min", "control", "speed", "points", "controls"},
        "divergence": {"margin", "speed", "points"},
        "flutter": {"margin", "speed", "points", "mass_cases"} | FLUTTER}
WHERE = "sizing.options.aeroelastic"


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
