"""Numba kernels of the track: the track's small dynamic-stiffness systems solved row by row for a unit rail
load (:mod:`tgvkit.track.receptances`), without LAPACK's call and allocation per system of a few unknowns
(``numpy.linalg.solve`` on a stack of 3 x 3 systems spends about a microsecond on each, seconds on the
millions of wavenumber rows of a train's rail receptances).

The elimination is :func:`tgvkit._kernels.linalg.solve` (partial pivoting on the modulus, the first of
equal pivots; LAPACK pivots on ``|Re| + |Im|``): the solutions agree with ``numpy.linalg.solve`` to rounding
(``tests/test_track.py``).
"""

from __future__ import annotations

import numpy as np

from .._numba import njit, prange
from .linalg import solve

#: rows below which the solve runs serially (the threads' start costs more than a few thousand 3 x 3 solves)
SERIAL_ROWS = 4096


@njit
def _unit_load_rows(k, extra, m, out, first, last):
    a = np.empty((m, m), dtype=np.complex128)
    b = np.empty((m, 1), dtype=np.complex128)
    singular = 0
    for r in range(first, last):
        for i in range(m):
            for j in range(m):
                a[i, j] = k[i, j, r]
            b[i, 0] = 0.0
        a[m - 1, m - 1] += extra[r]
        b[0, 0] = 1.0
        if solve(a, b, m, 1):
            for i in range(m):
                out[r, i] = b[i, 0]
        else:
            singular += 1
            for i in range(m):
                out[r, i] = np.nan
    return singular


@njit(parallel=True)
def _unit_load_parallel(k, extra, m, out, chunk):
    rows = out.shape[0]
    n_chunks = (rows + chunk - 1) // chunk
    singular = 0
    for c in prange(n_chunks):
        singular += _unit_load_rows(k, extra, m, out, c * chunk, min(rows, (c + 1) * chunk))
    return singular


def unit_load_solve(k, extra, m):
    """The solutions (rows, m) of ``k[:m, :m, r] x = e_0`` with ``extra[r]`` added to ``k[m-1, m-1, r]``, for
    the stiffness matrices ``k`` (n, n, rows) complex (the layout of
    :func:`tgvkit.track.dynamic_stiffness`); numpy.linalg.LinAlgError for a singular one, as
    ``numpy.linalg.solve``."""
    k = np.asarray(k, dtype=np.complex128)
    rows = k.shape[2]
    extra = np.ascontiguousarray(np.broadcast_to(np.asarray(extra, dtype=np.complex128), (rows,)))
    out = np.empty((rows, m), dtype=np.complex128)
    if rows <= SERIAL_ROWS:
        singular = _unit_load_rows(k, extra, m, out, 0, rows)
    else:
        singular = _unit_load_parallel(k, extra, m, out, SERIAL_ROWS)
    if singular:
        raise np.linalg.LinAlgError("Singular matrix")
    return out


#: wavenumber rows summed apart before their sum joins the total in :func:`pair_sums` (a two-level sum: its
#: rounding grows with the square root of the rows per block and of the blocks, not of all the rows)
PAIR_BLOCK = 256


@njit
def _pair_rows(beta, vw, steps, step_of, pk, pl, first, last, total):
    n = step_of.size + 1
    s_n = steps.size
    j_n = pk.size
    sr = np.empty(s_n)
    si = np.empty(s_n)
    er = np.empty(n)
    ei = np.empty(n)
    block = np.zeros((j_n, 4))
    count = 0
    for r in range(first, last):
        b = beta[r]
        for s in range(s_n):
            sr[s] = np.cos(b * steps[s])
            si[s] = np.sin(b * steps[s])
        er[0] = 1.0
        ei[0] = 0.0
        for k in range(1, n):
            s = step_of[k - 1]
            er[k] = er[k - 1] * sr[s] - ei[k - 1] * si[s]
            ei[k] = er[k - 1] * si[s] + ei[k - 1] * sr[s]
        vr = vw[r].real
        vi = vw[r].imag
        for j in range(j_n):
            a = pk[j]
            c = pl[j]
            # exp(i beta (r_a - r_c)) = E_a conj(E_c)
            pr = er[a] * er[c] + ei[a] * ei[c]
            pi = ei[a] * er[c] - er[a] * ei[c]
            block[j, 0] += vr * pr
            block[j, 1] += vi * pr
            block[j, 2] += vr * pi
            block[j, 3] += vi * pi
        count += 1
        if count == PAIR_BLOCK or r == last - 1:
            for j in range(j_n):
                for q in range(4):
                    total[j, q] += block[j, q]
                    block[j, q] = 0.0
            count = 0


@njit(parallel=True)
def _pair_sums_parallel(beta, vw, starts, steps, step_of, pk, pl, out):
    for f in prange(starts.size - 1):
        total = np.zeros((pk.size, 4))
        _pair_rows(beta, vw, steps, step_of, pk, pl, starts[f], starts[f + 1], total)
        for j in range(pk.size):
            out[f, j, 0] = (total[j, 0] - total[j, 3]) + 1j * (total[j, 1] + total[j, 2])
            out[f, j, 1] = (total[j, 0] + total[j, 3]) + 1j * (total[j, 1] - total[j, 2])


def pair_sums(beta, vw, starts, steps, step_of, pk, pl):
    """``sum_r vw_r exp(+-i beta_r x_j)`` over the rows ``starts[f]:starts[f+1]`` of each block f, for the
    separations ``x_j = r[pk_j] - r[pl_j]`` of sorted positions ``r`` (``r_0 = 0``, ``r_k - r_{k-1} =
    steps[step_of[k-1]]``): complex (blocks, separations, 2), ``[..., 0]`` at ``+x_j`` and ``[..., 1]`` at
    ``-x_j``. The phases of the positions come from those of the distinct ``steps`` (a sine and a cosine
    each per row) by complex products, those of the separations as ``E_k conj(E_l)``; the blocks (a
    train's load frequencies) share the threads."""
    starts = np.ascontiguousarray(starts, dtype=np.int64)
    out = np.empty((starts.size - 1, len(pk), 2), dtype=np.complex128)
    _pair_sums_parallel(
        np.ascontiguousarray(beta, dtype=np.float64),
        np.ascontiguousarray(vw, dtype=np.complex128),
        starts,
        np.ascontiguousarray(steps, dtype=np.float64),
        np.ascontiguousarray(step_of, dtype=np.int64),
        np.ascontiguousarray(pk, dtype=np.int64),
        np.ascontiguousarray(pl, dtype=np.int64),
        out,
    )
    return out
