"""Output retention: the bulky arrays of the non-critical cases of finished iterations
are dropped from the HDF5 side of the store (``output.retain``, docs/loop.md).

What stays, always: every SQL row — case results and their outputs, cut loads at every
monitoring station and snapshot, envelopes, critical cases, sizing, constraints — and the
model arrays of every iteration (K_aa, M_aa, mass cases). What is dropped from a finished
iteration: the arrays (nodal loads P_a, time vector, time histories, …) of the cases that
carry loads (P_a with at least one row) and are not critical there. Stability cases
(flutter: no loads, small V-g arrays) keep theirs.

Policies (``output.retain``):

``all``       nothing is dropped (every array of every iteration);
``final``     the run's last iteration keeps every array, earlier iterations the critical
              cases' only: when iteration *i* has finished, iterations < *i* are thinned;
``critical``  every iteration keeps the critical cases' arrays only, thinned as soon as
              it has finished.

The space is really freed: a group file (``run_R/iter_I/<kind>_<group>.h5``) is rewritten
with the retained cases only (h5py's lossless dataset copy into a temporary file renamed
over the old one, :mod:`loadsfw.db.arrays` naming, so a killed rewrite leaves the old file
and at most a stray temp file) or deleted when it retains nothing. HDF5 does not shrink a
file when a dataset is deleted, hence the copy.

The store records it in the table ``array_retention`` (one row per run and iteration):
``state`` is ``"dropping"`` before any file is touched and ``"dropped"`` after the last;
``cases`` maps each dropped case to its former ``[h5_file, h5_path]``. Readers
(:mod:`loadsfw.report.source`) answer "not retained" for those. Dropping runs only after
the iteration's records are complete (``iterations.status = 'done'`` and its
``loop_iterations`` row), and is idempotent: a run killed while dropping repeats the
same rewrite on its next pass and gets the same files.
"""
from __future__ import annotations

import dataclasses
import logging
import os
from pathlib import Path

import sqlalchemy as sa

from .records import iteration_table

TABLE = "array_retention"
POLICIES = ("all", "final", "critical")
log = logging.getLogger("loadsfw.pipeline.retention")


def declare(metadata: sa.MetaData) -> sa.Table:
    """The table on ``metadata`` (idempotent)."""
    return iteration_table(
        metadata, TABLE,
        sa.Column("policy", sa.String(20), nullable=False),
        sa.Column("state", sa.String(20), nullable=False),
        sa.Column("cases", sa.JSON),
        sa.Column("files_rewritten", sa.Integer),
        sa.Column("files_removed", sa.Integer),
        sa.Column("bytes_freed", sa.BigInteger))


@dataclasses.dataclass(frozen=True)
class RetentionRow:
    iteration: int
    policy: str
    state: str
    cases: dict          # case → [h5_file, h5_path] it had
    files_rewritten: int | None
    files_removed: int | None
    bytes_freed: int | None


def _table() -> sa.Table:
    from loadsfw.db import Base
    return declare(Base.metadata)


def _exists(store) -> bool:
    """Stores written before this table (or opened without declaring it) have none."""
    with store.session() as s:
        return sa.inspect(s.connection()).has_table(TABLE)


def rows(store, run_id: int) -> dict[int, RetentionRow]:
    """iteration index → its retention row (iterations never thinned: absent)."""
    if not _exists(store):
        return {}
    t = _table()
    with store.session() as s:
        out = s.execute(sa.select(t).where(t.c.run_id == run_id).order_by(t.c.iteration))
        return {r.iteration: RetentionRow(r.iteration, r.policy, r.state, dict(r.cases or {}),
                                          r.files_rewritten, r.files_removed, r.bytes_freed)
                for r in out}


def dropped_refs(store, run_id: int) -> set[tuple[str, str]]:
    """The ``(h5_file, h5_path)`` of every case result whose arrays were dropped (or are
    being dropped: a ``"dropping"`` row counts, its files may be rewritten already)."""
    return {tuple(ref) for r in rows(store, run_id).values() for ref in r.cases.values()}


def to_thin(policy: str, finished: int, done: list[int], thinned: set[int]) -> list[int]:
    """The iterations to thin now that iteration ``finished`` is complete (``done``: the
    indices of all complete iterations; ``thinned``: those already ``"dropped"``)."""
    if policy not in POLICIES:
        raise ValueError(f"retention policy {policy!r}: expected one of {POLICIES}")
    if policy == "all":
        return []
    last = finished if policy == "critical" else finished - 1
    return [i for i in sorted(done) if i <= last and i not in thinned]


def apply(store, run_id: int, policy: str, finished: int) -> list[RetentionRow]:
    """Thin what ``policy`` says once iteration ``finished`` is complete; returns the rows
    of the iterations thinned now."""
    if policy == "all":
        return []
    have = rows(store, run_id)
    done = [i.index for i in store.iterations(run_id) if i.status == "done"]
    thinned = {i for i, r in have.items() if r.state == "dropped"}
    return [thin(store, run_id, i, policy) for i in to_thin(policy, finished, done, thinned)]


def thin(store, run_id: int, index: int, policy: str) -> RetentionRow:
    """Drop the arrays of the non-critical loads cases of (complete) iteration ``index``."""
    import h5py
    t = _table()
    its = {i.index: i for i in store.iterations(run_id)}
    if index not in its or its[index].status != "done":
        raise RuntimeError(f"run {run_id} iteration {index} is not complete; its arrays "
                           f"cannot be thinned")
    have = rows(store, run_id).get(index)
    if have is not None and have.state == "dropped":
        return have
    critical = {c.case for c in store.critical_cases(run_id, index)}
    by_file: dict[str, list] = {}
    for r in store.results(run_id, index):
        if r.h5_file is not None and r.h5_path is not None:
            by_file.setdefault(r.h5_file, []).append(r)
    drop: dict[str, list[str]] = dict(have.cases) if have is not None else {}
    for file, results in by_file.items():
        path = store.arrays.path(file)
        if not path.is_file():
            continue
        with h5py.File(path, "r") as f:
            for r in results:
                p = f"{r.h5_path}/P_a"
                if r.name not in critical and p in f and f[p].ndim == 2 and f[p].shape[0]:
                    drop[r.name] = [file, r.h5_path]
    # intent first: a reader that sees the row treats the arrays as gone
    with store.session() as s:
        values = dict(policy=policy, state="dropping", cases=drop)
        if have is None:
            s.execute(t.insert().values(run_id=run_id, iteration=index, **values))
        else:
            s.execute(t.update().where(t.c.run_id == run_id, t.c.iteration == index)
                      .values(**values))
    gone = {tuple(v) for v in drop.values()}
    rewritten = removed = freed = 0
    for file in by_file:
        path = store.arrays.path(file)
        if not path.is_file():
            continue                               # removed by an earlier pass
        with h5py.File(path, "r") as f:
            present = list(f.keys())
        keep = [k for k in present if (file, k) not in gone]
        if len(keep) == len(present):
            continue                               # nothing (more) to drop in it
        freed += _thin_file(path, keep)
        rewritten, removed = rewritten + bool(keep), removed + (not keep)
    with store.session() as s:
        s.execute(t.update().where(t.c.run_id == run_id, t.c.iteration == index).values(
            state="dropped", files_rewritten=rewritten, files_removed=removed,
            bytes_freed=int(freed)))
    log.info("run %d iteration %d: arrays of %d non-critical cases dropped (%d files "
             "rewritten, %d removed, %.1f MB freed)", run_id, index, len(drop), rewritten,
             removed, freed / 1e6)
    return rows(store, run_id)[index]


def _thin_file(path: Path, keep: list[str]) -> int:
    """Remove ``path`` (``keep`` empty) or rewrite it with ``keep`` only; bytes freed."""
    size = path.stat().st_size
    if not keep:
        path.unlink()
        return size
    _rewrite(path, keep)
    return size - path.stat().st_size


def _rewrite(path: Path, keep: list[str]) -> None:
    """``path`` with only the top-level groups ``keep`` (and the root attributes), via a
    temporary file renamed over it (the ``.tmp-<pid>`` naming of the array store)."""
    import h5py
    from loadsfw.db.arrays import commit_file
    temp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    try:
        with h5py.File(path, "r") as src, h5py.File(temp, "w") as dst:
            for key, value in src.attrs.items():
                dst.attrs[key] = value
            dst.attrs["retained"] = sorted(keep)
            for key in sorted(keep):
                if key in src:
                    src.copy(src[key], dst, name=key)
        commit_file(temp, path)
    except BaseException:
        temp.unlink(missing_ok=True)
        raise
