"""Rail irregularities: vertical-profile PSDs, random profiles and local defects (seed 001 section 6.2).

Units, made explicit everywhere:

- spatial frequency ``phi`` [cycles m-1] (the PSDs' argument here);
- wavenumber ``Omega = 2 pi phi`` [rad m-1];
- a one-sided spatial PSD ``S(phi)`` [m2 per cycle/m = m3], whose integral
  over ``phi > 0`` is the variance of the profile (seed 001 eq. 20); in
  wavenumber ``S(Omega) = S(phi) / (2 pi)`` [m2 per rad/m];
- at a speed ``v`` the time-frequency PSD ``S(f) = S(phi = f / v) / v``
  [m2 Hz-1] (seed 001 eq. 21).

The models (:data:`MODELS`), each one-sided:

``"aar"``
    Garg and Dukkipati's classes 1 (worst) to 6 (best), seed 001 eq. (25)
    with Table 4 (SI units): ``S = A phi2^2 (phi^2 + phi1^2) / (phi^4 (phi^2 + phi2^2))``.
    Integrated over the wavelengths 1.5-300 m the classes give the variances
    of seed 004 Table 1 (checked in the tests).
``"db"``
    The DB shape filter of SIMPACK, seed 001 eq. (24) with Table 3: a root
    PSD, ``S(Omega) = |(b0 + b1 i Omega) / (a0 + a1 i Omega + a2 (i Omega)^2)|^2``
    [m2 per rad/m]. Table 3 prints the same coefficients for the low and
    the high level (seed README); both levels are kept as published.
``"andersson"``
    Andersson's standard and poor tracks, seed 001 eq. (26):
    ``S(Omega) = N / (2.88e-4 + 0.68 Omega^2 + Omega^4)`` with N = 4.028e-7
    (standard) or 1.0785e-6 (poor). The extraction prints the last term as
    ``Omega^2``; it is ``Omega^4``: the denominator is then exactly
    ``(Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)`` of the "fra" form below
    with its published cut-offs (``Omega_r^2 Omega_c^2 = 2.886e-4``,
    ``Omega_r^2 + Omega_c^2 = 0.680``).
``"fra"``
    Seed 002 eq. (36), ``S(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_R^2)(Omega^2 + Omega_c^2))``
    with ``Omega_c = 0.8246``, ``Omega_R = 0.0206`` rad/m [m2 per rad/m];
    ``roughness`` = A_v [m rad], or ``"low"`` (4.032e-7) or ``"high"``
    (1.080e-6). Seed 002 labels the cut-offs cycles/m and prints the high
    value as 1.080e-7, below the low one; the cut-offs reproduce Andersson's
    denominator only in rad/m, and Andersson's poor/standard ratio (2.678)
    is the one of 1.080e-6 / 4.032e-7.
``"power_law"``
    ISO 8608 form, seed 001 eq. (27): ``S = S0 (phi / phi0)^(-w)``,
    ``phi0 = 0.1`` cycles/m; ``reference_psd`` = S0 [m3], ``waviness`` = w (2 by default).
``"generic"``
    Seed 001 eq. (22): ``S(Omega) = mu / (1 + Omega / lambda)^n`` [m2 per
    rad/m]; ``amplitude`` = mu, ``spread`` = lambda [rad m-1], ``exponent`` = n (3, SNCF).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from . import _validate
from ._labels import coord, stamp

__all__ = ["MODELS", "psd", "wavenumber_psd", "time_psd", "variance", "profile", "plate_defect", "ramp",
           "sinusoid"]

#: seed 001 Table 4: A [m], phi1, phi2 [cycles m-1] for AAR classes 1-6
AAR = {6: 0.0954e-6, 5: 0.1675e-6, 4: 0.2968e-6, 3: 0.5300e-6, 2: 0.9540e-6, 1: 1.6748e-6}
AAR_PHI1, AAR_PHI2 = 23.294e-3, 13.123e-2
#: seed 001 Table 3 (identical rows as published)
DB = {"low": (0.01698676, 0.8452, 1.0, 9.28065287e-4, 0.0), "high": (0.01698676, 0.8452, 1.0, 9.28065287e-4, 0.0)}
ANDERSSON = {"standard": 4.028e-7, "poor": 1.0785e-6}
FRA_LEVELS = {"low": 4.032e-7, "high": 1.080e-6}
FRA_OMEGA_C, FRA_OMEGA_R = 0.8246, 0.0206

MODELS = ("aar", "db", "andersson", "fra", "power_law", "generic")


def _choice(model, name, value, allowed):
    if value not in allowed:
        raise ValueError(f"psd model {model!r}: {name} must be one of {sorted(allowed)}; got {value!r}")
    return allowed[value]


def _spatial_psd(model: str, phi: np.ndarray, params: dict) -> np.ndarray:
    """S(phi) [m3] of a model at spatial frequencies phi [cycles m-1] (> 0)."""
    p = dict(params)

    def take(name, default=None):
        if name not in p and default is None:
            raise TypeError(f"psd model {model!r} needs the parameter {name!r}")
        return p.pop(name, default)

    omega = 2 * np.pi * phi
    if model == "aar":
        a = _choice(model, "track_class", take("track_class"), AAR)
        out = a * AAR_PHI2**2 * (phi**2 + AAR_PHI1**2) / (phi**4 * (phi**2 + AAR_PHI2**2))
    elif model == "db":
        a0, a1, a2, b0, b1 = _choice(model, "level", take("level"), DB)
        root = (b0 + 1j * b1 * omega) / (a0 + 1j * a1 * omega - a2 * omega**2)
        out = 2 * np.pi * np.abs(root) ** 2
    elif model == "andersson":
        n = _choice(model, "quality", take("quality"), ANDERSSON)
        out = 2 * np.pi * n / (2.88e-4 + 0.68 * omega**2 + omega**4)
    elif model == "fra":
        a_v = take("roughness")
        if isinstance(a_v, str):
            a_v = _choice(model, "roughness", a_v, FRA_LEVELS)
        a_v = _validate.positive("psd('fra')", "roughness", a_v)
        wc2, wr2 = FRA_OMEGA_C**2, FRA_OMEGA_R**2
        out = 2 * np.pi * a_v * wc2 / ((omega**2 + wr2) * (omega**2 + wc2))
    elif model == "power_law":
        s0 = _validate.positive("psd('power_law')", "reference_psd", take("reference_psd"))
        w = _validate.number("psd('power_law')", "waviness", take("waviness", 2.0))
        phi0 = _validate.positive("psd('power_law')", "reference_spatial_frequency",
                                  take("reference_spatial_frequency", 0.1))
        out = s0 * (phi / phi0) ** (-w)
    elif model == "generic":
        mu = _validate.positive("psd('generic')", "amplitude", take("amplitude"))
        lam = _validate.positive("psd('generic')", "spread", take("spread"))
        n = _validate.positive("psd('generic')", "exponent", take("exponent", 3.0))
        out = 2 * np.pi * mu / (1 + omega / lam) ** n
    else:
        raise ValueError(f"psd model must be one of {MODELS}; got {model!r}")
    if p:
        raise TypeError(f"psd model {model!r} takes no parameter(s) {sorted(p)}")
    return out


def _spatial_frequencies(values) -> np.ndarray:
    phi = np.atleast_1d(np.asarray(values, dtype=float))
    if phi.ndim != 1 or phi.size == 0 or not np.all(np.isfinite(phi)) or np.any(phi <= 0):
        raise ValueError("spatial_frequency must be a non-empty 1-D sequence of finite values > 0 [cycles/m]")
    return phi


def psd(model: str, spatial_frequency, **params) -> xr.DataArray:
    """One-sided spatial PSD of the vertical rail profile, ``S(phi)`` [m3] (m2 per cycle/m).

    Parameters
    ----------
    model : str
        One of :data:`MODELS` (see the module documentation for each form and its source).
    spatial_frequency : array_like
        phi [cycles m-1], > 0.
    **params :
        The model's parameters: ``track_class`` (aar, 1-6), ``level`` (db,
        "low"/"high"), ``quality`` (andersson, "standard"/"poor"),
        ``roughness`` (fra, A_v [m rad] or "low"/"high"), ``reference_psd``
        and ``waviness`` (power_law), ``amplitude``, ``spread`` and
        ``exponent`` (generic).

    Returns
    -------
    xarray.DataArray
        Dims (``spatial_frequency``,).
    """
    phi = _spatial_frequencies(spatial_frequency)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        values = _spatial_psd(model, phi, params)
    if not np.all(np.isfinite(values)):
        bad = phi[~np.isfinite(values)]
        raise ValueError(f"psd: the {model!r} spectrum overflows at spatial frequencies {bad[:3].tolist()} cycles/m "
                         "(it grows without bound towards 0); give larger spatial frequencies")
    da = xr.DataArray(values, dims=("spatial_frequency",), coords={"spatial_frequency": coord("spatial_frequency", phi)},
                      name="psd", attrs={"units": "m3", "long_name": f"one-sided rail profile PSD ({model})"})
    return stamp(da, model=model, **params)


def wavenumber_psd(model: str, wavenumber, **params) -> xr.DataArray:
    """The same PSD per unit wavenumber, ``S(Omega) = S(phi = Omega / 2 pi) / (2 pi)`` [m2 per rad/m]."""
    omega = _spatial_frequencies(wavenumber)
    values = _spatial_psd(model, omega / (2 * np.pi), params) / (2 * np.pi)
    da = xr.DataArray(values, dims=("wavenumber_x",), coords={"wavenumber_x": coord("wavenumber_x", omega)},
                      name="psd", attrs={"units": "m3 rad-1", "long_name": f"one-sided rail profile PSD ({model})"})
    return stamp(da, model=model, **params)


def time_psd(model: str, frequency, speed: float, **params) -> xr.DataArray:
    """The PSD seen by a wheel at ``speed``: ``S(f) = S(phi = f / v) / v`` [m2 Hz-1] (seed 001 eq. 21)."""
    v = _validate.positive("time_psd", "speed", speed)
    f = _spatial_frequencies(frequency)
    values = _spatial_psd(model, f / v, params) / v
    da = xr.DataArray(values, dims=("frequency",), coords={"frequency": coord("frequency", f)},
                      name="psd", attrs={"units": "m2 Hz-1", "long_name": f"rail profile PSD at {v:g} m/s ({model})"})
    return stamp(da, model=model, speed=v, **params)


def variance(model: str, band=(1 / 300, 1 / 1.5), **params) -> float:
    """Variance of the profile [m2]: the integral of ``S(phi)`` over ``band`` [cycles m-1] (seed 001 eq. 20).

    The default band, wavelengths 1.5-300 m, is the AAR model's domain of
    validity (seed 004 section 3.1).
    """
    from scipy.integrate import quad

    lo, hi = (float(b) for b in band)
    if not 0 < lo < hi < math.inf:
        raise ValueError(f"band must satisfy 0 < low < high < inf [cycles/m]; got {band!r}")
    _spatial_psd(model, np.array([lo]), params)  # validates the parameters

    def f(phi):
        return float(_spatial_psd(model, np.array([phi]), params)[0])

    # in ln phi: the PSDs fall by decades across the band
    value, _ = quad(lambda u: f(math.exp(u)) * math.exp(u), math.log(lo), math.log(hi), limit=400, epsabs=0,
                    epsrel=1e-10)
    return value


def profile(model: str, length: float, dx: float, *, seed, band=None, **params) -> xr.DataArray:
    """A random rail profile of the PSD by random-phase synthesis (seed 001 eq. 28) [m].

    .. math:: h(x) = \\sum_k \\sqrt{2\\, \\Delta\\phi\\, S(k \\Delta\\phi)} \\cos(2 \\pi k \\Delta\\phi\\, x + \\varphi_k)

    with ``Delta phi = 1 / length`` (the profile is periodic over ``length``),
    the harmonics k whose spatial frequency lies in ``band`` (default: from
    ``1 / length`` to the Nyquist frequency ``1 / (2 dx)``, exclusive), and
    phases uniform in ``[-pi, pi)`` from ``numpy.random.default_rng(seed)``.
    (Seed 001 writes the cosine's argument as ``k Delta phi x``; with phi in
    cycles per metre it is ``2 pi k Delta phi x``.) The mean square over the
    ``round(length / dx)`` samples equals ``sum_k S(k Delta phi) Delta phi``
    exactly (Parseval), the PSD's integral over the band to within the sum's
    discretisation.

    Returns
    -------
    xarray.DataArray
        Height of the rail surface (positive upward), dims (``distance``,).
    """
    length = _validate.positive("profile", "length", length)
    dx = _validate.positive("profile", "dx", dx)
    n = int(round(length / dx))
    _validate.memory("profile", f"a profile of {n:.3g} samples (length {length:g} m / dx {dx:g} m)", 48.0 * n)
    if n < 4:
        raise ValueError(f"profile: length / dx must give at least 4 samples; got {length!r} / {dx!r}")
    dphi = 1.0 / length
    lo, hi = (dphi, 1.0 / (2 * dx)) if band is None else (float(band[0]), float(band[1]))
    if not 0 < lo < hi:
        raise ValueError(f"profile: band must satisfy 0 < low < high [cycles/m]; got {band!r}")
    k = np.arange(max(1, math.ceil(lo / dphi - 1e-9)), math.floor(hi / dphi + 1e-9) + 1)
    k = k[k < n / 2]  # below the Nyquist harmonic, where the cosine's samples keep their mean square
    if k.size == 0:
        raise ValueError("profile: no harmonic of 1 / length lies in the band")
    amp = np.sqrt(2 * dphi * _spatial_psd(model, k * dphi, params))
    phase = np.random.default_rng(seed).uniform(-np.pi, np.pi, k.size)
    spectrum = np.zeros(n // 2 + 1, dtype=complex)
    spectrum[k] = 0.5 * n * amp * np.exp(1j * phase)
    h = np.fft.irfft(spectrum, n)
    x = np.arange(n) * (length / n)
    da = xr.DataArray(h, dims=("distance",), coords={"distance": xr.Variable(("distance",), x, attrs={
        "units": "m", "long_name": "distance along the rail"})}, name="profile",
        attrs={"units": "m", "long_name": f"rail profile height, random phases ({model})",
               "variance_of_sum": float(np.sum(amp**2) / 2), "band": [k[0] * dphi, k[-1] * dphi]})
    return stamp(da, model=model, length=length, dx=dx, seed=seed, **params)


def _distance(distance):
    x = np.atleast_1d(np.asarray(distance, dtype=float))
    if x.ndim != 1 or not np.all(np.isfinite(x)):
        raise ValueError("distance must be a 1-D sequence of finite positions [m]")
    return x


def _defect(x, values, name, **inputs):
    da = xr.DataArray(values, dims=("distance",), coords={"distance": xr.Variable(("distance",), x, attrs={
        "units": "m", "long_name": "distance along the rail"})}, name=name,
        attrs={"units": "m", "long_name": f"{name.replace('_', ' ')}: height of the wheel centre path (up)"})
    return stamp(da, **inputs)


def plate_defect(distance, *, height, length, wheel_radius, start=0.0) -> xr.DataArray:
    """The path of a wheel centre over a plate welded to the rail (seed 004 eq. 4) [m].

    A plate of ``height`` h and ``length`` l whose leading edge is at
    ``start + l0``: the wheel (radius R) first touches it with its centre at
    ``start``, climbs on a circle about the edge,

    .. math:: h(x) = \\sqrt{R^2 - (x - x_0 - l_0)^2} + h - R, \\quad l_0 = \\sqrt{h (2R - h)},

    rolls at h over the plate and falls symmetrically beyond its trailing edge.
    """
    x = _distance(distance)
    h = _validate.positive("plate_defect", "height", height)
    ln = _validate.positive("plate_defect", "length", length)
    r = _validate.positive("plate_defect", "wheel_radius", wheel_radius)
    if h >= r:
        raise ValueError(f"plate_defect: height must be below the wheel radius; got {h!r} >= {r!r}")
    x0 = _validate.number("plate_defect", "start", start)
    l0 = math.sqrt(h * (2 * r - h))
    lead, trail = x0 + l0, x0 + l0 + ln
    out = np.zeros_like(x)
    climb = (x >= x0) & (x < lead)
    out[climb] = np.sqrt(r**2 - (x[climb] - lead) ** 2) + h - r
    out[(x >= lead) & (x <= trail)] = h
    fall = (x > trail) & (x <= trail + l0)
    out[fall] = np.sqrt(r**2 - (x[fall] - trail) ** 2) + h - r
    return _defect(x, out, "plate_defect", height=h, length=ln, wheel_radius=r, start=x0)


def ramp(distance, *, height, length, start=0.0) -> xr.DataArray:
    """A smoothed step of ``height`` rising over ``length`` from ``start`` (seed 002 Fig. 9: 5 mm over 1 m) [m].

    ``h = height (1 - cos(pi (x - start) / length)) / 2`` on the ramp, ``height`` beyond it.
    """
    x = _distance(distance)
    hgt = _validate.number("ramp", "height", height)
    ln = _validate.positive("ramp", "length", length)
    x0 = _validate.number("ramp", "start", start)
    u = np.clip((x - x0) / ln, 0.0, 1.0)
    return _defect(x, hgt * 0.5 * (1 - np.cos(np.pi * u)), "ramp", height=hgt, length=ln, start=x0)


def sinusoid(distance, *, amplitude, wavelength, start=0.0, waves=1) -> xr.DataArray:
    """A sinusoidal undulation of ``amplitude`` and ``wavelength`` over ``waves`` periods from ``start``
    (seed 002 Fig. 14: 1 mm over 5 m) [m]: ``h = amplitude sin(2 pi (x - start) / wavelength)``, 0 outside."""
    x = _distance(distance)
    a = _validate.number("sinusoid", "amplitude", amplitude)
    lam = _validate.positive("sinusoid", "wavelength", wavelength)
    x0 = _validate.number("sinusoid", "start", start)
    if int(waves) != waves or waves < 1:
        raise ValueError(f"sinusoid: waves must be a whole number >= 1; got {waves!r}")
    inside = (x >= x0) & (x <= x0 + waves * lam)
    out = np.where(inside, a * np.sin(2 * np.pi * (x - x0) / lam), 0.0)
    return _defect(x, out, "sinusoid", amplitude=a, wavelength=lam, start=x0, waves=int(waves))
