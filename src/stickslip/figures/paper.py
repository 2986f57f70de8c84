"""The paper's figures of one run: figures 1-4, the residuals beside figures 3 and 4, the force distributions, and the plots the paper implies.

:func:`paper_figures` names every figure of a run and how to build it. The
figures themselves are drawn in :mod:`stickslip.figures.dynamics` (figures 1
and 2), :mod:`stickslip.figures.slip` (figures 3 and 4),
:mod:`stickslip.figures.residuals`,
:mod:`stickslip.figures.force_distributions` and
:mod:`stickslip.figures.stick_slip` (T'(V') beside mu(I), the stick and slip
durations, V' while sliding).

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import functools

from .dynamics import figure_dynamics, figure_schematic
from .force_distributions import figure_forces
from .residuals import figure_residuals_boundary_conditions, figure_residuals_velocity_temperature
from .slip import figure_boundary_conditions, figure_velocity_temperature
from .stick_slip import figure_mu_of_I, figure_phase_durations, figure_sliding_velocity


def paper_figures(
    curves: list[dict],
    trace,
    force_tables: list,
    *,
    mu_s: float,
    mu_2: float,
    phases,
    paper_mu: float | None = None,
) -> dict:
    """The paper's figures 1-4, the residuals beside figures 3 and 4, and the force distributions of one run.

    Parameters
    ----------
    curves : list of dict
        The run's curves (:func:`stickslip.analysis.comparison.paper.curve_plot_data`); figure 4
        and its residuals show the first.
    trace : xarray.Dataset
        The run's trace, for figure 2.
    force_tables : list of xarray.Dataset
        The run's force tables, for the force distributions.
    mu_s, mu_2 : float
        mu_s and mu_2 of mu(I) (:func:`stickslip.analysis.mu_s_of`), for figure 4
        and for T'(V') beside mu(I).
    phases : xarray.Dataset
        The run's stick and slip phases (:func:`stickslip.simulation.phases.phase_statistics`),
        for the distributions of their durations and of V' while sliding.
    paper_mu : float, optional
        The best reading's mu of the reconciliation the run names: figures 3
        and 4 also draw the paper's laws moved from it to the run's mu.

    Returns
    -------
    dict of str to callable
        Product name (``results/<run>/figures/<name>.pdf`` and ``.png``) ->
        function of no arguments that builds the figure, for :func:`save_figures`.
    """
    first = curves[0]
    mu = first["parameters"]["mu"]
    return {
        "fig1_schematic": figure_schematic,
        "fig2_dynamics": functools.partial(figure_dynamics, trace),
        "fig3_velocity_temperature": functools.partial(figure_velocity_temperature, curves, paper_mu=paper_mu),
        "fig3_residuals": functools.partial(figure_residuals_velocity_temperature, curves),
        "fig4_boundary_conditions": functools.partial(
            figure_boundary_conditions,
            first,
            mu_s_ratio=mu_s / mu,
            mu_2_ratio=mu_2 / mu,
            slip_length=first["navier"]["slip_length"],
            T_yield=first["navier"]["T_yield"],
            paper_mu=paper_mu,
        ),
        "fig4_residuals": functools.partial(figure_residuals_boundary_conditions, first),
        "forces": functools.partial(figure_forces, force_tables),
        "wall_friction_mu_of_I": functools.partial(figure_mu_of_I, curves, mu_s=mu_s, mu_2=mu_2),
        "phase_durations": functools.partial(figure_phase_durations, phases),
        "sliding_velocity": functools.partial(figure_sliding_velocity, phases),
    }
