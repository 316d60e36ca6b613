"""The sizing variables of the box-beam model and their map to the sections.

Per lifting surface (modelled half; the mirror side shares the variables) and station
``sNN``, one variable per box part, named ``<label>/<region>/sNN`` (label: the
component, ``wing.cs2`` for a wing's second component segment):

================================ ======= ===========================================
region                           unit    meaning
================================ ======= ===========================================
``upper_skin/bK``                m       upper skin thickness of bay K (between spars)
``lower_skin/bK``                m       lower skin thickness of bay K
``sparK/web``                    m       web thickness of spar K (0 = front)
``upper_stringers/bK``           m2      area of one upper stringer in bay K
``lower_stringers/bK``           m2      area of one lower stringer in bay K
``sparK/upper_cap``              m2      upper cap area of spar K
``sparK/lower_cap``              m2      lower cap area of spar K
``shell``  (fuselage)            m       equivalent shell thickness at fuselage station
================================ ======= ===========================================

Stringers are smeared over their skin as area / pitch (pitch from CPACS).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from loadsfw.contracts.structure import SizingState

_REGION = {"t_upper": ("upper_skin/b{}", "m"), "t_lower": ("lower_skin/b{}", "m"),
           "t_web": ("spar{}/web", "m"), "a_upper": ("upper_stringers/b{}", "m2"),
           "a_lower": ("lower_stringers/b{}", "m2"), "cap_upper": ("spar{}/upper_cap", "m2"),
           "cap_lower": ("spar{}/lower_cap", "m2")}


@dataclasses.dataclass(frozen=True, eq=False)
class SizingLayout:
    """Where each station's variables sit in the sizing vector.

    Attributes
    ----------
    slices : list of (label, station, slice) -- box stations then fuselage stations.
    scale : (n_var,) -- factor from the sizing variable to the section variable
        (1 / pitch for stringer areas, 1 otherwise).
    state : SizingState -- the initial sizing.
    """

    slices: tuple
    scale: np.ndarray
    state: SizingState


def build_layout(surfaces, fuselage, fuselage_t: float, opts) -> SizingLayout:
    names, values, lower, upper, comps, regions, units, scale, slices = ([] for _ in range(9))
    k = 0
    for surf in surfaces:
        for i, box in enumerate(surf.boxes):
            start = k
            for g in box.GROUPS:
                arr = getattr(box, g)
                fmt, unit = _REGION[g]
                for j, val in enumerate(arr):
                    region = fmt.format(j) + f"/s{i:02d}"
                    names.append(f"{surf.label}/{region}")
                    comps.append(surf.component)
                    regions.append(region)
                    units.append(unit)
                    if g in ("a_upper", "a_lower"):
                        p = surf.pitch[i, 0 if g == "a_upper" else 1]
                        scale.append(1.0 / p)
                        values.append(val * p)
                        lower.append(opts.min_area)
                        upper.append(opts.max_stringer_area)
                    elif g.startswith("cap"):
                        scale.append(1.0)
                        values.append(val)
                        lower.append(opts.min_area)
                        upper.append(opts.max_cap_area)
                    else:
                        scale.append(1.0)
                        values.append(val)
                        lower.append(opts.min_thickness)
                        upper.append(opts.max_thickness)
                    k += 1
            slices.append((surf.label, i, slice(start, k)))
    if fuselage is not None:
        for i in range(len(fuselage.nodes)):
            region = f"shell/s{i:02d}"
            names.append(f"fuselage/{region}")
            comps.append("fuselage")
            regions.append(region)
            units.append("m")
            scale.append(1.0)
            values.append(fuselage_t)
            lower.append(opts.min_thickness)
            upper.append(opts.max_thickness)
            slices.append(("fuselage", i, slice(k, k + 1)))
            k += 1
    values = np.clip(values, lower, upper)
    state = SizingState(tuple(names), values, np.array(lower), np.array(upper), tuple(comps),
                        tuple(regions), tuple(units))
    return SizingLayout(tuple(slices), np.asarray(scale, float), state)


def stringer_pitches(surfaces) -> dict:
    """{stringer variable name: stringer pitch [m]} of the box-beam surfaces (the pairs of
    :class:`loadsfw.sizing.proportions.StiffeningRatio`)."""
    out = {}
    for surf in surfaces:
        for i, box in enumerate(surf.boxes):
            for g, side in (("a_upper", 0), ("a_lower", 1)):
                for j in range(len(getattr(box, g))):
                    out[f"{surf.label}/{_REGION[g][0].format(j)}/s{i:02d}"] = \
                        float(surf.pitch[i, side])
    return out
