"""A figure is laid out once for its two files, and the figures of a job are drawn in one process."""

import re

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.lines import Line2D
from runs import REPO
from saved_figures import check_figure_files

from stickslip.figures import force_distributions, paper, residuals, scans, slip, stick_slip, style
from stickslip.model import constants, laws
from stickslip.model.constants import COMPARED
from stickslip.simulation.phases import phase_statistics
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
        # As large as the paper run's: the legends must hold them.
        curve["goodness"] = {
            convention: {"chi2_dof": 3.04e5, "max_relative_deviation": 0.915}
            for convention in ("velocity-weighted", "temperature-weighted", "navier-free-yield", "navier-fixed-yield")
        }
        curves.append(curve)
    trace = trajectory(0.6, mu=0.5, intervals=20, burn_in=100, seed=1, fluctuating="P")
    phases = phase_statistics([0.3, 0.7], mu=0.5, intervals=500, burn_in=100, seed=1, samples_per_interval=5)
    return paper.paper_figures(curves, trace, [_force_table(0)], mu_s=laws.JOP_MU_S, mu_2=laws.JOP_MU_2, phases=phases)


def test_the_paper_figures_are_those_the_rule_declares(paper_figures):
    from stickslip.workflow.products import FIGURES

    # The rule's outputs are FIGURES' (rules/figures.smk), and so is what rule all asks for.
    assert "for name in FIGURES" in (REPO / "rules/figures.smk").read_text()
    assert list(paper_figures) == FIGURES


#: The paper figures with a legend, which must hide none of their data.
WITH_LEGENDS = ["fig2_dynamics", "fig3_velocity_temperature", "fig3_residuals", "fig4_boundary_conditions",
                "fig4_residuals", "forces", "wall_friction_mu_of_I", "phase_durations", "sliding_velocity"]  # fmt: skip


def test_the_figures_of_a_job_saved_in_one_process(tmp_path, layouts, paper_figures):
    # One test, not one a property: every check reads the one save of the job's
    # figures (the costly part), which a test apiece would repeat.
    drawn = {}

    def kept(name):
        def build():
            drawn[name] = paper_figures[name]()
            return drawn[name]

        return build

    stems = {name: tmp_path / "together" / name for name in paper_figures}
    together = style.save_figures({name: kept(name) for name in paper_figures}, stems)
    assert [path.name for path in together] == [f"{name}.{ext}" for name in paper_figures for ext in ("pdf", "png")]
    # Each is laid out once, for its PNG, and its PDF drawn with the same positions.
    assert layouts == list(drawn.values())
    for index, name in enumerate(paper_figures):
        check_figure_files(together[2 * index : 2 * index + 2], stems[name], drawn[name].get_size_inches())

    # No legend hides data, where the save laid the figure out, measured as its PNG is drawn.
    for name in WITH_LEGENDS:
        fig = drawn[name]
        assert fig.legends or any(ax.get_legend() for ax in fig.axes), name
        fig.dpi = style.PNG_DPI
        assert hidden_data(fig) == 0, name

    # No state of one figure reaches the next: the force distributions, figure 2
    # (test_plotting's trace) and figure 3 (mathtext, legends, log axes), drawn
    # alone and in another order, give the bytes they had in the job's sequence.
    for name in ("forces", "fig2_dynamics", "fig3_velocity_temperature"):
        for path in style.save_figure(paper_figures[name](), tmp_path / "alone" / name):
            assert (tmp_path / "together" / path.name).read_bytes() == path.read_bytes(), path.name


def test_figures_and_their_outputs_must_name_the_same_figures_before_any_is_drawn(tmp_path, paper_figures):
    stems = {name: tmp_path / name for name in paper_figures if name != "forces"}
    stems["fig5"] = tmp_path / "fig5"
    with pytest.raises(ValueError, match=r"\['fig5', 'forces'\]"):
        style.save_figures(paper_figures, stems)
    assert list(tmp_path.iterdir()) == []


# -- legends where they hide no data ------------------------------------------------


def _densified(points, steps=24):
    """Points along a polyline (display coordinates), ``steps`` a segment, its breaks (NaN) kept as breaks."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    finite = np.isfinite(points).all(axis=1)
    joined = finite[:-1] & finite[1:]  # a segment whose two ends are drawn
    a, b = points[:-1][joined, None, :], points[1:][joined, None, :]
    along = a + np.linspace(0.0, 1.0, steps)[None, :, None] * (b - a)
    return np.concatenate([points[finite], along.reshape(-1, 2)])


def _data_points(ax):
    """Every drawn line's points (densified) and every collection's segments, in display coordinates, inside the panel."""
    points = []
    for line in ax.get_lines():
        if line.get_visible():
            points.append(_densified(line.get_transform().transform(line.get_xydata())))
    for collection in ax.collections:
        if isinstance(collection, LineCollection) and collection.get_visible():
            transform = collection.get_transform()
            points += [_densified(transform.transform(path.vertices)) for path in collection.get_paths()]
    points = np.concatenate(points) if points else np.empty((0, 2))
    box = ax.bbox
    inside = (points[:, 0] > box.x0) & (points[:, 0] < box.x1) & (points[:, 1] > box.y0) & (points[:, 1] < box.y1)
    return points[inside]


def hidden_data(fig) -> int:
    """How many data points of ``fig`` lie under one of its legends (axes' or figure's), once laid out.

    A figure not laid out yet is drawn first; a saved one (its layout done
    and fixed, :func:`stickslip.figures.style.save_figure`) is measured as it
    is, at its ``dpi``. A legend that reaches past the figure's edge counts one more.
    """
    canvas = FigureCanvasAgg(fig)
    if fig.get_layout_engine() is not None:
        canvas.draw()
    renderer = canvas.get_renderer()
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    points = np.concatenate([_data_points(ax) for ax in fig.axes]) if fig.axes else np.empty((0, 2))
    hidden = 0
    for legend in legends:
        box = legend.get_window_extent(renderer)
        # A legend cut by the figure's edge hides its own words: count it as hiding.
        hidden += int(box.x0 < 0 or box.y0 < 0 or box.x1 > fig.bbox.x1 + 0.5 or box.y1 > fig.bbox.y1 + 0.5)
        hidden += int(
            np.count_nonzero(
                (points[:, 0] > box.x0) & (points[:, 0] < box.x1) & (points[:, 1] > box.y0) & (points[:, 1] < box.y1)
            )
        )
    return hidden


def test_the_legend_check_sees_a_legend_on_the_data():
    # Figure 3's legend where it was, in the lower right of the top panel, sits on the curve.
    fig = slip.figure_velocity_temperature([_curve(0)])
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    fig.legends[0].remove()
    fig.axes[0].legend(
        [Line2D([], [], color="black") for _ in labels], labels, loc="lower right", fontsize=style.SMALL_FONT_SIZE
    )
    assert hidden_data(fig) > 0
    # And measured without a new draw, as a saved figure is: its layout fixed, at the PNG's resolution.
    fig.set_layout_engine(None)
    fig.dpi = style.PNG_DPI
    assert hidden_data(fig) > 0


def test_the_reconciliation_figure_names_its_marks_and_hides_no_data():
    rng = np.random.default_rng(0)
    n = 40
    values = {}
    for name in COMPARED:
        estimate = constants.CONSTANTS[name].paper * (1 + 0.3 * rng.standard_normal(n))
        values |= {
            f"{name}_estimate_best_mu": ("reading", estimate),
            f"{name}_ci_low_best_mu": ("reading", estimate * 0.9),
            f"{name}_ci_high_best_mu": ("reading", estimate * 1.1),
            f"{name}_rounds_to_paper": ("reading", rng.random(n) < 0.3),
        }
    best = np.exp(rng.normal(0.0, 0.3, n))
    values |= {
        "best_mu": ("reading", best),
        "mu_range_low": ("reading", best / 2),
        "mu_range_high": ("reading", best * 2),
    }
    fig = scans.figure_reconcile(xr.Dataset(values, coords={"reading": np.arange(n)}))
    (legend,) = fig.legends
    texts = " | ".join(text.get_text() for text in legend.get_texts())
    for mark in ("rounds to the paper's value", "does not round", "95 % bootstrap interval", "printed value",
                 "half its last printed digit", "best μ", "μ range"):  # fmt: skip
        assert mark in texts
    assert hidden_data(fig) == 0


def test_every_paper_figure_has_its_caption_and_says_what_paper_means():
    figures_rules = (REPO / "rules/figures.smk").read_text()
    (block,) = re.findall(r"^FIGURE_CAPTIONS = \{(.*?)\}", figures_rules, flags=re.MULTILINE | re.DOTALL)
    captions = dict(re.findall(r'"([^"]+)": "([^"]+)"', block))
    from stickslip.workflow.products import FIGURES

    assert sorted(captions) == sorted(FIGURES)
    for caption in captions.values():
        assert len((REPO / "report" / caption).read_text().split()) > 20, caption
    # A reader without the guide learns that "paper" is its laws at its printed constants, and what the best reading's mu is.
    for caption in ("fig3.rst", "fig4.rst"):
        text = (REPO / "report" / caption).read_text()
        assert "fitted laws drawn with the constants it prints" in text and "best reading's μ" in text
    legend = [t.get_text() for t in slip.figure_velocity_temperature([_curve(0)]).legends[0].get_texts()]
    assert any(slip.PAPER_LAWS_LABEL in text for text in legend)


def test_an_empirical_density_is_drawn_with_its_data_as_a_histogram(tmp_path):
    from stickslip.forces.distributions import example_samples, make_distribution
    from stickslip.products.datasets import data_histogram, tabulate_distribution

    path = tmp_path / "forces.txt"
    path.write_text("".join(f"{float(value)!r}\n" for value in example_samples(4000, seed=3)))
    distribution = make_distribution({"family": "empirical", "file": str(path)})
    table = tabulate_distribution(distribution, label="data", sample_size=20_000, bins=40, f_max=5.0, seed=0)
    fig = force_distributions.figure_forces([table])
    _, density = data_histogram(distribution)
    # The bold outline is the data's histogram: its steps are the bars' densities.
    bold = [line for line in fig.axes[0].get_lines() if line.get_linewidth() == 1.4]
    assert bold and np.array_equal(np.unique(bold[0].get_ydata()[np.isfinite(bold[0].get_ydata())]), np.unique(density))
    texts = [text.get_text() for text in fig.axes[0].get_legend().get_texts()]
    assert f"its data, {density.size} bins of equal probability" in texts
    assert hidden_data(fig) == 0


def test_mu_of_I_beside_the_wall_law():
    # Jop et al.'s glass beads: mu_s at I = 0, halfway to mu_2 at I = I0, mu_2 as I grows.
    assert laws.mu_of_I(0.0) == pytest.approx(laws.JOP_MU_S)
    assert laws.mu_of_I(laws.JOP_I0) == pytest.approx(0.5 * (laws.JOP_MU_S + laws.JOP_MU_2))
    assert laws.mu_of_I(1e12) == pytest.approx(laws.JOP_MU_2)
    curve = _curve(0) | {"parameters": {"mu": 0.6438}}
    fig = stick_slip.figure_mu_of_I([curve], mu_s=laws.JOP_MU_S, mu_2=laws.JOP_MU_2)
    top, shape = fig.axes
    (bulk,) = [line for line in top.get_lines() if line.get_label().startswith(r"$\mu(I)/\mu$")]
    np.testing.assert_allclose(bulk.get_ydata(), laws.mu_of_I(bulk.get_xdata()) / 0.6438)
    scaled = shape.get_lines()[-1]
    np.testing.assert_allclose(scaled.get_ydata(), scaled.get_xdata() / (scaled.get_xdata() + laws.JOP_I0))
    assert top.get_xscale() == "log" and shape.get_xscale() == "log"


# -- a scan of many curves ------------------------------------------------------------


def test_a_figure_of_many_curves_draws_an_even_selection_and_says_so():
    few = [_curve(seed) | {"label": f"seed={seed}"} for seed in range(style.CURVES_DRAWN)]
    assert style.drawn_curves(few) == (few, None)
    many = [_curve(seed) | {"label": f"seed={seed}", "parameters": {"mu": 0.6438}} for seed in range(1, 32)]
    drawn, note = style.drawn_curves(many)
    seeds = [int(curve["label"].removeprefix("seed=")) for curve in drawn]
    assert len(drawn) == style.CURVES_DRAWN and seeds[0] == 1 and seeds[-1] == 31
    assert max(np.diff(seeds)) - min(np.diff(seeds)) <= 1  # evenly spread, to rounding
    assert note == f"{style.CURVES_DRAWN} of the 31 curves, evenly spread"
    figures = [
        slip.figure_velocity_temperature(many),
        stick_slip.figure_mu_of_I(many, mu_s=laws.JOP_MU_S, mu_2=laws.JOP_MU_2),
        residuals.figure_residuals_velocity_temperature(many),
    ]
    for fig in figures:
        legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        texts = [text.get_text() for legend in legends for text in legend.get_texts()]
        assert note in texts
        assert sorted({int(m) for t in texts for m in re.findall(r"seed=(\d+)", t)}) == seeds
    # Figure 3's legend, above the panels, grows with its entries: with the note it still hides nothing.
    assert hidden_data(figures[0]) == 0
