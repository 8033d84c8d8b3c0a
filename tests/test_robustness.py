"""Regression tests of the robustness issue: each bad or edge input gives a clear error or a correct result."""

import dataclasses
import math
import re

import numpy as np
import pytest

import tgvkit as tg

TRACK = tg.examples.seed000_track()
GROUND = tg.examples.seed000_ground()
EI, M, K = 6.4e6, 60.0, 1e8


@pytest.mark.parametrize("eta", [0.0, 1e-4, 1e-2])
def test_undamped_track_receptance_is_the_exact_limit(eta):
    # rigid foundation, stationary load: by residues, exact for any loss factor (the wavenumber grid gave
    # 2.6e-8 + 0j for eta = 0, where the exact value is -(1 + i) / (4 EI kappa^3))
    track = tg.examples.winkler_track(K, EI, M, loss_factor=eta)
    w = 2 * np.pi * 400.0
    kappa = ((M * w * w - K * (1 + 1j * eta)) / EI + 0j) ** 0.25
    rec = tg.track.receptance(track, None, [0.0, 50.0, 400.0], x=[0.0, 1.0])
    assert rec.attrs["method"] == "residues"
    assert complex(rec["rail"].values[2, 0]) == pytest.approx(-(1 + 1j) / (4 * EI * kappa**3), rel=1e-12)
    # static: lambda / (2 K) (Krylov), real
    assert complex(rec["rail"].values[0, 0]) == pytest.approx((K / (4 * EI)) ** 0.25 / (2 * K), rel=1e-12)
    if eta >= 1e-2:
        # a fine midpoint sum of the same integral (step 2e-5 rad/m out to 200 rad/m: 10 points per peak
        # half-width at eta = 1e-2)
        h = 2e-5
        beta = (np.arange(int(200 / h)) + 0.5) * h
        direct = (1 / (EI * beta**4 - (M * w * w - K * (1 + 1j * eta)))).sum() * h / np.pi
        assert complex(rec["rail"].values[2, 0]) == pytest.approx(direct, rel=2e-4)


def test_table_never_extrapolates():
    table = tg.ground.tabulate(GROUND, wavenumber_range=(0.48, 1.05), max_phase_velocity=500.0)
    inside = table.lookup([0.7], [70.0])
    assert np.isfinite(inside).all()
    with pytest.raises(ValueError, match="covers wavenumbers"):
        table.lookup([5.0], [100.0])
    with pytest.raises(ValueError, match="phase velocities"):
        table.lookup([0.7], [0.7 * 900.0])


@pytest.mark.parametrize(
    "call",
    [
        lambda: tg.track.moving_load(TRACK, None, 10.0, load_frequency=[0.0, 10.0], x=[0.0]),
        lambda: tg.ground.strip_compliance(GROUND, [0.5], [5.0, 10.0], half_width=1.35),
        lambda: tg.track.ground_response(TRACK, GROUND, 20.0, load_frequency=[5.0, 10.0], offset=[5.0]),
    ],
)
def test_one_frequency_is_not_cut_from_a_list(call):
    with pytest.raises(ValueError, match="takes one value"):
        call()


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"dgamma": 0.0}, "dgamma"),
        ({"dgamma": -0.1}, "dgamma"),
        ({"n_gamma": 2.5}, "whole number"),
        ({"n_gamma": 0}, "n_gamma"),
    ],
)
def test_gamma_grid_arguments(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        tg.track.ground_response(TRACK, GROUND, 20.0, offset=[5.0], **kwargs)


def test_thin_layers_take_seconds_not_hours():
    # a 1 mm layer asked for steps of 5e-5 rad/m out to 12000 rad/m; 200 layers of 1 cm likewise. The layering
    # scale is floored at 0.25 m: a 1 mm layer of the top material changes nothing measurable (7e-4 here, the
    # quadrature's own difference between the two grounds)
    layer = GROUND.layers[0]
    thin = tg.Ground((dataclasses.replace(layer, thickness=0.001),) + GROUND.layers, GROUND.base)
    with_thin = tg.ground.strip_compliance(thin, [0.5, 2.0], 10.0, half_width=1.35).values
    without = tg.ground.strip_compliance(GROUND, [0.5, 2.0], 10.0, half_width=1.35).values
    np.testing.assert_allclose(with_thin, without, rtol=2e-3)
    many = tg.Ground(tuple(dataclasses.replace(layer, thickness=0.01) for _ in range(200)), GROUND.base)
    two_metres = tg.Ground((dataclasses.replace(layer, thickness=2.0),), GROUND.base)
    np.testing.assert_allclose(
        tg.ground.strip_compliance(many, [0.5], 10.0, half_width=1.35).values,
        tg.ground.strip_compliance(two_metres, [0.5], 10.0, half_width=1.35).values,
        rtol=2e-3,
    )


def test_a_strip_quadrature_that_would_run_for_hours_is_refused():
    soft = tg.Ground((tg.Layer(2.0, 300e6, 0.3, 2000, 1e-3), tg.Layer(2.0, 1e5, 0.3, 1800, 1e-3)), GROUND.base)
    with pytest.raises(ValueError, match="quadrature points per wavenumber"):
        tg.coupling.strip_quadrature(soft, np.array([0.01]), np.array([2 * np.pi * 100.0]), 1.35)


def test_strip_compliance_at_beta_zero():
    # finite and continuous at beta = 0 when omega != 0; infinite (refused) for a static line load
    values = tg.ground.strip_compliance(GROUND, [0.0, 1e-3], 10.0, half_width=1.35).values
    assert np.isfinite(values).all() and values[0] == pytest.approx(values[1], rel=1e-5)
    lateral = tg.ground.strip_compliance(GROUND, [0.0, 1e-3], 10.0, half_width=1.35, load="lateral").values
    assert np.isfinite(lateral).all() and lateral[0] == pytest.approx(lateral[1], rel=1e-4)
    with pytest.raises(ValueError, match="infinite"):
        tg.ground.strip_compliance(GROUND, [0.0], 0.0, half_width=1.35)


@pytest.mark.parametrize(
    "call, error, match",
    [
        (
            lambda: tg.spectra.displacement_spectra(
                tg.database.vehicle("Mk3 coach"), TRACK, GROUND, 25.0, [0.0], [10.0], [np.nan]
            ),
            ValueError,
            "finite",
        ),
        (lambda: tg.track.ground_response(TRACK, GROUND, 20.0, offset=[np.nan]), ValueError, "finite"),
        (lambda: tg.track.moving_load(TRACK, None, 10.0, x=[]), ValueError, "empty"),
        (lambda: tg.track.ground_response(TRACK, GROUND, 20.0, offset=[]), ValueError, "empty"),
        (
            lambda: tg.track.moving_load(TRACK, None, 10.0, x=[0.0], wavenumbers=(np.linspace(-1, 1, 11), 0.0)),
            ValueError,
            "step",
        ),
        (
            lambda: tg.track.moving_load(TRACK, GROUND, 10.0, x=[0.0], wavenumbers=(np.linspace(-1, 1, 11), 0.2)),
            ValueError,
            "beta = 0",
        ),
        (
            lambda: tg.track.moving_load(TRACK, None, 10.0, x=[0.0], wavenumbers=(np.array([np.nan, 0.1]), 0.1)),
            ValueError,
            "finite",
        ),
        (lambda: tg.track.moving_load(TRACK, None, "25", x=[0.0]), TypeError, "numbers"),
        (lambda: tg.track.dispersion(TRACK, GROUND, [10.0], n_wavenumbers=2), ValueError, "n_wavenumbers"),
        (lambda: tg.track.dispersion(TRACK, GROUND, [-10.0]), ValueError, "> 0"),
        (lambda: tg.spectra.third_octave_levels(-np.ones(10), np.arange(1.0, 11.0)), ValueError, ">= 0"),
        (lambda: tg.spectra.third_octave_levels(np.ones(10), np.arange(1.0, 11.0), reference=0), ValueError, "> 0"),
        (lambda: tg.spectra.third_octave_levels(np.ones(10), np.arange(0.0, 10.0)), ValueError, "> 0 Hz"),
        (lambda: tg.spectra.third_octave_levels(np.ones(0), np.ones(0)), ValueError, "empty"),
        (lambda: tg.spectra.third_octave_levels(np.ones(3), [10.0, 10.5, 11.0]), ValueError, "no one-third"),
        (lambda: tg.irregularity.psd("aar", [1e-300], track_class=4), ValueError, "overflows"),
        (
            lambda: tg.interaction.vehicle_response(
                tg.database.vehicle("Mk3 coach"), TRACK, None, 25.0, [10.0], vehicle=0.5
            ),
            TypeError,
            "whole number",
        ),
        (lambda: tg.Train((tg.database.vehicle("Mk3 coach"),), spacing="25"), TypeError, "spacing"),
        (
            lambda: tg.ground.flexibility(GROUND, np.linspace(-5, 5, 12000), np.linspace(-5, 5, 12000), 10.0),
            ValueError,
            "GiB",
        ),
        (lambda: tg.irregularity.profile("aar", 1e12, 1.0, seed=1, track_class=4), ValueError, "GiB"),
    ],
)
def test_clear_errors(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_third_octave_levels_of_silence_are_minus_infinity():
    levels = tg.spectra.third_octave_levels(np.zeros(10), np.arange(1.0, 11.0))
    assert np.isneginf(levels.values).all()


def test_massless_pitch_on_dampers_alone_has_modes():
    # a pitch inertia of 0 on a suspension of dampers alone (no springs) is a mechanism: it raised LinAlgError
    v = tg.database.vehicle("Mk3 coach")
    dampers = dataclasses.replace(
        v,
        body_pitch_inertia=0.0,
        bogie_pitch_inertia=0.0,
        primary=dataclasses.replace(v.primary, stiffness=0.0),
        secondary=dataclasses.replace(v.secondary, stiffness=0.0),
    )
    freq = tg.vehicle.natural_frequencies(dampers).values
    np.testing.assert_array_equal(freq, 0.0)  # no springs: every mode at 0 Hz
    massless = tg.vehicle.natural_frequencies(
        dataclasses.replace(v, body_pitch_inertia=0.0, bogie_pitch_inertia=0.0)
    ).values
    assert np.all(np.isfinite(massless)) and massless[0] == pytest.approx(
        tg.vehicle.natural_frequencies(v).values[0], rel=1e-9
    )  # the bounce mode keeps its frequency


def test_hysteretic_damping_at_rest_is_elastic_by_design():
    # documented in tgvkit.damping: sign(0) = 0, so speed 0 is the elastic static deflection and any speed > 0
    # the damped one; with a viscous track the two sides meet
    at_rest = complex(tg.track.moving_load(TRACK, None, 0.0, x=[0.0])["rail"].values[0])
    creeping = complex(tg.track.moving_load(TRACK, None, 1e-6, x=[0.0])["rail"].values[0])
    # against the closed form of a point load on a Winkler beam, w = Re[(k*)^(-3/4) (EI*)^(-1/4)] / (2 sqrt 2)
    # with the pad and the ballast in series (static: the sleeper is a node), elastic at rest and with
    # k* = k (1 + i eta), EI* = EI (1 + i eta_r) creeping (the halves beta > 0 and beta < 0 are conjugates, so
    # the deflection is the real part): 4.0616e-9 and 3.2529e-9 m/N, a ratio of 0.8009 (the ballast's loss
    # factor of 1); the quadrature agrees to 1.4e-5, 2e-4 allowed
    kp, kb, ei = TRACK.pad_stiffness, TRACK.ballast_stiffness, TRACK.rail_bending_stiffness

    def winkler(eta_p, eta_b, eta_r):
        k = 1 / (1 / (kp * (1 + 1j * eta_p)) + 1 / (kb * (1 + 1j * eta_b)))
        return (k**-0.75 * (ei * (1 + 1j * eta_r)) ** -0.25).real / (2 * math.sqrt(2))

    assert at_rest.real == pytest.approx(winkler(0.0, 0.0, 0.0), rel=2e-4)
    assert creeping.real == pytest.approx(
        winkler(TRACK.pad_loss_factor, TRACK.ballast_loss_factor, TRACK.rail_loss_factor), rel=2e-4
    )
    viscous = dataclasses.replace(TRACK, damping="viscous")
    a = complex(tg.track.moving_load(viscous, None, 0.0, x=[0.0])["rail"].values[0])
    b = complex(tg.track.moving_load(viscous, None, 1e-6, x=[0.0])["rail"].values[0])
    assert b == pytest.approx(a, rel=1e-6)


RIGID_BASE = tg.Ground((tg.Layer(2.0, 30e6, 0.3, 1800.0, 0.05),), "rigid")


@pytest.mark.parametrize(
    "call, error, fragment",
    [
        (lambda: tg.ground.default_grid(GROUND, 10.0, n=0), ValueError, "default_grid.n must be >= 2"),
        (lambda: tg.ground.default_grid(GROUND, np.nan), ValueError, "default_grid.frequency must be finite"),
        (lambda: tg.ground.default_grid(GROUND, 10.0, extent=0.0), ValueError, "default_grid.extent must be > 0"),
        (lambda: tg.ground.load_response(GROUND, 10.0, n=64, x=[], offset=[0.0]), ValueError, "x must not be empty"),
        (lambda: tg.ground.mode_count(GROUND, np.nan), ValueError, "must be finite and >= 0"),
        (lambda: tg.ground.mode_count(GROUND, -1.0), ValueError, "must be finite and >= 0"),
        (lambda: tg.ground.static_constants(GROUND, np.nan), ValueError, "omega must be finite"),
        (lambda: tg.coupling.strip_integral(GROUND, [0.0], 0.0, 1.35), ValueError, "is infinite"),
        (lambda: tg.coupling.strip_integral(GROUND, [0.5], 2 * np.pi * 10, 0.0), ValueError, "half_width must be > 0"),
        (lambda: tg.coupling.ground_transfer(GROUND, [0.0], 0.0, [5.0], half_width=1.35), ValueError, "is infinite"),
        (
            lambda: tg.coupling.ground_transfer(GROUND, [0.5], 62.8, [np.nan], half_width=1.35),
            ValueError,
            "offsets must be finite",
        ),
        (
            lambda: tg.coupling.ground_transfer(GROUND, [0.5], 62.8, [], half_width=1.35),
            ValueError,
            "offsets must not be empty",
        ),
        (lambda: tg.coupling.table_for(GROUND), ValueError, "needs at least one"),
        (lambda: tg.coupling.damped(None), TypeError, "ground must be a Ground"),
        (lambda: tg.track.wavenumber_receptance(TRACK, GROUND, [0.0], 0.0), ValueError, "is infinite"),
        (lambda: tg.track.wavenumber_ground_response(TRACK, None, [0.5], 62.8, [5.0]), ValueError, "needs a Ground"),
        (lambda: tg.track.table_coverage(TRACK, GROUND, "20"), TypeError, "must be numbers"),
        (lambda: tg.track.default_wavenumbers(TRACK, GROUND, x_extent=0.0), ValueError, "x_extent must be > 0"),
        (lambda: tg.track.default_wavenumbers(TRACK, GROUND, n_max=0), ValueError, "n_max must be >= 1"),
    ],
)
def test_working_functions_name_the_bad_argument(call, error, fragment):
    # each of these failed with a bare NumPy or Python error, or returned NaN or zeros (docs/validity.md,
    # the former Known gap "Unchecked arguments of the working functions")
    with pytest.raises(error, match=fragment):
        call()


def test_beta_zero_at_omega_zero_on_a_rigid_base_is_the_limit():
    # on a rigid base a static line load has a finite response: beta = 0 takes the stand-in 1e-4 rad/m, within
    # 1e-6 of beta -> 0 (the strip compliance at 1e-9 rad/m); the track on it is then finite too (it was a
    # LinAlgError from the NaN strip compliance)
    h0 = tg.coupling.strip_integral(RIGID_BASE, [0.0], 0.0, 1.35)[0]
    h1 = tg.coupling.strip_integral(RIGID_BASE, [1e-9], 0.0, 1.35)[0]
    assert h0 == pytest.approx(h1, rel=1e-6)
    w0 = tg.coupling.ground_transfer(RIGID_BASE, [0.0], 0.0, [0.0, 5.0], half_width=1.35)["w"][0]
    w1 = tg.coupling.ground_transfer(RIGID_BASE, [1e-9], 0.0, [0.0, 5.0], half_width=1.35)["w"][0]
    # (at 5 m the field is 1 % of the centre's and its quadrature noise, 4e-7 of the centre value at any beta
    # from 1e-3 to 1e-9 rad/m, is 5e-5 of it: the tolerance is taken on the largest value)
    np.testing.assert_allclose(w0, w1, rtol=1e-5, atol=1e-5 * np.abs(w1).max())
    rail = tg.track.wavenumber_receptance(TRACK, RIGID_BASE, [0.0, 1e-9], [0.0, 0.0])["rail"]
    assert np.isfinite(rail).all() and rail[0] == pytest.approx(rail[1], rel=1e-6)
    # and at omega != 0, beta = 0 is finite and continuous on a half-space as well (it was NaN)
    hs = tg.coupling.strip_integral(GROUND, [0.0, 1e-3], 2 * np.pi * 10, 1.35)
    assert np.isfinite(hs).all() and hs[0] == pytest.approx(hs[1], rel=1e-5)


@pytest.mark.parametrize("samples", [2, 3, 10])
def test_crossing_with_few_samples_steps_over_the_stop_band(samples):
    # with 2 or 3 samples the first bracket spans the free track's stop band (78-283 Hz for seed 000), where
    # its phase velocity is NaN and SciPy's root finder failed; the bracket is sampled again instead, and the
    # crossing is the one 400 samples find, to the tolerance (1e-9; measured 2e-10)
    coarse = tg.track.crossing(TRACK, GROUND, samples=samples)
    fine = tg.track.crossing(TRACK, GROUND)
    assert coarse["frequency"] == pytest.approx(fine["frequency"], rel=1e-8)
    assert coarse["speed"] == pytest.approx(fine["speed"], rel=1e-8)


VEHICLE = tg.database.vehicle("Mk3 coach")
AAR = {"model": "aar", "track_class": 4}


@pytest.mark.parametrize(
    "call, error, fragment",
    [
        (
            lambda: tg.spectra.doppler_wavenumber(0.0, 1.0, 0.0),
            ValueError,
            "doppler_wavenumber.c must be finite and > 0",
        ),
        (
            lambda: tg.spectra.transfer(TRACK, GROUND, [0.0], 0.0, [5.0]),
            ValueError,
            "line load on a half-space is infinite",
        ),
        (
            lambda: tg.spectra.transfer(TRACK, GROUND, [0.5, 0.0], [62.8, 0.0], [5.0]),
            ValueError,
            "line load on a half-space is infinite",
        ),
        (
            lambda: tg.spectra.load_spectrum(TRACK, None, 20.0, [1.0, 2.0], [5.0]),
            ValueError,
            "load_spectrum.load_frequency takes one value",
        ),
        (
            lambda: tg.spectra.load_spectrum(TRACK, None, 20.0, 0.0, [5.0], x=np.nan),
            ValueError,
            "load_spectrum.x must be a finite number",
        ),
        (lambda: tg.spectra.third_octave_bands(0.0, 100.0), ValueError, "third_octave_bands.low must be > 0"),
        (lambda: tg.spectra.third_octave_bands(np.nan, 100.0), ValueError, "third_octave_bands.low must be a finite"),
        (lambda: tg.spectra.third_octave_bands(1.0, np.nan), ValueError, "third_octave_bands.high must be a finite"),
        (lambda: tg.spectra.third_octave_bands(100.0, 1.0), ValueError, "third_octave_bands: low must be <= high"),
        (lambda: tg.indicators.band_edges(0.0, 10.0), ValueError, "band_edges.low must be > 0"),
        (
            lambda: tg.spectra.power_spectra(
                VEHICLE, TRACK, None, 25.0, [10.0], [5.0], irregularity=AAR, excitation_frequency=[10.0, 10.0]
            ),
            ValueError,
            "excitation_frequency must not repeat",
        ),
        (lambda: tg.vehicle.bogie_rows(VEHICLE, 2), ValueError, "bogie_rows.j must be 0"),
        (lambda: tg.vehicle.bogie_rows(VEHICLE, -1), ValueError, "bogie_rows.j must be 0"),
        (lambda: tg.vehicle.bogie_rows(VEHICLE, True), ValueError, "bogie_rows.j must be 0"),
        (
            lambda: tg.irregularity.wavenumber_psd("aar", [1e-300], track_class=4),
            ValueError,
            "wavenumber_psd: the 'aar' spectrum overflows at wavenumbers",
        ),
        (
            lambda: tg.irregularity.time_psd("aar", [1e-300], 25.0, track_class=4),
            ValueError,
            "time_psd: the 'aar' spectrum overflows at frequencies",
        ),
        (
            lambda: tg.irregularity.variance("aar", band=(1e-300, 1.0), track_class=4),
            ValueError,
            "variance: the 'aar' spectrum overflows",
        ),
        (
            lambda: tg.damping.modulus_factor(0.1, 1.0, model="viscous", reference_frequency=0.0),
            ValueError,
            "modulus_factor.reference_frequency must be > 0",
        ),
        (
            lambda: tg.damping.modulus_factor(-0.1, 1.0),
            ValueError,
            "modulus_factor.loss_factor must be finite and >= 0",
        ),
        (
            lambda: tg.damping.modulus_factor([0.1, np.nan], 1.0, model="viscous"),
            ValueError,
            "modulus_factor.loss_factor must be finite",
        ),
        (lambda: tg.Layer(2.0, 1e300, 0.3, 1e-300), ValueError, "youngs_modulus = 1e+300 Pa and density = 1e-300"),
        (lambda: tg.Layer(2.0, 1e-300, 0.3, 1e300), ValueError, "shear_wave_speed = 0.0"),
    ],
)
def test_spectra_vehicle_irregularity_damping_layer_name_the_bad_argument(call, error, fragment):
    # each of these divided by zero, overflowed to inf or NaN, returned nothing, or quietly used one value of
    # several (docs/validity.md, the former Known gap 4)
    with pytest.raises(error, match=re.escape(fragment)):
        call()


def test_transfer_at_beta_zero_is_evaluated_directly_and_continuous():
    # no ground table starts at k = 0 (table_for refused the rows): a row at beta = 0 is evaluated directly.
    # On a rigid base the static line load is finite (and within 1e-6 of beta = 1e-6 rad/m); on a half-space
    # at omega != 0 it is finite too; the other rows keep their tabulated values (to the table's 1e-3)
    for ground, omega in ((RIGID_BASE, 0.0), (GROUND, 2 * np.pi * 10)):
        mixed = tg.spectra.transfer(TRACK, ground, [0.0, 1e-6, 0.5], omega, [0.0, 5.0])
        near = tg.spectra.transfer(TRACK, ground, [1e-6, 0.5], omega, [0.0, 5.0])
        for name in ("rail", "interface", "w"):
            assert np.isfinite(mixed[name]).all()
            np.testing.assert_allclose(mixed[name][1:], near[name], rtol=1e-10)
            np.testing.assert_allclose(
                mixed[name][0], mixed[name][1], rtol=1e-4, atol=1e-4 * np.abs(mixed[name][:2]).max()
            )
    alone = tg.spectra.transfer(TRACK, RIGID_BASE, [0.0], 0.0, [0.0, 5.0])
    np.testing.assert_allclose(
        alone["w"], tg.spectra.transfer(TRACK, RIGID_BASE, [0.0, 0.5], 0.0, [0.0, 5.0])["w"][:1], rtol=1e-12
    )


def test_checked_values_are_unchanged():
    # the checks refuse only what was wrong: good values give what they gave
    assert tg.spectra.load_spectrum(TRACK, None, 20.0, [1.0], [5.0]).attrs["load_frequency"] == 1.0
    assert tg.spectra.third_octave_bands(1.0, 1.0)[0].tolist() == [1.0]
    assert tg.damping.modulus_factor(np.array([0.0, 0.1]), 2 * np.pi, model="viscous").tolist() == [1, 1 + 0.1j]
    assert tg.irregularity.wavenumber_psd("aar", [1.0], track_class=4).values[0] == pytest.approx(
        tg.irregularity.psd("aar", [1 / (2 * np.pi)], track_class=4).values[0] / (2 * np.pi), rel=1e-15
    )
    assert tg.vehicle.bogie_rows(VEHICLE, np.int64(1))[0].sum() == 1


def test_moving_load_phase_matrix_is_refused_before_allocation():
    # 1e8 positions by the default grid: 146 GiB, refused with the size (it was NumPy's MemoryError after the
    # track's receptance had been evaluated); a given grid is checked likewise
    with pytest.raises(ValueError, match="moving_load: the phase matrix of 100000000 positions x by .* GiB"):
        tg.track.moving_load(TRACK, None, 25.0, x=np.zeros(10**8))
    beta = (np.arange(-(2**20), 2**20) + 0.5) * 1e-3
    with pytest.raises(ValueError, match="moving_load: the phase matrix of 1000 positions x by 2097152"):
        tg.track.moving_load(TRACK, None, 25.0, x=np.linspace(-1.0, 1.0, 1000), wavenumbers=(beta, 1e-3))


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(x=[0.0], offset=[0.0]),
        dict(),
        dict(x=[0.0, 1.0], offset=[-1.0, 0.0]),
        dict(x=[0.0], offset=[0.0], source_depth=1.0, depth=1.0),
    ],
)
def test_receiver_under_a_point_load_is_refused(kwargs):
    # the 1/r field of a point load is infinite under it: it gave inf + NaN j (at the surface) or a
    # grid-dependent finite value (below it); freefield.transfer refuses the same case
    with pytest.raises(ValueError, match="load_response: a receiver at x = 0, offset = 0 .* point load is infinite"):
        tg.ground.load_response(GROUND, 0.0, n=64, **kwargs)


def test_point_load_off_its_own_position_is_finite():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tg.ground.GridWarning)
        below = tg.ground.load_response(GROUND, 0.0, n=64, x=[0.0], offset=[0.0], depth=1.0)["w"]
        beside = tg.ground.load_response(GROUND, 0.0, n=64, x=[0.0, 1.0], offset=[1.0])["w"]
    assert np.isfinite(below).all() and np.isfinite(beside).all()
