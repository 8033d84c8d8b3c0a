"""The vehicle database: every entry loads with a source and a plausible axle load; bad files
give errors that name the entry and the key."""

import re
import subprocess
import sys
import textwrap
import zipfile

import numpy as np
import pytest

import tgvkit as tg

DB = tg.database.vehicles()


def test_database_has_the_sources_entries():
    assert len(DB) >= 25
    assert DB["name"].is_unique
    assert (DB["source"].str.len() > 0).all()
    # every source cites a seed document by its number
    assert DB["source"].str.match(r"^00[0-4] ").all()
    families = set(DB["family"])
    for family in (
        "Mk3",
        "T2000 tram",
        "AM96",
        "I11",
        "Thalys",
        "TGV Atlantique",
        "Eurostar",
        "ICE",
        "AVE S-100",
        "Alfa Pendular",
        "Kouroussis2012 quarter cars",
        "Shimms",
    ):
        assert family in families
    assert (DB["type"] == "quarter").sum() == 5


@pytest.mark.parametrize("name", list(DB["name"]))
def test_every_entry_builds_a_plausible_vehicle(name):
    veh = tg.database.vehicle(name)
    # rail vehicles carry 2.5 t (a light tram's trailer wheel) to 30 t (heavy freight) per axle
    assert 2.5e4 < veh.axle_load < 3.0e5
    assert veh.wheelset_mass < veh.body_mass
    nf = tg.vehicle.natural_frequencies(veh)
    assert np.all(np.isfinite(nf.values)) and np.all(nf.values > 0)
    # train() accepts a single vehicle's name
    assert tg.database.train(name).number_of_wheelsets == veh.number_of_wheelsets


def test_published_axle_loads():
    row = DB.set_index("name")
    # seed 000 Table 8 uses g = 9.8, tgvkit 9.80665
    assert row.loc["Mk3 coach", "axle_load"] == pytest.approx(79169.3, rel=1e-3)
    # seed 003 Table 2 rounds (m_c + m_b + m_w) * 10 m/s2 to kN: within 2 % (g) + 1 % (rounding)
    for name in (
        "Quarter car 1 (Brussels tram)",
        "Quarter car 2 (German ICE)",
        "Quarter car 4 (Thalys HST)",
        "Quarter car 5 (freight train)",
    ):
        assert row.loc[name, "axle_load"] == pytest.approx(row.loc[name, "published_axle_load"], rel=0.03)
    # vehicle 3's published 100 kN does not follow from its masses (noted in the entry)
    corail = row.loc["Quarter car 3 (Corail)"]
    assert corail["axle_load"] / corail["published_axle_load"] > 1.15
    assert "does not follow" in corail["note"]


def test_consists():
    thalys = tg.database.train("Thalys")
    # 2 power cars (4 axles each), 8 trailers on 7 Jacobs bogies plus 2 end bogies: 26 axles
    assert thalys.number_of_wheelsets == 26
    x = thalys.wheelset_positions
    assert np.all(np.diff(x) < 0)
    np.testing.assert_allclose(x[0] - x[1], 3.0)  # L_a of seed 001 Figure 11
    np.testing.assert_allclose(x[6] - x[8], 18.70)  # L_b between Jacobs bogies
    tram = tg.database.train("T2 tram")
    # seed 004 Figure 5: 8.3 + 3.4 + 4.2 + 4.2 + 3.4 + 8.3 t, bogie centres 7.8 m apart
    assert tram.number_of_wheelsets == 6
    assert tram.wheelset_loads.sum() / tg.params.GRAVITY == pytest.approx(31800.0, rel=1e-3)
    np.testing.assert_allclose(np.diff(tram.wheelset_positions.reshape(3, 2).mean(axis=1)), -7.8)
    am96 = tg.database.train("AM96")
    assert am96.number_of_wheelsets == 12
    table = tg.database.trains()
    assert {"Thalys", "T2 tram", "AM96"} <= set(table["name"])


def test_unknown_names_list_the_closest():
    with pytest.raises(KeyError, match="Thalys traction car"):
        tg.database.vehicle("Thalys tracton car")
    with pytest.raises(KeyError, match="closest"):
        tg.database.train("Thalis")


ENTRY = """
vehicles:
  - name: Test coach
    type: 5
    body_mass: 5000.0
    wheelset_mass: 1000.0
    wheel_radius: 0.45
    primary: {stiffness: 1.0e+6}
    source: "000 Table 5"
"""


def write(tmp_path, text):
    path = tmp_path / "vehicles.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def test_a_valid_file_loads(tmp_path):
    table = tg.database.vehicles(write(tmp_path, ENTRY))
    assert list(table["name"]) == ["Test coach"]
    # YAML 1.1 reads 1e6 as a string: the loader coerces plain numeric strings
    fixed = ENTRY.replace("stiffness: 1.0e+6", "stiffness: 1e6")
    assert tg.database.vehicle("Test coach", write(tmp_path, fixed)).primary.stiffness == 1e6


@pytest.mark.parametrize(
    "old, new, match",
    [
        (
            "    body_mass: 5000.0",
            "    body_mas: 5000.0",
            r"vehicle entry 1 \('Test coach'\): unknown key 'body_mas' \(did you mean 'body_mass'\?\)",
        ),
        ('    source: "000 Table 5"\n', "", r"vehicle entry 1 \('Test coach'\): missing field 'source'"),
        (
            "    body_mass: 5000.0",
            "    body_mass: 5 t",
            r"vehicle entry 1 \('Test coach'\): body_mass must be a plain number in SI units \(no unit text\); "
            r"got '5 t'",
        ),
        (
            "{stiffness: 1.0e+6}",
            "{stiffness: 1 MN/m}",
            r"vehicle entry 1 \('Test coach'\), primary: stiffness must be a plain number",
        ),
        (
            "{stiffness: 1.0e+6}",
            "{stiffness: 1.0e+6, dampng: 3.0}",
            r"vehicle entry 1 \('Test coach'\), primary: unknown key 'dampng'",
        ),
        ("    type: 5", "    type: 9", r"vehicle entry 1 \('Test coach'\): type must be 1, 2, 3, 4, 5 or 'quarter'"),
        (
            "    body_mass: 5000.0",
            "    body_mass: -5000.0",
            r"vehicle entry 1 \('Test coach'\): Vehicle\.body_mass must be >= 0",
        ),
        ("    wheel_radius: 0.45\n", "", "no wheel_radius given"),
        ("    body_mass: 5000.0", "    body_mass: .nan", "body_mass must be finite"),
        ("  - name: Test coach", "  - name: [Test", "not valid YAML"),
    ],
)
def test_bad_files_name_the_entry_and_key(tmp_path, old, new, match):
    assert old in ENTRY
    with pytest.raises(tg.database.DatabaseError, match=match):
        tg.database.vehicles(write(tmp_path, ENTRY.replace(old, new)))


def test_bad_train_entries(tmp_path):
    text = ENTRY + textwrap.dedent("""
    trains:
      - name: Pair
        cars: [Test coach, Missing coach]
        source: "000"
    """)
    with pytest.raises(tg.database.DatabaseError, match=r"train entry 1 \('Pair'\): cars names an unknown vehicle"):
        tg.database.vehicles(write(tmp_path, text))
    text = text.replace("Missing coach", "Test coach")
    with pytest.raises(tg.database.DatabaseError, match=r"train entry 1 \('Pair'\): Train\.spacing\[0\] is needed"):
        tg.database.vehicles(write(tmp_path, text))


def test_database_file_is_found_from_a_clone():
    assert tg.database.path().name == "vehicles.yaml"


@pytest.mark.slow
def test_database_file_ships_in_the_wheel(tmp_path):
    """Build the wheel, install it into a folder of its own and load the database from there."""
    from pathlib import Path

    repo = Path(tg.__file__).resolve().parent.parent
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(tmp_path / "dist"),
            str(repo),
        ],
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stderr[-2000:]
    wheel = next((tmp_path / "dist").glob("tgvkit-*.whl"))
    assert "tgvkit/data/vehicles.yaml" in zipfile.ZipFile(wheel).namelist()
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "--target", str(target), str(wheel)],
        check=True,
        capture_output=True,
    )
    code = "import tgvkit as tg; print(tg.database.path()); print(len(tg.database.vehicles()))"
    out = subprocess.run(
        [sys.executable, "-I", "-c", f"import sys; sys.path.insert(0, {str(target)!r}); {code}"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    where, count = out.stdout.split()
    assert where.startswith(str(target)) and int(count) == len(DB)


# ---------------------------------------------------------------------------------------------- published values


T2000 = ("T2000 front/rear car", "T2000 front/rear car (trailer wheels)", "T2000 central car")


@pytest.mark.parametrize("name", T2000)
def test_t2000_secondary_stiffness_keeps_the_published_value(name):
    row = DB.set_index("name").loc[name]
    # seed 001 Table A1 prints 960 MN/m; the entry uses 0.96 MN/m (an air spring) and says why
    assert row["published_secondary_stiffness"] == 960.0e6
    assert row["secondary_stiffness"] == 0.96e6
    assert tg.database.vehicle(name).secondary.stiffness == 0.96e6
    assert "960 MN/m" in row["note"] and "0.96 MN/m" in row["note"]
    entries, _ = tg.database.load()
    assert entries[name]["published_secondary_stiffness"] == 960.0e6


def test_t2000_secondary_stiffness_reason():
    """The note's reason: seed 004 gives a car bounce mode of 1.7 Hz, which 0.96 MN/m matches and 960 MN/m does not."""
    import dataclasses

    note = DB.set_index("name").loc["T2000 front/rear car", "note"]
    assert "1.7 Hz" in note and "004" in note
    veh = tg.database.vehicle("T2000 front/rear car")

    def bounce(stiffness):
        varied = dataclasses.replace(veh, secondary=dataclasses.replace(veh.secondary, stiffness=stiffness))
        nf = tg.vehicle.natural_frequencies(varied)
        return float(nf.values[list(nf["dominant_dof"].values).index("body_bounce")])

    # type I puts the car on two secondary springs (the tram car rests on one bogie), so the model's bounce is
    # sqrt(2) times the note's 1.79 Hz: within a factor 2 of 1.7 Hz; with 960 MN/m it is over ten times higher
    assert 1.7 / 2 < bounce(0.96e6) < 1.7 * 2
    assert bounce(960.0e6) > 1.7 * 10


def test_published_values_must_be_positive_numbers(tmp_path):
    for key in ("published_axle_load", "published_secondary_stiffness"):
        for value, match in (
            ("-1", "must be > 0; got -1"),
            ("0", "must be > 0; got 0"),
            ("5 kN", "must be a plain number"),
        ):
            text = ENTRY.replace("    type: 5\n", f"    type: 5\n    {key}: {value}\n")
            with pytest.raises(tg.database.DatabaseError, match=rf"vehicle entry 1 \('Test coach'\): {key} {match}"):
                tg.database.vehicles(write(tmp_path, text))


def test_a_published_secondary_stiffness_needs_a_secondary_suspension_and_a_reason(tmp_path):
    # a type V vehicle has no secondary suspension
    text = ENTRY.replace("    type: 5\n", "    type: 5\n    published_secondary_stiffness: 1.0e+6\n")
    with pytest.raises(tg.database.DatabaseError, match="published_secondary_stiffness needs a secondary"):
        tg.database.vehicles(write(tmp_path, text))
    quarter = textwrap.dedent("""
    vehicles:
      - name: Test quarter car
        type: quarter
        body_mass: 4000.0
        bogie_mass: 900.0
        wheelset_mass: 320.0
        wheel_radius: 0.45
        primary: {stiffness: 6.0e+6}
        secondary: {stiffness: 0.5e+6}
        published_secondary_stiffness: 500.0e+6
        source: "003 Table 2"
    """)
    with pytest.raises(tg.database.DatabaseError, match="the note must say why"):
        tg.database.vehicles(write(tmp_path, quarter))
    table = tg.database.vehicles(write(tmp_path, quarter + '    note: "printed 500 MN/m, a misprint"\n'))
    assert table.loc[0, "published_secondary_stiffness"] == 500.0e6 and table.loc[0, "secondary_stiffness"] == 0.5e6


# ---------------------------------------------------------------------------------------------- wheel radius


def test_only_the_mk3_has_a_published_wheel_radius():
    # seed 000 Table 5 prints the Mk3's wheel diameter, 0.914 m; no other source prints a wheel size
    row = DB.set_index("name").loc["Mk3 coach"]
    assert row["wheel_radius"] == 0.914 / 2
    assert row["wheel_radius_source"].startswith("published: 000 Table 5")
    published = DB[~DB["wheel_radius_source"].str.startswith("assumed")]
    assert list(published["name"]) == ["Mk3 coach"]


@pytest.mark.parametrize("name", [n for n in DB["name"] if n != "Mk3 coach"])
def test_an_assumed_wheel_radius_is_the_mk3s_and_says_so(name):
    row = DB.set_index("name").loc[name]
    assert row["wheel_radius"] == tg.database.ASSUMED_WHEEL_RADIUS == 0.457
    assert "wheel_radius" in row["assumed"].split(", ")
    assert row["wheel_radius_source"].startswith("assumed: 0.457 m, the Mk3 coach's")
    entries, _ = tg.database.load()
    assert "Mk3 coach's" in entries[name]["assumed"]["wheel_radius"]
    assert tg.database.vehicle(name).wheel_radius == 0.457


def test_the_tram_notes_its_borrowed_wheel_radius():
    for name in T2000:
        assert "Mk3 coach's" in DB.set_index("name").loc[name, "note"]


def test_the_assumed_record(tmp_path):
    text = ENTRY.replace("    wheel_radius: 0.45\n", "    assumed: [wheel_radius]\n")
    entries, _ = tg.database.load(write(tmp_path, text))
    record = entries["Test coach"]
    assert record["vehicle"].wheel_radius == tg.database.ASSUMED_WHEEL_RADIUS
    assert list(record["assumed"]) == ["wheel_radius"]
    assert record["wheel_radius_source"].startswith("assumed: 0.457 m, the Mk3 coach's (000 Table 5")
    # an entry may give an assumed value of its own
    text = ENTRY.replace("    wheel_radius: 0.45\n", "    wheel_radius: 0.33\n    assumed: [wheel_radius]\n")
    entries, _ = tg.database.load(write(tmp_path, text))
    assert entries["Test coach"]["vehicle"].wheel_radius == 0.33
    assert entries["Test coach"]["wheel_radius_source"] == "assumed: 0.33 (no source gives it; see the note)"
    # a published radius names the source
    entries, _ = tg.database.load(write(tmp_path, ENTRY))
    assert entries["Test coach"]["wheel_radius_source"] == "published: 000 Table 5"
    for bad in ("[wheel_radius, wheel_radius]", "[wheel_radiu]", "wheel_radius", "[5]"):
        with pytest.raises(tg.database.DatabaseError, match="assumed must be a list of distinct vehicle field names"):
            tg.database.load(write(tmp_path, ENTRY.replace("    type: 5\n", f"    type: 5\n    assumed: {bad}\n")))


# ---------------------------------------------------------------------------------------------- consists


def test_eurostar_leading_cars():
    train = tg.database.train("Eurostar leading cars")
    # seed 001 Figure A5 draws a traction car, a side car and two central cars: 4 + 2 + 2 + 2 + 2 axles
    assert [v.name for v in train.vehicles] == [
        "Eurostar traction car",
        "Eurostar side car",
        "Eurostar central car",
        "Eurostar central car",
    ]
    assert train.number_of_wheelsets == 12
    x = train.wheelset_positions
    bogies = x.reshape(6, 2).mean(axis=1)
    np.testing.assert_allclose(x[0::2] - x[1::2], 3.00)  # wheelbase, Figure A5
    np.testing.assert_allclose(bogies[0] - bogies[1], 14.00)  # power car bogies, Figure A5
    np.testing.assert_allclose(np.diff(bogies[2:]), -18.70)  # between the trailers' bogies, Figure A5
    # power car's rear bogie to the side car's front bogie, read as 3.13 + 3.14 m (the entry's note)
    np.testing.assert_allclose(bogies[1] - bogies[2], 3.13 + 3.14)
    row = tg.database.trains().set_index("name").loc["Eurostar leading cars"]
    assert row["source"].startswith("001 Figure A5") and row["wheelsets"] == 12


def test_every_consist_builds_and_cites_a_seed():
    table = tg.database.trains()
    assert table["name"].is_unique
    assert table["source"].str.match(r"^00[0-4] ").all()
    for name, wheelsets in zip(table["name"], table["wheelsets"]):
        assert tg.database.train(name).number_of_wheelsets == wheelsets


# ---------------------------------------------------------------------------------------------- names


@pytest.mark.parametrize("asked", ["Mk3 coach", "mk3 coach", "MK3 COACH", "  Mk3   coach ", "mk3\tcoach"])
def test_vehicle_names_in_any_case_and_spacing(asked):
    assert tg.database.vehicle(asked) is tg.database.vehicle("Mk3 coach")
    one = tg.database.train(asked)
    assert one.name == "Mk3 coach" and one.number_of_wheelsets == 4


@pytest.mark.parametrize("asked", ["thalys", "THALYS", " Thalys", "t2  TRAM", "eurostar leading CARS"])
def test_train_names_in_any_case_and_spacing(asked):
    train = tg.database.train(asked)
    assert _squeeze(train.name) == _squeeze(asked)


def _squeeze(name):
    return " ".join(name.split()).casefold()


def test_names_that_differ_only_in_case_or_spacing_are_refused(tmp_path):
    text = ENTRY + ENTRY.replace("vehicles:\n", "").replace("Test coach", "test  COACH")
    with pytest.raises(tg.database.DatabaseError, match=r"vehicle entry 2 \('test  COACH'\): the name is used twice"):
        tg.database.vehicles(write(tmp_path, text))
    pair = ENTRY + textwrap.dedent("""
    trains:
      - {name: Pair, cars: [test coach, TEST COACH], spacing: 10.0, source: "000"}
      - {name: pair, cars: [Test coach], source: "000"}
    """)
    with pytest.raises(tg.database.DatabaseError, match=r"train entry 2 \('pair'\): the name is used twice"):
        tg.database.vehicles(write(tmp_path, pair))
    # car names in a train entry are matched the same way
    first = pair.split("  - {name: pair")[0]
    assert tg.database.train("PAIR", write(tmp_path, first)).number_of_wheelsets == 2


# ---------------------------------------------------------------------------------------------- bad arguments


@pytest.mark.parametrize("function", [tg.database.vehicle, tg.database.train])
@pytest.mark.parametrize("name", [123, ["Mk3 coach"], None, 1.5])
def test_a_name_that_is_not_a_string(function, name):
    owner = function.__name__
    expected = rf"^database\.{owner}\.name must be a string .*; got .* \({type(name).__name__}\)$"
    with pytest.raises(TypeError, match=expected):
        function(name)


@pytest.mark.parametrize("function", [tg.database.vehicles, tg.database.trains, tg.database.load])
def test_a_database_path_that_is_a_folder_or_not_utf8(tmp_path, function):
    argument = "file" if function is tg.database.load else "path"
    owner = rf"database\.{function.__name__}\.{argument}"
    folder = re.escape(f"'{tmp_path}'")
    with pytest.raises(tg.database.DatabaseError, match=rf"^{owner} must be a YAML file, not a folder; got {folder}$"):
        function(tmp_path)
    latin1 = tmp_path / "latin1.yaml"
    latin1.write_bytes(ENTRY.replace("Test coach", "Voiture d\xe9tente").encode("latin-1"))
    with pytest.raises(tg.database.DatabaseError, match=rf"^{owner} must be a UTF-8 text file; got .*byte 0xe9 at"):
        function(latin1)
    with pytest.raises(FileNotFoundError, match=rf"^{owner} must be an existing YAML file; got"):
        function(tmp_path / "missing.yaml")
    with pytest.raises(TypeError, match=rf"^{owner} must be the path of a YAML file .*; got 5 \(int\)$"):
        function(5)


def test_a_vehicle_lookup_names_a_bad_path(tmp_path):
    with pytest.raises(tg.database.DatabaseError, match=r"^database\.vehicle\.path must be a YAML file, not a folder"):
        tg.database.vehicle("Mk3 coach", tmp_path)


# ---------------------------------------------------------------------------------------------- bad files


@pytest.mark.parametrize(
    "old, new, match",
    [
        (
            "    type: 5",
            "    type: 5.0",
            (
                r"type must be 1, 2, 3, 4, 5 or 'quarter' \(an integer, not a float or a "
                r"numeric string\); got 5\.0 \(float\)$"
            ),
        ),
        ("    type: 5", "    type: 4.5", r"type must be 1, 2, 3, 4, 5 or 'quarter' .*; got 4\.5 \(float\)$"),
        ("    type: 5", "    type: '5'", r"type must be 1, 2, 3, 4, 5 or 'quarter' .*; got '5' \(str\)$"),
        ("    type: 5", "    type: true", r"type must be 1, 2, 3, 4, 5 or 'quarter' .*; got True \(bool\)$"),
        (
            "  - name: Test coach",
            "  - name: 365",
            r"^vehicle entry 1 \(365\): name must be a string \(quote it\); got 365",
        ),
        ('    source: "000 Table 5"', "    source: 0", r"source must be a string \(quote it\); got 0 \(int\)$"),
        ("    type: 5\n", "    type: 5\n    speed: '80 km/h'\n", r"unknown key 'speed'; allowed: "),
        (
            "    wheel_radius: 0.45\n",
            "    wheel_radius: 0.45\n    wheel_radius: 0.5\n",
            r"vehicles\.yaml: line 8: key 'wheel_radius' appears twice in one mapping \(first on line 7\); "
            r"YAML forbids",
        ),
        (
            "{stiffness: 1.0e+6}",
            "{stiffness: 1.0e+6, stiffness: 2.0e+6}",
            r"line 8: key 'stiffness' appears twice in one mapping \(first on line 8\)",
        ),
        ("  - name: Test coach", "  - name: [Test", r"not valid YAML: line 4, column \d+: .*expected ',' or ']'"),
        (
            "    body_mass: 5000.0",
            "    body_mass: !!python/object/apply:os.getcwd []",
            r"vehicles\.yaml: line 5: the tag '!!python/object/apply:os.getcwd' is not allowed: "
            r"tgvkit reads plain data",
        ),
        (
            "    body_mass: 5000.0",
            "    body_mass: &m 5000.0\n    wheelset_mass_: *m",
            r"line 6: YAML aliases are not allowed in the database \(found \*m\); write the values out",
        ),
    ],
)
def test_more_bad_files(tmp_path, old, new, match):
    assert old in ENTRY
    with pytest.raises(tg.database.DatabaseError, match=match) as info:
        tg.database.vehicles(write(tmp_path, ENTRY.replace(old, new)))
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "top, match",
    [
        ("vehicles: []\n", r"vehicles must be a non-empty list of vehicle entries; got \[\]$"),
        ("vehicles:\n", r"vehicles must be a non-empty list of vehicle entries; got None$"),
        ("vehicles: {name: x}\n", r"vehicles must be a non-empty list of vehicle entries; got \{'name': 'x'\}$"),
        ("vehicles: [1]\n", r"vehicle entry 1: must be a mapping of keys to values; got int$"),
        ("", r"the top level must be a mapping with a 'vehicles' list"),
        ("vehicles: [{}]\nvehicles: [{}]\n", r"line 2: key 'vehicles' appears twice"),
    ],
)
def test_bad_top_levels(tmp_path, top, match):
    with pytest.raises(tg.database.DatabaseError, match=match):
        tg.database.vehicles(write(tmp_path, top))


def test_trains_entries_are_typed(tmp_path):
    base = ENTRY + 'trains:\n  - {name: Pair, cars: [Test coach, Test coach], spacing: 10.0, source: "000"%s}\n'
    for extra, match in [
        (", articulated: 'false'", r"train entry 1 \('Pair'\): articulated must be true, false or a list of them"),
        (", articulated: [0]", r"articulated must be true, false or a list of them .*; got \[0\]$"),
        (", axle_loads: 5.0", r"train entry 1 \('Pair'\): axle_loads must be a list of numbers \[N\], one per"),
        (", axle_loads: [1.0e+4, -1.0e+4]", r"Train\.axle_loads\[1\] must be > 0"),
    ]:
        with pytest.raises(tg.database.DatabaseError, match=match):
            tg.database.vehicles(write(tmp_path, base % extra))
    with pytest.raises(tg.database.DatabaseError, match=r"trains must be a list of train entries; got 5$"):
        tg.database.vehicles(write(tmp_path, ENTRY + "trains: 5\n"))
    with pytest.raises(tg.database.DatabaseError, match=r"cars names an unknown vehicle 5$"):
        tg.database.vehicles(write(tmp_path, (base % "").replace("[Test coach, Test coach]", "[Test coach, 5]")))


# Nine levels of nine aliases: 9**9 = 387 million strings once expanded, in a field whose text the old
# loader built (str(family)) and so filled the memory; the 689-byte file filled 4 GB.
ALIAS_BOMB = """\
vehicles:
  - name: Bomb
    type: 5
    body_mass: 5000.0
    wheelset_mass: 1000.0
    wheel_radius: 0.45
    primary: {stiffness: 1.0e+6}
    source: "000"
    family:
      - &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]
      - &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]
      - &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]
      - &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]
      - &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]
      - &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]
      - &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]
      - &h [*g, *g, *g, *g, *g, *g, *g, *g, *g]
      - &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]
"""


def test_an_alias_bomb_is_refused_before_it_expands(tmp_path):
    assert len(ALIAS_BOMB) < 700
    with pytest.raises(tg.database.DatabaseError, match=r"line 11: YAML aliases are not allowed .*\(found \*a\)"):
        tg.database.vehicles(write(tmp_path, ALIAS_BOMB))


def test_long_values_are_shortened_in_messages(tmp_path):
    text = ENTRY.replace("    body_mass: 5000.0", "    body_mass: [" + ", ".join(["1"] * 10000) + "]")
    with pytest.raises(tg.database.DatabaseError, match="body_mass must be a plain number") as info:
        tg.database.vehicles(write(tmp_path, text))
    assert len(str(info.value)) < 200


# ---------------------------------------------------------------------------------------------- shared state


def test_load_hands_out_copies():
    entries, consists = tg.database.load()
    mk3 = tg.database.vehicle("Mk3 coach")
    del entries["Mk3 coach"]
    entries["Thalys traction car"]["vehicle"] = None
    entries["T2000 central car"].clear()
    consists.clear()
    with pytest.raises(TypeError):
        entries["T2000 front/rear car"]["assumed"]["wheel_radius"] = "changed"
    assert tg.database.vehicle("Mk3 coach") is mk3
    assert tg.database.vehicle("Thalys traction car").body_mass == 53442.0
    assert tg.database.train("Thalys").number_of_wheelsets == 26
    again, trains_again = tg.database.load()
    assert "Mk3 coach" in again and again["T2000 central car"]["vehicle"].body_mass == 2600.0
    assert "Thalys" in trains_again and again is not entries
    assert len(tg.database.vehicles()) == len(DB)
