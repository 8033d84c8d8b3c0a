# %% [markdown]
# # A quick tour: three interactive explorers
#
# tgvkit's explorers (`tg.widgets`) put a slider (or a drop-down list) on a computation and redraw its
# figure when it is released: the track's speed and stiffness, a vehicle of the database, and the soil's
# top layer. Each one is also an object whose `update(...)` computes the same data without widgets (and
# says in `last_update_seconds` how long it took), which is what this notebook records: one quick result
# per explorer, written to `out_path` (netCDF), with each explorer's figure (`explorer.savefig`) and a checks
# table (`*_checks.csv`: the explorers against the plain calls they stand for). In Jupyter, move the sliders;
# in a batch run the figures are those of the first values. The track and ground can be your own (a name, a
# dict or a YAML file, as `tg.study` takes them).

# %% tags=["parameters"]
fast = False
checks = "report"  # "strict": raise at the end if a check does not hold
out_path = "quick_tour.nc"
# track, ground: a name (tg.examples.track, tg.examples.ground), a dict of parameters (tg.study.to_plain's
# form), the path of a YAML file of one, or YAML text; the track a BallastedTrack, the ground layered
track = "seed000"
ground = "seed000"
offset = 10.0  # distance of the ground point from the track's centre line [m]
vehicles = ["Mk3 coach", "T2000 front/rear car"]  # two vehicles of the database, compared below
track_speeds = [40.0, 80.0, 120.0]  # [m s-1]
top_layer_moduli = [15e6, 30e6, 60e6]  # [Pa]

# %%
from pathlib import Path

import numpy as np
import xarray as xr

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)
track = tg.study.track(track)
ground = tg.study.ground(ground)
if not isinstance(track, tg.BallastedTrack) or ground is None or not ground.layers:
    raise ValueError(
        "the explorers need a BallastedTrack (pad and ballast sliders) on a ground with a top layer "
        f"(its modulus and thickness slider); got {type(track).__name__} on {ground!r}"
    )
offset = float(tg.study.numbers(offset, "offset")[0])
track_speeds = tg.study.numbers(track_speeds, "track_speeds").tolist()
top_layer_moduli = tg.study.numbers(top_layer_moduli, "top_layer_moduli").tolist()
vehicles = tg.study.names(vehicles, "vehicles")
check = tg.checks.Checks("quick tour", source_inputs=False, mode=checks)

# %% [markdown]
# ## (a) Speed and track stiffness: the rail deflection and the ground at an offset
#
# A unit load moving on the track and ground (default: those of [TGV] Tables 6-7): the rail deflection around the load
# and the
# vertical ground displacement at the offset, both in the frame moving with the load. The ground table is
# built once, for every speed of the slider, and the ground's transfer (which does not depend on the pad or
# the ballast) is kept per speed: the first visit of a speed costs up to a second, a stiffness move then a
# fraction of one.

# %%
track_explorer = tg.widgets.TrackExplorer(track, ground, offset=offset)
track_explorer.widget()

# %%
track_explorer.savefig(out_path.with_name("track_explorer.png"))
track_explorer.figure

# %%
rail_peak, ground_peak = [], []
for speed in track_speeds:
    data = track_explorer.update(speed=speed)
    rail_peak.append(np.abs(data["rail"]).max())
    ground_peak.append(np.abs(data["ground"]).max())
    print(
        f"{speed:5.0f} m/s: rail {rail_peak[-1]:.3e} m/N, ground at {offset:g} m {ground_peak[-1]:.3e} m/N "
        f"({track_explorer.last_update_seconds:.2f} s)"
    )
# the explorer interpolates the ground on its table: against the plain call at the load, the last speed
at_load = float(track_explorer.data["rail"].sel(x=0.0, method="nearest"))
direct = float(tg.track.moving_load(track, ground, track_speeds[-1], x=[0.0])["rail"].values[0].real)
check.within(
    f"the explorer's rail deflection under the load at {track_speeds[-1]:g} m/s",
    at_load,
    direct,
    rel=0.01,
    source="tg.track.moving_load (the plain call; the explorer interpolates its ground table)",
    scope="model",
)

# %% [markdown]
# ## (b) A vehicle of the database: wheel-rail forces and the ground's vibration spectrum
#
# The drop-down list holds every vehicle of the database and, after them, its trains (Thalys, TGV
# Atlantique, ...: the force spectra are then the rms over the train's wheelsets). One `tg.Scenario` (track,
# ground, speeds, frequencies, offset) is prepared for every vehicle of the list the first time a speed is
# shown (its ground table, the rail deflections at every vehicle's wheelset separations, the transfer: a few
# seconds, which the widget's status line announces); a vehicle change at a prepared speed is then
# `scenario.with_changes(train=name)`, tens of milliseconds. A train has a scenario of its own (its hundreds
# of wheelset separations: about 15 s per speed on this project's 2-core machine). The forces are per unit
# irregularity amplitude and, weighted by the rail irregularity's spectrum, a force PSD; the ground spectrum
# is the PSD of the vertical velocity at the offset during the pass-by (quasi-static axle loads and the
# irregularity).

# %%
vehicle_explorer = tg.widgets.VehicleExplorer(
    vehicles[0], track, ground, offset=offset, vehicles=vehicles if fast else None
)
vehicle_explorer.widget()

# %%
vehicle_explorer.savefig(out_path.with_name("vehicle_explorer.png"))
vehicle_explorer.figure

# %%
compared = {}
for name in vehicles:
    compared[name] = vehicle_explorer.update(vehicle=name)
    print(
        f"{name}: {int(compared[name]['wheelsets'])} wheelsets, updated in {vehicle_explorer.last_update_seconds:.2f} s"
    )
first = compared[vehicles[0]]
direct = vehicle_explorer.scenario.wheel_rail_forces(float(vehicle_explorer.data["speed"]))
check.within(
    f"the explorer's wheel-rail forces of the {vehicles[-1]}",
    vehicle_explorer.data["force_per_irregularity"].values,
    np.abs(direct.values),
    rel=1e-9,
    source="tg.Scenario.wheel_rail_forces (the explorer plots the study's own call)",
    scope="model",
)

# %% [markdown]
# ## (c) Soil layering: dispersion curves and the critical speed
#
# The top layer's Young's modulus and thickness against the ground's surface-wave dispersion curves and the
# critical speed where the free track's bending wave meets the ground's first mode (Mezher's crossing
# definition). A soil change is a new ground: its cost is that of the dispersion solve.

# %%
soil_explorer = tg.widgets.SoilExplorer(track, ground)
soil_explorer.widget()

# %%
soil_explorer.savefig(out_path.with_name("soil_explorer.png"))
soil_explorer.figure

# %%
critical = [float(soil_explorer.update(youngs_modulus=modulus)["critical_speed"]) for modulus in top_layer_moduli]
for modulus, c in zip(top_layer_moduli, critical):
    print(f"top layer E = {modulus / 1e6:4.0f} MPa: crossing critical speed {c:.1f} m/s")
if len(critical) > 1 and np.all(np.isfinite(critical)):
    order = np.argsort(top_layer_moduli)
    check.add(
        "a stiffer top layer raises the crossing critical speed",
        bool(np.all(np.diff(np.array(critical)[order]) > 0)),
        computed=critical,
        expected="rising with the modulus",
        source="the ground's surface waves travel faster in a stiffer layer",
        scope="model",
    )

# %% [markdown]
# ## The results

# %%
result = xr.Dataset(
    {
        "rail_peak": (
            ("speed",),
            rail_peak,
            {"units": "m N-1", "long_name": "largest rail deflection per unit moving load (TrackExplorer)"},
        ),
        "ground_peak": (
            ("speed",),
            ground_peak,
            {
                "units": "m N-1",
                "long_name": f"largest vertical ground displacement at {offset:g} m per unit moving load",
            },
        ),
        "force_rms": (
            ("vehicle", "excitation_frequency"),
            [compared[n]["force_rms"].values for n in vehicles],
            {
                "units": "N m-1",
                "long_name": "wheel-rail force per unit irregularity, rms over the wheelsets (VehicleExplorer)",
            },
        ),
        "ground_velocity_psd": (
            ("vehicle", "frequency"),
            [compared[n]["ground_velocity_psd"].values for n in vehicles],
            {
                "units": "m2 s-2 Hz-1",
                "long_name": f"PSD of the vertical ground velocity at {offset:g} m during the pass-by",
            },
        ),
        "critical_speed": (
            ("youngs_modulus",),
            critical,
            {"units": "m s-1", "long_name": "crossing critical speed (SoilExplorer)"},
        ),
    },
    coords={
        "speed": ("speed", track_speeds, {"units": "m s-1", "long_name": "load speed"}),
        "vehicle": ("vehicle", vehicles, {"long_name": "database name"}),
        "excitation_frequency": (
            "excitation_frequency",
            first["excitation_frequency"].values,
            {"units": "Hz", "long_name": "excitation frequency"},
        ),
        "frequency": ("frequency", first["frequency"].values, {"units": "Hz", "long_name": "frequency"}),
        "youngs_modulus": (
            "youngs_modulus",
            top_layer_moduli,
            {"units": "Pa", "long_name": "Young's modulus of the top layer"},
        ),
    },
    attrs={"offset": offset, "vehicle_speed": float(first["speed"]), "fast": int(fast)},
)
tg.io.save(result, out_path)
result

# %% [markdown]
# ## The checks

# %%
check.finish(out_path.with_name("quick_tour_checks.csv"))
