"""fits.nc: the fits of every curve of a run as a dataset, written and read back."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import xarray as xr

from ...model import laws
from ...products.datasets import curve_dims
from ...storage import nan_for_none
from .goodness import LAW_OF_CONVENTION
from .least_squares import CONSTANT_LONG_NAMES


def curve_fit_dataset(result):
    """Tabulate a :func:`stickslip.analysis.fitting.bootstrap.fit_all` result (one curve) as an :class:`xarray.Dataset`.

    Parameters
    ----------
    result : dict
        Output of :func:`stickslip.analysis.fitting.bootstrap.fit_all`.

    Returns
    -------
    xarray.Dataset
        dims ``constant`` (alpha, c1, c2, beta, slip_length, T_yield as
        present) and ``convention`` (with its ``law`` as a coordinate); float
        variables ``estimate``, ``ci_low``, ``ci_high``, ``boot_std`` (NaN
        where a convention does not fit a constant), int64 ``n_points``,
        ``n_boot_ok``, ``n_boot_failed`` (0 there), bool ``applicable``,
        ``is_primary``, ``success``; string ``primary_convention`` (constant)
        and ``description`` (convention); the goodness of fit per convention
        (:func:`stickslip.analysis.fitting.goodness.goodness_of_fit`: ``chi2_dof``, ``max_abs_z``,
        ``max_relative_deviation``, ``rms_relative_deviation``, ``chi2``,
        ``dof``, ``goodness_n_points``, ``n_parameters``); scalar
        ``T_yield_fixed`` (NaN when unset). All numeric quantities
        dimensionless, units "1"; missing values NaN. Attributes: ``n_boot``,
        ``seed``, ``ci_level``, ``n_T``, ``n_replicas``, ``T_min``,
        ``T_max``, ``T_yield_fixed`` (NaN when unset).
    """
    import xarray as xr

    constants = list(result["constants"])
    conventions = list(result["conventions"])
    data_vars = {
        **_constant_convention_variables(result, constants, conventions),
        **_goodness_variables(result.get("goodness", {}), conventions),
        **_minima_variables(result.get("minima", {}), conventions),
        **_grid_variables(result.get("grid_dependence"), constants, conventions),
        "primary_convention": (
            ("constant",),
            np.array([result["constants"][c]["convention"] for c in constants]),
            {"long_name": "primary convention of the constant", "units": "1"},
        ),
        "description": (
            ("convention",),
            np.array([result["conventions"][c] for c in conventions]),
            {"long_name": "residual space and weights of the convention", "units": "1"},
        ),
        "T_yield_fixed": (
            (),
            float(nan_for_none(result["settings"]["T_yield_fixed"])),
            {"long_name": "rescaled yield stress T'_Y of the navier-fixed-yield convention (mu_s/mu)", "units": "1"},
        ),
    }
    coords = {
        "minimum": (
            "minimum",
            np.arange(data_vars["navier_minimum_chi2"][1].size, dtype=np.int64),
            {"long_name": "local minimum of the free-yield Navier fit, lowest chi^2 first", "units": "1"},
        ),
        "constant": (
            "constant",
            np.array(constants),
            {
                "long_name": "fitted constant",
                "units": "1",
                "description": "; ".join(f"{c}: {CONSTANT_LONG_NAMES.get(c, c)}" for c in constants),
            },
        ),
        "convention": ("convention", np.array(conventions), {"long_name": "fitting convention", "units": "1"}),
        "law": (
            "convention",
            np.array([LAW_OF_CONVENTION[c] for c in conventions]),
            {"long_name": "wall law the convention fits, whose data space judges its goodness of fit", "units": "1"},
        ),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=_fit_attributes(result["settings"]))


#: Long names of the (constant, convention) variables of :func:`curve_fit_dataset`.
_ESTIMATE_LONG_NAMES = {
    "estimate": "point estimate (fit to replica-pooled data)",
    "ci_low": "lower bound of the {level} replica-bootstrap percentile interval",
    "ci_high": "upper bound of the {level} replica-bootstrap percentile interval",
    "boot_std": "standard deviation of the replica-bootstrap estimates",
    "n_points": "number of T' points used by the point fit",
    "n_boot_ok": "number of successful bootstrap fits",
    "n_boot_failed": "number of failed (dropped) bootstrap fits",
}


def _constant_convention_variables(result, constants, conventions) -> dict:
    """Estimates, intervals, counts and flags on (constant, convention)."""
    shape = (len(constants), len(conventions))
    floats = {k: np.full(shape, np.nan) for k in ("estimate", "ci_low", "ci_high", "boot_std")}
    counts = {k: np.zeros(shape, dtype=np.int64) for k in ("n_points", "n_boot_ok", "n_boot_failed")}
    flags = {k: np.zeros(shape, dtype=bool) for k in ("applicable", "is_primary", "success")}
    numbers = {**floats, **counts}
    for i, name in enumerate(constants):
        entry = result["constants"][name]
        for j, convention in enumerate(conventions):
            sub = entry["conventions"].get(convention)
            if sub is None:
                continue
            flags["applicable"][i, j] = True
            flags["is_primary"][i, j] = convention == entry["convention"]
            flags["success"][i, j] = sub["success"]
            for k, array in numbers.items():
                array[i, j] = sub[k]
    dims = ("constant", "convention")
    level = f"{100 * result['settings']['ci_level']:g} %"
    out = {
        k: (dims, array, {"long_name": _ESTIMATE_LONG_NAMES[k].format(level=level), "units": "1"})
        for k, array in numbers.items()
    }
    flag_long_names = {
        "applicable": "convention fits this constant",
        "is_primary": "convention is the primary one for this constant",
        "success": "point fit succeeded",
    }
    out.update(
        {k: (dims, flags[k], {"long_name": long_name, "units": "1"}) for k, long_name in flag_long_names.items()}
    )
    return out


#: Goodness of fit (:func:`stickslip.analysis.fitting.goodness.goodness_of_fit`) key -> (variable of :func:`curve_fit_dataset`, dtype, long name).
GOODNESS_VARIABLES = {
    "chi2_dof": ("chi2_dof", float, "chi^2 per degree of freedom of the law in its data space (residual/SE)"),
    "max_abs_z": ("max_abs_z", float, "largest |model - data|/SE over the fitted points"),
    "max_relative_deviation": ("max_relative_deviation", float, "largest |model/data - 1| over the fitted points"),
    "rms_relative_deviation": (
        "rms_relative_deviation",
        float,
        "root mean square of model/data - 1 over the fitted points",
    ),
    "chi2": ("chi2", float, "chi^2 of the law in its data space (residual/SE)"),
    "dof": ("dof", np.int64, "degrees of freedom of chi^2 (points judged - parameters)"),
    "n_points": ("goodness_n_points", np.int64, "number of T' points the goodness of fit is judged on"),
    "n_parameters": ("n_parameters", np.int64, "number of parameters the convention fits"),
}


def _goodness_variables(goodness: dict, conventions) -> dict:
    """The goodness of fit of every convention, on ``convention``."""
    out = {}
    for key, (variable, dtype, long_name) in GOODNESS_VARIABLES.items():
        missing = math.nan if dtype is float else 0
        values = np.array([goodness.get(c, {}).get(key, missing) for c in conventions], dtype=dtype)
        out[variable] = (("convention",), values, {"long_name": long_name, "units": "1"})
    return out


def _grid_variables(grids: dict | None, constants, conventions) -> dict:
    """The range of each estimate over the sub-grids of the curve's T' (:mod:`stickslip.analysis.fitting.grid_dependence`)."""
    shape = (len(constants), len(conventions))
    low, high = np.full(shape, np.nan), np.full(shape, np.nan)
    count = np.zeros(shape, dtype=np.int64)
    span = grids["range"] if grids else {}
    for i, name in enumerate(constants):
        for j, convention in enumerate(conventions):
            entry = span.get(name, {}).get(convention)
            if entry is not None:
                low[i, j], high[i, j], count[i, j] = entry["min"], entry["max"], entry["n"]
    described = (
        "point estimates refitted on every 2nd, 3rd and 4th T' of the curve from each offset "
        f"({len(grids['grids']) if grids else 0} sub-grids)"
    )
    dims = ("constant", "convention")
    return {
        "subgrid_min": (
            dims,
            low,
            {"long_name": "smallest estimate over sub-grids of T'", "units": "1", "comment": described},
        ),
        "subgrid_max": (
            dims,
            high,
            {"long_name": "largest estimate over sub-grids of T'", "units": "1", "comment": described},
        ),
        "subgrid_n": (dims, count, {"long_name": "sub-grids of T' whose fit succeeded", "units": "1"}),
    }


def _minima_variables(minima: dict, conventions) -> dict:
    """How many local minima each examined fit has, how the resamples share them, and the free-yield Navier's minima.

    Only the conventions of :data:`stickslip.analysis.fitting.bootstrap.GLOBAL_START`
    are examined (:func:`stickslip.analysis.fitting.bootstrap.multimodality`); the
    others hold 0 minima, NaN and False.
    """
    one = "1"
    examined = {c: minima[c] for c in conventions if c in minima}
    out = {
        "n_local_minima": (
            ("convention",),
            np.array([len(examined[c]["minima"]) if c in examined else 0 for c in conventions], dtype=np.int64),
            {
                "long_name": "local minima of the fit's objective (0: not examined)",
                "units": one,
                "comment": "only the free-yield Navier fit is examined: a scan of T'_Y, each minimum refined",
            },
        ),
        "other_minimum_fraction": (
            ("convention",),
            np.array([examined[c]["other_minimum_fraction"] if c in examined else math.nan for c in conventions]),
            {
                "long_name": "fraction of the bootstrap resamples whose fit lies in another minimum than the estimate's",
                "units": one,
            },
        ),
        "multimodal": (
            ("convention",),
            np.array([bool(examined[c]["multimodal"]) if c in examined else False for c in conventions]),
            {
                "long_name": "other_minimum_fraction >= 2.5 %: enough to move an end of the 95 % interval to another minimum",
                "units": one,
            },
        ),
    }
    navier = examined.get("navier-free-yield")
    found = navier["minima"] if navier else []
    for key, long_name in (
        ("slip_length", "the paper's Navier constant k at each local minimum of the free-yield Navier fit"),
        ("T_yield", "rescaled yield stress T'_Y at each local minimum of the free-yield Navier fit"),
        ("chi2", "chi^2 (weighted, V' space) at each local minimum of the free-yield Navier fit"),
        ("fraction", "fraction of the bootstrap resamples whose free-yield Navier fit lies in this minimum"),
    ):
        out[f"navier_minimum_{key}"] = (
            ("minimum",),
            np.array([m[key] for m in found], dtype=float),
            {"long_name": long_name, "units": one},
        )
    return out


def _fit_attributes(settings: dict) -> dict:
    T_range = settings["T_range"] or [None, None]
    return {
        "title": "fits of the wall laws eq1, eq2 and modified Navier slip",
        "n_boot": settings["n_boot"],
        "seed": settings["seed"],
        "ci_level": settings["ci_level"],
        "n_T": settings["n_T"],
        "n_replicas": settings["n_replicas"],
        "T_min": float(nan_for_none(T_range[0])),
        "T_max": float(nan_for_none(T_range[1])),
        "T_yield_fixed": float(nan_for_none(settings["T_yield_fixed"])),
    }


def goodness_from_dataset(fit) -> dict:
    """The goodness of fit of one curve's conventions, from :func:`curve_fit_dataset` (or fits.nc at one curve).

    Returns
    -------
    dict
        convention -> the dict of :func:`stickslip.analysis.fitting.goodness.goodness_of_fit` (``law`` first, then
        its keys in their order), floats NaN where a fit failed.
    """
    # The variables' values once, by position along ``convention``: a .sel per convention costs more than the rest.
    keys = (
        "n_points",
        "n_parameters",
        "chi2",
        "dof",
        "chi2_dof",
        "max_abs_z",
        "max_relative_deviation",
        "rms_relative_deviation",
    )
    columns = {name: fit.variables[name] for name in ["law", *(GOODNESS_VARIABLES[key][0] for key in keys)]}
    for name, variable in columns.items():
        if variable.dims != ("convention",):
            raise ValueError(f"goodness of fit: {name} has dims {variable.dims}, not one curve's (convention,)")
    out = {}
    for index, convention in enumerate(fit["convention"].values.tolist()):
        entry = {"law": str(columns["law"].values[index])}
        for key in keys:
            variable, dtype, _ = GOODNESS_VARIABLES[key]
            value = columns[variable].values[index]
            entry[key] = dtype(value.item()) if dtype is float else int(value)
        out[convention] = entry
    return out


def run_fit_dataset(fits: dict, ds: xr.Dataset) -> xr.Dataset:
    """The fits of every curve (:func:`fit_run`) on the run's curve dimensions plus (constant, convention).

    The per-curve tables are :func:`stickslip.analysis.fitting.product.curve_fit_dataset`;
    the fit settings are the JSON attribute ``fit_settings``
    (:func:`fit_settings_of`). This is the pipeline's ``fits.nc``.
    """
    dims = curve_dims(ds)
    parts = [curve_fit_dataset(curve["result"]) for curve in fits["curves"]]
    if not dims:
        out = parts[0]
    else:
        index = pd.MultiIndex.from_tuples([tuple(c["selection"][d] for d in dims) for c in fits["curves"]], names=dims)
        out = xr.concat(parts, dim="curve").assign_coords(xr.Coordinates.from_pandas_multiindex(index, "curve"))
        out = out.unstack("curve")
        for d in dims:
            out[d].attrs = ds[d].attrs
    out.attrs.update(run=ds.attrs.get("run", ""), fit_settings=json.dumps(fits["settings"], sort_keys=True))
    return out.assign(slip_length_variables(out, I0_of(fits["settings"])))


def I0_of(fit_settings: dict) -> float:
    """I0 of mu(I) for a run's fits: its ``fit.I0``, or Jop et al.'s glass beads (:data:`stickslip.model.laws.JOP_I0`)."""
    return laws.JOP_I0 if fit_settings.get("I0") is None else float(fit_settings["I0"])


def slip_length_variables(fits: xr.Dataset, I0: float) -> dict:
    """The slip length lambda/d a solver imposes, beside the paper's Navier constant k, per convention.

    lambda/d = k/(I0 sqrt(pi/6)) (:func:`stickslip.model.laws.slip_length_over_d` at
    the project's <P> = sigma_n d^2).

    Parameters
    ----------
    fits : xarray.Dataset
        fits.nc (or one curve of it), with the constant ``slip_length`` (k).
    I0 : float
        I0 of mu(I).

    Returns
    -------
    dict
        ``I0`` (scalar) and ``lambda_over_d``, ``lambda_over_d_ci_low``,
        ``lambda_over_d_ci_high`` on (convention, curve dimensions):
        k/(I0 sqrt(pi/6)), NaN for the conventions that do not fit k.
    """
    k = fits.sel(constant="slip_length")
    out = {
        "I0": (
            (),
            float(I0),
            {
                "long_name": "I0 of the mu(I) rheology (pressure-based I), in lambda/d = k/(I0 sqrt(pi/6))",
                "units": "1",
            },
        )
    }
    for key, what in (
        ("estimate", "point estimate"),
        ("ci_low", "lower bound of the 95 % interval"),
        ("ci_high", "upper bound of the 95 % interval"),
    ):
        name = "lambda_over_d" if key == "estimate" else f"lambda_over_d_{key}"
        # lambda/d is linear in k: the slip length of a unit k, times k.
        out[name] = (k[key].where(k["applicable"]) * laws.slip_length_over_d(1.0, I0)).drop_vars("constant")
        out[name].attrs = {
            "long_name": (
                f"Navier slip length lambda/d = k/(I0 sqrt(pi/6)) a solver imposes (V = lambda dgamma/dt, in "
                f"particle diameters; <P> = sigma_n d^2), {what}"
            ),
            "units": "1",
        }
    return out


def fit_settings_of(fits: xr.Dataset) -> dict:
    """The run's ``fit`` settings a :func:`run_fit_dataset` was made with."""
    return json.loads(fits.attrs["fit_settings"])


def curve_fit(fits: xr.Dataset, selection: dict) -> xr.Dataset:
    """One curve's fits, dims (constant, convention), from :func:`run_fit_dataset`."""
    return fits.sel(selection) if selection else fits


def estimate_of(fit: xr.Dataset, name: str, convention: str | None = None, key: str = "estimate") -> float:
    """One value of a curve's fits (:func:`curve_fit`), NaN where the fit failed.

    ``key`` of constant ``name`` under ``convention`` (default its primary one).
    """
    # By position rather than .sel: the reports and the wall law read thousands of these, and
    # each .sel builds a DataArray and its indexes (KeyError for an unknown name, as .sel).
    at = {"constant": fit.indexes["constant"].get_loc(name)}
    if convention is None:
        primary = fit.variables["primary_convention"]
        convention = str(primary.values[tuple(at[dim] for dim in primary.dims)])
    at["convention"] = fit.indexes["convention"].get_loc(convention)
    variable = fit.variables[key]
    return float(variable.values[tuple(at[dim] for dim in variable.dims)])


def conventions_of(fit: xr.Dataset, name: str) -> list[str]:
    """The conventions that fit constant ``name``, in the order of the fits."""
    applicable = fit["applicable"].sel(constant=name).values
    return [c for c, ok in zip(fit["convention"].values.tolist(), applicable) if ok]
