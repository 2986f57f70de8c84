"""The figures: they build from realistic inputs, save atomically and reproducibly, and are labelled."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import xarray as xr
from saved_figures import check_figure_files
from scipy import stats

from stickslip.figures import dynamics, force_distributions, scans, slip, style
from stickslip.model import constants, laws
from stickslip.simulation.trajectory import trajectory

# -- inputs ---------------------------------------------------------------------


def _trace(fluctuating="P"):
    return trajectory(0.6, mu=0.5, intervals=20, burn_in=100, seed=1, fluctuating=fluctuating)


@pytest.fixture(scope="module")
def trace():
    return _trace("P")


@pytest.fixture(scope="module")
def trace_T():
    return _trace("T")


def _curve(label, alpha, c1, c2, beta, seed):
    rng = np.random.default_rng(seed)
    T = np.linspace(0.05, 0.95, 19)
    V = laws.velocity_force_law(T, alpha, c1) * (1 + 0.05 * rng.standard_normal(T.size))
    theta = laws.temperature_law(V, c2, beta) * (1 + 0.05 * rng.standard_normal(T.size))
    return {
        "label": label,
        "T": T,
        "V": V,
        "V_se": 0.05 * V,
        "theta": theta,
        "theta_se": 0.08 * theta,
        "eq1": {"alpha": alpha, "c1": c1},
        "eq2": {"c2": c2, "beta": beta},
    }


@pytest.fixture
def curves():
    return [
        _curve(r"$\mu = 0.5$", 0.28, 0.51, 1.8, 1.5, 0),
        _curve(r"$\mu = 1$", 0.35, 0.8, 1.2, 1.4, 1),
        _curve("exponential", 0.22, 0.3, 2.5, 1.6, 2),
    ]


def _table(label, k, seed):
    distribution = stats.gamma(k, scale=1.0 / k)  # unit mean
    sample = distribution.rvs(20_000, random_state=np.random.default_rng(seed))
    f = np.linspace(0.0, 8.0, 400)
    histogram, edges = np.histogram(sample, bins=np.linspace(0.0, 8.0, 61), density=True)
    return xr.Dataset(
        {
            "pdf": ("f", distribution.pdf(f)),
            "cdf": ("f", distribution.cdf(f)),
            "histogram": ("bin", histogram),
            "bin_bounds": (("bin", "nv"), np.column_stack((edges[:-1], edges[1:]))),
        },
        coords={"f": f},
        attrs={
            "label": label,
            "mean": 1.0,
            "variance": 1.0 / k,
            "sample_mean": sample.mean(),
            "sample_variance": sample.var(),
        },
    )


@pytest.fixture(scope="module")
def tables():
    return [_table("exponential", 1.0, 0), _table("gamma, k = 3", 3.0, 1)]


CONSTANTS = ["alpha", "beta", "c1", "c2", "slip_length"]


def _summary(axis, values, seed=0):
    rng = np.random.default_rng(seed)
    published = np.array([laws.PAPER_CONSTANTS[c] for c in CONSTANTS])
    estimate = published * (1 + 0.1 * rng.standard_normal((len(values), len(CONSTANTS))))
    dims = (axis, "constant")
    return xr.Dataset(
        {"estimate": (dims, estimate), "ci_low": (dims, 0.9 * estimate), "ci_high": (dims, 1.12 * estimate)},
        coords={axis: values, "constant": CONSTANTS},
    )


def _coulomb_curves():
    curves = []
    for mu, variance in ((0.5, 0.6), (1.0, 0.6)):
        limit = laws.coulomb_limit(mu, variance)
        gap = np.geomspace(1e-3, 0.5, 12)
        V = limit / gap * (1 - 0.5 * gap)
        curves.append({"label": rf"$\mu = {mu}$", "T": 1 - gap, "V": V, "V_se": 0.01 * V, "limit": limit})
    return curves


# -- checks ----------------------------------------------------------------------


def check_saved(fig, stem):
    """Save ``fig`` and check both files (:func:`saved_figures.check_figure_files`); returns the paths.

    The paper's figures of a run are saved and checked so in test_figures_once,
    all together as the figures job saves them: a figure of that set drawn the
    same way here (same function, same options) is not saved again.
    """
    size = fig.get_size_inches()
    paths = style.save_figure(fig, stem)
    check_figure_files(paths, stem, size)
    return paths


def check_deterministic(make, tmp_path, first=None):
    """Two figures made by ``make`` save to the same bytes; ``first``: the files of one already saved."""
    first = first or style.save_figure(make(), tmp_path / "first")
    second = style.save_figure(make(), tmp_path / "second")
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes(), a.suffix


def check_labels(fig, axes=None):
    for ax in fig.axes if axes is None else axes:
        assert ax.get_xlabel(), ax
        assert ax.get_ylabel(), ax


def legend_texts(fig):
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    return [t.get_text() for legend in legends for t in legend.get_texts()]


# -- save_figure -------------------------------------------------------------------


def test_save_figure_writes_both_formats_atomically(tmp_path):
    stem = tmp_path / "sub" / "fig1_mu0.5"  # missing folder, dot in the name
    paths = check_saved(dynamics.figure_schematic(), stem)
    assert paths[0].parent == tmp_path / "sub"
    first = [path.read_bytes() for path in paths]
    # Overwriting an existing figure goes through the same path, and the same figure gives the same bytes.
    check_saved(dynamics.figure_schematic(), str(stem))
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == ["fig1_mu0.5.pdf", "fig1_mu0.5.png"]
    assert [path.read_bytes() for path in paths] == first


def test_save_figure_failure_leaves_no_temporary_file(tmp_path, monkeypatch):
    fig = dynamics.figure_schematic()

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(fig, "savefig", broken)
    with pytest.raises(RuntimeError, match="disk full"):
        style.save_figure(fig, tmp_path / "broken")
    assert list(tmp_path.iterdir()) == []


# -- the figures ---------------------------------------------------------------------


def test_schematic():
    # Saved, twice to the same bytes: test_save_figure_writes_both_formats_atomically.
    fig = dynamics.figure_schematic()
    texts = {t.get_text() for t in fig.axes[0].texts}
    assert {"$P$", "$T$", "$V$", "$F$", "$d$"} <= texts


@pytest.mark.parametrize("which", ["P", "T"])
def test_dynamics(tmp_path, trace, trace_T, which):
    data = trace if which == "P" else trace_T
    fig = dynamics.figure_dynamics(data)
    top, bottom = fig.axes
    assert bottom.get_xlabel() == "$t'$"
    assert top.get_ylabel() and bottom.get_ylabel()
    texts = legend_texts(fig)
    for expected in ("opposes motion", "promotes motion", "stuck", "stick", "restart"):
        assert expected in texts
    threshold = data.attrs["T"] if which == "P" else 1.0
    assert any(np.allclose(line.get_ydata(), threshold) for line in top.get_lines())
    if which == "P":
        # The paper run's figure 2, of this very trace: test_figures_once saves it
        # with the job's figures, and again alone, to the same bytes.
        return
    saved = check_saved(fig, tmp_path / f"dynamics_{which}")
    check_deterministic(lambda: dynamics.figure_dynamics(data), tmp_path, saved)


@pytest.mark.parametrize("log_velocity", [True, False])
def test_velocity_temperature(tmp_path, curves, log_velocity):
    fig = slip.figure_velocity_temperature(curves, log_velocity=log_velocity)
    top, bottom = fig.axes
    check_labels(fig)
    assert top.get_yscale() == ("log" if log_velocity else "linear")
    assert bottom.get_xscale() == bottom.get_yscale() == "log"
    texts = legend_texts(fig)
    assert all(c["label"] in texts for c in curves)
    # The fitted lines are the laws of stickslip.model.laws, not a copy.
    eq1 = curves[0]["eq1"]
    fit = next(line for line in top.get_lines() if len(line.get_xdata()) > 100)
    np.testing.assert_allclose(fit.get_ydata(), laws.velocity_force_law(fit.get_xdata(), eq1["alpha"], eq1["c1"]))
    eq2 = curves[0]["eq2"]
    fit = next(line for line in bottom.get_lines() if len(line.get_xdata()) > 100)
    np.testing.assert_allclose(fit.get_ydata(), laws.temperature_law(fit.get_xdata(), eq2["c2"], eq2["beta"]))
    # That the busiest figure (log axes, mathtext, legends) saves to the same bytes twice is
    # test_figures_once's: drawn alone, it gives the bytes it had after every other figure.
    # Saved with a log velocity axis there (the paper run's figure 3); the linear one here.
    if not log_velocity:
        check_saved(fig, tmp_path / "velocity_temperature")


def test_velocity_temperature_skips_bad_points_and_missing_fits(tmp_path, curves):
    curve = dict(curves[0], eq1=None, eq2=None)
    curve["V"] = curve["V"].copy()
    curve["V"][:3] = [0.0, -1e-6, np.nan]
    curve["theta_se"] = None
    fig = slip.figure_velocity_temperature([curve])
    top, _ = fig.axes
    assert all(len(line.get_xdata()) < 100 for line in top.get_lines() if line.get_gid() != "paper")
    points = top.get_lines()[0]
    assert np.all(np.asarray(points.get_ydata()) > 0)
    check_saved(fig, tmp_path / "velocity_temperature_bad")


@pytest.mark.parametrize("mu_2_ratio", [1.0, 0.9])
def test_boundary_conditions(tmp_path, curves, mu_2_ratio):
    kwargs = dict(mu_s_ratio=0.4, mu_2_ratio=mu_2_ratio, slip_length=0.2, T_yield=0.4, navier_slope=1.5)
    fig = slip.figure_boundary_conditions(curves[0], **kwargs)
    (ax,) = fig.axes
    check_labels(fig)
    assert ax.get_xlim() == pytest.approx((0.0, 1.05))
    texts = legend_texts(fig)
    assert len(texts) == 10  # 8 of ours, 2 of the paper's laws
    assert "no slip" in texts and "Coulomb" in texts
    # The constants' symbols as stickslip.model.constants writes them, with the values drawn
    symbols = {name: constants.CONSTANTS[name].latex.removesuffix("$") for name in ("T_yield", "slip_length")}
    assert f"Navier, Bingham ({symbols['T_yield']} = 0.4$)" in texts
    assert any(t.startswith(r"Navier, $\mu(I)$") and f"({symbols['slip_length']} = 0.2$, " in t for t in texts)
    lines = {line.get_label(): line for line in ax.get_lines()}
    newton = lines["Navier, Newtonian"]
    np.testing.assert_allclose(newton.get_ydata(), laws.velocity_navier_newtonian(newton.get_xdata(), 1.5))
    modified = next(line for label, line in lines.items() if label.startswith("modified Navier"))
    expected = laws.velocity_navier_modified(modified.get_xdata(), 0.2, 0.4)
    np.testing.assert_allclose(modified.get_ydata(), np.where(np.isfinite(expected), expected, np.nan))
    check_saved(fig, tmp_path / f"boundary_conditions_{mu_2_ratio}")


def test_forces(tables):
    fig = force_distributions.figure_forces(tables)
    check_labels(fig)
    assert fig.axes[1].get_yscale() == "log"
    texts = legend_texts(fig)
    assert all(t.attrs["label"] in texts for t in tables)
    # Saved, and its bytes the same drawn twice: test_figures_once (the paper run's
    # force distributions, drawn alone and after the other figures).


def test_forces_single_table_with_empty_bins(tmp_path):
    table = _table("coarse", 2.0, 5).isel(bin=slice(0, 40))
    fig = force_distributions.figure_forces([table])
    check_saved(fig, tmp_path / "forces_single")


@pytest.mark.parametrize(
    "axis, values",
    [("mu", [0.2, 0.5, 1.0, 2.0]), ("distribution", ["mueth(a=3, b=0.75, beta=1.5)", "exponential", "gamma(k=3)"])],
)
def test_constants(tmp_path, axis, values):
    summary = _summary(axis, values)
    fig = scans.figure_constants(summary, axis)
    assert len(fig.axes) == len(CONSTANTS)
    assert all(ax.get_ylabel() for ax in fig.axes)
    assert fig.axes[-1].get_xlabel()
    assert "paper" in legend_texts(fig)
    for ax, name in zip(fig.axes, CONSTANTS):
        assert any(np.allclose(line.get_ydata(), laws.PAPER_CONSTANTS[name]) for line in ax.get_lines())
    check_saved(fig, tmp_path / f"constants_{axis}")


def test_constants_without_paper_values(tmp_path):
    fig = scans.figure_constants(_summary("mu", [0.5, 1.0]), "mu", paper_values=False)
    assert "paper" not in legend_texts(fig)
    check_saved(fig, tmp_path / "constants_plain")


def test_coulomb_limit(tmp_path):
    curves = _coulomb_curves()
    fig = scans.figure_coulomb_limit(curves)
    (ax,) = fig.axes
    check_labels(fig)
    assert ax.get_xscale() == "log"
    texts = legend_texts(fig)
    assert all(c["label"] in texts for c in curves)
    for c in curves:
        assert any(np.allclose(line.get_ydata(), c["limit"]) for line in ax.get_lines())
    check_saved(fig, tmp_path / "coulomb_limit")
