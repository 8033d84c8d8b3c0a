"""Time-domain simulation of a vehicle on the discretely supported rail (issue 12, items 3, 4 and 6).

Checks against limits that do not come from the code under test: the static equilibrium (weights, Hertz's
law in closed form), the frequency-domain model of the equivalent continuous track, the exact energy balance
of the integration scheme, convergence with the time step and a longer track, and unilateral contact.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import ALL_TYPES, continuous, finely_supported

import tgvkit as tg
from tgvkit.params import GRAVITY
from tgvkit.timedomain import DiscreteTrack, default_time_step, seed003_track, simulate

TRAM = 100.0 / 3.6  # seed 003's reference speed [m/s]


@pytest.fixture(scope="module")
def quarter():
    """The reference vehicle of seed 003 Table 1 (Table 2 vehicle 1)."""
    return tg.database.vehicle("Quarter car 1 (Brussels tram)")


def hertz_approach(load, radius):
    """Seed 001 eq. (29) with seed 000 eq. (10), written out here: d = (N / K_Hz)^(2/3), K_Hz = G^-1.5,
    G = 3.86e-8 R^-0.115 (worn tyre), for one wheel's load N."""
    g = 3.86e-8 * radius**-0.115
    return (load / g**-1.5) ** (2.0 / 3.0)


def harmonic(time, force, frequency, after):
    """Complex amplitude F of ``force ~ F0 + Re(F exp(i omega t))`` fitted over ``time > after``."""
    m = time > after
    w = 2 * np.pi * frequency
    basis = np.c_[np.ones(m.sum()), np.cos(w * time[m]), np.sin(w * time[m])]
    c = np.linalg.lstsq(basis, force[m], rcond=None)[0]
    return c[1] - 1j * c[2]


# -- statics ----------------------------------------------------------------------------------------------------------


def test_at_rest_settles_to_static_equilibrium(quarter):
    # dropped onto the unloaded track with gravity switched on at t = 0, the damped quarter car (body bounce
    # 1.8 Hz, 34 % damped) settles within 3 s to 1e-5 of its motion; the step resolves the 10-300 Hz transients
    # of the settling, not the contact resonance, which the implicit scheme passes stably
    track = seed003_track()
    r = simulate(quarter, track, 0.0, duration=3.0, time_step=2e-4, start="unloaded", record_points=[0.0])
    weight = quarter.total_mass * GRAVITY
    assert r.contact_force.values[-1, 0] == pytest.approx(weight, rel=1e-4)
    approach = r.displacement.sel(dof="wheelset1").values[-1] - r.rail_displacement.values[-1, 0]
    assert approach == pytest.approx(hertz_approach(weight / 2, quarter.wheel_radius), rel=1e-3)
    # the same state as the static solution that simulate starts from by default
    s = simulate(quarter, track, 0.0, duration=0.01, record_points=[0.0])
    np.testing.assert_allclose(r.displacement.values[-1], s.displacement.values[-1], rtol=1e-4)
    # the ground carries the weight: the sleeper forces sum to it
    assert s.sleeper_force.values[-1].sum() == pytest.approx(weight, rel=1e-9)


@pytest.mark.parametrize("vehicle_type", ALL_TYPES)
def test_every_vehicle_type_starts_in_equilibrium(make_vehicle, vehicle_type):
    vehicle = make_vehicle(vehicle_type)
    r = simulate(vehicle, seed003_track(), 0.0, duration=0.02)
    np.testing.assert_allclose(
        r.contact_force.values, np.broadcast_to(vehicle.wheelset_loads, r.contact_force.shape), rtol=1e-9
    )
    assert np.abs(r.velocity.values).max() < 1e-9
    assert r.attrs["newton_failures"] == 0


def test_database_coach_runs_without_extra_input(mk3):
    # the Mk3 coach at 160 km/h on the tram track: started from its static equilibrium, the moving loads
    # (the damped track's bowl lags behind each wheel) shift the load among the wheelsets by about 1 % and
    # excite the body's 0.9-1.1 Hz modes (measured); the vertical momentum balance of the whole vehicle holds
    # at every step: sum of the wheelset forces = weight - sum of m z'' (the rigid translation s of the
    # degrees of freedom, s^T K = 0), to the Newton tolerance (1e-13 m in q, times 4 / dt^2 in the accelerations:
    # 6e-9 of the weight found)
    r = simulate(mk3, seed003_track(), 160 / 3.6, distance=2.0)
    assert r.contact_force.shape[1] == 4
    np.testing.assert_allclose(
        r.contact_force.values, np.broadcast_to(mk3.wheelset_loads, r.contact_force.shape), rtol=3e-2
    )
    shift = np.array([0.0 if "pitch" in name else 1.0 for name in mk3.degrees_of_freedom])
    inertia = r.acceleration.values @ (tg.vehicle.mass_matrix(mk3).values @ shift)
    weight = mk3.total_mass * GRAVITY
    np.testing.assert_allclose(r.contact_force.values.sum(axis=1), weight - inertia, rtol=1e-7)


def beam_on_discrete_springs(track: DiscreteTrack, load_position, load, sleepers, points=()):
    """The exact static deflection of one rail (EI, free ends) on springs k_s = (1/k_p + 1/k_b + 1/k_f)^-1 at
    x = k L for the integers k in ``sleepers``, under a point ``load`` at ``load_position``: between two
    consecutive nodes (the sleepers, the load point and ``points``) an unloaded Euler-Bernoulli beam is exactly
    a cubic, so the beam stiffness of each segment (the Hermite matrix EI/h^3 [[12, 6h, -12, 6h], ...])
    assembled over the nodes gives the exact nodal deflections. Returns (nodes x, deflections, k_s)."""
    ei, spacing = track.rail_bending_stiffness, track.sleeper_spacing
    k_s = 1.0 / (1.0 / track.pad_stiffness + 1.0 / track.ballast_stiffness + 1.0 / track.foundation_stiffness)
    xs = np.union1d(np.asarray(sleepers) * spacing, [load_position, *points])
    n = xs.size
    k = np.zeros((2 * n, 2 * n))
    for e, h in enumerate(np.diff(xs)):
        block = (
            ei
            / h**3
            * np.array(
                [
                    [12.0, 6 * h, -12.0, 6 * h],
                    [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                    [-12.0, -6 * h, 12.0, -6 * h],
                    [6 * h, 2 * h * h, -6 * h, 4 * h * h],
                ]
            )
        )
        k[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += block
    at = 2 * np.searchsorted(xs, np.asarray(sleepers) * spacing)
    k[at, at] += k_s
    f = np.zeros(2 * n)
    f[2 * np.searchsorted(xs, load_position)] = load
    return xs, np.linalg.solve(k, f)[0::2], k_s


def test_creeping_vehicle_loads_the_sleepers_as_the_static_beam_on_discrete_springs(quarter):
    """The quarter car creeping at 0.2 m/s on a smooth rail over the seed 003 track (with its foundation),
    from x = 0 to 0.3 L (L = 0.72 m), inside a rail element: at the end of the run each sleeper's force on the
    ground (both rail seats) is 2 k_s w_k of the exact static solution of the rail on discrete springs under
    half the weight (beam_on_discrete_springs, 40 bays each side: the deflection decays over
    (4 EI L / k_s)^(1/4) = 0.88 m), and so is the rail's displacement at the recorded element nodes.

    Tolerance: what separates them is the creep itself, the dashpots' forces d v w' of the bowl moving with the
    load (the lag grows with the speed: the largest sleeper-force error is 2.8e-5, 1.1e-4 and 5.7e-4 of the
    largest force at 0.05, 0.2 and 1 m/s, measured; the rail at the nodes 1.1e-4 of the largest deflection);
    5e-4 of the largest allows a few times the 0.2 m/s figures, and moving each sleeper's force to its
    neighbour is 0.52 of the largest. The sum of the sleeper forces is the contact force, the track's inertia
    and the absorbing ends' dashpots negligible while creeping (measured 5e-9): 1e-7.
    """
    track = seed003_track()
    spacing = track.sleeper_spacing
    end = 0.3 * spacing
    nodes = np.array([-1.0, 0.0, 0.5, 1.0, 2.0]) * spacing  # element nodes (4 elements per bay)
    r = simulate(quarter, track, 0.2, distance=end, record_points=nodes)
    assert r.wheelset_position.values[-1, 0] == pytest.approx(end, rel=1e-12)
    weight = quarter.total_mass * GRAVITY
    sleepers = np.arange(-40, 41)
    xs, w, k_s = beam_on_discrete_springs(track, end, weight / 2.0, sleepers, nodes)
    expected = np.zeros(r.sleeper.size)
    index = np.rint(r.sleeper_position.values / spacing).astype(int)
    inside = (index >= sleepers[0]) & (index <= sleepers[-1])
    expected[inside] = 2.0 * k_s * w[np.searchsorted(xs, index[inside] * spacing)]
    got = r.sleeper_force.values[-1]
    np.testing.assert_allclose(got, expected, rtol=0, atol=5e-4 * expected.max())
    assert got.argmax() == np.argmax(expected) and expected.max() > 0.3 * weight  # the sleeper under the load
    rail = w[np.searchsorted(xs, nodes)]
    np.testing.assert_allclose(r.rail_displacement.values[-1], rail, rtol=0, atol=5e-4 * w.max())
    assert got.sum() == pytest.approx(r.contact_force.values[-1, 0], rel=1e-7)


def test_a_pass_at_speed_loads_the_sleepers_with_the_contact_force_s_impulse(quarter):
    """Momentum balance over a pass: the quarter car at 100 km/h over three waves of a 0.5 mm, 2 m undulation
    (13.9 Hz, the contact force 25 % off the weight and the sum of the sleeper forces as far off it, the track's
    inertia at work) on the seed 003 track, from the static start to 3 m past the undulation. The track starts
    at rest and ends nearly so, so the time integral of the sum of the sleeper forces (both rail seats) is that
    of the contact force: what is left is the track's momentum at the end (the sum of the sleeper forces is
    still 2e-4 of the weight off the contact force there) and the impulse of the absorbing ends' dashpots:
    measured 2.9e-4 of the integral of |P - W|, the dynamic impulse; 3e-3 allowed (sleeper forces of one rail
    seat are 50 % of the whole integral off). A dashpot term's integral, c times the change of a
    displacement, is 0 over such a pass, so the integral does not see the dashpots; the end, at rest again
    (2e-4 of the weight measured, 1e-3 allowed), does: without the foundation's dashpots 1.7e-3."""
    track = seed003_track()
    profile = tg.irregularity.sinusoid(amplitude=5e-4, wavelength=2.0, start=1.0, waves=3, dx=0.01, profile_length=10.0)
    r = simulate(quarter, track, TRAM, irregularity=profile)
    weight = quarter.total_mass * GRAVITY
    t = r.time.values
    p = r.contact_force.values.sum(axis=1)
    s = r.sleeper_force.values.sum(axis=1)
    assert np.abs(p - weight).max() > 0.2 * weight  # a dynamic pass
    dynamic = np.trapezoid(np.abs(p - weight), t)
    assert abs(np.trapezoid(s - p, t)) < 3e-3 * dynamic
    assert abs(s[-1] - p[-1]) < 1e-3 * weight  # at rest again


def test_sleeper_forces_at_speed_carry_the_contact_force_of_a_slow_undulation(quarter):
    """Momentum balance at each instant: the sum of the sleeper forces is the contact force less the rate of
    the track's momentum. The quarter car at 100 km/h over five waves of a 1 mm, 10 m undulation (2.78 Hz: the
    contact force's harmonic 2 % of the weight) on the seed 003 track; the harmonics at 2.78 Hz of the two sums
    fitted over the last two waves. At this frequency the track's inertia is small: omega^2 times the mass that
    moves with the bowl (rail and sleepers over a few metres, some 600 kg) over the track's stiffness under the
    wheel (~1e8 N/m) is 2e-3, and the two harmonics differ by 1.2e-3 of the contact force's (measured); 6e-3
    allowed. The foundation's dashpots are not negligible: omega c_f / k_f = 2.5 %, and sleeper forces without
    them are 2.5e-2 off (measured)."""
    track = seed003_track()
    wavelength, waves = 10.0, 5
    end = 1.0 + waves * wavelength
    profile = tg.irregularity.sinusoid(
        amplitude=1e-3, wavelength=wavelength, start=1.0, waves=waves, dx=0.02, profile_length=end + 0.02
    )  # (the last sample at the end)
    r = simulate(quarter, track, TRAM, irregularity=profile)
    t = r.time.values
    assert t[-1] == pytest.approx(end / TRAM, rel=1e-3)  # the run ends with the undulation
    f = TRAM / wavelength
    after = t[-1] - 2 * wavelength / TRAM
    p = harmonic(t, r.contact_force.values.sum(axis=1), f, after)
    s = harmonic(t, r.sleeper_force.values.sum(axis=1), f, after)
    assert abs(p) > 0.01 * quarter.total_mass * GRAVITY
    assert abs(s - p) < 6e-3 * abs(p), (s, p)


# -- against the frequency-domain model -------------------------------------------------------------------------------


def test_smooth_continuous_rail_keeps_the_static_load(quarter):
    # supports every 9 cm: what remains is the start from rest at 20 m/s and the 222 Hz support passing,
    # 4e-4 of the load (measured); a 0.72 m spacing gives 2e-3
    track = finely_supported(seed003_track(foundation=False), 8)
    r = simulate(quarter, track, 20.0, distance=2.0, elements_per_bay=2)
    weight = quarter.total_mass * GRAVITY
    assert np.abs(r.contact_force.values / weight - 1).max() < 1e-3


@pytest.mark.parametrize("wavelength", [1.0, 0.1])
def test_linearised_run_matches_wheel_rail_forces(quarter, wavelength):
    # a 10 um sinusoid at 20 m/s (20 and 200 Hz) on supports every 9 cm against tg.interaction.wheel_rail_forces
    # on the continuous track of the same support per metre on a rigid foundation: 0.25 % apart (measured),
    # the discreteness of the supports and the elements; 1 % allowed. The profile is h = a sin(2 pi x / lambda),
    # height up, whose phasor is -i a; the frequency domain's irregularity is positive down (MODEL.md section 2:
    # (A_v + A_r + A_c) P = -r), so the force phasor is fd * (i a).
    base = seed003_track(foundation=False)
    track = finely_supported(base, 8)
    speed, amplitude = 20.0, 1e-5
    profile = tg.irregularity.sinusoid(
        amplitude=amplitude, wavelength=wavelength, dx=wavelength / 40, profile_length=12.0
    )
    r = simulate(quarter, track, speed, irregularity=profile, distance=10.0, contact="linear", elements_per_bay=2)
    f = speed / wavelength
    td = harmonic(r.time.values, r.contact_force.values[:, 0], f, after=0.25)
    fd = complex(tg.interaction.wheel_rail_forces(quarter, continuous(base), None, speed, [f]).values[0, 0])
    assert abs(td - 1j * amplitude * fd) < 1e-2 * abs(amplitude * fd)


def test_linearised_contact_is_linear_in_the_irregularity(quarter):
    # contact="linear" is the Hertz law linearised about the static load: the whole model is then linear, so the
    # part of the contact force that the profile adds to the smooth rail's (the sleeper passing) doubles with the
    # profile's amplitude (to the Newton iteration's tolerance: 1e-8 of it); under the Hertz law it does not (a
    # 25-50 um profile against the ~50 um static approach: per cent)
    track = seed003_track(foundation=False)

    def force(amplitude, contact):
        profile = (
            None
            if amplitude == 0
            else tg.irregularity.sinusoid(amplitude=amplitude, wavelength=0.5, dx=0.0125, profile_length=3.0)
        )
        r = simulate(
            quarter,
            track,
            20.0,
            irregularity=profile,
            distance=2.0,
            contact=contact,
            elements_per_bay=2,
            time_step=2e-5,
        )
        return r.contact_force.values[:, 0]

    for contact, linear in (("linear", True), ("hertz", False)):
        smooth = force(0.0, contact)
        one, two = force(2.5e-5, contact) - smooth, force(5e-5, contact) - smooth
        departure = np.abs(two - 2 * one).max() / np.abs(two).max()
        assert departure < 1e-8 if linear else departure > 1e-3


# -- the integration scheme -------------------------------------------------------------------------------------------


def undamped(quarter):
    vehicle = dataclasses.replace(
        quarter, primary=tg.Suspension(quarter.primary.stiffness), secondary=tg.Suspension(quarter.secondary.stiffness)
    )
    track = dataclasses.replace(seed003_track(foundation=False), pad_damping=0.0, ballast_damping=0.0)
    return vehicle, track


def balance(r):
    return (
        r.energy_kinetic + r.energy_potential + r.energy_dissipated - r.drive_work - r.attrs["initial_energy"]
    ).values


def test_energy_balance_at_rest(quarter):
    # dropped undamped: the average-acceleration scheme conserves the energy of the linear parts exactly and
    # the Hertz spring's to O(dt^2): 1e-4 J of 1.7 kJ exchanged (measured); only the absorbing ends dissipate
    vehicle, track = undamped(quarter)
    r = simulate(vehicle, track, 0.0, duration=0.5, start="unloaded", energy=True)
    assert np.abs(balance(r)).max() < 1e-6 * r.energy_kinetic.values.max()
    assert r.energy_dissipated.values[-1] < 1e-5 * r.energy_kinetic.values.max()


def test_energy_balance_moving(quarter):
    # running over a 0.1 mm sinusoid: the drive that keeps the speed does the work 2 P v (h' - w_x) per wheelset;
    # the balance closes to 1e-6 of that work (measured), the Hertz spring's O(dt^2) and a term dP dN du / 4
    vehicle, track = undamped(quarter)
    profile = tg.irregularity.sinusoid(amplitude=1e-4, wavelength=0.5, dx=0.01, profile_length=12.0)
    r = simulate(vehicle, track, 20.0, irregularity=profile, distance=8.0, energy=True)
    work = np.abs(r.drive_work.values).max()
    assert work > 1.0
    assert np.abs(balance(r)).max() < 1e-4 * work


@pytest.fixture(scope="module")
def plate_runs(quarter):
    """The quarter car at 100 km/h over seed 004's plate (10 mm x 50 mm) at the default step and finer."""
    track = seed003_track()
    plate = tg.irregularity.plate_defect(wheel_radius=quarter.wheel_radius, start=5.0, dx=0.002, profile_length=12.0)
    dt = default_time_step(quarter, track, TRAM, dx=0.002)
    return {k: simulate(quarter, track, TRAM, irregularity=plate, distance=7.0, time_step=dt / k) for k in (1, 2, 8)}


def test_default_step_converges_the_contact_force(plate_runs):
    # peak 2.67 MN (52 times the static load) and 40 ms in the air: the default step is within 0.2 % of the
    # converged peak (measured; dt / 8 as the reference), dt / 2 within 0.1 %
    peak = {k: r.contact_force.values.max() for k, r in plate_runs.items()}
    assert abs(peak[1] / peak[8] - 1) < 1e-2
    assert abs(peak[2] / peak[8] - 1) < abs(peak[1] / peak[8] - 1)
    loss = {k: float(r.contact_loss.values[0]) for k, r in plate_runs.items()}
    assert loss[1] == pytest.approx(loss[8], rel=1e-2)


def test_class2_profile_converged_with_the_step(quarter):
    track = seed003_track()
    profile = tg.irregularity.profile("aar", 40.0, 0.01, seed=3, track_class=2)
    dt = default_time_step(quarter, track, TRAM, dx=0.01)
    a = simulate(quarter, track, TRAM, irregularity=profile, distance=15.0, time_step=dt)
    b = simulate(quarter, track, TRAM, irregularity=profile, distance=15.0, time_step=dt / 4)
    fa = a.contact_force.values[:, 0]
    fb = np.interp(a.time.values, b.time.values, b.contact_force.values[:, 0])
    assert np.abs(fa - fb).max() < 1e-2 * (fb.max() - fb.min())


def test_severe_ramp_loses_contact_and_force_stays_compressive(quarter):
    # a 5 mm step up over 5 cm at 100 km/h throws the wheel: 13 ms in the air (measured); over seed 002's 1 m
    # the wheel stays on the rail
    track = seed003_track()
    steep = tg.irregularity.ramp(height=0.005, length=0.05, start=5.0, dx=0.005, profile_length=10.0)
    r = simulate(quarter, track, TRAM, irregularity=steep, distance=8.0)
    assert r.contact_loss.values[0] > 5e-3
    assert r.contact_force.values.min() == 0.0
    gentle = tg.irregularity.ramp(height=0.005, length=1.0, start=5.0, dx=0.005, profile_length=10.0)
    assert simulate(quarter, track, TRAM, irregularity=gentle, distance=8.0).contact_loss.values[0] == 0.0


def test_contact_loss_is_the_free_flight_off_a_step_down(quarter):
    # a 4 mm step down over 2 mm at 10 m/s: the rail drops away from the wheel faster than the wheel can follow,
    # so the wheel flies from the step's start (its Hertz approach, 0.04 mm, is gone within one 5 us step) until
    # it meets the lowered rail once (no rebound at this depth: one interval of zero force). Reference, written
    # here: the quarter car in free flight, body - secondary - bogie - primary - wheelset under gravity (no
    # contact force), M z'' = M g - K z - C z', by solve_ivp from the state recorded just before the step, to the
    # first time the wheel reaches d + the rail's own displacement under it (interpolated from record points every
    # 2 mm; the unloaded rail springs back to 0.07 mm above rest, which moves the landing by 1 %; the constant-force
    # ballistic sqrt(2 d / (g + F_primary / m_w)) is 4.5 % short, as the primary spring unloads by 20 kN in flight).
    # contact_loss counts whole steps: +-1 step (5 us) at each end, and the lift-off lags the step's start by up to
    # 2 steps; measured 7.3 us over 6.86 ms (1.1e-3); 3e-5 s covers those 4 steps and the rail's interpolation
    import scipy.integrate

    d, speed, x0, dt = 0.004, 10.0, 1.0, 5e-6
    drop = -tg.irregularity.ramp(np.arange(0.0, 2.0, 0.0005), height=d, length=0.002, start=x0)
    points = x0 + np.arange(0.0, 0.15, 0.002)
    r = simulate(quarter, seed003_track(), speed, irregularity=drop, distance=1.3, time_step=dt, record_points=points)
    t = r.time.values
    assert np.count_nonzero(np.diff(np.flatnonzero(r.contact_force.values[:, 0] <= 0)) > 1) == 0  # one flight
    i = int(np.searchsorted(t, x0 / speed)) - 1
    assert list(r.dof.values) == ["body_bounce", "bogie_bounce", "wheelset1"]
    mass = np.array([quarter.body_mass, quarter.bogie_mass, quarter.wheelset_mass])
    k2, c2 = quarter.secondary.stiffness, quarter.secondary.damping
    k1, c1 = quarter.primary.stiffness, quarter.primary.damping
    stiffness = np.array([[k2, -k2, 0.0], [-k2, k2 + k1, -k1], [0.0, -k1, k1]])
    damping = np.array([[c2, -c2, 0.0], [-c2, c2 + c1, -c1], [0.0, -c1, c1]])

    def flight(s, y):
        return np.concatenate([y[3:], GRAVITY - (stiffness @ y[:3] + damping @ y[3:]) / mass])

    rail = r.rail_displacement.values

    def landed(s, y):
        now = t[i] + s
        under = np.interp(speed * now, points, [np.interp(now, t, rail[:, j]) for j in range(points.size)])
        return y[2] - d - under

    landed.terminal, landed.direction = True, 1
    sol = scipy.integrate.solve_ivp(
        flight,
        (0.0, 0.05),
        np.concatenate([r.displacement.values[i], r.velocity.values[i]]),
        events=landed,
        rtol=1e-10,
        atol=1e-13,
        max_step=1e-4,
    )
    expected = t[i] + sol.t_events[0][0] - x0 / speed
    assert float(r.contact_loss.values[0]) == pytest.approx(expected, abs=3e-5)


# -- the track's ends and the moving window ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def class2(quarter):
    """The quarter car at 100 km/h over 20 m of an AAR class 2 profile (seed 003's reference case)."""
    profile = tg.irregularity.profile("aar", 40.0, 0.01, seed=3, track_class=2)
    return profile, simulate(
        quarter, seed003_track(), TRAM, irregularity=profile, distance=20.0, record_points=[10.0, 10.36]
    )


def test_the_rail_beyond_the_margin_hardly_matters(quarter, class2):
    # the rail beyond the default margin (24 m of free rail, then the absorbing zone) reaches the wheel through
    # the track's pass band: twice the margin moves the contact force by 1.3e-3 of its range (measured)
    profile, ref = class2
    long = simulate(
        quarter,
        seed003_track(),
        TRAM,
        irregularity=profile,
        distance=20.0,
        margin=2 * tg.timedomain.simulation.MARGIN_LENGTH,
    )
    force = ref.contact_force.values
    assert np.abs(long.contact_force.values - force).max() < 3e-3 * np.ptp(force)


def test_moving_window_equals_whole_rail(quarter, class2):
    # the window drops the rail more than a margin behind the vehicle, which the whole rail keeps ringing:
    # 1e-3 of the range apart (measured); rail and sleepers agree likewise while the vehicle is near them
    profile, a = class2
    b = simulate(
        quarter,
        seed003_track(),
        TRAM,
        irregularity=profile,
        distance=20.0,
        record_points=[10.0, 10.36],
        moving_window=False,
    )
    force = b.contact_force.values
    assert np.abs(a.contact_force.values - force).max() < 3e-3 * np.ptp(force)
    near = np.abs(a.wheelset_position.values[:, 0] - 10.0) < 5.0
    rail = b.rail_displacement.values[near]
    assert np.abs(a.rail_displacement.values[near] - rail).max() < 3e-3 * np.abs(rail).max()
    k = int(np.argmin(np.abs(a.sleeper_position.values - 10.08)))
    sleeper = b.sleeper_force.values[near, k]
    assert np.abs(a.sleeper_force.values[near, k] - sleeper).max() < 3e-3 * np.abs(sleeper).max()


def test_staggered_pads(quarter):
    # alternate pads equal to the others: the same track, run on the two-bay window period (one bay longer,
    # shifted every other bay): 2e-4 of the force's range apart (measured), as the margin tests allow
    track = seed003_track()
    same = dataclasses.replace(track, alternate_pad_stiffness=track.pad_stiffness)
    a = simulate(quarter, track, TRAM, distance=20.0)
    b = simulate(quarter, same, TRAM, distance=20.0)
    force = a.contact_force.values
    assert np.abs(b.contact_force.values - force).max() < 1e-3 * np.ptp(force)
    # soft and stiff pads in turn (seed 003 Figure 15): the load now varies at half the sleeper-passing
    # frequency, v / 2L = 19.3 Hz, which a uniform track does not excite
    stagger = dataclasses.replace(track, pad_stiffness=180e6, alternate_pad_stiffness=45e6)
    c = simulate(quarter, stagger, TRAM, distance=20.0)

    def line(r, f):
        return abs(harmonic(r.time.values, r.contact_force.values[:, 0], f, after=0.2))

    half = TRAM / (2 * track.sleeper_spacing)
    assert line(c, half) > 100 * line(a, half)
    # (53 N measured on this run, against 0.14 N on the uniform track: a snapshot of this code, with no
    # independent value; it guards against the line vanishing, not against its size being wrong)
    assert line(c, half) > 20.0  # [N]


# -- suspensions ------------------------------------------------------------------------------------------------------


def test_linear_damper_curve_equals_dashpot(quarter):
    c = quarter.primary.damping
    curved = dataclasses.replace(
        quarter, primary=tg.Suspension(quarter.primary.stiffness, damper_curve=([0.0, 1.0], [0.0, c]))
    )
    profile = tg.irregularity.profile("aar", 20.0, 0.01, seed=1, track_class=2)
    a = simulate(quarter, seed003_track(), TRAM, irregularity=profile, distance=5.0)
    b = simulate(curved, seed003_track(), TRAM, irregularity=profile, distance=5.0)
    np.testing.assert_allclose(b.contact_force.values, a.contact_force.values, rtol=1e-9)


def test_stiff_series_spring_equals_dashpot(quarter):
    c = quarter.secondary.damping
    maxwell = dataclasses.replace(
        quarter, secondary=tg.Suspension(quarter.secondary.stiffness, damping=c, series_stiffness=1e14)
    )
    profile = tg.irregularity.profile("aar", 20.0, 0.01, seed=1, track_class=2)
    a = simulate(quarter, seed003_track(), TRAM, irregularity=profile, distance=5.0)
    b = simulate(maxwell, seed003_track(), TRAM, irregularity=profile, distance=5.0)
    np.testing.assert_allclose(b.displacement.values, a.displacement.values, rtol=1e-6, atol=1e-12)


def saturating(quarter):
    """The quarter car with a secondary damper that gives its linear 30 kN s/m up to 1 kN and little more."""
    c = quarter.secondary.damping
    return dataclasses.replace(
        quarter,
        secondary=tg.Suspension(
            quarter.secondary.stiffness, damper_curve=([0.0, 1e3 / c, 10.0], [0.0, 1e3, 1e3 + 1.0])
        ),
    )


def test_saturating_damper_settles_more_slowly(quarter):
    # dropped onto the track, the body falls at up to 0.3 m/s: the saturated damper dissipates less and the body
    # is still moving when the linear one has settled
    track = seed003_track()
    kw = dict(duration=1.5, time_step=2e-4, start="unloaded")
    a = simulate(quarter, track, 0.0, **kw).velocity.sel(dof="body_bounce").values
    b = simulate(saturating(quarter), track, 0.0, **kw).velocity.sel(dof="body_bounce").values
    late = slice(-2500, None)  # the last 0.5 s
    assert np.abs(b[late]).max() > 3 * np.abs(a[late]).max()
    assert np.abs(b).max() > 0.2


def test_energy_balance_with_a_nonlinear_damper(quarter):
    # the damper's work (mean force times mean velocity, the scheme's own) closes the balance as a dashpot does
    vehicle = dataclasses.replace(saturating(quarter), primary=tg.Suspension(quarter.primary.stiffness))
    _, track = undamped(quarter)
    profile = tg.irregularity.sinusoid(amplitude=2e-3, wavelength=2.0, dx=0.01, profile_length=12.0)
    r = simulate(vehicle, track, 20.0, irregularity=profile, distance=8.0, energy=True)
    assert r.energy_dissipated.values[-1] > 10.0
    assert np.abs(balance(r)).max() < 1e-4 * max(np.abs(r.drive_work.values).max(), r.energy_dissipated.values[-1])


# -- bad input --------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, error, fragment",
    [
        (dict(speed=-1.0), ValueError, "speed"),
        (dict(contact="rigid"), ValueError, "contact must be"),
        (dict(start="moving"), ValueError, "start must be"),
        (dict(distance=5.0, duration=1.0), TypeError, "not both"),
        (dict(speed=0.0, distance=5.0), ValueError, "distance needs speed > 0"),
        (dict(time_step=0.0), ValueError, "time_step"),
        (dict(elements_per_bay=3), ValueError, "elements_per_bay must be even"),
        (dict(record_points=[1e4]), ValueError, "record_points must lie"),
        (dict(irregularity=np.zeros(10)), TypeError, "irregularity must be a profile"),
    ],
)
def test_bad_input_is_named(quarter, kwargs, error, fragment):
    args = dict(speed=TRAM, duration=0.01)
    args.update(kwargs)
    if "distance" in kwargs and "duration" not in kwargs:
        del args["duration"]
    speed = args.pop("speed")
    with pytest.raises(error, match=fragment):
        simulate(quarter, seed003_track(), speed, **args)


def test_profile_shorter_than_the_run_is_refused(quarter):
    ramp = tg.irregularity.ramp(height=0.005, length=1.0, start=1.0, dx=0.01, profile_length=5.0)
    with pytest.raises(ValueError, match="shorter than the run"):
        simulate(quarter, seed003_track(), TRAM, irregularity=ramp, distance=10.0)


def test_hysteretic_suspension_is_refused(quarter):
    lossy = dataclasses.replace(quarter, primary=tg.Suspension(6e6, loss_factor=0.1))
    with pytest.raises(ValueError, match="no causal time-domain form"):
        simulate(lossy, seed003_track(), TRAM, duration=0.01)


def test_wrong_objects_are_refused(quarter):
    with pytest.raises(TypeError, match="DiscreteTrack"):
        simulate(quarter, tg.examples.seed000_track(), TRAM, duration=0.01)
    with pytest.raises(TypeError, match="Vehicle"):
        simulate("quarter", seed003_track(), TRAM, duration=0.01)


def test_result_is_labelled(quarter):
    r = simulate(quarter, seed003_track(), TRAM, duration=0.02)
    for name in ("contact_force", "contact_loss", "displacement", "rail_displacement", "sleeper_force"):
        assert r[name].attrs["units"] and r[name].attrs["long_name"]
    assert r.time.attrs["units"] == "s" and r.sleeper_position.attrs["units"] == "m"
    assert list(r.dof.values) == list(quarter.degrees_of_freedom)
    assert math.isclose(r.attrs["time_step"] * r.time.size, 0.02, rel_tol=1e-12)


def test_seed002_wagon():
    damped = tg.timedomain.seed002_wagon(laden=True)
    assert damped.primary.damper_curve is not None and damped.primary.damping == pytest.approx(3.0e4)
    bare = tg.timedomain.seed002_wagon(laden=True, damper=False)
    assert bare.primary.damping == 0.0 and bare.vehicle_type == 3
    # laden: 27 t per axle (the body mass of Tab. 1 taken as the car body's)
    assert bare.axle_load == pytest.approx((100000 + 2 * 2070 + 4 * 1500) * GRAVITY / 4)


# -- the steps of simulate --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("foundation", [True, False])
@pytest.mark.parametrize("vehicle_type", ALL_TYPES)
def test_static_start_balances_the_weight(make_vehicle, vehicle_type, foundation):
    # simulate's static equilibrium on its own (issue 26): the wheels carry the vehicle's weight, the lowest
    # springs of the supports (the foundation, or the ballast on a rigid base) carry the wheels, and each wheel's
    # force is Hertz's law of its approach, to Newton's tolerance (1e-10 of the weight per equation)
    from tgvkit.timedomain import simulation as sim

    vehicle = make_vehicle(vehicle_type)
    track = seed003_track(foundation=foundation)
    _, _, kv, gv, trow, _, _ = sim.vehicle_system(vehicle)
    offsets = vehicle.wheelset_positions - vehicle.wheelset_positions.min()
    tr, _, _, shift = sim._rail("test", track, float(offsets.max()), 0.0, sim.MARGIN_LENGTH, 4, False)
    assert shift == (0, 0.0, 0, 0.0)
    k_hz = tg.contact.hertz_constant(vehicle.wheel_radius)
    u, q, p, _, _ = sim._start_state(
        tr, kv, gv, trow, offsets, np.zeros(offsets.size), k_hz, vehicle.wheelset_loads / 2.0, "static", 0
    )
    weight = vehicle.total_mass * GRAVITY
    assert 2.0 * p.sum() == pytest.approx(weight, rel=1e-9)  # both rails
    assert (tr.sup_k * u[tr.force_dof]).sum() == pytest.approx(p.sum(), rel=1e-9)  # one rail
    approach = trow @ q - np.array([tr.shape_row(x) for x in offsets]) @ u
    np.testing.assert_allclose(p, k_hz * approach**1.5, rtol=1e-9)


@pytest.mark.parametrize("duration, time_step", [(0.3, 1e-4), (1.0, 3e-4), (0.0123, 1e-3), (2.0, 2.0)])
def test_time_steps_divide_the_run(quarter, duration, time_step):
    # the step is the one asked for, shortened as little as divides the run into whole steps
    from tgvkit.timedomain import simulation as sim

    dt, n = sim._time_steps("test", quarter, seed003_track(), TRAM, duration, time_step, None, "hertz", 10**8, 1)
    assert n * dt == pytest.approx(duration, rel=1e-14)
    assert dt <= time_step * (1 + 1e-12)
    assert (n - 1) * time_step < duration
