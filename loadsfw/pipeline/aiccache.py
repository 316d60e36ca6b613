"""A content-addressed cache of aerodynamic influence coefficients for the loop.

The AICs Q_jj(Ma, k) depend on the panels, the aerodynamic method and its options, the
Mach number and the reduced frequencies — not on the structure. The loads–sizing loop
asks for the same tables in every iteration (and every worker process of an iteration),
and they are most of an iteration's time (DLM kernel and inversion, see docs/loop.md).
:class:`CachedAeroModel` wraps the configured AeroModel: ``aic`` is looked up in a
directory of ``.npy`` files named by the SHA-256 of everything the table depends on, and
computed (then written, atomically) only when missing. Everything else is delegated.

The cache is not part of the store: deleting it changes no number, only the time of the
next run. Files are written by whichever process computes a table (a temporary file
renamed into place, so a reader never sees half a file; two workers computing the same
table at once both write the same bytes). A table read back is bit-identical to the one
computed (``.npy`` is the raw array).

Size limit (``loop.aic_cache_max_gb``): a file's modification time is its last use (set
on every hit). Before a new table is stored, the cache is brought under the limit by
deleting the tables *not used since this run started*, least recently used first (tables
of other configs, grids or earlier runs). The run's own tables are never evicted for
another of its own: the loop asks for its tables cyclically (every iteration, and every
mass case within one, walks the same Mach numbers), and least-recently-used eviction of a
cyclic working set larger than the cache would evict each table just before its next use
(no hit at all). When only the run's own tables are left, the new table is returned
without being stored, so the tables that fit keep being hits (hit rate ≈ limit / working
set, the best any policy reaches on a cyclic pattern).

Compression was measured and is not used: the D150 DLM tables (878 panels, complex128)
shrink to 0.82 of their size with gzip, 0.73 with gzip and byte shuffle, 0.77 with lzf and
shuffle, at 20–60× the read time of ``.npy`` and a write time of a quarter of the table's
computation (docs/loop.md); a size limit bounds the disk use, compression does not.
"""
from __future__ import annotations

import dataclasses
import hashlib
import logging
import os
import time
from pathlib import Path

import numpy as np

from ..config import to_plain

CACHE_VERSION = 1
log = logging.getLogger("loadsfw.pipeline.aic")


def grid_digest(grid) -> str:
    """SHA-256 of what a grid's AICs depend on (panel corners, surfaces, symmetry)."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(np.asarray(grid.corners, np.float64)).tobytes())
    h.update("\0".join(grid.surface).encode())
    h.update(b"sym" if grid.symmetric else b"full")
    return h.hexdigest()


def _rounded(x: float, digits: int = 9) -> float:
    """Mach numbers (reduced frequencies) equal to 1e-9 (1e-12) share a table: the case
    generator's speeds differ in the last bits when the mass cases are rebuilt, and an
    AIC does not change at that level (the solvers' own caches round Mach to 1e-6)."""
    return round(float(x), digits) + 0.0


class CachedAeroModel:
    """An AeroModel whose ``aic`` goes through the cache directory ``root``.

    ``max_bytes``: the size limit of the directory's tables (None: none); ``since``: the
    time (``time.time()``) the run started, its tables' uses are at or after it (default:
    now)."""

    def __init__(self, model, root: str | os.PathLike, max_bytes: float | None = None,
                 since: float | None = None) -> None:
        self._model = model
        self._root = Path(root)
        self._max = None if max_bytes is None else float(max_bytes)
        self._since = time.time() if since is None else float(since)
        self._grids: dict[int, tuple[object, str]] = {}     # id → (grid, digest)

    @property
    def inner(self):
        return self._model

    def __getattr__(self, name):          # options, name, spline, derivatives, build …
        if name.startswith("__") or name in ("_model", "_root", "_grids", "_max", "_since"):
            raise AttributeError(name)
        return getattr(self._model, name)

    def __getstate__(self):
        return {"_model": self._model, "_root": self._root, "_grids": {}, "_max": self._max,
                "_since": self._since}

    def __setstate__(self, state) -> None:
        self.__dict__.update(state)

    def _digest(self, grid) -> str:
        hit = self._grids.get(id(grid))
        if hit is None or hit[0] is not grid:
            hit = (grid, grid_digest(grid))
            self._grids[id(grid)] = hit
        return hit[1]

    def key(self, grid, mach: float, reduced_frequencies) -> str:
        m = self._model
        opts = to_plain(dataclasses.asdict(m.options)) if dataclasses.is_dataclass(
            m.options) else repr(m.options)
        h = hashlib.sha256()
        for part in (f"v{CACHE_VERSION}", type(m).__module__, type(m).__qualname__,
                     str(getattr(m, "version", "")), repr(sorted(opts.items())
                                                          if isinstance(opts, dict) else opts),
                     self._digest(grid), f"{_rounded(mach):.9f}",
                     ",".join(f"{_rounded(k, 12):.12f}" for k in reduced_frequencies)):
            h.update(str(part).encode())
            h.update(b"\0")
        return h.hexdigest()

    def n_tables(self) -> int:
        """Tables in the cache (all processes)."""
        return sum(1 for _ in self._root.glob("*.npy")) if self._root.is_dir() else 0

    def size(self) -> int:
        """Bytes of the cache's tables."""
        return sum(_stat(p)[1] for p in self._root.glob("*.npy")) if self._root.is_dir() \
            else 0

    def aic(self, grid, mach: float, reduced_frequencies):
        ks = [float(k) for k in reduced_frequencies]
        path = self._root / f"{self.key(grid, mach, ks)}.npy"
        if path.is_file():
            try:
                q = np.load(path)
            except FileNotFoundError:     # evicted by another process just now
                q = None
            if q is not None:
                if self._max is not None:
                    _touch(path)
                return q
        log.info("AIC cache: computing Mach %.6f, %d reduced frequencies (k max %.4g)",
                 float(mach), len(ks), max(ks) if ks else 0.0)
        q = self._model.aic(grid, mach, ks)
        arr = np.asarray(q)
        if self._max is not None and not self._make_room(arr.nbytes + 128):
            log.info("AIC cache: full (limit %.3g GB, all tables in use by this run); the "
                     "table of Mach %.6f is not stored", self._max / 1e9, float(mach))
            return q
        self._root.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp.npy")
        np.save(tmp, arr)
        os.replace(tmp, path)
        _touch(path)                 # its use on the clock ``since`` is read from
        return q

    def _make_room(self, nbytes: int) -> bool:
        """Evict tables unused since the run started (least recently used first) until
        ``nbytes`` more fit under the limit; False when they cannot."""
        if not self._root.is_dir():
            return nbytes <= self._max
        files = [(p, *_stat(p)) for p in self._root.glob("*.npy")]
        total = sum(size for _, _, size in files)
        for p, used, size in sorted((f for f in files if f[1] < self._since),
                                    key=lambda f: f[1]):
            if total + nbytes <= self._max:
                break
            p.unlink(missing_ok=True)
            total -= size
            log.info("AIC cache: evicted %s (last used %s)", p.name,
                     time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(used)))
        return total + nbytes <= self._max


def _stat(path: Path) -> tuple[float, int]:
    """(last use = mtime, size) of a table; a table evicted meanwhile counts as (0, 0)."""
    try:
        st = path.stat()
    except FileNotFoundError:
        return 0.0, 0
    return st.st_mtime, st.st_size


def _touch(path: Path) -> None:
    """Record a use: mtime = ``time.time()``, the clock of the run's start (``since``).
    The file system stamps with a coarse clock that may lag ``time.time()`` by a tick, so
    a table used just after the start could otherwise look older than the run and be
    evicted as stale (seen as a flaky CI failure)."""
    t = time.time()
    try:
        os.utime(path, (t, t))
    except FileNotFoundError:
        pass
