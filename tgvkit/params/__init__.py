"""Parameters of the ground, the track, the suspensions, the vehicles and the train, validated on creation.

All quantities are SI (m, kg, N, Pa, s). The classes are frozen dataclasses:
build a variant with :func:`dataclasses.replace` (or :func:`replace`). Bad
input raises a ``ValueError`` (or ``TypeError``) naming the field, the value
and what is allowed; nothing passes through to become NaN later.

One module per family: :mod:`~tgvkit.params.ground` (``Layer``, ``Ground``),
:mod:`~tgvkit.params.track` (the track types), :mod:`~tgvkit.params.vehicle`
(``Suspension``, ``Vehicle`` and the vehicle types) and
:mod:`~tgvkit.params.train` (``Train``). Every name is importable from
``tgvkit.params`` as well.
"""

from __future__ import annotations

import dataclasses

from .ground import Ground, Layer
from .track import BallastedTrack, EmbankmentTrack, LateralTrack, SlabTrack, TorsionalTrack
from .train import Train
from .vehicle import GRAVITY, SHARED_BOGIE_FRACTION, VEHICLE_DOFS, VEHICLE_TYPE_NAMES, Suspension, Vehicle


def replace(obj, **changes):
    """A copy of a parameter object with some fields changed, validated again."""
    return dataclasses.replace(obj, **changes)


__all__ = [
    "GRAVITY",
    "SHARED_BOGIE_FRACTION",
    "Layer",
    "Ground",
    "BallastedTrack",
    "LateralTrack",
    "TorsionalTrack",
    "SlabTrack",
    "EmbankmentTrack",
    "Suspension",
    "Vehicle",
    "Train",
    "VEHICLE_DOFS",
    "VEHICLE_TYPE_NAMES",
    "replace",
]
