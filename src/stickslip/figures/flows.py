"""The figures of the flows (flows.nc, :func:`stickslip.flows.product.flows_dataset`).

* ``flows_profiles``: the velocity profile of each geometry under the four
  wall conditions, at the middle value of its parameter;
* ``flows_chute``: the chute's flow rate and base slip against the
  inclination, for every depth;
* ``flows_navier``: the wall law in the paper's units, V' against T',
  beside the Navier reading of it under mu(I) (the Navier line);
* ``flows_gain``: the flow-rate gain of the wall law over no slip on the
  chute, against the inclination and the walls' friction.

Where the bulk is static and the law still slips (regime ``bulk_static``)
the curve is drawn dashed and grey, and a condition with no steady state
is named in the legend without a curve: neither passes for a flow.
"""

from __future__ import annotations

import numpy as np

from .style import COLORS, curve_style, new_figure, panel_label, styled

__all__ = ["flow_figures"]

#: Colour and label of each wall condition.
CONDITION_STYLE = {
    "no_slip": (COLORS[6], "no slip"),
    "coulomb": (COLORS[1], "Coulomb"),
    "wall_law": (COLORS[0], "wall law"),
    "navier": (COLORS[2], "Navier, fixed-yield slip length"),
}
STATIC_STYLE = dict(color="0.5", linestyle=(0, (4, 2)))
#: Coulomb often coincides with no slip: dashed over it, so both show.
DASHES = {"coulomb": (0, (3, 2))}


def _middle(n: int) -> int:
    return (n - 1) // 2


def _law_friction(ds) -> int:
    """Index of the wall friction closest to the law's own mu (the run's walls)."""
    return int(np.argmin(np.abs(ds["wall_friction"].values - float(ds.attrs["law_mu"]))))


def _profile(ax, ds, prefix, selection, position, *, across):
    """One geometry's four profiles; ``across``: position on the x axis (vertical chute)."""
    d = float(ds.attrs["grains_diameter"])
    for condition in ds["condition"].values:
        colour, label = CONDITION_STYLE[str(condition)]
        where = {"condition": condition, **selection}
        regime = str(ds[f"{prefix}_regime"].sel(where).values)
        u = ds[f"{prefix}_velocity"].sel(where).values
        if regime == "no_steady_state":
            ax.plot([], [], color=colour, label=f"{label}: no steady state")
            continue
        style = (
            dict(color=colour, linestyle=DASHES.get(str(condition), "-")) if regime != "bulk_static" else STATIC_STYLE
        )
        text = label if regime != "bulk_static" else f"{label}: bulk static (law extrapolated)"
        if across:
            ax.plot(position / d, u, label=text, **style)
        else:
            ax.plot(u, position / d, label=text, **style)


@styled
def figure_profiles(ds):
    fig, axes = new_figure(3, height=7.4)
    j = _law_friction(ds)
    mu_w = float(ds["wall_friction"].values[j])
    a, b = _middle(ds.sizes["chute_depth"]), _middle(ds.sizes["chute_angle"])
    select = {"wall_friction": ds["wall_friction"].values[j]}
    chute = {**select, "chute_depth": ds["chute_depth"].values[a], "chute_angle": ds["chute_angle"].values[b]}
    _profile(axes[0], ds, "chute", chute, ds["chute_height"].values[a], across=False)
    axes[0].set(xlabel="velocity (m/s)", ylabel="height above the base y/d")
    axes[0].set_title(
        f"chute, θ = {float(chute['chute_angle']):g}°, h = {float(chute['chute_depth']) * 1e3:g} mm, μ_w = {mu_w:.4g}",
        loc="right",
        fontsize=6,
    )
    # A speed where the bulk shears under the law, and the fastest where it does not (drawn apart)
    regimes = ds["shear_regime"].sel(condition="wall_law", **select).values
    flowing = np.flatnonzero(regimes == "flowing")
    c = int(flowing[_middle(flowing.size)]) if flowing.size else _middle(ds.sizes["shear_speed"])
    shear = {**select, "shear_speed": ds["shear_speed"].values[c]}
    _profile(axes[1], ds, "shear", shear, ds["shear_position"].values, across=False)
    static = np.flatnonzero(regimes == "bulk_static")
    if static.size:
        speed = float(ds["shear_speed"].values[static[-1]])
        u = ds["shear_velocity"].sel(condition="wall_law", shear_speed=speed, **select).values
        d = float(ds.attrs["grains_diameter"])
        axes[1].plot(
            u, ds["shear_position"].values / d, label=f"wall law, U = {speed:g} m/s: bulk static", **STATIC_STYLE
        )
    axes[1].set(xlabel="velocity (m/s)", ylabel="distance from the lower wall y/d")
    axes[1].set_title(f"plane shear, U = {float(shear['shear_speed']):g} m/s", loc="right", fontsize=6)
    e = _middle(ds.sizes["vchute_case"])
    vertical = {**select, "vchute_case": e}
    _profile(axes[2], ds, "vchute", vertical, ds["vchute_position"].values, across=True)
    axes[2].set(xlabel="distance from the centre line x/d", ylabel="velocity, downwards (m/s)")
    sigma_w = float(ds["vchute_normal_stress"].values[e])
    axes[2].set_title(f"vertical chute, σ_w = {sigma_w:g} Pa", loc="right", fontsize=6)
    for i, ax in enumerate(axes):
        panel_label(ax, i)
        ax.legend(loc="upper left", fontsize=5)
    return fig


@styled
def figure_chute(ds):
    fig, axes = new_figure(2, height=5.2, sharex=True)
    j = _law_friction(ds)
    theta = ds["chute_angle"].values
    dashes = ["-", "--", ":", "-."]
    for a, depth in enumerate(ds["chute_depth"].values):
        for condition in ds["condition"].values:
            colour, label = CONDITION_STYLE[str(condition)]
            sel = {"condition": condition, "wall_friction": ds["wall_friction"].values[j], "chute_depth": depth}
            q = ds["chute_flow_rate"].sel(sel).values
            slip = ds["chute_slip_velocity"].sel(sel).values[:, 0]
            axes[0].plot(theta, q, color=colour, linestyle=dashes[a % 4], marker="o", markersize=2)
            if condition != "no_slip":
                axes[1].plot(theta, slip, color=colour, linestyle=dashes[a % 4], marker="o", markersize=2)
    axes[0].set(yscale="log", ylabel="flow rate per width q (m²/s)")
    axes[1].set(yscale="symlog", ylabel="base slip (m/s)", xlabel="inclination θ (degrees)")
    axes[1].set_yscale("symlog", linthresh=1e-3)
    # One legend entry per condition (colour) and per depth (line style), not per pair
    for condition in ds["condition"].values:
        colour, label = CONDITION_STYLE[str(condition)]
        axes[0].plot([], [], color=colour, label=label)
    for a, depth in enumerate(ds["chute_depth"].values):
        axes[0].plot([], [], color="0.3", linestyle=dashes[a % 4], label=f"h = {depth * 1e3:g} mm")
    axes[0].legend(fontsize=5, ncol=2, loc="upper left")
    axes[1].set_ylim(bottom=0)
    axes[0].set_title(
        f"μ_w = {float(ds['wall_friction'].values[j]):.4g}; gaps: no steady state", loc="right", fontsize=6
    )
    for i, ax in enumerate(axes):
        panel_label(ax, i)
    return fig


@styled
def figure_navier(ds):
    fig, axes = new_figure(1)
    ax = axes[0]
    T = ds["law_T"].values
    j = _law_friction(ds)
    law = ds["law_velocity"].values[j]
    navier = ds["navier_velocity"].values[j]
    mu_w = float(ds["wall_friction"].values[j])
    k = float(ds["navier_constant"].values[j])
    lam = float(ds["navier_slip_length"].values[j]) / float(ds.attrs["grains_diameter"])
    ax.plot(T, law, color=CONDITION_STYLE["wall_law"][0], label=f"wall law, μ_w = {mu_w:.4g}")
    finite = np.isfinite(navier)
    ax.plot(
        T[finite],
        navier[finite],
        color=CONDITION_STYLE["navier"][0],
        label=f"Navier under μ(I), fixed yield: k = {k:.3g}, λ/d = {lam:.3g}",
    )
    fitted = ds["navier_fitted_velocity"].values[j]
    ax.plot(T, fitted, color="0.55", linestyle=(0, (5, 2.5)), label="free-yield fit, k (T' − T'_Y)/(1 − T')")
    ax.axvline(float(ds.attrs["rheology_mu_s"]) / mu_w, color="0.6", linewidth=0.6, linestyle=":")
    ax.axvline(min(float(ds.attrs["rheology_mu_2"]) / mu_w, 1.0), color="0.6", linewidth=0.6, linestyle=":")
    top = 2 * float(law[np.argmin(np.abs(T - 0.9))])
    ax.set(xlabel="T' = τ_w/(μ_w σ_w)", ylabel="V' = V √(m/(⟨P⟩d))", ylim=(0, top), xlim=(0, 1))
    ax.legend(loc="upper left")
    return fig


@styled
def figure_gain(ds):
    several = ds.sizes["wall_friction"] > 1
    fig, axes = new_figure(2 if several else 1, height=5.2 if several else None)
    theta = ds["chute_angle"].values
    gain = (ds["chute_flow_rate"].sel(condition="wall_law") / ds["chute_flow_rate"].sel(condition="no_slip")).values
    a = _middle(ds.sizes["chute_depth"])
    depth = float(ds["chute_depth"].values[a])
    for j, mu_w in enumerate(ds["wall_friction"].values):
        colour, marker = curve_style(j)
        axes[0].plot(theta, gain[j, a], color=colour, marker=marker, markersize=2, label=f"μ_w = {mu_w:.4g}")
    axes[0].set(xlabel="inclination θ (degrees)", ylabel="q(wall law)/q(no slip)", yscale="log")
    axes[0].set_title(f"chute, h = {depth * 1e3:g} mm; gaps: the law has no steady state", loc="right", fontsize=6)
    axes[0].legend(fontsize=6)
    if several:
        mu = ds["wall_friction"].values
        mesh = axes[1].pcolormesh(theta, mu, np.log10(gain[:, a]), shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=axes[1], label="log₁₀ q(wall law)/q(no slip)")
        axes[1].set(xlabel="inclination θ (degrees)", ylabel="wall friction μ_w")
        axes[1].set_title("blank: no steady state", loc="right", fontsize=6)
    for i, ax in enumerate(axes):
        panel_label(ax, i)
    return fig


def flow_figures(ds) -> dict:
    """Name -> function of no arguments that draws it, for :func:`stickslip.figures.style.save_figures`."""
    return {
        "flows_profiles": lambda: figure_profiles(ds),
        "flows_chute": lambda: figure_chute(ds),
        "flows_navier": lambda: figure_navier(ds),
        "flows_gain": lambda: figure_gain(ds),
    }
