# The checks every commit passes, and the first thing .ci/run runs:
#
#     python3 scripts/in_venv.py pre-commit run --all-files   # every tracked file
#     python3 scripts/in_venv.py pre-commit install           # before each `git commit`
#
# Every hook is local and runs the tool that .venv has (the `dev` group of
# pyproject.toml, which also configures each tool), through scripts/in_venv.py,
# which makes .venv first where it is missing. So no hook repository is cloned,
# the versions are those of pyproject.toml alone, and the hooks work from
# `git commit` without the environment activated. docs/guide/development.md
# says more.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check (lint)
        entry: python3 scripts/in_venv.py ruff check --fix --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: ruff-format
        name: ruff format
        entry: python3 scripts/in_venv.py ruff format --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: snakefmt
        name: snakefmt (the Snakefile and rules/)
        entry: python3 scripts/in_venv.py snakefmt
        language: system
        files: (^|/)Snakefile$|\.smk$
        require_serial: true
      - id: codespell
        name: codespell (spelling)
        entry: python3 scripts/in_venv.py codespell
        language: system
        types: [text]
        require_serial: true
      - id: check-added-large-files
        name: no large file added
        # --enforce-all: `pre-commit run --all-files` (CI) checks every tracked file, not
        # only the ones staged; 500 kB, the hook's default, is far above any file kept here.
        entry: python3 scripts/in_venv.py check-added-large-files --enforce-all --maxkb=500
        language: system
        require_serial: true
