"""Post-processing of sampled histories and of indicators over distance: the one-sided amplitude spectrum of a
history, the time of its largest value refined between the samples, and the exponent of a power law fitted to
values against distance.

What the studies of the time-domain model ([Kouroussis2012], [Kouroussis2010]) draw and compare besides the
vibration indicators of :mod:`tgvkit.indicators`: the spectrum of the car body's acceleration and of the rail's
deflection, the arrival time of a wave front at receivers, the decay of the peak particle velocity with
distance. The histories are :class:`xarray.DataArray` over a uniformly sampled ``time`` [s], in any units
(they are kept); every other dimension is carried through.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from . import _validate
from ._labels import coord, stamp

__all__ = ["amplitude_spectrum", "peak_time", "power_law_exponent"]


def _history(owner: str, signal, *, min_samples: int = 2) -> tuple[np.ndarray, tuple, float]:
    """The values with ``time`` last, their dims, and the time step [s], after the checks."""
    if not isinstance(signal, xr.DataArray) or "time" not in signal.dims or "time" not in signal.coords:
        raise TypeError(
            f"{owner}: signal must be an xarray.DataArray with a 'time' dimension and coordinate [s]; "
            f"got {type(signal).__name__}"
            + ("" if not isinstance(signal, xr.DataArray) else f" of dimensions {signal.dims}")
        )
    if signal.dtype.kind not in "iuf" or signal.dtype == bool:
        raise TypeError(f"{owner}: signal must hold real numbers; got dtype {signal.dtype}")
    t = np.asarray(signal["time"].values)
    if t.dtype.kind not in "iuf":
        raise TypeError(f"{owner}: the time coordinate must be numbers in seconds; got dtype {t.dtype}")
    t = t.astype(float)
    if t.size < min_samples:
        raise ValueError(f"{owner}: signal has {t.size} time sample(s); at least {min_samples} are needed")
    steps = np.diff(t)
    dt = (t[-1] - t[0]) / (t.size - 1)
    # 1e-6 of a step: what rounding leaves of np.arange / np.linspace times, far below any real jitter
    if not np.all(np.isfinite(t)) or dt <= 0 or np.any(steps <= 0) or np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise ValueError(f"{owner}: the time coordinate must be finite, increasing and uniformly sampled")
    dims = tuple(d for d in signal.dims if d != "time") + ("time",)
    values = np.ascontiguousarray(signal.transpose(*dims).values, dtype=float)
    if not np.all(np.isfinite(values)):
        raise ValueError(
            f"{owner}: signal must be finite; it holds {int(np.count_nonzero(~np.isfinite(values)))} "
            "NaN or infinite values"
        )
    return values, dims, float(dt)


def _others(signal: xr.DataArray) -> dict:
    """The coordinates of a history that do not depend on time."""
    return {k: c for k, c in signal.coords.items() if "time" not in c.dims}


def amplitude_spectrum(signal, *, remove_mean: bool = True) -> xr.DataArray:
    """The one-sided amplitude spectrum of a sampled history: the amplitude of each of its discrete Fourier
    components,

    .. math::

        A_0 = \\frac{|X_0|}{n}, \\qquad A_k = \\frac{2 |X_k|}{n} \\quad (0 < k < n / 2), \\qquad
        A_{n/2} = \\frac{|X_{n/2}|}{n} \\ (n \\text{ even}), \\qquad X_k = \\sum_{j=0}^{n-1} x_j e^{-2 \\pi i jk/n},

    at the frequencies ``f_k = k / (n dt)`` [Hz], so that a sine of amplitude ``a`` at a frequency ``f_k`` reads
    ``A_k = a`` and the mean reads ``A_0``. No window: a component between the bins leaks into its neighbours.

    Parameters
    ----------
    signal : xarray.DataArray
        A history over a uniformly sampled ``time`` [s], at least 2 samples, any other dimensions, any units.
    remove_mean : bool
        Subtract the history's mean first (default), so that ``A_0 = 0`` and a large static part does not set
        the scale of a logarithmic plot.

    Returns
    -------
    xarray.DataArray
        ``amplitude_spectrum`` over ``frequency`` [Hz] (last) and the signal's other dimensions, in the
        signal's units.
    """
    owner = "amplitude_spectrum"
    values, dims, dt = _history(owner, signal)
    if remove_mean:
        values = values - values.mean(axis=-1, keepdims=True)
    n = values.shape[-1]
    amplitude = np.abs(np.fft.rfft(values, axis=-1)) * 2.0 / n
    amplitude[..., 0] /= 2.0
    if n % 2 == 0:
        amplitude[..., -1] /= 2.0
    frequency = np.fft.rfftfreq(n, dt)
    da = xr.DataArray(
        amplitude,
        dims=dims[:-1] + ("frequency",),
        coords={**{k: c for k, c in _others(signal).items()}, "frequency": coord("frequency", frequency)},
        name="amplitude_spectrum",
        attrs={
            "units": signal.attrs.get("units", "1"),
            "long_name": f"one-sided amplitude spectrum of {signal.attrs.get('long_name', 'the signal')}",
        },
    )
    return stamp(da, remove_mean=bool(remove_mean))


def peak_time(signal) -> xr.DataArray:
    """The time [s] of a history's largest value, refined between the samples by the parabola through the
    largest sample ``b`` at ``t_i`` and its neighbours ``a`` and ``c``:

    .. math::

        t_{peak} = t_i + \\frac{1}{2} \\frac{a - c}{a - 2 b + c}\\, dt,

    the vertex of that parabola (exact for a history that is a parabola near its peak; a peak on the first or
    the last sample takes the parabola through the first or the last three). For the largest negative value,
    pass ``-signal``.

    Parameters
    ----------
    signal : xarray.DataArray
        A history over a uniformly sampled ``time`` [s], at least 3 samples, any other dimensions.

    Returns
    -------
    xarray.DataArray
        ``peak_time`` [s] over the signal's other dimensions.
    """
    owner = "peak_time"
    values, dims, dt = _history(owner, signal, min_samples=3)
    t = np.asarray(signal["time"].values, dtype=float)
    i = np.clip(np.argmax(values, axis=-1), 1, values.shape[-1] - 2)
    a, b, c = (np.take_along_axis(values, (i + k)[..., None], axis=-1)[..., 0] for k in (-1, 0, 1))
    curvature = a - 2 * b + c
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = np.where(curvature != 0, 0.5 * (a - c) / curvature, 0.0)  # a flat top: the sample itself
    times = t[i] + shift * dt
    da = xr.DataArray(
        times,
        dims=dims[:-1],
        coords={k: c for k, c in _others(signal).items() if set(c.dims) <= set(dims[:-1])},
        name="peak_time",
        attrs={"units": "s", "long_name": "time of the largest value"},
    )
    return stamp(da)


def power_law_exponent(values, distance) -> np.ndarray | float:
    """The exponent ``n`` of the power law ``values = C r^n`` fitted by least squares in log-log,
    ``log v = n log r + log C``, along the last axis of ``values`` (one value per distance): the decay of a
    vibration level with distance (-0.5 for the Rayleigh waves' geometrical spreading from a point, -1 and
    below with material damping and near a line of sources).

    Parameters
    ----------
    values : array_like
        Levels (a PPV [m s-1], ...), shape (..., n) with n the number of distances.
    distance : array_like
        The n distances [m], > 0 and not all the same.

    Returns
    -------
    float or numpy.ndarray
        The exponent [1], shape ``values.shape[:-1]``; NaN where a value is not > 0.
    """
    owner = "power_law_exponent"
    r = _validate.array(f"{owner}.distance", distance)
    v = np.asarray(values)
    if v.dtype.kind not in "iuf":
        raise TypeError(f"{owner}: values must be real numbers; got {_validate._short(values)} ({v.dtype} data)")
    v = v.astype(float)
    if v.ndim == 0 or v.shape[-1] != r.size:
        raise ValueError(
            f"{owner}: values must have one value per distance along their last axis; got shape "
            f"{v.shape} for {r.size} distances"
        )
    if np.any(r <= 0) or r.size < 2 or np.ptp(r) == 0:
        raise ValueError(f"{owner}: distance must hold two or more distinct values > 0; got {r.tolist()}")
    x = np.log(r) - np.log(r).mean()
    good = np.all(v > 0, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        y = np.log(np.where(v > 0, v, 1.0))
    slope = (y * x).sum(axis=-1) / (x * x).sum()
    slope = np.where(good, slope, np.nan)
    return float(slope) if slope.ndim == 0 else slope
