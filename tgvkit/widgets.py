"""Interactive explorers for Jupyter (ipywidgets): sliders that redraw a figure of tgvkit results.

Imported on demand (``tg.widgets``), so that ``import tgvkit`` needs no
notebook. Each explorer is an object: :meth:`update` computes the data of a
set of parameter values (usable and testable without widgets, and timed in
``last_update_seconds``) and draws its figure; :meth:`widget` builds the
sliders and an output area that redraws the figure when a slider is released
(``continuous_update=False``). What an explorer shows can be kept: after an
update, ``explorer.values`` holds the parameter values (a dict),
``explorer.data`` the data behind the figure (an ``xarray.Dataset`` with units
and long names), ``explorer.figure`` the matplotlib figure, and
``explorer.savefig(path)`` writes it (:func:`tgvkit.plotting.save`, 150 dpi).

- :class:`TrackExplorer` (a): speed and track stiffness (pad, ballast)
  against the rail deflection under a moving axle load and the ground
  displacement at an offset; the ground table is built once, on the first
  update, for every speed of the slider (1-2 s), and the ground transfer
  of a speed's wavenumber rows, which does not depend on the stiffnesses,
  is kept per speed: the first visit of a speed costs it (0.1-1 s), a
  stiffness change at a visited speed only the strip integrals and the
  track solve (0.07-0.4 s; a soft track near the critical speeds takes a
  finer step and its own transfer, 0.5-0.8 s), with a status line saying
  when a transfer is computed; the rail and the ground come from one
  evaluation of the track's wavenumber rows.
- :class:`VehicleExplorer` (b): a vehicle or a train from the database (a
  drop-down list of :func:`tgvkit.database.vehicles` and
  :func:`tgvkit.database.trains`) and the speed against the wheel-rail forces
  (per unit irregularity and with a rail irregularity spectrum) and the
  ground's vibration spectrum at an offset, from :class:`tgvkit.Scenario`
  objects prepared per speed for what is shown (:meth:`~tgvkit.Scenario.prepare`:
  the ground table of the first speed, widened; the rail deflections at every
  vehicle's wheelset separations, or at a train's; the transfer), with a
  status line in the widget while a preparation runs; a vehicle change at a
  prepared speed costs that vehicle's solve and spectra
  (:meth:`~tgvkit.Scenario.with_changes`).
- :class:`SoilExplorer` (c): the top layer's Young's modulus and thickness
  against the ground's dispersion curves, the free track's, and the critical
  speed (Mezher's crossing definition, milliseconds; the coupled one on
  request). A soil change is a new ground: its cost is that of the dispersion
  solve, tens of milliseconds.
"""

from __future__ import annotations

import dataclasses
import json
import time
import warnings

import numpy as np
import xarray as xr

from . import coupling as _coupling
from . import database, examples, plotting
from . import ground as _ground
from . import interaction as _interaction
from . import irregularity as _irregularity
from . import track as _track
from ._labels import to_plain
from .study import Scenario

__all__ = ["TrackExplorer", "VehicleExplorer", "SoilExplorer"]


@dataclasses.dataclass(frozen=True)
class _Choice:
    """A categorical parameter of an explorer: one of ``options`` (strings), shown as a drop-down list."""

    options: tuple
    default: str
    label: str

    def resolve(self, owner: str, name: str, value) -> str:
        """The option ``value`` stands for (exact, else in any case and spacing); ValueError listing them."""
        if isinstance(value, str):
            if value in self.options:
                return value
            key = " ".join(value.split()).casefold()
            found = [o for o in self.options if " ".join(o.split()).casefold() == key]
            if found:
                return found[0]
        raise ValueError(f"{owner}.update: unknown {name} {value!r}; known: {', '.join(map(repr, self.options))}")


class _Explorer:
    """Common parts: the parameters, the last data, the widget.

    ``parameters`` maps a name to ``(low, high, step, default, label)`` for a number (a slider) or to a
    :class:`_Choice` for a category (a drop-down list); a subclass may set it per instance before calling
    ``super().__init__()`` (the vehicle names come from the database).
    """

    parameters: dict = {}

    def __init__(self):
        self.values = {
            name: spec.default if isinstance(spec, _Choice) else spec[3] for name, spec in self.parameters.items()
        }
        self.data = None
        self.last_update_seconds = float("nan")
        self.sliders = {}  # the controls by parameter name: sliders and drop-down lists
        self.output = None
        self.figure = None

    def _checked(self, name, value):
        spec = self.parameters[name]
        owner = type(self).__name__
        if isinstance(spec, _Choice):
            return spec.resolve(owner, name, value)
        low, high = spec[:2]
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{owner}.update: {name} must be a number in [{low:g}, {high:g}]; got {value!r}") from None
        if not low <= number <= high:
            raise ValueError(f"{owner}.update: {name} must lie in [{low:g}, {high:g}]; got {value!r}")
        return number

    def update(self, **values):
        """Compute the data for these parameter values (the others kept) and draw the figure; returns the data
        (an ``xarray.Dataset``, also ``self.data``; the figure is ``self.figure``).

        ``last_update_seconds`` is the computation's time, without the drawing.
        """
        import matplotlib.pyplot as plt

        unknown = set(values) - set(self.parameters)
        if unknown:
            raise ValueError(
                f"{type(self).__name__}.update: unknown parameters {sorted(unknown)}; known: {sorted(self.parameters)}"
            )
        checked = {name: self._checked(name, value) for name, value in values.items()}
        self.values.update(checked)
        t0 = time.perf_counter()
        data = self._compute(**self.values)
        self.last_update_seconds = time.perf_counter() - t0
        data.attrs.update({f"explorer_{k}": v for k, v in self.values.items()})
        self.data = data
        self.figure = self._draw(self.data)
        plotting.limit_log_axes(self.figure)
        plt.close(self.figure)  # kept here, shown where asked (the widget's output, display(), a cell's value)
        return self.data

    def savefig(self, path, **kw):
        """Write the figure of the last update (the defaults' first, if none yet) to ``path``: keywords as
        :func:`tgvkit.plotting.save` (150 dpi or more); returns the path."""
        if self.figure is None:
            self.update()
        return plotting.save(self.figure, path, **kw)

    def widget(self):
        """The controls and the figure (an ``ipywidgets.VBox``); moving a slider (or choosing in a drop-down
        list) recomputes and redraws."""
        import ipywidgets as w
        from IPython.display import display

        self.output = w.Output()
        self.status = w.Label(value="")
        for name, spec in self.parameters.items():
            if isinstance(spec, _Choice):
                control = w.Dropdown(
                    options=list(spec.options),
                    value=self.values[name],
                    description=spec.label,
                    style={"description_width": "initial"},
                    layout=w.Layout(width="480px"),
                )
            else:
                low, high, step, _, label = spec
                control = w.FloatSlider(
                    value=self.values[name],
                    min=low,
                    max=high,
                    step=step,
                    description=label,
                    continuous_update=False,
                    readout_format=".3g",
                    style={"description_width": "initial"},
                    layout=w.Layout(width="480px"),
                )
            control.observe(self._on_change, names="value")
            self.sliders[name] = control

        def draw():
            with self.output:
                self.output.clear_output(wait=True)
                display(self.figure)

        self._draw_now = draw
        self._announce({})
        self.update()
        self.status.value = f"updated in {self.last_update_seconds:.2f} s"
        draw()
        return w.VBox([*self.sliders.values(), self.status, self.output])

    def pending(self, **values):
        """The text the status line shows while an update to these values runs when it costs more than the
        usual update (a preparation, a new ground), else None."""
        return None

    def _announce(self, changed):
        """Show in the status line what the update to ``changed`` will do (and, when long, its cost)."""
        values = dict(self.values)
        values.update({name: self._checked(name, value) for name, value in changed.items()})
        self.status.value = self.pending(**values) or "computing ..."

    def _on_change(self, change):
        name = next(n for n, s in self.sliders.items() if s is change["owner"])
        self._announce({name: change["new"]})
        self.update(**{name: change["new"]})
        self.status.value = f"updated in {self.last_update_seconds:.2f} s"
        self._draw_now()


class TrackExplorer(_Explorer):
    """Speed, pad and ballast stiffness against the rail deflection and the ground's response at an offset.

    Parameters
    ----------
    track, ground : optional
        Default: the track and ground of [TGV] (``tg.examples``).
    offset : float
        Distance of the ground point from the track's centre line [m].
    x : array_like, optional
        Positions along the track relative to the load [m] (default -30 ... 30 m every 0.25 m).

    cache_transfer : bool
        Keep the ground transfer per speed (default); False computes it at
        every update (the plain :func:`tgvkit.track.wavenumber_ground_response`,
        for checks).

    Notes
    -----
    The ground table covers the slider's speeds (5 ... 150 m/s every 5 m/s)
    and the transfer to the ground, for the extent of ``x``, for the
    explorer's track and the stiffest of the sliders. An update takes the
    explorer's grid (:meth:`grid`: the grid of :func:`tgvkit.track.moving_load`
    and :func:`tgvkit.track.ground_response` for the changed track, speed and
    extent, :func:`tgvkit.track.default_wavenumbers`, with its step put on a
    ladder so that the tracks of one speed share their rows), solves the
    track on it once (:func:`tgvkit.track.wavenumber_ground_response`) and
    sums both the rail deflection and the ground displacement from those
    rows, for one track solve instead of two.

    The ground transfer of the rows (:func:`tgvkit.coupling.ground_transfer`,
    the larger part of an update above 40 m/s) depends on the ground, the
    speed and the track's width, not on the pad or the ballast: it is kept
    per speed (and step) and passed as ``transfer=``, with the same numbers
    as computing it (the tests check it to 1e-12). Its rows are computed at
    the first visit of a speed, and again where a stiffness change needs
    rows not kept: a stiffer track's grid reaches farther (only the new rows,
    a tenth of a second), a soft track near the critical speeds takes a finer
    step (a new set, 0.5-0.8 s). The status line of the widget says so, with
    the rows and an estimate (:meth:`pending` gives the text). Measured on
    this 2-core machine (shared, so ranges): the first update (table and the
    transfer at 40 m/s) 0.9-2.1 s; the first visit of a speed 0.13-0.2 s at
    20 m/s, 0.56-1.0 s at 60-140 m/s; a stiffness change at a visited speed
    0.07-0.18 s with its rows kept, 0.19-0.40 s with a stiffer track's new
    rows, 0.47-0.81 s with a soft track's finer step.
    """

    parameters = {
        "speed": (5.0, 150.0, 5.0, 40.0, "speed [m/s]"),
        "pad_stiffness": (5e7, 3e9, 5e7, 3.5e8, "pad stiffness [N/m2]"),
        "ballast_stiffness": (5e7, 3e9, 5e7, 3.15e8, "ballast stiffness [N/m2]"),
    }

    #: the steps of the wavenumber grids: the extent's step times 2^(-level/STEP_LEVELS), the largest one at or
    #: below the step :func:`tgvkit.track.default_wavenumbers` takes for the track, so that the tracks whose
    #: steps fall on one level share their rows (and the kept transfer)
    STEP_LEVELS = 4

    def __init__(self, track=None, ground=None, *, offset: float = 10.0, x=None, cache_transfer: bool = True):
        self.track = examples.seed000_track() if track is None else track
        self.ground = examples.seed000_ground() if ground is None else ground
        self.offset = float(offset)
        # every 0.25 m: the rail's deflection peaks over about a metre
        self.x = np.linspace(-30.0, 30.0, 241) if x is None else np.asarray(x, dtype=float)
        self.cache_transfer = bool(cache_transfer)
        super().__init__()
        for name in ("pad_stiffness", "ballast_stiffness"):
            self.values[name] = float(getattr(self.track, name))
        self._table = None
        self._extent = max(float(np.abs(self.x).max()), 1.0)
        # the step of the extent (that of a load far below the critical speeds), the top of the ladder
        self._base_step = float(
            _track.default_wavenumbers(self.track, self.ground, 0.0, 0.0, x_extent=self._extent)[1][-1]
        )
        self._transfers = {}  # (speed, level) -> {"n": regular cells each side, "u", "v", "w": all the rows}
        self.transfer_rows_computed = 0  # rows of ground transfer computed so far (the tests read it)
        self._seconds_per_row = {}  # speed -> the last transfer's cost per row [s]

    def grid(self, track, speed):
        """The explorer's wavenumber grid for ``track`` at ``speed``: ``(beta, weights, level, n)``.

        :func:`tgvkit.track.default_wavenumbers`'s grid (the same reach, graded cells next to 0), on the
        ladder's step at or below its step (the same grid where the track's step is the extent's: away from
        the critical speeds); ``n`` regular cells each side. The grids of one level at one speed are nested
        (a stiffer track's reaches farther), so one transfer of their rows serves every stiffness.
        """
        beta0, w0 = _track.default_wavenumbers(track, self.ground, speed, 0.0, x_extent=self._extent)
        step, top = float(w0[-1]), float(beta0[-1] + w0[-1] / 2)
        level = max(0, int(np.ceil(self.STEP_LEVELS * np.log2(self._base_step / step) - 1e-9)))
        s = self._base_step * 2.0 ** (-level / self.STEP_LEVELS)
        n = max(int(np.ceil(top / s - 1e-9)), 2)
        beta, weights = _track.midpoint_grid(s, n, graded_cells=_track.GRADED_CELLS)
        return beta, weights, level, n

    def _ground_transfer(self, beta, speed):
        t0 = time.perf_counter()
        out = _coupling.ground_transfer(
            self.ground,
            beta,
            -beta * speed,
            [self.offset],
            half_width=self.track.half_width,
            load=_track.strip_load(self.track),
            table=self._table,
        )
        if beta.size >= 1000:  # the estimate of the next transfer's cost in the status line, per speed
            self._seconds_per_row[speed] = (time.perf_counter() - t0) / beta.size
        self.transfer_rows_computed += beta.size
        return out

    def _transfer(self, speed, level, n, beta):
        """The ground transfer of every row of the grid (``n`` regular cells each side), kept per speed and
        level; a grid reaching farther than the kept one computes only its new rows."""
        kept = self._transfers.get((speed, level))
        if kept is None:
            kept = self._transfers[(speed, level)] = {"n": n, **self._ground_transfer(beta, speed)}
        elif n > kept["n"]:
            new = beta[beta.size - (n - kept["n"]) :]  # the new cells on the positive side; the same below 0
            both = np.concatenate([-new[::-1], new])
            part = self._ground_transfer(both, speed)
            m = new.size
            for name in ("u", "v", "w"):
                kept[name] = np.concatenate([part[name][:m], kept[name], part[name][m:]])
            kept["n"] = n
        drop = kept["n"] - n
        return {name: kept[name][drop : kept[name].shape[0] - drop] for name in ("u", "v", "w")}

    def _new_rows(self, speed, pad_stiffness, ballast_stiffness):
        """How many rows of ground transfer the update to these values will compute (0: all kept)."""
        if not self.cache_transfer:
            return 0
        track = dataclasses.replace(self.track, pad_stiffness=pad_stiffness, ballast_stiffness=ballast_stiffness)
        beta, _, level, n = self.grid(track, speed)
        kept = self._transfers.get((speed, level))
        return beta.size if kept is None else 2 * max(n - kept["n"], 0)

    def _rate(self, speed):
        """The cost of a row of ground transfer at ``speed`` [s]: that measured at the nearest speed, else
        1.5e-4 s (measured above 40 m/s on a 2-core machine; a third of it at 20 m/s)."""
        if not self._seconds_per_row:
            return 1.5e-4
        return self._seconds_per_row[min(self._seconds_per_row, key=lambda c: abs(c - speed))]

    def pending(self, speed, pad_stiffness, ballast_stiffness):
        """What the update to these values will cost beyond the track solve, or None: the table (the first
        update) or the ground transfer of rows not kept yet (a speed not visited, a softer track near the
        critical speeds, a stiffer track's farther rows), with an estimate from the transfers so far."""
        rows = self._new_rows(speed, pad_stiffness, ballast_stiffness)
        if self._table is None:
            return (
                f"building the ground table for every speed of the slider, then {rows} rows of ground "
                f"transfer at {speed:g} m/s (about 2 s) ..."
            )
        if rows == 0:
            return None
        return (
            f"computing the ground transfer of {rows} new rows at {speed:g} m/s "
            f"(about {max(self._rate(speed) * rows, 0.1):.1f} s) ..."
        )

    def _compute(self, speed, pad_stiffness, ballast_stiffness):
        if self._table is None:  # once: a table covering every speed of the slider, the stiffest track's too
            low, high, step = self.parameters["speed"][:3]
            speeds = np.arange(low, high + step / 2, step)
            stiffest = dataclasses.replace(
                self.track,
                pad_stiffness=self.parameters["pad_stiffness"][1],
                ballast_stiffness=self.parameters["ballast_stiffness"][1],
            )
            ranges = [
                r
                for t in (self.track, stiffest)
                for r in _track.table_coverage(t, self.ground, speeds, x_extent=self._extent, transfer=True)
            ]
            self._table = _coupling.table_for(self.ground, *ranges)
        track = dataclasses.replace(self.track, pad_stiffness=pad_stiffness, ballast_stiffness=ballast_stiffness)
        # the rows of moving_load and ground_response at once: the track part is solved once for both; the
        # ground transfer does not depend on the stiffnesses and is kept per speed
        beta, weights, level, n = self.grid(track, speed)
        transfer = self._transfer(speed, level, n, beta) if self.cache_transfer else None
        rows = _track.wavenumber_ground_response(
            track,
            self.ground,
            beta,
            -beta * speed,
            [self.offset],
            table=self._table,
            surface_table=self._table,
            transfer=transfer,
        )
        # Re sum_j v_j exp(i beta_j x) dbeta_j / 2 pi by real products (numpy's complex exp costs more)
        arg = np.outer(self.x, beta)
        cos, sin = np.cos(arg) * (weights / (2 * np.pi)), np.sin(arg) * (weights / (2 * np.pi))

        def real_part(v):
            return cos @ v.real - sin @ v.imag

        per_load = "per unit load (down)"
        return xr.Dataset(
            {
                "rail": ("x", real_part(rows["rail"]), {"units": "m N-1", "long_name": f"rail deflection {per_load}"}),
                "ground": (
                    "x",
                    real_part(rows["w"][:, 0] * rows["ground_force"]),
                    {"units": "m N-1", "long_name": f"ground displacement at {self.offset:g} m {per_load}"},
                ),
                "speed": ((), speed, {"units": "m s-1", "long_name": "load speed"}),
                "offset": ((), self.offset, {"units": "m", "long_name": "distance of the ground point from the track"}),
                "rows": ((), beta.size, {"units": "1", "long_name": "wavenumber rows of the update"}),
            },
            coords={"x": ("x", self.x, {"units": "m", "long_name": "x relative to the load (moving frame)"})},
        )

    def _draw(self, data):
        fig, (a, b) = plotting.figure(2, 1, width=7.0, height=5.0, sharex=True)
        a.plot(data["x"], data["rail"] * 1e9)
        a.set_ylabel("rail deflection [1e-9 m/N]")
        a.invert_yaxis()
        b.plot(data["x"], data["ground"] * 1e9, color="C1")
        b.set_ylabel(f"ground w at {float(data['offset']):g} m [1e-9 m/N]")
        b.set_xlabel("x relative to the load [m]")
        b.invert_yaxis()
        a.set_title(
            f"unit load moving at {float(data['speed']):g} m/s, pad {self.values['pad_stiffness']:.3g} N/m2, "
            f"ballast {self.values['ballast_stiffness']:.3g} N/m2",
            fontsize=9,
        )
        fig.tight_layout()
        return fig


def _names():
    """The database's vehicles, then its trains (consists), in the database's order."""
    vehicles = tuple(database.vehicles()["name"])
    return vehicles + tuple(n for n in database.trains()["name"] if n not in vehicles)


def _is_train(name):
    return name in set(database.trains()["name"]) and name not in set(database.vehicles()["name"])


class VehicleExplorer(_Explorer):
    """A vehicle or a train of the database, and the speed, against wheel-rail forces and ground spectra.

    The drop-down list holds the database's vehicles (:func:`tgvkit.database.vehicles`), each as a
    one-vehicle train, then its trains (:func:`tgvkit.database.trains`, the consists: Thalys, TGV Atlantique,
    ...).

    What an update prepares is what it shows. The first update builds one :class:`tgvkit.Scenario`
    (``explorer.base``) for the vehicles: the track, the ground, the frequencies, the offset and the
    irregularity, with the vehicle of the list whose wheelsets are the farthest apart, and the ground table
    of the speed shown (its coverage, :meth:`tgvkit.Scenario.table`, widened by :data:`TABLE_MARGIN` so that
    the other speeds of the slider seldom need more; a speed that does extends it, once). The first update of
    a vehicle at a speed prepares that speed for every vehicle of the list,
    ``base.prepare(trains=<the vehicles>, speeds=[speed], power_spectra=False)``: the table's coverage at
    that speed, the rail deflections at the union of the vehicles' wheelset separations (one set of
    wavenumber grids serves them all, so that the union costs little more than one vehicle) and the transfer
    of the Doppler rows to the offset. A vehicle change at a prepared speed is then
    ``base.with_changes(train=vehicle, speeds=[speed])`` (kept per vehicle and speed; the scenario shown is
    ``explorer.scenario``), which finds the prepared deflections and transfer and costs only that vehicle's
    solve and its spectra. A train has a scenario of its own (on the vehicles' table, extended once for its
    longer wheelset separations), prepared at each speed for its wheelsets alone. The widget's status line
    says what an update prepares while it runs (``explorer.pending`` gives that text before an update);
    ``last_update_seconds`` says how long each update took and ``preparation_seconds`` how long each
    preparation did.

    The figure: (i) the dynamic wheel-rail force per unit irregularity
    amplitude [N m-1] (root mean square over the wheelsets of the vehicle or the train) against the
    excitation frequency, (ii) the force PSD with the irregularity spectrum,
    ``|P|^2 S(f)`` [N2 Hz-1] with ``S`` :func:`tgvkit.irregularity.time_psd`
    at the speed, and (iii) the PSD of the vertical ground velocity at the
    offset during the pass-by [m2 s-2 Hz-1] (:func:`tgvkit.spectra.power_spectra`:
    the quasi-static axle loads and the irregularity).

    Parameters
    ----------
    vehicle : str, optional
        The first vehicle or train shown (a name of the list; default the Mk3 coach, or the list's first).
    track, ground : optional
        Default: the track and ground of [TGV] (``tg.examples``).
    speed : float
        The first speed [m s-1], on the slider (10 ... 100 m/s, every 5 m/s).
    offset : float
        Distance of the ground point from the track's centre line [m].
    irregularity : dict, optional
        ``{"model": ..., **parameters}`` of :func:`tgvkit.irregularity.psd`
        (default ``{"model": "fra", "roughness": "low"}``).
    excitation_frequencies, frequencies : array_like, optional
        Excitation frequencies of the irregularity and spectral frequencies
        of the ground spectrum [Hz]. Defaults, coarse enough for an explorer:
        40 excitation frequencies every 2 Hz from 2 to 80 Hz, and 60 spectral
        frequencies evenly spaced from 2 to 80 Hz (a study would take
        :func:`tgvkit.spectra.excitation_set` and 1 ... 100 Hz, as
        :class:`tgvkit.Scenario` does).
    pass_by_time : float
        The pass-by time [s] of the ground PSD for a single wheelset (the
        quarter cars have no wheelset span); a vehicle's or a train's is its span over the speed.
    vehicles : sequence of str, optional
        The names of the list: vehicles and trains of the database (default: all of them).

    Notes
    -----
    ``benchmarks/explorer.py`` times the first update, a new speed, a vehicle change, a train's first update
    and a new speed for a train.
    """

    #: the factor by which the first table's wavenumber range (both ends) and phase velocity reach exceed the
    #: coverage of the first speed shown: the other speeds' coverage differs by up to about 2.5 (the Doppler
    #: rows nearest beta = 0 move with the speed), and a rebuild costs more than the wider table
    TABLE_MARGIN = 3.0

    def __init__(
        self,
        vehicle: str | None = None,
        track=None,
        ground=None,
        *,
        speed: float = 25.0,
        offset: float = 10.0,
        irregularity=None,
        excitation_frequencies=None,
        frequencies=None,
        pass_by_time: float = 1.0,
        vehicles=None,
    ):
        known = _names()
        names = known if vehicles is None else tuple(str(v) for v in vehicles)
        if not names:
            raise ValueError("VehicleExplorer needs at least one vehicle name")
        catalogue = _Choice(known, known[0], "vehicle")
        names = tuple(catalogue.resolve("VehicleExplorer", "vehicle", n) for n in names)
        low, high, step = 10.0, 100.0, 5.0
        self.parameters = {
            "vehicle": _Choice(names, names[0], "vehicle"),
            "speed": (low, high, step, 25.0, "speed [m/s]"),
        }
        super().__init__()
        if vehicle is None:
            vehicle = "Mk3 coach" if "Mk3 coach" in names else names[0]
        self.values.update(vehicle=self._checked("vehicle", vehicle), speed=self._checked("speed", speed))
        self.track = examples.seed000_track() if track is None else track
        self.ground = examples.seed000_ground() if ground is None else ground
        self.offset = float(offset)
        self.irregularity = dict(irregularity or {"model": "fra", "roughness": "low"})
        self.pass_by_time = float(pass_by_time)
        fe = np.linspace(2.0, 80.0, 40) if excitation_frequencies is None else excitation_frequencies
        f = np.linspace(2.0, 80.0, 60) if frequencies is None else frequencies
        self._settings = dict(
            frequencies=f,
            excitation_frequencies=fe,
            offsets=[self.offset],
            irregularity=self.irregularity,
        )
        self._trains = frozenset(n for n in names if _is_train(n))
        self._vehicles = {}  # name -> Vehicle (a one-vehicle train in the scenarios) or Train, read on demand
        self.base = None  # the vehicles' scenario: its table, deflections and transfers serve every vehicle
        self.train_bases = {}  # a train's name -> its scenario (on the vehicles' table)
        self.scenario = None  # the scenario of the vehicle or train shown
        self._scenarios = {}  # (vehicle, speed) -> scenario, on the base's shared store
        self.prepared = []  # (what, speed) prepared, in order: what is "vehicles" or a train's name
        self.preparation_seconds = []  # how long each preparation took (the first one includes the table)

    @property
    def prepared_speeds(self):
        """The speeds prepared for the vehicles, in order."""
        return [c for what, c in self.prepared if what == "vehicles"]

    def _vehicle(self, name):
        if name not in self._vehicles:
            self._vehicles[name] = database.train(name) if name in self._trains else database.vehicle(name)
        return self._vehicles[name]

    def _group(self, vehicle):
        """What a preparation for ``vehicle`` covers: ``"vehicles"`` (all of the list's) or the train's name."""
        return vehicle if vehicle in self._trains else "vehicles"

    def _estimate(self, group):
        """The expected cost of one more preparation [s]: the last one's of the same kind, else a guess."""
        same = [
            t
            for (what, _), t in zip(self.prepared, self.preparation_seconds)
            if (what == "vehicles") == (group == "vehicles")
        ]
        if same:
            return same[-1]
        # before any: the default grids' costs on the project's 2-core machine, idle (benchmarks/explorer.py: a
        # speed for the vehicles 3.0-3.8 s, for the Thalys set 6.6-7.1 s)
        return 7.0 if group != "vehicles" else 3.0

    def pending(self, vehicle, speed):
        """The text of the preparation the update to these values will run, or None (a prepared speed)."""
        group = self._group(vehicle)
        if (group, speed) in self.prepared:
            return None
        what = "building the ground table and preparing" if self.base is None else "preparing"
        if group == "vehicles":
            names = [n for n in self.parameters["vehicle"].options if n not in self._trains]
            whom = f"{len(names)} vehicle{'s' if len(names) > 1 else ''}"
        else:
            whom = f"the train {vehicle} ({self._vehicle(vehicle).number_of_wheelsets} wheelsets)"
        return f"{what} {speed:g} m/s for {whom} (about {self._estimate(group):.0f} s) ..."

    def _first_table(self, speed):
        """The vehicles' scenario and its ground table: the coverage at ``speed``, widened (:data:`TABLE_MARGIN`)."""
        names = [n for n in self.parameters["vehicle"].options if n not in self._trains]
        # the vehicle whose wheelsets are farthest apart: its table's coverage holds every other one's
        span = {n: float(np.abs(_interaction.separations(self._vehicle(n))).max()) for n in names}
        widest = max(names, key=span.get) if names else self.values["vehicle"]
        self.base = Scenario(self._vehicle(widest), self.track, self.ground, speeds=[speed], **self._settings)
        if self.ground is None:
            return
        needed = self.base._needed([speed], 0.0)
        m = self.TABLE_MARGIN
        wide = (min(r[0] for r in needed) / m, max(r[1] for r in needed) * m, max(r[2] for r in needed) * m)
        self.base._ensure(0.0, [wide])
        self.base._covered.add((0.0, float(speed)))

    def _prepare(self, vehicle, speed):
        """``speed`` prepared for every vehicle of the list, or for the train ``vehicle``."""
        group = self._group(vehicle)
        t0 = time.perf_counter()
        if self.base is None:
            self._first_table(speed)
        if group == "vehicles":
            names = [n for n in self.parameters["vehicle"].options if n not in self._trains]
            self.base.prepare(trains=[self._vehicle(n) for n in names], speeds=[speed], power_spectra=False)
        else:
            if group not in self.train_bases:
                # its own store (its deflections on the grids of its longer separations), the vehicles' table
                base = Scenario(self._vehicle(vehicle), self.track, self.ground, speeds=[speed], **self._settings)
                base._tables, base._ranges = dict(self.base._tables), dict(self.base._ranges)
                base.table_builds = self.base.table_builds
                self.train_bases[group] = base
            train_base = self.train_bases[group]
            train_base.prepare(speeds=[speed], power_spectra=False)
            have, got = self.base._ranges.get(0.0), train_base._ranges.get(0.0)
            if have is not None and got is not None and got[0] <= have[0] and got[1] >= have[1] and got[2] >= have[2]:
                # a table extended for the train holds the vehicles' (the nodes lie on one lattice per ground,
                # so that the vehicles' values are the same): the next train starts from it
                self.base._tables[0.0], self.base._ranges[0.0] = train_base._tables[0.0], got
        self.prepared.append((group, speed))
        self.preparation_seconds.append(time.perf_counter() - t0)

    def _compute(self, vehicle, speed):
        group = self._group(vehicle)
        if (group, speed) not in self.prepared:
            self._prepare(vehicle, speed)
        key = (vehicle, speed)
        if key not in self._scenarios:
            # this vehicle at this speed alone, on the base's table and its shared deflections and transfers; a
            # train's own scenario at every speed
            self._scenarios[key] = (
                self.base.with_changes(train=self._vehicle(vehicle), speeds=[speed])
                if group == "vehicles"
                else self.train_bases[group]
            )
        self.scenario = s = self._scenarios[key]
        forces = s.wheel_rail_forces(speed)
        single = s.train.number_of_wheelsets == 1
        spectra = s.power_spectra(speed, pass_by_time=self.pass_by_time if single else None)
        fe = forces["excitation_frequency"].values
        magnitude = np.abs(forces.values)
        rms = np.sqrt(np.mean(magnitude**2, axis=1))
        model = self.irregularity["model"]
        params = {k: v for k, v in self.irregularity.items() if k != "model"}
        psd = _irregularity.time_psd(model, fe, speed, **params).values
        exc = {"units": "Hz", "long_name": "excitation frequency of the irregularity"}
        return xr.Dataset(
            {
                "force_per_irregularity": (
                    ("excitation_frequency", "wheelset"),
                    magnitude,
                    {"units": "N m-1", "long_name": "|wheel-rail force| per unit irregularity"},
                ),
                "force_rms": (
                    "excitation_frequency",
                    rms,
                    {"units": "N m-1", "long_name": "rms over the wheelsets of the force per unit irregularity"},
                ),
                "force_psd": (
                    "excitation_frequency",
                    rms**2 * psd,  # the mean over the wheelsets of |P|^2 S
                    {"units": "N2 Hz-1", "long_name": "wheel-rail force PSD (mean over the wheelsets)"},
                ),
                "irregularity_psd": (
                    "excitation_frequency",
                    psd,
                    {"units": "m2 Hz-1", "long_name": f"rail irregularity PSD {self.irregularity}"},
                ),
                "ground_velocity_psd": (
                    "frequency",
                    spectra["w_velocity_psd"].sel(offset=self.offset).values,
                    {
                        "units": "m2 s-2 Hz-1",
                        "long_name": f"vertical ground velocity PSD at {self.offset:g} m during the pass-by",
                    },
                ),
                "vehicle": ((), vehicle, {"long_name": "vehicle or train of the database"}),
                "train": ((), group != "vehicles", {"long_name": "whether it is a train (a consist)"}),
                "speed": ((), speed, {"units": "m s-1", "long_name": "train speed"}),
                "offset": ((), self.offset, {"units": "m", "long_name": "distance of the ground point from the track"}),
                "pass_by_time": ((), float(spectra.attrs["pass_by_time"]), {"units": "s", "long_name": "pass-by time"}),
                "wheelsets": (
                    (),
                    int(magnitude.shape[1]),
                    {"units": "1", "long_name": "wheelsets of the vehicle or train"},
                ),
                "table_builds": ((), s.table_builds, {"units": "1", "long_name": "ground tables built so far"}),
            },
            coords={
                "excitation_frequency": ("excitation_frequency", fe, exc),
                "wheelset": ("wheelset", forces["wheelset"].values, {"long_name": "wheelset"}),
                "frequency": ("frequency", spectra["frequency"].values, {"units": "Hz", "long_name": "frequency"}),
            },
        )

    def _draw(self, data):
        fig, (a, b, c) = plotting.figure(3, 1, width=7.0, height=8.0)
        fe = data["excitation_frequency"]
        a.semilogy(fe, data["force_rms"])
        a.set_ylabel("|P| per unit irregularity [N/m]")
        a.set_xlabel("excitation frequency [Hz]")
        a.set_title(
            f"{'the train ' if bool(data['train']) else ''}{data['vehicle'].item()} at {float(data['speed']):g} m/s "
            f"(rms over {int(data['wheelsets'])} wheelsets)",
            fontsize=10,
        )
        b.semilogy(fe, data["force_psd"], color="C2")
        b.set_ylabel("force PSD [N2/Hz]")
        b.set_xlabel("excitation frequency [Hz]")
        b.set_title(f"with the irregularity {self.irregularity}", fontsize=9)
        c.semilogy(data["frequency"], data["ground_velocity_psd"], color="C1")
        c.set_ylabel(f"ground velocity PSD at {float(data['offset']):g} m [(m/s)2/Hz]")
        c.set_xlabel("frequency [Hz]")
        # a fixed layout: tight_layout measured every label's extent at each update (a quarter of a second)
        fig.subplots_adjust(left=0.14, right=0.97, bottom=0.07, top=0.95, hspace=0.6)
        return fig


class SoilExplorer(_Explorer):
    """The top layer's modulus and thickness against dispersion curves and the critical speed.

    Parameters
    ----------
    track, ground : optional
        Default: the track and ground of [TGV]; the top layer of ``ground`` is the one the sliders change.
    frequency : array_like, optional
        Frequencies of the dispersion curves [Hz] (default 1 ... 60 Hz, 40 points).
    coupled : bool
        Also the coupled critical speed (the largest rail deflection; about a second per update).
    """

    parameters = {
        "youngs_modulus": (5e6, 500e6, 5e6, 30e6, "top layer E [Pa]"),
        "thickness": (0.5, 10.0, 0.5, 2.0, "top layer thickness [m]"),
    }

    def __init__(self, track=None, ground=None, *, frequency=None, coupled: bool = False):
        self.track = examples.seed000_track() if track is None else track
        self.ground = examples.seed000_ground() if ground is None else ground
        if not self.ground.layers:
            raise ValueError("SoilExplorer needs a ground with a top layer")
        self.frequency = np.linspace(1.0, 60.0, 40) if frequency is None else np.asarray(frequency, dtype=float)
        self.coupled = bool(coupled)
        super().__init__()
        top = self.ground.layers[0]
        self.values.update(youngs_modulus=float(top.youngs_modulus), thickness=float(top.thickness))

    def _compute(self, youngs_modulus, thickness):
        top = dataclasses.replace(self.ground.layers[0], youngs_modulus=youngs_modulus, thickness=thickness)
        ground = dataclasses.replace(self.ground, layers=(top,) + tuple(self.ground.layers[1:]))
        modes = _ground.dispersion(ground, self.frequency, modes=3)
        with warnings.catch_warnings():
            # no crossing in range is shown on the figure (NaN), not warned at every slider move
            warnings.simplefilter("ignore", _ground.GridWarning)
            crossing = _track.critical_speed(self.track, ground, definition="crossing")
        phase = modes["phase_velocity"]
        data = xr.Dataset(
            {
                "phase_velocity": (
                    ("frequency", "mode"),
                    phase.values,
                    {"units": "m s-1", "long_name": "phase velocity of the ground's surface-wave modes"},
                ),
                "critical_speed": (
                    (),
                    float(crossing["critical_speed"]),
                    {"units": "m s-1", "long_name": "critical speed (the crossing definition)"},
                ),
            },
            coords={
                "frequency": ("frequency", self.frequency, {"units": "Hz", "long_name": "frequency"}),
                "mode": ("mode", np.arange(phase.shape[1]), {"long_name": "mode"}),
            },
            attrs={"ground": json.dumps(to_plain(ground))},
        )
        if self.coupled:
            data["coupled_critical_speed"] = (
                (),
                float(_track.critical_speed(self.track, ground)["critical_speed"]),
                {"units": "m s-1", "long_name": "critical speed (the coupled track)"},
            )
        return data

    def _draw(self, data):
        fig, ax = plotting.figure(width=7.0, height=4.0)
        c = data["phase_velocity"].values
        for m in range(c.shape[1]):
            ax.plot(data["frequency"], c[:, m], label=f"mode {m}")
        critical = float(data["critical_speed"])
        top = f"top layer E = {self.values['youngs_modulus'] / 1e6:.3g} MPa, {self.values['thickness']:g} m thick"
        if np.isfinite(critical):
            ax.axhline(critical, color="k", ls="--", label=f"critical speed (crossing) {critical:.1f} m/s")
            ax.set_title(f"Ground dispersion: {top}", fontsize=10)
        else:
            ax.set_title(
                f"{top}: the free track meets no ground mode in 0.05-500 Hz (no crossing critical speed)", fontsize=9
            )
        if "coupled_critical_speed" in data:
            coupled = float(data["coupled_critical_speed"])
            ax.axhline(coupled, color="C3", ls=":", label=f"coupled {coupled:.1f} m/s")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("phase velocity [m/s]")
        ax.legend(fontsize=8)
        fig.tight_layout()
        return fig
