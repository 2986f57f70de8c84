"""The shared piece of every least-squares fit of a wall law: the conventions, the point selection, the record of a fit or of its failure, and the Levenberg-Marquardt driver.

Every fit (eq1 and eq2 in :mod:`.eq1_eq2`, the Navier law in :mod:`.navier`,
the limits law in :mod:`.limits_law`) runs through :func:`run_levenberg_marquardt`
and records its result with :func:`fit_record` or :func:`failed_fit`; how the
fits are made and judged is in the guide's fitting page (``docs/guide/fitting.md``).
"""

from __future__ import annotations

import math

import numpy as np

from ...model import laws
from ...model.constants import CONSTANTS

#: Convention name -> one-line description (residual space and weights), for
#: the paper's laws (:data:`stickslip.model.laws.PAPER_LAWS`), in their order.
CONVENTIONS: dict[str, str] = {c.name: c.description for law in laws.PAPER_LAWS for c in laws.LAWS[law].conventions}

#: Constants fitted by each convention, in the order of their parameters.
CONVENTION_CONSTANTS: dict[str, tuple[str, ...]] = {
    c.name: c.constants for law in laws.PAPER_LAWS for c in laws.LAWS[law].conventions
}

#: Constant -> convention whose value is reported as the primary estimate.
PRIMARY_CONVENTION: dict[str, str] = {
    name: c.primary_convention for name, c in CONSTANTS.items() if c.primary_convention in CONVENTIONS
}

#: Constant -> long name, for reports and :func:`stickslip.analysis.fitting.product.curve_fit_dataset`.
CONSTANT_LONG_NAMES: dict[str, str] = {name: c.long_name for name, c in CONSTANTS.items()}

CI_LEVEL = 0.95

EQ1_CONVENTIONS = laws.LAWS["eq1"].convention_names
EQ2_CONVENTIONS = laws.LAWS["eq2"].convention_names

# Residuals that overflow while the optimiser explores far from the data are
# replaced by a large finite penalty: MINPACK cannot recover from inf/nan.
_PENALTY = 1e10


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------
def range_mask(T, T_range):
    """Where T' lies in ``T_range`` (``(lo, hi)``, either end None for open; None: everywhere), as a bool array of T's shape."""
    T = np.asarray(T, dtype=float)
    if T_range is None:
        return np.ones(T.shape, dtype=bool)
    lo, hi = T_range
    mask = np.ones(T.shape, dtype=bool)
    if lo is not None:
        mask &= T >= lo
    if hi is not None:
        mask &= T <= hi
    return mask


def finite_positive(x):
    x = np.asarray(x, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.isfinite(x) & (x > 0)


def velocity_points(T, V, V_se, T_range):
    """Points a fit weighted in V' space can use: in range, 0 < T' < 1, finite V' > 0 and SE > 0."""
    return range_mask(T, T_range) & np.isfinite(T) & (T > 0) & (T < 1) & finite_positive(V) & finite_positive(V_se)


def failed_fit(convention, names, n_points, n_input, reason):
    """The record of a fit that could not be made: NaN for every parameter in ``names``, ``success`` False, the ``reason``."""
    out = {"convention": convention}
    out.update({name: math.nan for name in names})
    out.update(
        n_points=int(n_points),
        n_input=int(n_input),
        chi2=math.nan,
        dof=int(n_points - len(names)),
        success=False,
        reason=reason,
    )
    return out


def too_few_points(convention, names, n_points, n_input):
    return failed_fit(convention, names, n_points, n_input, f"only {n_points} usable points")


def required_standard_errors(se, fit: str, name: str):
    """The standard errors a weighted fit needs, as an array; a clear error without them."""
    if se is None:
        raise ValueError(f"{fit} fit needs {name}")
    return np.asarray(se, dtype=float)


def fit_record(convention, values, n_points, n_input, chi2):
    out = {"convention": convention}
    out.update({k: float(v) for k, v in values.items()})
    out.update(
        n_points=int(n_points),
        n_input=int(n_input),
        chi2=float(chi2),
        dof=int(n_points - len(values)),
        success=True,
        reason="",
    )
    return out


#: Relative tolerances on the sum of squares, the parameters and the
#: gradient's cosine (scipy's least_squares defaults, which the fits used).
_LM_TOLERANCE = 1e-8
#: MINPACK's info values of convergence (5: too many evaluations; 6-8: a
#: tolerance too small to reach).
_LM_CONVERGED = (1, 2, 3, 4)


def run_levenberg_marquardt(fun, p0):
    """Levenberg-Marquardt (MINPACK lmdif) from p0; returns (params, chi2) or a reason str.

    ``scipy.optimize.leastsq`` rather than ``least_squares(method="lm")``: the
    same MINPACK algorithm with the same scaling (diag from the Jacobian's
    column norms) and tolerances, without the Python wrappers around it: the
    paper run's 4004 fits take 2.4 times less, and the estimates agree to
    better than the tolerance (a few 1e-9, relative).
    """

    def safe(p):
        r = fun(p)
        if np.isfinite(r).all():
            return r
        return np.nan_to_num(r, nan=_PENALTY, posinf=_PENALTY, neginf=-_PENALTY)

    # Imported here: the jobs that only read fits (figures, the comparison)
    # then never load scipy.optimize, a sizeable part of their start.
    from scipy.optimize import leastsq

    p0 = np.asarray(p0, dtype=float)
    if not np.all(np.isfinite(p0)):
        return "non-finite starting point"
    try:
        # One floating-point context for the whole fit, not one per evaluation: it costs as much as a small residual.
        with np.errstate(all="ignore"):
            x, _, info, message, status = leastsq(
                safe, p0, full_output=True, ftol=_LM_TOLERANCE, xtol=_LM_TOLERANCE, gtol=_LM_TOLERANCE
            )
    except (ValueError, TypeError, np.linalg.LinAlgError) as exc:  # e.g. fewer residuals than parameters
        return f"leastsq error: {exc}"
    if status not in _LM_CONVERGED:
        return f"leastsq did not converge: {message}"
    if not np.all(np.isfinite(x)):
        return "non-finite parameters"
    return x, float(np.dot(info["fvec"], info["fvec"]))


def linear_scale(g, y, w):
    """Weighted least-squares s minimising sum (w (s g - y))^2; closed form."""
    wg = w * g
    den = np.dot(wg, wg)
    if not den > 0:
        return math.nan
    return float(np.dot(wg, w * y) / den)
