# %% [markdown]
# # Speed sweep: from well below to above the ground's Rayleigh speed
#
# A vehicle from the database on a track and ground (default: the Mk3 coach on the track and ground of the TGV
# program's example, [TGV] Tables 6-7) at speeds across the ground's surface-wave speeds: the rail deflection
# under the moving axle loads relative to its static value, the ground vibration at chosen offsets, the Mach
# number and Mach angle of the load against the ground's Rayleigh speed ([Kouroussis2014] eqs. 17-18), the
# quasi-static pass-by spectrum of the rail ([Kouroussis2014] eqs. 7-11), and the wave field at a sub- and a
# super-Rayleigh speed (as [Kouroussis2012] Figure 9). Results go to `out_path` (netCDF), the checks to
# `*_checks.csv` beside it.
#
# Your own site: the vehicle, track and ground as a name, a dict or a YAML file (see the parameters cell), the
# speeds and offsets; the pad and ballast stiffness can be set (`pad_stiffness`, `ballast_stiffness`), so that
# `python -m tgvkit sweep notebooks/02_speed_sweep.ipynb --param pad_stiffness=1e8,3.5e8,1e9` sweeps them. At the
# end, an explorer of the speed and the track stiffness.

# %% tags=["parameters"]
fast = False
checks = "report"  # "strict": raise at the end if a check that applies does not hold
out_path = "speed_sweep.nc"
# vehicle, track, ground: a name (tg.database.train, tg.examples.track, tg.examples.ground), a dict of parameters
# (tg.study.to_plain's form, as a Scenario's to_dict writes it), the path of a YAML file of one, or YAML text
vehicle = "Mk3 coach"
track = "seed000"
ground = "seed000"
speed_min = 10.0  # [m/s]
speed_max = 150.0  # [m/s]
offsets = [5.0, 10.0, 20.0]  # [m] from the track's centre line
pass_by_speed = 250 / 3.6  # [m/s] of the quasi-static pass-by spectrum
max_frequency = 100.0  # [Hz] of the pass-by spectrum
pad_stiffness = None  # [N m-2]; None: the track's own ([TGV] Table 6: 3.5e8)
ballast_stiffness = None  # [N m-2]; None: the track's own ([TGV] Table 6: 3.15e8)

# %%
import dataclasses
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from IPython.display import display
from matplotlib.colors import SymLogNorm

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)
train = tg.study.train(vehicle)
track = tg.study.track(track)
if not isinstance(track, (tg.BallastedTrack, tg.SlabTrack)):
    raise ValueError(
        f"this study needs a vertical track (BallastedTrack, EmbankmentTrack, SlabTrack); got {type(track).__name__}"
    )
changes = {
    k: float(v)
    for k, v in (("pad_stiffness", pad_stiffness), ("ballast_stiffness", ballast_stiffness))
    if v is not None
}
track = dataclasses.replace(track, **changes)
ground = tg.study.ground(ground)
if ground is None:
    raise ValueError("this study computes the vibration of the ground: give a layered ground, not a rigid foundation")
if not 0 < speed_min < speed_max:
    raise ValueError(f"speed_min and speed_max must satisfy 0 < speed_min < speed_max; got {speed_min}, {speed_max}")
offsets = sorted(tg.study.numbers(offsets, "offsets").tolist())  # (a list, or its text as papermill's -p passes it)
speeds = np.linspace(speed_min, speed_max, 10 if fast else 40)
c_rayleigh = ground.min_rayleigh_speed
source_inputs = all(
    [
        tg.checks.is_source(train, tg.study.train("Mk3 coach")),
        tg.checks.is_source(track, tg.study.track("seed000")),
        tg.checks.is_source(ground, tg.study.ground("seed000")),
        tg.checks.is_source([speed_min, speed_max], [10.0, 150.0]),
        tg.checks.is_source(offsets, [5.0, 10.0, 20.0]),
    ]
)
check = tg.checks.Checks("speed sweep", source_inputs=source_inputs, mode=checks)
print(
    f"{train.name or 'train'}: {train.number_of_wheelsets} wheelsets; ground Rayleigh speeds "
    f"{[round(layer.rayleigh_speed, 1) for layer in ground.all_layers]} m/s; "
    f"{'the' if source_inputs else 'not the'} inputs of the [TGV] example"
)

# %% [markdown]
# ## Rail deflection under a moving unit load, one ground table for the whole sweep

# %%
sweep = tg.track.moving_load(track, ground, speeds, x=[0.0], method="tabulated")
static = tg.track.moving_load(track, ground, 1e-3, x=[0.0])["rail"].values[0]
amplification = np.abs(sweep["rail"].isel(x=0)) / abs(static)
critical_result = tg.track.critical_speed(track, ground)
critical = float(critical_result["critical_speed"])
peak_speed = float(speeds[int(np.argmax(amplification.values))])
mach = speeds / c_rayleigh
with np.errstate(invalid="ignore"):
    mach_angle = np.degrees(np.arcsin(np.where(mach >= 1, 1 / mach, np.nan)))
print(
    f"critical speed {critical:.1f} m/s; largest amplification x{float(amplification.max()):.3f} at {peak_speed:g} m/s "
    "of the sweep"
)
step = float(speeds[1] - speeds[0])
check.add(
    "the sweep's largest rail deflection lies at the critical speed",
    abs(peak_speed - critical) <= step,
    computed=f"sweep peak at {peak_speed:g} m/s, critical speed {critical:.1f} m/s",
    expected=f"within one speed step ({step:.3g} m/s)",
    source="tg.track.critical_speed (its own search)",
    scope="model",
)
check.within(
    "coupled critical speed of the [TGV] track and ground",
    critical,
    98.9,
    abs=1.0,
    source="tgvkit's value on [TGV] Tables 6-7 (a regression; TrainCritSpeed agrees to 1e-4 on its case)",
)
check.add(
    "largest rail deflection amplification of the [TGV] track and ground",
    1.5 < float(amplification.max()) < 1.9,
    computed=float(amplification.max()),
    expected="1.5 ... 1.9",
    source="tgvkit's value on [TGV] Tables 6-7 (a regression)",
)

# %% [markdown]
# ## Ground vibration at the offsets: the train's axle loads, superposed in the moving frame

# %%
x = np.linspace(-20, 20, 41) if fast else np.linspace(-40, 40, 161)
n_gamma = 512 if fast else 1024
table = tg.track.ground_table(track, ground, speeds, x_extent=float(np.abs(x).max()) + train.length, transfer=True)
peaks = np.empty((speeds.size, len(offsets)))
for i, c in enumerate(speeds):
    w = tg.track.train_ground_response(train, track, ground, c, x=x, offset=offsets, table=table, n_gamma=n_gamma)["w"]
    peaks[i] = np.abs(w).max("x").values
result = xr.Dataset(
    {
        "amplification": (
            ("speed",),
            amplification.values,
            {"units": "1", "long_name": "rail deflection at the load over its static value"},
        ),
        "mach_number": (("speed",), mach, {"units": "1", "long_name": "speed over the smallest Rayleigh speed"}),
        "mach_angle": (
            ("speed",),
            mach_angle,
            {"units": "degree", "long_name": "Mach angle ([Kouroussis2014] eq. 18)"},
        ),
        "peak_displacement": (
            ("speed", "offset"),
            peaks,
            {
                "units": "m",
                "long_name": "largest vertical ground displacement during the pass-by (quasi-static axle loads)",
            },
        ),
        "critical_speed": ((), critical, {"units": "m s-1", "long_name": "critical speed of the track (coupled)"}),
        "largest_amplification": (
            (),
            float(amplification.max()),
            {"units": "1", "long_name": "largest rail deflection amplification of the sweep"},
        ),
    },
    coords={
        "speed": ("speed", speeds, {"units": "m s-1", "long_name": "train speed"}),
        "offset": ("offset", offsets, {"units": "m", "long_name": "distance from the track centre line"}),
    },
    attrs={
        "critical_speed": critical,
        "vehicle": train.name or "train",
        "rayleigh_speed": c_rayleigh,
        "track": critical_result.attrs["track"],
        "ground": critical_result.attrs["ground"],
        "source_inputs": int(source_inputs),
    },
)
tg.io.save(result, out_path)
result

# %%
fig, (ax1, ax2) = tg.plotting.figure(1, 2)
ax1.plot(speeds, amplification, "o-")
ax1.axvline(critical, color="k", ls="--", label=f"critical speed {critical:.0f} m/s")
ax1.axvline(c_rayleigh, color="r", ls=":", label=f"Rayleigh speed {c_rayleigh:.0f} m/s")
ax1.set(xlabel="speed [m/s]", ylabel="rail deflection / static [-]", title="Track amplification")
ax1.legend(fontsize=8)
for j, y in enumerate(offsets):
    ax2.semilogy(speeds, peaks[:, j], label=f"{y:g} m")
ax2.set(xlabel="speed [m/s]", ylabel="peak |w| [m]", title="Ground displacement under the axle loads")
ax2.legend(fontsize=8)
fig.suptitle(
    f"{train.name or 'train'}: speed sweep on {type(track).__name__} and a {len(ground.all_layers)}-layer ground"
)
fig.tight_layout()
tg.plotting.save(fig, out_path.with_name("speed_sweep.png"))
plt.show()
if len(offsets) > 1:
    check.add(
        "the ground displacement falls with distance at every speed",
        bool((peaks[:, 0] > peaks[:, -1]).all()),
        computed=f"peak at {offsets[0]:g} m / at {offsets[-1]:g} m: {np.min(peaks[:, 0] / peaks[:, -1]):.3g} "
        "at the least",
        expected="> 1 at every speed",
        source="geometric spreading and damping",
        scope="model",
    )

# %% [markdown]
# ## The quasi-static pass-by spectrum of the rail deflection ([Kouroussis2014] eqs. 7-11, Figures 10-13)
#
# At `pass_by_speed` (default 250 km/h): Krylov's beam on a Winkler foundation (the track's pads and ballast in
# series) and the coupled
# track and ground, with the axle, bogie and car passing frequencies marked.

# %%
c_pass = float(pass_by_speed)
f_pass = np.linspace(0.2, float(max_frequency), 250 if fast else 1000)
k_series = 1 / (1 / track.pad_stiffness + 1 / getattr(track, "ballast_stiffness", np.inf))
krylov = tg.examples.winkler_track(k_series, track.rail_bending_stiffness, track.rail_mass)
spectra = {
    "Winkler": tg.spectra.pass_by_spectrum(train, krylov, None, c_pass, f_pass),
    "track and ground": tg.spectra.pass_by_spectrum(train, track, ground, c_pass, f_pass),
}
fig, axes = tg.plotting.figure(1, 2, sharey=True)
for ax, (label, s) in zip(axes, spectra.items()):
    for part, style in (("wheelset", "-"), ("bogie", "--"), ("vehicle", "-.")):
        ax.semilogy(f_pass, s[part], style, label=part)
    passing = tg.spectra.passing_frequencies(train, c_pass)
    for name, value in passing.items():
        if name == "car_lattice" and np.isclose(value, passing.get("car", np.nan)):
            continue  # (a train of equal cars: its lattice is its car)
        ax.axvline(value, color="grey", lw=0.6)
        ax.text(value, ax.get_ylim()[1], name, rotation=90, va="top", fontsize=7)
    ax.set(title=label, xlabel="frequency [Hz]")
axes[0].set_ylabel("|W| [m s]")
axes[0].legend(fontsize=8)
fig.suptitle(f"Quasi-static pass-by spectrum of the rail at {c_pass * 3.6:.0f} km/h")
fig.tight_layout()
tg.plotting.save(fig, out_path.with_name("pass_by_spectrum.png"))
plt.show()
low = {label: float(s["wheelset"].isel(frequency=0)) for label, s in spectra.items()}
check.add(
    "the ground adds compliance: the coupled track deflects more at low frequency",
    low["track and ground"] > low["Winkler"],
    computed=low,
    expected="track and ground > Winkler (its pads and ballast in series on a rigid base)",
    source="springs in series",
    scope="model",
)
# (each model's own track and ground stamps differ and are dropped; what both share is kept)
tg.io.save(
    xr.concat(list(spectra.values()), dim=xr.Variable("model", list(spectra)), combine_attrs="drop_conflicts"),
    out_path.with_name("pass_by_spectrum.nc"),
)
# %% [markdown]
# ## Wave fields below and above the Rayleigh speed

# %%
fig, axes = tg.plotting.figure(1, 2, sharey=True, height=3.4, layout="constrained")
grid_x = np.linspace(-30, 30, 61 if fast else 121)
grid_y = np.linspace(-20, 20, 41 if fast else 81)
pair = (0.6 * c_rayleigh, 1.6 * c_rayleigh)
field_table = tg.track.ground_table(track, ground, pair, x_extent=float(np.abs(grid_x).max()), transfer=True)
for ax, c in zip(axes, pair):
    f = tg.track.ground_response(track, ground, float(c), x=grid_x, offset=grid_y, table=field_table, n_gamma=n_gamma)[
        "w"
    ].real
    # a symmetric logarithmic scale: the field falls by orders of magnitude away from the track
    norm = SymLogNorm(
        linthresh=1e-3 * float(np.abs(f).max()), vmin=-float(np.abs(f).max()), vmax=float(np.abs(f).max())
    )
    m = ax.pcolormesh(grid_x, grid_y, f.values.T, cmap="RdBu_r", shading="auto", norm=norm)
    ax.set(title=f"{c:.0f} m/s (Mach {c / c_rayleigh:.1f})", xlabel="x, moving frame [m]")
    if c > c_rayleigh:
        theta = np.arcsin(c_rayleigh / c)
        behind = grid_x[(grid_x < 0) & (np.tan(theta) * -grid_x <= grid_y.max())]
        ax.plot(behind, np.tan(theta) * -behind, "k--", lw=0.8, label="Mach cone")
        ax.legend(loc="lower left")
    ax.set_ylim(grid_y.min(), grid_y.max())
axes[0].set_ylabel("offset [m]")
fig.colorbar(m, ax=axes, label="w per unit load [m/N]")
fig.suptitle(f"Vertical displacement under a moving unit load (Rayleigh speed {c_rayleigh:.0f} m/s)")
tg.plotting.save(fig, out_path.with_name("wave_fields.png"))
plt.show()

# %% [markdown]
# ## Explore: speed and track stiffness
#
# Move a slider (released, it recomputes): the train speed and the pad and ballast stiffness of this track,
# against the rail deflection under a moving unit load and the ground displacement at the first offset. The
# sliders start at this notebook's track; the ground table is built once, at the first update (a second or
# two), and each update after it reuses it. With `fast=True` (the batch runs: `reproduce --fast`, sweeps) the
# explorer is left out, so that those runs do not pay for its table; in an executed notebook the sliders would
# need a running kernel anyway.

# %%
if fast:
    print("fast=True: the explorer is left out (it builds a ground table of its own); run with fast=False for it")
elif hasattr(track, "pad_stiffness") and hasattr(track, "ballast_stiffness") and ground is not None:
    explorer = tg.widgets.TrackExplorer(track, ground, offset=offsets[0])
    display(explorer.widget())
else:
    print(f"the explorer needs a track with pad and ballast stiffness on a ground; here: {type(track).__name__}")

# %% [markdown]
# ## The checks

# %%
check.finish(out_path.with_name("speed_sweep_checks.csv"))
