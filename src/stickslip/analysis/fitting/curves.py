"""The curves of a run dataset: each named by its *selection* ({dimension: value}), its data, parameters and pooled statistics.

A run dataset (:func:`stickslip.products.datasets.combine_points`) holds one or
more curves: every combination of its dimensions other than ``T`` and
``replica``. Everything that reads a run goes through these helpers.
"""

from __future__ import annotations

import functools
import itertools
import json

import numpy as np
import xarray as xr

from ...forces.distributions import make_distribution
from ...forces.tables import distribution_of
from ...model import laws
from ...products.datasets import curve_dims
from ...simulation.pooling import estimator_variables, pooled_statistics


def curve_selections(ds: xr.Dataset) -> list[dict]:
    """Every curve of a run as {dimension: coordinate value} (empty dict for a single curve)."""
    dims = curve_dims(ds)
    values = [ds[d].values.tolist() for d in dims]
    return [dict(zip(dims, combo)) for combo in itertools.product(*values)]


_AXIS_BEFORE_IT_EXISTED = {"integrator": "exact"}


def curve_parameters(ds: xr.Dataset, selection: dict) -> dict:
    """Every axis value of a curve (scalar coordinates included), JSON-serialisable."""
    out = {}
    for name in ("distribution", "fluctuating", "integrator", "tau", "mu", "intervals", "burn_in", "replicas", "seed"):
        if name not in selection and name not in ds.variables:
            # Datasets from before an axis existed hold its only value then.
            out[name] = _AXIS_BEFORE_IT_EXISTED[name]
            continue
        value = selection[name] if name in selection else ds[name].values.item()
        out[name] = value.item() if isinstance(value, np.generic) else value
    return out


def curve_label(selection: dict) -> str:
    """Short legend label of a curve, made of the values that vary in its run ("" for a single curve)."""
    return ", ".join(f"{k}={v}" for k, v in selection.items())


def mu_s_of(fit_settings: dict) -> float:
    return laws.JOP_MU_S if fit_settings.get("mu_s") is None else float(fit_settings["mu_s"])


def mu_2_of(fit_settings: dict) -> float:
    return laws.JOP_MU_2 if fit_settings.get("mu_2") is None else float(fit_settings["mu_2"])


def curve_distribution(sub: xr.Dataset):
    """The force distribution of one curve of a run dataset (:func:`stickslip.forces.tables.distribution_of`).

    A parametric one is made once per process: every curve of a scan along
    mu, tau or the seed has the same, and its normalisation (moments by
    quadrature) costs more than a curve's analysis. One with stored tables
    is made from them each time.
    """
    if "table_sha256" in sub.variables:
        return distribution_of(sub)
    return _parametric_distribution(str(sub["distribution_spec"].values))


@functools.lru_cache(maxsize=64)
def _parametric_distribution(spec: str):
    return make_distribution(json.loads(spec), "distribution_spec")


def curve_data(ds: xr.Dataset, selection: dict) -> xr.Dataset:
    """One curve, without the replicas that are padding (NaN)."""
    sub = ds.sel(selection) if selection else ds
    present = np.isfinite(sub["velocity_mean"].values).all(axis=0)
    return sub.isel(replica=np.flatnonzero(present))


def curve_pooled(sub: xr.Dataset, estimator: str = "time") -> dict:
    """Pooled V, V_se, theta, theta_se of one curve under an estimator (arrays of shape (nT,))."""
    mean, square = estimator_variables(estimator)
    return pooled_statistics(sub[mean].values, sub[square].values)
