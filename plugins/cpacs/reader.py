"""The ``cpacs`` AircraftReader: CPACS 3.0-3.5 -> :class:`~loadsfw.contracts.aircraft.Aircraft`."""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import ClassVar

from loadsfw.contracts.aircraft import Aircraft
from loadsfw.contracts.interfaces import AircraftReader
from loadsfw.errors import InputError

from . import masses as mass_mod
from .fuselage import build_fuselage
from .materials import MaterialLibrary
from .profiles import ProfileLibrary
from .transform import ComponentFrames
from .wing import build_wing
from .xml import Document, children, parse, text


@dataclasses.dataclass(frozen=True)
class CpacsOptions:
    """Options of the CPACS reader.

    model_uid: the ``vehicles/aircraft/model`` to read (default: the first one).
    """

    model_uid: str | None = dataclasses.field(
        default=None, metadata={"doc": "uID of the aircraft model to read (default: first)"})


def select_model(doc: Document, model_uid: str | None):
    """The ``vehicles/aircraft/model`` element to read."""
    models = doc.root.findall("vehicles/aircraft/model")
    if not models:
        raise doc.error("no aircraft model (expected vehicles/aircraft/model)",
                        place="/cpacs/vehicles/aircraft")
    if model_uid is None:
        return models[0]
    for m in models:
        if m.get("uID") == model_uid:
            return m
    raise doc.error(f"no model with uID {model_uid!r}; models: "
                    f"{[m.get('uID') for m in models]}", place="/cpacs/vehicles/aircraft")


def read_document(doc: Document, model_uid: str | None = None) -> Aircraft:
    """Build the Aircraft from a parsed document."""
    model = select_model(doc, model_uid)
    frames = ComponentFrames(doc)
    profiles = ProfileLibrary(doc)
    materials = MaterialLibrary(doc)
    wn = model.find("wings")
    wings = tuple(build_wing(doc, w, frames, profiles, materials)
                  for w in ([] if wn is None else children(wn, "wing")))
    fn = model.find("fuselages")
    fuselages = tuple(build_fuselage(doc, f, frames, profiles)
                      for f in ([] if fn is None else children(fn, "fuselage")))
    pn = model.find("enginePylons")
    pylons = tuple(build_wing(doc, p, frames, profiles, materials)
                   for p in ([] if pn is None else children(pn, "enginePylon"))
                   if p.find("sections") is not None)
    design, items = mass_mod.mass_breakdown(doc, model)
    return Aircraft(name=text(doc, model, "name", model.get("uID") or "") or "",
                    source=doc.path, wings=wings, fuselages=fuselages,
                    reference=mass_mod.reference_values(doc, model, wings), design_masses=design,
                    engines=mass_mod.engines(doc, model, frames),
                    landing_gear=mass_mod.landing_gear(doc, model, wings), pylons=pylons,
                    mass_items=items, cog_ranges=mass_mod.cog_ranges(doc),
                    performance=mass_mod.performance(doc, model), materials=materials.all(),
                    model_uid=model.get("uID") or "", cpacs_version=doc.version)


class CpacsReader(AircraftReader):
    """CPACS 3.0-3.5 files, interpreted as TiGL does (lxml + numpy, no TiGL)."""

    name: ClassVar[str] = "cpacs"
    suffixes: ClassVar[tuple[str, ...]] = (".xml", ".cpacs")
    Options = CpacsOptions

    @classmethod
    def can_read(cls, path: Path) -> bool:
        """An ``.xml`` file whose root element is ``<cpacs>``."""
        p = Path(path)
        if p.suffix.lower() not in cls.suffixes or not p.is_file():
            return False
        with p.open("rb") as fh:
            head = fh.read(2048)
        return b"<cpacs" in head

    def read(self, path: Path) -> Aircraft:
        """Read ``path``; bad input raises :class:`InputError` (file, XPath/uID, what)."""
        doc = parse(path)
        try:
            return read_document(doc, self.options.model_uid)
        except InputError:
            raise
        except (ValueError, ZeroDivisionError, IndexError) as exc:  # geometry that fails
            raise InputError(f"cannot build the geometry: {exc}", file=path) from exc

    def inspect(self, path: Path) -> dict:
        """JSON-serialisable summary (keys documented in docs/cpacs.md)."""
        from .inspect import summary
        return summary(self.read(path))

    def format_inspect(self, summary: dict) -> str:
        """The inspect summary as aligned text."""
        from .inspect import format_text
        return format_text(summary)

    def write_results(self, aircraft, results, out_dir) -> Path:
        """A copy of the input CPACS with the structural wing masses, the design masses and
        the critical cases as CPACS 3.5 ``flightLoadCases``: nodal loads on the LRA nodes of
        each wing, cut loads at its monitoring stations (limit loads; safety factor 1.5);
        and the sized structure when ``results`` carries one (``SizedHandOff``)."""
        from .writer import FlightLoadCaseRecord, LoadPointSet, LoadSet, write_results
        from pathlib import Path as _P
        import numpy as np
        lra = results.lra
        comp = np.array(lra.component)
        main = aircraft.main_wing
        wings = {"wing": main.uid} if main is not None else {}
        point_sets, masses = [], {}
        for name, uid in wings.items():
            nodes = np.nonzero(comp == name)[0]
            if len(nodes) == 0:
                continue
            point_sets.append(LoadPointSet(f"loadsfw_lra_{name}", uid, lra.node_ids[nodes],
                                           lra.xyz[nodes]))
            st = [k for k, s in enumerate(results.stations) if s.component == name]
            point_sets.append(LoadPointSet(f"loadsfw_cuts_{name}", uid, np.arange(1, len(st) + 1),
                                           np.array([results.stations[k].origin for k in st])))
            masses[uid] = (float(results.component_mass.get(name, 0.0)), None)
        cases = []
        for k, c in enumerate(results.cases):
            uid = f"loadsfw_case_{k:04d}"
            nodal, cut = [], []
            for ps in point_sets:
                name = ps.uid.split("_", 2)[2]
                if ps.uid.startswith("loadsfw_lra_"):
                    nodes = np.nonzero(comp == name)[0]
                    P = c.P_a.reshape(-1, 6)[nodes]
                    nodal.append(LoadSet(f"{uid}_nodal_{name}", ps.uid, P))
                else:
                    st = [j for j, s in enumerate(results.stations) if s.component == name]
                    cut.append(LoadSet(f"{uid}_cut_{name}", ps.uid, np.nan_to_num(c.cut[st])))
            cases.append(FlightLoadCaseRecord(
                uid, f"{c.name} {c.snapshot}".strip(), c.altitude, c.mach,
                np.array([0.0, 0.0, c.nz]), c.mass_case, tuple(nodal), tuple(cut),
                safety_factor=results.ultimate_factor, sizing_type="limitLoad",
                description="; ".join(c.reasons)[:2000]))
        target = _P(out_dir) / (_P(aircraft.source).stem + "_loadsfw.xml")
        return write_results(aircraft.source, target, masses, aircraft.design_masses,
                             point_sets, cases, structure=getattr(results, "structure", None),
                             aircraft=aircraft)
