"""The track-ground coupling module: closed-form static transfers, the two gamma transforms against each other
and against a brute-force sum, and the converged default grids (issue: converged defaults)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tgvkit as tg
from tgvkit import coupling

#: the independent reference case of the architecture issue: the seed 000 track on a homogeneous half-space
HALF_SPACE = tg.Ground((), tg.Layer(np.inf, 30e6, 0.47, 1550.0, 0.1))


def test_static_transfer_against_a_numerical_integral():
    # (1/2 pi) int Q(gamma) A / sqrt(a^2 + gamma^2) exp(i gamma y) d gamma and the two horizontal forms, on a
    # fine grid out to gamma = 4000 (the integrands decay like 1/gamma^2): 1e-4 of the largest value
    b, beta, a = 1.35, 0.4, 0.5
    g = (np.arange(2_000_000) + 0.5) * 2e-3
    q = np.sinc(g * b / np.pi)
    ys = np.array([0.0, 1.0, 5.0])
    got = coupling.static_transfer([beta], [a], ys, b)[:, 0]
    w = [(q / np.sqrt(a * a + g * g) * np.cos(g * y)).sum() * 2e-3 / np.pi for y in ys]
    u = [(q * beta / (a * a + g * g) * np.cos(g * y)).sum() * 2e-3 / np.pi for y in ys]
    v = [1j * (q * g / (a * a + g * g) * np.sin(g * y)).sum() * 2e-3 / np.pi for y in ys]
    for mine, ref in zip(got, (u, v, w)):
        np.testing.assert_allclose(mine, ref, atol=1e-4 * np.abs(ref).max())


def test_ground_transfer_against_a_brute_force_sum():
    """Per-row segments with the static part in closed form, against the plain midpoint sum on a fine grid
    out to gamma = 400 (its own truncation error is about 1e-4 of the value on the centre line): 2e-3. The sum
    takes steps of 4e-3 (the rows at 40 m/s are sub-Rayleigh, the integrands smooth): on these rows it is within
    1e-11 of the same sum on steps of 1e-3, a quarter of the ground evaluations."""
    ground, b = tg.examples.seed000_ground(), 1.35
    beta = np.array([0.05, 0.3, 1.0, 3.0])
    omega = -beta * 40.0
    ys = np.array([0.0, 5.0])
    got = coupling.ground_transfer(ground, beta, omega, ys, half_width=b, method="direct")
    arrays = tg.ground.kernel_arrays(ground)
    step = 4e-3
    g = (np.arange(100_000) + 0.5) * step
    for i, (bb, ww) in enumerate(zip(beta, omega)):
        k = np.hypot(bb, g)
        res = tg.ground.radial(arrays, k, np.array([ww]))[:, 0]
        q = np.sinc(g * b / np.pi) * step / np.pi
        w = np.array([(res[3] * q * np.cos(g * y)).sum() for y in ys])
        u = np.array([(bb / k * res[1] * q * np.cos(g * y)).sum() for y in ys])
        np.testing.assert_allclose(got["w"][i], w, rtol=2e-3, atol=2e-3 * np.abs(w).max())
        np.testing.assert_allclose(got["u"][i], u, rtol=2e-3, atol=2e-3 * np.abs(u).max())


def test_ground_transfer_v_against_a_brute_force_sum():
    """v, across the track, of the vertical strip load, against the plain midpoint sum written here,
    v = (1/2pi) int (gamma / k) G_rz Q e^{i gamma y} d gamma = (i / pi) int_0^inf (gamma / k) G_rz Q sin(gamma y)
    d gamma (G_yz = sin(theta) G_rz: odd in gamma, so the sine half), at an offset under the strip (0.7 m, b =
    1.35 m) and one beyond it (5 m). Rows of a load at 40 m/s (omega = -40 beta, sub-Rayleigh: no pole on the
    gamma axis, the integrands smooth) and two mirrored ones summed at their own signed (beta, omega), which
    ground_transfer takes from (|beta|, |omega|): (-1, +40) the conjugate of (1, -40), (-3, -120) equal to
    (3, -120) (v even in beta). The sum to gamma = 400 on steps of 4e-3 is converged to 3e-5 of the largest
    value of a row (against steps of 1e-3 to 1600 rad/m: its truncation; steps of 2e-3 change nothing).
    ground_transfer's default segments are 3.4e-3 off it on the beta = 3 rows, at 0.7 m (6e-4 at beta = 1, below
    5e-6 at beta <= 0.3); refinement=4 brings that to 2e-5, so it is the default quadrature's own error, inside
    the 1 % it promises: 5e-3 of the row's largest value allowed. On the first row a flipped v or a v odd in
    beta is 200 % off, a flipped static part (static_transfer's v) 120 %, a v left unconjugated at omega < 0
    20 % (its imaginary part is a tenth of it there)."""
    ground, b = tg.examples.seed000_ground(), 1.35
    beta = np.array([0.05, 0.3, 1.0, 3.0, -1.0, -3.0])
    omega = np.array([-2.0, -12.0, -40.0, -120.0, 40.0, -120.0])
    ys = np.array([0.7, 5.0])
    got = coupling.ground_transfer(ground, beta, omega, ys, half_width=b, method="direct")
    arrays = tg.ground.kernel_arrays(ground)
    step = 4e-3
    g = (np.arange(100_000) + 0.5) * step
    q = np.sinc(g * b / np.pi) * step / np.pi
    for i, (bb, ww) in enumerate(zip(beta, omega)):
        k = np.hypot(bb, g)
        g_rz = tg.ground.radial(arrays, k, np.array([ww]))[1, 0]
        v = np.array([1j * (g / k * g_rz * q * np.sin(g * y)).sum() for y in ys])
        assert np.abs(got["v"][i] - v).max() < 5e-3 * np.abs(v).max(), (bb, ww, got["v"][i], v)


def test_fft_and_direct_transfers_agree():
    """Uniform offsets by FFT over a uniform gamma grid (the TGV program's way) against the exact sums on
    per-row segments: 1e-2 of the largest value (the FFT grid's period and range are the program's)."""
    ground, b = tg.examples.seed000_ground(), 1.35
    f = np.array([5.0, 20.0, 40.0])
    omega = 2 * np.pi * f
    beta = -omega / 25.0
    ys = np.arange(32) * 0.25
    fft = coupling.ground_transfer(ground, beta, omega, ys, half_width=b, method="fft")
    direct = coupling.ground_transfer(ground, beta, omega, ys, half_width=b, method="direct")
    for name in "uvw":
        scale = np.abs(direct[name]).max()
        assert np.abs(fft[name] - direct[name]).max() < 1e-2 * scale, name


@pytest.mark.parametrize("load", ["vertical", "lateral", "rocking"])
def test_offsets_from_the_centre_line_by_cosine_and_sine_transforms(load):
    """Uniform offsets from y = 0 go by the cosine and sine transforms of the gamma > 0 half (each component
    even or odd in gamma); the same offsets from 1e-300 m take the complex FFT of both halves on the same grid:
    equal to rounding (measured 6e-16), on the surface and below it."""
    ground, b = tg.examples.seed000_ground(), 1.35
    fe = np.concatenate([[0.0], tg.spectra.excitation_set()])
    omega = np.full(fe.size, 2 * np.pi * 40.0)
    beta = np.where(fe == 40.0, 1e-4, (2 * np.pi * fe - omega) / 25.0)
    ys = np.arange(256) * 0.25
    for depth in (0.0, 3.0):
        halves = coupling.ground_transfer(ground, beta, omega, ys, half_width=b, load=load, method="fft", depth=depth)
        both = coupling.ground_transfer(
            ground, beta, omega, ys + 1e-300, half_width=b, load=load, method="fft", depth=depth
        )
        for n in "uvw":
            assert np.abs(halves[n] - both[n]).max() < 1e-13 * np.abs(both[n]).max(), (depth, n)


def _doppler_rows(f):
    """Twelve rows of one frequency f [Hz]: a constant load and eleven excitations (1.5 ... 41.5 Hz) at 25 m/s."""
    fe = np.concatenate([[0.0], 1.5 + 4.0 * np.arange(11)])
    omega = np.full(fe.size, 2 * np.pi * f)
    return (2 * np.pi * fe - omega) / 25.0, omega


@pytest.mark.parametrize("f", [20.0, -20.0, 3.0])
@pytest.mark.parametrize("load", ["vertical", "lateral", "rocking"])
def test_lines_of_one_frequency_against_the_ground_kernel(f, load, monkeypatch):
    """Rows sharing one frequency take G from a line in ln k at that frequency (evaluated by the ground
    kernel, cubic in between, at a ground table's step: 4 nodes per pole half-width): against the kernel at
    every point, on the surface and 2.5 m below, by exact sums and by FFT. Error per largest displacement of
    the set: measured at most 9.4e-5 (lateral at 20 Hz), below 1e-8 at 3 Hz; asserted 2e-4. (The
    evanescent values far from the track are small differences of large terms, so the norm is the set's
    largest value, as for the 2-D table, whose noise there is the same.)"""
    ground, b = tg.examples.seed000_ground(), 1.35
    beta, omega = _doppler_rows(f)
    assert coupling.lined_rows(ground, beta, omega, coupling.gamma_reach(ground, beta, omega, b, load=load)).all()
    for depth in (0.0, 2.5):
        for ys, method in ((np.array([0.0, 5.0, 20.0]), "direct"), (np.arange(32) * 0.5, "fft")):
            lined = coupling.ground_transfer(
                ground, beta, omega, ys, half_width=b, load=load, depth=depth, method=method
            )
            with monkeypatch.context() as m:
                m.setattr(tg.constants, "LINE_MIN_ROWS", 10**9)
                kernel = coupling.ground_transfer(
                    ground, beta, omega, ys, half_width=b, load=load, depth=depth, method=method
                )
            scale = max(np.abs(kernel[n]).max() for n in "uvw")
            for n in "uvw":
                assert np.abs(lined[n] - kernel[n]).max() < 2e-4 * scale, (depth, method, n)


def _quadrants(f):
    """The rows of :func:`_doppler_rows` at (+-beta, +-omega): four sets that mirror one another."""
    beta, omega = _doppler_rows(f)
    return np.concatenate([beta, -beta, beta, -beta]), np.concatenate([omega, omega, -omega, -omega])


@pytest.mark.parametrize("load", ["vertical", "lateral", "rocking"])
def test_mirrored_rows_against_the_flexibility(load):
    """Rows (+-beta, +-omega) are computed once, at (|beta|, |omega|) (48 rows, 12 computed, from lines of
    20 Hz), the others from the ground's symmetry under x -> -x (u odd in beta, v and w even) and its
    reality (the conjugate at -omega). Against a midpoint sum, at each row's own signed beta and omega, of
    tg.ground.flexibility 2.5 m down times the strip load's transform (the kernel's module docstring; no
    closed-form static part there; the integrand has fallen below exp(-37) at gamma = 15): measured at most
    4.7e-7 (vertical), 1.3e-6 (lateral), 5.1e-7 (rocking) of each component's largest value; asserted 1e-3
    (with u's sign or the conjugate left out, it fails)."""
    ground, b, depth = tg.examples.seed000_ground(), 1.35, 2.5
    beta, omega = _quadrants(20.0)
    ys = np.array([0.0, 3.0, 8.0])
    got = coupling.ground_transfer(ground, beta, omega, ys, half_width=b, load=load, depth=depth, method="direct")
    dg = 0.004
    gamma = (np.arange(-3750, 3750) + 0.5) * dg
    x = gamma * b
    if load == "rocking":  # pz = 3 y / (2 b^3) per unit moment
        q = 1.5 / b**2 * (-2j) * (np.sin(x) - x * np.cos(x)) / (gamma**2 * b)
    else:
        q = np.sin(x) / x
    column = 1 if load == "lateral" else 2
    for row in (3, 15, 27, 39, 8, 44):  # one beta in each quadrant, and two others
        g = tg.ground.flexibility(ground, [beta[row]], gamma, omega[row] / (2 * np.pi), receiver_depth=depth).values[
            :, column, 0, 0, :
        ]
        ref = (g * q) @ np.exp(1j * gamma[:, None] * ys[None, :]) * dg / (2 * np.pi)
        for i, n in enumerate("uvw"):
            assert np.abs(got[n][row] - ref[i]).max() < 1e-3 * np.abs(ref[i]).max(), (row, n)


def test_mirrored_strip_integrals_against_the_flexibility():
    """The strip integrals of mirrored rows (one computed, from a line of 20 Hz; the conjugate at -omega):
    against ``(1/pi) int_0^inf G_zz sinc(gamma b) d gamma`` of tg.ground.flexibility at each row's own beta
    and omega, its static part ``A / k`` (tg.ground.static_constants) in closed form and the remainder by a
    midpoint sum to gamma = 60: measured 1.3e-6; asserted 1e-3 (without the conjugate: 0.12)."""
    from scipy.special import iti0k0

    ground, b = tg.examples.seed000_ground(), 1.35
    beta, omega = _quadrants(20.0)
    got = coupling.strip_integral(ground, beta, omega, b)
    dg = 0.002
    gamma = (np.arange(30000) + 0.5) * dg
    for row in (3, 15, 27, 39):
        a = tg.ground.static_constants(ground, omega[row])[0]
        g = tg.ground.flexibility(ground, [beta[row]], gamma, omega[row] / (2 * np.pi)).values[2, 2, 0, 0]
        k = np.hypot(beta[row], gamma)
        u = abs(beta[row]) * b
        ref = np.sum((g - a / k) * np.sin(gamma * b) / (gamma * b)) * dg / np.pi + a * iti0k0(u)[1] / (np.pi * u)
        assert abs(got[row] - ref) < 1e-3 * abs(ref), row


@pytest.mark.parametrize("load", ["vertical", "lateral", "rocking"])
def test_strip_integrals_of_one_frequency_from_lines(load, monkeypatch):
    """The strip integrals of rows sharing one frequency (every row summed) from a line of it, against the
    kernel at every point: measured at most 9.4e-5 of the largest value (lateral at 20 Hz; vertical 2.5e-6),
    asserted 2e-4 as for the transfer."""
    ground, b = tg.examples.seed000_ground(), 1.35
    for f in (20.0, -20.0, 3.0):
        beta, omega = _doppler_rows(f)
        assert coupling.strip_lined_rows(ground, beta, omega, b).all()
        lined = coupling.strip_integral(ground, beta, omega, b, load=load)
        with monkeypatch.context() as m:
            m.setattr(tg.constants, "LINE_MIN_ROWS", 10**9)
            kernel = coupling.strip_integral(ground, beta, omega, b, load=load)
        assert np.abs(lined - kernel).max() < 2e-4 * np.abs(kernel).max(), f


def test_lines_are_kept_and_extended_to_the_same_values():
    """A second call whose rows reach further extends the lines kept from the first (only the new nodes are
    evaluated): the same values as from lines made afresh, to rounding."""
    ground, b = tg.examples.seed000_ground(), 1.35
    beta, omega = _doppler_rows(20.0)
    ys = np.array([2.0, 8.0])
    coupling._line_cache.clear()
    coupling.ground_transfer(ground, beta[:6], omega[:6] * 0 + omega[0], ys, half_width=b)  # too few rows
    coupling.ground_transfer(ground, beta[:9], omega[:9], ys, half_width=b)  # shorter lines
    kept = coupling.ground_transfer(ground, beta, omega, ys, half_width=b)
    coupling._line_cache.clear()
    fresh = coupling.ground_transfer(ground, beta, omega, ys, half_width=b)
    for n in "uvw":
        np.testing.assert_allclose(kept[n], fresh[n], rtol=1e-13, atol=1e-13 * np.abs(fresh[n]).max())


def test_a_transfer_of_lined_rows_below_the_surface_needs_no_table(monkeypatch):
    """Below the surface a table would serve the transfer alone; lined rows need none (tables_for gives None):
    tg.spectra.transfer then agrees with the kernel evaluated at every point of the transfer (the strip
    integrals on the same surface table): measured 1.1e-4 (the receivers on the layer's base), asserted
    3e-4. (A 2-D table for the transfer instead differs from the kernel by 5e-4 on the surface here, where
    the lines differ by 6e-6.)"""
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    beta, omega = _doppler_rows(20.0)
    assert tg.spectra.table_coverage(track, ground, beta, omega, depth=2.0) == (np.inf, 0.0, 0.0)
    surface = coupling.tables_for(ground, tg.spectra.table_coverage(track, ground, beta, omega))
    lined = tg.spectra.transfer(track, ground, beta, omega, [3.0, 10.0], depth=2.0)
    monkeypatch.setattr(tg.constants, "LINE_MIN_ROWS", 10**9)
    kernel = tg.spectra.transfer(track, ground, beta, omega, [3.0, 10.0], depth=2.0, table={0.0: surface, 2.0: None})
    scale = max(np.abs(kernel[n]).max() for n in "uvw")
    for n in "uvw":
        assert np.abs(lined[n] - kernel[n]).max() < 3e-4 * scale, n


@pytest.mark.slow
@pytest.mark.parametrize("speed", [40.0, 90.0])
def test_default_ground_response_is_converged(speed):
    """The largest surface displacement along x at 5 and 10 m from the track, default grids against the same
    call with every step divided and every range multiplied by 1.5 (computed here): within 1 %. Measured:
    3e-5 and 7e-5 at 40 m/s, 4e-5 and 5e-5 at 90 m/s (against refinement 2)."""
    track = tg.examples.seed000_track()
    x = np.linspace(-30, 30, 61)
    default = tg.track.ground_response(track, HALF_SPACE, speed, x=x, offset=[5.0, 10.0])
    fine = tg.track.ground_response(track, HALF_SPACE, speed, x=x, offset=[5.0, 10.0], refinement=1.5)
    a, b = (np.abs(d["w"]).max("x").values for d in (default, fine))
    np.testing.assert_allclose(a, b, rtol=1e-2)


@pytest.mark.parametrize("speed", [40.0, 90.0])
def test_default_load_spectrum_is_converged(speed):
    """A constant unit load at 5 Hz seen at 5 and 10 m: default against refinement 3 (computed here), within
    1 % (measured: 9e-4 at 40 m/s, 10 m; below 1e-4 elsewhere)."""
    track = tg.examples.seed000_track()
    a, b = (
        np.abs(tg.spectra.load_spectrum(track, HALF_SPACE, speed, 0.0, [5.0], [5.0, 10.0], refinement=r)["w"].values)
        for r in (1.0, 3.0)
    )
    np.testing.assert_allclose(a, b, rtol=1e-2)


def test_no_private_imports_across_modules():
    # one module uses another's public functions only
    import pathlib
    import re

    root = pathlib.Path(tg.__file__).parent
    bad = []
    for path in root.glob("*.py"):
        for line in path.read_text().splitlines():
            if re.search(r"from \.(ground|track|spectra|interaction|coupling|vehicle|params) import .*\b_[a-z]", line):
                bad.append(f"{path.name}: {line.strip()}")
    assert not bad, bad


def test_strip_quadrature_stays_small_near_beta_zero():
    """Regression: rows next to beta = 0 (the graded cells of the ground field's grid, the Doppler stand-in)
    once took millions of points. The segments grade geometrically instead: a few hundred points per row,
    whatever |beta| (counted as the kernels count them, three Gauss-Legendre points per panel)."""
    ground = tg.examples.seed000_ground()
    beta = np.array([-8.5e-12, 1e-9, 1e-6, 1e-4, 0.01, 1.0])
    for c, f in ((150.0, 0.0), (25.0, 0.0), (25.0, 100.0)):
        edges, steps = coupling.strip_quadrature(ground, beta, 2 * np.pi * f - beta * c, 1.35)
        points = (3 * np.ceil(np.clip(np.diff(edges, axis=1), 0, None) / (3 * steps))).sum(axis=1)
        assert points.max() < 5000, (c, f, points)


def test_static_strip_compliance_on_a_rigid_base_at_beta_zero():
    # a layer on a rigid base carries a static line load with a finite displacement (G_zz -> h / M at k -> 0,
    # no logarithm): H(0, 0) = (1/pi) int_0^inf G_zz(gamma, 0) sinc(gamma b) d gamma. Against that integral by
    # scipy's adaptive quadrature of the kernel's G_zz (QAWF for the oscillatory tail), an independent
    # quadrature of the same integrand: measured 1.5e-7; 1e-5 allows for quad's own tolerance. It was refused as
    # infinite ("on a half-space grows logarithmically") before
    from scipy.integrate import quad

    ground = tg.Ground((tg.Layer(2.0, 30e6, 0.3, 1800.0, 0.05),), "rigid")
    b = 1.35

    def gzz(gamma):
        return tg.ground.vertical_compliance(ground, [gamma], 0.0).values[0, 0].real

    near, _ = quad(lambda g: gzz(g) * np.sinc(g * b / np.pi), 0.0, 40.0, limit=400, epsabs=0, epsrel=1e-10)
    tail, _ = quad(lambda g: gzz(g) / (g * b), 40.0, np.inf, weight="sin", wvar=b, epsabs=1e-18)
    exact = (near + tail) / np.pi
    got = tg.coupling.strip_compliance(ground, [0.0, 1e-9], 0.0, half_width=b).values
    assert got[0].imag == 0.0 and got[0].real == pytest.approx(exact, rel=1e-5)
    assert got[0] == pytest.approx(got[1], rel=1e-6)  # continuous at beta = 0
    # still refused on a half-space, where it is infinite
    with pytest.raises(ValueError, match="grows logarithmically"):
        tg.coupling.strip_compliance(HALF_SPACE, [0.0], 0.0, half_width=b)


def test_static_rocking_strip_compliance_on_a_rigid_base_at_beta_zero():
    # the rocking pressure p y / b on |y| <= b per unit moment (moment 2 b^2 p / 3) has the transform
    # (3 / (2 b^2)) Q, Q = int_{-b}^{b} (y / b) exp(-i gamma y) dy = -2i (sin x - x cos x) / (b gamma^2), x = gamma b,
    # and the work-matched rotation (3 / (2 b^3)) int w y dy picks out b conj(Q): H_theta = 9 / (4 b^4) (1/pi)
    # int_0^inf G_zz(gamma, 0) |Q|^2 d gamma. By scipy's adaptive quadrature of the kernel's G_zz on [0, 40] and,
    # beyond, (sin x - x cos x)^2 = (1 + x^2) / 2 + (x^2 - 1) / 2 cos 2x - x sin 2x with QAWF for the cosine and
    # sine parts (the tail is 4e-4 of the whole); quad's error estimates are below 1e-10 of the result. Measured
    # against strip_compliance: 1.9e-5, which is tgvkit's 3-point Gauss panels and its tail cut at 40 / b (the
    # lateral and rocking checks of tests/test_track.py find 4e-5 and 6e-5 against a brute-force sum); 1e-4
    from scipy.integrate import quad

    ground = tg.Ground((tg.Layer(2.0, 30e6, 0.3, 1800.0, 0.05),), "rigid")
    b = 1.35

    def gzz(gamma):
        return tg.ground.vertical_compliance(ground, [gamma], 0.0).values[0, 0].real

    def weight(gamma):  # |Q|^2, by its series below x = 1e-3 where the difference cancels
        x = gamma * b
        if x < 1e-3:
            return 4 * b**4 * gamma**2 / 9 * (1 - x * x / 5)
        return 4 * (np.sin(x) - x * np.cos(x)) ** 2 / (b**2 * gamma**4)

    cut = 40.0
    near, _ = quad(lambda g: gzz(g) * weight(g), 0.0, cut, limit=400, epsabs=0, epsrel=1e-9)
    flat, _ = quad(
        lambda g: gzz(g) * 2 * (1 + (g * b) ** 2) / (b**2 * g**4), cut, np.inf, epsabs=1e-20, epsrel=1e-9, limit=400
    )
    cosine, _ = quad(
        lambda g: gzz(g) * 2 * ((g * b) ** 2 - 1) / (b**2 * g**4), cut, np.inf, weight="cos", wvar=2 * b, epsabs=1e-20
    )
    sine, _ = quad(lambda g: -gzz(g) * 4 * b / (b**2 * g**3), cut, np.inf, weight="sin", wvar=2 * b, epsabs=1e-20)
    exact = 9 / (4 * b**4) * (near + flat + cosine + sine) / np.pi
    got = tg.coupling.strip_compliance(ground, [0.0, 1e-4], 0.0, half_width=b, load="rocking").values
    assert got[0].imag == 0.0 and got[0].real == pytest.approx(exact, rel=1e-4)
    assert got[1] == pytest.approx(got[0], rel=1e-6)  # continuous at beta = 0


def test_a_refused_strip_quadrature_names_its_cause():
    # more than MAX_STRIP_POINTS per wavenumber is refused; the reason names what makes the points: a large
    # wavenumber (the integral runs to 10 |beta| at steps ~ 1/(2b)), a wide strip (steps pi / (16 b)), a high
    # |omega| (6 Rayleigh wavenumbers), or the poles of a contrasted lightly damped ground, and the allowed
    # range it gives (linear in the cause) is accepted
    ground = tg.examples.seed000_ground()
    with pytest.raises(ValueError, match=r"wavenumber_x = 10000 rad/m is too large .*up to about 4.9\d*e\+03 rad/m"):
        tg.coupling.strip_compliance(ground, [1e4], 10.0, half_width=1.35)
    assert np.isfinite(tg.coupling.strip_compliance(ground, [4.8e3], 10.0, half_width=1.35).values).all()
    with pytest.raises(ValueError, match=r"half_width = 10000 m is too wide .*up to about 4.3e\+03 m"):
        tg.coupling.strip_compliance(ground, [0.5], 10.0, half_width=1e4)
    assert np.isfinite(tg.coupling.strip_compliance(ground, [0.5], 10.0, half_width=4.2e3).values).all()
    with pytest.raises(ValueError, match=r"\|omega\| is too high for this ground"):
        tg.track.rail_deflection(tg.examples.seed000_track(), ground, [1e4])
    soft = tg.Ground((tg.Layer(2.0, 300e6, 0.3, 2000, 1e-3), tg.Layer(2.0, 1e5, 0.3, 1800, 1e-3)), ground.base)
    with pytest.raises(ValueError, match="over the surface-wave poles.*raise the loss factor or reduce the contrast"):
        tg.coupling.strip_compliance(soft, [0.01], 100.0, half_width=1.35)


def test_dynamic_transfer_against_a_numerical_integral():
    # (1/2 pi) int Q(gamma) / (a^2 + gamma^2)^{n + 1/2} exp(i gamma y) d gamma, n = 1, 2, on a fine midpoint
    # grid out to gamma = 800 (the integrands fall like gamma^-4 and faster: the truncated tail is below
    # 1e-12 of the value at y = 0), at offsets inside, on the edge of and outside the strip: 1e-7
    b, a = 1.2, 0.7
    g = (np.arange(400_000) + 0.5) * 2e-3
    q = np.sinc(g * b / np.pi)
    ys = np.array([0.0, 0.6, 1.2, 4.0, 15.0])
    got = coupling.dynamic_transfer([a], ys, b)[:, 0]
    for n in (1, 2):
        ref = np.array([(q / (a * a + g * g) ** (n + 0.5) * np.cos(g * y)).sum() * 2e-3 / np.pi for y in ys])
        np.testing.assert_allclose(got[n - 1], ref, rtol=1e-7)


def test_the_remainder_after_the_dynamic_terms_falls_like_k_to_the_minus_7():
    # G_zz of a half-space less A / sqrt(k^2 + kappa^2) + C / (k^2 + kappa^2)^{3/2} + D / (k^2 + kappa^2)^{5/2}
    # (dynamic_constants) is of order k^-7: doubling k from 10 k_S divides it by 2^7 = 128 (within 15 %, the
    # next order's share at 10 k_S); without the two terms it would fall like k^-3 (a factor 8)
    ground = tg.Ground(
        layers=(),
        base=tg.Layer(thickness=math.inf, youngs_modulus=1.6e8, poisson_ratio=0.35, density=1900.0, loss_factor=0.05),
    )
    omega = 2 * np.pi * 30.0
    top = ground.all_layers[0]
    k_s = omega / top.shear_wave_speed
    kappa2 = (omega / ground.min_rayleigh_speed) ** 2
    a_top = tg.ground.static_constants(ground, omega)[0]
    c, d = coupling.dynamic_constants(ground, omega, a_top, kappa2)
    rest = []
    for k in (10 * k_s, 20 * k_s):
        flex = tg.ground.flexibility(ground, k, 0.0, omega / (2 * np.pi))
        g_zz = complex(flex.sel(component="z", load_component="z").squeeze())
        r2 = k * k + kappa2
        rest.append(g_zz - a_top / np.sqrt(r2) - c / r2**1.5 - d / r2**2.5)
    assert abs(rest[0] / rest[1]) == pytest.approx(128, rel=0.15)


def test_far_field_floor_of_the_quasi_static_transfer():
    # the quasi-static rows (beta = -omega / c) of a load at 30 and 40 m/s on the [TGV] track and ground, at
    # 11-19 m: the evanescent field falls to 1e-14 of its value on the track; the default quadrature's floor
    # stays below 1e-6 of that value (it was 1.6e-5 when the gamma integral's truncated k^-3 tail set it), and
    # where the field is above 1e-6 of it, within 1 % (it was 26 % off). Reference: direct evaluation at
    # refinement 4 (its own floor measured at 1e-13)
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    ys = np.array([0.0, 11.0, 16.0, 19.0])
    f = np.array([2.0, 4.0, 7.0, 10.0, 14.0, 22.0, 35.0, 55.0, 90.0])
    for c in (30.0, 40.0):
        omega = 2 * np.pi * f
        beta = -omega / c
        got = tg.spectra.transfer(track, ground, beta, omega, ys)["w"]
        ref = tg.spectra.transfer(track, ground, beta, omega, ys, table={0.0: None}, method="direct", refinement=4)["w"]
        on_track = np.abs(ref[:, :1])
        err = np.abs(got - ref)[:, 1:]
        assert (err / on_track).max() < 1e-6
        big = np.abs(ref[:, 1:]) > 1e-6 * on_track
        assert (err[big] / np.abs(ref[:, 1:][big])).max() < 0.01
