"""Benchmark: the spinning driveline's steady mesh-order spectrum by harmonic balance
against the time-domain spinning runs (the reference) in the same process.

Case: the TCA preset as shipped (linear law on the TCA's unloaded TE, design load
1355.8 N m, speed held), at 1000, 2000 and 3000 rpm.  The time domain is
:func:`~hypoid_exu.studies.spinning.run_spinning` with its defaults, what ``hypoid-exu
simulate --speed-rpm RPM`` runs (the settling until every elastic mode has decayed to
2 %, then 100 mesh periods); the harmonic balance builds the model's equations once and
solves each speed from the quasi-static state.  Printed: both wall times, mesh orders
1-3 of both and their relative differences.  Last line: JSON with "ratio" = time-domain
wall time / HB wall time and "max_order_difference" (target < 0.02).

Run:  python benchmarks/bench_hb_spinning.py
"""

from __future__ import annotations

import json
import time

from hypoid_exu.design import load_preset
from hypoid_exu.studies.hb_spinning import solve_spinning_hb, spinning_hb_system
from hypoid_exu.studies.spinning import run_spinning

SPEEDS_RPM = (1000.0, 2000.0, 3000.0)


def main() -> None:
    design = load_preset("cheng-lim-2001-tca")
    t0 = time.perf_counter()
    system = spinning_hb_system(design)
    hb = [solve_spinning_hb(system, rpm) for rpm in SPEEDS_RPM]
    t_hb = time.perf_counter() - t0
    t0 = time.perf_counter()
    td = [run_spinning(design, speed_rpm=rpm) for rpm in SPEEDS_RPM]
    t_td = time.perf_counter() - t0
    worst = 0.0
    for rpm, a, b in zip(SPEEDS_RPM, hb, td, strict=True):
        diff = [x / y - 1.0 for x, y in zip(a.mesh_force_order_amplitudes,
                                            b.mesh_force_order_amplitudes, strict=True)]
        worst = max(worst, *(abs(d) for d in diff))
        print(f"{rpm:6.0f} rpm  orders 1-3 HB "
              + " / ".join(f"{x:8.3f}" for x in a.mesh_force_order_amplitudes)
              + " N  time domain "
              + " / ".join(f"{x:8.3f}" for x in b.mesh_force_order_amplitudes)
              + " N  difference " + " / ".join(f"{d * 100:+.2f}" for d in diff) + " %"
              + f"  (H = {a.harmonics_used}, {a.n_iter} Newton iterations)")
    print(f"harmonic balance {t_hb:.2f} s (model equations included), time domain"
          f" {t_td:.1f} s")
    print(json.dumps({"ratio": round(t_td / t_hb, 1), "hb_s": round(t_hb, 3),
                      "time_domain_s": round(t_td, 1), "speeds_rpm": list(SPEEDS_RPM),
                      "max_order_difference": round(worst, 5)}))


if __name__ == "__main__":
    main()
