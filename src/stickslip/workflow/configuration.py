"""Reading and checking the runs a pipeline invocation asks for.

``config/config.yaml`` is the paper's run; ``--config scan=NAME`` runs
``config/scans/NAME.yaml`` instead (``scan=all``: every shipped scan). A scan
file holds only what differs from ``config/config.yaml``: it is merged onto
it (:func:`merge_override`) and the result is the scan's run. Each run is
checked after the merge against ``config/schema.yaml`` (defaults filled in),
for NaN and infinities anywhere, and then by the package itself (force
distributions, T' ranges), so that bad input stops the pipeline before any
job runs, with a message naming the key and the file it came from
(:class:`RunSource`). ``scan`` must be a scan name, not a path.

A force distribution read from a data file (the ``empirical`` family) is
replaced in the run's config by its compact canonical spec: the content hash
and the sha256 of the density's table (the table is stored apart,
:mod:`stickslip.forces.tables`), not the file's name, so that what the rules see
changes when the data do and not when the file is renamed.
"""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path

from ..forces.distributions import make_distribution
from ..simulation.grid import RunGrid
from .config_files import (
    ConfigError,
    config_schema,
    describe_schema_error,
    load_config_file,
    load_yaml,
    validate_config,
)

#: The base config of every scan, relative to the config folder.
BASE = "config.yaml"

#: Keys of the base config a scan does not inherit: a scan is a run of its
#: own (``name`` defaults to the scan file's name, ``description`` to ""),
#: and what the paper run's comparison names is the paper run's business, as
#: are its flows (config/scans/flows.yaml is the scan of them).
NOT_INHERITED = ("name", "description", "compare", "flows")

#: Values that merge as one: a distribution spec is replaced whole by a scan's
#: spec under the same label (a family's parameters mean nothing to another).
_WHOLE = (("grid", "distribution", None),)


def merge_override(base, override, path: tuple = ()):
    """``override`` merged onto ``base`` (JSON Merge Patch, RFC 7386), neither changed.

    Mappings merge key by key; any other value (a list, a number, a string)
    replaces the base's; a null removes the key, so that the schema's
    default applies (every key whose default is null, such as
    ``fit.mu_s``, reads the same either way). A distribution spec under
    ``grid.distribution.<label>`` is replaced whole.

    Parameters
    ----------
    base, override : object
        The base config and the scan file's content.
    path : tuple
        Keys down to ``base`` (for the values merged whole).
    """
    whole = any(len(w) == len(path) and all(a is None or a == b for a, b in zip(w, path)) for w in _WHOLE)
    if not isinstance(override, dict) or not isinstance(base, dict) or whole:
        return copy.deepcopy(override)
    merged = copy.deepcopy(base)
    for key, value in override.items():
        if value is None:
            merged.pop(key, None)
        else:
            merged[key] = merge_override(merged.get(key), value, (*path, key))
    return merged


def call_config(config: dict, configfiles=(), config_args=None) -> dict:
    """The call's config: the command line's ``--configfile`` files and ``--config`` values merged as a scan is.

    Snakemake merges them onto the Snakefile's ``configfile`` by its own
    rule, under which a null sets the key to null (which the schema then
    refuses) and a distribution spec merges key by key into the inherited
    spec of its label. Merging the same files and values again, in the same
    order, with :func:`merge_override` gives a scan's rule instead: a null
    removes the key, and a spec replaces its label's whole. Keys set by
    neither keep Snakemake's values, which are the Snakefile's configfile's,
    but for ``compare``: given a ``--configfile``, the call has the
    ``compare`` its files and values set, else none (the default), as a
    scan does not inherit it (:data:`NOT_INHERITED`).

    Parameters
    ----------
    config : dict
        Snakemake's config (not changed).
    configfiles : sequence of path
        The ``--configfile`` files, in the command line's order.
    config_args : mapping, optional
        The ``--config`` values, parsed (they are merged last).

    Raises
    ------
    ConfigError
        Naming the file: a ``--configfile`` that is not valid YAML (or JSON)
        or gives a key twice in one mapping; or ``--configfile`` files of
        which none, nor ``--config``, sets ``name`` (the run would write into
        ``results/paper/``, the paper run's folder).
    """
    merged = copy.deepcopy(config)
    files = [load_config_file(path, _shown(path)) for path in configfiles]
    patches = [*files, dict(config_args or {})]
    patches = [patch for patch in patches if isinstance(patch, dict)]  # Snakemake refuses any other earlier
    # A --configfile is a run of its own: without a name of its own its
    # products would go to the paper run's folder, replacing the paper's.
    if configfiles and not any("name" in patch for patch in patches):
        raise ConfigError(
            f"{', '.join(_shown(path) for path in configfiles)}: sets no name: a --configfile is a run of its own, "
            "whose products go to results/<name>/; give it a name (name: paper to change the paper's run itself)"
        )
    # A --configfile is a user's own run: like a scan, it does not inherit
    # the paper run's comparison (its reconciliation run would come along
    # unasked), unless a file or --config sets it.
    if configfiles and not any("compare" in patch for patch in patches):
        merged.pop("compare", None)
    for patch in patches:
        merged = merge_override(merged, patch)
    return merged


class RunSource(str):
    """Where a run's config came from: its file's name, and which key came from which file.

    It is the str of the run's file (``"config/scans/mu.yaml"``, or
    ``"config"`` for the run Snakemake was given), and :meth:`of` names the
    file a key path came from: the scan file if it sets the key (or a
    mapping above it replaced it), else the base config, which the scan
    inherits it from.
    """

    def __new__(cls, name: str, override: dict | None = None, base: dict | None = None, base_name: str = ""):
        source = super().__new__(cls, name)
        source.override, source.base, source.base_name = override, base, base_name
        return source

    def of(self, *paths) -> str:
        """The file (or files) the keys came from, for a message.

        Parameters
        ----------
        *paths : str or tuple
            Key paths, dotted (``"fit.T_min"``) or as tuples of keys.
        """
        if self.override is None:
            return str(self)
        names = []
        for path in paths:
            name = (
                str(self)
                if self._set_by_scan(path) or not self._in_base(path)
                else f"{self.base_name} (inherited by {self})"
            )
            if name not in names:
                names.append(name)
        return ", ".join(names) or str(self)

    @staticmethod
    def _steps(path):
        return [str(p) for p in path] if isinstance(path, (tuple, list)) else str(path).split(".")

    def _set_by_scan(self, path) -> bool:
        node = self.override
        for step in self._steps(path):
            if not isinstance(node, dict):
                return True  # a list or a value above the key replaced the base's whole
            if step not in node:
                return False
            node = node[step]
        return True

    def _in_base(self, path) -> bool:
        node = self.base
        for step in self._steps(path):
            if not isinstance(node, dict):
                return True
            if step not in node:
                return False
            node = node[step]
        return True


#: What ``scan`` may be: the name of a file in ``config/scans/`` (without
#: ``.yaml``), so that no path, relative or absolute, reaches outside it.
SCAN_NAME = re.compile(r"[a-z0-9][a-z0-9_-]*")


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
        names no shipped scan, or a scan file or ``config/config.yaml`` is
        not valid YAML (file, line and column named), gives a key twice in
        one mapping, or is not a mapping.

    Returns
    -------
    list of (RunSource, dict)
        A scan's config is ``config/config.yaml`` without its
        :data:`NOT_INHERITED` keys, the scan file merged onto it
        (:func:`merge_override`), and ``name`` the scan file's name unless
        it sets one; the source names the scan file (and, through
        :meth:`RunSource.of`, the file each key came from).
    """
    config_dir = Path(config_dir)
    scan = config.get("scan")
    if scan is None or scan == "":
        if (config_dir / BASE).is_file():
            _load_base(config_dir)  # Snakemake read it already, but took a key given twice silently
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
    base = None
    for path in paths:
        source = f"config/scans/{path.name}"
        override = load_yaml(path, source) or {}
        if not isinstance(override, dict):
            raise ConfigError(f"{source}: must be a mapping of config keys")
        if base is None:
            base = _load_base(config_dir)
        inherited = {key: value for key, value in base.items() if key not in NOT_INHERITED}
        raw = merge_override(inherited, override)
        raw.setdefault("name", path.stem)
        runs.append((RunSource(source, override, inherited, f"config/{BASE}"), _in_schema_order(raw, config_dir)))
    return runs


def _in_schema_order(raw: dict, config_dir: Path) -> dict:
    """The top level and ``grid`` in the schema's order, whatever the merge did.

    Snakemake compares rule parameters by their repr, where the order of keys
    shows: a scan's grid written in full used to be in this order, so its
    points and datasets keep their parameters.
    """
    schema = config_schema(config_dir / "schema.yaml")["properties"]

    def ordered(mapping, order):
        return {key: mapping[key] for key in order if key in mapping} | mapping

    raw = ordered(raw, schema)
    if isinstance(raw.get("grid"), dict):
        raw["grid"] = ordered(raw["grid"], schema["grid"]["properties"])
    return raw


def _load_base(config_dir: Path) -> dict:
    """config/config.yaml, the base every scan is merged onto."""
    path = config_dir / BASE
    source = f"config/{BASE}"
    if not path.is_file():
        raise ConfigError(f"{source}: not found; every scan is merged onto it")
    base = load_yaml(path, source) or {}
    if not isinstance(base, dict):
        raise ConfigError(f"{source}: must be a mapping of config keys")
    return base


def check_run(config: dict, schema, source) -> RunGrid:
    """Validate one run (filling defaults in place) and return its grid.

    Parameters
    ----------
    config : dict
        The run's config; defaults from the schema are added to it, and
        the specs of distributions read from data files are replaced by
        their compact canonical specs (content hash and table sha256).
    schema : path
        ``config/schema.yaml``.
    source : str or RunSource
        Where the config came from, for messages; a :class:`RunSource`
        names, for each key, the file it came from.
    """
    from .planning import MAX_CONFIG_VALUES, config_values

    origin = source.of if isinstance(source, RunSource) else (lambda *paths: str(source))
    # Before the schema, whose messages print the value: a list of 10^9 values takes minutes to print.
    oversized = config_values(config)
    if oversized is not None:
        path, count = oversized
        raise ConfigError(
            f"{origin(path)}: {'.'.join(map(str, path)) or 'the config'} holds {count} values, more than the "
            f"{MAX_CONFIG_VALUES} a run's config may (YAML aliases nested in each other repeat a list)"
        )
    try:
        validate_config(config, schema)
    except Exception as error:
        path, described = describe_schema_error(error, config_schema(schema))
        raise ConfigError(f"{origin(path)}: {described}") from None
    _check_finite(config, origin)
    _check_description(config, origin)
    tables = _resolve_distributions(config, origin)
    try:
        grid = RunGrid(config, key=_GRID_KEY, tables=tables)
    except ValueError as error:
        message = str(error)
        path = re.match(re.escape(_GRID_KEY) + r": (grid\.[A-Za-z0-9_]+|stream)", message)
        raise ConfigError(message.replace(_GRID_KEY, origin(path.group(1) if path else "grid"), 1)) from None
    fit = config["fit"]
    if fit["T_min"] >= fit["T_max"]:
        raise ConfigError(
            f"{origin('fit.T_min', 'fit.T_max')}: fit.T_min = {fit['T_min']} must be below fit.T_max = {fit['T_max']}"
        )
    window = config["limits"]["window"]
    if not window[0] < window[1]:
        raise ConfigError(f"{origin('limits.window')}: limits.window = {window}: the lower T' must be below the upper")
    used = [T for T in grid.axes["T"] if fit["T_min"] <= T <= fit["T_max"]]
    if len(used) < 3:
        raise ConfigError(
            f"{origin('fit.T_min', 'fit.T_max', 'grid.T')}: fit.T_min/T_max = [{fit['T_min']}, {fit['T_max']}] "
            f"keep {len(used)} of grid.T; the fits need at least 3"
        )
    _check_reconcile(config["reconcile"], grid, origin)
    _check_flows(config["flows"], config["fit"], origin)
    return grid


def _check_flows(settings: dict, fit: dict, origin) -> None:
    """What the schema cannot check: fit.mu_2 above fit.mu_s, and the flows' angles in its flowing range.

    fit.mu_s, fit.mu_2, fit.I0 are the mu(I) of the fits' Navier reading and of the flows' bulk.
    """
    from ..flows.materials import Rheology
    from ..flows.product import flow_setup

    try:
        Rheology.of_fit(fit)
    except ValueError as error:
        key = str(error).split(" ", 1)[0]
        raise ConfigError(f"{origin(key)}: {error}") from None
    if not settings["enabled"]:
        return
    try:
        flow_setup(settings, fit)
    except ValueError as error:
        key = "flows." + str(error).split(" ", 1)[0].split("[", 1)[0]
        raise ConfigError(f"{origin(key)}: flows.{error}") from None


# RunGrid's messages start with its key; the real file depends on the key path after it.
_GRID_KEY = "\x00run"


def _resolve_distributions(config: dict, origin) -> dict:
    """Check every distribution spec (the error naming its file), pin the data-file ones to their content.

    Returns their tables by sha256: the config holds compact specs.
    """
    specs, tables = config["grid"]["distribution"], {}
    for label, spec in specs.items():
        path = ("grid", "distribution", label)
        try:
            distribution = make_distribution(spec, key=f"{origin(path)}: grid.distribution.{label}")
        except ValueError as error:
            raise ConfigError(str(error)) from None
        if distribution.reads_data:
            specs[label] = distribution.compact_spec
        if distribution.table is not None:
            tables[distribution.table["sha256"]] = distribution.table
    return tables


def _check_description(config: dict, origin) -> None:
    """The description is one line: the summary copies it into a paragraph, where a line break starts a heading or a list.

    A trailing line break is what YAML's folded ``>`` gives: allowed.
    """
    text = config.get("description", "")
    if len(text.rstrip().splitlines()) > 1:
        raise ConfigError(
            f"{origin('description')}: description = {text!r}: must be one line (no line break inside it; "
            "YAML's folded style, description: >, joins the lines of a long one)"
        )


def _check_finite(node, origin, path: str = "") -> None:
    """Refuse NaN and infinities anywhere in a run's config, naming the key path and its file.

    YAML reads ``.nan`` and ``.inf`` as floats, and JSON Schema's bounds do
    not catch them (every comparison with NaN is false; ``.inf`` satisfies
    ``exclusiveMinimum``), so without this they reach the jobs: a point file
    named ``Tnan.nc`` that no rule can make, or a NaN simulation. No key of a
    run takes a non-finite number (an open truncation bound is ``null``).
    """
    if isinstance(node, dict):
        for key, value in node.items():
            _check_finite(value, origin, f"{path}.{key}" if path else str(key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            _check_finite(value, origin, f"{path}.{i}" if path else str(i))
    elif isinstance(node, float) and not math.isfinite(node):
        hint = " (an open truncation bound is null)" if ".truncate." in f".{path}" else ""
        raise ConfigError(f"{origin(path)}: {path or '(top level)'} = {node!r}: must be a finite number{hint}")


def _check_reconcile(settings: dict, grid: RunGrid, origin) -> None:
    """The reconciliation's T' grids must be subsets of grid.T, and each window must keep 3 of them."""
    if not settings["enabled"]:
        return
    known = set(grid.axes["T"])
    grids = {"all": grid.axes["T"], **settings["T_grids"]}
    for name, values in settings["T_grids"].items():
        where = origin(f"reconcile.T_grids.{name}")
        if name == "all":
            raise ConfigError(f"{where}: reconcile.T_grids.all: the name 'all' is the whole grid.T; choose another")
        missing = [T for T in values if T not in known]
        if missing:
            raise ConfigError(f"{where}: reconcile.T_grids.{name} = {values}: {missing} not in grid.T")
    for i, (low, high) in enumerate(settings["windows"]):
        where = origin("reconcile.windows")
        if not low < high:
            raise ConfigError(
                f"{where}: reconcile.windows[{i}] = [{low}, {high}]: the lower T' must be below the upper"
            )
        for name, values in grids.items():
            kept = [T for T in values if low <= T <= high]
            if len(kept) < 4:
                raise ConfigError(
                    f"{where}: reconcile.windows[{i}] = [{low}, {high}] keeps {len(kept)} T' of the grid {name!r}; "
                    "the fits need at least 4"
                )


def _shown(path) -> str:
    """A path as a user would write it: relative to the working folder when under it (Snakemake makes it absolute)."""
    path = Path(path)
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _configfile_source(configfiles, config_dir) -> RunSource:
    """The source of a --configfile's run: its files, each key named by the file that set it or as inherited."""
    override: dict = {}
    for path in configfiles:
        patch = load_config_file(path, _shown(path))
        override = merge_override(override, patch) if isinstance(patch, dict) else override
    return RunSource(
        ", ".join(_shown(path) for path in configfiles), override, _load_base(config_dir), f"config/{BASE}"
    )


def check_runs(config: dict, config_dir, schema) -> dict[str, tuple[dict, RunGrid]]:
    """Every selected run by name, validated; two runs may not share a name.

    A run whose ``compare.reconciliation`` names a scan brings that scan in
    too (its comparison reads the scan's reconciliation).
    """
    return runs_and_reasons(config, config_dir, schema)[0]


def runs_and_reasons(
    config: dict, config_dir, schema, configfiles=()
) -> tuple[dict[str, tuple[dict, RunGrid]], dict[str, str]]:
    """:func:`check_runs`, and why the call runs each run, in a few words for its plan line.

    Parameters
    ----------
    config : dict
        The call's config (:func:`call_config`).
    config_dir, schema : path
        The ``config`` folder and its ``schema.yaml``.
    configfiles : sequence of path
        The call's ``--configfile`` files: the run they make is "from" them,
        not from ``config/config.yaml``.

    Returns
    -------
    runs : dict
        Run name -> (config, grid), as :func:`check_runs`.
    reasons : dict
        Run name -> ``"from config/config.yaml, the paper's run"``, ``"from
        --configfile my.yaml"``, ``"from config/scans/mu.yaml"`` or ``"named
        by paper's compare.reconciliation"``.
    """
    runs: dict[str, tuple[dict, RunGrid]] = {}
    sources: dict[str, str] = {}
    reasons: dict[str, str] = {}
    for source, raw in selected_runs(config, config_dir):
        raw.pop("scan", None)
        if source != "config":
            reason = f"from {source}"
        elif configfiles:
            reason = "from --configfile " + ", ".join(_shown(path) for path in configfiles)
            source = _configfile_source(configfiles, config_dir)
        else:
            reason = f"from config/{BASE}, the paper's run"
        grid = check_run(raw, schema, source)
        if grid.name in runs:
            raise ConfigError(f"{source}: name = {grid.name!r} is already the name of another run")
        runs[grid.name] = (raw, grid)
        sources[grid.name] = source
        reasons[grid.name] = reason
    for name in list(runs):
        wanted = runs[name][0]["compare"]["reconciliation"]
        if wanted is None:
            continue
        if wanted not in runs:
            path = Path(config_dir) / "scans" / f"{wanted}.yaml"
            if not path.is_file():
                # Snakemake reads a value nested in --config as text, so `null` arrives as a name.
                text_null = wanted in ("null", "none")
                raise ConfigError(
                    f"{sources[name]}: compare.reconciliation = {wanted!r}: there is no config/scans/{wanted}.yaml"
                    + (
                        " (--config reads a nested value as text: to compare with no reconciliation, give "
                        "`compare: {reconciliation: null}` in a --configfile)"
                        if text_null
                        else ""
                    )
                )
            ((source, raw),) = selected_runs({"scan": wanted}, config_dir)
            grid = check_run(raw, schema, source)
            if grid.name != wanted:
                raise ConfigError(
                    f"{source}: name = {grid.name!r} must be {wanted!r}, the name compare.reconciliation uses"
                )
            runs[wanted] = (raw, grid)
            sources[wanted] = source
            reasons[wanted] = f"named by {name}'s compare.reconciliation"
        if not runs[wanted][0]["reconcile"]["enabled"]:
            raise ConfigError(
                f"{sources[name]}: compare.reconciliation = {wanted!r}: that run has reconcile.enabled false"
            )
    return runs, reasons
