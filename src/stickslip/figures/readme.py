"""The README's image: figure 3 of the paper run, kept in ``docs/_static/`` with the numbers it was drawn from.

The image is the pipeline's figure 3 of the paper run
(``results/paper/figures/fig3_velocity_temperature.png``), drawn again by
:func:`write_readme_image` (``scripts/readme_image.py``) from the run's
numbers with the same code, at :data:`README_DPI` rather than the
pipeline's 300 dpi so that the README stays light; the step first checks
that this code draws the run's own PNG byte for byte. Beside it goes a
JSON record (:data:`RECORD_NAME`): the curves and the reconciliation's mu the
figure was drawn from (:func:`figure3_inputs`), the matplotlib version that
drew it, and a digest of what the figure holds (:func:`content_digest`:
every line's data, style and label, every text), which does not depend on
how a matplotlib version renders it. A test redraws the figure from the
record with the current code: a change of what figure 3 draws (a curve
added or gone, a label) changes the digest, and under the same matplotlib
version the PNG's bytes too, so the committed image cannot silently fall
behind the pipeline.

Explained in docs/guide/development.md.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from ..analysis.comparison.paper import curve_plot_data
from ..netcdf import read_dataset
from ..storage import atomic_path, nan_for_none, write_json
from .slip import figure_velocity_temperature
from .style import save_figure

#: The figure of a run the README shows, and its name in ``docs/_static/``.
FIGURE = "fig3_velocity_temperature"
IMAGE_NAME = f"{FIGURE}.png"
RECORD_NAME = f"{FIGURE}.json"
#: Resolution of the README's image (the pipeline's figures: :data:`stickslip.figures.style.PNG_DPI`).
README_DPI = 200

#: The keys of a curve that figure 3 reads (:func:`figure_velocity_temperature`).
_ARRAYS = ("T", "V", "V_se", "theta", "theta_se")

#: Significant digits of the numbers in :func:`content_digest`: far below what a
#: figure resolves, far above the last bits a change of library may move.
_DIGITS = 9


def figure3_inputs(curves: list[dict], paper_mu: float | None) -> dict:
    """What figure 3 is drawn from, as JSON-ready lists: its curves' arrays and fits, and the best reading's mu.

    Parameters
    ----------
    curves : list of dict
        :func:`stickslip.analysis.comparison.paper.curve_plot_data` of the run.
    paper_mu : float or None
        The best reading's mu of the run's reconciliation (``headline.best.mu`` of its reconcile.json).

    Returns
    -------
    dict
        ``curves`` (label, mu, the five arrays over T', eq1 and eq2) and ``paper_mu``.
    """
    kept = []
    for curve in curves:
        record = {"label": curve["label"], "parameters": {"mu": float(curve["parameters"]["mu"])}}
        record |= {name: np.asarray(curve[name], dtype=float).tolist() for name in _ARRAYS}
        for law in ("eq1", "eq2"):
            fit = curve.get(law)
            record[law] = None if fit is None else {k: float(v) for k, v in fit.items()}
        kept.append(record)
    return {"curves": kept, "paper_mu": None if paper_mu is None else float(paper_mu)}


def draw(inputs: dict) -> Figure:
    """Figure 3 from :func:`figure3_inputs` (or a record's ``inputs``), as the pipeline's figures job draws it."""
    # A missing number in the arrays and fits was written as null; a missing paper_mu (no reconciliation) stays None.
    curves = [nan_for_none(curve) for curve in inputs["curves"]]
    curves = [curve | {name: np.asarray(curve[name], dtype=float) for name in _ARRAYS} for curve in curves]
    return figure_velocity_temperature(curves, paper_mu=inputs["paper_mu"])


def content_digest(fig: Figure) -> str:
    """sha256 of what ``fig`` holds: each axes' lines (data, colour, style, marker, label), scales and texts.

    Drawn once first (constrained layout, the legend), as a save draws it.
    Numbers are rounded to :data:`_DIGITS` significant digits, so that the
    digest names the content, not a renderer's pixels.
    """
    fig.draw_without_rendering()

    def rounded(values):
        values = np.asarray(values, dtype=float).ravel()
        return [None if not np.isfinite(v) else float(f"{v:.{_DIGITS}g}") for v in values]

    content = []
    for ax in fig.axes:
        lines = [
            {
                "x": rounded(line.get_xdata()),
                "y": rounded(line.get_ydata()),
                "color": matplotlib.colors.to_hex(line.get_color()),
                "style": str(line.get_linestyle()),
                "marker": str(line.get_marker()),
                "label": line.get_label(),
                "gid": line.get_gid(),
            }
            for line in ax.get_lines()
        ]
        texts = [ax.get_xlabel(), ax.get_ylabel(), ax.get_title("left"), ax.get_xscale(), ax.get_yscale()]
        content.append({"lines": lines, "texts": texts, "limits": rounded([*ax.get_xlim(), *ax.get_ylim()])})
    legends = [legend for legend in fig.legends] + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    content.append([[text.get_text() for text in legend.get_texts()] for legend in legends])
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()


def image_record(inputs: dict) -> dict:
    """The JSON record kept beside the image: ``inputs``, the matplotlib version, the content digest."""
    return {
        "figure": FIGURE,
        "matplotlib": matplotlib.__version__,
        "content_sha256": content_digest(draw(inputs)),
        "inputs": inputs,
    }


def run_inputs(run: Path) -> dict:
    """:func:`figure3_inputs` of a finished run (``results/<run>``), read from its products.

    The reconciliation is the one the run's resolved configuration names
    (``compare.reconciliation``), read beside the run (``results/<name>/reconcile.json``).
    """
    import yaml  # only this entry point reads the run's configuration

    run = Path(run)
    config = yaml.safe_load((run / "config.yaml").read_text())
    other = (config.get("compare") or {}).get("reconciliation")
    paper_mu = None
    if other is not None:
        paper_mu = json.loads((run.parent / other / "reconcile.json").read_text())["headline"]["best"]["mu"]
    curves = curve_plot_data(read_dataset(run / "dataset.nc"), read_dataset(run / "fits.nc"))
    return figure3_inputs(curves, paper_mu)


def write_readme_image(run: Path, static: Path) -> tuple[Path, Path]:
    """A run's figure 3 into ``static`` as the README's image, at :data:`README_DPI`, with its record.

    Parameters
    ----------
    run : path-like
        A finished run, ``results/<run>`` (its figures, dataset, fits and config.yaml).
    static : path-like
        The folder of the README's image (``docs/_static``).

    Returns
    -------
    tuple of pathlib.Path
        The image and the record.

    Raises
    ------
    ValueError
        If the run's PNG is not what this code draws from the run's numbers
        (the run is older than the code: run the pipeline first).
    """
    run, static = Path(run), Path(static)
    source = run / "figures" / IMAGE_NAME
    if not source.is_file():
        raise ValueError(f"{source}: no such figure; run the pipeline first")
    inputs = run_inputs(run)
    with tempfile.TemporaryDirectory() as folder:
        _, drawn = save_figure(draw(inputs), Path(folder) / FIGURE)
        if drawn.read_bytes() != source.read_bytes():
            raise ValueError(f"{source} is not what this code draws from the run's numbers: run the pipeline first")
    image, kept = static / IMAGE_NAME, static / RECORD_NAME
    with tempfile.TemporaryDirectory() as folder:
        _, drawn = save_figure(draw(inputs), Path(folder) / FIGURE, dpi=README_DPI)
        with atomic_path(image) as temporary:
            shutil.copyfile(drawn, temporary)
    write_json(image_record(inputs), kept)
    return image, kept
