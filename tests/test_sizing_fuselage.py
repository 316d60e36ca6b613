"""Fuselage shell sizing (loadsfw.sizing.fuselage, issue #12 items 1–2): stresses of the
closed shell against closed forms and resultants, the fully-stressed thickness of a
pressurised tube in bending against the closed form, curved-panel buckling against a
hand value of the cited formula, gradients against finite differences, the SQP on the
fuselage block, the D150 fuselage sized by both paths, and bad options."""
from __future__ import annotations

import numpy as np
import pytest

from loadsfw.errors import InputError
from loadsfw.sections import Material
from loadsfw.sections.shell import ellipse_points, shell_section
from loadsfw.sizing import (BoxSizingProblem, FuselageParameters, FuselageStation,
                            FuselageStations, SQPOptions, fully_stressed, sqp)
from loadsfw.sizing.fuselage import section_influence

AL = Material(E=72.0e9, G=27.0e9, rho=2800.0)
NU = 0.33


def _station(poly, loads, index=0, tension=420e6, compression=420e6, pressurised=True,
             name="fuselage/000"):
    loads = np.atleast_2d(np.asarray(loads, float))
    return FuselageStation(name, np.asarray(poly, float), index, loads,
                           tuple(f"case{k}" for k in range(len(loads))), AL, tension,
                           compression, NU, pressurised)


def _simpson(inf, L):
    """∫ q ds per wall of the shell (Simpson: exact for the quadratic flows) and the
    wall vectors, from the node and midpoint values of B_q L."""
    P = inf["section"].nodes
    n = len(P)
    q = inf["B_q"] @ L
    d = np.roll(P, -1, axis=0) - P
    return (q[:n] + 4.0 * q[n:] + np.roll(q[:n], -1)) / 6.0, d, P


# ---------------------------------------------------------------------------- stresses
def test_tube_stresses_match_the_thin_walled_closed_forms():
    """r = 2 m, 720-gon (its EI is 1.3e-5 below the circle's): σ = M r/(π r³ t),
    q = V/(π r) at the neutral axis, q = T/(2π r²)."""
    r = 2.0
    inf = section_influence(ellipse_points(r, r, n=720))
    assert inf["radius"] == pytest.approx(r, rel=1e-4)
    assert inf["area"] == pytest.approx(np.pi * r * r, rel=1e-4)
    M, V, T = 1.0e6, 1.0e5, 1.0e6
    for L, ref in (([0, 0, 0, 0, M, 0], M * r / (np.pi * r ** 3)),
                   ([0, 0, 0, 0, 0, M], M * r / (np.pi * r ** 3))):
        assert np.abs(inf["B_s"] @ np.array(L, float)).max() == pytest.approx(ref, rel=1e-4)
    for L in ([0, V, 0, 0, 0, 0], [0, 0, V, 0, 0, 0]):
        q = inf["B_q"] @ np.array(L, float)
        assert np.abs(q).max() == pytest.approx(V / (np.pi * r), rel=1e-4)
    q = inf["B_q"] @ np.array([0, 0, 0, T, 0, 0], float)
    assert np.allclose(q, T / (2 * np.pi * r * r), rtol=1e-4)


def test_stresses_of_an_offset_unsymmetric_section_return_the_applied_loads():
    """Egg-shaped section (different upper/lower halves) off the origin, tilted: the
    direct stresses integrate to (Fx, My, Mz) and the shear flows to (Fy, Fz, Mx) about
    the origin (node/midpoint Simpson sums: exact for the linear σ and quadratic q)."""
    a = np.linspace(0, 2 * np.pi, 96, endpoint=False)
    rz = np.where(np.sin(a) > 0, 2.2, 1.7)
    P = np.column_stack([1.9 * np.cos(a), rz * np.sin(a)])
    c, s = np.cos(0.3), np.sin(0.3)
    P = P @ np.array([[c, s], [-s, c]]) + [0.4, -0.25]
    inf = section_influence(P)
    L = np.array([3.0e4, -2.0e4, 5.0e4, 7.0e4, -4.0e5, 2.5e5])
    I, d, Pn = _simpson(inf, L)
    assert np.allclose((I[:, None] * d).sum(axis=0), L[1:3], rtol=1e-12, atol=1e-6)
    arm = Pn[:, 0] * d[:, 1] - Pn[:, 1] * d[:, 0]
    assert (I * arm).sum() == pytest.approx(L[3], rel=1e-12)
    n = len(Pn)
    sg = inf["B_s"] @ L                                       # σ·t at nodes, midpoints
    ell = np.linalg.norm(d, axis=1)
    s0, s1, sm = sg[:n], np.roll(sg[:n], -1), sg[n:]
    Fx = np.sum(ell * (s0 + s1) / 2)
    p0, p1, pm = Pn, np.roll(Pn, -1, axis=0), 0.5 * (Pn + np.roll(Pn, -1, axis=0))
    mom = (ell[:, None] * (s0[:, None] * p0 + 4 * sm[:, None] * pm + s1[:, None] * p1) / 6).sum(0)
    assert Fx == pytest.approx(L[0], rel=1e-12)
    assert mom[1] == pytest.approx(L[4], rel=1e-12)          # My = ∫ z σ dA
    assert -mom[0] == pytest.approx(L[5], rel=1e-12)         # Mz = −∫ y σ dA


def test_shear_flows_put_the_shear_resultant_at_the_thin_walled_shear_centre():
    """A shear force through the shear centre produces no twist (∮ q ds/(G t) = 0): its
    line of action from the exact flows equals ThinWalledSection.shear_centre (boom
    idealisation, error ∝ pieces⁻²: 1.3e-6 m at 8 pieces per wall, 5e-9 m at 32)."""
    a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ry = np.where(np.cos(a) > 0, 2.4, 1.5)                   # unsymmetric in y
    P = np.column_stack([ry * np.cos(a), 1.8 * np.sin(a)]) + [0.3, 0.1]
    c, s = np.cos(0.4), np.sin(0.4)
    P = P @ np.array([[c, s], [-s, c]])                      # no symmetry axis along y or z
    inf = section_influence(P)
    sc = shell_section(P, 0.002, AL).shear_centre(sub=8)

    def twist(Lv):
        I, d, _ = _simpson(inf, np.asarray(Lv, float))
        return (I * np.linalg.norm(d, axis=1)).sum()        # ∮ q ds (uniform G t)

    # Fz = 1 at (y, ·): Mx = y Fz about the origin; Fy = 1 at (·, z): Mx = −z Fy
    y_sc = -twist([0, 0, 1, 0, 0, 0]) / (twist([0, 0, 1, 1, 0, 0]) - twist([0, 0, 1, 0, 0, 0]))
    z_sc = twist([0, 1, 0, 0, 0, 0]) / (twist([0, 1, 0, 1, 0, 0]) - twist([0, 1, 0, 0, 0, 0]))
    assert y_sc == pytest.approx(sc[0], abs=1e-5)
    assert z_sc == pytest.approx(sc[1], abs=1e-5)
    centre = shell_section(P, 0.002, AL).properties(shear_centre=False).centroid
    assert np.hypot(y_sc - centre[0], z_sc - centre[1]) > 0.01    # 12 mm off the centroid


# ---------------------------------------------------------------------------- fully stressed
@pytest.mark.parametrize("M, Ft, Fc, governing", [(0.0, 420e6, 300e6, 1),
                                                  (2.0e6, 420e6, 300e6, 3),
                                                  (2.0e6, 300e6, 420e6, 0),
                                                  (2.0e7, 420e6, 300e6, 3)])
def test_fully_stressed_tube_in_bending_and_pressure_matches_the_closed_form(M, Ft, Fc,
                                                                             governing):
    """Circular tube r = 2 m, pure bending My = M (ultimate), Δp = 59.3 kPa (u = 1.5,
    §25.365(d) 1.33), skin only (λ = 0): t is the largest of the von Mises thicknesses
    √(σx² − σxσh + σh²)·t/F of (0) the tension side with pressure (σx = M/(π r² t) +
    p r/2t, σh = p r/t), (1) the pressure alone (σx = k p r/2t, σh = k p r/t), (2) the
    compression side without pressure (σx = −M/(π r² t), σh = 0), (3) the compression
    side with pressure (σx = −M/(π r² t) + p r/2t: compression with hoop tension raises
    von Mises, so (3) governs (2) whenever both are compressive); F = σ_t or σ_c by the
    sign of σx."""
    r, dp, u, k = 2.0, 59.3e3, 1.5, 1.33
    prm = FuselageParameters(pressure=dp, stringer_ratio=0.0, kinds=("strength",))
    st = _station(ellipse_points(r, r, n=720), [0, 0, 0, 0, M, 0], tension=Ft,
                  compression=Fc)
    fus = FuselageStations([st], 1, prm)
    p = u * dp
    b = M / (np.pi * r * r)

    def vm(sx, sh):
        return np.sqrt(sx * sx - sx * sh + sh * sh)
    cands = [vm(b + p * r / 2, p * r) / Ft, vm(k * p * r / 2, k * p * r) / Ft,
             vm(-b, 0.0) / (Fc if b > 0 else Ft),
             vm(-b + p * r / 2, p * r) / (Fc if -b + p * r / 2 < 0 else Ft)]
    t_ref = max(cands)
    assert int(np.argmax(cands)) == governing
    t = fus.fully_stressed([0.004], [1e-5], [0.05])[0]
    assert t == pytest.approx(t_ref, rel=1e-4)
    cs = fus.evaluate([t])
    assert cs.g[0] == pytest.approx(1.0, rel=1e-12)
    assert (cs.case[0] == "") == (M == 0.0)                 # pressure alone: no flight case
    # the generic fully-stressed update through a sizing problem lands on it in one pass
    prob = BoxSizingProblem([], np.array([1.0]), blocks=[fus])
    r_ = fully_stressed(prob, [0.004], np.array([1e-5]), np.array([0.05]),
                        inner_iterations=3, max_change=10.0)
    assert r_.x[0] == pytest.approx(t, rel=1e-12)


def test_unpressurised_station_has_no_pressure_rows():
    st = _station(ellipse_points(2.0, 2.0, n=96), [0, 0, 0, 0, 1e6, 0], pressurised=False)
    fus = FuselageStations([st], 1, FuselageParameters(kinds=("strength",)))
    u = fus.unit_stresses(st)
    assert len(u.row) == 1 and np.all(u.pressure == 0.0)
    st_p = _station(ellipse_points(2.0, 2.0, n=96), [0, 0, 0, 0, 1e6, 0])
    u = fus.unit_stresses(st_p)
    assert list(u.row) == [0, 0, -1]
    assert np.allclose(u.pressure, [0.0, 1.5 * 59.3e3, 1.5 * 1.33 * 59.3e3])


# ---------------------------------------------------------------------------- buckling
def test_curved_panel_buckling_matches_the_hand_value():
    """r = 2 m, t = 2 mm (λ = 0), b = 0.2 m, a = 0.53 m, E = 72 GPa, ν = 0.33:
    D = π²E/(12(1−ν²)) = 66.45 GPa; σ_cr = 4 D (t/b)² + 0.3 E t/r = 26.58 + 21.60 =
    48.18 MPa; k_s = 5.35 + 4 (b/a)² = 5.920, τ_cr = k_s D (t/b)² + 0.1 E t/r = 39.34 +
    7.20 = 46.54 MPa. Uniform σ = −20 MPa (Fx = −2π r t σ) and τ = 10 MPa (T = 2 A t τ):
    g = 20/48.18 + (10/46.54)² = 0.41509 + 0.04617 = 0.46127."""
    r, t = 2.0, 0.002
    prm = FuselageParameters(stringer_ratio=0.0, kinds=("skin_buckling",))
    poly = ellipse_points(r, r, n=1440)
    A = section_influence(poly)["area"]
    P = section_influence(poly)["perimeter"]
    Fx, T = -P * t * 20e6, 2 * A * t * 10e6
    cases = {"compression": ([Fx, 0, 0, 0, 0, 0], 0.41509),
             "shear": ([0, 0, 0, T, 0, 0], 0.04617),
             "combined": ([Fx, 0, 0, T, 0, 0], 0.46127)}
    for name, (L, ref) in cases.items():
        fus = FuselageStations([_station(poly, L, pressurised=False)], 1, prm)
        g = fus.evaluate([t]).g[0]
        assert g == pytest.approx(ref, rel=2e-4), name
    # the flat-plate limit (no curvature terms): σ_cr = 26.58 MPa
    flat = FuselageParameters(stringer_ratio=0.0, kinds=("skin_buckling",),
                              curvature_compression=0.0, curvature_shear=0.0)
    fus = FuselageStations([_station(poly, cases["compression"][0], pressurised=False)], 1,
                           flat)
    assert fus.evaluate([t]).g[0] == pytest.approx(20e6 / 26.5818e6, rel=2e-4)


def test_pressure_relieves_buckling_but_the_unpressurised_row_still_governs():
    """§25.365(a) 'from zero up to the maximum': the compression side without pressure
    is critical for buckling; with pressure the same loads give a lower ratio."""
    poly = ellipse_points(2.0, 2.0, n=192)
    L = [0, 0, 0, 0, 5.0e6, 0]
    prm = FuselageParameters(kinds=("skin_buckling",))
    fus = FuselageStations([_station(poly, L)], 1, prm)
    g_p = fus.evaluate([0.002]).g[0]
    g_u = FuselageStations([_station(poly, L, pressurised=False)], 1, prm).evaluate([0.002]).g[0]
    assert g_p == pytest.approx(g_u, rel=1e-12)
    u = fus.unit_stresses(fus.stations[0])                # rows: flight, flight + Δp, Δp
    relief = u.sx[1].min() - u.sx[0].min()
    assert relief == pytest.approx(1.5 * 59.3e3 * u.area / u.perimeter, rel=1e-12)


# ---------------------------------------------------------------------------- gradients
def test_gradients_match_central_differences():
    """Four stations (tilted egg sections, six random ultimate rows each, pressurised and
    not, λ = 0.5), both kinds and the KS aggregate: ∂g/∂t vs central differences
    h = 1e-6 t, 1e-6 relative."""
    rng = np.random.default_rng(7)
    a = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    sts = []
    for i in range(4):
        P = np.column_stack([(1.8 + 0.1 * i) * np.cos(a), (2.0 + 0.3 * (np.sin(a) > 0))
                             * np.sin(a)]) + [0.05 * i, -0.1]
        L = rng.normal(size=(6, 6)) * [2e5, 1e5, 3e5, 5e5, 5e6, 2e6]
        sts.append(_station(P, L, index=i, pressurised=(i % 2 == 0), name=f"fuselage/{i}"))
    fus = FuselageStations(sts, 5, FuselageParameters())
    x = np.array([0.0021, 0.0017, 0.0032, 0.0026, 1.0])
    for agg in (None, "station"):
        cs = fus.evaluate(x, aggregate=agg)
        G = cs.G.toarray()
        assert G.shape == (len(cs.g), 5) and not G[:, 4].any()
        for j in range(4):
            h = 1e-6 * x[j]
            xp, xm = x.copy(), x.copy()
            xp[j] += h
            xm[j] -= h
            fd = (fus.evaluate(xp, aggregate=agg).g - fus.evaluate(xm, aggregate=agg).g) / (2 * h)
            rows = G[:, j] != 0
            assert rows.any()
            assert np.allclose(G[rows, j], fd[rows], rtol=1e-6, atol=0), (agg, j)
    cs = fus.evaluate(x)
    ex = dict(zip(zip(cs.station, cs.kind), cs.exponent))
    assert all(v == pytest.approx(1.0) for (s, k), v in ex.items() if k == "strength")
    # R_c ∝ t^-2…t^-3, R_s² ∝ t^-4…t^-6: the local exponent lies in [1/6, 1/2]
    assert all(1 / 6 - 1e-9 <= v <= 0.5 + 1e-9 for (s, k), v in ex.items()
               if k == "skin_buckling")


def test_sqp_on_the_fuselage_block_reaches_the_exact_fully_stressed_thicknesses():
    """Each station has one variable and fixed loads: the minimum mass is where the
    largest ratio is 1 (or the bound), which fully_stressed solves exactly."""
    a = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    P = np.column_stack([2.0 * np.cos(a), 2.05 * np.sin(a)])
    rng = np.random.default_rng(3)
    sts = [_station(P, rng.normal(size=(4, 6)) * [1e5, 1e5, 3e5, 5e5, 8e6, 3e6], index=i,
                    name=f"fuselage/{i}") for i in range(3)]
    fus = FuselageStations(sts, 3, FuselageParameters())
    lo, hi = np.full(3, 1e-3), np.full(3, 0.05)
    t_ex = fus.fully_stressed(np.full(3, 0.004), lo, hi)
    prob = BoxSizingProblem([], np.array([30.0, 31.0, 32.0]), blocks=[fus])

    def evaluate(x):
        cs = prob.evaluate(x)
        return cs.g, cs.G

    r = sqp(prob.c, evaluate, np.full(3, 0.004), lo, hi, SQPOptions(max_iterations=40))
    assert r.converged
    assert np.allclose(r.x, t_ex, rtol=1e-6)


# ---------------------------------------------------------------------------- options
@pytest.mark.parametrize("key, value", [("fuselage_frame_pitch", 0.0),
                                        ("fuselage_stringer_pitch", -0.2),
                                        ("fuselage_pressure", -1.0),
                                        ("fuselage_pressure_factor", 0.9),
                                        ("fuselage_stringer_ratio", -0.1),
                                        ("fuselage_curvature_shear", float("nan")),
                                        ("fuselage_pressurised", (0.8, 0.2)),
                                        ("fuselage_pressurised", (0.1,))])
def test_bad_fuselage_options_raise_input_errors_naming_the_key(key, value):
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer, SqpOsqpSizer
    for sizer in (FullyStressedSizer, SqpOsqpSizer):
        with pytest.raises(InputError) as err:
            sizer.Options(**{key: value})
        assert key in str(err.value)


def test_bad_fuselage_parameters_and_thickness_raise_input_errors():
    with pytest.raises(InputError, match="kinds"):
        FuselageParameters(kinds=("panel_buckling",))
    fus = FuselageStations([_station(ellipse_points(2, 2, n=24), [0, 0, 0, 0, 1e6, 0])], 1)
    with pytest.raises(InputError, match="thickness"):
        fus.evaluate([0.0])
    with pytest.raises(InputError, match="index"):
        FuselageStations([_station(ellipse_points(2, 2, n=24), [0] * 6, index=3)], 2)


def test_fuselage_options_validate_through_the_run_config():
    """In a run config (the D150 CI profile) a bad value fails with the key and its line
    (ConfigError is an InputError); ``fuselage: false`` switches the fuselage off."""
    from pathlib import Path

    from loadsfw import config as configmod
    cfgs = Path(__file__).resolve().parents[1] / "configs"
    text = (cfgs / "d150_ci.yaml").read_text()
    assert "sizing: fully-stressed" in text

    def with_options(opts):
        return text.replace("sizing: fully-stressed",
                            f"sizing:\n  method: fully-stressed\n  options: {opts}")
    with pytest.raises(InputError, match=r"line \d+: sizing.options.fuselage_frame_pitch"):
        configmod.loads(with_options("{fuselage_frame_pitch: -0.5}"), base_dir=cfgs)
    with pytest.raises(InputError, match="fuselage_pressurised"):
        configmod.loads(with_options("{fuselage_pressurised: [0.9, 0.1]}"), base_dir=cfgs)
    cfg = configmod.loads(with_options("{fuselage: false}"), base_dir=cfgs)
    assert cfg.sizing.options.fuselage is False


# ---------------------------------------------------------------------------- D150
@pytest.fixture(scope="module")
def d150():
    from loadsfw.plugins.beam.model import BoxBeamModel
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    from test_sizing_d150 import d150_task
    task = d150_task(BoxBeamModel())
    on = FullyStressedSizer(FullyStressedSizer.Options(inner_iterations=10)).size(task)
    off = FullyStressedSizer(FullyStressedSizer.Options(inner_iterations=10,
                                                        fuselage=False)).size(task)
    return task.structure, task.aircraft, task.sizing, task.fe, task, on, off


def test_d150_fuselage_shell_is_resized_within_its_bounds(d150):
    """Synthetic 2.5 g / −1 g loads of tests/test_sizing_d150.py (no tail, landing or
    ground loads): 24 fuselage stations, thicknesses move off the initial 4 mm and stay
    in the model's bounds (1–50 mm); curved-panel buckling of the compressed crown/keel
    is active along the cabin, the nose and tail-end sections (no station) keep 4 mm."""
    model, ac, s, fe, task, on, off = d150
    fus = np.array([n.startswith("fuselage/") for n in s.names])
    v = on.sizing.values
    assert on.info["n_fuselage_stations"] == 24
    assert not np.allclose(v[fus], s.values[fus])
    assert np.all(v[fus] >= s.lower[fus]) and np.all(v[fus] <= s.upper[fus])
    assert v[fus][0] == s.values[fus][0] and v[fus][-1] == s.values[fus][-1]
    cons = [c for c in on.constraints if c.name.split("/")[1] == "fuselage"]
    assert len(cons) == 48
    active = [c for c in cons if c.active]
    assert any(c.kind == "skin_buckling" for c in active)
    assert max(c.value for c in cons) < 1.0 + 1e-9          # exact per station: no overshoot
    cases = set(task.critical.case_names)
    assert {c.case for c in cons} <= cases | {None}          # None: the pressure alone
    # the fuselage does not change the boxes (fixed loads, separate variables)
    assert np.array_equal(v[~fus], off.sizing.values[~fus])
    assert np.array_equal(off.sizing.values[fus], s.values[fus])


def test_d150_fuselage_mass_is_linear_in_t_and_plausible_for_the_a320_class(d150):
    """The sizer's fuselage mass c·x + m₀ (element mass Jacobian × lengths) equals the
    rebuilt model's to 1e-9. Band 2–9 t: the A320's fuselage structure is roughly 8–9 t
    with floor, doors and frames; the model's mass is the equivalent shell × 1.5
    (fuselage_mass_factor), under synthetic loads without tail, landing or ground
    loads, so the shell alone is expected well below that; 1 mm everywhere would be
    1.6 t. Not tuned: the number is reported in docs/sizing.md."""
    model, ac, s, fe, task, on, off = d150
    fe_on = model.build(ac, on.sizing)
    m = fe_on.component_mass["fuselage"]
    assert on.info["mass_fuselage"] == pytest.approx(m, rel=1e-9)
    assert off.info["mass_fuselage"] == pytest.approx(fe.component_mass["fuselage"], rel=1e-9)
    assert 2000.0 < m < 9000.0, m
    assert m < fe.component_mass["fuselage"]                 # lighter than the initial 4 mm


def test_degenerate_section_raises_an_input_error_naming_the_station():
    P = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])    # a zero-length wall
    with pytest.raises(InputError, match="fuselage/000"):
        FuselageStations([_station(P, [0, 0, 0, 0, 1e5, 0])], 1)
