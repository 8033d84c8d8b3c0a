"""Layered viscoelastic ground: wave speeds, the exact Rayleigh speed and the wavenumber-domain
flexibility of layers over a half-space or a rigid base ([TGV] section 2.4).

The flexibility comes from the stiffness-matrix method of Kausel and Roesset
(1981) in the kernels of :mod:`tgvkit._kernels.ground`; see docs/model.md.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import xarray as xr

from .. import _validate
from .. import constants as C
from .._kernels import dispersion as _kd
from .._kernels import ground as _kg
from .._kernels import table as _kt
from .._labels import coord, stamp
from ..damping import model_code, modulus_factor
from ..params import Ground, Layer

__all__ = ["Layer", "Ground", "rayleigh_speed", "flexibility", "vertical_compliance", "dispersion", "phase_velocities", "secular", "mode_count",
           "kernel_arrays", "point_load_response", "load_response", "default_grid", "GridWarning",
           "strip_compliance", "GroundTable", "tabulate", "static_constants", "TableTooLarge", "damped", "radial"]

COMPONENTS = ("x", "y", "z")


from ..waves import rayleigh_speed


def kernel_arrays(ground: Ground, source_depth: float = 0.0, receiver_depth: float = 0.0) -> dict:
    """The ground as kernel arrays, with layers split at the source and receiver depths.

    Returns a dict with ``h``, ``lam``, ``mu``, ``rho``, ``eta`` (arrays),
    ``half_space``, ``damping``, ``omega_ref``, ``src`` and ``rcv`` (the
    interface indices of the two planes), the keyword arguments of the
    kernels in :mod:`tgvkit._kernels.ground`.
    """
    if not isinstance(ground, Ground):
        raise TypeError(f"ground must be a Ground; got {type(ground).__name__}")
    depths = {}
    for name, value in (("source_depth", source_depth), ("receiver_depth", receiver_depth)):
        depths[name] = _validate.positive("ground", name, value, allow_zero=True)
    interfaces = list(ground.interface_depths)
    bottom = interfaces[-1]
    materials = list(ground.layers)
    for name, d in depths.items():
        if ground.rigid_base and d > bottom * (1 + 1e-12):
            raise ValueError(f"{name} = {d!r} m lies in the rigid base (its top is at {bottom!r} m)")
    # split layers (or the half-space) at each requested depth
    cuts = sorted(set(depths.values()))
    for d in cuts:
        if any(abs(d - z) <= 1e-9 * max(1.0, z) for z in interfaces):
            continue
        if d > interfaces[-1]:
            materials.append(ground.base)  # a slice of the half-space above it
            interfaces.append(d)
            continue
        j = next(i for i in range(len(materials)) if interfaces[i] < d < interfaces[i + 1])
        materials.insert(j + 1, materials[j])
        interfaces.insert(j + 1, d)

    def index(d):
        return int(np.argmin([abs(d - z) for z in interfaces]))

    all_layers = materials + ([] if ground.rigid_base else [ground.base])
    return {
        "h": np.diff(np.array(interfaces, dtype=float)),
        "lam": np.array([m.lame_lambda for m in all_layers] + ([1.0] if ground.rigid_base else [])),
        "mu": np.array([m.shear_modulus for m in all_layers] + ([1.0] if ground.rigid_base else [])),
        "rho": np.array([m.density for m in all_layers] + ([1.0] if ground.rigid_base else [])),
        "eta": np.array([m.loss_factor for m in all_layers] + ([0.0] if ground.rigid_base else [])),
        "half_space": 0 if ground.rigid_base else 1,
        "damping": model_code(ground.damping),
        "omega_ref": 2 * np.pi * ground.reference_frequency,
        "src": index(depths["source_depth"]),
        "rcv": index(depths["receiver_depth"]),
    }


def wavenumbers(name, values, *, nonnegative=False):
    """A non-empty 1-D array of finite wavenumbers [rad m-1] named ``name`` (ValueError otherwise)."""
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a scalar or a non-empty 1-D sequence [rad/m]; got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite [rad/m]")
    if nonnegative and np.any(arr < 0):
        raise ValueError(f"{name} must be >= 0 (a radial wavenumber) [rad/m]; got {arr.min()!r}")
    return arr


def flexibility(ground: Ground, wavenumber_x, wavenumber_y, frequency, *, source_depth=0.0, receiver_depth=0.0,
                speed=0.0, stress=False):
    """Fourier-transformed flexibility of the ground ([TGV] ``gflex``), 3x3 and complex [m3 N-1].

    ``G[i, j](beta, gamma, omega)``: displacement component i (u, v, w along
    x, y, z; w positive downward) on the receiver plane due to a unit harmonic
    traction component j (px, py, pz) on the source plane, for fields
    ``exp(i (omega t + beta x + gamma y))``.

    With ``speed = c > 0`` the loads move along x at c: the frequency
    coordinate is then the load frequency Omega and each ``wavenumber_x`` beta
    is evaluated at ``omega = Omega - beta c`` (docs/model.md, Conventions).

    Parameters
    ----------
    ground : Ground
    wavenumber_x, wavenumber_y : array_like
        beta and gamma [rad m-1].
    frequency : float or array_like
        Frequency f (or load frequency) [Hz]; 0 and negative values allowed.
    source_depth, receiver_depth : float
        Depths of the source and receiver planes [m] ([TGV] ``h1tem``,
        ``h2tem``; layers are split there).
    speed : float
        Load speed c [m s-1], >= 0.
    stress : bool
        Also return the traction on the receiver plane ([TGV] ``istress``):
        the stress components (sigma_xz, sigma_yz, sigma_zz) just below it,
        tension positive, per unit applied traction (dimensionless).

    Returns
    -------
    xarray.DataArray or xarray.Dataset
        Dims (``component``, ``load_component``, ``frequency``, ``wavenumber_x``,
        ``wavenumber_y``). With ``stress=True`` a Dataset with variables
        ``displacement`` and ``stress``.

    Notes
    -----
    At ``k = 0`` and ``omega = 0`` over a half-space the flexibility is
    infinite (a uniform static traction on an elastic half-space); it is
    returned as ``inf``, never NaN.
    """
    beta = wavenumbers("wavenumber_x", wavenumber_x)
    gamma = wavenumbers("wavenumber_y", wavenumber_y)
    freq = _validate.frequencies("frequency", frequency)
    c = _validate.positive("flexibility", "speed", speed, allow_zero=True)
    _validate.memory("flexibility", f"the flexibility on {freq.size} x {beta.size} x {gamma.size} points",
                     9 * 16 * freq.size * beta.size * gamma.size * (2 if stress else 1))
    arrays = kernel_arrays(ground, source_depth, receiver_depth)
    out = np.empty((3, 3, freq.size, beta.size, gamma.size), dtype=np.complex128)
    sout = np.empty_like(out) if stress else np.empty((3, 3, 1, 1, 1), dtype=np.complex128)
    if c == 0:
        # a stationary load: every point with the same k = sqrt(beta^2 + gamma^2) shares one solution
        # (a symmetric grid has about a quarter of its points distinct), then the rotation to x, y
        k = np.hypot(beta[:, None], gamma[None, :])
        with np.errstate(invalid="ignore", divide="ignore"):
            cos = np.where(k > 0, beta[:, None] / k, 1.0)
            sin = np.where(k > 0, gamma[None, :] / k, 0.0)
        res = radial(arrays, k.ravel(), 2 * np.pi * freq, stress=stress).reshape(-1, freq.size, *k.shape)
        for n in range(freq.size):
            _rotate(res[:5, n], cos, sin, out[:, :, n])
            if stress:
                _rotate(res[5:, n], cos, sin, sout[:, :, n])
    else:
        # a moving load: each beta row has its own omega
        for n, f in enumerate(freq):
            _row_flexibility(arrays, beta, gamma, 2 * np.pi * f - beta * c, out[:, :, n],
                             sout[:, :, n] if stress else sout[:, :, 0], stress)
    coords = {
        "component": coord("component", list(COMPONENTS)),
        "load_component": coord("load_component", list(COMPONENTS)),
        "frequency": coord("frequency", freq),
        "wavenumber_x": coord("wavenumber_x", beta),
        "wavenumber_y": coord("wavenumber_y", gamma),
    }
    dims = ("component", "load_component", "frequency", "wavenumber_x", "wavenumber_y")
    disp = xr.DataArray(out, dims=dims, coords=coords, name="flexibility",
                        attrs={"units": "m3 N-1", "long_name": "Fourier-transformed ground flexibility"})
    inputs = dict(ground=ground, source_depth=float(source_depth), receiver_depth=float(receiver_depth),
                  speed=c)
    if not stress:
        return stamp(disp, **inputs)
    st = xr.DataArray(sout, dims=dims, coords=coords, name="stress",
                      attrs={"units": "1", "long_name": "Fourier-transformed stress on the receiver plane "
                             "per unit traction (sigma_xz, sigma_yz, sigma_zz)"})
    return stamp(xr.Dataset({"displacement": disp, "stress": st}), **inputs)


def _row_flexibility(arrays, beta, gamma, omega, out, sout, stress=False):
    """The 3x3 flexibility into ``out`` (3, 3, nbeta, ngamma), row i at its own ``omega[i]`` [rad s-1];
    within a row, one solution per distinct |gamma|."""
    gamma_unique, gamma_index = np.unique(np.abs(gamma), return_inverse=True)
    _kg.flexibility_grid(np.ascontiguousarray(beta, dtype=float), gamma, gamma_unique, gamma_index.astype(np.int64),
                         np.ascontiguousarray(omega, dtype=float), arrays["h"], arrays["lam"], arrays["mu"],
                         arrays["rho"], arrays["eta"], arrays["half_space"], arrays["damping"], arrays["omega_ref"],
                         arrays["src"], arrays["rcv"], out, sout, stress)


def _rotate(res, cos, sin, out):
    """The 3x3 (x, y, z) flexibility from the radial results ``res`` (5, ...) (as the kernel's ``_rotate``)."""
    grr, grz, gzr, gzz, gtt = res
    along = sin == 0  # k = 0 or gamma = 0: no mixing, and no 0 * inf for the static uniform load
    def times(r, z):  # real times complex part by part, 0 where r is (inf + 0j stays so; the kernel's _rotate)
        return np.where(r == 0, 0.0, r * z.real + 1j * (r * z.imag))

    with np.errstate(invalid="ignore"):
        out[0, 0] = np.where(along, grr, times(cos * cos, grr) + times(sin * sin, gtt))
        out[1, 1] = np.where(along, gtt, times(sin * sin, grr) + times(cos * cos, gtt))
        out[0, 1] = out[1, 0] = np.where(along, 0.0, times(cos * sin, grr - gtt))
    out[0, 2] = cos * grz
    out[1, 2] = np.where(along, 0.0, sin * grz)
    out[2, 0] = cos * gzr
    out[2, 1] = np.where(along, 0.0, sin * gzr)
    out[2, 2] = gzz


def vertical_compliance(ground: Ground, wavenumber, frequency, *, source_depth=0.0, receiver_depth=0.0):
    """Vertical compliance ``w / pz`` of the ground against the radial wavenumber [m3 N-1], complex.

    The axisymmetric part of :func:`flexibility`: ``G_zz`` depends on beta and
    gamma only through ``k = sqrt(beta^2 + gamma^2)``.

    Returns
    -------
    xarray.DataArray
        Dims (``frequency``, ``wavenumber``).
    """
    k = wavenumbers("wavenumber", wavenumber, nonnegative=True)
    freq = _validate.frequencies("frequency", frequency)
    arrays = kernel_arrays(ground, source_depth, receiver_depth)
    out = radial(arrays, k, 2 * np.pi * freq, stress=False)
    gzz = out[3]
    da = xr.DataArray(
        gzz, dims=("frequency", "wavenumber"),
        coords={"frequency": coord("frequency", freq), "wavenumber": coord("wavenumber", k)},
        name="vertical_compliance", attrs={"units": "m3 N-1", "long_name": "vertical compliance w/pz"},
    )
    return stamp(da, ground=ground, source_depth=float(source_depth), receiver_depth=float(receiver_depth))


def radial(arrays: dict, k: np.ndarray, omega: np.ndarray, *, stress: bool = False) -> np.ndarray:
    """Kernel results in the radial frame on an (omega, k) grid: array (5 or 10, nf, nk) [m3 N-1].

    ``arrays`` from :func:`kernel_arrays`; ``k`` radial wavenumbers [rad m-1]
    and ``omega`` angular frequencies [rad s-1] (both 1-D, not checked here: the
    callers validate them). Entries 0-4 are ``(G_rr, G_rz, G_zr, G_zz, G_tt)``,
    the response at the receiver depth to a unit load at the source depth of
    ``arrays`` (``[3]`` is :func:`vertical_compliance`'s ``G_zz``). The raw route of :func:`vertical_compliance` and
    :func:`tgvkit.freefield.transfer` (which needs ``G_rz`` too).
    """
    nres = _kg.N_OUT_STRESS if stress else _kg.N_OUT
    # repeated wavenumbers (a radial grid from hypot(beta, gamma), say) are solved once
    unique, inverse = np.unique(np.asarray(k, dtype=float), return_inverse=True)
    out = np.empty((nres, omega.size, unique.size), dtype=np.complex128)
    _kg.radial_grid(unique, np.ascontiguousarray(omega, dtype=float), arrays["h"],
                    arrays["lam"], arrays["mu"], arrays["rho"], arrays["eta"], arrays["half_space"],
                    arrays["damping"], arrays["omega_ref"], arrays["src"], arrays["rcv"], out, stress)
    return out if unique.size == np.size(k) and np.all(unique == k) else out[:, :, inverse.ravel()]


def _wave_arrays(ground: Ground) -> tuple:
    """(alpha, beta, rho, d): the layers' and the half-space's wave speeds and densities, the thicknesses."""
    if ground.rigid_base:
        raise ValueError("dispersion needs a half-space base (Ground.base is 'rigid')")
    layers = ground.layers + (ground.base,)
    alpha = np.array([layer.compression_wave_speed for layer in layers])
    beta = np.array([layer.shear_wave_speed for layer in layers])
    rho = np.array([layer.density for layer in layers])
    d = np.array([layer.thickness for layer in ground.layers], dtype=float)
    return alpha, beta, rho, d


def secular(ground: Ground, phase_velocity, frequency) -> np.ndarray:
    """The Rayleigh secular function of the elastic ground (loss factors removed), real; zero on a mode.

    The fast delta matrix of Buchen and Ben-Hador (1996) in real arithmetic,
    with the growth of evanescent layers factored out
    (:mod:`tgvkit._kernels.dispersion`): a smooth function of c without
    poles, finite at every layer's wave speed, whose sign changes below the
    half-space's shear wave speed are the Rayleigh-type modes. Its scale is
    arbitrary (only its sign and zeros mean something).
    """
    alpha, beta, rho, d = _wave_arrays(ground)
    c = np.atleast_1d(np.asarray(phase_velocity, dtype=float))
    if np.any(~(c > 0)) or not np.all(np.isfinite(c)):
        raise ValueError("phase_velocity must be finite and > 0")
    f = np.asarray(frequency, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise ValueError(f"secular: frequency must be finite and > 0 [Hz]; got {frequency!r}")
    try:
        f = np.broadcast_to(f, c.shape)
    except ValueError:
        raise ValueError(f"secular: frequency must be one value or one per phase velocity ({c.size}); got "
                         f"{f.size}") from None
    w = np.ascontiguousarray(2 * np.pi * f).ravel()
    out = np.empty(c.size)
    _kd.secular_grid(np.ascontiguousarray(c.ravel()), w, alpha, beta, rho, d, out)
    return out.reshape(c.shape)


#: Below this many frequency-mode pairs the root search runs on one thread: handing out a few
#: short searches to threads costs more than it saves, and threads fight on a busy machine.
SERIAL_DISPERSION = 256


def mode_count(ground: Ground, frequency) -> np.ndarray:
    """About how many Rayleigh-type modes propagate below the half-space's shear wave speed at each frequency.

    A layer of thickness h adds a guided P-SV mode each time its vertical S
    or P wavenumber (``omega sqrt(1/v^2 - 1/beta_hs^2)``, v its S or P speed)
    grows by about ``pi / h``: ``N ~ 2 f sum h (sqrt(1/beta^2 - 1/beta_hs^2) +
    sqrt(1/alpha^2 - 1/beta_hs^2))`` (a speed above the half-space's shear
    speed adds none). An estimate for sizing the root search, not a count.
    """
    alpha, beta, rho, d = _wave_arrays(ground)
    f = np.asarray(frequency, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError(f"mode_count.frequency must be finite and >= 0 [Hz]; got {frequency!r}")
    slow = (np.sqrt(np.maximum(1 / beta[:-1] ** 2 - 1 / beta[-1] ** 2, 0.0))
            + np.sqrt(np.maximum(1 / alpha[:-1] ** 2 - 1 / beta[-1] ** 2, 0.0)))
    return 2 * f * float(np.sum(d * slow))


def phase_velocities(ground: Ground, frequency, modes: int = 1, *, samples=None, tolerance: float = 1e-12,
                     max_phase_velocity=None) -> np.ndarray:
    """:func:`dispersion` as a plain array (frequency, mode) [m s-1], for callers that search over frequency.

    ``max_phase_velocity`` [m s-1] (a number or one per frequency) ends the
    search there: faster modes are NaN, and the scan costs only the part of
    the range below it (with the same bracketing density).
    """
    alpha, beta, rho, d = _wave_arrays(ground)
    freq = _validate.frequencies("frequency", frequency, allow_zero=False)
    if np.any(freq < 0):
        raise ValueError("frequency must be > 0 for dispersion")
    if not isinstance(modes, (int, np.integer)) or isinstance(modes, bool) or modes < 1:
        raise ValueError(f"modes must be a whole number >= 1; got {modes!r}")
    if samples is None:
        count = mode_count(ground, freq)
        _check_scan_size(ground, freq, count)
        n_scan = (32 + C.DISPERSION_POINTS_PER_MODE_BASE * np.ceil(count)).astype(np.int64)
        per_pi = C.DISPERSION_POINTS_PER_PI
    elif isinstance(samples, (int, np.integer)) and not isinstance(samples, bool) and samples >= 16:
        if samples > C.MAX_DISPERSION_POINTS:
            raise ValueError(f"samples must be <= {C.MAX_DISPERSION_POINTS:g} (tgvkit.constants.MAX_DISPERSION_POINTS); "
                             f"got {samples!r}")
        n_scan = np.full(freq.size, int(samples), dtype=np.int64)
        per_pi = 0
    else:
        raise ValueError(f"samples must be a whole number >= 16 or None; got {samples!r}")
    if not (1e-15 <= tolerance <= 1e-3):
        raise ValueError(f"tolerance must be in [1e-15, 1e-3]; got {tolerance!r}")
    c_max = ground.base.shear_wave_speed * (1 - 1e-9)
    c_min = 0.8 * ground.min_rayleigh_speed
    if max_phase_velocity is None:
        c_hi = np.full(freq.size, c_max)
    else:
        c_hi = np.minimum(np.broadcast_to(np.asarray(max_phase_velocity, dtype=float), freq.shape), c_max)
        if np.any(np.isnan(c_hi)):
            raise ValueError("max_phase_velocity must not be NaN")
        # the same bracketing density over the shorter range
        share = np.clip((1 / c_min - 1 / np.maximum(c_hi, c_min)) / (1 / c_min - 1 / c_max), 0.0, 1.0)
        n_scan = np.where(c_hi > c_min, np.maximum(np.ceil(share * n_scan), 2), 0).astype(np.int64)
    result = np.empty((freq.size, int(modes)))
    kernel = _kd.rayleigh_modes if freq.size * modes < SERIAL_DISPERSION else _kd.rayleigh_modes_parallel
    kernel(np.ascontiguousarray(2 * np.pi * freq), c_min, np.ascontiguousarray(c_hi), n_scan, per_pi, alpha, beta,
           rho, d, float(tolerance), result)
    return result


def _check_scan_size(ground: Ground, freq: np.ndarray, count: np.ndarray) -> None:
    """Refuse a root scan of more than MAX_DISPERSION_POINTS points at a frequency (very thick slow layers: a
    1e9 m layer has ~1e7 modes at 10 Hz and took 30-40 s; from ~1e19 m the count overflowed int64 into NaN),
    naming the layer that makes it."""
    points = 32 + (C.DISPERSION_POINTS_PER_MODE_BASE + C.DISPERSION_POINTS_PER_PI) * np.asarray(count, dtype=float)
    worst = int(np.argmax(points))
    if not points[worst] <= C.MAX_DISPERSION_POINTS:
        alpha, beta, rho, d = _wave_arrays(ground)
        slow = (np.sqrt(np.maximum(1 / beta[:-1] ** 2 - 1 / beta[-1] ** 2, 0.0))
                + np.sqrt(np.maximum(1 / alpha[:-1] ** 2 - 1 / beta[-1] ** 2, 0.0)))
        layer = int(np.argmax(d * slow))
        raise ValueError(
            f"dispersion: at {freq[worst]:g} Hz the ground has about {count[worst]:.3g} modes below the half-space's "
            f"shear wave speed, mostly from layer {layer} (thickness {d[layer]:g} m); the root scan would need "
            f"{points[worst]:.3g} points (limit {C.MAX_DISPERSION_POINTS:g}, tgvkit.constants.MAX_DISPERSION_POINTS): "
            "use thinner layers (a layer this thick is a half-space for surface waves) or lower frequencies")


def dispersion(ground: Ground, frequency, modes: int = 3, *, samples=None, tolerance: float = 1e-12) -> xr.Dataset:
    """Phase velocities of the Rayleigh-type surface-wave modes of the elastic ground [m s-1].

    The loss factors are left out (the modes of the elastic stack). Roots in
    c of the secular function (:func:`secular`, no poles) between 0.8 times
    the smallest Rayleigh speed of the layers and the shear wave speed of the
    half-space: bracketed on points spaced evenly in slowness, scanned from
    the slow end until ``modes`` roots are found, and refined by Brent's
    method to ``tolerance`` (relative), all in one compiled call. By default
    the bracketing uses ``32 + 8 N`` points at each frequency evenly in
    slowness, where N is the number of modes that propagate there
    (:func:`mode_count`), and 8 more per pi of each layer's vertical phase
    ``omega h sqrt(1/v^2 - 1/c^2)`` (v its S and P speeds), evenly in that
    vertical slowness: the modes crowd just above each layer's wave speeds,
    where the phase grows like ``sqrt(c - v)``
    (:func:`tgvkit._kernels.dispersion.scan_points`). A local minimum of
    ``|secular|`` at a scan point with no sign change on either side is
    searched (golden section) for a pair of roots closer than one step,
    as near an osculation of two modes. ``samples`` gives a plain scan of
    that many points evenly in slowness instead. A scan of more than
    :data:`tgvkit.constants.MAX_DISPERSION_POINTS` points at a frequency
    (very thick slow layers) is refused with the layer's thickness.
    ``tests/test_dispersion.py`` checks the default against 4000 points on
    1-300 Hz and against disba where modes crowd.

    Mode 0 is the fundamental (slowest) mode; a mode that does not exist at
    a frequency (below its cut-off) is NaN. Small problems (fewer than
    :data:`SERIAL_DISPERSION` frequency-mode pairs) run on one thread.

    Parameters
    ----------
    ground : Ground
        Layers over a half-space (a rigid base has no upper bound on its
        guided modes' speeds and is not supported here).
    frequency : float or array_like
        Frequencies [Hz], > 0.
    modes : int
        Number of modes, >= 1.
    samples : int, optional
        Bracketing points at every frequency, 16 to ``MAX_DISPERSION_POINTS``.
    tolerance : float
        Relative tolerance of each root, in [1e-15, 1e-3].

    Returns
    -------
    xarray.Dataset
        ``phase_velocity`` with dims (``frequency``, ``mode``).
    """
    result = phase_velocities(ground, frequency, modes, samples=samples, tolerance=tolerance)
    freq = _validate.frequencies("frequency", frequency, allow_zero=False)
    ds = xr.Dataset({"phase_velocity": (("frequency", "mode"), result,
                                        {"units": "m s-1", "long_name": "phase velocity of the surface-wave modes"})},
                    coords={"frequency": coord("frequency", freq), "mode": coord("mode", np.arange(modes))})
    return stamp(ds, ground=ground)


# --------------------------------------------------------------------------- speed-independent table


@dataclasses.dataclass(frozen=True, eq=False)
class GroundTable:
    """The ground's radial flexibility tabulated over (k, omega), made by :func:`tabulate`.

    ``values[q, i, j] = k G_q(k_i, omega)`` (q = 0 ... 4: ``G_rr``, ``G_rz``,
    ``G_zr``, ``G_zz``, ``G_tt``, the kernel's order, for loads on the
    surface) at ``k_i = exp(lnk0
    + i dlnk)`` and phase velocity ``v_j = v0 sinh(j ds)`` (``omega = k v``).
    It depends on the ground and the receiver depth only, so one table serves
    every speed and load frequency within its range.
    """

    ground: Ground
    receiver_depth: float
    lnk0: float
    dlnk: float
    ds: float
    v0: float
    values: np.ndarray

    @property
    def grid(self) -> tuple:
        """The interpolation arguments of the table kernels: (lnk0, dlnk, ds, v0)."""
        return self.lnk0, self.dlnk, self.ds, self.v0

    @property
    def wavenumber_range(self) -> tuple:
        """Smallest and largest tabulated radial wavenumber [rad m-1]."""
        return math.exp(self.lnk0), math.exp(self.lnk0 + (self.values.shape[1] - 1) * self.dlnk)

    @property
    def max_phase_velocity(self) -> float:
        """Largest tabulated phase velocity |omega| / k [m s-1]."""
        return self.v0 * math.sinh((self.values.shape[2] - 1) * self.ds)

    def check(self, ground, k_min, k_max, omega_abs):
        """Raise ValueError unless the table is the ground's and covers wavenumbers and frequencies."""
        if ground != self.ground:
            raise ValueError("the GroundTable was made for another ground")
        if np.size(k_min) == 0:
            return
        lo, hi = self.wavenumber_range
        kmin, kmax = float(np.min(k_min)), float(np.max(k_max))
        if kmin < lo * (1 - 1e-9) or kmax > hi * (1 + 1e-9):
            raise ValueError(f"the GroundTable covers wavenumbers {lo:.4g} ... {hi:.4g} rad/m; "
                             f"{kmin:.4g} ... {kmax:.4g} rad/m are needed")
        with np.errstate(divide="ignore", invalid="ignore"):
            v = np.where(np.asarray(k_min) > 0, omega_abs / np.asarray(k_min), 0.0)
        if v.size and float(v.max()) > self.max_phase_velocity * (1 + 1e-9):
            raise ValueError(f"the GroundTable covers phase velocities up to {self.max_phase_velocity:.4g} m/s; "
                             f"{float(v.max()):.4g} m/s is needed")

    def lookup(self, k, omega) -> np.ndarray:
        """``(G_rr, G_rz, G_zr, G_zz, G_tt)`` interpolated at paired k [rad m-1], omega [rad s-1]: shape (5, n).

        A point outside the table (its wavenumbers, or a phase velocity above its
        largest) raises ValueError (:meth:`check`): the table never extrapolates.
        """
        k = np.ascontiguousarray(np.atleast_1d(np.asarray(k, dtype=float)))
        omega = np.ascontiguousarray(np.broadcast_to(np.asarray(omega, dtype=float), k.shape))
        if not (np.all(np.isfinite(k)) and np.all(np.isfinite(omega))):
            raise ValueError("GroundTable.lookup: k and omega must be finite")
        # never extrapolate: outside its wavenumbers and phase velocities the table says so
        self.check(self.ground, k, k, np.abs(omega))
        out = np.empty((self.values.shape[0], k.size), dtype=np.complex128)
        _kt.points(k, omega, self.values, *self.grid, out)
        return out


@functools.lru_cache(maxsize=32)
def damped(ground: Ground) -> Ground:
    """The ground with every loss factor below :data:`tgvkit.constants.LOSS_FACTOR_FLOOR_ELASTIC` raised to it.

    The strip integrals of an elastic ground have the surface-wave poles on
    the real axis; with this small loss they are resolved peaks, and the
    result is the limit of vanishing damping to within about the floor
    (``tests/test_critical_speed.py``). Other grounds are returned unchanged.
    """
    if not isinstance(ground, Ground):
        raise TypeError(f"damped: ground must be a Ground; got {type(ground).__name__}")
    floor = C.LOSS_FACTOR_FLOOR_ELASTIC
    if ground.min_loss_factor >= floor:
        return ground

    def lift(layer):
        return layer if layer.loss_factor >= floor else dataclasses.replace(layer, loss_factor=floor)

    base = ground.base if ground.rigid_base else lift(ground.base)
    return dataclasses.replace(ground, layers=tuple(lift(layer) for layer in ground.layers), base=base)


def tabulate(ground: Ground, *, wavenumber_range, max_phase_velocity, receiver_depth=0.0,
             points_per_width=C.TABLE_POINTS_PER_WIDTH) -> GroundTable:
    """Tabulate the ground's response to vertical surface loads for reuse across speeds (issue 4, item 3).

    The flexibility ``G(k, omega)`` does not depend on the speed or the load
    frequency; a moving load only picks the pairs ``(k, omega = Omega - beta c)``
    it needs. This evaluates ``k G`` (the five radial components) once on a grid uniform in
    ``ln k`` and in ``asinh(v / v0)`` (v = |omega| / k the phase velocity) and
    interpolates them (cubic in both directions) for every speed.

    Parameters
    ----------
    ground : Ground
    wavenumber_range : (float, float)
        Smallest and largest radial wavenumber to cover [rad m-1], > 0.
    max_phase_velocity : float
        Largest ``|omega| / k`` to cover [m s-1].
    receiver_depth : float
        Depth of the receiver plane [m] (loads on the surface).
    points_per_width : float
        Grid points per half-width of a surface-wave pole, whose relative
        width is about ``eta / 2`` for the smallest loss factor eta: the steps
        are ``d ln k = d asinh(v / v0) = eta / (2 points_per_width)``. The
        default, 4, keeps the interpolation error of the rail deflection
        below 1e-3 (``tests/test_track.py``).

    Returns
    -------
    GroundTable
    """
    if not isinstance(ground, Ground):
        raise TypeError(f"ground must be a Ground; got {type(ground).__name__}")
    try:
        k_lo, k_hi = (float(v) for v in wavenumber_range)
    except (TypeError, ValueError):
        raise TypeError(f"wavenumber_range must be two numbers [rad/m]; got {wavenumber_range!r}") from None
    if not (0 < k_lo < k_hi < math.inf):
        raise ValueError(f"wavenumber_range must satisfy 0 < k_min < k_max < inf [rad/m]; got {wavenumber_range!r}")
    v_max = _validate.positive("tabulate", "max_phase_velocity", max_phase_velocity)
    ppw = _validate.positive("tabulate", "points_per_width", points_per_width)
    # (an elastic ground is tabulated as the coupling evaluates it, at the floor loss factor: damped)
    eta = max(damped(ground).min_loss_factor, C.LOSS_FACTOR_FLOOR_TABLE)
    step = eta / (2 * ppw)
    v0 = 0.1 * ground.min_shear_wave_speed
    # the nodes lie on one lattice per ground (ln k = i step, i whole), so that two tables of the same ground
    # give the same value wherever both cover a point; three extra nodes beyond each end keep the cubic
    # stencil centred
    i_lo = int(math.floor(math.log(k_lo) / step)) - 3
    nk = int(math.ceil(math.log(k_hi) / step)) - i_lo + 4
    ns = int(math.ceil(math.asinh(v_max / v0) / step)) + 4
    nbytes = _kt.N_TABLE * nk * ns * 16
    if nbytes > C.TABLE_MEMORY_LIMIT:
        raise TableTooLarge(f"tabulate: the table would take {nbytes / 2**30:.3g} GiB ({nk} x {ns} nodes for the "
                            f"smallest loss factor {eta:g}, limit {C.TABLE_MEMORY_LIMIT / 2**30:g} GiB); evaluate "
                            "the flexibility directly (method='direct'), or narrow the wavenumber range")
    lnk = step * (i_lo + np.arange(nk))
    lnk0 = float(lnk[0])
    s = step * np.arange(ns)
    arrays = kernel_arrays(damped(ground), 0.0, receiver_depth)
    values = np.empty((_kt.N_TABLE, nk, ns), dtype=np.complex128)
    _kt.build(lnk, s, v0, arrays["h"], arrays["lam"], arrays["mu"], arrays["rho"], arrays["eta"],
              arrays["half_space"], arrays["damping"], arrays["omega_ref"], arrays["src"], arrays["rcv"], values)
    return GroundTable(ground, float(receiver_depth), lnk0, step, step, v0, values)


# --------------------------------------------------------------------------- space domain


class TableTooLarge(ValueError):
    """A ground table would exceed :data:`tgvkit.constants.TABLE_MEMORY_LIMIT` (a lightly damped or elastic
    ground: the table's nodes grow as 1 / eta^2)."""


class GridWarning(UserWarning):
    """A wavenumber grid too coarse or too short for the requested output."""


@functools.lru_cache(maxsize=32)
def _elastic_static_constants(top: Layer) -> tuple:
    """``(A, B, C, D)`` of an elastic half-space of the material ``top``: ``G_zz = A / k``, ``G_rz = B / k``,
    ``G_rr = C / k``, ``G_tt = D / k`` (static)."""
    arrays = kernel_arrays(Ground((), dataclasses.replace(top, thickness=math.inf, loss_factor=0.0)))
    res = radial(arrays, np.array([1.0]), np.array([0.0]))[:, 0, 0]
    return complex(res[3]), complex(res[1]), complex(res[0]), complex(res[4])


def _modulus_factor(ground: Ground, loss_factor: float, omega):
    """The complex modulus factor of the ground's damping model at omega [rad s-1] (scalar or array)."""
    return modulus_factor(loss_factor, omega, model=ground.damping, reference_frequency=ground.reference_frequency)


def _top_static_constants(ground: Ground, omega) -> tuple:
    """High-wavenumber limits of the surface compliance: ``G_zz ~ A / k``, ``G_rz ~ B / k``.

    Those of a half-space of the top material (the static Boussinesq solution,
    which the layered ground tends to when ``k h1 >> 1``), taken from the kernel's
    static route and scaled by the complex modulus factor at ``omega`` (which may
    be an array).
    """
    return _top_constants(ground, omega)[:2]


def static_constants(ground: Ground, omega) -> tuple:
    """High-wavenumber (static) limits of the surface flexibility, damped at omega [rad s-1] (scalar or array).

    ``(A, B, C, D)`` with ``G_zz ~ A / k``, ``G_rz ~ B / k``, ``G_rr ~ C / k``,
    ``G_tt ~ D / k`` as ``k h1 -> infinity``: the static Boussinesq solution of
    a half-space of the top material, divided by its complex modulus factor at
    omega. Units m2 N-1 (times k: m3 N-1).
    """
    if not isinstance(ground, Ground):
        raise TypeError(f"static_constants: ground must be a Ground; got {type(ground).__name__}")
    w = np.asarray(omega, dtype=float) if not isinstance(omega, str) else omega
    if isinstance(w, str) or not np.all(np.isfinite(w)):
        raise ValueError(f"static_constants.omega must be finite [rad/s]; got {omega!r}")
    return _top_constants(ground, omega)


def _top_constants(ground: Ground, omega) -> tuple:
    """``(A, B, C, D)`` of :func:`_elastic_static_constants` for the top material, damped at omega."""
    top = ground.all_layers[0]
    factor = _modulus_factor(ground, top.loss_factor, omega)
    return tuple(c / factor for c in _elastic_static_constants(top))



#: Gauss-Legendre nodes and weights on [-1, 1] of the Hankel panels of :func:`point_load_response`
_GAUSS_X = np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
_GAUSS_W = np.array([5 / 9, 8 / 9, 5 / 9])
#: the most wavenumber nodes :func:`point_load_response` takes per frequency
MAX_HANKEL_NODES = 2_000_000


def _static_point_field(layer: Layer, factor, kind: str, z: float, c: float):
    r"""The static field of a vertical point load in a homogeneous body of ``layer``'s material, damped by the
    modulus ``factor``: functions ``(kw(k), kr(k), w(r), u(r))``.

    ``kw = k G_zz`` and ``kr = k G_rz`` in the wavenumber domain (for the Hankel transforms of
    :func:`point_load_response`) and ``w``, ``u`` their transforms in closed form [m N-1]. ``kind``
    "boussinesq": the load on the surface of a half-space, receiver at depth z [Boussinesq1885],

    .. math::

        k G_{zz} = \frac{e^{-kz}}{2\mu}\,[2(1-\nu) + kz], \quad k G_{rz} = \frac{i e^{-kz}}{2\mu}\,[(1-2\nu) - kz],
        \quad w = \frac{1}{4\pi\mu R}\Big[2(1-\nu) + \frac{z^2}{R^2}\Big], \quad
        u_r = \frac{1}{4\pi\mu}\Big[\frac{rz}{R^3} - \frac{(1-2\nu)\,r}{R(R+z)}\Big];

    "kelvin": the load at depth c in a full space, receiver at depth z (a = z - c) [Kelvin1848],

    .. math::

        k G_{zz} = \frac{[(3-4\nu) + k|a|]\,e^{-k|a|}}{8\mu(1-\nu)}, \quad
        k G_{rz} = \frac{-i a k\,e^{-k|a|}}{8\mu(1-\nu)}, \quad
        w = \frac{1}{16\pi\mu(1-\nu)}\Big[\frac{3-4\nu}{R} + \frac{a^2}{R^3}\Big], \quad
        u_r = \frac{r a}{16\pi\mu(1-\nu) R^3},

    with ``R = sqrt(r^2 + z^2)`` (``sqrt(r^2 + a^2)``) and ``mu`` the complex shear modulus. Both are the
    large-k limits of the kernel's compliance (``tests/test_ground.py`` checks them against it).
    """
    mu = layer.shear_modulus * factor
    nu = layer.poisson_ratio
    if kind == "boussinesq":
        def kw(k):
            return np.exp(-k * z) * (2 * (1 - nu) + k * z) / (2 * mu)

        def kr(k):
            return 1j * np.exp(-k * z) * ((1 - 2 * nu) - k * z) / (2 * mu)

        def w(r):
            big_r = np.hypot(r, z)
            return (2 * (1 - nu) / big_r + z * z / big_r**3) / (4 * np.pi * mu)

        def u(r):
            big_r = np.hypot(r, z)
            return (r * z / big_r**3 - (1 - 2 * nu) * r / (big_r * (big_r + z))) / (4 * np.pi * mu)

        return kw, kr, w, u
    a = z - c
    scale = 8 * mu * (1 - nu)

    def kw(k):
        return ((3 - 4 * nu) + k * abs(a)) * np.exp(-k * abs(a)) / scale

    def kr(k):
        return -1j * a * k * np.exp(-k * abs(a)) / scale

    def w(r):
        big_r = np.hypot(r, a)
        return ((3 - 4 * nu) / big_r + a * a / big_r**3) / (2 * np.pi * scale)

    def u(r):
        big_r = np.hypot(r, a)
        return r * a / big_r**3 / (2 * np.pi * scale)

    return kw, kr, w, u


def _hankel_plan(ground: Ground, depth: float, source_depth: float) -> dict:
    """What the integrands of :func:`point_load_response` subtract, and their length scales [m].

    ``kind`` "boussinesq" (the load on the surface, the receiver in the top material), "kelvin" (load and
    receiver in one layer or the half-space) or None; ``layer`` the material of the subtracted static
    field; ``decay`` the shortest length L of the ``exp(-k L)`` the remainder (or, with nothing
    subtracted, the whole integrand) decays with beyond the surface waves (inf if none); ``scale`` the
    longest length D over which the integrand varies like ``exp(-k D)`` near k = 0 (the depths and twice
    the deepest interface's: its reflection).
    """
    z, c = depth, source_depth
    interfaces = ground.interface_depths  # 0 first, the top of the base last
    bottom = interfaces[-1]
    materials = ground.layers + (ground.base,)  # the base last (rigid: no material)

    def layer_of(d):
        """Indices of the materials (layers, then the base) whose closed interval holds depth d."""
        held = [j for j in range(len(ground.layers)) if interfaces[j] <= d <= interfaces[j + 1]]
        if d >= bottom and not ground.rigid_base:
            held.append(len(ground.layers))
        return held

    common = sorted(set(layer_of(z)) & set(layer_of(c)))
    kind, layer, decay = None, None, abs(z - c) if z != c else math.inf
    if c == 0 and common:
        # the load on the surface: Boussinesq's field of the top material; the remainder is the layering's
        # reflections, exp(-k (2 h1 - z)), and the dynamic part
        kind, layer = "boussinesq", materials[0]
        decay = 2 * interfaces[1] - z if ground.layers or ground.rigid_base else math.inf
    elif common:
        j = common[0]
        top = interfaces[j]
        base = interfaces[j + 1] if j < len(ground.layers) else math.inf
        if z == c and z > 0 and z in interfaces[1:]:
            raise ValueError(f"point_load_response: the source and the receiver lie on the interface at {z:g} m "
                             "between two materials, where the near field of a point load is that of neither: "
                             "move depth or source_depth off the interface (by 1 mm, say)")
        # the load inside one material: Kelvin's full-space field; the remainder is the images in the faces of
        # the layer (the free surface or interfaces), exp(-k (z + c - 2 top)) and exp(-k (2 base - z - c))
        kind, layer = "kelvin", materials[j]
        decay = min(z + c - 2 * top, 2 * base - z - c)
    if decay <= 0:
        decay = math.inf  # (an image on the plane itself: none beyond the static field's own)
    deepest = bottom if (ground.layers or ground.rigid_base) else 0.0
    return {"kind": kind, "layer": layer, "decay": decay, "scale": max(z + c, 2 * deepest)}


def _hankel_panels(k_split, k_end, fine, bessel, scale, limit, relative=0.05):
    """Panel edges [rad m-1] on [0, k_end]: width ``fine`` up to ``k_split`` (the surface waves' poles and
    branch points), then widening geometrically (``relative k``: the poles' tails, ``exp(-k D)``) up to the
    Bessel functions' width ``bessel``, then uniform. Without the poles (``k_split = 0``, 0 Hz) the panels
    start at ``1 / (2 scale)``, where ``exp(-k scale)`` varies (D = ``scale``). None if that takes more than
    ``limit`` panels (counted before anything is allocated)."""
    plan = []  # (kind, start, stop, count)
    k = 0.0
    if k_split > 0:
        plan.append(("linear", 0.0, k_split, math.ceil(k_split / fine)))
        k = k_split
    elif scale > 0 and 1 / (2 * scale) < bessel:
        near = 1 / (2 * scale)
        k = min(k_end, near / relative)  # uniform steps of 1 / (2 D) up to where relative ones take over
        plan.append(("linear", 0.0, k, math.ceil(k / near)))
    if 0 < k < k_end:
        k_cap = min(k_end, max(k, bessel / relative))  # geometric steps up to where they reach the Bessel width
        if k_cap > k:
            plan.append(("geometric", k, k_cap, math.ceil(math.log(k_cap / k) / math.log1p(relative))))
            k = k_cap
    if k_end > k:
        plan.append(("linear", k, k_end, math.ceil((k_end - k) / bessel)))
    if not plan or sum(n for *_, n in plan) > limit:
        return None
    pieces = [np.zeros(1)]
    for kind, a, b, n in plan:
        pieces.append((np.linspace if kind == "linear" else np.geomspace)(a, b, max(int(n), 1) + 1)[1:])
    return np.concatenate(pieces)


def point_load_response(ground: Ground, frequency, distance, *, depth=0.0, source_depth=0.0, wavenumber_step=None,
                        max_wavenumber=None) -> xr.Dataset:
    """Response to a vertical harmonic point load, by Hankel transform [m N-1].

    .. math::

        w(r) = \\frac{1}{2\\pi} \\int_0^\\infty G_{zz}(k)\\, J_0(k r)\\, k\\, dk, \\qquad
        u_r(r) = \\frac{i}{2\\pi} \\int_0^\\infty G_{rz}(k)\\, J_1(k r)\\, k\\, dk

    for a unit load (downward) at depth ``source_depth`` (on the surface by default) and receivers at
    ``depth``. The static field of the material around the load is subtracted from the integrands and
    added back in closed form: Boussinesq's at depth z for a load on the surface (with the receiver in the
    top material; ``A / (2 pi r)``, ``i B / (2 pi r)`` on the surface), Kelvin's for a load and a receiver
    inside one layer (:func:`_static_point_field`), so that the remainder decays like k^-3 or
    exponentially. The remainder is integrated by three-point Gauss-Legendre panels on the real k axis:
    narrow over the surface waves' poles, narrow near k = 0 where the integrand varies like
    ``exp(-k D)`` (D the depths and twice the deepest interface's), never wider than an eighth of the
    Bessel functions' period at the largest distance, out to where the remainder has decayed. The poles
    lie off the real axis only through the damping: every layer needs a loss factor > 0.

    Parameters
    ----------
    ground : Ground
    frequency : float or array_like
        Frequencies [Hz].
    distance : array_like
        Horizontal distances from the load r [m], > 0 (or >= 0 off the load's plane).
    depth : float
        Receiver depth [m].
    source_depth : float
        Depth of the load [m] (0: on the surface).
    wavenumber_step, max_wavenumber : float, optional
        The panels' width and the end of the k range [rad m-1]; by default fine enough to resolve the
        narrowest surface-wave pole, the depths and the Bessel oscillation at the largest distance, and
        long enough for the smallest distance and the depths. A grid coarser or shorter than that gives
        a :class:`GridWarning`.

    Returns
    -------
    xarray.Dataset
        Variables ``w`` (vertical, downward) and ``radial`` (away from the load), complex, dims
        (``frequency``, ``distance``).
    """
    import warnings

    from scipy.special import j0, j1

    freq = _validate.frequencies("frequency", frequency)
    depth = _validate.positive("point_load_response", "depth", depth, allow_zero=True)
    source_depth = _validate.positive("point_load_response", "source_depth", source_depth, allow_zero=True)
    r = np.atleast_1d(np.asarray(distance, dtype=float))
    on_plane = depth == source_depth
    if r.ndim != 1 or r.size == 0 or not np.all(np.isfinite(r)) or np.any(r < 0) or (on_plane and np.any(r == 0)):
        raise ValueError("distance must be a non-empty 1-D sequence of finite distances > 0 [m] (>= 0 off the "
                         "load's plane: depth != source_depth)")
    arrays = kernel_arrays(ground, source_depth, depth)
    if ground.rigid_base and source_depth >= ground.interface_depths[-1]:
        raise ValueError(f"point_load_response: source_depth = {source_depth:g} m is on the rigid base (its top is "
                         f"at {ground.interface_depths[-1]:g} m), which no load there moves; give a smaller "
                         "source_depth")
    eta = ground.min_loss_factor
    if eta <= 0:
        raise ValueError("point_load_response needs a loss factor > 0 in every layer: the surface-wave poles "
                         "would lie on the real wavenumber axis")
    plan = _hankel_plan(ground, depth, source_depth)
    c_min = ground.min_rayleigh_speed
    c_max = ground.max_shear_wave_speed
    r_max = float(r.max())
    r_min = float(r.min())
    bessel = 2 * np.pi / (8 * r_max) if r_max > 0 else math.inf
    user_step = None if wavenumber_step is None else _validate.positive("point_load_response", "wavenumber_step",
                                                                         wavenumber_step)
    user_end = None if max_wavenumber is None else _validate.positive("point_load_response", "max_wavenumber",
                                                                       max_wavenumber)
    separation = abs(depth - source_depth)
    w = np.empty((freq.size, r.size), dtype=complex)
    u = np.empty_like(w)
    steps = []
    short = []
    for i, f in enumerate(freq):
        omega = 2 * np.pi * f
        k_wave = abs(omega) / c_min
        # the loss at this frequency (a viscous ground's grows with it) sets the poles' widths: the narrowest
        # is |omega| / c_max wide times eta / 2
        loss = eta if ground.damping == "hysteretic" else eta * abs(omega) / (2 * np.pi * ground.reference_frequency)
        fine = min(min(loss, 1.0) * abs(omega) / (4 * c_max), bessel) if omega != 0 else bessel
        if plan["scale"] > 0:
            fine = min(fine, 1 / (2 * plan["scale"]))
        # the end: the remainder of the static field falls like k^-3 (150 / r_min leaves the Bessel tail
        # negligible), every exponential exp(-k L) by e^-40 at 40 / L
        tail = []
        if plan["kind"] is not None:
            tail.append(150 / r_min if r_min > 0 else math.inf)
            if separation > 0:
                tail[-1] = min(tail[-1], 40 / separation)
        elif separation > 0:
            tail.append(40 / separation)
        if math.isfinite(plan["decay"]):
            tail.append(40 / plan["decay"])
        k_end = max([16 * k_wave] + tail)
        if not math.isfinite(k_end):
            raise ValueError("point_load_response: a receiver at distance 0 needs a receiver depth off the load's "
                             "plane")
        if user_step is not None:
            if user_step > 1.01 * fine:
                short.append(f"wavenumber_step {user_step:.3g} rad/m is coarser than the {fine:.3g} rad/m this "
                             f"case needs at {f:g} Hz")
            fine = user_step
        if user_end is not None:
            if user_end < 0.99 * k_end:
                short.append(f"max_wavenumber {user_end:.3g} rad/m is short of the {k_end:.3g} rad/m this case "
                             f"needs at {f:g} Hz")
            k_end = user_end
        limit = MAX_HANKEL_NODES // 3
        if user_step is not None:
            edges = _hankel_panels(0.0, k_end, fine, fine, 0.0, limit)
        else:
            edges = _hankel_panels(min(1.3 * k_wave, k_end), k_end, fine, bessel, plan["scale"], limit)
        if edges is None:
            raise ValueError(f"point_load_response: the wavenumber grid would need more than {MAX_HANKEL_NODES:g} "
                             f"points at {f:g} Hz (tgvkit.ground.MAX_HANKEL_NODES; distances {r_min:g} to "
                             f"{r_max:g} m, depth {depth:g} m, source_depth {source_depth:g} m, up to {k_end:.3g} "
                             "rad/m): give fewer or nearer distances, or a wavenumber_step and max_wavenumber")
        half = 0.5 * np.diff(edges)
        mid = 0.5 * (edges[1:] + edges[:-1])
        k = (mid[:, None] + half[:, None] * _GAUSS_X[None, :]).ravel()
        dk = (half[:, None] * _GAUSS_W[None, :]).ravel()
        steps.append((float((2 * half).min()), float(edges[-1])))
        res = radial(arrays, k, np.array([omega]))[:, 0]
        hz, hr = k * res[3], k * res[1]  # k G_zz, k G_rz
        closed_w = np.zeros(r.size, dtype=complex)
        closed_u = np.zeros(r.size, dtype=complex)
        if plan["kind"] is not None:
            factor = complex(_modulus_factor(ground, plan["layer"].loss_factor, omega))
            kw, kr, cw, cu = _static_point_field(plan["layer"], factor, plan["kind"], depth, source_depth)
            hz = hz - kw(k)
            hr = hr - kr(k)
            closed_w = cw(r).astype(complex)
            closed_u = cu(r).astype(complex)
        # the Bessel factors in blocks of nodes (the full matrix of a long grid and many distances is large)
        acc_w = np.zeros(r.size, dtype=complex)
        acc_u = np.zeros(r.size, dtype=complex)
        block = max(1, 2**21 // r.size)
        for s in range(0, k.size, block):
            kr_ = k[s:s + block, None] * r[None, :]
            acc_w += (hz[s:s + block] * dk[s:s + block]) @ j0(kr_)
            acc_u += (hr[s:s + block] * dk[s:s + block]) @ j1(kr_)
        w[i] = acc_w / (2 * np.pi) + closed_w
        u[i] = 1j * acc_u / (2 * np.pi) + closed_u
    if short:
        warnings.warn("point_load_response grid: " + "; ".join(dict.fromkeys(short)), GridWarning, stacklevel=2)
    coords = {"frequency": coord("frequency", freq), "distance": coord("distance", r)}
    ds = xr.Dataset(
        {
            "w": (("frequency", "distance"), w, {"units": "m N-1", "long_name": "vertical displacement (down)"}),
            "radial": (("frequency", "distance"), u, {"units": "m N-1", "long_name": "radial displacement"}),
        },
        coords=coords,
    )
    ds.attrs.update(wavenumber_step=min(st[0] for st in steps), max_wavenumber=max(st[1] for st in steps))
    return stamp(ds, ground=ground, depth=depth, source_depth=source_depth)


def _cell_average_inverse_k(half_b: float, half_g: float) -> float:
    """Mean of 1/k over the wavenumber cell [-a, a] x [-b, b] around the origin (integrable singularity)."""
    a, b = half_b, half_g
    d = math.hypot(a, b)
    integral = 4.0 * (a * math.log((b + d) / a) + b * math.log((a + d) / b))
    return integral / (4.0 * a * b)


def _antiderivative_inverse_r(x, y):
    """Psi(X, Y) = X ln(Y + R) + Y ln(X + R), with d2 Psi / dX dY = 1 / R (R = sqrt(X^2 + Y^2))."""

    def xlog(coef, u, v):  # coef * ln(u + sqrt(u^2 + v^2)), stable for u < 0, 0 where coef = 0
        rr = np.hypot(u, v)
        with np.errstate(divide="ignore", invalid="ignore"):
            arg = np.where(u >= 0, u + rr, v * v / (rr - u))
            val = coef * np.log(arg)
        return np.where(coef == 0, 0.0, val)

    return xlog(x, y, x) + xlog(y, x, y)


def _antiderivative_x_over_r2(x, y):
    """Phi(X, Y) = X atan(Y / X) + Y/2 ln(X^2 + Y^2), with d2 Phi / dX dY = X / R^2."""
    with np.errstate(divide="ignore", invalid="ignore"):
        first = np.where(x == 0, 0.0, x * np.arctan(y / np.where(x == 0, 1.0, x)))
        second = np.where(y == 0, 0.0, 0.5 * y * np.log(x * x + y * y))
    return first + second


def _rectangle_static_fields(xs, ys, a, b):
    """Surface integrals over the loaded rectangle, per unit area: (mean 1/r, mean X/r^2, mean Y/r^2).

    The fields of the top material's static compliance A/k (vertical) and
    B beta/k^2, B gamma/k^2 (horizontal) under a unit load spread over the
    rectangle of half-sides a, b; a point load for a = b = 0.
    """
    x = xs[:, None]
    y = ys[None, :]
    if a == 0 and b == 0:
        r2 = x * x + y * y
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_r = np.where(r2 > 0, 1 / np.sqrt(r2), np.inf)
            return inv_r, np.where(r2 > 0, x / r2, 0.0), np.where(r2 > 0, y / r2, 0.0)
    # a line load (a or b = 0) as the limit of a thin rectangle
    a = a if a > 0 else 1e-9 * b
    b = b if b > 0 else 1e-9 * a

    def corners(fun, u, v, du, dv):
        return (fun(u + du, v + dv) - fun(u - du, v + dv) - fun(u + du, v - dv) + fun(u - du, v - dv)) / (4 * du * dv)

    mean_inv_r = corners(_antiderivative_inverse_r, x + 0 * y, y + 0 * x, a, b)
    mean_x = corners(_antiderivative_x_over_r2, x + 0 * y, y + 0 * x, a, b)
    mean_y = corners(lambda u, v: _antiderivative_x_over_r2(v, u), x + 0 * y, y + 0 * x, a, b)
    return mean_inv_r, mean_x, mean_y


def default_grid(ground: Ground, frequency, speed=0.0, *, n=512, extent=None, half_length=0.0, half_width=0.0):
    """Wavenumber steps (dbeta, dgamma) [rad m-1] for :func:`load_response` that resolve a case.

    The largest wavenumber, ``n/2`` steps, covers four times the Rayleigh
    wavenumber of the slowest layer (Doppler-shifted for a moving load), the
    spectrum of the loaded rectangle, and a near field of 1 m; with ``extent``
    (the largest distance wanted [m]) the step also keeps the periodic images
    of the inverse FFT at four times that distance.
    """
    if not isinstance(ground, Ground):
        raise TypeError(f"default_grid: ground must be a Ground; got {type(ground).__name__}")
    f = np.abs(_validate.frequencies("default_grid.frequency", frequency)).max()
    speed = _validate.positive("default_grid", "speed", speed, allow_zero=True)
    n = _validate.count("default_grid", "n", n, minimum=2)
    half_length = _validate.positive("default_grid", "half_length", half_length, allow_zero=True)
    half_width = _validate.positive("default_grid", "half_width", half_width, allow_zero=True)
    if extent is not None:
        extent = _validate.positive("default_grid", "extent", extent)
    c_r = ground.min_rayleigh_speed
    omega = 2 * np.pi * f
    k_r = omega / max(c_r - speed, 0.3 * c_r) if speed < c_r else omega / c_r
    k_max = max(4 * k_r, 2 * np.pi / 1.0, (2 * np.pi / half_length) * 4 if half_length > 0 else 0.0,
                (2 * np.pi / half_width) * 4 if half_width > 0 else 0.0)
    step = k_max / (n / 2)
    if extent is not None:
        step = min(step, 2 * np.pi / (4 * extent))
    return step, step


#: refinement levels of the cells around k = 0 of :func:`load_response` at 0 Hz (each divides the step by 4)
ORIGIN_LEVELS = 5
#: :func:`load_response` warns of a moving point load's ridge (:func:`_ridge_width`) narrower than this, from
#: about 0.9 times the Rayleigh speed up; its field across the track needs wavenumbers to RIDGE_DECAY / (kappa y)
RIDGE_WARNING_WIDTH = 0.5
RIDGE_DECAY = 10.0


def _ridge_width(ground: Ground, speed: float) -> float:
    """The angular half-width [rad] of the narrowest ridge of a constant load's integrand ``F(theta) / k`` near
    k = 0 (theta the direction of (beta, gamma) from the track's axis), from the slowest Rayleigh speed c_R and
    the smallest loss factor eta.

    With omega = -beta c the phase velocity along a direction is ``c cos(theta)``; the Rayleigh pole
    ``c_R (1 + i eta / 2)`` makes ``F`` peak where ``c cos(theta) = c_R``: on the track's axis, half-width
    ``sqrt(eta + 2 (1 - c / c_R))``, for c at or below c_R; at ``theta_p = acos(c_R / c)``, half-width about
    ``eta / (2 theta_p)``, above it. A viscous ground's loss vanishes with omega there: eta is taken as 0.
    """
    eta = ground.min_loss_factor if ground.damping == "hysteretic" else 0.0
    c_r = ground.min_rayleigh_speed
    if speed <= c_r:
        return min(1.0, math.sqrt(eta + 2 * (1 - speed / c_r)))
    theta = math.acos(c_r / speed)
    return min(1.0, eta / (2 * math.sqrt(theta * theta + eta / 4))) if eta > 0 else 0.0


def _origin_levels(ground: Ground, speed: float, n: int) -> dict:
    """How :func:`load_response` refines the cells around k = 0 at 0 Hz: ``cells`` J (the refined square's
    half-side in steps: the ridges of :func:`_ridge_width`, relative width kappa, are resolved by the grid
    from 2 / kappa steps out), ``levels`` and, where J would exceed n / 8, the warning with the n that
    resolves them."""
    kappa = _ridge_width(ground, speed)
    need = 8 if kappa >= 0.25 else 4 * math.ceil((2 / kappa) / 4) if kappa > 0 else math.inf
    cap = max(4 * (n // 32), 4)
    warning = ""
    what = (f"the constant load's ridge at {speed:g} m/s (the Rayleigh speed {ground.min_rayleigh_speed:.6g} m/s, "
            f"loss factor {ground.min_loss_factor:g}{', viscous' if ground.damping == 'viscous' else ''}: "
            f"half-width {kappa:.3g} rad across the track's axis)")
    if not math.isfinite(need):
        warning = (f"{what} has no width: no grid resolves it around k = 0 and the sum there depends on the grid; "
                   "give the ground a (hysteretic) loss factor > 0")
    elif need > cap:
        warning = (f"{what} is narrower than the steps over the {2 * need} steps around k = 0 it needs (at most "
                   f"n / 4 = {2 * cap} are refined): the sum there depends on the grid; give n >= {8 * need}")
    return {"cells": int(min(need, cap)), "levels": ORIGIN_LEVELS, "warning": warning}


def _subtracted_constants(ground: Ground, f: float, beta: np.ndarray, c: float) -> tuple:
    """``(A, B)`` of the static field that :func:`load_response` sums in closed form at frequency f [Hz]."""
    omega_rows = 2 * np.pi * f - beta * c
    if np.all(omega_rows == omega_rows[0]):
        return _top_static_constants(ground, omega_rows[0])
    # a moving load: the limit's modulus factor varies with omega = Omega - beta c; the elastic limit
    # (hysteretic: its mean over both signs) is subtracted, the rest left to the sum
    a_sub, b_sub = _top_static_constants(ground, 0.0)
    if ground.damping == "hysteretic":
        scale = 1.0 / (1.0 + ground.all_layers[0].loss_factor ** 2)
        a_sub, b_sub = a_sub * scale, b_sub * scale
    return a_sub, b_sub


def _remainder(ground: Ground, block: np.ndarray, beta, gamma, db, dg, a_sub, b_sub, surface) -> np.ndarray:
    """The summand of :func:`load_response` (3, nbeta, ngamma) from ``G_iz`` (``block``) on a grid of steps
    (db, dg) whose origin is its node (0, 0), if it has one: there the cell average of A/k stands for a static
    load's infinite value, and on the surface the static field (A, B) is subtracted."""
    block = block.copy()
    ib, ig = np.flatnonzero(beta == 0), np.flatnonzero(gamma == 0)
    cell = _cell_average_inverse_k(db / 2, dg / 2)
    at_origin = ib.size and ig.size
    if at_origin and not np.all(np.isfinite(block[:, ib[0], ig[0]])):
        # static load over a half-space: G_zz ~ A/k at the origin; its cell average replaces inf
        block[:, ib[0], ig[0]] = 0.0
        block[2, ib[0], ig[0]] = _elastic_static_constants(ground.base)[0] * cell
    if surface:
        # the static limit of the top material, A/k and B (beta, gamma)/k^2, is summed in closed form: the
        # truncated sum of a 1/k spectrum would leave an error of order 1/sqrt(k_max r)
        kk = np.hypot(beta[:, None], gamma[None, :])
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_k = np.where(kk > 0, 1 / kk, 0.0)
        origin = block[2, ib[0], ig[0]] if at_origin else 0.0
        block[2] -= a_sub * inv_k
        block[0] -= b_sub * beta[:, None] * inv_k**2
        block[1] -= b_sub * gamma[None, :] * inv_k**2
        if at_origin:
            block[2, ib[0], ig[0]] = origin - a_sub * cell  # the cell average of G - A/k at the origin
    return block


def _origin_correction(ground, c, a, b, source_depth, depth, db, dg, xs, ys, a_sub, b_sub, surface, cells,
                       levels) -> np.ndarray:
    """The change (3, nx, ny) to :func:`load_response`'s sum at 0 Hz when the square of ``cells`` steps around
    k = 0 is summed on steps 4 times finer, and its central square (``cells`` fine steps) again, ``levels``
    times: each level replaces the trapezoidal sum on the square by one on a 4 times finer grid (the nodes of
    the coarser are among its own). The trapezoidal sum near a singularity ``F(theta) / k`` is first order in
    the step, so ``levels`` = 5 divides the error the origin leaves by about 1000."""
    corr = np.zeros((3, xs.size, ys.size), dtype=complex)
    idx = np.arange(-4 * cells, 4 * cells + 1)
    hb, hg = db, dg
    for _ in range(levels):
        fb, fg = hb / 4, hg / 4
        beta, gamma = idx * fb, idx * fg
        g = flexibility(ground, beta, gamma, [0.0], source_depth=source_depth, receiver_depth=depth,
                        speed=c).values[:, 2, 0]
        spectrum = np.sinc(beta * a / np.pi)[:, None] * np.sinc(gamma * b / np.pi)[None, :]
        fine = _remainder(ground, g, beta, gamma, fb, fg, a_sub, b_sub, surface) * spectrum
        coarse = _remainder(ground, g[:, ::4, ::4], beta[::4], gamma[::4], hb, hg, a_sub, b_sub, surface) * \
            spectrum[::4, ::4]
        for vals, (sb, sg), (bb, gg) in ((fine, (fb, fg), (beta, gamma)),
                                         (coarse, (-hb, hg), (beta[::4], gamma[::4]))):
            wb = np.ones(bb.size)
            wb[[0, -1]] = 0.5
            wg = np.ones(gg.size)
            wg[[0, -1]] = 0.5
            ex = np.exp(1j * np.outer(xs, bb)) * wb[None, :]
            ey = np.exp(1j * np.outer(gg, ys)) * wg[:, None]
            for comp in range(3):
                corr[comp] += ex @ vals[comp] @ ey * (sb * sg / (4 * np.pi**2))
        hb, hg = fb, fg
    return corr


def load_response(ground: Ground, frequency, *, speed=0.0, half_length=0.0, half_width=0.0, source_depth=0.0,
                  depth=0.0, n=512, dbeta=None, dgamma=None, pad=4, x=None, offset=None) -> xr.Dataset:
    """Displacement of the ground due to a vertical harmonic load, moving or not ([TGV] ``irail = 0``).

    A unit total force, uniform over the rectangle ``|x| <= a``, ``|y| <= b`` of
    half-sides ``half_length`` a and ``half_width`` b (0 for a point load,
    [TGV] ``xlenth``, ``ylenth``) on the plane ``source_depth``, at
    frequency Omega, moving along x at ``speed`` c. The response in the
    frame moving with the load,

    .. math::

        u_i(x, y) = \\frac{1}{4\\pi^2} \\sum_{m,n} G_{iz}(\\beta_m, \\gamma_n, \\Omega - \\beta_m c)\\,
        \\mathrm{sinc}(\\beta_m a)\\, \\mathrm{sinc}(\\gamma_n b)\\, e^{i(\\beta_m x + \\gamma_n y)}\\,
        \\Delta\\beta\\, \\Delta\\gamma,

    with ``beta_m = m dbeta``, ``m = -n/2 ... n/2`` and half weight at both ends
    (the trapezoidal rule; likewise gamma), the grid of the TGV program
    (``dbeta``, ``dgama``). The integrable singularity
    of a static load at ``k = 0`` over a half-space is replaced by its cell
    average. A constant load (0 Hz, moving or not) over a half-space has the
    integrand ``F(theta) / k`` near k = 0, ``F`` a function of the direction
    that peaks along the track's axis near the Rayleigh speed (half-width
    ``sqrt(eta)`` there, :func:`_ridge_width`): the trapezoidal sum is first
    order in the step there, so the square of at least 8 steps (2 / kappa for
    a ridge of half-width kappa) around k = 0 is summed again on steps 4 times
    finer, and its centre again, :data:`ORIGIN_LEVELS` times
    (:func:`_origin_correction`). Default output points: ``x = m dx``,
    ``dx = 2 pi / (pad n dbeta)`` (the program's zero-padded 2048-point
    transform for n = 512, pad = 4), likewise ``offset``; or give ``x`` and
    ``offset``.

    A grid that cannot resolve the case (poles narrower than the step, surface
    waves or the load's spectrum beyond the largest wavenumber, output beyond
    a quarter of the period ``2 pi / dbeta``, a refined square around k = 0
    wider than n / 8 steps) gives a :class:`GridWarning`. So does a constant
    point load near or above the Rayleigh speed (a ridge narrower than
    :data:`RIDGE_WARNING_WIDTH`): its ridge runs along the axis to every k,
    so that its field on the track's axis (offset 0) is singular and at an
    offset y needs wavenumbers up to ``RIDGE_DECAY / (kappa y)``; a
    ``half_length`` > 0 cuts it.

    Returns
    -------
    xarray.Dataset
        ``u``, ``v``, ``w`` [m N-1], complex, dims (``frequency``, ``x``,
        ``offset``); ``x`` is in the moving frame when ``speed > 0``.
    """
    import warnings

    freq = _validate.frequencies("frequency", frequency)
    c = _validate.positive("load_response", "speed", speed, allow_zero=True)
    a = _validate.positive("load_response", "half_length", half_length, allow_zero=True)
    b = _validate.positive("load_response", "half_width", half_width, allow_zero=True)
    if not isinstance(n, (int, np.integer)) or n < 8 or n % 2:
        raise ValueError(f"n must be an even whole number >= 8; got {n!r}")
    if x is not None:
        x = _validate.array("load_response.x", x)
    if offset is not None:
        offset = _validate.array("load_response.offset", offset)
    auto_b, auto_g = default_grid(ground, freq, c, n=n, half_length=a, half_width=b,
                                  extent=None if x is None and offset is None else
                                  max(np.abs(np.atleast_1d(x if x is not None else 0.0)).max(),
                                      np.abs(np.atleast_1d(offset if offset is not None else 0.0)).max(), 1.0))
    db = auto_b if dbeta is None else _validate.positive("load_response", "dbeta", dbeta)
    dg = auto_g if dgamma is None else _validate.positive("load_response", "dgamma", dgamma)
    m = np.arange(-n // 2, n // 2 + 1)
    beta, gamma = m * db, m * dg
    # the trapezoidal rule: the two end wavenumbers +-n/2 carry half weight (the program's grid,
    # -n/2 + 1 ... n/2, is the same sum with the two ends folded into one; keeping both makes a
    # stationary field exactly even)
    ends = np.ones(m.size)
    ends[[0, -1]] = 0.5
    out_m = m[1:]
    xs = out_m * 2 * np.pi / (pad * n * db) if x is None else np.atleast_1d(np.asarray(x, dtype=float))
    ys = out_m * 2 * np.pi / (pad * n * dg) if offset is None else np.atleast_1d(np.asarray(offset, dtype=float))
    for name, arr in (("x", xs), ("offset", ys)):
        if arr.ndim != 1 or not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be a 1-D sequence of finite distances [m]")
    on_plane = (_validate.number("load_response", "depth", depth)
                == _validate.number("load_response", "source_depth", source_depth))
    if a == 0 and b == 0 and on_plane and np.any(xs == 0) and np.any(ys == 0):
        # the 1/r field of a point load is infinite under it; the truncated sum would give inf (at the surface)
        # or a grid-dependent finite number (below it)
        raise ValueError("load_response: a receiver at x = 0, offset = 0 on the load's plane (depth = source_depth = "
                         f"{float(depth):g} m) lies under the point load (half_length = half_width = 0), where the "
                         "response of a point load is infinite; give x and offset that avoid (0, 0) (the default "
                         "grid includes it), or a half_length or half_width > 0")
    # grid checks
    eta = ground.min_loss_factor
    c_r = ground.min_rayleigh_speed
    c_max = ground.max_shear_wave_speed
    f_max = np.abs(freq).max()
    k_r = 2 * np.pi * f_max / max(c_r - c, 0.3 * c_r) if c < c_r else 2 * np.pi * f_max / c_r
    problems = []
    if f_max > 0 and min(db, dg) > 0 and max(db, dg) > max(eta, 1e-3) * 2 * np.pi * f_max / (2 * c_max):
        problems.append(f"the step {max(db, dg):.3g} rad/m is wider than the surface-wave poles "
                        f"(loss factor {eta:g})")
    if n // 2 * min(db, dg) < 2 * k_r:
        problems.append(f"the largest wavenumber {n // 2 * min(db, dg):.3g} rad/m is below twice the Rayleigh "
                        f"wavenumber {k_r:.3g} rad/m")
    if (a > 0 and n // 2 * db * a < 2 * np.pi) or (b > 0 and n // 2 * dg * b < 2 * np.pi):
        problems.append("the load's spectrum is cut before its second zero")
    if eta == 0 and c >= c_r * (1 - 1e-9) and np.any(freq == 0):
        # a constant load on an elastic ground at or above its slowest Rayleigh speed: the surface waves' poles
        # lie on the real axis (the response at c_R is unbounded, above it the vanishing-damping limit needs
        # their residues), so the grid's sum is not a physical value
        problems.append(f"a constant load at {c:g} m/s, at or above the elastic ground's Rayleigh speed "
                        f"{c_r:.6g} m/s, meets the surface waves' poles on the real axis: the sum depends on the "
                        "grid; give the ground a loss factor > 0")
    if np.abs(xs).max() > 2 * np.pi / db / 4 or np.abs(ys).max() > 2 * np.pi / dg / 4:
        problems.append("output points lie beyond a quarter of the period 2 pi / dbeta (aliasing)")
    surface = float(source_depth) == 0.0 and float(depth) == 0.0
    # a constant load (0 Hz) over a half-space: G ~ F(theta) / k at the origin, with F sharp across the track's
    # axis near the Rayleigh speed; the cells around the origin are refined (_origin_levels)
    refine = None
    if np.any(freq == 0) and not ground.rigid_base:
        refine = _origin_levels(ground, c, n)
        if refine["warning"]:
            problems.append(refine["warning"])
        kappa = _ridge_width(ground, c)
        if c > 0 and a == 0 and kappa < RIDGE_WARNING_WIDTH:
            # near and above the Rayleigh speed the ridge F(theta) / k runs along the track's axis (beta) to
            # every k, narrowing across it like kappa |beta|: across the track at offset y it has decayed by
            # exp(-kappa k |y|), on the axis never (a point load's field is singular there); only a load's length
            # (sinc(beta a), half_length a) cuts it
            y_min = float(np.abs(ys).min())
            k_cut = n // 2 * min(db, dg)
            if y_min == 0:
                problems.append(f"a point load at {c:g} m/s, near or above the Rayleigh speed "
                                f"{ground.min_rayleigh_speed:.6g} m/s (ridge half-width {kappa:.3g}), has a field "
                                "singular on the track's axis (offset 0), where the sum depends on the largest "
                                "wavenumber: give half_length > 0 (the ridge is then cut at 4 / half_length), or "
                                "offsets off the axis")
            elif k_cut * kappa * y_min < RIDGE_DECAY:
                problems.append(f"the ridge of a point load at {c:g} m/s, near or above the Rayleigh speed "
                                f"{ground.min_rayleigh_speed:.6g} m/s, decays at offset {y_min:g} m only beyond "
                                f"{RIDGE_DECAY / (kappa * y_min):.3g} rad/m, and the sum stops at {k_cut:.3g} rad/m: "
                                f"give n * dgamma / 2 and n * dbeta / 2 >= {RIDGE_DECAY / (kappa * y_min):.3g} rad/m "
                                "(a larger n), or half_length > 0")
    if problems:
        warnings.warn("load_response grid: " + "; ".join(problems), GridWarning, stacklevel=2)

    flex = flexibility(ground, beta, gamma, freq, source_depth=source_depth, receiver_depth=depth, speed=c)
    g = flex.values[:, 2]  # (component, frequency, beta, gamma) due to pz
    spectrum = (np.sinc(beta * a / np.pi) * ends)[:, None] * (np.sinc(gamma * b / np.pi) * ends)[None, :]
    ex = np.exp(1j * np.outer(xs, beta))
    ey = np.exp(1j * np.outer(gamma, ys))
    out = np.empty((3, freq.size, xs.size, ys.size), dtype=complex)
    if surface:
        mean_inv_r, mean_x, mean_y = _rectangle_static_fields(xs, ys, a, b)
    for nf, f in enumerate(freq):
        a_sub, b_sub = _subtracted_constants(ground, f, beta, c) if surface else (0.0, 0.0)
        block = _remainder(ground, g[:, nf], beta, gamma, db, dg, a_sub, b_sub, surface)
        closed = np.zeros((3, xs.size, ys.size), dtype=complex)
        if surface:
            closed[2] = a_sub / (2 * np.pi) * mean_inv_r
            closed[0] = 1j * b_sub / (2 * np.pi) * mean_x
            closed[1] = 1j * b_sub / (2 * np.pi) * mean_y
        for comp in range(3):
            out[comp, nf] = ex @ (block[comp] * spectrum) @ ey * (db * dg / (4 * np.pi**2)) + closed[comp]
        if f == 0 and refine is not None:
            out[:, nf] += _origin_correction(ground, c, a, b, source_depth, depth, db, dg, xs, ys, a_sub, b_sub,
                                             surface, refine["cells"], refine["levels"])
    coords = {"frequency": coord("frequency", freq), "x": coord("x", xs), "offset": coord("offset", ys)}
    names = {"u": "displacement along the track", "v": "displacement across the track",
             "w": "vertical displacement (down)"}
    ds = xr.Dataset({key: (("frequency", "x", "offset"), out[i], {"units": "m N-1", "long_name": names[key]})
                     for i, key in enumerate(("u", "v", "w"))}, coords=coords)
    ds.attrs.update(dbeta=db, dgamma=dg, n=int(n))
    return stamp(ds, ground=ground, speed=c, half_length=a, half_width=b, source_depth=float(source_depth),
                 depth=float(depth))


def strip_compliance(*args, **kwargs):
    """The centre-line compliance of the ground under a strip load; see :func:`tgvkit.coupling.strip_compliance`.

    Kept here for existing code: the track-ground coupling lives in :mod:`tgvkit.coupling`.
    """
    from .. import coupling

    return coupling.strip_compliance(*args, **kwargs)
