"""Track on a rigid foundation (the Euler beam on a Winkler foundation) and on the layered ground."""

import numpy as np
import pytest

import tgvkit as tg

EI, M, K = 1.26e7, 120.0, 3.5e8


def winkler_track(pad_loss=0.0, damping="hysteretic", reference_frequency=1.0):
    """Rail on pads over a massless sleeper and a rigid ballast: a beam on a Winkler foundation k = k_p."""
    return tg.BallastedTrack(
        M, EI, 0.0, K, pad_loss, 0.0, 0.0, 1e20, 0.0, 1.35, damping=damping, reference_frequency=reference_frequency
    )


def fine_grid(beta_max=60.0, step=0.002):
    half = (np.arange(int(beta_max / step)) + 0.5) * step
    return np.concatenate([-half[::-1], half]), step


def residue_response(x, coefficients):
    """(1/2 pi) int exp(i beta x) / D(beta) d beta for a polynomial D (numpy order), by residues."""
    roots = np.roots(coefficients)
    deriv = np.polyder(coefficients)
    out = []
    for xi in np.atleast_1d(x):
        sel = roots[roots.imag > 0] if xi >= 0 else roots[roots.imag < 0]
        sign = 1j if xi >= 0 else -1j
        out.append(sign * np.sum(np.exp(1j * sel * xi) / np.polyval(deriv, sel)))
    return np.array(out)


def test_static_deflection_of_a_beam_on_a_winkler_foundation():
    # w(x) = lambda/(2k) exp(-lambda|x|) (cos + sin)(lambda |x|), lambda = (k/(4 EI))^(1/4) (seed 001 eq. 8);
    # the series of pads and a 1e20 N/m2 ballast differs from k by 4e-12; the truncated tail of the
    # wavenumber integral is 3e-5 (default grid): 1e-4
    lam = (K / (4 * EI)) ** 0.25
    x = np.array([0.0, 0.7, -2.0, 5.0])
    w = tg.track.moving_load(winkler_track(), None, 0.0, x=x)["rail"].values
    exact = lam / (2 * K) * np.exp(-lam * np.abs(x)) * (np.cos(lam * np.abs(x)) + np.sin(lam * np.abs(x)))
    np.testing.assert_allclose(w.real, exact, rtol=1e-4, atol=1e-4 * exact[0])
    assert np.abs(w.imag).max() < 1e-12 * exact[0]


@pytest.mark.parametrize("alpha", [0.3, 0.6, 0.9])
def test_moving_load_amplification_below_the_critical_speed(alpha):
    # undamped, subcritical: w(0) = P/(8 EI lambda^3 xi), xi = sqrt(1 - alpha^2), alpha = v / v_min (seed 001
    # eqs. 13-15). Fine grid: the integrand is smooth (no real poles below v_min)
    v_min = tg.track.winkler_critical_speed(K, EI, M)
    lam = (K / (4 * EI)) ** 0.25
    w0 = tg.track.moving_load(winkler_track(), None, alpha * v_min, x=[0.0], wavenumbers=fine_grid())["rail"]
    static = lam / (2 * K)
    assert w0.values[0].real / static == pytest.approx(1 / np.sqrt(1 - alpha**2), rel=1e-4)
    # and the whole profile, eq. (13)
    xi, psi = np.sqrt(1 - alpha**2), np.sqrt(1 + alpha**2)
    x = np.array([-3.0, -1.0, 1.0, 3.0])
    prof = tg.track.moving_load(winkler_track(), None, alpha * v_min, x=x, wavenumbers=fine_grid())["rail"].values
    exact = (
        static
        / xi
        * np.exp(-lam * xi * np.abs(x))
        * (np.cos(lam * psi * np.abs(x)) + xi / psi * np.sin(lam * psi * np.abs(x)))
    )
    np.testing.assert_allclose(prof.real, exact, rtol=1e-4, atol=1e-5 * static)


@pytest.mark.parametrize("alpha", [0.95, 1.0, 1.3])
def test_damped_moving_load_near_and_above_the_critical_speed(alpha):
    """Viscous foundation damping k (1 + i eta omega/omega_ref), omega = -beta c: the denominator is the
    polynomial EI b^4 - m c^2 b^2 - i k eta c b / omega_ref + k and the profile follows from its roots
    (closed form). Fine grid of the integral against it: 1e-4 of the peak."""
    v_min = tg.track.winkler_critical_speed(K, EI, M)
    eta, f_ref = 0.1, 10.0
    track = winkler_track(pad_loss=eta, damping="viscous", reference_frequency=f_ref)
    c = alpha * v_min
    x = np.array([-4.0, -1.0, 0.0, 1.5, 4.0])
    got = tg.track.moving_load(track, None, c, x=x, wavenumbers=fine_grid(step=0.0005))["rail"].values
    poly = [EI, 0.0, -M * c**2, -1j * K * eta * c / (2 * np.pi * f_ref), K]
    exact = residue_response(x, poly)
    np.testing.assert_allclose(got, exact, atol=1e-4 * np.abs(exact).max())
    # ahead of and behind the load differ: a moving load is not symmetric
    assert abs(got[1] - got[3]) > 0.01 * abs(got[2]) or abs(got[0] - got[4]) > 0.01 * abs(got[2])


def test_stationary_harmonic_point_receptance():
    # alpha(0) = 1/(8 EI mu^3), 4 EI mu^4 = k(1 + i eta) - m omega^2 (principal root, below and above the
    # cut-on frequency sqrt(k/m)/(2 pi) = 272 Hz); fine grid, 1e-4
    eta = 0.05
    track = winkler_track(pad_loss=eta)
    f = np.array([50.0, 200.0, 400.0])
    rec = tg.track.receptance(track, None, f, x=[0.0, 1.0, -1.0], wavenumbers=fine_grid(step=0.0005))
    w = 2 * np.pi * f
    mu = ((K * (1 + 1j * eta) - M * w**2) / (4 * EI)) ** 0.25
    np.testing.assert_allclose(rec["rail"].values[:, 0], 1 / (8 * EI * mu**3), rtol=1e-4)
    # a stationary load: even in x
    np.testing.assert_allclose(rec["rail"].values[:, 1], rec["rail"].values[:, 2], rtol=1e-10)
    assert rec["rail"].dims == ("frequency", "x") and rec["rail"].attrs["units"] == "m N-1"


def test_track_types_and_their_limits():
    # slab track on a rigid foundation with a very stiff slab: the rail on its pads alone
    slab = tg.SlabTrack(M, EI, 0.0, K, 0.0, 5000.0, 1e15, 0.0, 1.5)
    lam = (K / (4 * EI)) ** 0.25
    assert tg.track.moving_load(slab, None, 0.0, x=[0.0])["rail"].values[0].real == pytest.approx(
        lam / (2 * K), rel=1e-3
    )
    # embankment stiffness: a rectangle is 2 E b / h; the taper softens it
    kw = dict(embankment_height=2.0, embankment_youngs_modulus=1e8, embankment_density=1900.0)
    rect = tg.EmbankmentTrack(M, EI, 0.0, K, 0.1, 490.0, 1200.0, 3.15e8, 1.0, 3.0, embankment_top_half_width=3.0, **kw)
    trap = tg.EmbankmentTrack(M, EI, 0.0, K, 0.1, 490.0, 1200.0, 3.15e8, 1.0, 3.0, embankment_top_half_width=1.5, **kw)
    assert tg.track.embankment_stiffness(rect) == pytest.approx(2 * 1e8 * 3.0 / 2.0)
    assert tg.track.embankment_stiffness(trap) == pytest.approx(2 * 1e8 * 1.5 / (2.0 * np.log(2.0)))
    # on a rigid foundation the embankment adds a spring k_E in series: statically the rail is a beam on a
    # Winkler foundation of 1/k = 1/k_p + 1/k_B (+ 1/k_E), w(0) = lambda/(2k), lambda = (k/(4 EI))^(1/4)
    # (seed 001 eq. 8), so a unit load's deflection grows by lambda_e/(2 k_e) - lambda_b/(2 k_b) (not by
    # 1/k_E: the load spreads over the rail's length 1/lambda, which grows too). Fine grid: each deflection
    # within 1e-5 of the closed form (measured 7e-6), the increment (28 % of w_e) within 1e-4 (3e-5)
    ballasted = tg.BallastedTrack(M, EI, 0.0, K, 0.1, 490.0, 1200.0, 3.15e8, 1.0, 3.0)
    w_b = tg.track.moving_load(ballasted, None, 0.0, x=[0.0], wavenumbers=fine_grid())["rail"].values[0].real
    w_e = tg.track.moving_load(rect, None, 0.0, x=[0.0], wavenumbers=fine_grid())["rail"].values[0].real
    k_b = 1 / (1 / K + 1 / 3.15e8)
    k_e = 1 / (1 / K + 1 / 3.15e8 + 1 / (2 * 1e8 * 3.0 / 2.0))
    winkler = [(k / (4 * EI)) ** 0.25 / (2 * k) for k in (k_b, k_e)]
    assert w_b == pytest.approx(winkler[0], rel=1e-5)
    assert w_e == pytest.approx(winkler[1], rel=1e-5)
    assert w_e - w_b == pytest.approx(winkler[1] - winkler[0], rel=1e-4)


def test_strip_compliance_against_a_brute_force_integral():
    # the strip integral (static part in closed form, remainder on graded segments) against a plain
    # midpoint sum of G_zz sinc over 0 <= gamma <= 600 with 7e5 points: 2e-3 at small beta b (where the
    # brute force itself resolves the 1/k behaviour least well), 1e-4 elsewhere
    g = tg.examples.seed000_ground()
    b = 1.35
    for beta, f, c, tol in [
        (0.05, 0.0, 100.0, 2e-3),
        (0.3, 0.0, 100.0, 1e-4),
        (1.0, 10.0, 0.0, 1e-4),
        (3.0, 10.0, 0.0, 1e-4),
    ]:
        got = tg.ground.strip_compliance(g, [beta], f, half_width=b, speed=c).values[0]
        omega = 2 * np.pi * f - beta * c
        total = 0j
        for e in (np.linspace(0, 0.05, 100001), np.linspace(0.05, 1, 200001), np.linspace(1, 600, 400001)):
            mid, d = 0.5 * (e[1:] + e[:-1]), np.diff(e)
            gzz = tg.ground.vertical_compliance(g, np.hypot(beta, mid), omega / (2 * np.pi)).values[0]
            total += np.sum(gzz * np.sinc(mid * b / np.pi) * d)
        assert abs(got / (total / np.pi) - 1) < tol


# --- an independent reference for the coupled track: the half-space's closed-form compliance, a plain
# quadrature of the strip integral and the track's 3 x 3 equations eliminated by hand (nothing of
# tgvkit.coupling, tgvkit.ground or tgvkit.track's solve is used) ---


def half_space_gzz(k, omega, youngs_modulus, poisson_ratio, density, loss_factor):
    """Vertical surface compliance G_zz(k, omega) [m3/N] of a hysteretic half-space, exp(+i omega t),
    downward positive: the Rayleigh-function closed form nu_P k_S^2 / (mu [4 k^2 nu_P nu_S - (2 k^2 - k_S^2)^2]),
    divided through by k_S^2 so that it stays exact as omega -> 0 (no cancellation at k >> k_S):
    with r = (c_S/c_P)^2, 4 k^2 nu_P nu_S - (2 k^2 - k_S^2)^2 = k_S^2 D,
    D = 4 k^2 (1 - ((1 + r) k^2 - r k_S^2) / (nu_P nu_S + k^2)) - k_S^2."""
    mu = youngs_modulus / (2 * (1 + poisson_ratio)) * (1 + 1j * loss_factor * np.sign(omega))
    r = (1 - 2 * poisson_ratio) / (2 * (1 - poisson_ratio))
    ks2 = density * omega**2 / mu
    nu_p, nu_s = np.sqrt(k**2 - r * ks2), np.sqrt(k**2 - ks2)  # principal roots: Re >= 0
    d = 4 * k**2 * (1 - ((1 + r) * k**2 - r * ks2) / (nu_p * nu_s + k**2)) - ks2
    return nu_p / (mu * d)


def plain_strip_compliance(beta, omega, b, soil, du=0.005, step_b=0.1, reach_b=1000.0):
    """H(beta, omega) = (1/pi) int_0^inf G_zz(sqrt(beta^2 + g^2), omega) sin(g b)/(g b) dg (docs/model.md,
    Track-ground coupling) by the midpoint rule: in u with g = beta sinh(u) (relative steps du, which
    follow the 1/k of G_zz near g = 0) up to where the step is step_b / b, uniform in g beyond, to
    g b = reach_b. Subsonic rows only (|omega| < beta c_R): the integrand has no pole on the path."""
    out = np.empty(beta.size, dtype=complex)
    h = step_b / b
    g1 = h / du
    for i, (be, om) in enumerate(zip(beta, omega)):
        n1 = int(np.ceil(np.arcsinh(g1 / be) / du))
        u = (np.arange(n1) + 0.5) * np.arcsinh(g1 / be) / n1
        n2 = int(np.ceil((reach_b / b - g1) / h))
        g = np.concatenate([be * np.sinh(u), g1 + (np.arange(n2) + 0.5) * (reach_b / b - g1) / n2])
        w = np.concatenate([be * np.cosh(u) * np.arcsinh(g1 / be) / n1, np.full(n2, (reach_b / b - g1) / n2)])
        out[i] = np.sum(half_space_gzz(np.hypot(be, g), om, *soil) * np.sinc(g * b / np.pi) * w) / np.pi
    return out


def hand_rail_receptance(t, beta, omega, h):
    """The ballasted track's rail receptance (docs/model.md, The track: rail, pad, sleeper, ballast bar
    with consistent mass m_B/3, m_B/6, interface with 1/H), the tridiagonal system eliminated from the
    interface up."""
    s = np.sign(omega)
    ei = t.rail_bending_stiffness * (1 + 1j * t.rail_loss_factor * s)
    kp = t.pad_stiffness * (1 + 1j * t.pad_loss_factor * s) + 1j * omega * t.pad_damping
    kb = t.ballast_stiffness * (1 + 1j * t.ballast_loss_factor * s) + 1j * omega * t.ballast_damping
    w2, mb = omega**2, t.ballast_mass
    interface = kb - mb * w2 / 3 + 1 / h
    sleeper = kp + kb - (t.sleeper_mass + mb / 3) * w2 - (kb + mb * w2 / 6) ** 2 / interface
    return 1 / (ei * beta**4 - t.rail_mass * w2 + kp - kp**2 / sleeper)


def hand_moving_deflection(t, soil, c, n=400, lo=1e-10, hi=1e3, **strip):
    """w(0) = (1/2 pi) int alpha(beta, -beta c) d beta of a constant unit load at speed c: alpha(-beta) is
    conj(alpha(beta)) (sgn omega flips, the ground's compliance at -omega is the conjugate), so
    w(0) = (1/pi) Re int_0^inf, by the midpoint rule in ln(beta) over lo..hi (the parts outside are
    below 1e-8 of w: alpha ~ ln(1/beta) at 0, 1/(EI beta^4) at infinity)."""
    s = np.linspace(np.log(lo), np.log(hi), n + 1)
    beta = np.exp(0.5 * (s[1:] + s[:-1]))
    omega = -beta * c
    alpha = hand_rail_receptance(t, beta, omega, plain_strip_compliance(beta, omega, t.half_width, soil, **strip))
    return float(np.sum(alpha * beta).real * (s[1] - s[0]) / np.pi)


def test_coupled_moving_load_deflection_against_an_independent_half_space_reference():
    """Seed 000's ballasted track on seed 003's half-space (c_S = 169 m/s, c_R = 155 m/s): the rail
    deflection under a constant unit load at 40, 70 and 120 m/s against hand_moving_deflection above.

    The reference converges (measured): doubling the ln(beta) nodes changes it by 1e-11, halving du and
    the gamma step by 1e-8, doubling the gamma reach by 2e-7, widening lo..hi from 1e-6..100 by 5e-6;
    its strip compliance alone agrees with tg.coupling.strip_integral to 1e-7..1e-5. tgvkit's default
    grid is 2.4e-5, 2.3e-5, 1.9e-5 below it: tolerance 1e-4. The ground (about half of the deflection)
    and its speed dependence (+3.9 % from 40 to 70 m/s, +24 % to 120 m/s) are thus checked to
    2e-4 of themselves; a ground entering with half its stiffness (1/(2H)) is 46-62 % off, a strip
    compliance 1 % too large 0.6 %."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed003_ground()
    base = ground.base
    soil = (base.youngs_modulus, base.poisson_ratio, base.density, base.loss_factor)
    # the closed form's static limit is Boussinesq's (1 - nu)/(mu* k) (docs/model.md), mu* = mu (1 + i eta)
    mu = base.youngs_modulus / (2 * (1 + base.poisson_ratio)) * (1 + 1j * base.loss_factor)
    assert half_space_gzz(np.array([0.7]), 1e-9, *soil)[0] == pytest.approx(
        (1 - base.poisson_ratio) / (mu * 0.7), rel=1e-12
    )
    speeds = [40.0, 70.0, 120.0]
    got = tg.track.moving_load(track, ground, speeds, x=[0.0])["rail"].values[:, 0]
    ref = np.array([hand_moving_deflection(track, soil, c) for c in speeds])
    np.testing.assert_allclose(got.real, ref, rtol=1e-4)
    assert np.abs(got.imag).max() < 1e-8 * ref.max()  # w(0) is real: alpha(-beta) = conj(alpha(beta))


@pytest.mark.slow
def test_critical_speed_is_where_the_sweep_peaks():
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    speeds = np.array([70.0, 90.0, 105.0, 120.0, 140.0])
    crit = float(tg.track.critical_speed(track, ground, speeds=speeds, tolerance=0.02)["critical_speed"])
    sweep = np.abs(tg.track.moving_load(track, ground, speeds, x=[0.0])["rail"].values[:, 0])
    i = int(np.argmax(sweep))
    assert speeds[max(i - 1, 0)] <= crit <= speeds[min(i + 1, speeds.size - 1)]
    peak = abs(tg.track.moving_load(track, ground, crit, x=[0.0])["rail"].values[0])
    assert peak >= sweep.max() * (1 - 1e-3)


def test_bad_input_and_coarse_grids():
    track = tg.examples.seed000_track()
    with pytest.raises(TypeError, match="track must be"):
        tg.track.moving_load("ballast", None, 10.0)
    with pytest.raises(ValueError, match="speed must be finite and >= 0"):
        tg.track.moving_load(track, None, -1.0)
    with pytest.raises(ValueError, match="BallastedTrack.damping"):
        tg.BallastedTrack(M, EI, 0.0, K, 0.0, 0.0, 0.0, 1e9, 0.0, 1.0, damping="dry")
    with pytest.warns(tg.ground.GridWarning, match="capped"):
        tg.track.default_wavenumbers(track, None, 0.0, x_extent=1e5)
    # a step of 0.5 rad/m repeats the response every 12.6 m: x up to 10 m is aliased
    with pytest.warns(tg.ground.GridWarning, match="aliased"):
        tg.track.moving_load(track, None, 0.0, x=[0.0, 10.0], wavenumbers=fine_grid(60.0, 0.5))
    # the seed 000 track's (k/EI)^(1/4) is 1.6 rad/m: a grid ending at 3 rad/m truncates the rail's bending
    with pytest.warns(tg.ground.GridWarning, match="truncated"):
        tg.track.moving_load(track, None, 0.0, x=[0.0], wavenumbers=fine_grid(3.0, 0.01))
    with pytest.raises(ValueError, match="method must be"):
        tg.track.moving_load(track, None, 10.0, method="fast")
    ground = tg.examples.seed000_ground()
    small = tg.ground.tabulate(ground, wavenumber_range=(0.1, 10.0), max_phase_velocity=50.0)
    with pytest.raises(ValueError, match="covers wavenumbers"):
        tg.track.moving_load(track, ground, 20.0, x=[0.0], table=small)
    with pytest.raises(ValueError, match="another ground"):
        tg.track.moving_load(track, tg.Ground(ground.layers, ground.base, damping="viscous"), 20.0, table=small)
    with pytest.raises(ValueError, match="wavenumber_range"):
        tg.ground.tabulate(ground, wavenumber_range=(1.0, 0.5), max_phase_velocity=50.0)


def test_ground_table_interpolates_the_flexibility():
    """The (ln k, asinh(v / v0)) table against the kernel at random points inside it, both signs of omega,
    all five radial components.

    With 4 points per pole half-width (eta = 0.1) the cubic interpolation error is of order 1e-6 away
    from the surface-wave poles and up to 3e-3 (measured) on the layer's fundamental modes, relative to
    the largest component at the point: median 1e-5, largest 1e-2."""
    ground = tg.examples.seed000_ground()
    table = tg.ground.tabulate(ground, wavenumber_range=(0.01, 50.0), max_phase_velocity=300.0)
    rng = np.random.default_rng(7)
    k = np.exp(rng.uniform(np.log(0.011), np.log(45.0), 1500))
    omega = k * rng.uniform(-290.0, 290.0, k.size)
    arrays = tg.ground.kernel_arrays(ground)
    ref = np.array([tg.ground.radial(arrays, np.array([kk]), np.array([w]))[:, 0, 0] for kk, w in zip(k, omega)]).T
    err = np.abs(table.lookup(k, omega) - ref) / np.abs(ref).max(axis=0)  # relative to the point's scale
    assert np.median(err) < 1e-5
    assert err.max() < 1e-2
    lo, hi = table.wavenumber_range
    assert lo < 0.01 and hi > 50.0 and table.max_phase_velocity > 300.0


@pytest.mark.slow
def test_tabulated_moving_load_against_direct_evaluation():
    """One table for a sweep below, near and above the critical speed (99 m/s): the rail and interface
    deflections agree with the direct evaluation to 1e-3 of their largest value (measured 1e-5; the
    strip integral averages the table's pointwise error)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    speeds = [60.0, 97.0, 140.0]
    x = [-5.0, 0.0, 5.0]
    tab = tg.track.moving_load(track, ground, speeds, x=x, method="tabulated")
    direct = tg.track.moving_load(track, ground, speeds, x=x, method="direct")
    assert tab.attrs["method"] == "tabulated" and direct.attrs["method"] == "direct"
    for var in ("rail", "interface"):
        scale = np.abs(direct[var]).max("x")
        assert float((np.abs(tab[var] - direct[var]).max("x") / scale).max()) < 1e-3


def test_tabulated_ground_response_against_direct_evaluation():
    """The ground transfer to a line of offsets from the table (a sub- and a super-Rayleigh speed, and a
    harmonic load): 1e-3 of the largest displacement of each component (measured 4e-4)."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    half = (np.arange(300) + 0.5) * 0.05
    grid = (np.concatenate([-half[::-1], half]), 0.05)
    for speed, f in ((50.0, 0.0), (110.0, 0.0), (30.0, 20.0)):
        table = tg.track.ground_table(track, ground, speed, load_frequency=f, wavenumbers=grid, transfer=True)
        kw = dict(load_frequency=f, x=[-10.0, 0.0, 10.0], offset=[0.0, 5.0, 15.0], wavenumbers=grid, n_gamma=256)
        a = tg.track.ground_response(track, ground, speed, table=table, **kw)
        b = tg.track.ground_response(track, ground, speed, **kw)
        for var in "uvw":
            assert float(np.abs(a[var] - b[var]).max() / np.abs(b[var]).max()) < 1e-3, (speed, f, var)


def test_ground_under_the_track_moves_with_the_interface():
    """Centre-line compatibility (seed 000 chbar): the ground's displacement on y = 0 under the track is
    the track-ground interface displacement. Two routes (the strip integral H, and the 2-D gamma sum
    of the ground field) on the same beta grid: 3e-3 of the largest value."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    half = (np.arange(200) + 0.5) * 0.05
    grid = (np.concatenate([-half[::-1], half]), 0.05)
    x = np.array([-4.0, 0.0, 4.0])
    for speed, f in ((25.0, 0.0), (0.0, 20.0)):
        field = tg.track.ground_response(
            track, ground, speed, load_frequency=f, x=x, offset=[-6.0, 0.0, 6.0], wavenumbers=grid
        )
        inter = tg.track.moving_load(track, ground, speed, load_frequency=f, x=x, wavenumbers=grid)["interface"]
        np.testing.assert_allclose(field["w"].values[:, 1], inter.values, atol=3e-3 * np.abs(inter.values).max())
        # a load on the centre line: w even and v odd in the offset
        np.testing.assert_allclose(field["w"].values[:, 0], field["w"].values[:, 2], rtol=1e-9)
        np.testing.assert_allclose(field["v"].values[:, 0], -field["v"].values[:, 2], rtol=1e-9, atol=1e-25)
        assert np.abs(field["w"].values[:, 0]).max() < np.abs(field["w"].values[:, 1]).max()


def test_ground_field_off_the_centre_line_against_a_brute_force_sum():
    """u, v, w at (x, y) off the track's centre line (x = -3, 0, 5 m ahead of a 40 m/s load, y = 0.7 m under
    the strip, 3 and 6 m beyond it, on the surface), against the 2-D Fourier sum written here on the same
    beta grid (0.1 rad/m to +-8): the track's force per unit length on the ground, ground_force of
    tg.track.wavenumber_receptance, times the ground's G (tg.ground.radial: u = (beta/k) G_rz, v = (gamma/k)
    G_rz, w = G_zz) and the strip's sinc(gamma b), summed over gamma on midpoints (steps of 2e-3 to 1 rad/m,
    where G ~ 1/k peaks on the smallest beta rows, then 2e-2 to 30 rad/m), one-sided (w, u even in gamma: the
    cosine half; v odd: i times the sine half), then (1/2 pi) sum exp(i beta x) over beta. Against the same
    sum on steps of 1e-3 and 1e-2 to 80 rad/m that sum is 7.7e-4 of each component's largest value off (its
    truncation at 30 rad/m: 1/gamma^2 tails on the surface), ground_response 1.0e-4 off the finer one
    (6e-5 with refinement=4); measured 7.8e-4 against the coarse sum: 3e-3 allowed."""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    c, db = 40.0, 0.1
    beta = (np.arange(-80, 80) + 0.5) * db
    omega = -beta * c
    x, ys = np.array([-3.0, 0.0, 5.0]), np.array([0.7, 3.0, 6.0])
    got = tg.track.ground_response(track, ground, c, x=x, offset=ys, wavenumbers=(beta, db))
    force = tg.track.wavenumber_receptance(track, ground, beta, omega, weights=db)["ground_force"]
    arrays = tg.ground.kernel_arrays(ground)
    g = np.concatenate([(np.arange(500) + 0.5) * 2e-3, 1.0 + (np.arange(1450) + 0.5) * 2e-2])
    dg = np.where(g < 1.0, 2e-3, 2e-2)
    q = np.sinc(g * track.half_width / np.pi) * dg / np.pi
    cos, sin = np.cos(np.outer(g, ys)), np.sin(np.outer(g, ys))
    rows = {n: np.zeros((beta.size, ys.size), dtype=complex) for n in "uvw"}
    for i, (bb, ww) in enumerate(zip(beta, omega)):
        k = np.hypot(bb, g)
        res = tg.ground.radial(arrays, k, np.array([ww]))[:, 0]
        rows["w"][i] = (res[3] * q) @ cos
        rows["u"][i] = (bb / k * res[1] * q) @ cos
        rows["v"][i] = 1j * ((g / k * res[1] * q) @ sin)
    ex = np.exp(1j * np.outer(x, beta)) * db / (2 * np.pi)
    for n in "uvw":
        ref = ex @ (rows[n] * force[:, None])
        assert np.abs(got[n].values - ref).max() < 3e-3 * np.abs(ref).max(), (n, got[n].values, ref)


def test_train_ground_response_is_the_sum_over_its_axles(make_vehicle):
    """A two-axle wagon (type 4, wheelsets at +-3 m from its centre, the leading one ahead, at +3 m) with
    unequal axle loads: the train's field against the superposition P_1 w(x - 3) + P_2 w(x + 3) written here
    from tgvkit.track.ground_response, the single unit load moving with the train (x in the moving frame,
    positive ahead), for u, v and w at an offset on and off the centre line. Some x - a_l coincide
    (x = -3, 0, 3 give -6, -3, 0, 0, 3, 6), which exercises the train's evaluation once per distinct point.

    The reference is one ground_response call at all the x - a_l, so on the beta grid the train's call
    chooses for the same extent: the two are the same sums term by term, equal to rounding (0 found; also
    4e-16 with one call per axle on their own grids); 1e-12 of the largest value allowed. A second axle
    put at +3 m (its sign lost) is off by 71 % of the largest w (380 % of u), the axle loads swapped or
    x + a_l for x - a_l by 28 % (150 % of u)."""
    wagon = make_vehicle(4)
    loads = (7.0e4, 5.0e4)
    train = tg.Train((wagon,), axle_loads=loads)
    half = wagon.wheelset_half_spacing
    np.testing.assert_array_equal(train.wheelset_positions, [half, -half])  # the convention: leading first
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    x = np.array([-8.0, -3.0, 0.0, 1.5, 3.0, 8.0])
    offset = [0.0, 5.0]
    field = tg.track.train_ground_response(train, track, ground, 40.0, x=x, offset=offset)
    one = tg.track.ground_response(track, ground, 40.0, x=np.concatenate([x - half, x + half]), offset=offset)
    for name in ("u", "v", "w"):
        single = one[name].values
        expected = loads[0] * single[: x.size] + loads[1] * single[x.size :]
        assert np.abs(field[name].values - expected).max() < 1e-12 * np.abs(expected).max(), name
        assert field[name].dims == ("x", "offset") and field[name].attrs["units"] == "m"
        assert field[name].attrs["long_name"] == one[name].attrs["long_name"] + " under the train's axle loads"
    np.testing.assert_array_equal(field["x"].values, x)
    np.testing.assert_array_equal(field["offset"].values, offset)
    assert field.attrs["speed"] == 40.0 and field.attrs["depth"] == 0.0


def test_train_ground_response_on_the_centre_line_is_the_interface_under_each_axle(make_vehicle):
    """A second route to the train's field: on the centre line under the track the ground moves with the
    track-ground interface, so the train's w at offset 0 is sum_l P_l w_interface(x - a_l) of
    tg.track.moving_load (its interface from the strip compliance H, on its own default beta grid: no
    transform in gamma of the ground field, no ground_response). The two-axle wagon of the test above (unequal
    loads, +-3 m) at 40 m/s on the seed 000 track and ground. What separates the two is the centre-line
    compatibility of the two gamma routes (held to 3e-3 of the largest on a coarse grid by the test above) and
    the two default grids: measured 6.5e-6 of the largest w; 2e-4 allowed (one axle's sign lost is 71 % off,
    the loads swapped 28 %)."""
    wagon = make_vehicle(4)
    loads = (7.0e4, 5.0e4)
    train = tg.Train((wagon,), axle_loads=loads)
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    x = np.array([-8.0, -3.0, 0.0, 1.5, 3.0, 8.0])
    field = tg.track.train_ground_response(train, track, ground, 40.0, x=x, offset=[0.0])["w"].values[:, 0]
    a = train.wheelset_positions
    ref = sum(p * tg.track.moving_load(track, ground, 40.0, x=x - al)["interface"].values for p, al in zip(loads, a))
    assert np.abs(field - ref).max() < 2e-4 * np.abs(ref).max(), (field, ref)


def test_free_track_waves_of_a_winkler_beam():
    # EI beta^4 = m omega^2 - k above the cut-on sqrt(k/m); the phase velocity's minimum is v_min (eq. 14)
    track = winkler_track()
    f = np.linspace(1.0, 2000.0, 4000)
    w = 2 * np.pi * f
    beta = tg.track.free_wavenumbers(track, f)[:, 0]
    exact = np.where(M * w**2 > K, np.abs((M * w**2 - K) / EI) ** 0.25, np.nan)
    np.testing.assert_array_equal(np.isnan(beta), np.isnan(exact))
    np.testing.assert_allclose(beta[~np.isnan(beta)], exact[~np.isnan(exact)], rtol=1e-8)
    ds = tg.track.dispersion(track, None, f)
    # the minimum on a 0.5 Hz grid is within 1e-5 of the exact minimum (flat there)
    assert np.nanmin(ds["track_phase_velocity"].values) == pytest.approx(
        tg.track.winkler_critical_speed(K, EI, M), rel=1e-5
    )
    assert ds["crossing_speed"].size == 0  # no ground, no crossing
    # a free slab track has two beams: two branches; on a rigid foundation the slab is held and only the rail
    # bends (one branch; the quadratic fit of a linear determinant gave a spurious second root)
    slab = tg.SlabTrack(M, EI, 0.0, K, 0.0, 5000.0, 5e8, 0.0, 1.5)
    assert tg.track.free_wavenumbers(slab, [500.0], foundation="free").shape == (1, 2)
    assert tg.track.free_wavenumbers(slab, [500.0]).shape == (1, 1)
    assert np.isnan(tg.track.free_wavenumbers(slab, [1.0, 10.0])).all()  # below the rail's cut-on
    # the free slab track's two branches in closed form: with X = beta^4, (EI_r X - m_r w^2 + k_p)
    # (EI_s X - m_s w^2 + k_p) = k_p^2, a quadratic in X, written out here (1e-8, as for the rail above)
    f = np.array([5.0, 50.0, 300.0, 800.0])
    w2 = (2 * np.pi * f) ** 2
    ei_s, m_s = slab.slab_bending_stiffness, slab.slab_mass
    a, b = EI * ei_s, EI * (K - m_s * w2) + ei_s * (K - M * w2)
    c = (K - M * w2) * (K - m_s * w2) - K**2
    root = np.sqrt(b * b - 4 * a * c)
    x = np.stack([(-b - root) / (2 * a), (-b + root) / (2 * a)], axis=1)
    exact = np.sort(np.where(x > 0, x, np.nan) ** 0.25, axis=1)
    got = tg.track.free_wavenumbers(slab, f, foundation="free")
    np.testing.assert_array_equal(np.isnan(got), np.isnan(exact))
    np.testing.assert_allclose(got[~np.isnan(got)], exact[~np.isnan(exact)], rtol=1e-8)


def test_strip_compliance_with_viscous_ground_damping():
    # a viscous ground at its reference frequency is the hysteretic one (same complex moduli everywhere)
    g = tg.examples.seed000_ground()
    visc = tg.Ground(g.layers, g.base, damping="viscous", reference_frequency=12.0)
    beta = [0.2, 1.0, 4.0]
    a = tg.ground.strip_compliance(g, beta, 12.0, half_width=1.35).values
    b = tg.ground.strip_compliance(visc, beta, 12.0, half_width=1.35).values
    np.testing.assert_allclose(b, a, rtol=1e-12)


E_GAUGE, B = 0.75, 1.35


def lateral_winkler(pad_loss=0.0):
    """Lateral track with massless sleepers on a rigid ballast: the rail on its lateral pads, Winkler."""
    return tg.LateralTrack(M, EI, 0.0, K, pad_loss, 0.0, 0.0, 1e20, 0.0, B)


def torsional_winkler(pad_loss=0.0, ballast_stiffness=1e22):
    """Torsional track without sleeper inertia or ballast mass: in rotations a Winkler beam with
    EI e^2, m e^2 and the pads (k_p e^2) in series with the ballast's rocking stiffness k_B b^2 / 3."""
    return tg.TorsionalTrack(M, EI, 0.0, K, pad_loss, E_GAUGE, 0.0, 0.0, ballast_stiffness, 0.0, B)


@pytest.mark.parametrize("kind", ["lateral", "torsional"])
def test_lateral_and_torsional_tracks_on_a_rigid_foundation(kind):
    """The closed forms of the Winkler beam, as for the vertical track: static deflection lambda/(2k), the
    moving-load amplification 1/sqrt(1 - alpha^2) and the harmonic point receptance 1/(8 EI mu^3),
    in the track's own coordinates (lateral displacement per lateral load; rail rotation per unit
    moment, with EI e^2, m e^2, k e^2). Default or fine grids as in the vertical tests: 1e-4."""
    scale = 1.0 if kind == "lateral" else E_GAUGE**2
    track = lateral_winkler(0.05) if kind == "lateral" else torsional_winkler(0.05)
    ei, m, k = EI * scale, M * scale, K * scale
    lam = (k / (4 * ei)) ** 0.25
    static = tg.track.moving_load(track, None, 0.0, x=[0.0])["rail"]
    # a constant load at rest is at omega = 0 exactly, where hysteretic damping vanishes
    assert complex(static.values[0]) == pytest.approx(lam / (2 * k), rel=1e-4)
    elastic = lateral_winkler() if kind == "lateral" else torsional_winkler()
    v_min = tg.track.winkler_critical_speed(k, ei, m)
    w = tg.track.moving_load(elastic, None, 0.5 * v_min, x=[0.0], wavenumbers=fine_grid())["rail"].values[0]
    assert w.real == pytest.approx(lam / (2 * k) / np.sqrt(1 - 0.25), rel=1e-4)
    f = np.array([50.0, 400.0])
    rec = tg.track.receptance(track, None, f, x=[0.0], wavenumbers=fine_grid(step=0.0005))["rail"].values[:, 0]
    om = 2 * np.pi * f
    mu = ((k * (1 + 0.05j) - m * om**2) / (4 * ei)) ** 0.25
    np.testing.assert_allclose(rec, 1 / (8 * ei * mu**3), rtol=1e-4)
    units = "m N-1" if kind == "lateral" else "N-1 m-1"
    assert static.attrs["units"] == units
    # with 5 % hysteretic pad damping the largest deflection lies within 3 % of v_min
    assert float(
        tg.track.critical_speed(track, None, speeds=np.linspace(0.5, 1.5, 21) * v_min)["critical_speed"]
    ) == pytest.approx(v_min, rel=0.03)


def test_torsional_ballast_rocks_with_b_squared_over_three():
    # a ballast of vertical stiffness k_B over |y| <= b resists rocking with k_B b^2 / 3, in series with the
    # pads' k_p e^2: the static rail rotation is lambda / (2 k_eff), lambda = (k_eff / (4 EI e^2))^(1/4)
    kb = 2.0e8
    track = torsional_winkler(ballast_stiffness=kb)
    k_eff = 1 / (1 / (K * E_GAUGE**2) + 1 / (kb * B**2 / 3))
    lam = (k_eff / (4 * EI * E_GAUGE**2)) ** 0.25
    got = tg.track.moving_load(track, None, 0.0, x=[0.0])["rail"].values[0].real
    assert got == pytest.approx(lam / (2 * k_eff), rel=1e-4)


def test_lateral_and_rocking_strip_compliances():
    """Against a brute-force midpoint sum over 0 <= gamma <= 600 (7e5 points) of G_yy sinc (lateral) and
    G_zz |Q|^2 (rocking): 2e-4 (measured 4e-5 and 6e-5). The rocking compliance of a static elastic
    half-space at beta -> 0 is 9 (1 - nu) / (4 pi mu b^2) (with int (sin x - x cos x)^2 / x^5 dx = 1/4):
    3e-4 (measured 2e-5; the quadrature is tuned to a damped ground)."""
    import dataclasses

    g = tg.examples.seed000_ground()
    arrays = tg.ground.kernel_arrays(g)
    e = [np.linspace(0, 0.05, 100001), np.linspace(0.05, 1, 200001), np.linspace(1, 600, 400001)]
    for load, beta, f, c in [
        ("lateral", 0.05, 0.0, 100.0),
        ("lateral", 1.0, 10.0, 0.0),
        ("rocking", 0.3, 0.0, 100.0),
        ("rocking", 3.0, 10.0, 0.0),
    ]:
        got = tg.ground.strip_compliance(g, [beta], f, half_width=B, speed=c, load=load).values[0]
        omega = 2 * np.pi * f - beta * c
        total = 0j
        for edges in e:
            mid, d = 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)
            k = np.hypot(beta, mid)
            res = tg.ground.radial(arrays, k, np.array([omega]))[:, 0]
            if load == "lateral":
                total += np.sum((mid**2 * res[0] + beta**2 * res[4]) / k**2 * np.sinc(mid * B / np.pi) * d)
            else:
                x = mid * B
                q2 = 4 * ((np.sin(x) - x * np.cos(x)) / mid**2) ** 2 / B**2
                total += 9 / (4 * B**4) * np.sum(res[3] * q2 * d)
        assert abs(got / (total / np.pi) - 1) < 2e-4, (load, beta)
    base = dataclasses.replace(g.base, loss_factor=0.0)
    half_space = tg.Ground((), base)
    got = tg.ground.strip_compliance(half_space, [1e-4], 0.0, half_width=B, load="rocking").values[0]
    exact = 9 * (1 - base.poisson_ratio) / (4 * np.pi * base.shear_modulus * B**2)
    assert got.real == pytest.approx(exact, rel=3e-4)
    with pytest.raises(ValueError, match="load must be one of"):
        tg.ground.strip_compliance(g, [1.0], half_width=B, load="twist")


def test_lateral_and_torsional_tracks_on_the_ground():
    """Coupled to the seed 000 ground: the ground's lateral displacement on the centre line is the
    interface displacement of the lateral track (3e-3 of the largest, as for the vertical track), and
    the work-equivalent rotation (3 / 2b^3) int w y dy of the ground under the torsional track is its
    interface rotation (2e-2: a 41-point Simpson rule over the strip, against the same beta grid).
    Symmetry: py on the centre line gives v even and u, w odd in y; rocking gives w odd."""
    from scipy.integrate import simpson

    ground = tg.examples.seed000_ground()
    half = (np.arange(200) + 0.5) * 0.05
    grid = (np.concatenate([-half[::-1], half]), 0.05)
    x = np.array([-4.0, 0.0, 4.0])
    lateral = tg.examples.lateral_track()
    field = tg.track.ground_response(lateral, ground, 25.0, x=x, offset=[-6.0, 0.0, 6.0], wavenumbers=grid)
    inter = tg.track.moving_load(lateral, ground, 25.0, x=x, wavenumbers=grid)["interface"].values
    np.testing.assert_allclose(field["v"].values[:, 1], inter, atol=3e-3 * np.abs(inter).max())
    np.testing.assert_allclose(field["v"].values[:, 0], field["v"].values[:, 2], rtol=1e-9)
    np.testing.assert_allclose(field["w"].values[:, 0], -field["w"].values[:, 2], rtol=1e-9, atol=1e-25)
    np.testing.assert_allclose(field["u"].values[:, 0], -field["u"].values[:, 2], rtol=1e-9, atol=1e-25)
    # the ground is softer than the rigid foundation
    rigid = tg.track.moving_load(lateral, None, 25.0, x=[0.0])["rail"].values[0]
    assert abs(tg.track.moving_load(lateral, ground, 25.0, x=[0.0])["rail"].values[0]) > abs(rigid)

    torsional = tg.examples.torsional_track()
    y = np.linspace(-B, B, 41)
    field = tg.track.ground_response(torsional, ground, 25.0, x=x, offset=y, wavenumbers=grid)
    assert field["w"].attrs["units"] == "m N-1 m-1"
    theta = 3 / (2 * B**3) * simpson(field["w"].values * y[None, :], x=y, axis=1)
    inter = tg.track.moving_load(torsional, ground, 25.0, x=x, wavenumbers=grid)["interface"].values
    np.testing.assert_allclose(theta, inter, atol=2e-2 * np.abs(inter).max())
    np.testing.assert_allclose(field["w"].values[:, 0], -field["w"].values[:, -1], rtol=1e-9)


def test_lateral_and_torsional_tracks_reject_bad_values():
    with pytest.raises(ValueError, match="TorsionalTrack.rail_half_gauge"):
        tg.TorsionalTrack(M, EI, 0.0, K, 0.0, -0.75, 0.0, 0.0, 1e9, 0.0, B)
    with pytest.raises(ValueError, match="LateralTrack.pad_lateral_stiffness"):
        tg.LateralTrack(M, EI, 0.0, float("nan"), 0.0, 0.0, 0.0, 1e9, 0.0, B)


def test_coupled_dispersion():
    """The waves of the coupled track and ground, from the peaks of the rail receptance over beta.
    On a ground 1e4 times stiffer the track's own bending wave (rigid foundation, lightly damped) is
    found: 2e-3 (measured 5e-4; the peak of a damped wave sits slightly off the undamped root). On the
    seed 000 ground the track follows the ground's modes: at 40 Hz within 2 % of one of them (measured
    145.4 against 145.6 m/s)."""
    import dataclasses

    track = dataclasses.replace(tg.examples.seed000_track(), pad_loss_factor=0.01, ballast_loss_factor=0.01)
    g = tg.examples.seed000_ground()
    stiff = tg.Ground(
        tuple(dataclasses.replace(layer, youngs_modulus=layer.youngs_modulus * 1e4) for layer in g.layers),
        dataclasses.replace(g.base, youngs_modulus=g.base.youngs_modulus * 1e4),
    )
    ds = tg.track.dispersion(track, stiff, [300.0], modes=1, foundation="rigid")
    rigid = float(ds["track_phase_velocity"].values[0, 0])
    coupled = ds["coupled_phase_velocity"].values[0]
    assert np.nanmin(np.abs(coupled / rigid - 1)) < 2e-3
    ds = tg.track.dispersion(tg.examples.seed000_track(), g, [40.0])
    ground_modes = ds["ground_phase_velocity"].values[0]
    peaks = ds["coupled_phase_velocity"].values[0]
    peaks = peaks[np.isfinite(peaks)]
    assert peaks.size >= 1
    assert np.nanmin(np.abs(peaks[:, None] / ground_modes[None, :] - 1)) < 0.02
    assert ds["coupled_phase_velocity"].attrs["units"] == "m s-1"


def test_moving_loads_is_moving_load_at_each_frequency():
    # one pass over the rows of several load frequencies gives each one's moving_load (same table, same grids)
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    fe = np.array([0.0, 2.0, 50.0])
    x = np.array([-16.0, -2.6, 0.0, 2.6, 16.0])
    table = tg.track.ground_table(track, ground, 25.0, load_frequency=fe, x_extent=16.0)
    both = tg.track.moving_loads(track, ground, 25.0, fe, x=x, table=table)
    assert both["rail"].dims == ("excitation_frequency", "x") and both["rail"].attrs["units"] == "m N-1"
    for n, f in enumerate(fe):
        one = tg.track.moving_load(track, ground, 25.0, load_frequency=f, x=x, table=table)
        for name in ("rail", "interface"):
            np.testing.assert_allclose(
                both[name].values[n], one[name].values, rtol=1e-12, atol=1e-12 * np.abs(one[name].values).max()
            )
    with pytest.raises(ValueError, match="method"):
        tg.track.moving_loads(track, ground, 25.0, fe, x=x, method="fast")


def test_moving_loads_between_is_moving_loads_at_the_separations():
    # the matrix w(a_k - a_l) of moving_loads_between (its rows' transform by the pair kernel: the phases of
    # the positions from their steps' and each |a_k - a_l| once) against moving_loads at every separation
    # (numpy's cos and sin of beta x), same grids and table, on irregular positions (given unsorted) on the
    # seed 000 ground and on a rigid foundation: measured 5e-16 of the largest entry; 1e-12 is rounding
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    a = np.array([0.0, -2.6, -18.6, -16.0, -29.35, 3.1])
    fe = np.array([2.0, 10.0, 40.0])
    dx, inverse = np.unique(np.round(a[:, None] - a[None, :], 9), return_inverse=True)
    table = tg.track.ground_table(track, ground, 30.0, load_frequency=fe, x_extent=float(np.abs(dx).max()))
    for g, tab in ((ground, table), (None, None)):
        got = tg.track.moving_loads_between(track, g, 30.0, fe, a, table=tab)
        assert got.dims == ("excitation_frequency", "wheelset", "wheelset_load") and got.attrs["units"] == "m N-1"
        want = tg.track.moving_loads(track, g, 30.0, fe, x=dx, table=tab, outputs=("rail",))["rail"].values
        want = want[:, inverse.ravel()].reshape(fe.size, a.size, a.size)
        np.testing.assert_allclose(got.values, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


@pytest.mark.filterwarnings("ignore:the track wavenumber grid would need")
def test_a_trains_strip_compliance_from_the_grounds_grid(monkeypatch):
    # a train's extent (the Thalys set, 193 m) makes the wavenumber step 5 times finer than the ground's own
    # grid (the default grid at the ground's extent floor): the strip compliance is evaluated on that grid and
    # interpolated (track.wavenumbers.ground_grid). The rail receptance between the 26 wheelsets against the
    # compliance evaluated at every row (GROUND_GRID_RATIO = inf) on the seed 000 ground at 40 m/s and a soft
    # layered one at 80 m/s, and on the soft ground both against rows evaluated on a grid of twice the extent
    # (the rows' own error), at 0.25-120 Hz (the branch points of the longest waves near beta = 0; the P wave's
    # at 44 Hz; the pads' range). Measured, of each frequency's largest entry: interpolated against evaluated
    # 9.5e-5 at most (44 Hz: the P wave's branch point, |beta| = |omega| / c_P, lies between the ground grid's
    # nodes), 1e-7 at 0.25 Hz (evaluated there); against twice the extent 4.6e-4 (0.25 Hz, soft ground), as the
    # evaluated rows' own. Bounds: 2e-4 and 1e-3
    track = tg.examples.seed000_track()
    thalys = tg.database.train("Thalys")
    a = thalys.wheelset_positions
    fe = np.array([0.25, 10.0, 44.0, 120.0])
    dx, inverse = np.unique(np.round(a[:, None] - a[None, :], 9), return_inverse=True)
    for ground, speed in ((tg.examples.seed000_ground(), 40.0), (tg.examples.seed003_ground(), 80.0)):
        extent = float(a.max() - a.min())
        beta = tg.track.default_wavenumbers(track, ground, speed, 44.0, x_extent=extent)[0]
        assert tg.track.wavenumbers.ground_grid(track, ground, speed, 44.0, beta, extent) is not None
        assert tg.track.wavenumbers.ground_grid(track, ground, speed, 44.0, beta, 30.0) is None
        got = tg.track.moving_loads_between(track, ground, speed, fe, a).values
        with monkeypatch.context() as m:
            m.setattr(tg.track.wavenumbers, "GROUND_GRID_RATIO", np.inf)
            every = tg.track.moving_loads_between(track, ground, speed, fe, a).values
            # (the longer grid on the soft ground alone, where the rows' own error is the largest)
            far = None
            if speed == 80.0:
                far = tg.track.moving_loads(
                    track, ground, speed, fe, x=dx, x_extent=2 * float(np.abs(dx).max()), outputs=("rail",)
                )
        scale = np.abs(every).max(axis=(1, 2))[:, None, None]
        assert np.abs(got - every).max() > 0  # (the grids differ: interpolated)
        assert np.all(np.abs(got - every) <= 2e-4 * scale)
        if far is not None:
            far = far["rail"].values[:, inverse.ravel()].reshape(fe.size, a.size, a.size)
            assert np.all(np.abs(got - far) <= 1e-3 * scale) and np.all(np.abs(every - far) <= 1e-3 * scale)


def test_to_space_is_the_direct_sum_at_positions_of_either_sign():
    # _to_space takes the phases at |x| once for x and -x: against the direct sum with numpy's complex
    # exponential at positions that are not symmetric (rounding: 1e-13 of the sum of |terms|)
    rng = np.random.default_rng(5)
    beta = np.sort(rng.uniform(-30.0, 30.0, 3000))
    weights = rng.uniform(0.5, 1.5, beta.size) * 0.02
    values = rng.normal(size=beta.size) + 1j * rng.normal(size=beta.size)
    x = np.array([-40.0, -2.6, 0.0, 2.6, 7.25, 33.0])
    want = np.exp(1j * np.outer(x, beta)) @ (values * weights) / (2 * np.pi)
    got = tg.track.loads._to_space(values, beta, weights, x)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * np.abs(values * weights).sum())


def test_harmonic_loads_need_few_graded_cells(monkeypatch):
    # a harmonic load's integrand is bounded and smooth at beta = 0 (its nearest branch point is at
    # |Omega| / (c_P + c)): the default grid grades only 8 halvings past that scale, and agrees with the full
    # 30-cell grading to 1e-7 of the deflection (measured 1e-8) down to 0.25 Hz
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    fe = np.array([0.25, 3.0, 50.0])
    x = np.array([0.0, 2.6, -16.0, 18.6])
    table = tg.track.ground_table(track, ground, 25.0, load_frequency=fe, x_extent=18.6)
    short = tg.track.moving_loads(track, ground, 25.0, fe, x=x, table=table)["rail"].values
    n_short = [tg.track.default_wavenumbers(track, ground, 25.0, f, x_extent=18.6)[0].size for f in fe]
    monkeypatch.setattr(tg.track.wavenumbers, "GRADED_CELLS_PAST_BRANCH", 100)
    full = tg.track.moving_loads(track, ground, 25.0, fe, x=x, table=table)["rail"].values
    n_full = [tg.track.default_wavenumbers(track, ground, 25.0, f, x_extent=18.6)[0].size for f in fe]
    assert all(a < b for a, b in zip(n_short, n_full))
    err = np.abs(short - full).max(axis=1) / np.abs(full).max(axis=1)
    assert err.max() < 1e-7
    # a constant load keeps every cell (its integrand is logarithmic at beta = 0 on a half-space)
    beta, weights = tg.track.default_wavenumbers(track, ground, 25.0, 0.0)
    assert (np.abs(beta) < weights.max() / 2).sum() == 2 * tg.track.GRADED_CELLS


def test_a_kept_ground_transfer_serves_other_stiffnesses():
    # the transfer to the ground does not depend on the track's stiffnesses: kept once, it gives another pad's
    # ground response as computed afresh
    import dataclasses

    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    beta, _ = tg.track.default_wavenumbers(track, ground, 40.0, x_extent=10.0)
    omega = -beta * 40.0
    ys = [5.0, 10.0]
    table = tg.coupling.table_for(ground, tg.spectra.table_coverage(track, ground, beta, omega))
    kept = tg.coupling.ground_transfer(ground, beta, omega, ys, half_width=track.half_width, table=table)
    soft = dataclasses.replace(track, pad_stiffness=1e8)
    fresh = tg.track.wavenumber_ground_response(soft, ground, beta, omega, ys, table=table, surface_table=table)
    got = tg.track.wavenumber_ground_response(
        soft, ground, beta, omega, ys, table=table, surface_table=table, transfer=kept
    )
    for name in ("rail", "u", "w"):
        np.testing.assert_allclose(got[name], fresh[name], rtol=1e-12, atol=1e-12 * np.abs(fresh[name]).max())
    with pytest.raises(ValueError, match="transfer must be"):
        tg.track.wavenumber_ground_response(soft, ground, beta, omega, ys[:1], table=table, transfer=kept)
