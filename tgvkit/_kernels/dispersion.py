"""Numba kernels: the Rayleigh-wave secular function of an elastic layered half-space and its roots.

Method: the fast delta matrix of Buchen and Ben-Hador (1996, Geophys. J. Int.
124, 869-887), the reduced (five-term) form of Dunkin's (1965) compound
matrices, which propagates the 2 x 2 minors of the layer matrices from the
surface down so that the growing exponentials of evanescent layers never
cancel. It is written here in real arithmetic throughout:

- in each layer, with ``s^2 = 1 - (c / v)^2`` for its P (v = alpha) and S
  (v = beta) speed, the functions ``cosh(k d s)``, ``s sinh(k d s)`` and
  ``sinh(k d s) / s`` are real for either sign of ``s^2`` (cos, -sigma sin and
  sin / sigma when ``s^2 = -sigma^2 < 0``) and have finite limits at
  ``s^2 = 0``, so a phase velocity equal to a layer's wave speed is an
  ordinary point, not a division by zero;
- the exponential growth ``exp(k d (r + s))`` of an evanescent layer is
  factored out of every term of the update (a positive factor, which leaves
  the sign and the roots unchanged), so nothing overflows at high
  frequency or in thick layers, and the function stays smooth in c.

The secular function is entire in c (no poles), so every sign change on
``c < beta_half_space`` brackets a mode. Inputs are plain arrays: ``alpha``,
``beta``, ``rho`` of the layers and the half-space (last entry), ``d`` the
finite layers' thicknesses.
"""

from __future__ import annotations

import math

import numpy as np

from .._numba import njit, prange


@njit(error_model="numpy")
def _terms(s2, x):
    """(C, s S, S / s, e) of one wave type in a layer, x = k d: C and S scaled by ``e = exp(-x s)`` when
    the wave is evanescent (``s^2 > 0``), e = 1 otherwise."""
    if s2 > 0.0:
        s = math.sqrt(s2)
        em = math.expm1(-2.0 * x * s)
        half_sinh = -0.5 * em
        return 1.0 + 0.5 * em, s * half_sinh, half_sinh / s, math.sqrt(1.0 + em)
    if s2 < 0.0:
        sigma = math.sqrt(-s2)
        arg = x * sigma
        return math.cos(arg), -sigma * math.sin(arg), x * (math.sin(arg) / arg if arg != 0.0 else 1.0), 1.0
    return 1.0, 0.0, x, 1.0


@njit(error_model="numpy")
def secular(c, omega, alpha, beta, rho, d):
    """The scaled Rayleigh secular function at phase velocity c [m s-1] and angular frequency omega."""
    u = 1.0 / c
    k = omega * u
    cb0 = c / beta[0]
    t = 2.0 - cb0 * cb0
    x1, x2, x3, x4, x5 = 2.0 * t, -t * t, 0.0, 0.0, -4.0
    gamma_next = (beta[0] * u) ** 2
    for i in range(d.size):
        gamma = gamma_next
        gamma_next = (beta[i + 1] * u) ** 2
        eps = rho[i + 1] / rho[i]
        eta = 2.0 * (gamma - eps * gamma_next)
        a = eps + eta
        ap = a - 1.0
        b = 1.0 - eta
        bp = -eta
        kd = k * d[i]
        ca, ra_sa, sa_ra, ea = _terms(1.0 - (c / alpha[i]) ** 2, kd)
        cb, sb_sb, sb_s, eb = _terms(1.0 - 1.0 / gamma, kd)
        p1 = cb * x2 + sb_sb * x3
        p2 = cb * x4 + sb_sb * x5
        p3 = sb_s * x2 + cb * x3
        p4 = sb_s * x4 + cb * x5
        q1 = ca * p1 - ra_sa * p2
        q2 = -sa_ra * p3 + ca * p4
        q3 = ca * p3 - ra_sa * p4
        q4 = -sa_ra * p1 + ca * p2
        x1 = x1 * (ea * eb)
        y1 = ap * x1 + a * q1
        y2 = a * x1 + ap * q2
        z1 = b * x1 + bp * q1
        z2 = bp * x1 + b * q2
        x1, x2, x3, x4, x5 = bp * y1 + b * y2, a * y1 + ap * y2, eps * q3, eps * q4, bp * z1 + b * z2
        # keep the five terms near 1 (a positive factor: the sign is unchanged)
        big = max(abs(x1), abs(x2), abs(x3), abs(x4), abs(x5))
        if big > 1e100 or big < 1e-100:
            x1, x2, x3, x4, x5 = x1 / big, x2 / big, x3 / big, x4 / big, x5 / big
    n = d.size
    r = math.sqrt(max(1.0 - (c / alpha[n]) ** 2, 0.0))
    s = math.sqrt(max(1.0 - 1.0 / gamma_next, 0.0))
    return x2 + s * x3 - r * (x4 + s * x5)


@njit(error_model="numpy")
def _brent(lo, hi, flo, fhi, omega, alpha, beta, rho, d, rtol):
    """Brent's root of the secular function on [lo, hi] with a sign change (flo * fhi < 0)."""
    a, b, fa, fb = lo, hi, flo, fhi
    c, fc = a, fa
    e = b - a
    dd = e
    for _ in range(100):
        if fb * fc > 0.0:
            c, fc = a, fa
            e = b - a
            dd = e
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 2e-16 * abs(b) + 0.5 * rtol * abs(b)
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return b
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p = 2.0 * m * s
                q = 1.0 - s
            else:
                q = fa / fc
                r = fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e = dd
                dd = p / q
            else:
                dd = m
                e = m
        else:
            dd = m
            e = m
        a, fa = b, fb
        b = b + dd if abs(dd) > tol else b + (tol if m > 0 else -tol)
        fb = secular(b, omega, alpha, beta, rho, d)
    return b


@njit(error_model="numpy")
def scan_points(omega, c_lo, c_hi, n_base, per_pi, alpha, beta, d):
    """The bracketing points in c on [c_lo, c_hi], ascending.

    ``n_base`` points evenly in slowness, and, if ``per_pi > 0``, for each layer and wave type (speed v) slower
    than ``c_hi``, ``per_pi`` points per pi of its vertical phase ``omega d q``, evenly in ``q = sqrt(1/v^2 -
    1/c^2)`` (``c = 1 / sqrt(1/v^2 - q^2)``): the modes of a layer follow each other about every pi of that
    phase, and crowd just above its wave speed, where q grows like sqrt(c - v) (a soft layer over a
    half-space of nearly its speed, or the near-osculations of a soft layer between stiff ones).
    """
    n_extra = 0
    if per_pi > 0:
        for i in range(d.size):
            for v in (beta[i], alpha[i]):
                if v < c_hi:
                    q_hi = math.sqrt(1.0 / v**2 - 1.0 / c_hi**2)
                    n_extra += int(math.ceil(per_pi * omega * d[i] * q_hi / math.pi))
    out = np.empty(n_base + n_extra)
    s_lo, s_hi = 1.0 / c_lo, 1.0 / c_hi
    for j in range(n_base):
        out[j] = 1.0 / (s_lo + (s_hi - s_lo) * j / (n_base - 1))
    m = n_base
    if per_pi > 0:
        for i in range(d.size):
            for v in (beta[i], alpha[i]):
                if v < c_hi:
                    q_hi = math.sqrt(1.0 / v**2 - 1.0 / c_hi**2)
                    n = int(math.ceil(per_pi * omega * d[i] * q_hi / math.pi))
                    for j in range(n):
                        q = q_hi * (j + 1.0) / (n + 1.0)
                        c = 1.0 / math.sqrt(1.0 / v**2 - q * q)
                        out[m] = max(c_lo, min(c, c_hi))
                        m += 1
        out.sort()
    return out


@njit(error_model="numpy")
def _split_pair(a, b, cb, fb, fc, omega, alpha, beta, rho, d):
    """A point of [a, c] where the secular function has the sign opposite to f(b), for a local minimum of |f|
    at an interior scan point b (f(a), f(b), f(c) of one sign, |f(b)| the least): two close roots in one
    bracket. Golden-section search of sign * f; returns NaN if the minimum keeps its sign (no root)."""
    sgn = 1.0 if fb > 0.0 else -1.0
    lo, hi = a, cb
    x, fx = b, sgn * fb
    g = 0.3819660112501051
    for _ in range(60):
        # probe the larger side of x
        if hi - x > x - lo:
            u = x + g * (hi - x)
        else:
            u = x - g * (x - lo)
        fu = sgn * secular(u, omega, alpha, beta, rho, d)
        if fu < 0.0:
            return u
        if fu < fx:
            if u > x:
                lo = x
            else:
                hi = x
            x, fx = u, fu
        else:
            if u > x:
                hi = u
            else:
                lo = u
        if hi - lo <= 1e-12 * x:
            break
    return np.nan


@njit(error_model="numpy")
def _modes_at(omega, c_lo, c_hi, n_scan, per_pi, alpha, beta, rho, d, rtol, out):
    """The first ``out.size`` roots in c on (c_lo, c_hi) at one frequency, ascending; NaN where none.

    Sign changes between the points of :func:`scan_points` bracket the roots; a local minimum of |f| at a
    scan point without a sign change on either side is searched for two roots closer than one step."""
    out[:] = np.nan
    if n_scan < 2 or c_hi <= c_lo:
        return
    pts = scan_points(omega, c_lo, c_hi, n_scan, per_pi, alpha, beta, d)
    found = 0
    c2, f2 = np.nan, np.nan  # the point before prev
    prev_c = pts[0]
    prev_f = secular(prev_c, omega, alpha, beta, rho, d)
    for j in range(1, pts.size):
        cj = pts[j]
        if cj <= prev_c:
            continue
        fj = secular(cj, omega, alpha, beta, rho, d)
        if fj == 0.0:
            out[found] = cj
            found += 1
        elif prev_f * fj < 0.0:
            out[found] = _brent(prev_c, cj, prev_f, fj, omega, alpha, beta, rho, d, rtol)
            found += 1
        elif f2 * prev_f > 0.0 and prev_f * fj > 0.0 and abs(prev_f) < abs(f2) and abs(prev_f) < abs(fj):
            mid = _split_pair(c2, prev_c, cj, prev_f, fj, omega, alpha, beta, rho, d)
            if not np.isnan(mid):
                fm = secular(mid, omega, alpha, beta, rho, d)
                lo, flo = c2, f2
                hi, fhi = cj, fj
                out[found] = _brent(lo, mid, flo, fm, omega, alpha, beta, rho, d, rtol)
                found += 1
                if found == out.size:
                    return
                out[found] = _brent(mid, hi, fm, fhi, omega, alpha, beta, rho, d, rtol)
                found += 1
        if found == out.size:
            return
        c2, f2 = prev_c, prev_f
        prev_c, prev_f = cj, fj


@njit(error_model="numpy")
def rayleigh_modes(omega, c_lo, c_hi, n_scan, per_pi, alpha, beta, rho, d, rtol, out):
    """Phase velocities of the first ``out.shape[1]`` Rayleigh modes at each omega (serial), on
    ``(c_lo, c_hi[i])`` with ``n_scan[i]`` bracketing points evenly in slowness at ``omega[i]`` and
    ``per_pi`` more per pi of each layer's phase (:func:`scan_points`)."""
    for i in range(omega.size):
        _modes_at(omega[i], c_lo, c_hi[i], n_scan[i], per_pi, alpha, beta, rho, d, rtol, out[i])


@njit(parallel=True, error_model="numpy")
def rayleigh_modes_parallel(omega, c_lo, c_hi, n_scan, per_pi, alpha, beta, rho, d, rtol, out):
    """:func:`rayleigh_modes` with the frequencies shared among threads (for large problems)."""
    for i in prange(omega.size):
        _modes_at(omega[i], c_lo, c_hi[i], n_scan[i], per_pi, alpha, beta, rho, d, rtol, out[i])


@njit(error_model="numpy")
def secular_grid(c, omega, alpha, beta, rho, d, out):
    """:func:`secular` at paired (c[i], omega[i])."""
    for i in range(c.size):
        out[i] = secular(c[i], omega[i], alpha, beta, rho, d)
