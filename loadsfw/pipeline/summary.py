"""What a run reports: :class:`RunSummary` (``loadsfw run``, also as ``--json``) with one
:class:`IterationSummary` per iteration (wing mass, its change Δm = m_i − m_(i−1), the
convergence flag of the loop's test, the phase and the stage wall times)."""
from __future__ import annotations

import dataclasses

from ..config import to_plain

TERMINAL_OK = ("converged", "done")


@dataclasses.dataclass(frozen=True)
class IterationSummary:
    index: int
    wing_mass: float | None
    delta_abs: float | None
    delta_rel: float | None
    converged: bool
    n_cases: int
    n_critical: int
    phase: str = "flexible"          # or "rigid-estimate" (docs/loop.md)
    stage_times: dict = dataclasses.field(default_factory=dict)     # stage → s


@dataclasses.dataclass(frozen=True)
class RunSummary:
    """What ``loadsfw run`` reports at the end (also as ``--json``)."""

    run_id: int
    status: str
    message: str | None
    iterations: tuple[IterationSummary, ...]
    store: str
    output_dir: str
    masses: dict

    @property
    def exit_code(self) -> int:
        return {"converged": 0, "done": 0, "incomplete": 3, "not_converged": 4}.get(self.status, 1)

    def to_json(self) -> dict:
        return to_plain(dataclasses.asdict(self)) | {"exit_code": self.exit_code}
