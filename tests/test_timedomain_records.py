"""tg.timedomain.records: time steps and run lengths that fit a shared record, the radiating sleepers, the indicators
of a run, the vehicle's momentum and its primary suspension's forces."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

import tgvkit as tg
from tgvkit.timedomain import records

TRAM = "Quarter car 1 (Brussels tram)"
G = tg.params.GRAVITY


@pytest.fixture(scope="module")
def tram_run():
    """The reference quarter car at 25 m/s over 6 m of smooth seed003 track, every 5th step kept."""
    return tg.timedomain.simulate(
        tg.database.vehicle(TRAM), tg.timedomain.seed003_track(), 25.0, distance=6.0, record_every=5
    )


def test_fitted_time_step_fills_the_record_with_whole_recorded_steps():
    vehicle, track = tg.database.vehicle(TRAM), tg.timedomain.seed003_track()
    default = tg.timedomain.default_time_step(vehicle, track, 27.8, dx=0.01)
    for duration, every in ((1.234, 10), (0.8, 1), (2.0, 7)):
        dt = records.fitted_time_step(vehicle, track, 27.8, duration, record_every=every, dx=0.01)
        steps = duration / (every * dt)
        # a whole number of recorded steps (to the rounding of the quotient, 1e-9), the step at most the default
        # and shorter by less than one recorded step over the record
        assert abs(steps - round(steps)) < 1e-9 and dt <= default
        assert duration / (every * default) > round(steps) - 1
    with pytest.raises(ValueError, match="duration must be > 0"):
        records.fitted_time_step(vehicle, track, 27.8, 0.0)


def test_record_duration_rounds_up_to_whole_recorded_steps():
    dt, every = 1.3e-4, 10
    for distance, speed in ((20.0, 27.7), (36.0, 100 / 3.6), (1.0, 3.0)):
        duration = records.record_duration(distance, speed, dt, record_every=every)
        steps = duration / (every * dt)
        assert abs(steps - round(steps)) < 1e-9
        assert distance / speed <= duration + 1e-12 and duration - distance / speed < every * dt
    # a run that takes a whole number of recorded steps keeps it: 100 recorded steps of 1.3 ms
    assert records.record_duration(100 * every * dt * 5.0, 5.0, dt, record_every=every) == pytest.approx(
        100 * every * dt, rel=1e-12
    )
    with pytest.raises(ValueError, match="speed must be > 0"):
        records.record_duration(1.0, 0.0, dt)


def test_sleeper_forces_selects_the_window(tram_run):
    x = tram_run["sleeper_position"].values
    forces = records.sleeper_forces(tram_run, 0.72, 3.6)
    np.testing.assert_allclose(forces["sleeper_position"].values, x[(x > 0.7) & (x < 3.7)])
    assert forces.sizes["sleeper"] == 5 and forces.attrs["units"] == "N"
    # both ends included, to 1e-9 m of rounding in the positions
    assert records.sleeper_forces(tram_run, 0.72 + 5e-10, 0.72 - 5e-10 + 0.72).sizes["sleeper"] == 2
    with pytest.raises(ValueError, match="no sleeper of the run lies between"):
        records.sleeper_forces(tram_run, 0.1, 0.5)
    with pytest.raises(TypeError, match="the xarray.Dataset of tgvkit.timedomain.simulate"):
        records.sleeper_forces(tram_run["sleeper_force"], 0.0, 1.0)


def synthetic_run():
    """A made-up record over whole periods, whose indicators are known in closed form."""
    t = np.arange(400) / 400.0  # 1 s at 400 Hz: 5 Hz and 20 Hz fill whole periods
    body = 0.3 * np.sin(2 * np.pi * 5 * t + 0.5 * np.pi)  # a cosine: its samples reach the peak 0.3
    acceleration = np.stack([body, np.zeros_like(t), np.zeros_like(t)], axis=1)
    rail = np.stack([1e-3 * np.sin(np.pi * t) ** 2, 2e-3 * np.sin(np.pi * t) ** 2], axis=1)
    force = np.stack([50e3 + 4e3 * np.sin(2 * np.pi * 20 * t), 51e3 + 1e3 * np.cos(2 * np.pi * 5 * t)], axis=1)
    return xr.Dataset(
        {
            "acceleration": (("time", "dof"), acceleration),
            "rail_displacement": (("time", "point"), rail),
            "contact_force": (("time", "wheelset"), force),
            "contact_loss": (("wheelset",), [0.01, 0.03]),
        },
        coords={"time": t, "dof": ["body_bounce", "bogie_bounce", "wheelset1"], "wheelset": [1, 2]},
        attrs={"newton_failures": 2},
    )


def test_run_indicators_against_closed_forms():
    s = records.run_indicators(synthetic_run())
    # a sinusoid over whole periods: rms a / sqrt(2), standard deviation b / sqrt(2) (to rounding, 1e-12)
    assert float(s["body_acceleration_rms"]) == pytest.approx(0.3 / math.sqrt(2), rel=1e-12)
    assert float(s["body_acceleration_peak"]) == pytest.approx(0.3, rel=1e-12)
    assert float(s["contact_force_std"]) == pytest.approx(4e3 / math.sqrt(2), rel=1e-12)
    assert float(s["contact_force_peak"]) == pytest.approx(54e3, rel=1e-9)  # the sine's sample at its crest
    # the rail's largest deflections: 1 and 2 mm at mid-record; their mean 1.5 mm
    assert float(s["rail_deflection_peak"]) == pytest.approx(2e-3, rel=1e-12)
    assert float(s["rail_deflection_mean_peak"]) == pytest.approx(1.5e-3, rel=1e-12)
    assert float(s["contact_loss_total"]) == pytest.approx(0.04) and float(s["contact_loss_longest"]) == 0.03
    assert int(s["newton_failures"]) == 2
    assert s["rail_deflection_peak"].attrs["units"] == "m" and s["body_acceleration_rms"].attrs["units"] == "m s-2"
    with pytest.raises(ValueError, match="has no acceleration"):
        records.run_indicators(synthetic_run().drop_vars("acceleration"))


def test_vertical_momentum_of_a_pinned_bogie_wagon_by_hand():
    # type III: the bogies' centres move with the body at x = +-l_B, so p = (m_c + 2 m_b) v_body + m_w sum v_w
    # (the body's pitch moves one bogie up as much as the other down; the pitches carry no momentum)
    wagon = tg.database.vehicle("Shimms wagon (tare)")
    dofs = list(wagon.degrees_of_freedom)
    rng = np.random.default_rng(1)
    velocity = rng.normal(size=(3, len(dofs)))
    run = xr.Dataset({"velocity": (("time", "dof"), velocity)}, coords={"time": [0.0, 0.1, 0.2], "dof": dofs})
    wheelsets = [i for i, d in enumerate(dofs) if d.startswith("wheelset")]
    expected = (wagon.body_mass + 2 * wagon.bogie_mass) * velocity[
        :, dofs.index("body_bounce")
    ] + wagon.wheelset_mass * velocity[:, wheelsets].sum(axis=1)
    p = records.vertical_momentum(wagon, run)
    np.testing.assert_allclose(p.values, expected, rtol=1e-12)
    assert p.attrs["units"] == "N s"
    with pytest.raises(ValueError, match="give the vehicle that made the run"):
        records.vertical_momentum(tg.database.vehicle(TRAM), run)


def test_impulse_balance_over_a_smooth_pass(tram_run):
    # on a smooth rail at constant speed the sleepers pass the car's weight into the ground: 0 but for the track's
    # own change of momentum and the record's sampling (1.4e-6 measured; 1e-4 allowed)
    vehicle = tg.database.vehicle(TRAM)
    assert abs(records.impulse_balance(vehicle, tram_run)) < 1e-4
    # the balance sees the mass: a vehicle 3.9 times lighter than the one that made the run is off by 3.9 - 1
    light = tg.variants.scaled(vehicle, 1 / 3.9)
    assert records.impulse_balance(light, tram_run) == pytest.approx(2.9, rel=1e-3)


def test_primary_suspension_carries_the_sprung_weight_at_rest(tram_run):
    # static equilibrium: the quarter car's primary carries the body and the bogie, (m_c + m_b) g, compression
    # positive (the static solution is exact to 1e-6 relative); a smooth pass barely moves it (2 %)
    vehicle = tg.database.vehicle(TRAM)
    ps = records.primary_suspension(vehicle, tram_run)
    weight = (vehicle.body_mass + vehicle.bogie_mass) * G
    assert float(ps["spring_force"][0]) == pytest.approx(weight, rel=1e-6)
    np.testing.assert_allclose(ps["force"], ps["spring_force"] + ps["damper_force"])
    np.testing.assert_allclose(ps["damper_force"], -vehicle.primary.damping * ps["elongation_rate"])
    np.testing.assert_allclose(ps["force"], weight, rtol=0.02)
    assert ps["elongation"].attrs["units"] == "m"


def test_primary_suspension_of_the_wagon_with_its_damper():
    # the tare wagon with the damper curve, at rest on a flat rail: each front primary spring carries the wheelset's
    # static load less its weight, g (M / 4 - m_w) (1e-6, the static solution); the damper carries nothing
    wagon = tg.timedomain.seed002_wagon()
    run = tg.timedomain.simulate(wagon, tg.timedomain.seed003_track(), 0.0, duration=0.02, record_every=10)
    ps = records.primary_suspension(wagon, run, wheelset=0)
    assert float(ps["spring_force"][0]) == pytest.approx(G * (wagon.total_mass / 4 - wagon.wheelset_mass), rel=1e-6)
    np.testing.assert_allclose(
        ps["damper_force"], -tg.variants.damper_force(wagon.primary, ps["elongation_rate"].values)
    )
    with pytest.raises(ValueError, match="wheelset must be below"):
        records.primary_suspension(wagon, run, wheelset=4)
