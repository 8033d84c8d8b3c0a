"""Critical speed by both definitions, against TrainCritSpeed's published values, and the coupled physics."""

import dataclasses
import math
import warnings

import numpy as np
import pytest
import scipy.optimize

import tgvkit as tg
from tgvkit import coupling
from tgvkit import track as tt

TRACK = tg.examples.traincritspeed_track()


def soft_top(loss_factor):
    """TrainCritSpeed's soil with a 15 MPa top layer."""
    g = tg.examples.traincritspeed_ground(loss_factor)
    return dataclasses.replace(g, layers=(tg.Layer(2.0, 15e6, 0.35, 2000.0, loss_factor),) + g.layers[1:])


@pytest.mark.parametrize(
    "ground, published",
    [(tg.examples.traincritspeed_ground(), 78.22), (tg.examples.traincritspeed_half_space(), 69.69)],
)
def test_crossing_reproduces_traincritspeed(ground, published):
    # TrainCritSpeed prints 78.22 m/s for its README case (78.2246 in its test) and gives 69.69 m/s for the
    # 30 MPa half-space; it models the ballast as a rod whose low-frequency limit is tgvkit's consistent mass
    ds = tg.track.critical_speed(TRACK, ground, definition="crossing")
    assert float(ds["critical_speed"]) == pytest.approx(published, rel=1e-3)
    assert ds.attrs["definition"] == "crossing"
    assert ds["critical_speed"].attrs["units"] == "m s-1"
    c, f, k = (float(ds[v]) for v in ("critical_speed", "frequency", "wavenumber"))
    assert k == pytest.approx(2 * np.pi * f / c, rel=1e-12)
    # at the crossing the free track and the ground's fundamental mode have the same phase velocity, to 1e-4
    track_c = 2 * np.pi * f / tg.track.free_wavenumbers(TRACK, [f], foundation="free")[0, 0]
    ground_c = tg.ground.phase_velocities(ground, [f], 1)[0, 0]
    assert track_c == pytest.approx(c, rel=1e-6)
    assert ground_c == pytest.approx(c, rel=1e-4)


def _closed_form_free_track_speed(track, frequency):
    """Phase velocity [m/s] of the free ballasted track (docs/model.md: rail on pads on sleepers on a ballast bar
    with consistent mass m_B/3, m_B/6, nothing under it, undamped), by eliminating the interface and then the
    sleeper (Schur complements) rather than tgvkit's determinant polynomial: EI beta^4 = m_R w^2 - k_p + k_p^2 / D_S."""
    w2 = (2 * np.pi * frequency) ** 2
    k_p, k_b, m_b = track.pad_stiffness, track.ballast_stiffness, track.ballast_mass
    interface = k_b - m_b * w2 / 3  # the free interface's diagonal (1/H = 0)
    sleeper = k_p - track.sleeper_mass * w2 + k_b - m_b * w2 / 3 - (k_b + m_b * w2 / 6) ** 2 / interface
    x = (track.rail_mass * w2 - k_p + k_p**2 / sleeper) / track.rail_bending_stiffness
    return 2 * np.pi * frequency / x**0.25 if x > 0 else np.nan


@pytest.mark.parametrize(
    "ground",
    [tg.examples.traincritspeed_ground(), tg.examples.traincritspeed_half_space()],
    ids=["layered", "half-space"],
)
def test_crossing_against_a_closed_form_track_and_disba(ground):
    # the crossing found here from other routes: the free track's phase velocity in closed form (above) and the
    # ground's fundamental Rayleigh mode from disba (km, km/s, g/cm3; a half-space as disba's last layer), their
    # difference's root by brentq in 2-30 Hz (the track starts at 0 m/s, below the ground's ~70-110 m/s, and
    # passes it near 8-10 Hz)
    disba = pytest.importorskip("disba")
    layers = ground.layers + (ground.base,)
    model = np.array(
        [
            [
                layer.thickness / 1e3 if np.isfinite(layer.thickness) else 1.0,
                layer.compression_wave_speed / 1e3,
                layer.shear_wave_speed / 1e3,
                layer.density / 1e3,
            ]
            for layer in layers
        ]
    ).T
    pd = disba.PhaseDispersion(*model)

    def rayleigh(f):
        return float(pd(np.array([1 / f]), mode=0, wave="rayleigh").velocity[0]) * 1e3

    f = scipy.optimize.brentq(
        lambda f: _closed_form_free_track_speed(TRACK, f) - rayleigh(f), 2.0, 30.0, xtol=1e-10, rtol=1e-12
    )
    c = _closed_form_free_track_speed(TRACK, f)
    k = 2 * np.pi * f / c
    ds = tg.track.critical_speed(TRACK, ground, definition="crossing")
    found = tg.track.crossing(TRACK, ground)
    # disba stops its bisection at a relative 1e-6 in c (tests/test_dispersion.py); at the crossing the two
    # curves' slopes differ by about 4.4 m/s per Hz (layered; more on the half-space), so 1e-6 of 78 m/s moves the
    # root by 2e-5 Hz, 2e-6 of f; the closed-form track agrees with tgvkit's to 1e-13. Measured: f 1.2e-6,
    # c 6e-7, k 6e-7 (layered), 2.5e-7, 1.2e-7, 1.2e-7 (half-space); 1e-5 leaves five times the bound
    for result in (
        {
            name: float(ds[key])
            for name, key in (("speed", "critical_speed"), ("frequency", "frequency"), ("wavenumber", "wavenumber"))
        },
        found,
    ):
        assert result["frequency"] == pytest.approx(f, rel=1e-5)
        assert result["speed"] == pytest.approx(c, rel=1e-5)
        assert result["wavenumber"] == pytest.approx(k, rel=1e-5)


def test_free_track_goes_to_zero_speed_at_zero_frequency():
    # EI beta^4 = m_total omega^2 at low frequency: c = (EI / m_total)^(1/4) sqrt(omega); TrainCritSpeed's test
    # value at omega = 0.1 rad/s is 3.1244 m/s
    f = 0.1 / (2 * np.pi)
    beta = tg.track.free_wavenumbers(TRACK, [f], foundation="free")[0, 0]
    assert 0.1 / beta == pytest.approx(3.1244, abs=5e-5)
    rigid = tg.track.free_wavenumbers(TRACK, [1.0, 10.0], foundation="rigid")
    assert np.isnan(rigid[:, 0]).all()  # on a rigid foundation the track does not propagate at low frequency
    with pytest.warns(tg.ground.GridWarning, match="does not cross"):
        ds = tg.track.dispersion(
            TRACK, tg.examples.traincritspeed_ground(), [1.0, 10.0], foundation="rigid", coupled=False
        )
    assert ds["crossing_speed"].size == 0 and ds.attrs["foundation"] == "rigid"
    ds = tg.track.dispersion(TRACK, tg.examples.traincritspeed_ground(), np.linspace(2, 20, 40), coupled=False)
    assert ds.attrs["foundation"] == "free"
    assert float(ds["crossing_speed"][0]) == pytest.approx(78.22, rel=2e-3)


def test_coupled_lies_below_the_crossing_by_more_on_softer_ground():
    # branch repulsion: measured gaps 1.3 % (half-space), 2.4 % (layered), 5.5 % (15 MPa top layer)
    gaps = []
    for ground in (
        tg.examples.traincritspeed_half_space(0.05),
        tg.examples.traincritspeed_ground(0.05),
        soft_top(0.05),
    ):
        coupled = float(tg.track.critical_speed(TRACK, ground)["critical_speed"])
        crossing = float(tg.track.critical_speed(TRACK, ground, definition="crossing")["critical_speed"])
        assert coupled < crossing
        gaps.append(1 - coupled / crossing)
    assert 0 < gaps[0] < gaps[1] < gaps[2]


def _brute_force_peak(ground, speeds, *, refinement=1.0, samples=40001):
    """The brute-force reference of the coupled tests: the rail deflection w(c) = (1/pi) int_0^inf
    Re alpha(beta, -beta c) d beta from tg.track.wavenumber_receptance (its strip steps times 1/refinement), by the
    trapezoidal rule in ln beta on 240 nodes from 1e-5 to 80 rad/m, plus beta_lo Re alpha(beta_lo) below them and
    1 / (3 EI beta_hi^3) beyond (alpha -> 1 / (EI beta^4)), at ``speeds`` and at 1e-3 m/s (the static limit).
    Returns the peak of the quartic through the speeds (on ``samples`` points) as (speed, deflection), and the
    static deflection."""
    beta = np.geomspace(1e-5, 80.0, 240)
    speeds = np.r_[speeds, 1e-3]
    rail = tg.track.wavenumber_receptance(
        TRACK,
        ground,
        np.tile(beta, speeds.size),
        -np.concatenate([beta * s for s in speeds]),
        outputs=("rail",),
        refinement=refinement,
    )["rail"]
    alpha = rail.real.reshape(speeds.size, beta.size)
    w = (
        np.trapezoid(alpha * beta, np.log(beta), axis=1)
        + beta[0] * alpha[:, 0]
        + 1 / (3 * TRACK.rail_bending_stiffness * beta[-1] ** 3)
    ) / np.pi
    quartic = np.polynomial.Polynomial.fit(speeds[:-1], w[:-1], 4)
    fine = np.linspace(speeds[0], speeds[-2], samples)
    return fine[np.argmax(quartic(fine))], quartic(fine).max(), w[-1]


def test_coupled_result_is_a_curve_with_its_peak():
    ground = tg.examples.traincritspeed_ground(0.1)
    ds = tg.track.critical_speed(TRACK, ground)
    c = float(ds["critical_speed"])
    # (76.1 m/s; checked against the brute-force sweep below, to 1e-3)
    curve = ds["deflection"]
    assert curve.dims == ("speed",) and curve.attrs["units"] == "m N-1"
    assert float(curve.max()) == pytest.approx(float(ds["peak_deflection"]), rel=1e-9)
    assert float(ds["speed"][int(np.argmax(curve.values))]) == pytest.approx(c, rel=1e-9)
    assert float(ds["amplification"]) == pytest.approx(float(ds["peak_deflection"] / ds["static_deflection"]))
    # against a brute-force sweep written here: the rail deflection w(c) = (1/pi) int_0^inf Re alpha(beta, -beta c)
    # d beta from the coupled receptance (tg.track.wavenumber_receptance), by the trapezoidal rule in ln beta on
    # 240 nodes from 1e-5 to 80 rad/m, plus beta_lo Re alpha(beta_lo) below them and 1 / (3 EI beta_hi^3) beyond
    # (alpha -> 1 / (EI beta^4)); not rail_deflection's Gauss panels, cone edges or search. Its quadrature
    # agrees with rail_deflection's to 2e-6 (480 nodes change it by 7e-9). The peak over speed: the quartic
    # through 5 speeds 1 % apart about the critical speed, whose maximum lies within 2.4e-4 of it (the search's
    # tolerance is 1e-3); the static deflection the limit c -> 0+, at 1e-3 m/s. Amplification and peak within
    # 1e-4 (1e-6 found)
    c_peak, w_peak, w_static = _brute_force_peak(ground, c * (1 + 0.01 * np.arange(-2, 3)), samples=40001)
    assert c == pytest.approx(c_peak, rel=1e-3)
    assert float(ds["peak_deflection"]) == pytest.approx(w_peak, rel=1e-4)
    assert float(ds["static_deflection"]) == pytest.approx(w_static, rel=1e-4)
    assert float(ds["amplification"]) == pytest.approx(w_peak / w_static, rel=1e-4)  # 1.62
    # the dominant wave: c beta / 2 pi at the largest term beta |Re alpha| of the integral, here on 201 nodes
    # 0.5 % apart over 0.5-1.4 rad/m (its maximum, at 0.850 rad/m, refined by a parabola in ln beta): 10.29 Hz.
    # critical_speed refines the largest of its quadrature's nodes the same way; the peak is flat (the term is
    # within 0.5 % of its maximum over 0.81-0.89 rad/m) and its nodes lie 9.5 % apart (0.814, 0.891), so the
    # parabola through them is the coarser one: 1 % allowed (the node alone gave 9.85 Hz, 4.3 % low), and the
    # term at its wavenumber within 1 % of the maximum
    near = np.geomspace(0.5, 1.4, 201)
    term = near * np.abs(tg.track.wavenumber_receptance(TRACK, ground, near, -near * c, outputs=("rail",))["rail"].real)
    i = int(np.argmax(term))
    y = np.log(term[i - 1 : i + 2])
    beta_peak = near[i] * (near[1] / near[0]) ** (0.5 * (y[0] - y[2]) / (y[0] - 2 * y[1] + y[2]))
    assert float(ds["frequency"]) == pytest.approx(c * beta_peak / (2 * np.pi), rel=1e-2)
    named = float(ds["wavenumber"])
    at_named = named * abs(
        tg.track.wavenumber_receptance(TRACK, ground, [named], [-named * c], outputs=("rail",))["rail"][0].real
    )
    assert at_named > 0.99 * term.max()
    assert ds.attrs["definition"] == "coupled"
    # the order of a given sweep does not matter
    speeds = np.linspace(60, 90, 7)
    up = float(tg.track.critical_speed(TRACK, tg.examples.traincritspeed_ground(0.1), speeds=speeds)["critical_speed"])
    down = float(
        tg.track.critical_speed(TRACK, tg.examples.traincritspeed_ground(0.1), speeds=speeds[::-1])["critical_speed"]
    )
    assert up == down


def _winkler_deflection(mass, bending_stiffness, beam_loss, stiffness, foundation_loss, speed):
    """Deflection under a unit constant load moving at ``speed`` on a beam EI (1 + i eta_b sgn omega) on a Winkler
    foundation k (1 + i eta_k sgn omega) [m N-1], in closed form (written here, not tgvkit's quadrature).

    In the moving frame a wavenumber beta > 0 oscillates at omega = -beta c < 0, so the receptance is
    1 / (A beta^4 - m c^2 beta^2 + B), A = EI (1 - i eta_b), B = k (1 - i eta_k), and w(0) = (1/pi) int_0^inf Re of
    it (the integrand for -beta is its conjugate). Factor A (beta^2 + p^2)(beta^2 + q^2) with Re p, Re q > 0 (no
    root on the real axis: the imaginary part, -EI eta_b beta^4 - k eta_k, never vanishes) and
    int_-inf^inf d beta / ((beta^2 + p^2)(beta^2 + q^2)) = pi / (p q (p + q)): p q = sqrt(B / A),
    p + q = sqrt(2 sqrt(B / A) - m c^2 / A), principal roots (continuous from c = 0, where p, q =
    (B / A)^(1/4) exp(+-i pi / 4), as the polynomial's imaginary part never vanishes), so

        w(0) = Re 1 / (2 A p q (p + q)).

    At c = 0 and no loss this is Timoshenko's lambda / (2 k), lambda = (k / 4 EI)^(1/4); at the undamped critical
    speed c_0 = (4 k EI / m^2)^(1/4), 2 sqrt(B / A) - m c_0^2 / A -> -i (eta_k + eta_b) sqrt(k / EI) for small
    losses, and the amplification over the static deflection tends to 1 / sqrt(eta_k + eta_b) (the square-root
    resonance of a moving load, not an oscillator's 1 / (2 zeta)); the peak over c lies a little below c_0.
    """
    a = bending_stiffness * (1 - 1j * beam_loss)
    b = stiffness * (1 - 1j * foundation_loss)
    pq = np.sqrt(b / a)
    p_plus_q = np.sqrt(2 * pq - mass * speed**2 / a)
    return float((1 / (2 * a * pq * p_plus_q)).real)


@pytest.mark.parametrize(
    "track, beam",
    [
        # a slab track on a rigid foundation: the slab does not move, the rail rides on its pads
        (tg.SlabTrack(120.0, 1.26e7, 0.01, 3.5e8, 0.15, 2000.0, 5e8, 0.02, 1.5), (120.0, 1.26e7, 0.01, 3.5e8, 0.15)),
        # Krylov's track: massless sleepers on a rigid ballast (1e20 N/m2: the stiffness in series changes by 1e-12)
        (tg.examples.winkler_track(1e8, 6.4e6, 60.0, loss_factor=0.1), (60.0, 6.4e6, 0.0, 1e8, 0.1)),
    ],
)
def test_rigid_foundation_is_a_damped_winkler_beam(track, beam):
    # on a rigid foundation the coupled definition is a damped beam on a Winkler foundation, in closed form
    # (_winkler_deflection): its critical speed is where the closed form peaks (found here by a bounded search
    # to 1e-9, near the undamped (4 k EI / m^2)^(1/4), 1052 m/s for the slab and 918 m/s for Krylov's track, which
    # the losses pull down by 2.5 % and 1.5 %); critical_speed finds its peak to its tolerance 1e-3 (1.8e-4 and
    # 2.4e-4 found). Its peak and static deflections (the latter the limit c -> 0+, the damped static deflection)
    # and their ratio (2.75 and 3.51) are the rail_deflection quadrature's (240 points per decade on a rigid
    # foundation), within 1e-4 of the closed form (5e-6 and 2.4e-5 found). The frequency is c beta / 2 pi of the
    # largest term beta |Re alpha| of the deflection's integral: against the maximum of the closed-form term on
    # a fine grid (0.001 % steps) it is off by the quadrature's node spacing (6 Gauss nodes per 1/40 decade: half
    # the largest gap is 0.7 %): 1 % allowed (0.13 % and 0.37 % found; a doubled frequency would be 100 %)
    mass, ei, beam_loss, k, foundation_loss = beam
    undamped = (4 * k * ei / mass**2) ** 0.25
    with warnings.catch_warnings():
        warnings.simplefilter("error", tg.ground.GridWarning)  # the peak lies inside the default sweep
        ds = tg.track.critical_speed(track, None)
    peak = scipy.optimize.minimize_scalar(
        lambda c: -_winkler_deflection(mass, ei, beam_loss, k, foundation_loss, c),
        bounds=(0.8 * undamped, undamped),
        method="bounded",
        options={"xatol": 1e-9 * undamped},
    )
    c_peak = float(peak.x)
    static = _winkler_deflection(mass, ei, beam_loss, k, foundation_loss, 1e-9 * undamped)
    assert float(ds["critical_speed"]) == pytest.approx(c_peak, rel=1e-3)
    assert float(ds["peak_deflection"]) == pytest.approx(-peak.fun, rel=1e-4)
    assert float(ds["static_deflection"]) == pytest.approx(static, rel=1e-4)
    assert float(ds["amplification"]) == pytest.approx(-peak.fun / static, rel=1e-4)
    c = float(ds["critical_speed"])
    beta = np.geomspace(1e-2, 1e2, 400001) * (k / ei) ** 0.25
    term = beta * np.abs(
        (1 / (ei * (1 - 1j * beam_loss) * beta**4 - mass * c**2 * beta**2 + k * (1 - 1j * foundation_loss))).real
    )
    assert float(ds["frequency"]) == pytest.approx(c * beta[np.argmax(term)] / (2 * np.pi), rel=1e-2)


def test_elastic_soil_continues_the_damped_values():
    # measured: 76.05 (0.1), 76.31 (0.05), 76.42 (0.02), 76.45 (0.01), 76.47 (0.005), 76.48 (elastic): the
    # tolerance of the search is 1e-3
    speeds = {
        eta: float(tg.track.critical_speed(TRACK, tg.examples.traincritspeed_ground(eta))["critical_speed"])
        for eta in (0.1, 0.02, 0.005, 0.0)
    }
    assert np.isfinite(speeds[0.0])
    assert speeds[0.1] < speeds[0.02]
    assert speeds[0.0] == pytest.approx(speeds[0.005], rel=3e-3)
    ds = tg.track.critical_speed(TRACK, tg.examples.traincritspeed_ground(0.0))
    assert ds.attrs["ground_loss_factor_floor"] == tg.constants.LOSS_FACTOR_FLOOR_ELASTIC
    assert np.isfinite(ds["peak_deflection"]) and float(ds["amplification"]) > 1


@pytest.mark.parametrize("eta", [0.02, 0.0])
def test_rail_deflection_converged(eta):
    # 12 points per decade (and panel edges at the cones) against 48: measured 2e-6 (eta = 0.02) and 4e-5
    # (elastic) below and at the critical speed (60, 76.4 m/s), 6e-4 above it (85 m/s, where more cones and
    # propagating waves shape the integrand)
    ground = tg.examples.traincritspeed_ground(eta)
    speeds = np.array([60.0, 76.4, 85.0])
    default = tg.track.rail_deflection(TRACK, ground, speeds)
    fine = tg.track.rail_deflection(TRACK, ground, speeds, points_per_decade=48)
    np.testing.assert_allclose(default[:2], fine[:2], rtol=1e-4)
    np.testing.assert_allclose(default[2], fine[2], rtol=1.5e-3)


@pytest.mark.parametrize("eta", [0.1, 0.02, 0.005])
def test_graded_strip_quadrature_matches_a_refined_one(eta):
    # rows of a constant load at 76 m/s: the poles graded (ln(1/eta) points) against the uniform pole step
    # refined 3 times; measured 1e-4 at eta = 0.005 (the grading's 3-point panels), 3e-5 above
    ground = tg.examples.traincritspeed_ground(eta)
    beta = np.array([1e-5, 1e-3, 0.05, 0.3, 0.8, 1.0, 1.3, 2.0, 4.0])
    graded = coupling.strip_integral(ground, beta, 76.0 * beta, 1.25)
    edges, _ = coupling.strip_quadrature(ground, beta, 76.0 * beta, 1.25, graded=True)
    assert (np.diff(edges, axis=1) >= 0).all()
    refined = coupling.strip_integral(ground, beta, 76.0 * beta, 1.25, refinement=3.0)
    np.testing.assert_allclose(graded, refined, rtol=2e-4)


def test_viscous_pad_the_same_however_referred():
    # one dashpot of 2.5e5 N s/m2: as a field, or as a viscous loss factor referred to 1 Hz or to 10 Hz
    ground = tg.examples.traincritspeed_ground(0.05)
    k, c = TRACK.pad_stiffness, TRACK.pad_damping
    variants = [TRACK] + [
        dataclasses.replace(
            TRACK, pad_damping=0.0, damping="viscous", reference_frequency=f, pad_loss_factor=c * 2 * np.pi * f / k
        )
        for f in (1.0, 10.0)
    ]
    speeds = np.linspace(65.0, 85.0, 5)
    values = [tg.track.rail_deflection(t, ground, speeds) for t in variants]
    np.testing.assert_allclose(values[1], values[0], rtol=1e-12)
    np.testing.assert_allclose(values[2], values[0], rtol=1e-12)
    # the grid heuristic sees the same loss factor at the track's frequency
    assert tt.support_loss_factor(variants[1], 60.0) == pytest.approx(tt.support_loss_factor(variants[2], 60.0))
    beta_1 = tg.track.default_wavenumbers(variants[1], ground, 70.0)[0]
    beta_10 = tg.track.default_wavenumbers(variants[2], ground, 70.0)[0]
    assert beta_1.size == beta_10.size


def test_each_warning_once():
    with warnings.catch_warnings(record=True) as log:
        warnings.simplefilter("always")
        tg.track.critical_speed(TRACK, tg.examples.traincritspeed_ground(0.1), speeds=[40.0, 45.0, 50.0])
    messages = [str(w.message) for w in log]
    assert any("end of the speed range" in m for m in messages)
    assert len(messages) == len(set(messages))


def test_bad_input():
    ground = tg.examples.traincritspeed_ground(0.1)
    with pytest.raises(ValueError, match="definition"):
        tg.track.critical_speed(TRACK, ground, definition="peak")
    with pytest.raises(ValueError, match="tolerance"):
        tg.track.critical_speed(TRACK, ground, tolerance=float("nan"))
    with pytest.raises(ValueError, match="needs a ground"):
        tg.track.critical_speed(TRACK, None, definition="crossing")
    with pytest.raises(ValueError, match="speeds"):
        tg.track.critical_speed(TRACK, ground, speeds=[70.0, 80.0])
    with pytest.raises(ValueError, match="speeds"):
        tg.track.critical_speed(TRACK, ground, definition="crossing", speeds=[70.0, 80.0, 90.0])
    with pytest.raises(ValueError, match="pad_damping"):
        dataclasses.replace(TRACK, pad_damping=-1.0)


def test_elastic_ground_in_the_coupling_and_no_table_it_cannot_hold():
    # the strip integrals of an elastic ground are those at the floor loss factor (poles resolved, not on the
    # real axis); a table for it would take some 170 GiB: tabulate refuses with the size, and the callers that
    # build their own evaluate directly
    elastic, floor = tg.examples.traincritspeed_ground(0.0), tg.constants.LOSS_FACTOR_FLOOR_ELASTIC
    beta = np.array([0.3, 1.0, 2.0])
    np.testing.assert_array_equal(
        coupling.strip_integral(elastic, beta, 70.0 * beta, 1.25),
        coupling.strip_integral(tg.examples.traincritspeed_ground(floor), beta, 70.0 * beta, 1.25),
    )
    with pytest.raises(tg.ground.TableTooLarge, match="GiB"):
        tg.ground.tabulate(elastic, wavenumber_range=(1e-3, 50.0), max_phase_velocity=120.0)
    with pytest.warns(tg.ground.GridWarning, match="evaluating the ground directly"):
        assert tg.track.ground_table(TRACK, elastic, [60.0, 70.0], x_extent=1.0) is None
    step = 0.005
    half = (np.arange(4000) + 0.5) * step
    ds = tg.track.moving_load(TRACK, elastic, 60.0, x=[0.0], wavenumbers=(np.concatenate([-half[::-1], half]), step))
    assert ds.attrs["ground_loss_factor_floor"] == floor
    # the midpoint rule on this grid against the deflection's own quadrature: 1e-3 (the grid's error at beta = 0)
    assert abs(complex(ds["rail"].values[0])) == pytest.approx(
        float(tg.track.rail_deflection(TRACK, elastic, 60.0)[0]), rel=3e-3
    )


def test_review_findings():
    # a slab track on a rigid foundation has one bending beam: no spurious root, and its sweep is centred on the
    # rail on its pads, not on rail and slab together
    slab = tg.SlabTrack(120.0, 1.26e7, 0.01, 3.5e8, 0.15, 2000.0, 5e8, 0.02, 1.5)
    assert np.isnan(tg.track.free_wavenumbers(slab, [1.0, 10.0])).all()
    # (its critical speed against the closed form: test_rigid_foundation_is_a_damped_winkler_beam)
    # a lateral track meets Love waves: the crossing is refused with the reason
    with pytest.raises(ValueError, match="Love"):
        tg.track.critical_speed(tg.examples.lateral_track(), tg.examples.seed000_ground(), definition="crossing")
    # crossing's own arguments
    ground = tg.examples.traincritspeed_ground()
    for kwargs, match in (
        ({"samples": 1}, "samples"),
        ({"frequency_range": (1.0,)}, "frequency_range"),
        ({"tolerance": 0.0}, "tolerance"),
    ):
        with pytest.raises(ValueError, match=match):
            tg.track.crossing(TRACK, ground, **kwargs)
    with pytest.raises(ValueError, match="empty"):
        tg.track.rail_deflection(TRACK, ground, [])
    with pytest.raises(ValueError, match="frequency"):
        tg.ground.secular(ground, [70.0], -10.0)
    # a table for a ground below the elastic floor is built as the coupling evaluates it, and accepted
    light = tg.examples.traincritspeed_ground(5e-4)
    table = tg.ground.tabulate(light, wavenumber_range=(1.0, 1.1), max_phase_velocity=1.0)
    assert table.ground == light
    # the static deflection is the limit c -> 0+, so the amplification of a damped track is above 1
    assert float(tg.track.critical_speed(tg.examples.seed000_track(), None)["amplification"]) > 1
    # an undamped track on a rigid foundation: the peak is unbounded, and the call says so
    with pytest.warns(tg.ground.GridWarning, match="unbounded"):
        tg.track.critical_speed(tg.examples.winkler_track(1e8, 6.4e6, 60.0), None)


@pytest.mark.parametrize("peak", [0.93, 1.0, 1.06])
def test_the_peak_wavenumber_is_the_vertex_of_the_parabola_in_ln_beta(peak):
    # critical_speed refines its dominant wavenumber by the parabola through the largest node and its two
    # neighbours (tg.track._vertex): on a term that is exactly a parabola in ln beta it returns the vertex
    # (to rounding, 1e-12), whether it lies left or right of the largest node or on it
    beta = np.array([0.5, 0.8, 0.9, 1.0, 1.1, 1.3])
    term = 5.0 - (np.log(beta) - np.log(peak)) ** 2
    assert tg.track._vertex(beta, term) == pytest.approx(peak, rel=1e-12)
    assert tg.track._vertex(beta[::-1], term[::-1]) == pytest.approx(peak, rel=1e-12)  # any order


@pytest.mark.slow
def test_thin_stiff_top_against_a_brute_force_sweep():
    # a 0.2 m layer of 300 MPa on a 40 MPa half-space (issue 25: 22.8 s, the strip quadrature's layering step
    # h / 20 made 4000 points a row; now max(h, 1/h) / 20). Reference: _brute_force_peak, as in
    # test_coupled_result_is_a_curve_with_its_peak: the rail deflection by the trapezoidal rule in ln beta on 240
    # nodes from 1e-5 to 80 rad/m of the coupled receptance with every strip-quadrature step halved
    # (refinement=2: the layering's step too), at 7 speeds 0.4 % apart about the critical speed found, and the
    # peak of the quartic through them (480 nodes change it by 1e-8, the halved steps by 4e-6). Measured: the
    # critical speed within 1.3e-4 of the quartic's peak (the search's tolerance is 1e-3; before issue 25's change
    # 2.6e-4 below it), the peak and static deflections within 1.2e-6 and 2.8e-6 (1e-4 allowed, as for the
    # layered soil)
    ground = tg.Ground((tg.Layer(0.2, 300e6, 0.3, 2000.0, 0.05),), tg.Layer(math.inf, 40e6, 0.3, 1800.0, 0.05))
    ds = tg.track.critical_speed(TRACK, ground)
    c = float(ds["critical_speed"])
    c_peak, w_peak, w_static = _brute_force_peak(
        ground, c * (1 + 0.004 * np.arange(-3, 4)), refinement=2.0, samples=60001
    )
    assert c == pytest.approx(c_peak, rel=1e-3)
    assert float(ds["peak_deflection"]) == pytest.approx(w_peak, rel=1e-4)
    assert float(ds["static_deflection"]) == pytest.approx(w_static, rel=1e-4)


def test_a_default_sweep_goes_on_past_an_end():
    # a default sweep whose largest deflection lies at its end goes on by two of its steps (up to 3 times) and
    # finds the peak inside, without the warning a given sweep gets: here the first 3 speeds of the default's
    # steps (0.7-0.81 times the crossing, the peak at 0.97) against the default sweep, to the search's tolerance
    ground = tg.examples.traincritspeed_ground(0.1)
    reference = float(tg.track.critical_speed(TRACK, ground)["critical_speed"])
    grid = np.linspace(0.7, 1.08, 8)[:3] * tg.track.crossing(TRACK, ground)["speed"]
    with warnings.catch_warnings():
        warnings.simplefilter("error", tg.ground.GridWarning)
        best, seen, _ = tt.critical._deflection_peak(TRACK, ground, grid, 1e-3, extend=True)
    assert best == pytest.approx(reference, rel=1e-3)
    assert max(seen) > best > grid[-1]
