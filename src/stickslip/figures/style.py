"""The figures' shared style, sized for one journal column, and how a figure is saved.

Every figure function builds and returns a bare :class:`matplotlib.figure.Figure`
(not made through pyplot), so no backend or screen is involved, nothing
accumulates in pyplot's figure registry, and the figures work headless and in
parallel workers; :func:`save_figure` writes a figure as PDF and PNG. The
style (:data:`RC`, :func:`new_figure`) is shared by the paper's figures
(:mod:`stickslip.figures.paper`) and those of the scans
(:mod:`stickslip.figures.scans`).

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import functools
import pathlib

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..model.constants import CONSTANTS
from ..storage import atomic_path

#: One journal column, in inches, and the height of one panel.
COLUMN_WIDTH = 3.4
PANEL_HEIGHT = 2.6
PNG_DPI = 300

FONT_SIZE = 8
SMALL_FONT_SIZE = 7

RC = {
    "font.size": FONT_SIZE,
    "axes.labelsize": FONT_SIZE,
    "axes.titlesize": FONT_SIZE,
    "xtick.labelsize": SMALL_FONT_SIZE,
    "ytick.labelsize": SMALL_FONT_SIZE,
    "legend.fontsize": SMALL_FONT_SIZE,
    "legend.frameon": False,
    "legend.handlelength": 1.6,
    "legend.borderaxespad": 0.3,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "errorbar.capsize": 1.5,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.minor.width": 0.4,
    "ytick.minor.width": 0.4,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "mathtext.fontset": "dejavusans",
    "hatch.linewidth": 0.6,
    # Each figure names its layout itself; these make set_layout_engine(None)
    # mean no layout at all, which save_figure needs.
    "figure.autolayout": False,
    "figure.constrained_layout.use": False,
}

COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]

#: The paper's published laws are drawn in this style in figures 3 and 4:
#: grey and dashed, under the data, so that ours stand out and the gap shows.
PAPER_STYLE = dict(color="0.55", linestyle=(0, (5, 2.5)), linewidth=1.1, zorder=1.5, gid="paper")
#: The same laws read at the reconciliation's best mu and moved to the run's mu:
#: the same grey, dash-dotted, so that the two readings of the paper pair up.
PAPER_AT_BEST_MU_STYLE = PAPER_STYLE | dict(linestyle=(0, (6, 1.5, 1, 1.5)), gid="paper-best-mu")


def paper_value(name: str) -> float:
    """The paper's value of a constant (:data:`stickslip.model.constants.CONSTANTS`)."""
    return CONSTANTS[name].paper


#: Labels of the scan axes the pipeline knows about; others use long_name or the name.
AXIS_LABELS = {
    "mu": r"friction coefficient $\mu$",
    "tau": r"rearrangement time $\tau'$",
    "distribution": "force distribution",
    "variance": r"force variance $\sigma^2$",
    "distribution_variance": r"force variance $\sigma^2$",
}


def styled(function):
    """Build the figure inside the package's rc style.

    Text objects read the rc parameters when they are created, so the whole
    body of a figure function has to run inside the context.
    """

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with matplotlib.rc_context(RC):
            return function(*args, **kwargs)

    return wrapper


def new_figure(n_rows: int = 1, *, height: float | None = None, sharex: bool = False, **subplot_kw):
    """A constrained-layout figure one column wide with ``n_rows`` stacked panels."""
    height = PANEL_HEIGHT * n_rows if height is None else height
    fig = Figure(figsize=(COLUMN_WIDTH, height), layout="constrained")
    axes = fig.subplots(n_rows, 1, sharex=sharex, squeeze=False, subplot_kw=subplot_kw)[:, 0]
    for ax in axes:
        # Ticks are created lazily at draw time, possibly outside the rc
        # context; storing their style on the axis makes it stick.
        ax.tick_params(which="both", labelsize=SMALL_FONT_SIZE, direction="in", top=True, right=True)
    return fig, list(axes)


def legend_above(ax, handles=None, labels=None, *, inset: float = 0.0, note: str | None = None, **kwargs):
    """A legend of ``ax`` just above its top spine, where it hides no data.

    Constrained layout counts an axes' legend as part of the axes, so it makes
    room for it above the panel. ``inset`` (axes fraction) starts it to the
    right of the panel's label (:func:`panel_label`), which sits on the same
    line at the left.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    handles, labels : list, optional
        As for ``Axes.legend``; by default the panel's labelled artists.
    inset : float
        Left edge of the legend, in axes fraction.
    note : str, optional
        A last entry with no symbol (:func:`drawn_curves`'s note).
    **kwargs
        Further ``Axes.legend`` arguments (``ncol``, ``handlelength`` ...).

    Returns
    -------
    matplotlib.legend.Legend
    """
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    handles, labels = with_note(handles, labels, note)
    options = dict(loc="lower left", bbox_to_anchor=(inset, 1.0), borderaxespad=0.2) | kwargs
    return ax.legend(handles, labels, **options)


def panel_label(ax, index: int) -> None:
    ax.set_title(f"({'abcdefghijklmnopqrstuvwxyz'[index]})", loc="left", fontsize=FONT_SIZE, pad=3)


def curve_style(index: int) -> tuple[str, str]:
    """Colour and marker of the ``index``-th curve of a figure.

    The marker moves on by one every time the colours come round again, so
    no two of the first 49 curves look the same.
    """
    return COLORS[index % len(COLORS)], MARKERS[(index + index // len(COLORS)) % len(MARKERS)]


#: The most curves a figure of a run draws one by one. A scan has as many
#: curves as it likes (one per seed, mu, distribution ...), but a figure with a
#: hundred overlaid curves and a legend entry each shows none of them, and
#: costs more to draw than the fits it shows. Beyond, a figure draws this many,
#: evenly spread over the run's curves, and its legend says so; every curve's
#: numbers are in the run's NetCDF products.
CURVES_DRAWN = 10


def drawn_curves(curves: list) -> tuple[list, str | None]:
    """The curves a figure draws, and the legend's note saying they are a selection (None if they are all).

    Up to :data:`CURVES_DRAWN` curves, all of them, in their order. Beyond,
    :data:`CURVES_DRAWN` of them at evenly spread positions in the run's
    order, the first and the last among them.
    """
    total = len(curves)
    if total <= CURVES_DRAWN:
        return list(curves), None
    picks = np.unique(np.round(np.linspace(0, total - 1, CURVES_DRAWN)).astype(int))
    note = f"{picks.size} of the {total} curves, evenly spread"
    return [curves[int(k)] for k in picks], note


def with_note(handles: list, labels: list, note: str | None) -> tuple[list, list]:
    """A legend's ``handles`` and ``labels`` with ``note`` (if any) last, as an entry with no symbol."""
    if note is None:
        return handles, labels
    return [*handles, Line2D([], [], linestyle="none")], [*labels, note]


def as_array(values) -> np.ndarray:
    return np.asarray(values, dtype=float).ravel()


def optional_array(values, like: np.ndarray) -> np.ndarray:
    """Error bars may be missing: None becomes NaN (no bar)."""
    if values is None:
        return np.full_like(like, np.nan)
    return as_array(values)


def error_bars(se: np.ndarray):
    """Error-bar argument of ``errorbar``: None if there is nothing to draw."""
    return None if not np.any(np.isfinite(se)) else np.where(np.isfinite(se), se, 0.0)


def loggable(*arrays) -> np.ndarray:
    """Mask of points that can be shown on log axes (all finite and > 0)."""
    mask = np.ones(arrays[0].shape, dtype=bool)
    for a in arrays:
        mask &= np.isfinite(a) & (a > 0)
    return mask


# -- saving -------------------------------------------------------------------


METADATA = {
    # Dates (and the version string in the PNG) would make every save differ.
    "pdf": {"CreationDate": None, "ModDate": None},
    "png": {"Software": None},
}


def save_figure(fig: Figure, stem, *, dpi: int = PNG_DPI) -> list[pathlib.Path]:
    """Write ``fig`` as ``stem.pdf`` and ``stem.png`` (``dpi``, 300 by default), atomically, then close it.

    Each file is written through :func:`stickslip.storage.atomic_path`, as every
    product is, so that a reader (or an interrupted pipeline) never sees a
    half-written figure. The output carries
    no dates, so the same figure gives the same bytes on every save.

    The layout (constrained layout, most of a save's time: it measures every
    tick label) is computed once, for the PNG, and the PDF is drawn with the
    same panel positions. Left to itself, each save computes it anew with its
    own renderer's text metrics, which differ between PDF and PNG by a
    fraction of a point.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure; it is closed afterwards.
    stem : str or path-like
        Output path without extension; the folder is created if needed. A dot
        in the name is kept (``fig3_mu0.5`` gives ``fig3_mu0.5.pdf``).
    dpi : int
        Resolution of the PNG.

    Returns
    -------
    list of pathlib.Path
        The PDF and PNG paths, in that order.
    """
    stem = pathlib.Path(stem)
    paths = {}
    try:
        # The PNG first: its save computes the layout, which the PDF reuses.
        for fmt in ("png", "pdf"):
            target = stem.parent / f"{stem.name}.{fmt}"
            with atomic_path(target) as temporary, matplotlib.rc_context(RC):
                fig.savefig(temporary, format=fmt, dpi=dpi, metadata=METADATA[fmt])
                # Positions stay where the layout put them. None, not "none"
                # (a placeholder engine): the next save then skips its pre-draw.
                fig.set_layout_engine(None)
            paths[fmt] = target
    finally:
        close_figure(fig)
    return [paths["pdf"], paths["png"]]


def save_figures(figures: dict, stems: dict) -> list[pathlib.Path]:
    """Build and save figures one after the other, each as :func:`save_figure` does.

    One process draws all the figures of a job: the interpreter, the imports
    and the inputs are paid for once, and only one figure is held at a time.

    Parameters
    ----------
    figures : dict of str to callable
        Name -> function of no arguments that builds the figure (as
        :func:`paper_figures` returns them).
    stems : dict of str to path-like
        Name -> output path without extension, for every name of ``figures``.

    Returns
    -------
    list of pathlib.Path
        The PDF and PNG of each figure, in the order of ``figures``.

    Raises
    ------
    ValueError
        If ``figures`` and ``stems`` do not name the same figures, before any is drawn.
    """
    if set(figures) != set(stems):
        raise ValueError(
            f"figures to draw {sorted(figures)} and their outputs {sorted(stems)} differ: "
            f"{sorted(set(figures) ^ set(stems))}"
        )
    return [path for name, build in figures.items() for path in save_figure(build(), stems[name])]


def close_figure(fig: Figure) -> None:
    """Release ``fig``: unregister it from pyplot if it was made there (figures of this module are not)."""
    if getattr(fig.canvas, "manager", None) is not None:
        import matplotlib.pyplot as plt  # only needed for figures pyplot knows about

        plt.close(fig)
