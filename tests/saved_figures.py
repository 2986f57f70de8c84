"""What a saved figure's two files must be, checked the same way by every test that saves one."""

from __future__ import annotations

import pathlib

import matplotlib.image as mpimg

from stickslip.figures import style


def check_figure_files(paths, stem, size_inches, dpi: int = style.PNG_DPI) -> None:
    """``paths`` (as :func:`stickslip.figures.style.save_figure` returns them) are ``stem``'s PDF and PNG, whole.

    Both are there and not empty, the PDF starts as one, the PNG is
    ``size_inches`` (width, height) at ``dpi`` to the pixel and not blank (a
    figure with content has dark pixels), and no temporary file is left beside them.
    """
    stem = pathlib.Path(stem)
    pdf, png = paths
    assert [p.name for p in paths] == [f"{stem.name}.pdf", f"{stem.name}.png"]
    assert pdf.parent == stem.parent
    for path in paths:
        assert path.is_file() and path.stat().st_size > 0, path
    assert pdf.read_bytes().startswith(b"%PDF"), pdf
    assert png.read_bytes().startswith(b"\x89PNG"), png
    image = mpimg.imread(png)
    width, height = size_inches
    assert image.ndim == 3 and image.shape[2] in (3, 4), png
    assert abs(image.shape[0] - height * dpi) <= 1, png
    assert abs(image.shape[1] - width * dpi) <= 1, png
    assert image[..., :3].min() < 0.5, png
    assert not [p for p in pdf.parent.iterdir() if ".tmp" in p.name]
