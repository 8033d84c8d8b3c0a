"""Benchmark: calls on a prepared Scenario (one ground table per study) against the same calls made plainly.

The Mk3 coach on the seed 000 track and ground at 25 m/s, 100 spectral frequencies, the 95 excitation
frequencies of seed 000 and the FRA low-level irregularity. Prints the time to prepare the scenario (its
ground table), then on the prepared scenario

- the rail deflection at one new speed (targets: under 0.2 s),
- a second ``power_spectra`` with other offsets, and one with another irregularity (target: under 0.5 s),

each against the same call without the scenario (which builds its own table) in the same run.

    python benchmarks/scenario.py
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("TQDM_DISABLE", "1")

import numpy as np

import tgvkit as tg


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main():
    irregularity = {"model": "fra", "roughness": "low"}
    offsets = [10.0]
    s = tg.Scenario("Mk3 coach", "seed000", "seed000", speeds=[25.0], offsets=offsets, irregularity=irregularity)
    # compile the kernels on a small scenario first
    small = tg.Scenario(
        "Mk3 coach",
        "seed000",
        "seed000",
        speeds=[25.0],
        frequencies=[10.0],
        excitation_frequencies=[10.0],
        offsets=offsets,
        irregularity=irregularity,
    )
    small.power_spectra()
    small.moving_load(31.0, x=[0.0])
    rows = []
    t_prep, _ = timed(lambda: s.table(0.0))
    rows.append(("prepare: the scenario's ground table", t_prep, None))
    s.power_spectra()  # the first call on the prepared scenario
    t, _ = timed(lambda: s.moving_load(31.0, x=[0.0]))
    t_plain, _ = timed(lambda: tg.track.moving_load(s.track, s.ground, 31.0, x=[0.0]))
    rows.append(("rail deflection at a new speed (31 m/s)", t, t_plain))
    t, _ = timed(lambda: s.power_spectra(offsets=[5.0, 20.0]))
    t_plain, _ = timed(
        lambda: tg.spectra.power_spectra(
            s.train, s.track, s.ground, 25.0, s.frequencies, [5.0, 20.0], irregularity=irregularity
        )
    )
    rows.append(("power_spectra, other offsets (5, 20 m)", t, t_plain))
    t, _ = timed(lambda: s.power_spectra(irregularity={"model": "fra", "roughness": "high"}))
    rows.append(("power_spectra, another irregularity", t, None))
    print(
        f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}; {s}; "
        f"ground tables built: {s.table_builds}"
    )
    print(f"{'case':46s} {'scenario [s]':>13s} {'plain call [s]':>15s} {'ratio':>7s}")
    for name, a, b in rows:
        plain = f"{b:15.3f}" if b is not None else f"{'':15s}"
        ratio = f"{a / b:7.3f}" if b is not None else ""
        print(f"{name:46s} {a:13.3f} {plain} {ratio}")
    new_speed, offsets_t, irr_t = rows[1][1], rows[2][1], rows[3][1]
    ok = new_speed < 0.2 and offsets_t < 0.5 and irr_t < 0.5
    print(f"targets: new speed < 0.2 s, second power_spectra < 0.5 s -> {'met' if ok else 'NOT met'}")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
