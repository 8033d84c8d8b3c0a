"""Physical laws that the time-domain simulation must obey on any valid vehicle and track (issue 23), checked with
hypothesis: static equilibrium under gravity, convergence with the time step on a smooth rail, and bounded energy
without excitation.

Each property says in a comment why it must hold and why its bound is what it is. The inputs come from realistic
ranges: every vehicle type with masses, inertias, spacings and suspensions about those of the database's vehicles
(each scaled over a factor of 4 or so), and the tracks of [Kouroussis2012] (``seed003_track``, with and without its
foundation) with every stiffness, damping and mass scaled by 0.5-2, the sleeper spacing by 0.7-1.25, and staggered
pads or a ballast mass in some.

As in ``tests/test_properties.py``, ``HYPOTHESIS_PROFILE=long`` runs a hundred times as many examples, random, for
hunting failures; the default is a few, derandomized (the same cases on every run).
"""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tgvkit as tg
from tgvkit.params import GRAVITY
from tgvkit.timedomain import default_time_step, seed003_track, simulate

LONG = os.environ.get("HYPOTHESIS_PROFILE", "ci") == "long"


def budget(examples):
    """Settings for one property: ``examples`` examples, derandomized (a hundred times as many, random, in the
    long profile); no deadline (the machine is shared)."""
    return settings(
        max_examples=100 * examples if LONG else examples,
        deadline=None,
        derandomize=not LONG,
        database=None,
        suppress_health_check=[HealthCheck.too_slow],
    )


@pytest.fixture(scope="module")
def quarter_car():
    """The reference vehicle of [Kouroussis2012] Table 1 (Table 2 vehicle 1)."""
    return tg.database.vehicle("Quarter car 1 (Brussels tram)")


# ------------------------------------------------------------------ strategies


def scale(low=0.5, high=2.0):
    return st.floats(low, high)


@st.composite
def tracks(draw):
    """The track of [Kouroussis2012] Table 1 (with or without its Wolf foundation), every value scaled."""
    base = seed003_track(foundation=draw(st.booleans()))
    changes = dict(
        pad_stiffness=base.pad_stiffness * draw(scale()),
        pad_damping=base.pad_damping * draw(scale()),
        sleeper_mass=base.sleeper_mass * draw(scale()),
        ballast_stiffness=base.ballast_stiffness * draw(scale()),
        ballast_damping=base.ballast_damping * draw(scale()),
        rail_bending_stiffness=base.rail_bending_stiffness * draw(scale()),
        rail_mass=base.rail_mass * draw(scale(0.8, 1.25)),
        sleeper_spacing=base.sleeper_spacing * draw(scale(0.7, 1.25)),
    )
    if not math.isinf(base.foundation_stiffness):
        changes.update(
            foundation_stiffness=base.foundation_stiffness * draw(scale()),
            foundation_damping=base.foundation_damping * draw(scale()),
            ballast_mass=draw(st.sampled_from([0.0, 150.0])),
        )
    if draw(st.booleans()):
        changes.update(alternate_pad_stiffness=changes["pad_stiffness"] * draw(scale(0.25, 4.0)))
    return dataclasses.replace(base, **changes)


def suspensions(stiffness):
    return st.builds(
        tg.Suspension,
        st.floats(0.3 * stiffness, 3.0 * stiffness),
        damping=st.sampled_from([0.0, 0.01 * stiffness, 0.03 * stiffness]),
    )


@st.composite
def vehicles(draw):
    """A vehicle of any type, about the size of the database's (the Mk3 coach, the trams' quarter cars)."""
    kind = draw(st.sampled_from([1, 2, 3, 4, 5, "quarter"]))
    body = draw(st.floats(3000.0, 40000.0))
    wheelset = draw(st.floats(300.0, 2000.0))
    fields = dict(body_mass=body, wheelset_mass=wheelset)
    if kind in (1, 2, 3, "quarter"):
        fields.update(bogie_mass=draw(st.floats(500.0, 4000.0)))
    if kind in (1, 2, 3):
        fields.update(
            body_pitch_inertia=body * draw(st.floats(5.0, 40.0)),
            bogie_pitch_inertia=fields["bogie_mass"] * draw(st.floats(0.5, 1.5)),
            bogie_half_spacing=draw(st.floats(3.0, 9.0)),
            wheelset_half_spacing=draw(st.floats(0.8, 1.5)),
        )
    if kind == 4:
        fields.update(
            body_pitch_inertia=body * draw(st.floats(2.0, 10.0)), wheelset_half_spacing=draw(st.floats(2.0, 5.0))
        )
    if kind in (1, 3, 4, 5, "quarter"):
        fields.update(primary=draw(suspensions(1e6)))
    if kind in (1, 2, "quarter"):
        fields.update(secondary=draw(suspensions(5e5)))
    return tg.Vehicle(kind, **fields)


# ------------------------------------------------------------------ properties


@budget(8)
@given(vehicle=vehicles(), track=tracks())
def test_static_equilibrium_carries_the_weight(vehicle, track):
    # at rest, started from its static state: every type's suspension is statically determinate (each body on
    # two supports, or one), so each wheelset carries its share of the weight whatever the track does, and the
    # ground carries the whole weight through the sleepers. Bounds: the static Newton's tolerance, 1e-10 of the
    # weight per equation (and 64 eps of the terms it sums); the first step has moved nothing (1e-13 m)
    dt = default_time_step(vehicle, track)
    r = simulate(vehicle, track, 0.0, duration=2 * dt, time_step=dt)
    weight = vehicle.total_mass * GRAVITY
    np.testing.assert_allclose(
        r.contact_force.values, np.broadcast_to(vehicle.wheelset_loads, r.contact_force.shape), rtol=1e-9
    )
    np.testing.assert_allclose(r.sleeper_force.values.sum(axis=1), weight, rtol=1e-9)
    # the static state is the equilibrium: it stays put
    assert np.abs(r.velocity.values).max() < 1e-9


@budget(5)
@given(track=tracks(), speed=st.floats(5.0, 40.0))
def test_halving_the_step_hardly_moves_the_contact_force(quarter_car, track, speed):
    # on a smooth rail the contact force varies only by the sleepers' passing and the start at full speed (the
    # wheel leaves its static bowl), a dynamic part of 0.02-1 % of the load whose fastest component is the
    # wheel on the Hertz spring (P1), which the default step resolves with 20 steps per period. Newmark's
    # average acceleration is second order (period error (omega dt)^2 / 12: 0.8 % per period at the default
    # step, 0.2 % at half of it), so the two steps' forces differ by a few % of that dynamic part: at most
    # 2.8e-4 of the static load (measured over 40 random tracks at 5-40 m/s, 5-25 ms into the run, while the
    # start rings), 1e-3 allowed; once the start's ringing has decayed (after 50 ms) 5.6e-5 at most (at
    # 40 m/s, where the sleepers pass fastest), 2e-4 allowed
    duration = 0.1
    n = math.ceil(duration / default_time_step(quarter_car, track, speed))
    dt = duration / n  # so that dt / 2 takes exactly 2 n steps and records the same times
    a = simulate(quarter_car, track, speed, duration=duration, time_step=dt)
    b = simulate(quarter_car, track, speed, duration=duration, time_step=dt / 2)
    np.testing.assert_allclose(b.time.values[1::2], a.time.values, rtol=1e-12)
    change = np.abs(a.contact_force.values[:, 0] - b.contact_force.values[1::2, 0]) / quarter_car.axle_load
    assert change.max() < 1e-3
    assert change[a.time.values > 0.05].max() < 2e-4


@budget(6)
@given(vehicle=vehicles(), track=tracks())
def test_energy_stays_bounded_without_excitation(vehicle, track):
    # dropped at rest onto the unloaded track (gravity switched on at t = 0) with nothing driving it: the drive
    # does no work at rest, the dashpots and the absorbing ends only take energy out (each step dissipates
    # dt v^T C v >= 0 with the midpoint velocities), so the mechanical energy (kinetic, strain, contact, gravity)
    # never exceeds its initial value and the motion stays bounded. Bounds: the average-acceleration scheme
    # conserves the energy of the linear parts exactly and the Hertz spring's to O(dt^2): the balance closes to
    # 1e-7 of the energy exchanged (the kinetic energy's peak) for the tram (tests/test_timedomain_simulate.py),
    # to 1.7e-7 typically and 1.6e-6 at worst over 60 random vehicles and tracks (light bogies ringing on the
    # stiff contact, the most Hertz cycles per joule), 1e-5 allowed; the dissipated energy's steps are sums of
    # squares, >= 0 but for round-off (1e-12 of it allowed)
    r = simulate(vehicle, track, 0.0, duration=0.05, start="unloaded", energy=True)
    kinetic = r.energy_kinetic.values
    mechanical = kinetic + r.energy_potential.values
    dissipated = r.energy_dissipated.values
    exchanged = kinetic.max()
    assert exchanged > 0.0
    assert np.all(r.drive_work.values == 0.0)
    assert np.all(np.diff(dissipated) >= -1e-12 * max(dissipated.max(), 1.0))
    assert np.all(mechanical - r.attrs["initial_energy"] <= 1e-5 * exchanged)
    balance = mechanical + dissipated - r.attrs["initial_energy"]
    assert np.abs(balance).max() < 1e-5 * exchanged
