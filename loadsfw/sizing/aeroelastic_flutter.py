r"""The flutter-speed sizing constraint (§25.629) with semi-analytic sensitivities.

**Value.** ``g = m · V_D / V_F ≤ 1`` (EAS; m the margin, 1.15 by default) with V_F the
p-k flutter speed of the free-free aircraft exactly as the stability plugin's ``flutter``
solver reports it (:mod:`loadsfw.plugins.stability.solver`): the lowest elastic modes of
``K_aa φ = ω² M_aa φ`` (``M_aa`` = structure + the mass case's non-structural masses),
the DLM generalised forces ``Q_hh(k) = Φᵀ F_aj Q_jj(k) (W0 − i kw H) Φ`` at the point's
Mach on a k table (:func:`loadsfw.aeroelastic.modal.generalized_aero_forces`), a TAS
sweep at the point's density (:func:`loadsfw.aeroelastic.flutter.pk_solve`) and the
lowest crossing of g = 0 from below over all tracked roots
(:func:`loadsfw.aeroelastic.flutter.first_flutter`), linearly interpolated between the
sweep speeds ``V_j``, ``V_{j+1}``::

    V_F = V_j + (V_{j+1} − V_j) g_j / (g_j − g_{j+1}).

*No flutter up to the sweep's last speed* ``V_max``: the value is ``m V_D / V_max`` (EAS)
with a zero gradient — the design is cleared to the search limit, no sensitivity is
defined there (documented decision, docs/sizing.md "Flutter-speed constraint").

**Gradient** (semi-analytic: the exact derivative of the interpolated crossing of the
converged roots). The two sweep roots of the crossing (``p = σ + iω``, ``k = ω b/V``,
b = c_ref/2; k converged by the sweep only to ``tol``) are first Newton-converged to
round-off on the coupled equation below; there the p-k matrix
(Rodden & Johnson, *MSC Nastran Aeroelastic Analysis User's Guide*, eq. 2-131)::

    T(p) = M_hh p² + (B_hh − ¼ρ c V Q^I(k)/k) p + K_hh − ½ρV² Q^R(k)

is singular with right/left null vectors φ, ψ (``T φ = 0``, ``ψᴴ T = 0``). Since k follows
ω, a perturbation obeys ``ψᴴ T_p φ δp + ψᴴ T_k φ (b/V) δω = −ψᴴ δT φ`` (T_k from the
exact derivative of the Q_hh(k) interpolant, :meth:`GafInterpolator.derivative`), two
real equations for δσ, δω; ``δg = 2(ω δσ − σ δω)/ω²`` and δV_F follows from the
interpolation formula. With ``u = Φφ``, ``w = Φψ̄`` the structural part of ``ψᴴ δT φ``
is, for ``X(p) = p² M + K − ½ρV² Ā^R(k) − ¼ρcV p Ā^I(k)`` (Ā the a-set aerodynamic
matrices interpolated like Q_hh)::

    ψᴴ δT φ = wᵀ (p² δM + δK) u + Σ_i δφ_iᵀ (ψ̄_i X u + φ_i Xᵀ w)   (+ structural damping)

— the first term real bilinear forms of the sizing model (``stiffness_forms`` and
``mass_forms``: a complex form ``(a+ib)ᵀ K (c+id)`` is two real ones after the real
weights are folded in); the second the **mode derivatives**, exactly: each retained
elastic mode (``(K − λM) φ_i = 0``, ``φ_iᵀMφ_i = 1``, Nelson 1976) has the adjoint of
its bordered system (one sparse solve per mode, whatever the number of variables)::

    [[K − λ_i M, −Mφ_i], [−φ_iᵀM, 0]] [a_i; β_i] = [G_i; 0],
    G_iᵀ δφ_i = −a_iᵀ (δK − λ_i δM) φ_i + ½ β_i φ_iᵀ δM φ_i.

The rigid-body modes (``include_rigid``) span the null space of K for every design, so
they contribute no derivative (the flutter roots depend on the span of Φ only). The
non-structural masses are those of the iteration's mass case, held fixed within a
sizing call (the loop rebuilds them). The aerodynamics (AICs, spline) do not depend on x.

Cost per design: one modal solve, one Q_hh table, one p-k sweep (as the stability
solver); the gradient adds n_h bordered sparse LU solves, 2 × n_k AIC products per sweep
root and one pass of the bilinear forms over the elements.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from loadsfw import atmosphere as atm
from loadsfw.aeroelastic.coupling import downwash_parts
from loadsfw.aeroelastic.flutter import GafInterpolator, first_flutter, pk_solve
from loadsfw.aeroelastic.modal import flutter_basis, generalized_aero_forces
from loadsfw.errors import MissingCapability, SolutionError
from loadsfw.fe.solve import free_dofs

from .aeroelastic_static import AeroPoint, StiffnessModel


class MassStiffnessModel(StiffnessModel, Protocol):
    """What the flutter constraint needs from a structural model: the static
    :class:`~loadsfw.sizing.aeroelastic_static.StiffnessModel` (``fe(x)``,
    ``stiffness_forms``) and the mass matrix's bilinear-form derivatives."""

    def mass_forms(self, x: np.ndarray, U: np.ndarray, V: np.ndarray) -> np.ndarray:
        """(n, m): column i is ``∂(U[:, i]ᵀ M_aa(x) V[:, i]) / ∂x`` (structural mass)."""


@dataclasses.dataclass(frozen=True)
class FlutterSettings:
    """The p-k analysis of the constraint (the stability solver's options of the same
    names, docs/flutter.md)."""

    n_modes: int = 30
    include_rigid: bool = False
    k_values: tuple[float, ...] = (0.001, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2)
    speed_range: tuple[float, float] = (0.3, 1.6)
    n_speeds: int = 60
    structural_damping: float = 0.0
    tol: float = 1e-6                 # k convergence of pk_solve (its default, the
    #                                   stability solver's: the value then equals its V_F)


class FlutterStructure:
    """K, M and the flutter modal basis of one mass case for a sizing vector (cached).

    ``model`` gives ``fe(x)``, ``stiffness_forms`` and ``mass_forms``; ``M_ns`` is the
    mass case's non-structural mass matrix (``mass_case.M_aa − fe.M_aa``)."""

    def __init__(self, model: MassStiffnessModel, M_ns, settings: FlutterSettings,
                 name: str = "") -> None:
        for need in ("fe", "stiffness_forms", "mass_forms"):
            if not callable(getattr(model, need, None)):
                raise MissingCapability(f"flutter sizing constraint: the stiffness model "
                                        f"{type(model).__name__} has no {need}() (the "
                                        f"derivative of the mass matrix is needed)")
        self.model, self.M_ns, self.settings, self.name = model, sp.csr_array(M_ns), \
            settings, name
        self._key = None

    def modes(self, x) -> dict:
        key = np.asarray(x, float).tobytes()
        if self._key != key:
            o = self.settings
            fe = self.model.fe(x)
            M = (fe.M_aa + self.M_ns).tocsr()
            spc = np.asarray(getattr(fe, "spc_a", np.zeros(0, int)), int).reshape(-1)
            phi, w2, rigid = flutter_basis(fe.K_aa, M, spc, o.n_modes, o.include_rigid)
            self._m = {"fe": fe, "K": sp.csr_array(fe.K_aa), "M": M, "phi": phi,
                       "w2": w2, "rigid": rigid,
                       "free": free_dofs(M.shape[0], spc if len(spc) else None)}
            self._key = key
        return self._m


class FlutterAero:
    """The unsteady aerodynamics of one Mach on the a-set: the AIC table Q_jj(k_t), the
    coupling (spline) and the actions ``A_t u = F_aj Q_jj(k_t) (W0 − i kw_t H) u``."""

    def __init__(self, coupling, q_jj, ks, c_ref: float, mach: float) -> None:
        self.coupling, self.q_jj = coupling, np.asarray(q_jj)
        self.ks, self.c_ref, self.mach = tuple(float(k) for k in ks), float(c_ref), mach
        self.F = sp.csr_array(coupling.forces())
        W0, H = downwash_parts(coupling.grid, coupling.T_motion)
        self.W0, self.H = sp.csr_array(W0), sp.csr_array(H)
        n = len(self.ks)      # interpolation weights: the interpolant of unit tables
        self._unit = GafInterpolator(np.array(self.ks), (1 + 1j) * np.eye(n)[:, None, :]
                                     * np.eye(n)[:, :, None])

    def gaf(self, phi) -> np.ndarray:
        return generalized_aero_forces(self.coupling, self.q_jj, self.ks, self.c_ref, phi)

    def weights(self, k: float) -> tuple[np.ndarray, ...]:
        """(w_R, w_I, dw_R/dk, dw_I/dk), each (n_k,): ``Q^R(k) = Σ w_R,t Re Q_t`` and
        ``Q^I(k)/k = Σ w_I,t Im Q_t`` (the interpolation is linear in the table)."""
        re, iok = self._unit.real_and_imag_over_k(np.array([k]))
        dre, diok = self._unit.derivative(np.array([k]))
        d = np.arange(len(self.ks))
        return re[0, d, d], iok[0, d, d], dre[0, d, d], diok[0, d, d]

    def apply(self, U, transpose: bool = False) -> np.ndarray:
        """(n_k, n_a, m) complex: ``A_t U`` (or ``A_tᵀ U``) for real U (n_a, m)."""
        out = np.empty((len(self.ks), U.shape[0], U.shape[1]), complex)
        if transpose:
            FU = np.asarray(self.F.T @ U)
        else:
            W0U, HU = np.asarray(self.W0 @ U), np.asarray(self.H @ U)
        for t, k in enumerate(self.ks):
            kw = 2.0 * k / self.c_ref
            if transpose:
                y = self.q_jj[t].T @ FU
                out[t] = np.asarray(self.W0.T @ y) - 1j * kw * np.asarray(self.H.T @ y)
            else:
                out[t] = np.asarray(self.F @ (self.q_jj[t] @ (W0U - 1j * kw * HU)))
        return out


@dataclasses.dataclass
class FlutterMargin:
    """``g = margin · V_D / V_F ≤ 1`` (EAS) at one flight point and mass case."""

    name: str
    point: AeroPoint                 # Mach of the AICs, altitude (density), V_D EAS
    margin: float
    structure: FlutterStructure
    aero: FlutterAero
    v_sweep_eas: float | None = None  # reference of the sweep (default margin · V_D)
    kind: str = "flutter"
    limit: float = 1.0

    def __post_init__(self):
        self._cache = (None, None)
        self.rho = float(atm.density(self.point.altitude))
        ref = self.margin * self.point.eas if self.v_sweep_eas is None else self.v_sweep_eas
        tas = ref * math.sqrt(atm.RHO0 / self.rho)
        o = self.structure.settings
        self.velocities = np.linspace(o.speed_range[0] * tas, o.speed_range[1] * tas,
                                      o.n_speeds)

    # ------------------------------------------------------------------ analysis
    def analysis(self, x) -> dict:
        """Modes, modal matrices, the p-k curves and the flutter point at x (cached)."""
        key = np.asarray(x, float).tobytes()
        if self._cache[0] == key:
            return self._cache[1]
        m = self.structure.modes(x)
        phi, o = m["phi"], self.structure.settings
        Q = self.aero.gaf(phi)
        Mh, Kh = phi.T @ (m["M"] @ phi), phi.T @ (m["K"] @ phi)
        g_s = np.full(phi.shape[1], o.structural_damping) if o.structural_damping else None
        curves = pk_solve(Mh, Kh, np.array(self.aero.ks), Q, self.aero.c_ref,
                          self.velocities, np.full(len(self.velocities), self.rho),
                          g_struct=g_s, mach=self.aero.mach, tol=o.tol)
        out = {"modes": m, "Q": Q, "Mh": Mh, "Kh": Kh, "curves": curves,
               "point": first_flutter(curves), "grad": None}
        self._cache = (key, out)
        return out

    def speed(self, x) -> float:
        """V_F EAS [m/s] (inf: no flutter up to the sweep's last speed)."""
        pt = self.analysis(x)["point"]
        return math.inf if pt is None else float(pt.eas)

    def value(self, x) -> float:
        s = math.sqrt(self.rho / atm.RHO0)
        v = self.speed(x)
        return self.margin * self.point.eas / (v if math.isfinite(v)
                                               else self.velocities[-1] * s)

    # ------------------------------------------------------------------ gradient
    def gradient(self, x) -> np.ndarray:
        a = self.analysis(x)
        if a["point"] is None:
            return np.zeros(len(x))
        if a["grad"] is None:
            a["grad"] = self._gradient(x, a)
        return a["grad"]

    def _segment(self, a) -> tuple[int, int]:
        pt, c = a["point"], a["curves"]
        r, V, g = pt.root, c.velocity, c.damping[:, pt.root]
        for j in range(len(V) - 1):
            if V[j] <= pt.velocity <= V[j + 1] and np.isfinite(g[j]) and np.isfinite(g[j + 1]) \
                    and g[j] < 0.0 <= g[j + 1]:
                return r, j
        raise SolutionError(f"{self.name}: the flutter crossing at {pt.velocity:.6g} m/s is "
                            f"not between two adjacent sweep speeds")

    def _gradient(self, x, a) -> np.ndarray:
        r, j = self._segment(a)
        c = a["curves"]
        V = c.velocity
        pts = [self._root(a, V[j + i], c.eigenvalues[j + i, r]) for i in (0, 1)]
        g0, g1 = (2.0 * pt["p"].real / pt["p"].imag for pt in pts)
        v_f = float(a["point"].velocity)
        d = (g0 - g1) ** 2
        scale = -self.value(x) / v_f * (V[j + 1] - V[j]) / d    # ∂g/∂V_F (TAS) · ΔV / Δg²
        for pt, coef in zip(pts, (-g1 * scale, g0 * scale)):
            pt["gamma"] = pt["gamma"] * coef
        return self._assemble(x, a, pts)

    def _root(self, a, V, p, iterations: int = 8) -> dict:
        """The sweep root at V converged to round-off, its null vectors and the weight γ
        with ``δg = Re(γ ψᴴ δT φ)`` (module doc).

        The sweep's k is converged to ``tol`` (1e-6 on k, pk_solve's default), so its root
        satisfies the flutter equation only to that level; Newton's method on the coupled
        equation ``ψᴴ T(p, k(p)) φ = 0`` (the same 2 × 2 real Jacobian as the
        sensitivity) converges it quadratically first — the gradient is that of the
        exact p-k root (the reported V_F differs from it by the sweep's convergence
        error, ~1e-7 relative)."""
        b, rho = 0.5 * self.aero.c_ref, self.rho
        qR, qI = 0.5 * rho * V * V, 0.25 * rho * self.aero.c_ref * V
        Mh, Kh = a["Mh"], a["Kh"]
        Bh = self._damping(Mh, Kh)
        gaf = GafInterpolator(np.array(self.aero.ks), a["Q"])
        for it in range(iterations + 1):
            k = abs(p.imag) * b / V
            re, iok = (z[0] for z in gaf.real_and_imag_over_k(np.array([k])))
            dre, diok = (z[0] for z in gaf.derivative(np.array([k])))
            Bk = Bh - qI * iok
            T = Mh * p * p + Bk * p + Kh - qR * re
            U, _, Vh = np.linalg.svd(T)
            phi, psi = Vh[-1].conj(), U[:, -1]
            a_ = psi.conj() @ (2.0 * Mh * p + Bk) @ phi
            c_ = psi.conj() @ (-qI * p * diok - qR * dre) @ phi * b / V
            S = np.array([[a_.real, (1j * a_ + c_).real], [a_.imag, (1j * a_ + c_).imag]])
            if it == iterations:
                break
            res = psi.conj() @ T @ phi
            step = np.linalg.solve(S, -np.array([res.real, res.imag]))
            p = p + step[0] + 1j * step[1]
            if abs(step[0] + 1j * step[1]) <= 1e-14 * abs(p):
                iterations = it + 1          # one more pass: vectors and S at the root
        sig, om = p.real, abs(p.imag)
        z = np.array([2.0 / om, -2.0 * sig / om ** 2])
        zeta = -np.linalg.solve(S.T, z)
        return {"p": p, "V": V, "k": k, "phi": phi, "psi": psi, "qR": qR, "qI": qI,
                "gamma": zeta[0] - 1j * zeta[1]}

    def _damping(self, Mh, Kh) -> np.ndarray:
        g = self.structure.settings.structural_damping
        d = np.diag(Mh) * np.diag(Kh)
        return np.diag(g * np.sqrt(np.maximum(d, 0.0))) if g else np.zeros_like(Mh)

    def _assemble(self, x, a, pts) -> np.ndarray:
        m = a["modes"]
        Phi, M, K = m["phi"], m["M"], m["K"]
        n_a, n_h = Phi.shape
        G = np.zeros((n_a, n_h))                       # ∂(value)/∂Φ
        UK, VK, UM, VM = [], [], [], []
        gs = self.structure.settings.structural_damping
        Mh, Kh = a["Mh"], a["Kh"]
        for pt in pts:
            p, gam = pt["p"], pt["gamma"]
            u, w = Phi @ pt["phi"], Phi @ pt["psi"].conj()
            wk, wm = gam * w, gam * p * p * w
            UK += [wk.real, -wk.imag]
            VK += [u.real, u.imag]
            UM += [wm.real, -wm.imag]
            VM += [u.real, u.imag]
            wr, wi, _, _ = self.aero.weights(pt["k"])
            ur = np.column_stack([u.real, u.imag, w.real, w.imag])
            Au, Atw = self.aero.apply(ur[:, :2]), self.aero.apply(ur[:, 2:], True)
            aero_u = sum(-pt["qR"] * wr[t] * (Au[t].real[:, 0] + 1j * Au[t].real[:, 1])
                         - pt["qI"] * p * wi[t] * (Au[t].imag[:, 0] + 1j * Au[t].imag[:, 1])
                         for t in range(len(wr)))
            aero_w = sum(-pt["qR"] * wr[t] * (Atw[t].real[:, 0] + 1j * Atw[t].real[:, 1])
                         - pt["qI"] * p * wi[t] * (Atw[t].imag[:, 0] + 1j * Atw[t].imag[:, 1])
                         for t in range(len(wr)))
            Xu = p * p * (M @ u) + K @ u + aero_u
            Xtw = p * p * (M @ w) + K @ w + aero_w
            G += np.real(gam * (np.outer(Xu, pt["psi"].conj()) + np.outer(Xtw, pt["phi"])))
            if gs:                                     # B_ii = g √(M_ii K_ii)
                e = np.real(gam * p * pt["psi"].conj() * pt["phi"]) * 0.5 * gs
                rk = np.sqrt(np.diag(Kh) / np.diag(Mh))
                for i in range(n_h):
                    UM.append(e[i] * rk[i] * Phi[:, i])
                    VM.append(Phi[:, i])
                    UK.append(e[i] / rk[i] * Phi[:, i])
                    VK.append(Phi[:, i])
                G += 2.0 * (M @ Phi) * (e * rk) + 2.0 * (K @ Phi) * (e / rk)
        self._mode_adjoint(m, G, UK, VK, UM, VM)
        model = self.structure.model
        out = model.stiffness_forms(x, np.column_stack(UK), np.column_stack(VK)).sum(axis=1)
        return out + model.mass_forms(x, np.column_stack(UM), np.column_stack(VM)).sum(axis=1)

    def _mode_adjoint(self, m, G, UK, VK, UM, VM) -> None:
        """The mode-derivative term: one bordered solve per elastic mode (module doc)."""
        f = m["free"]
        K, M = m["K"][f][:, f].tocsc(), m["M"][f][:, f].tocsc()
        for i in range(G.shape[1]):
            if m["rigid"][i]:
                continue
            phi = m["phi"][f, i]
            lam = float(m["w2"][i])
            Mphi = M @ phi
            A = sp.bmat([[K - lam * M, -Mphi[:, None]], [-Mphi[None, :], None]], format="csc")
            try:
                z = spla.splu(A).solve(np.append(G[f, i], 0.0))
            except RuntimeError:
                raise SolutionError(f"{self.name}: the bordered modal system of mode {i} "
                                    f"({math.sqrt(max(lam, 0)) / 2 / math.pi:.4g} Hz) is "
                                    f"singular (a repeated natural frequency)") from None
            a_i = np.zeros(m["phi"].shape[0])
            a_i[f] = z[:-1]
            UK.append(-a_i)
            VK.append(m["phi"][:, i])
            UM.append(lam * a_i + 0.5 * z[-1] * m["phi"][:, i])
            VM.append(m["phi"][:, i])
