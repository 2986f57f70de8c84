"""Copy the paper run's figure 3 into docs/_static/ as the README's image, with the record a test checks it by.

Not a Snakemake script: run it by hand after the pipeline, whenever figure 3
or the paper run changes (docs/guide/development.md),

    python3 scripts/in_venv.py snakemake
    python3 scripts/in_venv.py python scripts/readme_image.py [results/paper [docs/_static]]
"""

import sys
from pathlib import Path

from stickslip.figures.readme import write_readme_image

run = Path(sys.argv[1] if len(sys.argv) > 1 else "results/paper")
static = Path(sys.argv[2] if len(sys.argv) > 2 else "docs/_static")
for path in write_readme_image(run, static):
    print(f"wrote {path}")
