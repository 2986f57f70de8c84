"""Figures of a scan and of the extensions: fitted constants along an axis, the Coulomb and small-force limits, the reconciliation.

In the style of :mod:`stickslip.figures.style`; every law drawn comes from
:mod:`stickslip.model.laws`.

Explained in docs/guide/scans.md.
"""

from __future__ import annotations

import itertools
import math
import textwrap

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter

from ..model import laws
from ..model.constants import COMPARED, CONSTANTS, SYMBOLS
from .style import (
    AXIS_LABELS,
    COLUMN_WIDTH,
    PANEL_HEIGHT,
    SMALL_FONT_SIZE,
    as_array,
    curve_style,
    drawn_curves,
    error_bars,
    loggable,
    new_figure,
    optional_array,
    panel_label,
    styled,
    with_note,
)

# -- fitted constants along a scan ---------------------------------------------


@styled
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
    fig, axes = new_figure(n, height=0.75 + 1.05 * n, sharex=True)
    coordinate = summary[axis]
    categorical = coordinate.dtype.kind in "OUS"
    x = np.arange(coordinate.size, dtype=float) if categorical else as_array(coordinate.values)
    others = [d for d in summary["estimate"].dims if d not in (axis, "constant")]
    series = [dict(zip(others, combo)) for combo in itertools.product(*(summary[d].values.tolist() for d in others))]
    # Side by side on a category axis, so that the error bars of series do not hide each other.
    shift = 0.2 / (len(series) - 1) if categorical and len(series) > 1 else 0.0
    for index, (ax, name) in enumerate(zip(axes, constants)):
        for k, selection in enumerate(series):
            color, marker = curve_style(k if others else index)
            sub = summary.sel(selection).sel(constant=name).transpose(axis)
            estimate = as_array(sub["estimate"].values)
            low = as_array(sub["ci_low"].values)
            high = as_array(sub["ci_high"].values)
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
    axes[-1].set_xlabel(AXIS_LABELS.get(axis, coordinate.attrs.get("long_name", axis)))
    if axes:
        axes[0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2, borderaxespad=0.1)
    return fig


# -- Coulomb limit ---------------------------------------------------------------


@styled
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
    fig, (ax,) = new_figure(1)
    for index, curve in enumerate(curves):
        color, marker = curve_style(index)
        gap = 1.0 - as_array(curve["T"])
        V = as_array(curve["V"])
        V_se = optional_array(curve.get("V_se"), V)
        shown = loggable(gap) & np.isfinite(V)
        ax.errorbar(
            gap[shown],
            (V * gap)[shown],
            yerr=error_bars((V_se * gap)[shown]),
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


# -- the exact limits (stickslip.analysis.checks.limits) ------------------------------------------


@styled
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
    curves, note = drawn_curves(curves)
    fig, (ax_v, ax_b) = new_figure(2, sharex=True)
    T_all = np.concatenate([as_array(c["T_mid"]) for c in curves])
    grid = np.geomspace(np.nanmin(T_all), np.nanmax(T_all), 200)
    for index, curve in enumerate(curves):
        color, marker = curve_style(index)
        T = as_array(curve["T_mid"])
        for ax, key in ((ax_v, "velocity"), (ax_b, "beta")):
            y = as_array(curve[key])
            se = optional_array(curve.get(f"{key}_se"), y)
            shown = np.isfinite(y) & (y > 0)
            ax.errorbar(
                T[shown],
                y[shown],
                yerr=error_bars(se[shown]),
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
    ax_v.legend(*with_note(handles, labels, note), loc="upper left")
    handles, labels = ax_b.get_legend_handles_labels()
    handles += [
        Line2D([], [], color="0.3", linewidth=0.8, linestyle=":"),
        Line2D([], [], color="0.5", linewidth=0.8, linestyle="--"),
    ]
    labels += [r"small-$T'$: $n_\theta/n_V$", r"$T'\to 1$: 2"]
    ax_b.legend(handles, labels, loc="best")
    for i, ax in enumerate((ax_v, ax_b)):
        panel_label(ax, i)
    return fig


#: Line styles of the laws in :func:`figure_limits_law`, in the order given.
_LAW_STYLES = ["-", "--", ":", "-."]


def _draw_laws(ax_v, ax_z, curve: dict, T, grid, color, marker) -> None:
    """One curve's laws of :func:`figure_limits_law`: each law on ``grid`` in (a), its residuals at ``T`` in (b)."""
    for j, law in enumerate(curve["laws"]):
        style = _LAW_STYLES[j % len(_LAW_STYLES)]
        p = {k: float(v) for k, v in law["params"].items()}
        if all(math.isfinite(v) for v in p.values()):
            if law["form"] is None:
                model = laws.velocity_force_law(grid, p["alpha"], p["c1"])
            else:
                model = laws.velocity_limits_law(grid, curve["mu"], p["K0"], p["K1"], p["gamma"], p["n"], law["form"])
            ax_v.plot(grid, model, color=color, linewidth=0.8, linestyle=style)
        ax_z.plot(
            T,
            as_array(law["z"]),
            color=color,
            marker=marker,
            linestyle=style,
            linewidth=0.6,
            markerfacecolor="white" if j else color,
            markeredgewidth=0.6,
            markersize=2.0,
        )


@styled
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
    curves, note = drawn_curves(curves)
    fig, (ax_v, ax_z) = new_figure(2, sharex=True, height=1.3 * PANEL_HEIGHT * 2)
    for ax in (ax_v, ax_z):
        ax.axvspan(window[0], window[1], color="0.92", zorder=0, linewidth=0)
    for index, curve in enumerate(curves):
        color, marker = curve_style(index)
        T = as_array(curve["T"])
        V = as_array(curve["V"])
        V_se = optional_array(curve.get("V_se"), V)
        shown = np.isfinite(V) & (V > 0)
        ax_v.errorbar(
            T[shown],
            V[shown],
            yerr=error_bars(V_se[shown]),
            color=color,
            marker=marker,
            linestyle="none",
            markerfacecolor="white",
            markeredgewidth=0.8,
            elinewidth=0.6,
            label=curve["label"],
        )
        grid = np.geomspace(T[T > 0].min(), T.max(), 300)
        _draw_laws(ax_v, ax_z, curve, T, grid, color, marker)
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
    handles, labels = with_note(handles, labels, note)
    ax_v.legend(handles, labels, loc="lower right", title="window fits", title_fontsize=SMALL_FONT_SIZE)
    for i, ax in enumerate((ax_v, ax_z)):
        panel_label(ax, i)
    return fig


# -- reconciliation with the paper ------------------------------------------------


@styled
def figure_reconcile(ds) -> Figure:
    """Each of the paper's five constants against the readings, ranked, at each reading's best mu.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stickslip.analysis.reconciliation.product.readings_dataset` (dimension ``reading`` in rank order).

    Returns
    -------
    matplotlib.figure.Figure
        Six panels sharing the rank axis: alpha, beta, c1, c2, lambda/d (estimate
        and 95 % interval at the best mu; filled where it rounds to the
        paper's value, with the paper's rounding band shaded) and the best mu
        with the range where the best count holds. A legend above the panels
        names each colour, band and line.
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
        ax.tick_params(labelsize=SMALL_FONT_SIZE, direction="in")
    ax = axes[-1]
    ax.vlines(rank, ds["mu_range_low"].values, ds["mu_range_high"].values, color="0.6", linewidth=0.4)
    ax.plot(rank, ds["best_mu"].values, "o", markersize=1.8, color="C2")
    ax.set_yscale("log")
    ax.set_ylabel(r"best $\mu$")
    ax.set_xlabel("reading, ranked (count of constants rounding to the paper's, then distance)")
    ax.tick_params(labelsize=SMALL_FONT_SIZE, direction="in")
    fig.legend(*_reconcile_legend(), loc="outside upper center", ncol=2, fontsize=SMALL_FONT_SIZE)
    return fig


def _reconcile_legend() -> tuple[list, list[str]]:
    """Handles and labels of :func:`figure_reconcile`'s marks, in the order a reader meets them."""
    marker = dict(marker="o", linestyle="none", markersize=3.5)
    entries = [
        (Line2D([], [], color="C3", **marker), "estimate at the best μ, rounds to the paper's value"),
        (
            Line2D([], [], color="C0", markerfacecolor="white", markeredgewidth=0.5, **marker),
            "estimate at the best μ, does not round to it",
        ),
        (
            Line2D([], [], color="0.6", linewidth=0.8, marker="|", markersize=6),
            "95 % bootstrap interval (top readings)",
        ),
        (Line2D([], [], color="0.4", linewidth=0.6), "the paper's printed value"),
        (Patch(facecolor="0.85", edgecolor="none"), "± half its last printed digit"),
        (Line2D([], [], color="C2", **marker), "bottom: the reading's best μ"),
        (Line2D([], [], color="0.6", linewidth=0.8), "bottom: the μ range where its best count holds"),
    ]
    return [handle for handle, _ in entries], [label for _, label in entries]
