"""Local rail defects sampled as profiles over distance (seed 004 eq. 4, seed 002 section 3.1) and their sums."""

import json
import math

import numpy as np
import pytest

from tgvkit import irregularity as irr

R = 0.457  # wheel radius [m]: seed 004 gives none; the database's assumed T2000 radius


def _labelled(da, name):
    assert da.name == name and da.dims == ("distance",)
    assert da.attrs["units"] == "m" and da.attrs["long_name"] and "tgvkit_version" in da.attrs
    assert da["distance"].attrs["units"] == "m" and da["distance"].attrs["long_name"]


def test_plate_defect_follows_eq_4_of_seed_004():
    # defaults: the TRANSDYN plate, 10 mm high and 50 mm long (seed 004 section 3.2, digits restored)
    d = irr.plate_defect(wheel_radius=R, start=0.3, dx=1e-4, profile_length=1.0)
    _labelled(d, "plate_defect")
    assert d.size == 10000 and d.attrs["height"] == 0.010 and d.attrs["length"] == 0.050
    assert d.attrs["dx"] == 1e-4 and d.attrs["profile_length"] == 1.0
    x, v = d["distance"].values, d.values
    np.testing.assert_allclose(x, np.arange(10000) * 1e-4, rtol=0, atol=1e-15)  # the grid of profile()
    h, ln = 0.010, 0.050
    l0 = math.sqrt(h * (2 * R - h))
    assert v.max() == pytest.approx(h, rel=1e-15)
    # eq. (4) on the climb, sample by sample; the plateau; the symmetric fall; flat rail elsewhere
    climb = (x >= 0.3) & (x < 0.3 + l0)
    np.testing.assert_allclose(v[climb], np.sqrt(R**2 - (x[climb] - 0.3 - l0) ** 2) + h - R, rtol=1e-12, atol=1e-17)
    top = (x >= 0.3 + l0) & (x <= 0.3 + l0 + ln)
    np.testing.assert_array_equal(v[top], h)
    fall = (x > 0.3 + l0 + ln) & (x <= 0.3 + 2 * l0 + ln)
    mirror = 2 * (0.3 + l0 + ln / 2) - x[fall]
    # (atol: sqrt(...) - R cancels to h out of R = 0.457 m, so round-off is ~1e-16 R in absolute terms)
    np.testing.assert_allclose(v[fall], np.sqrt(R**2 - (mirror - 0.3 - l0) ** 2) + h - R, rtol=1e-12, atol=1e-15)
    assert np.all(v[(x < 0.3) | (x > 0.3 + 2 * l0 + ln)] == 0.0)
    # continuity: eq. (4) is 0 at x0 and h at x0 + l0, so no sample-to-sample step exceeds the largest slope
    # of the circle times dx (slope l0 / sqrt(R^2 - l0^2) at the touch point)
    slope = l0 / math.sqrt(R**2 - l0**2)
    assert np.abs(np.diff(v)).max() <= slope * 1e-4 * (1 + 1e-9)
    # at the touch point the formula itself gives 0 (not a jump of the sampling)
    assert math.sqrt(R**2 - l0**2) + h - R == pytest.approx(0.0, abs=1e-15)


def test_ramp_is_seed_002s_smoothed_5_mm_step_over_1_m():
    r = irr.ramp(height=0.005, length=1.0, start=2.0, dx=0.01, profile_length=10.0)
    _labelled(r, "ramp")
    x, v = r["distance"].values, r.values
    assert v.max() == pytest.approx(0.005, rel=1e-15)
    np.testing.assert_array_equal(v[x <= 2.0], 0.0)
    np.testing.assert_allclose(v[x >= 3.0], 0.005, rtol=1e-15)  # a step up that stays up
    on = (x > 2.0) & (x < 3.0)
    np.testing.assert_allclose(v[on], 0.0025 * (1 - np.cos(np.pi * (x[on] - 2.0))), rtol=1e-12)
    assert r.sel(distance=2.5, method="nearest").item() == pytest.approx(0.0025, rel=1e-12)
    # continuous with a continuous slope at both ends: the largest step is the half cosine's greatest slope
    # (pi H / 2L at mid-ramp) times dx, and the steps next to the ends are second order in dx
    steps = np.abs(np.diff(v))
    assert steps.max() <= math.pi * 0.005 / 2 * 0.01 * (1 + 1e-9)
    i0, i1 = np.searchsorted(x, [2.0, 3.0])
    assert (
        steps[i0] < 0.005 * (math.pi * 0.01) ** 2 / 4 * 1.01
        and steps[i1 - 1] < 0.005 * (math.pi * 0.01) ** 2 / 4 * 1.01
    )


def test_sinusoid_rms_over_whole_wavelengths_and_its_ends():
    s = irr.sinusoid(amplitude=0.001, wavelength=5.0, dx=0.01, profile_length=22.0)
    _labelled(s, "sinusoid")
    # the default fills the profile with whole waves: 4 of 5 m in 22 m, then flat rail
    assert s.attrs["waves"] == 4
    x, v = s["distance"].values, s.values
    assert np.abs(v).max() == pytest.approx(0.001, rel=1e-12)
    inside = x < 20.0
    # RMS over the 2000 samples of 4 whole waves: exactly a / sqrt(2) for a uniformly sampled sine
    assert np.sqrt(np.mean(v[inside] ** 2)) == pytest.approx(0.001 / math.sqrt(2), rel=1e-12)
    np.testing.assert_allclose(v[inside], 0.001 * np.sin(2 * np.pi * x[inside] / 5.0), rtol=0, atol=1e-18)
    np.testing.assert_array_equal(v[x > 20.0], 0.0)
    assert np.abs(np.diff(v)).max() <= 2 * np.pi * 0.001 / 5.0 * 0.01 * (1 + 1e-9)  # no jump at the ends
    one = irr.sinusoid(amplitude=0.001, wavelength=5.0, start=1.0, waves=1, dx=0.01, profile_length=22.0)
    assert one.attrs["waves"] == 1
    np.testing.assert_array_equal(one.values[(x < 1.0 - 1e-9) | (x > 6.0 + 1e-9)], 0.0)
    assert np.count_nonzero(np.abs(one.values) > 1e-12) == 498  # 1.01-5.99 m but 3.5 m, the sine's zero
    assert np.sqrt(np.mean(one.values[100:600] ** 2)) == pytest.approx(0.001 / math.sqrt(2), rel=1e-12)


def test_a_random_profile_plus_a_defect():
    rough = irr.profile("aar", 20.0, 0.01, seed=3, track_class=3)
    plate = irr.plate_defect(wheel_radius=R, start=8.0, dx=0.01, profile_length=20.0)
    total = irr.combine(rough, plate)
    # same grid: added sample by sample, exactly
    np.testing.assert_array_equal(total["distance"].values, rough["distance"].values)
    np.testing.assert_array_equal(total.values, rough.values + plate.values)
    assert total.name == "profile" and total.attrs["units"] == "m" and "plate_defect" in total.attrs["long_name"]
    parts = json.loads(total.attrs["parts"])
    assert [p["name"] for p in parts] == ["profile", "plate_defect"] and parts[0]["seed"] == 3
    # different grids: linear interpolation onto the finest step over the shared stretch
    ramp = irr.ramp(height=0.005, length=1.0, start=3.0, dx=0.005, profile_length=12.0)
    mixed = irr.combine(rough, ramp)
    x = mixed["distance"].values
    assert x[0] == 0.0 and x[-1] <= 11.995 + 1e-9 and np.allclose(np.diff(x), 0.005)
    np.testing.assert_allclose(
        mixed.values,
        np.interp(x, rough["distance"].values, rough.values) + np.interp(x, ramp["distance"].values, ramp.values),
        rtol=0,
        atol=1e-18,
    )
    # on rough's own samples (every other one) the sum reproduces the samples; atol: positions agree to
    # ~1e-15 m, times slopes below 0.1
    np.testing.assert_allclose(mixed.values[::2], rough.values[:1200] + ramp.values[::2][:1200], rtol=0, atol=1e-15)
    # what a + b would do silently: keep only the common coordinates (here every other ramp sample)
    assert (rough + ramp).size == 1200 and mixed.size == 2400


def test_legacy_positions_still_work():
    # the first positional argument stays the positions (tests/test_irregularity.py relies on it)
    np.testing.assert_allclose(irr.ramp([0.0, 0.5, 2.0], height=0.005, length=1.0).values, [0, 0.0025, 0.005])
    assert irr.plate_defect([0.0], wheel_radius=R).values[0] == 0.0


@pytest.mark.parametrize(
    "call, error, match",
    [
        (lambda: irr.ramp(height=-0.005, length=1.0, dx=0.01, profile_length=5.0), ValueError, "height must be > 0"),
        (lambda: irr.ramp(height=0.005, length=1.0, dx=0.0, profile_length=5.0), ValueError, "dx must be > 0"),
        (lambda: irr.ramp(height=0.005, length=1.0, dx=-0.01, profile_length=5.0), ValueError, "dx must be > 0"),
        (
            lambda: irr.ramp(height=math.nan, length=1.0, dx=0.01, profile_length=5.0),
            ValueError,
            "height must be a finite",
        ),
        (
            lambda: irr.ramp(height=0.005, length=1.0, dx=math.nan, profile_length=5.0),
            ValueError,
            "dx must be a finite",
        ),
        (
            lambda: irr.ramp(height=0.005, length=6.0, dx=0.01, profile_length=5.0),
            ValueError,
            "longer than the profile",
        ),
        (
            lambda: irr.ramp(height=0.005, length=1.0, start=4.5, dx=0.01, profile_length=5.0),
            ValueError,
            "longer than the profile",
        ),
        (
            lambda: irr.ramp(height=0.005, length=1.0, start=-1.0, dx=0.01, profile_length=5.0),
            ValueError,
            "longer than the profile",
        ),
        (lambda: irr.ramp(height=0.005, length=1.0, dx=0.5, profile_length=5.0), ValueError, "fewer than 4 samples"),
        (lambda: irr.ramp(height=0.005, length=1.0, dx=0.01), TypeError, "profile_length"),
        (lambda: irr.ramp([0.0, 1.0], height=0.005, length=1.0, dx=0.01, profile_length=5.0), TypeError, "not both"),
        (lambda: irr.ramp([0.0, math.nan], height=0.005, length=1.0), ValueError, "distance must be finite"),
        (
            lambda: irr.plate_defect(wheel_radius=R, height=-0.01, dx=1e-3, profile_length=1.0),
            ValueError,
            "height must be > 0",
        ),
        (
            lambda: irr.plate_defect(wheel_radius=R, length=2.0, dx=1e-3, profile_length=1.0),
            ValueError,
            "longer than the profile",
        ),
        (lambda: irr.plate_defect(wheel_radius=math.nan, dx=1e-3, profile_length=1.0), ValueError, "wheel_radius"),
        (
            lambda: irr.sinusoid(amplitude=-1e-3, wavelength=5.0, dx=0.01, profile_length=20.0),
            ValueError,
            "amplitude must be > 0",
        ),
        (
            lambda: irr.sinusoid(amplitude=1e-3, wavelength=5.0, waves=5, dx=0.01, profile_length=20.0),
            ValueError,
            "longer than the profile",
        ),
        (
            lambda: irr.sinusoid(amplitude=1e-3, wavelength=5.0, waves=1.5, dx=0.01, profile_length=20.0),
            TypeError,
            "whole number",
        ),
        (
            lambda: irr.sinusoid(amplitude=1e-3, wavelength=30.0, dx=0.01, profile_length=20.0),
            ValueError,
            "longer than the profile",
        ),
    ],
)
def test_bad_input(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_combine_bad_input():
    r = irr.ramp(height=0.005, length=1.0, dx=0.01, profile_length=5.0)
    far = irr.ramp(height=0.005, length=1.0, start=10.0, dx=0.01, profile_length=20.0).assign_coords(
        distance=lambda d: d.distance + 100.0
    )
    with pytest.raises(TypeError, match="at least one"):
        irr.combine()
    with pytest.raises(TypeError, match="DataArray over"):
        irr.combine(r, r.values)
    with pytest.raises(ValueError, match="share no stretch"):
        irr.combine(r, far)
    with pytest.raises(ValueError, match="units 'm'"):
        irr.combine(r, r.assign_attrs(units="mm"))
    with pytest.raises(ValueError, match="finite"):
        irr.combine(r, r.where(r.distance < 4.0))
    with pytest.raises(ValueError, match="dx must be > 0"):
        irr.combine(r, r, dx=-1.0)
