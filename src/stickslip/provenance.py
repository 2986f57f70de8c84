"""Where a result came from: versions, the git state, digests of the code.

The attributes returned here go into every dataset the pipeline writes, so
that a NetCDF file says which code, config and seeds produced it.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import json
import os
import platform
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from . import __version__

PACKAGE_DIR = Path(__file__).resolve().parent


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=PACKAGE_DIR, capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()


def git_state() -> dict:
    """Commit of the source tree and whether it had uncommitted changes ("unknown" outside git)."""
    commit = _git("rev-parse", "HEAD")
    if commit is None:
        return {"git_commit": "unknown", "git_dirty": "unknown"}
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {"git_commit": commit, "git_dirty": "unknown" if status is None else str(bool(status)).lower()}


def _version_of(distribution: str) -> str:
    try:
        return version(distribution)
    except PackageNotFoundError:
        return "not installed"


def attributes(config: dict | None = None) -> dict:
    """Provenance attributes for a dataset: versions, git state and the config as JSON."""
    attrs = {
        "stickslip_version": __version__,
        **git_state(),
        "python_version": platform.python_version(),
        **{
            f"{name}_version": _version_of(name)
            for name in ("numpy", "numba", "scipy", "xarray", "netCDF4", "snakemake")
        },
    }
    if config is not None:
        attrs["config"] = json.dumps(config, sort_keys=True)
    return attrs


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


def refresh_config_stamp(content, path, *, write: bool = True) -> bool:
    """Record the configuration a product depends on; rewrite the file only when it changed.

    A run-level product takes its stamp, ``results/<run>/stamps/<part>.json``,
    as an input, and the Snakefile refreshes every stamp when it is read. A
    changed configuration rewrites the stamp, which is then newer than the
    product, so the product reruns by modification time alone, even where
    Snakemake's own records of parameters (``.snakemake/``) are gone or
    ``results/`` was copied into a fresh checkout. An unchanged configuration
    leaves the file, and its time, alone. A dry run passes ``write=False``:
    it changes nothing, and the caller says which stamps a real run rewrites.

    Parameters
    ----------
    content : dict
        The configuration the product depends on (JSON-serialisable).
    path : str or Path
        The stamp file.
    write : bool
        Rewrite a stamp that differs; with False only report it.

    Returns
    -------
    bool
        Whether the stamp differed from ``content`` (and, with ``write``, was rewritten).
    """
    from .storage import write_text

    text = json.dumps(content, indent=2, sort_keys=True) + "\n"
    path = Path(path)
    try:
        # Bytes, not text: a damaged stamp (not UTF-8) differs, and is rewritten.
        if path.read_bytes() == text.encode():
            return False
    except OSError:
        pass
    if write:
        write_text(text, path)
    return True


#: Where Snakemake keeps the locks of the calls running in a working
#: directory (its default, file-based records): ``<n>.input.lock`` lists the
#: inputs of every job of a call's DAG, ``<n>.output.lock`` the outputs of the
#: jobs it will run, one path a line, as the rules write them.
SNAKEMAKE_LOCKS = Path(".snakemake/locks")


class StampConflict(RuntimeError):
    """A configuration stamp this call would rewrite, or has written, belongs to another running call."""


def locked_paths(lock_dir=SNAKEMAKE_LOCKS) -> dict[str, Path]:
    """Every path the running Snakemake calls have locked (absolute) -> the lock file that lists it."""
    found: dict[str, Path] = {}
    for lock in sorted(Path(lock_dir).glob("*.lock")):
        try:
            lines = lock.read_text().splitlines()
        except OSError:  # removed while being read: that call has ended
            continue
        for line in lines:
            if line.strip():
                found.setdefault(os.path.abspath(line.strip()), lock)
    return found


def refresh_config_stamps(stamps: dict, *, dry_run: bool = False, lock_dir=SNAKEMAKE_LOCKS) -> list[str]:
    """Refresh a call's stamps (:func:`refresh_config_stamp`), unless a running call holds one to rewrite.

    The Snakefile refreshes them when it is read, so that the DAG Snakemake
    then builds sees a changed configuration as a newer stamp. Snakemake
    takes its lock only after that, and refuses a call whose jobs overlap a
    running call's. A stamp that a running call lists in its lock is an
    input of that call's jobs: rewritten now, it would record this call's
    configuration while that call writes products of its own, and this call
    would be refused anyway. So the call is refused here, before any stamp
    is written. A stamp no running call lists is an input of no running job,
    and is rewritten whatever Snakemake then decides.

    Parameters
    ----------
    stamps : dict
        Stamp path -> the configuration it records.
    dry_run : bool
        A dry run changes nothing: it writes no stamp (the Snakefile leaves
        a missing one out of the inputs of a dry run: the product it stamps
        is missing too, or was made before stamps were), and is not refused.
    lock_dir : path or None
        Snakemake's lock folder (:data:`SNAKEMAKE_LOCKS`); None: no check
        (``--nolock``, ``--unlock``; :func:`lock_dir_of`).

    Returns
    -------
    list of str
        The existing stamps that differed from their configuration (in a
        dry run, those a real run would rewrite).

    Raises
    ------
    StampConflict
        If a stamp to rewrite is listed in a running call's lock; nothing is written then.
    """
    existed = {path: Path(path).exists() for path in stamps}
    differing = [path for path, content in stamps.items() if refresh_config_stamp(content, path, write=False)]
    to_write = [] if dry_run else differing
    if lock_dir is not None and to_write:
        locked = locked_paths(lock_dir)
        held = [path for path in to_write if os.path.abspath(path) in locked]
        if held and not dry_run:
            more = f" (and {len(held) - 1} more stamps)" if len(held) > 1 else ""
            raise StampConflict(
                f"{held[0]}{more} would change, but a running Snakemake call uses it (its lock "
                f"{locked[os.path.abspath(held[0])]}): this call is refused before any stamp is rewritten, "
                "as Snakemake refuses a call whose files another is using. Wait for that call to end; if none "
                "is running (a killed call leaves its lock), `snakemake --unlock` with this call's arguments "
                "removes the lock"
            )
        to_write = [path for path in to_write if path not in held]
    for path in to_write:
        refresh_config_stamp(stamps[path], path)
    if not dry_run:
        _redate_future(path for path in stamps if path not in differing and existed[path])
    return [path for path in differing if existed[path]]


def _redate_future(paths) -> None:
    """Date now the files dated in the future (a copy that kept times, a clock ahead).

    A stamp dated ahead is newer than what depends on it at every call, whose
    job, once run, is older than the stamp: Snakemake then refuses the job's
    output as a clock skew. Dated now, it reruns what depends on it once.
    """
    import time

    now = time.time_ns()
    for path in paths:
        try:
            if os.stat(path).st_mtime_ns > now:
                os.utime(path, ns=(now, now))
        except FileNotFoundError:
            continue


def check_config_stamps(stamps: dict) -> None:
    """Refuse to start jobs if a stamp no longer records this call's configuration.

    For when the call holds Snakemake's lock (the Snakefile's ``onstart``):
    a call started at about the same time can have rewritten a stamp after
    this one read the Snakefile and before it took the lock; this call's
    products would then be recorded under the other's configuration.

    Parameters
    ----------
    stamps : dict
        Stamp path -> the configuration it must record.

    Raises
    ------
    StampConflict
        Naming the first stamp that differs.
    """
    changed = [path for path, content in stamps.items() if refresh_config_stamp(content, path, write=False)]
    if changed:
        raise StampConflict(
            f"{changed[0]} was rewritten by another Snakemake call after this one read its configuration: "
            "no job started; run this call again once the other has ended"
        )


def lock_dir_of(argv):
    """The lock folder whose locks a Snakemake call must respect (:data:`SNAKEMAKE_LOCKS`), given its ``argv``.

    None for ``--nolock`` (the call ignores the locks) and ``--unlock`` (it removes them).
    """
    return None if any(arg in ("--nolock", "--unlock") for arg in argv) else SNAKEMAKE_LOCKS


def dry_run(argv) -> bool:
    """Whether Snakemake's command line ``argv`` asks for a dry run (``-n``, ``--dry-run``, ``--dryrun``, ``-np``, ...).

    The Snakefile is read before Snakemake's executor, which knows, is set up;
    a short-option group counts when it is letters only and contains ``n``.
    """
    for arg in argv:
        if arg in ("--dry-run", "--dryrun"):
            return True
        if arg.startswith("-") and not arg.startswith("--") and arg[1:].isalpha() and "n" in arg[1:]:
            return True
    return False


#: Executors that run jobs where Snakemake runs (Snakemake's own, without a plugin).
LOCAL_EXECUTORS = (None, "local", "dryrun", "touch")


def option_values(argv, *names) -> list[str]:
    """The values of a command-line option (``--name V``, ``--name=V``; several after one ``--name``), in order."""
    values, taking = [], False
    for arg in argv:
        if arg in names:
            taking = True
            continue
        option = next((name for name in names if name.startswith("--") and arg.startswith(f"{name}=")), None)
        if option is not None:
            values.append(arg[len(option) + 1 :])
            taking = False
        elif taking and not arg.startswith("-"):
            values.append(arg)
        else:
            taking = False
    return values


def _profile_executor(profile) -> str | None:
    """The ``executor`` a Snakemake profile (name or folder, found as Snakemake finds it) sets, or None."""
    import yaml
    from snakemake.cli import get_profile_dir

    found = get_profile_dir(str(profile))
    if found is None:
        return None
    settings = yaml.safe_load(Path(found[1]).read_text()) or {}
    return settings.get("executor") if isinstance(settings, dict) else None


def executor_of(argv, environ=None, workflow_profile="profiles/default") -> str | None:
    """The executor a Snakemake call runs its jobs with, from its command line and profiles; None: the local one.

    Snakemake reads the Snakefile before it sets up its executor, so the
    Snakefile cannot ask it; the call's command line (``--executor``/``-e``)
    and its profiles (``--profile``, ``$SNAKEMAKE_PROFILE``, then
    ``--workflow-profile`` or ``profiles/default``, each a later one
    overriding, as Snakemake applies them) tell which it chose.

    Parameters
    ----------
    argv : sequence of str
        Snakemake's command line, without the program.
    environ : mapping, optional
        The environment (``os.environ``).
    workflow_profile : str
        The workflow profile Snakemake uses when the command line names none.
    """
    environ = os.environ if environ is None else environ
    given = option_values(argv, "--executor", "-e")
    if given:
        return given[-1]
    profiles = option_values(argv, "--profile") or (
        [environ["SNAKEMAKE_PROFILE"]] if environ.get("SNAKEMAKE_PROFILE") else []
    )
    named = option_values(argv, "--workflow-profile")
    profiles += named[-1:] if named else [workflow_profile]
    executor = None
    for profile in profiles:
        if profile != "none":
            executor = _profile_executor(profile) or executor
    return executor


def executes_locally(argv, environ=None, workflow_profile="profiles/default") -> bool:
    """Whether a Snakemake call runs its jobs where it runs (:func:`executor_of`), rather than on a cluster."""
    return executor_of(argv, environ, workflow_profile) in LOCAL_EXECUTORS
