"""The parameter sets of the source documents' worked examples, ready to use."""

from __future__ import annotations

from .params import BallastedTrack, Ground, Layer

__all__ = ["seed000_track", "seed000_ground"]


def seed000_track() -> BallastedTrack:
    """The ballasted track of the TGV Mk3 example (seed 000 Table 6; Table 8 gives b = 1.35 m)."""
    return BallastedTrack(
        rail_mass=120.0,
        rail_bending_stiffness=1.26e7,
        rail_loss_factor=0.01,
        pad_stiffness=3.5e8,
        pad_loss_factor=0.15,
        sleeper_mass=490.0,
        ballast_mass=1200.0,
        ballast_stiffness=3.15e8,
        ballast_loss_factor=1.0,
        half_width=1.35,
    )


def seed000_ground() -> Ground:
    """The ground of the TGV Mk3 example: one 2 m layer over a half-space (seed 000 Table 7)."""
    return Ground(
        layers=(Layer(thickness=2.0, youngs_modulus=30e6, poisson_ratio=0.47, density=1550.0, loss_factor=0.1),),
        base=Layer(thickness=float("inf"), youngs_modulus=360e6, poisson_ratio=0.49, density=2000.0,
                   loss_factor=0.1),
    )
