"""The sized structure in the CPACS hand-off (issue #12 item 7): skin cells and split spars
written into a copy of the input, read back by our own reader.

Reference: the sizing state that was written. The box-beam model built from the exported
file (``initial_sizing: cpacs``) must read every skin thickness, web thickness and cap
area back bit for bit (1e-12 relative), and its station boxes must equal the sized boxes
(1e-12 m); everything outside the component segments' ``structure`` stays unchanged.
"""
from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from loadsfw.contracts import SizingState
from loadsfw.errors import InputError

pytest.importorskip("loadsfw.plugins.cpacs.reader")
from loadsfw.pipeline.handoff import sized_structure  # noqa: E402
from loadsfw.plugins.beam.model import BoxBeamModel  # noqa: E402
from loadsfw.plugins.cpacs.reader import CpacsReader  # noqa: E402
from loadsfw.plugins.cpacs.structure_writer import write_structure  # noqa: E402
from loadsfw.plugins.cpacs.writer import write_results  # noqa: E402
from loadsfw.plugins.cpacs.xml import parse  # noqa: E402

D150 = Path(__file__).resolve().parents[1] / "configs" / "d150" / "D150_v30.xml"


def _read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return CpacsReader().read(path)


def _model():
    return BoxBeamModel(BoxBeamModel.Options(initial_sizing="cpacs"))


def _perturbed(state: SizingState, seed=1) -> SizingState:
    """Every wing-box variable scaled by a random factor 0.5..2 (stringers, fuselage kept:
    they have no per-region place in CPACS)."""
    f = np.random.default_rng(seed).uniform(0.5, 2.0, len(state.names))
    f[[("stringers" in n) or n.startswith("fuselage/") for n in state.names]] = 1.0
    return dataclasses.replace(state, values=np.asarray(state.values) * f)


@pytest.fixture(scope="module")
def no_tanks(tmp_path_factory):
    """The D150 without its wingFuelTanks (whose borders name the wing spars, so the wing
    spars can be split too)."""
    tree = etree.parse(str(D150))
    for t in list(tree.getroot().iter("wingFuelTanks")):
        t.getparent().remove(t)
    path = tmp_path_factory.mktemp("d150") / "D150_no_tanks.xml"
    tree.write(str(path), xml_declaration=True, encoding="utf-8")
    return path


def _round_trip(src, out):
    ac, model = _read(src), _model()
    sized = _perturbed(model.initial_sizing(ac))
    structure = sized_structure(model, ac, sized)
    write_results(src, out, structure=structure, aircraft=ac)
    back, model2 = _read(out), _model()
    return ac, model, sized, structure, back, model2, model2.initial_sizing(back)


@pytest.fixture(scope="module")
def d150_trip(tmp_path_factory):
    return _round_trip(D150, tmp_path_factory.mktemp("out") / "d150_sized.xml")


@pytest.fixture(scope="module")
def no_tanks_trip(no_tanks, tmp_path_factory):
    return _round_trip(no_tanks, tmp_path_factory.mktemp("out") / "no_tanks_sized.xml")


def _rel(a: SizingState, b: SizingState, pick) -> float:
    assert a.names == b.names
    k = np.array([pick(n) for n in a.names])
    assert k.any()
    return float(np.max(np.abs(np.asarray(b.values)[k] / np.asarray(a.values)[k] - 1.0)))


@pytest.mark.slow
def test_d150_skins_read_back_exactly_tank_bound_wing_spars_stay(d150_trip):
    ac, model, sized, structure, back, _, read = d150_trip
    assert _rel(sized, read, lambda n: "_skin/" in n) <= 1e-12
    # HTP and VTP spars are split at the regions and read back; the wing spars bound the
    # fuel tanks (a tank border names one sparSegment): kept as they were, with a note
    tail = lambda n: n.startswith(("htp/", "vtp/")) and "/spar" in n    # noqa: E731
    assert _rel(sized, read, tail) <= 1e-12
    doc = parse(D150)
    notes = write_structure(doc, ac, structure)
    assert any("'frontSpar' not split" in n and "wingFuelTank" in n for n in notes)
    orig = _model().initial_sizing(ac)
    wing_spars = [i for i, n in enumerate(read.names) if n.startswith("wing/spar")]
    np.testing.assert_array_equal(np.asarray(read.values)[wing_spars],
                                  np.asarray(orig.values)[wing_spars])


@pytest.mark.slow
def test_split_spars_and_boxes_equal_the_sized_model(no_tanks_trip):
    ac, model, sized, _, back, model2, read = no_tanks_trip
    assert _rel(sized, read, lambda n: not n.startswith("fuselage/")) <= 1e-12
    g1, g2 = model.geometry(ac), model2.geometry(back)
    lay = g1.layout
    worst = 0.0
    for a, b in zip(g1.surfaces, g2.surfaces):
        np.testing.assert_array_equal(a.eta, b.eta)
        for i, (x, y) in enumerate(zip(a.boxes, b.boxes)):
            sl = next(s for lab, k, s in lay.slices if lab == a.label and k == i)
            xs = x.with_variables(np.asarray(sized.values)[sl] * lay.scale[sl])
            for g in xs.GROUPS + ("y", "z_upper", "z_lower"):
                worst = max(worst, float(np.max(np.abs(np.asarray(getattr(xs, g))
                                                       - np.asarray(getattr(y, g))))))
    assert worst <= 1e-12
    # so the section properties of every wing-box station are the sized model's; only
    # the LRA nodes differ (box-beam puts them at the shear centres of its initial boxes,
    # which are now the sized ones) and with them the fuselage station at a moved root
    p1, _ = model.station_properties(ac, sized)
    p2, _ = model2.station_properties(back, read)
    box = np.array([lab != "fuselage" for lab, _, _ in lay.slices])
    for k in ("EA", "GJ", "EI_y", "EI_z", "kGA_y", "kGA_z", "mass", "I_p"):
        np.testing.assert_allclose(p2[k][box], p1[k][box], rtol=1e-12, atol=0)
    # ribs positioned on a split spar became explicit ribs with the same end points, as
    # CS (eta, xsi): exact on the chord face (extrapolated past the tip), the projection
    # on it for an end on a straight 3-D spar line off a twisted face (D150 root, <= 7 mm)
    off = []
    for w1, w2 in zip(ac.wings, back.wings):
        cs = w1.component_segments[0]
        r1 = {(r.definition_uid, r.number): r for r in cs.ribs}
        r2 = w2.component_segments[0].ribs
        assert len(r1) == len(r2)
        for r in r2:
            o = _orig(r1, r)
            for p, q in ((r.start, o.start), (r.end, o.end)):
                d = min(float(sg.eta_xsi(q)[2]) for sg in cs.segments)   # to the face
                assert np.linalg.norm(p - q) <= d + 1e-9
                if d > 1e-9:
                    off.append(d)
    assert len(off) == 6 and max(off) < 7e-3


def _orig(r1, r):
    """The original of a rib read back (rib k of X was written as X_loadsfw_kk, rib 1)."""
    if "_loadsfw_" not in r.definition_uid:
        return r1[(r.definition_uid, r.number)]
    base, k = r.definition_uid.split("_loadsfw_")
    return r1[(base, int(k))]


@pytest.mark.slow
def test_rest_of_the_document_is_unchanged_and_uids_unique(no_tanks, no_tanks_trip):
    out = Path(no_tanks_trip[4].source)
    nc = etree.XMLParser(remove_comments=True)        # the safe parser drops comments
    a, b = (etree.parse(str(p), nc).getroot() for p in (no_tanks, out))
    for root in (a, b):
        for st in list(root.iter("structure")):
            if st.getparent().tag == "componentSegment":
                st.getparent().remove(st)
    canon = [etree.tostring(r, method="c14n") for r in (a, b)]
    assert canon[0] == canon[1]
    doc = parse(out)
    assert not doc.duplicates
    # the file's own cells are still there, after the sized ones
    orig = [c.get("uID") for c in parse(no_tanks).root.iter("cell")]
    new = [c.get("uID") for c in doc.root.iter("cell")]
    assert [u for u in new if u in orig] == orig and len(new) > len(orig)


@pytest.mark.slow
def test_sizing_state_that_does_not_match_the_cpacs_names_the_variable(d150_trip):
    ac, model, sized = d150_trip[:3]
    names = list(sized.names)
    names[3] = "wing/upper_skin/b7/s03"
    bad = dataclasses.replace(sized, names=tuple(names))
    with pytest.raises(InputError, match=r"unknown variable 'wing/upper_skin/b7/s03'.*"
                                         r"missing variable 'wing/spar1/web/s00'"):
        sized_structure(model, ac, bad)
    short = SizingState(sized.names[1:], sized.values[1:], sized.lower[1:], sized.upper[1:],
                        sized.components[1:], sized.regions[1:], sized.units[1:])
    with pytest.raises(InputError, match=repr(sized.names[0])):
        sized_structure(model, ac, short)


@pytest.mark.slow
def test_shell_wingbox_regions_read_back_at_their_middle(no_tanks, tmp_path):
    """shell-wingbox regions (3 station bays each): their skins, webs and caps read back
    at the region's middle from the cells and the spar pieces (our reader gives them
    per point; the box-beam stations on a region border see two spar pieces, so a
    box-beam model of this file is not the shell model's, see docs/cpacs.md)."""
    from loadsfw.plugins.shell_wingbox.model import ShellWingboxModel
    ac = _read(no_tanks)
    model = ShellWingboxModel(ShellWingboxModel.Options(initial_sizing="cpacs",
                                                        bays_per_region=3))
    sized = _perturbed(model.initial_sizing(ac), seed=2)
    structure = sized_structure(model, ac, sized)
    wing = structure.surfaces[0]
    assert wing.label == "wing" and len(wing.regions) >= 5
    out = write_results(no_tanks, tmp_path / "shell.xml", structure=structure, aircraft=ac)
    cs = _read(out).wings[0].component_segments[0]
    v = dict(zip(sized.names, sized.values))
    n = 0
    for r, reg in enumerate(wing.regions):
        for j in range(len(reg.skin_upper)):
            xm = 0.5 * (reg.spar_xsi[j] + reg.spar_xsi[j + 1])
            for side in ("upper", "lower"):
                t = cs.material_at(reg.eta_ref, xm, side).thickness
                assert t == pytest.approx(v[f"wing/{side}_skin/b{j}/r{r:02d}"], rel=1e-12)
                n += 1
        for k, uid in enumerate(reg.spar_uids):
            piece = [s for s in cs.spars if s.uid.startswith(uid + "_loadsfw_")
                     and s.eta_xsi[0, 0] <= reg.eta_ref <= s.eta_xsi[-1, 0]]
            assert len(piece) == 1
            for got, part in ((piece[0].web.thickness, "web"),
                              (piece[0].cap_areas[0], "upper_cap"),
                              (piece[0].cap_areas[1], "lower_cap")):
                assert got == pytest.approx(v[f"wing/spar{k}/{part}/r{r:02d}"], rel=1e-12)
                n += 1
    assert n == len(wing.regions) * 2 * 3 + len(wing.regions) * 2
