"""The sizing problem: constraints g(x) ≤ 1 of many box stations, their Jacobian and the
structural mass, as functions of the global sizing vector x.

A :class:`StationBox` is one cut: its wingbox (geometry, materials), where the box's
section variables come from in x (``sec = base + scale · x[index]``, index −1: fixed at
``base``), its ultimate cut loads in the analysis frame (x outboard, origin at the LRA
node) and its allowables / buckling geometry. :class:`BoxSizingProblem` groups the
stations by spar count and evaluates each group vectorised
(:func:`loadsfw.sizing.constraints.evaluate`). Further constraint blocks over the same x
(``blocks``: e.g. the fuselage shell, :class:`loadsfw.sizing.fuselage.FuselageStations`,
any object with ``evaluate(x, aggregate, ks_rho) → ConstraintSet``) are appended.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from loadsfw.sections import BoxSection

from .boxstress import BoxBatch, BoxTopology
from .constraints import KINDS, BatchParameters, evaluate, ks_aggregate


@dataclasses.dataclass(frozen=True)
class Allowables:
    """Tension / compression allowables of a material [Pa] and its Poisson's ratio."""

    tension: float
    compression: float
    nu: float = 0.33


@dataclasses.dataclass(frozen=True, eq=False)
class StationBox:
    """One sizing station (see module docstring).

    Attributes
    ----------
    name : str -- monitoring station name.
    box : BoxSection -- geometry in section coordinates and materials (its sizing values
        are not used).
    origin : (2,) m -- the LRA node in section coordinates.
    flip : bool -- the analysis frame's y is the section's −y (the right-handed frame with
        x outboard has y forward on a right wing).
    index : (V,) int -- position of each section variable in x (−1: fixed).
    scale, base : (V,) -- sec = base + scale · x[index].
    loads : (R, 6) -- ultimate cut loads in the analysis frame (Fx Fy Fz Mx My Mz).
    cases : (R,) str -- load case name of each row (the governing one is reported).
    allow : dict part -> Allowables for ``skin_upper``, ``skin_lower``, ``web``,
        ``stringer``, ``cap``.
    pitch : (2,) m -- upper / lower stringer pitch; rib_pitch, stiffener_pitch : m.
    """

    name: str
    box: BoxSection
    origin: np.ndarray
    flip: bool
    index: np.ndarray
    scale: np.ndarray
    base: np.ndarray
    loads: np.ndarray
    cases: tuple
    allow: dict
    pitch: np.ndarray
    rib_pitch: float
    stiffener_pitch: float


@dataclasses.dataclass(frozen=True)
class ConstraintSet:
    """Values ``g (m,)`` and Jacobian ``G (m, n)`` (CSR) of the constraints, with per
    constraint: station, kind, part, governing case, owning variable (−1 none) and the
    resizing exponent of the fully-stressed update."""

    g: np.ndarray
    G: sp.csr_array
    station: tuple
    kind: tuple
    part: tuple
    case: tuple
    owner: np.ndarray
    exponent: np.ndarray

    @property
    def names(self) -> tuple:
        return tuple(f"{k}/{s}/{p}" for s, k, p in zip(self.station, self.kind, self.part))

    @classmethod
    def concatenate(cls, sets) -> "ConstraintSet":
        """The rows of several sets over the same x, in order."""
        sets = list(sets)
        if len(sets) == 1:
            return sets[0]
        return cls(np.concatenate([c.g for c in sets]),
                   sp.vstack([c.G for c in sets], format="csr"),
                   sum((c.station for c in sets), ()), sum((c.kind for c in sets), ()),
                   sum((c.part for c in sets), ()), sum((c.case for c in sets), ()),
                   np.concatenate([c.owner for c in sets]).astype(int),
                   np.concatenate([c.exponent for c in sets]))


class BoxSizingProblem:
    """Constraints and mass of a set of box stations as functions of x (n,).

    Parameters
    ----------
    stations : StationBox list.
    mass_vector : (n,) kg per unit of each variable (mass = mass0 + c · x).
    mass0 : kg -- the part of the mass that does not depend on x.
    kinds : constraint kinds to evaluate (:data:`~loadsfw.sizing.constraints.KINDS`).
    n_points : evaluation points per wall; k_c, farrar : see BatchParameters.
    blocks : further constraint blocks over x (module docstring), e.g. the fuselage.
    """

    def __init__(self, stations: Sequence[StationBox], mass_vector, mass0: float = 0.0,
                 kinds=KINDS, n_points: int = 5, k_c: float = 4.0, farrar: float = 0.81,
                 exponent_buckling: float = 1.0 / 3.0, chunk: int = 1024,
                 blocks: Sequence = ()) -> None:
        self.stations = list(stations)
        self.blocks = list(blocks)
        self.c = np.asarray(mass_vector, float)
        self.mass0 = float(mass0)
        self.n = len(self.c)
        self.kinds = tuple(kinds)
        self.n_points, self.chunk = int(n_points), int(chunk)
        self.exponent_buckling = float(exponent_buckling)
        groups: dict[int, list[int]] = {}
        for i, s in enumerate(self.stations):
            groups.setdefault(s.box.n_spars, []).append(i)
        self.groups = []
        for ns, members in sorted(groups.items()):
            self.groups.append(self._group(ns, members, k_c, farrar))

    # ------------------------------------------------------------------ setup
    def _group(self, ns, members, k_c, farrar):
        tp = BoxTopology.of(ns)
        nb = ns - 1
        st = [self.stations[i] for i in members]
        nodes, Ew, Gw, Es, Ec = [], [], [], [], []
        prm = {k: [] for k in ("Ft_wall", "Fc_wall", "Ft_str", "Fc_str", "Ft_cap", "Fc_cap",
                               "nu_wall", "pitch", "rib_pitch", "stiffener_pitch")}
        for s in st:
            b, m = s.box, s.box.materials
            P = np.concatenate([np.column_stack([b.y, b.z_upper]),
                                np.column_stack([b.y, b.z_lower])]) - s.origin
            if s.flip:
                P[:, 0] = -P[:, 0]
            nodes.append(P)
            parts = ["skin_upper"] * nb + ["skin_lower"] * nb + ["web"] * ns
            mats = {"skin_upper": m.skin_upper, "skin_lower": m.skin_lower, "web": m.web}
            Ew.append([mats[p].E for p in parts])
            Gw.append([mats[p].G for p in parts])
            Es.append([m.stringer.E] * (2 * nb) + [0.0] * ns)
            Ec.append(m.cap.E)
            prm["Ft_wall"].append([s.allow[p].tension for p in parts])
            prm["Fc_wall"].append([s.allow[p].compression for p in parts])
            prm["nu_wall"].append([s.allow[p].nu for p in parts])
            prm["Ft_str"].append([s.allow["stringer"].tension] * len(parts))
            prm["Fc_str"].append([s.allow["stringer"].compression] * len(parts))
            prm["Ft_cap"].append(s.allow["cap"].tension)
            prm["Fc_cap"].append(s.allow["cap"].compression)
            prm["pitch"].append([s.pitch[0]] * nb + [s.pitch[1]] * nb + [1.0] * ns)
            prm["rib_pitch"].append(s.rib_pitch)
            prm["stiffener_pitch"].append(s.stiffener_pitch)
        batch = BoxBatch(tp, np.array(nodes), np.array(Ew), np.array(Gw), np.array(Es),
                         np.array(Ec))
        params = BatchParameters(**{k: np.array(v, float) for k, v in prm.items()},
                                 k_c=k_c, farrar=farrar)
        R = max(max(len(s.loads) for s in st), 1)
        loads = np.zeros((len(st), R, 6))
        for i, s in enumerate(st):
            loads[i, :len(s.loads)] = s.loads
        index = np.array([s.index for s in st])
        scale = np.array([s.scale for s in st])
        base = np.array([s.base for s in st])
        return {"members": members, "batch": batch, "params": params, "loads": loads,
                "index": index, "scale": scale, "base": base}

    # ------------------------------------------------------------------ evaluation
    def section_variables(self, grp, x) -> np.ndarray:
        idx = grp["index"]
        xv = np.where(idx >= 0, np.asarray(x, float)[np.maximum(idx, 0)], 0.0)
        return grp["base"] + grp["scale"] * xv

    def mass(self, x) -> float:
        """Structural mass [kg] of the sized parts (linear in x)."""
        return self.mass0 + float(self.c @ np.asarray(x, float))

    def evaluate(self, x, aggregate: str | None = None, ks_rho: float = 50.0,
                 per_point: bool = False) -> ConstraintSet:
        """All constraints at x; ``aggregate="station"`` replaces each station's
        constraints by their KS envelope (owner −1, kind ``ks``); ``per_point``: one
        constraint per wall evaluation point (see :func:`~loadsfw.sizing.constraints.evaluate`;
        the blocks' rows are the same either way). The blocks' rows follow the boxes'."""
        rows, cols, vals = [], [], []
        g_all, st_all, kind_all, part_all, case_all, own_all, exp_all = ([] for _ in range(7))
        m0 = 0
        for grp in self.groups:
            xs = self.section_variables(grp, x)
            bc = evaluate(grp["batch"], xs, grp["loads"], grp["params"], self.kinds,
                          self.n_points, self.chunk, self.exponent_buckling, per_point)
            # chain rule to x: d sec / d x = scale at index
            gradx = bc.grad * grp["scale"][:, None, :]         # (S, k, V)
            idx = grp["index"]
            S, k, V = gradx.shape
            for si, member in enumerate(grp["members"]):
                st = self.stations[member]
                ok = idx[si] >= 0
                gi = bc.g[si]
                Gi = gradx[si][:, ok]
                ci = idx[si][ok]
                # the owner of a constraint: the global variable of its section variable
                own = np.array([idx[si][lab[2]] if lab[2] >= 0 else -1 for lab in bc.labels])
                cases = tuple(st.cases[r] if r < len(st.cases) else "" for r in bc.row[si])
                if aggregate == "station":
                    ks, kg = ks_aggregate(gi, Gi, ks_rho)
                    gi, Gi = np.array([ks]), kg[None, :]
                    labels = [("ks", "all", -1, 1.0)]
                    own = np.array([-1])
                    cases = (cases[int(np.argmax(bc.g[si]))],)
                else:
                    labels = bc.labels
                n_k = len(gi)
                r_, c_ = np.nonzero(Gi)
                rows.append(m0 + r_)
                cols.append(ci[c_])
                vals.append(Gi[r_, c_])
                g_all.append(gi)
                st_all += [st.name] * n_k
                kind_all += [lab[0] for lab in labels]
                part_all += [lab[1] for lab in labels]
                case_all += list(cases)
                own_all.append(own)
                exp_all.append([lab[3] for lab in labels])
                m0 += n_k
        G = sp.coo_array((np.concatenate(vals) if vals else np.zeros(0),
                          (np.concatenate(rows) if rows else np.zeros(0, int),
                           np.concatenate(cols) if cols else np.zeros(0, int))),
                         shape=(m0, self.n)).tocsr()
        G.sum_duplicates()
        boxes = ConstraintSet(np.concatenate(g_all) if g_all else np.zeros(0), G,
                              tuple(st_all), tuple(kind_all), tuple(part_all), tuple(case_all),
                              np.concatenate(own_all).astype(int) if own_all else np.zeros(0, int),
                              np.concatenate(exp_all) if exp_all else np.zeros(0))
        return ConstraintSet.concatenate([boxes] + [b.evaluate(x, aggregate=aggregate,
                                                               ks_rho=ks_rho)
                                                    for b in self.blocks])
