"""Time-domain vehicle/track model of seeds 003 and 004: the discretely supported rail (so far its
frequency-domain receptance and track modes; the simulation is issue 12, items 3-6)."""

from __future__ import annotations

from .track import (DiscreteTrack, seed003_soil, seed003_track, seed004_track, track_modes, track_receptance,
                    wolf_foundation)

__all__ = ["DiscreteTrack", "seed003_soil", "seed003_track", "seed004_track", "track_modes", "track_receptance",
           "wolf_foundation"]
