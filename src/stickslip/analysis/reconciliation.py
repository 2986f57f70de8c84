"""Reconciliation with the paper: which reading of its unstated method reproduces its constants.

The paper leaves several choices unstated. A *reading* fixes each of them:

* the simulation: the force normalisation (unit mean, or the density as
  written) and the integrator (exact, or forward Euler at a step), and any
  other axis of the run -- one curve of the run dataset per combination;
* the estimator of <V'> and theta' (time averages, values at the force
  nodes, averages over the sliding time; :data:`stickslip.simulation.pooling.ESTIMATORS`);
* the T' grid (a named subset of the run's T') and the T' window of the fits;
* the fit convention of each law: eq1 and eq2 each in two residual spaces,
  the Navier slip length with T'_Y fitted or fixed to mu_s/mu.

The friction coefficient mu is not a reading: V'/mu does not depend on mu
(the same forces give V' = mu v(T')), so every constant is known as a
function of mu from one simulation. alpha and beta do not depend on it;
c1 and lambda/d (T'_Y fitted) scale as mu, c2 as mu^(2 - beta); the
fixed-yield lambda/d has T'_Y = mu_s/mu, and is refitted in closed form at
each mu (the model is linear in lambda/d).

Matching (how the ranking is computed)
--------------------------------------
The paper gives alpha 0.28 and c1 0.51 to two decimals, beta 1.5, c2 1.8 and
lambda/d 0.2 to one. A constant *rounds to the paper's value* when its
estimate lies within half a unit of that last digit: |x - p| <= h with
h = 0.005 (alpha, c1) or 0.05 (beta, c2, lambda/d). For each reading and
each mu on a log-spaced grid:

* ``count(mu)`` = how many of the five estimates round to the paper's values;
* ``distance(mu)`` = sqrt(sum_i ((x_i(mu) - p_i)/h_i)^2), the distance to the
  paper in rounding units (1 = half a unit of the last printed digit, for
  one constant).

The reading's *best count* is the largest count(mu); its *mu range* is the set
of mu where that count is reached (as intervals of the grid); its *best mu*
is the mu in that set with the smallest distance, and that distance is the
tie-breaker. Readings are ranked on their point estimates (the fitted
constants, no bootstrap) by best count (descending), then distance
(ascending). The *joint mu* is the mu of smallest distance over the whole
grid (the single mu that best matches all five constants jointly).

What the reports show, and only that, is bootstrapped (:func:`reconcile_run`):
the top readings and the readings the verdicts name. Their intervals at the
best mu are percentiles of the replica-bootstrap constants scaled to that mu
(c2 with each resample's beta, the fixed-yield lambda/d by the ratio of the
refitted estimates: exact for c1 and the free-yield lambda/d, approximate for
the fixed-yield one), and the *spread* of their distance is the standard
deviation of the resampled distances at the best mu. Two readings of the
same count whose distances differ by less than the larger of their spreads
are *tied* (:func:`ties`): they share a rank.

Which choices matter (:func:`choice_effects`): each choice varied alone, the
others and mu held at the best reading, and the change of each constant in
units of its bootstrap standard error in the best reading.

The matching along mu, the ranking, its bootstrap and ties, the choices
table all read the readings built here, and so do its report
(:mod:`stickslip.reports.reconciliation`) and its dataset and CSV
(:mod:`stickslip.analysis.reconciliation_product`).
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import xarray as xr

from ..forces.distributions import NORMALISATIONS
from ..model import laws
from ..model.constants import COMPARED, CONSTANTS, SYMBOLS, mu_factor
from ..render import number
from ..simulation.pooling import estimator_variables
from ..storage import nan_for_none
from . import bootstrap, comparison, fitting

ROUNDING = laws.PAPER_ROUNDING

#: The conventions of each law of the compared constants.
LAW_CONVENTIONS = {law: laws.LAWS[law].convention_names for law in laws.PAPER_LAWS}
_LAW_OF_CONSTANT = {name: CONSTANTS[name].law for name in COMPARED}
#: The compared constants that move with mu (c1, c2, lambda/d): a mu exists at which each equals the paper's.
SCALABLE = tuple(name for name in COMPARED if CONSTANTS[name].mu_power not in (0, None))


#: Reading dimensions, in the order of a reading's name.
READING_DIMENSIONS = ("curve", "estimator", "T_grid", "window", "eq1", "eq2", "navier")

# Estimates this close to a rounding boundary count as on it (floating point).
_BOUNDARY = 1e-12


# --------------------------------------------------------------------------
# the fits of one curve under every estimator, grid and window
# --------------------------------------------------------------------------
def curve_fits(sub: xr.Dataset, parameters: dict, fit_settings: dict, settings: dict) -> list[dict]:
    """Every point fit of one curve that the readings need (no bootstrap: :func:`bootstrap_record`).

    Parameters
    ----------
    sub : xarray.Dataset
        One curve of a run dataset (:func:`stickslip.analysis.comparison.curve_data`).
    parameters : dict
        Its parameters (:func:`stickslip.analysis.comparison.curve_parameters`).
    fit_settings : dict
        The run's ``fit`` section (mu_s).
    settings : dict
        The run's ``reconcile`` section (estimators, windows, T_grids).

    Returns
    -------
    list of dict
        One per (estimator, T grid, window): those three, the fitted constants
        per convention (``estimate``), the goodness of fit per convention, the
        fitted parameters of each convention that converged (``start``, where
        the bootstrap's refits start), and the pooled points of the grid (T,
        V, V_se) that the fixed-yield refit at other mu needs.
    """
    grids = {"all": [float(T) for T in sub["T"].values], **settings["T_grids"]}
    out = []
    for estimator in settings["estimators"]:
        for grid_name, T_values in grids.items():
            on_grid = sub.sel(T=list(T_values))
            pooled = comparison.curve_pooled(on_grid, estimator)
            for window in settings["windows"]:
                result = comparison.fit_curve(
                    on_grid,
                    parameters,
                    fit_settings,
                    estimator=estimator,
                    T_range=(float(window[0]), float(window[1])),
                    n_boot=0,
                )
                constants = {}
                for name in COMPARED:
                    for convention, entry in result["constants"][name]["conventions"].items():
                        constants.setdefault(convention, {})[name] = {"estimate": float(entry["estimate"])}
                start = {
                    c: [float(fit[k]) for k in fitting.CONVENTION_CONSTANTS[c]]
                    for c, fit in result["fits"].items()
                    if fit["success"]
                }
                out.append(
                    {
                        "estimator": estimator,
                        "T_grid": grid_name,
                        "window": [float(window[0]), float(window[1])],
                        "constants": constants,
                        "start": start,
                        "goodness": result["goodness"],
                        "T_yield_fixed": result["settings"]["T_yield_fixed"],
                        "T": on_grid["T"].values.tolist(),
                        "V": pooled["V"].tolist(),
                        "V_se": pooled["V_se"].tolist(),
                    }
                )
    return out


def bootstrap_record(sub: xr.Dataset, record: dict, conventions, settings: dict) -> dict:
    """Replica-bootstrap constants of one fit of :func:`curve_fits`, for some of its conventions.

    The resampled replicas depend only on the seed and the number of
    replicas, never on the conventions asked for: samples of one convention
    drawn in two calls are the same samples.

    Parameters
    ----------
    sub : xarray.Dataset
        The curve the fit was made on (:func:`stickslip.analysis.comparison.curve_data`).
    record : dict
        One entry of :func:`curve_fits`.
    conventions : iterable of str
        The conventions to bootstrap; one whose point fit failed gets no samples.
    settings : dict
        The run's ``reconcile`` section (bootstrap, seed).

    Returns
    -------
    dict
        convention -> constant -> ndarray of shape (bootstrap,), NaN where a
        refit failed; empty with fewer than 2 replicas.
    """
    wanted = [c for c in conventions if c in record["start"]]
    if not wanted or sub.sizes["replica"] < 2:
        return {}
    on_grid = sub.sel(T=list(record["T"]))
    mean, square = estimator_variables(record["estimator"])
    boot = bootstrap.bootstrap(
        on_grid["T"].values,
        on_grid[mean].values,
        on_grid[square].values,
        T_yield_fixed=record["T_yield_fixed"],
        T_range=(float(record["window"][0]), float(record["window"][1])),
        n_boot=int(settings["bootstrap"]),
        seed=int(settings["seed"]),
        conventions=wanted,
        start={c: tuple(record["start"][c]) for c in wanted},
    )
    return boot["estimates"]


# --------------------------------------------------------------------------
# constants as functions of mu
# --------------------------------------------------------------------------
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
        One entry of :func:`curve_fits`.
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


def rank(readings: list[dict]) -> list[dict]:
    """Readings sorted by best count (descending), then distance (ascending), with ``rank`` 1, 2, ...

    The order of the point estimates; :func:`ties` then gives tied readings one rank.
    """
    ordered = sorted(readings, key=lambda r: (-r["count"], r["distance"], r["name"]))
    for position, reading in enumerate(ordered, start=1):
        reading["rank"] = position
        reading["tied"] = False
    return ordered


def tied(first: dict, other: dict) -> bool:
    """Whether ``other`` ties with ``first``: the same count, distances closer than the larger spread.

    A spread (``distance_spread``, the bootstrap SD of the distance) that is
    unknown (NaN) does not count; with none known, nothing ties. An infinite
    distance (a missing constant) ties with nothing.
    """
    if first["count"] != other["count"]:
        return False
    spreads = [s for s in (first["distance_spread"], other["distance_spread"]) if np.isfinite(s)]
    return bool(spreads) and abs(other["distance"] - first["distance"]) < max(spreads)


def ties(ranked: list[dict], n_tested: int) -> list[list[dict]]:
    """Group the first ``n_tested`` readings of :func:`rank` into ties, and set ``rank`` and ``tied`` on all.

    Walking down the ranking, a reading joins the group of the first reading
    of the current group when :func:`tied` holds between the two (always
    against that first one, so a chain of small steps does not tie readings
    far apart); tied readings share the rank of the group's first position.
    Past ``n_tested`` (readings without a spread) ``rank`` is the position.

    Returns
    -------
    list of list of dict
        The groups in rank order (one reading each past ``n_tested``).
    """
    groups = []
    i = 0
    while i < len(ranked):
        group = [ranked[i]]
        if i < n_tested:
            while i + len(group) < n_tested and tied(ranked[i], ranked[i + len(group)]):
                group.append(ranked[i + len(group)])
        for reading in group:
            reading["rank"] = i + 1
            reading["tied"] = len(group) > 1
        groups.append(group)
        i += len(group)
    return groups


# --------------------------------------------------------------------------
# all readings of a run
# --------------------------------------------------------------------------
def curve_choices(spec: dict, parameters: dict, selection: dict) -> dict:
    """A curve's reading of the simulation: its normalisation, integrator and any other varying axis.

    Parameters
    ----------
    spec : dict
        The curve's canonical distribution spec.
    parameters : dict
        Its parameters (:func:`stickslip.analysis.comparison.curve_parameters`).
    selection : dict
        Its coordinates on the run's curve dimensions.

    Returns
    -------
    dict
        ``normalisation``, ``integrator``, then each other axis of ``selection`` -> its value (a string).
    """
    out = {"normalisation": spec.get("normalisation", NORMALISATIONS[0]), "integrator": parameters["integrator"]}
    return out | {k: str(v) for k, v in selection.items() if k not in ("distribution", "integrator")}


def curve_name(spec: dict, parameters: dict, selection: dict) -> str:
    """A curve's name: its :func:`curve_choices`, e.g. ``"as-written, exact, mu=0.8"``."""
    choices = curve_choices(spec, parameters, selection)
    parts = [choices.pop("normalisation"), choices.pop("integrator")]
    return ", ".join(parts + [f"{k}={v}" for k, v in choices.items()])


def run_curve(ds: xr.Dataset, index: int, fit_settings: dict, settings: dict) -> dict:
    """The fits of curve ``index`` of a run (in :func:`stickslip.analysis.comparison.curve_selections` order), JSON-ready."""
    selection = comparison.curve_selections(ds)[index]
    sub = comparison.curve_data(ds, selection)
    parameters = comparison.curve_parameters(ds, selection)
    spec = json.loads(str(sub["distribution_spec"].values))
    return {
        "name": curve_name(spec, parameters, selection),
        "choices": curve_choices(spec, parameters, selection),
        "selection": selection,
        "parameters": parameters,
        "fits": curve_fits(sub, parameters, fit_settings, settings),
    }


def run_curves(ds: xr.Dataset, fit_settings: dict, settings: dict) -> list[dict]:
    """The fits of every curve of a run (:func:`run_curve` of each, in order), JSON-ready."""
    return [run_curve(ds, index, fit_settings, settings) for index in range(len(comparison.curve_selections(ds)))]


def _missing_intervals() -> dict:
    return {"ci_low": math.nan, "ci_high": math.nan, "se": math.nan}


def readings(curve_records: list[dict], mu_s: float, mu_range, n_mu: int = 2001) -> tuple[list[dict], np.ndarray, dict]:
    """Every reading of a run, matched along mu, ranked on its point estimates.

    Parameters
    ----------
    curve_records : list of dict
        One per curve: ``name`` (:func:`curve_name`), ``choices``
        (:func:`curve_choices`), ``parameters`` (mu among them) and ``fits``
        (:func:`curve_fits`).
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
    if ok.size < max(2, bootstrap.MIN_BOOT_SUCCESS * n_boot):
        return _missing_intervals()
    low, high = np.percentile(ok, (100 * (1 - fitting.CI_LEVEL) / 2, 100 * (1 + fitting.CI_LEVEL) / 2))
    return {"ci_low": float(low), "ci_high": float(high), "se": float(ok.std(ddof=1))}


def add_intervals(reading: dict, samples: dict, conventions: dict, mu0: float, n_boot: int) -> None:
    """Set a reading's intervals, standard errors and distance spread from bootstrap samples.

    Parameters
    ----------
    reading : dict
        One of :func:`readings` (updated in place).
    samples : dict
        convention -> constant -> ndarray (n_boot,) (:func:`bootstrap_record`;
        a missing convention: no intervals for its constants).
    conventions : dict
        law -> the reading's convention.
    mu0 : float
        The simulated mu.
    n_boot : int
        Resamples drawn (a constant needs :data:`stickslip.analysis.bootstrap.MIN_BOOT_SUCCESS` of them).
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


def verdicts(ranked: list[dict]) -> dict:
    """Per constant: how many readings reproduce it at their best mu, and along which choices.

    Returns
    -------
    dict
        constant -> {``n``: readings that reproduce it, ``of``: all readings,
        ``by``: dimension -> value -> fraction of the readings with that value
        that reproduce it, ``best``: the best-ranked reading that does (None
        if none), ``value``: the constant in that reading at its best mu,
        with the intervals :func:`add_intervals` gave it (None if none)}.
    """
    out = {}
    for name in COMPARED:
        hits = [r for r in ranked if r["within"][name]]
        by = {}
        for dimension in READING_DIMENSIONS:
            values = sorted({r[dimension] for r in ranked})
            by[dimension] = {
                v: sum(1 for r in hits if r[dimension] == v) / sum(1 for r in ranked if r[dimension] == v)
                for v in values
            }
        out[name] = {
            "n": len(hits),
            "of": len(ranked),
            "by": by,
            "best": hits[0]["name"] if hits else None,
            "value": dict(hits[0]["at_best_mu"][name]) if hits else None,
        }
    return out


def headline(ranked: list[dict], verdict: dict, run: str) -> dict:
    """What the comparison with the paper says of the reconciliation: the best reading and what stays unexplained."""
    best = ranked[0]
    matched = [SYMBOLS[n] for n in COMPARED if best["within"][n]]
    missed = [n for n in COMPARED if not best["within"][n]]
    values = best["at_best_mu"]
    described = (", ".join(matched) if matched else "none") + " round to the paper's values"
    if missed:
        described += "; off: " + ", ".join(
            f"{SYMBOLS[n]} = {number(values[n]['estimate'], 3)} (paper {laws.PAPER_CONSTANTS[n]:g})" for n in missed
        )
    never = [SYMBOLS[n] for n in COMPARED if verdict[n]["n"] == 0]
    single = ", ".join(f"{SYMBOLS[n]} at μ = {number(best['mu_matching'][n], 3)}" for n in SCALABLE)
    if not missed:
        unexplained = "nothing at this precision: all five constants round to the paper's values in the best reading."
    else:
        unexplained = (
            "no reading makes all five constants round to the paper's values at one μ; the best misses "
            + ", ".join(SYMBOLS[n] for n in missed)
            + (f", and no reading at all reproduces {', '.join(never)} at its best μ" if never else "")
            + f" (in the best reading each scalable constant alone would equal the paper's {single})."
        )
    dims = {d: sorted({r[d] for r in ranked}) for d in READING_DIMENSIONS}
    return {
        "run": run,
        "n_readings": len(ranked),
        "dimensions": "; ".join(f"{d}: {len(v)}" for d, v in dims.items()),
        "best": {
            "name": best["name"],
            "count": best["count"],
            "mu": best["mu"],
            "distance": best["distance"],
            "mu_ranges": best["mu_ranges"],
            "matched": described,
            "distance_spread": best["distance_spread"],
            "tied_with": [r["name"] for r in ranked[1:] if r["rank"] == best["rank"]],
        },
        "unexplained": unexplained,
    }


def largest_finite(values) -> float:
    """The largest finite value of ``values`` (NaN if none)."""
    finite = [v for v in values if np.isfinite(v)]
    return max(finite) if finite else math.nan


def choice_effects(ranked: list[dict], sources: dict, mu_s: float) -> list[dict]:
    """How far each choice moves each constant: varied alone, the others (and mu) held at the best reading.

    For each choice with at least two values among the readings, and each of
    its values, the reading that differs from the best only in that value
    (if the run has it) is evaluated at the best reading's best mu
    (:func:`constants_along_mu`); its change of each constant against the
    best reading's value is also given in units of that constant's bootstrap
    standard error in the best reading (``se`` of :func:`add_intervals`; NaN
    where it is unknown).

    Returns
    -------
    list of dict
        One per choice, in the order of the best reading's ``choices``:
        ``choice``, ``best`` (its value in the best reading), ``values``,
        ``se`` (constant -> the best reading's SE), ``per_value`` (value ->
        {``reading``, ``change``: constant -> change, ``in_se``: constant ->
        change/SE, ``largest_in_se``, ``largest_constant``}), ``largest``
        (constant -> {``change``: the largest |change| over the values,
        ``in_se``, ``value``: where it is reached}).
    """
    best = ranked[0]
    dims = list(best["choices"])
    index = {tuple(r["choices"][d] for d in dims): r for r in ranked}
    mu = np.array([best["mu"]])
    reference = {n: best["at_best_mu"][n]["estimate"] for n in COMPARED}
    se = {n: best["at_best_mu"][n]["se"] for n in COMPARED}
    out = []
    for d in dims:
        values = sorted({r["choices"][d] for r in ranked}, key=str)
        if len(values) < 2:
            continue
        per_value = {}
        for value in values:
            other = index.get(tuple(value if e == d else best["choices"][e] for e in dims))
            if other is None or value == best["choices"][d]:
                continue
            source = sources[other["name"]]
            along = constants_along_mu(source["record"], source["conventions"], source["mu0"], mu, mu_s)
            change = {n: float(along[n]["estimate"][0] - reference[n]) for n in COMPARED}
            in_se = {n: abs(change[n]) / se[n] if se[n] > 0 else math.nan for n in COMPARED}
            largest = largest_finite(in_se.values())
            per_value[value] = {
                "reading": other["name"],
                "change": change,
                "in_se": in_se,
                "largest_in_se": largest,
                "largest_constant": next((n for n in COMPARED if in_se[n] == largest), None),
            }
        largest = {}
        for n in COMPARED:
            sizes = {v: abs(e["change"][n]) for v, e in per_value.items() if np.isfinite(e["change"][n])}
            value = max(sizes, key=sizes.get) if sizes else None
            largest[n] = {
                "change": sizes[value] if sizes else math.nan,
                "in_se": per_value[value]["in_se"][n] if sizes else math.nan,
                "value": value,
            }
        out.append(
            {
                "choice": d,
                "best": best["choices"][d],
                "values": values,
                "se": se,
                "per_value": per_value,
                "largest": largest,
            }
        )
    return out


def curve_precision(curve_records: list[dict]) -> dict:
    """Per curve, the largest relative standard error of <V'> under each estimator (whole T' grid)."""
    out = {}
    for curve in curve_records:
        for record in curve["fits"]:
            if record["T_grid"] != "all":
                continue
            V, V_se = np.asarray(record["V"]), np.asarray(record["V_se"])
            with np.errstate(invalid="ignore", divide="ignore"):
                relative = V_se / V
            i = int(np.nanargmax(relative))
            out.setdefault(curve["name"], {})[record["estimator"]] = {
                "max_relative_se": float(relative[i]),
                "at_T": float(record["T"][i]),
            }
    return out


def within_one_se(choices: list[dict]) -> list[tuple[dict, str, dict]]:
    """The (choice, value, effect) of :func:`choice_effects` that move no constant beyond one standard error."""
    return [
        (choice, value, effect)
        for choice in choices
        for value, effect in choice["per_value"].items()
        if np.isfinite(effect["largest_in_se"]) and effect["largest_in_se"] <= 1
    ]


def _public(reading: dict) -> dict:
    """A reading as the JSON summary holds it (its choices are its dimensions, already there)."""
    return {k: v for k, v in reading.items() if k != "choices"}


def reconcile_run(
    curve_records: list[dict],
    ds: xr.Dataset,
    fit_settings: dict,
    settings: dict,
    *,
    run: str,
    n_mu: int = 2001,
) -> dict:
    """Everything the reconcile rule writes, from the per-curve point fits (:func:`run_curve`) and the run dataset.

    The readings are ranked on point estimates; the top ``settings["top"]``
    readings are bootstrapped (:func:`bootstrap_record`, :func:`add_intervals`),
    and then each next reading while it ties with the group the last reported
    one is in, so that a reported tie is whole; then the readings the
    verdicts name. Each fit is bootstrapped once per convention whatever the
    number of readings that use it.

    Returns
    -------
    dict
        ``ranked`` (the readings), ``verdicts``, ``headline``, ``choices``
        (:func:`choice_effects`), ``n_reported``, ``summary`` (JSON-ready:
        headline, verdicts, ties, choices, settings, the reported readings),
        ``settings`` (as described in the report), ``precision``
        (:func:`curve_precision`), ``groups`` (:func:`ties` of the reported
        readings); the report is
        :func:`stickslip.reports.reconciliation.reconcile_report` of it, the
        dataset and CSV :mod:`stickslip.analysis.reconciliation_product`'s.
    """
    mu_s = comparison.mu_s_of(fit_settings)
    # Curve records read back from JSON (reconcile/curves.json) hold a failed fit's NaN as null.
    curve_records = [curve | {"fits": nan_for_none(curve["fits"])} for curve in curve_records]
    ranked, _, sources = readings(curve_records, mu_s, settings["mu_range"], n_mu)
    samples: dict = {}
    curves: dict = {}

    def bootstrapped(reading: dict) -> dict:
        source = sources[reading["name"]]
        c, f, conventions = source["curve"], source["fit"], source["conventions"]
        wanted = [v for v in conventions.values() if (c, f, v) not in samples]
        if wanted:
            if c not in curves:
                curves[c] = comparison.curve_data(ds, curve_records[c]["selection"])
            drawn = bootstrap_record(curves[c], source["record"], wanted, settings)
            samples.update({(c, f, v): drawn.get(v, {}) for v in wanted})
        add_intervals(
            reading,
            {v: samples[(c, f, v)] for v in conventions.values()},
            conventions,
            source["mu0"],
            int(settings["bootstrap"]),
        )
        return reading

    n_reported = min(int(settings["top"]), len(ranked))
    for reading in ranked[:n_reported]:
        bootstrapped(reading)
    while 0 < n_reported < len(ranked):
        ties(ranked, n_reported)
        # The first reading of the group the last reported one is in.
        first = ranked[ranked[n_reported - 1]["rank"] - 1]
        if not tied(first, bootstrapped(ranked[n_reported])):
            break
        n_reported += 1
    groups = ties(ranked, n_reported)
    for name in COMPARED:
        first = next((r for r in ranked if r["within"][name]), None)
        if first is not None and not np.isfinite(first["distance_spread"]):
            bootstrapped(first)
    precision = curve_precision(curve_records)
    verdict = verdicts(ranked)
    top = headline(ranked, verdict, run)
    choices = choice_effects(ranked, sources, mu_s)
    described = dict(settings) | {"n_mu": n_mu, "mu_s": mu_s}
    summary = {
        "headline": top,
        "verdicts": verdict,
        "ties": [
            {
                "rank": g[0]["rank"],
                "readings": [r["name"] for r in g],
                "distance": [r["distance"] for r in g],
                "distance_spread": [r["distance_spread"] for r in g],
            }
            for g in groups
            if len(g) > 1
        ],
        "choices": choices,
        "settings": described,
        "paper": {n: {"value": laws.PAPER_CONSTANTS[n], "rounding": ROUNDING[n]} for n in COMPARED},
        "precision": precision,
        "top": [_public(r) for r in ranked[:n_reported]],
    }
    return {
        "ranked": ranked,
        "verdicts": verdict,
        "headline": top,
        "choices": choices,
        "n_reported": n_reported,
        "summary": summary,
        "settings": described,
        "precision": precision,
        "groups": groups,
    }
