"""The paper's laws read at the reconciliation's best mu and moved to the run's mu, in figures 3 and 4."""

from __future__ import annotations

import numpy as np
import pytest

from stickslip.figures import slip
from stickslip.model import laws
from stickslip.model.constants import CONSTANTS, paper_at_mu

PAPER = {name: c.paper for name, c in CONSTANTS.items() if c.paper is not None}
T = np.round(np.linspace(0.1, 0.9, 9), 10)


def _curve(mu: float, label: str = "") -> dict:
    # eq. (1) with alpha = 0.3 and c1 = mu / 2, solved for V'.
    x = T ** (1 / 0.3)
    V = 0.5 * mu * x / (1 - x)
    theta = 1.7 * V**1.4
    return {
        "label": label,
        "parameters": {"mu": mu},
        "T": T,
        "V": V,
        "V_se": 0.01 * V,
        "theta": theta,
        "theta_se": 0.01 * theta,
        "eq1": {"alpha": 0.3, "c1": 0.5 * mu},
        "eq2": {"c2": 1.7, "beta": 1.4},
    }


def _moved_lines(ax):
    return [line for line in ax.get_lines() if line.get_gid() == "paper-best-mu"]


def _legend(fig):
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    return [t.get_text() for legend in legends for t in legend.get_texts()]


def test_the_papers_constants_at_its_own_mu_are_the_printed_ones():
    assert paper_at_mu(0.7, 0.7) == pytest.approx(PAPER, rel=1e-15)


def test_the_papers_constants_move_with_mu_by_their_powers():
    moved = paper_at_mu(0.5, 0.8)
    ratio = 0.5 / 0.8
    assert moved["alpha"] == PAPER["alpha"] and moved["beta"] == PAPER["beta"]
    assert moved["c1"] == pytest.approx(PAPER["c1"] * ratio, rel=1e-15)
    assert moved["slip_length"] == pytest.approx(PAPER["slip_length"] * ratio, rel=1e-15)
    # c2 goes as mu^(2 - beta), with the paper's own beta.
    assert moved["c2"] == pytest.approx(PAPER["c2"] * ratio ** (2 - PAPER["beta"]), rel=1e-15)


def test_figure_3_draws_the_papers_laws_moved_from_the_best_mu_to_each_curves_mu():
    curves = [_curve(0.4, "mu = 0.4"), _curve(0.6, "mu = 0.6")]
    fig = slip.figure_velocity_temperature(curves, paper_mu=0.5)
    top, bottom = fig.axes[:2]
    eq1, eq2 = _moved_lines(top), _moved_lines(bottom)
    assert len(eq1) == len(eq2) == 2
    for mu, v_line, theta_line in zip((0.4, 0.6), eq1, eq2):
        moved = paper_at_mu(mu, 0.5)
        np.testing.assert_allclose(
            v_line.get_ydata(), laws.velocity_force_law(v_line.get_xdata(), moved["alpha"], moved["c1"])
        )
        np.testing.assert_allclose(
            theta_line.get_ydata(), laws.temperature_law(theta_line.get_xdata(), moved["c2"], moved["beta"])
        )
        assert v_line.get_color() == theta_line.get_color() == "0.55"  # the paper's grey
    assert any("best reading" in text and "each curve" in text for text in _legend(fig))
    # Without a reconciliation's mu, only the paper's printed laws.
    assert not _moved_lines(slip.figure_velocity_temperature(curves).axes[0])


def test_figure_3_names_the_moved_constants_for_a_single_mu():
    fig = slip.figure_velocity_temperature([_curve(0.4)], paper_mu=0.5)
    moved = paper_at_mu(0.4, 0.5)
    (text,) = [t for t in _legend(fig) if "best reading" in t]
    assert "0.5" in text and "0.4" in text and f"{moved['c1']:.2g}" in text and f"{moved['c2']:.2g}" in text


def test_figure_4_draws_eq1_and_the_modified_navier_law_moved_to_the_curves_mu():
    curve = _curve(0.4) | {"navier": {"slip_length": 0.1, "T_yield": 0.5}}
    kwargs = dict(mu_s_ratio=0.9, mu_2_ratio=1.2, slip_length=0.1, T_yield=0.5)
    (ax,) = slip.figure_boundary_conditions(curve, paper_mu=0.5, **kwargs).axes
    moved = paper_at_mu(0.4, 0.5)
    eq1, navier = _moved_lines(ax)
    np.testing.assert_allclose(eq1.get_ydata(), laws.velocity_force_law(eq1.get_xdata(), moved["alpha"], moved["c1"]))
    expected = laws.velocity_navier_modified(navier.get_xdata(), moved["slip_length"], 0.9)
    np.testing.assert_allclose(navier.get_ydata(), np.where(np.isfinite(expected), expected, np.nan))
    assert not _moved_lines(slip.figure_boundary_conditions(curve, **kwargs).axes[0])
