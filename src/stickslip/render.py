"""Markdown and HTML from one document model: every report of the pipeline.

The comparison with the paper (:mod:`stickslip.reports.comparison`), the scan summary
(:mod:`stickslip.reports.summary`), the limit checks (:mod:`stickslip.reports.limits`) and
the reconciliation (:mod:`stickslip.reports.reconciliation`) build a document, a list of
blocks (:class:`Heading`, :class:`Paragraph`, :class:`Bullets`,
:class:`Table`) whose text may hold two inline marks, ``**bold**`` and
```code```. :func:`markdown` and :func:`html` render any document; the HTML
has one shell and escapes every piece of text before it adds its own tags.
Text from a user (a run's description) goes in a ``Paragraph(text,
plain=True)``: no marks, and escaped for Markdown too (:func:`markdown_text`).

Numbers are formatted here too (:func:`number`, :func:`interval`), so that
every table writes a missing value, an infinity and an interval the same way.
"""

from __future__ import annotations

import html as _html
import re
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Heading:
    """A heading of ``level`` 1 (the title), 2 or 3."""

    text: str
    level: int = 2


@dataclass(frozen=True)
class Paragraph:
    """A paragraph; ``plain``: its text is a user's, shown as written (no marks, nothing it holds read as markup)."""

    text: str
    plain: bool = False


@dataclass(frozen=True)
class Bullets:
    """A list; an item is a string, or (string, list of strings) for an item with sub-items."""

    items: list = field(default_factory=list)


@dataclass(frozen=True)
class Table:
    """A table of strings, one list per row."""

    header: list[str]
    rows: list[list[str]]


def number(x, digits: int = 3) -> str:
    """X to ``digits`` significant digits for a table; "–" for a missing value (None or NaN)."""
    if x is None or np.isnan(x):
        return "–"
    return ("∞" if x > 0 else "−∞") if np.isinf(x) else f"{x:.{digits}g}"


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def magnitude(x, digits: int = 2) -> str:
    """X to ``digits`` significant digits, in powers of ten when 10^4 or more: ``"3.0·10⁵"``; else as :func:`number`."""
    if x is None or not np.isfinite(x) or abs(x) < 1e4:
        return number(x, digits)
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa}·10{str(int(exponent)).translate(_SUPERSCRIPTS)}"


def signed(x, digits: int = 2) -> str:
    """X with its sign, a true minus: ``"+15"``, ``"−6.8"``; "–" when missing."""
    if x is None or not np.isfinite(x):
        return "–"
    return ("+" if x >= 0 else "−") + number(abs(x), digits)


def interval(estimate, low, high, digits: int = 4) -> str:
    """An estimate with its interval, ``"e [low, high]"``."""
    return f"{number(estimate, digits)} [{number(low, digits)}, {number(high, digits)}]"


# -- Markdown ---------------------------------------------------------------------

#: Characters with a meaning anywhere in a line of Markdown (emphasis, code,
#: links, raw HTML, entities, escapes, strike-through, table cells).
_MARKDOWN_INLINE = re.compile(r"([\\`*_\[\]<>&~|])")
#: A start that makes a line a heading, a quote, a list item or a rule.
_MARKDOWN_LINE_START = re.compile(r"^(\d*)([#>+=.)-])")


def markdown_text(text: str) -> str:
    """Text shown as written in Markdown: one line, its markup backslash-escaped.

    Line breaks become spaces (the text is one paragraph); every character
    that Markdown, or the HTML it may hold, reads as markup is escaped, and
    so is a start that would make the line a heading, a quote, a list item
    or a rule.
    """
    line = _MARKDOWN_INLINE.sub(r"\\\1", " ".join(str(text).splitlines()).strip())
    return _MARKDOWN_LINE_START.sub(r"\1\\\2", line, count=1)


def _markdown_lines(block) -> list[str]:
    if isinstance(block, Heading):
        return [f"{'#' * block.level} {block.text}"]
    if isinstance(block, Paragraph):
        return [markdown_text(block.text) if block.plain else block.text]
    if isinstance(block, Bullets):
        lines = []
        for item in block.items:
            text, sub = (item, []) if isinstance(item, str) else item
            lines.append(f"- {text}")
            lines += [f"  - {s}" for s in sub]
        return lines
    if isinstance(block, Table):
        return [
            "| " + " | ".join(block.header) + " |",
            "|" + "---|" * len(block.header),
            *("| " + " | ".join(row) + " |" for row in block.rows),
        ]
    raise TypeError(f"not a document block: {block!r}")


def markdown(blocks) -> str:
    """A document as Markdown: blocks separated by a blank line, ending with a newline."""
    return "\n\n".join("\n".join(_markdown_lines(b)) for b in blocks) + "\n"


# -- HTML -----------------------------------------------------------------------

_SHELL = (
    "<!DOCTYPE html><html><head><meta charset='utf-8'><title>{title}</title>"
    "<style>table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px}}</style></head>"
    "<body>{body}</body></html>\n"
)
_BOLD = re.compile(r"\*\*(.+?)\*\*")
_CODE = re.compile(r"`([^`]+)`")


def inline(text: str) -> str:
    """Text escaped for HTML, then its ``**bold**`` and ```code``` marks as tags."""
    escaped = _html.escape(str(text))
    return _CODE.sub(r"<code>\1</code>", _BOLD.sub(r"<b>\1</b>", escaped))


def _html_block(block) -> str:
    if isinstance(block, Heading):
        return f"<h{block.level}>{inline(block.text)}</h{block.level}>"
    if isinstance(block, Paragraph):
        return f"<p>{_html.escape(block.text) if block.plain else inline(block.text)}</p>"
    if isinstance(block, Bullets):
        items = []
        for item in block.items:
            text, sub = (item, []) if isinstance(item, str) else item
            nested = "<ul>" + "".join(f"<li>{inline(s)}</li>" for s in sub) + "</ul>" if sub else ""
            items.append(f"<li>{inline(text)}{nested}</li>")
        return "<ul>" + "".join(items) + "</ul>"
    if isinstance(block, Table):
        head = "".join(f"<th>{inline(h)}</th>" for h in block.header)
        rows = "".join("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in row) + "</tr>" for row in block.rows)
        return f"<table><tr>{head}</tr>{rows}</table>"
    raise TypeError(f"not a document block: {block!r}")


def html(blocks, title: str) -> str:
    """A document as a small standalone HTML page (for the Snakemake report); every text escaped."""
    return _SHELL.format(title=_html.escape(title), body="".join(_html_block(b) for b in blocks))
