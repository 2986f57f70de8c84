# The paper's figures 1-4, their residuals and the force distributions, each as
# PDF and PNG, all drawn by one job per run: a figure job's cost is mostly its
# interpreter and imports, so one process for the seven costs about what two or
# three of them did alone. So it redraws the seven whatever changed: a change of
# the trace or of the force tables alone redraws six figures more than it must,
# and anything the dataset or the fits change redrew four of them anyway.
# (A rule's outputs are fixed, so the scan figures, one per scan axis, are a job
# of their own, and the limits figures, which only some runs make, are drawn by
# the limits job.)


def figure_outputs(name, caption):
    """A figure's PDF and PNG, both report items."""
    return {
        "pdf": report(
            f"results/{{run}}/figures/{name}.pdf", caption=caption, category="{run}", subcategory="figures (PDF)"
        ),
        "png": report(f"results/{{run}}/figures/{name}.png", caption=caption, category="{run}", subcategory="figures"),
    }


#: The report caption of each figure in FIGURES (stickslip.workflow.products).
FIGURE_CAPTIONS = {
    "fig1_schematic": "fig1.rst",
    "fig2_dynamics": "fig2.rst",
    "fig3_velocity_temperature": "fig3.rst",
    "fig3_residuals": "fig3_residuals.rst",
    "fig4_boundary_conditions": "fig4.rst",
    "fig4_residuals": "fig4_residuals.rst",
    "forces": "forces.rst",
    "wall_friction_mu_of_I": "wall_friction_mu_of_I.rst",
    "phase_durations": "phase_durations.rst",
    "sliding_velocity": "sliding_velocity.rst",
}


rule phases:
    """Long exact trajectories at a few T' (trace.phases): stuck and sliding durations, V' while sliding."""
    input:
        stamp=config_stamp("trace"),
        tables=lambda w: table_inputs(trace_settings(w)["spec"]),
        code=code_stamp("phases"),
    output:
        "results/{run}/phases.nc",
    log:
        "results/logs/{run}/phases.log",
    benchmark:
        "results/benchmarks/{run}/phases.tsv"
    # The figures wait for it, at the end of the longest path (dataset, fits, figures).
    priority: 1
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        settings=trace_settings,
        code=CODE["phases"],
    script:
        "../scripts/phases.py"


rule figures:
    """Figures 1-4 (figure 4 for the first curve), the residuals of their fits, and the force distributions.

    With a reconciliation named (compare.reconciliation), figures 3 and 4 also
    draw the paper's laws at its best reading's mu, moved to the run's mu.
    """
    input:
        unpack(reconciliation_input),
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
        trace="results/{run}/trace.nc",
        phases="results/{run}/phases.nc",
        forces=lambda w: expand("results/{run}/forces/{label}.nc", run=w.run, label=run_grid(w).axes["distribution"]),
        stamp=config_stamp("fit"),
        code=code_stamp("figures"),
    output:
        **{
            f"{name}_{fmt}": item
            for name in FIGURES
            for fmt, item in figure_outputs(name, f"../report/{FIGURE_CAPTIONS[name]}").items()
        },
    log:
        "results/logs/{run}/figures.log",
    benchmark:
        "results/benchmarks/{run}/figures.tsv"
    # The last step of the longest path (dataset, fits, figures): before the jobs beside it.
    priority: 2
    threads: 1
    params:
        settings=lambda w: run_config(w)["fit"],
        code=CODE["figures"],
    script:
        "../scripts/figures.py"
