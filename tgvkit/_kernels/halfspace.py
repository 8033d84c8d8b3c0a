"""Numba kernels: the surface compliances of a homogeneous half-space under a surface load, in closed form.

For a half-space alone (no layers) with the source and the receiver on its
surface, the 2x2 P-SV stiffness of :mod:`tgvkit._kernels.ground` inverts in
closed form. With ``a = k^2``, ``p = k_P^2 = omega^2 rho / (lam + 2 mu)``,
``s = k_S^2 = omega^2 rho / mu`` (complex moduli), ``nu_P = sqrt(a - p)``,
``nu_S = sqrt(a - s)`` (the ground kernel's branches, :func:`vertical`),
``B = 2a - s`` and the Rayleigh function ``F = B^2 - 4 a nu_P nu_S``:

    G_zz = -nu_P s / (mu F),   G_rz = i k (2 nu_P nu_S - B) / (mu F),

the ground kernel's ``G[3] = w / p_z`` and ``G[1] = u_r / p_z``. Where ``s``
is small against ``a`` (the quasi-static wavenumbers, where the ground kernel
interpolates between its static and two dynamic evaluations) both ``F`` and
``2 nu_P nu_S - B`` lose their leading terms; they are then taken from
``F (B^2 + 4 a nu_P nu_S) = 16 a^3 (p - s) + 8 a^2 s (3 s - 2 p) - 8 a s^3 + s^4`` and
``(2 nu_P nu_S - B)(2 nu_P nu_S + B) = -(4 p nu_S^2 + s^2)``, which have none to lose. The
static point (``omega = 0``), ``k = 0`` and any k or omega below 1e-100 are left to the ground kernel's
:func:`point`.
"""

from __future__ import annotations

import numpy as np

from .._numba import njit, prange

# Numba's cache keys a kernel by the text of its own file, and the kernels here compile ground.point,
# modulus_factor and vertical (and its Workspace) into themselves: a change there must change this file too
# (Workspace with prop, sprop, thin, zc; THIN = 0.1; vertical's branch for omega < 0).
from .ground import make_workspace, modulus_factor, point, vertical

#: a k or an omega below this goes to the ground kernel (whose scaled solution keeps k^2 and omega^2 in range)
_SMALLEST = 1e-100
#: below this |k_S|^2 / k^2 the cancellation-free forms of F and 2 nu_P nu_S - B
QUASI_STATIC = 0.25


@njit(error_model="numpy")
def surface_vertical(k, omega, lam, mu, rho, eta, damping, omega_ref):
    """``(G_rz, G_zz)`` [m3 N-1] on the surface of the half-space (``k > 0``, ``omega != 0``)."""
    f = modulus_factor(eta, omega, damping, omega_ref)
    lam_c = lam * f
    mu_c = mu * f
    w2 = omega * omega
    a = k * k
    p = w2 * rho / (lam_c + 2.0 * mu_c)
    s = w2 * rho / mu_c
    nup = vertical(k, omega, rho / (lam_c + 2.0 * mu_c))
    nus = vertical(k, omega, rho / mu_c)
    b = 2.0 * a - s
    prod = nup * nus
    if abs(s) < QUASI_STATIC * a:
        rayleigh = (16.0 * a * a * a * (p - s) + 8.0 * a * a * s * (3.0 * s - 2.0 * p) - 8.0 * a * s * s * s + s**4) / (
            b * b + 4.0 * a * prod
        )
        shear = -(4.0 * p * nus * nus + s * s) / (2.0 * prod + b)
    else:
        rayleigh = b * b - 4.0 * a * prod
        shear = 2.0 * prod - b
    denominator = mu_c * rayleigh
    return 1j * k * shear / denominator, -nup * s / denominator


@njit(parallel=True)
def surface_vertical_grid(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, out):
    """``out[0] = G_rz``, ``out[1] = G_zz`` on an (omega, k) grid (out (2, nf, nk)) of a half-space alone
    (``h`` empty, ``half_space`` 1) with the source and the receiver on its surface; ``omega`` or ``k``
    below 1e-100 (0 among them) from the ground kernel's :func:`point`."""
    nf = omega.size
    nk = k.size
    total = nf * nk
    nchunks = min(total, 256)
    size = (total + nchunks - 1) // nchunks
    for chunk in prange(nchunks):
        ws = make_workspace(0)
        res = np.zeros(10, dtype=np.complex128)
        for idx in range(chunk * size, min(total, (chunk + 1) * size)):
            i = idx // nk
            j = idx - i * nk
            if abs(omega[i]) < _SMALLEST or k[j] < _SMALLEST:
                point(k[j], omega[i], h, lam, mu, rho, eta, half_space, damping, omega_ref, 0, 0, False, res, ws)
                out[0, i, j] = res[1]
                out[1, i, j] = res[3]
            else:
                grz, gzz = surface_vertical(k[j], omega[i], lam[0], mu[0], rho[0], eta[0], damping, omega_ref)
                out[0, i, j] = grz
                out[1, i, j] = gzz
