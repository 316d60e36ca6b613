"""Write results back into a copy of the input CPACS file, and read them again.

What a CPACS user expects back from a loads/sizing loop:

* the converged structural masses: ``model/analyses/massBreakdown/mOEM/mEmpty/
  mStructure/mWingsStructure/mWingStructure/massDescription`` (one per wing, ``parentUID``
  = wing uID, mass [kg], ``location`` = CoG [m]) and, when known, ``designMasses``
  (mTOM, mZFM, mMLM) and ``mOEM/massDescription``;
* the sized wingbox of the final iteration (skin cells, split spars with their
  cross-sections, :mod:`.structure_writer`) when a ``structure`` is given;
* the critical loads as CPACS 3.5 ``model/analyses/loadAnalysis/loadCases/
  flightLoadCases/flightLoadCase`` with ``specification`` (ISA, altitude, Mach, safety
  factor, sizing type, design speed, load factors, weight-and-balance uID) and
  ``loadData/nodalLoadSets`` + ``cutLoadSets`` (fx fy fz mx my mz vectors [N, N m] on a
  ``model/analyses/global/loadApplicationPointSets/loadApplicationPointSet``), as in the
  official example ``CPACS_example_flightLoadCases.xml``.

Existing elements with the same uIDs are replaced; everything else of the input is
kept byte-for-byte in meaning (the tree is re-serialised).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import warnings
from pathlib import Path

import numpy as np
from lxml import etree

from loadsfw.contracts.aircraft import DesignMasses

from .reader import select_model
from .xml import CpacsWarning, Document, children, number, parse, text, vector

COMPONENTS = ("fx", "fy", "fz", "mx", "my", "mz")


@dataclass(frozen=True, eq=False)
class LoadPointSet:
    """Load application points: ids (n,), positions (n, 3) [m] on component ``component_uid``."""

    uid: str
    component_uid: str
    ids: np.ndarray
    xyz: np.ndarray


@dataclass(frozen=True, eq=False)
class LoadSet:
    """Six load components (n, 6) [N, N m] at the points of ``point_set_uid``."""

    uid: str
    point_set_uid: str
    loads: np.ndarray


@dataclass(frozen=True, eq=False)
class FlightLoadCaseRecord:
    """A CPACS ``flightLoadCase`` (limit loads unless ``sizing_type`` says otherwise)."""

    uid: str
    name: str
    altitude: float
    mach: float
    load_factors: np.ndarray
    weight_and_balance_uid: str
    nodal: tuple = ()
    cut: tuple = ()
    safety_factor: float = 1.5
    sizing_type: str = "limitLoad"
    design_speed: str = ""
    atmosphere: str = "ISA"
    description: str = field(default="")


def _sub(parent, tag: str, txt=None, **attrib):
    el = etree.SubElement(parent, tag, **attrib)
    if txt is not None:
        el.text = txt
    return el


def _path(parent, *tags):
    """Find or create the chain of child elements."""
    el = parent
    for t in tags:
        nxt = el.find(t)
        el = nxt if nxt is not None else _sub(el, t)
    return el


def _vec(parent, tag: str, values) -> None:
    _sub(parent, tag, ";".join(repr(float(v)) if np.isfinite(v) else "0" for v in values),
         mapType="vector")


def _place(root, parent, tag: str, uid: str):
    """A new element ``tag`` with ``uID``: it takes the place of an existing element with
    that uID (anywhere in the document), else it is appended to ``parent``."""
    el = etree.Element(tag, uID=uid)
    for old in root.iter():
        if old.get("uID") == uid:
            old.getparent().replace(old, el)
            return el
    parent.append(el)
    return el


def _mass_description(parent, uid: str, name: str, mass: float, cog=None, parent_uid=None):
    md = _sub(parent, "massDescription", uID=uid)
    _sub(md, "name", name)
    if parent_uid:
        _sub(md, "parentUID", parent_uid)
    _sub(md, "mass", repr(float(mass)))
    if cog is not None:
        loc = _sub(md, "location")
        for c, v in zip("xyz", cog):
            _sub(loc, c, repr(float(v)))
    return md


def write_results(source: str | Path, target: str | Path, wing_masses: dict | None = None,
                  design_masses: DesignMasses | None = None, point_sets=(), cases=(),
                  model_uid: str | None = None, structure=None, aircraft=None) -> Path:
    """Copy ``source`` to ``target`` with the results added.

    Parameters
    ----------
    wing_masses : {wing uID: (mass kg, cog (3,) m or None)}
    design_masses : written to ``designMasses`` / ``mOEM`` when given
    point_sets : LoadPointSet sequence; cases : FlightLoadCaseRecord sequence
    structure : :class:`loadsfw.pipeline.handoff.SizedStructure` or None -- written into
        the component segments (:func:`.structure_writer.write_structure`); ``aircraft``
        is the Aircraft read from ``source`` (read again when None)
    """
    doc = parse(source)
    model = select_model(doc, model_uid)
    root = doc.root
    if structure is not None and structure.surfaces:
        from .structure_writer import write_structure
        if aircraft is None:
            from .reader import CpacsReader
            aircraft = CpacsReader().read(source)
        notes = write_structure(doc, aircraft, structure)
        if notes:
            warnings.warn(f"{target}: sized structure written, except: " + "; ".join(notes),
                          CpacsWarning, stacklevel=2)
    analyses = _path(model, "analyses") if (wing_masses or design_masses is not None
                                            or point_sets or cases) else None
    mb = _path(analyses, "massBreakdown") if (wing_masses or design_masses is not None) \
        else None
    for uid, (mass, cog) in (wing_masses or {}).items():
        doc.ref(uid, model, "wing")
        muid = f"{uid}_structure_mass"
        ws = _path(mb, "mOEM", "mEmpty", "mStructure", "mWingsStructure")
        old = next((e for e in root.iter() if e.get("uID") == muid), None)
        if old is not None and old.getparent().tag == "mWingStructure":
            holder = old.getparent()
            holder.remove(old)
        else:
            holder = _sub(ws, "mWingStructure")
        _mass_description(holder, muid, f"structural mass of {uid}", mass, cog, uid)
    if design_masses is not None:
        dm = _path(mb, "designMasses")
        for tag, val in (("mTOM", design_masses.mtom), ("mZFM", design_masses.mzfm),
                         ("mMLM", design_masses.mlm)):
            old = dm.find(tag)
            if old is not None:
                dm.remove(old)
            el = _sub(dm, tag, uID=f"{model.get('uID')}_{tag}")
            _sub(el, "mass", repr(float(val)))
        oem = _path(mb, "mOEM")
        old = oem.find("massDescription")
        if old is not None:
            oem.remove(old)
        md = _mass_description(oem, f"{model.get('uID')}_mOEM", "operating empty mass",
                               design_masses.oem)
        oem.remove(md)
        oem.insert(0, md)
        for tag, val in (("fuel", design_masses.fuel_capacity),
                         ("payload", design_masses.payload)):
            if val is not None:
                node = _path(mb, tag)
                for o in node.findall("massDescription"):
                    node.remove(o)
                _mass_description(node, f"{model.get('uID')}_{tag}", tag, val)
    if point_sets:
        sets = _path(analyses, "global", "loadApplicationPointSets")
        for ps in point_sets:
            el = _place(root, sets, "loadApplicationPointSet", ps.uid)
            _sub(el, "componentUID", ps.component_uid)
            pts = _sub(el, "loadApplicationPoints")
            _sub(pts, "pointIDs", ";".join(str(int(i)) for i in ps.ids), mapType="vector")
            for k, c in enumerate("xyz"):
                _vec(pts, c, ps.xyz[:, k])
    if cases:
        flc = _path(analyses, "loadAnalysis", "loadCases", "flightLoadCases")
        for c in cases:
            el = _place(root, flc, "flightLoadCase", c.uid)
            _sub(el, "name", c.name)
            if c.description:
                _sub(el, "description", c.description)
            spec = _sub(el, "specification")
            _sub(_sub(spec, "environment"), "atmosphericModel", c.atmosphere)
            _sub(spec, "altitude", repr(float(c.altitude)))
            _sub(spec, "machNumber", repr(float(c.mach)))
            lc = _sub(spec, "loadConditions")
            _sub(lc, "safetyFactor", repr(float(c.safety_factor)))
            _sub(lc, "sizingType", c.sizing_type)
            if c.design_speed:
                _sub(lc, "designSpeed", c.design_speed)
            lf = _sub(_sub(lc, "accelerations"), "loadFactors")
            for tag, v in zip(("nX", "nY", "nZ"), c.load_factors):
                _sub(lf, tag, repr(float(v)))
            _sub(spec, "weightAndBalanceUID", c.weight_and_balance_uid)
            data = _sub(el, "loadData")
            for tag, sets_ in (("nodalLoadSets", c.nodal), ("cutLoadSets", c.cut)):
                if not sets_:
                    continue
                holder = _sub(data, tag)
                for ls in sets_:
                    s = _place(root, holder, "loadSet", ls.uid)
                    _sub(s, "pointSetUID", ls.point_set_uid)
                    for k, comp in enumerate(COMPONENTS):
                        _vec(s, comp, ls.loads[:, k])
    target = Path(target)
    etree.ElementTree(root).write(str(target), xml_declaration=True, encoding="utf-8",
                                  pretty_print=True)
    return target


# ------------------------------------------------------------------------ read back
def read_point_sets(doc: Document, model) -> dict[str, LoadPointSet]:
    """All ``loadApplicationPointSet`` of the model by uID."""
    out = {}
    for el in model.findall("analyses/global/loadApplicationPointSets/loadApplicationPointSet"):
        pts = el.find("loadApplicationPoints")
        if pts is None:
            continue
        ids = vector(doc, pts, "pointIDs")
        xyz = np.column_stack([vector(doc, pts, c) for c in "xyz"])
        if len(ids) != len(xyz):
            raise doc.error("pointIDs and x/y/z have different lengths", pts)
        out[el.get("uID")] = LoadPointSet(el.get("uID"), text(doc, el, "componentUID", ""),
                                          ids, xyz)
    return out


def _load_sets(doc: Document, holder, point_sets) -> tuple:
    out = []
    for s in [] if holder is None else children(holder, "loadSet"):
        ps = text(doc, s, "pointSetUID", required=True)
        if ps not in point_sets:
            doc.ref(ps, s.find("pointSetUID"))
        comps = [vector(doc, s, c) for c in COMPONENTS]
        if len({len(v) for v in comps}) != 1:
            raise doc.error("fx..mz of a load set have different lengths", s)
        loads = np.column_stack(comps)
        if len(loads) != len(point_sets[ps].ids):
            # the official CPACS example has such a set ("reduced data set")
            warnings.warn(f"{doc.where(s)}: load set has {len(loads)} values, point set "
                          f"{ps!r} {len(point_sets[ps].ids)} points", CpacsWarning,
                          stacklevel=2)
        out.append(LoadSet(s.get("uID") or "", ps, loads))
    return tuple(out)


def read_flight_load_cases(path: str | Path, model_uid: str | None = None) -> list:
    """The ``flightLoadCase`` records of a CPACS file (with their load sets)."""
    doc = parse(path)
    model = select_model(doc, model_uid)
    sets = read_point_sets(doc, model)
    out = []
    for c in model.findall("analyses/loadAnalysis/loadCases/flightLoadCases/flightLoadCase"):
        spec = c.find("specification")
        if spec is None:
            raise doc.error("flightLoadCase without <specification>", c)
        lf = spec.find("loadConditions/accelerations/loadFactors")
        n = np.zeros(3) if lf is None else np.array(
            [number(doc, lf, t, 0.0) for t in ("nX", "nY", "nZ")])
        out.append(FlightLoadCaseRecord(
            uid=c.get("uID") or "", name=text(doc, c, "name", "") or "",
            altitude=number(doc, spec, "altitude", 0.0),
            mach=number(doc, spec, "machNumber", 0.0), load_factors=n,
            weight_and_balance_uid=text(doc, spec, "weightAndBalanceUID", "") or "",
            nodal=_load_sets(doc, c.find("loadData/nodalLoadSets"), sets),
            cut=_load_sets(doc, c.find("loadData/cutLoadSets"), sets),
            safety_factor=number(doc, spec, "loadConditions/safetyFactor", 1.5),
            sizing_type=text(doc, spec, "loadConditions/sizingType", "") or "",
            design_speed=text(doc, spec, "loadConditions/designSpeed", "") or "",
            atmosphere=text(doc, spec, "environment/atmosphericModel", "") or "",
            description=text(doc, c, "description", "") or ""))
    return out
