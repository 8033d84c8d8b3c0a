"""Plain NumPy/SciPy reference implementations, for the tests and the benchmarks (small inputs only)."""
