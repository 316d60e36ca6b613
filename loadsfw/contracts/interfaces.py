"""The interfaces of the design (DESIGN.md section 3).

Each family is a small abstract class; a method is a subclass with a ``name`` registered
through the ``loadsfw`` pluggy hooks (:mod:`loadsfw.hookspecs`). The pipeline only ever
talks to these interfaces.
"""
from __future__ import annotations

import abc
import dataclasses
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import scipy.sparse as sp

from .aero import AeroGrid
from .cases import CaseGroup, LoadCase
from .masses import MassCase
from .plugin import Plugin
from ..errors import MissingCapability
from .results import CutLoads, Envelope, MonitoringStation, Response, SizingResult
from .sized import SizedStructure
from .structure import FEModel, SizingState

if TYPE_CHECKING:  # the Aircraft model lives in its own module
    from .aircraft import Aircraft


class AircraftReader(Plugin, abc.ABC):
    """File → :class:`~loadsfw.contracts.aircraft.Aircraft`."""

    family = "reader"
    suffixes: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def can_read(cls, path: Path) -> bool:
        """Whether this reader recognises ``path`` (used when a config names no reader)."""
        return Path(path).suffix.lower() in cls.suffixes

    @abc.abstractmethod
    def read(self, path: Path) -> Aircraft:
        """Read the aircraft; bad input raises :class:`loadsfw.errors.InputError`."""

    def inspect(self, path: Path) -> dict:
        """JSON-serialisable summary of ``path`` for ``loadsfw inspect``."""
        raise NotImplementedError(f"reader {self.name!r} has no inspect summary")

    def format_inspect(self, summary: dict) -> str | None:
        """Human-readable text of an :meth:`inspect` summary (``None``: a generic layout)."""
        return None

    def write_results(self, aircraft: Aircraft, results, out_dir: Path) -> Path | None:
        """Write a copy of the input with the run's results (masses, critical loads) in
        the input's own format; ``None``: this reader writes nothing back."""
        return None


class StructuralModel(Plugin, abc.ABC):
    """``Aircraft`` + ``SizingState`` → :class:`FEModel`.

    Optional methods the sizers look up (``getattr``; absent means "not offered"):

    * ``sizing_problem(task, options) -> (problem, free, component mass vectors)``: the
      model's own sizing problem (docs/sizing.md "Sizing problems of other structural
      models"; the box-beam adapter otherwise); a problem that holds one analysis'
      internal loads may offer ``reanalyse(x)`` (the fully-stressed sizer's
      ``reanalyses``);
    * ``stringer_pitches(aircraft) -> {stringer variable: pitch [m]}``: the cover panels
      of the stiffening-ratio rule (sizer option ``stringer_skin_ratio``,
      :mod:`loadsfw.sizing.proportions`); without it the rule does not apply.
    """

    family = "structure"

    @abc.abstractmethod
    def initial_sizing(self, aircraft: Aircraft) -> SizingState:
        """The sizing variables with their starting values and bounds."""

    @abc.abstractmethod
    def build(self, aircraft: Aircraft, sizing: SizingState) -> FEModel:
        """Stiffness and structural mass for the given sizing."""

    def sized_structure(self, aircraft: Aircraft, sizing: SizingState) -> SizedStructure:
        """The sized wingbox of ``sizing`` as a model-neutral :class:`SizedStructure`
        (:mod:`loadsfw.contracts.sized`: per lifting-surface component segment, regions in
        CS eta with the skin thickness of every bay, web thickness and cap areas of every
        spar, stringer area per bay, the file's spar uID of each web; ``notes`` on what of
        the sizing has no place there), which the results hand-off gives the aircraft's
        reader to write back (:mod:`loadsfw.pipeline.handoff`). A sizing that is not this
        model's (a variable unknown or missing) raises
        :class:`~loadsfw.errors.InputError` naming the variable. Optional: by default
        :class:`~loadsfw.errors.MissingCapability` (the hand-off then carries masses and
        loads only, with this message as its note)."""
        name = getattr(self, "name", "") or type(self).__name__
        raise MissingCapability(f"writing the sized structure back is not implemented for "
                                f"the structural model {name!r}: it has no "
                                f"sized_structure(aircraft, sizing) "
                                f"(loadsfw.contracts.StructuralModel)")


class MassModel(Plugin, abc.ABC):
    """→ the mass cases (structure + secondary masses + fuel + payload)."""

    family = "masses"

    @abc.abstractmethod
    def mass_cases(self, aircraft: Aircraft, fe: FEModel) -> list[MassCase]:
        """All mass cases, each with its a-set mass matrix, in a deterministic order."""


class AeroModel(Plugin, abc.ABC):
    """Panels, aerodynamic influence coefficients and splines."""

    family = "aero"

    @abc.abstractmethod
    def build(self, aircraft: Aircraft) -> AeroGrid:
        """The panel model."""

    @abc.abstractmethod
    def aic(self, grid: AeroGrid, mach: float, reduced_frequencies: Sequence[float]) -> Any:
        """Q_jj for each reduced frequency k = ωc/2V: complex array (n_k_freq, n_j, n_j)
        mapping the onset normalwash w/V at the control points (the free-stream component
        along the panel normal, positive for +α on a wing) to the pressure-coefficient jumps
        ΔCp (positive along the normal)."""

    @abc.abstractmethod
    def spline(self, grid: AeroGrid, fe: FEModel) -> sp.csr_array:
        """T_ka (6 n_k, 6 n_a): panel displacements u_k = T_ka u_a; forces P_a = T_kaᵀ P_k."""

    def derivatives(self, grid: AeroGrid, mach: float, area: float, chord: float,
                    span: float, point) -> dict | None:
        """Rigid coefficients and derivatives ``{coefficient: {variable: value}}`` about
        ``point`` (``"0"`` the value at zero state; rates non-dimensional, p b/2V …);
        ``None``: this model does not provide them."""
        return None


class LoadCaseGenerator(Plugin, abc.ABC):
    """→ the load cases (FAR-25 matrix)."""

    family = "cases"

    @abc.abstractmethod
    def generate(self, aircraft: Aircraft, mass_cases: Sequence[MassCase]) -> list[LoadCase]:
        """All cases, uniquely named, in a deterministic order."""

    def summary(self, aircraft: Aircraft, mass_cases: Sequence[MassCase]) -> dict | None:
        """JSON-serialisable summary for ``loadsfw cases CONFIG`` (design speeds, counts,
        the case list); ``None``: the CLI lists the generated cases."""
        return None

    def format_summary(self, summary: dict) -> str | None:
        """Text of a :meth:`summary` for a terminal (``None``: a generic table)."""
        return None

    def plot(self, aircraft: Aircraft, mass_cases: Sequence[MassCase], out_dir: Path
             ) -> list[Path] | None:
        """Diagrams (V-n) as PNG files in ``out_dir``; ``None``: this generator draws none."""
        return None


@dataclasses.dataclass(frozen=True)
class AeroelasticSystem:
    """Everything a solver needs for one group of cases (one mass case, Mach, altitude).

    It is pickled to workers, so it holds data and method objects, no open files.
    """

    aircraft: Any
    fe: FEModel
    mass_case: MassCase
    aero_model: AeroModel | None = None
    aero_grid: AeroGrid | None = None
    mach: float = 0.0
    altitude: float = 0.0


class Solver(Plugin, abc.ABC):
    """Cases of one kind → responses. ``kind`` is the case kind it solves.

    ``process_local`` names per-process caches (attribute → factory, e.g. AICs per Mach):
    created empty with the solver and again in every worker it is pickled to, never sent.
    """

    family = "solver"
    kind: ClassVar[str] = ""
    process_local: ClassVar[dict[str, Callable[[], Any]]] = {}

    def __init__(self, options: Any = None) -> None:
        super().__init__(options)
        self._new_process_local()

    def _new_process_local(self) -> None:
        for name, make in self.process_local.items():
            setattr(self, name, make())

    def __getstate__(self):
        return {k: v for k, v in self.__dict__.items() if k not in self.process_local}

    def __setstate__(self, state) -> None:
        self.__dict__.update(state)
        self._new_process_local()

    @abc.abstractmethod
    def solve(self, system: AeroelasticSystem, cases: Sequence[LoadCase]) -> list[Response]:
        """Solve all cases of one group (one factorisation serves them all). A case that
        cannot be solved raises :class:`loadsfw.errors.SolutionError` naming the case."""


class Recovery(Plugin, abc.ABC):
    """Responses → cut loads at monitoring stations."""

    family = "recovery"

    @abc.abstractmethod
    def stations(self, aircraft: Aircraft, fe: FEModel) -> list[MonitoringStation]:
        """The monitoring stations (automatic along the LRA tree, plus configured ones)."""

    @abc.abstractmethod
    def recover(self, system: AeroelasticSystem, stations: Sequence[MonitoringStation],
                responses: Sequence[Response]) -> CutLoads:
        """Cut loads of every response (all its snapshots) at every station."""


class Selector(Plugin, abc.ABC):
    """Cut loads of all cases → envelope and critical cases."""

    family = "selector"

    @abc.abstractmethod
    def select(self, cut: CutLoads, stations: Sequence[MonitoringStation]) -> Envelope:
        """Envelope rows and the critical case snapshots with their reasons."""


@dataclasses.dataclass(frozen=True)
class SizingInput:
    """What a sizer receives: the model, the current sizing and the critical loads."""

    aircraft: Any
    structure: StructuralModel
    fe: FEModel
    sizing: SizingState
    stations: tuple[MonitoringStation, ...]
    critical: CutLoads
    iteration: int
    #: what the aeroelastic constraints of a sizer need (optional: a pure stress sizer
    #: ignores them): the mass cases by name, the AeroModel and its grid, and the load
    #: cases of the iteration (their flight conditions: Mach, altitude, speeds)
    mass_cases: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    aero_model: Any = None
    grid: Any = None
    cases: tuple = ()


class Sizer(Plugin, abc.ABC):
    """Critical loads + constraints → a new :class:`SizingState`."""

    family = "sizer"

    @abc.abstractmethod
    def size(self, task: SizingInput) -> SizingResult:
        """The new sizing and the constraint values at it (ultimate = 1.5 × limit loads)."""


class Executor(Plugin, abc.ABC):
    """Runs groups of cases, yielding each group's outcome as soon as it is known."""

    family = "executor"

    @abc.abstractmethod
    def map(self, task: Callable[[Any, Any], Any], items: Sequence[Any], shared: Any = None
            ) -> Iterator[tuple[int, Any, BaseException | None]]:
        """Call ``task(shared, item)`` for every item; yield ``(index, result, error)`` in
        completion order. ``shared`` (the model, the mass cases, the solvers: megabytes) is
        sent to each worker once, the items (a few load cases each) per call. An exception
        inside a task is yielded as ``error`` (the run records it per case); it never stops
        the other items."""

    def close(self) -> None:
        """Release workers."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


__all__ = [
    "AircraftReader", "StructuralModel", "MassModel", "AeroModel", "LoadCaseGenerator",
    "Solver", "Recovery", "Selector", "Sizer", "Executor", "AeroelasticSystem", "SizingInput",
    "CaseGroup",
]
