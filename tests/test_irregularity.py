"""Rail irregularity PSDs, their unit conversions, random profiles (Parseval) and local defects."""

import math

import numpy as np
import pytest

import tgvkit as tg
from tgvkit import irregularity as irr

PHI = np.array([0.005, 0.02, 0.1, 0.4, 2.0])  # cycles/m


def test_aar_classes_against_their_equation_and_the_variances_of_seed_004():
    # eq. (25) written out with Table 4; then the variance over the wavelengths 1.5-300 m against seed 004
    # Table 1 (sigma^2 [1e-4 m2], published to 3-4 digits, the class-1 value lost its last digits): 1.5e-3
    phi1, phi2 = 23.294e-3, 13.123e-2
    for cls, a in [(6, 0.0954e-6), (3, 0.5300e-6), (1, 1.6748e-6)]:
        exact = a * phi2**2 * (PHI**2 + phi1**2) / (PHI**4 * (PHI**2 + phi2**2))
        np.testing.assert_allclose(irr.psd("aar", PHI, track_class=cls).values, exact, rtol=1e-14)
    published = {6: 4.93, 5: 8.65, 4: 15.33, 3: 27.37, 2: 49.27}
    for cls, sigma2 in published.items():
        assert irr.variance("aar", track_class=cls) / 1e-4 == pytest.approx(sigma2, rel=1.5e-3)
    assert 86.0 <= irr.variance("aar", track_class=1) / 1e-4 < 87.0


def test_db_andersson_fra_generic_and_power_law_forms():
    omega = 2 * np.pi * PHI
    # DB: a root PSD in wavenumber, eq. (24); S(phi) = 2 pi |S(Omega)|^2
    a0, a1, a2, b0 = 0.01698676, 0.8452, 1.0, 9.28065287e-4
    root = b0 / (a0 + 1j * a1 * omega - a2 * omega**2)
    np.testing.assert_allclose(irr.psd("db", PHI, level="low").values, 2 * np.pi * np.abs(root) ** 2, rtol=1e-14)
    # (seed 001 Table 3 prints one row for both levels)
    np.testing.assert_array_equal(irr.psd("db", PHI, level="high").values, irr.psd("db", PHI, level="low").values)
    # Andersson, eq. (26) with Omega^4, and seed 002 eq. (36) in rad/m share their denominator to 2e-3 (the
    # published 2.88e-4 and 0.68 against 0.0206^2 0.8246^2 = 2.8855e-4 and 0.0206^2 + 0.8246^2 = 0.68038)
    a = irr.psd("andersson", PHI, quality="standard").values
    np.testing.assert_allclose(a, 2 * np.pi * 4.028e-7 / (2.88e-4 + 0.68 * omega**2 + omega**4), rtol=1e-14)
    f = irr.psd("fra", PHI, roughness=4.032e-7).values
    ratio = a / f
    np.testing.assert_allclose(ratio, ratio[0], rtol=2e-3)
    assert irr.psd("fra", PHI, roughness="high").values[0] / f[0] == pytest.approx(1.080e-6 / 4.032e-7)
    poor = irr.psd("andersson", PHI, quality="poor").values
    np.testing.assert_allclose(poor / a, 1.0785e-6 / 4.028e-7)
    # generic eq. (22) and the ISO 8608 power law eq. (27)
    g = irr.psd("generic", PHI, amplitude=1e-6, spread=0.5, exponent=3).values
    np.testing.assert_allclose(g, 2 * np.pi * 1e-6 / (1 + omega / 0.5) ** 3, rtol=1e-14)
    p = irr.psd("power_law", PHI, reference_psd=1e-6, waviness=2.0).values
    np.testing.assert_allclose(p, 1e-6 * (PHI / 0.1) ** -2, rtol=1e-14)
    assert irr.psd("power_law", [0.1], reference_psd=3e-6).values[0] == pytest.approx(3e-6)


@pytest.mark.parametrize(
    "model, params",
    [
        ("aar", {"track_class": 4}),
        ("db", {"level": "low"}),
        ("andersson", {"quality": "poor"}),
        ("fra", {"roughness": "low"}),
        ("power_law", {"reference_psd": 1e-6}),
        ("generic", {"amplitude": 1e-6, "spread": 0.3}),
    ],
)
def test_unit_conversions_round_trip(model, params):
    # S(Omega) = S(phi) / 2 pi at Omega = 2 pi phi; S(f) = S(phi) / v at f = v phi (eq. 21); and the
    # variance is the same in all three (eq. 20): quadrature to 1e-8
    s = irr.psd(model, PHI, **params)
    w = irr.wavenumber_psd(model, 2 * np.pi * PHI, **params)
    np.testing.assert_allclose(w.values * 2 * np.pi, s.values, rtol=1e-13)
    v = 33.0
    t = irr.time_psd(model, v * PHI, v, **params)
    np.testing.assert_allclose(t.values * v, s.values, rtol=1e-13)
    assert s.attrs["units"] == "m3" and w.attrs["units"] == "m3 rad-1" and t.attrs["units"] == "m2 Hz-1"
    from scipy.integrate import quad

    band = (0.01, 1.0)
    in_time = quad(
        lambda f: irr.time_psd(model, [f], v, **params).values[0], v * band[0], v * band[1], limit=400, epsrel=1e-11
    )[0]
    assert in_time == pytest.approx(irr.variance(model, band, **params), rel=1e-8)


def test_profile_parseval_and_reproducibility():
    # the mean square of the samples is the sum of S dphi over the harmonics exactly (1e-12); that sum,
    # harmonics at both band edges included, less half the end terms is the trapezoid rule for the PSD's
    # integral over the band: 1e-4 with dphi = 1/4000 (error O(dphi^2 S''))
    h = irr.profile("fra", 4000.0, 0.1, seed=3, band=(0.01, 2.0), roughness="low")
    assert h.dims == ("distance",) and h.attrs["units"] == "m" and h.size == 40000
    assert np.mean(h.values**2) == pytest.approx(h.attrs["variance_of_sum"], rel=1e-12)
    ends = irr.psd("fra", [0.01, 2.0], roughness="low").values.sum() / 4000.0 / 2
    assert h.attrs["variance_of_sum"] - ends == pytest.approx(
        irr.variance("fra", (0.01, 2.0), roughness="low"), rel=1e-4
    )
    again = irr.profile("fra", 4000.0, 0.1, seed=3, band=(0.01, 2.0), roughness="low")
    np.testing.assert_array_equal(h.values, again.values)
    other = irr.profile("fra", 4000.0, 0.1, seed=4, band=(0.01, 2.0), roughness="low")
    assert not np.allclose(h.values, other.values)
    # an AAR class 3 profile over 600 m at the default band: Parseval holds exactly as well
    a = irr.profile("aar", 600.0, 0.25, seed=1, track_class=3)
    assert np.mean(a.values**2) == pytest.approx(a.attrs["variance_of_sum"], rel=1e-12)
    # the profile's spectrum sits at the harmonics of 1 / length with amplitude sqrt(2 dphi S)
    spec = np.abs(np.fft.rfft(a.values)) * 2 / a.size
    k = 50
    assert spec[k] == pytest.approx(
        math.sqrt(2 / 600.0 * irr.psd("aar", [k / 600.0], track_class=3).values[0]), rel=1e-10
    )


def test_local_defects():
    r, h, ln = 0.3, 0.01, 0.05  # seed 004: a 10 mm plate, wheel radius 0.3 m (T2000 resilient wheel scale)
    l0 = math.sqrt(h * (2 * r - h))
    x = np.linspace(-0.2, 0.5, 70001)
    d = irr.plate_defect(x, height=h, length=ln, wheel_radius=r).values
    assert d.max() == pytest.approx(h) and d[0] == 0.0 and d[-1] == 0.0
    # continuous at the touch point, the plate's edges and the landing point (1e-9 m on a 1e-5 m grid)
    assert np.abs(np.diff(d)).max() < 2e-4
    # the climb follows eq. (4): halfway along l0
    xm = l0 / 2
    dm = irr.plate_defect([xm], height=h, length=ln, wheel_radius=r).values[0]
    assert dm == pytest.approx(math.sqrt(r**2 - (xm - l0) ** 2) + h - r, rel=1e-12)
    # symmetric fall
    np.testing.assert_allclose(
        irr.plate_defect([l0 + ln + l0 - xm], height=h, length=ln, wheel_radius=r).values[0], dm, rtol=1e-12
    )
    ramp = irr.ramp([-1.0, 0.0, 0.5, 1.0, 3.0], height=0.005, length=1.0).values
    np.testing.assert_allclose(ramp, [0.0, 0.0, 0.0025, 0.005, 0.005], atol=1e-15)
    sine = irr.sinusoid([-1.0, 1.25, 5.0, 6.0], amplitude=0.001, wavelength=5.0).values
    np.testing.assert_allclose(sine, [0.0, 0.001, 0.0, 0.0], atol=1e-15)


def test_bad_input():
    with pytest.raises(ValueError, match="psd model must be one of"):
        irr.psd("road", PHI)
    with pytest.raises(TypeError, match="needs the parameter 'track_class'"):
        irr.psd("aar", PHI)
    with pytest.raises(ValueError, match="track_class must be one of"):
        irr.psd("aar", PHI, track_class=7)
    with pytest.raises(TypeError, match="takes no parameter"):
        irr.psd("db", PHI, level="low", colour="red")
    with pytest.raises(ValueError, match="spatial_frequency"):
        irr.psd("db", [0.0, 1.0], level="low")
    with pytest.raises(ValueError, match="roughness must be > 0"):
        irr.psd("fra", PHI, roughness=-1.0)
    with pytest.raises(ValueError, match="height must be below the wheel radius"):
        irr.plate_defect([0.0], height=0.5, length=0.1, wheel_radius=0.4)
    assert tg.irregularity is irr


@pytest.mark.parametrize("frequency, shown", [([0.0, 1.0], "[0.0]"), ([-1.0, 1.0], "[-1.0]")])
def test_ph_zero_time_psd_and_ph_neg_time_psd(frequency, shown):
    # probe cases ph_zero_time_psd and ph_neg_time_psd: time_psd at 0 Hz and -1 Hz was refused as
    # 'spatial_frequency must be ... > 0 [cycles/m]', another argument and unit than the caller's. The PSDs are
    # one-sided, defined for positive arguments only (the "aar" and "power_law" forms are infinite at 0): the
    # error names frequency [Hz], the values, the rule and the fix
    with pytest.raises(
        ValueError,
        match=r"time_psd: frequency must be .* > 0 \[Hz\]; got "
        + re_escape(shown)
        + r".*one-sided.*give positive frequency",
    ):
        irr.time_psd("aar", frequency, 25.0, track_class=4)
    with pytest.raises(
        ValueError, match=r"wavenumber_psd: wavenumber must be .* > 0 \[rad/m\]; got " + re_escape(shown)
    ):
        irr.wavenumber_psd("fra", frequency, roughness="low")
    with pytest.raises(ValueError, match=r"psd: spatial_frequency must be .* > 0 \[cycles/m\]"):
        irr.psd("db", frequency, level="low")
    # the positive values alone are fine
    assert np.all(np.isfinite(irr.time_psd("aar", [1.0], 25.0, track_class=4).values))


def re_escape(text):
    import re

    return re.escape(text)
