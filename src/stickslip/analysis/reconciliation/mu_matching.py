"""The readings of the paper's unstated method: each reading's constants along mu, its match to the paper, its intervals.

A reading fixes a curve of the run, an estimator, a T' grid and window, and
the fit convention of each law (:data:`READING_DIMENSIONS`); its constants
come from the point fits of :mod:`stickslip.analysis.reconciliation.choice_fits`. Here
they are moved along mu (:func:`constants_along_mu`), counted and measured
against the paper's rounding (:func:`match`, :func:`best_match`), ranked on
the point estimates (:func:`readings`), and given bootstrap intervals at the
best mu (:func:`add_intervals`). The method is described in
:mod:`stickslip.analysis.reconciliation.reconcile`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ...forces.distributions import NORMALISATION_WORDS
from ...model import laws
from ...model.constants import COMPARED, CONSTANTS, mu_factor
from ...model.integrators import integrator_words
from ...simulation.pooling import ESTIMATORS
from ..fitting.bootstrap import MIN_BOOT_SUCCESS
from ..fitting.least_squares import CI_LEVEL
from .ranking import rank

ROUNDING = laws.PAPER_ROUNDING

#: The conventions of each law of the compared constants.
LAW_CONVENTIONS = {law: laws.LAWS[law].convention_names for law in laws.PAPER_LAWS}
_LAW_OF_CONSTANT = {name: CONSTANTS[name].law for name in COMPARED}
#: The compared constants that move with mu (c1, c2, lambda/d): a mu exists at which each equals the paper's.
SCALABLE = tuple(name for name in COMPARED if CONSTANTS[name].mu_power not in (0, None))


#: Reading dimensions, in the order of a reading's name.
READING_DIMENSIONS = ("curve", "estimator", "T_grid", "window", "eq1", "eq2", "navier")


def reading_words(choices: dict, T_grids: dict) -> str:
    """A reading (its ``choices``, :func:`readings`) in plain words, each choice's own words joined by "; ".

    Parameters
    ----------
    choices : dict
        normalisation, integrator, any other axis of the curve, estimator,
        T_grid, window, eq1, eq2, navier.
    T_grids : dict
        The reconciliation's named T' grids (name -> T' values); ``"all"``
        is every T' of the run.

    Returns
    -------
    str
        E.g. "the force density as printed, not rescaled to unit mean; ...;
        eq. (1) fitted as written, in T', unweighted; ...".
    """
    known = {"normalisation", "integrator", *READING_DIMENSIONS}
    grid = choices["T_grid"]
    if grid == "all":
        on = "fitted on every T' of the run"
    else:
        values = T_grids[grid]
        on = f"fitted on the T' grid “{grid}” ({len(values)} values from {min(values):g} to {max(values):g})"
    parts = [
        NORMALISATION_WORDS[choices["normalisation"]],
        f"the motion {integrator_words(choices['integrator'])}",
        *(f"{k} = {v}" for k, v in choices.items() if k not in known),
        f"⟨V'⟩ and θ' from {ESTIMATORS[choices['estimator']][2]}",
        f"{on}, T' in {choices['window']}",
        *(laws.CONVENTION_WORDS[choices[law]] for law in ("eq1", "eq2", "navier")),
    ]
    return "; ".join(parts)


# Estimates this close to a rounding boundary count as on it (floating point).
_BOUNDARY = 1e-12


def fixed_yield_slip_length(T, V, V_se, mu0: float, mu, mu_s: float, window) -> np.ndarray:
    """lambda/d of the fixed-yield Navier fit at each mu, from the curve simulated at mu0.

    At mu the data are V'(mu) = V' mu/mu0 (the same forces), T'_Y = mu_s/mu,
    and the weighted least-squares slip length over the points with
    T'_Y < T' (in the window) is closed-form; the factor mu/mu0 of the
    weights cancels.

    Parameters
    ----------
    T, V, V_se : array_like, shape (nT,)
        Pooled curve at mu0.
    mu0 : float
        The simulated friction coefficient.
    mu : array_like, shape (n_mu,)
        Friction coefficients at which to refit.
    mu_s : float
        mu_s of mu(I).
    window : (float, float)
        Inclusive T' bounds of the fit.

    Returns
    -------
    ndarray, shape (n_mu,)
        lambda/d; NaN where fewer than 2 points lie above T'_Y or the fit is not positive.
    """
    T, V, V_se = (np.asarray(x, dtype=float) for x in (T, V, V_se))
    mu = np.atleast_1d(np.asarray(mu, dtype=float))
    usable = (T >= window[0]) & (T <= window[1]) & (T > 0) & (T < 1) & (V > 0) & (V_se > 0)
    usable &= np.isfinite(V) & np.isfinite(V_se)
    T, V, w2 = T[usable], V[usable], 1.0 / V_se[usable] ** 2
    T_yield = mu_s / mu[:, None]
    above = T[None, :] > T_yield
    g = np.where(above, (T[None, :] - T_yield) / (1.0 - T[None, :]), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        k = (mu / mu0) * (g * w2 * V).sum(axis=1) / (g * g * w2).sum(axis=1)
    return np.where((above.sum(axis=1) >= 2) & (k > 0), k, np.nan)


def constants_along_mu(record: dict, conventions: dict, mu0: float, mu, mu_s: float) -> dict:
    """The five constants of one reading at each mu (point estimates).

    Parameters
    ----------
    record : dict
        One entry of :func:`stickslip.analysis.reconciliation.choice_fits.curve_fits`.
    conventions : dict
        law -> convention of the reading (keys eq1, eq2, navier).
    mu0 : float
        The simulated friction coefficient.
    mu : ndarray, shape (n_mu,)
    mu_s : float

    Returns
    -------
    dict
        constant -> {"estimate": array of shape (n_mu,)}.
    """
    mu = np.asarray(mu, dtype=float)
    ratio = mu / mu0
    at = {name: record["constants"][conventions[_LAW_OF_CONSTANT[name]]][name] for name in COMPARED}
    beta = at["beta"]["estimate"]
    scale = {name: mu_factor(CONSTANTS[name].mu_power, ratio, beta) for name in COMPARED}
    out = {name: {"estimate": at[name]["estimate"] * scale[name]} for name in COMPARED}
    if conventions["navier"] == "navier-fixed-yield":
        # T'_Y = mu_s/mu moves with mu: no power of mu, a refit. It exists wherever
        # 2 points lie above T'_Y, also where the fit at mu0 had too few.
        out["slip_length"]["estimate"] = fixed_yield_slip_length(
            record["T"], record["V"], record["V_se"], mu0, mu, mu_s, record["window"]
        )
    return out


def match(values: dict, paper: dict | None = None) -> dict:
    """Count and distance to the paper of constants given along mu.

    Parameters
    ----------
    values : dict
        constant -> array of shape (n_mu,) (NaN: no value, never matches).
    paper : dict, optional
        constant -> (value, half rounding unit); default the paper's
        (:data:`laws.PAPER_CONSTANTS`, :data:`ROUNDING`).

    Returns
    -------
    dict
        ``count`` (int array, shape (n_mu,)): constants within rounding;
        ``distance`` (shape (n_mu,)): sqrt(sum ((x - p)/h)^2), inf where a
        constant is missing; ``within``: constant -> bool array.
    """
    paper = paper or {name: (laws.PAPER_CONSTANTS[name], ROUNDING[name]) for name in COMPARED}
    within = {}
    squares = 0.0
    for name, (value, half) in paper.items():
        x = np.asarray(values[name], dtype=float)
        with np.errstate(invalid="ignore"):
            within[name] = np.abs(x - value) <= half * (1 + _BOUNDARY)
            units = np.where(np.isfinite(x), (x - value) / half, np.inf)
        squares = squares + units**2
    count = sum(w.astype(int) for w in within.values())
    return {"count": count, "distance": np.sqrt(squares), "within": within}


def _runs(mask: np.ndarray, grid: np.ndarray) -> list[list[float]]:
    """The grid values where ``mask`` holds, as [first, last] of each contiguous run."""
    out, start = [], None
    for i, inside in enumerate(mask):
        if inside and start is None:
            start = i
        if start is not None and (not inside or i == mask.size - 1):
            end = i if inside else i - 1
            out.append([float(grid[start]), float(grid[end])])
            start = None
    return out


def best_match(values: dict, mu, paper: dict | None = None) -> dict:
    """The best count, its mu range, the best and the joint mu, for constants given along mu.

    Returns
    -------
    dict
        ``count``, ``mu`` (best mu), ``distance`` (there), ``mu_ranges``
        (list of [low, high] where the count is reached), ``joint_mu`` and
        ``joint_distance`` (smallest distance over all mu), ``within``
        (constant -> bool at the best mu), ``index`` (of the best mu).
    """
    mu = np.asarray(mu, dtype=float)
    m = match(values, paper)
    best = int(m["count"].max())
    candidates = np.flatnonzero(m["count"] == best)
    i = int(candidates[np.argmin(m["distance"][candidates])])
    j = int(np.argmin(m["distance"]))
    return {
        "count": best,
        "mu": float(mu[i]),
        "distance": float(m["distance"][i]),
        "mu_ranges": _runs(m["count"] == best, mu),
        "joint_mu": float(mu[j]),
        "joint_distance": float(m["distance"][j]),
        "within": {name: bool(w[i]) for name, w in m["within"].items()},
        "index": i,
    }


def _missing_intervals() -> dict:
    return {"ci_low": math.nan, "ci_high": math.nan, "se": math.nan}


def readings(curve_records: list[dict], mu_s: float, mu_range, n_mu: int = 2001) -> tuple[list[dict], np.ndarray, dict]:
    """Every reading of a run, matched along mu, ranked on its point estimates.

    Parameters
    ----------
    curve_records : list of dict
        One per curve: ``name``
        (:func:`stickslip.analysis.reconciliation.choice_fits.curve_name`), ``choices``
        (:func:`stickslip.analysis.reconciliation.choice_fits.curve_choices`),
        ``parameters`` (mu among them) and ``fits``
        (:func:`stickslip.analysis.reconciliation.choice_fits.curve_fits`).
    mu_s : float
        mu_s of mu(I), for the fixed-yield Navier law.
    mu_range : (float, float)
        The mu searched, log-spaced with ``n_mu`` values.

    Returns
    -------
    (list of dict, ndarray, dict)
        The ranked readings, the mu grid, and per reading name its source
        (``curve``: index into ``curve_records``, ``fit``: index into its
        fits, ``record``, ``conventions``, ``mu0``). Each reading holds its
        dimensions, its ``choices`` (the curve's, then estimator, T grid,
        window and the three conventions), ``name``, the constants at the
        simulated mu (``at_simulated_mu``) and at its best mu
        (``at_best_mu``; ``estimate``, and ``ci_low``, ``ci_high``, ``se``
        NaN until :func:`add_intervals`), ``distance_spread`` (NaN until
        then), the individual mu that matches each scalable constant
        (``mu_matching``), the match (:func:`best_match`), and the goodness
        of its three fits.
    """
    mu = np.geomspace(float(mu_range[0]), float(mu_range[1]), n_mu)
    out, sources = [], {}
    for c, curve in enumerate(curve_records):
        mu0 = float(curve["parameters"]["mu"])
        for f, record in enumerate(curve["fits"]):
            for eq1, eq2, navier in itertools.product(*LAW_CONVENTIONS.values()):
                conventions = {"eq1": eq1, "eq2": eq2, "navier": navier}
                along = constants_along_mu(record, conventions, mu0, mu, mu_s)
                found = best_match({k: v["estimate"] for k, v in along.items()}, mu)
                i = found.pop("index")
                at_mu0 = {
                    name: {"estimate": record["constants"][conventions[_LAW_OF_CONSTANT[name]]][name]["estimate"]}
                    for name in COMPARED
                }
                window = f"[{record['window'][0]:g}, {record['window'][1]:g}]"
                reading = {
                    "curve": curve["name"],
                    "estimator": record["estimator"],
                    "T_grid": record["T_grid"],
                    "window": window,
                    **conventions,
                    "choices": {
                        **curve["choices"],
                        "estimator": record["estimator"],
                        "T_grid": record["T_grid"],
                        "window": window,
                        **conventions,
                    },
                    "mu_simulated": mu0,
                    "at_simulated_mu": {n: v | _missing_intervals() for n, v in at_mu0.items()},
                    "at_best_mu": {
                        n: {"estimate": float(v["estimate"][i])} | _missing_intervals() for n, v in along.items()
                    },
                    "distance_spread": math.nan,
                    "mu_matching": _mu_matching(along, mu),
                    "goodness": {law: record["goodness"][c_]["chi2_dof"] for law, c_ in conventions.items()},
                    **found,
                }
                reading["name"] = " | ".join(str(reading[d]) for d in READING_DIMENSIONS)
                sources[reading["name"]] = {
                    "curve": c,
                    "fit": f,
                    "record": record,
                    "conventions": conventions,
                    "mu0": mu0,
                }
                out.append(reading)
    return rank(out), mu, sources


def _summarised(samples: np.ndarray, n_boot: int) -> dict:
    """95 % percentile interval and SD of bootstrap samples (NaN when too many failed, as in fitting)."""
    ok = samples[np.isfinite(samples)]
    if ok.size < max(2, MIN_BOOT_SUCCESS * n_boot):
        return _missing_intervals()
    low, high = np.percentile(ok, (100 * (1 - CI_LEVEL) / 2, 100 * (1 + CI_LEVEL) / 2))
    return {"ci_low": float(low), "ci_high": float(high), "se": float(ok.std(ddof=1))}


def add_intervals(reading: dict, samples: dict, conventions: dict, mu0: float, n_boot: int) -> None:
    """Set a reading's intervals, standard errors and distance spread from bootstrap samples.

    Parameters
    ----------
    reading : dict
        One of :func:`readings` (updated in place).
    samples : dict
        convention -> constant -> ndarray (n_boot,)
        (:func:`stickslip.analysis.reconciliation.choice_fits.bootstrap_record`; a missing
        convention: no intervals for its constants).
    conventions : dict
        law -> the reading's convention.
    mu0 : float
        The simulated mu.
    n_boot : int
        Resamples drawn (a constant needs :data:`stickslip.analysis.fitting.MIN_BOOT_SUCCESS` of them).
    """
    missing = np.full(n_boot, np.nan)
    at_mu0 = {n: np.asarray(samples.get(conventions[_LAW_OF_CONSTANT[n]], {}).get(n, missing)) for n in COMPARED}
    ratio = reading["mu"] / mu0
    at_best = {}
    for name in COMPARED:
        if name == "slip_length" and conventions["navier"] == "navier-fixed-yield":
            # The refit's ratio at the two mu (approximate: each resample's own refit would differ).
            with np.errstate(invalid="ignore", divide="ignore"):
                factor = reading["at_best_mu"][name]["estimate"] / reading["at_simulated_mu"][name]["estimate"]
        else:
            factor = mu_factor(CONSTANTS[name].mu_power, ratio, at_mu0["beta"])
        at_best[name] = at_mu0[name] * factor
        reading["at_simulated_mu"][name].update(_summarised(at_mu0[name], n_boot))
        reading["at_best_mu"][name].update(_summarised(at_best[name], n_boot))
    squares = sum(((at_best[n] - laws.PAPER_CONSTANTS[n]) / ROUNDING[n]) ** 2 for n in COMPARED)
    reading["distance_spread"] = _summarised(np.sqrt(squares), n_boot)["se"]


def _mu_matching(along: dict, mu) -> dict:
    """Per scalable constant, the mu at which its estimate equals the paper's value (NaN if none)."""
    out = {}
    for name in SCALABLE:
        x = along[name]["estimate"] - laws.PAPER_CONSTANTS[name]
        sign_change = np.flatnonzero(np.isfinite(x[:-1]) & np.isfinite(x[1:]) & (np.sign(x[:-1]) != np.sign(x[1:])))
        if sign_change.size == 0:
            out[name] = math.nan
            continue
        k = int(sign_change[0])
        # Linear in log mu between the two grid values around the crossing.
        t = x[k] / (x[k] - x[k + 1])
        out[name] = float(np.exp(np.log(mu[k]) + t * (np.log(mu[k + 1]) - np.log(mu[k]))))
    return out
