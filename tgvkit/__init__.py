"""tgvkit: train-induced ground vibration, from vehicles to the layered ground.

>>> import tgvkit as tg
>>> coach = tg.database.vehicle("Mk3 coach")
>>> tg.vehicle.natural_frequencies(coach)          # doctest: +SKIP
"""

from . import (constants, contact, coupling, damping, database, examples, freefield, ground, indicators, interaction,
               io, irregularity, params, spectra, study, sweep, timedomain, track, vehicle, waves)
from ._version import __version__
from .params import (
    BallastedTrack,
    EmbankmentTrack,
    Ground,
    LateralTrack,
    Layer,
    SlabTrack,
    TorsionalTrack,
    Suspension,
    Train,
    Vehicle,
)
from .study import Scenario
from .timedomain import DiscreteTrack

__all__ = [
    "__version__",
    "BallastedTrack",
    "EmbankmentTrack",
    "Ground",
    "LateralTrack",
    "Layer",
    "SlabTrack",
    "TorsionalTrack",
    "Suspension",
    "Train",
    "Vehicle",
    "Scenario",
    "DiscreteTrack",
    "constants",
    "contact",
    "coupling",
    "damping",
    "database",
    "examples",
    "freefield",
    "ground",
    "indicators",
    "interaction",
    "io",
    "irregularity",
    "params",
    "spectra",
    "study",
    "sweep",
    "timedomain",
    "track",
    "waves",
    "vehicle",
    "plotting",
]


def __getattr__(name):
    # matplotlib is imported only when a figure is asked for
    if name == "plotting":
        import importlib

        return importlib.import_module(".plotting", __name__)
    raise AttributeError(f"module 'tgvkit' has no attribute {name!r}")
