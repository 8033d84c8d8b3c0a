# %% [markdown]
# # The Shimms freight wagon of [Buonsanti]: the vertical damper, tare and laden
#
# [Buonsanti] runs a Shimms wagon (Tables 1-2: 22 t tare or 100 t laden body, 2070 kg bogie frames, 1500 kg
# wheelsets, primary springs of 6.17e5 N/m, bogies pinned to the body) at 160 km/h over three rail irregularities,
# with and without its vertical dampers, and shows the front wheelset's force and the primary suspension's (PS)
# force and displacement against time (its Figures 10-23). It concludes that "the damper maintains the road-track
# contact and reduces the solicitations transmitted to the track". This notebook runs the same twelve cases with
# the time-domain model (`tg.timedomain.simulate`: the multibody wagon on the discretely supported rail,
# non-linear unilateral Hertz contact): the wagon tare and laden (the database's Shimms entries, TGV type III),
# damper on (`tg.variants.with_primary_damper`: the wagon of `tg.timedomain.seed002_wagon`, the damper law in
# parallel with each wheelset's primary spring) and off; over the irregularities of section 3.1, a smoothed ramp
# of 5 mm over 1 m (a step up that stays up), a sinusoid of 1 mm amplitude and 5 m wavelength, and a random profile
# of the PSD of its eq. (36) ("fra", low irregularity level A_v = 4.032e-7); at 160 km/h (44.4 m/s).
#
# What is assumed, because [Buonsanti] does not give it:
#
# - **the damper law**: [Buonsanti] treats the vertical dampers as non-linear viscous elements with the law of its
#   Figure 7, which the extraction lost. `tg.timedomain.SEED002_DAMPER` is an assumed hydraulic damper (30 kN s/m
#   up to a blow-off at 0.1 m/s, 5 kN s/m beyond), one per wheelset, in parallel with its primary spring;
# - **the track**: [Buonsanti] gives none; this is the ballasted track of [Kouroussis2012]
#   (`tg.timedomain.seed003_track`);
# - the ramp's curve (a half cosine), the sinusoid's start and number of waves (it fills the run), and the random
#   profile's phases (`psd_seed`); [Buonsanti]'s Figures 9, 14 and 19 are lost;
# - the run lengths: [Buonsanti] runs 20 s (889 m); here a run ends once the wagon's response to a local defect has
#   been seen (and the random profile is shorter), to keep the notebook quick.
#
# What [Buonsanti] states is checked on the computed numbers, as a table (`*_checks.csv`), with what the model must
# satisfy on any inputs (no failed Newton step, the static loads, the suspension's static force). Your own site:
# the two wagons (any vehicle with a primary suspension on each wheelset), the damper law, the track (a discretely
# supported one), the speed and the irregularities; the checks table says which checks apply (`applies`) to the
# inputs given. `checks="strict"` stops at the end if a check that applies does not hold. Parameters: `fast`
# (shorter runs), `out_path` (the table, CSV; the figures and the checks go next to it). Wagon and track only:
# nothing here propagates into the ground.

# %% tags=["parameters"]
fast = False
checks = "report"  # "strict": raise at the end if a check that applies does not hold
out_path = "freight_damper.csv"
# tare_vehicle, laden_vehicle: the wagon empty and loaded, each a name (tg.database.vehicle), a dict of parameters
# (tg.study.to_plain's form), the path of a YAML file of one, or YAML text; any vehicle with a primary suspension
# on each wheelset. Each runs with its primary springs alone (damper off) and with the damper in parallel (on)
tare_vehicle = "Shimms wagon (tare)"
laden_vehicle = "Shimms wagon (laden)"
# the damper of each wheelset: ((elongation rates [m/s]), (forces [N])) from (0, 0) up (odd below 0, extended
# linearly beyond the table); None: tg.timedomain.SEED002_DAMPER, assumed ([Buonsanti] Figure 7 is lost)
damper_law = None
# track: a name ("seed003": tg.timedomain.seed003_track), a dict of parameters (tg.study.to_plain's form), the
# path of a YAML file of one, or YAML text; a discretely supported track (tg.timedomain.DiscreteTrack)
track = "seed003"
speed_kmh = 160.0  # [km/h]
ramp_height = 0.005  # [m]: the step up of the ramp
ramp_length = 1.0  # [m] over which it rises
sinusoid_amplitude = 0.001  # [m]
sinusoid_wavelength = 5.0  # [m]
roughness = "low"  # the random profile's level, [Buonsanti] eq. (36): "low", "high" or A_v [m rad]
psd_seed = 2  # the random profile's phases

# %%
import textwrap
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import yaml

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)
pd.set_option("display.width", 250)
track = tg.study.track(track)
if not isinstance(track, tg.timedomain.DiscreteTrack):
    raise ValueError(
        f"this study runs the wagon in time on discrete supports: give a tg.timedomain.DiscreteTrack "
        f"(e.g. 'seed003', or its dict); got a {type(track).__name__}"
    )
tare_wagon = tg.study.vehicle(tare_vehicle)
laden_wagon = tg.study.vehicle(laden_vehicle)
given = {"tare": tare_wagon, "laden": laden_wagon}
if isinstance(damper_law, str):  # from the command line (papermill -p): YAML text, "[[0, 0.1, 1], [0, 3e3, 7.5e3]]"
    damper_law = yaml.safe_load(damper_law)
law = tg.timedomain.SEED002_DAMPER if damper_law is None else damper_law
# each wagon with the damper law in parallel with each primary spring (on), or its springs alone (off)
wagons = {
    (load, damper): tg.variants.with_primary_damper(v, law if damper else None)
    for load, v in given.items()
    for damper in (True, False)
}
speed = float(speed_kmh) / 3.6  # [m/s]
for name, value in (
    ("speed_kmh", speed_kmh),
    ("ramp_height", ramp_height),
    ("ramp_length", ramp_length),
    ("sinusoid_amplitude", sinusoid_amplitude),
    ("sinusoid_wavelength", sinusoid_wavelength),
):
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0; got {value!r}")
wagon = wagons["tare", True]
source_inputs = all(
    [
        tg.checks.is_source(given["tare"], tg.study.vehicle("Shimms wagon (tare)")),
        tg.checks.is_source(given["laden"], tg.study.vehicle("Shimms wagon (laden)")),
        tg.checks.is_source(law, tg.timedomain.SEED002_DAMPER),
        tg.checks.is_source(track, tg.study.track("seed003")),
        tg.checks.is_source(speed_kmh, 160.0),
        tg.checks.is_source([ramp_height, ramp_length], [0.005, 1.0]),
        tg.checks.is_source([sinusoid_amplitude, sinusoid_wavelength], [0.001, 5.0]),
        tg.checks.is_source(roughness, "low"),
        tg.checks.is_source(psd_seed, 2),
    ]
)
check = tg.checks.Checks("Shimms wagon damper", source_inputs=source_inputs, mode=checks)
track_label = (
    "the [Kouroussis2012] track"
    if tg.checks.is_source(track, tg.study.track("seed003"))
    else f"own track (sleepers every {track.sleeper_spacing:g} m)"
)
law_label = "assumed law" if tg.checks.is_source(law, tg.timedomain.SEED002_DAMPER) else "given law"
names = [given[load].name or f"{load} vehicle" for load in ("tare", "laden")]
wagon_label = names[0].split(" (")[0] if names[0].split(" (")[0] == names[1].split(" (")[0] else " / ".join(names)

wheelbase = float(np.ptp(wagon.wheelset_positions))  # the rear wheelset starts at x = 0, the front one here
# where the defects lie [m]: the front wheelset meets the ramp 11.2 m and the sinusoid 1.2 m after the start
# (x = 20 m and 10 m for the Shimms wagon's 8.8 m)
ramp_start, sinusoid_start, dx = wheelbase + 11.2, wheelbase + 1.2, 0.01
# the sinusoid's numbers are taken once the front wheelset is two wavelengths past its start (see below)
window_start = {"ramp": 0.0, "sinusoid": sinusoid_start + 2 * sinusoid_wavelength, "psd": 0.0}
# run lengths [m] (the rear wheelset's travel): past the ramp by 14 m (fast) or 39 m, the sinusoid's window at
# least two wavelengths long
distance = {
    "ramp": max(35.0 if fast else 60.0, ramp_start + ramp_length + (14.0 if fast else 39.0)),
    "sinusoid": max(30.0 if fast else 80.0, window_start["sinusoid"] - wheelbase + 2 * sinusoid_wavelength),
    "psd": 40.0 if fast else 150.0,
}
print(
    f"{given['tare'].name} and {given['laden'].name}: wheelbase {wheelbase:g} m; speed {speed:.2f} m/s on "
    f"{track_label}; runs {distance} m; {'the' if source_inputs else 'not the'} inputs of [Buonsanti]"
)
for (load, damper), w in wagons.items():
    nf = tg.vehicle.natural_frequencies(w)
    print(
        f"{load:5s} damper {'on ' if damper else 'off'}: body bounce {float(nf[0]):.2f} Hz "
        f"({nf['dominant_dof'].values[0]}), primary damping {w.primary.damping:.3g} N s/m at rest"
    )

# %% [markdown]
# ## The inputs: the assumed damper law and the three irregularities ([Buonsanti] Figures 7, 9, 14, 19)


# %%
length = {kind: run + wheelbase + 2.0 for kind, run in distance.items()}  # each profile covers every wheelset's path
profiles = {
    "ramp": tg.irregularity.ramp(
        height=ramp_height, length=ramp_length, start=ramp_start, dx=dx, profile_length=length["ramp"]
    ),
    "sinusoid": tg.irregularity.sinusoid(
        amplitude=sinusoid_amplitude,
        wavelength=sinusoid_wavelength,
        start=sinusoid_start,
        dx=dx,
        profile_length=length["sinusoid"],
    ),
    "psd": tg.irregularity.profile("fra", length["psd"], dx, seed=psd_seed, roughness=roughness),
}
titles = {
    "ramp": f"ramp, {ramp_height * 1e3:g} mm over {ramp_length:g} m",
    "sinusoid": f"sinusoid, {sinusoid_amplitude * 1e3:g} mm, {sinusoid_wavelength:g} m wavelength",
    "psd": f"random profile ([Buonsanti] eq. 36, {roughness})",
}
fig, axes = tg.plotting.figure(2, 2, height=5.4)
rate = np.linspace(-0.5, 0.5, 201)
force = tg.variants.damper_force(wagon.primary, rate)  # the law, as the simulation integrates it
slope = wagon.primary.damping
axes[0, 0].plot(rate, force / 1e3, "k", label=f"the {law_label}")
axes[0, 0].plot(rate, slope * rate / 1e3, ":", color="grey", label=f"{slope / 1e3:.3g} kN s/m (slope at 0)")
axes[0, 0].set(
    title="damper law, assumed ([Buonsanti] Fig. 7 lost)" if law_label == "assumed law" else "damper law, given",
    xlabel="elongation rate [m/s]",
    ylabel="damper force [kN]",
    ylim=(-1.2 * np.abs(force).max() / 1e3, 1.2 * np.abs(force).max() / 1e3),
)
axes[0, 0].legend(fontsize=8)
for ax, (kind, p) in zip(axes.flat[1:], profiles.items()):
    ax.plot(p["distance"], p * 1e3)
    ax.set(title=titles[kind], xlabel="distance along the rail [m]", ylabel="rail height [mm]")
fig.suptitle(
    textwrap.fill(
        f"{wagon_label}: the damper of each wheelset and the three rail irregularities ([Buonsanti] section 3.1)", 90
    ),
    fontsize=11,
)
fig.tight_layout()
tg.plotting.save(fig, out_path.with_name("inputs.png"))
plt.show()

# %% [markdown]
# ## The runs
#
# Twelve simulations. From each: the front wheelset's contact force (both wheels), the time out of contact of every
# wheelset, the car body's acceleration, and the front primary suspension's elongation `e` (positive when the
# wheelset moves down from the bogie) and its force `-(k e + F_d(de/dt))`, compression positive: the spring's part
# and the damper's part (the law above; `tg.timedomain.records.primary_suspension`). The static equilibrium is the
# start: the PS force starts at the static share of the sprung weight. Every second time step is kept
# (`record_every=2`, 13 kHz; the contact loss is counted at every step).
#
# The sinusoid starts at 0 with its full slope, a kink in the rail that the wheel meets like a small ramp (the peak
# near t = 0.03 s in its figure). The table's force and PS numbers for the sinusoid are taken once the front
# wheelset is two wavelengths past the start (x > 20 m), so that they describe the undulation; the entry peak is
# printed apart. The ramp and the random profile count the whole run, and the time out of contact is always the
# whole run's. What the model must satisfy on any inputs: no time step whose Newton iteration failed; the static
# wheelset loads are the wagon's weight shared by its wheelsets (`g M / N`), and at the start, on a flat rail, the
# front primary spring carries that load less the wheelset's own weight. [Buonsanti]'s Tables 1-2 give the static
# wheelset loads: `(body + 2 bogie frames + 4 wheelsets) g / 4`.


# %%
runs, rows, static_checks = {}, [], {}
for kind, run_length in distance.items():
    for (load, damper), vehicle in wagons.items():
        ds = tg.timedomain.simulate(
            vehicle, track, speed, irregularity=profiles[kind], distance=run_length, record_every=2
        )
        front = ds["contact_force"].sel(wheelset=1).values
        static = ds.attrs["static_wheelset_load"][0]
        primary = tg.timedomain.records.primary_suspension(vehicle, ds)  # the front wheelset's, compression > 0
        elongation, rate, spring, damping, ps = (
            primary[q].values for q in ("elongation", "elongation_rate", "spring_force", "damper_force", "force")
        )
        body = ds["acceleration"].sel(dof="body_bounce").values
        runs[kind, load, damper] = {
            "time": ds["time"].values,
            "force": front,
            "ps_force": ps,
            "ps_damper": damping,
            "ps_travel": elongation - elongation[0],
        }
        # the static state: the wheelset loads, and the front primary spring's force at the start (at rest the
        # damper carries nothing: the spring carries the wheelset's load less its weight)
        static_checks[kind, load, damper] = (
            np.asarray(ds.attrs["static_wheelset_load"], dtype=float),
            float(spring[0]),
            static - tg.params.GRAVITY * vehicle.wheelset_mass,
        )
        inside = ds["wheelset_position"].sel(wheelset=1).values >= window_start[kind]
        rows.append(
            {
                "irregularity": kind,
                "load": load,
                "damper": "on" if damper else "off",
                "window_start_m": window_start[kind],
                "static_load_kN": static / 1e3,
                "front_max_kN": front[inside].max() / 1e3,
                "front_min_kN": front[inside].min() / 1e3,
                "front_dynamic_rms_kN": np.sqrt(np.mean((front[inside] - static) ** 2)) / 1e3,
                "front_max_whole_run_kN": front.max() / 1e3,
                **{f"loss_ws{int(w)}_ms": 1e3 * float(ds["contact_loss"].sel(wheelset=w)) for w in ds["wheelset"]},
                "ps_force_max_kN": ps[inside].max() / 1e3,
                "ps_force_min_kN": ps[inside].min() / 1e3,
                "ps_damper_max_kN": np.abs(damping[inside]).max() / 1e3,
                "ps_rate_max": np.abs(rate[inside]).max(),
                "ps_travel_mm": 1e3 * (elongation[inside].max() - elongation[inside].min()),
                "body_acceleration_max": np.abs(body[inside]).max(),
                "newton_failures": ds.attrs["newton_failures"],
            }
        )
        del ds
table = pd.DataFrame(rows)
table.to_csv(out_path, index=False)
print(f"wrote {len(table)} cases to {out_path}")
failures = table.set_index(["irregularity", "load", "damper"])["newton_failures"]
check.add(
    "no time step of any run has a failed Newton iteration",
    bool((failures == 0).all()),
    computed=f"{int(failures.sum())} failed steps in {len(failures)} runs",
    expected="0",
    source="tg.timedomain.simulate (its implicit steps)",
    scope="model",
)


def farthest(values, expected):
    """The value of ``values`` farthest from ``expected`` (a check of many values shows its worst)."""
    values = np.ravel(np.asarray(values, dtype=float))
    return float(values[np.argmax(np.abs(values - np.asarray(expected, dtype=float).ravel()))])


for load, v in given.items():
    keys = [key for key in static_checks if key[1] == load]
    weight = tg.params.GRAVITY * v.total_mass / v.number_of_wheelsets
    check.within(
        f"the static wheelset loads of the {load} wagon are its weight over its wheelsets [N]",
        farthest(np.concatenate([static_checks[k][0] for k in keys]), weight),
        weight,
        rel=1e-6,
        source="static equilibrium, g M / N",
        scope="model",
    )
    # (on a flat rail: the random profile is uneven under the wheelsets from the start, and shares the load unevenly)
    flat = [key for key in keys if key[0] != "psd"]
    ps0, share = (np.array([static_checks[k][i] for k in flat]) for i in (1, 2))
    check.within(
        f"at the start, on the flat rail before the ramp and the sinusoid, the {load} wagon's front primary "
        "spring carries its wheelset's load less the wheelset's weight [N]",
        farthest(ps0, share),
        share[0],
        rel=1e-6,
        source="static equilibrium of the wheelset",
        scope="model",
    )
for load, body in (("tare", 22000.0), ("laden", 100000.0)):
    expected = (body + 2 * 2070.0 + 4 * 1500.0) * 9.80665 / 4 / 1e3
    check.within(
        f"the static wheelset load of the {load} wagon [kN]",
        farthest(table.loc[table["load"] == load, "static_load_kN"], expected),
        expected,
        rel=1e-3,
        source="[Buonsanti] Tables 1-2: (body + 2 bogie frames + 4 wheelsets) g / 4",
    )
table.drop(columns=["window_start_m", "newton_failures"]).round(2)

# %% [markdown]
# ## The front wheelset and the primary suspension against time (as [Buonsanti] Figures 10-23)
#
# One figure per irregularity, each case in its colour throughout. Top: the front wheelset's force, tare and
# laden, damper on (solid) and off (dashed) (Figures 12-13, 15-17, 20-21). Middle: the front PS force, tare
# and laden (Figures 10-11, 18, 22-23). Bottom: the front PS travel from its static position (Figures 11, 13,
# 18, 21, 23), and the damper's part of the PS force.


# %%
colours = {("tare", True): "C0", ("tare", False): "C1", ("laden", True): "C2", ("laden", False): "C3"}


def case_figure(kind):
    fig, axes = tg.plotting.figure(3, 2, sharex=True)
    for j, load in enumerate(("tare", "laden")):
        # the damper off first (dashed), so that the damper on (solid) stays visible on top
        for damper, style in ((False, "--"), (True, "-")):
            r = runs[kind, load, damper]
            label = f"{load}, damper {'on' if damper else 'off'}"
            line = dict(lw=0.8, color=colours[load, damper], label=label)
            axes[0, j].plot(r["time"], r["force"] / 1e3, style, **line)
            axes[1, j].plot(r["time"], r["ps_force"] / 1e3, style, **line)
            axes[2, 0].plot(r["time"], r["ps_travel"] * 1e3, style, **line)
            if damper:
                axes[2, 1].plot(r["time"], r["ps_damper"] / 1e3, **line)
        axes[0, j].set(title=f"front wheelset, {load}", ylabel="contact force [kN]")
        axes[1, j].set(title=f"front primary suspension, {load}", ylabel="PS force, compression > 0 [kN]")
        axes[0, j].legend(fontsize=8)
    axes[2, 0].set(title="front PS travel from static", xlabel="time [s]", ylabel="travel, extension > 0 [mm]")
    axes[2, 0].legend(fontsize=8)
    axes[2, 1].set(title=f"its damper's force ({law_label})", xlabel="time [s]", ylabel="damper force [kN]")
    axes[2, 1].legend(fontsize=8)
    fig.suptitle(
        textwrap.fill(f"{wagon_label} over the {titles[kind]} at {speed_kmh:g} km/h, {track_label}", 90), fontsize=11
    )
    fig.tight_layout()
    tg.plotting.save(fig, out_path.with_name(f"{kind}.png"))
    plt.show()


case_figure("ramp")

# %%
case_figure("sinusoid")
entry = table[table["irregularity"] == "sinusoid"].set_index(["load", "damper"])
print(
    "sinusoid, front wheelset: peak at the entry kink / over the undulation [kN]: "
    + "; ".join(
        f"{load} damper {damper} {r.front_max_whole_run_kN:.1f} / {r.front_max_kN:.1f}"
        for (load, damper), r in entry.iterrows()
    )
)

# %%
case_figure("psd")

# %% [markdown]
# ## Checks: what [Buonsanti] states, against the model
#
# [Buonsanti]: "the damper maintains the road-track contact and reduces the solicitations transmitted to the
# track" (over the ramp, its Figures 12-13), and the laden wagon's larger forces.
#
# (1) The damper reduces the solicitations: with the damper the front wheelset's peak force over the ramp is
# lower, and the RMS of its dynamic force is lower in every case; and it shortens the primary suspension's travel
# (the values on / off in the checks table). (2) The laden wagon's forces are larger: its static load is 3.4 times
# the tare's and its largest and smallest forces are above the tare's in every case; it never leaves the rail.

# %%
cases = table.set_index(["irregularity", "load", "damper"])
conclusion = "[Buonsanti] conclusions"
for kind in distance:
    on, off = (cases.xs((kind, d), level=("irregularity", "damper")) for d in ("on", "off"))

    def pairs(column, unit, on=on, off=off):
        return "; ".join(
            f"{load} {on.loc[load, column]:.3g} / {off.loc[load, column]:.3g} {unit}" for load in ("tare", "laden")
        )

    check.add(
        f"{titles[kind]}: the damper lowers the RMS of the front wheelset's dynamic force, tare and laden",
        bool((on.front_dynamic_rms_kN < off.front_dynamic_rms_kN).all()),
        computed=pairs("front_dynamic_rms_kN", "kN"),
        expected="lower with the damper (on / off)",
        source=f"{conclusion}: the damper reduces the solicitations transmitted to the track",
    )
    check.add(
        f"{titles[kind]}: the damper shortens the front primary suspension's travel, tare and laden",
        bool((on.ps_travel_mm < off.ps_travel_mm).all()),
        computed=pairs("ps_travel_mm", "mm"),
        expected="shorter with the damper (on / off)",
        source="[Buonsanti] Figures 11, 13, 18, 21, 23",
    )
    if kind == "ramp":
        check.add(
            f"{titles[kind]}: the damper lowers the front wheelset's peak force, tare and laden",
            bool((on.front_max_kN < off.front_max_kN).all()),
            computed=pairs("front_max_kN", "kN"),
            expected="lower with the damper (on / off)",
            source="[Buonsanti] Figures 12-13",
        )
for kind in distance:
    tare, laden = (cases.xs((kind, load), level=("irregularity", "load")) for load in ("tare", "laden"))
    check.add(
        f"{titles[kind]}: the laden wagon's largest and smallest front forces are above the tare's",
        bool(((laden.front_max_kN > tare.front_max_kN) & (laden.front_min_kN > tare.front_min_kN)).all()),
        computed="; ".join(
            f"damper {d}: max {laden.loc[d].front_max_kN:.4g} / {tare.loc[d].front_max_kN:.4g}, "
            f"min {laden.loc[d].front_min_kN:.4g} / {tare.loc[d].front_min_kN:.4g} kN"
            for d in ("on", "off")
        ),
        expected="laden / tare > 1, damper on and off",
        source="[Buonsanti] Figures 12-13, 15-17, 20-21",
    )
laden = table[table["load"] == "laden"]
laden_loss = table.filter(like="loss_ws")[table["load"] == "laden"].to_numpy()
check.add(
    "the laden wagon never leaves the rail",
    bool((laden["front_min_kN"] > 0).all() and (laden_loss == 0).all()),
    computed=f"smallest front force {laden.front_min_kN.min():.4g} kN, longest loss {laden_loss.max():.3g} ms",
    expected="force > 0, no loss of contact, every case",
    source="[Buonsanti] Figures 12-13, 15-17, 20-21",
)

# %% [markdown]
# (3) **Where the model disagrees with [Buonsanti]: the damper does not keep the tare wagon on the rail over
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
# track. Since the damper law is assumed ([Buonsanti] Figure 7 is lost), a much stiffer damper could change
# the loss time; even so the numbers below show that no primary damper of this size can hold the wheel down.
# The checks are what the model and this physics support: the tare wagon leaves the rail over the ramp with
# and without the damper, and the damper changes the time out of contact by less than 25 %.

# %%
path_acceleration = ramp_height * np.pi**2 * speed**2 / (2 * ramp_length**2)
receptance = tg.timedomain.track_receptance(track, [1.0], position="sleeper")
track_stiffness = 2 / abs(complex(receptance.values[0]))  # per wheelset: half its force on each rail
departs = "[Buonsanti] conclusions (the model departs: the damper does not keep the contact)"
for load in ("tare", "laden"):
    on = cases.loc[("ramp", load, "on")]
    print(
        f"{load:5s}: ramp crest path acceleration {path_acceleration:.1f} m/s2, static load / wheelset mass "
        f"{on.static_load_kN * 1e3 / given[load].wheelset_mass:.1f} m/s2; PS elongation rate up to "
        f"{on.ps_rate_max:.2f} m/s, damper force at most {on.ps_damper_max_kN:.2f} kN "
        f"({on.ps_damper_max_kN * 1e3 / given[load].wheelset_mass:.1f} m/s2 on the wheelset)"
    )
body_on, body_off = (
    cases.xs(("ramp", d), level=("irregularity", "damper"))["body_acceleration_max"] for d in ("on", "off")
)
check.add(
    "over the ramp the damper raises the body's largest acceleration, tare and laden",
    bool((body_on > body_off).all()),
    computed="; ".join(f"{load} {body_on[load]:.3g} / {body_off[load]:.3g} m/s2" for load in ("tare", "laden")),
    expected="higher with the damper (on / off)",
    source="[Buonsanti] conclusions: the damping values depend on the load conditions (the model on its inputs)",
)
critical = 2 * np.sqrt(track_stiffness * wagon.wheelset_mass)
end_slope = np.diff(wagon.primary.damper_curve[1])[-1] / np.diff(wagon.primary.damper_curve[0])[-1]
print(
    f"wheelset on the track: static stiffness {track_stiffness:.3g} N/m, frequency "
    f"{np.sqrt(track_stiffness / wagon.wheelset_mass) / (2 * np.pi):.0f} Hz (rail mass neglected), critical "
    f"damping {critical:.3g} N s/m; the damper: {wagon.primary.damping:.3g} N s/m "
    f"({wagon.primary.damping / critical:.1%}) at rest, {end_slope:.3g} N s/m at the end of its table "
    f"({end_slope / critical:.1%})"
)
tare_on, tare_off = cases.loc[("ramp", "tare", "on")], cases.loc[("ramp", "tare", "off")]
check.add(
    "over the ramp the tare wagon's front wheelset leaves the rail with and without the damper",
    bool(tare_on.loss_ws1_ms > 0 and tare_off.loss_ws1_ms > 0),
    computed=f"{tare_on.loss_ws1_ms:.3g} ms with, {tare_off.loss_ws1_ms:.3g} ms without",
    expected="> 0 both",
    source=departs,
)
change = abs(np.float64(tare_on.loss_ws1_ms) - tare_off.loss_ws1_ms)
check.add(
    "the damper changes the tare wagon's time out of contact over the ramp by less than 25 %",
    bool(change < 0.25 * tare_off.loss_ws1_ms),
    computed=f"{change:.3g} ms of {tare_off.loss_ws1_ms:.3g} ms",
    expected="< 25 % of the time without it",
    source=departs,
)
for kind in distance:
    print(
        f"{kind:8s} smallest front force with / without the damper [kN]: "
        + "; ".join(
            f"{load} {cases.loc[(kind, load, 'on')].front_min_kN:.1f} / "
            f"{cases.loc[(kind, load, 'off')].front_min_kN:.1f}"
            for load in ("tare", "laden")
        )
    )
smooth = table[(table["irregularity"] != "ramp") & (table["load"] == "tare")]
smooth_loss = smooth.filter(like="loss_ws").to_numpy()
print(
    f"tare over the sinusoid and the random profile: smallest front force {smooth.front_min_kN.min():.1f} kN, "
    f"longest loss {smooth_loss.max():.2f} ms"
)
check.add(
    "over the sinusoid and the random profile the tare wagon stays on the rail, with and without the damper",
    bool((smooth_loss == 0).all()),
    computed=f"longest loss {smooth_loss.max():.3g} ms",
    expected="no loss of contact",
    source=departs,
)

# %% [markdown]
# The damper does what a primary damper does: it shortens the primary suspension's travel (above, by a
# factor of 2 to 5) and lowers the dynamic force a little in every case. Over the ramp it also passes more
# of the wheelset's fast motion to the body: the body's largest acceleration and the PS force's peak are
# higher with the damper (the acceleration checked above), and so is the body's acceleration over the
# sinusoid, whose 8.9 Hz lies far above the body's bounce, where a damper transmits more than a spring. Over
# the random profile it depends on the run: in the full run (150 m, 3.4 s) the profile's long wavelengths
# excite the body's bounce and the damper lowers the body's largest acceleration; in the fast run (40 m,
# under one bounce period of the laden wagon) the short wavelengths dominate and it raises it (printed below,
# not checked). The force on the track and ride comfort pull the damping different ways with the excitation,
# as [Buonsanti]'s conclusions say ("the damping values depend strictly from the load conditions and the
# damping optimization should be performed by statistic way").

# %%
for kind in distance:
    print(
        f"{kind:8s} largest body acceleration with / without the damper [m/s2]: "
        + "; ".join(
            f"{load} {cases.loc[(kind, load, 'on')].body_acceleration_max:.2f} / "
            f"{cases.loc[(kind, load, 'off')].body_acceleration_max:.2f}"
            for load in ("tare", "laden")
        )
    )
check.finish(out_path.with_name("freight_damper_checks.csv"))
