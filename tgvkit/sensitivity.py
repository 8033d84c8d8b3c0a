"""Trends of a parameter study: the sign and size of each indicator's change over each parameter's range, as the
symbols of [Kouroussis2012] Table 9.

For a parameter taken from the low to the high end of its range, each indicator changes by the ratio
``r = high / low``. [Kouroussis2012] Table 9 writes the change as a symbol: ``⇑`` / ``⇓`` a large rise or fall
("high increasing / decreasing"), ``↑`` / ``↓`` a light one, ``–`` none ("no sensibility"); ``∼`` is the paper's
"the shape changes, not the level", which a ratio of levels cannot tell and :func:`trend` does not give.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from . import _validate as v

__all__ = ["THRESHOLD", "HIGH", "SYMBOLS", "trend", "trend_sign", "symbol_sign", "agreement", "trend_table"]

#: a relative change ``|r - 1|`` up to this is "no effect" (``–``)
THRESHOLD = 0.05
#: a relative change above this is "high" (``⇑``, ``⇓``)
HIGH = 0.25
#: the symbols, from the largest rise to the largest fall, and ``∼`` (the shape changes)
SYMBOLS = ("⇑", "↑", "–", "↓", "⇓", "∼")


def _limits(owner: str, threshold, high) -> tuple[float, float]:
    threshold = v.positive(owner, "threshold", threshold, allow_zero=True)
    high = v.positive(owner, "high", high)
    if not threshold < high:
        raise ValueError(f"{owner}: threshold must be below high; got {threshold!r} and {high!r}")
    return threshold, high


def _ratio(owner: str, ratio) -> float:
    r = v.number(owner, "ratio", ratio)
    if r < 0:
        raise ValueError(f"{owner}: ratio must be >= 0 (a ratio of two levels, high / low); got {ratio!r}")
    return r


def trend(ratio: float, *, threshold: float = THRESHOLD, high: float = HIGH) -> str:
    """The symbol of a change by the ratio ``r = high / low`` of an indicator at the two ends of a parameter's
    range: ``–`` for ``|r - 1| <= threshold``, ``↑`` / ``↓`` up to ``|r - 1| = high``, ``⇑`` / ``⇓`` beyond
    ([Kouroussis2012] Table 9: "no sensibility", "light", "high" increasing or decreasing).

    Parameters
    ----------
    ratio : float
        ``r`` [1], >= 0.
    threshold, high : float
        The relative changes [1] that bound "no effect" and "light", ``0 <= threshold < high`` (default 5 % and
        25 %).
    """
    owner = "trend"
    r = _ratio(owner, ratio)
    threshold, high = _limits(owner, threshold, high)
    if abs(r - 1) <= threshold:
        return "–"
    if r > 1:
        return "⇑" if r - 1 > high else "↑"
    return "⇓" if 1 - r > high else "↓"


def trend_sign(ratio: float, *, threshold: float = THRESHOLD) -> int:
    """The direction of a change by the ratio ``r``: 0 for ``|r - 1| <= threshold``, else the sign of ``r - 1``."""
    owner = "trend_sign"
    r = _ratio(owner, ratio)
    threshold = v.positive(owner, "threshold", threshold, allow_zero=True)
    return 0 if abs(r - 1) <= threshold else int(np.sign(r - 1))


def symbol_sign(symbol: str) -> int | None:
    """The direction a published cell states: +1 (``⇑``, ``↑``), -1 (``↓``, ``⇓``), 0 (``–``, ``∼``: no change of
    level), by the symbol ``symbol`` starts with; a lost symbol (``"?"``) may carry the direction the source's text
    states, in brackets, ``"?(up)"`` or ``"?(down)"``. None for a cell that states none."""
    if not isinstance(symbol, str):
        raise TypeError(f"symbol_sign: symbol must be a string; got {type(symbol).__name__}")
    text = symbol.strip()
    if text.startswith(("⇑", "↑")) or text.startswith("?") and "(up)" in text:
        return 1
    if text.startswith(("↓", "⇓")) or text.startswith("?") and "(down)" in text:
        return -1
    if text.startswith(("–", "∼")):
        return 0
    return None


def agreement(ratio: float, symbol: str, *, threshold: float = THRESHOLD) -> str:
    """Whether a computed change by the ratio ``r`` agrees with a published cell ``symbol`` (as
    :func:`symbol_sign` reads it): ``"yes"`` for the same direction (:func:`trend_sign`), ``"no"`` for another,
    ``"possibly"`` for no effect against a lost symbol that carries a direction (``"?(up)"``: the lost glyph
    may be [Kouroussis2012]'s "poor sensibility"), ``""`` for a cell that states no direction."""
    stated = symbol_sign(symbol)
    computed = trend_sign(ratio, threshold=threshold)
    if stated is None:
        return ""
    if stated == computed:
        return "yes"
    return "possibly" if symbol.strip().startswith("?") and computed == 0 else "no"


def trend_table(
    results: pd.DataFrame,
    ranges: dict,
    indicators: dict,
    *,
    reference: dict | None = None,
    threshold: float = THRESHOLD,
    high: float = HIGH,
) -> pd.DataFrame:
    """[Kouroussis2012] Table 9 of a parameter study: for each parameter, each indicator's ratio from the low to
    the high end of its range and its :func:`trend`; beside a published table, its cells and the
    :func:`agreement`.

    Parameters
    ----------
    results : pandas.DataFrame
        One row per case, indexed by (parameter, case), the indicators in columns.
    ranges : dict
        ``{parameter: (low case, high case)}``: the rows whose ratio is taken, ``results.loc[(parameter,
        high)] / results.loc[(parameter, low)]``.
    indicators : dict
        ``{label: column}``: the indicators, by the label of their columns in the table.
    reference : dict, optional
        ``{parameter: {label: symbol}}``: the published cells (a symbol of :data:`SYMBOLS`, or ``"?"`` with the
        text's direction for a lost one, see :func:`symbol_sign`); a label missing from a row states nothing.
    threshold, high : float
        As for :func:`trend`.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``parameter``: ``low``, ``high``, and for each label ``"<label> ratio"``,
        ``"<label> trend"`` and, with ``reference``, ``"<label> reference"`` and ``"<label> agrees"``.
    """
    owner = "trend_table"
    threshold, high = _limits(owner, threshold, high)
    if not isinstance(results, pd.DataFrame) or results.index.nlevels != 2:
        raise TypeError(f"{owner}: results must be a pandas.DataFrame indexed by (parameter, case)")
    missing = [c for c in indicators.values() if c not in results.columns]
    if missing:
        raise ValueError(f"{owner}: results has no column {missing}; its columns are {list(results.columns)}")
    rows = []
    for param, (low, high_case) in ranges.items():
        for case in (low, high_case):
            if (param, case) not in results.index:
                raise ValueError(f"{owner}: results has no row ({param!r}, {case!r})")
        row = {"parameter": param, "low": low, "high": high_case}
        for label, col in indicators.items():
            ratio = float(results.loc[(param, high_case), col] / results.loc[(param, low), col])
            row[f"{label} ratio"] = ratio
            row[f"{label} trend"] = trend(ratio, threshold=threshold, high=high)
            if reference is not None:
                cell = reference.get(param, {}).get(label, "")
                row[f"{label} reference"] = cell
                row[f"{label} agrees"] = agreement(ratio, cell, threshold=threshold)
        rows.append(row)
    return pd.DataFrame(rows).set_index("parameter")
