"""The track-ground coupling: strip compliances, the transfer from the track's interface force to the ground at
offsets across the track, and the ground table a set of rows needs ([TGV] section 2.3, ``chbar``,
``icouple = 1``).

The track meets the ground on the strip ``|y| <= b``. For fields
``exp(i (omega t + beta x))`` along the track, the ground enters the track
through the strip compliance

.. math::

    \\tilde H(\\beta, \\omega) = \\frac{1}{2\\pi} \\int G_{zz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\, d\\gamma,

the centre-line displacement per unit force per unit length spread over the
strip (``Q = sinc(gamma b)``), and the force per unit length ``F(beta)`` that
the track puts on the ground reaches a point at offset y as

.. math::

    \\tilde u_i(\\beta, y) = \\frac{F(\\beta)}{2\\pi} \\int G_{iz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\,
    e^{i \\gamma y}\\, d\\gamma .

Both integrals over gamma are evaluated here, and this module is the one place
that decides which wavenumbers and phase velocities a ground table
(:func:`tgvkit.ground.tabulate`) must cover for them (:func:`coverage`,
:func:`table_for`). Points a table does not cover are evaluated directly, never
extrapolated.

Quadrature (per row ``(beta_i, omega_i)``, :func:`strip_quadrature`):
3-point Gauss-Legendre panels on segments in gamma: a fine segment near 0 (the static part
``1/sqrt(beta^2 + gamma^2)`` varies on the scale beta), the surface-wave poles
(two points per half-width ``eta |omega| / (2 c_max)``), the layering
(the remainder varies on the scale of the thinnest layer), then the smooth tail.
On the surface the static field of the top material, regularised at small k
(``A / sqrt(k^2 + kappa^2)``, ``kappa = |omega| / c_R``), is subtracted from
the integrand and added back in closed form (:func:`static_transfer`), so the
truncated tail of the gamma integral costs nothing.
"""

from __future__ import annotations

import math
import threading
import warnings

import numpy as np
import scipy.fft
import xarray as xr

from .. import _validate
from .. import constants as C
from .._kernels import coupling as _kc
from .._kernels import table as _kt
from .._labels import coord, stamp
from ..ground import (GridWarning, GroundTable, TableTooLarge, damped, kernel_arrays, phase_velocities, static_constants,
                     tabulate)
from ..params import Ground

__all__ = ["STRIP_LOADS", "strip_compliance", "strip_integral", "strip_quadrature", "transfer_quadrature",
           "ground_transfer", "static_transfer", "dynamic_transfer", "dynamic_constants", "coverage", "table_for", "tables_for", "gamma_reach", "line_step",
           "line_plan", "lined_rows", "strip_lined_rows", "damped", "note_floor", "dynamic_coefficient",
           "second_coefficient", "static_error"]

#: the strip loads the tracks put on the ground, and the kernels' numbering of them
STRIP_LOADS = {"vertical": 0, "lateral": 1, "rocking": 2}

#: offsets spaced uniformly, at least this many, are transformed by FFT over gamma (as the TGV program does)
FFT_MIN_OFFSETS = 16
#: the largest FFT over gamma for one row; rows that would need more are summed on their own segments
FFT_MAX_POINTS = 1 << 16
#: the largest oversampling m of the FFT's gamma range (pi m / dy); 1 is the TGV program's grid
FFT_MAX_OVERSAMPLING = 1


def _load(load):
    if load not in STRIP_LOADS:
        raise ValueError(f"load must be one of {sorted(STRIP_LOADS)}; got {load!r}")
    return STRIP_LOADS[load]


def _table_args(table):
    """The kernels' table arguments: (use_table, values, lnk0, dlnk, ds, v0, kmin, kmax, vmax)."""
    if table is None:
        return (False, np.zeros((5, 4, 4), dtype=np.complex128), 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0)
    lo, hi = table.wavenumber_range
    # the interpolation stencil needs the nodes around a point: three extra nodes at each end (tabulate)
    kmin = math.exp(table.lnk0 + 3 * table.dlnk)
    kmax = math.exp(table.lnk0 + (table.values.shape[1] - 4) * table.dlnk)
    return (True, table.values, table.lnk0, table.dlnk, table.ds, table.v0, kmin, kmax,
            table.v0 * math.sinh((table.values.shape[2] - 4) * table.ds))


def _arrays(ground, depth=0.0):
    a = kernel_arrays(ground, 0.0, depth)
    return (a["h"], a["lam"], a["mu"], a["rho"], a["eta"], a["half_space"], a["damping"], a["omega_ref"]), a["rcv"]


def _ground_table(table, ground, depth):
    if table is None:
        return None
    if not isinstance(table, GroundTable):
        raise TypeError(f"table must be a GroundTable; got {type(table).__name__}")
    if table.ground != ground:
        raise ValueError("the GroundTable was made for another ground")
    if abs(table.receiver_depth - float(depth)) > 1e-9 * max(1.0, float(depth)):
        raise ValueError(f"the GroundTable is for depth {table.receiver_depth} m; {depth} m was asked")
    return table


# --------------------------------------------------------------------------- strip integrals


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
    table.check(table.ground, np.maximum(np.abs(beta[used]), lo), np.hypot(beta[used], edges[used, -1]),
                np.where(rows[used], np.abs(omega[used]), 0.0))


def _row_scales(ground, beta, omega, half_width):
    """Per row: the Rayleigh wavenumber |omega| / c_R,min, the thinnest layer (or b), where the poles end in
    gamma (0 where they lie at k < |beta|, off the gamma axis) and |beta|."""
    k_wave = np.abs(omega) / ground.min_rayleigh_speed
    # the layering's length scale, floored: a layer much thinner than the floor changes the surface response
    # only at k ~ 1 / h, where it is smooth in ln k (the doubling segments), and 1 mm layers would otherwise
    # ask for steps of 5e-5 rad/m out to 12000 rad/m (a strip integral that never ends)
    h_min = max(min([layer.thickness for layer in ground.layers] or [half_width]), C.LAYER_SCALE_FLOOR)
    pole_gamma = np.sqrt(np.maximum((C.POLE_MARGIN * k_wave) ** 2 - beta * beta, 0.0)) * (omega != 0)
    return k_wave, h_min, pole_gamma, np.abs(beta)


def _strip_ends(beta, k_wave, h_min, pole_gamma, b):
    """Per row where the layering's segments end and where the strip integral ends (its largest gamma)."""
    layer_end = np.maximum(pole_gamma, C.STEPS_PER_BETA * np.abs(beta)) + C.LAYERING_EXTENT / h_min
    gamma_max = np.maximum(layer_end, np.sqrt(np.maximum(
        np.maximum(C.STRIP_TAIL_WAVES * k_wave, C.STRIP_TAIL_WIDTHS / b) ** 2 - beta * beta, 0.0)))
    return layer_end, gamma_max


def strip_quadrature(ground: Ground, beta, omega, half_width: float, *, refinement=1.0, graded=False) -> tuple:
    """The gamma segments of the strip integrals per row: ``(edges, steps)``, arrays (n, nseg + 1), (n, nseg).

    Row i integrates over ``[edges[i, s], edges[i, s + 1]]`` with a step of at
    most ``steps[i, s]`` [rad m-1], integrated by 3-point Gauss-Legendre panels
    three steps wide: near 0 (steps of |beta| / 10 out to 2 |beta|), doubling
    segments (steps of a tenth of their start), with the pole step over the
    surface-wave poles (:data:`~tgvkit.constants.POINTS_PER_POLE_HALF_WIDTH`
    points per pole half-width ``eta |omega| / (2 c_max)`` for the smallest
    loss factor, floored at 1e-4), the layering (step ``min(pi / (16 b),
    h_min / 20)`` out to ``12 / h_min`` past the poles and 10 |beta|) and a
    tail to the larger of 6 Rayleigh wavenumbers and ``40 / b``, where the
    remainder of the static part is below 1e-3 of it (the numbers are
    :mod:`tgvkit.constants`). ``refinement`` r divides every step by r and
    extends the tail r times (for convergence checks).

    With ``graded`` (for the P-SV strip integrals of a ground on a half-space)
    the rows where it takes fewer points replace the uniform pole step by
    segments graded geometrically towards each surface-wave pole
    (:func:`_pole_segments`): their cost grows as ``ln(1 / eta)``, not
    ``1 / eta``. These are the rows slower than the half-space's shear wave
    (``|omega| < |beta| c_S``), such as a constant load's below that speed.
    """
    beta = np.asarray(beta, dtype=float)
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    b = float(half_width)
    eta = max(ground.min_loss_factor, C.LOSS_FACTOR_FLOOR_QUADRATURE)
    k_wave, h_min, pole_gamma, abs_beta = _row_scales(ground, beta, omega, b)
    poles_at = None
    if graded and not ground.rigid_base:
        # the uniform pole step's points per row; the grading takes some 100 to 250, and placing its poles
        # costs a dispersion solve per row: only rows that would take more than GRADING_WORTH try it
        uniform = pole_gamma * 2 * C.POINTS_PER_POLE_HALF_WIDTH * ground.max_shear_wave_speed / np.maximum(
            eta * np.abs(omega), 1e-300)
        try_rows = np.flatnonzero(uniform > GRADING_WORTH)
        found = _poles(ground, beta[try_rows], omega[try_rows], eta) if try_rows.size else None
        if found is not None:
            # graded where the uniform pole step would take more points than the grading
            use = np.zeros(beta.size, dtype=bool)
            use[try_rows] = found[2] & (uniform[try_rows] > found[3])
            keep = use[try_rows]
            poles_at = (found[0][keep], found[1][keep], use)
    # (the uniform pole step covers 0 ... pole_gamma; the graded rows have none)
    step_gamma = pole_gamma if poles_at is None else np.where(poles_at[2], 0.0, pole_gamma)
    layer_end, gamma_max = _strip_ends(beta, k_wave, h_min, pole_gamma, b)
    fine = min(2 * np.pi / (C.STEPS_PER_STRIP_PERIOD_FINE * b), h_min / C.STEPS_PER_LAYER)
    smooth = 2 * np.pi / (C.STEPS_PER_STRIP_PERIOD_TAIL * b)
    # (rows whose poles lie at k < |beta| have none on the gamma axis: no pole step there, which matters
    # where omega = Omega - beta c passes through 0 at beta != 0)
    poles = step_gamma > 0
    pole_step = np.where(poles, np.minimum(eta * np.abs(omega) / (2 * C.POINTS_PER_POLE_HALF_WIDTH
                                                                   * ground.max_shear_wave_speed), fine), fine)
    # the layering shapes the remainder only while k h_min < 12; beyond, its scale is k itself, and the
    # step need only follow the strip's sinc (the tail's step)
    layered = abs_beta < C.LAYERING_EXTENT / h_min
    near_step = np.where(beta != 0, np.minimum(abs_beta / C.STEPS_PER_BETA, np.where(layered, fine, smooth)), fine)
    # 0 ... 2 |beta| at |beta| / 10 (and the pole step where the poles are); beyond, out to the layering's end,
    # the remainder varies like 1/gamma: doubling segments with steps of a tenth of their start, and the pole
    # step while they are among the poles
    # (48 doublings reach the layering from |beta| = 1e-12 rad/m: the graded cells next to beta = 0)
    near = np.maximum(C.NEAR_FIELD_EXTENT * abs_beta, 1e-12)
    columns, steps = [np.zeros_like(beta), np.minimum(near, layer_end)], [np.minimum(pole_step, near_step)]
    for _ in range(48):
        start = columns[-1]
        if np.all(start >= layer_end):
            break
        columns.append(np.minimum(2 * start, layer_end))
        step = np.minimum(np.where(np.hypot(beta, start) < C.LAYERING_EXTENT / h_min, fine, smooth),
                          start / C.STEPS_PER_BETA)
        steps.append(np.where(start < step_gamma, np.minimum(step, pole_step), step))
    columns += [layer_end, gamma_max]
    steps += [np.where(layered, fine, smooth), np.full(beta.size, smooth)]
    edges, steps = np.stack(columns, axis=1), np.stack(steps, axis=1)
    if poles_at is not None and poles_at[2].any():
        edges, steps = _pole_segments(edges, steps, *poles_at)
    _check_cost(ground, edges, steps, refinement, beta=beta, omega=omega, half_width=b, pole_step=pole_step,
                fine=fine, h_min=h_min)
    if refinement != 1.0:
        r = _validate.positive("strip_quadrature", "refinement", refinement)
        edges[:, -1] *= r
        steps = steps / r
    return edges, steps


def _check_cost(ground, edges, steps, refinement, *, beta, omega, half_width, pole_step, fine, h_min):
    """Refuse, before any work, strip quadratures that would take more than
    :data:`tgvkit.constants.MAX_STRIP_POINTS` points per row (they would run for hours), with what makes the
    points: the surface-wave poles (a ground of extreme contrast with light damping), a large wavenumber
    (the integral runs out to 10 |beta|), or a wide strip (steps of pi / (16 b))."""
    with np.errstate(divide="ignore", invalid="ignore"):
        per_segment = np.where(np.diff(edges, axis=1) > 0, np.ceil(np.diff(edges, axis=1) / (3 * steps)) * 3, 0)
    if not per_segment.size:
        return
    per_row = per_segment.sum(axis=1) * refinement
    worst = int(np.argmax(per_row))
    points = float(per_row[worst])
    if points <= C.MAX_STRIP_POINTS:
        return
    at = f"at wavenumber_x = {beta[worst]:.6g} rad/m, omega = {omega[worst]:.6g} rad/s, half_width = {half_width:g} m"
    need = (f"would need {points:.3g} quadrature points per wavenumber (limit {C.MAX_STRIP_POINTS:.0e}, "
            "tgvkit.constants.MAX_STRIP_POINTS)")
    # the points spent at the pole step (finer than the layering's), against the rest
    on_poles = float(np.sum(per_segment[worst][steps[worst] <= pole_step[worst] * (1 + 1e-12)])) \
        if pole_step[worst] < fine else 0.0
    if on_poles * refinement > 0.5 * points:
        raise ValueError(
            f"the strip integrals would need {points:.3g} quadrature points per wavenumber (limit "
            f"{C.MAX_STRIP_POINTS:.0e}) {at}, {on_poles * refinement:.3g} of them over the surface-wave poles: "
            f"the slowest Rayleigh speed {ground.min_rayleigh_speed:.3g} m/s against the fastest shear wave "
            f"{ground.max_shear_wave_speed:.3g} m/s, with a loss factor of {ground.min_loss_factor:g}, makes them "
            "too many and too narrow; raise the loss factor or reduce the contrast")
    share = C.MAX_STRIP_POINTS / points
    # what sets the extent of the integral (the points grow in proportion to it at a fixed step)
    ext_beta = C.STEPS_PER_BETA * abs(beta[worst])
    ext_wave = C.STRIP_TAIL_WAVES * abs(omega[worst]) / ground.min_rayleigh_speed
    ext_strip = max(C.STRIP_TAIL_WIDTHS / half_width, C.LAYERING_EXTENT / h_min)
    if ext_wave >= max(ext_beta, ext_strip):
        raise ValueError(
            f"the strip integrals {at} {need}: |omega| is too high for this ground (the integral runs out to 6 "
            f"Rayleigh wavenumbers |omega| / c_R,min = {ext_wave:.3g} rad/m, c_R,min = "
            f"{ground.min_rayleigh_speed:.3g} m/s; at speed c, omega = Omega - beta c); allowed here: |omega| up to "
            f"about {abs(omega[worst]) * share:.3g} rad/s")
    if ext_beta >= ext_strip:
        raise ValueError(
            f"the strip integrals {at} {need}: wavenumber_x = {beta[worst]:.6g} rad/m is too large for half_width "
            f"= {half_width:g} m (the integral runs out to 10 |wavenumber_x| in steps of about 1 / (2 half_width)); "
            f"allowed here: |wavenumber_x| up to about {abs(beta[worst]) * share:.3g} rad/m (|wavenumber_x| * "
            f"half_width up to about {abs(beta[worst]) * share * half_width:.3g})")
    if 2 * np.pi / (C.STEPS_PER_STRIP_PERIOD_FINE * half_width) <= h_min / C.STEPS_PER_LAYER:
        raise ValueError(
            f"the strip integrals {at} {need}: half_width = {half_width:g} m is too wide (steps of "
            f"pi / (16 half_width) = {fine:.3g} rad/m out to gamma = {edges[worst, -1]:.3g} rad/m); allowed here: "
            f"half_width up to about {half_width * share:.3g} m")
    raise ValueError(
        f"the strip integrals {at} {need}: steps of h_min / 20 = {fine:.3g} rad/m with the thinnest layer "
        f"h_min = {h_min:g} m, out to gamma = {edges[worst, -1]:.3g} rad/m")


def _check_direct_points(owner, ground, loss_factor, edges, steps, direct, extra=0.0):
    """Refuse, before any work, a call that would evaluate the ground directly (``direct`` rows: no table or
    line serves them) at more than :data:`tgvkit.constants.MAX_DIRECT_GROUND_POINTS` points, with the count,
    the time it would take and what makes it (``loss_factor`` the ground's own, before the elastic floor)."""
    if not np.any(direct) and not extra:
        return
    with np.errstate(divide="ignore", invalid="ignore"):
        widths = np.diff(edges[direct], axis=1)
        points = float(np.where(widths > 0, np.ceil(widths / (3 * steps[direct])) * 3, 0).sum()) + extra
    limit = C.MAX_DIRECT_GROUND_POINTS
    if points <= limit:
        return
    materials = len(ground.layers) + (0 if ground.rigid_base else 1)
    seconds = points * C.DIRECT_POINT_SECONDS_PER_LAYER * materials
    if loss_factor < C.LOSS_FACTOR_FLOOR_ELASTIC:
        cause = (f"the ground's loss factor {loss_factor:g} is evaluated at the floor {C.LOSS_FACTOR_FLOOR_ELASTIC:g} "
                 "(tg.constants.LOSS_FACTOR_FLOOR_ELASTIC), whose narrow surface-wave peaks need fine steps "
                 "(near its Rayleigh speed, or with an undamped track, on many wavenumbers) and no ground table "
                 "at that loss factor fits in memory")
    else:
        cause = (f"the ground's smallest loss factor {loss_factor:g} makes narrow surface-wave peaks that need "
                 "fine steps on many wavenumbers, with no ground table to serve them")
    raise ValueError(
        f"{owner} would evaluate the ground's flexibility directly at {points:.3g} points on {int(np.sum(direct))} "
        f"wavenumber rows, about {seconds:.0f} s on one core (limit tg.constants.MAX_DIRECT_GROUND_POINTS = "
        f"{limit:.3g}): {cause}. To run it, raise the limit above {points:.2g} (math.inf removes it; the "
        "spectra and ground responses make several such calls, each checked); a loss factor of 0.01 takes "
        "roughly ten times fewer points")


#: most surface-wave modes whose poles :func:`_poles` places per row; rows with more keep the uniform pole step
MAX_GRADED_MODES = 8
#: rows whose uniform pole step takes more points than this try the grading (loss factors below about 0.05)
GRADING_WORTH = 100



def _poles(ground, beta, omega, eta):
    """Where the strip integrand of each row peaks in gamma: ``(gamma_p, width_p, rows, points)``.

    ``gamma_p`` (rows, n) [rad m-1] are the surface-wave poles ``k_m =
    |omega| / c_m`` of the ground's elastic modes (:func:`tgvkit.ground.phase_velocities`)
    near or above ``|beta|`` (NaN where a pole is far from the gamma axis); ``width_p``
    their half-widths in gamma for a half-width ``eta k / 2`` in k (finite
    where a pole meets gamma = 0);
    ``rows`` the rows that can be graded (``0 < |omega| < |beta| c_S`` of the
    half-space, and every pole placed) and ``points`` the quadrature points
    the grading takes there.
    """
    w = np.abs(omega)
    ab = np.abs(beta)
    # only rows whose path k >= |beta| stays below the half-space's shear wave speed: there the integrand's
    # peaks are the modes' poles alone; faster rows also cross the half-space's branch points and the peaks
    # of its leaky modes, and keep the uniform pole step
    rows = (w > 0) & (w < (1 - 1e-6) * ab * ground.base.shear_wave_speed)
    if not rows.any():
        return None
    n_modes = MAX_GRADED_MODES
    c = np.full((beta.size, n_modes), np.nan)
    if rows.any():
        # the modes slower than the row's fastest phase velocity |omega| / |beta| (and those just faster, whose
        # poles lie just off the axis, see below)
        c[rows] = phase_velocities(ground, w[rows] / (2 * np.pi), n_modes,
                                   max_phase_velocity=w[rows] / ab[rows] * math.sqrt(1 + 10 * eta) * 1.001)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = w[:, None] / c
        # the integrand ~ 1 / (gamma^2 - a + i eps), a = k^2 - beta^2, eps = eta k^2: a peak at sqrt(a) of
        # half-width eps / (2 sqrt(a + eps)); a pole just off the axis (-10 eps < a < 0) still shapes it
        # next to gamma = 0, over sqrt(|a| + eps)
        a = k * k - ab[:, None] ** 2
        eps = eta * k * k
        on_axis = np.isfinite(k) & (a > -10 * eps) & rows[:, None]
        gamma = np.where(on_axis, np.sqrt(np.maximum(a, 0.0)), np.nan)
        width = np.where(a > 0, 0.5 * eps / np.sqrt(np.abs(a) + eps), 0.5 * np.sqrt(np.abs(a) + eps))
    # a row with as many modes as were sought may have more poles than were placed
    rows = rows & ~np.isfinite(c[:, n_modes - 1])
    levels = np.where(on_axis, np.ceil(np.log2(np.maximum(np.maximum(gamma, 4 * width) / (0.5 * width), 2.0))),
                      0.0)
    points = np.sum(np.where(on_axis, 9 + 6 * levels, 0.0), axis=1)
    return gamma, width, rows, points


def _pole_segments(edges, steps, gamma, width, rows):
    """Insert segments graded towards the poles ``gamma`` (half-widths ``width``) into the ``rows`` of
    ``(edges, steps)``: break points at ``gamma_p +- D 2^-j`` (``D = max(gamma_p, 4 width_p)``) down to half
    a width, one 3-point panel per segment (a step of a quarter of its distance to the pole) and a step
    of width / 8 over the peak itself."""
    idx = np.flatnonzero(rows)
    sub_e, sub_s = edges[idx], steps[idx]
    gmax = sub_e[:, -1:]
    levels = np.where(np.isfinite(gamma), np.ceil(np.log2(np.maximum(np.maximum(gamma, 4 * width) / (0.5 * width),
                                                                       2.0))), 0.0)
    n_lev = int(levels.max()) + 1 if levels.size else 1
    j = np.arange(n_lev)
    dist = np.maximum(gamma, 4 * width)[..., None] * 0.5 ** j  # (rows, poles, levels)
    valid = np.isfinite(gamma)[..., None] & (j <= levels[..., None])
    points = np.concatenate([np.where(valid, gamma[..., None] - dist, np.nan),
                             np.where(valid, gamma[..., None] + dist, np.nan)], axis=2).reshape(idx.size, -1)
    points = np.where(np.isfinite(points), np.clip(points, 0.0, gmax), np.nan)
    merged = np.sort(np.concatenate([sub_e, points], axis=1), axis=1)  # NaN sort last
    merged = np.where(np.isnan(merged), gmax, merged)
    # the step of the original segment holding each new one, or finer near a pole
    new_steps = np.empty((idx.size, merged.shape[1] - 1))
    _kc.graded_steps(np.ascontiguousarray(sub_e), np.ascontiguousarray(sub_s), np.ascontiguousarray(merged),
                     np.ascontiguousarray(gamma, dtype=float), np.ascontiguousarray(width, dtype=float), new_steps)
    width_out = merged.shape[1]
    out_e = np.repeat(edges[:, -1:], width_out, axis=1)
    out_s = np.repeat(steps[:, -1:], width_out - 1, axis=1)
    rest = np.flatnonzero(~rows)
    out_e[rest, : edges.shape[1]] = edges[rest]
    out_s[rest, : steps.shape[1]] = steps[rest]
    out_e[idx], out_s[idx] = merged, new_steps
    return out_e, out_s


def note_floor(result, ground):
    """Record in ``result.attrs`` the loss factor the coupling gave an elastic ``ground`` (:func:`damped`)."""
    if ground is not None and ground.min_loss_factor < C.LOSS_FACTOR_FLOOR_ELASTIC:
        result.attrs["ground_loss_factor_floor"] = C.LOSS_FACTOR_FLOOR_ELASTIC
    return result


def _beta_zero(ground, beta, omega, load, owner, *, all_zero_rows):
    """beta with the rows at beta = 0 moved to :data:`tgvkit.constants.DOPPLER_STAND_IN` (the closed-form static
    part is logarithmic there, the sum finite and smooth in beta); refused where it is infinite: beta = 0 and
    omega = 0 over a half-space (a static line load). ``all_zero_rows``: every beta = 0 row, or only the static
    ones (on a rigid base)."""
    if not isinstance(ground, Ground):
        raise TypeError(f"{owner}: ground must be a Ground; got {type(ground).__name__}")
    zero = (beta == 0) & (load != "rocking")
    static = zero & (omega == 0)
    if static.any() and not ground.rigid_base:
        raise ValueError(f"{owner} at beta = 0 and omega = 0 is infinite (the static displacement of a line load on "
                         "a half-space grows logarithmically without bound): give beta != 0 or omega != 0")
    move = zero if all_zero_rows else static
    return np.where(move, C.DOPPLER_STAND_IN, beta) if move.any() else beta


def _mirrors(beta, omega):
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


def _mirror_rows(out, rep, inverse, beta, omega, odd):
    """Fill the rows of ``out`` (components, rows, ...), whose rows ``rep`` hold the response at
    ``(|beta|, |omega|)``, with every row's own (see :func:`_mirrors`): copied from its representative,
    conjugated where omega < 0, and the components ``odd`` in beta negated where beta < 0 and omega > 0 or
    beta > 0 and omega < 0. In chunks of rows (a spectrum's arrays are hundreds of MB)."""
    src = rep[inverse]
    copy = np.flatnonzero(src != np.arange(src.size))
    for first in range(0, copy.size, STATIC_CHUNK):
        r = copy[first:first + STATIC_CHUNK]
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
    return np.concatenate([np.arange(j, n, INTERLEAVE_STRIDE) for j in range(min(INTERLEAVE_STRIDE, n))]) \
        if n else np.arange(0)


def strip_integral(ground: Ground, beta, omega, half_width: float, *, load="vertical", static_only=None,
                   table=None, refinement=1.0) -> np.ndarray:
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

    mode = _load(load)
    beta = np.ascontiguousarray(_validate.array("strip_integral.beta", beta), dtype=float)
    omega = np.ascontiguousarray(_validate.array("strip_integral.omega", omega) * np.ones_like(beta))
    b = _validate.positive("strip_integral", "half_width", half_width)
    beta = np.ascontiguousarray(_beta_zero(ground, beta, omega, load, "strip_integral", all_zero_rows=True))
    table = _ground_table(table, ground, 0.0)
    loss_factor = ground.min_loss_factor
    ground = damped(ground)
    # the rows that keep only their static part need no quadrature (nor its cost check): remainder 0
    summed = (np.ones(beta.size, dtype=bool) if static_only is None or load == "rocking"
              else ~np.broadcast_to(np.asarray(static_only, dtype=bool), beta.shape))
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
        # where omega < 0 (_mirrors)
        rep, inverse = _mirrors(beta[rows], omega[rows])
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
        line = _line_args(ground, 0.0, plan)
        tabled = plan[0] < 0
        if table is not None and tabled.any():
            _check_cover(table, b_rows[tabled], w_rows[tabled], edges[tabled])
        if table is None:
            _check_direct_points("strip_integral", ground, loss_factor, edges, steps, tabled)
        args, _ = _arrays(ground)
        part = np.empty(rows.size, dtype=np.complex128)
        _kc.strip_remainder(b_rows, w_rows, b, mode, a_rows, np.ascontiguousarray(edges),
                            np.ascontiguousarray(steps), *args, *_table_args(table), *line, part)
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
                first = dynamic_coefficient(ground) * _shear_wavenumber2(ground, omega) * a_zz * (ratio - kz) / (
                    np.pi * beta**2)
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
    _load(load)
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


def _shear_wavenumber2(ground, omega):
    """``k_S^2 = omega^2 rho / mu*`` of the top material, its damped shear modulus at omega (complex)."""
    from ..damping import modulus_factor

    top = ground.all_layers[0]
    factor = modulus_factor(top.loss_factor, omega, model=ground.damping,
                            reference_frequency=ground.reference_frequency)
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
    _load(load)
    if load == "rocking":
        return np.ones_like(beta)
    ground = damped(ground)
    top = ground.all_layers[0]
    x = np.abs(_shear_wavenumber2(ground, omega))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = x / beta**2
        # (the vertical load's static rows keep the first dynamic term: the second is what is left)
        term = abs(second_coefficient(ground)) * x * x if load == "vertical" else dynamic_coefficient(ground, load) * x
        error = np.minimum(C.STATIC_ERROR_SAFETY * term, 1.0)
    thickness = top.thickness if ground.layers else math.inf
    near = (beta * thickness < C.LAYERING_EXTENT) | (beta <= C.POLE_MARGIN * np.abs(omega) / ground.min_rayleigh_speed)
    return np.where(near | ~np.isfinite(error), 1.0, error)


def strip_compliance(ground: Ground, wavenumber_x, frequency=0.0, *, half_width, speed=0.0,
                     load="vertical") -> xr.DataArray:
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
    from ..ground import wavenumbers

    beta = wavenumbers("wavenumber_x", wavenumber_x)
    b = _validate.positive("strip_compliance", "half_width", half_width)
    c = _validate.positive("strip_compliance", "speed", _validate.single("strip_compliance", "speed", speed),
                           allow_zero=True)
    f = _validate.single("strip_compliance", "frequency", frequency)
    if not isinstance(ground, Ground):
        raise TypeError(f"ground must be a Ground; got {type(ground).__name__}")
    _load(load)
    omega = 2 * np.pi * f - beta * c
    zero = beta == 0
    if load != "rocking" and not ground.rigid_base and np.any(zero & (omega == 0)):
        raise ValueError("strip_compliance at beta = 0 and omega = 0 is infinite (the static displacement of a line "
                         "load on a half-space grows logarithmically without bound)")
    # at beta = 0 with omega != 0 (or static on a rigid base) the compliance is finite and smooth in beta; the
    # closed-form static part is not: it is evaluated at a wavelength of 60 km instead (beta = 1e-3 rad/m
    # differs by 5e-6; static on a rigid base, 1e-4 rad/m is within 1e-6 of beta -> 0)
    values = strip_integral(ground, np.where(zero & (load != "rocking"), C.DOPPLER_STAND_IN, beta), omega, b,
                            load=load)
    long_name = ("rotation per unit moment of a rocking strip load" if load == "rocking"
                 else f"centre-line {load} compliance under a unit strip load")
    da = xr.DataArray(values, dims=("wavenumber_x",), coords={"wavenumber_x": coord("wavenumber_x", beta)},
                      name="strip_compliance",
                      attrs={"units": "N-1" if load == "rocking" else "m2 N-1", "long_name": long_name})
    return note_floor(stamp(da, ground=ground, half_width=b, speed=c, frequency=f, load=load), ground)


# --------------------------------------------------------------------------- transfer to the offsets


def _reach(ground, beta, omega, half_width, depth, subtract, refinement=1.0):
    """The largest gamma of the transfer per row: with the static part subtracted the remainder decays like
    k^-3, and the poles and the layering (12 / h_min past them), 3 Rayleigh wavenumbers and
    ``min(4 |beta|, |beta| + 4 k_wave + 12 / h_min)`` suffice; otherwise the strip's tail (40 / b) and, below the surface, 30 / depth (exp(-30) of the
    surface value)."""
    k_wave, h_min, pole_gamma, abs_beta = _row_scales(ground, beta, omega, half_width)
    layer_end = pole_gamma + C.LAYERING_EXTENT / h_min
    # the remainder ~ k_wave^2 / k^3 for k >> k_wave: out to 4 |beta| it has shed all but 1e-3 of its
    # integral; where |beta| >> k_wave it is small from k = |beta| on, and |beta| + 4 k_wave suffices
    reach = np.maximum(np.maximum(layer_end, C.TRANSFER_TAIL_WAVES * k_wave),
                       np.minimum(C.TRANSFER_TAIL_BETAS * abs_beta,
                                  abs_beta + C.TRANSFER_TAIL_BETAS * k_wave + C.LAYERING_EXTENT / h_min))
    if not subtract:
        edges, _ = strip_quadrature(ground, beta, omega, half_width)
        reach = np.maximum(reach, edges[:, -1])
        if depth > 0:
            reach = np.minimum(reach, np.maximum(C.DEPTH_DECAY / depth, layer_end))
    return reach * refinement


def transfer_quadrature(ground: Ground, beta, omega, half_width: float, offsets, *, depth=0.0,
                        subtract=True, refinement=1.0, graded=False) -> tuple:
    """The gamma segments ``(edges, steps)`` of :func:`ground_transfer` summed exactly at arbitrary offsets.

    Those of :func:`strip_quadrature` (``graded`` as there: the P-SV loads'
    rows slower than the half-space's shear wave graded towards their poles)
    out to the reach (:func:`_reach`), with every step at most
    ``2 pi / (8 max|y|)`` (:data:`tgvkit.constants.STEPS_PER_OFFSET_PERIOD` points per period of
    ``exp(i gamma y)`` at the farthest offset).
    """
    edges, steps = strip_quadrature(ground, beta, omega, half_width, refinement=refinement, graded=graded)
    reach = _reach(ground, beta, omega, half_width, depth, subtract, refinement)
    edges = np.minimum(edges, reach[:, None])
    edges[:, -1] = reach
    y_max = max(float(np.abs(offsets).max()), float(half_width))
    steps = np.minimum(steps, 2 * np.pi / (C.STEPS_PER_OFFSET_PERIOD * y_max * refinement))
    return edges, steps


def _uniform(offsets):
    """(first, step) when the offsets are uniformly spaced and many enough for an FFT, else None."""
    ys = np.asarray(offsets, dtype=float)
    if ys.size < FFT_MIN_OFFSETS:
        return None
    d = np.diff(ys)
    if d[0] <= 0 or not np.allclose(d, d[0], rtol=1e-9, atol=1e-12 * max(1.0, abs(ys).max())):
        return None
    return float(ys[0]), float(d[0])


def _fft_plan(ground, beta, omega, half_width, offsets, depth, subtract, refinement=1.0):
    """Per row: the FFT length N and output spacing delta = dy / m of a uniform gamma grid (step
    2 pi / (N delta)) whose period N delta covers 8 times the largest offset (the TGV program's grid) and
    whose range pi / delta covers the poles, the layering and 3 Rayleigh wavenumbers (m <= FFT_MAX_OVERSAMPLING)."""
    y0, dy = _uniform(offsets)
    y_max = max(abs(y0), abs(y0 + dy * (len(offsets) - 1)), half_width)
    k_wave, h_min, pole_gamma, _ = _row_scales(ground, beta, omega, half_width)
    reach = np.maximum(pole_gamma + C.LAYERING_EXTENT / h_min, C.TRANSFER_TAIL_WAVES * k_wave) * refinement
    if not subtract:
        reach = np.maximum(reach, C.STRIP_TAIL_WIDTHS / half_width)
    m = np.clip(np.ceil(reach * dy / np.pi), 1, FFT_MAX_OVERSAMPLING).astype(int)
    n = 2 ** int(np.ceil(np.log2(max(C.PERIOD_OVER_EXTENT * y_max * refinement / dy, 8))))
    return m, np.full(beta.size, n), dy, y0


def line_step(ground: Ground) -> float:
    """The step in ln k of the lines of one frequency (:func:`line_plan`): a table's
    (:func:`tgvkit.ground.tabulate`), ``eta / (2 TABLE_POINTS_PER_WIDTH)`` for the smallest loss factor eta."""
    return max(damped(ground).min_loss_factor, C.LOSS_FACTOR_FLOOR_TABLE) / (2 * C.TABLE_POINTS_PER_WIDTH)


def line_plan(ground: Ground, omega, k_bottom, k_top) -> tuple:
    """Which rows take the ground's flexibility from a line of their frequency, and the lines.

    Rows sharing one frequency omega (exactly), :data:`tgvkit.constants.LINE_MIN_ROWS` or more, visit
    ``G(k, omega)`` on one line of fixed omega between their smallest and largest wavenumbers
    ``k_bottom``, ``k_top`` [rad m-1]: a 1-D table in ln k at the step :func:`line_step` (three extra
    nodes past each end for the cubic stencil, the ends rounded out to multiples of :data:`LINE_ALIGN`
    steps), evaluated by the ground kernel, serves them all where it has
    at most :data:`tgvkit.constants.LINE_NODES_PER_ROW` nodes per row (and all the lines together within
    :data:`tgvkit.constants.TABLE_MEMORY_LIMIT`, else none is made). Returns ``(row_line, omega_u,
    lnk0, nodes)``: per row the index of its line (-1: none), per line its frequency, first ln k and
    number of nodes.
    """
    omega = np.asarray(omega, dtype=float)
    k_bottom = np.asarray(k_bottom, dtype=float) * np.ones_like(omega)
    k_top = np.asarray(k_top, dtype=float) * np.ones_like(omega)
    row_line = np.full(omega.size, -1, dtype=np.int64)
    empty = (row_line, np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.int64))
    if omega.size < C.LINE_MIN_ROWS:
        return empty
    step = line_step(ground)
    freqs, inverse, counts = np.unique(omega, return_inverse=True, return_counts=True)
    k_lo = np.full(freqs.size, np.inf)
    np.minimum.at(k_lo, inverse, k_bottom)
    k_hi = np.zeros(freqs.size)
    np.maximum.at(k_hi, inverse, k_top)
    ok = (k_lo > 0) & (k_hi >= k_lo) & np.isfinite(k_hi)
    with np.errstate(divide="ignore", invalid="ignore"):
        # (the ends on a lattice of LINE_ALIGN nodes, so that rows of nearly the same range share a line: the
        # line cache of _line_args)
        i_lo = np.where(ok, np.floor((np.log(np.where(ok, k_lo, 1.0)) / step - 3) / LINE_ALIGN) * LINE_ALIGN, 0.0)
        i_hi = np.where(ok, np.ceil((np.log(np.where(ok, k_hi, 1.0)) / step + 4) / LINE_ALIGN) * LINE_ALIGN, np.inf)
        nodes = i_hi - i_lo
    keep = ok & (counts >= C.LINE_MIN_ROWS) & (nodes <= C.LINE_NODES_PER_ROW * counts)
    # (lines that would take more than a table's memory limit are not made: the rows keep the table)
    if not keep.any() or float(nodes[keep].sum()) * _kt.N_TABLE * 16 > C.TABLE_MEMORY_LIMIT:
        return empty
    index = np.cumsum(keep) - 1
    row_line = np.where(keep[inverse], index[inverse], -1).astype(np.int64)
    return row_line, freqs[keep], step * i_lo[keep], nodes[keep].astype(np.int64)


def lined_rows(ground: Ground, beta, omega, reach) -> np.ndarray:
    """The rows whose transfer (:func:`ground_transfer`, out to ``gamma = reach`` per row) takes the
    ground's flexibility from a line of their frequency (:func:`line_plan`), not from a table: those a
    table need not cover (:func:`tgvkit.spectra.table_coverage`). Rows that mirror one another,
    ``(+-beta, +-omega)``, count once, at ``(|beta|, |omega|)``, as there."""
    beta = np.abs(np.asarray(beta, dtype=float))
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    reach = np.asarray(reach, dtype=float) * np.ones_like(beta)
    rep, inverse = _mirrors(beta, omega)
    b = beta[rep]
    return (line_plan(ground, np.abs(omega[rep]), b, np.hypot(b, reach[rep]))[0] >= 0)[inverse]


def strip_lined_rows(ground: Ground, beta, omega, half_width: float, *, refinement=1.0) -> np.ndarray:
    """The rows whose strip integral (:func:`strip_integral`, every row given summed) takes the ground's
    flexibility from a line of their frequency (:func:`line_plan`): those a table need not cover."""
    beta = np.asarray(beta, dtype=float)
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    ground = damped(ground)
    # (rows that mirror one another count once, at (|beta|, |omega|), as there)
    rep, inverse = _mirrors(beta, omega)
    beta, omega = np.abs(beta[rep]), np.abs(omega[rep])
    k_wave, h_min, pole_gamma, _ = _row_scales(ground, beta, omega, float(half_width))
    end = _strip_ends(beta, k_wave, h_min, pole_gamma, float(half_width))[1] * refinement
    return (line_plan(ground, omega, beta, np.hypot(beta, end))[0] >= 0)[inverse]


#: a line's first and last nodes lie on multiples of this many steps (:func:`line_plan`)
LINE_ALIGN = 16
#: the lines evaluated last are kept, per (ground, depth, frequency), up to this many nodes in all (80 bytes
#: each): a study's next call, with other offsets, visits the same lines
LINE_CACHE_NODES = 1 << 19
_line_cache: dict = {}
_line_lock = threading.Lock()


def _line_args(ground, depth, plan):
    """The kernels' line arguments (row_line, lines, start, lnk0, step, nodes) for a :func:`line_plan`:
    the lines evaluated by the ground kernel, or taken from those evaluated last and extended where the plan
    reaches further (the lines then may reach beyond the plan's ranges)."""
    row_line, freqs, lnk0, nodes = plan
    step = line_step(ground)
    lo = np.rint(lnk0 / step).astype(np.int64)
    hi = lo + nodes
    keys = [(ground, float(depth), step, f) for f in freqs.tolist()]
    with _line_lock:
        have = [_line_cache.pop(key, None) for key in keys]
    pieces = []  # (line, first node, count, before the cached part)
    for u, old in enumerate(have):
        if old is None:
            pieces.append((u, int(lo[u]), int(hi[u] - lo[u]), True))
            continue
        c_lo, values = old
        c_hi = c_lo + values.shape[1]
        lo[u], hi[u] = min(lo[u], c_lo), max(hi[u], c_hi)
        if lo[u] < c_lo:
            pieces.append((u, int(lo[u]), int(c_lo - lo[u]), True))
        if hi[u] > c_hi:
            pieces.append((u, int(c_hi), int(hi[u] - c_hi), False))
    if pieces:
        counts = np.array([p[2] for p in pieces], dtype=np.int64)
        first = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
        owner = np.repeat(np.arange(len(pieces)), counts).astype(np.int64)
        built = np.empty((_kt.N_TABLE, int(counts.sum())), dtype=np.complex128)
        a = kernel_arrays(damped(ground), 0.0, depth)
        _kt.build_lines(np.array([freqs[p[0]] for p in pieces]), step * np.array([float(p[1]) for p in pieces]),
                        step, first, owner, a["h"], a["lam"], a["mu"], a["rho"], a["eta"], a["half_space"],
                        a["damping"], a["omega_ref"], a["rcv"], built)
        for (u, _, count, below), f0 in zip(pieces, first.tolist()):
            part = built[:, f0:f0 + count]
            if have[u] is None:
                have[u] = (int(lo[u]), part)
            else:
                c_lo, values = have[u]
                have[u] = (int(lo[u]), np.concatenate([part, values], axis=1)) if below else \
                    (c_lo, np.concatenate([values, part], axis=1))
    with _line_lock:
        for key, line in zip(keys, have):
            _line_cache[key] = line  # the most recent last
        cached = sum(line[1].shape[1] for line in _line_cache.values())
        while cached > LINE_CACHE_NODES and len(_line_cache) > len(keys):
            cached -= _line_cache.pop(next(iter(_line_cache)))[1].shape[1]
    nodes = (hi - lo).astype(np.int64)
    start = np.concatenate([[0], np.cumsum(nodes)[:-1]]).astype(np.int64) if nodes.size else np.zeros(0, np.int64)
    lines = (np.concatenate([line[1] for line in have], axis=1) if have
             else np.zeros((_kt.N_TABLE, 1), dtype=np.complex128))
    return row_line, np.ascontiguousarray(lines), start, step * lo.astype(float), step, nodes


def ground_transfer(ground: Ground, beta, omega, offsets, *, half_width: float, load="vertical", depth=0.0,
                    table=None, method="auto", gamma_grid=None, refinement=1.0) -> dict:
    """The ground's displacement at offsets y per unit strip force per unit length, at paired rows
    ``(beta_i, omega_i)``: ``{"u", "v", "w"}`` complex arrays (n, n_offset) [m N-1 per rad m-1 ... the
    transform along x of a displacement per unit force per unit length].

    .. math:: \\tilde u_i(\\beta, y) = \\frac{1}{2\\pi} \\int G_{iz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\,
        e^{i \\gamma y}\\, d\\gamma

    (``G_iy`` for the lateral strip load). On the surface for a vertical load
    the regularised static field of the top material is summed in closed form
    (:func:`static_transfer`) and only the remainder numerically.

    ``method``: ``"direct"`` sums each row on its own segments
    (:func:`transfer_quadrature`) exactly at every offset; ``"fft"`` (offsets
    uniformly spaced) samples a uniform gamma grid per row (:func:`_fft_plan`)
    and transforms it by FFT, as the TGV program does (offsets from y = 0 by
    the cosine and sine transforms of the gamma > 0 half, of half the length);
    ``"auto"`` takes the FFT for 16 or more uniformly spaced offsets. Rows
    that mirror one another, ``(+-beta, +-omega)``, are computed once, at
    ``(|beta|, |omega|)``: u is odd in beta, v and w even, and the response at
    -omega the conjugate (the Doppler rows of a spectrum at f and -f meet
    wherever two excitation frequencies differ by 2 f). Rows
    sharing one frequency take G from a line of it (:func:`line_plan`), the
    others from ``table`` where it covers the point, else from the kernel. ``gamma_grid = (dgamma, n)``
    imposes the midpoint rule on n points each side of 0 with step dgamma
    [rad m-1] instead (direct sums). ``refinement`` r divides the steps by r
    and extends the ranges r times (for convergence checks).
    """
    mode = _load(load)
    beta = np.ascontiguousarray(_validate.array("ground_transfer.beta", beta), dtype=float)
    omega = np.ascontiguousarray(_validate.array("ground_transfer.omega", omega) * np.ones_like(beta))
    ys = np.ascontiguousarray(_validate.array("ground_transfer.offsets", offsets))
    b = _validate.positive("ground_transfer", "half_width", half_width)
    beta = np.ascontiguousarray(_beta_zero(ground, beta, omega, load, "ground_transfer", all_zero_rows=False))
    table = _ground_table(table, ground, depth)
    loss_factor = ground.min_loss_factor
    ground = damped(ground)
    # rows that mirror one another, (+-beta, +-omega), are computed once, at (|beta|, |omega|) (_mirrors)
    rep, inverse = _mirrors(beta, omega)
    signed = beta, omega
    beta, omega = np.abs(beta), np.abs(omega)
    computed = np.zeros(beta.size, dtype=bool)
    computed[rep] = True
    subtract = mode == 0 and float(depth) == 0.0
    args, rcv = _arrays(ground, depth)
    kappa2 = np.ascontiguousarray((omega / ground.min_rayleigh_speed) ** 2)
    if subtract:
        a_top, b_top = (np.ascontiguousarray(np.broadcast_to(c, beta.shape).astype(complex))
                        for c in static_constants(ground, omega)[:2])
        c_top, d_top = (np.ascontiguousarray(c) for c in dynamic_constants(ground, omega, a_top, kappa2))
    else:
        a_top = b_top = c_top = d_top = np.zeros(beta.size, dtype=complex)
    if method not in ("auto", "direct", "fft"):
        raise ValueError(f"method must be 'auto', 'direct' or 'fft'; got {method!r}")
    uniform = _uniform(ys)
    if method == "fft" and uniform is None:
        raise ValueError(f"method='fft' needs {FFT_MIN_OFFSETS} or more uniformly spaced offsets")
    out = np.zeros((3, beta.size, ys.size), dtype=complex)
    # rows evanescent at every offset: the integrand is analytic in |Im gamma| < d = |beta| - 1.3 k_wave and
    # the strip's transform grows like exp(b |Im gamma|), so the transform at y is of order
    # exp(-d (|y| - b)); below exp(-30) it is left out (the closed form of the static part still comes in)
    y_min = max(float(np.abs(ys).min()) - b, 0.0)
    decay = (np.abs(beta) - C.POLE_MARGIN * np.abs(omega) / ground.min_rayleigh_speed) * y_min / max(refinement, 1.0)
    direct = (decay < C.EVANESCENT) & computed
    if gamma_grid is not None:
        dg, ng = gamma_grid
        dg = _validate.positive("ground_transfer", "dgamma", dg)
        if isinstance(ng, bool) or not isinstance(ng, (int, np.integer)) or ng < 1:
            raise ValueError(f"n_gamma must be a whole number >= 1; got {ng!r}")
        method = "direct"
    fft_groups = []
    k_bottom = np.abs(beta)
    k_top = np.zeros(beta.size)
    if method != "direct" and uniform is not None:
        m, n, dy, y0 = _fft_plan(ground, beta, omega, b, ys, depth, subtract, refinement)
        fits = (m * n <= FFT_MAX_POINTS) & direct
        direct = direct & ~fits
        for mm, nn in sorted(set(zip(m[fits].tolist(), n[fits].tolist()))):
            rows = np.flatnonzero(fits & (m == mm) & (n == nn))
            dgamma = 2 * np.pi * mm / (mm * nn * dy)
            k_bottom[rows] = np.hypot(beta[rows], 0.5 * dgamma)
            k_top[rows] = np.hypot(beta[rows], (mm * nn / 2) * dgamma)
            fft_groups.append((rows, mm, nn))
    rows_direct = np.flatnonzero(direct)
    if rows_direct.size:
        if gamma_grid is None:
            # (graded towards the poles as the strip integrals are: on an elastic ground, floored at a loss factor
            # of 1e-3, the uniform pole step took 1e4 points per row at the Rayleigh speed)
            edges, steps = transfer_quadrature(ground, beta[rows_direct], omega[rows_direct], b, ys, depth=depth,
                                               subtract=subtract, refinement=refinement, graded=mode != 1)
        else:
            edges = np.tile([0.0, ng * dg], (rows_direct.size, 1))
            steps = np.full((rows_direct.size, 1), dg)
        k_top[rows_direct] = np.hypot(beta[rows_direct], edges[:, -1])
        # the first Gauss-Legendre node of the first segment (the smallest k, where beta is the stand-in 1e-4)
        width = edges[:, 1] - edges[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            panel = np.where(width > 0, width / np.ceil(width / (3 * steps[:, 0])), 0.0)
        k_bottom[rows_direct] = np.hypot(beta[rows_direct], edges[:, 0] + 0.5 * (1 - math.sqrt(0.6)) * panel)
    # rows of one frequency (the Doppler rows of every excitation at a spectral frequency) share a line of G
    lined = (k_top > 0) & (k_bottom > 0)
    plan = line_plan(ground, omega[lined], k_bottom[lined], k_top[lined])
    _, lines, start, lnk0, step, nodes = _line_args(ground, depth, plan)
    row_line = np.full(beta.size, -1, dtype=np.int64)  # the plan's map, over every row
    row_line[lined] = plan[0]
    tab = _table_args(table)
    line = (np.ascontiguousarray(row_line), lines, start, lnk0, step, nodes)
    if table is None:
        # the FFT rows sample half their grid (gamma > 0) each, unless a line serves them
        fft_points = float(sum(np.sum(row_line[rows] < 0) * mm * nn / 2 for rows, mm, nn in fft_groups))
        if rows_direct.size:
            _check_direct_points("ground_transfer", ground, loss_factor, edges, steps, row_line[rows_direct] < 0,
                                 fft_points)
        else:
            _check_direct_points("ground_transfer", ground, loss_factor, np.zeros((0, 2)), np.ones((0, 1)),
                                 np.zeros(0, dtype=bool), fft_points)
    for rows, mm, nn in fft_groups:
        _fft_rows(rows, mm, nn, dy, y0, np.rint((ys - y0) / dy).astype(int), beta, omega, mode, b, subtract, a_top,
                  b_top, c_top, d_top, kappa2, args, rcv, tab, line, out)
    if rows_direct.size:
        rows = rows_direct
        part = np.empty((3, rows.size, ys.size), dtype=complex)
        _kc.transfer_rows(np.ascontiguousarray(beta[rows]), np.ascontiguousarray(omega[rows]),
                          np.ascontiguousarray(edges), np.ascontiguousarray(steps), ys, mode, b, subtract,
                          a_top[rows], b_top[rows], c_top[rows], d_top[rows], kappa2[rows], *args, rcv, *tab,
                          np.ascontiguousarray(row_line[rows]), lines, start, lnk0, step, nodes, part)
        out[:, rows] = part
    if subtract:
        _add_static(out, beta, np.sqrt(beta**2 + kappa2), ys, b, a_top, b_top, (c_top, d_top), rows=rep)
    _mirror_rows(out, rep, inverse, *signed, odd=(0,))  # (u is odd in beta)
    return {"u": out[0], "v": out[1], "w": out[2]}


def _fft_rows(rows, m, n, dy, y0, index, beta, omega, mode, b, subtract, a_top, b_top, c_top, d_top, kappa2, args, rcv,
              tab, line, out):
    """The FFT path of :func:`ground_transfer` for rows sharing one (m, N): in chunks of rows."""
    size = m * n
    delta = dy / m
    dgamma = 2 * np.pi / (size * delta)
    half = size // 2
    p = index * m
    row_line, lines, start, lnk0, step, nodes = line
    # chunks of 2**17 gamma points per component (2 MB)
    chunk = max(1, int(2**17 // size))
    scale = dgamma / (2 * np.pi)
    if y0 == 0.0:
        chunk = 2 * chunk  # (half the points per row)
        # offsets from the centre line: each component even or odd in gamma, so that the sum over both signs
        # is a cosine or a sine transform of the gamma > 0 half, sum_j F_j 2 cos(pi p (2j + 1) / N) (DCT-II)
        # or 2i sin(...) (DST-II, shifted by one), of half the FFT's length
        full = np.empty((3, min(chunk, rows.size), half), dtype=complex)
        odd = [_kc.parity(mode, comp) < 0 for comp in range(3)]
        for first in range(0, rows.size, chunk):
            r = rows[first:first + chunk]
            buf = full[:, :r.size]
            _kc.transfer_line(np.ascontiguousarray(beta[r]), np.ascontiguousarray(omega[r]), dgamma, half, mode, b,
                              subtract, a_top[r], b_top[r], c_top[r], d_top[r], kappa2[r], *args, rcv, *tab,
                              np.ascontiguousarray(row_line[r]), lines, start, lnk0, step, nodes, np.ones(1, complex),
                              False, buf)
            for comp in range(3):
                if odd[comp]:
                    spec = scipy.fft.dst(buf[comp], type=2, axis=1, workers=-1)
                    vals = np.where(p > 0, 1j * spec[:, np.maximum(p - 1, 0)], 0.0)
                else:
                    vals = scipy.fft.dct(buf[comp], type=2, axis=1, workers=-1)[:, p]
                out[comp, r] = vals * scale
        return
    # gamma_j = (j + 1/2) dgamma, j = -N/2 ... N/2 - 1; y_p = y0 + p delta:
    # sum_j F_j exp(i gamma_j y_p) = exp(i dgamma y_p / 2) sum_j [F_j exp(i j dgamma y0)] exp(2 pi i j p / N)
    j = np.arange(-half, half)
    shift = np.exp(1j * j * dgamma * y0)
    phase = np.exp(0.5j * dgamma * (y0 + p * delta)) * (size * scale)
    full = np.empty((3, min(chunk, rows.size), size), dtype=complex)
    for first in range(0, rows.size, chunk):
        r = rows[first:first + chunk]
        buf = full[:, :r.size]
        # numpy's ifft sums exp(+2 pi i j p / N) / N over j = 0 ... N-1: j >= 0 first, then j < 0
        _kc.transfer_line(np.ascontiguousarray(beta[r]), np.ascontiguousarray(omega[r]), dgamma, half, mode, b,
                          subtract, a_top[r], b_top[r], c_top[r], d_top[r], kappa2[r], *args, rcv, *tab, np.ascontiguousarray(row_line[r]),
                          lines, start, lnk0, step, nodes, shift, True, buf)
        spec = scipy.fft.ifft(buf, axis=2, overwrite_x=True, workers=-1)
        out[:, r] = spec[:, :, p % size] * phase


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
    _add_static(out, beta, a, np.asarray(offsets, dtype=float), float(half_width), ones, ones)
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
    _add_static(out, np.zeros(a.size), a, y, b, zeros, zeros, (ones, zeros))
    first = out[2].copy()
    out[:] = 0.0
    _add_static(out, np.zeros(a.size), a, y, b, zeros, zeros, (zeros, ones))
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
    x = _shear_wavenumber2(ground, np.asarray(omega, dtype=float))
    a1, a2 = dynamic_coefficient(ground, "vertical"), second_coefficient(ground)
    a_top = np.asarray(a_top)
    k2 = np.asarray(kappa2)
    shape = np.ones(np.shape(a_top))
    c = (a_top * (a1 * x + 0.5 * k2)).astype(complex) * shape
    d = (a_top * (a2 * x * x + 1.5 * a1 * x * k2 + 0.375 * k2 * k2)).astype(complex) * shape
    return c, d


#: rows of :func:`_add_static` at a time (its temporaries stay a few MB)
STATIC_CHUNK = 2048


def _add_static(out, beta, a, y, b, a_top, b_top, dynamic=None, rows=None):
    """``out[2] += a_top w + c_top w_1 + d_top w_2``, ``out[:2] += b_top (u, v)`` with (u, v, w) the closed
    forms of :func:`static_transfer` and (w_1, w_2) those of :func:`dynamic_transfer` per row (the rows
    ``rows``, default all; ``dynamic = (c_top, d_top)`` or None), in chunks of rows."""
    from scipy.special import iti0k0, k0, k1

    every = np.arange(a.size) if rows is None else np.asarray(rows)
    for first in range(0, every.size, STATIC_CHUNK):
        r = every[first:first + STATIC_CHUNK]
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


# --------------------------------------------------------------------------- ground tables


def coverage(ground: Ground, beta, omega, half_width: float, *, static_only=None, reach=None,
             k_floor=0.0, refinement=1.0) -> tuple:
    """The wavenumbers and phase velocities the strip integrals (and, with ``reach``, the transfer out to
    that gamma) of the rows ``(beta_i, omega_i)`` visit: ``(k_min, k_max, v_max)``.

    Rows where ``static_only`` is True need no table for the strip integral.
    Wavenumbers below ``k_floor`` are left out (they are evaluated directly: a
    few points of the rows nearest beta = 0), and the phase velocities are
    those of ``k >= max(|beta|, k_floor)``.
    """
    beta = np.asarray(beta, dtype=float)
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    rows = np.ones(beta.size, dtype=bool) if static_only is None else ~np.asarray(static_only, dtype=bool)
    k_lo, k_hi, v_hi = math.inf, 0.0, 0.0
    if rows.any():
        bb, ww = beta[rows], omega[rows]
        # the strip quadrature's last edge (strip_quadrature's edges[:, -1]), without its segments
        k_wave, h_min, pole_gamma, _ = _row_scales(ground, bb, ww, float(half_width))
        end = _strip_ends(bb, k_wave, h_min, pole_gamma, float(half_width))[1] * refinement
        k_base = np.maximum(np.abs(bb), k_floor)
        k_lo = float(k_base.min())
        k_hi = float(np.hypot(bb, end).max())
        v_hi = float((np.abs(ww) / k_base).max())
    if reach is not None:
        k_base = np.maximum(np.abs(beta), k_floor)
        k_lo = min(k_lo, float(k_base.min()))
        k_hi = max(k_hi, float(np.hypot(np.abs(beta).max(), reach)))
        v_hi = max(v_hi, float((np.abs(omega) / k_base).max()))
    return k_lo, k_hi, v_hi


def table_for(ground: Ground, *ranges, depth=0.0, points_per_width=C.TABLE_POINTS_PER_WIDTH):
    """One :class:`tgvkit.ground.GroundTable` covering every ``(k_min, k_max, v_max)`` of ``ranges``
    (from :func:`coverage`), with a margin of 1 %, at ``depth``; ``None`` (with a GridWarning) when it would
    exceed :data:`tgvkit.constants.TABLE_MEMORY_LIMIT` (an elastic or very lightly damped ground), so that
    the callers evaluate the ground directly. See :func:`tables_for` for ranges that may be empty."""
    if not ranges:
        raise ValueError("table_for needs at least one (k_min, k_max, v_max) range (from tgvkit.coupling.coverage or "
                         "tgvkit.track.table_coverage); got none")
    k_lo = min(r[0] for r in ranges)
    k_hi = max(r[1] for r in ranges)
    v_hi = max(r[2] for r in ranges)
    if not (0 < k_lo < k_hi < math.inf):
        raise ValueError(f"table_for: no wavenumber range to cover ({k_lo!r} ... {k_hi!r} rad/m)")
    try:
        return tabulate(ground, wavenumber_range=(0.99 * k_lo, 1.01 * k_hi),
                        max_phase_velocity=1.01 * max(v_hi, 1.0), receiver_depth=depth,
                        points_per_width=points_per_width)
    except TableTooLarge as err:
        warnings.warn(f"{err}: evaluating the ground directly instead", GridWarning, stacklevel=3)
        return None


def tables_for(ground: Ground, *ranges, depth=0.0):
    """:func:`table_for` of the ranges that are not empty (``(inf, 0, 0)``: rows that need no table, from
    :func:`coverage` or :func:`tgvkit.spectra.table_coverage`), or None when all are."""
    ranges = [r for r in ranges if r[0] <= r[1]]
    return table_for(ground, *ranges, depth=depth) if ranges else None


def gamma_reach(ground: Ground, beta, omega, half_width: float, *, depth=0.0, load="vertical",
                refinement=1.0) -> np.ndarray:
    """The largest gamma [rad m-1] :func:`ground_transfer` visits per row (for :func:`coverage`)."""
    return _reach(ground, np.asarray(beta, dtype=float), np.asarray(omega, dtype=float) * np.ones(np.shape(beta)),
                  half_width, depth, _load(load) == 0 and float(depth) == 0.0, refinement)
