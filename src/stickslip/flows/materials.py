"""The grains and the bulk rheology of a flow: what turns the wall law's reduced units into SI.

Two inertial numbers meet here. The bulk's mu(I) (Jop, Forterre & Pouliquen
2006) is written with the pressure-based I = gamma_dot d / sqrt(sigma/rho_s),
sigma the normal stress and rho_s the grains' density; its I_0 = 0.279 for
glass beads is in that convention. The paper writes I = gamma_dot
sqrt(m d/P) with P a normal *force*. With the force on one wall particle
<P> = sigma A (A the wall area per contact, d^2 by default) and
m = rho_s pi d^3/6, the two differ by a constant:

    I_paper = I sqrt(pi d^2/(6 A))          (:attr:`Grains.paper_inertial_factor`)

so the paper's Navier reading V' = k (T' - mu_s/mu)/(mu_2/mu - T') is a
Navier slip V = lambda gamma_dot with

    lambda/d = k / (I_0 sqrt(pi d^2/(6 A)))  (:meth:`Grains.navier_slip_length`),

k the fitted constant (the paper's "lambda/d"). Both formulas, mu(I) and its
constants are those of :mod:`stickslip.model.laws` (``mu_of_I``,
``slip_length_over_d``, ``JOP_*``), and a run's values are its ``fit.mu_s``,
``fit.mu_2``, ``fit.I0``: the bulk of the flows is the mu(I) the Navier
reading of the fits assumes (:meth:`Rheology.of_fit`). The solid fraction phi
enters the weight only (the bulk density phi rho_s of the gravity-driven
flows), not I.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..model import laws
from ..model.laws import JOP_I0, JOP_MU_2, JOP_MU_S

__all__ = ["Grains", "Rheology", "checked_positive"]


def checked_positive(name: str, value: object) -> float:
    """``value`` as a float, or ValueError naming ``name`` for what is not a finite number > 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} = {value!r}: must be a number")
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value!r}: must be finite and > 0")
    return value


@dataclass(frozen=True)
class Grains:
    """The grains of a flow, in SI units.

    Parameters
    ----------
    diameter : float
        Grain diameter d, m.
    density : float
        Density of the grains' material rho_s, kg/m^3.
    solid_fraction : float
        Solid fraction phi in (0, 1]: the bulk density is phi rho_s.
    gravity : float
        Acceleration of gravity g, m/s^2.
    contact_area : float or None
        Wall area per wall particle A, m^2: the mean normal force on one is
        <P> = sigma_n A. None: d^2.

    Raises
    ------
    ValueError
        Naming the parameter: not a finite number > 0, or phi > 1.
    """

    diameter: float = 1e-3
    density: float = 2500.0
    solid_fraction: float = 0.6
    gravity: float = 9.81
    contact_area: float | None = None

    def __post_init__(self):
        for name in ("diameter", "density", "solid_fraction", "gravity"):
            object.__setattr__(self, name, checked_positive(name, getattr(self, name)))
        if self.solid_fraction > 1:
            raise ValueError(f"solid_fraction = {self.solid_fraction!r}: must be at most 1")
        area = self.diameter**2 if self.contact_area is None else checked_positive("contact_area", self.contact_area)
        object.__setattr__(self, "contact_area", area)

    @property
    def mass(self) -> float:
        """Mass of one grain m = rho_s pi d^3/6, kg."""
        return self.density * math.pi * self.diameter**3 / 6

    @property
    def bulk_density(self) -> float:
        """The bulk density phi rho_s, kg/m^3: the weight per volume of the bulk is this times g."""
        return self.solid_fraction * self.density

    def _area(self) -> float:
        # contact_area, resolved by __post_init__ (never None after it): typed for the type checker.
        return self.diameter**2 if self.contact_area is None else self.contact_area

    @property
    def paper_inertial_factor(self) -> float:
        """sqrt(pi d^2/(6 A)): the paper's force-based I over the pressure-based I of mu(I)."""
        return laws.paper_inertial_factor(self._area() / self.diameter**2)

    def velocity_unit(self, normal_stress: ArrayLike) -> np.ndarray:
        """sqrt(<P> d/m), m/s: V = V' times this at the wall of normal stress sigma_n (Pa)."""
        return np.sqrt(np.asarray(normal_stress, dtype=float) * self._area() * self.diameter / self.mass)

    def navier_slip_length(self, k: float, I_0: float) -> float:
        """The slip length lambda (m) of the paper's Navier constant k under a mu(I) of constant I_0.

        lambda = d k/(I_0 sqrt(pi d^2/(6 A))) (module docstring;
        :func:`stickslip.model.laws.slip_length_over_d` at A/d^2 of these grains).
        """
        return self.diameter * laws.slip_length_over_d(k, I_0, self._area() / self.diameter**2)

    def as_dict(self) -> dict[str, float]:
        """The grains' values, contact area resolved, for a product's attributes."""
        return {
            "diameter": self.diameter,
            "density": self.density,
            "solid_fraction": self.solid_fraction,
            "gravity": self.gravity,
            "contact_area": self._area(),
        }


@dataclass(frozen=True)
class Rheology:
    """mu(I) = mu_s + (mu_2 - mu_s)/(I_0/I + 1) (Jop, Forterre & Pouliquen 2006), pressure-based I.

    Parameters
    ----------
    mu_s, mu_2 : float
        The static and the limiting friction, 0 < mu_s < mu_2 (glass beads:
        tan 20.9 deg, tan 32.76 deg).
    I_0 : float
        The inertial number's constant, > 0 (glass beads 0.279).

    A run's rheology is its ``fit.mu_s``, ``fit.mu_2``, ``fit.I0`` (:meth:`of_fit`),
    the mu(I) of the fits' Navier reading; the defaults are Jop et al.'s
    (:data:`stickslip.model.laws.JOP_MU_S`, ``JOP_MU_2``, ``JOP_I0``).

    Raises
    ------
    ValueError
        Naming the parameter: not a finite number > 0, or mu_2 <= mu_s.
    """

    mu_s: float = JOP_MU_S
    mu_2: float = JOP_MU_2
    I_0: float = JOP_I0

    @classmethod
    def of_fit(cls, fit: dict | None) -> Rheology:
        """The rheology of a run's ``fit`` settings (``mu_s``, ``mu_2``, ``I0``; None or absent: Jop et al.'s).

        Raises
        ------
        ValueError
            Naming the key (``fit.mu_s``, ``fit.mu_2``, ``fit.I0``): not a number > 0, or mu_2 <= mu_s.
        """
        fit = fit or {}
        values = {}
        for field, key, default in (("mu_s", "mu_s", JOP_MU_S), ("mu_2", "mu_2", JOP_MU_2), ("I_0", "I0", JOP_I0)):
            value = fit.get(key)
            try:
                values[field] = default if value is None else checked_positive(key, value)
            except ValueError as error:
                raise ValueError(f"fit.{error}") from None
        if values["mu_2"] <= values["mu_s"]:
            raise ValueError(
                f"fit.mu_2 = {values['mu_2']!r} must be above fit.mu_s = {values['mu_s']!r}: "
                "mu(I) rises from mu_s to mu_2"
            )
        return cls(**values)

    def __post_init__(self):
        for name in ("mu_s", "mu_2", "I_0"):
            object.__setattr__(self, name, checked_positive(name, getattr(self, name)))
        if self.mu_2 <= self.mu_s:
            raise ValueError(f"mu_2 = {self.mu_2!r} must be above mu_s = {self.mu_s!r}: mu(I) rises from mu_s to mu_2")

    def friction(self, inertia: ArrayLike) -> np.ndarray:
        """mu(I) at inertial numbers I >= 0."""
        return laws.mu_of_I(inertia, self.mu_s, self.mu_2, self.I_0)

    def inertial_number(self, mu: ArrayLike) -> np.ndarray:
        """The inverse, I(mu) = I_0 (mu - mu_s)/(mu_2 - mu): 0 at and below mu_s (static), inf from mu_2 on."""
        mu = np.asarray(mu, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            inertia = self.I_0 * (mu - self.mu_s) / (self.mu_2 - mu)
        return np.where(mu <= self.mu_s, 0.0, np.where(mu >= self.mu_2, np.inf, inertia))

    def shear_rate(self, mu: ArrayLike, normal_stress: ArrayLike, grains: Grains) -> np.ndarray:
        """gamma_dot = I(mu) sqrt(sigma/rho_s)/d, 1/s, at stress ratio mu and normal stress sigma (Pa)."""
        return (
            self.inertial_number(mu)
            * np.sqrt(np.asarray(normal_stress, dtype=float) / grains.density)
            / grains.diameter
        )

    def as_dict(self) -> dict[str, float]:
        """The constants, for a product's attributes."""
        return {"mu_s": self.mu_s, "mu_2": self.mu_2, "I_0": self.I_0}
