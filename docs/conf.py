"""Sphinx configuration of the stickslip documentation.

Build it with ``sphinx-build -W --keep-going -b html docs docs/_build/html``
(the ``docs`` extra of pyproject.toml installs what it needs). It reads no
network (no intersphinx) and executes no notebook, so that it builds in a
few seconds inside the test suite.
"""

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

from importlib import metadata  # noqa: E402

project = "stickslip"
author = "The stickslip developers"
copyright = "the stickslip developers, MIT licence"
try:
    release = metadata.version("stickslip")
except metadata.PackageNotFoundError:  # a source tree that is not installed
    release = "0+unknown"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "numpydoc",
    "schema_reference",  # docs/_ext: the configuration reference, from config/schema.yaml
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "_ext"]
# Command-line options stay as typed: no "--config" turned into an en dash.
smartquotes = False

# MyST: Markdown pages, with the extensions the pages use.
myst_enable_extensions = ["deflist", "colon_fence"]
myst_heading_anchors = 3

# API reference: the docstrings (numpydoc), each module's members in source order.
autodoc_member_order = "bysource"
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "pydata_sphinx_theme"
html_title = "stickslip"
html_static_path = ["_static"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_show_sourcelink = False
html_copy_source = False
