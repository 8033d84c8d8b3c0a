"""The parameter sets of the source documents' worked examples, ready to use."""

from __future__ import annotations

import dataclasses

from .params import BallastedTrack, Ground, LateralTrack, Layer, TorsionalTrack

__all__ = [
    "track",
    "ground",
    "seed000_track",
    "seed000_ground",
    "seed003_ground",
    "seed004_ground",
    "lateral_track",
    "torsional_track",
    "winkler_track",
    "traincritspeed_track",
    "traincritspeed_ground",
    "traincritspeed_half_space",
]


#: the track of [TGV] Table 6 (both rails, per unit length; Table 8 gives b = 1.35 m), which
#: :func:`seed000_track`, :func:`lateral_track` and :func:`torsional_track` share
_TABLE6 = {
    "rail_mass": 120.0,
    "rail_bending_stiffness": 1.26e7,
    "rail_loss_factor": 0.01,
    "pad_stiffness": 3.5e8,
    "pad_loss_factor": 0.15,
    "sleeper_mass": 490.0,
    "ballast_mass": 1200.0,
    "ballast_stiffness": 3.15e8,
    "ballast_loss_factor": 1.0,
    "half_width": 1.35,
}


def _table6(cls, **values):
    """A track of class ``cls`` with the values of :data:`_TABLE6` for the fields it has and ``values``."""
    names = {field.name for field in dataclasses.fields(cls)}
    return cls(**{name: value for name, value in _TABLE6.items() if name in names}, **values)


def seed000_track() -> BallastedTrack:
    """The ballasted track of the TGV Mk3 example ([TGV] Table 6; Table 8 gives b = 1.35 m)."""
    return _table6(BallastedTrack)


def seed000_ground() -> Ground:
    """The ground of the TGV Mk3 example: one 2 m layer over a half-space ([TGV] Table 7)."""
    return Ground(
        layers=(Layer(thickness=2.0, youngs_modulus=30e6, poisson_ratio=0.47, density=1550.0, loss_factor=0.1),),
        base=Layer(thickness=float("inf"), youngs_modulus=360e6, poisson_ratio=0.49, density=2000.0, loss_factor=0.1),
    )


def lateral_track() -> LateralTrack:
    """A lateral track to go with :func:`seed000_track` ([TGV] gives no lateral values; these are assumed).

    Two UIC60 rails bending about their vertical axis (``I_z = 5.13e-6 m^4``
    each, E = 210 GPa), the masses of [TGV] Table 6, a lateral pad and
    fastening stiffness of 1e8 N/m per metre and a ballast shear stiffness of
    5e7 N/m per metre (about a sixth of its vertical stiffness).
    """
    return _table6(
        LateralTrack,
        rail_lateral_bending_stiffness=2 * 210e9 * 5.13e-6,
        pad_lateral_stiffness=1.0e8,
        ballast_lateral_stiffness=5.0e7,
    )


def torsional_track() -> TorsionalTrack:
    """The track of [TGV] Table 6 in rocking ([TGV] ``irail = 10``), with a standard gauge.

    Rails at ``e = 0.75 m`` (1.435 m gauge plus the railhead), sleepers 2.6 m
    long with the Table 6 mass per metre, as uniform bars: ``I = m_s L^2 / 12``.
    """
    return _table6(
        TorsionalTrack, rail_half_gauge=0.75, sleeper_rotational_inertia=_TABLE6["sleeper_mass"] * 2.6**2 / 12
    )


def winkler_track(stiffness, bending_stiffness, mass, *, loss_factor=0.0, half_width=1.35) -> BallastedTrack:
    """Krylov's track ([Kouroussis2014] eqs. 7-8): a rail beam on a Winkler foundation of ``stiffness`` K_f [N m-2].

    Built as a :class:`BallastedTrack` with massless sleepers and a rigid
    ballast (1e20 N/m2, which changes K_f by a relative 1e-11 for the usual
    1e8 N/m2); use it with ``ground=None``.
    """
    return BallastedTrack(mass, bending_stiffness, 0.0, stiffness, loss_factor, 0.0, 0.0, 1e20, 0.0, half_width)


def traincritspeed_track() -> BallastedTrack:
    """The ballasted track of the README of Deltares' TrainCritSpeed (after Mezher et al. 2016).

    Rail EI 1.29e7 N m2 and 120 kg/m; pads 5e8 N/m2 with a dashpot of
    2.5e5 N s/m2; sleepers 490 kg/m; ballast of Young's modulus 130 MPa,
    0.35 m high, over 1.25 m2 per metre of track, 1700 kg/m3: stiffness
    ``E A / h`` = 4.64e8 N/m2 and mass ``rho A h`` = 743.75 kg/m (TrainCritSpeed
    models it as an elastic rod, whose low-frequency expansion is this
    consistent mass). TrainCritSpeed's "half-track width" of 1.25 m is the
    contact half-width b. No hysteretic losses.
    """
    area, height = 1.25, 0.35
    return BallastedTrack(
        rail_mass=120.0,
        rail_bending_stiffness=1.29e7,
        rail_loss_factor=0.0,
        pad_stiffness=5e8,
        pad_loss_factor=0.0,
        sleeper_mass=490.0,
        ballast_mass=1700.0 * area * height,
        ballast_stiffness=130e6 * area / height,
        ballast_loss_factor=0.0,
        half_width=1.25,
        pad_damping=2.5e5,
    )


def traincritspeed_ground(loss_factor: float = 0.0) -> Ground:
    """The soil of TrainCritSpeed's README: 2 m at 30 MPa over 4 m at 40 MPa over a 75 MPa half-space.

    Young's moduli; Poisson's ratios 0.35, 0.35 and 0.40; density 2000 kg/m3
    throughout (shear wave speeds 74.5, 86.1 and 115.7 m/s). TrainCritSpeed
    gives a critical speed of 78.22 m/s with :func:`traincritspeed_track`.
    ``loss_factor`` applies to every layer.
    """
    return Ground(
        layers=(Layer(2.0, 30e6, 0.35, 2000.0, loss_factor), Layer(4.0, 40e6, 0.35, 2000.0, loss_factor)),
        base=Layer(float("inf"), 75e6, 0.40, 2000.0, loss_factor),
    )


def traincritspeed_half_space(loss_factor: float = 0.0) -> Ground:
    """The top layer of :func:`traincritspeed_ground` as a homogeneous half-space (30 MPa, 0.35, 2000 kg/m3).

    Its Rayleigh speed, 69.69 m/s, is TrainCritSpeed's critical speed for it
    with :func:`traincritspeed_track`.
    """
    return Ground(layers=(), base=Layer(float("inf"), 30e6, 0.35, 2000.0, loss_factor))


def seed003_ground(loss_factor: float = 0.05) -> Ground:
    """The soil of [Kouroussis2012] Table 1 as a homogeneous half-space: E = 146 MPa, nu = 0.28, rho = 2000 kg m-3.

    [Kouroussis2012] damps its finite element soil viscously (stiffness-proportional,
    beta = 0.0003 s, a loss factor ``omega beta``: 0.02 at 10 Hz, 0.09 at 50 Hz);
    the layers here are hysteretic, and ``loss_factor`` (default 0.05, ``omega beta``
    at 27 Hz) stands for it. Shear wave speed 169 m/s.
    """
    return Ground(layers=(), base=Layer(float("inf"), 146e6, 0.28, 2000.0, loss_factor))


def seed004_ground(loss_factor: float = 0.05) -> Ground:
    """The Haren site of [Kouroussis2010] Table 3 (VLIM project): five layers over a half-space, digits restored.

    The extraction drops the digits 0 and 5 (docs/references.md); the values
    below are those consistent with the printed wave speeds, through
    ``c_S = sqrt(E / (2 rho (1 + nu)))`` and ``c_P / c_S = sqrt(2 (1 - nu) / (1 - 2 nu))``:

    ===========  =========  ======  ======  ===============  ========
    layer        E [MPa]    nu      h [m]   c_P, c_S [m/s]   printed
    ===========  =========  ======  ======  ===============  ========
    1            61         0.13    1.2     184, 120         184, "12"
    2            84         0.13    1.8     215, 140         "21", "17"
    3            287        0.13    1.0     400, 260         "4", "26"
    4            373        0.27    1.0     500, 280         "", "28"
    5            450        0.33    1.0     600, 300         "6", "3"
    half-space   482        0.48    -       1458, 286        "148", 286
    ===========  =========  ======  ======  ===============  ========

    rho = 1876 kg m-3 in the layers, 1992 kg m-3 in the half-space. Layer
    2's printed c_S ("17") does not follow from its E, nu and rho (140 m/s)
    nor from its c_P; its E and c_P are kept. Layers 3-5 print their
    thickness as "1.", read as 1.0 m (1.5 m would lose its 5 the same way).
    The half-space prints E = "46" MPa, but its printed c_S = 286 m/s (no
    digit lost) with nu = 0.48 gives E = 482 MPa and c_P = 1458 m/s (printed
    "148", its 5 lost) and a Rayleigh speed of 273 m/s (printed 274), kept
    here. The layers' printed Rayleigh speeds (114, 133, 247, 269 m/s) are
    5 % above those of their own E, nu and rho (108, 126, 234, 258 m/s).
    [Kouroussis2010] damps the soil viscously, beta = "0.4" (read as
    0.0004 s, the order of [Kouroussis2012]'s 0.0003 s); ``loss_factor``
    (default 0.05, ``omega beta`` at 20 Hz) stands for it in every layer.
    """
    rho = 1876.0
    return Ground(
        layers=(
            Layer(1.2, 61e6, 0.13, rho, loss_factor),
            Layer(1.8, 84e6, 0.13, rho, loss_factor),
            Layer(1.0, 287e6, 0.13, rho, loss_factor),
            Layer(1.0, 373e6, 0.27, rho, loss_factor),
            Layer(1.0, 450e6, 0.33, rho, loss_factor),
        ),
        base=Layer(float("inf"), 2 * 1992.0 * 1.48 * 286.0**2, 0.48, 1992.0, loss_factor),
    )


# the named examples of track() and ground(): short name -> the function that builds it
_TRACKS = {
    "seed000": seed000_track,
    "lateral": lateral_track,
    "torsional": torsional_track,
    "traincritspeed": traincritspeed_track,
}
_GROUNDS = {
    "seed000": seed000_ground,
    "seed003": seed003_ground,
    "seed004": seed004_ground,
    "traincritspeed": traincritspeed_ground,
    "traincritspeed-half-space": traincritspeed_half_space,
}


def _key(name: str) -> str:
    return "".join(name.split()).replace("_", "").replace("-", "").lower()


def _named(kind: str, examples: dict, name):
    if not isinstance(name, str):
        raise TypeError(f"{kind} name must be a string; got {type(name).__name__}")
    for short, function in examples.items():
        if _key(name) in (_key(short), _key(function.__name__)):
            return function()
    listed = ", ".join(f"{short!r} ({function.__name__})" for short, function in examples.items())
    raise ValueError(f"unknown example {kind} {name!r}; available: {listed}")


def track(name: str):
    """The example track called ``name``: ``"seed000"``, ``"lateral"``, ``"torsional"`` or ``"traincritspeed"``.

    A short name or the name of its function (``"seed000_track"``); case,
    spaces, underscores and hyphens are ignored (``"Seed 000"`` works). A name
    not among them raises a ``ValueError`` that lists them.
    :func:`winkler_track` takes parameters and has no name here.

    Parameters
    ----------
    name : str
        The example's name.

    Returns
    -------
    BallastedTrack, LateralTrack or TorsionalTrack
        ``seed000_track()``, ``lateral_track()``, ``torsional_track()`` or ``traincritspeed_track()``.
    """
    return _named("track", _TRACKS, name)


def ground(name: str) -> Ground:
    """The example ground called ``name``: ``"seed000"``, ``"seed003"``, ``"seed004"``, ``"traincritspeed"`` or
    ``"traincritspeed-half-space"``.

    A short name or the name of its function (``"seed000_ground"``), compared
    as in :func:`track`; a name not among them raises a ``ValueError`` that
    lists them.

    Parameters
    ----------
    name : str
        The example's name.

    Returns
    -------
    Ground
        ``seed000_ground()``, ``seed003_ground()``, ``seed004_ground()``, ``traincritspeed_ground()`` or
        ``traincritspeed_half_space()`` (elastic).
    """
    return _named("ground", _GROUNDS, name)
