"""Benchmark: simulated seconds per wall-clock second of the time-domain simulation, and its Numba time loop
against a plain NumPy implementation of the same step (issue 12).

On the seed 003 reference track (``tg.timedomain.seed003_track()``) over an AAR class 2 profile
(``tg.irregularity.profile("aar", ..., 0.01, seed=3, track_class=2)``), after a warm-up call that compiles
the kernels:

- the seed 003 quarter car (``"Quarter car 1 (Brussels tram)"``) at 100 km/h for 1 s of travel: the wall time
  of ``tg.timedomain.simulate`` (best of 3, set-up included) and the simulated seconds per wall-clock second;
- the Mk3 coach (4 wheelsets) at 160 km/h for 1 s: the same figures;
- on a short run of each (``--short``, default 0.2 s), the time per step of the time loop, the Numba kernel
  ``tgvkit._kernels.timedomain.integrate`` against :func:`numpy_integrate` below (the same algorithm, one
  Python iteration per step, NumPy/SciPy operations within it), both put in ``simulate`` through
  ``tgvkit.timedomain.simulation._INTEGRATE`` in the same process; and the largest difference between their
  results (contact force relative to the static wheelset load, vehicle and rail displacements, sleeper forces).

    python benchmarks/timedomain.py [--short 0.2] [--repeat 3] [--numpy-repeat 2]

Targets (issue 12): faster than real time for the quarter car (simulated s / wall s > 1); the Numba step at
least 20 times faster than the NumPy step.
"""

from __future__ import annotations

import argparse
import inspect
import math
import os
import time

os.environ.setdefault("TQDM_DISABLE", "1")

import numpy as np
import scipy.linalg
import scipy.sparse

import tgvkit as tg
import tgvkit.timedomain.simulation as _simulation

# -- the NumPy reference of the time loop ------------------------------------------------------------------------------


def _hermite(xi, h):
    """Cubic Hermite shape functions and their x-derivatives at ``xi`` (an array), shape (xi.size, 4)."""
    x2 = xi * xi
    x3 = x2 * xi
    shape = np.stack([1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)], axis=-1)
    slope = np.stack(
        [(-6.0 * xi + 6.0 * x2) / h, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / h, 3.0 * x2 - 2.0 * xi], axis=-1
    )
    return shape, slope


def _element_dofs(node_w, e):
    """The dofs (w_i, theta_i, w_i+1, theta_i+1) of the elements e, shape (e.size, 4)."""
    w0, w1 = node_w[e], node_w[e + 1]
    return np.stack([w0, w0 + 1, w1, w1 + 1], axis=-1)


def _damper_force(vt, ft, nt, vel):
    """A piecewise-linear force-velocity table, extended linearly beyond its ends (as the kernel's)."""
    j = int(np.clip(np.searchsorted(vt[:nt], vel, side="left") - 1, 0, nt - 2))
    slope = (ft[j + 1] - ft[j]) / (vt[j + 1] - vt[j])
    return ft[j] + slope * (vel - vt[j]), slope


def numpy_integrate(
    chol,
    mband,
    kband,
    ci,
    cj,
    cval,
    node_w,
    h,
    x_rail0,
    shift_dofs,
    shift_len,
    shift_bays,
    shift_at,
    sup_dof,
    sup_k,
    sup_c,
    sup_first,
    rec_x,
    mv,
    cv,
    kv,
    gv,
    trow,
    mx_rows,
    mx_alpha,
    mx_beta,
    nd_rows,
    nd_v,
    nd_f,
    nd_n,
    wheel_x0,
    speed,
    kh,
    mode,
    n0,
    d0,
    px,
    ph,
    dt,
    n_steps,
    every,
    u,
    v,
    a,
    q,
    qd,
    qdd,
    p,
    fm,
    out_p,
    out_q,
    out_qd,
    out_qdd,
    out_rail,
    out_sleeper,
    out_loss,
    out_energy,
    energy,
    counter,
    schur_min=0,
):
    """:func:`tgvkit._kernels.timedomain.integrate` in NumPy/SciPy: the same Newmark step (track's free
    response, contact points, Newton on the vehicle and the contact forces, state update, record), a Python
    loop over the steps with vectorised operations inside each; the same arguments, the state and the outputs
    updated in place. The energy balance is not implemented (``energy=True`` is refused)."""
    if energy:
        raise NotImplementedError("numpy_integrate: energy=True is not implemented")
    n = u.size
    nv = q.size
    nw = p.size
    nm = mx_alpha.size
    ndp = nd_n.size
    p_band = mband.shape[0] - 1
    a0 = 4.0 / (dt * dt)
    a1 = 2.0 / dt
    a2 = 4.0 / dt
    n_el = node_w.size - 1
    length = n_el * h
    # the kernel's factor, rows[i, d] = L[i, i - d] with 1 / L_ii in rows[i, 0], in LAPACK's lower band layout
    # (cho_solve_banded: lower[d, j] = L[j + d, j]): the same L
    lower = np.zeros((p_band + 1, n))
    lower[0] = 1.0 / chol[:, 0]
    for d in range(1, p_band + 1):
        lower[d, : n - d] = chol[d:, d]
    factor = (lower, True)
    damping = scipy.sparse.csr_matrix((cval, (ci, cj)), shape=(n, n))

    def solve(b):
        return scipy.linalg.cho_solve_banded(factor, b, check_finite=False)

    def band_matvec(x):
        out = mband[0] * x
        for d in range(1, p_band + 1):
            band = mband[d, : n - d]
            out[d:] += band * x[: n - d]
            out[: n - d] += band * x[d:]
        return out

    col = np.zeros((nw, 4, n))
    cur_el = np.full(nw, -1)
    unit = np.zeros((n, 4))
    rear = wheel_x0.min()
    jlin = a0 * mv + a1 * cv + kv
    jvv = jlin
    if nm:
        jvv = jvv + (mx_rows.T / mx_alpha) @ mx_rows
    scale = max(1.0, float(np.abs(n0).max()))
    eye = np.eye(nw)
    jac = np.zeros((nv + nw, nv + nw))
    res = np.zeros(nv + nw)
    two_trow_t = 2.0 * trow.T
    support = np.arange(sup_dof.size)
    failed = 0
    slot = 0
    for step in range(1, n_steps + 1):
        counter[0] = step
        t = step * dt
        # -- the moving window --
        if shift_dofs > 0 and rear + speed * t - x_rail0 > shift_at:
            for x in (u, v, a):
                x[: n - shift_dofs] = x[shift_dofs:].copy()
                x[n - shift_dofs :] = 0.0
            x_rail0 += shift_len
            sup_first += shift_bays
            cur_el[:] = -1
        # -- the track's free response (contact forces zero) --
        rhs = band_matvec(a0 * u + a2 * v + a) + damping @ (a1 * u + v)
        y = solve(rhs)
        # -- the contact points --
        s = wheel_x0 + speed * t - x_rail0
        e = np.clip(np.floor(s / h).astype(np.int64), 0, n_el - 1)
        shape, _ = _hermite(s / h - e, h)
        dofs = _element_dofs(node_w, e)
        new = np.flatnonzero(e != cur_el)
        if new.size:
            # the columns of K_eff^-1 for the dofs of the wheels' new elements
            unit = np.zeros((n, 4 * new.size))
            unit[dofs[new].ravel(), np.arange(4 * new.size)] = 1.0
            col[new] = solve(unit).T.reshape(new.size, 4, n)
            cur_el[new] = e[new]
        xw = wheel_x0 + speed * t
        i = np.clip(np.searchsorted(px, xw, side="right") - 1, 0, px.size - 2)
        hslope = (ph[i + 1] - ph[i]) / (px[i + 1] - px[i])
        hgt = ph[i] + hslope * (xw - px[i])
        yc = np.einsum("ja,ja->j", shape, y[dofs])
        # flex[j, k] = N_j^T K_eff^-1 N_k
        flex = np.einsum("ja,kb,kbja->jk", shape, shape, col[:, :, dofs])
        # -- Newton on the vehicle and the contact forces --
        # the kernel's linear part (a0 M + a1 C + K) (q_n+1 - q_n) + known, and its Taylor first guess
        known = kv @ q - mv @ (a2 * qd + qdd) - cv @ qd - gv
        q_new = q + dt * qd + 0.5 * dt * dt * qdd
        p_new = p.copy()
        converged = False
        for _ in range(100):
            dq = q_new - q
            qd_new = a1 * dq - qd
            res[:nv] = known + jlin @ dq + two_trow_t @ p_new
            jac[:nv, :nv] = jvv
            jac[:nv, nv:] = two_trow_t
            if nm:
                fm_new = (mx_rows @ dq + fm * mx_beta) / mx_alpha
                res[:nv] += mx_rows.T @ fm_new
            for dd in range(ndp):
                f, c = _damper_force(nd_v[dd], nd_f[dd], nd_n[dd], nd_rows[dd] @ qd_new)
                res[:nv] += nd_rows[dd] * f
                jac[:nv, :nv] += a1 * c * np.outer(nd_rows[dd], nd_rows[dd])
            approach = hgt - yc + trow @ q_new - flex @ p_new
            if mode == 1:
                kd = 1.5 * n0 / d0
                f = n0 + kd * (approach - d0)
            else:
                root = np.sqrt(np.maximum(approach, 0.0))
                touching = approach > 0.0
                f = np.where(touching, kh * approach * root, 0.0)
                kd = np.where(touching, 1.5 * kh * root, 0.0)
            res[nv:] = p_new - f
            jac[nv:, :nv] = -kd[:, None] * trow
            jac[nv:, nv:] = kd[:, None] * flex + eye
            delta = np.linalg.solve(jac, -res)
            q_new += delta[:nv]
            p_new += delta[nv:]
            if np.abs(delta[nv:]).max() <= 1e-10 * scale and np.abs(delta[:nv]).max() <= 1e-13:
                converged = True
                break
        if not converged:
            failed += 1
        # -- the new state --
        dq = q_new - q
        qd_new = a1 * dq - qd
        qdd_new = a0 * dq - a2 * qd - qdd
        if nm:
            fm[:] = (mx_rows @ dq + fm * mx_beta) / mx_alpha
        u_new = y + (p_new[:, None] * shape).ravel() @ col.reshape(4 * nw, n)
        du = u_new - u
        a_new = a0 * du - a2 * v - a
        v[:] = a1 * du - v
        a[:] = a_new
        u[:] = u_new
        q[:] = q_new
        qd[:] = qd_new
        qdd[:] = qdd_new
        p[:] = p_new
        if mode == 0:
            out_loss[p_new <= 0.0] += dt
        # -- record --
        if step % every == 0:
            out_p[slot] = 2.0 * p
            out_q[slot] = q
            out_qd[slot] = qd
            out_qdd[slot] = qdd
            s = rec_x - x_rail0
            outside = (s < 0.0) | (s > length)
            e = np.clip(np.floor(s / h).astype(np.int64), 0, n_el - 1)
            rshape, _ = _hermite(s / h - e, h)
            out_rail[slot] = np.where(outside, 0.0, np.einsum("ra,ra->r", rshape, u[_element_dofs(node_w, e)]))
            g = sup_first + support
            inside = (g >= 0) & (g < out_sleeper.shape[1])
            out_sleeper[slot, g[inside]] = 2.0 * (sup_k * u[sup_dof] + sup_c * v[sup_dof])[inside]
            slot += 1
    return failed


# -- the benchmark ----------------------------------------------------------------------------------------------------

_N_STEPS = list(inspect.signature(numpy_integrate).parameters).index("n_steps")


class Timed:
    """A time loop for ``_INTEGRATE`` that records the wall time of its calls and their step counts."""

    def __init__(self, integrate):
        self.integrate, self.seconds, self.steps = integrate, 0.0, 0

    def __call__(self, *args):
        t0 = time.perf_counter()
        out = self.integrate(*args)
        self.seconds += time.perf_counter() - t0
        self.steps += args[_N_STEPS]
        return out


def run(case, integrate, duration):
    """``simulate`` with the time loop ``integrate``: (dataset, wall time of simulate, time in the loop, steps)."""
    vehicle, track, speed, profile = case
    timed = Timed(integrate)
    saved = _simulation._INTEGRATE
    _simulation._INTEGRATE = timed
    try:
        t0 = time.perf_counter()
        ds = tg.timedomain.simulate(vehicle, track, speed, irregularity=profile, duration=duration)
        wall = time.perf_counter() - t0
    finally:
        _simulation._INTEGRATE = saved
    return ds, wall, timed.seconds, timed.steps


def best_run(case, integrate, duration, repeat, loop=False):
    """The run of ``repeat`` with the shortest time of simulate, or of the time loop alone (``loop``)."""
    runs = [run(case, integrate, duration) for _ in range(repeat)]
    return min(runs, key=lambda r: r[2] if loop else r[1])


def difference(ref, other):
    """Largest differences: contact force / static load, vehicle and rail displacement [m], sleeper force / load."""
    load = np.asarray(ref.attrs["static_wheelset_load"]).max()
    return (
        float(np.abs(other["contact_force"] - ref["contact_force"]).max()) / load,
        float(np.abs(other["displacement"] - ref["displacement"]).max()),
        float(np.abs(other["rail_displacement"] - ref["rail_displacement"]).max()),
        float(np.abs(other["sleeper_force"] - ref["sleeper_force"]).max()) / load,
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--short", type=float, default=0.2, help="duration of the Numba/NumPy runs [s]")
    parser.add_argument("--repeat", type=int, default=3, help="repeats of the Numba runs (the best is kept)")
    parser.add_argument("--numpy-repeat", type=int, default=2, help="repeats of the NumPy runs (the best is kept)")
    args = parser.parse_args()
    track = tg.timedomain.seed003_track()
    duration = 1.0
    cases = {}
    for label, name, kmh in (
        ("quarter car, 100 km/h", "Quarter car 1 (Brussels tram)", 100.0),
        ("Mk3 coach, 160 km/h", "Mk3 coach", 160.0),
    ):
        vehicle = tg.database.vehicle(name)
        speed = kmh / 3.6
        front = float(np.ptp(vehicle.wheelset_positions))  # the rear wheelset starts at x = 0
        length = math.ceil(front + speed * duration + 2.0)
        profile = tg.irregularity.profile("aar", length, 0.01, seed=3, track_class=2)
        cases[label] = (vehicle, track, speed, profile)
    kernel = _simulation._INTEGRATE
    for case in cases.values():
        run(case, kernel, 0.002)  # compile (or load from the cache) and warm

    rows = []
    agreement = {}
    time_steps = {}
    for label, case in cases.items():
        ds, wall, loop, steps = best_run(case, kernel, duration, args.repeat)
        rate = duration / wall
        time_steps[label] = ds.attrs["time_step"]
        target = f"> 1 sim s / wall s: {'met' if rate > 1 else 'NOT met'}" if label.startswith("quarter") else ""
        rows.append(
            (f"{label}, {duration:g} s, simulate (Numba)", wall, f"{rate:.2f}", f"{1e6 * loop / steps:.1f}", "", target)
        )
    for label, case in cases.items():
        ref, _, loop_nb, steps_nb = best_run(case, kernel, args.short, args.repeat, loop=True)
        ds, _, loop_np, steps_np = best_run(case, numpy_integrate, args.short, args.numpy_repeat, loop=True)
        step_nb, step_np = loop_nb / steps_nb, loop_np / steps_np
        ratio = step_np / step_nb
        rows.append((f"{label}, {args.short:g} s, NumPy time loop", loop_np, "", f"{1e6 * step_np:.1f}", "1.0", ""))
        rows.append(
            (
                f"{label}, {args.short:g} s, Numba time loop",
                loop_nb,
                "",
                f"{1e6 * step_nb:.1f}",
                f"{ratio:.1f}",
                f">= 20 x NumPy: {'met' if ratio >= 20 else 'NOT met'}",
            )
        )
        agreement[label] = difference(ref, ds) + (ref.attrs["newton_failures"], ds.attrs["newton_failures"])

    steps = ", ".join(f"{label.split(',')[0]} {dt:.3g} s" for label, dt in time_steps.items())
    print(
        f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}; seed 003 track, AAR class "
        f"2 profile (seed 3); time step: {steps}"
    )
    print(
        "time: simulate (set-up included, best of the repeats) or the time loop alone; us/step: in the time loop; "
        "ratio: NumPy step / Numba step"
    )
    print(f"{'case':46s} {'time [s]':>9s} {'sim s/wall s':>12s} {'us/step':>8s} {'ratio':>6s}  target")
    for label, t, rate, per_step, ratio, target in rows:
        print(f"{label:46s} {t:9.3f} {rate:>12s} {per_step:>8s} {ratio:>6s}  {target}")
    print()
    print(
        "NumPy loop against Numba, largest differences: contact force and sleeper force relative to the static "
        "wheelset load, vehicle and rail displacement [m]"
    )
    for label, (dp, dq, dr, ds_, f_nb, f_np) in agreement.items():
        ok = dp < 1e-9
        print(
            f"  {label:24s} contact force {dp:.1e} (< 1e-9: {'met' if ok else 'NOT met'}), vehicle {dq:.1e} m, "
            f"rail {dr:.1e} m, sleeper force {ds_:.1e}; Newton failures {f_nb} / {f_np}"
        )


if __name__ == "__main__":
    main()
