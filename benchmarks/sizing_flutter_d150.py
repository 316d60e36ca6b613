"""Cost and accuracy of the flutter-speed sizing constraint on the D150 (docs/sizing.md,
"Flutter-speed constraint").

The D150 quick profile (configs/d150_quick.yaml: box-beam model, vlm-dlm grid with the
cruciform fuselage, far25 clearance cases) and its first constant-altitude sea-level
§25.629 clearance case (MTOW_fwd, M 0.662, V_D 196 m/s EAS), the p-k settings of the
stability solver's defaults (30 elastic modes, 60 speeds to 1.6 × the clearance speed).

1. the initial design: its V_F (none below 1.6 × 1.15 V_D: the constraint is the sweep
   limit, zero gradient) and the time of one value;
2. the wing box at ``SCALE`` (default 0.1) of its sizing (not below 1.2 × the minimum
   gauges), which flutters: V_F, the time of a value (rebuild, modes, Q_hh, p-k sweep)
   and of its gradient, and the gradient against central differences of the whole chain
   (p-k converged to |Δk| ≤ 1e-10) along a random relative perturbation of all
   variables: Richardson-extrapolated from 1 % / 2 % and 0.1 % / 0.2 % steps where the
   crossing stays in one sweep interval over the steps, else plain at 1e-4.

Prints JSON (benchmarks/results/sizing_flutter_d150.json holds a run)::

    python benchmarks/sizing_flutter_d150.py [SCALE]
"""
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from loadsfw.contracts import SizingInput
from loadsfw.pipeline.stages import Stages
from loadsfw.plugins.sizing.aeroelastic import AeroelasticBuilder, parse

ROOT = Path(__file__).resolve().parents[1]


def constraint(st, builder, x, case, **options):
    sizing = st.sizing.with_values(x)
    fe = st.structure.build(st.aircraft, sizing)
    mc0 = next(m for m in st.mass_cases if m.name == case.mass_case)
    mc = dataclasses.replace(mc0, M_aa=(sp.csr_array(mc0.M_aa) - st.fe.M_aa + fe.M_aa).tocsr())
    task = SizingInput(st.aircraft, st.structure, fe, sizing, (), None, 0, {mc.name: mc},
                       st.aero_model, st.aero_grid, (case,))
    (c,) = builder.constraints(task, parse({"flutter": options}))
    return c


def timed(f, *a):
    t0 = time.perf_counter()
    out = f(*a)
    return out, time.perf_counter() - t0


def main():
    scale = float(sys.argv[1]) if len(sys.argv) > 1 else 0.1
    st = Stages.of_file(ROOT / "configs" / "d150_quick.yaml")
    case = next(c for c in st.load_cases if c.kind == "flutter" and c.altitude == 0.0
                and c.parameters["variant"] == "constant-altitude")
    builder = AeroelasticBuilder()
    x0 = np.asarray(st.sizing.values, float)
    c0, t_build = timed(constraint, st, builder, x0, case)     # with the DLM AIC table
    g0, t0 = timed(c0.value, x0)
    names = list(st.sizing.names)
    wing = np.array([n.startswith("wing/") for n in names])
    x = x0.copy()
    x[wing] *= scale
    x = np.maximum(x, 1.2 * st.sizing.lower)
    c = constraint(st, builder, x, case)
    g, t_value = timed(c.value, x)
    grad, t_grad = timed(c.gradient, x)
    d = x * np.random.default_rng(0).uniform(-1.0, 1.0, len(x))

    ct = constraint(st, builder, x, case, tol=1e-10)   # p-k converged for the differences
    grad_t = ct.gradient(x)

    def central(h):
        return (ct.value(x + h * d) - ct.value(x - h * d)) / (2 * h)

    def segment(h):          # (root, sweep interval) of the crossing at x + h d
        a = ct.analysis(x + h * d)
        return None if a["point"] is None else ct._segment(a)
    fds = {}
    for h in (1e-2, 1e-3):
        fds[f"richardson_{h:g}"] = (4 * central(h) - central(2 * h)) / 3
        fds[f"same_segment_{h:g}"] = len({segment(s * h) for s in (-2, -1, 0, 1, 2)}) == 1
    fds["central_1e-4"] = central(1e-4)
    ok = [k for k in ("richardson_0.01", "richardson_0.001")
          if fds[k.replace("richardson", "same_segment")]]
    fd = fds[ok[0]] if ok else fds["central_1e-4"]
    out = {"case": case.name, "mach": case.mach, "altitude": case.altitude,
           "vd_eas": case.parameters["vd_eas"], "n_variables": len(x),
           "n_modes": int(c.analysis(x)["modes"]["phi"].shape[1]),
           "n_speeds": len(c.velocities), "n_a": int(st.fe.n_a),
           "time_build_s": t_build,
           "initial": {"flutter_eas": None if np.isinf(c0.speed(x0)) else c0.speed(x0),
                       "value": g0, "time_value_s": t0},
           "wing_scale": scale, "value": g,
           "flutter_eas": None if np.isinf(c.speed(x)) else c.speed(x),
           "flutter_hz": float(c.analysis(x)["point"].frequency) if np.isfinite(c.speed(x))
           else None,
           "time_value_s": t_value, "time_gradient_s": t_grad,
           "directional_derivative": float(grad @ d),
           "directional_derivative_tol_1e-10": float(grad_t @ d),
           "finite_differences_tol_1e-10": fds,
           "relative_error": float(abs(grad_t @ d - fd) / abs(fd)) if fd else None}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
