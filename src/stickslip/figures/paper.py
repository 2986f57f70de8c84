"""The paper's figures (schematic, dynamics, velocity and temperature, boundary conditions), their residuals and the force distributions.

Every wall law drawn here comes from :mod:`stickslip.model.laws`: this module
only decides how it looks, in the style of :mod:`stickslip.figures.style`.
:func:`paper_figures` makes every figure of one run.
"""

from __future__ import annotations

import functools
import math

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle

from ..model import laws
from ..model.constants import CONSTANTS, paper_at_mu
from .style import (
    COLUMN_WIDTH,
    PANEL_HEIGHT,
    PAPER_AT_BEST_MU_STYLE,
    PAPER_STYLE,
    SMALL_FONT_SIZE,
    as_array,
    curve_style,
    error_bars,
    loggable,
    new_figure,
    optional_array,
    panel_label,
    paper_value,
    styled,
)

# -- figure 1 -----------------------------------------------------------------


@styled
def figure_schematic() -> Figure:
    """Schematic of the model (paper fig. 1).

    A particle of diameter d rests on a plane; the normal force P presses it
    down, the tangential force T pulls it to the right, it moves with velocity
    V and the friction force F acts at the contact, against the motion.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(COLUMN_WIDTH, 1.7), layout="constrained")
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    ax.set_axis_off()
    radius = 0.5
    center = (0.0, radius)

    # Ground: a line with hatching under it, the usual sign for a fixed wall.
    ax.add_patch(Rectangle((-1.9, -0.18), 3.8, 0.18, facecolor="none", edgecolor="none", hatch="////", linewidth=0))
    ax.plot([-1.9, 1.9], [0.0, 0.0], color="black", linewidth=1.0)
    ax.add_patch(Circle(center, radius, facecolor="#d9d9d9", edgecolor="black", linewidth=1.0, zorder=2))

    def arrow(start, end, color="black", **kw):
        ax.add_patch(
            FancyArrowPatch(
                start,
                end,
                arrowstyle="-|>",
                mutation_scale=9,
                color=color,
                linewidth=1.2,
                shrinkA=0,
                shrinkB=0,
                zorder=3,
                **kw,
            )
        )

    # Normal force: pushes down on the top of the particle.
    arrow((0.0, 1.75), (0.0, 2 * radius))
    ax.text(0.1, 1.45, "$P$", ha="left", va="center")
    # Tangential pull applied at the centre.
    arrow(center, (1.35, radius))
    ax.text(1.4, radius, "$T$", ha="left", va="center")
    # Velocity: a hollow, dashed arrow above the pull so it reads as a kinematic quantity, not a force.
    ax.add_patch(
        FancyArrowPatch(
            (0.55, 1.05),
            (1.35, 1.05),
            arrowstyle="-|>,head_width=0.25,head_length=0.5",
            mutation_scale=12,
            facecolor="white",
            edgecolor="#0072B2",
            linewidth=1.0,
            linestyle=(0, (3, 1.5)),
            shrinkA=0,
            shrinkB=0,
            zorder=3,
        )
    )
    ax.text(1.4, 1.05, "$V$", ha="left", va="center", color="#0072B2")
    # Friction at the contact, along the plane, against the motion.
    arrow((0.0, 0.04), (-1.0, 0.04), color="#D55E00")
    ax.text(-0.95, 0.2, "$F$", ha="left", va="center", color="#D55E00")
    # Diameter as a dimension line on the left.
    ax.add_patch(
        FancyArrowPatch(
            (-1.45, 0.0),
            (-1.45, 2 * radius),
            arrowstyle="<|-|>",
            mutation_scale=6,
            color="0.35",
            linewidth=0.7,
            shrinkA=0,
            shrinkB=0,
        )
    )
    # The bottom of the particle is on the ground line, so only the top needs an extension line.
    ax.plot([-1.55, 0.0], [2 * radius, 2 * radius], color="0.35", linewidth=0.4, linestyle=":")
    ax.text(-1.52, radius, "$d$", ha="right", va="center", color="0.35")

    ax.set_xlim(-1.9, 1.9)
    ax.set_ylim(-0.2, 1.8)
    return fig


# -- figure 2 -----------------------------------------------------------------


def _runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end (exclusive) indices of the runs of True in ``mask``."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    return edges[::2], edges[1::2]


@styled
def figure_dynamics(trace) -> Figure:
    """Example of the local dynamics (paper fig. 2).

    Parameters
    ----------
    trace : xarray.Dataset
        A recorded trajectory (:func:`stickslip.simulation.replicas.trajectory`):
        ``normal_force``, ``tangential_force``, ``velocity``, ``sliding`` over
        ``t``, events ``event_time``/``event_kind``, attributes ``T`` and
        ``fluctuating_force``.

    Returns
    -------
    matplotlib.figure.Figure
        Top: the fluctuating force against the sliding threshold, the area
        where it opposes motion and where it promotes it filled in two
        colours. Bottom: V'(t'). Stuck periods are shaded and stick and
        restart events marked in both panels.
    """
    fig, (ax_force, ax_velocity) = new_figure(2, height=4.6, sharex=True)
    t = as_array(trace["t"].values)
    velocity = as_array(trace["velocity"].values)
    stuck = np.asarray(trace["sliding"].values) == 0
    force, threshold, opposes, labels = _driving_force(trace)

    starts, ends = _runs(stuck)
    for ax in (ax_force, ax_velocity):
        for k, (i, j) in enumerate(zip(starts, ends)):
            ax.axvspan(
                t[i],
                t[min(j, t.size - 1)],
                color="0.88",
                linewidth=0,
                zorder=0,
                label="stuck" if k == 0 and ax is ax_force else None,
            )

    ax_force.fill_between(
        t,
        force,
        threshold,
        where=opposes,
        interpolate=True,
        color="#D55E00",
        alpha=0.35,
        linewidth=0,
        label="opposes motion",
    )
    ax_force.fill_between(
        t,
        force,
        threshold,
        where=~opposes,
        interpolate=True,
        color="#0072B2",
        alpha=0.35,
        linewidth=0,
        label="promotes motion",
    )
    ax_force.plot(t, force, color="black", linewidth=0.8, label=labels["force"])
    ax_force.axhline(threshold, color="black", linewidth=0.8, linestyle="--", label=labels["threshold"])
    ax_velocity.plot(t, velocity, color="black", linewidth=0.8)
    _stick_restart_markers(trace, ax_force, ax_velocity, t, force)

    ax_force.set_ylabel(labels["symbol"])
    ax_velocity.set_ylabel(r"$V'$")
    ax_velocity.set_xlabel(r"$t'$")
    ax_velocity.set_xlim(t[0], t[-1])
    v_top = float(np.nanmax(velocity)) if np.any(velocity > 0) else 1.0
    # Leave a margin under V' = 0 so the stuck stretches and event markers are not hidden by the spine.
    ax_velocity.set_ylim(-0.06 * v_top, 1.1 * v_top)
    ax_force.set_ylim(bottom=min(0.0, float(np.nanmin(force))))
    # One legend above both panels: the traces fill the panels and leave no free corner.
    handles, names = ax_force.get_legend_handles_labels()
    more_handles, more_names = ax_velocity.get_legend_handles_labels()
    order = [labels["force"], labels["threshold"], "opposes motion", "promotes motion", "stuck", "stick", "restart"]
    by_label = dict(zip(more_names + names, more_handles + handles))
    fig.legend(
        [by_label[k] for k in order if k in by_label],
        [k for k in order if k in by_label],
        loc="outside upper center",
        ncol=2,
        columnspacing=1.2,
        handlelength=1.4,
    )
    panel_label(ax_force, 0)
    panel_label(ax_velocity, 1)
    return fig


def _driving_force(trace):
    """The fluctuating force of a trace, its sliding threshold, where it opposes motion, and their labels.

    The particle accelerates where the drive T' - P' is positive: with P'
    fluctuating, P' above T' opposes motion; with T' fluctuating (P' = 1),
    T' above 1 promotes it.
    """
    T = float(trace.attrs["T"])
    if trace.attrs.get("fluctuating_force", "P") == "T":
        force = as_array(trace["tangential_force"].values)
        threshold = 1.0
        labels = {"force": r"$T'(t')$", "threshold": r"threshold $P' = 1$", "symbol": r"$T'$"}
        return force, threshold, force < threshold, labels
    force = as_array(trace["normal_force"].values)
    labels = {"force": r"$P'(t')$", "threshold": rf"threshold $T' = {T:g}$", "symbol": r"$P'$"}
    return force, T, force > T, labels


def _stick_restart_markers(trace, ax_force, ax_velocity, t, force) -> None:
    """Stick and restart events of a trace, on the force and at V' = 0."""
    event_time = as_array(trace["event_time"].values) if "event_time" in trace else np.empty(0)
    event_kind = np.asarray(trace["event_kind"].values).astype(str) if "event_kind" in trace else np.empty(0, str)
    marker_style = {
        "stick": dict(marker="v", color="#D55E00", markerfacecolor="#D55E00"),
        "restart": dict(marker="^", color="#0072B2", markerfacecolor="white"),
    }
    for kind, style in marker_style.items():
        times = event_time[event_kind == kind]
        common = dict(linestyle="none", markersize=4.5, markeredgewidth=0.9, zorder=4, clip_on=False, **style)
        ax_force.plot(times, np.interp(times, t, force), label=kind, **common)
        ax_velocity.plot(times, np.zeros_like(times), **common)


# -- figure 3 -----------------------------------------------------------------

#: Most curves whose legend fits inside the top panel of figure 3, and the
#: height (in) of a legend row above the panels when there are more.
_LEGEND_INSIDE_MAX = 5
_LEGEND_ROW_HEIGHT = 0.15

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
        Non-positive points are left out of log axes. With more than five
        curves the legend goes above the panels (the figure grows to hold it).
    """
    # Past a few curves a legend inside the panel hides the data: it goes above the panels instead.
    legend_outside = len(curves) > _LEGEND_INSIDE_MAX
    extra = _LEGEND_ROW_HEIGHT * (len(curves) + 1) if legend_outside else 0.0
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
            f"paper, eqs. (1) and (2):\n{_equals('alpha', paper_value('alpha'))}, {_equals('c1', paper_value('c1'))}, "
            f"{_equals('c2', paper_value('c2'))}, {_equals('beta', paper_value('beta'))}"
        )
        if paper_mu is not None:
            handles.append(Line2D([], [], **PAPER_AT_BEST_MU_STYLE))
            labels.append(_paper_at_best_mu_label(curves, paper_mu, ("c1", "c2")))
    if legend_outside:
        fig.legend(handles, labels, loc="outside upper center", ncol=1)
    else:
        # On a log axis the data rise from the lower left; on a linear one they hug the bottom until T' ~ 0.8.
        ax_v.legend(handles, labels, loc="lower right" if log_velocity else "upper left")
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
    return rf"paper, read at the best reading's $\mu = {paper_mu:.3g}$" + "\n" + f"and moved to {where}"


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
    fig, (ax,) = new_figure(1, height=2.8)
    # Dense enough that the last point before an asymptote is far above V_max.
    T = np.linspace(0.0, 1.05, 4201)

    def finite(V):
        return np.where(np.isfinite(V), V, np.nan)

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
        finite(laws.velocity_navier_mu_of_I(T, slip_length, mu_s_ratio, mu_2_ratio)),
        color="#CC79A7",
        linewidth=1.6,
        label=rf"Navier, $\mu(I)$ ({_equals('slip_length', slip_length)}, $\mu_2/\mu = {mu_2_ratio:.2g}$)",
    )
    if mu_2_ratio < 1.05:
        ax.axvline(mu_2_ratio, color="#CC79A7", linewidth=0.6, linestyle=":", zorder=0)
    T_mod = T[T < 1.0]
    ax.plot(
        T_mod,
        finite(laws.velocity_navier_modified(T_mod, slip_length, T_yield)),
        color="#E69F00",
        linestyle=(0, (3, 1.5)),
        label=rf"modified Navier, $\lambda = k\,d\,\zeta(T')$, $k = {slip_length:.2g}$",
    )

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
    if paper_laws:
        below = T[T < 1.0]
        ax.plot(
            below,
            laws.velocity_force_law(below, paper_value("alpha"), paper_value("c1")),
            **PAPER_STYLE,
            label=f"paper, eq. (1): {_equals('alpha', paper_value('alpha'))}, {_equals('c1', paper_value('c1'))}",
        )
        ax.plot(
            below,
            finite(laws.velocity_navier_modified(below, paper_value("slip_length"), mu_s_ratio)),
            **(PAPER_STYLE | {"linestyle": (0, (1, 1.5))}),
            label=f"paper, modified Navier: {_equals('slip_length', paper_value('slip_length'))}, "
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
                finite(laws.velocity_navier_modified(below, moved["slip_length"], mu_s_ratio)),
                **(PAPER_AT_BEST_MU_STYLE | {"linestyle": (0, (1, 1.5, 4, 1.5))}),
            )

    ax.set_xlim(0, 1.05)
    # A small margin under 0 keeps the no-slip and Coulomb lines off the spine.
    ax.set_ylim(-0.03 * V_max, V_max)
    ax.set_xlabel(r"$T'$")
    ax.set_ylabel(r"$\langle V'\rangle$")
    ax.legend(loc="upper left", handlelength=2.2)
    return fig


# -- force distributions ------------------------------------------------------


def _steps(ax, table, values, **kw):
    """``values`` over the bins of ``table`` as a step outline.

    Drawn as a plain line rather than with ``stairs`` so that NaN values (and
    gaps between bins) break the outline instead of dropping to the axis.
    """
    low, high = np.asarray(table["bin_bounds"].values, dtype=float).T
    x = np.column_stack((low, high)).ravel()
    y = np.repeat(values, 2)
    gaps = 2 * (np.flatnonzero(~np.isclose(low[1:], high[:-1])) + 1)
    return ax.plot(np.insert(x, gaps, np.nan), np.insert(y, gaps, np.nan), **kw)


@styled
def figure_forces(tables: list) -> Figure:
    """Force distribution(s): density and sample histogram, linear and log scale.

    Parameters
    ----------
    tables : list of xarray.Dataset
        Each with ``pdf(f)`` over the coordinate ``f`` (force over its mean),
        ``histogram(bin)`` (a density) with the bin edges in
        ``bin_bounds(bin, nv)``, and the attribute ``label``.

    Returns
    -------
    matplotlib.figure.Figure
        Top: linear density. Bottom: the same on a log scale, to show the tail.
    """
    fig, (ax_lin, ax_log) = new_figure(2, sharex=True)
    tops, bottoms, f_max = [], [], []
    for index, table in enumerate(tables):
        color, _ = curve_style(index)
        f = as_array(table["f"].values)
        pdf = as_array(table["pdf"].values)
        hist = as_array(table["histogram"].values)
        label = table.attrs.get("label", f"table {index}")
        _steps(ax_lin, table, hist, color=color, linewidth=0.6, alpha=0.7)
        # Empty bins would drop to the bottom of a log axis; leave gaps instead.
        _steps(ax_log, table, np.where(hist > 0, hist, np.nan), color=color, linewidth=0.6, alpha=0.7)
        for ax in (ax_lin, ax_log):
            ax.plot(f, pdf, color=color, linewidth=1.2, label=label)
        positive = np.concatenate((pdf[loggable(pdf)], hist[loggable(hist)]))
        if positive.size:
            tops.append(positive.max())
        # The histogram sets how far down the tail is worth showing; the pdf alone may go to 1e-300.
        resolved = hist[loggable(hist)] if loggable(hist).any() else pdf[loggable(pdf)]
        if resolved.size:
            bottoms.append(resolved.min())
        f_max.append(float(np.nanmax(np.append(f, as_array(table["bin_bounds"].values)))))

    ax_log.set_yscale("log")
    if tops:
        # Not below six decades under the peak, whatever the sample resolves.
        bottom = min(bottoms) / 5 if bottoms else max(tops) * 1e-6
        ax_log.set_ylim(max(bottom, max(tops) * 1e-6), max(tops) * 2)
        ax_lin.set_ylim(0, max(tops) * 1.08)
    if f_max:
        ax_log.set_xlim(0, max(f_max))
    ax_lin.set_ylabel(r"probability density $p(P')$")
    ax_log.set_ylabel(r"$p(P')$")
    ax_lin.set_xlabel(r"$P'$")
    ax_log.set_xlabel(r"$P'$ (force over its mean)")
    ax_lin.tick_params(labelbottom=True)
    handles, labels = ax_lin.get_legend_handles_labels()
    handles += [
        Line2D([], [], color="0.3", linewidth=1.2),
        Line2D([], [], color="0.3", linewidth=0.6, drawstyle="steps-mid"),
    ]
    labels += ["density", "sample histogram"]
    ax_lin.legend(handles, labels, loc="upper right")
    panel_label(ax_lin, 0)
    panel_label(ax_log, 1)
    return fig


# -- residuals of the fits (beside figures 3 and 4) ------------------------------


def _residual_panel(ax, T, data, se, model, *, color, marker, label, T_range):
    """(model - data)/SE against T' on ``ax``, with the points outside the fitted window hollow."""
    with np.errstate(all="ignore"):
        z = (model - data) / se
    shown = np.isfinite(z) & np.isfinite(T)
    inside = shown.copy()
    if T_range is not None:
        low, high = (-np.inf if T_range[0] is None else T_range[0]), (np.inf if T_range[1] is None else T_range[1])
        inside &= (T >= low) & (T <= high)
    ax.plot(T[inside], z[inside], color=color, marker=marker, linestyle="-", linewidth=0.6, markersize=3.5, label=label)
    outside = shown & ~inside
    ax.plot(
        T[outside], z[outside], color=color, marker=marker, linestyle="none", markersize=3.5, markerfacecolor="white"
    )
    ax.axhline(0.0, color="0.5", linewidth=0.5)
    for level in (-2.0, 2.0):
        ax.axhline(level, color="0.7", linewidth=0.5, linestyle=":")
    ax.set_xlim(0, 1)


def _residual_axis(ax) -> None:
    """Linear while the residuals stay within 10 SE; beyond, symmetric-log (linear within 2 SE) with plain ticks."""
    low, high = ax.dataLim.intervaly
    largest = max(abs(low), abs(high)) if np.isfinite([low, high]).all() else 0.0
    if largest <= 10:
        ax.set_ylim(-max(largest * 1.15, 2.5), max(largest * 1.15, 2.5))
        return
    ax.set_yscale("symlog", linthresh=2.0)
    ticks = [v for v in (-1e4, -1e3, -100, -10, -2, 0, 2, 10, 100, 1e3, 1e4) if abs(v) <= largest * 1.5]
    ax.set_yticks(ticks, [f"{v:g}" for v in ticks])
    ax.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())


def _goodness_label(curve: dict, convention: str, name: str) -> str:
    goodness = curve.get("goodness", {}).get(convention) or {}
    chi2_dof, deviation = (float(goodness.get(k, math.nan)) for k in ("chi2_dof", "max_relative_deviation"))
    if not np.isfinite(chi2_dof):
        return name
    return f"{name}: χ²/dof = {chi2_dof:.3g}, max |dev| {100 * deviation:.3g} %"


@styled
def figure_residuals_velocity_temperature(curves: list[dict]) -> Figure:
    """Residuals of the figure-3 fits: eq1's <V'>(T') and eq2's theta'(<V'>), each over its SE, against T'.

    Parameters
    ----------
    curves : list of dict
        As for :func:`figure_velocity_temperature`, plus ``T_range`` (the fitted
        window) and ``goodness`` (convention -> goodness of fit) if known.

    Returns
    -------
    matplotlib.figure.Figure
        Top: (V'_eq1 - V')/SE(V'); bottom: (theta'_eq2 - theta')/SE(theta'); a
        symmetric-log axis (residuals run from O(1) to hundreds), dotted lines
        at +-2, hollow markers outside the fitted window.
    """
    fig, (ax_v, ax_theta) = new_figure(2, height=2 * PANEL_HEIGHT + 0.3, sharex=True)
    for index, curve in enumerate(curves):
        color, marker = curve_style(index)
        T, V, theta = as_array(curve["T"]), as_array(curve["V"]), as_array(curve["theta"])
        prefix = f"{curve['label']}, " if curve["label"] else ""
        if curve.get("eq1") is not None:
            model = laws.velocity_force_law(T, curve["eq1"]["alpha"], curve["eq1"]["c1"])
            _residual_panel(
                ax_v,
                T,
                V,
                as_array(curve["V_se"]),
                model,
                color=color,
                marker=marker,
                label=prefix + _goodness_label(curve, "velocity-weighted", "eq. (1)"),
                T_range=curve.get("T_range"),
            )
        if curve.get("eq2") is not None:
            model = laws.temperature_law(V, curve["eq2"]["c2"], curve["eq2"]["beta"])
            _residual_panel(
                ax_theta,
                T,
                theta,
                as_array(curve["theta_se"]),
                model,
                color=color,
                marker=marker,
                label=prefix + _goodness_label(curve, "temperature-weighted", "eq. (2)"),
                T_range=curve.get("T_range"),
            )
    for ax, quantity in ((ax_v, r"\langle V'\rangle"), (ax_theta, r"\theta'")):
        _residual_axis(ax)
        ax.set_ylabel(rf"$({quantity}_{{\rm fit}} - {quantity})/{{\rm SE}}$")
        ax.legend(loc="best", fontsize=SMALL_FONT_SIZE)
    ax_theta.set_xlabel(r"$T'$")
    panel_label(ax_v, 0)
    panel_label(ax_theta, 1)
    return fig


@styled
def figure_residuals_boundary_conditions(curve: dict) -> Figure:
    """Residuals of the figure-4 Navier fits, (V'_Navier - V')/SE(V') against T', T'_Y fitted and fixed.

    Parameters
    ----------
    curve : dict
        As for :func:`figure_velocity_temperature`, plus ``navier`` and
        ``navier_fixed`` (``slip_length``, ``T_yield``), ``T_range`` and
        ``goodness``.
    """
    fig, (ax,) = new_figure(1, height=PANEL_HEIGHT + 0.4)
    T, V, V_se = as_array(curve["T"]), as_array(curve["V"]), as_array(curve["V_se"])
    for index, (key, convention, name) in enumerate(
        (
            ("navier", "navier-free-yield", "Navier, $T'_Y$ fitted"),
            ("navier_fixed", "navier-fixed-yield", r"Navier, $T'_Y = \mu_s/\mu$"),
        )
    ):
        fit = curve.get(key)
        if fit is None or not np.isfinite(fit["slip_length"]):
            continue
        color, marker = curve_style(index)
        model = laws.velocity_navier_modified(T, fit["slip_length"], fit["T_yield"])
        usable = T > fit["T_yield"] if key == "navier_fixed" else np.ones(T.shape, dtype=bool)
        _residual_panel(
            ax,
            T[usable],
            V[usable],
            V_se[usable],
            model[usable],
            color=color,
            marker=marker,
            label=_goodness_label(curve, convention, name),
            T_range=curve.get("T_range"),
        )
    _residual_axis(ax)
    ax.set_xlabel(r"$T'$")
    ax.set_ylabel(r"$(V'_{\rm Navier} - V')/{\rm SE}$")
    ax.legend(loc="best", fontsize=SMALL_FONT_SIZE)
    return fig


# -- the figures of one job -------------------------------------------------------


def paper_figures(
    curves: list[dict], trace, force_tables: list, *, mu_s: float, mu_2: float, paper_mu: float | None = None
) -> dict:
    """The paper's figures 1-4, the residuals beside figures 3 and 4, and the force distributions of one run.

    Parameters
    ----------
    curves : list of dict
        The run's curves (:func:`stickslip.analysis.comparison.curve_plot_data`); figure 4
        and its residuals show the first.
    trace : xarray.Dataset
        The run's trace, for figure 2.
    force_tables : list of xarray.Dataset
        The run's force tables, for the force distributions.
    mu_s, mu_2 : float
        mu_s and mu_2 of mu(I) (:func:`stickslip.analysis.mu_s_of`), for figure 4.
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
    }
