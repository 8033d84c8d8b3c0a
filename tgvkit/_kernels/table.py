"""Numba kernels: a speed-independent table of the ground's radial flexibility, and its use.

The vertical-load columns of the flexibility, ``G_rz(k, omega)`` and
``G_zz(k, omega)``, depend on the radial wavenumber ``k`` and the frequency
``omega`` only, not on the speed or the load frequency that produced the
pair. They are tabulated once, as ``k G(k, omega)`` (bounded at large k,
where G ~ 1/k), on a grid uniform in

- ``ln k`` (step ``dlnk``), and
- ``s = asinh(v / v0)`` with ``v = |omega| / k`` the phase velocity (step
  ``ds``): uniform in v near 0, where the ground is quasi-static, and in
  ``ln v`` beyond ``v0``, so that a surface-wave pole (a ridge of relative
  width about ``eta / 2`` at a nearly constant phase velocity) is resolved
  by the same number of points at every frequency.

Negative frequencies follow from the reality of the response (fields
``exp(i (omega t + beta x + gamma y))`` of a real medium):
``G_zz(k, -omega) = conj(G_zz(k, omega))`` and
``G_rz(k, -omega) = -conj(G_rz(k, omega))``. Values come from cubic
(four-point Lagrange) interpolation in both directions.

``omega = 0`` exactly is not in the table: with hysteretic damping the ground
is elastic there and damped at any ``omega != 0``. Callers evaluate such rows
directly.
"""

from __future__ import annotations

import numpy as np

from .._numba import njit, prange
from .ground import N_OUT, make_workspace, point

# Numba's cache keys a kernel by the text of its own file, and the kernels here compile ground.point (and its
# Workspace and its constants, THIN) into themselves: a change there must change this file too (Workspace with
# prop, sprop, thin, zc; THIN = 0.1; the P-SV solve reuses L C^-1, _lower_times_inverse).

#: the tabulated components, in the order of the ground kernel's results: k G_rr, k G_rz, k G_zr, k G_zz, k G_tt
N_TABLE = N_OUT


@njit(parallel=True)
def build(lnk, s, v0, h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, out):
    """``out[q, i, j] = k G_q(k, omega)`` at ``k = exp(lnk[i])``, ``omega = k v0 sinh(s[j])`` (omega > 0)."""
    nl = h.size
    for i in prange(lnk.size):
        ws = make_workspace(nl)
        res = np.zeros(N_OUT, dtype=np.complex128)
        k = np.exp(lnk[i])
        for j in range(s.size):
            # the node v = 0 holds the limit omega -> 0+ (damped), not the elastic omega = 0
            omega = k * v0 * max(np.sinh(s[j]), 1e-9)
            point(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, False, res, ws)
            for q in range(N_OUT):
                out[q, i, j] = k * res[q]


@njit
def _weights(t, n, w):
    """Start index and four Lagrange weights for the fractional grid position t on n nodes."""
    i0, w[0], w[1], w[2], w[3] = _cubic(t, n)
    return i0


@njit
def _cubic(t, n):
    """Start index and the four Lagrange weights (as scalars) for the fractional grid position t on n nodes."""
    i0 = int(np.floor(t)) - 1
    if i0 < 0:
        i0 = 0
    if i0 > n - 4:
        i0 = n - 4
    u = t - i0  # position within the stencil i0 ... i0 + 3
    return (
        i0,
        -(u - 1.0) * (u - 2.0) * (u - 3.0) / 6.0,
        u * (u - 2.0) * (u - 3.0) / 2.0,
        -u * (u - 1.0) * (u - 3.0) / 2.0,
        u * (u - 1.0) * (u - 2.0) / 6.0,
    )


@njit
def lookup(table, q, lnk0, dlnk, ds, v0, k, omega, wk, ws):
    """``G_q(k, omega)`` interpolated from the table (q as in the kernel's results); omega may be negative."""
    nk = table.shape[1]
    ns = table.shape[2]
    ik = _weights((np.log(k) - lnk0) / dlnk, nk, wk)
    v = abs(omega) / k
    js = _weights(np.arcsinh(v / v0) / ds, ns, ws)
    acc = 0j
    for a in range(4):
        row = 0j
        for b in range(4):
            row += ws[b] * table[q, ik + a, js + b]
        acc += wk[a] * row
    if omega < 0.0:
        acc = np.conj(acc)
        if q == 1 or q == 2:  # the radial-vertical couplings change sign with the direction of k
            acc = -acc
    return acc / k


@njit
def lookup_rz_zz(table, lnk0, dlnk, ds, v0, k, omega, wk, wv):
    """``(G_rz, G_zz)`` from the table with one set of interpolation weights (the vertical load's columns)."""
    nk = table.shape[1]
    ns = table.shape[2]
    ik = _weights((np.log(k) - lnk0) / dlnk, nk, wk)
    js = _weights(np.arcsinh(abs(omega) / (k * v0)) / ds, ns, wv)
    rz = 0j
    zz = 0j
    for a in range(4):
        row_rz = 0j
        row_zz = 0j
        for b in range(4):
            row_rz += wv[b] * table[1, ik + a, js + b]
            row_zz += wv[b] * table[3, ik + a, js + b]
        rz += wk[a] * row_rz
        zz += wk[a] * row_zz
    if omega < 0.0:
        rz = -np.conj(rz)  # G_rz changes sign with the direction of k (see lookup)
        zz = np.conj(zz)
    return rz / k, zz / k


@njit
def rocking_weight(g, b):
    """``|Q(gamma)|^2`` of the rocking pressure ``y / b`` on ``|y| <= b``.

    ``Q = -2i (sin x - x cos x) / (b gamma^2)``, ``x = b gamma``.
    """
    x = g * b
    if x < 1e-2:
        q = b * b * x * (1.0 / 3.0 - x * x / 30.0)  # (sin x - x cos x) / gamma^2 by its series
    else:
        q = (np.sin(x) - x * np.cos(x)) / (g * g)
    return 4.0 * q * q / (b * b)


@njit(parallel=True)
def points(k, omega, table, lnk0, dlnk, ds, v0, out):
    """``out[q, i] = G_q(k_i, omega_i)`` from the table, every component q."""
    for i in prange(k.size):
        wk = np.empty(4)
        wv = np.empty(4)
        for q in range(table.shape[0]):
            out[q, i] = lookup(table, q, lnk0, dlnk, ds, v0, k[i], omega[i], wk, wv)


# --------------------------------------------------------------------------- lines: one frequency each
#
# Rows that share one frequency (the Doppler rows of every excitation at one spectral frequency) visit
# G(k, omega) along one line of fixed omega. There a 1-D table in ln k, evaluated by the ground kernel at
# that omega (exact, omega = 0 and omega < 0 included), replaces the 2-D table's interpolation in two
# directions by one. The lines lie end to end in one array: line u holds ``lines[q, start[u] + i] =
# k G_q(k_i, omega_u)`` at ``ln k_i = lnk0[u] + i step``, ``i < nodes[u]``.

#: nodes evaluated per task of the parallel loop (one workspace each)
LINE_CHUNK = 32


@njit(parallel=True)
def build_lines(omega, lnk0, step, start, owner, h, lam, mu, rho, eta, half_space, damping, omega_ref, rcv, out):
    """``out[q, t] = k G_q(k, omega[u])`` at ``k = exp(lnk0[u] + (t - start[u]) step)``, ``u = owner[t]``."""
    nl = h.size
    total = owner.size
    for task in prange((total + LINE_CHUNK - 1) // LINE_CHUNK):
        ws = make_workspace(nl)
        res = np.zeros(N_OUT, dtype=np.complex128)
        for t in range(task * LINE_CHUNK, min((task + 1) * LINE_CHUNK, total)):
            u = owner[t]
            k = np.exp(lnk0[u] + (t - start[u]) * step)
            point(k, omega[u], h, lam, mu, rho, eta, half_space, damping, omega_ref, 0, rcv, False, res, ws)
            for q in range(N_OUT):
                out[q, t] = k * res[q]


@njit
def line_values(lines, start, lnk0, step, nodes, k, comps, nc, res, wk):
    """``res[comps[:nc]]`` = G at k from the line at ``start`` (cubic in ln k; k within its nodes)."""
    i0 = start + _weights((np.log(k) - lnk0) / step, nodes, wk)
    for n in range(nc):
        q = comps[n]
        acc = 0j
        for a in range(4):
            acc += wk[a] * lines[q, i0 + a]
        res[q] = acc / k


@njit
def line_rz_zz(lines, start, lnk0, step, nodes, k2):
    """``(G_rz, G_zz)`` at ``k = sqrt(k2)`` from the line at ``start`` (the vertical load's columns)."""
    i0, w0, w1, w2, w3 = _cubic((0.5 * np.log(k2) - lnk0) / step, nodes)
    p = start + i0
    rz = w0 * lines[1, p] + w1 * lines[1, p + 1] + w2 * lines[1, p + 2] + w3 * lines[1, p + 3]
    zz = w0 * lines[3, p] + w1 * lines[3, p + 1] + w2 * lines[3, p + 2] + w3 * lines[3, p + 3]
    rk = 1.0 / np.sqrt(k2)
    return rz * rk, zz * rk
