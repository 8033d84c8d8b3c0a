"""Numba kernels: the wavenumber-frequency flexibility of a layered viscoelastic ground.

Method: the stiffness matrices of Kausel and Roesset (1981), built numerically
from the plane-wave solutions of each layer with every exponential normalised
at the face it decays from (no growing exponentials), assembled into the
block-tridiagonal stiffness of the stack and solved by block elimination. A
layer thin against the wavelengths (``max(k, |nu_P|, |nu_S|) h < THIN``) takes
its stiffness from its propagator ``expm(A h)`` (a Taylor series, no basis to
degenerate as k h, omega h / c -> 0), and the stack above each interface is
condensed through it (``z' = (T21 + T22 z)(T11 + T12 z)^-1``) rather than by
subtracting stiffnesses of order M / h. The
P-SV (radial, vertical) and SH (transverse) problems are solved in the
direction of the horizontal wavenumber vector; rotation to x, y is done by the
drivers.

Conventions (docs/model.md, Conventions): fields ``exp(i (omega t + beta x + gamma y))``,
depth z positive downward, vertical displacement and load positive downward.

Inputs are plain arrays (layers after splitting at the source and receiver
depths):

- ``h[nl]``: thicknesses of the finite layers [m];
- ``lam[nl + 1]``, ``mu[nl + 1]``, ``rho[nl + 1]``, ``eta[nl + 1]``: elastic Lame
  constants [Pa], density [kg m-3] and loss factor of each layer, the last
  entry the half-space (ignored with a rigid base);
- ``half_space``: 1 for a half-space base, 0 for a rigid base;
- ``damping``: 0 hysteretic ``(1 + i eta sign(omega))``, 1 viscous
  ``(1 + i eta omega / omega_ref)``;
- ``src``, ``rcv``: interface indices (0 = surface) of the source and receiver planes.

Outputs per (k, omega): ``G[0] = u_r/p_r``, ``G[1] = u_r/p_z``, ``G[2] = w/p_r``,
``G[3] = w/p_z``, ``G[4] = u_t/p_t`` [m3 N-1], and with stresses the traction
on the receiver plane (just below it) ``G[5] = tau_rz/p_r``, ``G[6] = tau_rz/p_z``,
``G[7] = sigma_zz/p_r``, ``G[8] = sigma_zz/p_z``, ``G[9] = tau_tz/p_t`` (stress per unit
traction, dimensionless; tension positive).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from .._numba import njit, prange
from .linalg import solve

Workspace = namedtuple("Workspace", "psv sh work cinv y x c2 t2 xs cs ys prop sprop thin zc")

#: Below this (omega / (k cS))^2 a layer's stiffness is interpolated between its exact static
#: value and two dynamic evaluations (quadratic in omega^2): the P and S plane waves
#: become parallel as omega -> 0, and the wave basis loses about 1/eps^2 of its digits.
SMALL = 1e-4

#: Below this ``x = max(k, |nu_P|, |nu_S|) h`` a layer's P-SV stiffness comes from its propagator
#: ``expm(A h)`` (Taylor series, entire in k, omega and h) instead of the wave basis: as x -> 0 the
#: down- and up-going (or static Papkovich-Neuber) columns of the basis become parallel and it loses
#: about 1 / x^2 of its digits (a 1e-15 m layer: a zero pivot), while the series loses about exp(2 x) eps
#: and costs more terms as x grows. Measured against 60-digit mpmath stiffnesses (tests/test_ground.py::
#: test_layer_stiffness_is_accurate_at_small_k_h), static, largest entry: the basis 1.9e-7 at x = 1e-9,
#: 2.7e-10 at 1e-6, 1.3e-13 at 1e-3, 5.3e-15 at 1e-2, 3.1e-15 at 0.1, 4e-16 at 1 (dynamic: <= 6e-15 from 0.1);
#: the series <= 6e-16 from 1e-9 to 1. At 0.1 both are within 3e-15, and the series needs ~12 terms there
#: (~25 at 1: the thin-layer path made the strip integrals of the benchmark ground 25 % slower at 1).
THIN = 0.1

#: Below this |nu h| a wave type (P or S) of a layer uses the entire pair cosh(nu z), sinh(nu z) / nu
#: instead of exp(-nu z), exp(nu (z - h)): the two exponentials coincide at nu = 0 (an elastic layer at
#: |omega| = k c exactly), where the pair is still independent.
NU_SMALL = 0.5

#: the smallest normal double: a wavenumber below it is taken as 0 (see :func:`point`)
TINY = 2.2250738585072014e-308

N_OUT = 5
N_OUT_STRESS = 10


@njit
def modulus_factor(eta, omega, damping, omega_ref):
    """Complex modulus factor of the damping model (hysteretic uses sign(omega))."""
    if damping == 0:
        return 1.0 + 1j * eta * np.sign(omega)
    return 1.0 + 1j * eta * omega / omega_ref


@njit
def vertical_wavenumber(k2_minus, omega):
    """sqrt(k^2 - k_wave^2) with Re >= 0 (decay downward) and, undamped, radiation for either sign of omega."""
    nu = np.sqrt(k2_minus + 0j)
    if omega < 0.0 and abs(nu.real) <= 1e-13 * abs(nu):
        nu = -nu
    return nu


@njit
def vertical(k, omega, s2):
    """:func:`vertical_wavenumber` of ``k^2 - omega^2 s2`` (``s2 = rho / modulus``), scaled so that the squares
    neither underflow (k = 1e-200 at omega = 0) nor overflow."""
    m = max(abs(k), abs(omega) * np.sqrt(abs(s2)))
    if m == 0.0:
        return 0j
    kk = k / m
    ww = omega / m
    return m * vertical_wavenumber(kk * kk - ww * ww * s2, omega)


@njit
def _column(dmat, smat, col, au, bu, aw, bw, s, zref, h, k, lam, mu, faces):
    """Values of one P-SV basis solution ``((au + bu z~), (aw + bw z~)) exp(s z~)``, ``z~ = z - zref``.

    Rows of ``dmat``: u, w at the top face (and the bottom face if ``faces == 2``);
    rows of ``smat``: the external force per area on the layer there (-tau, -sigma
    on top, +tau, +sigma at the bottom).
    """
    for face in range(faces):
        z = 0.0 if face == 0 else h
        sign = -1.0 if face == 0 else 1.0
        zt = z - zref
        amp = 1.0 + 0j if zt == 0.0 else np.exp(s * zt)
        u = (au + bu * zt) * amp
        w = (aw + bw * zt) * amp
        du = (bu + s * (au + bu * zt)) * amp
        dw = (bw + s * (aw + bw * zt)) * amp
        tau = mu * (du + 1j * k * w)
        sig = lam * (1j * k * u + dw) + 2.0 * mu * dw
        dmat[2 * face, col] = u
        dmat[2 * face + 1, col] = w
        smat[2 * face, col] = sign * tau
        smat[2 * face + 1, col] = sign * sig


@njit
def _fill(dmat, smat, col, face, u, du, w, dw, k, lam, mu):
    """One basis solution at one face: u, w into ``dmat``, the external force on the layer into ``smat``."""
    sign = -1.0 if face == 0 else 1.0
    dmat[2 * face, col] = u
    dmat[2 * face + 1, col] = w
    smat[2 * face, col] = sign * mu * (du + 1j * k * w)
    smat[2 * face + 1, col] = sign * (lam * (1j * k * u + dw) + 2.0 * mu * dw)


@njit
def _sinhc(x):
    """sinh(x) / x for complex x (its series near 0, exactly 1 at 0)."""
    if abs(x) < 1e-3:
        x2 = x * x
        return 1.0 + x2 / 6.0 * (1.0 + x2 / 20.0 * (1.0 + x2 / 42.0))
    return np.sinh(x) / x


@njit
def _entire_pair(dmat, smat, col, nu, kind, h, k, lam, mu):
    """Columns ``col``, ``col + 1`` of a layer: the P (kind 0: u = i k f, w = f') or S (kind 1: u = -f',
    w = i k f) solutions of the potentials f = cosh(nu z) and sinh(nu z) / nu, independent at nu = 0."""
    nu2 = nu * nu
    for face in range(2):
        z = 0.0 if face == 0 else h
        ch = np.cosh(nu * z)
        sz = z * _sinhc(nu * z)
        for q in range(2):
            if q == 0:
                f, f1, f2 = ch, nu2 * sz, nu2 * ch
            else:
                f, f1, f2 = sz, ch, nu2 * sz
            if kind == 0:
                _fill(dmat, smat, col + q, face, 1j * k * f, 1j * k * f1, f1, f2, k, lam, mu)
            else:
                _fill(dmat, smat, col + q, face, -f1, -f2, 1j * k * f, 1j * k * f1, k, lam, mu)


@njit
def _psv_exact(k, omega, lam, mu, rho, h, out, dmat, smat, at, faces):
    """P-SV stiffness of a layer (faces = 2, 4x4) or a half-space (faces = 1, 2x2), dynamic or static."""
    n = 2 * faces
    if omega == 0.0:
        if k == 0.0:
            # uniform static traction: 1-D columns in shear and compression (a half-space has no stiffness)
            for i in range(n):
                for j in range(n):
                    out[i, j] = 0.0
            if faces == 2:
                m = lam + 2.0 * mu
                out[0, 0] = mu / h
                out[2, 2] = mu / h
                out[0, 2] = -mu / h
                out[2, 0] = -mu / h
                out[1, 1] = m / h
                out[3, 3] = m / h
                out[1, 3] = -m / h
                out[3, 1] = -m / h
            return
        # static solutions (Papkovich-Neuber): exp(-+k z) / k (a pure gradient, scaled so that its tractions,
        # O(k^2) unscaled, do not underflow at tiny k) and z exp(-+k z)
        kappa = 3.0 - 4.0 * lam / (2.0 * (lam + mu))
        _column(dmat, smat, 0, 1j + 0j, 0.0, -1.0 + 0j, 0.0, -k + 0j, 0.0, h, k, lam, mu, faces)
        _column(dmat, smat, 1, 0.0, 1j * k, -kappa, -k, -k + 0j, 0.0, h, k, lam, mu, faces)
        if faces == 2:
            _column(dmat, smat, 2, 1j + 0j, 0.0, 1.0 + 0j, 0.0, k + 0j, h, h, k, lam, mu, faces)
            _column(dmat, smat, 3, 0.0, 1j * k, -kappa, k, k + 0j, h, h, k, lam, mu, faces)
    else:
        nup = vertical(k, omega, rho / (lam + 2.0 * mu))
        nus = vertical(k, omega, rho / mu)
        if faces == 1:
            # P and S waves going down
            _column(dmat, smat, 0, 1j * k, 0.0, -nup, 0.0, -nup, 0.0, h, k, lam, mu, faces)
            _column(dmat, smat, 1, nus, 0.0, 1j * k, 0.0, -nus, 0.0, h, k, lam, mu, faces)
        else:
            # each wave type going down (normalised at the top) and up (normalised at the bottom), or, where
            # the two nearly coincide (|nu h| small, nu = 0 at |omega| = k c), its cosh / sinh pair
            if abs(nup * h) < NU_SMALL:
                _entire_pair(dmat, smat, 0, nup, 0, h, k, lam, mu)
            else:
                _column(dmat, smat, 0, 1j * k, 0.0, -nup, 0.0, -nup, 0.0, h, k, lam, mu, faces)
                _column(dmat, smat, 1, 1j * k, 0.0, nup, 0.0, nup, h, h, k, lam, mu, faces)
            if abs(nus * h) < NU_SMALL:
                _entire_pair(dmat, smat, 2, nus, 1, h, k, lam, mu)
            else:
                _column(dmat, smat, 2, nus, 0.0, 1j * k, 0.0, -nus, 0.0, h, k, lam, mu, faces)
                _column(dmat, smat, 3, -nus, 0.0, 1j * k, 0.0, nus, h, h, k, lam, mu, faces)
    # K = S D^-1, i.e. D^T K^T = S^T
    for i in range(n):
        for j in range(n):
            at[i, j] = dmat[j, i]
            out[i, j] = smat[j, i]
    if not solve(at, out, n, n):
        raise ZeroDivisionError("the layer's wave basis is singular")
    for i in range(n):
        for j in range(i + 1, n):
            t = out[i, j]
            out[i, j] = out[j, i]
            out[j, i] = t


@njit
def _psv_propagator(k, omega, lam, mu, rho, h, out, work, prop):
    """P-SV stiffness of a layer from its propagator ``T = expm(A h)`` of ``d/dz [u, w, tau, sigma] = A [...]``.

    The Taylor series of T is entire in k, omega and h (no basis to degenerate); used for
    ``max(k, |nu_P|, |nu_S|) h < THIN``, where it converges in about 20 terms. Forces ``(-t(0), t(h))``
    from displacements ``(d(0), d(h))``: ``K = [[T12^-1 T11, -T12^-1], [T21 - T22 T12^-1 T11, T22 T12^-1]]``
    (as the reference :mod:`tgvkit._reference.ground`, which uses scipy's expm).
    """
    a = work[0]
    t = work[1]
    term = work[2]
    nxt = work[3]
    m = lam + 2.0 * mu
    w2 = omega * omega
    for i in range(4):
        for j in range(4):
            a[i, j] = 0.0
            t[i, j] = 0.0
            term[i, j] = 0.0
        t[i, i] = 1.0
        term[i, i] = 1.0
    a[0, 1] = -1j * k * h
    a[0, 2] = h / mu
    a[1, 0] = -1j * k * h * lam / m
    a[1, 3] = h / m
    a[2, 0] = h * (k * k * 4.0 * mu * (lam + mu) / m - rho * w2)
    a[2, 3] = -1j * k * h * lam / m
    a[3, 1] = -h * rho * w2
    a[3, 2] = -1j * k * h
    for n in range(1, 80):
        done = True
        for i in range(4):
            for j in range(4):
                s = 0j
                for q in range(4):
                    s += term[i, q] * a[q, j]
                nxt[i, j] = s / n
        for i in range(4):
            for j in range(4):
                term[i, j] = nxt[i, j]
                t[i, j] += nxt[i, j]
                # |term| > 1e-17 |T| without the square roots
                a2 = nxt[i, j].real * nxt[i, j].real + nxt[i, j].imag * nxt[i, j].imag
                if a2 > 1e-34 * (t[i, j].real * t[i, j].real + t[i, j].imag * t[i, j].imag):
                    done = False
        if done:
            break
    for i in range(4):
        for j in range(4):
            prop[i, j] = t[i, j]
    # T12^-1 into nxt[0:2, 0:2]
    det = t[0, 2] * t[1, 3] - t[0, 3] * t[1, 2]
    nxt[0, 0] = t[1, 3] / det
    nxt[1, 1] = t[0, 2] / det
    nxt[0, 1] = -t[0, 3] / det
    nxt[1, 0] = -t[1, 2] / det
    for a_ in range(2):
        for b in range(2):
            s = 0j
            for q in range(2):
                s += nxt[a_, q] * t[q, b]
            out[a_, b] = s  # T12^-1 T11
            out[a_, 2 + b] = -nxt[a_, b]
    for a_ in range(2):
        for b in range(2):
            s1 = 0j
            s2 = 0j
            for q in range(2):
                s1 += t[2 + a_, 2 + q] * out[q, b]
                s2 += t[2 + a_, 2 + q] * nxt[q, b]
            out[2 + a_, b] = t[2 + a_, b] - s1
            out[2 + a_, 2 + b] = s2


@njit
def psv_stiffness(k, omega, lam, mu, rho, h, faces, out, work, prop):
    """P-SV stiffness with complex moduli ``lam``, ``mu``; interpolated near the static limit.

    ``work`` is a (5, 4, 4) complex scratch array. Returns 1 if the layer is thin (``x < THIN``, the
    stiffness from the propagator, which is then in ``prop``), else 0.
    """
    n = 2 * faces
    dmat = work[0]
    smat = work[1]
    at = work[4]
    if faces == 2:
        w2 = omega * omega
        x2 = max(k * k, abs(k * k - w2 * rho / (lam + 2.0 * mu)), abs(k * k - w2 * rho / mu)) * (h * h)
        if x2 < THIN * THIN:
            _psv_propagator(k, omega, lam, mu, rho, h, out, work, prop)
            return 1
    if omega == 0.0 or k == 0.0:
        _psv_exact(k, omega, lam, mu, rho, h, out, dmat, smat, at, faces)
        return 0
    # t = omega^2 / w1^2 with w1^2 = SMALL k^2 mu / rho, written so that nothing underflows at tiny k
    # (omega / k overflows to inf instead, and then t >= 1)
    ratio = omega / k
    t = ratio * ratio * rho / (SMALL * mu.real)
    if t >= 1.0:
        _psv_exact(k, omega, lam, mu, rho, h, out, dmat, smat, at, faces)
        return 0
    # quadratic (Lagrange) interpolation in omega^2 through 0, w1^2 and 2 w1^2, with the moduli of
    # the actual frequency (their damping sign): error O(SMALL^3), round-off O(1e-16 / SMALL)
    k0 = work[2]
    k1 = work[3]
    w1 = np.sign(omega) * k * np.sqrt(SMALL * mu.real / rho)
    _psv_exact(k, 0.0, lam, mu, rho, h, k0, dmat, smat, at, faces)
    _psv_exact(k, w1, lam, mu, rho, h, k1, dmat, smat, at, faces)
    l0 = 0.5 * (t - 1.0) * (t - 2.0)
    l1 = -t * (t - 2.0)
    l2 = 0.5 * t * (t - 1.0)
    for i in range(n):
        for j in range(n):
            out[i, j] = l0 * k0[i, j] + l1 * k1[i, j]
    _psv_exact(k, w1 * np.sqrt(2.0), lam, mu, rho, h, k1, dmat, smat, at, faces)
    for i in range(n):
        for j in range(n):
            out[i, j] += l2 * k1[i, j]
    return 0


@njit
def sh_stiffness(k, omega, mu, rho, h, faces, out):
    """SH stiffness of a layer (2x2: mu nu [coth, -1/sinh; -1/sinh, coth]) or a half-space (mu nu)."""
    nus = vertical(k, omega, rho / mu)
    if faces == 1:
        out[0, 0] = mu * nus
        return
    x = nus * h
    if abs(x) < 1e-4:
        # nu coth(nu h) and nu / sinh(nu h) by their series (exact at k = omega = 0)
        x2 = x * x
        diag = (1.0 + x2 / 3.0) / h
        off = (1.0 - x2 / 6.0) / h
    else:
        e = np.exp(-x)
        e2 = e * e
        diag = nus * (1.0 + e2) / (1.0 - e2)
        off = nus * 2.0 * e / (1.0 - e2)
    out[0, 0] = mu * diag
    out[1, 1] = mu * diag
    out[0, 1] = -mu * off
    out[1, 0] = -mu * off


@njit
def _lower_times_inverse(block, cinv, out):
    """``out = L C^-1`` for a layer's 4 x 4 block (``L = block[2:, :2]``) and ``C^-1`` of the face above."""
    for a in range(2):
        for b in range(2):
            s = 0j
            for q in range(2):
                s += block[2 + a, q] * cinv[q, b]
            out[a, b] = s


@njit
def _inv2(a, out):
    """Inverse of a 2x2 matrix, scaled so that its determinant neither underflows nor overflows (a static
    half-space at k = 1e-300 has a stiffness of order mu k)."""
    big = max(abs(a[0, 0]), abs(a[0, 1]), abs(a[1, 0]), abs(a[1, 1]))
    if big == 0.0 or not np.isfinite(big):
        big = 1.0
    s = 1.0 / big
    det = (a[0, 0] * s) * (a[1, 1] * s) - (a[0, 1] * s) * (a[1, 0] * s)
    if det == 0.0:
        # exactly on a surface-wave pole of an elastic ground (a grid that meets omega / k = c_R): the value one
        # rounding error away, as at the neighbouring floating-point inputs, instead of a division by zero
        det = 2.220446049250313e-16 + 0j
    out[0, 0] = a[1, 1] * s / det * s
    out[1, 1] = a[0, 0] * s / det * s
    out[0, 1] = -a[0, 1] * s / det * s
    out[1, 0] = -a[1, 0] * s / det * s


@njit
def _stiffnesses(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, ws):
    """P-SV and SH stiffness of every layer and of the half-space into ``ws.psv``, ``ws.sh``."""
    nl = h.size
    for j in range(nl + half_space):
        f = modulus_factor(eta[j], omega, damping, omega_ref)
        lam_c = lam[j] * f
        mu_c = mu[j] * f
        faces = 2 if j < nl else 1
        hj = h[j] if j < nl else 1.0
        thin = psv_stiffness(k, omega, lam_c, mu_c, rho[j], hj, faces, ws.psv[j], ws.work, ws.prop[j])
        sh_stiffness(k, omega, mu_c, rho[j], hj, faces, ws.sh[j])
        ws.thin[j] = thin
        if thin == 1:
            # the SH propagator [[cosh, sinh / (mu nu)], [mu nu sinh, cosh]] (nu h), for the condensation
            nus = vertical(k, omega, rho[j] / mu_c)
            x = nus * hj
            shc = _sinhc(x)
            ch = np.cosh(x)
            ws.sprop[j][0, 0] = ch
            ws.sprop[j][1, 1] = ch
            ws.sprop[j][0, 1] = hj * shc / mu_c
            ws.sprop[j][1, 0] = mu_c * nus * nus * hj * shc


@njit
def _psv_forward(nl, nint, src, ws, scale, unit):
    """Forward block elimination of the P-SV stack (loads p_r, p_z = ``unit`` at ``src``).

    Returns det(K) / scale^(2 nint).

    Leaves ``ws.cinv[i]`` = C_i^-1 and the reduced right-hand sides ``ws.y``. det(K) = prod det(C_i)
    (block LU), each factor divided by ``scale^2`` to keep it in range; the scale must not depend on
    the stiffness itself (a scale that does would turn the poles of det(K) into zeros).
    """
    psv_blocks = ws.psv
    cinv = ws.cinv
    y = ws.y
    c = ws.c2
    tmp = ws.t2
    z = ws.zc
    det = 1.0 + 0j
    for i in range(nint):
        # z: the stiffness of the stack above interface i condensed onto it (free surface, no load). Below a
        # thin layer from its propagator T, z' = (T21 + T22 z)(T11 + T12 z)^-1: the stiffness form
        # K_bb - K_bt C^-1 K_tb would subtract numbers of order M / h to leave one of order mu k^2 h
        # (a static load of long wavelength over a soft half-space: all digits lost)
        if i == 0:
            for a in range(2):
                for b in range(2):
                    z[a, b] = 0.0
        elif ws.thin[i - 1] == 1:
            t = ws.prop[i - 1]
            for a in range(2):
                for b in range(2):
                    n1 = t[2 + a, b]
                    d1 = t[a, b]
                    for q in range(2):
                        n1 += t[2 + a, 2 + q] * z[q, b]
                        d1 += t[a, 2 + q] * z[q, b]
                    c[a, b] = n1
                    tmp[a, b] = d1
            det_d = tmp[0, 0] * tmp[1, 1] - tmp[0, 1] * tmp[1, 0]
            z[0, 0] = (c[0, 0] * tmp[1, 1] - c[0, 1] * tmp[1, 0]) / det_d
            z[0, 1] = (c[0, 1] * tmp[0, 0] - c[0, 0] * tmp[0, 1]) / det_d
            z[1, 0] = (c[1, 0] * tmp[1, 1] - c[1, 1] * tmp[1, 0]) / det_d
            z[1, 1] = (c[1, 1] * tmp[0, 0] - c[1, 0] * tmp[0, 1]) / det_d
        else:
            # z = K_bb - L C^-1 U;  L = K_{i-1}[2:, :2], U = K_{i-1}[:2, 2:]
            _lower_times_inverse(psv_blocks[i - 1], cinv[i - 1], tmp)
            for a in range(2):
                for b in range(2):
                    s1 = 0j
                    for q in range(2):
                        s1 += tmp[a, q] * psv_blocks[i - 1][q, 2 + b]
                    z[a, b] = psv_blocks[i - 1][2 + a, 2 + b] - s1
        for a in range(2):
            for b in range(2):
                v = z[a, b]
                if i < nl:
                    v += psv_blocks[i][a, b]  # top face of layer i
                if i == nl:
                    v += psv_blocks[nl][a, b]  # half-space
                c[a, b] = v
                y[i, a, b] = unit if (i == src and a == b) else 0.0
        if i >= 1:
            # y_i -= L_i C_{i-1}^-1 y_{i-1}; tmp = L C^-1 already holds from the condensation above, except
            # below a thin layer, whose branch used tmp for the propagator's denominator
            if ws.thin[i - 1] == 1:
                _lower_times_inverse(psv_blocks[i - 1], cinv[i - 1], tmp)
            for a in range(2):
                for b in range(2):
                    s2 = 0j
                    for q in range(2):
                        s2 += tmp[a, q] * y[i - 1, q, b]
                    y[i, a, b] -= s2
        det *= (c[0, 0] * c[1, 1] - c[0, 1] * c[1, 0]) / (scale * scale)
        _inv2(c, cinv[i])
    return det


@njit(parallel=True)
def psv_determinant_grid(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, out):
    """Scaled det of the P-SV stiffness of the stack at each (omega[i], k[i]): zero on a surface-wave mode."""
    n = k.size
    nl = h.size
    nint = nl + 1 if half_space == 1 else nl
    nchunks = min(n, 64)
    size = (n + nchunks - 1) // nchunks
    for chunk in prange(nchunks):
        ws = make_workspace(nl)
        for idx in range(chunk * size, min(n, (chunk + 1) * size)):
            _stiffnesses(k[idx], omega[idx], h, lam, mu, rho, eta, half_space, damping, omega_ref, ws)
            out[idx] = _psv_forward(nl, nint, 0, ws, mu[0] * k[idx], 1.0)


@njit
def point(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, stress, res, ws):
    """Flexibility (and tractions) at one (k, omega); results in ``res`` (see module doc)."""
    nl = h.size
    nint = nl + 1 if half_space == 1 else nl  # interfaces with unknown displacements
    if k < TINY:
        # a subnormal k carries a few digits only: taken as 0 (exact to O(k^2) for omega != 0; static, over a
        # half-space the compliance (1 - nu) / (mu k) would exceed 1e300 for any mu below 1e7 Pa anyway)
        k = 0.0
    if k == 0.0 and omega == 0.0 and half_space == 1:
        _uniform_static_load_on_half_space(src, rcv, stress, res)
        return
    psv_blocks = ws.psv
    sh_blocks = ws.sh
    _stiffnesses(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, ws)
    # ---- P-SV: block tridiagonal elimination, 2x2 blocks, 2 right-hand sides (p_r, p_z at src)
    cinv = ws.cinv
    y = ws.y
    x = ws.x
    tmp = ws.t2
    # the load: 1, or less where the compliance approaches 1 / (mu k) ~ 1e300 (k and omega below 1e-150) so
    # that no intermediate overflows (K x with K ~ M / h); the results are divided by it at the end
    q = max(k, abs(omega) * np.sqrt(rho[0] / mu[0]))
    unit = q * 1e150 if 0.0 < q < 1e-150 else 1.0
    _psv_forward(nl, nint, src, ws, 1.0, unit)
    for i in range(nint - 1, -1, -1):
        for a in range(2):
            for b in range(2):
                r = y[i, a, b]
                if i < nint - 1:
                    for q in range(2):
                        r -= psv_blocks[i][a, 2 + q] * x[i + 1, q, b]
                tmp[a, b] = r
        for a in range(2):
            for b in range(2):
                x[i, a, b] = cinv[i, a, 0] * tmp[0, b] + cinv[i, a, 1] * tmp[1, b]
    # ---- SH: scalar tridiagonal
    xs = ws.xs
    cs = ws.cs
    ys = ws.ys
    zs = 0j  # the SH stiffness of the stack above interface i condensed onto it (as z in _psv_forward)
    for i in range(nint):
        yi = unit + 0j if i == src else 0j
        if i >= 1:
            m = sh_blocks[i - 1][1, 0] / cs[i - 1]
            yi -= m * ys[i - 1]
            if ws.thin[i - 1] == 1:
                t = ws.sprop[i - 1]
                zs = (t[1, 0] + t[1, 1] * zs) / (t[0, 0] + t[0, 1] * zs)
            else:
                zs = sh_blocks[i - 1][1, 1] - m * sh_blocks[i - 1][0, 1]
        v = zs
        if i < nl:
            v += sh_blocks[i][0, 0]
        if i == nl:
            v += sh_blocks[nl][0, 0]
        cs[i] = v
        ys[i] = yi
    sh_free = False
    for i in range(nint - 1, -1, -1):
        r = ys[i]
        if i < nint - 1:
            r -= sh_blocks[i][0, 1] * xs[i + 1]
        if cs[i] == 0.0:
            # an elastic half-space alone at |omega| = k c_S: its SH stiffness mu nu_S vanishes and
            # u_t / p_t = 1 / (mu nu_S) is infinite (an integrable branch point)
            xs[i] = np.inf
            sh_free = True
        else:
            xs[i] = r / cs[i]
    # ---- receiver displacements (a receiver on a rigid base does not move)
    if rcv < nint:
        res[0] = x[rcv, 0, 0]
        res[1] = x[rcv, 0, 1]
        res[2] = x[rcv, 1, 0]
        res[3] = x[rcv, 1, 1]
        res[4] = xs[rcv]
    else:
        for q in range(5):
            res[q] = 0j
    if stress:
        _tractions(nl, nint, rcv, psv_blocks, sh_blocks, x, xs, res)
        if sh_free:
            res[9] = -unit if rcv >= src else 0.0  # the applied traction, carried by the half-space
    if unit != 1.0:
        for q in range(N_OUT_STRESS if stress else N_OUT):
            res[q] = res[q] / unit


@njit
def _uniform_static_load_on_half_space(src, rcv, stress, res):
    """k = omega = 0 over a half-space: infinite displacement, 1-D stresses (-p below the source, 0 above)."""
    for q in range(N_OUT_STRESS):
        res[q] = 0j
    res[0] = np.inf
    res[3] = np.inf
    res[4] = np.inf
    if stress and rcv >= src:
        res[5] = -1.0
        res[8] = -1.0
        res[9] = -1.0


@njit
def _tractions(nl, nint, rcv, psv_blocks, sh_blocks, x, xs, res):
    """Traction (tau_rz, sigma_zz, tau_tz) on the receiver plane, from the material just below it."""
    for b in range(2):
        for a in range(2):
            s = 0j
            if rcv < nl:  # top face of the layer below: force on it = -traction
                for q in range(2):
                    s -= psv_blocks[rcv][a, q] * x[rcv, q, b]
                    if rcv + 1 < nint:
                        s -= psv_blocks[rcv][a, 2 + q] * x[rcv + 1, q, b]
            elif rcv == nl and nint == nl + 1:  # on the half-space
                for q in range(2):
                    s -= psv_blocks[nl][a, q] * x[nl, q, b]
            else:  # on a rigid base: bottom face of the layer above, force on it = +traction
                for q in range(2):
                    s += psv_blocks[nl - 1][2 + a, q] * x[nl - 1, q, b]
            res[5 + 2 * a + b] = s
    if rcv < nl:
        s = -sh_blocks[rcv][0, 0] * xs[rcv]
        if rcv + 1 < nint:
            s -= sh_blocks[rcv][0, 1] * xs[rcv + 1]
    elif rcv == nl and nint == nl + 1:
        s = -sh_blocks[nl][0, 0] * xs[nl]
    else:
        s = sh_blocks[nl - 1][1, 0] * xs[nl - 1]
    res[9] = s


@njit
def make_workspace(nl):
    """Scratch arrays for :func:`point` with ``nl`` finite layers."""
    return Workspace(
        np.zeros((nl + 1, 4, 4), dtype=np.complex128),
        np.zeros((nl + 1, 2, 2), dtype=np.complex128),
        np.zeros((5, 4, 4), dtype=np.complex128),
        np.zeros((nl + 1, 2, 2), dtype=np.complex128),
        np.zeros((nl + 1, 2, 2), dtype=np.complex128),
        np.zeros((nl + 1, 2, 2), dtype=np.complex128),
        np.zeros((2, 2), dtype=np.complex128),
        np.zeros((2, 2), dtype=np.complex128),
        np.zeros(nl + 1, dtype=np.complex128),
        np.zeros(nl + 1, dtype=np.complex128),
        np.zeros(nl + 1, dtype=np.complex128),
        np.zeros((nl + 1, 4, 4), dtype=np.complex128),
        np.zeros((nl + 1, 2, 2), dtype=np.complex128),
        np.zeros(nl + 1, dtype=np.int64),
        np.zeros((2, 2), dtype=np.complex128),
    )


@njit
def _times(r, z):
    """A real r times a complex z, part by part (0 where r is 0, even for an infinite z)."""
    if r == 0.0:
        return 0j
    return complex(r * z.real, r * z.imag)


@njit
def _rotate(res, c, s, out, i, j, offset):
    """3x3 (x, y, z) x (px, py, pz) from the radial/transverse results ``res[offset:offset + 5]``."""
    grr = res[offset]
    grz = res[offset + 1]
    gzr = res[offset + 2]
    gzz = res[offset + 3]
    gtt = res[offset + 4]
    if s == 0.0:
        # k = 0 or gamma = 0: no mixing (and no 0 * inf where the static uniform load or the SH branch
        # point of an elastic half-space is infinite)
        out[0, 0, i, j] = grr
        out[0, 1, i, j] = 0.0
        out[1, 0, i, j] = 0.0
        out[1, 1, i, j] = gtt
        out[0, 2, i, j] = c * grz
        out[1, 2, i, j] = 0.0
        out[2, 0, i, j] = c * gzr
        out[2, 1, i, j] = 0.0
        out[2, 2, i, j] = gzz
        return
    # real factors times complex values part by part: inf + 0j (gtt at the SH branch point of an elastic
    # half-space) times a real stays inf + 0j (a complex product would make 0 * inf = NaN of it)
    dif = grr - gtt
    out[0, 0, i, j] = _times(c * c, grr) + _times(s * s, gtt)
    out[0, 1, i, j] = _times(c * s, dif)
    out[1, 0, i, j] = _times(c * s, dif)
    out[1, 1, i, j] = _times(s * s, grr) + _times(c * c, gtt)
    out[0, 2, i, j] = c * grz
    out[1, 2, i, j] = s * grz
    out[2, 0, i, j] = c * gzr
    out[2, 1, i, j] = s * gzr
    out[2, 2, i, j] = gzz


@njit(parallel=True)
def flexibility_grid(
    beta,
    gamma,
    gamma_unique,
    gamma_index,
    omega,
    h,
    lam,
    mu,
    rho,
    eta,
    half_space,
    damping,
    omega_ref,
    src,
    rcv,
    out,
    stress_out,
    stress,
):
    """Full 3x3 flexibility on a (beta, gamma) grid; ``omega[i]`` is the frequency of row ``beta[i]``.

    The radial and transverse problems depend on ``|gamma|`` only: they are
    solved once per value of ``gamma_unique`` (the distinct ``|gamma|``, with
    ``gamma_unique[gamma_index[j]] == |gamma[j]|``) and rotated for each gamma.
    ``out`` and (if ``stress``) ``stress_out`` have shape (3, 3, nbeta, ngamma);
    the rows of ``stress_out`` are (sigma_xz, sigma_yz, sigma_zz) on the receiver plane.
    """
    nb = beta.size
    ng = gamma.size
    nu = gamma_unique.size
    nl = h.size
    for i in prange(nb):
        ws = make_workspace(nl)
        res = np.zeros((nu, N_OUT_STRESS), dtype=np.complex128)
        for q in range(nu):
            k = np.sqrt(beta[i] * beta[i] + gamma_unique[q] * gamma_unique[q])
            point(k, omega[i], h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, stress, res[q], ws)
        for j in range(ng):
            k = np.sqrt(beta[i] * beta[i] + gamma[j] * gamma[j])
            if k > 0.0:
                c = beta[i] / k
                s = gamma[j] / k
            else:
                c = 1.0
                s = 0.0
            _rotate(res[gamma_index[j]], c, s, out, i, j, 0)
            if stress:
                _rotate(res[gamma_index[j]], c, s, stress_out, i, j, 5)


@njit(parallel=True)
def radial_grid(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, out, stress):
    """Radial/transverse results (the ``res`` layout of :func:`point`) on a (omega, k) grid: out (nres, nf, nk)."""
    nf = omega.size
    nk = k.size
    nl = h.size
    nres = out.shape[0]
    total = nf * nk
    nchunks = min(total, 256)
    size = (total + nchunks - 1) // nchunks
    for chunk in prange(nchunks):
        ws = make_workspace(nl)
        res = np.zeros(N_OUT_STRESS, dtype=np.complex128)
        for idx in range(chunk * size, min(total, (chunk + 1) * size)):
            i = idx // nk
            j = idx - i * nk
            point(k[j], omega[i], h, lam, mu, rho, eta, half_space, damping, omega_ref, src, rcv, stress, res, ws)
            for q in range(nres):
                out[q, i, j] = res[q]
