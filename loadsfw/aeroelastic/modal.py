"""Generalised aerodynamic forces on a modal basis: Q_hh(Ma, k) from the AICs.

With the coupling matrices of :mod:`.coupling` and modes Φ (n_a, n_h)::

    Q_hh(k) = Φᵀ F_aj Q_jj(k) (W0 − i kw H) Φ,     kw = ω/V = 2k/c_ref

per unit dynamic pressure: the generalised aerodynamic force of harmonic modal motion
h e^{iωt} is q̄ Q_hh(k) h (the convention of the flutter solvers). Φᵀ F_aj, W0 Φ and H Φ
are formed once; each k costs two products with the (n_j, n_j) AIC.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from loadsfw.fe.solve import modal

from .coupling import Coupling, downwash_parts


def generalized_aero_forces(coupling: Coupling, q_jj_of_k: np.ndarray,
                            ks: Sequence[float], c_ref: float, phi: np.ndarray) -> np.ndarray:
    """Q_hh (n_k, n_h, n_h) complex per unit q̄ for the AICs ``q_jj_of_k`` (n_k, n_j, n_j)
    tabulated at the reduced frequencies ``ks`` (k = ω c_ref / 2V)."""
    phi = np.asarray(phi, float)
    F_h = np.asarray((coupling.forces().T @ phi).T)                 # (n_h, n_j)
    W0, H = downwash_parts(coupling.grid, coupling.T_motion)
    W0p, Hp = np.asarray(W0 @ phi), np.asarray(H @ phi)             # (n_j, n_h)
    out = np.empty((len(ks), phi.shape[1], phi.shape[1]), complex)
    for i, k in enumerate(ks):
        kw = 2.0 * float(k) / float(c_ref)
        out[i] = F_h @ (q_jj_of_k[i] @ (W0p - 1j * kw * Hp))
    return out


def flutter_basis(K_aa, M_aa, spc, n_modes: int, include_rigid: bool = False):
    """(Φ (n_a, n_h), ω² (n_h,), rigid (n_h,) bool) of a flutter analysis: the lowest
    ``n_modes`` elastic modes of ``K φ = ω² M φ`` (``spc`` the constrained a-set DoF, may
    be empty), preceded by the rigid-body ones when ``include_rigid`` — the basis of the
    stability plugin's flutter solver and of the flutter sizing constraint."""
    spc = np.asarray(spc if spc is not None else (), int).reshape(-1)
    m = modal(K_aa, M_aa, n_modes + 6, spc=spc if len(spc) else None)
    rigid = np.asarray(m.rigid)
    keep = np.flatnonzero(np.ones(len(m.omega2), bool) if include_rigid else ~rigid)
    keep = keep[:n_modes + (6 if include_rigid else 0)]
    return m.phi[:, keep], m.omega2[keep], rigid[keep]
