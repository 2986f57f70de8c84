"""The force distributions of a run: each density beside the histogram of its sample, on linear and log axes.

:func:`figure_forces` draws them from the run's force tables, in the style of
:mod:`stickslip.figures.style`.

Explained in docs/guide/forces.md.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .style import PANEL_HEIGHT, as_array, curve_style, legend_above, loggable, new_figure, panel_label, styled


def _steps(ax, table, values, bounds="bin_bounds", **kw):
    """``values`` over the bins of ``table`` (edges in its variable ``bounds``) as a step outline.

    Drawn as a plain line rather than with ``stairs`` so that NaN values (and
    gaps between bins) break the outline instead of dropping to the axis.
    """
    low, high = np.asarray(table[bounds].values, dtype=float).T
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

        A table of an empirical density from samples also holds
        ``data_histogram(data_bin)`` with edges ``data_bin_bounds``
        (:func:`stickslip.products.datasets.data_histogram`): its data on bins
        of equal probability, drawn bold over its law, which is drawn thin.

    Returns
    -------
    matplotlib.figure.Figure
        Top: linear density. Bottom: the same on a log scale, to show the tail.
    """
    rows = len(tables) + 2 + any("data_histogram" in table for table in tables)
    fig, (ax_lin, ax_log) = new_figure(2, height=2 * PANEL_HEIGHT + 0.15 * rows, sharex=True)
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
        data = "data_histogram" in table
        for ax in (ax_lin, ax_log):
            # An empirical law is as noisy as its ten samples a quantile bin: drawn thin, under the data's histogram.
            ax.plot(f, pdf, color=color, linewidth=0.5 if data else 1.2, alpha=0.4 if data else 1.0, label=label)
            if data:
                _steps(
                    ax, table, as_array(table["data_histogram"].values), "data_bin_bounds", color=color, linewidth=1.4
                )
        # An empirical law's spikes (ten samples a quantile bin) would set the scale: its data's histogram does.
        shown = as_array(table["data_histogram"].values) if data else pdf
        positive = np.concatenate((shown[loggable(shown)], hist[loggable(hist)]))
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
    labels += ["density the simulation samples", "histogram of a sample it draws"]
    data_bins = sorted({int(t.attrs["data_bins"]) for t in tables if "data_histogram" in t})
    if data_bins:
        handles.append(Line2D([], [], color="0.3", linewidth=1.4, drawstyle="steps-mid"))
        bars = " or ".join(str(n) for n in data_bins)
        labels.append(f"its data, {bars} bins of equal probability")
    # Above the panels: an empirical law's spikes reach every corner of the linear one.
    legend_above(ax_lin, handles, labels, inset=0.08)
    panel_label(ax_lin, 0)
    panel_label(ax_log, 1)
    return fig
