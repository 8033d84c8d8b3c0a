"""Benchmark: the full seed 000 output-4 case at one speed (TGV ``ispect = 4``).

The Mk3 coach on the seed 000 track and ground at 25 m/s: the one-sided
power spectra of the rail and of the ground at 256 offsets (0 ... 63.75 m
every 0.25 m), spectral frequencies 1 ... 100 Hz, due to the quasi-static
loads and to the 95 excitation frequencies of seed 000 (0.25 ... 10 Hz every
0.25 Hz, 12 ... 120 Hz every 2 Hz) with the FRA low-level irregularity.
Prints the time (Numba compiled beforehand) and the peak memory, against a
reference run in the same process: the same case at one excitation frequency
and one offset.

    python benchmarks/mk3.py [--speed 25]

Targets: under 60 s and 2 GB (issue 5); under 10 s and at most 2 times the reference (issue 9).
"""

from __future__ import annotations

import argparse
import os
import resource
import time

os.environ.setdefault("TQDM_DISABLE", "1")

import numpy as np

import tgvkit as tg


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--speed", type=float, default=25.0)
    args = parser.parse_args()
    coach = tg.database.vehicle("Mk3 coach")
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    frequency = np.arange(1.0, 101.0)
    offsets = np.arange(256) * 0.25
    irregularity = {"model": "fra", "roughness": "low"}

    def case(excitation, y):
        return tg.spectra.power_spectra(coach, track, ground, args.speed, frequency, y, irregularity=irregularity,
                                        excitation_frequency=excitation)

    case([10.0, 20.0], [10.0])  # compile the kernels (the exact sums)
    case(tg.spectra.excitation_set()[:8], offsets[:16])  # and the FFT path, with lines (8 rows per frequency)
    # the ground table each run builds (shared by all its excitations and offsets), timed apart
    tables = []
    tabulate = tg.coupling.tabulate

    def timed_tabulate(*a, **k):
        t = time.perf_counter()
        table = tabulate(*a, **k)
        tables.append((time.perf_counter() - t, table.values.shape[1] * table.values.shape[2]))
        return table

    tg.coupling.tabulate = timed_tabulate
    t0 = time.perf_counter()
    case([10.0], [10.0])
    t_ref = time.perf_counter() - t0
    ref_tables = list(tables)
    t0 = time.perf_counter()
    full = case(None, offsets)
    t_full = time.perf_counter() - t0
    full_tables = tables[len(ref_tables):]
    tg.coupling.tabulate = tabulate
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    n_exc = tg.spectra.excitation_set().size
    print(f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}; Mk3 coach at "
          f"{args.speed:g} m/s on the seed 000 track and ground")
    print(f"{'case':58s} {'time [s]':>9s} {'ratio':>7s}")
    print(f"{'reference: 1 excitation frequency, 1 offset':58s} {t_ref:9.2f} {1.0:7.2f}")
    print(f"{f'output 4: {n_exc} excitation + quasi-static, 100 frequencies, 256 offsets':58s} {t_full:9.2f} "
          f"{t_full / t_ref:7.2f}")
    for name, run, t in (("reference", ref_tables, t_ref), ("output 4", full_tables, t_full)):
        built = sum(b for b, _ in run)
        print(f"  {name}: ground table {built:.2f} s ({sum(n for _, n in run) / 1e6:.2f} M nodes), the rest "
              f"{t - built:.2f} s")
    print(f"peak memory (max RSS): {peak:.0f} MB")
    v = full["w_velocity_psd"].sel(offset=10.0)
    print("check: ground velocity PSD at 10 m, 10/40/80 Hz: "
          + ", ".join(f"{float(v.sel(frequency=f)):.3e}" for f in (10.0, 40.0, 80.0)) + " m2 s-2 Hz-1")
    ok = t_full < 60 and peak < 2048
    print(f"target: < 60 s and < 2 GB -> {'met' if ok else 'NOT met'}")
    ok = t_full < 10 and t_full < 2 * t_ref
    print(f"target: < 10 s and < 2 x the reference -> {'met' if ok else 'NOT met'}")


if __name__ == "__main__":
    main()
