"""The track's structure: its dynamic stiffness per unit length in (beta, omega) and what follows from it alone
([TGV] section 2.2, Figure 7; [Kouroussis2014] eq. 14).

The track is a set of beams along x coupled by vertical springs ([TGV]
Figure 7): the rail (bending stiffness, mass), the rail pads, the sleepers
(mass only) or a slab (mass and bending stiffness), the ballast (stiffness
with a consistent mass, ``m_B/3`` at each end and ``m_B/6`` coupling) and
optionally an embankment (the same form), :func:`dynamic_stiffness`. It meets
the ground on a strip of width ``2b`` (:func:`strip_load` says how it loads
it; the coupling is :mod:`tgvkit.track.receptances`).

The program's other two tracks ([TGV] ``irail = 2`` and ``10``) have the
same form in other coordinates (:func:`_equivalent`): the lateral track
(:class:`tgvkit.LateralTrack`, rail lateral bending, pads, sleepers and
ballast in shear) loads the ground with a uniform ``py`` over the strip and
matches the lateral displacement on the centre line; the torsional track
(:class:`tgvkit.TorsionalTrack`, rails in opposition, sleepers rocking about
the track axis) loads it with the rocking pressure ``pz = p y / b``
(``imotion = 5``) and matches the work-equivalent rotation
(:func:`tgvkit.ground.strip_compliance`).

From the stiffness alone: the embankment's stiffness, the wavenumber beyond
which the rail hardly feels the ground (:func:`decoupled_wavenumber`), the
Winkler critical speed ([Kouroussis2014] eq. 14) and the largest loss factor
of the supports (:func:`support_loss_factor`). Also the argument checks and
the warning filter the track's functions share (:func:`_check`,
:func:`_speeds`, :class:`_warnings_once`).
"""

from __future__ import annotations

import functools
import math
import warnings

import numpy as np

from .. import _validate
from ..damping import modulus_factor
from ..params import BallastedTrack, EmbankmentTrack, Ground, LateralTrack, SlabTrack, TorsionalTrack

__all__ = [
    "dynamic_stiffness",
    "strip_load",
    "decoupled_wavenumber",
    "embankment_stiffness",
    "winkler_critical_speed",
    "support_loss_factor",
]


TRACKS = (BallastedTrack, SlabTrack, EmbankmentTrack, LateralTrack, TorsionalTrack)


def _check(track, ground):
    if not isinstance(track, TRACKS):
        raise TypeError(
            "track must be a BallastedTrack, SlabTrack, EmbankmentTrack, LateralTrack or TorsionalTrack; "
            f"got {type(track).__name__}"
        )
    if ground is not None and not isinstance(ground, Ground):
        raise TypeError(f"ground must be a Ground or None (rigid foundation); got {type(ground).__name__}")


@functools.lru_cache(maxsize=64)
def _equivalent(track):
    """The track in its generalised coordinates as a chain of the :class:`BallastedTrack` form.

    A lateral track is one already (lateral stiffnesses, translational
    masses). A torsional track in rotations (rail theta_r, sleeper theta_s,
    interface theta_g) per unit moment: rails and pads at ``+-e`` give ``e^2``
    times their values (both rails together), the ballast's vertical stiffness
    and mass over ``|y| <= b`` resist rocking with ``k_B b^2 / 3`` and
    ``m_B b^2 / 3``. Other tracks are returned unchanged.
    """
    if isinstance(track, LateralTrack):
        t = track
        return BallastedTrack(
            t.rail_mass,
            t.rail_lateral_bending_stiffness,
            t.rail_loss_factor,
            t.pad_lateral_stiffness,
            t.pad_loss_factor,
            t.sleeper_mass,
            t.ballast_mass,
            t.ballast_lateral_stiffness,
            t.ballast_loss_factor,
            t.half_width,
            damping=t.damping,
            reference_frequency=t.reference_frequency,
            pad_damping=t.pad_damping,
            ballast_damping=t.ballast_damping,
        )
    if isinstance(track, TorsionalTrack):
        t = track
        e2, r2 = t.rail_half_gauge**2, t.half_width**2 / 3
        return BallastedTrack(
            e2 * t.rail_mass,
            e2 * t.rail_bending_stiffness,
            t.rail_loss_factor,
            e2 * t.pad_stiffness,
            t.pad_loss_factor,
            t.sleeper_rotational_inertia,
            r2 * t.ballast_mass,
            r2 * t.ballast_stiffness,
            t.ballast_loss_factor,
            t.half_width,
            damping=t.damping,
            reference_frequency=t.reference_frequency,
            pad_damping=e2 * t.pad_damping,
            ballast_damping=r2 * t.ballast_damping,
        )
    return track


def strip_load(track) -> str:
    """How the track loads the ground: uniform pz, uniform py, or the rocking pressure."""
    return {LateralTrack: "lateral", TorsionalTrack: "rocking"}.get(type(track), "vertical")


def _factor(track, eta, omega):
    return modulus_factor(eta, omega, model=track.damping, reference_frequency=track.reference_frequency)


def embankment_stiffness(track: EmbankmentTrack) -> float:
    """Vertical stiffness per unit length of a trapezoid embankment [N m-2].

    A column of width ``2 b1`` at the top and ``2 b`` at the bottom over the
    height h, compressed uniformly: ``1/k = int_0^h dz / (E w(z))``,

    .. math::

        k_E = \\frac{2 E_E (b - b_1)}{h \\ln(b / b_1)}

    (``2 E b / h`` for a rectangle), the plane counterpart of the tapered
    ballast column of [Kouroussis2014] eq. (6).
    """
    b, b1, h, e = (
        track.half_width,
        track.embankment_top_half_width,
        track.embankment_height,
        track.embankment_youngs_modulus,
    )
    if abs(b - b1) < 1e-12 * b:
        return 2 * e * b / h
    return 2 * e * (b - b1) / (h * math.log(b / b1))


def dynamic_stiffness(track, beta, omega) -> tuple:
    """Dynamic stiffness matrices of the track per unit length, one per (beta, omega) pair.

    Returns ``(K, names)``: ``K`` of shape (n, n, len(beta)) [N m-2] for the
    degrees of freedom ``names`` (rail first, the track-ground interface
    last), without the ground's contribution.
    """
    beta = np.asarray(beta, dtype=float)
    w = np.asarray(omega, dtype=float) * np.ones_like(beta)
    w2 = w * w
    t = _equivalent(track)
    rail = t.rail_bending_stiffness * _factor(t, t.rail_loss_factor, w) * beta**4 - t.rail_mass * w2
    pad = t.pad_stiffness * _factor(t, t.pad_loss_factor, w) + 1j * w * t.pad_damping
    if isinstance(t, SlabTrack):
        names = ("rail", "interface")
        k = np.zeros((2, 2, beta.size), dtype=complex)
        slab = t.slab_bending_stiffness * _factor(t, t.slab_loss_factor, w) * beta**4 - t.slab_mass * w2
        k[0, 0] = rail + pad
        k[0, 1] = k[1, 0] = -pad
        k[1, 1] = pad + slab
        return k, names
    ballast = t.ballast_stiffness * _factor(t, t.ballast_loss_factor, w) + 1j * w * t.ballast_damping
    mb = t.ballast_mass
    if isinstance(t, EmbankmentTrack):
        names = ("rail", "sleeper", "ballast", "interface")
        k = np.zeros((4, 4, beta.size), dtype=complex)
        emb = embankment_stiffness(t) * _factor(t, t.embankment_loss_factor, w)
        me = t.embankment_density * t.embankment_height * (t.embankment_top_half_width + t.half_width)
        k[2, 2] = ballast - mb * w2 / 3 + emb - me * w2 / 3
        k[2, 3] = k[3, 2] = -emb - me * w2 / 6
        k[3, 3] = emb - me * w2 / 3
    else:
        names = ("rail", "sleeper", "interface")
        k = np.zeros((3, 3, beta.size), dtype=complex)
        k[2, 2] = ballast - mb * w2 / 3
    k[0, 0] = rail + pad
    k[0, 1] = k[1, 0] = -pad
    k[1, 1] = pad - t.sleeper_mass * w2 + ballast - mb * w2 / 3
    k[1, 2] = k[2, 1] = -ballast - mb * w2 / 6
    return k, names


def decoupled_wavenumber(track) -> float:
    """Beyond this |beta| the rail's bending stiffness exceeds 100 times the pads' and the rail hardly feels
    the ground: the dynamic part of the strip integral changes the rail receptance by < 1e-4 there."""
    t = _equivalent(track)
    return (100 * t.pad_stiffness / t.rail_bending_stiffness) ** 0.25


def _winkler_parameters(track):
    """Effective Winkler stiffness (pads and ballast in series, static) and the moving mass per length."""
    track = _equivalent(track)
    if isinstance(track, SlabTrack):
        return track.pad_stiffness, track.rail_mass
    kp, kb = track.pad_stiffness, track.ballast_stiffness
    return kp * kb / (kp + kb), track.rail_mass


def winkler_critical_speed(stiffness: float, bending_stiffness: float, mass: float) -> float:
    """Minimum phase velocity of bending waves on a beam on a Winkler foundation [m s-1] ([Kouroussis2014] eq. 14).

    .. math:: v_{min} = \\left(\\frac{4 k EI}{m^2}\\right)^{1/4}
    """
    k = _validate.positive("winkler_critical_speed", "stiffness", stiffness)
    ei = _validate.positive("winkler_critical_speed", "bending_stiffness", bending_stiffness)
    m = _validate.positive("winkler_critical_speed", "mass", mass)
    return (4 * k * ei / m**2) ** 0.25


def support_loss_factor(track, omega) -> float:
    """The largest loss factor ``Im k / Re k`` of the rail, the pads and the ballast at angular frequency omega.

    Hysteretic elements give their loss factor at any omega; viscous ones
    (``damping="viscous"``, or a dashpot ``pad_damping`` / ``ballast_damping``)
    give their value at this omega, not at their reference frequency.
    """
    t = _equivalent(track)
    w = max(abs(_validate.number("support_loss_factor", "omega", omega)), 1e-9)
    elements = [(t.rail_loss_factor, 0.0, 1.0), (t.pad_loss_factor, t.pad_damping, t.pad_stiffness)]
    if hasattr(t, "ballast_loss_factor"):
        elements.append((t.ballast_loss_factor, t.ballast_damping, t.ballast_stiffness))
    worst = 0.0
    for eta, dashpot, stiffness in elements:
        k = stiffness * _factor(t, eta, w) + 1j * w * dashpot
        worst = max(worst, float(k.imag / k.real))
    return worst


def _speeds(owner, speed):
    """Speeds [m s-1] as a 1-D array of finite numbers >= 0 (a string or NaN is refused)."""
    speeds = _validate.array(f"{owner}.speed", speed)
    if np.any(speeds < 0):
        raise ValueError(f"{owner}.speed must be finite and >= 0 [m/s]; got {speed!r}")
    return speeds


class _warnings_once(warnings.catch_warnings):
    """Collect the warnings of a block and issue each distinct one once when it ends."""

    def __init__(self):
        super().__init__(record=True)

    def __enter__(self):
        self._log = super().__enter__()
        warnings.simplefilter("always")
        return self._log

    def __exit__(self, *exc):
        super().__exit__(*exc)
        seen = set()
        for w in self._log:
            key = (w.category, str(w.message))
            if key not in seen:
                seen.add(key)
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        return False
