"""wall_law.nc and wall_law.csv: the wall law of every curve of a run, built from its dataset and fits for continuum solvers (read back by :class:`stickslip.analysis.wall_law.law.WallLaw`)."""

from __future__ import annotations

import json
import math
from typing import TYPE_CHECKING

import numpy as np

from .law import REGION_CODES, REGIONS, WallLaw

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["CSV_COLUMNS", "DENSE_T_STEP", "exact_limits", "wall_law_csv", "wall_law_dataset"]

#: Spacing of the dense T' grid of the product: T' = 0, 0.001, ..., 0.999.
DENSE_T_STEP = 1e-3
_DENSE_T = np.arange(round(1.0 / DENSE_T_STEP)) * DENSE_T_STEP


#: Constants of the fits carried into the product, in this order: each at its
#: primary convention, but ``slip_length_fixed_yield``, the Navier constant k of
#: the fit whose yield is fixed at mu_s/mu (``navier-fixed-yield``), the one
#: that is a Navier slip under the run's mu(I) (the flows impose it).
CONSTANT_NAMES = ("alpha", "c1", "beta", "c2", "slip_length", "T_yield", "lambda_over_d", "slip_length_fixed_yield")

#: The constants of the product taken from a given convention of fits.nc, not the primary one.
_FROM_CONVENTION = {"slip_length_fixed_yield": ("slip_length", "navier-fixed-yield")}


# --------------------------------------------------------------------------
# the exact limits of a curve
# --------------------------------------------------------------------------
def exact_limits(spec, *, mu: float, tau: float, fluctuating: str) -> dict:
    """The exact limits the wall law of a curve follows outside its simulated T'.

    Parameters
    ----------
    spec : mapping or ForceDistribution
        Distribution spec of the fluctuating force (:func:`stickslip.forces.distributions.make_distribution`), or the distribution.
    mu, tau : float
        Friction coefficient and rearrangement time (t').
    fluctuating : {"P", "T"}
        Which force fluctuates.

    Returns
    -------
    dict
        ``coulomb_T`` (T'_C: 1 for unit-mean forces; m or 1/m, m the mean of
        the nodes, "as written"), ``coulomb_constant`` (the limit of
        <V'>(T'_C - T'): :func:`stickslip.model.laws.coulomb_limit` for unit-mean
        forces), ``yield_T`` (or None), ``velocity_exponent`` and
        ``beta_exponent`` (n_V and n_theta/n_V of
        :func:`stickslip.model.asymptotics.predicted_exponents`, or None), ``k`` and
        ``reason`` (:func:`stickslip.model.asymptotics.small_force_exponent`).
    """
    from ...forces.distributions import NORMALISATIONS, make_distribution
    from ...model import asymptotics, laws

    distribution = make_distribution(spec)
    variance = distribution.variance
    if distribution.normalisation == NORMALISATIONS[0]:
        coulomb_T, coulomb_constant = 1.0, laws.coulomb_limit(mu, variance, tau)
    else:
        # As written, P' = m u with u of unit mean: the unit-mean law at T'/m and mu m (P fluctuating),
        # or at T' m and mu (T fluctuating); the unit-mean limit V'(1 - x) -> mu tau var(u)/2 rescales.
        m = distribution.mean
        if fluctuating == "P":
            coulomb_T, coulomb_constant = m, laws.coulomb_limit(mu, variance, tau)
        else:
            coulomb_T, coulomb_constant = 1.0 / m, laws.coulomb_limit(mu, variance / m**3, tau)
    small = asymptotics.small_force_exponent(distribution, fluctuating)
    predicted = asymptotics.predicted_exponents(small["k"])
    known = small["k"] is not None and small["yield_T"] is None
    return {
        "coulomb_T": float(coulomb_T),
        "coulomb_constant": float(coulomb_constant),
        "yield_T": small["yield_T"],
        "velocity_exponent": float(predicted["velocity"]) if known else None,
        "beta_exponent": float(predicted["beta"]) if known else None,
        "k": small["k"],
        "reason": small["reason"],
    }


# --------------------------------------------------------------------------
# the product
# --------------------------------------------------------------------------
def _jackknife_se(samples: np.ndarray) -> np.ndarray:
    """Jackknife standard error from leave-one-out values, shape (R, ...) -> (...)."""
    R = samples.shape[0]
    return np.sqrt((R - 1) / R * np.sum((samples - samples.mean(axis=0)) ** 2, axis=0))


def _dense_curve(law: WallLaw, T_grid: np.ndarray):
    """V'(T') and theta'(V'(T')) on the grid, NaN at and beyond T'_C."""
    ok = T_grid < law.T_max
    V = np.full(T_grid.shape, np.nan)
    theta = np.full(T_grid.shape, np.nan)
    V[ok] = law.slip_velocity(T_grid[ok])
    theta[ok] = law.temperature(V[ok])
    return V, theta


def _curve_fits(fits: xr.Dataset, selection: dict) -> dict:
    """Primary estimate, interval, convention and chi^2/dof of each constant of one curve of fits.nc."""
    sub = fits.sel(selection) if selection else fits
    names = [str(c) for c in sub["constant"].values]
    out = {}
    for name in CONSTANT_NAMES:
        if name == "lambda_over_d":
            continue
        source, fixed = _FROM_CONVENTION.get(name, (name, None))
        if source not in names or (fixed is not None and fixed not in sub["convention"].values.tolist()):
            out[name] = {
                "estimate": math.nan,
                "ci_low": math.nan,
                "ci_high": math.nan,
                "convention": "",
                "chi2_dof": math.nan,
            }
            continue
        entry = sub.sel(constant=source)
        convention = fixed or str(entry["primary_convention"].values)
        at = entry.sel(convention=convention)
        out[name] = {
            "estimate": float(at["estimate"]),
            "ci_low": float(at["ci_low"]),
            "ci_high": float(at["ci_high"]),
            "convention": convention,
            "chi2_dof": float(sub["chi2_dof"].sel(convention=convention)),
        }
    from ...model import laws

    # The slip length a solver imposes, lambda/d = k/(I0 sqrt(pi/6)) at <P> = sigma_n d^2, beside the paper's k.
    I0 = float(fits["I0"]) if "I0" in fits.variables else laws.JOP_I0
    k = out["slip_length"]
    out["lambda_over_d"] = {key: laws.slip_length_over_d(k[key], I0) for key in ("estimate", "ci_low", "ci_high")} | {
        "convention": k["convention"],
        "chi2_dof": k["chi2_dof"],
    }
    return out


def wall_law_dataset(ds: xr.Dataset, fits: xr.Dataset, *, sources: dict | None = None) -> xr.Dataset:
    """The wall law of every curve of a run, self-describing (CF-1.10 once written by ``stickslip.netcdf.write_dataset``).

    Parameters
    ----------
    ds : xarray.Dataset
        The run dataset (``dataset.nc``, :func:`stickslip.products.datasets.combine_points`).
    fits : xarray.Dataset
        The run's fits (``fits.nc``, :func:`stickslip.analysis.fitting.product.run_fit_dataset`);
        its ``fit_settings`` attribute names the estimator the law uses.
    sources : dict, optional
        {"dataset": path, "fits": path}, recorded in the attributes.

    Returns
    -------
    xarray.Dataset
        Dims ``curve`` (labelled as in ``limits.nc``), ``T`` (the simulated
        T'), ``T_grid`` (T' = 0, 0.001, ..., 0.999) and ``constant``.
        On (curve, T): ``velocity``, ``velocity_se``, ``temperature``,
        ``temperature_se`` (replica-pooled, as the fits see them),
        ``velocity_eq1``, ``temperature_eq2`` (the fitted laws there). On
        (curve, T_grid): ``slip_velocity``, ``slip_velocity_se``,
        ``wall_temperature``, ``wall_temperature_se`` (jackknife SEs at fixed
        T'; NaN at T' >= T'_C) and the flag ``region`` (:data:`REGIONS`). On
        (curve, constant): ``constant_estimate``, ``constant_ci_low``,
        ``constant_ci_high``, ``constant_chi2_dof``, ``constant_convention``.
        On curve: ``coulomb_T``, ``coulomb_constant``, ``yield_T``,
        ``small_force_velocity_exponent``, ``small_force_beta`` (NaN where
        none), and the coordinates mu, tau, fluctuating, integrator,
        distribution (label, id, spec). All dimensionless (units "1").

    Raises
    ------
    ValueError
        A curve without a monotone interpolant, or with fewer than two
        sliding points (:class:`WallLaw`), or fits that do not match the dataset.
    """
    import xarray as xr

    from ...products.datasets import curve_dims
    from ...simulation.pooling import estimator_variables
    from ..fitting.curves import curve_selections

    settings = json.loads(fits.attrs.get("fit_settings", "{}"))
    estimator = settings.get("estimator", "time")
    T = ds["T"].values.astype(float)
    if not set(curve_dims(ds)) <= set(fits.dims):
        raise ValueError(f"fits (dims {dict(fits.sizes)}) do not match the run dataset (curve dims {curve_dims(ds)})")
    variables = estimator_variables(estimator)
    rows = [_curve_row(ds, fits, selection, T, variables) for selection in curve_selections(ds)]
    est = f"estimator {estimator!r}"
    dv = {
        name: (
            dims,
            np.array([value(row) for row in rows]),
            {"long_name": long_name.format(est=est), "units": "1", **extra},
        )
        for name, dims, value, long_name, extra in _VARIABLES
    }
    return xr.Dataset(dv, coords=_coordinates(rows, T), attrs=_attributes(ds, fits, estimator, sources or {}))


def _curve_row(ds: xr.Dataset, fits: xr.Dataset, selection: dict, T: np.ndarray, variables: tuple[str, str]) -> dict:
    """One curve of :func:`wall_law_dataset`: its law on the dense grid with jackknife SEs, its regions, fits and limits."""
    from ...model import laws
    from ...simulation.pooling import pooled_statistics
    from ..fitting.curves import curve_data, curve_distribution, curve_label, curve_parameters

    mean_name, square_name = variables
    T_grid = _DENSE_T
    parameters = curve_parameters(ds, selection)
    sub = curve_data(ds, selection)
    label = curve_label(selection) or str(parameters["distribution"])
    spec = json.loads(str(sub["distribution_spec"].values))
    distribution = curve_distribution(sub)
    lim = exact_limits(
        distribution,
        mu=float(parameters["mu"]),
        tau=float(parameters["tau"]),
        fluctuating=parameters["fluctuating"],
    )
    vm, vsq = sub[mean_name].values, sub[square_name].values
    pooled = pooled_statistics(vm, vsq)
    law = WallLaw.from_curve(T, pooled["V"], pooled["theta"], lim, curve=label)
    V, theta = _dense_curve(law, T_grid)
    R = vm.shape[1]
    samples = []  # (R, 2, nT_grid): the law rebuilt without replica r
    for r in range(R):
        keep = np.arange(R) != r
        without = pooled_statistics(vm[:, keep], vsq[:, keep])
        samples.append(_dense_curve(WallLaw.from_curve(T, without["V"], without["theta"], lim, curve=label), T_grid))
    se = _jackknife_se(np.array(samples))
    region = np.full(T_grid.shape, REGION_CODES["no_steady_state"], dtype=np.int8)
    ok = T_grid < law.T_max
    region[ok] = [REGION_CODES[name] for name in law.region(T_grid[ok])]
    constants = _curve_fits(fits, selection)
    alpha, c1 = constants["alpha"]["estimate"], constants["c1"]["estimate"]
    c2, beta = constants["c2"]["estimate"], constants["beta"]["estimate"]
    return {
        "label": label,
        "parameters": parameters,
        "spec": spec,
        "distribution": distribution,
        "limits": lim,
        "pooled": pooled,
        "V": V,
        "theta": theta,
        "V_se": se[0],
        "theta_se": se[1],
        "region": region,
        "constants": constants,
        "eq1": laws.velocity_force_law(T, alpha, c1),
        "eq2": laws.temperature_law(pooled["V"], c2, beta),
        "replicas_used": R,
    }


def _number(x) -> float:
    return math.nan if x is None else float(x)


#: The variables of :func:`wall_law_dataset`, in their order: name, dims, the value of one
#: curve (from its :func:`_curve_row`), long name (``{est}``: the estimator) and further attributes.
_VARIABLES = (
    ("velocity", ("curve", "T"), lambda r: r["pooled"]["V"], "mean slip velocity <V'>, replica-pooled ({est})", {}),
    (
        "velocity_se",
        ("curve", "T"),
        lambda r: r["pooled"]["V_se"],
        "standard error of <V'> from the replica spread",
        {},
    ),
    (
        "temperature",
        ("curve", "T"),
        lambda r: r["pooled"]["theta"],
        "wall granular temperature theta', replica-pooled ({est})",
        {},
    ),
    (
        "temperature_se",
        ("curve", "T"),
        lambda r: r["pooled"]["theta_se"],
        "standard error of theta' from the spread of the per-replica variances",
        {},
    ),
    (
        "velocity_eq1",
        ("curve", "T"),
        lambda r: r["eq1"],
        "<V'> of the fitted eq1, V' = c1 x/(1-x), x = T'^(1/alpha)",
        {},
    ),
    (
        "temperature_eq2",
        ("curve", "T"),
        lambda r: r["eq2"],
        "theta' of the fitted eq2, c2 <V'>^beta, at the simulated <V'>",
        {},
    ),
    (
        "slip_velocity",
        ("curve", "T_grid"),
        lambda r: r["V"],
        "wall law: mean slip velocity V'(T') (monotone interpolation of the simulated curve, exact limits outside it)",
        {},
    ),
    (
        "slip_velocity_se",
        ("curve", "T_grid"),
        lambda r: r["V_se"],
        "replica-jackknife standard error of V'(T') at fixed T' (statistical only)",
        {},
    ),
    (
        "wall_temperature",
        ("curve", "T_grid"),
        lambda r: r["theta"],
        "wall law: granular temperature theta'(V'(T'))",
        {},
    ),
    (
        "wall_temperature_se",
        ("curve", "T_grid"),
        lambda r: r["theta_se"],
        "replica-jackknife standard error of theta'(V'(T')) at fixed T' (statistical only)",
        {},
    ),
    (
        "region",
        ("curve", "T_grid"),
        lambda r: r["region"],
        "rule giving the wall law at this T'",
        {
            "flag_values": np.array(list(REGIONS), dtype=np.int8),
            "flag_meanings": " ".join(name for name, _ in REGIONS.values()),
            "comment": "; ".join(f"{code} {name}: {text}" for code, (name, text) in REGIONS.items()),
        },
    ),
    *(
        (
            "constant_" + key,
            ("curve", "constant"),
            lambda r, key=key: [r["constants"][c][key] for c in CONSTANT_NAMES],
            long,
            {},
        )
        for key, long in (
            ("estimate", "fitted constant, primary convention (point fit to the replica-pooled data)"),
            ("ci_low", "lower bound of the 95 % replica-bootstrap interval of the constant"),
            ("ci_high", "upper bound of the 95 % replica-bootstrap interval of the constant"),
            ("chi2_dof", "chi^2 per degree of freedom of the constant's law in its data space (residual/SE)"),
        )
    ),
    (
        "constant_convention",
        ("curve", "constant"),
        lambda r: [r["constants"][c]["convention"] for c in CONSTANT_NAMES],
        "primary fitting convention of the constant (fits.nc)",
        {},
    ),
    (
        "coulomb_T",
        ("curve",),
        lambda r: r["limits"]["coulomb_T"],
        "Coulomb limit T'_C of the rescaled tangential force (V' -> infinity there)",
        {},
    ),
    (
        "coulomb_constant",
        ("curve",),
        lambda r: r["limits"]["coulomb_constant"],
        "exact limit of <V'>(T'_C - T') as T' -> T'_C (mu tau sigma^2/2 for unit-mean forces)",
        {},
    ),
    (
        "yield_T",
        ("curve",),
        lambda r: _number(r["limits"]["yield_T"]),
        "T' at and below which V' = 0 exactly (the yield of a cut-off, stickslip.model.asymptotics.predicted_yield; NaN: none)",
        {},
    ),
    (
        "small_force_velocity_exponent",
        ("curve",),
        lambda r: _number(r["limits"]["velocity_exponent"]),
        "predicted small-force power n_V, <V'> ~ T'^n_V as T' -> 0 (NaN: none used)",
        {},
    ),
    (
        "small_force_beta",
        ("curve",),
        lambda r: _number(r["limits"]["beta_exponent"]),
        "predicted small-force power of theta' ~ <V'>^(n_theta/n_V) as T' -> 0 (NaN: none used)",
        {},
    ),
    (
        "replicas_used",
        ("curve",),
        lambda r: np.int64(r["replicas_used"]),
        "replicas pooled (and left out in turn by the jackknife)",
        {},
    ),
)

#: Long name of the ``constant`` coordinate: what each constant of the product is.
_CONSTANT_LONG_NAME = (
    "fitted constant: eq1 alpha, c1; eq2 beta, c2; modified Navier slip_length (the paper's "
    "Navier constant k = lambda I0 sqrt(pi/6)/d, what it calls lambda/d), T_yield; lambda_over_d = "
    "k/(I0 sqrt(pi/6)), the Navier slip length in particle diameters a solver imposes "
    "(V = lambda dgamma/dt; I0 of the pressure-based mu(I), <P> = sigma_n d^2); "
    "slip_length_fixed_yield: k of the Navier fit with its yield fixed at mu_s/mu "
    "(navier-fixed-yield), the Navier slip under the run's mu(I)"
)


def _coordinates(rows: list[dict], T: np.ndarray) -> dict:
    """The coordinates of :func:`wall_law_dataset`: its dims, and the axis values of each curve."""
    from ...simulation.grid import distribution_id

    one = "1"

    def per_curve(get):
        return np.array([get(r) for r in rows])

    return {
        "curve": ("curve", per_curve(lambda r: r["label"]), {"long_name": "curve of the run (its varying axes)"}),
        "T": ("T", T, {"long_name": "simulated rescaled tangential force T' = T/(mu <P>)", "units": one}),
        "T_grid": ("T_grid", _DENSE_T, {"long_name": "rescaled tangential force T' of the dense table", "units": one}),
        "constant": ("constant", np.array(CONSTANT_NAMES), {"long_name": _CONSTANT_LONG_NAME}),
        "mu": (
            "curve",
            per_curve(lambda r: float(r["parameters"]["mu"])),
            {"long_name": "particle-wall friction coefficient mu", "units": one},
        ),
        "tau": (
            "curve",
            per_curve(lambda r: float(r["parameters"]["tau"])),
            {"long_name": "rearrangement time between force nodes, t'", "units": one},
        ),
        "fluctuating": (
            "curve",
            per_curve(lambda r: str(r["parameters"]["fluctuating"])),
            {"long_name": "fluctuating force (P normal, T tangential)"},
        ),
        "integrator": (
            "curve",
            per_curve(lambda r: str(r["parameters"]["integrator"])),
            {"long_name": "integrator of the equation of motion"},
        ),
        "distribution": (
            "curve",
            per_curve(lambda r: str(r["parameters"]["distribution"])),
            {"long_name": "force distribution (label in the run's config)"},
        ),
        "distribution_id": (
            "curve",
            per_curve(lambda r: distribution_id(r["distribution"])),
            {"long_name": "identifier of the force distribution (as in results/points/)"},
        ),
        "distribution_spec": (
            "curve",
            per_curve(lambda r: json.dumps(r["spec"], sort_keys=True)),
            {"long_name": "canonical spec of the force distribution (JSON)"},
        ),
    }


def _attributes(ds: xr.Dataset, fits: xr.Dataset, estimator: str, sources: dict) -> dict:
    """The global attributes of :func:`wall_law_dataset`: what it is, how it is built, its sources and provenance."""
    from ... import provenance

    return {
        "title": f"wall law of run {ds.attrs.get('run', '')!r} for continuum solvers: V'(T'), T'(V'), theta'(V')",
        "run": ds.attrs.get("run", ""),
        "estimator": estimator,
        "fit_settings": fits.attrs.get("fit_settings", "{}"),
        "interpolation": "PCHIP (scipy.interpolate.PchipInterpolator) of the replica-pooled <V'> against T' and of "
        "theta' against <V'>, end slopes those of the exact limits that continue it; T'(V') its "
        "exact inverse; exact limits outside the simulated T' (stickslip.analysis.wall_law)",
        "standard_errors": "dense table: replica jackknife at fixed T'; simulated points: replica spread",
        "dense_T_step": DENSE_T_STEP,
        "source_dataset": str(sources.get("dataset", "")),
        "source_fits": str(sources.get("fits", "")),
        "source_dataset_git_commit": ds.attrs.get("git_commit", "unknown"),
        "source_point_git_commits": ds.attrs.get("point_git_commits", ""),
        **provenance.attributes(json.loads(ds.attrs["config"]) if "config" in ds.attrs else None),
    }


#: Columns of :func:`wall_law_csv`, with what each holds.
CSV_COLUMNS = {
    "curve": "curve label (the product's curve coordinate)",
    "distribution_id": "force distribution identifier",
    "mu": "particle-wall friction coefficient",
    "T": "rescaled tangential force T' = T/(mu <P>)",
    "V": "mean slip velocity V'(T') = V sqrt(m/(<P> d))",
    "V_se": "replica-jackknife standard error of V' at fixed T'",
    "theta": "wall granular temperature theta'(V'(T')) = theta m/(<P> d)",
    "theta_se": "replica-jackknife standard error of theta' at fixed T'",
    "region": "rule giving the value: " + ", ".join(name for name, _ in REGIONS.values()),
}


def wall_law_csv(law_ds: xr.Dataset) -> str:
    """The dense table of :func:`wall_law_dataset` as CSV text: one header row, one row per (curve, T').

    Columns: :data:`CSV_COLUMNS`. Rows at T' >= T'_C (no steady state) are left
    out; floats are written with ``repr`` (they read back exactly).
    """
    lines = [",".join(CSV_COLUMNS)]
    names = [name for name, _ in REGIONS.values()]
    T_grid = law_ds["T_grid"].values
    # Each variable read once, as an array: selecting from the dataset cell by cell costs more than writing the rows.
    values = {
        v: law_ds[v].transpose("curve", "T_grid").values
        for v in ("slip_velocity", "slip_velocity_se", "wall_temperature", "wall_temperature_se", "region")
    }
    for i, label in enumerate(law_ds["curve"].values):
        head = [_csv_text(str(label)), str(law_ds["distribution_id"].values[i]), repr(float(law_ds["mu"].values[i]))]
        for j, T in enumerate(T_grid):
            code = int(values["region"][i, j])
            if names[code] == "no_steady_state":
                continue
            cells = [
                *head,
                repr(float(T)),
                *(
                    repr(float(values[v][i, j]))
                    for v in ("slip_velocity", "slip_velocity_se", "wall_temperature", "wall_temperature_se")
                ),
                names[code],
            ]
            lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def _csv_text(text: str) -> str:
    """A CSV field: quoted when it holds a comma or a quote (curve labels such as "mu=0.45, tau=1.0")."""
    if any(ch in text for ch in ',"\n'):
        return '"' + text.replace('"', '""') + '"'
    return text
