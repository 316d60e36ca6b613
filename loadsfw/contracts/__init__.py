"""Contracts: the interfaces and the typed data objects the stages exchange."""
from .aero import AeroGrid, AeroReference, ControlSurface
from .aircraft import Aircraft, DesignMasses, FuelTank, Fuselage, ReferenceValues, Wing
from .cases import KINDS, CaseGroup, LoadCase, group_cases
from .interfaces import (AeroelasticSystem, AeroModel, AircraftReader, Executor,
                         LoadCaseGenerator, MassModel, Recovery, Selector, SizingInput, Sizer,
                         Solver, StructuralModel)
from .masses import MassCase
from .plugin import NoOptions, Plugin
from .results import (CUT_COMPONENTS, Constraint, CriticalCase, CutLoads, Envelope,
                      EnvelopePoint, HandOffCase, MonitoringStation, Response,
                      ResultsHandOff, SizingResult)
from .sized import SizedHandOff, SizedRegion, SizedStructure, SizedSurface
from .structure import DOF_PER_NODE, FEModel, LoadsReferenceAxis, SizingState

__all__ = [
    "Aircraft", "DesignMasses", "FuelTank", "Fuselage", "ReferenceValues", "Wing",
    "AeroGrid", "AeroReference", "ControlSurface", "KINDS", "CaseGroup", "LoadCase", "group_cases",
    "AeroelasticSystem", "AeroModel", "AircraftReader", "Executor", "LoadCaseGenerator",
    "MassModel", "Recovery", "Selector", "SizingInput", "Sizer", "Solver", "StructuralModel",
    "MassCase", "NoOptions", "Plugin", "CUT_COMPONENTS", "Constraint", "CriticalCase",
    "CutLoads", "Envelope", "EnvelopePoint", "HandOffCase", "MonitoringStation", "Response",
    "ResultsHandOff", "SizingResult",
    "SizedHandOff", "SizedRegion", "SizedStructure", "SizedSurface",
    "DOF_PER_NODE", "FEModel", "LoadsReferenceAxis", "SizingState",
]
