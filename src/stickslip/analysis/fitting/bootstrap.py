"""Replica bootstrap of the wall-law fits, and every fit of a curve with its intervals.

All T' of one replica share the same random forces, so a replica is a whole
curve and its errors are correlated along T': :func:`bootstrap` resamples
whole replicas (columns), never single points, and :func:`fit_all` reports
each constant's point estimate (the fit to the replica-pooled data), its
percentile interval over the resamples and the goodness of fit of every
convention (:mod:`stickslip.analysis.fitting`).

Result of :func:`fit_all` (plain Python; missing values are ``float('nan')``,
which :func:`stickslip.storage.write_json` writes as ``null``: the pipeline's
products downstream read the NetCDF form, :func:`stickslip.analysis.fitting.product.curve_fit_dataset`, where
they stay NaN)::

    {
      "constants": {
        "alpha": {                          # one entry per constant
          "convention": "velocity-weighted",  # the primary convention
          "estimate": float, "ci_low": float, "ci_high": float,
          "boot_std": float, "n_points": int,
          "n_boot_ok": int, "n_boot_failed": int,
          "success": bool, "reason": str,
          "conventions": {                  # every convention fitting it
            "velocity-weighted": {same flat keys as above},
            "tangential-unweighted": {...},
          },
        },
        "c1": ..., "c2": ..., "beta": ..., "slip_length": ..., "T_yield": ...,
      },
      "fits": {convention: point-estimate dict of fit_eq1/fit_eq2/fit_navier},
      "minima": {"navier-free-yield": :func:`multimodality` dict},
      "goodness": {convention: :func:`~stickslip.analysis.fitting.goodness.goodness_of_fit` dict: chi2_dof, ...},
      "primary": {constant: convention},
      "conventions": {convention: one-line description},
      "settings": {"T_range": [lo, hi], "T_yield_fixed": ..., "n_boot": ...,
                   "seed": ..., "ci_level": 0.95, "n_T": ..., "n_replicas": ...},
      "pooled": {"T": [...], "V": [...], "V_se": [...], "theta": [...],
                 "theta_se": [...]},
    }

so ``result["constants"]["alpha"]["estimate"]`` is the primary estimate and
``result["constants"]["alpha"]["conventions"]`` holds all of them.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ...simulation.pooling import pooled_statistics
from .eq1_eq2 import fit_eq1, fit_eq2
from .goodness import goodness_of_fit
from .least_squares import (
    CI_LEVEL,
    CONVENTION_CONSTANTS,
    CONVENTIONS,
    EQ1_CONVENTIONS,
    EQ2_CONVENTIONS,
    PRIMARY_CONVENTION,
    failed_fit,
)
from .navier import fit_navier, navier_minima, navier_starts, nearest_minimum

#: Fewest successful bootstrap fits, as a fraction of those attempted, for an
#: interval: percentiles of the survivors of many failures would be biased.
MIN_BOOT_SUCCESS = 0.9

#: Conventions whose resamples always start from a global scan, never at the
#: point estimate: their objective has several local minima.
GLOBAL_START = ("navier-free-yield",)

_CI_PERCENTILES = (100 * (1 - CI_LEVEL) / 2, 100 * (1 + CI_LEVEL) / 2)


def _fit_one(convention, T, pooled, T_yield_fixed, T_range, start=None):
    if convention in EQ1_CONVENTIONS:
        return fit_eq1(T, pooled["V"], pooled["V_se"], convention, T_range=T_range, start=start)
    if convention in EQ2_CONVENTIONS:
        return fit_eq2(pooled["V"], pooled["theta"], pooled["theta_se"], convention, T=T, T_range=T_range, start=start)
    if convention == "navier-free-yield":
        return fit_navier(T, pooled["V"], pooled["V_se"], None, T_range=T_range, start=start)
    if convention == "navier-fixed-yield":
        if T_yield_fixed is None:
            out = failed_fit(convention, CONVENTION_CONSTANTS[convention], 0, len(T), "no fixed T_yield given")
            out.update(T_yield=math.nan, T_yield_fixed=True)
            return out
        return fit_navier(T, pooled["V"], pooled["V_se"], T_yield_fixed, T_range=T_range)
    raise ValueError(f"unknown convention {convention!r}; choose from {tuple(CONVENTIONS)}")


def _check_inputs(T, velocity_mean, velocity_square_mean):
    T = np.asarray(T, dtype=float)
    vm = np.asarray(velocity_mean, dtype=float)
    vsq = np.asarray(velocity_square_mean, dtype=float)
    if T.ndim != 1 or vm.ndim != 2 or vm.shape != vsq.shape or vm.shape[0] != T.size:
        raise ValueError(f"expected T (nT,) and velocity arrays (nT, R); got {T.shape}, {vm.shape}, {vsq.shape}")
    return T, vm, vsq


def _conventions(conventions):
    if conventions is None:
        return tuple(CONVENTIONS)
    conventions = tuple(conventions)
    for c in conventions:
        if c not in CONVENTIONS:
            raise ValueError(f"unknown convention {c!r}; choose from {tuple(CONVENTIONS)}")
    return conventions


def bootstrap(
    T,
    velocity_mean,
    velocity_square_mean,
    *,
    T_yield_fixed=None,
    T_range=None,
    n_boot=1000,
    seed=0,
    conventions=None,
    start=None,
):
    """Bootstrap the fits over replicas (whole curves resampled with replacement).

    Parameters
    ----------
    T : array_like, shape (nT,)
        Rescaled tangential forces T'.
    velocity_mean, velocity_square_mean : array_like, shape (nT, R)
        Per-replica <V'>_r and <V'^2>_r. Columns (replicas) are resampled,
        never single points, because the common random numbers make the
        errors of one replica correlated along T'.
    T_yield_fixed : float, optional
        T'_Y of ``"navier-fixed-yield"`` (None: that convention fails).
    T_range : (float or None, float or None), optional
        Inclusive T' bounds of the points used by every fit.
    n_boot : int
        Number of resamples B.
    seed : int
        Seed of the :func:`numpy.random.default_rng` generator drawing the
        replica indices.
    conventions : iterable of str, optional
        Subset of :data:`stickslip.analysis.fitting.least_squares.CONVENTIONS` (default all).
    start : dict, optional
        convention -> starting parameters (in the order of
        :data:`stickslip.analysis.fitting.least_squares.CONVENTION_CONSTANTS`), typically the point estimate; refits
        start there for speed. Missing -> each fit's default start. Ignored
        for ``"navier-free-yield"``: its objective has several local minima
        (:func:`stickslip.analysis.fitting.navier.navier_minima`), and a resample
        started at the point estimate stays in the point estimate's, so every
        resample starts from its own global scan of T'_Y.

    Returns
    -------
    dict
        ``estimates``: convention -> constant -> ndarray shape (B,) (NaN where
        the fit failed); ``n_failed``: convention -> int; ``n_boot``, ``seed``.
        Arrays, not JSON; :func:`fit_all` summarises them.
    """
    T, vm, vsq = _check_inputs(T, velocity_mean, velocity_square_mean)
    conventions = _conventions(conventions)
    start = {c: p for c, p in (start or {}).items() if c not in GLOBAL_START}
    R = vm.shape[1]
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, R, size=(n_boot, R))
    # all resamples pooled at once: arrays (nT, B, R) -> (nT, B)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        pooled = pooled_statistics(vm[:, idx], vsq[:, idx])
    estimates = {c: {k: np.full(n_boot, np.nan) for k in CONVENTION_CONSTANTS[c]} for c in conventions}
    n_failed = {c: 0 for c in conventions}
    # Each resample's own global start, all of them in one scan.
    scanned = {c: navier_starts(T, pooled["V"].T, pooled["V_se"].T, T_range) for c in GLOBAL_START if c in conventions}
    for b in range(n_boot):
        pb = {k: v[:, b] for k, v in pooled.items()}
        for c in conventions:
            fit = _fit_one(c, T, pb, T_yield_fixed, T_range, scanned[c][b] if c in scanned else start.get(c))
            if fit["success"]:
                for k in CONVENTION_CONSTANTS[c]:
                    estimates[c][k][b] = fit[k]
            else:
                n_failed[c] += 1
    return {"estimates": estimates, "n_failed": n_failed, "n_boot": int(n_boot), "seed": int(seed)}


def _summary(fit, name, boot, n_attempted):
    est = fit[name]
    entry = {
        "convention": fit["convention"],
        "estimate": float(est),
        "ci_low": math.nan,
        "ci_high": math.nan,
        "boot_std": math.nan,
        "n_points": int(fit["n_points"]),
        "n_boot_ok": 0,
        "n_boot_failed": 0,
        "success": bool(fit["success"]),
        "reason": fit["reason"],
    }
    if boot is not None:
        ok = boot[np.isfinite(boot)]
        entry["n_boot_ok"] = int(ok.size)
        entry["n_boot_failed"] = int(n_attempted - ok.size)
        if ok.size >= max(2, MIN_BOOT_SUCCESS * n_attempted):
            lo, hi = np.percentile(ok, _CI_PERCENTILES)
            entry.update(ci_low=float(lo), ci_high=float(hi), boot_std=float(ok.std(ddof=1)))
    return entry


def _constant_entries(fits: dict, boot: dict | None, conventions, n_boot: int) -> dict:
    """Per constant: the primary convention's summary, and every convention's under ``conventions``."""
    constants: dict[str, dict] = {}
    for name, primary in PRIMARY_CONVENTION.items():
        by_conv = {}
        for c in conventions:
            if name not in CONVENTION_CONSTANTS[c]:
                continue
            samples = None
            if boot is not None and c in boot["estimates"]:
                samples = boot["estimates"][c][name]
            by_conv[c] = _summary(fits[c], name, samples, n_boot)
        if not by_conv:
            continue
        head = primary if primary in by_conv else next(iter(by_conv))
        constants[name] = dict(by_conv[head])
        constants[name]["conventions"] = by_conv
    return constants


def _resample_the_fitted(T, vm, vsq, fits: dict, conventions, *, T_yield_fixed, T_range, n_boot: int, seed: int):
    """:func:`bootstrap` of the conventions whose point fit succeeded, each resample started at it; None without resamples."""
    to_boot = [c for c in conventions if fits[c]["success"]]
    if not (n_boot > 0 and vm.shape[1] > 1 and to_boot):
        return None
    start = {c: tuple(fits[c][k] for k in CONVENTION_CONSTANTS[c]) for c in to_boot}
    return bootstrap(
        T,
        vm,
        vsq,
        T_yield_fixed=T_yield_fixed,
        T_range=T_range,
        n_boot=n_boot,
        seed=seed,
        conventions=to_boot,
        start=start,
    )


def fit_all(
    T, velocity_mean, velocity_square_mean, *, T_yield_fixed, T_range=None, n_boot=1000, seed=0, conventions=None
):
    """All fits (point estimates on pooled data) with replica-bootstrap 95 % CIs.

    Parameters
    ----------
    T : array_like, shape (nT,)
        Rescaled tangential forces T', 0 < T' < 1.
    velocity_mean, velocity_square_mean : array_like, shape (nT, R)
        Per-replica time averages <V'>_r and <V'^2>_r (dimensionless).
    T_yield_fixed : float or None
        T'_Y of the ``"navier-fixed-yield"`` convention (the pipeline passes
        ``laws.JOP_MU_S / mu``). None: that convention is reported as failed.
    T_range : (float or None, float or None), optional
        Inclusive bounds (T_min, T_max) of the T' used by every fit
        (default all points).
    n_boot : int
        Bootstrap resamples B (0: no bootstrap, CIs NaN).
    seed : int
        Seed of the bootstrap generator.
    conventions : iterable of str, optional
        Subset of :data:`stickslip.analysis.fitting.least_squares.CONVENTIONS` to fit (default all); constants fitted
        by none of them are absent from the result.

    Returns
    -------
    dict
        See the module docstring: ``constants`` (primary entry per constant
        plus ``conventions`` sub-dict), ``fits``, ``primary``,
        ``conventions``, ``settings``, ``pooled``. CI = percentiles 2.5/97.5
        of the successful bootstrap estimates, ``boot_std`` their standard
        deviation (ddof=1); failed bootstrap fits are dropped and counted in
        ``n_boot_failed``. Conventions whose point fit fails are not
        bootstrapped.
    """
    T, vm, vsq = _check_inputs(T, velocity_mean, velocity_square_mean)
    conventions = _conventions(conventions)
    if T_range is not None:
        T_range = (None if T_range[0] is None else float(T_range[0]), None if T_range[1] is None else float(T_range[1]))
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        pooled = pooled_statistics(vm, vsq)
    fits = {c: _fit_one(c, T, pooled, T_yield_fixed, T_range) for c in conventions}

    R = vm.shape[1]
    boot = _resample_the_fitted(
        T, vm, vsq, fits, conventions, T_yield_fixed=T_yield_fixed, T_range=T_range, n_boot=n_boot, seed=seed
    )
    constants = _constant_entries(fits, boot, conventions, n_boot)
    minima = {
        c: multimodality(T, pooled, fits[c], None if boot is None else boot["estimates"].get(c), T_range)
        for c in GLOBAL_START
        if c in conventions and fits[c]["success"]
    }

    return {
        "constants": constants,
        "minima": minima,
        "fits": fits,
        "goodness": {c: goodness_of_fit(c, fits[c], T, pooled, T_range) for c in conventions},
        "primary": {k: v["convention"] for k, v in constants.items()},
        "conventions": {c: CONVENTIONS[c] for c in conventions},
        "settings": {
            "T_range": None if T_range is None else list(T_range),
            "T_yield_fixed": None if T_yield_fixed is None else float(T_yield_fixed),
            "n_boot": int(n_boot),
            "seed": int(seed),
            "ci_level": CI_LEVEL,
            "n_T": int(T.size),
            "n_replicas": int(R),
        },
        "pooled": {"T": T.tolist(), **{k: v.tolist() for k, v in pooled.items()}},
    }


def multimodality(T, pooled: dict, fit: dict, samples: dict | None, T_range=None) -> dict:
    """The local minima of the free-yield Navier fit, and how the bootstrap resamples share them.

    Parameters
    ----------
    T : ndarray, shape (nT,)
    pooled : dict
        The replica-pooled curve (``V``, ``V_se``).
    fit : dict
        Its point fit (:func:`stickslip.analysis.fitting.navier.fit_navier`).
    samples : dict or None
        The resamples' ``slip_length`` and ``T_yield`` (ndarray (B,), NaN
        where a refit failed); None without a bootstrap.
    T_range : (float or None, float or None), optional

    Returns
    -------
    dict
        ``minima``: per local minimum (:func:`stickslip.analysis.fitting.navier.navier_minima`,
        lowest chi^2 first) its ``slip_length``, ``T_yield``, ``chi2`` and
        the ``fraction`` of the successful resamples whose own fit is nearest
        to it in T'_Y (NaN without a bootstrap); ``estimate_minimum``: the
        index of the point estimate's; ``other_minimum_fraction``: the
        fraction of resamples in another minimum; ``multimodal``: that
        fraction reaches (1 - CI_LEVEL)/2, enough to move an end of the
        95 % percentile interval to another minimum (with one minimum, or no
        bootstrap, False).
    """
    minima = navier_minima(T, pooled["V"], pooled["V_se"], T_range=T_range)
    estimate = int(nearest_minimum(minima, fit["T_yield"]))
    fractions = np.full(len(minima), math.nan)
    other = math.nan
    if samples is not None and minima:
        index = nearest_minimum(minima, samples["T_yield"])
        ok = index >= 0
        if ok.any():
            fractions = np.bincount(index[ok], minlength=len(minima)) / ok.sum()
            other = float(1.0 - fractions[estimate])
    return {
        "minima": [
            {"slip_length": m["slip_length"], "T_yield": m["T_yield"], "chi2": m["chi2"], "fraction": float(f)}
            for m, f in zip(minima, fractions)
        ],
        "estimate_minimum": estimate,
        "other_minimum_fraction": other,
        "multimodal": bool(len(minima) > 1 and other >= (1 - CI_LEVEL) / 2),
    }
