"""Saving and loading results: netCDF through h5netcdf, complex variables kept complex (docs/model.md, Conventions).

Attributes come back with the Python types they were saved with. netCDF
attributes are numbers, strings and 1-D arrays, so :func:`save` stores
``bool`` as ``int8`` 0/1, lists and tuples of numbers as arrays, and anything
else JSON can write (dicts, ``None``, mixed lists) as a JSON string, and
records each attribute's type in one JSON attribute of the file,
``tgvkit_attribute_types``; :func:`load` reads that record, turns the values
back and drops the record. Files without it (written by other tools) load
with xarray's types.
"""

from __future__ import annotations

import errno
import json
import os
import re
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["save", "load"]

TYPES_ATTRIBUTE = "tgvkit_attribute_types"

_INT64 = np.iinfo(np.int64)


def save(ds, path) -> Path:
    """Write a Dataset (or DataArray) to netCDF-4/HDF5 with h5netcdf; complex variables stay complex.

    Complex numbers are an HDF5 compound type, outside the netCDF-4 standard
    (h5netcdf's ``invalid_netcdf``): :func:`load`, xarray with h5netcdf and
    h5py read them; some classic netCDF tools do not.

    Parameters
    ----------
    ds : xarray.Dataset or xarray.DataArray
        What to write; a DataArray is written as a Dataset with one variable
        (its name, or ``"data"``).
    path : str or os.PathLike
        The file to write (replaced if it exists); missing folders are made.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    TypeError
        ``ds`` is not an xarray object (a NumPy array, say), ``path`` is not a
        path, or an attribute has a type that neither netCDF nor JSON can hold.
    ValueError
        ``path`` is a folder, or lies inside a file.
    OSError
        The file cannot be created (a folder that takes no files, no permission) or replaced (this process
        holds it open: a Dataset from ``xarray.open_dataset``); the message names the path and what to do.
    """
    if not isinstance(ds, (xr.Dataset, xr.DataArray)):
        raise TypeError(
            f"save: ds must be an xarray Dataset or DataArray, not {_describe(ds)}; "
            "wrap an array first, e.g. xr.DataArray(values, dims=...)"
        )
    path = _as_path("save", path)
    if path.is_dir():
        raise ValueError(f"save: path {str(path)!r} is a folder; give a file name, e.g. {str(path / 'result.nc')!r}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError) as exc:
        raise ValueError(f"save: path {str(path)!r} lies inside a file, not a folder") from exc
    except OSError as exc:
        raise OSError(
            f"save: cannot make the folder {str(path.parent)!r} for path {str(path)!r}: "
            f"{exc.strerror or exc}; save to a folder you can write to"
        ) from None
    if isinstance(ds, xr.DataArray):
        ds = ds.to_dataset(name=ds.name or "data")
    ds = _encode_attributes(ds)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="You are writing invalid netcdf features")
        try:
            ds.to_netcdf(path, engine="h5netcdf", invalid_netcdf=True)
        except OSError as exc:  # HDF5's own words name neither the argument nor what to do
            raise _write_error(path, exc) from None
    return path


def _write_error(path: Path, exc: OSError) -> OSError:
    """The error of a file HDF5 could not create, in tgvkit's words."""
    text = str(exc)
    if "already open" in text:
        return OSError(
            f"save: cannot replace path {str(path)!r}: the file is open in this process (a Dataset "
            "opened from it with xarray.open_dataset, say, which keeps it open while the Dataset lives); "
            "close that Dataset first (ds.close()), save to another path, or read files with "
            "tg.io.load, which reads them into memory and closes them"
        )
    found = re.search(r"error message = '([^']*)'", text)
    reason = found.group(1) if found else (exc.strerror or text)
    if exc.errno == errno.ENOENT and path.parent.is_dir():
        # the folder exists, the file does not: the folder takes no new files (a system folder such as /proc)
        reason = f"the folder {str(path.parent)!r} does not take new files"
    return OSError(f"save: cannot create path {str(path)!r}: {reason}; save to a folder you can write to")


def load(path) -> xr.Dataset:
    """Read a file written by :func:`save` (into memory, the file closed), attributes with their saved types.

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    ValueError
        ``path`` is a folder, not a netCDF-4/HDF5 file xarray can read, or an HDF5 file whose data are all in
        groups (tgvkit reads the root; the message says how to read a group). Groups next to data at the root
        are not read, with a warning.
    """
    import h5py

    path = _as_path("load", path)
    if not path.exists():
        raise FileNotFoundError(f"load: path {str(path)!r} does not exist")
    if path.is_dir():
        raise ValueError(f"load: path {str(path)!r} is a folder, not a netCDF file")
    if not h5py.is_hdf5(path):
        with open(path, "rb") as file:
            classic = file.read(3) == b"CDF"
        hint = (
            "a netCDF-3 (classic) file; read it with xarray.open_dataset"
            if classic
            else "not a netCDF-4/HDF5 file (no HDF5 signature)"
        )
        raise ValueError(f"load: path {str(path)!r} is {hint}; tgvkit.io.load reads the files tgvkit.io.save writes")
    _check_root(path)
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
    except Exception as exc:  # h5netcdf and xarray raise many kinds; the caller needs to know which file
        raise ValueError(f"load: cannot read path {str(path)!r} as netCDF: {type(exc).__name__}: {exc}") from exc
    return _decode_attributes(ds, path)


def _check_root(path: Path) -> None:
    """Refuse a file whose data are all in HDF5 groups (xarray reads the root, and would return an empty Dataset);
    warn of groups next to data at the root (they are not read)."""
    import h5py

    try:
        with h5py.File(path, "r") as file:
            groups = sorted(k for k, v in file.items() if isinstance(v, h5py.Group))
            data = any(isinstance(v, h5py.Dataset) for v in file.values())
    except OSError as exc:
        raise ValueError(f"load: cannot read path {str(path)!r} as netCDF: {type(exc).__name__}: {exc}") from None
    if not groups:
        return
    listed = ", ".join(repr(g) for g in groups[:6]) + (", ..." if len(groups) > 6 else "")
    how = f"xarray.open_dataset(path, engine='h5netcdf', group={groups[0]!r})"
    if not data:
        raise ValueError(
            f"load: path {str(path)!r} holds its data in HDF5 groups ({listed}) and none at the root, "
            f"which is what tgvkit.io.load reads (and tgvkit.io.save writes); read a group with {how}"
        )
    warnings.warn(
        f"load: path {str(path)!r} also holds HDF5 groups ({listed}), which tgvkit.io.load does not read "
        f"(it reads the root); read them with {how}",
        stacklevel=3,
    )


def _describe(value) -> str:
    kind = type(value)
    name = kind.__qualname__ if kind.__module__ == "builtins" else f"{kind.__module__}.{kind.__qualname__}"
    shape = getattr(value, "shape", None)
    return f"{name} of shape {shape}" if shape is not None else name


def _as_path(function: str, path) -> Path:
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{function}: path must be a str or os.PathLike, not {_describe(path)}")
    return Path(path)


def _encode_attributes(ds: xr.Dataset) -> xr.Dataset:
    """A shallow copy of ``ds`` whose attributes netCDF can hold, with the record of their types."""
    ds = ds.copy(deep=False)
    record = {}
    attrs, types = _encode(ds.attrs, "the Dataset")
    ds.attrs = attrs
    if types:
        record["dataset"] = types
    for name, variable in ds.variables.items():
        attrs, types = _encode(variable.attrs, f"variable {name!r}")
        variable.attrs = attrs
        if types:
            record.setdefault("variables", {})[str(name)] = types
    if record:
        ds.attrs[TYPES_ATTRIBUTE] = json.dumps(record)
    return ds


def _encode(attrs: dict, owner: str) -> tuple[dict, dict]:
    stored, types = {}, {}
    for key, value in attrs.items():
        if key == TYPES_ATTRIBUTE:
            continue
        stored[key], kind = _encode_value(value, key, owner)
        if kind is not None:
            types[key] = kind
    return stored, types


def _encode_value(value, key, owner):
    """``(what to write, its type tag or None)``; no tag where xarray reads back the same type."""
    if isinstance(value, bool):
        return np.int8(value), "bool"
    if isinstance(value, np.bool_):
        return np.int8(value), "numpy.bool"
    if isinstance(value, (str, np.generic)):  # before float: np.float64 is a float, and comes back as one
        return value, None
    if isinstance(value, int):
        if _INT64.min <= value <= _INT64.max:
            return np.int64(value), "int"
        return json.dumps(value), "int"
    if isinstance(value, float):
        return value, "float"
    if isinstance(value, np.ndarray):
        if value.dtype == bool:
            return value.astype(np.int8), "numpy.bool array"
        return value, "ndarray" if value.ndim == 1 else None
    if isinstance(value, (list, tuple)):
        kind = "tuple" if isinstance(value, tuple) else "list"
        if value and all(type(v) is float for v in value):
            return np.asarray(value, dtype=np.float64), kind
        if value and all(type(v) is int and _INT64.min <= v <= _INT64.max for v in value):
            return np.asarray(value, dtype=np.int64), kind
        return _json(value, key, owner), kind
    return _json(value, key, owner), "json"


def _json(value, key, owner) -> str:
    try:
        return json.dumps(value, allow_nan=True)
    except (TypeError, ValueError) as exc:
        raise TypeError(
            f"save: attribute {key!r} of {owner} has type {_describe(value)}, which neither netCDF "
            "nor JSON can hold; store it as a number, a string or a list"
        ) from exc


def _decode_attributes(ds: xr.Dataset, path: Path) -> xr.Dataset:
    text = ds.attrs.pop(TYPES_ATTRIBUTE, None)
    if text is None:
        return ds
    try:
        record = json.loads(text)
        ds.attrs = _decode(ds.attrs, record.get("dataset", {}))
        for name, types in record.get("variables", {}).items():
            if name in ds.variables:
                ds.variables[name].attrs = _decode(ds.variables[name].attrs, types)
    except (ValueError, TypeError, AttributeError) as exc:
        warnings.warn(
            f"load: the attribute types recorded in {str(path)!r} cannot be read ({exc}); "
            "attributes keep xarray's types",
            stacklevel=3,
        )
    return ds


def _decode(attrs: dict, types: dict) -> dict:
    attrs = dict(attrs)
    for key, kind in types.items():
        if key in attrs:
            attrs[key] = _decode_value(attrs[key], kind)
    return attrs


def _decode_value(value, kind):
    if kind == "bool":
        return bool(value)
    if kind == "numpy.bool":
        return np.bool_(value)
    if kind == "int":
        return int(json.loads(value)) if isinstance(value, str) else int(value)
    if kind == "float":
        return float(value)
    if kind == "numpy.bool array":
        return np.atleast_1d(value).astype(bool)
    if kind == "ndarray":
        return np.atleast_1d(value)  # a length-1 attribute is read back as a scalar
    if kind in ("list", "tuple"):
        items = json.loads(value) if isinstance(value, str) else np.atleast_1d(value).tolist()
        return tuple(items) if kind == "tuple" else list(items)
    if kind == "json":
        return json.loads(value)
    raise ValueError(f"unknown attribute type {kind!r}")
