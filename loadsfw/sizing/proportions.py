"""Stiffened-cover proportions: the stringer-to-skin area ratio of every cover panel.

The cover constraints of both sizers (skin plate buckling between stringers, Farrar's
stiffened panel) take the stringers as panel breakers of an efficient skin–stringer
panel, but no stress constraint asks the stringers to exist: where the skin alone carries
the load, stress-ratio resizing and the SQP thin the stringers to their minimum area and
leave a skin "stiffened" by stringers that are not there. The **stiffening ratio**
``A / (b t)`` (stringer area A, pitch b, skin thickness t) is therefore bounded below by a
design rule:

    ``g = r b t / A ≤ 1``,   ``∂g/∂t = g / t``,   ``∂g/∂A = −g / A``,

owned by the stringer area (resizing exponent 1: one fully-stressed step sets A = r b t).
Practice: Farrar's efficiency F = 0.81 is that of the optimum Z-stiffened panel, whose
stringer-to-skin area ratio is about 1.5 (Farrar 1949; Niu, *Airframe Structural Design*,
ch. 14); preliminary design takes 0.5 and more. Option ``stringer_skin_ratio`` of the
sizers (0: off)."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp


class StiffeningRatio:
    """The rows ``r b t / A ≤ 1`` of the pairs (stringer variable, skin variable, pitch)."""

    def __init__(self, i_str, i_skin, pitch, ratio: float, names, n: int) -> None:
        self.i_str = np.asarray(i_str, int)
        self.i_skin = np.asarray(i_skin, int)
        self.pitch = np.asarray(pitch, float)
        if not (len(self.i_str) == len(self.i_skin) == len(self.pitch)):
            raise ValueError("StiffeningRatio: pairs differ in length")
        if np.any(self.pitch <= 0) or ratio <= 0:
            raise ValueError("StiffeningRatio: pitch and ratio must be positive")
        self.ratio = float(ratio)
        self.n = int(n)
        names = list(names)
        # "<label>/<cover>_stringers/bK/<region>" → station "<label>/<region>", part
        # "<cover>_stringers/bK" (constraint "stiffening_ratio/wing/s03/upper_stringers/b0")
        split = [names[i].split("/") for i in self.i_str]
        self.station = tuple("/".join([p[0], p[-1]]) for p in split)
        self.part = tuple("/".join(p[1:-1]) for p in split)

    @property
    def index(self) -> np.ndarray:
        """The variables the rows own (the stringer areas)."""
        return self.i_str

    def link(self, x) -> np.ndarray:
        """x with every stringer area raised to ``r b t`` of its skin (the fully-stressed
        update applies it after each pass: the stringers follow the skins' new values)."""
        x = np.array(x, float)
        x[self.i_str] = np.maximum(x[self.i_str], self.ratio * self.pitch * x[self.i_skin])
        return x

    def evaluate(self, x, aggregate: str | None = None, ks_rho: float = 50.0):
        """The rows at x (:class:`~loadsfw.sizing.problem.ConstraintSet`, kind
        ``stiffening_ratio``; one row per pair also with ``aggregate``: they are few and
        linear in 1/A)."""
        from .problem import ConstraintSet
        x = np.asarray(x, float)
        t, A = x[self.i_skin], x[self.i_str]
        g = self.ratio * self.pitch * t / A
        m = len(g)
        rows = np.r_[np.arange(m), np.arange(m)]
        G = sp.csr_array((np.r_[g / t, -g / A], (rows, np.r_[self.i_skin, self.i_str])),
                         shape=(m, self.n))
        return ConstraintSet(g, G, self.station, ("stiffening_ratio",) * m, self.part,
                             ("",) * m, self.i_str.copy(), np.ones(m))


def pairs_by_name(names, pitch_of: dict) -> tuple:
    """(i_str, i_skin, pitch) of the state ``names`` whose stringer variable
    ``<label>/<cover>_stringers/<cell>/<region>`` has a skin variable
    ``<label>/<cover>_skin/<cell>/<region>`` and a pitch in ``pitch_of`` (by stringer
    name)."""
    at = {nm: i for i, nm in enumerate(names)}
    i_str, i_skin, pitch = [], [], []
    for nm, p in pitch_of.items():
        skin = nm.replace("_stringers/", "_skin/")
        if nm in at and skin in at:
            i_str.append(at[nm])
            i_skin.append(at[skin])
            pitch.append(float(p))
    return np.array(i_str, int), np.array(i_skin, int), np.array(pitch, float)
