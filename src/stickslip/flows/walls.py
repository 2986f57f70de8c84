"""The four wall conditions a flow is solved with, as slip velocities in SI units.

* ``no_slip``: the grains at the wall move with it.
* ``coulomb``: the wall holds while abs(tau_w/sigma_w) < mu_w, and slides at
  tau_w = mu_w sigma_w otherwise, at whatever speed the flow leaves it.
* ``wall_law``: the simulated law of the run (:class:`stickslip.analysis.wall_law.law.WallLaw`),
  rescaled to the wall's friction mu_w by the exact scaling (:meth:`WallLaw.at`):
  V = V'(T') sqrt(<P> d/m) with T' = tau_w/(mu_w sigma_w), <P> = sigma_w A.
* ``navier``: Navier slip V = lambda gamma_dot_w, gamma_dot_w the bulk's
  shear rate at the wall. Under the bulk's mu(I) this is, in the law's units,
  V' = k (T' - mu_s/mu_w)/(mu_2/mu_w - T'), a yield at mu_s/mu_w: the Navier
  reading of the law with its yield fixed at mu_s/mu (``navier-fixed-yield``,
  the constant ``slip_length_fixed_yield``), not the free-yield fit. Its slip
  length, lambda = d k/(I_0 sqrt(pi d^2/(6 A))) from the run's mu
  (:mod:`stickslip.flows.materials`), is one length for every wall friction
  mu_w, as a solver imposing a slip length has it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .materials import Grains, Rheology, checked_positive

if TYPE_CHECKING:
    from ..analysis.wall_law.law import WallLaw

__all__ = ["CONDITIONS", "Walls"]

#: The wall conditions, with what each says.
CONDITIONS = {
    "no_slip": "no slip: the grains at the wall move with it",
    "coulomb": "Coulomb: the wall holds while abs(tau_w/sigma_w) < mu_w, else it slides at tau_w = mu_w sigma_w",
    "wall_law": "the simulated wall law V'(T') of the run, at the wall's mu_w by the exact mu tau scaling",
    "navier": "Navier slip V = lambda gamma_dot, lambda = d k/(I_0 sqrt(pi d^2/(6 A))) with k of the law's "
    "fixed-yield Navier fit (T'_Y = mu_s/mu) at the run's mu, the same lambda for every mu_w",
}


class Walls:
    """The walls of a flow: one friction coefficient, the run's wall law at it, and the Navier slip length.

    Parameters
    ----------
    law : stickslip.analysis.wall_law.law.WallLaw
        The run's wall law (its mu and tau known, as :meth:`WallLaw.from_file` gives them).
    grains : Grains
    rheology : Rheology
    friction : float, optional
        The walls' friction coefficient mu_w, > 0 (default: the law's mu).

    Raises
    ------
    ValueError
        ``wall_friction`` not a finite number > 0, or a law without a
        positive fixed-yield Navier constant ``slip_length_fixed_yield`` (the
        Navier condition needs it).
    """

    def __init__(self, law: WallLaw, grains: Grains, rheology: Rheology, friction: float | None = None):
        #: The walls' friction coefficient mu_w.
        self.friction: float = law.mu if friction is None else checked_positive("wall_friction", friction)
        #: The run's wall law at mu_w (:meth:`WallLaw.at`).
        self.law: WallLaw = law.at(mu=self.friction)
        self.grains, self.rheology = grains, rheology
        k = _constant(law, "slip_length_fixed_yield")
        if not (math.isfinite(k) and k > 0):
            raise ValueError(
                f"the wall law of curve {law.curve!r} has no positive fixed-yield Navier constant "
                f"slip_length_fixed_yield (k = {k!r}): the Navier condition needs it"
            )
        #: The Navier constant k of the law's fixed-yield fit at its simulated mu, dimensionless: the
        #: Navier slip of :attr:`slip_length` reads V' = k (T' - mu_s/mu_w)/(mu_2/mu_w - T') at every mu_w.
        self.navier_constant = float(k)
        #: The slip length lambda a Navier condition imposes, m, one for every mu_w.
        self.slip_length = grains.navier_slip_length(k, rheology.I_0)
        #: The free-yield (primary) fit's k at the simulated mu, and the slip length it would give, m (NaN: none).
        self.free_yield_constant = _constant(law, "slip_length")
        self.free_yield_slip_length = (
            grains.navier_slip_length(self.free_yield_constant, rheology.I_0)
            if math.isfinite(self.free_yield_constant)
            else math.nan
        )

    def rescaled_force(self, stress_ratio: ArrayLike) -> np.ndarray:
        """T' = tau_w/(mu_w sigma_w) at wall stress ratios abs(tau_w/sigma_w)."""
        return np.asarray(stress_ratio, dtype=float) / self.friction

    def slides(self, stress_ratio: float) -> bool:
        """Whether a Coulomb wall slides at this stress ratio (abs(tau_w/sigma_w) >= mu_w)."""
        return bool(stress_ratio >= self.friction)

    def law_holds(self, stress_ratio: float) -> bool:
        """Whether the wall law has a steady slip at this stress ratio (T' below its Coulomb limit)."""
        return bool(self.rescaled_force(stress_ratio) < self.law.T_max)

    def law_slip(self, stress_ratio: ArrayLike, normal_stress: ArrayLike) -> np.ndarray:
        """The wall law's slip velocity (m/s) at stress ratios below its Coulomb limit and normal stress sigma_w (Pa)."""
        V = np.asarray(self.law.slip_velocity(self.rescaled_force(stress_ratio)))
        return V * self.grains.velocity_unit(normal_stress)

    def navier_slip(self, shear_rate: ArrayLike) -> np.ndarray:
        """The Navier slip velocity lambda gamma_dot_w, m/s, at wall shear rates gamma_dot_w (1/s)."""
        return self.slip_length * np.asarray(shear_rate, dtype=float)


def _constant(law: WallLaw, name: str) -> float:
    """A fitted constant of the law at its own mu (NaN when it has none)."""
    return float(law.constants.get(name, {}).get("estimate", math.nan))
