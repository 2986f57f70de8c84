"""Where a result came from: versions, the git state, the config.

The attributes returned here go into every dataset the pipeline writes, so
that a NetCDF file says which code, config and seeds produced it.
"""

from __future__ import annotations

import json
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
