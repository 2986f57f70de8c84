"""Pooling per-replica time averages over independent replicas.

Replicas run for equal times, so the pooled time average is the mean of the
replica averages, and standard errors come from the spread between replicas.

Explained in docs/guide/model.md.
"""

from __future__ import annotations

import math

import numpy as np

#: Fewest replicas a point may have: the standard errors come from the spread
#: between replicas, which one replica does not have. The pipeline's schema
#: (``grid.replicas``) and the ``stickslip simulate`` command both ask for it.
MIN_REPLICAS = 2

#: Estimators of <V'> and theta' from one run: per-replica variable names (as
#: :func:`stickslip.simulation.replicas.simulate` writes them) of the mean and the mean
#: square, and what they average over. All three come from the same run of
#: the kernel; the pooling below applies to each alike.
ESTIMATORS = {
    "time": ("velocity_mean", "velocity_square_mean", "time averages over the whole run"),
    "nodes": (
        "velocity_mean_nodes",
        "velocity_square_mean_nodes",
        "V' sampled at the force nodes, once per rearrangement time",
    ),
    "sliding": (
        "velocity_mean_sliding",
        "velocity_square_mean_sliding",
        "time averages over the time spent sliding only",
    ),
}


def estimator_variables(estimator: str) -> tuple[str, str]:
    """Names of the per-replica mean and mean-square variables of an estimator."""
    if estimator not in ESTIMATORS:
        raise ValueError(f"estimator = {estimator!r}: choose one of {', '.join(ESTIMATORS)}")
    return ESTIMATORS[estimator][:2]


def pooled_statistics(velocity_mean, velocity_square_mean):
    """Pool per-replica time averages over replicas (equal durations).

    Parameters
    ----------
    velocity_mean : array_like, shape (..., R)
        Per-replica time averages <V'>_r; the last axis is the replica axis
        (typically shape (nT, R)).
    velocity_square_mean : array_like, shape (..., R)
        Per-replica time averages <V'^2>_r, same shape.

    Returns
    -------
    dict of ndarray, each of shape (...)
        ``V`` = mean_r <V'>_r; ``V_se`` = std_r(<V'>_r, ddof=1)/sqrt(R);
        ``theta`` = mean_r <V'^2>_r - V**2, the pooled time variance (it
        includes the spread of <V'>_r between replicas, as one long run
        would); ``theta_se`` = std_r(theta_r, ddof=1)/sqrt(R) with
        theta_r = <V'^2>_r - <V'>_r**2. All dimensionless. With R = 1 the
        standard errors are NaN.
    """
    vm = np.asarray(velocity_mean, dtype=float)
    vsq = np.asarray(velocity_square_mean, dtype=float)
    if vm.shape != vsq.shape:
        raise ValueError(f"shape mismatch: {vm.shape} vs {vsq.shape}")
    if vm.ndim == 0:
        raise ValueError("need a replica axis (last axis)")
    R = vm.shape[-1]
    V = vm.mean(axis=-1)
    theta = vsq.mean(axis=-1) - V**2
    theta_r = vsq - vm**2
    if R > 1:
        V_se = vm.std(axis=-1, ddof=1) / math.sqrt(R)
        theta_se = theta_r.std(axis=-1, ddof=1) / math.sqrt(R)
    else:
        V_se = np.full(V.shape, np.nan)
        theta_se = np.full(V.shape, np.nan)
    return {"V": V, "V_se": V_se, "theta": theta, "theta_se": theta_se}
