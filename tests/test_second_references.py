"""Second, independent references for the returned quantities that tests/ checked against one reference only
(issue 24: every physical quantity a public function returns is checked by at least two independent tests).

Each test names its reference and the reason for its tolerance. Only public functions of tgvkit are called; every
reference is written here: closed forms (Boussinesq, the homogeneous half-space's compliances, Hertz's law as
published), hand solves of the model's equations (docs/model.md), brute-force sums and transforms, published values,
and invariants (the ground under the track moves with the interface).

The table of which tests check each quantity is in the note of issue 24.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest
import xarray as xr
from conftest import continuous, finely_supported

import tgvkit as tg


@pytest.fixture(scope="module")
def mk3():
    return tg.database.vehicle("Mk3 coach")


# ====================================================================================== the homogeneous half-space
#
# The closed-form surface compliances of a hysteretic half-space (exp(+i omega t), z and w downward, the load's
# transform Q e^{-i(beta x + gamma y)}): with k_S^2 = rho omega^2 / mu*, mu* = mu (1 + i eta sgn omega),
# r = (c_S / c_P)^2, nu_P = sqrt(k^2 - r k_S^2), nu_S = sqrt(k^2 - k_S^2) (principal roots) and the Rayleigh function
# F = (2 k^2 - k_S^2)^2 - 4 k^2 nu_P nu_S,
#
#     G_zz = -k_S^2 nu_P / (mu* F),      G_rz = -i k (2 k^2 - k_S^2 - 2 nu_P nu_S) / (mu* F)
#
# (G_rz: the horizontal displacement along the wavevector per unit vertical traction). Both are written divided
# through by k_S^2, which stays exact as omega -> 0: F = -k_S^2 D, D = 4 k^2 (1 - ((1 + r) k^2 - r k_S^2) /
# (nu_P nu_S + k^2)) - k_S^2, and 2 k^2 - k_S^2 - 2 nu_P nu_S = k_S^2 N, N = 2 ((1 + r) k^2 - r k_S^2) / (k^2 +
# nu_P nu_S) - 1. The static limits are Boussinesq's: G_zz -> (1 - nu) / (mu k), G_rz -> i (1 - 2 nu) / (2 mu k)
# (the surface pulled in towards a downward load: u_x(x) < 0 for x > 0, whose transform is +i times a positive
# number). Nothing of tgvkit.ground is used.


def half_space_compliances(k, omega, soil):
    """(G_zz, G_rz) [m3 N-1] of the half-space ``soil = (E, nu, rho, eta)`` at radial wavenumbers k, frequency
    omega [rad s-1] (a scalar)."""
    youngs, nu, rho, eta = soil
    mu = youngs / (2 * (1 + nu)) * (1 + 1j * eta * np.sign(omega))
    r = (1 - 2 * nu) / (2 * (1 - nu))
    ks2 = rho * omega**2 / mu
    nu_p, nu_s = np.sqrt(k**2 - r * ks2), np.sqrt(k**2 - ks2)
    d = 4 * k**2 * (1 - ((1 + r) * k**2 - r * ks2) / (nu_p * nu_s + k**2)) - ks2
    n = 2 * ((1 + r) * k**2 - r * ks2) / (k**2 + nu_p * nu_s) - 1
    return nu_p / (mu * d), 1j * k * n / (mu * d)


def soil_of(ground):
    base = ground.base
    return base.youngs_modulus, base.poisson_ratio, base.density, base.loss_factor


def gamma_nodes(beta, step, reach, du=0.005):
    """Midpoint nodes and weights on 0 < gamma < reach: uniform in u with gamma = |beta| sinh(u) up to where the
    step reaches ``step`` (relative steps du, which follow the 1 / k of the compliances near gamma = 0 on the
    rows of small |beta|), uniform steps of about ``step`` beyond."""
    beta = abs(beta)
    g1 = step / du
    top = np.arcsinh(g1 / beta)
    n1 = int(np.ceil(top / du))
    u = (np.arange(n1) + 0.5) * top / n1
    n2 = int(np.ceil((reach - g1) / step))
    g = np.concatenate([beta * np.sinh(u), g1 + (np.arange(n2) + 0.5) * (reach - g1) / n2])
    w = np.concatenate([beta * np.cosh(u) * top / n1, np.full(n2, (reach - g1) / n2)])
    return g, w


def hand_track_solve(track, beta, omega, compliance):
    """(rail, interface) per unit rail load of the ballasted track (docs/model.md, The track: rail, pad, sleeper and
    a ballast bar with consistent mass m_B / 3, m_B / 6, the ground's 1 / H at the interface) at one (beta, omega),
    the 3 x 3 system solved by numpy."""
    s = np.sign(omega)
    t = track
    ei = t.rail_bending_stiffness * (1 + 1j * t.rail_loss_factor * s)
    kp = t.pad_stiffness * (1 + 1j * t.pad_loss_factor * s) + 1j * omega * t.pad_damping
    kb = t.ballast_stiffness * (1 + 1j * t.ballast_loss_factor * s) + 1j * omega * t.ballast_damping
    w2, mb = omega**2, t.ballast_mass
    k = np.array(
        [
            [ei * beta**4 - t.rail_mass * w2 + kp, -kp, 0.0],
            [-kp, kp - t.sleeper_mass * w2 + kb - mb * w2 / 3, -kb - mb * w2 / 6],
            [0.0, -kb - mb * w2 / 6, kb - mb * w2 / 3 + 1.0 / compliance],
        ]
    )
    sol = np.linalg.solve(k, np.array([1.0, 0.0, 0.0]))
    return sol[0], sol[2]


def half_space_rows(
    track, ground, beta, omega, offsets, *, step=0.01, reach=300.0, strip_step=0.074, strip_reach=740.0
):
    """Rail, interface and ground u, v, w per unit rail load at the rows (beta, omega) and the offsets y, for the
    ballasted track on a homogeneous half-space, from the closed forms above: the strip compliance
    H = (1/pi) int_0^inf G_zz sinc(gamma b) d gamma (docs/model.md, Track-ground coupling), the track's hand solve,
    the force F = w_interface / H per unit length on the ground, spread over the strip (Q = sinc(gamma b)), and

        w = F (1/pi) int G_zz Q cos(gamma y),  u = F (1/pi) int (beta/k) G_rz Q cos(gamma y),
        v = F (i/pi) int (gamma/k) G_rz Q sin(gamma y)    (d gamma over 0 ... inf; w, u even in gamma, v odd).

    Subsonic rows only (|omega| < |beta| c_R: no pole on the gamma axis)."""
    soil = soil_of(ground)
    b = track.half_width
    ys = np.asarray(offsets, dtype=float)
    out = {name: np.zeros((len(beta), ys.size), dtype=complex) for name in "uvw"}
    rail = np.zeros(len(beta), dtype=complex)
    interface = np.zeros(len(beta), dtype=complex)
    for i, (be, om) in enumerate(zip(beta, omega)):
        g, wt = gamma_nodes(be, strip_step, strip_reach)
        h = np.sum(half_space_compliances(np.hypot(be, g), om, soil)[0] * np.sinc(g * b / np.pi) * wt) / np.pi
        rail[i], interface[i] = hand_track_solve(track, be, om, h)
        force = interface[i] / h
        g, wt = gamma_nodes(be, step, reach)
        k = np.hypot(be, g)
        gzz, grz = half_space_compliances(k, om, soil)
        q = np.sinc(g * b / np.pi) * wt / np.pi
        cos, sin = np.cos(np.outer(g, ys)), np.sin(np.outer(g, ys))
        out["w"][i] = force * ((gzz * q) @ cos)
        out["u"][i] = force * ((be / k * grz * q) @ cos)
        out["v"][i] = force * 1j * ((g / k * grz * q) @ sin)
    return {"rail": rail, "interface": interface, **out}


def test_the_half_space_closed_forms_are_boussinesq_at_rest():
    # the reference's own static limits (docs/model.md; Boussinesq in the wavenumber domain), at omega -> 0 through
    # the divided form: (1 - nu) / (mu k) and i (1 - 2 nu) / (2 mu k) to round-off
    soil = soil_of(tg.examples.seed003_ground())
    youngs, nu = soil[0], soil[1]
    mu = youngs / (2 * (1 + nu))
    k = np.array([0.01, 0.7, 30.0])
    gzz, grz = half_space_compliances(k, 1e-9, soil)
    np.testing.assert_allclose(gzz, (1 - nu) / (mu * (1 + 1j * soil[3]) * k), rtol=1e-9)
    np.testing.assert_allclose(grz, 1j * (1 - 2 * nu) / (2 * mu * (1 + 1j * soil[3]) * k), rtol=1e-9)


SUBSONIC = 40.0  # [m s-1] a constant load below seed 003's Rayleigh speed (155 m/s): every row subsonic


def test_transfer_rows_against_the_closed_form_half_space():
    """tg.spectra.transfer (rail, interface and the ground's u, v, w per unit rail load) of the seed 000 track on
    seed 003's half-space (c_S = 169 m/s), at rows of a constant load at 40 m/s (omega = -beta c, both signs of
    beta: the mirrored rows and the conjugate at omega > 0 are exercised), against half_space_rows: nothing of
    tgvkit's ground kernel, strip integrals, transfer quadrature or track solve.

    The reference converges: steps of 0.004 rad/m to 2000 rad/m move u and w by 1e-4 of a row's largest value and v
    by 8e-4 (at |beta| = 5 rad/m, where the field off the strip is evanescent). tgvkit's default quadrature was
    measured 2.3e-5 (u), 3.5e-5 (w) and 2.5e-3 (v, at |beta| = 5; with refinement=4 2.5e-4: the default
    segments' own error, inside the 1 % they promise, as tests/test_coupling.py finds for v) off it; the rail and
    the interface 4.3e-7 and 4.0e-6. Allowed: 1e-3 for u and w, 5e-3 for v, 1e-4 for rail and interface (a
    flipped u or v is 200 % off)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed003_ground()
    beta = np.array([-5.0, -1.3, -0.4, -0.06, 0.06, 0.4, 1.3, 5.0])
    omega = -beta * SUBSONIC
    ys = np.array([0.0, 0.7, 3.0, 6.0])
    ref = half_space_rows(track, ground, beta, omega, ys)
    got = tg.spectra.transfer(track, ground, beta, omega, ys, table={0.0: None}, method="direct")
    np.testing.assert_allclose(got["rail"], ref["rail"], rtol=1e-4)
    np.testing.assert_allclose(got["interface"], ref["interface"], rtol=1e-4)
    for name, tol in (("u", 1e-3), ("v", 5e-3), ("w", 1e-3)):
        error = np.abs(got[name] - ref[name]).max(axis=1) / np.abs(ref[name]).max(axis=1)
        assert error.max() < tol, (name, error)


def kernel_rows(
    track, ground, beta, omega, offsets, *, step=0.004, reach=30.0, tail_step=0.02, tail=120.0, strip_reach=200.0
):
    """As half_space_rows, on any ground, with the compliances G_zz, G_rz from tg.ground.radial (the ground kernel,
    which tests/test_ground.py holds against disba, mpmath and a transfer-matrix reference): plain midpoint sums in
    gamma (steps of ``step`` to ``reach``, then ``tail_step`` to ``tail``; the strip compliance on the sinh-graded
    nodes of gamma_nodes to ``strip_reach``) instead of tgvkit's graded segments, lines, tables and closed-form
    static parts, and the track's hand solve instead of tgvkit's."""
    arrays = tg.ground.kernel_arrays(ground)
    b = track.half_width
    ys = np.asarray(offsets, dtype=float)
    out = {name: np.zeros((len(beta), ys.size), dtype=complex) for name in "uvw"}
    rail = np.zeros(len(beta), dtype=complex)
    interface = np.zeros(len(beta), dtype=complex)
    g_near = (np.arange(int(round(reach / step))) + 0.5) * step
    g_far = reach + (np.arange(int(round((tail - reach) / tail_step))) + 0.5) * tail_step
    g_rows = np.concatenate([g_near, g_far])
    w_rows = np.concatenate([np.full(g_near.size, step), np.full(g_far.size, tail_step)])
    for i, (be, om) in enumerate(zip(beta, omega)):
        g, wt = gamma_nodes(be, 0.074, strip_reach)
        gzz = tg.ground.radial(arrays, np.hypot(be, g), np.array([om]))[3, 0]
        h = np.sum(gzz * np.sinc(g * b / np.pi) * wt) / np.pi
        rail[i], interface[i] = hand_track_solve(track, be, om, h)
        force = interface[i] / h
        k = np.hypot(be, g_rows)
        res = tg.ground.radial(arrays, k, np.array([om]))[:, 0]
        q = np.sinc(g_rows * b / np.pi) * w_rows / np.pi
        cos, sin = np.cos(np.outer(g_rows, ys)), np.sin(np.outer(g_rows, ys))
        out["w"][i] = force * ((res[3] * q) @ cos)
        out["u"][i] = force * ((be / k * res[1] * q) @ cos)
        out["v"][i] = force * 1j * ((g_rows / k * res[1] * q) @ sin)
    return {"rail": rail, "interface": interface, **out}


def test_transfer_rows_of_a_harmonic_load_on_the_layered_ground_against_brute_force_sums():
    """tg.spectra.transfer of the seed 000 track and ground (2 m of 30 MPa over 360 MPa, loss factor 0.1) at the
    rows of a 20 Hz load moving at 25 m/s, omega = 2 pi 20 - 25 beta (beta of both signs; the rows of small |beta|
    are supersonic: the layer's damped surface-wave poles lie on the gamma axis, which the plain midpoint steps of
    4e-3 rad/m resolve with about 20 points per pole half-width eta k / 2), against kernel_rows. tgvkit's default
    path (a ground table, lines of one frequency).

    The reference converges: steps of 1e-3 to 60 rad/m and 1e-2 to 600 rad/m, the strip to 1500 rad/m, move it by
    1.8e-5 (u), 8.7e-5 (w), 3.1e-4 (v) of each row's largest value and the rail and interface by 8e-6 and 1.6e-5.
    Measured: u 2.4e-4, w 1.4e-4, v 2.1e-3 (the default segments, as in the test above); rail and interface 9.4e-5
    and 9.1e-5 (the table's interpolation; 2e-6 evaluated directly). Allowed: 2e-3 (u, w), 5e-3 (v), 1e-3 (rail,
    interface: the table's bound, tests/test_track.py)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    beta = np.array([-3.0, -1.0, -0.3, 0.3, 1.0, 3.0])
    omega = 2 * np.pi * 20.0 - 25.0 * beta
    ys = np.array([0.0, 0.7, 4.0, 9.0])
    ref = kernel_rows(track, ground, beta, omega, ys)
    got = tg.spectra.transfer(track, ground, beta, omega, ys)
    for name in ("rail", "interface"):
        np.testing.assert_allclose(got[name], ref[name], rtol=1e-3)
    for name, tol in (("u", 2e-3), ("v", 5e-3), ("w", 2e-3)):
        error = np.abs(got[name] - ref[name]).max(axis=1) / np.abs(ref[name]).max(axis=1)
        assert error.max() < tol, (name, error)


def test_ground_response_against_the_closed_form_half_space():
    """tg.track.ground_response (u, v, w on the surface at x = -3, 0, 5 m, y = 0.7 m under the strip and 3 m beyond
    it) of a unit load moving at 40 m/s on the seed 000 track over seed 003's half-space, against the beta sum
    (1 / 2 pi) sum_beta exp(i beta x) row(beta) Delta beta of half_space_rows on the same beta grid (midpoints of
    0.25 rad/m to +-7 rad/m, given to ground_response): the closed-form compliances, the hand track solve and the
    plain gamma sums, nothing of tgvkit's kernels, coupling or track.

    The reference converges (steps of 0.01 rad/m to 300 rad/m, the strip's of 0.074 to 740 rad/m, move it by 2e-7
    (u), 4e-5 (v), 2e-5 (w) of each component's largest value). Measured: 8e-7 (u), 2.4e-5 (v), 1.5e-5 (w).
    Allowed 3e-3, as tests/test_track.py allows against its kernel-based brute-force sum (a flipped component is
    200 % off)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed003_ground()
    db = 0.25
    beta = (np.arange(-28, 28) + 0.5) * db
    x, ys = np.array([-3.0, 0.0, 5.0]), np.array([0.7, 3.0])
    got = tg.track.ground_response(track, ground, SUBSONIC, x=x, offset=ys, wavenumbers=(beta, db))
    rows = half_space_rows(
        track, ground, beta, -beta * SUBSONIC, ys, step=0.02, reach=150.0, strip_step=0.1, strip_reach=400.0
    )
    ex = np.exp(1j * np.outer(x, beta)) * db / (2 * np.pi)
    for name in "uvw":
        ref = ex @ rows[name]
        error = np.abs(got[name].values - ref).max() / np.abs(ref).max()
        assert error < 3e-3, (name, error)


def hand_moving_interface(track, ground, speed, n=200, lo=1e-10, hi=1e3):
    """(rail, interface) at the load, w(0) = (1/2 pi) int alpha(beta, -beta c) d beta, of a constant unit load at
    ``speed`` on the ballasted track over a homogeneous half-space (tests/test_track.py's hand reference, extended
    to the interface): alpha(-beta) = conj(alpha(beta)) (sgn omega flips, the ground's compliance at -omega is the
    conjugate), so w(0) = (1/pi) Re int_0^inf, by the midpoint rule in ln(beta) over lo ... hi (what lies outside
    is below 1e-8 of w: alpha ~ ln(1/beta) at 0, the interface falls like beta^-8 at infinity), each row's strip
    compliance by gamma_nodes and the closed form, the track by hand."""
    soil = soil_of(ground)
    b = track.half_width
    s = np.linspace(np.log(lo), np.log(hi), n + 1)
    beta = np.exp(0.5 * (s[1:] + s[:-1]))
    rail, interface = np.zeros(n, dtype=complex), np.zeros(n, dtype=complex)
    for i, be in enumerate(beta):
        om = -be * speed
        g, wt = gamma_nodes(be, 0.1, 400.0)
        h = np.sum(half_space_compliances(np.hypot(be, g), om, soil)[0] * np.sinc(g * b / np.pi) * wt) / np.pi
        rail[i], interface[i] = hand_track_solve(track, be, om, h)
    ds = s[1] - s[0]
    return (float(np.sum(rail * beta).real * ds / np.pi), float(np.sum(interface * beta).real * ds / np.pi))


def test_moving_load_interface_against_an_independent_half_space_reference():
    """The track-ground interface under a constant unit load at 40 and 90 m/s (the seed 000 track on seed 003's
    half-space, c_R = 155 m/s) from tg.track.moving_load, against hand_moving_interface: the closed-form
    compliance, plain strip sums and the hand-solved track, nothing of tgvkit.

    The reference converges (measured): doubling its 200 ln(beta) nodes moves it by 4e-9 (40 m/s) and 1.8e-7
    (90 m/s). tgvkit's default grid is 1.2e-6 and 9.0e-6 off it. Allowed 1e-4, as tests/test_track.py allows the
    rail against the same construction (the interface is 53 % and 58 % of the rail's deflection here; a ground of
    half the stiffness moves it by 98 %)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed003_ground()
    speeds, nodes = [40.0, 90.0], [200, 200]
    got = tg.track.moving_load(track, ground, speeds, x=[0.0])["interface"].values[:, 0]
    ref = [hand_moving_interface(track, ground, c, n=n)[1] for c, n in zip(speeds, nodes)]
    np.testing.assert_allclose(got.real, ref, rtol=1e-4)
    assert np.abs(got.imag).max() < 1e-8 * max(ref)  # a real deflection: alpha(-beta) = conj(alpha(beta))


def test_load_spectrum_on_the_ground_against_the_closed_form_half_space():
    """tg.spectra.load_spectrum at a fixed point x = 2.5 m of a constant unit load passing at 40 m/s (seed 000
    track, seed 003 half-space): W(x, omega) = exp(i beta x) w~(beta, omega) / c at beta = -omega / c (docs/model.md,
    Conventions), with w~ the rows of half_space_rows: the interface and the ground's u, v, w at 0.7 and 4 m, at
    spectral frequencies of both signs.

    Measured: interface 2.3e-6, u 9.6e-6, v 6.4e-4, w 1.8e-5. Allowed as in
    test_transfer_rows_against_the_closed_form_half_space (1e-4 interface, 1e-3 u and w, 5e-3 v, per frequency's
    largest value); the Doppler phase reversed (exp(-i beta x)) is 77-200 % off."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed003_ground()
    f = np.array([-12.0, -2.5, 1.5, 7.0, 20.0])
    x, ys = 2.5, np.array([0.7, 4.0])
    got = tg.spectra.load_spectrum(track, ground, SUBSONIC, 0.0, f, ys, x=x)
    beta = -2 * np.pi * f / SUBSONIC
    rows = half_space_rows(track, ground, beta, 2 * np.pi * f, ys)
    weight = np.exp(1j * beta * x) / SUBSONIC
    np.testing.assert_allclose(got["interface"].values, weight * rows["interface"], rtol=1e-4)
    for name, tol in (("u", 1e-3), ("v", 5e-3), ("w", 1e-3)):
        ref = weight[:, None] * rows[name]
        error = np.abs(got[name].values - ref).max(axis=1) / np.abs(ref).max(axis=1)
        assert error.max() < tol, (name, error)


def test_load_spectrum_centre_line_moves_with_the_interface():
    """The invariant of the coupling (docs/model.md, Track-ground coupling; seed 000's chbar): the strip compliance
    H is the centre-line displacement of the strip load, so the ground's w at y = 0 under the track is the
    interface displacement, for every row. tgvkit reaches the two by different quadratures (the strip integrals for
    the track's solve, the transfer to the offsets for the ground). A 20 Hz unit load moving at 25 m/s on the seed
    000 track and layered ground (sub- and supersonic rows, omega of both signs), load_spectrum at x = 1.2 m.

    Measured: 1.3e-6 of each frequency's interface displacement. Allowed 1e-4, the accuracy each of the two
    quadratures is held to on its own (tests/test_coupling.py, tests/test_ground.py)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    f = np.array([-30.0, -5.0, 3.0, 12.0, 19.0, 21.0, 35.0, 60.0])
    got = tg.spectra.load_spectrum(track, ground, 25.0, 20.0, f, [0.0, 3.0], x=1.2)
    np.testing.assert_allclose(got["w"].values[:, 0], got["interface"].values, rtol=1e-4)


def test_displacement_spectra_of_the_ground_against_the_closed_form_half_space(mk3):
    """The quasi-static ground spectra of a train's axle loads passing at 40 m/s (the Mk3 coach and a
    single-wheelset vehicle 15 m behind it: unequal loads, an asymmetric train; seed 000 track, seed 003
    half-space), at x = 1.5 m: S(x, omega) = sum_l P_l exp(i beta (x - a_l)) w~(beta, omega) / c, beta = -omega / c
    (the Doppler relation of tests/test_spectra.py written for each wheelset at a_l, leading wheelset ahead), with
    w~ of half_space_rows, for u, v and w at 0.7 and 4 m.

    Measured: u 1.8e-5, v 4.5e-4, w 1.5e-5. Allowed as for the rows (1e-3 u and w, 5e-3 v, per frequency's
    largest value); the axles' phases of the wrong sign (x + a_l) are 30-126 % off."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed003_ground()
    train = tg.Train((mk3, single_wheelset()), spacing=15.0)
    f = np.array([-9.1, 1.5, 4.3, 7.0, 16.2])
    x, ys = 1.5, np.array([0.7, 4.0])
    got = tg.spectra.displacement_spectra(train, track, ground, SUBSONIC, [0.0], f, ys, x=x)
    beta = -2 * np.pi * f / SUBSONIC
    rows = half_space_rows(track, ground, beta, 2 * np.pi * f, ys)
    a, p = train.wheelset_positions, train.wheelset_loads
    weight = np.exp(1j * np.outer(beta, x - a)) @ p / SUBSONIC
    for name, tol in (("u", 1e-3), ("v", 5e-3), ("w", 1e-3)):
        ref = weight[:, None] * rows[name]
        error = np.abs(got[name].values[0] - ref).max(axis=1) / np.abs(ref).max(axis=1)
        assert error.max() < tol, (name, error)
    wrong = (np.exp(1j * np.outer(beta, x + a)) @ p / SUBSONIC)[:, None] * rows["w"]
    assert (np.abs(got["w"].values[0] - wrong).max(axis=1) / np.abs(wrong).max(axis=1)).max() > 0.1


def test_ground_spectra_on_the_layered_ground_against_brute_force_sums(mk3):
    """load_spectrum (interface, u, v, w) and displacement_spectra (u, v, w) of constant loads passing at 25 m/s on
    the seed 000 track and layered ground, at x = 1.2 m and offsets 0 and 4 m, against the Doppler relation with the
    rows of kernel_rows (the ground kernel's compliances summed plainly in gamma, the track by hand) at
    beta = -omega / c: W = exp(i beta x) w~ / c for a unit load, S = sum_l P_l exp(i beta (x - a_l)) w~ / c for the
    Mk3 coach and a single-wheelset vehicle 15 m behind it.

    Measured: interface 3.1e-5; u 1.5e-4, w 1.3e-4 of each frequency's largest value (6e-6 and 2e-5 against this
    reference refined four times: its own error); v 6.0e-3 at 20 Hz (beta = -5 rad/m, where v at 0.7 m is 1 % of
    its value at 2.5 Hz), 5.0e-3 against the refined reference and 8e-5 with refinement=4: the default segments'
    own error, as for v above, inside the 1 % they promise. Allowed: 1e-3 interface, 2e-3 u and w, 1e-2 v."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    c, x = 25.0, 1.2
    f = np.array([-6.0, 2.5, 9.0, 20.0])
    ys = np.array([0.0, 0.7, 4.0])
    beta = -2 * np.pi * f / c
    rows = kernel_rows(track, ground, beta, 2 * np.pi * f, ys)
    one = tg.spectra.load_spectrum(track, ground, c, 0.0, f, ys, x=x)
    weight = np.exp(1j * beta * x) / c
    np.testing.assert_allclose(one["interface"].values, weight * rows["interface"], rtol=1e-3)
    train = tg.Train((mk3, single_wheelset()), spacing=15.0)
    spectra = tg.spectra.displacement_spectra(train, track, ground, c, [0.0], f, ys, x=x)
    a, p = train.wheelset_positions, train.wheelset_loads
    axles = np.exp(1j * np.outer(beta, x - a)) @ p / c
    for name, tol in (("u", 2e-3), ("v", 1e-2), ("w", 2e-3)):
        for got, w in ((one[name].values, weight), (spectra[name].values[0], axles)):
            ref = w[:, None] * rows[name]
            error = np.abs(got - ref).max(axis=1) / np.abs(ref).max(axis=1)
            assert error.max() < tol, (name, error)


def single_wheelset():
    return tg.Vehicle(5, body_mass=5000.0, wheelset_mass=1000.0, primary=tg.Suspension(1.0e6, damping=1.0e4))


def test_displacement_spectra_centre_line_moves_with_the_interface():
    """The coupling's invariant (test_load_spectrum_centre_line_moves_with_the_interface) through
    displacement_spectra: a single-wheelset vehicle at 25 m/s on the seed 000 track and layered ground, the
    quasi-static part and the dynamic part of a 12 Hz irregularity (its wheel-rail force on the ground), w at
    y = 0 against the interface spectrum, every frequency. Measured 3.6e-7; allowed 1e-4 (as there)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    f = np.array([-7.0, 4.0, 10.0, 20.0, 45.0])
    got = tg.spectra.displacement_spectra(single_wheelset(), track, ground, 25.0, [0.0, 12.0], f, [0.0, 5.0])
    np.testing.assert_allclose(got["w"].values[..., 0], got["interface"].values, rtol=1e-4)


IRREGULARITY = {"model": "fra", "roughness": "low"}


@pytest.fixture(scope="module")
def half_space_power():
    """power_spectra of the single-wheelset vehicle at 40 m/s on the seed 000 track over seed 003's half-space: one
    excitation frequency (10 Hz), spectral frequencies 1.5, 4 and 9 Hz, offsets 0.7 and 4 m (its own unit spectra,
    table and wheel-rail forces)."""
    args = (single_wheelset(), tg.examples.seed000_track(), tg.examples.seed003_ground(), SUBSONIC)
    f, ys = np.array([1.5, 4.0, 9.0]), np.array([0.7, 4.0])
    ps = tg.spectra.power_spectra(
        *args, f, ys, irregularity=IRREGULARITY, excitation_frequency=[10.0], pass_by_time=1.0
    )
    return args, f, ys, ps


def test_power_spectra_of_the_ground_follow_equation_11(half_space_power):
    """Seed 000 eq. (11) for the ground's u, v, w (tests/test_spectra.py checks it for the rail on a rigid
    foundation): the one-sided spectrum is 2 |S(f; 0)|^2 plus 2 (|S(f; W)|^2 + |S(-f; W)|^2) / 2 S_r(beta) Delta beta,
    with S the displacement_spectra of a unit irregularity computed here, S_r the profile's wavenumber_psd and Delta
    beta = 2 beta for a single excitation (power_spectra's docstring); eqs. (12)-(13) for the velocity and the
    acceleration. Both sides are the same numbers assembled two ways: 1e-9 (measured 0: the same arithmetic)."""
    args, f, ys, ps = half_space_power
    s = tg.spectra.displacement_spectra(*args, [0.0, 10.0], np.concatenate([f, -f]), ys, amplitude=1.0)
    beta = 2 * np.pi * 10.0 / SUBSONIC
    s_r = float(tg.irregularity.wavenumber_psd(IRREGULARITY["model"], [beta], roughness="low").values[0])
    w2 = (2 * np.pi * f[:, None]) ** 2
    n = f.size
    for name in "uvw":
        v = s[name].values
        quasi = 2 * np.abs(v[0, :n]) ** 2
        dynamic = (np.abs(v[1, :n]) ** 2 + np.abs(v[1, n:]) ** 2) * s_r * 2 * beta
        np.testing.assert_allclose(ps[f"{name}_quasi_static_displacement"].values, quasi, rtol=1e-9)
        np.testing.assert_allclose(ps[f"{name}_displacement"].values, quasi + dynamic, rtol=1e-9)
        np.testing.assert_allclose(ps[f"{name}_velocity"].values, w2 * (quasi + dynamic), rtol=1e-9)
        np.testing.assert_allclose(ps[f"{name}_acceleration"].values, w2**2 * (quasi + dynamic), rtol=1e-9)


def test_power_spectra_of_the_ground_quasi_static_part_against_the_closed_form_half_space(half_space_power):
    """The quasi-static part of power_spectra's ground w, u, v (the single wheelset's weight P at x = 0) against
    2 |P w~(beta, omega) / c|^2 at beta = -omega / c, w~ of half_space_rows (the closed forms: nothing of tgvkit).
    Measured: u 6.2e-6, v 1.9e-4, w 2.0e-5 of each offset's largest value; allowed 2e-3 (u, w) and 1e-2 (v), twice
    the spectra's tolerances (the square doubles a relative error)."""
    args, f, ys, ps = half_space_power
    vehicle, track, ground, c = args
    beta = -2 * np.pi * f / c
    rows = half_space_rows(track, ground, beta, 2 * np.pi * f, ys)
    p = vehicle.axle_load
    for name, tol in (("u", 2e-3), ("v", 1e-2), ("w", 2e-3)):
        ref = 2 * np.abs(p * rows[name] / c) ** 2
        error = np.abs(ps[f"{name}_quasi_static_displacement"].values - ref).max(axis=1) / ref.max(axis=1)
        assert error.max() < tol, (name, error)


EI, RAIL_MASS, K = 1.26e7, 120.0, 3.5e8  # the Winkler beam of tests/test_spectra.py


def test_rail_spectra_are_the_fourier_transform_of_the_pass_by_history(mk3):
    """A second route, through the time domain, to displacement_spectra's rail spectrum and pass_by_spectrum: the
    rail at a fixed point x0 as a train passes at c is w(t) = sum_l P_l w1(x0 - c t - a_l), w1(xi) the deflection
    profile of one unit load in its moving frame (tg.track.moving_load, x positive ahead), wheelset l at a_l
    (ahead positive) at t = 0. Its Fourier transform S(omega) = int w(t) exp(-i omega t) dt (exp(+i omega t)
    convention), by the change of variable xi = x0 - c t - a_l, is sum_l (P_l / c) exp(-i omega (x0 - a_l) / c)
    int w1(xi) exp(i omega xi / c) d xi, the last integral by the trapezoid rule over the profile on +-12 m (steps
    of 1 cm). The Mk3 coach and a single-wheelset vehicle behind it (15 m: unequal loads, an asymmetric train) at
    30 m/s on a Winkler beam with a viscous pad (an asymmetric profile, so that a wrong sign of the Doppler phase
    shows), observed at x0 = 2.5 m.

    The profile falls to 2e-7 of w1(0) at +-12 m (exp(-lambda |xi|), lambda ~ 1.6 rad/m, would give 5e-9: the rest is
    moving_load's grid), and the trapezoid rule on this smooth profile converges faster than any power of the step
    (steps of 5 mm change S by 1.1e-9). Measured 2.0e-7 (displacement_spectra, pass_by_spectrum) of each frequency's
    value, the profile's own floor; 1e-5 allowed (moving_load's grid is held to 1e-4 by tests/test_track.py). The
    conjugate (exp(+i omega t) read as exp(-i omega t)) is 119-200 % off, the axle phases reversed 56-91 % (but at
    33 Hz, where they coincide)."""
    track = dataclasses.replace(tg.examples.winkler_track(K, EI, RAIL_MASS), pad_damping=4.0e4)
    train = tg.Train((mk3, single_wheelset()), spacing=15.0)
    c, x0 = 30.0, 2.5
    f = np.array([-20.3, 3.1, 7.5, 12.3, 33.0])
    omega = 2 * np.pi * f
    xi = np.linspace(-12.0, 12.0, 2401)
    w1 = tg.track.moving_load(track, None, c, x=xi)["rail"].values
    step = xi[1] - xi[0]
    kernel = np.exp(1j * np.outer(omega, xi) / c) * w1
    integral = (kernel.sum(axis=1) - 0.5 * (kernel[:, 0] + kernel[:, -1])) * step
    a, p = train.wheelset_positions, train.wheelset_loads
    phases = np.exp(-1j * np.outer(omega, x0 - a) / c) * p / c  # (frequency, wheelset)
    expected = phases.sum(axis=1) * integral
    got = tg.spectra.displacement_spectra(train, track, None, c, [0.0], f, [0.0], x=x0)["rail"].values[0]
    np.testing.assert_allclose(got, expected, rtol=1e-5)
    assert np.abs(got / np.conj(expected) - 1).max() > 1.0  # the convention is seen
    reversed_axles = (np.exp(-1j * np.outer(omega, x0 + a) / c) * p / c).sum(axis=1) * integral
    assert np.abs(got / reversed_axles - 1).max() > 0.1
    pb = tg.spectra.pass_by_spectrum(train, track, None, c, f, x=x0)
    first = [i for i, m in enumerate(train.wheelset_members) if m[0][0] == 0]
    for name, idx in (("train", slice(None)), ("wheelset", [0]), ("bogie", [0, 1]), ("vehicle", first)):
        np.testing.assert_allclose(pb[name].values, np.abs(phases[:, idx].sum(axis=1) * integral), rtol=1e-5)


# ====================================================================================== ground


def test_load_response_of_a_static_square_load_is_boussinesq():
    """u, v, w on the surface of a half-space (seed 003's soil, loss factor 0.05: elastic at 0 Hz) under a unit
    vertical force spread uniformly over a 0.6 m square (half_length = half_width = 0.3 m), at rest, 0 Hz, at points
    off both axes (3.6-7.8 m away). Reference: Boussinesq's surface displacements of a point load, written here,
    w = (1 - nu) / (2 pi mu r) and u_r = -(1 - 2 nu) / (4 pi mu r) towards the load (u = u_r x / r, v = u_r y / r),
    averaged over the square: the mean of f over a square of half-side a is f + (a^2 / 6) Laplacian(f) + O(a^4), and
    in the plane Laplacian(1 / r) = 1 / r^3 while x / r^2 and y / r^2 are harmonic. tests/test_ground.py checks u
    and v against the Hankel transform at 20 Hz only (the FFT sum); this is the static field.

    What is left is O((a / r)^4) = 5e-5 at most; measured 9.1e-6 (w), 1.5e-5 (u), 8.9e-6 (v). Allowed 2e-4
    (without the square's correction w is 1.2e-3 off; u_r away from the load 200 %)."""
    ground = tg.Ground((), tg.Layer(math.inf, 146e6, 0.28, 2000.0, 0.05))
    mu, nu = ground.base.shear_modulus, ground.base.poisson_ratio
    x, y, a = np.array([-4.0, 3.0, 6.0]), np.array([2.0, 5.0]), 0.3
    with warnings.catch_warnings():
        warnings.simplefilter("error", tg.ground.GridWarning)  # a grid the checks accept
        ds = tg.ground.load_response(
            ground, 0.0, x=x, offset=y, n=512, dbeta=0.1, dgamma=0.1, half_length=a, half_width=a
        )
    xx, yy = np.meshgrid(x, y, indexing="ij")
    r = np.hypot(xx, yy)
    w = (1 - nu) / (2 * np.pi * mu * r) * (1 + a**2 / (6 * r**2))
    u_r = -(1 - 2 * nu) / (4 * np.pi * mu * r)
    for name, ref in (("w", w), ("u", u_r * xx / r), ("v", u_r * yy / r)):
        got = ds[name].values[0]
        np.testing.assert_allclose(got, ref, rtol=2e-4)


# ====================================================================================== coupling


def lateral_half_space_compliances(k, omega, soil):
    """(G_rr, G_tt) [m3 N-1] of the hysteretic half-space: horizontal displacement per horizontal traction along the
    wavevector, nu_S / (mu* D) (the P-SV pair of G_zz = nu_P / (mu* D), D as in half_space_compliances; statically
    (1 - nu) / (mu k), Boussinesq-Cerruti), and across it, 1 / (mu* nu_S) (antiplane shear: tau = mu* du/dz with
    u ~ exp(-nu_S z); statically 1 / (mu k))."""
    youngs, nu, rho, eta = soil
    mu = youngs / (2 * (1 + nu)) * (1 + 1j * eta * np.sign(omega))
    r = (1 - 2 * nu) / (2 * (1 - nu))
    ks2 = rho * omega**2 / mu
    nu_p, nu_s = np.sqrt(k**2 - r * ks2), np.sqrt(k**2 - ks2)
    d = 4 * k**2 * (1 - ((1 + r) * k**2 - r * ks2) / (nu_p * nu_s + k**2)) - ks2
    return nu_s / (mu * d), 1 / (mu * nu_s)


def test_lateral_strip_compliance_against_the_closed_form_half_space():
    """The lateral strip compliance (load="lateral": a horizontal load across the track spread over |y| <= b, the
    displacement matched on the centre line), H_lat = (1/pi) int_0^inf G_yy sinc(gamma b) d gamma with
    G_yy = (gamma^2 G_rr + beta^2 G_tt) / k^2, of seed 003's half-space, against the closed forms of
    lateral_half_space_compliances (tests/test_track.py checks it against a sum of tgvkit's own kernel only).

    1. At rest on the elastic half-space, scipy's adaptive quadrature of the static integrand ((1 - nu) gamma^2 +
       beta^2) / (mu k^3) on [0, 40] and QAWF (weight sin) beyond: quad's error estimates are below 1e-10;
       measured 1.1e-14 (tgvkit's static part is in closed form); allowed 1e-8.
    2. Rows of a constant load at 40 m/s (omega = -beta c, subsonic: no pole, and k > |omega| / c_S keeps nu_S off
       zero) on the damped half-space, by midpoint sums on gamma_nodes (steps of 0.02 rad/m to 2000 rad/m, which
       halving and a reach twice as far move by 4e-6): measured 6.2e-7; allowed 2e-4, the bound tests/test_track.py
       sets the lateral compliance against its brute-force sum (with G_tt left out the reference is 33-98 %
       smaller)."""
    from scipy.integrate import quad

    b = 1.35
    elastic = tg.Ground((), tg.Layer(math.inf, 146e6, 0.28, 2000.0, 0.0))
    mu, nu = elastic.base.shear_modulus, elastic.base.poisson_ratio
    for beta in (0.05, 0.3, 1.0, 3.0):

        def integrand(g, beta=beta):
            return ((1 - nu) * g * g + beta * beta) / (mu * (beta * beta + g * g) ** 1.5)

        near, _ = quad(lambda g: integrand(g) * np.sinc(g * b / np.pi), 0.0, 40.0, limit=400, epsabs=0, epsrel=1e-11)
        tail, _ = quad(lambda g: integrand(g) / (g * b), 40.0, np.inf, weight="sin", wvar=b, epsabs=1e-20)
        got = complex(tg.coupling.strip_compliance(elastic, [beta], 0.0, half_width=b, load="lateral").values[0])
        assert got == pytest.approx((near + tail) / np.pi, rel=1e-8)
    ground = tg.examples.seed003_ground()
    soil = soil_of(ground)
    beta = np.array([0.05, 0.3, 1.0, 3.0, -0.3, -3.0])
    got = tg.coupling.strip_compliance(ground, beta, 0.0, half_width=b, speed=SUBSONIC, load="lateral").values
    for be, value in zip(beta, got.ravel()):
        om = -be * SUBSONIC
        g, wt = gamma_nodes(be, 0.02, 2000.0)
        k = np.hypot(be, g)
        g_rr, g_tt = lateral_half_space_compliances(k, om, soil)
        ref = np.sum((g * g * g_rr + be * be * g_tt) / k**2 * np.sinc(g * b / np.pi) * wt) / np.pi
        assert value == pytest.approx(ref, rel=2e-4)


# ====================================================================================== interaction


def ballasted_rail_receptance(track, beta, omega):
    """The rail's wavenumber receptance of the ballasted track on a rigid foundation, the sleeper condensed by hand
    (docs/model.md, The track): 1 / (EI* beta^4 - m_R w^2 + k_p* - k_p*^2 / (k_p* + k_B* - (m_S + m_B / 3) w^2)),
    k* = k (1 + i eta sgn omega) + i omega c."""
    s = np.sign(omega)
    t = track
    pad = t.pad_stiffness * (1 + 1j * t.pad_loss_factor * s) + 1j * omega * t.pad_damping
    ballast = t.ballast_stiffness * (1 + 1j * t.ballast_loss_factor * s) + 1j * omega * t.ballast_damping
    sleeper = pad + ballast - (t.sleeper_mass + t.ballast_mass / 3) * omega**2
    ei = t.rail_bending_stiffness * (1 + 1j * t.rail_loss_factor * s)
    return 1 / (ei * beta**4 - t.rail_mass * omega**2 + pad - pad**2 / sleeper)


def moving_rail_receptance(track, speed, frequency, x, *, reach=300.0, width=0.05, order=8):
    """w(x) = (1 / 2 pi) int alpha(beta, Omega - beta c) exp(i beta x) d beta of a harmonic unit load moving at c on
    the rigid-foundation track, x in the moving frame: Gauss-Legendre panels of at most ``width`` over |beta| <=
    reach, with edges at 0 and at Omega / c (where the hysteretic factor jumps), the tail beyond as 1 / (EI beta^4)
    in closed form at x = 0 (elsewhere it oscillates away)."""
    omega_load = 2 * np.pi * frequency
    breaks = np.unique([-reach, 0.0, reach] + ([omega_load / speed] if speed > 0 else []))
    t, w = np.polynomial.legendre.leggauss(order)
    nodes, weights = [], []
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        edges = np.linspace(lo, hi, max(int(np.ceil((hi - lo) / width)), 1) + 1)
        half = 0.5 * np.diff(edges)[:, None]
        nodes.append((0.5 * (edges[:-1, None] + edges[1:, None]) + half * t).ravel())
        weights.append((half * w).ravel())
    beta, weights = np.concatenate(nodes), np.concatenate(weights)
    alpha = ballasted_rail_receptance(track, beta, omega_load - beta * speed)
    out = np.exp(1j * np.outer(np.atleast_1d(x), beta)) @ (alpha * weights) / (2 * np.pi)
    ei, eta = track.rail_bending_stiffness, track.rail_loss_factor
    tail = (1 / (ei * (1 - 1j * eta)) + 1 / (ei * (1 + 1j * eta))) / (3 * reach**3) / (2 * np.pi)
    return out + np.where(np.atleast_1d(x) == 0, tail, 0.0)


def test_rail_receptance_between_wheelsets_against_an_independent_wavenumber_integral(mk3):
    """tg.interaction.rail_receptance of the Mk3 coach's four wheelsets on the seed 000 track (rigid foundation),
    entry (k, l) the rail at wheelset k due to a unit load at wheelset l, i.e. the moving-frame receptance at
    x = a_k - a_l, against moving_rail_receptance (the hand-condensed track, its own Gauss panels): at rest and at
    40 m/s, 10 and 50 Hz. tests/test_interaction.py checks only the diagonal at rest (against
    tg.track.receptance) and the matrix's symmetry.

    The reference converges (panels a fifth as wide: 1e-15; the reach doubled: 8e-10 of the largest entry).
    tgvkit's default grid: measured 4.1e-5 ... 4.5e-5 of the largest entry (its neglected tail, ~3e-5 of w(0),
    tests/test_interaction.py). Allowed 2e-4 (the matrix transposed, x = a_l - a_k, is 0.5-7 % off at 40 m/s)."""
    track = tg.examples.seed000_track()
    a = mk3.wheelset_positions
    for speed in (0.0, 40.0):
        got = tg.interaction.rail_receptance(mk3, track, None, speed, [10.0, 50.0]).values
        for i, f in enumerate((10.0, 50.0)):
            ref = moving_rail_receptance(track, speed, f, (a[:, None] - a[None, :]).ravel()).reshape(a.size, a.size)
            scale = np.abs(ref).max()
            assert np.abs(got[i] - ref).max() < 2e-4 * scale, (speed, f)
            if speed > 0:
                assert np.abs(got[i] - ref.T).max() > 2e-3 * scale  # the convention is seen


# ====================================================================================== time and frequency domains


def harmonic(time, signal, frequency, after, trend=3):
    """Complex amplitude X of ``signal ~ p(t) + Re(X exp(i omega t))`` fitted by least squares over ``time > after``,
    p a polynomial of degree ``trend`` (it takes up what is left of the start's slow transients: the body's 1.8 Hz
    bounce decays over about a second)."""
    m = time > after
    w = 2 * np.pi * frequency
    t = time[m] - time[m].mean()
    basis = np.c_[np.cos(w * time[m]), np.sin(w * time[m]), np.vander(t, trend + 1)]
    c = np.linalg.lstsq(basis, signal[m], rcond=None)[0]
    return c[0] - 1j * c[1]


def test_linearised_run_moves_the_vehicle_as_vehicle_response():
    """Time domain against frequency domain for the vehicle's own displacements (tests/test_timedomain_simulate.py
    does it for the contact force only): the quarter car at 20 m/s over a 10 um, 1 m sinusoid (20 Hz) with the
    Hertz law linearised, on supports every 9 cm (nearly continuous), from tg.timedomain.simulate; the harmonics at
    20 Hz of the body's, the bogie's and the wheelset's displacements against tg.interaction.vehicle_response (per
    unit irregularity, positive down) on the continuous track of the same support per metre, times the
    irregularity's phasor: the profile h = a sin(2 pi x / lambda) is up, its phasor -i a, so the frequency domain's
    downward irregularity is +i a (as for the force there).

    Measured 1.9e-3 (body), 1.7e-3 (bogie), 2.1e-3 (wheelset) of each amplitude: the supports' discreteness and
    the elements, as for the force (0.25 %); allowed 1 % as there (the conjugate phasor is 104-200 % off; the
    amplitudes are 3.8 %, 63 % and 96 % of the irregularity's)."""
    quarter = tg.database.vehicle("Quarter car 1 (Brussels tram)")
    base = tg.timedomain.seed003_track(foundation=False)
    speed, amplitude, wavelength = 20.0, 1e-5, 1.0
    profile = tg.irregularity.sinusoid(
        amplitude=amplitude, wavelength=wavelength, dx=wavelength / 40, profile_length=12.0
    )
    r = tg.timedomain.simulate(
        quarter,
        finely_supported(base, 8),
        speed,
        irregularity=profile,
        distance=10.0,
        contact="linear",
        elements_per_bay=2,
    )
    f = speed / wavelength
    fd = tg.interaction.vehicle_response(quarter, continuous(base), None, speed, [f])
    for dof in r.dof.values:
        td = harmonic(r.time.values, r.displacement.sel(dof=dof).values, f, after=0.3)
        ref = 1j * amplitude * complex(fd.sel(dof=dof).values[0])
        assert abs(td - ref) < 1e-2 * abs(ref), (dof, td, ref)


# ====================================================================================== free field

SOIL = tg.Ground((), tg.Layer(math.inf, 146e6, 0.28, 2000.0, 0.05))  # tests/test_freefield.py's half-space


def test_displacement_velocity_and_acceleration_of_a_harmonic_force():
    """F = F0 sin(2 pi f t) from t = 0 at the origin, receivers off both axes: after the start-up the outputs of
    tg.freefield.ground_velocity (displacement, velocity, acceleration; u, v, w) are the steady state of the
    transfer functions, taken here from tg.ground.point_load_response (the Hankel transform by its own grid and
    midpoint rule, an independent quadrature of the compliances), resolved on x and y: u = radial x / r,
    v = radial y / r. F's phasor is -i F0 (exp(+i omega t)), so the displacement's is H (-i F0), the velocity's
    i omega times that and the acceleration's -omega^2 times it: amplitude and phase, fitted over the last second of
    the forcing. (tests/test_freefield.py checks the vertical velocity's amplitude this way, the horizontal
    components against Boussinesq's static field, and the acceleration against differences of the velocity.)

    Measured: the displacement 5.1e-4, the velocity 7.2e-4 and the acceleration 1.8e-3 of each complex amplitude
    (the two quadratures' difference, 2e-3 by tests/test_freefield.py); allowed 5e-3 as for w there (a flipped
    component is 200 % off, u and v swapped 33 %)."""
    dt, f, f0 = 1e-3, 20.0, 1e3
    t = np.arange(0.0, 2.0, dt)
    forces = xr.DataArray(
        (f0 * np.sin(2 * np.pi * f * t))[:, None], dims=("time", "source"), coords={"time": t, "x": ("source", [0.0])}
    )
    receivers = np.array([[3.0, 4.0], [-6.0, 8.0]])
    out = tg.freefield.ground_velocity(
        forces, SOIL, receivers, max_frequency=40.0, quantities=("displacement", "velocity", "acceleration")
    )
    r = np.hypot(receivers[:, 0], receivers[:, 1])
    plr = tg.ground.point_load_response(SOIL, [f], r)
    omega = 2 * np.pi * f
    time = out.time.values
    late = (time > 1.0) & (time <= t[-1])
    transfer = {
        "u": plr["radial"].values[0] * receivers[:, 0] / r,
        "v": plr["radial"].values[0] * receivers[:, 1] / r,
        "w": plr["w"].values[0],
    }
    for name, h in transfer.items():
        displacement = h * (-1j * f0)
        for quantity, expected in (
            (f"{name}_displacement", displacement),
            (name, 1j * omega * displacement),
            (f"{name}_acceleration", -(omega**2) * displacement),
        ):
            series = out[quantity].values
            got = np.array([harmonic(time[late], series[late, j], f, after=-np.inf, trend=0) for j in range(2)])
            np.testing.assert_allclose(got, expected, rtol=5e-3, err_msg=quantity)


# ====================================================================================== indicators


def velocity_history(values, fs, dims, coords=None):
    values = np.asarray(values, dtype=float)
    axis = dims.index("time")
    t = np.arange(values.shape[axis]) / fs
    return xr.DataArray(
        values, dims=dims, coords={"time": ("time", t, {"units": "s"}), **(coords or {})}, attrs={"units": "m s-1"}
    )


def test_ppv_is_the_largest_magnitude_of_the_samples_in_any_layout():
    """PPV per component and the vector peak against a brute-force computation written here (numpy: the largest
    |v| over time, and the largest sqrt(u^2 + v^2 + w^2) over time, per offset), on random noise in a layout where
    time is neither first nor last (tests/test_indicators.py checks a sine's crest and u = A cos, w = A sin). Both
    sides pick the same samples: 1e-15."""
    rng = np.random.default_rng(24)
    data = rng.standard_normal((3, 500, 4)) * np.array([1e-3, 3e-4, 2e-3])[:, None, None]
    vel = velocity_history(
        data, 500.0, ("component", "time", "offset"), {"component": ["x", "y", "z"], "offset": [2.0, 5.0, 10.0, 20.0]}
    )
    out = tg.indicators.ppv(vel, component_dim="component")
    np.testing.assert_allclose(out["ppv"].transpose("component", "offset").values, np.abs(data).max(axis=1), rtol=1e-15)
    np.testing.assert_allclose(out["ppv_vector"].values, np.sqrt((data**2).sum(axis=0)).max(axis=0), rtol=1e-15)
    plain = tg.indicators.ppv(vel.isel(component=2))
    np.testing.assert_allclose(plain.values, np.abs(data[2]).max(axis=0), rtol=1e-15)


def test_kb_f_max_of_a_velocity_step_is_the_largest_value_of_its_closed_form():
    """KB_F,max of a velocity step v = 1 m/s from t = 0 (DIN 4150-2: the weighting s / (s + w0), w0 = 2 pi 5.6 Hz,
    then the running mean square with tau = 0.125 s): the weighted step is exp(-w0 t), its running mean square
    (exp(-t / tau) - exp(-2 w0 t)) / (2 w0 tau - 1), whose largest value is at t* = ln(2 w0 tau) / (2 w0 - 1 / tau)
    (tests/test_indicators.py checks kb_f_max against a sine's closed form, and kb_f of this step). The sampled step
    starts half a sample early for the band-limited weighting: the closed form times exp(-w0 dt / 2) (first order
    in w0 dt); the maximum is flat (second order), so the samples' 1 ms grid and what is left of the start are
    measured 1.8e-4 at 1 kHz; allowed 1e-3 (a mean square over tau / 2 or 2 tau is 33 % and 24 % off)."""
    fs, f0, tau = 1000.0, 5.6, 0.125
    w0 = 2 * np.pi * f0
    t_star = math.log(2 * w0 * tau) / (2 * w0 - 1 / tau)
    peak = math.sqrt((math.exp(-t_star / tau) - math.exp(-2 * w0 * t_star)) / (2 * w0 * tau - 1))
    peak *= math.exp(-w0 / fs / 2)
    got = float(tg.indicators.kb_f_max(velocity_history(np.ones(2000), fs, ("time",)), f0=f0, tau=tau))
    assert got == pytest.approx(peak, rel=1e-3)


# ====================================================================================== irregularity and contact


def test_aar_psd_integrates_to_the_published_variances():
    """tg.irregularity.psd("aar") integrated here by scipy's quad over the wavelengths 1.5-300 m (not by
    tg.irregularity.variance) against seed 004 Table 1's published variances sigma^2 = 4.93, 8.65, 15.33, 27.37,
    49.27 [1e-4 m2] for classes 6 ... 2 (printed to 3-4 digits: 1.5e-3, as tests/test_irregularity.py allows
    tg.irregularity.variance). A second reference for psd itself beside its equation: measured 9.9e-4 (class 6,
    printed to 3 digits), 3e-4 ... 4.8e-4 (the others)."""
    from scipy.integrate import quad

    published = {6: 4.93, 5: 8.65, 4: 15.33, 3: 27.37, 2: 49.27}
    for cls, sigma2 in published.items():
        integral, _ = quad(
            lambda phi, cls=cls: float(tg.irregularity.psd("aar", [phi], track_class=cls).values[0]),
            1 / 300,
            1 / 1.5,
            limit=200,
            epsrel=1e-10,
            points=[0.01, 0.05, 0.2],
        )
        assert integral / 1e-4 == pytest.approx(sigma2, rel=1.5e-3), cls


def test_profile_harmonics_carry_the_psd():
    """A random profile (tg.irregularity.profile, model "fra", 400 m, dx = 5 cm, band 0.01-2 cycles/m) is a sum of
    harmonics of 1 / length with random phases and amplitudes sqrt(2 dphi S(phi_k)), dphi = 1 / length, inside the
    band and none outside (the one-sided PSD's definition, seed 001 eq. 20): every harmonic's amplitude from numpy's
    FFT of the samples against that (tests/test_irregularity.py checks one harmonic of an AAR profile and
    Parseval's sum). The samples are the harmonics' sum exactly: round-off (measured 5e-14); 1e-9 allowed; the
    phases are not all alike (a profile of cosines would fail the last line)."""
    length, dx, band = 400.0, 0.05, (0.01, 2.0)
    h = tg.irregularity.profile("fra", length, dx, seed=11, band=band, roughness="high")
    n = h.size
    spectrum = np.fft.rfft(h.values) / n
    phi = np.arange(spectrum.size) / length
    inside = (phi >= band[0] * (1 - 1e-12)) & (phi <= band[1] * (1 + 1e-12))
    expected = np.sqrt(2 / length * tg.irregularity.psd("fra", phi[inside], roughness="high").values)
    np.testing.assert_allclose(2 * np.abs(spectrum[inside]), expected, rtol=1e-9)
    assert np.abs(spectrum[~inside]).max() < 1e-9 * expected.min()
    phases = np.angle(spectrum[inside])
    assert np.std(np.cos(phases)) > 0.5 and abs(np.mean(np.exp(1j * phases))) < 0.1


def test_plate_defect_is_the_path_of_a_wheel_rolling_over_the_plate():
    """tg.irregularity.plate_defect as geometry rather than seed 004's eq. (4): the height of the wheel's lowest
    point as a rigid wheel of radius R rolls over a flat plate of height h and length l (the plateau, between its
    corners at x0 + l0 and x0 + l0 + l), brute force: at each wheel position x the wheel rests on whichever point of
    the rail or of the plate's top (sampled every 0.1 mm, corners included) lifts it most, z(x) = max(0,
    max_s [h + sqrt(R^2 - (x - s)^2) - R]). tests/test_defects.py checks the samples against eq. (4) itself. The
    corners are sampled exactly, so the lift is exact where a corner carries the wheel; over the plateau the nearest
    sample of the top lies up to delta = 0.05 mm from the wheel, which lowers it by delta^2 / (2 R) = 2.7e-9 m at
    most (measured 4.9e-10 m): 5e-9 m allowed, 5e-7 of the plate's height (a wheel of twice the radius gives a
    profile up to 8 mm different)."""
    radius, height, length, start = 0.457, 0.010, 0.050, 0.3
    defect = tg.irregularity.plate_defect(
        wheel_radius=radius, height=height, length=length, start=start, dx=5e-4, profile_length=1.0
    )
    x = defect["distance"].values
    l0 = math.sqrt(height * (2 * radius - height))
    top = np.unique(np.concatenate([np.arange(start + l0, start + l0 + length, 1e-4), [start + l0 + length]]))
    gap = np.abs(x[:, None] - top[None, :])
    lift = np.where(gap < radius, height + np.sqrt(np.clip(radius**2 - gap**2, 0.0, None)) - radius, -np.inf)
    z = np.maximum(0.0, lift.max(axis=1))
    np.testing.assert_allclose(defect.values, z, rtol=0, atol=5e-9)
    assert np.count_nonzero(z) > 200  # the climb, the plateau and the fall are all sampled


def test_linearised_hertz_stiffness_of_the_mk3_wheelset_is_table_8():
    """The linearised Hertz stiffness of a wheel (seed 001 eq. 31, k = 3/2 N0^(1/3) K_H^(2/3)) of the Mk3 coach
    (P0 = 79169.3 N per axle, two wheels in parallel, worn tyre, R = 0.457 m) against seed 000 Table 8's printed
    2.42e9 N/m (three digits: 1 %, as tests/test_contact.py allows hertz_stiffness; the tangent at a wrong load,
    say the axle load on one wheel, is 26 % off; measured 2.7e-4). tests/test_contact.py checks it against a central
    difference of the nonlinear law only."""
    kh = tg.contact.hertz_constant(0.457, tyre="worn")
    per_wheelset = 2 * tg.contact.linearised_hertz_stiffness(kh, 79169.3 / 2)
    assert per_wheelset == pytest.approx(2.42e9, rel=0.01)
