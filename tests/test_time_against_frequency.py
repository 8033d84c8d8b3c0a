"""The two domains against each other on a random profile (issue 27, point 4): the contact force's PSD of a run in the
time domain (Welch) against the frequency domain's force PSD, ``|P(f)|^2 S(f)``, in one-third octave bands.

The same vehicle (seed 003's quarter car), the same track (seed 003's, on a rigid foundation: the time domain's
discrete supports, the frequency domain's continuous equivalent per metre), the same speed and the same AAR class 4
profile (its PSD in the frequency domain, a realisation by random-phase synthesis in the time domain), the contact
linearised about the static load in the time domain (both linear). From the 4 Hz band to the band below the
sleeper-passing frequency v / L: above it the discrete supports excite the wheel (the parametric excitation at
v / L and its harmonics), which the continuous track does not have.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal
from conftest import continuous

import tgvkit as tg


@pytest.mark.slow
def test_contact_force_psd_in_both_domains_within_1_db():
    # 1000 m at 40 m/s (25 s, 6.4e5 steps), Welch over 4 s Hann segments (0.25 Hz, 23 segments at half overlap)
    # after the first second; the profile's band 2.5-100 cycles per 50 m (wavelengths 0.3-20 m: 2-133 Hz here).
    # Measured, TD against FD: +0.09, +0.68, +0.19, +0.07, -0.48, +0.02, -0.31, +0.04, -0.20, +0.14, +0.11 dB in
    # the bands 4-40 Hz; the estimate itself moves by 0.2-0.3 dB when the segment is one sample longer (the
    # Welch estimate's spread: +0.47 and -0.20 dB at 5 and 10 Hz then). The target is 1 dB in each band
    quarter = tg.database.vehicle("Quarter car 1 (Brussels tram)")
    track = tg.timedomain.seed003_track(foundation=False)
    speed, length, params = 40.0, 1000.0, {"track_class": 4}
    band = (1 / 20.0, 1 / 0.3)
    profile = tg.irregularity.profile("aar", length + 20.0, 0.01, seed=7, band=band, **params)
    run = tg.timedomain.simulate(
        quarter, track, speed, irregularity=profile, distance=length, contact="linear", record_every=4
    )
    time = run["time"].values
    force = run["contact_force"].values[:, 0]
    kept = time > 1.0
    dt = time[1] - time[0]
    f, td = scipy.signal.welch(force[kept] - force[kept].mean(), fs=1 / dt, nperseg=int(round(4.0 / dt)))
    top = speed / track.sleeper_spacing
    below = (f > 0) & (f <= top)
    f, td = f[below], td[below]
    p = tg.interaction.wheel_rail_forces(quarter, continuous(track), None, speed, f).values[:, 0]
    s = tg.irregularity.time_psd("aar", f, speed, **params).values
    fd = np.abs(p) ** 2 * s * ((f / speed >= band[0]) & (f / speed <= band[1]))
    centres = 1000.0 * 10.0 ** (np.arange(-24, 3) / 10.0)  # IEC 61260-1 base-10 mid-bands
    compared = []
    for fc in centres:
        lo, hi = fc * 10**-0.05, fc * 10**0.05
        if fc < 3.9 or hi > top:
            continue
        m = (f >= lo) & (f < hi)
        difference = 10 * np.log10(np.trapezoid(td[m], f[m]) / np.trapezoid(fd[m], f[m]))
        compared.append((round(fc, 2), difference))
    for fc, difference in compared:
        assert abs(difference) <= 1.0, (fc, difference)
    assert [c for c, _ in compared][0] == pytest.approx(3.98) and compared[-1][0] == pytest.approx(39.81)
