"""The ``standard`` MassModel: structure + secondary masses + payload + fuel → mass cases.

The structural mass is the FE model's (``fe.M_aa``). The non-structural part of the
operating empty mass, OEM − structure, is distributed by the ``secondary`` items; payload
(up to MZFM − OEM) goes into the cabin zone; fuel into the wing tanks in the fill
sequence. Every non-structural mass is a point cloud lumped onto the nearest LRA node
with its rigid offset (:mod:`.lumping`), so each mass case's total mass, CG and inertia are
those of its parts to round-off. Mass, CG and inertia are then taken from the assembled
a-set matrix by the rigid-body (GPWG) projection, which the tests compare with hand sums.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from loadsfw.contracts import MassCase, MassModel
from loadsfw.errors import InputError
from loadsfw.fe.mass import mass_properties

from .distribution import (cabin_loading, cabin_window, node_line_cloud, place_payload,
                           polyline_points)
from .fuel import distribute_fuel, fill_order, tank_fuel_cloud, tanks_of
from .lumping import lumped_mass_matrix, nearest_nodes
from .options import StandardMassOptions

SRC = "masses.options"


class StandardMassModel(MassModel):
    """Structure + secondary masses + payload + fuel, lumped exactly onto the LRA."""

    name = "standard"
    Options = StandardMassOptions

    # ------------------------------------------------------------------ pieces
    def _design(self, ac):
        dm = getattr(ac, "design_masses", None)
        if dm is None:
            raise InputError("the aircraft has no design masses (mtom, mzfm, mlm, oem); give "
                             "them under aircraft.design_masses in the config")
        return dm

    def _fuselage_axis(self, ac) -> np.ndarray:
        if not ac.fuselages:
            raise InputError("the standard mass model needs a fuselage for the payload "
                             "and the fuselage items")
        fus = max(ac.fuselages, key=lambda f: f.length())
        return np.asarray(fus.reference_axis, float)

    def _nodes(self, fe, component: str | None) -> np.ndarray:
        comp = np.array(fe.lra.component)
        if component is None:   # any node of the aircraft's LRA (not extra retained nodes)
            return _carrier_nodes(fe)
        idx = np.nonzero(comp == component)[0]
        if len(idx) == 0:
            raise InputError(f"the structural model has no component {component!r}; "
                             f"components: {sorted(set(comp))}", place=SRC)
        return idx

    def secondary_clouds(self, ac, fe, nonstructural: float):
        """[(name, points, masses, candidate nodes)] of the secondary items."""
        out = []
        axis = None
        for k, item in enumerate(self.options.secondary):
            place = f"{SRC}.secondary[{k}] ({item.name})"
            mass = item.mass if item.mass is not None else item.fraction * nonstructural
            cand = self._nodes(fe, item.attach_to)
            if item.at == "engines":
                pos = _positions(ac.engines, place, "engines")
            elif item.at in ("main_gear", "nose_gear"):
                kind = item.at.split("_")[0]
                pos = _positions([g for g in ac.landing_gear if g.kind == kind], place,
                                 f"{kind} landing gear")
            elif item.at == "point":
                pos = np.array([item.position], float)
                if item.mirror:
                    pos = np.vstack([pos, pos * [1.0, -1.0, 1.0]])
            elif item.at == "fuselage":
                axis = self._fuselage_axis(ac) if axis is None else axis
                pts, w = polyline_points(axis, item.start, item.end,
                                         self.options.points_per_metre)
                cand = self._nodes(fe, item.attach_to or "fuselage")
                out.append((item.name, pts, w * mass, cand))
                continue
            else:                                   # distributed along a surface's nodes
                nodes = self._nodes(fe, item.at)
                pts, m = node_line_cloud(fe.lra.xyz, nodes, mass)
                out.append((item.name, pts, m, nodes))
                continue
            out.append((item.name, pos, np.full(len(pos), mass / len(pos)), cand))
        return out

    def file_mass_clouds(self, ac, fe):
        """The file's non-structural massDescriptions as point masses with inertia.

        CPACS gives Jxx, Jyy, Jzz, Jxy, Jxz, Jyz about the item's CoG; the products are
        taken as the integrals ∫xy dm, so the tensor's off-diagonal terms are −Jxy etc."""
        out = []
        for item in getattr(ac, "mass_items", ()):
            if "mStructure" in item.path or not np.isfinite(item.mass) or item.mass <= 0:
                continue
            if not np.all(np.isfinite(item.cog)):
                raise InputError(f"massDescription {item.uid!r} ({item.path}) has no CoG "
                                 f"location; give it one or set file_masses: false",
                                 place=f"{SRC}.file_masses")
            J = np.zeros((3, 3))
            if np.all(np.isfinite(item.inertia)):
                jxx, jyy, jzz, jxy, jxz, jyz = item.inertia
                J = np.array([[jxx, -jxy, -jxz], [-jxy, jyy, -jyz], [-jxz, -jyz, jzz]])
            out.append((item.name or item.uid, np.asarray(item.cog, float).reshape(1, 3),
                        np.array([item.mass]), _carrier_nodes(fe), J[None]))
        return out

    def _matrix(self, fe, clouds) -> sp.csr_array:
        xyz = fe.lra.xyz
        M = sp.csr_array(fe.M_aa.shape)
        for cloud in clouds:
            _, pts, m, cand = cloud[:4]
            if len(m) == 0:
                continue
            nodes = nearest_nodes(xyz, cand, pts)
            M = M + lumped_mass_matrix(xyz, nodes, pts, m, cloud[4] if len(cloud) > 4 else None)
        return M

    # ------------------------------------------------------------------ the cases
    def mass_cases(self, aircraft, fe) -> list[MassCase]:
        opts = self.options
        dm = self._design(aircraft)
        structure = fe.structural_mass
        nonstructural = dm.oem - structure
        if nonstructural < 0:
            raise InputError(f"the structural mass {structure:.1f} kg exceeds the operating "
                             f"empty mass {dm.oem:.1f} kg")
        from_file = self.file_mass_clouds(aircraft, fe) if opts.file_masses else []
        in_file = sum(float(c[2].sum()) for c in from_file)
        rest = nonstructural - in_file
        if rest < -1e-6 * dm.oem:
            raise InputError(f"the non-structural massDescriptions of the aircraft file add up "
                             f"to {in_file:.1f} kg, more than OEM − structure = "
                             f"{nonstructural:.1f} kg")
        fixed = [item.mass for item in opts.secondary if item.mass is not None]
        fractions = sum(item.fraction for item in opts.secondary if item.fraction is not None)
        secondary_total = sum(fixed) + fractions * rest
        if abs(secondary_total - rest) > 1e-6 * dm.oem:
            what = "OEM − structure" + (" − the file's mass items" if from_file else "")
            raise InputError(f"the secondary masses add up to {secondary_total:.1f} kg, but "
                             f"{what} is {rest:.1f} kg: adjust the masses or fractions",
                             place=f"{SRC}.secondary")
        sec = from_file + self.secondary_clouds(aircraft, fe, rest)
        mac = aircraft.main_wing.mac() if aircraft.main_wing is not None else None
        structural = mass_properties(fe.M_aa, fe.lra.xyz)
        if opts.oem_cg is not None:
            sec = self._shift_to_oem_cg(aircraft, sec, structural, mac, dm.oem)
        M_oem = fe.M_aa + self._matrix(fe, sec)
        oem_x = (structural.mass * structural.cg[0]
                 + sum(float(c[2] @ c[1][:, 0]) for c in sec)) / dm.oem
        axis = self._fuselage_axis(aircraft)
        fus_nodes = self._nodes(fe, "fuselage") if "fuselage" in fe.lra.component else \
            _carrier_nodes(fe)
        max_payload = dm.mzfm - dm.oem
        tanks = fill_order(tanks_of(aircraft), opts.fill_sequence)
        capacity = sum(t.capacity(opts.fuel_density, opts.usable_fuel) for t in tanks)
        limits = self._cg_limits(aircraft)
        out = []
        for k, spec in enumerate(opts.cases):
            place = f"{SRC}.cases[{k}] ({spec.name})"
            payload = spec.payload * max_payload
            target = _target(spec.total, dm)
            if spec.fuel == "full":
                fuel = capacity
                if target is not None:
                    payload = target - dm.oem - fuel
                    if not -1e-9 <= payload <= max_payload * (1 + 1e-12):
                        raise InputError(f"{spec.total} = {target:.1f} kg with full tanks "
                                         f"({fuel:.1f} kg) needs a payload of {payload:.1f} "
                                         f"kg, outside 0 … {max_payload:.1f} kg", place=place)
                    payload = max(payload, 0.0)
            elif spec.fuel is not None:
                fuel = spec.fuel
            elif target is not None:
                fuel = target - dm.oem - payload
                if fuel < -1e-9:
                    raise InputError(f"{spec.total} = {target:.1f} kg is below OEM + payload "
                                     f"= {dm.oem + payload:.1f} kg", place=place)
                fuel = max(fuel, 0.0)
            else:
                fuel = 0.0
            if fuel > capacity * (1 + 1e-12):
                raise InputError(f"needs {fuel:.1f} kg of fuel, the tanks hold "
                                 f"{capacity:.1f} kg (use fuel: full with a total for the "
                                 f"maximum-fuel case)", place=place)
            per_tank = distribute_fuel(tanks, fuel, opts.fuel_density, opts.usable_fuel)
            clouds = []
            for tank, m in per_tank:
                pts, tm = tank_fuel_cloud(tank, m, opts.fuel_density)
                clouds.append((f"fuel {tank.uid}", pts, tm, _carrier_nodes(fe)))
            rest_m = dm.oem + fuel
            rest_x = (dm.oem * oem_x + sum(float(c[2] @ c[1][:, 0]) for c in clouds)) / rest_m
            target_x = None
            if limits is not None and mac is not None and spec.loading != "uniform":
                frac = limits[0] if spec.loading == "forward" else limits[1]
                target_x = float(mac.position[0] + frac * mac.chord)
            cap = opts.cabin_capacity * max_payload
            position, reached = place_payload(
                axis, tuple(opts.cabin), payload, cap,
                lambda px: (rest_m * rest_x + payload * px) / (rest_m + payload), target_x,
                spec.loading, opts.points_per_metre)
            if payload <= 0:
                window = (0.0, 0.0)
            elif spec.loading == "uniform":      # the whole zone at a lower density
                window = tuple(opts.cabin)
            else:
                window = cabin_window(tuple(opts.cabin), payload, cap, position)
            ppts, pm = cabin_loading(axis, window, payload, opts.points_per_metre)
            clouds.append(("payload", ppts, pm, fus_nodes))
            M = (M_oem + self._matrix(fe, clouds)).tocsr()
            props = mass_properties(M, fe.lra.xyz)
            expected = dm.oem + payload + fuel
            if abs(props.mass - expected) > 1e-6 * expected:
                raise AssertionError(f"mass case {spec.name}: lumped mass {props.mass} kg "
                                     f"!= {expected} kg")
            cg_mac = None if mac is None else float((props.cg[0] - mac.position[0]) / mac.chord)
            params = {"payload_fraction": payload / max_payload if max_payload else 0.0,
                      "loading": spec.loading, "total": str(spec.total),
                      "payload_zone_start": window[0], "payload_zone_end": window[1],
                      "cg_target_reached": bool(reached)}
            for tank, m in per_tank:
                params[f"fuel/{tank.uid}"] = float(m)
            if limits is not None and cg_mac is not None:
                params["cg_limit_forward"], params["cg_limit_aft"] = limits
                params["cg_within_limits"] = bool(limits[0] - 1e-9 <= cg_mac
                                                  <= limits[1] + 1e-9)
            out.append(MassCase(spec.name, M, props.mass, props.cg, props.inertia_cg,
                                fuel_mass=float(fuel), payload_mass=float(payload),
                                cg_mac=cg_mac, description=_describe(spec, payload, fuel),
                                parameters=params))
        return out

    def _shift_to_oem_cg(self, ac, sec, structural, mac, oem):
        """Move the fuselage-distributed secondary items along x so that the OEM CG is at
        ``oem_cg`` of the MAC (they keep their shape; their attachment follows)."""
        if mac is None:
            raise InputError("oem_cg needs a main wing MAC", place=f"{SRC}.oem_cg")
        movable = [i for i, item in enumerate(self.options.secondary) if item.at == "fuselage"]
        first = len(sec) - len(self.options.secondary)      # file items come first
        movable = [first + i for i in movable]
        m_mov = sum(float(sec[i][2].sum()) for i in movable)
        if m_mov <= 0:
            raise InputError("oem_cg needs at least one secondary item 'at: fuselage' to move",
                             place=f"{SRC}.oem_cg")
        x_now = (structural.mass * structural.cg[0]
                 + sum(float(c[2] @ c[1][:, 0]) for c in sec)) / oem
        target = mac.position[0] + self.options.oem_cg * mac.chord
        dx = (target - x_now) * oem / m_mov
        axis = self._fuselage_axis(ac)
        out = list(sec)
        for i in movable:
            name, pts, m, cand = sec[i][:4]
            moved = pts + np.array([dx, 0.0, 0.0])
            if moved[:, 0].min() < axis[:, 0].min() or moved[:, 0].max() > axis[:, 0].max():
                raise InputError(f"reaching the OEM CG {self.options.oem_cg:.3f} MAC moves "
                                 f"{name!r} by {dx:+.2f} m, out of the fuselage",
                                 place=f"{SRC}.oem_cg")
            out[i] = (name, moved, m, cand)
        return out

    def _cg_limits(self, ac):
        if self.options.cg_limits is not None:
            return tuple(self.options.cg_limits)
        ranges = [r for r in getattr(ac, "cog_ranges", ()) if r.unit == "MAC"]
        if not ranges:
            return None
        return (min(r.forward for r in ranges), max(r.aft for r in ranges))


def _positions(items, place: str, what: str) -> np.ndarray:
    pos = []
    for it in items:
        p = np.asarray(it.position, float)
        pos.append(p)
        if getattr(it, "symmetry", None) == "x-z-plane":
            pos.append(p * [1.0, -1.0, 1.0])
    if not pos:
        raise InputError(f"the aircraft file has no {what}; give this item a position "
                         f"(at: point, position: [x, y, z], mirror: true)", place=place)
    return np.array(pos)


def _target(total, dm) -> float | None:
    if total is None:
        return None
    if isinstance(total, str):
        return float(getattr(dm, total))
    return float(total)


def _describe(spec, payload: float, fuel: float) -> str:
    return (f"payload {payload:.0f} kg ({spec.loading}), fuel {fuel:.0f} kg"
            + (f", total {spec.total}" if spec.total is not None else ""))


def _carrier_nodes(fe) -> np.ndarray:
    """The LRA nodes a mass may be lumped to when no component is named: the points of
    the axis (:meth:`LoadsReferenceAxis.on_axis`)."""
    return np.flatnonzero(fe.lra.on_axis())
