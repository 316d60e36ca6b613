"""The real front half of the loop on the D150 and the results hand-off to CPACS
(issue 3, item 8): the run writes a copy of the input CPACS whose flightLoadCases read
back with the numbers of the store."""
from __future__ import annotations

import numpy as np
import pytest

from loadsfw import config as configmod
from loadsfw.db import Store
from loadsfw.pipeline import Pipeline
from loadsfw.plugins.cpacs.writer import read_flight_load_cases

from conftest import TESTS, TOY

CONFIG = f"""
name: d150-handoff
plugins: [{TOY}, {TESTS / 'toyplugins' / 'generic_static.py'}]
aircraft:
  file: {TESTS.parent / 'configs' / 'd150' / 'D150_v30.xml'}
  design_masses: {{mtom: 73500, mlm: 64500, mzfm: 61000, oem: 42600}}
structure: box-beam
masses:
  method: standard
  options:
    oem_cg: 0.27
    secondary:
      - {{name: engines, at: point, fraction: 0.24, position: [13.2, 5.75, -2.5], mirror: true}}
      - {{name: gear, at: point, fraction: 0.08, position: [17.0, 3.0, -2.0], mirror: true}}
      - {{name: wing systems, at: wing, fraction: 0.10}}
      - {{name: fuselage items, at: fuselage, fraction: 0.58, start: 0.03, end: 0.8}}
    cases:
      - {{name: MTOW_fwd, loading: forward, total: mtom}}
      - {{name: MZFW_aft, loading: aft}}
cases: {{method: toy-cases, options: {{load_factors: [2.5, -1.0]}}}}
solvers: {{trim: uniform-lift}}
recovery: {{method: fsm, options: {{components: [wing]}}}}
selection: [envelope-1d]
output: {{dir: out}}
"""


def test_d150_run_writes_its_critical_loads_back_to_cpacs(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text(CONFIG)
    summary = Pipeline(configmod.load(path)).run()
    assert summary.status == "done", summary.message
    store = Store.open(tmp_path / "out", create=False)
    try:
        ref = store.array_refs(summary.run_id)["results_handoff"][0]
        results = {r.name: r for r in store.results(summary.run_id, 0)}
        critical = {c.case for c in store.critical_cases(summary.run_id, 0)}
        P = {n: store.arrays.read(r.h5_file, r.h5_path + "/P_a")[0]
             for n, r in results.items()}
        cut = store.cut_loads(summary.run_id, 0)
        stations = store.monitor_stations(summary.run_id, 0)
    finally:
        store.close()
    out = tmp_path / "out" / ref
    assert out.name == "D150_v30_loadsfw.xml"
    cases = read_flight_load_cases(out)
    assert {c.name.split(" ")[0] for c in cases} == critical
    assert all(c.safety_factor == 1.5 and c.sizing_type == "limitLoad" for c in cases)
    cfg_fe = Pipeline(configmod.load(path)).config      # the wing nodes, in LRA order
    from loadsfw.pipeline.stages import Stages
    wing = np.nonzero(np.array(Stages(cfg_fe).fe.lra.component) == "wing")[0]
    for c in cases:
        name = c.name.split(" ")[0]
        np.testing.assert_allclose(c.nodal[0].loads, P[name].reshape(-1, 6)[wing],
                                   rtol=1e-12, atol=1e-9)
        row = list(zip(cut.case_names, cut.snapshots)).index((name, "static"))
        cols = [cut.station_names.index(s.name) for s in stations if s.component == "wing"]
        np.testing.assert_allclose(c.cut[0].loads, cut.values[row][cols], rtol=1e-12,
                                   atol=1e-9)
        assert c.load_factors[2] in (2.5, -1.0)
    # the copy reads back as CPACS, with the structural wing mass in its mass breakdown
    from loadsfw.plugins.cpacs.reader import CpacsReader
    back = CpacsReader().read(out)
    assert back.design_masses.mtom == pytest.approx(73500)
    wing_mass = [m for m in back.mass_items if "mWingsStructure" in (m.path or "")]
    assert wing_mass and wing_mass[0].mass == pytest.approx(summary.masses["wing"])
    # ... and the sized structure of the final sizing state (here the initial bending
    # sizing, state 0; tests/test_handoff_structure.py for the details): the skins read
    # back from the cells by the box-beam model equal the stored state
    store = Store.open(tmp_path / "out", create=False)
    try:
        state = store.sizing(summary.run_id, 0)
    finally:
        store.close()
    assert_skins_read_back(back, state)


def assert_skins_read_back(aircraft, state, structure_options=None):
    """The box-beam model of ``aircraft`` (thicknesses from the file) has the skin
    thicknesses of the stored sizing ``state`` (1e-12 relative)."""
    import dataclasses
    from loadsfw.plugins.beam.model import BoxBeamModel
    opts = dataclasses.replace(structure_options or BoxBeamModel.Options(),
                               initial_sizing="cpacs")
    read = BoxBeamModel(opts).initial_sizing(aircraft)
    v = dict(zip(state.names, state.values))
    skins = [i for i, n in enumerate(read.names) if "_skin/" in n]
    assert len(skins) > 50
    np.testing.assert_allclose(np.asarray(read.values)[skins],
                               [v[read.names[i]] for i in skins], rtol=1e-12, atol=0)
