"""Free text out of the records and reports, and an empirical table stored once (in-process).

A run's description reaches the rules only as its digest (stickslip.workflow.free_text)
and the summary shows it as written; the other strings a user gives are
names, restricted. A large empirical file no longer multiplies: the default
bins are capped, and what points, datasets, stamps and parameters carry is
the compact spec, the table's sha256 in place of the table (stickslip.forces.tables).
"""

from __future__ import annotations

import copy
import hashlib
import json
import re
import tracemalloc

import numpy as np
import pytest
import yaml
from runs import REPO

from stickslip.forces.data_files import MAX_DEFAULT_BINS
from stickslip.forces.distributions import example_samples, make_distribution
from stickslip.forces.tables import distribution_of, read_tables, store_table, table_path, tables_in
from stickslip.products.datasets import combine_points
from stickslip.render import Paragraph, markdown
from stickslip.reports.summary import summary_html, summary_markdown
from stickslip.simulation.grid import distribution_id
from stickslip.simulation.replicas import simulate, simulate_dict
from stickslip.workflow.configuration import ConfigError, check_run
from stickslip.workflow.free_text import digest_free_text, restore_free_text

SCHEMA = REPO / "config/schema.yaml"
ATTACK = "</script><img src=x onerror=alert(2)>"


def _test_config() -> dict:
    return yaml.safe_load((REPO / "config/test.yaml").read_text())


def _samples_file(tmp_path, n, seed=3):
    path = tmp_path / "forces.npy"
    np.save(path, example_samples(n, seed=seed))
    return path


# -- free text -------------------------------------------------------------------------


def test_the_description_reaches_the_rules_as_its_digest_and_comes_back_from_the_stamp(tmp_path):
    config = _test_config() | {"description": ATTACK}
    params = digest_free_text(config)
    assert ATTACK not in repr(params) and list(params) == list(config)
    assert params["description"] == {"sha256": hashlib.sha256(ATTACK.encode()).hexdigest()}
    assert digest_free_text(config | {"description": ATTACK + " "}) != params  # a new text reruns the rule
    stamp = tmp_path / "config.json"
    stamp.write_text(json.dumps(config, indent=2, sort_keys=True))
    assert restore_free_text(params, stamp) == config
    stamp.write_text(json.dumps(config | {"description": "another"}, sort_keys=True))
    with pytest.raises(ValueError, match=re.escape(f"{stamp}: its description is not the one this job was planned")):
        restore_free_text(params, stamp)


@pytest.mark.parametrize("description", ["two\nlines", "# Heading\n\nand a paragraph", "one\r\nline", "a\u2028b"])
def test_a_description_of_several_lines_is_refused_naming_the_key(description):
    config = _test_config() | {"description": description}
    with pytest.raises(ConfigError, match=re.escape(f"run.yaml: description = {description!r}: must be one line")):
        check_run(config, SCHEMA, "run.yaml")


def test_a_folded_description_keeps_its_trailing_line_break():
    # What YAML's `>` gives, as every shipped config has it.
    config = _test_config() | yaml.safe_load("description: >\n  one line\n  folded\n")
    check_run(config, SCHEMA, "run.yaml")
    assert config["description"] == "one line folded\n"


def test_the_summary_shows_the_description_as_written():
    description = f"# Heading {ATTACK} *not bold* [a](link) `code` 1. | cell"
    summary = {
        "run": "test",
        "description": description,
        "curve_dims": [],
        "constants": {"names": [], "conventions": {}, "curves": []},
        "trends": [],
        "mu_scaling": None,
        "yield": None,
        "coulomb_limit": None,
    }
    text = summary_markdown(summary)
    (paragraph,) = [block for block in text.split("\n\n") if "Heading" in block]
    # Not a heading, no raw HTML, no emphasis, link, code or table cell: each mark escaped.
    assert not paragraph.startswith("#") and paragraph.startswith("\\#")
    assert re.search(r"(?<!\\)[<>*\[\]`|]", paragraph) is None, paragraph
    assert re.sub(r"\\(.)", r"\1", paragraph) == description

    def headings(markdown_text):
        return [line for line in markdown_text.splitlines() if line.startswith("#")]

    assert headings(text) == headings(summary_markdown(summary | {"description": "plain"}))
    page = summary_html(summary)
    assert "<img" not in page and "&lt;img src=x onerror=alert(2)&gt; *not bold*" in page


def test_a_plain_paragraph_is_one_line():
    # Joined into one line, "#" and "-" no longer start one.
    assert markdown([Paragraph("a\n# b\r\n- c", plain=True)]) == "a # b - c\n"


@pytest.mark.parametrize("name", [ATTACK, "line\nbreak", "tab\there"])
def test_a_column_name_that_is_not_plain_text_is_refused(tmp_path, name):
    path = tmp_path / "forces.csv"
    header = name.replace("\n", " ") if "\n" in name else name  # the file's own header row
    path.write_text(f'"{header}",other\n' + "".join(f"{v!r},1\n" for v in example_samples(200, seed=1)))
    spec = {"family": "empirical", "file": str(path), "column": name}
    with pytest.raises(ValueError, match=re.escape(f"distribution.column = {name!r}: a column name may not hold <, >")):
        make_distribution(spec)


@pytest.mark.parametrize(
    ("extra", "problem"),
    [
        ({"column": ATTACK}, "distribution.column = '</script><img src=x onerror=alert(2)>': a column name may not"),
        ({"kind": ATTACK}, "distribution.kind = '</script><img src=x onerror=alert(2)>': choose one of"),
        ({"sha256": ATTACK}, "distribution.sha256 = '</script><img src=x onerror=alert(2)>': must be a sha256"),
        ({"bins": "many"}, "distribution.bins = 'many': must be an integer >= 1"),
    ],
)
def test_what_a_table_spec_says_of_its_data_is_checked(extra, problem):
    # These name the law's points and go into its records as given.
    spec = {"family": "empirical", "edges": [0.0, 1.0, 2.0], "masses": [0.5, 0.5]} | extra
    with pytest.raises(ValueError, match=re.escape(problem)):
        make_distribution(spec)


def test_the_names_of_the_reconciliation_grids_are_restricted():
    config = _test_config()
    config["reconcile"] = {"T_grids": {ATTACK: [0.2, 0.4, 0.6]}}
    with pytest.raises(ConfigError, match=r"run\.yaml: reconcile\.T_grids.*does not match"):
        check_run(config, SCHEMA, "run.yaml")
    config["reconcile"] = {"T_grids": {"every-other_1.5": [0.2, 0.4, 0.6]}}
    check_run(config, SCHEMA, "run.yaml")


# -- the empirical table, stored once --------------------------------------------------


def test_the_default_bins_are_capped_where_the_variance_is_the_data_s(tmp_path):
    n = 12 * MAX_DEFAULT_BINS
    samples = example_samples(n, seed=3)
    np.save(tmp_path / "forces.npy", samples)
    d = make_distribution({"family": "empirical", "file": str(tmp_path / "forces.npy")})
    assert d.spec["bins"] == len(d.spec["masses"]) == MAX_DEFAULT_BINS < n // 10
    # The cap's reason: the law keeps the data's relative variance well within its standard error
    # (about sqrt(kurtosis - 1) / sqrt(n) of it, 0.13 % here).
    relative = samples.var() / samples.mean() ** 2
    assert abs(d.variance / relative - 1) < 0.3 * math_se(samples)
    # A spec may still ask for up to n/10.
    assert make_distribution({"family": "empirical", "file": str(tmp_path / "forces.npy"), "bins": n // 10}).spec[
        "bins"
    ] == (n // 10)


@pytest.mark.parametrize("suffix", [".txt", ".csv"])
def test_a_text_file_is_read_without_a_copy_per_line(tmp_path, suffix):
    n = 100_000
    samples = example_samples(n, seed=2)
    path = tmp_path / f"forces{suffix}"
    header, row = ("force,other\n", "{!r},1\n") if suffix == ".csv" else ("# forces\n", "{!r}\n")
    path.write_text(header + "".join(row.format(float(v)) for v in samples))
    spec = {"family": "empirical", "file": str(path)} | ({"column": "force"} if suffix == ".csv" else {})
    tracemalloc.start()
    try:
        d = make_distribution(spec)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert d.spec["bins"] == n // 10
    # The samples as doubles are 8 n bytes; a list of lines and of floats took 16 (text) to 33 (CSV) times that.
    assert peak < 8 * (8 * n), peak / (8 * n)


def math_se(samples):
    """Relative standard error of the sample variance (normal-theory with the sample's kurtosis)."""
    centred = samples - samples.mean()
    kurtosis = np.mean(centred**4) / np.mean(centred**2) ** 2
    return float(np.sqrt((kurtosis - 1) / samples.size))


def test_records_carry_the_table_s_sha256_and_rebuild_the_same_law(tmp_path):
    d = make_distribution({"family": "empirical", "file": str(_samples_file(tmp_path, 20_000))})
    compact = d.compact_spec
    assert not {"edges", "masses", "slopes"} & set(compact) and compact["table"] == d.table["sha256"]
    assert len(json.dumps(compact)) < 400 < 40 * len(d.spec["masses"]) < len(d.spec_json)
    # The same law, the same name, the same random streams as from the file.
    again = make_distribution(compact, tables={d.table["sha256"]: d.table})
    assert again == d and distribution_id(again) == distribution_id(d)
    assert (
        again.stream_digest
        == d.stream_digest
        == hashlib.sha256(json.dumps(d.stream_spec, sort_keys=True).encode()).digest()
    )
    with pytest.raises(ValueError, match=r"distribution\.table = '[0-9a-f]{64}': the table .* is stored apart"):
        make_distribution(compact)
    tampered = {key: np.array(value) for key, value in d.table.items() if key != "sha256"}
    tampered["edges"][-1] += 0.5
    with pytest.raises(ValueError, match=r"the table has sha256 .*, not the"):
        make_distribution(compact | {name: tampered[name] for name in ("edges", "masses", "slopes")})
    # A point records the compact spec: its size no longer grows with the bins.
    point = simulate_dict([0.5], mu=0.6438, distribution=d, intervals=100, burn_in=10, replicas=2, seed=1)
    assert json.loads(point["attrs"]["distribution"]) == compact


def test_a_parametric_law_is_recorded_as_before():
    for spec in ({"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}, {"family": "gamma", "truncate": [0.2, 3]}):
        d = make_distribution(spec)
        assert d.compact_spec == d.spec and d.table is None and table_path(d.compact_spec) is None
        assert d.stream_digest == hashlib.sha256(json.dumps(d.stream_spec, sort_keys=True).encode()).digest()


def test_a_table_file_is_written_once_and_checked_when_read(tmp_path):
    d = make_distribution({"family": "empirical", "file": str(_samples_file(tmp_path, 5_000))})
    path = store_table(d, tmp_path / "results")
    assert path == tmp_path / "results/tables" / f"{d.table['sha256'][:16]}.nc"
    assert str(path) == table_path(d.compact_spec, tmp_path / "results")
    written = path.stat().st_mtime_ns
    assert store_table(d, tmp_path / "results") == path and path.stat().st_mtime_ns == written
    assert make_distribution(d.compact_spec, tables=read_tables([path])) == d
    data = bytearray(path.read_bytes())
    data[len(data) // 2 : len(data) // 2 + 64] = bytes(64)
    path.write_bytes(bytes(data))
    with pytest.raises(ValueError, match=re.escape(f"{path}: ") + ".*delete it: the next snakemake call writes it"):
        read_tables([path])
    store_table(d, tmp_path / "results")  # a damaged file is written again
    assert make_distribution(d.compact_spec, tables=read_tables([path])) == d


def test_the_run_dataset_holds_compact_specs_and_each_table_once(tmp_path):
    config = _test_config()
    config["grid"]["distribution"]["data"] = {"family": "empirical", "file": str(_samples_file(tmp_path, 20_000))}
    config["grid"]["intervals"], config["grid"]["replicas"] = [200], [2]
    checked = copy.deepcopy(config)
    grid = check_run(checked, SCHEMA, "run.yaml")
    assert "table" in checked["grid"]["distribution"]["data"]  # the config holds the compact spec
    assert "edges" not in json.dumps(checked)
    points = [
        simulate(
            [p.T],
            mu=p.mu,
            distribution=grid.distributions[label],
            intervals=p.intervals,
            burn_in=p.burn_in,
            replicas=p.replicas,
            seed=p.seed,
        )
        for label in grid.axes["distribution"]
        for p in grid.points()
        if p.distribution == grid.distribution_ids[label]
    ]
    ds = combine_points(points, grid, checked)
    data = grid.distributions["data"]
    assert list(tables_in(ds)) == [data.table["sha256"]]
    assert ds.sizes["table_bin"] == len(data.spec["masses"])
    assert "edges" not in ds.attrs["config"] and "edges" not in str(ds["distribution_spec"].values)
    assert distribution_of(ds.sel(distribution="data")) == data
    assert distribution_of(ds.sel(distribution="mueth")) == grid.distributions["mueth"]
    mueth_only = _test_config()
    check_run(mueth_only, SCHEMA, "run.yaml")
    assert "table_sha256" not in combine_points(points[:4], grid_of(mueth_only), mueth_only).variables


def grid_of(config):
    from stickslip.simulation.grid import RunGrid

    return RunGrid(config)
