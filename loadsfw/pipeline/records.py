"""The loop's own store table, ``loop_iterations``: what kind of iteration each one was and
how long its stages took.

One row per (run, iteration index): ``phase`` is ``"rigid-estimate"`` (a pass of the
initial rigid-aircraft loads estimate, docs/loop.md) or ``"flexible"`` (an iteration of
the loads–sizing loop proper); ``phase_converged`` marks the rigid pass that ended the
estimate; ``stage_times`` maps stage → wall time [s] of the latest session that ran the
iteration; ``aic_new`` counts the AIC tables the iteration's case solutions added to the
AIC cache (0: all their AICs came from earlier iterations).
Query it with ``loadsfw sql``::

    SELECT i."index", l.phase, i.wing_mass, i.delta_abs, l.stage_times
      FROM iterations i JOIN loop_iterations l
        ON l.run_id = i.run_id AND l.iteration = i."index" WHERE i.run_id = 1;
"""
from __future__ import annotations

import dataclasses

import sqlalchemy as sa

TABLE = "loop_iterations"
PHASES = ("rigid-estimate", "flexible")


def iteration_table(metadata: sa.MetaData, name: str, *columns: sa.Column) -> sa.Table:
    """A pipeline table with one row per (run, iteration) — ``id``, ``run_id`` (cascading
    with its run), ``iteration`` and ``columns`` — on ``metadata`` (idempotent)."""
    if name in metadata.tables:
        return metadata.tables[name]
    return sa.Table(
        name, metadata,
        sa.Column("id", sa.Integer, primary_key=True),
        sa.Column("run_id", sa.Integer, sa.ForeignKey("runs.id", ondelete="CASCADE"),
                  nullable=False),
        sa.Column("iteration", sa.Integer, nullable=False),
        *columns,
        sa.UniqueConstraint("run_id", "iteration", name=f"uq_{name}_run_iteration"))


def declare(metadata: sa.MetaData) -> sa.Table:
    """The table on ``metadata`` (idempotent)."""
    return iteration_table(
        metadata, TABLE,
        sa.Column("phase", sa.String(20), nullable=False),
        sa.Column("phase_converged", sa.Boolean, nullable=False, default=False),
        sa.Column("stage_times", sa.JSON),
        sa.Column("aic_new", sa.Integer))


@dataclasses.dataclass(frozen=True)
class LoopRow:
    iteration: int
    phase: str
    phase_converged: bool
    stage_times: dict
    aic_new: int | None


def _table(store) -> sa.Table:
    from loadsfw.db import Base
    return declare(Base.metadata)


def begin(store, run_id: int, index: int, phase: str) -> None:
    """Record the phase of iteration ``index`` (kept if the row exists: a resume)."""
    if phase not in PHASES:
        raise ValueError(f"phase {phase!r}: expected one of {PHASES}")
    t = _table(store)
    with store.session() as s:
        row = s.execute(sa.select(t.c.id).where(t.c.run_id == run_id,
                                                t.c.iteration == index)).first()
        if row is None:
            s.execute(t.insert().values(run_id=run_id, iteration=index, phase=phase,
                                        phase_converged=False, stage_times={}))


def finish(store, run_id: int, index: int, *, stage_times: dict, phase_converged: bool,
           aic_new: int | None) -> None:
    t = _table(store)
    times = {k: round(float(v), 3) for k, v in stage_times.items()}
    with store.session() as s:
        s.execute(t.update().where(t.c.run_id == run_id, t.c.iteration == index).values(
            stage_times=times, phase_converged=bool(phase_converged), aic_new=aic_new))


def rows(store, run_id: int) -> dict[int, LoopRow]:
    """iteration index → its row (iterations of runs made before this table: absent)."""
    t = _table(store)
    with store.session() as s:
        out = s.execute(sa.select(t).where(t.c.run_id == run_id).order_by(t.c.iteration))
        return {r.iteration: LoopRow(r.iteration, r.phase, bool(r.phase_converged),
                                     dict(r.stage_times or {}), r.aic_new)
                for r in out}
