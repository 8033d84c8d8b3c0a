"""The one Numba decorator of the project: compiled once, cached on disk, GIL released."""

from __future__ import annotations

import numba

__all__ = ["njit", "prange"]

prange = numba.prange


def njit(func=None, *, parallel: bool = False, error_model: str = "python"):
    """``numba.njit(cache=True, nogil=True)``; ``parallel=True`` where a loop earns it.

    No ``fastmath``: the wavenumber integrals are sums of complex terms with
    cancellation, which reassociation would spoil. ``error_model="numpy"``
    (a division by zero gives inf or NaN instead of raising) for scalar
    kernels whose every division is guarded or harmless: it drops the
    zero-division check from each division, several times faster in the
    dispersion kernels' inner loops.
    """
    decorate = numba.njit(cache=True, nogil=True, parallel=parallel, error_model=error_model)
    return decorate if func is None else decorate(func)
