"""The loads–sizing loop on the D150 CI profile (configs/d150_ci.yaml, docs/loop.md):
rigid-aircraft estimate, flexible iterations to the configured tolerance, what each
iteration stores, the outputs, and bad loop configs."""
from __future__ import annotations

import numpy as np
import pytest

from loadsfw import config as configmod
from loadsfw.db import Store
from loadsfw.errors import ConfigError

from loop_support import ci_config, ci_run


@pytest.fixture(scope="module")
def ci(tmp_path_factory):
    return ci_run(tmp_path_factory)


def _store(ci):
    from loadsfw.db import Base
    from loadsfw.pipeline import records
    records.declare(Base.metadata)
    return Store.open(ci["out"], create=False)


@pytest.mark.slow
def test_ci_loop_converges_by_the_config_tolerances(ci):
    s = ci["summary"]
    cfg = configmod.load(ci["config"])
    lp = cfg.loop
    assert s["status"] == "converged" and s["exit_code"] == 0, s["message"]
    its = s["iterations"]
    phases = [i["phase"] for i in its]
    n_rigid = phases.count("rigid-estimate")
    # the rigid estimate comes first, then only flexible iterations
    assert 1 <= n_rigid <= lp.initial_iterations
    assert phases == ["rigid-estimate"] * n_rigid + ["flexible"] * (len(its) - n_rigid)
    flex = its[n_rigid:]
    assert 1 <= len(flex) <= lp.max_iterations
    # the run stops at the first flexible iteration that meets both tolerances
    for it in flex[:-1]:
        assert not it["converged"]
        assert abs(it["delta_abs"]) >= lp.abs_tol or it["delta_rel"] >= lp.rel_tol
    last = flex[-1]
    assert last["converged"]
    assert abs(last["delta_abs"]) < lp.abs_tol and last["delta_rel"] < lp.rel_tol
    # the estimate ended on its own relative test (or its pass limit)
    rig = its[:n_rigid]
    assert all(not it["converged"] for it in rig)
    assert rig[-1]["delta_rel"] < lp.initial_rel_tol or n_rigid == lp.initial_iterations
    # Δm of an iteration is the change its sizing made to the previous iteration's mass
    for a, b in zip(its, its[1:]):
        assert b["delta_abs"] == pytest.approx(b["wing_mass"] - a["wing_mass"], abs=1e-6)
    # the sized masses of the summary are those of the last iteration, wing included
    assert s["masses"]["wing"] == pytest.approx(last["wing_mass"], rel=1e-12)
    assert set(s["masses"]) >= {"wing", "htp", "vtp", "fuselage"}
    # every iteration reports its stage times
    for it in its:
        assert it["stage_times"]["total"] > 0 and "sizing" in it["stage_times"]


@pytest.mark.slow
def test_rigid_passes_solve_only_the_balanced_cases_without_flexibility(ci):
    s = ci["summary"]
    store = _store(ci)
    try:
        for it in s["iterations"]:
            kinds = {c.kind for c in store.load_cases(s["run_id"], it["index"])}
            if it["phase"] == "rigid-estimate":
                assert kinds == {"trim"}
            else:
                assert kinds == {"trim", "gust"}      # the CI profile's kinds
        # a rigid trim has no elastic deformation: the flexible one has
        first_flex = next(i["index"] for i in s["iterations"] if i["phase"] == "flexible")
        name = "MTOW_fwd/FL000/bal/D"

        def deformation(index):
            r = {x.name: x for x in store.results(s["run_id"], index)}[name]
            return np.asarray(store.arrays.read(r.h5_file, r.h5_path + "/u_a"))
        assert np.abs(deformation(0)).max() == 0.0
        assert np.abs(deformation(first_flex)).max() > 0.01          # m: a bent wing
    finally:
        store.close()


@pytest.mark.slow
def test_every_iteration_is_stored_consistently(ci):
    """Per iteration: the sizing it started from rebuilds the stored structure (K_aa and
    the wing mass of the previous iteration), the critical cases, the figures."""
    s = ci["summary"]
    run = s["run_id"]
    cfg = configmod.load(ci["config"])
    from loadsfw.contracts import SizingState
    from loadsfw.pipeline import records
    from loadsfw.pipeline.stages import read_aircraft
    aircraft = read_aircraft(cfg)
    structure = cfg.instantiate(cfg.structure)
    store = _store(ci)
    try:
        its = store.iterations(run)
        assert [i.index for i in its] == list(range(len(s["iterations"])))
        assert all(i.status == "done" for i in its)
        rows = records.rows(store, run)
        assert set(rows) == {i.index for i in its}
        for k, it in enumerate(its):
            z = store.sizing(run, it.index)
            fe = structure.build(aircraft, SizingState(z.names, z.values, z.lower, z.upper,
                                                       z.components, z.regions, z.units))
            refs = store.array_refs(run, it.index)
            K = store.arrays.read(refs["K_aa"][0], "K_aa")
            K = K.toarray() if hasattr(K, "toarray") else np.asarray(K)
            assert np.allclose(K, fe.K_aa.toarray() if hasattr(fe.K_aa, "toarray")
                               else fe.K_aa, rtol=1e-12, atol=0)
            if k > 0:        # iteration k runs on the structure iteration k−1 sized
                assert fe.component_mass["wing"] == pytest.approx(its[k - 1].wing_mass,
                                                                  rel=1e-12)
            assert store.critical_cases(run, it.index)
            assert len(store.mass_cases(run, it.index)) == 1
            png = ci["out"] / refs["sizing_png"][0]
            assert png.is_file() and png.read_bytes()[:4] == b"\x89PNG"
        # the sizing the last iteration produced is stored (the converged design)
        assert store.sizing(run, len(its)) is not None
        conv = store.array_refs(run)["convergence_png"][0]
        assert (ci["out"] / conv).is_file()
        # the hand-off (CPACS copy) of the sized model is registered
        assert (ci["out"] / store.array_refs(run)["results_handoff"][0]).is_file()
        # the AICs do not depend on the structure: the last iteration computed none
        assert rows[its[-1].index].aic_new == 0
    finally:
        store.close()


@pytest.mark.slow
def test_runs_lists_the_sized_masses(ci):
    import json

    from conftest import run_cli
    out = run_cli("runs", "--db", ci["out"], "--json", cwd=ci["folder"])
    assert out.returncode == 0, out.stderr
    row = json.loads(out.stdout)[0]
    assert row["status"] == "converged"
    assert row["iterations"] == len(ci["summary"]["iterations"])
    assert row["masses"]["wing"] == pytest.approx(ci["summary"]["masses"]["wing"])


# --------------------------------------------------------------------------- bad configs
@pytest.mark.parametrize("loop, message", [
    ("{max_iterations: 0}", "loop.max_iterations: expected a value >= 1, got 0"),
    ("{abs_tol: -5.0}", "loop.abs_tol: expected a value > 0, got -5.0"),
    ("{abs_tol: 0}", "loop.abs_tol: expected a value > 0, got 0"),
    ("{rel_tol: -0.001}", "loop.rel_tol: expected a value > 0, got -0.001"),
    ("{initial: rigid}", "loop.initial: expected one of 'config', 'rigid-estimate'"),
    ("{initial_iterations: 0}", "loop.initial_iterations: expected a value >= 1"),
    ("{initial_rel_tol: 1.5}", "loop.initial_rel_tol: expected a value < 1"),
    ("{max_iteration: 3}", "loop.max_iteration"),
])
def test_bad_loop_config_is_one_clear_error(tmp_path, loop, message):
    text = ci_config(tmp_path).read_text()
    text = text[:text.index("loop:")] + f"loop: {loop}\n" + text[text.index("executor:"):]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        configmod.load(path)
    assert message in str(err.value)
    assert "bad.yaml" in str(err.value) and "line" in str(err.value)


def test_rigid_estimate_needs_balanced_cases(tmp_path):
    """A matrix without trim cases cannot give a rigid estimate: one clear error."""
    from loadsfw.pipeline import Pipeline
    text = ci_config(tmp_path).read_text().replace("kinds: [trim, gust]", "kinds: [gust]")
    path = tmp_path / "nogust.yaml"
    path.write_text(text.replace("max_iterations: 8", "max_iterations: 1"))
    summary = Pipeline(configmod.load(path)).run()
    assert summary.status == "failed"
    assert "rigid-estimate needs balanced (trim) cases" in summary.message


@pytest.mark.slow
def test_default_retention_keeps_the_last_iteration_whole(ci):
    """``output.retain: final`` (the default): the iterations before the last keep the
    arrays of their critical cases only, the last one every case's (docs/loop.md)."""
    import h5py

    from loadsfw.pipeline import retention
    run = ci["summary"]["run_id"]
    store = _store(ci)
    try:
        its = [i.index for i in store.iterations(run)]
        rows = retention.rows(store, run)
        assert sorted(rows) == its[:-1]
        for index, row in rows.items():
            assert row.state == "dropped" and row.policy == "final" and row.cases
            assert not set(row.cases) & {c.case for c in store.critical_cases(run, index)}
        for r in store.results(run, its[-1]):
            if r.h5_file is not None:
                with h5py.File(store.arrays.path(r.h5_file), "r") as f:
                    assert f"{r.h5_path}/P_a" in f
    finally:
        store.close()


# --------------------------------------------------------------------------- AIC cache
def _plate():
    """A flat rectangular full-span wing, 2 chordwise × 4 spanwise panels."""
    from loadsfw.contracts import AeroGrid
    xs, ys = np.linspace(0.0, 2.0, 3), np.linspace(-4.0, 4.0, 5)
    corners = [[[xs[i], ys[j], 0.0], [xs[i], ys[j + 1], 0.0], [xs[i + 1], ys[j + 1], 0.0],
                [xs[i + 1], ys[j], 0.0]] for j in range(4) for i in range(2)]
    return AeroGrid(np.array(corners), ("wing",) * 8)


def test_aic_cache_returns_the_model_tables_and_computes_each_once(tmp_path):
    from loadsfw.pipeline.aiccache import CachedAeroModel
    from loadsfw.registry import Registry
    model = Registry.load().get("aero", "vlm-dlm")()
    grid = _plate()
    cached = CachedAeroModel(model, tmp_path / "aic")
    direct = model.aic(grid, 0.5, [0.0, 0.3])
    first = cached.aic(grid, 0.5, [0.0, 0.3])
    assert np.array_equal(first, direct) and cached.n_tables() == 1
    calls = []
    inner = cached.inner.aic
    cached.inner.aic = lambda *a: calls.append(a) or inner(*a)       # count computations
    assert np.array_equal(cached.aic(grid, 0.5, [0.0, 0.3]), direct)
    assert np.array_equal(cached.aic(grid, 0.5 + 1e-13, [0.0, 0.3]), direct)   # last bits
    assert not calls
    other = cached.aic(grid, 0.6, [0.0, 0.3])        # another Mach: another table
    assert len(calls) == 1 and cached.n_tables() == 2
    assert not np.allclose(other, direct)
    cached.aic(grid, 0.5, [0.0, 0.31])               # other frequencies: another table
    assert cached.n_tables() == 3
    # other options (here the panel method's kernel approximation) never share a table
    import dataclasses
    model2 = type(model)(dataclasses.replace(model.options, kernel="laschka"))
    assert CachedAeroModel(model2, tmp_path / "aic").key(grid, 0.5, [0.0, 0.3]) != \
        cached.key(grid, 0.5, [0.0, 0.3])
    # the wrapper is the model for everything else
    assert cached.options is model.options and cached.name == model.name


def test_aic_cache_size_limit_evicts_stale_tables_first_and_stays_exact(tmp_path):
    """``loop.aic_cache_max_gb``: tables not used since the run started go first, least
    recently used first; the run's own tables are kept, a table that does not fit is
    returned (bit-identical) without being stored; a hit gives the stored bytes."""
    import os
    import time

    from loadsfw.pipeline.aiccache import CachedAeroModel
    from loadsfw.registry import Registry
    model = Registry.load().get("aero", "vlm-dlm")()
    grid = _plate()
    ks = [0.0, 0.3]
    one = model.aic(grid, 0.5, ks)
    size = one.nbytes + 128                      # an .npy table: the array and its header
    root = tmp_path / "aic"
    old = CachedAeroModel(model, root)           # an earlier run: three tables, no limit
    for mach in (0.3, 0.4, 0.5):
        old.aic(grid, mach, ks)
    stamps = {0.3: 1000.0, 0.4: 3000.0, 0.5: 2000.0}      # last uses, 0.3 the oldest
    for mach, t in stamps.items():
        p = root / f"{old.key(grid, mach, ks)}.npy"
        os.utime(p, (t, t))
    assert old.n_tables() == 3 and old.size() == 3 * size
    run = CachedAeroModel(model, root, max_bytes=3.5 * size, since=time.time())
    # a hit: the stored table, bit for bit, and its use recorded (not evicted next)
    hit = run.aic(grid, 0.5, ks)
    assert hit.tobytes() == one.tobytes()
    # a new table: the least recently used stale one (Mach 0.3) makes room
    q6 = run.aic(grid, 0.6, ks)
    names = {p.name for p in root.glob("*.npy")}
    assert f"{run.key(grid, 0.3, ks)}.npy" not in names
    assert {f"{run.key(grid, m, ks)}.npy" for m in (0.4, 0.5, 0.6)} == names
    assert q6.tobytes() == model.aic(grid, 0.6, ks).tobytes()
    # next: Mach 0.4 is the only stale table left
    run.aic(grid, 0.7, ks)
    assert f"{run.key(grid, 0.4, ks)}.npy" not in {p.name for p in root.glob("*.npy")}
    assert run.n_tables() == 3 and run.size() <= 3.5 * size
    # only the run's own tables are left: a new one is computed, returned, not stored
    q8 = run.aic(grid, 0.8, ks)
    assert q8.tobytes() == model.aic(grid, 0.8, ks).tobytes()
    assert run.n_tables() == 3 and not (root / f"{run.key(grid, 0.8, ks)}.npy").exists()
    for mach in (0.5, 0.6, 0.7):                 # the kept tables still hit, exactly
        assert run.aic(grid, mach, ks).tobytes() == model.aic(grid, mach, ks).tobytes()
    # the workers get the limit and the run's start with the model
    import pickle
    clone = pickle.loads(pickle.dumps(run))
    assert clone._max == run._max and clone._since == run._since


def test_aic_cache_limit_must_be_positive(tmp_path):
    text = ci_config(tmp_path).read_text()
    text = text.replace("loop:", "loop:\n  aic_cache_max_gb: 0", 1)
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match="loop.aic_cache_max_gb: expected a value > 0"):
        configmod.load(path)
