"""The sized wingbox written into a CPACS component segment (issue #12 item 7).

Input: a :class:`loadsfw.contracts.SizedStructure` (what a structural model's
``sized_structure(aircraft, sizing)`` returns, model-neutral) — per lifting-surface component
segment, sizing *regions* ``[eta_0, eta_1]`` (CS eta) with the skin thickness of every
bay (between two spars), the web thickness and the two cap areas of every spar, and the
CPACS spar (``sparSegment`` uID) each web belongs to. Written, in CPACS 3 terms that
:mod:`.structure` reads back (docs/cpacs.md, "The sized structure"):

* **skins** → one ``cell`` per region, shell and bay, inserted *before* the shell's
  existing cells (a reader taking the first cell that contains a point, as ours and
  TiGL's ``GetMaterial`` lookup, sees the sized skin inside the box; the file's own
  cells stay as they were). Borders: ``positioningInner/OuterBorder`` are eta lines
  ``eta1 = eta2`` at the region's etas, ``positioningLeading/TrailingEdge`` are xsi lines
  with ``xsi1`` = the spar's CS xsi at the inner and ``xsi2`` at the outer border
  (``computeSparXsiValue``), so the straight cell edge joins the spar's points there.
  The skin material is the one the shell had at the region (``materialUID`` kept),
  ``thickness`` the sized value.
* **spars** → every ``sparSegment`` that carries a sized web is split at the region
  borders that lie inside its eta range: a new ``sparPosition`` at each border (CS eta,
  the spar's xsi there, ``referenceUID`` = the CS), one ``sparSegment`` per piece (uID
  ``<spar>_loadsfw_NN``) with a copy of the original ``sparCrossSection`` whose
  ``web1/material/thickness`` and ``upperCap/area``, ``lowerCap/area`` are the region's
  sized values. A spar inside one region is updated in place.
* **references to a split spar**: a ``ribsDefinition`` positioned on it (``ribReference``,
  ``ribStart``, ``ribEnd``, ``ribRotationReference``) is replaced by one
  ``ribExplicitPositioning`` definition per rib with the rib's resolved end points as
  ``start/endEtaXsiPoint`` (rib 1 keeps the uID, rib k becomes ``<uID>_loadsfw_kk``; every
  ``ribDefinitionUID``/``ribNumber`` pair pointing at it is renumbered); a cell bounded by
  ``sparUID`` gets the xsi lines of its resolved corners. Any other reference to a split
  spar (e.g. a ``wingFuelTank`` border, which names one sparSegment) keeps the spar
  unsplit and unsized, with a note (nothing is left dangling).

Not written (no per-region place in the CPACS 3 schema): stringer areas (a shell has one
``stringer`` definition: structural element and pitch) and the fuselage's equivalent
shell thickness (fuselage skins are bounded by frames and stringers the model does not
have); see docs/cpacs.md.
"""
from __future__ import annotations

import copy

import numpy as np
from lxml import etree

from loadsfw.errors import InputError, MissingCapability

from .xml import Document

RIB_CURVE_TAGS = ("ribReference", "ribStart", "ribEnd", "ribRotationReference")
#: a region border closer than this (CS eta) to a spar end does not split the spar
ETA_TOL = 1e-9


def _sub(parent, tag: str, txt=None, **attrib):
    el = etree.SubElement(parent, tag, **attrib)
    if txt is not None:
        el.text = txt
    return el


def _num(v) -> str:
    return repr(float(v))


class _Uids:
    """Fresh uIDs that collide with none of the document's."""

    def __init__(self, doc: Document):
        self.used = set(doc.uids)

    def __call__(self, base: str) -> str:
        uid, k = base, 1
        while uid in self.used:
            uid, k = f"{base}_{k}", k + 1
        self.used.add(uid)
        return uid


def _copy(el, uids: "_Uids"):
    """Deep copy of ``el`` whose descendants' uIDs are renamed (no duplicates)."""
    c = copy.deepcopy(el)
    for e in c.iter():
        if e.get("uID") is not None:
            e.set("uID", uids(e.get("uID") + "_loadsfw"))
    return c


def _component_segment(doc: Document, aircraft, surf):
    node = doc.uids.get(surf.cs_uid)
    if node is None or node.tag != "componentSegment":
        raise InputError(f"sized surface {surf.label!r}: the CPACS file has no "
                         f"componentSegment {surf.cs_uid!r}", file=doc.path,
                         place=f"sizing state {surf.label}/*")
    wing = aircraft.wing(surf.wing_uid)
    cs = next((c for c in wing.component_segments if c.uid == surf.cs_uid), None)
    if cs is None:
        raise InputError(f"sized surface {surf.label!r}: wing {surf.wing_uid!r} has no "
                         f"component segment {surf.cs_uid!r}", file=doc.path)
    return node, cs


def _xsi_at(cs, spar_uid, eta: float, fallback: float) -> float:
    if spar_uid is None:
        return fallback
    try:
        return cs.spar_xsi(spar_uid, eta)
    except ValueError:                       # the spar ends inside the region
        return fallback


# ------------------------------------------------------------------------- cells
def _eta_border(parent, tag: str, eta: float, cs_uid: str) -> None:
    b = _sub(parent, tag)
    for t in ("eta1", "eta2"):
        e = _sub(b, t)
        _sub(e, "eta", _num(eta))
        _sub(e, "referenceUID", cs_uid)


def _write_cells(node, cs, surf, uids: _Uids, notes: list) -> int:
    n = 0
    for side in ("upper", "lower"):
        shell = node.find(f"structure/{side}Shell")
        model_shell = cs.upper_shell if side == "upper" else cs.lower_shell
        if shell is None or model_shell is None:
            notes.append(f"{surf.cs_uid}: no {side}Shell in the file, {side} skins not "
                         "written")
            continue
        cells = shell.find("cells")
        if cells is None:
            cells = _sub(shell, "cells")
        new = []
        for r, reg in enumerate(surf.regions):
            t = reg.skin_upper if side == "upper" else reg.skin_lower
            xs = np.asarray(reg.spar_xsi, float)
            for j in range(len(t)):
                xm = 0.5 * (xs[j] + xs[j + 1])
                old = model_shell.material_at(reg.eta_ref, xm)
                c = etree.Element("cell", uID=uids(f"{shell.get('uID') or side}_loadsfw_"
                                                   f"r{r:02d}_b{j}"))
                _sub(c, "name", f"loadsfw sized {side} skin, region {r}, bay {j}")
                mat = _sub(_sub(c, "skin"), "material")
                if old.material_uid is not None:
                    _sub(mat, "compositeUID" if old.composite_uid else "materialUID",
                         old.composite_uid or old.material_uid)
                _sub(mat, "thickness", _num(t[j]))
                for tag, k in (("positioningLeadingEdge", j), ("positioningTrailingEdge", j + 1)):
                    sid = reg.spar_uids[k]
                    p = _sub(c, tag)
                    _sub(p, "xsi1", _num(_xsi_at(cs, sid, reg.eta[0], xs[k])))
                    _sub(p, "xsi2", _num(_xsi_at(cs, sid, reg.eta[1], xs[k])))
                _eta_border(c, "positioningInnerBorder", reg.eta[0], cs.uid)
                _eta_border(c, "positioningOuterBorder", reg.eta[1], cs.uid)
                new.append(c)
        for k, c in enumerate(new):
            cells.insert(k, c)
        n += len(new)
    return n


# ------------------------------------------------------------------------- spars
def _set_section(seg, web: float, caps) -> None:
    """Web thickness and cap areas into a sparSegment's sparCrossSection."""
    sec = seg.find("sparCrossSection")
    if sec is None:
        sec = _sub(seg, "sparCrossSection")
    for tag, area in (("upperCap", caps[0]), ("lowerCap", caps[1])):
        cap = sec.find(tag)
        if cap is None:
            cap = etree.Element(tag)
            sec.insert(0 if tag == "upperCap" else 1, cap)
        a = cap.find("area")
        if a is None:
            a = etree.Element("area")
            cap.insert(0, a)
        a.text = _num(area)
    w = sec.find("web1")
    if w is None:
        w = etree.Element("web1")
        sec.insert(2, w)
        _sub(w, "material")
        _sub(w, "relPos", "0.5")
    m = w.find("material")
    if m is None:
        m = etree.Element("material")
        w.insert(0, m)
    t = m.find("thickness")
    if t is None:
        t = _sub(m, "thickness")
    t.text = _num(web)


def _web_of(surf, spar_uid: str, eta: float):
    """(web, (upper cap, lower cap)) of ``spar_uid`` in the region containing ``eta``,
    or None when that region's box has no web on this spar."""
    for reg in surf.regions:
        if reg.eta[0] - ETA_TOL <= eta <= reg.eta[1] + ETA_TOL and spar_uid in reg.spar_uids:
            k = reg.spar_uids.index(spar_uid)
            return reg.web[k], (reg.cap_upper[k], reg.cap_lower[k])
    return None


def _split_spar(doc, node, cs, surf, seg, uids: _Uids) -> list | None:
    """Split one sparSegment at the region borders; returns [(piece uid, eta0, eta1)]
    when it was split, None when updated in place (or not sized)."""
    uid = seg.get("uID")
    spar = cs.spar(uid)
    etas = np.array([cs.eta_xsi(p)[0] for p in spar.points])
    if np.any(np.diff(etas) <= 0):
        raise MissingCapability(f"sparSegment {uid!r} of {cs.uid!r}: its positions are not "
                                "in increasing CS eta; splitting it at the sizing regions "
                                "is not implemented")
    borders = sorted({float(e) for reg in surf.regions for e in reg.eta})
    inner = [b for b in borders if etas[0] + ETA_TOL < b < etas[-1] - ETA_TOL]
    if not inner:
        val = _web_of(surf, uid, 0.5 * (etas[0] + etas[-1]))
        if val is not None:
            _set_section(seg, *val)
        return None
    positions = node.find("structure/spars/sparPositions")
    after = doc.uids.get(spar.position_uids[-1])
    new_pos = []
    for k, b in enumerate(inner):
        p = etree.Element("sparPosition", uID=uids(f"{uid}_loadsfw_b{k:02d}"))
        ex = _sub(p, "sparPositionEtaXsi")
        _sub(ex, "eta", _num(b))
        _sub(ex, "xsi", _num(cs.spar_xsi(uid, b)))
        _sub(ex, "referenceUID", cs.uid)
        new_pos.append(p)
    at = list(positions).index(after) + 1 if after is not None and after.getparent() is \
        positions else len(positions)
    for k, p in enumerate(new_pos):
        positions.insert(at + k, p)
    cuts = [float(etas[0])] + inner + [float(etas[-1])]
    pieces, out = [], []
    for m in range(len(cuts) - 1):
        lo, hi = cuts[m], cuts[m + 1]
        ids = [new_pos[m - 1].get("uID")] if m > 0 else [spar.position_uids[0]]
        ids += [spar.position_uids[i] for i in range(1, len(etas) - 1)
                if lo + ETA_TOL < etas[i] < hi - ETA_TOL]
        ids.append(new_pos[m].get("uID") if m < len(inner) else spar.position_uids[-1])
        piece = etree.Element("sparSegment", uID=uids(f"{uid}_loadsfw_{m:02d}"))
        for child in seg:
            if child.tag == "sparPositionUIDs":
                holder = _sub(piece, "sparPositionUIDs")
                for i in ids:
                    _sub(holder, "sparPositionUID", i)
            elif child.tag == "name":
                _sub(piece, "name", f"{child.text or uid} ({lo:.4f}-{hi:.4f})")
            else:
                piece.append(copy.deepcopy(child) if m == 0 else _copy(child, uids))
        val = _web_of(surf, uid, 0.5 * (lo + hi))
        if val is not None:
            _set_section(piece, *val)
        pieces.append(piece)
        out.append((piece.get("uID"), lo, hi))
    parent = seg.getparent()
    at = list(parent).index(seg)
    parent.remove(seg)
    for k, piece in enumerate(pieces):
        parent.insert(at + k, piece)
    return out


def _eta_xsi_point(parent, tag: str, eta: float, xsi: float, cs_uid: str) -> None:
    p = _sub(parent, tag)
    _sub(p, "eta", _num(eta))
    _sub(p, "xsi", _num(xsi))
    _sub(p, "referenceUID", cs_uid)


def cs_eta_xsi_unclamped(cs, p) -> tuple[float, float]:
    """CS (eta, xsi) of a chord-face point, extrapolated beyond the CS (a rib end inside
    the fuselage or past the tip): the segment whose own unclamped inverse needs the
    least extrapolation (the first segment below eta 0, the last above 1); CS eta is
    linear in segment eta. :meth:`ComponentSegment.point` extrapolates the same way."""
    e = cs.element_etas
    n = len(cs.segments)
    best = None
    for i, seg in enumerate(cs.segments):
        se, sx, d = seg.eta_xsi(p)
        se, sx, d = float(se), float(sx), float(d)
        lo = -se if i > 0 else 0.0
        hi = se - 1.0 if i < n - 1 else 0.0
        key = (max(0.0, lo, hi), d)
        if best is None or key < best[0]:
            best = (key, float(e[i] + se * (e[i + 1] - e[i])), sx)
    return best[1], best[2]


def _explicit_ribs(doc, node, cs, rdef, uids: _Uids) -> None:
    """Replace a ribsDefinition by one explicitly positioned definition per rib."""
    uid = rdef.get("uID")
    ribs = sorted((r for r in cs.ribs if r.definition_uid == uid), key=lambda r: r.number)
    parent = rdef.getparent()
    at = list(parent).index(rdef)
    parent.remove(rdef)
    renamed = {}
    for k, rib in enumerate(ribs):
        new_uid = uid if k == 0 else uids(f"{uid}_loadsfw_{rib.number:02d}")
        renamed[rib.number] = new_uid
        el = etree.Element("ribsDefinition", uID=new_uid)
        for child in rdef:
            if child.tag in ("ribsPositioning", "ribExplicitPositioning"):
                ex = _sub(el, "ribExplicitPositioning")
                _eta_xsi_point(ex, "startEtaXsiPoint", *cs_eta_xsi_unclamped(cs, rib.start),
                               cs.uid)
                _eta_xsi_point(ex, "endEtaXsiPoint", *cs_eta_xsi_unclamped(cs, rib.end),
                               cs.uid)
            elif k == 0:
                el.append(copy.deepcopy(child))
            else:
                el.append(_copy(child, uids))
        parent.insert(at + k, el)
    for ref in doc.root.iter("ribDefinitionUID"):
        if (ref.text or "").strip() != uid:
            continue
        num = ref.getparent().find("ribNumber")
        k = int(float(num.text)) if num is not None and num.text else 1
        if k in renamed:
            ref.text = renamed[k]
            if num is not None:
                num.text = "1"


def _resolve_references(doc, node, cs, split: dict, uids: _Uids) -> None:
    """Re-express every reference to a split spar (see the module docstring)."""
    cells = {c.uid: c for sh in (cs.upper_shell, cs.lower_shell) if sh is not None
             for c in sh.cells}
    for rdef in list(node.iterfind("structure/ribsDefinitions/ribsDefinition")):
        if any((e.text or "").strip() in split for e in rdef.iter()
               if e.tag in RIB_CURVE_TAGS or e.tag == "referenceUID"):
            _explicit_ribs(doc, node, cs, rdef, uids)
    for ref in list(node.iter("sparUID")):
        if (ref.text or "").strip() not in split:
            continue
        edge = ref.getparent()
        cell = edge.getparent()
        model_cell = cells.get(cell.get("uID"))
        if model_cell is None or edge.tag not in ("positioningLeadingEdge",
                                                  "positioningTrailingEdge"):
            raise MissingCapability(f"{doc.where(ref)}: refers to split spar "
                                    f"{ref.text.strip()!r}; re-expressing it is not "
                                    "implemented")
        c = model_cell.corners_eta_xsi
        inner, outer = (c[0], c[1]) if edge.tag == "positioningLeadingEdge" else (c[2], c[3])
        for child in list(edge):
            edge.remove(child)
        _sub(edge, "xsi1", _num(inner[1]))
        _sub(edge, "xsi2", _num(outer[1]))


def _foreign_references(doc, node, uid: str) -> list:
    """Elements outside the CS's spar definitions, ribs and cells that name sparSegment
    ``uid`` (e.g. a ``wingFuelTank`` border): they cannot follow a split."""
    tree = node.getroottree()
    own = tuple(tree.getpath(el) + "/" for path in (
        "structure/spars/sparSegments", "structure/ribsDefinitions",
        "structure/upperShell/cells", "structure/lowerShell/cells") for el in node.iterfind(path))
    return [el for el in doc.root.iter() if isinstance(el.tag, str) and len(el) == 0
            and el.tag not in ("name", "description") and (el.text or "").strip() == uid
            and not tree.getpath(el).startswith(own)]


def write_structure(doc: Document, aircraft, sized) -> list[str]:
    """Write ``sized`` (a SizedStructure) into ``doc`` (in place); returns notes on what
    of it has no place in the file (its own notes included)."""
    uids = _Uids(doc)
    notes = list(sized.notes)
    for surf in sized.surfaces:
        node, cs = _component_segment(doc, aircraft, surf)
        n_cells = _write_cells(node, cs, surf, uids, notes)
        split = {}
        sized_spars = {u for reg in surf.regions for u in reg.spar_uids if u is not None}
        for seg in list(node.iterfind("structure/spars/sparSegments/sparSegment")):
            if seg.get("uID") in sized_spars:
                foreign = _foreign_references(doc, node, seg.get("uID"))
                if foreign:
                    notes.append(f"{surf.cs_uid}: sparSegment {seg.get('uID')!r} not split "
                                 f"(its webs and caps per region not written): "
                                 f"{doc.where(foreign[0])} refers to it and a CPACS "
                                 "reference names one sparSegment")
                    continue
                pieces = _split_spar(doc, node, cs, surf, seg, uids)
                if pieces:
                    split[seg.get("uID")] = pieces
        if split:
            _resolve_references(doc, node, cs, split, uids)
        if any(u is None for reg in surf.regions for u in reg.spar_uids):
            notes.append(f"{surf.cs_uid}: some regions use default spars (not in the file): "
                         "their webs and caps are not written")
        if not n_cells:
            notes.append(f"{surf.cs_uid}: no skin cells written")
    return notes
