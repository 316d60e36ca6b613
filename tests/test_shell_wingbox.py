"""The shell-wingbox StructuralModel: cantilever box vs box-beam theory, stresses, D150."""
from pathlib import Path

import numpy as np
import pytest

from loadsfw.errors import InputError
from loadsfw.fe.solve import modal, static

from shell_box_support import E, G, build_box

L, B, H, TS, TW, A_STR = 10.0, 1.0, 0.4, 0.004, 0.0016, 1e-6


@pytest.fixture(scope="module")
def box():
    return build_box(ts=TS, tw=TW, K=11, span_elements=4, web_elements=4, area=A_STR)


def _section(mesh):
    n_beams = 2 * mesh.stringer_count.sum() + 2 * mesh.n_spars      # lines per cover × 2
    I = 2 * B * TS * (H / 2) ** 2 + 2 * TW * H ** 3 / 12 + n_beams * A_STR * (H / 2) ** 2
    J = 4 * (B * H) ** 2 / (2 * B / TS + 2 * H / TW)                 # Bredt
    return I, J


def test_cantilever_box_tip_deflection_and_twist_match_box_beam_theory(box):
    # thin-walled box theory: w = P L³/3EI + P L/(G·2 t_w h) (webs carry the shear),
    # θ = T L / GJ with Bredt's J; b/t_s = h/t_w (250 = 250): the section does not warp,
    # so the clamped root adds no warping restraint
    _, mesh, se = box
    I, J = _section(mesh)
    P = np.zeros((se.K_red.shape[0], 2))
    P[-6 + 2, 0] = 1.0e3                                   # tip F_z
    P[-6 + 4, 1] = 1.0e3                                   # tip torque about y (span)
    u = static(se.K_red, P, spc=np.arange(6))
    w = 1e3 * L ** 3 / (3 * E * I) + 1e3 * L / (G * 2 * TW * H)
    theta = 1e3 * L / (G * J)
    assert u[-6 + 2, 0] == pytest.approx(w, rel=0.02)      # -0.2 %
    assert u[-6 + 4, 1] == pytest.approx(theta, rel=0.03)   # +1.2 %


def test_skin_membrane_stress_matches_beam_bending_stress(box):
    _, mesh, se = box
    I, _ = _section(mesh)
    P = np.zeros(se.K_red.shape[0])
    P[-6 + 3] = 1.0e4                                      # tip moment about x: bending
    u = static(se.K_red, P, spc=np.arange(6))
    s = se.stresses(se.full_displacements(u))
    y = mesh.xyz[mesh.quads].mean(axis=1)
    mid = (np.abs(y[:, 1] - 5.0) < 0.6) & (mesh.quad_group == 0)        # upper skin
    # M_x > 0 about +x: with span along +y, the upper skin (z = +h/2) is stretched
    sigma = 1.0e4 * (H / 2) / I
    span_stress = np.abs(s["quad_membrane"][mid])
    assert np.max(span_stress, axis=1).mean() == pytest.approx(sigma, rel=0.03)
    y_b = mesh.xyz[mesh.beams].mean(axis=1)[:, 1]
    ax = s["beam_axial"][(mesh.beam_group == 5) & (np.abs(y_b - 5.0) < 0.6)]
    assert np.abs(ax).mean() == pytest.approx(sigma, rel=0.03)     # spar caps


def test_spider_root_connection_is_softer_than_the_clamp():
    _, _, rigid = build_box(K=6, span_elements=2, web_elements=2)
    _, _, spider = build_box(K=6, span_elements=2, web_elements=2, root_connection="spider")
    P = np.zeros(rigid.K_red.shape[0])
    P[-6 + 2] = 1e3
    w = [static(se.K_red, P, spc=np.arange(6))[-6 + 2] for se in (rigid, spider)]
    assert w[1] > w[0] > 0


# ---------------------------------------------------------------------------- D150
cpacs_reader = pytest.importorskip("loadsfw.plugins.cpacs.reader")
D150 = Path(__file__).resolve().parents[1] / "configs" / "d150" / "D150_v30.xml"


@pytest.fixture(scope="module")
def d150():
    from loadsfw.contracts.aircraft import DesignMasses
    ac = cpacs_reader.CpacsReader().read(D150)
    return ac.with_design_masses(DesignMasses(73500.0, 61000.0, 64500.0, 42600.0))


@pytest.fixture(scope="module")
def d150_built(d150):
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    model = ShellWingboxModel()
    sizing = model.initial_sizing(d150)
    return model, sizing, model.build(d150, sizing)


def test_shell_wingbox_is_registered_through_the_hooks():
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    from loadsfw.registry import Registry
    reg = Registry.load(["loadsfw.plugins.shell_wingbox.hooks"], entry_points=False)
    assert reg.get("structure", "shell-wingbox") is ShellWingboxModel


def test_d150_shell_model_shares_the_box_beam_lra_and_is_free_flying(d150, d150_built):
    from loadsfw.plugins.beam.model import BoxBeamModel
    model, sizing, fe = d150_built
    bb = BoxBeamModel()
    fb = bb.build(d150, bb.initial_sizing(d150))
    assert np.array_equal(fe.lra.node_ids, fb.lra.node_ids)
    assert np.allclose(fe.lra.xyz, fb.lra.xyz)
    md = modal(fe.K_aa, fe.M_aa, n_modes=8, check_rigid=(fe.lra.xyz, 6))
    assert md.n_rigid == 6 and md.frequencies[6] > 1.0
    # same initial sizing, other components identical; the wing (shells + meshed ribs vs
    # beam boxes + lumped ribs) within a few per cent
    for c in ("fuselage", "htp", "vtp"):
        assert fe.component_mass[c] == pytest.approx(fb.component_mass[c], rel=1e-12)
    assert fe.component_mass["wing"] == pytest.approx(fb.component_mass["wing"], rel=0.05)
    assert all(n.startswith("wing/") and "/r" in n
               for n in sizing.names if n.split("/")[0] == "wing")


def test_d150_wing_stresses_by_back_substitution_are_mirror_symmetric(d150, d150_built):
    model, _, fe = d150_built
    from loadsfw.fe.guyan import inertia_relief
    # symmetric 1 g-like vertical loads on both wings' LRA nodes, inertia relieved
    wing = np.array([c == "wing" for c in fe.lra.component])
    P = np.zeros(fe.n_a)
    P[6 * np.nonzero(wing)[0] + 2] = 1e4
    u, _ = inertia_relief(fe.K_aa, fe.M_aa, P, fe.lra.xyz)
    sr = model.wing_stresses(d150, fe, u, side="r")
    sl = model.wing_stresses(d150, fe, u, side="l")
    vm = sr["quad_von_mises"]
    assert np.all(np.isfinite(vm)) and vm.max() > 1e6
    assert np.allclose(sl["quad_von_mises"], vm, rtol=1e-5, atol=1e-6 * vm.max())


def test_d150_sizing_state_mismatch_is_an_input_error(d150, d150_built):
    model, sizing, _ = d150_built
    from loadsfw.contracts.structure import SizingState
    bad = SizingState(sizing.names[:-1], sizing.values[:-1], sizing.lower[:-1],
                      sizing.upper[:-1], sizing.components[:-1], sizing.regions[:-1],
                      sizing.units[:-1])
    with pytest.raises(InputError, match="does not match the shell-wingbox model"):
        model.build(d150, bad)


# ---------------------------------------------------------------------------- retained set
def _box_retained(retained, rib_t):
    import scipy.sparse as sp
    from loadsfw.plugins.shell_wingbox.mesh import wing_mesh
    from loadsfw.plugins.shell_wingbox.superelement import GroupMaterials, build_side
    from shell_box_support import rect_surface
    ts, tw, area = 0.012, 0.008, 1e-6
    surf = rect_surface(ts=ts, tw=tw, K=41, area=area, pitch=0.25)
    m = wing_mesh(surf, span_elements=1, web_elements=2)
    tq = np.where(m.quad_group < 2, ts, np.where(m.quad_group == 2, tw, rib_t))
    se = build_side(m, surf.nodes, tq, np.full(len(m.beams), area),
                    GroupMaterials.from_box(surf.boxes[0].materials), keep_full=True,
                    retained=retained)
    f_full = modal(se.K_nn, se.M_nn, n_modes=10, spc=se.a_n[:6]).frequencies
    f_red = modal(sp.csr_array(se.K_red), sp.csr_array(se.M_red), n_modes=10,
                  spc=np.arange(6)).frequencies
    return se, f_full, f_red


@pytest.mark.slow
def test_retained_rib_nodes_bring_the_thin_rib_box_frequencies_within_two_percent():
    # the 40-bay box of tests/test_guyan.py with 3 mm ribs: mode 7 of the full model
    # (115.4 Hz) is the out-of-plane plate mode of the outboard ribs; the LRA a-set gives
    # +3.40 %, adding the spar-cap corners +3.16 % (the corners do not move in it); the
    # rib-web nodes inside each section (lra+ribs, 966 DoF) give ≤ 0.02 % for all ten
    for retained, worst in (("lra+caps", 0.02), ("lra+ribs", None)):
        se, f_full, f_red = _box_retained(retained, 0.003)
        assert np.all(f_red >= f_full * (1 - 1e-9))          # Guyan: an upper bound
        err = np.max(f_red / f_full - 1)
        if worst is None:
            assert err < 0.02 and se.K_red.shape[0] == 966
        else:
            assert err > worst                  # what the corners alone cannot represent
            assert se.n_retained == 40 * 4      # 4 corners per rib, root clamped


@pytest.fixture(scope="module")
def d150_retained(d150):
    # caps retained (the spiders then use the section perimeter): compare with the LRA-only
    # model on the same perimeter spiders
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    out = {}
    for retained, points in (("lra", "perimeter"), ("lra+caps", "corners")):
        model = ShellWingboxModel(ShellWingboxModel.Options(retained=retained,
                                                            spider_points=points))
        out[retained] = (model, model.build(d150, model.initial_sizing(d150)))
    return out


@pytest.mark.slow
def test_d150_retained_caps_are_lra_children_of_their_stations(d150, d150_retained):
    # the extra a-set nodes are appended (every existing LRA index kept), children of
    # their station node, component wing_retained: the wing's automatic stations are
    # unchanged; the Guyan statics at the LRA do not depend on the a-set (6e-9 measured)
    from loadsfw.plugins.recovery.stations import tree_stations
    (_, f0), (model, f1) = d150_retained["lra"], d150_retained["lra+caps"]
    n0 = f0.lra.n_nodes
    assert np.array_equal(f1.lra.node_ids[:n0], f0.lra.node_ids)
    assert np.array_equal(f1.lra.parent[:n0], f0.lra.parent)
    se = model.superelements[("wing", "r")]
    K = len(se.mesh.spiders)
    assert f1.lra.n_nodes == n0 + 2 * 4 * (K - 1)               # 4 corners, both sides
    extra = np.arange(n0, f1.lra.n_nodes)
    assert set(f1.lra.component[i] for i in extra) == {"wing_retained"}
    par = f1.lra.parent[extra]
    assert all(f1.lra.component[p] == "wing" for p in par)
    d = np.linalg.norm(f1.lra.xyz[extra] - f1.lra.xyz[par], axis=1)
    assert d.max() < 3.0                                         # within the rib section
    assert ([s.name for s in tree_stations(f1.lra, ("wing",))]
            == [s.name for s in tree_stations(f0.lra, ("wing",))])
    assert f1.structural_mass == pytest.approx(f0.structural_mass, rel=1e-12)
    md = modal(f1.K_aa, f1.M_aa, n_modes=8, check_rigid=(f1.lra.xyz, 6))
    assert md.n_rigid == 6
    root = int(np.nonzero(f0.lra.parent < 0)[0][0])
    P0 = np.random.default_rng(0).standard_normal(f0.n_a) * 1e3
    P1 = np.zeros(f1.n_a)
    P1[:f0.n_a] = P0
    u0 = static(f0.K_aa, P0, spc=6 * root + np.arange(6))
    u1 = static(f1.K_aa, P1, spc=6 * root + np.arange(6))
    assert np.abs(u1[:f0.n_a] - u0).max() < 1e-7 * np.abs(u0).max()


@pytest.mark.slow
def test_d150_retained_caps_wing_stresses_equal_the_lra_model(d150, d150_retained):
    # vertical loads on the wing station nodes, fuselage root clamped: the back-substituted
    # element stresses do not depend on the a-set (Guyan statics are exact; 1e-7 of the
    # peak), and both sides are mirror images
    res = {}
    for key, (model, fe) in d150_retained.items():
        wing = np.array([c == "wing" for c in fe.lra.component])
        P = np.zeros(fe.n_a)
        P[6 * np.nonzero(wing)[0] + 2] = 1e4
        root = int(np.nonzero(fe.lra.parent < 0)[0][0])
        u = static(fe.K_aa, P, spc=6 * root + np.arange(6))
        res[key] = [model.wing_stresses(d150, fe, u, side=s)["quad_von_mises"]
                    for s in ("r", "l")]
    for a, b in zip(res["lra"], res["lra+caps"]):
        assert np.allclose(a, b, rtol=0, atol=1e-7 * a.max())
    assert np.allclose(res["lra+caps"][0], res["lra+caps"][1], rtol=1e-5,
                       atol=1e-6 * res["lra+caps"][0].max())


def test_check_quads_refuses_a_bow_tie_and_passes_a_square():
    from loadsfw.plugins.shell_wingbox.mesh import MeshError, check_quads
    xyz = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [1, -1, 0]], float)
    ok = np.array([[0, 1, 2, 3]])
    check_quads(xyz, ok, np.array([0]), np.array([0]))
    bow = np.array([[0, 1, 3, 2]])                   # crossed edges
    with pytest.raises(MeshError, match="t_upper bay/station 7"):
        check_quads(xyz, bow, np.array([0]), np.array([7]))
    dart = xyz.copy()
    dart[2] = [0.2, 0.2, 0.0]                         # a re-entrant corner (arrowhead)
    with pytest.raises(MeshError, match="t_lower bay/station 2"):
        check_quads(dart, ok, np.array([1]), np.array([2]))


def test_d150_rib_sections_lie_on_the_cpacs_spar_points_and_the_mesh_is_valid():
    # stations at the CPACS ribs: the rib sections are the iso-eta lines through the true
    # spar points (sections perpendicular to the axis would cross where the unswept centre
    # box meets the swept wing and fold the lower skin of bay 4: refused by check_quads)
    import dataclasses
    from loadsfw.plugins.beam.geometry import spars_at
    from loadsfw.plugins.shell_wingbox.mesh import MeshError, wing_mesh
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    from test_sizing_d150 import D150, cpacs_reader
    ac = cpacs_reader.CpacsReader().read(D150)
    model = ShellWingboxModel(ShellWingboxModel.Options(stations="ribs",
                                                        stations_per_surface=30))
    surf = model.beam.geometry(ac).surfaces[0]
    m = wing_mesh(surf, 2, 2, 1)
    cs = ac.wings[0].component_segments[0]
    worst = 0.0
    for k, e in enumerate(surf.eta):
        xs, _ = spars_at(cs, float(e), model.options.default_spar_xsi)
        true = cs.point(np.full(len(xs), float(e)), xs)               # (n_spars, 3)
        nodes = m.xyz[m.spar_nodes[k][:, 0]]                         # lower-cap nodes
        off = nodes - true[m.spar_index]
        # the mesh point is the spar point moved along the section normal only
        worst = max(worst, float(np.abs(np.cross(off, surf.e_normal[k])).max()))
    assert worst < 1e-9
    with pytest.raises(MeshError, match="bay/station 4"):
        wing_mesh(dataclasses.replace(surf, e_iso=None), 2, 2, 1)
