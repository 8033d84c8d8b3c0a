"""Hertz contact stiffness (seed 000 eqs. 8-10) and its linearisation (seed 001 eq. 31)."""

import numpy as np
import pytest

import tgvkit as tg


def test_mk3_hertz_stiffness_matches_program_input():
    # seed 000 Table 8 gives 2.42e9 N/m (three digits) for P0 = 79169.3 N, worn tyre, R = 0.457 m;
    # 1 % covers the rounding of the printed value with margin, while the garbled eq. (8) as
    # printed (G/3 (P0/2)^(1/3)) would be off by 17 orders of magnitude.
    k = tg.contact.hertz_stiffness(79169.3, 0.457, tyre="worn")
    assert k == pytest.approx(2.42e9, rel=0.01)


def test_mk3_database_axle_load_gives_the_same_stiffness(mk3):
    # the database axle load uses g = 9.80665 where Table 8 used 9.8 (0.07 % apart); k ~ P^(1/3)
    k = tg.contact.hertz_stiffness(mk3.axle_load, mk3.wheel_radius)
    assert k == pytest.approx(2.42e9, rel=0.01)


def test_coned_tyre_coefficient_and_scaling():
    # G from eq. (9) at R = 0.5 m, and k proportional to P0^(1/3)
    g = tg.contact.hertz_flexibility_coefficient(0.5, tyre="coned")
    assert g == pytest.approx(4.57e-8 * 0.5**-0.149, rel=1e-12)
    k1 = tg.contact.hertz_stiffness(1e5, 0.5, tyre="coned")
    k8 = tg.contact.hertz_stiffness(8e5, 0.5, tyre="coned")
    assert k8 / k1 == pytest.approx(2.0, rel=1e-12)
    assert k1 == pytest.approx(3.0 / g * (0.5e5) ** (1 / 3), rel=1e-12)


def test_linearised_hertz_law_is_the_tangent_of_the_nonlinear_law():
    # eq. (31): k = dN/dd at N0; check against a central difference of N = K d^1.5
    kh = tg.contact.hertz_constant(0.457, tyre="worn")
    n0 = 39584.65  # one wheel of the Mk3 coach
    d0 = (n0 / kh) ** (2 / 3)
    h = 1e-4 * d0
    slope = (kh * (d0 + h) ** 1.5 - kh * (d0 - h) ** 1.5) / (2 * h)
    assert tg.contact.linearised_hertz_stiffness(kh, n0) == pytest.approx(slope, rel=1e-7)
    assert tg.contact.linearised_hertz_stiffness(kh, n0) == pytest.approx(3 * n0 / (2 * d0), rel=1e-12)
    # two wheels in parallel give seed 000's stiffness per wheelset
    per_wheelset = 2 * tg.contact.linearised_hertz_stiffness(kh, n0)
    assert per_wheelset == pytest.approx(tg.contact.hertz_stiffness(2 * n0, 0.457), rel=1e-12)


def test_array_loads():
    k = tg.contact.hertz_stiffness(np.array([5e4, 1e5]), 0.457)
    assert k.shape == (2,) and np.all(np.diff(k) > 0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(axle_load=-1.0, wheel_radius=0.457), "axle_load"),
        (dict(axle_load=float("nan"), wheel_radius=0.457), "axle_load"),
        (dict(axle_load=1e5, wheel_radius=0.0), "wheel_radius"),
        (dict(axle_load=1e5, wheel_radius=0.457, tyre="flat"), "tyre"),
    ],
)
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        tg.contact.hertz_stiffness(**kwargs)
