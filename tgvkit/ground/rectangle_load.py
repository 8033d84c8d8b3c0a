"""The response of the layered ground to a vertical harmonic load spread over a rectangle (or a point load),
moving or not ([TGV] ``irail = 0``): the trapezoidal sum of the flexibility on a wavenumber grid, with the
static field of the top material summed in closed form on the surface and the cells around k = 0 refined
for a constant load.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .. import _validate
from .._labels import coord, stamp
from ..params import Ground
from .green import elastic_static_constants, flexibility, static_constants
from .layers import GridWarning

__all__ = ["load_response", "default_grid", "ORIGIN_LEVELS", "RIDGE_WARNING_WIDTH", "RIDGE_DECAY"]


def _cell_average_inverse_k(half_b: float, half_g: float) -> float:
    """Mean of 1/k over the wavenumber cell [-a, a] x [-b, b] around the origin (integrable singularity)."""
    a, b = half_b, half_g
    d = math.hypot(a, b)
    integral = 4.0 * (a * math.log((b + d) / a) + b * math.log((a + d) / b))
    return integral / (4.0 * a * b)


def _antiderivative_inverse_r(x, y):
    """Psi(X, Y) = X ln(Y + R) + Y ln(X + R), with d2 Psi / dX dY = 1 / R (R = sqrt(X^2 + Y^2))."""

    def xlog(coef, u, v):  # coef * ln(u + sqrt(u^2 + v^2)), stable for u < 0, 0 where coef = 0
        rr = np.hypot(u, v)
        with np.errstate(divide="ignore", invalid="ignore"):
            arg = np.where(u >= 0, u + rr, v * v / (rr - u))
            val = coef * np.log(arg)
        return np.where(coef == 0, 0.0, val)

    return xlog(x, y, x) + xlog(y, x, y)


def _antiderivative_x_over_r2(x, y):
    """Phi(X, Y) = X atan(Y / X) + Y/2 ln(X^2 + Y^2), with d2 Phi / dX dY = X / R^2."""
    with np.errstate(divide="ignore", invalid="ignore"):
        first = np.where(x == 0, 0.0, x * np.arctan(y / np.where(x == 0, 1.0, x)))
        second = np.where(y == 0, 0.0, 0.5 * y * np.log(x * x + y * y))
    return first + second


def _rectangle_static_fields(xs, ys, a, b):
    """Surface integrals over the loaded rectangle, per unit area: (mean 1/r, mean X/r^2, mean Y/r^2).

    The fields of the top material's static compliance A/k (vertical) and
    B beta/k^2, B gamma/k^2 (horizontal) under a unit load spread over the
    rectangle of half-sides a, b; a point load for a = b = 0.
    """
    x = xs[:, None]
    y = ys[None, :]
    if a == 0 and b == 0:
        r2 = x * x + y * y
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_r = np.where(r2 > 0, 1 / np.sqrt(r2), np.inf)
            return inv_r, np.where(r2 > 0, x / r2, 0.0), np.where(r2 > 0, y / r2, 0.0)
    # a line load (a or b = 0) as the limit of a thin rectangle
    a = a if a > 0 else 1e-9 * b
    b = b if b > 0 else 1e-9 * a

    def corners(fun, u, v, du, dv):
        return (fun(u + du, v + dv) - fun(u - du, v + dv) - fun(u + du, v - dv) + fun(u - du, v - dv)) / (4 * du * dv)

    mean_inv_r = corners(_antiderivative_inverse_r, x + 0 * y, y + 0 * x, a, b)
    mean_x = corners(_antiderivative_x_over_r2, x + 0 * y, y + 0 * x, a, b)
    mean_y = corners(lambda u, v: _antiderivative_x_over_r2(v, u), x + 0 * y, y + 0 * x, a, b)
    return mean_inv_r, mean_x, mean_y


def default_grid(ground: Ground, frequency, speed=0.0, *, n=512, extent=None, half_length=0.0, half_width=0.0):
    """Wavenumber steps (dbeta, dgamma) [rad m-1] for :func:`load_response` that resolve a case.

    The largest wavenumber, ``n/2`` steps, covers four times the Rayleigh
    wavenumber of the slowest layer (Doppler-shifted for a moving load), the
    spectrum of the loaded rectangle, and a near field of 1 m; with ``extent``
    (the largest distance wanted [m]) the step also keeps the periodic images
    of the inverse FFT at four times that distance.
    """
    if not isinstance(ground, Ground):
        raise TypeError(f"default_grid: ground must be a Ground; got {type(ground).__name__}")
    f = np.abs(_validate.frequencies("default_grid.frequency", frequency)).max()
    speed = _validate.positive("default_grid", "speed", speed, allow_zero=True)
    n = _validate.count("default_grid", "n", n, minimum=2)
    half_length = _validate.positive("default_grid", "half_length", half_length, allow_zero=True)
    half_width = _validate.positive("default_grid", "half_width", half_width, allow_zero=True)
    if extent is not None:
        extent = _validate.positive("default_grid", "extent", extent)
    c_r = ground.min_rayleigh_speed
    omega = 2 * np.pi * f
    k_r = omega / max(c_r - speed, 0.3 * c_r) if speed < c_r else omega / c_r
    k_max = max(
        4 * k_r,
        2 * np.pi / 1.0,
        (2 * np.pi / half_length) * 4 if half_length > 0 else 0.0,
        (2 * np.pi / half_width) * 4 if half_width > 0 else 0.0,
    )
    step = k_max / (n / 2)
    if extent is not None:
        step = min(step, 2 * np.pi / (4 * extent))
    return step, step


#: refinement levels of the cells around k = 0 of :func:`load_response` at 0 Hz (each divides the step by 4)
ORIGIN_LEVELS = 5
#: :func:`load_response` warns of a moving point load's ridge (:func:`_ridge_width`) narrower than this, from
#: about 0.9 times the Rayleigh speed up; its field across the track needs wavenumbers to RIDGE_DECAY / (kappa y)
RIDGE_WARNING_WIDTH = 0.5
RIDGE_DECAY = 10.0


def _ridge_width(ground: Ground, speed: float) -> float:
    """The angular half-width [rad] of the narrowest ridge of a constant load's integrand ``F(theta) / k`` near
    k = 0 (theta the direction of (beta, gamma) from the track's axis), from the slowest Rayleigh speed c_R and
    the smallest loss factor eta.

    With omega = -beta c the phase velocity along a direction is ``c cos(theta)``; the Rayleigh pole
    ``c_R (1 + i eta / 2)`` makes ``F`` peak where ``c cos(theta) = c_R``: on the track's axis, half-width
    ``sqrt(eta + 2 (1 - c / c_R))``, for c at or below c_R; at ``theta_p = acos(c_R / c)``, half-width about
    ``eta / (2 theta_p)``, above it. A viscous ground's loss vanishes with omega there: eta is taken as 0.
    """
    eta = ground.min_loss_factor if ground.damping == "hysteretic" else 0.0
    c_r = ground.min_rayleigh_speed
    if speed <= c_r:
        return min(1.0, math.sqrt(eta + 2 * (1 - speed / c_r)))
    theta = math.acos(c_r / speed)
    return min(1.0, eta / (2 * math.sqrt(theta * theta + eta / 4))) if eta > 0 else 0.0


def _origin_levels(ground: Ground, speed: float, n: int) -> dict:
    """How :func:`load_response` refines the cells around k = 0 at 0 Hz: ``cells`` J (the refined square's
    half-side in steps: the ridges of :func:`_ridge_width`, relative width kappa, are resolved by the grid
    from 2 / kappa steps out), ``levels`` and, where J would exceed n / 8, the warning with the n that
    resolves them."""
    kappa = _ridge_width(ground, speed)
    need = 8 if kappa >= 0.25 else 4 * math.ceil((2 / kappa) / 4) if kappa > 0 else math.inf
    cap = max(4 * (n // 32), 4)
    warning = ""
    what = (
        f"the constant load's ridge at {speed:g} m/s (the Rayleigh speed {ground.min_rayleigh_speed:.6g} m/s, "
        f"loss factor {ground.min_loss_factor:g}{', viscous' if ground.damping == 'viscous' else ''}: "
        f"half-width {kappa:.3g} rad across the track's axis)"
    )
    if not math.isfinite(need):
        warning = (
            f"{what} has no width: no grid resolves it around k = 0 and the sum there depends on the grid; "
            "give the ground a (hysteretic) loss factor > 0"
        )
    elif need > cap:
        warning = (
            f"{what} is narrower than the steps over the {2 * need} steps around k = 0 it needs (at most "
            f"n / 4 = {2 * cap} are refined): the sum there depends on the grid; give n >= {8 * need}"
        )
    return {"cells": int(min(need, cap)), "levels": ORIGIN_LEVELS, "warning": warning}


def _subtracted_constants(ground: Ground, f: float, beta: np.ndarray, c: float) -> tuple:
    """``(A, B)`` of the static field that :func:`load_response` sums in closed form at frequency f [Hz]."""
    omega_rows = 2 * np.pi * f - beta * c
    if np.all(omega_rows == omega_rows[0]):
        return static_constants(ground, omega_rows[0])[:2]
    # a moving load: the limit's modulus factor varies with omega = Omega - beta c; the elastic limit
    # (hysteretic: its mean over both signs) is subtracted, the rest left to the sum
    a_sub, b_sub = static_constants(ground, 0.0)[:2]
    if ground.damping == "hysteretic":
        scale = 1.0 / (1.0 + ground.all_layers[0].loss_factor ** 2)
        a_sub, b_sub = a_sub * scale, b_sub * scale
    return a_sub, b_sub


def _remainder(ground: Ground, block: np.ndarray, beta, gamma, db, dg, a_sub, b_sub, surface) -> np.ndarray:
    """The summand of :func:`load_response` (3, nbeta, ngamma) from ``G_iz`` (``block``) on a grid of steps
    (db, dg) whose origin is its node (0, 0), if it has one: there the cell average of A/k stands for a static
    load's infinite value, and on the surface the static field (A, B) is subtracted."""
    block = block.copy()
    ib, ig = np.flatnonzero(beta == 0), np.flatnonzero(gamma == 0)
    cell = _cell_average_inverse_k(db / 2, dg / 2)
    at_origin = ib.size and ig.size
    if at_origin and not np.all(np.isfinite(block[:, ib[0], ig[0]])):
        # static load over a half-space: G_zz ~ A/k at the origin; its cell average replaces inf
        block[:, ib[0], ig[0]] = 0.0
        block[2, ib[0], ig[0]] = elastic_static_constants(ground.base)[0] * cell
    if surface:
        # the static limit of the top material, A/k and B (beta, gamma)/k^2, is summed in closed form: the
        # truncated sum of a 1/k spectrum would leave an error of order 1/sqrt(k_max r)
        kk = np.hypot(beta[:, None], gamma[None, :])
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_k = np.where(kk > 0, 1 / kk, 0.0)
        origin = block[2, ib[0], ig[0]] if at_origin else 0.0
        block[2] -= a_sub * inv_k
        block[0] -= b_sub * beta[:, None] * inv_k**2
        block[1] -= b_sub * gamma[None, :] * inv_k**2
        if at_origin:
            block[2, ib[0], ig[0]] = origin - a_sub * cell  # the cell average of G - A/k at the origin
    return block


def _origin_correction(
    ground, c, a, b, source_depth, depth, db, dg, xs, ys, a_sub, b_sub, surface, cells, levels
) -> np.ndarray:
    """The change (3, nx, ny) to :func:`load_response`'s sum at 0 Hz when the square of ``cells`` steps around
    k = 0 is summed on steps 4 times finer, and its central square (``cells`` fine steps) again, ``levels``
    times: each level replaces the trapezoidal sum on the square by one on a 4 times finer grid (the nodes of
    the coarser are among its own). The trapezoidal sum near a singularity ``F(theta) / k`` is first order in
    the step, so ``levels`` = 5 divides the error the origin leaves by about 1000."""
    corr = np.zeros((3, xs.size, ys.size), dtype=complex)
    idx = np.arange(-4 * cells, 4 * cells + 1)
    hb, hg = db, dg
    for _ in range(levels):
        fb, fg = hb / 4, hg / 4
        beta, gamma = idx * fb, idx * fg
        g = flexibility(ground, beta, gamma, [0.0], source_depth=source_depth, receiver_depth=depth, speed=c).values[
            :, 2, 0
        ]
        spectrum = np.sinc(beta * a / np.pi)[:, None] * np.sinc(gamma * b / np.pi)[None, :]
        fine = _remainder(ground, g, beta, gamma, fb, fg, a_sub, b_sub, surface) * spectrum
        coarse = (
            _remainder(ground, g[:, ::4, ::4], beta[::4], gamma[::4], hb, hg, a_sub, b_sub, surface)
            * spectrum[::4, ::4]
        )
        for vals, (sb, sg), (bb, gg) in ((fine, (fb, fg), (beta, gamma)), (coarse, (-hb, hg), (beta[::4], gamma[::4]))):
            wb = np.ones(bb.size)
            wb[[0, -1]] = 0.5
            wg = np.ones(gg.size)
            wg[[0, -1]] = 0.5
            ex = np.exp(1j * np.outer(xs, bb)) * wb[None, :]
            ey = np.exp(1j * np.outer(gg, ys)) * wg[:, None]
            for comp in range(3):
                corr[comp] += ex @ vals[comp] @ ey * (sb * sg / (4 * np.pi**2))
        hb, hg = fb, fg
    return corr


def load_response(
    ground: Ground,
    frequency,
    *,
    speed=0.0,
    half_length=0.0,
    half_width=0.0,
    source_depth=0.0,
    depth=0.0,
    n=512,
    dbeta=None,
    dgamma=None,
    pad=4,
    x=None,
    offset=None,
) -> xr.Dataset:
    """Displacement of the ground due to a vertical harmonic load, moving or not ([TGV] ``irail = 0``).

    A unit total force, uniform over the rectangle ``|x| <= a``, ``|y| <= b`` of
    half-sides ``half_length`` a and ``half_width`` b (0 for a point load,
    [TGV] ``xlenth``, ``ylenth``) on the plane ``source_depth``, at
    frequency Omega, moving along x at ``speed`` c. The response in the
    frame moving with the load,

    .. math::

        u_i(x, y) = \\frac{1}{4\\pi^2} \\sum_{m,n} G_{iz}(\\beta_m, \\gamma_n, \\Omega - \\beta_m c)\\,
        \\mathrm{sinc}(\\beta_m a)\\, \\mathrm{sinc}(\\gamma_n b)\\, e^{i(\\beta_m x + \\gamma_n y)}\\,
        \\Delta\\beta\\, \\Delta\\gamma,

    with ``beta_m = m dbeta``, ``m = -n/2 ... n/2`` and half weight at both ends
    (the trapezoidal rule; likewise gamma), the grid of the TGV program
    (``dbeta``, ``dgama``). The integrable singularity
    of a static load at ``k = 0`` over a half-space is replaced by its cell
    average. A constant load (0 Hz, moving or not) over a half-space has the
    integrand ``F(theta) / k`` near k = 0, ``F`` a function of the direction
    that peaks along the track's axis near the Rayleigh speed (half-width
    ``sqrt(eta)`` there, :func:`_ridge_width`): the trapezoidal sum is first
    order in the step there, so the square of at least 8 steps (2 / kappa for
    a ridge of half-width kappa) around k = 0 is summed again on steps 4 times
    finer, and its centre again, :data:`ORIGIN_LEVELS` times
    (:func:`_origin_correction`). Default output points: ``x = m dx``,
    ``dx = 2 pi / (pad n dbeta)`` (the program's zero-padded 2048-point
    transform for n = 512, pad = 4), likewise ``offset``; or give ``x`` and
    ``offset``.

    A grid that cannot resolve the case (poles narrower than the step, surface
    waves or the load's spectrum beyond the largest wavenumber, output beyond
    a quarter of the period ``2 pi / dbeta``, a refined square around k = 0
    wider than n / 8 steps) gives a :class:`GridWarning`. So does a constant
    point load near or above the Rayleigh speed (a ridge narrower than
    :data:`RIDGE_WARNING_WIDTH`): its ridge runs along the axis to every k,
    so that its field on the track's axis (offset 0) is singular and at an
    offset y needs wavenumbers up to ``RIDGE_DECAY / (kappa y)``; a
    ``half_length`` > 0 cuts it.

    Returns
    -------
    xarray.Dataset
        ``u``, ``v``, ``w`` [m N-1], complex, dims (``frequency``, ``x``,
        ``offset``); ``x`` is in the moving frame when ``speed > 0``.
    """
    import warnings

    freq = _validate.frequencies("frequency", frequency)
    c = _validate.positive("load_response", "speed", speed, allow_zero=True)
    a = _validate.positive("load_response", "half_length", half_length, allow_zero=True)
    b = _validate.positive("load_response", "half_width", half_width, allow_zero=True)
    if not isinstance(n, (int, np.integer)) or n < 8 or n % 2:
        raise ValueError(f"n must be an even whole number >= 8; got {n!r}")
    db, dg, beta, gamma, ends, xs, ys = _load_grid(ground, freq, c, a, b, n, dbeta, dgamma, pad, x, offset)
    _check_under_point_load(a, b, depth, source_depth, xs, ys)
    problems = _grid_problems(ground, freq, c, a, b, n, db, dg, xs, ys)
    surface = float(source_depth) == 0.0 and float(depth) == 0.0
    # a constant load (0 Hz) over a half-space: G ~ F(theta) / k at the origin, with F sharp across the track's
    # axis near the Rayleigh speed; the cells around the origin are refined (_origin_levels)
    refine = None
    if np.any(freq == 0) and not ground.rigid_base:
        refine = _origin_levels(ground, c, n)
        if refine["warning"]:
            problems.append(refine["warning"])
        problems += _ridge_problems(ground, c, a, n, db, dg, ys)
    if problems:
        warnings.warn("load_response grid: " + "; ".join(problems), GridWarning, stacklevel=2)
    out = _grid_sums(ground, freq, c, a, b, source_depth, depth, beta, gamma, ends, db, dg, xs, ys, surface, refine)
    coords = {"frequency": coord("frequency", freq), "x": coord("x", xs), "offset": coord("offset", ys)}
    names = {
        "u": "displacement along the track",
        "v": "displacement across the track",
        "w": "vertical displacement (down)",
    }
    ds = xr.Dataset(
        {
            key: (("frequency", "x", "offset"), out[i], {"units": "m N-1", "long_name": names[key]})
            for i, key in enumerate(("u", "v", "w"))
        },
        coords=coords,
    )
    ds.attrs.update(dbeta=db, dgamma=dg, n=int(n))
    return stamp(
        ds, ground=ground, speed=c, half_length=a, half_width=b, source_depth=float(source_depth), depth=float(depth)
    )


def _load_grid(ground: Ground, freq, c, a, b, n, dbeta, dgamma, pad, x, offset) -> tuple:
    """The wavenumber grid and the output points of :func:`load_response`: ``(db, dg, beta, gamma, ends, xs,
    ys)``, the steps [rad m-1], the wavenumbers, the trapezoidal end weights and the points x, offset [m]."""
    if x is not None:
        x = _validate.array("load_response.x", x)
    if offset is not None:
        offset = _validate.array("load_response.offset", offset)
    auto_b, auto_g = default_grid(
        ground,
        freq,
        c,
        n=n,
        half_length=a,
        half_width=b,
        extent=None
        if x is None and offset is None
        else max(
            np.abs(np.atleast_1d(x if x is not None else 0.0)).max(),
            np.abs(np.atleast_1d(offset if offset is not None else 0.0)).max(),
            1.0,
        ),
    )
    db = auto_b if dbeta is None else _validate.positive("load_response", "dbeta", dbeta)
    dg = auto_g if dgamma is None else _validate.positive("load_response", "dgamma", dgamma)
    m = np.arange(-n // 2, n // 2 + 1)
    beta, gamma = m * db, m * dg
    # the trapezoidal rule: the two end wavenumbers +-n/2 carry half weight (the program's grid,
    # -n/2 + 1 ... n/2, is the same sum with the two ends folded into one; keeping both makes a
    # stationary field exactly even)
    ends = np.ones(m.size)
    ends[[0, -1]] = 0.5
    out_m = m[1:]
    xs = out_m * 2 * np.pi / (pad * n * db) if x is None else np.atleast_1d(np.asarray(x, dtype=float))
    ys = out_m * 2 * np.pi / (pad * n * dg) if offset is None else np.atleast_1d(np.asarray(offset, dtype=float))
    for name, arr in (("x", xs), ("offset", ys)):
        if arr.ndim != 1 or not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be a 1-D sequence of finite distances [m]")
    return db, dg, beta, gamma, ends, xs, ys


def _check_under_point_load(a, b, depth, source_depth, xs, ys) -> None:
    """Refuse a receiver of :func:`load_response` under a point load on its plane, where the response is
    infinite."""
    on_plane = _validate.number("load_response", "depth", depth) == _validate.number(
        "load_response", "source_depth", source_depth
    )
    if a == 0 and b == 0 and on_plane and np.any(xs == 0) and np.any(ys == 0):
        # the 1/r field of a point load is infinite under it; the truncated sum would give inf (at the surface)
        # or a grid-dependent finite number (below it)
        raise ValueError(
            "load_response: a receiver at x = 0, offset = 0 on the load's plane (depth = source_depth = "
            f"{float(depth):g} m) lies under the point load (half_length = half_width = 0), where the "
            "response of a point load is infinite; give x and offset that avoid (0, 0) (the default "
            "grid includes it), or a half_length or half_width > 0"
        )


def _grid_problems(ground: Ground, freq, c, a, b, n, db, dg, xs, ys) -> list:
    """What the grid of :func:`load_response` cannot resolve: poles narrower than the step, surface waves or
    the load's spectrum beyond the largest wavenumber, a constant load on an elastic ground at or above its
    Rayleigh speed, output points beyond a quarter of the period."""
    eta = ground.min_loss_factor
    c_r = ground.min_rayleigh_speed
    c_max = ground.max_shear_wave_speed
    f_max = np.abs(freq).max()
    k_r = 2 * np.pi * f_max / max(c_r - c, 0.3 * c_r) if c < c_r else 2 * np.pi * f_max / c_r
    problems = []
    if f_max > 0 and min(db, dg) > 0 and max(db, dg) > max(eta, 1e-3) * 2 * np.pi * f_max / (2 * c_max):
        problems.append(f"the step {max(db, dg):.3g} rad/m is wider than the surface-wave poles (loss factor {eta:g})")
    if n // 2 * min(db, dg) < 2 * k_r:
        problems.append(
            f"the largest wavenumber {n // 2 * min(db, dg):.3g} rad/m is below twice the Rayleigh "
            f"wavenumber {k_r:.3g} rad/m"
        )
    if (a > 0 and n // 2 * db * a < 2 * np.pi) or (b > 0 and n // 2 * dg * b < 2 * np.pi):
        problems.append("the load's spectrum is cut before its second zero")
    if eta == 0 and c >= c_r * (1 - 1e-9) and np.any(freq == 0):
        # a constant load on an elastic ground at or above its slowest Rayleigh speed: the surface waves' poles
        # lie on the real axis (the response at c_R is unbounded, above it the vanishing-damping limit needs
        # their residues), so the grid's sum is not a physical value
        problems.append(
            f"a constant load at {c:g} m/s, at or above the elastic ground's Rayleigh speed "
            f"{c_r:.6g} m/s, meets the surface waves' poles on the real axis: the sum depends on the "
            "grid; give the ground a loss factor > 0"
        )
    if np.abs(xs).max() > 2 * np.pi / db / 4 or np.abs(ys).max() > 2 * np.pi / dg / 4:
        problems.append("output points lie beyond a quarter of the period 2 pi / dbeta (aliasing)")
    return problems


def _ridge_problems(ground: Ground, c, a, n, db, dg, ys) -> list:
    """What the grid of :func:`load_response` leaves of a constant point load's ridge near or above the
    Rayleigh speed (:func:`_ridge_width`): its singular field on the track's axis, or too short a sum for
    its decay at the offsets."""
    problems = []
    kappa = _ridge_width(ground, c)
    if c > 0 and a == 0 and kappa < RIDGE_WARNING_WIDTH:
        # near and above the Rayleigh speed the ridge F(theta) / k runs along the track's axis (beta) to
        # every k, narrowing across it like kappa |beta|: across the track at offset y it has decayed by
        # exp(-kappa k |y|), on the axis never (a point load's field is singular there); only a load's length
        # (sinc(beta a), half_length a) cuts it
        y_min = float(np.abs(ys).min())
        k_cut = n // 2 * min(db, dg)
        if y_min == 0:
            problems.append(
                f"a point load at {c:g} m/s, near or above the Rayleigh speed "
                f"{ground.min_rayleigh_speed:.6g} m/s (ridge half-width {kappa:.3g}), has a field "
                "singular on the track's axis (offset 0), where the sum depends on the largest "
                "wavenumber: give half_length > 0 (the ridge is then cut at 4 / half_length), or "
                "offsets off the axis"
            )
        elif k_cut * kappa * y_min < RIDGE_DECAY:
            problems.append(
                f"the ridge of a point load at {c:g} m/s, near or above the Rayleigh speed "
                f"{ground.min_rayleigh_speed:.6g} m/s, decays at offset {y_min:g} m only beyond "
                f"{RIDGE_DECAY / (kappa * y_min):.3g} rad/m, and the sum stops at {k_cut:.3g} rad/m: "
                f"give n * dgamma / 2 and n * dbeta / 2 >= {RIDGE_DECAY / (kappa * y_min):.3g} rad/m "
                "(a larger n), or half_length > 0"
            )
    return problems


def _grid_sums(
    ground: Ground, freq, c, a, b, source_depth, depth, beta, gamma, ends, db, dg, xs, ys, surface, refine
) -> np.ndarray:
    """The sums of :func:`load_response` (3, nf, nx, ny) [m N-1]: the flexibility times the load's spectrum
    on the grid, transformed to the points, with the static field in closed form on the surface and the
    cells around k = 0 refined at 0 Hz (``refine``, :func:`_origin_levels`)."""
    flex = flexibility(ground, beta, gamma, freq, source_depth=source_depth, receiver_depth=depth, speed=c)
    g = flex.values[:, 2]  # (component, frequency, beta, gamma) due to pz
    spectrum = (np.sinc(beta * a / np.pi) * ends)[:, None] * (np.sinc(gamma * b / np.pi) * ends)[None, :]
    ex = np.exp(1j * np.outer(xs, beta))
    ey = np.exp(1j * np.outer(gamma, ys))
    out = np.empty((3, freq.size, xs.size, ys.size), dtype=complex)
    if surface:
        mean_inv_r, mean_x, mean_y = _rectangle_static_fields(xs, ys, a, b)
    for nf, f in enumerate(freq):
        a_sub, b_sub = _subtracted_constants(ground, f, beta, c) if surface else (0.0, 0.0)
        block = _remainder(ground, g[:, nf], beta, gamma, db, dg, a_sub, b_sub, surface)
        closed = np.zeros((3, xs.size, ys.size), dtype=complex)
        if surface:
            closed[2] = a_sub / (2 * np.pi) * mean_inv_r
            closed[0] = 1j * b_sub / (2 * np.pi) * mean_x
            closed[1] = 1j * b_sub / (2 * np.pi) * mean_y
        for comp in range(3):
            out[comp, nf] = ex @ (block[comp] * spectrum) @ ey * (db * dg / (4 * np.pi**2)) + closed[comp]
        if f == 0 and refine is not None:
            out[:, nf] += _origin_correction(
                ground,
                c,
                a,
                b,
                source_depth,
                depth,
                db,
                dg,
                xs,
                ys,
                a_sub,
                b_sub,
                surface,
                refine["cells"],
                refine["levels"],
            )
    return out
