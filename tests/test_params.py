"""Parameter classes: validation messages, derived quantities and the train's axle layout."""

import math

import numpy as np
import pytest

import tgvkit as tg
from conftest import ALL_TYPES


# ------------------------------------------------------------------ ground

def test_layer_wave_speeds_round_trip():
    layer = tg.Layer(2.0, 30e6, 0.47, 1550.0, 0.1)
    again = tg.Layer.from_wave_speeds(2.0, layer.shear_wave_speed, layer.compression_wave_speed, 1550.0, 0.1)
    assert again.youngs_modulus == pytest.approx(30e6, rel=1e-12)
    assert again.poisson_ratio == pytest.approx(0.47, rel=1e-12)
    # seed 000 Table 7 quotes cP = 340 m/s and cS = 81.1 m/s for this layer (rounded to 3 digits)
    assert layer.compression_wave_speed == pytest.approx(340.0, rel=5e-3)
    assert layer.shear_wave_speed == pytest.approx(81.1, rel=5e-3)


def test_seed000_ground_rayleigh_speeds():
    ground = tg.examples.seed000_ground()
    speeds = ground.wave_speeds()
    # Table 7 rounds to 77 and 233 m/s; the exact root for the half-space is 234.5 m/s (seeds/README.md)
    assert speeds.loc["1", "rayleigh_speed"] == pytest.approx(77.0, abs=0.5)
    assert speeds.loc["half-space", "rayleigh_speed"] == pytest.approx(234.5, abs=0.05)


def test_rayleigh_speed_known_root():
    # nu = 0.25: cR/cS = sqrt(2 - 2/sqrt(3)) = 0.919402 (the classical closed form for that case)
    assert tg.ground.rayleigh_speed(1.0, 0.25) == pytest.approx(math.sqrt(2 - 2 / math.sqrt(3)), rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(poisson_ratio=0.5), r"Layer\.poisson_ratio must lie in \(-1, 0\.5\); got 0\.5"),
        (dict(poisson_ratio=-1.2), "poisson_ratio"),
        (dict(youngs_modulus=0.0), r"Layer\.youngs_modulus must be > 0; got 0\.0"),
        (dict(density=float("nan")), r"Layer\.density must be a finite number; got nan"),
        (dict(loss_factor=-0.1), r"Layer\.loss_factor must be >= 0"),
        (dict(thickness=0.0), r"Layer\.thickness must be > 0"),
    ],
)
def test_layer_validation(kwargs, match):
    args = dict(thickness=1.0, youngs_modulus=1e8, poisson_ratio=0.3, density=1800.0, loss_factor=0.05)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        tg.Layer(**args)


def test_layer_type_errors():
    with pytest.raises(TypeError, match=r"Layer\.density must be a real number"):
        tg.Layer(1.0, 1e8, 0.3, "1800", 0.05)


def test_ground_validation():
    layer = tg.Layer(1.0, 1e8, 0.3, 1800.0)
    half = tg.Layer(math.inf, 2e8, 0.3, 1900.0)
    assert tg.Ground((layer,), half).all_layers == (layer, half)
    assert tg.Ground((layer,), "rigid").rigid_base
    with pytest.raises(ValueError, match="half-space goes in `base`"):
        tg.Ground((half,), half)
    with pytest.raises(ValueError, match=r"Ground\.base\.thickness must be math\.inf"):
        tg.Ground((layer,), layer)
    with pytest.raises(ValueError, match="must not be empty"):
        tg.Ground((), "rigid")
    with pytest.raises(ValueError, match="'rigid'"):
        tg.Ground((layer,), "elastic")
    with pytest.raises(ValueError, match="sqrt\\(4/3\\)"):
        tg.Layer.from_wave_speeds(1.0, 100.0, 110.0, 1800.0)


# ------------------------------------------------------------------ track

def test_tracks_validate():
    track = tg.examples.seed000_track()
    assert track.half_width == 1.35
    with pytest.raises(ValueError, match=r"BallastedTrack\.pad_stiffness must be > 0; got -1\.0"):
        tg.BallastedTrack(120, 1.26e7, 0.01, -1.0, 0.15, 490, 1200, 3.15e8, 1.0, 1.35)
    slab = tg.SlabTrack(120, 1.26e7, 0.01, 3.5e8, 0.15, 2000, 5e8, 0.02, 1.5)
    assert slab.slab_bending_stiffness == 5e8
    emb = tg.EmbankmentTrack(120, 1.26e7, 0.01, 3.5e8, 0.15, 490, 1200, 3.15e8, 1.0, 4.0,
                             embankment_top_half_width=2.0, embankment_height=2.0,
                             embankment_youngs_modulus=1e8, embankment_density=1900.0, embankment_loss_factor=0.1)
    assert emb.embankment_height == 2.0
    with pytest.raises(ValueError, match="embankment_top_half_width must not exceed"):
        tg.EmbankmentTrack(120, 1.26e7, 0.01, 3.5e8, 0.15, 490, 1200, 3.15e8, 1.0, 1.0,
                           embankment_top_half_width=2.0, embankment_height=2.0,
                           embankment_youngs_modulus=1e8, embankment_density=1900.0)
    with pytest.raises(ValueError, match=r"EmbankmentTrack\.embankment_height must be > 0"):
        tg.EmbankmentTrack(120, 1.26e7, 0.01, 3.5e8, 0.15, 490, 1200, 3.15e8, 1.0, 3.0,
                           embankment_top_half_width=2.0)


# ------------------------------------------------------------------ suspensions and vehicles

def test_suspension_eq1_and_eq2_limits():
    w = 2 * np.pi * np.array([-10.0, 1.0, 10.0])
    parallel = tg.Suspension(1e6, damping=2e4, loss_factor=0.1)
    np.testing.assert_allclose(parallel.dynamic_stiffness(w), 1e6 * (1 + 0.1j * np.sign(w)) + 2e4j * w)
    # eq. (2): no damper leaves the spring; an infinitely stiff damper adds the series spring
    soft = tg.Suspension(1e6, damping=1e-9, series_stiffness=5e6).dynamic_stiffness(w)
    stiff = tg.Suspension(1e6, damping=1e12, series_stiffness=5e6).dynamic_stiffness(w)
    np.testing.assert_allclose(soft, 1e6, rtol=1e-9)
    np.testing.assert_allclose(stiff, 6e6, rtol=1e-4)
    with pytest.raises(ValueError, match="stiffness or a damping"):
        tg.Suspension(0.0)
    with pytest.raises(ValueError, match=r"Suspension\.series_stiffness must be > 0"):
        tg.Suspension(1e6, damping=1e3, series_stiffness=0.0)


@pytest.mark.parametrize("vehicle_type", ALL_TYPES)
def test_vehicle_types_have_their_dofs(make_vehicle, vehicle_type):
    veh = make_vehicle(vehicle_type)
    dofs = {1: 10, 2: 6, 3: 8, 4: 4, 5: 2, "quarter": 3}[vehicle_type]
    wheelsets = {1: 4, 2: 4, 3: 4, 4: 2, 5: 1, "quarter": 1}[vehicle_type]
    assert len(veh.degrees_of_freedom) == dofs  # seed 000 Table 1
    assert veh.number_of_wheelsets == wheelsets == veh.wheelset_positions.size
    assert veh.wheelset_loads.sum() == pytest.approx(tg.params.GRAVITY * veh.total_mass)


@pytest.mark.parametrize(
    "vehicle_type, overrides, match",
    [
        (1, dict(bogie_mass=0.0), r"Vehicle\.bogie_mass must be > 0 for vehicle type 1"),
        (1, dict(secondary=None), r"Vehicle\.secondary must be a Suspension for vehicle type 1"),
        (2, dict(primary=tg.Suspension(1e6)), r"Vehicle\.primary is not part of vehicle type 2"),
        (5, dict(bogie_mass=100.0), r"Vehicle\.bogie_mass is not part of vehicle type 5"),
        (1, dict(wheelset_half_spacing=10.0), "wheelset_half_spacing must be smaller than bogie_half_spacing"),
        (1, dict(body_mass=-3.0), r"Vehicle\.body_mass must be >= 0; got -3\.0"),
        (1, dict(wheel_radius=float("inf")), r"Vehicle\.wheel_radius must be a finite number"),
    ],
)
def test_vehicle_validation(make_vehicle, vehicle_type, overrides, match):

    with pytest.raises(ValueError, match=match):
        make_vehicle(vehicle_type, **overrides)


def test_unknown_vehicle_type():
    with pytest.raises(ValueError, match="vehicle_type must be one of 1, 2, 3, 4, 5 or 'quarter'; got 7"):
        tg.Vehicle(7, body_mass=1.0, wheelset_mass=1.0)
    with pytest.raises(ValueError, match="vehicle_type must be one of"):
        tg.Vehicle(True, body_mass=1.0, wheelset_mass=1.0)


# ------------------------------------------------------------------ trains

def test_single_vehicle_train_matches_seed000_table8(mk3):
    train = tg.Train((mk3,))
    # Table 8: wheelset positions 9.3, 6.7, -6.7, -9.3 m
    np.testing.assert_allclose(train.wheelset_positions, [9.3, 6.7, -6.7, -9.3])
    np.testing.assert_allclose(train.wheelset_loads, mk3.axle_load)


def test_conventional_consist(make_vehicle):
    a = make_vehicle(1)
    train = tg.Train((a, a, a), spacing=25.0)
    assert train.number_of_wheelsets == 12
    np.testing.assert_allclose(train.vehicle_positions, [0, -25, -50])
    assert train.wheelset_loads.sum() == pytest.approx(3 * tg.params.GRAVITY * a.total_mass)
    with pytest.raises(ValueError, match=r"Train\.spacing\[0\] is needed"):
        tg.Train((a, a))
    with pytest.raises(ValueError, match="on top of each other"):
        tg.Train((a, a), spacing=15.0)


def test_jacobs_bogie_is_shared_and_mass_is_conserved(make_vehicle):
    a = make_vehicle(1)
    b = make_vehicle(1, body_mass=20000.0)
    train = tg.Train((a, b, b), articulated=True)
    # 3 articulated cars stand on 4 bogies: 8 wheelsets, not 12
    assert train.number_of_wheelsets == 8
    np.testing.assert_allclose(np.diff(train.wheelset_positions[::2]), -18.0)
    # total static load: every body once, and 4 bogies with their 8 wheelsets
    g = tg.params.GRAVITY
    total = g * (a.body_mass + 2 * b.body_mass + 4 * a.bogie_mass + 8 * a.wheelset_mass)
    assert train.wheelset_loads.sum() == pytest.approx(total, rel=1e-12)
    # the shared bogie carries half of each body
    shared = g * (a.body_mass / 4 + b.body_mass / 4 + a.bogie_mass / 2 + a.wheelset_mass)
    assert train.wheelset_loads[2] == pytest.approx(shared, rel=1e-12)
    assert train.wheelset_members[2] == ((0, 2), (1, 0))
    with pytest.raises(ValueError, match="must equal the sum of the bogie half spacings"):
        tg.Train((a, b), spacing=20.0, articulated=True)


def test_train_axle_load_override(make_vehicle):
    a = make_vehicle(1)
    with pytest.raises(ValueError, match="one value per wheelset"):
        tg.Train((a,), axle_loads=(1e5,))
    with pytest.raises(ValueError, match=r"Train\.axle_loads\[1\] must be > 0"):
        tg.Train((a,), axle_loads=(1e5, -1.0, 1e5, 1e5))
