"""The README's image is what the pipeline draws now: its record's numbers, redrawn by the current code, give it."""

import json
import warnings

import matplotlib

matplotlib.use("Agg")

import pytest
from runs import REPO

from stickslip.figures import readme, style

STATIC = REPO / "docs/_static"


@pytest.fixture(scope="module")
def record():
    return json.loads((STATIC / readme.RECORD_NAME).read_text())


def test_the_readme_shows_the_image_the_record_describes():
    assert f"docs/_static/{readme.IMAGE_NAME}" in (REPO / "README.md").read_text()
    assert (STATIC / readme.IMAGE_NAME).read_bytes().startswith(b"\x89PNG")


def test_the_current_code_draws_what_the_committed_image_holds(record, tmp_path):
    # A change of figure 3 (a curve added or gone, a label, a style) changes
    # the digest: remake the image (docs/guide/development.md).
    assert record["figure"] == readme.FIGURE
    fig = readme.draw(record["inputs"])
    if record["matplotlib"] == matplotlib.__version__:
        # Under the same matplotlib, the committed PNG is the redrawn one, byte for byte.
        _, png = style.save_figure(fig, tmp_path / readme.FIGURE, dpi=readme.README_DPI)
        assert png.read_bytes() == (STATIC / readme.IMAGE_NAME).read_bytes()
    else:
        warnings.warn(
            f"the README's image was drawn by matplotlib {record['matplotlib']}, here {matplotlib.__version__}: "
            "its bytes are not compared, only its digest",
            stacklevel=1,
        )
    # Saved or not, the figure holds the same (the digest draws it first, as a save does).
    assert readme.content_digest(fig) == record["content_sha256"]


def test_the_digest_sees_a_missing_curve(record):
    # The stale image the README once had: the dash-dotted curve (the paper's
    # laws at the best reading's mu) missing.
    assert record["inputs"]["paper_mu"] is not None
    without = record["inputs"] | {"paper_mu": None}
    fig = readme.draw(without)
    assert not [line for ax in fig.axes for line in ax.get_lines() if line.get_gid() == "paper-best-mu"]
    assert readme.content_digest(fig) != record["content_sha256"]
