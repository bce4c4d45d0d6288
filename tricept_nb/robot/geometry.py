"""Dimensions of the Tricept: the moving and base triangles and the platform offset."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..validation import ParameterTypeError, check_choice, check_real

__all__ = ["TriceptGeometry", "PASSIVE_LEG_MODELS", "PRESETS", "check_geometry", "check_passive_leg", "check_preset"]

#: Names accepted by :meth:`TriceptGeometry.preset`.
PRESETS = ("paper_fit", "extremes_fit", "machine_size")

#: ``"fixed"``: the passive leg's length ``c`` stays along the base z axis, as Eq. (8) of the
#: paper models it. ``"rotating"``: the passive leg turns with the platform, as in the paper's
#: Figure 1 and the industrial Tricept (``OP = R (c + d) e_z``).
PASSIVE_LEG_MODELS = ("fixed", "rotating")


def check_passive_leg(passive_leg: str) -> str:
    """Return ``passive_leg`` if it names a known model, else raise ``ValueError``."""
    if not isinstance(passive_leg, str) or passive_leg not in PASSIVE_LEG_MODELS:
        raise ValueError(
            f"passive_leg={passive_leg!r} is not a known model; choose one of {PASSIVE_LEG_MODELS}"
        )
    return passive_leg


@dataclass(frozen=True)
class TriceptGeometry:
    """Side lengths of the two equilateral triangles and the platform offset of a Tricept.

    Parameters
    ----------
    a : float
        Side length of the moving triangle A1 A2 A3 [mm]. Eq. (8) of the paper places the
        spherical joints at ``(a/√3, 0)``, ``(-a/(2√3), ±a/2)``: their distance to the centre
        is ``a/√3`` and to each other ``a``, so ``a`` is the side length, not the radius the
        text calls it.
    b : float
        Side length of the base triangle B1 B2 B3 [mm], Eq. (9) (same remark).
    d : float
        Offset from the passive leg's tip C to the platform centre P along the platform
        normal [mm]; may be zero or negative.

    Raises
    ------
    ValueError
        If a value is not finite, or ``a`` or ``b`` is not positive.
    """

    a: float
    b: float
    d: float

    def __post_init__(self) -> None:
        for name in ("a", "b", "d"):
            object.__setattr__(self, name, check_real(getattr(self, name), name))
        for name in ("a", "b"):
            if getattr(self, name) <= 0:
                raise ValueError(
                    f"{name}={getattr(self, name)!r} mm must be > 0 (a triangle side length)"
                )

    @classmethod
    def paper_fit(cls) -> TriceptGeometry:
        """The dimensions most consistent with everything Table 1 of the paper prints.

        The paper prints no dimensions. Fitting the derived Eqs. (10)–(12) (Eq. (8) model) to
        Table 1's leg-length extremes over the box θ, ψ ∈ ±0.5027 rad, c ∈ [426, 634] mm has
        several solutions (chapter 2, :func:`tricept_nb.paper.reconstruction.fit_geometry`). This
        one, a near-point moving platform, is the only family that also reproduces the
        printed means (562.34 mm), medians and variances (2686.8 mm², printed "2.6868") of
        the legs along the reconstructed trajectory: a = 0.4057, b = 345.3793, d = 0.2669 mm,
        extremes within 0.022 mm. A moving platform 0.4 mm wide is no machine: it is what the
        authors' numbers imply.
        """
        return cls(a=0.4057, b=345.3793, d=0.2669)

    @classmethod
    def extremes_fit(cls) -> TriceptGeometry:
        """The best fit to Table 1's four leg-length extremes alone (within 0.0009 mm).

        a = 32.9338, b = 486.4123, d = −35.1339 mm: it matches the extremes as closely as
        their rounding allows (the model makes both minima equal; the table's differ by
        0.0018 mm) but misses the printed mean leg length by 4.6 mm, and a singularity
        (a c + b d = 0 at c = 518.9 mm for a level platform) crosses its workspace. A second
        solution, a = 84.6701, b = 644.1018, d = −81.679, fits as well and fails the same way.
        """
        return cls(a=32.9338, b=486.4123, d=-35.1339)

    @classmethod
    def machine_size(cls) -> TriceptGeometry:
        """A Tricept with a machine-size moving platform, for comparison.

        Circumradii 150 mm (moving) and 300 mm (base), so ``a = 150√3``, ``b = 300√3`` mm,
        and no offset (``d = 0``). These round numbers are this companion's assumption, in
        a platform/base proportion of 1/2; no drawing of a specific machine was available to
        this companion, so they stand for "a platform of machine size", not for a product.
        Over the paper's workspace its legs span 383–748 mm (Eq. (8) model).
        """
        return cls(a=150.0 * math.sqrt(3.0), b=300.0 * math.sqrt(3.0), d=0.0)

    @classmethod
    def preset(cls, name: str) -> TriceptGeometry:
        """A preset by name: one of :data:`PRESETS`."""
        if not isinstance(name, str) or name not in PRESETS:
            raise ValueError(f"unknown geometry preset {name!r}: name={name!r} must be one of {sorted(PRESETS)}")
        return getattr(cls, name)()

    @property
    def moving_radius(self) -> float:
        """Circumradius of the moving triangle, ``a/√3`` [mm]."""
        return self.a / math.sqrt(3.0)

    @property
    def base_radius(self) -> float:
        """Circumradius of the base triangle, ``b/√3`` [mm]."""
        return self.b / math.sqrt(3.0)

    def platform_points(self) -> np.ndarray:
        """Spherical joints A_i in the moving frame {P}, without the offset: shape (3, 3).

        Row ``i`` is ``a_i`` of Eq. (8): ``(a/√3, 0, 0)``, ``(-a/(2√3), a/2, 0)``,
        ``(-a/(2√3), -a/2, 0)``.
        """
        return _triangle(self.a)

    def base_points(self) -> np.ndarray:
        """Universal joints B_i in the base frame {O}: shape (3, 3), rows of Eq. (9)."""
        return _triangle(self.b)


def _triangle(side: float) -> np.ndarray:
    s3 = math.sqrt(3.0)
    return np.array(
        [
            [side / s3, 0.0, 0.0],
            [-side / (2 * s3), side / 2, 0.0],
            [-side / (2 * s3), -side / 2, 0.0],
        ]
    )


def check_geometry(value, name: str = "geometry"):
    """``value`` if it is a :class:`~tricept_nb.TriceptGeometry`; a preset name gets a hint."""
    if isinstance(value, TriceptGeometry):
        return value
    hint = (f"; for a preset use TriceptGeometry.preset({value!r})" if isinstance(value, str) else "")
    raise ParameterTypeError(f"{name}={value!r} must be a TriceptGeometry, not {type(value).__name__}{hint}")


def check_preset(value, name: str = "geometry_preset") -> TriceptGeometry:
    """The preset geometry named ``value`` (one of :data:`PRESETS`), or a ``ValueError``
    naming the parameter and the presets."""
    return TriceptGeometry.preset(check_choice(value, name, PRESETS))
