"""What each run of the pipeline makes: its products, by the job that makes them.

``rule all`` asks for every product of every run of a call; the plan counts
the jobs that make those still to make (:func:`stickslip.workflow.planning.run_jobs`).
A new kind of product is one more block in :func:`run_products`.
"""

from __future__ import annotations

#: The figures one job (rule figures) draws for each run, each as PDF and PNG.
FIGURES = [
    "fig1_schematic",
    "fig2_dynamics",
    "fig3_velocity_temperature",
    "fig3_residuals",
    "fig4_boundary_conditions",
    "fig4_residuals",
    "forces",
    "wall_friction_mu_of_I",
    "phase_durations",
    "sliding_velocity",
]
#: The figures of the flows (rule flows_figures, from flows.nc), each as PDF and PNG.
FLOW_FIGURES = ("flows_profiles", "flows_chute", "flows_navier", "flows_gain")
#: Job -> the jobs whose products it reads, beside the dataset: it reruns when one of them does.
READS = {"flows_figures": ("flows",)}
#: Jobs that do not read the run's dataset: a change of its points does not rerun them.
WITHOUT_DATASET = ("resolved_config",)


def _figures(name: str, *stems: str) -> list[str]:
    return [f"results/{name}/figures/{stem}.{ext}" for stem in stems for ext in ("pdf", "png")]


def run_products(name: str, config: dict, grid) -> dict[str, list[str]]:
    """Every product of one run, by the job that makes it: what ``rule all`` asks for of it.

    A reconciliation run's products are its dataset and its reconciliation:
    its readings' constants, figures and wall laws would repeat, reading by
    reading, what reconcile.md ranks (the run of the best reading gives them).

    Parameters
    ----------
    name : str
        The run's name.
    config : dict
        The run's resolved config.
    grid : stickslip.simulation.grid.RunGrid
        The run's grid.

    Returns
    -------
    dict
        Job (its rule's name, and for a job per value its value) -> the
        product files it makes, under ``results/``.
    """
    products = {
        "aggregate": [f"results/{name}/dataset.nc"],
        "resolved_config": [f"results/{name}/config.yaml"],
    }
    if config["reconcile"]["enabled"]:
        products["reconcile"] = [f"results/{name}/reconcile.{ext}" for ext in ("md", "json", "csv", "nc")]
        products["figure_reconcile"] = _figures(name, "reconcile_constants")
        return products
    products["fit"] = [f"results/{name}/fits.json"]
    products["compare"] = [f"results/{name}/comparison.md"]
    products["wall_law"] = [f"results/{name}/wall_law.{ext}" for ext in ("nc", "csv")]
    products["figures"] = _figures(name, *FIGURES)
    if grid.curve_dims or config["summary"]["coulomb_limit"]:
        products["summary"] = [f"results/{name}/summary.{ext}" for ext in ("md", "json")]
        # Against the variance too when only the distribution changes (several axes would mix up the series).
        axes = grid.curve_dims + (["distribution_variance"] if grid.curve_dims == ["distribution"] else [])
        for axis in axes:
            products[f"figure_constants {axis}"] = _figures(name, f"constants_{axis}")
        if config["summary"]["coulomb_limit"]:
            products["figure_coulomb_limit"] = _figures(name, "coulomb_limit")
    if config["limits"]["enabled"]:
        products["limits"] = [f"results/{name}/limits.{ext}" for ext in ("md", "json", "nc")]
        products["limits"] += _figures(name, "local_exponents", "limits_law")
    if config["flows"]["enabled"]:
        products["flows"] = [f"results/{name}/flows.{ext}" for ext in ("nc", "md")]
        products["flows_figures"] = _figures(name, *FLOW_FIGURES)
    return products


def figure_inputs(name: str, config: dict, grid) -> dict[str, list[str]]:
    """The jobs of a run that only its figures job reads, by job: its force tables, trace and phases (none in a reconciliation)."""
    if config["reconcile"]["enabled"]:
        return {}
    jobs = {f"forces {label}": [f"results/{name}/forces/{label}.nc"] for label in grid.distributions}
    return jobs | {"trace": [f"results/{name}/trace.nc"], "phases": [f"results/{name}/phases.nc"]}
