# %% [markdown]
# # The Mk3 example of the TGV program
#
# The TGV program's worked example ([TGV] section 5, Tables 5-8): the Mk3 coach on the ballasted track of
# Table 6 and the layered ground of Table 7, a rail irregularity of 0.1 mm, at 25 and 83 m/s. It computes
#
# - the dynamic wheel-rail forces of the wheelsets against the excitation frequency (Figures 11, 13);
# - the vertical displacement power spectrum at 10 m on the ground surface due to the quasi-static loads and
#   to excitation frequencies of 10, 50 and 90 Hz (Figures 12, 14);
#
# and checks the three conclusions of section 5 on the computed numbers, as a table (`*_checks.csv`).
#
# Your own site: give the vehicle, track and ground as a name, a dict or a YAML file (see the parameters
# cell), and the speeds, the irregularity's amplitude, the offset and the frequencies. The notebook finishes on
# any of them; the conclusions of section 5 were made for the program's inputs, and the checks table says
# which checks apply (`applies`) to the inputs given. `checks="strict"` stops at the end if a check that
# applies does not hold. Parameters: `fast` (fewer frequencies), `out_path` (netCDF; the figures and tables go
# next to it).

# %% tags=["parameters"]
fast = False
checks = "report"  # "strict": raise at the end if a check that applies does not hold
out_path = "mk3_example.nc"
# vehicle, track, ground: a name (tg.database.train, tg.examples.track, tg.examples.ground), a dict of parameters
# (tg.study.to_plain's form, as a Scenario's to_dict writes it), the path of a YAML file of one, or YAML text
vehicle = "Mk3 coach"
track = "seed000"
ground = "seed000"
speeds = [25.0, 83.0]  # [m/s]
amplitude = 1e-4  # [m] of the rail irregularity, at every excitation frequency
offset = 10.0  # [m] from the track's centre line, on the ground's surface
excitation_frequencies = [10.0, 50.0, 90.0]  # [Hz]: the dynamic loads whose spectra are shown and checked
max_frequency = 100.0  # [Hz]: the spectra from 1 Hz to this

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)
coach = tg.study.train(vehicle)
track = tg.study.track(track)
ground = tg.study.ground(ground)
if ground is None:
    raise ValueError("this study computes the vibration of the ground: give a layered ground, not a rigid foundation")
# (numbers, lists, or their text as papermill's -p passes them)
speeds = sorted(tg.study.numbers(speeds, "speeds").tolist())
shown = sorted(tg.study.numbers(excitation_frequencies, "excitation_frequencies").tolist())
amplitude, offset, max_frequency = (
    float(tg.study.numbers(v, n)[0])
    for v, n in ((amplitude, "amplitude"), (offset, "offset"), (max_frequency, "max_frequency"))
)
frequency = np.arange(1.0, float(max_frequency) + 1e-9, 3.0 if fast else 1.0)
excitation = tg.spectra.excitation_set()
excitation = excitation[excitation <= max(frequency[-1], max(shown))]
if fast:
    excitation = excitation[::6]
excitation = np.union1d(excitation, shown)
source_inputs = all(
    [
        tg.checks.is_source(coach, tg.study.train("Mk3 coach")),
        tg.checks.is_source(track, tg.study.track("seed000")),
        tg.checks.is_source(ground, tg.study.ground("seed000")),
        tg.checks.is_source(speeds, [25.0, 83.0]),
        tg.checks.is_source(amplitude, 1e-4),
        tg.checks.is_source(offset, 10.0),
        tg.checks.is_source(shown, [10.0, 50.0, 90.0]),
    ]
)
check = tg.checks.Checks("Mk3 example", source_inputs=source_inputs, mode=checks)
print(
    f"{coach.name or 'train'}: {coach.number_of_wheelsets} wheelsets on a {type(track).__name__}, "
    f"{len(ground.all_layers)} ground layers (the last a half-space); speeds {speeds} m/s; "
    f"{excitation.size} excitation frequencies; {'the' if source_inputs else 'not the'} inputs of [TGV] section 5"
)

# %% [markdown]
# ## Wheel-rail forces and displacement spectra
#
# One study (`tg.Scenario`) for all the speeds: one ground table covers every call, and the displacement
# spectra reuse the wheel-rail forces.

# %%
study = tg.Scenario(
    coach, track, ground, speeds=speeds, frequencies=frequency, excitation_frequencies=excitation, offsets=[offset]
)
parts = []
for c in speeds:
    forces = amplitude * study.wheel_rail_forces(c)
    # excitation frequency 0: the quasi-static loads, the axle loads themselves
    static = xr.zeros_like(forces.isel(excitation_frequency=[0])).assign_coords(
        excitation_frequency=("excitation_frequency", [0.0], forces["excitation_frequency"].attrs)
    )
    static[:] = forces["axle_load"].values
    forces = xr.concat([static, forces], dim="excitation_frequency").drop_vars(["axle_load", "position"])
    spec = study.displacement_spectra(c, amplitude=amplitude)
    # one-sided energy spectra 2 |W|^2 at the point (m^2 s^2), each excitation frequency on its own
    power = 2 * np.abs(spec["w"].isel(offset=0)) ** 2
    parts.append(
        xr.Dataset(
            {
                "force": forces.assign_attrs(
                    units="N",
                    long_name=f"wheel-rail force for a {amplitude:g} m irregularity (excitation 0: the axle loads)",
                ),
                "power_spectrum": power.assign_attrs(
                    units="m2 s2", long_name=f"one-sided vertical displacement energy spectrum at {offset:g} m"
                ),
            }
        )
    )
# (attributes that differ between the speeds, their own speed stamps, are dropped: the rest is true of all)
result = xr.concat(
    parts,
    dim=xr.Variable("speed", speeds, attrs={"units": "m s-1", "long_name": "train speed"}),
    combine_attrs="drop_conflicts",
)
result.attrs.update(
    amplitude=amplitude,
    offset=offset,
    description="the Mk3 example of [TGV] section 5",
    source_inputs=int(source_inputs),
)
tg.io.save(result, out_path)
result

# %%
# the figures show at most three speeds: the lowest, the one in the middle and the highest
drawn = sorted({speeds[0], speeds[len(speeds) // 2], speeds[-1]})
fig, axes = tg.plotting.figure(1, len(drawn), sharey=True)
for ax, c in zip(np.atleast_1d(axes), drawn):
    f = result["force"].sel(speed=c, excitation_frequency=excitation)
    for w in f["wheelset"].values:
        ax.semilogy(f["excitation_frequency"], np.abs(f.sel(wheelset=w)), label=f"wheelset {w}")
    ax.set(title=f"{c:g} m/s", xlabel="excitation frequency [Hz]")
np.atleast_1d(axes)[0].set_ylabel(f"|P| [N] for a {amplitude * 1e3:g} mm irregularity")
np.atleast_1d(axes)[0].legend(fontsize=8)
fig.suptitle(f"Dynamic wheel-rail forces, {coach.name or 'train'} ([TGV] Figures 11 and 13)")
fig.tight_layout()
tg.plotting.save(fig, out_path.with_name("mk3_forces.png"))
plt.show()

# %%
fig, axes = tg.plotting.figure(1, len(drawn), sharey=True)
for ax, c in zip(np.atleast_1d(axes), drawn):
    p = result["power_spectrum"].sel(speed=c)
    ax.semilogy(frequency, p.sel(excitation_frequency=0.0), "k", label="quasi-static loads")
    for fx in shown:
        ax.semilogy(frequency, p.sel(excitation_frequency=fx), label=f"excitation {fx:g} Hz")
    ax.set(title=f"{c:g} m/s", xlabel="frequency [Hz]")
np.atleast_1d(axes)[0].set_ylabel("displacement energy spectrum [m$^2$ s$^2$]")
np.atleast_1d(axes)[0].legend(fontsize=8)
fig.suptitle(f"Vertical displacement at {offset:g} m on the surface ([TGV] Figures 12 and 14)")
fig.tight_layout()
tg.plotting.save(fig, out_path.with_name("mk3_power_spectra.png"))
plt.show()

# %% [markdown]
# ## The conclusions of [TGV] section 5
#
# They compare a low and a high speed: the lowest and the highest of `speeds`. With a single speed there is
# nothing to compare, and the checks say so.
#
# (1) The speed has no significant effect on the dynamic wheel-rail forces; those of the high speed are a
# little lower.

# %%
source = "[TGV] section 5"
compare = len(speeds) > 1
if compare:
    dynamic = result["force"].sel(excitation_frequency=excitation)
    low, high = (np.abs(dynamic.sel(speed=c)) for c in (speeds[0], speeds[-1]))
    ratio = (high / low).values
    print(
        f"largest force: {float(low.max()):.4g} N at {speeds[0]:g} m/s, {float(high.max()):.4g} N at "
        f"{speeds[-1]:g} m/s; ratio of the forces (high / low speed): median {np.median(ratio):.3f}, "
        f"range {ratio.min():.3f} ... {ratio.max():.3f}"
    )
    check.add(
        "the largest dynamic force is lower at the high speed",
        float(high.max()) < float(low.max()),
        computed=f"{float(high.max()):.4g} N at {speeds[-1]:g} m/s, {float(low.max()):.4g} N at {speeds[0]:g} m/s",
        expected="lower at the high speed",
        source=f"{source}, conclusion 1",
    )
    check.add(
        "the speed has no significant effect on the dynamic forces",
        0.7 < np.median(ratio) < 1.1,
        computed=f"median ratio {np.median(ratio):.3f}",
        expected="median ratio high / low speed in 0.7 ... 1.1",
        source=f"{source}, conclusion 1",
    )
else:
    print("one speed: conclusions 1-3 compare two speeds and are not checked")

# %% [markdown]
# (2) The speed has a great effect on the spectrum due to the quasi-static loads, most of all around
# 20-40 Hz, where the moving axle loads excite a propagating mode of the track and ground.

# %%
band = (frequency >= 20) & (frequency <= 40)
rest = ~band
if compare and band.any() and rest.any():
    qs = result["power_spectrum"].sel(excitation_frequency=0.0)
    # (numpy's division: a spectrum that is zero in a band, as far from the load's own waves, gives inf, not an error)
    low_qs, high_qs = (np.float64(qs.sel(speed=c).values[band].mean()) for c in (speeds[0], speeds[-1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        gain_band = high_qs / low_qs
        gain_rest = (
            np.float64(qs.sel(speed=speeds[-1]).values[rest].mean()) / qs.sel(speed=speeds[0]).values[rest].mean()
        )
    print(
        f"quasi-static spectrum, mean over 20-40 Hz: {low_qs:.3e} at {speeds[0]:g} m/s, {high_qs:.3e} at "
        f"{speeds[-1]:g} m/s (x{gain_band:.3g}); outside that band x{gain_rest:.3g}"
    )
    check.add(
        "the speed raises the quasi-static spectrum in 20-40 Hz by more than 100",
        gain_band > 100,
        computed=gain_band,
        expected="> 100",
        source=f"{source}, conclusion 2",
    )
    check.add(
        "the quasi-static spectrum rises most in 20-40 Hz",
        gain_band > gain_rest,
        computed=f"x{gain_band:.3g} in 20-40 Hz, x{gain_rest:.3g} outside",
        expected="more in 20-40 Hz",
        source=f"{source}, conclusion 2",
    )

# %% [markdown]
# (3) The spectrum due to the dynamic forces of one excitation frequency is a band around it, much wider
# at the higher speed; its peak does not depend much on the speed. The peak of an energy spectrum of a
# passing load of given force scales like 1/c^2 (the pass-by is shorter and the band wider), so "not
# much" is read against the quasi-static spectrum's change: within a factor of 30 (1.5 decades), where the
# quasi-static spectrum changes by more than 100.

# %%
step = frequency[1] - frequency[0] if frequency.size > 1 else 1.0
for fx in shown if compare else []:
    widths, peaks, around = [], [], []
    for c in (speeds[0], speeds[-1]):
        p = result["power_spectrum"].sel(speed=c, excitation_frequency=fx).values
        inside = frequency[p >= p.max() / 10]
        widths.append(inside.max() - inside.min() + step)
        peaks.append(np.float64(p.max()))
        around.append(inside.min() - 3 <= fx <= inside.max() + 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        peak_ratio = peaks[0] / peaks[-1]
    print(
        f"{fx:g} Hz: -10 dB band {widths[0]:.3g} Hz wide at {speeds[0]:g} m/s, {widths[-1]:.3g} Hz at "
        f"{speeds[-1]:g} m/s; peak {peaks[0]:.3e} and {peaks[-1]:.3e} m2 s2 (ratio {peak_ratio:.3g}; "
        f"1/c^2 gives {(speeds[-1] / speeds[0]) ** 2:.3g})"
    )
    check.add(
        f"the spectrum of the {fx:g} Hz excitation is a band around {fx:g} Hz",
        all(around),
        computed=", ".join(f"{c:g} m/s: {'yes' if a else 'no'}" for c, a in zip((speeds[0], speeds[-1]), around)),
        expected="the -10 dB band holds it (3 Hz)",
        source=f"{source}, conclusion 3",
    )
    check.add(
        f"the band of the {fx:g} Hz excitation is much wider at the high speed",
        widths[-1] > 2 * widths[0],
        computed=f"{widths[0]:.3g} Hz, {widths[-1]:.3g} Hz",
        expected="more than twice as wide",
        source=f"{source}, conclusion 3",
    )
    check.add(
        f"the peak of the {fx:g} Hz excitation does not depend much on the speed",
        peak_ratio < 30,
        computed=peak_ratio,
        expected="peak ratio low / high speed < 30",
        source=f"{source}, conclusion 3",
    )

# %% [markdown]
# ## Dynamic force magnitudes at the excitation frequencies shown

# %%
table = np.abs(result["force"]).sel(excitation_frequency=shown).drop_vars("offset", errors="ignore")
table.to_dataframe(name="force_N").unstack("wheelset").to_csv(out_path.with_name("mk3_forces.csv"))
print(table.to_dataframe(name="|P| [N]").unstack("wheelset"))

# %% [markdown]
# ## The checks

# %%
check.finish(out_path.with_name("mk3_example_checks.csv"))
