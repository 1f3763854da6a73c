"""Benchmark: the load x backlash study on a local process pool against the same cases
computed one after the other in this process (the reference), no case cache.

The cases are the up and down sweeps of a harmonic TE of 0.3 um through the 1420 Hz mode
(4 frequencies, contact law) at 3 loads x 2 backlash values: 12 independent Exudyn
integrations of 10-25 s each (a sweep that jumps settles again after the jump).  The pool
starts one worker per core; the ratio is serial wall time over pool wall time (>= 1.7
expected on 2 cores: the workers' start, two integrations sharing the memory bus
(each about 10 % slower than alone) and the last case bound it below 2).  Both runs must
give the same numbers.
Last line: JSON with the ratio.

Run:  python benchmarks/bench_sweep.py
"""

from __future__ import annotations

import json
import os
import time

import numpy as np

from hypoid_exu.design import load_preset
from hypoid_exu.studies.load_backlash import load_backlash_study

FREQS_HZ = np.array([1200.0, 1300.0, 1360.0, 1420.0])
LOADS_NM = (50.0, 100.0, 200.0)
BACKLASH_M = (0.1e-6, 50e-6)


def _run(**where):
    t0 = time.perf_counter()
    study = load_backlash_study(load_preset("cheng-lim-2001"), loads=LOADS_NM,
                                backlash=BACKLASH_M, freqs_hz=FREQS_HZ, **where)
    return time.perf_counter() - t0, study


def _numbers(obj):
    """The results without the wall times (which differ between any two runs)."""
    if isinstance(obj, dict):
        return {k: _numbers(v) for k, v in obj.items() if k != "wall_s"}
    if isinstance(obj, list):
        return [_numbers(v) for v in obj]
    return obj


def main() -> None:
    workers = os.cpu_count() or 1
    t_serial, serial = _run(scheduler="serial")
    t_pool, pool = _run(workers=workers)
    same = _numbers(serial.to_dict()) == _numbers(pool.to_dict())
    ratio = t_serial / t_pool
    print(f"serial {t_serial:.1f} s, pool of {workers} {t_pool:.1f} s, same results: {same}")
    print(json.dumps({"ratio": round(ratio, 3), "serial_s": round(t_serial, 2),
                      "pool_s": round(t_pool, 2), "workers": workers,
                      "cases": 2 * len(LOADS_NM) * len(BACKLASH_M),
                      "same_results": same}))


if __name__ == "__main__":
    main()
