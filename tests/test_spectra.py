"""Doppler spectra of moving loads, the train's displacement and power spectra, third-octave levels."""

import dataclasses

import numpy as np
import pytest

import tgvkit as tg

EI, M, K = 1.26e7, 120.0, 3.5e8


def winkler():
    return tg.examples.winkler_track(K, EI, M)


def test_quasi_static_doppler_spectrum_of_a_winkler_beam():
    # a constant unit load at speed c over a Winkler beam: at x the rail spectrum is
    # exp(i beta x) / (c (EI beta^4 - m omega^2 + k)), beta = -omega / c (closed form, exact to 1e-9:
    # the track's own solve in wavenumber space)
    c, x = 30.0, 2.5
    f = np.array([-20.0, -3.0, 1.0, 7.5, 40.0])
    s = tg.spectra.load_spectrum(winkler(), None, c, 0.0, f, x=x)["rail"].values
    w = 2 * np.pi * f
    beta = -w / c
    exact = np.exp(1j * beta * x) / (c * (EI * beta**4 - M * w**2 + K))
    np.testing.assert_allclose(s, exact, rtol=1e-9)


def test_doppler_spectrum_of_a_moving_harmonic_load():
    """A 40 Hz unit load on the seed 000 track (rigid foundation): the half-power band of the rail
    spectrum at a fixed point is centred on the load frequency (0.1 Hz, two steps of the grid; the peak
    itself leans 0.15-0.75 Hz upward, as the receptance grows with frequency) and grows in proportion to
    the speed (the band is c / 2 pi times a band of wavenumbers; 10 %)."""
    track = tg.examples.seed000_track()
    f = np.arange(20.0, 60.0, 0.05)
    widths = []
    for c in (5.0, 15.0):
        a = np.abs(tg.spectra.load_spectrum(track, None, c, 40.0, f)["rail"].values)
        band = f[a**2 >= 0.5 * a.max() ** 2]
        assert abs(0.5 * (band.max() + band.min()) - 40.0) <= 0.1
        assert band.min() < f[np.argmax(a)] < band.max()
        widths.append(band.max() - band.min())
    assert widths[1] / widths[0] == pytest.approx(3.0, rel=0.1)


def test_displacement_spectra_of_the_mk3_coach(mk3):
    """The seed 000 example's pieces: the quasi-static spectrum is the sum of the four axle loads' Doppler
    spectra (1e-12), the dynamic part scales with the irregularity amplitude, and the ground spectrum at
    10 m is below the rail's."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    c = 25.0
    f = np.array([5.0, 20.0, 45.0])
    ds = tg.spectra.displacement_spectra(mk3, track, ground, c, [0.0, 50.0], f, [10.0], amplitude=1e-4)
    assert ds["w"].dims == ("excitation_frequency", "frequency", "offset") and ds["w"].attrs["units"] == "m s"
    one = tg.spectra.load_spectrum(track, ground, c, 0.0, f, [10.0])
    expected = (
        sum(p * np.exp(-1j * (-2 * np.pi * f / c) * a) for a, p in zip(mk3.wheelset_positions, mk3.wheelset_loads))
        * one["w"].values[:, 0]
    )
    np.testing.assert_allclose(ds["w"].values[0, :, 0], expected, rtol=1e-6)
    twice = tg.spectra.displacement_spectra(mk3, track, ground, c, [50.0], f, [10.0], amplitude=2e-4)
    np.testing.assert_allclose(twice["w"].values[0], 2 * ds["w"].values[1], rtol=1e-6)
    assert np.all(np.abs(ds["w"].values[0, :, 0]) < np.abs(ds["rail"].values[0]))


def test_displacement_spectra_of_a_single_wheelset_on_a_winkler_beam(make_vehicle):
    """Both parts of displacement_spectra against closed forms: a type 5 vehicle (body 5000 kg on 1e6 N/m and
    1e4 N s/m over a 1000 kg wheelset, at x = 0 at t = 0) at c = 30 m/s on a Winkler beam on a rigid foundation
    with a viscous pad, D(beta, omega) = EI beta^4 - M omega^2 + K + i C omega, observed at x0 = 2.5 m.

    Doppler relation (docs/model.md, Conventions; spectra.py): a load P exp(i W t) at x = c t loads the beam with
    the transform int int P exp(i W t) delta(x - c t) exp(-i (b x + w t)) dx dt = 2 pi P delta(W - b c - w), so
    the beam's transform is 2 pi P delta(w - W + b c) / D(b, w), and at the fixed point x0

        W(x0, w) = (1 / 2 pi) int 2 pi P delta(c (b - beta)) exp(i b x0) / D(b, w) db
                 = P exp(i beta x0) / (c D(beta, w)),   beta = (W - w) / c.

    Quasi-static part (W = 0): P = the axle load g (5000 + 1000) kg, beta = -w / c. Dynamic part: P = amplitude
    times the wheel-rail force per unit irregularity, F = -r / (alpha_V + alpha_R + 1 / k_H) (r = 1), with
    alpha_V the two-mass closed form, k_H = (3 / G)(P0 / 2)^(1/3), G = 3.86e-8 R^-0.115, and alpha_R the moving
    harmonic load's w(0) = (1 / 2 pi) int db / D(b, W - b c): D is a quartic in b with no real root here
    (below the cut-on and the critical speed; the dashpot keeps it off the axis), so by residues in the upper
    half plane alpha_R = i sum 1 / D'(b_p).

    Tolerances: the quasi-static part is the beam's own solve at the Doppler rows (measured 3.5e-12): 1e-9. The
    dynamic part carries the rail receptance of the track's wavenumber grid, whose neglected tail ~1/(EI b^4) is
    3.3e-5 ... 3.7e-5 of w(0) (measured), into the force by |alpha_R / sum| (0.001, 0.18 and 2.6 at 5, 40 and
    110 Hz, near the wheel's resonance on the beam): measured 5e-8, 6.6e-6 and 8.5e-5; 2e-4.
    """
    damping = 4.0e4  # N s/m2, about 10 % of critical for the rail on K
    track = dataclasses.replace(winkler(), pad_damping=damping)
    veh = make_vehicle(5)
    c, x0, amp = 30.0, 2.5, 1e-4
    fe = np.array([5.0, 40.0, 110.0])
    f = np.array([-20.0, 3.0, 7.5, 33.0, 55.0, 120.0])
    big_w, w = 2 * np.pi * fe, 2 * np.pi * f

    def d(beta, omega):
        return EI * beta**4 - M * omega**2 + K + 1j * damping * omega

    alpha_r = []
    for wl in big_w:
        # D(b, W - b c) = EI b^4 - M c^2 b^2 + (2 M W c - i C c) b + K - M W^2 + i C W
        poly = [EI, 0.0, -M * c**2, 2 * M * wl * c - 1j * damping * c, K - M * wl**2 + 1j * damping * wl]
        roots = np.roots(poly)
        assert np.all(np.abs(roots.imag) > 1.0)  # well off the real axis
        alpha_r.append(1j * np.sum(1.0 / np.polyval(np.polyder(poly), roots[roots.imag > 0])))
    kc = 1.0e6 + 1j * big_w * 1.0e4
    alpha_v = (kc - 5000.0 * big_w**2) / ((kc - 5000.0 * big_w**2) * (kc - 1000.0 * big_w**2) - kc**2)
    axle_load = 9.80665 * 6000.0
    k_h = 3.0 / (3.86e-8 * veh.wheel_radius**-0.115) * (axle_load / 2.0) ** (1.0 / 3.0)
    force = -1.0 / (alpha_v + np.array(alpha_r) + 1.0 / k_h)

    ds = tg.spectra.displacement_spectra(
        veh, track, None, c, np.concatenate([[0.0], fe]), f, [0.0], x=x0, amplitude=amp
    )
    beta = -w / c
    np.testing.assert_allclose(ds["rail"].values[0], axle_load * np.exp(1j * beta * x0) / (c * d(beta, w)), rtol=1e-9)
    for row, wl, p in zip(ds["rail"].values[1:], big_w, force):
        beta = (wl - w) / c
        np.testing.assert_allclose(row, amp * p * np.exp(1j * beta * x0) / (c * d(beta, w)), rtol=2e-4)


def test_third_octave_levels_of_a_flat_psd():
    # a flat velocity PSD S over a band [f1, f2] gives 10 log10(S (f2 - f1) / v_ref^2): bands 1-100 Hz
    centre, lo, hi = tg.spectra.third_octave_bands(1.0, 100.0)
    np.testing.assert_allclose(centre[[0, 10, 20]], [1.0, 10.0, 100.0], rtol=1e-12)
    f = np.linspace(0.5, 120.0, 5000)
    psd = np.full(f.size, 1e-12)
    lv = tg.spectra.third_octave_levels(psd, f)
    band = lv["band"].values
    assert band[0] == pytest.approx(0.631, rel=1e-3) and band[-1] == pytest.approx(100.0)  # bands inside 0.5-120
    width = band * (10**0.05 - 10**-0.05)
    np.testing.assert_allclose(lv.values, 10 * np.log10(1e-12 * width / 1e-18), rtol=1e-10)
    assert lv.attrs["reference_velocity"] == 1e-9


def midpoint_cells(beta):
    """The wavenumber width each excitation stands for, as power_spectra's docstring states it: cells between
    the midpoints of neighbours, the first from half a spacing below (not below 0), the last to half a
    spacing above; a single excitation at beta stands for [0, 2 beta]."""
    if beta.size == 1:
        return np.array([2 * beta[0]])
    mid = 0.5 * (beta[1:] + beta[:-1])
    edges = np.concatenate(
        [[max(beta[0] - 0.5 * (beta[1] - beta[0]), 0.0)], mid, [beta[-1] + 0.5 * (beta[-1] - beta[-2])]]
    )
    return np.diff(edges)


@pytest.mark.parametrize("fe", [[10.0, 20.0], [15.0], [4.0, 10.0, 20.0]])
def test_power_spectra_follow_equation_11(mk3, fe):
    """Seed 000 eq. (11) on one, two and three (unequally spaced) excitation frequencies: the one-sided
    spectrum is twice the quasi-static |S(f; 0)|^2 plus, per excitation, (|S(f; W)|^2 + |S(-f; W)|^2) / 2
    times the profile PSD per rad/m and the wavenumber width it stands for (1e-10); eqs. (12)-(13) for
    velocity and acceleration; the PSD is the spectrum over the pass-by time."""
    track = tg.examples.seed000_track()
    c, f = 30.0, np.array([8.0, 20.0])
    fe = np.array(fe)
    irr = {"model": "aar", "track_class": 5}
    ps = tg.spectra.power_spectra(mk3, track, None, c, f, [0.0], irregularity=irr, excitation_frequency=fe)
    s = tg.spectra.displacement_spectra(
        mk3, track, None, c, np.concatenate([[0.0], fe]), np.concatenate([f, -f]), [0.0], amplitude=1.0
    )["rail"].values
    beta = 2 * np.pi * fe / c
    dbeta = midpoint_cells(beta)
    s_r = tg.irregularity.wavenumber_psd("aar", beta, track_class=5).values
    expected = 2 * np.abs(s[0, :2]) ** 2 + 2 * sum(
        0.5 * (np.abs(s[k + 1, :2]) ** 2 + np.abs(s[k + 1, 2:]) ** 2) * s_r[k] * dbeta[k] for k in range(fe.size)
    )
    np.testing.assert_allclose(ps["rail_displacement"].values, expected, rtol=1e-10)
    w2 = (2 * np.pi * f) ** 2
    np.testing.assert_allclose(ps["rail_velocity"].values, w2 * expected, rtol=1e-12)
    np.testing.assert_allclose(ps["rail_acceleration"].values, w2**2 * expected, rtol=1e-12)
    t_pass = np.ptp(mk3.wheelset_positions) / c
    np.testing.assert_allclose(ps["rail_velocity_psd"].values, w2 * expected / t_pass, rtol=1e-12)
    assert ps["rail_quasi_static_displacement"].values == pytest.approx(2 * np.abs(s[0, :2]) ** 2, rel=1e-12)
    # the ground's outputs say they are the ground's
    for name in ("u", "v", "w"):
        assert ps[f"{name}_displacement"].attrs["long_name"].startswith(f"ground {name}")
    assert ps["rail_displacement"].attrs["long_name"].startswith("rail")


# the dynamic part's moving loads (not asserted here) warn of a capped beta grid on this fine frequency grid
@pytest.mark.filterwarnings("ignore::tgvkit.ground.GridWarning")
def test_quasi_static_energy_spectrum_against_parseval():
    """Parseval for the quasi-static part: the integral over f > 0 of the one-sided energy spectrum of the
    rail (2 |S(f; 0)|^2 [m2 s2], whose integral the docstring states is int w^2 dt) against int w(t)^2 dt of
    the pass-by deflection at a fixed point, w(t) = P w_1(x0 - c t), built here from tg.track.moving_load's
    profile w_1(x) of one unit load (the moving frame, in space: int w^2 dt = (P^2 / c) int w_1^2 dx). One
    wheelset, the quarter car's weight P, at 30 m/s over the undamped Winkler beam on a rigid foundation.
    The f sum: midpoints of 0.05 Hz to 200 Hz (the spectrum is a few Hz wide about 11 Hz, c times the beam's
    wavenumber (k / EI)^(1/4) / 2 pi, and falls as f^-8 beyond: 1e-10 of its peak at 200 Hz); the x sum:
    midpoints of 5 mm over +-10 m (16 of the beam's lengths (4 EI / k)^(1/4) = 0.61 m). Measured 2e-8;
    1e-5 allowed (the spectrum not doubled, one-sided, is 50 % off, a missing 1 / c a factor 900)."""
    track = winkler()
    train = tg.Train((tg.database.vehicle("Quarter car 1 (Brussels tram)"),))
    assert train.wheelset_loads.size == 1
    c, df, dx = 30.0, 0.05, 0.005
    f = (np.arange(4000) + 0.5) * df
    ps = tg.spectra.power_spectra(
        train,
        track,
        None,
        c,
        f,
        [0.0],
        irregularity={"model": "aar", "track_class": 5},
        excitation_frequency=[10.0],
        pass_by_time=1.0,
    )
    energy = ps["rail_quasi_static_displacement"].values.sum() * df
    x = (np.arange(-2000, 2000) + 0.5) * dx
    w1 = tg.track.moving_load(track, None, c, x=x)["rail"].values
    expected = train.wheelset_loads[0] ** 2 / c * np.sum(np.abs(w1) ** 2) * dx
    assert energy == pytest.approx(expected, rel=1e-5)


def test_pass_by_spectrum_of_axle_loads(mk3):
    """Seed 001 eqs. (7)-(11) on a Winkler track: the single wheelset's spectrum is P / (c (EI b^4 - m w^2 + k))
    at b = w / c (1e-9); a bogie's two axles cancel at the odd multiples of half the axle passing
    frequency (1e-9 of the single wheelset's), and the passing frequencies are v / L."""
    c = 250 / 3.6
    fa = c / (2 * mk3.wheelset_half_spacing)
    f = np.array([0.5 * fa, 1.5 * fa, 7.0])
    ds = tg.spectra.pass_by_spectrum(mk3, winkler(), None, c, f)
    w = 2 * np.pi * f
    p = mk3.wheelset_loads[0]
    np.testing.assert_allclose(ds["wheelset"].values, p / (c * np.abs(EI * (w / c) ** 4 - M * w**2 + K)), rtol=1e-9)
    assert np.all(ds["bogie"].values[:2] < 1e-9 * ds["wheelset"].values[:2])
    assert ds.attrs["axle_passing_frequency"] == pytest.approx(fa)
    assert ds.attrs["bogie_passing_frequency"] == pytest.approx(c / (2 * mk3.bogie_half_spacing))
    train = tg.Train((mk3, mk3), spacing=23.0)
    assert tg.spectra.passing_frequencies(train, c)["car"] == pytest.approx(c / 23.0)


def test_power_spectra_in_blocks_of_frequencies(mk3, monkeypatch):
    """power_spectra computes its unit spectra in blocks of spectral frequencies (each with its -f, on one
    table per depth and one set of wheel-rail forces), so that one block's transfer is in memory at a time:
    blocks of two frequencies give the numbers of one displacement_spectra call over all of them, on the
    surface and 1.5 m down (measured: identical; asserted 1e-9, as the rows skipped for a negligible force on
    the ground are chosen per block), and build one table per depth."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    c, f, fe = 25.0, np.array([5.0, 10.0, 20.0, 40.0, 63.0]), np.array([2.0, 8.0, 20.0])
    ys = np.arange(16) * 0.5
    irr = {"model": "fra", "roughness": "low"}
    builds = []
    tabulate = tg.coupling.tabulate
    monkeypatch.setattr(tg.coupling.tables, "tabulate", lambda *a, **k: builds.append(1) or tabulate(*a, **k))
    for depth in (0.0, 1.5):
        with monkeypatch.context() as m:
            # two frequencies (and their -f) a block: three blocks
            m.setattr(tg.constants, "SPECTRUM_BLOCK_BYTES", 2 * 2 * 4 * ys.size * 3 * 16)
            builds.clear()
            blocks = tg.spectra.power_spectra(
                mk3, track, ground, c, f, ys, irregularity=irr, excitation_frequency=fe, depth=depth
            )
            assert len(builds) == (1 if depth == 0 else 2)
        unit = tg.spectra.displacement_spectra(
            mk3, track, ground, c, np.concatenate([[0.0], fe]), np.concatenate([f, -f]), ys, depth=depth, amplitude=1.0
        )
        one = tg.spectra.power_spectra(
            mk3, track, ground, c, f, ys, irregularity=irr, excitation_frequency=fe, depth=depth, unit_spectra=unit
        )
        for name, value in one.data_vars.items():
            np.testing.assert_allclose(
                blocks[name].values,
                value.values,
                rtol=1e-9,
                atol=1e-9 * np.abs(value.values).max(),
                err_msg=f"{name} at {depth} m",
            )
        assert blocks["w_velocity"].attrs == one["w_velocity"].attrs
        np.testing.assert_array_equal(blocks["offset"].values, ys)


def test_passing_frequencies_of_a_mixed_train_follow_its_leading_vehicle(mk3, make_vehicle):
    # [Kouroussis2014] eqs. 9-11 with the leading vehicle's geometry (the docstring): f = v / L, L_a = 2 a,
    # L_b = 2 b of the first vehicle, L_c the first spacing; a trailing coach of other dimensions changes nothing
    c = 200 / 3.6
    other = make_vehicle(1, wheelset_half_spacing=1.5, bogie_half_spacing=7.0)
    got = tg.spectra.passing_frequencies(tg.Train((mk3, other), spacing=23.0), c)
    assert got["axle"] == pytest.approx(c / (2 * mk3.wheelset_half_spacing), rel=1e-12)
    assert got["bogie"] == pytest.approx(c / (2 * mk3.bogie_half_spacing), rel=1e-12)
    assert got["car"] == pytest.approx(c / 23.0, rel=1e-12)
    assert tg.spectra.passing_frequencies(tg.Train((other, mk3), spacing=23.0), c)["axle"] == pytest.approx(
        c / 3.0, rel=1e-12
    )


def test_the_car_lattice_of_an_articulated_train_is_its_central_cars(mk3, make_vehicle):
    # [Kouroussis2014] Fig. 11 (seed 001): the Thalys set's L_c = L_b = 18.70 m (Jacobs bogies), while its leading
    # traction car has L_b = 14.0 m and stands 22.62 m from the next centre. The axle sequence repeats at 18.70 m:
    # its axle sum (the mean of |sum_l exp(-2 pi i n a_l / L)| / N over n = 1 ... 10, computed here directly)
    # 0.354 there against 0.124 at 22.62 m; passing_frequencies keeps the leading car's entries and adds the
    # lattice
    c = 250 / 3.6
    thalys = tg.database.train("Thalys")
    table = tg.spectra.car_lattices(thalys)
    assert list(table.index) == ["Thalys traction car", "Thalys side car", "Thalys central car"]
    assert table["cars"].tolist() == [2, 2, 6]
    np.testing.assert_allclose(table["car_length"], [22.62, (22.62 + 18.7) / 2, 18.7], rtol=1e-12)
    np.testing.assert_allclose(table["bogie_spacing"], [14.0, 18.7, 18.7], rtol=1e-12)
    a = thalys.wheelset_positions
    n = np.arange(1, 11)
    for length, row in zip(table["car_length"], table["axle_sum"]):
        direct = np.mean([abs(np.sum(np.exp(-2j * np.pi * k * a / length))) for k in n]) / a.size
        assert row == pytest.approx(direct, rel=1e-12)
    assert table.loc["Thalys central car", "axle_sum"] > 2.5 * table.loc["Thalys traction car", "axle_sum"]
    got = tg.spectra.passing_frequencies(thalys, c)
    assert got["car_lattice"] == pytest.approx(c / 18.7, rel=1e-12)
    assert got["car"] == pytest.approx(c / 22.62, rel=1e-12) and got["bogie"] == pytest.approx(c / 14.0, rel=1e-12)
    # a train of equal coaches: the lattice is their spacing; a single vehicle's car is its wheelset span plus
    # one wheelbase (the docstring's), a two-axle vehicle's twice its axle spacing, a single wheelset has none
    three = tg.spectra.passing_frequencies(tg.Train((mk3, mk3, mk3), spacing=23.0), c)
    assert three["car_lattice"] == pytest.approx(c / 23.0, rel=1e-12) == three["car"]
    span = 2 * (mk3.bogie_half_spacing + mk3.wheelset_half_spacing)
    single = tg.spectra.passing_frequencies(mk3, c)
    assert single["car"] == pytest.approx(c / (span + 2 * mk3.wheelset_half_spacing), rel=1e-12)
    assert "car_lattice" not in single
    two_axle = make_vehicle(4, wheelset_half_spacing=2.5)
    assert tg.spectra.passing_frequencies(two_axle, c)["car"] == pytest.approx(c / 10.0, rel=1e-12)
    assert "car" not in tg.spectra.passing_frequencies(make_vehicle(5), c)


def test_a_load_at_rest_and_a_zero_frequency_are_refused_by_name(mk3):
    # beta = (Omega - omega) / c has no value at c = 0; the Doppler spectra are per unit frequency, at f != 0
    with pytest.raises(ValueError, match="doppler_wavenumber.c must be finite and > 0"):
        tg.spectra.doppler_wavenumber(10.0, [5.0], 0.0)
    with pytest.raises(ValueError, match="frequency"):
        tg.spectra.displacement_spectra(mk3, winkler(), None, 50.0, [0.0], [0.0, 5.0], [0.0])


def test_load_spectrum_interface_at_the_quasi_static_limit():
    # a unit load at 0.01 Hz heard at its own frequency (beta at the stand-in 1e-4 rad/m, omega = 0.063 rad/s)
    # on a layer over a rigid base: the track passes the whole load to the ground, so c W_interface e^{-i beta x}
    # is the ground's strip compliance (tg.coupling.strip_compliance; measured 9e-6: 1e-4) and the rail lies
    # the pad and the ballast in series above it, 1/k_p* + 1/k_b* with the hysteretic k* = k (1 + i eta)
    # (measured 5e-8, the inertia (omega^2 m / k ~ 1e-8) and the bending at the stand-in: 1e-6)
    track = tg.examples.seed000_track()
    ground = tg.Ground((tg.Layer(2.0, 30e6, 0.3, 1800.0, 0.05),), "rigid")
    c, f, x = 40.0, 0.01, 3.0
    ds = tg.spectra.load_spectrum(track, ground, c, f, [f], x=x, method="direct")
    beta = tg.constants.DOPPLER_STAND_IN
    unweight = c * np.exp(-1j * beta * x)
    rail, interface = ds["rail"].values[0] * unweight, ds["interface"].values[0] * unweight
    series = 1 / (track.pad_stiffness * (1 + 1j * track.pad_loss_factor)) + 1 / (
        track.ballast_stiffness * (1 + 1j * track.ballast_loss_factor)
    )
    assert rail - interface == pytest.approx(series, rel=1e-6)
    strip = complex(tg.coupling.strip_compliance(ground, [beta], 2 * np.pi * f, half_width=1.35).values.ravel()[0])
    assert interface == pytest.approx(strip, rel=1e-4)


def test_pass_by_spectrum_groups_of_a_mixed_train(mk3, make_vehicle):
    # [Kouroussis2014] eqs. 7-11 on a Winkler track: each group's spectrum is
    # |sum_l P_l exp(-i beta a_l)| / (c |EI beta^4 - m omega^2 + k|), beta = -omega / c, over the group's
    # wheelsets: the whole train; the leading vehicle's (here a one-wheelset vehicle, so also its first
    # wheelset and its "bogie"); closed form to 1e-9 as in test_pass_by_spectrum_of_axle_loads
    lead = make_vehicle(5)
    train = tg.Train((lead, mk3), spacing=15.0)
    c = 120 / 3.6
    f = np.array([0.7, 3.0, 11.0])
    ds = tg.spectra.pass_by_spectrum(train, winkler(), None, c, f)
    w = 2 * np.pi * f
    beta = -w / c
    receptance = 1 / (c * np.abs(EI * beta**4 - M * w**2 + K))
    a, p = train.wheelset_positions, train.wheelset_loads

    def closed(idx):
        return np.abs(np.exp(-1j * np.outer(beta, a[idx])) @ p[idx]) * receptance

    np.testing.assert_allclose(ds["train"].values, closed(slice(None)), rtol=1e-9)
    for name in ("wheelset", "bogie", "vehicle"):
        np.testing.assert_allclose(ds[name].values, closed([0]), rtol=1e-9)
    assert p[0] != p[1]  # the groups are told apart by their loads


def test_displacement_spectra_take_given_transfers(mk3):
    # the Doppler rows' transfers, when given (tgvkit.study reuses them), give the numbers of the plain call
    c, fe, f, ys = 30.0, np.array([0.0, 12.0]), np.array([4.0, -9.0]), [0.0, 6.0]
    plain = tg.spectra.displacement_spectra(mk3, winkler(), None, c, fe, f, ys)
    beta = tg.spectra.doppler_wavenumber(2 * np.pi * fe[:, None], 2 * np.pi * f[None, :], c)
    omega = np.broadcast_to(2 * np.pi * f[None, :], beta.shape)
    rows = tg.spectra.transfer(winkler(), None, beta.ravel(), omega.ravel(), ys)
    given = tg.spectra.displacement_spectra(mk3, winkler(), None, c, fe, f, ys, transfers=rows)
    for name in ("rail", "interface", "w"):
        np.testing.assert_allclose(given[name].values, plain[name].values, rtol=1e-12)
