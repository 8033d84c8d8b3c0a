"""The closed forms of :func:`tgvkit.coupling.ground_transfer`: the regularised static field of the top
material under the strip and the first two dynamic terms of its vertical flexibility at large wavenumbers,
per row and offset, which the transfer subtracts from its integrand and adds back.
"""

from __future__ import annotations

import numpy as np

from .. import constants as C
from ..ground.strip import STATIC_CHUNK, dynamic_coefficient, second_coefficient, shear_wavenumber2
from ..params import Ground

__all__ = ["static_transfer", "dynamic_transfer", "dynamic_constants", "add_static"]


def static_transfer(beta, a, offsets, half_width: float) -> np.ndarray:
    """Closed forms of the regularised static fields of :func:`ground_transfer` per unit A and B: (3, n, n_offset).

    For ``a = sqrt(beta^2 + kappa^2)`` and the strip average over ``|y'| <= b``:

    - w: ``(1/2pi) int Q / sqrt(a^2 + gamma^2) e^{i gamma y} d gamma = [Phi(a (y + b)) - Phi(a (y - b))] /
      (2 pi a b)``, Phi the odd extension of ``int_0^u K_0``;
    - u: ``beta / (a^2 + gamma^2)`` gives ``beta [E(a (y + b)) - E(a (y - b))] / (4 a^2 b)``,
      ``E(u) = sign(u) (1 - exp(-|u|))``;
    - v: ``gamma / (a^2 + gamma^2)`` gives ``i [exp(-a |y - b|) - exp(-a |y + b|)] / (4 a b)``.
    """
    beta = np.asarray(beta, dtype=float)
    a = np.asarray(a, dtype=float)
    out = np.zeros((3, a.size, np.size(offsets)), dtype=complex)
    ones = np.ones(a.size, dtype=complex)
    add_static(out, beta, a, np.asarray(offsets, dtype=float), float(half_width), ones, ones)
    return out


def dynamic_transfer(a, offsets, half_width: float) -> np.ndarray:
    """Closed forms of the first two dynamic terms of :func:`ground_transfer`'s w per unit C and D:
    (2, n, n_offset).

    ``(1/2pi) int Q / (a^2 + gamma^2)^{n + 1/2} e^{i gamma y} d gamma = [F_n(y + b) - F_n(y - b)] / (2 b)``,
    ``F_n`` odd, for n = 1, 2:

    - ``F_1(s) = Psi_1(a s) / (pi a^3)``, ``Psi_1(u) = int_0^u K_0 - u K_0(u)``, from
      ``(1/pi) int_0^inf cos(gamma s) / (a^2 + gamma^2)^{3/2} d gamma = s K_1(a s) / (pi a)``;
    - ``F_2(s) = Psi_2(a s) / (3 pi a^5)``, ``Psi_2(u) = 3 int_0^u K_0 - 3 u K_0(u) - u^2 K_1(u)``, from
      ``s^2 K_2(a s) / (3 pi a^2)``

    (s >= 0; ``d/du [u K_1] = -u K_0`` and ``K_2 = K_0 + 2 K_1 / u`` give the antiderivatives).
    """
    a = np.asarray(a, dtype=float)
    out = np.zeros((3, a.size, np.size(offsets)), dtype=complex)
    zeros, ones = np.zeros(a.size, dtype=complex), np.ones(a.size, dtype=complex)
    y, b = np.asarray(offsets, dtype=float), float(half_width)
    add_static(out, np.zeros(a.size), a, y, b, zeros, zeros, (ones, zeros))
    first = out[2].copy()
    out[:] = 0.0
    add_static(out, np.zeros(a.size), a, y, b, zeros, zeros, (zeros, ones))
    return np.stack([first, out[2]])


def dynamic_constants(ground: Ground, omega, a_top, kappa2) -> tuple:
    r"""``(C, D)`` per row: the remainder of the vertical surface flexibility after the regularised static
    part, ``G_zz - A / sqrt(k^2 + kappa^2) = C / k^3 + (D - 3 C kappa^2 / 2) / k^5 + ...`` for ``k >> k_S``
    and ``k h_1 >> 1``, written as ``C / (k^2 + kappa^2)^{3/2} + D / (k^2 + kappa^2)^{5/2}``:

    .. math:: C = A (a_1 k_S^2 + \kappa^2 / 2), \qquad
        D = A (a_2 k_S^4 + \tfrac32 a_1 k_S^2 \kappa^2 + \tfrac38 \kappa^4)

    (``G_zz = (A / k)(1 + a_1 x + a_2 x^2 + ...)``, ``x = k_S^2 / k^2``: :func:`dynamic_coefficient`,
    :func:`second_coefficient`; ``k_S`` the top material's damped shear wavenumber). :func:`ground_transfer`
    subtracts both and adds them back in closed form (:func:`dynamic_transfer`): the summed remainder falls
    like k^-7 instead of k^-3, and the gamma integral's truncation at the reach leaves a floor far below
    the evanescent field's decay (the quasi-static response of a coach at 25-50 m/s at 10-20 m off the track
    stopped at 1e-5 of its value on the track without them)."""
    x = shear_wavenumber2(ground, np.asarray(omega, dtype=float))
    a1, a2 = dynamic_coefficient(ground, "vertical"), second_coefficient(ground)
    a_top = np.asarray(a_top)
    k2 = np.asarray(kappa2)
    shape = np.ones(np.shape(a_top))
    c = (a_top * (a1 * x + 0.5 * k2)).astype(complex) * shape
    d = (a_top * (a2 * x * x + 1.5 * a1 * x * k2 + 0.375 * k2 * k2)).astype(complex) * shape
    return c, d


def add_static(out, beta, a, y, b, a_top, b_top, dynamic=None, rows=None):
    """``out[2] += a_top w + c_top w_1 + d_top w_2``, ``out[:2] += b_top (u, v)`` with (u, v, w) the closed
    forms of :func:`static_transfer` and (w_1, w_2) those of :func:`dynamic_transfer` per row (the rows
    ``rows``, default all; ``dynamic = (c_top, d_top)`` or None), in chunks of rows."""
    from scipy.special import iti0k0, k0, k1

    every = np.arange(a.size) if rows is None else np.asarray(rows)
    for first in range(0, every.size, STATIC_CHUNK):
        r = every[first : first + STATIC_CHUNK]
        ar, br = a[r, None], beta[r, None]
        # each field falls like exp(-a (|y| - b)) outside the strip: below exp(-EVANESCENT) it is left out
        keep = ar * (np.abs(y[None, :]) - b) < C.EVANESCENT
        rows, cols = np.nonzero(keep)
        ak, bk, yk = ar[rows, 0], br[rows, 0], y[cols]
        u1, u2 = ak * (yk + b), ak * (yk - b)
        s1, s2 = np.sign(u1), np.sign(u2)
        u1, u2 = np.abs(u1), np.abs(u2)
        i1, i2 = iti0k0(u1)[1], iti0k0(u2)[1]  # int_0^|u| K_0, Phi of static_transfer
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            w = (s1 * i1 - s2 * i2) / (2 * np.pi * ak * b)
            m1, m2 = -np.expm1(-u1), -np.expm1(-u2)  # 1 - exp(-|u|), without cancellation
            u = bk * (s1 * m1 - s2 * m2) / (4 * ak * ak * b)
            v = 1j * (m1 - m2) / (4 * ak * b)
        at, bt = a_top[r][rows], b_top[r][rows]
        if dynamic is not None:
            # Psi_1 and Psi_2 of dynamic_transfer at |u|, odd in u
            terms = []
            for uu, i0 in ((u1, i1), (u2, i2)):
                pos = uu > 0
                safe = np.where(pos, uu, 1.0)
                uk0 = np.where(pos, uu * k0(safe), 0.0)
                uuk1 = np.where(pos, uu * uu * k1(safe), 0.0)
                terms.append((i0 - uk0, 3 * (i0 - uk0) - uuk1))
            ct, dt = dynamic[0][r][rows], dynamic[1][r][rows]
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                w1 = (s1 * terms[0][0] - s2 * terms[1][0]) / (2 * np.pi * ak**3 * b)
                w2 = (s1 * terms[0][1] - s2 * terms[1][1]) / (6 * np.pi * ak**5 * b)
        rows = r[rows]
        out[2, rows, cols] += at * w
        if dynamic is not None:
            out[2, rows, cols] += ct * w1 + dt * w2
        out[0, rows, cols] += bt * u
        out[1, rows, cols] += bt * v
