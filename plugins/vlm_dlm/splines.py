"""Splines between the aerodynamic panels and the structure's loads reference axis.

First version of issue 7 item 4: the **beam spline** along the LRA. Each panel's force
point k is attached to the nearest edge (a, b) of the LRA tree (node and parent) at the
projection parameter t ∈ [0, 1], rigidly to both end nodes and blended linearly:

    u_k = (1 − t) [u_a + θ_a × (x_k − x_a)] + t [u_b + θ_b × (x_k − x_b)]
    θ_k = (1 − t) θ_a + t θ_b

so any rigid-body motion of the a-set moves the panels rigidly (exactly), and forces go
back by the transpose, ``P_a = T_kaᵀ P_k``, which conserves the resultant force and
moment (virtual work of a rigid motion is the same on both sides).
Not yet: surface splines (infinite plate / thin plate) and RBF.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp

from loadsfw.contracts import DOF_PER_NODE
from loadsfw.contracts.structure import is_retained


def _skew(v: np.ndarray) -> np.ndarray:
    """(n, 3, 3) cross-product matrices [v]×, [v]× w = v × w."""
    z = np.zeros(len(v))
    return np.stack([np.stack([z, -v[:, 2], v[:, 1]], -1),
                     np.stack([v[:, 2], z, -v[:, 0]], -1),
                     np.stack([-v[:, 1], v[:, 0], z], -1)], axis=1)


def nearest_edges(points: np.ndarray, xyz: np.ndarray, parent: np.ndarray,
                  allowed: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each point the LRA edge (node a, parent b) nearest to it and the projection
    parameter t (clipped to [0, 1]); a root node without edges is its own edge (t = 0).
    ``allowed`` (n_nodes,) bool restricts the candidate edges (both ends allowed)."""
    a = np.arange(len(xyz))
    b = np.where(parent >= 0, parent, a)
    if allowed is not None:
        keep = allowed[a] & allowed[b]
        a, b = a[keep], b[keep]
    d = xyz[b] - xyz[a]
    dd = np.einsum("ec,ec->e", d, d)
    rel = points[:, None, :] - xyz[a][None]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dd > 0, np.einsum("pec,ec->pe", rel, d) / dd, 0.0)
    t = np.clip(t, 0.0, 1.0)
    foot = xyz[a][None] + t[..., None] * d[None]
    dist = np.linalg.norm(points[:, None, :] - foot, axis=2)
    e = np.argmin(dist, axis=1)
    rows = np.arange(len(points))
    return a[e], b[e], t[rows, e]


def beam_spline(points: np.ndarray, xyz: np.ndarray, parent: np.ndarray,
                allowed: np.ndarray | None = None) -> sp.csr_array:
    """T_ka (6 n_k, 6 n_a): the beam spline of the module docstring."""
    na, nb, t = nearest_edges(points, xyz, parent, allowed)
    n_k, n_a = len(points), len(xyz)
    rows, cols, vals = [], [], []
    eye = np.eye(3)
    for node, w in ((na, 1.0 - t), (nb, t)):
        r = points - xyz[node]
        rot = -_skew(r)                       # θ × r = −[r]× θ
        for i in range(3):
            for j in range(3):
                # translations: u_k += w u_a ; u_k += w (θ_a × r)
                rows.append(6 * np.arange(n_k) + i)
                cols.append(6 * node + j)
                vals.append(w * eye[i, j])
                rows.append(6 * np.arange(n_k) + i)
                cols.append(6 * node + 3 + j)
                vals.append(w * rot[:, i, j])
                # rotations: θ_k += w θ_a
                rows.append(6 * np.arange(n_k) + 3 + i)
                cols.append(6 * node + 3 + j)
                vals.append(w * eye[i, j] * np.ones(n_k))
    r, c, v = (np.concatenate(x) for x in (rows, cols, vals))
    keep = v != 0.0
    t_ka = sp.coo_array((v[keep], (r[keep], c[keep])),
                        shape=(DOF_PER_NODE * n_k, DOF_PER_NODE * n_a))
    return t_ka.tocsr()


def surface_components(surfaces: tuple[str, ...], components: tuple[str, ...],
                       mapping: Mapping[str, str] | None = None) -> dict[str, np.ndarray]:
    """Which LRA nodes each aerodynamic surface may attach to: ``mapping`` surface →
    LRA component name; unmapped surfaces may use every node of a load-carrying component
    (not the ``pylon`` engine nodes and not the extra ``*_retained`` a-set nodes of the
    shell wing box, which are structural attachments, not points of the lifting line),
    except the fuselage panel planes (``fuselage``, ``fuselage_h``), which attach to the
    ``fuselage`` component when the LRA has one."""
    comp = np.array(components)
    carrier = np.array([not (c == "pylon" or is_retained(c)) for c in components], bool)
    out = {}
    mapping = dict(mapping or {})
    if "fuselage" in comp:     # the fuselage planes load the fuselage beam, not a wing
        for s in ("fuselage", "fuselage_h"):
            mapping.setdefault(s, "fuselage")
    for s in dict.fromkeys(surfaces):
        target = mapping.get(s)
        out[s] = carrier.copy() if target is None else comp == target
        if target is not None and not out[s].any():
            raise ValueError(f"spline: surface {s!r} maps to LRA component {target!r}, "
                             f"which has no nodes; components: {sorted(set(components))}")
    return out


def grid_spline(force_points: np.ndarray, surfaces: tuple[str, ...], xyz: np.ndarray,
                parent: np.ndarray, components: tuple[str, ...],
                mapping: Mapping[str, str] | None = None) -> sp.csr_array:
    """T_ka of a whole grid: each surface's panels on the LRA nodes it may use."""
    allowed = surface_components(surfaces, components, mapping)
    names = np.array(surfaces)
    n_k = len(force_points)
    blocks, order = [], []
    for s, ok in allowed.items():
        idx = np.flatnonzero(names == s)
        blocks.append(beam_spline(force_points[idx], xyz, parent, ok))
        order.append(idx)
    t = sp.vstack(blocks).tocsr()
    rows = np.concatenate([6 * np.repeat(i, 6) + np.tile(np.arange(6), len(i)) for i in order])
    perm = np.empty(6 * n_k, int)
    perm[rows] = np.arange(6 * n_k)
    return sp.csr_array(t[perm])
