"""The track-ground coupling (a package; its modules are being split by sub-model)."""

from .transfer import *  # noqa: F401,F403
from .transfer import (FFT_MAX_OVERSAMPLING, FFT_MAX_POINTS, FFT_MIN_OFFSETS, GRADING_WORTH,  # noqa: F401
                       INTERLEAVE_STRIDE, LINE_ALIGN, LINE_CACHE_NODES, MAX_GRADED_MODES, STATIC_CHUNK, GridWarning,
                       Ground, GroundTable, TableTooLarge, __all__, _line_cache, kernel_arrays, phase_velocities,
                       static_constants, tabulate)
