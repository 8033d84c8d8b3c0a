"""tg.plotting.history_and_spectrum: the history and its amplitude spectrum drawn as the notebooks draw them."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402

import tgvkit as tg  # noqa: E402


def test_history_and_spectrum_draws_the_history_and_its_amplitudes():
    t = np.arange(500) / 500.0
    signal = xr.DataArray(
        2e-3 + 1e-3 * np.sin(2 * np.pi * 25 * t), dims="time", coords={"time": t}, attrs={"units": "m"}
    )
    fig, (ax_t, ax_f) = tg.plotting.figure(2, 1)
    tg.plotting.history_and_spectrum(ax_t, ax_f, signal, shift=0.5, scale=-1e3, remove_mean=False, label="rail")
    (history,), (spectrum,) = ax_t.get_lines(), ax_f.get_lines()
    # the history shifted and scaled as drawn (mm, upward positive), the spectrum in the signal's units
    np.testing.assert_allclose(history.get_xdata(), t - 0.5)
    np.testing.assert_allclose(history.get_ydata(), -1e3 * signal.values)
    assert ax_f.get_yscale() == "log" and history.get_label() == spectrum.get_label() == "rail"
    amplitude = dict(zip(spectrum.get_xdata(), spectrum.get_ydata()))
    assert amplitude[25.0] == pytest.approx(1e-3, rel=1e-9) and amplitude[0.0] == pytest.approx(2e-3, rel=1e-9)
    plt.close(fig)
    # the spectrum alone, the mean removed
    fig, ax = plt.subplots()
    tg.plotting.history_and_spectrum(None, ax, signal)
    assert ax.get_lines()[0].get_ydata()[0] < 1e-15
    plt.close(fig)
