"""Checks of a study against its sources, as data: what a notebook checks, the value it expects and where that
comes from, the value it computed, and whether it holds.

A study that reproduces a paper checks the paper's statements on its own
numbers. Those statements were made for the paper's inputs: on a site of a
user's own they need not hold, and a study must not stop there. So each check
is a row of a table, not an ``assert``:

>>> import tgvkit as tg
>>> checks = tg.checks.Checks("Mk3 example", source_inputs=True)
>>> checks.add("largest force falls with speed", 1530.0 < 1610.0, computed="1530 N at 83 m/s, 1610 N at 25 m/s",
...            expected="lower at the higher speed", source="[TGV] section 5, conclusion 1")
True
>>> checks.within("axle load", 79223.0, 79169.3, rel=2e-3, source="[TGV] Table 8", scope="model")
True
>>> checks.table()[["check", "holds", "applies"]]                  # doctest: +SKIP

Each check has a ``scope``: ``"source"`` for a statement of the source,
made for its inputs (it applies only when the study runs on them,
``source_inputs=True``), ``"model"`` for what the model must satisfy on any
inputs (a consistency, a limit, an invariant). :meth:`Checks.finish` ends the
study: with ``mode="report"`` (the default) it shows the table and returns it;
with ``mode="strict"`` it raises :class:`ChecksFailed` listing every check
that applies and does not hold, the behaviour a test or CI wants.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["Checks", "ChecksFailed", "MODES", "SCOPES", "is_source"]

#: what :meth:`Checks.finish` does with checks that fail: show them ("report") or raise ("strict")
MODES = ("report", "strict")
#: a check states the source's result for its inputs ("source") or what the model satisfies on any ("model")
SCOPES = ("source", "model")

_COLUMNS = ["check", "expected", "source", "computed", "holds", "scope", "applies"]


class ChecksFailed(AssertionError):
    """Raised by :meth:`Checks.finish` in ``"strict"`` mode: checks that apply did not hold (listed)."""


def _text(value) -> str:
    """A short readable form of a computed or expected value (4 significant digits)."""
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.4g}"
    if isinstance(value, dict):
        return ", ".join(f"{k}: {_text(v)}" for k, v in value.items())
    arr = np.asarray(value)
    if arr.dtype.kind in "iuf" and arr.ndim >= 1:
        flat = arr.ravel()
        if flat.size > 8:  # a long array: its count and range, not every value
            return f"{flat.size} values in [{np.nanmin(flat):.4g}, {np.nanmax(flat):.4g}]"
        return "[" + ", ".join(f"{x:.4g}" for x in flat) + "]"
    return str(value)


def is_source(given, source) -> bool:
    """Whether an input of a study is its source's: parameter objects compared by their parameters
    (:func:`tgvkit.study.to_plain`), numbers and sequences of numbers to a relative 1e-9, others by ``==``."""
    from ._labels import to_plain

    if dataclasses.is_dataclass(given) or dataclasses.is_dataclass(source):
        return (
            dataclasses.is_dataclass(given) and dataclasses.is_dataclass(source) and to_plain(given) == to_plain(source)
        )
    if given is None or source is None:
        return given is source
    try:
        a = np.asarray(given, dtype=float)
        b = np.asarray(source, dtype=float)
    except (TypeError, ValueError):
        return given == source
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=1e-9, atol=0.0))


@dataclasses.dataclass
class _Row:
    check: str
    expected: str
    source: str
    computed: str
    holds: bool
    scope: str
    applies: bool


class Checks:
    """The checks of one study (see the module).

    Parameters
    ----------
    study : str
        What is checked, for the messages (e.g. ``"Mk3 example"``).
    source_inputs : bool
        Whether the study runs on its source's inputs (then the checks of scope ``"source"`` apply).
    mode : {"report", "strict"}
        What :meth:`finish` does when a check that applies does not hold.
    """

    def __init__(self, study: str, *, source_inputs: bool, mode: str = "report"):
        if mode not in MODES:
            raise ValueError(f"Checks: mode must be one of {MODES}; got {mode!r}")
        self.study = str(study)
        self.source_inputs = bool(source_inputs)
        self.mode = mode
        self._rows: list[_Row] = []

    def add(self, check: str, holds, *, computed, expected, source: str, scope: str = "source") -> bool:
        """Record one check; returns whether it holds.

        Parameters
        ----------
        check : str
            What is checked, as a sentence ("PPV falls with distance").
        holds : bool
            Its outcome on the computed numbers.
        computed, expected
            The value computed and the value or rule expected (numbers, arrays or text).
        source : str
            Where the expectation comes from: a reference key and its table, figure or equation
            (``"[Kouroussis2012] Table 9"``), or the physics (``"static equilibrium"``).
        scope : {"source", "model"}
            See the module.
        """
        if scope not in SCOPES:
            raise ValueError(f"Checks.add: scope must be one of {SCOPES}; got {scope!r}")
        if not isinstance(check, str) or not check.strip():
            raise ValueError("Checks.add: check must be a non-empty sentence saying what is checked")
        outcome = bool(np.all(holds))
        applies = scope == "model" or self.source_inputs
        self._rows.append(_Row(check, _text(expected), str(source), _text(computed), outcome, scope, applies))
        return outcome

    def within(
        self,
        check: str,
        computed,
        expected,
        *,
        rel: float | None = None,
        abs: float | None = None,
        source: str,
        scope: str = "source",
    ) -> bool:
        """Record that ``computed`` equals ``expected`` within a relative (``rel``) or absolute (``abs``)
        tolerance, elementwise; returns whether it holds."""
        if rel is None and abs is None:
            raise ValueError("Checks.within: give rel or abs, the tolerance")
        a = np.asarray(computed, dtype=float)
        b = np.asarray(expected, dtype=float)
        tolerance = np.maximum(0.0 if rel is None else rel * np.abs(b), 0.0 if abs is None else abs)
        try:
            holds = bool(np.all(np.abs(a - b) <= tolerance))
        except ValueError:  # shapes that do not broadcast
            holds = False
        limit = " and ".join(
            t
            for t in (None if rel is None else f"{rel:.3g} relative", None if abs is None else f"{abs:.3g} absolute")
            if t
        )
        return self.add(
            check, holds, computed=computed, expected=f"{_text(expected)} within {limit}", source=source, scope=scope
        )

    def __len__(self):
        return len(self._rows)

    def table(self) -> pd.DataFrame:
        """One row per check: ``check``, ``expected``, ``source``, ``computed``, ``holds``, ``scope``, ``applies``
        (whether it applies to this study's inputs)."""
        return pd.DataFrame([dataclasses.astuple(r) for r in self._rows], columns=_COLUMNS)

    def failed(self) -> pd.DataFrame:
        """The checks that apply and do not hold."""
        t = self.table()
        return t[t["applies"] & ~t["holds"]]

    def save(self, path) -> Path:
        """Write the table as CSV (the tests and sweeps read it back with :func:`pandas.read_csv`)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.table().to_csv(path, index=False)
        return path

    def summary(self) -> str:
        """One line: how many checks hold, how many apply to these inputs."""
        t = self.table()
        applies = t[t["applies"]]
        text = f"{self.study}: {int(applies['holds'].sum())} of {len(applies)} checks that apply hold"
        others = t[~t["applies"]]
        if len(others):
            text += (
                f"; {len(others)} more are the source's statements for its own inputs, not these "
                f"({int(others['holds'].sum())} of them hold here)"
            )
        return text

    def finish(self, path=None) -> pd.DataFrame:
        """End the study's checks: write the table to ``path`` (if given), print :meth:`summary` and return the
        table; in ``"strict"`` mode raise :class:`ChecksFailed` if a check that applies does not hold."""
        if path is not None:
            self.save(path)
        print(self.summary())
        failed = self.failed()
        if self.mode == "strict" and len(failed):
            listed = "; ".join(
                f"{r.check} (computed {r.computed}, expected {r.expected}, {r.source})" for r in failed.itertuples()
            )
            raise ChecksFailed(f"{self.study}: {len(failed)} of {len(self)} checks failed: {listed}")
        return self.table()

    def __repr__(self):
        return f"Checks({self.study!r}, {len(self)} checks, source_inputs={self.source_inputs}, mode={self.mode!r})"
