"""Vehicles made from others for parameter studies, and the force law of a suspension's damper.

- :func:`scaled`: every mass, inertia and suspension of a vehicle times one factor: the same natural
  frequencies and mode shapes, the axle load times the factor (the "axle load" row of [Kouroussis2012]
  Table 9);
- :func:`resilient_wheels`: a motor car whose in-wheel motors ride on a resilient layer, made from the car and
  the same car with trailer wheels ([Kouroussis2010] section 4.5);
- :func:`with_primary_damper`: a vehicle with a (non-linear) damper in parallel with each primary spring, or
  its springs alone ([Buonsanti]);
- :func:`damper_force`: the force of a suspension's damper at given elongation rates, as
  :class:`tgvkit.Suspension` defines it (the law :func:`tgvkit.timedomain.simulate` integrates).

Parameters only: the dynamics are :mod:`tgvkit.vehicle`'s and :mod:`tgvkit.timedomain`'s.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import _validate
from .params import Suspension, Vehicle

__all__ = ["scaled", "resilient_wheels", "with_primary_damper", "damper_force"]

#: the fields of a Vehicle that are masses or inertias [kg, kg m2]
_MASSES = ("body_mass", "wheelset_mass", "body_pitch_inertia", "bogie_mass", "bogie_pitch_inertia")


def _vehicle(owner: str, name: str, vehicle) -> Vehicle:
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"{owner}: {name} must be a tgvkit.Vehicle; got {type(vehicle).__name__}")
    return vehicle


def _scaled_suspension(suspension: Suspension | None, factor: float) -> Suspension | None:
    """The element whose every force is ``factor`` times this one's: stiffness, damping, series stiffness and
    the damper curve's forces (its velocities kept)."""
    if suspension is None:
        return None
    if suspension.damper_curve is None:
        return suspension.scaled(factor)
    rates, forces = suspension.damper_curve
    return dataclasses.replace(
        suspension,
        stiffness=factor * suspension.stiffness,
        damping=0.0,
        damper_curve=(rates, tuple(factor * f for f in forces)),
    )


def scaled(vehicle: Vehicle, factor: float, *, name: str | None = None) -> Vehicle:
    """The vehicle with every mass, pitch inertia and suspension multiplied by ``factor``, its geometry kept.

    With ``M -> s M`` and ``K(Omega) -> s K(Omega)`` the eigenproblem ``(K - Omega^2 M) q = 0`` keeps its
    roots and vectors: the natural frequencies and the mode shapes do not change, the static axle load is
    ``s`` times the vehicle's. [Kouroussis2012] Table 9's "axle load" row takes the reference quarter car from 51
    to 200 kN this way (``s = 3.9``), so that only the load changes.

    Parameters
    ----------
    vehicle : tgvkit.Vehicle
        Any type.
    factor : float
        The scale ``s`` [1], > 0.
    name : str, optional
        The new vehicle's name; default ``"<name> scaled by <factor>"``.

    Returns
    -------
    tgvkit.Vehicle
        The scaled vehicle. A damper curve ([Buonsanti]) has its forces scaled, its elongation rates kept.
    """
    owner = "scaled"
    _vehicle(owner, "vehicle", vehicle)
    s = _validate.positive(owner, "factor", factor)
    if name is None:
        name = f"{vehicle.name or 'vehicle'} scaled by {s:g}"
    return dataclasses.replace(
        vehicle,
        **{f: s * getattr(vehicle, f) for f in _MASSES},
        primary=_scaled_suspension(vehicle.primary, s),
        secondary=_scaled_suspension(vehicle.secondary, s),
        name=name,
    )


def resilient_wheels(car: Vehicle, trailer: Vehicle, *, soften: bool = True, name: str | None = None) -> Vehicle:
    """A motor car with resilient wheels, made from the car and the same car with trailer wheels
    ([Kouroussis2010] section 4.5).

    The car's motors sit inside its wheels and are unsprung; a resilient wheel puts a soft layer between the
    tread and the hub, so that the motor rides on it. Modelled as

    (a) the unsprung mass cut to the tread, taken as the trailer wheels' wheelset mass ``m_t``, and the rest of
        the motor wheelset, ``m_w - m_t`` per wheelset, moved onto the frame above it (the bogie; the body of a
        car without bogies): the total mass and the static axle loads do not change;
    (b) with ``soften``, the link from the tread to the frame softened to the trailer wheels' primary
        suspension: the resilient layer in series with the car's primary, which [Kouroussis2010] does not give
        (its statement, the motor wheels "comparable to the trailing wheels", implies this softness).

    Parameters
    ----------
    car : tgvkit.Vehicle
        The motor car, a type with a primary suspension on each wheelset (I, III, IV, V or a quarter car).
    trailer : tgvkit.Vehicle
        The same car with trailer wheels: the same type and wheelset positions, wheelsets not heavier than the
        car's.
    soften : bool
        Take the trailer's primary suspension (b) as well as its wheelset mass (a); False: (a) alone.
    name : str, optional
        Default ``"<car>, resilient wheels"`` (with ``" (tread mass only)"`` without ``soften``).

    Returns
    -------
    tgvkit.Vehicle
    """
    owner = "resilient_wheels"
    _vehicle(owner, "car", car)
    _vehicle(owner, "trailer", trailer)
    if car.primary is None or trailer.primary is None:
        raise ValueError(
            f"{owner}: the resilient wheels soften the primary suspension: car and trailer need one on "
            f"each wheelset (types I, III, IV, V or a quarter car); got types {car.vehicle_type} and "
            f"{trailer.vehicle_type}"
        )
    if trailer.vehicle_type != car.vehicle_type or not np.allclose(trailer.wheelset_positions, car.wheelset_positions):
        raise ValueError(
            f"{owner}: trailer must be the car with trailer wheels: the same type and wheelset positions; "
            f"got {trailer.wheelset_positions} m against {car.wheelset_positions} m"
        )
    if trailer.wheelset_mass > car.wheelset_mass:
        raise ValueError(
            f"{owner}: the resilient wheels move the motor (the car's wheelset mass less the trailer "
            f"wheels') onto the frame above: the trailer's wheelsets ({trailer.wheelset_mass:g} kg) must "
            f"not be heavier than the car's ({car.wheelset_mass:g} kg)"
        )
    motor = car.wheelset_mass - trailer.wheelset_mass  # [kg] per wheelset that the resilient layer carries
    frame = "bogie_mass" if car.number_of_bogies else "body_mass"
    per_frame = car.number_of_wheelsets // max(car.number_of_bogies, 1)
    if name is None:
        name = f"{car.name or 'car'}, resilient wheels" + ("" if soften else " (tread mass only)")
    return dataclasses.replace(
        car,
        wheelset_mass=trailer.wheelset_mass,
        **{frame: getattr(car, frame) + per_frame * motor},
        primary=trailer.primary if soften else car.primary,
        name=name,
    )


def with_primary_damper(vehicle: Vehicle, damper_curve, *, name: str | None = None) -> Vehicle:
    """The vehicle with a damper in parallel with each primary spring, or its springs alone.

    Each primary suspension keeps its spring (stiffness and loss factor) and loses its own damping and series
    stiffness; with ``damper_curve`` it takes that non-linear dashpot ([Buonsanti]: the wagon's vertical
    dampers, Figure 7), without it none ("damper off").

    Parameters
    ----------
    vehicle : tgvkit.Vehicle
        A type with a primary suspension (I, III, IV, V or a quarter car).
    damper_curve : (rates, forces) or None
        The damper's force [N] against its elongation rate [m s-1], as
        :attr:`tgvkit.Suspension.damper_curve` takes it (e.g. :data:`tgvkit.timedomain.SEED002_DAMPER`); None:
        the springs alone.
    name : str, optional
        Default ``"<name>, damper on"`` (or ``off``).

    Returns
    -------
    tgvkit.Vehicle
    """
    owner = "with_primary_damper"
    _vehicle(owner, "vehicle", vehicle)
    if vehicle.primary is None:
        raise ValueError(
            f"{owner}: the damper goes in parallel with the primary suspension of each wheelset; "
            f"{vehicle.name or 'the vehicle'} (type {vehicle.vehicle_type}) has none"
        )
    try:
        primary = dataclasses.replace(vehicle.primary, damping=0.0, series_stiffness=None, damper_curve=damper_curve)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"{owner}: damper_curve must be ((rates [m/s]), (forces [N])), a damper's table; got "
            f"{damper_curve!r}: {exc}"
        ) from None
    if name is None:
        name = f"{vehicle.name or 'vehicle'}, damper {'on' if damper_curve is not None else 'off'}"
    return dataclasses.replace(vehicle, primary=primary, name=name)


def damper_force(suspension: Suspension, rate) -> np.ndarray:
    """The force [N] of a suspension's damper at elongation rates ``rate`` [m s-1], as
    :class:`tgvkit.Suspension` defines it: its ``damper_curve`` (piecewise linear between the table's points,
    extended linearly beyond the last two at each end, odd where the table is given for rates >= 0), else its
    viscous damping ``c rate``; 0 for a spring alone.

    Parameters
    ----------
    suspension : tgvkit.Suspension
        Not a damper with a series stiffness (eq. 2 of [TGV]): its force depends on the element's history, not
        on the rate alone.
    rate : array_like
        Elongation rates [m s-1].

    Returns
    -------
    numpy.ndarray
        The damper's force [N], positive when it resists a positive rate, the shape of ``rate``.
    """
    owner = "damper_force"
    if not isinstance(suspension, Suspension):
        raise TypeError(f"{owner}: suspension must be a tgvkit.Suspension; got {type(suspension).__name__}")
    rate = np.asarray(rate)
    if rate.dtype.kind not in "iuf" or not np.all(np.isfinite(rate)):
        raise ValueError(f"{owner}: rate must be finite real numbers [m/s]; got {_validate._short(rate)}")
    rate = rate.astype(float)
    if suspension.damper_curve is not None:
        rates, forces = (np.asarray(c, dtype=float) for c in suspension.damper_curve)
        force = np.interp(rate, rates, forces)
        low = (forces[1] - forces[0]) / (rates[1] - rates[0])
        high = (forces[-1] - forces[-2]) / (rates[-1] - rates[-2])
        force = np.where(rate < rates[0], forces[0] + low * (rate - rates[0]), force)
        return np.where(rate > rates[-1], forces[-1] + high * (rate - rates[-1]), force)
    if suspension.series_stiffness is not None and suspension.damping > 0:
        raise ValueError(
            f"{owner}: a damper with a series stiffness ({suspension.series_stiffness:g} N/m) has a "
            "force that depends on its history, not on the elongation rate alone"
        )
    return suspension.damping * rate
