"""Structural sizing numerics (shared by the sizer plugins).

* :mod:`.boxstress` strain and shear-flow influence coefficients of wingbox sections
  (bending about both axes + axial, multi-cell shear and Bredt–Batho torsion) and their
  analytic derivatives;
* :mod:`.constraints` strength (von Mises), skin-plate buckling with compression–shear
  interaction, Farrar stiffened-panel buckling, spar-web shear buckling as ratios g ≤ 1
  with gradients; the KS aggregate;
* :mod:`.problem` the sizing problem over many stations: g(x), ∂g/∂x, mass;
* :mod:`.fuselage` the fuselage shell: von Mises with hoop and pressure end load, curved
  skin-panel buckling under the §25.365 pressure combinations, exact fully-stressed
  thickness;
* :mod:`.fsd` fully-stressed resizing; :mod:`.sqp_osqp` SQP with OSQP subproblems;
* :mod:`.aeroelastic` the pluggable aeroelastic-constraint protocol (finite-difference
  gradients of a user callable); :mod:`.aeroelastic_static` restrained control
  effectiveness and divergence constraints with adjoint / eigenvector gradients;
  :mod:`.aeroelastic_flutter` the flutter-speed constraint (p-k, exact mode derivatives).
"""
from .aeroelastic import AeroelasticConstraint, FiniteDifferenceConstraint
from .boxstress import BoxBatch, BoxTopology, Influence, influence
from .constraints import KINDS, ks_aggregate
from .fsd import FSDResult, fully_stressed
from .fuselage import FuselageParameters, FuselageStation, FuselageStations
from .problem import Allowables, BoxSizingProblem, ConstraintSet, StationBox
from .sqp_osqp import SQPOptions, SQPResult, kkt_residual, sqp

__all__ = ["AeroelasticConstraint", "FiniteDifferenceConstraint", "BoxBatch", "BoxTopology",
           "Influence", "influence", "KINDS", "ks_aggregate", "FSDResult", "fully_stressed",
           "FuselageParameters", "FuselageStation", "FuselageStations",
           "Allowables", "BoxSizingProblem", "ConstraintSet", "StationBox", "SQPOptions",
           "SQPResult", "kkt_residual", "sqp"]
