#!/usr/bin/env python3
"""Run a command inside the project's virtual environment, creating it first if needed.

    python3 scripts/in_venv.py snakemake     # reproduce the paper
    python3 scripts/in_venv.py pytest        # run the tests

    STICKSLIP_EXTRAS=cluster python3 scripts/in_venv.py pytest   # CI: with SLURM

Needs only python3 (>= 3.11). The environment is ``.venv`` at the repository
root; the package is installed into it (editable, with the pipeline and test
extras, plus the extras named in ``STICKSLIP_EXTRAS``, comma-separated), and
the developers' tools of the ``dev`` dependency group with it, on first use
and again whenever ``pyproject.toml`` changes or ``STICKSLIP_EXTRAS`` names an
extra not installed yet. An extra once installed stays installed (an install never removes one).
The command runs in the caller's working folder, so that relative paths mean
what they do there (the README's commands are run from the repository root).
"""

import hashlib
import os
import subprocess
import sys
import tomllib
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VENV = ROOT / ".venv"
STAMP = VENV / ".stickslip-installed"
#: Always installed: what `snakemake` and `pytest` need on one machine. The
#: SLURM executor plugin (extra "cluster") is not among them: Snakemake
#: imports every installed plugin on each call, and that one costs seconds
#: where SLURM's client tools are installed but no controller answers.
BASE_EXTRAS = ("pipeline", "test")
#: The dependency groups (PEP 735) installed beside them: the lint, format and
#: type-check tools that .ci/run and the developers run through this script.
#: Groups need uv, or pip >= 25.1, which install() brings.
GROUPS = ("dev",)
#: The extra whose requirements are resolved first (see install).
ENGINE_EXTRA = "pipeline"


def requested_extras() -> list[str]:
    """The base extras and those of ``STICKSLIP_EXTRAS``; exits naming an extra pyproject.toml lacks."""
    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    extra = [name.strip() for name in os.environ.get("STICKSLIP_EXTRAS", "").split(",") if name.strip()]
    unknown = [name for name in extra if name not in declared]
    if unknown:
        sys.exit(f"STICKSLIP_EXTRAS: unknown extra {unknown[0]!r}; pyproject.toml declares {', '.join(declared)}")
    return sorted(set(BASE_EXTRAS) | set(extra))


def ensure_environment() -> Path:
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"creating {VENV}", file=sys.stderr)
        venv.create(VENV, with_pip=True)
    extras = requested_extras()
    digest = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    # The stamp: the pyproject.toml installed from (its digest) and the extras installed from it.
    # A call asking for none beyond them installs nothing: a pre-commit hook that `git commit`
    # runs without STICKSLIP_EXTRAS, after a call with the docs extra, say.
    stamp_digest, _, stamp_extras = STAMP.read_text().partition(" ") if STAMP.exists() else ("", "", "")
    installed = set(filter(None, stamp_extras.split(","))) if stamp_digest == digest else set()
    if not set(extras) <= installed:
        extras = sorted(set(extras) | installed)
        print(
            f"installing stickslip[{','.join(extras)}], the {', '.join(GROUPS)} group and their dependencies into .venv",
            file=sys.stderr,
        )
        install(python, extras)
        STAMP.write_text(f"{digest} {','.join(extras)}")
    return VENV / "bin"


def install(python: Path, extras: list[str]) -> None:
    """The package (editable) with ``extras`` and the dependency groups, into the environment of ``python``.

    By uv, installed first into the environment by its pip: the same packages as pip
    resolves, in a fraction of its time (in parallel, and compiling bytecode only where
    Python cannot cache it itself). Where uv cannot be had or fails, pip does it all.
    """
    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    package = f"{ROOT}[{','.join(extras)}]"
    groups = [f"--group={ROOT / 'pyproject.toml'}:{group}" for group in GROUPS]
    if subprocess.run([python, "-m", "pip", "install", "--quiet", "uv"], check=False).returncode == 0:
        # uv settles packages in the order it meets them: the workflow engine's requirement
        # named first, it takes Snakemake's newest release, as pip does, and not an older
        # one that leaves a common dependency unbounded.
        engine = declared[ENGINE_EXTRA]
        # Where PYTHONDONTWRITEBYTECODE forbids Python to cache the bytecode of what it imports,
        # every process would compile it all again: compiled here, once, as pip always does.
        # Elsewhere Python caches what is imported at its first import, and nothing else is compiled.
        compiled = ["--compile-bytecode"] if os.environ.get("PYTHONDONTWRITEBYTECODE") else []
        uv = [python.parent / "uv", "pip", "install", "--quiet", *compiled, "--python", python]
        if subprocess.run([*uv, *engine, "-e", package, *groups], check=False).returncode == 0:
            return
        print("uv could not install the environment: installing with pip", file=sys.stderr)
    subprocess.run([python, "-m", "pip", "install", "--quiet", "--upgrade", "pip"], check=True)
    subprocess.run([python, "-m", "pip", "install", "--quiet", "-e", package, *groups], check=True)


def main() -> None:
    # Run by whatever python3 the machine has, perhaps older than the package needs.
    if sys.version_info < (3, 11):  # noqa: UP036
        sys.exit(f"stickslip needs Python >= 3.11, this is {sys.version.split()[0]}")
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    bin_dir = ensure_environment()
    command, *args = sys.argv[1:]
    executable = bin_dir / command if (bin_dir / command).exists() else command
    # The caller's working folder stays: `python my_script.py` means the caller's file.
    os.environ["PATH"] = f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"
    os.environ["VIRTUAL_ENV"] = str(VENV)
    os.execvp(str(executable), [str(executable), *args])


if __name__ == "__main__":
    main()
