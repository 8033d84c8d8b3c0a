"""Numba kernels of the track-ground coupling: the strip integrals and the transfer to offsets across the track.

Both integrate the ground's flexibility ``G(k = sqrt(beta^2 + gamma^2), omega)``
over the wavenumber gamma across the track, at paired rows ``(beta_i,
omega_i)``, and take ``G`` from a speed-independent table
(:mod:`tgvkit._kernels.table`) where the table covers the point, and from the
ground kernel otherwise (:func:`green`): points below the table's smallest
wavenumber, above its largest wavenumber or phase velocity, and at
``omega = 0`` (not in the table, see there) are evaluated directly, so a table
never extrapolates.

Strip loads (the traction the track puts on the ground, per unit force or
moment and per unit length, transformed over ``|y| <= b``), ``mode``:

- 0, vertical: uniform ``pz``, ``Q = sinc(gamma b)`` ([TGV] ``chbar``);
- 1, lateral: uniform ``py``, ``Q = sinc(gamma b)``;
- 2, rocking: ``pz = 3 y / (2 b^3)`` per unit moment,
  ``Q = (3 / (2 b^2)) (-2i) (sin x - x cos x) / (b gamma^2)``, ``x = gamma b``.
"""

from __future__ import annotations

import numpy as np

from .._numba import njit, prange
from .ground import N_OUT, make_workspace, point

# Numba's cache keys a kernel by the text of its own file, and the kernels here compile ground.point (and its
# Workspace and its constants, THIN) and the table's lookups into themselves: a change there must change this
# file too (Workspace with prop, sprop, thin, zc; THIN = 0.1; the P-SV solve reuses L C^-1,
# _lower_times_inverse; table: lookup, lookup_rz_zz, line_values, line_rz_zz on _cubic weights).
from .table import line_rz_zz, line_values, lookup, lookup_rz_zz, rocking_weight

#: panels between exact evaluations of exp(i gamma y) in transfer_rows (a complex rotation in between)
RESYNC = 64
#: three-point Gauss-Legendre nodes and weights on [-1, 1]
GL_NODES = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
GL_WEIGHTS = np.array([5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])


@njit
def green(
    k,
    omega,
    comps,
    use_table,
    table,
    lnk0,
    dlnk,
    ds,
    v0,
    kmin,
    kmax,
    vmax,
    h,
    lam,
    mu,
    rho,
    eta,
    half_space,
    damping,
    omega_ref,
    rcv,
    res,
    ws,
    wk,
    wv,
):
    """``res[q]`` for q in ``comps`` at (k, omega): cubic interpolation in the table where it covers the
    point, the ground kernel elsewhere."""
    if use_table and omega != 0.0 and k >= kmin and k <= kmax and abs(omega) <= vmax * k:
        for n in range(comps.size):
            res[comps[n]] = lookup(table, comps[n], lnk0, dlnk, ds, v0, k, omega, wk, wv)
    else:
        point(k, omega, h, lam, mu, rho, eta, half_space, damping, omega_ref, 0, rcv, False, res, ws)


@njit
def strip_transform(g, b, mode):
    """The strip load's transform Q(gamma) (see the module docstring); gamma > 0."""
    x = g * b
    if mode == 2:
        if x < 1e-2:
            q = b * b * x * (1.0 / 3.0 - x * x / 30.0)  # (sin x - x cos x) / gamma^2 by its series
        else:
            q = (np.sin(x) - x * np.cos(x)) / (g * g)
        return 1.5 / (b * b) * (-2j) * q / b
    return np.sin(x) / x + 0j


@njit
def _components(mode, comps):
    if mode == 1:
        comps[0] = 0
        comps[1] = 4
        comps[2] = 2
        return 3
    comps[0] = 1
    comps[1] = 3
    return 2


@njit(parallel=True)
def strip_remainder(
    beta,
    omega,
    half_width,
    mode,
    a_static,
    edges,
    steps,
    h,
    lam,
    mu,
    rho,
    eta,
    half_space,
    damping,
    omega_ref,
    use_table,
    table,
    lnk0,
    dlnk,
    ds,
    v0,
    kmin,
    kmax,
    vmax,
    row_line,
    lines,
    line_start,
    line_lnk0,
    line_step,
    line_nodes,
    out,
):
    """The strip integrals of the track-ground coupling without their static parts, per row i.

    ``(1/pi) int f(gamma) d gamma`` over ``[0, edges[i, -1]]`` by 3-point Gauss-Legendre panels on the segments
    ``[edges[i, s], edges[i, s + 1]]`` with steps ``steps[i, s]``, with ``f`` by ``mode``:

    - 0, vertical ([TGV] ``chbar``): ``(G_zz - A / k) sinc(gamma b)``;
    - 1, lateral: ``(G_yy - (C gamma^2 + D beta^2) / k^3) sinc(gamma b)``,
      ``G_yy = (gamma^2 G_rr + beta^2 G_tt) / k^2``;
    - 2, rocking: ``G_zz |Q(gamma)|^2 (4 b^4 / 9)`` (no static part: the integrand is regular at 0).

    ``a_static[i] = (A, 0)`` or ``(C, D)``: the high-wavenumber (static) limits, which the caller
    integrates in closed form. Rows with ``row_line[i] >= 0`` take G from that line (as in
    :func:`transfer_rows`), the others from the table where it covers the point, else from the kernel.
    """
    nb = beta.size
    nl = h.size
    nseg = steps.shape[1]
    for i in prange(nb):
        ws = make_workspace(nl)
        res = np.zeros(N_OUT, dtype=np.complex128)
        wk = np.empty(4)
        wv = np.empty(4)
        comps = np.empty(2, dtype=np.int64)
        nc = 1
        comps[0] = 3
        if mode == 1:
            comps[0] = 0
            comps[1] = 4
            nc = 2
        total = 0j
        b2 = beta[i] * beta[i]
        u = row_line[i]
        for seg in range(nseg):
            g0 = edges[i, seg]
            g1 = edges[i, seg + 1]
            if g1 <= g0:
                continue
            # three-point Gauss-Legendre panels, each three steps wide (as in transfer_rows)
            n = int(np.ceil((g1 - g0) / (3 * steps[i, seg])))
            panel = (g1 - g0) / n
            for jj in range(3 * n):
                j = jj // 3
                g = g0 + (j + 0.5 + 0.5 * GL_NODES[jj - 3 * j]) * panel
                d = 0.5 * panel * GL_WEIGHTS[jj - 3 * j]
                k2 = b2 + g * g
                k = np.sqrt(k2)
                w_i = omega[i]
                if u >= 0:
                    x = g * half_width
                    if mode == 0:
                        gzz = line_rz_zz(lines, line_start[u], line_lnk0[u], line_step, line_nodes[u], k2)[1]
                        total += (gzz - a_static[i, 0] / k) * (np.sin(x) / x) * d
                        continue
                    line_values(lines, line_start[u], line_lnk0[u], line_step, line_nodes[u], k, comps, nc, res, wk)
                    if mode == 1:
                        gyy = (g * g * res[0] + b2 * res[4]) / k2
                        total += (gyy - (a_static[i, 0] * g * g + a_static[i, 1] * b2) / (k2 * k)) * (np.sin(x) / x) * d
                    else:
                        total += res[3] * rocking_weight(g, half_width) * d
                    continue
                if use_table and w_i != 0.0 and k >= kmin and k <= kmax and abs(w_i) <= vmax * k:
                    for n_c in range(nc):
                        res[comps[n_c]] = lookup(table, comps[n_c], lnk0, dlnk, ds, v0, k, w_i, wk, wv)
                else:
                    point(k, w_i, h, lam, mu, rho, eta, half_space, damping, omega_ref, 0, 0, False, res, ws)
                x = g * half_width
                if mode == 0:
                    total += (res[3] - a_static[i, 0] / k) * (np.sin(x) / x) * d
                elif mode == 1:
                    gyy = (g * g * res[0] + b2 * res[4]) / k2
                    total += (gyy - (a_static[i, 0] * g * g + a_static[i, 1] * b2) / (k2 * k)) * (np.sin(x) / x) * d
                else:
                    total += res[3] * rocking_weight(g, half_width) * d
        out[i] = total / np.pi


@njit
def graded_steps(edges, steps, merged, gamma, width, out):
    """The steps of :func:`tgvkit.coupling._pole_segments`: per row r and new segment m (between
    ``merged[r, m]`` and ``merged[r, m + 1]``, midpoint ``g``) the smaller of the original step of the segment of
    ``edges[r]`` holding g and, over the row's poles (NaN: none), ``max(|g - gamma_p| / 4.5, width_p / 8)``."""
    n_rows, n_new = out.shape
    n_seg = steps.shape[1]
    for r in range(n_rows):
        for m in range(n_new):
            g = 0.5 * (merged[r, m] + merged[r, m + 1])
            seg = 0
            for e in range(1, edges.shape[1] - 1):
                if edges[r, e] <= g:
                    seg += 1
            if seg > n_seg - 1:
                seg = n_seg - 1
            step = steps[r, seg]
            for p in range(gamma.shape[1]):
                if np.isfinite(gamma[r, p]):
                    near = max(abs(g - gamma[r, p]) / 4.5, width[r, p] / 8)
                    if near < step:
                        step = near
            out[r, m] = step


@njit
def _row_values(
    b,
    omega,
    g,
    mode,
    half_width,
    subtract,
    a_top,
    b_top,
    c_top,
    d_top,
    kappa2,
    comps,
    use_table,
    table,
    lnk0,
    dlnk,
    ds,
    v0,
    kmin,
    kmax,
    vmax,
    h,
    lam,
    mu,
    rho,
    eta,
    half_space,
    damping,
    omega_ref,
    rcv,
    res,
    ws,
    wk,
    wv,
    val,
):
    """``val[c]`` = (u, v, w)(beta, gamma > 0) per unit strip load, times Q(gamma), less the regularised
    static part when ``subtract`` (vertical load on the surface)."""
    k = np.sqrt(b * b + g * g)
    green(
        k,
        omega,
        comps,
        use_table,
        table,
        lnk0,
        dlnk,
        ds,
        v0,
        kmin,
        kmax,
        vmax,
        h,
        lam,
        mu,
        rho,
        eta,
        half_space,
        damping,
        omega_ref,
        rcv,
        res,
        ws,
        wk,
        wv,
    )
    _combine(b, g, strip_transform(g, half_width, mode), mode, subtract, a_top, b_top, c_top, d_top, kappa2, res, val)


@njit
def _combine(b, g, q, mode, subtract, a_top, b_top, c_top, d_top, kappa2, res, val):
    """``val`` of :func:`_row_values` from the flexibility ``res`` at (k = sqrt(beta^2 + gamma^2), omega) and
    the strip's transform q."""
    k2 = b * b + g * g
    k = np.sqrt(k2)
    c = b / k
    s = g / k
    if mode == 1:
        grr = res[0]
        gtt = res[4]
        val[0] = c * s * (grr - gtt) * q
        val[1] = (s * s * grr + c * c * gtt) * q
        val[2] = s * res[2] * q
        return
    _vertical(b, g, k2, res[1], res[3], q, subtract, a_top, b_top, c_top, d_top, kappa2, val)


@njit
def _vertical(b, g, k2, grz, gzz, q, subtract, a_top, b_top, c_top, d_top, kappa2, val):
    """``val`` = (u, v, w) of a vertical strip load at (beta, gamma) from ``G_rz``, ``G_zz`` and Q, less,
    with ``subtract``, the top material's static field regularised at k -> 0 on the scale kappa (closed form
    added back by the caller): ``A / sqrt(k^2 + kappa^2) + C / (k^2 + kappa^2)^{3/2} + D / (k^2 + kappa^2)^{5/2}``
    (its first two dynamic terms too), ``B beta / (k^2 + kappa^2)``, ``B gamma / (k^2 + kappa^2)``."""
    k = np.sqrt(k2)
    cu = b / k * grz
    cv = g / k * grz
    if subtract:
        r2 = k2 + kappa2
        gzz = gzz - (a_top + (c_top + d_top / r2) / r2) / np.sqrt(r2)
        cu = cu - b_top * b / r2
        cv = cv - b_top * g / r2
    val[0] = cu * q
    val[1] = cv * q
    val[2] = gzz * q


@njit
def parity(mode, comp):
    """+1 where the component is even in gamma (cos transform), -1 where odd (i sin transform)."""
    if mode == 0:
        return -1 if comp == 1 else 1
    if mode == 1:
        return 1 if comp == 1 else -1
    return 1 if comp == 1 else -1  # rocking: Q odd, so u and w odd, v even


@njit(parallel=True)
def transfer_rows(
    beta,
    omega,
    edges,
    steps,
    offsets,
    mode,
    half_width,
    subtract,
    a_top,
    b_top,
    c_top,
    d_top,
    kappa2,
    h,
    lam,
    mu,
    rho,
    eta,
    half_space,
    damping,
    omega_ref,
    rcv,
    use_table,
    table,
    lnk0,
    dlnk,
    ds,
    v0,
    kmin,
    kmax,
    vmax,
    row_line,
    lines,
    line_start,
    line_lnk0,
    line_step,
    line_nodes,
    out,
):
    """``out[c, i, o] = (1/2 pi) int G_c(beta_i, gamma, omega_i) Q(gamma) exp(i gamma y_o) d gamma`` (less the
    regularised static part with ``subtract``), on row i's own segments, summed exactly at every offset.

    Both signs of gamma come from the parity of each component: even ones give ``2 cos(gamma y)``, odd
    ones ``2i sin(gamma y)``. Rows with ``row_line[i] = u >= 0`` take G from line u
    (:func:`tgvkit._kernels.table.build_lines`, at their omega), the others from the table or the kernel.
    """
    nb = beta.size
    nl = h.size
    ny = offsets.size
    nseg = steps.shape[1]
    for i in prange(nb):
        ws = make_workspace(nl)
        res = np.zeros(N_OUT, dtype=np.complex128)
        wk = np.empty(4)
        wv = np.empty(4)
        comps = np.empty(3, dtype=np.int64)
        nc = _components(mode, comps)
        val = np.zeros(3, dtype=np.complex128)
        acc = np.zeros((3, ny), dtype=np.complex128)
        phasor = np.zeros((3, ny), dtype=np.complex128)
        rot = np.zeros(ny, dtype=np.complex128)
        signs = np.empty(3, dtype=np.int64)
        for comp in range(3):
            signs[comp] = parity(mode, comp)
        b = beta[i]
        w = omega[i]
        u = row_line[i]
        fast = mode == 0 and use_table and w != 0.0
        for seg in range(nseg):
            g0 = edges[i, seg]
            g1 = edges[i, seg + 1]
            if g1 <= g0:
                continue
            # three-point Gauss-Legendre panels, each three steps wide: as many points as the midpoint rule,
            # error O(h^6) on the smooth stretches (the evanescent field far from the track is a small
            # difference of large terms, which the midpoint rule's O(h^2) leaves as noise)
            n = int(np.ceil((g1 - g0) / (3 * steps[i, seg])))
            panel = (g1 - g0) / n
            for jj in range(3 * n):
                j = jj // 3
                node = jj - 3 * j
                g = g0 + (j + 0.5 + 0.5 * GL_NODES[node]) * panel
                d = 0.5 * panel * GL_WEIGHTS[node]
                k2 = b * b + g * g
                k = np.sqrt(k2)
                if u >= 0 and mode == 0:
                    grz, gzz = line_rz_zz(lines, line_start[u], line_lnk0[u], line_step, line_nodes[u], k2)
                    _vertical(
                        b,
                        g,
                        k2,
                        grz,
                        gzz,
                        strip_transform(g, half_width, 0),
                        subtract,
                        a_top[i],
                        b_top[i],
                        c_top[i],
                        d_top[i],
                        kappa2[i],
                        val,
                    )
                elif u >= 0:
                    line_values(lines, line_start[u], line_lnk0[u], line_step, line_nodes[u], k, comps, nc, res, wk)
                    _combine(
                        b,
                        g,
                        strip_transform(g, half_width, mode),
                        mode,
                        subtract,
                        a_top[i],
                        b_top[i],
                        c_top[i],
                        d_top[i],
                        kappa2[i],
                        res,
                        val,
                    )
                elif fast and k >= kmin and k <= kmax and abs(w) <= vmax * k:
                    # the vertical load from the table: both columns from one set of weights
                    grz, gzz = lookup_rz_zz(table, lnk0, dlnk, ds, v0, k, w, wk, wv)
                    _vertical(
                        b,
                        g,
                        k2,
                        grz,
                        gzz,
                        strip_transform(g, half_width, 0),
                        subtract,
                        a_top[i],
                        b_top[i],
                        c_top[i],
                        d_top[i],
                        kappa2[i],
                        val,
                    )
                else:
                    _row_values(
                        b,
                        w,
                        g,
                        mode,
                        half_width,
                        subtract,
                        a_top[i],
                        b_top[i],
                        c_top[i],
                        d_top[i],
                        kappa2[i],
                        comps[:nc],
                        use_table,
                        table,
                        lnk0,
                        dlnk,
                        ds,
                        v0,
                        kmin,
                        kmax,
                        vmax,
                        h,
                        lam,
                        mu,
                        rho,
                        eta,
                        half_space,
                        damping,
                        omega_ref,
                        rcv,
                        res,
                        ws,
                        wk,
                        wv,
                        val,
                    )
                # exp(i gamma y) of each node advances by exp(i panel y) from panel to panel (recomputed every
                # RESYNC panels: the recurrence's rounding stays below 1e-13)
                exact = j % RESYNC == 0
                if jj == 0:
                    for o in range(ny):
                        rot[o] = np.exp(1j * panel * offsets[o])
                for o in range(ny):
                    if exact:
                        arg = g * offsets[o]
                        e = complex(np.cos(arg), np.sin(arg))
                    else:
                        e = phasor[node, o]
                    phasor[node, o] = e * rot[o]
                    cs = e.real * d
                    sn = e.imag * d
                    for comp in range(3):
                        if signs[comp] == 1:
                            acc[comp, o] += val[comp] * cs
                        else:
                            acc[comp, o] += val[comp] * (1j * sn)
        for comp in range(3):
            for o in range(ny):
                out[comp, i, o] = acc[comp, o] / np.pi


@njit(parallel=True)
def transfer_line(
    beta,
    omega,
    dgamma,
    nhalf,
    mode,
    half_width,
    subtract,
    a_top,
    b_top,
    c_top,
    d_top,
    kappa2,
    h,
    lam,
    mu,
    rho,
    eta,
    half_space,
    damping,
    omega_ref,
    rcv,
    use_table,
    table,
    lnk0,
    dlnk,
    ds,
    v0,
    kmin,
    kmax,
    vmax,
    row_line,
    lines,
    line_start,
    line_lnk0,
    line_step,
    line_nodes,
    shift,
    mirror,
    out,
):
    """The integrand of :func:`transfer_rows` on the uniform grid ``gamma_j = (j + 1/2) dgamma``, both signs,
    in the order of an inverse FFT and multiplied by ``shift`` (the offsets' origin): ``out[c, i, j]`` for
    ``j = 0 ... N - 1`` holds ``gamma_j`` for ``j < N/2`` and ``gamma_{j - N}`` above (``N = 2 nhalf``). Rows
    with ``row_line[i] >= 0`` take G from that line, as in :func:`transfer_rows`. Without ``mirror``:
    ``gamma_j > 0`` alone, ``out[c, i, j]`` for ``j < nhalf``, unshifted (for the cosine and sine transforms
    of offsets from y = 0; each component is even or odd in gamma, :func:`parity`)."""
    nb = beta.size
    nl = h.size
    size = 2 * nhalf
    q = np.empty(nhalf, dtype=np.complex128)
    for j in range(nhalf):
        q[j] = strip_transform((j + 0.5) * dgamma, half_width, mode)
    for i in prange(nb):
        ws = make_workspace(nl)
        res = np.zeros(N_OUT, dtype=np.complex128)
        wk = np.empty(4)
        wv = np.empty(4)
        comps = np.empty(3, dtype=np.int64)
        nc = _components(mode, comps)
        val = np.zeros(3, dtype=np.complex128)
        b = beta[i]
        w = omega[i]
        u = row_line[i]
        fast = mode == 0 and use_table and w != 0.0
        for j in range(nhalf):
            g = (j + 0.5) * dgamma
            k2 = b * b + g * g
            k = np.sqrt(k2)
            if u >= 0 and mode == 0:
                # the vertical load from its line: the costliest loop of output 4, written out
                grz, gzz = line_rz_zz(lines, line_start[u], line_lnk0[u], line_step, line_nodes[u], k2)
                rk = 1.0 / k
                cu = b * rk * grz
                cv = g * rk * grz
                if subtract:
                    r2 = 1.0 / (k2 + kappa2[i])
                    gzz = gzz - (a_top[i] + (c_top[i] + d_top[i] * r2) * r2) * np.sqrt(r2)
                    cu = cu - b_top[i] * b * r2
                    cv = cv - b_top[i] * g * r2
                if not mirror:
                    out[0, i, j] = cu * q[j]
                    out[1, i, j] = cv * q[j]
                    out[2, i, j] = gzz * q[j]
                    continue
                sp = shift[nhalf + j] * q[j]
                sm = shift[nhalf - 1 - j] * q[j]
                out[0, i, j] = cu * sp
                out[0, i, size - 1 - j] = cu * sm
                out[1, i, j] = cv * sp
                out[1, i, size - 1 - j] = -cv * sm  # v is odd in gamma (parity)
                out[2, i, j] = gzz * sp
                out[2, i, size - 1 - j] = gzz * sm
                continue
            if u >= 0:
                line_values(lines, line_start[u], line_lnk0[u], line_step, line_nodes[u], k, comps, nc, res, wk)
                _combine(b, g, q[j], mode, subtract, a_top[i], b_top[i], c_top[i], d_top[i], kappa2[i], res, val)
            elif fast and k >= kmin and k <= kmax and abs(w) <= vmax * k:
                grz, gzz = lookup_rz_zz(table, lnk0, dlnk, ds, v0, k, w, wk, wv)
                _vertical(b, g, k2, grz, gzz, q[j], subtract, a_top[i], b_top[i], c_top[i], d_top[i], kappa2[i], val)
            else:
                _row_values(
                    b,
                    w,
                    g,
                    mode,
                    half_width,
                    subtract,
                    a_top[i],
                    b_top[i],
                    c_top[i],
                    d_top[i],
                    kappa2[i],
                    comps[:nc],
                    use_table,
                    table,
                    lnk0,
                    dlnk,
                    ds,
                    v0,
                    kmin,
                    kmax,
                    vmax,
                    h,
                    lam,
                    mu,
                    rho,
                    eta,
                    half_space,
                    damping,
                    omega_ref,
                    rcv,
                    res,
                    ws,
                    wk,
                    wv,
                    val,
                )
            for comp in range(3):
                if not mirror:
                    out[comp, i, j] = val[comp]
                    continue
                out[comp, i, j] = val[comp] * shift[nhalf + j]
                out[comp, i, size - 1 - j] = parity(mode, comp) * val[comp] * shift[nhalf - 1 - j]
