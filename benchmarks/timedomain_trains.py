"""Benchmark: whole trains in the time domain (issue 27, points 1 and 7).

``tg.timedomain.simulate`` for trains of 1, 4 and 13 Mk3 coaches (23 m apart; 4, 16 and 52 wheelsets) and for the
Thalys set (10 vehicles on 13 bogies, 26 wheelsets), on the seed 003 reference track over an AAR class 2 profile
(``tg.irregularity.profile("aar", ..., seed=3, track_class=2)``) at 80 m/s, after a warm-up call that compiles the
kernels: the wall time (set-up included), the time per simulated second and per wheelset, and the peak memory
(``resource``'s max RSS and tracemalloc's peak of the run). Time and memory should grow linearly with the wheelsets.

    python benchmarks/timedomain_trains.py [--duration 0.2] [--thalys 2.0]

Targets: time and memory per wheelset within 2 x of the one-coach train's from 1 to 13 coaches (linear growth);
the Thalys set for 2 s of simulated time under 10 s (issue 27). Measured idle (2026-12-22): 0.29, 0.17 and 0.30 s
per simulated second and wheelset for 1, 4 and 13 coaches; the Thalys set 9.7 s (27.7 s before the Schur
complement of the contact forces, tgvkit.timedomain.simulation.SCHUR_MIN_DOFS).
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import tracemalloc

os.environ.setdefault("TQDM_DISABLE", "1")

import tgvkit as tg


def run(train, track, speed, duration, profile):
    tracemalloc.start()
    t0 = time.perf_counter()
    ds = tg.timedomain.simulate(train, track, speed, irregularity=profile, duration=duration, record_every=10)
    wall = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return ds, wall, peak


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=0.2, help="simulated seconds of the coach trains")
    parser.add_argument("--thalys", type=float, default=2.0, help="simulated seconds of the Thalys set")
    args = parser.parse_args()
    track = tg.timedomain.seed003_track()
    speed = 80.0
    coach = tg.database.vehicle("Mk3 coach")
    thalys = tg.database.train("Thalys")
    longest = speed * max(args.duration, args.thalys) + 13 * 23.0 + 50.0
    profile = tg.irregularity.profile("aar", longest, 0.01, seed=3, track_class=2)
    run(tg.Train((coach, coach), spacing=23.0), track, speed, 0.002, profile)  # compile
    print(f"cores: {os.cpu_count()}, load: {os.getloadavg()[0]:.2f}; seed 003 track, AAR class 2, {speed:g} m/s")
    print(f"{'case':44s} {'wall [s]':>9s} {'s / sim s':>10s} {'per wheelset':>13s} {'tracemalloc [MB]':>17s}")
    per = {}
    for n in (1, 4, 13):
        train = tg.Train((coach,) * n, spacing=23.0) if n > 1 else tg.Train((coach,))
        ds, wall, peak = run(train, track, speed, args.duration, profile)
        rate = wall / args.duration
        per[n] = (rate / train.number_of_wheelsets, peak / train.number_of_wheelsets)
        name = f"{n} Mk3 coach{'es' if n > 1 else ''} ({train.number_of_wheelsets} wheelsets), {args.duration:g} s"
        print(f"{name:44s} {wall:9.2f} {rate:10.2f} {rate / train.number_of_wheelsets:13.3f} {peak:17.1f}")
    ds, wall, peak = run(thalys, track, speed, args.thalys, profile)
    name = f"Thalys (26 wheelsets), {args.thalys:g} s"
    print(f"{name:44s} {wall:9.2f} {wall / args.thalys:10.2f} {wall / args.thalys / 26:13.3f} {peak:17.1f}")
    print(f"peak memory (max RSS): {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    growth = max(per[13][0] / per[1][0], per[4][0] / per[1][0])
    print(
        f"target: time per wheelset within 2 x of one coach's -> {'met' if growth <= 2 else 'NOT met'} ({growth:.2f})"
    )
    memory = max(per[13][1] / per[1][1], per[4][1] / per[1][1])
    verdict = "met" if memory <= 2 else "NOT met"
    print(f"target: memory per wheelset within 2 x of one coach's -> {verdict} ({memory:.2f})")
    scaled = wall * 2.0 / args.thalys
    verdict = "met" if scaled < 10 else "NOT met"
    print(f"target: the Thalys set, 2 s of simulated time, < 10 s -> {verdict} ({scaled:.1f} s)")


if __name__ == "__main__":
    main()
