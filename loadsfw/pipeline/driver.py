"""The loads–sizing loop (DESIGN.md section 1), driven through the registry.

One iteration (:mod:`.iteration`): structure → mass cases → monitoring stations → load
cases → solve every group of cases through the executor (:mod:`.solve`; status written
before and after each group, so a killed run resumes where it stopped) → envelope and
critical cases → sizing → convergence test on the wing mass. This module opens the store,
creates or resumes the run, runs the iterations (rigid-estimate passes, then the flexible
loop) and hands the results back at the end. Only this process writes the store.
"""
from __future__ import annotations

import logging
from pathlib import Path

from ..config import RunConfig
from ..contracts import SizingState
from ..errors import LoadsfwError, MissingCapability
from . import handoff, provenance, records, retention
from .aiccache import CachedAeroModel
from .events import Progress
from .iteration import IterationStage
from .solve import SolveStage
from .stages import read_aircraft
from .summary import TERMINAL_OK, IterationSummary, RunSummary
from .worker import format_exception

log = logging.getLogger("loadsfw.pipeline")

__all__ = ["IterationSummary", "Pipeline", "RunSummary", "TERMINAL_OK"]


class Pipeline(IterationStage, SolveStage):
    """Runs (or resumes) one configured run."""

    def __init__(self, config: RunConfig, progress: Progress | None = None) -> None:
        self.config = config
        self.progress = progress or Progress()
        self.registry = config.registry
        self._last = None          # (iteration, aircraft, fe, stations) of the last selection
        self._structure = None     # the StructuralModel of the loop

    # ------------------------------------------------------------------ store
    def open_store(self):
        from loadsfw.db import Base, Store
        self.registry.pm.hook.register_store_tables(metadata=Base.metadata)
        records.declare(Base.metadata)
        retention.declare(Base.metadata)
        out = Path(self.config.output.dir)
        out.mkdir(parents=True, exist_ok=True)
        return Store.open(self.config.output.store or out, h5_dir=out)

    def _create_run(self, store) -> int:
        cfg = self.config
        inputs = {str(cfg.aircraft.file): provenance.file_hash(cfg.aircraft.file)}
        if cfg.path is not None and Path(cfg.path).is_file():   # not for config text
            inputs[str(cfg.path)] = provenance.file_hash(cfg.path)
        for p in cfg.plugins:
            path = Path(p) if Path(p).is_absolute() else cfg.base_dir / p
            if path.is_file():
                inputs[str(path)] = provenance.file_hash(path)
        env = provenance.environment()
        return store.create_run(
            name=cfg.name, config_text=cfg.text, config_path=str(cfg.path or ""),
            input_hashes=inputs, package_version=env["package_version"],
            plugin_versions=self.registry.versions(), git_revision=provenance.git_revision(),
            host=env["host"], python_version=env["python_version"], platform=env["platform"],
            output_dir=str(Path(cfg.output.dir).resolve()))

    # ------------------------------------------------------------------ run
    def run(self, resume: int | None = None) -> RunSummary:
        store = self.open_store()
        try:
            return self._run(store, resume)
        finally:
            store.close()

    def _run(self, store, resume: int | None) -> RunSummary:
        cfg = self.config
        if resume is None:
            run_id = self._create_run(store)
        else:
            info = store.run(resume)
            if info.config_hash != cfg.hash:
                raise LoadsfwError(f"run {resume} was made with another config (hash "
                                   f"{info.config_hash[:12]}, this one {cfg.hash[:12]}); "
                                   f"resume needs the same config file")
            if info.status in TERMINAL_OK:
                self.progress.message(f"run {resume} is already {info.status}; nothing to do")
                return self._summary(store, resume)
            run_id = resume
            removed = store.arrays.cleanup()
            self.progress.message(f"resuming run {run_id}" +
                                  (f" ({removed} partial array files removed)" if removed else ""))
        store.set_run_status(run_id, "running")
        status, message = "failed", None
        try:
            status = self._loop(store, run_id, resume is not None)
        except MissingCapability as exc:
            status, message = "incomplete", str(exc)
        except LoadsfwError as exc:
            status, message = "failed", str(exc)
        except BaseException as exc:
            status = "interrupted" if isinstance(exc, KeyboardInterrupt) else "failed"
            store.set_run_status(run_id, status, format_exception(exc))
            raise
        if status in TERMINAL_OK and self._last is not None:
            self._hand_off(store, run_id)
        if status == "not_converged":
            message = (f"the wing mass did not converge in {cfg.loop.max_iterations} "
                       f"iterations (abs_tol {cfg.loop.abs_tol} kg, rel_tol {cfg.loop.rel_tol})")
        store.set_run_status(run_id, status, message)
        return self._summary(store, run_id)

    def _retain(self, store, run_id: int, finished: int) -> None:
        """Drop the arrays ``output.retain`` does not keep, now that iteration ``finished``
        is complete (:mod:`.retention`; idempotent, so a resumed run repeats it safely)."""
        for row in retention.apply(store, run_id, self.config.output.retain, finished):
            log.info("iteration %d: arrays of %d non-critical cases not retained "
                     "(%.1f MB freed)", row.iteration, len(row.cases),
                     (row.bytes_freed or 0) / 1e6)

    def _hand_off(self, store, run_id: int) -> None:
        """Give the final masses and critical loads back to the aircraft's reader."""
        index, aircraft, fe, stations = self._last
        reader = self.config.instantiate(self.config.aircraft.reader)
        out = Path(self.config.output.dir) / f"run_{run_id:04d}"
        out.mkdir(parents=True, exist_ok=True)
        results = handoff.gather(store, run_id, index, fe.lra, stations,
                                 structure=self._structure, aircraft=aircraft)
        path = reader.write_results(aircraft, results, out)
        if path is not None:
            store.add_array_ref(run_id, None, "results_handoff",
                                str(Path(path).resolve().relative_to(
                                    Path(self.config.output.dir).resolve())), "")
            self.progress.message(f"results written back: {path}")

    def _summary(self, store, run_id: int) -> RunSummary:
        info = store.run(run_id)
        loop = records.rows(store, run_id)
        its = tuple(IterationSummary(i.index, i.wing_mass, i.delta_abs, i.delta_rel,
                                     bool(i.converged), i.n_cases, i.n_critical,
                                     loop[i.index].phase if i.index in loop else "flexible",
                                     loop[i.index].stage_times if i.index in loop else {})
                    for i in store.iterations(run_id))
        masses = dict(its and store.iterations(run_id)[-1].masses or {})
        return RunSummary(run_id, info.status, info.message, its, store.url,
                          str(Path(self.config.output.dir).resolve()), masses)

    # ------------------------------------------------------------------ the loop
    def _stage(self, iteration: int, name: str, method, announce: bool = True) -> object:
        """Instantiate a stage's method (a missing capability stops the run here)."""
        if announce:
            self.progress.stage(iteration, name)
        if method is None:
            raise MissingCapability(f"stopped before stage '{name}': the config names no "
                                    f"method for it")
        try:
            return self.config.instantiate(method)
        except MissingCapability as exc:
            raise MissingCapability(f"stopped before stage '{name}': {exc}") from None

    def _loop(self, store, run_id: int, resuming: bool) -> str:
        cfg, lp = self.config, self.config.loop
        self.progress.stage(0, "aircraft")
        aircraft = read_aircraft(cfg)
        structure = self._stage(0, "structure", cfg.structure, announce=False)
        self._structure = structure     # the hand-off writes its sized state (handoff.py)

        done_iters = [i for i in store.iterations(run_id) if i.status == "done"]
        start = done_iters[-1].index + 1 if done_iters else 0
        if resuming and start > 0:     # a kill between an iteration's end and its thinning
            self._retain(store, run_id, start - 1)
        if resuming and start > 0 and done_iters[-1].converged:
            return "converged"
        stored = store.sizing(run_id, start)
        sizing = (SizingState(stored.names, stored.values, stored.lower, stored.upper,
                              stored.components, stored.regions, stored.units)
                  if stored is not None else structure.initial_sizing(aircraft))
        if stored is None and start > 0:
            raise LoadsfwError(f"run {run_id}: iteration {start - 1} is done but the sizing of "
                               f"iteration {start} was not stored; the store is inconsistent")
        # the phase of each iteration: rigid-estimate passes first (loop.initial), then the
        # flexible loop; on resume the stored phases say where the run was
        phases = records.rows(store, run_id)
        n_rigid = sum(1 for i in done_iters if phases.get(i.index) is not None
                      and phases[i.index].phase == "rigid-estimate")
        last = phases.get(start - 1)
        # (an analysis-only run, without a sizer, has nothing to estimate)
        rigid = lp.initial == "rigid-estimate" and cfg.sizing is not None and (
            start == 0 or (last is not None and last.phase == "rigid-estimate"
                           and not last.phase_converged))
        aero_model = self._stage(0, "aero", cfg.aero, announce=False) \
            if cfg.aero is not None else None
        grid = aero_model.build(aircraft) if aero_model is not None else None
        if aero_model is not None and lp.aic_cache:
            gb = lp.aic_cache_max_gb
            aero_model = CachedAeroModel(aero_model, Path(cfg.output.dir) / "cache" / "aic",
                                         max_bytes=None if gb is None else gb * 1e9)
        fe = None
        index = start
        while True:
            if rigid and n_rigid >= lp.initial_iterations:
                rigid = False
            if not rigid and index - n_rigid >= lp.max_iterations:
                return "not_converged"
            phase = "rigid-estimate" if rigid else "flexible"
            store.begin_iteration(run_id, index)
            records.begin(store, run_id, index, phase)
            store.record_sizing(run_id, index, sizing.names, sizing.values, sizing.lower,
                                sizing.upper, sizing.components, sizing.regions, sizing.units)
            fe, converged = self._iteration(store, run_id, index, aircraft, structure, sizing,
                                            fe, aero_model, grid, rigid)
            self._retain(store, run_id, index)
            if converged is None:        # no sizer: one analysis pass
                return "done"
            sizing, fe, ok = converged
            index += 1
            if rigid:
                n_rigid += 1
                rigid = not ok
            elif ok:
                return "converged"
