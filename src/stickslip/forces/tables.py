"""Force tables stored apart: an empirical density's table, kept once and named by its sha256.

An empirical density (:mod:`stickslip.forces.empirical`) is a table of three
numbers a bin (``edges``, ``masses``, ``slopes``). What the pipeline carries
about a law, the rule parameters, the configuration stamps and the
attributes of points and datasets, is its compact spec
(:attr:`stickslip.forces.distributions.ForceDistribution.compact_spec`): the table's
sha256 (:func:`stickslip.forces.empirical.table_sha256`) in place of the table.
The table itself is stored

- once for the whole pipeline, as ``results/tables/<16 hex digits of its
  sha256>.nc`` (:func:`store_table`): written by the first call that sees the
  distribution, and never again, since its name is its content; the jobs that
  build the law (simulate, forces, trace, aggregate) read it
  (:func:`read_tables`);
- in each run dataset that uses it, as a ragged array
  (:func:`table_variables`), so that the dataset rebuilds its laws by itself
  (:func:`distribution_of`).

Every read checks the sha256.

Explained in docs/guide/forces.md.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

from .distributions import ForceDistribution, make_distribution
from .empirical import TABLE_KEYS, table_sha256

#: Folder of the table files, under the results folder.
FOLDER = "tables"

#: Hex digits of the sha256 in a table file's name (as in the names of points).
_NAME_DIGITS = 16


def table_path(spec: Mapping, results="results") -> str | None:
    """Where the table a compact spec names is stored (None for a spec that names none)."""
    stored = spec.get("table") if spec.get("family") == "empirical" else None
    return None if stored is None else f"{results}/{FOLDER}/{stored[:_NAME_DIGITS]}.nc"


def _read(path) -> tuple[str, dict]:
    """(recorded sha256, arrays) of a table file; ValueError naming the file if it cannot be read or does not match."""
    import netCDF4

    remedy = "delete it: the next snakemake call writes it again from the data file"
    try:
        with netCDF4.Dataset(path) as nc:
            nc.set_auto_mask(False)
            recorded = str(nc.getncattr("table_sha256"))
            arrays = {name: np.asarray(nc[name][:], dtype=float) for name in TABLE_KEYS}
    except (OSError, RuntimeError, KeyError, IndexError, AttributeError) as error:
        raise ValueError(f"{path}: not a readable force table ({error}); {remedy}") from None
    found = table_sha256(*arrays.values())
    if found != recorded or not Path(path).name.startswith(recorded[:_NAME_DIGITS]):
        raise ValueError(f"{path}: its table has sha256 {found}, not the {recorded} its name and record give; {remedy}")
    return recorded, arrays


def read_tables(paths: Iterable) -> dict[str, dict]:
    """The tables of table files, by sha256 (for ``make_distribution(spec, tables=...)``), each checked."""
    return dict(_read(path) for path in paths)


def store_table(distribution: ForceDistribution, results="results") -> Path | None:
    """Write the distribution's table file unless it is there and sound; its path (None for a law without a table).

    The name is the content, so an existing sound file is left alone (and its
    time with it); a damaged one is written again.
    """
    from ..netcdf import write_numeric_dataset

    table = distribution.table
    if table is None:
        return None
    path = Path(table_path(distribution.compact_spec, results))
    if path.exists():
        try:
            _read(path)
            return path
        except ValueError:
            pass
    contents = {
        "data_vars": {
            "edges": {
                "dims": ("edge",),
                "data": table["edges"],
                "attrs": {"long_name": "bin edges, raw force in the data's own unit"},
            },
            "masses": {
                "dims": ("bin",),
                "data": table["masses"],
                "attrs": {"long_name": "probability of each bin", "units": "1"},
            },
            "slopes": {
                "dims": ("bin",),
                "data": table["slopes"],
                "attrs": {
                    "long_name": "tilt s of the density on each bin, in [-1, 1] (stickslip.forces.empirical)",
                    "units": "1",
                },
            },
        },
        "coords": {},
        "attrs": {
            "title": f"force table of {distribution.label}",
            "table_sha256": table["sha256"],
            "distribution": json.dumps(distribution.compact_spec, sort_keys=True),
        },
    }
    write_numeric_dataset(contents, path, writer="stickslip.forces.tables.store_table")
    return path


def table_variables(distributions: Iterable[ForceDistribution]) -> dict:
    """The tables of ``distributions`` as data variables of a run dataset (a ragged array; {} if none has one).

    ``table_sha256`` and ``table_bins`` (dimension ``table``) give each table
    and its K bins; ``table_masses`` and ``table_slopes`` (``table_bin``)
    hold the K values of each table after those before it, ``table_edges``
    (``table_edge``) its K + 1 edges.
    """
    tables = {}
    for distribution in distributions:
        if distribution.table is not None:
            tables[distribution.table["sha256"]] = distribution.table
    if not tables:
        return {}
    values = list(tables.values())
    bins = np.array([t["masses"].size for t in values], dtype=np.int64)

    def ragged(name):
        return np.concatenate([t[name] for t in values])

    return {
        "table_sha256": ("table", np.array(list(tables), dtype=str), {"long_name": "sha256 of a force table"}),
        "table_bins": (
            "table",
            bins,
            {"long_name": "bins K of the force table", "units": "1", "sample_dimension": "table_bin"},
        ),
        "table_edges": (
            "table_edge",
            ragged("edges"),
            {"long_name": "force table bin edges (K + 1 a table), raw force in the data's own unit"},
        ),
        "table_masses": ("table_bin", ragged("masses"), {"long_name": "force table bin probabilities", "units": "1"}),
        "table_slopes": ("table_bin", ragged("slopes"), {"long_name": "force table bin tilts", "units": "1"}),
    }


def tables_in(ds) -> dict[str, dict]:
    """The tables a run dataset stores (:func:`table_variables`), by sha256 ({} for none)."""
    if "table_sha256" not in ds.variables:
        return {}
    edges, masses, slopes = (ds[f"table_{name}"].values for name in TABLE_KEYS)
    out, first = {}, 0
    for i, (stored, k) in enumerate(zip(ds["table_sha256"].values, ds["table_bins"].values)):
        k = int(k)
        out[str(stored)] = {
            "edges": edges[first + i : first + i + k + 1],
            "masses": masses[first : first + k],
            "slopes": slopes[first : first + k],
        }
        first += k
    return out


def distribution_of(ds) -> ForceDistribution:
    """The force distribution of one curve of a run dataset: its ``distribution_spec``, with the dataset's tables."""
    return make_distribution(json.loads(str(ds["distribution_spec"].values)), "distribution_spec", tables_in(ds))
