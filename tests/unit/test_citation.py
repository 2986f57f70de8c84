"""CITATION.cff follows the Citation File Format, and its preferred citation is the paper the pipeline reproduces."""

from __future__ import annotations

import pytest
import yaml
from cffconvert.cli.create_citation import create_citation
from jsonschema.exceptions import ValidationError
from runs import REPO

CITATION = REPO / "CITATION.cff"


def test_the_citation_file_is_valid_cff():
    create_citation(str(CITATION), None).validate()  # raises, naming the key, on an invalid file


def test_an_invalid_citation_file_is_refused(tmp_path):
    # The check itself can fail: a key the schema does not know.
    bad = tmp_path / "CITATION.cff"
    bad.write_text(CITATION.read_text() + "bogus: 1\n")
    with pytest.raises(ValidationError, match="bogus"):
        create_citation(str(bad), None).validate()


def test_the_preferred_citation_is_the_paper():
    paper = yaml.safe_load(CITATION.read_text())["preferred-citation"]
    assert paper["title"] == "Effective boundary conditions for dense granular flows"
    assert [author["family-names"] for author in paper["authors"]] == ["Artoni", "Canu", "Santomaso"]
