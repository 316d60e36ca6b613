"""The sized structure behind the StructuralModel contract: the hand-off asks the model
(``StructuralModel.sized_structure(aircraft, sizing)``, optional) and knows no model.

References: a model without the method is MissingCapability naming the model (and the
run's hand-off then carries masses and loads only, with that message as its note); a
plugin model's own SizedStructure is what the hand-off returns, built from the run's final
sizing state, and the CPACS writer writes it like a built-in model's (a skin thickness
and a web thickness of the plugin's region read back exactly, 1e-12 relative).
"""
from __future__ import annotations

import types
import warnings
from pathlib import Path

import numpy as np
import pytest

from loadsfw.contracts import (SizedRegion, SizedStructure, SizedSurface, SizingState,
                               StructuralModel)
from loadsfw.errors import MissingCapability
from loadsfw.pipeline import handoff

D150 = Path(__file__).resolve().parents[1] / "configs" / "d150" / "D150_v30.xml"


def _state(values) -> SizingState:
    n = len(values)
    return SizingState([f"box/t{i}" for i in range(n)], np.asarray(values, float),
                       np.zeros(n), np.ones(n), ["box"] * n, [f"t{i}" for i in range(n)],
                       ["m"] * n)


class _Store:
    """The two store calls of the hand-off's sized structure: ``sizing(run, k)`` (state
    ``index + 1`` is the sizing result of iteration ``index``)."""

    def __init__(self, states):
        self.states = states

    def sizing(self, run_id, k):
        return self.states.get(k)


class BareModel(StructuralModel):
    """A structural model that implements only the abstract methods."""

    name = "bare-model"

    def initial_sizing(self, aircraft):
        return _state([0.004])

    def build(self, aircraft, sizing):
        raise AssertionError("the hand-off must not build the model")


class OwnModel(BareModel):
    """A plugin model with its own sized structure: one region over the whole component
    segment ``cs`` (``wing_uid``) on the spars ``spars`` (uIDs, CS xsi), skins
    ``t0``, webs ``t1`` of the sizing."""

    name = "own-model"

    def __init__(self, wing_uid="W", cs_uid="CS", spars=(("S0", 0.2), ("S1", 0.6))):
        super().__init__()
        self.where = wing_uid, cs_uid, spars
        self.calls = []

    def sized_structure(self, aircraft, sizing):
        self.calls.append((aircraft, sizing))
        wing_uid, cs_uid, spars = self.where
        v = dict(zip(sizing.names, sizing.values))
        n = len(spars)
        one = np.ones(n - 1)
        region = SizedRegion((0.0, 1.0), 0.5, tuple(u for u, _ in spars),
                             np.array([x for _, x in spars]), v["box/t0"] * one,
                             v["box/t0"] * one, np.full(n, v["box/t1"]), np.full(n, 1e-4),
                             np.full(n, 1e-4), 1e-4 * one, 1e-4 * one)
        return SizedStructure(self.name, (SizedSurface("box", wing_uid, cs_uid, (region,)),),
                              ("stringers of the own model not written",))


def test_a_model_without_sized_structure_is_missing_capability_naming_it():
    ac, state = object(), _state([0.004])
    msg = r"structural model 'bare-model'.*no sized_structure\(aircraft, sizing\)"
    with pytest.raises(MissingCapability, match=msg):
        handoff.sized_structure(BareModel(), ac, state)
    # an object not derived from the contract: the same message, with its name
    with pytest.raises(MissingCapability, match=r"structural model 'duck'.*sized_struct"):
        handoff.sized_structure(types.SimpleNamespace(name="duck"), ac, state)
    # the run's hand-off: masses and loads only, the message as the note
    got = handoff._structure_of(_Store({0: state}), 1, 0, BareModel(), ac)
    assert got.model == "bare-model" and got.surfaces == ()
    assert len(got.notes) == 1 and "no sized_structure(aircraft, sizing)" in got.notes[0]


def test_a_plugin_model_gives_its_own_sized_structure_to_the_hand_off():
    ac = object()
    first, final = _state([0.004, 0.003]), _state([0.0051, 0.0062])
    model = OwnModel()
    got = handoff._structure_of(_Store({0: first, 1: final}), 1, 0, model, ac)
    assert isinstance(got, SizedStructure) and got.model == "own-model"
    # called once, with the aircraft and the final state (state index + 1) as stored
    assert len(model.calls) == 1 and model.calls[0][0] is ac
    np.testing.assert_array_equal(model.calls[0][1].values, final.values)
    reg = got.surfaces[0].regions[0]
    assert reg.skin_upper.tolist() == [0.0051] and reg.web.tolist() == [0.0062, 0.0062]
    assert handoff.sized_structure(model, ac, first).surfaces[0].regions[0].web[0] == 0.003


def test_the_cpacs_writer_writes_a_plugin_models_sized_structure(tmp_path):
    """The writer takes the plugin's SizedStructure like a built-in model's: the D150 HTP
    as one region on its two spars, skin 5.1 mm and web 6.2 mm read back at mid-span."""
    pytest.importorskip("loadsfw.plugins.cpacs.reader")
    from loadsfw.plugins.cpacs.reader import CpacsReader
    from loadsfw.plugins.cpacs.writer import write_results
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ac = CpacsReader().read(D150)
    wing = next(w for w in ac.wings if w is not ac.main_wing and w.symmetry is not None)
    cs = wing.component_segments[0]
    spars = [(s.uid, cs.spar_xsi(s.uid, 0.5)) for s in cs.spars]
    spars.sort(key=lambda s: s[1])
    assert len(spars) == 2
    model = OwnModel(wing.uid, cs.uid, tuple(spars))
    sized = handoff.sized_structure(model, ac, _state([0.0051, 0.0062]))
    with pytest.warns(Warning, match="stringers of the own model not written"):
        out = write_results(D150, tmp_path / "own.xml", structure=sized, aircraft=ac)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        back = CpacsReader().read(out)
    cs2 = next(w for w in back.wings if w.uid == wing.uid).component_segments[0]
    xm = 0.5 * (spars[0][1] + spars[1][1])
    for side in ("upper", "lower"):
        assert cs2.material_at(0.5, xm, side).thickness == pytest.approx(0.0051, rel=1e-12)
    for s in cs2.spars:
        assert s.web.thickness == pytest.approx(0.0062, rel=1e-12)
