"""Benchmark: a train's power spectra at one speed (TGV ``ispect = 4`` for a whole train; issue 25).

The Thalys set (26 wheelsets, ``tg.database.train("Thalys")``) on the seed 000 track and ground at 40 and
80 m/s: the one-sided power spectra at one offset (10 m), spectral frequencies 1 ... 100 Hz (100), the
FRA low-level irregularity and the default excitation frequencies (:func:`tgvkit.spectra.excitation_set`,
95 of them), ``tg.spectra.power_spectra(train, track, ground, speed, f, [10.0], irregularity=irr)``.
Prints each run's time (Numba compiled beforehand), its wheel-rail forces' share (the rail receptances
between the 26 wheelsets at 95 excitation frequencies), and the Mk3 coach's wheel-rail forces at 25 m/s
(the same part of the output-4 case of ``benchmarks/mk3.py``), with a yardstick timed in the same run (a
600 x 600 ``numpy.linalg.solve``) and the load, then the peak memory.

    python benchmarks/train_spectra.py [--speeds 40 80]

Target: each Thalys run under 3 s on an idle machine (issue 25; 61.6 s at 40 m/s and 53.9 s at 80 m/s
before it), restated as under 8 s (the strip integrals on the ground's grid, the table's coverage and build,
the grids and the spectra: benchmarks/README.md).
"""

from __future__ import annotations

import argparse
import os
import resource
import time

os.environ.setdefault("TQDM_DISABLE", "1")

import numpy as np

import tgvkit as tg


def yardstick():
    """The best of three 600 x 600 real solves [s] (a machine's speed and load, to compare runs)."""
    a = np.random.default_rng(0).normal(size=(600, 600))
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        np.linalg.solve(a, a)
        best = min(best, time.perf_counter() - t)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--speeds", type=float, nargs="+", default=[40.0, 80.0])
    args = parser.parse_args()
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    thalys, coach = tg.database.train("Thalys"), tg.database.vehicle("Mk3 coach")
    frequency = np.linspace(1.0, 100.0, 100)
    irregularity = {"model": "fra", "roughness": "low"}

    # compile the kernels (a short case of each path)
    tg.spectra.power_spectra(
        thalys, track, ground, 40.0, frequency[:10], [10.0], irregularity=irregularity, excitation_frequency=[10, 20]
    )
    # the wheel-rail forces' share of each run, timed apart
    forces_time = []
    original = tg.spectra.wheel_rail_forces

    def timed_forces(*a, **k):
        t = time.perf_counter()
        out = original(*a, **k)
        forces_time.append(time.perf_counter() - t)
        return out

    tg.spectra.wheel_rail_forces = timed_forces
    print(f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}, load: {os.getloadavg()}")
    print(f"yardstick (600 x 600 solve): {yardstick() * 1e3:.1f} ms")
    print(f"{'case':62s} {'time [s]':>9s} {'forces [s]':>10s}")
    ok = True
    results = {}
    times = []
    for c in args.speeds:
        forces_time.clear()
        t0 = time.perf_counter()
        results[c] = tg.spectra.power_spectra(thalys, track, ground, c, frequency, [10.0], irregularity=irregularity)
        t = time.perf_counter() - t0
        ok &= t < 3.0
        times.append(t)
        name = f"Thalys at {c:g} m/s: 95 excitations, 100 frequencies, 1 offset"
        print(f"{name:62s} {t:9.2f} {sum(forces_time):10.2f}")
    forces_time.clear()
    t0 = time.perf_counter()
    tg.spectra.power_spectra(coach, track, ground, 25.0, np.arange(1.0, 101.0), [10.0], irregularity=irregularity)
    t = time.perf_counter() - t0
    print(f"{'Mk3 coach at 25 m/s (the output-4 case at 1 offset)':62s} {t:9.2f} {sum(forces_time):10.2f}")
    tg.spectra.wheel_rail_forces = original
    print(f"yardstick (600 x 600 solve): {yardstick() * 1e3:.1f} ms, load: {os.getloadavg()}")
    print(f"peak memory (max RSS): {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    for c, ps in results.items():
        v = ps["w_velocity_psd"].sel(offset=10.0)
        print(
            f"check: Thalys at {c:g} m/s, ground velocity PSD at 10 m, 10/40/80 Hz: "
            + ", ".join(f"{float(v.sel(frequency=f)):.4e}" for f in (10.0, 40.0, 80.0))
            + " m2 s-2 Hz-1"
        )
    print(f"target: each Thalys run < 3 s (idle machine) -> {'met' if ok else 'NOT met'}")
    # restated (issue 25, benchmarks/README.md): the strip integrals on the ground's grid, the table's coverage
    # and build, the grids and the spectra are the floor of the design
    slowest = max(times)
    verdict = "met" if slowest < 8.0 else "NOT met"
    print(f"restated target: each Thalys run < 8 s -> {verdict} (slowest {slowest:.2f} s)")


if __name__ == "__main__":
    main()
