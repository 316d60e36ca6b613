"""Structured shell/beam mesh of one wingbox (the modelled half of a lifting surface).

Built from the station geometry of the box-beam model
(:class:`loadsfw.plugins.beam.geometry.SurfaceGeometry`: per station the section origin
``ref`` on the front spar, the section axes ``e_chord``/``e_normal`` and the
:class:`~loadsfw.sections.BoxSection` with the spar positions and the upper/lower skin
heights at the spars), so that both models share stations, loads reference axis and
initial sizing. The rib sections lie on the CPACS iso-eta lines through the true spar
points (``ref + y e_iso + z e_normal``, ``SurfaceGeometry.section_chord``), not on the
box-beam's planes perpendicular to the axis: where the axis turns (the unswept centre box
meets the swept outer wing) perpendicular sections of neighbouring stations cross inside
the box and would give inverted elements (:func:`check_quads` refuses those):

* **stations** = rib stations: a rib web at every station; ``span_elements`` elements
  along the span between two stations;
* **chordwise** lines: the spars (front and rear; the middle ones where every station has
  the same number of spars) and, in each cell between two spars, the stringer lines
  (count from the root width / stringer pitch, kept along the span, so stringers
  converge towards the tip) with ``elements_between_stringers`` elements between two
  stringers; the skins are straight between the spars (as in the BoxSection);
* **depthwise**: ``web_elements`` elements over the spar and rib height;
* elements: upper/lower skins, spar webs and rib webs as 4-node shells (CQUAD4),
  stringers and spar caps as beams on the skin/spar lines (orientation vector: the
  section normal for skin lines, the chord axis for caps);
* every station has a **spider**: the LRA node (the box-beam node, at the initial shear
  centre) and the spar-cap corner points of the rib section (``spider_points:
  corners``) or all its perimeter points (``perimeter``).

Grid index ``(s, i, j)``: span section s (station k at s = k·span_elements), chordwise line
i (front → rear), height level j (0 lower skin … n_h upper skin). Only the nodes that an
element uses exist (skins, spar webs and the rib sections).
"""
from __future__ import annotations

import dataclasses

import numpy as np

#: element groups; the first seven follow :attr:`loadsfw.sections.BoxSection.GROUPS`
GROUPS = ("t_upper", "t_lower", "t_web", "a_upper", "a_lower", "cap_upper", "cap_lower",
          "rib")


@dataclasses.dataclass(frozen=True, eq=False)
class WingMesh:
    """Mesh of one wingbox side (see the module docstring).

    Attributes
    ----------
    xyz : (n, 3) m -- node positions.
    quads : (n_q, 4) node indices; quad_group, quad_part, quad_bay : (n_q,) int -- group
        (index into :data:`GROUPS`), cell (skins) or spar (webs) index, station bay
        (``k`` between stations k and k+1; ribs: the station).
    beams : (n_b, 2); beam_group, beam_part, beam_bay : (n_b,) ; beam_v : (n_b, 3)
        orientation vectors.
    spiders : list of (station k, independent node indices).
    sections : list of (station k, all node indices of the rib section).
    n_cells, n_spars : int; spar_index : (n_spars,) -- which BoxSection spars are used.
    stringer_count : (n_cells,) int -- stringers per cell per cover.
    spar_nodes : (K, n_spars, J) int -- the nodes of every rib section on the spar lines,
        front spar first, from the lower cap (j = 0) to the upper cap (j = J − 1).
    perimeters : list of (m,) int -- per station the nodes of the rib-section perimeter
        (skins and spars).
    """

    xyz: np.ndarray
    quads: np.ndarray
    quad_group: np.ndarray
    quad_part: np.ndarray
    quad_bay: np.ndarray
    beams: np.ndarray
    beam_group: np.ndarray
    beam_part: np.ndarray
    beam_bay: np.ndarray
    beam_v: np.ndarray
    spiders: list
    sections: list
    n_cells: int
    n_spars: int
    spar_index: np.ndarray
    stringer_count: np.ndarray
    grid_shape: tuple
    spar_nodes: np.ndarray | None = None   # (K, n_spars, J) rib-section nodes on the spars
    perimeters: list | None = None         # per station the rib-section perimeter nodes

    @property
    def n_nodes(self) -> int:
        return len(self.xyz)


class MeshError(ValueError):
    """An invalid wingbox mesh (inverted or degenerate elements); ``bays`` names them."""

    def __init__(self, message: str, bays=()) -> None:
        super().__init__(message)
        self.bays = tuple(int(b) for b in bays)


def check_quads(xyz, quads, group, bay, min_ratio: float = 0.05) -> None:
    """Refuse inverted and degenerate quadrilaterals: at each corner the cross product
    of the two edges must point along the element normal (the diagonals' cross product)
    and be at least ``min_ratio`` of the mean corner value (a corner Jacobian near zero
    or negative: a bow-tie or a folded element, whose stresses are meaningless).
    Raises :class:`MeshError` naming the groups and bays of the bad elements."""
    p = np.asarray(xyz, float)[np.asarray(quads)]                     # (n, 4, 3)
    n = np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
    e_next = np.roll(p, -1, axis=1) - p
    e_prev = np.roll(p, 1, axis=1) - p
    jac = np.einsum("nki,ni->nk", np.cross(e_next, e_prev), n)        # (n, 4)
    bad = np.any(jac <= min_ratio * np.abs(jac).mean(axis=1)[:, None], axis=1)
    if bad.any():
        which = sorted({(GROUPS[int(g)], int(b)) for g, b in zip(group[bad], bay[bad])})
        raise MeshError(f"{int(bad.sum())} inverted or degenerate shell elements "
                        f"(corner Jacobian below {min_ratio:g} of the element mean) in "
                        + ", ".join(f"{g} bay/station {b}" for g, b in which[:8])
                        + (" …" if len(which) > 8 else ""), [b for _, b in which])


def used_spars(surf) -> np.ndarray:
    """Indices of the spars meshed: all when every station has the same count, else the
    front and rear spar."""
    counts = {b.n_spars for b in surf.boxes}
    n = surf.boxes[0].n_spars
    return np.arange(n) if len(counts) == 1 else np.array([0, -1])


def wing_mesh(surf, span_elements: int = 2, web_elements: int = 2,
              elements_between_stringers: int = 1, stringer_pitch: float | None = None,
              spider_points: str = "corners") -> WingMesh:
    """Mesh of the wingbox of ``surf`` (a box-beam SurfaceGeometry), see the module doc."""
    if span_elements < 1 or web_elements < 1 or elements_between_stringers < 1:
        raise ValueError("wing_mesh: element counts must be at least 1")
    spars = used_spars(surf)
    boxes = surf.boxes
    K = len(boxes)
    ys = np.array([b.y[spars] for b in boxes])                  # (K, n_sp)
    zu = np.array([b.z_upper[spars] for b in boxes])
    zl = np.array([b.z_lower[spars] for b in boxes])
    n_sp = len(spars)
    n_cells = n_sp - 1
    pitch = float(surf.pitch[0, 0]) if stringer_pitch is None else float(stringer_pitch)
    width0 = np.diff(ys[0])
    n_str = np.maximum(np.rint(width0 / pitch).astype(int) - 1, 0)
    n_cw = (n_str + 1) * elements_between_stringers
    # chordwise fractions: line i lies in cell c at fraction f of the cell
    cell_of, frac, spar_col, stringer_line = [], [], [], []
    for c in range(n_cells):
        for q in range(n_cw[c]):
            cell_of.append(c)
            frac.append(q / n_cw[c])
            if q == 0:
                spar_col.append(len(cell_of) - 1)
            elif q % elements_between_stringers == 0:
                stringer_line.append(len(cell_of) - 1)
    cell_of.append(n_cells - 1)
    frac.append(1.0)
    spar_col.append(len(cell_of) - 1)
    cell_of, frac = np.array(cell_of), np.array(frac)
    I = len(cell_of)
    J = web_elements + 1
    S = (K - 1) * span_elements + 1
    # station grids (K, I, J, 3)
    yl = ys[:, cell_of] + frac * (ys[:, np.minimum(cell_of + 1, n_sp - 1)] - ys[:, cell_of])
    zui = zu[:, cell_of] + frac * (zu[:, np.minimum(cell_of + 1, n_sp - 1)] - zu[:, cell_of])
    zli = zl[:, cell_of] + frac * (zl[:, np.minimum(cell_of + 1, n_sp - 1)] - zl[:, cell_of])
    hj = np.linspace(0.0, 1.0, J)
    z = zli[:, :, None] + hj[None, None, :] * (zui - zli)[:, :, None]       # (K, I, J)
    e_sec = getattr(surf, "section_chord", surf.e_chord)       # the true section points
    G = (surf.ref[:, None, None, :] + yl[:, :, None, None] * e_sec[:, None, None, :]
         + z[..., None] * surf.e_normal[:, None, None, :])
    # span sections by linear interpolation between stations
    k_of = np.minimum(np.arange(S) // span_elements, K - 2)
    t = (np.arange(S) - k_of * span_elements) / span_elements
    P = G[k_of] * (1 - t)[:, None, None, None] + G[k_of + 1] * t[:, None, None, None]
    # which grid points exist
    need = np.zeros((S, I, J), bool)
    need[:, :, 0] = need[:, :, -1] = True
    need[:, spar_col, :] = True
    need[::span_elements, :, :] = True
    idx = -np.ones((S, I, J), int)
    idx[need] = np.arange(int(need.sum()))
    xyz = P[need]

    quads, qg, qp, qb = [], [], [], []

    def add_quads(nodes, group, part, bay):
        quads.append(nodes.reshape(-1, 4))
        m = len(quads[-1])
        qg.append(np.full(m, group))
        qp.append(np.broadcast_to(part, nodes.shape[:-1]).reshape(-1))
        qb.append(np.broadcast_to(bay, nodes.shape[:-1]).reshape(-1))

    s0, s1 = np.arange(S - 1), np.arange(1, S)
    i0, i1 = np.arange(I - 1), np.arange(1, I)
    bay_s = np.minimum(s0 // span_elements, K - 2)
    for j, g in ((J - 1, 0), (0, 1)):                         # upper, lower skin
        q = np.stack([idx[s0][:, i0, j], idx[s1][:, i0, j], idx[s1][:, i1, j],
                      idx[s0][:, i1, j]], axis=-1)             # (S-1, I-1, 4)
        add_quads(q, GROUPS.index("t_upper") if g == 0 else GROUPS.index("t_lower"),
                  cell_of[i0][None, :], bay_s[:, None])
    j0, j1 = np.arange(J - 1), np.arange(1, J)
    for p, i in enumerate(spar_col):                           # spar webs
        q = np.stack([idx[s0][:, i, j0], idx[s1][:, i, j0], idx[s1][:, i, j1],
                      idx[s0][:, i, j1]], axis=-1)             # (S-1, J-1, 4)
        add_quads(q, GROUPS.index("t_web"), p, bay_s[:, None])
    for k in range(K):                                         # rib webs
        s = k * span_elements
        q = np.stack([idx[s][i0][:, j0], idx[s][i1][:, j0], idx[s][i1][:, j1],
                      idx[s][i0][:, j1]], axis=-1)             # (I-1, J-1, 4)
        add_quads(q, GROUPS.index("rib"), cell_of[i0][:, None], k)
    quads = np.concatenate(quads)
    assert quads.min() >= 0
    check_quads(xyz, quads, np.concatenate(qg), np.concatenate(qb))

    beams, bg, bp, bb, bv = [], [], [], [], []
    w0, w1 = (1 - t[:-1, None]), t[:-1, None]
    normal_s = surf.e_normal[k_of[:-1]] * w0 + surf.e_normal[k_of[:-1] + 1] * w1
    chord_s = surf.e_chord[k_of[:-1]] * w0 + surf.e_chord[k_of[:-1] + 1] * w1
    for j, gs, gc in ((J - 1, "a_upper", "cap_upper"), (0, "a_lower", "cap_lower")):
        for i in stringer_line:
            beams.append(np.column_stack([idx[s0, i, j], idx[s1, i, j]]))
            bg.append(np.full(S - 1, GROUPS.index(gs)))
            bp.append(np.full(S - 1, cell_of[i]))
            bb.append(bay_s)
            bv.append(normal_s)
        for p, i in enumerate(spar_col):
            beams.append(np.column_stack([idx[s0, i, j], idx[s1, i, j]]))
            bg.append(np.full(S - 1, GROUPS.index(gc)))
            bp.append(np.full(S - 1, p))
            bb.append(bay_s)
            bv.append(chord_s)
    beams = np.concatenate(beams)

    spar_nodes = idx[::span_elements][:, spar_col, :]                # (K, n_sp, J)
    spiders, sections, perimeters = [], [], []
    per = np.zeros((I, J), bool)
    per[:, 0] = per[:, -1] = True
    per[spar_col, :] = True
    for k in range(K):
        s = k * span_elements
        sec = idx[s][idx[s] >= 0]
        perimeters.append(idx[s][per])
        if spider_points == "corners":
            ind = np.array([idx[s, i, j] for i in spar_col for j in (0, J - 1)])
        elif spider_points == "perimeter":
            ind = idx[s][per]
        else:
            raise ValueError(f"spider_points {spider_points!r}: expected 'corners' or "
                             "'perimeter'")
        spiders.append((k, ind))
        sections.append((k, np.unique(sec)))
    return WingMesh(xyz, quads, np.concatenate(qg), np.concatenate(qp).astype(int),
                    np.concatenate(qb).astype(int), beams, np.concatenate(bg),
                    np.concatenate(bp).astype(int), np.concatenate(bb).astype(int),
                    np.concatenate(bv), spiders, sections, n_cells, n_sp, spars,
                    n_str, (S, I, J), spar_nodes, perimeters)
