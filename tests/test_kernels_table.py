"""The ground tables' interpolation kernels (tgvkit/_kernels/table.py) against exact values.

The tables and lines hold ``k G(k)`` on nodes uniform in ln k (and, for a table, in arcsinh(|omega| / (k v0)));
the kernels interpolate by four-point Lagrange weights in each direction and divide by k. Lagrange cubics
reproduce a cubic polynomial exactly, so a table filled with a cubic in the node coordinates must be read back
to rounding (1e-12 relative: the sums of four terms of order 1 and the logarithms of the positions) at any
point between the nodes, including the stencils clamped at both ends. A wrong weight, index or scale changes
the result at order 1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tgvkit._kernels import table as kt

LNK0, STEP, NODES, START = math.log(0.1), 0.3, 12, 5


def _cubic(c, x):
    return c[0] + c[1] * x + c[2] * x * x + c[3] * x**3


# complex cubics in the node index, one per column of a line (G_rr, G_rz, G_tt, G_zz)
COEFFS = [
    (1.0 + 0.5j, -0.3 + 0.1j, 0.02 - 0.01j, 0.004 + 0.001j),
    (-2.0 + 1.0j, 0.7 - 0.2j, -0.05 + 0.03j, -0.002 + 0.0005j),
    (0.3 - 0.4j, 0.1 + 0.2j, 0.01 + 0.0j, -0.001 - 0.002j),
    (4.0 - 1.0j, -1.1 + 0.4j, 0.09 - 0.02j, 0.003 + 0.004j),
]


@pytest.fixture(scope="module")
def lines():
    # a line of NODES nodes at START in a longer array (other lines before and after it)
    out = np.full((4, START + NODES + 3), np.nan + 0j)
    i = np.arange(NODES)
    for c, coeffs in enumerate(COEFFS):
        out[c, START : START + NODES] = _cubic(coeffs, i)
    return out


# fractional node positions: inside, at a node, in the clamped first and last stencils
POSITIONS = [0.0, 0.37, 1.0, 4.5, 7.25, 9.9, 10.6, 11.0]


@pytest.mark.parametrize("t", POSITIONS)
def test_line_rz_zz_reads_a_cubic_back(lines, t):
    k = math.exp(LNK0 + t * STEP)
    rz, zz = kt.line_rz_zz(lines, START, LNK0, STEP, NODES, k * k)
    assert rz == pytest.approx(_cubic(COEFFS[1], t) / k, rel=1e-12)
    assert zz == pytest.approx(_cubic(COEFFS[3], t) / k, rel=1e-12)


@pytest.mark.parametrize("t", POSITIONS)
def test_line_values_read_every_column_back(lines, t):
    k = math.exp(LNK0 + t * STEP)
    comps = np.array([0, 2, 3, 1], dtype=np.int64)
    res = np.zeros(4, dtype=complex)
    kt.line_values(lines, START, LNK0, STEP, NODES, k, comps, 3, res, np.zeros(4))
    for c in (0, 2, 3):
        assert res[c] == pytest.approx(_cubic(COEFFS[c], t) / k, rel=1e-12)
    assert res[1] == 0  # only the first nc components are written


def test_lookup_rz_zz_reads_a_bicubic_back():
    # a table in (ln k, arcsinh(|omega| / (k v0))): a product of cubics in the two node indices
    nk, ns, dlnk, ds, v0 = 9, 7, 0.25, 0.4, 150.0
    i, j = np.meshgrid(np.arange(nk), np.arange(ns), indexing="ij")
    table = np.zeros((4, nk, ns), dtype=complex)
    table[1] = _cubic(COEFFS[1], i) * _cubic(COEFFS[0], j)
    table[3] = _cubic(COEFFS[3], i) * _cubic(COEFFS[2], j)
    wk, wv = np.zeros(4), np.zeros(4)
    for ti, tj in [(0.2, 0.1), (3.5, 2.75), (7.9, 5.6), (4.0, 3.0)]:
        k = math.exp(LNK0 + ti * dlnk)
        omega = k * v0 * math.sinh(tj * ds)
        want_rz = _cubic(COEFFS[1], ti) * _cubic(COEFFS[0], tj) / k
        want_zz = _cubic(COEFFS[3], ti) * _cubic(COEFFS[2], tj) / k
        rz, zz = kt.lookup_rz_zz(table, LNK0, dlnk, ds, v0, k, omega, wk, wv)
        assert rz == pytest.approx(want_rz, rel=1e-12)
        assert zz == pytest.approx(want_zz, rel=1e-12)
        # a negative frequency: G_zz is the conjugate, G_rz minus the conjugate (exp(+i omega t), real in time)
        rz, zz = kt.lookup_rz_zz(table, LNK0, dlnk, ds, v0, k, -omega, wk, wv)
        assert rz == pytest.approx(-np.conj(want_rz), rel=1e-12)
        assert zz == pytest.approx(np.conj(want_zz), rel=1e-12)


@pytest.mark.parametrize("b", [0.3, 1.2])
def test_rocking_weight_is_the_transform_of_the_rocking_pressure(b):
    # Q(gamma) = int_{-b}^{b} (y / b) exp(-i gamma y) dy, by quadrature, on both sides of the series' switch
    # (x = b gamma = 1e-2); the series leaves out 3 x^4 / 840 of q relative, 4e-11 at the switch (1e-9 allowed)
    from scipy.integrate import quad

    for x in (1e-4, 5e-3, 0.0099, 0.0101, 0.5, 3.0, 11.0):
        g = x / b
        q = quad(lambda y, g=g: y / b * math.sin(g * y), -b, b, epsabs=0, epsrel=1e-11, limit=200)[0]
        # Q = -i q (the cosine part of an odd pressure vanishes)
        assert kt.rocking_weight(g, b) == pytest.approx(q * q, rel=1e-9)
