"""What a report (and an export) of a run is built from: the store and its HDF5 arrays,
plus the input files the run's provenance names.

"From the store alone" means: the SQL rows and HDF5 arrays of the run, and the input files
whose sha256 the run recorded (the config text itself is in the store; the aircraft file
is named by path and hash). Everything that is a *result* (masses, cases, cut loads,
envelopes, sizing, stability outputs, time histories, K_aa/M_aa) is read from the store;
what is pure *input geometry* (planform outline, aerodynamic panel mesh, V-n diagrams of
the design speeds) is rebuilt deterministically from the stored config text and the
hashed aircraft file. When an input file is missing or its hash differs, those sections
say so ("not in this report: …") instead of drawing from a different file.
"""
from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from ..errors import InputError


class InputsUnavailable(Exception):
    """The input files of a run cannot be used (missing, changed): the message says why."""


def _per_iteration(method: str):
    """A cached reader ``(self, index) -> store.<method>(run_id, index)``."""
    @functools.lru_cache(maxsize=None)
    def get(self, index: int):
        return getattr(self.store, method)(self.run_id, index)
    get.__doc__ = f"``Store.{method}`` of the run at iteration ``index`` (cached)."
    return get


@dataclasses.dataclass(eq=False)
class RunSource:
    """Read access to one run of a store (cached; the store stays open while in use)."""

    store: object
    run_id: int

    # ------------------------------------------------------------------ store rows
    @functools.cached_property
    def info(self):
        return self.store.run(self.run_id)

    @functools.cached_property
    def iterations(self):
        return self.store.iterations(self.run_id)

    @functools.cached_property
    def indices(self) -> list[int]:
        """Iterations that reached the selection (have envelopes), ascending; else those
        with any stored case."""
        out = [i.index for i in self.iterations if self.store.envelopes(self.run_id, i.index)]
        return out or [i.index for i in self.iterations]

    @property
    def last(self) -> int:
        if not self.iterations:
            raise InputError(f"run {self.run_id} has no iteration in the store")
        return self.indices[-1] if self.indices else self.iterations[-1].index

    mass_cases = _per_iteration("mass_cases")
    load_cases = _per_iteration("load_cases")
    stations = _per_iteration("monitor_stations")
    envelopes = _per_iteration("envelopes")
    critical = _per_iteration("critical_cases")
    cut_loads = _per_iteration("cut_loads")
    sizing = _per_iteration("sizing")

    @functools.lru_cache(maxsize=None)
    def results(self, index: int) -> dict:
        return {r.name: r for r in self.store.results(self.run_id, index)}

    def read(self, result, name: str) -> np.ndarray | None:
        """The array ``name`` of a case result (None when the result has none, or when
        its arrays were not retained: :meth:`retained` tells which)."""
        if not self.has_array(result, name):
            return None
        return np.asarray(self.store.arrays.read(result.h5_file, f"{result.h5_path}/{name}"))

    @functools.cached_property
    def not_retained(self) -> frozenset:
        """``(h5_file, h5_path)`` of the case results whose arrays the run did not retain
        (``output.retain``, loadsfw.pipeline.retention): their SQL rows, outputs and cut
        loads are in the store, their HDF5 arrays are not."""
        from ..pipeline import retention
        return frozenset(retention.dropped_refs(self.store, self.run_id))

    def retained(self, result) -> bool:
        """False when the run dropped the arrays of ``result`` (``output.retain``)."""
        return result is not None and (result.h5_file, result.h5_path) not in self.not_retained

    def has_array(self, result, name: str) -> bool:
        """Whether ``result`` has the array ``name`` (False too when it was not retained)."""
        if result is None or result.h5_file is None or not self.retained(result):
            return False
        with self.h5(result.h5_file) as f:
            return f"{result.h5_path}/{name}" in f

    def h5(self, file: str):
        """An HDF5 file of the store, open for reading (InputError when it is missing)."""
        import h5py
        path = self.store.arrays.path(file)
        if not path.is_file():
            raise InputError(f"run {self.run_id}: the store references the HDF5 file {path}, "
                             f"which is missing (the arrays of the run must stay next to its "
                             f"SQL store)")
        return h5py.File(path, "r")

    # ------------------------------------------------------------------ the model arrays
    def model_file(self, index: int) -> str | None:
        refs = self.store.array_refs(self.run_id, index)
        return refs["K_aa"][0] if "K_aa" in refs else None

    @functools.lru_cache(maxsize=None)
    def fe(self, index: int):
        """The structural model of iteration ``index`` as stored (K_aa, M_aa, the LRA);
        None when the iteration stored none. Components of the LRA nodes: the stored
        ``lra/component`` when present, else those of the model rebuilt from the inputs
        (the LRA does not depend on the sizing)."""
        from ..contracts import FEModel, LoadsReferenceAxis
        file = self.model_file(index)
        if file is None:
            return None
        a = self.store.arrays
        names = self._datasets(file)
        comp = None
        if "lra/component" in names:
            comp = [c.decode() if isinstance(c, bytes) else str(c)
                    for c in a.read(file, "lra/component")]
        else:
            try:
                comp = list(self.inputs.stages.fe.lra.component)
            except InputsUnavailable:
                comp = None
        ids = a.read(file, "lra/node_ids")
        if comp is None or len(comp) != len(ids):
            comp = ["structure"] * len(ids)
        lra = LoadsReferenceAxis(ids, a.read(file, "lra/xyz"), a.read(file, "lra/parent"),
                                 tuple(comp))
        return FEModel(sp.csr_array(a.read(file, "K_aa")), sp.csr_array(a.read(file, "M_aa")),
                       lra, {})

    def mass_case_matrix(self, index: int, k: int):
        file = self.model_file(index)
        return sp.csr_array(self.store.arrays.read(file, f"mass_cases/{k:03d}/M_aa"))

    @functools.lru_cache(maxsize=None)
    def _datasets(self, file: str) -> frozenset:
        names = set()
        with self.h5(file) as f:
            f.visit(names.add)
        return frozenset(names)

    # ------------------------------------------------------------------ the inputs
    @functools.cached_property
    def inputs(self) -> "Inputs":
        """The run's config and aircraft, rebuilt from the stored config text and the
        hashed input files (:class:`InputsUnavailable` when they cannot be)."""
        return Inputs.of(self.info)


@dataclasses.dataclass(eq=False)
class Inputs:
    config: object
    checked: dict

    @classmethod
    def of(cls, info) -> "Inputs":
        from .. import config as configmod
        from ..pipeline.provenance import file_hash
        checked = {}
        for path, digest in sorted(info.input_hashes.items()):
            p = Path(path)
            if not p.is_file():
                raise InputsUnavailable(f"the input file {path} is missing")
            if file_hash(p) != digest:
                raise InputsUnavailable(f"the input file {path} changed since the run (sha256 "
                                        f"{digest[:12]}… recorded)")
            checked[path] = digest
        base = Path(info.config_path).parent if info.config_path else None
        try:
            cfg = configmod.loads(info.config_text, base_dir=base)
        except Exception as exc:      # noqa: BLE001 -- becomes a section note
            raise InputsUnavailable(f"the stored config does not load any more: {exc}") from exc
        return cls(cfg, checked)

    @functools.cached_property
    def stages(self):
        from ..pipeline.stages import Stages
        return Stages(self.config)

    @property
    def aircraft(self):
        return self.stages.aircraft
