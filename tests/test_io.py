"""tg.io.save / load: data and attributes round-trip with their types; bad arguments give one-line errors."""

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

import tgvkit as tg

NESTED = json.dumps({"track": {"pad_stiffness": 5.0e8, "layers": [1, 2]}})


def typed_attrs():
    """One attribute of each kind a result can carry (tgvkit's provenance stamps JSON strings, numbers)."""
    return {
        "train_speed": 55.5,
        "sleeper_count": 3,
        "elastic": True,
        "rigid": False,
        "name": "Mk3 coach",
        "frequencies": [1.0, 2.5, 80.0],
        "single": [4.25],
        "counts": [1, 2, 3],
        "pair": (1.5, 2.5),
        "labels": ["a", "b"],
        "inputs": NESTED,
        "options": {"fast": True, "grid": [1, None]},
        "missing": None,
        "numpy_float": np.float64(0.25),
        "numpy_bool": np.bool_(True),
        "array": np.array([1.0, 2.0]),
        "huge": 2**70,
        "not_a_number": float("nan"),
    }


@pytest.fixture
def dataset():
    x = np.linspace(0.0, 1.0, 5)
    ds = xr.Dataset(
        {
            "deflection": ("x", np.cos(x) * (1.0 + 0.5j), {"units": "m", "complex": True, "order": 2}),
            "force": ("x", np.arange(5, dtype=np.int32), {"scale": [0.5, 2.0]}),
        },
        coords={"x": ("x", x, {"units": "m", "uniform": True})},
        attrs=typed_attrs(),
    )
    return ds


def assert_same_attrs(loaded: dict, expected: dict):
    assert set(loaded) == set(expected)
    for key, value in expected.items():
        got = loaded[key]
        assert type(got) is type(value), (key, type(got), type(value))
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(got, value)
        elif isinstance(value, float) and np.isnan(value):
            assert np.isnan(got)
        else:
            assert got == value, key
            if isinstance(value, (list, tuple)):
                assert [type(v) for v in got] == [type(v) for v in value], key


def test_round_trip_keeps_data_and_attribute_types(dataset, tmp_path):
    loaded = tg.io.load(tg.io.save(dataset, tmp_path / "result.nc"))
    # the data exactly, complex kept complex
    xr.testing.assert_identical(loaded.drop_attrs(), dataset.drop_attrs())
    assert loaded["deflection"].dtype == np.complex128
    np.testing.assert_array_equal(loaded["deflection"].values, dataset["deflection"].values)
    # the attributes with the types they had, on the Dataset, a variable and a coordinate
    assert_same_attrs(loaded.attrs, dataset.attrs)
    for name in ("deflection", "force", "x"):
        assert_same_attrs(loaded[name].attrs, dataset[name].attrs)
    assert json.loads(loaded.attrs["inputs"]) == json.loads(NESTED)


def test_round_trip_again_and_original_untouched(dataset, tmp_path):
    before = {key: value for key, value in dataset.attrs.items()}
    once = tg.io.load(tg.io.save(dataset, tmp_path / "once.nc"))
    assert tg.io.TYPES_ATTRIBUTE not in once.attrs
    twice = tg.io.load(tg.io.save(once, tmp_path / "twice.nc"))
    assert_same_attrs(twice.attrs, dataset.attrs)
    assert_same_attrs(twice["deflection"].attrs, dataset["deflection"].attrs)
    # save encodes a copy: the caller's attributes keep their values and types
    assert_same_attrs(dataset.attrs, before)
    assert dataset["deflection"].attrs["complex"] is True


def test_file_holds_netcdf_types(dataset, tmp_path):
    """Booleans as int8 0/1, dicts as JSON text, and the type record as one JSON attribute."""
    path = tg.io.save(dataset, tmp_path / "result.nc")
    with h5py.File(path, "r") as file:
        assert file.attrs["elastic"].dtype == np.int8 and file.attrs["elastic"] == 1
        assert file.attrs["rigid"] == 0
        assert file["deflection"].attrs["complex"].dtype == np.int8
        assert json.loads(file.attrs["options"]) == {"fast": True, "grid": [1, None]}
        record = json.loads(file.attrs[tg.io.TYPES_ATTRIBUTE])
    assert record["dataset"]["elastic"] == "bool"
    assert record["variables"]["x"] == {"uniform": "bool"}
    # plain xarray reads the file too (without the restored types)
    with xr.open_dataset(path, engine="h5netcdf") as plain:
        assert plain.attrs["name"] == "Mk3 coach"


def test_data_array_and_foreign_file(tmp_path):
    da = xr.DataArray(np.arange(3.0), dims="x", name="speed", attrs={"fast": False, "step": 0.5})
    loaded = tg.io.load(tg.io.save(da, tmp_path / "da.nc"))
    assert_same_attrs(loaded["speed"].attrs, da.attrs)
    # a file without the type record (written by xarray) loads as xarray reads it
    xr.Dataset({"a": ("x", [1.0])}, attrs={"n": 2}).to_netcdf(tmp_path / "other.nc", engine="h5netcdf")
    assert tg.io.load(tmp_path / "other.nc").attrs == {"n": 2}


def test_unreadable_type_record_warns(tmp_path):
    xr.Dataset({"a": ("x", [1.0])}, attrs={"flag": np.int8(1), tg.io.TYPES_ATTRIBUTE: "{not json"}).to_netcdf(
        tmp_path / "odd.nc", engine="h5netcdf"
    )
    with pytest.warns(UserWarning, match="attribute types"):
        loaded = tg.io.load(tmp_path / "odd.nc")
    assert loaded.attrs["flag"] == 1


def test_save_rejects_numpy_array(tmp_path):
    message = r"ds must be an xarray Dataset or DataArray, not numpy\.ndarray of shape \(3,\)"
    with pytest.raises(TypeError, match=message):
        tg.io.save(np.arange(3.0), tmp_path / "a.nc")
    with pytest.raises(TypeError, match="path must be a str or os.PathLike, not NoneType"):
        tg.io.save(xr.Dataset(), None)
    assert not (tmp_path / "a.nc").exists()


def test_save_rejects_folder_and_path_inside_file(tmp_path):
    with pytest.raises(ValueError, match="is a folder; give a file name") as info:
        tg.io.save(xr.Dataset(), tmp_path)
    assert str(tmp_path) in str(info.value) and "\n" not in str(info.value)
    (tmp_path / "plain.txt").write_text("text")
    with pytest.raises(ValueError, match="lies inside a file"):
        tg.io.save(xr.Dataset(), tmp_path / "plain.txt" / "result.nc")


def test_save_rejects_attribute_json_cannot_hold(tmp_path):
    ds = xr.Dataset({"a": ("x", [1.0], {"model": object()})})
    with pytest.raises(TypeError, match="attribute 'model' of variable 'a' has type object"):
        tg.io.save(ds, tmp_path / "a.nc")


def test_load_rejects_what_is_not_netcdf(tmp_path):
    text = tmp_path / "notes.txt"
    text.write_text("not netCDF\n")
    with pytest.raises(ValueError, match="is not a netCDF-4/HDF5 file") as info:
        tg.io.load(text)
    assert str(text) in str(info.value)
    classic = tmp_path / "classic.nc"
    classic.write_bytes(b"CDF\x01" + bytes(28))
    with pytest.raises(ValueError, match="netCDF-3"):
        tg.io.load(classic)
    with pytest.raises(ValueError, match="is a folder"):
        tg.io.load(tmp_path)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        tg.io.load(tmp_path / "missing.nc")
    # an HDF5 file cut short: the signature is there, the rest is not
    whole = tg.io.save(xr.Dataset({"a": ("x", np.arange(100.0))}), tmp_path / "whole.nc").read_bytes()
    cut = tmp_path / "cut.nc"
    cut.write_bytes(whole[:600])
    with pytest.raises(ValueError, match="cannot read path .*cut.nc.* as netCDF"):
        tg.io.load(cut)


# ---------------------------------------------------------------------------- the probe of 2026-12-21 (area io)


def test_io_plain_hdf5_groups(tmp_path):
    path = tmp_path / "groups.h5"
    with h5py.File(path, "w") as file:
        file.create_group("run").create_dataset("a", data=np.arange(3.0))
    with pytest.raises(
        ValueError,
        match=r"^load: path '.*groups\.h5' holds its data in HDF5 groups \('run'\) and "
        r"none at the root.*xarray\.open_dataset\(path, engine='h5netcdf', "
        r"group='run'\)$",
    ):
        tg.io.load(path)
    # data at the root and a group: the root is read, and the group said to be left out
    with h5py.File(path, "a") as file:
        file.create_dataset("b", data=np.arange(2.0))
    with pytest.warns(UserWarning, match=r"also holds HDF5 groups \('run'\), which tgvkit\.io\.load does not read"):
        assert list(tg.io.load(path).data_vars) == ["b"]


def test_io_overwrite_open(tmp_path):
    ds = xr.Dataset({"a": ("x", np.arange(3.0))})
    path = tg.io.save(ds, tmp_path / "held.nc")
    held = xr.open_dataset(path, engine="h5netcdf")
    try:
        with pytest.raises(
            OSError,
            match=r"^save: cannot replace path '.*held\.nc': the file is open in this "
            r"process .*close that Dataset first \(ds\.close\(\)\)",
        ):
            tg.io.save(ds * 2, path)
        np.testing.assert_array_equal(held["a"].values, [0.0, 1.0, 2.0])  # the file is left as it was
    finally:
        held.close()
    tg.io.save(ds * 2, path)  # closed: replaced
    np.testing.assert_array_equal(tg.io.load(path)["a"].values, [0.0, 2.0, 4.0])


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs a /proc folder (Linux)")
@pytest.mark.parametrize(
    "path, match",
    [
        pytest.param(
            "/proc/x.nc",
            r"^save: cannot create path '/proc/x\.nc': the folder '/proc' does not take new "
            r"files; save to a folder you can write to$",
            id="io_save_proc",
        ),
        ("/proc/tgvkit-no-such-folder/x.nc", r"^save: cannot make the folder '/proc/tgvkit-no-such-folder' for path "),
    ],
)
def test_io_save_proc(path, match):
    with pytest.raises(OSError, match=match) as info:
        tg.io.save(xr.Dataset({"a": ("x", [1.0])}), path)
    assert type(info.value) is OSError  # not FileNotFoundError: the folder exists
