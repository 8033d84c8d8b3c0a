"""Benchmark: the layered-ground flexibility on a 512 x 512 wavenumber grid.

Prints, for the seed 000 ground (one layer over a half-space) and a six-layer
ground, the wavenumber points per second of the full 3x3 flexibility and of
the vertical compliance, against the plain NumPy reference
(tgvkit._reference.ground, transfer matrices point by point) timed in the
same run on a small grid, and the peak memory.

    python benchmarks/ground.py [--n 512] [--repeat 3]

Targets (issue 3): at least 1e6 points/s for the seed 000 ground on this
2-core machine, and at least 30 times the NumPy reference.
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import time
import tracemalloc

import numpy as np

import tgvkit as tg
from tgvkit._reference import ground as reference


def six_layer_ground() -> tg.Ground:
    speeds = [(1.0, 90.0), (1.5, 120.0), (2.0, 160.0), (2.5, 200.0), (3.0, 260.0), (4.0, 320.0)]
    layers = tuple(
        tg.Layer.from_wave_speeds(h, cs, 3.0 * cs, 1800.0 + 40 * i, 0.05) for i, (h, cs) in enumerate(speeds)
    )
    return tg.Ground(layers, tg.Layer.from_wave_speeds(math.inf, 450.0, 1300.0, 2100.0, 0.03))


def best_of(repeat, fn):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=512, help="wavenumbers per axis")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--reference-n", type=int, default=12, help="grid of the NumPy reference")
    args = parser.parse_args()

    n = args.n
    # the TGV program's grid: m = -n/2 + 1 ... n/2, dbeta = dgama = 0.02 rad/m
    m = np.arange(-n // 2 + 1, n // 2 + 1)
    beta = gamma = m * 0.02
    k_flat = np.hypot(beta[:, None], gamma[None, :]).ravel()
    points = n * n
    frequency = 10.0
    print(
        f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}, grid {n} x {n} "
        f"({points} points), {frequency:g} Hz"
    )
    header = f"{'ground':<14}{'quantity':<24}{'points/s':>12}{'time [s]':>10}{'vs NumPy':>10}{'peak MiB':>10}"
    print(header)
    print("-" * len(header))
    grounds = {"seed 000": tg.examples.seed000_ground(), "six layers": six_layer_ground()}
    rows = []
    for label, ground in grounds.items():
        # warm-up: compile or load the kernels, outside the timing
        tg.ground.flexibility(ground, beta[:4], gamma[:4], frequency)
        tg.ground.vertical_compliance(ground, k_flat[:4], frequency)
        # reference on a small grid (it is ~1e4 times slower)
        nr = args.reference_n
        rb, rg = beta[:: max(1, n // nr)][:nr] + 0.01, gamma[:: max(1, n // nr)][:nr] + 0.01
        t_ref = best_of(
            1, lambda g=ground, b=rb, c=rg: reference.flexibility(g, b, c, np.full(b.size, 2 * np.pi * frequency))
        )
        ref_rate = rb.size * rg.size / t_ref
        for quantity, fn in (
            ("flexibility 3x3", lambda g=ground: tg.ground.flexibility(g, beta, gamma, frequency)),
            ("flexibility, moving", lambda g=ground: tg.ground.flexibility(g, beta, gamma, 0.0, speed=83.0)),
            ("vertical compliance", lambda g=ground: tg.ground.vertical_compliance(g, k_flat, frequency)),
        ):
            t = best_of(args.repeat, fn)
            tracemalloc.start()
            fn()
            peak = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
            rate = points / t
            ratio = rate / ref_rate if quantity.startswith("flexibility") else float("nan")
            rows.append((label, quantity, rate, t, ratio, peak))
            ratio_text = f"{ratio:10.0f}" if np.isfinite(ratio) else f"{'':>10}"
            print(f"{label:<14}{quantity:<24}{rate:12.3e}{t:10.3f}{ratio_text}{peak:10.1f}")
        print(f"{label:<14}{'NumPy reference':<24}{ref_rate:12.3e}{t_ref:10.3f}{'1':>10}{'':>10}")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak resident memory of the process: {rss:.0f} MiB (numpy arrays traced per call in 'peak MiB')")
    seed = [r for r in rows if r[0] == "seed 000" and r[1] == "flexibility 3x3"][0]
    print(
        f"target: seed 000 flexibility >= 1e6 points/s: {'met' if seed[2] >= 1e6 else 'NOT met'} "
        f"({seed[2]:.2e}); >= 30 x NumPy: {'met' if seed[4] >= 30 else 'NOT met'} ({seed[4]:.0f} x)"
    )


if __name__ == "__main__":
    main()
