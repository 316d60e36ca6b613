"""The ``fsm`` and ``mdm`` Recovery methods.

``fsm`` (force summation): the cut loads are the resultants of the net nodal loads P_a
(aerodynamic + inertia + gravity + applied, as the solver returns them) of the nodes
outboard of each cut. ``mdm`` (mode displacement): the nodal loads are the elastic forces
K_aa u_a of the deformation the solver returns (``Response.arrays["u_a"]``); the two agree
as the modal basis grows (Rodden & Johnson, *MSC Nastran Aeroelastic Analysis User's
Guide*, section on loads; Wright & Cooper ch. 18).

For a time history the SQL rows are the dyn2stat snapshots: for every station and cut
component the time of its maximum and of its minimum, with the six correlated components
of that station at that time. A snapshot row (one time) holds the stations that peak at
that time; the other stations are NaN there (no SQL row), which keeps a gust case at
≤ 12 rows per station instead of one per time step and station.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from loadsfw.contracts import CutLoads, Recovery
from loadsfw.errors import SolutionError

from .stations import StationSpec, tree_stations, user_stations
from .summation import cut_loads, summation_matrix


@dataclasses.dataclass(frozen=True)
class RecoveryOptions:
    components: tuple[str, ...] | None = dataclasses.field(default=None, metadata={
        "doc": "components whose LRA edges get automatic stations (default: all but the retained a-set nodes of a shell wing box)"})
    automatic: bool = dataclasses.field(default=True, metadata={
        "doc": "a station on every LRA edge"})
    stations: tuple[StationSpec, ...] = dataclasses.field(default=(), metadata={
        "doc": "user-defined stations: {name, node, toward}"})


class FsmRecovery(Recovery):
    """Force summation of the net nodal loads outboard of each monitoring station."""

    name = "fsm"
    Options = RecoveryOptions

    def __init__(self, options=None) -> None:
        super().__init__(options)
        self._cache: tuple | None = None

    def stations(self, aircraft, fe):
        out = tree_stations(fe.lra, self.options.components) if self.options.automatic else []
        out += user_stations(fe.lra, self.options.stations)
        names = [s.name for s in out]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise SolutionError(f"monitoring station names are not unique: {dup}")
        return out

    def nodal_loads(self, system, response) -> np.ndarray:
        """The nodal load rows (n_t, 6 n_a) whose resultants are the cut loads."""
        return response.P_a

    def _matrix(self, system, stations):
        key = (id(system.fe), tuple(s.name for s in stations))
        if self._cache is None or self._cache[0] != key:
            self._cache = (key, summation_matrix(stations, system.fe.lra))
        return self._cache[1]

    def recover(self, system, stations, responses) -> CutLoads:
        S = self._matrix(system, stations)
        names, snaps, times, values = [], [], [], []
        for r in responses:
            v = cut_loads(S, self.nodal_loads(system, r))       # (n_t, n_s, 6)
            if r.time is None:
                for t in range(len(v)):
                    names.append(r.case)
                    snaps.append("static" if len(v) == 1 else f"row={t}")
                    times.append(np.nan)
                    values.append(v[t])
                continue
            peak = np.concatenate([v.argmax(axis=0), v.argmin(axis=0)], axis=1)  # (n_s, 12)
            for t in np.unique(peak):
                row = np.full(v.shape[1:], np.nan)
                at = np.any(peak == t, axis=1)                  # stations peaking at t
                row[at] = v[t, at]
                names.append(r.case)
                snaps.append(f"t={r.time[t]:.6f}")
                times.append(float(r.time[t]))
                values.append(row)
        return CutLoads(names, snaps, np.array(times, dtype=float),
                        [s.name for s in stations],
                        np.array(values).reshape(len(names), len(stations), 6))


class MdmRecovery(FsmRecovery):
    """Mode displacement: cut loads from the elastic nodal forces K_aa u_a."""

    name = "mdm"

    def nodal_loads(self, system, response) -> np.ndarray:
        u = response.arrays.get("u_a")
        if u is None:
            raise SolutionError(f"case {response.case}: the mdm recovery needs the "
                                f"deformation u_a, which the solver did not return")
        u = np.atleast_2d(np.asarray(u, dtype=float))
        return np.asarray(system.fe.K_aa @ u.T).T
