"""reconcile.nc and reconcile.csv: the ranked readings of a reconciliation run (:func:`stickslip.analysis.reconciliation.reconcile.reconcile_run`), as a dataset and a plain CSV table."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ...model.constants import COMPARED
from .mu_matching import LAW_CONVENTIONS, READING_DIMENSIONS, SCALABLE

#: The long name of each statistic of a constant, in its variables' ``long_name``.
_LONG_NAMES = {
    "estimate": "estimate",
    "ci_low": "ci low",
    "ci_high": "ci high",
    "se": "bootstrap standard error",
}


def readings_dataset(ranked: list[dict], *, run: str, settings: dict) -> xr.Dataset:
    """The ranked readings on one dimension ``reading`` (point-estimate order), self-describing.

    ``rank`` is the rank of :func:`stickslip.analysis.reconciliation.ranking.ties`
    (tied readings share it); intervals, standard errors and the distance
    spread are NaN for the readings that were not bootstrapped (those no
    report shows). The attributes name the ``run`` and hold its
    reconciliation ``settings`` as JSON.
    """
    n = len(ranked)
    coords = {
        "reading": (
            "reading",
            np.arange(1, n + 1),
            {"long_name": "position of the reading in the ranking on point estimates", "units": "1"},
        )
    }
    for d in READING_DIMENSIONS:
        coords[d] = ("reading", np.array([str(r[d]) for r in ranked]), {"long_name": f"reading: {d}"})
    data = {}

    def column(values: list, long_name: str, dtype=None) -> tuple:
        """A variable along the readings, dimensionless."""
        return "reading", np.array(values, dtype=dtype), {"long_name": long_name, "units": "1"}

    for name in COMPARED:
        for where, key in (("simulated", "at_simulated_mu"), ("best", "at_best_mu")):
            for k in ("estimate", "ci_low", "ci_high", "se"):
                data[f"{name}_{k}_{where}_mu"] = column(
                    [r[key][name][k] for r in ranked], f"{name} {_LONG_NAMES[k]} at the {where} mu"
                )
        data[f"{name}_rounds_to_paper"] = column(
            [r["within"][name] for r in ranked], f"1 if {name} rounds to the paper's value at the best mu", np.int8
        )
    for name in SCALABLE:
        data[f"mu_matching_{name}"] = column(
            [r["mu_matching"][name] for r in ranked], f"mu at which {name} equals the paper's value"
        )
    for law in LAW_CONVENTIONS:
        data[f"chi2_dof_{law}"] = column([r["goodness"][law] for r in ranked], f"chi^2/dof of the reading's {law} fit")
    data["rank"] = column([r["rank"] for r in ranked], "rank of the reading (tied readings share one)")
    data["tied"] = column([r["tied"] for r in ranked], "1 if the reading shares its rank with another", np.int8)
    data["distance_spread"] = column(
        [r["distance_spread"] for r in ranked], "bootstrap standard deviation of the distance at the best mu"
    )
    data["count"] = column([r["count"] for r in ranked], "constants rounding to the paper's values at the best mu")
    data["distance"] = column(
        [r["distance"] for r in ranked], "distance to the paper at the best mu, in rounding units"
    )
    data["best_mu"] = column([r["mu"] for r in ranked], "best mu (largest count, then smallest distance)")
    data["mu_range_low"] = column([r["mu_ranges"][0][0] for r in ranked], "lowest mu reaching the best count")
    data["mu_range_high"] = column([r["mu_ranges"][-1][1] for r in ranked], "highest mu reaching the best count")
    data["joint_mu"] = column([r["joint_mu"] for r in ranked], "mu of smallest distance to the paper")
    data["joint_distance"] = column(
        [r["joint_distance"] for r in ranked], "distance to the paper at the joint mu, in rounding units"
    )
    data["mu_simulated"] = column([r["mu_simulated"] for r in ranked], "friction coefficient of the simulation")
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "title": "Readings of the paper's method ranked against its constants",
            "run": run,
            "settings": json.dumps(settings, sort_keys=True),
        },
    )


def readings_csv(ranked: list[dict]) -> str:
    """Every reading as one CSV row (rank order)."""
    header = ["rank", "tied", *READING_DIMENSIONS, "count", "distance", "distance_spread", "best_mu", "mu_ranges"]
    header += ["joint_mu", "joint_distance"]
    header += [f"{n}_{k}" for n in COMPARED for k in ("best_mu", "ci_low", "ci_high", "simulated_mu")]
    header += [f"chi2_dof_{law}" for law in LAW_CONVENTIONS]
    rows = [",".join(header)]
    for r in ranked:
        cells = [
            r["rank"],
            int(r["tied"]),
            *(f'"{r[d]}"' for d in READING_DIMENSIONS),
            r["count"],
            f"{r['distance']:.6g}",
            f"{r['distance_spread']:.6g}",
            f"{r['mu']:.6g}",
            '"' + " ".join(f"[{a:.4g}, {b:.4g}]" for a, b in r["mu_ranges"]) + '"',
            f"{r['joint_mu']:.6g}",
            f"{r['joint_distance']:.6g}",
        ]
        for n in COMPARED:
            best, sim = r["at_best_mu"][n], r["at_simulated_mu"][n]
            cells += [
                f"{best['estimate']:.6g}",
                f"{best['ci_low']:.6g}",
                f"{best['ci_high']:.6g}",
                f"{sim['estimate']:.6g}",
            ]
        cells += [f"{r['goodness'][law]:.6g}" for law in LAW_CONVENTIONS]
        rows.append(",".join(str(c) for c in cells))
    return "\n".join(rows) + "\n"
