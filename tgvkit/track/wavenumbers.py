"""The wavenumber grids of the track's integrals over beta: midpoint rules refined at the integrand's peaks.

A load ``exp(i Omega t)`` moving at speed c (position ``x = c t``) excites each
wavenumber beta at ``omega = Omega - beta c``; in the frame moving with the
load

.. math::

    w(x) = \\frac{1}{2\\pi} \\int \\alpha(\\beta, \\Omega - \\beta c)\\, e^{i \\beta x}\\, d\\beta,

evaluated by the midpoint rule on a symmetric grid that skips beta = 0 (where
a static line load on a half-space has its integrable, logarithmic
singularity). :func:`default_wavenumbers` chooses it for the track, the ground,
the speed and the load frequency: its reach and step, the nodes mapped onto the
track's poles (:func:`tgvkit.track.free_waves.track_poles`) and the ground's
cones, the end corrections where omega changes sign and the cells graded
towards beta = 0; :func:`midpoint_grid` is the plain one. Also the checks of a
grid given instead (:func:`_given_grid`, :func:`_check_grid`).
"""

from __future__ import annotations

import functools
import warnings

import numpy as np

from .. import _validate
from .. import constants as C
from ..ground import GridWarning
from .free_waves import track_poles
from .stiffness import _equivalent, _winkler_parameters, support_loss_factor, winkler_critical_speed

__all__ = ["default_wavenumbers", "midpoint_grid"]


def default_wavenumbers(
    track, ground, speed=0.0, load_frequency=0.0, *, x_extent=40.0, n_max=32768, refinement=1.0, graded=None
):
    """Wavenumber nodes and weights (beta [rad m-1], weights [rad m-1]) for the track integrals.

    A midpoint rule, uniform away from the integrand's peaks and refined at each of them:

    - the largest wavenumber is 20 times the larger of the track's ``(k/EI)^(1/4)`` and the rail's free
      bending wavenumber at the load frequency, ``(m_R Omega^2 / EI)^(1/4)`` (the neglected tail of the
      rail receptance ~ 1/(EI beta^4) is then ~3e-5 of the response), and covers the ground's Rayleigh
      wavenumber (Doppler-shifted);
    - the step resolves ``x_extent`` (periodic images at 8 times it; on a ground at least 40 m and 4 times
      the layering's depth, up to 160 m: see :data:`tgvkit.constants.GROUND_EXTENT_FLOOR`) and, for harmonic
      loads and near a critical speed, the track's damped peaks at the scale of ``(k/EI)^(1/4)`` (and the
      ground's);
    - the narrow peaks of the track's own waves, the poles of its receptance on a rigid foundation
      (:func:`track_poles`: the roots of ``det K(beta, Omega - beta c)``, with every element's damping,
      rail, pads, ballast, embankment and dashpots alike) that lie within :data:`POLE_REFINE_STEPS` steps of
      the real axis, are resolved by a smooth map of the grid: the midpoint rule in
      ``u(beta) = beta / step + sum_p (N / pi) arctan((beta - Re beta_p) / Im beta_p)``, which puts
      :data:`POLE_POINTS` nodes across each pole's Lorentzian and leaves the grid uniform (and its
      periodic images where they were) away from it; the weights are ``du / u'(beta)``;
    - a hysteretic integrand jumps where ``omega = Omega - beta c`` changes sign (``beta = Omega / c``; at
      0 for a constant load): a cell edge lies there, and the three cells next to it on each side carry the
      end corrections of the midpoint rule (weights 26/24, 21/24, 25/24 of their own), which remove the
      error ``h^2 / 24 [g']`` that the jump leaves (``g = alpha exp(i beta x)``: it grows with ``x``).

    With ``graded`` (default: on a ground, for the ground's field) the cells next to beta = 0 are graded
    geometrically down to 1e-9 of the step (:data:`GRADED_CELLS` cells each side, midpoints in ln beta): the
    integrand of a load on a half-space is logarithmic there (a static line load), and the plain midpoint
    rule's error on it, the 1/L images of the field's slow tail (about 2 ln 2 y / L of the field at offset y
    for a grid of period L), is removed at the cost of a few rows. ``weights`` holds each node's weight (the
    step, away from 0 and from the poles). ``refinement`` r divides the step by r, extends the grid r times
    and puts r times the nodes on each pole.
    """
    x_extent = _validate.positive("default_wavenumbers", "x_extent", x_extent)
    n_max = _validate.count("default_wavenumbers", "n_max", n_max, minimum=1)
    speed = _validate.positive("default_wavenumbers", "speed", speed, allow_zero=True)
    load_frequency = _validate.single("default_wavenumbers", "load_frequency", load_frequency)
    r = _validate.positive("default_wavenumbers", "refinement", refinement)
    if graded is None:
        graded = ground is not None
    # (the module's constants are part of the key: a test or a study may change them)
    constants = (
        GRADED_CELLS,
        GRADED_CELLS_PAST_BRANCH,
        GRADING,
        POLE_POINTS,
        CONE_POINTS,
        POLE_REFINE_STEPS,
        C.PERIOD_OVER_EXTENT,
        C.GROUND_EXTENT_FLOOR,
        C.LOSS_FACTOR_FLOOR_TABLE,
    )
    beta, weights, capped = _default_grid(
        track, ground, speed, load_frequency, x_extent, n_max, r, bool(graded), constants
    )
    if capped:
        warnings.warn(capped, GridWarning, stacklevel=2)
    return beta.copy(), weights.copy()


@functools.lru_cache(maxsize=256)
def _default_grid(track, ground, speed, load_frequency, x_extent, n_max, r, graded, constants):
    """:func:`default_wavenumbers` for checked arguments (kept: a study asks for the same grids again),
    with the text of the cap's warning (or None)."""
    if ground is not None:
        x_extent = max(x_extent, _extent_floor(ground))
    track = _equivalent(track)
    k_eff, m = _winkler_parameters(track)
    beta_track = (k_eff / track.rail_bending_stiffness) ** 0.25
    omega = 2 * np.pi * abs(load_frequency)
    # the rail's free bending wave at the load frequency: at high frequency the rail rides on its pads
    # alone and its waves are far beyond (k/EI)^(1/4) (9.9 rad/m at 5 kHz on the track of [TGV])
    beta_free = (track.rail_mass * omega**2 / track.rail_bending_stiffness) ** 0.25
    beta_max = 20.0 * max(beta_track, beta_free)
    # the damping of the track's bending-wave peak: that of its most lossy support element at the peak's
    # frequency (the load's, or beta_track c for a moving load), so that a viscous element gives the same
    # grid whatever frequency its loss factor is referred to
    etas = [support_loss_factor(track, max(omega, beta_track * abs(speed)))]
    if ground is not None:
        c_r = ground.min_rayleigh_speed
        k_r = omega / max(c_r - speed, 0.3 * c_r) if speed < c_r else omega / c_r
        beta_max = max(beta_max, 4 * k_r)
        etas.append(ground.min_loss_factor)
    step = 2 * np.pi / (C.PERIOD_OVER_EXTENT * x_extent)
    # peaks of the integrand (width ~ eta beta / 2 around the track's own wavenumber) come near the real
    # axis for harmonic loads and for constant loads near a critical speed
    v_track = winkler_critical_speed(k_eff, track.rail_bending_stiffness, m)
    v_ground = ground.min_rayleigh_speed if ground is not None else np.inf
    if load_frequency != 0 or speed >= 0.5 * min(v_track, v_ground):
        eta = max(min(etas), C.LOSS_FACTOR_FLOOR_TABLE)
        step = min(step, eta * beta_track / 8)
    step, beta_max = step / r, beta_max * r
    n = int(np.ceil(beta_max / step))
    capped = None
    if n > n_max:
        capped = (
            f"the track wavenumber grid would need {2 * n} points; capped at {2 * n_max} "
            f"(step {beta_max / n_max:.3g} rad/m)"
        )
        n = n_max
        step = beta_max / n
    beta_max = n * step
    cells = 0
    if graded:
        cells = GRADED_CELLS
        if load_frequency != 0 and ground is not None:
            # a harmonic load's integrand is bounded at beta = 0 and smooth out to its nearest branch point,
            # the fastest compression wave's |beta| = |Omega| / (c_P + c): the cells need only reach a few
            # halvings below that scale (8 cells past it: 1e-8 of the rail deflection against 30 cells, at
            # 0.25-120 Hz on the track and ground of [TGV])
            scale = omega / (ground.max_compression_wave_speed + speed)
            cells = int(np.clip(np.ceil(np.log2(max(step / scale, 1.0))) + GRADED_CELLS_PAST_BRANCH, 0, GRADED_CELLS))
    # the narrow peaks the uniform step does not resolve, and where omega changes sign
    poles = [(p, POLE_POINTS) for p in track_poles(track, speed, load_frequency)]
    if ground is not None:
        poles += [(p, CONE_POINTS) for p in _ground_cones(ground, speed, load_frequency, beta_max)]
    poles = [(p, r * n) for p, n in poles if abs(p.real) < beta_max and abs(p.imag) < POLE_REFINE_STEPS * step]
    jump = 2 * np.pi * load_frequency / speed if speed > 0 else None
    if jump is not None and abs(jump) < beta_max and (jump != 0 or not cells):
        # nodes close to the jump, so that what the end corrections leave, ~ h^4 g^(3) with g^(3) ~ x^3 g and
        # the scale of the track's poles, is small at every x (with the base step alone it left 1e-2 at
        # x = 2 m, 5 Hz, 60 m/s, and for a constant load at 10 m/s 1.7 %; a graded grid has its own cells at 0)
        poles.append((complex(jump, step), r * POLE_POINTS))
    # a stationary load's integrand is even in beta, a constant load's even up to conjugation: their grids are
    # symmetric (so that the mirrored rows share their strip integrals, tgvkit.coupling._mirrors)
    beta, weights = _mapped_grid(
        step, beta_max, poles, jump=jump, graded_cells=cells, symmetric=speed == 0 or load_frequency == 0
    )
    beta.flags.writeable = weights.flags.writeable = False
    return beta, weights, capped


#: poles of the track's receptance within this many base steps of the real axis get nodes of their own
#: (a Lorentzian of half-width w on a uniform grid of step h is off by about exp(-2 pi w / h): 3e-6 at 2 h)
POLE_REFINE_STEPS = 2.0
#: nodes across each such pole (the whole arctan map, half of them within its half-width): 48 keep the
#: rail within 2e-4 of a converged sum at 20-5000 Hz (tests/test_trackgrid.py)
POLE_POINTS = 48
#: ... and across each of the ground's cones (:func:`_ground_cones`), whose rows cost a strip integral each
CONE_POINTS = 32
#: the end corrections of the midpoint rule next to an edge where the integrand jumps: the weights of the
#: first three cells times (26, 21, 25) / 24 (from g'(edge) by the quadratic through their midpoints)
END_CORRECTION = (26.0 / 24.0, 21.0 / 24.0, 25.0 / 24.0)


def _mapped_grid(step, beta_max, poles, *, jump=None, graded_cells=0, symmetric=False):
    """Nodes and weights of :func:`default_wavenumbers` on [-beta_max, beta_max]: the mapped midpoint rule of
    ``u(beta) = beta / step + sum_p (N_p / pi) arctan((beta - Re p) / |Im p|)`` (``poles``: pairs (p, N_p))
    on the intervals between
    the edges -beta_max, 0, ``jump`` (where omega changes sign) and beta_max, each split into whole cells of
    equal width in u; the cell next to 0 graded (``graded_cells``), and end corrections next to ``jump``
    (and next to 0 for a jump there, ``jump == 0``, on an ungraded grid). ``symmetric``: the poles taken
    with their mirror images and the grid made of its positive half and that half mirrored."""
    if symmetric:
        mirrored = [(complex(abs(p.real), abs(p.imag)), n) for p, n in poles]
        poles = mirrored + [(complex(-p.real, p.imag), n) for p, n in mirrored if p.real != 0]
    centres = np.array([p.real for p, _ in poles], dtype=float)
    widths = np.array([max(abs(p.imag), 1e-3 * step) for p, _ in poles], dtype=float)
    scale = np.array([n for _, n in poles], dtype=float) / np.pi
    points = int(scale.max() * np.pi) if scale.size else 0

    def u_of(beta):
        beta = np.asarray(beta, dtype=float)
        return beta / step + (scale * np.arctan((beta[..., None] - centres) / widths)).sum(axis=-1)

    def density(beta):
        beta = np.asarray(beta, dtype=float)
        d = (beta[..., None] - centres) / widths
        return 1.0 / step + (scale / widths / (1.0 + d * d)).sum(axis=-1)

    # tabulate u on a grid that resolves every pole, then invert by interpolation and Newton's method
    aux = [np.linspace(-beta_max, beta_max, int(2 * beta_max / step) + 2)]
    theta = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 4 * int(points) + 3)[1:-1]
    aux += [c + w * np.tan(theta) for c, w in zip(centres, widths)]
    aux = np.unique(np.clip(np.concatenate(aux), -beta_max, beta_max))
    u_aux = u_of(aux)

    def invert(u):
        if not centres.size:
            return np.asarray(u, dtype=float) * step  # (exactly the uniform grid of midpoint_grid)
        beta = np.interp(u, u_aux, aux)
        for _ in range(8):
            change = (u_of(beta) - u) / density(beta)
            beta = np.clip(beta - change, -beta_max, beta_max)
            if np.abs(change).max() <= 1e-14 * beta_max:
                break
        return beta

    edges = [-beta_max, 0.0, beta_max]
    if jump is not None and jump != 0 and abs(jump) < beta_max:
        edges.append(float(jump))
    edges = np.unique(edges)
    if symmetric:
        edges = edges[edges >= 0]
    nodes, weights = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        ua, ub = float(u_of(a)), float(u_of(b))
        n = max(int(np.ceil((ub - ua) * (1 - 1e-12))), 1)
        du = (ub - ua) / n
        if not centres.size and abs(du - 1.0) < 1e-9:
            du = 1.0  # (whole steps: the nodes and weights of midpoint_grid, to the last bit)
        beta = invert(ua + (np.arange(n) + 0.5) * du)
        w = du / density(beta) if centres.size else np.full(n, du * step)
        for edge, side in ((a, 1), (b, -1)):
            corrected = jump is not None and edge == jump and (edge != 0 or not graded_cells)
            if corrected and n >= 2 * len(END_CORRECTION):
                # (from the end on the right: the grading below may have lengthened the arrays)
                k = np.arange(len(END_CORRECTION)) if side > 0 else -1 - np.arange(len(END_CORRECTION))
                w[k] *= END_CORRECTION
            if edge == 0 and graded_cells:
                # the cell next to 0, [0, e], split into cells of widths e GRADING^j (midpoints in ln beta)
                k = 0 if side > 0 else n - 1
                e = abs(float(invert(ua + du) if side > 0 else invert(ub - du)))
                cut = e * GRADING ** np.arange(graded_cells + 1)
                mids = np.concatenate([np.sqrt(cut[:-1] * cut[1:]), [cut[-1] / 2]])
                cell = np.concatenate([cut[:-1] - cut[1:], [cut[-1]]])
                # (ascending beta: reversed on the positive side)
                mids, cell = (mids[::-1], cell[::-1]) if side > 0 else (-mids, cell)
                beta = np.concatenate([beta[:k], mids, beta[k + 1 :]])
                w = np.concatenate([w[:k], cell, w[k + 1 :]])
        nodes.append(beta)
        weights.append(w)
    beta, weights = np.concatenate(nodes), np.concatenate(weights)
    if symmetric:
        beta, weights = np.concatenate([-beta[::-1], beta]), np.concatenate([weights[::-1], weights])
    return beta, weights


#: a track integral whose grid has at least this many times the rows of the ground's own grid (the default grid
#: at the ground's extent floor, :data:`tgvkit.constants.GROUND_EXTENT_FLOOR`) takes its strip compliance from
#: that grid, interpolated (:func:`ground_grid`): a train's extent, 193 m for the Thalys set, asks for a step
#: 5 times finer than the ground's features need
GROUND_GRID_RATIO = 1.5
#: ... but evaluates it at its own rows within this many of the ground grid's steps of beta = 0 and of the jump
#: where omega changes sign, inside the decoupled wavenumber (the branch points of the longest waves lie there:
#: interpolated, the rail receptance at 0.25 Hz was off by 2e-4 of its largest value, evaluated 1e-5)
GROUND_GRID_DIRECT_STEPS = 4.0
#: ... and on every row of a stretch between those edges that holds fewer of the ground grid's nodes
GROUND_GRID_MIN_NODES = 8


def _extent_floor(ground) -> float:
    """The least extent a grid on this ground resolves [m]: :data:`tgvkit.constants.GROUND_EXTENT_FLOOR` and 4
    times the depth of the layering, up to 4 times the floor.

    The field under the track spreads over the layering and the track's length: with a period of 8 m
    (moving_load at x = [0], extent 1 m) its periodic images biased w(0) by up to 1.6 %. For a 5 m crust of
    334 MPa over 5 MPa (the worst case the fuzzer found) the images are 1e-3 of w(0) at an extent of 10 m, 2e-4
    at 20 m, 2e-5 at 40 m, 2e-6 at 320 m."""
    depth = float(ground.interface_depths[-1]) if ground.layers else 0.0
    return min(max(C.GROUND_EXTENT_FLOOR, 4.0 * depth), 4.0 * C.GROUND_EXTENT_FLOOR)


def ground_grid(track, ground, speed, load_frequency, beta, x_extent, *, graded=True):
    """The grid on which a track integral over ``beta`` (a :func:`default_wavenumbers` grid of a load moving at
    ``speed`` with ``load_frequency`` for ``x_extent``) evaluates the ground's strip compliance: None to
    evaluate it at every row of ``beta``, or ``(nodes, weights, direct)``.

    A long extent (a train's) makes the step of ``beta`` fine for the phases ``exp(i beta x)`` of far
    positions, not for the ground: its strip compliance varies on the scale of the grid at the ground's
    extent floor, which resolves its cones (:func:`_ground_cones`) the same way. When ``beta`` has at least
    :data:`GROUND_GRID_RATIO` times that grid's rows, the compliance is evaluated on that grid's ``nodes``
    (with their quadrature ``weights``) and interpolated onto ``beta`` (:func:`spread_rows`), except at the
    rows ``direct`` (a boolean over ``beta``): those within :data:`GROUND_GRID_DIRECT_STEPS` of its steps of
    beta = 0 and of the jump where omega changes sign inside the decoupled wavenumber, and those of a stretch
    between these edges with fewer than :data:`GROUND_GRID_MIN_NODES` of its nodes."""
    from .stiffness import decoupled_wavenumber

    floor = None if ground is None else _extent_floor(ground)
    if ground is None or x_extent <= floor:
        return None
    beta = np.asarray(beta, dtype=float)
    nodes, weights = default_wavenumbers(track, ground, speed, load_frequency, x_extent=floor, graded=graded)
    if beta.size < GROUND_GRID_RATIO * nodes.size:
        return None
    step = float(np.max(weights))
    edges = _stretch_edges(speed, load_frequency)
    near = np.zeros(beta.size, dtype=bool)
    for edge in edges[1:-1]:
        near |= np.abs(beta - edge) < GROUND_GRID_DIRECT_STEPS * step
    direct = (near & (np.abs(beta) <= decoupled_wavenumber(track))) | np.isin(beta, edges)
    for lo, hi in zip(edges[:-1], edges[1:]):
        if np.count_nonzero((nodes > lo) & (nodes < hi)) < GROUND_GRID_MIN_NODES:
            direct |= (beta > lo) & (beta < hi)
    return nodes, weights, direct


def _stretch_edges(speed, load_frequency):
    """-inf, 0, the jump where omega = Omega - beta c changes sign, inf: the edges across which the strip
    compliance of a moving load is not smooth (sorted, distinct)."""
    edges = [-np.inf, 0.0, np.inf]
    if speed > 0 and load_frequency != 0:
        edges.append(2 * np.pi * load_frequency / speed)
    return np.unique(edges)


def spread_rows(nodes, values, beta, direct, direct_values, speed, load_frequency):
    """The strip compliance on the rows ``beta`` from its ``values`` at the ground grid's ``nodes``
    (:func:`ground_grid`): a cubic spline (not-a-knot, on the real and imaginary parts) through the nodes of
    each stretch between the edges where it is not smooth, and ``direct_values`` at the rows ``direct``."""
    from scipy.interpolate import CubicSpline

    out = np.empty(beta.size, dtype=complex)
    out[direct] = direct_values
    edges = _stretch_edges(speed, load_frequency)
    for lo, hi in zip(edges[:-1], edges[1:]):
        rows = (beta > lo) & (beta < hi) & ~direct
        if rows.any():
            at = (nodes > lo) & (nodes < hi)
            out[rows] = CubicSpline(nodes[at], values[at])(beta[rows])
    return out


#: points of the scan in beta that brackets the cones of :func:`_ground_cones`
CONE_SCAN = 4096


def _ground_cones(ground, speed, load_frequency, beta_max) -> list:
    """Where the strip compliance of a load ``exp(i Omega t)`` moving at ``speed`` peaks in beta: the
    wavenumbers at which the load's Doppler-shifted frequency ``omega = Omega - beta c`` travels with a
    surface-wave mode of the ground, ``|beta| c_m(|omega|) = |omega|``, and with the half-space's shear
    wave (its branch point); for a constant load these are the cones of :func:`_cones`. Each as
    ``beta + i eta |beta| / 2`` (the half-width of a mode of loss factor eta, the ground's smallest,
    floored as the coupling floors it), from a scan of ``|beta| <= beta_max`` refined by linear
    interpolation (the modes from :func:`_mode_curves`, 0.05-500 Hz)."""
    if ground.rigid_base:
        return []
    from ..coupling import damped

    eta = damped(ground).min_loss_factor
    lnf, modes = _mode_curves(ground)
    beta = np.linspace(-beta_max, beta_max, CONE_SCAN)
    omega = 2 * np.pi * load_frequency - beta * speed
    f = np.abs(omega) / (2 * np.pi)
    inside = (f >= 0.05) & (f <= 500.0)
    lnf_b = np.log(np.where(inside, f, 1.0))
    speeds = [
        np.where(inside, np.interp(lnf_b, lnf, np.where(np.isfinite(c), c, -1.0), left=-1.0, right=-1.0), -1.0)
        for c in modes.T
    ]
    speeds.append(np.where(inside, ground.base.shear_wave_speed, -1.0))
    found = []
    for c_m in speeds:
        ok = c_m > 0
        g = np.abs(beta) * c_m - np.abs(omega)
        i = np.flatnonzero(ok[:-1] & ok[1:] & (g[:-1] * g[1:] < 0))
        for j in i:
            b = beta[j] + (beta[j + 1] - beta[j]) * g[j] / (g[j] - g[j + 1])
            found.append(complex(b, 0.5 * eta * abs(b)))
    return found


@functools.lru_cache(maxsize=16)
def _mode_curves(ground, modes=6):
    """ln f [Hz] on 0.05-500 Hz and the first ``modes`` phase velocities there (NaN below cut-off)."""
    from ..ground import phase_velocities

    freq = np.geomspace(0.05, 500.0, 241)
    return np.log(freq), phase_velocities(ground, freq, modes)


def midpoint_grid(step: float, n: int, *, graded_cells: int = 0) -> tuple:
    """The symmetric midpoint grid of :func:`default_wavenumbers`: ``(beta, weights)`` [rad m-1], ``n`` cells
    of width ``step`` each side of 0, the cell next to 0 split into ``graded_cells`` cells of widths
    ``step * GRADING^j`` (midpoints in ln beta) and the rest."""
    step = _validate.positive("midpoint_grid", "step", step)
    n = _validate.count("midpoint_grid", "n", n)
    cells = _validate.count("midpoint_grid", "graded_cells", graded_cells, minimum=0)
    half = (np.arange(n) + 0.5) * step
    weights = np.full(n, step)
    if cells:
        edges = step * GRADING ** np.arange(cells + 1)
        graded = np.concatenate([np.sqrt(edges[:-1] * edges[1:]), [edges[-1] / 2]])
        graded_w = np.concatenate([edges[:-1] - edges[1:], [edges[-1]]])
        half = np.concatenate([graded[::-1], half[1:]])
        weights = np.concatenate([graded_w[::-1], weights[1:]])
    return np.concatenate([-half[::-1], half]), np.concatenate([weights[::-1], weights])


#: the cells next to beta = 0 of :func:`default_wavenumbers` on a ground: widths step * GRADING^j
GRADING = 0.5
GRADED_CELLS = 30
#: for a harmonic load, the halvings of the step past the scale of its nearest branch point (see there)
GRADED_CELLS_PAST_BRANCH = 8


def _given_grid(owner, ground, wavenumbers):
    """A given ``wavenumbers = (beta, step)``: finite, step > 0, and on a ground no beta = 0 (the strip
    integral of a static line load is logarithmically infinite there)."""
    if wavenumbers is None:
        return None
    try:
        beta, step = wavenumbers
    except (TypeError, ValueError):
        raise TypeError(
            f"{owner}.wavenumbers must be (beta, step): beta [rad/m] and the midpoint step; "
            f"got {type(wavenumbers).__name__}"
        ) from None
    beta = _validate.array(f"{owner}.wavenumbers beta", beta)
    step = _validate.positive(owner, "wavenumbers step", _validate.single(owner, "wavenumbers step", step))
    if ground is not None and np.any(beta == 0):
        raise ValueError(
            f"{owner}.wavenumbers must not hold beta = 0 on a ground (the strip compliance of a "
            "static line load is logarithmically infinite there): use a midpoint grid, "
            "(i + 1/2) step"
        )
    return beta, step


def _check_grid(track, beta, step, extent):
    """Warn (GridWarning) when a given wavenumber grid is too coarse or too short for the track and output."""
    period = 2 * np.pi / step
    if period < 2 * extent:
        warnings.warn(
            f"the wavenumber step {step:.3g} rad/m repeats the response every {period:.3g} m, less than "
            f"twice the largest |x| ({extent:.3g} m): the output is aliased",
            GridWarning,
            stacklevel=3,
        )
    k_eff, _ = _winkler_parameters(track)
    beta_track = (k_eff / _equivalent(track).rail_bending_stiffness) ** 0.25
    if np.abs(beta).max() < 5 * beta_track:
        warnings.warn(
            f"the wavenumber grid ends at {np.abs(beta).max():.3g} rad/m, below 5 (k/EI)^(1/4) = "
            f"{5 * beta_track:.3g} rad/m: the rail's bending is truncated",
            GridWarning,
            stacklevel=3,
        )
