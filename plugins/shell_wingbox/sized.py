"""The shell-wingbox model's sized structure (:meth:`.model.ShellWingboxModel.sized_structure`).

The sizing state as the model-neutral :class:`loadsfw.contracts.SizedStructure`, composed
from the box-beam one (``plugins/beam/sized.py``: the name check, the notes, the station
regions of every surface that is not meshed with shells): a shell surface's region
``rNN`` spans its station bays, ``[η_a, η_b]`` from the inner station of its first bay
to the outer station of its last; its spars and bays are taken at the middle
``η_ref = ½(η_a + η_b)`` (:func:`loadsfw.plugins.beam.geometry.spars_at`). The mesh has
the front and the rear spar (:mod:`.mesh`): where more spars reach ``η_ref`` the outer
two are the region's, a count that still differs from the mesh's is MissingCapability.
The station ribs' web thicknesses ``<label>/rib/sNN`` are listed in the notes, not
written (they are not the file's ribs).
"""
from __future__ import annotations

import numpy as np

from loadsfw.contracts.sized import SizedRegion, SizedStructure
from loadsfw.errors import MissingCapability
from loadsfw.plugins.beam.geometry import spars_at
from loadsfw.plugins.beam.sized import SizingValues, collect, station_regions


def shell_regions(vals: SizingValues, label: str, sh, surf, cs, default_xsi
                  ) -> list[SizedRegion]:
    """The regions of shell surface ``sh`` (a :class:`.model.ShellLayout`; ``surf`` its
    box-beam surface geometry) on CS ``cs`` (module docstring)."""
    etas = np.asarray(surf.eta, float)
    n_spars = sh.mesh.n_spars
    regions = []
    for r in range(int(sh.region.max()) + 1):
        bays = np.nonzero(sh.region == r)[0]
        eta = (etas[bays[0]], etas[bays[-1] + 1])
        mid = 0.5 * (eta[0] + eta[1])
        xs, objs = spars_at(cs, mid, default_xsi)
        if len(xs) != n_spars:                  # the mesh has the front and rear spar
            xs, objs = xs[[0, -1]], [objs[0], objs[-1]]
        if len(xs) != n_spars:
            raise MissingCapability(f"{label} region {r}: {len(xs)} spars at CS eta "
                                    f"{mid:.4f}, the shell mesh has {n_spars}; writing it "
                                    "is not implemented")
        regions.append(vals.region(f"{label}/{{}}/r{r:02d}", n_spars, objs, eta, mid, xs))
    return regions


def sized_structure(model, aircraft, sizing) -> SizedStructure:
    """The sized structure of shell-wingbox ``model`` for ``sizing``: shell regions of
    its shell surfaces, box-beam station regions of the others (module docstring)."""
    geo, _, shells, state = model.layout(aircraft)
    shell_of = {s.label: s for s in shells}
    xsi = model.options.default_spar_xsi

    def regions(vals, label, surf, cs):
        if label in shell_of:
            return shell_regions(vals, label, shell_of[label], surf, cs, xsi)
        return station_regions(vals, label, surf, cs, xsi)

    return collect(model.name, aircraft, sizing, state.names, geo, regions)
