"""Layered viscoelastic ground (a package; its modules are being split by sub-model)."""

from .rectangle_load import *  # noqa: F401,F403
from .rectangle_load import (COMPONENTS, MAX_HANKEL_NODES, ORIGIN_LEVELS, RIDGE_DECAY,  # noqa: F401
                             RIDGE_WARNING_WIDTH, SERIAL_DISPERSION, __all__, _rectangle_static_fields, wavenumbers)
