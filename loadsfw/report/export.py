"""``loadsfw export RUN --format cpacs|bdf|csv|hdf5``: a run's results in the formats
other tools read, from the store (and, for the CPACS copy and the sized model, from the
hashed input files, see :mod:`.source`).

* ``cpacs``: a copy of the input CPACS with the structural masses, the critical cases
  as CPACS 3.5 ``flightLoadCases`` (nodal loads on the LRA nodes and cut loads at the
  monitoring stations of the main wing; limit loads, safety factor 1.5) and the sized
  structure of the run's final sizing state (skin cells, split spars: docs/cpacs.md) —
  the aircraft reader's own hand-off writer, fed from the store.
* ``bdf``: a Nastran deck of the sized model (GRID + K/M as DMIG, large field, ten
  significant digits) with one SUBCASE and FORCE/MOMENT load set per critical case
  snapshot.
* ``csv``: a folder with ``cut_loads.csv`` (every case snapshot × station), ``envelope_1d
  .csv``, ``hulls_2d.csv`` and ``critical_cases.csv``.
* ``hdf5``: one file with the model, the cut-load table, the envelopes, the critical cases
  and their nodal loads.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..errors import InputError, MissingCapability
from .figures import COMPONENTS
from .source import InputsUnavailable, RunSource

FORMATS = ("cpacs", "bdf", "csv", "hdf5")


def _require_selection(src: RunSource, index: int) -> None:
    if not src.critical(index):
        raise InputError(f"run {src.run_id} iteration {index} has no critical cases (the run "
                         f"stopped before the selection: status {src.info.status}"
                         + (f", {src.info.message}" if src.info.message else "") + ")")


def critical_loads(src: RunSource, index: int) -> dict[str, np.ndarray]:
    """Case label → net nodal loads P_a (6 n_a,) of each critical case snapshot
    (``"case"`` for a static one, ``"case t=…"`` for a snapshot of a time history)."""
    from ..pipeline.handoff import snapshot_loads
    results = src.results(index)
    loads: dict[str, np.ndarray] = {}
    for c in src.critical(index):
        r = results.get(c.case)
        if r is None or r.h5_file is None:
            continue
        key = c.case if c.snapshot == "static" else f"{c.case} {c.snapshot}"
        if key not in loads:
            loads[key] = snapshot_loads(src.store, r, c.snapshot)
    return dict(sorted(loads.items()))


def sized_model(src: RunSource, index: int):
    """(FEModel, what it is): the model built from the sizing result of iteration
    ``index`` (the input files and the stored sizing state ``index + 1``), else the
    stored model that iteration ran with."""
    stored = src.fe(index)
    nxt = src.sizing(index + 1)
    if nxt is not None and len(nxt.names):
        try:
            inp = src.inputs
        except InputsUnavailable as exc:
            if stored is None:
                raise InputError(f"run {src.run_id}: no stored model and {exc}") from None
            return stored, f"model of iteration {index} (the sized model needs the inputs: {exc})"
        from ..contracts import SizingState
        st = inp.stages
        fe = st.structure.build(st.aircraft, SizingState(
            nxt.names, nxt.values, nxt.lower, nxt.upper, nxt.components, nxt.regions,
            nxt.units))
        return fe, f"sized model (sizing state {index + 1})"
    if stored is None:
        raise InputError(f"run {src.run_id} iteration {index} has no stored model")
    return stored, f"model of iteration {index}"


# ---------------------------------------------------------------------- formats
def export_bdf(src: RunSource, index: int, out: Path) -> tuple[Path, str]:
    from loadsfw.plugins.nastran.writer import write_bdf
    _require_selection(src, index)
    fe, what = sized_model(src, index)
    loads = critical_loads(src, index)
    write_bdf(out, fe, None, loads, title=f"loadsfw run {src.run_id} iteration {index}: "
                                          f"critical loads")
    return out, (f"{fe.lra.n_nodes} grids ({what}), {len(loads)} critical load cases "
                 f"(SUBCASE/LOAD with FORCE/MOMENT), K and M as DMIG")


def export_cpacs(src: RunSource, index: int, out: Path) -> tuple[Path, str]:
    from ..pipeline.handoff import gather
    _require_selection(src, index)
    try:
        inp = src.inputs
    except InputsUnavailable as exc:
        raise InputError(f"export --format cpacs writes into a copy of the input file: "
                         f"{exc}") from None
    reader = inp.config.instantiate(inp.config.aircraft.reader)
    fe = src.fe(index)
    handoff = gather(src.store, src.run_id, index, fe.lra, src.stations(index),
                     structure=inp.stages.structure, aircraft=inp.aircraft)
    out.parent.mkdir(parents=True, exist_ok=True)
    path = reader.write_results(inp.aircraft, handoff, out.parent)
    if path is None:
        raise MissingCapability(f"export --format cpacs is not implemented for the aircraft "
                                f"reader {reader.name!r}: it writes no results back (a CPACS "
                                f"input is needed)")
    path = Path(path)
    if path.resolve() != out.resolve():
        path.replace(out)
    sized = handoff.structure
    written = "" if sized is None or not sized.surfaces else (
        f", the sized structure ({sum(len(s.regions) for s in sized.surfaces)} regions of "
        f"{len(sized.surfaces)} component segments: skin cells, spar webs and caps)")
    return out, (f"{len(handoff.cases)} critical case snapshots as flightLoadCases, "
                 f"structural masses in the mass breakdown{written}")


def export_csv(src: RunSource, index: int, out: Path) -> tuple[Path, str]:
    out.mkdir(parents=True, exist_ok=True)
    cut = src.cut_loads(index)
    with open(out / "cut_loads.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("case", "snapshot", "time_s", "station", *[
            f"{c}_{'N' if c[0] == 'f' else 'Nm'}" for c in COMPONENTS]))
        for i, (name, snap) in enumerate(zip(cut.case_names, cut.snapshots)):
            t = "" if np.isnan(cut.times[i]) else repr(float(cut.times[i]))
            for j, st in enumerate(cut.station_names):
                v = cut.values[i, j]
                if not np.isnan(v).all():
                    w.writerow((name, snap, t, st, *map(repr, map(float, v))))
    env = src.envelopes(index)
    with open(out / "envelope_1d.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("station", "component", "bound", "value", "case", "snapshot"))
        for e in env:
            if e.kind == "1d":
                w.writerow((e.station, e.components, e.bound, repr(e.value), e.case,
                            e.snapshot))
    with open(out / "hulls_2d.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("station", "components", "vertex", "value", "value2", "case", "snapshot"))
        for e in env:
            if e.kind == "2d":
                w.writerow((e.station, e.components, e.vertex, repr(e.value),
                            repr(e.value2), e.case, e.snapshot))
    with open(out / "critical_cases.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("case", "snapshot", "station", "reason", "ultimate_factor"))
        for c in src.critical(index):
            w.writerow((c.case, c.snapshot, c.station or "", c.reason or "",
                        repr(c.ultimate_factor)))
    return out, (f"cut_loads.csv ({len(cut.case_names)} snapshots × "
                 f"{len(cut.station_names)} stations), envelope_1d.csv, hulls_2d.csv, "
                 f"critical_cases.csv")


def _strings(values) -> np.ndarray:
    return np.array([str(v) for v in values], dtype=object)


def export_hdf5(src: RunSource, index: int, out: Path) -> tuple[Path, str]:
    import h5py
    import scipy.sparse as sp
    cut = src.cut_loads(index)
    env = src.envelopes(index)
    crit = src.critical(index)
    stations = src.stations(index)
    fe = src.fe(index)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    s = h5py.string_dtype()
    with h5py.File(tmp, "w") as f:
        f.attrs["run"] = src.run_id
        f.attrs["iteration"] = index
        f.attrs["units"] = "SI: N, N m, m, kg; limit loads; cut frame per station"
        g = f.create_group("cut_loads")
        g["values"] = cut.values
        g["values"].attrs["components"] = ",".join(COMPONENTS)
        g.create_dataset("case", data=_strings(cut.case_names), dtype=s)
        g.create_dataset("snapshot", data=_strings(cut.snapshots), dtype=s)
        g["time"] = cut.times
        g.create_dataset("station", data=_strings(cut.station_names), dtype=s)
        g = f.create_group("stations")
        g.create_dataset("name", data=_strings([x.name for x in stations]), dtype=s)
        g.create_dataset("component", data=_strings([x.component for x in stations]), dtype=s)
        g["origin"] = np.array([x.origin for x in stations]).reshape(-1, 3)
        g["axes"] = np.array([x.axes for x in stations]).reshape(-1, 3, 3)
        g = f.create_group("envelopes")
        for key in ("station", "kind", "components", "bound", "case", "snapshot"):
            g.create_dataset(key, data=_strings([getattr(e, key) for e in env]), dtype=s)
        g["vertex"] = np.array([-1 if e.vertex is None else e.vertex for e in env], int)
        g["value"] = np.array([e.value for e in env], float)
        g["value2"] = np.array([np.nan if e.value2 is None else e.value2 for e in env], float)
        g = f.create_group("critical_cases")
        for key in ("case", "snapshot", "station", "reason"):
            g.create_dataset(key, data=_strings([getattr(c, key) or "" for c in crit]), dtype=s)
        g["ultimate_factor"] = np.array([c.ultimate_factor for c in crit], float)
        loads = critical_loads(src, index) if crit else {}
        g = f.create_group("critical_loads")
        g.create_dataset("label", data=_strings(list(loads)), dtype=s)
        g["P_a"] = np.array(list(loads.values())).reshape(len(loads), -1)
        if fe is not None:
            g = f.create_group("model")
            for name, M in (("K_aa", fe.K_aa), ("M_aa", fe.M_aa)):
                h = g.create_group(name)
                csr = sp.csr_array(M)
                h["data"], h["indices"], h["indptr"] = csr.data, csr.indices, csr.indptr
                h["shape"] = np.array(csr.shape)
            g["lra/node_ids"] = fe.lra.node_ids
            g["lra/xyz"] = fe.lra.xyz
            g["lra/parent"] = fe.lra.parent
            g.create_dataset("lra/component", data=_strings(fe.lra.component), dtype=s)
    tmp.replace(out)
    return out, (f"cut loads ({cut.values.shape[0]} snapshots), {len(env)} envelope rows, "
                 f"{len(crit)} critical rows, model and critical nodal loads")


WRITERS = {"bdf": (export_bdf, ".bdf"), "cpacs": (export_cpacs, ".xml"),
           "csv": (export_csv, "_csv"), "hdf5": (export_hdf5, ".h5")}


def export(store, run_id: int, fmt: str, index: int | None = None,
           out: str | Path | None = None) -> tuple[Path, str]:
    """Export iteration ``index`` (default: the last with a selection) of run ``run_id``;
    returns (path written, one-line summary)."""
    if fmt not in WRITERS:
        raise InputError(f"export format {fmt!r}: expected one of {', '.join(FORMATS)}")
    src = RunSource(store, run_id)
    store.run(run_id)
    if index is None:
        index = src.last
    elif index not in {i.index for i in src.iterations}:
        raise InputError(f"run {run_id} has no iteration {index}; iterations: "
                         f"{', '.join(str(i.index) for i in src.iterations) or 'none'}")
    write, suffix = WRITERS[fmt]
    path = Path(out) if out is not None else Path(f"run_{run_id:04d}_iter_{index:03d}{suffix}")
    return write(src, index, path)


__all__ = ["export", "FORMATS", "critical_loads", "sized_model"]
