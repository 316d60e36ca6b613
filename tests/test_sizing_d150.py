"""The fully-stressed sizer on the D150 box-beam model (A320 class) with synthetic
critical loads: a 2.5 g pull-up and a −1 g push-over, elliptic lift on the wing balanced
by the structure's inertia and the rest of the MTOM at the LRA root, recovered by the fsm
recovery. Band for the sized wing box (both sides, skins + stringers + spars, ribs
excluded): 1.5–6 t. Reasoning: the A320's whole wing is ~8.8 t (Torenbeek-class data),
of which the primary box is roughly half; with lift only (no fuel or engine relief: heavier)
and ultimate allowables without fatigue knock-downs (lighter) a few tonnes is the
plausible range, a fraction of a tonne or above ~6 t would mean a wrong load path."""
import time
from pathlib import Path

import numpy as np
import pytest

from loadsfw.contracts import Response, SizingInput
from loadsfw.contracts.interfaces import AeroelasticSystem
from loadsfw.plugins.beam.model import BoxBeamModel
from loadsfw.plugins.recovery.fsm import FsmRecovery
from loadsfw.plugins.sizing.sizers import FullyStressedSizer

cpacs_reader = pytest.importorskip("loadsfw.plugins.cpacs.reader")
D150 = Path(__file__).resolve().parents[1] / "configs" / "d150" / "D150_v30.xml"
MTOM, G0 = 73500.0, 9.80665


def synthetic_critical_loads(ac, fe):
    """(stations, cut loads) of a 2.5 g pull-up and a −1 g push-over (module docstring);
    also used by benchmarks/sizing_aileron_study.py."""
    lra = fe.lra
    wing = np.array([c == "wing" for c in lra.component])
    y = lra.xyz[:, 1]
    semi = np.abs(y[wing]).max()
    mz = fe.M_aa.diagonal()[2::6]
    root = int(np.flatnonzero(lra.parent < 0)[0])

    def loads(n):
        P = np.zeros(6 * lra.n_nodes)
        w = np.where(wing, np.sqrt(np.clip(1 - (y / semi) ** 2, 0, None)), 0.0)
        P[2::6] = n * MTOM * G0 * w / w.sum() - n * G0 * mz
        P[6 * root + 2] -= P[2::6].sum()          # the rest of the aircraft's inertia
        return P[None]

    rec = FsmRecovery()
    stations = rec.stations(ac, fe)
    cut = rec.recover(AeroelasticSystem(ac, fe, None), stations,
                      [Response("pullup_2.5g", loads(2.5)), Response("pushover_-1g", loads(-1.0))])
    return stations, cut


def d150_task(model) -> SizingInput:
    """The sizing input of the D150 with A320 design masses, ``model`` at its initial
    sizing, under the synthetic critical loads (also used by the fuselage and shell-wingbox
    sizing tests)."""
    from loadsfw.contracts.aircraft import DesignMasses
    ac = cpacs_reader.CpacsReader().read(D150).with_design_masses(
        DesignMasses(MTOM, 61000.0, 64500.0, 42600.0))
    s = model.initial_sizing(ac)
    fe = model.build(ac, s)
    stations, cut = synthetic_critical_loads(ac, fe)
    return SizingInput(ac, model, fe, s, tuple(stations), cut, 0)


@pytest.fixture(scope="module")
def sized():
    model = BoxBeamModel()
    task = d150_task(model)
    ac, s = task.aircraft, task.sizing
    t0 = time.perf_counter()
    res = FullyStressedSizer(FullyStressedSizer.Options(inner_iterations=10)).size(task)
    wall = time.perf_counter() - t0
    geo = model.geometry(ac)
    ribs = float(sum(m for m, c in zip(geo.lumped_mass, geo.lumped_comp) if c == "wing"))
    return model, ac, s, res, ribs, wall, task


def test_d150_fully_stressed_gives_positive_thicknesses_within_the_bounds(sized):
    model, ac, s, res, _, wall, task = sized
    v = res.sizing.values
    assert np.all(v > 0)
    assert np.all(v >= s.lower) and np.all(v <= s.upper)
    wing = np.array([n.startswith("wing/") for n in s.names])
    assert not np.allclose(v[wing], s.values[wing])          # the wing was resized
    assert res.info["n_active"] > 0 and res.info["max_ratio"] < 1.2
    assert wall < 10.0
    # the store ties each constraint to a load case by name (db record_constraints)
    cases = set(task.critical.case_names)
    assert {c.case for c in res.constraints} <= cases | {None}
    assert all(len(c.name) <= 200 for c in res.constraints)


def test_d150_sized_wing_box_mass_is_plausible_for_the_a320_class(sized):
    model, ac, s, res, ribs, _, _ = sized
    fe = model.build(ac, res.sizing)
    box = fe.component_mass["wing"] - ribs
    assert res.info["mass_wing"] == pytest.approx(fe.component_mass["wing"], rel=1e-9)
    assert 1500.0 < box < 6000.0, box


@pytest.mark.slow
def test_d150_sqp_osqp_is_feasible_lighter_than_fully_stressed_and_reports_its_active_set(sized):
    """30 SQP iterations from one fully-stressed pass (about 35 s on 2 cores): feasible to
    0.1 %, no heavier than the fully-stressed wing, the active set in info and on the
    constraints."""
    from loadsfw.plugins.sizing.sizers import SqpOsqpSizer
    model, ac, s, fsd, _, _, task = sized
    res = SqpOsqpSizer(SqpOsqpSizer.Options(max_iterations=30)).size(task)
    assert res.info["max_ratio"] < 1.001
    assert res.info["mass_wing"] <= fsd.info["mass_wing"] * 1.001
    active = [c for c in res.constraints if c.active]
    assert active and res.info["n_active"] == len(active)
    assert res.info["active_set"].split(";")[0] == active[0].name
    v = res.sizing.values
    assert np.all(v >= s.lower) and np.all(v <= s.upper)


def test_sizers_are_registered_under_their_planned_names():
    from loadsfw.plugins.sizing.sizers import SqpOsqpSizer
    from loadsfw.registry import Registry
    reg = Registry.load()
    assert reg.get("sizer", "fully-stressed") is FullyStressedSizer
    assert reg.get("sizer", "sqp-osqp") is SqpOsqpSizer
    assert not reg.is_missing("sizer", "sqp-osqp")
