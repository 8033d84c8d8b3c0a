"""The one Numba decorator of the project: compiled once, cached on disk, GIL released."""

from __future__ import annotations

import numba

__all__ = ["njit", "prange"]

prange = numba.prange


def njit(func=None, *, parallel: bool = False):
    """``numba.njit(cache=True, nogil=True)``; ``parallel=True`` where a loop earns it.

    No ``fastmath``: the wavenumber integrals are sums of complex terms with
    cancellation, which reassociation would spoil.
    """
    decorate = numba.njit(cache=True, nogil=True, parallel=parallel)
    return decorate if func is None else decorate(func)
