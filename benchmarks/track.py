"""Benchmark: a speed sweep of the moving quasi-static load on the seed 000 track and ground.

Times, in one run and after the Numba kernels are compiled:

- one speed (83 m/s, the seed 000 example's higher speed), ground evaluated directly;
- a 50-speed sweep (3 to 150 m/s) evaluated directly, speed by speed;
- the same sweep from one ground table (``tg.track.moving_load(..., method="tabulated")``,
  the table's construction included);

and prints the ratios against the one-speed time, the largest difference between
the two sweeps, the peak memory, and the critical speed and deflection
amplifications of the sweep.

    python benchmarks/track.py [--speeds 50] [--no-direct-sweep]

Target (issue 4): the 50-speed sweep in no more than 5 times the time of one speed.
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import warnings

os.environ.setdefault("TQDM_DISABLE", "1")  # progress bars would interleave with the table

import numpy as np

import tgvkit as tg


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--speeds", type=int, default=50, help="speeds in the sweep")
    parser.add_argument("--no-direct-sweep", action="store_true", help="skip the (slow) direct sweep")
    args = parser.parse_args()

    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    speeds = np.linspace(3.0, 150.0, args.speeds)
    x = [0.0]
    # compile every kernel on a small (too short) grid first
    warm = (np.array([-0.15, -0.05, 0.05, 0.15]), 0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tg.ground.GridWarning)
        tg.track.moving_load(track, ground, 50.0, x=x, wavenumbers=warm, method="direct")
        tg.track.moving_load(track, ground, [40.0, 50.0, 60.0], x=x, wavenumbers=warm, method="tabulated")

    one, t_one = timed(lambda: tg.track.moving_load(track, ground, 83.0, x=x, method="direct"))
    tab, t_tab = timed(lambda: tg.track.moving_load(track, ground, speeds, x=x, method="tabulated"))
    table, t_table = timed(lambda: tg.track.ground_table(track, ground, speeds, x_extent=1.0))
    static = abs(complex(tg.track.moving_load(track, ground, 1e-3, x=x, method="direct")["rail"].values[0]))

    print(
        f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}; seed 000 track "
        f"(b = {track.half_width} m) on the seed 000 ground, constant unit load, rail deflection at the load"
    )
    print(f"{'case':44s} {'time [s]':>9s} {'/ one speed':>12s}")
    print(f"{'one speed, 83 m/s, direct':44s} {t_one:9.2f} {1.0:12.2f}")
    rows = [
        (f"{speeds.size} speeds, tabulated (table included)", t_tab),
        (f"  of which the table ({table.values.shape[1]} x {table.values.shape[2]})", t_table),
    ]
    if not args.no_direct_sweep:
        direct, t_direct = timed(lambda: tg.track.moving_load(track, ground, speeds, x=x, method="direct"))
        rows.append((f"{speeds.size} speeds, direct", t_direct))
        rows.append(("  mean direct time per speed", t_direct / speeds.size))
    for name, t in rows:
        print(f"{name:44s} {t:9.2f} {t / t_one:12.2f}")
    if not args.no_direct_sweep:
        diff = np.abs(tab["rail"] - direct["rail"]).values[:, 0] / np.abs(direct["rail"]).values[:, 0]
        print(f"largest relative difference, tabulated vs direct: {diff.max():.2e}")
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak memory (max RSS): {peak_mb:.0f} MB")

    amp = np.abs(tab["rail"].values[:, 0]) / static
    i = int(np.argmax(amp))
    print(
        f"c -> 0 deflection {static:.4e} m/N; sweep peak x{amp[i]:.3f} at {speeds[i]:.1f} m/s; "
        f"one-speed deflection at 83 m/s x{abs(complex(one['rail'].values[0])) / static:.3f}"
    )
    ratio = t_tab / t_one
    print(f"target: sweep <= 5 x one speed: {ratio:.2f} -> {'met' if ratio <= 5 else 'NOT met'}")


if __name__ == "__main__":
    main()
