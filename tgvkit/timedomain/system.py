"""The assembled time-domain system: the vehicle's matrices, the finite rail on its supports, the static state.

The pieces :func:`tgvkit.timedomain.simulate` builds before its time loop ([Kouroussis2012], [Kouroussis2010]):
the vehicle's mass, damping and stiffness matrices with its gravity loads, Maxwell elements and non-linear
dampers (:func:`tgvkit.vehicle.assemble`); the finite rail (Hermite beam elements, consistent mass) on its
pad - sleeper - ballast (- foundation) chains with the absorbing zones at its ends, banded for the kernel
(:mod:`tgvkit._kernels.timedomain`); and the static equilibrium of the vehicle on the track under gravity,
solved by Newton on the whole system. The model and its conventions are those of
:mod:`tgvkit.timedomain.simulation`.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from .. import vehicle as _vehicle
from .._kernels import timedomain as _k
from ..params import GRAVITY, Train, Vehicle
from .track import DiscreteTrack, beam_element

#: rail-to-ground damping per unit length at the ends [N s m-2 per kg m-1 of rail]: 2 zeta omega with zeta = 1 at
#: 100 Hz, a mass-proportional damping that absorbs the T1-T2 range of [Kouroussis2012] (88-341 Hz) over a few metres
ABSORBING_DAMPING = 2.0 * 2.0 * math.pi * 100.0

#: stiffness-proportional damping of the rail's elements at the ends [s]: 2 zeta / omega with zeta = 1 at 1 kHz;
#: it absorbs the fast, short bending waves of the contact resonance that mass-proportional damping lets through
ABSORBING_STIFFNESS_DAMPING = 2.0 / (2.0 * math.pi * 1000.0)


# -- the vehicle ------------------------------------------------------------------------------------------------------


def vehicle_system(vehicle):
    """Mass, damping and stiffness matrices, gravity, wheel rows, Maxwell and non-linear dampers of a vehicle, or of
    a :class:`tgvkit.Train` on its reduced coordinates ``z`` (``q = N z``, :func:`tgvkit.vehicle.assemble_train`:
    the copies of each shared bogie tied together; :func:`train_coordinates` maps z back to every vehicle's
    degrees of freedom)."""
    if isinstance(vehicle, Train):
        mass, springs, rows, basis, _ = _vehicle.assemble_train(vehicle)
        shift = np.concatenate([_rigid_shift(veh) for veh in vehicle.vehicles])
        springs = [(suspension, basis.T @ row) for suspension, row in springs]
        mass_z = basis.T @ mass @ basis
        return _matrices(vehicle, mass_z, springs, rows, basis.T @ (GRAVITY * mass @ shift))
    mass, springs, rows = _vehicle.assemble(vehicle)
    return _matrices(vehicle, mass, springs, rows, GRAVITY * mass @ _rigid_shift(vehicle))


def _rigid_shift(vehicle: Vehicle) -> np.ndarray:
    """A rigid vertical translation: 1 on every bounce and wheelset coordinate, 0 on the pitches."""
    return np.array([0.0 if "pitch" in name else 1.0 for name in vehicle.degrees_of_freedom])


def train_coordinates(vehicle):
    """``(N, names, vehicle_index)``: the map of a train's reduced coordinates to its vehicles' degrees of freedom
    (``q = N z``), their names (the vehicle's number along the train, from 1, and its own name of the degree of
    freedom) and the vehicle each belongs to (from 0); for a Vehicle ``N`` is None and the names its own."""
    if not isinstance(vehicle, Train):
        return None, list(vehicle.degrees_of_freedom), np.zeros(len(vehicle.degrees_of_freedom), dtype=int)
    _, _, _, basis, _ = _vehicle.assemble_train(vehicle)
    names, index = [], []
    for i, veh in enumerate(vehicle.vehicles):
        names += [f"vehicle {i + 1}: {name}" for name in veh.degrees_of_freedom]
        index += [i] * len(veh.degrees_of_freedom)
    return basis, names, np.array(index, dtype=int)


def _matrices(vehicle, mass, springs, rows, gravity):
    """The matrices of :func:`vehicle_system` from the mass matrix, the suspensions' (element, row) pairs, the
    wheel rows and the gravity loads ``g M s`` (``s`` the rigid vertical translation)."""
    n = mass.shape[0]
    stiff = np.zeros((n, n))
    damp = np.zeros((n, n))
    maxwell, curves = [], []
    for suspension, row in springs:
        if suspension.loss_factor > 0:
            raise ValueError(
                f"simulate: vehicle {vehicle.name or getattr(vehicle, 'vehicle_type', '')!r} has a suspension with "
                f"a hysteretic loss factor ({suspension.loss_factor!r}), which has no causal time-domain form; "
                "replace it by a viscous damping (for example c = eta k / omega at the suspension's frequency omega)"
            )
        stiff += suspension.stiffness * np.outer(row, row)
        if suspension.damper_curve is not None:
            curves.append((row, suspension.damper_curve))
        elif suspension.series_stiffness is not None and suspension.damping > 0:
            maxwell.append((row, suspension.series_stiffness, suspension.damping))
        elif suspension.damping > 0:
            damp += suspension.damping * np.outer(row, row)
    return mass, damp, stiff, gravity, rows, maxwell, curves


def load_correction(kv, gv, trow, loads):
    """The gravity loads with the difference between the wheelset ``loads`` [N] (a train's assembly, which may hold
    published axle loads, :attr:`tgvkit.Train.axle_loads`) and those its masses put on rigid supports applied at
    the wheelsets (a constant force on each, an unsprung payload: the vehicle's dynamics are its masses', its
    static loads the assembly's, as in the frequency domain), and that difference [N] (None where the two agree
    to 1e-9 of the largest load, the vehicle's matrices unchanged). The supports' reactions ``R`` from
    ``K q + T^T R = g``, ``T q = 0`` (statically determinate for the vehicle types: the track's elasticity does
    not move them)."""
    nv, nw = kv.shape[0], trow.shape[0]
    saddle = np.block([[kv, trow.T], [trow, np.zeros((nw, nw))]])
    try:
        reactions = np.linalg.solve(saddle, np.concatenate([gv, np.zeros(nw)]))[nv:]
    except np.linalg.LinAlgError:  # (no static equilibrium: start='unloaded' runs it as it is)
        return gv, None
    difference = np.asarray(loads, dtype=float) - reactions
    if np.abs(difference).max() <= 1e-9 * np.abs(loads).max():
        return gv, None
    return gv + trow.T @ difference, difference


def wheelset_coords(vehicle, order) -> dict:
    """The coordinates along ``wheelset`` (leading first: ``order`` of the vehicle's or train's wheelsets): the
    position in the train at t = 0 [m] (:attr:`tgvkit.Train.wheelset_positions`, the leading vehicle's centre at
    0), the vehicle (from 0, the leading; a shared bogie's wheelset counts with the vehicle ahead) and the bogie
    (from 0 along the train, a shared bogie once; -1 for a vehicle without bogies)."""
    members = (
        vehicle.wheelset_members
        if isinstance(vehicle, Train)
        else tuple(((0, j),) for j in range(vehicle.number_of_wheelsets))
    )
    vehicles = vehicle.vehicles if isinstance(vehicle, Train) else (vehicle,)
    owner = np.array([m[0][0] for m in members])
    keys = [(i, j // 2) if vehicles[i].vehicle_type in (1, 2, 3) else None for i, j in (m[0] for m in members)]
    numbered = {key: n for n, key in enumerate(dict.fromkeys(k for k in keys if k is not None))}
    bogie = np.array([numbered[k] if k is not None else -1 for k in keys])
    return {
        "position": (
            "wheelset",
            vehicle.wheelset_positions[order],
            {"units": "m", "long_name": "position of the wheelset in the train at t = 0 (the leading centre at 0)"},
        ),
        "vehicle": ("wheelset", owner[order], {"long_name": "vehicle of the wheelset (0 leads)"}),
        "bogie": ("wheelset", bogie[order], {"long_name": "bogie of the wheelset along the train (-1: none)"}),
    }


# -- the track --------------------------------------------------------------------------------------------------------


class RailModel:
    """The assembled finite rail: banded M, C, K and the dof maps."""

    def __init__(self, track: DiscreteTrack, first: int, last: int, per_bay: int, absorbing_bays: int):
        bays = last - first
        n_el = bays * per_bay
        self.h = track.sleeper_spacing / per_bay
        self.x0 = first * track.sleeper_spacing
        flexible = not math.isinf(track.foundation_stiffness)
        per_support = 2 if flexible else 1
        # dof numbering along the rail: node i -> w, theta, then (at a sleeper) sleeper, (ballast)
        count = 2 + per_support * (np.arange(n_el + 1, dtype=np.int64) % per_bay == 0)
        node_w = np.concatenate([[0], np.cumsum(count)[:-1]]).astype(np.int64)
        sup_s = node_w[::per_bay] + 2
        sup_b = sup_s + 1 if flexible else np.full(bays + 1, -1, dtype=np.int64)
        self.n = int(count.sum())
        self.node_w, self.sup_s, self.sup_b = node_w, sup_s, sup_b
        # half-bandwidth: w_i .. theta_i+1 across a support's dofs (3 + 2); a rigid foundation's 4 is stored as
        # 5 with a zero diagonal, for the solve's unrolled sweeps (tgvkit._kernels.timedomain.band_solve)
        self.p = 5
        h, ei, m = self.h, track.rail_bending_stiffness, track.rail_mass
        ke, me = beam_element(h, ei, m)
        kb = np.zeros((self.p + 1, self.n))
        mb = np.zeros_like(kb)
        cb = np.zeros_like(kb)

        _k.assemble_rail(
            kb,
            mb,
            cb,
            node_w,
            ke,
            me,
            h,
            absorbing_bays * track.sleeper_spacing,
            ABSORBING_STIFFNESS_DAMPING,
            ABSORBING_DAMPING * m,
        )
        # staggered pads: sleeper k (global index) has the alternate pad when k is odd
        alternate = track.staggered & ((first + np.arange(bays + 1)) % 2 == 1)
        pad_k = np.where(alternate, track.alternate_pad_stiffness or 0.0, track.pad_stiffness)
        pad_c = np.where(alternate, track.alternate_pad_damping or 0.0, track.pad_damping)
        _k.assemble_supports(
            kb,
            mb,
            cb,
            node_w[::per_bay].copy(),
            sup_s,
            sup_b,
            pad_k,
            pad_c,
            track.sleeper_mass,
            track.ballast_stiffness,
            track.ballast_damping,
            track.ballast_mass,
            track.foundation_stiffness if flexible else 0.0,
            track.foundation_damping if flexible else 0.0,
        )
        # the lowest spring and dashpot, whose force goes into the ground
        sup_k = np.full(bays + 1, track.foundation_stiffness if flexible else track.ballast_stiffness)
        sup_c = np.full(bays + 1, track.foundation_damping if flexible else track.ballast_damping)
        self.kb, self.mb, self.cb = kb, mb, cb
        coo = self.sparse(cb).tocoo()
        self.ci, self.cj, self.cval = coo.row.astype(np.int64), coo.col.astype(np.int64), coo.data.copy()
        self.dofs_per_bay = 2 * per_bay + per_support
        self.force_dof = sup_b if flexible else sup_s
        self.sup_k, self.sup_c = sup_k, sup_c

    def sparse(self, band):
        """The full symmetric sparse matrix of a band."""
        n = self.n
        diags = [band[0]] + [band[d, : n - d] for d in range(1, self.p + 1)]
        lower = scipy.sparse.diags(diags, [0] + [-d for d in range(1, self.p + 1)], shape=(n, n), format="csr")
        return (lower + lower.T - scipy.sparse.diags(band[0])).tocsr()

    def shape_row(self, x):
        """The sparse row N(x) that interpolates the rail displacement at x."""
        s = x - self.x0
        e = min(max(int(math.floor(s / self.h)), 0), self.node_w.size - 2)
        shape, slope = np.zeros(4), np.zeros(4)
        _k.hermite(s / self.h - e, self.h, shape, slope)
        row = np.zeros(self.n)
        w0, w1 = self.node_w[e], self.node_w[e + 1]
        row[[w0, w0 + 1, w1, w1 + 1]] = shape
        return row


# -- the static state -------------------------------------------------------------------------------------------------


def static_state(tr: RailModel, kv, gv, trow, positions, heights, laws):
    """Newton on the whole static system: the track (K u = sum N^T P), the vehicle (K_v q = g - 2 T^T P)
    and the contacts (P = law(T q - N u + r)); P per wheel, ``laws[j](d) -> (force, slope)`` and
    ``laws[j].approach(force) -> d``."""
    k_t = tr.sparse(tr.kb)
    shapes = scipy.sparse.csr_matrix(np.array([tr.shape_row(x) for x in positions]))
    nw, nv = trow.shape
    # first guess: the wheel loads on a rigid rail (exact for a statically determinate vehicle), the track's
    # deflection under them, and the vehicle's deformation, moved along its rigid modes (the null space of K_v)
    # to give each contact its approach
    p = np.maximum(np.linalg.lstsq(2.0 * trow.T, gv, rcond=None)[0], 1e-6 * np.abs(gv).max())
    u = scipy.sparse.linalg.spsolve(k_t.tocsc(), shapes.T @ p)
    q = np.linalg.lstsq(kv, gv - 2.0 * trow.T @ p, rcond=None)[0]
    gap = np.array([law.approach(pj) for law, pj in zip(laws, p)]) - (trow @ q - shapes @ u + heights)
    rigid = scipy.linalg.null_space(kv)
    q = q + rigid @ np.linalg.lstsq(trow @ rigid, gap, rcond=None)[0]
    abs_kt, abs_shapes, abs_kv, abs_trow = abs(k_t), abs(shapes), np.abs(kv), np.abs(trow)
    for _ in range(100):
        d = trow @ q - shapes @ u + heights
        f, kd = np.array([law(x) for law, x in zip(laws, d)]).T
        residual = np.concatenate([k_t @ u - shapes.T @ p, kv @ q - gv + 2.0 * trow.T @ p, p - f])
        # converged: each residual below 1e-10 of the weight, or within the round-off of the terms it sums. The
        # track's rows sum terms of EI/h^3 times the deflection, 1e12 N for 2.5 mm elements (72 supports per
        # bay), whose round-off (1e-3 N) is far above 1e-10 of a tram's weight (4e-6 N): there Newton stalls at
        # 1.4-4 eps times the terms (measured) and used to run out of iterations. 64 eps leaves room for the
        # dozen terms of a row and the solve's own error, and is still 1e-14 of each row's terms
        terms = np.concatenate(
            [
                abs_kt @ np.abs(u) + abs_shapes.T @ np.abs(p),
                abs_kv @ np.abs(q) + np.abs(gv) + 2.0 * abs_trow.T @ np.abs(p),
                np.abs(p) + np.abs(f),
            ]
        )
        if np.all(np.abs(residual) <= 1e-10 * np.max(np.abs(gv)) + _ROUNDOFF * terms):
            return u, q, p
        jac = scipy.sparse.bmat(
            [
                [k_t, None, -shapes.T],
                [None, scipy.sparse.csr_matrix(kv), scipy.sparse.csr_matrix(2.0 * trow.T)],
                [
                    scipy.sparse.diags(kd) @ shapes,
                    scipy.sparse.csr_matrix(-kd[:, None] * trow),
                    scipy.sparse.identity(nw),
                ],
            ],
            format="csc",
        )
        delta = scipy.sparse.linalg.spsolve(jac, -residual)
        u += delta[: tr.n]
        q += delta[tr.n : tr.n + nv]
        p += delta[tr.n + nv :]
    worst = np.max(np.abs(residual) / (1e-10 * np.max(np.abs(gv)) + _ROUNDOFF * terms))
    raise RuntimeError(
        f"simulate: the static equilibrium of the vehicle on the track did not converge in 100 Newton "
        f"iterations (the largest residual is {worst:.3g} times its tolerance); start='unloaded' runs "
        "from rest without it"
    )


#: the static residual's tolerance, relative to the terms it sums (:func:`static_state`)
_ROUNDOFF = 64.0 * np.finfo(float).eps


class ContactLaw:
    """The contact law of one wheel: ``law(d) -> (force, slope)``; ``law.approach(force) -> d``."""

    def __init__(self, mode, k_hz, n0, d0):
        self.mode, self.k_hz, self.n0, self.d0 = mode, k_hz, n0, d0

    def __call__(self, d):
        return _k.contact_law(float(d), self.mode, self.k_hz, self.n0, self.d0)

    def approach(self, force):
        if self.mode == 0:
            return (force / self.k_hz) ** (2.0 / 3.0)
        return self.d0 + (force - self.n0) / (1.5 * self.n0 / self.d0)
