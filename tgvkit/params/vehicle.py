"""Parameters of the suspensions and the vehicles ([TGV] Table 1), validated on creation.

All quantities are SI (m, kg, N, s). The classes are frozen dataclasses:
build a variant with :func:`dataclasses.replace`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .. import _validate as v
from ..damping import modulus_factor

__all__ = ["GRAVITY", "SHARED_BOGIE_FRACTION", "Suspension", "Vehicle", "VEHICLE_DOFS", "VEHICLE_TYPE_NAMES"]


#: Standard gravity [m s-2], used for static axle loads.
GRAVITY = 9.80665

#: The fraction of a shared (Jacobs) bogie's own properties that each of the two vehicles on it carries: the
#: bogie's mass and pitch inertia, its wheelsets' masses, its primary suspensions and the static load of that
#: running gear. Each vehicle assembles its own copy of the bogie at this fraction and the copies are tied
#: together (:func:`tgvkit.interaction.train_receptance`), so the pair is one bogie of the mean properties.
#: The one place the rule is written: :meth:`Vehicle.bogie_fractions` applies it.
SHARED_BOGIE_FRACTION = 0.5


@dataclass(frozen=True)
class Suspension:
    """A vertical suspension element ([TGV] eqs. (1)-(2), Figure 6).

    Dynamic stiffness at angular frequency Omega:

    .. math::

        k(\\Omega) = k_s (1 + i \\eta\\, \\mathrm{sgn}\\,\\Omega) + i \\Omega c
        \\qquad \\text{(eq. 1, spring and dashpot in parallel)}

        k(\\Omega) = k_s (1 + i \\eta\\, \\mathrm{sgn}\\,\\Omega)
                     + \\frac{i \\Omega c\\, k'}{k' + i \\Omega c}
        \\qquad \\text{(eq. 2, dashpot with its own series stiffness } k')

    Eq. (2) of [TGV] is printed with ``k_s + i Omega c`` in the
    denominator; that form tends to ``k'`` instead of ``k_s`` when the damper
    is removed (c -> 0), so the denominator here is ``k' + i Omega c`` (spring
    in parallel with the damper and series spring).

    Parameters
    ----------
    stiffness : float
        Spring stiffness k_s [N m-1], >= 0.
    damping : float
        Viscous damping coefficient c [N s m-1], >= 0.
    series_stiffness : float or None
        Stiffness k' in series with the damper [N m-1] (eq. 2); None for eq. (1).
    loss_factor : float
        Hysteretic loss factor of the spring, >= 0.
    damper_curve : (velocities, forces) or None
        A non-linear dashpot ([Buonsanti] Figure 7): its force [N] against the
        elongation rate [m s-1] as a table, piecewise linear between the
        points and extended linearly beyond the last two at each end.
        Velocities strictly increasing; when they are all >= 0 the table must
        start at (0, 0) and is extended to negative velocities by odd
        symmetry, ``F(-v) = -F(v)``. The time-domain simulation
        (:func:`tgvkit.timedomain.simulate`) uses the curve; the frequency
        domain uses its linearisation about zero velocity, the slope at 0,
        which becomes ``damping`` (give ``damping`` 0 or that slope). Not
        with ``series_stiffness``.
    """

    stiffness: float
    damping: float = 0.0
    series_stiffness: float | None = None
    loss_factor: float = 0.0
    damper_curve: tuple | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "stiffness", v.positive("Suspension", "stiffness", self.stiffness, allow_zero=True))
        set_(self, "damping", v.positive("Suspension", "damping", self.damping, allow_zero=True))
        set_(self, "loss_factor", v.positive("Suspension", "loss_factor", self.loss_factor, allow_zero=True))
        if self.series_stiffness is not None:
            set_(self, "series_stiffness", v.positive("Suspension", "series_stiffness", self.series_stiffness))
        if self.damper_curve is not None:
            set_(self, "damper_curve", _damper_curve(self.damper_curve))
            if self.series_stiffness is not None:
                raise ValueError("Suspension.damper_curve cannot be combined with series_stiffness; got both")
            slope = _curve_slope_at_zero(*self.damper_curve)
            if self.damping == 0:
                set_(self, "damping", slope)
            elif not math.isclose(self.damping, slope, rel_tol=1e-9):
                raise ValueError(
                    f"Suspension.damping must be 0 or the damper_curve's slope at zero velocity ({slope!r} N s/m), "
                    f"its linearisation for the frequency domain; got damping={self.damping!r}"
                )
        if self.stiffness == 0 and self.damping == 0:
            raise ValueError("Suspension needs a stiffness or a damping > 0; got both 0")

    def dynamic_stiffness(self, angular_frequency) -> np.ndarray:
        """Complex dynamic stiffness k(Omega) [N m-1] at angular frequencies Omega [rad s-1]."""
        w = np.asarray(angular_frequency, dtype=float)
        k = self.stiffness * modulus_factor(self.loss_factor, w)
        if self.damping > 0:
            if self.series_stiffness is None:
                k = k + 1j * w * self.damping
            else:
                iwc = 1j * w * self.damping
                k = k + iwc * self.series_stiffness / (self.series_stiffness + iwc)
        return k

    def scaled(self, factor: float) -> Suspension:
        """The element whose dynamic stiffness is ``factor`` times this one's, at every frequency.

        The stiffness k_s, the damping c and the series stiffness k' are all
        multiplied by ``factor``, the loss factor is kept, so that eqs. (1)-(2)
        give ``k(Omega) -> factor k(Omega)``. A vehicle's copy of a shared
        (Jacobs) bogie holds its primary suspensions scaled this way by
        :data:`SHARED_BOGIE_FRACTION`.

        Parameters
        ----------
        factor : float
            The scale factor, > 0.
        """
        f = v.positive("Suspension.scaled", "factor", factor)
        if f == 1.0:
            return self
        series = None if self.series_stiffness is None else f * self.series_stiffness
        return dataclasses.replace(
            self, stiffness=f * self.stiffness, damping=f * self.damping, series_stiffness=series
        )


def _damper_curve(curve) -> tuple:
    """The validated (velocities, forces) table of a non-linear damper, as two tuples of floats."""
    owner = "Suspension.damper_curve"
    try:
        vel, force = curve
    except (TypeError, ValueError):
        raise ValueError(f"{owner} must be a pair (velocities [m/s], forces [N]); got {curve!r}") from None
    vel = v.array(f"{owner} velocities", vel)
    force = v.array(f"{owner} forces", force)
    if vel.ndim != 1 or force.shape != vel.shape or vel.size < 2:
        raise ValueError(
            f"{owner}: velocities and forces must be 1-D of the same length >= 2; got shapes "
            f"{vel.shape} and {force.shape}"
        )
    if np.any(np.diff(vel) <= 0):
        raise ValueError(f"{owner}: velocities must be strictly increasing; got {vel.tolist()}")
    if vel[0] >= 0:
        if vel[0] != 0 or force[0] != 0:
            raise ValueError(
                f"{owner}: a table of velocities >= 0 must start at (0, 0) (it is extended by odd "
                f"symmetry); got ({float(vel[0])!r}, {float(force[0])!r})"
            )
        vel = np.concatenate([-vel[:0:-1], vel])
        force = np.concatenate([-force[:0:-1], force])
    if not vel[0] < 0 < vel[-1] or abs(np.interp(0.0, vel, force)) > 1e-12 * np.max(np.abs(force)):
        raise ValueError(
            f"{owner}: the table must span zero velocity with zero force there; got velocities "
            f"{vel.tolist()} and forces {force.tolist()}"
        )
    slopes = np.diff(force) / np.diff(vel)
    if np.any(slopes < 0):
        raise ValueError(
            f"{owner}: the force must not decrease with velocity (a damper dissipates); got forces {force.tolist()}"
        )
    return tuple(float(x) for x in vel), tuple(float(x) for x in force)


def _curve_slope_at_zero(vel, force) -> float:
    """The slope dF/dv of the table at v = 0 (the mean of the two sides where 0 is a table point)."""
    vel, force = np.asarray(vel), np.asarray(force)
    slopes = np.diff(force) / np.diff(vel)
    j = int(np.searchsorted(vel, 0.0, side="right")) - 1
    j = min(max(j, 0), slopes.size - 1)
    if vel[j] == 0.0 and j > 0:
        return float(0.5 * (slopes[j - 1] + slopes[j]))
    return float(slopes[j])


#: Degrees of freedom of each vehicle type ([TGV] eqs. (3)-(7), Table 1), and the
#: 3-dof quarter car of [Kouroussis2012] eq. (1).
VEHICLE_DOFS = {
    1: (
        "body_bounce",
        "body_pitch",
        "bogie1_bounce",
        "bogie1_pitch",
        "bogie2_bounce",
        "bogie2_pitch",
        "wheelset1",
        "wheelset2",
        "wheelset3",
        "wheelset4",
    ),
    2: ("body_bounce", "body_pitch", "bogie1_bounce", "bogie1_pitch", "bogie2_bounce", "bogie2_pitch"),
    3: (
        "body_bounce",
        "body_pitch",
        "bogie1_pitch",
        "bogie2_pitch",
        "wheelset1",
        "wheelset2",
        "wheelset3",
        "wheelset4",
    ),
    4: ("body_bounce", "body_pitch", "wheelset1", "wheelset2"),
    5: ("body_bounce", "wheelset1"),
    "quarter": ("body_bounce", "bogie_bounce", "wheelset1"),
}

VEHICLE_TYPE_NAMES = {
    1: "I: body on two bogies, primary and secondary suspensions",
    2: "II: body on two bogies, secondary suspension only",
    3: "III: body on two bogies, primary suspension only",
    4: "IV: two-axle vehicle",
    5: "V: single-axle vehicle",
    "quarter": "quarter car: body, bogie and wheelset ([Kouroussis2012] eq. 1)",
}

# Which fields each type needs ("required"), may leave at 0 ("optional") or must leave unset.
_TYPE_FIELDS = {
    1: dict(
        required=("body_mass", "bogie_mass", "wheelset_mass", "bogie_half_spacing", "wheelset_half_spacing"),
        optional=("body_pitch_inertia", "bogie_pitch_inertia"),
        suspensions=("primary", "secondary"),
    ),
    2: dict(
        required=("body_mass", "bogie_mass", "wheelset_mass", "bogie_half_spacing", "wheelset_half_spacing"),
        optional=("body_pitch_inertia", "bogie_pitch_inertia"),
        suspensions=("secondary",),
    ),
    3: dict(
        required=("body_mass", "wheelset_mass", "bogie_half_spacing", "wheelset_half_spacing"),
        optional=("body_pitch_inertia", "bogie_mass", "bogie_pitch_inertia"),
        suspensions=("primary",),
    ),
    4: dict(
        required=("body_mass", "wheelset_mass", "wheelset_half_spacing"),
        optional=("body_pitch_inertia",),
        suspensions=("primary",),
    ),
    5: dict(required=("body_mass", "wheelset_mass"), optional=(), suspensions=("primary",)),
    "quarter": dict(
        required=("body_mass", "bogie_mass", "wheelset_mass"), optional=(), suspensions=("primary", "secondary")
    ),
}

_GEOMETRY_FIELDS = (
    "body_mass",
    "wheelset_mass",
    "body_pitch_inertia",
    "bogie_mass",
    "bogie_pitch_inertia",
    "bogie_half_spacing",
    "wheelset_half_spacing",
)


@dataclass(frozen=True)
class Vehicle:
    """A vertical multi-rigid-body vehicle of one of the TGV types ([TGV] Table 1, Figures 1-5).

    Coordinates: x along the track, positive forward (the direction of
    travel), measured from the vehicle's centre (midway between its bogies or
    axles); vertical displacements positive downward; pitch angles positive
    when the front goes down, so a point at x on a body of displacement z and
    pitch phi moves by ``z + x phi``. Wheelset 1 is the leading one.

    Parameters
    ----------
    vehicle_type : {1, 2, 3, 4, 5, "quarter"}
        Type I-V of [TGV] (10, 6, 8, 4, 2 degrees of freedom), or the 3-dof
        quarter car of [Kouroussis2012] eq. (1) (body, bogie, wheelset).
    body_mass : float
        Car body mass M_C [kg].
    wheelset_mass : float
        Mass of each wheelset M_W [kg] (types II: rigidly fixed in the bogie frame).
    body_pitch_inertia : float
        Car body pitch inertia J_C [kg m2] (types I-IV; 0 makes the pitch massless).
    bogie_mass : float
        Mass of each bogie frame M_B [kg] (types I-III and quarter car).
    bogie_pitch_inertia : float
        Pitch inertia of each bogie frame J_B [kg m2] (types I-III).
    bogie_half_spacing : float
        Half the distance between bogie centres l_B [m] (types I-III).
    wheelset_half_spacing : float
        Half the wheelbase of a bogie l_W [m] (types I-III), or half the
        distance between the two axles of a type IV vehicle.
    primary : Suspension
        Primary suspension per axle (types I, III, IV, V, quarter car; for type
        V the single suspension between body and wheelset).
    secondary : Suspension
        Secondary suspension per bogie (types I, II, quarter car).
    wheel_radius : float
        Rolling radius R [m], for the Hertz contact stiffness.
    name : str
        Label.
    """

    vehicle_type: int | str
    body_mass: float = 0.0
    wheelset_mass: float = 0.0
    body_pitch_inertia: float = 0.0
    bogie_mass: float = 0.0
    bogie_pitch_inertia: float = 0.0
    bogie_half_spacing: float = 0.0
    wheelset_half_spacing: float = 0.0
    primary: Suspension | None = None
    secondary: Suspension | None = None
    wheel_radius: float = 0.457
    name: str = ""

    def __post_init__(self):
        t = self.vehicle_type
        if isinstance(t, (np.integer,)):
            t = int(t)
            object.__setattr__(self, "vehicle_type", t)
        if isinstance(t, bool) or t not in _TYPE_FIELDS:
            raise ValueError(f"Vehicle.vehicle_type must be one of 1, 2, 3, 4, 5 or 'quarter'; got {t!r}")
        spec = _TYPE_FIELDS[t]
        for name in _GEOMETRY_FIELDS:
            value = v.positive("Vehicle", name, getattr(self, name), allow_zero=True)
            object.__setattr__(self, name, value)
            if name in spec["required"] and value == 0:
                raise ValueError(f"Vehicle.{name} must be > 0 for vehicle type {t} ({VEHICLE_TYPE_NAMES[t]}); got 0")
            if name not in spec["required"] and name not in spec["optional"] and value != 0:
                raise ValueError(
                    f"Vehicle.{name} is not part of vehicle type {t} ({VEHICLE_TYPE_NAMES[t]}); "
                    f"got {value!r}, leave it at 0"
                )
        for name in ("primary", "secondary"):
            value = getattr(self, name)
            if name in spec["suspensions"]:
                if not isinstance(value, Suspension):
                    raise ValueError(
                        f"Vehicle.{name} must be a Suspension for vehicle type {t} ({VEHICLE_TYPE_NAMES[t]}); "
                        f"got {value!r}"
                    )
            elif value is not None:
                raise ValueError(
                    f"Vehicle.{name} is not part of vehicle type {t} ({VEHICLE_TYPE_NAMES[t]}); got {value!r}"
                )
        object.__setattr__(self, "wheel_radius", v.positive("Vehicle", "wheel_radius", self.wheel_radius))
        if t in (1, 2, 3) and self.wheelset_half_spacing >= self.bogie_half_spacing:
            raise ValueError(
                "Vehicle.wheelset_half_spacing must be smaller than bogie_half_spacing (the bogies would "
                f"overlap); got {self.wheelset_half_spacing!r} >= {self.bogie_half_spacing!r}"
            )
        if not isinstance(self.name, str):
            raise TypeError(f"Vehicle.name must be a string; got {type(self.name).__name__}")

    @property
    def degrees_of_freedom(self) -> tuple:
        """Names of the degrees of freedom, in the order of [TGV] eqs. (3)-(7)."""
        return VEHICLE_DOFS[self.vehicle_type]

    @property
    def number_of_wheelsets(self) -> int:
        return {1: 4, 2: 4, 3: 4, 4: 2, 5: 1, "quarter": 1}[self.vehicle_type]

    @property
    def wheelset_positions(self) -> np.ndarray:
        """x of each wheelset relative to the vehicle centre [m], leading wheelset first."""
        lb, lw = self.bogie_half_spacing, self.wheelset_half_spacing
        if self.vehicle_type in (1, 2, 3):
            return np.array([lb + lw, lb - lw, -lb + lw, -lb - lw])
        if self.vehicle_type == 4:
            return np.array([lw, -lw])
        return np.array([0.0])

    @property
    def number_of_bogies(self) -> int:
        return {1: 2, 2: 2, 3: 2, 4: 0, 5: 0, "quarter": 1}[self.vehicle_type]

    @property
    def total_mass(self) -> float:
        """Body, bogies and wheelsets [kg]."""
        return self.body_mass + self.number_of_bogies * self.bogie_mass + self.number_of_wheelsets * self.wheelset_mass

    @property
    def wheelset_loads(self) -> np.ndarray:
        """Static load of each wheelset on the rails [N] (the vehicle is symmetric fore and aft)."""
        return np.full(self.number_of_wheelsets, GRAVITY * self.total_mass / self.number_of_wheelsets)

    @property
    def axle_load(self) -> float:
        """Static load per wheelset [N]."""
        return float(self.wheelset_loads[0])

    @property
    def running_gear_load(self) -> float:
        """Share of one wheelset's static load that comes from its bogie and itself [N]."""
        per_bogie = self.number_of_wheelsets // self.number_of_bogies if self.number_of_bogies else 1
        return GRAVITY * (self.bogie_mass / per_bogie + self.wheelset_mass)

    def bogie_fractions(self, shared=(False, False)) -> tuple:
        """The fraction of each bogie's own properties that this vehicle carries, (front, rear).

        1 for a bogie of its own; :data:`SHARED_BOGIE_FRACTION` (one half) for a
        Jacobs bogie shared with the neighbouring vehicle, which carries the
        other half. A bogie's own properties are its mass and pitch inertia,
        its wheelsets' masses, its primary suspensions and the static load of
        that running gear (:meth:`shared_wheelset_loads`,
        :func:`tgvkit.vehicle.assemble`); the body and the secondary
        suspensions stay whole.

        Parameters
        ----------
        shared : (bool, bool)
            Whether bogie 0 (front) and bogie 1 (rear) are shared; only a
            vehicle on two bogies (types 1-3) can share one.

        Returns
        -------
        tuple of float
            (front, rear) fractions; (1.0, 1.0) when nothing is shared.
        """
        try:
            flags = tuple(shared)
        except TypeError:
            flags = ()
        if len(flags) != 2 or not all(isinstance(s, (bool, np.bool_)) for s in flags):
            raise ValueError(f"shared must be a pair of booleans (front bogie, rear bogie); got {shared!r}")
        if any(flags) and self.number_of_bogies != 2:
            raise ValueError(
                f"shared: vehicle type {self.vehicle_type} ({VEHICLE_TYPE_NAMES[self.vehicle_type]}) has no "
                f"two bogies to share with a neighbour; got shared={shared!r}"
            )
        return tuple(SHARED_BOGIE_FRACTION if s else 1.0 for s in flags)

    def shared_wheelset_loads(self, shared=(False, False)) -> np.ndarray:
        """Static load of each wheelset [N] that this vehicle puts on the rails when some of its bogies are shared.

        The body's share of every wheelset stays whole; of the running gear of
        a shared bogie (:attr:`running_gear_load`, the bogie and the wheelset
        itself) the vehicle carries the fraction of :meth:`bogie_fractions`.
        A wheelset of a Jacobs bogie carries the sum of the two vehicles'
        values (:class:`tgvkit.Train`): both bodies' shares and the mean of the
        two running gears. Wheelset l is on bogie ``l // 2``.

        .. math::

            P_l = \\frac{g M}{N_W} - (1 - f_{\\lfloor l/2 \\rfloor})\\, P_{rg}

        with M the total mass, N_W the number of wheelsets and f the fraction.
        Without shared bogies this is :attr:`wheelset_loads`.
        """
        fractions = np.array(self.bogie_fractions(shared))
        bogie = np.arange(self.number_of_wheelsets) // 2
        return self.wheelset_loads - (1.0 - fractions[bogie]) * self.running_gear_load
