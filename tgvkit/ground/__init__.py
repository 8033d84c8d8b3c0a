"""Layered viscoelastic ground: wave speeds, the exact Rayleigh speed and the wavenumber-domain
flexibility of layers over a half-space or a rigid base ([TGV] section 2.4), the ground's responses to
point, rectangular and strip loads, its surface-wave modes and its tables.

One module per sub-model, each importing only those above it in this list:

- :mod:`tgvkit.ground.layers`: the ground as the kernels take it, the damping helpers (:func:`damped`)
  and :class:`GridWarning`;
- :mod:`tgvkit.ground.green`: the flexibility (the Green's functions) and its static limits;
- :mod:`tgvkit.ground.modes`: the surface-wave modes (:func:`dispersion`, :func:`phase_velocities`);
- :mod:`tgvkit.ground.tables`: the flexibility tabulated (:func:`tabulate`, the lines of one frequency);
- :mod:`tgvkit.ground.point_load`: a point load's response by Hankel transform;
- :mod:`tgvkit.ground.rectangle_load`: a rectangular load's response, moving or not, on a wavenumber grid;
- :mod:`tgvkit.ground.quadrature`: the quadrature in gamma of the strip integrals;
- :mod:`tgvkit.ground.strip`: the compliance under a strip load (:func:`strip_compliance`, also
  :mod:`tgvkit.coupling`'s).

The flexibility comes from the stiffness-matrix method of Kausel and Roesset
(1981) in the kernels of :mod:`tgvkit._kernels.ground`; see docs/model.md.
"""

from ..params import Ground, Layer
from ..waves import rayleigh_speed

# names not in __all__ that code, tests and docs reach here (tg.ground.MAX_HANKEL_NODES, ...)
from .green import (
    COMPONENTS,  # noqa: F401
    flexibility,
    radial,
    static_constants,
    vertical_compliance,
    vertical_radial,  # noqa: F401
)
from .layers import (
    GridWarning,
    damped,
    kernel_arrays,
    wavenumbers,  # noqa: F401
)
from .modes import (
    SERIAL_DISPERSION,  # noqa: F401
    dispersion,
    mode_count,
    phase_velocities,
    secular,
)
from .point_load import (
    MAX_HANKEL_NODES,  # noqa: F401
    point_load_response,
)
from .rectangle_load import (  # noqa: F401
    ORIGIN_LEVELS,
    RIDGE_DECAY,
    RIDGE_WARNING_WIDTH,
    _rectangle_static_fields,  # noqa: F401 (tests/test_ground.py checks it)
    default_grid,
    load_response,
)
from .strip import strip_compliance
from .tables import GroundTable, TableTooLarge, tabulate

__all__ = [
    "Layer",
    "Ground",
    "rayleigh_speed",
    "flexibility",
    "vertical_compliance",
    "dispersion",
    "phase_velocities",
    "secular",
    "mode_count",
    "kernel_arrays",
    "point_load_response",
    "load_response",
    "default_grid",
    "GridWarning",
    "strip_compliance",
    "GroundTable",
    "tabulate",
    "static_constants",
    "TableTooLarge",
    "damped",
    "radial",
]
