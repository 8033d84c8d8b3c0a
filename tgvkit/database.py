"""The vehicle database: vehicles and consists from the source documents, typed and validated.

The entries live in ``data/vehicles.yaml`` (in a clone) or in the package's
own copy (in an installed wheel). Every entry names its source; ``note`` and
``assumed`` say where the source is doubtful or silent, and ``published_*``
fields keep a printed value next to the one used where the two differ.

Names are looked up in any case and spacing ("mk3  COACH" finds "Mk3 coach").
:func:`load` hands out copies, so changing what it returns does not change
later look-ups.
"""

from __future__ import annotations

import difflib
import functools
import math
import os
import re
from importlib import resources
from pathlib import Path
from types import MappingProxyType

import pandas as pd

from . import _yaml
from . import vehicle as _vehicle
from .contact import hertz_stiffness
from .params import Suspension, Train, Vehicle

__all__ = [
    "ASSUMED_WHEEL_RADIUS",
    "DatabaseError",
    "NotFoundError",
    "load",
    "path",
    "train",
    "trains",
    "vehicle",
    "vehicles",
]


class DatabaseError(ValueError):
    """A database entry is malformed; the message names the entry and the key."""


class NotFoundError(DatabaseError, KeyError):
    """No entry of that name; the message gives the closest names and lists them all.

    A ``ValueError`` (as a :class:`DatabaseError`) and a ``KeyError`` (what the
    lookups raised before); its message reads as written, not quoted as a
    ``KeyError``'s would be.
    """

    def __str__(self):
        return str(self.args[0]) if self.args else ""


#: Wheel (rolling) radius [m] given to a vehicle whose source prints none: the Mk3 coach's, [TGV]
#: Table 5 (wheel diameter 0.914 m). Of the sources only [TGV] prints a wheel size, so every other
#: entry, the T2000 tram's small wheels included, carries this value and lists ``wheel_radius`` in its
#: ``assumed`` record (and the table's ``wheel_radius_source`` column says so).
ASSUMED_WHEEL_RADIUS = 0.457
_ASSUMED_WHEEL_RADIUS_ORIGIN = "the Mk3 coach's (000 Table 5, wheel diameter 0.914 m)"

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")

# published_<what>: a value as the source prints it, kept next to the one used (which the note explains)
_PUBLISHED = ("published_axle_load", "published_secondary_stiffness")
_VEHICLE_NUMBERS = (
    "body_mass",
    "body_pitch_inertia",
    "bogie_mass",
    "bogie_pitch_inertia",
    "wheelset_mass",
    "bogie_half_spacing",
    "wheelset_half_spacing",
    "wheel_radius",
)
_VEHICLE_TEXT = ("name", "family", "source", "note")
_VEHICLE_KEYS = {"type", "primary", "secondary", "assumed", *_VEHICLE_TEXT, *_VEHICLE_NUMBERS, *_PUBLISHED}
_VEHICLE_TYPES = (1, 2, 3, 4, 5, "quarter")
_SUSPENSION_KEYS = {"stiffness", "damping", "series_stiffness", "loss_factor"}
_TRAIN_TEXT = ("name", "source", "note")
_TRAIN_KEYS = {"cars", "spacing", "articulated", "axle_loads", *_TRAIN_TEXT}
_VEHICLE_FIELDS = set(Vehicle.__dataclass_fields__)

# error messages show at most this much of a value (a bad value may be a long list)
_show = _yaml.show


def _key(name: str) -> str:
    """The form names are compared in: case-folded, runs of white space as one space."""
    return " ".join(name.split()).casefold()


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


# ---------------------------------------------------------------------------------------------- entries


def _number(where: str, key: str, value) -> float:
    """A unit-less number; numeric strings such as '50e6' (YAML 1.1) are accepted, '44 MN/m' is not."""
    if isinstance(value, bool):
        raise DatabaseError(f"{where}: {key} must be a number in SI units; got {value!r}")
    if isinstance(value, (int, float)):
        number = float(value)
    elif isinstance(value, str) and _NUMBER.match(value.strip()):
        number = float(value)
    else:
        raise DatabaseError(f"{where}: {key} must be a plain number in SI units (no unit text); got {_show(value)}")
    if not math.isfinite(number):
        raise DatabaseError(f"{where}: {key} must be finite; got {value!r}")
    return number


def _positive(where: str, key: str, value) -> float:
    number = _number(where, key, value)
    if number <= 0:
        raise DatabaseError(f"{where}: {key} must be > 0; got {value!r}")
    return number


def _text(where: str, key: str, value) -> str:
    if not isinstance(value, str):
        raise DatabaseError(f"{where}: {key} must be a string (quote it); got {_show(value)} ({type(value).__name__})")
    return value


def _where(kind: str, index: int, entry) -> str:
    name = entry.get("name") if isinstance(entry, dict) else None
    return f"{kind} entry {index + 1} ({_show(name)})" if name else f"{kind} entry {index + 1}"


def _check_keys(where: str, entry: dict, allowed: set, required: tuple):
    if not isinstance(entry, dict):
        raise DatabaseError(f"{where}: must be a mapping of keys to values; got {type(entry).__name__}")
    unknown = sorted((k for k in entry if k not in allowed), key=str)
    if unknown:
        hint = difflib.get_close_matches(str(unknown[0]), sorted(allowed), n=1)
        extra = f" (did you mean {hint[0]!r}?)" if hint else ""
        raise DatabaseError(f"{where}: unknown key {_show(unknown[0])}{extra}; allowed: {', '.join(sorted(allowed))}")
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
    where = _where("vehicle", index, entry)
    _check_keys(where, entry, _VEHICLE_KEYS, ("name", "type", "source"))
    text = {k: _text(where, k, entry[k]) for k in _VEHICLE_TEXT if entry.get(k) is not None}
    vtype = entry["type"]
    # 5.0 == 5 and True == 1 in Python: only the integers themselves (and 'quarter') name a type
    if not (vtype == "quarter" or type(vtype) is int and vtype in _VEHICLE_TYPES):
        raise DatabaseError(
            f"{where}: type must be 1, 2, 3, 4, 5 or 'quarter' (an integer, not a float or a "
            f"numeric string); got {_show(vtype)} ({type(vtype).__name__})"
        )
    kwargs = {"vehicle_type": vtype, "name": text["name"]}
    for key in _VEHICLE_NUMBERS:
        if entry.get(key) is not None:
            kwargs[key] = _number(where, key, entry[key])
    for key in ("primary", "secondary"):
        if entry.get(key) is not None:
            kwargs[key] = _suspension(where, key, entry[key])
    published = {key: _positive(where, key, entry[key]) if entry.get(key) is not None else None for key in _PUBLISHED}
    assumed = entry.get("assumed", []) or []
    if (
        not isinstance(assumed, list)
        or any(not isinstance(a, str) or a not in _VEHICLE_FIELDS for a in assumed)
        or len(set(assumed)) != len(assumed)
    ):
        raise DatabaseError(f"{where}: assumed must be a list of distinct vehicle field names; got {_show(assumed)}")
    if "wheel_radius" not in kwargs:
        if "wheel_radius" not in assumed:
            raise DatabaseError(f"{where}: no wheel_radius given and 'wheel_radius' not listed in assumed")
        # set here, not left to the Vehicle default, so that the record says where the value comes from
        kwargs["wheel_radius"] = ASSUMED_WHEEL_RADIUS
    try:
        veh = Vehicle(**kwargs)
    except (TypeError, ValueError) as err:
        raise DatabaseError(f"{where}: {err}") from err
    if published["published_secondary_stiffness"] is not None:
        if veh.secondary is None:
            raise DatabaseError(f"{where}: published_secondary_stiffness needs a secondary suspension; got none")
        if not math.isclose(
            published["published_secondary_stiffness"], veh.secondary.stiffness, rel_tol=1e-9
        ) and not text.get("note"):
            raise DatabaseError(
                f"{where}: published_secondary_stiffness differs from secondary.stiffness; the note "
                f"must say why; got no note"
            )
    record = {}
    for field in assumed:
        value = getattr(veh, field)
        if field == "wheel_radius" and "wheel_radius" not in entry:
            record[field] = (
                f"{ASSUMED_WHEEL_RADIUS:g} m, {_ASSUMED_WHEEL_RADIUS_ORIGIN}: no source gives this vehicle's"
            )
        else:
            record[field] = f"{value:g} (no source gives it; see the note)"
    if "wheel_radius" in assumed:
        radius_source = f"assumed: {record['wheel_radius']}"
    else:
        radius_source = f"published: {text['source']}"
    return {
        "vehicle": veh,
        "family": text.get("family", ""),
        "source": text["source"],
        "note": text.get("note", ""),
        # field -> what was assumed; iterating gives the field names
        "assumed": MappingProxyType(record),
        "wheel_radius_source": radius_source,
        **published,
    }


def _parse_train(index: int, entry: dict, known: dict) -> dict:
    where = _where("train", index, entry)
    _check_keys(where, entry, _TRAIN_KEYS, ("name", "cars", "source"))
    text = {k: _text(where, k, entry[k]) for k in _TRAIN_TEXT if entry.get(k) is not None}
    cars = entry["cars"]
    if not isinstance(cars, list) or not cars:
        raise DatabaseError(f"{where}: cars must be a non-empty list of vehicle names; got {_show(cars)}")
    index_by_key = {_key(name): name for name in known}
    names = []
    for car in cars:
        if not isinstance(car, str) or _key(car) not in index_by_key:
            raise DatabaseError(f"{where}: cars names an unknown vehicle {_show(car)}")
        names.append(index_by_key[_key(car)])
    spacing = entry.get("spacing")
    if isinstance(spacing, list):
        spacing = [None if s is None else _number(where, "spacing", s) for s in spacing]
    elif spacing is not None:
        spacing = _number(where, "spacing", spacing)
    articulated = entry.get("articulated")
    flags = articulated if isinstance(articulated, list) else [articulated]
    if articulated is not None and not all(isinstance(a, bool) for a in flags):
        raise DatabaseError(
            f"{where}: articulated must be true, false or a list of them (one per junction); got {_show(articulated)}"
        )
    loads = entry.get("axle_loads")
    if loads is not None:
        if not isinstance(loads, list):
            raise DatabaseError(
                f"{where}: axle_loads must be a list of numbers [N], one per wheelset; got {_show(loads)}"
            )
        loads = [_number(where, "axle_loads", a) for a in loads]
    try:
        consist = Train(
            tuple(known[c]["vehicle"] for c in names),
            spacing=spacing,
            articulated=articulated,
            axle_loads=loads,
            name=text["name"],
        )
    except (TypeError, ValueError) as err:
        raise DatabaseError(f"{where}: {err}") from err
    return {"train": consist, "source": text["source"], "note": text.get("note", "")}


@functools.lru_cache(maxsize=8)
def _load_cached(file: str, text: str):
    # tgvkit's loader (YAML 1.2 numbers, plain data only, no duplicate keys) with no aliases at all: a database
    # has no need of them, and a few nested ones expand exponentially (a 689-byte file filled 4 GB)
    data = _yaml.load(text, file, aliases=0, error=DatabaseError, refused_aliases=" in the database")
    if not isinstance(data, dict) or "vehicles" not in data:
        raise DatabaseError(f"{file}: the top level must be a mapping with a 'vehicles' list")
    unknown = sorted((k for k in data if k not in ("vehicles", "trains")), key=str)
    if unknown:
        raise DatabaseError(f"{file}: unknown top-level key {_show(unknown[0])}; allowed: trains, vehicles")
    if not isinstance(data["vehicles"], list) or not data["vehicles"]:
        raise DatabaseError(
            f"{file}: vehicles must be a non-empty list of vehicle entries; got {_show(data['vehicles'])}"
        )
    trains_ = data.get("trains")
    if trains_ is not None and not isinstance(trains_, list):
        raise DatabaseError(f"{file}: trains must be a list of train entries; got {_show(trains_)}")
    entries = _unique("vehicle", [_parse_vehicle(i, entry) for i, entry in enumerate(data["vehicles"])])
    consists = _unique("train", [_parse_train(i, entry, entries) for i, entry in enumerate(trains_ or [])])
    return entries, consists


def _unique(kind, parsed_entries):
    """``{name: parsed}`` of the ``kind`` ("vehicle" or "train") entries; a name used twice (in any case and
    spacing) raises DatabaseError."""
    out, keys = {}, {}
    for i, parsed in enumerate(parsed_entries):
        name = parsed[kind].name
        if _key(name) in keys:
            raise DatabaseError(
                f"{kind} entry {i + 1} ({name!r}): the name is used twice (as {keys[_key(name)]!r}; "
                f"names are compared in any case and spacing)"
            )
        keys[_key(name)] = name
        out[name] = parsed
    return out


def _load(file, owner: str, argument: str):
    """The cached ``(vehicles, trains)`` of a file; callers must not hand these dicts out."""
    if file is None:
        file = path()
    elif not isinstance(file, (str, os.PathLike)):
        raise TypeError(
            f"database.{owner}.{argument} must be the path of a YAML file (str or os.PathLike) or "
            f"None; got {_show(file)} ({type(file).__name__})"
        )
    file = Path(file)
    text = _yaml.read(file, f"database.{owner}.{argument}", error=DatabaseError)
    # keyed on the text, so an edited file is read again
    return _load_cached(str(file), text)


def _copy(table: dict) -> dict:
    # Vehicle, Train and Suspension are frozen and the other values are str, float, None, tuple or a
    # read-only mapping: copying the two levels of dicts is enough.
    return {name: dict(record) for name, record in table.items()}


def load(file=None):
    """Read and validate a database file; returns ``(vehicles, trains)`` as dicts by name.

    The dicts are fresh copies: removing or changing an entry does not change later look-ups.
    A vehicle record holds ``vehicle``, ``family``, ``source``, ``note``, ``assumed`` (field name ->
    what was assumed), ``wheel_radius_source`` and the ``published_*`` values (None where the entry
    has none); a train record holds ``train``, ``source`` and ``note``.

    Raises
    ------
    DatabaseError
        For an unknown key, a missing field or a value that is not a plain
        number, naming the entry and the key; for YAML aliases and duplicate
        keys, with the line; for a folder or a file that is not UTF-8.
    """
    entries, consists = _load(file, "load", "file")
    return _copy(entries), _copy(consists)


def vehicles(path=None) -> pd.DataFrame:
    """The database as a table, one row per vehicle entry.

    Columns: name, family, type, masses [kg], pitch inertias [kg m2],
    spacings [m], the wheel radius [m] and where it comes from
    (``wheel_radius_source``: the source, or the assumed value), suspension
    stiffnesses [N m-1] and damping [N s m-1], the static axle load [N] (mean
    per wheelset, from the masses), the published axle load and secondary
    stiffness where the source prints one, the Hertz stiffness [N m-1] at the
    static load (worn tyre), source, note and assumed fields.
    """
    entries, _ = _load(path, "vehicles", "path")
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
            "wheel_radius_source": e["wheel_radius_source"],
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
        row["published_secondary_stiffness"] = e["published_secondary_stiffness"]
        row.update(source=e["source"], note=e["note"], assumed=", ".join(e["assumed"]))
        rows.append(row)
    frame = pd.DataFrame(rows)
    frame["type"] = frame["type"].astype(str)
    return frame


def _check_name(owner: str, name):
    if not isinstance(name, str):
        raise TypeError(
            f"database.{owner}.name must be a string (an entry's name, in any case and spacing); "
            f"got {_show(name)} ({type(name).__name__})"
        )


def _find(table: dict, name: str):
    """The key of ``table`` that ``name`` stands for in any case and spacing, or None."""
    if name in table:
        return name
    wanted = _key(name)
    return next((k for k in table if _key(k) == wanted), None)


def _lookup(table: dict, name: str, what: str):
    found = _find(table, name)
    if found is not None:
        return table[found]
    close = difflib.get_close_matches(name, list(table), n=5, cutoff=0.3)
    if not close:
        lowered = _key(name)
        close = [k for k in table if lowered in _key(k)][:5]
    hint = f"; closest: {', '.join(repr(c) for c in close)}" if close else ""
    raise NotFoundError(
        f"no {what} named {name!r} in the database{hint}; the names: {', '.join(repr(k) for k in table)}"
    )


def vehicle(name: str, path=None) -> Vehicle:
    """The :class:`~tgvkit.Vehicle` of a database entry, by name in any case and spacing.

    :class:`NotFoundError` (a ``KeyError`` and a ``ValueError``) gives the closest names and lists them all;
    ``TypeError`` if ``name`` is not a string.
    """
    _check_name("vehicle", name)
    entries, _ = _load(path, "vehicle", "path")
    return _lookup(entries, name, "vehicle")["vehicle"]


def trains(path=None) -> pd.DataFrame:
    """The consists of the database: name, cars, wheelsets, length [m], mass [kg], source, note."""
    _, consists = _load(path, "trains", "path")
    rows = []
    for name, e in consists.items():
        tr = e["train"]
        rows.append(
            {
                "name": name,
                "cars": len(tr.vehicles),
                "wheelsets": tr.number_of_wheelsets,
                "length": tr.length,
                "total_load": float(tr.wheelset_loads.sum()),
                "source": e["source"],
                "note": e["note"],
            }
        )
    return pd.DataFrame(rows)


def train(name: str, path=None) -> Train:
    """A consist of the database with every axle position and load; a vehicle's name gives a one-vehicle train.

    Names are matched in any case and spacing, consists first.
    """
    _check_name("train", name)
    entries, consists = _load(path, "train", "path")
    found = _find(consists, name)
    if found is not None:
        return consists[found]["train"]
    found = _find(entries, name)
    if found is not None:
        return Train((entries[found]["vehicle"],), name=found)
    return _lookup({**consists, **entries}, name, "train or vehicle")


def natural_frequency_table(path=None, *, wheelsets: str = "fixed") -> pd.DataFrame:
    """Natural frequencies [Hz] of every database vehicle, one row per vehicle and mode."""
    entries, _ = _load(path, "natural_frequency_table", "path")
    rows = []
    for name, e in entries.items():
        nf = _vehicle.natural_frequencies(e["vehicle"], wheelsets=wheelsets)
        for mode, f, dof in zip(nf["mode"].values, nf.values, nf["dominant_dof"].values):
            rows.append({"name": name, "mode": int(mode), "frequency": float(f), "dominant_dof": str(dof)})
    return pd.DataFrame(rows)
