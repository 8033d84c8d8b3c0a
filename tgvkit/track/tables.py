"""The ground tables that cover the track's integrals: the wavenumbers and phase velocities at which the strip
integrals (and the transfer to the ground) of a sweep are evaluated, so that one
:class:`tgvkit.ground.GroundTable` serves every speed and load frequency of it
(:func:`tgvkit.coupling.table_for`, :func:`tgvkit.coupling.coverage`).
"""

from __future__ import annotations

import numpy as np

from .. import _validate, coupling
from .. import constants as C
from ..ground import GroundTable
from .receptances import GRID_SETS, OUTPUTS, _grid_selection, evaluation_rows, summed_rows
from .stiffness import _check, strip_load
from .wavenumbers import default_wavenumbers

__all__ = ["ground_table", "table_coverage"]


def ground_table(
    track,
    ground,
    speed,
    *,
    load_frequency=0.0,
    x_extent=40.0,
    wavenumbers=None,
    transfer=False,
    depth=0.0,
    points_per_width=C.TABLE_POINTS_PER_WIDTH,
) -> GroundTable:
    """A :class:`tgvkit.ground.GroundTable` covering :func:`moving_load` on this track and ground.

    It covers the wavenumbers and phase velocities that the strip integrals of
    every speed (and load frequency) in the arguments visit, on the default
    grids of :func:`default_wavenumbers` for ``x_extent`` (or on
    ``wavenumbers``), so one table serves the whole sweep.

    Parameters
    ----------
    track, ground :
        The track and the (elastic) ground.
    speed, load_frequency : float or array_like
        The speeds [m s-1] and load frequencies [Hz] to cover.
    transfer : bool
        Cover also the transfer to the ground of :func:`ground_response`
        (its default gamma grid), at ``depth`` [m]; such a table serves
        ``ground_response`` only (the strip integral needs the surface).
    points_per_width : float
        As for :func:`tgvkit.ground.tabulate`.
    """
    ranges = table_coverage(
        track,
        ground,
        speed,
        load_frequency=load_frequency,
        x_extent=x_extent,
        wavenumbers=wavenumbers,
        transfer=transfer,
        depth=depth,
    )
    return coupling.table_for(ground, *ranges, depth=depth if transfer else 0.0, points_per_width=points_per_width)


def table_coverage(
    track,
    ground,
    speed,
    *,
    load_frequency=0.0,
    x_extent=40.0,
    wavenumbers=None,
    transfer=False,
    depth=0.0,
    outputs=OUTPUTS,
) -> list:
    """The ground-table ranges ``(k_min, k_max, v_max)`` that :func:`moving_load` (and, with ``transfer``,
    :func:`ground_response` at ``depth``) visit for these speeds and load frequencies, one per
    (speed, load frequency), for :func:`tgvkit.coupling.table_for`; the rows summed for ``outputs``
    (:func:`summed_rows`: ``("rail",)`` for the wheel-rail forces)."""
    _check(track, ground)
    if ground is None:
        raise ValueError("table_coverage needs a Ground (a rigid foundation has no ground to tabulate)")
    speeds = _validate.array("table_coverage.speed", speed, finite=False)
    freqs = _validate.frequencies("load_frequency", load_frequency)
    if not np.all(np.isfinite(speeds)) or np.any(speeds < 0):
        raise ValueError(f"speed must be finite and >= 0 [m/s]; got {speed!r}")
    ranges = []
    for c in speeds:
        for f in freqs:
            summed = None
            if wavenumbers is not None:
                beta, weights = wavenumbers
            else:
                # the rows at which the strip integrals are evaluated (on a long extent, the ground's grid)
                beta, weights = default_wavenumbers(track, ground, c, f, x_extent=x_extent)
                if not transfer:
                    beta, weights, (summed,), _ = evaluation_rows(
                        track, ground, c, f, beta, weights, x_extent, [outputs]
                    )
                    summed = None if strip_load(track) == "rocking" else summed
            ranges.append(
                _table_range(
                    track,
                    ground,
                    beta,
                    2 * np.pi * f - beta * c,
                    weights,
                    transfer=transfer,
                    depth=depth,
                    outputs=outputs,
                    summed=summed,
                )
            )
    return ranges


def _table_range(
    track, ground, beta, omega, weights, *, transfer=False, depth=0.0, refinement=1.0, outputs=OUTPUTS, summed=None
):
    """The ground-table coverage of one beta grid with these quadrature ``weights`` (or one step)
    (:func:`tgvkit.coupling.coverage`): the strip integrals of the rows that need more than their static
    part (:func:`summed_rows`), and with ``transfer`` the transfer to the ground."""
    step = float(np.max(weights))
    # (rocking has no closed-form static part: every row is summed)
    if summed is None and strip_load(track) != "rocking":
        summed = (
            _grid_selection(track, ground, beta, omega, weights, outputs)
            if tuple(outputs) in GRID_SETS
            else summed_rows(track, ground, beta, omega, weights=weights, outputs=outputs)
        )
    static_only = None if strip_load(track) == "rocking" else ~summed
    reach = None
    if transfer:
        reach = float(
            coupling.gamma_reach(
                ground, beta, omega, track.half_width, depth=depth, load=strip_load(track), refinement=refinement
            ).max()
        )
    return coupling.coverage(
        ground,
        beta,
        omega,
        track.half_width,
        static_only=static_only,
        reach=reach,
        k_floor=float(step) / 4,
        refinement=refinement,
    )
