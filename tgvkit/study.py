"""Studies: one train, track and ground with the speeds, frequencies and offsets of a study, and the ground
table they need, built once and shared by every call.

The physics functions (:mod:`tgvkit.track`, :mod:`tgvkit.interaction`,
:mod:`tgvkit.spectra`) take plain arguments and build the ground table a call
needs when given none. A :class:`Scenario` builds one table, lazily, covering
every call of the study (:func:`tgvkit.coupling.coverage` decides what that
is), and passes it to each call: repeated calls, other offsets, another
irregularity, a new speed or stiffness cost the table once.

>>> import tgvkit as tg
>>> s = tg.Scenario("Mk3 coach", "seed000", "seed000", speeds=[25.0, 83.0])   # doctest: +SKIP
>>> s.moving_load(x=[0.0])                                                     # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import _validate, coupling, examples, interaction, params, spectra, track
from ._labels import to_plain

__all__ = ["Scenario", "from_plain"]


def from_plain(obj):
    """Rebuild parameter objects from :func:`tgvkit._labels.to_plain`'s data: dicts with a ``"class"`` key
    become the :mod:`tgvkit.params` class of that name (fields that are not init arguments are skipped),
    lists become tuples, ``"inf"`` and ``"-inf"`` become infinities."""
    if isinstance(obj, dict):
        if "class" in obj:
            name = obj["class"]
            cls = getattr(params, name, None)
            if cls is None or not dataclasses.is_dataclass(cls):
                raise ValueError(f"unknown parameter class {name!r} (known: "
                                 f"{sorted(n for n in params.__all__ if dataclasses.is_dataclass(getattr(params, n)))})")
            init = {f.name for f in dataclasses.fields(cls) if f.init}
            unknown = set(obj) - init - {"class"} - {f.name for f in dataclasses.fields(cls)}
            if unknown:
                raise ValueError(f"{name}: unknown fields {sorted(unknown)}")
            return cls(**{k: from_plain(v) for k, v in obj.items() if k in init})
        return {k: from_plain(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return tuple(from_plain(v) for v in obj)
    if obj in ("inf", "-inf"):
        return float(obj)
    return obj


def _train(value):
    if isinstance(value, str):
        from . import database

        return database.train(value)
    return interaction.as_train(value)


def _track(value):
    return examples.track(value) if isinstance(value, str) else value


def _ground(value):
    if value is None or isinstance(value, params.Ground):
        return value
    if isinstance(value, str):
        return examples.ground(value)
    raise TypeError(f"ground must be a Ground, an example's name or None; got {type(value).__name__}")


def _array(name, values, *, positive=True):
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise ValueError(f"Scenario.{name} must be a non-empty 1-D sequence of finite numbers; got {values!r}")
    if positive and np.any(arr <= 0):
        raise ValueError(f"Scenario.{name} must be > 0; got {arr[arr <= 0][:3].tolist()}")
    return arr


class Scenario:
    """One study: a train on a track and ground, with its speeds, frequencies and offsets.

    Parameters
    ----------
    train : Train, Vehicle or str
        The consist, or a name from the database (:func:`tgvkit.database.train`).
    track : track object or str
        A track, or an example's name (:func:`tgvkit.examples.track`).
    ground : Ground, str or None
        A ground, an example's name (:func:`tgvkit.examples.ground`) or None
        (a rigid foundation).
    speeds : array_like
        Train speeds of the study [m s-1], > 0.
    frequencies : array_like
        Spectral frequencies [Hz], > 0 (default 1 ... 100 Hz every 1 Hz).
    excitation_frequencies : array_like, optional
        Excitation frequencies of the irregularity [Hz], > 0 (default
        :func:`tgvkit.spectra.excitation_set`, seed 000's output 4).
    offsets : array_like
        Distances of the ground points from the track centre line [m].
    depth : float
        Depth of the ground points [m].
    irregularity : dict, optional
        ``{"model": ..., **parameters}`` of :func:`tgvkit.irregularity.psd` for
        :meth:`power_spectra`.

    Notes
    -----
    The ground table (:meth:`table`) is built at the first call that needs it
    and covers every speed, excitation frequency and spectral frequency of the
    scenario, and the transfer to the ground. A call outside that coverage (a
    new speed) extends it: the table is rebuilt once for the union, and kept.
    :meth:`to_dict` / :meth:`from_dict` (and YAML) carry the inputs, not the
    table; a pickle carries the inputs too.
    """

    def __init__(self, train, track, ground, *, speeds, frequencies=None, excitation_frequencies=None,
                 offsets=(10.0,), depth=0.0, irregularity=None):
        self._inputs = dict(train=train, track=track, ground=ground)
        self.train = _train(train)
        self.track = _track(track)
        self.ground = _ground(ground)
        self.speeds = _array("speeds", speeds)
        self.frequencies = _array("frequencies", np.arange(1.0, 101.0) if frequencies is None else frequencies)
        self.excitation_frequencies = (spectra.excitation_set() if excitation_frequencies is None
                                       else _array("excitation_frequencies", excitation_frequencies))
        self.offsets = _array("offsets", offsets, positive=False)
        self.depth = _validate.positive("Scenario", "depth", depth, allow_zero=True)
        if irregularity is not None and (not isinstance(irregularity, dict) or "model" not in irregularity):
            raise TypeError("Scenario.irregularity must be a dict {'model': ..., **parameters}")
        self.irregularity = None if irregularity is None else dict(irregularity)
        self._tables = {}
        self._ranges = {}
        self._covered = set()
        self._unit_spectra = {}  # displacement spectra for a unit irregularity, per (speed, offsets, x)
        self._track_parts = {}  # wheel-rail forces and the track on the Doppler rows, per speed
        self.table_builds = 0  # how many ground tables this scenario has built (sweeps and tests read it)

    # ------------------------------------------------------------------ serialisation

    def to_dict(self) -> dict:
        """The scenario's inputs as plain data (names stay names; objects become ``{"class": ...}`` dicts)."""
        def plain(key, obj):
            given = self._inputs[key]
            return given if isinstance(given, str) else to_plain(obj)

        return {"train": plain("train", self.train), "track": plain("track", self.track),
                "ground": plain("ground", self.ground) if self.ground is not None else None,
                "speeds": self.speeds.tolist(), "frequencies": self.frequencies.tolist(),
                "excitation_frequencies": self.excitation_frequencies.tolist(), "offsets": self.offsets.tolist(),
                "depth": self.depth, "irregularity": self.irregularity}

    @classmethod
    def from_dict(cls, data: dict) -> Scenario:
        """The scenario of :meth:`to_dict` (or of a notebook parameter or a YAML file)."""
        if not isinstance(data, dict):
            raise TypeError(f"Scenario.from_dict needs a dict; got {type(data).__name__}")
        known = {"train", "track", "ground", "speeds", "frequencies", "excitation_frequencies", "offsets", "depth",
                 "irregularity"}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"Scenario: unknown keys {sorted(unknown)} (known: {sorted(known)})")
        missing = {"train", "track", "ground", "speeds"} - set(data)
        if missing:
            raise ValueError(f"Scenario: missing keys {sorted(missing)}")
        values = {k: from_plain(v) for k, v in data.items()}
        if isinstance(values.get("irregularity"), dict):
            values["irregularity"] = dict(data["irregularity"])
        return cls(values.pop("train"), values.pop("track"), values.pop("ground"), **values)

    def to_yaml(self) -> str:
        """:meth:`to_dict` as YAML text."""
        import yaml

        return yaml.safe_dump(self.to_dict(), sort_keys=False)

    @classmethod
    def from_yaml(cls, text_or_path) -> Scenario:
        """A scenario from YAML text or a YAML file (safe loading: no Python tags)."""
        import pathlib

        import yaml

        text = text_or_path
        if isinstance(text_or_path, pathlib.Path) or (isinstance(text_or_path, str) and "\n" not in text_or_path
                                                      and text_or_path.endswith((".yaml", ".yml"))):
            text = pathlib.Path(text_or_path).read_text(encoding="utf-8")
        return cls.from_dict(yaml.safe_load(text))

    def __getstate__(self):
        return self.to_dict()

    def __setstate__(self, state):
        self.__init__(state.pop("train"), state.pop("track"), state.pop("ground"), **state)

    def __repr__(self):
        ground = "rigid" if self.ground is None else f"{len(self.ground.layers)} layers"
        return (f"Scenario({self.train.name or 'train'}, {type(self.track).__name__}, ground {ground}, "
                f"{self.speeds.size} speeds, {self.excitation_frequencies.size} excitation frequencies, "
                f"{self.offsets.size} offsets)")

    # ------------------------------------------------------------------ the ground table

    def _spectra_rows(self, speed):
        """The (beta, omega) rows of :func:`tgvkit.spectra.displacement_spectra` at one speed."""
        fe = np.concatenate([[0.0], self.excitation_frequencies])
        f = np.concatenate([self.frequencies, -self.frequencies])
        omega = np.broadcast_to(2 * np.pi * f[None, :], (fe.size, f.size))
        return spectra.doppler_wavenumber(2 * np.pi * fe[:, None], omega, speed).ravel(), omega.ravel()

    def _needed(self, speeds, depth):
        ranges = []
        for c in speeds:
            beta, omega = self._spectra_rows(c)
            ranges.append(spectra.table_coverage(self.track, self.ground, beta, omega, depth=depth))
            if depth == 0:
                ranges += interaction.table_coverage(self.train, self.track, self.ground, c,
                                                     self.excitation_frequencies)
                ranges += track.table_coverage(self.track, self.ground, c, x_extent=40.0)
        return ranges

    def _ensure(self, depth, ranges):
        """The table at ``depth``, rebuilt for the union of its coverage and ``ranges`` when they exceed it."""
        have = self._ranges.get(depth)
        if have is not None and all(r[0] >= have[0] and r[1] <= have[1] and r[2] <= have[2] for r in ranges):
            return self._tables[depth]
        every = list(ranges) + ([have] if have is not None else [])
        union = (min(r[0] for r in every), max(r[1] for r in every), max(r[2] for r in every))
        self._tables[depth] = coupling.table_for(self.ground, union, depth=depth)
        self._ranges[depth] = union
        self.table_builds += 1
        return self._tables[depth]

    def table(self, depth=None, *, speeds=None):
        """The ground table at ``depth`` (default: the scenario's depth; 0 for the surface, which the strip
        integrals use), covering the scenario (and ``speeds`` [m s-1], if given); built once, extended when a
        call needs more."""
        if self.ground is None:
            return None
        depth = self.depth if depth is None else float(depth)
        wanted = self.speeds if speeds is None else np.union1d(self.speeds, np.atleast_1d(speeds))
        todo = [float(c) for c in wanted if (depth, float(c)) not in self._covered]
        if todo or depth not in self._tables:
            self._ensure(depth, self._needed(todo or wanted, depth))
            self._covered.update((depth, c) for c in todo)
        return self._tables[depth]

    def _tables_for(self, speeds):
        if self.ground is None:
            return None
        surface = self.table(0.0, speeds=speeds)
        if self.depth == 0:
            return surface
        return {0.0: surface, self.depth: self.table(self.depth, speeds=speeds)}

    # ------------------------------------------------------------------ calls

    def _speed(self, speed):
        c = float(self.speeds[0] if speed is None else _validate.positive("Scenario", "speed", speed))
        return c, (None if np.any(np.isclose(self.speeds, c, rtol=1e-12)) else c)

    def moving_load(self, speed=None, *, x=(0.0,), load_frequency=0.0):
        """Rail and interface deflection under a unit load at the scenario's speeds (or ``speed``)
        (:func:`tgvkit.track.moving_load`), with the scenario's table."""
        speeds = self.speeds if speed is None else speed
        table = None
        if self.ground is not None:
            extent = max(float(np.abs(np.atleast_1d(x)).max()), 1.0)
            self.table(0.0)  # the study's own coverage first, so that the table is built once
            table = self._ensure(0.0, track.table_coverage(self.track, self.ground, speeds,
                                                           load_frequency=load_frequency, x_extent=extent))
        return track.moving_load(self.track, self.ground, speeds, x=x, load_frequency=load_frequency, table=table,
                                 method="direct" if self.ground is None else "tabulated")

    def wheel_rail_forces(self, speed=None):
        """Wheel-rail forces per unit irregularity (:func:`tgvkit.interaction.wheel_rail_forces`)."""
        c, extra = self._speed(speed)
        table = self.table(0.0, speeds=extra) if self.ground is not None else None
        return interaction.wheel_rail_forces(self.train, self.track, self.ground, c, self.excitation_frequencies,
                                             table=table)

    def displacement_spectra(self, speed=None, *, offsets=None, x=0.0, amplitude=1e-4):
        """Doppler displacement spectra (:func:`tgvkit.spectra.displacement_spectra`) at the scenario's
        excitation and spectral frequencies, at its offsets (or ``offsets``)."""
        c, extra = self._speed(speed)
        fe = np.concatenate([[0.0], np.sort(self.excitation_frequencies)])
        tables = self._tables_for(extra)
        forces, receptance = self._track_part(c, self.frequencies, tables)
        return spectra.displacement_spectra(self.train, self.track, self.ground, c, fe, self.frequencies,
                                            self.offsets if offsets is None else offsets, x=x, depth=self.depth,
                                            amplitude=amplitude, table=tables, forces=forces, receptance=receptance)

    def _track_part(self, c, frequency, tables):
        """The wheel-rail forces and the track's response on the Doppler rows at speed c: they do not depend on
        the offsets or the irregularity, and are kept per (speed, spectral frequencies)."""
        key = (c, tuple(np.asarray(frequency, dtype=float).tolist()))
        if key not in self._track_parts:
            fe = np.sort(self.excitation_frequencies)
            forces = interaction.wheel_rail_forces(self.train, self.track, self.ground, c, fe,
                                                   table=tables.get(0.0) if isinstance(tables, dict) else tables)
            receptance = None
            if self.ground is not None:
                omega = np.broadcast_to(2 * np.pi * np.asarray(frequency)[None, :], (fe.size + 1, len(frequency)))
                beta = spectra.doppler_wavenumber(2 * np.pi * np.concatenate([[0.0], fe])[:, None], omega, c)
                surface = tables.get(0.0) if isinstance(tables, dict) else tables
                receptance = track.wavenumber_receptance(self.track, self.ground, beta.ravel(), omega.ravel(),
                                                         table=surface)
            self._track_parts[key] = (forces, receptance)
        return self._track_parts[key]

    def power_spectra(self, speed=None, *, offsets=None, irregularity=None, x=0.0, pass_by_time=None):
        """Power spectra of the pass-by (:func:`tgvkit.spectra.power_spectra`, seed 000 output 4)."""
        c, extra = self._speed(speed)
        irr = self.irregularity if irregularity is None else irregularity
        if irr is None:
            raise ValueError("power_spectra needs an irregularity: give it to the Scenario or to this call")
        ys = self.offsets if offsets is None else _validate.array("Scenario.offsets", offsets)
        # the spectra for a unit irregularity do not depend on the irregularity: kept per speed, offsets and x
        key = (c, tuple(np.asarray(ys, dtype=float).tolist()), float(x))
        fe = np.sort(self.excitation_frequencies)
        if key not in self._unit_spectra:
            both = np.concatenate([self.frequencies, -self.frequencies])
            tables = self._tables_for(extra)
            forces, receptance = self._track_part(c, both, tables)
            self._unit_spectra[key] = spectra.displacement_spectra(
                self.train, self.track, self.ground, c, np.concatenate([[0.0], fe]), both, ys, x=x,
                depth=self.depth, amplitude=1.0, table=tables, forces=forces, receptance=receptance)
        return spectra.power_spectra(self.train, self.track, self.ground, c, self.frequencies, ys, irregularity=irr,
                                     excitation_frequency=fe, x=x, depth=self.depth, pass_by_time=pass_by_time,
                                     unit_spectra=self._unit_spectra[key])

    def with_changes(self, **changes) -> Scenario:
        """A new scenario with some inputs changed (``speeds=...``, ``track=...``); a scenario with the
        same ground keeps this one's ground tables."""
        data = dict(train=self.train, track=self.track, ground=self.ground, speeds=self.speeds,
                    frequencies=self.frequencies, excitation_frequencies=self.excitation_frequencies,
                    offsets=self.offsets, depth=self.depth, irregularity=self.irregularity)
        unknown = set(changes) - set(data)
        if unknown:
            raise ValueError(f"Scenario.with_changes: unknown inputs {sorted(unknown)}")
        data.update(changes)
        new = Scenario(data.pop("train"), data.pop("track"), data.pop("ground"), **data)
        if new.ground == self.ground and new.track.half_width == self.track.half_width:
            # a table depends on the ground (and its depth) only; the coverage is checked at every call
            new._tables, new._ranges, new.table_builds = dict(self._tables), dict(self._ranges), self.table_builds
        return new

