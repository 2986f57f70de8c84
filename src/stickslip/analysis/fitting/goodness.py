"""The goodness of fit of every convention, judged in the data space of its law."""

from __future__ import annotations

import math

import numpy as np

from ...model import laws
from .least_squares import CONVENTION_CONSTANTS, CONVENTIONS, finite_positive, range_mask

#: Law of each convention: the data space its goodness of fit is judged in.
LAW_OF_CONVENTION: dict[str, str] = {c: laws.law_of_convention(c).name for c in CONVENTIONS}


def law_prediction(convention: str, fit: dict, T, V):
    """What a fitted convention predicts for the quantity its law describes.

    Returns V'(T') for eq1 and the Navier laws, theta'(V') for eq2, as an
    ndarray of the shape of ``T``.
    """
    law = laws.LAWS[LAW_OF_CONVENTION[convention]]
    return law.predict(V if law.argument == "V" else T, fit)


def goodness_of_fit(convention: str, fit: dict, T, pooled: dict, T_range=None) -> dict:
    """chi^2/dof and relative deviations of a fit, judged in its law's data space.

    Every convention is judged the same way, whatever it minimised: eq1 and
    the Navier laws by (V'_model(T') - V')/V'_se, eq2 by
    (theta'_model(V') - theta')/theta'_se, on the points the fit could use
    (in ``T_range``, finite positive data and standard errors, and T' > T'_Y
    for the fixed-yield Navier law). The T' points of a curve share their
    forces (common random numbers), so their errors are positively
    correlated and chi^2 is not chi^2-distributed with dof degrees of
    freedom; chi^2/dof >> 1 still means the law misses the data by many
    standard errors.

    Parameters
    ----------
    convention : str
        A key of :data:`CONVENTIONS`.
    fit : dict
        The convention's fit (:func:`fit_eq1`, :func:`fit_eq2`, :func:`fit_navier`).
    T : array_like, shape (nT,)
    pooled : dict
        ``V``, ``V_se``, ``theta``, ``theta_se`` of shape (nT,)
        (:func:`stickslip.simulation.pooling.pooled_statistics`).
    T_range : (float or None, float or None), optional

    Returns
    -------
    dict
        ``law``, ``n_points``, ``n_parameters``, ``chi2``, ``dof``, ``chi2_dof``,
        ``max_abs_z`` (largest ``|residual|/SE``), ``max_relative_deviation`` and
        ``rms_relative_deviation`` (of model/data - 1); NaN where the fit failed.
    """
    law = LAW_OF_CONVENTION[convention]
    n_par = len(CONVENTION_CONSTANTS[convention])
    out = {
        "law": law,
        "n_points": 0,
        "n_parameters": n_par,
        "chi2": math.nan,
        "dof": 0,
        "chi2_dof": math.nan,
        "max_abs_z": math.nan,
        "max_relative_deviation": math.nan,
        "rms_relative_deviation": math.nan,
    }
    if not fit["success"]:
        return out
    T = np.asarray(T, dtype=float)
    V = np.asarray(pooled["V"], dtype=float)
    data, se = (pooled["theta"], pooled["theta_se"]) if law == "eq2" else (V, pooled["V_se"])
    data, se = np.asarray(data, dtype=float), np.asarray(se, dtype=float)
    mask = (
        range_mask(T, T_range)
        & np.isfinite(T)
        & (T > 0)
        & (T < 1)
        & finite_positive(V)
        & finite_positive(data)
        & finite_positive(se)
    )
    if convention == "navier-fixed-yield":
        mask &= T > fit["T_yield"]
    n = int(mask.sum())
    with np.errstate(all="ignore"):
        model = law_prediction(convention, fit, T[mask], V[mask])
        z = (model - data[mask]) / se[mask]
        relative = model / data[mask] - 1.0
    chi2 = float(np.sum(z**2))
    dof = n - n_par
    out.update(
        n_points=n,
        chi2=chi2,
        dof=int(dof),
        chi2_dof=chi2 / dof if dof > 0 else math.nan,
        max_abs_z=float(np.max(np.abs(z))) if n else math.nan,
        max_relative_deviation=float(np.max(np.abs(relative))) if n else math.nan,
        rms_relative_deviation=float(np.sqrt(np.mean(relative**2))) if n else math.nan,
    )
    return out
