"""The track's own waves: the poles of its receptance on a rigid foundation under a moving harmonic load and
the free bending waves of the undamped track, on a rigid foundation or free (Mezher et al. 2016).

The poles (:func:`track_poles`, the roots of ``det K(beta, Omega - beta c)``
with every element's damping) are the narrow peaks the wavenumber grids
resolve (:mod:`tgvkit.track.wavenumbers`); the real wavenumbers of the
undamped track (:func:`free_wavenumbers`) give its dispersion curves, the
crossing of Mezher's critical speed (:mod:`tgvkit.track.critical`) and the
critical speed at which a constant load on an undamped track on a rigid
foundation meets them on the real axis (:func:`_warn_real_poles`).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from .. import _validate
from ..ground import GridWarning
from ..params import EmbankmentTrack, SlabTrack
from .stiffness import _equivalent, _winkler_parameters, dynamic_stiffness, embankment_stiffness, support_loss_factor

__all__ = ["track_poles", "free_wavenumbers"]


def track_poles(track, speed=0.0, load_frequency=0.0) -> np.ndarray:
    """Poles [rad m-1] of the track's receptance on a rigid foundation under a moving harmonic load.

    The roots in beta of ``det K(beta, Omega - beta c)`` (:func:`dynamic_stiffness` with the interface
    fixed), a polynomial of degree up to 8 (4 from the rail's bending, 2 from each mass), with every
    element's damping; for hysteretic damping, ``sign(omega)`` is fixed on each side of
    ``beta = Omega / c`` and each side's roots are kept where they lie on that side (with a margin of
    their distance from the real axis). Complex, sorted by real part. A :class:`tgvkit.SlabTrack`'s slab
    does not move on a rigid foundation: the rail on its pads.
    """
    t = _equivalent(track)
    c = _validate.positive("track_poles", "speed", speed, allow_zero=True)
    big_omega = 2 * np.pi * _validate.single("track_poles", "load_frequency", load_frequency)
    scale = (_winkler_parameters(t)[0] / t.rail_bending_stiffness) ** 0.25
    out = []
    if t.damping != "hysteretic":
        signs = (1.0,)
    else:
        signs = (1.0, -1.0) if (c > 0 or big_omega == 0) else (np.sign(big_omega),)
    for sign in signs:
        det = _rigid_determinant(t, big_omega, c, sign, scale)
        if not np.any(det):
            continue
        nz = np.flatnonzero(np.abs(det) > 1e-14 * np.abs(det).max())
        det = det[: nz[-1] + 1]
        if det.size < 2:
            continue
        roots = np.polynomial.polynomial.polyroots(det) * scale
        if t.damping == "hysteretic" and c > 0:
            # the side where sign(Omega - beta c) = sign
            jump = big_omega / c
            margin = 3 * np.abs(roots.imag)
            roots = roots[(roots.real < jump + margin) if sign > 0 else (roots.real > jump - margin)]
        elif t.damping == "hysteretic" and c == 0 and big_omega == 0:
            roots = roots[:0]
        out.append(roots)
    roots = np.concatenate(out) if out else np.zeros(0, dtype=complex)
    roots = roots[np.isfinite(roots)]
    return roots[np.argsort(roots.real)]


def _rigid_determinant(t, big_omega, c, sign, scale):
    """Coefficients (ascending powers of z = beta / scale) of det K(beta, Omega - beta c) on a rigid
    foundation, ``sign`` the sign of omega for hysteretic damping."""
    P = np.polynomial.polynomial
    w = np.array([big_omega, -c * scale], dtype=complex)  # omega as a polynomial in z
    w2 = P.polymul(w, w)

    def factor(eta):
        if t.damping == "hysteretic":
            return np.array([1.0 + 1j * eta * sign])
        w_ref = 2 * np.pi * t.reference_frequency
        return np.array([1.0, 0.0]) + 1j * eta * w / w_ref

    def add(*polys):
        out = np.zeros(max(len(p) for p in polys), dtype=complex)
        for p in polys:
            out[: len(p)] += p
        return out

    z4 = np.array([0, 0, 0, 0, scale**4], dtype=complex)
    rail = add(P.polymul(t.rail_bending_stiffness * factor(t.rail_loss_factor), z4), -t.rail_mass * w2)
    pad = add(t.pad_stiffness * factor(t.pad_loss_factor), 1j * t.pad_damping * w)
    if isinstance(t, SlabTrack):
        return add(rail, pad)
    ballast = add(t.ballast_stiffness * factor(t.ballast_loss_factor), 1j * t.ballast_damping * w)
    k00 = add(rail, pad)
    k01 = -pad
    k11 = add(pad, -t.sleeper_mass * w2, ballast, -t.ballast_mass / 3 * w2)
    if not isinstance(t, EmbankmentTrack):
        return add(P.polymul(k00, k11), -P.polymul(k01, k01))
    emb = embankment_stiffness(t) * factor(t.embankment_loss_factor)
    me = t.embankment_density * t.embankment_height * (t.embankment_top_half_width + t.half_width)
    k12 = add(-ballast, -t.ballast_mass / 6 * w2)
    k22 = add(ballast, -t.ballast_mass / 3 * w2, emb, -me / 3 * w2)
    # det [[k00, k01, 0], [k01, k11, k12], [0, k12, k22]]
    return add(P.polymul(k00, add(P.polymul(k11, k22), -P.polymul(k12, k12))), -P.polymul(P.polymul(k01, k01), k22))


def _undamped(track):
    changes = {
        name: 0.0
        for name in (
            "rail_loss_factor",
            "pad_loss_factor",
            "ballast_loss_factor",
            "slab_loss_factor",
            "embankment_loss_factor",
            "pad_damping",
            "ballast_damping",
        )
        if hasattr(track, name)
    }
    return dataclasses.replace(track, **changes)


FOUNDATIONS = ("free", "rigid")


def free_wavenumbers(track, frequency, *, foundation="rigid") -> np.ndarray:
    """Real wavenumbers beta > 0 [rad m-1] of the free bending waves of the undamped track.

    ``foundation="rigid"``: the track on a rigid foundation (the interface
    fixed); ``"free"``: the free track, nothing under the ballast (the
    interface free), whose first branch is the whole track bending as one
    beam, ``EI beta^4 = m_total omega^2`` at low frequency, with a phase
    velocity that goes to zero with the frequency (Mezher et al. 2016). All
    loss factors and dashpots are left out. ``det K(beta, omega) = 0`` is a
    polynomial in ``X = beta^4`` of degree one (one beam with bending
    stiffness) or two (rail and slab); its roots are found exactly from
    three evaluations, and those with X > 0 propagate. Returns an array
    (frequency, branch), branches by ascending wavenumber, with NaN where a
    branch does not propagate.
    """
    freq = _validate.frequencies("frequency", frequency)
    if foundation not in FOUNDATIONS:
        raise ValueError(f"foundation must be one of {FOUNDATIONS}; got {foundation!r}")
    track = _equivalent(track)
    bare = _undamped(track)
    # (with the interface fixed a slab track keeps only the rail's bending: one beam)
    degree = 2 if isinstance(track, SlabTrack) and foundation == "free" else 1
    scale = track.pad_stiffness / track.rail_bending_stiffness  # a typical beta^4
    nodes = np.arange(degree + 1, dtype=float)
    w = 2 * np.pi * freq
    k, names = dynamic_stiffness(bare, np.repeat((nodes * scale) ** 0.25, freq.size), np.tile(w, degree + 1))
    n = len(names) if foundation == "free" else len(names) - 1
    dets = np.linalg.det(np.moveaxis(k[:n, :n], -1, 0)).real.reshape(degree + 1, freq.size)
    # the polynomial in X / scale through the nodes, highest power first
    coeffs = np.linalg.solve(np.vander(nodes, degree + 1), dets)
    with np.errstate(divide="ignore", invalid="ignore"):
        if degree == 1:
            roots = (-coeffs[1] / coeffs[0])[:, None]
        else:
            a, b, c = coeffs
            disc = b * b - 4 * a * c
            q = -0.5 * (b + np.copysign(np.sqrt(np.where(disc >= 0, disc, np.nan)), b))
            roots = np.stack([q / a, c / q], axis=1)
    roots = np.where(np.isfinite(roots) & (roots > 0), roots * scale, np.nan)
    out = np.sort(roots**0.25, axis=1)  # NaN last
    return out


def _free_phase_velocity(track, frequency, foundation):
    """Phase velocity [m s-1] of the first branch of :func:`free_wavenumbers` (NaN where it does not propagate)."""
    freq = np.asarray(frequency, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return 2 * np.pi * freq / free_wavenumbers(track, freq, foundation=foundation)[:, 0]


def _warn_real_poles(owner, track, ground, speeds, load_frequency):
    """Warn (GridWarning, once) when a constant load moves at or above the critical speed of an undamped track
    on a rigid foundation: the free track's bending waves then put poles on the real wavenumber axis, and the
    response is unbounded (at the critical speed) or set by the quadrature grid (above it). The critical
    speed is the smallest phase velocity ``2 pi f / beta`` of :func:`free_wavenumbers` over 0.05-5000 Hz."""
    if ground is not None or load_frequency != 0 or not np.any(np.asarray(speeds) > 0):
        return
    try:
        if support_loss_factor(track, 1.0) != 0:
            return
        f = np.geomspace(0.05, 5000.0, 600)
        beta = free_wavenumbers(track, f)
    except (TypeError, ValueError, AttributeError):  # a track without a bending-wave model of its own
        return
    with np.errstate(invalid="ignore", divide="ignore"):
        c_cr = float(np.nanmin(2 * np.pi * f[:, None] / np.where(beta > 0, beta, np.nan)))
    # (the frequency grid finds the minimum to about 1e-5: a speed within 1e-4 below it counts as at it)
    if np.isfinite(c_cr) and np.any(np.asarray(speeds) >= c_cr * (1 - 1e-4)):
        warnings.warn(
            f"{owner}: an undamped track on a rigid foundation at or above its critical speed "
            f"{c_cr:.6g} m/s: the free track's waves put poles on the real wavenumber axis, and the "
            "response there is unbounded (at that speed) or set by the quadrature grid (above it), not "
            "a physical value; give the track some damping (a loss factor or a dashpot)",
            GridWarning,
            stacklevel=3,
        )
