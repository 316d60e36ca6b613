"""Geometry of the box-beam model: stations, wingbox sections and the loads reference axis.

Per lifting surface, each of its component segments (a wing without one gets a default
one over all its segments, with default spars at ``default_spar_xsi``):

* **stations** at component-segment eta: the element etas (planform kinks) plus either
  ``stations_per_surface`` uniform etas or the rib stations, plus engine / landing-gear
  attachment stations on that surface;
* at each station the **box**: the spars that reach it (CS xsi by ``spar_xsi``), the
  airfoil upper/lower heights at the spars along the chord-face normal, skin, web,
  stringer and cap thicknesses/areas and materials from CPACS (defaults from the options
  where the file has none). The section plane is spanned by the chord direction made
  perpendicular to the local beam axis and the chord-face normal (the streamwise
  iso-eta cut projected normal to the axis, so swept boxes get their normal width);
* the CPACS **ribs** as masses (ρ t × rib length × local box height) lumped at the
  nearest station node (not sizing variables, no stiffness in the beam);
* the **node** at the section's shear centre for the initial sizing, placed on the
  station's iso-eta chord line (so a station stays at its span position) and lifted
  along the normal; the LRA is fixed geometry, later sizings change the section
  properties, not the axis.

The fuselage: nodes along its reference axis (element centres) at ``fuselage_nodes``
uniform stations plus the x of every attachment (surface roots, engines, gears); its
sections are the element profile curves as closed shells of equivalent thickness.
"""
from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from loadsfw.errors import InputError
from loadsfw.sections import BoxMaterials, BoxSection, Material

DEFAULT_ALUMINIUM = Material(E=72.0e9, G=27.0e9, rho=2800.0)   # 2024-T3 class


@dataclasses.dataclass(frozen=True, eq=False)
class SurfaceGeometry:
    """Stations of one lifting surface (modelled half).

    Attributes
    ----------
    component : str -- the component the surface's mass and LRA nodes belong to.
    label : str -- unique name of this surface's sizing variables (the component, or
        ``wing.cs2`` for a further component segment of the same wing).
    wing_uid : str
    symmetric : bool -- a mirror image in the x-z plane exists.
    eta : (n,) CS eta of the stations.
    ref : (n, 3) m -- front-spar point on the chord face (section origin).
    e_chord, e_normal : (n, 3) -- section axes (aft chordwise ⟂ axis, upper normal).
    boxes : tuple[BoxSection, ...] -- initial sizing (from CPACS / options).
    nodes : (n, 3) m -- LRA nodes (shear centre of the initial boxes).
    sc : (n, 2) m -- shear centre in section coordinates.
    pitch : (n, 2) m -- upper / lower stringer pitch (the sizing variable is the stringer
        area; the box carries it smeared as area / pitch).
    ribs : (k, 2) -- CS eta (mid of the rib line) and mass [kg] of each CPACS rib
        (ρ t × rib length × local box height), one side.
    e_iso : (n, 3) -- the iso-eta chord line, scaled so that ``e_iso · e_chord = 1``: the
        section point of coordinates (y, z) lies in the CPACS geometry at ``ref + y e_iso
        + z e_normal`` (the box-beam section is its projection on the plane ⟂ the axis;
        the shell wing box is meshed on these true points). None: ``e_chord``.
    """

    component: str
    label: str
    wing_uid: str
    symmetric: bool
    eta: np.ndarray
    ref: np.ndarray
    e_chord: np.ndarray
    e_normal: np.ndarray
    boxes: tuple
    nodes: np.ndarray
    sc: np.ndarray
    pitch: np.ndarray
    ribs: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 2)))
    e_iso: np.ndarray | None = None

    @property
    def section_chord(self) -> np.ndarray:
        """(n, 3): ``e_iso`` where known, else ``e_chord``."""
        return self.e_chord if self.e_iso is None else self.e_iso


@dataclasses.dataclass(frozen=True, eq=False)
class FuselageGeometry:
    """Stations of the fuselage: nodes (n, 3), section polygons (relative to the node,
    (y, z) in m) and the names of the attachments at each node ('' if none)."""

    uid: str
    nodes: np.ndarray
    polygons: tuple
    attachments: tuple


def _material(aircraft, uid, default: Material, missing: str = "error") -> Material:
    if uid is None:
        return default
    try:
        m = aircraft.material(uid)
    except KeyError:
        if missing == "default":
            warnings.warn(f"material {uid!r} is referenced but not defined: box-beam uses "
                          f"E {default.E:.3g} Pa, G {default.G:.3g} Pa, ρ {default.rho:g} "
                          "kg/m³", stacklevel=3)
            return default
        raise InputError(f"material {uid!r} is referenced but not defined (option "
                         "missing_material: default uses aluminium instead)",
                         file=aircraft.source, place="materials") from None
    if m.orthotropic:
        warnings.warn(f"material {uid!r} is orthotropic: box-beam uses its fibre-direction "
                      "E and in-plane G as an equivalent isotropic sheet", stacklevel=3)
    return Material(E=float(m.e), G=float(m.g), rho=float(m.rho))


def _thickness(assign, default: float) -> float:
    t = float("nan") if assign is None else float(assign.thickness)
    return default if not np.isfinite(t) or t <= 0 else t


def surface_component_names(aircraft) -> list[str]:
    """Component names of the lifting surfaces: the main wing ``wing``; a surface
    without symmetry and spanning along z ``vtp``; other symmetric surfaces behind the
    main wing ``htp``, ahead ``canard``; repeats get a number (``htp2``)."""
    main = aircraft.main_wing
    names, used = [], {}
    for w in aircraft.wings:
        if w is main:
            base = "wing"
        elif w.axes()[0] == 2 or (w.symmetry is None and w.span() > 0
                                  and w.axes()[0] != 1):
            base = "vtp"
        else:
            xm = main.root_le()[0] if main is not None else 0.0
            base = "htp" if w.root_le()[0] > xm else "canard"
        used[base] = used.get(base, 0) + 1
        names.append(base if used[base] == 1 else f"{base}{used[base]}")
    return names


def station_etas(cs, n: int, mode: str, extra=()) -> np.ndarray:
    """Station etas: element etas ∪ (uniform | rib) etas ∪ extra, merged closer than
    a quarter of the uniform spacing (element and extra etas win)."""
    fixed = np.unique(np.concatenate([np.asarray(cs.element_etas, float),
                                      np.asarray(extra, float)]))
    if mode == "ribs" and len(cs.ribs):
        xs = 0.5 * (0.2 + 0.6)
        cand = []
        for r in cs.ribs:
            try:
                cand.append(cs.rib_eta(r.definition_uid, r.number, xs))
            except ValueError:
                continue
        cand = np.asarray(cand, float)
    else:
        cand = np.linspace(0.0, 1.0, max(int(n), 2))
    tol = 0.25 / max(int(n) - 1, 1)
    keep = [c for c in cand if np.min(np.abs(fixed - c)) > tol]
    return np.unique(np.clip(np.concatenate([fixed, keep]), 0.0, 1.0))


def spars_at(cs, eta: float, default_xsi) -> tuple[np.ndarray, list]:
    """(CS xsi of the spars of ``cs`` that reach CS ``eta``, sorted front to rear; their
    spar objects); fewer than two: ``default_xsi`` with None as the spars."""
    xs, spars = [], []
    for s in cs.spars:
        try:
            xs.append(cs.spar_xsi(s.uid, eta))
            spars.append(s)
        except ValueError:
            continue
    if len(xs) < 2:
        return np.asarray(default_xsi, float), [None] * len(default_xsi)
    order = np.argsort(xs)
    return np.asarray(xs)[order], [spars[i] for i in order]


def bending_estimate(span_pos, lift: float) -> tuple[np.ndarray, np.ndarray]:
    """Shear force and bending moment along a cantilevered surface under an elliptic
    lift distribution of total ``lift`` [N] (one side).

    Parameters
    ----------
    span_pos : (n,) m -- arc length of the stations from the root (increasing).

    Returns
    -------
    V, M : (n,) N, N·m -- outboard shear and moment at each station.
    """
    Ls = float(span_pos[-1])
    xi = np.linspace(0.0, Ls, 2001)
    w = np.sqrt(np.clip(1.0 - (xi / Ls) ** 2, 0.0, None))
    w *= lift / np.trapezoid(w, xi)
    V = np.array([np.trapezoid(w[xi >= s0], xi[xi >= s0]) for s0 in span_pos])
    M = np.array([np.trapezoid(w[xi >= s0] * (xi[xi >= s0] - s0), xi[xi >= s0])
                  for s0 in span_pos])
    return V, M


def default_component_segment(wing):
    """A component segment over all segments of a wing without one (no spars, shells
    or ribs: the options' defaults apply). Element etas: cumulative distance of the
    50 %-chord points, as TiGL."""
    from loadsfw.contracts.aircraft import ComponentSegment
    segs = tuple(wing.segments)
    if not segs:
        raise InputError(f"wing {wing.uid!r} has no segments", place=f"wing {wing.uid}")
    pts = [segs[0].inner.chord_point(0.5)] + [sg.outer.chord_point(0.5) for sg in segs]
    d = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    return ComponentSegment(f"{wing.uid}:default", wing.name, wing.uid, segs, d / d[-1])


def surface_geometry(aircraft, wing, component: str, opts, extra_etas=(),
                     lift: float | None = None, cs=None, label: str | None = None
                     ) -> SurfaceGeometry:
    """Stations, boxes and LRA nodes of one lifting surface (see module docstring).

    ``cs`` is the component segment to model (default: a component segment over all
    segments with default spars, :func:`default_component_segment`); ``label`` names
    its sizing variables (default ``component``).

    With ``lift`` [N, ultimate, one side] the skins and webs are raised to the
    thickness that carries the elliptic-lift bending moment and shear at the allowables
    ``opts.sizing_stress`` / ``opts.sizing_shear`` (:func:`bending_estimate`; skins and
    smeared stringers of both covers as the flanges of the box: ``t = M/(σ h b) − a``,
    webs ``t = V/(τ Σ h)``): an initial sizing, not a sizing.
    """
    if cs is None:
        cs = default_component_segment(wing)
    etas = station_etas(cs, opts.stations_per_surface, opts.stations, extra_etas)
    default_mat = DEFAULT_ALUMINIUM
    miss = opts.missing_material
    # first pass: spar xsi and the mid-box chord-face line → axis tangent
    spar_x, spar_objs, mids = [], [], []
    for e in etas:
        xs, objs = spars_at(cs, float(e), opts.default_spar_xsi)
        spar_x.append(xs)
        spar_objs.append(objs)
        mids.append(cs.point(float(e), 0.5 * (xs[0] + xs[-1])))
    mids = np.array(mids)
    tang = np.gradient(mids, axis=0)
    tang /= np.linalg.norm(tang, axis=1)[:, None]
    if lift is not None:
        span_pos = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(mids, axis=0),
                                                                   axis=1))])
        V_req, M_req = bending_estimate(span_pos, lift)
    refs, ec, en, eiso, boxes, nodes, scs, pitches = [], [], [], [], [], [], [], []
    for k, e in enumerate(etas):
        e = float(e)
        xs, objs = spar_x[k], spar_objs[k]
        le, te = cs.iso_eta_line(e)
        c = te - le
        t = tang[k]
        c = c - (c @ t) * t
        c /= np.linalg.norm(c)
        i_seg, seg_eta, _ = cs.to_segment(e, 0.5 * (xs[0] + xs[-1]))
        seg = cs.segments[i_seg]
        nf = seg.chord_normal(seg_eta, 0.5 * (xs[0] + xs[-1]))
        n = np.cross(t, c)
        if n @ nf < 0:
            n = -n
        pts = cs.point(np.full(len(xs), e), xs)
        up = np.array([seg.surface_point(seg_eta, x, "upper") for x in xs])
        lo = np.array([seg.surface_point(seg_eta, x, "lower") for x in xs])
        zu, zl = (up - pts) @ n, (lo - pts) @ n
        if np.mean(zu - zl) < 0:          # the "upper" side lies on the other side of n
            n, zu, zl = -n, -zu, -zl
        ref = pts[0]
        y = (pts - ref) @ c
        # materials and thicknesses from CPACS, defaults where the file has none
        xm = 0.5 * (xs[:-1] + xs[1:])
        shells = {"upper": cs.upper_shell, "lower": cs.lower_shell}
        t_sk, a_st, mats, pitch = {}, {}, {}, {}
        for side, sh in shells.items():
            assigns = [None if sh is None else sh.material_at(e, float(x)) for x in xm]
            t_sk[side] = np.array([_thickness(a, opts.skin_thickness) for a in assigns])
            if opts.override_thickness:
                t_sk[side][:] = opts.skin_thickness
            mats[side] = _material(aircraft, None if assigns[0] is None else
                                   assigns[0].material_uid, default_mat, miss)
            st = None if sh is None else sh.stringer
            if st is not None and st.pitch > 0:
                area = st.area if np.isfinite(st.area) and st.area > 0 else opts.stringer_area
                a_st[side] = np.full(len(xm), area / st.pitch)
                pitch[side] = float(st.pitch)
                mats[side + "_str"] = (_material(aircraft, st.material.material_uid, mats[side], miss)
                                       if st.material is not None else mats[side])
            else:
                a_st[side] = np.full(len(xm), opts.stringer_area / opts.stringer_pitch)
                pitch[side] = float(opts.stringer_pitch)
                mats[side + "_str"] = mats[side]
        t_web = np.array([_thickness(None if s is None else s.web, opts.web_thickness)
                          for s in objs])
        if opts.override_thickness:
            t_web[:] = opts.web_thickness
        caps = np.array([[opts.cap_area if s is None or not np.isfinite(s.cap_areas[j])
                          else float(s.cap_areas[j]) for j in range(2)] for s in objs])
        web_mat = _material(aircraft, next((s.web.material_uid for s in objs if s is not None),
                                           None), default_mat, miss)
        if lift is not None:
            h = float(np.mean(zu - zl))
            b = float(y[-1] - y[0])
            t_req = M_req[k] / (opts.sizing_stress * h * b)
            for side in ("upper", "lower"):
                t_sk[side] = np.maximum(t_sk[side], t_req - a_st[side])
            t_web = np.maximum(t_web, V_req[k] / (opts.sizing_shear * np.sum(zu - zl)))
        bm = BoxMaterials(skin_upper=mats["upper"], skin_lower=mats["lower"], web=web_mat,
                          stringer=mats["upper_str"], cap=web_mat)
        try:
            box = BoxSection(y, zu, zl, t_sk["upper"], t_sk["lower"], t_web, a_st["upper"],
                             a_st["lower"], caps[:, 0], caps[:, 1], bm)
        except ValueError as exc:
            raise InputError(f"no wingbox at CS eta {e:.4f} (spars at xsi "
                             f"{np.round(xs, 4).tolist()}): {exc}", file=aircraft.source,
                             place=f"wing {wing.uid}, componentSegment {cs.uid}") from None
        sc = box.thin_walled().shear_centre(opts.shear_centre_pieces)
        refs.append(ref)
        ec.append(c)
        en.append(n)
        boxes.append(box)
        scs.append(sc)
        pitches.append([pitch["upper"], pitch["lower"]])
        # the node on the iso-eta chord line whose projection on e_chord is y_sc (the
        # section coordinates are projections of iso-eta points), lifted by z_sc
        c_iso = (te - le) / np.linalg.norm(te - le)
        eiso.append(c_iso / (c_iso @ c))
        nodes.append(ref + sc[0] * eiso[-1] + sc[1] * n)
    heights = np.array([np.mean(b.z_upper - b.z_lower) for b in boxes])
    ribs = []
    if opts.include_ribs:
        for r in cs.ribs:
            e_mid = 0.5 * (float(r.start_eta_xsi[0]) + float(r.end_eta_xsi[0]))
            length = float(np.linalg.norm(np.asarray(r.end) - np.asarray(r.start)))
            t = _thickness(r.material, opts.rib_thickness)
            rho = _material(aircraft, r.material.material_uid, default_mat, miss).rho
            ribs.append((e_mid, rho * t * length * float(np.interp(e_mid, etas, heights))))
    return SurfaceGeometry(component, label or component, wing.uid,
                           wing.symmetry == "x-z-plane", etas,
                           np.array(refs), np.array(ec), np.array(en), tuple(boxes),
                           np.array(nodes), np.array(scs), np.array(pitches),
                           np.array(ribs, float).reshape(-1, 2), np.array(eiso))


def fuselage_geometry(fus, attach_x: dict[str, float], opts) -> FuselageGeometry:
    """Fuselage nodes along the element-centre chain and their shell polygons."""
    ax = fus.reference_axis
    if len(ax) < 2:
        raise InputError(f"fuselage {fus.uid!r} has fewer than two sections")
    x0, x1 = ax[0, 0], ax[-1, 0]
    xs = list(np.linspace(x0, x1, max(int(opts.fuselage_nodes), 2)))
    spacing = (x1 - x0) / max(int(opts.fuselage_nodes) - 1, 1)
    names = [""] * len(xs)
    for name, xa in sorted(attach_x.items(), key=lambda kv: kv[1]):
        xa = float(np.clip(xa, x0, x1))
        d = np.abs(np.asarray(xs) - xa)
        k = int(np.argmin(d))
        if d[k] < 0.3 * spacing and names[k] == "":
            xs[k], names[k] = xa, name
        elif d[k] < 1e-6:
            names[k] = names[k] + "," + name
        else:
            xs.append(xa)
            names.append(name)
    order = np.argsort(xs)
    xs = np.asarray(xs)[order]
    names = tuple(names[i] for i in order)
    nodes = np.column_stack([xs, np.interp(xs, ax[:, 0], ax[:, 1]),
                             np.interp(xs, ax[:, 0], ax[:, 2])])
    polys = []
    chain = fus.chain
    cx = np.array([el.centre[0] for el in chain])
    d_max = max(max(el.width, el.height) for el in chain)
    d_min = opts.fuselage_min_diameter_ratio * d_max
    a = np.linspace(0, 2 * np.pi, opts.fuselage_polygon_points, endpoint=False)
    for p in nodes:
        el = chain[int(np.argmin(np.abs(cx - p[0])))]
        curve = el.curve[:-1] if np.allclose(el.curve[0], el.curve[-1]) else el.curve
        step = max(1, len(curve) // opts.fuselage_polygon_points)
        poly = curve[::step, 1:] - el.centre[1:]
        size = max(el.width, el.height)
        if size < d_min or len(poly) < 3:
            # nose and tail cones: a circle of the minimum diameter (a point section
            # would make the end elements a mechanism)
            poly = 0.5 * d_min * np.column_stack([np.cos(a), np.sin(a)])
        polys.append(poly)
    return FuselageGeometry(fus.uid, nodes, tuple(polys), names)
