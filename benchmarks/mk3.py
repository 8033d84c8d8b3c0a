"""Benchmark: the full seed 000 output-4 case at one speed (TGV ``ispect = 4``).

The Mk3 coach on the seed 000 track and ground at 25 m/s: the one-sided
power spectra of the rail and of the ground at 256 offsets (0 ... 63.75 m
every 0.25 m), spectral frequencies 1 ... 100 Hz, due to the quasi-static
loads and to the 95 excitation frequencies of seed 000 (0.25 ... 10 Hz every
0.25 Hz, 12 ... 120 Hz every 2 Hz) with the FRA low-level irregularity.
Prints the time (Numba compiled beforehand) and the peak memory, against a
reference run in the same process: the same case at one excitation frequency
and one offset, and the stages of the full case (the ground table, the
wheel-rail forces, the transfer to the ground at the offsets, the rest). The
peak memory is the process's max RSS (which holds the compiled kernels and the
libraries, about 250 MB before any case) and the peak of the full case's
allocations under tracemalloc (a second run of it, untimed).

    python benchmarks/mk3.py [--speed 25] [--work]

Targets: under 60 s and 2 GB (issue 5); under 10 s and at most 2 times the reference (issue 9); under 2.5 s
and 0.5 GB, both max RSS and tracemalloc's peak (issue 25), the time restated as under 7.5 s (the table, the
strip integrals of 95 excitation frequencies and the transfer to 256 offsets: benchmarks/README.md).
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import tracemalloc

os.environ.setdefault("TQDM_DISABLE", "1")

import numpy as np

import tgvkit as tg


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--speed", type=float, default=25.0)
    parser.add_argument(
        "--work",
        action="store_true",
        help="also count the work each case needs (strip integrals' gamma points, transfer rows)",
    )
    args = parser.parse_args()
    coach = tg.database.vehicle("Mk3 coach")
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    frequency = np.arange(1.0, 101.0)
    offsets = np.arange(256) * 0.25
    irregularity = {"model": "fra", "roughness": "low"}

    def case(excitation, y):
        return tg.spectra.power_spectra(
            coach, track, ground, args.speed, frequency, y, irregularity=irregularity, excitation_frequency=excitation
        )

    case([10.0, 20.0], [10.0])  # compile the kernels (the exact sums)
    case(tg.spectra.excitation_set()[:8], offsets[:16])  # and the FFT path, with lines (8 rows per frequency)
    # the ground table each run builds (shared by all its excitations and offsets), timed apart
    # (tgvkit.coupling.table_for calls the tabulate of tgvkit.coupling.tables: the one wrapped here)
    tables = []
    tabulate = tg.coupling.tables.tabulate

    def timed_tabulate(*a, **k):
        t = time.perf_counter()
        table = tabulate(*a, **k)
        tables.append((time.perf_counter() - t, table.values.shape[1] * table.values.shape[2]))
        return table

    tg.coupling.tables.tabulate = timed_tabulate
    # and the wheel-rail forces (the rail receptances at every excitation frequency) and the transfer to the
    # ground at the offsets, each apart
    stages = {"forces": [], "transfer": []}
    originals = {"forces": tg.spectra.wheel_rail_forces, "transfer": tg.spectra.transfer}

    def timer(name):
        def run(*a, **k):
            t = time.perf_counter()
            out = originals[name](*a, **k)
            stages[name].append(time.perf_counter() - t)
            return out

        return run

    tg.spectra.wheel_rail_forces, tg.spectra.transfer = timer("forces"), timer("transfer")
    t0 = time.perf_counter()
    case([10.0], [10.0])
    t_ref = time.perf_counter() - t0
    ref_tables = list(tables)
    ref_stages = {name: sum(t) for name, t in stages.items()}
    for t in stages.values():
        t.clear()
    t0 = time.perf_counter()
    full = case(None, offsets)
    t_full = time.perf_counter() - t0
    full_tables = tables[len(ref_tables) :]
    full_stages = {name: sum(t) for name, t in stages.items()}
    tg.coupling.tables.tabulate = tabulate
    tg.spectra.wheel_rail_forces, tg.spectra.transfer = originals["forces"], originals["transfer"]
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    del full
    tracemalloc.start()
    full = case(None, offsets)
    traced = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    n_exc = tg.spectra.excitation_set().size
    print(
        f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}; Mk3 coach at "
        f"{args.speed:g} m/s on the seed 000 track and ground"
    )
    print(f"{'case':58s} {'time [s]':>9s} {'ratio':>7s}")
    print(f"{'reference: 1 excitation frequency, 1 offset':58s} {t_ref:9.2f} {1.0:7.2f}")
    print(
        f"{f'output 4: {n_exc} excitation + quasi-static, 100 frequencies, 256 offsets':58s} {t_full:9.2f} "
        f"{t_full / t_ref:7.2f}"
    )
    for name, run, t, st in (
        ("reference", ref_tables, t_ref, ref_stages),
        ("output 4", full_tables, t_full, full_stages),
    ):
        built = sum(b for b, _ in run)
        print(
            f"  {name}: ground table {built:.2f} s ({sum(n for _, n in run) / 1e6:.2f} M nodes), wheel-rail "
            f"forces {st['forces']:.2f} s, transfer {st['transfer']:.2f} s, the rest "
            f"{t - built - st['forces'] - st['transfer']:.2f} s"
        )
    print(f"peak memory: max RSS {peak:.0f} MB; the full case's allocations (tracemalloc's peak) {traced:.0f} MB")
    v = full["w_velocity_psd"].sel(offset=10.0)
    print(
        "check: ground velocity PSD at 10 m, 10/40/80 Hz: "
        + ", ".join(f"{float(v.sel(frequency=f)):.3e}" for f in (10.0, 40.0, 80.0))
        + " m2 s-2 Hz-1"
    )
    ok = t_full < 60 and peak < 2048
    print(f"target: < 60 s and < 2 GB -> {'met' if ok else 'NOT met'}")
    ok = t_full < 10 and t_full < 2 * t_ref
    print(f"target: < 10 s and < 2 x the reference -> {'met' if ok else 'NOT met'}")
    ok = t_full < 2.5 and peak < 512 and traced < 512
    print(
        f"target (issue 25): < 2.5 s and < 0.5 GB (max RSS and tracemalloc) -> {'met' if ok else 'NOT met'} "
        f"(load {os.getloadavg()[0]:.2f}; run it idle)"
    )
    # restated (issue 25, benchmarks/README.md): the table, the strip integrals of 95 excitation frequencies and
    # the transfer to 256 offsets are the floor of the design
    ok = t_full < 7.5 and peak < 512 and traced < 512
    print(f"restated target (issue 25): < 7.5 s and < 0.5 GB -> {'met' if ok else 'NOT met'}")
    if args.work:
        work(coach, track, ground, args.speed, frequency, offsets)


def work(coach, track, ground, speed, frequency, offsets):
    """The work each case needs whatever the implementation: the strip integrals of the rail receptances
    (their rows and gamma points, tgvkit.coupling.strip_quadrature) and the distinct rows of the transfer."""
    b = track.half_width
    print("work (tg.coupling.strip_quadrature's points on the default grids; rows of the transfer):")
    for name, fe in (("reference", np.array([10.0])), ("output 4", tg.spectra.excitation_set())):
        dx = tg.interaction.separations(coach)
        extent = max(float(np.abs(dx).max()), 1.0)
        rows = summed = points = 0
        for f in fe:
            beta, _ = tg.track.default_wavenumbers(track, ground, speed, f, x_extent=extent, graded=True)
            keep = np.abs(beta) <= tg.track.decoupled_wavenumber(track)
            omega = 2 * np.pi * f - beta[keep] * speed
            edges, steps = tg.coupling.strip_quadrature(ground, beta[keep], omega, b, graded=True)
            with np.errstate(invalid="ignore", divide="ignore"):
                panels = np.where(steps > 0, np.ceil(np.diff(edges, axis=1) / (3 * steps)), 0.0)
            rows, summed, points = rows + beta.size, summed + keep.sum(), points + 3 * panels.sum()
        fe0 = np.concatenate([[0.0], fe])
        w = np.tile(2 * np.pi * np.concatenate([frequency, -frequency]), fe0.size)
        beta = tg.spectra.doppler_wavenumber(np.repeat(2 * np.pi * fe0, 2 * frequency.size), w, speed)
        distinct = np.unique(np.round(np.c_[np.abs(beta), np.abs(w)], 12), axis=0).shape[0]
        n_y = 1 if name == "reference" else offsets.size
        print(
            f"  {name}: rail receptances {rows} wavenumber rows, {summed} with a strip integral, "
            f"{points / 1e6:.1f} M gamma points; transfer {beta.size} rows ({distinct} distinct up to "
            f"(+-beta, +-omega)) to {n_y} offsets"
        )
    # the alternative of a frequency grid shared by all excitations: a beta step of 2 pi 0.0625 Hz / c puts
    # the strip integrals' rows of every excitation (multiples of 0.25 Hz) on one 0.0625 Hz lattice of
    # frequencies, so that they could take G from lines of one frequency (tg.coupling.line_plan)
    fe = tg.spectra.excitation_set()
    step = 2 * np.pi * 0.0625 / speed
    limit = tg.track.decoupled_wavenumber(track)
    beta0 = (np.arange(-int(limit / step) - 1, int(limit / step) + 1) + 0.5) * step
    beta0 = beta0[np.abs(beta0) <= limit]
    beta = np.tile(beta0, fe.size)
    omega = np.round(np.repeat(2 * np.pi * fe, beta0.size) - beta * speed, 9)
    edges, _ = tg.coupling.strip_quadrature(ground, beta, omega, b, graded=True)
    plan = tg.coupling.line_plan(ground, omega, np.abs(beta), np.hypot(beta, edges[:, -1]))
    print(
        f"  output 4 on a shared frequency lattice (0.0625 Hz): {beta.size} strip integrals on "
        f"{np.unique(omega).size} frequencies, {plan[1].size} lines of {plan[3].sum() / 1e6:.2f} M nodes in all"
    )


if __name__ == "__main__":
    main()
