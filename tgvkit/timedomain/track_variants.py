"""The track variants of [Kouroussis2012] section 5: the rail types, railpads, ballasts and sleepers of its Tables 4-8,
each applied to a discretely supported track, and the track modes those tables print.

The parameters are per rail, as :class:`~tgvkit.timedomain.DiscreteTrack` takes them: the railpad per rail seat,
the ballast under one rail seat, half a sleeper (the tables' sleeper masses are whole sleepers: 52 kg of wood is
26 kg per rail). The reference track is :func:`~tgvkit.timedomain.seed003_track` (Table 1: EB50T rail, railpad case
1, ballast case 1, sleepers of 90.84 kg every 0.72 m).
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

import pandas as pd

from .track import DiscreteTrack, track_modes

__all__ = [
    "RAILS",
    "RAILPADS",
    "BALLASTS",
    "SLEEPERS",
    "SPACINGS",
    "TRACK_MODES",
    "PARAMETERS",
    "variants",
    "mode_table",
]

#: Table 4, the rail types: (second moment I_r [cm4], area A_r [cm2], bending stiffness E_r I_r [MN m2], mass
#: m_r [kg m-1])
RAILS = MappingProxyType(
    {
        "SMR 29": (624, 37.94, 1.31, 29.8),
        "UIC 50": (1940, 63.92, 4.07, 50.2),
        "EB50T": (1988, 63.82, 4.17, 50.0),
        "UIC 54": (2127, 69.34, 4.47, 54.4),
        "BS 113 A": (2349, 71.83, 4.93, 56.4),
        "UIC 60": (3055, 76.87, 6.42, 60.3),
        "NP4aM": (3535, 79.45, 7.42, 62.4),
    }
)
#: Table 5, the railpads: (stiffness k_p [N m-1], damping d_p [N s m-1]) per rail seat
RAILPADS = MappingProxyType(
    {
        "case 1 (reference)": (90e6, 30e3),
        "case 2 (very soft)": (6e6, 5e3),
        "case 3": (60e6, 52e3),
        "case 4": (180e6, 28e3),
        "case 5 (stiff)": (1e9, 63e3),
    }
)
#: Table 7, the ballasts: (stiffness k_b [N m-1], damping d_b [N s m-1]) under one rail seat
BALLASTS = MappingProxyType(
    {
        "case 1 (nominal)": (32e6, 52e3),
        "case 2 (soft)": (12e6, 12e3),
        "case 3": (40e6, 40e3),
        "case 4": (120e6, 40e3),
        "case 5 (stiff)": (190e6, 100e3),
    }
)
#: Table 8, the sleepers: the mass of a whole sleeper [kg] (half of it per rail)
SLEEPERS = MappingProxyType(
    {
        "case 1 (reference)": 90.84,
        "case 2 (wood)": 52.0,
        "case 3 (concrete bi-bloc)": 200.0,
        "case 4 (concrete mono-bloc)": 290.0,
    }
)
#: section 5.2, Table 6: the sleeper spacings [m]
SPACINGS = MappingProxyType({"0.72 m": 0.72, "0.60 m": 0.60})
#: the reference track's modes (Table 1's track: Tables 4-8 print them for their reference cases)
_REFERENCE_MODES = (88, 0.41, 341, 0.45, 875)
#: the track modes Tables 4-8 print: (f_T1 [Hz], xi_T1, f_T2 [Hz], xi_T2, f_pinned-pinned [Hz]), None where a value
#: is not printed; each table's reference case has the reference track's
TRACK_MODES = MappingProxyType(
    {
        **{
            key: _REFERENCE_MODES
            for key in (
                ("rail type", "EB50T"),
                ("railpad", "case 1 (reference)"),
                ("ballast", "case 1 (nominal)"),
                ("sleeper mass", "case 1 (reference)"),
                ("sleeper spacing", "0.72 m"),
            )
        },
        ("railpad", "case 2 (very soft)"): (57, 0.18, 135, 0.59, None),
        ("railpad", "case 3"): (86, 0.40, 285, 0.85, None),
        ("railpad", "case 4"): (89, 0.42, 479, 0.30, None),
        ("railpad", "case 5 (stiff)"): (89, 0.44, 1124, 0.25, None),
        ("ballast", "case 2 (soft)"): (58, 0.18, 341, 0.38, None),
        ("ballast", "case 3"): (94, 0.31, 346, 0.43, None),
        ("ballast", "case 4"): (128, 0.20, 361, 0.42, None),
        ("ballast", "case 5 (stiff)"): (143, 0.26, 361, 0.51, None),
        ("sleeper mass", "case 2 (wood)"): (100, 0.45, 395, 0.60, None),
        ("sleeper mass", "case 3 (concrete bi-bloc)"): (68, 0.33, 296, 0.34, None),
        ("sleeper mass", "case 4 (concrete mono-bloc)"): (59, 0.29, 282, 0.31, None),
        ("sleeper spacing", "0.60 m"): (92, 0.43, 395, 0.45, 1260),
        ("rail type", "NP4aM"): (None, None, None, None, 1048),
        ("rail type", "SMR 29"): (None, None, None, None, 633),
    }
)

#: the parameters :func:`variants` makes, with the cases of each
PARAMETERS = MappingProxyType(
    {
        "rail type": tuple(RAILS),
        # Table 9's rows "rail flexural stiffness" and "rail mass": Table 4's extremes, one quantity at a time
        "rail bending stiffness": ("1.31 MN m2", "7.42 MN m2"),
        "rail mass": ("29.8 kg/m", "62.4 kg/m"),
        "railpad": tuple(RAILPADS),
        "ballast": tuple(BALLASTS),
        "sleeper mass": tuple(SLEEPERS),
        # Figures 15-16: the track's pads, Table 5 case 2's, and the two alternating
        "staggered pads": ("nominal", "soft", "staggered"),
        "sleeper spacing": tuple(SPACINGS),
    }
)


def _changes(parameter: str, case: str) -> tuple[dict, float | None]:
    """The fields of the track that a case changes, and the parameter's value in that case."""
    soft = dict(zip(("pad_stiffness", "pad_damping"), RAILPADS["case 2 (very soft)"]))
    if parameter == "rail type":
        ei, m = RAILS[case][2:]
        return dict(rail_bending_stiffness=ei * 1e6, rail_mass=m), ei * 1e6
    if parameter == "rail bending stiffness":
        ei = {"1.31 MN m2": 1.31e6, "7.42 MN m2": 7.42e6}[case]
        return dict(rail_bending_stiffness=ei), ei
    if parameter == "rail mass":
        m = {"29.8 kg/m": 29.8, "62.4 kg/m": 62.4}[case]
        return dict(rail_mass=m), m
    if parameter == "railpad":
        k, d = RAILPADS[case]
        return dict(pad_stiffness=k, pad_damping=d), k
    if parameter == "ballast":
        k, d = BALLASTS[case]
        return dict(ballast_stiffness=k, ballast_damping=d), k
    if parameter == "sleeper mass":
        return dict(sleeper_mass=SLEEPERS[case] / 2.0), SLEEPERS[case]
    if parameter == "staggered pads":
        return {"nominal": {}, "soft": soft, "staggered": {f"alternate_{k}": x for k, x in soft.items()}}[case], None
    return dict(sleeper_spacing=SPACINGS[case]), SPACINGS[case]


def variants(track: DiscreteTrack, cases: dict | None = None) -> dict:
    """The track with each case of [Kouroussis2012] Tables 4-8 applied, one parameter at a time.

    Parameters
    ----------
    track : DiscreteTrack
        The reference track (:func:`~tgvkit.timedomain.seed003_track`, or one of a user's own): each case
        replaces the fields it sets (a rail type its bending stiffness and mass, a railpad its stiffness and
        damping, ...) and keeps the others.
    cases : dict, optional
        ``{parameter: cases}`` to make, parameters and cases of :data:`PARAMETERS`; default all of them. A case
        that sets nothing ("nominal" staggered pads, and a "0.72 m" spacing of a 0.72 m track alike) is
        ``track`` itself.

    Returns
    -------
    dict
        ``{(parameter, case): (track, value)}`` in the order of :data:`PARAMETERS`, with ``value`` the
        parameter's value in the case (the bending stiffness [N m2] for a rail type, the stiffness [N m-1] for a
        railpad or a ballast, the whole sleeper's mass [kg], the spacing [m]; None for the staggered pads).
    """
    owner = "track_variants.variants"
    if not isinstance(track, DiscreteTrack):
        raise TypeError(f"{owner}: track must be a tgvkit.DiscreteTrack; got {type(track).__name__}")
    wanted = dict(PARAMETERS) if cases is None else dict(cases)
    unknown = [p for p in wanted if p not in PARAMETERS]
    if unknown:
        raise ValueError(f"{owner}: unknown parameters {unknown}; they are {list(PARAMETERS)}")
    out = {}
    for parameter in PARAMETERS:
        if parameter not in wanted:
            continue
        names = [wanted[parameter]] if isinstance(wanted[parameter], str) else list(wanted[parameter])
        for case in names:
            if case not in PARAMETERS[parameter]:
                raise ValueError(
                    f"{owner}: {parameter!r} has no case {case!r}; its cases are {list(PARAMETERS[parameter])}"
                )
            changes, value = _changes(parameter, case)
            if parameter == "sleeper spacing" and changes["sleeper_spacing"] == track.sleeper_spacing:
                changes = {}
            out[parameter, case] = (dataclasses.replace(track, **changes) if changes else track), value
    return out


_MODE_COLUMNS = ("T1_Hz", "T1_damping", "T2_Hz", "T2_damping", "pinned_pinned_Hz")


def mode_table(tracks: dict, published=TRACK_MODES) -> pd.DataFrame:
    """The track modes of each track (:func:`~tgvkit.timedomain.track_modes`: T1, the rail and the sleeper in phase;
    T2, out of phase; the rail's pinned-pinned mode) beside the ones [Kouroussis2012] prints for it.

    Parameters
    ----------
    tracks : dict
        ``{(parameter, case): track}`` (the tracks of :func:`variants`, or ``{key: (track, value)}`` as it returns
        them).
    published : mapping
        ``{(parameter, case): (f_T1, xi_T1, f_T2, xi_T2, f_pp)}``, None where not printed; default
        :data:`TRACK_MODES`. A key it lacks has no published modes.

    Returns
    -------
    pandas.DataFrame
        One row per track: ``parameter``, ``case``, ``T1_Hz``, ``T1_damping``, ``T2_Hz``, ``T2_damping``,
        ``pinned_pinned_Hz`` [Hz and 1] and the same with ``seed_`` in front, the published ones.
    """
    rows = []
    for (parameter, case), track in tracks.items():
        track = track[0] if isinstance(track, tuple) else track
        if not isinstance(track, DiscreteTrack):
            raise TypeError(
                f"mode_table: tracks[{(parameter, case)!r}] must be a tgvkit.DiscreteTrack; got {type(track).__name__}"
            )
        modes = track_modes(track)
        f, xi = modes["frequency"].values, modes["damping_ratio"].values
        seed = published.get((parameter, case)) or (None,) * len(_MODE_COLUMNS)
        rows.append(
            {
                "parameter": parameter,
                "case": case,
                **dict(zip(_MODE_COLUMNS, (f[0], xi[0], f[1], xi[1], f[2]))),
                **{f"seed_{c}": x for c, x in zip(_MODE_COLUMNS, seed)},
            }
        )
    return pd.DataFrame(rows)
