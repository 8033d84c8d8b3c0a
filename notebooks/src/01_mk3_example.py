# %% [markdown]
# # The Mk3 example of seed 000
#
# The TGV program's worked example (seed 000 section 5, Tables 5-8): the Mk3 coach on the ballasted track of
# Table 6 and the layered ground of Table 7, a rail irregularity of 0.1 mm, at 25 and 83 m/s. It computes
#
# - the dynamic wheel-rail forces of the four wheelsets against the excitation frequency (Figures 11, 13);
# - the vertical displacement power spectrum at 10 m on the ground surface due to the quasi-static loads and
#   to excitation frequencies of 10, 50 and 90 Hz (Figures 12, 14);
#
# and checks the three conclusions of section 5 on the computed numbers. Parameters: `fast` (fewer
# frequencies), `out_path` (netCDF; the figures go next to it), the vehicle, track and ground (your own: see the
# parameters cell; the checks of section 5 are seed 000's, made for its inputs), the speeds, the irregularity's
# amplitude and the offset.

# %% tags=["parameters"]
fast = False
out_path = "mk3_example.nc"
# vehicle, track, ground: a name (tg.database.train, tg.examples.track, tg.examples.ground), a dict of parameters
# (tg.study.to_plain's form, as a Scenario's to_dict writes it) or the path of a YAML file of one (tg.study)
vehicle = "Mk3 coach"
track = "seed000"
ground = "seed000"
speeds = [25.0, 83.0]
amplitude = 1e-4
offset = 10.0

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
foundation = "a rigid foundation" if ground is None else f"{len(ground.all_layers)} layers (the last a half-space)"
print(f"{coach.name or 'train'}: {coach.number_of_wheelsets} wheelsets on a {type(track).__name__}, {foundation}")
shown = [10.0, 50.0, 90.0]
excitation = tg.spectra.excitation_set()
if fast:
    excitation = excitation[::6]
excitation = np.union1d(excitation, shown)
frequency = np.arange(1.0, 101.0, 3.0 if fast else 1.0)

# %% [markdown]
# ## Wheel-rail forces and displacement spectra

# %%
parts = []
for c in speeds:
    forces = amplitude * tg.interaction.wheel_rail_forces(coach, track, ground, c, excitation)
    # excitation frequency 0: the quasi-static loads, the axle loads themselves
    static = xr.zeros_like(forces.isel(excitation_frequency=[0])).assign_coords(
        excitation_frequency=("excitation_frequency", [0.0], forces["excitation_frequency"].attrs))
    static[:] = forces["axle_load"].values
    forces = xr.concat([static, forces], dim="excitation_frequency").drop_vars(["axle_load", "position"])
    spec = tg.spectra.displacement_spectra(coach, track, ground, c, forces["excitation_frequency"].values,
                                           frequency, [offset], amplitude=amplitude)
    # one-sided energy spectra 2 |W|^2 at the point (m^2 s^2), each excitation frequency on its own
    power = 2 * np.abs(spec["w"].isel(offset=0)) ** 2
    parts.append(xr.Dataset({
        "force": forces.assign_attrs(units="N", long_name=f"wheel-rail force for a {amplitude:g} m irregularity "
                                     "(excitation 0: the axle loads)"),
        "power_spectrum": power.assign_attrs(units="m2 s2", long_name="one-sided vertical displacement "
                                             f"energy spectrum at {offset:g} m"),
    }))
# (attributes that differ between the speeds, their own speed stamps, are dropped: the rest is true of all)
result = xr.concat(parts, dim=xr.Variable("speed", speeds, attrs={"units": "m s-1", "long_name": "train speed"}),
                   combine_attrs="drop_conflicts")
result.attrs.update(amplitude=amplitude, offset=offset, description="seed 000 Mk3 example")
tg.io.save(result, out_path)
result

# %%
fig, axes = plt.subplots(1, len(speeds), figsize=(11, 4), sharey=True)
for ax, c in zip(np.atleast_1d(axes), speeds):
    f = result["force"].sel(speed=c)
    f = f.sel(excitation_frequency=excitation)
    for w in f["wheelset"].values:
        ax.semilogy(f["excitation_frequency"], np.abs(f.sel(wheelset=w)), label=f"wheelset {w}")
    ax.set(title=f"{c:g} m/s", xlabel="excitation frequency [Hz]")
np.atleast_1d(axes)[0].set_ylabel(f"|P| [N] for a {amplitude * 1e3:g} mm irregularity")
np.atleast_1d(axes)[0].legend()
fig.suptitle("Dynamic wheel-rail forces (seed 000 Figures 11 and 13)")
fig.tight_layout()
fig.savefig(out_path.with_name("mk3_forces.png"), dpi=60 if fast else 150)
plt.show()

# %%
fig, axes = plt.subplots(1, len(speeds), figsize=(11, 4), sharey=True)
for ax, c in zip(np.atleast_1d(axes), speeds):
    p = result["power_spectrum"].sel(speed=c)
    ax.semilogy(frequency, p.sel(excitation_frequency=0.0), "k", label="quasi-static loads")
    for fx in shown:
        ax.semilogy(frequency, p.sel(excitation_frequency=fx), label=f"excitation {fx:g} Hz")
    ax.set(title=f"{c:g} m/s", xlabel="frequency [Hz]")
np.atleast_1d(axes)[0].set_ylabel("displacement power spectrum [m$^2$ s$^2$]")
np.atleast_1d(axes)[0].legend()
fig.suptitle(f"Vertical displacement at {offset:g} m on the surface (seed 000 Figures 12 and 14)")
fig.tight_layout()
fig.savefig(out_path.with_name("mk3_power_spectra.png"), dpi=60 if fast else 150)
plt.show()

# %% [markdown]
# ## The conclusions of seed 000 section 5
#
# (1) The speed has no significant effect on the dynamic wheel-rail forces; those of the high speed are a
# little lower.

# %%
dynamic = result["force"].sel(excitation_frequency=excitation)
low, high = (np.abs(dynamic.sel(speed=c)) for c in (min(speeds), max(speeds)))
ratio = (high / low).values
print(f"largest force: {float(low.max()):.4g} N at {min(speeds):g} m/s, {float(high.max()):.4g} N at "
      f"{max(speeds):g} m/s; ratio of the forces (high / low speed): median {np.median(ratio):.3f}, "
      f"range {ratio.min():.3f} ... {ratio.max():.3f}")
assert float(high.max()) < float(low.max())
assert 0.7 < np.median(ratio) < 1.1

# %% [markdown]
# (2) The speed has a great effect on the spectrum due to the quasi-static loads, most of all around
# 20-40 Hz, where the moving axle loads excite a propagating mode of the track and ground.

# %%
qs = result["power_spectrum"].sel(excitation_frequency=0.0)
band = (frequency >= 20) & (frequency <= 40)
low_qs, high_qs = (float(qs.sel(speed=c).values[band].mean()) for c in (min(speeds), max(speeds)))
rest = (frequency < 20) | (frequency > 40)
gain_band = high_qs / low_qs
gain_rest = float(qs.sel(speed=max(speeds)).values[rest].mean() / qs.sel(speed=min(speeds)).values[rest].mean())
print(f"quasi-static spectrum, mean over 20-40 Hz: {low_qs:.3e} at {min(speeds):g} m/s, {high_qs:.3e} at "
      f"{max(speeds):g} m/s (x{gain_band:.3g}); outside that band x{gain_rest:.3g}")
assert gain_band > 100
assert gain_band > gain_rest

# %% [markdown]
# (3) The spectrum due to the dynamic forces of one excitation frequency is a band around it, much wider
# at the higher speed; its peak does not depend much on the speed. The peak of an energy spectrum of a
# passing load of given force scales like 1/c^2 (the pass-by is shorter and the band wider), so "not
# much" is read against the quasi-static spectrum's change: within a factor of 30 (1.5 decades), where the
# quasi-static spectrum changes by more than 100.

# %%
for fx in shown:
    widths, peaks = [], []
    for c in speeds:
        p = result["power_spectrum"].sel(speed=c, excitation_frequency=fx).values
        inside = frequency[p >= p.max() / 10]
        widths.append(inside.max() - inside.min() + (frequency[1] - frequency[0]))
        peaks.append(p.max())
        assert inside.min() - 3 <= fx <= inside.max() + 3, (c, fx, inside.min(), inside.max())
    print(f"{fx:g} Hz: -10 dB band {widths[0]:.3g} Hz wide at {speeds[0]:g} m/s, {widths[-1]:.3g} Hz at "
          f"{speeds[-1]:g} m/s; peak {peaks[0]:.3e} and {peaks[-1]:.3e} m2 s2 (ratio {peaks[0] / peaks[-1]:.3g}; "
          f"1/c^2 gives {(speeds[-1] / speeds[0]) ** 2:.3g})")
    assert widths[-1] > 2 * widths[0]
    assert peaks[0] / peaks[-1] < 30

# %% [markdown]
# ## Dynamic force magnitudes at 10, 50 and 90 Hz

# %%
table = np.abs(result["force"]).sel(excitation_frequency=shown).drop_vars("offset", errors="ignore")
table.to_dataframe(name="force_N").unstack("wheelset").to_csv(out_path.with_name("mk3_forces.csv"))
print(table.to_dataframe(name="|P| [N]").unstack("wheelset"))
