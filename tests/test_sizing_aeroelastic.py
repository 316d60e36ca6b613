"""Aeroelastic sizing constraints (issue #12 item 3) on the D150 box-beam model.

* values against the independent computations the stability plugin uses
  (:func:`loadsfw.aeroelastic.derivatives.effectiveness` through the trim system,
  :func:`loadsfw.aeroelastic.static.restrained_divergence`), to 1e-9 relative;
* the adjoint / eigenvector sensitivities against central finite differences of the whole
  chain (sizing → box-beam rebuild → K_aa → solve / eigenproblem), 1e-6 relative on the
  largest entries; the box-beam ∂(uᵀKv)/∂x against finite differences of K_aa;
* the constraint active in a small optimisation: the free outboard skins thicken, the
  effectiveness ends on its minimum, the KKT conditions hold;
* bad options end in one clear error.
"""
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from loadsfw.contracts import SizingInput
from loadsfw.errors import InputError

cpacs_reader = pytest.importorskip("loadsfw.plugins.cpacs.reader")
CONFIG = Path(__file__).resolve().parents[1] / "configs" / "d150_quick.yaml"
POINT = {"mach": 0.576, "altitude": 0.0, "vd_eas": 196.0}


@pytest.fixture(scope="module")
def d150():
    from loadsfw.pipeline.stages import Stages
    from loadsfw.plugins.sizing.aeroelastic import AeroelasticBuilder, parse
    st = Stages.of_file(CONFIG)
    task = SizingInput(st.aircraft, st.structure, st.fe, st.sizing, (), None, 0,
                       {m.name: m for m in st.mass_cases}, st.aero_model, st.aero_grid, ())
    spec = parse({"aileron_effectiveness": {"min": 0.5, "points": [POINT]},
                  "divergence": {"margin": 1.15, "points": [POINT]}})
    cons = AeroelasticBuilder().constraints(task, spec)
    return st, task, cons


def _ref_structure(st):
    from loadsfw.aeroelastic.static import StaticStructure
    fe = st.fe
    return StaticStructure.free_aircraft(fe, fe.M_aa, np.asarray(st.mass_cases[0].cg, float))


def test_effectiveness_equals_the_trim_system_restrained_effectiveness(d150):
    from loadsfw.aeroelastic import controls as ctl
    from loadsfw.aeroelastic.derivatives import effectiveness
    st, task, cons = d150
    c = cons[0]
    x = np.asarray(task.sizing.values, float)
    roles = ctl.allocation(c.system.aero.grid, {}, c.point.eas)
    ref = effectiveness(_ref_structure(st), c.system.aero, np.asarray(st.fe.lra.xyz),
                        c.point.q, c.point.eas, roles, "aileron")
    eta = c.effectiveness(x)[0]
    assert eta == pytest.approx(ref["effectiveness_restrained"], rel=1e-9)
    assert c.rigid == pytest.approx(ref["rigid"], rel=1e-9)
    assert 0.0 < eta < 1.0                          # the flexible wing loses roll power
    assert c.value(x) == pytest.approx((1 - eta) / (1 - 0.5), rel=1e-12)


@pytest.mark.slow
def test_values_agree_with_the_stability_plugin_control_effectiveness_solver(d150):
    """The `control-effectiveness` solver of the stability plugin (its own AIC, spline,
    roles and trim system; ~50 s: it also scans for the reversal speed) on the same model
    and point: the effectiveness at V_D and the divergence EAS."""
    from types import SimpleNamespace as NS
    from loadsfw.contracts.interfaces import AeroelasticSystem
    from loadsfw.plugins.stability.solver import ControlEffectiveness, Divergence
    st, task, cons = d150
    x = np.asarray(task.sizing.values, float)
    system = AeroelasticSystem(st.aircraft, st.fe, st.mass_cases[0], st.aero_model,
                               st.aero_grid, POINT["mach"], POINT["altitude"])
    case = NS(name="VD", eas=POINT["vd_eas"], altitude=0.0, parameters={})
    out = ControlEffectiveness().solve(system, [case])[0].outputs
    assert cons[0].effectiveness(x)[0] == pytest.approx(out["aileron_effectiveness"],
                                                        rel=1e-9)
    div = Divergence().solve(system, [case])[0].outputs
    assert cons[1].speed(x) == pytest.approx(div["divergence_eas"], rel=1e-9)


def test_divergence_equals_the_restrained_divergence_of_the_stability_library(d150):
    from loadsfw.aeroelastic.static import restrained_divergence
    from loadsfw import atmosphere as atm
    st, task, cons = d150
    c = cons[1]
    x = np.asarray(task.sizing.values, float)
    s = _ref_structure(st)
    l = np.setdiff1d(np.arange(st.fe.n_a), np.concatenate([s.support, s.constrained]))
    q_ref = restrained_divergence(s.K_aa, c.system.aero.Q_aa, l)
    assert c.divergence(x)[0] == pytest.approx(q_ref, rel=1e-9)
    assert c.value(x) == pytest.approx(1.15 * 196.0 / np.sqrt(2 * q_ref / atm.RHO0), rel=1e-9)


def _fd_check(c, x, k=3, step=1e-4):
    g = c.gradient(x)
    worst = 0.0
    for j in np.argsort(-np.abs(g))[:k]:
        h = step * x[j]
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        fd = (c.value(xp) - c.value(xm)) / (2 * h)
        worst = max(worst, abs(g[j] - fd) / abs(fd))
    return g, worst


def test_effectiveness_adjoint_gradient_matches_finite_differences_of_the_whole_chain(d150):
    _, task, cons = d150
    x = np.asarray(task.sizing.values, float)
    g, worst = _fd_check(cons[0], x)
    assert worst < 1e-6, worst
    # the aileron's roll power is set by the wing's stiffness, not the fuselage's
    names = np.array(task.sizing.names)
    top = names[np.argsort(-np.abs(g))[:10]]
    assert all(n.startswith("wing/") for n in top), top


def test_divergence_eigenvalue_gradient_matches_finite_differences_of_the_whole_chain(d150):
    _, task, cons = d150
    x = np.asarray(task.sizing.values, float)
    _, worst = _fd_check(cons[1], x, k=2)
    assert worst < 1e-6, worst


def test_box_beam_stiffness_forms_match_finite_differences_of_K(d150):
    """∂(uᵀ K v)/∂x of random u, v for a skin, a web, a stringer, a cap and a fuselage
    variable (exercising EA, GJ, EI and the Timoshenko shear stiffness): ≤ 1.7e-8 rel."""
    from loadsfw.plugins.sizing.stiffness import BoxBeamStiffness
    st, task, _ = d150
    m = BoxBeamStiffness(st.structure, st.aircraft, st.sizing)
    x = np.asarray(st.sizing.values, float)
    rng = np.random.default_rng(1)
    U, V = rng.standard_normal((st.fe.n_a, 2)), rng.standard_normal((st.fe.n_a, 2))
    check_forms(m.stiffness_forms, lambda z: m.fe(z).K_aa, x, U, V, list(st.sizing.names),
                ("wing/upper_skin/b0/s10", "wing/spar1/web/s05", "wing/lower_stringers/b0/s03",
                 "wing/spar0/upper_cap/s04", "fuselage/shell/s08"), rtol=1e-6, atol=1e-9)


def check_forms(forms, matrix, x, U, V, names, variables, rtol, atol):
    """``forms(x, U, V)[j]`` = ∂(U_iᵀ A(x) V_i)/∂x_j against central differences of the
    matrix ``A = matrix(x)`` (step 1e-5 relative) for the named variables."""
    D = forms(x, U, V)
    for n in variables:
        j = names.index(n)
        h = 1e-5 * x[j]
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        dA = (sp.csr_array(matrix(xp)) - sp.csr_array(matrix(xm))) / (2 * h)
        fd = np.einsum("ij,ij->j", U, dA @ V)
        assert np.allclose(D[j], fd, rtol=rtol, atol=atol * np.abs(fd).max()), (n, D[j], fd)


@pytest.mark.slow
def test_effectiveness_constraint_is_active_in_a_small_optimisation(d150):
    """min mass over the outboard wing skins (stations s13–s17, 10 variables) subject to
    η ≥ 0.53 only (η = 0.508 at the start): the optimum has η on its minimum, the skins
    thicken where ∂η/∂m is largest, and the KKT conditions hold (≈ 25 SQP iterations,
    30–90 s on the shared 2-core machine: each iteration rebuilds the FE model)."""
    from loadsfw.plugins.sizing.aeroelastic import AeroelasticBuilder, parse
    from loadsfw.sizing import SQPOptions, sqp
    st, task, _ = d150
    spec = parse({"aileron_effectiveness": {"min": 0.53, "points": [POINT]}})
    c = AeroelasticBuilder().constraints(task, spec)[0]
    s = st.sizing
    free = np.array([n.startswith("wing/") and "_skin/" in n and int(n[-2:]) >= 13
                     for n in s.names])
    x0 = np.asarray(s.values, float)
    cvec = structural_mass_vector(st.structure, st.aircraft, s)
    evaluate = single_constraint(c)

    assert c.effectiveness(x0)[0] < 0.53                  # violated at the start
    r = sqp(cvec, evaluate, x0, s.lower, s.upper,
            SQPOptions(max_iterations=30, kkt_tol=1e-3, active_threshold=0.0), free)
    eta = c.effectiveness(r.x)[0]
    assert r.converged, r.message
    assert eta == pytest.approx(0.53, abs=1e-5)
    assert r.kkt < 1e-3 and r.lam[0] > 0
    grow = (r.x - x0)[free] / x0[free]
    per_kg = -c.gradient(x0)[free] / cvec[free]           # effectiveness gained per kg
    # the skins of the largest effectiveness per kg thicken most (s14: +92 %), those
    # that buy little (s16, s17 at the tip) go to their minimum gauge
    assert np.argmax(grow) in np.argsort(-per_kg)[:2] and grow.max() > 0.5
    weak = np.argsort(per_kg)[:4]
    assert np.allclose(r.x[free][weak], s.lower[free][weak], rtol=1e-6)
    assert c.value(r.x) <= 1.0 + 1e-6


@pytest.mark.parametrize("opts, err, text", [
    ({"aileron_effectiveness": {}}, InputError, "min: required"),
    ({"aileron_effectiveness": {"min": 1.2}}, InputError, "in (−1, 1)"),
    ({"aileron_effectiveness": {"min": "x"}}, InputError, "expected a number"),
    ({"aileron_effectiveness": {"min": 0.5, "speed": "VC"}}, InputError, "expected a number"),
    ({"aileron_effectiveness": {"min": 0.5, "contorl": "aileron"}}, InputError, "contorl"),
    ({"aileron_effectiveness": {"min": 0.5, "control": "spoiler"}}, InputError, "control"),
    ({"divergence": {"margin": -1}}, InputError, "positive"),
    ({"divergence": {"points": [{"mach": 1.1}]}}, InputError, "subsonic"),
    ({"reversal": {}}, InputError, "unknown aeroelastic constraint"),
    ({"flutter": {"margin": 1.15, "n_modes": -1}}, InputError, "n_modes"),
    ([1, 2], InputError, "expected a mapping"),
])
def test_bad_aeroelastic_options_give_one_clear_error(opts, err, text):
    from loadsfw.plugins.sizing.sizers import SqpOsqpSizer
    with pytest.raises(err, match="sizing.options.aeroelastic") as exc:
        SqpOsqpSizer(SqpOsqpSizer.Options(aeroelastic=opts))
    assert text in str(exc.value)


def test_clearance_points_come_from_the_far25_flutter_cases_or_fail_clearly():
    from types import SimpleNamespace as NS
    from loadsfw.plugins.sizing.aeroelastic import parse, points_of
    spec = parse({"aileron_effectiveness": {"min": 0.5}})["aileron_effectiveness"]
    cases = [NS(kind="flutter", altitude=0.0, mach=0.66,
                parameters={"vd_eas": 196.0, "mach_vd": 0.576, "variant": "constant-altitude"}),
             NS(kind="flutter", altitude=-2421.0, mach=0.576,
                parameters={"vd_eas": 196.0, "mach_vd": 0.576, "reference_altitude": 0.0}),
             NS(kind="flutter", altitude=7620.0, mach=1.02,
                parameters={"vd_eas": 184.5, "mach_vd": 0.89}),
             NS(kind="trim", altitude=0.0, mach=0.3, parameters={"vd_eas": 196.0})]
    pts = points_of(spec, cases, "aileron_effectiveness")
    assert [(p.mach, p.altitude, p.eas) for p in pts] == [(0.576, 0.0, 196.0),
                                                          (0.89, 7620.0, 184.5)]
    # without flutter cases: V_D of the other cases, its ISA Mach at their altitude
    (p,) = points_of(spec, cases[3:], "aileron_effectiveness")
    assert (p.altitude, p.eas) == (0.0, 196.0) and p.mach == pytest.approx(196.0 / 340.294,
                                                                            rel=1e-4)
    with pytest.raises(InputError, match="design dive speed"):
        points_of(spec, [NS(kind="trim", altitude=0.0, parameters={})],
                  "aileron_effectiveness")


def structural_mass_vector(structure, aircraft, sizing) -> np.ndarray:
    """c (n,): the box-beam structural mass is ``c · x`` + const (element mass per length
    derivatives times the element lengths)."""
    geo = structure.geometry(aircraft)
    J = structure.element_jacobian(aircraft, sizing)["mass"]
    length = np.linalg.norm(geo.xyz_g[geo.conn[:, 1]] - geo.xyz_g[geo.conn[:, 0]], axis=1)
    return np.asarray(J.T @ length).ravel()


def single_constraint(c):
    """The SQP's ``evaluate(x) → (g (1,), G (1, n))`` of one aeroelastic constraint."""
    def evaluate(x):
        return np.array([c.value(x)]), sp.csr_array(c.gradient(x)[None, :])
    return evaluate
