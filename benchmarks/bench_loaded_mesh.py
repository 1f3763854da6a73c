"""Benchmark: the loaded teeth' spinning mesh kernel against the point-contact kernel,
same process.

Both kernels are built for the TCA preset on the same two rigid-body nodes (the Exudyn
model's node frames) and evaluated as the connector's user functions are, at states of a
quasi-static roll through one mesh cycle under the design torque:

* reference: :class:`hypoid_exu.mesh.kernel.SpinningMeshKernel` with ``[mesh] law =
  "contact"`` (rigid tooth pairs along the TCA path, the compiled pair loop);
* ours: :class:`hypoid_exu.mesh.loaded_kernel.LoadedMeshKernel`, the force law of loaded
  contact analyses at 0.25..1.5 × the design torque (coarse 21 × 11 cells here, so that
  the table builds in about a minute; the kernel's cost does not depend on the cells).

Each round times ``--calls`` force calls and as many Jacobian calls of each kernel (best
of ``--repeat`` rounds, alternating).  The headline ``"ratio"`` (JSON, last line) is the
reference's time per force + Jacobian pair over ours (> 1: ours is faster).

    python benchmarks/bench_loaded_mesh.py [--calls N] [--repeat N]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

from hypoid_exu.design import load_preset
from hypoid_exu.ltca import run_ltca
from hypoid_exu.mbs import build_model
from hypoid_exu.mesh.kernel import SpinningMeshKernel
from hypoid_exu.mesh.loaded_kernel import LoadedMeshKernel, LoadedMeshLaw
from hypoid_exu.mesh.loaded_table import LOADED_TORQUE_FACTORS, build_loaded_table
from hypoid_exu.mesh.mesh_of_design import design_mesh
from hypoid_exu.tca import run_tca


def _time(kernel, states, calls: int) -> float:
    force, jac = kernel.user_functions()
    n = len(states)
    t0 = time.perf_counter()
    for k in range(calls):
        q, qd = states[k % n]
        force(q, qd, 0.0)
        jac(q, qd, 0.0, 1.0, 1e-5)
    return (time.perf_counter() - t0) / calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=20000, help="calls per round")
    parser.add_argument("--repeat", type=int, default=3, help="rounds (best of)")
    args = parser.parse_args()
    base = load_preset("cheng-lim-2001-tca")
    torque = base.load.mean_torque
    contact = dataclasses.replace(base, mesh=dataclasses.replace(base.mesh, law="contact"))
    model = build_model(contact, kinematics="spinning")
    reference = model.kernel
    assert isinstance(reference, SpinningMeshKernel)
    t0 = time.perf_counter()
    results = [run_ltca(base, f * torque, cells=(21, 11)) for f in LOADED_TORQUE_FACTORS]
    table = build_loaded_table(results, run_tca(base, side="drive"), offset=base.offset,
                               design_torque=torque)
    build_s = time.perf_counter() - t0
    ours = LoadedMeshKernel(LoadedMeshLaw(table=table, damping_factor=base.damping.beta),
                            pinion=reference.pinion, gear=reference.gear)
    # quasi-static states over one pitch: the model's loaded start, rolled rigidly
    q0, _ = model.initial_state
    idx = model.model_coordinate_indices()[np.r_[1:7, 8:14]]
    q_start = np.asarray(q0, float)[idx]
    states = []
    for x in np.linspace(-0.5, 0.5, 97) * reference.pitch:
        q = q_start.copy()
        q[5] += reference.pinion.spin_sign * x
        q[11] += reference.gear.spin_sign * reference.speed_ratio * x
        states.append((q.tolist(), [0.0] * 12))
    design_mesh(contact)  # warm the caches the reference reads
    best = {"reference": np.inf, "ours": np.inf}
    for _ in range(args.repeat):
        best["reference"] = min(best["reference"], _time(reference, states, args.calls))
        best["ours"] = min(best["ours"], _time(ours, states, args.calls))
    print(f"loaded table: {build_s:.1f} s; per force + Jacobian call: point contacts"
          f" {best['reference'] * 1e6:.2f} us, loaded teeth {best['ours'] * 1e6:.2f} us")
    print(json.dumps({"ratio": best["reference"] / best["ours"],
                      "reference_us": best["reference"] * 1e6, "ours_us": best["ours"] * 1e6,
                      "table_build_s": build_s, "calls": args.calls}))


if __name__ == "__main__":
    main()
