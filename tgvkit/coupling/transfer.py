"""The transfer from the track's interface force to the ground at offsets across the track ([TGV]
section 2.3, ``icouple = 1``): the integral over gamma of the flexibility times the strip's spectrum and
``exp(i gamma y)``, summed exactly at each offset or by FFT for offsets spaced uniformly.

.. math::

    \\tilde u_i(\\beta, y) = \\frac{F(\\beta)}{2\\pi} \\int G_{iz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\,
    e^{i \\gamma y}\\, d\\gamma .
"""

from __future__ import annotations

import math

import numpy as np
import scipy.fft

from .. import _validate
from .. import constants as C
from .._kernels import coupling as _kc
from ..ground.green import static_constants
from ..ground.layers import damped, kernel_args
from ..ground.quadrature import check_direct_points, row_scales, strip_quadrature
from ..ground.strip import beta_zero, load_code, mirror_rows, mirrors
from ..ground.tables import checked_table, line_args, line_plan, table_args
from ..params import Ground
from .closed_forms import add_static, dynamic_constants

__all__ = [
    "ground_transfer",
    "transfer_quadrature",
    "lined_rows",
    "gamma_reach",
    "FFT_MIN_OFFSETS",
    "FFT_MAX_POINTS",
    "FFT_MAX_OVERSAMPLING",
]


#: offsets spaced uniformly, at least this many, are transformed by FFT over gamma (as the TGV program does)
FFT_MIN_OFFSETS = 16
#: the largest FFT over gamma for one row; rows that would need more are summed on their own segments
FFT_MAX_POINTS = 1 << 16
#: the largest oversampling m of the FFT's gamma range (pi m / dy); 1 is the TGV program's grid
FFT_MAX_OVERSAMPLING = 1


def _reach(ground, beta, omega, half_width, depth, subtract, refinement=1.0):
    """The largest gamma of the transfer per row: with the static part subtracted the remainder decays like
    k^-3, and the poles and the layering (12 / h_min past them), 3 Rayleigh wavenumbers and
    ``min(4 |beta|, |beta| + 4 k_wave + 12 / h_min)`` suffice; otherwise the strip's tail (40 / b) and, below the
    surface, 30 / depth (exp(-30) of the
    surface value)."""
    k_wave, h_min, pole_gamma, abs_beta = row_scales(ground, beta, omega, half_width)
    layer_end = pole_gamma + C.LAYERING_EXTENT / h_min
    # the remainder ~ k_wave^2 / k^3 for k >> k_wave: out to 4 |beta| it has shed all but 1e-3 of its
    # integral; where |beta| >> k_wave it is small from k = |beta| on, and |beta| + 4 k_wave suffices
    reach = np.maximum(
        np.maximum(layer_end, C.TRANSFER_TAIL_WAVES * k_wave),
        np.minimum(
            C.TRANSFER_TAIL_BETAS * abs_beta, abs_beta + C.TRANSFER_TAIL_BETAS * k_wave + C.LAYERING_EXTENT / h_min
        ),
    )
    if not subtract:
        edges, _ = strip_quadrature(ground, beta, omega, half_width)
        reach = np.maximum(reach, edges[:, -1])
        if depth > 0:
            reach = np.minimum(reach, np.maximum(C.DEPTH_DECAY / depth, layer_end))
    return reach * refinement


def transfer_quadrature(
    ground: Ground, beta, omega, half_width: float, offsets, *, depth=0.0, subtract=True, refinement=1.0, graded=False
) -> tuple:
    """The gamma segments ``(edges, steps)`` of :func:`ground_transfer` summed exactly at arbitrary offsets.

    Those of :func:`strip_quadrature` (``graded`` as there: the P-SV loads'
    rows slower than the half-space's shear wave graded towards their poles)
    out to the reach (:func:`_reach`), with every step at most
    ``2 pi / (8 max|y|)`` (:data:`tgvkit.constants.STEPS_PER_OFFSET_PERIOD` points per period of
    ``exp(i gamma y)`` at the farthest offset).
    """
    edges, steps = strip_quadrature(ground, beta, omega, half_width, refinement=refinement, graded=graded)
    reach = _reach(ground, beta, omega, half_width, depth, subtract, refinement)
    edges = np.minimum(edges, reach[:, None])
    edges[:, -1] = reach
    y_max = max(float(np.abs(offsets).max()), float(half_width))
    steps = np.minimum(steps, 2 * np.pi / (C.STEPS_PER_OFFSET_PERIOD * y_max * refinement))
    return edges, steps


def _uniform(offsets):
    """(first, step) when the offsets are uniformly spaced and many enough for an FFT, else None."""
    ys = np.asarray(offsets, dtype=float)
    if ys.size < FFT_MIN_OFFSETS:
        return None
    d = np.diff(ys)
    if d[0] <= 0 or not np.allclose(d, d[0], rtol=1e-9, atol=1e-12 * max(1.0, abs(ys).max())):
        return None
    return float(ys[0]), float(d[0])


def _fft_plan(ground, beta, omega, half_width, offsets, depth, subtract, refinement=1.0):
    """Per row: the FFT length N and output spacing delta = dy / m of a uniform gamma grid (step
    2 pi / (N delta)) whose period N delta covers 8 times the largest offset (the TGV program's grid) and
    whose range pi / delta covers the poles, the layering and 3 Rayleigh wavenumbers (m <= FFT_MAX_OVERSAMPLING)."""
    y0, dy = _uniform(offsets)
    y_max = max(abs(y0), abs(y0 + dy * (len(offsets) - 1)), half_width)
    k_wave, h_min, pole_gamma, _ = row_scales(ground, beta, omega, half_width)
    reach = np.maximum(pole_gamma + C.LAYERING_EXTENT / h_min, C.TRANSFER_TAIL_WAVES * k_wave) * refinement
    if not subtract:
        reach = np.maximum(reach, C.STRIP_TAIL_WIDTHS / half_width)
    m = np.clip(np.ceil(reach * dy / np.pi), 1, FFT_MAX_OVERSAMPLING).astype(int)
    n = 2 ** int(np.ceil(np.log2(max(C.PERIOD_OVER_EXTENT * y_max * refinement / dy, 8))))
    return m, np.full(beta.size, n), dy, y0


def lined_rows(ground: Ground, beta, omega, reach) -> np.ndarray:
    """The rows whose transfer (:func:`ground_transfer`, out to ``gamma = reach`` per row) takes the
    ground's flexibility from a line of their frequency (:func:`line_plan`), not from a table: those a
    table need not cover (:func:`tgvkit.spectra.table_coverage`). Rows that mirror one another,
    ``(+-beta, +-omega)``, count once, at ``(|beta|, |omega|)``, as there."""
    beta = np.abs(np.asarray(beta, dtype=float))
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    reach = np.asarray(reach, dtype=float) * np.ones_like(beta)
    rep, inverse = mirrors(beta, omega)
    b = beta[rep]
    return (line_plan(ground, np.abs(omega[rep]), b, np.hypot(b, reach[rep]))[0] >= 0)[inverse]


def ground_transfer(
    ground: Ground,
    beta,
    omega,
    offsets,
    *,
    half_width: float,
    load="vertical",
    depth=0.0,
    table=None,
    method="auto",
    gamma_grid=None,
    refinement=1.0,
) -> dict:
    """The ground's displacement at offsets y per unit strip force per unit length, at paired rows
    ``(beta_i, omega_i)``: ``{"u", "v", "w"}`` complex arrays (n, n_offset) [m N-1 per rad m-1 ... the
    transform along x of a displacement per unit force per unit length].

    .. math:: \\tilde u_i(\\beta, y) = \\frac{1}{2\\pi} \\int G_{iz}(\\beta, \\gamma, \\omega)\\, Q(\\gamma)\\,
        e^{i \\gamma y}\\, d\\gamma

    (``G_iy`` for the lateral strip load). On the surface for a vertical load
    the regularised static field of the top material is summed in closed form
    (:func:`static_transfer`) and only the remainder numerically.

    ``method``: ``"direct"`` sums each row on its own segments
    (:func:`transfer_quadrature`) exactly at every offset; ``"fft"`` (offsets
    uniformly spaced) samples a uniform gamma grid per row (:func:`_fft_plan`)
    and transforms it by FFT, as the TGV program does (offsets from y = 0 by
    the cosine and sine transforms of the gamma > 0 half, of half the length);
    ``"auto"`` takes the FFT for 16 or more uniformly spaced offsets. Rows
    that mirror one another, ``(+-beta, +-omega)``, are computed once, at
    ``(|beta|, |omega|)``: u is odd in beta, v and w even, and the response at
    -omega the conjugate (the Doppler rows of a spectrum at f and -f meet
    wherever two excitation frequencies differ by 2 f). Rows
    sharing one frequency take G from a line of it (:func:`line_plan`), the
    others from ``table`` where it covers the point, else from the kernel. ``gamma_grid = (dgamma, n)``
    imposes the midpoint rule on n points each side of 0 with step dgamma
    [rad m-1] instead (direct sums). ``refinement`` r divides the steps by r
    and extends the ranges r times (for convergence checks).
    """
    mode = load_code(load)
    beta = np.ascontiguousarray(_validate.array("ground_transfer.beta", beta), dtype=float)
    omega = np.ascontiguousarray(_validate.array("ground_transfer.omega", omega) * np.ones_like(beta))
    ys = np.ascontiguousarray(_validate.array("ground_transfer.offsets", offsets))
    b = _validate.positive("ground_transfer", "half_width", half_width)
    beta = np.ascontiguousarray(beta_zero(ground, beta, omega, load, "ground_transfer", all_zero_rows=False))
    table = checked_table(table, ground, depth)
    loss_factor = ground.min_loss_factor
    ground = damped(ground)
    # rows that mirror one another, (+-beta, +-omega), are computed once, at (|beta|, |omega|) (mirrors)
    rep, inverse = mirrors(beta, omega)
    signed = beta, omega
    beta, omega = np.abs(beta), np.abs(omega)
    computed = np.zeros(beta.size, dtype=bool)
    computed[rep] = True
    subtract = mode == 0 and float(depth) == 0.0
    args, rcv = kernel_args(ground, depth)
    static = _subtracted_fields(ground, beta, omega, subtract)
    method, uniform, gamma_grid = _transfer_method(method, ys, gamma_grid)
    out = np.zeros((3, beta.size, ys.size), dtype=complex)
    direct = _summed_rows(ground, beta, omega, ys, b, refinement) & computed
    k_bottom = np.abs(beta)
    k_top = np.zeros(beta.size)
    fft_groups, direct, dy, y0 = _fft_groups(
        ground, beta, omega, b, ys, depth, subtract, refinement, method, uniform, direct, k_bottom, k_top
    )
    rows_direct = np.flatnonzero(direct)
    edges, steps = _direct_segments(
        ground, beta, omega, b, ys, depth, subtract, refinement, mode, gamma_grid, rows_direct, k_bottom, k_top
    )
    line = _transfer_lines(ground, depth, omega, k_bottom, k_top)
    if table is None:
        _check_transfer_cost(ground, loss_factor, fft_groups, rows_direct, edges, steps, line[0])
    tab = table_args(table)
    for rows, mm, nn in fft_groups:
        _fft_rows(
            rows,
            mm,
            nn,
            dy,
            y0,
            np.rint((ys - y0) / dy).astype(int),
            beta,
            omega,
            mode,
            b,
            subtract,
            *static,
            args,
            rcv,
            tab,
            line,
            out,
        )
    if rows_direct.size:
        out[:, rows_direct] = _direct_rows(
            rows_direct, beta, omega, edges, steps, ys, mode, b, subtract, static, args, rcv, tab, line
        )
    if subtract:
        a_top, b_top, c_top, d_top, kappa2 = static
        add_static(out, beta, np.sqrt(beta**2 + kappa2), ys, b, a_top, b_top, (c_top, d_top), rows=rep)
    mirror_rows(out, rep, inverse, *signed, odd=(0,))  # (u is odd in beta)
    return {"u": out[0], "v": out[1], "w": out[2]}


def _subtracted_fields(ground: Ground, beta, omega, subtract) -> tuple:
    """``(a_top, b_top, c_top, d_top, kappa2)`` per row of :func:`ground_transfer`: the constants of the
    regularised static field and of the dynamic terms it subtracts on the surface (zeros otherwise), and the
    regularisation ``kappa^2 = (|omega| / c_R)^2``."""
    kappa2 = np.ascontiguousarray((omega / ground.min_rayleigh_speed) ** 2)
    if subtract:
        a_top, b_top = (
            np.ascontiguousarray(np.broadcast_to(c, beta.shape).astype(complex))
            for c in static_constants(ground, omega)[:2]
        )
        c_top, d_top = (np.ascontiguousarray(c) for c in dynamic_constants(ground, omega, a_top, kappa2))
    else:
        a_top = b_top = c_top = d_top = np.zeros(beta.size, dtype=complex)
    return a_top, b_top, c_top, d_top, kappa2


def _transfer_method(method, ys, gamma_grid) -> tuple:
    """The checked ``(method, uniform, gamma_grid)`` of :func:`ground_transfer`: a ``gamma_grid`` imposes the
    direct sums; ``uniform`` is :func:`_uniform` of the offsets."""
    if method not in ("auto", "direct", "fft"):
        raise ValueError(f"method must be 'auto', 'direct' or 'fft'; got {method!r}")
    uniform = _uniform(ys)
    if method == "fft" and uniform is None:
        raise ValueError(f"method='fft' needs {FFT_MIN_OFFSETS} or more uniformly spaced offsets")
    if gamma_grid is not None:
        dg, ng = gamma_grid
        dg = _validate.positive("ground_transfer", "dgamma", dg)
        if isinstance(ng, bool) or not isinstance(ng, (int, np.integer)) or ng < 1:
            raise ValueError(f"n_gamma must be a whole number >= 1; got {ng!r}")
        method, gamma_grid = "direct", (dg, ng)
    return method, uniform, gamma_grid


def _summed_rows(ground: Ground, beta, omega, ys, b, refinement) -> np.ndarray:
    """The rows of :func:`ground_transfer` not evanescent at every offset (the others are left to the closed
    forms)."""
    # rows evanescent at every offset: the integrand is analytic in |Im gamma| < d = |beta| - 1.3 k_wave and
    # the strip's transform grows like exp(b |Im gamma|), so the transform at y is of order
    # exp(-d (|y| - b)); below exp(-30) it is left out (the closed form of the static part still comes in)
    y_min = max(float(np.abs(ys).min()) - b, 0.0)
    decay = (np.abs(beta) - C.POLE_MARGIN * np.abs(omega) / ground.min_rayleigh_speed) * y_min / max(refinement, 1.0)
    return decay < C.EVANESCENT


def _fft_groups(
    ground: Ground, beta, omega, b, ys, depth, subtract, refinement, method, uniform, direct, k_bottom, k_top
) -> tuple:
    """The rows of :func:`ground_transfer` transformed by FFT, grouped by their (m, N) (:func:`_fft_plan`):
    ``(groups, direct, dy, y0)``, ``direct`` the rows left to the direct sums; sets the smallest and largest k
    of the FFT rows in ``k_bottom``, ``k_top``."""
    fft_groups = []
    dy = y0 = None
    if method != "direct" and uniform is not None:
        m, n, dy, y0 = _fft_plan(ground, beta, omega, b, ys, depth, subtract, refinement)
        fits = (m * n <= FFT_MAX_POINTS) & direct
        direct = direct & ~fits
        for mm, nn in sorted(set(zip(m[fits].tolist(), n[fits].tolist()))):
            rows = np.flatnonzero(fits & (m == mm) & (n == nn))
            dgamma = 2 * np.pi * mm / (mm * nn * dy)
            k_bottom[rows] = np.hypot(beta[rows], 0.5 * dgamma)
            k_top[rows] = np.hypot(beta[rows], (mm * nn / 2) * dgamma)
            fft_groups.append((rows, mm, nn))
    return fft_groups, direct, dy, y0


def _direct_segments(
    ground: Ground, beta, omega, b, ys, depth, subtract, refinement, mode, gamma_grid, rows, k_bottom, k_top
) -> tuple:
    """The gamma segments ``(edges, steps)`` of the rows of :func:`ground_transfer` summed directly
    (:func:`transfer_quadrature`, or the imposed ``gamma_grid``); sets their smallest and largest k in
    ``k_bottom``, ``k_top``. ``(None, None)`` without such rows."""
    if not rows.size:
        return None, None
    if gamma_grid is None:
        # (graded towards the poles as the strip integrals are: on an elastic ground, floored at a loss factor
        # of 1e-3, the uniform pole step took 1e4 points per row at the Rayleigh speed)
        edges, steps = transfer_quadrature(
            ground,
            beta[rows],
            omega[rows],
            b,
            ys,
            depth=depth,
            subtract=subtract,
            refinement=refinement,
            graded=mode != 1,
        )
    else:
        dg, ng = gamma_grid
        edges = np.tile([0.0, ng * dg], (rows.size, 1))
        steps = np.full((rows.size, 1), dg)
    k_top[rows] = np.hypot(beta[rows], edges[:, -1])
    # the first Gauss-Legendre node of the first segment (the smallest k, where beta is the stand-in 1e-4)
    width = edges[:, 1] - edges[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        panel = np.where(width > 0, width / np.ceil(width / (3 * steps[:, 0])), 0.0)
    k_bottom[rows] = np.hypot(beta[rows], edges[:, 0] + 0.5 * (1 - math.sqrt(0.6)) * panel)
    return edges, steps


def _transfer_lines(ground: Ground, depth, omega, k_bottom, k_top) -> tuple:
    """The kernels' line arguments of :func:`ground_transfer` (:func:`tgvkit.ground.tables.line_args`), with
    the plan's map of rows to lines over every row (-1: none)."""
    # rows of one frequency (the Doppler rows of every excitation at a spectral frequency) share a line of G
    lined = (k_top > 0) & (k_bottom > 0)
    plan = line_plan(ground, omega[lined], k_bottom[lined], k_top[lined])
    _, lines, start, lnk0, step, nodes = line_args(ground, depth, plan)
    row_line = np.full(omega.size, -1, dtype=np.int64)  # the plan's map, over every row
    row_line[lined] = plan[0]
    return np.ascontiguousarray(row_line), lines, start, lnk0, step, nodes


def _check_transfer_cost(ground: Ground, loss_factor, fft_groups, rows_direct, edges, steps, row_line) -> None:
    """Refuse a :func:`ground_transfer` without a table that would evaluate the ground directly at too many
    points (:func:`tgvkit.ground.quadrature.check_direct_points`)."""
    # the FFT rows sample half their grid (gamma > 0) each, unless a line serves them
    fft_points = float(sum(np.sum(row_line[rows] < 0) * mm * nn / 2 for rows, mm, nn in fft_groups))
    if rows_direct.size:
        check_direct_points("ground_transfer", ground, loss_factor, edges, steps, row_line[rows_direct] < 0, fft_points)
    else:
        check_direct_points(
            "ground_transfer",
            ground,
            loss_factor,
            np.zeros((0, 2)),
            np.ones((0, 1)),
            np.zeros(0, dtype=bool),
            fft_points,
        )


def _direct_rows(rows, beta, omega, edges, steps, ys, mode, b, subtract, static, args, rcv, tab, line) -> np.ndarray:
    """The transfer (3, rows, offsets) of the ``rows`` of :func:`ground_transfer` summed on their own segments
    exactly at every offset."""
    a_top, b_top, c_top, d_top, kappa2 = static
    row_line, lines, start, lnk0, step, nodes = line
    part = np.empty((3, rows.size, ys.size), dtype=complex)
    _kc.transfer_rows(
        np.ascontiguousarray(beta[rows]),
        np.ascontiguousarray(omega[rows]),
        np.ascontiguousarray(edges),
        np.ascontiguousarray(steps),
        ys,
        mode,
        b,
        subtract,
        a_top[rows],
        b_top[rows],
        c_top[rows],
        d_top[rows],
        kappa2[rows],
        *args,
        rcv,
        *tab,
        np.ascontiguousarray(row_line[rows]),
        lines,
        start,
        lnk0,
        step,
        nodes,
        part,
    )
    return part


def _fft_rows(
    rows,
    m,
    n,
    dy,
    y0,
    index,
    beta,
    omega,
    mode,
    b,
    subtract,
    a_top,
    b_top,
    c_top,
    d_top,
    kappa2,
    args,
    rcv,
    tab,
    line,
    out,
):
    """The FFT path of :func:`ground_transfer` for rows sharing one (m, N): in chunks of rows."""
    size = m * n
    delta = dy / m
    dgamma = 2 * np.pi / (size * delta)
    half = size // 2
    p = index * m
    row_line, lines, start, lnk0, step, nodes = line

    def _line_chunk(r, buf, shift, shifted):
        # the summands F_j of rows r on the gamma lattice (times shift where shifted) into buf
        _kc.transfer_line(
            np.ascontiguousarray(beta[r]),
            np.ascontiguousarray(omega[r]),
            dgamma,
            half,
            mode,
            b,
            subtract,
            a_top[r],
            b_top[r],
            c_top[r],
            d_top[r],
            kappa2[r],
            *args,
            rcv,
            *tab,
            np.ascontiguousarray(row_line[r]),
            lines,
            start,
            lnk0,
            step,
            nodes,
            shift,
            shifted,
            buf,
        )

    # chunks of 2**17 gamma points per component (2 MB)
    chunk = max(1, int(2**17 // size))
    scale = dgamma / (2 * np.pi)
    if y0 == 0.0:
        chunk = 2 * chunk  # (half the points per row)
        # offsets from the centre line: each component even or odd in gamma, so that the sum over both signs
        # is a cosine or a sine transform of the gamma > 0 half, sum_j F_j 2 cos(pi p (2j + 1) / N) (DCT-II)
        # or 2i sin(...) (DST-II, shifted by one), of half the FFT's length
        full = np.empty((3, min(chunk, rows.size), half), dtype=complex)
        odd = [_kc.parity(mode, comp) < 0 for comp in range(3)]
        even, odd_comps = [c for c in range(3) if not odd[c]], [c for c in range(3) if odd[c]]
        for first in range(0, rows.size, chunk):
            r = rows[first : first + chunk]
            buf = full[:, : r.size]
            _line_chunk(r, buf, np.ones(1, complex), False)
            # the real and imaginary parts of each component in one real transform (a view of the complex rows:
            # the same sums as transforming each part on its own), the even components in one call
            parts = buf.view(np.float64).reshape(3, r.size, half, 2)
            for comps, transform in ((even, scipy.fft.dct), (odd_comps, scipy.fft.dst)):
                if not comps:
                    continue
                spec = transform(parts[comps], type=2, axis=2, workers=-1)
                if transform is scipy.fft.dct:
                    vals = np.ascontiguousarray(spec[:, :, p]).view(np.complex128)[..., 0]
                else:
                    vals = np.ascontiguousarray(spec[:, :, np.maximum(p - 1, 0)]).view(np.complex128)[..., 0]
                    vals = np.where(p > 0, 1j * vals, 0.0)
                for n, comp in enumerate(comps):
                    out[comp, r] = vals[n] * scale
        return
    # gamma_j = (j + 1/2) dgamma, j = -N/2 ... N/2 - 1; y_p = y0 + p delta:
    # sum_j F_j exp(i gamma_j y_p) = exp(i dgamma y_p / 2) sum_j [F_j exp(i j dgamma y0)] exp(2 pi i j p / N)
    j = np.arange(-half, half)
    shift = np.exp(1j * j * dgamma * y0)
    phase = np.exp(0.5j * dgamma * (y0 + p * delta)) * (size * scale)
    full = np.empty((3, min(chunk, rows.size), size), dtype=complex)
    for first in range(0, rows.size, chunk):
        r = rows[first : first + chunk]
        buf = full[:, : r.size]
        # numpy's ifft sums exp(+2 pi i j p / N) / N over j = 0 ... N-1: j >= 0 first, then j < 0
        _line_chunk(r, buf, shift, True)
        spec = scipy.fft.ifft(buf, axis=2, overwrite_x=True, workers=-1)
        out[:, r] = spec[:, :, p % size] * phase


def gamma_reach(
    ground: Ground, beta, omega, half_width: float, *, depth=0.0, load="vertical", refinement=1.0
) -> np.ndarray:
    """The largest gamma [rad m-1] :func:`ground_transfer` visits per row (for :func:`coverage`)."""
    return _reach(
        ground,
        np.asarray(beta, dtype=float),
        np.asarray(omega, dtype=float) * np.ones(np.shape(beta)),
        half_width,
        depth,
        load_code(load) == 0 and float(depth) == 0.0,
        refinement,
    )
