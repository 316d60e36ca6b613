"""Strength and stability of the fuselage shell under ultimate cut loads and cabin
pressure: constraints of the equivalent shell thickness of each fuselage station.

A fuselage station is a closed single-cell polygon (section coordinates (y, z) of the
analysis frame, origin the LRA node) of uniform equivalent thickness ``t`` (skin and
smeared stringers: ``t = t_skin (1 + λ)``, ``λ = A_str/(b t_skin)`` the stringer-to-skin
area ratio; the model's ``fuselage_mass_factor`` adds the frames' mass on top), loaded by
its ultimate cut loads ``L = (Fx, Fy, Fz, Mx, My, Mz)`` (same frame and resultant
convention as :mod:`.boxstress`: ``Fx = ∫σ dA``, ``My = ∫zσ dA``, ``Mz = −∫yσ dA``,
``(Fy, Fz) = ∫q t̂ ds``, ``Mx = ∫q (r × t̂)·x ds``) and by the cabin pressure ``p``.

Stresses (Megson, *Aircraft Structures*, 4th ed., §16.2 unsymmetrical bending, §17.3
shear of closed sections, §18.1 Bredt–Batho; thin-walled pressure vessel: Timoshenko,
*Strength of Materials* I, §37):

* longitudinal direct stress ``σ_x = [1, y, z] K⁻¹ (Fx, −Mz, My) + p A_enc/(P t)``, with
  the section stiffness about the origin ``K = EA [[1, c₀ᵀ], [c₀, c₀c₀ᵀ]] + [[0, 0],
  [0, EI]]`` per unit E t from :class:`loadsfw.sections.thinwall.ThinWalledSection`
  (centroid c₀ and the full EI tensor: unsymmetric bending), P the perimeter, A_enc the
  enclosed area (the end load of the pressure: ``p r/2t`` for a circle);
* hoop stress in the skin ``σ_h = p r/t_skin``, ``r = 2 A_enc/P`` (the radius of a
  circle; the mean radius of a near-circular section — frames carrying hoop load are
  neglected);
* shear flow from (Fy, Fz) without twist, exact on straight walls: for each strain-rate
  pattern ``g_i = [1, y, z] K⁻¹ e_i`` the flow along a wall is ``q(s) = q₀ − ω (g₀ s +
  (g₁ − g₀) s²/2ℓ)``, continuous at the nodes, the closing flow from ``∮ q ds/(G t) =
  0``; the two patterns combined to the resultant (which puts it at the shear centre)
  and their torque about the origin subtracted from Mx; the rest carried by the Bredt
  flow ``q = T/(2 A_enc)`` (``ThinWalledSection.torsion``). Shear stress in the skin
  ``τ = q/t_skin``.

Everything is linear in the loads and in 1/t (uniform thickness: K ∝ t, q independent of
t), so every stress is ``s₁/t`` with s₁ computed once per station at t = 1 for all rows:
values and gradients in t are exact and cost nothing per evaluation.

Load rows (§25.365): every flight row (already ultimate) once without and once with the
ultimate maximum pressure differential ``u Δp`` (§25.365(a): pressure from zero to the
relief-valve setting, whichever is critical), plus the pressure alone ``u k_p Δp``
(§25.365(d), ``k_p = 1.33`` up to 45 000 ft), ``u = 1.5`` (§25.303); unpressurised
stations (nose radome, tail cone) get the flight rows only.

Constraints (ratios ≤ 1, maximum over the rows and the evaluation points, the polygon
nodes and wall midpoints):

================ ==================================================================
``strength``     von Mises (plane stress) ``√(σ_x² − σ_x σ_h + σ_h² + 3τ²)/F``,
                 F = σ_t where σ_x ≥ 0, else σ_c
``skin_buckling`` curved skin panel between frames (pitch a) and stringers (pitch b),
                 ``R_c + R_s² ≤ 1`` (Bruhn, *Analysis and Design of Flight Vehicle
                 Structures*, 1973, ch. C9 curved panels; NACA TN 3783, Gerard &
                 Becker 1957): ``R_c = σ_c/σ_cr``, ``R_s = |τ|/τ_cr`` with
                 ``σ_cr = k_c D (t_s/b)² + C_c E t_s/r``,
                 ``τ_cr = k_s D (t_s/b)² + C_s E t_s/r``, ``D = π²E/(12(1−ν²))``,
                 ``k_c = 4``, ``k_s = 5.35 + 4 (b/a)²`` (simply supported flat plate),
                 the curvature terms ``C_c = 0.3`` (half the classical cylinder value
                 ``E t/(r√(3(1−ν²))) ≈ 0.61 E t/r``: the knock-down of test data) and
                 ``C_s = 0.1``; internal pressure's stabilising effect neglected
================ ==================================================================

Gradients: ``∂g/∂t = −g/t`` (strength); buckling by the chain rule through
``σ_cr(t), τ_cr(t)`` (``t_s = t/(1 + λ)``). The fully-stressed update is exact per
station (each station has one variable and fixed loads): the t at which the largest
ratio is 1 (:meth:`FuselageStations.fully_stressed`); in the generic
:func:`~loadsfw.sizing.fsd.fully_stressed` the constraints carry the local exponent
``η = −g/(t ∂g/∂t)`` (1 for strength, 1/3…1/2 for buckling), a Newton step on ln g.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp
from scipy.optimize import brentq

from loadsfw.errors import InputError
from loadsfw.sections import Material, shell_section

from .boxstress import _H

KINDS = ("strength", "skin_buckling")


@dataclasses.dataclass(frozen=True)
class FuselageParameters:
    """Pressure, panel geometry and buckling coefficients of the fuselage sizing.

    Attributes
    ----------
    pressure : Pa -- maximum pressure differential (relief-valve setting, limit);
        59.3 kPa = 8.6 psi (A320 class).
    pressure_factor : -- §25.365(d) factor of the pressure-alone case (1.33 to 45 000 ft,
        1.67 above).
    ultimate_factor : -- on the pressure (the flight loads come ultimate).
    frame_pitch, stringer_pitch : m -- a and b of the skin panels (0.53 m, 0.2 m).
    stringer_ratio : -- λ = A_str/(b t_skin): t_eq = t_skin (1 + λ).
    k_c : -- flat-plate compression coefficient (simply supported: 4).
    curvature_compression, curvature_shear : -- C_c, C_s of the curvature terms.
    kinds : constraint kinds (``strength``, ``skin_buckling``).
    place, key_prefix : where the values came from, for the error messages.
    """

    pressure: float = 59.3e3
    pressure_factor: float = 1.33
    ultimate_factor: float = 1.5
    frame_pitch: float = 0.53
    stringer_pitch: float = 0.2
    stringer_ratio: float = 0.5
    k_c: float = 4.0
    curvature_compression: float = 0.3
    curvature_shear: float = 0.1
    kinds: tuple = KINDS
    place: str = "sizing.options"            # where the values came from (errors) and
    key_prefix: str = ""                     # the prefix of their keys there

    def __post_init__(self) -> None:
        checks = (("pressure", self.pressure >= 0.0, "≥ 0 Pa"),
                  ("pressure_factor", self.pressure_factor >= 1.0, "≥ 1"),
                  ("ultimate_factor", self.ultimate_factor >= 1.0, "≥ 1"),
                  ("frame_pitch", self.frame_pitch > 0.0, "> 0 m"),
                  ("stringer_pitch", self.stringer_pitch > 0.0, "> 0 m"),
                  ("stringer_ratio", self.stringer_ratio >= 0.0, "≥ 0"),
                  ("k_c", self.k_c > 0.0, "> 0"),
                  ("curvature_compression", self.curvature_compression >= 0.0, "≥ 0"),
                  ("curvature_shear", self.curvature_shear >= 0.0, "≥ 0"))
        for key, ok, want in checks:
            value = getattr(self, key)
            if not (ok and np.isfinite(value)):
                name = key if key in ("k_c", "ultimate_factor") else self.key_prefix + key
                raise InputError(f"fuselage sizing: {name} must be {want}, got {value!r}",
                                 place=f"{self.place}.{name}")
        bad = [k for k in self.kinds if k not in KINDS]
        if bad:
            raise InputError(f"fuselage sizing: unknown constraint kinds {bad} (expected "
                             f"some of {list(KINDS)})", place=self.place)


@dataclasses.dataclass(frozen=True, eq=False)
class FuselageStation:
    """One fuselage sizing station.

    Attributes
    ----------
    name : str -- monitoring station name.
    polygon : (n, 2) m -- the shell's wall line in section coordinates of the analysis
        frame (either orientation), origin the LRA node.
    index : int -- position of the equivalent thickness in x.
    loads : (R, 6) -- ultimate cut loads in the analysis frame about the origin.
    cases : (R,) str -- load case of each row.
    material : Material; tension, compression : Pa -- allowables; nu : Poisson's ratio.
    pressurised : bool -- inside the pressure cabin.
    """

    name: str
    polygon: np.ndarray
    index: int
    loads: np.ndarray
    cases: tuple
    material: Material
    tension: float
    compression: float
    nu: float = 0.33
    pressurised: bool = True


@dataclasses.dataclass(frozen=True, eq=False)
class UnitStresses:
    """Stresses of a station at t = 1 m (divide by t): ``sx (R', n_p)`` longitudinal,
    ``sh (R', 1)`` hoop, ``tau (R', n_p)`` skin shear, per combined row; ``row (R',)`` the
    flight row of each (−1: pressure alone), ``pressure (R',)`` Pa; ``points (n_p, 2)``;
    the section's ``radius`` (2 A_enc/P), enclosed ``area`` and ``perimeter``."""

    sx: np.ndarray
    sh: np.ndarray
    tau: np.ndarray
    row: np.ndarray
    pressure: np.ndarray
    points: np.ndarray
    radius: float
    area: float
    perimeter: float


def section_influence(polygon) -> dict:
    """Unit-thickness influence coefficients of a closed uniform shell (module
    docstring): ``B_s (n_p, 6)`` σ_x·t per unit load, ``B_q (n_p, 6)`` shear flow per unit
    load at the ``points (n_p, 2)`` (nodes, then wall midpoints; flow positive
    anticlockwise), ``area`` enclosed, ``perimeter``, ``radius = 2 area/perimeter``."""
    unit = Material(1.0, 1.0, 1.0)
    tw = shell_section(polygon, 1.0, unit)                 # anticlockwise, t = E = G = 1
    P = tw.nodes
    n = len(P)
    props = tw.properties(shear_centre=False)
    c0 = props.centroid
    S = np.array([[props.EI_zz, props.EI_yz], [props.EI_yz, props.EI_yy]])
    K = np.zeros((3, 3))
    K[0, 0] = props.EA
    K[0, 1:] = K[1:, 0] = props.EA * c0
    K[1:, 1:] = props.EA * np.outer(c0, c0) + S
    Ki = np.linalg.inv(K)
    p0, p1 = P, np.roll(P, -1, axis=0)
    pts = np.vstack([p0, 0.5 * (p0 + p1)])
    Phi = np.column_stack([np.ones(len(pts)), pts])
    B_s = Phi @ Ki @ _H                                    # (Fx, …, Mz) → (Fx, −Mz, My)
    # ---- shear flows of the two strain-rate patterns (ω = E t = 1)
    dlt = p1 - p0
    ell = np.linalg.norm(dlt, axis=1)
    that = dlt / ell[:, None]
    gN = np.column_stack([np.ones(n), P]) @ Ki[:, 1:3]     # (n, 2) at the nodes
    g0, g1 = gN, np.roll(gN, -1, axis=0)
    Gam = ell[:, None] * 0.5 * (g0 + g1)                   # drop of q along each wall
    Gint = (ell ** 2)[:, None] * (g0 / 3.0 + g1 / 6.0)     # ∫ ω∫g ds ds along each wall
    start = -np.vstack([np.zeros((1, 2)), np.cumsum(Gam, axis=0)[:-1]])   # q_w0 − q_00
    # closing flow: ∮ q ds/(G t) = 0 with uniform G t: Σ (q_w0 ℓ − Gint) = 0
    q00 = (Gint.sum(axis=0) - (start * ell[:, None]).sum(axis=0)) / ell.sum()
    q0 = start + q00                                       # (n, 2)
    Iw = q0 * ell[:, None] - Gint                          # ∫ q ds per wall
    F = that.T @ Iw                                        # (2 comp, 2 pattern)
    arm = p0[:, 0] * that[:, 1] - p0[:, 1] * that[:, 0]
    Tp = arm @ Iw                                          # torque about the origin
    cm = np.linalg.inv(F)
    # exact flow at ξ = 1/2: q0 − ℓ (g0/2 + (g1 − g0)/8)
    q_mid = q0 - ell[:, None] * (0.5 * g0 + (g1 - g0) / 8.0)
    Qpat = np.vstack([q0, q_mid])                          # (n_p, 2)
    GJ, q_unit = tw.torsion()
    qt = q_unit / GJ                                       # per unit torque (= 1/2A)
    qt_p = np.concatenate([qt, qt])
    B_q = np.zeros((len(pts), 6))
    B_q[:, 1:3] = Qpat @ cm - np.outer(qt_p, Tp @ cm)
    B_q[:, 3] = qt_p
    area = float(tw.cell_areas[0])
    perim = float(ell.sum())
    return {"B_s": B_s, "B_q": B_q, "points": pts, "area": area, "perimeter": perim,
            "radius": 2.0 * area / perim, "section": tw}


class FuselageStations:
    """The fuselage block of a sizing problem: constraints and exact fully-stressed
    thicknesses of a set of :class:`FuselageStation` (module docstring).

    Parameters
    ----------
    stations : FuselageStation list.
    n : length of the global sizing vector x.
    params : FuselageParameters.
    chunk : load rows per product (memory).
    """

    def __init__(self, stations: Sequence[FuselageStation], n: int,
                 params: FuselageParameters = FuselageParameters(), chunk: int = 4096) -> None:
        self.stations = list(stations)
        self.n = int(n)
        self.params = params
        self.index = np.array([s.index for s in self.stations], int)
        if len(self.index) and (self.index.min() < 0 or self.index.max() >= self.n):
            raise InputError(f"fuselage sizing: a station's variable index is outside the "
                             f"sizing vector of {self.n} variables")
        self._strength, self._buckling = [], []
        for s in self.stations:
            u = self.unit_stresses(s)
            self._strength.append(self._strength_envelope(s, u, chunk))
            self._buckling.append(self._buckling_front(s, u))

    # ------------------------------------------------------------------ setup
    def unit_stresses(self, s: FuselageStation) -> UnitStresses:
        """All combined rows of a station at t = 1 (see :class:`UnitStresses`)."""
        prm = self.params
        try:
            inf = section_influence(s.polygon)
        except (ValueError, np.linalg.LinAlgError) as exc:
            raise InputError(f"fuselage sizing: the section of station {s.name!r} is not a "
                             f"closed shell with area ({exc})") from None
        L = np.asarray(s.loads, float).reshape(-1, 6)
        R = len(L)
        if s.pressurised and prm.pressure > 0.0:
            pf = prm.ultimate_factor * prm.pressure
            L_all = np.vstack([L, L, np.zeros((1, 6))])
            p = np.concatenate([np.zeros(R), np.full(R, pf), [pf * prm.pressure_factor]])
            row = np.concatenate([np.arange(R), np.arange(R), [-1]])
        else:
            L_all, p, row = L, np.zeros(R), np.arange(R)
        lam = 1.0 + prm.stringer_ratio
        sx = L_all @ inf["B_s"].T + (p * inf["area"] / inf["perimeter"])[:, None]
        sh = (p * inf["radius"] * lam)[:, None]
        tau = (L_all @ inf["B_q"].T) * lam
        return UnitStresses(sx, sh, tau, row, p, inf["points"], inf["radius"], inf["area"],
                            inf["perimeter"])

    def _strength_envelope(self, s, u, chunk):
        """(s₁, governing combined row) of the von Mises ratio: g = s₁/t."""
        if "strength" not in self.params.kinds or len(u.row) == 0:
            return 0.0, -1
        best, arg = -1.0, -1
        for r0 in range(0, len(u.row), chunk):
            sx, sh, tau = u.sx[r0:r0 + chunk], u.sh[r0:r0 + chunk], u.tau[r0:r0 + chunk]
            vm = np.sqrt(sx * sx - sx * sh + sh * sh + 3.0 * tau * tau)
            g = vm / np.where(sx >= 0.0, s.tension, s.compression)
            k = int(np.argmax(g))
            if g.flat[k] > best:
                best, arg = float(g.flat[k]), r0 + k // g.shape[1]
        return best, int(u.row[arg])

    def _buckling_front(self, s, u):
        """The Pareto front of (σ_c₁, τ₁) over rows and points (g is increasing in both),
        with the flight row of each, and the panel constants (α, β) of σ_cr = α t² + β t,
        τ_cr = α_s t² + β_s t."""
        prm = self.params
        if "skin_buckling" not in prm.kinds or len(u.row) == 0:
            return None
        c = np.maximum(-u.sx, 0.0).ravel()
        tq = np.abs(u.tau).ravel()
        rows = np.repeat(u.row, u.sx.shape[1])
        order = np.lexsort((-tq, -c))                      # c descending, then τ descending
        c, tq, rows = c[order], tq[order], rows[order]
        prev = np.concatenate([[-np.inf], np.maximum.accumulate(tq)[:-1]])
        keep = tq > prev
        c, tq, rows = c[keep], tq[keep], rows[keep]
        E, nu = s.material.E, s.nu
        lam = 1.0 + prm.stringer_ratio
        a, b = prm.frame_pitch, prm.stringer_pitch
        bb, aa = min(a, b), max(a, b)
        D = np.pi ** 2 * E / (12.0 * (1.0 - nu ** 2))
        ks = 5.35 + 4.0 * (bb / aa) ** 2
        r = u.radius
        alpha_c = prm.k_c * D / (bb * lam) ** 2
        alpha_s = ks * D / (bb * lam) ** 2
        beta_c = prm.curvature_compression * E / (r * lam)
        beta_s = prm.curvature_shear * E / (r * lam)
        return {"c": c, "tau": tq, "row": rows, "ac": alpha_c, "bc": beta_c,
                "as": alpha_s, "bs": beta_s}

    # ------------------------------------------------------------------ ratios
    @staticmethod
    def buckling_ratio(front, t):
        """g(t), ∂g/∂t and the arg-max of ``R_c + R_s²`` over the front at thickness t."""
        sc = front["ac"] * t ** 3 + front["bc"] * t ** 2       # t σ_cr
        ss = front["as"] * t ** 3 + front["bs"] * t ** 2       # t τ_cr
        dsc = 3.0 * front["ac"] * t ** 2 + 2.0 * front["bc"] * t
        dss = 3.0 * front["as"] * t ** 2 + 2.0 * front["bs"] * t
        Rc, Rs = front["c"] / sc, front["tau"] / ss
        g = Rc + Rs ** 2
        k = int(np.argmax(g))
        dg = -Rc[k] * dsc / sc - 2.0 * Rs[k] ** 2 * dss / ss
        return float(g[k]), float(dg), k

    def ratios(self, x) -> list:
        """Per station a list of (kind, g, ∂g/∂t, flight row) at x."""
        x = np.asarray(x, float)
        out = []
        for i, s in enumerate(self.stations):
            t = float(x[s.index])
            if t <= 0.0:
                raise InputError(f"fuselage sizing: the shell thickness of station "
                                 f"{s.name!r} is {t} m (expected > 0)")
            rows = []
            if "strength" in self.params.kinds:
                s1, r = self._strength[i]
                rows.append(("strength", s1 / t, -s1 / t ** 2, r))
            fr = self._buckling[i]
            if fr is not None:
                if len(fr["c"]):
                    g, dg, k = self.buckling_ratio(fr, t)
                    rows.append(("skin_buckling", g, dg, int(fr["row"][k])))
                else:
                    rows.append(("skin_buckling", 0.0, 0.0, -1))
            out.append(rows)
        return out

    def evaluate(self, x, aggregate: str | None = None, ks_rho: float = 50.0):
        """The constraint rows at x as a :class:`~loadsfw.sizing.problem.ConstraintSet`
        (part ``shell``; ``aggregate="station"``: one KS row per station)."""
        from .constraints import ks_aggregate
        from .problem import ConstraintSet
        x = np.asarray(x, float)
        g, rows, cols, vals = [], [], [], []
        st, kind, part, case, own, expo = [], [], [], [], [], []
        for s, rs in zip(self.stations, self.ratios(x)):
            t = float(x[s.index])
            gi = np.array([r[1] for r in rs])
            di = np.array([r[2] for r in rs])
            labels = [(r[0], r[3]) for r in rs]
            if aggregate == "station" and len(rs):
                ks, kg = ks_aggregate(gi, di[:, None], ks_rho)
                k = int(np.argmax(gi))
                gi, di, labels = np.array([ks]), np.atleast_1d(kg), [("ks", rs[k][3])]
            for gv, dv, (kd, r) in zip(gi, di, labels):
                rows.append(len(g))
                cols.append(s.index)
                vals.append(dv)
                g.append(gv)
                st.append(s.name)
                kind.append(kd)
                part.append("shell" if kd != "ks" else "all")
                case.append(s.cases[r] if 0 <= r < len(s.cases) else "")
                own.append(s.index if kd != "ks" else -1)
                expo.append(-gv / (t * dv) if gv > 0.0 and dv < 0.0 else 1.0)
        G = sp.csr_array((np.array(vals, float), (np.array(rows, int), np.array(cols, int))),
                         shape=(len(g), self.n))
        return ConstraintSet(np.array(g, float), G, tuple(st), tuple(kind), tuple(part),
                             tuple(case), np.array(own, int), np.array(expo, float))

    def fully_stressed(self, x, lower, upper) -> np.ndarray:
        """x with every fuselage thickness set to where its largest ratio is 1 (exact:
        strength t = s₁; buckling the root of g(t) = 1, decreasing in t), clipped to the
        bounds; other variables unchanged."""
        x = np.array(x, float)
        lower, upper = np.asarray(lower, float), np.asarray(upper, float)
        for i, s in enumerate(self.stations):
            need = self._strength[i][0] if "strength" in self.params.kinds else 0.0
            fr = self._buckling[i]
            if fr is not None and len(fr["c"]) and (fr["c"].max() > 0 or fr["tau"].max() > 0):
                f = lambda t: np.log(self.buckling_ratio(fr, t)[0])  # noqa: E731
                lo, hi = 1e-6, 1e-3
                while f(hi) > 0.0:
                    hi *= 10.0
                while f(lo) < 0.0 and lo > 1e-12:
                    lo /= 10.0
                if f(lo) >= 0.0:          # else g < 1 down to 1e-12 m: buckling needs nothing
                    need = max(need, brentq(f, lo, hi, xtol=1e-15, rtol=1e-14))
            x[s.index] = np.clip(need, lower[s.index], upper[s.index])
        return x

