"""Vehicle dynamics: receptances against closed forms, reciprocity, natural frequencies against
independent solutions (seed 000 Table 1, eqs. 1-7)."""

import numpy as np
import pytest
from conftest import ALL_TYPES

import tgvkit as tg

FREQS = np.array([-40.0, -3.0, 0.5, 1.0, 2.7, 8.0, 25.0, 90.0, 250.0])


def quadratic_roots(a, b, c):
    """Both roots of a x^2 + b x + c = 0 (real, for the symmetric positive systems below)."""
    disc = np.sqrt(b * b - 4 * a * c)
    return np.array([(-b - disc) / (2 * a), (-b + disc) / (2 * a)])


def hz(lam):
    return np.sqrt(np.asarray(lam)) / (2 * np.pi)


def test_type5_receptance_closed_form():
    # two masses on one suspension: alpha = (k - W^2 mc) / (W^2 (W^2 mc mw - k (mc + mw)))
    susp = tg.Suspension(2.0e6, damping=8.0e3, loss_factor=0.05)
    veh = tg.Vehicle(5, body_mass=4000.0, wheelset_mass=900.0, primary=susp)
    alpha = tg.vehicle.receptance(veh, FREQS).values[:, 0, 0]
    w = 2 * np.pi * FREQS
    k = 2.0e6 * (1 + 1j * 0.05 * np.sign(w)) + 1j * w * 8.0e3
    exact = (k - w**2 * 4000.0) / (w**2 * (w**2 * 4000.0 * 900.0 - k * 4900.0))
    # both sides are a handful of flops in double precision
    np.testing.assert_allclose(alpha, exact, rtol=1e-10)


def test_type5_receptance_with_series_damper_closed_form():
    # eq. (2): a damper with its own series stiffness, through the same closed form
    susp = tg.Suspension(0.359e6, damping=8400.0, series_stiffness=14e6)
    veh = tg.Vehicle(5, body_mass=5000.0, wheelset_mass=1375.0, primary=susp)
    w = 2 * np.pi * FREQS
    iwc = 1j * w * 8400.0
    k = 0.359e6 + iwc * 14e6 / (14e6 + iwc)
    exact = (k - w**2 * 5000.0) / (w**2 * (w**2 * 5000.0 * 1375.0 - k * 6375.0))
    np.testing.assert_allclose(tg.vehicle.receptance(veh, FREQS).values[:, 0, 0], exact, rtol=1e-10)


@pytest.mark.parametrize("vehicle_type", ALL_TYPES)
def test_receptance_is_reciprocal_and_real_in_time(make_vehicle, vehicle_type):
    veh = make_vehicle(vehicle_type)
    alpha = tg.vehicle.receptance(veh, FREQS)
    assert alpha.dims == ("frequency", "wheelset", "wheelset_load")
    assert alpha.attrs["units"] == "m N-1"
    a = alpha.values
    assert np.all(np.isfinite(a))
    scale = np.abs(a).max(axis=(1, 2))[:, None, None]
    # reciprocity: the dynamic stiffness matrix is complex symmetric, so is its inverse (round-off only)
    np.testing.assert_allclose(a, np.swapaxes(a, 1, 2), atol=1e-12 * scale.max(), rtol=1e-10)
    # a real time signal: alpha(-f) = conj(alpha(f)) (hysteretic terms carry sign(omega))
    neg = tg.vehicle.receptance(veh, -np.abs(FREQS)).values
    pos = tg.vehicle.receptance(veh, np.abs(FREQS)).values
    np.testing.assert_allclose(neg, np.conj(pos), rtol=1e-12, atol=0)


@pytest.mark.parametrize("vehicle_type", (1, 3, 4, 5, "quarter"))
def test_receptance_tends_to_the_unsprung_mass(make_vehicle, vehicle_type):
    # far above the suspension modes each wheelset behaves as a free mass: alpha_ll -> -1/(m_w W^2);
    # the relative correction is of order k1/(m_w W^2) ~ 1e-6 at 3 kHz
    veh = make_vehicle(vehicle_type)
    f = 3000.0
    a = tg.vehicle.receptance(veh, f).values[0]
    w = 2 * np.pi * f
    np.testing.assert_allclose(np.diag(a).real, -1.0 / (veh.wheelset_mass * w**2), rtol=1e-4)
    off = a - np.diag(np.diag(a))
    assert np.abs(off).max() <= 1e-4 * np.abs(np.diag(a)).min()


def test_type2_wheelsets_in_the_bogie_frame(make_vehicle):
    # far above the secondary modes a type II bogie (with its wheelsets) is a free rigid body:
    # bounce mass M_B + 2 M_W, pitch inertia J_B + 2 M_W l_w^2
    veh = make_vehicle(2)
    f = 3000.0
    w = 2 * np.pi * f
    a = tg.vehicle.receptance(veh, f).values[0]
    m = veh.bogie_mass + 2 * veh.wheelset_mass
    j = veh.bogie_pitch_inertia + 2 * veh.wheelset_mass * veh.wheelset_half_spacing**2
    lw = veh.wheelset_half_spacing
    expected_11 = -(1 / m + lw**2 / j) / w**2
    expected_12 = -(1 / m - lw**2 / j) / w**2
    np.testing.assert_allclose([a[0, 0].real, a[0, 1].real], [expected_11, expected_12], rtol=1e-4)
    assert abs(a[0, 2]) < 1e-4 * abs(a[0, 0])  # the two bogies decouple


def test_mk3_natural_frequencies_against_independent_solution(mk3):
    """Fixed wheelsets decouple the Mk3 coach into bounce, pitch and bogie-pitch problems.

    Independent of the assembled matrices: bounce (z_c, z_B1 = z_B2), pitch (phi_c,
    z_B1 = -z_B2) and each bogie's pitch, written out by hand.
    """
    mc, jc, mb, jb = mk3.body_mass, mk3.body_pitch_inertia, mk3.bogie_mass, mk3.bogie_pitch_inertia
    k1, k2 = mk3.primary.stiffness, mk3.secondary.stiffness
    lb, lw = mk3.bogie_half_spacing, mk3.wheelset_half_spacing
    # bounce: Mc zc'' + 2 k2 (zc - zB) = 0, MB zB'' + k2 (zB - zc) + 2 k1 zB = 0
    bounce = quadratic_roots(mc * mb, -(mc * (k2 + 2 * k1) + 2 * k2 * mb), 4 * k1 * k2)
    # pitch: Jc phi'' + 2 k2 lB (lB phi - y) = 0, 2 MB y'' + 2 k2 (y - lB phi) + 4 k1 y = 0
    pitch = quadratic_roots(2 * jc * mb, -(jc * (2 * k2 + 4 * k1) + 4 * mb * k2 * lb**2), 8 * k1 * k2 * lb**2)
    bogie_pitch = np.full(2, 2 * k1 * lw**2 / jb)
    expected = np.sort(hz(np.concatenate([bounce, pitch, bogie_pitch])))
    computed = tg.vehicle.natural_frequencies(mk3, wheelsets="fixed")
    # two routes through double precision arithmetic: agreement to round-off
    np.testing.assert_allclose(computed.values, expected, rtol=1e-9)
    assert computed.attrs["units"] == "Hz"
    assert computed["dominant_dof"].values[0] == "body_bounce"


@pytest.mark.parametrize("vehicle_type", (2, 3, 4, 5, "quarter"))
def test_fixed_wheelset_frequencies_closed_forms(make_vehicle, vehicle_type):
    veh = make_vehicle(vehicle_type)
    mc, jc, mb, jb = veh.body_mass, veh.body_pitch_inertia, veh.bogie_mass, veh.bogie_pitch_inertia
    lb, lw = veh.bogie_half_spacing, veh.wheelset_half_spacing
    if vehicle_type == 2:  # body on the two secondaries, bogies held by their wheelsets
        k2 = veh.secondary.stiffness
        lam = [2 * k2 / mc, 2 * k2 * lb**2 / jc]
    elif vehicle_type == 3:  # bogie centres pinned to the body, four primaries
        k1 = veh.primary.stiffness
        lam = [4 * k1 / (mc + 2 * mb), 4 * k1 * lb**2 / (jc + 2 * mb * lb**2), 2 * k1 * lw**2 / jb, 2 * k1 * lw**2 / jb]
    elif vehicle_type == 4:
        k1 = veh.primary.stiffness
        lam = [2 * k1 / mc, 2 * k1 * lw**2 / jc]
    elif vehicle_type == 5:
        lam = [veh.primary.stiffness / mc]
    else:  # quarter car, seed 003 eq. (1) with the wheelset held
        k1, k2 = veh.primary.stiffness, veh.secondary.stiffness
        lam = quadratic_roots(mc * mb, -(mc * (k1 + k2) + mb * k2), k1 * k2)
    computed = tg.vehicle.natural_frequencies(veh)
    np.testing.assert_allclose(computed.values, np.sort(hz(lam)), rtol=1e-9)


def test_free_vehicle_has_its_rigid_body_modes(make_vehicle):
    # type V free: one rigid mode and the two-mass mode sqrt(k (mc + mw) / (mc mw))
    veh = make_vehicle(5)
    k, mc, mw = veh.primary.stiffness, veh.body_mass, veh.wheelset_mass
    nf = tg.vehicle.natural_frequencies(veh, wheelsets="free").values
    np.testing.assert_allclose(nf, [0.0, hz(k * (mc + mw) / (mc * mw))], rtol=1e-9, atol=1e-9)
    # type I free: 10 degrees of freedom, 6 springs, so 4 mechanisms at 0 Hz (whole-vehicle bounce and
    # pitch, and each bogie pitching with its wheelsets following)
    nf1 = tg.vehicle.natural_frequencies(make_vehicle(1), wheelsets="free").values
    assert np.count_nonzero(nf1 == 0.0) == 4 and np.all(nf1[4:] > 0.1)


def test_massless_pitch_is_condensed(make_vehicle):
    # J_C = 0 (a source that gives no pitch inertia): one mode fewer, the rest the limit J_C -> 0
    veh0 = make_vehicle(1, body_pitch_inertia=0.0)
    tiny = make_vehicle(1, body_pitch_inertia=1e-3)
    f0 = tg.vehicle.natural_frequencies(veh0).values
    ft = tg.vehicle.natural_frequencies(tiny).values
    assert f0.size == 5 and ft.size == 6
    # the tiny inertia's extra mode is far above; the others converge as J_C -> 0 (O(J_C) shift)
    np.testing.assert_allclose(f0, ft[:5], rtol=1e-6)
    assert np.all(np.isfinite(tg.vehicle.receptance(veh0, [1.0, 10.0]).values))


def test_matrices_are_labelled(mk3):
    m = tg.vehicle.mass_matrix(mk3)
    assert m.dims == ("dof", "dof_load") and m.shape == (10, 10)
    np.testing.assert_array_equal(np.diag(m.values)[:2], [mk3.body_mass, mk3.body_pitch_inertia])
    k = tg.vehicle.dynamic_stiffness(mk3, [1.0, 5.0])
    assert k.dims == ("frequency", "dof", "dof_load")
    np.testing.assert_allclose(k.values, np.swapaxes(k.values, 1, 2))
    assert "tgvkit_version" in k.attrs and "vehicle" in k.attrs


def test_receptance_rejects_zero_frequency(mk3):
    with pytest.raises(ValueError, match="0 Hz"):
        tg.vehicle.receptance(mk3, [0.0, 1.0])
    with pytest.raises(ValueError, match="finite"):
        tg.vehicle.receptance(mk3, [np.nan])
    with pytest.raises(ValueError, match="wheelsets"):
        tg.vehicle.natural_frequencies(mk3, wheelsets="rigid")


# ------------------------------------------------------------------ assembly and shared (Jacobs) bogies

W = 2 * np.pi * FREQS


def translation(vehicle):
    """The rigid vertical translation: every vertical degree of freedom 1, every pitch 0."""
    return np.array([0.0 if "pitch" in n else 1.0 for n in vehicle.degrees_of_freedom])


@pytest.mark.parametrize("vehicle_type", ALL_TYPES)
def test_assemble_is_what_the_public_matrices_use(make_vehicle, vehicle_type):
    veh = make_vehicle(vehicle_type)
    mass, springs, rows = tg.vehicle.assemble(veh)
    n = len(veh.degrees_of_freedom)
    assert mass.shape == (n, n) and rows.shape == (veh.number_of_wheelsets, n)
    np.testing.assert_array_equal(mass, tg.vehicle.mass_matrix(veh).values)
    np.testing.assert_array_equal(
        tg.vehicle.suspension_stiffness(springs, n, W), tg.vehicle.dynamic_stiffness(veh, FREQS).values
    )
    # a rigid translation carries the whole vehicle, and moves every wheelset by 1
    u = translation(veh)
    assert u @ mass @ u == pytest.approx(veh.total_mass, rel=1e-14)
    np.testing.assert_allclose(rows @ u, 1.0, rtol=0, atol=1e-15)
    # nothing shared is the default
    m2, s2, r2 = tg.vehicle.assemble(veh, shared=(False, False))
    np.testing.assert_array_equal(m2, mass)
    np.testing.assert_array_equal(r2, rows)
    assert [s for s, _ in s2] == [s for s, _ in springs]


def test_assemble_halves_a_shared_front_bogie(make_vehicle):
    """Type I with its front bogie shared: the front bogie's mass and pitch inertia, its two wheelsets'
    masses and their primary suspensions at half, everything else as in the vehicle alone (exactly: the
    factor 1/2 is exact in binary)."""
    veh = make_vehicle(1, primary=tg.Suspension(1.0e6, damping=1.0e4, series_stiffness=4.0e6, loss_factor=0.03))
    whole, whole_springs, whole_rows = tg.vehicle.assemble(veh)
    half, half_springs, half_rows = tg.vehicle.assemble(veh, shared=(True, False))
    dofs = list(veh.degrees_of_freedom)
    expected = np.diag(whole).copy()
    for name in ("bogie1_bounce", "bogie1_pitch", "wheelset1", "wheelset2"):
        expected[dofs.index(name)] *= 0.5
    np.testing.assert_array_equal(np.diag(half), expected)
    np.testing.assert_array_equal(half - np.diag(np.diag(half)), np.zeros_like(half))  # lumped, as alone
    entry = {name: half[dofs.index(name), dofs.index(name)] for name in dofs}
    assert entry["bogie1_bounce"] == 0.5 * veh.bogie_mass and entry["bogie2_bounce"] == veh.bogie_mass
    assert entry["bogie1_pitch"] == 0.5 * veh.bogie_pitch_inertia and entry["bogie2_pitch"] == veh.bogie_pitch_inertia
    assert entry["wheelset2"] == 0.5 * veh.wheelset_mass and entry["wheelset3"] == veh.wheelset_mass
    assert entry["body_bounce"] == veh.body_mass and entry["body_pitch"] == veh.body_pitch_inertia
    np.testing.assert_array_equal(half_rows, whole_rows)
    # the elongation rows are the same; the front bogie's primaries carry half the dynamic stiffness
    assert len(half_springs) == len(whole_springs) == 6
    front_wheels = {dofs.index("wheelset1"), dofs.index("wheelset2")}
    for (s_half, a_half), (s_whole, a_whole) in zip(half_springs, whole_springs):
        np.testing.assert_array_equal(a_half, a_whole)
        on_front = any(a_whole[i] != 0 for i in front_wheels)
        factor = 0.5 if on_front else 1.0
        np.testing.assert_allclose(s_half.dynamic_stiffness(W), factor * s_whole.dynamic_stiffness(W), rtol=1e-15)
        assert (s_half is s_whole) == (not on_front)
    n = len(dofs)
    k_half = tg.vehicle.suspension_stiffness(half_springs, n, W)
    k_front = tg.vehicle.suspension_stiffness(
        [sa for sa in whole_springs if any(sa[1][i] != 0 for i in front_wheels)], n, W
    )
    np.testing.assert_allclose(
        k_half + 0.5 * k_front,
        tg.vehicle.dynamic_stiffness(veh, FREQS).values,
        rtol=1e-14,
        atol=1e-14 * np.abs(k_front).max(),
    )
    # the translation carries the vehicle less half of the front running gear
    u = translation(veh)
    shed = 0.5 * (veh.bogie_mass + 2 * veh.wheelset_mass)
    assert u @ half @ u == pytest.approx(veh.total_mass - shed, rel=1e-14)


@pytest.mark.parametrize("vehicle_type", [1, 2, 3])
def test_shared_bogies_keep_the_train_mass_and_its_static_load(make_vehicle, vehicle_type):
    """An articulated train assembled vehicle by vehicle: the rigid translation carries every body once and
    every bogie and wheelset once, the same mass (times g) as the static loads of the train's wheelsets,
    since both come from the one rule (Vehicle.bogie_fractions)."""
    a = make_vehicle(vehicle_type)
    b = make_vehicle(vehicle_type, body_mass=20000.0, bogie_mass=2000.0, wheelset_mass=1200.0)
    train = tg.Train((a, b, b, a), articulated=(True, True, False), spacing=(None, None, 30.0))
    assert train.shared_bogies == ((False, True), (True, True), (True, False), (False, False))
    carried = 0.0
    for veh, shared in zip(train.vehicles, train.shared_bogies):
        mass, _, _ = tg.vehicle.assemble(veh, shared=shared)
        u = translation(veh)
        carried += u @ mass @ u
        # one vehicle's static loads and its assembled mass follow the same fractions
        assert veh.shared_wheelset_loads(shared).sum() == pytest.approx(tg.params.GRAVITY * u @ mass @ u, rel=1e-13)
    # 4 bodies on 6 bogies with their wheelsets: a's own front, the a-b Jacobs bogie (the mean of the two),
    # the b-b Jacobs bogie, b's own rear, and a's own two behind the conventional junction
    bogie = {v: v.bogie_mass + 2 * v.wheelset_mass for v in (a, b)}
    expected = (
        2 * a.body_mass + 2 * b.body_mass + bogie[a] + 0.5 * (bogie[a] + bogie[b]) + bogie[b] + bogie[b] + 2 * bogie[a]
    )
    assert carried == pytest.approx(expected, rel=1e-14)
    assert train.wheelset_loads.sum() == pytest.approx(tg.params.GRAVITY * carried, rel=1e-13)
    # and the same as the train's own assembled system
    from tgvkit import interaction

    m_train, _, _, basis, _ = interaction._system(train)
    u = np.concatenate([translation(v) for v in train.vehicles])
    assert u @ m_train @ u == pytest.approx(carried, rel=1e-14)


def test_shared_wheelset_loads_and_fractions(make_vehicle):
    veh = make_vehicle(1)
    assert veh.bogie_fractions() == (1.0, 1.0)
    assert veh.bogie_fractions((True, False)) == (tg.params.SHARED_BOGIE_FRACTION, 1.0) == (0.5, 1.0)
    np.testing.assert_array_equal(veh.shared_wheelset_loads(), veh.wheelset_loads)
    loads = veh.shared_wheelset_loads((False, True))
    np.testing.assert_array_equal(loads[:2], veh.wheelset_loads[:2])
    np.testing.assert_allclose(loads[2:], veh.wheelset_loads[2:] - 0.5 * veh.running_gear_load, rtol=1e-15)
    with pytest.raises(ValueError, match=r"vehicle type 4 .* has no two bogies to share"):
        make_vehicle(4).bogie_fractions((True, False))
    with pytest.raises(ValueError, match="vehicle type 4"):
        tg.vehicle.assemble(make_vehicle(4), shared=(False, True))
    with pytest.raises(ValueError, match=r"shared must be a pair of booleans .*got \(True,\)"):
        tg.vehicle.assemble(veh, shared=(True,))
    with pytest.raises(ValueError, match="shared must be a pair of booleans"):
        veh.bogie_fractions(("front", "rear"))
    # the unshared types accept the default
    assert make_vehicle(5).bogie_fractions() == (1.0, 1.0)


def test_suspension_scaled():
    w = 2 * np.pi * np.array([-7.0, 0.3, 12.0, 80.0])
    for susp in (
        tg.Suspension(1e6, damping=2e4, loss_factor=0.1),
        tg.Suspension(0.359e6, damping=8400.0, series_stiffness=14e6, loss_factor=0.02),
        tg.Suspension(0.0, damping=5e3),
    ):
        half = susp.scaled(0.5)
        # eqs. (1)-(2) are homogeneous of degree 1 in (k_s, c, k'): the factor comes out exactly
        np.testing.assert_allclose(half.dynamic_stiffness(w), 0.5 * susp.dynamic_stiffness(w), rtol=1e-15)
        assert half.loss_factor == susp.loss_factor
        assert susp.scaled(1.0) is susp
    with pytest.raises(ValueError, match=r"Suspension\.scaled\.factor must be > 0; got 0\.0"):
        tg.Suspension(1e6).scaled(0.0)


def test_suspension_stiffness_input():
    susp = tg.Suspension(1e6, damping=2e4)
    k = tg.vehicle.suspension_stiffness([(susp, [1.0, -1.0])], 2, 2 * np.pi * 3.0)
    assert k.shape == (1, 2, 2) and k.dtype == complex
    np.testing.assert_allclose(k[0], susp.dynamic_stiffness(2 * np.pi * 3.0) * np.array([[1, -1], [-1, 1]]))
    with pytest.raises(ValueError, match="angular_frequency must be a scalar or a 1-D sequence"):
        tg.vehicle.suspension_stiffness([(susp, [1.0, -1.0])], 2, np.ones((2, 2)))


def test_no_module_imports_private_names_of_vehicle_or_params():
    """The assembly is public (assemble, suspension_stiffness, bogie_rows); nothing in the package reaches
    for an underscore name of tgvkit.vehicle or tgvkit.params."""
    import ast
    import pathlib

    root = pathlib.Path(tg.__file__).parent
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.ImportFrom)
                and node.level
                and (node.module or "").split(".")[0] in ("vehicle", "params")
            ):
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert not private, f"{path.relative_to(root)} imports {private} from .{node.module}"
