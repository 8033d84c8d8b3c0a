"""Interactive explorers for Jupyter (ipywidgets): sliders that redraw a figure of tgvkit results.

Imported on demand (``tg.widgets``), so that ``import tgvkit`` needs no
notebook. Each explorer is an object: :meth:`update` computes the data of a
set of parameter values (usable and testable without widgets, and timed in
``last_update_seconds``), :meth:`widget` builds the sliders and an output
area that redraws the figure when a slider is released
(``continuous_update=False``).

- :class:`TrackExplorer` (a): speed and track stiffness (pad, ballast)
  against the rail deflection under a moving axle load and the ground
  displacement at an offset; the ground table is built once, on the first
  update (a few seconds), and every update after it reuses it.
- :class:`SoilExplorer` (c): the top layer's Young's modulus and thickness
  against the ground's dispersion curves, the free track's, and the critical
  speed (Mezher's crossing definition, milliseconds; the coupled one on
  request). A soil change is a new ground: its cost is that of the dispersion
  solve, tens of milliseconds.
"""

from __future__ import annotations

import dataclasses
import time
import warnings

import numpy as np

from . import examples, ground as _ground, track as _track

__all__ = ["TrackExplorer", "SoilExplorer"]


class _Explorer:
    """Common parts: the parameters (name -> (low, high, step, default, label)), the last data, the widget."""

    parameters: dict = {}

    def __init__(self):
        self.values = {name: spec[3] for name, spec in self.parameters.items()}
        self.data = None
        self.last_update_seconds = float("nan")
        self.sliders = {}
        self.output = None
        self.figure = None

    def update(self, **values):
        """Compute the data for these parameter values (the others kept); returns the data dict."""
        unknown = set(values) - set(self.parameters)
        if unknown:
            raise ValueError(f"{type(self).__name__}.update: unknown parameters {sorted(unknown)}; known: "
                             f"{sorted(self.parameters)}")
        for name, value in values.items():
            low, high = self.parameters[name][:2]
            if not low <= float(value) <= high:
                raise ValueError(f"{type(self).__name__}.update: {name} must lie in [{low:g}, {high:g}]; got {value!r}")
        self.values.update({k: float(v) for k, v in values.items()})
        t0 = time.perf_counter()
        self.data = self._compute(**self.values)
        self.last_update_seconds = time.perf_counter() - t0
        return self.data

    def widget(self):
        """The sliders and the figure (an ``ipywidgets.VBox``); moving a slider recomputes and redraws."""
        import ipywidgets as w
        import matplotlib.pyplot as plt
        from IPython.display import display

        self.output = w.Output()
        self.status = w.Label(value="")
        for name, (low, high, step, default, label) in self.parameters.items():
            slider = w.FloatSlider(value=self.values[name], min=low, max=high, step=step, description=label,
                                   continuous_update=False, readout_format=".3g",
                                   style={"description_width": "initial"}, layout=w.Layout(width="480px"))
            slider.observe(self._on_change, names="value")
            self.sliders[name] = slider

        def draw():
            with self.output:
                self.output.clear_output(wait=True)
                self.figure = self._draw(self.data)
                display(self.figure)
                plt.close(self.figure)  # shown once, in the output; the object stays readable

        self._draw_now = draw
        self.status.value = "preparing ..."
        self.update()
        self.status.value = f"updated in {self.last_update_seconds:.2f} s"
        draw()
        return w.VBox([*self.sliders.values(), self.status, self.output])

    def _on_change(self, change):
        name = next(n for n, s in self.sliders.items() if s is change["owner"])
        self.status.value = "computing ..."
        self.update(**{name: change["new"]})
        self.status.value = f"updated in {self.last_update_seconds:.2f} s"
        self._draw_now()


class TrackExplorer(_Explorer):
    """Speed, pad and ballast stiffness against the rail deflection and the ground's response at an offset.

    Parameters
    ----------
    track, ground : optional
        Default: the seed 000 track and ground (``tg.examples``).
    offset : float
        Distance of the ground point from the track's centre line [m].
    x : array_like, optional
        Positions along the track relative to the load [m] (default -30 ... 30 m, 61 points).
    """

    parameters = {
        "speed": (5.0, 150.0, 5.0, 40.0, "speed [m/s]"),
        "pad_stiffness": (5e7, 3e9, 5e7, 3.5e8, "pad stiffness [N/m2]"),
        "ballast_stiffness": (5e7, 3e9, 5e7, 3.15e8, "ballast stiffness [N/m2]"),
    }

    def __init__(self, track=None, ground=None, *, offset: float = 10.0, x=None):
        self.track = examples.seed000_track() if track is None else track
        self.ground = examples.seed000_ground() if ground is None else ground
        self.offset = float(offset)
        self.x = np.linspace(-30.0, 30.0, 61) if x is None else np.asarray(x, dtype=float)
        super().__init__()
        for name in ("pad_stiffness", "ballast_stiffness"):
            self.values[name] = float(getattr(self.track, name))
        self._table = None

    def _compute(self, speed, pad_stiffness, ballast_stiffness):
        if self._table is None:  # once: a table covering every speed of the slider
            low, high = self.parameters["speed"][:2]
            self._table = _track.ground_table(self.track, self.ground, np.linspace(low, high, 30),
                                              x_extent=float(np.abs(self.x).max()), transfer=True)
        track = dataclasses.replace(self.track, pad_stiffness=pad_stiffness, ballast_stiffness=ballast_stiffness)
        rail = _track.moving_load(track, self.ground, speed, x=self.x, table=self._table, method="tabulated")
        field = _track.ground_response(track, self.ground, speed, x=self.x, offset=[self.offset], table=self._table)
        return {"x": self.x, "rail": np.real(rail["rail"].values.ravel()),
                "ground": np.real(field["w"].values.reshape(-1)[: self.x.size]),
                "speed": speed, "offset": self.offset}

    def _draw(self, data):
        import matplotlib.pyplot as plt

        fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
        a.plot(data["x"], data["rail"] * 1e9)
        a.set_ylabel("rail deflection [1e-9 m/N]")
        a.invert_yaxis()
        b.plot(data["x"], data["ground"] * 1e9, color="C1")
        b.set_ylabel(f"ground w at {data['offset']:g} m [1e-9 m/N]")
        b.set_xlabel("x relative to the load [m]")
        b.invert_yaxis()
        a.set_title(f"unit load moving at {data['speed']:g} m/s")
        fig.tight_layout()
        return fig


class SoilExplorer(_Explorer):
    """The top layer's modulus and thickness against dispersion curves and the critical speed.

    Parameters
    ----------
    track, ground : optional
        Default: the seed 000 track and ground; the top layer of ``ground`` is the one the sliders change.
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
        data = {"frequency": self.frequency, "phase_velocity": modes["phase_velocity"].values,
                "critical_speed": float(crossing["critical_speed"]), "ground": ground}
        if self.coupled:
            data["coupled_critical_speed"] = float(_track.critical_speed(self.track, ground)["critical_speed"])
        return data

    def _draw(self, data):
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4))
        c = data["phase_velocity"]
        for m in range(c.shape[1]):
            ax.plot(data["frequency"], c[:, m], label=f"mode {m}")
        if np.isfinite(data["critical_speed"]):
            ax.axhline(data["critical_speed"], color="k", ls="--",
                       label=f"critical speed (crossing) {data['critical_speed']:.1f} m/s")
        else:
            ax.set_title("the free track meets no ground mode in 0.05-500 Hz (no crossing critical speed)")
        if "coupled_critical_speed" in data:
            ax.axhline(data["coupled_critical_speed"], color="C3", ls=":",
                       label=f"coupled {data['coupled_critical_speed']:.1f} m/s")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("phase velocity [m/s]")
        ax.legend(fontsize=8)
        fig.tight_layout()
        return fig
