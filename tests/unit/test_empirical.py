"""The empirical force family: densities built from data files, sampled exactly, named by content.

The data are drawn in each test from the Mueth density (stickslip.forces.distributions.example_samples,
a fixed seed), so every check is deterministic; tolerances come from the sampling
distribution of the statistic (standard errors from the law's own moments).
"""

from __future__ import annotations

import copy
import itertools
import math
import re
import shutil

import numpy as np
import pytest
import xarray as xr
import yaml
from quadrature import piecewise_integrals
from runs import REPO
from scipy import stats

from stickslip.forces.data_files import MIN_SAMPLES
from stickslip.forces.distributions import example_samples, make_distribution
from stickslip.simulation.grid import distribution_id
from stickslip.simulation.replicas import replica_generator
from stickslip.workflow.configuration import ConfigError, check_run

Z_BAND = 4.0  # two-sided: a correct sampler fails with probability 6e-5
N_DATA = 5000
N_DRAWS = 400_000


@pytest.fixture(scope="module")
def data():
    return example_samples(N_DATA, seed=11)


@pytest.fixture
def samples_file(tmp_path, data):
    path = tmp_path / "forces.txt"
    path.write_text("# contact forces, N\n" + "".join(f"{float(v)!r}\n" for v in data))
    return path


def _spec(path, **extra):
    return {"family": "empirical", "file": str(path), **extra}


def _integral(d, f, upto=math.inf):
    """Integral of f over the support up to ``upto``, bin by bin (quadrature.py)."""
    edges = np.asarray(d.spec["edges"]) / d.scale
    lo, hi = np.array([(a, min(b, upto)) for a, b in itertools.pairwise(edges) if a < upto]).T
    return float(piecewise_integrals(f, lo, hi).sum())


def test_the_density_is_a_law_and_its_sampler_exact(samples_file):
    d = make_distribution(_spec(samples_file))
    assert d.spec["bins"] == N_DATA // 10
    assert _integral(d, d.pdf) == pytest.approx(1.0, abs=1e-10)
    assert _integral(d, lambda x: x * d.pdf(x)) == pytest.approx(d.mean, abs=1e-10)
    assert d.mean == pytest.approx(1.0, abs=1e-12)
    assert _integral(d, lambda x: (x - 1.0) ** 2 * d.pdf(x)) == pytest.approx(d.variance, rel=1e-9)
    lo, hi = d.support
    xs = np.linspace(lo, hi, 301)
    for x in xs[1::50]:
        assert d.cdf(x) == pytest.approx(_integral(d, d.pdf, upto=x), abs=1e-12)
    np.testing.assert_allclose(d.sf(xs), 1.0 - d.cdf(xs), atol=1e-14)
    assert np.all(np.diff(d.cdf(xs)) >= 0) and d.cdf(lo) == 0.0 and d.cdf(hi) == 1.0 and d.pdf(hi + 1e-3) == 0.0

    x = d.sample(np.random.default_rng(2), N_DRAWS)
    assert x.min() >= lo and x.max() <= hi
    # The sampler inverts the cdf: the probability transform of the draws is uniform.
    assert stats.kstest(d.cdf(x), "uniform").pvalue > 1e-3
    m4 = _integral(d, lambda v: (v - 1.0) ** 4 * d.pdf(v))
    assert abs(x.mean() - 1.0) < Z_BAND * math.sqrt(d.variance / N_DRAWS)
    assert abs(x.var() - d.variance) < Z_BAND * math.sqrt((m4 - d.variance**2) / N_DRAWS)


def test_the_density_keeps_the_data_statistics(samples_file, data):
    # The tilt of each quantile bin keeps the bin's sample mean, so the law's mean is the
    # data's up to the clipped tilts; its variance adds the within-bin spread. Both far
    # inside the data's own sampling error, which is what any density from the data carries.
    written = make_distribution(_spec(samples_file, normalisation="as-written"))
    se_mean = data.std() / math.sqrt(N_DATA)
    assert abs(written.mean - data.mean()) < 0.05 * se_mean
    relative = data.var() / data.mean() ** 2
    unit = make_distribution(_spec(samples_file))
    m4 = np.mean((data / data.mean() - 1.0) ** 4)
    se_var = math.sqrt((m4 - relative**2) / N_DATA)
    assert abs(unit.variance - relative) < 0.25 * se_var
    # ... and both agree with the density the data were drawn from, within the data's errors.
    mueth = make_distribution(None)
    assert abs(unit.variance - mueth.variance) < Z_BAND * se_var
    assert written.support == (data.min(), data.max())


def test_every_file_format_gives_the_same_law(tmp_path, samples_file, data):
    reference = make_distribution(_spec(samples_file))
    np.save(tmp_path / "forces.npy", data)
    (tmp_path / "forces.csv").write_text("id,force\n" + "".join(f"{i},{float(v)!r}\n" for i, v in enumerate(data)))
    (tmp_path / "single.csv").write_text("".join(f"{float(v)!r}\n" for v in data))
    xr.Dataset({"force": ("contact", data), "other": ("contact", data * 2)}).to_netcdf(tmp_path / "forces.nc")
    for spec in (
        _spec(tmp_path / "forces.npy"),
        _spec(tmp_path / "forces.csv", column="force"),
        _spec(tmp_path / "forces.csv", column=1),
        _spec(tmp_path / "single.csv"),
        _spec(tmp_path / "forces.nc", variable="force"),
    ):
        d = make_distribution(spec)
        assert d.spec["edges"] == reference.spec["edges"] and d.spec["masses"] == reference.spec["masses"], spec
        assert d.spec["slopes"] == reference.spec["slopes"] and d.variance == reference.variance


def test_a_histogram_gives_its_piecewise_constant_density(tmp_path):
    edges = np.array([0.0, 0.5, 1.0, 2.0, 4.0, 5.0])
    counts = np.array([0, 30, 50, 15, 5])
    rows = "".join(f"{lo},{hi},{c}\n" for lo, hi, c in zip(edges[:-1], edges[1:], counts))
    (tmp_path / "hist.csv").write_text("low,high,count\n" + rows)
    xr.Dataset({"edges": ("edge", edges), "counts": ("bin", counts)}).to_netcdf(tmp_path / "hist.nc")
    for name in ("hist.csv", "hist.nc"):
        d = make_distribution(_spec(tmp_path / name, kind="histogram", normalisation="as-written"))
        # The empty first bin is dropped: the support starts at 0.5.
        assert d.support == (0.5, 5.0)
        middles = 0.5 * (edges[1:-1] + edges[2:])
        np.testing.assert_allclose(d.pdf(middles), counts[1:] / counts.sum() / np.diff(edges[1:]), rtol=1e-14)
        mean = np.sum(counts * 0.5 * (edges[:-1] + edges[1:])) / counts.sum()
        assert d.mean == pytest.approx(mean, rel=1e-14)
        x = d.sample(np.random.default_rng(4), 100_000)
        assert stats.kstest(x, d.cdf).pvalue > 1e-3


def test_truncation_and_normalisation_apply_as_to_any_family(samples_file):
    cut = make_distribution(_spec(samples_file, truncate=[0.3, 3.0]))
    lo, hi = cut.support
    assert cut.mean == pytest.approx(1.0, abs=1e-12)
    assert lo == pytest.approx(0.3 * cut.raw_mean / cut.scale, rel=1e-14)
    assert hi == pytest.approx(3.0 * cut.raw_mean / cut.scale, rel=1e-14)
    x = cut.sample(np.random.default_rng(8), 100_000)
    assert x.min() >= lo and x.max() <= hi and stats.kstest(x, cut.cdf).pvalue > 1e-3
    full = make_distribution(_spec(samples_file))
    assert cut.mass == pytest.approx(full.cdf(3.0) - full.cdf(0.3), rel=1e-12)
    written = make_distribution(_spec(samples_file, normalisation="as-written"))
    # Both readings draw the same raw variates: they differ by the scale factor only.
    a = full.sample(replica_generator(1, full, 0), 1000)
    b = written.sample(replica_generator(1, written, 0), 1000)
    np.testing.assert_allclose(a * full.scale, b, rtol=1e-15)


def test_a_point_is_named_by_the_content_not_the_file(tmp_path, samples_file):
    d = make_distribution(_spec(samples_file))
    assert str(samples_file) not in d.spec_json and d.spec["sha256"] in d.spec_json
    assert make_distribution(d.spec) == d  # products rebuild the law without the file
    moved = tmp_path / "elsewhere.txt"
    shutil.copy(samples_file, moved)
    same = make_distribution(_spec(moved))
    assert same == d and distribution_id(same) == distribution_id(d)
    np.testing.assert_array_equal(
        same.sample(replica_generator(3, same, 1), 100), d.sample(replica_generator(3, d, 1), 100)
    )
    assert distribution_id(d) == f"empirical_bins={N_DATA // 10}_kind=samples_sha256={d.spec['sha256'][:16]}"
    lines = samples_file.read_text().splitlines()
    lines[5] = "0.5"
    samples_file.write_text("\n".join(lines) + "\n")
    edited = make_distribution(_spec(samples_file))
    assert edited != d and distribution_id(edited) != distribution_id(d)
    # A pinned hash refuses a file whose content changed.
    with pytest.raises(
        ValueError, match=re.escape(f"its content has sha256 {edited.spec['sha256']}, not the {d.spec['sha256']}")
    ):
        make_distribution(_spec(samples_file, sha256=d.spec["sha256"]))
    assert make_distribution(_spec(samples_file, sha256=edited.spec["sha256"])) == edited


def _bad_file(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


BAD_DATA = [
    ("missing.txt", None, {}, "no such file"),
    (
        "few.txt",
        "".join(f"{i + 1}\n" for i in range(MIN_SAMPLES - 1)),
        {},
        f"holds {MIN_SAMPLES - 1} samples; at least {MIN_SAMPLES}",
    ),
    ("negative.txt", "-0.5\n" + "1.0\n2.0\n" * 100, {}, "holds 1 negative forces (the first is value 1, -0.5)"),
    ("nan.txt", "1.0\nnan\n" + "2.0\n" * 200, {}, "holds 1 NaN or inf forces (the first is value 2, nan)"),
    ("inf.txt", "1.0\n" * 150 + "inf\n", {}, "holds 1 NaN or inf forces (the first is value 151, inf)"),
    ("equal.txt", "0.7\n" * 300, {}, "all 300 samples equal 0.7: there is no distribution to build"),
    ("word.txt", "1.0\n2.0\nlots\n", {}, "line 3: 'lots' is not a number"),
    ("columns.csv", "a,b\n1,2\n", {}, "has 2 columns ['a', 'b']: name one with 'column'"),
    ("columns2.csv", "a,b\n1,2\n", {"column": "c"}, "column = 'c': no such column (header: ['a', 'b'])"),
    (
        "edges.csv",
        "low,high,count\n0,1,5\n1,1,3\n1,2,4\n",
        {"kind": "histogram"},
        "bin edges are not increasing: edge 3 (1) <= edge 2 (1)",
    ),
    (
        "gap.csv",
        "low,high,count\n0,1,5\n1.5,2,4\n",
        {"kind": "histogram"},
        "bins are not contiguous: row 3 starts at low = 1.5",
    ),
    ("counts.csv", "low,high,count\n0,1,5\n1,2,-3\n", {"kind": "histogram"}, "holds negative counts (bin 2: -3)"),
    ("empty.csv", "low,high,count\n0,1,0\n1,2,0\n", {"kind": "histogram"}, "all counts are 0"),
    (
        "nohead.csv",
        "0,1,5\n",
        {"kind": "histogram"},
        "a histogram .csv needs a header with the columns low, high, count",
    ),
    ("binary.txt", None, {}, "cannot be read"),
]


@pytest.mark.parametrize("name, text, extra, problem", BAD_DATA, ids=[b[0] for b in BAD_DATA])
def test_bad_data_is_refused_naming_the_file_and_the_problem(tmp_path, name, text, extra, problem):
    path = tmp_path / name
    if name == "binary.txt":
        path.write_bytes(b"\xff\xfe\x00\x81" * 50)
    elif text is not None:
        path.write_text(text)
    with pytest.raises(ValueError) as error:
        make_distribution(_spec(path, **extra), key="grid.distribution.data")
    assert str(error.value).startswith(f"grid.distribution.data.file = {str(path)!r}: "), str(error.value)
    assert problem in str(error.value)


def test_bad_settings_are_refused_by_key(samples_file):
    cases = [
        (_spec(samples_file, bins=N_DATA), f"distribution.bins = {N_DATA}: must be an integer in [1, {N_DATA // 10}]"),
        (_spec(samples_file, kind="table"), "distribution.kind = 'table': choose one of samples, histogram"),
        (
            _spec(samples_file, kind="histogram", bins=3),
            "distribution: column, variable and bins apply to kind: samples only",
        ),
        (_spec(samples_file, colour=1), "distribution.colour = 1: unknown parameter for family 'empirical'"),
        ({"family": "empirical"}, "distribution: family 'empirical' needs a data file (distribution.file)"),
        ({"family": "empirical", "edges": [0, 1], "masses": [1.0], "file": "x"}, "give either a data file or a table"),
        ({"family": "empirical", "edges": [1, 0], "masses": [1.0]}, "edges must be >= 0 and strictly increasing"),
        ({"family": "empirical", "edges": [0, 1], "masses": [1.0], "slopes": [2.0]}, "slopes must be in [-1, 1]"),
    ]
    for spec, message in cases:
        with pytest.raises(ValueError, match=re.escape(message)):
            make_distribution(spec)


def test_the_config_pins_the_data_to_its_content(tmp_path, samples_file):
    config = yaml.safe_load((REPO / "config/test.yaml").read_text())
    config["grid"]["distribution"]["data"] = {"family": "empirical", "file": str(samples_file)}
    checked = copy.deepcopy(config)
    grid = check_run(checked, REPO / "config/schema.yaml", "run.yaml")
    spec = checked["grid"]["distribution"]["data"]
    assert "file" not in spec and spec == make_distribution(_spec(samples_file)).compact_spec
    assert grid.distributions["data"] == make_distribution(_spec(samples_file))
    samples_file.write_text("1.0\n" * 200)
    with pytest.raises(
        ConfigError,
        match=re.escape(f"run.yaml: grid.distribution.data.file = {str(samples_file)!r}: all 200 samples equal 1"),
    ):
        check_run(copy.deepcopy(config), REPO / "config/schema.yaml", "run.yaml")


def test_the_figure_shows_the_data_as_a_histogram_of_its_own_counts(samples_file, data):
    # The forces figure draws the data behind the law on bars of sqrt(K) of its
    # K quantile bins: each bar's probability is the fraction of the data in it,
    # to the one sample each of its two edges (numpy's linear quantile, between
    # two samples) may leave on either side.
    from stickslip.products.datasets import data_histogram, tabulate_distribution

    d = make_distribution(_spec(samples_file))
    edges, density = data_histogram(d)
    K = N_DATA // 10
    assert density.size == math.ceil(K / round(math.sqrt(K)))
    counts, _ = np.histogram(data / data.mean(), bins=edges)
    np.testing.assert_allclose(density * np.diff(edges), counts / N_DATA, rtol=0, atol=2.0 / N_DATA + 1e-12)
    assert counts.sum() >= N_DATA - 1
    table = tabulate_distribution(d, label="data", sample_size=1000, bins=10, f_max=5.0, seed=0)
    assert table.attrs["data_bins"] == density.size
    assert table["data_bin"].attrs["bounds"] == "data_bin_bounds"
    # An analytic law has no data, and a histogram the user gave is its own data.
    assert data_histogram(make_distribution({"family": "mueth"})) is None
