"""Layered ground: analytical limits, independent values (disba, a transfer-matrix reference) and
properties of the flexibility (MODEL.md section 5)."""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tgvkit as tg
from tgvkit._reference import ground as reference

INF = math.inf


@pytest.fixture(scope="session", autouse=True)
def warm_ground_kernels():
    """Compile (or load from the cache) the ground kernels once per session."""
    g = tg.examples.seed000_ground()
    tg.ground.flexibility(g, [0.0, 1.0], [0.0, 1.0], 1.0, stress=True)
    tg.ground.vertical_compliance(g, [0.0, 1.0], [0.0, 1.0])


def half_space(E=360e6, nu=0.3, rho=2000.0, eta=0.0):
    return tg.Ground((), tg.Layer(INF, E, nu, rho, eta))


def gzz(ground, k, f, **kw):
    return tg.ground.vertical_compliance(ground, np.atleast_1d(k), np.atleast_1d(f), **kw).values


# ------------------------------------------------------------------ analytical limits


@pytest.mark.parametrize("nu", [0.0, 0.25, 0.3, 0.49])
def test_static_half_space_boussinesq(nu):
    # w/pz = (1 - nu)/(mu k) exactly at omega = 0 (the static basis; round-off only)
    g = half_space(nu=nu)
    mu = g.base.shear_modulus
    k = np.array([0.01, 0.3, 1.0, 7.0, 40.0])
    np.testing.assert_allclose(gzz(g, k, 0.0)[0], (1 - nu) / (mu * k), rtol=1e-12)


def _half_space_gzz_exact(k, omega, layer, digits=60):
    """w/pz of a homogeneous half-space in arbitrary precision (mpmath):

    -nu_P kS^2 / (mu [(2 k^2 - kS^2)^2 - 4 k^2 nu_P nu_S]), whose denominator cancels to O(omega^2)
    near the static limit; 60 digits make that harmless.
    """
    mpmath = pytest.importorskip("mpmath")
    with mpmath.workdps(digits):
        eta = mpmath.mpf(layer.loss_factor) * (1 if omega > 0 else -1)
        mu = mpmath.mpf(layer.shear_modulus) * (1 + 1j * eta)
        lam = mpmath.mpf(layer.lame_lambda) * (1 + 1j * eta)
        rho, k, w = mpmath.mpf(layer.density), mpmath.mpf(k), mpmath.mpf(omega)
        kp2, ks2 = w**2 * rho / (lam + 2 * mu), w**2 * rho / mu
        nup, nus = mpmath.sqrt(k**2 - kp2), mpmath.sqrt(k**2 - ks2)
        value = -nup * ks2 / (mu * ((2 * k**2 - ks2) ** 2 - 4 * k**2 * nup * nus))
        return complex(value)


def test_near_static_limit_against_high_precision_closed_form():
    # (omega/(k cS))^2 below 1e-4 is interpolated between the static solution and two dynamic ones
    # (MODEL.md: the limit omega -> 0 exact, not noisy). Interpolation error O(1e-12), round-off of the
    # dynamic basis at the switch O(1e-16/1e-4): 1e-10 covers both, on either side of the switch.
    g = half_space(nu=0.3, eta=0.05)
    cs = g.base.shear_wave_speed
    k = 2.0
    ratio = np.concatenate([np.geomspace(1e-7, 0.3, 40), [1e-2 * (1 - 1e-9), 1e-2 * (1 + 1e-9)]])
    for sign in (1.0, -1.0):
        f = sign * ratio * k * cs / (2 * np.pi)
        got = gzz(g, k, f)[:, 0]
        exact = np.array([_half_space_gzz_exact(k, 2 * np.pi * fi, g.base) for fi in f])
        np.testing.assert_allclose(got, exact, rtol=1e-10)


def test_k0_layer_on_rigid_base():
    # 1-D column: w/pz = tan(kp H)/(M kp), kp = omega/cP; undamped, exact in the wave basis
    layer = tg.Layer(3.0, 100e6, 0.3, 1800.0, 0.0)
    g = tg.Ground((layer,), "rigid")
    m = layer.lame_lambda + 2 * layer.shear_modulus
    f = np.array([-13.0, -2.0, 1.0, 7.0, 21.0, 55.0])
    kp = 2 * np.pi * f / layer.compression_wave_speed
    np.testing.assert_allclose(gzz(g, 0.0, f)[:, 0], np.tan(kp * 3.0) / (m * kp), rtol=1e-10)
    # and u/px with the shear column: tan(ks H)/(mu ks)
    flex = tg.ground.flexibility(g, [0.0], [0.0], f).values[0, 0, :, 0, 0]
    ks = 2 * np.pi * f / layer.shear_wave_speed
    np.testing.assert_allclose(flex, np.tan(ks * 3.0) / (layer.shear_modulus * ks), rtol=1e-10)
    # static uniform load on the layer: H / M
    assert gzz(g, 0.0, 0.0)[0, 0] == pytest.approx(3.0 / m, rel=1e-14)


def test_k0_half_space_dashpot():
    # a uniform harmonic traction radiates a plane P wave: w/pz = 1/(i omega rho cP); u/px with cS
    g = half_space(eta=0.0)
    f = np.array([-5.0, 0.5, 3.0, 80.0])
    w = 2 * np.pi * f
    np.testing.assert_allclose(gzz(g, 0.0, f)[:, 0], 1 / (1j * w * 2000.0 * g.base.compression_wave_speed), rtol=1e-12)
    flex = tg.ground.flexibility(g, [0.0], [0.0], f).values
    np.testing.assert_allclose(flex[0, 0, :, 0, 0], 1 / (1j * w * 2000.0 * g.base.shear_wave_speed), rtol=1e-12)
    # the static uniform load on a half-space is infinite: inf, not NaN
    flex0 = tg.ground.flexibility(g, [0.0, 1.0], [0.0], 0.0).values
    assert np.isinf(flex0[2, 2, 0, 0, 0]) and not np.isnan(flex0).any()


def test_rayleigh_pole_of_a_lightly_damped_half_space():
    # |w/pz| peaks at k = omega/cR; eta = 1e-4 moves the peak by O(eta^2); the grid step is 1e-5 relative
    nu = 0.25
    g = half_space(nu=nu, eta=1e-4)
    cr = tg.ground.rayleigh_speed(g.base.shear_wave_speed, nu)
    f = 20.0
    kr = 2 * np.pi * f / cr
    k = kr * np.linspace(0.98, 1.02, 4001)
    peak = k[np.argmax(np.abs(gzz(g, k, f)[0]))]
    assert peak == pytest.approx(kr, rel=2e-5)


def _disba_phase_velocity(ground, frequency, mode):
    disba = pytest.importorskip("disba")
    layers = ground.all_layers
    thickness = [layer.thickness / 1e3 if math.isfinite(layer.thickness) else 1.0 for layer in layers]
    vp = [layer.compression_wave_speed / 1e3 for layer in layers]
    vs = [layer.shear_wave_speed / 1e3 for layer in layers]
    rho = [layer.density / 1e3 for layer in layers]
    pd = disba.PhaseDispersion(thickness, vp, vs, rho, dc=1e-6)
    # disba follows each mode from short periods up: give it a sweep that ends at the period wanted
    periods = np.unique(np.concatenate([np.geomspace(0.004, 1.0 / frequency, 25), [1.0 / frequency]]))
    curve = pd(periods, mode=mode, wave="rayleigh")
    hit = np.isclose(curve.period, 1.0 / frequency, rtol=1e-12)
    assert hit.sum() == 1, f"disba finds no mode {mode} at {frequency} Hz"
    return curve.velocity[hit][0] * 1e3


@pytest.mark.parametrize("frequency, mode", [(10.0, 0), (20.0, 0), (40.0, 0), (40.0, 1), (60.0, 1)])
def test_surface_wave_poles_of_the_seed000_ground_against_disba(frequency, mode):
    """The peaks of |w/pz| of the lightly damped seed 000 ground sit at disba's phase velocities.

    Loss factor 1e-4 (Table 7's 0.1 would smear the peaks); a relative grid step of 2e-5 around
    each disba value; agreement to 2e-4, which covers the grid, the O(eta^2) shift and disba's own
    tolerance (dc = 1e-6 km/s on ~0.1 km/s).
    """
    base = tg.examples.seed000_ground()
    light = tg.Ground(
        tuple(tg.params.replace(layer, loss_factor=1e-4) for layer in base.layers),
        tg.params.replace(base.base, loss_factor=1e-4),
    )
    c = _disba_phase_velocity(light, frequency, mode)
    k0 = 2 * np.pi * frequency / c
    k = k0 * np.linspace(0.99, 1.01, 1001)
    amplitude = np.abs(gzz(light, k, frequency)[0])
    peak = k[np.argmax(amplitude)]
    assert amplitude.argmax() not in (0, k.size - 1)  # a true maximum inside the window
    assert 2 * np.pi * frequency / peak == pytest.approx(c, rel=2e-4)


# ------------------------------------------------------------------ properties


def test_reciprocity_source_and_receiver_exchanged():
    # G_ij(beta, gamma; z2 <- z1) = G_ji(-beta, -gamma; z1 <- z2): round-off only
    g = tg.examples.seed000_ground()
    beta = np.array([-1.1, 0.0, 0.35, 2.4])
    gamma = np.array([-0.8, 0.0, 1.3])
    for z1, z2 in [(0.0, 1.2), (0.7, 3.5), (2.0, 0.0)]:
        a = tg.ground.flexibility(g, beta, gamma, 14.0, source_depth=z1, receiver_depth=z2).values[:, :, 0]
        b = tg.ground.flexibility(g, -beta, -gamma, 14.0, source_depth=z2, receiver_depth=z1).values[:, :, 0]
        np.testing.assert_allclose(a, np.swapaxes(b, 0, 1), rtol=1e-10, atol=1e-12 * np.abs(a).max())


def test_continuity_at_an_interface():
    # displacement and traction are continuous across the 2 m interface (source at the surface);
    # approaching from 1e-7 m either side changes them by O(1e-7) relative
    g = tg.examples.seed000_ground()
    beta, gamma = np.array([0.3, 1.7]), np.array([-0.4, 0.9])
    res = [
        tg.ground.flexibility(g, beta, gamma, 25.0, receiver_depth=d, stress=True)
        for d in (2.0 - 1e-7, 2.0, 2.0 + 1e-7)
    ]
    for var in ("displacement", "stress"):
        vals = [r[var].values for r in res]
        scale = np.abs(vals[1]).max()
        np.testing.assert_allclose(vals[0], vals[1], atol=1e-5 * scale)
        np.testing.assert_allclose(vals[2], vals[1], atol=1e-5 * scale)


def test_surface_traction_balances_the_load():
    # just below a loaded surface the stress is minus the applied traction (equilibrium)
    g = tg.examples.seed000_ground()
    s = tg.ground.flexibility(g, [0.5], [0.8], 10.0, stress=True)["stress"].values[:, :, 0, 0, 0]
    np.testing.assert_allclose(s, -np.eye(3), atol=1e-12)


def test_stiff_half_space_tends_to_a_rigid_base():
    layer = tg.Layer(2.0, 30e6, 0.47, 1550.0, 0.1)
    rigid = tg.ground.flexibility(tg.Ground((layer,), "rigid"), [0.2, 1.5], [0.0, 0.7], 12.0).values
    errors = []
    for factor in (1e2, 1e4, 1e6):
        hs = tg.Layer(INF, 30e6 * factor, 0.3, 2000.0, 0.1)
        flex = tg.ground.flexibility(tg.Ground((layer,), hs), [0.2, 1.5], [0.0, 0.7], 12.0).values
        errors.append(np.abs(flex - rigid).max() / np.abs(rigid).max())
    # the half-space's compliance falls like 1/sqrt(E) (impedance rho c): each factor 100 gives 10
    assert errors[2] < 1e-2 and errors[0] / errors[1] > 5 and errors[1] / errors[2] > 5


def test_kernel_against_the_transfer_matrix_reference():
    """Numba kernel against an independent NumPy route (propagator matrices by expm, dense solve)."""
    g = tg.examples.seed000_ground()
    beta = np.array([-1.3, 0.0, 0.4, 2.0])
    gamma = np.array([-0.7, 0.0, 0.5, 1.5])
    cases = [
        dict(f=10.0, c=0.0),
        dict(f=5.0, c=40.0),
        dict(f=12.0, z1=1.0, z2=3.5),
        dict(f=12.0, z1=2.0),
        dict(f=-8.0, z2=0.6),
    ]
    for case in cases:
        f, c, z1, z2 = case["f"], case.get("c", 0.0), case.get("z1", 0.0), case.get("z2", 0.0)
        omega = 2 * np.pi * f - beta * c
        # skip grid points where omega = 0 (the reference has no static route)
        ref = reference.flexibility(g, beta, gamma, np.where(omega == 0, 1e-3, omega), z1, z2)
        got = tg.ground.flexibility(g, beta, gamma, f, speed=c, source_depth=z1, receiver_depth=z2).values[:, :, 0]
        # the propagators grow like exp(k h) ~ e^4 here: agreement to 1e-11 is round-off
        np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-11 * np.abs(ref).max())
    rigid = tg.Ground(g.layers + (tg.Layer(1.5, 80e6, 0.35, 1800.0, 0.05),), "rigid")
    ref = reference.flexibility(rigid, beta, gamma, np.full(beta.size, 2 * np.pi * 9.0), 0.5, 2.7)
    got = tg.ground.flexibility(rigid, beta, gamma, 9.0, source_depth=0.5, receiver_depth=2.7).values[:, :, 0]
    np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-11 * np.abs(ref).max())


def test_viscous_damping_option():
    # viscous: loss factor eta at the reference frequency, proportional to frequency; at the reference
    # frequency it equals the hysteretic model, at twice the frequency it equals eta doubled
    layer = tg.Layer(2.0, 30e6, 0.3, 1600.0, 0.05)
    hs = tg.Layer(INF, 200e6, 0.3, 2000.0, 0.05)
    visc = tg.Ground((layer,), hs, damping="viscous", reference_frequency=10.0)
    hyst = tg.Ground((layer,), hs)
    hyst2 = tg.Ground((tg.params.replace(layer, loss_factor=0.1),), tg.params.replace(hs, loss_factor=0.1))
    k = np.array([0.3, 1.0, 2.5])
    np.testing.assert_allclose(gzz(visc, k, 10.0), gzz(hyst, k, 10.0), rtol=1e-12)
    np.testing.assert_allclose(gzz(visc, k, 20.0), gzz(hyst2, k, 20.0), rtol=1e-12)
    np.testing.assert_allclose(gzz(visc, k, -20.0), np.conj(gzz(hyst2, k, 20.0)), rtol=1e-12)


layers_strategy = st.lists(
    st.tuples(
        st.floats(0.2, 8.0),  # thickness
        st.floats(60.0, 600.0),  # shear wave speed
        st.floats(0.05, 0.48),  # Poisson ratio
        st.floats(1400.0, 2400.0),  # density
        st.floats(0.0, 0.2),  # loss factor
    ),
    min_size=1,
    max_size=6,
)


def _ground_from(spec, base_kind):
    layers = []
    for h, cs, nu, rho, eta in spec:
        mu = rho * cs**2
        layers.append(tg.Layer(h, 2 * mu * (1 + nu), nu, rho, max(eta, 1e-3)))
    if base_kind == "rigid":
        return tg.Ground(tuple(layers), "rigid")
    return tg.Ground(tuple(layers), tg.Layer(INF, 2 * 2000 * 400.0**2 * 1.3, 0.3, 2000.0, 0.05))


# derandomized: the same 40 layerings on every run, so that CI is reproducible
@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(
    spec=layers_strategy,
    base_kind=st.sampled_from(["rigid", "half-space"]),
    f=st.floats(0.5, 80.0),
    sign=st.sampled_from([-1.0, 1.0]),
    depth=st.floats(0.0, 6.0),
)
def test_random_layerings_are_finite_passive_and_symmetric(spec, base_kind, f, sign, depth):
    g = _ground_from(spec, base_kind)
    if g.rigid_base:
        depth = min(depth, 0.9 * g.interface_depths[-1])
    beta = np.array([-2.0, -0.3, 0.0, 0.7, 3.0])
    gamma = np.array([-1.1, 0.0, 0.4, 1.1])
    freq = sign * f
    flex = tg.ground.flexibility(g, beta, gamma, freq, source_depth=depth, receiver_depth=depth).values[:, :, 0]
    assert np.all(np.isfinite(flex))
    # passivity: a unit traction field exp(i(omega t + beta x + gamma y)) delivers mean power
    # -omega/2 Im(F^H G F) >= 0, so -sign(omega) times the anti-Hermitian part is positive semidefinite
    for i in range(beta.size):
        for j in range(gamma.size):
            m = flex[:, :, i, j]
            anti = (m - m.conj().T) / 2j
            eig = np.linalg.eigvalsh(-np.sign(freq) * anti)
            assert eig.min() >= -1e-9 * np.abs(m).max()
    # symmetry in gamma: G(beta, -gamma) = S G(beta, gamma) S with S = diag(1, -1, 1)
    s = np.diag([1.0, -1.0, 1.0])
    np.testing.assert_allclose(
        flex[:, :, :, 0],
        np.einsum("ab,bcn,cd->adn", s, flex[:, :, :, 3], s),
        rtol=1e-12,
        atol=1e-14 * np.abs(flex).max(),
    )
    # a real field: G(-beta, -gamma, -omega) = conj(G(beta, gamma, omega))
    back = tg.ground.flexibility(g, -beta, -gamma, -freq, source_depth=depth, receiver_depth=depth).values[:, :, 0]
    np.testing.assert_allclose(back, np.conj(flex), rtol=1e-12, atol=1e-14 * np.abs(flex).max())


def test_bad_input():
    g = tg.examples.seed000_ground()
    with pytest.raises(ValueError, match="rigid base"):
        tg.ground.flexibility(tg.Ground(g.layers, "rigid"), [0.0], [0.0], 1.0, receiver_depth=3.0)
    with pytest.raises(ValueError, match="receiver_depth must be >= 0"):
        tg.ground.flexibility(g, [0.0], [0.0], 1.0, receiver_depth=-1.0)
    with pytest.raises(ValueError, match="radial wavenumber"):
        tg.ground.vertical_compliance(g, [-1.0], 1.0)
    with pytest.raises(ValueError, match="finite"):
        tg.ground.flexibility(g, [np.nan], [0.0], 1.0)
    with pytest.raises(ValueError, match="speed must be >= 0"):
        tg.ground.flexibility(g, [0.0], [0.0], 1.0, speed=-3.0)
    with pytest.raises(ValueError, match="Ground.damping"):
        tg.Ground(g.layers, g.base, damping="coulomb")


@pytest.mark.parametrize(
    "frequency, mode",
    [(10.0, 0), (20.0, 0), (40.0, 0), (100.0, 0), (20.0, 1), (40.0, 1), (60.0, 1), (40.0, 2), (60.0, 2)],
)
def test_dispersion_against_disba(frequency, mode):
    # our root search (Brent to 1e-10) against disba's Dunkin delta-matrix search (dc = 1e-6 km/s, i.e.
    # 1e-3 m/s on ~100 m/s): 2e-5 relative covers disba's step
    g = tg.examples.seed000_ground()
    ours = tg.ground.dispersion(g, [frequency], modes=3)["phase_velocity"].sel(mode=mode).values[0]
    assert ours == pytest.approx(_disba_phase_velocity(g, frequency, mode), rel=2e-5)


def test_dispersion_layout_and_cutoff():
    g = tg.examples.seed000_ground()
    ds = tg.ground.dispersion(g, [10.0, 40.0], modes=2)
    pv = ds["phase_velocity"]
    assert pv.dims == ("frequency", "mode") and pv.attrs["units"] == "m s-1"
    # at 10 Hz the first higher mode is below its cut-off: NaN, and the fundamental lies between the
    # layer's and the half-space's shear wave speeds
    assert np.isnan(pv.values[0, 1])
    assert g.layers[0].shear_wave_speed * 0.9 < pv.values[0, 0] < g.base.shear_wave_speed
    assert np.all(np.diff(pv.values[1]) > 0)
    with pytest.raises(ValueError, match="half-space base"):
        tg.ground.dispersion(tg.Ground(g.layers, "rigid"), [10.0])


# ------------------------------------------------------------------ space domain


def test_point_load_static_half_space_is_boussinesq():
    # at omega = 0 the whole integrand is the subtracted static limit: w = (1 - nu)/(2 pi mu r),
    # u_r = -(1 - 2 nu)/(4 pi mu r) (inward), to round-off
    g = half_space(nu=0.3, eta=0.02)
    mu = g.base.shear_modulus
    r = np.array([0.5, 3.0, 40.0])
    ds = tg.ground.point_load_response(g, 0.0, r)
    np.testing.assert_allclose(ds["w"].values[0], (1 - 0.3) / (2 * np.pi * mu * r), rtol=1e-12)
    np.testing.assert_allclose(ds["radial"].values[0], -(1 - 2 * 0.3) / (4 * np.pi * mu * r), rtol=1e-12)
    assert ds["w"].dims == ("frequency", "distance") and ds["w"].attrs["units"] == "m N-1"


# closed forms of the static point load (per unit load, downward), written here independently of the code:
# Boussinesq (1885) for the load on the surface and Mindlin (1936) for the load at depth c, receiver at (r, z),
# R1 = sqrt(r^2 + (z - c)^2), R2 = sqrt(r^2 + (z + c)^2)


def boussinesq(mu, nu, r, z):
    """(w, u_r) at depth z, radius r under a unit vertical load on the surface of a half-space."""
    big_r = np.hypot(r, z)
    w = (2 * (1 - nu) + z**2 / big_r**2) / (4 * np.pi * mu * big_r)
    u = (r * z / big_r**3 - (1 - 2 * nu) * r / (big_r * (big_r + z))) / (4 * np.pi * mu)
    return w, u


def mindlin(mu, nu, r, z, c):
    """(w, u_r) at (r, z) due to a unit vertical load at depth c inside a half-space (Mindlin 1936, eqs. for
    the vertical force; u_r positive away from the load's axis)."""
    r1, r2 = np.hypot(r, z - c), np.hypot(r, z + c)
    k = 1 / (16 * np.pi * mu * (1 - nu))
    w = k * (
        (3 - 4 * nu) / r1
        + (8 * (1 - nu) ** 2 - (3 - 4 * nu)) / r2
        + (z - c) ** 2 / r1**3
        + ((3 - 4 * nu) * (z + c) ** 2 - 2 * c * z) / r2**3
        + 6 * c * z * (z + c) ** 2 / r2**5
    )
    u = (
        k
        * r
        * (
            (z - c) / r1**3
            + (3 - 4 * nu) * (z - c) / r2**3
            - 4 * (1 - nu) * (1 - 2 * nu) / (r2 * (r2 + z + c))
            + 6 * c * z * (z + c) / r2**5
        )
    )
    return w, u


def test_the_closed_forms_of_the_tests_are_mindlins():
    # the references themselves: Mindlin's field tends to Boussinesq's as c -> 0, its surface is free of
    # traction and the jump of sigma_zz across the load's plane carries the unit load (centred differences of
    # step 1e-4 m: 1e-7 of the stresses)
    mu, nu, c, h = 3e7, 0.3, 1.3, 1e-4
    lam = 2 * mu * nu / (1 - 2 * nu)
    for r, z in ((0.5, 0.8), (2.0, 3.0)):
        np.testing.assert_allclose(mindlin(mu, nu, r, z, 1e-9), boussinesq(mu, nu, r, z), rtol=1e-7)

    def stresses(r, z):
        w = lambda r, z: mindlin(mu, nu, r, z, c)[0]  # noqa: E731
        u = lambda r, z: mindlin(mu, nu, r, z, c)[1]  # noqa: E731
        du_dr = (u(r + h, z) - u(r - h, z)) / (2 * h)
        du_dz = (u(r, z + h) - u(r, z - h)) / (2 * h)
        dw_dr = (w(r + h, z) - w(r - h, z)) / (2 * h)
        dw_dz = (w(r, z + h) - w(r, z - h)) / (2 * h)
        szz = lam * (du_dr + u(r, z) / r + dw_dz) + 2 * mu * dw_dz
        return szz, mu * (du_dz + dw_dr)

    for r in (0.3, 1.0, 4.0):
        szz, srz = stresses(r, 0.0)
        scale = 1 / (4 * np.pi * (r * r + c * c))  # the size of the stresses there
        assert abs(szz) < 1e-6 * scale and abs(srz) < 1e-6 * scale
    from scipy.integrate import quad

    eps = 1e-3
    jump = quad(
        lambda r: 2 * np.pi * r * (stresses(r, c + eps)[0] - stresses(r, c - eps)[0]),
        1e-6,
        200.0,
        points=[eps, 10 * eps, 0.1, 1.0],
        limit=400,
    )[0]
    assert jump == pytest.approx(-1.0, rel=2e-3)  # (the load is downward: sigma_zz drops by 1 across it)


@pytest.mark.parametrize("r, z", [(0.01, 1.0), (0.1, 1.0), (0.02, 1.5), (0.3, 0.7), (5.0, 0.5), (0.001, 3.0)])
def test_point_load_at_depth_is_boussinesq(r, z):
    # 0 Hz on a half-space: Boussinesq at depth, through the code's subtraction of the top material's static
    # field (the remainder vanishes only if the kernel's compliance at depth is Boussinesq's), and with the
    # half-space cut at 0.4 m by an interface between equal materials, where the receiver lies below the top
    # layer and nothing is subtracted: the Hankel integrals whole, at r << z too. The grid's own error is
    # below 1e-6 (test_point_load_default_grid_is_converged)
    soil = tg.examples.seed003_ground()
    mu, nu = soil.base.shear_modulus, soil.base.poisson_ratio
    cut = tg.Ground((dataclasses.replace(soil.base, thickness=0.4),), soil.base)
    w_ref, u_ref = boussinesq(mu, nu, r, z)
    for ground, tol in ((soil, 1e-9), (cut, 1e-6)):
        ds = tg.ground.point_load_response(ground, 0.0, [r], depth=z)
        assert complex(ds["w"].values[0, 0]) == pytest.approx(w_ref, rel=tol)
        assert complex(ds["radial"].values[0, 0]) == pytest.approx(u_ref, rel=tol, abs=tol * abs(w_ref))


@pytest.mark.parametrize(
    "r, z, c", [(0.5, 2.0, 1.0), (0.05, 1.0, 1.2), (1.0, 0.0, 0.8), (0.7, 1.5, 1.5), (3.0, 0.2, 2.5), (0.01, 4.0, 0.5)]
)
def test_buried_point_load_is_mindlin(r, z, c):
    # 0 Hz, load at depth c in a half-space: the code subtracts Kelvin's full-space field and integrates the
    # free surface's images numerically; against Mindlin's closed form. Tolerance 1e-6: the grid's error
    # (converged to 1e-8 when refined 3 times)
    soil = tg.examples.seed003_ground()
    mu, nu = soil.base.shear_modulus, soil.base.poisson_ratio
    ds = tg.ground.point_load_response(soil, 0.0, [r], depth=z, source_depth=c)
    w_ref, u_ref = mindlin(mu, nu, r, z, c)
    assert complex(ds["w"].values[0, 0]) == pytest.approx(w_ref, rel=1e-6)
    assert complex(ds["radial"].values[0, 0]) == pytest.approx(u_ref, rel=1e-6, abs=1e-6 * abs(w_ref))


@pytest.mark.parametrize("f", [0.0, 10.0, 40.0])
def test_point_load_reciprocity_between_depth_and_surface(f):
    # Betti: w at depth z due to a load on the surface = w on the surface due to the load at depth z, on the
    # layered ground of [TGV] (z in the layer and in the half-space): the two routes subtract different static
    # fields (Boussinesq's at depth, Kelvin's or none) and share only the kernel
    g = tg.examples.seed000_ground()
    r = [0.05, 1.0, 6.0]
    for z in (1.0, 3.0):
        down = tg.ground.point_load_response(g, f, r, depth=z)["w"].values
        up = tg.ground.point_load_response(g, f, r, source_depth=z)["w"].values
        np.testing.assert_allclose(down, up, rtol=1e-5)


def test_ph_plr_depth_1cm_static():
    # probe case: 0 Hz, depth 1 m, r = 1 cm on seed 003's soil; was 1.68e-11 against 3.40e-9 (200 times low: a
    # step set by the Bessel function alone, 20 rad/m, against an integrand exp(-k z) that varies on 1 rad/m)
    soil = tg.examples.seed003_ground()
    w = complex(tg.ground.point_load_response(soil, 0.0, [0.01], depth=1.0)["w"].values[0, 0])
    w_ref = boussinesq(soil.base.shear_modulus, soil.base.poisson_ratio, 0.01, 1.0)[0]
    assert w == pytest.approx(w_ref, rel=0.02)  # the acceptance; test_point_load_at_depth_is_boussinesq: 1e-9
    assert w == pytest.approx(3.404e-9, rel=1e-3)


def test_ph_plr_depth_10cm_static():
    # probe case: r = 10 cm, depth 1 m, 0 Hz: was 3.9 % low
    soil = tg.examples.seed003_ground()
    w = complex(tg.ground.point_load_response(soil, 0.0, [0.1], depth=1.0)["w"].values[0, 0])
    w_ref = boussinesq(soil.base.shear_modulus, soil.base.poisson_ratio, 0.1, 1.0)[0]
    assert w == pytest.approx(w_ref, rel=1e-6)


@pytest.mark.parametrize("r, z", [(0.01, 1.0), (0.03, 2.0), (0.5, 1.0), (4.0, 0.3)])
def test_ph_plr_depth_1cm_10hz(r, z):
    # probe case (r = 1 cm, depth 1 m, 10 Hz: was 3.7e-10 - 9.3e-10j against 3.20e-9 - 1.10e-9j), and points the
    # probe did not use: against freefield.transfer, an independent quadrature (Filon's rule on its own grid,
    # second order: 1e-3 on this soil by its own account, freefield.STEPS_PER_POLE) of the same compliances;
    # and the default grid against one refined three times (1e-6)
    from tgvkit import freefield

    soil = tg.examples.seed003_ground()
    ds = tg.ground.point_load_response(soil, 10.0, [r], depth=z)
    tr = freefield.transfer(soil, [[0.0, 0.0]], [[r, 0.0]], duration=0.1, max_frequency=10.0, depth=z)
    assert tr.frequency[1] == 10.0
    np.testing.assert_allclose(ds["w"].values[0], tr.w[1, 0], rtol=2e-3)
    np.testing.assert_allclose(ds["radial"].values[0], tr.u[1, 0], rtol=2e-3, atol=2e-3 * abs(tr.w[1, 0, 0]))
    fine = tg.ground.point_load_response(
        soil,
        10.0,
        [r],
        depth=z,
        wavenumber_step=ds.attrs["wavenumber_step"] / 3,
        max_wavenumber=3 * ds.attrs["max_wavenumber"],
    )
    np.testing.assert_allclose(ds["w"].values, fine["w"].values, rtol=1e-5)


def test_ph_plr_rigid_static():
    # probe case: 0 Hz on a 2 m layer over a rigid base, r = 5 m: was -1.905e-11 against -1.955e-11 (2.6 %:
    # the midpoint rule's end correction h^2 f'(0) / 24 at k = 0, where k G_zz - A has a slope, against a
    # result 1 % of its closed-form part). Now Gauss-Legendre panels: against the same panels refined 10 times
    # (1e-6, and 1e-8 of the field at 1 m where it has fallen to 5e-4 of that at 8 m) and freefield.transfer
    # (5e-4 of the field at 1 m: its own error, measured 3e-4 at 5 m), at r = 5 m and at points the probe did
    # not use
    from tgvkit import freefield

    ground = tg.Ground((tg.Layer(2.0, 30e6, 0.3, 1800.0, 0.05),), "rigid")
    r = np.array([1.0, 5.0, 8.0])
    ds = tg.ground.point_load_response(ground, 0.0, r)
    assert complex(ds["w"].values[0, 1]) == pytest.approx(-1.9553e-11, rel=2e-4)
    fine = tg.ground.point_load_response(
        ground, 0.0, r, wavenumber_step=ds.attrs["wavenumber_step"] / 10, max_wavenumber=2 * ds.attrs["max_wavenumber"]
    )
    scale = abs(ds["w"].values).max()
    np.testing.assert_allclose(ds["w"].values, fine["w"].values, rtol=1e-6, atol=1e-8 * scale)
    tr = freefield.transfer(ground, [[0.0, 0.0]], np.c_[r, np.zeros(3)], duration=0.1, max_frequency=10.0)
    np.testing.assert_allclose(ds["w"].values[0], tr.w[0, 0], rtol=5e-4, atol=1e-5 * scale)


def test_point_load_grid_too_coarse_warns():
    g = tg.examples.seed000_ground()
    with pytest.warns(tg.ground.GridWarning, match="wavenumber_step .* is coarser than"):
        tg.ground.point_load_response(g, 20.0, [5.0], wavenumber_step=0.5)
    with pytest.raises(ValueError, match="interface"):
        tg.ground.point_load_response(g, 20.0, [5.0], depth=2.0, source_depth=2.0)
    with pytest.raises(ValueError, match="rigid base"):
        tg.ground.point_load_response(
            tg.Ground((tg.Layer(2.0, 30e6, 0.3, 1800.0, 0.05),), "rigid"), 0.0, [1.0], source_depth=2.0
        )
    # off the load's plane a receiver on its axis is finite: Boussinesq's (3 - 2 nu) / (4 pi mu z)
    soil = tg.examples.seed003_ground()
    w = tg.ground.point_load_response(soil, 0.0, [0.0], depth=1.0)["w"].values[0, 0]
    nu = soil.base.poisson_ratio
    assert w == pytest.approx((3 - 2 * nu) / (4 * np.pi * soil.base.shear_modulus), rel=1e-9)


def test_point_load_default_grid_is_converged():
    # halving the step and doubling the range changes w by < 1e-3 and the radial part by < 1e-2 (its
    # remainder decays more slowly): the defaults resolve the case
    g = tg.examples.seed000_ground()
    r = [2.0, 10.0, 30.0]
    base = tg.ground.point_load_response(g, [10.0, 40.0], r)
    fine = tg.ground.point_load_response(
        g,
        [10.0, 40.0],
        r,
        wavenumber_step=base.attrs["wavenumber_step"] / 2,
        max_wavenumber=2 * base.attrs["max_wavenumber"],
    )
    for var, tol in (("w", 1e-3), ("radial", 1e-2)):
        a, b = base[var].values, fine[var].values
        assert np.abs(a - b).max() / np.abs(b).max() < tol


def test_point_load_far_field_is_the_rayleigh_wave():
    # far from the load on a lightly damped half-space w decays like exp(-i kR r) r^(-1/2): the phase
    # advances by kR per metre and |w| sqrt(r) is nearly constant (body waves fall off like 1/r^2 there)
    nu = 0.25
    g = half_space(nu=nu, eta=0.002)
    f = 25.0
    kr = 2 * np.pi * f / tg.ground.rayleigh_speed(g.base.shear_wave_speed, nu)
    r = np.array([60.0, 61.0, 80.0])
    w = tg.ground.point_load_response(g, f, r)["w"].values[0]
    phase_step = np.angle(w[1] / w[0])
    assert abs(np.angle(np.exp(-1j * kr) / np.exp(1j * phase_step))) < 0.02
    amp = np.abs(w) * np.sqrt(r)
    assert amp[2] / amp[0] == pytest.approx(np.exp(-kr * 0.002 / 2 * 20.0), rel=0.02)


def test_fft_field_against_hankel_for_a_point_load():
    """Two independent routes to the same field: the 2-D (beta, gamma) sum and the Hankel transform."""
    g = tg.examples.seed000_ground()
    r = np.array([3.0, 6.0, 10.0, 15.0])
    hankel = tg.ground.point_load_response(g, 20.0, r)
    fft = tg.ground.load_response(g, 20.0, x=[0.0], offset=r, n=1024, dbeta=0.0254, dgamma=0.0254)
    # errors of the truncated, periodic 2-D sum (k_max = 13 rad/m, period 247 m): 1 % of the largest value
    for a, b in ((fft["w"].values[0, 0], hankel["w"].values[0]), (fft["v"].values[0, 0], hankel["radial"].values[0])):
        assert np.abs(a - b).max() / np.abs(b).max() < 0.01
    # along x the same, by the axial symmetry of a stationary load
    along_x = tg.ground.load_response(g, 20.0, x=r, offset=[0.0], n=1024, dbeta=0.0254, dgamma=0.0254)
    np.testing.assert_allclose(along_x["w"].values[0, :, 0], fft["w"].values[0, 0], rtol=1e-10)


def test_fft_u_along_x_against_hankel_radial_for_a_point_load():
    """u on the line y = 0 on both sides of a stationary point load against the Hankel ``radial``.

    ``radial`` is positive away from the load and ``u`` along +x, so by the axial symmetry u(x, 0) =
    radial(x) ahead of the load (x > 0) and u(x, 0) = -radial(|x|) behind it (x < 0): the comparison
    checks u's sign on each side, not only that it is odd.
    """
    g = tg.examples.seed000_ground()
    r = np.array([3.0, 6.0, 10.0, 15.0])
    radial = tg.ground.point_load_response(g, 20.0, r)["radial"].values[0]
    x = np.concatenate([-r[::-1], r])
    u = tg.ground.load_response(g, 20.0, x=x, offset=[0.0], n=1024, dbeta=0.0254, dgamma=0.0254)["u"].values[0, :, 0]
    expected = np.concatenate([-radial[::-1], radial])
    # the same grid as test_fft_field_against_hankel_for_a_point_load (k_max = 13 rad/m, period 247 m), whose
    # truncation and periodicity errors were measured here at 0.26 % of the largest |radial| (0.5 % at 15 m
    # pointwise); 1 % of the largest value, as for w there, leaves room for round-off and is 200 times smaller
    # than a flipped sign and 50 times smaller than a u off by half of its value
    assert np.abs(u - expected).max() / np.abs(radial).max() < 0.01


def test_stationary_field_symmetry_and_moving_asymmetry():
    g = tg.examples.seed000_ground()
    x = np.array([-6.0, -2.0, 2.0, 6.0])
    y = np.array([-4.0, 0.0, 4.0])
    kw = dict(x=x, offset=y, n=256, half_length=0.3, half_width=0.3)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tg.ground.GridWarning)
        still = tg.ground.load_response(g, 15.0, **kw)
        moving = tg.ground.load_response(g, 0.0, speed=60.0, **kw)
    w = still["w"].values[0]
    np.testing.assert_allclose(w, w[::-1, :], rtol=1e-9)  # even in x
    np.testing.assert_allclose(w, w[:, ::-1], rtol=1e-9)  # even in y
    np.testing.assert_allclose(still["u"].values[0], -still["u"].values[0][::-1, :], rtol=1e-9, atol=1e-25)
    wm = moving["w"].values[0]
    np.testing.assert_allclose(wm, wm[:, ::-1], rtol=1e-9)  # a load on the track axis: even in y
    assert np.abs(wm - wm[::-1, :]).max() > 0.02 * np.abs(wm).max()  # not even in x


def test_slow_moving_static_load_and_the_hysteretic_lag():
    """Omega = 0 at 0.5 m/s against the static stationary load (both with the origin cell averaged).

    With hysteretic damping the moving load sees mu (1 + i eta sign(-beta c)) however slow it is: its
    field is [w_el + i eta H(w_el)] / (1 + eta^2), the elastic static field plus an odd part (H a
    Hilbert transform in x), the rate-independent lag of hysteretic damping. So the even part is the
    stationary static field (sign(0) = 0: elastic) divided by 1 + eta^2 (all layers have eta = 0.1),
    up to the speed's own effect, (c/cS)^2 ~ 4e-5; the odd part does not vanish.
    """
    g = tg.examples.seed000_ground()
    kw = dict(x=[-3.0, 0.0, 3.0], offset=[0.0, 2.0], n=512, dbeta=0.02, dgamma=0.02, half_length=0.5, half_width=0.5)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tg.ground.GridWarning)
        still = tg.ground.load_response(g, 0.0, **kw)["w"].values[0]
        slow = tg.ground.load_response(g, 0.0, speed=0.5, **kw)["w"].values[0]
    assert np.all(np.isfinite(still)) and np.all(np.isfinite(slow))
    even, odd = 0.5 * (slow + slow[::-1]), 0.5 * (slow - slow[::-1])
    assert np.abs(even - still / 1.01).max() < 1e-3 * np.abs(still).max()
    assert np.abs(odd).max() > 0.01 * np.abs(still).max()
    assert np.abs(slow.imag).max() < 1e-6 * np.abs(slow).max()  # a real load gives a real field


def moving_point_load_on_half_space(ground, speed, x, y, panels=4000):
    """w(x, y) [m N-1] of a constant unit point load moving at ``speed`` on a half-space, in the moving frame,
    by an angular integral (an independent route to load_response's 2-D sum).

    With omega = -beta c the integrand is homogeneous, G_zz = F(theta) / k (F = G_zz at k = 1 in the
    direction theta of (beta, gamma)), so that with int_0^inf exp(i k s) dk = pi delta(s) + i / s,

        w = [pi (F(phi + pi/2) + F(phi - pi/2)) + i PV int F(theta) / cos(theta - phi) d theta] / (4 pi^2 rho),

    (rho, phi) the polar coordinates of (x, y); the principal values at theta = phi +- pi/2 are taken in pairs
    theta = s +- t, and the panels of t break where theta crosses beta = 0 (the hysteretic factor's jump).
    """

    def F(theta):
        return tg.ground.vertical_compliance(ground, [1.0], -speed * np.cos(theta) / (2 * np.pi)).values[:, 0]

    gx, gw = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)]), np.array([5 / 9, 8 / 9, 5 / 9])
    rho, phi = np.hypot(x, y), np.arctan2(y, x)

    def pv(s, sign):
        cuts = [((j - s) * sg) % (2 * np.pi) for j in (np.pi / 2, -np.pi / 2) for sg in (1, -1)]
        edges = np.unique([0.0, np.pi / 2] + [t for t in cuts if 0 < t < np.pi / 2])
        total = 0j
        for a, b in zip(edges[:-1], edges[1:]):
            e = np.linspace(a, b, max(int(panels * (b - a) / (np.pi / 2)), 8) + 1)
            half, mid = np.diff(e) / 2, (e[1:] + e[:-1]) / 2
            t, w = (mid[:, None] + half[:, None] * gx).ravel(), (half[:, None] * gw).ravel()
            total += (sign * (F(s + t) - F(s - t)) / np.sin(t) * w).sum()
        return total

    s1, s2 = phi + np.pi / 2, phi + 3 * np.pi / 2
    delta = np.pi * (F(np.array([s1]))[0] + F(np.array([s2]))[0])
    return (delta + 1j * (pv(s1, -1) + pv(s2, 1))) / (4 * np.pi**2 * rho)


def test_moving_point_load_at_the_rayleigh_speed_against_its_angular_integral():
    # a constant point load at the Rayleigh speed of a half-space with loss factor 0.05: its integrand peaks
    # along the track's axis over a half-width sqrt(eta) |beta| across it (the ridge), down to k = 0. The sum
    # with the refined cells around k = 0 against the angular integral, off the axis: 1 % (measured 0.2 %: the
    # remaining dependence on the step; exp(-kappa k_max y) = 2e-5 at the largest wavenumber)
    g = tg.examples.traincritspeed_half_space(0.05)
    c = g.base.rayleigh_speed
    step = 8 * np.pi / 512
    with warnings.catch_warnings():
        warnings.simplefilter("error", tg.ground.GridWarning)  # the grid the warnings ask for: none
        ds = tg.ground.load_response(g, 0.0, speed=c, n=1024, dbeta=step, dgamma=step, x=[-2.0, 0.0, 2.0], offset=[2.0])
    for i, x in enumerate((-2.0, 0.0, 2.0)):
        ref = moving_point_load_on_half_space(g, c, x, 2.0)
        assert complex(ds["w"].values[0, i, 0]) == pytest.approx(ref, rel=0.01, abs=0.01 * 1e-8)


def test_ph_lr_at_rayleigh_damped():
    # probe case: a point load at the Rayleigh speed of a damped half-space (eta 0.05), w(x = 2 m, offset 0)
    # was 1.86, 2.97, 3.51 (default n = 512), 3.77 nm/N at n = 128 ... 1024 without a warning. Two defects:
    # (1) the sum near k = 0, where the integrand is F(theta) / k with F peaked along the axis, was first order
    # in the step: the cells there are now refined (4.028, 4.028, 4.027 nm/N at n = 256, 512, 1024: 2e-4);
    # (2) on the track's axis the point load's field is singular at this speed (the ridge runs along beta to
    # every k: the sum depends on the largest wavenumber), which now gives a GridWarning with the fix: a load
    # of some length, or offsets off the axis with the wavenumbers the warning asks for
    g = tg.examples.traincritspeed_half_space(0.05)
    c = g.base.rayleigh_speed
    values = []
    for n in (256, 512, 1024):
        with pytest.warns(tg.ground.GridWarning, match="singular on the track's axis .* give half_length > 0"):
            values.append(
                complex(tg.ground.load_response(g, 0.0, speed=c, n=n, x=[2.0], offset=[0.0])["w"].values[0, 0, 0])
            )
    np.testing.assert_allclose(values, values[-1], rtol=1e-3)
    with pytest.warns(tg.ground.GridWarning, match=r"decays at offset 2 m only beyond 22.4 rad/m"):
        tg.ground.load_response(g, 0.0, speed=c, x=[2.0], offset=[2.0])
    # the fix for the axis: a 1 m square load, converged in the step and the range to 1 %
    # (n = 512 and 1024 at k_max = 8 pi and 16 pi: -3.040 and -3.055 nm/N)
    kw = dict(speed=c, x=[2.0], offset=[0.0], half_length=0.5, half_width=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error", tg.ground.GridWarning)
        a = tg.ground.load_response(g, 0.0, n=512, dbeta=8 * np.pi / 256, dgamma=8 * np.pi / 256, **kw)
        b = tg.ground.load_response(g, 0.0, n=1024, dbeta=16 * np.pi / 512, dgamma=16 * np.pi / 512, **kw)
    assert complex(a["w"].values[0, 0, 0]) == pytest.approx(complex(b["w"].values[0, 0, 0]), rel=0.01)


def test_rectangle_static_fields():
    # mean of 1/r over a square of half-side a, seen from its centre: 2 ln(1 + sqrt 2) / a
    mean_inv_r, mean_x, mean_y = tg.ground._rectangle_static_fields(np.array([0.0, 30.0]), np.array([0.0]), 0.5, 0.5)
    assert mean_inv_r[0, 0] == pytest.approx(2 * np.log(1 + np.sqrt(2)) / 0.5, rel=1e-12)
    # far away it is a point load's: 1/r and x/r^2, to O((a/r)^2)
    assert mean_inv_r[1, 0] == pytest.approx(1 / 30.0, rel=1e-3)
    assert mean_x[1, 0] == pytest.approx(1 / 30.0, rel=1e-3)
    assert mean_x[0, 0] == pytest.approx(0.0, abs=1e-12) and mean_y[1, 0] == pytest.approx(0.0, abs=1e-12)


def test_grids_too_coarse_warn():
    g = tg.examples.seed000_ground()
    with pytest.warns(tg.ground.GridWarning, match="poles"):
        tg.ground.load_response(g, 30.0, x=[0.0], offset=[5.0], n=64, dbeta=0.5, dgamma=0.5)
    with pytest.warns(tg.ground.GridWarning, match="aliasing"):
        tg.ground.load_response(g, 30.0, x=[0.0], offset=[80.0], n=64, dbeta=0.1, dgamma=0.1)
    with pytest.warns(tg.ground.GridWarning, match="max_wavenumber"):
        tg.ground.point_load_response(g, 20.0, [5.0], max_wavenumber=2.0)
    with pytest.raises(ValueError, match="loss factor > 0"):
        tg.ground.point_load_response(half_space(eta=0.0), 20.0, [5.0])


# ------------------------------------------------------------------ thin layers, tiny k, elastic wave speeds


def _mp_layer_stiffness(k, omega, lam, mu, rho, h, digits=60):
    """The P-SV stiffness of one layer, K = S D^-1 from the plane-wave (or, static, the Papkovich-Neuber)
    basis in ``digits`` decimal digits: the basis degenerates as k h -> 0 (digits lost ~ 2 log10(1 / (k h)))
    but 60 digits leave more than 30 down to k h = 1e-9. An independent route to the kernel's stiffness."""
    import mpmath as mp

    mp.mp.dps = digits
    k, omega, rho, h = mp.mpf(k), mp.mpf(omega), mp.mpf(rho), mp.mpf(h)
    lam, mu = mp.mpc(lam), mp.mpc(mu)
    i = mp.mpc(0, 1)
    if omega == 0:
        kappa = 3 - 4 * lam / (2 * (lam + mu))
        cols = [
            (i * k, 0, -k, 0, -k, 0),
            (0, i * k, -kappa, -k, -k, 0),
            (i * k, 0, k, 0, k, h),
            (0, i * k, -kappa, k, k, h),
        ]
    else:
        nup = mp.sqrt(k * k - omega**2 * rho / (lam + 2 * mu))
        nus = mp.sqrt(k * k - omega**2 * rho / mu)
        nup, nus = (nup if mp.re(nup) >= 0 else -nup), (nus if mp.re(nus) >= 0 else -nus)
        cols = [
            (i * k, 0, -nup, 0, -nup, 0),
            (nus, 0, i * k, 0, -nus, 0),
            (i * k, 0, nup, 0, nup, h),
            (-nus, 0, i * k, 0, nus, h),
        ]
    d, s = mp.matrix(4, 4), mp.matrix(4, 4)
    for c, (au, bu, aw, bw, q, zref) in enumerate(cols):
        for face, z in enumerate((0, h)):
            zt = z - zref
            amp = mp.exp(q * zt)
            u, w = (au + bu * zt) * amp, (aw + bw * zt) * amp
            du, dw = (bu + q * (au + bu * zt)) * amp, (bw + q * (aw + bw * zt)) * amp
            sign = -1 if face == 0 else 1
            d[2 * face, c], d[2 * face + 1, c] = u, w
            s[2 * face, c] = sign * mu * (du + i * k * w)
            s[2 * face + 1, c] = sign * (lam * (i * k * u + dw) + 2 * mu * dw)
    kmat = s * mp.inverse(d)
    return np.array([[complex(kmat[r, c]) for c in range(4)] for r in range(4)])


def _kernel_layer_stiffness(k, omega, lam, mu, rho, h):
    from tgvkit._kernels import ground as kernel

    out = np.zeros((4, 4), dtype=complex)
    kernel.psv_stiffness(
        k, omega, lam, mu, rho, h, 2, out, np.zeros((5, 4, 4), dtype=complex), np.zeros((4, 4), dtype=complex)
    )
    return out


@pytest.mark.parametrize("static", [True, False])
def test_layer_stiffness_is_accurate_at_small_k_h(static):
    # below x = max(k, |nu_P|, |nu_S|) h = THIN (0.1) the kernel takes a layer's stiffness from its propagator's
    # Taylor series instead of the wave basis, which loses ~1/x^2 (static: 1.9e-7 at x = 1e-9, 2.7e-10 at
    # 1e-6, 1.3e-13 at 1e-3, 5.3e-15 at 1e-2, 3.1e-15 at 0.1; measured against this reference). Measured for
    # the series: <= 6e-16 on x = 1e-9 ... 1, 1.4e-15 at 2, 1.7e-14 at 3 (exp(2 x) eps), for the basis from 0.1
    # on <= 6e-15, so the switch at 0.1 costs nothing on either side; 1e-14 (of the largest entry) bounds both
    from tgvkit._kernels import ground as kernel

    assert kernel.THIN == 0.1
    E, nu, rho, h = 30e6, 0.3, 1800.0, 10.0
    factor = 1 + 0.05j
    mu, lam = E / (2 * (1 + nu)) * factor, E * nu / ((1 + nu) * (1 - 2 * nu)) * factor
    cs = math.sqrt(E / (2 * (1 + nu)) / rho)
    for x in (1e-12, 1e-9, 1e-6, 1e-3, 0.01, 0.1 - 1e-9, 0.1 + 1e-9, 0.5, 1.0, 2.0, 5.0):
        k = x / h
        omega = 0.0 if static else 0.5 * x / h * cs
        ref = _mp_layer_stiffness(k, omega, lam, mu, rho, h)
        got = _kernel_layer_stiffness(k, omega, lam, mu, rho, h)
        assert np.abs(got - ref).max() <= 1e-14 * np.abs(ref).max(), x


@pytest.mark.parametrize("wave", ["S", "P"])
def test_elastic_layer_stiffness_at_its_wave_speed(wave):
    # an elastic layer at |omega| = k c exactly: nu = 0 makes the down- and up-going waves one; the cosh /
    # sinh pair of the kernel stays independent. Against 60 digits 1e-30 off the wave speed (the limit is
    # continuous there): measured 1.2e-15 (S) and 1e-15 (P) at k h = 5, 6.3e-14 for P at k h = 30 (cond of the
    # mixed basis grows with k h); 1e-13 bounds them
    E, nu, rho = 30e6, 0.3, 1800.0
    mu, lam = E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))
    speed = math.sqrt(mu / rho) if wave == "S" else math.sqrt((lam + 2 * mu) / rho)
    import mpmath as mp

    for h, k in ((10.0, 0.5), (10.0, 3.0), (1.0, 0.7)):
        ref = _mp_layer_stiffness(k, mp.mpf(k * speed) * (1 - mp.mpf(10) ** -30), lam + 0j, mu + 0j, rho, h)
        got = _kernel_layer_stiffness(k, k * speed, lam + 0j, mu + 0j, rho, h)
        assert np.abs(got - ref).max() <= 1e-13 * np.abs(ref).max(), (h, k)


@pytest.mark.parametrize("thickness", [1e-15, 1e-100])
def test_a_vanishing_layer_changes_nothing(thickness):
    # a layer of thickness h -> 0 adds a stiffness of order M / h between two interfaces that then move as
    # one: the flexibility tends to that of the ground without it, with a relative O(h k) (1e-15 here),
    # so round-off (1e-14 after the elimination) is all that may differ. It failed with a zero pivot
    # (a SystemError from numba) at 1e-15 m before the propagator form of thin layers
    g = tg.examples.seed000_ground()
    thin = tg.Ground((tg.Layer(thickness, 30e6, 0.47, 1550.0, 0.1),) + g.layers, g.base)
    for f in (0.0, 10.0):
        a = tg.ground.flexibility(thin, [0.0, 0.5, 2.0], [0.3, 1.0], f).values
        b = tg.ground.flexibility(g, [0.0, 0.5, 2.0], [0.3, 1.0], f).values
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max())
    # through the strip integrals under a track: the quadrature is laid out from the layering (an extra
    # interface, its scale floored at 0.25 m), so the two agree to its accuracy, not to round-off (its own
    # target is 1e-4). (moving_load on the thin ground is refused as too costly since the track's grids follow
    # the rail's free wavenumber: 5.6e6 direct points against the limit of 5e6.)
    beta = np.array([0.2, 0.8, 3.0, 10.0])
    omega = 2 * np.pi * np.array([0.0, 5.0, 20.0, 60.0])
    h_thin = tg.coupling.strip_integral(thin, beta, omega, 1.35)
    h_ref = tg.coupling.strip_integral(g, beta, omega, 1.35)
    np.testing.assert_allclose(h_thin, h_ref, rtol=1e-4)


def test_elastic_half_space_at_its_shear_wave_speed():
    # |omega| = k c_S exactly on an elastic half-space (nu_S = 0): the Rayleigh function
    # F = (2k^2 - k_S^2)^2 - 4 k^2 nu_P nu_S is k^4 there, so w/pz = -k_S^2 nu_P / (mu F) = -sqrt(1 - cS^2/cP^2)
    # / (mu k) and u_r/p_r = -k_S^2 nu_S / (mu F) = 0, while u_t/p_t = 1/(mu nu_S) is infinite (an integrable
    # branch point). It raised ZeroDivisionError inside numba before; now the limits, to round-off
    g = tg.examples.traincritspeed_half_space(0.0)
    b = g.base
    k = 1.0
    f = b.shear_wave_speed * k / (2 * np.pi)
    w = gzz(g, k, f)[0, 0]
    exact = -math.sqrt(1 - (b.shear_wave_speed / b.compression_wave_speed) ** 2) / (b.shear_modulus * k)
    assert w == pytest.approx(exact, rel=1e-7)  # c_S from E, nu, rho: nu_S ~ sqrt(eps) k, a relative 1e-8
    flex = tg.ground.flexibility(g, [0.0, 0.6], [1.0, 0.8], f).values[:, :, 0]
    assert not np.isnan(flex).any()
    # at (beta, gamma) = (0, 1) the radial direction is y: G_xx = u_t/p_t (infinite or huge), G_yy = u_r/p_r (0)
    assert np.abs(flex[0, 0, 0, 0]) > 1e3 * np.abs(flex[2, 2, 0, 0])
    assert np.abs(flex[1, 1, 0, 0]) < 1e-6 * np.abs(flex[2, 2, 0, 0])
    # the moving form reaches it at omega = -beta c (gamma = 0): finite P-SV, no exception
    moving = tg.ground.flexibility(g, [0.5], [0.0], 0.0, speed=b.shear_wave_speed).values
    assert moving[2, 2, 0, 0, 0] == pytest.approx(exact / 0.5, rel=1e-7)


def test_static_compliance_over_a_layer_at_tiny_k_is_boussinesq_of_the_base():
    # a static load of wavelength 2 pi / k >> h sees the half-space: w/pz -> (1 - nu_b)/(mu_b k) + O(h / M).
    # The stiffness elimination subtracted numbers of order M / h to leave mu_b k (all digits lost below
    # k ~ 1e-12); the condensation through the layers' propagators keeps them, and the load is scaled so
    # that nothing overflows at k = 1e-300
    g = tg.examples.seed000_ground()
    b = g.base
    k = np.array([1e-12, 1e-50, 1e-200, 1e-300])
    w = gzz(g, k, 0.0)[0]
    np.testing.assert_allclose(k * w.real, (1 - b.poisson_ratio) / b.shear_modulus, rtol=1e-10)
    assert np.isinf(gzz(g, 1e-320, 0.0)[0, 0].real)  # subnormal k is taken as 0 (documented)


@pytest.mark.filterwarnings("ignore::tgvkit.ground.GridWarning")  # a coarse grid on purpose: the test is its points
def test_default_output_grid_of_load_response_is_the_fft_grid():
    # with x and offset left out, load_response returns the FFT's own points, x_m = 2 pi m / (pad n dbeta), and
    # the field there is the one asked for at those points explicitly (1e-6; a 0.3 m square load, as the
    # symmetry test below uses, since the default grid holds the point under the load)
    g = tg.examples.seed000_ground()
    kw = dict(n=256, dbeta=0.05, dgamma=0.05, pad=2, half_length=0.3, half_width=0.3)
    full = tg.ground.load_response(g, 20.0, **kw)
    x, y = full["x"].values, full["offset"].values
    np.testing.assert_allclose(np.diff(x), 2 * np.pi / (2 * 256 * 0.05), rtol=1e-12)
    np.testing.assert_allclose(np.diff(y), 2 * np.pi / (2 * 256 * 0.05), rtol=1e-12)
    pick, j0 = [140, 150, 175], int(np.argmin(np.abs(y)))
    at = tg.ground.load_response(g, 20.0, x=x[pick], offset=[y[j0]], **kw)
    np.testing.assert_allclose(full["w"].values[0, pick, j0], at["w"].values[0, :, 0], rtol=1e-6)
