"""Parameters of a train: an ordered consist of vehicles, its axle positions and static axle loads.

All quantities are SI (m, N). The class is a frozen dataclass: build a
variant with :func:`dataclasses.replace`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validate as v
from .vehicle import Vehicle

__all__ = ["Train"]


@dataclass(frozen=True)
class Train:
    """An ordered consist of vehicles, giving every axle position and axle load.

    Positions: the first vehicle's centre is at x = 0; the train runs toward
    +x, so later vehicles lie at negative x. Wheelsets are numbered from the
    front of the train.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        The vehicles, leading one first.
    spacing : float or sequence of float, optional
        Distance between the centres of consecutive vehicles [m] (one value for
        all, or one per junction). Needed for every junction that is not
        articulated; at an articulated junction it follows from the bogie
        spacings (and is checked if given).
    articulated : bool or sequence of bool, optional
        Per junction: the rear bogie of one vehicle and the front bogie of
        the next are one shared (Jacobs) bogie. Those wheelsets are counted
        once; their static load is the sum of the two bodies' shares plus the
        mean of the two vehicles' bogie and wheelset shares (each vehicle's
        :meth:`Vehicle.shared_wheelset_loads`, the rule of
        :data:`~tgvkit.params.SHARED_BOGIE_FRACTION`).
    axle_loads : sequence of float, optional
        Published static axle loads [N], one per (physical) wheelset, where the
        vehicle types cannot represent the consist's load distribution (for
        example an articulated tram on single-axle-load data).
    name : str
        Label.
    """

    vehicles: tuple
    spacing: tuple | None = None
    articulated: tuple | None = None
    axle_loads: tuple | None = None
    name: str = ""
    _layout: tuple = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self):
        vehicles = (self.vehicles,) if isinstance(self.vehicles, Vehicle) else tuple(self.vehicles)
        if not vehicles:
            raise ValueError("Train.vehicles must hold at least one Vehicle; got none")
        for i, veh in enumerate(vehicles):
            if not isinstance(veh, Vehicle):
                raise TypeError(f"Train.vehicles[{i}] must be a Vehicle; got {type(veh).__name__}")
        n = len(vehicles) - 1
        object.__setattr__(self, "vehicles", vehicles)

        art = self.articulated
        art = (bool(art),) * n if art is None or isinstance(art, (bool, np.bool_)) else tuple(bool(a) for a in art)
        if len(art) != n:
            raise ValueError(f"Train.articulated must have one entry per junction ({n}); got {len(art)}")
        for i, a in enumerate(art):
            if a and not (vehicles[i].number_of_bogies == 2 and vehicles[i + 1].number_of_bogies == 2):
                raise ValueError(
                    f"Train.articulated[{i}] needs bogie vehicles (types 1-3) on both sides; got types "
                    f"{vehicles[i].vehicle_type} and {vehicles[i + 1].vehicle_type}"
                )
        object.__setattr__(self, "articulated", art)

        sp = self.spacing
        if sp is None:
            sp = (None,) * n
        elif isinstance(sp, (int, float, np.floating, np.integer)) and not isinstance(sp, bool):
            sp = (sp,) * n
        elif isinstance(sp, (str, bytes)) or not hasattr(sp, "__iter__"):
            raise TypeError(f"Train.spacing must be a number [m], a sequence of numbers or None; got {sp!r}")
        else:
            sp = tuple(sp)
        if len(sp) != n:
            raise ValueError(f"Train.spacing must have one entry per junction ({n}); got {len(sp)}")
        spacing = []
        for i, s in enumerate(sp):
            front, rear = vehicles[i], vehicles[i + 1]
            if art[i]:
                implied = front.bogie_half_spacing + rear.bogie_half_spacing
                if s is not None and abs(float(s) - implied) > 1e-3:
                    raise ValueError(
                        f"Train.spacing[{i}] must equal the sum of the bogie half spacings ({implied:g} m) at an "
                        f"articulated junction; got {s!r}"
                    )
                if abs(front.wheelset_half_spacing - rear.wheelset_half_spacing) > 1e-3:
                    raise ValueError(
                        f"Train.articulated[{i}]: a shared bogie needs the same wheelbase on both vehicles; got "
                        f"{2 * front.wheelset_half_spacing:g} m and {2 * rear.wheelset_half_spacing:g} m"
                    )
                spacing.append(implied)
            else:
                if s is None:
                    raise ValueError(f"Train.spacing[{i}] is needed: junction {i} is not articulated")
                s = v.positive("Train", f"spacing[{i}]", s)
                gap = s + front.wheelset_positions[-1] - rear.wheelset_positions[0]
                if gap <= 0:
                    raise ValueError(
                        f"Train.spacing[{i}] = {s:g} m puts the wheelsets of vehicles {i} and {i + 1} on top of "
                        f"each other; it must exceed {s - gap:g} m"
                    )
                spacing.append(s)
        object.__setattr__(self, "spacing", tuple(spacing))

        # Physical wheelsets: (position, load, members) with members a tuple of (vehicle, local wheelset).
        centres = np.concatenate([[0.0], -np.cumsum(spacing)]) if n else np.array([0.0])
        layout = []
        for i, (veh, shared) in enumerate(zip(vehicles, self.shared_bogies)):
            loads = veh.shared_wheelset_loads(shared)
            for j, (x, load) in enumerate(zip(veh.wheelset_positions, loads)):
                if shared[0] and j < 2:
                    # the front bogie of vehicle i is the rear bogie of vehicle i - 1: one wheelset, both shares
                    k = len(layout) - 2 + j
                    p0, l0, members = layout[k]
                    layout[k] = (p0, l0 + float(load), members + ((i, j),))
                else:
                    layout.append((centres[i] + x, float(load), ((i, j),)))
        if self.axle_loads is not None:
            loads = tuple(v.positive("Train", f"axle_loads[{k}]", a) for k, a in enumerate(self.axle_loads))
            if len(loads) != len(layout):
                raise ValueError(f"Train.axle_loads must have one value per wheelset ({len(layout)}); got {len(loads)}")
            layout = [(p, a, m) for (p, _, m), a in zip(layout, loads)]
            object.__setattr__(self, "axle_loads", loads)
        object.__setattr__(self, "_layout", tuple(layout))
        if not isinstance(self.name, str):
            raise TypeError(f"Train.name must be a string; got {type(self.name).__name__}")

    @property
    def shared_bogies(self) -> tuple:
        """For every vehicle, whether its (front, rear) bogie is a Jacobs bogie shared with its neighbour.

        The ``shared`` argument of :meth:`Vehicle.shared_wheelset_loads`,
        :meth:`Vehicle.bogie_fractions` and :func:`tgvkit.vehicle.assemble`.
        """
        art, last = self.articulated, len(self.vehicles) - 1
        return tuple((i > 0 and art[i - 1], i < last and art[i]) for i in range(last + 1))

    @property
    def vehicle_positions(self) -> np.ndarray:
        """x of each vehicle centre [m]."""
        return np.concatenate([[0.0], -np.cumsum(self.spacing)]) if self.spacing else np.array([0.0])

    @property
    def wheelset_positions(self) -> np.ndarray:
        """x of every wheelset at t = 0 [m] ([TGV] a_1 ... a_M), leading first."""
        return np.array([p for p, _, _ in self._layout])

    @property
    def wheelset_loads(self) -> np.ndarray:
        """Static load of every wheelset on the rails [N]."""
        return np.array([a for _, a, _ in self._layout])

    @property
    def wheelset_members(self) -> tuple:
        """For every wheelset, the (vehicle index, wheelset index in the vehicle) pairs it stands for."""
        return tuple(m for _, _, m in self._layout)

    @property
    def number_of_wheelsets(self) -> int:
        return len(self._layout)

    @property
    def length(self) -> float:
        """Distance from the leading to the trailing wheelset [m]."""
        x = self.wheelset_positions
        return float(x[0] - x[-1])

    def to_dataframe(self):
        """The axle layout as a DataFrame: position [m], load [N] and vehicle of every wheelset."""
        import pandas as pd

        rows = []
        for k, (p, a, members) in enumerate(self._layout):
            names = " + ".join(self.vehicles[i].name or f"vehicle {i}" for i, _ in members)
            rows.append({"wheelset": k + 1, "position": p, "load": a, "vehicle": names})
        return pd.DataFrame(rows).set_index("wheelset")
