"""Scan summaries: the fitted constants along a run's axes, and the paper's claims a scan can test.

A run (:mod:`stickslip.simulation.grid`) with several curves is a scan. Its summary holds

* the primary estimate and 95 % interval of every constant of every curve
  (:func:`constants_table`), and how each moves along each scan axis
  (:func:`axis_trends`);
* along ``mu`` and ``tau``: the exact scaling check (:func:`mu_scaling`).
  V'/(mu tau) and theta'/(mu tau)^2 depend on neither, so alpha, beta and
  the free-yield T'_Y stay, c1 and k scale as mu tau and c2 as
  (mu tau)^(2 - beta);
* for truncated forces: the yield stress (:func:`yield_check`), the measured
  largest T' without any sliding against the cut-off's prediction;
* near T' = 1: the Coulomb limit (:func:`coulomb_limit_checks`),
  <V'>(1 - T') -> mu tau sigma^2 / 2.

Everything is in the paper's reduced units (dimensionless, units "1").

Every check of a scan comes with its section of the report
(:func:`stickslip.reports.summary.summary_document`), one pair per check.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import xarray as xr
from scipy import special

from ...model import asymptotics, laws
from ...model.constants import CONSTANTS, REPORTED, TWO_MINUS_BETA
from ...parallel import map_ordered
from ...products.datasets import curve_dims
from ..comparison.paper import navier_meaning
from ..fitting import product as fits_product
from ..fitting.curves import curve_data, curve_distribution, curve_label, curve_parameters, curve_selections

#: Power of mu tau by which each summarised constant scales (:data:`TWO_MINUS_BETA`:
#: (mu tau)^(2 - beta) with the curve's own beta).
MU_SCALING = {name: CONSTANTS[name].mu_power for name in REPORTED if CONSTANTS[name].mu_power is not None}

#: T' range, as 1 - T' <= COULOMB_WINDOW, of the line extrapolated to T' = 1.
COULOMB_WINDOW = 0.05

#: A point counts as "should slide" when the expected number of force nodes
#: able to start a slide is at least this (the chance of none is e^-10).
MIN_EXPECTED_TRIGGERS = 10.0

_LEVEL = 0.95

#: Largest relative spread of a mu-scaled constant for the scaling to hold.
#: On common forces V'/mu does not depend on mu exactly, so the scaled
#: constants differ only by the fits' convergence (about 1e-9 measured);
#: overlapping 95 % intervals would be a far weaker test.
MU_SCALING_TOLERANCE = 1e-6


def _combinations(ds, dims: list[str]) -> list[dict]:
    """Every combination of the coordinate values of ``dims`` ([{}] when there are none)."""
    return [dict(zip(dims, combo)) for combo in itertools.product(*(ds[d].values.tolist() for d in dims))]


def selection_label(selection: dict) -> str:
    """The label of a curve in a summary: :func:`stickslip.analysis.fitting.curves.curve_label`, "all" for a run of one curve."""
    return curve_label(selection) or "all"


# -- constants along the scan ---------------------------------------------------


def _over_curves(function, fits: xr.Dataset, selections: list[dict], workers: int) -> list:
    """``[function(curve_fit(fits, s), s) for s in selections]``, the curves shared among ``workers`` processes.

    Each process gets the fits once and a contiguous share of the curves
    (:func:`stickslip.parallel.map_ordered`): the same code on the same
    inputs, so the results are those of one process, in order.
    """
    workers = max(1, min(int(workers), len(selections)))
    size = math.ceil(len(selections) / workers) if selections else 1
    shares = [(function, fits, selections[i : i + size]) for i in range(0, len(selections), size)]
    return [entry for share in map_ordered(_curves_of_share, shares, workers) for entry in share]


def _curves_of_share(task) -> list:
    function, fits, selections = task
    return [function(fits_product.curve_fit(fits, selection), selection) for selection in selections]


def _table_row(fit: xr.Dataset, selection: dict) -> np.ndarray:
    """One curve's estimates and interval bounds, (3, len(REPORTED)), in the order of :func:`constants_table`'s arrays."""
    return np.array(
        [[fits_product.estimate_of(fit, name, key=key) for name in REPORTED] for key in _TABLE_KEYS], dtype=float
    )


_TABLE_KEYS = ("estimate", "ci_low", "ci_high")


def constants_table(ds: xr.Dataset, fits: xr.Dataset, *, workers: int = 1) -> xr.Dataset:
    """Primary estimate and 95 % interval of every constant, on the run's curve dimensions.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset (:func:`stickslip.products.datasets.combine_points`).
    fits : xarray.Dataset
        The run's fits (:func:`stickslip.analysis.fitting.product.run_fit_dataset`, fits.nc).
    workers : int
        Processes to read the curves' fits in (the same table whatever their number).

    Returns
    -------
    xarray.Dataset
        Dims (curve dimensions of ``ds`` in its order, ``constant``);
        variables ``estimate``, ``ci_low``, ``ci_high`` (dimensionless, NaN
        where a fit failed); the curve coordinates with their attributes, and
        ``distribution_variance`` when ``distribution`` is a dimension.
    """
    dims = curve_dims(ds)
    index = {d: {v: i for i, v in enumerate(ds[d].values.tolist())} for d in dims}
    shape = [ds.sizes[d] for d in dims] + [len(REPORTED)]
    arrays = {k: np.full(shape, np.nan) for k in _TABLE_KEYS}
    selections = curve_selections(ds)
    for selection, row in zip(selections, _over_curves(_table_row, fits, selections, workers), strict=True):
        where = tuple(index[d][selection[d]] for d in dims)
        for array, values in zip(arrays.values(), row, strict=True):
            array[where] = values
    first = fits_product.curve_fit(fits, curve_selections(ds)[0])
    conventions = {name: str(first["primary_convention"].sel(constant=name).values) for name in REPORTED}
    long_names = {
        "estimate": "primary point estimate of the constant",
        "ci_low": "lower bound of the 95 % replica-bootstrap interval",
        "ci_high": "upper bound of the 95 % replica-bootstrap interval",
    }
    all_dims = [*dims, "constant"]
    coords = {d: (d, ds[d].values, dict(ds[d].attrs)) for d in dims}
    coords["constant"] = ("constant", np.array(REPORTED), {"long_name": "fitted constant"})
    if "distribution" in dims:
        coords["distribution_variance"] = (
            "distribution",
            ds["distribution_variance"].values,
            dict(ds["distribution_variance"].attrs),
        )
    return xr.Dataset(
        {k: (all_dims, v, {"long_name": long_names[k], "units": "1"}) for k, v in arrays.items()},
        coords=coords,
        attrs={
            "title": f"fitted constants along the scan {ds.attrs.get('run', '')!r}",
            "run": ds.attrs.get("run", ""),
            "conventions": json.dumps(conventions),
        },
    )


def _spread(estimate, low, high) -> dict:
    """Range of estimates and whether all their intervals share a value."""
    ok = np.isfinite(estimate)
    if not ok.any():
        return {"min": math.nan, "max": math.nan, "relative_spread": math.nan, "intervals_overlap": None, "n": 0}
    e = estimate[ok]
    lo, hi = low[ok], high[ok]
    # A failed fit leaves nothing to compare: no verdict rather than one from the survivors.
    complete = ok.all() and np.all(np.isfinite(lo) & np.isfinite(hi))
    overlap = bool(np.max(lo) <= np.min(hi)) if complete else None
    mean = float(np.mean(e))
    return {
        "min": float(e.min()),
        "max": float(e.max()),
        "relative_spread": float((e.max() - e.min()) / abs(mean)) if mean != 0 else math.nan,
        "intervals_overlap": overlap,
        "n": int(ok.sum()),
    }


def axis_trends(table: xr.Dataset) -> list[dict]:
    """How each constant moves along each scan axis, the other axes held.

    Parameters
    ----------
    table : xarray.Dataset
        :func:`constants_table`.

    Returns
    -------
    list of dict
        One per (axis, values of the other axes, constant): ``axis``, ``at``
        (the other axes' values), ``constant``, ``values`` (estimates along
        the axis), ``min``, ``max``, ``relative_spread`` ((max - min)/|mean|),
        ``intervals_overlap`` (all 95 % intervals share a value: the constant
        is constant along the axis within its intervals; None if an interval
        is missing) and ``n`` (finite estimates).
    """
    dims = [d for d in table["estimate"].dims if d != "constant"]
    rows = []
    for axis in dims:
        others = [d for d in dims if d != axis]
        for at in _combinations(table, others):
            sub = table.sel(at)
            for name in REPORTED:
                one = sub.sel(constant=name).transpose(axis)
                estimate, low, high = (one[k].values for k in ("estimate", "ci_low", "ci_high"))
                rows.append(
                    {
                        "axis": axis,
                        "at": at,
                        "constant": name,
                        "values": estimate.tolist(),
                        **_spread(estimate, low, high),
                    }
                )
    return rows


# -- mu scaling -----------------------------------------------------------------


#: The scan axes of the exact scaling: V'/(mu tau) and theta'/(mu tau)^2 depend on neither.
SCALING_AXES = ("mu", "tau")


def _scaled_quantities(sub: xr.Dataset, product: np.ndarray) -> dict:
    """Per constant of one group of :func:`mu_scaling`: its estimates and intervals divided by (mu tau) to its power, and the prediction."""
    beta = sub["estimate"].sel(constant="beta").values
    quantities = {}
    for name, power in MU_SCALING.items():
        exponent = 2.0 - beta if power == TWO_MINUS_BETA else np.full(product.shape, float(power))
        factor = product**exponent
        estimate, low, high = (sub[k].sel(constant=name).values for k in ("estimate", "ci_low", "ci_high"))
        # The first curve moved to every other by the scaling (c2 with its beta).
        predicted = estimate[0] * (product / product[0]) ** exponent[0]
        with np.errstate(invalid="ignore"):
            inside = (low <= predicted) & (predicted <= high)
        quantities[name] = {
            "scaling": CONSTANTS[name].mu_scaling,
            "scaled": (estimate / factor).tolist(),
            "ci_low": (low / factor).tolist(),
            "ci_high": (high / factor).tolist(),
            "predicted": predicted.tolist(),
            "predicted_inside": [bool(x) for x in inside],
            **_spread(estimate / factor, low / factor, high / factor),
        }
    return quantities


def mu_scaling(table: xr.Dataset) -> dict | None:
    """Check the exact scaling of the constants with mu tau, along the scan's mu and tau axes.

    Substituting s = t'/tau in dV'/dt' = alpha mu (T' - P'(t')) gives
    dV'/ds = alpha mu tau (T' - P'(s)) with the force nodes at unit spacing
    in s: on the same forces V'(T'; mu, tau) = mu tau G(T') and
    theta' = (mu tau)^2 H(T'), for every force distribution. So alpha, beta
    and the free-yield T'_Y stay, c1 and k scale as mu tau, and c2 as
    (mu tau)^(2 - beta) (theta' = c2 V'^beta with both sides rescaled).

    Parameters
    ----------
    table : xarray.Dataset
        :func:`constants_table` of a run with ``mu`` or ``tau`` (or both)
        among its dimensions.

    Returns
    -------
    dict or None
        None without either dimension. Otherwise ``axes`` (those of
        :data:`SCALING_AXES` the scan varies) and ``groups``: one per
        combination of the other axes, with ``at``, per curve of the group
        its ``mu`` and ``tau`` (None for an axis the scan does not vary) and
        ``mu_tau`` (their product, each missing axis counting 1), and per
        constant the ``scaling`` power, the ``scaled`` estimates and
        intervals (each divided by (mu tau) to its power, c2 by
        (mu tau)^(2 - beta) with the curve's point estimate of beta, so c2's
        scaled interval leaves out beta's own uncertainty), their
        ``relative_spread`` and ``intervals_overlap``, the ``predicted``
        value at each curve (the group's first curve moved by the scaling),
        ``predicted_inside`` (within the curve's own 95 % interval, per
        curve) and ``holds`` (every scaled constant is finite at every curve
        and its relative spread is at most ``MU_SCALING_TOLERANCE``);
        ``holds`` of all groups; ``max_relative_spread`` over all.
    """
    dims = [d for d in table["estimate"].dims if d != "constant"]
    axes = [d for d in SCALING_AXES if d in dims]
    if not axes:
        return None
    others = [d for d in dims if d not in axes]
    groups = []
    for at in _combinations(table, others):
        sub = table.sel(at).stack(scaled_curve=axes).transpose("scaled_curve", "constant")
        values = {a: sub[a].values.astype(float) for a in axes}
        product = np.prod([values[a] for a in axes], axis=0)
        quantities = _scaled_quantities(sub, product)
        holds = all(
            q["n"] == product.size and q["relative_spread"] <= MU_SCALING_TOLERANCE for q in quantities.values()
        )
        groups.append(
            {
                "at": at,
                "mu": values["mu"].tolist() if "mu" in values else None,
                "tau": values["tau"].tolist() if "tau" in values else None,
                "mu_tau": product.tolist(),
                "quantities": quantities,
                "holds": holds,
            }
        )
    spreads = [q["relative_spread"] for g in groups for q in g["quantities"].values()]
    return {
        "axes": axes,
        "groups": groups,
        "holds": all(g["holds"] for g in groups),
        "max_relative_spread": float(np.nanmax(spreads)) if np.any(np.isfinite(spreads)) else math.nan,
    }


# -- yield stress from a cut-off ---------------------------------------------------


def yield_check(ds: xr.Dataset) -> list[dict]:
    """Measured against predicted yield T' for every curve of a run.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset (needs ``sliding_fraction`` and ``distribution_spec``).

    Returns
    -------
    list of dict
        One per curve: ``label``, ``selection``, ``fluctuating``, ``support``
        (of the node force, final units), ``predicted_yield``,
        ``measured_yield`` (largest T' of the grid at which no replica ever
        slid, i.e. V' = 0 exactly; None if it slid at every T'),
        ``first_sliding`` (smallest T' above it that slid; None if none),
        ``agrees`` (measured_yield <= predicted < first_sliding, with
        measured_yield = 0 when None), ``stuck_below_prediction`` (no
        sliding at any T' < predicted: the exact claim),
        ``expected_triggers`` (per T': nodes able to start a slide expected
        in the averaged intervals of all replicas), ``should_slide_but_stuck``
        (T' without sliding although at least MIN_EXPECTED_TRIGGERS such
        nodes were expected), ``verdict`` ("agrees"; "pseudo-yield (finite
        sample)" when the particle stayed stuck above the prediction only
        where hardly any node could start a slide; "disagrees"), ``T`` and
        ``stuck`` (per T').
    """
    rows = []
    for selection in curve_selections(ds):
        sub = curve_data(ds, selection)
        parameters = curve_parameters(ds, selection)
        distribution = curve_distribution(sub)
        fluctuating = parameters["fluctuating"]
        T = sub["T"].values.astype(float)
        stuck = np.all(sub["sliding_fraction"].values == 0, axis=1)
        expected = (
            asymptotics.trigger_probability(distribution, T, fluctuating)
            * parameters["intervals"]
            * sub.sizes["replica"]
        )
        predicted = asymptotics.predicted_yield(distribution, fluctuating)
        measured = float(T[stuck].max()) if stuck.any() else None
        above = T[~stuck & (T > (measured if measured is not None else -1.0))]
        first_sliding = float(above.min()) if above.size else None
        lower = 0.0 if measured is None else measured
        upper = math.inf if first_sliding is None else first_sliding
        agrees = lower <= predicted < upper
        below = T < predicted
        stuck_below = bool(np.all(stuck[below])) if below.any() else None  # nothing below to test
        should_slide = T[stuck & (expected >= MIN_EXPECTED_TRIGGERS)]
        if agrees:
            verdict = "agrees"
        elif stuck_below is not False and should_slide.size == 0:
            verdict = "pseudo-yield (finite sample)"
        else:
            verdict = "disagrees"
        rows.append(
            {
                "label": selection_label(selection),
                "selection": selection,
                "fluctuating": fluctuating,
                "support": [float(v) for v in distribution.support],
                "predicted_yield": predicted,
                "measured_yield": measured,
                "first_sliding": first_sliding,
                "agrees": bool(agrees),
                "verdict": verdict,
                "stuck_below_prediction": stuck_below,
                "should_slide_but_stuck": [float(t) for t in should_slide],
                "expected_triggers": expected.tolist(),
                "T": T.tolist(),
                "stuck": stuck.tolist(),
            }
        )
    return rows


# -- Coulomb limit ------------------------------------------------------------------


def _extrapolated_to_one(sub: xr.Dataset, gap: np.ndarray, window: float) -> dict:
    """<V'>(1 - T') of one curve extrapolated to T' = 1 by a line in 1 - T' per replica (:func:`coulomb_limit_checks`)."""
    near = gap <= window + 1e-12
    extrapolated = {
        "estimate": math.nan,
        "ci_low": math.nan,
        "ci_high": math.nan,
        "slope": math.nan,
        "n_points": int(near.sum()),
        "window": window,
    }
    if near.sum() >= 2:
        per_replica = sub["velocity_mean"].values[near] * gap[near, None]  # (T, replica)
        design = np.column_stack((np.ones(near.sum()), gap[near]))
        (intercepts, slopes), *_ = np.linalg.lstsq(design, per_replica, rcond=None)
        R = intercepts.size
        estimate = float(intercepts.mean())
        # Student's t quantile; scipy.special has it without the import of all of scipy.stats.
        half = float(special.stdtrit(R - 1, 0.5 + _LEVEL / 2) * intercepts.std(ddof=1) / math.sqrt(R))
        extrapolated.update(
            estimate=estimate, ci_low=estimate - half, ci_high=estimate + half, slope=float(slopes.mean())
        )
    return extrapolated


def coulomb_limit_checks(ds: xr.Dataset, window: float = COULOMB_WINDOW) -> list[dict]:
    """<V'>(1 - T') of every curve against its exact T' -> 1 limit.

    Besides the value at the largest T', the curve is extrapolated to T' = 1
    by a straight line in 1 - T' through the points with 1 - T' <= window
    (the leading correction to the limit is linear in 1 - T'). The line is
    fitted to each replica (a replica is a whole curve: its points share the
    forces), so the pooled intercept is the mean of the replicas' and its
    interval comes from their spread (Student t, 95 %).

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset (needs ``distribution_variance``).
    window : float
        Largest 1 - T' used by the extrapolation.

    Returns
    -------
    list of dict
        One per curve, with the keys :func:`stickslip.figures.scans.figure_coulomb_limit`
        takes (``label``, ``T``, ``V``, ``V_se``, ``limit``) and
        ``selection``, ``variance``, ``product`` and ``product_se``
        (<V'>(1 - T') per T'), ``T_max``, ``product_at_T_max``,
        ``product_se_at_T_max``, ``relative_deviation_at_T_max``
        ((product - limit)/limit), ``extrapolated`` (``estimate``,
        ``ci_low``, ``ci_high``, ``slope``, ``n_points``, ``window``; NaN with
        fewer than two points) and ``limit_inside_ci``.
    """
    out = []
    for selection in curve_selections(ds):
        sub = curve_data(ds, selection)
        parameters = curve_parameters(ds, selection)
        variance = float(sub["distribution_variance"])
        limit = laws.coulomb_limit(parameters["mu"], variance, parameters["tau"])
        T = sub["T"].values.astype(float)
        gap = 1.0 - T
        V = sub["velocity_mean_pooled"].values
        V_se = sub["velocity_mean_se"].values
        extrapolated = _extrapolated_to_one(sub, gap, window)
        last = int(np.argmax(T))
        out.append(
            {
                "label": selection_label(selection),
                "selection": selection,
                "T": T.tolist(),
                "V": V.tolist(),
                "V_se": V_se.tolist(),
                "limit": limit,
                "variance": variance,
                "product": (V * gap).tolist(),
                "product_se": (V_se * gap).tolist(),
                "T_max": float(T[last]),
                "product_at_T_max": float(V[last] * gap[last]),
                "product_se_at_T_max": float(V_se[last] * gap[last]),
                "relative_deviation_at_T_max": float((V[last] * gap[last] - limit) / limit),
                "extrapolated": extrapolated,
                "limit_inside_ci": (
                    bool(extrapolated["ci_low"] <= limit <= extrapolated["ci_high"])
                    if np.isfinite(extrapolated["ci_low"]) and np.isfinite(extrapolated["ci_high"])
                    else None  # too few points near T' = 1, or one replica: nothing tested
                ),
            }
        )
    return out


# -- the whole summary ------------------------------------------------------------------


def _curve_entry(fit: xr.Dataset, selection: dict) -> dict:
    """One curve's constants with their intervals, goodness of fit and Navier reading, as :func:`summarize` lists it."""
    return {
        "label": selection_label(selection),
        "selection": selection,
        "values": {name: {k: fits_product.estimate_of(fit, name, key=k) for k in _TABLE_KEYS} for name in REPORTED},
        "goodness": fits_product.goodness_from_dataset(fit),
        "navier": navier_meaning(fit),
    }


def summarize(ds: xr.Dataset, fits: dict, table: xr.Dataset, *, coulomb: bool, workers: int = 1) -> dict:
    """Everything the summary of a run reports, JSON-serialisable.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset.
    fits : xarray.Dataset
        The run's fits (:func:`stickslip.analysis.fitting.product.run_fit_dataset`, fits.nc).
    table : xarray.Dataset
        :func:`constants_table` of the run.
    coulomb : bool
        Include the Coulomb-limit comparison (config ``summary.coulomb_limit``).
    workers : int
        Processes to take the curves in (the same summary whatever their number).

    Returns
    -------
    dict
        ``run``, ``description``, ``curve_dims``, ``constants`` (names,
        primary conventions and, per curve, estimate and interval of each),
        ``trends`` (:func:`axis_trends`), ``mu_scaling`` (:func:`mu_scaling`
        or None), ``yield`` (:func:`yield_check`; None when no curve has a
        predicted yield or a T' without sliding) and ``coulomb_limit``
        (:func:`coulomb_limit_checks` or None).
    """
    curves = _over_curves(_curve_entry, fits, curve_selections(ds), workers)
    yields = yield_check(ds)
    if not any(r["predicted_yield"] > 0 or r["measured_yield"] is not None for r in yields):
        yields = None
    return {
        "run": ds.attrs.get("run", ""),
        "description": ds.attrs.get("description", ""),
        "curve_dims": curve_dims(ds),
        "constants": {
            "names": list(REPORTED),
            "conventions": json.loads(table.attrs["conventions"]),
            "curves": curves,
        },
        "trends": axis_trends(table),
        "mu_scaling": mu_scaling(table),
        "yield": yields,
        "coulomb_limit": coulomb_limit_checks(ds) if coulomb else None,
    }
