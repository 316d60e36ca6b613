"""The ``local`` executor: groups of cases in this process or in a local process pool."""
from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import multiprocessing
import os
import pickle
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from loadsfw.contracts import Executor

BLAS_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                    "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


@dataclasses.dataclass(frozen=True)
class LocalOptions:
    workers: int = dataclasses.field(default=1, metadata={
        "min": 1, "max": 512,
        "doc": "processes; 1 runs the groups in the driver process, one after another"})
    blas_threads: int = dataclasses.field(default=1, metadata={
        "min": 1, "doc": "BLAS/OpenMP threads per worker process"})


_SHARED = None        # the shared context in a worker process


def _install(shared_bytes: bytes) -> None:
    global _SHARED
    _SHARED = pickle.loads(shared_bytes)
    _exit_with_parent()


def _exit_with_parent() -> None:
    """End this worker when the driver process ends. A pool worker blocks on its call
    queue, whose pipe it holds open itself, so a driver killed without cleanup (SIGTERM,
    SIGKILL, an out-of-memory kill) would leave it waiting for ever; a daemon thread
    waits on the parent's sentinel (ready when the parent exits) and ends the worker."""
    import threading
    from multiprocessing.connection import wait
    parent = multiprocessing.parent_process()
    if parent is None:
        return

    def watch() -> None:
        wait([parent.sentinel])
        os._exit(1)
    threading.Thread(target=watch, name="loadsfw-parent-watch", daemon=True).start()


def _call(task, item):
    return task(_SHARED, item)


class LocalExecutor(Executor):
    """Runs case groups in the driver (workers: 1) or in a pool of spawned processes.

    Worker processes are started with the BLAS/OpenMP thread variables set to
    ``blas_threads`` (default 1), so N workers use N cores and do not oversubscribe.
    Workers only compute; results come back to the driver, which alone writes the store.
    """

    name = "local"
    Options = LocalOptions

    def __init__(self, options: LocalOptions | None = None) -> None:
        super().__init__(options)
        self._saved_env: dict[str, str | None] = {}

    def _pool(self, shared) -> cf.ProcessPoolExecutor:
        """A pool whose workers received ``shared`` once, at their start."""
        # spawned children inherit os.environ at their start; the driver's own BLAS is
        # already initialised, so setting the variables here only affects the workers.
        for var in BLAS_THREAD_VARS:
            self._saved_env.setdefault(var, os.environ.get(var))
            os.environ[var] = str(self.options.blas_threads)
        return cf.ProcessPoolExecutor(
            max_workers=self.options.workers, mp_context=multiprocessing.get_context("spawn"),
            initializer=_install, initargs=(pickle.dumps(shared, protocol=5),))

    def map(self, task: Callable[[Any, Any], Any], items: Sequence[Any], shared: Any = None
            ) -> Iterator[tuple[int, Any, BaseException | None]]:
        if self.options.workers == 1 or len(items) <= 1:
            for i, item in enumerate(items):
                try:
                    result = task(shared, item)
                except Exception as exc:  # recorded per case by the driver
                    yield i, None, exc
                else:
                    yield i, result, None
            return
        pool = self._pool(shared)
        futures = {pool.submit(_call, task, item): i for i, item in enumerate(items)}
        try:
            for fut in cf.as_completed(futures):
                exc = fut.exception()
                yield futures[fut], (None if exc else fut.result()), exc
        finally:
            pool.shutdown(wait=True, cancel_futures=True)

    def close(self) -> None:
        for var, value in self._saved_env.items():
            if value is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = value
        self._saved_env.clear()
