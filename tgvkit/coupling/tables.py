"""Which wavenumbers and phase velocities a ground table (:func:`tgvkit.ground.tabulate`) must cover for the
strip integrals and the transfer of a set of rows (:func:`coverage`), and the table that covers them
(:func:`table_for`, :func:`tables_for`).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from .. import constants as C
from ..ground.layers import GridWarning
from ..ground.quadrature import row_scales, strip_ends
from ..ground.tables import TableTooLarge, tabulate
from ..params import Ground

__all__ = ["coverage", "table_for", "tables_for"]


def coverage(
    ground: Ground, beta, omega, half_width: float, *, static_only=None, reach=None, k_floor=0.0, refinement=1.0
) -> tuple:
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
        k_wave, h_min, pole_gamma, _ = row_scales(ground, bb, ww, float(half_width))
        end = strip_ends(bb, k_wave, h_min, pole_gamma, float(half_width))[1] * refinement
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
        raise ValueError(
            "table_for needs at least one (k_min, k_max, v_max) range (from tgvkit.coupling.coverage or "
            "tgvkit.track.table_coverage); got none"
        )
    k_lo = min(r[0] for r in ranges)
    k_hi = max(r[1] for r in ranges)
    v_hi = max(r[2] for r in ranges)
    if not (0 < k_lo < k_hi < math.inf):
        raise ValueError(f"table_for: no wavenumber range to cover ({k_lo!r} ... {k_hi!r} rad/m)")
    try:
        return tabulate(
            ground,
            wavenumber_range=(0.99 * k_lo, 1.01 * k_hi),
            max_phase_velocity=1.01 * max(v_hi, 1.0),
            receiver_depth=depth,
            points_per_width=points_per_width,
        )
    except TableTooLarge as err:
        warnings.warn(f"{err}: evaluating the ground directly instead", GridWarning, stacklevel=3)
        return None


def tables_for(ground: Ground, *ranges, depth=0.0):
    """:func:`table_for` of the ranges that are not empty (``(inf, 0, 0)``: rows that need no table, from
    :func:`coverage` or :func:`tgvkit.spectra.table_coverage`), or None when all are."""
    ranges = [r for r in ranges if r[0] <= r[1]]
    return table_for(ground, *ranges, depth=depth) if ranges else None
