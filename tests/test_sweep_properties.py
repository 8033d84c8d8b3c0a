"""Laws a sweep must obey on any valid grid (issue 23), checked with hypothesis: the result has the grid's
coordinates in the grid's order and each cell is its own case's value; a run interrupted and resumed with the
same ``out`` equals one uninterrupted run.

As in ``tests/test_properties.py``, ``HYPOTHESIS_PROFILE=long`` runs a hundred times as many examples, random;
the default is a few, derandomized. The cases run here (``processes=0``): the laws are about the grid and the
case files, not the workers (tests/test_sweep.py runs those).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tgvkit as tg

LONG = os.environ.get("HYPOTHESIS_PROFILE", "ci") == "long"


def budget(examples):
    return settings(
        max_examples=100 * examples if LONG else examples,
        deadline=None,
        derandomize=not LONG,
        database=None,
        suppress_health_check=[HealthCheck.too_slow],
    )


def case(a, b=1.0):
    """A case whose value tells its grid point: 1000 a + b (and a vector of two, to check a case's own dims)."""
    import xarray as xr

    return xr.Dataset({"value": ((), 1000.0 * a + b), "pair": (("k",), [a, b])}, coords={"k": [0, 1]})


# distinct values in any order (a grid's values are not sorted by the sweep: the order is the user's)
values = st.lists(st.integers(-50, 50).map(float), min_size=1, max_size=4, unique=True)


@budget(6)
@given(a=values, b=values)
def test_the_grid_in_its_order_and_each_cell_its_case(a, b):
    """The result's dims are the grid's names in order, its coordinates the values in the order given, and the
    cell at (a_i, b_j) holds case(a_i, b_j): the sweep must neither sort nor mix up the cases."""
    ds = tg.sweep.run(case, {"a": a, "b": b}, processes=0, progress=False)
    assert list(ds["value"].dims) == ["a", "b"] and ds["pair"].dims == ("a", "b", "k")
    assert ds["a"].values.tolist() == a and ds["b"].values.tolist() == b
    expected = 1000.0 * np.array(a)[:, None] + np.array(b)[None, :]
    np.testing.assert_array_equal(ds["value"].values, expected)
    np.testing.assert_array_equal(ds["pair"].values[..., 0], np.broadcast_to(np.array(a)[:, None], expected.shape))
    assert not ds["failed"].any() and ds.attrs["sweep_cases_computed"] == len(a) * len(b)


@budget(6)
@given(a=values, b=values, data=st.data())
def test_an_interrupted_run_resumed_equals_one_run(a, b, data):
    """A run that stopped after some cases (here: one over a part of the grid, which writes exactly those case
    files), resumed over the whole grid with the same out, computes only the rest and gives what one
    uninterrupted run gives, bit for bit: a reused case is read back exactly as it was written."""
    done_a = data.draw(st.lists(st.sampled_from(a), min_size=1, unique=True))
    done_b = data.draw(st.lists(st.sampled_from(b), min_size=1, unique=True))
    folder = Path(tempfile.mkdtemp(prefix="sweep-property-"))
    try:
        tg.sweep.run(case, {"a": done_a, "b": done_b}, out=folder, processes=0, progress=False)
        resumed = tg.sweep.run(case, {"a": a, "b": b}, out=folder, processes=0, progress=False)
        single = tg.sweep.run(case, {"a": a, "b": b}, processes=0, progress=False)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    assert resumed.attrs["sweep_cases_reused"] == len(done_a) * len(done_b)
    assert resumed.attrs["sweep_cases_computed"] == len(a) * len(b) - len(done_a) * len(done_b)
    for name in ("value", "pair", "failed", "error"):
        np.testing.assert_array_equal(resumed[name].values, single[name].values)
