"""The track-ground coupling: strip compliances, the transfer from the track's interface force to the ground
at offsets across the track, and the ground table a set of rows needs ([TGV] section 2.3, ``chbar``,
``icouple = 1``).

The track meets the ground on the strip ``|y| <= b``. For fields
``exp(i (omega t + beta x))`` along the track, the ground enters the track
through the strip compliance

.. math::

    \\tilde H(\\beta, \\omega) = \\frac{1}{2\\pi} \\int G_{zz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\, d\\gamma,

the centre-line displacement per unit force per unit length spread over the
strip (``Q = sinc(gamma b)``), and the force per unit length ``F(beta)`` that
the track puts on the ground reaches a point at offset y as

.. math::

    \\tilde u_i(\\beta, y) = \\frac{F(\\beta)}{2\\pi} \\int G_{iz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\,
    e^{i \\gamma y}\\, d\\gamma .

The strip compliance is a property of the ground under a strip load: it lives
in :mod:`tgvkit.ground.strip` (with its quadrature, :mod:`tgvkit.ground.quadrature`,
and the ground's lines of one frequency, :mod:`tgvkit.ground.tables`) and is
re-exported here. This package adds the transfer to the offsets
(:mod:`tgvkit.coupling.transfer`), the closed forms of its static and dynamic
parts (:mod:`tgvkit.coupling.closed_forms`) and is the one place that decides
which wavenumbers and phase velocities a ground table
(:func:`tgvkit.ground.tabulate`) must cover for them (:mod:`tgvkit.coupling.tables`:
:func:`coverage`, :func:`table_for`). Points a table does not cover are
evaluated directly, never extrapolated.

Quadrature (per row ``(beta_i, omega_i)``, :func:`strip_quadrature`):
3-point Gauss-Legendre panels on segments in gamma: a fine segment near 0 (the static part
``1/sqrt(beta^2 + gamma^2)`` varies on the scale beta), the surface-wave poles
(two points per half-width ``eta |omega| / (2 c_max)``), the layering
(the remainder varies on the scale of the thinnest layer), then the smooth tail.
On the surface the static field of the top material, regularised at small k
(``A / sqrt(k^2 + kappa^2)``, ``kappa = |omega| / c_R``), is subtracted from
the integrand and added back in closed form (:func:`static_transfer`), so the
truncated tail of the gamma integral costs nothing.
"""

# names not in __all__ that were reachable here before the split (tg.coupling.tabulate, the constants, ...)
from ..ground import (
    GridWarning,
    GroundTable,
    TableTooLarge,
    damped,
    kernel_arrays,
    phase_velocities,  # noqa: F401
    static_constants,
    tabulate,
)
from ..ground.quadrature import GRADING_WORTH, MAX_GRADED_MODES, strip_quadrature  # noqa: F401
from ..ground.strip import (  # noqa: F401
    INTERLEAVE_STRIDE,
    STATIC_CHUNK,
    STRIP_LOADS,
    dynamic_coefficient,
    note_floor,
    second_coefficient,
    static_error,
    strip_compliance,
    strip_integral,
    strip_lined_rows,
)
from ..ground.tables import (  # noqa: F401
    LINE_ALIGN,
    LINE_CACHE_NODES,
    _line_cache,  # noqa: F401 (tests/test_coupling.py clears it)
    line_plan,
    line_step,
)
from ..params import Ground  # noqa: F401
from .closed_forms import dynamic_constants, dynamic_transfer, static_transfer
from .tables import coverage, table_for, tables_for
from .transfer import (  # noqa: F401
    FFT_MAX_OVERSAMPLING,
    FFT_MAX_POINTS,
    FFT_MIN_OFFSETS,
    gamma_reach,
    ground_transfer,
    lined_rows,
    transfer_quadrature,
)

__all__ = [
    "STRIP_LOADS",
    "strip_compliance",
    "strip_integral",
    "strip_quadrature",
    "transfer_quadrature",
    "ground_transfer",
    "static_transfer",
    "dynamic_transfer",
    "dynamic_constants",
    "coverage",
    "table_for",
    "tables_for",
    "gamma_reach",
    "line_step",
    "line_plan",
    "lined_rows",
    "strip_lined_rows",
    "damped",
    "note_floor",
    "dynamic_coefficient",
    "second_coefficient",
    "static_error",
]
