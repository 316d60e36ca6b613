"""Structural model contracts: the finite-element model and the sizing state.

Set notation (DESIGN.md section 3): ``g`` all structural DoF, ``a`` the analysis set (loads
reference axis nodes, after Guyan reduction, or the beam nodes themselves), ``o`` omitted.
Every node carries six DoF in the order (u_x, u_y, u_z, θ_x, θ_y, θ_z), aircraft axes
(x aft, y starboard, z up), so DoF ``6*i + c`` is component ``c`` of node ``i``.
Units: m, rad, N, N·m, kg, kg·m².
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp

DOF_PER_NODE = 6


class FrozenMap(dict):
    """A read-only dict that pickles (``MappingProxyType`` does not), for the mappings
    data objects carry across process boundaries."""

    def _readonly(self, *args, **kwargs):
        raise TypeError(f"{type(self).__name__} is read-only")

    __setitem__ = __delitem__ = clear = pop = popitem = setdefault = update = _readonly
    __ior__ = _readonly

    def __reduce__(self):
        return (FrozenMap, (dict(self),))

    def __hash__(self):  # type: ignore[override]
        return hash(tuple(sorted(self.items())))


def _frozen_array(a, dtype=float) -> np.ndarray:
    arr = np.array(a, dtype=dtype, copy=True)
    arr.setflags(write=False)
    return arr


#: component-name suffix of extra a-set nodes that are not points of the LRA
RETAINED_SUFFIX = "_retained"


def is_retained(component: str) -> bool:
    """Whether ``component`` holds extra retained a-set nodes (:data:`RETAINED_SUFFIX`)."""
    return str(component).endswith(RETAINED_SUFFIX)


@dataclasses.dataclass(frozen=True)
class LoadsReferenceAxis:
    """The a-set nodes as a tree along which cut loads are summed.

    Attributes
    ----------
    node_ids : (n_a,) int
        External ids of the a-set nodes, in a-set order.
    xyz : (n_a, 3) float, m
        Node positions.
    parent : (n_a,) int
        Index (into the a-set) of each node's parent towards the root of the tree
        (``-1`` at the root; the structural model documents which node that is — the
        box-beam model takes the fuselage node at the main-wing attachment).
    component : (n_a,) str
        The component each node belongs to (``"wing"``, ``"htp"``, ``"vtp"``,
        ``"fuselage"``, ...); a symmetric surface uses ``"wing_r"``/``"wing_l"`` or one
        name — the structural model documents which. A component named
        ``<surface>_retained`` holds extra a-set nodes that are not points of the axis
        (:data:`RETAINED_SUFFIX`; e.g. the rib-section nodes a shell wing box keeps):
        automatic monitoring stations, aero splines and masses not given a component
        skip them (:meth:`on_axis`).
    """

    node_ids: np.ndarray
    xyz: np.ndarray
    parent: np.ndarray
    component: tuple[str, ...]

    def on_axis(self) -> np.ndarray:
        """(n_a,) bool: the nodes that are points of the axis (not ``*_retained``)."""
        return np.array([not is_retained(c) for c in self.component], bool)

    def __post_init__(self) -> None:
        object.__setattr__(self, "node_ids", _frozen_array(self.node_ids, int))
        object.__setattr__(self, "xyz", _frozen_array(self.xyz).reshape(-1, 3))
        object.__setattr__(self, "parent", _frozen_array(self.parent, int))
        object.__setattr__(self, "component", tuple(self.component))
        n = len(self.node_ids)
        if not (len(self.xyz) == len(self.parent) == len(self.component) == n):
            raise ValueError("LoadsReferenceAxis: node_ids, xyz, parent, component differ in length")

    @property
    def n_nodes(self) -> int:
        return len(self.node_ids)

    def outboard(self, index: int) -> np.ndarray:
        """Indices of node ``index`` and all nodes whose parent chain passes through it."""
        children: dict[int, list[int]] = {}
        for i, p in enumerate(self.parent):
            children.setdefault(int(p), []).append(i)
        out, stack = [], [int(index)]
        while stack:
            i = stack.pop()
            out.append(i)
            stack.extend(children.get(i, ()))
        return np.array(sorted(out), dtype=int)


@dataclasses.dataclass(frozen=True)
class FEModel:
    """A linear structural model, reduced (or not) to the a-set.

    Attributes
    ----------
    K_aa, M_aa : scipy.sparse (6 n_a, 6 n_a), N/m and kg (rotational DoF N·m/rad, kg·m²)
        Stiffness and *structural* mass on the a-set (non-structural, fuel and payload
        masses are added per mass case by the MassModel).
    lra : LoadsReferenceAxis
        The a-set nodes and their tree.
    K_gg, M_gg, T_ga : scipy.sparse or None
        The full model and the transformation ``u_g = T_ga u_a`` to the a-set when they
        differ: a Guyan reduction, or the elimination of dependent DoF (RBE2 links of a
        beam model); ``None`` when ``g = a``.
    component_mass : Mapping[str, float], kg
        Structural mass per component (``"wing"`` is what the loop's convergence test uses).
    spc_a : (n,) int
        a-set DoF that are constrained (empty for a free-flying aircraft).
    info : Mapping[str, object]
        Method-specific facts for summaries (element counts, ...), JSON scalars.
    """

    K_aa: sp.csr_array
    M_aa: sp.csr_array
    lra: LoadsReferenceAxis
    component_mass: Mapping[str, float]
    K_gg: sp.csr_array | None = None
    M_gg: sp.csr_array | None = None
    T_ga: sp.csr_array | None = None
    spc_a: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0, int))
    info: Mapping[str, object] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        n = DOF_PER_NODE * self.lra.n_nodes
        for label in ("K_aa", "M_aa"):
            m = sp.csr_array(getattr(self, label))
            if m.shape != (n, n):
                raise ValueError(f"FEModel.{label} has shape {m.shape}, the a-set has {n} DoF")
            object.__setattr__(self, label, m)
        object.__setattr__(self, "component_mass", FrozenMap(dict(self.component_mass)))
        object.__setattr__(self, "spc_a", _frozen_array(self.spc_a, int))
        object.__setattr__(self, "info", FrozenMap(dict(self.info)))

    @property
    def n_a(self) -> int:
        """Number of a-set DoF."""
        return DOF_PER_NODE * self.lra.n_nodes

    @property
    def structural_mass(self) -> float:
        """Total structural mass, kg (sum over components)."""
        return float(sum(self.component_mass.values()))


@dataclasses.dataclass(frozen=True)
class SizingState:
    """The sizing variables (thicknesses, areas) with their bounds.

    Attributes
    ----------
    names : tuple[str, ...]
        Unique variable names, e.g. ``"wing/upper_skin/b0/s03"``.
    values, lower, upper : (n,) float, SI (m for thicknesses, m² for areas)
    components, regions, units : tuple[str, ...]
        Which component and region each variable sizes, and its unit (``"m"``, ``"m2"``).
    """

    names: tuple[str, ...]
    values: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    components: tuple[str, ...]
    regions: tuple[str, ...]
    units: tuple[str, ...]

    def __post_init__(self) -> None:
        for label in ("values", "lower", "upper"):
            object.__setattr__(self, label, _frozen_array(getattr(self, label)))
        for label in ("names", "components", "regions", "units"):
            object.__setattr__(self, label, tuple(getattr(self, label)))
        n = len(self.names)
        if not all(len(getattr(self, f.name)) == n for f in dataclasses.fields(self)):
            raise ValueError("SizingState: fields differ in length")
        if len(set(self.names)) != n:
            raise ValueError("SizingState: duplicate variable names")
        if np.any(self.lower > self.upper):
            raise ValueError("SizingState: a lower bound exceeds its upper bound")

    @classmethod
    def empty(cls) -> SizingState:
        z = np.zeros(0)
        return cls((), z, z, z, (), (), ())

    def __len__(self) -> int:
        return len(self.names)

    def with_values(self, values) -> SizingState:
        """A new state with ``values`` clipped to the bounds."""
        v = np.clip(np.asarray(values, dtype=float), self.lower, self.upper)
        return dataclasses.replace(self, values=v)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SizingState):
            return NotImplemented
        return (self.names == other.names and np.array_equal(self.values, other.values)
                and np.array_equal(self.lower, other.lower)
                and np.array_equal(self.upper, other.upper))

    __hash__ = None  # type: ignore[assignment]
