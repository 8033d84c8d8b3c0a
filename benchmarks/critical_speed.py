"""Benchmark: critical speed by both definitions and surface-wave dispersion, against reference runs here.

The case of Deltares' TrainCritSpeed README (``tg.examples.traincritspeed_track()`` and
``traincritspeed_ground()``). TrainCritSpeed itself is not fetched; in the same process this runs

- a re-implementation of its crossing definition, written here from its description (the free track with the
  ballast as an elastic rod, the real part of the determinant, a root in k at each of 100 frequencies of
  ``linspace(0.1, 250)`` rad/s; disba for the soil's fundamental mode; linear interpolation of the crossing),
- disba for 20 frequencies x 2 modes,

and against them, warm:

- ``critical_speed(definition="crossing")`` (target: under 0.1 s, within 1e-3 of 78.22 m/s),
- ``critical_speed(definition="coupled")`` for soil loss factors 0.1, 0.05, 0.02 and 0 (target: under 1 s),
  against the former way for 0.1 and 0.05 (a tabulated ``moving_load`` sweep of 40 speeds from 0.3 to 1.6
  times the smallest Rayleigh speed and a golden-section refinement; 16 s for 0.02, and no table for 0),
- the same on the grounds of issue 25 (target: under 1 s on every ground): an inverted profile (1.5 m of
  200 MPa over 3 m of 20 MPa on 100 MPa) and a thin stiff top (0.2 m of 300 MPa on 40 MPa), which took 1.56 s
  and 22.8 s before (main at dca4073, idle), with the critical speed they found then,
- ``tg.ground.dispersion`` for 20 frequencies x 2 modes (target: within 2 times disba), idle and with both
  cores kept busy by other processes (the small problem runs on one thread).

    python benchmarks/critical_speed.py
"""

from __future__ import annotations

import multiprocessing
import os
import time

os.environ.setdefault("TQDM_DISABLE", "1")

import math

import numpy as np
from scipy.optimize import brentq

import tgvkit as tg

PUBLISHED = 78.22  # m/s, TrainCritSpeed's README
PUBLISHED_TIME = 6.4  # s, TrainCritSpeed on this machine (issue 10)


#: issue 25's grounds beyond TrainCritSpeed's: (name, ground, critical speed [m/s] and seconds before, idle)
ISSUE_25 = (
    (
        "inverted profile",
        tg.Ground(
            (tg.Layer(1.5, 200e6, 0.3, 2000, 0.05), tg.Layer(3.0, 20e6, 0.3, 1800, 0.05)),
            tg.Layer(math.inf, 100e6, 0.3, 2000, 0.05),
        ),
        90.9811,
        1.56,
    ),
    (
        "0.2 m stiff top",
        tg.Ground((tg.Layer(0.2, 300e6, 0.3, 2000, 0.05),), tg.Layer(math.inf, 40e6, 0.3, 1800, 0.05)),
        88.3065,
        22.8,
    ),
)


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def disba_model(ground):
    layers = ground.layers + (ground.base,)
    return np.array(
        [
            [
                layer.thickness / 1e3 if np.isfinite(layer.thickness) else 1.0,
                layer.compression_wave_speed / 1e3,
                layer.shear_wave_speed / 1e3,
                layer.density / 1e3,
            ]
            for layer in layers
        ]
    ).T


def reference_crossing(ground):
    """The crossing definition as TrainCritSpeed describes it, independently of tgvkit's track and ground code."""
    from disba import PhaseDispersion

    ei, m_rail, k_pad, c_pad, m_sleeper = 1.29e7, 120.0, 5e8, 2.5e5, 490.0
    e_b, h_b, area, rho_b = 130e6, 0.35, 1.25, 1700.0
    cp = np.sqrt(e_b / rho_b)
    omega = np.linspace(0.1, 250.0, 100)

    def det(k, w):
        kp = k_pad + 1j * w * c_pad
        rod = e_b * area * w / cp
        a, b = rod / np.tan(w * h_b / cp), -rod / np.sin(w * h_b / cp)
        mat = np.array([[ei * k**4 + kp - m_rail * w**2, -kp, 0], [-kp, kp + a - m_sleeper * w**2, b], [0, b, a]])
        return np.linalg.det(mat).real

    c_track = np.array([w / brentq(det, 1e-3, 1e3, args=(w,)) for w in omega])
    pd = PhaseDispersion(*disba_model(ground))
    r = pd(np.sort(2 * np.pi / omega), mode=0, wave="rayleigh")
    c_soil = np.interp(omega, np.sort(2 * np.pi / r.period), (r.velocity * 1e3)[np.argsort(2 * np.pi / r.period)])
    diff = c_track - c_soil
    i = int(np.flatnonzero(diff[:-1] * diff[1:] <= 0)[0])
    t = -diff[i] / (diff[i + 1] - diff[i])
    return float(c_track[i] + t * (c_track[i + 1] - c_track[i]))


def former_coupled(track, ground):
    """The critical speed as tgvkit found it before: a tabulated moving_load sweep, then golden sections."""
    grid = np.linspace(0.3, 1.6, 40) * min(ground.min_rayleigh_speed, 1e9)
    table = tg.track.ground_table(track, ground, grid, x_extent=1.0)

    def deflection(c):
        return abs(complex(tg.track.moving_load(track, ground, float(c), x=[0.0], table=table)["rail"].values[0]))

    values = [deflection(c) for c in grid]
    i = int(np.argmax(values))
    lo, hi = grid[i - 1], grid[i + 1]
    ratio = (np.sqrt(5) - 1) / 2
    a, b = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
    fa, fb = deflection(a), deflection(b)
    while hi - lo > 0.005 * grid[i]:
        if fa > fb:
            hi, b, fb = b, a, fa
            a = hi - ratio * (hi - lo)
            fa = deflection(a)
        else:
            lo, a, fa = a, b, fb
            b = lo + ratio * (hi - lo)
            fb = deflection(b)
    return 0.5 * (lo + hi)


def _burn(stop):
    while not stop.is_set():
        sum(i * i for i in range(10000))


def dispersion_times(ground, freq, repeat=50):
    from disba import PhaseDispersion

    pd = PhaseDispersion(*disba_model(ground))
    periods = np.sort(1 / freq)
    t_disba, _ = best_of(lambda: [pd(periods, mode=m, wave="rayleigh") for m in range(2)], repeat)
    t_tg, _ = best_of(lambda: tg.ground.dispersion(ground, freq, modes=2), repeat)
    return t_tg, t_disba


def main():
    track = tg.examples.traincritspeed_track()
    layered = tg.examples.traincritspeed_ground()
    freq = np.linspace(5.0, 100.0, 20)
    # compile and warm
    tg.track.critical_speed(track, layered, definition="crossing")
    tg.track.critical_speed(track, tg.examples.traincritspeed_ground(0.1))
    tg.ground.dispersion(layered, freq, modes=2)
    reference_crossing(layered)

    t_ref, c_ref = best_of(lambda: reference_crossing(layered), 3)
    t_cross, ds = best_of(lambda: tg.track.critical_speed(track, layered, definition="crossing"), 5)
    c_cross = float(ds["critical_speed"])
    print(f"TrainCritSpeed (published): {PUBLISHED:.2f} m/s; {PUBLISHED_TIME:.1f} s measured for it on this machine")
    print(f"re-implementation here:     {c_ref:.4f} m/s in {t_ref:.3f} s")
    print()
    print(f"{'call':44s} {'value [m/s]':>12s} {'time [s]':>9s} {'ratio':>9s}  target (ratio: reference / tgvkit)")
    print(
        f"{'crossing (Mezher)':44s} {c_cross:12.4f} {t_cross:9.4f} {t_ref / t_cross:9.1f}  "
        f"< 0.1 s: {'met' if t_cross < 0.1 else 'NOT met'}; "
        f"{abs(c_cross / PUBLISHED - 1):.1e} from 78.22 (< 1e-3: "
        f"{'met' if abs(c_cross / PUBLISHED - 1) < 1e-3 else 'NOT met'})"
    )
    for eta in (0.1, 0.05, 0.02, 0.0):
        ground = tg.examples.traincritspeed_ground(eta)
        t, ds = best_of(lambda g=ground: tg.track.critical_speed(track, g), 2)
        label = f"coupled, soil loss factor {eta:g}" + (" (elastic)" if eta == 0 else "")
        print(
            f"{label:44s} {float(ds['critical_speed']):12.4f} {t:9.4f} {'':9s}  "
            f"< 1 s: {'met' if t < 1 else 'NOT met'}; {len(ds['speed'])} speeds, amplification "
            f"{float(ds['amplification']):.3f}"
        )
        if eta >= 0.05:
            import warnings

            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t_old, c_old = best_of(lambda g=ground: former_coupled(track, g), 1)
            print(f"{'  the former way (tabulated sweep)':44s} {c_old:12.4f} {t_old:9.4f} {t_old / t:9.1f}")
    for name, ground, c_before, t_before in ISSUE_25:
        tg.track.critical_speed(track, ground)  # warm
        t, ds = best_of(lambda g=ground: tg.track.critical_speed(track, g), 2)
        c = float(ds["critical_speed"])
        print(
            f"{'coupled, ' + name:44s} {c:12.4f} {t:9.4f} {t_before / t:9.1f}  "
            f"< 1 s: {'met' if t < 1 else 'NOT met'}; {len(ds['speed'])} speeds, before {c_before:.4f} m/s "
            f"({c / c_before - 1:+.1e}) in {t_before:g} s (ratio: before / now)"
        )
    print(f"(load: {os.getloadavg()[0]:.2f}; measure on an idle machine, load under 0.5)")
    print()
    t_tg, t_disba = dispersion_times(layered, freq)
    print(
        f"{'ground.dispersion, 20 f x 2 modes':44s} {'':12s} {t_tg:9.5f} {t_disba / t_tg:9.2f}  "
        f"disba {t_disba:.5f} s; within 2x: {'met' if t_tg <= 2 * t_disba else 'NOT met'}"
    )
    stop = multiprocessing.Event()
    burners = [multiprocessing.Process(target=_burn, args=(stop,)) for _ in range(os.cpu_count() or 2)]
    for p in burners:
        p.start()
    try:
        time.sleep(0.5)
        t_tg, t_disba = dispersion_times(layered, freq, repeat=20)
    finally:
        stop.set()
        for p in burners:
            p.join()
    print(
        f"{'  the same, every core busy':44s} {'':12s} {t_tg:9.5f} {t_disba / t_tg:9.2f}  "
        f"disba {t_disba:.5f} s; within 2x: {'met' if t_tg <= 2 * t_disba else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
