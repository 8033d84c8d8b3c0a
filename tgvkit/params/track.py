"""Parameters of the tracks: rail, pads, sleepers, ballast, slab and embankment, validated on creation.

All values per unit length of track (both rails together), SI units. The
classes are frozen dataclasses: build a variant with :func:`dataclasses.replace`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .. import _validate as v
from ..damping import check_model

__all__ = ["BallastedTrack", "LateralTrack", "TorsionalTrack", "SlabTrack", "EmbankmentTrack"]


def _check_fields(obj, spec):
    """Validate ``spec = {field: kind}`` on a frozen dataclass in place (and its damping model)."""
    owner = type(obj).__name__
    check_model(owner, obj.damping)
    object.__setattr__(obj, "reference_frequency", v.positive(owner, "reference_frequency", obj.reference_frequency))
    for name, kind in spec.items():
        value = getattr(obj, name)
        if kind == "positive":
            value = v.positive(owner, name, value)
        elif kind == "nonnegative":
            value = v.positive(owner, name, value, allow_zero=True)
        object.__setattr__(obj, name, value)


class _Checked:
    """Base of the track classes: a frozen dataclass whose class attribute ``_spec`` names its checks,
    applied on creation by :func:`_check_fields`."""

    def __post_init__(self):
        _check_fields(self, self._spec)


#: Checks of the rail and pad fields that every track type has.
_RAIL_SPEC = {
    "rail_mass": "positive",
    "rail_bending_stiffness": "positive",
    "rail_loss_factor": "nonnegative",
    "pad_stiffness": "positive",
    "pad_loss_factor": "nonnegative",
}

#: Dashpots [N s m-2] in parallel with the pad and ballast springs.
_DASHPOT_SPEC = {"pad_damping": "nonnegative", "ballast_damping": "nonnegative"}

_BALLAST_SPEC = {
    "ballast_mass": "nonnegative",
    "ballast_stiffness": "positive",
    "ballast_loss_factor": "nonnegative",
    "half_width": "positive",
}


@dataclass(frozen=True)
class BallastedTrack(_Checked):
    """Ballasted track: rail, pads, sleepers and ballast as beams on springs ([TGV] ``irail = 3``).

    All values per unit length of track (both rails together), [TGV] Table 6.

    Parameters
    ----------
    rail_mass : float
        Mass of the rail beam [kg m-1].
    rail_bending_stiffness : float
        Bending stiffness EI of the rail beam [N m2].
    rail_loss_factor : float
        Loss factor of the rail bending stiffness.
    pad_stiffness : float
        Rail pad stiffness per unit length [N m-2].
    pad_loss_factor : float
        Rail pad loss factor.
    sleeper_mass : float
        Sleeper mass per unit length [kg m-1] (0 for no sleepers).
    ballast_mass : float
        Ballast mass per unit length [kg m-1], distributed as a consistent mass.
    ballast_stiffness : float
        Ballast vertical stiffness per unit length [N m-2].
    ballast_loss_factor : float
        Ballast loss factor.
    half_width : float
        Half-width b of the track-ground contact strip [m].
    damping : {"hysteretic", "viscous"}
        How the loss factors enter ([TGV] ``idamper1``): ``k (1 + i eta sign(omega))``
        or ``k (1 + i eta omega / omega_ref)``, ``omega_ref = 2 pi reference_frequency``.
    reference_frequency : float
        Frequency [Hz] at which a viscous element has its loss factor.
    pad_damping : float
        Viscous damping of the rail pads per unit length [N s m-2], a dashpot
        in parallel with the pad spring: it adds ``i omega pad_damping`` to the
        pad's stiffness whatever ``damping`` is (0 for none).
    ballast_damping : float
        Viscous damping of the ballast per unit length [N s m-2], likewise.
    """

    rail_mass: float
    rail_bending_stiffness: float
    rail_loss_factor: float
    pad_stiffness: float
    pad_loss_factor: float
    sleeper_mass: float
    ballast_mass: float
    ballast_stiffness: float
    ballast_loss_factor: float
    half_width: float
    damping: str = "hysteretic"
    reference_frequency: float = 1.0
    pad_damping: float = 0.0
    ballast_damping: float = 0.0

    _spec = {**_RAIL_SPEC, "sleeper_mass": "nonnegative", **_BALLAST_SPEC, **_DASHPOT_SPEC}


@dataclass(frozen=True)
class LateralTrack(_Checked):
    """Lateral dynamics of a ballasted track ([TGV] ``irail = 2``).

    The rails bend laterally on the pads' lateral stiffness; the sleepers
    move sideways as rigid masses on the ballast's lateral (shear) stiffness,
    which has a consistent mass; the ballast loads the ground with a uniform
    lateral traction ``py`` over ``|y| <= b`` (``imotion = 2``), with the
    lateral displacement matched on the centre line. Values per unit length
    of track, both rails together.

    Parameters
    ----------
    rail_mass : float
        Mass of the rails [kg m-1].
    rail_lateral_bending_stiffness : float
        Bending stiffness of the rails about the vertical axis, EI_z [N m2].
    rail_loss_factor : float
        Loss factor of the rail bending stiffness.
    pad_lateral_stiffness : float
        Lateral stiffness of the rail pads and fastenings per unit length [N m-2].
    pad_loss_factor : float
        Its loss factor.
    sleeper_mass : float
        Sleeper mass per unit length [kg m-1] (0 for none).
    ballast_mass : float
        Ballast mass per unit length [kg m-1] (consistent mass ``m_B/3``, ``m_B/6``).
    ballast_lateral_stiffness : float
        Lateral (shear) stiffness of the ballast per unit length [N m-2].
    ballast_loss_factor : float
        Its loss factor.
    half_width : float
        Half-width b of the track-ground contact strip [m].
    damping, reference_frequency :
        As in :class:`BallastedTrack`.
    pad_damping, ballast_damping : float
        Lateral dashpots of the pads and the ballast per unit length [N s m-2], as in :class:`BallastedTrack`.
    """

    rail_mass: float
    rail_lateral_bending_stiffness: float
    rail_loss_factor: float
    pad_lateral_stiffness: float
    pad_loss_factor: float
    sleeper_mass: float
    ballast_mass: float
    ballast_lateral_stiffness: float
    ballast_loss_factor: float
    half_width: float
    damping: str = "hysteretic"
    reference_frequency: float = 1.0
    pad_damping: float = 0.0
    ballast_damping: float = 0.0

    # the checks of BallastedTrack, on the lateral stiffnesses
    _spec = {
        {
            "rail_bending_stiffness": "rail_lateral_bending_stiffness",
            "pad_stiffness": "pad_lateral_stiffness",
            "ballast_stiffness": "ballast_lateral_stiffness",
        }.get(name, name): kind
        for name, kind in BallastedTrack._spec.items()
    }


@dataclass(frozen=True)
class TorsionalTrack(_Checked):
    """Torsional dynamics of a ballasted track: sleeper rocking about the track axis ([TGV] ``irail = 10``).

    The two rails, at ``y = +-e`` (``rail_half_gauge``), move vertically in
    opposition, ``w = +-e theta_r``; the pads under them couple the rails to
    the sleepers' rotation ``theta_s``; the ballast, a layer of vertical
    stiffness over ``|y| <= b``, resists rocking with ``k_B b^2 / 3`` and has
    the consistent rotational inertia of ``m_B b^2 / 3``; it loads the ground
    with the rocking pressure ``pz = p(x) y / b`` (``imotion = 5``). The load is
    a unit moment about the track axis applied to the rails (a vertical force
    P on one rail is ``P / 2`` on each rail of the vertical track plus the
    moment ``P e``). Values per unit length of track; rail and pad values are
    for both rails together, as in :class:`BallastedTrack`.

    Parameters
    ----------
    rail_mass, rail_bending_stiffness, rail_loss_factor, pad_stiffness, pad_loss_factor :
        As in :class:`BallastedTrack` (vertical, both rails together).
    rail_half_gauge : float
        e, the lateral distance of each rail from the track centre line [m].
    sleeper_rotational_inertia : float
        Moment of inertia of the sleepers about the track axis per unit length [kg m] (0 for none).
    ballast_mass, ballast_stiffness, ballast_loss_factor :
        As in :class:`BallastedTrack` (vertical stiffness of the ballast per unit length).
    half_width : float
        Half-width b of the ballast's base and the track-ground contact strip [m].
    damping, reference_frequency :
        As in :class:`BallastedTrack`.
    pad_damping, ballast_damping : float
        Vertical dashpots of the pads (both rails together) and the ballast per unit length [N s m-2],
        as in :class:`BallastedTrack`; they resist rocking like the springs they sit beside.
    """

    rail_mass: float
    rail_bending_stiffness: float
    rail_loss_factor: float
    pad_stiffness: float
    pad_loss_factor: float
    rail_half_gauge: float
    sleeper_rotational_inertia: float
    ballast_mass: float
    ballast_stiffness: float
    ballast_loss_factor: float
    half_width: float
    damping: str = "hysteretic"
    reference_frequency: float = 1.0
    pad_damping: float = 0.0
    ballast_damping: float = 0.0

    _spec = {
        **_RAIL_SPEC,
        "rail_half_gauge": "positive",
        "sleeper_rotational_inertia": "nonnegative",
        **_BALLAST_SPEC,
        **_DASHPOT_SPEC,
    }


@dataclass(frozen=True)
class SlabTrack(_Checked):
    """Slab track: rail and pads on a slab beam with bending stiffness ([TGV] ``irail = 5``).

    Parameters
    ----------
    rail_mass, rail_bending_stiffness, rail_loss_factor, pad_stiffness, pad_loss_factor :
        As in :class:`BallastedTrack`.
    slab_mass : float
        Slab mass per unit length [kg m-1].
    slab_bending_stiffness : float
        Bending stiffness of the slab beam [N m2].
    slab_loss_factor : float
        Loss factor of the slab bending stiffness.
    half_width : float
        Half-width b of the slab-ground contact strip [m].
    damping, reference_frequency :
        As in :class:`BallastedTrack`.
    pad_damping : float
        Viscous damping of the rail pads per unit length [N s m-2], as in :class:`BallastedTrack`.
    """

    rail_mass: float
    rail_bending_stiffness: float
    rail_loss_factor: float
    pad_stiffness: float
    pad_loss_factor: float
    slab_mass: float
    slab_bending_stiffness: float
    slab_loss_factor: float
    half_width: float
    damping: str = "hysteretic"
    reference_frequency: float = 1.0
    pad_damping: float = 0.0

    _spec = {
        **_RAIL_SPEC,
        "slab_mass": "positive",
        "slab_bending_stiffness": "positive",
        "slab_loss_factor": "nonnegative",
        "half_width": "positive",
        "pad_damping": "nonnegative",
    }


@dataclass(frozen=True)
class EmbankmentTrack(BallastedTrack):
    """Ballasted track on an embankment of trapezoid section ([TGV] ``irail = 4``, Figure 7).

    The embankment is modelled like the ballast: a distributed vertical
    stiffness with consistent mass, no bending stiffness. ``half_width`` is
    the half-width b of the embankment's lower side, where it meets the
    ground; ``embankment_top_half_width`` is b1, the half-width of its upper side.

    Parameters
    ----------
    embankment_top_half_width : float
        b1 [m], with 0 < b1 <= b.
    embankment_height : float
        h [m].
    embankment_youngs_modulus : float
        E_E [Pa].
    embankment_density : float
        rho_E [kg m-3].
    embankment_loss_factor : float
        eta_E.
    """

    embankment_top_half_width: float = 0.0
    embankment_height: float = 0.0
    embankment_youngs_modulus: float = 0.0
    embankment_density: float = 0.0
    embankment_loss_factor: float = 0.0

    _spec = {
        **BallastedTrack._spec,
        "embankment_top_half_width": "positive",
        "embankment_height": "positive",
        "embankment_youngs_modulus": "positive",
        "embankment_density": "positive",
        "embankment_loss_factor": "nonnegative",
    }

    def __post_init__(self):
        super().__post_init__()
        if self.embankment_top_half_width > self.half_width:
            raise ValueError(
                "EmbankmentTrack.embankment_top_half_width must not exceed half_width (the lower side); "
                f"got {self.embankment_top_half_width!r} > {self.half_width!r}"
            )
