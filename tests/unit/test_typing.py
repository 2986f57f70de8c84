"""The package's types as a type checker gets them: py.typed shipped, and the top level's stub true to the package.

The types themselves are checked by mypy (``[tool.mypy]`` in pyproject.toml,
run by .ci/run), on the public API and on ``tests/typing/public_api.py``.
"""

from __future__ import annotations

import ast
import importlib
import tomllib
from pathlib import Path

import stickslip

REPO = Path(__file__).resolve().parents[2]
PACKAGE_DIR = REPO / "src" / "stickslip"


def _stub_imports(source: str) -> dict[str, str]:
    """Name -> the module (within the package, dotted) a stub imports it from, for its ``from .x import y as y``."""
    names = {}
    for node in ast.parse(source).body:
        if isinstance(node, ast.ImportFrom):
            assert node.level == 1, ast.unparse(node)
            for alias in node.names:
                assert alias.asname == alias.name, f"{ast.unparse(node)}: a re-export is written `y as y`"
                names[alias.name] = node.module
    return names


def test_the_stub_names_what_the_package_exports_and_from_where():
    stub = (PACKAGE_DIR / "__init__.pyi").read_text()
    imported = _stub_imports(stub)
    assert set(imported) | {"__version__"} == set(stickslip.__all__)
    for name, module in imported.items():
        assert getattr(importlib.import_module(f"stickslip.{module}"), name) is getattr(stickslip, name), name
    declared = next(
        node.value for node in ast.parse(stub).body if isinstance(node, ast.Assign) and node.targets[0].id == "__all__"
    )
    assert ast.literal_eval(declared) == stickslip.__all__


def test_the_stub_check_sees_a_missing_or_misplaced_name():
    imported = _stub_imports("from .analysis.wall_law.law import WallLaw as WallLaw\nfrom .cli import main as main\n")
    assert set(imported) | {"__version__"} != set(stickslip.__all__)
    assert imported == {"WallLaw": "analysis.wall_law.law", "main": "cli"}


def test_the_package_ships_its_annotations():
    assert (PACKAGE_DIR / "py.typed").is_file()
    pyproject = tomllib.loads((REPO / "pyproject.toml").read_text())
    shipped = pyproject["tool"]["setuptools"]["package-data"]["stickslip"]
    assert "py.typed" in shipped and "*.pyi" in shipped
    checked = pyproject["tool"]["mypy"]["files"]
    assert "src/stickslip/__init__.pyi" in checked and "tests/typing/public_api.py" in checked
    assert all((REPO / path).is_file() for path in checked)
