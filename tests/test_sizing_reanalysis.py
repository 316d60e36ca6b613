"""Fully-stressed design with re-analysis (loadsfw/sizing/fsd.py, ``reanalyses``) on a
statically indeterminate structure with a closed-form fully-stressed design: parallel
bars of lengths L_i between two rigid plates under the force P (same elongation δ,
``σ_i = E δ / L_i``). The shortest bar is the most strained; stress-ratio resizing with
re-analysis moves all the load into it and takes the others to their minimum gauge a:
``δ = F L_1 / E``, ``A_1 = (P/δ − Σ_{i>1} E a / L_i) L_1 / E`` (Haftka & Gürdal §9.1.2).
The sizing problem holds the bar forces of its analysis (as the shell wing box holds its
stress resultants), so one call without re-analysis stops at the first redistribution."""
import numpy as np
import pytest
import scipy.sparse as sp

from loadsfw.sizing import fully_stressed
from loadsfw.sizing.problem import ConstraintSet

E, F, P, RHO = 70e9, 300e6, 1.0e6, 2800.0
L = np.array([1.0, 1.1, 1.25])
A_MIN, A_MAX = 1e-6, 1e-2


class Bars:
    """Bar forces of the analysis at ``x_a`` held; ``reanalyse`` re-solves."""

    def __init__(self, x_a):
        x_a = np.asarray(x_a, float)
        k = E * x_a / L
        delta = P / k.sum()
        self.N = k * delta                      # held bar forces
        self.c = RHO * L
        self.n = len(L)
        self.stations = ("bars",)
        self.analyses = 1

    def mass(self, x):
        return float(self.c @ np.asarray(x, float))

    def evaluate(self, x, aggregate=None, ks_rho=50.0, per_point=False):
        x = np.asarray(x, float)
        g = self.N / (x * F)
        G = sp.csr_array(np.diag(-g / x))
        n = self.n
        return ConstraintSet(g, G, ("bars",) * n, ("strength",) * n,
                             tuple(f"bar{i}" for i in range(n)), (None,) * n,
                             np.arange(n), np.ones(n))

    def reanalyse(self, x):
        return Bars(x)


def _exact():
    delta = F * L[0] / E
    a1 = (P / delta - np.sum(E * A_MIN / L[1:])) * L[0] / E
    return np.r_[a1, A_MIN, A_MIN]


def _run(memory, reanalyses=200):
    x0 = np.full(3, 2e-3)
    return fully_stressed(Bars(x0), x0, np.full(3, A_MIN), np.full(3, A_MAX), 5, 2.0, 1e-3,
                          1.0, None, reanalyses, 1e-9, memory)


@pytest.mark.parametrize("memory", [0, 4])
def test_reanalysis_reaches_the_closed_form_fully_stressed_design(memory):
    r = _run(memory)
    assert r.converged
    assert r.x == pytest.approx(_exact(), rel=1e-6)
    # a fresh analysis of the result: the short bar at its allowable
    g = Bars(r.x).evaluate(r.x).g
    assert g[0] == pytest.approx(1.0, rel=1e-6) and np.all(g[1:] < 1.0)


def test_one_analysis_alone_stops_at_the_first_redistribution():
    x0 = np.full(3, 2e-3)
    r = fully_stressed(Bars(x0), x0, np.full(3, A_MIN), np.full(3, A_MAX), 5, 2.0, 1e-3)
    assert r.analyses == 1
    g = Bars(r.x).evaluate(r.x).g            # re-analysed: far from fully stressed
    assert g[0] > 1.05 and g[2] < 0.95 and r.x[2] > 100 * A_MIN, g


def test_anderson_mixing_needs_far_fewer_analyses_than_plain_resizing():
    plain, acc = _run(0), _run(4)
    assert plain.analyses > 3 * acc.analyses, (plain.analyses, acc.analyses)


def test_too_few_reanalyses_is_reported_not_converged():
    r = _run(4, reanalyses=2)
    assert not r.converged and r.analyses == 3
