"""Rib crushing (Brazier) in the shell-wingbox sizing (plugins/shell_wingbox/ratios.py:
cover_loads, crushing_line_load, crushing_pairs; kind ``rib_crushing``): the crushing
line load of one D150 rib against a hand calculation from the directly recovered cover
stresses, the constraint value against the hand ratio of the recovered rib stresses, the
line load of a cantilever box under a tip moment against the closed form
``w = N κ s`` (N = M (h/2) t/I, κ = M/(E I)), the plate coefficient, analytic gradients
against central differences, and the rib masses of a fully-stressed call with and without
the kind (D150 with the synthetic 2.5 g / −1 g cases of tests/test_sizing_d150.py)."""

import numpy as np
import pytest
from shell_box_support import E as E_BOX
from shell_box_support import build_box
from test_shell_wingbox_sizing import _fd_check, _tip_loads, task  # noqa: F401 (fixture)

from loadsfw.fe.solve import static

BASE = ("strength", "skin_buckling", "panel_buckling", "web_buckling")
CRUSH = BASE + ("rib_crushing",)


@pytest.fixture(scope="module")
def crush_problem(task):  # noqa: F811
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    o = FullyStressedSizer.Options(constraints=CRUSH)
    return (o,) + tuple(task.structure.sizing_problem(task, o))


# ----------------------------------------------------------------------- closed forms
def test_plate_compression_coefficient_against_the_closed_form():
    from loadsfw.plugins.shell_wingbox.ratios import plate_compression_k
    # k = (m a/h + h/(m a))², the minimum over m (Timoshenko & Gere §9.2)
    assert plate_compression_k(1.0, 1.0) == pytest.approx(4.0, rel=1e-14)       # square
    assert plate_compression_k(1.0, 2.0) == pytest.approx(4.0, rel=1e-14)       # m = 2
    assert plate_compression_k(1.0, 1.5) == pytest.approx((2 / 1.5 + 0.75) ** 2, rel=1e-14)
    # the rib web: wide plate (loaded edges a = 2.5 m, height h = 0.5 m), one half-wave
    assert plate_compression_k(2.5, 0.5) == pytest.approx((5.0 + 0.2) ** 2, rel=1e-14)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_crushing_line_load_of_a_box_under_a_tip_moment_is_n_kappa_s(sign):
    # cantilever box (10 m × 1 m × 0.4 m, covers 4 mm, webs 1.6 mm, 1 m bays, 4 stringers
    # of 1 mm² per cover), tip moment M about the chord axis: at a rib in the constant-
    # moment part, both covers press inwards with N κ per unit area over the rib pitch s
    from loadsfw.plugins.shell_wingbox.ratios import cover_loads, crushing_line_load
    _, m, se = build_box()
    K = len(m.spiders)
    M = sign * 1.0e5
    P = np.zeros(se.K_red.shape[0])
    P[6 * (K - 1) + 3] = M
    u = static(se.K_red, P[:, None], spc=np.arange(6))
    U = se.full_displacements(u).reshape(-1, 6, 1)
    b, h, ts, tw, A, n_str = 1.0, 0.4, 0.004, 0.0016, 1e-6, 4
    assert m.n_cells == 1 and m.stringer_count[0] == n_str
    I = 2 * ts * b * (h / 2) ** 2 + 2 * tw * h ** 3 / 12 + (4 + 2 * n_str) * A * (h / 2) ** 2
    N = abs(M) * (h / 2) / I * (ts + n_str * A / b)       # skin and stringers, per width
    kappa = M / (E_BOX * I)
    s = 1.0                                               # rib pitch: half bays either side
    for k in (3, 5, 7):
        covers = [cover_loads(m, U, bb, se.t_quad, np.full(len(m.beams), A), se.materials, 4)
                  for bb in (k - 1, k)]
        for N_u, N_l, kap, L in covers:
            assert L[0] == pytest.approx(1.0, rel=1e-12)
            assert -np.sign(M) * N_u[0, 0] == pytest.approx(N, rel=0.01)   # measured 0.02 %
            assert np.sign(M) * N_l[0, 0] == pytest.approx(N, rel=0.01)
            assert kap[0, 0] == pytest.approx(kappa, rel=0.01)             # measured 0.4 %
        w = crushing_line_load(covers, np.eye(1))
        assert w[0, 0] == pytest.approx(N * abs(kappa) * s, rel=0.02)      # measured 0.3 %


# ------------------------------------------------------------------------ D150 rows
def _cover_hand(se, s_rows, bay, t_of, A_of, span_elements):
    """(N_u, N_l, κ, L) per cell and row from the recovered stresses ``s_rows`` (list of
    WingSuperelement.stresses dicts) of bay ``bay``: N area-weighted over the panel (skin
    σ_x t, stringers σ A ℓ), ε_x = (σ_x − ν σ_y)/E, κ = (ε̄_lower − ε̄_upper)/h."""
    m = se.mesh
    mat = se.materials
    nc = m.n_cells
    R = len(s_rows)
    out = np.zeros((3, nc, R))
    L = np.zeros(nc)
    for c in range(nc):
        eps, cen = [], []
        for cov, grp_s in ((0, 3), (1, 4)):
            q = np.nonzero((m.quad_bay == bay) & (m.quad_group == cov) & (m.quad_part == c))[0]
            bm = np.nonzero((m.beam_bay == bay) & (m.beam_group == grp_s) & (m.beam_part == c))[0]
            xq = m.xyz[m.quads[q]]
            area = 0.5 * np.linalg.norm(np.cross(xq[:, 2] - xq[:, 0], xq[:, 3] - xq[:, 1]),
                                        axis=1)
            lb = np.linalg.norm(m.xyz[m.beams[bm, 1]] - m.xyz[m.beams[bm, 0]], axis=1)
            E, nu = mat.E[cov], mat.nu[cov]
            for r, s in enumerate(s_rows):
                sig = s["quad_membrane"][q]
                out[cov, c, r] = (np.sum(sig[:, 0] * t_of(q) * area)
                                  + np.sum(s["beam_axial"][bm] * A_of(bm) * lb)) / area.sum()
            eps.append(np.array([np.sum((s["quad_membrane"][q, 0] - nu * s["quad_membrane"][q, 1])
                                        / E * area) / area.sum() for s in s_rows]))
            cen.append((xq.mean(axis=1) * area[:, None]).sum(axis=0) / area.sum())
            if cov == 0:
                L[c] = np.linalg.norm(xq[:, 1] - xq[:, 0], axis=1).mean() * span_elements
        out[2, c] = (eps[1] - eps[0]) / np.linalg.norm(cen[0] - cen[1])
    return out[0], out[1], out[2], L


def test_crushing_line_load_and_ratio_equal_the_hand_calculation_of_one_rib(
        task, crush_problem):  # noqa: F811
    # independent path (tests/test_shell_wingbox_sizing.py): the station's ultimate cut
    # loads moved to the tip node, the reduced side solved, Guyan back-substitution,
    # WingSuperelement.stresses; then the covers' N and κ of the two bays at the rib by
    # hand, w = Σ ½ L p, and the rib's ratios (von Mises with the crushing stress added
    # to the vertical membrane stress; R_c + R_s² of the web plate)
    from loadsfw.plugins.shell_wingbox.ratios import _CRUSH
    from loadsfw.plugins.sizing.boxbeam import _allowables
    o, prob, _, _ = crush_problem
    model, ac = task.structure, task.aircraft
    x = np.asarray(task.sizing.values, float)
    name = "wing/0.008"
    se = model.side_superelement(ac, task.sizing)
    P, i_c = _tip_loads(task, o, se, name)
    part = f"rib/s{i_c:02d}"
    cs = prob.evaluate(x)
    k = cs.names.index(f"rib_crushing/{name}/{part}")
    u = static(se.K_red, P, spc=np.arange(6))
    rows = [se.stresses(se.full_displacements(u[:, r])) for r in range(P.shape[1])]
    m = se.mesh
    sh = model.layout(ac)[2][0]

    def t_of(q):
        return x[sh.quad_var[q]]

    def A_of(b):
        return x[sh.beam_var[b]]
    se_ = model.options.span_elements
    w_u = w_l = 0.0
    for bay in (i_c - 1, i_c):
        N_u, N_l, kap, L = _cover_hand(se, rows, bay, t_of, A_of, se_)
        w_u = w_u - 0.5 * L[:, None] * N_u * kap
        w_l = w_l + 0.5 * L[:, None] * N_l * kap
    W = np.maximum(np.maximum(w_u, w_l), 0.0)                             # (cells, rows)
    assert W.max() > 1.0e4                                                # N/m
    q = prob.p[_CRUSH]
    mine = q["gc"] == prob.keys.index((name, "rib_crushing", part))
    assert mine.sum() >= 10
    assert q["W"][mine] == pytest.approx(W[q["cell"][mine], q["row"][mine]], rel=1e-8)
    # the ratio by hand from the recovered rib stresses
    wing = model.layout(ac)[0].surfaces[0]
    allow = _allowables(ac, wing.boxes[0].materials.web, o)
    rib = np.nonzero((m.quad_group == 7) & (m.quad_bay == i_c))[0]
    xr = m.xyz[m.quads[rib]]
    t = x[sh.quad_var[rib]]
    cell = m.quad_part[rib]
    ebs = model.options.elements_between_stringers
    a = np.linalg.norm(xr[:, 1] - xr[:, 0], axis=1) * (m.stringer_count[cell] + 1) * ebs
    h = np.linalg.norm(xr[:, 3] - xr[:, 0], axis=1) * model.options.web_elements
    k_p = np.minimum((a / h + h / a) ** 2, (2 * a / h + h / (2 * a)) ** 2)   # h < a: m = 1
    assert np.all(h < a)
    D = np.pi ** 2 * se.materials.E[7] / (12 * (1 - allow.nu ** 2))
    bw = np.minimum(h, a)
    k_s = 5.35 + 4 * (bw / np.maximum(h, a)) ** 2
    worst = 0.0
    for r, s in enumerate(rows):
        crush = np.array([0.0, 1.0, 0.0]) * (W[cell, r] / t)[:, None]
        for fib in ("quad_top", "quad_bottom"):
            sig = s[fib][rib] - crush
            vm = np.sqrt(sig[:, 0] ** 2 - sig[:, 0] * sig[:, 1] + sig[:, 1] ** 2
                         + 3 * sig[:, 2] ** 2)
            F = np.where(sig[:, 0] + sig[:, 1] >= 0, allow.tension, allow.compression)
            worst = max(worst, float(np.max(vm / F)))
        sm = s["quad_membrane"][rib] - crush
        Rc = np.maximum(-sm[:, 1], 0.0) / (k_p * D * (t / a) ** 2)
        Rs = np.abs(sm[:, 2]) / (k_s * D * (t / bw) ** 2)
        worst = max(worst, float(np.max(Rc + Rs ** 2)))
    assert cs.g[k] == pytest.approx(worst, rel=1e-8)


def test_rib_crushing_gradients_match_central_differences_to_1e_6(
        task, crush_problem):  # noqa: F811
    _, prob, _, _ = crush_problem
    x = np.asarray(task.sizing.values, float)
    cs = prob.evaluate(x)
    kind = np.array(cs.kind)
    picks = np.nonzero((kind == "rib_crushing") & (cs.g > 1e-3))[0]
    assert len(picks) >= 30
    assert _fd_check(prob, x, cs, picks, 1e-6) == len(picks)
    # a crushing row depends on its rib alone (held resultants), which owns it; its
    # fully-stressed exponent is the local −g/(t ∂g/∂t): 1/6 … 1
    names = task.sizing.names
    for k in picks:
        (v,) = cs.G[[k]].indices
        assert names[v] == f"wing/{cs.part[k]}" and cs.owner[k] == v
        eta = -cs.g[k] / (x[v] * cs.G[[k]].data[0])
        assert cs.exponent[k] == pytest.approx(eta, rel=1e-12)
        assert 1 / 6 - 1e-12 <= cs.exponent[k] <= 1 + 1e-12


def test_the_box_beam_sizer_ignores_the_rib_crushing_kind():
    # the kind is the shell problem's; the box-beam sizing problem tests its kinds by
    # membership, so the same constraints come out with and without it
    from loadsfw.plugins.beam.model import BoxBeamModel
    from loadsfw.plugins.sizing.boxbeam import box_beam_problem
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    from test_sizing_d150 import d150_task
    t = d150_task(BoxBeamModel())
    a = box_beam_problem(t, FullyStressedSizer.Options(constraints=BASE))[0].evaluate(
        t.sizing.values)
    b = box_beam_problem(t, FullyStressedSizer.Options(constraints=CRUSH))[0].evaluate(
        t.sizing.values)
    assert a.names == b.names and np.array_equal(a.g, b.g)


def test_fully_stressed_ribs_with_and_without_crushing(task):  # noqa: F811
    # one analysis (reanalyses 0), 10 passes: a rib's rows depend on its thickness alone,
    # so a further kind can only thicken it; with the kind every loaded rib is fully
    # stressed on it or at minimum gauge (docs/shell_wingbox.md, "Ribs": the numbers)
    from loadsfw.plugins.sizing.sizers import FullyStressedSizer
    s = task.sizing
    rib = np.array([n.startswith("wing/rib/s") for n in s.names])
    out = {}
    for cons in (BASE, CRUSH):
        o = FullyStressedSizer.Options(constraints=cons, inner_iterations=10, reanalyses=0)
        c = task.structure.sizing_problem(task, o)[2]["wing"][0]
        res = FullyStressedSizer(o).size(task)
        out[cons[-1]] = (res.sizing.values, float(c[rib] @ res.sizing.values[rib]), res)
    v0, m0, _ = out["web_buckling"]
    v1, m1, res = out["rib_crushing"]
    assert np.all(v1[rib] >= v0[rib] * (1 - 1e-3))
    assert 1.3 * m0 < m1 < 3.0 * m0                 # measured 447 → 725 kg (both sides)
    worst = {}
    for c in res.constraints:
        if c.name.startswith("rib_crushing/"):
            key = "wing/" + c.name.split("/wing/")[1].split("/", 1)[1]
            worst[key] = max(worst.get(key, 0.0), c.value)
    assert len(worst) >= 15
    for name, g in worst.items():
        i = s.names.index(name)
        assert g < 1.01 and (g > 0.99 or v1[i] == s.lower[i] or g < 0.1), (name, g)
