"""The study layer's Scenario: plumbing (one table, reuse, serialisation), not numbers beyond agreement with the
plain physics calls."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

import tgvkit as tg

IRREGULARITY = {"model": "fra", "roughness": "low"}


@pytest.fixture(scope="module")
def scenario():
    return tg.Scenario(
        "Mk3 coach",
        "seed000",
        "seed000",
        speeds=[25.0],
        frequencies=[5.0, 20.0, 40.0],
        excitation_frequencies=[10.0, 50.0],
        offsets=[5.0, 10.0],
        irregularity=IRREGULARITY,
    )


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
    plain = tg.spectra.displacement_spectra(
        scenario.train, scenario.track, scenario.ground, 25.0, [0.0, 10.0, 50.0], [5.0, 20.0, 40.0], [5.0, 10.0]
    )
    np.testing.assert_allclose(spec["w"].values, plain["w"].values, rtol=1e-6, atol=1e-6 * abs(plain["w"]).max())
    assert ps["w_velocity_psd"].dims == ("frequency", "offset")


def test_a_new_speed_extends_the_table_once():
    s = tg.Scenario(
        "Mk3 coach",
        "seed000",
        "seed000",
        speeds=[25.0],
        frequencies=[10.0],
        excitation_frequencies=[10.0],
        offsets=[10.0],
    )
    s.moving_load(x=[0.0])
    builds = s.table_builds
    s.moving_load(150.0, x=[0.0])  # faster than the ground's waves: phase velocities the table lacked
    s.moving_load(150.0, x=[0.0])
    assert s.table_builds <= builds + 1
    direct = tg.track.moving_load(s.track, s.ground, 150.0, x=[0.0], method="direct")
    np.testing.assert_allclose(s.moving_load(150.0, x=[0.0])["rail"].values, direct["rail"].values, rtol=1e-3)


def test_the_deflections_coverage_at_the_trains_extent_is_the_forces_coverage(monkeypatch):
    # Scenario._deflection takes the table as it is where the speed is covered and the extent is the train's own:
    # the coverage it would ask is interaction.table_coverage's, which Scenario._needed covered already
    coach = tg.database.vehicle("Mk3 coach")
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    fe = np.array([10.0, 50.0])
    reach = max(float(np.abs(tg.interaction.separations(coach)).max()), 1.0)
    for speed in (25.0, 80.0):
        forces = tg.interaction.table_coverage(coach, track, ground, speed, fe)
        deflection = tg.track.table_coverage(track, ground, speed, load_frequency=fe, x_extent=reach)
        assert forces == deflection
    s = tg.Scenario(coach, track, ground, speeds=[25.0], excitation_frequencies=fe, frequencies=[10.0])
    asked = []
    original = tg.study._track_model.table_coverage
    monkeypatch.setattr(
        tg.study._track_model, "table_coverage", lambda *a, **k: asked.append(k) or original(*a, **k), raising=True
    )
    s.wheel_rail_forces()
    # _needed asks once at x_extent 40 (moving_load's), the deflection at its own extent not again
    assert [k.get("x_extent") for k in asked] == [40.0]
    plain = tg.interaction.wheel_rail_forces(coach, track, ground, 25.0, fe, table=s.table(0.0))
    np.testing.assert_allclose(s.wheel_rail_forces().values, plain.values, rtol=1e-10)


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
        tg.Scenario.from_dict(
            {"train": "Mk3 coach", "track": "seed000", "ground": "seed000", "speeds": [1.0], "speed": 3}
        )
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


# ---------------------------------------------------------------------------- a study's inputs from a user


def test_inputs_by_name():
    assert tg.study.train("mk3 COACH") == tg.database.train("Mk3 coach")
    assert tg.study.train("Thalys").number_of_wheelsets == 26
    assert tg.study.vehicle("Mk3 coach") == tg.database.vehicle("Mk3 coach")
    assert tg.study.track("seed000") == tg.examples.seed000_track()
    assert tg.study.track("Seed 003") == tg.timedomain.seed003_track()  # the time-domain tracks too
    assert tg.study.ground("seed000") == tg.examples.seed000_ground()
    assert tg.study.ground(None) is None  # a rigid foundation
    # objects pass as they are; a vehicle becomes a one-vehicle train
    track = tg.examples.traincritspeed_track()
    assert tg.study.track(track) is track
    coach = tg.database.vehicle("Mk3 coach")
    assert tg.study.train(coach).vehicles == (coach,)


@pytest.mark.parametrize(
    "kind, obj",
    [
        ("train", tg.database.train("Thalys")),
        ("vehicle", tg.timedomain.seed002_wagon(damper=True)),  # a suspension with a damper curve
        ("track", tg.examples.seed000_track()),
        ("track", tg.timedomain.seed004_track()),
        ("ground", tg.examples.seed004_ground()),
    ],
)
def test_inputs_as_dicts_and_yaml_round_trip(kind, obj, tmp_path):
    import json

    import yaml

    function = getattr(tg.study, kind)
    plain = tg.study.to_plain(obj)
    assert plain["class"] == type(obj).__name__
    data = json.loads(json.dumps(plain))  # plain data: what a notebook parameter or a JSON file carries
    assert function(data) == obj
    path = tmp_path / f"{kind}.yaml"
    path.write_text(yaml.safe_dump(data))
    assert function(path) == obj  # a path
    assert function(str(path)) == obj  # a path as a string
    assert function(yaml.safe_dump(data)) == obj  # YAML text
    assert function(yaml.safe_dump(data, default_flow_style=True).strip()) == obj  # one line, flow style


def test_a_yaml_file_may_hold_a_name_and_a_scenario_takes_every_form(tmp_path):
    path = tmp_path / "ground.yml"
    path.write_text("seed003\n")
    assert tg.study.ground(path) == tg.examples.seed003_ground()
    track = tmp_path / "track.yaml"
    track.write_text("'seed 000'  # a name, quoted or not\n")
    s = tg.Scenario(tg.study.to_plain(tg.database.vehicle("Mk3 coach")), str(track), path, speeds=[10.0])
    assert s.track == tg.examples.seed000_track() and s.ground == tg.examples.seed003_ground()
    # a name stays a name in to_dict; what a file or a dict held is written out as parameters
    d = s.to_dict()
    assert d["track"]["class"] == "BallastedTrack" and d["ground"]["class"] == "Ground"
    assert tg.Scenario.from_dict(d).to_dict() == d


def test_unknown_names_list_the_names():
    with pytest.raises(ValueError, match="'seed000'.*'traincritspeed'.*'seed003'.*'seed004'") as err:
        tg.study.track("ballast")
    assert "unknown example track 'ballast'" in str(err.value)
    with pytest.raises(ValueError, match="'seed000'.*'seed003'.*'seed004'.*'traincritspeed-half-space'"):
        tg.study.ground("clay")
    # a database name: a KeyError (as before) and a ValueError whose message reads as written (not quoted)
    with pytest.raises(tg.database.NotFoundError) as err:
        tg.study.train("Thalis")
    assert isinstance(err.value, KeyError) and isinstance(err.value, ValueError)
    message = str(err.value)
    assert message.startswith("no train or vehicle named 'Thalis' in the database; closest: 'Thalys'")
    assert "the names: " in message and "'Mk3 coach'" in message and "'Shimms wagon (laden)'" in message
    with pytest.raises(KeyError, match="no vehicle named 'x'.*the names: .*'Mk3 coach'"):
        tg.study.vehicle("x")
    with pytest.raises(ValueError, match="the names"):
        tg.Scenario("x", "seed000", "seed000", speeds=[10.0])


def test_wrong_inputs_say_what_is_accepted(tmp_path):
    with pytest.raises(TypeError, match="track must be a BallastedTrack, .* a name, a dict of parameters"):
        tg.study.track(3.5e8)
    with pytest.raises(TypeError, match="ground must be a Ground, an example.s name or None"):
        tg.study.ground(["seed000"])
    with pytest.raises(TypeError, match="train must be a Train, a Vehicle"):
        tg.Scenario(42, "seed000", "seed000", speeds=[10.0])
    with pytest.raises(TypeError, match="the dict describes a Ground; track must be"):
        tg.study.track(tg.study.to_plain(tg.examples.seed000_ground()))
    with pytest.raises(ValueError, match="needs a 'class' key"):
        tg.study.ground({"layers": [], "base": {}})
    with pytest.raises(FileNotFoundError, match="no YAML file"):
        tg.study.ground(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("- 1\n- 2\n")
    with pytest.raises(ValueError, match="must hold a name or a mapping"):
        tg.study.track(bad)
    with pytest.raises(ValueError, match="unknown parameter class 'Tram'"):
        tg.study.train({"class": "Tram"})


def test_a_train_change_reuses_the_deflections_and_the_transfer(monkeypatch):
    # the rail deflections under moving loads and the transfer of the Doppler rows do not depend on the
    # train: a scenario prepared for two trains gives the second one's spectra without computing either
    # again, equal to those of a scenario of its own
    fe, f = np.array([2.0, 8.0, 30.0]), np.array([4.0, 12.0, 40.0])
    irr = {"model": "fra", "roughness": "low"}
    base = tg.Scenario(
        "Mk3 coach",
        "seed000",
        "seed000",
        speeds=[30.0],
        frequencies=f,
        excitation_frequencies=fe,
        offsets=[5.0, 10.0],
        irregularity=irr,
    )
    base.prepare(trains=["ICE central car"])
    calls = {"moving_loads": 0, "transfer": 0}
    for module, name in ((tg.track, "moving_loads"), (tg.spectra, "transfer")):
        original = getattr(module, name)

        def counted(*args, _original=original, _name=name, **kwargs):
            calls[_name] += 1
            return _original(*args, **kwargs)

        monkeypatch.setattr(module, name, counted)
    other = base.with_changes(train="ICE central car")
    got = other.power_spectra()
    forces = other.wheel_rail_forces()
    assert calls == {"moving_loads": 0, "transfer": 0}
    monkeypatch.undo()
    alone = tg.Scenario(
        "ICE central car",
        "seed000",
        "seed000",
        speeds=[30.0],
        frequencies=f,
        excitation_frequencies=fe,
        offsets=[5.0, 10.0],
        irregularity=irr,
    )
    for name in ("rail_velocity_psd", "w_velocity_psd"):
        np.testing.assert_allclose(got[name].values, alone.power_spectra()[name].values, rtol=1e-9)
    np.testing.assert_allclose(forces.values, alone.wheel_rail_forces().values, rtol=1e-9)
    # a vehicle with separations the store lacks, within its extent: only those are computed (on the same
    # grids) and merged
    am96 = base.with_changes(train="AM96 HVB")
    before = base._shared[("deflection", 30.0, tuple(fe.tolist()))]["x"].size
    np.testing.assert_allclose(
        am96.wheel_rail_forces().values,
        tg.interaction.wheel_rail_forces(tg.database.train("AM96 HVB"), base.track, base.ground, 30.0, fe).values,
        rtol=1e-9,
    )
    merged = base._shared[("deflection", 30.0, tuple(fe.tolist()))]["x"].values
    assert merged.size > before and np.all(np.diff(merged) > 0)
    # a train whose separations the store lacks extends it (one more moving_loads pass), and is right too
    longer = base.with_changes(train="Thalys")
    thalys = tg.interaction.wheel_rail_forces(tg.database.train("Thalys"), base.track, base.ground, 30.0, fe)
    np.testing.assert_allclose(
        longer.wheel_rail_forces().values, thalys.values, rtol=1e-9, atol=1e-9 * np.abs(thalys.values).max()
    )


def test_yaml_numbers_without_a_sign_in_the_exponent_are_numbers():
    # PyYAML (YAML 1.1) keeps 3.5e8 a string; a user's file is read with the YAML 1.2 rule
    text = (
        "{class: EmbankmentTrack, rail_mass: 60.0, rail_bending_stiffness: 6.3e6, rail_loss_factor: 0.01, "
        "pad_stiffness: 3.5e8, pad_loss_factor: 0.15, sleeper_mass: 245.0, ballast_mass: 600.0, "
        "ballast_stiffness: 1.5e8, ballast_loss_factor: 1.0, half_width: 1.35, embankment_top_half_width: 1.0, "
        "embankment_height: 2.0, embankment_youngs_modulus: 1e8, embankment_density: 1900.0, "
        "embankment_loss_factor: 0.1}"
    )
    got = tg.study.track(text)
    assert isinstance(got, tg.EmbankmentTrack) and got.embankment_youngs_modulus == 1e8
    assert got.pad_stiffness == 3.5e8 and isinstance(got.rail_bending_stiffness, float)
    assert tg.study.track(got) is got


def test_repeated_calls_on_lined_rows_give_the_same_numbers():
    """Eight excitations share each spectral frequency, so that the Doppler rows take the ground from lines,
    and sixteen offsets from y = 0 go by the cosine and sine transforms; the large arrays are multiplied in
    place where they are a call's own: a second call on the scenario (its kept transfer) gives the first's
    numbers exactly, and the plain call (its own table on the same lattice, the same lines) the same to rounding
    (measured 2e-16; asserted 1e-9)."""
    fe = [2.0, 4.0, 6.0, 8.0, 11.0, 14.0, 17.0, 20.5]
    offsets = np.arange(16) * 0.5
    study = tg.Scenario(
        "Mk3 coach",
        "seed000",
        "seed000",
        speeds=[25.0],
        frequencies=[5.0, 20.0, 40.0],
        excitation_frequencies=fe,
        offsets=offsets,
        irregularity=IRREGULARITY,
    )
    rows = np.repeat(2 * np.pi * np.array([5.0, 20.0, 40.0]), 9)
    assert tg.coupling.lined_rows(study.ground, np.tile(np.linspace(0.3, 0.7, 9), 3), rows, 10.0).all()
    first = study.displacement_spectra()
    again = study.displacement_spectra()
    ps, ps_again = study.power_spectra(), study.power_spectra()
    for name in ("rail", "u", "v", "w"):
        np.testing.assert_array_equal(first[name].values, again[name].values)
        np.testing.assert_array_equal(ps[f"{name}_velocity_psd"].values, ps_again[f"{name}_velocity_psd"].values)
    plain = tg.spectra.displacement_spectra(
        study.train, study.track, study.ground, 25.0, [0.0] + fe, [5.0, 20.0, 40.0], offsets
    )
    for name in ("u", "v", "w"):
        np.testing.assert_allclose(
            first[name].values, plain[name].values, rtol=1e-9, atol=1e-9 * abs(plain[name]).max()
        )


def test_numbers_and_names_read_papermill_strings():
    """papermill's -p passes a list as its text: the study inputs read it, and refuse what is not numbers."""
    np.testing.assert_array_equal(tg.study.numbers("[3.0, 12.0]", "distances"), [3.0, 12.0])
    np.testing.assert_array_equal(tg.study.numbers("25, 83", "speeds"), [25.0, 83.0])
    np.testing.assert_array_equal(tg.study.numbers(3.5e8), [3.5e8])
    np.testing.assert_array_equal(tg.study.numbers("3.5e8"), [3.5e8])  # YAML 1.2, as the study's files
    assert tg.study.numbers(None, allow_none=True) is None
    for bad in ("north", "[1, 2", [True], [], float("nan"), [[1.0, 2.0]]):
        with pytest.raises(ValueError, match="distances"):
            tg.study.numbers(bad, "distances")
    assert tg.study.names('["Mk3 coach", "Quarter car 3 (Corail)"]') == ["Mk3 coach", "Quarter car 3 (Corail)"]
    assert tg.study.names("Mk3 coach") == ["Mk3 coach"]
    for bad in ("[1, 2]", [], "[", 5):
        with pytest.raises(ValueError, match="vehicles"):
            tg.study.names(bad, "vehicles")


# ---------------------------------------------------------------------------- the probe of 2026-12-21 (area study)

SCENARIO = "train: Mk3 coach\ntrack: seed000\nground: null\n"
TRACK_TEXT = (
    "{class: BallastedTrack, rail_mass: 60.0, rail_bending_stiffness: 6.3e6, rail_loss_factor: 0.01, "
    "pad_stiffness: 3.5e8, pad_loss_factor: 0.15, sleeper_mass: 245.0, ballast_mass: 600.0, "
    "ballast_stiffness: 1.5e8, ballast_loss_factor: 1.0, half_width: 1.35}"
)


def bomb(levels: int) -> str:
    """A "billion laughs" list: ``levels`` lists of nine aliases of the one before (9**levels values)."""
    names = "abcdefghijklm"
    lines = ["  - &a [1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    lines += [f"  - &{names[i]} [{', '.join([f'*{names[i - 1]}'] * 9)}]" for i in range(1, levels)]
    return "\n" + "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "text, error, match",
    [
        pytest.param(
            SCENARIO + "speeds: [10.0]\nspeeds: [20.0]\n",
            ValueError,
            r"^Scenario\.from_yaml: YAML text: line 5: key 'speeds' appears twice in one mapping \(first on "
            r"line 4\); YAML forbids duplicate keys",
            id="st_yaml_duplicate_key",
        ),
        pytest.param(
            SCENARIO + "speeds: [true]\n",
            TypeError,
            r"^Scenario\.speeds must be a number or a list of numbers \[m s-1\].*holds the boolean True",
            id="st_yaml_speeds_bool",
        ),
        pytest.param(
            SCENARIO + "speeds: fast\n",
            TypeError,
            r"^Scenario\.speeds must be a number or a list of numbers .*; got the text 'fast': write the "
            "numbers themselves",
            id="st_yaml_speeds_string",
        ),
        pytest.param(
            SCENARIO + "speeds: {a: 1}\n",
            TypeError,
            r"^Scenario\.speeds must be .*; got a mapping \{'a': 1\}: give the numbers as a list",
            id="st_yaml_speeds_dict",
        ),
        pytest.param(
            SCENARIO + "speeds:" + bomb(9),
            ValueError,
            r"^Scenario\.from_yaml: YAML text: line \d+: the YAML aliases expand to more than 1000 values",
            id="st_yaml_bomb_speeds",
        ),
        pytest.param(
            SCENARIO + "speeds:" + bomb(5),
            ValueError,
            "the YAML aliases expand to more than 1000 values",
            id="st_yaml_bomb_small",
        ),
        pytest.param(
            SCENARIO + "speeds: [10.0\n",
            ValueError,
            r"^Scenario\.from_yaml: YAML text: not valid YAML: line 5, column 1: while parsing a flow sequence",
            id="st_yaml_invalid",
        ),
        pytest.param(
            SCENARIO + "speeds: !!python/object/apply:os.getcwd []\n",
            ValueError,
            r"^Scenario\.from_yaml: YAML text: line 4: the tag '!!python/object/apply:os\.getcwd' is not "
            r"allowed: tgvkit reads plain data",
            id="st_yaml_python_tag",
        ),
        pytest.param(
            5,
            TypeError,
            r"^Scenario\.from_yaml needs YAML text or the path of a YAML file .*; got 5 \(int\)$",
            id="st_yaml_int",
        ),
    ],
)
def test_st_yaml_refused(text, error, match):
    with pytest.raises(error, match=match) as info:
        tg.Scenario.from_yaml(text)
    assert "\n" not in str(info.value)


def test_st_yaml_duplicate_key_in_a_file_names_the_file(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(SCENARIO + "speeds: [10.0]\nspeeds: [20.0]\n")
    with pytest.raises(ValueError, match=r"^Scenario\.from_yaml: YAML file '.*study\.yaml': line 5: key 'speeds'"):
        tg.Scenario.from_yaml(path)


def test_st_yaml_bomb_track():
    with pytest.raises(ValueError, match=r"^track: YAML text: line \d+: the YAML aliases expand to more than 1000"):
        tg.study.track("class: BallastedTrack\nrail_mass:" + bomb(9))


def test_st_dict_class_nonstr():
    with pytest.raises(
        TypeError,
        match=r"^a dict's 'class' must name a parameter class, as a string \(one of "
        r"\[.*'Ground'.*\]\); got \['Ground'\] \(list\)$",
    ):
        tg.study.from_plain({"class": ["Ground"]})


@pytest.mark.parametrize(
    "speeds, match",
    [
        pytest.param("fast", r"^Scenario\.speeds must be .*; got the text 'fast'", id="st_scen_speeds_str"),
        ("25", r"got the text '25'"),
        (["25"], r"holds the text '25'"),
        ([25.0, True], "holds the boolean True"),
        ([[25.0], [30.0, 40.0]], "one flat list"),
        (None, r"holds None \(NoneType\), not a real number"),
    ],
)
def test_st_scen_speeds_str(speeds, match):
    with pytest.raises(TypeError, match=match):
        tg.Scenario("Mk3 coach", "seed000", None, speeds=speeds)


def test_st_yaml_binary_file(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_bytes(b"train: \xff\xfe\x00Mk3\n")
    with pytest.raises(
        ValueError,
        match=r"^Scenario\.from_yaml\.text_or_path must be a UTF-8 text file; got "
        r"'.*study\.yaml' \(byte 0xff at offset 7",
    ):
        tg.Scenario.from_yaml(path)


def test_st_yaml_path_txt(tmp_path):
    path = tmp_path / "scenario.txt"
    path.write_text(SCENARIO + "speeds: [10.0]\n")
    with pytest.raises(
        ValueError,
        match=r"YAML text must hold a mapping of the scenario's keys .*names a file, "
        r"which is read only with the suffix \.yaml or \.yml",
    ):
        tg.Scenario.from_yaml(str(path))
    assert tg.Scenario.from_yaml(path).speeds.tolist() == [10.0]  # a Path is read whatever its suffix


def test_st_yaml_scenario_track_nosign():
    s = tg.Scenario.from_yaml(f"{SCENARIO.replace('seed000', TRACK_TEXT)}speeds: [1e1]\n")
    assert s.track.pad_stiffness == 3.5e8 and s.speeds.tolist() == [10.0]


def test_to_yaml_quotes_what_yaml_would_read_as_a_number():
    coach = dataclasses.replace(tg.database.vehicle("Mk3 coach"), name="3.5e8")
    s = tg.Scenario(coach, "seed000", None, speeds=[10.0])
    assert "'3.5e8'" in s.to_yaml()
    assert tg.Scenario.from_yaml(s.to_yaml()).train.vehicles[0].name == "3.5e8"


@pytest.mark.parametrize(
    "call, match",
    [
        pytest.param(lambda: tg.study.numbers("[true]", "speeds"), "holds the boolean True", id="bool"),
        pytest.param(lambda: tg.study.numbers('["25"]', "speeds"), "holds the text '25'", id="quoted"),
        pytest.param(lambda: tg.study.numbers("{a: 1}", "speeds"), "must be a number or a list of numbers", id="dict"),
        pytest.param(
            lambda: tg.study.numbers(
                "[" + ", ".join(line.strip()[2:] for line in bomb(9).strip().split("\n")) + "]", "speeds"
            ),
            "the YAML aliases expand to more than 1000 values",
            id="bomb",
        ),
        pytest.param(
            lambda: tg.study.numbers("[!!python/object/apply:os.getcwd []]", "speeds"),
            "is not allowed",
            id="python_tag",
        ),
        pytest.param(
            lambda: tg.study.names("[&a x, *a, *a, {a: 1, a: 2}]", "vehicles"),
            "key 'a' appears twice",
            id="names_duplicate_key",
        ),
    ],
)
def test_numbers_and_names_read_through_the_one_loader(call, match):
    with pytest.raises(ValueError, match=match):
        call()
