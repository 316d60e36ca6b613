"""Interpolation of the tabulated generalised aerodynamic matrix Q_hh(k) of one Mach number.

Convention (fixed for the whole package): the generalised aerodynamic force of harmonic
modal motion ``h e^{iωt}`` is ``f = q̄ Q_hh(k) h`` with the reduced frequency
``k = ω (c_ref/2) / V``.

Interpolation (Rodden & Johnson, *MSC Nastran Aeroelastic Analysis User's Guide*, §2.6 use
linear or surface-spline interpolation in k; here):

* ``"cubic"`` (default): :class:`scipy.interpolate.CubicSpline` (not-a-knot) through the
  sorted table, separately on the real and the imaginary parts;
* ``"linear"``: piecewise linear, real and imaginary parts separately.

Outside the table:

* above ``k_max``: linear extrapolation with the end slope of the interpolant (never the
  cubic polynomial, which runs away);
* below ``k_min`` when the table does not start at k = 0: ``Q^R`` and ``Q^I/k`` are held
  at their ``k_min`` values (``Q ≈ Q0 + i k Q1`` for small k).

The p-k method needs ``Q^I(k)/k``; at ``k → 0`` it tends to ``dQ^I/dk(0)``. Below
``k_floor`` (default ``1e-6 · k_max``) the quotient is replaced by the derivative of the
interpolant of ``Q^I`` at ``k`` (the exact limit for a table that includes k = 0 with
``Q^I(0) = 0``), so aerodynamic lag roots and real roots (ω → 0) stay finite.
"""
from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from loadsfw.errors import SolutionError

from .checks import finite

KINDS = ("cubic", "linear")


class GafInterpolator:
    """``Q_hh(k)`` from a table ``k_table`` (n_k,), ``Q_table`` (n_k, n, n) complex.

    Parameters
    ----------
    k_table : (n_k,) reduced frequencies ≥ 0, distinct (any order; sorted here)
    Q_table : (n_k, n, n) complex, per unit dynamic pressure
    kind : ``"cubic"`` (default) or ``"linear"``
    k_floor : below it ``Q^I/k`` is taken as ``dQ^I/dk`` (default ``1e-6 · max(k_table)``)
    """

    def __init__(self, k_table, Q_table, kind: str = "cubic", k_floor: float | None = None):
        if kind not in KINDS:
            raise SolutionError(f"interpolation: expected one of {KINDS}, got {kind!r}")
        k = finite("k_table", k_table).astype(float)
        q = finite("Q_table", Q_table).astype(complex)
        if k.ndim != 1 or q.ndim != 3 or q.shape[0] != k.shape[0] or q.shape[1] != q.shape[2]:
            raise SolutionError(f"k_table, Q_table: expected shapes (n_k,), (n_k, n, n); got "
                                f"{k.shape}, {q.shape}")
        if np.any(k < 0.0):
            raise SolutionError(f"k_table: reduced frequencies must be >= 0, got {k.min():g}")
        order = np.argsort(k)
        k, q = k[order], q[order]
        if np.any(np.diff(k) <= 0.0):
            raise SolutionError("k_table: the reduced frequencies must be distinct")
        need = 4 if kind == "cubic" else 2
        if k.size < need:
            raise SolutionError(f"k_table: {kind} interpolation needs at least {need} values, "
                                f"got {k.size}")
        self.kind = kind
        self.k_table = k
        self.n = q.shape[1]
        self.k_min, self.k_max = float(k[0]), float(k[-1])
        self.k_floor = 1e-6 * self.k_max if k_floor is None else float(k_floor)
        self._re, self._im = q.real, q.imag
        both = np.stack([self._re, self._im], axis=1)             # (n_k, 2, n, n)
        if kind == "cubic":
            self._spl = CubicSpline(k, both, axis=0)
            slope = self._spl(self.k_max, 1)
        else:
            slope = (both[-1] - both[-2]) / (k[-1] - k[-2])
        self._both = both
        self._slope_end = slope                                    # (2, n, n)

    # -- inside the table --------------------------------------------------------------
    def _inside(self, k: np.ndarray, deriv: int = 0) -> np.ndarray:
        """Real and imaginary parts (len(k), 2, n, n) for k inside the table."""
        if self.kind == "cubic":
            return self._spl(k, deriv)
        kt = self.k_table
        idx = np.clip(np.searchsorted(kt, k, side="right") - 1, 0, kt.size - 2)
        dk = (kt[idx + 1] - kt[idx])[:, None, None, None]
        lo, hi = self._both[idx], self._both[idx + 1]
        if deriv:
            return (hi - lo) / dk
        t = (k - kt[idx])[:, None, None, None] / dk
        return lo + t * (hi - lo)

    def _parts(self, k: np.ndarray) -> np.ndarray:
        """Interpolated (len(k), 2, n, n), linearly extrapolated above k_max."""
        val = self._inside(np.clip(k, self.k_min, self.k_max))
        above = k > self.k_max
        if np.any(above):
            val[above] = self._both[-1] + (k[above] - self.k_max)[:, None, None, None] \
                * self._slope_end
        return val

    def __call__(self, k) -> np.ndarray:
        """Complex Q_hh at k: shape (n, n) for a scalar, (len(k), n, n) for an array."""
        kk = np.atleast_1d(np.asarray(k, float))
        re, im_over_k = self.real_and_imag_over_k(kk)
        q = re + 1j * im_over_k * kk[:, None, None]
        return q[0] if np.ndim(k) == 0 else q

    def real_and_imag_over_k(self, k) -> tuple[np.ndarray, np.ndarray]:
        """``(Q^R(k), Q^I(k)/k)`` for 1-D ``k``, each (len(k), n, n), with the small-k
        treatment of the module docstring."""
        k = np.atleast_1d(np.asarray(k, float))
        both = self._parts(k)
        re, im = both[:, 0], both[:, 1]
        safe = np.where(k > 0.0, k, 1.0)[:, None, None]
        im_over_k = im / safe
        low = k < self.k_min
        if np.any(low) and self.k_min > 0.0:                       # table starts above 0
            re[low] = self._both[0, 0]
            im_over_k[low] = self._both[0, 1] / self.k_min
        tiny = (k < self.k_floor) & ~low
        if np.any(tiny):                                            # k → 0: dQ^I/dk
            im_over_k[tiny] = self._inside(k[tiny], deriv=1)[:, 1]
        return re, im_over_k

    def derivative(self, k) -> tuple[np.ndarray, np.ndarray]:
        """``(dQ^R/dk, d(Q^I/k)/dk)`` for 1-D ``k``, each (len(k), n, n): the exact
        derivatives of :meth:`real_and_imag_over_k` (the interpolant's derivative inside
        the table, the end slope above it, 0 where the values are held below a table
        that starts above 0, the second derivative of Q^I where Q^I/k is taken as
        dQ^I/dk below ``k_floor``). Used by the flutter-speed sensitivities
        (:mod:`loadsfw.sizing.aeroelastic_flutter`)."""
        k = np.atleast_1d(np.asarray(k, float))
        kc = np.clip(k, self.k_min, self.k_max)
        val = self._parts(k)
        slope = self._inside(kc, deriv=1)
        above = k > self.k_max
        if np.any(above):
            slope[above] = self._slope_end
        d_re, d_im = slope[:, 0], slope[:, 1]
        safe = np.where(k > 0.0, k, 1.0)[:, None, None]
        d_im_over_k = d_im / safe - val[:, 1] / safe ** 2
        low = k < self.k_min
        if np.any(low) and self.k_min > 0.0:
            d_re[low] = 0.0
            d_im_over_k[low] = 0.0
        tiny = (k < self.k_floor) & ~low
        if np.any(tiny):
            if self.kind == "cubic":
                d_im_over_k[tiny] = self._spl(k[tiny], 2)[:, 1]
            else:
                d_im_over_k[tiny] = 0.0
        return d_re, d_im_over_k
