"""Sizing on the full shell wingbox model (plugins/shell_wingbox/sizing.py): constraint
values against the direct stress recovery (skin von Mises, Farrar panel load intensity),
Farrar's formula against a hand calculation, analytic gradients against finite
differences (every kind, the rib rows), and a fully-stressed pass through the sizers'
dispatch (rib web thicknesses sized within their bounds, the mass linear in the
variables as the rebuilt FE model's), on the D150 with the synthetic 2.5 g / -1 g cases
of tests/test_sizing_d150.py."""

import numpy as np
import pytest

from loadsfw.contracts import SizingInput
from loadsfw.fe.solve import static
from test_sizing_d150 import d150_task, synthetic_critical_loads


@pytest.fixture(scope="module")
def task():
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    return d150_task(ShellWingboxModel())


@pytest.fixture(scope="module")
def problem(task):
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    o = FullyStressedSizer.Options()
    return (o,) + tuple(task.structure.sizing_problem(task, o))


def _tip_loads(task, o, se, name):
    """(P (6K, rows), i_c): the ultimate cut loads of station ``name`` about its LRA node
    i_c, moved to the tip node of the reduced side (the problem's load path, rebuilt)."""
    st = next(s for s in task.stations if s.name == name)
    lra = task.fe.lra
    pos = {int(n): i for i, n in enumerate(lra.node_ids)}
    idx = {pos[int(n)] for n in st.node_ids}
    c = next(i for i in idx if int(lra.parent[i]) not in idx)
    col = task.critical.station_names.index(name)
    L = o.ultimate_factor * task.critical.values[:, col, :]
    F, M = L[:, :3] @ st.axes, L[:, 3:] @ st.axes
    M = M - np.cross(lra.xyz[c] - st.origin, F)
    K = len(se.lra_xyz)
    i_c = int(np.argmin(np.linalg.norm(se.lra_xyz - lra.xyz[c], axis=1)))
    M = M - np.cross(se.lra_xyz[-1] - se.lra_xyz[i_c], F)
    P = np.zeros((6 * K, len(L)))
    P[-6:-3], P[-3:] = F.T, M.T
    return P, i_c


def test_constraint_values_equal_the_direct_stress_recovery(task, problem):
    # independent path: the station's ultimate cut loads moved to the tip node, the
    # reduced side solved, Guyan back-substitution, WingSuperelement.stresses
    o, prob, _, _ = problem
    model, ac = task.structure, task.aircraft
    cs = prob.evaluate(task.sizing.values)
    name = "wing/0.010"
    k = next(i for i, n in enumerate(cs.names) if n == f"strength/{name}/upper_skin/b0")
    se = model.side_superelement(ac, task.sizing)
    P, i_c = _tip_loads(task, o, se, name)
    L = P.T
    u = static(se.K_red, P, spc=np.arange(6))
    m = se.mesh
    sel = (m.quad_bay == i_c - 1) & (m.quad_group == 0)
    from loadsfw.plugins.sizing.boxbeam import _allowables
    wing = task.structure.layout(ac)[0].surfaces[0]
    allow = _allowables(ac, wing.boxes[0].materials.skin_upper, o)
    worst = 0.0
    for r in range(len(L)):
        s = se.stresses(se.full_displacements(u[:, r]))
        for fib in ("quad_top", "quad_bottom"):
            sig = s[fib][sel]
            vm = np.sqrt(sig[:, 0] ** 2 - sig[:, 0] * sig[:, 1] + sig[:, 1] ** 2
                         + 3 * sig[:, 2] ** 2)
            F_ = np.where(sig[:, 0] + sig[:, 1] >= 0, allow.tension, allow.compression)
            worst = max(worst, float(np.max(vm / F_)))
    assert cs.g[k] == pytest.approx(worst, rel=1e-8)


def _fd_check(prob, x, cs, picks, rel):
    """Central differences (h = 1e-6 x) of the constraints ``picks`` against the rows of
    cs.G; the number of (constraint, variable) pairs checked."""
    checked = 0
    for k in picks:
        row = cs.G[[k]].toarray().ravel()
        for v in np.nonzero(row)[0]:
            h = 1e-6 * x[v]
            xp, xm = x.copy(), x.copy()
            xp[v] += h
            xm[v] -= h
            fd = (prob.evaluate(xp).g[k] - prob.evaluate(xm).g[k]) / (2 * h)
            assert row[v] == pytest.approx(fd, rel=rel, abs=1e-9 * abs(row).max()), \
                (cs.kind[k], cs.station[k], cs.part[k], v)
            checked += 1
    return checked


def test_analytic_gradients_match_central_differences(task, problem):
    _, prob, _, _ = problem
    x = np.asarray(task.sizing.values, float)
    cs = prob.evaluate(x)
    rng = np.random.default_rng(0)
    picks = np.unique(np.concatenate([np.argsort(cs.g)[-6:], rng.choice(len(cs.g), 10)]))
    assert _fd_check(prob, x, cs, picks, 1e-5) >= 16
    assert set(cs.kind) == {"strength", "skin_buckling", "panel_buckling", "web_buckling"}


def test_farrar_and_rib_gradients_match_central_differences_to_1e_6(task, problem):
    _, prob, _, _ = problem
    x = np.asarray(task.sizing.values, float)
    cs = prob.evaluate(x)
    kind, part = np.array(cs.kind), np.array(cs.part)
    rib = np.char.startswith(part.astype(str), "rib/")
    picks = []
    for m in (kind == "panel_buckling", rib & (kind == "strength"),
              rib & (kind == "web_buckling")):
        i = np.nonzero(m & (cs.g > 1e-3))[0]
        assert len(i) >= 3
        picks += list(i[np.argsort(cs.g[i])[-3:]]) + list(i[:2])
    # a panel row depends on its skin and its stringer variable, a rib row on its rib
    assert _fd_check(prob, x, cs, np.unique(picks), 1e-6) >= 20
    names = task.sizing.names
    for k in np.nonzero(rib)[0]:
        (v,) = cs.G[[k]].indices
        assert names[v] == f"wing/{cs.part[k]}" and cs.owner[k] == v


def test_farrar_ratio_against_a_hand_calculation():
    from loadsfw.plugins.shell_wingbox.ratios import farrar_ratio
    # N = 1 MN/m, rib pitch 0.6 m, E = 72 GPa, F = 0.81, t̄ = 10 mm:
    # σ_f = 0.81 √(1e6 · 72e9 / 0.6) = 0.81 · 3.4641e8 = 2.80592e8 Pa, σ̄ = 1e8 Pa
    g, dg = farrar_ratio(1.0e6, 72.0e9, 0.6, 0.010, 0.81)
    assert g == pytest.approx(1.0e8 / 2.80592e8, rel=1e-5)
    assert dg == pytest.approx(-g / 0.010, rel=1e-12)
    assert farrar_ratio(-5.0e5, 72.0e9, 0.6, 0.010, 0.81)[0] == 0.0     # tension


def test_farrar_panel_ratio_equals_the_direct_recovery_of_one_panel(task, problem):
    # independent path as above, then one panel (upper cover, cell 0, bay i_c − 1): its
    # load intensity from the recovered skin membrane and stringer stresses, Farrar's
    # formula by hand
    o, prob, _, _ = problem
    model, ac = task.structure, task.aircraft
    cs = prob.evaluate(task.sizing.values)
    name = "wing/0.012"
    k = cs.names.index(f"panel_buckling/{name}/upper_skin/b0")
    se = model.side_superelement(ac, task.sizing)
    L_, i_c = _tip_loads(task, o, se, name)
    u = static(se.K_red, L_, spc=np.arange(6))
    m = se.mesh
    quads = np.nonzero((m.quad_bay == i_c - 1) & (m.quad_group == 0) & (m.quad_part == 0))[0]
    beams = np.nonzero((m.beam_bay == i_c - 1) & (m.beam_group == 3) & (m.beam_part == 0))[0]
    xq = m.xyz[m.quads[quads]]
    area = 0.5 * np.linalg.norm(np.cross(xq[:, 2] - xq[:, 0], xq[:, 3] - xq[:, 1]), axis=1)
    lb = np.linalg.norm(m.xyz[m.beams[beams, 1]] - m.xyz[m.beams[beams, 0]], axis=1)
    x = np.asarray(task.sizing.values, float)
    sh = model.layout(ac)[2][0]
    t, A = x[sh.quad_var[quads[0]]], x[sh.beam_var[beams[0]]]
    b = np.linalg.norm(xq[:, 3] - xq[:, 0], axis=1).mean()             # stringer pitch
    Lrib = np.linalg.norm(xq[:, 1] - xq[:, 0], axis=1).mean() * model.options.span_elements
    E = sh.materials.E[0]
    worst = 0.0
    for r in range(L_.shape[1]):
        s = se.stresses(se.full_displacements(u[:, r]))
        N = (np.sum(s["quad_membrane"][quads, 0] * t * area)
             + np.sum(s["beam_axial"][beams] * A * lb)) / area.sum()
        worst = max(worst, np.sqrt(max(-N, 0.0) * Lrib / E) / (0.81 * (t + A / b)))
    assert worst > 0.05
    assert cs.g[k] == pytest.approx(worst, rel=1e-8)


def test_fully_stressed_sizer_sizes_the_shell_regions(task):
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    res = FullyStressedSizer(FullyStressedSizer.Options(inner_iterations=10)).size(task)
    s = task.sizing
    v = res.sizing.values
    shell = np.array(["/r" in n and n.startswith("wing/") for n in s.names])
    fus = np.array([n.startswith("fuselage/") for n in s.names])
    assert not np.allclose(v[shell], s.values[shell])
    # the shell wing and (the box-beam sizer's fuselage block) the fuselage are sized;
    # of the other surfaces (no loads here) only the stringers move, raised to the
    # stiffening ratio of their skins (stringer_skin_ratio, default 0.5)
    other = ~shell & ~fus
    strg = np.array(["_stringers/" in n for n in s.names])
    assert np.array_equal(v[other & ~strg], s.values[other & ~strg])
    from loadsfw.sizing.proportions import pairs_by_name
    i_str, i_skin, b = pairs_by_name(s.names, task.structure.stringer_pitches(task.aircraft))
    o = other[i_str]
    assert o.sum() > 10
    np.testing.assert_allclose(v[i_str][o], np.maximum(s.values[i_str][o],
                                                       0.5 * b[o] * v[i_skin][o]), rtol=1e-12)
    assert np.sum(~np.isclose(v[fus], s.values[fus])) >= fus.sum() - 3
    assert np.all((v[fus] >= s.lower[fus]) & (v[fus] <= s.upper[fus]))
    assert res.info["n_fuselage_stations"] > 10
    assert res.info["max_ratio"] < 1.03
    # wing (both sides, ribs sized): the band of tests/test_sizing_d150
    assert 1500.0 < res.info["mass_wing"] < 6000.0
    # rib web thicknesses: one per station rib, sized within their bounds; the root rib
    # owns no constraint and keeps its value
    rib = np.array([n.startswith("wing/rib/s") for n in s.names])
    assert rib.sum() == len(task.structure.layout(task.aircraft)[0].surfaces[0].eta)
    assert np.all((v[rib] >= s.lower[rib]) & (v[rib] <= s.upper[rib]))
    moved = ~np.isclose(v[rib], s.values[rib], rtol=1e-6)
    assert moved.sum() >= rib.sum() - 2 and not moved[0]
    assert np.any(v[rib] > s.values[rib]) and np.any(v[rib] == s.lower[rib])
    ribs = {c.name.split("/", 2)[2]: c.value for c in res.constraints
            if "/rib/s" in c.name}
    assert max(ribs.values()) < 1.1


def test_sized_mass_is_the_rebuilt_models_mass(task, problem):
    # the sizing problem's component mass, linear in x (ribs included), equals the shell
    # model's mass rebuilt at a resized x (shell elements' ρ t A, beams' ρ A L)
    _, prob, _, comp = problem
    s = task.sizing
    x = np.asarray(s.values, float).copy()
    rng = np.random.default_rng(1)
    wing = np.array([n.startswith(("wing/", "fuselage/")) for n in s.names])
    x[wing] = np.clip(x[wing] * rng.uniform(0.7, 1.6, wing.sum()), s.lower[wing],
                      s.upper[wing])
    fe = task.structure.build(task.aircraft, s.with_values(x))
    c, m0 = comp["wing"]
    assert np.all(c[[n.startswith("wing/rib/") for n in s.names]] > 0)
    for name in ("wing", "fuselage", "htp"):
        c, m0 = comp[name]
        assert c @ x + m0 == pytest.approx(fe.component_mass[name], rel=1e-9)
    assert prob.mass(x) == pytest.approx(fe.structural_mass, rel=1e-9)


def test_fuselage_rows_are_the_box_beam_sizers_block(task, problem):
    # the same fuselage block (loadsfw/sizing/fuselage.py) as the box-beam sizer builds
    # for the box-beam model with the same fuselage variables, stations and loads
    import dataclasses

    from loadsfw.plugins.beam.model import BoxBeamModel
    from loadsfw.plugins.sizing.boxbeam import box_beam_problem
    o, prob, free, _ = problem
    bb = BoxBeamModel(task.structure.beam.options)
    s_bb = bb.initial_sizing(task.aircraft)
    t_bb = dataclasses.replace(task, structure=bb, sizing=s_bb)
    ref = box_beam_problem(t_bb, o)[0].blocks[0].evaluate(s_bb.values)
    cs = prob.blocks[0].evaluate(task.sizing.values)
    assert cs.names == ref.names and len(cs.names) > 10
    assert np.allclose(cs.g, ref.g, rtol=1e-12, atol=0)
    names, names_bb = task.sizing.names, s_bb.names
    for k in range(len(cs.g)):
        (v,) = cs.G[[k]].indices
        (w,) = ref.G[[k]].indices
        assert names[v] == names_bb[w] and names[v].startswith("fuselage/") and free[v]
        assert cs.G[[k]].data[0] == pytest.approx(ref.G[[k]].data[0], rel=1e-12)


@pytest.mark.slow
def test_sqp_sizer_agrees_with_the_fully_stressed_design(task):
    # a rib owns its constraints alone (held resultants): at the SQP optimum each rib is
    # fully stressed (its largest ratio 1) or at minimum gauge; the wing mass of the SQP
    # and of 30 fully-stressed passes (another method) agree
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer, SqpOsqpSizer
    r = SqpOsqpSizer(SqpOsqpSizer.Options(max_iterations=20)).size(task)
    # the SQP holds one analysis: compare with the fully-stressed passes on the same one
    f = FullyStressedSizer(FullyStressedSizer.Options(inner_iterations=30,
                                                      reanalyses=0)).size(task)
    assert r.info["max_ratio"] < 1.0 + 1e-3 and f.info["max_ratio"] < 1.01
    assert r.info["mass_wing"] == pytest.approx(f.info["mass_wing"], rel=0.01)
    s = task.sizing
    v = r.sizing.values
    worst = {}
    for c in r.constraints:
        if "/rib/s" in c.name:
            key = "wing/" + c.name.split("/wing/")[1].split("/", 1)[1]
            worst[key] = max(worst.get(key, 0.0), c.value)
    assert len(worst) >= 15
    for name, g in worst.items():
        i = s.names.index(name)
        assert g == pytest.approx(1.0, abs=1e-3) or (v[i] == s.lower[i] and g < 1.0), name


@pytest.mark.slow
def test_sizing_with_retained_nodes_equals_the_lra_model_and_with_pylons_builds(task):
    # the extra a-set nodes (spar caps retained) are no load path for the cut loads entering
    # at the tip node: the sizing problem, built on the larger reduced side, gives the
    # constraint values of the LRA-only model with the same perimeter spiders under the
    # same cut loads; with pylons (an engine station added at the engine's eta, so other
    # bays) the problem builds on the side with the pylon and engine nodes
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel, ShellWingboxOptions
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    o = FullyStressedSizer.Options()
    ac = task.aircraft
    values, cut = [], None
    for opts in ({"spider_points": "perimeter"}, {"retained": "lra+caps"},
                 {"pylons": "beam", "pylon_engines": ((13.2, 5.75, -2.5),)}):
        model = ShellWingboxModel(ShellWingboxOptions(**opts))
        s = model.initial_sizing(ac)
        fe = model.build(ac, s)
        stations, c = synthetic_critical_loads(ac, fe)
        cut = c if cut is None or "pylons" in opts else cut
        t = SizingInput(ac, model, fe, s, tuple(stations), cut, 0)
        cs = model.sizing_problem(t, o)[0].evaluate(s.values)
        values.append(dict(zip(cs.names, cs.g)))
    a, b, p = values
    assert len(a) > 100 and set(a) == set(b)
    ga = np.array([a[n] for n in a])
    gb = np.array([b[n] for n in a])
    assert np.max(np.abs(ga - gb)) < 1e-6 * np.max(np.abs(ga))
    assert len(p) >= len(a) and np.all(np.isfinite(list(p.values())))
