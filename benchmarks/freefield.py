"""Benchmark: the time to propagate one second of forces from 200 sleepers to 8 receivers
(``tg.freefield.ground_velocity``), against a direct time-domain superposition in the same run (issue 13 item 4).

The seed 003 soil as a half-space (E = 146 MPa, nu = 0.28, rho = 2000 kg m-3, loss factor 0.05); 200 sleepers
at x = -72 ... 71.28 m every 0.72 m on y = 0; receivers at x = 0, y = 2, 4, 6, 8, 10, 12, 15 and 20 m; 1 s of
sleeper forces at 1 kHz: a train of 4-axle coaches at 100 km/h whose every wheel spreads its load over the
sleepers as the influence line of a beam on an elastic foundation (peak 25 kN on the sleeper under the wheel), the
wheel loads with a random dynamic part (5 %, 10-80 Hz), all faded in over the first 0.1 s so that the forces start
at zero (``ground_velocity`` takes the first instant's loads as applied long before, and the last ones as
held after). Output at the forces' sampling (``sampling=1000``), band limit ``--max-frequency`` (default 150 Hz,
``tg.freefield.MAX_FREQUENCY``), over the forces' second and on until the response has decayed (``attrs["end"]``).

- ``tg.freefield.transfer`` once, on the record that ``ground_velocity`` chooses (its ``attrs["record"]``);
- ``ground_velocity`` with those transfer functions (best of ``--repeat``): the propagation itself (FFT of the
  forces, product with the transfer functions, sum over the sleepers, inverse FFT), all three components;
- ``ground_velocity`` without them (the transfer functions built inside: what one call costs);
- ``transfer`` on the record of the earlier rule (the forces' span plus ``4 r_max / c_R + 0.5`` s, 3.456 s): the
  same work as before the change of rule, to compare the chunked computation (with its progress bar) with the
  single block it replaced;
- the reference, a direct superposition in time of the vertical velocity: the step responses ``g_sr`` from the
  same transfer functions (the velocity due to a load that steps up by 1 N at a sample: the inverse FFT of
  ``i omega w_sr / (1 - exp(-i omega dt))`` times the same taper, at the output sampling), convolved with each
  force history's backward differences by ``np.convolve`` (a direct sum, no FFT) and summed over the sleepers:
  causal (lags 0 and up, the physical superposition) and two-sided (lags from -0.999 s, the same arithmetic as
  the FFT's circular convolution); and the largest difference of each from ``ground_velocity``.

    python benchmarks/freefield.py [--max-frequency 150] [--repeat 5] [--direct-repeat 2]

Target (issue 13): the transfer functions computed once and reused; the propagation, reusing them, much faster than
the direct superposition; the two-sided direct sum equal to ``ground_velocity`` to rounding (< 1e-9 of the peak).

The transfer functions are built by ``transfer(..., max_frequency=max_frequency)`` on the record
``ground_velocity`` chose (their last frequency is the first of the record at or above ``max_frequency``).
Reuse is checked by counting the calls to ``tgvkit.freefield.transfer``.

The causal direct sum is not expected to agree closely: the band-limited (tapered) step responses ring before
t = 0, most at the nearest sleeper-receiver distances (where the Rayleigh arrival is sharp; it falls with the
band limit and hardly depends on the loss factor), and ``ground_velocity``'s result contains that precursor. The
full 150 Hz band runs in about a minute on 2 cores (most of it the transfer functions, three times: inside
``ground_velocity``, given, and on the earlier rule's record); no reduction of the band was needed.
"""

from __future__ import annotations

import argparse
import os
import resource
import time

os.environ.setdefault("TQDM_DISABLE", "1")

import numpy as np
import scipy.fft
import xarray as xr

import tgvkit as tg
import tgvkit.freefield as _freefield

SPEED = 100 / 3.6  # [m s-1]
SLEEPER_SPACING = 0.72  # [m]
SLEEPER_PEAK = 25e3  # [N], on the sleeper under a wheel
BETA = 1 / 1.1  # [m-1], the track's decay wavenumber of the influence line
SAMPLING = 1000.0  # [Hz]
RECEIVER_Y = np.array([2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0])


def seed003_halfspace() -> tg.Ground:
    return tg.Ground((), tg.Layer(np.inf, 146e6, 0.28, 2000.0, 0.05))


def sleeper_forces(seed: int = 13) -> xr.DataArray:
    """1 s of sleeper forces (time, source) [N] at 1 kHz with ``x`` along ``source``, starting at zero."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(SAMPLING)) / SAMPLING
    x = np.arange(-100, 100) * SLEEPER_SPACING
    # coaches of 26 m, bogie centres 19 m apart, 2.5 m bogie wheelbase; the leading axle at x = 80 m at t = 0,
    # 8 coaches so that every sleeper is passed by a wheel within the second
    axles = np.concatenate([c * 26.0 + np.array([0.0, 2.5, 19.0, 21.5]) for c in range(8)])
    x_axle = 80.0 - axles[None, :] + SPEED * t[:, None]  # (time, axle)
    # a dynamic part of each wheel load: white noise band-passed to 10-80 Hz, 5 % rms
    spectrum = np.fft.rfft(rng.standard_normal((t.size, axles.size)), axis=0)
    f = np.fft.rfftfreq(t.size, 1 / SAMPLING)
    spectrum[(f < 10.0) | (f > 80.0)] = 0.0
    dynamic = np.fft.irfft(spectrum, n=t.size, axis=0)
    dynamic *= 0.05 / dynamic.std(axis=0)
    d = np.abs(x[None, None, :] - x_axle[:, :, None])  # (time, axle, source)
    influence = np.exp(-BETA * d) * (np.cos(BETA * d) + np.sin(BETA * d))
    values = SLEEPER_PEAK * np.einsum("ta,tas->ts", 1.0 + dynamic, influence)
    fade = np.where(t < 0.1, 0.5 * (1 - np.cos(np.pi * t / 0.1)), 1.0)
    values *= fade[:, None]
    return xr.DataArray(values, dims=("time", "source"), coords={"time": t, "x": ("source", x)}, attrs={"units": "N"})


def taper(freq, f_max):
    """``ground_velocity``'s raised cosine over the top fifth of the band (zero beyond ``f_max``)."""
    edge = 0.8 * f_max
    return np.where(freq <= edge, 1.0, 0.5 * (1 + np.cos(np.pi * np.clip((freq - edge) / (f_max - edge), 0, 1))))


def step_responses(tr, f_max, n, dt):
    """The vertical velocity due to a unit load step at a sample (sample, source, receiver), on the record's ``n``
    samples: the inverse FFT of ``i omega w(f) taper(f) / (1 - exp(-i omega dt))`` (1 / dt at 0 Hz); samples
    n - m are the times -m dt (the record is periodic)."""
    omega = 2 * np.pi * tr.frequency
    factor = np.full(omega.size, 1.0 / dt, dtype=complex)
    factor[1:] = 1j * omega[1:] / (1 - np.exp(-1j * omega[1:] * dt))
    full = np.zeros((n // 2 + 1,) + tr.w.shape[1:], dtype=complex)
    full[: tr.frequency.size] = tr.w * (factor * taper(tr.frequency, f_max))[:, None, None]
    return np.fft.irfft(full, n=n, axis=0)


def direct(values, g, n_out, two_sided):
    """sum_s sum_j d_s[j] g_sr[m - j] for m = 0 ... n_out - 1, d the backward differences of the forces (none at
    the first sample), by np.convolve (a direct sum), (time, receiver)."""
    d = np.diff(values, axis=0, prepend=values[:1])
    nt, ns = values.shape
    nr = g.shape[2]
    if two_sided:
        kernel = np.concatenate([g[-(nt - 1) :], g[:n_out]])  # lags -(nt - 1) ... n_out - 1
        first = nt - 1
    else:
        kernel = g[:n_out]  # lags 0 ... n_out - 1
        first = 0
    out = np.zeros((n_out, nr))
    for s in range(ns):
        f = d[:, s]
        for r in range(nr):
            out[:, r] += np.convolve(f, kernel[:, s, r])[first : first + n_out]
    return out


def best(fn, repeat):
    """(result, best wall time) of ``repeat`` calls."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return result, min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--max-frequency", type=float, default=_freefield.MAX_FREQUENCY)
    parser.add_argument("--repeat", type=int, default=5, help="repeats of ground_velocity (the best is kept)")
    parser.add_argument("--direct-repeat", type=int, default=2, help="repeats of the direct sums (the best is kept)")
    args = parser.parse_args()
    f_max = args.max_frequency
    ground = seed003_halfspace()
    forces = sleeper_forces()
    sources = np.c_[forces["x"].values, np.zeros(forces.sizes["source"])]
    receivers = np.c_[np.zeros(RECEIVER_Y.size), RECEIVER_Y]
    values = forces.values
    assert np.all(values[0] == 0.0)

    calls = [0]
    transfer = _freefield.transfer

    def counted(*a, **k):
        calls[0] += 1
        return transfer(*a, **k)

    _freefield.transfer = counted
    try:

        def velocity(tr=None):
            return tg.freefield.ground_velocity(
                forces, ground, receivers, max_frequency=f_max, sampling=SAMPLING, transfer_functions=tr
            )

        # without transfer functions: they are built inside (the record ground_velocity chooses is in its attrs)
        t0 = time.perf_counter()
        inside = velocity()
        t_inside = time.perf_counter() - t0
        record = inside.attrs["record"]
        n = int(round(record * SAMPLING))
        t0 = time.perf_counter()
        tr = transfer(ground, sources, receivers, duration=record, max_frequency=f_max)
        t_transfer = time.perf_counter() - t0
        before = calls[0]
        out, t_propagate = best(lambda: velocity(tr), args.repeat)
        reused = calls[0] == before
        # the earlier rule's record: the forces' span plus 4 r_max / c_R + 0.5 s, as many samples as next_fast_len
        r_max = float(np.hypot(sources[:, 0, None] - receivers[None, :, 0], receivers[None, :, 1]).max())
        earlier = (
            scipy.fft.next_fast_len(
                int(np.ceil((1.0 + 4 * r_max / ground.min_rayleigh_speed + 0.5) * SAMPLING)), real=True
            )
            / SAMPLING
        )
        t0 = time.perf_counter()
        tr_earlier = transfer(ground, sources, receivers, duration=earlier, max_frequency=f_max)
        t_earlier = time.perf_counter() - t0
    finally:
        _freefield.transfer = transfer

    t0 = time.perf_counter()
    g = step_responses(tr, f_max, n, 1.0 / SAMPLING)
    t_impulse = time.perf_counter() - t0
    n_out = out.sizes["time"]
    causal, t_causal = best(lambda: direct(values, g, n_out, False), args.direct_repeat)
    two_sided, t_two = best(lambda: direct(values, g, n_out, True), args.direct_repeat)
    peak_memory = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    w = out["w"].values
    peak = np.abs(w).max()
    d_two = np.abs(two_sided - w).max() / peak
    d_causal = np.abs(causal - w).max() / peak
    d_inside = np.abs(inside["w"].values - w).max() / peak
    # what the causal sum leaves out: the step responses at negative times (the last nt - 1 record samples)
    acausal = np.abs(g[-(values.shape[0] - 1) :]).max() / np.abs(g).max()
    ns, nr = tr.w.shape[1:]

    print(
        f"cores: {os.cpu_count()}; seed 003 half-space (loss factor 0.05); {ns} sleepers, {nr} receivers; "
        f"{values.shape[0]} force samples at {SAMPLING:g} Hz; band limit {f_max:g} Hz"
    )
    print(
        f"record {record:g} s ({n} samples); {tr.frequency.size} frequencies (to {tr.max_frequency:.2f} Hz); "
        f"{tr.grid_points} wavenumber nodes; output to {out.attrs['end']:.4g} s ({n_out} samples: the forces' "
        f"1 s, the slowest arrival {out.attrs['arrival']:.3g} s, the decay {out.attrs['decay']:.3g} s); "
        f"peak memory (max RSS) {peak_memory:.0f} MB"
    )
    print(
        f"the earlier rule's record: {earlier:g} s, {tr_earlier.frequency.size} frequencies, "
        f"{tr_earlier.grid_points} wavenumber nodes"
    )
    print("ratio: time / the causal direct superposition's")
    print(f"{'case':62s} {'time [s]':>9s} {'ratio':>8s}")
    rows = [
        ("transfer functions once (tg.freefield.transfer)", t_transfer),
        (f"transfer functions on the earlier rule's record ({earlier:g} s)", t_earlier),
        ("ground_velocity, transfer built inside", t_inside),
        (f"ground_velocity, transfer given (u, v, w; best of {args.repeat})", t_propagate),
        ("direct: step responses from the transfer (inverse FFT)", t_impulse),
        (f"direct: np.convolve, causal lags (w; best of {args.direct_repeat})", t_causal),
        (f"direct: np.convolve, two-sided lags (w; best of {args.direct_repeat})", t_two),
    ]
    for label, t in rows:
        print(f"{label:62s} {t:9.3f} {t / t_causal:8.4f}")
    print()
    print(
        f"transfer functions reused by ground_velocity: {'yes' if reused else 'NO (rebuilt)'}; "
        f"direct / propagation: {t_causal / t_propagate:.0f} x (causal), {t_two / t_propagate:.0f} x (two-sided)"
    )
    print(f"largest difference of w from ground_velocity, relative to its peak {peak:.3e} m s-1:")
    print(
        f"  two-sided direct sum {d_two:.1e} (< 1e-9: {'met' if d_two < 1e-9 else 'NOT met'}); "
        f"causal direct sum {d_causal:.1e}; transfer built inside {d_inside:.1e}"
    )
    print(f"  the step responses at negative times (left out of the causal sum): up to {acausal:.1e} of their peak")
    per_receiver = np.abs(causal - w).max(axis=0) / np.abs(w).max(axis=0)
    print(
        "  causal direct sum, per receiver (y [m]: difference / that receiver's peak): "
        + ", ".join(f"{y:g}: {d:.1e}" for y, d in zip(RECEIVER_Y, per_receiver))
    )


if __name__ == "__main__":
    main()
