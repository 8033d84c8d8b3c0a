"""The small dense solve that the Numba kernels share (tgvkit._kernels.linalg, issue 26), against NumPy's."""

from __future__ import annotations

import numpy as np
import pytest

from tgvkit._kernels.linalg import solve


@pytest.mark.parametrize("dtype", [float, complex])
@pytest.mark.parametrize("n, m", [(1, 1), (2, 1), (4, 4), (7, 3)])
def test_solve_matches_numpy(dtype, n, m):
    rng = np.random.default_rng(n + 10 * m)
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, m))
    if dtype is complex:
        a = a + 1j * rng.standard_normal((n, n))
        b = b + 1j * rng.standard_normal((n, m))
    x = b.copy()
    assert solve(a.copy(), x, n, m)
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-12, atol=1e-12 * np.abs(x).max())


def test_solve_pivots_and_uses_the_leading_blocks():
    # a zero on the diagonal needs a row swap; only the leading n x n and n x m blocks of the (larger)
    # workspaces take part, the rest is left as it was
    a = np.array([[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 2.0]])
    b = np.array([[1.0, 0.0], [2.0, 1.0], [3.0, -1.0]])
    wa = np.full((5, 5), 7.0)
    wb = np.full((5, 4), 7.0)
    wa[:3, :3], wb[:3, :2] = a, b
    assert solve(wa, wb, 3, 2)
    np.testing.assert_allclose(wb[:3, :2], np.linalg.solve(a, b), rtol=1e-14, atol=1e-15)
    assert np.all(wa[3:] == 7.0) and np.all(wa[:, 3:] == 7.0)
    assert np.all(wb[3:] == 7.0) and np.all(wb[:, 2:] == 7.0)


def test_singular_matrix_is_reported():
    a = np.array([[1.0, 2.0], [2.0, 4.0]])
    assert not solve(a, np.ones((2, 1)), 2, 1)
    assert not solve(np.zeros((3, 3), dtype=complex), np.ones((3, 1), dtype=complex), 3, 1)
