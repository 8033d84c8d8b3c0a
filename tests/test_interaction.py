"""Wheel-rail forces: the closed form of a single wheelset, rail receptances between wheelsets, trains."""

import numpy as np
import pytest

import tgvkit as tg
from tgvkit import interaction


def single_axle(make_vehicle):
    return make_vehicle(5, body_mass=5000.0, wheelset_mass=1000.0, primary=tg.Suspension(1.0e6, damping=1.0e4))


def test_single_wheelset_on_a_rigid_rail_against_its_closed_form(make_vehicle):
    # body M on a spring-damper k + i Omega c over the wheelset m: the wheelset receptance is
    # (k* - M W^2) / ((k* - M W^2)(k* - m W^2) - k*^2); on a rigid rail P = -r / (alpha + 1/k_H): 1e-12
    veh = single_axle(make_vehicle)
    fe = np.array([0.5, 3.0, 20.0, 90.0])
    w = 2 * np.pi * fe
    kc = 1.0e6 + 1j * w * 1.0e4
    alpha = (kc - 5000.0 * w**2) / ((kc - 5000.0 * w**2) * (kc - 1000.0 * w**2) - kc**2)
    kh = tg.contact.hertz_stiffness(veh.axle_load, veh.wheel_radius)
    p = tg.interaction.wheel_rail_forces(veh, None, None, 30.0, fe)
    np.testing.assert_allclose(p.values[:, 0], -1 / (alpha + 1 / kh), rtol=1e-12)
    assert p.dims == ("excitation_frequency", "wheelset") and p.attrs["units"] == "N m-1"
    assert p["axle_load"].values[0] == pytest.approx(veh.axle_load)
    # the body follows the wheel through the suspension: z_c / z_w = k* / (k* - M W^2)
    q = tg.interaction.vehicle_response(veh, None, None, 30.0, fe)
    np.testing.assert_allclose(q.values[:, 0] / q.values[:, 1], kc / (kc - 5000.0 * w**2), rtol=1e-12)


def hertz_stiffness(axle_load, radius):
    """docs/model.md (Wheel-rail interaction) written out here: k_H = (3 / G) (P0 / 2)^(1/3), the two wheels of
    a wheelset in parallel, G = 3.86e-8 R^-0.115 m N^-2/3 (worn tyre, the default)."""
    return 3.0 / (3.86e-8 * radius**-0.115) * (axle_load / 2.0) ** (1.0 / 3.0)


@pytest.mark.parametrize("vehicle_type", [5, "quarter"])
def test_single_wheelset_displacements_on_a_rigid_rail_against_their_closed_form(make_vehicle, vehicle_type):
    """The displacements of a single-wheelset vehicle per unit irregularity (vehicle_response) from the chain's
    closed form, not only their ratio.

    The chain seen from the wheelset: a mass m above a suspension k* has the dynamic stiffness
    Z = k* Z_m / (k* + Z_m), Z_m = -m W^2 + (what is above m); the wheelset's receptance is
    alpha = 1 / (-m_W W^2 + Z) and the mass above a suspension moves by k* / (k* + Z_m) times the mass below.
    On a rigid rail the force on the rail is P = -r / (alpha + 1 / k_H) (r = 1: the wheelset at x = 0), the
    wheelset moves by z_W = -alpha P = alpha r / (alpha + 1 / k_H) (the wheel is pushed up by the force on it,
    -P) and the compression of the Hertz spring, z_W - r, is P / k_H. Type 5: body on the primary suspension;
    the quarter car: body on the secondary over a bogie on the primary. Written with the make_vehicle defaults
    (primary 1e6 N/m, 1e4 N s/m; secondary 5e5 N/m, 3e4 N s/m). 1e-12: the code solves the same 2x2 or 3x3
    system (measured 7e-16), so only round-off separates them.
    """
    veh = make_vehicle(vehicle_type)
    fe = np.array([0.5, 3.0, 20.0, 90.0])
    w = 2 * np.pi * fe
    primary = 1.0e6 + 1j * w * 1.0e4
    if vehicle_type == 5:
        above = [(5000.0, primary)]  # (mass above the suspension, the suspension's stiffness), from the top
        mass_w = 1000.0
    else:
        above = [(4000.0, 0.5e6 + 1j * w * 3.0e4), (900.0, primary)]
        mass_w = 320.0
    z_above, transfers = 0.0, []
    for mass, spring in above:
        z_mass = -mass * w**2 + z_above
        transfers.append(spring / (spring + z_mass))  # z_mass_above / z_mass_below
        z_above = spring * z_mass / (spring + z_mass)
    alpha = 1.0 / (-mass_w * w**2 + z_above)
    load = 9.80665 * (sum(m for m, _ in above) + mass_w)
    assert veh.axle_load == pytest.approx(load, rel=1e-12)
    k_h = hertz_stiffness(load, veh.wheel_radius)
    force = -1.0 / (alpha + 1.0 / k_h)
    z_w = -alpha * force
    q = tg.interaction.vehicle_response(veh, None, None, 30.0, fe)
    assert q.dims == ("excitation_frequency", "dof") and q["dof"].values[-1] == "wheelset1"
    np.testing.assert_allclose(q.sel(dof="wheelset1").values, z_w, rtol=1e-12)
    # the compression z_W - r = P / k_H: 3e-5 ... 5e-2 of r here, so the subtraction costs up to 5 digits: 1e-9
    np.testing.assert_allclose(q.sel(dof="wheelset1").values - 1.0, force / k_h, rtol=1e-9)
    # each mass above moves by the product of the transfers below it (body last)
    z = z_w
    for name, transfer in zip(("bogie_bounce", "body_bounce")[2 - len(above) :], transfers[::-1]):
        z = z * transfer
        np.testing.assert_allclose(q.sel(dof=name).values, z, rtol=1e-12)


def _ballasted_rail_rows(track, beta, omega, compliance):
    """The rail's wavenumber receptance of the ballasted track on a ground, written from docs/model.md (The
    track): rail, sleeper and interface joined by the pad (a spring) and the ballast (a spring with the
    consistent mass of a bar, m_B / 3 at each end and m_B / 6 coupling), hysteretic factors 1 + i eta sgn(omega),
    the ground's 1 / H at the interface; a unit force on the rail."""

    def factor(eta):
        return 1.0 + 1j * eta * np.sign(omega)

    w2 = omega**2
    pad = track.pad_stiffness * factor(track.pad_loss_factor)
    ballast = track.ballast_stiffness * factor(track.ballast_loss_factor)
    mb = track.ballast_mass
    k = np.zeros((beta.size, 3, 3), dtype=complex)
    k[:, 0, 0] = track.rail_bending_stiffness * factor(track.rail_loss_factor) * beta**4 - track.rail_mass * w2 + pad
    k[:, 0, 1] = k[:, 1, 0] = -pad
    k[:, 1, 1] = pad - track.sleeper_mass * w2 + ballast - mb * w2 / 3
    k[:, 1, 2] = k[:, 2, 1] = -ballast - mb * w2 / 6
    k[:, 2, 2] = ballast - mb * w2 / 3 + 1.0 / compliance
    rhs = np.zeros((beta.size, 3, 1), dtype=complex)
    rhs[:, 0] = 1.0
    return np.linalg.solve(k, rhs)[:, 0, 0]


def _moving_rail_receptance(track, ground, speed, frequency, *, per_decade=8, order=8):
    """w(0) of a unit load exp(i W t) moving at c on the track and ground, (1 / 2 pi) int alpha(b, W - b c) db,
    by Gauss-Legendre panels of its own (not tgvkit's wavenumber grids): edges log-spaced in |beta| from 1e-2 to
    10 rad/m (the ground's cones, where the load keeps pace with a surface wave, have half-widths of eta |b| / 2)
    and doubling beyond to 640 rad/m, an edge at b = W / c where the hysteretic integrand jumps, and the tail
    beyond as 1 / (EI* b^4) in closed form. The strip compliance is tg.coupling.strip_integral summed in full
    out to 10 rad/m (tests/test_coupling.py holds it against a brute-force integral); beyond, where the rail's
    bending carries the load (the decoupled wavenumber is 7.3 rad/m), its static part alone. Measured against
    a sum with six times the panels per decade, down to 1e-3 rad/m, and the full compliance at every row: 6e-7
    at 10 and 40 Hz."""
    omega_load = 2 * np.pi * frequency
    side = np.concatenate([[0.0], np.geomspace(1e-2, 10.0, 3 * per_decade + 1), 10.0 * 2.0 ** np.arange(1, 7)])
    edges = np.unique(np.concatenate([-side, side, [omega_load / speed]]))
    t, w = np.polynomial.legendre.leggauss(order)
    half = 0.5 * np.diff(edges)[:, None]
    beta = (0.5 * (edges[:-1] + edges[1:])[:, None] + half * t).ravel()
    weights = (half * w).ravel()
    omega = omega_load - beta * speed
    h = tg.coupling.strip_integral(ground, beta, omega, track.half_width, static_only=np.abs(beta) > 10.0)
    rail = _ballasted_rail_rows(track, beta, omega, h)
    ei, eta, top = track.rail_bending_stiffness, track.rail_loss_factor, edges[-1]
    # beyond +top omega < 0, beyond -top omega > 0
    tail = (1.0 / (ei * (1 - 1j * eta)) + 1.0 / (ei * (1 + 1j * eta))) / (3 * top**3)
    return (rail @ weights + tail) / (2 * np.pi)


def test_single_wheelset_on_a_layered_ground_against_its_closed_form(make_vehicle):
    """A type 5 vehicle at 30 m/s on the seed 000 track and its layered ground (2 m of 30 MPa over 360 MPa): the
    force on the rail is P = -r / (alpha_V + alpha_R + 1 / k_H) (docs/model.md, Wheel-rail interaction; r = 1,
    the wheelset at x = 0), with the vehicle's receptance alpha_V in closed form (body M on k* over the
    wheelset m: (k* - M W^2) / ((k* - M W^2)(k* - m W^2) - k*^2)), k_H from the Hertz law written out, and the
    moving rail receptance alpha_R from a wavenumber quadrature of this test's own (_moving_rail_receptance),
    not the track module's grids and rows. alpha_R is 4 % and 18 % of the sum at 10 and 40 Hz, 1 / k_H 0.14 %
    and 3 %.

    Tolerance: tgvkit's rail receptance is held within 2e-4 of independent quadratures
    (tests/test_trackgrid.py; the neglected tail of its grid is ~3e-5 of w(0)), measured here 1.3e-5 and
    6.2e-5 against this reference (itself converged to 6e-7), and the force takes |alpha_R / sum| of that
    (measured 5e-7 and 1.1e-5): 5e-5, which 2e-4 in the receptance at 40 Hz would still meet. Dropping the
    Hertz spring moves the force by 1.4e-3 and 3e-2, a factor 2 in alpha_V by 0.5.
    """
    veh = make_vehicle(5)
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    c = 30.0
    fe = np.array([10.0, 40.0])
    w = 2 * np.pi * fe
    kc = 1.0e6 + 1j * w * 1.0e4
    alpha_v = (kc - 5000.0 * w**2) / ((kc - 5000.0 * w**2) * (kc - 1000.0 * w**2) - kc**2)
    alpha_r = np.array([_moving_rail_receptance(track, ground, c, f) for f in fe])
    k_h = hertz_stiffness(9.80665 * 6000.0, veh.wheel_radius)
    expected = -1.0 / (alpha_v + alpha_r + 1.0 / k_h)
    got = tg.interaction.wheel_rail_forces(veh, track, ground, c, fe)
    np.testing.assert_allclose(got.values[:, 0], expected, rtol=5e-5)


def test_train_receptance_is_the_vehicles_receptance_without_jacobs_bogies(mk3):
    train = tg.Train((mk3, mk3), spacing=23.0)
    f = [2.0, 10.0]
    a = tg.interaction.train_receptance(train, f).values
    one = tg.vehicle.receptance(mk3, f).values
    np.testing.assert_allclose(a[:, :4, :4], one, rtol=1e-10)
    np.testing.assert_allclose(a[:, 4:, 4:], one, rtol=1e-10)
    assert np.abs(a[:, :4, 4:]).max() == 0.0
    # reciprocity
    np.testing.assert_allclose(a, np.swapaxes(a, 1, 2), rtol=1e-10, atol=1e-20)


@pytest.mark.parametrize("vehicle_type", [1, 2, 3])
def test_jacobs_bogie_is_one_bogie(make_vehicle, vehicle_type):
    """Two cars on a shared bogie: 6 wheelsets, and the rigid vertical translation of the reduced system
    carries the train's mass with the shared bogie and its wheelsets counted once (1e-12)."""
    car = make_vehicle(vehicle_type)
    train = tg.Train((car, car), articulated=True)
    assert train.number_of_wheelsets == 6
    mass, _, _, basis, _ = interaction._system(train)
    # every vertical degree of freedom 1, every pitch 0 (type III bogies ride on the body: no bounce dof)
    names = [n for v in train.vehicles for n in v.degrees_of_freedom]
    u = np.array([0.0 if "pitch" in n else 1.0 for n in names])
    z = np.linalg.lstsq(basis, u, rcond=None)[0]
    assert np.allclose(basis @ z, u)  # the translation satisfies the constraints
    expected = 2 * car.body_mass + 3 * car.bogie_mass + 6 * car.wheelset_mass
    assert u @ mass @ u == pytest.approx(expected, rel=1e-12)
    a = tg.interaction.train_receptance(train, [4.0]).values[0]
    np.testing.assert_allclose(a, a.T, rtol=1e-9, atol=1e-18)


def test_thalys_receptance():
    """The Thalys set (power cars and articulated trailers): reciprocal, and the cars on a shared bogie
    are coupled."""
    train = tg.database.train("Thalys")
    assert train.number_of_wheelsets == 26
    a = tg.interaction.train_receptance(train, [3.0]).values[0]
    assert a.shape == (26, 26)
    np.testing.assert_allclose(a, a.T, rtol=1e-9, atol=1e-18)
    # the two bodies on a shared bogie are coupled: a force on one car's free wheelset moves the next car's
    assert np.abs(a[5, 8]) > 1e-6 * np.abs(a[5, 5])


def test_train_receptance_is_the_reduced_full_system():
    # the receptance reduces each suspension element's rank-one stiffness once (_dynamic); the independent
    # route: the full K(Omega) of tgvkit.vehicle.suspension_stiffness minus Omega^2 M reduced by the null-space
    # basis at each frequency, T [N^T (K - Omega^2 M) N]^-1 T^T, for the articulated Thalys set (26 wheelsets,
    # 100 degrees of freedom tied to 72): the two sums round apart, and the solve amplifies it by the system's
    # condition (at 0.5 Hz the bodies' rigid modes against the primary suspensions): measured 2.8e-12 there,
    # 1e-16 of the largest entry elsewhere; 1e-10
    train = tg.database.train("Thalys")
    f = np.array([0.5, 3.0, 12.0, 80.0])
    got = tg.interaction.train_receptance(train, f).values
    mass, springs, t, basis, _ = tg.interaction._system(train)
    omega = 2 * np.pi * f
    k = tg.vehicle.suspension_stiffness(springs, mass.shape[0], omega) - omega[:, None, None] ** 2 * mass[None]
    reduced = np.einsum("ni,fnm,mj->fij", basis, k, basis, optimize=True)
    want = np.einsum("kn,fnm,lm->fkl", t, np.linalg.inv(reduced), t)
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12 * np.abs(want).max())


def test_rail_receptance_between_wheelsets(mk3):
    """Moving-frame rail receptance matrix of the Mk3's four wheelsets on the seed 000 track (rigid
    foundation, for speed): symmetric and Toeplitz-like (it depends on a_k - a_l only) for a
    stationary train; not symmetric for a moving one; the diagonal is the point receptance."""
    track = tg.examples.seed000_track()
    a0 = tg.interaction.rail_receptance(mk3, track, None, 0.0, [10.0, 50.0]).values
    np.testing.assert_allclose(a0, np.swapaxes(a0, 1, 2), rtol=1e-9)
    # wheelsets 1-2 and 3-4 are one wheelbase apart
    np.testing.assert_allclose(a0[:, 0, 1], a0[:, 2, 3], rtol=1e-9)
    # (the point receptance is exact on a rigid foundation, by residues; the moving-frame matrix comes from the
    # default wavenumber grid, whose neglected tail ~ 1/(EI beta^4) is 3e-5 of it: measured 4.4e-5)
    point = tg.track.receptance(track, None, [10.0, 50.0])["rail"].values[:, 0]
    np.testing.assert_allclose(a0[:, 0, 0], point, rtol=1e-4)
    a = tg.interaction.rail_receptance(mk3, track, None, 40.0, [10.0]).values[0]
    assert abs(a[0, 1] - a[1, 0]) > 1e-3 * abs(a[0, 1])


def test_far_apart_vehicles_do_not_interact(make_vehicle):
    # two single-axle vehicles 400 m apart on the seed 000 track (rigid foundation): each sees the forces
    # of the vehicle alone, with the phase of its position exp(i beta_r a): the rail couples them by
    # exp(-lambda 400 m) ~ 0; 1e-4, the difference of the default wavenumber grids for |x| <= 1 m and 400 m
    # (measured 2e-5)
    veh = single_axle(make_vehicle)
    track = tg.examples.seed000_track()
    fe = [5.0, 40.0]
    c = 25.0
    alone = tg.interaction.wheel_rail_forces(veh, track, None, c, fe).values[:, 0]
    pair = tg.interaction.wheel_rail_forces(tg.Train((veh, veh), spacing=400.0), track, None, c, fe)
    beta = 2 * np.pi * np.array(fe) / c
    np.testing.assert_allclose(pair.values[:, 0], alone, rtol=1e-4)
    np.testing.assert_allclose(pair.values[:, 1], alone * np.exp(1j * beta * -400.0), rtol=1e-4)


def test_bad_input(mk3):
    with pytest.raises(TypeError, match="train must be"):
        tg.interaction.wheel_rail_forces("Mk3", None, None, 10.0, [5.0])
    with pytest.raises(ValueError, match="speed must be > 0"):
        tg.interaction.wheel_rail_forces(mk3, None, None, 0.0, [5.0])
    with pytest.raises(ValueError, match="must not contain 0 Hz"):
        tg.interaction.wheel_rail_forces(mk3, None, None, 10.0, [0.0, 5.0])
    assert interaction is tg.interaction


def test_rail_receptance_from_a_kept_deflection():
    # a study keeps the rail deflections at the union of its trains' separations; the receptance taken from
    # them is the one computed for the train alone, and a deflection without a separation is refused
    coach = tg.database.vehicle("Mk3 coach")
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    fe = np.array([2.0, 10.0, 40.0])
    dx = tg.interaction.separations(coach)
    assert dx.size == 9 and np.allclose(dx, -dx[::-1])  # 0, 2.6, 13.4, 16, 18.6 m both ways
    table = tg.coupling.table_for(ground, *tg.interaction.table_coverage(coach, track, ground, 30.0, fe))
    alone = tg.interaction.rail_receptance(coach, track, ground, 30.0, fe, table=table)
    x = np.union1d(dx, [-7.0, 1.0, 33.0])
    kept = tg.track.moving_loads(track, ground, 30.0, fe, x=x, table=table)
    got = tg.interaction.rail_receptance(coach, track, ground, 30.0, fe, deflection=kept)
    np.testing.assert_allclose(got.values, alone.values, rtol=1e-12, atol=1e-12 * np.abs(alone.values).max())
    forces = tg.interaction.wheel_rail_forces(coach, track, ground, 30.0, fe, deflection=kept)
    np.testing.assert_allclose(
        forces.values, tg.interaction.wheel_rail_forces(coach, track, ground, 30.0, fe, table=table).values, rtol=1e-10
    )
    with pytest.raises(ValueError, match="no x at the separations"):
        tg.interaction.rail_receptance(coach, track, ground, 30.0, fe, deflection=kept.isel(x=slice(1, None)))
    with pytest.raises(ValueError, match="same excitation frequencies"):
        tg.interaction.rail_receptance(coach, track, ground, 30.0, fe[:2], deflection=kept)
    with pytest.raises(ValueError, match="same excitation frequencies"):  # as many, but half a hertz off
        tg.interaction.rail_receptance(coach, track, ground, 30.0, fe + 0.5, deflection=kept)
    with pytest.raises(ValueError, match="speed"):
        tg.interaction.rail_receptance(coach, track, ground, 31.0, fe, deflection=kept)


def test_an_articulated_junction_moves_as_one_bogie(make_vehicle):
    # two coaches on a shared bogie: the rear bogie of the first and the front bogie of the second are one body
    # and their wheelsets the same two wheelsets (6 in the train, not 8), so their responses are the same
    # numbers (to rounding, 1e-12), at frequencies where the two bodies move differently (the first leads)
    coach = make_vehicle(1)
    train = tg.Train((coach, coach), articulated=(True,))
    assert train.number_of_wheelsets == 6
    fe = [1.5, 3.0, 12.0]
    front, rear = (tg.interaction.vehicle_response(train, None, None, 30.0, fe, vehicle=i) for i in (0, 1))
    shared = front.sel(dof=["bogie2_bounce", "bogie2_pitch", "wheelset3", "wheelset4"]).values
    np.testing.assert_allclose(
        rear.sel(dof=["bogie1_bounce", "bogie1_pitch", "wheelset1", "wheelset2"]).values,
        shared,
        rtol=0,
        atol=1e-12 * np.abs(shared).max(),
    )
    assert np.abs(front.sel(dof="body_bounce") - rear.sel(dof="body_bounce")).max() > 1e-3
    # a junction of two vehicle types (a type 3, no secondary suspension and its wheelsets at other dofs,
    # behind the type 1): still the same two wheelsets
    other = make_vehicle(
        3, bogie_half_spacing=coach.bogie_half_spacing, wheelset_half_spacing=coach.wheelset_half_spacing
    )
    mixed = tg.Train((coach, other), articulated=(True,))
    first, second = (tg.interaction.vehicle_response(mixed, None, None, 30.0, fe, vehicle=i) for i in (0, 1))
    shared = first.sel(dof=["wheelset3", "wheelset4"]).values
    np.testing.assert_allclose(
        second.sel(dof=["wheelset1", "wheelset2"]).values, shared, rtol=0, atol=1e-12 * np.abs(shared).max()
    )
    with pytest.raises(ValueError, match=r"vehicle must index the train's vehicles \(0 \.\.\. 1\); got 2"):
        tg.interaction.vehicle_response(train, None, None, 30.0, fe, vehicle=2)
