"""What a saved figure's two files must be, checked the same way by every test that saves one."""

from __future__ import annotations

import pathlib

from PIL import Image

from stickslip.figures import style


def check_figure_files(paths, stem, size_inches, dpi: int = style.PNG_DPI) -> None:
    """``paths`` (as :func:`stickslip.figures.style.save_figure` returns them) are ``stem``'s PDF and PNG, whole.

    Both are there and not empty, the PDF starts as one, the PNG is
    ``size_inches`` (width, height) at ``dpi`` to the pixel and not blank (a
    figure with content has dark pixels), and no temporary file is left beside them.
    """
    stem = pathlib.Path(stem)
    pdf, png = paths
    width, height = size_inches
    assert [p.name for p in paths] == [f"{stem.name}.pdf", f"{stem.name}.png"]
    assert pdf.parent == stem.parent
    for path in paths:
        assert path.is_file() and path.stat().st_size > 0, path
    assert pdf.read_bytes().startswith(b"%PDF"), pdf
    assert png.read_bytes().startswith(b"\x89PNG"), png
    with Image.open(png) as image:
        assert image.mode in ("RGB", "RGBA"), png
        assert abs(image.height - height * dpi) <= 1, png
        assert abs(image.width - width * dpi) <= 1, png
        darkest = min(low for low, _ in image.convert("RGB").getextrema())
    assert darkest < 128, png  # of 255: a pixel darker than mid-grey
    assert not [p for p in pdf.parent.iterdir() if ".tmp" in p.name]
