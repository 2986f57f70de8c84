"""The fitted constants: one record each, every fact about a constant written once.

Each constant of the wall laws (:mod:`stickslip.model.laws`) is a :class:`Constant`
in :data:`CONSTANTS`: its name in the fits, its symbols (unicode for tables,
mathtext for figures), long name and units, the law and the convention that
give its primary estimate, the paper's value and rounding, and how it scales
with the friction coefficient mu. The tables of the other modules
(``analysis.SYMBOLS``, ``fitting.PRIMARY_CONVENTION``, ``laws.PAPER_CONSTANTS``
...) are derived from these records; to change a symbol, change it here.

Everything is in the paper's reduced units (dimensionless, units "1").

Explained in docs/guide/model.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: mu^(2 - beta): the power of mu of c2, with the curve's own beta.
TWO_MINUS_BETA = "2-beta"


@dataclass(frozen=True)
class Constant:
    r"""One fitted constant of a wall law.

    Attributes
    ----------
    name : str
        Key in the fits (``fits.nc`` coordinate ``constant``, JSON keys).
    symbol : str
        Unicode symbol for tables and text (``"α"``).
    latex : str
        Matplotlib mathtext symbol for figure labels (``r"$\\alpha$"``).
    long_name : str
        Description for datasets and reports.
    law : str
        Key of :data:`stickslip.model.laws.LAWS` of the law it belongs to.
    primary_convention : str
        The fit convention whose estimate is "the" estimate of the constant.
    units : str
        CF units ("1": dimensionless).
    paper : float or None
        The paper's value as printed (None: the paper gives none).
    paper_rounding : float or None
        Half a unit of the last digit the paper prints.
    mu_power : int, str or None
        Power of mu tau by which the constant scales at fixed forces
        (V'/(mu tau) does not depend on mu or tau): 0 (does not move), 1,
        :data:`TWO_MINUS_BETA`, or None (no scaling law).
    """

    name: str
    symbol: str
    latex: str
    long_name: str
    law: str
    primary_convention: str
    units: str = "1"
    paper: float | None = None
    paper_rounding: float | None = None
    mu_power: int | str | None = None

    @property
    def scaled_symbol(self) -> str:
        """The symbol divided by its power of mu (``"c1/μ"``, ``"c2/μ^(2−β)"``; the symbol itself for power 0)."""
        if self.mu_power in (None, 0):
            return self.symbol
        base = f"({self.symbol})" if "/" in self.symbol else self.symbol
        if self.mu_power == TWO_MINUS_BETA:
            return f"{base}/μ^(2−{CONSTANTS['beta'].symbol})"
        return f"{base}/μ" if self.mu_power == 1 else f"{base}/μ^{self.mu_power}"

    @property
    def mu_scaling(self) -> str:
        """The scaling power as text (``"mu^1"``, ``"mu^(2-beta)"``)."""
        return f"mu^({TWO_MINUS_BETA})" if self.mu_power == TWO_MINUS_BETA else f"mu^{self.mu_power}"


def _records(*constants: Constant) -> dict[str, Constant]:
    return {c.name: c for c in constants}


#: Every fitted constant, in the order of the laws' parameters (eq1, eq2, Navier,
#: then the law exact at both limits). This order is the ``constant``
#: coordinate of ``fits.nc``.
# One record per constant, its symbols on one line: the place to edit them.
# fmt: off
CONSTANTS: dict[str, Constant] = _records(
    Constant("alpha", "α", r"$\alpha$", "eq1 exponent alpha", "eq1", "velocity-weighted",
             paper=0.28, paper_rounding=0.005, mu_power=0),
    Constant("c1", "c1", r"$c_1$", "eq1 velocity scale c1", "eq1", "velocity-weighted",
             paper=0.51, paper_rounding=0.005, mu_power=1),
    Constant("c2", "c2", r"$c_2$", "eq2 prefactor c2", "eq2", "temperature-weighted",
             paper=1.8, paper_rounding=0.05, mu_power=TWO_MINUS_BETA),
    Constant("beta", "β", r"$\beta$", "eq2 exponent beta", "eq2", "temperature-weighted",
             paper=1.5, paper_rounding=0.05, mu_power=0),
    # The paper's lambda/d, written without I0: k = lambda I0 sqrt(pi d^2/(6 A))/d (laws.slip_length_over_d).
    Constant("slip_length", "k", r"$k$", "the paper's Navier constant k = lambda I0 sqrt(pi/6)/d at A = d^2 (what it calls lambda/d)",
             "navier", "navier-free-yield", paper=0.2, paper_rounding=0.05, mu_power=1),
    # V' -> mu tau V' (and its SE with it) leaves the free-yield fit's residuals as
    # they were with k -> mu tau k: its T'_Y does not move.
    Constant("T_yield", "T'_Y", r"$T'_Y$", "Navier rescaled yield stress T'_Y", "navier", "navier-free-yield",
             mu_power=0),
    Constant("K0", "K0", r"$K_0$", "limits-law small-T' prefactor K0", "limits_law",
             "limits-law-linear-velocity-weighted"),
    Constant("gamma", "γ", r"$\gamma$", "limits-law crossover exponent gamma", "limits_law",
             "limits-law-linear-velocity-weighted"),
)
# fmt: on

#: The constants of the wall laws eq1, eq2 and Navier, in the order of the
#: paper's text: the order of every report.
REPORTED: tuple[str, ...] = ("alpha", "beta", "c1", "c2", "slip_length", "T_yield")

#: The reported constants the paper gives a value for, in its text's order.
COMPARED: tuple[str, ...] = tuple(n for n in REPORTED if CONSTANTS[n].paper is not None)

#: Unicode symbol of each reported constant.
SYMBOLS: dict[str, str] = {n: CONSTANTS[n].symbol for n in REPORTED}


def mu_factor(power, ratio, beta):
    """The factor (mu/mu0)^power by which a constant moves from mu0 to mu (:attr:`Constant.mu_power`).

    Parameters
    ----------
    power : int or str
        The constant's ``mu_power``: 0, 1 or :data:`TWO_MINUS_BETA`.
    ratio : float or numpy.ndarray
        mu/mu0 (dimensionless).
    beta : float
        The curve's beta, for mu^(2 - beta).

    Returns
    -------
    float or numpy.ndarray
        The factor, of the shape of ``ratio``.
    """
    if power == 0:
        return np.ones_like(ratio)
    if power == 1:
        return ratio
    if power == TWO_MINUS_BETA:
        return ratio ** (2.0 - beta)
    raise ValueError(f"no scaling with mu for power {power!r}")


def paper_at_mu(mu: float, paper_mu: float) -> dict[str, float]:
    """The paper's constants moved from the mu its simulation used to another mu.

    The paper does not state its mu; a reconciliation finds the mu at which
    our constants round to the paper's. Read at that ``paper_mu``, the
    paper's laws become, at this run's ``mu``, its constants times
    (mu/paper_mu) to each constant's power (c2 with the paper's own beta).

    Parameters
    ----------
    mu : float
        The friction coefficient to draw the paper's laws at (a run's mu).
    paper_mu : float
        The friction coefficient taken for the paper's simulation.

    Returns
    -------
    dict of str to float
        Every constant the paper gives a value for (alpha, c1, c2, beta,
        slip_length), dimensionless.
    """
    beta = CONSTANTS["beta"].paper
    return {
        name: float(CONSTANTS[name].paper * mu_factor(CONSTANTS[name].mu_power, mu / paper_mu, beta))
        for name in COMPARED
    }
