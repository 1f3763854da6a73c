"""Benchmark: G, R, G_b, R_b of both bodies at 10 000 frequencies, vectorised
(hypoid_exu.linear.transfer_matrices) against a per-frequency numpy.linalg.solve loop,
in the same process on the same system.  Last line: JSON with the speed ratio.

Run:  python benchmarks/bench_frf.py
"""

from __future__ import annotations

import json
import time

import numpy as np

from hypoid_exu.design import load_preset
from hypoid_exu.linear import build_linear_system, modal_analysis, transfer_matrices

N_FREQ = 10_000


def loop_reference(system, freq_hz):
    """Straightforward per-frequency solve of eqs 26-29 (the reference)."""
    m, k, c = system.mass, system.stiffness, system.damping
    modal = modal_analysis(system)
    phi0 = modal.modes[:, : modal.n_rigid]
    proj = np.eye(14) - m @ phi0 @ phi0.T
    ke, kb = system.mesh_stiffness_matrix, system.support_stiffness_matrix
    b = (slice(0, 7), slice(7, 14))
    out = []
    for f in freq_hz:
        w = 2 * np.pi * f
        z = k - w**2 * m + 1j * w * c
        h = proj.T @ np.linalg.solve(z, proj)
        de, db = ke * (1 + 1j * w * system.beta), kb * (1 + 1j * w * system.beta)
        D = [[de[b[i], b[j]] for j in range(2)] for i in range(2)]  # noqa: N806
        H = [[h[b[i], b[j]] for j in range(2)] for i in range(2)]  # noqa: N806
        res = []
        for l_ in range(2):
            a1 = D[l_][0] @ H[0][0] + D[l_][1] @ H[1][0]
            a2 = D[l_][0] @ H[0][1] + D[l_][1] @ H[1][1]
            res.append(D[l_][0] - a1 @ D[0][0] - a2 @ D[1][0])
            res += [-a1, -a2]
            dbl = db[b[l_], b[l_]]
            res.append(-dbl @ (H[l_][0] @ D[0][0] + H[l_][1] @ D[1][0]))
            res += [-dbl @ H[l_][0], -dbl @ H[l_][1]]
        out.append(res)
    return out


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return min(times), result


def main() -> None:
    system = build_linear_system(load_preset("cheng-lim-2001"), scaled=True)
    freq = np.linspace(10.0, 5000.0, N_FREQ)
    t_ours, tm = best_of(lambda: transfer_matrices(system, freq), repeat=7)
    t_loop, ref = best_of(lambda: loop_reference(system, freq), repeat=3)
    # same numbers: all 12 matrices at every frequency; the loop's order per body l is
    # G(l), R(l1), R(l2), G_b(l), R_b(l1), R_b(l2)
    ours = []
    for l_ in range(2):
        ours += [tm.g[l_], tm.r[l_][0], tm.r[l_][1], tm.gb[l_], tm.rb[l_][0], tm.rb[l_][1]]
    err = 0.0
    for k, mat in enumerate(ours):
        loop = np.stack([r[k] for r in ref], axis=-1)
        err = max(err, float(np.abs(mat - loop).max() / np.abs(loop).max()))
    print(f"frequencies: {N_FREQ}")
    print(f"vectorised (modal sum + batched products): {t_ours:.3f} s")
    print(f"per-frequency numpy.linalg.solve loop:    {t_loop:.3f} s")
    print(f"max relative difference: {err:.2e}")
    print(json.dumps({"ratio": t_loop / t_ours, "ours_s": t_ours, "loop_s": t_loop,
                      "n_freq": N_FREQ, "max_rel_diff": err}))


if __name__ == "__main__":
    main()
