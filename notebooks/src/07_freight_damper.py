# %% [markdown]
# # The Shimms freight wagon of seed 002: the vertical damper, tare and laden
#
# Seed 002 runs a Shimms wagon (Tables 1-2: 22 t tare or 100 t laden body, 2070 kg bogie frames, 1500 kg
# wheelsets, primary springs of 6.17e5 N/m, bogies pinned to the body) at 160 km/h over three rail
# irregularities, with and without its vertical dampers, and shows the front wheelset's force and the primary
# suspension's (PS) force and displacement against time (its Figures 10-23). It concludes that "the damper
# maintains the road-track contact and reduces the solicitations transmitted to the track". This notebook
# runs the same twelve cases with the time-domain model (`tg.timedomain.simulate`: the multibody wagon on the
# discretely supported rail, non-linear unilateral Hertz contact):
#
# - the wagon, tare and laden, damper on and off: `tg.timedomain.seed002_wagon` (the database's Shimms
#   entries, TGV type III);
# - the irregularities of seed 002 section 3.1: a smoothed ramp of 5 mm over 1 m (a step up that stays up),
#   a sinusoid of 1 mm amplitude and 5 m wavelength, and a random profile of the PSD of its eq. (36)
#   ("fra", low irregularity level A_v = 4.032e-7);
# - the speed 160 km/h (44.4 m/s).
#
# What is assumed, because seed 002 does not give it:
#
# - **the damper law**: seed 002 treats the vertical dampers as non-linear viscous elements with the law of
#   its Figure 7, which the extraction lost. `tg.timedomain.SEED002_DAMPER` is an assumed hydraulic damper
#   (30 kN s/m up to a blow-off at 0.1 m/s, 5 kN s/m beyond), one per wheelset, in parallel with its
#   primary spring;
# - **the track**: seed 002 gives none; this is the ballasted track of seed 003
#   (`tg.timedomain.seed003_track()`);
# - the ramp's curve (a half cosine), the sinusoid's start and number of waves (it fills the run), and the
#   random profile's phases (`psd_seed`); seed 002's Figures 9, 14 and 19 are lost;
# - the run lengths: seed 002 runs 20 s (889 m); here a run ends once the wagon's response to a local
#   defect has been seen (and the random profile is shorter), to keep the notebook quick.
#
# Parameters: `fast` (shorter runs), `out_path` (the table, CSV; the figures go next to it), the `track` (your
# own: see the parameters cell; the checks are made for the seed 003 track), the speed and the random profile.
# The wagons are seed 002's (`tg.timedomain.seed002_wagon`, tare and laden, with and without the damper): the
# notebook compares them. Wagon and track only: nothing here propagates into the ground.

# %% tags=["parameters"]
fast = False
out_path = "freight_damper.csv"
# track: a name ("seed003": tg.timedomain.seed003_track), a dict of parameters (tg.study.to_plain's form) or the
# path of a YAML file of one (tg.study.track)
track = "seed003"
speed = 160 / 3.6
psd_seed = 2
roughness = "low"

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)
dpi = 60 if fast else 150
track = tg.study.track(track)
wagons = {(load, damper): tg.timedomain.seed002_wagon(laden=load == "laden", damper=damper)
          for load in ("tare", "laden") for damper in (True, False)}
wagon = wagons["tare", True]
wheelbase = 2 * (wagon.bogie_half_spacing + wagon.wheelset_half_spacing)
# run lengths [m]: the rear wheelset starts at x = 0, the front one at the wheelbase (8.8 m)
distance = {"ramp": 35.0, "sinusoid": 30.0, "psd": 40.0} if fast else {"ramp": 60.0, "sinusoid": 80.0, "psd": 150.0}
ramp_start, sinusoid_start, dx = 20.0, 10.0, 0.01
print(f"{wagon.name}: wheelbase {wheelbase:g} m; speed {speed:.2f} m/s; runs {distance} m")
for (load, damper), w in wagons.items():
    nf = tg.vehicle.natural_frequencies(w)
    print(f"{load:5s} damper {'on ' if damper else 'off'}: body bounce {float(nf[0]):.2f} Hz "
          f"({nf['dominant_dof'].values[0]}), primary damping {w.primary.damping:.3g} N s/m at rest")

# %% [markdown]
# ## The inputs: the assumed damper law and the three irregularities (seed 002 Figures 7, 9, 14, 19)


# %%
def irregularity(kind):
    """The rail profile of one case, long enough for every wheelset's path."""
    length = distance[kind] + wheelbase + 2.0
    if kind == "ramp":
        return tg.irregularity.ramp(height=0.005, length=1.0, start=ramp_start, dx=dx, profile_length=length)
    if kind == "sinusoid":
        return tg.irregularity.sinusoid(amplitude=0.001, wavelength=5.0, start=sinusoid_start, dx=dx,
                                        profile_length=length)
    return tg.irregularity.profile("fra", length, dx, seed=psd_seed, roughness=roughness)


profiles = {kind: irregularity(kind) for kind in distance}
velocities, forces = (np.array(v) for v in tg.timedomain.SEED002_DAMPER)
fig, axes = plt.subplots(1, 4, figsize=(15, 3.2))
rate = np.linspace(-0.5, 0.5, 201)
# the table is extended linearly beyond its last point and by odd symmetry (tg.Suspension.damper_curve)
law = np.sign(rate) * np.interp(np.abs(rate), velocities, forces)
axes[0].plot(rate, law / 1e3, "k")
axes[0].plot(rate, 30e3 * rate / 1e3, ":", color="grey", label="30 kN s/m")
axes[0].set(title="damper law (ASSUMED: Fig. 7 lost)", xlabel="elongation rate [m/s]", ylabel="force [kN]",
            ylim=(-5, 5))
axes[0].legend()
for ax, (kind, p) in zip(axes[1:], profiles.items()):
    ax.plot(p["distance"], p * 1e3)
    ax.set(title=kind, xlabel="distance [m]", ylabel="height [mm]")
fig.tight_layout()
fig.savefig(out_path.with_name("inputs.png"), dpi=dpi)
plt.show()

# %% [markdown]
# ## The runs
#
# Twelve simulations. From each: the front wheelset's contact force (both wheels), the time out of contact
# of every wheelset, the car body's acceleration, and the front primary suspension's elongation `e` (the
# row of `tg.vehicle.assemble`, positive when the wheelset moves down from the bogie) and its force
# `-(k e + F_d(de/dt))`, compression positive: the spring's part and the damper's part (the law above).
# The static equilibrium is the start: the PS force starts at the static share of the sprung weight.
# Every second time step is kept (`record_every=2`, 13 kHz; the contact loss is counted at every step).
#
# The sinusoid starts at 0 with its full slope, a kink in the rail that the wheel meets like a small ramp
# (the peak near t = 0.03 s in its figure). The table's force and PS numbers for the sinusoid are taken
# once the front wheelset is two wavelengths past the start (x > 20 m), so that they describe the
# undulation; the entry peak is printed apart. The ramp and the random profile count the whole run, and the
# time out of contact is always the whole run's.


# %%
def primary_force(vehicle, ds, wheelset=0):
    """The front primary suspension's elongation [m] and its rate [m/s], its spring's and damper's forces [N].

    Forces positive in compression.
    """
    _, springs, _ = tg.vehicle.assemble(vehicle)
    suspension, row = springs[wheelset]
    elongation = ds["displacement"].values @ row
    rate = ds["velocity"].values @ row
    damper = np.zeros_like(rate)
    if suspension.damper_curve is not None:
        # np.interp holds the end values: the rates must stay inside the table (+-1 m/s)
        assert np.abs(rate).max() < suspension.damper_curve[0][-1], np.abs(rate).max()
        damper = np.interp(rate, *suspension.damper_curve)
    return elongation, rate, -suspension.stiffness * elongation, -damper


window_start = {"ramp": 0.0, "sinusoid": sinusoid_start + 2 * 5.0, "psd": 0.0}  # front wheelset position [m]
runs, rows = {}, []
for kind, run_length in distance.items():
    for (load, damper), vehicle in wagons.items():
        ds = tg.timedomain.simulate(vehicle, track, speed, irregularity=profiles[kind], distance=run_length,
                                    record_every=2)
        front = ds["contact_force"].sel(wheelset=1).values
        static = ds.attrs["static_wheelset_load"][0]
        elongation, rate, spring, damping = primary_force(vehicle, ds)
        ps = spring + damping
        body = ds["acceleration"].sel(dof="body_bounce").values
        runs[kind, load, damper] = {"time": ds["time"].values, "force": front, "ps_force": ps,
                                    "ps_damper": damping, "ps_travel": elongation - elongation[0]}
        inside = ds["wheelset_position"].sel(wheelset=1).values >= window_start[kind]
        rows.append({
            "irregularity": kind, "load": load, "damper": "on" if damper else "off",
            "window_start_m": window_start[kind], "static_load_kN": static / 1e3,
            "front_max_kN": front[inside].max() / 1e3, "front_min_kN": front[inside].min() / 1e3,
            "front_dynamic_rms_kN": np.sqrt(np.mean((front[inside] - static) ** 2)) / 1e3,
            "front_max_whole_run_kN": front.max() / 1e3,
            **{f"loss_ws{int(w)}_ms": 1e3 * float(ds["contact_loss"].sel(wheelset=w)) for w in ds["wheelset"]},
            "ps_force_max_kN": ps[inside].max() / 1e3, "ps_force_min_kN": ps[inside].min() / 1e3,
            "ps_damper_max_kN": np.abs(damping[inside]).max() / 1e3, "ps_rate_max": np.abs(rate[inside]).max(),
            "ps_travel_mm": 1e3 * (elongation[inside].max() - elongation[inside].min()),
            "body_acceleration_max": np.abs(body[inside]).max(),
            "newton_failures": ds.attrs["newton_failures"],
        })
        del ds
table = pd.DataFrame(rows)
table.to_csv(out_path, index=False)
print(f"wrote {len(table)} cases to {out_path}")
pd.set_option("display.width", 250)
table.drop(columns=["window_start_m", "newton_failures"]).round(2)

# %% [markdown]
# ## The front wheelset and the primary suspension against time (as seed 002 Figures 10-23)
#
# One figure per irregularity. Top: the front wheelset's force, tare and laden, damper on and off (Figures
# 12-13, 15-17, 20-21), and the front PS travel from its static position (Figures 11, 13, 18, 21, 23).
# Bottom: the front PS force, tare and laden (Figures 10-11, 18, 22-23), and the damper's part of it.


# %%
def case_figure(kind):
    fig, axes = plt.subplots(2, 3, figsize=(16, 7), sharex=True)
    for j, load in enumerate(("tare", "laden")):
        for damper, style in ((True, "-"), (False, "--")):
            r = runs[kind, load, damper]
            label = f"{load}, damper {'on' if damper else 'off'}"
            axes[0, j].plot(r["time"], r["force"] / 1e3, style, lw=0.8, label=label)
            axes[1, j].plot(r["time"], r["ps_force"] / 1e3, style, lw=0.8, label=label)
            axes[0, 2].plot(r["time"], r["ps_travel"] * 1e3, style, lw=0.8, label=label)
            if damper:
                axes[1, 2].plot(r["time"], r["ps_damper"] / 1e3, lw=0.8, label=label)
        axes[0, j].set(title=f"front wheelset, {load}", ylabel="contact force [kN]")
        axes[1, j].set(title=f"front primary suspension force, {load} (compression > 0)", xlabel="time [s]",
                       ylabel="[kN]")
        axes[0, j].legend(fontsize=8)
    axes[0, 2].set(title="front PS travel from static (+ extension)", ylabel="[mm]")
    axes[0, 2].legend(fontsize=8)
    axes[1, 2].set(title="its damper's force (assumed law)", xlabel="time [s]", ylabel="[kN]")
    axes[1, 2].legend(fontsize=8)
    fig.suptitle(f"{kind} at {speed * 3.6:.0f} km/h, seed 003 track")
    fig.tight_layout()
    fig.savefig(out_path.with_name(f"{kind}.png"), dpi=dpi)
    plt.show()


case_figure("ramp")

# %%
case_figure("sinusoid")
entry = table[table["irregularity"] == "sinusoid"].set_index(["load", "damper"])
print("sinusoid, front wheelset: peak at the entry kink / over the undulation [kN]: " + "; ".join(
    f"{load} damper {damper} {r.front_max_whole_run_kN:.1f} / {r.front_max_kN:.1f}"
    for (load, damper), r in entry.iterrows()))

# %%
case_figure("psd")

# %% [markdown]
# ## Checks: what seed 002 states, against the model
#
# Seed 002: "the damper maintains the road-track contact and reduces the solicitations transmitted to the
# track" (over the ramp, its Figures 12-13), and the laden wagon's larger forces.
#
# (1) The damper reduces the solicitations: with the damper the front wheelset's peak force over the ramp
# is lower, and the RMS of its dynamic force is lower in every case.

# %%
cases = table.set_index(["irregularity", "load", "damper"])
for kind in distance:
    for load in ("tare", "laden"):
        on, off = cases.loc[(kind, load, "on")], cases.loc[(kind, load, "off")]
        print(f"{kind:8s} {load:5s}: peak {on.front_max_kN:6.1f} kN with the damper, {off.front_max_kN:6.1f} without; "
              f"dynamic RMS {on.front_dynamic_rms_kN:5.2f} and {off.front_dynamic_rms_kN:5.2f} kN; PS travel "
              f"{on.ps_travel_mm:5.2f} and {off.ps_travel_mm:5.2f} mm")
        assert on.front_dynamic_rms_kN < off.front_dynamic_rms_kN
        assert on.ps_travel_mm < off.ps_travel_mm
        if kind == "ramp":
            assert on.front_max_kN < off.front_max_kN
assert (table["newton_failures"] == 0).all()

# %% [markdown]
# (2) The laden wagon's forces are larger: its static load is 3.4 times the tare's and its largest and
# smallest forces are above the tare's in every case; it never leaves the rail.

# %%
for kind in distance:
    for damper in ("on", "off"):
        tare, laden = cases.loc[(kind, "tare", damper)], cases.loc[(kind, "laden", damper)]
        print(f"{kind:8s} damper {damper:3s}: front max {tare.front_max_kN:6.1f} kN tare, {laden.front_max_kN:6.1f} "
              f"laden; min {tare.front_min_kN:6.1f} and {laden.front_min_kN:6.1f} kN")
        assert laden.front_max_kN > tare.front_max_kN and laden.front_min_kN > tare.front_min_kN
laden = table[table["load"] == "laden"]
loss = table.filter(like="loss_ws")
print(f"laden: smallest front force {laden.front_min_kN.min():.1f} kN, longest loss of contact "
      f"{loss[table['load'] == 'laden'].to_numpy().max():.2f} ms")
assert (laden["front_min_kN"] > 0).all() and (loss[table["load"] == "laden"].to_numpy() == 0).all()

# %% [markdown]
# (3) **Where the model disagrees with seed 002: the damper does not keep the tare wagon on the rail over
# the ramp.** With or without it the tare wagon's wheelsets leave the rail for some 13-16 ms each at the top
# of the ramp, and the damper changes that time by a few per cent only. Over the sinusoid and the random
# profile the tare wagon stays in contact with or without the damper, so neither case shows the damper
# keeping a contact that would be lost without it; nor does the damper raise the smallest force
# consistently (printed below: a little higher with it over the sinusoid and, for the laden wagon, over the
# ramp; a little lower over the random profile; 0 either way for the tare wagon over the ramp).
#
# Why: the loss of contact is the unsprung wheelset's motion on the track's stiffness, at tens of Hz, and the
# primary damper acts on the body's bounce at 0.8-1.6 Hz. Where the ramp's half cosine turns over at its top
# the wheel's path accelerates downward at `H pi^2 c^2 / (2 L^2)`; the wheelset follows only if the load on
# it (the static load, about 79 kN tare) can accelerate its 1500 kg that fast, and the rebound of the
# wheelset from the climb adds to that. The damper's force is a few kN (it blows off at 0.1 m/s in the
# assumed law, and the PS elongation rate reaches about 0.2 m/s), small against the tens of kN of the
# contact's swing; and its coefficient is a few per cent of the critical damping of the wheelset on the
# track. Since the damper law is assumed (seed 002 Figure 7 is lost), a much stiffer damper could change the
# loss time; even so the numbers below show that no primary damper of this size can hold the wheel down.
# The assertions check what the model and this physics support: the tare wagon leaves the rail over the
# ramp with and without the damper, and the damper changes the time out of contact by less than 25 %.

# %%
height, length = 0.005, 1.0
path_acceleration = height * np.pi**2 * speed**2 / (2 * length**2)
receptance = tg.timedomain.track_receptance(track, [1.0], position="sleeper")
track_stiffness = 2 / abs(complex(receptance.values[0]))  # per wheelset: half its force on each rail
for load in ("tare", "laden"):
    on, off = cases.loc[("ramp", load, "on")], cases.loc[("ramp", load, "off")]
    available = on.static_load_kN * 1e3 / wagon.wheelset_mass
    print(f"{load:5s}: ramp crest path acceleration {path_acceleration:.1f} m/s2, static load / wheelset mass "
          f"{available:.1f} m/s2; PS elongation rate up to {on.ps_rate_max:.2f} m/s, damper force at most "
          f"{on.ps_damper_max_kN:.2f} kN ({on.ps_damper_max_kN * 1e3 / wagon.wheelset_mass:.1f} m/s2 on the "
          f"wheelset); body acceleration {on.body_acceleration_max:.2f} m/s2 with the damper, "
          f"{off.body_acceleration_max:.2f} without")
    assert on.body_acceleration_max > off.body_acceleration_max
critical = 2 * np.sqrt(track_stiffness * wagon.wheelset_mass)
print(f"wheelset on the track: static stiffness {track_stiffness:.3g} N/m, frequency "
      f"{np.sqrt(track_stiffness / wagon.wheelset_mass) / (2 * np.pi):.0f} Hz (rail mass neglected), critical "
      f"damping {critical:.3g} N s/m; the damper: {wagon.primary.damping:.3g} N s/m "
      f"({wagon.primary.damping / critical:.1%}), 5e3 N s/m beyond its blow-off ({5e3 / critical:.1%})")
tare_on, tare_off = cases.loc[("ramp", "tare", "on")], cases.loc[("ramp", "tare", "off")]
print(f"tare over the ramp: front wheelset out of contact {tare_on.loss_ws1_ms:.2f} ms with the damper, "
      f"{tare_off.loss_ws1_ms:.2f} ms without; smallest force {tare_on.front_min_kN:.1f} and "
      f"{tare_off.front_min_kN:.1f} kN; body acceleration {tare_on.body_acceleration_max:.2f} and "
      f"{tare_off.body_acceleration_max:.2f} m/s2")
assert tare_on.loss_ws1_ms > 0 and tare_off.loss_ws1_ms > 0
assert abs(tare_on.loss_ws1_ms - tare_off.loss_ws1_ms) < 0.25 * tare_off.loss_ws1_ms
for kind in distance:
    print(f"{kind:8s} smallest front force with / without the damper [kN]: " + "; ".join(
        f"{load} {cases.loc[(kind, load, 'on')].front_min_kN:.1f} / {cases.loc[(kind, load, 'off')].front_min_kN:.1f}"
        for load in ("tare", "laden")))
smooth = table[(table["irregularity"] != "ramp") & (table["load"] == "tare")]
print(f"tare over the sinusoid and the random profile: smallest front force {smooth.front_min_kN.min():.1f} kN, "
      f"longest loss {smooth.filter(like='loss_ws').to_numpy().max():.2f} ms")
assert (smooth.filter(like="loss_ws").to_numpy() == 0).all()

# %% [markdown]
# The damper does what a primary damper does: it shortens the primary suspension's travel (above, by a
# factor of 2 to 5) and lowers the dynamic force a little in every case. Over the ramp it also passes more
# of the wheelset's fast motion to the body: the body's largest acceleration and the PS force's peak are
# higher with the damper (the acceleration asserted above), and so is the body's acceleration over the
# sinusoid, whose 8.9 Hz lies far above the body's bounce, where a damper transmits more than a spring. Over the random profile it depends on the run:
# in the full run (150 m, 3.4 s) the profile's long wavelengths excite the body's bounce and the damper
# lowers the body's largest acceleration; in the fast run (40 m, under one bounce period of the laden
# wagon) the short wavelengths dominate and it raises it (printed below, not asserted). The force on the
# track and ride comfort pull the damping different ways with the excitation, as seed 002's conclusions say
# ("the damping values depend strictly from the load conditions and the damping optimization should be
# performed by statistic way").

# %%
for kind in distance:
    print(f"{kind:8s} largest body acceleration with / without the damper [m/s2]: " + "; ".join(
        f"{load} {cases.loc[(kind, load, 'on')].body_acceleration_max:.2f} / "
        f"{cases.loc[(kind, load, 'off')].body_acceleration_max:.2f}" for load in ("tare", "laden")))
