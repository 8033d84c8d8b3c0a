"""The records of a time-domain run (:func:`tgvkit.timedomain.simulate`): the time steps and run lengths that fit
one shared record, the forces of the sleepers in a window, the indicators of a run, and the vehicle's own
quantities along it (its vertical momentum, a primary suspension's elongation and forces).

The studies of [Kouroussis2012] and [Kouroussis2010] run many cases and pass each one's sleeper forces through the
ground with one set of transfer functions (:func:`tgvkit.freefield.transfer`), which needs every record on the
same sampling step: :func:`fitted_time_step` and :func:`record_duration` make the runs fit. The rest reads a
run's Dataset as :func:`~tgvkit.timedomain.simulate` returns it; SI units throughout.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .. import _validate as v
from .. import variants as _variants
from .. import vehicle as _vehicle
from .._labels import stamp
from ..params import GRAVITY, Vehicle
from .simulation import default_time_step
from .track import DiscreteTrack

__all__ = [
    "fitted_time_step",
    "record_duration",
    "sleeper_forces",
    "run_indicators",
    "vertical_momentum",
    "impulse_balance",
    "primary_suspension",
]

#: a whole number of recorded steps within this fraction of a step counts as whole (the rounding of a quotient)
_WHOLE = 1e-9


def _run(owner: str, run, *variables) -> xr.Dataset:
    if not isinstance(run, xr.Dataset):
        raise TypeError(
            f"{owner}: run must be the xarray.Dataset of tgvkit.timedomain.simulate; got {type(run).__name__}"
        )
    missing = [name for name in variables if name not in run]
    if missing:
        raise ValueError(f"{owner}: run has no {', '.join(missing)} (not a record of tgvkit.timedomain.simulate?)")
    return run


def fitted_time_step(
    vehicle: Vehicle,
    track: DiscreteTrack,
    speed: float,
    duration: float,
    *,
    record_every: int = 1,
    dx: float | None = None,
) -> float:
    """The default time step of a run (:func:`~tgvkit.timedomain.default_time_step`), shortened so that a whole
    number of recorded steps fills ``duration``:

    .. math::

        \\Delta t = \\frac{T}{m N}, \\qquad N = \\left\\lceil \\frac{T}{m\\, \\Delta t_0} \\right\\rceil,

    with ``T`` the duration, ``m`` = ``record_every`` and ``Delta t_0`` the default step. A record sampled every
    ``m Delta t`` then divides the record ``T`` of a set of transfer functions
    (:func:`tgvkit.freefield.transfer`), which every case of a study can share, whatever its vehicle, track or
    speed.

    Parameters
    ----------
    vehicle : tgvkit.Vehicle
    track : DiscreteTrack
    speed : float
        [m s-1], >= 0.
    duration : float
        ``T`` [s], > 0: the shared record.
    record_every : int
        ``m``, >= 1: the run keeps every m-th step (:func:`~tgvkit.timedomain.simulate`'s ``record_every``).
    dx : float, optional
        The profile's sample spacing [m], as for :func:`~tgvkit.timedomain.default_time_step`.

    Returns
    -------
    float
        ``Delta t`` [s], at most the default step.
    """
    owner = "fitted_time_step"
    duration = v.positive(owner, "duration", duration)
    every = v.count(owner, "record_every", record_every)
    dt = default_time_step(vehicle, track, speed, dx=dx)
    n = math.ceil(duration / (every * dt))
    return duration / (every * n)


def record_duration(distance: float, speed: float, time_step: float, *, record_every: int = 1) -> float:
    """The duration [s] of a run of ``distance`` [m] at ``speed``, rounded up to a whole number of recorded
    steps: ``ceil(d / (v m dt)) m dt`` (``m`` = ``record_every``), so that the run's record is sampled every
    ``m dt`` exactly, as one set of transfer functions needs (give it to :func:`~tgvkit.timedomain.simulate` as
    ``duration``, with ``time_step=dt``). A distance that takes a whole number of recorded steps to within
    1e-9 of one keeps it.

    Parameters
    ----------
    distance : float
        [m], > 0.
    speed : float
        [m s-1], > 0.
    time_step : float
        ``dt`` [s], > 0.
    record_every : int
        ``m``, >= 1.
    """
    owner = "record_duration"
    distance = v.positive(owner, "distance", distance)
    speed = v.positive(owner, "speed", speed)
    dt = v.positive(owner, "time_step", time_step)
    every = v.count(owner, "record_every", record_every)
    return math.ceil(distance / speed / (every * dt) - _WHOLE) * every * dt


def sleeper_forces(run: xr.Dataset, start: float, end: float) -> xr.DataArray:
    """The forces [N] that the sleepers between ``start`` and ``end`` (x [m], both included, to 1e-9 m) put into
    the ground over a run: the run's ``sleeper_force`` (time, sleeper), with ``sleeper_position``, for those
    sleepers, as :func:`tgvkit.freefield.ground_velocity` takes them (the radiating sleepers: those near the
    receivers).

    Raises
    ------
    ValueError
        No sleeper of the run lies between them.
    """
    owner = "sleeper_forces"
    _run(owner, run, "sleeper_force")
    start, end = v.number(owner, "start", start), v.number(owner, "end", end)
    if end < start:
        raise ValueError(f"{owner}: end must not be below start; got {start!r} and {end!r} m")
    x = run["sleeper_position"].values
    inside = np.flatnonzero((x >= start - 1e-9) & (x <= end + 1e-9))
    if inside.size == 0:
        raise ValueError(
            f"{owner}: no sleeper of the run lies between {start:g} and {end:g} m (its sleepers span "
            f"{x.min():g} to {x.max():g} m)"
        )
    return run["sleeper_force"].isel(sleeper=inside)


def _scalar(value, units: str, long_name: str) -> xr.DataArray:
    return xr.DataArray(float(value), attrs={"units": units, "long_name": long_name})


def run_indicators(run: xr.Dataset) -> xr.Dataset:
    """The indicators of a run's vehicle and track ([Kouroussis2012] section 4: Figures 3, 4, 6, 7; [Kouroussis2010]).

    - ``body_acceleration_rms`` [m s-2]: ``sqrt(mean(a^2))`` of the car body's bounce acceleration over the run
      (degree of freedom ``body_bounce``); ``body_acceleration_peak``: its largest ``|a|``;
    - ``rail_deflection_peak`` [m]: the largest rail displacement (downward positive: the deflection as a wheel
      passes) over the recorded points and the run; ``rail_deflection_mean_peak``: each point's largest,
      averaged over the points;
    - ``contact_force_peak`` [N]: the largest wheel-rail force of any wheelset; ``contact_force_std``: the
      standard deviation over the run of the leading wheelset's (its dynamic part);
    - ``contact_loss_total`` [s]: the time out of contact summed over the wheelsets; ``contact_loss_longest``:
      the longest of any one wheelset;
    - ``newton_failures`` [1]: the time steps whose contact iteration did not converge (0 normally).

    Parameters
    ----------
    run : xarray.Dataset
        As :func:`~tgvkit.timedomain.simulate` returns it.

    Returns
    -------
    xarray.Dataset
        The indicators as 0-d variables, each with ``units`` and ``long_name``.
    """
    owner = "run_indicators"
    _run(owner, run, "acceleration", "rail_displacement", "contact_force", "contact_loss")
    if "body_bounce" not in run["dof"].values:
        raise ValueError(f"{owner}: run has no body_bounce degree of freedom; its are {run['dof'].values.tolist()}")
    body = run["acceleration"].sel(dof="body_bounce")
    peaks = run["rail_displacement"].max("time")
    force = run["contact_force"]
    out = xr.Dataset(
        {
            "body_acceleration_rms": _scalar(np.sqrt((body**2).mean()), "m s-2", "rms of the car body's acceleration"),
            "body_acceleration_peak": _scalar(np.abs(body).max(), "m s-2", "largest car body acceleration"),
            "rail_deflection_peak": _scalar(peaks.max(), "m", "largest rail deflection (downward)"),
            "rail_deflection_mean_peak": _scalar(peaks.mean(), "m", "largest rail deflection, mean over the points"),
            "contact_force_peak": _scalar(force.max(), "N", "largest wheel-rail contact force"),
            "contact_force_std": _scalar(
                force.isel(wheelset=0).std(), "N", "standard deviation of the leading wheelset's contact force"
            ),
            "contact_loss_total": _scalar(
                run["contact_loss"].sum(), "s", "time out of contact, summed over the wheelsets"
            ),
            "contact_loss_longest": _scalar(
                run["contact_loss"].max(), "s", "longest time out of contact of a wheelset"
            ),
            "newton_failures": xr.DataArray(
                int(run.attrs.get("newton_failures", 0)),
                attrs={"units": "1", "long_name": "time steps whose Newton iteration failed"},
            ),
        }
    )
    return stamp(out)


def _vehicle_of(owner: str, vehicle, run: xr.Dataset) -> Vehicle:
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"{owner}: vehicle must be a tgvkit.Vehicle; got {type(vehicle).__name__}")
    dofs = list(run["dof"].values)
    if dofs != list(vehicle.degrees_of_freedom):
        raise ValueError(
            f"{owner}: the run's degrees of freedom {dofs} are not the vehicle's "
            f"{list(vehicle.degrees_of_freedom)}: give the vehicle that made the run"
        )
    return vehicle


def vertical_momentum(vehicle: Vehicle, run: xr.Dataset) -> xr.DataArray:
    """The vehicle's vertical momentum [N s] over a run: each body's mass times the vertical velocity of its
    centre,

    .. math::

        p(t) = \\mathbf{1}_z^T M \\dot q(t) = \\sum_{bodies} m_b\\, (t_b \\cdot \\dot q),

    with ``M`` and the bodies' rows ``t_b`` of :func:`tgvkit.vehicle.assemble` and ``1_z`` the rigid vertical
    translation (1 on every bounce and wheelset coordinate, 0 on the pitches, which carry no momentum).

    Parameters
    ----------
    vehicle : tgvkit.Vehicle
        The vehicle that made the run.
    run : xarray.Dataset
        As :func:`~tgvkit.timedomain.simulate` returns it.

    Returns
    -------
    xarray.DataArray
        ``vertical_momentum`` over ``time``, downward positive (the run's sign convention).
    """
    owner = "vertical_momentum"
    _run(owner, run, "velocity")
    _vehicle_of(owner, vehicle, run)
    mass, _, _ = _vehicle.assemble(vehicle)
    translation = np.array([0.0 if dof.endswith("pitch") else 1.0 for dof in vehicle.degrees_of_freedom])
    p = run["velocity"].transpose("time", "dof").values @ mass @ translation
    da = xr.DataArray(
        p,
        dims=("time",),
        coords={"time": run["time"]},
        name="vertical_momentum",
        attrs={"units": "N s", "long_name": "vertical momentum of the vehicle"},
    )
    return stamp(da)


def impulse_balance(vehicle: Vehicle, run: xr.Dataset) -> float:
    """The balance of vertical momentum over a run, relative to the weight's impulse:

    .. math::

        \\frac{\\sum_j \\bar F_j}{W} - 1 + \\frac{p(t_e) - p(t_s)}{W\\, T},
        \\qquad W = g M, \\quad T = n\\, \\Delta t_r,

    with ``F_j`` the forces the sleepers put into the ground (averaged over the record's n samples, a step
    ``Delta t_r`` apart), ``M`` the vehicle's mass and ``p`` its vertical momentum (:func:`vertical_momentum`)
    at the record's first and last samples. The sleepers pass the vehicle's weight into the ground, less what
    changes its momentum, so the balance is 0 but for the track's own change of momentum and the sampling of
    the record (3e-5 measured over the fast runs of notebook 06, [Kouroussis2010]'s tram over a 10 mm plate;
    1e-6 over a smooth rail).

    Parameters
    ----------
    vehicle : tgvkit.Vehicle
        The vehicle that made the run.
    run : xarray.Dataset
        As :func:`~tgvkit.timedomain.simulate` returns it, every sleeper's force recorded.

    Returns
    -------
    float
        The relative imbalance [1].
    """
    owner = "impulse_balance"
    _run(owner, run, "sleeper_force", "velocity")
    t = run["time"].values
    if t.size < 2:
        raise ValueError(f"{owner}: the run's record has {t.size} sample; at least 2 are needed")
    weight = GRAVITY * vehicle.total_mass
    duration = t.size * float(t[1] - t[0])
    p = vertical_momentum(vehicle, run).values
    return float(run["sleeper_force"].sum("sleeper").mean()) / weight - 1 + (p[-1] - p[0]) / (weight * duration)


def primary_suspension(vehicle: Vehicle, run: xr.Dataset, *, wheelset: int = 0) -> xr.Dataset:
    """The elongation and the forces of one wheelset's primary suspension over a run.

    The element is the primary suspension whose elongation row (:func:`tgvkit.vehicle.assemble`) moves with the
    wheelset; its elongation ``e = a . q`` is positive when the wheelset moves down from the frame above, and
    its force on the wheelset is ``-(k e + F_d(de/dt))``, compression positive: the spring's part ``-k e`` and
    the damper's ``-F_d`` (:func:`tgvkit.variants.damper_force`: the damper curve, or the viscous damping).

    Parameters
    ----------
    vehicle : tgvkit.Vehicle
        The vehicle that made the run, a type with a primary suspension (I, III, IV, V or a quarter car).
    run : xarray.Dataset
        As :func:`~tgvkit.timedomain.simulate` returns it.
    wheelset : int
        The wheelset's index, 0 for the leading one.

    Returns
    -------
    xarray.Dataset
        Over ``time``: ``elongation`` [m], ``elongation_rate`` [m s-1], ``spring_force`` [N],
        ``damper_force`` [N] and ``force`` [N] (their sum), the forces positive in compression.
    """
    owner = "primary_suspension"
    _run(owner, run, "displacement", "velocity")
    _vehicle_of(owner, vehicle, run)
    if vehicle.primary is None:
        raise ValueError(
            f"{owner}: {vehicle.name or 'the vehicle'} (type {vehicle.vehicle_type}) has no primary suspension"
        )
    index = v.count(owner, "wheelset", wheelset, minimum=0)
    if index >= vehicle.number_of_wheelsets:
        raise ValueError(
            f"{owner}: wheelset must be below the vehicle's {vehicle.number_of_wheelsets} wheelsets; got {wheelset!r}"
        )
    _, springs, wheel_rows = _vehicle.assemble(vehicle)
    suspension, row = next((s, r) for s, r in springs if abs(r @ wheel_rows[index]) > 0)
    elongation = run["displacement"].transpose("time", "dof").values @ row
    rate = run["velocity"].transpose("time", "dof").values @ row
    spring = -suspension.stiffness * elongation
    damper = -_variants.damper_force(suspension, rate)

    def var(values, units, long_name):
        return ("time", values, {"units": units, "long_name": long_name})

    out = xr.Dataset(
        {
            "elongation": var(elongation, "m", "elongation of the primary suspension"),
            "elongation_rate": var(rate, "m s-1", "elongation rate of the primary suspension"),
            "spring_force": var(spring, "N", "force of the primary spring, compression positive"),
            "damper_force": var(damper, "N", "force of the primary damper, compression positive"),
            "force": var(spring + damper, "N", "force of the primary suspension, compression positive"),
        },
        coords={"time": run["time"]},
    )
    return stamp(out, wheelset=index)
