"""Numba kernels: the response of a layered ground to a vertical load alone, ``G_rz`` and ``G_zz``.

:func:`tgvkit._kernels.ground.point` without the SH (transverse) problem and the radial load's column: the
same P-SV stiffnesses, the same forward elimination (:func:`tgvkit._kernels.ground._psv_forward`) and the
back-substitution of the vertical load's column only, so the two results are those of ``point`` bit for bit
(tests/test_freefield_hankel.py) at about 13 % less work on a layer over a half-space. For
:func:`tgvkit.freefield.transfer`, which needs no more.
"""

from __future__ import annotations

import numpy as np

from .._numba import njit, prange

# Numba's cache keys a kernel by the text of its own file, and the kernels here compile the ground kernel's
# psv_stiffness, _psv_forward, modulus_factor (and its Workspace, THIN) into themselves: a change there must
# change this file too (Workspace with prop, sprop, thin, zc; THIN = 0.1; the P-SV solve reuses L C^-1,
# _lower_times_inverse).
from .ground import TINY, _psv_forward, make_workspace, modulus_factor, psv_stiffness


@njit
def _psv_stiffnesses(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, ws):
    """The P-SV part of the ground kernel's ``_stiffnesses``: each layer's (and the half-space's) into ``ws.psv``."""
    nl = h.size
    for j in range(nl + half_space):
        f = modulus_factor(eta[j], omega, damping, omega_ref)
        faces = 2 if j < nl else 1
        hj = h[j] if j < nl else 1.0
        ws.thin[j] = psv_stiffness(k, omega, lam[j] * f, mu[j] * f, rho[j], hj, faces, ws.psv[j], ws.work, ws.prop[j])


@njit
def point_vertical(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, ws):
    """``(G_rz, G_zz)`` at one (k, omega): entries 1 and 3 of the ground kernel's ``point``."""
    nl = h.size
    nint = nl + 1 if half_space == 1 else nl
    if k < TINY:
        k = 0.0
    if k == 0.0 and omega == 0.0 and half_space == 1:
        return 0j, complex(np.inf, 0.0)  # (point's _uniform_static_load_on_half_space)
    _psv_stiffnesses(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, ws)
    q = max(k, abs(omega) * np.sqrt(rho[0] / mu[0]))
    unit = q * 1e150 if 0.0 < q < 1e-150 else 1.0
    _psv_forward(nl, nint, src, ws, 1.0, unit)
    psv_blocks = ws.psv
    cinv = ws.cinv
    y = ws.y
    x = ws.x
    tmp = ws.t2
    for i in range(nint - 1, -1, -1):
        for a in range(2):
            r = y[i, a, 1]
            if i < nint - 1:
                for q in range(2):
                    r -= psv_blocks[i][a, 2 + q] * x[i + 1, q, 1]
            tmp[a, 1] = r
        for a in range(2):
            x[i, a, 1] = cinv[i, a, 0] * tmp[0, 1] + cinv[i, a, 1] * tmp[1, 1]
    if rcv >= nint:
        return 0j, 0j
    grz = x[rcv, 0, 1]
    gzz = x[rcv, 1, 1]
    if unit != 1.0:
        grz = grz / unit
        gzz = gzz / unit
    return grz, gzz


@njit(parallel=True)
def vertical_grid(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, out):
    """``out[0] = G_rz``, ``out[1] = G_zz`` on an (omega, k) grid, out (2, nf, nk) (as the ground kernel's
    ``radial_grid``, its entries 1 and 3)."""
    nf = omega.size
    nk = k.size
    nl = h.size
    total = nf * nk
    nchunks = min(total, 256)
    size = (total + nchunks - 1) // nchunks
    for chunk in prange(nchunks):
        ws = make_workspace(nl)
        for idx in range(chunk * size, min(total, (chunk + 1) * size)):
            i = idx // nk
            j = idx - i * nk
            grz, gzz = point_vertical(
                k[j], omega[i], h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, ws
            )
            out[0, i, j] = grz
            out[1, i, j] = gzz
