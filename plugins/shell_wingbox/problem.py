"""The shell regions' sizing problem as functions of x (:class:`ShellSizingProblem`, the
interface of :class:`loadsfw.sizing.BoxSizingProblem`) and the linear mass and fuselage
terms of :func:`.sizing.shell_sizing_problem` (the pairs and their ratios:
:mod:`.ratios`; the constraint definitions: the module docstring of :mod:`.sizing`)."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from loadsfw.plugins.sizing.boxbeam import fuselage_block
from loadsfw.sizing.constraints import ks_aggregate
from loadsfw.sizing.problem import ConstraintSet

from .ratios import pair_values


class ShellSizingProblem:
    """Constraints and mass of the shell regions as functions of x (module docstring);
    the interface of :class:`loadsfw.sizing.BoxSizingProblem` (``n``, ``c``,
    ``stations``, :meth:`mass`, :meth:`evaluate`)."""

    def __init__(self, pairs: dict, keys: list, cases: list, c, mass0: float,
                 stations, exponent_buckling: float, blocks=()) -> None:
        self.p = pairs
        self.keys = keys                      # constraint group -> (station, kind, part)
        self.cases = cases                    # constraint group -> case names of the rows
        self.c = np.asarray(c, float)
        self.n = len(self.c)
        self.mass0 = float(mass0)
        self.stations = list(stations)
        self.exponent_buckling = float(exponent_buckling)
        #: further constraint blocks over x (``evaluate(x, aggregate, ks_rho)``), e.g. the
        #: fuselage shell (:class:`loadsfw.sizing.fuselage.FuselageStations`)
        self.blocks = list(blocks)

    def mass(self, x) -> float:
        return self.mass0 + float(self.c @ np.asarray(x, float))

    def reanalyse(self, x) -> "ShellSizingProblem":
        """The same loads on the full model re-analysed at x (the held stress resultants
        of that analysis; mass vectors, free set and further blocks unchanged):
        :func:`loadsfw.sizing.fully_stressed` with ``reanalyses``."""
        new = self._rebuild(np.asarray(x, float))
        new.blocks = list(self.blocks)          # with blocks added after construction
        return new

    # ------------------------------------------------------------------ pair values
    def _pairs(self, x):
        return pair_values(self.p, x)[:7]

    def evaluate(self, x, aggregate: str | None = None, ks_rho: float = 50.0,
                 per_point: bool = False) -> ConstraintSet:
        """All constraints at x (``per_point`` has no effect: one constraint per part);
        ``aggregate="station"``: one KS envelope per station. The blocks' rows follow."""
        cs = self._shell_rows(x, aggregate, ks_rho)
        if not self.blocks:
            return cs
        return ConstraintSet.concatenate([cs] + [b.evaluate(x, aggregate, ks_rho)
                                                 for b in self.blocks])

    def _shell_rows(self, x, aggregate, ks_rho) -> ConstraintSet:
        grp, g, it, dt, ia, da, row = self._pairs(x)
        keep = grp >= 0
        grp, g, it, dt, ia, da, row = (a[keep] for a in (grp, g, it, dt, ia, da, row))
        order = np.lexsort((-g, grp))
        first = order[np.r_[0, np.nonzero(np.diff(grp[order]))[0] + 1]] if len(order) \
            else np.zeros(0, int)
        gid = grp[first]
        gv = g[first]
        r_, c_, v_ = [], [], []
        for k, (var, d) in enumerate(((it, dt), (ia, da))):
            w = var[first] >= 0
            r_.append(np.nonzero(w)[0])
            c_.append(var[first][w])
            v_.append(d[first][w])
        G = sp.coo_array((np.concatenate(v_), (np.concatenate(r_), np.concatenate(c_))),
                         shape=(len(gid), self.n)).tocsr()
        G.sum_duplicates()
        keys = [self.keys[i] for i in gid]
        cases = tuple(self.cases[i][row[f]] for i, f in zip(gid, first))
        owner = np.array([self.p_owner[i] for i in gid], int)
        expo = np.array([self.exponent_buckling if k[1] in ("skin_buckling", "web_buckling")
                         else 1.0 for k in keys])       # plate buckling g ∝ t⁻³, else ∝ 1/x
        # Farrar, owned by the stringer area A: g ∝ 1/(t + A/b), the local exponent
        # η = −g / (A ∂g/∂A) = t̄ b / A (a Newton step on ln g; 1 if A carried it all)
        # rib crushing (owned by the rib web, g a function of its thickness alone): the
        # same local exponent, a Newton step on ln g (1 on the von Mises branch, 1/3 …
        # 1/6 on the buckling interaction R_c + R_s²)
        pan = np.nonzero(np.isin([k[1] for k in keys], ("panel_buckling", "rib_crushing"))
                         & (owner >= 0) & (gv > 0))[0]
        if len(pan):
            d_own = np.asarray(G[pan, owner[pan]]).ravel()
            x_own = np.asarray(x, float)[owner[pan]]
            ok = d_own < 0
            expo[pan[ok]] = -gv[pan[ok]] / (x_own[ok] * d_own[ok])
        st, kind, part = (tuple(k[j] for k in keys) for j in range(3))
        if aggregate == "station":
            gs, Gs, sts, cs_ = [], [], [], []
            Gd = G.toarray()
            for name in dict.fromkeys(st):
                m = np.array([s == name for s in st])
                ks, kg = ks_aggregate(gv[m], Gd[m], ks_rho)
                gs.append(ks)
                Gs.append(kg)
                sts.append(name)
                cs_.append(np.array(cases, dtype=object)[m][int(np.argmax(gv[m]))])
            n = len(gs)
            return ConstraintSet(np.array(gs), sp.csr_array(np.array(Gs).reshape(n, self.n)),
                                 tuple(sts), ("ks",) * n, ("all",) * n, tuple(cs_),
                                 -np.ones(n, int), np.ones(n))
        return ConstraintSet(gv, G, st, kind, part, cases, owner, expo)


def _component_mass(model, task, geo, keep, shells, c_shell) -> dict:
    """{component: (c (n,), m0)} with the mass linear in x: the shell surfaces' elements
    (``c_shell``: ρ t A of the quads, ρ A ℓ of the beams, both sides) and the box-beam
    elements of the other components (the box-beam element mass jacobian, its variables
    at their place in the shell state)."""
    aircraft = task.aircraft
    x = np.asarray(task.sizing.values, float)
    n = len(x)
    _, _, bb_state, _ = model._split(aircraft, task.sizing)
    J = model.beam.element_jacobian(aircraft, bb_state)["mass"]
    length = np.linalg.norm(geo.xyz_g[geo.conn[:, 1]] - geo.xyz_g[geo.conn[:, 0]], axis=1)
    shell_comp = {geo.surfaces[sh.surface].component for sh in shells}
    comp = {}
    for name, mass in task.fe.component_mass.items():
        if name in shell_comp:
            cv = c_shell
        else:
            sel = np.array([c == name for c in geo.comp_e], float) * length
            cv = np.zeros(n)
            cv[:len(keep)] = np.asarray(J.T @ sel).ravel()[keep]
        comp[name] = (cv, float(mass) - float(cv @ x))
    return comp


def _fuselage(task, opts, geo, keep, n):
    """The box-beam sizer's fuselage block (:func:`loadsfw.plugins.sizing.boxbeam.
    fuselage_block`) over the shell state's fuselage variables (the box-beam ones, kept
    at their place), or None (option ``fuselage`` off, no fuselage or no loads)."""
    if geo.fuselage is None or not getattr(opts, "fuselage", False):
        return None
    at = {int(j): i for i, j in enumerate(keep)}
    f_index = np.full(len(geo.fuselage.nodes), -1)
    for lab, i, sl in geo.layout.slices:
        if lab == "fuselage" and int(sl.start) in at:
            f_index[i] = at[int(sl.start)]
    return fuselage_block(task, opts, geo.fuselage.nodes, geo.fuselage.polygons, f_index,
                          geo.fuselage_material, n)
