"""The ground's flexibility tabulated for reuse: the speed-independent table over (k, omega)
(:func:`tabulate`, :class:`GroundTable`) and the lines of one frequency in ln k (:func:`line_plan`,
:func:`line_args`), both interpolated by the kernels of :mod:`tgvkit._kernels.table`.
"""

from __future__ import annotations

import dataclasses
import math
import threading

import numpy as np

from .. import _validate
from .. import constants as C
from .._kernels import table as _kt
from ..params import Ground
from .layers import damped, kernel_arrays

__all__ = [
    "GroundTable",
    "tabulate",
    "TableTooLarge",
    "table_args",
    "checked_table",
    "line_step",
    "line_plan",
    "line_args",
    "LINE_ALIGN",
    "LINE_CACHE_NODES",
]


@dataclasses.dataclass(frozen=True, eq=False)
class GroundTable:
    """The ground's radial flexibility tabulated over (k, omega), made by :func:`tabulate`.

    ``values[q, i, j] = k G_q(k_i, omega)`` (q = 0 ... 4: ``G_rr``, ``G_rz``,
    ``G_zr``, ``G_zz``, ``G_tt``, the kernel's order, for loads on the
    surface) at ``k_i = exp(lnk0
    + i dlnk)`` and phase velocity ``v_j = v0 sinh(j ds)`` (``omega = k v``).
    It depends on the ground and the receiver depth only, so one table serves
    every speed and load frequency within its range.
    """

    ground: Ground
    receiver_depth: float
    lnk0: float
    dlnk: float
    ds: float
    v0: float
    values: np.ndarray

    @property
    def grid(self) -> tuple:
        """The interpolation arguments of the table kernels: (lnk0, dlnk, ds, v0)."""
        return self.lnk0, self.dlnk, self.ds, self.v0

    @property
    def wavenumber_range(self) -> tuple:
        """Smallest and largest tabulated radial wavenumber [rad m-1]."""
        return math.exp(self.lnk0), math.exp(self.lnk0 + (self.values.shape[1] - 1) * self.dlnk)

    @property
    def max_phase_velocity(self) -> float:
        """Largest tabulated phase velocity |omega| / k [m s-1]."""
        return self.v0 * math.sinh((self.values.shape[2] - 1) * self.ds)

    def check(self, ground, k_min, k_max, omega_abs):
        """Raise ValueError unless the table is the ground's and covers wavenumbers and frequencies."""
        if ground != self.ground:
            raise ValueError("the GroundTable was made for another ground")
        if np.size(k_min) == 0:
            return
        lo, hi = self.wavenumber_range
        kmin, kmax = float(np.min(k_min)), float(np.max(k_max))
        if kmin < lo * (1 - 1e-9) or kmax > hi * (1 + 1e-9):
            raise ValueError(
                f"the GroundTable covers wavenumbers {lo:.4g} ... {hi:.4g} rad/m; "
                f"{kmin:.4g} ... {kmax:.4g} rad/m are needed"
            )
        with np.errstate(divide="ignore", invalid="ignore"):
            v = np.where(np.asarray(k_min) > 0, omega_abs / np.asarray(k_min), 0.0)
        if v.size and float(v.max()) > self.max_phase_velocity * (1 + 1e-9):
            raise ValueError(
                f"the GroundTable covers phase velocities up to {self.max_phase_velocity:.4g} m/s; "
                f"{float(v.max()):.4g} m/s is needed"
            )

    def lookup(self, k, omega) -> np.ndarray:
        """``(G_rr, G_rz, G_zr, G_zz, G_tt)`` interpolated at paired k [rad m-1], omega [rad s-1]: shape (5, n).

        A point outside the table (its wavenumbers, or a phase velocity above its
        largest) raises ValueError (:meth:`check`): the table never extrapolates.
        """
        k = np.ascontiguousarray(np.atleast_1d(np.asarray(k, dtype=float)))
        omega = np.ascontiguousarray(np.broadcast_to(np.asarray(omega, dtype=float), k.shape))
        if not (np.all(np.isfinite(k)) and np.all(np.isfinite(omega))):
            raise ValueError("GroundTable.lookup: k and omega must be finite")
        # never extrapolate: outside its wavenumbers and phase velocities the table says so
        self.check(self.ground, k, k, np.abs(omega))
        out = np.empty((self.values.shape[0], k.size), dtype=np.complex128)
        _kt.points(k, omega, self.values, *self.grid, out)
        return out


def tabulate(
    ground: Ground,
    *,
    wavenumber_range,
    max_phase_velocity,
    receiver_depth=0.0,
    points_per_width=C.TABLE_POINTS_PER_WIDTH,
) -> GroundTable:
    """Tabulate the ground's response to vertical surface loads for reuse across speeds (issue 4, item 3).

    The flexibility ``G(k, omega)`` does not depend on the speed or the load
    frequency; a moving load only picks the pairs ``(k, omega = Omega - beta c)``
    it needs. This evaluates ``k G`` (the five radial components) once on a grid uniform in
    ``ln k`` and in ``asinh(v / v0)`` (v = |omega| / k the phase velocity) and
    interpolates them (cubic in both directions) for every speed.

    Parameters
    ----------
    ground : Ground
    wavenumber_range : (float, float)
        Smallest and largest radial wavenumber to cover [rad m-1], > 0.
    max_phase_velocity : float
        Largest ``|omega| / k`` to cover [m s-1].
    receiver_depth : float
        Depth of the receiver plane [m] (loads on the surface).
    points_per_width : float
        Grid points per half-width of a surface-wave pole, whose relative
        width is about ``eta / 2`` for the smallest loss factor eta: the steps
        are ``d ln k = d asinh(v / v0) = eta / (2 points_per_width)``. The
        default, 4, keeps the interpolation error of the rail deflection
        below 1e-3 (``tests/test_track.py``).

    Returns
    -------
    GroundTable
    """
    if not isinstance(ground, Ground):
        raise TypeError(f"ground must be a Ground; got {type(ground).__name__}")
    try:
        k_lo, k_hi = (float(v) for v in wavenumber_range)
    except (TypeError, ValueError):
        raise TypeError(f"wavenumber_range must be two numbers [rad/m]; got {wavenumber_range!r}") from None
    if not (0 < k_lo < k_hi < math.inf):
        raise ValueError(f"wavenumber_range must satisfy 0 < k_min < k_max < inf [rad/m]; got {wavenumber_range!r}")
    v_max = _validate.positive("tabulate", "max_phase_velocity", max_phase_velocity)
    ppw = _validate.positive("tabulate", "points_per_width", points_per_width)
    # (an elastic ground is tabulated as the coupling evaluates it, at the floor loss factor: damped)
    eta = max(damped(ground).min_loss_factor, C.LOSS_FACTOR_FLOOR_TABLE)
    step = eta / (2 * ppw)
    v0 = 0.1 * ground.min_shear_wave_speed
    # the nodes lie on one lattice per ground (ln k = i step, i whole), so that two tables of the same ground
    # give the same value wherever both cover a point; three extra nodes beyond each end keep the cubic
    # stencil centred
    i_lo = int(math.floor(math.log(k_lo) / step)) - 3
    nk = int(math.ceil(math.log(k_hi) / step)) - i_lo + 4
    ns = int(math.ceil(math.asinh(v_max / v0) / step)) + 4
    nbytes = _kt.N_TABLE * nk * ns * 16
    if nbytes > C.TABLE_MEMORY_LIMIT:
        raise TableTooLarge(
            f"tabulate: the table would take {nbytes / 2**30:.3g} GiB ({nk} x {ns} nodes for the "
            f"smallest loss factor {eta:g}, limit {C.TABLE_MEMORY_LIMIT / 2**30:g} GiB); evaluate "
            "the flexibility directly (method='direct'), or narrow the wavenumber range"
        )
    lnk = step * (i_lo + np.arange(nk))
    lnk0 = float(lnk[0])
    s = step * np.arange(ns)
    arrays = kernel_arrays(damped(ground), 0.0, receiver_depth)
    values = np.empty((_kt.N_TABLE, nk, ns), dtype=np.complex128)
    _kt.build(
        lnk,
        s,
        v0,
        arrays["h"],
        arrays["lam"],
        arrays["mu"],
        arrays["rho"],
        arrays["eta"],
        arrays["half_space"],
        arrays["damping"],
        arrays["omega_ref"],
        arrays["src"],
        arrays["rcv"],
        values,
    )
    return GroundTable(ground, float(receiver_depth), lnk0, step, step, v0, values)


class TableTooLarge(ValueError):
    """A ground table would exceed :data:`tgvkit.constants.TABLE_MEMORY_LIMIT` (a lightly damped or elastic
    ground: the table's nodes grow as 1 / eta^2)."""


def table_args(table):
    """The kernels' table arguments: (use_table, values, lnk0, dlnk, ds, v0, kmin, kmax, vmax)."""
    if table is None:
        return (False, np.zeros((5, 4, 4), dtype=np.complex128), 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0)
    lo, hi = table.wavenumber_range
    # the interpolation stencil needs the nodes around a point: three extra nodes at each end (tabulate)
    kmin = math.exp(table.lnk0 + 3 * table.dlnk)
    kmax = math.exp(table.lnk0 + (table.values.shape[1] - 4) * table.dlnk)
    return (
        True,
        table.values,
        table.lnk0,
        table.dlnk,
        table.ds,
        table.v0,
        kmin,
        kmax,
        table.v0 * math.sinh((table.values.shape[2] - 4) * table.ds),
    )


def checked_table(table, ground, depth):
    """``table`` (a :class:`GroundTable` or None) if it was made for ``ground`` at receiver depth ``depth`` [m]
    (TypeError, ValueError otherwise)."""
    if table is None:
        return None
    if not isinstance(table, GroundTable):
        raise TypeError(f"table must be a GroundTable; got {type(table).__name__}")
    if table.ground != ground:
        raise ValueError("the GroundTable was made for another ground")
    if abs(table.receiver_depth - float(depth)) > 1e-9 * max(1.0, float(depth)):
        raise ValueError(f"the GroundTable is for depth {table.receiver_depth} m; {depth} m was asked")
    return table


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
        # line cache of line_args)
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


#: a line's first and last nodes lie on multiples of this many steps (:func:`line_plan`)
LINE_ALIGN = 16
#: the lines evaluated last are kept, per (ground, depth, frequency), up to this many nodes in all (80 bytes
#: each): a study's next call, with other offsets, visits the same lines
LINE_CACHE_NODES = 1 << 19
_line_cache: dict = {}
_line_lock = threading.Lock()


def line_args(ground, depth, plan):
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
        _kt.build_lines(
            np.array([freqs[p[0]] for p in pieces]),
            step * np.array([float(p[1]) for p in pieces]),
            step,
            first,
            owner,
            a["h"],
            a["lam"],
            a["mu"],
            a["rho"],
            a["eta"],
            a["half_space"],
            a["damping"],
            a["omega_ref"],
            a["rcv"],
            built,
        )
        for (u, _, count, below), f0 in zip(pieces, first.tolist()):
            part = built[:, f0 : f0 + count]
            if have[u] is None:
                have[u] = (int(lo[u]), part)
            else:
                c_lo, values = have[u]
                have[u] = (
                    (int(lo[u]), np.concatenate([part, values], axis=1))
                    if below
                    else (c_lo, np.concatenate([values, part], axis=1))
                )
    with _line_lock:
        for key, line in zip(keys, have):
            _line_cache[key] = line  # the most recent last
        cached = sum(line[1].shape[1] for line in _line_cache.values())
        while cached > LINE_CACHE_NODES and len(_line_cache) > len(keys):
            cached -= _line_cache.pop(next(iter(_line_cache)))[1].shape[1]
    nodes = (hi - lo).astype(np.int64)
    start = np.concatenate([[0], np.cumsum(nodes)[:-1]]).astype(np.int64) if nodes.size else np.zeros(0, np.int64)
    lines = (
        np.concatenate([line[1] for line in have], axis=1) if have else np.zeros((_kt.N_TABLE, 1), dtype=np.complex128)
    )
    return row_line, np.ascontiguousarray(lines), start, step * lo.astype(float), step, nodes
