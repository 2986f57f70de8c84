"""A figure is laid out once for its two files, and the figures of a job are drawn in one process."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import xarray as xr
from matplotlib.layout_engine import ConstrainedLayoutEngine
from runs import REPO

from stickslip.figures import dynamics, paper, slip, style
from stickslip.model import laws
from stickslip.simulation.trajectory import trajectory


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


@pytest.mark.parametrize("make", [dynamics.figure_schematic, lambda: slip.figure_velocity_temperature([_curve(0)])])
def test_a_figure_is_laid_out_once_for_its_pdf_and_its_png(tmp_path, layouts, make):
    fig = make()
    pdf, png = style.save_figure(fig, tmp_path / "figure")
    assert layouts == [fig]
    assert pdf.read_bytes().startswith(b"%PDF") and png.read_bytes().startswith(b"\x89PNG")


# -- one job, all its figures ------------------------------------------------------


def _force_table(seed):
    rng = np.random.default_rng(seed)
    sample = rng.exponential(size=5000)
    f = np.linspace(0.0, 6.0, 200)
    histogram, edges = np.histogram(sample, bins=np.linspace(0.0, 6.0, 31), density=True)
    return xr.Dataset(
        {
            "pdf": ("f", np.exp(-f)),
            "cdf": ("f", 1 - np.exp(-f)),
            "histogram": ("bin", histogram),
            "bin_bounds": (("bin", "nv"), np.column_stack((edges[:-1], edges[1:]))),
        },
        coords={"f": f},
        attrs={
            "label": "exponential",
            "mean": 1.0,
            "variance": 1.0,
            "sample_mean": sample.mean(),
            "sample_variance": sample.var(),
        },
    )


@pytest.fixture(scope="module")
def paper_figures():
    """What the figures job of a two-curve run draws, from seeded inputs."""
    curves = []
    for index, mu in enumerate((0.5, 0.6438)):
        curve = _curve(index)
        curve["label"] = rf"$\mu = {mu}$"
        curve["parameters"] = {"mu": mu}
        curve["T_range"] = [0.05, 0.95]
        curve["navier"] = {"slip_length": 0.2, "T_yield": 0.3}
        curve["navier_fixed"] = {"slip_length": 0.25, "T_yield": 0.35}
        curves.append(curve)
    trace = trajectory(0.6, mu=0.5, intervals=20, burn_in=100, seed=1, fluctuating="P")
    return paper.paper_figures(curves, trace, [_force_table(0)], mu_s=laws.JOP_MU_S, mu_2=laws.JOP_MU_2)


def test_the_paper_figures_are_those_the_rule_declares(paper_figures):
    from stickslip.workflow.products import FIGURES

    # The rule's outputs are FIGURES' (rules/figures.smk), and so is what rule all asks for.
    assert "for name in FIGURES" in (REPO / "rules/figures.smk").read_text()
    assert list(paper_figures) == FIGURES


def test_figures_drawn_in_one_process_are_those_drawn_one_by_one(tmp_path, paper_figures):
    # No state of one figure reaches the next: the last of the sequence and
    # figure 3 (mathtext, legends, log axes), drawn alone and in the opposite
    # order, give the bytes they had in the job's sequence.
    together = style.save_figures(paper_figures, {name: tmp_path / "together" / name for name in paper_figures})
    assert [path.name for path in together] == [f"{name}.{ext}" for name in paper_figures for ext in ("pdf", "png")]
    for name in ("forces", "fig3_velocity_temperature"):
        for path in style.save_figure(paper_figures[name](), tmp_path / "alone" / name):
            assert (tmp_path / "together" / path.name).read_bytes() == path.read_bytes(), path.name


def test_figures_and_their_outputs_must_name_the_same_figures_before_any_is_drawn(tmp_path, paper_figures):
    stems = {name: tmp_path / name for name in paper_figures if name != "forces"}
    stems["fig5"] = tmp_path / "fig5"
    with pytest.raises(ValueError, match=r"\['fig5', 'forces'\]"):
        style.save_figures(paper_figures, stems)
    assert list(tmp_path.iterdir()) == []
