"""The track's wavenumber grids against independent quadratures (issue 23: grids that are right at high
frequency and near damping jumps, and the coupled interface beyond the decoupled wavenumber).

Every reference here is written from the model's equations (docs/model.md, The track) without tgvkit's
track module: the rail receptance of the rigid-foundation track by the residues of its dispersion relation,
and Gauss-Legendre sums over beta of the closed-form receptance with panel edges wherever the integrand jumps
(omega = Omega - beta c = 0, hysteretic damping), refined until they stop changing. On a ground the strip
compliance comes from tg.coupling.strip_integral summed in full (every row, no static part), which
tests/test_coupling.py holds against a brute-force integral.
"""

import dataclasses
import math

import numpy as np
import pytest
import xarray as xr

import tgvkit as tg

TRACK = tg.examples.seed000_track()
LATERAL = tg.examples.lateral_track()
EMBANKMENT = tg.EmbankmentTrack(
    **{
        **dataclasses.asdict(TRACK),
        "embankment_top_half_width": 1.0,
        "embankment_height": 2.0,
        "embankment_youngs_modulus": 1e8,
        "embankment_density": 1800.0,
        "embankment_loss_factor": 0.1,
    }
)
#: a soft half-space (shear wave 150 m/s): its Rayleigh wavenumber at 200 Hz, 9 rad/m, lies beyond the
#: decoupled wavenumber of the tracks, 7.3 rad/m
SOFT = tg.Ground((), tg.Layer.from_wave_speeds(math.inf, 150.0, 300.0, 1800.0, 0.05))


# --------------------------------------------------------------------------- independent references


def _factor(eta, omega):
    return 1.0 + 1j * eta * np.sign(omega)


def _fields(track):
    """(EI, m_R, eta_R, k_p, eta_p, m_S, m_B, k_B, eta_B) in the ballasted form (lateral: its lateral values)."""
    if isinstance(track, tg.LateralTrack):
        t = track
        return (
            t.rail_lateral_bending_stiffness,
            t.rail_mass,
            t.rail_loss_factor,
            t.pad_lateral_stiffness,
            t.pad_loss_factor,
            t.sleeper_mass,
            t.ballast_mass,
            t.ballast_lateral_stiffness,
            t.ballast_loss_factor,
        )
    t = track
    return (
        t.rail_bending_stiffness,
        t.rail_mass,
        t.rail_loss_factor,
        t.pad_stiffness,
        t.pad_loss_factor,
        t.sleeper_mass,
        t.ballast_mass,
        t.ballast_stiffness,
        t.ballast_loss_factor,
    )


def stiffness(track, beta, omega, compliance=None):
    """The track's dynamic stiffness per unit length (rows, n, n), written from docs/model.md: a chain of
    nodes (rail, sleeper, [embankment top,] interface) joined by the pads (a spring) and the ballast and the
    embankment (a spring with the consistent mass of a bar, m/3 at each end and m/6 coupling); the rail bends,
    the sleeper is a mass; a rigid foundation fixes the interface, on a ground it carries 1 / H."""
    ei, m_r, eta_r, kp, eta_p, m_s, m_b, kb, eta_b = _fields(track)
    w2 = omega**2
    links = [(0, 1, kp * _factor(eta_p, omega), 0.0), (1, 2, kb * _factor(eta_b, omega), m_b)]
    if isinstance(track, tg.EmbankmentTrack):
        t = track
        k_e = (
            2
            * t.embankment_youngs_modulus
            * (t.half_width - t.embankment_top_half_width)
            / (t.embankment_height * math.log(t.half_width / t.embankment_top_half_width))
        )
        m_e = t.embankment_density * t.embankment_height * (t.embankment_top_half_width + t.half_width)
        links.append((2, 3, k_e * _factor(t.embankment_loss_factor, omega), m_e))
    n = links[-1][1] + 1
    k = np.zeros((beta.size, n, n), dtype=complex)
    k[:, 0, 0] += ei * _factor(eta_r, omega) * beta**4 - m_r * w2
    k[:, 1, 1] += -m_s * w2
    for i, j, spring, mass in links:
        k[:, i, i] += spring - mass * w2 / 3
        k[:, j, j] += spring - mass * w2 / 3
        k[:, i, j] += -spring - mass * w2 / 6
        k[:, j, i] += -spring - mass * w2 / 6
    if compliance is None:
        return k[:, : n - 1, : n - 1]
    k[:, n - 1, n - 1] += 1.0 / compliance
    return k


def reference_rows(track, beta, omega, compliance=None):
    """Rail, interface and force on the ground per unit rail load at each (beta, omega)."""
    k = stiffness(track, beta, omega, compliance)
    rhs = np.zeros(k.shape[:2], dtype=complex)
    rhs[:, 0] = 1.0
    sol = np.linalg.solve(k, rhs[..., None])[..., 0]
    out = {"rail": sol[:, 0]}
    if compliance is not None:
        out["interface"] = sol[:, -1]
        out["ground_force"] = sol[:, -1] / compliance
    return out


def gauss_panels(breaks, width, order=8):
    """Gauss-Legendre nodes and weights on panels of at most ``width`` between consecutive ``breaks``."""
    t, w = np.polynomial.legendre.leggauss(order)
    nodes, weights = [], []
    for a, b in zip(breaks[:-1], breaks[1:]):
        n = max(int(math.ceil((b - a) / width)), 1)
        edges = np.linspace(a, b, n + 1)
        half = 0.5 * np.diff(edges)[:, None]
        nodes.append((0.5 * (edges[:-1, None] + edges[1:, None]) + half * t).ravel())
        weights.append((half * w).ravel())
    return np.concatenate(nodes), np.concatenate(weights)


def rigid_reference(track, speed, load_frequency, x, *, width=0.004, reach=300.0):
    """The rail in the moving frame on a rigid foundation: a Gauss-Legendre sum over |beta| <= reach with
    panel edges at 0 and at Omega / c, the tail beyond as 1 / (EI beta^4) in closed form at x = 0 (3e-9 of
    the deflection; left out elsewhere, where it oscillates away), refined until it stops changing."""
    omega_load = 2 * np.pi * load_frequency
    breaks = [-reach, 0.0, reach]
    if speed > 0 and 0 < abs(omega_load / speed) < reach:
        breaks.append(omega_load / speed)
    beta, weights = gauss_panels(np.unique(breaks), width)
    rail = reference_rows(track, beta, omega_load - beta * speed)["rail"]
    out = np.exp(1j * np.outer(x, beta)) @ (rail * weights) / (2 * np.pi)
    return out


def residue_receptance(track, frequency, x):
    """The stationary rail receptance of the ballasted form on a rigid foundation by residues: with the
    sleeper condensed, alpha = 1 / (EI* beta^4 + s), s = -m_R w^2 + k_p* - k_p*^2 / (k_p* + k_B* - (m_S + m_B/3)
    w^2); its four poles are the roots of EI* beta^4 + s (numpy.roots), and w(x) = i sum over the poles in the
    upper half plane of exp(i beta_p |x|) / (4 EI* beta_p^3)."""
    ei, m_r, eta_r, kp, eta_p, m_s, m_b, kb, eta_b = _fields(track)
    w = 2 * np.pi * frequency
    pad, ballast = kp * (1 + 1j * eta_p), kb * (1 + 1j * eta_b)
    s = -m_r * w * w + pad - pad**2 / (pad + ballast - (m_s + m_b / 3) * w * w)
    eis = ei * (1 + 1j * eta_r)
    poles = np.roots([eis, 0.0, 0.0, 0.0, s])
    upper = poles[poles.imag > 0]
    ax = np.abs(np.asarray(x, dtype=float))
    return np.array([1j * np.sum(np.exp(1j * upper * a) / (4 * eis * upper**3)) for a in ax])


# --------------------------------------------------------------------------- the references hold


def test_the_references_agree_with_each_other():
    # the residue receptance and the Gauss sum of the same closed form (stationary, no jump): 1e-7
    x = np.array([0.0, 0.9, -2.3])
    for f in (150.0, 1000.0):
        np.testing.assert_allclose(rigid_reference(TRACK, 0.0, f, x), residue_receptance(TRACK, f, x), rtol=1e-6)
    # and the Gauss sum has converged: halving its panels changes it by < 1e-7 (moving, with the jump)
    a = rigid_reference(EMBANKMENT, 60.0, 50.0, x)
    b = rigid_reference(EMBANKMENT, 60.0, 50.0, x, width=0.002)
    np.testing.assert_allclose(a, b, rtol=1e-7)


# --------------------------------------------------------------------------- high frequency, rigid foundation


@pytest.mark.parametrize("frequency", [1000.0, 5000.0])
def test_high_frequency_moving_load_is_the_residue_receptance(frequency):
    # a load of 1 and 5 kHz moving at 1 mm/s (stationary to 1e-9: beta c << Omega) on a rigid foundation: the
    # grid reaches 20 times the rail's free bending wavenumber (4.3 and 9.8 rad/m) and puts 48 nodes on each
    # of its poles (half-width 0.02-0.05 rad/m against a step of 0.24); measured 4e-5 at x = 0 (the neglected
    # tail), 5e-6 elsewhere. 1 % is the bound; 2e-4 holds with margin
    x = np.array([0.0, 0.55, -1.9])
    got = tg.track.moving_load(TRACK, None, 1e-3, load_frequency=frequency, x=x)["rail"].values
    np.testing.assert_allclose(got, residue_receptance(TRACK, frequency, x), rtol=2e-4)


def test_ph_ml_1000hz_rigid():
    # was -1.42e-10 - 9.2e-11j against -2.45e-10 - 2.48e-10j (54 % off), no warning
    got = complex(tg.track.moving_load(TRACK, None, 1e-3, load_frequency=1000.0, x=[0.0])["rail"].values[0])
    assert got == pytest.approx(complex(residue_receptance(TRACK, 1000.0, [0.0])[0]), rel=2e-4)


def test_ph_ml_2000hz_rigid():
    # was 4 times low in its imaginary part
    got = complex(tg.track.moving_load(TRACK, None, 1e-3, load_frequency=2000.0, x=[0.0])["rail"].values[0])
    assert got == pytest.approx(complex(residue_receptance(TRACK, 2000.0, [0.0])[0]), rel=2e-4)


def test_ph_ml_5000hz_rigid():
    # the real part was of the wrong sign
    got = complex(tg.track.moving_load(TRACK, None, 1e-3, load_frequency=5000.0, x=[0.0])["rail"].values[0])
    ref = complex(residue_receptance(TRACK, 5000.0, [0.0])[0])
    assert got == pytest.approx(ref, rel=2e-4) and np.sign(got.real) == np.sign(ref.real)


def test_ph_5k_moving_vs_stationary():
    # moving_load of 5 kHz at 1 mm/s is receptance at 5 kHz (residues, attrs method) to 2e-4
    moving = complex(tg.track.moving_load(TRACK, None, 1e-3, load_frequency=5000.0, x=[0.0])["rail"].values[0])
    rec = tg.track.receptance(TRACK, None, [5000.0], x=[0.0])
    assert rec.attrs["method"] == "residues"
    assert moving == pytest.approx(complex(rec["rail"].values[0, 0]), rel=2e-4)


def test_ph_mls_1khz_20ms():
    # moving_loads at 1 kHz and 20 m/s was -1.28e-10 - 1.18e-10j against -2.45e-10 - 2.48e-10j; now the Gauss
    # sum of the closed form (with its edge at Omega / c = 314 rad/m) to 2e-4
    x = np.array([0.0, 1.1])
    got = tg.track.moving_loads(TRACK, None, 20.0, [1000.0, 2000.0], x=x)["rail"].values
    for row, f in zip(got, (1000.0, 2000.0)):
        np.testing.assert_allclose(row, rigid_reference(TRACK, 20.0, f, x, width=0.01, reach=600.0), rtol=2e-4)


def _single():
    return tg.Vehicle(5, body_mass=1000.0, wheelset_mass=500.0, primary=tg.Suspension(1e6))


def _forces_with_reference_deflection(frequency, speed):
    vehicle = _single()
    fe = np.array([frequency])
    w0 = rigid_reference(
        TRACK, speed, frequency, [0.0], width=0.01, reach=max(600.0, 4 * 2 * np.pi * frequency / speed)
    )
    deflection = xr.Dataset(
        {"rail": (("excitation_frequency", "x"), w0[None, :])},
        coords={"excitation_frequency": fe, "x": [0.0]},
        attrs={"speed": speed},
    )
    got = tg.interaction.wheel_rail_forces(vehicle, TRACK, None, speed, fe).values
    ref = tg.interaction.wheel_rail_forces(vehicle, TRACK, None, speed, fe, deflection=deflection).values
    return got, ref


def test_ph_wrf_1khz():
    # was -1.75e9 - 0.38e9j N/m against -1.75e9 - 1.01e9j with the fine-grid deflection; the forces follow the
    # deflection (2e-4) to about its accuracy
    got, ref = _forces_with_reference_deflection(1000.0, 20.0)
    np.testing.assert_allclose(got, ref, rtol=2e-4)


def test_ph_5k_wrf():
    # was 2.4 % off
    got, ref = _forces_with_reference_deflection(5000.0, 20.0)
    np.testing.assert_allclose(got, ref, rtol=2e-4)


# --------------------------------------------------------------------------- narrow peaks, damping jumps


@pytest.mark.parametrize("track", [EMBANKMENT, LATERAL], ids=["embankment", "lateral"])
@pytest.mark.parametrize("frequency", [20.0, 50.0, 200.0])
def test_lightly_damped_peaks_at_60_m_per_s(track, frequency):
    # a harmonic load moving at 60 m/s on a rigid foundation: the embankment's (loss 0.1) and the rails'
    # (0.01) and pads' (0.15) peaks are narrow where the grid's step follows the ballast's loss factor of 1.
    # Was 1.2 % (20 Hz) and 2.5 % (50 Hz) off for the embankment, 4.5 % (200 Hz) for the lateral track; the
    # nodes on the poles bring it to 2e-4 (measured 5e-6 ... 1.6e-4 at these points). 0.1 % is the bound
    x = np.array([-1.4, 0.0, 0.6])
    got = tg.track.moving_load(track, None, 60.0, load_frequency=frequency, x=x)["rail"].values
    np.testing.assert_allclose(got, rigid_reference(track, 60.0, frequency, x), rtol=1e-3)


@pytest.mark.parametrize("track", [TRACK, EMBANKMENT, LATERAL], ids=["ballasted", "embankment", "lateral"])
def test_the_damping_sign_jump_lies_on_a_cell_edge(track):
    # at 5 Hz and 60 m/s the hysteretic integrand jumps at beta = Omega / c = 0.52 rad/m: with no cell edge there
    # the rail was 0.6-0.9 % off at x = 0 and tens of % at x = +-2 m; an edge, the midpoint rule's end corrections
    # and nodes next to it give 2e-4 (measured 4e-5 at x = 0, 1.6e-4 at +-2 m)
    x = np.array([-2.0, 0.0, 2.0])
    beta, weights = tg.track.default_wavenumbers(track, None, 60.0, 5.0, x_extent=2.0)
    jump = 2 * np.pi * 5.0 / 60.0
    # the nodes on either side of the jump are the midpoints of cells that end there: as far from it as the
    # cells' widths make them, with as much weight below it as the cells below hold
    below, above = beta[beta < jump].max(), beta[beta > jump].min()
    assert jump - below < weights[beta < jump][-1] and above - jump < weights[beta > jump][0]
    got = tg.track.moving_load(track, None, 60.0, load_frequency=5.0, x=x)["rail"].values
    np.testing.assert_allclose(got, rigid_reference(track, 60.0, 5.0, x), rtol=1e-3)


@pytest.mark.parametrize("track", [TRACK, LATERAL], ids=["ballasted", "lateral"])
def test_quasi_static_grid_at_a_few_metres(track):
    # a constant load with x = [-2, 0, 2]: the grid's period follows the largest |x| (16 m) and its step the
    # hysteretic jump at beta = 0 left h^2 / 24 of the jump's derivative (1.3-2.5 % at +-2 m, 25 % in the probe
    # on other tracks); the end corrections next to the jump remove it (measured 1e-5)
    x = np.array([-2.0, 0.0, 2.0])
    for speed in (10.0, 200.0):
        got = tg.track.moving_load(track, None, speed, x=x)["rail"].values
        np.testing.assert_allclose(got, rigid_reference(track, speed, 0.0, x, width=0.01), rtol=2e-4)


def test_poles_are_the_roots_of_the_dispersion_relation():
    # track_poles against numpy.roots of EI* beta^4 + s (the residue reference's own poles), stationary
    for f in (300.0, 2000.0):
        ei, m_r, eta_r, kp, eta_p, m_s, m_b, kb, eta_b = _fields(TRACK)
        w = 2 * np.pi * f
        pad, ballast = kp * (1 + 1j * eta_p), kb * (1 + 1j * eta_b)
        s = -m_r * w * w + pad - pad**2 / (pad + ballast - (m_s + m_b / 3) * w * w)
        expected = np.sort_complex(np.roots([ei * (1 + 1j * eta_r), 0.0, 0.0, 0.0, s]))
        # (the determinant also has the roots of the sleeper's own row times the rail's: those of the
        # condensed form, which is the determinant divided by the sleeper's term)
        got = tg.track.track_poles(TRACK, 0.0, f)
        for p in expected:
            assert np.min(np.abs(got - p)) < 1e-9 * abs(p)


# --------------------------------------------------------------------------- the coupled interface


def _coupled_reference(track, ground, frequency, x, *, reach=40.0, width=0.02):
    """Stationary load on the ground: rail, interface and force on the ground in x from a Gauss sum over
    0 < beta < reach (the integrand is even) of the closed-form track with the full strip compliance."""
    load = tg.track.strip_load(track)
    beta, weights = gauss_panels(np.array([0.0, reach]), width)
    omega = np.full(beta.size, 2 * np.pi * frequency)
    h = tg.coupling.strip_integral(ground, beta, omega, track.half_width, load=load)
    rows = reference_rows(track, beta, omega, h)
    cos = np.cos(np.outer(x, beta)) * weights / np.pi
    return {name: cos @ value for name, value in rows.items()}


@pytest.mark.slow
@pytest.mark.parametrize("track", [EMBANKMENT, LATERAL], ids=["embankment", "lateral"])
def test_interface_keeps_the_ground_dynamics_beyond_the_decoupled_wavenumber(track):
    # at 200 Hz on the soft half-space the Rayleigh wavenumber (9 rad/m) lies beyond the decoupled wavenumber
    # (7.3 rad/m), where the coupled solve kept only the static strip compliance: the rail was right (6e-5) but
    # the interface and the force on the ground were 1.6-2.7 % (embankment) and 1.8-1.9 % (lateral) off. Now
    # the rows that need the dynamic compliance keep it (and the static ones its first dynamic term): within
    # 1e-3 of the reference (measured 6e-5 at x = 0, 1e-4 ... 5e-4 at 2-5 m, where the field is a tenth of it)
    x = np.array([0.0, 1.3, 3.7])
    ref = _coupled_reference(track, SOFT, 200.0, x)
    got = tg.track.moving_load(track, SOFT, 0.0, load_frequency=200.0, x=x)
    np.testing.assert_allclose(got["rail"].values, ref["rail"], rtol=1e-3)
    np.testing.assert_allclose(got["interface"].values, ref["interface"], rtol=1e-3)
    # the force on the ground, as ground_response sums it: the default grid and its rows
    beta, weights = tg.track.default_wavenumbers(track, SOFT, 0.0, 200.0, x_extent=float(np.abs(x).max()))
    rows = tg.track.wavenumber_receptance(track, SOFT, beta, np.full(beta.size, 2 * np.pi * 200.0), weights=weights)
    force = np.exp(1j * np.outer(x, beta)) @ (rows["ground_force"] * weights) / (2 * np.pi)
    np.testing.assert_allclose(force, ref["ground_force"], rtol=1e-3)


def test_static_error_bounds_the_static_part():
    # the estimate of |H / H_static - 1| (with the static rows' first dynamic term) bounds the truth on a
    # half-space and on the layered ground of [TGV], vertical and lateral, from 1.5 Rayleigh wavenumbers on
    for ground in (SOFT, tg.examples.seed000_ground()):
        for load in ("vertical", "lateral"):
            omega = 2 * np.pi * 200.0
            k_r = omega / ground.min_rayleigh_speed
            beta = k_r * np.array([1.5, 2.0, 4.0, 8.0, 16.0])
            w = np.full(beta.size, omega)
            full = tg.coupling.strip_integral(ground, beta, w, 1.35, load=load)
            static = tg.coupling.strip_integral(
                ground, beta, w, 1.35, load=load, static_only=np.ones(beta.size, dtype=bool)
            )
            estimate = tg.coupling.static_error(ground, beta, w, 1.35, load=load)
            assert np.all(np.abs(static / full - 1) <= estimate)
            # and it is not loose by more than the safety factor and a little (a check that can fail)
            assert np.all(
                estimate[estimate < 1] <= 3 * tg.constants.STATIC_ERROR_SAFETY * np.abs(static / full - 1)[estimate < 1]
            )


@pytest.mark.parametrize("cs, cp", [(150.0, 300.0), (100.0, 1000.0), (150.0, 260.0)])
def test_dynamic_coefficients_are_the_strip_integrals_limit(cs, cp):
    # (H / H_static - 1) (beta / k_S)^2 -> a at large beta (k_S the damped shear wavenumber): a_zz and, for
    # the lateral strip, a_tt = 1/2 (its beta^2 / k^3 part dominates at large beta b), to 1e-2 at beta = 40 k_S
    ground = tg.Ground((), tg.Layer.from_wave_speeds(math.inf, cs, cp, 1800.0, 0.01))
    omega = 2 * np.pi * 100.0
    k_s2 = omega**2 / (cs**2 * (1 + 0.01j))
    beta = np.array([40.0 * omega / cs])
    for load in ("vertical", "lateral"):
        full = tg.coupling.strip_integral(ground, beta, np.array([omega]), 1.35, load=load)
        # the plain static part: the strip integral with the first term taken out again (vertical)
        static = tg.coupling.strip_integral(
            ground, beta, np.array([omega]), 1.35, load=load, static_only=np.array([True])
        )
        a = tg.coupling.dynamic_coefficient(ground, load)
        if load == "vertical":
            # the static rows keep the first term: what is left is the second, a_2 k_S^4 / beta^4
            left = (full / static - 1) * beta**4 / k_s2**2
            assert abs(left[0] - tg.coupling.second_coefficient(ground)) < 0.1 * abs(
                tg.coupling.second_coefficient(ground)
            )
        else:
            first = (full / static - 1) * beta**2 / k_s2
            assert abs(first[0] - a) < 1e-2 * a
