"""Laws the free field must obey on any valid input (issue 23), checked with hypothesis: linear in the forces,
the superposition of sources, a zero force giving zero, and the reciprocity of source and receiver.

As in ``tests/test_properties.py``, ``HYPOTHESIS_PROFILE=long`` runs a hundred times as many examples, random;
the default is a few, derandomized (the same cases on every run). One set of transfer functions serves every
example of a property (they are the expensive part, and every law below is about what is done with them).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import tgvkit as tg

LONG = os.environ.get("HYPOTHESIS_PROFILE", "ci") == "long"
DT = 1.0 / 1000.0  # [s] the forces' step
N_TIME = 200  # 0.2 s of forces
SOURCES = np.array([0.0, 0.6, 1.2])  # [m] along the track
DISTANCES = [3.0, 8.0]  # [m] from the track, at x = 0.6 m
F_MAX = 80.0  # [Hz]


def budget(examples):
    return settings(
        max_examples=100 * examples if LONG else examples,
        deadline=None,
        derandomize=not LONG,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    )


@pytest.fixture(scope="module")
def ground():
    return tg.examples.seed003_ground()


@pytest.fixture(scope="module")
def transfer(ground):
    """The transfer functions of the longest record any example needs (every source's force varies)."""
    probe = forces_of(np.outer(np.linspace(0.0, 1.0, N_TIME), np.ones(SOURCES.size)))
    duration = tg.freefield.record_extent(probe, ground, DISTANCES, at=0.6, max_frequency=F_MAX)["duration"]
    receivers = np.c_[np.full(len(DISTANCES), 0.6), DISTANCES]
    return tg.freefield.transfer(
        ground, np.c_[SOURCES, np.zeros(SOURCES.size)], receivers, duration=duration, max_frequency=F_MAX
    )


def forces_of(values):
    return xr.DataArray(
        values,
        dims=("time", "sleeper"),
        coords={"time": np.arange(values.shape[0]) * DT, "sleeper_position": ("sleeper", SOURCES)},
        attrs={"units": "N"},
    )


def field(forces, ground, transfer):
    return tg.freefield.ground_velocity(
        forces, ground, DISTANCES, at=0.6, max_frequency=F_MAX, transfer_functions=transfer
    )


# forces of tens of kN that vary at every source (a sleeper under a passing wheel): random values on a smooth base
histories = arrays(np.float64, (N_TIME, SOURCES.size), elements=st.floats(-1.0, 1.0))


def varying(noise):
    """A force history that changes at every source, from ``noise``: a ramp per source plus the noise, in N."""
    t = np.linspace(0.0, 1.0, N_TIME)[:, None]
    return 5e4 * (t * np.array([1.0, -0.5, 0.8]) + 0.1 * noise)


@budget(4)
@given(
    a=histories,
    b=histories,
    alpha=st.floats(-3.0, 3.0).filter(lambda x: abs(x) > 0.1),
    beta=st.floats(-3.0, 3.0).filter(lambda x: abs(x) > 0.1),
)
def test_linear_in_the_forces(ground, transfer, a, b, alpha, beta):
    """The ground is linear (a viscoelastic layered medium) and the transform is linear: the response to
    alpha F1 + beta F2 is alpha v1 + beta v2, to round-off (1e-9 of the largest velocity; the output grids of the
    three calls are the same because every source varies in all of them)."""
    f1, f2 = varying(a), varying(b)
    v1 = field(forces_of(f1), ground, transfer)
    v2 = field(forces_of(f2), ground, transfer)
    v12 = field(forces_of(alpha * f1 + beta * f2), ground, transfer)
    for name in ("u", "v", "w"):
        expected = alpha * v1[name].values + beta * v2[name].values
        scale = np.abs(expected).max() + np.abs(v12[name].values).max()
        np.testing.assert_allclose(v12[name].values, expected, rtol=0, atol=1e-9 * scale)


@budget(3)
@given(noise=histories)
def test_superposition_of_sources(ground, transfer, noise):
    """Each source's force on its own, held at its first value elsewhere, adds up to all of them together:
    the response is a sum over the sources of each one's convolution."""
    full = varying(noise)
    outputs = [field(forces_of(full), ground, transfer)["w"].values]
    for s in range(SOURCES.size):
        alone = np.repeat(full[:1], N_TIME, axis=0)  # every source held at its first force ...
        alone[:, s] = full[:, s]  # ... but this one
        outputs.append(field(forces_of(alone), ground, transfer)["w"].values)
    # (a source held constant throws no wave, so a part's output may end sooner than the whole's: the output
    # runs until the waves of the sources that vary have passed; all share one transfer, one periodic record,
    # so on the common span the sum is exact to round-off)
    n = min(o.shape[0] for o in outputs)
    together, parts = outputs[0][:n], sum(o[:n] for o in outputs[1:])
    np.testing.assert_allclose(parts, together, rtol=0, atol=1e-9 * np.abs(together).max())


@budget(3)
@given(level=st.floats(-1e5, 1e5))
def test_constant_forces_give_no_velocity(ground, transfer, level):
    """Loads held at any constant value from before the record to after it throw no wave: the velocity is zero
    (exactly: the force rate is zero), the displacement the static response."""
    out = field(forces_of(np.full((N_TIME, SOURCES.size), level)), ground, transfer)
    assert np.all(out["w"].values == 0.0) and np.all(out["u"].values == 0.0)


@budget(3)
@given(x1=st.floats(-5.0, 5.0), y1=st.floats(-5.0, 5.0), x2=st.floats(-5.0, 5.0), y2=st.floats(-5.0, 5.0))
def test_reciprocity_of_source_and_receiver(ground, x1, y1, x2, y2):
    """On a horizontally layered ground the vertical response at q to a vertical point load at p is the
    response at p to the load at q (Betti's reciprocity; here also the axial symmetry: it depends on |p - q|
    alone). To round-off of the one transfer computation."""
    p, q = np.array([x1, y1]), np.array([x2, y2])
    if np.hypot(*(p - q)) < 0.5:
        q = p + np.array([0.5, 0.3])
    forward = tg.freefield.transfer(ground, [p], [q], duration=0.25, max_frequency=40.0)
    backward = tg.freefield.transfer(ground, [q], [p], duration=0.25, max_frequency=40.0)
    np.testing.assert_allclose(forward.w, backward.w, rtol=1e-12, atol=0)
    # the horizontal components turn with the direction: u_q(p) = -u_p(q) for the radial displacement
    np.testing.assert_allclose(forward.u, -backward.u, rtol=1e-12, atol=1e-30)
