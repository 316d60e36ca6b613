"""The stiffening-ratio design rule of the cover panels (loadsfw/sizing/proportions.py,
sizer option ``stringer_skin_ratio``): values and gradients, the pairs of both structural
models, and its effect on the D150 fully-stressed design (without it the stringers thin
to their minimum area under skins that carry everything)."""
import numpy as np
import pytest

from loadsfw.sizing.proportions import StiffeningRatio, pairs_by_name
from test_sizing_d150 import d150_task

NAMES = ("wing/upper_skin/b0/s00", "wing/upper_stringers/b0/s00", "wing/spar0/web/s00",
         "wing/lower_skin/b0/s00", "wing/lower_stringers/b0/s00")


def test_rows_and_gradients_against_central_differences():
    i_str, i_skin, b = pairs_by_name(NAMES, {NAMES[1]: 0.15, NAMES[4]: 0.12,
                                             "wing/upper_stringers/b1/s00": 0.2})
    assert list(i_str) == [1, 4] and list(i_skin) == [0, 3] and list(b) == [0.15, 0.12]
    blk = StiffeningRatio(i_str, i_skin, b, 0.5, NAMES, len(NAMES))
    x = np.array([0.006, 4e-4, 0.003, 0.005, 2e-4])
    cs = blk.evaluate(x)
    assert cs.g == pytest.approx([0.5 * 0.15 * 0.006 / 4e-4, 0.5 * 0.12 * 0.005 / 2e-4],
                                 rel=1e-14)
    assert list(cs.owner) == [1, 4] and set(cs.kind) == {"stiffening_ratio"}
    G = cs.G.toarray()
    for v in range(len(x)):
        h = 1e-6 * x[v]
        xp, xm = x.copy(), x.copy()
        xp[v] += h
        xm[v] -= h
        fd = (blk.evaluate(xp).g - blk.evaluate(xm).g) / (2 * h)
        assert G[:, v] == pytest.approx(fd, rel=1e-7, abs=1e-12)
    # one fully-stressed step (exponent 1) lands on A = r b t
    assert (x[1] * cs.g[0]) == pytest.approx(0.5 * 0.15 * 0.006, rel=1e-14)


def test_shell_model_pitches_are_the_local_stringer_spacing_of_its_regions():
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    from test_sizing_d150 import D150, cpacs_reader
    ac = cpacs_reader.CpacsReader().read(D150)
    model = ShellWingboxModel()
    names = model.initial_sizing(ac).names
    p = model.stringer_pitches(ac)
    i_str, i_skin, b = pairs_by_name(names, p)
    shell = [i for i in i_str if "/r" in names[i]]
    other = [i for i in i_str if names[i].startswith(("htp/", "vtp/"))]
    assert len(shell) >= 2 * 16 and len(other) > 0
    assert all(names[j] == names[i].replace("_stringers/", "_skin/")
               for i, j in zip(i_str, i_skin))
    # stringers converge towards the tip (count kept from the root; 2.4 cm at the tip)
    up = [b[k] for k, i in enumerate(i_str) if names[i].startswith("wing/upper_stringers")]
    assert 0.01 < min(up) < max(up) < 0.3 and up[0] > 3 * up[-1]


@pytest.mark.slow
def test_d150_stringers_keep_the_ratio_and_vanish_without_it():
    from loadsfw.plugins.beam.model import BoxBeamModel
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    task = d150_task(BoxBeamModel())
    names = task.sizing.names
    i_str, i_skin, b = pairs_by_name(names, task.structure.stringer_pitches(task.aircraft))
    wing = np.array([names[i].startswith("wing/") for i in i_str])
    off = FullyStressedSizer(FullyStressedSizer.Options(stringer_skin_ratio=0.0)).size(task)
    on = FullyStressedSizer(FullyStressedSizer.Options(stringer_skin_ratio=0.5)).size(task)
    x0, x1 = off.sizing.values, on.sizing.values
    # without the rule: skins over stringers thinned to a few per cent of the skin area
    thin = (x0[i_str] / (b * x0[i_skin]) < 0.05) & wing
    assert thin.sum() >= 10, np.sort(x0[i_str] / (b * x0[i_skin]))[:10]
    # with it: every cover keeps A >= r b t after each pass (the link of the update)
    below = x1[i_str] < task.sizing.upper[i_str]
    ratio = x1[i_str] / (b * x1[i_skin])
    assert below.all() and ratio.min() >= 0.5 * (1 - 1e-12)
    g = [c for c in on.constraints if c.kind == "stiffening_ratio"]
    assert len(g) == len(i_str) and max(c.value for c in g) <= 1.0 + 1e-12
    assert {c.name.split("/", 1)[1] for c in g} >= {"wing/s03/upper_stringers/b0"}
    assert on.info["mass_wing"] > off.info["mass_wing"]


def test_a_model_without_stringer_pitches_is_sized_and_says_the_rule_did_not_apply():
    from types import SimpleNamespace as NS

    from loadsfw.contracts import SizingInput, SizingState
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    from test_sizing_sqp import problem as _problem
    prob, lo, up = _problem.__wrapped__()
    n = prob.n
    state = SizingState(tuple(f"v{i}" for i in range(n)), np.full(n, 0.008), lo, up,
                        ("box",) * n, ("r",) * n, ("m",) * n)
    structure = NS(name="custom", sizing_problem=lambda task, o: (prob, np.ones(n, bool),
                                                                  {"box": (prob.c, 0.0)}))
    r = FullyStressedSizer().size(SizingInput(None, structure, None, state, (), None, 0))
    assert "not applied" in r.info["stiffening_ratio"] and "custom" in r.info["stiffening_ratio"]


def test_an_unknown_constraint_kind_is_an_input_error_naming_the_key():
    from loadsfw.errors import InputError
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer, SqpOsqpSizer
    for S in (FullyStressedSizer, SqpOsqpSizer):
        with pytest.raises(InputError, match="sizing.options.constraints.*'strenght'"):
            S.Options(constraints=("strenght", "web_buckling"))
    assert "rib_crushing" in FullyStressedSizer.Options(
        constraints=("strength", "rib_crushing")).constraints
