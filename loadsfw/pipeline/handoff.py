"""The results hand-off at the end of a run: the final masses, the critical load cases
(nodal loads on the LRA, cut loads at the stations) and the sized structure of the final
sizing state (:class:`SizedStructure`: per component segment, regions in CS eta with
their skin, web, cap and stringer values, which the structural model gives through its
optional ``StructuralModel.sized_structure``) given back to the aircraft's reader, which
writes them in the input's own format (a CPACS copy with flightLoadCases, skin cells and
split spars: docs/cpacs.md)."""
from __future__ import annotations

import numpy as np

from ..contracts import HandOffCase, ResultsHandOff, StructuralModel
from ..contracts.sized import SizedHandOff, SizedRegion, SizedStructure, SizedSurface
from ..errors import InputError, MissingCapability

#: the sized-structure types, defined in the contracts (re-exported where they were)
__all__ = ["SizedHandOff", "SizedRegion", "SizedStructure", "SizedSurface", "final_sizing",
           "gather", "sized_structure", "snapshot_loads"]


def snapshot_loads(store, result, snapshot: str) -> np.ndarray:
    """The net nodal loads P_a (6 n_a,) of a case result at a snapshot (``"static"``, or
    ``"t=…"`` of a time history: the stored time step nearest to it)."""
    P = np.asarray(store.arrays.read(result.h5_file, result.h5_path + "/P_a"))
    if not snapshot.startswith("t="):
        return P[0]
    t = np.asarray(store.arrays.read(result.h5_file, result.h5_path + "/time"))
    return P[int(np.argmin(np.abs(t - float(snapshot[2:]))))]


def gather(store, run_id: int, index: int, lra, stations, structure=None,
           aircraft=None) -> ResultsHandOff:
    """The hand-off of iteration ``index`` from the store (masses of its sizing result)
    with the sized structure of the run's final sizing state (:func:`final_sizing`,
    :func:`sized_structure`). ``structure`` (the StructuralModel) and ``aircraft`` are
    rebuilt from the run's stored config and hashed input files when not given."""
    its = {i.index: i for i in store.iterations(run_id)}
    masses = dict(its[index].masses) if index in its else {}
    info = {c.name: c for c in store.load_cases(run_id, index)}
    results = {r.name: r for r in store.results(run_id, index)}
    cut = store.cut_loads(run_id, index)
    row_of = {(n, s): k for k, (n, s) in enumerate(zip(cut.case_names, cut.snapshots))}
    col = [cut.station_names.index(s.name) for s in stations]
    reasons: dict[tuple[str, str], list[str]] = {}
    for c in store.critical_cases(run_id, index):
        reasons.setdefault((c.case, c.snapshot), []).append(c.reason or "")
    cases = []
    for (name, snap), why in reasons.items():
        r, lc = results.get(name), info.get(name)
        if r is None or r.h5_file is None or lc is None:
            continue
        cuts = cut.values[row_of[(name, snap)]][col] if (name, snap) in row_of else \
            np.full((len(stations), 6), np.nan)
        cases.append(HandOffCase(name, snap, lc.mass_case or "", lc.altitude or 0.0,
                                 lc.mach or 0.0, lc.nz if lc.nz is not None else 1.0,
                                 snapshot_loads(store, r, snap), cuts,
                                 tuple(sorted(set(why)))))
    return SizedHandOff(masses, lra, tuple(stations), tuple(cases),
                        structure=_structure_of(store, run_id, index, structure, aircraft))


def _structure_of(store, run_id, index, structure, aircraft):
    sizing = final_sizing(store, run_id, index)
    if sizing is None:
        return None
    if structure is None or aircraft is None:
        from ..report.source import Inputs, InputsUnavailable
        try:
            stages = Inputs.of(store.run(run_id)).stages
        except InputsUnavailable as exc:
            raise InputError(f"run {run_id}: the sized structure needs the run's inputs: "
                             f"{exc}") from None
        structure, aircraft = stages.structure, stages.aircraft
    try:
        return sized_structure(structure, aircraft, sizing)
    except MissingCapability as exc:       # another structural model: masses and loads only
        return SizedStructure(getattr(structure, "name", "?"), (), (str(exc),))


# ------------------------------------------------------------------ the sized structure
def sized_structure(structure, aircraft, sizing) -> SizedStructure:
    """The sized wingbox of ``sizing`` as CS regions: the structural model's own
    ``sized_structure(aircraft, sizing)`` (the optional method of
    :class:`~loadsfw.contracts.StructuralModel`; box-beam ``plugins/beam/sized.py``,
    shell-wingbox ``plugins/shell_wingbox/sized.py``). A model without it raises
    MissingCapability naming the model; a sizing that is not the model's raises InputError
    naming the variable."""
    make = getattr(structure, "sized_structure", None)
    if make is None:            # not derived from the contract: the contract's default
        return StructuralModel.sized_structure(structure, aircraft, sizing)
    return make(aircraft, sizing)


def final_sizing(store, run_id: int, index: int):
    """The sizing state the run ends with: the sizing result of iteration ``index``
    (stored as state ``index + 1``), else the state iteration ``index`` ran with; None
    when none is stored."""
    from ..contracts import SizingState
    for k in (index + 1, index):
        s = store.sizing(run_id, k)
        if s is not None and len(s.names):
            return SizingState(tuple(s.names), s.values, s.lower, s.upper,
                               tuple(c or "" for c in s.components),
                               tuple(r or "" for r in s.regions),
                               tuple(u or "" for u in s.units))
    return None
