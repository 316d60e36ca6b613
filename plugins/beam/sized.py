"""The box-beam model's sized structure (:meth:`.model.BoxBeamModel.sized_structure`).

A sizing state of the box-beam model (variables ``<label>/<part>/sNN``, :mod:`.sizing`)
as the model-neutral :class:`loadsfw.contracts.SizedStructure` that the results hand-off
gives the aircraft's reader (CPACS: ``plugins/cpacs/structure_writer.py``).

Regions: the variables of station ``sNN`` at CS eta η_i hold between the midpoints to its
neighbour stations, ``[½(η_{i-1} + η_i), ½(η_i + η_{i+1})]`` (``min(0, η_0)`` and
``max(1, η_n)`` at the ends), so that a model built from the written file reads the
station's own box back; an element, the mean of its two end stations, is then the
trapezoid rule over these piecewise-constant regions, so the mass agrees. The spars of a
region are those reaching η_i (:func:`.geometry.spars_at`: the file's spar uIDs, or the
options' ``default_spar_xsi`` with no uID).

Not in a region (listed in ``notes``): the fuselage's equivalent shell thickness, the
shell-wingbox model's station ribs, a wing without a component segment in the file, and
the stringer areas (carried per region, but a CPACS shell has one stringer definition).
The pieces here are shared with the shell-wingbox model (``plugins/shell_wingbox/sized.py``):
:class:`SizingValues`, :func:`station_regions` and :func:`collect`.
"""
from __future__ import annotations

import numpy as np

from loadsfw.contracts.sized import SizedRegion, SizedStructure, SizedSurface
from loadsfw.errors import InputError

from .geometry import spars_at, surface_component_names
from .sizing import _REGION

#: the SizedRegion field of each box part (:data:`.sizing._REGION`: its variable name)
FIELDS = (("t_upper", "skin_upper"), ("t_lower", "skin_lower"), ("t_web", "web"),
          ("cap_upper", "cap_upper"), ("cap_lower", "cap_lower"),
          ("a_upper", "stringer_upper"), ("a_lower", "stringer_lower"))


class SizingValues:
    """The values of a sizing state by name, checked against the model's variable names
    ``ref_names`` (an unknown or a missing variable: InputError naming it); records the
    names used, so that :func:`collect` can tell a variable nothing took."""

    def __init__(self, sizing, model: str, ref_names):
        self.v = dict(zip(sizing.names, np.asarray(sizing.values, float)))
        self.used: set[str] = set()
        self.model = model
        missing = [n for n in ref_names if n not in self.v]
        known = set(ref_names)
        unknown = [n for n in sizing.names if n not in known]
        if missing or unknown:
            what = [f"{kind} variable {lst[0]!r}"
                    + (f" (+{len(lst) - 1} more)" if len(lst) > 1 else "")
                    for kind, lst in (("unknown", unknown), ("missing", missing)) if lst]
            raise InputError(f"sizing state does not match the {model} model of the CPACS "
                             f"structure: {'; '.join(what)}",
                             place=f"sizing variable {(unknown or missing)[0]}")

    def __call__(self, name: str) -> float:
        if name not in self.v:
            raise InputError(f"sizing state: no variable {name!r}, which the {self.model} "
                             "model of this aircraft has (the sizing state does not match "
                             "the CPACS structure)", place=f"sizing variable {name}")
        self.used.add(name)
        return self.v[name]

    def take(self, names) -> list[str]:
        """Mark ``names`` used (they have no place in a region); returns them."""
        names = list(names)
        self.used.update(names)
        return names

    def region(self, fmt: str, n_spar: int, spars, eta, eta_ref, xs) -> SizedRegion:
        """The region's values, ``fmt`` = the variable name with ``{}`` for the part
        (``wing/{}/s03``); ``spars`` the file's spar objects (None: a default spar)."""
        out = {}
        for group, field in FIELDS:
            part = _REGION[group][0]
            n = n_spar if part.startswith("spar") else n_spar - 1
            out[field] = np.array([self(fmt.format(part.format(j))) for j in range(n)])
        return SizedRegion(tuple(map(float, eta)), float(eta_ref),
                           tuple(o.uid if o else None for o in spars),
                           np.asarray(xs, float), **out)


def surfaces(aircraft):
    """(label, wing, component segment or None) of every lifting surface, in the
    box-beam model's order (a wing's further component segments: ``<label>.csN``)."""
    for w, c in zip(aircraft.wings, surface_component_names(aircraft)):
        for i, cs in enumerate(w.component_segments or (None,)):
            yield (c if i == 0 else f"{c}.cs{i + 1}"), w, cs


def station_regions(vals: SizingValues, label: str, surf, cs, default_xsi
                    ) -> list[SizedRegion]:
    """The box-beam regions of surface ``surf`` (its stations ``surf.eta``) on CS ``cs``:
    one per station between the midpoints to its neighbours (module docstring)."""
    etas = np.asarray(surf.eta, float)
    mids = 0.5 * (etas[1:] + etas[:-1])
    borders = np.concatenate([[min(0.0, etas[0])], mids, [max(1.0, etas[-1])]])
    regions = []
    for i, e in enumerate(etas):
        xs, objs = spars_at(cs, float(e), default_xsi)
        regions.append(vals.region(f"{label}/{{}}/s{i:02d}", len(xs), objs,
                                   borders[i:i + 2], e, xs))
    return regions


def collect(model: str, aircraft, sizing, ref_names, geo, regions) -> SizedStructure:
    """The SizedStructure of ``sizing`` of structural model ``model`` (its variable names
    ``ref_names``; ``geo`` its box-beam geometry): for every lifting surface with a
    component segment ``regions(vals, label, surface geometry, cs)`` → its regions. A
    variable no region, rib or fuselage note takes is an InputError naming it."""
    vals = SizingValues(sizing, model, ref_names)
    surf_geo = {s.label: s for s in geo.surfaces}
    out, notes = [], []
    for label, wing, cs in surfaces(aircraft):
        if cs is None:
            notes.append(f"{label}: wing {wing.uid!r} has no componentSegment in the file; "
                         "its sized box is not written")
            vals.take(n for n in vals.v if n.startswith(label + "/"))
            continue
        out.append(SizedSurface(label, wing.uid, cs.uid,
                                tuple(regions(vals, label, surf_geo[label], cs))))
    ribs = vals.take(n for n in vals.v if n.split("/")[1:2] == ["rib"])
    if ribs:
        notes.append(f"{len(ribs)} station-rib web thicknesses of the {model} model not "
                     "written (the model's ribs at its stations are not CPACS ribs)")
    fus = vals.take(n for n in vals.v if n.startswith("fuselage/"))
    if fus:
        notes.append(f"fuselage: {len(fus)} equivalent shell thicknesses not written (CPACS "
                     "fuselage skins are bounded by frames and stringers the model has not)")
    extra = [n for n in vals.v if n not in vals.used]
    if extra:
        raise InputError(f"sizing state: variable {extra[0]!r} (and {len(extra) - 1} more) "
                         f"is not one of the {model} model of this aircraft (the sizing "
                         "state does not match the CPACS structure)",
                         place=f"sizing variable {extra[0]}")
    notes.append("stringer areas per region not written (a CPACS shell has one stringer "
                 "definition)")
    return SizedStructure(model, tuple(out), tuple(notes))


def sized_structure(model, aircraft, sizing) -> SizedStructure:
    """The sized structure of box-beam ``model`` for ``sizing``: station regions of
    every lifting surface (module docstring)."""
    xsi = model.options.default_spar_xsi
    return collect(model.name, aircraft, sizing, model.initial_sizing(aircraft).names,
                   model.geometry(aircraft),
                   lambda vals, label, s, cs: station_regions(vals, label, s, cs, xsi))
