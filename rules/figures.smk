# The paper's figures 1-4 and the force distributions, each as PDF and PNG.


rule figure_schematic:
    """Figure 1: the particle on the plane with P, T, V and the friction F."""
    output:
        **figure_outputs("fig1_schematic", "../report/fig1.rst"),
    log:
        "results/logs/{run}/figure_schematic.log",
    benchmark:
        "results/benchmarks/{run}/figure_schematic.tsv"
    threads: 1
    params:
        code=code_digest(SCRIPTS / "figure_schematic.py"),
    script:
        "../scripts/figure_schematic.py"


rule figure_dynamics:
    """Figure 2: P'(t) against the threshold T', and V'(t), with the stuck periods."""
    input:
        "results/{run}/trace.nc",
    output:
        **figure_outputs("fig2_dynamics", "../report/fig2.rst"),
    log:
        "results/logs/{run}/figure_dynamics.log",
    benchmark:
        "results/benchmarks/{run}/figure_dynamics.tsv"
    threads: 1
    params:
        code=code_digest(SCRIPTS / "figure_dynamics.py"),
    script:
        "../scripts/figure_dynamics.py"


rule figure_velocity_temperature:
    """Figure 3: <V'> against T' with the eq1 fit; theta' against <V'> with the eq2 fit."""
    input:
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
    output:
        **figure_outputs("fig3_velocity_temperature", "../report/fig3.rst"),
    log:
        "results/logs/{run}/figure_velocity_temperature.log",
    benchmark:
        "results/benchmarks/{run}/figure_velocity_temperature.tsv"
    threads: 1
    params:
        code=code_digest(SCRIPTS / "figure_velocity_temperature.py"),
    script:
        "../scripts/figure_velocity_temperature.py"


rule figure_boundary_conditions:
    """Figure 4: V' against T' for no-slip, Coulomb, the Navier laws and the simulation."""
    input:
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
        stamp=config_stamp("fit"),
    output:
        **figure_outputs("fig4_boundary_conditions", "../report/fig4.rst"),
    log:
        "results/logs/{run}/figure_boundary_conditions.log",
    benchmark:
        "results/benchmarks/{run}/figure_boundary_conditions.tsv"
    threads: 1
    params:
        settings=lambda w: run_config(w)["fit"],
        code=code_digest(SCRIPTS / "figure_boundary_conditions.py"),
    script:
        "../scripts/figure_boundary_conditions.py"


rule figure_forces:
    """The run's force distributions and the histograms of their samples."""
    input:
        lambda w: expand("results/{run}/forces/{label}.nc", run=w.run, label=run_grid(w).axes["distribution"]),
    output:
        **figure_outputs("forces", "../report/forces.rst"),
    log:
        "results/logs/{run}/figure_forces.log",
    benchmark:
        "results/benchmarks/{run}/figure_forces.tsv"
    threads: 1
    params:
        code=code_digest(SCRIPTS / "figure_forces.py"),
    script:
        "../scripts/figure_forces.py"


rule figure_residuals_velocity_temperature:
    """Beside figure 3: eq1 and eq2 residuals over their standard errors against T', with chi^2/dof."""
    input:
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
    output:
        **figure_outputs("fig3_residuals", "../report/fig3_residuals.rst"),
    log:
        "results/logs/{run}/figure_residuals_velocity_temperature.log",
    benchmark:
        "results/benchmarks/{run}/figure_residuals_velocity_temperature.tsv"
    threads: 1
    params:
        code=code_digest(SCRIPTS / "figure_residuals_velocity_temperature.py"),
    script:
        "../scripts/figure_residuals_velocity_temperature.py"


rule figure_residuals_boundary_conditions:
    """Beside figure 4: the Navier fits' residuals over their standard errors against T', with chi^2/dof."""
    input:
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
    output:
        **figure_outputs("fig4_residuals", "../report/fig4_residuals.rst"),
    log:
        "results/logs/{run}/figure_residuals_boundary_conditions.log",
    benchmark:
        "results/benchmarks/{run}/figure_residuals_boundary_conditions.tsv"
    threads: 1
    params:
        code=code_digest(SCRIPTS / "figure_residuals_boundary_conditions.py"),
    script:
        "../scripts/figure_residuals_boundary_conditions.py"
