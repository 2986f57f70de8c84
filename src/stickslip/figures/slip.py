"""The paper's figures 3 and 4: the particle's slip velocity and temperature against the wall laws.

Figure 3 (:func:`figure_velocity_temperature`) sets <V'> against T' with the
eq. (1) fit and theta' against <V'> with the eq. (2) fit; figure 4
(:func:`figure_boundary_conditions`) sets the simulated <V'> against the
boundary conditions the paper compares. Both can draw the paper's own laws,
as printed and moved to the run's mu from the reconciliation's best mu.
Every law comes from :mod:`stickslip.model.laws`: this module only decides
how it looks, in the style of :mod:`stickslip.figures.style`.

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..model import laws
from ..model.constants import CONSTANTS, paper_at_mu
from .style import (
    PANEL_HEIGHT,
    PAPER_AT_BEST_MU_STYLE,
    PAPER_STYLE,
    as_array,
    curve_style,
    drawn_curves,
    error_bars,
    legend_above,
    loggable,
    new_figure,
    optional_array,
    panel_label,
    paper_value,
    styled,
    with_note,
)

# -- figure 3 -----------------------------------------------------------------

#: Height (in) of a legend row above the panels.
_LEGEND_ROW_HEIGHT = 0.15

#: What "paper" means in the legends: the paper's figures' data are not in the
#: manuscript, so what is drawn of it is its fitted laws with the constants it prints.
PAPER_LAWS_LABEL = "paper's fitted laws at its printed constants"

#: T' grid of the fitted lines; stops short of 1, where eq. (1) diverges.
_T_GRID = np.linspace(0.0, 0.998, 1000)


@styled
def figure_velocity_temperature(
    curves: list[dict], *, log_velocity: bool = True, paper_laws: bool = True, paper_mu: float | None = None
) -> Figure:
    """Statistics of the particle velocity against the force (paper fig. 3).

    Parameters
    ----------
    curves : list of dict
        One dict per curve with keys ``label`` (str); ``T``, ``V``, ``V_se``,
        ``theta``, ``theta_se`` (1-D arrays over T'); ``eq1`` (dict with
        ``alpha``, ``c1``, or None) and ``eq2`` (dict with ``c2``, ``beta``, or
        None).
    log_velocity : bool
        Log scale for <V'> in the top panel. <V'> spans decades between small
        T' and T' -> 1, so the approach to no-slip is only visible on a log
        axis; the paper plots it linear.
    paper_laws : bool
        Draw the paper's published eq. (1) and eq. (2) (its alpha, c1, c2 and
        beta, :mod:`stickslip.constants`) beside ours, grey and dashed.
    paper_mu : float, optional
        The mu at which the paper's constants hold by the reconciliation's best
        reading. With ``paper_laws``, the paper's laws are drawn a second time,
        moved from ``paper_mu`` to each curve's mu
        (:func:`stickslip.model.constants.paper_at_mu`), grey and dash-dotted.
        Each curve's ``parameters`` must then hold its ``mu``.

    Returns
    -------
    matplotlib.figure.Figure
        Top: <V'> against T' with error bars and the eq. (1) fit. Bottom:
        theta' against <V'> (log-log) with error bars and the eq. (2) fit.
        The paper's laws (``paper_laws``) are the grey dashed lines, whose
        ``gid`` is "paper"; moved from ``paper_mu``, the dash-dotted ones, whose
        ``gid`` is "paper-best-mu" (one pair per distinct mu of the curves).
        Non-positive points are left out of log axes. The legend is above
        the panels (the figure grows to hold it), where it hides no data.
    """
    curves, note = drawn_curves(curves)
    # Above the panels, where it hides no data: inside, the curves leave no
    # free corner (they rise across the whole panel on a log axis).
    rows = len(curves) + (note is not None) + 2 + (3 if paper_laws else 0) + (3 if paper_mu is not None else 0)
    extra = _LEGEND_ROW_HEIGHT * rows
    fig, (ax_v, ax_theta) = new_figure(2, height=2 * PANEL_HEIGHT + extra)
    v_low, v_high = [], []
    for index, curve in enumerate(curves):
        color, marker = curve_style(index)
        point_style = dict(
            color=color, marker=marker, linestyle="none", markerfacecolor="white", markeredgewidth=0.8, elinewidth=0.6
        )
        shown_range = _velocity_force_curve(ax_v, curve, point_style, log_velocity)
        if shown_range is not None:
            v_low.append(shown_range[0])
            v_high.append(shown_range[1])
        _temperature_velocity_curve(ax_theta, curve, point_style)
    if paper_laws:
        _paper_laws_velocity_temperature(ax_v, ax_theta, curves, laws.PAPER_CONSTANTS, PAPER_STYLE)
        for mu in _curve_mus(curves) if paper_mu is not None else ():
            _paper_laws_velocity_temperature(ax_v, ax_theta, curves, paper_at_mu(mu, paper_mu), PAPER_AT_BEST_MU_STYLE)
    _velocity_temperature_axes(ax_v, ax_theta, v_low, v_high, log_velocity)
    handles, labels = ax_v.get_legend_handles_labels()
    if any(c.get("eq1") is not None or c.get("eq2") is not None for c in curves):
        handles.append(Line2D([], [], color="0.3", linewidth=1.0))
        labels.append("fits, eqs. (1) and (2)")
    if paper_laws:
        handles.append(Line2D([], [], **PAPER_STYLE))
        labels.append(
            f"{PAPER_LAWS_LABEL}, eqs. (1) and (2):\n{_equals('alpha', paper_value('alpha'))}, "
            f"{_equals('c1', paper_value('c1'))}, {_equals('c2', paper_value('c2'))}, {_equals('beta', paper_value('beta'))}"
        )
        if paper_mu is not None:
            handles.append(Line2D([], [], **PAPER_AT_BEST_MU_STYLE))
            labels.append(_paper_at_best_mu_label(curves, paper_mu, ("c1", "c2")))
    fig.legend(*with_note(handles, labels, note), loc="outside upper center", ncol=1)
    panel_label(ax_v, 0)
    panel_label(ax_theta, 1)
    return fig


def _velocity_force_curve(ax, curve: dict, point_style: dict, log_velocity: bool):
    """<V'> against T' of one curve with its eq1 fit; the (lowest, highest) <V'> drawn, None if none."""
    T = as_array(curve["T"])
    V = as_array(curve["V"])
    V_se = optional_array(curve.get("V_se"), V)
    shown = loggable(V) if log_velocity else np.isfinite(V) & np.isfinite(T)
    ax.errorbar(T[shown], V[shown], yerr=error_bars(V_se[shown]), label=curve["label"] or "simulation", **point_style)
    if curve.get("eq1") is not None:
        fit = laws.velocity_force_law(_T_GRID, curve["eq1"]["alpha"], curve["eq1"]["c1"])
        ax.plot(_T_GRID, fit, color=point_style["color"], linewidth=1.0, zorder=1)
    if not shown.any():
        return None
    return np.min(V[shown]), np.max((V + np.nan_to_num(V_se))[shown])


def _temperature_velocity_curve(ax, curve: dict, point_style: dict) -> None:
    """Theta' against <V'> of one curve (log-log) with its eq2 fit."""
    V = as_array(curve["V"])
    V_se = optional_array(curve.get("V_se"), V)
    theta = as_array(curve["theta"])
    theta_se = optional_array(curve.get("theta_se"), theta)
    shown = loggable(V, theta)
    ax.errorbar(V[shown], theta[shown], xerr=error_bars(V_se[shown]), yerr=error_bars(theta_se[shown]), **point_style)
    if curve.get("eq2") is not None and shown.any():
        grid = np.geomspace(V[shown].min() / 2, V[shown].max() * 2, 200)
        ax.plot(
            grid,
            laws.temperature_law(grid, curve["eq2"]["c2"], curve["eq2"]["beta"]),
            color=point_style["color"],
            linewidth=1.0,
            zorder=1,
        )


def _curve_mus(curves: list[dict]) -> list[float]:
    """The distinct mu of the curves, in their order."""
    return list(dict.fromkeys(float(c["parameters"]["mu"]) for c in curves))


def _paper_at_best_mu_label(curves: list[dict], paper_mu: float, names) -> str:
    """Legend text of the paper's laws moved from the best reading's mu to the run's."""
    mus = _curve_mus(curves)
    if len(mus) == 1:
        moved = paper_at_mu(mus[0], paper_mu)
        where = rf"this run's $\mu = {mus[0]:.3g}$:" + "\n" + ", ".join(_equals(n, moved[n]) for n in names)
    else:
        where = r"each curve's $\mu$"
    return rf"paper's laws read at the best reading's $\mu = {paper_mu:.3g}$" + "\n" + f"and moved to {where}"


def _paper_laws_velocity_temperature(ax_v, ax_theta, curves: list[dict], values: dict, style: dict) -> None:
    """Eq. (1) against T' and eq. (2) over the <V'> the curves span, with the paper's ``values``."""
    ax_v.plot(_T_GRID, laws.velocity_force_law(_T_GRID, values["alpha"], values["c1"]), **style)
    V = np.concatenate([as_array(c["V"]) for c in curves]) if curves else np.array([])
    theta = np.concatenate([as_array(c["theta"]) for c in curves]) if curves else np.array([])
    shown = loggable(V, theta) if V.size else np.zeros(0, dtype=bool)
    if shown.any():
        grid = np.geomspace(V[shown].min() / 2, V[shown].max() * 2, 200)
        ax_theta.plot(grid, laws.temperature_law(grid, values["c2"], values["beta"]), **style)


def _velocity_temperature_axes(ax_v, ax_theta, v_low, v_high, log_velocity: bool) -> None:
    # Limits from the data: the fitted lines run to 0 and to infinity.
    if log_velocity:
        ax_v.set_yscale("log")
        if v_low:
            ax_v.set_ylim(min(v_low) / 3, max(v_high) * 3)
    elif v_high:
        ax_v.set_ylim(0, max(v_high) * 1.1)
    ax_v.set_xlim(0, 1)
    ax_theta.set_xscale("log")
    ax_theta.set_yscale("log")
    ax_v.set_xlabel(r"$T'$")
    ax_v.set_ylabel(r"$\langle V'\rangle$")
    ax_theta.set_xlabel(r"$\langle V'\rangle$")
    ax_theta.set_ylabel(r"$\theta'$")


# -- figure 4 -----------------------------------------------------------------


def _equals(name: str, value: float) -> str:
    """``$<symbol> = <value>$``: the constant's mathtext symbol (:mod:`stickslip.model.constants`) and a value, one formula."""
    return f"{CONSTANTS[name].latex.removesuffix('$')} = {value:.2g}$"


def _finite(V):
    """``V`` with its infinities (past an asymptote) as NaN: not drawn."""
    return np.where(np.isfinite(V), V, np.nan)


def _draw_boundary_conditions(ax, T, mu_s_ratio, mu_2_ratio, slip_length, T_yield, navier_slope, V_max) -> None:
    """Figure 4's boundary conditions on ``T``: no slip, Coulomb, the Navier laws and the modified Navier law."""
    ax.plot([0, 1.05], [0, 0], color="0.6", linewidth=3.5, solid_capstyle="butt", label="no slip", zorder=1)
    ax.plot(
        [0, 1, 1], [0, 0, 10 * V_max], color="black", linewidth=1.0, linestyle=(0, (4, 2)), label="Coulomb", zorder=2
    )
    ax.plot(T, laws.velocity_navier_newtonian(T, navier_slope), color="#56B4E9", label="Navier, Newtonian")
    ax.plot(
        T,
        laws.velocity_navier_bingham(T, navier_slope, mu_s_ratio),
        color="#009E73",
        label=f"Navier, Bingham ({_equals('T_yield', mu_s_ratio)})",
    )
    ax.plot(
        T,
        _finite(laws.velocity_navier_mu_of_I(T, slip_length, mu_s_ratio, mu_2_ratio)),
        color="#CC79A7",
        linewidth=1.6,
        label=rf"Navier, $\mu(I)$ ({_equals('slip_length', slip_length)}, $\mu_2/\mu = {mu_2_ratio:.2g}$)",
    )
    if mu_2_ratio < 1.05:
        ax.axvline(mu_2_ratio, color="#CC79A7", linewidth=0.6, linestyle=":", zorder=0)
    T_mod = T[T < 1.0]
    ax.plot(
        T_mod,
        _finite(laws.velocity_navier_modified(T_mod, slip_length, T_yield)),
        color="#E69F00",
        linestyle=(0, (3, 1.5)),
        label=rf"modified Navier, $\lambda = k\,d\,\zeta(T')$, $k = {slip_length:.2g}$",
    )


def _draw_simulation(ax, T, curve: dict) -> None:
    """Figure 4's simulated <V'> with its error bars, and its eq. (1) fit on ``T`` below 1 if it has one."""
    T_sim = as_array(curve["T"])
    V_sim = as_array(curve["V"])
    V_se = optional_array(curve.get("V_se"), V_sim)
    label = curve.get("label")
    ax.errorbar(
        T_sim,
        V_sim,
        yerr=error_bars(V_se),
        color="black",
        marker="o",
        linestyle="none",
        markerfacecolor="white",
        markeredgewidth=0.8,
        elinewidth=0.6,
        zorder=5,
        label=f"simulation ({label})" if label else "simulation",
    )
    if curve.get("eq1") is not None:
        fit_T = T[T < 1.0]
        ax.plot(
            fit_T,
            laws.velocity_force_law(fit_T, curve["eq1"]["alpha"], curve["eq1"]["c1"]),
            color="black",
            zorder=4,
            label="eq. (1) fit",
        )


def _draw_paper_laws(ax, below, curve: dict, mu_s_ratio: float, paper_mu: float | None) -> None:
    """The paper's eq. (1) and modified Navier law on ``below`` (T' < 1), and moved to the curve's mu from ``paper_mu``."""
    ax.plot(
        below,
        laws.velocity_force_law(below, paper_value("alpha"), paper_value("c1")),
        **PAPER_STYLE,
        label=f"{PAPER_LAWS_LABEL}:\neq. (1), {_equals('alpha', paper_value('alpha'))}, {_equals('c1', paper_value('c1'))}",
    )
    ax.plot(
        below,
        _finite(laws.velocity_navier_modified(below, paper_value("slip_length"), mu_s_ratio)),
        **(PAPER_STYLE | {"linestyle": (0, (1, 1.5))}),
        label=f"paper's modified Navier, {_equals('slip_length', paper_value('slip_length'))}, "
        f"{_equals('T_yield', mu_s_ratio)}",
    )
    if paper_mu is not None:
        moved = paper_at_mu(float(curve["parameters"]["mu"]), paper_mu)
        ax.plot(
            below,
            laws.velocity_force_law(below, moved["alpha"], moved["c1"]),
            **PAPER_AT_BEST_MU_STYLE,
            label=_paper_at_best_mu_label([curve], paper_mu, ("c1", "slip_length")),
        )
        ax.plot(
            below,
            _finite(laws.velocity_navier_modified(below, moved["slip_length"], mu_s_ratio)),
            **(PAPER_AT_BEST_MU_STYLE | {"linestyle": (0, (1, 1.5, 4, 1.5))}),
        )


@styled
def figure_boundary_conditions(
    curve: dict,
    *,
    mu_s_ratio: float,
    mu_2_ratio: float,
    slip_length: float,
    T_yield: float,
    navier_slope: float = 1.0,
    V_max: float = 3.0,
    paper_laws: bool = True,
    paper_mu: float | None = None,
) -> Figure:
    """<V'> against T' for the boundary conditions of the paper (paper fig. 4).

    Parameters
    ----------
    curve : dict
        The simulation: ``label``, ``T``, ``V``, ``V_se`` and ``eq1`` (dict with
        ``alpha``, ``c1``, or None), as in :func:`figure_velocity_temperature`.
    mu_s_ratio, mu_2_ratio : float
        mu_s/mu and mu_2/mu of mu(I); mu_s/mu is also the Bingham yield stress.
    slip_length : float
        lambda/d of the Navier condition under mu(I), and k of the modified
        Navier condition lambda = k d zeta(T').
    T_yield : float
        Yield stress T'_Y of the modified Navier condition.
    navier_slope : float
        Slope of the Newtonian and Bingham Navier lines, lambda (mu/eta) sqrt(m P/d),
        which the paper leaves free.
    V_max : float
        Top of the V' axis; the curves with an asymptote are cut there.
    paper_laws : bool
        Draw the paper's published eq. (1) (its alpha and c1) and its modified
        Navier law (lambda/d = 0.2, yield at T'_Y = mu_s/mu, this run's mu)
        beside ours, grey and dashed (``gid`` "paper").
    paper_mu : float, optional
        The mu at which the paper's constants hold by the reconciliation's best
        reading. With ``paper_laws``, the same two laws are drawn again with
        c1 and lambda/d moved from ``paper_mu`` to the curve's mu
        (``curve["parameters"]["mu"]``, :func:`stickslip.model.constants.paper_at_mu`),
        grey and dash-dotted (``gid`` "paper-best-mu").

    Returns
    -------
    matplotlib.figure.Figure
        Linear axes, T' in [0, 1.05]. When mu_2/mu = 1 the mu(I) and modified
        Navier curves coincide; the modified one is drawn dashed on top.
    """
    # The legend goes above the panel (its rows make the figure taller): inside, it would hide the curves.
    fig, (ax,) = new_figure(1, height=2.8 + _LEGEND_ROW_HEIGHT * (16 if paper_mu is not None else 13))
    # Dense enough that the last point before an asymptote is far above V_max.
    T = np.linspace(0.0, 1.05, 4201)
    _draw_boundary_conditions(ax, T, mu_s_ratio, mu_2_ratio, slip_length, T_yield, navier_slope, V_max)
    _draw_simulation(ax, T, curve)
    if paper_laws:
        _draw_paper_laws(ax, T[T < 1.0], curve, mu_s_ratio, paper_mu)

    ax.set_xlim(0, 1.05)
    # A small margin under 0 keeps the no-slip and Coulomb lines off the spine.
    ax.set_ylim(-0.03 * V_max, V_max)
    ax.set_xlabel(r"$T'$")
    ax.set_ylabel(r"$\langle V'\rangle$")
    legend_above(ax, handlelength=2.2)
    return fig
