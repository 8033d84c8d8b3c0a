"""Parameter classes: validation messages, derived quantities and the train's axle layout."""

import math

import numpy as np
import pytest
from conftest import ALL_TYPES

import tgvkit as tg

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


def test_waves_module_has_the_exact_root():
    # the exact root lives in tgvkit.waves (no dependency on tgvkit.ground); a layer's speed is that root
    assert tg.waves.rayleigh_speed(1.0, 0.25) == pytest.approx(math.sqrt(2 - 2 / math.sqrt(3)), rel=1e-12)
    assert tg.ground.rayleigh_speed is tg.waves.rayleigh_speed  # the public name in ground is the same function
    layer = tg.Layer(1.0, 1e8, 0.25, 1800.0)
    assert layer.rayleigh_speed == tg.waves.rayleigh_speed(layer.shear_wave_speed, 0.25)
    with pytest.raises(ValueError, match=r"rayleigh_speed\.poisson_ratio must lie in \(-1, 0\.5\)"):
        tg.waves.rayleigh_speed(100.0, 0.5)


def crust_ground(base="half-space"):
    """A stiff, lightly damped crust over a soft layer: the extremes are not all in the first layer."""
    layers = (tg.Layer(1.5, 4e8, 0.3, 2100.0, 0.02), tg.Layer(3.0, 3e7, 0.45, 1600.0, 0.08))
    half = tg.Layer(math.inf, 2e8, 0.35, 1900.0, 0.05)
    return tg.Ground(layers, half if base == "half-space" else "rigid")


@pytest.mark.parametrize("base", ["half-space", "rigid"])
def test_ground_wave_speeds_are_the_layers_own(base):
    ground = crust_ground(base)
    layers = ground.all_layers
    assert len(layers) == (3 if base == "half-space" else 2)
    # the same numbers as layer by layer, exactly (the same expressions, evaluated once)
    assert ground.rayleigh_speeds == tuple(layer.rayleigh_speed for layer in layers)
    assert ground.rayleigh_speeds == tuple(
        tg.waves.rayleigh_speed(la.shear_wave_speed, la.poisson_ratio) for la in layers
    )
    assert ground.min_rayleigh_speed == min(layer.rayleigh_speed for layer in layers)
    assert ground.min_shear_wave_speed == min(layer.shear_wave_speed for layer in layers)
    assert ground.max_shear_wave_speed == max(layer.shear_wave_speed for layer in layers)
    assert ground.max_compression_wave_speed == max(layer.compression_wave_speed for layer in layers)
    assert ground.min_loss_factor == min(layer.loss_factor for layer in layers) == 0.02
    # the soft second layer holds the minima, the crust the maxima
    assert ground.min_rayleigh_speed == layers[1].rayleigh_speed
    assert ground.max_shear_wave_speed == layers[0].shear_wave_speed
    # computed once: the second read returns the stored object
    assert ground.rayleigh_speeds is ground.rayleigh_speeds


def test_ground_pickles_compares_and_hashes_the_same_after_reading_its_speeds():
    import copy
    import dataclasses
    import pickle

    fresh, read = crust_ground(), crust_ground()
    before = pickle.dumps(read)
    table = read.wave_speeds()
    for name in (
        "rayleigh_speeds",
        "min_rayleigh_speed",
        "min_shear_wave_speed",
        "max_shear_wave_speed",
        "max_compression_wave_speed",
        "min_loss_factor",
    ):
        getattr(read, name)
    assert "rayleigh_speed" in read.base.__dict__  # the cache is really filled ...
    assert read == fresh and hash(read) == hash(fresh)
    # ... but is no field, and stays out of the pickle
    assert [f.name for f in dataclasses.fields(read)] == ["layers", "base", "damping", "reference_frequency"]
    assert pickle.dumps(read) == before == pickle.dumps(fresh)
    again = pickle.loads(pickle.dumps(read))
    assert again == read and hash(again) == hash(read) and "rayleigh_speeds" not in again.__dict__
    assert again.rayleigh_speeds == read.rayleigh_speeds
    assert copy.deepcopy(read) == read and repr(read) == repr(fresh)
    # the provenance written into results (to_plain walks the fields) does not change either
    from tgvkit._labels import to_plain

    assert to_plain(read) == to_plain(fresh)
    # a variant is validated and computed afresh
    soft = tg.params.replace(read, layers=read.layers[1:])
    assert soft.min_rayleigh_speed == read.min_rayleigh_speed and soft.max_shear_wave_speed < read.max_shear_wave_speed
    # wave_speeds() is unchanged: one row per layer, the layer's own speeds, the same before and after
    assert list(table.columns) == ["thickness", "compression_wave_speed", "shear_wave_speed", "rayleigh_speed"]
    assert list(table.index) == ["1", "2", "half-space"]
    np.testing.assert_array_equal(table["rayleigh_speed"].values, read.rayleigh_speeds)
    np.testing.assert_array_equal(table["shear_wave_speed"].values, [la.shear_wave_speed for la in read.all_layers])
    assert table.equals(fresh.wave_speeds()) and table.equals(read.wave_speeds())


# A Ground pickled (protocol 4) by tgvkit before params.py became a package (commit f024195): the stream names
# tgvkit.params.Ground and tgvkit.params.Layer, which the package still provides.
_OLD_GROUND_PICKLE = (
    "gASVMwEAAAAAAACMDXRndmtpdC5wYXJhbXOUjAZHcm91bmSUk5QpgZR9lCiMBmxheWVyc5RoAIwFTGF5ZXKUk5QpgZR9lCiMCXRoaWNr"
    "bmVzc5RHQAAAAAAAAACMDnlvdW5nc19tb2R1bHVzlEdBfJw4AAAAAIwNcG9pc3Nvbl9yYXRpb5RHP94UeuFHrhSMB2RlbnNpdHmUR0CY"
    "OAAAAAAAjAtsb3NzX2ZhY3RvcpRHP7mZmZmZmZp1YoWUjARiYXNllGgHKYGUfZQoaApHf/AAAAAAAABoC0dBtXUqAAAAAGgMRz/fXCj1"
    "wo9caA1HQJ9AAAAAAABoDkc/uZmZmZmZmnVijAdkYW1waW5nlIwKaHlzdGVyZXRpY5SME3JlZmVyZW5jZV9mcmVxdWVuY3mURz/wAAAA"
    "AAAAdWIu"
)


def test_a_ground_pickled_before_the_package_split_still_loads():
    import base64
    import pickle

    old = pickle.loads(base64.b64decode(_OLD_GROUND_PICKLE))
    assert old == tg.Ground((tg.Layer(2.0, 30e6, 0.47, 1550.0, 0.1),), tg.Layer(math.inf, 360e6, 0.49, 2000.0, 0.1))
    assert type(old) is tg.params.Ground is tg.Ground
    assert old.min_rayleigh_speed == old.layers[0].rayleigh_speed


def test_params_do_not_import_the_physics_modules():
    """The parameter classes and tgvkit.waves sit below the physics modules: none of them imports
    tgvkit.ground (the old lazy import in Layer.rayleigh_speed was an import cycle) or any other tier-2 module."""
    import ast
    import pathlib

    root = pathlib.Path(tg.__file__).parent
    physics = {"ground", "track", "vehicle", "contact", "interaction", "spectra", "irregularity", "database"}
    files = sorted((root / "params").glob("*.py")) + [root / "waves.py"]
    assert len(files) == 6
    for path in files:
        package_level = 2 if path.parent.name == "params" else 1  # "from .. import x" reaches tgvkit here
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == package_level:
                targets = [node.module.split(".")[0]] if node.module else [a.name for a in node.names]
                assert not physics & set(targets), f"{path.name} imports {targets} from tgvkit"
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                assert not node.module.startswith("tgvkit"), f"{path.name} imports {node.module}"
            if isinstance(node, ast.Import):
                assert not any(a.name.startswith("tgvkit") for a in node.names), path.name


def test_params_names_are_reexported():
    # the split into tgvkit/params/ keeps every name where users import it from
    for name in tg.params.__all__:
        assert hasattr(tg.params, name), name
    assert {
        "Layer",
        "Ground",
        "BallastedTrack",
        "LateralTrack",
        "TorsionalTrack",
        "SlabTrack",
        "EmbankmentTrack",
        "Suspension",
        "Vehicle",
        "Train",
        "GRAVITY",
        "VEHICLE_DOFS",
        "VEHICLE_TYPE_NAMES",
        "replace",
    } <= set(tg.params.__all__)
    assert tg.Layer is tg.params.Layer is tg.params.ground.Layer
    assert tg.Train is tg.params.Train is tg.params.train.Train
    assert tg.Vehicle is tg.params.vehicle.Vehicle and tg.BallastedTrack is tg.params.track.BallastedTrack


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
    emb = tg.EmbankmentTrack(
        120,
        1.26e7,
        0.01,
        3.5e8,
        0.15,
        490,
        1200,
        3.15e8,
        1.0,
        4.0,
        embankment_top_half_width=2.0,
        embankment_height=2.0,
        embankment_youngs_modulus=1e8,
        embankment_density=1900.0,
        embankment_loss_factor=0.1,
    )
    assert emb.embankment_height == 2.0
    with pytest.raises(ValueError, match="embankment_top_half_width must not exceed"):
        tg.EmbankmentTrack(
            120,
            1.26e7,
            0.01,
            3.5e8,
            0.15,
            490,
            1200,
            3.15e8,
            1.0,
            1.0,
            embankment_top_half_width=2.0,
            embankment_height=2.0,
            embankment_youngs_modulus=1e8,
            embankment_density=1900.0,
        )
    with pytest.raises(ValueError, match=r"EmbankmentTrack\.embankment_height must be > 0"):
        tg.EmbankmentTrack(120, 1.26e7, 0.01, 3.5e8, 0.15, 490, 1200, 3.15e8, 1.0, 3.0, embankment_top_half_width=2.0)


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
