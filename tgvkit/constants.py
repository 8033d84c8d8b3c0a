"""Named numerical constants of the wavenumber integrals, each with the criterion it comes from.

They set the default grids (docs/model.md); ``refinement=`` of the public
functions scales the steps and ranges they give, and ``tests/test_coupling.py``
holds the defaults within 1 % of refined grids on the reference cases.
"""

#: the surface-wave poles of a layered ground lie at k <= |omega| / c_R,min; a 30 % margin takes in their
#: damped tails (half-width eta / 2 relative) and modes slightly slower than the slowest layer's Rayleigh wave
POLE_MARGIN = 1.3

#: grid points per pole half-width (eta |omega| / (2 c_max)): the gamma step over the poles is
#: eta |omega| / (2 c_max) / POINTS_PER_POLE_HALF_WIDTH; with 3-point Gauss-Legendre panels 2 keeps the strip
#: integrals within 1e-4 of a brute-force sum (tests/test_track.py)
POINTS_PER_POLE_HALF_WIDTH = 2

#: below this loss factor the pole step of the strip quadrature stops shrinking (an undamped ground's poles
#: are integrable singularities there; see the critical-speed issue for the undamped limit)
LOSS_FACTOR_FLOOR_QUADRATURE = 1e-4

#: the strip integrals evaluate a ground with a smaller loss factor (an elastic one) with this one: its
#: surface-wave poles, on the real axis without damping, become peaks of relative half-width 5e-4 that the
#: graded quadrature resolves; results are then within about this floor of the elastic limit
LOSS_FACTOR_FLOOR_ELASTIC = 1e-3
#: a ground table larger than this many bytes is not built (tabulate raises TableTooLarge, and the callers that
#: build tables for themselves evaluate the ground directly instead, with a GridWarning)
TABLE_MEMORY_LIMIT = 2 * 2**30
#: the ground tables and the track's wavenumber grid floor the loss factor here: their size grows as 1/eta^2
LOSS_FACTOR_FLOOR_TABLE = 1e-3
#: a ground table's nodes per half-width of a surface-wave pole (relative half-width eta / 2): steps
#: d ln k = d asinh(v / v0) = eta / 8 keep its interpolation error of the rail deflection below 1e-3
#: (tests/test_track.py); the lines of one frequency (tgvkit.coupling) take the same step in ln k
TABLE_POINTS_PER_WIDTH = 4.0
#: rows sharing one frequency, at least this many, take the ground's flexibility from a line of that frequency
#: (a 1-D table in ln k evaluated by the ground kernel) instead of the 2-D table or the kernel itself
LINE_MIN_ROWS = 8
#: ... when the line has at most this many nodes per row it serves: a node costs one ground-kernel evaluation
#: (about 3 us), a row hundreds to thousands of interpolations (about 20-70 ns each)
LINE_NODES_PER_ROW = 64

#: the static field 1/sqrt(beta^2 + gamma^2) varies on the scale |beta|: steps of |beta| / 10 out to 2 |beta|
STEPS_PER_BETA = 10
NEAR_FIELD_EXTENT = 2.0

#: the layering shapes the integrands while exp(-2 k h_min) matters: out to k h_min = 12 (exp(-24) = 4e-11)
LAYERING_EXTENT = 12.0

#: the layering's length scale h_min (the thinnest layer) is floored here [m] for the quadrature's steps
#: (tgvkit.ground.quadrature.layering_step) and extent (12 / h_min): a thinner layer shapes the surface
#: response only where it is smooth in ln k, which the doubling segments resolve (tests/test_coupling.py: a
#: 1 mm layer)
LAYER_SCALE_FLOOR = 0.25
#: the most quadrature points a strip integral may take per wavenumber before it is refused with the reason
MAX_STRIP_POINTS = 2e5
#: the most points at which one strip-integral or transfer call may evaluate the ground's flexibility directly
#: (no table or line serves them: an elastic ground, evaluated at LOSS_FACTOR_FLOOR_ELASTIC, whose table would
#: not fit) before it is refused with the count and the time it would take (about 1.6 us a point per layer on
#: one core: 5e6 points of a three-layer ground are some 25 s). The test suite's largest is 3e5; raise it to
#: run a larger case (an elastic ground at its Rayleigh speed: 2e7)
MAX_DIRECT_GROUND_POINTS = 5e6
#: the cost of one direct evaluation of the ground per layer (and half-space) [s] on one core, for the
#: estimate in that refusal
DIRECT_POINT_SECONDS_PER_LAYER = 1.6e-6
#: the step over the layering: max(h_min, 1 / h_min) / 20 for the thinnest layer h_min [m]
#: (tgvkit.ground.quadrature.layering_step: ten steps per scale 1 / (2 h) below 1 m, h / 20 from 1 m on),
#: and 32 per period 2 pi / b of the strip's sinc (3-point Gauss-Legendre panels; the midpoint rule needed
#: twice as many)
STEPS_PER_LAYER = 20
STEPS_PER_STRIP_PERIOD_FINE = 32

#: the smooth tail's step: 12 per period of the strip's sinc (3-point Gauss-Legendre panels of 3 steps)
STEPS_PER_STRIP_PERIOD_TAIL = 12

#: the strip integral's tail, with its static part in closed form: the remainder's dynamic part
#: O((k_wave / k)^2 A / k) is below 1e-3 of the static part beyond 6 Rayleigh wavenumbers, and the sinc has
#: shed all but 1 % of its weight beyond gamma = 40 / b
STRIP_TAIL_WAVES = 6.0
STRIP_TAIL_WIDTHS = 40.0

#: the transfer's reach with the static field subtracted: 3 Rayleigh wavenumbers, and 4 |beta| (the remainder
#: ~ k_wave^2 / k^3 keeps 1e-3 of its integral beyond) or |beta| + 4 k_wave where |beta| >> k_wave
TRANSFER_TAIL_WAVES = 3.0
TRANSFER_TAIL_BETAS = 4.0

#: below a depth z the transfer's integrand falls like exp(-k z): out to k z = 30
DEPTH_DECAY = 30.0

#: steps per period 2 pi / y of exp(i gamma y) at the farthest offset (3-point Gauss-Legendre panels of three
#: steps: 8 points per period integrate exp(i gamma y) times a smooth function to about 1e-6)
STEPS_PER_OFFSET_PERIOD = 8

#: periodic images of a uniform grid lie at its period: 8 times the largest distance wanted
PERIOD_OVER_EXTENT = 8.0

#: a row of the transfer whose integrand decays below exp(-30) at every offset is not integrated
EVANESCENT = 30.0

#: rows whose force on the ground is below 1e-9 of the largest contribute nothing measurable
NEGLIGIBLE_FORCE = 1e-9

#: tgvkit.coupling.static_error takes this many times the first dynamic term of the strip compliance at large
#: |beta| (a k_S^2 / beta^2, tgvkit.coupling.dynamic_coefficient) as its estimate: the whole remainder is below
#: that from beta = 1.5 k_R on (tests/test_coupling.py)
STATIC_ERROR_SAFETY = 2.0
#: a row of the coupled track solved on its own (tg.track.wavenumber_receptance without weights) keeps only
#: the static strip compliance where that changes none of its rail, interface and ground force by more than
#: this (relative, estimated with tgvkit.coupling.static_error)
STATIC_ROW_TOLERANCE = 1e-4
#: rows that are nodes of an integral over beta (with weights) keep only the static part where, together, that
#: changes the integral of the |rail|, |interface| and |ground force| by no more than this share of each
STATIC_INTEGRAL_TOLERANCE = 1e-5

#: where beta = 0 exactly (a spectral frequency equal to a load's) the strip integral's static part is
#: logarithmic; a wavelength of 60 km (1e-4 rad/m) stands in for it
DOPPLER_STAND_IN = 1e-4

#: the dispersion root scan (tg.ground.dispersion's default bracketing): 32 points plus this many per mode
#: evenly in slowness, and DISPERSION_POINTS_PER_PI more per pi of each layer's vertical phase, placed
#: evenly in its vertical slowness (dense where modes crowd, just above each layer's wave speeds)
DISPERSION_POINTS_PER_MODE_BASE = 8
DISPERSION_POINTS_PER_PI = 8
#: the most bracketing points the dispersion scan may take at one frequency before it is refused with the
#: thickness of the layer that needs them (a 1e7-point scan takes about a second per frequency)
MAX_DISPERSION_POINTS = 2e6

#: on a ground, the x extent [m] the track's default wavenumber grid resolves is at least this (the default
#: output range of tg.track.moving_load) and 4 times the depth of the layering (up to 4 times this), whatever
#: the output points: the grid's period, 8 times the extent, keeps the periodic images of the field under the
#: track below about 2e-5 of w(0) (moving_load at x = [0] against rail_deflection)
GROUND_EXTENT_FLOOR = 40.0

#: tg.spectra.power_spectra computes the unit spectra in blocks of spectral frequencies whose ground transfer
#: (3 components x rows x offsets, complex) takes at most this many bytes: below glibc's largest threshold for
#: mapping an allocation on its own (32 MiB), so that each block reuses the memory of the one before instead
#: of mapping and touching fresh pages (output 4: 10 of 100 frequencies a block, 23 MB instead of 236 MB)
SPECTRUM_BLOCK_BYTES = 24 * 2**20
