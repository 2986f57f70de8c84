"""The configuration reference, written from ``config/schema.yaml`` when the docs build.

Every key is documented once, by its ``description`` in the schema; this
extension walks the schema and writes ``reference/configuration.md`` (not
kept in git) before Sphinx reads the sources, so the reference cannot drift
from what the pipeline checks. :func:`keys` and :func:`render` are what the
tests use too.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import yaml

DOCS = Path(__file__).resolve().parents[1]
SCHEMA = DOCS.parent / "config" / "schema.yaml"
#: Where the page goes, relative to the docs' source folder.
PAGE = Path("reference") / "configuration.md"

#: Characters Markdown would read as markup in a description's plain text.
_MARKUP = re.compile(r"([\\*_<>\[\]#|~{}])")


def keys(schema: dict, prefix: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], dict]]:
    """Every key of ``schema``, depth first in the schema's order, as (path, its schema).

    A mapping whose keys the user names (``additionalProperties`` holding a
    schema: the distributions by label, the named T' grids) gives one entry
    for its values, its name in angle brackets (``<label>``), from the
    ``name`` of its ``propertyNames`` or ``<name>``.
    """
    found = []
    for name, node in schema.get("properties", {}).items():
        found.append(((*prefix, name), node))
        found.extend(keys(node, (*prefix, name)))
    values = schema.get("additionalProperties")
    if isinstance(values, dict) and prefix:
        placeholder = "<label>" if "label" in schema.get("propertyNames", {}).get("description", "") else "<name>"
        found.append(((*prefix, placeholder), values))
        found.extend(keys(values, (*prefix, placeholder)))
    return found


def _escape(text: str) -> str:
    """``text`` as Markdown that shows it as written, its `code spans` kept."""
    parts = text.split("`")
    return "`".join(part if i % 2 else _MARKUP.sub(r"\\\1", part) for i, part in enumerate(parts))


def _number(value) -> str:
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 2**62:
        return "2⁶³ − 1" if value == 2**63 - 1 else str(value)
    return json.dumps(value)


#: JSON Schema's type names, as the reference says them (one value, several).
_WORDS = {
    "number": ("number", "numbers"),
    "integer": ("integer", "integers"),
    "string": ("string", "strings"),
    "boolean": ("true or false", "true or false"),
    "array": ("list", "lists"),
    "object": ("mapping", "mappings"),
    "null": ("null", "nulls"),
}


def _type(node: dict, plural: bool = False) -> str:
    """The type of a value of ``node`` (of its values, ``plural``), with its items' for a list."""
    kinds = node.get("type", "any")
    kinds = kinds if isinstance(kinds, list) else [kinds]
    text = " or ".join(_WORDS.get(kind, (kind, kind))[plural] for kind in kinds)
    if "array" in kinds and isinstance(node.get("items"), dict):
        items = node["items"]
        count = ""
        if node.get("minItems") is not None and node.get("minItems") == node.get("maxItems"):
            count = f"{node['minItems']} "
        elif node.get("minItems", 0) > 1:
            count = f"at least {node['minItems']} "
        text = f"{'lists' if plural else 'list'} of {count}{_type(items, plural=True)}"
        bounds = _bounds(items)
        if bounds:
            text += f", each {bounds}"
        if node.get("uniqueItems"):
            text += ", no repeats"
    return text


def _bounds(node: dict) -> str:
    """The values ``node`` allows besides its type: an interval, a choice, a pattern."""
    if "enum" in node:
        return "one of " + ", ".join(f"`{json.dumps(v) if not isinstance(v, str) else v}`" for v in node["enum"])
    low = high = None
    if "minimum" in node or "exclusiveMinimum" in node:
        low = ("[", node["minimum"]) if "minimum" in node else ("(", node["exclusiveMinimum"])
    if "maximum" in node or "exclusiveMaximum" in node:
        high = ("]", node["maximum"]) if "maximum" in node else (")", node["exclusiveMaximum"])
    text = ""
    if low and high:
        text = f"in {low[0]}{_number(low[1])}, {_number(high[1])}{high[0]}"
    elif low:
        text = f"{'≥' if low[0] == '[' else '>'} {_number(low[1])}"
    elif high:
        text = f"{'≤' if high[0] == ']' else '<'} {_number(high[1])}"
    if "pattern" in node:
        text += (", " if text else "") + f"matching `{node['pattern']}`"
    return text


def _default(node: dict) -> str | None:
    if "default" not in node:
        return None
    value = node["default"]
    if isinstance(value, dict) and not value and node.get("properties"):
        return "each key's own default"
    return f"`{json.dumps(value, ensure_ascii=False)}`"


def label(path: tuple[str, ...]) -> str:
    """The Sphinx label of a key's entry, e.g. ``config-grid-t`` for ``grid.T``: what other pages link to."""
    return "config-" + "-".join(re.sub(r"[^a-z0-9]+", "-", part.lower()).strip("-") for part in path)


def render(schema: dict) -> str:
    """The reference page, in MyST Markdown: one entry per key of ``schema``, in its order."""
    lines = [
        "# Configuration reference",
        "",
        "Every key a run's configuration may hold, as `config/schema.yaml` defines and checks it",
        "(this page is written from that file when the documentation is built). A key left out takes",
        "its default; a bad value stops the call before any job starts, with the key named.",
        "How files combine (a scan over `config/config.yaml`, `--configfile`, `--config`) is in",
        "{doc}`../guide/scans`.",
        "",
    ]
    for path, node in keys(schema):
        dotted = ".".join(path)
        depth = min(len(path) + 1, 4)
        lines += [f"({label(path)})=", f"{'#' * depth} `{dotted}`", ""]
        facts = [f"**type**: {_type(node)}"]
        bounds = _bounds(node)
        if bounds:
            facts.append(f"**values**: {bounds}")
        default = _default(node)
        if default is not None:
            facts.append(f"**default**: {default}")
        lines += [" · ".join(facts), ""]
        lines += [_escape(" ".join(node.get("description", "").split())), ""]
    return "\n".join(lines)


def write_reference(app) -> None:
    """Write the page into the source folder, only when its text changes (so an unchanged page is not reread)."""
    text = render(yaml.safe_load(SCHEMA.read_text()))
    page = Path(app.srcdir) / PAGE
    if not page.exists() or page.read_text() != text:
        page.parent.mkdir(parents=True, exist_ok=True)
        page.write_text(text)


def setup(app):
    app.connect("builder-inited", write_reference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
