"""The residuals of the fits beside the paper's figures 3 and 4, each point's misfit over its standard error.

:func:`figure_residuals_velocity_temperature` shows those of eqs. (1) and
(2), :func:`figure_residuals_boundary_conditions` those of the Navier fits,
T'_Y fitted and fixed; the laws come from :mod:`stickslip.model.laws`, the
look from :mod:`stickslip.figures.style`.

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import math

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from ..model import laws
from .style import (
    PANEL_HEIGHT,
    SMALL_FONT_SIZE,
    as_array,
    curve_style,
    drawn_curves,
    legend_above,
    new_figure,
    panel_label,
    styled,
)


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
    # Two lines: on one, the legend above a one-column panel would be wider than the panel.
    return f"{name}:\nχ²/dof = {chi2_dof:.3g}, max |dev| {100 * deviation:.3g} %"


@styled
def figure_residuals_velocity_temperature(curves: list[dict]) -> Figure:
    """Residuals of the figure-3 fits: eq1's <V'>(T') and eq2's theta'(<V'>), each over its SE, against T'.

    Parameters
    ----------
    curves : list of dict
        As for :func:`stickslip.figures.slip.figure_velocity_temperature`,
        plus ``T_range`` (the fitted window) and ``goodness`` (convention ->
        goodness of fit) if known.

    Returns
    -------
    matplotlib.figure.Figure
        Top: (V'_eq1 - V')/SE(V'); bottom: (theta'_eq2 - theta')/SE(theta'); a
        symmetric-log axis (residuals run from O(1) to hundreds), dotted lines
        at +-2, hollow markers outside the fitted window.
    """
    curves, note = drawn_curves(curves)
    fig, (ax_v, ax_theta) = new_figure(
        2, height=2 * PANEL_HEIGHT + 0.3 + 0.45 * len(curves) + 0.15 * (note is not None), sharex=True
    )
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
        # Above the panel: inside, the residuals (from -100 to 100 SE) and the zero line leave no free corner.
        legend_above(ax, inset=0.08, fontsize=SMALL_FONT_SIZE, note=note)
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
        As for :func:`stickslip.figures.slip.figure_velocity_temperature`,
        plus ``navier`` and ``navier_fixed`` (``slip_length``, ``T_yield``),
        ``T_range`` and ``goodness``.
    """
    fig, (ax,) = new_figure(1, height=PANEL_HEIGHT + 1.0)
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
    legend_above(ax, fontsize=SMALL_FONT_SIZE)
    return fig
