"""Numba kernels: the Filon weights of the free field's Hankel transforms (:mod:`tgvkit.freefield`).

For wavenumber nodes ``k[0] < k[1] < ...`` and distances ``r``, the weights
``W0``, ``W1`` with ``int h(k) J_0(k r) dk = sum_i h(k_i) W0[i]`` and
``int h(k) J_1(k r) / k dk = sum_i h(k_i) W1[i]`` for an ``h`` linear between
the nodes. They need, at every ``x = k r``, ``J_0(x)``, ``J_1(x)`` and the
panel integrals ``int J_0`` between consecutive nodes (the differences of
``Ji_0(x) = int_0^x J_0``). Along one distance the nodes are close in ``x``
(geometric steps of ``eta / 64`` through the surface-wave poles), so each node
is reached from the one before by a Taylor step of Bessel's equation
``x y'' + y' + x y = 0`` (its coefficients by recurrence), which gives
``J_0``, ``J_1`` and the panel integral together in a few terms, instead of
three special functions evaluated afresh (``Ji_0`` by a series of up to 60
terms below x = 20). Near 0 (``x <= SERIES_MAX``) the power series of the three
are used, and across wide panels far out (``x >= ASYMPTOTIC_MIN`` and a step
over ``STEP_MAX``) their Hankel asymptotic expansions.
"""

from __future__ import annotations

import math

import numpy as np

from .._numba import njit, prange

#: at or below this x the power series at 0 (terms below 1 in size: no cancellation)
SERIES_MAX = 2.0
#: the longest Taylor step in x (about 19 terms to 1e-17), and at most this fraction of x (the recurrence also
#: carries Bessel's Y_0, whose Taylor series about x converges within x only)
STEP_MAX = 1.0
STEP_FRACTION = 0.25
#: at or above this x, a panel wider than STEP_MAX takes J_0, J_1 and Ji_0 at its ends from their asymptotic
#: expansions (the smallest term of Ji_0's, about x! / x^x, is below 1e-25 here)
ASYMPTOTIC_MIN = 60.0
#: terms of a series below this (relative to the functions' size) end it
_TINY = 1e-18
_INV_SQRT_PI_HALF = math.sqrt(2.0 / math.pi)
#: the Taylor step's most terms and its recurrence's factors: 1 / ((n + 1) (n + 2)), (n + 1)^2, 1 / (n + 3)
_TERMS = 80
_RECIPROCAL = 1.0 / ((np.arange(_TERMS) + 1.0) * (np.arange(_TERMS) + 2.0))
_SQUARES = (np.arange(_TERMS) + 1.0) ** 2
_INTEGRAL = 1.0 / (np.arange(_TERMS) + 3.0)


@njit
def series(x):
    """``(J_0(x), J_1(x), Ji_0(x))`` by their power series at 0 (for ``0 <= x <= SERIES_MAX``)."""
    q = -0.25 * x * x
    term = 1.0  # (-x^2 / 4)^m / (m!)^2
    j0 = 1.0
    j1 = 0.5  # J_1 / x
    i0 = 1.0  # Ji_0 / x
    for m in range(1, 40):
        term *= q / (m * m)
        j0 += term
        j1 += 0.5 * term / (m + 1)
        i0 += term / (2 * m + 1)
        if abs(term) < _TINY:
            break
    return j0, j1 * x, i0 * x


@njit
def asymptotic(x):
    """``(J_0(x), J_1(x), Ji_0(x))`` by their Hankel asymptotic expansions (for ``x >= ASYMPTOTIC_MIN``).

    ``H_nu(x) = sqrt(2 / (pi x)) exp(i chi) sum_k i^k a_k(nu) / x^k`` with ``a_k = prod_{l <= k} (4 nu^2 -
    (2l - 1)^2) / (k! 8^k)``, ``chi = x - (2 nu + 1) pi / 4``; ``int_x^inf H_0 = sqrt(2 / (pi x)) exp(i chi_0)
    sum_k b_k / x^k`` with ``b_0 = i``, ``b_k = i^(k + 1) a_k(0) - i (k - 1/2) b_(k-1)`` (from ``F' = -H_0``).
    """
    inv = 1.0 / x
    amp = _INV_SQRT_PI_HALF * math.sqrt(inv)
    c, s = math.cos(x - 0.25 * math.pi), math.sin(x - 0.25 * math.pi)
    e0 = complex(c, s)  # exp(i (x - pi / 4)); exp(i (x - 3 pi / 4)) = -i e0
    a0 = 1.0  # a_k(0) / x^k
    a1 = 1.0  # a_k(1) / x^k
    ik = 1.0 + 0j  # i^k
    s0 = 1.0 + 0j
    s1 = 1.0 + 0j
    b = 1j  # b_k / x^k
    sb = 1j
    for k in range(1, 60):
        odd = (2 * k - 1) * (2 * k - 1)
        a0 *= -odd / (k * 8.0) * inv
        a1 *= (4.0 - odd) / (k * 8.0) * inv
        ik *= 1j
        b = ik * 1j * a0 - 1j * (k - 0.5) * inv * b
        s0 += ik * a0
        s1 += ik * a1
        sb += b
        if abs(a0) + abs(a1) + abs(b) < 1e-17:
            break
    j0 = amp * (e0 * s0).real
    j1 = amp * (-1j * e0 * s1).real
    ji0 = 1.0 - amp * (e0 * sb).real
    return j0, j1, ji0


@njit(error_model="numpy")
def taylor_step(x, j0, j1, d):
    """``(J_0(x + d), J_1(x + d), int_x^(x + d) J_0)`` from ``J_0(x)``, ``J_1(x)`` (``0 < d <= x / 4``).

    ``y(x + t) = sum_n c_n t^n`` with ``c_0 = J_0(x)``, ``c_1 = -J_1(x)`` and, from Bessel's equation,
    ``c_(n+2) = -((n + 1)^2 c_(n+1) + x c_n + c_(n-1)) / (x (n + 1) (n + 2))``; in terms ``e_n = c_n d^n``.
    """
    p = d / x
    q = d * d
    small = _TINY * (abs(j0) + abs(j1))
    em = 0.0  # e_(n-1)
    e0 = j0  # e_n
    e1 = -j1 * d  # e_(n+1)
    y = e0 + e1
    dy = e1  # sum n e_n
    integral = e0 + 0.5 * e1  # sum e_n / (n + 1)
    for n in range(_TERMS):
        e2 = -_RECIPROCAL[n] * (_SQUARES[n] * p * e1 + q * (e0 + p * em))
        y += e2
        dy += (n + 2) * e2
        integral += e2 * _INTEGRAL[n]
        if abs(e2) + abs(e1) < small:
            break
        em, e0, e1 = e0, e1, e2
    return y, -dy / d, integral * d


@njit
def panel(xa, xb, j0a, j1a, ji0a):
    """``(J_0(xb), J_1(xb), Ji_0(xb), int_xa^xb J_0)`` from the values at ``xa`` (``Ji_0(xa)`` NaN if
    unknown; the returned ``Ji_0(xb)`` is NaN where it was not computed)."""
    d = xb - xa
    if xb <= SERIES_MAX:
        j0, j1, ji0 = series(xb)
        if math.isnan(ji0a):
            ji0a = series(xa)[2]
        return j0, j1, ji0, ji0 - ji0a
    if xa >= ASYMPTOTIC_MIN and d > STEP_MAX:
        j0, j1, ji0 = asymptotic(xb)
        if math.isnan(ji0a):
            ji0a = asymptotic(xa)[2]
        return j0, j1, ji0, ji0 - ji0a
    integral = 0.0
    x = xa
    if x < SERIES_MAX:
        j0a, j1a, ji0 = series(SERIES_MAX)
        integral = ji0 - (series(xa)[2] if math.isnan(ji0a) else ji0a)
        x = SERIES_MAX
    while x < xb:
        step = min(xb - x, STEP_MAX, STEP_FRACTION * x)
        if xb - x - step < 1e-3 * step:
            step = xb - x
        j0a, j1a, part = taylor_step(x, j0a, j1a, step)
        integral += part
        x = xb if step == xb - x else x + step
    return j0a, j1a, math.nan, integral


@njit(parallel=True)
def filon_weights(k, r, w0, w1):
    """The Filon weights into ``w0``, ``w1`` (nr, nk), zeroed here: row j for the distance ``r[j]`` > 0.

    ``int h(k) J_0(k r) dk = sum_i h(k_i) w0[j, i]`` and ``int h(k) J_1(k r) / k dk = sum_i h(k_i) w1[j, i]``
    for h linear between the nodes ``k`` (increasing, from ``k[0] > 0``; the last node's panel ends the
    integral), as ``tgvkit.freefield``'s rule: the antiderivatives in k of ``J_0(kr)``: ``Ji_0(kr) / r``, of
    ``k J_0(kr)``: ``k J_1(kr) / r``, of ``J_1(kr) / k``: ``Ji_0(kr) - J_1(kr)``, of ``J_1(kr)``: ``-J_0(kr) / r``.
    """
    nk = k.size
    for j in prange(r.size):
        rj = r[j]
        inv_r = 1.0 / rj
        row0 = w0[j]
        row1 = w1[j]
        for i in range(nk):
            row0[i] = 0.0
            row1[i] = 0.0
        xa = k[0] * rj
        if xa <= SERIES_MAX:
            j0a, j1a, ji0a = series(xa)
        elif xa >= ASYMPTOTIC_MIN:
            j0a, j1a, ji0a = asymptotic(xa)
        else:
            j0a, j1a, ji0a, _ = panel(0.0, xa, 1.0, 0.0, 0.0)
        for i in range(nk - 1):
            ka = k[i]
            kb = k[i + 1]
            xb = kb * rj
            j0b, j1b, ji0b, integral = panel(xa, xb, j0a, j1a, ji0a)
            dk = kb - ka
            m0 = integral * inv_r
            m1 = (kb * j1b - ka * j1a) * inv_r
            n0 = integral - (j1b - j1a)
            n1 = -(j0b - j0a) * inv_r
            row0[i] += (kb * m0 - m1) / dk
            row0[i + 1] += (m1 - ka * m0) / dk
            row1[i] += (kb * n0 - n1) / dk
            row1[i + 1] += (n1 - ka * n0) / dk
            xa, j0a, j1a, ji0a = xb, j0b, j1b, ji0b


def weights(k: np.ndarray, r: np.ndarray):
    """``(W0, W1)``, each (nk, nr) (transposed views of (nr, nk) arrays) for :func:`filon_weights`."""
    w0 = np.empty((r.size, k.size))
    w1 = np.empty((r.size, k.size))
    filon_weights(np.ascontiguousarray(k, dtype=float), np.ascontiguousarray(r, dtype=float), w0, w1)
    return w0.T, w1.T
