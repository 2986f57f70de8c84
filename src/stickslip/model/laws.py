"""Wall laws of the paper, in its reduced units.

Every function here is a closed-form boundary condition or constitutive law
that the paper writes down; the fits (:mod:`stickslip.analysis.fitting`) and the
figures (:mod:`stickslip.figures`) import them from here so that each
formula exists once.

All arguments and results are dimensionless: ``T`` is T' = T/(mu <P>),
``V`` is V' = V sqrt(m/(<P> d)), ``theta`` is theta' = theta m/(<P> d).
Array arguments broadcast with numpy rules.

Each law is also a :class:`Law` record in :data:`LAWS`: its parameters (the
:mod:`stickslip.model.constants` it fits), its formula as text, the conventions it
can be fitted under and its limits. The fits, the reports and the figures
read those records; the paper's constants come from
:data:`stickslip.model.constants.CONSTANTS`.

Explained in docs/guide/model.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .constants import COMPARED, CONSTANTS

#: mu(I) of glass beads, Jop, Forterre & Pouliquen (2006): mu_s = tan 20.9 deg,
#: mu_2 = tan 32.76 deg, I0 = 0.279. The one place of these constants: the
#: fits, the figures and the slip length read them from here (a config's
#: ``fit.mu_s``, ``fit.mu_2``, ``fit.I0`` override them).
JOP_MU_S = math.tan(math.radians(20.9))
JOP_MU_2 = math.tan(math.radians(32.76))
JOP_I0 = 0.279

#: Constants of the paper, as printed (eq1, eq2 and the Navier slip length),
#: from :data:`stickslip.model.constants.CONSTANTS`.
PAPER_CONSTANTS = {name: CONSTANTS[name].paper for name in COMPARED}
#: Half a unit of the last digit the paper prints for each constant: alpha and
#: c1 are given to two decimals, beta, c2 and lambda/d to one.
PAPER_ROUNDING = {name: CONSTANTS[name].paper_rounding for name in COMPARED}


def tangential_force_law(V, alpha, c1):
    """The paper's eq1 (its wall friction law), ``T' = (V'/(V' + c1))**alpha``.

    Parameters
    ----------
    V : array_like
        Mean slip velocity V' >= 0.
    alpha, c1 : float
        Exponent (dimensionless) and velocity scale (same units as V').

    Returns
    -------
    ndarray
        T', in [0, 1).
    """
    V = np.asarray(V, dtype=float)
    return (V / (V + c1)) ** alpha


def velocity_force_law(T, alpha, c1):
    """The paper's eq1 solved for the slip velocity: ``V' = c1 x/(1 - x)``, ``x = T'**(1/alpha)``.

    Parameters
    ----------
    T : array_like
        Rescaled tangential force T' in [0, 1).
    alpha, c1 : float
        As in :func:`tangential_force_law`.

    Returns
    -------
    ndarray
        V' >= 0; +inf at T' = 1.
    """
    x = np.asarray(T, dtype=float) ** (1.0 / alpha)
    with np.errstate(divide="ignore"):
        return c1 * x / (1.0 - x)


def temperature_law(V, c2, beta):
    """The paper's eq2 (its wall temperature law), ``theta' = c2 V'**beta``.

    Parameters
    ----------
    V : array_like
        Mean slip velocity V' >= 0.
    c2, beta : float
        Prefactor and exponent.

    Returns
    -------
    ndarray
        Granular temperature at the wall theta' (variance of V' in time).
    """
    return c2 * np.asarray(V, dtype=float) ** beta


def velocity_navier_newtonian(T, slope):
    """Navier slip for a Newtonian fluid: V' = slope * T'.

    ``slope`` is lambda (mu/eta) sqrt(m <P>/d), the parameter the paper leaves free.
    """
    return slope * np.asarray(T, dtype=float)


def velocity_navier_bingham(T, slope, T_yield):
    """Navier slip for a Bingham fluid: V' = slope (T' - T'_Y) above T'_Y, else 0."""
    T = np.asarray(T, dtype=float)
    return np.where(T > T_yield, slope * (T - T_yield), 0.0)


def mu_of_I(inertial, mu_s=JOP_MU_S, mu_2=JOP_MU_2, I0=JOP_I0):
    """The bulk friction law of Pouliquen and coworkers, mu(I) = mu_s + (mu_2 - mu_s)/(I_0/I + 1).

    Parameters
    ----------
    inertial : array_like
        Inertial number I (dimensionless), >= 0.
    mu_s, mu_2, I0 : float
        Its constants (by default Jop et al.'s glass beads).

    Returns
    -------
    numpy.ndarray
        mu(I), of the shape of ``inertial``: mu_s at I = 0, tending to mu_2 as I grows.
    """
    inertial = np.asarray(inertial, dtype=float)
    return mu_s + (mu_2 - mu_s) * inertial / (I0 + inertial)


def velocity_navier_mu_of_I(T, slip_length, mu_s_ratio, mu_2_ratio):
    """The paper's Navier slip under mu(I) = mu_s + (mu_2 - mu_s)/(I_0/I + 1).

    V' = (lambda/d) (T' - mu_s/mu)/(mu_2/mu - T') for mu_s/mu < T' < mu_2/mu,
    0 below mu_s/mu and +inf from mu_2/mu on (the asymptote).

    Parameters
    ----------
    T : array_like
        Rescaled tangential force T'.
    slip_length : float
        lambda/d, slip length in particle diameters.
    mu_s_ratio, mu_2_ratio : float
        mu_s/mu and mu_2/mu, the bounds of mu(I) over the wall friction coefficient.
    """
    T = np.asarray(T, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        V = slip_length * (T - mu_s_ratio) / (mu_2_ratio - T)
    return np.where(T <= mu_s_ratio, 0.0, np.where(T >= mu_2_ratio, np.inf, V))


def paper_inertial_factor(contact_area_over_d2=1.0) -> float:
    """sqrt(pi d^2/(6 A)): the paper's force-based I over the pressure-based I of mu(I).

    The paper writes I = gamma_dot sqrt(m d/P) with P a normal force; Jop et
    al.'s mu(I), and its I0 = 0.279, use I = gamma_dot d/sqrt(sigma/rho_s).
    With the mean force on one wall particle <P> = sigma A and m = rho_s pi d^3/6,
    I_paper = I sqrt(pi d^2/(6 A)).

    Parameters
    ----------
    contact_area_over_d2 : float
        A/d^2, the wall area per wall particle in squared diameters (> 0);
        1 is the project's convention <P> = sigma_n d^2.

    Returns
    -------
    float
        The factor, dimensionless (0.7236 for A = d^2).
    """
    if not contact_area_over_d2 > 0:
        raise ValueError(f"contact_area_over_d2 = {contact_area_over_d2!r}: the wall area per particle must be > 0")
    return math.sqrt(math.pi / (6.0 * contact_area_over_d2))


def slip_length_over_d(k, I0=JOP_I0, contact_area_over_d2=1.0):
    """The slip length lambda/d a solver imposes, from the paper's Navier constant k: k/(I0 sqrt(pi d^2/(6 A))).

    A Navier slip V = lambda gamma_dot, with gamma_dot the bulk's under
    Jop et al.'s mu(I) = mu_s + (mu_2 - mu_s)/(I0/I + 1) and its pressure-based
    I = gamma_dot d/sqrt(sigma/rho_s), reads in the paper's units
    (V' = V sqrt(m/(<P> d)), T' = T/(mu <P>), <P> = sigma A, m = rho_s pi d^3/6)
    V' = (lambda/d) I_paper = (lambda/d) I0 f (T' - mu_s/mu)/(mu_2/mu - T'),
    f = sqrt(pi d^2/(6 A)) (:func:`paper_inertial_factor`). The paper's eq.
    for it has no I0, so the constant it fits and calls lambda/d (``k`` of
    :func:`velocity_navier_mu_of_I`) is lambda I0 f/d. For A = d^2,
    lambda/d = k/(0.279 x 0.7236) = 4.95 k with glass beads.

    Parameters
    ----------
    k : float or array_like
        The paper's Navier constant (dimensionless).
    I0 : float
        I0 of mu(I), in the pressure-based I (dimensionless, > 0).
    contact_area_over_d2 : float
        A/d^2, the wall area per wall particle in squared diameters (> 0; 1: <P> = sigma_n d^2).

    Returns
    -------
    float or ndarray
        lambda/d, the slip length in particle diameters.
    """
    if not I0 > 0:
        raise ValueError(f"I0 = {I0!r}: the mu(I) constant I0 must be > 0")
    scale = I0 * paper_inertial_factor(contact_area_over_d2)
    return np.asarray(k, dtype=float) / scale if np.ndim(k) else float(k) / scale


def velocity_navier_modified(T, k, T_yield):
    """Modified Navier slip, lambda = k d zeta(T'), zeta = (mu_2/mu - T')/(1 - T').

    :func:`velocity_navier_mu_of_I` with mu_2 = mu.

    V' = k (T' - T'_Y)/(1 - T') for T'_Y < T' < 1, 0 below T'_Y. This is the
    law whose constant ``k`` the paper calls lambda/d ~ 0.2.

    Parameters
    ----------
    T : array_like
        Rescaled tangential force T' < 1.
    k : float
        Slip length in particle diameters, lambda/d.
    T_yield : float
        Rescaled yield stress T'_Y (mu_s/mu under mu(I)).
    """
    return velocity_navier_mu_of_I(T, k, T_yield, 1.0)


def coulomb_limit(mu: float, variance: float, tau: float = 1.0) -> float:
    """Exact T' -> 1 limit of <V'>(1 - T'), mu tau sigma^2 / 2.

    Near T' = 1 the particle hardly sticks and V' is a random walk with
    drift -mu (1 - T') per unit time, reflected at 0. Its increments are
    mu times integrals of the piecewise-linear force, whose variance per
    unit time is tau sigma^2 for nodes of variance sigma^2 every tau (the
    same whichever force fluctuates, up to a factor T'^2 -> 1). A reflected
    Brownian motion with drift -m and diffusion D has mean D/(2m).

    Parameters
    ----------
    mu : float
        Friction coefficient.
    variance : float
        Variance sigma^2 of the unit-mean node force.
    tau : float
        Rearrangement time between nodes, t'.

    Returns
    -------
    float
        The limit, dimensionless (0.3194 mu for the default distribution).
    """
    return 0.5 * mu * tau * variance


def velocity_limits_law(T, mu, K0, K1, gamma, n, form="linear"):
    """A wall law exact at T' -> 1 with the small-force power at T' -> 0.

    ``V'/mu = K(T') T'**n / (1 - T')``, with either

    - ``K(T') = K1 + (K0 - K1) (1 - T')**gamma`` (``form="linear"``),
    - ``K(T') = K1 (K0/K1)**((1 - T')**gamma)`` (``form="geometric"``:
      ln K interpolated linearly in ``(1 - T')**gamma``), or
    - ``K(T') = K1 + (K0 - K1) (1 - T'**(1/2))**gamma`` (``form="sqrt"``: the
      relative O(T'^(1/2)) correction of the small-force events built in).

    With K1 = tau sigma^2/2 (:func:`coulomb_limit` over mu), V'(1 - T') -> mu K1
    as T' -> 1, the exact Coulomb limit; as T' -> 0, ``V' -> mu K0 T'**n``, the
    power n of the small-force events (n = 3 when the force density is
    finite and non-zero at 0; :mod:`stickslip.analysis.checks.limits`). Only K0 and gamma are
    free, as many parameters as eq1.

    Parameters
    ----------
    T : array_like
        Rescaled tangential force T' in [0, 1).
    mu : float
        Friction coefficient (V' is proportional to mu at fixed T').
    K0 : float
        Prefactor of the small-T' power law, ``V'/(mu T'**n)`` at T' -> 0 (dimensionless).
    K1 : float
        V'(1 - T')/mu at T' -> 1, tau sigma^2/2 for the exact limit.
    gamma : float
        Exponent (> 0) of the crossover between the two limits.
    n : float
        Small-T' exponent of V'.
    form : {"linear", "geometric", "sqrt"}
        How K goes from K0 at T' = 0 to K1 at T' = 1 (see above).

    Returns
    -------
    ndarray
        V' >= 0 (dimensionless); +inf at T' = 1.
    """
    T = np.asarray(T, dtype=float)
    one_minus = 1.0 - T
    if form == "linear":
        K = K1 + (K0 - K1) * one_minus**gamma
    elif form == "geometric":
        K = K1 * (K0 / K1) ** (one_minus**gamma)
    elif form == "sqrt":
        K = K1 + (K0 - K1) * (1.0 - np.sqrt(T)) ** gamma
    else:
        raise ValueError(f"form = {form!r}: choose 'linear', 'geometric' or 'sqrt'")
    with np.errstate(divide="ignore"):
        return mu * K * T**n / one_minus


def eq1_limit_report(alpha: float, c1: float, *, mu: float, variance: float, tau: float = 1.0) -> dict:
    """How far a fitted eq1 is from the exact T' -> 1 limit.

    Eq1 solved for V' is c1 x/(1 - x), x = T'^(1/alpha); as T' -> 1,
    1 - x ~ (1 - T')/alpha, so V'(1 - T') -> alpha c1, while the dynamics give
    mu tau sigma^2/2.

    Returns
    -------
    dict
        ``alpha_c1`` (eq1's limit), ``exact`` (mu tau sigma^2/2), ``ratio``
        (alpha_c1/exact), ``c1_forced`` (the c1 = mu tau sigma^2/(2 alpha) that
        the limit would force at this alpha), ``c1`` and ``alpha`` as given.
    """
    exact = coulomb_limit(mu, variance, tau)
    return {
        "alpha": float(alpha),
        "c1": float(c1),
        "alpha_c1": float(alpha * c1),
        "exact": float(exact),
        "ratio": float(alpha * c1 / exact),
        "c1_forced": float(exact / alpha),
    }


# --------------------------------------------------------------------------
# the laws as records
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Convention:
    """One way of fitting a law: its residual space and weights.

    Attributes
    ----------
    name : str
        Key in the fits (``fits.nc`` coordinate ``convention``).
    description : str
        Residual space and weights, one line.
    constants : tuple of str
        The constants it fits, in the order of the fit's parameters
        (a subset of its law's parameters).
    words : str
        What it does in plain words, for the reports' sentences.
    """

    name: str
    description: str
    constants: tuple[str, ...]
    words: str = ""


@dataclass(frozen=True)
class Law:
    """A wall law: its parameters, formula, conventions and limits, declared once.

    Attributes
    ----------
    name : str
        Key of the law in the fits and reports ("eq1", "eq2", "navier", "limits_law").
    formula : str
        The law as text (plain, for descriptions).
    parameters : tuple of str
        Its fitted constants (:data:`stickslip.model.constants.CONSTANTS`), in the
        order :attr:`model` takes them.
    conventions : tuple of Convention
        The conventions it can be fitted under.
    limits : dict
        Limit (``"T'->1"``, ...) -> what the law gives there, as text.
    argument : {"T", "V"}
        What the law is a function of: T' (it predicts V') or V' (it predicts theta').
    model : callable
        ``model(x, *parameters, **fixed)``: the law's prediction at ``x``
        (an array of T' or V'); ``fixed`` are the parameters a fit holds
        fixed (the limits laws' ``mu``, ``K1``, ``n``).
    """

    name: str
    formula: str
    parameters: tuple[str, ...]
    conventions: tuple[Convention, ...]
    limits: dict
    argument: str
    model: Callable

    def predict(self, x, values: dict, **fixed):
        """The law at ``x`` with its parameters taken from ``values`` (a fit's dict)."""
        return self.model(x, *(values[p] for p in self.parameters), **fixed)

    @property
    def convention_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.conventions)


def _limits_law(name: str, form: str, K: str) -> Law:
    formula = f"V'/mu = K(T') T'^n/(1-T'), K = {K}, K1 = tau sigma^2/2"

    def model(T, K0, gamma, *, mu, K1, n):
        return velocity_limits_law(T, mu, K0, K1, gamma, n, form)

    return Law(
        name,
        formula,
        ("K0", "gamma"),
        (
            Convention(
                f"limits-law-{form}-velocity-weighted",
                f"{formula}; K0 and gamma fitted in V' space weighted 1/V'_se, K1 and n fixed",
                ("K0", "gamma"),
                "the limits law fitted in V', weighted by its standard errors",
            ),
        ),
        {"T'->1": "V'(1 − T') → μK1 = μτσ²/2 (exact)", "T'->0": "V' → μK0 T'^n"},
        "T",
        model,
    )


def _symbol(name: str) -> str:
    return CONSTANTS[name].symbol


#: Every wall law the fits know, by name. eq1, eq2 and navier are the paper's
#: (:func:`stickslip.analysis.fitting.bootstrap.fit_all`), the limits laws those of
#: :mod:`stickslip.analysis.checks.limits` (:func:`velocity_limits_law`, by interpolation form).
LAWS: dict[str, Law] = {
    law.name: law
    for law in (
        Law(
            "eq1",
            "T' = (V'/(V'+c1))^alpha",
            ("alpha", "c1"),
            (
                Convention(
                    "velocity-weighted",
                    "eq1 in V' space: residuals (V'_model(T') - V')/V'_se, "
                    "V'_model = c1 x/(1-x), x = T'^(1/alpha); weights 1/V'_se",
                    ("alpha", "c1"),
                    "eq. (1) solved for V' and fitted in V', weighted by its standard errors",
                ),
                Convention(
                    "tangential-unweighted",
                    "eq1 as the paper writes it: residuals T'_model(V') - T', "
                    "T'_model = (V'/(V'+c1))^alpha; unweighted",
                    ("alpha", "c1"),
                    "eq. (1) fitted as written, in T', unweighted",
                ),
            ),
            {
                "T'->1": f"V'(1 − T') → {_symbol('alpha')} {_symbol('c1')}",
                "T'->0": f"V' → {_symbol('c1')} T'^(1/{_symbol('alpha')})",
            },
            "T",
            velocity_force_law,
        ),
        Law(
            "eq2",
            "theta' = c2 V'^beta",
            ("c2", "beta"),
            (
                Convention(
                    "temperature-weighted",
                    "eq2 in linear theta' space: residuals (c2 V'^beta - theta')/theta'_se; weights 1/theta'_se",
                    ("c2", "beta"),
                    "eq. (2) fitted in θ', weighted by its standard errors",
                ),
                Convention(
                    "loglog-unweighted",
                    "eq2 as a straight line: unweighted least squares of log theta' on log V'",
                    ("c2", "beta"),
                    "eq. (2) fitted as a straight line of log θ' against log V', unweighted",
                ),
            ),
            {"T'->1": "θ' → ∞ with V'", "T'->0": f"θ' → 0 as V'^{_symbol('beta')}"},
            "V",
            temperature_law,
        ),
        Law(
            "navier",
            "V' = k (T'-T'_Y)/(1-T')",
            ("slip_length", "T_yield"),
            (
                Convention(
                    "navier-free-yield",
                    "modified Navier slip V' = k (T'-T'_Y)/(1-T'), k and T'_Y fitted together; "
                    "residuals in V' space weighted 1/V'_se, all points",
                    ("slip_length", "T_yield"),
                    "the Navier law fitted with its yield T'_Y free",
                ),
                Convention(
                    "navier-fixed-yield",
                    "modified Navier slip with T'_Y fixed (mu_s/mu); k fitted in V' space "
                    "weighted 1/V'_se, points with T' > T'_Y only",
                    ("slip_length",),
                    "the Navier law fitted with its yield fixed to μs/μ",
                ),
            ),
            {
                "T'->1": f"V'(1 − T') → ({_symbol('slip_length')})(1 − {_symbol('T_yield')})",
                "T'->T'_Y": f"V' = 0 below {_symbol('T_yield')}",
            },
            "T",
            velocity_navier_modified,
        ),
        _limits_law("limits_law", "linear", "K1 + (K0-K1)(1-T')^gamma"),
        _limits_law("limits_law_geometric", "geometric", "K1 (K0/K1)^((1-T')^gamma)"),
        _limits_law("limits_law_sqrt", "sqrt", "K1 + (K0-K1)(1-T'^(1/2))^gamma"),
    )
}

#: The paper's laws, fitted by :func:`stickslip.analysis.fitting.bootstrap.fit_all`.
PAPER_LAWS: tuple[str, ...] = ("eq1", "eq2", "navier")

#: Interpolation form of each limits law (:func:`velocity_limits_law`).
LIMITS_LAW_FORMS: dict[str, str] = {
    "limits_law": "linear",
    "limits_law_geometric": "geometric",
    "limits_law_sqrt": "sqrt",
}


#: Every convention's plain words (:attr:`Convention.words`), by name.
CONVENTION_WORDS: dict[str, str] = {c.name: c.words for law in LAWS.values() for c in law.conventions}


def law_of_convention(convention: str) -> Law:
    """The law fitted under a convention."""
    for law in LAWS.values():
        if convention in law.convention_names:
            return law
    raise ValueError(
        f"unknown convention {convention!r}; choose from "
        f"{tuple(c for law in LAWS.values() for c in law.convention_names)}"
    )
