"""tg.signals: the amplitude spectrum, the peak time and the power-law exponent against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import tgvkit as tg


def history(values, dt, **coords):
    t = dt * np.arange(np.shape(values)[-1])
    dims = tuple(coords) + ("time",)
    return xr.DataArray(values, dims=dims, coords={"time": t, **coords}, attrs={"units": "m s-2"})


def test_amplitude_spectrum_reads_the_amplitude_of_each_component():
    # 1 s at 1 kHz: 10 Hz and 60 Hz fill whole periods, so each lies on a bin and reads its amplitude exactly
    # (to rounding: 1e-12 of the largest amplitude)
    t = np.arange(1000) / 1000.0
    x = history(5.0 + 3.0 * np.sin(2 * np.pi * 10 * t) + 2.0 * np.cos(2 * np.pi * 60 * t + 0.3), 1e-3)
    a = tg.signals.amplitude_spectrum(x, remove_mean=False)
    assert a.dims == ("frequency",) and a.attrs["units"] == "m s-2" and a["frequency"].attrs["units"] == "Hz"
    np.testing.assert_allclose(a["frequency"].values[[0, 10, 60]], [0.0, 10.0, 60.0])
    np.testing.assert_allclose(a.values[[0, 10, 60]], [5.0, 3.0, 2.0], atol=1e-12 * 5)
    others = np.delete(a.values, [0, 10, 60])
    assert others.max() < 1e-12 * 5
    # the mean removed: the 0 Hz bin is 0, the others unchanged
    b = tg.signals.amplitude_spectrum(x)
    assert abs(float(b[0])) < 1e-12 and float(b[10]) == pytest.approx(3.0, rel=1e-12)


def test_amplitude_spectrum_nyquist_bin_and_other_dims():
    # an even record: the Nyquist component (-1)^j of amplitude a reads a, not 2a; two rows carried through
    n = 8
    alternating = np.array([(-1.0) ** j for j in range(n)])
    x = history(np.stack([0.5 * alternating, 2.0 * alternating]), 0.01, receiver=[1, 2])
    a = tg.signals.amplitude_spectrum(x, remove_mean=False)
    assert a.dims == ("receiver", "frequency") and list(a["receiver"].values) == [1, 2]
    assert float(a["frequency"][-1]) == pytest.approx(50.0)
    np.testing.assert_allclose(a.isel(frequency=-1).values, [0.5, 2.0], rtol=1e-12)


def test_amplitude_spectrum_refuses_bad_histories():
    with pytest.raises(TypeError, match="'time' dimension"):
        tg.signals.amplitude_spectrum(np.ones(10))
    uneven = xr.DataArray(np.ones(4), dims="time", coords={"time": [0.0, 0.1, 0.3, 0.4]})
    with pytest.raises(ValueError, match="uniformly sampled"):
        tg.signals.amplitude_spectrum(uneven)
    with pytest.raises(ValueError, match="finite"):
        tg.signals.amplitude_spectrum(history(np.array([0.0, np.nan, 1.0]), 0.1))


def test_peak_time_is_exact_for_a_parabola():
    # x(t) = 1 - (t - t0)^2 sampled 0.01 s apart: the parabola through the three samples around the peak is x
    # itself, so its vertex is t0 to rounding (1e-12 s); a second row, the peak between other samples
    dt, t0 = 0.01, np.array([0.1234, 0.3771])
    t = dt * np.arange(60)
    x = history(1.0 - (t[None, :] - t0[:, None]) ** 2, dt, receiver=[0, 1])
    got = tg.signals.peak_time(x)
    assert got.dims == ("receiver",) and got.attrs["units"] == "s"
    np.testing.assert_allclose(got.values, t0, atol=1e-12)
    # the largest downward value: pass -signal
    assert float(tg.signals.peak_time(-history(np.abs(t - 0.2) - 1.0, dt))) == pytest.approx(0.2, abs=dt)


def test_peak_time_flat_top_and_short_records():
    # the vertex of the parabola through (0, 0), (0.5, 1), (1, 1) is at 0.75 s
    assert float(tg.signals.peak_time(history(np.array([0.0, 1.0, 1.0, 0.0]), 0.5))) == pytest.approx(0.75, rel=1e-12)
    # three equal samples at the top: no parabola, the sample itself (the first is clipped to the second)
    assert float(tg.signals.peak_time(history(np.array([1.0, 1.0, 1.0, 0.0]), 0.5))) == pytest.approx(0.5, rel=1e-12)
    with pytest.raises(ValueError, match="at least 3"):
        tg.signals.peak_time(history(np.array([0.0, 1.0]), 0.5))


def test_power_law_exponent_of_exact_power_laws():
    r = np.array([2.0, 4.0, 8.0, 15.0])
    values = np.stack([3.0 * r**-1.3, 0.2 * r**-0.5, np.array([1.0, 0.0, 0.5, 0.2])])
    got = tg.signals.power_law_exponent(values, r)
    # an exact power law: its exponent to rounding; a value not > 0: NaN
    np.testing.assert_allclose(got[:2], [-1.3, -0.5], rtol=1e-12)
    assert np.isnan(got[2])
    assert tg.signals.power_law_exponent([1.0, 0.25], [1.0, 2.0]) == pytest.approx(-2.0, rel=1e-12)
    # the least-squares slope in log-log, against numpy's fit of scattered values
    noisy = np.array([1.0, 0.7, 0.2, 0.21])
    assert tg.signals.power_law_exponent(noisy, r) == pytest.approx(
        np.polyfit(np.log(r), np.log(noisy), 1)[0], rel=1e-12
    )


def test_power_law_exponent_refuses_bad_inputs():
    with pytest.raises(ValueError, match="one value per distance"):
        tg.signals.power_law_exponent([1.0, 2.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="distinct values > 0"):
        tg.signals.power_law_exponent([1.0, 2.0], [2.0, 2.0])
    with pytest.raises(TypeError, match="real numbers"):
        tg.signals.power_law_exponent(["a", "b"], [1.0, 2.0])
