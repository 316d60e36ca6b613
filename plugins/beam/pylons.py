"""Engine pylons: the pylon–wing connection of the structural models (option ``pylons``).

With ``pylons: beam`` every wing-mounted engine (the CPACS engines, each with its mirror
image when it has ``symmetry: x-z-plane``; ``pylon_engines`` where the file has none)
gets

* an **engine node** at the engine position (an a-set node, component ``pylon``, child of
  the wing station node at the engine's CS eta in the LRA tree, so that the cut loads of
  the wing inboard of the engine include it and the mass model — which lumps a point mass
  onto the nearest LRA node — puts the engine mass on it, at zero offset);
* an **attachment point** on the wing box at that station: the midpoint of the
  front-spar and rear-spar lower-cap points of the station's box section (box-beam: a
  g-set node tied to the station's LRA node by an RBE2, eliminated in ``T_ga``;
  shell-wingbox: tied to those cap nodes of the rib section, :mod:`plugins.shell_wingbox
  .connections`);
* a **pylon beam** from the engine node to the attachment point: one massless
  Euler–Bernoulli beam (the pylon's mass is part of the engine item of the mass model,
  "engines with nacelles and pylons"), local axes as CBAR with the orientation vector
  v = aircraft z, so ``e2`` lies in the vertical plane through the pylon axis:
  ``EI_z`` governs the vertical (pitch) and ``EI_y`` the lateral (yaw) deflection of the
  engine. One straight beam is an idealisation of the pylon box with its forward and
  aft engine mounts and its spigot/diagonal-brace wing fittings.

Stiffness (``pylon_stiffness``):

* ``frequency`` (default): the engine, a point mass ``m = pylon_engine_mass`` at the free
  end of the pylon clamped at the attachment (a rigid wing), has its pitch and yaw
  frequencies at ``pylon_frequencies`` = (f_pitch, f_yaw). For a massless cantilever of
  length L with a tip mass, k = 3 EI / L³ and ω² = k / m (Euler–Bernoulli; e.g.
  Przemieniecki, Theory of Matrix Structural Analysis, 1968, eq. 5.116 with Φ = 0), so

      EI_z = m (2π f_pitch)² L³ / 3 ,   EI_y = m (2π f_yaw)² L³ / 3 ,
      EA = m (2π f_axial)² L  with f_axial = pylon_axial_factor · max(f_pitch, f_yaw),
      GJ = 0.5625 min(EI_y, EI_z)

  (GJ/EI of a square thin-walled aluminium box: J = 1.5 I, G/E = 0.375). On the flexible
  wing the coupled engine modes lie somewhat below these values (the wing's bending and
  torsion at the engine station in series with the pylon).
* ``properties``: ``pylon_properties`` = (EA [N], EI_y [N·m²], EI_z [N·m²], GJ [N·m²]).

Default frequencies f_pitch = 3.0 Hz, f_yaw = 2.5 Hz and m = 3600 kg: an assumption of
the order of the engine/pylon frequencies of underwing turbofan installations (a few Hz,
below the first wing bending with engines and fuel), not data of a specific aircraft —
replace them with the programme's values. The mass is the engine item of the D150 demo
configs (0.24 × (OEM − structure) / 2 with the box-beam structure).
Engines that are not on the main wing (fuselage-mounted) stay mass points.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from loadsfw.errors import InputError
from loadsfw.fe.beam import BeamSections

#: G/E · J/I of a square thin-walled aluminium box (G/E = 0.375, J = 1.5 I)
_GJ_PER_EI = 0.5625
COMPONENT = "pylon"


@dataclasses.dataclass(frozen=True, eq=False)
class Pylons:
    """The pylons of one aircraft (box-beam g-set numbering).

    Attributes
    ----------
    uid : (n,) engine uIDs (``<uid>_mirror`` for a mirror image).
    engine, attach, station : (n,) int -- g-node indices of the engine node, the
        attachment node and the wing station node (the LRA parent of the engine node).
    surface, k : (n,) int -- the surface (index into the surfaces) and station index.
    side : (n,) str -- ``r`` or ``l``.
    v : (n, 3) -- orientation vectors (aircraft z).
    sections : BeamSections (n,) -- massless pylon beams, engine node → attachment.
    """

    uid: tuple
    engine: np.ndarray
    attach: np.ndarray
    station: np.ndarray
    surface: np.ndarray
    k: np.ndarray
    side: tuple
    v: np.ndarray
    sections: BeamSections

    @property
    def conn(self) -> np.ndarray:
        """(n, 2) g-node indices of the pylon beams (engine, attachment)."""
        return np.column_stack([self.engine, self.attach])

    def __len__(self) -> int:
        return len(self.engine)


def engine_installations(ac, o) -> list:
    """The engines a pylon is built for: the aircraft's engines, or (when it has none)
    ``o.pylon_engines`` positions as engines with a mirror image."""
    if ac.engines:
        return list(ac.engines)
    from loadsfw.contracts.aircraft import Engine
    out = []
    for i, p in enumerate(o.pylon_engines):
        if len(p) != 3:
            raise InputError(f"pylon_engines[{i}]: expected [x, y, z] in m, got {list(p)}",
                             place="structure.options.pylon_engines")
        out.append(Engine(f"pylon_engine_{i + 1}", f"engine {i + 1}", None, None,
                          np.asarray(p, float), np.zeros(3), "x-z-plane"))
    return out


def attachment_point(surf, k: int) -> np.ndarray:
    """Midpoint of the front-spar and rear-spar lower-cap points of station ``k`` of
    ``surf`` (a :class:`.geometry.SurfaceGeometry`), right side."""
    box = surf.boxes[k]
    y = 0.5 * (box.y[0] + box.y[-1])
    z = 0.5 * (box.z_lower[0] + box.z_lower[-1])
    return surf.ref[k] + y * surf.e_chord[k] + z * surf.e_normal[k]


def pylon_sections(length, o) -> BeamSections:
    """Massless Euler–Bernoulli sections of pylons of ``length`` (n,) m (module doc)."""
    L = np.asarray(length, float)
    if o.pylon_stiffness == "properties":
        p = tuple(o.pylon_properties)
        if len(p) != 4 or not all(np.isfinite(p)) or min(p) <= 0:
            raise InputError(f"pylon_properties: expected four positive numbers (EA [N], "
                             f"EI_y, EI_z, GJ [N·m²]), got {list(p)}",
                             place="structure.options.pylon_properties")
        EA, EIy, EIz, GJ = (np.full(len(L), float(x)) for x in p)
    else:
        f = tuple(o.pylon_frequencies)
        if len(f) != 2 or min(f) <= 0:
            raise InputError(f"pylon_frequencies: expected (pitch, yaw) in Hz, both > 0, "
                             f"got {list(f)}", place="structure.options.pylon_frequencies")
        m = float(o.pylon_engine_mass)
        w_p, w_y = 2 * np.pi * f[0], 2 * np.pi * f[1]
        EIz = m * w_p ** 2 * L ** 3 / 3.0
        EIy = m * w_y ** 2 * L ** 3 / 3.0
        EA = m * (2 * np.pi * o.pylon_axial_factor * max(f)) ** 2 * L
        GJ = _GJ_PER_EI * np.minimum(EIy, EIz)
    return BeamSections(EA=EA, GJ=GJ, EI_y=EIy, EI_z=EIz)


def add_pylons(ac, o, surfaces, surf_nodes, engines, xyz: list, ids: list, cnode: list):
    """Append the engine and attachment nodes of the wing-mounted ``engines`` [(engine,
    surface index, CS eta)] to the g-set lists ``xyz``, ``ids``, ``cnode`` (in place).

    Returns
    -------
    Pylons, and the rigid links [(station node, attachment node)].
    """
    base = (2 + 2 * len(surfaces)) * 1000
    rows = []
    for e, j, eta in engines:
        s = surfaces[j]
        k = int(np.argmin(np.abs(s.eta - eta)))
        if k == 0:
            raise InputError(f"engine {e.uid!r} lies at the root station of {s.label!r}: "
                             "a pylon needs an outboard wing station", file=ac.source)
        p = np.asarray(e.position, float)
        sides = ["l" if p[1] < 0 else "r"]
        if e.symmetry == "x-z-plane" and s.symmetric:
            sides.append("r" if sides[0] == "l" else "l")
        for side in sides:
            if side not in surf_nodes[s.label]:
                raise InputError(f"engine {e.uid!r}: surface {s.label!r} has no "
                                 f"{'left' if side == 'l' else 'right'} side",
                                 file=ac.source)
            mir = np.array([1.0, -1.0 if side == "l" else 1.0, 1.0])
            pe = np.array([p[0], abs(p[1]), p[2]]) * mir
            pa = attachment_point(s, k) * mir
            name = e.uid if side == sides[0] else f"{e.uid}_mirror"
            rows.append((name, pe, pa, surf_nodes[s.label][side][k], j, k, side))
    n = len(rows)
    eng, att = [], []
    for i, (_, pe, _, _, _, _, _) in enumerate(rows):
        xyz.append(pe)
        ids.append(base + 1 + i)
        cnode.append(COMPONENT)
        eng.append(len(xyz) - 1)
    for i, (_, _, pa, _, _, _, _) in enumerate(rows):
        xyz.append(pa)
        ids.append(base + 501 + i)
        cnode.append(COMPONENT)
        att.append(len(xyz) - 1)
    if n > 499:
        raise InputError(f"{n} pylons: at most 499 are supported", file=ac.source)
    pe = np.array([r[1] for r in rows]).reshape(-1, 3)
    pa = np.array([r[2] for r in rows]).reshape(-1, 3)
    L = np.linalg.norm(pa - pe, axis=1)
    if np.any(L < 1e-3):
        raise InputError("an engine position coincides with its pylon attachment point on "
                         "the wing box", file=ac.source)
    e1 = (pa - pe) / L[:, None]
    v = np.tile([0.0, 0.0, 1.0], (n, 1))
    vert = np.abs(e1[:, 2]) > 0.9                   # a vertical pylon: v = aircraft x
    v[vert] = [1.0, 0.0, 0.0]
    pyl = Pylons(tuple(r[0] for r in rows), np.array(eng, int), np.array(att, int),
                 np.array([r[3] for r in rows], int), np.array([r[4] for r in rows], int),
                 np.array([r[5] for r in rows], int), tuple(r[6] for r in rows), v,
                 pylon_sections(L, o))
    links = [(int(st), int(a)) for st, a in zip(pyl.station, pyl.attach)]
    return pyl, links


def no_pylons() -> Pylons:
    z = np.zeros(0, int)
    return Pylons((), z, z, z, z, z, (), np.zeros((0, 3)),
                  BeamSections(EA=np.zeros(0), GJ=np.zeros(0), EI_y=np.zeros(0),
                               EI_z=np.zeros(0)))
