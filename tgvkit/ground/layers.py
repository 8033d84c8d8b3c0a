"""The layered ground as the kernels take it: its layers split at the source and receiver planes
(:func:`kernel_arrays`), the checks of wavenumber arguments, the damping helpers (the elastic floor
:func:`damped`, the complex modulus factor of a material) and the warning of a grid too coarse for a
ground response.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from .. import _validate
from .. import constants as C
from ..damping import model_code, modulus_factor
from ..params import Ground

__all__ = ["kernel_arrays", "kernel_args", "wavenumbers", "damped", "layer_modulus_factor", "GridWarning"]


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


def kernel_args(ground, depth=0.0):
    """The ground's positional kernel arguments for loads on the surface and receivers at ``depth`` [m]:
    ``((h, lam, mu, rho, eta, half_space, damping, omega_ref), rcv)`` of :func:`kernel_arrays`."""
    a = kernel_arrays(ground, 0.0, depth)
    return (a["h"], a["lam"], a["mu"], a["rho"], a["eta"], a["half_space"], a["damping"], a["omega_ref"]), a["rcv"]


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


def layer_modulus_factor(ground: Ground, loss_factor: float, omega):
    """The complex modulus factor of the ground's damping model at omega [rad s-1] (scalar or array) for a
    material of loss factor ``loss_factor``."""
    return modulus_factor(loss_factor, omega, model=ground.damping, reference_frequency=ground.reference_frequency)


class GridWarning(UserWarning):
    """A wavenumber grid too coarse or too short for the requested output."""
