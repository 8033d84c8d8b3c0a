"""The grid of a sweep and its cases: the grid's names and values checked, a grid point's name and JSON, the
scenario of one grid point (:func:`scenario_changes`) and the values of the command line's ``--param NAME=v1,v2``
(:func:`parse_values`)."""

from __future__ import annotations

import dataclasses
import hashlib
import json

import numpy as np

# -- the grid ---------------------------------------------------------------------------------------------------------


def grid_axes(grid) -> tuple[list, list]:
    if not isinstance(grid, dict) or not grid:
        raise TypeError(f"sweep.run: grid must be a non-empty dict of parameter name -> values; got {grid!r}")
    names, values = [], []
    for name, vals in grid.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"sweep.run: grid names must be identifiers (keyword arguments); got {name!r}")
        if isinstance(vals, (str, bytes)) or np.ndim(vals) == 0:
            vals = [vals]
        vals = list(vals.tolist() if isinstance(vals, np.ndarray) else vals)
        if not vals:
            raise ValueError(f"sweep.run: grid[{name!r}] is empty")
        seen = {}
        for v in vals:
            key = _value_key(v)
            if key in seen:
                same = "" if repr(seen[key]) == repr(v) else f" ({seen[key]!r} and {v!r} are equal)"
                raise ValueError(f"sweep.run: grid[{name!r}] repeats a value{same}: {vals}; give each value once")
            seen[key] = v
        names.append(name)
        values.append(vals)
    return names, values


def _value_key(value):
    """What makes two grid values the same: numbers by their value (1 and 1.0, -0.0 and 0.0), else their JSON."""
    import numbers

    if isinstance(value, (numbers.Real, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_)):
        x = float(value)
        return ("number", "nan" if x != x else x + 0.0)
    return ("json", json.dumps(plain_value(value), sort_keys=True))


def plain_value(value):
    """A JSON-able form of a parameter value (for file names, attrs and equality)."""
    if isinstance(value, (np.generic,)):
        return value.item()
    if isinstance(value, (int, float, str, bool)) or value is None:
        return value
    if dataclasses.is_dataclass(value):
        from .._labels import to_plain

        return to_plain(value)
    return repr(value)


def case_name(names, point) -> str:
    return "case_" + hashlib.sha1(point_text(names, point).encode()).hexdigest()[:16]


def point_text(names, point) -> str:
    """The JSON of one grid point (a case file's ``sweep_case``)."""
    return json.dumps({n: plain_value(v) for n, v in zip(names, point)}, sort_keys=True)


# -- scenarios --------------------------------------------------------------------------------------------------------


def _speed(value) -> float:
    """A grid's speed [m s-1]: a real number > 0, not a string that reads as one (float('25') would)."""
    import math
    import numbers

    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.integer, np.floating)):
        raise TypeError(
            f"sweep: speed must be a real number [m s-1]; got {value!r} ({type(value).__name__}); give "
            "numbers, e.g. 25.0, not strings"
        )
    speed = float(value)
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(f"sweep: speed must be a finite number > 0 [m s-1]; got {value!r}")
    return speed


def scenario_changes(scenario, **parameters):
    """The scenario of one grid point: ``scenario`` with ``parameters`` applied, and the speed to call with.

    Names understood:

    - ``speed`` [m s-1]: the speed of the call (the scenario's speeds become that one), a real number > 0 (a
      string, even ``"25"``, is refused: a TypeError);
    - ``vehicle`` or ``train``: a database name or object (:class:`tgvkit.Scenario`'s ``train``);
    - ``ground``: an example's name or a :class:`tgvkit.Ground`;
    - any field of the scenario's track (``pad_stiffness``, ``ballast_stiffness``, ``rail_bending_stiffness``...);
    - ``layer<N>_<field>``: a field of layer N of the ground (1 the top; ``base_<field>`` the half-space),
      e.g. ``layer1_youngs_modulus``, ``layer1_thickness``;
    - ``irregularity_<parameter>``: a parameter of the scenario's irregularity (``irregularity_track_class``),
      or ``irregularity`` a whole dict ``{"model": ..., ...}``.

    Returns
    -------
    (Scenario, float or None)
    """
    from ..params import Ground

    changes, speed = {}, None
    track = scenario.track
    ground = scenario.ground
    irregularity = None if scenario.irregularity is None else dict(scenario.irregularity)
    layers = None
    for name, value in parameters.items():
        if name == "speed":
            speed = _speed(value)
            changes["speeds"] = [speed]
        elif name in ("vehicle", "train"):
            changes["train"] = value
        elif name == "ground":
            ground = value
        elif name == "irregularity":
            irregularity = dict(value)
        elif name.startswith("irregularity_"):
            if irregularity is None:
                raise ValueError(f"sweep: {name} needs a scenario with an irregularity")
            irregularity[name[len("irregularity_") :]] = value
        elif name.startswith("layer") or name.startswith("base_"):
            if not isinstance(ground, Ground):
                raise ValueError(f"sweep: {name} needs a scenario on a layered ground; got ground {ground!r}")
            head, _, field = name.partition("_")
            if layers is None:
                layers = list(ground.layers) + [ground.base]
            index = len(layers) - 1 if head == "base" else int(head[len("layer") :]) - 1 if head[5:].isdigit() else -2
            if not 0 <= index < len(layers) or field not in {f.name for f in dataclasses.fields(layers[index])}:
                raise ValueError(
                    f"sweep: unknown ground parameter {name!r} (layer1_... layer{len(layers) - 1}_..., "
                    "base_..., with a Layer field)"
                )
            layers[index] = dataclasses.replace(layers[index], **{field: value})
        elif dataclasses.is_dataclass(track) and name in {f.name for f in dataclasses.fields(track)}:
            track = dataclasses.replace(track, **{name: value})
        else:
            raise ValueError(
                f"sweep: unknown scenario parameter {name!r}: speed, vehicle, train, ground, a track "
                f"field ({', '.join(f.name for f in dataclasses.fields(track))}), layer<N>_<field>, "
                "base_<field>, irregularity or irregularity_<parameter>"
            )
    if layers is not None:
        ground = dataclasses.replace(ground, layers=tuple(layers[:-1]), base=layers[-1])
    if track is not scenario.track:
        changes["track"] = track
    if ground is not scenario.ground:
        changes["ground"] = ground
    if irregularity != scenario.irregularity:
        changes["irregularity"] = irregularity
    return scenario.with_changes(**changes) if changes else scenario, speed


# -- the command line's values -----------------------------------------------------------------------------------------


def parse_values(text: str) -> list:
    """The values of ``--param NAME=v1,v2,...``: comma-separated (not inside brackets or quotes), each a Python
    literal where it reads as one (``1e8``, ``3``, ``[5.0, 10.0]``, ``'Mk3 coach'``, ``'a,b'``), ``true``/``false``
    as booleans, anything else a string (``Mk3 coach``).

    Raises
    ------
    ValueError
        An empty value, a bracket or quote left open (or closed without being opened), or a value that starts
        like a literal (a bracket or a quote) and is not one.
    """
    import ast

    if not isinstance(text, str):
        raise TypeError(f"parse_values: text must be a str; got {text!r} ({type(text).__name__})")
    pairs = {"]": "[", ")": "(", "}": "{"}
    parts, current, stack, quote = [], "", [], None
    for ch in text:
        if quote:  # inside a quoted string: everything is its text, up to the same quote (not escaped)
            current += ch
            if ch == quote and not current[:-1].endswith("\\"):
                quote = None
            continue
        if ch in "'\"" and (stack or not current.strip()):  # a quote opens a string at a value's start or inside []
            quote = ch
        elif ch in "[({":
            stack.append(ch)
        elif ch in "])}":
            if not stack or stack[-1] != pairs[ch]:
                raise ValueError(f"{ch!r} without its opening {pairs[ch]!r} in {text!r}")
            stack.pop()
        if ch == "," and not stack:
            parts.append(current)
            current = ""
        else:
            current += ch
    if quote:
        raise ValueError(f"unbalanced quote {quote} in {text!r}: close it ({quote}...{quote})")
    if stack:
        closing = {v: k for k, v in pairs.items()}[stack[-1]]
        raise ValueError(
            f"unbalanced {stack[-1]!r} in {text!r}: close it with {closing!r}, e.g. {text + closing * len(stack)!r}"
        )
    parts.append(current)
    values = []
    for part in (p.strip() for p in parts):
        if not part:
            raise ValueError(f"empty value in {text!r}")
        if part.lower() in ("true", "false"):
            values.append(part.lower() == "true")
            continue
        try:
            values.append(ast.literal_eval(part))
        except (ValueError, SyntaxError, MemoryError, RecursionError) as exc:
            if part[0] in "[({'\"":
                raise ValueError(
                    f"{part!r} in {text!r} starts like a Python literal but is not one "
                    f"({type(exc).__name__}); write it as one, e.g. [5.0, 10.0] or 'a text'"
                ) from None
            values.append(part)
    return values
