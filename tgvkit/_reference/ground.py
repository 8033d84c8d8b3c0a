"""Reference flexibility of a layered ground by transfer matrices (matrix exponentials), point by point.

An independent route to what :mod:`tgvkit._kernels.ground` computes: each
layer's stiffness follows from its propagator ``T = expm(A h)`` of the
first-order system ``d/dz [u, w, tau, sigma] = A [u, w, tau, sigma]`` (no plane-wave
basis, no static special case), the half-space from the decaying eigenvectors
of A, and the stack is solved as one dense matrix. Growing exponentials make
it unusable for large ``k h``; it is meant for small inputs, with damping
(the half-space needs eigenvalues off the imaginary axis) and omega != 0.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg


def _system_psv(k, omega, lam, mu, rho):
    m = lam + 2 * mu
    a = np.zeros((4, 4), dtype=complex)
    a[0, 1] = -1j * k
    a[0, 2] = 1 / mu
    a[1, 0] = -1j * k * lam / m
    a[1, 3] = 1 / m
    a[2, 0] = -rho * omega**2 + k**2 * 4 * mu * (lam + mu) / m
    a[2, 3] = -1j * k * lam / m
    a[3, 1] = -rho * omega**2
    a[3, 2] = -1j * k
    return a


def _system_sh(k, omega, mu, rho):
    return np.array([[0, 1 / mu], [mu * k**2 - rho * omega**2, 0]], dtype=complex)


def _layer_stiffness(a, h, n):
    """Stiffness (2n x 2n) of a layer from its propagator: forces (-t(0), t(h)) from displacements (d(0), d(h))."""
    t = scipy.linalg.expm(a * h)
    t11, t12, t21, t22 = t[:n, :n], t[:n, n:], t[n:, :n], t[n:, n:]
    t12i = np.linalg.inv(t12)
    k = np.empty((2 * n, 2 * n), dtype=complex)
    k[:n, :n] = t12i @ t11
    k[:n, n:] = -t12i
    k[n:, :n] = t21 - t22 @ t12i @ t11
    k[n:, n:] = t22 @ t12i
    return k


def _half_space_stiffness(a, n):
    vals, vecs = np.linalg.eig(a)
    down = np.argsort(vals.real)[:n]  # decaying with depth
    vd, vt = vecs[:n, down], vecs[n:, down]
    return -vt @ np.linalg.inv(vd)


def _split(ground, source_depth, receiver_depth):
    """Layers (thickness, lam, mu, rho) after splitting, the base, and the source/receiver interfaces."""
    interfaces = [0.0]
    for layer in ground.layers:
        interfaces.append(interfaces[-1] + layer.thickness)
    mats = list(ground.layers)
    for d in sorted({source_depth, receiver_depth}):
        if min(abs(d - z) for z in interfaces) < 1e-9:
            continue
        if d > interfaces[-1]:
            mats.append(ground.base)
            interfaces.append(d)
            continue
        j = max(i for i in range(len(mats)) if interfaces[i] < d)
        mats.insert(j + 1, mats[j])
        interfaces.insert(j + 1, d)
    src = int(np.argmin([abs(source_depth - z) for z in interfaces]))
    rcv = int(np.argmin([abs(receiver_depth - z) for z in interfaces]))
    return mats, np.diff(interfaces), src, rcv


def _moduli(layer, omega, ground):
    if ground.damping == "hysteretic":
        f = 1 + 1j * layer.loss_factor * np.sign(omega)
    else:
        f = 1 + 1j * layer.loss_factor * omega / (2 * np.pi * ground.reference_frequency)
    return layer.lame_lambda * f, layer.shear_modulus * f, layer.density


def radial_point(ground, k, omega, source_depth=0.0, receiver_depth=0.0):
    """(u_r/p_r, u_r/p_z, w/p_r, w/p_z, u_t/p_t) at one (k, omega), by dense assembly."""
    mats, thick, src, rcv = _split(ground, source_depth, receiver_depth)
    nl = len(mats)
    nint = nl + (0 if ground.rigid_base else 1)
    kp = np.zeros((2 * (nl + 1), 2 * (nl + 1)), dtype=complex)
    ks = np.zeros((nl + 1, nl + 1), dtype=complex)
    for j, (layer, h) in enumerate(zip(mats, thick)):
        lam, mu, rho = _moduli(layer, omega, ground)
        kp[2 * j : 2 * j + 4, 2 * j : 2 * j + 4] += _layer_stiffness(_system_psv(k, omega, lam, mu, rho), h, 2)
        ks[j : j + 2, j : j + 2] += _layer_stiffness(_system_sh(k, omega, mu, rho), h, 1)
    if not ground.rigid_base:
        lam, mu, rho = _moduli(ground.base, omega, ground)
        kp[2 * nl :, 2 * nl :] += _half_space_stiffness(_system_psv(k, omega, lam, mu, rho), 2)
        ks[nl:, nl:] += _half_space_stiffness(_system_sh(k, omega, mu, rho), 1)
    kp = kp[: 2 * nint, : 2 * nint]
    ks = ks[:nint, :nint]
    f = np.zeros((2 * nint, 2), dtype=complex)
    f[2 * src, 0] = 1.0
    f[2 * src + 1, 1] = 1.0
    up = np.linalg.solve(kp, f)
    fs = np.zeros(nint, dtype=complex)
    fs[src] = 1.0
    us = np.linalg.solve(ks, fs)
    return np.array([up[2 * rcv, 0], up[2 * rcv, 1], up[2 * rcv + 1, 0], up[2 * rcv + 1, 1], us[rcv]])


def flexibility(ground, beta, gamma, omega, source_depth=0.0, receiver_depth=0.0):
    """3x3 flexibility on a (beta, gamma) grid at one omega per beta: array (3, 3, nbeta, ngamma)."""
    out = np.zeros((3, 3, len(beta), len(gamma)), dtype=complex)
    for i, b in enumerate(beta):
        for j, g in enumerate(gamma):
            k = np.hypot(b, g)
            grr, grz, gzr, gzz, gtt = radial_point(ground, k, omega[i], source_depth, receiver_depth)
            # rotation: R maps (x, y, z) components to (r, t, z); G_xyz = R^T G_rtz R
            c, s = (b / k, g / k) if k > 0 else (1.0, 0.0)
            rot = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
            grtz = np.array([[grr, 0, grz], [0, gtt, 0], [gzr, 0, gzz]])
            out[:, :, i, j] = rot.T @ grtz @ rot
    return out
