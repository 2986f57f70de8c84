"""CITATION.cff follows the Citation File Format, and its preferred citation is the paper the pipeline reproduces.

The format's schema, version 1.2.0 (https://citation-file-format.github.io,
CC-BY-4.0), is kept in tests/data as cffconvert ships it: cffconvert itself
would pin an older jsonschema than Snakemake needs.
"""

from __future__ import annotations

import json

import jsonschema
import pytest
import yaml
from runs import REPO

CITATION = REPO / "CITATION.cff"
SCHEMA = json.loads((REPO / "tests/data/citation-file-format-1.2.0.schema.json").read_text())


def validate(citation: dict) -> None:
    jsonschema.Draft7Validator(SCHEMA).validate(citation)


def test_the_citation_file_is_valid_cff():
    citation = yaml.safe_load(CITATION.read_text())
    assert citation["cff-version"] == "1.2.0"  # the schema's version
    validate(citation)


def test_an_invalid_citation_file_is_refused():
    # The check itself can fail: a key the schema does not know, no author.
    citation = yaml.safe_load(CITATION.read_text())
    with pytest.raises(jsonschema.ValidationError, match="bogus"):
        validate(citation | {"bogus": 1})
    with pytest.raises(jsonschema.ValidationError):
        validate(citation | {"authors": []})


def test_the_preferred_citation_is_the_paper():
    paper = yaml.safe_load(CITATION.read_text())["preferred-citation"]
    assert paper["title"] == "Effective boundary conditions for dense granular flows"
    assert [author["family-names"] for author in paper["authors"]] == ["Artoni", "Canu", "Santomaso"]
