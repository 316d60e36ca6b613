"""Static aeroelastic sizing constraints with adjoint / eigenvector sensitivities.

Both constraints are evaluated on the **restrained** aircraft (the structure held at the
six support DoF of :class:`loadsfw.aeroelastic.static.StaticStructure`, no inertia; the
SOL 144 "restrained" derivatives), at one Mach number (the steady AIC) and one dynamic
pressure:

* **control effectiveness** η = C_l,δ(flexible, restrained) / C_l,δ(rigid) of a control
  role (the aileron: its rolling moment), the coefficient of
  :func:`loadsfw.aeroelastic.derivatives.effectiveness` ("effectiveness_restrained").
  With ``A = K_ll − q̄ Q_ll`` and the control's a-set force column ``Q_ac``::

      A u_l = q̄ Q_lc,      C_l = −d_rxᵀ (Q_ac + Q_al u_l) / (S b)

  (``d_rx`` the rigid-body roll mode about the reference point). The constraint is
  posed as the loss of effectiveness against the allowed loss,
  ``g = (1 − η) / (1 − η_min) ≤ 1``. Its gradient by the adjoint of the static solve
  (one extra solve, whatever the number of variables)::

      Aᵀ ψ = Q_alᵀ d_rx,      ∂C_l/∂x_j = ψᵀ (∂K_ll/∂x_j) u_l / (S b);

* **divergence** q̄_D: the smallest positive real eigenvalue of ``(K_ll − q̄ Q_ll) v = 0``
  (:func:`loadsfw.aeroelastic.static.restrained_divergence`), posed as the speed
  margin ``g = m V_D / V_div ≤ 1`` with ``V_div = √(2 q̄_D / ρ₀)`` (EAS). With the left
  eigenvector w the eigenvalue derivative is (simple real eigenvalue)::

      ∂q̄_D/∂x_j = q̄_D wᵀ (∂K/∂x_j) v / (wᵀ K v),     ∂g/∂x_j = −g/(2 q̄_D) ∂q̄_D/∂x_j.

The mass matrix does not enter (restrained, no inertia). The structure is supplied by a
:class:`StiffnessModel`: ``fe(x)`` (the FE model for the sizing vector x) and
``stiffness_forms(x, U, V)`` the bilinear forms ``∂(U_iᵀ K_aa V_i)/∂x`` of many vector
pairs at once — the part that is structural-model specific (the box-beam one assembles
them element by element from the analytic section-property derivatives). The flutter
constraint (:mod:`.aeroelastic_flutter`) also needs ``mass_forms``, the same for M_aa.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Protocol

import numpy as np
import scipy.linalg as la

from loadsfw import atmosphere as atm
from loadsfw.errors import MissingCapability, SolutionError


class StiffnessModel(Protocol):
    """What the static aeroelastic constraints need from a structural model."""

    def fe(self, x: np.ndarray):
        """The FE model (``K_aa``, ``lra``, ``spc_a``) of sizing vector x."""

    def stiffness_forms(self, x: np.ndarray, U: np.ndarray, V: np.ndarray) -> np.ndarray:
        """(n, m): column i is ``∂(U[:, i]ᵀ K_aa(x) V[:, i]) / ∂x`` (U, V (n_a, m))."""


@dataclasses.dataclass(frozen=True)
class AeroPoint:
    """A flight condition of an aeroelastic constraint: Mach (of the AIC), altitude
    (reported), the equivalent airspeed of the check (V_D) and the label."""

    label: str
    mach: float
    altitude: float
    eas: float

    @property
    def q(self) -> float:
        return 0.5 * atm.RHO0 * self.eas ** 2


class _RestrainedAeroelastic:
    """Restrained static aeroelastic matrices at one Mach for a sizing vector (cached per x)."""

    def __init__(self, model: StiffnessModel, aero, support, point_xyz_D) -> None:
        self.model, self.aero = model, aero
        self.support = np.asarray(support, int)
        self.D = point_xyz_D              # (n_a, 6) rigid-body modes about the reference point
        Q = aero.Q_aa
        if not isinstance(Q, np.ndarray):
            raise MissingCapability("aeroelastic sizing constraints: the low-rank aerodynamic "
                                    "stiffness of a large structure (> 6000 a-set DoF) is not "
                                    "supported in this version")
        self.Q = np.asarray(Q)
        self._key = None

    def l_set(self, fe) -> np.ndarray:
        spc = getattr(fe, "spc_a", None)
        spc = np.zeros(0, int) if spc is None else np.asarray(spc, int).reshape(-1)
        return np.setdiff1d(np.arange(fe.K_aa.shape[0]), np.concatenate([self.support, spc]))

    def K_ll(self, x):
        key = np.asarray(x, float).tobytes()
        if self._key != key:
            fe = self.model.fe(x)
            l = self.l_set(fe)
            self._K = (fe.K_aa, l, fe.K_aa[l][:, l].toarray())
            self._key = key
        return self._K


@dataclasses.dataclass
class ControlEffectiveness:
    """``g = (1 − η) / (1 − η_min) ≤ 1`` of one control role at one point (module doc)."""

    name: str
    point: AeroPoint
    control: str
    eta_min: float
    system: _RestrainedAeroelastic
    Q_ac: np.ndarray                    # (n_a,) the control role's force column per unit q̄
    kind: str = "aileron_effectiveness"
    limit: float = 1.0

    def __post_init__(self):
        ref = self.system.aero.reference
        self._d = self.system.D[:, 3]
        self._sb = ref.area * ref.span
        self.rigid = float(-(self._d @ self.Q_ac) / self._sb)
        if not abs(self.rigid) > 0.0:
            raise SolutionError(f"{self.name}: the rigid rolling-moment derivative of "
                                f"{self.control!r} is zero")
        self._cache = (None, None)

    def effectiveness(self, x, gradient: bool = False):
        """η (and ∂η/∂x (n,) with ``gradient``, else None); the factorisation of A is kept
        for the adjoint solve at the same x."""
        key = np.asarray(x, float).tobytes()
        if self._cache[0] != key:
            K_aa, l, K = self.system.K_ll(x)
            q, Q = self.point.q, self.system.Q
            A = K - q * Q[np.ix_(l, l)]
            try:
                lu = la.lu_factor(A, check_finite=True)
            except (ValueError, la.LinAlgError) as exc:
                raise SolutionError(f"{self.name}: K_ll − q̄ Q_ll singular at q̄ = {q:.0f} Pa "
                                    f"({exc})") from None
            u = la.lu_solve(lu, q * self.Q_ac[l])
            w = Q[:, l].T @ self._d
            cl = float(-(self._d @ self.Q_ac + w @ u) / self._sb)
            self._cache = (key, {"eta": cl / self.rigid, "lu": lu, "u": u, "w": w, "l": l,
                                 "n_a": K_aa.shape[0], "grad": None})
        c = self._cache[1]
        if gradient and c["grad"] is None:
            psi = la.lu_solve(c["lu"], c["w"], trans=1)
            U, P = np.zeros((c["n_a"], 1)), np.zeros((c["n_a"], 1))
            U[c["l"], 0], P[c["l"], 0] = c["u"], psi
            d = self.system.model.stiffness_forms(x, P, U)[:, 0]
            c["grad"] = d / (self._sb * self.rigid)
        return c["eta"], c["grad"]

    def value(self, x) -> float:
        return (1.0 - self.effectiveness(x)[0]) / (1.0 - self.eta_min)

    def gradient(self, x) -> np.ndarray:
        return -self.effectiveness(x, True)[1] / (1.0 - self.eta_min)


@dataclasses.dataclass
class DivergenceMargin:
    """``g = margin · V_D / V_div ≤ 1`` of the restrained aircraft at one Mach."""

    name: str
    point: AeroPoint
    margin: float
    system: _RestrainedAeroelastic
    kind: str = "divergence"
    limit: float = 1.0

    def __post_init__(self):
        self._cache = (None, None)

    def divergence(self, x):
        """(q̄_D, w, v, l) with the left/right eigenvectors on the l-set (None: none)."""
        key = np.asarray(x, float).tobytes()
        if self._cache[0] == key:
            return self._cache[1]
        _, l, K = self.system.K_ll(x)
        Q = self.system.Q[np.ix_(l, l)]
        real = _largest_positive_real(Q, K)
        if not len(real):
            out = (math.inf, None, None, l)
        else:
            lm = float(real.max())
            out = (1.0 / lm,) + _pencil_vectors(Q, K, lm) + (l,)
        self._cache = (key, out)
        return out

    def speed(self, x) -> float:
        q = self.divergence(x)[0]
        return math.sqrt(2.0 * q / atm.RHO0) if math.isfinite(q) else math.inf

    def value(self, x) -> float:
        return self.margin * self.point.eas / self.speed(x)

    def gradient(self, x) -> np.ndarray:
        q, w, v, l = self.divergence(x)
        if not math.isfinite(q):
            return np.zeros(len(x))
        n_a = self.system.model.fe(x).K_aa.shape[0]
        _, _, K = self.system.K_ll(x)
        W, Vv = np.zeros((n_a, 1)), np.zeros((n_a, 1))
        W[l, 0], Vv[l, 0] = w, v
        dq = q * self.system.model.stiffness_forms(x, W, Vv)[:, 0] / float(w @ K @ v)
        return -self.value(x) / (2.0 * q) * dq


def _largest_positive_real(Q, K, k: int = 24) -> np.ndarray:
    """Real positive eigenvalues λ of ``Q v = λ K v`` containing the largest one.

    ARPACK (implicitly restarted Arnoldi) on ``K⁻¹Q`` for the k eigenvalues of largest
    magnitude: a positive real λ among them is the largest positive real one (a larger
    one would have a larger magnitude); if there is none, the dense QZ decomposition of
    the pencil decides (as :func:`loadsfw.aeroelastic.flutter.divergence`)."""
    import scipy.sparse.linalg as spla

    def keep(lam):
        lam = lam[np.isfinite(lam)]
        if not len(lam):
            return np.zeros(0)
        return lam[(np.abs(lam.imag) <= 1e-8 * np.abs(lam).max()) & (lam.real > 0)].real

    n = len(K)
    if n > k + 2:
        cho = la.cho_factor(K)
        op = spla.LinearOperator((n, n), matvec=lambda v: la.cho_solve(cho, Q @ v),
                                 dtype=float)
        try:
            lam = spla.eigs(op, k=k, which="LM", return_eigenvectors=False, tol=0.0)
            real = keep(lam)
            if len(real):
                return real
        except spla.ArpackNoConvergence:
            pass
    return keep(la.eigvals(Q, K))


def _pencil_vectors(Q, K, lam, iterations: int = 3):
    """Right v and left w null vectors of ``Q − λK`` (λ a simple real eigenvalue) by
    inverse iteration with a shift next to λ."""
    n = len(K)
    shift = lam * (1.0 + 1e-10)
    lu = la.lu_factor(Q - shift * K)
    rng = np.random.default_rng(0)
    v, w = rng.standard_normal(n), rng.standard_normal(n)
    for _ in range(iterations):
        v = la.lu_solve(lu, K @ v)
        v /= np.linalg.norm(v)
        w = la.lu_solve(lu, K.T @ w, trans=1)
        w /= np.linalg.norm(w)
    return w, v
