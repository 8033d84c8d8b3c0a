"""Vertical track dynamics on a rigid foundation or on the layered ground: receptances, moving loads and
critical speeds ([TGV] sections 2.2, 3.4.1-3.4.4; [Kouroussis2014] eqs. (7)-(16)).

The model, so far in one module, :mod:`tgvkit.track.critical`; every name is importable from
``tgvkit.track``.
"""

from __future__ import annotations

from .critical import *  # noqa: F403
from .critical import (CONE_LEVELS, CONE_POINTS, CONE_SCAN, DEFINITIONS, DEFLECTION_POINTS_PER_DECADE,  # noqa: F401
                       END_CORRECTION, FOUNDATIONS, GRADED_CELLS, GRADED_CELLS_PAST_BRANCH, GRADING,
                       MOVING_LOADS_CHUNK, OUTPUTS, POLE_POINTS, POLE_REFINE_STEPS, TRACKS, __all__, _vertex)
