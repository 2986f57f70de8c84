"""Figures of the paper (and of its extensions), sized for one journal column.

Every function builds and returns a bare :class:`matplotlib.figure.Figure`
(not made through pyplot), so no backend or screen is involved, nothing
accumulates in pyplot's figure registry, and the module works headless and in
parallel workers; :func:`save_figure` writes a figure as PDF and PNG. Every
wall law drawn here comes from :mod:`stickslip.model.laws`: this module only decides
how it looks.

It holds every figure (the paper's four, their residuals, the scan, limit
and reconciliation figures) around one shared style (:data:`_RC`,
:func:`_new_figure`, :func:`save_figure`); each figure is one function with
its panels in named helpers.
"""

from __future__ import annotations

import functools
import itertools
import math
import pathlib
import textwrap

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle
from matplotlib.ticker import FuncFormatter

from ..model import laws
from ..model.constants import COMPARED, CONSTANTS, SYMBOLS, paper_at_mu
from ..storage import atomic_path

#: One journal column, in inches, and the height of one panel.
COLUMN_WIDTH = 3.4
PANEL_HEIGHT = 2.6
PNG_DPI = 300

_FONT_SIZE = 8
_SMALL_FONT_SIZE = 7

_RC = {
    "font.size": _FONT_SIZE,
    "axes.labelsize": _FONT_SIZE,
    "axes.titlesize": _FONT_SIZE,
    "xtick.labelsize": _SMALL_FONT_SIZE,
    "ytick.labelsize": _SMALL_FONT_SIZE,
    "legend.fontsize": _SMALL_FONT_SIZE,
    "legend.frameon": False,
    "legend.handlelength": 1.6,
    "legend.borderaxespad": 0.3,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "errorbar.capsize": 1.5,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.minor.width": 0.4,
    "ytick.minor.width": 0.4,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "mathtext.fontset": "dejavusans",
    "hatch.linewidth": 0.6,
    # Each figure names its layout itself; these make set_layout_engine(None)
    # mean no layout at all, which save_figure needs.
    "figure.autolayout": False,
    "figure.constrained_layout.use": False,
}

_COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"]
_MARKERS = ["o", "s", "^", "D", "v", "P", "X"]

#: The paper's published laws are drawn in this style in figures 3 and 4:
#: grey and dashed, under the data, so that ours stand out and the gap shows.
_PAPER_STYLE = dict(color="0.55", linestyle=(0, (5, 2.5)), linewidth=1.1, zorder=1.5, gid="paper")
#: The same laws read at the reconciliation's best mu and moved to the run's mu:
#: the same grey, dash-dotted, so that the two readings of the paper pair up.
_PAPER_AT_BEST_MU_STYLE = _PAPER_STYLE | dict(linestyle=(0, (6, 1.5, 1, 1.5)), gid="paper-best-mu")


def _paper(name: str) -> float:
    """The paper's value of a constant (:data:`stickslip.model.constants.CONSTANTS`)."""
    return CONSTANTS[name].paper


#: Labels of the scan axes the pipeline knows about; others use long_name or the name.
_AXIS_LABELS = {
    "mu": r"friction coefficient $\mu$",
    "tau": r"rearrangement time $\tau'$",
    "distribution": "force distribution",
    "variance": r"force variance $\sigma^2$",
    "distribution_variance": r"force variance $\sigma^2$",
}


def _styled(function):
    """Build the figure inside the package's rc style.

    Text objects read the rc parameters when they are created, so the whole
    body of a figure function has to run inside the context.
    """

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with matplotlib.rc_context(_RC):
            return function(*args, **kwargs)

    return wrapper


def _new_figure(n_rows: int = 1, *, height: float | None = None, sharex: bool = False, **subplot_kw):
    """A constrained-layout figure one column wide with ``n_rows`` stacked panels."""
    height = PANEL_HEIGHT * n_rows if height is None else height
    fig = Figure(figsize=(COLUMN_WIDTH, height), layout="constrained")
    axes = fig.subplots(n_rows, 1, sharex=sharex, squeeze=False, subplot_kw=subplot_kw)[:, 0]
    for ax in axes:
        # Ticks are created lazily at draw time, possibly outside the rc
        # context; storing their style on the axis makes it stick.
        ax.tick_params(which="both", labelsize=_SMALL_FONT_SIZE, direction="in", top=True, right=True)
    return fig, list(axes)


def _panel_label(ax, index: int) -> None:
    ax.set_title(f"({'abcdefghijklmnopqrstuvwxyz'[index]})", loc="left", fontsize=_FONT_SIZE, pad=3)


def _style(index: int) -> tuple[str, str]:
    """Colour and marker of the ``index``-th curve of a figure.

    The marker moves on by one every time the colours come round again, so
    no two of the first 49 curves look the same.
    """
    return _COLORS[index % len(_COLORS)], _MARKERS[(index + index // len(_COLORS)) % len(_MARKERS)]


def _array(values) -> np.ndarray:
    return np.asarray(values, dtype=float).ravel()


def _optional_array(values, like: np.ndarray) -> np.ndarray:
    """Error bars may be missing: None becomes NaN (no bar)."""
    if values is None:
        return np.full_like(like, np.nan)
    return _array(values)


def _errors(se: np.ndarray):
    """Error-bar argument of ``errorbar``: None if there is nothing to draw."""
    return None if not np.any(np.isfinite(se)) else np.where(np.isfinite(se), se, 0.0)


# -- saving -------------------------------------------------------------------

_METADATA = {
    # Dates (and the version string in the PNG) would make every save differ.
    "pdf": {"CreationDate": None, "ModDate": None},
    "png": {"Software": None},
}


def save_figure(fig: Figure, stem) -> list[pathlib.Path]:
    """Write ``fig`` as ``stem.pdf`` and ``stem.png`` (300 dpi), atomically, then close it.

    Each file is written through :func:`stickslip.storage.atomic_path`, as every
    product is, so that a reader (or an interrupted pipeline) never sees a
    half-written figure. The output carries
    no dates, so the same figure gives the same bytes on every save.

    The layout (constrained layout, most of a save's time: it measures every
    tick label) is computed once, for the PNG, and the PDF is drawn with the
    same panel positions. Left to itself, each save computes it anew with its
    own renderer's text metrics, which differ between PDF and PNG by a
    fraction of a point.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure; it is closed afterwards.
    stem : str or path-like
        Output path without extension; the folder is created if needed. A dot
        in the name is kept (``fig3_mu0.5`` gives ``fig3_mu0.5.pdf``).

    Returns
    -------
    list of pathlib.Path
        The PDF and PNG paths, in that order.
    """
    stem = pathlib.Path(stem)
    paths = {}
    try:
        # The PNG first: its save computes the layout, which the PDF reuses.
        for fmt in ("png", "pdf"):
            target = stem.parent / f"{stem.name}.{fmt}"
            with atomic_path(target) as temporary, matplotlib.rc_context(_RC):
                fig.savefig(temporary, format=fmt, dpi=PNG_DPI, metadata=_METADATA[fmt])
                # Positions stay where the layout put them. None, not "none"
                # (a placeholder engine): the next save then skips its pre-draw.
                fig.set_layout_engine(None)
            paths[fmt] = target
    finally:
        _close(fig)
    return [paths["pdf"], paths["png"]]


def save_figures(figures: dict, stems: dict) -> list[pathlib.Path]:
    """Build and save figures one after the other, each as :func:`save_figure` does.

    One process draws all the figures of a job: the interpreter, the imports
    and the inputs are paid for once, and only one figure is held at a time.

    Parameters
    ----------
    figures : dict of str to callable
        Name -> function of no arguments that builds the figure (as
        :func:`paper_figures` returns them).
    stems : dict of str to path-like
        Name -> output path without extension, for every name of ``figures``.

    Returns
    -------
    list of pathlib.Path
        The PDF and PNG of each figure, in the order of ``figures``.

    Raises
    ------
    ValueError
        If ``figures`` and ``stems`` do not name the same figures, before any is drawn.
    """
    if set(figures) != set(stems):
        raise ValueError(
            f"figures to draw {sorted(figures)} and their outputs {sorted(stems)} differ: "
            f"{sorted(set(figures) ^ set(stems))}"
        )
    return [path for name, build in figures.items() for path in save_figure(build(), stems[name])]


def _close(fig: Figure) -> None:
    """Release ``fig``: unregister it from pyplot if it was made there (figures of this module are not)."""
    if getattr(fig.canvas, "manager", None) is not None:
        import matplotlib.pyplot as plt  # only needed for figures pyplot knows about

        plt.close(fig)


# -- figure 1 -----------------------------------------------------------------


@_styled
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


@_styled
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
    fig, (ax_force, ax_velocity) = _new_figure(2, height=4.6, sharex=True)
    t = _array(trace["t"].values)
    velocity = _array(trace["velocity"].values)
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
    _panel_label(ax_force, 0)
    _panel_label(ax_velocity, 1)
    return fig


def _driving_force(trace):
    """The fluctuating force of a trace, its sliding threshold, where it opposes motion, and their labels.

    The particle accelerates where the drive T' - P' is positive: with P'
    fluctuating, P' above T' opposes motion; with T' fluctuating (P' = 1),
    T' above 1 promotes it.
    """
    T = float(trace.attrs["T"])
    if trace.attrs.get("fluctuating_force", "P") == "T":
        force = _array(trace["tangential_force"].values)
        threshold = 1.0
        labels = {"force": r"$T'(t')$", "threshold": r"threshold $P' = 1$", "symbol": r"$T'$"}
        return force, threshold, force < threshold, labels
    force = _array(trace["normal_force"].values)
    labels = {"force": r"$P'(t')$", "threshold": rf"threshold $T' = {T:g}$", "symbol": r"$P'$"}
    return force, T, force > T, labels


def _stick_restart_markers(trace, ax_force, ax_velocity, t, force) -> None:
    """Stick and restart events of a trace, on the force and at V' = 0."""
    event_time = _array(trace["event_time"].values) if "event_time" in trace else np.empty(0)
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


def _positive(*arrays) -> np.ndarray:
    """Mask of points that can be shown on log axes (all finite and > 0)."""
    mask = np.ones(arrays[0].shape, dtype=bool)
    for a in arrays:
        mask &= np.isfinite(a) & (a > 0)
    return mask


@_styled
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
    fig, (ax_v, ax_theta) = _new_figure(2, height=2 * PANEL_HEIGHT + extra)
    v_low, v_high = [], []
    for index, curve in enumerate(curves):
        color, marker = _style(index)
        point_style = dict(
            color=color, marker=marker, linestyle="none", markerfacecolor="white", markeredgewidth=0.8, elinewidth=0.6
        )
        shown_range = _velocity_force_curve(ax_v, curve, point_style, log_velocity)
        if shown_range is not None:
            v_low.append(shown_range[0])
            v_high.append(shown_range[1])
        _temperature_velocity_curve(ax_theta, curve, point_style)
    if paper_laws:
        _paper_laws_velocity_temperature(ax_v, ax_theta, curves, _paper_values(), _PAPER_STYLE)
        for mu in _curve_mus(curves) if paper_mu is not None else ():
            _paper_laws_velocity_temperature(ax_v, ax_theta, curves, paper_at_mu(mu, paper_mu), _PAPER_AT_BEST_MU_STYLE)
    _velocity_temperature_axes(ax_v, ax_theta, v_low, v_high, log_velocity)
    handles, labels = ax_v.get_legend_handles_labels()
    if any(c.get("eq1") is not None or c.get("eq2") is not None for c in curves):
        handles.append(Line2D([], [], color="0.3", linewidth=1.0))
        labels.append("fits, eqs. (1) and (2)")
    if paper_laws:
        handles.append(Line2D([], [], **_PAPER_STYLE))
        labels.append(
            f"paper, eqs. (1) and (2):\n{_equals('alpha', _paper('alpha'))}, {_equals('c1', _paper('c1'))}, "
            f"{_equals('c2', _paper('c2'))}, {_equals('beta', _paper('beta'))}"
        )
        if paper_mu is not None:
            handles.append(Line2D([], [], **_PAPER_AT_BEST_MU_STYLE))
            labels.append(_paper_at_best_mu_label(curves, paper_mu, ("c1", "c2")))
    if legend_outside:
        fig.legend(handles, labels, loc="outside upper center", ncol=1)
    else:
        # On a log axis the data rise from the lower left; on a linear one they hug the bottom until T' ~ 0.8.
        ax_v.legend(handles, labels, loc="lower right" if log_velocity else "upper left")
    _panel_label(ax_v, 0)
    _panel_label(ax_theta, 1)
    return fig


def _velocity_force_curve(ax, curve: dict, point_style: dict, log_velocity: bool):
    """<V'> against T' of one curve with its eq1 fit; the (lowest, highest) <V'> drawn, None if none."""
    T = _array(curve["T"])
    V = _array(curve["V"])
    V_se = _optional_array(curve.get("V_se"), V)
    shown = _positive(V) if log_velocity else np.isfinite(V) & np.isfinite(T)
    ax.errorbar(T[shown], V[shown], yerr=_errors(V_se[shown]), label=curve["label"] or "simulation", **point_style)
    if curve.get("eq1") is not None:
        fit = laws.velocity_force_law(_T_GRID, curve["eq1"]["alpha"], curve["eq1"]["c1"])
        ax.plot(_T_GRID, fit, color=point_style["color"], linewidth=1.0, zorder=1)
    if not shown.any():
        return None
    return np.min(V[shown]), np.max((V + np.nan_to_num(V_se))[shown])


def _temperature_velocity_curve(ax, curve: dict, point_style: dict) -> None:
    """Theta' against <V'> of one curve (log-log) with its eq2 fit."""
    V = _array(curve["V"])
    V_se = _optional_array(curve.get("V_se"), V)
    theta = _array(curve["theta"])
    theta_se = _optional_array(curve.get("theta_se"), theta)
    shown = _positive(V, theta)
    ax.errorbar(V[shown], theta[shown], xerr=_errors(V_se[shown]), yerr=_errors(theta_se[shown]), **point_style)
    if curve.get("eq2") is not None and shown.any():
        grid = np.geomspace(V[shown].min() / 2, V[shown].max() * 2, 200)
        ax.plot(
            grid,
            laws.temperature_law(grid, curve["eq2"]["c2"], curve["eq2"]["beta"]),
            color=point_style["color"],
            linewidth=1.0,
            zorder=1,
        )


def _paper_values() -> dict[str, float]:
    """The paper's constants as it prints them."""
    return {name: c.paper for name, c in CONSTANTS.items() if c.paper is not None}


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
    V = np.concatenate([_array(c["V"]) for c in curves]) if curves else np.array([])
    theta = np.concatenate([_array(c["theta"]) for c in curves]) if curves else np.array([])
    shown = _positive(V, theta) if V.size else np.zeros(0, dtype=bool)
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


@_styled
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
    fig, (ax,) = _new_figure(1, height=2.8)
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

    T_sim = _array(curve["T"])
    V_sim = _array(curve["V"])
    V_se = _optional_array(curve.get("V_se"), V_sim)
    label = curve.get("label")
    ax.errorbar(
        T_sim,
        V_sim,
        yerr=_errors(V_se),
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
            laws.velocity_force_law(below, _paper("alpha"), _paper("c1")),
            **_PAPER_STYLE,
            label=f"paper, eq. (1): {_equals('alpha', _paper('alpha'))}, {_equals('c1', _paper('c1'))}",
        )
        ax.plot(
            below,
            finite(laws.velocity_navier_modified(below, _paper("slip_length"), mu_s_ratio)),
            **(_PAPER_STYLE | {"linestyle": (0, (1, 1.5))}),
            label=f"paper, modified Navier: {_equals('slip_length', _paper('slip_length'))}, "
            f"{_equals('T_yield', mu_s_ratio)}",
        )
        if paper_mu is not None:
            moved = paper_at_mu(float(curve["parameters"]["mu"]), paper_mu)
            ax.plot(
                below,
                laws.velocity_force_law(below, moved["alpha"], moved["c1"]),
                **_PAPER_AT_BEST_MU_STYLE,
                label=_paper_at_best_mu_label([curve], paper_mu, ("c1", "slip_length")),
            )
            ax.plot(
                below,
                finite(laws.velocity_navier_modified(below, moved["slip_length"], mu_s_ratio)),
                **(_PAPER_AT_BEST_MU_STYLE | {"linestyle": (0, (1, 1.5, 4, 1.5))}),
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


@_styled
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
    fig, (ax_lin, ax_log) = _new_figure(2, sharex=True)
    tops, bottoms, f_max = [], [], []
    for index, table in enumerate(tables):
        color, _ = _style(index)
        f = _array(table["f"].values)
        pdf = _array(table["pdf"].values)
        hist = _array(table["histogram"].values)
        label = table.attrs.get("label", f"table {index}")
        _steps(ax_lin, table, hist, color=color, linewidth=0.6, alpha=0.7)
        # Empty bins would drop to the bottom of a log axis; leave gaps instead.
        _steps(ax_log, table, np.where(hist > 0, hist, np.nan), color=color, linewidth=0.6, alpha=0.7)
        for ax in (ax_lin, ax_log):
            ax.plot(f, pdf, color=color, linewidth=1.2, label=label)
        positive = np.concatenate((pdf[_positive(pdf)], hist[_positive(hist)]))
        if positive.size:
            tops.append(positive.max())
        # The histogram sets how far down the tail is worth showing; the pdf alone may go to 1e-300.
        resolved = hist[_positive(hist)] if _positive(hist).any() else pdf[_positive(pdf)]
        if resolved.size:
            bottoms.append(resolved.min())
        f_max.append(float(np.nanmax(np.append(f, _array(table["bin_bounds"].values)))))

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
    _panel_label(ax_lin, 0)
    _panel_label(ax_log, 1)
    return fig


# -- fitted constants along a scan ---------------------------------------------


@_styled
def figure_constants(summary, axis: str, *, paper_values: bool = True) -> Figure:
    """How each fitted constant moves along one scan axis.

    Parameters
    ----------
    summary : xarray.Dataset
        Dims (``axis``, ``constant``) and possibly further scan dimensions;
        variables ``estimate``, ``ci_low``, ``ci_high``; coordinate
        ``constant`` (alpha, beta, c1, c2, slip_length, ...). Every
        combination of the further dimensions is drawn as its own series,
        one colour each, with a legend.
    axis : str
        The scan dimension, or a coordinate along one (e.g. the variance of
        each distribution), which then replaces that dimension, sorted.
        String coordinates (e.g. distribution labels) are plotted as
        categories.
    paper_values : bool
        Draw the paper's value of each constant (``laws.PAPER_CONSTANTS``) as
        a dashed line.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per constant, stacked, sharing the x axis; error bars are
        the confidence intervals.
    """
    if axis not in summary.dims:
        (dimension,) = summary[axis].dims
        summary = summary.swap_dims({dimension: axis}).sortby(axis)
    constants = [str(c) for c in np.asarray(summary["constant"].values)]
    n = len(constants)
    fig, axes = _new_figure(n, height=0.75 + 1.05 * n, sharex=True)
    coordinate = summary[axis]
    categorical = coordinate.dtype.kind in "OUS"
    x = np.arange(coordinate.size, dtype=float) if categorical else _array(coordinate.values)
    others = [d for d in summary["estimate"].dims if d not in (axis, "constant")]
    series = [dict(zip(others, combo)) for combo in itertools.product(*(summary[d].values.tolist() for d in others))]
    # Side by side on a category axis, so that the error bars of series do not hide each other.
    shift = 0.2 / (len(series) - 1) if categorical and len(series) > 1 else 0.0
    for index, (ax, name) in enumerate(zip(axes, constants)):
        for k, selection in enumerate(series):
            color, marker = _style(k if others else index)
            sub = summary.sel(selection).sel(constant=name).transpose(axis)
            estimate = _array(sub["estimate"].values)
            low = _array(sub["ci_low"].values)
            high = _array(sub["ci_high"].values)
            yerr = np.vstack((np.clip(estimate - low, 0, None), np.clip(high - estimate, 0, None)))
            label = ", ".join(f"{d}={v}" for d, v in selection.items()) if others else "fit (CI)"
            ax.errorbar(
                x + (k - (len(series) - 1) / 2) * shift,
                estimate,
                yerr=np.nan_to_num(yerr),
                color=color,
                marker=marker,
                markersize=3.5,
                linestyle="-" if not categorical else "none",
                linewidth=0.5,
                elinewidth=0.7,
                label=label,
            )
        if paper_values and name in laws.PAPER_CONSTANTS:
            ax.axhline(CONSTANTS[name].paper, color="0.4", linewidth=0.8, linestyle="--", label="paper")
        ax.set_ylabel(CONSTANTS[name].latex if name in CONSTANTS else name)
        ax.margins(x=0.08, y=0.25)
    if categorical:
        # Wrapped rather than rotated: distribution labels are long and a
        # slanted label steals width from every panel above it.
        width = max(8, 42 // max(x.size, 1))
        labels = [
            textwrap.fill(str(v), width, break_on_hyphens=False, break_long_words=False) for v in coordinate.values
        ]
        axes[-1].set_xticks(x, labels, rotation=90 if x.size > 6 else 0)
    axes[-1].set_xlabel(_AXIS_LABELS.get(axis, coordinate.attrs.get("long_name", axis)))
    if axes:
        axes[0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2, borderaxespad=0.1)
    return fig


# -- Coulomb limit ---------------------------------------------------------------


@_styled
def figure_coulomb_limit(curves: list[dict]) -> Figure:
    """Approach to the Coulomb limit: <V'>(1 - T') against 1 - T'.

    Near T' = 1 the mean drive vanishes and <V'> diverges as limit/(1 - T');
    the product tends to the exact constant mu tau sigma^2/2 (laws.coulomb_limit).

    Parameters
    ----------
    curves : list of dict
        Each with ``label``, ``T``, ``V``, ``V_se`` (arrays over T') and
        ``limit`` (float, mu tau sigma^2/2).

    Returns
    -------
    matplotlib.figure.Figure
        Log x axis; the limit of each curve as a dashed line in its colour.
    """
    fig, (ax,) = _new_figure(1)
    for index, curve in enumerate(curves):
        color, marker = _style(index)
        gap = 1.0 - _array(curve["T"])
        V = _array(curve["V"])
        V_se = _optional_array(curve.get("V_se"), V)
        shown = _positive(gap) & np.isfinite(V)
        ax.errorbar(
            gap[shown],
            (V * gap)[shown],
            yerr=_errors((V_se * gap)[shown]),
            color=color,
            marker=marker,
            linestyle="-",
            linewidth=0.5,
            markerfacecolor="white",
            markeredgewidth=0.8,
            elinewidth=0.6,
            label=curve["label"],
        )
        limit = curve.get("limit")
        if limit is not None and math.isfinite(limit):
            ax.axhline(limit, color=color, linewidth=0.8, linestyle="--", zorder=0)
    ax.set_xscale("log")
    ax.set_xlabel(r"$1 - T'$")
    ax.set_ylabel(r"$\langle V'\rangle\,(1 - T')$")
    handles, labels = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], color="0.3", linewidth=0.8, linestyle="--"))
    labels.append(r"exact limit $\mu\tau\sigma^2/2$")
    ax.legend(handles, labels, loc="best")
    return fig


# -- the exact limits (stickslip.analysis.limits) ------------------------------------------


@_styled
def figure_local_exponents(curves: list[dict]) -> Figure:
    """Local exponents of <V'>(T') and theta'(<V'>) against T', with the predicted limits.

    Parameters
    ----------
    curves : list of dict
        Each with ``label``, ``T_mid`` (geometric midpoints of consecutive
        T'), ``velocity`` and ``velocity_se`` (d ln V'/d ln T' and its
        bootstrap SE), ``beta`` and ``beta_se`` (d ln theta'/d ln V'), and
        the predicted small-T' values ``predicted_velocity``,
        ``predicted_beta`` (NaN: none), all arrays over the pairs or floats.

    Returns
    -------
    matplotlib.figure.Figure
        (a) d ln V'/d ln T' on log axes with each curve's small-T' power
        (dotted, its colour) and the Coulomb asymptote T'/(1 - T') (grey
        dashed); (b) d ln theta'/d ln V' with the predicted small-T' beta
        (dotted) and the T' -> 1 value 2 (grey dashed).
    """
    fig, (ax_v, ax_b) = _new_figure(2, sharex=True)
    T_all = np.concatenate([_array(c["T_mid"]) for c in curves])
    grid = np.geomspace(np.nanmin(T_all), np.nanmax(T_all), 200)
    for index, curve in enumerate(curves):
        color, marker = _style(index)
        T = _array(curve["T_mid"])
        for ax, key in ((ax_v, "velocity"), (ax_b, "beta")):
            y = _array(curve[key])
            se = _optional_array(curve.get(f"{key}_se"), y)
            shown = np.isfinite(y) & (y > 0)
            ax.errorbar(
                T[shown],
                y[shown],
                yerr=_errors(se[shown]),
                color=color,
                marker=marker,
                linestyle="-",
                linewidth=0.5,
                markerfacecolor="white",
                markeredgewidth=0.8,
                elinewidth=0.6,
                label=curve["label"],
            )
            predicted = curve.get(f"predicted_{key}")
            if predicted is not None and math.isfinite(predicted):
                ax.axhline(predicted, color=color, linewidth=0.8, linestyle=":", zorder=0)
    coulomb = grid >= 0.3  # below, T'/(1 - T') is far under every small-T' power and only squeezes the axis
    ax_v.plot(grid[coulomb], (grid / (1.0 - grid))[coulomb], color="0.5", linewidth=0.8, linestyle="--", zorder=0)
    ax_b.axhline(2.0, color="0.5", linewidth=0.8, linestyle="--", zorder=0)
    ax_v.set_xscale("log")
    ax_v.set_yscale("log")
    ax_v.set_ylabel(r"$d\ln\langle V'\rangle / d\ln T'$")
    ax_b.set_ylabel(r"$d\ln\theta' / d\ln\langle V'\rangle$")
    ax_b.set_xlabel(r"$T'$")
    handles, labels = ax_v.get_legend_handles_labels()
    handles += [
        Line2D([], [], color="0.3", linewidth=0.8, linestyle=":"),
        Line2D([], [], color="0.5", linewidth=0.8, linestyle="--"),
    ]
    labels += ["small-$T'$ prediction", r"$T'/(1-T')$ (Coulomb)"]
    ax_v.legend(handles, labels, loc="upper left")
    handles, labels = ax_b.get_legend_handles_labels()
    handles += [
        Line2D([], [], color="0.3", linewidth=0.8, linestyle=":"),
        Line2D([], [], color="0.5", linewidth=0.8, linestyle="--"),
    ]
    labels += [r"small-$T'$: $n_\theta/n_V$", r"$T'\to 1$: 2"]
    ax_b.legend(handles, labels, loc="best")
    for i, ax in enumerate((ax_v, ax_b)):
        _panel_label(ax, i)
    return fig


#: Line styles of the laws in :func:`figure_limits_law`, in the order given.
_LAW_STYLES = ["-", "--", ":", "-."]


@_styled
def figure_limits_law(curves: list[dict], window) -> Figure:
    """<V'> against T' with eq1 and the limits laws fitted in a window, and their residuals.

    Parameters
    ----------
    curves : list of dict
        Each with ``label``, ``mu``, ``T``, ``V``, ``V_se`` (arrays over T')
        and ``laws``: a list of {``name``, ``form`` (None for eq1, else the
        form of :func:`stickslip.model.laws.velocity_limits_law`), ``params``
        (eq1: alpha, c1; a limits law: K0, K1, gamma, n; NaN if the fit
        failed) and ``z`` ((model - data)/SE at every T')}, the window fits,
        in the same order for every curve.
    window : (float, float)
        The fitting window in T', shaded.

    Returns
    -------
    matplotlib.figure.Figure
        (a) log-log <V'> with every law (one line style per law, from
        :mod:`stickslip.model.laws`); (b) (model - data)/SE on a symlog axis
        (linear within +-1), same styles.
    """
    fig, (ax_v, ax_z) = _new_figure(2, sharex=True, height=1.3 * PANEL_HEIGHT * 2)
    for ax in (ax_v, ax_z):
        ax.axvspan(window[0], window[1], color="0.92", zorder=0, linewidth=0)
    for index, curve in enumerate(curves):
        color, marker = _style(index)
        T = _array(curve["T"])
        V = _array(curve["V"])
        V_se = _optional_array(curve.get("V_se"), V)
        shown = np.isfinite(V) & (V > 0)
        ax_v.errorbar(
            T[shown],
            V[shown],
            yerr=_errors(V_se[shown]),
            color=color,
            marker=marker,
            linestyle="none",
            markerfacecolor="white",
            markeredgewidth=0.8,
            elinewidth=0.6,
            label=curve["label"],
        )
        grid = np.geomspace(T[T > 0].min(), T.max(), 300)
        for j, law in enumerate(curve["laws"]):
            style = _LAW_STYLES[j % len(_LAW_STYLES)]
            p = {k: float(v) for k, v in law["params"].items()}
            if all(math.isfinite(v) for v in p.values()):
                if law["form"] is None:
                    model = laws.velocity_force_law(grid, p["alpha"], p["c1"])
                else:
                    model = laws.velocity_limits_law(
                        grid, curve["mu"], p["K0"], p["K1"], p["gamma"], p["n"], law["form"]
                    )
                ax_v.plot(grid, model, color=color, linewidth=0.8, linestyle=style)
            ax_z.plot(
                T,
                _array(law["z"]),
                color=color,
                marker=marker,
                linestyle=style,
                linewidth=0.6,
                markerfacecolor="white" if j else color,
                markeredgewidth=0.6,
                markersize=2.0,
            )
    ax_z.axhline(0.0, color="0.3", linewidth=0.5)
    ax_v.set_xscale("log")
    ax_v.set_yscale("log")
    ax_z.set_yscale("symlog", linthresh=1.0)
    ax_z.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax_v.set_ylabel(r"$\langle V'\rangle$")
    ax_z.set_ylabel(r"(model $-$ data)/SE")
    ax_z.set_xlabel(r"$T'$")
    handles, labels = ax_v.get_legend_handles_labels()
    for j, law in enumerate(curves[0]["laws"] if curves else []):
        handles.append(Line2D([], [], color="0.3", linewidth=0.8, linestyle=_LAW_STYLES[j % len(_LAW_STYLES)]))
        labels.append(law["name"].replace("_", " "))
    ax_v.legend(handles, labels, loc="lower right", title="window fits", title_fontsize=_SMALL_FONT_SIZE)
    for i, ax in enumerate((ax_v, ax_z)):
        _panel_label(ax, i)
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


@_styled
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
    fig, (ax_v, ax_theta) = _new_figure(2, height=2 * PANEL_HEIGHT + 0.3, sharex=True)
    for index, curve in enumerate(curves):
        color, marker = _style(index)
        T, V, theta = _array(curve["T"]), _array(curve["V"]), _array(curve["theta"])
        prefix = f"{curve['label']}, " if curve["label"] else ""
        if curve.get("eq1") is not None:
            model = laws.velocity_force_law(T, curve["eq1"]["alpha"], curve["eq1"]["c1"])
            _residual_panel(
                ax_v,
                T,
                V,
                _array(curve["V_se"]),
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
                _array(curve["theta_se"]),
                model,
                color=color,
                marker=marker,
                label=prefix + _goodness_label(curve, "temperature-weighted", "eq. (2)"),
                T_range=curve.get("T_range"),
            )
    for ax, quantity in ((ax_v, r"\langle V'\rangle"), (ax_theta, r"\theta'")):
        _residual_axis(ax)
        ax.set_ylabel(rf"$({quantity}_{{\rm fit}} - {quantity})/{{\rm SE}}$")
        ax.legend(loc="best", fontsize=_SMALL_FONT_SIZE)
    ax_theta.set_xlabel(r"$T'$")
    _panel_label(ax_v, 0)
    _panel_label(ax_theta, 1)
    return fig


@_styled
def figure_residuals_boundary_conditions(curve: dict) -> Figure:
    """Residuals of the figure-4 Navier fits, (V'_Navier - V')/SE(V') against T', T'_Y fitted and fixed.

    Parameters
    ----------
    curve : dict
        As for :func:`figure_velocity_temperature`, plus ``navier`` and
        ``navier_fixed`` (``slip_length``, ``T_yield``), ``T_range`` and
        ``goodness``.
    """
    fig, (ax,) = _new_figure(1, height=PANEL_HEIGHT + 0.4)
    T, V, V_se = _array(curve["T"]), _array(curve["V"]), _array(curve["V_se"])
    for index, (key, convention, name) in enumerate(
        (
            ("navier", "navier-free-yield", "Navier, $T'_Y$ fitted"),
            ("navier_fixed", "navier-fixed-yield", r"Navier, $T'_Y = \mu_s/\mu$"),
        )
    ):
        fit = curve.get(key)
        if fit is None or not np.isfinite(fit["slip_length"]):
            continue
        color, marker = _style(index)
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
    ax.legend(loc="best", fontsize=_SMALL_FONT_SIZE)
    return fig


# -- reconciliation with the paper ------------------------------------------------


@_styled
def figure_reconcile(ds) -> Figure:
    """Each of the paper's five constants against the readings, ranked, at each reading's best mu.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stickslip.analysis.reconciliation.readings_dataset` (dimension ``reading`` in rank order).

    Returns
    -------
    matplotlib.figure.Figure
        Six panels sharing the rank axis: alpha, beta, c1, c2, lambda/d (estimate
        and 95 % interval at the best mu; filled where it rounds to the
        paper's value, with the paper's rounding band shaded) and the best mu
        with the range where the best count holds.
    """
    rank = ds["reading"].values
    fig = Figure(figsize=(2 * COLUMN_WIDTH, 6 * 1.35), layout="constrained")
    axes = fig.subplots(6, 1, sharex=True)
    for ax, name in zip(axes, COMPARED):
        estimate = ds[f"{name}_estimate_best_mu"].values
        low, high = ds[f"{name}_ci_low_best_mu"].values, ds[f"{name}_ci_high_best_mu"].values
        inside = ds[f"{name}_rounds_to_paper"].values.astype(bool)
        paper, rounding = CONSTANTS[name].paper, CONSTANTS[name].paper_rounding
        ax.axhspan(paper - rounding, paper + rounding, color="0.85", zorder=0)
        ax.axhline(paper, color="0.4", linewidth=0.6)
        ax.vlines(rank, low, high, color="0.6", linewidth=0.4)
        ax.plot(
            rank[~inside],
            estimate[~inside],
            "o",
            markersize=1.8,
            color="C0",
            markerfacecolor="white",
            markeredgewidth=0.5,
        )
        ax.plot(rank[inside], estimate[inside], "o", markersize=1.8, color="C3")
        ax.set_ylabel(SYMBOLS[name])
        ax.tick_params(labelsize=_SMALL_FONT_SIZE, direction="in")
    ax = axes[-1]
    ax.vlines(rank, ds["mu_range_low"].values, ds["mu_range_high"].values, color="0.6", linewidth=0.4)
    ax.plot(rank, ds["best_mu"].values, "o", markersize=1.8, color="C2")
    ax.set_yscale("log")
    ax.set_ylabel(r"best $\mu$")
    ax.set_xlabel("reading, ranked (count of constants rounding to the paper's, then distance)")
    ax.tick_params(labelsize=_SMALL_FONT_SIZE, direction="in")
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
