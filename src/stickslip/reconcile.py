"""Reconciliation with the paper: which reading of its unstated method reproduces its constants.

The paper leaves several choices unstated. A *reading* fixes each of them:

* the simulation: the force normalisation (unit mean, or the density as
  written) and the integrator (exact, or forward Euler at a step), and any
  other axis of the run -- one curve of the run dataset per combination;
* the estimator of <V'> and theta' (time averages, values at the force
  nodes, averages over the sliding time; :data:`stickslip.statistics.ESTIMATORS`);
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
tie-breaker. Readings are ranked by best count (descending), then distance
(ascending). The *joint mu* is the mu of smallest distance over the whole
grid (the single mu that best matches all five constants jointly).

Intervals at another mu are the 95 % bootstrap intervals at the simulated mu
scaled like the estimate (for c2 with the point estimate of beta, for the
fixed-yield lambda/d by the ratio of the refitted estimates): exact for c1 and
the free-yield lambda/d, approximate for the other two.

Size: about 810 lines (wc -l): the matching along mu, the ranking, its dataset, CSV
and report all read the readings built here; the report's sections are small
functions of :mod:`stickslip.render` blocks.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import xarray as xr

from . import analysis, laws, render
from .constants import COMPARED, CONSTANTS, SYMBOLS, TWO_MINUS_BETA
from .forces import NORMALISATIONS
from .render import Bullets, Heading, Paragraph, Table, interval, number

ROUNDING = laws.PAPER_ROUNDING

#: The conventions of each law of the compared constants.
LAW_CONVENTIONS = {law: laws.LAWS[law].convention_names for law in laws.PAPER_LAWS}
_LAW_OF_CONSTANT = {name: CONSTANTS[name].law for name in COMPARED}
#: The compared constants that move with mu (c1, c2, lambda/d): a mu exists at which each equals the paper's.
SCALABLE = tuple(name for name in COMPARED if CONSTANTS[name].mu_power not in (0, None))


def mu_factor(power, ratio, beta):
    """The factor mu/mu0 to a constant's power (:attr:`stickslip.constants.Constant.mu_power`), per mu.

    ``ratio`` is mu/mu0 (array), ``beta`` the curve's beta (for mu^(2 - beta)).
    """
    if power == 0:
        return np.ones_like(ratio)
    if power == 1:
        return ratio
    if power == TWO_MINUS_BETA:
        return ratio ** (2.0 - beta)
    raise ValueError(f"no scaling with mu for power {power!r}")


#: Reading dimensions, in the order of a reading's name.
READING_DIMENSIONS = ("curve", "estimator", "T_grid", "window", "eq1", "eq2", "navier")

# Estimates this close to a rounding boundary count as on it (floating point).
_BOUNDARY = 1e-12


# --------------------------------------------------------------------------
# the fits of one curve under every estimator, grid and window
# --------------------------------------------------------------------------
def curve_fits(sub: xr.Dataset, parameters: dict, fit_settings: dict, settings: dict) -> list[dict]:
    """Every fit of one curve that the readings need.

    Parameters
    ----------
    sub : xarray.Dataset
        One curve of a run dataset (:func:`stickslip.analysis.curve_data`).
    parameters : dict
        Its parameters (:func:`stickslip.analysis.curve_parameters`).
    fit_settings : dict
        The run's ``fit`` section (mu_s, seed).
    settings : dict
        The run's ``reconcile`` section (estimators, windows, T_grids, bootstrap).

    Returns
    -------
    list of dict
        One per (estimator, T grid, window): those three, the fitted constants
        per convention (estimate, ci_low, ci_high), the goodness of fit per
        convention, and the pooled points of the grid (T, V, V_se) that the
        fixed-yield refit at other mu needs.
    """
    grids = {"all": [float(T) for T in sub["T"].values], **settings["T_grids"]}
    out = []
    for estimator in settings["estimators"]:
        for grid_name, T_values in grids.items():
            on_grid = sub.sel(T=list(T_values))
            pooled = analysis.curve_pooled(on_grid, estimator)
            for window in settings["windows"]:
                result = analysis.fit_curve(
                    on_grid,
                    parameters,
                    fit_settings,
                    estimator=estimator,
                    T_range=(float(window[0]), float(window[1])),
                    n_boot=settings["bootstrap"],
                )
                constants = {}
                for name in COMPARED:
                    for convention, entry in result["constants"][name]["conventions"].items():
                        constants.setdefault(convention, {})[name] = {
                            k: float(entry[k]) for k in ("estimate", "ci_low", "ci_high")
                        }
                out.append(
                    {
                        "estimator": estimator,
                        "T_grid": grid_name,
                        "window": [float(window[0]), float(window[1])],
                        "constants": constants,
                        "goodness": result["goodness"],
                        "T_yield_fixed": result["settings"]["T_yield_fixed"],
                        "T": on_grid["T"].values.tolist(),
                        "V": pooled["V"].tolist(),
                        "V_se": pooled["V_se"].tolist(),
                    }
                )
    return out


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
    """The five constants of one reading at each mu, with their scaled intervals.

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
        constant -> {"estimate", "ci_low", "ci_high"}: arrays of shape (n_mu,).
    """
    mu = np.asarray(mu, dtype=float)
    ratio = mu / mu0
    at = {name: record["constants"][conventions[_LAW_OF_CONSTANT[name]]][name] for name in COMPARED}
    beta = at["beta"]["estimate"]
    scale = {name: mu_factor(CONSTANTS[name].mu_power, ratio, beta) for name in COMPARED}
    refit = None
    if conventions["navier"] == "navier-fixed-yield":
        # T'_Y = mu_s/mu moves with mu: no power of mu, a refit.
        refit = fixed_yield_slip_length(record["T"], record["V"], record["V_se"], mu0, mu, mu_s, record["window"])
        with np.errstate(invalid="ignore", divide="ignore"):
            scale["slip_length"] = refit / at["slip_length"]["estimate"]
    out = {name: {k: at[name][k] * scale[name] for k in ("estimate", "ci_low", "ci_high")} for name in COMPARED}
    if refit is not None:
        # The refit exists wherever 2 points lie above T'_Y = mu_s/mu, also where
        # the fit at mu0 had too few (its interval is then unknown there).
        out["slip_length"]["estimate"] = refit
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
    """Readings sorted by best count (descending), then distance (ascending), with ``rank`` 1, 2, ..."""
    ordered = sorted(readings, key=lambda r: (-r["count"], r["distance"], r["name"]))
    for position, reading in enumerate(ordered, start=1):
        reading["rank"] = position
    return ordered


# --------------------------------------------------------------------------
# all readings of a run
# --------------------------------------------------------------------------
def curve_name(spec: dict, parameters: dict, selection: dict) -> str:
    """A curve's reading of the simulation: its normalisation, integrator and any other varying axis.

    Parameters
    ----------
    spec : dict
        The curve's canonical distribution spec.
    parameters : dict
        Its parameters (:func:`stickslip.analysis.curve_parameters`).
    selection : dict
        Its coordinates on the run's curve dimensions.
    """
    parts = [spec.get("normalisation", NORMALISATIONS[0]), parameters["integrator"]]
    parts += [f"{k}={v}" for k, v in selection.items() if k not in ("distribution", "integrator")]
    return ", ".join(parts)


def run_curve(ds: xr.Dataset, index: int, fit_settings: dict, settings: dict) -> dict:
    """The fits of curve ``index`` of a run (in :func:`stickslip.analysis.curve_selections` order), JSON-ready."""
    selection = analysis.curve_selections(ds)[index]
    sub = analysis.curve_data(ds, selection)
    parameters = analysis.curve_parameters(ds, selection)
    spec = json.loads(str(sub["distribution_spec"].values))
    return {
        "name": curve_name(spec, parameters, selection),
        "selection": selection,
        "parameters": parameters,
        "fits": curve_fits(sub, parameters, fit_settings, settings),
    }


def readings(curve_records: list[dict], mu_s: float, mu_range, n_mu: int = 2001) -> tuple[list[dict], np.ndarray]:
    """Every reading of a run, matched along mu, ranked.

    Parameters
    ----------
    curve_records : list of dict
        One per curve: ``name`` (:func:`curve_name`), ``parameters`` (mu
        among them) and ``fits`` (:func:`curve_fits`).
    mu_s : float
        mu_s of mu(I), for the fixed-yield Navier law.
    mu_range : (float, float)
        The mu searched, log-spaced with ``n_mu`` values.

    Returns
    -------
    (list of dict, ndarray)
        The ranked readings and the mu grid. Each reading holds its
        dimensions, ``name``, the constants at the simulated mu
        (``at_simulated_mu``) and at its best mu (``at_best_mu``), the
        individual mu that matches each scalable constant
        (``mu_matching``), the match (:func:`best_match`), and the goodness
        of its three fits.
    """
    mu = np.geomspace(float(mu_range[0]), float(mu_range[1]), n_mu)
    out = []
    for curve in curve_records:
        mu0 = float(curve["parameters"]["mu"])
        for record in curve["fits"]:
            for eq1, eq2, navier in itertools.product(*LAW_CONVENTIONS.values()):
                conventions = {"eq1": eq1, "eq2": eq2, "navier": navier}
                along = constants_along_mu(record, conventions, mu0, mu, mu_s)
                found = best_match({k: v["estimate"] for k, v in along.items()}, mu)
                i = found.pop("index")
                at_mu0 = {name: record["constants"][conventions[_LAW_OF_CONSTANT[name]]][name] for name in COMPARED}
                window = f"[{record['window'][0]:g}, {record['window'][1]:g}]"
                reading = {
                    "curve": curve["name"],
                    "estimator": record["estimator"],
                    "T_grid": record["T_grid"],
                    "window": window,
                    **conventions,
                    "mu_simulated": mu0,
                    "at_simulated_mu": at_mu0,
                    "at_best_mu": {n: {k: float(v[k][i]) for k in v} for n, v in along.items()},
                    "mu_matching": _mu_matching(along, mu),
                    "goodness": {law: record["goodness"][c]["chi2_dof"] for law, c in conventions.items()},
                    **found,
                }
                reading["name"] = " | ".join(str(reading[d]) for d in READING_DIMENSIONS)
                out.append(reading)
    return rank(out), mu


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
        if none)}.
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
        out[name] = {"n": len(hits), "of": len(ranked), "by": by, "best": hits[0]["name"] if hits else None}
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
        },
        "unexplained": unexplained,
    }


# --------------------------------------------------------------------------
# products
# --------------------------------------------------------------------------
def readings_dataset(ranked: list[dict], attrs: dict) -> xr.Dataset:
    """The ranked readings on one dimension ``reading`` (rank order), self-describing."""
    n = len(ranked)
    coords = {"reading": ("reading", np.arange(1, n + 1), {"long_name": "rank of the reading", "units": "1"})}
    for d in READING_DIMENSIONS:
        coords[d] = ("reading", np.array([str(r[d]) for r in ranked]), {"long_name": f"reading: {d}"})
    data = {}
    one = {"units": "1"}
    for name in COMPARED:
        for where, key in (("simulated", "at_simulated_mu"), ("best", "at_best_mu")):
            for k in ("estimate", "ci_low", "ci_high"):
                data[f"{name}_{k}_{where}_mu"] = (
                    "reading",
                    np.array([r[key][name][k] for r in ranked]),
                    {"long_name": f"{name} {k.replace('_', ' ')} at the {where} mu", **one},
                )
        data[f"{name}_rounds_to_paper"] = (
            "reading",
            np.array([r["within"][name] for r in ranked], dtype=np.int8),
            {"long_name": f"1 if {name} rounds to the paper's value at the best mu", **one},
        )
    for name in SCALABLE:
        data[f"mu_matching_{name}"] = (
            "reading",
            np.array([r["mu_matching"][name] for r in ranked]),
            {"long_name": f"mu at which {name} equals the paper's value", **one},
        )
    for law in LAW_CONVENTIONS:
        data[f"chi2_dof_{law}"] = (
            "reading",
            np.array([r["goodness"][law] for r in ranked]),
            {"long_name": f"chi^2/dof of the reading's {law} fit", **one},
        )
    data["count"] = (
        "reading",
        np.array([r["count"] for r in ranked]),
        {"long_name": "constants rounding to the paper's values at the best mu", **one},
    )
    data["distance"] = (
        "reading",
        np.array([r["distance"] for r in ranked]),
        {"long_name": "distance to the paper at the best mu, in rounding units", **one},
    )
    data["best_mu"] = (
        "reading",
        np.array([r["mu"] for r in ranked]),
        {"long_name": "best mu (largest count, then smallest distance)", **one},
    )
    data["mu_range_low"] = (
        "reading",
        np.array([r["mu_ranges"][0][0] for r in ranked]),
        {"long_name": "lowest mu reaching the best count", **one},
    )
    data["mu_range_high"] = (
        "reading",
        np.array([r["mu_ranges"][-1][1] for r in ranked]),
        {"long_name": "highest mu reaching the best count", **one},
    )
    data["joint_mu"] = (
        "reading",
        np.array([r["joint_mu"] for r in ranked]),
        {"long_name": "mu of smallest distance to the paper", **one},
    )
    data["joint_distance"] = (
        "reading",
        np.array([r["joint_distance"] for r in ranked]),
        {"long_name": "distance to the paper at the joint mu, in rounding units", **one},
    )
    data["mu_simulated"] = (
        "reading",
        np.array([r["mu_simulated"] for r in ranked]),
        {"long_name": "friction coefficient of the simulation", **one},
    )
    return xr.Dataset(
        data, coords=coords, attrs={"title": "Readings of the paper's method ranked against its constants", **attrs}
    )


def readings_csv(ranked: list[dict]) -> str:
    """Every reading as one CSV row (rank order)."""
    header = ["rank", *READING_DIMENSIONS, "count", "distance", "best_mu", "mu_ranges", "joint_mu", "joint_distance"]
    header += [f"{n}_{k}" for n in COMPARED for k in ("best_mu", "ci_low", "ci_high", "simulated_mu")]
    header += [f"chi2_dof_{law}" for law in LAW_CONVENTIONS]
    rows = [",".join(header)]
    for r in ranked:
        cells = [
            r["rank"],
            *(f'"{r[d]}"' for d in READING_DIMENSIONS),
            r["count"],
            f"{r['distance']:.6g}",
            f"{r['mu']:.6g}",
            '"' + " ".join(f"[{a:.4g}, {b:.4g}]" for a, b in r["mu_ranges"]) + '"',
            f"{r['joint_mu']:.6g}",
            f"{r['joint_distance']:.6g}",
        ]
        for n in COMPARED:
            best, sim = r["at_best_mu"][n], r["at_simulated_mu"][n]
            cells += [
                f"{best['estimate']:.6g}",
                f"{best['ci_low']:.6g}",
                f"{best['ci_high']:.6g}",
                f"{sim['estimate']:.6g}",
            ]
        cells += [f"{r['goodness'][law]:.6g}" for law in LAW_CONVENTIONS]
        rows.append(",".join(str(c) for c in cells))
    return "\n".join(rows) + "\n"


def _interval(entry: dict, digits: int = 3) -> str:
    return interval(entry["estimate"], entry["ci_low"], entry["ci_high"], digits)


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


def _ranking_text(top: dict, settings: dict) -> list:
    paper = ", ".join(f"{SYMBOLS[n]} {laws.PAPER_CONSTANTS[n]:g} (±{ROUNDING[n]:g})" for n in COMPARED)
    return [
        Heading("Reconciliation with the paper: which reading of its method reproduces its constants", 1),
        Paragraph(
            f"{top['n_readings']} readings: {top['dimensions']}. The paper's values and their rounding: {paper}."
        ),
        Heading("How the ranking is computed"),
        Paragraph(
            "A constant rounds to the paper's value when |x − p| ≤ h, h half a unit of the last digit the paper prints. "
            f"V'/μ does not depend on μ, so each reading's constants are known at every μ from one simulation: "
            f"{SYMBOLS['alpha']} and {SYMBOLS['beta']} do not depend on μ, {SYMBOLS['c1']} and {SYMBOLS['slip_length']} "
            f"(T'_Y fitted) scale as μ, {SYMBOLS['c2']} as μ^(2−{SYMBOLS['beta']}), and the fixed-yield "
            f"{SYMBOLS['slip_length']} (T'_Y = μs/μ) is refitted in closed form at each μ. For each reading, on "
            f"{settings['n_mu']} log-spaced μ in [{settings['mu_range'][0]:g}, {settings['mu_range'][1]:g}]: "
            "**count** = how many of the five estimates round to the paper's values; **distance** = "
            "√(Σ ((x − p)/h)²) in those rounding units. The best count is the largest count over μ, the **μ range** "
            "where it is reached, the **best μ** the one of smallest distance within it (the distance there breaks ties). "
            "Readings are ranked by count, then distance. The **joint μ** minimises the distance over all μ. "
            f"Intervals (95 %, replica bootstrap) are scaled to the best μ like the estimate (exact for {SYMBOLS['c1']} "
            f"and the free-yield {SYMBOLS['slip_length']}, approximate for {SYMBOLS['c2']} and the fixed-yield "
            f"{SYMBOLS['slip_length']})."
        ),
    ]


def _ranked_table(ranked: list[dict], top: dict, top_n: int) -> list:
    rows = []
    for r in ranked[:top_n]:
        ranges = " ∪ ".join(f"[{number(a, 3)}, {number(b, 3)}]" for a, b in r["mu_ranges"])
        values = [
            ("**" if r["within"][n] else "") + _interval(r["at_best_mu"][n]) + ("**" if r["within"][n] else "")
            for n in COMPARED
        ]
        rows.append(
            [
                str(r["rank"]),
                r["curve"],
                r["estimator"],
                r["T_grid"],
                r["window"],
                r["eq1"],
                r["eq2"],
                r["navier"],
                str(r["count"]),
                number(r["distance"], 3),
                number(r["mu"], 3),
                ranges,
                number(r["joint_mu"], 3),
                *values,
            ]
        )
    return [
        Heading("Best readings"),
        Paragraph(f"Best: **{top['best']['name']}** — {top['best']['matched']}. Unexplained: {top['unexplained']}"),
        Table(
            [
                "rank",
                "curve",
                "estimator",
                "T' grid",
                "window",
                "eq1",
                "eq2",
                "Navier",
                "count",
                "distance",
                "best μ",
                "μ range",
                "joint μ",
                *(SYMBOLS[n] for n in COMPARED),
            ],
            rows,
        ),
        Paragraph(
            f"Constants at the best μ with 95 % intervals; **bold**: rounds to the paper's value. All {len(ranked)} "
            "readings: `reconcile.csv`, `reconcile.nc`."
        ),
    ]


def _verdict_section(verdict: dict) -> list:
    items = []
    for name in COMPARED:
        v = verdict[name]
        if v["n"] == 0:
            items.append(f"**{SYMBOLS[name]}**: **no reading reproduces it** (of {v['of']}).")
            continue
        shares = [
            f"{dimension}: " + ", ".join(f"{value} {100 * share:.0f} %" for value, share in by.items())
            for dimension, by in v["by"].items()
            if len(by) > 1
        ]
        items.append(
            (
                f"**{SYMBOLS[name]}**: reproduced by {v['n']} of {v['of']} readings; the best-ranked is {v['best']}.",
                shares,
            )
        )
    return [
        Heading("Per constant: which readings reproduce it"),
        Paragraph(
            "A reading reproduces a constant when, at the reading's best μ, the estimate rounds to the paper's "
            "value. The fractions say, for each choice, which share of the readings making it reproduce the "
            "constant."
        ),
        Bullets(items),
    ]


def _precision_section(precision: dict | None) -> list:
    if not precision:
        return []
    return [
        Heading("Precision"),
        Paragraph("Largest relative standard error of ⟨V'⟩ over the whole T' grid, per curve and estimator:"),
        Bullets(
            [
                f"{name}: "
                + ", ".join(f"{e} {100 * p['max_relative_se']:.2g} % (T' = {p['at_T']:g})" for e, p in by.items())
                for name, by in precision.items()
            ]
        ),
    ]


def reconcile_document(
    ranked: list[dict], verdict: dict, top: dict, settings: dict, precision: dict | None = None, top_n: int = 25
) -> list:
    """The reconciliation as a document of :mod:`stickslip.render`: how it is computed, the ranked table, the verdicts."""
    return [
        *_ranking_text(top, settings),
        *_ranked_table(ranked, top, top_n),
        *_verdict_section(verdict),
        *_precision_section(precision),
    ]


def reconcile_markdown(
    ranked: list[dict], verdict: dict, top: dict, settings: dict, precision: dict | None = None, top_n: int = 25
) -> str:
    """The reconciliation as a Markdown document (:func:`reconcile_document`)."""
    return render.markdown(reconcile_document(ranked, verdict, top, settings, precision, top_n))


def _nan_for_null(value):
    """The fits of a curve file with JSON's null (a failed fit's NaN) back as NaN."""
    if value is None:
        return math.nan
    if isinstance(value, dict):
        return {k: _nan_for_null(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_nan_for_null(v) for v in value]
    return value


def reconcile_run(curve_records: list[dict], fit_settings: dict, settings: dict, *, run: str, n_mu: int = 2001) -> dict:
    """Everything the reconcile rule writes, from the per-curve fits (:func:`run_curve`).

    Returns
    -------
    dict
        ``ranked`` (the readings), ``verdicts``, ``headline``, ``summary``
        (JSON-ready: headline, verdicts, settings, the top readings),
        ``markdown``, ``csv`` and ``dataset``.
    """
    mu_s = analysis.mu_s_of(fit_settings)
    # The curve records come from JSON files (reconcile_curve), where a failed fit's NaN is null.
    curve_records = [curve | {"fits": _nan_for_null(curve["fits"])} for curve in curve_records]
    ranked, _ = readings(curve_records, mu_s, settings["mu_range"], n_mu)
    precision = curve_precision(curve_records)
    verdict = verdicts(ranked)
    top = headline(ranked, verdict, run)
    described = dict(settings) | {"n_mu": n_mu, "mu_s": mu_s}
    summary = {
        "headline": top,
        "verdicts": verdict,
        "settings": described,
        "paper": {n: {"value": laws.PAPER_CONSTANTS[n], "rounding": ROUNDING[n]} for n in COMPARED},
        "precision": precision,
        "top": ranked[:50],
    }
    attrs = {"run": run, "settings": json.dumps(described, sort_keys=True)}
    return {
        "ranked": ranked,
        "verdicts": verdict,
        "headline": top,
        "summary": summary,
        "markdown": reconcile_markdown(ranked, verdict, top, described, precision),
        "csv": readings_csv(ranked),
        "dataset": readings_dataset(ranked, attrs),
    }
