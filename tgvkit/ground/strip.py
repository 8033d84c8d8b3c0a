"""The compliance of the ground under a strip load ([TGV] ``chbar``): the integral over gamma of its
flexibility times the strip's spectrum, at paired rows ``(beta_i, omega_i)`` (:func:`strip_integral`) or
along a track (:func:`strip_compliance`), with the static part of the top material in closed form, its
dynamic terms at large wavenumbers, and the rows' symmetries that :mod:`tgvkit.coupling` shares.

.. math::

    \\tilde H(\\beta, \\omega) = \\frac{1}{2\\pi} \\int G_{zz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\, d\\gamma

(``Q = sinc(gamma b)`` for the vertical strip load of half-width b).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .. import _validate
from .. import constants as C
from .._kernels import coupling as _kc
from .._labels import coord, stamp
from ..damping import modulus_factor
from ..params import Ground
from .green import static_constants
from .layers import damped, kernel_args, wavenumbers
from .quadrature import check_direct_points, row_scales, strip_ends, strip_quadrature
from .tables import checked_table, line_args, line_plan, table_args

__all__ = [
    "STRIP_LOADS",
    "strip_compliance",
    "strip_integral",
    "strip_lined_rows",
    "dynamic_coefficient",
    "second_coefficient",
    "static_error",
    "note_floor",
    "load_code",
    "beta_zero",
    "mirrors",
    "mirror_rows",
    "shear_wavenumber2",
    "STATIC_CHUNK",
    "INTERLEAVE_STRIDE",
]


#: the strip loads the tracks put on the ground, and the kernels' numbering of them
STRIP_LOADS = {"vertical": 0, "lateral": 1, "rocking": 2}


def load_code(load):
    """The kernels' number of a strip load (:data:`STRIP_LOADS`); ValueError for another name."""
    if load not in STRIP_LOADS:
        raise ValueError(f"load must be one of {sorted(STRIP_LOADS)}; got {load!r}")
    return STRIP_LOADS[load]


def _check_cover(table, beta, omega, edges):
    """A given table must reach the largest wavenumber and phase velocity the rows visit (ValueError);
    points below its smallest wavenumber (the rows nearest beta = 0) are evaluated directly."""
    used = edges[:, -1] > 0
    lo, _ = table.wavenumber_range
    # the phase velocity is required of the rows well inside the table's wavenumbers: coverage() leaves the
    # rows below its k_floor to direct evaluation, and the table's grid reaches a little below that floor
    # (its 1 % margin and its rounding to whole ln k steps); the kernel evaluates every point the table does
    # not cover directly (green, strip_remainder), so those rows are exact, not extrapolated
    rows = used & (np.abs(beta) >= 1.25 * lo)
    table.check(
        table.ground,
        np.maximum(np.abs(beta[used]), lo),
        np.hypot(beta[used], edges[used, -1]),
        np.where(rows[used], np.abs(omega[used]), 0.0),
    )


def note_floor(result, ground):
    """Record in ``result.attrs`` the loss factor the coupling gave an elastic ``ground`` (:func:`damped`)."""
    if ground is not None and ground.min_loss_factor < C.LOSS_FACTOR_FLOOR_ELASTIC:
        result.attrs["ground_loss_factor_floor"] = C.LOSS_FACTOR_FLOOR_ELASTIC
    return result


def beta_zero(ground, beta, omega, load, owner, *, all_zero_rows):
    """beta with the rows at beta = 0 moved to :data:`tgvkit.constants.DOPPLER_STAND_IN` (the closed-form static
    part is logarithmic there, the sum finite and smooth in beta); refused where it is infinite: beta = 0 and
    omega = 0 over a half-space (a static line load). ``all_zero_rows``: every beta = 0 row, or only the static
    ones (on a rigid base)."""
    if not isinstance(ground, Ground):
        raise TypeError(f"{owner}: ground must be a Ground; got {type(ground).__name__}")
    zero = (beta == 0) & (load != "rocking")
    static = zero & (omega == 0)
    if static.any() and not ground.rigid_base:
        raise ValueError(
            f"{owner} at beta = 0 and omega = 0 is infinite (the static displacement of a line load on "
            "a half-space grows logarithmically without bound): give beta != 0 or omega != 0"
        )
    move = zero if all_zero_rows else static
    return np.where(move, C.DOPPLER_STAND_IN, beta) if move.any() else beta


def mirrors(beta, omega):
    """Rows that mirror one another, ``(rep, inverse)``: row i shares its ground response with row
    ``rep[inverse[i]]``, the first of those with the same ``(|beta|, |omega|)`` (|beta| to within 4 units in
    the last place: ``(Omega_n - omega) / c`` and ``(Omega_m + omega) / c`` may round apart).

    The ground is symmetric under ``x -> -x`` (the strip compliance, v and w even in beta, u odd) and real
    (the response at ``(-beta, -omega)`` is the conjugate of that at ``(beta, omega)``), so the four rows
    ``(+-beta, +-omega)`` follow from the one at ``(|beta|, |omega|)``: the Doppler rows of a spectrum at f
    and -f meet wherever two excitation frequencies differ by 2 f.
    """
    ab, aw = np.abs(beta), np.abs(omega)
    order = np.lexsort((ab, aw))
    sb, sw = ab[order], aw[order]
    new = np.ones(ab.size, dtype=bool)
    new[1:] = (sw[1:] != sw[:-1]) | (sb[1:] - sb[:-1] > 4 * np.finfo(float).eps * sb[1:])
    inverse = np.empty(ab.size, dtype=np.int64)
    inverse[order] = np.cumsum(new) - 1
    return order[new], inverse


#: rows at a time of :func:`mirror_rows` and of the closed forms of :mod:`tgvkit.coupling` (their temporaries
#: stay a few MB)
STATIC_CHUNK = 2048


def mirror_rows(out, rep, inverse, beta, omega, odd):
    """Fill the rows of ``out`` (components, rows, ...), whose rows ``rep`` hold the response at
    ``(|beta|, |omega|)``, with every row's own (see :func:`mirrors`): copied from its representative,
    conjugated where omega < 0, and the components ``odd`` in beta negated where beta < 0 and omega > 0 or
    beta > 0 and omega < 0. In chunks of rows (a spectrum's arrays are hundreds of MB)."""
    src = rep[inverse]
    copy = np.flatnonzero(src != np.arange(src.size))
    for first in range(0, copy.size, STATIC_CHUNK):
        r = copy[first : first + STATIC_CHUNK]
        out[:, r] = out[:, src[r]]  # (the representatives are read before any row is changed below)
    negative = omega < 0
    flip = (beta < 0) != negative
    for first in range(0, src.size, STATIC_CHUNK):
        r = slice(first, first + STATIC_CHUNK)
        rows = first + np.flatnonzero(negative[r])
        if rows.size:
            block = out[:, rows]
            out[:, rows] = np.conjugate(block, out=block)
        rows = first + np.flatnonzero(flip[r])
        if rows.size:
            for comp in odd:
                out[comp, rows] *= -1


#: the stride of :func:`_interleaved`
INTERLEAVE_STRIDE = 64


def _interleaved(n):
    """A permutation of range(n) taking every INTERLEAVE_STRIDE-th row in turn (rows 0, 64, 128, ..., 1, 65,
    ...): any contiguous block of it samples the whole range."""
    return (
        np.concatenate([np.arange(j, n, INTERLEAVE_STRIDE) for j in range(min(INTERLEAVE_STRIDE, n))])
        if n
        else np.arange(0)
    )


def strip_integral(
    ground: Ground, beta, omega, half_width: float, *, load="vertical", static_only=None, table=None, refinement=1.0
) -> np.ndarray:
    """The strip compliance at paired rows ``(beta_i, omega_i)`` [rad m-1, rad s-1] (the work of
    :func:`strip_compliance`): complex array (n,) [m2 N-1] (rocking: [N-1]).

    Rows where ``static_only`` is True keep only the closed-form static part
    (for wavenumbers where the caller has shown the remainder does not matter;
    not for rocking, which has none). Summed rows that mirror one another,
    ``(+-beta, +-omega)``, are integrated once (the integral is even in beta and
    its conjugate at -omega). Summed rows that share one frequency take
    the flexibility from a line of it (:func:`strip_lined_rows`); the others, with a
    :class:`tgvkit.ground.GroundTable` for the surface, interpolate it from the
    table where it covers the point.
    """
    from scipy.special import iti0k0, k0

    mode = load_code(load)
    beta = np.ascontiguousarray(_validate.array("strip_integral.beta", beta), dtype=float)
    omega = np.ascontiguousarray(_validate.array("strip_integral.omega", omega) * np.ones_like(beta))
    b = _validate.positive("strip_integral", "half_width", half_width)
    beta = np.ascontiguousarray(beta_zero(ground, beta, omega, load, "strip_integral", all_zero_rows=True))
    table = checked_table(table, ground, 0.0)
    loss_factor = ground.min_loss_factor
    ground = damped(ground)
    # the rows that keep only their static part need no quadrature (nor its cost check): remainder 0
    summed = (
        np.ones(beta.size, dtype=bool)
        if static_only is None or load == "rocking"
        else ~np.broadcast_to(np.asarray(static_only, dtype=bool), beta.shape)
    )
    rows = np.flatnonzero(summed)
    if rows.size < beta.size:
        # the static rows' quadratures are not needed, but refused if one would be too costly (a load far
        # faster than the ground's waves, where the static part would not be the whole): their costliest
        # rows, the highest |omega| and |beta|, are checked
        static = np.flatnonzero(~summed)
        probe = np.unique(static[[np.argmax(np.abs(omega[static])), np.argmax(np.abs(beta[static]))]])
        strip_quadrature(ground, beta[probe], omega[probe], b, refinement=refinement)
    a_zz, _, a_rr, a_tt = (np.broadcast_to(c, beta.shape) for c in static_constants(ground, omega))
    out = np.zeros(beta.size, dtype=np.complex128)
    gamma_end = np.zeros(beta.size)
    if rows.size:
        # rows that mirror one another, (+-beta, +-omega), share one integral, at (|beta|, |omega|), conjugate
        # where omega < 0 (mirrors)
        rep, inverse = mirrors(beta[rows], omega[rows])
        summed_rows = rows
        # the kernel shares its rows among the threads in contiguous blocks, and the costly rows (near
        # beta = 0, over the poles) lie together: the rows go in an interleaved order, so that each block
        # holds some of each
        order = _interleaved(rep.size)
        rows = rows[rep[order]]
        b_rows, w_rows = np.abs(beta[rows]), np.abs(omega[rows])
        edges, steps = strip_quadrature(ground, b_rows, w_rows, b, refinement=refinement, graded=mode != 1)
        a_rows = np.zeros((rows.size, 2), dtype=np.complex128)
        c_zz, _, c_rr, c_tt = (np.broadcast_to(c, w_rows.shape) for c in static_constants(ground, w_rows))
        if load == "lateral":
            a_rows[:, 0], a_rows[:, 1] = c_rr, c_tt
        else:
            a_rows[:, 0] = c_zz
        # rows sharing one frequency (the Doppler rows of a spectrum) take G from a line of it
        plan = line_plan(ground, w_rows, np.abs(b_rows), np.hypot(b_rows, edges[:, -1]))
        line = line_args(ground, 0.0, plan)
        tabled = plan[0] < 0
        if table is not None and tabled.any():
            _check_cover(table, b_rows[tabled], w_rows[tabled], edges[tabled])
        if table is None:
            check_direct_points("strip_integral", ground, loss_factor, edges, steps, tabled)
        args, _ = kernel_args(ground)
        part = np.empty(rows.size, dtype=np.complex128)
        _kc.strip_remainder(
            b_rows,
            w_rows,
            b,
            mode,
            a_rows,
            np.ascontiguousarray(edges),
            np.ascontiguousarray(steps),
            *args,
            *table_args(table),
            *line,
            part,
        )
        at_rep, end_rep = np.empty_like(part), np.empty(part.size)
        at_rep[order], end_rep[order] = part, edges[:, -1]
        part = at_rep[inverse]
        out[summed_rows] = np.where(omega[summed_rows] < 0, part.conj(), part)
        gamma_end[summed_rows] = end_rep[inverse]
    if load == "rocking":
        # the tail beyond gamma_max: G_zz ~ A / gamma and |Q|^2 ~ 2 / gamma^2 on average give A / gamma_max^2
        # (1/pi), with the work-equivalent rotation's factor 9 / (4 b^4) (see strip_compliance)
        return 9 / (4 * b**4) * (out + a_zz / (np.pi * gamma_end**2))
    # the static parts in closed form, u = |beta| b: (1/pi) int_0^inf sinc(gamma b) / k d gamma = Phi(u) / (pi u)
    # with Phi(u) = int_0^u K0; the beta^2 / k^3 and gamma^2 / k^3 parts are Phi / u - K0(u) and K0(u)
    u = np.abs(beta) * b
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(u > 0, iti0k0(u)[1] / np.where(u > 0, u, 1.0), np.inf)
        if load == "vertical":
            static = a_zz * ratio / np.pi
            if not summed.all():
                # the rows that keep the static part also keep its first dynamic term, G_zz ~ (A / k) (1 + a
                # k_S^2 / k^2) (dynamic_coefficient), whose strip integral is a k_S^2 A (Phi(u) / u - K0(u)) /
                # (pi beta^2): what is left is O(k_S^4 / beta^4) (static_error)
                kz = np.where(u > 0, k0(np.where(u > 0, u, 1.0)), np.inf)
                first = (
                    dynamic_coefficient(ground)
                    * shear_wavenumber2(ground, omega)
                    * a_zz
                    * (ratio - kz)
                    / (np.pi * beta**2)
                )
                static = np.where(summed | (u == 0), static, static + first)
        else:
            kz = np.where(u > 0, k0(np.where(u > 0, u, 1.0)), np.inf)
            static = np.where(u > 0, (a_rr * kz + a_tt * (ratio - kz)) / np.pi, np.inf)
    # the tail of the remainder beyond gamma_max, O(k_wave^2 / gamma_max^3), is neglected
    return out + static


def dynamic_coefficient(ground: Ground, load="vertical") -> float:
    """The first dynamic term of the strip compliance at large |beta|: ``H / H_static - 1 ~ a k_S^2 / beta^2``.

    From the expansion of the surface flexibility of a half-space of the top
    material for ``k >> k_S`` (``k_S = omega / c_S``),
    ``G_zz = (A / k) (1 + a_zz k_S^2 / k^2 + ...)`` with, for
    ``r = (c_S / c_P)^2``,

    .. math::

        a_{zz} = \\frac{3/2 - 2 r + 3 r^2 / 2}{2 (1 - r)}, \\qquad
        a_{rr} = \\frac{3/2 - r + r^2 / 2}{2 (1 - r)} - \\frac{1}{2}, \\qquad a_{tt} = \\frac{1}{2}

    (the Rayleigh function ``(2 k^2 - k_S^2)^2 - 4 k^2 nu_P nu_S`` and the numerators ``k_S^2 nu_P``,
    ``k_S^2 nu_S`` and, for SH, ``1 / (mu nu_S)``, each to first order in ``k_S^2 / k^2``). ``a_zz`` for the
    vertical strip load; for the lateral one the larger of ``a_rr`` and ``a_tt``, its coefficient where
    ``|beta| b`` is large. ``tests/test_coupling.py`` checks them against the summed strip integrals.
    """
    load_code(load)
    r, rayleigh = _expansion(ground)
    if load == "lateral":
        return max(rayleigh - 0.5, 0.5)
    return rayleigh - 0.5 * r


def _expansion(ground):
    """``(r, b)`` of the top material's expansion at large k: ``r = (c_S / c_P)^2`` and the Rayleigh
    function's ``b = (3/2 - r + r^2/2) / (2 (1 - r))`` (:func:`dynamic_coefficient`, :func:`second_coefficient`)."""
    top = ground.all_layers[0]
    r = (top.shear_wave_speed / top.compression_wave_speed) ** 2
    return r, (1.5 - r + 0.5 * r * r) / (2 * (1 - r))


def shear_wavenumber2(ground, omega):
    """``k_S^2 = omega^2 rho / mu*`` of the top material, its damped shear modulus at omega (complex)."""
    top = ground.all_layers[0]
    factor = modulus_factor(
        top.loss_factor, omega, model=ground.damping, reference_frequency=ground.reference_frequency
    )
    return np.asarray(omega, dtype=float) ** 2 / (top.shear_wave_speed**2 * factor)


def second_coefficient(ground: Ground) -> float:
    """The second dynamic term of the vertical surface flexibility at large k, ``G_zz = (A / k) (1 + a_1 x +
    a_2 x^2 + ...)``, ``x = k_S^2 / k^2``: ``a_2 = b^2 - r b / 2 + (1 - 2 r^2) / 8`` with
    ``b = (3/2 - r + r^2/2) / (2 (1 - r))`` (:func:`dynamic_coefficient`, same expansion one order further)."""
    r, b = _expansion(ground)
    return b * b - 0.5 * r * b + (1 - 2 * r * r) / 8


def static_error(ground: Ground, beta, omega, half_width: float, *, load="vertical") -> np.ndarray:
    """An upper estimate of ``|H / H_static - 1|`` per row: how far the closed-form static part of the strip
    compliance (:func:`strip_integral` with ``static_only``) is from the whole, at paired rows.

    ``STATIC_ERROR_SAFETY a |k_S|^2 / beta^2`` (:func:`dynamic_coefficient`, ``k_S`` the top material's
    damped shear wavenumber at omega; measured ``0.63 (k_R / beta)^2`` on a half-space, 2 times less than
    the estimate, from ``beta = 1.5 k_R`` on), capped at 1; and 1 (the static part is not to be trusted)
    where the layering still shapes the compliance, ``|beta| h_1 < 12`` with ``h_1`` the top layer's
    thickness (:data:`tgvkit.constants.LAYERING_EXTENT`), where the surface-wave poles are,
    ``|beta| <= 1.3 |omega| / c_R,min``, and for the rocking load (which has no closed-form static part).
    """
    beta = np.abs(np.asarray(beta, dtype=float))
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    load_code(load)
    if load == "rocking":
        return np.ones_like(beta)
    ground = damped(ground)
    top = ground.all_layers[0]
    x = np.abs(shear_wavenumber2(ground, omega))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = x / beta**2
        # (the vertical load's static rows keep the first dynamic term: the second is what is left)
        term = abs(second_coefficient(ground)) * x * x if load == "vertical" else dynamic_coefficient(ground, load) * x
        error = np.minimum(C.STATIC_ERROR_SAFETY * term, 1.0)
    thickness = top.thickness if ground.layers else math.inf
    near = (beta * thickness < C.LAYERING_EXTENT) | (beta <= C.POLE_MARGIN * np.abs(omega) / ground.min_rayleigh_speed)
    return np.where(near | ~np.isfinite(error), 1.0, error)


def strip_compliance(
    ground: Ground, wavenumber_x, frequency=0.0, *, half_width, speed=0.0, load="vertical"
) -> xr.DataArray:
    r"""Vertical compliance of the ground under a strip load, on its centre line [m2 N-1] ([TGV] ``chbar``).

    .. math::

        \tilde H(\beta, \omega) = \frac{1}{2\pi} \int G_{zz}(\beta, \gamma, \omega)\,
        \frac{\sin \gamma b}{\gamma b}\, d\gamma

    the displacement on ``y = 0`` due to a unit force per unit length spread
    uniformly over ``|y| <= b``, for fields ``exp(i (omega t + beta x))``; with
    ``speed = c`` each beta is taken at ``omega = Omega - beta c``. The static
    limit of the top material, ``A / k``, is integrated in closed form,

    .. math::

        \frac{A}{\pi b |\beta|} \int_0^{b |\beta|} K_0(t)\, dt,

    (logarithmically infinite at beta = 0), the remainder numerically
    (:func:`strip_quadrature`).

    ``load="lateral"`` gives the same for a uniform lateral traction py and the
    lateral displacement v on the centre line, with ``G_yy = (gamma^2 G_rr +
    beta^2 G_tt) / k^2`` in place of ``G_zz`` ([TGV] ``irail = 2``,
    ``imotion = 2``); its static part, ``(C gamma^2 + D beta^2) / k^3``, is
    ``(C K_0(u) + D (Phi(u) / u - K_0(u))) / pi`` with ``u = b |beta|`` and
    ``Phi(u) = int_0^u K_0``.

    ``load="rocking"`` ([TGV] ``imotion = 5``, the torsional track) is the
    rotation about the track axis per unit moment per unit length [N-1] of
    the rocking pressure ``pz = p y / b`` on ``|y| <= b`` (moment ``2 b^2 p / 3``),
    the rotation taken as the one that does the same work,
    ``theta = (3 / (2 b^3)) int w y dy``:

    .. math::

        \tilde H_\theta = \frac{9}{4 b^4} \frac{1}{2\pi} \int G_{zz}\, |Q(\gamma)|^2\, d\gamma,
        \qquad Q = \frac{-2i (\sin \gamma b - \gamma b \cos \gamma b)}{b \gamma^2},

    finite at beta = 0; for a static half-space there it is
    ``9 (1 - nu) / (4 pi mu b^2)``, 9/8 of a rigid strip footing's rocking
    compliance (an assumed pressure over-estimates the compliance).

    Parameters
    ----------
    ground : Ground
    wavenumber_x : array_like
        beta [rad m-1].
    frequency : float
        Frequency (or load frequency with ``speed``) [Hz].
    half_width : float
        b [m].
    speed : float
        Load speed [m s-1].
    load : {"vertical", "lateral", "rocking"}
        The strip load and the displacement matched to the track.

    Returns
    -------
    xarray.DataArray
        Complex, dims (``wavenumber_x``,); [m2 N-1] (rocking: [N-1]).
    """
    beta = wavenumbers("wavenumber_x", wavenumber_x)
    b = _validate.positive("strip_compliance", "half_width", half_width)
    c = _validate.positive(
        "strip_compliance", "speed", _validate.single("strip_compliance", "speed", speed), allow_zero=True
    )
    f = _validate.single("strip_compliance", "frequency", frequency)
    if not isinstance(ground, Ground):
        raise TypeError(f"ground must be a Ground; got {type(ground).__name__}")
    load_code(load)
    omega = 2 * np.pi * f - beta * c
    zero = beta == 0
    if load != "rocking" and not ground.rigid_base and np.any(zero & (omega == 0)):
        raise ValueError(
            "strip_compliance at beta = 0 and omega = 0 is infinite (the static displacement of a line "
            "load on a half-space grows logarithmically without bound)"
        )
    # at beta = 0 with omega != 0 (or static on a rigid base) the compliance is finite and smooth in beta; the
    # closed-form static part is not: it is evaluated at a wavelength of 60 km instead (beta = 1e-3 rad/m
    # differs by 5e-6; static on a rigid base, 1e-4 rad/m is within 1e-6 of beta -> 0)
    values = strip_integral(ground, np.where(zero & (load != "rocking"), C.DOPPLER_STAND_IN, beta), omega, b, load=load)
    long_name = (
        "rotation per unit moment of a rocking strip load"
        if load == "rocking"
        else f"centre-line {load} compliance under a unit strip load"
    )
    da = xr.DataArray(
        values,
        dims=("wavenumber_x",),
        coords={"wavenumber_x": coord("wavenumber_x", beta)},
        name="strip_compliance",
        attrs={"units": "N-1" if load == "rocking" else "m2 N-1", "long_name": long_name},
    )
    return note_floor(stamp(da, ground=ground, half_width=b, speed=c, frequency=f, load=load), ground)


def strip_lined_rows(ground: Ground, beta, omega, half_width: float, *, refinement=1.0) -> np.ndarray:
    """The rows whose strip integral (:func:`strip_integral`, every row given summed) takes the ground's
    flexibility from a line of their frequency (:func:`line_plan`): those a table need not cover."""
    beta = np.asarray(beta, dtype=float)
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    ground = damped(ground)
    # (rows that mirror one another count once, at (|beta|, |omega|), as there)
    rep, inverse = mirrors(beta, omega)
    beta, omega = np.abs(beta[rep]), np.abs(omega[rep])
    k_wave, h_min, pole_gamma, _ = row_scales(ground, beta, omega, float(half_width))
    end = strip_ends(beta, k_wave, h_min, pole_gamma, float(half_width))[1] * refinement
    return (line_plan(ground, omega, beta, np.hypot(beta, end))[0] >= 0)[inverse]
