"""One iteration of the loads–sizing loop (DESIGN.md section 1, docs/loop.md):

structure → mass cases → load cases and monitoring stations → solve (:mod:`.solve`) →
envelope and critical cases → sizing of the critical cut loads → rebuilt structure and the
convergence test on the component mass: |Δm| < abs_tol and |Δm|/m < rel_tol with
Δm = m_new − m_old (a rigid-estimate pass: |Δm|/m < initial_rel_tol only) → the records
(stage wall times, loop_iterations row) and the PNG figures of the iteration.
"""
from __future__ import annotations

import contextlib
import dataclasses
import logging
import time
from pathlib import Path

import numpy as np

from ..contracts import CutLoads, Envelope, SizingInput
from ..errors import InputError, MissingCapability, SolutionError
from . import figures, records
from .aiccache import CachedAeroModel

log = logging.getLogger("loadsfw.pipeline")


class Clock:
    """``with clock(name):`` adds the block's wall time [s] to ``times[name]``."""

    def __init__(self, times: dict) -> None:
        self.times = times

    @contextlib.contextmanager
    def __call__(self, name: str):
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.times[name] = self.times.get(name, 0.0) + time.perf_counter() - t0


class IterationStage:
    """The body of one iteration of :class:`~loadsfw.pipeline.driver.Pipeline` (a mixin:
    it uses the pipeline's ``config``, ``progress``, ``_stage``, ``_solve`` and sets
    ``_last``)."""

    def _iteration(self, store, run_id, index, aircraft, structure, sizing, fe,
                   aero_model, grid, rigid: bool = False):
        """Run iteration ``index``; returns ``(fe, None)`` without a sizer, else
        ``(fe, (new sizing, new fe, converged))``."""
        cfg = self.config
        times: dict[str, float] = {}
        t_iter = time.perf_counter()
        clock = Clock(times)
        n_aic0 = aero_model.n_tables() if isinstance(aero_model, CachedAeroModel) else 0
        if fe is None:
            self.progress.stage(index, "structure")
            with clock("structure"):
                fe = structure.build(aircraft, sizing)
        with clock("masses"):
            masses_model = self._stage(index, "masses", cfg.masses)
            mass_cases = masses_model.mass_cases(aircraft, fe)
            if not mass_cases:
                raise SolutionError(f"mass model {masses_model.name!r} produced no mass cases")
            store.add_mass_cases(run_id, index, mass_cases)
            self._store_model_arrays(store, run_id, index, fe, mass_cases)
        with clock("cases"):
            generator = self._stage(index, "cases", cfg.cases)
            cases = generator.generate(aircraft, mass_cases)
            by_name = {m.name: m for m in mass_cases}
            unknown = sorted({c.mass_case for c in cases} - set(by_name))
            if unknown:
                raise SolutionError(f"load case generator {generator.name!r} refers to mass "
                                    f"cases {unknown} that the mass model did not produce")
            solver_cfgs = None
            if rigid:
                cases, solver_cfgs = self._rigid_cases(cases)
            store.add_load_cases(run_id, index, cases)
            recovery = self._stage(index, "recovery", cfg.recovery)
            stations = tuple(recovery.stations(aircraft, fe))
            store.add_monitor_stations(run_id, index, stations)
        self._solve(store, run_id, index, aircraft, fe, by_name, aero_model, grid, recovery,
                    stations, cases, solver_cfgs, times)
        n_aic_solve = (aero_model.n_tables() - n_aic0
                       if isinstance(aero_model, CachedAeroModel) else None)

        self.progress.stage(index, "selection")
        with clock("selection"):
            cut, envelope = self._select(store, run_id, index, stations)
        self._last = (index, aircraft, fe, stations)
        rows = envelope.critical_rows(cut)
        n_crit = len({(c.case, c.snapshot) for c in envelope.critical})
        wing = cfg.loop.component
        mass_now = fe.component_mass.get(wing)

        if cfg.sizing is None:
            store.finish_iteration(run_id, index, masses=dict(fe.component_mass),
                                   wing_mass=mass_now, delta_abs=None, delta_rel=None,
                                   converged=False, n_cases=len(cases), n_critical=n_crit)
            self._finish_records(store, run_id, index, times, t_iter, False,
                                 n_aic_solve)
            self.progress.iteration_done(index, mass_now, None, False)
            return fe, None

        with clock("sizing"):
            sizer = self._stage(index, "sizing", cfg.sizing)
            critical_cut = CutLoads(tuple(cut.case_names[i] for i in rows),
                                    tuple(cut.snapshots[i] for i in rows), cut.times[rows],
                                    cut.station_names, cut.values[rows])
            result = sizer.size(SizingInput(aircraft, structure, fe, sizing, stations,
                                            critical_cut, index, by_name, aero_model, grid,
                                            tuple(cases)))
            store.record_constraints(run_id, index, result.constraints)
        with clock("rebuild"):
            new_fe = structure.build(aircraft, result.sizing)
        if wing not in new_fe.component_mass:
            raise SolutionError(f"the structural model has no component {wing!r} to test "
                                f"convergence on; components: {sorted(new_fe.component_mass)}")
        m_new, m_old = new_fe.component_mass[wing], mass_now
        delta = m_new - m_old
        rel = abs(delta) / abs(m_new) if m_new else None
        if not np.isfinite(m_new) or m_new <= 0:
            raise SolutionError(f"iteration {index}: sizing gave a {wing} mass of {m_new} kg")
        if rigid:       # the estimate is a start point: a relative test of its own
            ok = rel is not None and rel < cfg.loop.initial_rel_tol
        else:
            ok = abs(delta) < cfg.loop.abs_tol and rel is not None and rel < cfg.loop.rel_tol
        store.record_sizing(run_id, index + 1, result.sizing.names, result.sizing.values,
                            result.sizing.lower, result.sizing.upper, result.sizing.components,
                            result.sizing.regions, result.sizing.units)
        # a rigid-estimate pass never converges the run: its flag ends the estimate only
        store.finish_iteration(run_id, index, masses=dict(new_fe.component_mass),
                               wing_mass=m_new, delta_abs=delta, delta_rel=rel,
                               converged=ok and not rigid, n_cases=len(cases),
                               n_critical=n_crit)
        with clock("figures"):
            self._figures(store, run_id, index, result.sizing, rigid)
        self._finish_records(store, run_id, index, times, t_iter, ok and rigid,
                             n_aic_solve)
        self.progress.iteration_done(index, m_new, delta, ok and not rigid)
        return fe, (result.sizing, new_fe, ok)

    def _select(self, store, run_id, index, stations):
        """The cut loads of the iteration from the store and their envelope (every
        configured selector, their critical cases merged): ``(cut loads, envelope)``,
        the envelope stored."""
        cfg = self.config
        table = store.cut_loads(run_id, index)  # NaN: a snapshot without that station
        if np.isinf(table.values).any() or np.all(np.isnan(table.values),
                                                  axis=(0, 2)).any():
            raise SolutionError(f"iteration {index}: the store has a station without any "
                                f"cut load, or infinite cut loads; the run is "
                                f"inconsistent")
        cut = CutLoads(table.case_names, table.snapshots, table.times,
                       table.station_names, table.values)
        if not cfg.selection:
            raise MissingCapability("stopped before stage 'selection': the config names "
                                    "no selector")
        envelopes = [self._stage(index, "selection", m).select(cut, stations)
                     for m in cfg.selection]
        points = tuple(p for e in envelopes for p in e.points)
        critical = tuple({(c.case, c.snapshot, c.station, c.reason): c
                          for e in envelopes for c in e.critical}.values())
        envelope = Envelope(points, critical)
        store.record_selection(run_id, index, envelope.points, envelope.critical)
        return cut, envelope

    def _rigid_cases(self, cases):
        """The cases of a rigid-estimate pass: the balanced (trim) cases of the matrix —
        the V-n maneuvers and the Pratt–Walker gust cases — solved by the trim solver
        with the structure's flexibility off (docs/loop.md)."""
        cfg = self.config
        trims = [c for c in cases if c.kind == "trim"]
        if not trims:
            raise InputError("loop.initial: rigid-estimate needs balanced (trim) cases, the "
                             "case generator made none; use loop.initial: config")
        mc = cfg.solvers.get("trim")
        if mc is None:
            from ..config import MethodConfig
            mc = MethodConfig("solver", "trim", self.registry.get("solver", "trim").Options())
        if mc.options is None or "flexible" not in {f.name for f in
                                                    dataclasses.fields(mc.options)}:
            raise InputError(f"loop.initial: rigid-estimate needs a trim solver with a "
                             f"'flexible' option; solvers.trim is {mc.method!r}")
        rigid = dataclasses.replace(mc, options=dataclasses.replace(mc.options,
                                                                    flexible=False))
        return trims, {"trim": rigid}

    def _finish_records(self, store, run_id, index, times, t_iter, phase_ok, new):
        times["total"] = time.perf_counter() - t_iter
        records.finish(store, run_id, index, stage_times=times, phase_converged=phase_ok,
                       aic_new=new)
        log.info("iteration %d: %s", index, ", ".join(f"{k} {v:.1f} s"
                                                      for k, v in times.items()))

    def _figures(self, store, run_id, index, sizing, rigid: bool) -> None:
        """The PNGs of an iteration (sizing after it) and of the history so far."""
        lp = self.config.loop
        if not lp.figures:
            return
        out = Path(self.config.output.dir)
        phase = "rigid estimate" if rigid else "flexible"
        rel = f"run_{run_id:04d}/iter_{index:03d}/sizing.png"
        figures.sizing_distribution(sizing, out / rel, f"run {run_id}, iteration {index} "
                                                       f"({phase}): sizing after the sizer")
        store.add_array_ref(run_id, index, "sizing_png", rel, "")
        phases = {k: r.phase for k, r in records.rows(store, run_id).items()}
        its = store.iterations(run_id)
        rel = f"run_{run_id:04d}/convergence.png"
        figures.convergence_history(its, phases, out / rel, lp.component,
                                    f"run {run_id}: {lp.component} mass history")
        store.add_array_ref(run_id, None, "convergence_png", rel, "")

    def _store_model_arrays(self, store, run_id, index, fe, mass_cases) -> None:
        rel = f"run_{run_id:04d}/iter_{index:03d}/model.h5"
        arrays = {"K_aa": fe.K_aa, "M_aa": fe.M_aa, "lra/xyz": fe.lra.xyz,
                  "lra/node_ids": fe.lra.node_ids, "lra/parent": fe.lra.parent}
        for k, m in enumerate(mass_cases):
            arrays[f"mass_cases/{k:03d}/M_aa"] = m.M_aa
        store.arrays.write(rel, arrays, attrs={"mass_cases": [m.name for m in mass_cases]})
        for name in ("K_aa", "M_aa"):
            store.add_array_ref(run_id, index, name, rel, name)
