"""Monitoring stations along the loads reference axis (LRA) tree.

A station is a cut on an edge of the LRA tree, just outboard of the parent node ``p``
of the edge ``p → c``: its origin is node ``p``, its outboard node set is the subtree of
``c`` (everything the cut separates from the root), so the cut load is the resultant of
the nodal loads of that subtree about the origin.

Cut frame (right-handed, unit rows of ``axes``):

* x — along the axis, from ``p`` towards ``c`` (outboard: spanwise for a wing, aft or
  forward for the two halves of the fuselage);
* z — the "normal": aircraft z (up) made perpendicular to x; for an axis within 25° of
  vertical (a fin) aircraft +y (starboard) made perpendicular to x;
* y = z × x — chordwise: forward on the right wing, aft on the left wing, starboard on
  the aft fuselage.

With these axes Fz is the vertical shear, My the bending moment (negative for upward
lift on either wing), Mx the torsion (positive nose-up on the right wing).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from loadsfw.contracts import LoadsReferenceAxis, MonitoringStation
from loadsfw.contracts.results import cut_axes
from loadsfw.contracts.structure import is_retained
from loadsfw.errors import InputError


def children_of(lra: LoadsReferenceAxis) -> list[list[int]]:
    """Children of every node (a-set indices), in node order."""
    kids: list[list[int]] = [[] for _ in range(lra.n_nodes)]
    for i, p in enumerate(lra.parent):
        if p >= 0:
            kids[int(p)].append(i)
    return kids


def subtree(kids: list[list[int]], root: int) -> np.ndarray:
    out, stack = [], [root]
    while stack:
        i = stack.pop()
        out.append(i)
        stack.extend(kids[i])
    return np.array(sorted(out), dtype=int)


@dataclasses.dataclass(frozen=True)
class StationSpec:
    """A user-defined station: a cut just outboard of node ``node`` towards ``toward``."""

    name: str
    node: int = dataclasses.field(metadata={"doc": "LRA node id at the cut"})
    toward: int = dataclasses.field(metadata={"doc": "the neighbouring node id outboard"})
    description: str = ""


def tree_stations(lra: LoadsReferenceAxis, components: tuple[str, ...] | None = None
                  ) -> list[MonitoringStation]:
    """A station on every edge of the LRA tree whose outboard node lies in one of
    ``components`` (when ``None``: all but the extra retained a-set nodes of a shell wing
    box, components ``<surface>_retained``, whose edges are not load paths), named ``<component>/<k>`` with k counted from the
    root of that component outwards (per branch: ``<component>/<branch>.<k>`` when a
    component has several branches, e.g. the two fuselage halves)."""
    kids = children_of(lra)
    xyz = lra.xyz
    out: list[MonitoringStation] = []
    # edges grouped by the component of their outboard node, walked root-first
    order = _breadth_first(lra, kids)
    branches: dict[str, list[list[tuple[int, int]]]] = {}
    for c in order:
        p = int(lra.parent[c])
        if p < 0:
            continue
        comp = lra.component[c]
        if (is_retained(comp) if components is None else comp not in components):
            continue
        chains = branches.setdefault(comp, [])
        for chain in chains:      # continue the chain whose last outboard node is p
            if chain[-1][1] == p:
                chain.append((p, c))
                break
        else:
            chains.append([(p, c)])
    for comp, chains in branches.items():
        for b, chain in enumerate(chains):
            for k, (p, c) in enumerate(chain):
                d = xyz[c] - xyz[p]
                if np.linalg.norm(d) == 0.0:        # a zero-length (rigid) edge: use the
                    d = _next_direction(lra, kids, c)  # direction further out
                    if d is None:
                        continue
                name = f"{comp}/{k:03d}" if len(chains) == 1 else f"{comp}/{b}.{k:03d}"
                out.append(MonitoringStation(
                    name, comp, xyz[p], cut_axes(d), lra.node_ids[subtree(kids, c)],
                    f"cut outboard of node {lra.node_ids[p]} towards {lra.node_ids[c]}"))
    return out


def user_stations(lra: LoadsReferenceAxis, specs, source: str = "recovery.options.stations"
                  ) -> list[MonitoringStation]:
    """Stations from :class:`StationSpec` entries of the config."""
    kids = children_of(lra)
    index = {int(n): i for i, n in enumerate(lra.node_ids)}
    out = []
    for k, s in enumerate(specs):
        try:
            p, c = index[s.node], index[s.toward]
        except KeyError as exc:
            raise InputError(f"station {s.name!r}: node {exc.args[0]} is not an LRA node",
                             place=f"{source}[{k}]") from None
        if int(lra.parent[c]) == p:
            outboard = subtree(kids, c)
        elif int(lra.parent[p]) == c:       # towards the root: everything but p's subtree
            outboard = np.setdiff1d(np.arange(lra.n_nodes), subtree(kids, p))
        else:
            raise InputError(f"station {s.name!r}: nodes {s.node} and {s.toward} are not "
                             f"neighbours on the LRA", place=f"{source}[{k}]")
        d = lra.xyz[c] - lra.xyz[p]
        if np.linalg.norm(d) == 0.0:
            raise InputError(f"station {s.name!r}: nodes {s.node} and {s.toward} coincide",
                             place=f"{source}[{k}]")
        out.append(MonitoringStation(s.name, lra.component[c], lra.xyz[p], cut_axes(d),
                                     lra.node_ids[outboard], s.description))
    return out


def _breadth_first(lra, kids) -> list[int]:
    roots = [i for i in range(lra.n_nodes) if lra.parent[i] < 0]
    order, queue = [], list(roots)
    while queue:
        i = queue.pop(0)
        order.append(i)
        queue.extend(kids[i])
    return order


def _next_direction(lra, kids, c):
    while kids[c]:
        n = kids[c][0]
        d = lra.xyz[n] - lra.xyz[c]
        if np.linalg.norm(d) > 0:
            return d
        c = n
    return None
