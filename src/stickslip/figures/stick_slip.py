"""The plots the paper implies: T'(V') beside mu(I), the stick and slip durations, and V' while sliding.

:func:`figure_mu_of_I` sets the wall law T'(V') on a logarithmic V' axis
beside the bulk law mu(I)/mu, the paper's remark that the two curves have
the same shape; :func:`figure_phase_durations` and
:func:`figure_sliding_velocity` draw the distributions of
:func:`stickslip.simulation.phases.phase_statistics`. The laws come from
:mod:`stickslip.model.laws`, the look from :mod:`stickslip.figures.style`.

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ..model import laws
from .style import (
    PANEL_HEIGHT,
    as_array,
    curve_style,
    drawn_curves,
    legend_above,
    loggable,
    new_figure,
    panel_label,
    styled,
)

#: The V' (and I) axis of the wall and bulk laws, over the decades the simulation spans and past them.
_V_GRID = np.geomspace(1e-6, 1e3, 600)


@styled
def figure_mu_of_I(curves: list[dict], *, mu_s: float, mu_2: float, I0: float = laws.JOP_I0) -> Figure:
    """T'(V') of the simulation on a logarithmic V' axis beside mu(I)/mu (the paper's remark on their shapes).

    Parameters
    ----------
    curves : list of dict
        As for :func:`stickslip.figures.slip.figure_velocity_temperature`,
        each with ``parameters["mu"]``.
    mu_s, mu_2, I0 : float
        The constants of mu(I) (:func:`stickslip.model.laws.mu_of_I`), I taken as V'.

    Returns
    -------
    matplotlib.figure.Figure
        Top: T' against V' (points and eq. (1) fit) and mu(I)/mu against I,
        the run's mu. Bottom: the same, each law scaled to run from 0 to 1
        over its range (T' itself; (mu(I) - mu_s)/(mu_2 - mu_s) = I/(I + I_0)),
        so that only their shapes differ.
    """
    curves, note = drawn_curves(curves)
    fig, (ax, ax_shape) = new_figure(2, height=2 * PANEL_HEIGHT + 0.8, sharex=True)
    for index, curve in enumerate(curves):
        color, marker = curve_style(index)
        T, V = as_array(curve["T"]), as_array(curve["V"])
        shown = loggable(V) & np.isfinite(T)
        name = curve["label"] or "simulation"
        for panel in (ax, ax_shape):
            panel.plot(V[shown], T[shown], marker, color=color, markerfacecolor="white", markeredgewidth=0.8,
                       label=rf"{name}: $T'$ against $\langle V'\rangle$" if panel is ax else None)  # fmt: skip
            if curve.get("eq1") is not None:
                fit = laws.velocity_force_law(np.linspace(0.0, 0.999, 2000), curve["eq1"]["alpha"], curve["eq1"]["c1"])
                panel.plot(fit, np.linspace(0.0, 0.999, 2000), color=color, linewidth=1.0,
                           label="eq. (1) fit" if panel is ax and index == 0 else None)  # fmt: skip
    for index, mu in enumerate(dict.fromkeys(float(c["parameters"]["mu"]) for c in curves)):
        ax.plot(
            _V_GRID,
            laws.mu_of_I(_V_GRID, mu_s, mu_2, I0) / mu,
            color="black",
            linestyle=(0, (4, 2)),
            linewidth=1.1,
            label=rf"$\mu(I)/\mu$ against $I$ ($\mu = {mu:.3g}$)" if index == 0 else None,
        )
    ax_shape.plot(_V_GRID, _V_GRID / (_V_GRID + I0), color="black", linestyle=(0, (4, 2)), linewidth=1.1)
    ax.axhline(1.0, color="0.6", linewidth=0.5, linestyle=":")
    ax_shape.set_xscale("log")
    V_all = np.concatenate([as_array(c["V"]) for c in curves])
    V_shown = V_all[loggable(V_all)]
    if V_shown.size:
        ax.set_xlim(V_shown.min() / 10, V_shown.max() * 30)
    ax.set_ylim(0, max(1.05, 1.05 * mu_2 / min(float(c["parameters"]["mu"]) for c in curves)))
    ax_shape.set_ylim(0, 1.05)
    ax.set_ylabel(r"$T'$, $\mu(I)/\mu$")
    ax_shape.set_ylabel(r"$T'$, $(\mu(I) - \mu_s)/(\mu_2 - \mu_s)$")
    ax_shape.set_xlabel(r"$\langle V'\rangle$ (wall), $I$ (bulk)")
    legend_above(ax, inset=0.08, note=note)
    panel_label(ax, 0)
    panel_label(ax_shape, 1)
    return fig


def _log_steps(ax, edges, density, **kw):
    """A density over log-spaced bins as probability per decade, a step outline, empty bins left out.

    Per decade (the density times the bin width over the bin's width in
    decades) rather than per unit of the variable: on a log axis it shows
    where the probability lies, which a density per unit, ~1/x times it, hides.
    """
    low, high = edges[:-1], edges[1:]
    per_decade = density * (high - low) / np.log10(high / low)
    y = np.where(per_decade > 0, per_decade, np.nan)
    x = np.column_stack((low, high)).ravel()
    return ax.plot(x, np.repeat(y, 2), **kw)


@styled
def figure_phase_durations(phases) -> Figure:
    """The distributions of the durations of the stuck and of the sliding periods, at each T'.

    Parameters
    ----------
    phases : xarray.Dataset
        :func:`stickslip.simulation.phases.phase_statistics`.

    Returns
    -------
    matplotlib.figure.Figure
        Top: the distribution of the stuck durations; bottom: of the sliding
        ones; as probability per decade, log-log, one colour per T', the mean
        of each marked on its curve.
    """
    fig, axes = new_figure(2, height=2 * PANEL_HEIGHT + 0.5, sharex=True)
    edges = np.append(phases["duration_bounds"].values[:, 0], phases["duration_bounds"].values[-1, 1])
    for panel, (ax, kind) in enumerate(zip(axes, ("stuck", "sliding"))):
        for index, T in enumerate(phases["T"].values):
            color, marker = curve_style(index)
            density = phases[f"{kind}_density"].values[index]
            mean = float(phases[f"{kind}_mean"].values[index])
            count = int(phases[f"{kind}_periods"].values[index])
            _log_steps(ax, edges, density, color=color, linewidth=1.0,
                       label=rf"$T' = {T:g}$: {count} periods, mean {mean:.3g}")  # fmt: skip
            if np.isfinite(mean):
                at = np.clip(np.searchsorted(edges, mean) - 1, 0, density.size - 1)
                height = density[at] * (edges[at + 1] - edges[at]) / np.log10(edges[at + 1] / edges[at])
                ax.plot([mean], [height] if height > 0 else [np.nan], marker, color=color,
                        markerfacecolor="white", markeredgewidth=0.8)  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylabel(f"{kind} periods, probability per decade")
        legend_above(ax, inset=0.08)
        panel_label(ax, panel)
    axes[-1].set_xlabel(r"duration of a period, $t'$")
    return fig


@styled
def figure_sliding_velocity(phases) -> Figure:
    """The distribution of V' over the time spent sliding, at each T'.

    Parameters
    ----------
    phases : xarray.Dataset
        :func:`stickslip.simulation.phases.phase_statistics`.

    Returns
    -------
    matplotlib.figure.Figure
        The distribution of V' over the sliding time, as probability per
        decade of V' (log-log), one colour per T', with the mean V' while
        sliding as a vertical line of the same colour.
    """
    fig, (ax,) = new_figure(1, height=PANEL_HEIGHT + 0.6)
    edges = np.append(phases["velocity_bounds"].values[:, 0], phases["velocity_bounds"].values[-1, 1])
    for index, T in enumerate(phases["T"].values):
        color, _ = curve_style(index)
        mean = float(phases["velocity_sliding_mean"].values[index])
        fraction = float(phases["sliding_fraction"].values[index])
        _log_steps(ax, edges, phases["velocity_density"].values[index], color=color, linewidth=1.0,
                   label=rf"$T' = {T:g}$: sliding {100 * fraction:.3g} % of the time, mean $V'$ {mean:.3g}")  # fmt: skip
        if np.isfinite(mean):
            ax.axvline(mean, color=color, linewidth=0.6, linestyle=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$V'$ while sliding")
    ax.set_ylabel(r"sliding time, probability per decade of $V'$")
    legend_above(ax)
    return fig
