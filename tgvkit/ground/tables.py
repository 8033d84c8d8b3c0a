"""The ground's flexibility tabulated for reuse: the speed-independent table over (k, omega)
(:func:`tabulate`, :class:`GroundTable`), interpolated by the kernels of :mod:`tgvkit._kernels.table`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import _validate
from .. import constants as C
from .._kernels import table as _kt
from ..params import Ground
from .layers import damped, kernel_arrays

__all__ = ["GroundTable", "tabulate", "TableTooLarge"]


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
            raise ValueError(f"the GroundTable covers wavenumbers {lo:.4g} ... {hi:.4g} rad/m; "
                             f"{kmin:.4g} ... {kmax:.4g} rad/m are needed")
        with np.errstate(divide="ignore", invalid="ignore"):
            v = np.where(np.asarray(k_min) > 0, omega_abs / np.asarray(k_min), 0.0)
        if v.size and float(v.max()) > self.max_phase_velocity * (1 + 1e-9):
            raise ValueError(f"the GroundTable covers phase velocities up to {self.max_phase_velocity:.4g} m/s; "
                             f"{float(v.max()):.4g} m/s is needed")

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


def tabulate(ground: Ground, *, wavenumber_range, max_phase_velocity, receiver_depth=0.0,
             points_per_width=C.TABLE_POINTS_PER_WIDTH) -> GroundTable:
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
        raise TableTooLarge(f"tabulate: the table would take {nbytes / 2**30:.3g} GiB ({nk} x {ns} nodes for the "
                            f"smallest loss factor {eta:g}, limit {C.TABLE_MEMORY_LIMIT / 2**30:g} GiB); evaluate "
                            "the flexibility directly (method='direct'), or narrow the wavenumber range")
    lnk = step * (i_lo + np.arange(nk))
    lnk0 = float(lnk[0])
    s = step * np.arange(ns)
    arrays = kernel_arrays(damped(ground), 0.0, receiver_depth)
    values = np.empty((_kt.N_TABLE, nk, ns), dtype=np.complex128)
    _kt.build(lnk, s, v0, arrays["h"], arrays["lam"], arrays["mu"], arrays["rho"], arrays["eta"],
              arrays["half_space"], arrays["damping"], arrays["omega_ref"], arrays["src"], arrays["rcv"], values)
    return GroundTable(ground, float(receiver_depth), lnk0, step, step, v0, values)


class TableTooLarge(ValueError):
    """A ground table would exceed :data:`tgvkit.constants.TABLE_MEMORY_LIMIT` (a lightly damped or elastic
    ground: the table's nodes grow as 1 / eta^2)."""
