"""The vehicle database: vehicles and consists from the source documents, typed and validated.

The entries live in ``data/vehicles.yaml`` (in a clone) or in the package's
own copy (in an installed wheel). Every entry names its source; ``note`` and
``assumed`` say where the source is doubtful or silent.
"""

from __future__ import annotations

import difflib
import functools
import math
import re
from importlib import resources
from pathlib import Path

import pandas as pd
import yaml

from . import vehicle as _vehicle
from .contact import hertz_stiffness
from .params import Suspension, Train, Vehicle

__all__ = ["DatabaseError", "path", "load", "vehicles", "vehicle", "train", "trains"]


class DatabaseError(ValueError):
    """A database entry is malformed; the message names the entry and the key."""


_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")

_VEHICLE_NUMBERS = ("body_mass", "body_pitch_inertia", "bogie_mass", "bogie_pitch_inertia", "wheelset_mass",
                    "bogie_half_spacing", "wheelset_half_spacing", "wheel_radius", "published_axle_load")
_VEHICLE_KEYS = {"name", "family", "type", "primary", "secondary", "source", "note", "assumed", *_VEHICLE_NUMBERS}
_SUSPENSION_KEYS = {"stiffness", "damping", "series_stiffness", "loss_factor"}
_TRAIN_KEYS = {"name", "cars", "spacing", "articulated", "axle_loads", "source", "note"}
_VEHICLE_FIELDS = set(Vehicle.__dataclass_fields__)


def path() -> Path:
    """Where the database is read from: the package's copy (wheel) or the repository's ``data/`` (clone)."""
    packaged = resources.files("tgvkit") / "data" / "vehicles.yaml"
    if packaged.is_file():
        return Path(str(packaged))
    repo = Path(__file__).resolve().parent.parent / "data" / "vehicles.yaml"
    if repo.is_file():
        return repo
    raise FileNotFoundError(
        "tgvkit cannot find vehicles.yaml: neither in the package (tgvkit/data/) nor in the repository (data/)"
    )


def _number(where: str, key: str, value) -> float:
    """A unit-less number; numeric strings such as '50e6' (YAML 1.1) are accepted, '44 MN/m' is not."""
    if isinstance(value, bool):
        raise DatabaseError(f"{where}: {key} must be a number in SI units; got {value!r}")
    if isinstance(value, (int, float)):
        number = float(value)
    elif isinstance(value, str) and _NUMBER.match(value.strip()):
        number = float(value)
    else:
        raise DatabaseError(f"{where}: {key} must be a plain number in SI units (no unit text); got {value!r}")
    if not math.isfinite(number):
        raise DatabaseError(f"{where}: {key} must be finite; got {value!r}")
    return number


def _check_keys(where: str, entry: dict, allowed: set, required: tuple):
    if not isinstance(entry, dict):
        raise DatabaseError(f"{where}: must be a mapping of keys to values; got {type(entry).__name__}")
    unknown = sorted(set(entry) - allowed)
    if unknown:
        hint = difflib.get_close_matches(unknown[0], sorted(allowed), n=1)
        extra = f" (did you mean {hint[0]!r}?)" if hint else ""
        raise DatabaseError(f"{where}: unknown key {unknown[0]!r}{extra}; allowed: {', '.join(sorted(allowed))}")
    for key in required:
        if key not in entry or entry[key] in (None, ""):
            raise DatabaseError(f"{where}: missing field {key!r}")


def _suspension(where: str, key: str, spec) -> Suspension:
    _check_keys(f"{where}, {key}", spec, _SUSPENSION_KEYS, ("stiffness",))
    values = {k: _number(f"{where}, {key}", k, val) for k, val in spec.items() if val is not None}
    try:
        return Suspension(**values)
    except (TypeError, ValueError) as err:
        raise DatabaseError(f"{where}, {key}: {err}") from err


def _parse_vehicle(index: int, entry: dict) -> dict:
    name = entry.get("name") if isinstance(entry, dict) else None
    where = f"vehicle entry {index + 1} ({name!r})" if name else f"vehicle entry {index + 1}"
    _check_keys(where, entry, _VEHICLE_KEYS, ("name", "type", "source"))
    vtype = entry["type"]
    if vtype not in (1, 2, 3, 4, 5, "quarter"):
        raise DatabaseError(f"{where}: type must be 1, 2, 3, 4, 5 or 'quarter'; got {vtype!r}")
    kwargs = {"vehicle_type": vtype, "name": str(entry["name"])}
    for key in _VEHICLE_NUMBERS:
        if key in entry and entry[key] is not None and key in _VEHICLE_FIELDS:
            kwargs[key] = _number(where, key, entry[key])
    for key in ("primary", "secondary"):
        if entry.get(key) is not None:
            kwargs[key] = _suspension(where, key, entry[key])
    assumed = entry.get("assumed", []) or []
    if not isinstance(assumed, list) or any(a not in _VEHICLE_FIELDS for a in assumed):
        raise DatabaseError(f"{where}: assumed must be a list of vehicle field names; got {assumed!r}")
    if "wheel_radius" not in entry and "wheel_radius" not in assumed:
        raise DatabaseError(f"{where}: no wheel_radius given and 'wheel_radius' not listed in assumed")
    try:
        veh = Vehicle(**kwargs)
    except (TypeError, ValueError) as err:
        raise DatabaseError(f"{where}: {err}") from err
    published = entry.get("published_axle_load")
    return {
        "vehicle": veh,
        "family": str(entry.get("family", "")),
        "source": str(entry["source"]),
        "note": str(entry.get("note", "") or ""),
        "assumed": tuple(assumed),
        "published_axle_load": None if published is None else _number(where, "published_axle_load", published),
    }


def _parse_train(index: int, entry: dict, known: dict) -> dict:
    name = entry.get("name") if isinstance(entry, dict) else None
    where = f"train entry {index + 1} ({name!r})" if name else f"train entry {index + 1}"
    _check_keys(where, entry, _TRAIN_KEYS, ("name", "cars", "source"))
    cars = entry["cars"]
    if not isinstance(cars, list) or not cars:
        raise DatabaseError(f"{where}: cars must be a non-empty list of vehicle names; got {cars!r}")
    for car in cars:
        if car not in known:
            raise DatabaseError(f"{where}: cars names an unknown vehicle {car!r}")
    spacing = entry.get("spacing")
    if isinstance(spacing, list):
        spacing = [None if s is None else _number(where, "spacing", s) for s in spacing]
    elif spacing is not None:
        spacing = _number(where, "spacing", spacing)
    loads = entry.get("axle_loads")
    if loads is not None:
        loads = [_number(where, "axle_loads", a) for a in loads]
    try:
        consist = Train(tuple(known[c]["vehicle"] for c in cars), spacing=spacing,
                        articulated=entry.get("articulated"), axle_loads=loads, name=str(entry["name"]))
    except (TypeError, ValueError) as err:
        raise DatabaseError(f"{where}: {err}") from err
    return {"train": consist, "source": str(entry["source"]), "note": str(entry.get("note", "") or "")}


@functools.lru_cache(maxsize=8)
def _load_cached(file: str, text: str):
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise DatabaseError(f"{file}: not valid YAML: {err}") from err
    if not isinstance(data, dict) or "vehicles" not in data:
        raise DatabaseError(f"{file}: the top level must be a mapping with a 'vehicles' list")
    unknown = sorted(set(data) - {"vehicles", "trains"})
    if unknown:
        raise DatabaseError(f"{file}: unknown top-level key {unknown[0]!r}; allowed: trains, vehicles")
    if not isinstance(data["vehicles"], list):
        raise DatabaseError(f"{file}: 'vehicles' must be a list")
    entries = {}
    for i, entry in enumerate(data["vehicles"]):
        parsed = _parse_vehicle(i, entry)
        name = parsed["vehicle"].name
        if name in entries:
            raise DatabaseError(f"vehicle entry {i + 1} ({name!r}): the name is used twice")
        entries[name] = parsed
    consists = {}
    for i, entry in enumerate(data.get("trains") or []):
        parsed = _parse_train(i, entry, entries)
        consists[parsed["train"].name] = parsed
    return entries, consists


def load(file=None):
    """Read and validate a database file; returns ``(vehicles, trains)`` as dicts by name.

    Raises
    ------
    DatabaseError
        For an unknown key, a missing field or a value that is not a plain
        number, naming the entry and the key.
    """
    file = Path(file) if file is not None else path()
    # keyed on the text, so an edited file is read again
    return _load_cached(str(file), file.read_text(encoding="utf-8"))


def vehicles(path=None) -> pd.DataFrame:
    """The database as a table, one row per vehicle entry.

    Columns: name, family, type, masses [kg], pitch inertias [kg m2],
    spacings [m], suspension stiffnesses [N m-1] and damping [N s m-1], the
    static axle load [N] (mean per wheelset, from the masses), the published
    axle load where the source gives one, the Hertz stiffness [N m-1] at that
    load (worn tyre), source, note and assumed fields.
    """
    entries, _ = load(path)
    rows = []
    for name, e in entries.items():
        veh = e["vehicle"]
        row = {
            "name": name,
            "family": e["family"],
            "type": veh.vehicle_type,
            "body_mass": veh.body_mass,
            "body_pitch_inertia": veh.body_pitch_inertia,
            "bogie_mass": veh.bogie_mass,
            "bogie_pitch_inertia": veh.bogie_pitch_inertia,
            "wheelset_mass": veh.wheelset_mass,
            "bogie_half_spacing": veh.bogie_half_spacing,
            "wheelset_half_spacing": veh.wheelset_half_spacing,
            "wheel_radius": veh.wheel_radius,
            "number_of_wheelsets": veh.number_of_wheelsets,
            "total_mass": veh.total_mass,
            "axle_load": veh.axle_load,
            "published_axle_load": e["published_axle_load"],
            "hertz_stiffness": hertz_stiffness(veh.axle_load, veh.wheel_radius),
        }
        for which in ("primary", "secondary"):
            susp = getattr(veh, which)
            row[f"{which}_stiffness"] = susp.stiffness if susp else float("nan")
            row[f"{which}_damping"] = susp.damping if susp else float("nan")
        row.update(source=e["source"], note=e["note"], assumed=", ".join(e["assumed"]))
        rows.append(row)
    frame = pd.DataFrame(rows)
    frame["type"] = frame["type"].astype(str)
    return frame


def _lookup(table: dict, name: str, what: str):
    if name in table:
        return table[name]
    close = difflib.get_close_matches(name, list(table), n=5, cutoff=0.3)
    if not close:
        lowered = name.lower()
        close = [k for k in table if lowered in k.lower()][:5]
    hint = f"; closest: {', '.join(repr(c) for c in close)}" if close else ""
    raise KeyError(f"no {what} named {name!r} in the database{hint}")


def vehicle(name: str, path=None) -> Vehicle:
    """The :class:`~tgvkit.Vehicle` of a database entry; ``KeyError`` lists the closest names."""
    entries, _ = load(path)
    return _lookup(entries, name, "vehicle")["vehicle"]


def trains(path=None) -> pd.DataFrame:
    """The consists of the database: name, cars, wheelsets, length [m], mass [kg], source, note."""
    _, consists = load(path)
    rows = []
    for name, e in consists.items():
        tr = e["train"]
        rows.append({
            "name": name,
            "cars": len(tr.vehicles),
            "wheelsets": tr.number_of_wheelsets,
            "length": tr.length,
            "total_load": float(tr.wheelset_loads.sum()),
            "source": e["source"],
            "note": e["note"],
        })
    return pd.DataFrame(rows)


def train(name: str, path=None) -> Train:
    """A consist of the database with every axle position and load; a vehicle's name gives a one-vehicle train."""
    entries, consists = load(path)
    if name in consists:
        return consists[name]["train"]
    if name in entries:
        return Train((entries[name]["vehicle"],), name=name)
    return _lookup({**consists, **entries}, name, "train or vehicle")


def natural_frequency_table(path=None, *, wheelsets: str = "fixed") -> pd.DataFrame:
    """Natural frequencies [Hz] of every database vehicle, one row per vehicle and mode."""
    entries, _ = load(path)
    rows = []
    for name, e in entries.items():
        nf = _vehicle.natural_frequencies(e["vehicle"], wheelsets=wheelsets)
        for mode, f, dof in zip(nf["mode"].values, nf.values, nf["dominant_dof"].values):
            rows.append({"name": name, "mode": int(mode), "frequency": float(f), "dominant_dof": str(dof)})
    return pd.DataFrame(rows)
