"""``loadsfw export`` (issue 14, item 3): the run's results in the formats other tools read,
read back through loadsfw's own readers with the same numbers.

The run is the session's D150 report run (tests/test_report.py: CPACS → box beam → FSM cut
loads → envelopes → fully-stressed sizing, two iterations).
"""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import scipy.sparse as sp

from test_report import d150_run  # noqa: F401 -- the shared session fixture


@pytest.fixture(scope="module")
def run(d150_run):  # noqa: F811
    from loadsfw.db import Store
    from loadsfw.report.export import critical_loads, sized_model
    from loadsfw.report.source import RunSource
    store = Store.open(d150_run.out, create=False)
    src = RunSource(store, d150_run.run_id)
    index = src.last
    fe, what = sized_model(src, index)
    yield {"store": store, "src": src, "index": index, "fe": fe, "what": what,
           "loads": critical_loads(src, index), "run": d150_run}
    store.close()


def _export(run, fmt, out, capsys):
    from loadsfw.cli.main import main
    code = main(["export", str(run["run"].run_id), "--store", str(run["run"].out),
                 "--format", fmt, "--out", str(out), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["path"] == str(out)
    return data


def test_bdf_reads_back_to_the_sized_model_and_the_critical_loads(run, tmp_path, capsys):
    from loadsfw.plugins.nastran.deck import read_deck
    from loadsfw.plugins.nastran.fem import build_fem
    out = tmp_path / "sized.bdf"
    data = _export(run, "bdf", out, capsys)
    assert run["what"] == "sized model (sizing state 2)" and run["what"] in data["summary"]
    fe, loads = run["fe"], run["loads"]
    # the sized model differs from the model the last iteration ran with
    stored = run["src"].fe(run["index"])
    assert abs(sp.csr_array(fe.K_aa) - stored.K_aa).max() > 1e-6 * abs(stored.K_aa).max()
    deck = read_deck(out)
    back = build_fem(deck).to_femodel(length_unit=1.0, force_unit=1.0)
    for mine, got in ((fe.K_aa, back.K_aa), (fe.M_aa, back.M_aa)):     # ten digits printed
        d = (sp.csr_array(got) - mine).toarray()
        assert np.abs(d).max() <= 1e-9 * np.abs(mine.toarray()).max()
    np.testing.assert_allclose(back.lra.xyz, fe.lra.xyz, rtol=1e-9, atol=1e-12)
    subcases = deck.case_control.subcases
    labels = [sc.get("LABEL") for k, sc in sorted(subcases.items()) if k]
    assert labels == list(loads) and len(loads) >= 2
    gid = {int(g): i for i, g in enumerate(fe.lra.node_ids)}
    for k, (name, P) in enumerate(loads.items(), start=1):
        got = np.zeros(fe.n_a)
        for card, off in (("FORCE", 0), ("MOMENT", 3)):
            for f in deck.get_set(card, k):
                i = gid[int(f.g)]
                got[6 * i + off:6 * i + off + 3] += f.scale * np.asarray(f.n, float)
        np.testing.assert_allclose(got, P, rtol=1e-9, atol=1e-9 * np.abs(P).max())


def test_cpacs_reads_back_with_the_same_loads_and_masses(run, tmp_path, capsys):
    from loadsfw.plugins.cpacs.reader import CpacsReader
    from loadsfw.plugins.cpacs.writer import read_flight_load_cases
    out = tmp_path / "d150_results.xml"
    _export(run, "cpacs", out, capsys)
    src, index = run["src"], run["index"]
    cases = read_flight_load_cases(out)
    crit = {(c.case, c.snapshot) for c in src.critical(index)}
    assert {tuple(c.name.split(" ", 1)) for c in cases} == crit
    fe = src.fe(index)
    wing = np.nonzero(np.array(fe.lra.component) == "wing")[0]
    cut = src.cut_loads(index)
    cols = [cut.station_names.index(s.name) for s in src.stations(index)
            if s.component == "wing"]
    rows = list(zip(cut.case_names, cut.snapshots))
    for c in cases:
        name, snap = c.name.split(" ", 1)
        P = run["loads"][name if snap == "static" else c.name]
        np.testing.assert_allclose(c.nodal[0].loads, P.reshape(-1, 6)[wing], rtol=1e-12,
                                   atol=1e-9)
        np.testing.assert_allclose(c.cut[0].loads, cut.values[rows.index((name, snap))][cols],
                                   rtol=1e-12, atol=1e-9)
        assert c.safety_factor == 1.5 and c.sizing_type == "limitLoad"
    back = CpacsReader().read(out)
    assert back.design_masses.mtom == pytest.approx(73500)
    wing_mass = [m for m in back.mass_items if "mWingsStructure" in (m.path or "")]
    its = {i.index: i for i in src.iterations}
    assert wing_mass and wing_mass[0].mass == pytest.approx(its[index].masses["wing"],
                                                           rel=1e-12)


def test_csv_and_hdf5_hold_the_cut_loads_envelopes_and_critical_cases(run, tmp_path, capsys):
    import h5py
    src, index = run["src"], run["index"]
    cut = src.cut_loads(index)
    env = src.envelopes(index)
    folder = tmp_path / "csv"
    _export(run, "csv", folder, capsys)
    with open(folder / "cut_loads.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == np.count_nonzero(~np.isnan(cut.values).all(axis=2))
    r = rows[0]
    i = list(zip(cut.case_names, cut.snapshots)).index((r["case"], r["snapshot"]))
    j = cut.station_names.index(r["station"])
    np.testing.assert_array_equal([float(r[k]) for k in list(r)[4:]], cut.values[i, j])
    with open(folder / "envelope_1d.csv") as f:
        e1 = list(csv.DictReader(f))
    assert len(e1) == sum(1 for e in env if e.kind == "1d")
    assert {(x["station"], x["component"], x["bound"], float(x["value"])) for x in e1} == \
        {(e.station, e.components, e.bound, e.value) for e in env if e.kind == "1d"}
    with open(folder / "hulls_2d.csv") as f:
        assert len(list(csv.DictReader(f))) == sum(1 for e in env if e.kind == "2d") > 0
    h5 = tmp_path / "run.h5"
    _export(run, "hdf5", h5, capsys)
    with h5py.File(h5, "r") as f:
        np.testing.assert_array_equal(f["cut_loads/values"][()], cut.values)
        assert [s.decode() for s in f["cut_loads/station"][()]] == cut.station_names
        np.testing.assert_array_equal(f["envelopes/value"][()], [e.value for e in env])
        labels = [s.decode() for s in f["critical_loads/label"][()]]
        assert labels == list(run["loads"])
        np.testing.assert_array_equal(f["critical_loads/P_a"][()],
                                      np.array(list(run["loads"].values())))
        K = sp.csr_array((f["model/K_aa/data"][()], f["model/K_aa/indices"][()],
                          f["model/K_aa/indptr"][()]), shape=tuple(f["model/K_aa/shape"][()]))
    assert abs(K - src.fe(index).K_aa).max() == 0.0


def test_export_errors_are_one_clear_line(run, capsys):
    from loadsfw.cli.main import main
    args = ["--store", str(run["run"].out)]
    assert main(["export", "99", *args]) == 2
    assert "no run 99" in capsys.readouterr().err
    assert main(["export", str(run["run"].run_id), "--iteration", "7", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "has no iteration 7; iterations: 0, 1" in err[0]


def test_cpacs_carries_the_sized_structure_of_the_final_sizing(run, tmp_path, capsys):
    """The export writes the sizing result of the exported iteration (state index + 1)
    as skin cells: the box-beam model of the exported file reads those skins back."""
    from loadsfw.plugins.cpacs.reader import CpacsReader
    from test_handoff_cpacs import assert_skins_read_back
    out = tmp_path / "d150_sized.xml"
    data = _export(run, "cpacs", out, capsys)
    assert "the sized structure" in data["summary"]
    src, index = run["src"], run["index"]
    final = src.sizing(index + 1)
    assert final is not None
    first = src.sizing(0)
    assert np.max(np.abs(np.asarray(final.values) / np.asarray(first.values) - 1)) > 1e-3
    assert_skins_read_back(CpacsReader().read(out), final, src.inputs.stages.structure.options)
