"""The sized structure: what a structural model gives back of a sizing state, model-neutral.

A :class:`~loadsfw.contracts.StructuralModel` that implements the optional
``sized_structure(aircraft, sizing)`` returns a :class:`SizedStructure`: per lifting-surface
component segment, sizing *regions* ``[eta_0, eta_1]`` in CS eta with the skin thickness of
every bay between two spars, the web thickness and the cap areas of every spar, the
stringer area per bay and the aircraft file's spar (uID) each web belongs to. The hand-off
(:mod:`loadsfw.pipeline.handoff`) carries it in a :class:`SizedHandOff` to the aircraft's
reader, which writes it in the input's own format (CPACS: skin cells and split spars,
``plugins/cpacs/structure_writer.py``, docs/cpacs.md).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .results import ResultsHandOff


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
    back); ``model`` names the structural model, ``notes`` say what of the sizing state
    has no place (fuselage, stringers)."""

    model: str
    surfaces: tuple
    notes: tuple = ()


@dataclasses.dataclass(frozen=True)
class SizedHandOff(ResultsHandOff):
    """The results hand-off plus the sized structure (None: not available)."""

    structure: SizedStructure | None = None


__all__ = ["SizedRegion", "SizedSurface", "SizedStructure", "SizedHandOff"]
