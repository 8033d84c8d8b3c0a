"""Figures of the vehicle database: axle layouts, natural frequencies, unsprung mass against axle load.

Plotting only: every number comes from the physics modules.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .params import Train

__all__ = ["axle_layout", "natural_frequencies", "unsprung_mass"]


def _axes(ax, figsize):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax


def axle_layout(trains: dict, ax=None):
    """Draw the wheelsets of each consist along the track, marker area proportional to the axle load.

    Parameters
    ----------
    trains : dict of str to Train
        Consists by label.
    """
    ax = _axes(ax, (9, 0.6 + 0.55 * len(trains)))
    loads = np.concatenate([t.wheelset_loads for t in trains.values()])
    scale = 40.0 / loads.max()
    for row, (label, train) in enumerate(trains.items()):
        if not isinstance(train, Train):
            raise TypeError(f"trains[{label!r}] must be a Train; got {type(train).__name__}")
        x = train.wheelset_positions - train.wheelset_positions[0]
        ax.scatter(x, np.full(x.size, row), s=scale * train.wheelset_loads, color="C0", zorder=3)
        ax.hlines(row, x.min(), 0.0, color="0.7", lw=1)
    ax.set_yticks(range(len(trains)), list(trains))
    ax.invert_yaxis()
    ax.set_xlabel("position behind the leading wheelset [m] (marker area: axle load)")
    ax.grid(axis="x", alpha=0.3)
    return ax


def natural_frequencies(table: pd.DataFrame, ax=None, *, max_frequency=None):
    """Natural frequencies by vehicle, coloured by the dominant degree of freedom.

    Parameters
    ----------
    table : DataFrame
        Columns ``name``, ``frequency`` [Hz], ``dominant_dof`` (as from
        :func:`tgvkit.database.natural_frequency_table`).
    """
    names = list(dict.fromkeys(table["name"]))
    ax = _axes(ax, (8, 0.25 * len(names) + 1.0))
    kinds = {"body": "C0", "bogie": "C1", "wheelset": "C2"}
    for kind, colour in kinds.items():
        sel = table["dominant_dof"].str.startswith(kind)
        rows = [names.index(n) for n in table.loc[sel, "name"]]
        ax.scatter(table.loc[sel, "frequency"], rows, color=colour, s=18, label=f"{kind} mode")
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xscale("log")
    if max_frequency:
        ax.set_xlim(right=max_frequency)
    ax.set_xlabel("undamped natural frequency, wheelsets on rigid rails [Hz]")
    ax.grid(axis="x", which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return ax


def unsprung_mass(table: pd.DataFrame, ax=None):
    """Wheelset (unsprung) mass against static axle load, one point per vehicle, by family."""
    ax = _axes(ax, (7.5, 4.5))
    for i, (family, group) in enumerate(table.groupby("family", sort=False)):
        ax.scatter(group["axle_load"] / 1e3, group["wheelset_mass"], label=family, color=f"C{i % 10}",
                   marker="os^Dv<>"[i // 10 % 7])
    ax.set_xlabel("static axle load [kN]")
    ax.set_ylabel("wheelset mass [kg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return ax
