"""The flutter-speed sizing constraint (issue #12 item 3) on the D150 CI box-beam model.

The CI profile (configs/d150_ci.yaml: coarse panels, one mass case) with the wing box at a
quarter of its initial sizing (not below 1.2 × the minimum gauges) so that it flutters:
p-k, 10 modes, 40 speeds, V_F ≈ 389 m/s EAS at M 0.576, sea level.

* the value is the stability plugin's p-k flutter speed for the same design, mass case
  and clearance case (1e-9 relative);
* the semi-analytic gradient (eigenvector sensitivities of the p-k root, the interpolated
  crossing, the exact mode derivatives) against central finite differences of the whole
  chain (rebuild → modes → Q_hh → p-k sweep → crossing), along random directions, with
  Richardson extrapolation (steps 1 % and 2 %): 1e-6 relative;
* the box-beam ∂(uᵀMv)/∂x against finite differences of M_aa;
* the exact k-derivative of the Q_hh(k) interpolant;
* an SQP sizing step with the constraint active lifts V_F to 1.15 V_D;
* bad options end in one clear error.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from loadsfw.contracts import LoadCase, SizingInput
from loadsfw.errors import InputError, MissingCapability
from test_sizing_aeroelastic import (check_forms, single_constraint,
                                     structural_mass_vector)

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "d150_ci.yaml"
MACH, VD = 0.576, 360.0           # V_D of the test point: 1.15 V_D = 414 m/s > V_F
SETTINGS = {"n_modes": 10, "n_speeds": 40}


@pytest.fixture(scope="module")
def soft():
    """The D150 CI model with a soft wing, its consistent mass case and a §25.629
    clearance case at M 0.576, sea level, V_D = 360 m/s EAS."""
    from loadsfw.pipeline.stages import Stages
    st = Stages.of_file(CONFIG)
    names = list(st.sizing.names)
    x = np.asarray(st.sizing.values, float).copy()
    wing = np.array([n.startswith("wing/") for n in names])
    x[wing] *= 0.25
    x = np.maximum(x, 1.2 * st.sizing.lower)
    sizing = st.sizing.with_values(x)
    fe = st.structure.build(st.aircraft, sizing)
    mc0 = st.mass_cases[0]
    mc = dataclasses.replace(mc0, M_aa=(sp.csr_array(mc0.M_aa) - st.fe.M_aa + fe.M_aa).tocsr())
    case = LoadCase(name=f"{mc.name}/FL000/flutter/const-alt", kind="flutter",
                    mass_case=mc.name, paragraph="25.629(b)", altitude=0.0, mach=MACH,
                    eas=1.15 * VD, parameters={"vd_eas": VD, "v_clearance_eas": 1.15 * VD,
                                               "mach_vd": MACH, "variant": "constant-altitude"})
    task = SizingInput(st.aircraft, st.structure, fe, sizing, (), None, 0, {mc.name: mc},
                       st.aero_model, st.aero_grid, (case,))
    return st, task, case, x


_BUILDERS: list = []


def _constraint(task, **kw):
    """The configured flutter constraint(s) (one builder: the AIC table is shared)."""
    from loadsfw.plugins.sizing.aeroelastic import AeroelasticBuilder, parse
    if not _BUILDERS:
        _BUILDERS.append(AeroelasticBuilder())
    return _BUILDERS[0].constraints(task, parse({"flutter": {**SETTINGS, **kw}}))


def test_value_equals_the_stability_plugin_flutter_speed(soft):
    from loadsfw.contracts import AeroelasticSystem
    from loadsfw.plugins.stability.solver import Flutter
    st, task, case, x = soft
    (c,) = _constraint(task)
    assert c.name == f"flutter/{case.name}" and c.kind == "flutter"
    system = AeroelasticSystem(st.aircraft, task.fe, task.mass_cases[case.mass_case],
                               st.aero_model, st.aero_grid, case.mach, case.altitude)
    out = Flutter(Flutter.Options(divergence=False, reversal=False, **SETTINGS)).solve(
        system, [case])[0].outputs
    assert out["flutter_found"] and not out["flutter_margin_ok"]
    assert c.speed(x) == pytest.approx(out["flutter_eas"], rel=1e-9)
    assert 380.0 < c.speed(x) < 400.0
    assert c.value(x) == pytest.approx(1.15 * VD / out["flutter_eas"], rel=1e-9)
    assert c.value(x) > 1.0                              # flutters below 1.15 V_D


def test_defaults_are_the_stability_solver_options():
    import inspect

    from loadsfw.aeroelastic.flutter import pk_solve
    from loadsfw.plugins.stability.solver import Options
    from loadsfw.sizing.aeroelastic_flutter import FlutterSettings
    d, o = FlutterSettings(), Options()
    for f in ("n_modes", "include_rigid", "k_values", "speed_range", "n_speeds",
              "structural_damping"):
        assert getattr(d, f) == getattr(o, f), f
    assert d.tol == inspect.signature(pk_solve).parameters["tol"].default


def _fd(c, x, d, h):
    """Richardson-extrapolated central difference of c.value along d (O(h⁴))."""
    def central(s):
        return (c.value(x + s * d) - c.value(x - s * d)) / (2 * s)
    return (4 * central(h) - central(2 * h)) / 3


def test_gradient_matches_finite_differences_of_the_whole_chain(soft):
    """Directional derivatives along random relative perturbations of the wing variables
    and of all variables (tail and fuselage too): 1e-6 relative, the p-k iteration
    converged to |Δk| ≤ 1e-10 so that the differences see the flutter root and not the
    iteration's convergence error. The step is 1 % (the signal of one variable is tiny
    against the ~1e-12 round-off of the modal and p-k chain: single-variable
    differences at 1e-5 are noise-limited to ~1e-3)."""
    st, task, _, x = soft
    (c,) = _constraint(task, tol=1e-10)
    g = c.gradient(x)
    a0 = c.analysis(x)
    names = list(st.sizing.names)
    wing = np.array([n.startswith("wing/") for n in names])
    rng = np.random.default_rng(0)
    for mask in (wing, np.ones(len(x), bool)):
        d = x * rng.uniform(-1.0, 1.0, len(x)) * mask
        fd = _fd(c, x, d, 1e-2)
        assert g @ d == pytest.approx(fd, rel=1e-6), (g @ d, fd)
        # the same crossing segment throughout (the interpolated speed is smooth there)
        for s in (-2e-2, 2e-2):
            assert c._segment(c.analysis(x + s * d)) == c._segment(a0)
    # the wing thicknesses raise V_F (g falls), the stiffness of its skins most
    assert g[wing].sum() < 0
    top = np.array(names)[np.argsort(g)[:5]]
    assert all(n.startswith("wing/") for n in top), top
    # at the default convergence (|Δk| ≤ 1e-6) the gradient is that of the converged
    # root (the two sweep roots are Newton-converged before the sensitivity)
    (c6,) = _constraint(task)
    assert c6.gradient(x) @ d == pytest.approx(g @ d, rel=1e-5)
    assert c6.speed(x) == pytest.approx(c.speed(x), rel=1e-6)


def test_gradient_with_structural_damping_matches_finite_differences(soft):
    """g = 0.02 in every mode (viscous, B_ii = g √(M_ii K_ii), as pk_solve adds it): its
    derivative through the modal mass and stiffness and the mode shapes, 1e-6."""
    _, task, _, x = soft
    (c,) = _constraint(task, tol=1e-10, structural_damping=0.02)
    (c0,) = _constraint(task, tol=1e-10)
    assert c.speed(x) > c0.speed(x)                   # damping delays the crossing
    d = x * np.random.default_rng(5).uniform(-1.0, 1.0, len(x))
    assert c.gradient(x) @ d == pytest.approx(_fd(c, x, d, 1e-2), rel=1e-6)


def test_mode_derivative_term_is_needed(soft):
    """Holding the modes fixed (the SOL 200 assumption) would leave most of the gradient
    out here: the explicit and modal terms are of the same size."""
    from loadsfw.sizing import aeroelastic_flutter as af
    st, task, _, x = soft
    (c,) = _constraint(task)
    full = c.gradient(x).copy()
    orig = af.FlutterMargin._mode_adjoint
    try:
        af.FlutterMargin._mode_adjoint = lambda *a, **k: None
        c._cache = (None, None)
        fixed = c.gradient(x)
    finally:
        af.FlutterMargin._mode_adjoint = orig
    assert np.linalg.norm(fixed - full) > 0.05 * np.linalg.norm(full)


def test_box_beam_mass_forms_match_finite_differences_of_M(soft):
    """∂(uᵀ M v)/∂x of random u, v for a skin, a web, stringers, a cap, an htp skin and a
    fuselage shell (mass, CG offset, rotary and polar inertia): ≤ 1e-7 relative."""
    from loadsfw.plugins.sizing.stiffness import BoxBeamStiffness
    st, task, _, x = soft
    m = BoxBeamStiffness(st.structure, st.aircraft, task.sizing)
    rng = np.random.default_rng(1)
    U, V = rng.standard_normal((task.fe.n_a, 2)), rng.standard_normal((task.fe.n_a, 2))
    check_forms(m.mass_forms, lambda z: m.fe(z).M_aa, x, U, V, list(st.sizing.names),
                ("wing/upper_skin/b0/s10", "wing/spar1/web/s05", "wing/lower_stringers/b0/s03",
                 "wing/spar0/upper_cap/s04", "htp/upper_skin/b0/s02", "fuselage/shell/s08"),
                rtol=1e-7, atol=1e-8)
    # the total structural mass: 1ᵀ-weighted translational forms give the mass jacobian
    J = m.mass_jacobian(x)
    assert set(J) == {"mass", "I_p", "cg_y", "cg_z", "i_y", "i_z"}


def test_gaf_interpolant_derivative_is_exact():
    from loadsfw.aeroelastic.flutter import GafInterpolator
    rng = np.random.default_rng(3)
    ks = np.array([0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2])
    Q = rng.standard_normal((8, 3, 3)) + 1j * rng.standard_normal((8, 3, 3))
    Q[0].imag = 0.0
    for kind in ("cubic", "linear"):
        gaf = GafInterpolator(ks, Q, kind)
        for k in (0.07, 0.33, 1.5):                    # inside, inside, extrapolated
            h = 1e-6
            rp, ip = gaf.real_and_imag_over_k([k + h])
            rm, im = gaf.real_and_imag_over_k([k - h])
            dr, di = gaf.derivative([k])
            assert np.allclose(dr, (rp - rm) / (2 * h), rtol=1e-6, atol=1e-8)
            assert np.allclose(di, (ip - im) / (2 * h), rtol=1e-6, atol=1e-8)


def test_no_flutter_is_the_sweep_limit_with_zero_gradient(soft):
    """Up to 0.5 × the clearance speed the soft wing does not flutter: g = m V_D / V_max
    with V_max the last sweep speed (EAS) and a zero gradient (documented decision)."""
    st, task, _, x = soft
    (c,) = _constraint(task, speed_range=[0.3, 0.5])
    assert math.isinf(c.speed(x))
    assert c.value(x) == pytest.approx(1.15 * VD / (0.5 * 1.15 * VD), rel=1e-12)
    assert not np.any(c.gradient(x))


@pytest.mark.slow
def test_sqp_sizing_step_lifts_the_flutter_speed_to_the_clearance(soft):
    """min mass over the outboard wing skins (stations s10–s17, 16 variables) subject to
    the flutter margin only (g = 1.049 at the start, V_F = 395 m/s): after 8 SQP
    iterations (each a rebuild, a modal solve, a p-k sweep and the gradient; ~25 s) the
    margin holds, g ≤ 1 + 1e-3 (V_F ≈ 414 m/s = 1.15 V_D), the constraint active with a
    positive multiplier. (Measured: g = 1.0008 after 3 iterations; the KKT tail of the
    diagonal-Hessian SQP is slow — ‖∇L‖ 0.03 after 10, 0.005 after 25 iterations, with
    the mass unchanged to 0.1 kg — so the test does not wait for it.)"""
    from loadsfw.sizing import SQPOptions, sqp
    st, task, _, x0 = soft
    (c,) = _constraint(task)
    s = task.sizing
    free = np.array([n.startswith("wing/") and "_skin/" in n and int(n[-2:]) >= 10
                     for n in s.names])
    cvec = structural_mass_vector(st.structure, st.aircraft, s)
    evaluate = single_constraint(c)

    v0 = c.speed(x0)
    assert c.value(x0) > 1.03
    r = sqp(cvec, evaluate, x0, s.lower, s.upper,
            SQPOptions(max_iterations=8, kkt_tol=1e-3, active_threshold=0.0), free)
    assert c.value(r.x) <= 1.0 + 1e-3
    assert c.speed(r.x) >= 1.15 * VD * (1 - 1e-3) > 1.04 * v0
    assert r.lam[0] > 0
    assert np.any(r.x[free] > x0[free] * 1.05)        # skins thickened where V_F gains
    assert np.all(r.x[~free] == x0[~free])


def test_sizers_take_the_flutter_constraint(soft):
    """Both box-beam sizers build it from their `aeroelastic` option; the fully-stressed
    update reports it (value, active, the flutter EAS)."""
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer, SqpOsqpSizer
    st, task, case, x = soft
    for cls in (FullyStressedSizer, SqpOsqpSizer):
        sz = cls(cls.Options(aeroelastic={"flutter": dict(SETTINGS)}))
        (c,) = sz._configured(task)
        assert c.kind == "flutter" and c.value(x) == pytest.approx(1.15 * VD / c.speed(x))


def test_a_stiffness_model_without_mass_forms_is_a_missing_capability(soft):
    from loadsfw.plugins.sizing.aeroelastic import AeroelasticBuilder, parse

    class StiffOnly:
        def fe(self, x): ...

        def stiffness_forms(self, x, U, V): ...

    st, task, _, _ = soft
    with pytest.raises(MissingCapability, match="mass_forms"):
        AeroelasticBuilder().constraints(task, parse({"flutter": {}}), StiffOnly())


@pytest.mark.parametrize("opts, text", [
    ({"flutter": {"margin": 0}}, "positive"),
    ({"flutter": {"n_modes": 0}}, "n_modes: expected an integer"),
    ({"flutter": {"n_speeds": 2.5}}, "n_speeds: expected an integer"),
    ({"flutter": {"include_rigid": "yes"}}, "include_rigid"),
    ({"flutter": {"k_values": [0.1, 0.2]}}, "at least 4"),
    ({"flutter": {"k_values": [0.1, 0.1, 0.2, 0.3]}}, "distinct"),
    ({"flutter": {"speed_range": [1.6, 0.3]}}, "0 < low < high"),
    ({"flutter": {"speed_range": 2}}, "[low, high]"),
    ({"flutter": {"structural_damping": -0.01}}, "g ≥ 0"),
    ({"flutter": {"mass_cases": "MTOW"}}, "list of mass case names"),
    ({"flutter": {"tol": 0.5}}, "tol: expected a convergence tolerance"),
    ({"flutter": {"modes": 10}}, "unknown key"),
    ({"flutter": {"points": [{"mach": 0.5, "vd_eas": 200, "mass_case": 3}]}}, "mass_case"),
    ({"flutter": {"points": [{"mach": 1.2}]}}, "subsonic"),
])
def test_bad_flutter_options_give_one_clear_error(opts, text):
    from loadsfw.plugins.sizing.sizers import SqpOsqpSizer
    with pytest.raises(InputError, match="sizing.options.aeroelastic.flutter") as exc:
        SqpOsqpSizer(SqpOsqpSizer.Options(aeroelastic=opts))
    assert text in str(exc.value)


def test_points_and_mass_cases_are_checked_against_the_iteration(soft):
    from loadsfw.plugins.sizing.aeroelastic import flutter_points, parse
    st, task, case, _ = soft
    spec = parse({"flutter": {"mass_cases": ["nope"]}})["flutter"]
    with pytest.raises(InputError, match="mass_cases: unknown mass case"):
        flutter_points(spec, task.cases, task.mass_cases)
    spec = parse({"flutter": {"points": [{"mach": 0.5, "vd_eas": 200.0,
                                          "mass_case": "nope"}]}})["flutter"]
    with pytest.raises(InputError, match="unknown mass case 'nope'"):
        flutter_points(spec, task.cases, task.mass_cases)
    # clearance: the flutter case itself; a supersonic clearance case is skipped
    hi = dataclasses.replace(case, name="hi", mach=1.02)
    spec = parse({"flutter": {}})["flutter"]
    pts = flutter_points(spec, task.cases + (hi,), task.mass_cases)
    assert [(p.label, p.mach, m, ref) for p, m, ref in pts] == [
        (case.name, MACH, case.mass_case, pytest.approx(1.15 * VD))]
    # explicit points without a mass case: every mass case of the iteration
    spec = parse({"flutter": {"points": [{"mach": 0.5, "vd_eas": 200.0}]}})["flutter"]
    (p, m, ref), = flutter_points(spec, task.cases, task.mass_cases)
    assert m == case.mass_case and ref is None and p.eas == 200.0
