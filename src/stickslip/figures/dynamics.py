"""The paper's figures 1 and 2: the model's schematic and an example of its local dynamics.

Figure 1 (:func:`figure_schematic`) draws the particle on the plane and the
forces on it; figure 2 (:func:`figure_dynamics`) a recorded trajectory: the
fluctuating force against the sliding threshold, and V'(t'), with the stuck
periods and the stick and restart events. Drawn in the style of
:mod:`stickslip.figures.style`.

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle

from .style import COLUMN_WIDTH, as_array, new_figure, panel_label, styled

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

    _draw_forces(ax, center, radius)
    _draw_diameter(ax, radius)

    ax.set_xlim(-1.9, 1.9)
    ax.set_ylim(-0.2, 1.8)
    return fig


def _arrow(ax, start, end, color="black", **kw):
    """A force of figure 1: a solid arrow from ``start`` to ``end``."""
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


def _draw_forces(ax, center, radius) -> None:
    """Figure 1's forces P, T and F and the velocity V, each with its symbol."""
    # Normal force: pushes down on the top of the particle.
    _arrow(ax, (0.0, 1.75), (0.0, 2 * radius))
    ax.text(0.1, 1.45, "$P$", ha="left", va="center")
    # Tangential pull applied at the centre.
    _arrow(ax, center, (1.35, radius))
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
    _arrow(ax, (0.0, 0.04), (-1.0, 0.04), color="#D55E00")
    ax.text(-0.95, 0.2, "$F$", ha="left", va="center", color="#D55E00")


def _draw_diameter(ax, radius) -> None:
    """Figure 1's diameter d, as a dimension line left of the particle."""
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
        A recorded trajectory (:func:`stickslip.simulation.trajectory.trajectory`):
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

    _shade_stuck(stuck, t, ax_force, ax_velocity)
    _fill_driving_force(ax_force, t, force, threshold, opposes)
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
    _legend_above_both(fig, ax_force, ax_velocity, labels)
    panel_label(ax_force, 0)
    panel_label(ax_velocity, 1)
    return fig


def _shade_stuck(stuck, t, ax_force, ax_velocity) -> None:
    """Shade figure 2's stuck periods in both panels (labelled once)."""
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


def _fill_driving_force(ax_force, t, force, threshold, opposes) -> None:
    """Fill between the force and its threshold, in one colour where it opposes motion and another where it promotes it."""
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


def _legend_above_both(fig, ax_force, ax_velocity, labels) -> None:
    """One legend above both panels of figure 2: the traces fill the panels and leave no free corner."""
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
