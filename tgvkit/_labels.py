"""Names, units and long names of every coordinate tgvkit returns, and provenance stamps.

Coordinate names are fixed project-wide (docs/model.md, Conventions); define them here
once so that every module labels its results the same way.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from typing import Any

import numpy as np
import xarray as xr

from ._version import __version__

#: (units, long_name) of every fixed coordinate name.
COORDS: dict[str, tuple[str, str]] = {
    "frequency": ("Hz", "frequency"),
    "excitation_frequency": ("Hz", "excitation frequency"),
    "speed": ("m s-1", "train or load speed"),
    "x": ("m", "distance along the track"),
    "offset": ("m", "distance from the track centre line"),
    "depth": ("m", "depth below the ground surface"),
    "wavenumber": ("rad m-1", "radial wavenumber"),
    "wavenumber_x": ("rad m-1", "wavenumber along the track"),
    "wavenumber_y": ("rad m-1", "wavenumber across the track"),
    "wheelset": ("1", "wheelset (responding)"),
    "wheelset_load": ("1", "wheelset (loaded)"),
    "component": ("1", "displacement component"),
    "load_component": ("1", "load component"),
    "mode": ("1", "mode number"),
    "time": ("s", "time"),
    "distance": ("m", "horizontal distance from the load"),
    "spatial_frequency": ("m-1", "spatial frequency (cycles per metre)"),
}


def coord(name: str, values: Any) -> xr.Variable:
    """Return a labelled coordinate variable for one of the fixed names."""
    units, long_name = COORDS[name]
    return xr.Variable((name,), np.asarray(values), attrs={"units": units, "long_name": long_name})


def to_plain(obj: Any) -> Any:
    """Turn parameter dataclasses (and containers of them) into JSON-able data."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = {"class": type(obj).__name__}
        for field in dataclasses.fields(obj):
            out[field.name] = to_plain(getattr(obj, field.name))
        return out
    if isinstance(obj, (list, tuple)):
        return [to_plain(o) for o in obj]
    if isinstance(obj, dict):
        return {str(k): to_plain(v) for k, v in obj.items()}
    if isinstance(obj, (np.floating, float)):
        value = float(obj)
        return value if math.isfinite(value) else str(value)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.ndarray):
        return to_plain(obj.tolist())
    return obj


def stamp(result: xr.DataArray | xr.Dataset, **inputs: Any) -> xr.DataArray | xr.Dataset:
    """Record the inputs that made ``result`` (as JSON strings) and the tgvkit version.

    Attributes stay strings or numbers so that the result round-trips through
    netCDF (``h5netcdf``).
    """
    for key, value in inputs.items():
        plain = to_plain(value)
        result.attrs[key] = plain if isinstance(plain, (str, int, float)) else json.dumps(plain)
    result.attrs["tgvkit_version"] = __version__
    return result


# ---------------------------------------------------------------------------- parameters

#: (units or None, long_name) of the parameters of :func:`tgvkit.irregularity.psd`'s models (a scenario's
#: irregularity dict); the units of the module's documentation (m3 is m2 per cycle/m, m3 rad-1 m2 per rad/m)
IRREGULARITY_PARAMETERS: dict[str, tuple[str | None, str]] = {
    "model": (None, "rail irregularity PSD model"),
    "track_class": ("1", "AAR track class (1 worst ... 6 best)"),
    "level": (None, "level of the DB spectrum"),
    "quality": (None, "quality of Andersson's track"),
    "roughness": ("m rad", "roughness A_v of the FRA spectrum"),
    "reference_psd": ("m3", "PSD S0 of the power law at its reference spatial frequency"),
    "reference_spatial_frequency": ("m-1", "reference spatial frequency of the power law"),
    "waviness": ("1", "waviness w of the power law"),
    "amplitude": ("m3 rad-1", "amplitude mu of the generic spectrum"),
    "spread": ("rad m-1", "spread lambda of the generic spectrum"),
    "exponent": ("1", "exponent n of the generic spectrum"),
}

# a unit in a parameter's description: UDUNITS symbols with exponents ("N m-2", "kg m-3"), not a citation
# key in brackets ("[TGV]")
_UNIT = r"(?:m|s|kg|N|Pa|Hz|rad|J|W)(?:-?\d+)?"
_UNITS = rf"{_UNIT}(?: {_UNIT})*|1"


def field_label(cls, name: str) -> tuple[str | None, str] | None:
    """(units or None, long_name) of the field ``name`` of a parameter class (:mod:`tgvkit.params`), read from
    the numpydoc ``Parameters`` of its docstring (or of a base class's; "As in :class:`X`" follows X), where
    each field's units are written once: ``pad_stiffness : float`` / ``Rail pad stiffness per unit length
    [N m-2].`` gives ``("N m-2", "rail pad stiffness per unit length")``. A float documented without units
    is dimensionless (``"1"``); a field of another type (a string, a choice) has no units. None for a name
    that no docstring of the class documents."""
    import inspect
    import sys

    for klass in getattr(cls, "__mro__", ()):
        entry = _documented(klass).get(name)
        if entry is None:
            continue
        kind, text = entry
        follow = re.match(r"As in :class:`~?\.?([\w.]+)`", text)
        if follow:
            module = sys.modules.get(klass.__module__)
            other = getattr(module, follow.group(1).rsplit(".", 1)[-1], None)
            if inspect.isclass(other) and other is not klass:
                return field_label(other, name)
            continue
        return _label(name, kind, text)
    return None


def _documented(cls) -> dict:
    """{field: (type, description)} of a class's numpydoc ``Parameters`` section."""
    import inspect

    doc = inspect.getdoc(cls) if "__doc__" in vars(cls) else None  # its own, not a base class's
    lines = (doc or "").splitlines()
    fields = {}
    for k in range(len(lines) - 1):
        if lines[k].strip() == "Parameters" and set(lines[k + 1].strip()) == {"-"}:
            break
    else:
        return fields
    k += 2
    while k < len(lines):
        line = lines[k]
        if k + 1 < len(lines) and lines[k + 1].strip() and set(lines[k + 1].strip()) == {"-"}:
            break  # the next section
        if line.strip() and not line.startswith(" "):
            head, _, kind = line.partition(" :")
            if not _:
                head, _, kind = line.partition(":")
            text = []
            k += 1
            while k < len(lines) and (not lines[k].strip() or lines[k].startswith(" ")):
                text.append(lines[k].strip())
                k += 1
            for field in head.split(","):
                fields[field.strip()] = (kind.strip(), " ".join(t for t in text if t))
            continue
        k += 1
    return fields


def _label(name: str, kind: str, text: str) -> tuple[str | None, str]:
    sentence = re.split(r"\.(?:\s|$)", text, maxsplit=1)[0]
    units = next(
        (m.group(1) for m in re.finditer(r"\[([^\]]*)\]", sentence) if re.fullmatch(_UNITS, m.group(1).strip())), None
    )
    if units is None and kind == "float":
        units = "1"
    words = re.sub(r"\[[^\]]*\]", "", sentence).replace("``", "")
    depth, kept = 0, ""
    for ch in words:  # without the parentheses' asides
        depth += (ch == "(") - (ch == ")")
        if depth == 0 and ch != ")":
            kept += ch
    long_name = " ".join(re.split(r"[;,:]", kept, maxsplit=1)[0].split())
    if len(long_name.split()) <= 1:  # a symbol alone ("h [m]."): the field's name says more
        long_name = " ".join([name.replace("_", " ")] + long_name.split())
    elif long_name.startswith("its "):  # "Its loss factor." under the field it follows
        long_name = name.replace("_", " ")
    first = long_name.split(" ", 1)[0]
    if not first.endswith("'s") and first[1:] == first[1:].lower():  # not "Young's", "EI"
        long_name = long_name[:1].lower() + long_name[1:]
    return units, long_name
