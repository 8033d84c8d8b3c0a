# %% [markdown]
# # The Brussels tram: seed 004 (Tables 2-3, Figures 8-12)
#
# The T2000 tram on the Haren site: the track of seed 004 Table 2 (`tg.timedomain.seed004_track`, digits
# restored, on the foundation of eqs. 9-10) and the five layers over a half-space of Table 3
# (`tg.examples.seed004_ground`). Two steps, as in the seed:
#
# 1. vehicle and track in time (`tg.timedomain.simulate`) over
#    - the **plate defect** of seed 004 eq. (4) (10 mm high, 50 mm long, the digits the extraction lost read as
#      in `tg.irregularity.plate_defect`), welded on a rail of AAR class 3 (the Haren rail, section 4.2; the
#      seed adds the local defect to the distributed irregularity, section 3.2);
#    - the **rough rail** alone (AAR class 3, no defect);
# 2. the sleeper forces on the layered ground (`tg.freefield.ground_velocity`), the vertical velocity at the
#    surface 2-20 m from the track, level with the plate, and its PPV (seed 004 Figure 10), speeds 10-70 km/h.
#
# **One car.** `simulate` takes one `tg.Vehicle`: the front car of the database (`T2000 front/rear car`, a
# type I car with the motor wheels on both bogies). Its leading bogie crosses the plate first; its rear
# bogie follows 7.8 m later, so the record holds four impacts, where the whole tram has six (seed 004
# section 4.3). The type I car carries 37.5 kN per axle, not the 8.3 t of the motor axles in seed 004
# Figure 5 (the database entry's note: an articulated tram approximated by two-bogie cars).
#
# **Resilient wheels** (seed 004 section 4.5): the motors sit inside the wheels and are unsprung; a resilient
# wheel puts a soft layer between the tread and the hub, so the motor rides on it. Modelled in the type I car
# as (a) the unsprung mass cut to the tread, taken as the trailer wheels' wheelset mass (160 kg, seed 001
# Table A1) and the rest of the motor wheelset (865 kg) moved onto the bogie frame, so the static axle loads
# do not change; (b) the link from tread to bogie softened to the trailer wheels' primary suspension
# (5.88 MN/m, 6 kN s/m per wheelset): the resilient layer in series with the rubber primary. The seed gives
# neither the layer's stiffness nor the tread's mass; (b) is the softness its statement implies (the motor
# wheels "comparable to the trailing wheels"). The variant with (a) only is run at 30 km/h to show what the
# mass alone does. The reference for the "trailing wheels' level" is the database's trailer-wheel car
# (`T2000 front/rear car (trailer wheels)`).
#
# The transfer functions from the sleepers to the receivers are the expensive part: every run has the same
# length (the defect at the same place), time step and sleepers, so one set, built for the slowest speed's
# record, serves them all. Parameters: `fast` (2 speeds, 3 distances, propagation to 60 Hz), `out_path`
# (the table, CSV; the figures go next to it), the car and its trailer-wheel variant (the resilient wheels are
# made from the two), the track and the ground (your own: see the parameters cell; the checks against seed 004
# are made for its inputs).

# %% tags=["parameters"]
fast = False
out_path = "brussels_tram.csv"
# vehicle, trailer_vehicle: database names (tg.database.vehicle); track, ground: a name ("seed004":
# tg.timedomain.seed004_track; tg.examples.ground); each also a dict of parameters (tg.study.to_plain's form) or
# the path of a YAML file of one (tg.study.vehicle, tg.study.track, tg.study.ground)
vehicle = "T2000 front/rear car"
trailer_vehicle = "T2000 front/rear car (trailer wheels)"
track = "seed004"
ground = "seed004"

# %%
import dataclasses
import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import scipy.fft

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)
dpi = 60 if fast else 150
pd.set_option("display.width", 200)

speeds_kmh = [20.0, 30.0] if fast else [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0]
distances = np.array([2.0, 8.0, 20.0]) if fast else np.array([2.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0])
max_frequency = 60.0 if fast else 100.0  # [Hz] of the ground propagation
half_window = 12.0  # [m]: the sleepers within this of the receivers' x radiate into the ground
record_every = 10   # keep every 10th step (about 2.5 kHz, far above max_frequency)
lead = 3.0          # [m] of rail before the first wheel's impact and after the last one's
dx = 0.002          # [m] profile step (the plate's climb, l0 = 96 mm, in 48 steps)

car = tg.study.vehicle(vehicle)
trailer = tg.study.vehicle(trailer_vehicle)
motor = car.wheelset_mass - trailer.wheelset_mass  # [kg] per wheelset that the resilient layer carries
tread_only = dataclasses.replace(car, wheelset_mass=trailer.wheelset_mass, bogie_mass=car.bogie_mass + 2 * motor,
                                 name="T2000 front car, resilient wheels (tread mass only)")
resilient = dataclasses.replace(tread_only, primary=trailer.primary, name="T2000 front car, resilient wheels")
track = tg.study.track(track)
ground = tg.study.ground(ground)
L = track.sleeper_spacing

length = float(np.ptp(car.wheelset_positions))  # the car's first to last wheelset, 9.5 m
x_plate = round((length + lead) / L) * L        # the wheel meets the plate at a sleeper, 12.96 m
plate_length = 2 * math.sqrt(0.01 * (2 * car.wheel_radius - 0.01)) + 0.05  # 2 l0 + l of eq. (4)
x_receivers = x_plate + plate_length / 2        # receivers level with the plate's middle
run = x_plate + plate_length + lead             # the rear wheelset ends `lead` past the plate
profile_length = run + length + 1.0
rough = tg.irregularity.profile("aar", profile_length, dx, seed=4, track_class=3)
plate = tg.irregularity.combine(
    tg.irregularity.plate_defect(wheel_radius=car.wheel_radius, start=x_plate, dx=dx, profile_length=profile_length),
    rough)
cases = {  # case -> (vehicle, profile, speeds [km/h])
    "plate": (car, plate, speeds_kmh),
    "rough": (car, rough, speeds_kmh),
    "plate_resilient": (resilient, plate, [30.0] if fast else speeds_kmh),
    "plate_trailer_wheels": (trailer, plate, [30.0] if fast else speeds_kmh),
    "plate_resilient_tread_only": (tread_only, plate, [30.0]),
}
# one time step for all runs (the lightest wheelset's), so that one set of transfer functions fits every record
time_step = min(tg.timedomain.default_time_step(v, track, max(speeds_kmh) / 3.6, dx=dx)
                for v in (car, resilient, trailer))
print(f"plate at x = {x_plate:.2f} m ({plate_length * 1e3:.0f} mm of wheel path), receivers at x = "
      f"{x_receivers:.2f} m, {distances.tolist()} m from the track; run {run:.2f} m; time step {time_step:.3e} s; "
      f"AAR class 3 profile rms {float(rough.std()) * 1e3:.2f} mm")
pd.DataFrame({v.name: {"wheelset_mass_kg": v.wheelset_mass, "bogie_mass_kg": v.bogie_mass,
                       "primary_stiffness_MN_m": v.primary.stiffness / 1e6,
                       "axle_load_kN": float(v.wheelset_loads[0]) / 1e3}
              for v in (car, tread_only, resilient, trailer)}).T

# %% [markdown]
# ## Step 1: vehicle and track in time

# %%


def distance(speed_kmh):
    """The run [m] at this speed: `run`, lengthened by less than a step so that it takes a whole number of
    `record_every` time steps (every record then has the same sampling step, to the last digit, as the
    transfer functions need)."""
    c = speed_kmh / 3.6
    return math.ceil(run / (c * time_step * record_every)) * record_every * time_step * c


runs = {(case, s): tg.timedomain.simulate(vehicle, track, s / 3.6, irregularity=profile, distance=distance(s),
                                          time_step=time_step, record_every=record_every)
        for case, (vehicle, profile, speeds) in cases.items() for s in speeds}
track_rows = {key: {"peak_contact_force_kN": float(ds["contact_force"].max()) / 1e3,
                    "contact_loss_s": float(ds["contact_loss"].max()),
                    "newton_failures": int(ds.attrs.get("newton_failures", 0))} for key, ds in runs.items()}
track_table = pd.DataFrame(track_rows).T
track_table.index.names = ["case", "speed_km_h"]
track_table.round(3)

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
for ax, s in zip(axes, (speeds_kmh[0], 30.0)):
    ds = runs["plate", s]
    for w in ds["wheelset"].values:
        ax.plot(ds["wheelset_position"].sel(wheelset=w) - x_plate, ds["contact_force"].sel(wheelset=w) / 1e3,
                lw=0.7, label=f"wheelset {w}")
    ax.set(title=f"{s:g} km/h", xlabel="wheelset position past the plate [m]", xlim=(-0.5, 2.0))
axes[0].set_ylabel("contact force [kN]")
axes[0].legend(fontsize=8)
fig.suptitle("Wheel-rail force over the plate, front car")
fig.tight_layout()
fig.savefig(out_path.with_name("tram_contact_force.png"), dpi=dpi, bbox_inches="tight")
plt.show()

# %% [markdown]
# ## Step 2: the sleeper forces through the ground
#
# The record starts with the car standing in static equilibrium (its loads on the sleepers as if applied long
# before, which is what `ground_velocity` assumes) and ends with the rear wheelset 3 m past the plate. Every
# run has the same sleepers and the same sampling step, so the transfer functions built here for the slowest
# (longest) record serve them all.

# %%
first = runs["plate", speeds_kmh[0]]  # the slowest speed: the longest record
near = np.flatnonzero(np.abs(first["sleeper_position"].values - x_receivers) <= half_window)
sources = np.c_[first["sleeper_position"].values[near], np.zeros(near.size)]
receivers = np.c_[np.full(distances.size, x_receivers), distances]
step = float(first["time"][1] - first["time"][0])
span = float(first["time"][-1] - first["time"][0]) + step
r_max = float(np.hypot(receivers[None, :, 0] - sources[:, None, 0], receivers[None, :, 1]).max())
record = span + 4 * r_max / ground.min_rayleigh_speed + 0.5  # the padding ground_velocity adds
duration = scipy.fft.next_fast_len(math.ceil(record / step), real=True) * step
transfer = tg.freefield.transfer(ground, sources, receivers, duration=duration, max_frequency=max_frequency)
print(transfer)
assert all(np.array_equal(ds["sleeper_position"].values[near], sources[:, 0]) for ds in runs.values())

# %%
velocity = {key: tg.freefield.ground_velocity(ds["sleeper_force"].isel(sleeper=near), ground, receivers,
                                              max_frequency=transfer.max_frequency, transfer_functions=transfer)["w"]
            for key, ds in runs.items()}
ppv = pd.DataFrame({key: tg.indicators.ppv(w).values * 1e3 for key, w in velocity.items()}, index=distances).T
ppv.index.names = ["case", "speed_km_h"]
ppv.columns.name = "distance_m"
print("vertical PPV [mm/s]")
ppv.round(3)

# %% [markdown]
# ### Ground velocity at 2 m (seed 004 Figures 8, 9 and 12)

# %%
fig, axes = plt.subplots(1, 3, figsize=(14, 4), sharey=True)
for ax, s in zip(axes[:2], (speeds_kmh[0], 30.0)):
    w = velocity["plate", s].isel(receiver=0)
    ax.plot(w["time"], w * 1e3, lw=0.6)
    ax.set(title=f"plate, {s:g} km/h", xlabel="time [s]")
t_hit = (x_plate - length) / (30.0 / 3.6)  # the leading wheelset meets the plate
for case, label in (("plate", "original"), ("plate_resilient", "resilient wheels"),
                    ("plate_trailer_wheels", "trailer-wheel car")):
    w = velocity[case, 30.0].isel(receiver=0)
    axes[2].plot(w["time"] - t_hit, w * 1e3, lw=0.6, label=label)
axes[2].set(title="30 km/h, leading bogie", xlabel="time from the first impact [s]", xlim=(-0.1, 0.5))
axes[2].legend(fontsize=8)
axes[0].set_ylabel(f"vertical velocity at {distances[0]:g} m [mm/s]")
fig.suptitle("Vertical ground velocity at 2 m from the track, front car over the plate")
fig.tight_layout()
fig.savefig(out_path.with_name("tram_ground_velocity.png"), dpi=dpi, bbox_inches="tight")
plt.show()

# %% [markdown]
# ### PPV against distance and speed (seed 004 Figure 10)

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for ax, case, title in ((axes[0], "plate", "(a) over the plate defect"), (axes[1], "rough", "(b) rough rail")):
    for s in speeds_kmh:
        ax.semilogy(distances, ppv.loc[(case, s)], "o-", ms=3, label=f"{s:g} km/h")
    ax.set(title=title, xlabel="distance from the track [m]", ylabel="PPV [mm/s]")
    ax.legend(fontsize=7)
fig.suptitle("Vertical PPV, front car of the T2000 (seed 004 Figure 10)")
fig.tight_layout()
fig.savefig(out_path.with_name("tram_ppv.png"), dpi=dpi, bbox_inches="tight")
plt.show()

# %% [markdown]
# ## The table
#
# One row per case, speed and distance.

# %%
vehicles = {case: vehicle.name for case, (vehicle, _, _) in cases.items()}
result = ppv.stack().rename("ppv_mm_s").reset_index().join(track_table, on=["case", "speed_km_h"])
result.insert(1, "vehicle", result["case"].map(vehicles))
result["speed_m_s"] = result["speed_km_h"] / 3.6
result["max_frequency_Hz"] = transfer.max_frequency
result["plate_height_mm"] = np.where(result["case"].str.startswith("plate"), 10.0, 0.0)
result.to_csv(out_path, index=False)
print(f"wrote {len(result)} rows to {out_path}")
ppv.round(2)

# %% [markdown]
# ## Checks: the trends seed 004 states
#
# **PPV falls with distance** (seed 004 Figure 10: "regularly decreases ... with the distance"). Over the
# plate it falls from each distance to the next, every case and speed. Over the rough rail it falls overall
# (the farthest receiver well below the nearest, a negative slope in log-log), but not at every step at every
# speed (in the full run it rises from 4 to 6 m at 50 km/h and from 2 to 4 m at 60 km/h): the forces come from
# every sleeper of the 24 m window, not from one point level with the receivers, and reach the receivers
# through the layered ground with different paths; the bump was not analysed further.

# %%
for key, row in ppv.iterrows():
    slope = np.polyfit(np.log(distances), np.log(row.values), 1)[0]
    print(f"{key[0]:27s} {key[1]:4g} km/h: PPV {np.round(row.values, 3)} mm/s, log-log slope {slope:.2f}")
    assert row.values[-1] < 0.5 * row.values[0] and slope < 0, key
    if key[0].startswith("plate"):
        assert np.all(np.diff(row.values) < 0), key

# %% [markdown]
# **Over the plate, PPV against speed.** Seed 004 (section 4.4, measured and computed): PPV falls as the speed
# rises from 20 to 30 km/h, and goes on falling to 70 km/h. **The model disagrees**: its PPV rises from
# 20 to 30 km/h at every distance, and the lowest speed does not give the largest PPV (in the full run it rises
# from 10 to 60 km/h and levels off at 70 km/h). The seed's reason is the
# spectrum of the defect seen in time, `H(f) = H_x(f / v) / v`: for a linear response, the level at a
# vehicle mode (the bogie pitch, 26.6 Hz) falls as `1/v`. That holds only where the defect is short against
# the wavelength, `f < v / (2 l0 + l)`: 23 Hz at 20 km/h for the 0.24 m of wheel path over this plate, so
# most of the band the ground carries (to 60-100 Hz) lies above it, where the input grows with speed. And the
# response is not linear: the 10 mm plate throws the wheels off the rail (the table's contact loss), the
# impact on the step up grows with the vertical speed `v dh/dx` that the edge imposes on the wheel, and the
# peak contact force doubles from 20 to 30 km/h. Lower plates (1-5 mm, tried while writing this notebook)
# do not change that: from 20 to 30 km/h the PPV stays level (within a few per cent) or rises. What the model and physics support, and the
# check: PPV over the plate does not fall from 20 to 30 km/h.

# %%
low, high = ppv.loc[("plate", 20.0)], ppv.loc[("plate", 30.0)]
force = track_table["peak_contact_force_kN"]
print(f"plate: PPV at 20 km/h {np.round(low.values, 2)}, at 30 km/h {np.round(high.values, 2)} mm/s "
      f"(ratio {np.round((high / low).values, 2)}); peak contact force {force['plate', 20.0]:.0f} and "
      f"{force['plate', 30.0]:.0f} kN; seed 004: PPV falls")
assert (high > low).all()
assert force["plate", 30.0] > force["plate", 20.0]
plate_by_speed = ppv.loc["plate"]
print(f"plate, PPV at {distances[0]:g} m against speed: "
      + ", ".join(f"{s:g} km/h {plate_by_speed.loc[s].iloc[0]:.1f}" for s in speeds_kmh))
assert plate_by_speed.iloc[:, 0].idxmax() != speeds_kmh[0]

# %% [markdown]
# **Rough rail: PPV rises with speed** (seed 004 Figure 10(b): the PSD seen in time grows with speed, and the
# quasi-static part with it). The model agrees, between the lowest and the highest speed at every distance.

# %%
slow, quick = ppv.loc[("rough", speeds_kmh[0])], ppv.loc[("rough", speeds_kmh[-1])]
print(f"rough rail: PPV at {speeds_kmh[0]:g} km/h {np.round(slow.values, 3)}, at {speeds_kmh[-1]:g} km/h "
      f"{np.round(quick.values, 3)} mm/s (ratio {np.round((quick / slow).values, 2)})")
assert (quick > slow).all()

# %% [markdown]
# **The defect dominates** (seed 004: the rough rail's level "is indeed smaller than the one imposed by the
# local defect but, at high speed, the order of magnitude becomes the same"). The model has the rough rail
# below the plate at every speed and distance, and the gap narrows as the speed rises (the rough rail's PPV
# grows faster with speed than the plate's), but in the full run it is still 7-25 times at 70 km/h, not the
# same order: the plate's PPV rises with speed instead of falling towards the rough rail's. The check: the
# rough rail below the plate everywhere, and the median ratio over the distances smaller at the highest speed
# than at the lowest. Levels: the model's PPV over the plate (about 100-400 mm/s at 2 m in the full run) is
# far above what seed 004 reports (its figures are lost; it says the defect's levels "widely exceed" the
# DIN 4150-3 and SN 640312a limits, of order 5-20 mm/s); over the rough rail 1-17 mm/s at 2 m. The
# plate's height, read as 10 mm from "1" (the extraction drops zeros), is the least certain input: 1 mm would
# bring the levels near the seed's order.

# %%
plate_pv = ppv.loc["plate"]
rough_pv = ppv.loc["rough"]
ratio = plate_pv / rough_pv
print(f"plate / rough rail PPV: at {speeds_kmh[0]:g} km/h {np.round(ratio.iloc[0].values, 1)}, at "
      f"{speeds_kmh[-1]:g} km/h {np.round(ratio.iloc[-1].values, 1)}")
assert (ratio > 1).all().all()
print(f"median over the distances: {ratio.iloc[0].median():.1f} at {speeds_kmh[0]:g} km/h, "
      f"{ratio.iloc[-1].median():.1f} at {speeds_kmh[-1]:g} km/h")
assert ratio.iloc[-1].median() < ratio.iloc[0].median()

# %% [markdown]
# **Resilient wheels** (seed 004 section 4.5, Figure 12, 30 km/h: the motor wheels with resilient wheels give
# a level comparable to the trailing wheels'). The model agrees: with the motors sprung on the resilient layer
# the PPV falls several times at every distance, to within a factor 2 of the trailer-wheel car's; cutting the
# unsprung mass alone (the tread-only variant, the stiff rubber primary kept) gives a smaller reduction, since
# the 44 MN/m primary still ties the bogie, now carrying the motors, to the wheel below 80 Hz.

# %%
orig, res, trail = (ppv.loc[(c, 30.0)] for c in ("plate", "plate_resilient", "plate_trailer_wheels"))
tread = ppv.loc[("plate_resilient_tread_only", 30.0)]
print(f"30 km/h over the plate, PPV [mm/s]: original {np.round(orig.values, 2)}, tread mass only "
      f"{np.round(tread.values, 2)}, resilient {np.round(res.values, 2)}, trailer wheels {np.round(trail.values, 2)}")
print(f"original / resilient {np.round((orig / res).values, 2)}; resilient / trailer wheels "
      f"{np.round((res / trail).values, 2)}")
assert (orig / res > 2).all()
assert ((res / trail > 0.5) & (res / trail < 2)).all()
assert (tread < orig).all() and (res < tread).all()
if not fast:
    res_all, orig_all = ppv.loc["plate_resilient"], ppv.loc["plate"]
    print(f"every speed, original / resilient at {distances[0]:g} m: "
          f"{np.round((orig_all.iloc[:, 0] / res_all.iloc[:, 0]).values, 2)}")
    assert (res_all < orig_all).all().all()
assert (track_table["newton_failures"] == 0).all()
