"""The storage and assembly of a sweep's results: the ``out`` folder, the case files (one netCDF file per
finished case, marked with its grid point and the work's fingerprint, read back only when they match), and the
cases' Datasets gathered into one over the grid (coordinates labelled, failed cases NaN, results that do not fit
the first case's recorded as failed)."""

from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path

import numpy as np
import xarray as xr

from .. import io as _io
from .._files import unwritable
from .grid import case_name, plain_value, point_text

# -- the case files ---------------------------------------------------------------------------------------------------


def out_folder(owner: str, out) -> Path:
    """``out`` as an absolute folder, made if missing and checked writable, or an error naming it."""
    if not isinstance(out, (str, os.PathLike)) or not str(out).strip():
        raise TypeError(
            f"{owner}: out must be a folder path (a non-empty str or os.PathLike); got {out!r} ({type(out).__name__})"
        )
    path = Path(out).expanduser().resolve()
    if path.exists() and not path.is_dir():
        raise ValueError(
            f"{owner}: out {str(path)!r} is an existing file, not a folder; give a folder (it is made if missing)"
        )
    inside = next((p for p in path.parents if p.exists() and not p.is_dir()), None)
    if inside is not None:
        raise ValueError(
            f"{owner}: out {str(path)!r} lies inside the file {str(inside)!r}, not a folder; give a folder path"
        )
    exc = unwritable(path)
    if exc is not None:
        raise ValueError(
            f"{owner}: out {str(path)!r} cannot be made or written ({exc.strerror or exc}); give a "
            "folder you can write to"
        ) from None
    return path


#: the attributes of a case file that say which case of which work it holds (:func:`write_case`)
_CASE_ATTRS = ("sweep_case", "sweep_fingerprint", "sweep_variables", "sweep_work")


def work_summary(work) -> str:
    """What made a case, in words, for the message of a rerun that finds other work's cases: the function's
    name, or the scenario's method and call, or the notebook, and the tgvkit version."""
    from .._version import __version__

    kind, target, quantity, call = work
    if kind == "notebook":
        what = f"notebook {target}"
    elif kind == "function":
        what = f"function {getattr(target, '__module__', '?')}.{getattr(target, '__qualname__', type(target).__name__)}"
    else:
        args = ", ".join(f"{k}={v!r}" for k, v in sorted(call.items()))
        what = f"Scenario.{quantity}({args}) of {getattr(target.train, 'name', None) or 'a train'}"
    return f"{what}, tgvkit {__version__}"


def write_case(ds, out: Path, names, point, fingerprint: str, summary: str = ""):
    """Write one finished case into ``out``, marked with its grid point, the work's fingerprint and its
    variables; written under another name and renamed, so that a run cut while writing leaves no case file."""
    path = out / f"{case_name(names, point)}.nc"
    marked = ds.copy()
    marked.attrs = dict(
        ds.attrs,
        sweep_case=point_text(names, point),
        sweep_fingerprint=fingerprint,
        sweep_variables=json.dumps([str(v) for v in ds.data_vars]),
        sweep_work=summary,
    )
    part = out / f".{path.name}.{os.getpid()}.part"
    try:
        _io.save(marked, part)
        os.replace(part, path)
    finally:
        part.unlink(missing_ok=True)


def read_case(path: Path, names, point, fingerprint: str):
    """``(case, maker)``: the case in ``path`` if it is this point's case of this work (its marks and variables
    match), else None and what made the file (its work in words, or why it is not a case of a sweep)."""
    try:
        ds = _io.load(path)
        variables = json.loads(ds.attrs.get("sweep_variables", "null"))
    except Exception:  # noqa: BLE001 - unreadable (not a netCDF file, or cut): not a case of this sweep
        return None, "not a tgvkit sweep case (unreadable)"
    if "sweep_fingerprint" not in ds.attrs:
        return None, "not a tgvkit sweep case"
    if (
        ds.attrs.get("sweep_fingerprint") != fingerprint
        or ds.attrs.get("sweep_case") != point_text(names, point)
        or not isinstance(variables, list)
        or sorted(variables) != sorted(map(str, ds.data_vars))
    ):
        return None, str(ds.attrs.get("sweep_work") or "other work")
    for key in _CASE_ATTRS:
        ds.attrs.pop(key, None)
    return ds, ""


# -- one Dataset over the grid ---------------------------------------------------------------------------------------


def parameter_label(name: str, track=None) -> tuple[str | None, str] | None:
    """(units or None, long_name) of a swept parameter that tgvkit knows, from the project's labels
    (:mod:`tgvkit._labels`: the fixed coordinates, the parameter classes' documented fields, the irregularity
    parameters): ``speed``, a track field (of ``track``'s class, else of the first track class that has it),
    ``layer<N>_<field>`` and ``base_<field>`` (a :class:`tgvkit.Layer` field), ``irregularity_<parameter>``.
    None for other names."""
    import re

    from .. import params
    from .._labels import COORDS, IRREGULARITY_PARAMETERS, field_label

    if name == "speed":
        return COORDS["speed"]
    if name.startswith("irregularity_"):
        return IRREGULARITY_PARAMETERS.get(name[len("irregularity_") :])
    layer = re.fullmatch(r"(?:layer(\d+)|base)_(\w+)", name)
    if layer:
        label = field_label(params.Layer, layer.group(2))
        where = f"ground layer {int(layer.group(1))}" if layer.group(1) else "the half-space under the layers"
        return None if label is None else (label[0], f"{label[1]} of {where}")
    classes = [type(track)] if dataclasses.is_dataclass(track) else [getattr(params, n) for n in params.track.__all__]
    for cls in classes:
        if name in {f.name for f in dataclasses.fields(cls)}:
            return field_label(cls, name)
    return None


def _coordinate(name, vals, label=None):
    """A grid's coordinate, labelled with the parameter's units (numbers only) and long_name where known."""
    arr = np.asarray([plain_value(v) for v in vals])
    if arr.dtype == object or arr.dtype.kind not in "iufbU":
        arr = np.asarray([str(plain_value(v)) for v in vals])
    attrs = {"long_name": f"swept parameter {name}"}
    if label is not None:
        units, long_name = label
        attrs = {"long_name": long_name}
        if units and arr.dtype.kind in "iuf":
            attrs["units"] = units
    return xr.Variable((name,), arr, attrs=attrs)


def _mismatch(case: xr.Dataset, first: xr.Dataset) -> str | None:
    """How a case's result differs from the first case's in what one Dataset over the grid needs (the same
    variables, each with the same dims and shape, and the same dimension coordinates), or None."""
    if set(case.data_vars) != set(first.data_vars):
        return (
            f"variables {sorted(map(str, case.data_vars))} where the first case has {sorted(map(str, first.data_vars))}"
        )
    for var in first.data_vars:
        if case[var].dims != first[var].dims or case[var].shape != first[var].shape:
            return (
                f"variable {var!r} has shape {case[var].shape} over {case[var].dims} where the first case's has "
                f"{first[var].shape} over {first[var].dims}"
            )
    for dim in first.dims:
        if dim in first.coords and (dim not in case.coords or not _same(case[dim].values, first[dim].values)):
            got = case[dim].values.tolist() if dim in case.coords else "none"
            return f"coordinate {dim!r} is {got} where the first case's is {first[dim].values.tolist()}"
    return None


def conform_case(names, points, results, errors):
    """Record as failed the cases whose results cannot go into one Dataset with the first finished case's (in
    the grid's order): a result whose length depends on the parameter, or other variables, would otherwise be
    cut to the first case's shape and filled with NaN without a word."""
    first = next((i for i, r in enumerate(results) if r is not None), None)
    if first is None:
        return
    for i, r in enumerate(results):
        why = None if r is None or i == first else _mismatch(r, results[first])
        if why:
            results[i] = None
            errors[i] = (
                f"SweepMismatch: its result does not fit the sweep's first case "
                f"{dict(zip(names, points[first]))}: {why}; every case must return the same variables with "
                "the same dimensions, shapes and coordinates (pad or split the results)"
            )


def assemble_results(names, values, shape, results, errors, labels=None) -> xr.Dataset:
    """One Dataset over the grid's dims from the cases' Datasets (NaN where a case failed); ``labels``: the
    (units, long_name) of the grid's names that have them."""
    good = [r for r in results if r is not None]
    labels = labels or {}
    coords = {n: _coordinate(n, v, labels.get(n)) for n, v in zip(names, values)}
    failed = np.array([bool(e) for e in errors]).reshape(shape)
    messages = np.array(errors, dtype=object).reshape(shape).astype(str)
    data = {
        "error": (tuple(names), messages, {"long_name": "error of a failed case ('' for none)"}),
        "failed": (tuple(names), failed, {"long_name": "the case raised"}),
    }
    attrs = {}
    if good:
        template = good[0]
        for var in template.data_vars:
            arrays = []
            for r in results:
                if r is not None and var in r.data_vars and r[var].shape == template[var].shape:
                    arrays.append(np.asarray(r[var].values))
                else:
                    fill = np.full(template[var].shape, np.nan, dtype=np.result_type(template[var].dtype, float))
                    arrays.append(fill)
            dtype = np.result_type(*[a.dtype for a in arrays])
            stacked = np.stack([a.astype(dtype) for a in arrays]).reshape(shape + template[var].shape)
            data[var] = (tuple(names) + template[var].dims, stacked, dict(template[var].attrs))
        for name, c in template.coords.items():
            if name in coords:
                continue
            same = all(name in r.coords and r[name].shape == c.shape and _same(r[name].values, c.values) for r in good)
            if same:
                coords[name] = c.variable
            elif all(name in r.coords and r[name].shape == c.shape for r in good):
                # a coordinate that differs between the cases (a speed the function sets) goes over the grid
                arrays = [
                    np.asarray(r[name].values)
                    if r is not None
                    else np.full(c.shape, np.nan, dtype=np.result_type(c.dtype, float))
                    for r in results
                ]
                dtype = np.result_type(*[a.dtype for a in arrays])
                coords[name] = xr.Variable(
                    tuple(names) + c.dims,
                    np.stack([a.astype(dtype) for a in arrays]).reshape(shape + c.shape),
                    dict(c.attrs),
                )
        for key, value in template.attrs.items():
            if all(r.attrs.get(key) is not None and _same(r.attrs.get(key), value) for r in good):
                attrs[key] = value
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(attrs)
    ds.attrs["sweep_grid"] = json.dumps({n: [plain_value(x) for x in v] for n, v in zip(names, values)})
    ds.attrs["sweep_failures"] = int(failed.sum())
    return ds


def _same(a, b) -> bool:
    try:
        return bool(np.all(np.asarray(a) == np.asarray(b))) and np.shape(a) == np.shape(b)
    except Exception:  # noqa: BLE001
        return False
