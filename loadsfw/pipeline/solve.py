"""The solve stage of an iteration: the unfinished load cases, grouped (same kind, mass
case, Mach, altitude), run through the configured executor, each group's responses written
to its own HDF5 file and its outcomes and cut loads to SQL as soon as it returns — the
status before and after every group is what a killed run resumes from (docs/loop.md)."""
from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..contracts import group_cases
from ..errors import MissingCapability, SolutionError
from .aiccache import CachedAeroModel
from .worker import GroupContext, GroupTask, format_exception, run_group


@dataclasses.dataclass(frozen=True)
class Outcome:
    """One case's row of ``case_results`` (``h5_file``/``h5_path``: where its arrays are)."""

    name: str
    status: str
    error: str | None
    wall_time: float
    outputs: dict
    h5_file: str | None
    h5_path: str | None


def group_file(run_id: int, index: int, kind: str, group_index: int) -> str:
    """The HDF5 file (relative to the store's h5_dir) of one solved group."""
    return f"run_{run_id:04d}/iter_{index:03d}/{kind}_{group_index:05d}.h5"


class SolveStage:
    """The solve stage of :class:`~loadsfw.pipeline.driver.Pipeline` (a mixin: it uses the
    pipeline's ``config``, ``registry``, ``progress`` and ``_stage``)."""

    def _solve(self, store, run_id, index, aircraft, fe, mass_cases, aero_model, grid,
               recovery, stations, cases, solver_cfgs=None, times=None) -> None:
        """Solve the unfinished cases (``solver_cfgs``: kind → MethodConfig replacing the
        config's solvers, e.g. the rigid trim); ``times`` gets solve-kind wall times [s]."""
        cfg = self.config
        times = {} if times is None else times
        status = store.case_status(run_id, index)
        todo = [c for c in cases if status.get(c.name) != "done"]
        self.progress.cases_start(index, len(cases), len(cases) - len(todo))
        if not todo:
            return
        groups = group_cases(todo)
        solvers, missing = {}, {}
        for kind in sorted({g.kind for g in groups}):
            mc = (solver_cfgs or {}).get(kind) or cfg.solvers.get(kind)
            try:
                if mc is None:
                    from ..config import MethodConfig
                    self.registry.solver_for(kind)
                    mc = MethodConfig("solver", kind, self.registry.get("solver", kind).Options())
                solvers[kind] = self._stage(index, f"solve {kind}", mc)
            except MissingCapability as exc:
                missing[kind] = str(exc)
        # the kinds that can be solved are solved (and stored: a later version resumes
        # from them); a kind without its solver stops the run afterwards, named
        groups = [g for g in groups if g.kind in solvers]
        # the AICs of a Mach come from the AIC cache (once computed, by any worker): groups
        # that run at the same time should not need the same missing table, so the Mach
        # varies fastest (with the cache off, one Mach's groups stay together for the
        # solvers' own last-table caches)
        if isinstance(aero_model, CachedAeroModel):
            groups.sort(key=lambda g: (g.kind, g.cases[0].mass_case,
                                       round(g.cases[0].mach, 6), g.cases[0].altitude))
        else:
            groups.sort(key=lambda g: (g.kind, round(g.cases[0].mach, 6),
                                       g.cases[0].altitude, g.cases[0].mass_case))
        context = GroupContext(aircraft, fe, dict(mass_cases), aero_model, grid, stations,
                               solvers, recovery)
        tasks = [GroupTask(gi, g.kind, g.cases) for gi, g in enumerate(groups)]
        executor = self._stage(index, "executor", cfg.executor)
        failures = []
        with executor:
            for g in groups:
                store.mark_running(run_id, index, g.names)
            t0 = time.perf_counter()
            for gi, result, error in executor.map(run_group, tasks, shared=context):
                group = groups[gi]
                if result is not None:     # summed over workers: the kinds' shares
                    key = f"solve {group.kind} (worker sum)"
                    times[key] = times.get(key, 0.0) + result.wall_time
                if error is not None:
                    text = format_exception(error)
                    outcomes = [Outcome(n, "failed", text, 0.0, {}, None, None)
                                for n in group.names]
                    store.record_outcomes(run_id, index, outcomes)
                    failures.append((group.names[0], text))
                else:
                    failures += self._record_group(store, run_id, index, group, result)
                self.progress.cases_advance(len(group.cases))
            times["solve (wall)"] = times.get("solve (wall)", 0.0) + time.perf_counter() - t0
        if failures:
            n = len(failures)
            first, text = failures[0]
            raise SolutionError(f"{n} load case(s) failed in iteration {index}; first: "
                                f"{first}: {text.splitlines()[-1] if text else ''} "
                                f"(loadsfw cases RUN lists them; fix and --resume)")
        if missing:
            kind = sorted(missing)[0]
            n_miss = sum(1 for c in todo if c.kind in missing)
            text = missing[kind]
            if not text.startswith("stopped before stage"):
                text = f"stopped before stage 'solve {kind}': {text}"
            raise MissingCapability(
                f"{text} ({n_miss} cases of kinds {sorted(missing)} not solved; the "
                f"{len(todo) - n_miss} others are stored)")

    def _record_group(self, store, run_id, index, group, result):
        rel = group_file(run_id, index, group.kind, result.index)
        arrays, outcomes = {}, []
        per_case = result.wall_time / max(len(group.cases), 1)
        for k, r in enumerate(result.responses):
            key = f"case_{k:05d}"
            arrays[f"{key}/P_a"] = r.P_a
            if r.time is not None:
                arrays[f"{key}/time"] = r.time
            for name, arr in r.arrays.items():
                arrays[f"{key}/{name}"] = np.asarray(arr)
            outcomes.append(Outcome(r.case, "done", None, per_case, dict(r.outputs),
                                    rel, key))
        if arrays:
            store.arrays.write(rel, arrays, attrs={"cases": [r.case for r in result.responses],
                                                   "worker": result.worker})
        outcomes += [Outcome(f.case, "failed", f.error, per_case, {}, None, None)
                     for f in result.failures]
        store.record_outcomes(run_id, index, outcomes, result.cut)
        return [(f.case, f.error) for f in result.failures]
