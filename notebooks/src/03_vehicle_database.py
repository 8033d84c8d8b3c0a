# %% [markdown]
# # The vehicle database
#
# Every vehicle of `data/vehicles.yaml` ([TGV] Table 5, [Kouroussis2014] Appendix A, [Buonsanti] Tables 1-2,
# [Kouroussis2012] Table 2):
# masses, static axle load, suspensions, the Hertz contact stiffness at that load, and the undamped
# natural frequencies with the wheelsets on rigid rails. Then three figures: unsprung mass against axle
# load, natural frequencies by vehicle, and the axle layout of each consist.
#
# Run it with papermill; the `parameters` cell below takes `fast` (kept for the batch runs; the database is
# small), `checks` and `out_path` (where the table is written, CSV; the figures and the checks table go next to
# it).

# %% tags=["parameters"]
fast = False
checks = "report"  # "strict": raise at the end if a check does not hold
out_path = "vehicle_database.csv"

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

import tgvkit as tg

out_path = Path(out_path)
out_path.parent.mkdir(parents=True, exist_ok=True)

# %% [markdown]
# ## The table

# %%
table = tg.database.vehicles()
modes = tg.database.natural_frequency_table()


def lowest(kind):
    sel = modes[modes["dominant_dof"].str.startswith(kind)]
    return sel.groupby("name")["frequency"].min()


summary = table.set_index("name")[
    [
        "family",
        "type",
        "body_mass",
        "bogie_mass",
        "wheelset_mass",
        "axle_load",
        "published_axle_load",
        "primary_stiffness",
        "primary_damping",
        "secondary_stiffness",
        "secondary_damping",
        "hertz_stiffness",
    ]
].copy()
summary["body_bounce_frequency"] = modes[modes["dominant_dof"] == "body_bounce"].groupby("name")["frequency"].min()
summary["body_pitch_frequency"] = modes[modes["dominant_dof"] == "body_pitch"].groupby("name")["frequency"].min()
summary["lowest_bogie_frequency"] = lowest("bogie")
summary["natural_frequencies"] = modes.groupby("name")["frequency"].apply(lambda f: " ".join(f"{x:.2f}" for x in f))
summary["source"] = table.set_index("name")["source"]
summary["assumed"] = table.set_index("name")["assumed"]
summary = summary.loc[table["name"]]
summary.to_csv(out_path)
print(f"wrote {len(summary)} vehicles to {out_path}")
pd.set_option("display.width", 200)
summary[
    [
        "type",
        "body_mass",
        "wheelset_mass",
        "axle_load",
        "hertz_stiffness",
        "body_bounce_frequency",
        "body_pitch_frequency",
        "lowest_bogie_frequency",
    ]
].round(2)

# %% [markdown]
# Body pitch frequencies of some Jacobs-bogie trailers are very high: their tabulated pitch
# inertias ([Kouroussis2014] Tables A4-A9) read 1e3 where the power cars read 1e6. The entries keep the
# published values and say so in their `note`.

# %%
doubtful = summary[summary["body_pitch_frequency"] > 10]
doubtful[["body_pitch_frequency"]].join(tg.database.vehicles().set_index("name")["body_pitch_inertia"])

# %% [markdown]
# ## Unsprung mass against axle load

# %%
ax = tg.plotting.unsprung_mass(table)
tg.plotting.save(ax.figure, out_path.with_name("unsprung_mass.png"))
plt.show()

# %% [markdown]
# ## Natural frequencies on rigid rails

# %%
ax = tg.plotting.natural_frequencies(modes)
tg.plotting.save(ax.figure, out_path.with_name("natural_frequencies.png"))
plt.show()

# %% [markdown]
# ## Axle layouts of the consists

# %%
consists = {name: tg.database.train(name) for name in tg.database.trains()["name"]}
consists["Mk3 coach"] = tg.database.train("Mk3 coach")
ax = tg.plotting.axle_layout(consists)
tg.plotting.save(ax.figure, out_path.with_name("axle_layouts.png"))
plt.show()
tg.database.trains()[["name", "cars", "wheelsets", "length", "total_load"]]

# %% [markdown]
# ## Checks

# %%
check = tg.checks.Checks("vehicle database", source_inputs=True, mode=checks)
check.add(
    "the database holds the vehicles of the sources",
    len(summary) >= 25,
    computed=len(summary),
    expected="at least 25",
    source="[TGV] Table 5, [Kouroussis2014] Appendix A, [Buonsanti], [Kouroussis2012]",
)
check.add(
    "every vehicle names its source",
    bool(summary["source"].str.len().gt(0).all()),
    computed=int(summary["source"].str.len().gt(0).sum()),
    expected=f"all {len(summary)}",
    source="data/vehicles.yaml",
    scope="model",
)
check.add(
    "axle loads are those of railway vehicles",
    bool(summary["axle_load"].between(2.5e4, 3.0e5).all()),
    computed=f"{summary['axle_load'].min():.0f} ... {summary['axle_load'].max():.0f} N",
    expected="25 ... 300 kN",
    source="the vehicles' masses times g",
    scope="model",
)
mk3 = summary.loc["Mk3 coach"]
print(
    f"Mk3: axle load {mk3.axle_load:.0f} N, Hertz stiffness {mk3.hertz_stiffness:.3e} N/m, "
    f"body bounce {mk3.body_bounce_frequency:.3f} Hz, body pitch {mk3.body_pitch_frequency:.3f} Hz"
)
check.within(
    "the Mk3's Hertz contact stiffness",
    mk3.hertz_stiffness,
    2.42e9,
    rel=0.01,
    source="[TGV] Table 8 (the program's input for the worn tyre)",
)
check.finish(out_path.with_name("vehicle_database_checks.csv"))
