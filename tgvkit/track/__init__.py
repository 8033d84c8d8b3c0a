"""Vertical track dynamics on a rigid foundation or on the layered ground: receptances, moving loads and
critical speeds ([TGV] sections 2.2, 3.4.1-3.4.4; [Kouroussis2014] eqs. (7)-(16)).

One module per sub-model, each using only those above it:

- :mod:`~tgvkit.track.stiffness`: the track's structure, rail, pads, sleepers or slab, ballast and
  embankment as beams coupled by springs ([TGV] Figure 7), its dynamic stiffness per unit length and what
  follows from it alone (the Winkler critical speed, the supports' loss factor); the lateral and torsional
  tracks in their generalised coordinates;
- :mod:`~tgvkit.track.free_waves`: the track's own waves, the poles of its receptance on a rigid
  foundation under a moving harmonic load and the free bending waves of the undamped track;
- :mod:`~tgvkit.track.receptances`: the rail and interface receptances in the wavenumber domain, on a
  rigid foundation or coupled to the ground by its strip compliance ([TGV] ``icouple``), and the rows
  where the ground's dynamics matter;
- :mod:`~tgvkit.track.wavenumbers`: the wavenumber grids of the track's integrals over beta;
- :mod:`~tgvkit.track.tables`: the ground tables that cover those integrals;
- :mod:`~tgvkit.track.loads`: loads moving along the rail, in the frame moving with the load, and the
  receptance in x;
- :mod:`~tgvkit.track.critical`: the critical speed by both definitions (the coupled one from the rail
  deflection, Mezher's crossing) and the dispersion curves they rest on;
- :mod:`~tgvkit.track.ground_field`: the ground's displacement under loads moving along the track and
  under a train's axle loads ([TGV] outputs 0-2).

Every name is importable from ``tgvkit.track`` as well. The constants re-exported here are read in the
module that defines them: a study that changes one sets it there (e.g.
``tgvkit.track.wavenumbers.POLE_POINTS``).
"""

from __future__ import annotations

from .critical import (
    CONE_LEVELS,
    DEFINITIONS,
    DEFLECTION_POINTS_PER_DECADE,
    _vertex,
    critical_speed,
    crossing,
    dispersion,
    rail_deflection,
)
from .free_waves import FOUNDATIONS, free_wavenumbers, track_poles
from .ground_field import ground_response, train_ground_response, wavenumber_ground_response
from .loads import MOVING_LOADS_CHUNK, moving_load, moving_loads, moving_loads_between, progress, receptance
from .receptances import OUTPUTS, summed_rows, wavenumber_receptance
from .stiffness import (
    TRACKS,
    decoupled_wavenumber,
    dynamic_stiffness,
    embankment_stiffness,
    strip_load,
    support_loss_factor,
    winkler_critical_speed,
)
from .tables import ground_table, table_coverage
from .wavenumbers import (
    CONE_POINTS,
    CONE_SCAN,
    END_CORRECTION,
    GRADED_CELLS,
    GRADED_CELLS_PAST_BRANCH,
    GRADING,
    POLE_POINTS,
    POLE_REFINE_STEPS,
    default_wavenumbers,
    midpoint_grid,
)

__all__ = [
    "dynamic_stiffness",
    "strip_load",
    "decoupled_wavenumber",
    "embankment_stiffness",
    "winkler_critical_speed",
    "support_loss_factor",
    "track_poles",
    "free_wavenumbers",
    "wavenumber_receptance",
    "summed_rows",
    "default_wavenumbers",
    "midpoint_grid",
    "ground_table",
    "table_coverage",
    "moving_load",
    "moving_loads",
    "moving_loads_between",
    "receptance",
    "progress",
    "critical_speed",
    "crossing",
    "rail_deflection",
    "dispersion",
    "ground_response",
    "wavenumber_ground_response",
    "train_ground_response",
]
