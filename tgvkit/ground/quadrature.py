"""The quadrature in gamma of the strip integrals ([TGV] ``chbar``): the segments and steps per row
``(beta_i, omega_i)`` (:func:`strip_quadrature`), graded towards the surface-wave poles where that is
cheaper, and the checks that refuse, before any work, quadratures or direct evaluations too costly to run.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _validate
from .. import constants as C
from .._kernels import coupling as _kc
from ..params import Ground
from .modes import phase_velocities

__all__ = ["strip_quadrature", "row_scales", "strip_ends", "check_direct_points", "MAX_GRADED_MODES", "GRADING_WORTH"]


def row_scales(ground, beta, omega, half_width):
    """Per row: the Rayleigh wavenumber |omega| / c_R,min, the thinnest layer (or b), where the poles end in
    gamma (0 where they lie at k < |beta|, off the gamma axis) and |beta|."""
    k_wave = np.abs(omega) / ground.min_rayleigh_speed
    # the layering's length scale, floored: a layer much thinner than the floor changes the surface response
    # only at k ~ 1 / h, where it is smooth in ln k (the doubling segments), and 1 mm layers would otherwise
    # ask for steps of 5e-5 rad/m out to 12000 rad/m (a strip integral that never ends)
    h_min = max(min([layer.thickness for layer in ground.layers] or [half_width]), C.LAYER_SCALE_FLOOR)
    pole_gamma = np.sqrt(np.maximum((C.POLE_MARGIN * k_wave) ** 2 - beta * beta, 0.0)) * (omega != 0)
    return k_wave, h_min, pole_gamma, np.abs(beta)


def layering_step(h_min):
    """The gamma step over the layering [rad m-1] for the thinnest layer ``h_min`` [m] (floored,
    :func:`row_scales`): ``h_min / 20`` for a layer of 1 m or more, ``1 / (20 h_min)`` for a thinner one.

    A layer of thickness h shapes the integrand beyond the poles through ``exp(-2 nu h)``, ``nu ~ k``: on the
    scale ``1 / (2 h)`` in k, which ``1 / (20 h)`` resolves with ten steps. ``h / 20`` (a length taken for a
    wavenumber) shrank with the layer where that scale grows: a 0.25 m layer took steps of 0.0125 rad/m out
    to 12 / h = 48 rad/m, some 4000 points per row against 60 for a 2 m layer, to resolve nothing finer than
    the strip's sinc (its step, ``2 pi / (32 b)``, is then the smaller). Layers of 1 m and more keep
    ``h / 20``, their step before, so that their results do not change."""
    return max(h_min, 1.0 / h_min) / C.STEPS_PER_LAYER


def strip_ends(beta, k_wave, h_min, pole_gamma, b):
    """Per row where the layering's segments end and where the strip integral ends (its largest gamma)."""
    layer_end = np.maximum(pole_gamma, C.STEPS_PER_BETA * np.abs(beta)) + C.LAYERING_EXTENT / h_min
    gamma_max = np.maximum(
        layer_end,
        np.sqrt(np.maximum(np.maximum(C.STRIP_TAIL_WAVES * k_wave, C.STRIP_TAIL_WIDTHS / b) ** 2 - beta * beta, 0.0)),
    )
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
    layering_step(h_min))`` out to ``12 / h_min`` past the poles and 10 |beta|) and a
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
    k_wave, h_min, pole_gamma, abs_beta = row_scales(ground, beta, omega, b)
    poles_at = None
    if graded and not ground.rigid_base:
        # the uniform pole step's points per row; the grading takes some 100 to 250, and placing its poles
        # costs a dispersion solve per row: only rows that would take more than GRADING_WORTH try it
        uniform = (
            pole_gamma
            * 2
            * C.POINTS_PER_POLE_HALF_WIDTH
            * ground.max_shear_wave_speed
            / np.maximum(eta * np.abs(omega), 1e-300)
        )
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
    layer_end, gamma_max = strip_ends(beta, k_wave, h_min, pole_gamma, b)
    fine = min(2 * np.pi / (C.STEPS_PER_STRIP_PERIOD_FINE * b), layering_step(h_min))
    smooth = 2 * np.pi / (C.STEPS_PER_STRIP_PERIOD_TAIL * b)
    # (rows whose poles lie at k < |beta| have none on the gamma axis: no pole step there, which matters
    # where omega = Omega - beta c passes through 0 at beta != 0)
    poles = step_gamma > 0
    pole_step = np.where(
        poles,
        np.minimum(eta * np.abs(omega) / (2 * C.POINTS_PER_POLE_HALF_WIDTH * ground.max_shear_wave_speed), fine),
        fine,
    )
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
        step = np.minimum(
            np.where(np.hypot(beta, start) < C.LAYERING_EXTENT / h_min, fine, smooth), start / C.STEPS_PER_BETA
        )
        steps.append(np.where(start < step_gamma, np.minimum(step, pole_step), step))
    columns += [layer_end, gamma_max]
    steps += [np.where(layered, fine, smooth), np.full(beta.size, smooth)]
    edges, steps = np.stack(columns, axis=1), np.stack(steps, axis=1)
    if poles_at is not None and poles_at[2].any():
        edges, steps = _pole_segments(edges, steps, *poles_at)
    _check_cost(
        ground,
        edges,
        steps,
        refinement,
        beta=beta,
        omega=omega,
        half_width=b,
        pole_step=pole_step,
        fine=fine,
        h_min=h_min,
    )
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
    need = (
        f"would need {points:.3g} quadrature points per wavenumber (limit {C.MAX_STRIP_POINTS:.0e}, "
        "tgvkit.constants.MAX_STRIP_POINTS)"
    )
    # the points spent at the pole step (finer than the layering's), against the rest
    on_poles = (
        float(np.sum(per_segment[worst][steps[worst] <= pole_step[worst] * (1 + 1e-12)]))
        if pole_step[worst] < fine
        else 0.0
    )
    if on_poles * refinement > 0.5 * points:
        raise ValueError(
            f"the strip integrals would need {points:.3g} quadrature points per wavenumber (limit "
            f"{C.MAX_STRIP_POINTS:.0e}) {at}, {on_poles * refinement:.3g} of them over the surface-wave poles: "
            f"the slowest Rayleigh speed {ground.min_rayleigh_speed:.3g} m/s against the fastest shear wave "
            f"{ground.max_shear_wave_speed:.3g} m/s, with a loss factor of {ground.min_loss_factor:g}, makes them "
            "too many and too narrow; raise the loss factor or reduce the contrast"
        )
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
            f"about {abs(omega[worst]) * share:.3g} rad/s"
        )
    if ext_beta >= ext_strip:
        raise ValueError(
            f"the strip integrals {at} {need}: wavenumber_x = {beta[worst]:.6g} rad/m is too large for half_width "
            f"= {half_width:g} m (the integral runs out to 10 |wavenumber_x| in steps of about 1 / (2 half_width)); "
            f"allowed here: |wavenumber_x| up to about {abs(beta[worst]) * share:.3g} rad/m (|wavenumber_x| * "
            f"half_width up to about {abs(beta[worst]) * share * half_width:.3g})"
        )
    if 2 * np.pi / (C.STEPS_PER_STRIP_PERIOD_FINE * half_width) <= layering_step(h_min):
        raise ValueError(
            f"the strip integrals {at} {need}: half_width = {half_width:g} m is too wide (steps of "
            f"pi / (16 half_width) = {fine:.3g} rad/m out to gamma = {edges[worst, -1]:.3g} rad/m); allowed here: "
            f"half_width up to about {half_width * share:.3g} m"
        )
    raise ValueError(
        f"the strip integrals {at} {need}: steps of {fine:.3g} rad/m over the layering with the thinnest layer "
        f"h_min = {h_min:g} m, out to gamma = {edges[worst, -1]:.3g} rad/m"
    )


def check_direct_points(owner, ground, loss_factor, edges, steps, direct, extra=0.0):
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
        cause = (
            f"the ground's loss factor {loss_factor:g} is evaluated at the floor {C.LOSS_FACTOR_FLOOR_ELASTIC:g} "
            "(tg.constants.LOSS_FACTOR_FLOOR_ELASTIC), whose narrow surface-wave peaks need fine steps "
            "(near its Rayleigh speed, or with an undamped track, on many wavenumbers) and no ground table "
            "at that loss factor fits in memory"
        )
    else:
        cause = (
            f"the ground's smallest loss factor {loss_factor:g} makes narrow surface-wave peaks that need "
            "fine steps on many wavenumbers, with no ground table to serve them"
        )
    raise ValueError(
        f"{owner} would evaluate the ground's flexibility directly at {points:.3g} points on {int(np.sum(direct))} "
        f"wavenumber rows, about {seconds:.0f} s on one core (limit tg.constants.MAX_DIRECT_GROUND_POINTS = "
        f"{limit:.3g}): {cause}. To run it, raise the limit above {points:.2g} (math.inf removes it; the "
        "spectra and ground responses make several such calls, each checked); a loss factor of 0.01 takes "
        "roughly ten times fewer points"
    )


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
        c[rows] = phase_velocities(
            ground,
            w[rows] / (2 * np.pi),
            n_modes,
            max_phase_velocity=w[rows] / ab[rows] * math.sqrt(1 + 10 * eta) * 1.001,
        )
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
    levels = np.where(on_axis, np.ceil(np.log2(np.maximum(np.maximum(gamma, 4 * width) / (0.5 * width), 2.0))), 0.0)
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
    levels = np.where(
        np.isfinite(gamma), np.ceil(np.log2(np.maximum(np.maximum(gamma, 4 * width) / (0.5 * width), 2.0))), 0.0
    )
    n_lev = int(levels.max()) + 1 if levels.size else 1
    j = np.arange(n_lev)
    dist = np.maximum(gamma, 4 * width)[..., None] * 0.5**j  # (rows, poles, levels)
    valid = np.isfinite(gamma)[..., None] & (j <= levels[..., None])
    points = np.concatenate(
        [np.where(valid, gamma[..., None] - dist, np.nan), np.where(valid, gamma[..., None] + dist, np.nan)], axis=2
    ).reshape(idx.size, -1)
    points = np.where(np.isfinite(points), np.clip(points, 0.0, gmax), np.nan)
    merged = np.sort(np.concatenate([sub_e, points], axis=1), axis=1)  # NaN sort last
    merged = np.where(np.isnan(merged), gmax, merged)
    # the step of the original segment holding each new one, or finer near a pole
    new_steps = np.empty((idx.size, merged.shape[1] - 1))
    _kc.graded_steps(
        np.ascontiguousarray(sub_e),
        np.ascontiguousarray(sub_s),
        np.ascontiguousarray(merged),
        np.ascontiguousarray(gamma, dtype=float),
        np.ascontiguousarray(width, dtype=float),
        new_steps,
    )
    width_out = merged.shape[1]
    out_e = np.repeat(edges[:, -1:], width_out, axis=1)
    out_s = np.repeat(steps[:, -1:], width_out - 1, axis=1)
    rest = np.flatnonzero(~rows)
    out_e[rest, : edges.shape[1]] = edges[rest]
    out_s[rest, : steps.shape[1]] = steps[rest]
    out_e[idx], out_s[idx] = merged, new_steps
    return out_e, out_s
