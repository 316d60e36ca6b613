"""The fully-stressed sizer re-analysing the full shell wingbox model within its call
(``reanalyses``, loadsfw/sizing/fsd.py; ``ShellSizingProblem.reanalyse``), on the D150 with
the synthetic 2.5 g / −1 g cases of tests/test_sizing_d150.py: a fresh analysis of the
result is much closer to fully stressed than after one analysis with held stress
resultants; the re-analysed problem equals a problem built from scratch at that sizing;
the direct tip solutions equal the reduced side's."""
import numpy as np
import pytest

from loadsfw.contracts import SizingInput
from test_sizing_d150 import d150_task


@pytest.fixture(scope="module")
def task():
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    return d150_task(ShellWingboxModel())


def _fresh_max_ratio(task, sizing, o):
    """Largest ratio of a problem built from a rebuilt FE model at ``sizing`` (the
    loop's next analysis, loads unchanged)."""
    fe = task.structure.build(task.aircraft, sizing)
    t2 = SizingInput(task.aircraft, task.structure, fe, sizing, task.stations,
                     task.critical, 1)
    prob = task.structure.sizing_problem(t2, o)[0]
    return float(prob.evaluate(sizing.values).g.max()), prob


def test_reanalysed_problem_equals_a_problem_built_at_that_sizing(task):
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    o = FullyStressedSizer.Options()
    prob = task.structure.sizing_problem(task, o)[0]
    x = np.asarray(task.sizing.values, float) * np.linspace(0.8, 1.3, len(task.sizing.values))
    x = np.clip(x, task.sizing.lower, task.sizing.upper)
    _, fresh = _fresh_max_ratio(task, task.sizing.with_values(x), o)
    a, b = prob.reanalyse(x).evaluate(x), fresh.evaluate(x)
    assert a.names == b.names
    np.testing.assert_allclose(a.g, b.g, rtol=1e-9, atol=1e-12)
    assert abs(prob.reanalyse(x).mass(x) - prob.mass(x)) == 0.0     # same mass terms


@pytest.mark.slow
def test_reanalysis_removes_most_of_the_violation_a_fresh_analysis_shows(task):
    # Measured (session 5): one analysis with held resultants leaves a fresh analysis of
    # its result at a largest ratio of 2.87, the re-analysed design at 1.16. What is left
    # is the root bay next to the rigid clamp (front-spar web buckling 1.16, rear-spar
    # caps 1.05 in region r00): strain-controlled members, whose stress the box's
    # curvature sets rather than their own area (docs/shell_wingbox.md, Limitations).
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    held = FullyStressedSizer(FullyStressedSizer.Options(reanalyses=0)).size(task)
    re = FullyStressedSizer().size(task)
    assert re.info["analyses"] > 3 and re.info["converged"]
    g_held, _ = _fresh_max_ratio(task, held.sizing, FullyStressedSizer.Options())
    g_re, prob = _fresh_max_ratio(task, re.sizing, FullyStressedSizer.Options())
    assert g_held > 2.0 and g_re < 1.2 and g_re < 0.5 * g_held, (g_held, g_re)
    # away from the root bay the re-analysed design is fully stressed for its own loads
    cs = prob.evaluate(re.sizing.values)
    names = task.sizing.names
    out = np.array([cs.owner[i] < 0 or "/r00" not in names[cs.owner[i]]
                    for i in range(len(cs.g))])
    assert cs.g[out].max() < 1.05, max(zip(cs.g[out], np.array(cs.names)[out]))


def test_direct_tip_solutions_equal_the_guyan_reduced_side(task):
    # a re-analysis solves the side directly (no reduction): the same six unit solutions
    # as the reduced side's static solution expanded by back-substitution
    from loadsfw.fe.solve import static
    model, ac = task.structure, task.aircraft
    x = np.clip(np.asarray(task.sizing.values, float)
                * np.linspace(1.2, 0.7, len(task.sizing.values)),
                task.sizing.lower, task.sizing.upper)
    s = task.sizing.with_values(x)
    direct = model.side_tip_solutions(ac, s)
    se = model.side_superelement(ac, s)
    K = len(se.lra_xyz)
    P = np.zeros((se.K_red.shape[0], 6))
    P[6 * (K - 1):6 * K] = np.eye(6)
    ref = se.full_displacements(static(se.K_red, P, spc=np.arange(6)))
    assert direct.shape == ref.shape
    np.testing.assert_allclose(direct, ref, rtol=0, atol=1e-9 * np.abs(ref).max())
