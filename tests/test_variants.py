"""tg.variants: vehicles made from others (scaled, resilient wheels, a primary damper) and the damper's force law."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import tgvkit as tg

TRAM = "Quarter car 1 (Brussels tram)"


def test_scaled_keeps_the_natural_frequencies_and_scales_the_load():
    # M -> s M, K -> s K: the eigenproblem (K - w^2 M) q = 0 keeps its roots (to the eigensolver's rounding, 1e-9
    # relative), the axle load is s times the vehicle's (exact, to 1e-12)
    for name in (TRAM, "Mk3 coach", "Shimms wagon (tare)"):
        v = tg.database.vehicle(name)
        s = tg.variants.scaled(v, 3.9)
        np.testing.assert_allclose(
            tg.vehicle.natural_frequencies(s).values, tg.vehicle.natural_frequencies(v).values, rtol=1e-9
        )
        assert s.axle_load == pytest.approx(3.9 * v.axle_load, rel=1e-12)
        assert s.wheelset_positions.tolist() == v.wheelset_positions.tolist() and s.name == f"{v.name} scaled by 3.9"
    # the reference quarter car of [Kouroussis2012] Table 9's axle-load row: 51 -> 200 kN
    assert tg.variants.scaled(tg.database.vehicle(TRAM), 3.9).axle_load / 1e3 == pytest.approx(199.6, abs=0.1)


def test_scaled_scales_a_damper_curve_force_by_force():
    wagon = tg.timedomain.seed002_wagon()
    s = tg.variants.scaled(wagon, 2.0, name="double")
    rates, forces = s.primary.damper_curve
    assert rates == wagon.primary.damper_curve[0] and forces == tuple(2 * f for f in wagon.primary.damper_curve[1])
    assert s.primary.damping == pytest.approx(2 * wagon.primary.damping, rel=1e-12) and s.name == "double"
    with pytest.raises(ValueError, match="factor must be > 0"):
        tg.variants.scaled(wagon, 0.0)
    with pytest.raises(TypeError, match="tgvkit.Vehicle"):
        tg.variants.scaled("Mk3 coach", 2.0)


def test_resilient_wheels_move_the_motor_and_keep_the_axle_load():
    car, trailer = (tg.database.vehicle(n) for n in ("T2000 front/rear car", "T2000 front/rear car (trailer wheels)"))
    tread = tg.variants.resilient_wheels(car, trailer, soften=False)
    resilient = tg.variants.resilient_wheels(car, trailer)
    motor = car.wheelset_mass - trailer.wheelset_mass  # 865 kg per wheelset, two wheelsets per bogie
    for v in (tread, resilient):
        assert v.wheelset_mass == trailer.wheelset_mass
        assert v.bogie_mass == pytest.approx(car.bogie_mass + 2 * motor, rel=1e-12)
        assert v.total_mass == pytest.approx(car.total_mass, rel=1e-12)  # the motor moved, not removed
    assert tread.primary == car.primary and resilient.primary == trailer.primary
    assert resilient.name == "T2000 front/rear car, resilient wheels" and tread.name.endswith("(tread mass only)")
    # a car without bogies carries every wheelset's motor on its body
    body = tg.Vehicle(
        4,
        body_mass=10000.0,
        wheelset_mass=1200.0,
        body_pitch_inertia=1e4,
        wheelset_half_spacing=3.0,
        primary=tg.Suspension(1e6, 1e3),
    )
    light = dataclasses.replace(body, wheelset_mass=200.0, primary=tg.Suspension(2e5, 5e2))
    moved = tg.variants.resilient_wheels(body, light)
    assert moved.body_mass == pytest.approx(10000.0 + 2 * 1000.0) and moved.axle_load == pytest.approx(body.axle_load)


def test_resilient_wheels_refuse_cars_that_do_not_match():
    car, trailer = (tg.database.vehicle(n) for n in ("T2000 front/rear car", "T2000 front/rear car (trailer wheels)"))
    with pytest.raises(ValueError, match="must not be heavier"):
        tg.variants.resilient_wheels(trailer, car)
    with pytest.raises(ValueError, match="same type and wheelset positions"):
        tg.variants.resilient_wheels(car, tg.database.vehicle(TRAM))


def test_with_primary_damper_on_and_off():
    tare = tg.database.vehicle("Shimms wagon (tare)")
    on = tg.variants.with_primary_damper(tare, tg.timedomain.SEED002_DAMPER)
    off = tg.variants.with_primary_damper(tare, None)
    assert on.primary.stiffness == off.primary.stiffness == tare.primary.stiffness
    assert on.primary.damping == pytest.approx(30e3, rel=1e-12)  # the law's slope at 0: 3 kN over 0.1 m/s
    assert off.primary.damping == 0.0 and off.primary.damper_curve is None
    assert on.name == "Shimms wagon (tare), damper on" and off.name == "Shimms wagon (tare), damper off"
    # the wagon of tg.timedomain.seed002_wagon is the tare wagon with the damper on
    assert on.primary == tg.timedomain.seed002_wagon().primary
    with pytest.raises(ValueError, match="damper's table"):
        tg.variants.with_primary_damper(tare, ((0.0, 0.1), (1.0, 2.0)))
    fixed = tg.Vehicle(
        2,
        body_mass=4e4,
        wheelset_mass=1500.0,
        body_pitch_inertia=1e6,
        bogie_mass=3000.0,
        bogie_pitch_inertia=2e3,
        bogie_half_spacing=9.0,
        wheelset_half_spacing=1.5,
        secondary=tg.Suspension(1e6, 1e4),
    )  # type II: wheelsets fixed in the bogies, no primary
    with pytest.raises(ValueError, match="has none"):
        tg.variants.with_primary_damper(fixed, tg.timedomain.SEED002_DAMPER)


def test_damper_force_against_hand_values():
    # SEED002_DAMPER: 30 kN s/m up to 0.1 m/s, then 5 kN s/m ((7500 - 3000) / 0.9), odd, extended linearly
    damper = tg.Suspension(1e6, damper_curve=tg.timedomain.SEED002_DAMPER)
    rates = np.array([0.0, 0.05, 0.1, 0.5, 1.0, 2.0, -0.05, -0.5, -2.0])
    expected = np.array([0.0, 1500.0, 3000.0, 5000.0, 7500.0, 12500.0, -1500.0, -5000.0, -12500.0])
    np.testing.assert_allclose(tg.variants.damper_force(damper, rates), expected, rtol=1e-12, atol=1e-9)
    assert tg.variants.damper_force(tg.Suspension(1e6, 2e3), 0.25) == pytest.approx(500.0)
    assert tg.variants.damper_force(tg.Suspension(1e6), [0.3]).tolist() == [0.0]
    with pytest.raises(ValueError, match="depends on its history"):
        tg.variants.damper_force(tg.Suspension(1e6, 2e3, series_stiffness=1e7), 0.1)
    with pytest.raises(ValueError, match="finite"):
        tg.variants.damper_force(damper, [np.nan])
