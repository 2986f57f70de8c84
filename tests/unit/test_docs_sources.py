"""The documentation's sources: the configuration reference covers the schema, and the READMEs' links resolve.

In-process: the reference is rendered by ``docs/_ext/schema_reference.py``
as the docs build calls it, without Sphinx. The build itself (every page,
warnings as errors) is ``tests/pipeline/test_docs.py``.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
SCHEMA = REPO / "config" / "schema.yaml"
READMES = [REPO / "README.md", REPO / "config" / "README.md", REPO / "results" / "README.md"]
#: The README's two quick-start commands: .ci/run runs the second, so they stay two and stay these.
QUICK_START = [
    "python3 scripts/in_venv.py snakemake     # reproduce the paper: results/paper/",
    "python3 scripts/in_venv.py pytest        # run the tests",
]


def _extension():
    spec = importlib.util.spec_from_file_location("schema_reference", REPO / "docs" / "_ext" / "schema_reference.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _schema_keys(node: dict, path: tuple = ()) -> list[tuple[tuple, dict]]:
    """Every key of the schema, recursively: the ``properties`` of every mapping, and the values of named mappings."""
    found = []
    for name, child in node.get("properties", {}).items():
        found.append(((*path, name), child))
        found.extend(_schema_keys(child, (*path, name)))
    if path and isinstance(node.get("additionalProperties"), dict):
        found.append(((*path, "*"), node["additionalProperties"]))
        found.extend(_schema_keys(node["additionalProperties"], (*path, "*")))
    return found


def test_every_schema_key_has_a_description():
    schema = yaml.safe_load(SCHEMA.read_text())
    keys = _schema_keys(schema)
    assert len(keys) > 50  # the walk reaches the nested sections
    missing = [".".join(path) for path, node in keys if not str(node.get("description", "")).strip()]
    assert not missing, f"keys of config/schema.yaml without a description: {missing}"


def test_every_schema_key_is_in_the_generated_reference():
    schema = yaml.safe_load(SCHEMA.read_text())
    page = _extension().render(schema)
    headings = re.findall(r"^#{2,4} `([^`]+)`$", page, flags=re.MULTILINE)
    # Named mappings' values are documented under a placeholder (<label>, <name>) where the walk says "*".
    documented = {re.sub(r"<[a-z]+>", "*", heading) for heading in headings}
    for path, _node in _schema_keys(schema):
        dotted = ".".join(path)
        assert dotted in documented, f"{dotted} is not in the configuration reference"
    assert len(headings) == len(set(headings)) == len(_schema_keys(schema)), "each key documented once"
    # Each description is there in full, words in order (the page escapes Markdown's characters).
    plain = re.sub(r"\\(.)", r"\1", page)
    for path, node in _schema_keys(schema):
        assert " ".join(node["description"].split()) in plain, ".".join(path)


def test_the_reference_gives_each_keys_type_and_default():
    page = _extension().render(yaml.safe_load(SCHEMA.read_text()))
    entry = page.split("### `grid.replicas`", 1)[1].split("###", 1)[0]
    assert "**type**: list of integers, each ≥ 2" in entry
    assert "**default**: `[16]`" in entry
    entry = page.split("### `fit.estimator`", 1)[1].split("###", 1)[0]
    assert "one of `time`, `nodes`, `sliding`" in entry and '**default**: `"time"`' in entry
    assert "(config-grid-replicas)=" in page  # the label the guide links to


def test_the_reference_shows_markup_characters_as_written():
    ext = _extension()
    page = ext.render(
        {"properties": {"x": {"type": "string", "description": "<V'> over [0, 1) at T'_Y, **not** `code_span`"}}}
    )
    assert r"\<V'\> over \[0, 1) at T'\_Y, \*\*not\*\* `code_span`" in page


def _links(text: str) -> list[str]:
    """The targets of the Markdown links and images in ``text`` (inline form), outside code blocks."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)
    return re.findall(r"!?\[[^\]]*\]\(([^)\s]+)\)", text)


@pytest.mark.parametrize("readme", READMES, ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_of_a_readme_resolves(readme):
    targets = [t for t in _links(readme.read_text()) if not re.match(r"[a-z]+:", t) and not t.startswith("#")]
    broken = [t for t in targets if not (readme.parent / t.split("#", 1)[0]).exists()]
    assert not broken, f"{readme.relative_to(REPO)}: links to missing files: {broken}"


def test_the_link_check_sees_a_broken_link(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("[ok](README.md) ![figure](missing.png) [web](https://example.org)\n```\n[code](nope.md)\n```\n")
    assert _links(readme.read_text()) == ["README.md", "missing.png", "https://example.org"]


def test_the_readme_keeps_its_two_commands_and_ci_runs_the_test_command():
    readme = (REPO / "README.md").read_text()
    block = readme.split("## Quick start", 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    assert block.splitlines() == QUICK_START
    ci = (REPO / ".ci" / "run").read_text().splitlines()
    assert "python3 scripts/in_venv.py pytest" in ci
    assert len(readme.splitlines()) <= 150


def test_the_readme_figure_is_small():
    for image in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", (REPO / "README.md").read_text()):
        assert (REPO / image).stat().st_size < 150_000, image


def test_readme_and_docs_hold_no_timestamps_or_commit_hashes():
    pages = [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]
    pages = [p for p in pages if "_build" not in p.parts]
    for page in pages:
        text = page.read_text()
        assert not re.search(r"\d{4}-\d{2}-\d{2}T\d{2}:\d{2}", text), f"{page}: a timestamp"
        hashes = [h for h in re.findall(r"\b[0-9a-f]{7,40}\b", text) if re.search(r"[a-f]", h) and re.search(r"\d", h)]
        assert not hashes, f"{page}: commit hashes {hashes}"
        assert not re.search(r"\bissue #?\d+", text, flags=re.IGNORECASE), f"{page}: an issue number"
