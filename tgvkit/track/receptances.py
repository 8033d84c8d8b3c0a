"""The rail and interface receptances in the wavenumber domain: the track's dynamic stiffness solved for a
unit rail load at paired rows (beta, omega), on a rigid foundation or coupled to the ground ([TGV] ``icouple``).

The track meets the ground on a strip of width ``2b`` with the displacement
matched on the centre line ([TGV] ``icouple = 1``, ``chbar``): the ground
enters as ``1 / H(beta, omega)`` at the interface,
:func:`tgvkit.ground.strip_compliance` (summed by
:func:`tgvkit.coupling.strip_integral`). ``ground=None`` is a rigid
foundation (``icouple = 0``). Beyond the decoupled wavenumber a row keeps the
closed-form static part of the strip compliance wherever the ground's
dynamics do not matter for the outputs asked for (:func:`summed_rows`).
"""

from __future__ import annotations

import collections
import hashlib

import numpy as np

from .. import constants as C
from .. import coupling
from .._kernels.track import unit_load_solve
from .stiffness import decoupled_wavenumber, dynamic_stiffness, strip_load
from .wavenumbers import ground_grid

__all__ = ["wavenumber_receptance", "summed_rows"]


#: the outputs of :func:`wavenumber_receptance` on a ground
OUTPUTS = ("rail", "interface", "ground_force")


def wavenumber_receptance(
    track, ground, beta, omega, *, half_width=None, table=None, refinement=1.0, weights=None, outputs=OUTPUTS
) -> dict:
    """Fourier-transformed rail and interface displacement per unit rail load [m2 N-1].

    ``{"rail": array, "interface": array}`` for paired ``beta``, ``omega``: the
    solution of the track's dynamic stiffness (plus ``1 / H(beta, omega)`` at the
    interface when a ground is given) for a unit force on the rail, and on a
    ground ``"ground_force"``, the force per unit length ``w_interface / H`` the
    track puts on the ground [m-1 per unit rail load]. With a
    :class:`tgvkit.ground.GroundTable` the ground's flexibility is
    interpolated from it instead of evaluated.

    The strip compliance is summed in full (:func:`tgvkit.coupling.strip_integral`) at every
    ``|beta| <= decoupled_wavenumber(track)`` and beyond wherever the ground's dynamics still matter
    for ``outputs``: a row keeps only the closed-form static part where the estimate of what that
    changes (:func:`tgvkit.coupling.static_error`, propagated through the track's solve) is below
    :data:`tgvkit.constants.STATIC_ROW_TOLERANCE` of each of its outputs, or, with ``weights`` (the rows
    are the nodes of an integral over beta with these weights), below
    :data:`tgvkit.constants.STATIC_INTEGRAL_TOLERANCE` of the integral of each output's magnitude, all such
    rows together. Beyond the decoupled wavenumber the rail hardly feels the ground, but the interface and
    the force on the ground do wherever a surface wave's wavenumber lies there (above about 60 Hz on a
    ground with a shear wave speed of 150 m/s) or the top layer is thin. A given ``table`` that does not
    cover the rows summed beyond the decoupled wavenumber leaves them to direct evaluation.
    """
    beta = np.asarray(beta, dtype=float)
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    k, names = dynamic_stiffness(track, beta, omega)
    n = len(names)
    if ground is None:
        # rigid foundation: the interface does not move
        sol = unit_load_solve(k, 0.0, n - 1)
        return {"rail": sol[:, 0], "interface": np.zeros(beta.size, dtype=complex)}
    b = track.half_width if half_width is None else half_width
    summed = summed_rows(track, ground, beta, omega, half_width=b, weights=weights, outputs=outputs, stiffness=k)
    return _receptance(track, ground, beta, omega, table, summed, half_width=b, refinement=refinement, stiffness=k)


def _receptance(track, ground, beta, omega, table, summed, *, half_width=None, refinement=1.0, stiffness=None):
    """:func:`wavenumber_receptance` on a ground with the rows ``summed`` (:func:`summed_rows`) given."""
    if ground is None:
        return wavenumber_receptance(track, None, beta, omega)
    k = dynamic_stiffness(track, beta, omega)[0] if stiffness is None else stiffness
    n = k.shape[0]
    sol, h = _coupled(track, ground, k, beta, omega, half_width, table, refinement, summed=summed)
    # the force per unit length the track puts on the ground (per unit rail load)
    force = np.where(np.isfinite(h), sol[:, n - 1] / np.where(h == 0, 1.0, h), 0.0)
    return {"rail": sol[:, 0], "interface": sol[:, n - 1], "ground_force": force}


def solve_with_ground(k, h):
    """The track's stiffness ``k`` (n, n, rows) with ``1 / h`` at the interface, for a unit rail load."""
    n = k.shape[0]
    with np.errstate(divide="ignore"):
        sol = unit_load_solve(k, np.where(np.isfinite(h), 1.0 / h, 0.0), n)
    force = np.where(np.isfinite(h), sol[:, n - 1] / np.where(h == 0, 1.0, h), 0.0)
    return {"rail": sol[:, 0], "interface": sol[:, n - 1], "ground_force": force}


def summed_rows(
    track, ground, beta, omega, *, half_width=None, weights=None, outputs=OUTPUTS, stiffness=None
) -> np.ndarray:
    """The rows whose strip compliance :func:`wavenumber_receptance` sums in full (the others keep its
    closed-form static part): a boolean array.

    Every row with ``|beta| <= decoupled_wavenumber(track)`` and every row beyond where the static part
    would change one of ``outputs`` (of ``"rail"``, ``"interface"``, ``"ground_force"``) by more than the
    tolerance: the change is that of the solution when the static compliance is scaled by
    ``1 + static_error`` (:func:`tgvkit.coupling.static_error`), measured per row against
    :data:`tgvkit.constants.STATIC_ROW_TOLERANCE` of the row's own value (rows whose value is below
    :data:`tgvkit.constants.NEGLIGIBLE_FORCE` of the largest are not counted), or with ``weights``, for
    all the static rows together, against :data:`tgvkit.constants.STATIC_INTEGRAL_TOLERANCE` of the
    weighted sum of the output's magnitude. The rocking load has no closed-form static part: all rows.
    """
    return _selections(
        track, ground, beta, omega, [tuple(outputs)], half_width=half_width, weights=weights, stiffness=stiffness
    )[0]


def _selections(track, ground, beta, omega, output_sets, *, half_width=None, weights=None, stiffness=None):
    """:func:`summed_rows` for each set of outputs in ``output_sets``, from one pair of solves."""
    beta = np.asarray(beta, dtype=float)
    omega = np.asarray(omega, dtype=float) * np.ones_like(beta)
    load = strip_load(track)
    core = np.abs(beta) <= decoupled_wavenumber(track)
    for outputs in output_sets:
        unknown = [name for name in outputs if name not in OUTPUTS]
        if unknown:
            raise ValueError(f"outputs must be among {OUTPUTS}; got {unknown!r}")
    if load == "rocking":
        return [np.ones(beta.size, dtype=bool) for _ in output_sets]
    candidates = np.flatnonzero(~core)
    if not candidates.size or not any(output_sets):
        return [core.copy() for _ in output_sets]
    b = track.half_width if half_width is None else float(half_width)
    k = dynamic_stiffness(track, beta, omega)[0] if stiffness is None else stiffness
    rows = np.arange(beta.size) if weights is not None else candidates
    static = coupling.strip_integral(
        ground, beta[rows], omega[rows], b, load=load, static_only=np.ones(rows.size, dtype=bool)
    )
    base = solve_with_ground(k[..., rows], static)
    at = np.searchsorted(rows, candidates)
    error = coupling.static_error(ground, beta[candidates], omega[candidates], b, load=load)
    scaled = solve_with_ground(k[..., candidates], static[at] * (1.0 + error))
    w = None if weights is None else np.abs(np.asarray(weights, dtype=float) * np.ones_like(beta))
    out = []
    for outputs in output_sets:
        need = np.zeros(candidates.size, dtype=bool)
        if not outputs:
            pass
        elif w is None:
            for name in outputs:
                value = np.abs(base[name][at])
                change = np.abs(scaled[name] - base[name][at])
                counted = value >= C.NEGLIGIBLE_FORCE * np.abs(base[name]).max()
                need |= counted & (change > C.STATIC_ROW_TOLERANCE * value)
        else:
            shares = []
            for name in outputs:
                norm = float(np.sum(np.abs(base[name]) * w))
                change = np.abs(scaled[name] - base[name][at]) * w[candidates]
                shares.append(change / norm if norm > 0 else np.zeros_like(change))
            shares = np.array(shares)  # (outputs, candidates)
            order = np.argsort(-shares.max(axis=0))
            # the static rows are the tail of this order: the shortest tail whose every output's share is small
            tails = np.cumsum(shares[:, order[::-1]], axis=1)[:, ::-1]  # tails[:, i]: rows order[i:] static
            ok = np.all(tails <= C.STATIC_INTEGRAL_TOLERANCE, axis=0)
            first = int(np.argmax(ok)) if ok.any() else order.size
            need[order[:first]] = True
        summed = core.copy()
        summed[candidates[need]] = True
        out.append(summed)
    return out


#: the output sets of :func:`_grid_selection`, solved together and kept
GRID_SETS = (("rail",), ("rail", "interface"), OUTPUTS)
#: grids whose selections :func:`_grid_selection` keeps (each a few bits a row)
GRID_SELECTIONS_KEPT = 256
_kept_selections: collections.OrderedDict = collections.OrderedDict()


def _grid_selection(track, ground, beta, omega, weights, outputs):
    """:func:`summed_rows` of an integral over beta (quadrature ``weights``) for ``outputs``, one of
    :data:`GRID_SETS`: the three sets from one pair of solves (:func:`_selections`), kept for the grid.

    A train's wheel-rail forces visit each grid twice: for the table's coverage
    (:func:`tgvkit.track.table_coverage`, every output) and for the rows (the rail). The key is the
    grid's content (a digest of beta, omega and the weights), the track, the ground and the constants'
    values, so that a changed constant or grid is never served an old selection."""
    beta = np.ascontiguousarray(beta, dtype=float)
    omega = np.ascontiguousarray(np.asarray(omega, dtype=float) * np.ones_like(beta))
    w = np.ascontiguousarray(np.asarray(weights, dtype=float) * np.ones_like(beta))
    digest = hashlib.blake2b(beta.tobytes() + omega.tobytes() + w.tobytes(), digest_size=20).digest()
    constants = tuple(v for v in vars(C).values() if isinstance(v, (int, float)))
    key = (track, ground, digest, constants)
    got = _kept_selections.get(key)
    if got is None:
        got = _selections(track, ground, beta, omega, list(GRID_SETS), weights=w)
        for chosen in got:
            chosen.flags.writeable = False
        _kept_selections[key] = got
        while len(_kept_selections) > GRID_SELECTIONS_KEPT:
            _kept_selections.popitem(last=False)
    else:
        _kept_selections.move_to_end(key)
    return got[GRID_SETS.index(tuple(outputs))]


def _grid_rows(track, ground, beta, omega, weights, interface=True):
    """The rows of an integral over beta (quadrature ``weights``) that :func:`moving_load` and
    :func:`moving_loads` sum in full: ``(for the rail, for the interface)``. The rail's are chosen for the
    rail alone, so that the rail does not depend on whether the interface is wanted; the interface's add
    those it needs (:func:`summed_rows`, by :func:`_grid_selection`)."""
    if ground is None:
        return None, None
    rail = _grid_selection(track, ground, beta, omega, weights, ("rail",))
    if not interface:
        return rail, rail
    return rail, rail | _grid_selection(track, ground, beta, omega, weights, ("rail", "interface"))


def evaluation_rows(track, ground, speed, load_frequency, beta, weights, x_extent, output_sets):
    """The rows at which a track integral on the grid ``(beta, weights)`` of a load moving at ``speed`` with
    ``load_frequency`` for ``x_extent`` evaluates the strip compliance, and which of them it sums in full for
    each set of outputs in ``output_sets``: ``(rows, row_weights, summed, plan)``.

    Its own rows (``plan`` None), or those of the ground's grid (:func:`tgvkit.track.wavenumbers.ground_grid`,
    ``plan = (nodes, weights, direct)``): the nodes, each summed as :func:`_grid_selection` chooses for the
    ground grid's own integral, then the rows of ``beta`` evaluated directly, summed inside the decoupled
    wavenumber and elsewhere as their nearest node."""
    plan = ground_grid(track, ground, speed, load_frequency, beta, x_extent)

    def chosen(b, w, outputs):
        omega = 2 * np.pi * load_frequency - b * speed
        if tuple(outputs) in GRID_SETS:
            return _grid_selection(track, ground, b, omega, w, outputs)
        return summed_rows(track, ground, b, omega, weights=w, outputs=outputs)

    if plan is None:
        return beta, weights, [chosen(beta, weights, o) for o in output_sets], None
    nodes, node_weights, direct = plan
    at = beta[direct]
    nearest = np.clip(np.searchsorted(nodes, at), 1, nodes.size - 1)
    nearest = np.where(np.abs(nodes[nearest - 1] - at) < np.abs(nodes[nearest] - at), nearest - 1, nearest)
    core = np.abs(at) <= decoupled_wavenumber(track)
    summed = []
    for outputs in output_sets:
        on_nodes = chosen(nodes, node_weights, outputs)
        summed.append(np.concatenate([on_nodes, core | on_nodes[nearest]]))
    return np.concatenate([nodes, at]), np.concatenate([node_weights, weights[direct]]), summed, plan


def _grid_receptance(track, ground, beta, omega, table, rail_rows, interface_rows):
    """Rail and interface at the rows of an integral: each from its own summed rows (:func:`_grid_rows`);
    the rows only the interface needs are solved again for it."""
    if ground is None:
        return wavenumber_receptance(track, None, beta, omega)
    got = dict(_receptance(track, ground, beta, omega, table, rail_rows))
    extra = np.flatnonzero(interface_rows & ~rail_rows)
    if extra.size:
        more = _receptance(track, ground, beta[extra], omega[extra], table, np.ones(extra.size, dtype=bool))
        got["interface"] = got["interface"].copy()
        got["interface"][extra] = more["interface"]
    return got


def _coupled(track, ground, k, beta, omega, half_width=None, table=None, refinement=1.0, summed=None):
    """Solve the track stiffness ``k`` plus the ground at the interface for a unit rail load: (solution, H).

    ``summed``: the rows whose strip compliance is summed in full (default: ``|beta|`` up to the
    decoupled wavenumber); a given ``table`` must cover those up to the decoupled wavenumber, and the
    others it does not cover are evaluated directly."""
    n = k.shape[0]
    h = strip_rows(track, ground, beta, omega, table, summed, half_width=half_width, refinement=refinement)
    with np.errstate(divide="ignore"):
        return unit_load_solve(k, np.where(np.isfinite(h), 1.0 / h, 0.0), n), h


def strip_rows(track, ground, beta, omega, table=None, summed=None, *, half_width=None, refinement=1.0):
    """The strip compliance of the track on the ground at the rows (beta, omega) (the ``H`` of
    :func:`_coupled`): summed in full at the rows ``summed`` (default: ``|beta|`` up to the decoupled
    wavenumber), the closed-form static part elsewhere; a given ``table`` must cover the summed rows up to
    the decoupled wavenumber, and those beyond it that it does not cover are evaluated directly."""
    b = track.half_width if half_width is None else half_width
    load = strip_load(track)
    core = np.abs(beta) <= decoupled_wavenumber(track)
    if summed is None:
        summed = core
    extra = summed & ~core
    if table is None or not extra.any() or load == "rocking":
        h = coupling.strip_integral(
            ground, beta, omega, b, load=load, static_only=~summed, table=table, refinement=refinement
        )
    else:
        h = coupling.strip_integral(
            ground, beta, omega, b, load=load, static_only=~(summed & core), table=table, refinement=refinement
        )
        rows = np.flatnonzero(extra)
        try:
            part = coupling.strip_integral(
                ground, beta[rows], omega[rows], b, load=load, table=table, refinement=refinement
            )
        except ValueError as err:
            if "covers" not in str(err) and "phase velocit" not in str(err):
                raise
            part = coupling.strip_integral(ground, beta[rows], omega[rows], b, load=load, refinement=refinement)
        h[rows] = part
    return h
