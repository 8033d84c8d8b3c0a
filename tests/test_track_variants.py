"""tg.timedomain.track_variants: [Kouroussis2012] Tables 4-8 applied to a track, and their track modes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import tgvkit as tg
from tgvkit.timedomain import track_variants as tv


def test_variants_set_the_fields_of_each_case():
    track = tg.timedomain.seed003_track()
    cases = tv.variants(track)
    assert list(dict.fromkeys(p for p, _ in cases)) == list(tv.PARAMETERS)
    trk, value = cases["rail type", "NP4aM"]
    assert (trk.rail_bending_stiffness, trk.rail_mass, value) == (7.42e6, 62.4, 7.42e6)
    assert trk.pad_stiffness == track.pad_stiffness  # one parameter at a time
    assert cases["rail mass", "29.8 kg/m"][0].rail_bending_stiffness == track.rail_bending_stiffness
    assert cases["railpad", "case 2 (very soft)"][0].pad_stiffness == 6e6
    assert cases["ballast", "case 5 (stiff)"][0].ballast_damping == 100e3
    # Table 8's masses are whole sleepers: half of one per rail
    assert cases["sleeper mass", "case 2 (wood)"] == (dataclasses.replace(track, sleeper_mass=26.0), 52.0)
    staggered = cases["staggered pads", "staggered"][0]
    assert staggered.staggered and staggered.alternate_pad_stiffness == 6e6 and staggered.pad_stiffness == 90e6
    # a case that sets nothing is the track itself
    assert cases["staggered pads", "nominal"][0] is track and cases["sleeper spacing", "0.72 m"][0] is track
    assert cases["sleeper spacing", "0.60 m"][0].sleeper_spacing == 0.60
    # the reference track is Table 1's: its railpad, ballast, sleeper and rail are the tables' reference cases
    assert (track.pad_stiffness, track.ballast_stiffness, 2 * track.sleeper_mass) == (
        tv.RAILPADS["case 1 (reference)"][0],
        tv.BALLASTS["case 1 (nominal)"][0],
        tv.SLEEPERS["case 1 (reference)"],
    )
    assert track.rail_bending_stiffness == pytest.approx(tv.RAILS["EB50T"][2] * 1e6, rel=1e-3)


def test_variants_subset_and_errors():
    track = tg.timedomain.seed003_track()
    cases = tv.variants(track, {"railpad": ("case 5 (stiff)",), "rail mass": "62.4 kg/m"})
    assert list(cases) == [("rail mass", "62.4 kg/m"), ("railpad", "case 5 (stiff)")]
    with pytest.raises(ValueError, match="has no case"):
        tv.variants(track, {"railpad": ["case 9"]})
    with pytest.raises(ValueError, match="unknown parameters"):
        tv.variants(track, {"rail colour": ["red"]})


def test_mode_table_against_the_published_modes():
    # the reference track's modes against [Kouroussis2012]'s 88, 341 and 875 Hz (T1, T2 within 1 %, the
    # pinned-pinned within 0.1 %: the notebook's reproduction), the softest railpad's T1 and T2 (57, 135 Hz) within 3 %
    track = tg.timedomain.seed003_track()
    cases = tv.variants(track, {"railpad": ("case 1 (reference)", "case 2 (very soft)"), "rail mass": ("29.8 kg/m",)})
    table = tv.mode_table(cases).set_index(["parameter", "case"])
    ref = table.loc[("railpad", "case 1 (reference)")]
    np.testing.assert_allclose(ref[["T1_Hz", "T2_Hz"]].astype(float), [88, 341], rtol=1e-2)
    assert ref["pinned_pinned_Hz"] == pytest.approx(875, rel=1e-3)
    soft = table.loc[("railpad", "case 2 (very soft)")]
    np.testing.assert_allclose(
        soft[["T1_Hz", "T2_Hz"]].astype(float), soft[["seed_T1_Hz", "seed_T2_Hz"]].astype(float), rtol=3e-2
    )
    assert table.loc[("rail mass", "29.8 kg/m"), ["seed_T1_Hz", "seed_pinned_pinned_Hz"]].isna().all()  # none printed
    modes = tg.timedomain.track_modes(track)
    assert ref["T1_damping"] == pytest.approx(float(modes["damping_ratio"][0]), rel=1e-12)
