"""Assembling the pipeline's datasets: force tables and the run dataset.

The run dataset puts all points of a run on named dimensions: one per grid
axis that has more than one value (in the order of :data:`grid.AXES`), then
``T`` and ``replica``; axes with a single value are scalar coordinates. It
holds the per-replica statistics of every point and their pooling over
replicas (:func:`stickslip.simulation.pooling.pooled_statistics`), and the tables of
its empirical densities (:mod:`stickslip.forces.tables`).
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from .. import provenance
from ..forces.distributions import DEFAULT_STREAM, ForceDistribution
from ..forces.tables import table_variables
from ..parallel import map_ordered
from ..simulation.grid import AXES, RunGrid
from ..simulation.pooling import pooled_statistics
from .integrity import REMEDY, read_verified_parts

_ONE = "1"

_AXIS_ATTRS = {
    "distribution": {"long_name": "force distribution (label in the run's config)"},
    "fluctuating": {"long_name": "fluctuating force (P normal, T tangential)"},
    "integrator": {"long_name": "integrator of the equation of motion (exact, or euler-<dt>)"},
    "tau": {"long_name": "rearrangement time between force nodes, t'", "units": _ONE},
    "mu": {"long_name": "particle-wall friction coefficient mu", "units": _ONE},
    "intervals": {"long_name": "rearrangement intervals averaged per replica", "units": _ONE},
    "burn_in": {"long_name": "intervals discarded per replica", "units": _ONE},
    "replicas": {"long_name": "replicas simulated per point", "units": _ONE},
    "seed": {"long_name": "base seed of the replica streams", "units": _ONE},
    "T": {"long_name": "rescaled tangential force T' = T/(mu <P>)", "units": _ONE},
}

_POOLED = {
    "V": ("velocity_mean_pooled", "mean slip velocity <V'> over all replicas"),
    "V_se": ("velocity_mean_se", "standard error of <V'> from the replica spread"),
    "theta": ("temperature_pooled", "wall granular temperature theta' over all replicas"),
    "theta_se": ("temperature_se", "standard error of theta' from the replica spread"),
}


def data_histogram(distribution: ForceDistribution) -> tuple[np.ndarray, np.ndarray] | None:
    """The histogram of the data behind an empirical density from samples, on bins of equal probability.

    The density of family ``empirical`` from samples (:mod:`stickslip.forces.empirical`)
    is piecewise linear on K quantile bins of the data, ten samples a bin by
    default: exact, and as noisy as ten samples a bin make it. A reader
    expects the data as a histogram, so its quantile bins are grouped, g =
    round(sqrt(K)) consecutive ones a bar (about sqrt(K) bars, the last takes
    what is left). The bars' edges are quantile edges of the data, so each
    bar's probability is the fraction of the data inside it, exactly.

    Parameters
    ----------
    distribution : ForceDistribution
        Unit-mean distribution of the fluctuating force.

    Returns
    -------
    (edges, density) or None
        ``edges`` (M + 1,) in units of the mean force and ``density`` (M,),
        each bar's probability over its width; None for any other density
        (an analytic law, or a histogram the user gave, which is its own data).
    """
    table = distribution.table
    if table is None or distribution.spec.get("kind", "samples") != "samples":
        return None
    masses = np.asarray(table["masses"], dtype=float)
    group = max(1, round(np.sqrt(masses.size)))
    cumulative = np.concatenate(([0.0], np.cumsum(masses)))
    levels = cumulative[np.unique(np.append(np.arange(0, masses.size + 1, group), masses.size))]
    levels /= levels[-1]
    # The quantile edges in P' (the law's cdf inverted): its cdf is exact at them.
    low, high = distribution.support
    f = np.linspace(low, high, 200_001)
    edges = np.interp(levels, distribution.cdf(f), f)
    return edges, np.diff(levels) / np.diff(edges)


def tabulate_distribution(
    distribution: ForceDistribution,
    *,
    label: str,
    sample_size: int,
    bins: int,
    f_max: float,
    seed: int,
    stream: int = DEFAULT_STREAM,
) -> xr.Dataset:
    """Pdf and cdf on a grid, and the histogram and moments of an exact sample.

    Parameters
    ----------
    distribution : ForceDistribution
        Unit-mean distribution of the fluctuating force.
    label : str
        The distribution's label in the run's config.
    sample_size : int
        Number of forces drawn with the pipeline's sampler.
    bins : int
        Histogram bins on [0, f_max].
    f_max : float
        Upper end of the table, in units of the mean force.
    seed : int
        Seed of the sample.
    stream : int
        Force stream version whose sampler draws it (the run's,
        :data:`stickslip.forces.distributions.STREAMS`).

    Returns
    -------
    xarray.Dataset
        Dims ``f`` (pdf, cdf) and ``bin`` (histogram as a density); the
        coordinate ``bin`` holds the bin centres, and its CF bounds variable
        ``bin_bounds(bin, nv)`` the lower and upper edge of each bin; exact
        and sample moments in the attributes.
    """
    f = np.linspace(0.0, f_max, 1001)
    sample = distribution.sample(np.random.default_rng(seed), sample_size, stream)
    edges = np.linspace(0.0, f_max, bins + 1)
    counts, _ = np.histogram(sample, bins=edges)
    density = counts / (sample_size * np.diff(edges))
    data = data_histogram(distribution)
    data_variables = {}
    if data is not None:
        data_edges, data_density = data
        data_variables = {
            "data_histogram": (
                "data_bin",
                data_density,
                {
                    "long_name": "density of the data behind the empirical law, on bins of equal probability",
                    "units": _ONE,
                },
            ),
            "data_bin_bounds": (("data_bin", "nv"), np.column_stack((data_edges[:-1], data_edges[1:]))),
        }
    ds = xr.Dataset(
        {
            "pdf": ("f", distribution.pdf(f), {"long_name": "probability density of P'", "units": _ONE}),
            "cdf": ("f", distribution.cdf(f), {"long_name": "cumulative distribution of P'", "units": _ONE}),
            "histogram": ("bin", density, {"long_name": "sample density (counts / (n bin width))", "units": _ONE}),
            # CF's form of bin edges: a bounds variable (bin, nv) that the coordinate names in
            # "bounds". It inherits the coordinate's metadata; CF asks for no attributes of its own.
            "bin_bounds": (("bin", "nv"), np.column_stack((edges[:-1], edges[1:]))),
            **data_variables,
        },
        coords={
            "f": ("f", f, {"long_name": "force over its mean P'", "units": _ONE}),
            "bin": (
                "bin",
                0.5 * (edges[:-1] + edges[1:]),
                {
                    "long_name": "centre of the histogram bin, force over its mean P'",
                    "units": _ONE,
                    "bounds": "bin_bounds",
                },
            ),
        },
        attrs={
            "title": f"force distribution {label!r}: pdf, cdf and the histogram of a sample",
            "label": label,
            "distribution": json.dumps(distribution.compact_spec, sort_keys=True),
            "distribution_label": distribution.label,
            "mean": distribution.mean,
            "variance": distribution.variance,
            "support_low": float(distribution.support[0]),
            "support_high": float(distribution.support[1]),
            "sample_size": sample_size,
            "sample_mean": float(sample.mean()),
            "sample_variance": float(sample.var(ddof=1)),
            "sample_above_f_max": int((sample > f_max).sum()),
            "seed": seed,
        },
    )
    if data is not None:
        ds = ds.assign_coords(
            data_bin=(
                "data_bin",
                0.5 * (data_edges[:-1] + data_edges[1:]),
                {
                    "long_name": "centre of a data bin of equal probability, force over its mean P'",
                    "units": _ONE,
                    "bounds": "data_bin_bounds",
                },
            )
        )
        ds.attrs["data_bins"] = int(data_density.size)
    return ds


def combine_points(point_datasets: list, grid: RunGrid, config: dict) -> xr.Dataset:
    """The run dataset from its points, given in the order of ``grid.points()``.

    Points with fewer replicas than the largest replica count of the run are
    padded with NaN along ``replica`` (so ``stick_count`` is stored as float).

    Parameters
    ----------
    point_datasets : list of xarray.Dataset or dict
        Each point as a dataset, or in ``xarray.Dataset.to_dict``'s form with
        arrays as data (:func:`stickslip.products.integrity.read_verified_parts`,
        what the aggregate job reads: no dataset is built per point).
    grid : RunGrid
        The run's grid.
    config : dict
        The run's config (its description and provenance).
    """
    points = grid.points()
    if len(points) != len(point_datasets):
        raise ValueError(f"{len(point_datasets)} point datasets for {len(points)} points of run {grid.name!r}")
    parts = [_parts(ds) for ds in point_datasets]
    dims = [*grid.curve_dims, "T", "replica"]
    shape = [len(grid.axes[a]) for a in grid.curve_dims] + [len(grid.axes["T"]), max(grid.axes["replicas"])]
    names = list(parts[0]["data_vars"])
    arrays = {name: np.full(shape, np.nan) for name in names}
    index_of = {a: {v: i for i, v in enumerate(grid.axes[a])} for a in AXES}
    label_of = {ident: label for label, ident in grid.distribution_ids.items()}
    commits = set()
    for point, part in zip(points, parts):
        T, mu = float(_values(part, "T")[0]), float(_values(part, "mu"))
        if T != point.T or mu != point.mu:
            raise ValueError(
                f"point dataset does not match {point.path}: it holds T' = {T!r}, "
                f"mu = {mu!r} (a point moved or copied to this name); {REMEDY}"
            )
        values = {a: getattr(point, a) for a in AXES} | {"distribution": label_of[point.distribution]}
        where = tuple(index_of[a][values[a]] for a in grid.curve_dims) + (index_of["T"][point.T],)
        for name in names:
            row = part["data_vars"][name]["data"][0]
            arrays[name][where + (slice(0, len(row)),)] = row
        commits.add(part["attrs"].get("git_commit", "unknown"))

    data_vars = {name: (dims, arrays[name], dict(parts[0]["data_vars"][name]["attrs"])) for name in names}
    coords = {a: (a, _coordinate(grid, a), _AXIS_ATTRS[a]) for a in grid.curve_dims + ["T"]}
    coords["replica"] = ("replica", np.arange(shape[-1]), {"long_name": "replica index", "units": _ONE})
    for a in AXES:
        if a not in grid.curve_dims and a != "T":
            coords[a] = ((), _coordinate(grid, a)[0], _AXIS_ATTRS[a])
    # Compact specs; the tables of empirical densities once, as data (stickslip.forces.tables).
    specs = [json.dumps(grid.distributions[label].compact_spec, sort_keys=True) for label in grid.axes["distribution"]]
    data_vars |= table_variables(grid.distributions[label] for label in grid.axes["distribution"])
    variances = [grid.distributions[label].variance for label in grid.axes["distribution"]]
    if "distribution" in grid.curve_dims:
        coords["distribution_spec"] = (
            "distribution",
            specs,
            {"long_name": "canonical spec of the distribution (JSON)"},
        )
        coords["distribution_variance"] = (
            "distribution",
            variances,
            {"long_name": "variance of the unit-mean force", "units": _ONE},
        )
    else:
        coords["distribution_spec"] = ((), specs[0], {"long_name": "canonical spec of the distribution (JSON)"})
        coords["distribution_variance"] = (
            (),
            variances[0],
            {"long_name": "variance of the unit-mean force", "units": _ONE},
        )
    ds = xr.Dataset(data_vars, coords=coords)
    ds = add_pooled_statistics(ds)
    ds.attrs = {
        "title": f"stickslip run {grid.name!r}: stick-slip statistics per point and replica",
        "run": grid.name,
        "description": config.get("description", ""),
        "seed_derivation": parts[0]["attrs"]["seed_derivation"],
        # As on the points: present only for a stream other than 1.
        **({"force_stream": grid.stream} if grid.stream != 1 else {}),
        "point_git_commits": ",".join(sorted(commits)),
        **provenance.attributes(config),
    }
    return ds


def read_run_points(paths, workers: int = 1) -> list[dict]:
    """A run's points, read and verified over ``workers`` processes, in the form :func:`combine_points` takes.

    Each point's file is read and checked whole
    (:func:`stickslip.products.integrity.read_verified_parts`). The first
    point is returned whole; of the others only what :func:`combine_points`
    reads of every point (the values, and the commit that simulated it), so
    that the workers send back a fraction of what they read.

    Parameters
    ----------
    paths : sequence of str or Path
        The point files, in the order of the run's grid (``grid.points()``).
    workers : int
        Processes that read them.

    Raises
    ------
    stickslip.products.integrity.CorruptPoint
        For a damaged or misnamed point, naming it.
    """
    paths = list(paths)
    if not paths:
        return []
    return [read_verified_parts(paths[0]), *map_ordered(_point_values, paths[1:], workers)]


def _point_values(path) -> dict:
    """A point read and verified, reduced to what :func:`combine_points` reads of every point but the first."""
    part = read_verified_parts(path)
    commit = {"git_commit": part["attrs"]["git_commit"]} if "git_commit" in part["attrs"] else {}
    return {
        "coords": {name: {"data": variable["data"]} for name, variable in part["coords"].items()},
        "data_vars": {name: {"data": variable["data"]} for name, variable in part["data_vars"].items()},
        "attrs": commit,
    }


def _parts(point) -> dict:
    """A point in ``xarray.Dataset.to_dict``'s form, arrays as data (a dataset converted, a dict as it is)."""
    if not isinstance(point, xr.Dataset):
        return point
    return point.to_dict(data="array")


def _values(part: dict, name: str) -> np.ndarray:
    """The values of a variable of a point in :func:`_parts`' form, a coordinate or not (as ``ds[name].values``)."""
    variable = part["coords"].get(name) or part["data_vars"][name]
    return np.asarray(variable["data"])


def _coordinate(grid: RunGrid, axis: str) -> np.ndarray:
    values = grid.axes[axis]
    return np.asarray(values, dtype=str if axis in ("distribution", "fluctuating", "integrator") else None)


def add_pooled_statistics(ds: xr.Dataset) -> xr.Dataset:
    """Add the pooled <V'> and theta' (and their standard errors) along ``replica``.

    Replicas that are NaN (padding) are left out of each point's pooling.
    """
    velocity_mean = ds["velocity_mean"].values  # (*curve dims, T, replica)
    velocity_square_mean = ds["velocity_square_mean"].values
    out = {key: np.full(velocity_mean.shape[:-1], np.nan) for key in _POOLED}
    for curve in np.ndindex(velocity_mean.shape[:-2]):
        present = np.isfinite(velocity_mean[curve]).all(axis=0)
        pooled = pooled_statistics(velocity_mean[curve][:, present], velocity_square_mean[curve][:, present])
        for key in out:
            out[key][curve] = pooled[key]
    dims = ds["velocity_mean"].dims[:-1]
    for key, (name, long_name) in _POOLED.items():
        ds[name] = (dims, out[key], {"long_name": long_name, "units": _ONE})
    return ds


def curve_dims(ds: xr.Dataset) -> list[str]:
    """Dimensions of the per-replica variables other than T and replica."""
    return [d for d in ds["velocity_mean"].dims if d not in ("T", "replica")]
