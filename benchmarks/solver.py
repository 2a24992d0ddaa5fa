"""Solver cost: the direct history sum against the fast (dyadic FFT) method.

Runs, in one process and side by side, the paper case (n = 100, dt = 0.005 chords,
10 chords, M = 0.5, step in alpha) with ``method="direct"`` and with the fast
default, checks that they agree, and times the fast method over 10, 30 and 100
chords. Prints a table and, last, ``speedup <ratio>`` (direct / fast on the paper
case). Usage: ``python benchmarks/solver.py [--repeat R]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from gustenv.solver import CompressibleUVLM


def timed_run(method: str, chords: float, mach=0.5, n=100, dt=0.005):
    sol = CompressibleUVLM(mach, n, dt, method=method)
    steps = sol.steps_for(chords)
    t0 = time.perf_counter()
    res = sol.run(np.ones(steps))
    return time.perf_counter() - t0, res


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=1, help="repeat the fast runs, keep the best")
    args = parser.parse_args()
    print("case: M = 0.5, n = 100, dt = 0.005 chords, step in alpha")
    t_direct, r_direct = timed_run("direct", 10.0)
    fast = {}
    for chords in (10.0, 30.0, 100.0):
        best = None
        for _ in range(max(1, args.repeat)):
            t, r = timed_run("fast", chords)
            best = t if best is None else min(best, t)
        fast[chords] = (best, r)
    t_fast, r_fast = fast[10.0]
    diff = np.max(np.abs(r_fast.cl - r_direct.cl)) / np.max(np.abs(r_direct.cl))
    print(f"{'method':<8} {'chords':>7} {'steps':>7} {'wall [s]':>10} {'us/step':>9}")
    print(
        f"{'direct':<8} {10:>7.0f} {len(r_direct.s):>7d} {t_direct:>10.3f} "
        f"{1e6 * t_direct / len(r_direct.s):>9.1f}"
    )
    for chords, (t, r) in fast.items():
        print(f"{'fast':<8} {chords:>7.0f} {len(r.s):>7d} {t:>10.3f} {1e6 * t / len(r.s):>9.1f}")
    print(f"max |cl_fast - cl_direct| / max |cl_direct| (10 chords): {diff:.2e}")
    print(f"fast cost ratio 100 chords / 10 chords: {fast[100.0][0] / t_fast:.2f}")
    print(f"speedup {t_direct / t_fast:.1f}")


if __name__ == "__main__":
    main()
