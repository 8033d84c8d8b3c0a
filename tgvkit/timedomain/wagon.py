"""The Shimms freight wagon of [Buonsanti] with its vertical dampers, for the time-domain model."""

from __future__ import annotations

import dataclasses

from .. import database
from ..params import Suspension, Vehicle

__all__ = ["SEED002_DAMPER", "seed002_wagon"]

#: The force-velocity law [m s-1, N] assumed for the vertical damper of each axle box pair (one per wheelset),
#: [Buonsanti] Figure 7 being lost in the extraction: a hydraulic damper of 30 kN s/m up to a blow-off at 0.1 m/s,
#: 5 kN s/m beyond (odd in the velocity). With the primary spring of 6.17e5 N/m per wheelset it damps the
#: body's bounce by 24 % (tare, 1.55 Hz) and 12 % (laden, 0.78 Hz) of critical.
SEED002_DAMPER = ((0.0, 0.1, 1.0), (0.0, 3.0e3, 7.5e3))


def seed002_wagon(*, laden: bool = False, damper: bool = True) -> Vehicle:
    """The Shimms wagon of [Buonsanti] (Tabs. 1-2), tare or laden, with or without its vertical dampers.

    The database entries ``"Shimms wagon (tare)"`` and ``"Shimms wagon (laden)"``
    (a TGV type III vehicle: the secondary suspension of 1e10 N/m pins the
    bogies to the body; see their notes for the assumed geometry), with the
    non-linear damper :data:`SEED002_DAMPER` in parallel with each wheelset's
    primary spring when ``damper`` is true. [Buonsanti] says the vertical
    dampers are "viscous non-linear elements" with the law of its Figure 7,
    which the extraction lost: the law here is assumed, not the paper's.

    Parameters
    ----------
    laden : bool
        100 t body (laden) or 22 t (tare).
    damper : bool
        With the vertical dampers (default) or without (the undamped case of [Buonsanti]).
    """
    vehicle = database.vehicle("Shimms wagon (laden)" if laden else "Shimms wagon (tare)")
    if not damper:
        return vehicle
    primary = Suspension(vehicle.primary.stiffness, damper_curve=SEED002_DAMPER)
    return dataclasses.replace(
        vehicle, primary=primary, name=f"{vehicle.name}, vertical dampers (assumed law, [Buonsanti] Figure 7 lost)"
    )
