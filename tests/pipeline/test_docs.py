"""The documentation builds, warnings as errors, as a reader would build it.

``sphinx-build -W --keep-going -b html`` on a copy of ``docs/`` (with the
files its pages read: the schema, results/README.md, CHANGELOG.md), so the build never
writes into the checkout. Without the ``docs`` extra the test is skipped,
saying why, except under ``CI=true`` (set by .ci/run, which installs the
extra), where it fails.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import stickslip

REPO = Path(__file__).resolve().parents[2]
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
#: What the docs extra of pyproject.toml installs, by import name.
DOCS_PACKAGES = ("sphinx", "pydata_sphinx_theme", "myst_parser", "numpydoc")


def _require_docs_extra():
    missing = [name for name in DOCS_PACKAGES if importlib.util.find_spec(name) is None]
    if missing:
        reason = f"the docs extra is not installed (no {', '.join(missing)}): STICKSLIP_EXTRAS=docs"
        if IN_CI:
            pytest.fail(f"under CI=true the documentation must build, but {reason}")
        pytest.skip(reason)


def _copy_sources(destination: Path) -> Path:
    """The docs and the repository files their pages read, laid out as in the checkout."""
    shutil.copytree(REPO / "docs", destination / "docs", ignore=shutil.ignore_patterns("_build", "__pycache__"))
    (destination / "config").mkdir()
    shutil.copy2(REPO / "config" / "schema.yaml", destination / "config" / "schema.yaml")
    (destination / "results").mkdir()
    shutil.copy2(REPO / "results" / "README.md", destination / "results" / "README.md")
    shutil.copy2(REPO / "CHANGELOG.md", destination / "CHANGELOG.md")
    # A reference page left by an earlier local build must not stand in for the one this build writes.
    (destination / "docs" / "reference" / "configuration.md").unlink(missing_ok=True)
    return destination / "docs"


def test_the_docs_build_without_a_warning(tmp_path):
    _require_docs_extra()
    source = _copy_sources(tmp_path / "src")
    html = tmp_path / "html"
    result = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html", "-q"]
        + ["-d", str(tmp_path / "doctrees"), str(source), str(html)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, f"sphinx-build failed:\n{result.stderr[-6000:]}"
    assert not result.stderr.strip(), f"sphinx-build printed:\n{result.stderr[-6000:]}"
    reference = (html / "reference" / "configuration.html").read_text()
    for key in ("max_cpu_hours", "grid.distribution.&lt;label&gt;.normalisation", "reconcile.T_grids", "compare"):
        assert key in reference, key
    api = (html / "reference" / "api.html").read_text()
    for name in ("stickslip.simulate", "stickslip.WallLaw", "stickslip.make_distribution", "slip_velocity"):
        assert name in api, name
    for page in ("index", "performance", "guide/model", "guide/scans", "guide/forces", "guide/wall-law", "guide/cli"):
        assert (html / f"{page}.html").is_file(), page
    assert "0.1.0" in (html / "changelog.html").read_text()
    # The public API, each name once: the top-level names, and beside them only
    # the class of what make_distribution returns (no module's other names).
    objects = re.findall(r'<dt class="sig sig-object py" id="stickslip\.([\w.]+)">', api)
    assert len(objects) == len(set(objects)), f"documented twice: {sorted(objects)}"
    public = {name for name in stickslip.__all__ if not name.startswith("_")}
    assert {name for name in objects if "." not in name} == public, objects
    beside = {".".join(name.split(".")[:3]) for name in objects if name.split(".")[0] not in public}
    assert beside == {"forces.distributions.ForceDistribution"}, beside
