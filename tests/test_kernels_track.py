"""The track's kernels (tgvkit/_kernels/track.py) against numpy's own evaluations of the same sums and solves."""

import numpy as np
import pytest

from tgvkit._kernels import track as kt


def test_unit_load_solve_is_numpys_solve():
    # stacks of complex 3 x 3 and 4 x 4 systems, below and above the serial threshold, with an addition at
    # the last diagonal entry: the elimination with partial pivoting agrees with LAPACK's to rounding (a few
    # 1e-16 of the solution measured; 1e-13 leaves room for the pivot order, which differs between the
    # modulus and |Re| + |Im|)
    rng = np.random.default_rng(7)
    for n, rows in ((3, 100), (4, kt.SERIAL_ROWS + 37)):
        k = rng.normal(size=(n, n, rows)) + 1j * rng.normal(size=(n, n, rows))
        extra = rng.normal(size=rows) + 1j * rng.normal(size=rows)
        full = np.moveaxis(k, -1, 0).copy()
        full[:, n - 1, n - 1] += extra
        rhs = np.zeros((rows, n, 1), dtype=complex)
        rhs[:, 0] = 1.0
        want = np.linalg.solve(full, rhs)[..., 0]
        got = kt.unit_load_solve(k, extra, n)
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())
        # the leading block alone (a rigid foundation: the interface fixed)
        want = np.linalg.solve(np.moveaxis(k[: n - 1, : n - 1], -1, 0), rhs[:, : n - 1])[..., 0]
        np.testing.assert_allclose(kt.unit_load_solve(k, 0.0, n - 1), want, rtol=1e-13, atol=1e-13 * np.abs(want).max())


def test_unit_load_solve_refuses_a_singular_system():
    k = np.zeros((3, 3, 5), dtype=complex)
    k[0, 0] = k[1, 1] = k[2, 2] = 1.0
    k[:, :, 3] = 0.0
    with pytest.raises(np.linalg.LinAlgError):
        kt.unit_load_solve(k, 0.0, 3)


def test_pair_sums_are_the_direct_sums():
    # sum_r vw_r exp(+-i beta_r x) at the separations of irregular positions, two blocks of rows: against
    # numpy's complex exponential of beta (r_k - r_l) directly. The kernel's phases are products of the
    # steps' (up to 11 products here): their rounding ~ 11 eps |beta x| (|beta x| <= 3000) is 1e-11 of a
    # term at most; the sums of 5000 random terms are ~70 times a term, so 1e-12 of the sum of |terms|
    rng = np.random.default_rng(3)
    a = np.sort(np.concatenate([[0.0], np.cumsum(rng.choice([2.5, 3.0, 11.3, 14.2], size=11))]))
    beta = rng.uniform(-20.0, 20.0, size=5000)
    vw = rng.normal(size=beta.size) + 1j * rng.normal(size=beta.size)
    starts = np.array([0, 1800, beta.size])
    r = a - a[0]
    steps, step_of = np.unique(np.diff(r), return_inverse=True)
    front, rear = np.tril_indices(a.size)
    got = kt.pair_sums(beta, vw, starts, steps, step_of, front, rear)
    for f in range(2):
        rows = slice(starts[f], starts[f + 1])
        x = r[front] - r[rear]
        phase = np.exp(1j * np.outer(x, beta[rows]))
        scale = np.abs(vw[rows]).sum()
        np.testing.assert_allclose(got[f, :, 0], phase @ vw[rows], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(got[f, :, 1], phase.conj() @ vw[rows], rtol=0, atol=1e-12 * scale)
