"""The HDF5 side of the store: arrays (matrices, mode shapes, AICs, time histories, nodal
loads) in files under one root, referenced from SQL by relative file name and dataset path.

Layout: one file per written batch, e.g. ``run_0001/iter_000/group_0003.h5``, never
appended to by two processes (only the driver writes). A file is written whole and
atomically: into ``<name>.tmp-<pid>`` in the same folder, flushed, fsync'ed, then renamed
over the target with :func:`os.replace`, so a reader sees the old file or the new one and a
killed writer leaves at most a stray temp file, which :meth:`ArrayStore.cleanup` removes.

Encoding: a dense array is a dataset (complex stays complex); a sparse matrix is a group
with datasets ``data``, ``indices``, ``indptr``, ``shape`` (CSR) and the attribute
``sparse = "csr"``; a name ``"case_a/P_a"`` creates the group ``case_a``.
"""
from __future__ import annotations

import os
import re
from collections.abc import Mapping
from pathlib import Path, PurePosixPath
from typing import Any

import h5py
import numpy as np
import scipy.sparse as sp

from .errors import StoreError

TEMP_PATTERN = re.compile(r"\.tmp-(\d+)$")
"""Suffix of a file being written: ``.tmp-<pid>``."""


class ArrayStore:
    """HDF5 files under ``root``.

    Parameters
    ----------
    root:
        Directory all relative file names are resolved against.
    """

    def __init__(self, root: Path | str) -> None:
        self.root = Path(root)
        self._writing: set[Path] = set()

    def __repr__(self) -> str:
        return f"ArrayStore({str(self.root)!r})"

    def path(self, relfile: str) -> Path:
        """The absolute path of ``relfile``; StoreError if it leaves the root."""
        rel = PurePosixPath(str(relfile).replace(os.sep, "/"))
        if rel.is_absolute() or not rel.parts or ".." in rel.parts:
            raise StoreError(f"{self.root}: HDF5 file name {relfile!r} must be relative to "
                             "the store's h5_dir, without '..'")
        return self.root.joinpath(*rel.parts)

    def write(self, relfile: str, arrays: Mapping[str, Any],
              attrs: Mapping[str, Any] | None = None) -> str:
        """Write all ``arrays`` (name -> ndarray or scipy.sparse matrix) to ``relfile``.

        Parameters
        ----------
        relfile:
            File name relative to the root; an existing file is replaced whole.
        arrays:
            Dataset path -> array. Sparse matrices are stored as CSR groups.
        attrs:
            Attributes of the file's root group (numbers, strings, small arrays).

        Returns
        -------
        str
            ``relfile``, for the SQL reference.
        """
        target = self.path(relfile)
        target.parent.mkdir(parents=True, exist_ok=True)
        temp = target.with_name(f"{target.name}.tmp-{os.getpid()}")
        self._writing.add(temp)
        try:
            with h5py.File(temp, "w") as f:
                for key, value in (attrs or {}).items():
                    f.attrs[str(key)] = value
                for name, value in arrays.items():
                    _write_one(f, str(name), value)
                f.flush()
            commit_file(temp, target)
        except BaseException:
            temp.unlink(missing_ok=True)
            raise
        finally:
            self._writing.discard(temp)
        return str(relfile)

    def read(self, relfile: str, path: str) -> np.ndarray | sp.csr_array:
        """Read one dataset (ndarray) or sparse group (``csr_array``) back."""
        file = self.path(relfile)
        if not file.is_file():
            raise StoreError(f"{self.root}: no HDF5 file {relfile!r}")
        with h5py.File(file, "r") as f:
            if path not in f:
                raise StoreError(f"{file}: no dataset {path!r}; top level holds "
                                 f"{', '.join(sorted(f.keys())) or 'nothing'}")
            node = f[path]
            if isinstance(node, h5py.Group):
                if node.attrs.get("sparse") != "csr":
                    raise StoreError(f"{file}: {path!r} is a group, not an array")
                shape = tuple(int(n) for n in node["shape"][()])
                return sp.csr_array((node["data"][()], node["indices"][()],
                                     node["indptr"][()]), shape=shape)
            if h5py.check_string_dtype(node.dtype) is not None:
                return np.asarray(node.asstr()[()], dtype=object)
            return np.asarray(node[()])

    def attrs(self, relfile: str) -> dict[str, Any]:
        """The root attributes of ``relfile``."""
        with h5py.File(self.path(relfile), "r") as f:
            return {k: _plain_attr(v) for k, v in f.attrs.items()}

    def cleanup(self) -> int:
        """Remove stray temp files (``*.tmp-<pid>``) left by killed writers.

        Files of a process that is still alive (another driver writing right now) and
        this store's own writes in progress are left alone. Returns the number removed.
        """
        if not self.root.is_dir():
            return 0
        removed = 0
        for file in self.root.rglob("*.tmp-*"):
            match = TEMP_PATTERN.search(file.name)
            if not match or not file.is_file() or file in self._writing:
                continue
            pid = int(match.group(1))
            if pid != os.getpid() and _alive(pid):
                continue
            file.unlink(missing_ok=True)
            removed += 1
        return removed


def _write_one(f: h5py.File, name: str, value: Any) -> None:
    if not name or name.startswith("/") or name.endswith("/"):
        raise StoreError(f"{f.filename}: dataset name {name!r} must be a relative path")
    if sp.issparse(value):
        csr = sp.csr_array(value)
        csr.sum_duplicates()
        group = f.create_group(name)
        group.attrs["sparse"] = "csr"
        group.create_dataset("data", data=csr.data)
        group.create_dataset("indices", data=csr.indices)
        group.create_dataset("indptr", data=csr.indptr)
        group.create_dataset("shape", data=np.asarray(csr.shape, dtype=np.int64))
        return
    array = np.asarray(value)
    if array.dtype.kind in "OU":
        if array.dtype.kind == "U" or all(isinstance(v, str) for v in array.ravel()):
            f.create_dataset(name, data=array.astype(object),
                             dtype=h5py.string_dtype("utf-8"))
            return
        raise StoreError(f"{f.filename}: {name!r} is an object array; expected numbers "
                         "or strings")
    f.create_dataset(name, data=array)


def _plain_attr(value: Any) -> Any:
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.generic):
        return value.item()
    return value


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def commit_file(temp: Path, target: Path) -> None:
    """Put the finished file ``temp`` in place of ``target`` durably: fsync its data, rename
    it over ``target`` (atomic on POSIX) and fsync the folder, so a crash leaves the old
    file or the new one, never a torn one."""
    fd = os.open(temp, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(temp, target)
    _fsync_dir(target.parent)


def _fsync_dir(folder: Path) -> None:
    """Make the rename durable (POSIX; a no-op where directories cannot be opened)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
