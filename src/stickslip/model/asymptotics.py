"""The asymptotic theory of the model at small and large T': the yield of a cut-off force distribution, the small-force exponent of a density and the powers it predicts, and the expected events of a run.

Explained in docs/guide/model.md.
"""

from __future__ import annotations

import math

import numpy as np

from ..forces.distributions import ForceDistribution, make_distribution


# --------------------------------------------------------------------------
# the yield or small-force exponent of a distribution, and the predicted powers
# --------------------------------------------------------------------------
def predicted_yield(distribution, fluctuating: str = "P") -> float:
    """The yield T'_Y of a cut-off: at and below it no node can start a slide, and V' = 0 exactly.

    A particle at rest starts to slide only where the drive T'(t) - P'(t)
    turns positive, and the fluctuating force is linear between nodes, so
    its extremes are node values. P fluctuating: no slide while
    T' <= P'_min, the lower end of the support. T fluctuating
    (T'(t) = T' X(t), P' = 1): none while T' X_max <= 1, X_max the upper
    end. Both ends in the nodes' final units (:attr:`ForceDistribution.support`).

    Parameters
    ----------
    distribution : mapping or ForceDistribution
        A distribution spec (family, parameters, truncate) or the object.
    fluctuating : {"P", "T"}
        Which force fluctuates.

    Returns
    -------
    float
        P'_min, or 1/X_max; 0 when that end is 0 (P) or infinite (T): then
        some node can start a slide at every T' > 0.
    """
    d = distribution if isinstance(distribution, ForceDistribution) else make_distribution(distribution)
    low, high = d.support
    return float(low) if fluctuating == "P" else 1.0 / float(high)  # 1/inf = 0


def trigger_probability(distribution, T, fluctuating: str = "P") -> np.ndarray:
    """Probability that one force node can start a slide at mean tangential force T'.

    The force is linear between nodes, so the drive T' - P' (or T' X - 1)
    is largest at a node: a stuck particle restarts in an interval if and
    only if one of its nodes has P' < T' (P fluctuating) or X > 1/T' (T
    fluctuating). It is 0 at and below :func:`predicted_yield`.

    Parameters
    ----------
    distribution : mapping or ForceDistribution
        Distribution of the nodes (final units), or its spec.
    T : array_like
        Rescaled mean tangential force(s) T'.
    fluctuating : {"P", "T"}
        Which force fluctuates.

    Returns
    -------
    ndarray
        Probability per node, same shape as ``T``.
    """
    d = distribution if isinstance(distribution, ForceDistribution) else make_distribution(distribution)
    T = np.asarray(T, dtype=float)
    if fluctuating == "P":
        return np.asarray(d.cdf(T), dtype=float)
    with np.errstate(divide="ignore"):
        return np.asarray(d.sf(1.0 / T), dtype=float)


def small_force_exponent(distribution, fluctuating: str = "P") -> dict:
    """The exponent k of the node density p(f) ~ f^(k-1) at f -> 0, from the spec, or the yield of a cut-off.

    Parameters
    ----------
    distribution : mapping or ForceDistribution
        A distribution spec (family, parameters, truncate) or the object.
    fluctuating : {"P", "T"}
        Which force fluctuates. The small-force analysis concerns P: with T
        fluctuating (P' = 1) sliding at small T' needs a node above 1/T', an
        upper-tail event, and no k applies.

    Returns
    -------
    dict
        ``k`` (float, or None when there is no small-force power law),
        ``yield_T`` (:func:`predicted_yield` when it is > 0, else None: the
        T' at and below which V' = 0 exactly; no k then), ``reason`` (how k
        or the yield was found).
    """
    d = distribution if isinstance(distribution, ForceDistribution) else make_distribution(distribution)
    yield_T = predicted_yield(d, fluctuating)
    low, high = d.support
    if fluctuating != "P":
        reason = "T fluctuating: small T' is an upper-tail effect, no small-force exponent"
        if yield_T > 0:
            reason += f"; support ends at X = {high:.6g}: yield stress, V' = 0 for T' <= 1/X = {yield_T:.6g}"
        return {"k": None, "yield_T": yield_T or None, "reason": reason}
    if yield_T > 0:
        return {
            "k": None,
            "yield_T": yield_T,
            "reason": f"support starts at P' = {low:.6g} > 0: yield stress, V' = 0 below it",
        }
    k, reason = d.small_force_exponent()  # each family knows its own density at 0
    return {"k": k, "yield_T": None, "reason": reason}


def predicted_exponents(k) -> dict:
    """Leading small-T' powers for p(f) ~ f^(k-1) at 0 (see the module docstring).

    Parameters
    ----------
    k : float or None
        Small-force exponent (None: no power law; every entry NaN).

    Returns
    -------
    dict
        ``velocity`` n_V (<V'> ~ mu T'^n_V), ``temperature`` n_theta
        (theta' ~ mu^2 T'^n_theta), ``beta`` n_theta/n_V, ``mu_power``
        (theta' ~ mu^mu_power V'^beta, 2 - beta), ``velocity_events`` and
        ``temperature_events`` ("pair", "single", or "pair+single (log)" at the
        marginal k), and the large-T' values ``beta_large`` = 2 (the local
        velocity exponent tends to T'/(1 - T') there, see
        :func:`coulomb_velocity_exponent`).
    """
    if k is None:
        nan = math.nan
        return {
            "velocity": nan,
            "temperature": nan,
            "beta": nan,
            "mu_power": nan,
            "velocity_events": "none",
            "temperature_events": "none",
            "beta_large": 2.0,
        }
    k = float(k)
    pair_v, single_v = 2 * k + 1, k + 3
    pair_t, single_t = 2 * k + 2, k + 5

    def events(pair, single):
        if math.isclose(pair, single):
            return "pair+single (log)"
        return "pair" if pair < single else "single"

    n_v, n_t = min(pair_v, single_v), min(pair_t, single_t)
    return {
        "velocity": n_v,
        "temperature": n_t,
        "beta": n_t / n_v,
        "mu_power": 2 - n_t / n_v,
        "velocity_events": events(pair_v, single_v),
        "temperature_events": events(pair_t, single_t),
        "beta_large": 2.0,
    }


def coulomb_velocity_exponent(T):
    """D ln V'/d ln T' of the Coulomb asymptote V' = mu K1/(1 - T'): T'/(1 - T')."""
    T = np.asarray(T, dtype=float)
    return T / (1.0 - T)


def expected_events(distribution, T, n_intervals: int) -> dict:
    """Expected numbers of single-node and pair events in ``n_intervals`` intervals.

    A node below T' has probability F(T') (F the node cdf,
    :func:`trigger_probability` with P fluctuating), two consecutive ones
    F(T')^2. When the expected pair count is not >> 1 the pair events that
    set the leading power are missing from the sample, and the estimate (and
    its replica standard error) describes the single events only.

    Returns
    -------
    dict of ndarray, shape (nT,)
        ``single``, ``pair``.
    """
    F = trigger_probability(distribution, T, "P")
    return {"single": n_intervals * F, "pair": n_intervals * F**2}
