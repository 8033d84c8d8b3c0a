# %% [markdown]
# # Vehicle types: [Kouroussis2012] section 4.1 (Table 2, Figures 3-5)
#
# The five quarter cars of [Kouroussis2012] Table 2 (Brussels tram, German ICE, Corail, Thalys HST, freight
# train) at 100 km/h on the reference track of its Table 1 (EB50T rail, sleepers every 0.72 m, Wolf's
# foundation on the Table 1 soil), over the same AAR class 2 rail profile. Two steps, as in the paper:
#
# 1. vehicle and track in time (`tg.timedomain.simulate`): the car body acceleration (Figure 3), the rail
#    deflection at mid-span (Figure 4), and the forces the sleepers put into the ground;
# 2. those forces on the paper's soil (a homogeneous half-space, `tg.examples.seed003_ground`), propagated to the
#    surface at 2-15 m from the track (`tg.freefield.ground_velocity`), and the indicators of eqs. (4)-(6): PPV and
#    KB_F,max of the vertical velocity (Figure 5). The transfer functions from the sleepers to the receivers, the
#    expensive part, are computed once for all the vehicles.
#
# Your own site: the track and ground (a name, a dict or a YAML file), the vehicles (database names), the speed,
# the distances, the profile's class and the frequency limit are parameters; the paper's statements were made
# for its inputs, and the checks table (`*_checks.csv`) says which checks apply (`applies`). Parameters: `fast`
# (fewer receivers, a lower frequency limit), `checks` (`"strict"` raises at the end if a check that applies does
# not hold), `out_path` (the table, CSV; the figures and the checks go next to it).

# %% tags=["parameters"]
fast = False
checks = "report"  # "strict": raise at the end if a check that applies does not hold
out_path = "vehicle_types.csv"
# track, ground: a name ("seed003": tg.timedomain.seed003_track; tg.examples.ground), a dict of parameters
# (tg.study.to_plain's form), the path of a YAML file of one, or YAML text (tg.study.track, tg.study.ground)
track = "seed003"
ground = "seed003"
# the vehicles: database names (tg.database.vehicles()); None: the five quarter cars of [Kouroussis2012] Table 2
vehicles = None
speed = 100.0 / 3.6  # [m/s]
distances = None  # [m] from the track's centre line; None: 2, 4, 6, 8, 10, 15 m (2, 6, 15 m with fast)
max_frequency = None  # [Hz] of the ground propagation; None: 150 Hz (80 Hz with fast)
track_class = 2  # AAR class of the rail profile ([Kouroussis2012] Table 1: class 2)
profile_seed = 3  # the random phases of the profile

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)
pd.set_option("display.width", 200)

run = 36.0  # [m] travelled by the wheelset
half_window = 14.0  # [m]: the sleepers within this of the receivers' x radiate into the ground
default_distances = [2.0, 6.0, 15.0] if fast else [2.0, 4.0, 6.0, 8.0, 10.0, 15.0]
# (numbers, lists, or their text as papermill's -p passes them)
distances = np.sort(tg.study.numbers(default_distances if distances is None else distances, "distances"))
max_frequency = (80.0 if fast else 150.0) if max_frequency is None else float(max_frequency)
record_every = 10  # keep every 10th step (about 3 kHz, far above max_frequency)

table = tg.database.vehicles()
paper = list(table.loc[table["family"] == "Kouroussis2012 quarter cars", "name"])  # [Kouroussis2012] Table 2
names = paper if vehicles is None else [tg.database.vehicle(n).name for n in tg.study.names(vehicles, "vehicles")]
table = table.set_index("name").loc[names]
short = {name: name.split("(")[1].rstrip(")") if "(" in name else name for name in names}
vehicles = {name: tg.database.vehicle(name) for name in names}
track = tg.study.track(track)
ground = tg.study.ground(ground)
if not isinstance(track, tg.DiscreteTrack) or ground is None or not speed > 0:
    raise ValueError(
        "this study runs in the time domain and computes the vibration of the ground: give a discretely "
        f"supported track (tg.DiscreteTrack), a layered ground and a speed > 0 m/s; got "
        f"{type(track).__name__}, {ground} and {speed!r}"
    )
source_inputs = all(
    [
        tg.checks.is_source(track, tg.study.track("seed003")),
        tg.checks.is_source(ground, tg.study.ground("seed003")),
        tg.checks.is_source(speed, 100.0 / 3.6),
        names == paper,
        track_class == 2,
        profile_seed == 3,
    ]
)
check = tg.checks.Checks("vehicle types", source_inputs=source_inputs, mode=checks)
# the vehicles the paper's statements name, where they are in the study
role = {
    key: next((n for n in names if n.endswith(f"({label})")), None)
    for key, label in (
        ("tram", "Brussels tram"),
        ("ice", "German ICE"),
        ("corail", "Corail"),
        ("thalys", "Thalys HST"),
        ("freight", "freight train"),
    )
}
L = track.sleeper_spacing
# one profile for all the vehicles ([Kouroussis2012] Table 1: class 2), covering the run
profile = tg.irregularity.profile("aar", run + 4.0, 0.01, seed=profile_seed, track_class=track_class)
# one time step for all five: the same time grid, so one set of transfer functions fits every force history
time_step = min(tg.timedomain.default_time_step(v, track, speed, dx=0.01) for v in vehicles.values())
x_mid = round(0.5 * run / L) * L  # the receivers' x: a sleeper in the middle of the run
mid_spans = x_mid + L * (np.arange(-8, 8) + 0.5)  # rail deflection recorded at 16 mid-spans around it
print(
    f"{len(names)} vehicles at {speed * 3.6:g} km/h over {run:g} m; time step {time_step:.3e} s; "
    f"receivers at x = {x_mid:g} m, {distances.tolist()} m from the track; profile rms "
    f"{float(profile.std()) * 1e3:.2f} mm"
)

# %% [markdown]
# ## The vehicles: Table 2 against the model
#
# The model's axle load is the quarter car's mass times g; its natural frequencies are those of
# `tg.vehicle.natural_frequencies` with the wheelset fixed. [Kouroussis2012] Table 2 prints its own.

# %%
seed_modes = pd.DataFrame(
    {"seed_body_mode_Hz": [1.7, 2.2, 2.6, 0.9, 2.2], "seed_bogie_mode_Hz": [18.2, 4.3, 7.1, 7.3, 38.7]}, index=paper
)
modes = tg.database.natural_frequency_table()
modes = modes[modes["name"].isin(names)]
vehicle_table = pd.DataFrame(
    {
        "axle_load_kN": table["axle_load"] / 1e3,
        "published_axle_load_kN": table["published_axle_load"] / 1e3,
        "wheelset_mass_kg": table["wheelset_mass"],
        "body_mode_Hz": modes[modes["dominant_dof"] == "body_bounce"].set_index("name")["frequency"],
        "bogie_mode_Hz": modes[modes["dominant_dof"] == "bogie_bounce"].set_index("name")["frequency"],
    }
).join(seed_modes)
print(f"sleeper-passing frequency v / L = {speed / L:.2f} Hz ([Kouroussis2012] eq. 7: 38.6 Hz)")
vehicle_table.round(2)

# %% [markdown]
# Two entries of [Kouroussis2012] Table 2 do not follow from its own masses and stiffnesses: the Corail's axle load (the
# masses give 120 kN, Table 2 prints 100 kN) and several bogie modes, the freight train's above all (with
# the wheelset fixed, `sqrt((k1 + k2) / m_b)` gives 29.1 Hz, not 38.7 Hz). The model uses the masses and
# stiffnesses as printed.
#
# ## Step 1: vehicle and track in time

# %%
runs = {
    name: tg.timedomain.simulate(
        vehicles[name],
        track,
        speed,
        irregularity=profile,
        distance=run,
        time_step=time_step,
        record_points=mid_spans,
        record_every=record_every,
    )
    for name in names
}
rows = {}
for name, ds in runs.items():
    s = tg.timedomain.records.run_indicators(ds)
    rows[name] = {
        "body_acceleration_rms_m_s2": float(s["body_acceleration_rms"]),
        "body_acceleration_peak_m_s2": float(s["body_acceleration_peak"]),
        "rail_deflection_peak_mm": float(s["rail_deflection_peak"]) * 1e3,
        "rail_deflection_mean_peak_mm": float(s["rail_deflection_mean_peak"]) * 1e3,
        "contact_force_std_kN": float(s["contact_force_std"]) / 1e3,
        "contact_loss_s": float(s["contact_loss_total"]),
    }
track_table = pd.DataFrame(rows).T
track_table.round(3)

# %% [markdown]
# ### Car body acceleration and rail deflection at mid-span ([Kouroussis2012] Figures 3 and 4)
#
# Each against time and as its amplitude spectrum (`tg.plotting.history_and_spectrum`).

# %%
t_pass = x_mid / speed  # the wheelset passes the receivers' x
point = float(mid_spans[8])  # the mid-span after the receivers' sleeper
for file, what, number, history, draw, time_axis, amplitude in (
    (
        "vehicle_body_acceleration",
        "Car body acceleration",
        3,
        lambda ds: ds["acceleration"].sel(dof="body_bounce"),
        {},
        dict(xlabel="time [s]", ylabel="car body acceleration [m/s$^2$]", title="time history"),
        dict(ylabel="amplitude [m/s$^2$]", ylim=(1e-5, None)),
    ),
    (
        "vehicle_rail_deflection",
        "Rail deflection",
        4,
        lambda ds: ds["rail_displacement"].sel(point=point),
        dict(shift=t_pass, scale=-1e3, remove_mean=False),  # upward positive, as the paper plots
        dict(
            xlabel="time from the pass [s]",
            ylabel="rail displacement, up [mm]",
            xlim=(-0.25, 0.25),
            title=f"time history at the mid-span x = {point:g} m",
        ),
        dict(ylabel="amplitude [m]", ylim=(1e-8, None)),
    ),
):
    fig, (ax_t, ax_f) = tg.plotting.figure(2, 1, height=6.5)
    for name, ds in runs.items():
        tg.plotting.history_and_spectrum(ax_t, ax_f, history(ds), label=short[name], lw=0.8, **draw)
    ax_t.set(**time_axis)
    ax_f.set(xlabel="frequency [Hz]", xlim=(0, 100), title="spectrum", **amplitude)
    ax_t.legend(fontsize=8, ncol=5)
    fig.suptitle(f"{what} by vehicle type at {speed * 3.6:.0f} km/h ([Kouroussis2012] Figure {number})")
    fig.tight_layout()
    tg.plotting.save(fig, out_path.with_name(f"{file}.png"))
    plt.show()

# %% [markdown]
# ## Step 2: the sleeper forces through the ground
#
# The sleepers within `half_window` of the receivers' x radiate (`tg.timedomain.records.sleeper_forces`); when the
# run starts and ends the wheelset is more than 4 m from the nearest of them, so they start and end at rest. The
# transfer functions are built once for the record that `ground_velocity` needs (`tg.freefield.record_extent`:
# the forces' span, the slowest wave's travel to the farthest receiver and the ground's decay, for the vehicle
# that needs the longest) and passed to every call.

# %%
forces = {
    name: tg.timedomain.records.sleeper_forces(ds, x_mid - half_window, x_mid + half_window)
    for name, ds in runs.items()
}
first = forces[names[0]]
sources = np.c_[first["sleeper_position"].values, np.zeros(first.sizes["sleeper"])]
receivers = np.c_[np.full(distances.size, x_mid), distances]
duration = max(
    tg.freefield.record_extent(f, ground, distances, at=x_mid, max_frequency=max_frequency)["duration"]
    for f in forces.values()
)
transfer = tg.freefield.transfer(ground, sources, receivers, duration=duration, max_frequency=max_frequency)
print(transfer)

# %%
velocity = {
    name: tg.freefield.ground_velocity(
        forces[name], ground, distances, at=x_mid, max_frequency=max_frequency, transfer_functions=transfer
    )["w"]
    for name in names
}
ppv = pd.DataFrame({name: tg.indicators.ppv(w).values * 1e3 for name, w in velocity.items()}, index=distances)
kb = pd.DataFrame({name: tg.indicators.kb_f_max(w).values * 1e3 for name, w in velocity.items()}, index=distances)
ppv.index.name = kb.index.name = "distance_m"
print(f"PPV [mm/s]\n{ppv.rename(columns=short).round(3)}\nKB_F,max [mm/s]\n{kb.rename(columns=short).round(3)}")

# %% [markdown]
# ### PPV and KB_F,max against distance ([Kouroussis2012] Figure 5)
#
# The time histories at the nearest receiver (of at most five vehicles), then the indicators against distance.

# %%
drawn = names[:5]
fig = plt.figure(figsize=(8.0, 6.5), layout="constrained")
top, bottom = fig.subfigures(2, 1)
axes = top.subplots(1, len(drawn), sharey=True, squeeze=False)[0]
for ax, name in zip(axes, drawn):
    w = velocity[name]
    ax.plot(w["time"] - t_pass, w.isel(receiver=0) * 1e3, lw=0.6)
    ax.set_title(short[name], fontsize=8)
    ax.set(xlabel="time [s]", xlim=(-0.75, 0.75))
    ax.tick_params(labelsize=7)
axes[0].set_ylabel(f"velocity at {distances[0]:g} m [mm/s]")
for ax, (frame, label) in zip(bottom.subplots(1, 2), ((ppv, "PPV [mm/s]"), (kb, "KB$_{F,max}$ [mm/s]"))):
    for name in names:
        ax.semilogy(frame.index, frame[name], "o-", label=short[name])
    ax.set(xlabel="distance from the track [m]", ylabel=label)
    ax.legend(fontsize=7)
fig.suptitle("Vertical ground velocity by vehicle type, time from the pass ([Kouroussis2012] Figure 5)")
tg.plotting.save(fig, out_path.with_name("vehicle_ground_vibration.png"))
plt.show()

# %% [markdown]
# ## The table
#
# One row per vehicle and distance: the ground indicators, with the vehicle's own results repeated.

# %%
long = pd.concat({"ppv_mm_s": ppv.stack(), "kb_f_max_mm_s": kb.stack()}, axis=1)
long.index.names = ["distance_m", "name"]
result = long.reset_index().join(vehicle_table.join(track_table), on="name")
result.insert(1, "vehicle", result["name"].map(short))
result = result.sort_values(["name", "distance_m"]).reset_index(drop=True)
result["speed_m_s"] = speed
result["max_frequency_Hz"] = max_frequency
result.to_csv(out_path, index=False)
print(f"wrote {len(result)} rows to {out_path}")
vehicle_table.join(track_table).rename(index=short).round(3)

# %% [markdown]
# ## Checks: the trends [Kouroussis2012] states
#
# Each check names the vehicles of the paper it compares; where one of them is not in this study's `vehicles`, it
# is skipped (a line says so). First the model's own: the time integration converged at every step, and the ground
# vibration at the nearest receiver exceeds that at the farthest. Then **ground vibration falls with distance**,
# for every vehicle, in both indicators (Figure 5).

# %%
K12 = "[Kouroussis2012]"


def present(*keys):
    """Whether the vehicles of these roles are in the study (a line says which check is skipped if not)."""
    missing = [k for k in keys if role[k] is None]
    if missing:
        print(f"skipped: a check comparing {', '.join(keys)} ({', '.join(missing)} not among the vehicles)")
    return not missing


failures = {short[n]: int(runs[n].attrs["newton_failures"]) for n in names}
check.add(
    "the contact's Newton iteration converged at every time step",
    not any(failures.values()),
    computed=failures,
    expected="0 failures",
    source="tg.timedomain.simulate",
    scope="model",
)
if distances.size > 1:
    decay = ppv.iloc[0] / ppv.iloc[-1]
    check.add(
        f"PPV at {distances[0]:g} m exceeds PPV at {distances[-1]:g} m, every vehicle",
        bool((decay > 1).all()),
        computed={short[n]: decay[n] for n in names},
        expected="ratio > 1",
        source="geometric spreading and material damping",
        scope="model",
    )
    falls = {short[n]: bool(np.all(np.diff(ppv[n].values) < 0) and np.all(np.diff(kb[n].values) < 0)) for n in names}
    check.add(
        "PPV and KB_F,max fall with distance, every vehicle",
        all(falls.values()),
        computed=falls,
        expected="falling at every distance",
        source=f"{K12} Figure 5",
    )

# %% [markdown]
# **Car body acceleration** (the paper: the Thalys gives the lowest level, rms 0.14 m/s²; the Corail, 0.37, and the
# freight train, 0.32, the highest). The model gives the same order; its levels are several times the paper's. The
# car body answers at its bounce mode, 0.9-2.2 Hz, that is to wavelengths of 13-32 m at 100 km/h, where the AAR
# spectrum is largest and grows as the fourth power of the wavelength; the paper gives neither the profile's length
# nor its band. The vehicles rerun over the same profile without its wavelengths above 10 m: the levels come down
# towards the paper's, the order stays.

# %%
rms = track_table["body_acceleration_rms_m_s2"]
print(
    "car body rms [m/s2]: "
    + ", ".join(f"{short[n]} {rms[n]:.3f}" for n in names)
    + f"; {K12}: Thalys 0.14, Corail 0.37, freight 0.32"
)
if present("thalys", "corail", "freight"):
    check.add(
        "the Thalys gives the lowest car body acceleration",
        rms.idxmin() == role["thalys"],
        computed=f"lowest: {short[rms.idxmin()]}",
        expected="Thalys HST",
        source=f"{K12} Figure 3",
    )
    check.add(
        "the Corail and the freight train give the highest car body acceleration",
        set(rms.nlargest(2).index) == {role["corail"], role["freight"]},
        expected="Corail, freight train",
        computed=f"highest two: {', '.join(short[n] for n in rms.nlargest(2).index)}",
        source=f"{K12} Figure 3",
    )
short_waves = tg.irregularity.profile(
    "aar", run + 4.0, 0.01, seed=profile_seed, track_class=track_class, band=(0.1, 50.0)
)
rms_short = pd.Series(
    {
        name: float(
            tg.timedomain.records.run_indicators(
                tg.timedomain.simulate(
                    vehicles[name],
                    track,
                    speed,
                    irregularity=short_waves,
                    distance=run,
                    time_step=time_step,
                    record_every=record_every,
                )
            )["body_acceleration_rms"]
        )
        for name in names
    }
)
print(
    f"profile without wavelengths above 10 m (rms {float(short_waves.std()) * 1e3:.2f} mm instead of "
    f"{float(profile.std()) * 1e3:.2f} mm): car body rms [m/s2] "
    + ", ".join(f"{short[n]} {rms_short[n]:.3f}" for n in names)
)
check.add(
    "without the wavelengths above 10 m the car body acceleration is lower, every vehicle",
    bool((rms_short < rms).all()),
    computed={short[n]: rms_short[n] / rms[n] for n in names},
    expected="ratio < 1",
    source=f"the body modes (0.9-2.2 Hz) answer to 13-32 m at 100 km/h ({K12} Table 2)",
)
if present("thalys"):
    check.add(
        "without the long wavelengths the Thalys still gives the lowest car body acceleration",
        rms_short.idxmin() == role["thalys"],
        computed=f"lowest: {short[rms_short.idxmin()]}",
        expected="Thalys HST",
        source=f"{K12} Figure 3",
    )

# %% [markdown]
# **Rail deflection** (the paper: the axle load is clearly the main parameter; the Thalys and the freight train give
# the highest levels). In the model the peak deflection follows the axle load: the freight train (193 kN) the
# highest, then the Thalys, both above the Corail, and the three heavy vehicles far above the two light ones; per
# unit axle load it varies little (the dynamic part of the contact force adds to the static). The tram and the ICE
# differ by 5 % in axle load, less than the dynamic part, so their order is left unchecked (it swaps with the
# profile's random phases). **Heavier vehicles give larger ground vibration**: the two light vehicles (tram and ICE,
# 51-54 kN, wheelsets of 320-500 kg) lie below the three heavy ones (120-193 kN, 1200-2027 kg) at every distance, in
# PPV and in KB_F,max.

# %%
peak, load = track_table["rail_deflection_peak_mm"], vehicle_table["axle_load_kN"]
print(
    "peak rail deflection [mm]: "
    + ", ".join(f"{short[n]} {peak[n]:.3f} ({peak[n] / load[n] * 100:.3f} per 100 kN)" for n in names)
)
if present("tram", "ice", "corail", "thalys", "freight"):
    light, heavy = [role["tram"], role["ice"]], [role["freight"], role["thalys"], role["corail"]]
    check.add(
        "the peak rail deflection follows the axle load: freight train, Thalys, Corail",
        list(peak.nlargest(3).index) == list(load.nlargest(3).index) == heavy,
        computed=", ".join(short[n] for n in peak.nlargest(3).index),
        expected="freight train, Thalys HST, Corail",
        source=f"{K12} Figure 4",
    )
    check.add(
        "the two light vehicles deflect the rail less than the three heavy ones",
        peak[light].max() < peak[heavy].min(),
        computed=f"largest light {peak[light].max():.3f} mm, smallest heavy {peak[heavy].min():.3f} mm",
        expected="light < heavy",
        source=f"{K12} Figure 4",
    )
    for frame, label in ((ppv, "PPV"), (kb, "KB_F,max")):
        top_light, low_heavy = frame[light].max(axis=1), frame[heavy].min(axis=1)
        print(
            f"{label}: largest of the light vehicles {np.round(top_light.values, 3)}, smallest of the heavy "
            f"{np.round(low_heavy.values, 3)} mm/s"
        )
        check.add(
            f"the light vehicles give less {label} than the heavy ones at every distance",
            bool((top_light < low_heavy).all()),
            computed=f"light / heavy at most {(top_light / low_heavy).max():.3g}",
            expected="< 1",
            source=f"{K12} section 4.1",
        )

# %% [markdown]
# **The Thalys is the worst, the freight train moderate** (the paper: the Thalys gives the highest ground vibration
# in PPV and KB_F,max, "in contrast to the freight train, the heaviest but generating reasonable ground
# vibrations"). The model agrees: the Thalys is the highest at every distance, and the freight train, with the
# largest axle load, stays below it. The paper's reason is that the freight train's bogie mode (38.7 Hz in Table 2)
# coincides with the sleeper-passing frequency (38.6 Hz) and absorbs the track's response there. With Table 2's
# masses and stiffnesses that mode is at 29.1 Hz (wheelset fixed), so in the model it is not tuned to 38.6 Hz; the
# model's reason is in the contact force (`tg.indicators.band_rms` by band): the Thalys, with the heaviest wheelset
# (2027 kg) on the softest primary suspension (1.15 MN/m), puts the largest dynamic force into the band of the
# sleeper-passing frequency and of the wheelset's resonance on the track, 25-50 Hz, which the ground carries to the
# receivers; the freight train's dynamic force lies mostly below 10 Hz (car body and bogie on its stiff primary
# suspension, 22.8 MN/m), where the ground velocity is small and the KB weighting removes it.

# %%
bands = [(0.0, 10.0), (10.0, 25.0), (25.0, 50.0), (50.0, 150.0)]
band_table = pd.DataFrame(
    {
        f"{lo:g}-{hi:g} Hz": [
            tg.indicators.band_rms(runs[n]["contact_force"].isel(wheelset=0), lo, hi) / 1e3 for n in names
        ]
        for lo, hi in bands
    },
    index=[short[n] for n in names],
)
print(f"rms of the contact force's variation by band [kN]\n{band_table.round(2)}")
if present("thalys", "freight"):
    thalys, freight = role["thalys"], role["freight"]
    for frame, label in ((ppv, "PPV"), (kb, "KB_F,max")):
        worst = frame.idxmax(axis=1)
        print(
            f"{label}: the highest at {distances.tolist()} m: {[short[n] for n in worst]}; Thalys / freight "
            f"{np.round((frame[thalys] / frame[freight]).values, 2)}"
        )
        check.add(
            f"the Thalys gives the highest {label} at every distance",
            bool((worst == thalys).all()),
            computed=", ".join(short[n] for n in worst),
            expected="Thalys HST everywhere",
            source=f"{K12} section 4.1",
        )
        check.add(
            f"the freight train's {label} stays below the Thalys's",
            bool((frame[freight] < frame[thalys]).all()),
            computed=f"freight / Thalys at most {(frame[freight] / frame[thalys]).max():.3g}",
            expected="< 1",
            source=f"{K12} section 4.1",
        )
    band = band_table.loc[[short[freight], short[thalys]]]
    check.add(
        "the Thalys puts the largest dynamic force into 25-50 Hz",
        band_table["25-50 Hz"].idxmax() == short[thalys],
        computed=f"largest: {band_table['25-50 Hz'].idxmax()}",
        expected="Thalys HST",
        source=f"the model's reason for {K12} section 4.1 (above)",
    )
    check.add(
        "the freight train's dynamic force lies mostly below 10 Hz",
        band.iloc[0]["25-50 Hz"] < band.iloc[1]["25-50 Hz"] and band.iloc[0]["0-10 Hz"] == band_table["0-10 Hz"].max(),
        computed=f"{band.iloc[0]['0-10 Hz']:.3g} kN "
        f"below 10 Hz (the largest), {band.iloc[0]['25-50 Hz']:.3g} kN in 25-50 Hz",
        expected="the largest below 10 Hz, below the Thalys in 25-50 Hz",
        source=f"the model's reason for {K12} section 4.1 (above)",
    )

# %% [markdown]
# **Corail and freight train in KB_F,max** (the paper: their levels "converge to the same values", Figure 5(c)). In
# the model they are of the same order but do not meet: the Corail's KB_F,max stays some 20-40 % above the freight
# train's (more so in the fast run, whose propagation stops at a lower frequency), while their PPVs, over this
# profile, are closer. The check is what the model supports: the two within a factor of 1.6 at every distance, and
# nearer to each other than the freight train is to the Thalys.
#
# **Levels.** The model's PPV at 2 m, about 2-10 mm/s, is several times the paper's (the axes of Figure 5(a) read
# 1-2 mm/s), and it falls more slowly with distance: by 3-4.5 from 2 to 15 m, where the axes of Figure 5(b) span 0.1
# to about 2 mm/s over 2-14 m, roughly a decade. Part is the excitation (the profile, as for the car body: the
# contact force's standard deviation is 13-21 % of the static load here), part the soil's damping: [Kouroussis2012]
# damps its finite element soil viscously (beta = 0.0003 s, a loss factor 2 pi f beta of 0.07 at the 38.6 Hz of the
# sleeper passing and 0.19 at 100 Hz), which attenuates the higher frequencies with distance much more than the
# constant loss factor 0.05 used here; its finite element mesh also filters the high frequencies. The trends, not
# the levels, are what this notebook compares.

# %%
if present("corail", "freight", "thalys"):
    corail = role["corail"]
    ratio_kb, ratio_ppv = kb[corail] / kb[freight], ppv[corail] / ppv[freight]
    print(
        f"Corail / freight: KB_F,max {np.round(ratio_kb.values, 2)}, PPV {np.round(ratio_ppv.values, 2)}; "
        f"Thalys / Corail KB_F,max {np.round((kb[thalys] / kb[corail]).values, 2)}"
    )
    check.add(
        "the Corail's and the freight train's KB_F,max are within a factor of 1.6",
        bool(((ratio_kb > 1 / 1.6) & (ratio_kb < 1.6)).all()),
        computed=ratio_kb.values,
        expected="1/1.6 ... 1.6",
        source=f"{K12} Figure 5(c)",
    )
    check.add(
        "the Corail's KB_F,max is nearer the freight train's than the Thalys's is",
        bool((np.abs(np.log(ratio_kb)) < np.abs(np.log(kb[thalys] / kb[freight]))).all()),
        expected="nearer",
        computed=f"Corail / freight {np.round(ratio_kb.values, 2)}, Thalys / freight "
        f"{np.round((kb[thalys] / kb[freight]).values, 2)}",
        source=f"{K12} Figure 5(c)",
    )
if distances.size > 1:
    print(
        f"PPV at {distances[0]:g} m / at {distances[-1]:g} m: " + ", ".join(f"{short[n]} {decay[n]:.2f}" for n in names)
    )
print(
    "contact force std / static load: "
    + ", ".join(f"{short[n]} {track_table.loc[n, 'contact_force_std_kN'] / load[n]:.3f}" for n in names)
)
check.finish(out_path.with_name("vehicle_types_checks.csv"))
