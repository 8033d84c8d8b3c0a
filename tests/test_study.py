"""The study layer's Scenario: plumbing (one table, reuse, serialisation), not numbers beyond agreement with the
plain physics calls."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import tgvkit as tg

IRREGULARITY = {"model": "fra", "roughness": "low"}


@pytest.fixture(scope="module")
def scenario():
    return tg.Scenario("Mk3 coach", "seed000", "seed000", speeds=[25.0], frequencies=[5.0, 20.0, 40.0],
                       excitation_frequencies=[10.0, 50.0], offsets=[5.0, 10.0], irregularity=IRREGULARITY)


def test_one_table_serves_every_call(scenario):
    assert scenario.table_builds == 0  # lazy
    forces = scenario.wheel_rail_forces()
    spec = scenario.displacement_spectra()
    ps = scenario.power_spectra()
    scenario.power_spectra(offsets=[2.0, 7.5])
    scenario.power_spectra(irregularity={"model": "fra", "roughness": "high"})
    scenario.moving_load(x=[0.0, 3.0])
    assert scenario.table_builds == 1
    # the same numbers as the plain calls: the forces of two frequencies are evaluated directly there (the
    # table's interpolation error, about 1e-5, is the difference), the spectra from a table of their own on
    # the same lattice (1e-6)
    plain = tg.interaction.wheel_rail_forces(scenario.train, scenario.track, scenario.ground, 25.0, [10.0, 50.0])
    np.testing.assert_allclose(forces.values, plain.values, rtol=1e-4)
    plain = tg.spectra.displacement_spectra(scenario.train, scenario.track, scenario.ground, 25.0,
                                            [0.0, 10.0, 50.0], [5.0, 20.0, 40.0], [5.0, 10.0])
    np.testing.assert_allclose(spec["w"].values, plain["w"].values, rtol=1e-6, atol=1e-6 * abs(plain["w"]).max())
    assert ps["w_velocity_psd"].dims == ("frequency", "offset")


def test_a_new_speed_extends_the_table_once():
    s = tg.Scenario("Mk3 coach", "seed000", "seed000", speeds=[25.0], frequencies=[10.0],
                    excitation_frequencies=[10.0], offsets=[10.0])
    s.moving_load(x=[0.0])
    builds = s.table_builds
    s.moving_load(150.0, x=[0.0])  # faster than the ground's waves: phase velocities the table lacked
    s.moving_load(150.0, x=[0.0])
    assert s.table_builds <= builds + 1
    direct = tg.track.moving_load(s.track, s.ground, 150.0, x=[0.0], method="direct")
    np.testing.assert_allclose(s.moving_load(150.0, x=[0.0])["rail"].values, direct["rail"].values, rtol=1e-3)


def test_round_trips(scenario, tmp_path):
    d = scenario.to_dict()
    assert d["train"] == "Mk3 coach" and d["track"] == "seed000"
    again = tg.Scenario.from_dict(d)
    assert again.to_dict() == d
    assert tg.Scenario.from_yaml(scenario.to_yaml()).to_dict() == d
    path = tmp_path / "study.yaml"
    path.write_text(scenario.to_yaml())
    assert tg.Scenario.from_yaml(path).to_dict() == d
    assert pickle.loads(pickle.dumps(scenario)).to_dict() == d
    # objects (not names) round-trip through their fields
    obj = tg.Scenario(scenario.train, scenario.track, scenario.ground, speeds=[30.0])
    back = tg.Scenario.from_dict(obj.to_dict())
    assert back.track == scenario.track and back.ground == scenario.ground
    assert back.train.wheelset_positions.tolist() == scenario.train.wheelset_positions.tolist()


def test_bad_input():
    with pytest.raises(ValueError, match="speeds must be > 0"):
        tg.Scenario("Mk3 coach", "seed000", "seed000", speeds=[0.0])
    with pytest.raises(ValueError, match="unknown keys"):
        tg.Scenario.from_dict({"train": "Mk3 coach", "track": "seed000", "ground": "seed000", "speeds": [1.0],
                               "speed": 3})
    with pytest.raises(ValueError, match="seed000"):
        tg.Scenario("Mk3 coach", "ballast", "seed000", speeds=[10.0])
    with pytest.raises(ValueError, match="needs an irregularity"):
        tg.Scenario("Mk3 coach", "seed000", "seed000", speeds=[10.0]).power_spectra()
    with pytest.raises(ValueError, match="unknown parameter class"):
        tg.study.from_plain({"class": "Tram"})


def test_rigid_foundation_needs_no_table():
    s = tg.Scenario("Mk3 coach", "seed000", None, speeds=[25.0], frequencies=[10.0], excitation_frequencies=[10.0])
    assert s.table() is None
    s.wheel_rail_forces()
    assert s.table_builds == 0
