"""The results hand-off at the end of a run: the final masses, the critical load cases
(nodal loads on the LRA, cut loads at the stations) and the sized structure of the final
sizing state (:class:`SizedStructure`: per component segment, regions in CS eta with
their skin, web, cap and stringer values) given back to the aircraft's reader, which
writes them in the input's own format (a CPACS copy with flightLoadCases, skin cells and
split spars: docs/cpacs.md)."""
from __future__ import annotations

import dataclasses

import numpy as np

from ..contracts import HandOffCase, ResultsHandOff
from ..errors import InputError, MissingCapability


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
@dataclasses.dataclass(frozen=True, eq=False)
class SizedRegion:
    """One sizing region of a lifting surface's wingbox, in CS coordinates.

    eta : (eta_0, eta_1) -- CS eta of its inner and outer border.
    eta_ref : CS eta where its spars and bays are taken (the box-beam station, the
        middle of a shell-wingbox region).
    spar_uids : CPACS ``sparSegment`` uID of each web, front to rear (None: a default
        spar of the model that the file does not have).
    spar_xsi : (n_spar,) CS xsi of the spars at ``eta_ref``.
    skin_upper, skin_lower : (n_spar - 1,) m -- skin thickness of each bay.
    web, cap_upper, cap_lower : (n_spar,) m, m², m².
    stringer_upper, stringer_lower : (n_spar - 1,) m² -- area of one stringer per bay.
    """

    eta: tuple
    eta_ref: float
    spar_uids: tuple
    spar_xsi: np.ndarray
    skin_upper: np.ndarray
    skin_lower: np.ndarray
    web: np.ndarray
    cap_upper: np.ndarray
    cap_lower: np.ndarray
    stringer_upper: np.ndarray
    stringer_lower: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class SizedSurface:
    """The regions of one component segment (``label``: its sizing-variable prefix)."""

    label: str
    wing_uid: str
    cs_uid: str
    regions: tuple


@dataclasses.dataclass(frozen=True, eq=False)
class SizedStructure:
    """The sized wingbox of the final iteration, model-neutral (what a reader writes
    back); ``notes`` say what of the sizing state has no place (fuselage, stringers)."""

    model: str
    surfaces: tuple
    notes: tuple = ()


@dataclasses.dataclass(frozen=True)
class SizedHandOff(ResultsHandOff):
    """The results hand-off plus the sized structure (None: not available)."""

    structure: SizedStructure | None = None


_PARTS = (("skin_upper", "upper_skin/b{}"), ("skin_lower", "lower_skin/b{}"),
          ("web", "spar{}/web"), ("cap_upper", "spar{}/upper_cap"),
          ("cap_lower", "spar{}/lower_cap"), ("stringer_upper", "upper_stringers/b{}"),
          ("stringer_lower", "lower_stringers/b{}"))


class _Values:
    """Sizing values by name; a missing name is an InputError naming it."""

    def __init__(self, sizing, model: str):
        self.v = dict(zip(sizing.names, np.asarray(sizing.values, float)))
        self.used: set[str] = set()
        self.model = model

    def __call__(self, name: str) -> float:
        if name not in self.v:
            raise InputError(f"sizing state: no variable {name!r}, which the {self.model} "
                             "model of this aircraft has (the sizing state does not match "
                             "the CPACS structure)", place=f"sizing variable {name}")
        self.used.add(name)
        return self.v[name]

    def region(self, fmt: str, n_spar: int, spars, eta, eta_ref, xs) -> SizedRegion:
        """The region's values, ``fmt`` = the variable name with ``{}`` for the part."""
        out = {}
        for key, part in _PARTS:
            n = n_spar if part.startswith("spar") else n_spar - 1
            out[key] = np.array([self(fmt.format(part.format(j))) for j in range(n)])
        return SizedRegion(tuple(map(float, eta)), float(eta_ref), tuple(spars),
                           np.asarray(xs, float), **out)


def _surfaces(aircraft):
    """(label, wing, component segment or None) in the box-beam model's order."""
    from loadsfw.plugins.beam.geometry import surface_component_names
    for w, c in zip(aircraft.wings, surface_component_names(aircraft)):
        for i, cs in enumerate(w.component_segments or (None,)):
            yield (c if i == 0 else f"{c}.cs{i + 1}"), w, cs


def sized_structure(structure, aircraft, sizing) -> SizedStructure:
    """The sized wingbox of ``sizing`` (box-beam or shell-wingbox variable names,
    :mod:`loadsfw.plugins.beam.sizing`) as CS regions.

    Box-beam: the variables of station ``sNN`` hold in the region between the midpoints
    to its neighbour stations (the station's own box; the element mean of two stations
    is the trapezoid rule of these piecewise-constant regions, so the mass agrees).
    Shell-wingbox: region ``rNN`` spans its station bays. Raises InputError naming the
    variable when ``sizing`` lacks one the model has or has one the model does not."""
    from loadsfw.plugins.beam.geometry import _spars_at
    name = getattr(structure, "name", type(structure).__name__)
    if name not in ("box-beam", "shell-wingbox"):
        raise MissingCapability(f"writing the sized structure back is implemented for the "
                                f"box-beam and shell-wingbox models, not {name!r}")
    vals = _Values(sizing, name)
    ref = structure.initial_sizing(aircraft).names
    missing = [n for n in ref if n not in vals.v]
    known = set(ref)
    unknown = [n for n in sizing.names if n not in known]
    if missing or unknown:
        what = [f"{kind} variable {lst[0]!r}" + (f" (+{len(lst) - 1} more)" if len(lst) > 1
                                                 else "")
                for kind, lst in (("unknown", unknown), ("missing", missing)) if lst]
        raise InputError(f"sizing state does not match the {name} model of the CPACS "
                         f"structure: {'; '.join(what)}",
                         place=f"sizing variable {(unknown or missing)[0]}")
    if name == "shell-wingbox":
        geo, _, shells, _ = structure.layout(aircraft)
        shell_of = {s.label: s for s in shells}
    else:
        geo, shell_of = structure.geometry(aircraft), {}
    surf_geo = {s.label: s for s in geo.surfaces}
    surfaces, notes = [], []
    for label, wing, cs in _surfaces(aircraft):
        s = surf_geo[label]
        if cs is None:
            notes.append(f"{label}: wing {wing.uid!r} has no componentSegment in the file; "
                         "its sized box is not written")
            for n in [n for n in vals.v if n.startswith(label + "/")]:
                vals.used.add(n)
            continue
        etas = np.asarray(s.eta, float)
        regions = []
        if label in shell_of:
            sh = shell_of[label]
            for r in range(int(sh.region.max()) + 1):
                bays = np.nonzero(sh.region == r)[0]
                eta = (etas[bays[0]], etas[bays[-1] + 1])
                mid = 0.5 * (eta[0] + eta[1])
                xs, objs = _spars_at(cs, mid, structure.options.default_spar_xsi)
                if len(xs) != sh.mesh.n_spars:      # the mesh has the front and rear spar
                    xs, objs = xs[[0, -1]], [objs[0], objs[-1]]
                if len(xs) != sh.mesh.n_spars:
                    raise MissingCapability(f"{label} region {r}: {len(xs)} spars at CS eta "
                                            f"{mid:.4f}, the shell mesh has "
                                            f"{sh.mesh.n_spars}; writing it is not implemented")
                regions.append(vals.region(f"{label}/{{}}/r{r:02d}", sh.mesh.n_spars,
                                           [o.uid if o else None for o in objs], eta, mid, xs))
        else:
            mids = 0.5 * (etas[1:] + etas[:-1])
            borders = np.concatenate([[min(0.0, etas[0])], mids, [max(1.0, etas[-1])]])
            for i, e in enumerate(etas):
                xs, objs = _spars_at(cs, float(e), structure.options.default_spar_xsi)
                regions.append(vals.region(f"{label}/{{}}/s{i:02d}", len(xs),
                                           [o.uid if o else None for o in objs],
                                           borders[i:i + 2], e, xs))
        surfaces.append(SizedSurface(label, wing.uid, cs.uid, tuple(regions)))
    ribs = [n for n in vals.v if n.split("/")[1:2] == ["rib"]]
    vals.used.update(ribs)
    if ribs:
        notes.append(f"{len(ribs)} station-rib web thicknesses of the {name} model not "
                     "written (the model's ribs at its stations are not CPACS ribs)")
    fus = [n for n in vals.v if n.startswith("fuselage/")]
    vals.used.update(fus)
    if fus:
        notes.append(f"fuselage: {len(fus)} equivalent shell thicknesses not written (CPACS "
                     "fuselage skins are bounded by frames and stringers the model has not)")
    extra = [n for n in vals.v if n not in vals.used]
    if extra:
        raise InputError(f"sizing state: variable {extra[0]!r} (and {len(extra) - 1} more) "
                         f"is not one of the {name} model of this aircraft (the sizing "
                         "state does not match the CPACS structure)",
                         place=f"sizing variable {extra[0]}")
    notes.append("stringer areas per region not written (a CPACS shell has one stringer "
                 "definition)")
    return SizedStructure(name, tuple(surfaces), tuple(notes))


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
