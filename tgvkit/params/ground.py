"""Parameters of the layered ground: viscoelastic layers over a half-space or a rigid base, validated on creation.

All quantities are SI (m, kg, Pa). The classes are frozen dataclasses:
build a variant with :func:`dataclasses.replace`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

from .. import _validate as v
from ..damping import check_model
from ..waves import rayleigh_speed as _rayleigh_root

__all__ = ["Layer", "Ground"]


def _field_state(obj) -> dict:
    """The pickled state of a parameter object: its fields only.

    The values that :func:`functools.cached_property` keeps in the instance's
    ``__dict__`` (the wave speeds) are left out: they follow from the fields,
    and without them the pickle of an object does not depend on whether its
    derived values were read. Equality, hashing, ``repr`` and
    :func:`dataclasses.fields` see the fields only anyway.
    """
    return {f.name: obj.__dict__[f.name] for f in dataclasses.fields(obj)}


@dataclass(frozen=True)
class Layer:
    """A homogeneous, isotropic viscoelastic soil layer ([TGV] section 2.4).

    Parameters
    ----------
    thickness : float
        Layer thickness [m]; ``math.inf`` for the half-space under the layers.
    youngs_modulus : float
        Young's modulus E [Pa].
    poisson_ratio : float
        Poisson's ratio, in (-1, 0.5).
    density : float
        Mass density [kg m-3].
    loss_factor : float
        Hysteretic loss factor eta (complex modulus ``E (1 + i eta sign(omega))``), >= 0.
    """

    thickness: float
    youngs_modulus: float
    poisson_ratio: float
    density: float
    loss_factor: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "thickness", v.positive("Layer", "thickness", self.thickness, allow_inf=True))
        set_(self, "youngs_modulus", v.positive("Layer", "youngs_modulus", self.youngs_modulus))
        set_(self, "poisson_ratio", v.in_interval("Layer", "poisson_ratio", self.poisson_ratio, -1.0, 0.5))
        set_(self, "density", v.positive("Layer", "density", self.density))
        set_(self, "loss_factor", v.positive("Layer", "loss_factor", self.loss_factor, allow_zero=True))
        # the wave speeds follow from the ratio of the moduli to the density: one that overflows (or underflows
        # to 0) would reach the kernels as inf or 0
        for name in ("shear_wave_speed", "compression_wave_speed"):
            speed = getattr(self, name)
            if not (math.isfinite(speed) and speed > 0):
                raise ValueError(
                    f"Layer: youngs_modulus = {self.youngs_modulus!r} Pa and density = {self.density!r} "
                    f"kg/m3 give {name} = {speed!r} m/s, which is not a finite number > 0; give a "
                    "modulus and a density of physical magnitude"
                )

    @classmethod
    def from_wave_speeds(cls, thickness, shear_wave_speed, compression_wave_speed, density, loss_factor=0.0):
        """Build a layer from its shear and compression wave speeds [m s-1].

        ``mu = rho cS^2`` and ``nu`` from ``(cP/cS)^2 = 2 (1 - nu) / (1 - 2 nu)``;
        a Poisson ratio in (-1, 0.5) needs ``cP/cS > sqrt(4/3)``.
        """
        cs = v.positive("Layer", "shear_wave_speed", shear_wave_speed)
        cp = v.positive("Layer", "compression_wave_speed", compression_wave_speed)
        rho = v.positive("Layer", "density", density)
        ratio2 = (cp / cs) ** 2
        if ratio2 <= 4.0 / 3.0:
            raise ValueError(
                "Layer.compression_wave_speed must exceed sqrt(4/3) times the shear wave speed "
                f"(Poisson ratio > -1); got cP = {cp!r}, cS = {cs!r}"
            )
        nu = (ratio2 - 2.0) / (2.0 * (ratio2 - 1.0))
        mu = rho * cs**2
        return cls(thickness, 2.0 * mu * (1.0 + nu), nu, rho, loss_factor)

    @property
    def shear_modulus(self) -> float:
        """mu = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def lame_lambda(self) -> float:
        """lambda = E nu / ((1 + nu)(1 - 2 nu)) [Pa]."""
        nu = self.poisson_ratio
        return self.youngs_modulus * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))

    @property
    def shear_wave_speed(self) -> float:
        """cS = sqrt(mu / rho) [m s-1]."""
        return math.sqrt(self.shear_modulus / self.density)

    @property
    def compression_wave_speed(self) -> float:
        """cP = sqrt((lambda + 2 mu) / rho) [m s-1]."""
        return math.sqrt((self.lame_lambda + 2.0 * self.shear_modulus) / self.density)

    @functools.cached_property
    def rayleigh_speed(self) -> float:
        """Rayleigh wave speed of a half-space of this material [m s-1] (exact root, computed once).

        :func:`tgvkit.waves.rayleigh_speed` of the layer's shear wave speed and Poisson ratio.
        """
        return _rayleigh_root(self.shear_wave_speed, self.poisson_ratio)

    def __getstate__(self):
        return _field_state(self)


@dataclass(frozen=True)
class Ground:
    """Horizontal layers over a homogeneous half-space or a rigid base ([TGV] ``iyesho``).

    Parameters
    ----------
    layers : sequence of Layer
        The layers from the surface down, each of finite thickness; may be empty
        for a homogeneous half-space.
    base : Layer or "rigid"
        The half-space under the layers (a ``Layer`` of infinite thickness,
        ``iyesho = 1``) or ``"rigid"`` for a rigid foundation (``iyesho = 0``).
    damping : {"hysteretic", "viscous"}
        How the layers' loss factors enter ([TGV] ``idamper2``): hysteretic,
        ``mu (1 + i eta sign(omega))``, or viscous, ``mu (1 + i eta omega / omega_ref)``
        with ``omega_ref = 2 pi reference_frequency`` (so eta is the loss factor
        at that frequency; [Kouroussis2012]'s ``beta = 0.0003 s`` is ``eta / omega_ref``).
    reference_frequency : float
        The frequency [Hz] at which a viscous layer has its loss factor.
    """

    layers: tuple = ()
    base: Layer | str = "rigid"
    damping: str = "hysteretic"
    reference_frequency: float = 1.0

    def __post_init__(self):
        layers = tuple(self.layers) if not isinstance(self.layers, Layer) else (self.layers,)
        for i, layer in enumerate(layers):
            if not isinstance(layer, Layer):
                raise TypeError(f"Ground.layers[{i}] must be a Layer; got {type(layer).__name__}")
            if math.isinf(layer.thickness):
                raise ValueError(
                    f"Ground.layers[{i}].thickness must be finite (the half-space goes in `base`); got inf"
                )
        object.__setattr__(self, "layers", layers)
        if isinstance(self.base, str):
            if self.base != "rigid":
                raise ValueError(f"Ground.base must be a Layer or 'rigid'; got {self.base!r}")
            if not layers:
                raise ValueError("Ground.layers must not be empty when Ground.base is 'rigid'")
        elif isinstance(self.base, Layer):
            if not math.isinf(self.base.thickness):
                raise ValueError(f"Ground.base.thickness must be math.inf (a half-space); got {self.base.thickness!r}")
        else:
            raise TypeError(f"Ground.base must be a Layer or 'rigid'; got {type(self.base).__name__}")
        check_model("Ground", self.damping)
        object.__setattr__(
            self, "reference_frequency", v.positive("Ground", "reference_frequency", self.reference_frequency)
        )

    @property
    def rigid_base(self) -> bool:
        return isinstance(self.base, str)

    @property
    def interface_depths(self) -> tuple:
        """Depths of the layer interfaces [m], the surface (0) first, the top of the base last."""
        depths = [0.0]
        for layer in self.layers:
            depths.append(depths[-1] + layer.thickness)
        return tuple(depths)

    @property
    def all_layers(self) -> tuple:
        """The layers followed by the half-space (if any)."""
        return self.layers + (() if self.rigid_base else (self.base,))

    # Wave speeds over the layers and the half-space, computed once (the ground is immutable). They are not
    # fields: equality, hashing, repr and pickling ignore them.

    @functools.cached_property
    def rayleigh_speeds(self) -> tuple:
        """Rayleigh speed of each entry of :attr:`all_layers` [m s-1] (exact roots, :attr:`Layer.rayleigh_speed`)."""
        return tuple(layer.rayleigh_speed for layer in self.all_layers)

    @functools.cached_property
    def min_rayleigh_speed(self) -> float:
        """The smallest Rayleigh speed of the layers and the half-space [m s-1]."""
        return min(self.rayleigh_speeds)

    @functools.cached_property
    def min_shear_wave_speed(self) -> float:
        """The smallest shear wave speed of the layers and the half-space [m s-1]."""
        return min(layer.shear_wave_speed for layer in self.all_layers)

    @functools.cached_property
    def max_shear_wave_speed(self) -> float:
        """The largest shear wave speed of the layers and the half-space [m s-1]."""
        return max(layer.shear_wave_speed for layer in self.all_layers)

    @functools.cached_property
    def max_compression_wave_speed(self) -> float:
        """The largest compression wave speed of the layers and the half-space [m s-1]."""
        return max(layer.compression_wave_speed for layer in self.all_layers)

    @functools.cached_property
    def min_loss_factor(self) -> float:
        """The smallest loss factor of the layers and the half-space."""
        return min(layer.loss_factor for layer in self.all_layers)

    def __getstate__(self):
        return _field_state(self)

    def wave_speeds(self):
        """Compression, shear and Rayleigh speeds of every layer (and the half-space), a DataFrame."""
        import pandas as pd

        rows = []
        for i, layer in enumerate(self.all_layers):
            rows.append(
                {
                    "layer": "half-space" if math.isinf(layer.thickness) else str(i + 1),
                    "thickness": layer.thickness,
                    "compression_wave_speed": layer.compression_wave_speed,
                    "shear_wave_speed": layer.shear_wave_speed,
                    "rayleigh_speed": layer.rayleigh_speed,
                }
            )
        return pd.DataFrame(rows).set_index("layer")
