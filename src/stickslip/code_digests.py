"""Digests of the code a pipeline script runs: the script and every package module it can load.

A rule passes its script's digest as a parameter (and records it in a code
stamp), so that an edit of the script, or of any module it imports, directly
or through other modules, reruns it, and an edit elsewhere does not. The
imports are read from the source (``ast``), without importing anything.
"""

from __future__ import annotations

import ast
import functools
import hashlib
from pathlib import Path

from .provenance import PACKAGE_DIR


def module_file(module: str, package_dir: Path = PACKAGE_DIR) -> Path | None:
    """The file of a package module named as :func:`imported_modules` names it; None if there is none.

    ``"__init__"`` is the package's own ``__init__.py``; ``"forces"`` is
    ``forces.py`` or, for a subpackage, ``forces/__init__.py``;
    ``"forces.families"`` is ``forces/families.py`` (or a package of that name).
    """
    if module == "__init__":
        return package_dir / "__init__.py"
    base = package_dir.joinpath(*module.split("."))
    for candidate in (base / "__init__.py", base.with_name(base.name + ".py")):
        if candidate.is_file():
            return candidate
    return None


def _with_parents(module: str) -> set[str]:
    """``"a.b.c"`` -> ``{"a", "a.b", "a.b.c"}``: importing a submodule runs the ``__init__`` of every package above it."""
    parts = module.split(".")
    return {".".join(parts[: i + 1]) for i in range(len(parts))}


def _relative_base(level: int, module: str | None, package_dir: Path) -> str | None:
    """The package a relative import of ``level`` dots in ``module`` starts from ("" is the package root).

    ``module`` None is a script: its relative imports are read as made from the
    package root. None if the import climbs above the package.
    """
    if module is None or module == "__init__":
        package = []
    elif (file := module_file(module, package_dir)) is not None and file.name == "__init__.py":
        package = module.split(".")  # a subpackage's __init__: `.` is the subpackage itself
    else:
        package = module.split(".")[:-1]
    if level - 1 > len(package):
        return None
    return ".".join(package[: len(package) - (level - 1)])


def imported_modules(
    source: str, package_dir: Path = PACKAGE_DIR, module: str | None = None, *, getattr_imports: bool = False
) -> set[str]:
    """The ``stickslip`` modules that Python source imports, anywhere in it.

    Imports inside functions count too: a lazily imported module is code the
    caller runs. Those of a module-level ``__getattr__`` do not: it runs only
    when a caller asks for a name the module does not define (a script that
    does should import that name's module itself).

    Names are dotted paths within the package, as in ``sys.modules`` without
    the leading ``stickslip.``: ``"grid"``, ``"forces.families"``; a
    subpackage's name (``"forces"``) stands for its ``__init__.py``, and
    ``"__init__"`` for the package itself. Importing a submodule imports the
    subpackages above it, so they are in the set too.

    Parameters
    ----------
    source : str
        Python source.
    package_dir : Path
        The package's folder, to tell a submodule (``from .forces import
        families``) from a name defined in a module.
    module : str, optional
        The name of the module ``source`` is, to resolve its relative imports
        (``from ..model import laws``); None for a script, whose relative
        imports are read as made from the package root.
    getattr_imports : bool
        Count the imports of a module-level ``__getattr__`` too: every module
        the source can load, as a check of the import graph wants it.
    """
    found = set()
    # A module-level __getattr__ runs only when a name the module lacks is looked
    # up (the package's lazy exports): not code that importing the module runs.
    body = [
        node
        for node in ast.parse(source).body
        if getattr_imports or not (isinstance(node, ast.FunctionDef) and node.name == "__getattr__")
    ]
    for node in _statements(body):
        if isinstance(node, ast.Import):
            for alias in node.names:
                path = alias.name.split(".")
                if path[0] == __package__:
                    found |= _with_parents(".".join(path[1:])) if len(path) > 1 else {"__init__"}
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                path = (node.module or "").split(".")
                if path[0] != __package__:
                    continue
                base = ".".join(path[1:])
            else:
                base = _relative_base(node.level, module, package_dir)
                if base is None:
                    continue
                base = ".".join(part for part in (base, node.module or "") if part)
            found |= _with_parents(base) if base else {"__init__"}
            for alias in node.names:
                # `from X import y`: y is a submodule of X, or a name X defines
                submodule = f"{base}.{alias.name}" if base else alias.name
                if module_file(submodule, package_dir) is not None:
                    found |= _with_parents(submodule)
    return found


def _statements(nodes):
    """Every statement in ``nodes`` and in the bodies nested in them (imports are statements, never expressions)."""
    # Not ast.walk: descending into expressions visits ten times the nodes, and
    # every Snakemake call parses the package once for the rules' digests.
    for node in nodes:
        yield node
        for field in ("body", "orelse", "finalbody", "handlers", "cases"):
            children = getattr(node, field, None)
            if isinstance(children, list):
                yield from _statements(children)


def _existing_file(module: str, package_dir: Path) -> Path:
    file = module_file(module, package_dir)
    if file is None:
        raise FileNotFoundError(f"module {module!r} is imported but there is no such module in {package_dir}")
    return file


@functools.cache
def _imports_of_module(package_dir: Path, module: str) -> frozenset[str]:
    # Every rule's digest walks the same modules when the Snakefile is parsed.
    return frozenset(imported_modules(_existing_file(module, package_dir).read_text(), package_dir, module))


def module_closure(source: str, package_dir: Path = PACKAGE_DIR) -> list[str]:
    """Every package module that running ``source`` can load, directly or through other modules.

    Follows :func:`imported_modules` transitively through the files of
    ``package_dir``, subpackages and relative imports included. The package's
    ``__init__`` is always in it: importing any submodule runs it. Sorted, so
    the digest does not depend on import order.
    """
    closure, pending = set(), {"__init__", *imported_modules(source, package_dir)}
    while pending:
        module = pending.pop()
        if module in closure:
            continue
        closure.add(module)
        pending |= _imports_of_module(package_dir, module)
    return sorted(closure)


def code_digest(script: str | Path, package_dir: Path = PACKAGE_DIR) -> str:
    """sha256 of a pipeline script and of the package modules it loads (:func:`module_closure`).

    The pipeline passes it as a rule parameter: Snakemake reruns a rule whose
    parameters changed, so an edit of the rule's script, or of any module it
    imports, directly or through other modules, reruns it, and an edit
    elsewhere does not. With the script in it, Snakemake's own ``code``
    trigger, which sees the script only and compares its modification time
    with the outputs', is left off (``rerun-triggers`` in the profiles): a
    script that is newer but says the same (a checkout, a touch) reruns
    nothing.

    Parameters
    ----------
    script : str or Path
        The rule's script, e.g. ``"scripts/fit.py"``, relative to the working
        directory or absolute.
    package_dir : Path
        Where the package's modules are read from: the installed package.
    """
    source = Path(script).read_text()
    digest = hashlib.sha256(source.encode())
    for module in module_closure(source, package_dir):
        digest.update(module.encode())
        digest.update(_existing_file(module, package_dir).read_bytes())
    return digest.hexdigest()
