"""Engine pylons (option ``pylons: beam``, plugins/beam/pylons.py): the engine on its
pylon against the cantilever closed form, the D150 box-beam with pylons (engine modes,
statics independent of the pylon stiffness, the engine mass on the engine node), and the
shell-wingbox pylon–wing connection."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from loadsfw.errors import InputError
from loadsfw.fe import beam_matrices, modal
from loadsfw.fe.assembly import element_dofs
from loadsfw.fe.assembly import lumped_mass_matrix as fe_lumped
from loadsfw.fe.solve import static
from loadsfw.plugins.beam.model import BoxBeamModel, pylon_stiffness
from loadsfw.plugins.beam.pylons import pylon_sections

cpacs_reader = pytest.importorskip("loadsfw.plugins.cpacs.reader")
D150 = Path(__file__).resolve().parents[1] / "configs" / "d150" / "D150_v30.xml"
ENGINE = (13.2, 5.75, -2.5)          # the demo configs' engine position (mirrored)
M_ENGINE = 3600.0


@pytest.fixture(scope="module")
def d150():
    from loadsfw.contracts.aircraft import DesignMasses
    ac = cpacs_reader.CpacsReader().read(D150)
    return ac.with_design_masses(DesignMasses(73500.0, 61000.0, 64500.0, 42600.0))


@pytest.fixture(scope="module")
def d150e(d150):
    """The D150 with the demo configs' engine as a CPACS engine (the file has none)."""
    from loadsfw.contracts.aircraft import Engine
    eng = Engine("engine", "engine", None, "D150_wing_1ID", np.array(ENGINE), np.zeros(3),
                 "x-z-plane")
    return dataclasses.replace(d150, engines=(eng,))


def _pylon_model(**kw):
    return BoxBeamModel(BoxBeamModel.Options(pylons="beam", pylon_engine_mass=M_ENGINE, **kw))


@pytest.fixture(scope="module")
def with_pylons(d150e):
    model = _pylon_model()
    fe = model.build(d150e, model.initial_sizing(d150e))
    return model, fe, model.geometry(d150e)


def _engine_a(fe, geo):
    pos = {int(i): k for k, i in enumerate(fe.lra.node_ids)}
    return np.array([pos[int(geo.ids_g[g])] for g in geo.pylons.engine])


def _pylon_axes(xa, xb):
    e1 = (xb - xa) / np.linalg.norm(xb - xa)
    v = np.array([0.0, 0.0, 1.0])
    e2 = v - (v @ e1) * e1
    e2 /= np.linalg.norm(e2)
    return e1, e2, np.cross(e1, e2)


def test_engine_on_a_cantilever_pylon_has_the_closed_form_frequencies(with_pylons):
    # one pylon of the D150 geometry (slanted in all three planes) clamped at its wing end,
    # the engine a point mass m at the free end: ω² = k/m with the cantilever tip
    # stiffness k = 3EI/L³ (vertical: EI_z, lateral: EI_y) and EA/L axially (1e-9)
    _, _, geo = with_pylons
    pyl = geo.pylons
    xe, xw = geo.xyz_g[pyl.engine[0]], geo.xyz_g[pyl.attach[0]]
    L = np.linalg.norm(xw - xe)
    o = BoxBeamModel.Options(pylons="beam", pylon_engine_mass=M_ENGINE)
    sec = pylon_sections([L], o)
    K, _ = beam_matrices(xe[None], xw[None], pyl.v[:1], sec, mass=False)
    K = K[0][:6, :6]                                  # wing end clamped
    M = np.diag([M_ENGINE] * 3 + [0.0] * 3)
    # condense the massless rotations: K_tt − K_tr K_rr⁻¹ K_rt
    Kc = K[:3, :3] - K[:3, 3:] @ np.linalg.solve(K[3:, 3:], K[3:, :3])
    w2, vec = np.linalg.eigh(np.linalg.solve(np.sqrt(M[:3, :3]), np.linalg.solve(
        np.sqrt(M[:3, :3]), Kc).T))
    f = np.sqrt(w2) / (2 * np.pi)
    f_p, f_y = o.pylon_frequencies
    expect = np.sort([f_p, f_y, o.pylon_axial_factor * max(f_p, f_y)])
    assert f == pytest.approx(expect, rel=1e-9)
    e1, e2, e3 = _pylon_axes(xe, xw)
    # the pitch mode moves the engine in the vertical plane of the pylon, the yaw mode
    # perpendicular to it
    by_f = {round(fi, 6): vec[:, i] for i, fi in enumerate(f)}
    assert abs(by_f[round(f_p, 6)] @ e2) == pytest.approx(1.0, abs=1e-9)
    assert abs(by_f[round(f_y, 6)] @ e3) == pytest.approx(1.0, abs=1e-9)
    # and the closed form by hand
    assert sec.EI_z[0] == pytest.approx(M_ENGINE * (2 * np.pi * f_p) ** 2 * L ** 3 / 3)


def test_d150_pylons_add_engine_nodes_on_the_lra_tree(d150, d150e, with_pylons):
    model, fe, geo = with_pylons
    base = BoxBeamModel()
    fe0 = base.build(d150e, base.initial_sizing(d150e))
    ia = _engine_a(fe, geo)
    assert fe.lra.n_nodes == fe0.lra.n_nodes + 2 and fe.info["n_pylons"] == 2
    assert np.allclose(fe.lra.xyz[ia], [ENGINE, np.multiply(ENGINE, [1, -1, 1])])
    assert all(fe.lra.component[i] == "pylon" for i in ia)
    # the parent of each engine node is the wing station at the engine's CS eta
    wing = next(s for s in geo.surfaces if s.component == "wing")
    eta = d150.main_wing.component_segments[0].eta_xsi(np.array(ENGINE))[0]
    k = int(np.argmin(np.abs(wing.eta - eta)))
    assert abs(wing.eta[k] - eta) < 1e-9
    par = fe.lra.parent[ia]
    assert np.allclose(np.abs(fe.lra.xyz[par]), np.abs(wing.nodes[k]), atol=1e-12)
    assert all(fe.lra.component[p] == "wing" for p in par)
    # massless pylons: the structural mass is the model's without them (same stations)
    assert fe.structural_mass == pytest.approx(fe0.structural_mass, rel=1e-12)
    modes = modal(fe.K_aa, fe.M_aa + fe_lumped(ia, np.full(2, M_ENGINE), fe.n_a),
                  n_modes=8, check_rigid=(fe.lra.xyz, 6))
    assert modes.n_rigid == 6
    # engines from the option where the file has none: the same model
    m2 = BoxBeamModel(dataclasses.replace(model.options, pylon_engines=(ENGINE,)))
    fe2 = m2.build(d150, m2.initial_sizing(d150))
    assert np.allclose(fe2.lra.xyz, fe.lra.xyz) and abs(fe2.K_aa - fe.K_aa).max() < 1e-6 * \
        abs(fe.K_aa).max()


def test_d150_engine_mass_of_the_mass_model_lands_on_the_engine_nodes(d150e, with_pylons):
    # the standard mass model lumps a point item onto the nearest LRA node with its rigid
    # offset: with pylons that is the engine node at zero offset
    from loadsfw.plugins.masses.model import StandardMassModel
    from loadsfw.plugins.masses.options import SecondaryItem, StandardMassOptions
    _, fe, geo = with_pylons
    item = SecondaryItem("engines with nacelles and pylons", "point", mass=2 * M_ENGINE,
                         position=ENGINE, mirror=True)
    mm = StandardMassModel(StandardMassOptions(secondary=(item,)))
    clouds = mm.secondary_clouds(d150e, fe, 30000.0)
    M = mm._matrix(fe, clouds)
    ia = _engine_a(fe, geo)
    d = (6 * ia[:, None] + np.arange(6)).ravel()
    M = sp.csr_array(M)
    on = M[d][:, d].toarray()
    assert np.abs(M).sum() == pytest.approx(np.abs(on).sum(), rel=1e-12)   # nothing else
    assert np.allclose(on, np.kron(np.eye(2), np.diag([M_ENGINE] * 3 + [0.0] * 3)),
                       atol=1e-9)


def _root_element_moment(model, ac, fe, P_a):
    """Internal force and moment at the outboard end B of the right wing's root element
    (fuselage node at the wing clamped): for the tree the resultant of the loads outboard
    of B about B."""
    geo = model.geometry(ac)
    root = int(np.nonzero(fe.lra.parent < 0)[0][0])
    u_a = static(fe.K_aa, P_a, spc=6 * root + np.arange(6))
    u_g = geo.T_ga @ u_a
    pos = {int(i): k for k, i in enumerate(geo.ids_g)}
    e = int(np.nonzero(geo.conn[:, 0] == pos[2000])[0][0])          # right wing root
    sec = model.element_sections(ac, model.initial_sizing(ac)).take([e])
    a, b = geo.conn[e]
    K, _ = beam_matrices(geo.xyz_g[[a]], geo.xyz_g[[b]], geo.v[[e]], sec, mass=False)
    dofs = element_dofs(geo.conn[[e]])[0]
    return (K[0] @ u_g[dofs])[6:], geo.xyz_g[b]


@pytest.mark.parametrize("freq", [(3.0, 2.5), (1.2, 0.9)])
def test_d150_root_bending_from_the_engine_weight_does_not_depend_on_the_pylon(d150e, freq):
    # 1 g weight of the engines: with pylons (two stiffnesses) and without (engine mass
    # lumped at the nearest wing node with its offset) the right-wing root element carries
    # the resultant of the engine weight about its outboard node (rel 1e-6)
    from loadsfw.plugins.masses.lumping import lumped_mass_matrix, nearest_nodes
    g = 9.80665
    pts = np.array([ENGINE, np.multiply(ENGINE, [1, -1, 1])])
    out = []
    for model in (_pylon_model(pylon_frequencies=freq), BoxBeamModel()):
        fe = model.build(d150e, model.initial_sizing(d150e))
        nodes = nearest_nodes(fe.lra.xyz, np.arange(fe.lra.n_nodes), pts)
        M = lumped_mass_matrix(fe.lra.xyz, nodes, pts, np.full(2, M_ENGINE))
        acc = np.tile([0.0, 0.0, -g, 0.0, 0.0, 0.0], fe.lra.n_nodes)
        f, xb = _root_element_moment(model, d150e, fe, M @ acc)
        out.append((f, xb))
    (f1, xb1), (f0, xb0) = out
    F = np.array([0.0, 0.0, -M_ENGINE * g])
    for f, xb in out:
        assert f[:3] == pytest.approx(F, abs=1e-6 * M_ENGINE * g)
        ref = np.cross(pts[0] - xb, F)
        assert np.linalg.norm(f[3:] - ref) < 1e-6 * np.linalg.norm(ref)
    assert np.linalg.norm(f1 - f0) < 1e-6 * np.linalg.norm(f0)


def test_d150_engine_modes_of_the_whole_aircraft(d150e, with_pylons):
    """Free-free D150 (structure + 3.6 t engines), pylons at 3.0 Hz pitch / 2.5 Hz yaw on a
    rigid wing: the symmetric yaw mode (pylon strain energy > 90 %) within 5 % of 2.5 Hz
    (measured −1.1 %; the antisymmetric one, 3.24 Hz, carries the recoil of the light
    structure-only aircraft, lateral and roll, a mass-case effect). Pitch:
    the installed static engine frequency (fuselage clamped) is the series combination of
    the rigid-wing pylon spring and the wing compliance at the attachment, measured
    without the pylon (1e-6): k⁻¹ = k_p⁻¹ + c_wing."""
    model, fe, geo = with_pylons
    ia = _engine_a(fe, geo)
    M = (fe.M_aa + fe_lumped(ia, np.full(2, M_ENGINE), fe.n_a)).tocsr()
    md = modal(fe.K_aa, M, n_modes=16)
    n_g = 6 * len(geo.xyz_g)
    Kp = geo.T_ga.T @ pylon_stiffness(geo, n_g) @ geo.T_ga
    xe, xw = geo.xyz_g[geo.pylons.engine[0]], geo.xyz_g[geo.pylons.attach[0]]
    e1, e2, e3 = _pylon_axes(xe, xw)
    yaw = []
    for i in range(md.n_rigid, md.phi.shape[1]):
        ph = md.phi[:, i]
        frac = (ph @ (Kp @ ph)) / (ph @ (fe.K_aa @ ph))
        ue, ul = ph[6 * ia[0]:6 * ia[0] + 3], ph[6 * ia[1]:6 * ia[1] + 3]
        symmetric = np.allclose(ul, ue * [1, -1, 1], atol=1e-6 * np.abs(ue).max())
        if frac > 0.9 and symmetric and abs(ue @ e3) > 0.8 * np.linalg.norm(ue):
            yaw.append(md.frequencies[i])
    assert yaw, "no engine yaw mode found"
    assert np.all(np.abs(np.array(yaw) / 2.5 - 1.0) < 0.05), yaw
    # static pitch: series springs through the attachment's rigid offset
    root = int(np.nonzero(fe.lra.parent < 0)[0][0])
    spc = 6 * root + np.arange(6)
    P = np.zeros(fe.n_a)
    P[6 * ia[0]:6 * ia[0] + 3] = e2
    c_inst = e2 @ static(fe.K_aa, P, spc=spc)[6 * ia[0]:6 * ia[0] + 3]
    base = BoxBeamModel(dataclasses.replace(model.options, pylons="none"))
    fe0 = base.build(d150e, base.initial_sizing(d150e))
    st = geo.pylons.station[0]
    pos0 = {int(i): k for k, i in enumerate(fe0.lra.node_ids)}
    j = pos0[int(geo.ids_g[st])]
    r = xe - geo.xyz_g[st]
    # unit force along e2 at the engine = force e2 and moment r × e2 at the station node
    P0 = np.zeros(fe0.n_a)
    P0[6 * j:6 * j + 3], P0[6 * j + 3:6 * j + 6] = e2, np.cross(r, e2)
    u0 = static(fe0.K_aa, P0, spc=6 * int(np.nonzero(fe0.lra.parent < 0)[0][0]) + np.arange(6))
    c_wing = P0[6 * j:6 * j + 6] @ u0[6 * j:6 * j + 6]
    k_p = M_ENGINE * (2 * np.pi * 3.0) ** 2
    assert c_inst == pytest.approx(1.0 / k_p + c_wing, rel=1e-6)


def test_pylons_need_an_outboard_wing_station(d150):
    model = BoxBeamModel(BoxBeamModel.Options(pylons="beam", pylon_engines=((1.0, 2.0),)))
    with pytest.raises(InputError, match="pylon_engines"):
        model.build(d150, model.initial_sizing(d150))


# ---------------------------------------------------------------------------- shell-wingbox
def _engine_modes(fe, ia, n_modes=14):
    """Frequencies of the modes whose kinetic energy is > 80 % in the engines, with
    their symmetry (mirror images move u_y oppositely) and direction of motion."""
    M = (fe.M_aa + fe_lumped(ia, np.full(len(ia), M_ENGINE), fe.n_a)).tocsr()
    md = modal(fe.K_aa, M, n_modes=n_modes, check_rigid=(fe.lra.xyz, 6))
    out = []
    for i in range(md.n_rigid, md.phi.shape[1]):
        ph = md.phi[:, i]
        ue, ul = ph[6 * ia[0]:6 * ia[0] + 3], ph[6 * ia[1]:6 * ia[1] + 3]
        frac = M_ENGINE * (ue @ ue + ul @ ul) / (ph @ (M @ ph))
        sym = np.allclose(ul, ue * [1, -1, 1], atol=1e-6 * np.abs(ue).max())
        if frac > 0.8:
            out.append((md.frequencies[i], sym, ue / np.linalg.norm(ue)))
    return out


@pytest.fixture(scope="module")
def shell_pylons(d150e):
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    out = {}
    for conn in ("rbe3", "rbe2"):
        model = ShellWingboxModel(ShellWingboxModel.Options(
            pylons="beam", pylon_engine_mass=M_ENGINE, pylon_connection=conn))
        out[conn] = (model, model.build(d150e, model.initial_sizing(d150e)))
    return out


@pytest.mark.slow
def test_d150_shell_wingbox_with_pylons_builds_and_reduces(d150e, with_pylons, shell_pylons):
    # same LRA as box-beam with pylons (engine nodes retained in the Guyan a-set), free
    # flying; the symmetric engine yaw mode within 5 % of the 2.5 Hz target (measured
    # 2.42 Hz rbe3/rbe2, box-beam 2.47 Hz); both attachments give the same engine modes
    # within 1 % (the fitting points are close); the superelement carries the engine
    # weight to the root clamp with the right moment arm (equilibrium to 1e-8)
    _, fb, geo = with_pylons
    ia = _engine_a(fb, geo)
    e1, e2, e3 = _pylon_axes(geo.xyz_g[geo.pylons.engine[0]], geo.xyz_g[geo.pylons.attach[0]])
    freqs = {}
    for conn, (model, fe) in shell_pylons.items():
        assert np.array_equal(fe.lra.node_ids, fb.lra.node_ids)
        assert np.allclose(fe.lra.xyz, fb.lra.xyz)
        se = model.superelements[("wing", "r")]
        K = len(se.mesh.spiders)
        assert se.n_pylons == 1 and se.K_red.shape == (6 * (K + 1), 6 * (K + 1))
        modes = _engine_modes(fe, ia)
        yaw = [f for f, sym, u in modes if sym and abs(u @ e3) > 0.8]
        assert yaw and abs(yaw[0] / 2.5 - 1.0) < 0.05, modes
        freqs[conn] = np.array([f for f, _, _ in modes[:3]])
        # engine weight on the reduced side, root LRA node clamped
        P = np.zeros(se.K_red.shape[0])
        F = np.array([0.0, 0.0, -M_ENGINE * 9.80665])
        P[6 * K:6 * K + 3] = F
        u = static(se.K_red, P, spc=np.arange(6))
        reaction = se.K_red[:6] @ u
        r = se.pylons.engine[0] - se.lra_xyz[0]
        assert reaction[:3] == pytest.approx(-F, abs=1e-8 * abs(F[2]))
        assert np.linalg.norm(reaction[3:] + np.cross(r, F)) < 1e-8 * np.linalg.norm(
            np.cross(r, F))
    assert freqs["rbe2"] == pytest.approx(freqs["rbe3"], rel=0.01)


@pytest.mark.slow
def test_d150_shell_wing_stresses_with_pylons_are_mirror_symmetric(d150e, with_pylons,
                                                                   shell_pylons):
    from loadsfw.fe.guyan import inertia_relief
    _, fb, geo = with_pylons
    ia = _engine_a(fb, geo)
    model, fe = shell_pylons["rbe3"]
    P = np.zeros(fe.n_a)
    P[6 * ia + 2] = -M_ENGINE * 9.80665
    M = (fe.M_aa + fe_lumped(ia, np.full(2, M_ENGINE), fe.n_a)).tocsr()
    u, _ = inertia_relief(fe.K_aa, M, P, fe.lra.xyz)
    sr = model.wing_stresses(d150e, fe, u, side="r")
    sl = model.wing_stresses(d150e, fe, u, side="l")
    vm = sr["quad_von_mises"]
    assert np.all(np.isfinite(vm)) and vm.max() > 1e6
    assert np.allclose(sl["quad_von_mises"], vm, rtol=1e-5, atol=1e-6 * vm.max())


def test_shell_wingbox_refuses_an_engine_without_mirror_image(d150):
    from loadsfw.contracts.aircraft import Engine
    from loadsfw.errors import MissingCapability
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    eng = Engine("engine", "engine", None, "D150_wing_1ID", np.array(ENGINE), np.zeros(3))
    ac = dataclasses.replace(d150, engines=(eng,))
    # box-beam: one pylon on the right wing
    bb = _pylon_model()
    assert bb.geometry(ac).pylons.side == ("r",)
    model = ShellWingboxModel(ShellWingboxModel.Options(pylons="beam"))
    with pytest.raises(MissingCapability, match="no mirror image"):
        model.build(ac, model.initial_sizing(ac))


def test_rbe2_pylon_fitting_with_retained_caps_is_an_input_error():
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    with pytest.raises(InputError, match="pylon_connection"):
        ShellWingboxModel.Options(pylons="beam", pylon_connection="rbe2", retained="lra+caps")
