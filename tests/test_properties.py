"""Physical laws that every realistic input must obey (passivity, reciprocity, symmetry, scaling), checked
with hypothesis on random grounds, tracks, vehicles and spectra.

Each property says in a comment why it must hold. The inputs come from realistic ranges: Young's moduli
5e6-5e8 Pa, Poisson ratios 0.2-0.45, densities 1500-2300 kg/m3, layer thicknesses 0.5-10 m, loss factors
0.02-0.2, 1-3 layers over a half-space; tracks with every seed 000 (Table 6) value scaled by 0.5-2;
frequencies 1-100 Hz; speeds 5-60 m/s.

Two hypothesis profiles, chosen by the environment variable ``HYPOTHESIS_PROFILE``:

- ``ci`` (default): a few examples per property, derandomized (the same cases on every run), the whole
  file in well under a minute;
- ``long``: a hundred times as many (about 19 000 in all), random, for hunting failures (about five
  minutes on two cores)::

      HYPOTHESIS_PROFILE=long python -m pytest tests/test_properties.py --hypothesis-show-statistics

A property that found a defect in the code stays here as ``xfail(strict=True)`` with its minimal failing
case as an ``@example``, so that it fails in every profile until the code is fixed (and then XPASSes,
which fails the run: remove the mark).
"""

import dataclasses
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import tgvkit as tg

INF = math.inf

settings.register_profile(
    "ci", max_examples=10, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "long", max_examples=1000, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow]
)
PROFILE = settings.get_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def budget(share):
    """Settings for one property: ``share`` times the profile's number of examples (costly ones get less).

    Applied per test (as the parent of each test's settings) instead of ``settings.load_profile``, so that
    importing this module leaves the other modules' hypothesis tests as they are.
    """
    return settings(PROFILE, max_examples=max(1, round(PROFILE.max_examples * share)))


# ------------------------------------------------------------------ strategies


def layers(thickness):
    return st.builds(
        tg.Layer,
        thickness=thickness,
        youngs_modulus=st.floats(5e6, 5e8),
        poisson_ratio=st.floats(0.2, 0.45),
        density=st.floats(1500.0, 2300.0),
        loss_factor=st.floats(0.02, 0.2),
    )


half_space_layers = layers(st.just(INF))
grounds = st.builds(
    tg.Ground, layers=st.lists(layers(st.floats(0.5, 10.0)), min_size=1, max_size=3).map(tuple), base=half_space_layers
)
half_spaces = st.builds(tg.Ground, layers=st.just(()), base=half_space_layers)
frequencies = st.floats(1.0, 100.0)
speeds = st.floats(5.0, 60.0)
# a wavenumber [rad/m]: 0 or 1e-3 ... 10 in magnitude, either sign
wavenumbers = st.one_of(st.just(0.0), st.floats(1e-3, 10.0), st.floats(-10.0, -1e-3))

SEED_TRACK = tg.examples.seed000_track()
TRACK_FIELDS = (
    "rail_mass",
    "rail_bending_stiffness",
    "rail_loss_factor",
    "pad_stiffness",
    "pad_loss_factor",
    "sleeper_mass",
    "ballast_mass",
    "ballast_stiffness",
    "ballast_loss_factor",
    "half_width",
)
STIFFNESSES_AND_MASSES = (
    "rail_mass",
    "rail_bending_stiffness",
    "pad_stiffness",
    "sleeper_mass",
    "ballast_mass",
    "ballast_stiffness",
)


def around_seed_track(name):
    """The seed 000 (Table 6) value of a track field times a factor of 0.5 ... 2."""
    value = getattr(SEED_TRACK, name)
    return st.floats(0.5, 2.0).map(lambda factor: factor * value)


tracks = st.builds(tg.BallastedTrack, **{name: around_seed_track(name) for name in TRACK_FIELDS})

VEHICLE_NAMES = list(tg.database.vehicles()["name"])

SEED_GROUND = tg.examples.seed000_ground()


def scaled_ground(ground, *, modulus=1.0, density=1.0, length=1.0):
    """The ground with every Young's modulus, density and thickness multiplied by the factors given."""

    def one(layer):
        return dataclasses.replace(
            layer,
            youngs_modulus=layer.youngs_modulus * modulus,
            density=layer.density * density,
            thickness=layer.thickness * length,
        )

    return tg.Ground(tuple(one(layer) for layer in ground.layers), one(ground.base))


def gzz(ground, k, f, **kw):
    return tg.ground.vertical_compliance(ground, np.atleast_1d(k), np.atleast_1d(f), **kw).values


# ------------------------------------------------------------------ ground

K_GRID = np.concatenate([[0.0], np.geomspace(1e-3, 60.0, 40)])


@budget(2)
@example(ground=SEED_GROUND, f=10.0)
@given(ground=grounds, f=frequencies)
def test_vertical_compliance_is_finite_passive_and_real_in_time(ground, f):
    w = gzz(ground, K_GRID, [f, -f])
    assert np.isfinite(w).all()
    # passivity: a traction p exp(i(omega t + k.x)) does the mean work (1/2) Re(conj(p) i omega w)
    # = -(omega/2) Im(w/p) |p|^2 per unit area; a damped ground absorbs energy at every wavenumber, so with
    # exp(+i omega t) Im(w/p) < 0 for omega > 0 (seed 000 checked first: -6.3e-9 at k = 0, 10 Hz)
    assert (w[0].imag < 0).all(), K_GRID[w[0].imag >= 0]
    # a real field: w(-omega) = conj(w(omega)), the hysteretic loss following sign(omega) (same arithmetic)
    np.testing.assert_allclose(w[1], np.conj(w[0]), rtol=1e-12)


@budget(2)
@example(ground=SEED_GROUND, f=14.0, beta=0.7, gamma=0.3, depth=1.2)
@given(ground=grounds, f=frequencies, beta=wavenumbers, gamma=wavenumbers, depth=st.floats(0.0, 12.0))
def test_flexibility_reciprocity_symmetry_and_passivity(ground, f, beta, gamma, depth):
    def flex(b, g, freq, source=0.0, receiver=0.0):
        return tg.ground.flexibility(ground, [b], [g], freq, source_depth=source, receiver_depth=receiver).values[
            :, :, 0, 0, 0
        ]

    g0 = flex(beta, gamma, f)
    assert np.isfinite(g0).all()
    scale = np.abs(g0).max()
    # round-off only, but that of a layered stack: near the static switch of a layer ((omega / (k cS))^2 ~ 1e-4)
    # a stiff layer over a soft one loses ~1e-10 (measured 2.5e-10 for a 300 MPa layer over 5 MPa): 1e-8
    tol = {"rtol": 1e-8, "atol": 1e-10 * scale}
    # reciprocity (Betti): u_i at the receiver due to p_j at the source equals u_j at the source due to p_i
    # at the receiver; in the transform domain the exchange also reverses (beta, gamma):
    # G_ij(beta, gamma; z2 <- z1) = G_ji(-beta, -gamma; z1 <- z2). Checked on seed 000 first; with z1 = z2 it
    # makes the vertical-horizontal coupling antisymmetric at the same (beta, gamma): G_xz = -G_zx, G_yz = -G_zy
    # (each carries a factor i k_x / k or i k_y / k), and G_xy = G_yx
    np.testing.assert_allclose(g0, flex(-beta, -gamma, f).T, **tol)
    np.testing.assert_allclose(g0[0, 2], -g0[2, 0], **tol)
    np.testing.assert_allclose(g0[1, 2], -g0[2, 1], **tol)
    np.testing.assert_allclose(g0[0, 1], g0[1, 0], **tol)
    # (a plane at depth d splits a layer, and a sublayer of thickness d costs ~1e-16 / (k d) of round-off: up to
    # 1e-8 of the driving-point value, at d ~ 1e-7 m, just above where the code puts the plane on the interface)
    np.testing.assert_allclose(
        flex(beta, gamma, f, depth, 0.0), flex(-beta, -gamma, f, 0.0, depth).T, rtol=1e-6, atol=1e-7 * scale
    )
    # mirror symmetry of a horizontally layered ground: x -> -x flips beta and the sign of u and p_x,
    # G(-beta, gamma) = Sx G Sx; likewise y -> -y with Sy
    sx, sy = np.diag([-1.0, 1.0, 1.0]), np.diag([1.0, -1.0, 1.0])
    np.testing.assert_allclose(flex(-beta, gamma, f), sx @ g0 @ sx, **tol)
    np.testing.assert_allclose(flex(beta, -gamma, f), sy @ g0 @ sy, **tol)
    # a real field: G(beta, gamma, -omega) = conj G(-beta, -gamma, omega) (hysteretic loss with sign(omega))
    np.testing.assert_allclose(flex(beta, gamma, -f), np.conj(flex(-beta, -gamma, f)), **tol)
    # passivity of a driving point (source and receiver on one plane, here buried at `depth`): the mean power
    # -(omega/2) p^H [(G - G^H) / 2i] p is >= 0 for every traction vector p, so the anti-Hermitian part is
    # negative semidefinite for omega > 0
    for source in (0.0, depth):
        m = flex(beta, gamma, f, source, source)
        anti = (m - m.conj().T) / 2j
        assert np.linalg.eigvalsh(anti).max() <= 1e-12 * np.abs(m).max()
    # G_zz is axisymmetric: the radial compliance at k = |(beta, gamma)| (k from np.hypot here and in
    # flexibility, but the stack's round-off as above between the two code paths)
    np.testing.assert_allclose(g0[2, 2], gzz(ground, math.hypot(beta, gamma), f)[0, 0], rtol=1e-8)


@budget(1.5)
@example(ground=SEED_GROUND, f=0.0, c=20.0)
@given(ground=grounds, f=st.one_of(st.just(0.0), frequencies, frequencies.map(lambda v: -v)), c=speeds)
def test_moving_load_flexibility_is_passive_for_either_sign_of_omega(ground, f, c):
    beta = np.array([-4.0, -0.9, -0.05, 0.05, 0.3, 2.5])
    gamma = np.array([0.0, 0.6])
    moving = tg.ground.flexibility(ground, beta, gamma, f, speed=c).values[:, :, 0]
    assert np.isfinite(moving).all()
    omega = 2 * np.pi * f - beta * c
    # a load moving at c excites each beta at omega = Omega - beta c (MODEL.md section 1): the moving
    # flexibility is the stationary one there (k and the rotation to x, y computed in the kernel for one and
    # in NumPy for the other: an ulp of k moves a stiff-over-soft stack by up to 2.5e-10, so 1e-8)
    for i, b in enumerate(beta):
        still = tg.ground.flexibility(ground, [b], gamma, omega[i] / (2 * np.pi)).values[:, :, 0, 0]
        np.testing.assert_allclose(moving[:, :, i], still, rtol=1e-8, atol=1e-10 * np.abs(still).max())
    # passivity wherever omega != 0: half the wavenumbers have omega < 0, where only k(1 + i eta sign(omega))
    # keeps the ground absorbing energy: sign(omega) Im G_zz < 0
    keep = omega != 0
    assert (np.sign(omega[keep])[:, None] * moving[2, 2, keep].imag < 0).all()


@budget(0.5)
@example(ground=SEED_GROUND, f=10.0)
@given(ground=grounds, f=frequencies)
def test_point_compliance_absorbs_energy(ground, f):
    # the space-domain point compliance: a vertical point load P exp(i omega t) feeds the ground the mean
    # power -(omega/2) Im w(0) |P|^2, so Im w < 0 close to the load, where the hysteretic part of the top
    # layer's Boussinesq term, -eta (1 - nu) / (2 pi mu r), dominates: r = 2% of the shortest shear
    # wavelength and of the thinnest layer. (Not at r ~ h: a thin soft layer on a stiff base heaves up
    # around the load, Re w < 0, found by this test at r = 1.4 h; there Im w changes sign too)
    r = 0.02 * min(ground.min_shear_wave_speed / f, min(layer.thickness for layer in ground.layers))
    w = tg.ground.point_load_response(ground, f, [r])["w"].values[0, 0]
    assert np.isfinite(w) and w.imag < 0


@budget(1)
@given(ground=grounds, f=frequencies, k=st.floats(1e-3, 10.0), s=st.floats(0.1, 10.0), length=st.floats(0.2, 5.0))
def test_ground_flexibility_scales_with_the_moduli_and_the_lengths(ground, f, k, s, length):
    g0 = tg.ground.flexibility(ground, [k], [0.4 * k], f).values
    # moduli and densities times s keep the wave speeds, so every stress per unit displacement grows by s
    stiff = tg.ground.flexibility(scaled_ground(ground, modulus=s, density=s), [k], [0.4 * k], f).values
    np.testing.assert_allclose(stiff * s, g0, rtol=1e-9, atol=1e-12 * np.abs(g0).max())
    # dimensional analysis: thicknesses times L at wavenumbers / L and frequency / L keep k h and omega h / c;
    # the flexibility [m3 N-1] = [m / Pa] then grows by L
    big = tg.ground.flexibility(
        scaled_ground(ground, length=length), [k / length], [0.4 * k / length], f / length
    ).values
    np.testing.assert_allclose(big / length, g0, rtol=1e-9, atol=1e-12 * np.abs(g0).max())


@budget(1)
@example(ground=SEED_GROUND, f=[10.0, 40.0], length=2.0)
@given(ground=grounds, f=st.lists(frequencies, min_size=1, max_size=4, unique=True), length=st.floats(0.2, 5.0))
def test_dispersion_modes_are_ordered_and_bounded(ground, f, length):
    f = np.sort(f)
    c = tg.ground.dispersion(ground, f, modes=3)["phase_velocity"].values
    present = np.isfinite(c)
    cs_half_space = ground.base.shear_wave_speed
    # modes are numbered by speed: strictly increasing in mode number, and a missing mode (below its cut-off)
    # has no faster mode present after it
    with np.errstate(invalid="ignore"):
        assert not (np.diff(c, axis=1) <= 0).any()
    assert not (present[:, 1:] & ~present[:, :-1]).any()
    # a guided (non-leaky) mode is slower than the half-space's shear waves, and no mode is slower than
    # the search's floor of 0.8 times the smallest Rayleigh speed of the layers
    assert (c[present] < cs_half_space).all()
    assert (c[present] > 0.8 * ground.min_rayleigh_speed).all()
    # with the half-space the fastest material, the fundamental mode exists at every frequency (it tends to
    # the half-space's Rayleigh speed as f -> 0 and to the slow layers' as f grows); checked on a dense scan,
    # since the default one can miss it (test_default_dispersion_scan_finds_every_mode)
    if cs_half_space >= max(layer.shear_wave_speed for layer in ground.layers):
        dense = tg.ground.dispersion(ground, f, modes=1, samples=4000)["phase_velocity"].values
        assert np.isfinite(dense[:, 0]).all()
    # the array form is the same search
    np.testing.assert_array_equal(tg.ground.phase_velocities(ground, f, 3), c)
    # dimensional analysis: thicknesses times L and frequencies / L keep omega h / c, hence the phase velocities
    c_big = tg.ground.dispersion(scaled_ground(ground, length=length), f / length, modes=3)["phase_velocity"].values
    np.testing.assert_allclose(c_big, c, rtol=1e-9)


@budget(1)
@given(ground=half_spaces, f=st.lists(frequencies, min_size=1, max_size=4, unique=True))
def test_half_space_mode_is_its_rayleigh_speed(ground, f):
    layer = ground.base
    c = tg.ground.dispersion(ground, f, modes=2)["phase_velocity"].values
    # a homogeneous half-space has no length scale: one non-dispersive Rayleigh wave and no higher mode
    np.testing.assert_allclose(c[:, 0], layer.rayleigh_speed, rtol=1e-10)
    assert np.isnan(c[:, 1]).all()
    # and that speed is the root of Rayleigh's equation (2 - x^2)^2 = 4 sqrt(1 - x^2) sqrt(1 - x^2 cS^2/cP^2),
    # x = cR / cS, within Viktorov's estimate (0.862 + 1.14 nu)/(1 + nu) (better than 0.5% for nu in 0.2-0.45)
    x2 = (layer.rayleigh_speed / layer.shear_wave_speed) ** 2
    ratio2 = (layer.shear_wave_speed / layer.compression_wave_speed) ** 2
    assert (2 - x2) ** 2 - 4 * math.sqrt(1 - x2) * math.sqrt(1 - x2 * ratio2) == pytest.approx(0.0, abs=1e-12)
    nu = layer.poisson_ratio
    assert math.sqrt(x2) == pytest.approx((0.862 + 1.14 * nu) / (1 + nu), rel=5e-3)


# a soft layer over a half-space of nearly the same shear wave speed (36.4 and 37.2 m/s): modes 1 and 2 at
# 44 Hz are 36.477 and 36.619 m/s (disba agrees to 1e-6), the default scan returns 36.85 and 37.16
# (modes 3 and 4), mislabelled as modes 1 and 2
CLOSE_CONTRAST = tg.Ground(
    (tg.Layer(8.0, 5e6, 0.255859375, 1500.0, 0.125),), tg.Layer(INF, 5e6, 0.201171875, 1500.0, 0.125)
)
# a stiff crust over a soft layer over a stiff half-space (cS 198, 38 and 198 m/s): at 2.25 Hz, next to an
# osculation of modes 0 and 1, they are 153.6 and 171.9 m/s, one bracket apart; the default scan
# (40 points) sees no sign change and returns NaN for both: no fundamental mode at all
SOFT_SANDWICH = tg.Ground(
    (tg.Layer(1.0, 147331549.0, 0.25, 1500.0, 0.125), tg.Layer(6.0, 6446678.0, 0.375, 1629.0, 0.125)),
    tg.Layer(INF, 162065070.0, 0.375, 1500.0, 0.125),
)


@budget(0.5)
@example(ground=CLOSE_CONTRAST, f=44.0)
@example(ground=SOFT_SANDWICH, f=2.25)
@given(ground=grounds, f=frequencies)
def test_default_dispersion_scan_finds_every_mode(ground, f):
    # the modes are the sign changes of the secular function; a scan of 4000 points in slowness resolves
    # modes a relative 1e-4 apart, so the default scan must find the same first three (to Brent's tolerance)
    c = tg.ground.dispersion(ground, [f], modes=3)["phase_velocity"].values
    dense = tg.ground.dispersion(ground, [f], modes=3, samples=4000)["phase_velocity"].values
    np.testing.assert_array_equal(np.isnan(c), np.isnan(dense))
    np.testing.assert_allclose(c[np.isfinite(c)], dense[np.isfinite(dense)], rtol=1e-9)


@budget(0.5)
@example(ground=SEED_GROUND, f=10.0, exponent=160.0)
@given(ground=grounds, f=frequencies, exponent=st.floats(6.0, 320.0))
def test_compliance_is_continuous_at_k_zero(ground, f, exponent):
    # MODEL.md section 2: the limit k -> 0 must be exact, not NaN. G_zz depends on k^2 and is smooth at k = 0
    # for omega != 0 (plane P waves), so k <= 1e-6 changes it by O((k / k_wave)^2) < 1e-6
    k = 10.0**-exponent
    w = gzz(ground, [0.0, k], f)[0]
    np.testing.assert_allclose(w[1], w[0], rtol=1e-6)


@budget(0.5)
@example(ground=SEED_GROUND, exponent=16.0)
@given(ground=grounds, exponent=st.floats(9.0, 300.0))
def test_static_compliance_tends_to_the_half_space_boussinesq_limit(ground, exponent):
    # a static load of long wavelength 2 pi / k reaches deep into the half-space: w/pz -> (1 - nu)/(mu k) of
    # the base (Boussinesq), the layers adding a finite O(h / M), a relative O(k h mu_base / M) < 1e-5 here
    # (moving quasi-static loads meet omega = 0 at beta = 0, MODEL.md section 2)
    k = 10.0**-exponent
    base = ground.base
    got = gzz(ground, [k], 0.0)[0, 0]
    assert np.isfinite(got)
    assert k * got.real == pytest.approx((1 - base.poisson_ratio) / base.shear_modulus, rel=1e-4)


# ------------------------------------------------------------------ track


def scaled_track(track, s):
    return dataclasses.replace(track, **{name: getattr(track, name) * s for name in STIFFNESSES_AND_MASSES})


@budget(2)
@example(track=SEED_TRACK, f=10.0, x=1.0, s=3.0)
@given(track=tracks, f=frequencies, x=st.floats(0.0, 20.0), s=st.floats(0.1, 10.0))
def test_rigid_receptance_is_passive_symmetric_and_scales(track, f, x, s):
    xs = [0.0, x, -x]
    rec = tg.track.receptance(track, None, f, x=xs)
    assert rec.attrs["method"] == "residues"
    w = rec["rail"].values[0]
    assert np.isfinite(w).all()
    # passivity: a point force F exp(i omega t) on the rail does the mean work -(omega/2) Im(alpha) |F|^2
    # (damped supports, and waves carrying energy away above cut-on): Im alpha(0) < 0 for omega > 0
    assert w[0].imag < 0
    # a stationary load on a uniform track: the response is even in x (the residue formula uses |x|)
    assert w[1] == w[2]
    # |alpha(x)| <= |alpha(0)|: the response spreads out from the load (a damped beam on elastic supports)
    assert abs(w[1]) <= abs(w[0]) * (1 + 1e-12)
    # every stiffness and every mass times s at the same frequency: the dynamic stiffness matrix of the
    # track is s times larger, so the receptance is 1/s times (loss factors unchanged)
    w_s = tg.track.receptance(scaled_track(track, s), None, f, x=xs)["rail"].values[0]
    np.testing.assert_allclose(w_s * s, w, rtol=1e-10, atol=1e-12 * abs(w[0]))
    # the masses alone times s: K - omega^2 M at frequency f / sqrt(s) is what it was at f (the hysteretic
    # losses do not depend on frequency)
    heavy = dataclasses.replace(
        track, **{name: getattr(track, name) * s for name in ("rail_mass", "sleeper_mass", "ballast_mass")}
    )
    w_m = tg.track.receptance(heavy, None, f / math.sqrt(s), x=xs)["rail"].values[0]
    np.testing.assert_allclose(w_m, w, rtol=1e-10, atol=1e-12 * abs(w[0]))


# (found by this property, fixed in track.py _rigid_receptance: for omega < 0 the fourth root was taken on the
# wrong side, and the formula grew with |x| instead of giving conj(alpha(x, |omega|)))
@budget(0.5)
@example(track=SEED_TRACK, f=10.0, x=20.0)
@given(track=tracks, f=frequencies, x=st.floats(0.0, 20.0))
def test_rigid_receptance_at_negative_frequency_is_the_conjugate(track, f, x):
    # a real load and a real track give a real response: alpha(x, -omega) = conj(alpha(x, omega)) (the
    # hysteretic losses follow sign(omega)); frequencies < 0 are accepted, as for the ground
    w = tg.track.receptance(track, None, [f, -f], x=[0.0, x])["rail"].values
    np.testing.assert_allclose(w[1], np.conj(w[0]), rtol=1e-10, atol=1e-12 * abs(w[0, 0]))


@budget(0.3)
@example(track=SEED_TRACK, f=10.0)
@given(track=tracks, f=frequencies)
def test_rigid_receptance_by_residues_is_the_wavenumber_integral(track, f):
    # two evaluations of (1/2 pi) int alpha(beta) exp(i beta x) d beta: the residues (exact) and the midpoint
    # rule on beta in +-100 rad/m, step 5e-4 (period 12.6 km). The truncated tail 1/(3 pi EI 100^3) is below
    # 1e-5 of alpha(0), the damped peaks (width >= 0.01 beta_track / 2 ~ 0.005 rad/m) span 10 steps: 1e-4
    step = 5e-4
    beta = (np.arange(-200000, 200000) + 0.5) * step
    x = [0.0, 1.0, 4.0]
    exact = tg.track.receptance(track, None, f, x=x)["rail"].values[0]
    numeric = tg.track.receptance(track, None, f, x=x, wavenumbers=(beta, step))["rail"].values[0]
    np.testing.assert_allclose(numeric, exact, rtol=0, atol=1e-4 * abs(exact[0]))


@budget(1)
@example(track=SEED_TRACK, c=30.0, x=2.0)
@given(track=tracks, c=speeds, x=st.floats(0.0, 10.0))
def test_static_and_moving_deflection_on_a_rigid_foundation(track, c, x):
    # statically the masses do nothing and the sleepers and ballast are springs in series under the rail:
    # a beam on a Winkler foundation, w(x) = lambda/(2k) exp(-lambda|x|)(cos + sin)(lambda|x|) (seed 001
    # eq. 8), positive and real (at omega = 0 the hysteretic factor is 1). Default grid: tail 3e-5, so 1e-4;
    # x reaching 40 m puts the grid's periodic images 320 m away (with x = [0] alone they sit at 8 m, where
    # exp(-8 lambda) is 1e-3 for the softest, stiffest-railed tracks here)
    k = track.pad_stiffness * track.ballast_stiffness / (track.pad_stiffness + track.ballast_stiffness)
    lam = (k / (4 * track.rail_bending_stiffness)) ** 0.25
    xs = np.array([0.0, x, -x, 40.0])
    static = tg.track.moving_load(track, None, 0.0, x=xs)["rail"].values
    exact = lam / (2 * k) * np.exp(-lam * np.abs(xs)) * (np.cos(lam * xs) + np.sin(lam * np.abs(xs)))
    np.testing.assert_allclose(static.real, exact, rtol=0, atol=1e-4 * exact[0])
    # (the midpoint sum of exp(i beta x) leaves an imaginary round-off of 1e-16 of w(0))
    assert static[0].real > 0 and np.abs(static.imag).max() <= 1e-12 * static[0].real
    # a stationary load on a uniform track (a symmetric grid): w(x) = w(-x)
    np.testing.assert_allclose(static[1], static[2], rtol=0, atol=1e-12 * static[0].real)
    # a constant load moving at c: the field is real (alpha(-beta, beta c) = conj alpha(beta, -beta c)),
    # and two quadratures of w(0) agree: moving_load's midpoint grid and rail_deflection's Gauss-Legendre
    # panels in ln beta (each converged to ~1e-4)
    moving = tg.track.moving_load(track, None, c, x=[0.0, 40.0])["rail"].values[0]
    deflection = tg.track.rail_deflection(track, None, [c])[0]
    assert deflection > 0
    assert abs(moving.imag) <= 1e-6 * abs(moving)
    assert moving.real == pytest.approx(deflection, rel=1e-3)


def subcritical_speed(ground, u):
    """A speed from 5 m/s to 0.7 times the smallest Rayleigh speed (at most 60 m/s), at fraction u of the range:
    below every surface-wave mode, so below the critical speed (the track alone is critical at several hundred
    m/s). Grounds too slow for such a range are skipped."""
    top = min(60.0, 0.7 * ground.min_rayleigh_speed)
    assume(top > 5.0)
    return 5.0 + u * (top - 5.0)


@budget(0.3)
@example(track=SEED_TRACK, ground=SEED_GROUND, u=0.5)
@given(track=tracks, ground=grounds, u=st.floats(0.0, 1.0))
def test_rail_deflection_on_a_ground_is_positive_softer_and_continuous(track, ground, u):
    c = subcritical_speed(ground, u)
    delta = 2e-3
    w = tg.track.rail_deflection(track, ground, [c, c * (1 + delta)])
    assert np.isfinite(w).all() and (w > 0).all()
    # the ground adds a compliance in series under the ballast: the rail goes down further than on a rigid base
    assert w[0] > tg.track.rail_deflection(track, None, [c])[0]
    # continuity in speed below the critical speed c_cr: like (1 - (c / c_cr)^2)^(-1/2), d ln w / d ln c stays
    # below about 1.5 at c <= 0.7 c_R, so a relative speed step delta moves w by at most ~5 delta
    assert abs(w[1] / w[0] - 1) <= 5 * delta


# the seed 000 track on a soft homogeneous half-space (cS = 36.5 m/s) at 5 m/s: moving_load gave (before
# ffc3be1) 6.05e-8 m/N at x = 0, rail_deflection 6.975e-8; moving_load's own value converged to the
# latter as the x range grew (x = +-40 m: 6.950e-8, +-320 m: 6.972e-8, +-2560 m: 6.974e-8). Since ffc3be1
# (the graded grid at beta = 0 on a ground) it is 6.9705e-8
SOFT_HALF_SPACE = tg.Ground((), tg.Layer(INF, 5e6, 0.25, 1500.0, 0.125))
# what ffc3be1 leaves: a 2 m crust of 100 MPa over a 5 MPa half-space, seed 000 track at 5 m/s: moving_load at
# x = [0] is 1.16 % above rail_deflection (2.98e-8 m/N); with x reaching 320 m the two agree to 1e-5
STIFF_CRUST = tg.Ground((tg.Layer(2.0, 1e8, 0.25, 1500.0, 0.1),), tg.Layer(INF, 5e6, 0.25, 1500.0, 0.1))


@budget(0.3)
@example(track=SEED_TRACK, ground=SOFT_HALF_SPACE, u=0.0)
@example(track=SEED_TRACK, ground=STIFF_CRUST, u=0.0)
@given(track=tracks, ground=grounds, u=st.floats(0.0, 1.0))
def test_moving_load_at_one_point_on_a_ground_agrees_with_rail_deflection(track, ground, u):
    # the same integral w(0) = (1/2 pi) int alpha(beta, -beta c) d beta by two quadratures: rail_deflection
    # (Gauss-Legendre in ln beta, documented to 1e-4) and moving_load's default grid (tail 3e-5); 1e-3 is the
    # accuracy the package asks of its own approximations (the tabulated ground, moving_load's docstring)
    c = subcritical_speed(ground, u)
    moving = tg.track.moving_load(track, ground, c, x=[0.0])["rail"].values[0]
    assert moving.real == pytest.approx(tg.track.rail_deflection(track, ground, [c])[0], rel=1e-3)


@budget(0.5)
@example(track=SEED_TRACK, ground=SEED_GROUND, f=10.0, c=20.0)
@given(track=tracks, ground=grounds, f=st.one_of(st.just(0.0), frequencies), c=st.one_of(st.just(0.0), speeds))
def test_track_on_the_ground_absorbs_energy_at_every_wavenumber(track, ground, f, c):
    # a damped track is passive wavenumber by wavenumber: a rail load exp(i(omega t + beta x)) does the mean
    # work -(omega/2) Im alpha(beta, omega) > 0, for omega of either sign (moving loads reach
    # omega = Omega - beta c < 0, where only sign(omega) in the hysteretic factor keeps the losses losses)
    beta = np.array([-3.0, -0.5, -0.05, 0.05, 0.5, 3.0])
    omega = 2 * np.pi * f - beta * c
    assume(np.all(omega != 0))
    rigid = tg.track.wavenumber_receptance(track, None, beta, omega)["rail"]
    assert np.isfinite(rigid).all() and (np.sign(omega) * rigid.imag < 0).all()
    # on the ground, the track meets it through the strip compliance H = (1/2 pi) int G_zz Q(gamma) d gamma with
    # the displacement matched on the centre line (seed 000's chbar), not averaged over the strip (a Q^2
    # weight): H is passive only where Q = sinc(gamma b) > 0 covers every wave the ground carries, i.e.
    # |omega| b < pi c_min (c_min: 0.8 times the smallest Rayleigh speed bounds the slowest mode); beyond that
    # the negative lobes can win (found by this test: b = 2.36 m, 40 m/s on a 36 m/s ground, H gains
    # energy, and the brute-force integral agrees: a property of the model, not of the code)
    near = np.abs(omega) * track.half_width < np.pi * 0.8 * ground.min_rayleigh_speed
    assume(near.any())
    h = tg.ground.strip_compliance(ground, beta[near], f, half_width=track.half_width, speed=c).values
    assert np.isfinite(h).all() and (np.sign(omega[near]) * h.imag < 0).all()
    alpha = tg.track.wavenumber_receptance(track, ground, beta[near], omega[near])["rail"]
    assert np.isfinite(alpha).all() and (np.sign(omega[near]) * alpha.imag < 0).all()


# ------------------------------------------------------------------ vehicles


def scaled_vehicle(vehicle, mass=1.0, stiffness=1.0):
    """Every mass and inertia times ``mass``, every suspension's dynamic stiffness times ``stiffness``."""
    return dataclasses.replace(
        vehicle,
        **{
            name: getattr(vehicle, name) * mass
            for name in ("body_mass", "wheelset_mass", "body_pitch_inertia", "bogie_mass", "bogie_pitch_inertia")
        },
        primary=vehicle.primary.scaled(stiffness) if vehicle.primary is not None else None,
        secondary=vehicle.secondary.scaled(stiffness) if vehicle.secondary is not None else None,
    )


@budget(2)
@given(name=st.sampled_from(VEHICLE_NAMES), f=frequencies, s=st.floats(0.1, 10.0))
def test_vehicle_receptance_is_reciprocal_passive_and_scales(name, f, s):
    vehicle = tg.database.vehicle(name)
    alpha = tg.vehicle.receptance(vehicle, [f, -f]).values
    assert np.isfinite(alpha).all()
    a = alpha[0]
    scale = np.abs(a).max()
    # reciprocity (Maxwell-Betti): the dynamic stiffness K(Omega) - Omega^2 M is complex symmetric, so is
    # its inverse projected on the wheelsets
    np.testing.assert_allclose(a, a.T, rtol=1e-10, atol=1e-12 * scale)
    # a real vehicle: alpha(-f) = conj(alpha(f))
    np.testing.assert_allclose(alpha[1], np.conj(a), rtol=1e-12, atol=1e-14 * scale)
    # passivity: dampers and hysteretic springs absorb the mean power -(omega/2) F^H Im(alpha) F >= 0 of any
    # set of wheel forces F, so Im(alpha) (= the anti-Hermitian part, alpha being symmetric) is <= 0
    assert np.linalg.eigvalsh((a - a.conj().T) / 2j).max() <= 1e-10 * scale
    # every mass and every suspension times s at the same frequency: the receptance is 1/s times
    scaled = tg.vehicle.receptance(scaled_vehicle(vehicle, s, s), f).values[0]
    np.testing.assert_allclose(scaled * s, a, rtol=1e-9, atol=1e-12 * scale)


@pytest.mark.parametrize("name", VEHICLE_NAMES)
def test_every_database_vehicle_has_positive_interlaced_natural_frequencies(name):
    vehicle = tg.database.vehicle(name)
    fixed = tg.vehicle.natural_frequencies(vehicle).values
    free = tg.vehicle.natural_frequencies(vehicle, wheelsets="free").values
    # held on rigid rails, every mode strains a suspension: finite, positive frequencies
    assert np.isfinite(fixed).all() and (fixed > 0).all()
    # Rayleigh's constraint theorem: holding the r wheelsets is r constraints, so the fixed frequencies
    # interlace with the free ones, free[i] <= fixed[i] <= free[i + r] (relative round-off 1e-9)
    r = vehicle.number_of_wheelsets
    assert free.size == fixed.size + r
    tol = 1e-9 * free.max()
    assert (free[: fixed.size] <= fixed + tol).all() and (fixed <= free[r:] + tol).all()


@budget(1)
@given(name=st.sampled_from(VEHICLE_NAMES), mass=st.floats(0.2, 5.0), stiffness=st.floats(0.2, 5.0))
def test_natural_frequencies_scale_as_the_square_root_of_stiffness_over_mass(name, mass, stiffness):
    # K phi = omega^2 M phi: K times s and M times m multiply every omega by sqrt(s / m)
    vehicle = tg.database.vehicle(name)
    base = tg.vehicle.natural_frequencies(vehicle).values
    scaled = tg.vehicle.natural_frequencies(scaled_vehicle(vehicle, mass, stiffness)).values
    np.testing.assert_allclose(scaled, base * math.sqrt(stiffness / mass), rtol=1e-8)


# ------------------------------------------------------------------ spectra


@st.composite
def velocity_psds(draw):
    """A positive velocity PSD [m2 s-2 Hz-1] of 1e-30 ... 1 on an increasing grid (linear or logarithmic)."""
    low, high, n = draw(st.floats(0.5, 5.0)), draw(st.floats(40.0, 400.0)), draw(st.integers(20, 300))
    f = np.geomspace(low, high, n) if draw(st.booleans()) else np.linspace(low, high, n)
    return f, 10.0 ** draw(hnp.arrays(float, n, elements=st.floats(-30.0, 0.0)))


@budget(2)
@given(spectrum=velocity_psds(), c=st.floats(1e-6, 1e6))
def test_third_octave_levels_of_a_scaled_psd(spectrum, c):
    f, psd = spectrum
    levels = tg.spectra.third_octave_levels(psd, f).values
    # a positive PSD has positive power in every band: a finite level
    assert np.isfinite(levels).all()
    # the level is 10 log10 of a band integral, linear in the PSD: c times the PSD adds 10 log10(c) dB
    np.testing.assert_allclose(
        tg.spectra.third_octave_levels(c * psd, f).values, levels + 10 * math.log10(c), rtol=0, atol=1e-9
    )
    # more power at every frequency cannot lower any band
    assert (tg.spectra.third_octave_levels(psd * 1.5, f).values >= levels).all()


@budget(1)
@given(a=st.floats(1e-12, 1e-6), b=st.floats(-1e-8, 1e-8), n=st.integers(10, 500))
def test_third_octave_levels_of_a_linear_psd_are_exact(a, b, n):
    # the band integral (trapezoid rule on the PSD interpolated linearly at the band edges) is exact for a PSD
    # linear in f: a (f2 - f1) + b (f2^2 - f1^2)/2 over IEC 61260 bands f_m 10^(-+1/20)
    f = np.linspace(1.0, 120.0, n)
    psd = a + b * f
    assume((psd > 0).all())
    levels = tg.spectra.third_octave_levels(psd, f)
    centre = levels["band"].values
    lo, hi = centre * 10**-0.05, centre * 10**0.05
    power = a * (hi - lo) + b * (hi**2 - lo**2) / 2
    np.testing.assert_allclose(levels.values, 10 * np.log10(power / 1e-9**2), rtol=0, atol=1e-9)
