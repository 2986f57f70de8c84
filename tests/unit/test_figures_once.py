"""A figure is laid out once for its two files, and the figures of a job are drawn in one process."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.layout_engine import ConstrainedLayoutEngine

from stickslip import laws, plotting


def _curve(seed):
    rng = np.random.default_rng(seed)
    T = np.linspace(0.05, 0.95, 19)
    V = laws.velocity_force_law(T, 0.28, 0.51) * (1 + 0.05 * rng.standard_normal(T.size))
    theta = laws.temperature_law(V, 1.8, 1.5) * (1 + 0.05 * rng.standard_normal(T.size))
    return {
        "label": "mueth",
        "T": T,
        "V": V,
        "V_se": 0.05 * V,
        "theta": theta,
        "theta_se": 0.08 * theta,
        "eq1": {"alpha": 0.28, "c1": 0.51},
        "eq2": {"c2": 1.8, "beta": 1.5},
    }


@pytest.fixture
def layouts(monkeypatch):
    """The figures constrained layout has laid out, one entry per layout."""
    figures = []
    execute = ConstrainedLayoutEngine.execute

    def counted(self, fig):
        figures.append(fig)
        return execute(self, fig)

    monkeypatch.setattr(ConstrainedLayoutEngine, "execute", counted)
    return figures


@pytest.mark.parametrize("make", [plotting.figure_schematic, lambda: plotting.figure_velocity_temperature([_curve(0)])])
def test_a_figure_is_laid_out_once_for_its_pdf_and_its_png(tmp_path, layouts, make):
    fig = make()
    pdf, png = plotting.save_figure(fig, tmp_path / "figure")
    assert layouts == [fig]
    assert pdf.read_bytes().startswith(b"%PDF") and png.read_bytes().startswith(b"\x89PNG")
