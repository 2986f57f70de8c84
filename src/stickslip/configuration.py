"""Reading and checking the runs a pipeline invocation asks for.

``config/config.yaml`` is the paper's run; ``--config scan=NAME`` swaps it
for ``config/scans/NAME.yaml`` (``scan=all``: every shipped scan). Each run is
checked against ``config/schema.yaml`` (defaults filled in), for NaN and
infinities anywhere, and then by the package itself (force distributions, T'
ranges), so that bad input stops the pipeline before any job runs, with a
message naming the key. ``scan`` must be a scan name, not a path.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import yaml

from .grid import RunGrid


class ConfigError(ValueError):
    """A run's config is invalid; the message names the file, the key and the reason."""


def _description_along(schema: dict, schema_path) -> str:
    """The innermost ``description`` on the way down the schema to the failing keyword."""
    found, node = "", schema
    for step in schema_path:
        if not isinstance(node, (dict, list)):
            break
        node = node[step] if isinstance(node, list) else node.get(step, {})
        if isinstance(node, dict) and isinstance(node.get("description"), str):
            found = node["description"].strip()
    return found


def _describe_schema_error(error: Exception, schema: dict) -> str:
    """'key.path = value: reason (what the key is)' from the jsonschema error in Snakemake's wrapper."""
    import jsonschema

    # Snakemake formats the jsonschema error into its own message; the
    # original survives as the exception's context.
    found = [error]
    while found:
        candidate = found.pop(0)
        found.extend(e for e in (candidate.__cause__, candidate.__context__) if e is not None)
        if isinstance(candidate, jsonschema.ValidationError):
            path = ".".join(str(p) for p in candidate.absolute_path) or "(top level)"
            about = _description_along(schema, candidate.absolute_schema_path)
            about = f" ({about})" if about else ""
            if candidate.validator == "additionalProperties":
                return f"{path}: {candidate.message}{about}"
            return f"{path} = {candidate.instance!r}: {candidate.message}{about}"
    return str(error)


#: What ``scan`` may be: the name of a file in ``config/scans/`` (without
#: ``.yaml``), so that no path, relative or absolute, reaches outside it.
SCAN_NAME = re.compile(r"[a-z0-9][a-z0-9_-]*")


def _load_yaml(path: Path, source: str):
    """Parse a YAML file; a syntax error names ``source``, the line and the column."""
    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        if mark is None:
            raise ConfigError(f"{source}: not valid YAML: {error}") from None
        problem = getattr(error, "problem", None) or "syntax error"
        # The context (e.g. the flow sequence left open) often starts lines
        # above the problem: name where.
        context, context_mark = getattr(error, "context", None), getattr(error, "context_mark", None)
        if context and context_mark is not None:
            context = f" ({context} at line {context_mark.line + 1}, column {context_mark.column + 1})"
        else:
            context = f" ({context})" if context else ""
        raise ConfigError(
            f"{source}: line {mark.line + 1}, column {mark.column + 1}: not valid YAML: {problem}{context}"
        ) from None


def selected_runs(config: dict, config_dir) -> list[tuple[str, dict]]:
    """(source, raw config) of every run this invocation asks for.

    Parameters
    ----------
    config : dict
        Snakemake's config; its ``scan`` key, if set, selects
        ``config/scans/<scan>.yaml`` (``all``: every scan) instead.
    config_dir : path
        The ``config`` folder of the workflow.

    Raises
    ------
    ConfigError
        If ``scan`` is not a scan name (``[a-z0-9][a-z0-9_-]*`` or ``all``),
        names no shipped scan, or a scan file is not valid YAML (file, line
        and column named) or not a mapping.
    """
    config_dir = Path(config_dir)
    scan = config.get("scan")
    if scan is None or scan == "":
        return [("config", dict(config))]
    if not (isinstance(scan, str) and (scan == "all" or SCAN_NAME.fullmatch(scan))):
        raise ConfigError(
            f"scan = {scan!r}: must be the name of a scan in config/scans/ ([a-z0-9][a-z0-9_-]*, "
            "without .yaml) or 'all'; paths are not accepted"
        )
    scans = sorted((config_dir / "scans").glob("*.yaml"))
    if scan == "all":
        paths = scans
    else:
        path = config_dir / "scans" / f"{scan}.yaml"
        if not path.is_file():
            raise ConfigError(
                f"scan = {scan!r}: there is no config/scans/{scan}.yaml; shipped scans: "
                + ", ".join(p.stem for p in scans)
            )
        paths = [path]
    runs = []
    for path in paths:
        source = f"config/scans/{path.name}"
        raw = _load_yaml(path, source) or {}
        if not isinstance(raw, dict):
            raise ConfigError(f"{source}: must be a mapping of config keys")
        runs.append((source, raw))
    return runs


def check_run(config: dict, schema, source: str) -> RunGrid:
    """Validate one run (filling defaults in place) and return its grid.

    Parameters
    ----------
    config : dict
        The run's config; defaults from the schema are added to it.
    schema : path
        ``config/schema.yaml``.
    source : str
        Where the config came from, for messages.
    """
    from snakemake.utils import validate

    try:
        validate(config, str(schema))
    except Exception as error:  # Snakemake wraps jsonschema's error in its own
        described = _describe_schema_error(error, yaml.safe_load(Path(schema).read_text()))
        raise ConfigError(f"{source}: {described}") from None
    _check_finite(config, source)
    try:
        grid = RunGrid(config, key=source)
    except ValueError as error:
        raise ConfigError(str(error)) from None
    fit = config["fit"]
    if fit["T_min"] >= fit["T_max"]:
        raise ConfigError(f"{source}: fit.T_min = {fit['T_min']} must be below fit.T_max = {fit['T_max']}")
    window = config["limits"]["window"]
    if not window[0] < window[1]:
        raise ConfigError(f"{source}: limits.window = {window}: the lower T' must be below the upper")
    used = [T for T in grid.axes["T"] if fit["T_min"] <= T <= fit["T_max"]]
    if len(used) < 3:
        raise ConfigError(
            f"{source}: fit.T_min/T_max = [{fit['T_min']}, {fit['T_max']}] keep {len(used)} of grid.T; the fits need at least 3"
        )
    _check_reconcile(config["reconcile"], grid, source)
    return grid


def _check_finite(node, source: str, path: str = "") -> None:
    """Refuse NaN and infinities anywhere in a run's config, naming the key path.

    YAML reads ``.nan`` and ``.inf`` as floats, and JSON Schema's bounds do
    not catch them (every comparison with NaN is false; ``.inf`` satisfies
    ``exclusiveMinimum``), so without this they reach the jobs: a point file
    named ``Tnan.nc`` that no rule can make, or a NaN simulation. No key of a
    run takes a non-finite number (an open truncation bound is ``null``).
    """
    if isinstance(node, dict):
        for key, value in node.items():
            _check_finite(value, source, f"{path}.{key}" if path else str(key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            _check_finite(value, source, f"{path}.{i}" if path else str(i))
    elif isinstance(node, float) and not math.isfinite(node):
        hint = " (an open truncation bound is null)" if ".truncate." in f".{path}" else ""
        raise ConfigError(f"{source}: {path or '(top level)'} = {node!r}: must be a finite number{hint}")


def _check_reconcile(settings: dict, grid: RunGrid, source: str) -> None:
    """The reconciliation's T' grids must be subsets of grid.T, and each window must keep 3 of them."""
    if not settings["enabled"]:
        return
    known = set(grid.axes["T"])
    grids = {"all": grid.axes["T"], **settings["T_grids"]}
    for name, values in settings["T_grids"].items():
        if name == "all":
            raise ConfigError(f"{source}: reconcile.T_grids.all: the name 'all' is the whole grid.T; choose another")
        missing = [T for T in values if T not in known]
        if missing:
            raise ConfigError(f"{source}: reconcile.T_grids.{name} = {values}: {missing} not in grid.T")
    for i, (low, high) in enumerate(settings["windows"]):
        if not low < high:
            raise ConfigError(f"{source}: reconcile.windows[{i}] = [{low}, {high}]: the lower T' must be below the upper")
        for name, values in grids.items():
            kept = [T for T in values if low <= T <= high]
            if len(kept) < 4:
                raise ConfigError(
                    f"{source}: reconcile.windows[{i}] = [{low}, {high}] keeps {len(kept)} T' of the grid {name!r}; "
                    "the fits need at least 4"
                )


def check_runs(config: dict, config_dir, schema) -> dict[str, tuple[dict, RunGrid]]:
    """Every selected run by name, validated; two runs may not share a name.

    A run whose ``compare.reconciliation`` names a scan brings that scan in
    too (its comparison reads the scan's reconciliation).
    """
    runs: dict[str, tuple[dict, RunGrid]] = {}
    sources: dict[str, str] = {}
    for source, raw in selected_runs(config, config_dir):
        raw.pop("scan", None)
        grid = check_run(raw, schema, source)
        if grid.name in runs:
            raise ConfigError(f"{source}: name = {grid.name!r} is already the name of another run")
        runs[grid.name] = (raw, grid)
        sources[grid.name] = source
    for name in list(runs):
        wanted = runs[name][0]["compare"]["reconciliation"]
        if wanted is None:
            continue
        if wanted not in runs:
            path = Path(config_dir) / "scans" / f"{wanted}.yaml"
            if not path.is_file():
                raise ConfigError(
                    f"{sources[name]}: compare.reconciliation = {wanted!r}: there is no config/scans/{wanted}.yaml"
                )
            (source, raw), = selected_runs({"scan": wanted}, config_dir)
            grid = check_run(raw, schema, source)
            if grid.name != wanted:
                raise ConfigError(f"{source}: name = {grid.name!r} must be {wanted!r}, the name compare.reconciliation uses")
            runs[wanted] = (raw, grid)
            sources[wanted] = source
        if not runs[wanted][0]["reconcile"]["enabled"]:
            raise ConfigError(
                f"{sources[name]}: compare.reconciliation = {wanted!r}: that run has reconcile.enabled false"
            )
    return runs
