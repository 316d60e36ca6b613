"""Output retention (``output.retain``, loadsfw/pipeline/retention.py, docs/loop.md): the
arrays of non-critical loads cases of finished iterations are dropped and the space freed,
every SQL row and every number of the run stays the same, the critical cases' arrays stay
bit-identical, readers say "not retained", and thinning is idempotent (a kill while
thinning, repeated, gives the same files)."""
from __future__ import annotations

import hashlib

import h5py
import numpy as np
import pytest

from loadsfw import config as configmod
from loadsfw.db import Base, Store
from loadsfw.errors import ConfigError
from loadsfw.pipeline import Pipeline, records, retention

from conftest import toy_config

SOLVERS = "{trim: toy-static, gust: toy-gust}"


def _run(project, retain: str | None, name: str):
    extra = f"  retain: {retain}\n" if retain is not None else ""
    text = toy_config(extra, solvers=SOLVERS, cases_options="gusts: 2").replace(
        "dir: out", f"dir: {name}")
    summary = Pipeline(configmod.load(project.write(text, f"{name}.yaml"))).run()
    assert summary.status == "converged", summary.message
    return summary, project.root / name


def _open(out):
    records.declare(Base.metadata)
    retention.declare(Base.metadata)
    return Store.open(out, create=False)


def _h5_bytes(out) -> int:
    return sum(p.stat().st_size for p in out.rglob("*.h5"))


def _arrays(store, r) -> dict:
    """Every dataset of a case result's group: name → bytes."""
    with h5py.File(store.arrays.path(r.h5_file), "r") as f:
        out = {}
        f[r.h5_path].visititems(lambda n, d: out.__setitem__(n, d[()].tobytes())
                                if isinstance(d, h5py.Dataset) else None)
        return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    import json

    from conftest import TOY_AIRCRAFT
    root = tmp_path_factory.mktemp("retention")
    (root / "toy.toy.json").write_text(json.dumps(TOY_AIRCRAFT))

    class Project:
        @staticmethod
        def write(text, name):
            (root / name).write_text(text)
            return root / name
    Project.root = root
    return {p: _run(Project, p, f"out_{p}") for p in ("all", "final", "critical")} | {
        "default": _run(Project, None, "out_default")}


def test_every_number_of_the_run_is_the_same_whatever_is_retained(runs):
    ref_summary, ref_out = runs["all"]
    assert len(ref_summary.iterations) >= 3
    s_ref = _open(ref_out)
    try:
        for policy in ("final", "critical", "default"):
            summary, out = runs[policy]
            assert [i.wing_mass for i in summary.iterations] == \
                [i.wing_mass for i in ref_summary.iterations]            # bit-identical
            assert summary.masses == ref_summary.masses
            s = _open(out)
            try:
                for it in ref_summary.iterations:
                    a, b = s.cut_loads(1, it.index), s_ref.cut_loads(1, it.index)
                    assert a.case_names == b.case_names and a.snapshots == b.snapshots
                    assert np.array_equal(a.values, b.values, equal_nan=True)
                    assert [(r.name, r.status, r.outputs) for r in s.results(1, it.index)] \
                        == [(r.name, r.status, r.outputs) for r in s_ref.results(1, it.index)]
                    assert s.critical_cases(1, it.index) == s_ref.critical_cases(1, it.index)
                    assert s.envelopes(1, it.index) == s_ref.envelopes(1, it.index)
            finally:
                s.close()
    finally:
        s_ref.close()


@pytest.mark.parametrize("policy", ["final", "critical", "default"])
def test_non_critical_arrays_are_dropped_and_the_space_freed(runs, policy):
    ref_summary, ref_out = runs["all"]
    summary, out = runs[policy]
    last = summary.iterations[-1].index
    thinned_its = [i.index for i in summary.iterations
                   if policy == "critical" or i.index < last]
    s, s_ref = _open(out), _open(ref_out)
    try:
        rows = retention.rows(s, 1)
        assert sorted(rows) == thinned_its
        assert not retention.rows(s_ref, 1)                  # 'all' thins nothing
        n_dropped = 0
        for it in summary.iterations:
            crit = {c.case for c in s.critical_cases(1, it.index)}
            assert crit
            dropped = rows[it.index].cases if it.index in rows else {}
            if it.index in rows:
                assert rows[it.index].state == "dropped" and rows[it.index].policy == \
                    ("final" if policy == "default" else policy)
                assert dropped and not set(dropped) & crit
            ref = {r.name: r for r in s_ref.results(1, it.index)}
            for r in s.results(1, it.index):
                if r.h5_file is None:
                    continue
                if r.name in dropped:
                    n_dropped += 1
                    assert [r.h5_file, r.h5_path] == dropped[r.name]
                    path = s.arrays.path(r.h5_file)
                    if path.is_file():
                        with h5py.File(path, "r") as f:
                            assert r.h5_path not in f
                else:   # a retained case (critical, or of the last iteration): same bytes
                    assert _arrays(s, r) == _arrays(s_ref, ref[r.name])
                    assert r.name in crit or it.index not in rows
            # every non-critical loads case of a thinned iteration is dropped
            if it.index in rows:
                loads = {r.name for r in s_ref.results(1, it.index) if r.h5_file and
                         len(s_ref.arrays.read(r.h5_file, r.h5_path + "/P_a"))}
                assert set(dropped) == loads - crit
        assert n_dropped > 0
        # the files were rewritten or removed: the space is really freed
        h5, h5_ref = _h5_bytes(out), _h5_bytes(ref_out)
        freed = sum(r.bytes_freed for r in rows.values())
        assert h5 < h5_ref and freed > 0
        assert h5 == pytest.approx(h5_ref - freed, rel=0.02)
    finally:
        s.close()
        s_ref.close()


def test_readers_say_not_retained_instead_of_failing(runs):
    from loadsfw.report.source import RunSource
    summary, out = runs["critical"]
    s = _open(out)
    try:
        src = RunSource(s, 1)
        first = summary.iterations[0].index
        dropped = retention.rows(s, 1)[first].cases
        res = src.results(first)
        name = sorted(dropped)[0]
        assert not src.retained(res[name])
        assert not src.has_array(res[name], "P_a") and src.read(res[name], "P_a") is None
        crit = sorted({c.case for c in src.critical(first)})
        assert src.retained(res[crit[0]]) and src.read(res[crit[0]], "P_a") is not None
    finally:
        s.close()


def test_thinning_is_idempotent_and_survives_a_kill(runs, tmp_path):
    """A pass killed after the intent row and some rewritten files, repeated, gives the
    files of one uninterrupted pass; a second pass changes nothing."""
    import shutil
    _, ref_out = runs["all"]
    _, crit_out = runs["critical"]
    out = tmp_path / "out"
    shutil.copytree(ref_out, out)
    s = _open(out)
    try:
        # the interrupted pass: intent recorded, one group file thinned, then killed
        files = sorted({r.h5_file for r in s.results(1, 0) if r.h5_file})
        full = {n: _digest(s.arrays.path(f)) for n, f in enumerate(files)}
        real = retention._thin_file
        calls = []

        def killed(path, keep):
            if calls:
                raise KeyboardInterrupt          # the second file is never reached
            calls.append(path)
            return real(path, keep)
        retention._thin_file = killed
        try:
            with pytest.raises(KeyboardInterrupt):
                retention.thin(s, 1, 0, "critical")
        finally:
            retention._thin_file = real
        assert retention.rows(s, 1)[0].state == "dropping"
        assert len(calls) == 1 and sum(not s.arrays.path(f).is_file() or
                                       _digest(s.arrays.path(f)) != full[n]
                                       for n, f in enumerate(files)) == 1
        row = retention.thin(s, 1, 0, "critical")              # the resumed pass
        assert row.state == "dropped"
        again = retention.thin(s, 1, 0, "critical")            # and once more: no change
        assert again == row
        s_c = _open(crit_out)
        try:
            assert row.cases == retention.rows(s_c, 1)[0].cases
            for f in files:            # the same arrays as the uninterrupted 'critical' run
                a, b = s.arrays.path(f), s_c.arrays.path(f)
                assert a.is_file() == b.is_file()
                if a.is_file():
                    assert _datasets(a) == _datasets(b)
        finally:
            s_c.close()
    finally:
        s.close()


def _digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _datasets(path) -> dict:
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, d: out.__setitem__(n, d[()].tobytes())
                     if isinstance(d, h5py.Dataset) else None)
    return out


def test_which_iterations_are_thinned():
    assert retention.to_thin("all", 3, [0, 1, 2, 3], set()) == []
    assert retention.to_thin("final", 3, [0, 1, 2, 3], {0}) == [1, 2]
    assert retention.to_thin("critical", 3, [0, 1, 2, 3], {0, 1}) == [2, 3]
    assert retention.to_thin("final", 0, [0], set()) == []
    with pytest.raises(ValueError, match="expected one of"):
        retention.to_thin("some", 1, [0, 1], set())


def test_a_bad_retain_value_is_one_clear_error(toy_project):
    path = toy_project.write(toy_config("  retain: everything\n"))
    with pytest.raises(ConfigError) as err:
        configmod.load(path)
    assert "output.retain" in str(err.value) and "'all', 'final', 'critical'" in \
        str(err.value) and "line" in str(err.value)
