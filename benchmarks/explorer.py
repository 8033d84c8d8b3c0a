"""Benchmark: the VehicleExplorer's updates (tgvkit.widgets, issue 25 row b).

The default explorer (the seed 000 track and ground, the database's vehicles and trains, 40 excitation and 60
spectral frequencies, the ground point at 10 m): its construction, the first update (the Mk3 coach at
25 m/s: the first draw, with the ground table), a new speed (45 m/s), a vehicle change at a prepared speed
(the Thalys traction car), a train's first update (the Thalys set at 45 m/s) and a new speed for the train
(80 m/s). Each update is timed with its drawing (``update`` computes and draws; ``last_update_seconds`` is
the computation alone). Numba compiled beforehand (a throw-away explorer on a small grid). Prints the peak
memory (max RSS), the load (run it on an idle machine: load under 0.5) and, with ``--save PATH``, writes the
data of every update (``.npz``) for a comparison of two versions (``--compare OLD.npz``).

    python benchmarks/explorer.py [--save new.npz] [--compare old.npz]

Targets (issue 25): first draw < 3 s, a new speed < 1 s, a vehicle change < 1 s, a train's first draw < 3 s
(with its status line), a new speed for a train < 3 s; restated where the design cannot meet them (the strip
integrals of the 40 excitation frequencies, the table's coverage and the transforms: benchmarks/README.md):
first draw < 5 s, a new speed < 4 s, a train's first draw and new speed < 8 s.
"""

from __future__ import annotations

import argparse
import os
import resource
import time

os.environ.setdefault("TQDM_DISABLE", "1")

import matplotlib

matplotlib.use("Agg")

import numpy as np

import tgvkit as tg

#: (update, values, the issue's target [s], the target restated where the design cannot meet it [s]: the strip
#: integrals of the 40 excitation frequencies, the table's coverage and the transforms, benchmarks/README.md)
STEPS = (
    ("first draw (Mk3 coach, 25 m/s)", {"speed": 25.0}, 3.0, 5.0),
    ("new speed (45 m/s)", {"speed": 45.0}, 1.0, 4.0),
    ("vehicle change (Thalys traction car)", {"vehicle": "Thalys traction car"}, 1.0, 1.0),
    ("new speed (80 m/s)", {"speed": 80.0}, 1.0, 4.0),
    ("train's first draw (Thalys, 80 m/s)", {"vehicle": "Thalys"}, 3.0, 8.0),
    ("train's new speed (Thalys, 45 m/s)", {"speed": 45.0}, 3.0, 8.0),
)

KEYS = ("force_rms", "force_psd", "ground_velocity_psd")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--save", help="write the data of every update to this .npz")
    parser.add_argument("--compare", help="an .npz of --save (another version) to compare the data with")
    args = parser.parse_args()
    # compile the kernels on a small grid (the first explorer of a process pays it)
    small = tg.widgets.VehicleExplorer(
        vehicles=["Mk3 coach"], excitation_frequencies=np.linspace(10, 80, 4), frequencies=np.linspace(5, 80, 8)
    )
    small.update(speed=25.0)
    a = np.random.default_rng(0).random((600, 600))
    t0 = time.perf_counter()
    for _ in range(10):
        np.linalg.solve(a, a)
    yardstick = time.perf_counter() - t0
    t0 = time.perf_counter()
    explorer = tg.widgets.VehicleExplorer()
    t_new = time.perf_counter() - t0
    print(f"load: {os.getloadavg()[0]:.2f}; yardstick (10 solves of 600 x 600): {yardstick:.2f} s")
    print(f"construct: {t_new:.2f} s")
    print(f"{'update':42s} {'time [s]':>9s} {'target':>8s} {'restated':>9s}  status line before it")
    saved = {}
    for name, values, target, restated in STEPS:
        try:
            status = explorer.pending(**{**explorer.values, **values})
            t0 = time.perf_counter()
            data = explorer.update(**values)
        except ValueError as err:  # (a version whose list holds no trains)
            print(f"{name:42s} refused: {err}"[:160])
            continue
        dt = time.perf_counter() - t0
        verdict = "met" if dt < target else ("restated met" if dt < restated else "NOT met")
        limits = f"{'< ' + format(target, 'g'):>8s} {'< ' + format(restated, 'g'):>9s}"
        print(f"{name:42s} {dt:9.2f} {limits}  {verdict}: {status}")
        shown = f"{explorer.values['vehicle']} at {explorer.values['speed']:g} m/s"
        for key in KEYS:
            saved[f"{shown}|{key}"] = data[key].values
    print(f"peak memory (max RSS): {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    if args.save:
        np.savez(args.save, **saved)
    if args.compare:
        old = np.load(args.compare)
        print("the data against --compare (largest relative difference):")
        for key in saved:
            if key in old.files:
                a, b = saved[key], old[key]
                rel = float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))
                print(f"  {key:70s} {rel:.2e}")


if __name__ == "__main__":
    main()
