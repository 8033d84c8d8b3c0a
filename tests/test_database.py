"""The vehicle database: every entry loads with a source and a plausible axle load; bad files
give errors that name the entry and the key."""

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
    for family in ("Mk3", "T2000 tram", "AM96", "I11", "Thalys", "TGV Atlantique", "Eurostar", "ICE",
                   "AVE S-100", "Alfa Pendular", "seed 003 quarter cars", "Shimms"):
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
    for name in ("Quarter car 1 (Brussels tram)", "Quarter car 2 (German ICE)", "Quarter car 4 (Thalys HST)",
                 "Quarter car 5 (freight train)"):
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
        ("    body_mass: 5000.0", "    body_mas: 5000.0",
         r"vehicle entry 1 \('Test coach'\): unknown key 'body_mas' \(did you mean 'body_mass'\?\)"),
        ('    source: "000 Table 5"\n', "", r"vehicle entry 1 \('Test coach'\): missing field 'source'"),
        ("    body_mass: 5000.0", "    body_mass: 5 t",
         r"vehicle entry 1 \('Test coach'\): body_mass must be a plain number in SI units \(no unit text\); got '5 t'"),
        ("{stiffness: 1.0e+6}", "{stiffness: 1 MN/m}",
         r"vehicle entry 1 \('Test coach'\), primary: stiffness must be a plain number"),
        ("{stiffness: 1.0e+6}", "{stiffness: 1.0e+6, dampng: 3.0}",
         r"vehicle entry 1 \('Test coach'\), primary: unknown key 'dampng'"),
        ("    type: 5", "    type: 9", r"vehicle entry 1 \('Test coach'\): type must be 1, 2, 3, 4, 5 or 'quarter'"),
        ("    body_mass: 5000.0", "    body_mass: -5000.0",
         r"vehicle entry 1 \('Test coach'\): Vehicle\.body_mass must be >= 0"),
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
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-w", str(tmp_path / "dist"),
         str(repo)],
        capture_output=True, text=True,
    )
    assert build.returncode == 0, build.stderr[-2000:]
    wheel = next((tmp_path / "dist").glob("tgvkit-*.whl"))
    assert "tgvkit/data/vehicles.yaml" in zipfile.ZipFile(wheel).namelist()
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--target", str(target), str(wheel)],
                   check=True, capture_output=True)
    code = "import tgvkit as tg; print(tg.database.path()); print(len(tg.database.vehicles()))"
    out = subprocess.run([sys.executable, "-I", "-c", f"import sys; sys.path.insert(0, {str(target)!r}); {code}"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    where, count = out.stdout.split()
    assert where.startswith(str(target)) and int(count) == len(DB)
