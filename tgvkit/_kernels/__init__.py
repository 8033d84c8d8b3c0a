"""Numba kernels of tgvkit: plain functions on NumPy arrays, compiled once (``cache=True``).

Each file serves one sub-model (the layered ground, its dispersion, the ground tables, the track-ground
coupling, the time-domain track); the physics modules above call them with arrays, never with objects, and
turn their results into labelled data.
"""
