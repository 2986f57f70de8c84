#!/usr/bin/env python3
"""Run a command inside the project's virtual environment, creating it first if needed.

    python3 scripts/in_venv.py snakemake     # reproduce the paper
    python3 scripts/in_venv.py pytest        # run the tests

Needs only python3 (>= 3.11). The environment is ``.venv`` at the repository
root; the package is installed into it (editable, with the pipeline and test
extras) on first use and again whenever ``pyproject.toml`` changes.
"""

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VENV = ROOT / ".venv"
STAMP = VENV / ".stickslip-installed"


def ensure_environment() -> Path:
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"creating {VENV}", file=sys.stderr)
        venv.create(VENV, with_pip=True)
    wanted = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    if not STAMP.exists() or STAMP.read_text() != wanted:
        print("installing stickslip and its dependencies into .venv", file=sys.stderr)
        subprocess.run([python, "-m", "pip", "install", "--quiet", "--upgrade", "pip"], check=True)
        subprocess.run([python, "-m", "pip", "install", "--quiet", "-e", f"{ROOT}[pipeline,test]"], check=True)
        STAMP.write_text(wanted)
    return VENV / "bin"


def main() -> None:
    if sys.version_info < (3, 11):
        sys.exit(f"stickslip needs Python >= 3.11, this is {sys.version.split()[0]}")
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    bin_dir = ensure_environment()
    command, *args = sys.argv[1:]
    executable = bin_dir / command if (bin_dir / command).exists() else command
    os.chdir(ROOT)
    os.environ["PATH"] = f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"
    os.environ["VIRTUAL_ENV"] = str(VENV)
    os.execvp(str(executable), [str(executable), *args])


if __name__ == "__main__":
    main()
