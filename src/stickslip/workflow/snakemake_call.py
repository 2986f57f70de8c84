"""What a Snakemake call asks for, read from its command line and profiles.

The Snakefile is read before Snakemake sets up its executor: whether the
call is a dry run, which executor runs its jobs, whether it respects the
locks, its ``--until``, are read here from the command line and the
profiles, as Snakemake reads them (public: its command-line options and
profile files; no internals).
"""

from __future__ import annotations

import os
from pathlib import Path

from .stamps import SNAKEMAKE_LOCKS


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
