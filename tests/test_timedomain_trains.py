"""Whole trains in the time domain (issue 27, point 1): ``simulate`` runs any database consist as one system, every
wheelset on its own Hertz contact on the one rail, the vehicles coupled through their shared bogies as the frequency
domain assembles them (tgvkit.vehicle.assemble_train).

Checks: the static equilibrium of the whole train against the assembly's wheelset loads (statically determinate:
the masses and the shared-bogie rule give the same loads, or the published axle loads with their difference
applied at the wheelsets); a one-vehicle train is the vehicle; the rear coach of two far apart rides as the
coach alone; the momentum balance of the whole train at every step.
"""

from __future__ import annotations

import numpy as np
import pytest

import tgvkit as tg
from tgvkit.params import GRAVITY
from tgvkit.timedomain import seed003_track, simulate


def test_a_tram_set_runs_with_one_entry_per_wheelset_and_its_loads():
    # issue 27's acceptance call: the T2 tram set (two cars on three bogies, the middle one shared) at 30 km/h.
    # Its published axle loads (Train.axle_loads) are not what its masses put on the wheelsets (those give
    # 37.5 and 56.2 kN against 81.4, 33.3 and 41.2 kN): the difference acts on each wheelset as a constant force,
    # so that the static loads are the assembly's, as in the frequency domain
    tram = tg.database.train("T2 tram")
    r = simulate(tram, seed003_track(), 30 / 3.6, duration=0.3)
    loads = tram.to_dataframe()["load"].to_numpy()
    assert r.sizes["wheelset"] == tram.number_of_wheelsets == 6
    np.testing.assert_allclose(r.attrs["static_wheelset_load"], loads, rtol=1e-6)
    assert len(r.attrs["wheelset_load_correction"]) == 6
    np.testing.assert_allclose(r["position"].values, tram.wheelset_positions, rtol=0, atol=1e-12)
    assert r["vehicle"].values.tolist() == [0, 0, 0, 0, 1, 1]
    assert r["bogie"].values.tolist() == [0, 0, 1, 1, 2, 2]
    assert r["dof"].size == sum(len(v.degrees_of_freedom) for v in tram.vehicles)
    assert r.attrs["newton_failures"] == 0
    # smooth rail: each wheelset carries its static load (the sleepers' passing moves it by about 1 %)
    np.testing.assert_allclose(r["contact_force"].values, np.broadcast_to(loads, r["contact_force"].shape), rtol=3e-2)


@pytest.mark.parametrize("name", ["Thalys", "AM96", "T2 tram"])
def test_a_train_at_rest_carries_its_assembly_loads(name):
    # at rest on a smooth rail the Newton solution of the whole train on the elastic track holds every wheelset at
    # the frequency domain's load (train.to_dataframe()): measured 3e-12 (Thalys, AM96: the masses and the
    # shared-bogie rule agree, no correction) and 5e-13 (T2 tram, with its correction); the sum is the weight
    train = tg.database.train(name)
    r = simulate(train, seed003_track(), 0.0, duration=0.005)
    loads = train.to_dataframe()["load"].to_numpy()
    np.testing.assert_allclose(r["contact_force"].values[-1], loads, rtol=1e-6)
    assert ("wheelset_load_correction" in r.attrs) == (train.axle_loads is not None)
    if train.axle_loads is None:
        # (the assembly's mass matrix holds a shared bogie's copies at half their mass in each vehicle)
        mass = tg.vehicle.assemble_train(train)[0]
        shift = np.concatenate([[0.0 if "pitch" in n else 1.0 for n in v.degrees_of_freedom] for v in train.vehicles])
        assert loads.sum() == pytest.approx(GRAVITY * shift @ mass @ shift, rel=1e-9)


def test_a_one_vehicle_train_is_the_vehicle(mk3):
    # the train's system of one vehicle (no constraint: the basis is the identity) is the vehicle's: the same run,
    # bit for bit
    track = seed003_track()
    profile = tg.irregularity.sinusoid(wavelength=1.2, amplitude=2e-4, dx=0.01, profile_length=30.0)
    one = simulate(mk3, track, 25.0, irregularity=profile, duration=0.05)
    train = simulate(tg.Train((mk3,)), track, 25.0, irregularity=profile, duration=0.05)
    np.testing.assert_array_equal(train["contact_force"].values, one["contact_force"].values)  # (measured: 0)
    assert train["dof"].values.tolist() == [f"vehicle 1: {n}" for n in mk3.degrees_of_freedom]


def test_the_rear_coach_of_a_train_rides_as_the_coach_alone(mk3):
    # two Mk3 coaches 60 m apart (not coupled: no shared bogie) over three waves of a 0.2 mm, 0.6 m undulation at
    # 40 m/s: the rear coach starts where the coach alone starts (its rear wheelset at x = 0) and meets the
    # undulation at the same time; it differs from the coach alone only by what reaches it along the rail from the
    # front coach, 41 m ahead (and the moving window's ends). Measured, of each wheelset's peak dynamic force
    # (27-28 kN): 2.6e-3 for its leading wheelset, 8e-5 to 3e-4 for the others; bound 5e-3
    speed, spacing = 40.0, 60.0
    train = tg.Train((mk3, mk3), spacing=spacing)
    front = float(train.wheelset_positions.max() - train.wheelset_positions.min())
    bump = tg.irregularity.sinusoid(
        amplitude=2e-4, wavelength=0.6, start=front + 1.0, waves=3, dx=0.005, profile_length=2 * front + 10.0
    )
    duration = (front + 3.0) / speed
    track = seed003_track()
    both = simulate(train, track, speed, irregularity=bump, duration=duration, record_every=4)
    alone = simulate(mk3, track, speed, irregularity=bump, duration=duration, record_every=4)
    rear, single = both["contact_force"].values[:, 4:], alone["contact_force"].values
    dynamic = np.abs(single - mk3.wheelset_loads).max(axis=0)
    assert np.all(dynamic > 0.2 * mk3.wheelset_loads)  # (the undulation loads the wheelsets)
    assert np.all(np.abs(rear - single).max(axis=0) <= 5e-3 * dynamic)
    np.testing.assert_allclose(both["wheelset_position"].values[:, 4:], alone["wheelset_position"].values, atol=1e-9)


def test_the_momentum_balance_of_a_whole_train_holds_at_every_step():
    # the sum of the contact forces = the weight - sum of m z'' over every vehicle's degrees of freedom (a shared
    # bogie's copies at half their mass in each vehicle): the Thalys set over a sinusoid at 60 m/s, to the Newton
    # tolerance (measured 1.7e-9 of the weight)
    thalys = tg.database.train("Thalys")
    profile = tg.irregularity.sinusoid(wavelength=3.0, amplitude=5e-4, dx=0.01, profile_length=220.0)
    r = simulate(thalys, seed003_track(), 60.0, irregularity=profile, duration=0.05)
    mass = tg.vehicle.assemble_train(thalys)[0]
    shift = np.concatenate([[0.0 if "pitch" in n else 1.0 for n in v.degrees_of_freedom] for v in thalys.vehicles])
    inertia = r["acceleration"].values @ (mass @ shift)
    weight = GRAVITY * shift @ mass @ shift
    assert r["contact_force"].values.sum(axis=1) == pytest.approx(weight - inertia, rel=1e-7)


def test_the_contact_forces_by_the_schur_complement_are_the_whole_systems(monkeypatch):
    # a train's Newton step solves the contact forces by the Schur complement of the vehicle's constant block
    # (SCHUR_MIN_DOFS); with the threshold raised the whole (nv + nw) system is solved instead: the same steps to
    # the Newton tolerance (1e-10 of the largest load per step). The Thalys set (72 reduced degrees of freedom,
    # 26 wheelsets) over an AAR class 2 profile at 80 m/s for 0.1 s: measured 1.1e-10 of the largest force (the
    # per-step tolerance, carried over the steps); bound 1e-7
    thalys = tg.database.train("Thalys")
    profile = tg.irregularity.profile("aar", 220.0, 0.01, seed=3, track_class=2)
    track = seed003_track()
    schur = simulate(thalys, track, 80.0, irregularity=profile, duration=0.1)
    monkeypatch.setattr(tg.timedomain.simulation, "SCHUR_MIN_DOFS", 10**9)
    whole = simulate(thalys, track, 80.0, irregularity=profile, duration=0.1)
    scale = np.abs(whole["contact_force"].values).max()
    difference = np.abs(schur["contact_force"].values - whole["contact_force"].values).max()
    assert 0 < difference <= 1e-7 * scale  # (not the same path: the two solves round differently)
    assert schur.attrs["newton_failures"] == whole.attrs["newton_failures"] == 0


def test_a_train_of_wheels_of_different_radii_is_refused(mk3):
    other = tg.params.replace(mk3, wheel_radius=0.42)
    with pytest.raises(ValueError, match="different radii"):
        simulate(tg.Train((mk3, other), spacing=23.0), seed003_track(), 10.0, duration=0.01)
