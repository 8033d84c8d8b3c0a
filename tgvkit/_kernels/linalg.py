"""Numba kernels: the small dense linear solve that the other kernels share (a layer's stiffness in
:mod:`tgvkit._kernels.ground`, the Newton step of the vehicle and the contacts in
:mod:`tgvkit._kernels.timedomain`), without LAPACK's call and allocation on systems of a few unknowns.

Numba's disk cache keys each kernel on its own file's content: the callers compiled before an edit of this
file keep the old solve in their cached code until their own files change; after editing it, delete the
``*.nbi`` and ``*.nbc`` files of ``tgvkit/_kernels/__pycache__``.
"""

from __future__ import annotations

from .._numba import njit


@njit
def solve(a, b, n, m):
    """Solve ``a x = b`` in place (``b <- x``; ``a`` is overwritten) for the leading n x n block of ``a`` and
    the leading n x m block of ``b``, real or complex, by Gaussian elimination with partial pivoting (the
    first of equal pivots). Returns False for a singular matrix (a zero pivot; ``a`` and ``b`` are then
    partly eliminated), else True.

    Like the elimination, the back substitution multiplies by each pivot's reciprocal (one division per row,
    not one per right-hand side).
    """
    for k in range(n):
        piv = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                piv = i
        if big == 0.0:
            return False
        if piv != k:
            for j in range(n):
                t = a[k, j]
                a[k, j] = a[piv, j]
                a[piv, j] = t
            for j in range(m):
                t = b[k, j]
                b[k, j] = b[piv, j]
                b[piv, j] = t
        inv = 1.0 / a[k, k]
        for i in range(k + 1, n):
            f = a[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= f * a[k, j]
                for j in range(m):
                    b[i, j] -= f * b[k, j]
    for i in range(n - 1, -1, -1):
        inv = 1.0 / a[i, i]
        for j in range(m):
            s = b[i, j]
            for c in range(i + 1, n):
                s -= a[i, c] * b[c, j]
            b[i, j] = s * inv
    return True
